#pragma once
// A raw client of gazed's control socket for the soak and abuse tests: connect, write bytes,
// read reply lines with a timeout; no gazectl in between, so a test can misbehave on purpose.
#include <nlohmann/json.hpp>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

namespace gazed::soak {

class ControlClient {
 public:
  ControlClient() = default;
  explicit ControlClient(const std::string& path) { connect(path); }
  ~ControlClient() { close(); }
  ControlClient(ControlClient&& o) noexcept : fd_(o.fd_), buffer_(std::move(o.buffer_)) {
    o.fd_ = -1;
  }
  ControlClient& operator=(ControlClient&& o) noexcept {
    if (this != &o) {
      close();
      fd_ = o.fd_;
      buffer_ = std::move(o.buffer_);
      o.fd_ = -1;
    }
    return *this;
  }
  ControlClient(const ControlClient&) = delete;
  ControlClient& operator=(const ControlClient&) = delete;

  /// Connects; false (and errno set) when refused.
  bool connect(const std::string& path) {
    close();
    fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) return false;
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      const int e = errno;
      close();
      errno = e;
      return false;
    }
    return true;
  }
  bool connected() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    buffer_.clear();
  }

  /// Writes every byte (MSG_NOSIGNAL: a closed peer is an error, not SIGPIPE).
  bool send(std::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
  }

  /// The next line (without its LF) within timeout_s; nullopt on timeout, EOF or error.
  std::optional<std::string> read_line(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      if (const auto lf = buffer_.find('\n'); lf != std::string::npos) {
        std::string line = buffer_.substr(0, lf);
        buffer_.erase(0, lf + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (fd_ < 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};  // a timeout of 0 still takes what has arrived
      if (::poll(&p, 1, static_cast<int>(std::max<long long>(0, left.count()))) <= 0)
        return std::nullopt;
      char chunk[65536];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  /// One request, its reply parsed (discarded JSON when none came or it was not JSON).
  nlohmann::json request(const nlohmann::json& req, double timeout_s = 5.0) {
    if (!send(req.dump() + "\n")) return nlohmann::json(nlohmann::json::value_t::discarded);
    const auto line = read_line(timeout_s);
    return line ? nlohmann::json::parse(*line, nullptr, false)
                : nlohmann::json(nlohmann::json::value_t::discarded);
  }

  /// True when the server closed the connection (EOF) within timeout_s; replies before the
  /// EOF are read and dropped.
  bool closed_by_peer(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    char chunk[4096];
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return true;
    }
    return false;
  }

 private:
  int fd_ = -1;
  std::string buffer_;
};

}  // namespace gazed::soak
