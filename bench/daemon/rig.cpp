#include "rig.hpp"

#include "gazed/drivers/robotalk.hpp"
#include "gazed/kinematics/loc.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gazed::bench {

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

namespace {

std::runtime_error sys_error(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

// PROTOCOLS.md "Motor controller": limits and the slew rate the simulator uses.
constexpr std::array<double, 3> kAngleLimitDeg{40.0, 60.0, 60.0};  // T, L, R
constexpr double kVelocityLimitDps = 90.0;
constexpr double kSlewDps = 30.0;

void append_reply(const drivers::MotorReply& r, std::string& out) {
  if (const auto line = drivers::encode_motor_reply(r)) out.append(line->view());
}

}  // namespace

// --- PromptController ------------------------------------------------------------------------

void PromptController::advance(double t_s) {
  const double dt = std::max(0.0, t_s - last_s_);
  last_s_ = t_s;
  for (std::size_t i = 0; i < 3; ++i) {
    if (slew_to_deg_[i]) {
      const double step = kSlewDps * dt;
      const double to_go = *slew_to_deg_[i] - angle_deg_[i];
      if (std::abs(to_go) <= step) {
        angle_deg_[i] = *slew_to_deg_[i];
        slew_to_deg_[i].reset();
      } else {
        angle_deg_[i] += std::copysign(step, to_go);
      }
    } else {
      angle_deg_[i] += velocity_dps_[i] * dt;
    }
    if (std::abs(angle_deg_[i]) > kAngleLimitDeg[i]) {  // a limit stops the axis and holds it
      angle_deg_[i] = std::copysign(kAngleLimitDeg[i], angle_deg_[i]);
      velocity_dps_[i] = 0;
    }
  }
}

void PromptController::on_bytes(std::string_view bytes, double t_s, std::string& out) {
  using Kind = drivers::MotorCommand::Kind;
  using Reply = drivers::MotorReply;
  for (char c : bytes) {
    const auto line = decoder_.push(c);
    if (!line) continue;
    ++commands_;
    advance(t_s);
    if (!line->command) {
      append_reply(Reply{Reply::Kind::error_syntax}, out);
      continue;
    }
    const drivers::MotorCommand& cmd = *line->command;
    const std::size_t i = drivers::axis_index(cmd.axis);
    switch (cmd.kind) {
      case Kind::velocity:
        if (std::abs(cmd.value) > kVelocityLimitDps) {
          append_reply(Reply{Reply::Kind::error_range}, out);
          break;
        }
        velocity_dps_[i] = cmd.value;
        slew_to_deg_[i].reset();
        append_reply(Reply{Reply::Kind::ack}, out);
        break;
      case Kind::slew:
        if (std::abs(cmd.value) > kAngleLimitDeg[i]) {
          append_reply(Reply{Reply::Kind::error_range}, out);
          break;
        }
        slew_to_deg_[i] = cmd.value;
        velocity_dps_[i] = 0;
        append_reply(Reply{Reply::Kind::ack}, out);
        break;
      case Kind::position: {
        Reply r{Reply::Kind::position};
        r.axis = cmd.axis;
        r.value = angle_deg_[i];
        append_reply(r, out);
        break;
      }
      case Kind::stop:
        velocity_dps_ = {};
        slew_to_deg_ = {};
        append_reply(Reply{Reply::Kind::ack}, out);
        break;
      case Kind::query: {
        Reply r{Reply::Kind::state};
        r.free_slots = drivers::kMotorBufferSize;
        append_reply(r, out);
        break;
      }
    }
  }
}

// --- FrameSource -----------------------------------------------------------------------------

FrameSource::FrameSource(const std::string& scenario, double rate_hz, int decimals)
    : scenario_(sim::make_scenario(scenario, 1)),
      rate_hz_(rate_hz),
      decimals_(decimals),
      epoch_ns_(monotonic_ns()) {
  if (!scenario_) throw std::runtime_error("unknown scenario " + scenario);
}

std::string FrameSource::frame(std::uint64_t k) const {
  return at(static_cast<double>(k) / rate_hz_);
}

std::string FrameSource::now() const {
  return at(static_cast<double>(monotonic_ns() - epoch_ns_) * 1e-9);
}

std::string FrameSource::at(double t_s) const {
  const sim::ArmPose pose = scenario_->arm(t_s);
  kin::Transform lab_from_tool = kin::Transform::Identity();
  lab_from_tool.linear() = pose.lab_from_tool;
  lab_from_tool.translation() = pose.position_lab;
  drivers::ValSample s;
  s.kind = drivers::ValSample::Kind::compound;
  s.values = kin::loc_from_lab_from_tool(lab_from_tool).to_val();
  const auto line = drivers::encode_robotalk(s, decimals_);
  if (!line)
    throw std::runtime_error("the pose at " + std::to_string(t_s) + " s cannot be encoded");
  return std::string(line->view());
}

// --- Rig -------------------------------------------------------------------------------------

const char* to_string(Program p) { return p == Program::gazed ? "gazed" : "echo"; }

Rig::Rig(RigOptions options) : options_(std::move(options)) {
  starts_.reserve(options_.max_events);
}

Rig::~Rig() {
  if (pid_ > 0) stop();
  stop_motor_ = true;
  if (motor_thread_.joinable()) motor_thread_.join();
  if (val_slave_ >= 0) ::close(val_slave_);
  if (motor_slave_ >= 0) ::close(motor_slave_);
}

void Rig::write_config(const std::string& path) const {
  std::ofstream out(path, std::ios::trunc);
  // The defaults (config/gazed.yaml) except the paths of this run: log level info and the
  // status line every 60 s, as installed. The residual gate is off: it holds a frame it judges
  // off the prediction (a loaded host that reads a frame late makes one) until the next, and
  // the bench measures each frame's own answer (a held frame would count as unanswered).
  out << "# bench_latency: gazed with its defaults on the rig's ptys (--val-device, "
         "--motor-device)\n"
      << "stabilization:\n  mode: predictive\n  residual_gate_deg: 0\n  target_lab_mm: ["
      << sim::kCircleTarget.x() << ", " << sim::kCircleTarget.y() << ", " << sim::kCircleTarget.z()
      << "]\n"
      << "control:\n  socket: " << options_.work_dir << "/gazed.sock\n"
      << "calibration:\n  path: " << options_.work_dir << "/calibration.yaml\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

void Rig::start() {
  val_ = serial::Pty::open();
  motor_ = serial::Pty::open();
  // The rig holds each slave open, raw, so that nothing echoes or hangs up before (or while)
  // the program opens it; it never reads them.
  for (auto [pty, fd] : {std::pair{&*val_, &val_slave_}, std::pair{&*motor_, &motor_slave_}}) {
    *fd = ::open(pty->slave_path().c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (*fd < 0) throw sys_error("open " + pty->slave_path());
    termios tio{};
    if (::tcgetattr(*fd, &tio) != 0) throw sys_error("tcgetattr " + pty->slave_path());
    ::cfmakeraw(&tio);
    if (::tcsetattr(*fd, TCSANOW, &tio) != 0) throw sys_error("tcsetattr " + pty->slave_path());
  }

  std::vector<std::string> args{options_.executable};
  if (options_.program == Program::gazed) {
    const std::string config = options_.work_dir + "/gazed.yaml";
    write_config(config);
    args.insert(args.end(), {"--config", config, "--val-device", val_->slave_path(),
                             "--motor-device", motor_->slave_path()});
  } else {
    args.insert(args.end(), {val_->slave_path(), motor_->slave_path()});
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = log_path();

  pid_ = ::fork();
  if (pid_ < 0) throw sys_error("fork");
  if (pid_ == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (options_.sched_fifo_priority > 0) {
      sched_param p{};
      p.sched_priority = options_.sched_fifo_priority;
      if (::sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
        const char msg[] = "bench_latency: SCHED_FIFO refused\n";
        (void)!::write(2, msg, sizeof msg - 1);
        ::_exit(126);
      }
    }
    ::execv(argv[0], argv.data());
    const char msg[] = "bench_latency: exec failed\n";
    (void)!::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  motor_thread_ = std::thread([this] { motor_loop(); });
}

std::int64_t Rig::send(std::string_view bytes, std::int64_t* before_ns) {
  if (before_ns) *before_ns = monotonic_ns();
  const int fd = val_->master_fd();
  for (;;) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    const std::int64_t t0 = monotonic_ns();
    if (n == static_cast<ssize_t>(bytes.size())) return t0;
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
    } else if (errno != EAGAIN && errno != EINTR) {
      throw sys_error("VAL write");
    }
    // The pty's input queue is full: the program is not reading. Wait for room (counted).
    ++write_stalls_;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, 1000) == 0)
      throw std::runtime_error("VAL write: the program has not read for 1 s");
  }
}

void Rig::motor_loop() {
  const int fd = motor_->master_fd();
  const double t_start = static_cast<double>(monotonic_ns()) * 1e-9;
  PromptController controller(t_start);
  const char tag = options_.program == Program::gazed ? 'V' : 'C';
  const bool answer = options_.program == Program::gazed;
  bool line_start = true;
  char buf[4096];
  std::string replies;
  replies.reserve(4096);
  while (!stop_motor_.load()) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    const std::int64_t t1 = monotonic_ns();
    if (n <= 0) continue;  // EAGAIN, EINTR
    const bool keep = recording_.load(std::memory_order_relaxed);
    bool command = false;
    for (ssize_t i = 0; i < n; ++i) {
      const char c = buf[i];
      if (line_start && c == tag) {
        command_lines_.fetch_add(1, std::memory_order_relaxed);
        if (keep && starts_.size() < starts_.capacity()) starts_.push_back(t1);
        command = true;
      }
      line_start = c == '\r' || c == '\n';
    }
    last_read_ns_.store(t1);
    if (command) last_command_ns_.store(t1);
    if (!answer) continue;
    replies.clear();
    controller.on_bytes(std::string_view(buf, static_cast<std::size_t>(n)),
                        static_cast<double>(t1) * 1e-9, replies);
    std::size_t off = 0;
    while (off < replies.size()) {
      const ssize_t w = ::write(fd, replies.data() + off, replies.size() - off);
      if (w > 0)
        off += static_cast<std::size_t>(w);
      else if (errno != EAGAIN && errno != EINTR)
        break;
    }
  }
}

