// The gazectl program against the socket rig (socket_rig.hpp): its text and --json output, a
// refused request, a daemon that is not there, a socket it may not use, and the interactive
// jog (TR394 6.2's eyejoy) driven through a pty, its result checked at the simulated
// controller and in the calibration file.
#include "socket_rig.hpp"

#include "gazed/config/calibration.hpp"

#include <fcntl.h>
#include <grp.h>
#include <pty.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>

#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gazed::daemon {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string f3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

TEST(Gazectl, StatusPrintsItsTableAndJsonTheReplyAsItIs) {
  Stabilizing s;
  const CtlRun text = s.rig.gazectl({"status"});
  EXPECT_EQ(text.rc, 0) << text.err;
  EXPECT_THAT(text.out, StartsWith("  state        stabilizing (predictive) - on target"));
  EXPECT_THAT(text.out, HasSubstr("\n  head         tilt "));
  EXPECT_THAT(text.out, HasSubstr("\n  line motor   "));
  const CtlRun as_json = s.rig.gazectl({"--json", "status"});
  EXPECT_EQ(as_json.rc, 0);
  const json j = as_json.reply();
  ASSERT_TRUE(j.is_object()) << as_json.out;
  EXPECT_TRUE(j["ok"]);
  EXPECT_EQ(j["state"], "stabilizing");
  EXPECT_EQ(j["target_lab_mm"], json({2140, -170, 805}));
  EXPECT_EQ(as_json.out.back(), '\n');
  EXPECT_EQ(std::count(as_json.out.begin(), as_json.out.end(), '\n'), 1) << "one line";
}

TEST(Gazectl, ADryRunPrintsTheAnglesTheirRangesAndThatNothingMoved) {
  Stabilizing s;
  const CtlRun j = s.rig.gazectl({"--json", "target", "2140", "230", "805", "--dry-run"});
  ASSERT_EQ(j.rc, 0) << j.err;
  const json a = j.reply()["angles_deg"];
  const CtlRun t = s.rig.gazectl({"target", "2140", "230", "805", "--dry-run"});
  EXPECT_EQ(t.rc, 0) << t.err;
  // Virtual time stood still: the same judgement, in words.
  EXPECT_EQ(t.out, "  angles       tilt " + f3(a["tilt"].get<double>()) + "°  left " +
                       f3(a["pan_left"].get<double>()) + "°  right " +
                       f3(a["pan_right"].get<double>()) +
                       "°\n"
                       "  in range     tilt yes  left yes  right yes\n"
                       "  reachable    yes\n"
                       "  (dry run: nothing moved)\n");
  EXPECT_EQ(s.rig.request({{"cmd", "status"}})["target_lab_mm"], json({2140, -170, 805}));
}

TEST(Gazectl, ARefusalGoesToStderrWithExit1AndJsonStillPrintsIt) {
  Stabilizing s;
  const CtlRun t = s.rig.gazectl({"target", "0", "0", "0"});
  EXPECT_EQ(t.rc, 1);
  EXPECT_EQ(t.out, "");
  EXPECT_EQ(t.err, "gazectl: gazed refused: target refused: target behind the head\n");
  const CtlRun j = s.rig.gazectl({"--json", "resume"});
  EXPECT_EQ(j.rc, 1);
  EXPECT_EQ(j.reply(), json({{"ok", false}, {"error", "resume: not holding (state stabilizing)"}}));
}

