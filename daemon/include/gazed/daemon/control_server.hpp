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

  /// Binds (replacing a stale socket file), sets the mode and starts accepting.
  std::error_code start();
  /// Closes the listener and every connection and removes the socket file.
  void stop();

  class Session;

 private:
  void accept();
  friend class Session;
  boost::asio::io_context& io_;
  Settings settings_;
  Handler handler_;
  StatusFn status_;
  boost::asio::local::stream_protocol::acceptor acceptor_;
  std::set<std::shared_ptr<Session>> sessions_;
  bool stopped_ = true;
};

}  // namespace gazed::daemon
