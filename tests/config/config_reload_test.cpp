// SIGHUP reload rules (reload.hpp, docs/config.md "Reload").

#include "gazed/config/load.hpp"
#include "gazed/config/params.hpp"
#include "gazed/config/reload.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

namespace gazed::config {
namespace {

using ::testing::HasSubstr;

Config load(const std::string& text) {
  const LoadResult r = parse_config(text, "gazed.yaml");
  EXPECT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
  return r.ok() ? *r.config : defaults();
}

TEST(ConfigReload, TheSameFileChangesNothing) {
  const ReloadDecision d = check_reload(defaults(), load("log: {level: info}\n"));
  EXPECT_TRUE(d.accepted);
  EXPECT_TRUE(d.changes.empty());
  EXPECT_TRUE(d.refusals.empty());
}

TEST(ConfigReload, ReloadableChangesAreAcceptedAndListed) {
  const Config running = defaults();
  const Config candidate = load(
      "stabilization:\n  mode: differencing\n  target_lab_mm: [2000, -170, 805]\n"
      "  pid: {tilt: {kp: 2}}\nwatchdog: {stream_timeout_ms: 300}\nmotors: {limits: {velocity_dps: "
      "60}}\n");
  const ReloadDecision d = check_reload(running, candidate);
  EXPECT_TRUE(d.accepted);
  EXPECT_TRUE(d.refusals.empty());
  ASSERT_EQ(d.changes.size(), 5u);
  // In declaration order, values as YAML text.
  EXPECT_EQ(d.changes[0].path, "motors.limits.velocity_dps");
  EXPECT_EQ(d.changes[0].old_value, "90");
  EXPECT_EQ(d.changes[0].new_value, "60");
  EXPECT_EQ(d.changes[1].path, "stabilization.mode");
  EXPECT_EQ(d.changes[1].old_value, "predictive");
  EXPECT_EQ(d.changes[1].new_value, "differencing");
  EXPECT_EQ(d.changes[2].path, "stabilization.target_lab_mm");
  EXPECT_EQ(d.changes[2].new_value, "[2000, -170, 805]");
  EXPECT_EQ(d.changes[3].path, "stabilization.pid.tilt.kp");
  EXPECT_EQ(d.changes[3].old_value, "1.5");
  EXPECT_EQ(d.changes[4].path, "watchdog.stream_timeout_ms");
  for (const FieldChange& c : d.changes) EXPECT_TRUE(c.reloadable) << c.path;
}

TEST(ConfigReload, ANonReloadableChangeRefusesTheWholeFile) {
  const Config running = load("val: {device: /dev/ttyS0}\n");
  const Config candidate = load("val: {device: /dev/ttyS1}\nstabilization: {mode: jacobian}\n");
  const ReloadDecision d = check_reload(running, candidate);
  EXPECT_FALSE(d.accepted);
  ASSERT_EQ(d.changes.size(), 2u);  // both listed, neither applied
  ASSERT_EQ(d.refusals.size(), 1u);
  EXPECT_EQ(d.refusals[0],
            "val.device: \"/dev/ttyS0\" -> \"/dev/ttyS1\" is not reloadable (restart gazed to "
            "change it)");
}

TEST(ConfigReload, TheSocketAndTheHeadNeedARestart) {
  const Config running = defaults();
  for (const char* text :
       {"control: {socket: /run/gazed/other.sock}\n", "control: {socket_mode: 0600}\n",
        "head: {tool: [0, 0, 100, 90, -90, 0]}\n", "head: {profile: tr259}\n",
        "val: {protocol: probocom}\n", "motors: {in_flight: 1}\n",
        "realtime: {lock_memory: true}\n"}) {
    const ReloadDecision d = check_reload(running, load(text));
    EXPECT_FALSE(d.accepted) << text;
    EXPECT_EQ(d.refusals.size(), 1u) << text;
  }
  const ReloadDecision tool =
      check_reload(running, load("head: {tool: [0, 0, 100, 90, -90, 0]}\n"));
  ASSERT_EQ(tool.changes.size(), 1u);
  EXPECT_EQ(tool.changes[0].old_value, "nulltool");
  EXPECT_EQ(tool.changes[0].new_value, "[0, 0, 100, 90, -90, 0]");
}

// The reload policy, key by key (docs/config.md "Reload"): lines, links, the socket and its
// limits, the head, the arm, logging, recording, the process and the simulated world need a
// restart; what the Engine reads (rates, limits, gains, target, watchdog) may change at a
// sample boundary, and Engine::reload applies each of those (tests/daemon/engine_test.cpp).
TEST(ConfigReload, ThePolicyIsAsDocumented) {
  const std::set<std::string> restart{"val.device",
                                      "val.baud",
                                      "val.data_bits",
                                      "val.parity",
                                      "val.stop_bits",
                                      "val.flow_control",
                                      "val.reopen_backoff_ms",
                                      "val.protocol",
                                      "val.reply_timeout_ms",
                                      "val.probocom_request",
                                      "val.joint_step_deg",
                                      "motors.device",
                                      "motors.tilt",
                                      "motors.left",
                                      "motors.right",
                                      "motors.baud",
                                      "motors.data_bits",
                                      "motors.parity",
                                      "motors.stop_bits",
                                      "motors.flow_control",
                                      "motors.reopen_backoff_ms",
                                      "motors.buffer_size",
                                      "motors.in_flight",
                                      "motors.reply_timeout_ms",
                                      "head.profile",
                                      "head.tool",
                                      "arm.model",
                                      "arm.dh",
                                      "arm.base",
                                      "arm.t6",
                                      "control.socket",
                                      "control.socket_mode",
                                      "control.max_line_bytes",
                                      "control.max_clients",
                                      "control.max_watch_hz",
                                      "record.path",
                                      "log.level",
                                      "log.status_interval_s",
                                      "calibration.path",
                                      "realtime.sched_fifo_priority",
                                      "realtime.lock_memory",
                                      "simulator.scenario",
                                      "simulator.seed",
                                      "simulator.motor_lag_ms",
                                      "simulator.motor_dead_time_ms",
                                      "simulator.motor_warmup_s",
                                      "simulator.motor_warm_lag_ms",
                                      "simulator.motor_warm_dead_time_ms"};
  std::set<std::string> seen;
  for (const ParamInfo& p : parameters()) {
    EXPECT_EQ(p.reloadable, !restart.contains(p.path)) << p.path;
    seen.insert(p.path);
  }
  for (const std::string& k : restart) EXPECT_TRUE(seen.contains(k)) << k << " is not declared";
}

TEST(ConfigReload, EveryDeclaredFieldTakesPartInTheDiff) {
  // Change one key at a time through YAML; the diff names exactly that key.
  const Config base = defaults();
  const std::map<std::string, std::string> other_value{
      {"val.device", "/dev/ttyS9"},
      {"val.baud", "19200"},
      {"val.data_bits", "7"},
      {"val.parity", "odd"},
      {"val.stop_bits", "2"},
      {"val.flow_control", "rtscts"},
      {"val.reopen_backoff_ms", "[100, 6000]"},
      {"val.protocol", "probocom"},
      {"val.poll_hz", "10"},
      {"val.reply_timeout_ms", "200"},
      {"val.probocom_request", "J"},
      {"val.joint_step_deg", "0.05"},
      {"motors.device", "/dev/ttyS8"},
      {"motors.baud", "4800"},
      {"motors.data_bits", "5"},
      {"motors.parity", "even"},
      {"motors.stop_bits", "2"},
      {"motors.flow_control", "xonxoff"},
      {"motors.reopen_backoff_ms", "[10, 5000]"},
      {"motors.buffer_size", "9"},
      {"motors.in_flight", "1"},
      {"motors.readback_hz", "0"},
      {"motors.reply_timeout_ms", "100"},
      {"motors.limits.tilt_deg", "[-40, 30]"},
      {"motors.limits.pan_deg", "[-61, 60]"},
      {"motors.limits.velocity_dps", "89.5"},
      {"motors.limits.acceleration_dps2", "200"},
      {"motors.delay_ms", "0"},
      {"motors.dead_time_ms", "5"},
      {"motors.timing", "configured"},
      {"motors.dead_time_range_ms", "[1, 40]"},
      {"motors.lag_range_ms", "[1, 40]"},
      {"head.profile", "tr394-text"},
      {"head.tool", "flange_tool"},
      {"arm.model", "puma560"},
      {"arm.base", "[0, 0, 10, 0, 0, 0]"},
      {"arm.t6", "[0, 0, 0, 0, 0, 0]"},
      {"stabilization.mode", "jacobian"},
      {"stabilization.target_lab_mm", "[2140, -170, 806]"},
      {"stabilization.target_velocity_lab_mm_s", "[0, 0, 1]"},
      {"stabilization.window", "11"},
      {"stabilization.send_every", "1"},
      {"stabilization.pid.tilt.kp", "1.4"},
      {"stabilization.pid.tilt.ki", "0"},
      {"stabilization.pid.tilt.kd", "0"},
      {"stabilization.pid.tilt.c", "0.9"},
      {"stabilization.pid.tilt.kg", "1"},
      {"stabilization.pid.pan.kp", "1.1"},
      {"stabilization.pid.pan.ki", "0.2"},
      {"stabilization.pid.pan.kd", "0.4"},
      {"stabilization.pid.pan.c", "0.5"},
      {"stabilization.pid.pan.kg", "0.6"},
      {"stabilization.pid_input", "velocity_error"},
      {"stabilization.bumpless_tau_ms", "0"},
      {"stabilization.restart_gap_ms", "1000"},
      {"stabilization.range_margin_deg", "0"},
      {"stabilization.residual_gate_deg", "0.2"},
      {"stabilization.predictive.position.alpha", "0.6"},
      {"stabilization.predictive.position.beta", "0.2"},
      {"stabilization.predictive.position.gamma", "0"},
      {"stabilization.predictive.rotation.alpha", "0.7"},
      {"stabilization.predictive.rotation.beta", "0.3"},
      {"stabilization.predictive.rotation.gamma", "0.01"},
      {"stabilization.predictive.readback_gain", "0.5"},
      {"stabilization.predictive.maneuver.enabled", "false"},
      {"stabilization.predictive.maneuver.position.alpha", "0.9"},
      {"stabilization.predictive.maneuver.position.beta", "0.7"},
      {"stabilization.predictive.maneuver.position.gamma", "0.1"},
      {"stabilization.predictive.maneuver.rotation.alpha", "0.95"},
      {"stabilization.predictive.maneuver.rotation.beta", "0.8"},
      {"stabilization.predictive.maneuver.rotation.gamma", "0.12"},
      {"stabilization.predictive.maneuver.memory", "0.5"},
      {"stabilization.predictive.send_every", "4"},
      {"stabilization.predictive.feedback_gain_per_s", "0"},
      {"tracker.filter_theta", "0.5"},
      {"tracker.filter_degree", "2"},
      {"tracker.depth_theta", "0.8"},
      {"tracker.stale_after_ms", "250"},
      {"tracker.coast_ms", "100"},
      {"tracker.stop_ms", "400"},
      {"tracker.max_rate_hz", "60"},
      {"tracker.burst", "2"},
      {"tracker.max_future_ms", "1"},
      {"tracker.max_age_ms", "300"},
      {"tracker.max_gap_mm", "8"},
      {"tracker.compensate_latency", "false"},
      {"watchdog.stream_timeout_ms", "300"},
      {"control.socket", "/run/g.sock"},
      {"control.socket_mode", "0666"},
      {"control.max_line_bytes", "256"},
      {"control.max_clients", "1"},
      {"control.max_watch_hz", "1"},
      {"record.path", "/tmp/x.gazecap"},
      {"log.level", "warn"},
      {"log.status_interval_s", "1"},
      {"calibration.path", "/tmp/cal.yaml"},
      {"realtime.sched_fifo_priority", "10"},
      {"realtime.lock_memory", "true"},
      {"simulator.scenario", "random"},
      {"simulator.seed", "0"},
      {"simulator.motor_lag_ms", "0"},
      {"simulator.motor_dead_time_ms", "1"},
      {"simulator.motor_warmup_s", "1"},
      {"simulator.motor_warm_lag_ms", "1"},
      {"simulator.motor_warm_dead_time_ms", "1"}};
  for (const ParamInfo& p : parameters()) {
    if (p.path == "motors.tilt" || p.path == "motors.left" || p.path == "motors.right" ||
        p.path == "arm.dh")
      continue;  // below
    const auto it = other_value.find(p.path);
    ASSERT_NE(it, other_value.end()) << p.path << " has no test value";
    // Build nested YAML from the dotted path.
    std::string yaml, close;
    std::string_view rest = p.path;
    for (std::size_t dot; (dot = rest.find('.')) != std::string_view::npos;
         rest.remove_prefix(dot + 1)) {
      yaml += std::string(rest.substr(0, dot)) + ": {";
      close += "}";
    }
    yaml += std::string(rest) + ": " + it->second + close + "\n";
    const std::vector<FieldChange> changes = diff(base, load(yaml));
    ASSERT_EQ(changes.size(), 1u) << yaml;
    EXPECT_EQ(changes[0].path, p.path);
    EXPECT_EQ(changes[0].reloadable, p.reloadable);
  }
  const std::vector<FieldChange> axes =
      diff(base, load("motors: {tilt: /dev/a, left: /dev/b, right: /dev/c}\n"));
  ASSERT_EQ(axes.size(), 3u);
  EXPECT_EQ(axes[0].path, "motors.tilt");
  EXPECT_EQ(axes[1].path, "motors.left");
  EXPECT_EQ(axes[2].path, "motors.right");
  // arm.dh is given with arm.model custom only.
  const std::vector<FieldChange> arm = diff(
      base, load("arm: {model: custom, dh: [[0, 0, 0, 0, 1], [0, 0, 0, 0, 1], [0, 0, 0, 0, 1], "
                 "[0, 0, 0, 0, 1], [0, 0, 0, 0, 1], [0, 0, 0, 0, 1]]}\n"));
  ASSERT_EQ(arm.size(), 2u);
  EXPECT_EQ(arm[0].path, "arm.model");
  EXPECT_EQ(arm[1].path, "arm.dh");
  EXPECT_FALSE(arm[1].reloadable);
}

}  // namespace
}  // namespace gazed::config