TEST(Gazectl, EachCommandPrintsWhatGazedDidAndTheHeadDoesIt) {
  Stabilizing s;
  const CtlRun v = s.rig.gazectl({"target", "2140", "230", "805", "--velocity", "0", "-20", "10"});
  EXPECT_EQ(v.rc, 0) << v.err;
  EXPECT_THAT(v.out, HasSubstr("  reachable    yes\n"));
  EXPECT_EQ(s.rig.request({{"cmd", "status"}})["target_velocity_lab_mm_s"], json({0, -20, 10}));
  EXPECT_EQ(s.rig.gazectl({"mode", "differencing"}).out, "mode differencing\n");
  EXPECT_EQ(s.rig.gazectl({"hold"}).out, "holding: motors stopped\n");
  EXPECT_EQ(s.rig.gazectl({"resume"}).out, "re-aiming at the target\n");
  // The jog of issue 12: the reply names the limit the head stops at, not 999999982 deg.
  const CtlRun jog = s.rig.gazectl({"jog", "tilt", "1e9"});
  EXPECT_EQ(jog.rc, 0) << jog.err;
  EXPECT_THAT(jog.out, StartsWith("tilt slewing to 40.000 deg (the axis limit: "));
  EXPECT_THAT(jog.out, HasSubstr(" deg asked is beyond it), holding\n"));
  s.rig.run_until(14.0);
  EXPECT_NEAR(s.rig.motor_deg()[0], 40.0, kSlewDeg);
  EXPECT_EQ(s.rig.gazectl({"parallel"}).out,
            "slewing to parallel and level: tilt 0.000 deg left 0.000 deg right 0.000 deg, "
            "holding\n");
  s.rig.run_until(17.0);
  expect_near3(s.rig.motor_deg(), {0, 0, 0}, kSlewDeg, "parallel and level");
  const CtlRun zero = s.rig.gazectl({"zero"});
  EXPECT_EQ(zero.rc, 0) << zero.err;
  EXPECT_THAT(zero.out, StartsWith("calibration saved: offsets tilt "));
}

TEST(Gazectl, WatchPrintsOneLinePerUpdateWithTheStabilizersError) {
  Stabilizing s;
  const std::string out = s.dir.path() + "/watch.out";
  test_support::Process p({GAZED_GAZECTL, "--socket", s.rig.socket(), "watch", "--rate", "20"}, out,
                          out + ".err");
  const auto lines = [&] {
    const std::string text = p.out();
    return std::count(text.begin(), text.end(), '\n');
  };
  // Served at the real clock's pace: 20 updates a second, so three lines come within a second.
  s.rig.serve_until([&] { return lines() >= 3 || !p.running(); }, 1.0, 10);
  p.signal(SIGTERM);
  p.wait(5.0);
  std::istringstream text(p.out());
  std::string line;
  int n = 0;
  while (std::getline(text, line)) {
    ++n;
    EXPECT_THAT(line, StartsWith("stabilizing (predictive)  error tilt ")) << line;
    EXPECT_THAT(line, HasSubstr("  commanded tilt ")) << line;
    // The error on the circle is hundredths of a degree (docs/stabilization.md); a watch line
    // that printed the aim, or the aim minus a head angle of another moment (a sample interval
    // of 5 deg/s: 0.2 deg), would show tenths.
    double tilt = 0, left = 0, right = 0;
    ASSERT_EQ(
        std::sscanf(line.c_str(), "stabilizing (predictive)  error tilt %lf° left %lf° right %lf°",
                    &tilt, &left, &right),
        3)
        << line;
    EXPECT_LT(std::abs(tilt), 0.05) << line;
    EXPECT_LT(std::abs(left), 0.05) << line;
    EXPECT_LT(std::abs(right), 0.05) << line;
  }
  EXPECT_GE(n, 3) << p.out() << p.err();
  EXPECT_EQ(p.out().find('{'), std::string::npos) << "no JSON without --json";
}

