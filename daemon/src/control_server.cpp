#include "gazed/daemon/control_server.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>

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

ControlServer::ControlServer(asio::io_context& io, Settings settings, Handler handler,
                             StatusFn status)
    : io_(io),
      settings_(std::move(settings)),
      handler_(std::move(handler)),
      status_(std::move(status)),
      acceptor_(io) {}

ControlServer::~ControlServer() { stop(); }

namespace {

/// "pid 1234, gazed" for the process at the other end of a connected Unix socket (SO_PEERCRED);
/// "" when the kernel does not say.
std::string peer_description(int fd) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0 || cred.pid <= 0) return {};
  std::string out = "pid " + std::to_string(cred.pid);
  std::ifstream comm("/proc/" + std::to_string(cred.pid) + "/comm");
  if (std::string name; std::getline(comm, name) && !name.empty()) out += ", " + name;
  return out;
}

enum class Probe { listening, stale, error };

/// Connects to the socket at `path` without blocking: accepted (or the backlog full: EAGAIN)
/// means someone listens; ECONNREFUSED means a stale file. `who` gets the listener's pid.
Probe probe(const std::string& path, std::string& who, int& err) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    err = errno;
    return Probe::error;
  }
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), std::min(path.size(), sizeof addr.sun_path - 1));
  Probe result = Probe::error;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0 ||
      errno == EAGAIN || errno == EINPROGRESS) {
    who = peer_description(fd);
    result = Probe::listening;
  } else if (errno == ECONNREFUSED) {
    result = Probe::stale;
  } else {
    err = errno;
  }
  ::close(fd);
  return result;
}

}  // namespace

std::error_code ControlServer::fail(int errnum, const std::string& why) {
  error_ = settings_.path + ": " + why;
  return {errnum, std::system_category()};
}

std::error_code ControlServer::claim_path() {
  const std::string& path = settings_.path;
  if (path.empty() || path.size() >= sizeof(sockaddr_un::sun_path))
    return fail(ENAMETOOLONG, "a Unix socket path must be 1 to " +
                                  std::to_string(sizeof(sockaddr_un::sun_path) - 1) + " bytes");
  if (lock_fd_ < 0) {
    const std::string lock_path = path + ".lock";
    const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) return fail(errno, "cannot create " + lock_path + ": " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd);
      std::string who;
      int ignored = 0;
      probe(path, who, ignored);
      return fail(e == EWOULDBLOCK ? EADDRINUSE : e, "another gazed is serving this socket" +
                                                         (who.empty() ? "" : " (" + who + ")") +
                                                         " and holds " + lock_path +
                                                         ": not taken over; stop it, or give this "
                                                         "instance its own control.socket");
    }
    lock_fd_ = fd;
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return {};
    return fail(errno, std::string("cannot examine: ") + std::strerror(errno));
  }
  if (!S_ISSOCK(st.st_mode))
    return fail(EEXIST,
                "exists and is not a socket: not replaced (remove it, or choose another "
                "control.socket)");
  std::string who;
  int err = 0;
  switch (probe(path, who, err)) {
    case Probe::listening:
      return fail(EADDRINUSE, "another process is listening on this socket" +
                                  (who.empty() ? "" : " (" + who + ")") +
                                  ": not taken over; stop it, or give this instance its own "
                                  "control.socket");
    case Probe::stale:
      if (::unlink(path.c_str()) != 0 && errno != ENOENT)
        return fail(errno, std::string("cannot remove the stale socket: ") + std::strerror(errno));
      replaced_stale_ = true;
      return {};
    case Probe::error: break;
  }
  return fail(err, std::string("cannot tell whether the socket is in use: ") + std::strerror(err));
}

std::error_code ControlServer::start() {
  error_.clear();
  replaced_stale_ = false;
  if (auto e = claim_path()) {
    stop();
    return e;
  }
  boost::system::error_code ec;
  const local::endpoint endpoint(settings_.path);
  acceptor_.open(endpoint.protocol(), ec);
  if (!ec) acceptor_.bind(endpoint, ec);
  if (!ec && ::chmod(settings_.path.c_str(), settings_.mode) != 0)
    ec.assign(errno, boost::system::system_category());
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    stop();  // releases the lock
    return fail(ec.value(), ec.message());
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
  if (!stopped_) {
    stopped_ = true;
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    for (const auto& s : std::set<std::shared_ptr<Session>>(sessions_)) s->close();
    sessions_.clear();
    ::unlink(settings_.path.c_str());
  }
  // The lock goes with the descriptor; its file stays (unlinking it would let a server that
  // opened it just before lock a file nobody else sees).
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
}

}  // namespace gazed::daemon
