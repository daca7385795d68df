#pragma once
// The operator's path without the ptys: a real control socket (daemon::ControlServer) whose
// requests go through the daemon's handler (daemon::answer_request: the JSON adapter, then the
// Engine) to the closed loop (the Engine against the simulated devices on the virtual clock,
// sim/loop). The engine is set up as gazed sets it up (daemon::engine_setup: the calibration
// file read, `zero` saving it), so what the head does is read at the simulated controller.
//
// One thread: the rig serves the socket between the loop's steps. A request from the test
// (request()) or from a gazectl child (gazectl(), interactive()) is answered with virtual time
// standing still, unless the run is paced (`pace`: virtual seconds per real second).

#include "../common/process.hpp"
#include "circle_loop.hpp"
#include "gazed/daemon/app.hpp"
#include "gazed/daemon/control_json.hpp"
#include "gazed/daemon/control_server.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/sim/closed_loop.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/socket.h>
#include <sys/un.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gazed::daemon {

using nlohmann::json;
using testing_loops::circle_loop;

/// A folder of its own for a test (socket, calibration, outputs), kept when it failed.
struct RigDir : test_support::TempDir {
  RigDir() : test_support::TempDir("gazed-rig") {}
};

/// What a gazectl child did.
struct CtlRun {
  int rc = -1;  ///< exit status; -1: still running at the timeout (then killed)
  std::string out, err;
  json reply() const { return json::parse(out, nullptr, false); }
};

class SocketRig {
 public:
  /// `calibration_path`: calibration.path (default: calibration.yaml in the folder).
  SocketRig(const RigDir& dir, sim::LoopOptions options, std::string calibration_path = {})
      : dir_(dir), socket_(dir / "control.sock") {
    options.config.control.socket = socket_;
    options.config.calibration.path =
        calibration_path.empty() ? dir / "calibration.yaml" : std::move(calibration_path);
    // As gazed starts its engine (App's constructor).
    const engine::EngineSetup setup =
        engine_setup(options.config, options.world.geometry, calibration_warning_);
    options.calibration_offsets_deg = setup.calibration_offsets_deg;
    options.save_calibration = setup.save_calibration;
    loop_ = std::make_unique<sim::ClosedLoop>(options);
    ControlServer::Settings cs;
    cs.path = socket_;
    cs.mode = static_cast<unsigned>(options.config.control.socket_mode);
    server_ = std::make_unique<ControlServer>(
        io_, cs,
        [this](const json& request) {
          const json reply = answer_request(
              request, loop_->engine(), loop_->now(),
              {[] { return refusal("reload: the socket rig has no configuration file"); },
               [this] { return to_json(loop_->engine().status(loop_->now())); }});
          loop_->flush(loop_->now());  // the engine's writes reach the devices
          return reply;
        },
        [this] { return to_json(loop_->engine().status(loop_->now())); });
    if (const auto ec = server_->start())
      throw std::runtime_error("control socket " + socket_ + ": " + ec.message());
  }
  ~SocketRig() { server_->stop(); }
  SocketRig(const SocketRig&) = delete;
  SocketRig& operator=(const SocketRig&) = delete;

  sim::ClosedLoop& loop() { return *loop_; }
  engine::Engine& engine() { return loop_->engine(); }
  const std::string& socket() const { return socket_; }
  const std::string& calibration_warning() const { return calibration_warning_; }
  /// The angles at the simulated controller: tilt, left, right (deg).
  std::array<double, 3> motor_deg() const {
    const auto& c = loop_->world().controller();
    return {c.angle_deg(drivers::Axis::tilt), c.angle_deg(drivers::Axis::left),
            c.angle_deg(drivers::Axis::right)};
  }

  /// Virtual time to t_s, serving the socket between the loop's steps.
  void run_until(double t_s) {
    loop_->run_until(t_s, [this](double) { io_.poll(); });
    io_.poll();
  }

