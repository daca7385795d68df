#include "gazed/sim/pty_server.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace gazed::sim {

namespace {

/// Raw mode on a new pty (through its master) before anyone opens the slave: a new pty echoes
/// (ECHO, ONLCR), so until the daemon opens the slave and sets raw mode itself, every frame VAL
/// wrote came back to the simulator as if the daemon had sent it (and into a --record capture).
void make_raw(int master_fd) {
  termios t{};
  if (master_fd < 0 || ::tcgetattr(master_fd, &t) != 0) return;
  ::cfmakeraw(&t);
  ::tcsetattr(master_fd, TCSANOW, &t);
}

}  // namespace

PtyServer::PtyServer(const PtyServerConfig& config)
    : config_(config),
      val_((std::filesystem::create_directories(config.dir), config.dir + "/val")) {
  const bool per_axis = config_.world.motor_per_axis;
  for (std::size_t i = 1; i <= (per_axis ? 3u : 1u); ++i)
    motors_.push_back(std::make_unique<serial::PtyDevice>(
        config.dir + "/" + std::string(drivers::name(drivers::capture_port_of(i, per_axis)))));
  if (!config_.record_path.empty()) {
    record_file_.open(config_.record_path, std::ios::trunc);
    if (!record_file_)
      throw std::runtime_error("--record " + config_.record_path + ": cannot be written");
    recorder_ = std::make_unique<drivers::CaptureWriter>(record_file_);
    if (auto err = recorder_->begin(config_.record_header, 0.0))
      throw std::runtime_error("--record " + config_.record_path + ": " + *err);
  }
  val_.plug();
  make_raw(val_.master_fd());
  for (auto& m : motors_) {
    m->plug();
    make_raw(m->master_fd());
  }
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

std::vector<CommandChange> PtyServer::command_log() const {
  std::lock_guard lock(mutex_);
  return world_->command_log();
}

std::string PtyServer::record_error() const {
  std::lock_guard lock(mutex_);
  return record_error_;
}

namespace {

/// Writes all of `bytes` to a non-blocking master (the pty buffer holds far more than a
/// 9600-baud line carries between two passes); what does not fit is dropped, as on a wire
/// nobody reads. Returns the bytes written.
std::size_t write_all(int fd, const std::string& bytes) {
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
  return done;
}

}  // namespace

void PtyServer::record(double t_s, drivers::CapturePort port, drivers::CaptureDirection dir,
                       std::string_view bytes) {
  if (!recorder_ || !record_error_.empty()) return;
  if (auto err = recorder_->record(t_s, port, dir, bytes)) record_error_ = *err;
}

void PtyServer::loop() {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto now_s = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
  char buf[4096];
  bool val_was_closed = false;
  std::vector<bool> motor_was_closed(motors_.size(), false);
  // fds and ports: 0 VAL, then the motor lines.
  const std::size_t n_fds = 1 + motors_.size();
  const bool per_axis = motors_.size() > 1;
  const auto device = [&](std::size_t i) -> serial::PtyDevice& {
    return i == 0 ? val_ : *motors_[i - 1];
  };
  // A master whose slave nobody has open polls as POLLHUP at once, every time: such a line is
  // left out of the poll for 5 ms at a time (its bytes then wait at most that long; no daemon
  // is reading them anyway).
  double hup_until_s[4] = {0, 0, 0, 0};
  while (!stop_) {
    const double t = now_s();
    if (config_.duration_s > 0 && t >= config_.duration_s) break;
    double next;
    {
      std::lock_guard lock(mutex_);
      next = world_->next_output_s();
    }
    // Wake at the next output of the world (a frame, a reply; the truth samples between are
    // taken by the next advance) or on host bytes, to the microsecond. (Waking for every 1 ms
    // truth sample with a millisecond timeout rounded down to 0 was a busy loop: half a core
    // taken from the daemon under test on a 2-core machine.) At most 10 ms, for the clock.
    const double wait_s = std::clamp(next - t, 0.0, 0.010);
    const timespec timeout{0, static_cast<long>(wait_s * 1e9)};
    pollfd fds[4];
    for (std::size_t i = 0; i < n_fds; ++i)
      fds[i] = {t < hup_until_s[i] ? -1 : device(i).master_fd(), POLLIN, 0};
    ::ppoll(fds, n_fds, &timeout, nullptr);
    std::lock_guard lock(mutex_);
    const double t_read = now_s();
    for (std::size_t i = 0; i < n_fds; ++i) {
      if (fds[i].fd >= 0 && (fds[i].revents & POLLHUP) && !(fds[i].revents & POLLIN))
        hup_until_s[i] = t_read + 0.005;
      if (fds[i].fd < 0 || !(fds[i].revents & POLLIN)) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n <= 0) {  // EIO: the daemon closed the slave (POLLIN with POLLHUP); as above
        hup_until_s[i] = t_read + 0.005;
        continue;
      }
      const std::string_view bytes(buf, static_cast<std::size_t>(n));
      record(t_read, drivers::capture_port_of(i, per_axis), drivers::CaptureDirection::tx, bytes);
      if (i == 0)
        world_->host_to_val(t_read, bytes);
      else
        world_->host_to_motor(i - 1, t_read, bytes);
    }
    world_->advance(now_s());
    if (world_->val_closed() != val_was_closed) {
      val_was_closed = world_->val_closed();
      if (val_was_closed)
        val_.unplug();
      else {
        val_.plug();
        make_raw(val_.master_fd());
      }
    }
    for (std::size_t i = 0; i < motors_.size(); ++i) {  // a motor line unplugged or back
      if (world_->motor_closed(i) == motor_was_closed[i]) continue;
      motor_was_closed[i] = world_->motor_closed(i);
      if (motor_was_closed[i]) {
        motors_[i]->unplug();
      } else {
        motors_[i]->plug();
        make_raw(motors_[i]->master_fd());
      }
    }
    const double t_write = now_s();
    for (const Delivery& d : world_->take_val())
      record(t_write, drivers::CapturePort::val, drivers::CaptureDirection::rx,
             std::string_view(d.bytes).substr(0, write_all(val_.master_fd(), d.bytes)));
    for (std::size_t i = 0; i < motors_.size(); ++i)
      for (const Delivery& d : world_->take_motor(i))
        record(t_write, drivers::capture_port_of(i + 1, per_axis), drivers::CaptureDirection::rx,
               std::string_view(d.bytes).substr(0, write_all(motors_[i]->master_fd(), d.bytes)));
  }
  if (recorder_) record_file_.flush();
  finished_ = true;
}

}  // namespace gazed::sim
