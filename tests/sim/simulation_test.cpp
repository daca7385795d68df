// The closed-loop runner: determinism, configuration errors, flow control and FAULT handling,
// probocom, and the limits under random motion.
#include "gazed/sim/simulation.hpp"

#include "gazed/control/gaze_rate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace gazed::sim {
namespace {

SimConfig short_run(const char* scenario, control::Method method, double seconds) {
  SimConfig c;
  c.scenario = scenario;
  c.method = method;
  c.duration_s = seconds;
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Simulation, SameSeedSameResultBitForBit) {
  for (const char* scenario : {"random", "circle"}) {
    SimConfig c = short_run(scenario, control::Method::predictive, 20.0);
    c.stamp_jitter_s = 0.004;
    c.val.noise_mm = 0.2;
    c.seed = 42;
    std::vector<SimTruthRecord> ra, rb;
    const SimResult a = run_simulation(c, [&](const SimTruthRecord& r) { ra.push_back(r); });
    const SimResult b = run_simulation(c, [&](const SimTruthRecord& r) { rb.push_back(r); });
    EXPECT_TRUE(same_bits(a.all.rms_deg, b.all.rms_deg));
    EXPECT_TRUE(same_bits(a.all.p95_deg, b.all.p95_deg));
    EXPECT_TRUE(same_bits(a.all.max_deg, b.all.max_deg));
    EXPECT_TRUE(same_bits(a.drift_deg, b.drift_deg));
    EXPECT_EQ(a.commands_sent, b.commands_sent);
    ASSERT_EQ(ra.size(), rb.size());
    for (std::size_t i = 0; i < ra.size(); ++i) {
      ASSERT_TRUE(same_bits(ra[i].error_deg[0], rb[i].error_deg[0])) << i;
      ASSERT_TRUE(same_bits(ra[i].motor_deg[2], rb[i].motor_deg[2])) << i;
    }
    c.seed = 43;
    const SimResult d = run_simulation(c);
    EXPECT_FALSE(same_bits(a.all.rms_deg, d.all.rms_deg)) << scenario;
  }
}

TEST(Simulation, ConfigurationErrorsAreNamed) {
  SimConfig c;
  EXPECT_EQ(check(c), "");
  c.scenario = "spiral";
  EXPECT_NE(check(c).find("unknown scenario 'spiral'"), std::string::npos);
  c = SimConfig{};
  c.duration_s = -1;
  EXPECT_NE(check(c).find("duration_s"), std::string::npos);
  c = SimConfig{};
  c.stabilizer.window = 0;
  EXPECT_EQ(check(c), "stabilizer.window: must be at least 1");
}

TEST(Simulation, TheHostNeverHasMoreUnansweredCommandsThanTheBuffer) {
  SimConfig c = short_run("step", control::Method::predictive, 8.0);
  c.motor_baud = 115200;  // commands faster than the controller executes them
  c.val.baud = 115200;
  c.stabilizer.motor_baud = 115200;
  const SimResult r = run_simulation(c);
  EXPECT_LE(r.max_unanswered, 8);
  EXPECT_EQ(r.faults, 0U);
  EXPECT_EQ(r.fault_errors, 0U);
}

TEST(Simulation, WithoutFlowControlTheControllerFaultsAndSClearsIt) {
  // TR394 6.2: sending too often overflows the controller's input buffer. With both lines at
  // 115200 baud a VAL frame comes every ~3 ms and brings three velocity commands of under
  // 1 ms each, but the controller executes one every 5 ms.
  SimConfig c = short_run("circle", control::Method::predictive, 8.0);
  c.motor_baud = 115200;
  c.val.baud = 115200;
  c.stabilizer.motor_baud = 115200;
  c.flow_control = false;
  const SimResult r = run_simulation(c);
  EXPECT_GT(r.faults, 0U);
  EXPECT_GT(r.fault_errors, 0U);
  // The host clears each fault with S (dropping the velocities it had queued) and carries on.
  EXPECT_GT(r.samples, 2000U);
  EXPECT_GT(r.dropped_commands, 0U);
  EXPECT_GT(r.max_unanswered, 8);
}

TEST(Simulation, ProbocomRunsAtItsPollingRate) {
  SimConfig c = short_run("circle", control::Method::predictive, 30.0);
  c.val.protocol = ValProtocol::probocom;
  const SimResult r = run_simulation(c);
  // 2 bytes out, half a 60 ms loop on average, ~26 bytes back: about 17 Hz (TR394 4: ~15 Hz).
  EXPECT_GT(r.mean_sample_interval_s, 0.045);
  EXPECT_LT(r.mean_sample_interval_s, 0.075);
  // Integer O, A, T: O = -6.4 is read as -6, a 0.4° orientation error the host cannot see.
  EXPECT_GT(r.all.rms_deg, 0.1);
  EXPECT_LT(r.all.rms_deg, 1.0);
}

TEST(Simulation, RobotalkAt9600BaudDeliversAbout26FramesASecond) {
  const SimResult r = run_simulation(short_run("circle", control::Method::predictive, 10.0));
  // Frames of 36-38 bytes back to back: 37.5-39.6 ms each.
  EXPECT_GT(r.mean_sample_interval_s, 0.0375);
  EXPECT_LT(r.mean_sample_interval_s, 0.0396);
}

TEST(Simulation, TheMotorsStayInsideTheStabilizersRangeUnderRandomMotion) {
  // Random motion with the stabilizer's range drawn tight around the starting aim, so that the
  // aim wanders to and past its ends: the motors stop inside, never at the controller's stops.
  const kin::HeadModel head;
  const auto start = make_scenario("random", 1)->arm(0.0);
  const kin::AimResult a0 = head.aim(control::loc_from_pose(start.position_lab, start.lab_from_tool),
                                     make_scenario("random", 1)->target(0.0).position_lab);
  ASSERT_TRUE(a0.ok());
  for (control::Method m : {control::Method::predictive, control::Method::differencing, control::Method::jacobian}) {
    for (std::uint64_t seed : {1ULL, 2ULL}) {
      SimConfig c = short_run("random", m, 60.0);
      c.seed = seed;
      c.stabilizer.tilt_limits.min_rad = a0.angles.tilt - kin::deg_to_rad(2.0);
      c.stabilizer.tilt_limits.max_rad = a0.angles.tilt + kin::deg_to_rad(2.0);
      c.stabilizer.pan_limits.min_rad = std::min(a0.angles.pan_left, a0.angles.pan_right) - kin::deg_to_rad(2.0);
      c.stabilizer.pan_limits.max_rad = std::max(a0.angles.pan_left, a0.angles.pan_right) + kin::deg_to_rad(2.0);
      const SimResult r = run_simulation(c);
      const control::AxisLimits* lim[3] = {&c.stabilizer.tilt_limits, &c.stabilizer.pan_limits, &c.stabilizer.pan_limits};
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_LE(r.max_angle_deg[k], kin::rad_to_deg(lim[k]->max_rad) + 1e-9) << control::to_string(m) << " axis " << k;
        EXPECT_GE(r.min_angle_deg[k], kin::rad_to_deg(lim[k]->min_rad) - 1e-9) << control::to_string(m) << " axis " << k;
        EXPECT_LE(r.max_abs_command_dps[k], 90.0);
      }
      EXPECT_EQ(r.limit_stops, 0U);
      EXPECT_GT(r.status_counts[static_cast<std::size_t>(control::Status::target_unreachable)], 0U)
          << "the aim must leave the range for the test to mean something";
    }
  }
}

