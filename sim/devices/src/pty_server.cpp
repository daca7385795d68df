#include "gazed/sim/pty_server.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>

namespace gazed::sim {

PtyServer::PtyServer(const PtyServerConfig& config)
    : config_(config),
      val_((std::filesystem::create_directories(config.dir), config.dir + "/val")),
      motor_(config.dir + "/motor") {
  val_.plug();
  motor_.plug();
  world_ = std::make_unique<DeviceWorld>(config_.world, 0.0);
}

PtyServer::~PtyServer() { stop(); }

void PtyServer::start() {
  stop_ = false;
  thread_ = std::thread([this] { loop(); });
}

void PtyServer::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void PtyServer::run() { loop(); }

WorldStats PtyServer::summary() const {
  std::lock_guard lock(mutex_);
  return world_->summary();
}

std::array<double, 2> PtyServer::last_error_deg() const {
  std::lock_guard lock(mutex_);
  return world_->last_error_deg();
}

double PtyServer::world_time_s() const {
  std::lock_guard lock(mutex_);
  return world_->time_s();
}

namespace {

/// Writes all of `bytes` to a non-blocking master (the pty buffer holds far more than a
/// 9600-baud line carries between two passes); what does not fit is dropped, as on a wire
/// nobody reads.
void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (fd >= 0 && done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
}

}  // namespace

void PtyServer::loop() {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto now_s = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  char buf[4096];
  bool val_was_closed = false;
  while (!stop_) {
    const double t = now_s();
    if (config_.duration_s > 0 && t >= config_.duration_s) break;
    double next;
    {
      std::lock_guard lock(mutex_);
      next = world_->next_event_s();
    }
    // Wake at the next world event (at most 1 ms away: the truth period) or on host bytes.
    const int timeout_ms = std::clamp(static_cast<int>((next - t) * 1000.0), 0, 1);
    pollfd fds[2] = {{val_.master_fd(), POLLIN, 0}, {motor_.master_fd(), POLLIN, 0}};
    ::poll(fds, 2, timeout_ms);
    std::lock_guard lock(mutex_);
    const double t_read = now_s();
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & POLLIN)) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) continue;
      const std::string_view bytes(buf, static_cast<std::size_t>(n));
      if (i == 0)
        world_->host_to_val(t_read, bytes);
      else
        world_->host_to_motor(t_read, bytes);
    }
    world_->advance(now_s());
    if (world_->val_closed() != val_was_closed) {
      val_was_closed = world_->val_closed();
      if (val_was_closed)
        val_.unplug();
      else
        val_.plug();
    }
    for (const Delivery& d : world_->take_val()) write_all(val_.master_fd(), d.bytes);
    for (const Delivery& d : world_->take_motor()) write_all(motor_.master_fd(), d.bytes);
  }
  finished_ = true;
}

}  // namespace gazed::sim
