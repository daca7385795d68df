// Real time (docs/replay.md "Real time"): two ptys standing in for VAL and the motor
// controller, the gazed binary on them, the capture's rx records written at their stamps and
// what gazed writes read back and stamped.

#include "gazed/replay/replay.hpp"
#include "gazed/serial/pty.hpp"

#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace gazed::replay {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/gazereplay-XXXXXX";
    if (!::mkdtemp(tmpl.data()))
      throw std::runtime_error("mkdtemp: " + std::string(std::strerror(errno)));
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// The configuration with the paths a replay must not share with anyone replaced: the control
/// socket, the capture, the calibration (absent: offsets 0 as in a fresh install).
std::string private_config(const std::string& path, const TempDir& dir) {
  YAML::Node root = YAML::LoadFile(path);
  root["control"]["socket"] = dir.path() + "/gazed.sock";
  root["record"]["path"] = dir.path() + "/replay.gazecap";
  root["calibration"]["path"] = dir.path() + "/calibration.yaml";
  if (root["head"] && root["head"]["profile"]) {
    const fs::path p(root["head"]["profile"].as<std::string>());
    const fs::path beside = fs::path(path).parent_path() / p;
    if (p.is_relative() && fs::exists(beside))
      root["head"]["profile"] = fs::absolute(beside).string();
  }
  const std::string out = dir.path() + "/config.yaml";
  std::ofstream f(out);
  f << root << "\n";
  if (!f) throw std::runtime_error("cannot write " + out);
  return out;
}

void write_all(int fd, std::string_view bytes) {
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n > 0) {
      bytes.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) return;  // hung up: gazed closed the line
    if (Clock::now() > deadline) return;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

}  // namespace

