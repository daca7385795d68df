// The closed loop (sim/loop/: gazed's Engine against the simulated devices): determinism,
// what it refuses, flow control and FAULT handling, probocom, the limits under random motion,
// dead reckoning, method switches. Ported from the tests of sim's own host (deleted); where a
// bound changed, the comment says why.
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/world_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace gazed::sim {
namespace {

/// gazed's defaults in the world of a scenario, as gazesim runs them.
LoopOptions run_of(const char* scenario, control::Method mode,
                   const config::Config& base = config::defaults()) {
  config::Config c = base;
  c.simulator.scenario = *config_enum<config::Scenario>(scenario);
  c.stabilization.mode = mode;
  return simulation_options(c, kin::HeadGeometry{});
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Recorded {
  LoopResult result;
  std::vector<TruthRecord> truth;
  std::string commands;
};
Recorded record(const LoopOptions& o, double seconds) {
  Recorded r;
  r.result = run_closed_loop(
      o, seconds, [&](const TruthRecord& t) { r.truth.push_back(t); }, false,
      [&](double t_s, std::string_view line) {
        r.commands += std::to_string(t_s) + " " + std::string(line);
      });
  return r;
}

TEST(ClosedLoop, SameSeedSameResultBitForBit) {
  for (const char* scenario : {"random", "circle"}) {
    LoopOptions o = run_of(scenario, control::Method::predictive);
    o.world.seed = 42;
    o.read_jitter_s = 0.004;
    o.world.val.noise_mm = 0.2;
    const Recorded a = record(o, 20.0), b = record(o, 20.0);
    EXPECT_TRUE(same_bits(a.result.world.rms_deg, b.result.world.rms_deg));
    EXPECT_TRUE(same_bits(a.result.world.p95_deg, b.result.world.p95_deg));
    EXPECT_TRUE(same_bits(a.result.world.max_deg, b.result.world.max_deg));
    EXPECT_TRUE(same_bits(a.result.world.drift_deg, b.result.world.drift_deg));
    EXPECT_EQ(a.commands, b.commands);
    EXPECT_FALSE(a.commands.empty());
    ASSERT_EQ(a.truth.size(), b.truth.size());
    // A truth sample every ms from 0 (the world's clock sums the period: 20 s is 20 000 of them
    // give or take the last one).
    ASSERT_NEAR(static_cast<double>(a.truth.size()), 20000.0, 1.0);
    for (std::size_t i = 0; i < a.truth.size(); ++i) {
      ASSERT_TRUE(same_bits(a.truth[i].error_deg[0], b.truth[i].error_deg[0])) << i;
      ASSERT_TRUE(same_bits(a.truth[i].motor_deg[2], b.truth[i].motor_deg[2])) << i;
    }
    o.world.seed = 43;
    const LoopResult d = run_closed_loop(o, 20.0);
    EXPECT_FALSE(same_bits(a.result.world.rms_deg, d.world.rms_deg)) << scenario;
  }
}

TEST(WorldConfig, IsGazedsSimulatorSectionAndTheLinesItShares) {
  config::Config c = config::defaults();
  c.simulator.scenario = config::Scenario::sweep_o;
  c.simulator.seed = 7;
  c.simulator.motor_lag_ms = 40;
  c.val.protocol = config::Protocol::probocom;
  c.val.baud = 19200;
  c.motors.baud = 38400;
  c.motors.parity = config::Parity::even;
  c.motors.stop_bits = 2;
  c.motors.buffer_size = 6;
  kin::HeadGeometry g;
  g.alt_offset = -70.0;
  const DeviceWorldConfig w = world_config(c, g);
  EXPECT_EQ(w.scenario, "sweep-o");
  EXPECT_EQ(w.seed, 7u);
  EXPECT_DOUBLE_EQ(w.motor.lag_s, 0.040);
  EXPECT_EQ(w.motor.buffer_size, 6);
  EXPECT_EQ(w.val.protocol, ValProtocol::probocom);
  EXPECT_EQ(w.val.baud, 19200);
  EXPECT_EQ(w.val.bits_per_byte, 10);  // 8N1: start, 8 data, stop
  EXPECT_EQ(w.motor_baud, 38400);
  EXPECT_EQ(w.motor_bits_per_byte, 12);  // 8E2: start, 8 data, parity, 2 stop
  EXPECT_EQ(w.geometry.alt_offset, -70.0);
  // Nothing else: no faults, no noise, the motors at 0 (gazesim-serve's world).
  EXPECT_EQ(w.faults.garbage_per_s, 0.0);
  EXPECT_EQ(w.val.noise_mm, 0.0);
  EXPECT_EQ(w.initial_motor_deg, (std::array<double, 3>{0, 0, 0}));
}

TEST(WorldConfig, ConfigsScenariosAreTheSimulatorsScenarios) {
  std::vector<std::string> from_config;
  for (std::string_view n : config_enum_names<config::Scenario>()) {
    from_config.emplace_back(n);
    EXPECT_TRUE(make_scenario(n, 1)) << n;
    EXPECT_EQ(config::to_string(*config_enum<config::Scenario>(n)), n);
  }
  std::vector<std::string> from_sim = scenario_names();
  std::sort(from_config.begin(), from_config.end());
  std::sort(from_sim.begin(), from_sim.end());
  EXPECT_EQ(from_config, from_sim);
  EXPECT_FALSE(config_enum<config::Scenario>("spiral"));
}

TEST(WorldConfig, TheHeadStartsOnTheTargetOfTheScenario) {
  // start_aim_deg points both optic axes at the target from the pose at t = 0: the ground truth
  // of a world started there is zero error at t = 0.
  for (const char* scenario : {"circle", "sweep-y", "random"}) {
    LoopOptions o = run_of(scenario, control::Method::predictive);
    DeviceWorld w(o.world, 0.0);
    w.advance(0.0);
    ASSERT_EQ(w.stats().truth_samples, 1u) << "the sample at t = 0 was taken";
    EXPECT_LT(w.last_error_deg()[0], 1e-9) << scenario;
    EXPECT_LT(w.last_error_deg()[1], 1e-9) << scenario;
    // gazesim-serve's head, at 0°, is well off (the cameras converge on a target ~1 m away).
    o.world.initial_motor_deg = {0, 0, 0};
    DeviceWorld at_zero(o.world, 0.0);
    at_zero.advance(0.0);
    EXPECT_GT(at_zero.last_error_deg()[0], 1.0) << scenario;
  }
}

TEST(ClosedLoop, WhatTheWorldCannotBeIsNamed) {
  LoopOptions o = run_of("circle", control::Method::predictive);
  EXPECT_EQ(check(o), "");
  o.world.scenario = "spiral";
  EXPECT_NE(check(o).find("unknown scenario 'spiral' (circle, "), std::string::npos) << check(o);
  EXPECT_THROW(ClosedLoop{o}, std::invalid_argument);
  o = run_of("circle", control::Method::predictive);
  o.world.val.field_width = 15;
  EXPECT_NE(check(o).find("field width must be 0 .. 14"), std::string::npos) << check(o);
  o = run_of("circle", control::Method::predictive);
  o.read_jitter_s = -1;
  EXPECT_NE(check(o).find("read_jitter_s"), std::string::npos);
}

TEST(ClosedLoop, AConfigurationTheEngineRefusesFailsAtTheStartAsGazedDoes) {
  // Past the loader (which would refuse it: tests/config), the engine itself names the field.
  LoopOptions o = run_of("circle", control::Method::predictive);
  o.config.stabilization.window = 0;
  ClosedLoop loop(o);
  loop.run_until(1.0);
  EXPECT_EQ(loop.engine().phase(), engine::Phase::failed);
  EXPECT_EQ(loop.engine().fatal_error(), "stabilizer configuration: window: must be at least 1");
  EXPECT_EQ(loop.host().velocity_lines, 0u);
}

/// Both lines at 115200 baud: a frame every ~3.3 ms brings three velocities of under 1 ms of
/// wire each, while the controller executes one command every 5 ms (PROTOCOLS.md).
LoopOptions fast_lines(const char* scenario, int in_flight) {
  config::Config c = config::defaults();
  c.val.baud = c.motors.baud = 115200;
  c.motors.in_flight = in_flight;
  return run_of(scenario, control::Method::predictive, c);
}

TEST(ClosedLoop, GazedNeverHasMoreUnansweredCommandsThanItsWindow) {
  for (int in_flight : {2, 8}) {  // gazed's default, and the whole buffer (the largest allowed)
    const LoopResult r = run_closed_loop(fast_lines("step", in_flight), 8.0);
    EXPECT_EQ(r.final_phase, engine::Phase::stabilizing);
    EXPECT_LE(r.host.max_unanswered, static_cast<std::uint64_t>(in_flight));
    EXPECT_EQ(r.world.faults, 0u);
    EXPECT_EQ(r.world.host_overflows, 0u);
    EXPECT_EQ(r.controller.fault_errors, 0u);
    // The line was the bottleneck: velocities were replaced before they were written, and the
    // window was full at times.
    EXPECT_GT(r.host.velocities_decided, r.host.velocity_lines + 1000) << in_flight;
    EXPECT_EQ(r.host.max_unanswered, static_cast<std::uint64_t>(in_flight));
  }
}

TEST(ClosedLoop, AControllerFaultIsClearedWithSAndGazedCarriesOn) {
  // TR394 6.2: sending too often overflows the controller's buffer. gazed counts its commands,
  // so the overflow comes from elsewhere: another program writes nine commands at once.
  LoopOptions o = fast_lines("circle", 2);
  o.world.faults.flood_at_s = 4.0;
  o.world.faults.flood_count = 9;
  const LoopResult r = run_closed_loop(o, 8.0);
  // Each command that meets a full buffer counts (the flood's ninth and gazed's next ones
  // until S has cleared it), and none of them is gazed's doing.
  EXPECT_GE(r.world.faults, 1u);
  EXPECT_EQ(r.world.flood_overflows, r.world.faults);
  EXPECT_EQ(r.world.host_overflows, 0u);
  EXPECT_GT(r.controller.fault_errors, 0u);  // E3 for the commands the FAULT met
  EXPECT_EQ(r.final_phase, engine::Phase::stabilizing);
  EXPECT_LT(r.world.rms_deg, 0.5);
}

TEST(ClosedLoop, ProbocomRunsAtItsPollingRate) {
  config::Config c = config::defaults();
  c.val.protocol = config::Protocol::probocom;
  const LoopResult r = run_closed_loop(run_of("circle", control::Method::predictive, c), 30.0);
  // gazed requests on a grid of 1 / val.poll_hz with one request outstanding: never faster than
  // 15 Hz; a request waits at most for VAL's next loop pass (60 ms) plus "L\r" and the ~26
  // bytes of the reply at 9600 baud (2.1 + 27 ms): never slower than one per 90 ms.
  EXPECT_GE(r.mean_sample_interval_s, 1.0 / c.val.poll_hz - 1e-6);
  EXPECT_LT(r.mean_sample_interval_s, 0.060 + 0.0021 + 0.027);
  // Integer O, A, T: O = -6.4 is read as -6, a 0.4° orientation error the host cannot see.
  EXPECT_GT(r.world.rms_deg, 0.1);
  EXPECT_LT(r.world.rms_deg, 1.0);
}

TEST(ClosedLoop, RobotalkAt9600BaudDeliversAbout26FramesASecond) {
  const LoopResult r = run_closed_loop(run_of("circle", control::Method::predictive), 10.0);
  // Frames of 36-38 bytes back to back: 37.5-39.6 ms each.
  EXPECT_GT(r.mean_sample_interval_s, 0.0375);
  EXPECT_LT(r.mean_sample_interval_s, 0.0396);
}

TEST(ClosedLoop, TheMotorsStayInsideTheStabilizersRangeUnderRandomMotion) {
  // Random motion with motors.limits drawn tight around the starting aim, so that the aim
  // wanders to and past the stabilizer's ends (the limits less range_margin_deg): the motors
  // stop inside, never at the controller's stops. gazed's motor link takes one bound per axis
  // kind (|angle| <= the smaller end), so the ranges are symmetric: ±(|tilt| + 3°) and for the
  // pans ±(the larger |pan| + 3°); the two pans converge, one near each end.
  for (control::Method m :
       {control::Method::predictive, control::Method::differencing, control::Method::jacobian}) {
    for (std::int64_t seed : {1, 2}) {
      config::Config c = config::defaults();
      c.simulator.seed = seed;
      LoopOptions o = run_of("random", m, c);
      const std::array<double, 3> a0 = o.world.initial_motor_deg;
      const double tilt = std::abs(a0[0]) + 3.0,
                   pan = std::max(std::abs(a0[1]), std::abs(a0[2])) + 3.0;
      o.config.motors.limits.tilt_deg = {-tilt, tilt};
      o.config.motors.limits.pan_deg = {-pan, pan};
      const double margin = o.config.stabilization.range_margin_deg;
      std::array<double, 3> lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
      const LoopResult r = run_closed_loop(o, 60.0, [&](const TruthRecord& t) {
        for (std::size_t k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], t.motor_deg[k]);
          hi[k] = std::max(hi[k], t.motor_deg[k]);
        }
      });
      const double bound[3] = {tilt - margin, pan - margin, pan - margin};
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_LE(hi[k], bound[k] + 1e-9) << control::to_string(m) << " axis " << k;
        EXPECT_GE(lo[k], -bound[k] - 1e-9) << control::to_string(m) << " axis " << k;
        EXPECT_LE(r.world.max_abs_commanded_dps[k], 90.0);
      }
      EXPECT_EQ(r.controller.limit_stops, 0U);
      EXPECT_GT(r.host.status_counts[static_cast<std::size_t>(control::Status::target_unreachable)],
                0U)
          << "the aim must leave the range for the test to mean something";
    }
  }
}

