// The Engine against the simulated devices, byte for byte, on a virtual clock (the closed
// loop, sim/loop/).
#include "gazed/sim/closed_loop.hpp"

#include "circle_loop.hpp"

#include "gazed/config/load.hpp"
#include "gazed/drivers/motor_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::engine {
namespace {

using sim::ClosedLoop;

/// The defaults of a daemon run against the simulator: the circle of TR394 7.
sim::LoopOptions circle_options() { return testing_loops::circle_loop(); }

/// Every velocity written to the motors, parsed back with the controller-side codec.
std::vector<drivers::MotorCommand> commands_in(const std::string& tx) {
  std::vector<drivers::MotorCommand> out;
  drivers::MotorCommandDecoder d;
  for (char c : tx)
    if (auto l = d.push(c)) {
      EXPECT_TRUE(l->command.has_value()) << "the daemon wrote a line the controller cannot parse";
      if (l->command) out.push_back(*l->command);
    }
  return out;
}

TEST(Engine, StartsAimsAndStabilizesOnTheCircle) {
  auto o = circle_options();
  o.world.truth_from_s = 5.0;  // after the start-up slew
  ClosedLoop loop(o);
  loop.run_until(60.0);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  EXPECT_TRUE(loop.engine().ready());
  const sim::WorldStats s = loop.world().summary();
  EXPECT_GT(s.truth_samples, 50000u);
  EXPECT_EQ(s.faults, 0u) << "the daemon never overflows the controller";
  EXPECT_LT(s.rms_deg, 0.05) << "rms " << s.rms_deg;
  EXPECT_LT(s.max_deg, 0.15) << "max " << s.max_deg;
  for (const auto& c : commands_in(loop.motor_tx())) {
    ASSERT_TRUE(std::isfinite(c.value));
    if (c.kind == drivers::MotorCommand::Kind::velocity) {
      EXPECT_LE(std::abs(c.value), 90.0);
    }
  }
}

TEST(Engine, AnUnreachableStartTargetFailsWithAClearMessage) {
  auto o = circle_options();
  o.config.stabilization.target_lab_mm = {0, 0, 0};  // behind the head
  ClosedLoop loop(o);
  loop.run_until(2.0);
  EXPECT_EQ(loop.engine().phase(), Phase::failed);
  EXPECT_NE(loop.engine().fatal_error().find("cannot aim"), std::string::npos)
      << loop.engine().fatal_error();
}

TEST(Engine, AStallStopsTheMotorsWithin300msAndStabilizationResumes) {
  auto o = circle_options();
  o.world.faults.stall_at_s = 20.0;
  o.world.faults.stall_ms = 2000;
  ClosedLoop loop(o);
  loop.run_until(20.0);
  ASSERT_EQ(loop.engine().phase(), Phase::stabilizing);
  double stopped_at = -1;
  loop.run_until(21.5, [&](double t) {
    if (stopped_at < 0 && t > 20.0) {
      const auto& m = loop.world().controller();
      bool all = true;
      for (auto a : drivers::kAxes) all &= m.commanded_dps(a) == 0;
      if (all) stopped_at = t;
    }
  });
  EXPECT_EQ(loop.engine().phase(), Phase::no_data);
  ASSERT_GT(stopped_at, 0) << "the motors never stopped";
  // The last frame before the stall ended at most one frame time (~38 ms) before 20.0 s.
  EXPECT_LT(stopped_at - 20.0, 0.300) << "stopped at " << stopped_at;
  loop.run_until(30.0);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  EXPECT_LT(loop.world().last_error_deg()[0], 0.2);
}

TEST(Engine, TheValLineClosedAndReopened20TimesRecoversEachTime) {
  auto o = circle_options();
  o.world.faults.val_close_every_s = 3.0;
  o.world.faults.val_close_ms = 400;
  o.world.faults.val_close_count = 20;
  ClosedLoop loop(o);
  int recoveries = 0;
  bool was_down = false;
  loop.run_until(66.0, [&](double) {
    const bool down = loop.engine().phase() == Phase::no_data;
    if (was_down && loop.engine().phase() == Phase::stabilizing) ++recoveries;
    was_down = down;
  });
  EXPECT_EQ(loop.world().stats().val_closures, 20u);
  EXPECT_EQ(recoveries, 20);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
}

TEST(Engine, ShutdownSendsSAndEndsWithTheMotorsStopped) {
  ClosedLoop loop(circle_options());
  loop.run_until(15.0);
  ASSERT_EQ(loop.engine().phase(), Phase::stabilizing);
  loop.engine().request_shutdown(loop.now());
  loop.flush(loop.now());
  loop.run_until(15.5);
  EXPECT_EQ(loop.engine().phase(), Phase::stopped);
  const auto& m = loop.world().controller();
  for (auto a : drivers::kAxes) EXPECT_EQ(m.commanded_dps(a), 0.0);
  EXPECT_EQ(loop.motor_tx().substr(loop.motor_tx().rfind('\r', loop.motor_tx().size() - 2) + 1),
            "S\r");
}

/// The largest change of a commanded velocity between consecutive events over [t0, t1].
double worst_command_step(ClosedLoop& loop, double t1) {
  double worst = 0;
  auto read = [&](double t) { return loop.engine().status(t).commanded_dps; };
  auto prev = read(loop.now());
  loop.run_until(t1, [&](double t) {
    const auto now = read(t);
    for (std::size_t i = 0; i < 3; ++i) worst = std::max(worst, std::abs(now[i] - prev[i]));
    prev = now;
  });
  return worst;
}

struct SwitchSteps {
  double first = 0;   ///< the step at the first command after the switch, deg/s
  double worst = 0;   ///< the largest step in the 2 s after it
  double steady = 0;  ///< the largest step of differencing in steady operation, 10 s later
};

/// Switches from predictive to differencing by reload at 20 s on the circle.
SwitchSteps switch_steps(double bumpless_tau_ms) {
  auto o = circle_options();
  o.config.stabilization.bumpless_tau_ms = bumpless_tau_ms;
  ClosedLoop loop(o);
  loop.run_until(20.0);
  config::Config next = loop.engine().config();
  next.stabilization.mode = control::Method::differencing;
  auto read = [&](double t) { return loop.engine().status(t).commanded_dps; };
  const auto before = read(loop.now());
  loop.engine().reload(next, loop.now());
  SwitchSteps s;
  const std::uint64_t samples_at_switch = loop.engine().samples();
  bool first_done = false;
  loop.run_until(21.0, [&](double t) {
    if (!first_done && loop.engine().samples() > samples_at_switch) {
      const auto now = read(t);
      for (std::size_t i = 0; i < 3; ++i) s.first = std::max(s.first, std::abs(now[i] - before[i]));
      first_done = true;
    }
  });
  s.worst = worst_command_step(loop, 22.0);
  loop.run_until(30.0);
  s.steady = worst_command_step(loop, 34.0);
  EXPECT_EQ(loop.engine().stabilizer().method(), control::Method::differencing);
  return s;
}

TEST(Engine, AModeSwitchByReloadIsBumpless) {
  // Without the transfer the commands jump at once by the difference between the methods'
  // outputs (over 1 deg/s here); with it the first command continues the last one, and the
  // steps after it stay of the size differencing makes anyway (its PID's derivative term).
  const SwitchSteps with_transfer = switch_steps(200);
  const SwitchSteps without = switch_steps(0);
  EXPECT_GT(without.first, 1.0) << "the test needs a switch that would bump";
  EXPECT_LT(with_transfer.first, 0.05) << "first step " << with_transfer.first << " deg/s";
  EXPECT_LT(with_transfer.worst, 2.5 * with_transfer.steady)
      << "worst " << with_transfer.worst << " deg/s, steady " << with_transfer.steady;
}

TEST(Engine, CorruptedFramesAreCountedAndStabilizationHolds) {
  // Issue 15's figures for a tenth of the frames corrupted, on five seeds: the largest error
  // at most 0.3 deg and the RMS within 1.5x of a clean run of the same seed. Digit flips that
  // keep a frame valid and pass the speed gate are judged by the residual gate (docs/daemon.md
  // "Line noise"); without it the same runs reach 1.7 to 4.5 deg.
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    auto o = circle_options();
    o.world.seed = seed;
    o.world.truth_from_s = 5.0;
    ClosedLoop clean(o);
    clean.run_until(40.0);
    o.world.faults.bitflip_per_byte = 0.00277;  // 1 - 0.9^(1/38): 10% of 38-byte frames
    o.world.faults.garbage_per_s = 1.0;
    ClosedLoop loop(o);
    loop.run_until(40.0);
    EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
    const Status status = loop.engine().status(loop.now());
    EXPECT_GT(status.val.line.rejects.total(), 50u);
    EXPECT_GT(loop.world().stats().injected_bitflips, 50u);
    EXPECT_GT(status.val.inconsistent, 0u) << "the residual gate refused the flips it saw";
    const sim::WorldStats w = loop.world().summary();
    const sim::WorldStats c = clean.world().summary();
    EXPECT_LE(w.max_deg, 0.3) << "max " << w.max_deg;
    EXPECT_LE(w.rms_deg, 1.5 * c.rms_deg) << "rms " << w.rms_deg << ", clean " << c.rms_deg;
    EXPECT_EQ(loop.world().stats().faults, 0u);
  }
}