std::vector<TimedChunk> replay_realtime(const Input& input, const RealtimeOptions& options,
                                        const Progress& progress) {
  TempDir dir;
  const std::string config = private_config(options.config_path, dir);
  // ptys[0] VAL, then the motor line(s): `motor`, or motor.T, motor.L, motor.R when the
  // capture has a line per axis (gazed then gets --motor-tilt/left/right).
  bool per_axis = false;
  for (const auto& r : input.capture.records)
    per_axis |= drivers::is_motor_port(r.port) && r.port != drivers::CapturePort::motor;
  std::vector<std::unique_ptr<serial::PtyDevice>> ptys;
  ptys.push_back(std::make_unique<serial::PtyDevice>(dir.path() + "/val"));
  for (std::size_t p = 1; p <= (per_axis ? 3u : 1u); ++p)
    ptys.push_back(std::make_unique<serial::PtyDevice>(
        dir.path() + "/" + std::string(drivers::name(drivers::capture_port_of(p, per_axis)))));
  for (auto& d : ptys) d->plug();
  serial::PtyDevice& val = *ptys[0];
  const auto pty_of = [&](drivers::CapturePort port) -> serial::PtyDevice& {
    return *ptys[std::min(drivers::capture_port_number(port), ptys.size() - 1)];
  };
  const std::string log_path = dir.path() + "/gazed.log";

  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    if (!options.verbose) {
      const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
    }
    std::vector<std::string> args{options.gazed, "--config", config, "--val-device", val.link()};
    if (per_axis)
      args.insert(args.end(), {"--motor-tilt", ptys[1]->link(), "--motor-left", ptys[2]->link(),
                               "--motor-right", ptys[3]->link()});
    else
      args.insert(args.end(), {"--motor-device", ptys[1]->link()});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(options.gazed.c_str(), argv.data());
    std::fprintf(stderr, "gazereplay: cannot run %s: %s\n", options.gazed.c_str(),
                 std::strerror(errno));
    ::_exit(127);
  }
  int status = 0;
  bool exited = false;
  const auto reap = [&](bool wait) {
    if (exited) return;
    if (::waitpid(pid, &status, wait ? 0 : WNOHANG) == pid) exited = true;
  };
  const auto fail = [&](const std::string& why) {
    if (!exited) {
      ::kill(pid, SIGKILL);
      reap(true);
    }
    std::ifstream l(log_path);
    std::ostringstream s;
    s << l.rdbuf();
    throw std::runtime_error(why + (s.str().empty() ? "" : "\ngazed's log:\n" + s.str()));
  };

  std::vector<TimedChunk> out;
  Clock::time_point origin{};
  bool aligned = false;
  // The first motor tx of the capture: gazed writes S the moment it opens the motor line; the
  // replay's clock is set so that its first motor write lands at the same capture time.
  double first_motor_tx = 0;
  for (const auto& r : input.capture.records)
    if (drivers::is_motor_port(r.port) && r.dir == drivers::CaptureDirection::tx) {
      first_motor_tx = r.t_s;
      break;
    }

  char buf[4096];
  // Reads whatever gazed wrote, until `until` (wall clock).
  const auto pump = [&](Clock::time_point until) {
    while (true) {
      reap(false);
      pollfd fds[4];
      const nfds_t nfds = ptys.size();
      for (std::size_t i = 0; i < nfds; ++i) fds[i] = {ptys[i]->master_fd(), POLLIN, 0};
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
      const int n = ::poll(fds, nfds,
                           static_cast<int>(std::max<long long>(0, std::min<long long>(left, 50))));
      if (n > 0) {
        for (std::size_t i = 0; i < nfds; ++i) {
          if (fds[i].fd < 0 || !(fds[i].revents & POLLIN)) continue;
          const ssize_t k = ::read(fds[i].fd, buf, sizeof buf);
          if (k <= 0) continue;
          const auto now = Clock::now();
          const auto port = drivers::capture_port_of(i, per_axis);
          if (!aligned && drivers::is_motor_port(port)) {
            aligned = true;
            origin = now - std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(first_motor_tx));
          }
          out.push_back(TimedChunk{aligned ? since(origin, now) : 0.0, port,
                                   std::string(buf, static_cast<std::size_t>(k))});
        }
      }
      if (exited || Clock::now() >= until) return;
      if (n == 0 && Clock::now() >= until) return;
    }
  };

  const auto t_start = Clock::now();
  while (!aligned) {
    pump(Clock::now() + std::chrono::milliseconds(20));
    if (exited)
      fail("gazed exited before it opened the motor line (status " + std::to_string(status) + ")");
    if (since(t_start, Clock::now()) > options.startup_timeout_s)
      fail("gazed wrote nothing to the motor line within " +
           std::to_string(options.startup_timeout_s) + " s");
  }
  const auto wall = [&](double t) {
    return origin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
  };

  bool stopped = false;
  const std::vector<Step> steps = input.steps();
  auto next_report = Clock::now();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    double when = s.t_s;
    // A device plugged back in shortly before gazed's reopening succeeded (the retry that
    // found it is gazed's own: its backoff runs from the loss, as in the live run).
    if (s.event && s.event->kind == drivers::CaptureEventKind::up && s.event->port == 0)
      when = std::max(0.0, when - 0.02);
    pump(wall(when));
    // After the capture's shutdown gazed stops once its S is answered; what the capture holds
    // after that (a VAL frame already on its way) has nobody to read it.
    if (exited && stopped) break;
    if (exited)
      fail("gazed exited at " + std::to_string(since(origin, Clock::now())) + " s of the capture");
    if (s.record) {
      write_all(pty_of(s.record->port).master_fd(), s.record->bytes);
    } else {
      const drivers::CaptureEvent& e = *s.event;
      if (e.kind == drivers::CaptureEventKind::tick) {
        // gazed's own timer ticks it.
      } else if (e.kind == drivers::CaptureEventKind::shutdown) {
        ::kill(pid, SIGTERM);
        stopped = true;
      } else if (e.port < ptys.size() && e.kind == drivers::CaptureEventKind::down) {
        ptys[e.port]->unplug();
      } else if (e.port < ptys.size() && e.kind == drivers::CaptureEventKind::up &&
                 !ptys[e.port]->plugged()) {
        ptys[e.port]->plug();
      }
    }
    if (progress.report && Clock::now() >= next_report) {
      progress.report(s.t_s, input.end_s);
      next_report = Clock::now() + std::chrono::milliseconds(250);
    }
  }
  pump(wall(input.end_s));
  if (!stopped) ::kill(pid, SIGTERM);
  const auto give_up = Clock::now() + std::chrono::seconds(3);
  while (!exited && Clock::now() < give_up)
    pump(std::min(give_up, Clock::now() + std::chrono::milliseconds(50)));
  if (!exited) fail("gazed did not exit within 3 s of SIGTERM");
  if (progress.report) progress.report(input.end_s, input.end_s);
  return out;
}

}  // namespace gazed::replay
