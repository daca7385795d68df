#include "gazed/daemon/control_server.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <deque>

namespace gazed::daemon {

namespace asio = boost::asio;
using local = asio::local::stream_protocol;

class ControlServer::Session : public std::enable_shared_from_this<ControlServer::Session> {
 public:
  Session(ControlServer& server, local::socket socket)
      : server_(server), socket_(std::move(socket)), watch_timer_(server.io_) {}

  void start() { read(); }

  /// Answers once with an error and closes.
  void reject(const std::string& why) {
    closing_after_write_ = true;
    send({{"ok", false}, {"error", why}});
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    watch_timer_.cancel();
    socket_.shutdown(local::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

 private:
  void finish() {
    close();
    server_.sessions_.erase(shared_from_this());
  }

  void read() {
    auto self = shared_from_this();
    asio::async_read_until(
        socket_, asio::dynamic_buffer(input_, server_.settings_.max_line_bytes), '\n',
        [this, self](boost::system::error_code ec, std::size_t n) {
          if (closed_) return;
          if (ec == asio::error::not_found) {  // the line outgrew the cap
            send({{"ok", false},
                  {"error", "request line longer than " +
                                std::to_string(server_.settings_.max_line_bytes) + " bytes"}});
            closing_after_write_ = true;
            return;
          }
          if (ec) return finish();
          std::string line = input_.substr(0, n - 1);
          input_.erase(0, n);
          if (!line.empty() && line.back() == '\r') line.pop_back();
          if (!line.empty()) handle(line);
          read();
        });
  }

  void handle(const std::string& line) {
    nlohmann::json request = nlohmann::json::parse(line, nullptr, false);
    if (request.is_discarded() || !request.is_object()) {
      send({{"ok", false}, {"error", "request is not a JSON object"}});
      return;
    }
    const auto cmd = request.find("cmd");
    if (cmd == request.end() || !cmd->is_string()) {
      send({{"ok", false}, {"error", "request has no string \"cmd\""}});
      return;
    }
    if (*cmd == "watch") {
      double hz = 2.0;
      if (auto r = request.find("rate_hz"); r != request.end()) {
        if (!r->is_number() || !(r->get<double>() > 0) ||
            r->get<double>() > server_.settings_.max_watch_hz) {
          send({{"ok", false},
                {"error", "watch: rate_hz must be a number in (0, " +
                              std::to_string(server_.settings_.max_watch_hz) + "]"}});
          return;
        }
        hz = r->get<double>();
      }
      watch_period_ = std::chrono::nanoseconds(static_cast<long long>(1e9 / hz));
      watch_timer_.expires_after(std::chrono::nanoseconds(0));
      watch();
      return;
    }
    send(server_.handler_(request));
  }

  void watch() {
    auto self = shared_from_this();
    watch_timer_.async_wait([this, self](boost::system::error_code ec) {
      if (ec || closed_) return;
      // Drop a tick rather than queue without bound behind a slow reader.
      if (outbox_.size() < 4) {
        nlohmann::json status = server_.status_();
        status["ok"] = true;
        send(status);
      }
      watch_timer_.expires_at(watch_timer_.expiry() + watch_period_);
      watch();
    });
  }

  void send(const nlohmann::json& reply) {
    outbox_.push_back(reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    if (outbox_.size() == 1) write();
  }

  void write() {
    auto self = shared_from_this();
    asio::async_write(socket_, asio::buffer(outbox_.front()),
                      [this, self](boost::system::error_code ec, std::size_t) {
                        if (closed_) return;
                        if (ec) return finish();
                        outbox_.pop_front();
                        if (!outbox_.empty()) return write();
                        if (closing_after_write_) finish();
                      });
  }

  ControlServer& server_;
  local::socket socket_;
  asio::steady_timer watch_timer_;
  std::chrono::nanoseconds watch_period_{0};
  std::string input_;
  std::deque<std::string> outbox_;
  bool closed_ = false;
  bool closing_after_write_ = false;
};

ControlServer::ControlServer(asio::io_context& io, Settings settings, Handler handler, StatusFn status)
    : io_(io), settings_(std::move(settings)), handler_(std::move(handler)),
      status_(std::move(status)), acceptor_(io) {}

ControlServer::~ControlServer() { stop(); }

std::error_code ControlServer::start() {
  boost::system::error_code ec;
  ::unlink(settings_.path.c_str());  // a stale socket from an earlier run
  const local::endpoint endpoint(settings_.path);
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec && ::chmod(settings_.path.c_str(), settings_.mode) != 0)
    ec.assign(errno, boost::system::system_category());
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    return std::error_code(ec.value(), std::system_category());
  }
  stopped_ = false;
  accept();
  return {};
}

void ControlServer::accept() {
  acceptor_.async_accept([this](boost::system::error_code ec, local::socket socket) {
    if (stopped_) return;
    if (!ec) {
      auto session = std::make_shared<Session>(*this, std::move(socket));
      sessions_.insert(session);
      if (sessions_.size() > settings_.max_clients)
        session->reject("too many control clients (at most " +
                        std::to_string(settings_.max_clients) + ")");
      else
        session->start();
    }
    accept();
  });
}

void ControlServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  for (const auto& s : std::set<std::shared_ptr<Session>>(sessions_)) s->close();
  sessions_.clear();
  ::unlink(settings_.path.c_str());
}

}  // namespace gazed::daemon