TEST(Engine, AMotorFaultIsClearedWithSAndTheHeadReaimed) {
  ClosedLoop loop(circle_options());
  loop.run_until(10.0);
  ASSERT_EQ(loop.engine().phase(), Phase::stabilizing);
  // Something floods the controller with nine commands at once: it overflows into FAULT.
  loop.world().flood_controller(loop.now(), 9);
  loop.run_until(20.0);
  EXPECT_GE(loop.world().controller().counters().overflows, 1u);
  EXPECT_GE(loop.engine().status(loop.now()).motor_faults, 1u);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  EXPECT_FALSE(loop.world().controller().fault());
  EXPECT_LT(loop.world().last_error_deg()[0], 0.2);
}

TEST(Engine, ASilentMotorControllerIsDetectedStoppedAndTheHeadReaimedWhenItAnswers) {
  auto o = circle_options();
  o.world.faults.motor_silent_at_s = 12.0;
  o.world.faults.motor_silent_ms = 1500;
  ClosedLoop loop(o);
  loop.run_until(12.0);
  ASSERT_EQ(loop.engine().phase(), Phase::stabilizing);
  bool saw_fault_phase = false;
  loop.run_until(13.4,
                 [&](double) { saw_fault_phase |= loop.engine().phase() == Phase::motor_fault; });
  EXPECT_TRUE(saw_fault_phase) << "the silence was not noticed";
  loop.run_until(25.0);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  EXPECT_LT(loop.world().last_error_deg()[0], 0.2);
  EXPECT_EQ(loop.world().stats().faults, 0u) << "no overflow when the controller came back";
}