TEST(Gazectl, ADaemonThatIsNotRunningIsNamedWithTheSocket) {
  RigDir dir;
  SocketRig rig(dir, circle_loop());
  const std::string none = dir / "nobody-here.sock";
  const CtlRun r = rig.gazectl_at(none, {"status"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.err, "gazectl: cannot connect to gazed at " + none +
                       ": No such file or directory (is gazed running? --socket or $GAZED_SOCKET "
                       "names the socket)\n");
  // A socket file left behind by a daemon that died: bound, nobody listening.
  const std::string stale = dir / "stale.sock";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", stale.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const CtlRun s = rig.gazectl_at(stale, {"--json", "status"});
  ::close(fd);
  EXPECT_EQ(s.rc, 1);
  EXPECT_EQ(s.out, "");
  EXPECT_THAT(s.err, HasSubstr("cannot connect to gazed at " + stale + ": Connection refused"));
}

TEST(Gazectl, ASocketItMayNotUseIsRefusedWithPermissionDenied) {
  RigDir dir;
  SocketRig rig(dir, circle_loop());  // control.socket_mode 0660, owned by whoever runs this
  ASSERT_EQ(::chmod(dir.path().c_str(), 0755), 0);  // the folder open: only the socket's mode
  const std::string out = dir / "denied.out", err = dir / "denied.err";
  int rc = -1;
  if (::geteuid() != 0) {
    ASSERT_EQ(::chmod(rig.socket().c_str(), 0), 0);
    const CtlRun r = rig.gazectl({"status"});
    rc = r.rc;
    std::ofstream(err) << r.err;
  } else {
    // Root passes any mode: gazectl runs as nobody (65534), outside the socket's owner and group.
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::dup2(o, STDOUT_FILENO);
      ::dup2(e, STDERR_FILENO);
      if (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0) _exit(125);
      ::execl(GAZED_GAZECTL, GAZED_GAZECTL, "--socket", rig.socket().c_str(), "status", nullptr);
      _exit(126);
    }
    ::close(o);
    ::close(e);
    int st = 0;
    ::waitpid(pid, &st, 0);
    rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (rc == 125 || rc == 126)
      GTEST_SKIP() << "running as root, and cannot run gazectl as nobody (" << rc
                   << "): a socket's mode does not stop root";
  }
  EXPECT_EQ(rc, 1);
  EXPECT_EQ(test_support::read_text(err),
            "gazectl: cannot connect to gazed at " + rig.socket() +
                ": Permission denied (is gazed running? --socket or $GAZED_SOCKET names the "
                "socket)\n");
}

// --- jog --interactive through a pty ---------------------------------------------------------

/// gazectl jog --interactive on a pty, the rig serving it on a virtual clock paced at the real
/// one (the live angles move as the head would).
class Interactive {
 public:
  explicit Interactive(SocketRig& rig) : rig_(rig) {
    int slave = -1;
    if (::openpty(&master_, &slave, nullptr, nullptr, nullptr) != 0)
      throw std::runtime_error("openpty failed");
    ::fcntl(master_, F_SETFL, O_NONBLOCK);
    test_support::Stdio io;
    io.in_fd = io.out_fd = io.err_fd = slave;
    proc_ = std::make_unique<test_support::Process>(
        std::vector<std::string>{GAZED_GAZECTL, "--socket", rig.socket(), "jog", "--interactive"},
        io);
    ::close(slave);
  }
  ~Interactive() { ::close(master_); }

  /// Waits (serving) for `text` in what gazectl drew after what was waited for before.
  bool wait_for(const std::string& text, double timeout_s = 10) {
    const bool seen = rig_.serve_until(
        [&] {
          drain();
          return screen_.find(text, from_) != std::string::npos || !proc_->running();
        },
        1.0, timeout_s);
    const auto at = screen_.find(text, from_);
    if (at == std::string::npos) {
      ADD_FAILURE() << "gazectl never showed \"" << text << "\"; it drew:\n" << screen_;
      return false;
    }
    from_ = at + text.size();
    return seen;
  }
  void keys(const std::string& k) {
    ASSERT_EQ(::write(master_, k.data(), k.size()), static_cast<ssize_t>(k.size()));
  }
  /// Waits for the end; the exit status (-1: still running after timeout_s).
  int finish(double timeout_s = 15) {
    rig_.serve_until(
        [&] {
          drain();
          return !proc_->running();
        },
        1.0, timeout_s);
    drain();
    return proc_->exit_code().value_or(-1);
  }
  const std::string& screen() const { return screen_; }

 private:
  void drain() {
    char buf[4096];
    for (ssize_t n; (n = ::read(master_, buf, sizeof buf)) > 0;)
      screen_.append(buf, static_cast<std::size_t>(n));
  }
  SocketRig& rig_;
  int master_ = -1;
  std::unique_ptr<test_support::Process> proc_;
  std::string screen_;
  std::size_t from_ = 0;
};