  /// One request through the socket, as gazectl sends it; the reply (virtual time stands still).
  json request(const json& req) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", socket_.c_str());
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd);
      ADD_FAILURE() << "cannot connect to " << socket_;
      return json();
    }
    const std::string line = req.dump() + "\n";
    EXPECT_EQ(::send(fd, line.data(), line.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(line.size()));
    std::string in;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (in.find('\n') == std::string::npos && std::chrono::steady_clock::now() < end) {
      io_.poll();
      char buf[4096];
      const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) in.append(buf, static_cast<std::size_t>(n));
      if (n == 0) break;
    }
    ::close(fd);
    const json reply = json::parse(in.substr(0, in.find('\n')), nullptr, false);
    EXPECT_FALSE(reply.is_discarded()) << "no JSON reply to " << req.dump() << ": " << in;
    return reply;
  }

  /// Serves the socket (and, when `pace` > 0, runs virtual time at `pace` times the real
  /// clock) until `done` holds or timeout_s of real time pass; false on the timeout.
  bool serve_until(const std::function<bool()>& done, double pace = 0, double timeout_s = 20) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const auto end = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(timeout_s));
    auto last = start;
    while (!done()) {
      if (Clock::now() >= end) return false;
      io_.poll();
      if (pace > 0) {
        const auto now = Clock::now();
        run_until(loop_->now() + pace * std::chrono::duration<double>(now - last).count());
        last = now;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    io_.poll();
    return true;
  }

#ifdef GAZED_GAZECTL  // the gazectl suite's build gives the program's path
  /// `gazectl --socket S <args>` run to its end (stdin /dev/null), serving the socket.
  CtlRun gazectl(const std::vector<std::string>& args, double pace = 0) {
    return gazectl_at(socket_, args, pace);
  }
  /// The same against another socket path (one nobody listens on, say).
  CtlRun gazectl_at(const std::string& socket, const std::vector<std::string>& args,
                    double pace = 0) {
    const std::string out = dir_ / ("ctl" + std::to_string(++runs_));
    std::vector<std::string> argv{GAZED_GAZECTL, "--socket", socket};
    argv.insert(argv.end(), args.begin(), args.end());
    test_support::Process p(argv, out + ".out", out + ".err");
    CtlRun r;
    if (serve_until([&] { return !p.running(); }, pace)) r.rc = p.exit_code().value_or(-1);
    r.out = p.out();
    r.err = p.err();
    return r;
  }
#endif

 private:
  const RigDir& dir_;
  std::string socket_;
  std::string calibration_warning_;
  boost::asio::io_context io_;
  std::unique_ptr<sim::ClosedLoop> loop_;
  std::unique_ptr<ControlServer> server_;
  int runs_ = 0;
};

// --- What the operator tests check against ----------------------------------------------------

/// The circle's target (TR394 7), and one 400 mm beside it: a slew away.
inline const kin::Vec3 kCircleTarget(2140, -170, 805);
inline const kin::Vec3 kFarTarget(2140, 230, 805);
/// The head's angles at the controller follow the aim this closely while stabilizing (gaze
/// error on the circle: rms 0.05 deg, max 0.15 deg, Engine.StartsAimsAndStabilizesOnTheCircle).
constexpr double kTrackDeg = 0.3;
/// A slew (A) ends on its angle to the wire's 0.001 deg.
constexpr double kSlewDeg = 0.0011;

/// The aim (tilt, left, right, deg) at the world's true pose now: what the head should take.
inline std::array<double, 3> aim_now(SocketRig& rig, const kin::Vec3& target) {
  const kin::HeadModel head(rig.loop().options().world.geometry);
  const double t = rig.loop().now();
  const kin::AimResult a = head.aim(rig.loop().world().true_loc(t), target);
  EXPECT_TRUE(a.ok()) << kin::to_string(a.status);
  return {kin::rad_to_deg(a.angles.tilt), kin::rad_to_deg(a.angles.pan_left),
          kin::rad_to_deg(a.angles.pan_right)};
}

inline void expect_near3(const std::array<double, 3>& got, const std::array<double, 3>& want,
                         double tol, const std::string& what) {
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], tol) << what << ", axis " << i;
}

/// A rig on the circle, stabilizing at 10 s.
struct Stabilizing {
  RigDir dir;
  SocketRig rig;
  explicit Stabilizing(sim::LoopOptions o = circle_loop(), std::string calibration_path = {})
      : rig(dir, std::move(o), std::move(calibration_path)) {
    rig.run_until(10.0);
    EXPECT_EQ(rig.engine().phase(), engine::Phase::stabilizing);
  }
};

}  // namespace gazed::daemon