std::optional<nlohmann::json> Rig::status() const {
  if (options_.program != Program::gazed) return std::nullopt;
  const std::string path = options_.work_dir + "/gazed.sock";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::nullopt;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
  std::optional<nlohmann::json> result;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
    const std::string req = "{\"cmd\":\"status\"}\n";
    if (::write(fd, req.data(), req.size()) == static_cast<ssize_t>(req.size())) {
      std::string reply;
      char buf[8192];
      const std::int64_t deadline = monotonic_ns() + 2'000'000'000;
      while (reply.find('\n') == std::string::npos && monotonic_ns() < deadline) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n <= 0) break;
        reply.append(buf, static_cast<std::size_t>(n));
      }
      auto j = nlohmann::json::parse(reply.substr(0, reply.find('\n')), nullptr, false);
      if (!j.is_discarded()) result = std::move(j);
    }
  }
  ::close(fd);
  return result;
}

bool Rig::alive() const {
  if (pid_ <= 0) return false;
  int st = 0;
  return ::waitpid(pid_, &st, WNOHANG) == 0;
}

int Rig::stop() {
  int status = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    const std::int64_t deadline = monotonic_ns() + 2'000'000'000;
    for (;;) {
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_ || r < 0) break;
      if (monotonic_ns() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      ::usleep(5000);
    }
    pid_ = -1;
  }
  stop_motor_ = true;
  if (motor_thread_.joinable()) motor_thread_.join();
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// --- /proc -----------------------------------------------------------------------------------

