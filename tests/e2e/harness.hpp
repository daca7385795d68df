#pragma once
// End-to-end harness: the real binaries (gazesim-serve, gazed, gazectl) as child processes,
// talking over ptys and the control socket, on the real clock. docs/testing.md says what the
// tests prove and where each bound comes from.
//
// Paths of the binaries come from the build (GAZED_E2E_* compile definitions). Every wait has
// a timeout; a child still running when its Process is destroyed is killed (SIGKILL), so a
// failing test leaves nothing behind.

#include "../common/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace gazed::e2e {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

using test_support::read_text;

/// A folder under /tmp for one test: devices, config, socket, outputs (kept when it failed).
struct TempDir : test_support::TempDir {
  TempDir() : test_support::TempDir("gazed-e2e") {}
};

using test_support::Process;

/// How many times `what` occurs in `text` (a log's messages).
inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// Polls `cond` every 5 ms until it holds or timeout_s passes.
inline bool eventually(double timeout_s, const std::function<bool()>& cond) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (cond()) return true;
    sleep_s(0.005);
  }
  return cond();
}

/// gazesim-serve with its devices in dir/dev. `t()` is the world time as the test sees it:
/// the server's clock starts as it prints its paths, which the test notices within ~5 ms.
class Sim {
 public:
  Sim(const TempDir& dir, std::vector<std::string> args)
      : proc_(make_argv(dir, std::move(args)), dir / "sim.out", dir / "sim.err") {
    // The last line it prints: `motor: PATH`, or `motor.R: PATH` for a line per axis.
    const bool up = eventually(10.0, [&] {
      const std::string o = proc_.out();
      return o.find("motor: ") != std::string::npos || o.find("motor.R: ") != std::string::npos ||
             !proc_.running();
    });
    start_ = Clock::now();
    if (!up || !proc_.running())
      throw std::runtime_error("gazesim-serve did not start: " + proc_.err());
    std::istringstream in(proc_.out());
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("val: ", 0) == 0) val_ = line.substr(5);
      if (line.rfind("motor: ", 0) == 0) motor_ = line.substr(7);
      for (std::size_t i = 0; i < 3; ++i)
        if (line.rfind(std::string("motor.") + "TLR"[i] + ": ", 0) == 0)
          axis_motor_[i] = line.substr(9);
    }
  }
  /// One controller per axis (--motor-lines per-axis): the lines of tilt, left, right.
  bool per_axis() const { return !axis_motor_[0].empty(); }
  const std::array<std::string, 3>& axis_motors() const { return axis_motor_; }
  const std::string& val() const { return val_; }
  const std::string& motor() const { return motor_; }
  double t() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void wait_until(double world_s) const {
    if (const double d = world_s - t(); d > 0) sleep_s(d);
  }
  Process& process() { return proc_; }
  /// Stops the server (SIGTERM) and returns its ground-truth JSON summary (its last stdout line).
  json finish(double timeout_s = 10.0) {
    proc_.signal(SIGTERM);
    const auto rc = proc_.wait(timeout_s);
    EXPECT_EQ(rc, std::optional<int>(0)) << "gazesim-serve: " << proc_.err();
    const std::string out = proc_.out();
    const auto last = out.rfind("\n{");
    const auto j =
        last == std::string::npos ? json() : json::parse(out.substr(last + 1), nullptr, false);
    if (!j.is_object()) {
      ADD_FAILURE() << "no JSON summary from gazesim-serve: " << out;
      return json::object();
    }
    return j;
  }

 private:
  static std::vector<std::string> make_argv(const TempDir& dir, std::vector<std::string> args) {
    std::vector<std::string> argv{GAZED_E2E_SIM, "--dir", dir / "dev", "--status-every", "0.5"};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  Process proc_;
  Clock::time_point start_;
  std::string val_, motor_;
  std::array<std::string, 3> axis_motor_;
};

/// A configuration for the test: the circle's target, the control socket and calibration in
/// the test's folder, and whatever YAML the test adds (top-level sections, merged by the test
/// writing whole sections it needs).
inline std::string write_config(const TempDir& dir, const std::string& extra_yaml,
                                const std::string& name = "gazed.yaml") {
  const std::string path = dir / name;
  std::ofstream out(path, std::ios::trunc);
  out << "control:\n  socket: " << (dir / "control.sock") << "\n"
      << "calibration:\n  path: " << (dir / "calibration.yaml") << "\n"
      << "log:\n  level: info\n  status_interval_s: 0\n"
      << extra_yaml;
  return path;
}