// Without read-backs the axis models are timed by the controller's K answers alone
// (MotorLinkReport::Kind::executed -> Stabilizer::on_command_executed). Before the engine
// passed them on, this drifted 4.7° in 2 minutes (rms 2.7°).
TEST(ClosedLoop, DeadReckoningWithoutReadBacksDoesNotDrift) {
  // No P read-backs at all (motors.readback_hz 0): the model of each axis integrates the
  // commands, timed by the controller's replies; over two minutes no angle error builds up.
  // The bound is the same run with gazed's read-backs (5 Hz per axis), not an absolute
  // figure: dead reckoning must do as well as reading the angles back.
  config::Config c = config::defaults();
  LoopOptions with = run_of("circle", control::Method::predictive, c);
  with.read_jitter_s = 0.003;
  c.motors.readback_hz = 0;
  LoopOptions without = run_of("circle", control::Method::predictive, c);
  without.read_jitter_s = 0.003;
  // Without read-backs the start-up slew is confirmed by its deadline only (5 s, the angles
  // being unknown), during which the arm moves on: both runs are judged from 10 s.
  with.world.truth_from_s = without.world.truth_from_s = 10.0;
  const LoopResult a = run_closed_loop(with, 120.0), b = run_closed_loop(without, 120.0);
  EXPECT_GT(a.host.position_lines, 1000u);
  EXPECT_EQ(b.host.position_lines, 0u);
  EXPECT_EQ(b.final_phase, engine::Phase::stabilizing);
  EXPECT_LT(std::fabs(b.world.drift_deg), 0.01);
  EXPECT_LT(b.world.rms_deg, 1.2 * a.world.rms_deg) << b.world.rms_deg << " vs " << a.world.rms_deg;
}