TEST(Engine, SameInputsSameBytes) {
  ClosedLoop a(circle_options()), b(circle_options());
  a.run_until(8.0);
  b.run_until(8.0);
  EXPECT_EQ(a.motor_tx(), b.motor_tx());
  EXPECT_FALSE(a.motor_tx().empty());
}

}  // namespace
}  // namespace gazed::engine

namespace gazed::engine {
namespace {

// A robotalk P frame (PROTOCOLS.md: "P <J1> ... <J6>\r\n", joint angles in deg) through a
// custom arm table, against the forward chain worked by hand: a planar two-link arm.
TEST(Engine, APrecisionPointGoesThroughTheConfiguredArmTable) {
  // Joint 1: d = 100, a = 500; joint 2: a = 300, theta_2 = -q_2 + 90; joints 3-6 zero.
  // Base Trans(10, 20, 30); the DH end frame is Trans(0, 0, 50) in T6, so T6 is 50 mm below
  // it; the TOOL is T6 itself ([0, 0, 0, 0, 0, 0]).
  const config::LoadResult r = config::parse_config(
      "head: {tool: [0, 0, 0, 0, 0, 0]}\n"
      "arm:\n  model: custom\n  dh:\n    - [100, 500, 0, 0, 1]\n    - [0, 300, 0, 90, -1]\n"
      "    - [0, 0, 0, 0, 1]\n    - [0, 0, 0, 0, 1]\n    - [0, 0, 0, 0, 1]\n    - [0, 0, 0, 0, 1]\n"
      "  base: [10, 20, 30, 0, 0, 0]\n  t6: [0, 0, 50, 0, 0, 0]\n",
      "arm.yaml");
  ASSERT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
  Engine e(EngineSetup{*r.config, kin::HeadGeometry{}, {}}, 0.0);
  e.on_line_up(kValPort, 0.0);
  // The first bytes up to a LF are discarded (joining mid-frame), then one P frame.
  e.on_val_bytes(0.1, "\nP 30.0 30.0 0.0 0.0 0.0 0.0\r\n");
  const Status s = e.status(0.1);
  ASSERT_TRUE(s.last_sample.has_value());
  EXPECT_EQ(s.last_sample->kind, drivers::ValSample::Kind::precision);
  const std::array<double, 6> loc = s.last_sample->loc_val;
  // theta_1 = 30, theta_2 = -30 + 90 = 60: the links point at 30 and 90 deg in the plane.
  const double c30 = std::sqrt(3.0) / 2.0;
  EXPECT_NEAR(loc[0], 10 + 500 * c30 + 0.0, 1e-9);  // x = base + a1 cos 30 + a2 cos 90
  EXPECT_NEAR(loc[1], 20 + 250 + 300, 1e-9);        // y = base + a1 sin 30 + a2 sin 90
  EXPECT_NEAR(loc[2], 30 + 100 - 50, 1e-9);         // z = base + d1 - 50
  // The TOOL's orientation is Rot_z(90 deg): compare matrices (O, A, T are not unique).
  const kin::Mat3 got = kin::lab_from_tool_rotation(
      kin::deg_to_rad(loc[3]), kin::deg_to_rad(loc[4]), kin::deg_to_rad(loc[5]));
  kin::Mat3 want;
  want << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-9) << got;
}

}  // namespace
}  // namespace gazed::engine

