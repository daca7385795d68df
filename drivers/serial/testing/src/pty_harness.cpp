#include "gazed/serial/testing/pty_harness.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

namespace gazed::serial::testing {
namespace {

using steady = std::chrono::steady_clock;

int remaining_ms(steady::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - steady::now());
  return left.count() < 0 ? 0 : static_cast<int>(left.count());
}

}  // namespace

TempDir::TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base != nullptr && *base != '\0' ? base : "/tmp") +
                     "/gazed-serial-XXXXXX";
  if (::mkdtemp(tmpl.data()) == nullptr) {
    throw std::system_error(errno, std::system_category(), "mkdtemp " + tmpl);
  }
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

bool write_all(int fd, std::string_view bytes, std::chrono::milliseconds timeout) {
  const auto deadline = steady::now() + timeout;
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return false;
    if (steady::now() >= deadline) return false;
    pollfd p{fd, POLLOUT, 0};
    ::poll(&p, 1, std::min(remaining_ms(deadline), 50));
  }
  return true;
}

namespace {

// Reads from `fd` until `n` bytes have come or `deadline` has passed.
std::string read_until(int fd, std::size_t n, steady::time_point deadline) {
  std::string out;
  char buf[4096];
  while (out.size() < n) {
    const ssize_t got = ::read(fd, buf, std::min(sizeof buf, n - out.size()));
    if (got > 0) {
      out.append(buf, static_cast<std::size_t>(got));
      continue;
    }
    if (steady::now() >= deadline) break;
    if (got < 0 && errno == EIO) {
      // No slave is open (the line is between a close and its reopen): poll() would report
      // POLLHUP at once, so wait a little instead.
      ::usleep(1000);
      continue;
    }
    pollfd p{fd, POLLIN, 0};
    ::poll(&p, 1, std::min(remaining_ms(deadline), 50));
  }
  return out;
}

}  // namespace

std::string read_exactly(int fd, std::size_t n, std::chrono::milliseconds timeout) {
  return read_until(fd, n, steady::now() + timeout);
}

std::string read_for(int fd, std::chrono::milliseconds window) {
  return read_until(fd, std::numeric_limits<std::size_t>::max(), steady::now() + window);
}

bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = steady::now() + timeout;
  while (!pred()) {
    if (steady::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

bool read_termios(const std::string& path, termios& tio, std::error_code& error) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = {errno, std::system_category()};
    return false;
  }
  const bool ok = ::tcgetattr(fd, &tio) == 0;
  if (!ok) error = {errno, std::system_category()};
  ::close(fd);
  return ok;
}

LoopThread::LoopThread() : work_(io_.get_executor()), thread_([this] { io_.run(); }) {}

LoopThread::~LoopThread() {
  work_.reset();
  io_.stop();
  thread_.join();
}

std::size_t StreamProbe::State::count(StreamEvent::Kind kind) const {
  std::size_t n = 0;
  for (const auto& e : events) n += e.kind == kind ? 1 : 0;
  return n;
}

StreamHandlers StreamProbe::handlers(ReadHandler also_on_read) {
  StreamHandlers h;
  h.on_read = [this, also = std::move(also_on_read)](Clock::time_point t, std::string_view bytes) {
    {
      std::lock_guard lock(mutex_);
      state_.bytes.append(bytes);
      state_.chunks.push_back({t, bytes.size()});
    }
    changed_.notify_all();
    if (also) also(t, bytes);
  };
  h.on_event = [this](const StreamEvent& event) {
    {
      std::lock_guard lock(mutex_);
      state_.events.push_back(event);
    }
    changed_.notify_all();
  };
  return h;
}

bool StreamProbe::wait(const std::function<bool(const State&)>& pred,
                       std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return pred(state_); });
}

bool StreamProbe::wait_for_bytes(std::size_t n, std::chrono::milliseconds timeout) const {
  return wait([n](const State& s) { return s.bytes.size() >= n; }, timeout);
}

bool StreamProbe::wait_for_events(StreamEvent::Kind kind, std::size_t count,
                                  std::chrono::milliseconds timeout) const {
  return wait([kind, count](const State& s) { return s.count(kind) >= count; }, timeout);
}

StreamProbe::State StreamProbe::snapshot() const {
  std::lock_guard lock(mutex_);
  return state_;
}

}  // namespace gazed::serial::testing