/// gazed on the simulator's ptys.
class Gazed {
 public:
  Gazed(const TempDir& dir, const std::string& config, const Sim& sim)
      : socket_(dir / "control.sock"),
        proc_(argv(config, sim), dir / "gazed.out", dir / "gazed.err") {}
  /// gazed's command line on the simulator's devices (--motor-tilt/left/right for a line per
  /// axis).
  static std::vector<std::string> argv(const std::string& config, const Sim& sim) {
    std::vector<std::string> a{GAZED_E2E_GAZED, "--config", config, "--val-device", sim.val()};
    if (sim.per_axis())
      a.insert(a.end(), {"--motor-tilt", sim.axis_motors()[0], "--motor-left", sim.axis_motors()[1],
                         "--motor-right", sim.axis_motors()[2]});
    else
      a.insert(a.end(), {"--motor-device", sim.motor()});
    return a;
  }
  Process& process() { return proc_; }
  const std::string& socket() const { return socket_; }

  /// `gazectl --socket S --json <args>`: its reply, or nullopt (the failure is reported).
  /// `expect_rc`: gazectl's exit status expected (1: a refused request, the reply still JSON).
  std::optional<json> ctl(const std::vector<std::string>& args, int expect_rc = 0) const {
    static int n = 0;
    const std::string out = socket_ + ".ctl" + std::to_string(++n);
    std::vector<std::string> argv{GAZED_E2E_GAZECTL, "--socket", socket_, "--json"};
    argv.insert(argv.end(), args.begin(), args.end());
    Process p(argv, out, out + ".err");
    const auto rc = p.wait(10.0);
    const std::string text = p.out();
    if (rc != expect_rc) {
      ADD_FAILURE() << "gazectl " << args.at(0) << " exited " << (rc ? std::to_string(*rc) : "late")
                    << ": " << text << p.err();
      return std::nullopt;
    }
    const auto j = json::parse(text, nullptr, false);
    if (j.is_discarded()) {
      ADD_FAILURE() << "gazectl " << args.at(0) << " printed no JSON: " << text;
      return std::nullopt;
    }
    return j;
  }
  json status() const { return ctl({"status"}).value_or(json::object()); }
  std::string state() const { return status().value("state", std::string("?")); }
  /// Waits for the control socket (gazed creates it at start).
  bool wait_socket(double timeout_s = 10.0) {
    return eventually(timeout_s,
                      [&] { return std::filesystem::exists(socket_) || !proc_.running(); }) &&
           proc_.running();
  }
  /// SIGTERM and the exit code (nullopt: still running after timeout_s).
  std::optional<int> terminate(double timeout_s = 5.0) {
    proc_.signal(SIGTERM);
    return proc_.wait(timeout_s);
  }

 private:
  std::string socket_;
  Process proc_;
};

/// One test's run: its folder, the simulator with `sim_args`, gazed on its ptys with the
/// configuration write_config() makes of `yaml`, started (its control socket is there).
struct Rig {
  TempDir dir;
  Sim sim;
  Gazed gazed;
  Rig(std::vector<std::string> sim_args, const std::string& yaml)
      : sim(dir, std::move(sim_args)), gazed(dir, write_config(dir, yaml), sim) {
    if (!gazed.wait_socket())
      throw std::runtime_error("gazed did not start: " + gazed.process().err());
  }
};

/// Sum of the numbers of a JSON object (a counter group).
inline std::uint64_t sum_of(const json& o) {
  std::uint64_t n = 0;
  if (o.is_object())
    for (const auto& [k, v] : o.items())
      if (v.is_number_unsigned() || v.is_number_integer()) n += v.get<std::uint64_t>();
  return n;
}

/// One change of a commanded velocity at the controller (gazesim-serve --command-log).
struct Change {
  double t_s;
  int axis;
  double from, to;
};
inline std::vector<Change> read_command_log(const std::string& path) {
  std::vector<Change> out;
  std::ifstream in(path);
  Change c{};
  while (in >> c.t_s >> c.axis >> c.from >> c.to) out.push_back(c);
  return out;
}
/// The largest |to - from| of the changes in [t0, t1).
inline double largest_step(const std::vector<Change>& log, double t0, double t1) {
  double m = 0;
  for (const auto& c : log)
    if (c.t_s >= t0 && c.t_s < t1) m = std::max(m, std::abs(c.to - c.from));
  return m;
}

}  // namespace gazed::e2e