namespace gazed::engine {
namespace {

using sim::ClosedLoop;

std::array<double, 3> commanded(ClosedLoop& loop, double t) {
  return loop.engine().status(t).commanded_dps;
}

/// The largest change of a commanded velocity between consecutive events up to t1.
double largest_step_until(ClosedLoop& loop, double t1) {
  double worst = 0;
  auto prev = commanded(loop, loop.now());
  loop.run_until(t1, [&](double t) {
    const auto now = commanded(loop, t);
    for (std::size_t i = 0; i < 3; ++i) worst = std::max(worst, std::abs(now[i] - prev[i]));
    prev = now;
  });
  return worst;
}

struct ReloadRun {
  double steady = 0;  ///< the largest step over the 10 s before the reload, deg/s
  double first = 0;   ///< the step at the first sample after the reload
  double across = 0;  ///< the largest step over the 3 s from the reload on
  std::vector<std::string> applied;
};

/// On the circle from `from`; at 20 s a reload switches to `to` and changes the PID gains and
/// the predictive feedback gain, with the given bumpless_tau_ms.
ReloadRun reload_gains_and_mode(control::Method from, control::Method to, double bumpless_tau_ms) {
  auto o = circle_options();
  o.config.stabilization.mode = from;
  o.config.stabilization.bumpless_tau_ms = bumpless_tau_ms;
  ClosedLoop loop(o);
  loop.run_until(10.0);
  ReloadRun r;
  r.steady = largest_step_until(loop, 20.0);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  config::Config next = loop.engine().config();
  next.stabilization.mode = to;
  next.stabilization.pid.tilt.kg = 0.8;                   // from 0.58
  next.stabilization.pid.pan.kp = 1.6;                    // from 1.0
  next.stabilization.predictive.feedback_gain_per_s = 6;  // from 10
  const auto before = commanded(loop, loop.now());
  r.applied = loop.engine().reload(next, loop.now());
  const std::uint64_t samples = loop.engine().samples();
  loop.run_until(20.1, [&](double t) {
    if (r.first == 0 && loop.engine().samples() > samples) {
      const auto now = commanded(loop, t);
      for (std::size_t i = 0; i < 3; ++i)
        r.first = std::max(r.first, std::abs(now[i] - before[i]) + 1e-12);
    }
  });
  loop.run_until(loop.now());
  r.across = std::max(r.first, largest_step_until(loop, 23.0));
  EXPECT_EQ(loop.engine().stabilizer().config().tilt_pid.kg, 0.8);
  EXPECT_EQ(loop.engine().stabilizer().config().pan_pid.kp, 1.6);
  EXPECT_EQ(loop.engine().stabilizer().config().predictive.feedback_gain_per_s, 6.0);
  EXPECT_EQ(loop.engine().config().stabilization.pid.pan.kp, 1.6);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  return r;
}

TEST(EngineReload, NewGainsAndModeAreAppliedWithoutAVelocityJump) {
  // Differencing (TR394 5) to predictive with new gains. A 1 s transfer spreads the change over
  // 26 commands; without a transfer the command jumps at once by several steady steps.
  const ReloadRun with =
      reload_gains_and_mode(control::Method::differencing, control::Method::predictive, 1000);
  const ReloadRun without =
      reload_gains_and_mode(control::Method::differencing, control::Method::predictive, 0);
  EXPECT_EQ(with.applied,
            (std::vector<std::string>{"stabilization.mode", "stabilization.pid.tilt.kg",
                                      "stabilization.pid.pan.kp",
                                      "stabilization.predictive.feedback_gain_per_s"}));
  ::testing::Test::RecordProperty("with_first_dps", std::to_string(with.first));
  ::testing::Test::RecordProperty("with_across_dps", std::to_string(with.across));
  ::testing::Test::RecordProperty("steady_dps", std::to_string(with.steady));
  ::testing::Test::RecordProperty("without_first_dps", std::to_string(without.first));
  EXPECT_GT(without.first, 3 * without.steady) << "the test needs a reload that would bump";
  EXPECT_LE(with.first, 0.5 * with.steady) << "first " << with.first << " deg/s";
  EXPECT_LE(with.across, 1.5 * with.steady)
      << "across " << with.across << " deg/s, steady " << with.steady;
}

TEST(EngineReload, NewPidGainsInTheSameModeContinueTheLastCommand) {
  // Differencing with new gains: the first command after the reload is the last one (the PIDs
  // keep their state, the transfer takes the difference), where without the transfer the new
  // gains move it at once.
  const ReloadRun with =
      reload_gains_and_mode(control::Method::differencing, control::Method::differencing, 200);
  const ReloadRun without =
      reload_gains_and_mode(control::Method::differencing, control::Method::differencing, 0);
  EXPECT_EQ(with.applied,
            (std::vector<std::string>{"stabilization.pid.tilt.kg", "stabilization.pid.pan.kp",
                                      "stabilization.predictive.feedback_gain_per_s"}));
  ::testing::Test::RecordProperty("with_first_dps", std::to_string(with.first));
  ::testing::Test::RecordProperty("with_across_dps", std::to_string(with.across));
  ::testing::Test::RecordProperty("steady_dps", std::to_string(with.steady));
  ::testing::Test::RecordProperty("without_first_dps", std::to_string(without.first));
  EXPECT_GT(without.first, 1.5 * without.steady);
  EXPECT_LE(with.first, 0.002) << "first " << with.first << " deg/s";  // wire rounding only
  // Afterwards the exponential transfer (tau 200 ms, a command every 154 ms) covers at most
  // 1 - e^(-0.77) = 54% of the difference per command, on top of the circle's own change.
  EXPECT_LE(with.across, with.steady + 0.54 * without.first) << "across " << with.across;
}

/// Commands of one kind the engine wrote to the motors in [from, to) of a run, per second.
double command_rate(const std::string& tx_part, drivers::MotorCommand::Kind kind, double seconds) {
  std::size_t n = 0;
  for (const auto& c : commands_in(tx_part)) n += c.kind == kind;
  return static_cast<double>(n) / seconds;
}

TEST(EngineReload, ReadBackRateAndLimitsReachTheMotorLink) {
  ClosedLoop loop(circle_options());
  loop.run_until(10.0);
  std::size_t mark = loop.motor_tx().size();
  loop.run_until(20.0);
  // 5 Hz for each of three axes (motors.readback_hz default).
  EXPECT_NEAR(
      command_rate(loop.motor_tx().substr(mark), drivers::MotorCommand::Kind::position, 10.0), 15.0,
      0.5);
  config::Config next = loop.engine().config();
  next.motors.readback_hz = 1;
  next.motors.limits.velocity_dps = 4;  // below what the circle needs (the gaze lags)
  const auto applied = loop.engine().reload(next, loop.now());
  EXPECT_EQ(applied,
            (std::vector<std::string>{"motors.readback_hz", "motors.limits.velocity_dps"}));
  mark = loop.motor_tx().size();
  loop.run_until(30.0);
  const std::string after = loop.motor_tx().substr(mark);
  EXPECT_NEAR(command_rate(after, drivers::MotorCommand::Kind::position, 10.0), 3.0, 0.5);
  double fastest = 0;
  for (const auto& c : commands_in(after))
    if (c.kind == drivers::MotorCommand::Kind::velocity)
      fastest = std::max(fastest, std::abs(c.value));
  EXPECT_LE(fastest, 4.0);
  EXPECT_GT(fastest, 3.9) << "the circle needs more than the new limit";
}

TEST(EngineReload, ATargetTheHeadCanFollowIsFollowedAFarOneSlewedTo) {
  auto o = circle_options();
  ClosedLoop loop(o);
  loop.run_until(10.0);
  ASSERT_EQ(loop.engine().phase(), Phase::stabilizing);
  auto slews_after = [&](std::size_t from) {
    int n = 0;
    for (const auto& c : commands_in(loop.motor_tx().substr(from)))
      n += c.kind == drivers::MotorCommand::Kind::slew;
    return n;
  };
  // 20 mm sideways at 84 cm: about 1.4 deg of pan, within the 2 deg the stabilizer follows.
  config::Config near = loop.engine().config();
  near.stabilization.target_lab_mm[1] += 20.0;
  std::size_t mark = loop.motor_tx().size();
  ASSERT_FALSE(loop.engine().reload(near, loop.now()).empty());
  loop.run_until(11.0);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
  EXPECT_EQ(slews_after(mark), 0) << "followed, not slewed to";
  // 400 mm: far beyond it; the head is slewed (A) onto the new target and stabilizes again.
  config::Config far = near;
  far.stabilization.target_lab_mm[1] += 400.0;
  mark = loop.motor_tx().size();
  ASSERT_FALSE(loop.engine().reload(far, loop.now()).empty());
  loop.run_until(14.0);
  EXPECT_EQ(slews_after(mark), 3) << "one A per axis";
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing);
}

TEST(EngineReload, ThePollRateAndTheWatchdogTimeoutAreApplied) {
  auto o = circle_options();
  o.config.val.protocol = config::Protocol::probocom;
  o.world.val.protocol = sim::ValProtocol::probocom;
  ClosedLoop loop(o);
  auto requests = [&] {
    const auto polls = loop.engine().status(loop.now()).val.line.probocom;
    return polls ? static_cast<double>((*polls)[drivers::ProbocomEvent::request_sent]) : -1.0;
  };
  loop.run_until(10.0);
  double before = requests();
  loop.run_until(20.0);
  EXPECT_NEAR((requests() - before) / 10.0, 15.0, 0.3);  // val.poll_hz default
  config::Config next = loop.engine().config();
  next.val.poll_hz = 5;
  next.watchdog.stream_timeout_ms = 1000;  // five periods at 5 Hz
  const auto applied = loop.engine().reload(next, loop.now());
  EXPECT_EQ(applied, (std::vector<std::string>{"val.poll_hz", "watchdog.stream_timeout_ms"}));
  EXPECT_DOUBLE_EQ(loop.engine().stabilizer().config().stale_after_s, 1.0);
  before = requests();
  loop.run_until(30.0);
  EXPECT_NEAR((requests() - before) / 10.0, 5.0, 0.3);
  EXPECT_EQ(loop.engine().phase(), Phase::stabilizing)
      << "the watchdog trips at 200 ms gaps unless reloaded";
}

TEST(EngineReload, ANonReloadableChangeAppliesNothing) {
  ClosedLoop loop(circle_options());
  loop.run_until(5.0);
  config::Config next = loop.engine().config();
  next.stabilization.pid.pan.kp = 3;
  next.head.profile = "tr259";
  EXPECT_TRUE(loop.engine().reload(next, loop.now()).empty());
  EXPECT_EQ(loop.engine().config().stabilization.pid.pan.kp, 1.0);
  EXPECT_EQ(loop.engine().stabilizer().config().pan_pid.kp, 1.0);
  loop.flush(loop.now());
  EXPECT_NE(loop.events().back().message.find("head.profile is not reloadable"), std::string::npos)
      << loop.events().back().message;
}

}  // namespace
}  // namespace gazed::engine

