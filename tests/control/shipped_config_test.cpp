// The stabilizer's configuration as gazed ships it: config's parameter table through the engine's
// binding. control/ writes no tunable value, so every tunable field starts unset and the check
// refuses it naming the field; the binding of the defaults sets every one of them.
#include "gazed/control/stabilizer.hpp"

#include "shipped.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace gazed::control {
namespace {

using test::shipped_config;

TEST(ShippedConfig, PassesTheStabilizersCheck) {
  const ConfigError e = check_config(shipped_config());
  EXPECT_TRUE(e.ok()) << e.field << ": " << e.problem;
}

TEST(ShippedConfig, NothingIsSetWithoutTheTable) {
  EXPECT_STREQ(check_config(StabilizerConfig{}).field, "method");
  const kin::HeadModel head;
  Stabilizer s(head, StabilizerConfig{});
  EXPECT_EQ(s.last().status, Status::invalid_config);
}

// Each tunable field (and each member of the composite ones) put back to its unset value in the
// shipped configuration: the check refuses it under the field's name. So a configuration that
// passes the check has every one of them set, and the shipped one (above) does.
TEST(ShippedConfig, EveryTunableFieldLeftUnsetIsRefusedByName) {
  const StabilizerConfig unset{};
  struct Case {
    const char* field;
    std::function<void(StabilizerConfig&)> reset;
  };
  const std::vector<Case> cases{
      {"method", [&](StabilizerConfig& c) { c.method = unset.method; }},
      {"pid_input", [&](StabilizerConfig& c) { c.pid_input = unset.pid_input; }},
      {"window", [&](StabilizerConfig& c) { c.window = unset.window; }},
      {"send_every", [&](StabilizerConfig& c) { c.send_every = unset.send_every; }},
      {"predictive.send_every",
       [&](StabilizerConfig& c) { c.predictive.send_every = unset.predictive.send_every; }},
      {"tilt_pid", [&](StabilizerConfig& c) { c.tilt_pid.kp = unset.tilt_pid.kp; }},
      {"tilt_pid", [&](StabilizerConfig& c) { c.tilt_pid.ki = unset.tilt_pid.ki; }},
      {"tilt_pid", [&](StabilizerConfig& c) { c.tilt_pid.kd = unset.tilt_pid.kd; }},
      {"tilt_pid", [&](StabilizerConfig& c) { c.tilt_pid.c = unset.tilt_pid.c; }},
      {"tilt_pid", [&](StabilizerConfig& c) { c.tilt_pid.kg = unset.tilt_pid.kg; }},
      {"pan_pid", [&](StabilizerConfig& c) { c.pan_pid = unset.pan_pid; }},
      {"predictive.position",
       [&](StabilizerConfig& c) { c.predictive.position.alpha = unset.predictive.position.alpha; }},
      {"predictive.position",
       [&](StabilizerConfig& c) { c.predictive.position.beta = unset.predictive.position.beta; }},
      {"predictive.position",
       [&](StabilizerConfig& c) { c.predictive.position.gamma = unset.predictive.position.gamma; }},
      {"predictive.rotation",
       [&](StabilizerConfig& c) { c.predictive.rotation = unset.predictive.rotation; }},
      {"predictive.feedback_gain_per_s",
       [&](StabilizerConfig& c) {
         c.predictive.feedback_gain_per_s = unset.predictive.feedback_gain_per_s;
       }},
      {"predictive.readback_gain",
       [&](StabilizerConfig& c) { c.predictive.readback_gain = unset.predictive.readback_gain; }},
      {"tilt_limits",
       [&](StabilizerConfig& c) { c.tilt_limits.min_rad = unset.tilt_limits.min_rad; }},
      {"tilt_limits",
       [&](StabilizerConfig& c) { c.tilt_limits.max_rad = unset.tilt_limits.max_rad; }},
      {"tilt_limits",
       [&](StabilizerConfig& c) {
         c.tilt_limits.max_velocity_rad_s = unset.tilt_limits.max_velocity_rad_s;
       }},
      {"tilt_limits",
       [&](StabilizerConfig& c) {
         c.tilt_limits.max_acceleration_rad_s2 = unset.tilt_limits.max_acceleration_rad_s2;
       }},
      {"pan_limits", [&](StabilizerConfig& c) { c.pan_limits = unset.pan_limits; }},
      {"controller_tilt_range",
       [&](StabilizerConfig& c) { c.controller_tilt_range.min = unset.controller_tilt_range.min; }},
      {"controller_pan_range",
       [&](StabilizerConfig& c) { c.controller_pan_range.max = unset.controller_pan_range.max; }},
      {"motor_lag_s", [&](StabilizerConfig& c) { c.motor_lag_s = unset.motor_lag_s; }},
      {"stale_after_s", [&](StabilizerConfig& c) { c.stale_after_s = unset.stale_after_s; }},
      {"restart_gap_s", [&](StabilizerConfig& c) { c.restart_gap_s = unset.restart_gap_s; }},
      {"bumpless_tau_s", [&](StabilizerConfig& c) { c.bumpless_tau_s = unset.bumpless_tau_s; }},
  };
  for (const Case& k : cases) {
    StabilizerConfig c = shipped_config();
    k.reset(c);
    const ConfigError e = check_config(c);
    ASSERT_FALSE(e.ok()) << k.field << " unset passed the check";
    EXPECT_STREQ(e.field, k.field);
  }
}

// The values the binding hands the stabilizer, worked from docs/config.md's table of defaults:
// TR394 7's PID gains and 6.2's window and threshold, the fading-memory gains of theta 0.6,
// motors.limits (±40°, ±60°, 90 °/s, 1000 °/s²) with the 1° margin, 9600 8N1, the 20 ms lag,
// the 250 ms watchdog, the 500 ms restart gap and the 200 ms bumpless transfer.
TEST(ShippedConfig, IsTheParameterTablesDefaultsInTheStabilizersUnits) {
  const StabilizerConfig c = shipped_config();
  EXPECT_EQ(c.method, Method::predictive);
  EXPECT_EQ(c.pid_input, PidInput::desired_velocity);
  EXPECT_EQ(c.window, 10u);
  EXPECT_EQ(c.send_every, 4);
  EXPECT_EQ(c.predictive.send_every, 1);
  EXPECT_EQ(c.tilt_pid, (PidGains{1.5, 0.1, 0.5, 0.46, 0.58}));
  EXPECT_EQ(c.pan_pid, (PidGains{1.0, 0.1, 0.5, 0.46, 0.58}));
  const std::pair<AbgGains, double> filters[] = {{c.predictive.position, 0.6},
                                                  {c.predictive.rotation, 0.7}};
  for (const auto& [g, theta] : filters) {
    EXPECT_NEAR(g.alpha, 1 - theta * theta * theta, 1e-12);
    EXPECT_NEAR(g.beta, 1.5 * (1 - theta) * (1 - theta) * (1 + theta), 1e-12);
    EXPECT_NEAR(g.gamma, 0.5 * (1 - theta) * (1 - theta) * (1 - theta), 1e-12);
  }
  EXPECT_EQ(c.predictive.feedback_gain_per_s, 15.0);
  EXPECT_EQ(c.predictive.readback_gain, 1.0);
  const double deg = std::acos(-1.0) / 180.0;
  EXPECT_NEAR(c.tilt_limits.min_rad, -39 * deg, 1e-12);
  EXPECT_NEAR(c.tilt_limits.max_rad, 39 * deg, 1e-12);
  EXPECT_NEAR(c.pan_limits.min_rad, -59 * deg, 1e-12);
  EXPECT_NEAR(c.pan_limits.max_rad, 59 * deg, 1e-12);
  for (const AxisLimits& l : {c.tilt_limits, c.pan_limits}) {
    EXPECT_NEAR(l.max_velocity_rad_s, 90 * deg, 1e-12);
    EXPECT_NEAR(l.max_acceleration_rad_s2, 1000 * deg, 1e-9);
  }
  EXPECT_NEAR(c.controller_tilt_range.min, -40 * deg, 1e-12);
  EXPECT_NEAR(c.controller_tilt_range.max, 40 * deg, 1e-12);
  EXPECT_NEAR(c.controller_pan_range.min, -60 * deg, 1e-12);
  EXPECT_NEAR(c.controller_pan_range.max, 60 * deg, 1e-12);
  EXPECT_NEAR(c.motor_delay_s, 0.0025, 1e-15);  // half of PROTOCOLS.md's 5 ms tick
  EXPECT_NEAR(c.motor_lag_s, 0.020, 1e-15);
  EXPECT_NEAR(c.stale_after_s, 0.250, 1e-15);
  EXPECT_NEAR(c.restart_gap_s, 0.500, 1e-15);
  EXPECT_NEAR(c.bumpless_tau_s, 0.200, 1e-15);
  EXPECT_GT(c.history_capacity, c.window);
}

}  // namespace
}  // namespace gazed::control
