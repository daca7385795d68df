#pragma once
// A fake service manager for the tests: the datagram socket $NOTIFY_SOCKET names (sd_notify(3)
// sends one datagram per call), bound by the test, each message kept with its arrival time.

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace gazed::service_test {

using Clock = std::chrono::steady_clock;

struct Message {
  std::string text;
  Clock::time_point at;
};

class NotifyListener {
 public:
  explicit NotifyListener(std::string path) : path_(std::move(path)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path_.size() >= sizeof addr.sun_path) throw std::runtime_error("path too long: " + path_);
    std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
    ::unlink(path_.c_str());
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error("bind " + path_ + ": " + std::strerror(errno));
  }
  ~NotifyListener() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  NotifyListener(const NotifyListener&) = delete;
  NotifyListener& operator=(const NotifyListener&) = delete;
  const std::string& path() const { return path_; }

  /// The next datagram, waiting up to timeout_s; nullopt when none came.
  std::optional<Message> next(double timeout_s) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) return std::nullopt;
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n < 0) return std::nullopt;
    return Message{std::string(buf, static_cast<std::size_t>(n)), Clock::now()};
  }
  /// The next datagram that is not "WATCHDOG=1" (those are counted apart).
  std::optional<Message> next_non_watchdog(double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      const double left = std::chrono::duration<double>(end - Clock::now()).count();
      if (left <= 0) return std::nullopt;
      auto m = next(left);
      if (!m || m->text != "WATCHDOG=1") return m;
    }
  }
  /// Every datagram of the next `seconds`.
  std::vector<Message> collect(double seconds) {
    std::vector<Message> out;
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (true) {
      const double left = std::chrono::duration<double>(end - Clock::now()).count();
      if (left <= 0) break;
      if (auto m = next(left)) out.push_back(*m);
    }
    return out;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace gazed::service_test
