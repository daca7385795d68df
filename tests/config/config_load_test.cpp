// Loading gazed.yaml: defaults, every key reaching its own field, and every kind of error with
// its line (config/include/gazed/config/load.hpp, docs/config.md).

#include "gazed/config/load.hpp"
#include "gazed/config/params.hpp"
#include "gazed/config/reload.hpp"
#include "gazed/kinematics/loc.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>
#include <string>

namespace gazed::config {
namespace {

using ::testing::HasSubstr;

LoadResult parse(const std::string& text) { return parse_config(text, "gazed.yaml", "/etc/gazed"); }

// The one error about `key`; fails the test when there is not exactly one.
Error only_error(const LoadResult& r, const std::string& key) {
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.config.has_value());
  std::vector<Error> found;
  for (const Error& e : r.errors) {
    if (e.key == key) found.push_back(e);
  }
  EXPECT_EQ(found.size(), 1u) << "errors about " << key << ": "
                              << ::testing::PrintToString(r.messages());
  return found.empty() ? Error{} : found.front();
}

// --- 1. Defaults: the numbers of the reports and of PROTOCOLS.md

TEST(ConfigDefaults, EmptyFileGivesTheDeclaredDefaults) {
  for (const char* text : {"", "# nothing but a comment\n", "val:\nmotors:\nlog: {}\n"}) {
    const LoadResult r = parse(text);
    ASSERT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
    EXPECT_TRUE(diff(defaults(), *r.config).empty()) << text;
  }
}

TEST(ConfigDefaults, AreTheReportsAndProtocolsNumbers) {
  const Config c = defaults();
  // PROTOCOLS.md: 9600 baud, 8 data bits, no parity, 1 stop bit, no flow control, buffer of 8,
  // tilt ±40°, pans ±60°, |v| <= 90 °/s.
  for (const SerialSettings* s : {static_cast<const SerialSettings*>(&c.val),
                                  static_cast<const SerialSettings*>(&c.motors)}) {
    EXPECT_EQ(s->baud, 9600);
    EXPECT_EQ(s->data_bits, 8);
    EXPECT_EQ(s->parity, Parity::none);
    EXPECT_EQ(s->stop_bits, 1);
    EXPECT_EQ(s->flow_control, FlowControl::none);
    EXPECT_EQ(s->reopen_backoff_ms, (Interval<int>{100, 5000}));
    EXPECT_EQ(s->bits_per_byte(), 10);
  }
  EXPECT_TRUE(c.val.simulated());
  EXPECT_EQ(c.val.protocol, Protocol::robotalk);
  EXPECT_EQ(c.val.poll_hz, 15.0);  // TR394 4: probocom at about 15 Hz
  EXPECT_EQ(c.val.reply_timeout_ms, 250);
  EXPECT_EQ(c.val.probocom_request, PollRequest::location);  // PROTOCOLS.md: L
  EXPECT_EQ(c.val.joint_step_deg, 0.1);                      // VAL prints one decimal
  EXPECT_TRUE(c.motors.simulated());
  EXPECT_FALSE(c.motors.per_axis());
  EXPECT_EQ(c.motors.buffer_size, 8);
  EXPECT_EQ(c.motors.in_flight, 4);  // half the buffer (docs/stabilization.md "Tuning")
  EXPECT_EQ(c.motors.readback_hz, 5.0);
  EXPECT_EQ(c.motors.limits.tilt_deg, (Interval<double>{-40, 40}));
  EXPECT_EQ(c.motors.limits.pan_deg, (Interval<double>{-60, 60}));
  EXPECT_EQ(c.motors.limits.velocity_dps, 90.0);
  EXPECT_GT(c.motors.limits.acceleration_dps2, 0.0);
  EXPECT_EQ(c.motors.delay_ms, 20.0);
  EXPECT_EQ(c.head.profile, "tr394");
  EXPECT_EQ(c.head.tool_kind, ToolKind::nulltool);
  EXPECT_EQ(c.stabilization.mode, control::Method::predictive);
  // TR394 7: target (2140, -170, 805); TR394 6.2: window 10, threshold 4.
  EXPECT_EQ(c.stabilization.target_lab_mm, (std::array<double, 3>{2140, -170, 805}));
  EXPECT_EQ(c.stabilization.target_velocity_lab_mm_s, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(c.stabilization.window, 10);
  EXPECT_EQ(c.stabilization.send_every, 4);
  // TR394 7: tilt (1.5, 0.1, 0.5, 0.46, 0.58), pan (1.0, 0.1, 0.5, 0.46, 0.58).
  EXPECT_EQ(c.stabilization.pid.tilt, (control::PidGains{1.5, 0.1, 0.5, 0.46, 0.58}));
  EXPECT_EQ(c.stabilization.pid.pan, (control::PidGains{1.0, 0.1, 0.5, 0.46, 0.58}));
  EXPECT_EQ(c.stabilization.pid_input, control::PidInput::desired_velocity);
  // Fading-memory g-h-k gains (docs/config.md): theta 0.6 for the position, 0.7 for the
  // orientation (docs/stabilization.md "Tuning"), 0.35 for both of the maneuver filter
  // ("Changes of motion"), which is on with memory 0.9.
  const std::pair<control::AbgGains, double> filters[] = {
      {c.stabilization.predictive.position, 0.6},
      {c.stabilization.predictive.rotation, 0.7},
      {c.stabilization.predictive.maneuver.position, 0.35},
      {c.stabilization.predictive.maneuver.rotation, 0.35}};
  EXPECT_TRUE(c.stabilization.predictive.maneuver.enabled);
  EXPECT_EQ(c.stabilization.predictive.maneuver.memory, 0.9);
  for (const auto& [f, theta] : filters) {
    EXPECT_NEAR(f.alpha, 1 - std::pow(theta, 3), 1e-12);
    EXPECT_NEAR(f.beta, 1.5 * std::pow(1 - theta, 2) * (1 + theta), 1e-12);
    EXPECT_NEAR(f.gamma, std::pow(1 - theta, 3) / 2, 1e-12);
  }
  EXPECT_EQ(c.stabilization.predictive.feedback_gain_per_s, 15.0);
  EXPECT_EQ(c.stabilization.predictive.send_every, 1);
  EXPECT_EQ(c.watchdog.stream_timeout_ms, 250);
  EXPECT_EQ(c.control.socket, "/run/gazed/gazed.sock");
  EXPECT_EQ(c.control.socket_mode, 6 * 64 + 6 * 8);  // 0660
  EXPECT_EQ(c.control.max_line_bytes, 65536);
  EXPECT_FALSE(c.record.enabled());
  EXPECT_EQ(c.log.level, LogLevel::info);
  EXPECT_EQ(c.calibration.path, "/var/lib/gazed/calibration.yaml");
  EXPECT_EQ(c.realtime.sched_fifo_priority, 0);
  EXPECT_FALSE(c.realtime.lock_memory);
  EXPECT_EQ(c.simulator.scenario, Scenario::circle);
}

// The named tools are VAL's: NULLTOOL^-1 FLANGE_TOOL = Rot_x(-90) (ERRATA conventions, A8).
TEST(ConfigDefaults, NamedToolsAreValsNulltoolAndFlangeTool) {
  const LoadResult nt = parse("head: {tool: nulltool}\n");
  const LoadResult ft = parse("head: {tool: flange_tool}\n");
  ASSERT_TRUE(nt.ok());
  ASSERT_TRUE(ft.ok());
  const kin::Transform a8 = kin::relative_transform(nt.config->head.tool()).inverse() *
                            kin::relative_transform(ft.config->head.tool());
  Eigen::Matrix4d rot_x_minus_90;
  rot_x_minus_90 << 1, 0, 0, 0,  //
      0, 0, 1, 0,                //
      0, -1, 0, 0,               //
      0, 0, 0, 1;
  EXPECT_LT((a8.matrix() - rot_x_minus_90).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((kin::relative_transform(nt.config->head.tool()).matrix() -
             kin::relative_transform(kin::nulltool()).matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

// --- 2. Every key reaches its own field (expectations written here, field by field)

const char* const kEveryKeyChanged = R"(val:
  device: /dev/ttyS0
  baud: 19200
  data_bits: 7
  parity: even
  stop_bits: 2
  flow_control: rtscts
  reopen_backoff_ms: [50, 8000]
  protocol: probocom
  poll_hz: 12.5
  reply_timeout_ms: 300
  probocom_request: J
  joint_step_deg: 0.01
motors:
  device: /dev/ttyS1
  tilt: ""
  left: ""
  right: ""
  baud: 38400
  data_bits: 6
  parity: odd
  stop_bits: 2
  flow_control: xonxoff
  reopen_backoff_ms: [200, 2000]
  buffer_size: 16
  in_flight: 3
  readback_hz: 2.5
  reply_timeout_ms: 150
  limits:
    tilt_deg: [-30, 35]
    pan_deg: [-50, 55]
    velocity_dps: 45
    acceleration_dps2: 500
  delay_ms: 30
  dead_time_ms: 4
  timing: configured
  dead_time_range_ms: [1, 50]
  lag_range_ms: [3, 70]
head:
  profile: tr259
  tool: [1, 2, 3, 4, 5, 6]
arm:
  model: custom
  dh:
    - [0, 0, 90, 0, 1]
    - [0, 431.8, 0, 0, 1]
    - [150.05, 20.3, -90, 0, 1]
    - [431.8, 0, 90, 0, 1]
    - [0, 0, -90, 0, 1]
    - [0, 0, 0, 90, -1]
  base: [10, 20, 30, 0, 0, 45]
  t6: [0, 0, 100, 90, -90, 0]
stabilization:
  mode: jacobian
  target_lab_mm: [11300, -82.55, 1214.3]
  target_velocity_lab_mm_s: [1, -2, 3]
  window: 12
  send_every: 3
  pid_input: velocity_error
  pid:
    tilt: {kp: 1.1, ki: 0.2, kd: 0.3, c: 0.4, kg: 0.5}
    pan: {kp: 2.1, ki: 0.25, kd: 0.35, c: 0.45, kg: 0.55}
  bumpless_tau_ms: 150
  restart_gap_ms: 700
  range_margin_deg: 2
  residual_gate_deg: 0.5
  predictive:
    position: {alpha: 0.5, beta: 0.2, gamma: 0.01}
    rotation: {alpha: 0.6, beta: 0.25, gamma: 0.02}
    feedback_gain_per_s: 3
    readback_gain: 0.5
    send_every: 2
    maneuver:
      enabled: false
      position: {alpha: 0.9, beta: 0.7, gamma: 0.1}
      rotation: {alpha: 0.95, beta: 0.8, gamma: 0.12}
      memory: 0.5
tracker:
  filter_theta: 0.5
  filter_degree: 2
  depth_theta: 0.8
  stale_after_ms: 250
  coast_ms: 100
  stop_ms: 400
  max_rate_hz: 60
  burst: 2
  max_future_ms: 1
  max_age_ms: 300
  max_gap_mm: 8
  compensate_latency: false
watchdog: {stream_timeout_ms: 400}
control:
  socket: /tmp/gazed.sock
  socket_mode: 0600
  max_line_bytes: 1024
  max_clients: 4
  max_watch_hz: 20
record: {path: /var/log/gazed/run.gazecap}
log: {level: debug, status_interval_s: 0}
calibration: {path: ""}
realtime: {sched_fifo_priority: 40, lock_memory: true}
simulator: {scenario: sweep-o, seed: 7, motor_lag_ms: 15, motor_dead_time_ms: 3, motor_warmup_s: 9,
            motor_warm_lag_ms: 12, motor_warm_dead_time_ms: 2}
)";

TEST(ConfigLoad, EveryKeyReachesItsOwnField) {
  const LoadResult r = parse(kEveryKeyChanged);
  ASSERT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
  const Config& c = *r.config;
  EXPECT_EQ(c.val.device, "/dev/ttyS0");
  EXPECT_EQ(c.val.baud, 19200);
  EXPECT_EQ(c.val.data_bits, 7);
  EXPECT_EQ(c.val.parity, Parity::even);
  EXPECT_EQ(c.val.stop_bits, 2);
  EXPECT_EQ(c.val.flow_control, FlowControl::rtscts);
  EXPECT_EQ(c.val.reopen_backoff_ms, (Interval<int>{50, 8000}));
  EXPECT_EQ(c.val.protocol, Protocol::probocom);
  EXPECT_EQ(c.val.poll_hz, 12.5);
  EXPECT_EQ(c.val.reply_timeout_ms, 300);
  EXPECT_EQ(c.val.probocom_request, PollRequest::joints);
  EXPECT_EQ(c.val.joint_step_deg, 0.01);
  EXPECT_EQ(c.motors.device, "/dev/ttyS1");
  EXPECT_EQ(c.motors.baud, 38400);
  EXPECT_EQ(c.motors.data_bits, 6);
  EXPECT_EQ(c.motors.parity, Parity::odd);
  EXPECT_EQ(c.motors.stop_bits, 2);
  EXPECT_EQ(c.motors.flow_control, FlowControl::xonxoff);
  EXPECT_EQ(c.motors.reopen_backoff_ms, (Interval<int>{200, 2000}));
  EXPECT_EQ(c.motors.buffer_size, 16);
  EXPECT_EQ(c.motors.in_flight, 3);
  EXPECT_EQ(c.motors.readback_hz, 2.5);
  EXPECT_EQ(c.motors.reply_timeout_ms, 150);
  EXPECT_EQ(c.motors.limits.tilt_deg, (Interval<double>{-30, 35}));
  EXPECT_EQ(c.motors.limits.pan_deg, (Interval<double>{-50, 55}));
  EXPECT_EQ(c.motors.limits.velocity_dps, 45.0);
  EXPECT_EQ(c.motors.limits.acceleration_dps2, 500.0);
  EXPECT_EQ(c.motors.delay_ms, 30.0);
  EXPECT_EQ(c.head.profile, "tr259");
  EXPECT_EQ(c.head.tool_kind, ToolKind::custom);
  EXPECT_EQ(c.head.tool_val, (std::array<double, 6>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(c.arm.model, ArmModel::custom);
  ASSERT_TRUE(c.arm.dh.has_value());
  EXPECT_EQ((*c.arm.dh)[2], (DhRow{150.05, 20.3, -90, 0, 1}));
  EXPECT_EQ((*c.arm.dh)[5], (DhRow{0, 0, 0, 90, -1}));
  EXPECT_EQ(c.arm.base, (std::array<double, 6>{10, 20, 30, 0, 0, 45}));
  EXPECT_EQ(c.arm.t6, (std::array<double, 6>{0, 0, 100, 90, -90, 0}));
  EXPECT_EQ(c.stabilization.mode, control::Method::jacobian);
  EXPECT_EQ(c.stabilization.target_lab_mm, (std::array<double, 3>{11300, -82.55, 1214.3}));
  EXPECT_EQ(c.stabilization.target_velocity_lab_mm_s, (std::array<double, 3>{1, -2, 3}));
  EXPECT_EQ(c.stabilization.window, 12);
  EXPECT_EQ(c.stabilization.send_every, 3);
  EXPECT_EQ(c.stabilization.pid.tilt, (control::PidGains{1.1, 0.2, 0.3, 0.4, 0.5}));
  EXPECT_EQ(c.stabilization.pid.pan, (control::PidGains{2.1, 0.25, 0.35, 0.45, 0.55}));
  EXPECT_EQ(c.stabilization.pid_input, control::PidInput::velocity_error);
  EXPECT_EQ(c.stabilization.bumpless_tau_ms, 150.0);
  EXPECT_EQ(c.stabilization.restart_gap_ms, 700.0);
  EXPECT_EQ(c.stabilization.range_margin_deg, 2.0);
  EXPECT_EQ(c.stabilization.residual_gate_deg, 0.5);
  EXPECT_EQ(c.stabilization.predictive.position, (control::AbgGains{0.5, 0.2, 0.01}));
  EXPECT_EQ(c.stabilization.predictive.rotation, (control::AbgGains{0.6, 0.25, 0.02}));
  EXPECT_EQ(c.stabilization.predictive.feedback_gain_per_s, 3.0);
  EXPECT_EQ(c.stabilization.predictive.readback_gain, 0.5);
  EXPECT_EQ(c.stabilization.predictive.send_every, 2);
  EXPECT_FALSE(c.stabilization.predictive.maneuver.enabled);
  EXPECT_EQ(c.stabilization.predictive.maneuver.position, (control::AbgGains{0.9, 0.7, 0.1}));
  EXPECT_EQ(c.stabilization.predictive.maneuver.rotation, (control::AbgGains{0.95, 0.8, 0.12}));
  EXPECT_EQ(c.stabilization.predictive.maneuver.memory, 0.5);
  EXPECT_EQ(c.tracker.filter_theta, 0.5);
  EXPECT_EQ(c.tracker.filter_degree, 2);
  EXPECT_EQ(c.tracker.depth_theta, 0.8);
  EXPECT_EQ(c.tracker.stale_after_ms, 250.0);
  EXPECT_EQ(c.tracker.coast_ms, 100.0);
  EXPECT_EQ(c.tracker.stop_ms, 400.0);
  EXPECT_EQ(c.tracker.max_rate_hz, 60.0);
  EXPECT_EQ(c.tracker.burst, 2);
  EXPECT_EQ(c.tracker.max_future_ms, 1.0);
  EXPECT_EQ(c.tracker.max_age_ms, 300.0);
  EXPECT_EQ(c.tracker.max_gap_mm, 8.0);
  EXPECT_FALSE(c.tracker.compensate_latency);
  EXPECT_EQ(c.watchdog.stream_timeout_ms, 400);
  EXPECT_EQ(c.control.socket, "/tmp/gazed.sock");
  EXPECT_EQ(c.control.socket_mode, 6 * 64);  // 0600
  EXPECT_EQ(c.control.max_line_bytes, 1024);
  EXPECT_EQ(c.control.max_clients, 4);
  EXPECT_EQ(c.control.max_watch_hz, 20.0);
  EXPECT_EQ(c.record.path, "/var/log/gazed/run.gazecap");
  EXPECT_EQ(c.log.level, LogLevel::debug);
  EXPECT_EQ(c.log.status_interval_s, 0.0);
  EXPECT_EQ(c.calibration.path, "");
  EXPECT_EQ(c.realtime.sched_fifo_priority, 40);
  EXPECT_TRUE(c.realtime.lock_memory);
  EXPECT_EQ(c.simulator.scenario, Scenario::sweep_o);
  EXPECT_EQ(c.simulator.seed, 7);
  EXPECT_EQ(c.simulator.motor_lag_ms, 15.0);
  EXPECT_EQ(c.simulator.motor_dead_time_ms, 3.0);
  EXPECT_EQ(c.simulator.motor_warmup_s, 9.0);
  EXPECT_EQ(c.simulator.motor_warm_lag_ms, 12.0);
  EXPECT_EQ(c.simulator.motor_warm_dead_time_ms, 2.0);
  EXPECT_EQ(c.motors.dead_time_ms, 4.0);
  EXPECT_EQ(c.motors.timing, MotorTiming::configured);
  EXPECT_EQ(c.motors.dead_time_range_ms.min, 1.0);
  EXPECT_EQ(c.motors.lag_range_ms.max, 70.0);
  // Every declared key but the three per-axis motor lines (left empty here) changed.
  EXPECT_EQ(diff(defaults(), c).size(), parameters().size() - 3);
}

// Sets the dotted `path` of a YAML map (a handle: yaml-cpp nodes share their contents) to the
// value written as `yaml_value`.
void put(YAML::Node map, const std::string& path, const std::string& yaml_value) {
  const auto dot = path.find('.');
  if (dot == std::string::npos) {
    map[path] = YAML::Load(yaml_value);
    return;
  }
  put(map[path.substr(0, dot)], path.substr(dot + 1), yaml_value);
}

std::string emit(const YAML::Node& root) {
  YAML::Emitter out;
  out << root;
  return out.c_str();
}

// The values a reload prints (FieldChange's old and new text) and the docs' defaults are YAML
// that loads back to the same field: put into one file by yaml-cpp here, they give the same
// configuration again.
TEST(ConfigLoad, TheValuesAReloadPrintsLoadBackToTheSameConfig) {
  const Config c = *parse(kEveryKeyChanged).config;
  YAML::Node changes(YAML::NodeType::Map);
  for (const FieldChange& ch : diff(defaults(), c)) put(changes, ch.path, ch.new_value);
  const LoadResult back = parse_config(emit(changes), "changes.yaml");
  ASSERT_TRUE(back.ok()) << ::testing::PrintToString(back.messages()) << emit(changes);
  for (const FieldChange& d : diff(c, *back.config))
    ADD_FAILURE() << d.path << ": " << d.old_value << " read back as " << d.new_value;

  YAML::Node printed(YAML::NodeType::Map);
  for (const ParamInfo& p : parameters()) put(printed, p.path, p.default_value);
  const LoadResult defaults_back = parse_config(emit(printed), "defaults.yaml");
  ASSERT_TRUE(defaults_back.ok()) << ::testing::PrintToString(defaults_back.messages());
  EXPECT_TRUE(diff(defaults(), *defaults_back.config).empty()) << emit(printed);
}

// --- 3. Errors: each kind, with its line and key

TEST(ConfigErrors, UnknownKeySuggestsTheCloseSibling) {
  const LoadResult r = parse("stabilization:\n  mode: predictive\n  windw: 3\n");
  const Error e = only_error(r, "stabilization.windw");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.column, 3);
  EXPECT_THAT(e.message, HasSubstr("unknown key"));
  EXPECT_THAT(e.message, HasSubstr("did you mean stabilization.window?"));
  EXPECT_EQ(format(e),
            "gazed.yaml:3: stabilization.windw: unknown key (did you mean stabilization.window?)");
}

TEST(ConfigErrors, UnknownKeySuggestsTheSameNameInAnotherSection) {
  const Error e = only_error(parse("val:\n  window: 3\n"), "val.window");
  EXPECT_THAT(e.message, HasSubstr("did you mean stabilization.window?"));
  const Error s = only_error(parse("stabilisation: {window: 3}\n"), "stabilisation");
  EXPECT_THAT(s.message, HasSubstr("did you mean stabilization?"));
  const Error t = only_error(parse("val: {buad: 9600}\n"), "val.buad");  // transposition
  EXPECT_THAT(t.message, HasSubstr("did you mean val.baud?"));
}

TEST(ConfigErrors, UnknownKeyFarFromAnyListsTheKnownKeys) {
  const Error e = only_error(parse("log:\n  zzzzzzzzzz: 1\n"), "log.zzzzzzzzzz");
  EXPECT_THAT(e.message, ::testing::Not(HasSubstr("did you mean")));
  EXPECT_THAT(e.message, HasSubstr("level, status_interval_s"));
}

TEST(ConfigErrors, WrongTypes) {
  EXPECT_THAT(only_error(parse("stabilization: {window: ten}\n"), "stabilization.window").message,
              HasSubstr("expected an integer, got 'ten'"));
  EXPECT_THAT(only_error(parse("stabilization: {window: 10.5}\n"), "stabilization.window").message,
              HasSubstr("expected an integer, got '10.5'"));
  EXPECT_THAT(only_error(parse("val: {poll_hz: [1, 2]}\n"), "val.poll_hz").message,
              HasSubstr("expected a number, got a list"));
  EXPECT_THAT(only_error(parse("val: {poll_hz: \"15\"}\n"), "val.poll_hz").message,
              HasSubstr("expected a number, got the quoted string \"15\""));
  EXPECT_THAT(only_error(parse("val: {poll_hz: }\n"), "val.poll_hz").message,
              HasSubstr("expected a number, got nothing"));
  EXPECT_THAT(only_error(parse("realtime: {lock_memory: 1}\n"), "realtime.lock_memory").message,
              HasSubstr("expected true or false, got '1'"));
  EXPECT_THAT(only_error(parse("val: {device: {a: 1}}\n"), "val.device").message,
              HasSubstr("expected a path, got a mapping"));
  EXPECT_THAT(only_error(parse("val: 5\n"), "val").message,
              HasSubstr("expected a mapping of val.* keys, got '5'"));
  EXPECT_THAT(only_error(parse("stabilization: {pid: [1, 2]}\n"), "stabilization.pid").message,
              HasSubstr("expected a mapping"));
  const LoadResult root = parse("- 1\n- 2\n");
  ASSERT_EQ(root.errors.size(), 1u);
  EXPECT_THAT(root.errors[0].message, HasSubstr("expected a mapping of sections"));
}

TEST(ConfigErrors, BelowAndAboveTheBounds) {
  const Error below = only_error(parse("stabilization: {window: 0}\n"), "stabilization.window");
  EXPECT_EQ(below.message, "0 is below the minimum 2");
  const Error above = only_error(parse("stabilization: {window: 256}\n"), "stabilization.window");
  EXPECT_EQ(above.message, "256 is above the maximum 255");
  EXPECT_EQ(only_error(parse("val: {poll_hz: 0.5}\n"), "val.poll_hz").message,
            "0.5 is below the minimum 1");
  EXPECT_EQ(only_error(parse("motors: {limits: {velocity_dps: 0}}\n"), "motors.limits.velocity_dps")
                .message,
            "0 must be greater than 0");
  EXPECT_EQ(
      only_error(parse("motors: {limits: {velocity_dps: 361}}\n"), "motors.limits.velocity_dps")
          .message,
      "361 is above the maximum 360");
  EXPECT_EQ(
      only_error(parse("stabilization: {pid: {pan: {c: 1}}}\n"), "stabilization.pid.pan.c").message,
      "1 must be less than 1");  // c = 1 would integrate without decay (TR394 5's c < 1)
  EXPECT_EQ(
      only_error(parse("stabilization: {pid: {tilt: {kp: -1}}}\n"), "stabilization.pid.tilt.kp")
          .message,
      "-1 is below the minimum 0");
  // An integer beyond int64 does not wrap into the range.
  EXPECT_THAT(only_error(parse("control: {max_line_bytes: 99999999999999999999}\n"),
                         "control.max_line_bytes")
                  .message,
              HasSubstr("too large"));
  EXPECT_EQ(
      only_error(parse("val: {reopen_backoff_ms: [100, 4294967396]}\n"), "val.reopen_backoff_ms")
          .message,
      "longest: 4294967396 is above the maximum 600000");
}

TEST(ConfigErrors, ListsAndPairs) {
  const Error n =
      only_error(parse("stabilization:\n  target_lab_mm: [1, 2]\n"), "stabilization.target_lab_mm");
  EXPECT_EQ(n.line, 2);
  EXPECT_EQ(n.message, "expected 3 numbers [x, y, z], got 2 numbers");
  // Each bad element is reported at its own column.
  const LoadResult r = parse("stabilization:\n  target_lab_mm: [1, abc, 1e9]\n");
  ASSERT_EQ(r.errors.size(), 2u) << ::testing::PrintToString(r.messages());
  EXPECT_EQ(r.errors[0].message, "y: expected a number, got 'abc'");
  EXPECT_EQ(r.errors[0].column, 22);
  EXPECT_EQ(r.errors[1].message, "z: 1000000000 is above the maximum 100000");
  EXPECT_EQ(r.errors[1].column, 27);
  EXPECT_EQ(only_error(parse("motors: {limits: {tilt_deg: [40, -40]}}\n"), "motors.limits.tilt_deg")
                .message,
            "min 40 must be below max -40");
  EXPECT_EQ(
      only_error(parse("motors: {limits: {pan_deg: [10, 10]}}\n"), "motors.limits.pan_deg").message,
      "min 10 must be below max 10");
  EXPECT_EQ(
      only_error(parse("val: {reopen_backoff_ms: [500, 100]}\n"), "val.reopen_backoff_ms").message,
      "first 500 must be at most longest 100");
  const LoadResult equal =
      parse("val: {reopen_backoff_ms: [500, 500]}\n");  // a fixed delay is fine
  ASSERT_TRUE(equal.ok());
  EXPECT_EQ(equal.config->val.reopen_backoff_ms, (Interval<int>{500, 500}));
  EXPECT_EQ(
      only_error(parse("motors: {limits: {pan_deg: [-60]}}\n"), "motors.limits.pan_deg").message,
      "expected 2 numbers [min, max], got 1 number");
}

TEST(ConfigErrors, BadChoiceNamesTheAllowedValues) {
  const Error e = only_error(parse("stabilization: {mode: predictiv}\n"), "stabilization.mode");
  EXPECT_EQ(
      e.message,
      "\"predictiv\" is not one of predictive, differencing, jacobian (did you mean predictive?)");
  const Error l = only_error(parse("log: {level: verbose}\n"), "log.level");
  EXPECT_EQ(l.message, "\"verbose\" is not one of trace, debug, info, warn, error, critical, off");
  EXPECT_THAT(only_error(parse("val: {baud: 9601}\n"), "val.baud").message,
              HasSubstr("9601 is not one of 50, 75, "));
  EXPECT_THAT(only_error(parse("val: {stop_bits: 3}\n"), "val.stop_bits").message,
              HasSubstr("3 is not one of 1, 2"));
  EXPECT_THAT(only_error(parse("val: {protocol: [robotalk]}\n"), "val.protocol").message,
              HasSubstr("got a list"));
  // YAML 1.1 would read `off` as false; here it is the level's name.
  const LoadResult off = parse("log: {level: off}\n");
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(off.config->log.level, LogLevel::off);
}

TEST(ConfigErrors, NonFiniteNumbersAreRefused) {
  for (const char* v : {".inf", "-.inf", ".nan", ".NaN", "inf", "nan", "1e999"}) {
    const Error e = only_error(parse(std::string("val: {poll_hz: ") + v + "}\n"), "val.poll_hz");
    EXPECT_THAT(e.message, HasSubstr("is not a finite number")) << v;
  }
  const Error e = only_error(parse("stabilization: {target_lab_mm: [0, .nan, 0]}\n"),
                             "stabilization.target_lab_mm");
  EXPECT_EQ(e.message, "y: '.nan' is not a finite number");
}

TEST(ConfigErrors, MalformedYamlIsReportedWithItsLine) {
  const LoadResult flow = parse("val:\n  device: /dev/ttyS0\n  baud: [9600\nlog: {level: info}\n");
  ASSERT_EQ(flow.errors.size(), 1u);
  EXPECT_GE(flow.errors[0].line, 3);
  EXPECT_THAT(flow.errors[0].message, HasSubstr("YAML syntax error"));
  EXPECT_FALSE(flow.ok());

  const LoadResult tab = parse("val:\n\tbaud: 9600\n");
  ASSERT_EQ(tab.errors.size(), 1u);
  EXPECT_EQ(tab.errors[0].line, 2);
  EXPECT_THAT(format(tab.errors[0]), HasSubstr("gazed.yaml:2: YAML syntax error: "));

  const LoadResult indent = parse("val:\n  baud: 9600\n    parity: none\n");
  ASSERT_EQ(indent.errors.size(), 1u);
  EXPECT_EQ(indent.errors[0].line, 3);
}

TEST(ConfigErrors, DuplicateKeysAreRefused) {
  const LoadResult r = parse("val:\n  baud: 9600\n  baud: 19200\n");
  const Error e = only_error(r, "val.baud");
  EXPECT_EQ(e.line, 3);
  EXPECT_EQ(e.message, "duplicate key (first given on line 2)");
  EXPECT_EQ(only_error(parse("log: {}\nval: {}\nlog: {level: info}\n"), "log").line, 3);
}

TEST(ConfigErrors, SeveralErrorsAreReportedAtOnceWithTheirLines) {
  const std::string text =
      "# a config with five mistakes\n"  // 1
      "val:\n"                           // 2
      "  device: /dev/ttyS0\n"           // 3
      "  baud: 9601\n"                   // 4
      "  protocl: probocom\n"            // 5
      "motors:\n"                        // 6
      "  device: /dev/ttyS1\n"           // 7
      "log:\n"                           // 8
      "  level: verbose\n"               // 9
      "stabilization:\n"                 // 10
      "  mode: jacobian\n"               // 11
      "  window: 0\n"                    // 12
      "  target_lab_mm: [1, 2, x]\n";    // 13
  const LoadResult r = parse(text);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.messages(),
            (std::vector<std::string>{
                "gazed.yaml:4: val.baud: 9601 is not one of 50, 75, 110, 134, 150, "
                "200, 300, 600, 1200, 1800, 2400, 4800, 9600, 19200, 38400, 57600, "
                "115200, 230400, 460800, 500000, 576000, 921600, 1000000, 1152000, "
                "1500000, 2000000, 2500000, 3000000, 3500000, 4000000",
                "gazed.yaml:5: val.protocl: unknown key (did you mean val.protocol?)",
                "gazed.yaml:9: log.level: \"verbose\" is not one of trace, debug, info, "
                "warn, error, critical, off",
                "gazed.yaml:12: stabilization.window: 0 is below the minimum 2",
                "gazed.yaml:13: stabilization.target_lab_mm: z: expected a number, got 'x'",
            }));
}

TEST(ConfigErrors, AFileThatCannotBeReadIsOneError) {
  const LoadResult r = load_config_file("/nonexistent/gazed.yaml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].file, "/nonexistent/gazed.yaml");
  EXPECT_THAT(format(r.errors[0]), HasSubstr("/nonexistent/gazed.yaml: cannot read the file"));
}

// A folder opens as a stream that reads nothing: it must not load as an empty file (defaults).
TEST(ConfigErrors, AFolderIsNotAConfigurationFile) {
  const std::string dir = ::testing::TempDir();  // an existing folder
  const LoadResult r = load_config_file(dir);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_THAT(format(r.errors[0]), HasSubstr("cannot read the file: it is a folder"));
}

// --- 4. Particular kinds of value

TEST(ConfigValues, MotorsOnOneLineOrOnePerAxis) {
  const LoadResult one = parse("motors: {device: /dev/ttyS1}\n");
  ASSERT_TRUE(one.ok());
  EXPECT_FALSE(one.config->motors.per_axis());
  EXPECT_FALSE(one.config->motors.simulated());

  const LoadResult axes =
      parse("motors:\n  tilt: /dev/ttyUSB0\n  left: /dev/ttyUSB1\n  right: /dev/ttyUSB2\n");
  ASSERT_TRUE(axes.ok()) << ::testing::PrintToString(axes.messages());
  EXPECT_TRUE(axes.config->motors.per_axis());
  EXPECT_FALSE(axes.config->motors.simulated());
  EXPECT_EQ(axes.config->motors.left, "/dev/ttyUSB1");

  const Error both =
      only_error(parse("motors: {device: /dev/ttyS1, tilt: /dev/ttyUSB0}\n"), "motors.device");
  EXPECT_THAT(both.message, HasSubstr("not both"));
  const Error missing =
      only_error(parse("motors:\n  tilt: /dev/ttyUSB0\n  right: /dev/ttyUSB2\n"), "motors.tilt");
  EXPECT_EQ(missing.line, 2);
  EXPECT_THAT(missing.message, HasSubstr("motors.left is missing"));
  const Error same =
      only_error(parse("motors: {tilt: /dev/ttyUSB0, left: /dev/ttyUSB0, right: /dev/ttyUSB2}\n"),
                 "motors.left");
  EXPECT_THAT(same.message, HasSubstr("is also motors.tilt"));
  const Error shared = only_error(
      parse("val: {device: /dev/ttyS0}\nmotors: {device: /dev/ttyS0}\n"), "motors.device");
  EXPECT_EQ(shared.line, 2);
  EXPECT_THAT(shared.message, HasSubstr("is also val.device"));
}

TEST(ConfigValues, HeadToolAsANameOrSixNumbers) {
  const LoadResult list = parse("head: {tool: [10, -20, 30.5, 90, -90, 0]}\n");
  ASSERT_TRUE(list.ok());
  EXPECT_EQ(list.config->head.tool_kind, ToolKind::custom);
  const kin::Loc t = list.config->head.tool();
  EXPECT_EQ(t.x, 10);
  EXPECT_EQ(t.z, 30.5);
  EXPECT_NEAR(t.o, std::numbers::pi / 2, 1e-15);  // degrees in the file, radians inside
  EXPECT_NEAR(t.a, -std::numbers::pi / 2, 1e-15);

  const LoadResult flange = parse("head: {tool: flange_tool}\n");
  ASSERT_TRUE(flange.ok());
  EXPECT_EQ(flange.config->head.tool_kind, ToolKind::flange_tool);
  EXPECT_EQ(flange.config->head.tool_val, (std::array<double, 6>{0, 0, 0, -180, 0, -90}));

  EXPECT_THAT(only_error(parse("head: {tool: NULLTOOL}\n"), "head.tool").message,
              HasSubstr("did you mean nulltool?"));
  EXPECT_THAT(only_error(parse("head: {tool: [1, 2, 3, 4, 5]}\n"), "head.tool").message,
              HasSubstr("got 5 numbers"));
  EXPECT_EQ(only_error(parse("head: {tool: [0, 0, 0, 0, 400, 0]}\n"), "head.tool").message,
            "A: 400 is above the maximum 360");
  EXPECT_EQ(only_error(parse("head: {tool: [0, 4000, 0, 0, 0, 0]}\n"), "head.tool").message,
            "Y: 4000 is above the maximum 3000");
}

TEST(ConfigValues, HeadProfileIsANameOrAPath) {
  for (const char* name : {"tr394", "tr394-text", "tr259"}) {
    const LoadResult r = parse(std::string("head: {profile: ") + name + "}\n");
    ASSERT_TRUE(r.ok()) << name;
    EXPECT_EQ(r.config->head.profile, name);
    EXPECT_FALSE(r.config->head.profile_is_path());
  }
  const LoadResult rel = parse("head: {profile: heads/lab.yaml}\n");
  ASSERT_TRUE(rel.ok());
  EXPECT_EQ(rel.config->head.profile, "/etc/gazed/heads/lab.yaml");  // from the file's folder
  EXPECT_TRUE(rel.config->head.profile_is_path());
  const LoadResult abs = parse("head: {profile: /opt/head}\n");
  ASSERT_TRUE(abs.ok());
  EXPECT_EQ(abs.config->head.profile, "/opt/head");
  EXPECT_THAT(only_error(parse("head: {profile: tr349}\n"), "head.profile").message,
              HasSubstr("did you mean tr394?"));
  EXPECT_EQ(only_error(parse("head: {profile: \"\"}\n"), "head.profile").message,
            "must not be empty");
}

TEST(ConfigValues, PathsAreTakenFromTheFilesFolder) {
  const LoadResult r = parse("val: {device: ./ttyVAL}\nrecord: {path: caps/run.gazecap}\n");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->val.device, "/etc/gazed/ttyVAL");
  EXPECT_EQ(r.config->record.path, "/etc/gazed/caps/run.gazecap");
  EXPECT_TRUE(r.config->record.enabled());
  const LoadResult empty = parse("record: {path: }\ncalibration: {path: \"\"}\n");
  ASSERT_TRUE(empty.ok());
  EXPECT_FALSE(empty.config->record.enabled());
  EXPECT_EQ(empty.config->calibration.path, "");
  EXPECT_EQ(only_error(parse("control: {socket: \"\"}\n"), "control.socket").message,
            "must not be empty");
  // sun_path holds 108 bytes with its terminating NUL.
  const std::string dir = "/run/" + std::string(90, 'd') + "/";
  EXPECT_TRUE(parse("control: {socket: " + dir + "gazed.sk}\n").ok());  // 96 + 8 = 104 bytes
  EXPECT_THAT(
      only_error(parse("control: {socket: " + dir + "gazed.socket.x}\n"), "control.socket").message,
      HasSubstr("110 bytes long"));
}

TEST(ConfigValues, SocketModeIsOctal) {
  const auto mode = [](const std::string& v) {
    const LoadResult r = parse("control: {socket_mode: " + v + "}\n");
    return r.ok() ? r.config->control.socket_mode : -1;
  };
  EXPECT_EQ(mode("0660"), 6 * 64 + 6 * 8);
  EXPECT_EQ(mode("\"0660\""), 6 * 64 + 6 * 8);
  EXPECT_EQ(mode("0o750"), 7 * 64 + 5 * 8);
  EXPECT_EQ(mode("0600"), 6 * 64);
  EXPECT_EQ(mode("660"), -1);  // a decimal-looking mode is ambiguous: refused
  EXPECT_EQ(mode("0680"), -1);
  EXPECT_EQ(mode("01000"), -1);
  EXPECT_THAT(only_error(parse("control: {socket_mode: 660}\n"), "control.socket_mode").message,
              HasSubstr("leading 0"));
}

}  // namespace
}  // namespace gazed::config
