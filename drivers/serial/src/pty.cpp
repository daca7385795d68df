#include "gazed/serial/pty.hpp"

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

namespace gazed::serial {
namespace {

std::system_error system_error(int e, const std::string& what) {
  return {std::error_code(e, std::system_category()), what};
}

bool set_fd_flags(int fd) {
  const int fl = ::fcntl(fd, F_GETFL);
  if (fl < 0 || ::fcntl(fd, F_SETFL, fl | O_NONBLOCK) != 0) return false;
  const int fdfl = ::fcntl(fd, F_GETFD);
  return fdfl >= 0 && ::fcntl(fd, F_SETFD, fdfl | FD_CLOEXEC) == 0;
}

}  // namespace

Pty Pty::open() {
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    throw system_error(errno, "openpty");
  }
  // The slave is opened by path by whoever plays the host; keeping our own slave descriptor
  // would keep the line's termios and buffers shared with a reader that never reads.
  ::close(slave);
  if (!set_fd_flags(master)) {
    const int e = errno;
    ::close(master);
    throw system_error(e, "fcntl on the pty master");
  }
  return Pty(master, name);
}

Pty::Pty(Pty&& other) noexcept
    : master_(std::exchange(other.master_, -1)), slave_path_(std::move(other.slave_path_)) {}

Pty& Pty::operator=(Pty&& other) noexcept {
  if (this != &other) {
    close_master();
    master_ = std::exchange(other.master_, -1);
    slave_path_ = std::move(other.slave_path_);
  }
  return *this;
}

Pty::~Pty() { close_master(); }

void Pty::close_master() {
  if (master_ >= 0) ::close(std::exchange(master_, -1));
}

std::error_code replace_symlink(const std::string& target, const std::string& link) {
  const std::string tmp = link + ".new." + std::to_string(::getpid());
  ::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0) return {errno, std::system_category()};
  if (::rename(tmp.c_str(), link.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return {e, std::system_category()};
  }
  return {};
}

PtyDevice::PtyDevice(std::string link) : link_(std::move(link)) {
  if (link_.empty()) throw std::invalid_argument("PtyDevice: empty link path");
}

PtyDevice::~PtyDevice() { unplug(); }

void PtyDevice::plug() {
  unplug();
  Pty pty = Pty::open();
  if (const auto ec = replace_symlink(pty.slave_path(), link_)) {
    throw std::system_error(ec, "symlink " + link_ + " -> " + pty.slave_path());
  }
  pty_ = std::move(pty);
}

void PtyDevice::unplug() {
  // The link goes first: once the master is closed and the line has let go of the slave, the
  // number N of /dev/pts/N is free for the next pty anyone opens, and a link still pointing
  // there would hand the line somebody else's terminal.
  ::unlink(link_.c_str());
  if (pty_) pty_->close_master();
}

}  // namespace gazed::serial