std::optional<double> process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(s.substr(close + 2));
  std::string f;
  unsigned long long utime = 0, stime = 0;
  // Fields after the name start at 3 (state); utime is 14, stime 15 (proc(5)).
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stoull(f);
    if (i == 15) stime = std::stoull(f);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

std::optional<long> process_rss_kb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return std::nullopt;
}

// --- Pacer -----------------------------------------------------------------------------------

Pacer::Pacer(double rate_hz) : start_ns_(monotonic_ns()), period_ns_(1e9 / rate_hz) {}

void Pacer::wait_next() {
  const auto due =
      start_ns_ + static_cast<std::int64_t>(std::llround(static_cast<double>(k_) * period_ns_));
  ++k_;
  timespec ts{};
  ts.tv_sec = due / 1'000'000'000;
  ts.tv_nsec = due % 1'000'000'000;
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  // Woken more than a period late (a busy machine): the slots missed are skipped rather than
  // sent in a burst, which no serial line could carry.
  const double behind = static_cast<double>(monotonic_ns() - start_ns_) / period_ns_;
  if (behind > static_cast<double>(k_) + 1.0) {
    ++late_;
    k_ = static_cast<std::uint64_t>(std::ceil(behind));
  }
}

double Pacer::now_s() const { return static_cast<double>(monotonic_ns() - start_ns_) * 1e-9; }

}  // namespace gazed::bench