// The sample gate inside the engine (control/sample_gate.hpp; its math is tested in
// tests/control/sample_gate_test.cpp).
namespace gazed::engine {
namespace {

std::string c_frame(const std::array<double, 6>& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "C %.1f %.1f %.1f %.1f %.1f %.1f\r\n", v[0], v[1], v[2], v[3],
                v[4], v[5]);
  return buf;
}

TEST(AccelerationGate, TheEngineRefusesAFlippedFrameAndTakesARealSuddenMoveOnTheThird) {
  const config::LoadResult r = config::parse_config("log: {level: info}\n", "gate.yaml");
  ASSERT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
  Engine e(EngineSetup{*r.config, kin::HeadGeometry{}, {}}, 0.0);
  e.on_line_up(kValPort, 0.0);
  e.on_val_bytes(0.0, "\n");
  const double dt = 0.038;
  double t = 0;
  auto send = [&](double y, double tt) {
    t += dt;
    e.on_val_bytes(t, c_frame({1300, y, 780, -6.4, -90, tt}));
  };
  // Ten frames at 100 mm/s, one with T flipped to 4.0, ten more.
  for (int i = 0; i < 10; ++i) send(-98 + 3.8 * i, 0);
  send(-98 + 3.8 * 10, 4.0);
  for (int i = 11; i < 21; ++i) send(-98 + 3.8 * i, 0);
  Status s = e.status(t);
  EXPECT_EQ(s.val.implausible_acceleration, 1u);
  EXPECT_EQ(s.val.implausible_motion, 0u);
  ASSERT_TRUE(s.last_sample.has_value());
  EXPECT_NEAR(s.last_sample->loc_val[1], -98 + 3.8 * 20, 1e-9);
  // The arm really turns 6 deg about its approach axis within one interval (158 deg/s: under
  // the speed gate) and stays there: off the extrapolation by 6 deg each time while the
  // allowance grows with the gap (1.2, 2.4, 4.1 deg after one, two, three intervals): refused
  // twice, taken the third time (kImplausibleRun), and every frame after it is accepted.
  for (int i = 21; i < 31; ++i) send(-98 + 3.8 * i, 6.0);
  s = e.status(t);
  EXPECT_EQ(s.val.implausible_acceleration, 1u + 2u);
  EXPECT_EQ(s.val.implausible_motion, 0u);
  ASSERT_TRUE(s.last_sample.has_value());
  EXPECT_NEAR(s.last_sample->loc_val[1], -98 + 3.8 * 30, 1e-9);
  const kin::Loc last = kin::Loc::from_val(s.last_sample->loc_val);
  const kin::Mat3 turned =
      kin::lab_from_tool_rotation(0, kin::deg_to_rad(-90), 0).transpose() *
      kin::lab_from_tool_rotation(last.o - kin::deg_to_rad(-6.4), last.a, last.t);
  EXPECT_NEAR(kin::rad_to_deg(Eigen::AngleAxisd(turned).angle()), 6.0, 1e-6);
}

}  // namespace
}  // namespace gazed::engine