TEST(Simulation, DeadReckoningWithoutReadBacksDoesNotDrift) {
  // No P read-backs after start-up: the model of each axis integrates the commands, timed by
  // the controller's replies; over two minutes no angle error builds up.
  SimConfig c = short_run("circle", control::Method::predictive, 120.0);
  c.readback_every = 0;
  c.stamp_jitter_s = 0.003;
  const SimResult r = run_simulation(c);
  EXPECT_EQ(r.readbacks, 3U);  // the start-up reads only
  EXPECT_LT(std::fabs(r.drift_deg), 0.01);
  EXPECT_LT(r.all.rms_deg, 0.05);
}

TEST(Simulation, MethodSwitchesDuringARun) {
  SimConfig c = short_run("circle", control::Method::differencing, 30.0);
  c.switches = {{10.0, control::Method::predictive}, {20.0, control::Method::jacobian}};
  std::vector<SimTruthRecord> rec;
  run_simulation(c, [&](const SimTruthRecord& r) { rec.push_back(r); });
  // Predictive from 10 s on pulls the differencing error (degrees) down to hundredths.
  EXPECT_GT(rec[9000].error_deg[0], 0.5);
  EXPECT_LT(rec[19000].error_deg[0], 0.05);
}

}  // namespace
}  // namespace gazed::sim
