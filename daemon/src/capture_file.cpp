#include "gazed/daemon/capture_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace gazed::daemon {

CaptureFile::~CaptureFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::string CaptureFile::open(const std::string& path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  return fd_ < 0 ? std::strerror(errno) : std::string();
}

CaptureFile::Change CaptureFile::put(std::string_view lines, std::string_view note) {
  if (fd_ < 0 || lines.empty()) return Change::none;
  std::string joined;
  std::string_view all = lines;
  if (losses_.failing && !note.empty()) {
    joined.reserve(note.size() + lines.size());
    joined.append(note).append(lines);
    all = joined;
  }
  std::size_t done = 0;
  int err = 0;
  while (done < all.size()) {
    const ssize_t n = ::write(fd_, all.data() + done, all.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
  }
  if (err == 0) {
    good_ += all.size();
    if (!losses_.failing) return Change::none;
    losses_.failing = false;
    return Change::resumed;
  }
  // Whole lines only: what part of this one got in is cut off again.
  if (done > 0 && ::ftruncate(fd_, static_cast<off_t>(good_)) != 0) good_ += done;
  ::lseek(fd_, static_cast<off_t>(good_), SEEK_SET);
  losses_.lines += static_cast<std::uint64_t>(
      std::max<std::ptrdiff_t>(1, std::count(lines.begin(), lines.end(), '\n')));
  losses_.bytes += lines.size();
  losses_.last_error = std::strerror(err);
  if (losses_.failing) return Change::none;
  losses_.failing = true;
  ++losses_.episodes;
  return Change::stopped;
}

}  // namespace gazed::daemon