/// Stabilizing, then parallel: holding with every axis at 0.
struct AtParallel {
  Stabilizing s;
  AtParallel() {
    s.rig.request({{"cmd", "parallel"}});
    s.rig.run_until(14.0);
    expect_near3(s.rig.motor_deg(), {0, 0, 0}, kSlewDeg, "parallel");
  }
};

TEST(GazectlInteractive, KeysMoveTheChosenAxisByTheStepAndEnterStoresTheCalibration) {
  AtParallel p;
  Interactive ui(p.s.rig);
  ASSERT_TRUE(ui.wait_for("step 0.100°"));
  ui.keys("r>");  // the right pan, the step 0.1 -> 0.5 deg
  ASSERT_TRUE(ui.wait_for("step 0.500°"));
  ui.keys("+");
  ui.keys("\x1b[A");  // the up arrow: + as well
  ASSERT_TRUE(ui.wait_for("[right 1.000°]"));
  ui.keys("<-");  // 0.1 deg back
  ASSERT_TRUE(ui.wait_for("[right 0.900°]"));
  EXPECT_NEAR(p.s.rig.motor_deg()[2], 0.9, kSlewDeg) << "at the controller";
  ui.keys("\r");
  EXPECT_EQ(ui.finish(), 0) << ui.screen();
  EXPECT_THAT(ui.screen(), HasSubstr("stored: calibration saved: offsets tilt "));
  const config::CalibrationLoad cal = config::load_calibration(p.s.dir / "calibration.yaml");
  ASSERT_TRUE(cal.ok()) << cal.error_message();
  expect_near3(cal.offsets_deg, {0, 0, 0.9}, 0.0006, "the angles the keys reached");
  EXPECT_EQ(p.s.rig.engine().phase(), engine::Phase::holding);
}

TEST(GazectlInteractive, EscPutsTheAxesBackWhileHoldingAndStoresNothing) {
  AtParallel p;
  Interactive ui(p.s.rig);
  ASSERT_TRUE(ui.wait_for("step 0.100°"));
  ui.keys(">>");    // 1 deg
  ui.keys("+\t-");  // tilt +1, then (Tab) the left pan -1
  ASSERT_TRUE(ui.wait_for("left -1.000°]"));
  EXPECT_NEAR(p.s.rig.motor_deg()[0], 1.0, kSlewDeg);
  ui.keys("\x1b");
  EXPECT_EQ(ui.finish(), 0) << ui.screen();
  EXPECT_THAT(ui.screen(), HasSubstr("left as it was: nothing stored (state holding)"));
  p.s.rig.run_until(p.s.rig.loop().now() + 1.0);
  expect_near3(p.s.rig.motor_deg(), {0, 0, 0}, kSlewDeg, "back where they were");
  EXPECT_FALSE(std::filesystem::exists(p.s.dir / "calibration.yaml"));
  EXPECT_EQ(p.s.rig.engine().phase(), engine::Phase::holding);
}

TEST(GazectlInteractive, EscWhileStabilizingResumesIt) {
  Stabilizing s;
  Interactive ui(s.rig);
  ASSERT_TRUE(ui.wait_for("step 0.100°"));
  ui.keys("l>>>+");  // the left pan by 5 deg
  ASSERT_TRUE(ui.wait_for("step 5.000°"));
  s.rig.serve_until([&] { return s.rig.engine().phase() == engine::Phase::holding; }, 1.0, 5);
  ui.keys("\x1b");
  EXPECT_EQ(ui.finish(), 0) << ui.screen();
  EXPECT_THAT(ui.screen(), HasSubstr("left as it was: nothing stored (state stabilizing)"));
  s.rig.run_until(s.rig.loop().now() + 4.0);
  EXPECT_EQ(s.rig.engine().phase(), engine::Phase::stabilizing);
  expect_near3(s.rig.motor_deg(), aim_now(s.rig, kCircleTarget), kTrackDeg, "on target again");
}

TEST(GazectlInteractive, WithoutATerminalItSaysSo) {
  Stabilizing s;
  const CtlRun r = s.rig.gazectl({"jog", "--interactive"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(r.err, "gazectl: jog --interactive needs a terminal on stdin\n");
}

}  // namespace
}  // namespace gazed::daemon