TEST(ClosedLoop, TheScenariosTargetsReachGazedByReload) {
  // moving-target: a new leg every 5 s; the operator gives each as it starts (as gazectl would).
  LoopOptions o = run_of("moving-target", control::Method::predictive);
  ClosedLoop loop(o);
  const std::unique_ptr<Scenario> s = make_scenario("moving-target", 1);
  for (double t : {1.0, 7.0, 12.0, 17.0, 21.0}) {
    loop.run_until(t);
    const auto& st = loop.engine().config().stabilization;
    const TargetState leg = s->target(5.0 * std::floor(t / 5.0));  // at the leg's start
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(st.target_lab_mm[i], leg.position_lab[static_cast<Eigen::Index>(i)], 1e-9) << t;
      EXPECT_EQ(st.target_velocity_lab_mm_s[i], leg.velocity_lab[static_cast<Eigen::Index>(i)])
          << t;
    }
  }
  // At 21 s the fifth leg, the first again (the path repeats every four): 40 mm/s along y.
  EXPECT_EQ(loop.engine().config().stabilization.target_velocity_lab_mm_s,
            (std::array<double, 3>{0, 40, 0}));
}

TEST(ClosedLoop, MethodSwitchesDuringARun) {
  LoopOptions o = run_of("circle", control::Method::differencing);
  o.switches = {{20.0, control::Method::jacobian}, {10.0, control::Method::predictive}};  // any order
  std::vector<TruthRecord> rec;
  const LoopResult r = run_closed_loop(o, 30.0, [&](const TruthRecord& t) { rec.push_back(t); });
  ASSERT_GE(rec.size(), 29999u);  // every ms
  // Differencing's error on the circle is degrees; predictive from 10 s on pulls it down to
  // its own (under 0.1°, docs/stabilization.md) within the bumpless transfer's few tenths.
  EXPECT_GT(rec[9000].error_deg[0], 0.5);
  EXPECT_LT(rec[19000].error_deg[0], 0.1);
  EXPECT_EQ(r.final_phase, engine::Phase::stabilizing);
}

}  // namespace
}  // namespace gazed::sim
