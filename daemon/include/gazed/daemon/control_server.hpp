#pragma once
// The control socket: a Unix stream socket, one JSON object per line each way, lines capped.
// Requests are {"cmd": NAME, ...}; every reply carries "ok" and, when false, "error".
// `watch` is served here: the connection then receives the status object at a rate until it
// closes. Everything else goes to the handler the daemon installs.

#include <utility>  // before Asio: Boost 1.74 with g++ 12 in C++20
#include <boost/asio.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <system_error>

namespace gazed::daemon {

class ControlServer {
 public:
  using Handler = std::function<nlohmann::json(const nlohmann::json& request)>;
  using StatusFn = std::function<nlohmann::json()>;

  struct Settings {
    std::string path;
    unsigned mode = 0660;
    std::size_t max_line_bytes = 65536;
    double max_watch_hz = 50;
    std::size_t max_clients = 16;
  };

  ControlServer(boost::asio::io_context& io, Settings settings, Handler handler, StatusFn status);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  /// Takes the socket path (see claim_path), binds, sets the mode and starts accepting. On
  /// failure error() says why, naming the path (and the process serving it, if one is).
  std::error_code start();
  /// Closes the listener and every connection and removes the socket file.
  void stop();
  /// Why start() failed ("" after a successful start).
  const std::string& error() const { return error_; }
  /// A stale socket file (nobody listening) was found at the path and replaced by start().
  bool replaced_stale() const { return replaced_stale_; }

  class Session;

 private:
  void accept();
  /// Ownership of the path before binding: PATH.lock held with flock(2) for the server's life
  /// (two servers starting at once cannot both pass), then whatever is at PATH: nothing, or a
  /// socket nobody accepts on (stale, unlinked), is taken; a socket someone listens on, or a
  /// file that is not a socket, is refused, never unlinked.
  std::error_code claim_path();
  std::error_code fail(int errnum, const std::string& why);
  friend class Session;
  boost::asio::io_context& io_;
  Settings settings_;
  Handler handler_;
  StatusFn status_;
  boost::asio::local::stream_protocol::acceptor acceptor_;
  std::set<std::shared_ptr<Session>> sessions_;
  bool stopped_ = true;
  bool replaced_stale_ = false;
  int lock_fd_ = -1;
  std::string error_;
};

}  // namespace gazed::daemon
