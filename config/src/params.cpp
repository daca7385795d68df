// The parameter table: every key of gazed.yaml declared once, with its type,
// default, bounds or allowed values, unit, description, reloadability and the
// Config field it sets. docs/config.md explains each choice; its table is
// markdown_table() of this one. The builders are param_builders.hpp.

#include "param_builders.hpp"

namespace gazed::config::detail {
namespace {

// What a reload of a field retunes (params.hpp); kRestart: it needs a restart
// (a line, a link or the process).
constexpr Retunes kRestart = kRestartOnly;
constexpr Retunes kStabilizer = kRetuneStabilizer;

// ---------------------------------------------------------------------------------------------
// The table

// The termios rates (Linux <asm-generic/termbits.h>), as the serial lines
// accept them.
const std::vector<int> kBaudRates{
    50,     75,     110,     134,     150,     200,     300,     600,     1200,    1800,
    2400,   4800,   9600,    19200,   38400,   57600,   115200,  230400,  460800,  500000,
    576000, 921600, 1000000, 1152000, 1500000, 2000000, 2500000, 3000000, 3500000, 4000000};

constexpr std::array kProtocols{Protocol::robotalk, Protocol::probocom};
constexpr std::array kMotorTimings{MotorTiming::configured, MotorTiming::learned};
constexpr std::array kPollRequests{PollRequest::location, PollRequest::joints};
constexpr std::array kParities{Parity::none, Parity::even, Parity::odd};
constexpr std::array kFlowControls{FlowControl::none, FlowControl::rtscts, FlowControl::xonxoff};
constexpr std::array kModes{control::Method::predictive, control::Method::differencing,
                            control::Method::jacobian};
constexpr std::array kArmModels{ArmModel::rochester_lab, ArmModel::puma560, ArmModel::custom};
constexpr std::array kPidInputs{control::PidInput::desired_velocity,
                                control::PidInput::velocity_error};
constexpr std::array kLogLevels{LogLevel::trace, LogLevel::debug,    LogLevel::info, LogLevel::warn,
                                LogLevel::error, LogLevel::critical, LogLevel::off};
constexpr std::array kScenarios{
    Scenario::circle, Scenario::sweep_y,       Scenario::sweep_o,      Scenario::step,
    Scenario::random, Scenario::moving_target, Scenario::circle_swing, Scenario::joint_circle};

// The RS-232 settings of one line (PROTOCOLS.md: 9600 8N1, no flow control).
// `section` gives the SerialSettings part of a Config.
template <class Section>
void add_serial(std::vector<Decl>& t, const std::string& s, const std::string& line,
                Section section) {
  t.push_back(integer_of(
      s + ".baud", 9600, kBaudRates, "bit/s", kRestart,
      line + " speed (PROTOCOLS.md: 9600)", [section](auto& c) -> auto& {
        return section(c).baud;
      }));
  t.push_back(integer_of(
      s + ".data_bits", 8, {5, 6, 7, 8}, "bits", kRestart,
      line + " data bits per character", [section](auto& c) -> auto& {
        return section(c).data_bits;
      }));
  t.push_back(choice(
      s + ".parity", Parity::none, kParities, kRestart,
      line + " parity", [section](auto& c) -> auto& { return section(c).parity; }));
  t.push_back(integer_of(
      s + ".stop_bits", 1, {1, 2}, "bits", kRestart,
      line + " stop bits", [section](auto& c) -> auto& { return section(c).stop_bits; }));
  t.push_back(choice(
      s + ".flow_control", FlowControl::none, kFlowControls, kRestart,
      line + " flow control (rtscts: hardware, xonxoff: software)", [section](auto& c) -> auto& {
        return section(c).flow_control;
      }));
  t.push_back(interval(
      s + ".reopen_backoff_ms", {100, 5000}, {10, 600000}, false, {"first", "longest"}, "ms",
      kRestart,
      "a vanished " + line + " is reopened after `first`, the delay doubling up to `longest`",
      [section](auto& c) -> auto& { return section(c).reopen_backoff_ms; }));
}

// The five gains of one TR394 5 PID.
template <class Gains>
void add_pid(std::vector<Decl>& t, const std::string& s, const std::string& axis,
             control::PidGains def, Gains gains) {
  t.push_back(real(
      s + ".kp", def.kp, {0, 100}, "", kStabilizer,
      axis + " proportional gain Kp (TR394 5)", [gains](auto& c) -> auto& { return gains(c).kp; }));
  t.push_back(real(
      s + ".ki", def.ki, {0, 100}, "", kStabilizer,
      axis + " integral gain Ki, on the decayed sum of errors (TR394 5)",
      [gains](auto& c) -> auto& { return gains(c).ki; }));
  t.push_back(real(
      s + ".kd", def.kd, {0, 100}, "s", kStabilizer,
      axis + " differential gain Kd, on (e_n - e_(n-1)) / dt (TR394 5)", [gains](auto& c) -> auto& {
        return gains(c).kd;
      }));
  t.push_back(real(
      s + ".c", def.c, {0, 1, false, true}, "", kStabilizer,
      axis + " integral decay c: the sum is sum_k c^(n-k) e_k (TR394 5)",
      [gains](auto& c) -> auto& { return gains(c).c; }));
  t.push_back(real(
      s + ".kg", def.kg, {0, 10}, "", kStabilizer,
      axis + " global gain Kg (TR394 5)", [gains](auto& c) -> auto& { return gains(c).kg; }));
}

// The three gains of one g-h-k filter (control/estimator.hpp AbgGains).
template <class Gains>
void add_filter(std::vector<Decl>& t, const std::string& s, const std::string& what,
                control::AbgGains def, Gains gains) {
  t.push_back(real(
      s + ".alpha", def.alpha, {0, 1, true}, "", kStabilizer,
      "predictive: " + what + " filter gain on the residual", [gains](auto& c) -> auto& {
        return gains(c).alpha;
      }));
  t.push_back(real(
      s + ".beta", def.beta, {0, 4, true, true}, "", kStabilizer,
      "predictive: " + what + " filter rate gain, on residual / dt", [gains](auto& c) -> auto& {
        return gains(c).beta;
      }));
  t.push_back(real(
      s + ".gamma", def.gamma, {0, 4, false, true}, "", kStabilizer,
      "predictive: " + what + " filter acceleration gain, on 2 residual / dt^2 (0: alpha-beta)",
      [gains](auto& c) -> auto& { return gains(c).gamma; }));
}

std::vector<Decl> build_table() {
  std::vector<Decl> t;
  const auto val = [](auto& c) -> auto& { return c.val; };
  const auto motors = [](auto& c) -> auto& { return c.motors; };

  // --- val: the VAL II line (TR394 4, PROTOCOLS.md robotalk / probocom)
  t.push_back(path_value(
      "val.device", "", {true, 4095, "the VAL side is simulated"}, kRestart,
      "the VAL II serial line", [](auto& c) -> auto& { return c.val.device; }));
  add_serial(t, "val", "VAL line", val);
  t.push_back(choice(
      "val.protocol", Protocol::robotalk, kProtocols, kRestart,
      "robotalk: VAL pushes C lines (0.1 unit); probocom: gazed polls with L "
      "(integers)",
      [](auto& c) -> auto& { return c.val.protocol; }));
  t.push_back(real(
      "val.poll_hz", 15, {1, 50}, "Hz", kRetunePoller,
      "probocom request rate (TR394 4: about 15 Hz); unused with robotalk",
      [](auto& c) -> auto& { return c.val.poll_hz; }));
  t.push_back(integer(
      "val.reply_timeout_ms", 250, {20, 10000}, "ms", kRestart,
      "probocom: a request unanswered this long is a timeout (PROTOCOLS.md: "
      "250)",
      [](auto& c) -> auto& { return c.val.reply_timeout_ms; }));
  t.push_back(choice(
      "val.probocom_request", PollRequest::location, kPollRequests, kRestart,
      "probocom: gazed asks for L (the location) or J (joint angles, through arm.*'s forward "
      "kinematics; docs/kinematics.md); unused with robotalk",
      [](auto& c) -> auto& { return c.val.probocom_request; }));
  t.push_back(real(
      "val.joint_step_deg", 0.1, {0, 1}, "deg", kRestart,
      "how VAL rounds a precision point's joints (one decimal: 0.1); the residual gate lets a "
      "P frame move the gaze as much as that rounding can (docs/kinematics.md)",
      [](auto& c) -> auto& { return c.val.joint_step_deg; }));

  // --- motors: the head's controller (PROTOCOLS.md "Motor controller")
  t.push_back(path_value(
      "motors.device", "", {true, 4095, "see motors.tilt/left/right"}, kRestart,
      "one controller line for all three axes", [](auto& c) -> auto& { return c.motors.device; }));
  t.push_back(path_value(
      "motors.tilt", "", {true, 4095, "no per-axis line"}, kRestart,
      "per-axis form: the tilt controller's line (with left and right, instead "
      "of device)",
      [](auto& c) -> auto& { return c.motors.tilt; }));
  t.push_back(path_value(
      "motors.left", "", {true, 4095, "no per-axis line"}, kRestart,
      "per-axis form: the left pan controller's line",
      [](auto& c) -> auto& { return c.motors.left; }));
  t.push_back(path_value(
      "motors.right", "", {true, 4095, "no per-axis line"}, kRestart,
      "per-axis form: the right pan controller's line",
      [](auto& c) -> auto& { return c.motors.right; }));
  add_serial(t, "motors", "motor line", motors);
  t.push_back(integer(
      "motors.buffer_size", 8, {1, 64}, "commands", kRestart,
      "the controller's input buffer; one more command overflows it "
      "(PROTOCOLS.md: 8)",
      [](auto& c) -> auto& { return c.motors.buffer_size; }));
  t.push_back(integer(
      "motors.in_flight", 4, {1, 64}, "commands", kRestart,
      "unanswered commands gazed allows itself per controller, at most "
      "buffer_size",
      [](auto& c) -> auto& { return c.motors.in_flight; }));
  t.push_back(real(
      "motors.readback_hz", 5, {0, 50}, "Hz", kRetuneMotorLinks | kRetuneSupervisor,
      "rate of P angle read-backs per axis; 0: none (angles dead-reckoned from "
      "commands)",
      [](auto& c) -> auto& { return c.motors.readback_hz; }));
  t.push_back(integer(
      "motors.reply_timeout_ms", 250, {20, 10000}, "ms", kRestart,
      "a command unanswered this long: the controller is queried and the "
      "window reset",
      [](auto& c) -> auto& { return c.motors.reply_timeout_ms; }));
  t.push_back(interval(
      "motors.limits.tilt_deg", {-40, 40}, {-90, 90}, true, {"min", "max"}, "deg",
      kStabilizer | kRetuneMotorLinks, "tilt range commanded (PROTOCOLS.md: ±40)",
      [](auto& c) -> auto& { return c.motors.limits.tilt_deg; }));
  t.push_back(interval(
      "motors.limits.pan_deg", {-60, 60}, {-180, 180}, true, {"min", "max"}, "deg",
      kStabilizer | kRetuneMotorLinks, "range of each pan commanded (PROTOCOLS.md: ±60)",
      [](auto& c) -> auto& { return c.motors.limits.pan_deg; }));
  t.push_back(real(
      "motors.limits.velocity_dps", 90, {0, 360, true}, "deg/s", kStabilizer | kRetuneMotorLinks,
      "|velocity| commanded to any axis (PROTOCOLS.md: 90)",
      [](auto& c) -> auto& { return c.motors.limits.velocity_dps; }));
  t.push_back(real(
      "motors.limits.acceleration_dps2", 1000, {0, 100000, true}, "deg/s^2", kStabilizer,
      "|change of commanded velocity| per second, any axis",
      [](auto& c) -> auto& { return c.motors.limits.acceleration_dps2; }));
  t.push_back(real(
      "motors.delay_ms", 20, {0, 500}, "ms", kStabilizer,
      "motor delay (TR394 8): the axes' first-order velocity-lag time constant "
      "that prediction compensates",
      [](auto& c) -> auto& { return c.motors.delay_ms; }));
  // Issue 16: the loop's timing identified online (control/timing_identifier.hpp).
  t.push_back(real(
      "motors.dead_time_ms", 0, {0, 500}, "ms", kStabilizer,
      "dead time from a command's execution at the controller to the axis starting to follow "
      "it; the prior of the identified one",
      [](auto& c) -> auto& { return c.motors.dead_time_ms; }));
  t.push_back(choice(
      "motors.timing", MotorTiming::learned, kMotorTimings, kStabilizer,
      "configured: prediction over delay_ms and dead_time_ms; learned: over the values "
      "identified online from replies and read-backs, once confident (docs/stabilization.md "
      "\"Timing, learned\")",
      [](auto& c) -> auto& { return c.motors.timing; }));
  t.push_back(interval(
      "motors.dead_time_range_ms", {0, 60}, {0, 500}, true, {"min", "max"}, "ms", kStabilizer,
      "the identified dead time never leaves this range",
      [](auto& c) -> auto& { return c.motors.dead_time_range_ms; }));
  t.push_back(interval(
      "motors.lag_range_ms", {2, 80}, {0, 500}, true, {"min", "max"}, "ms", kStabilizer,
      "the identified lag never leaves this range",
      [](auto& c) -> auto& { return c.motors.lag_range_ms; }));

  // --- head: geometry and TOOL
  t.push_back(head_profile("head.profile", "tr394", kRestart,
                           "head constants: a built-in set (ERRATA.md "
                           "\"Constant sets\") or a head file"));
  t.push_back(head_tool("head.tool", kRestart,
                        "the TOOL VAL is set to, relative to T6 (TR394 2.1; "
                        "VAL's TOOL command)"));

  // --- arm: forward kinematics of VAL precision points (TR259 13.3,
  // shared/reference/puma-dh.md)
  t.push_back(choice(
      "arm.model", ArmModel::rochester_lab, kArmModels, kRestart,
      "the Puma's DH table for P frames: rochester-lab (inferred from TR259 "
      "13.3), puma560 (Corke), custom (arm.dh)",
      [](auto& c) -> auto& { return c.arm.model; }));
  t.push_back(arm_dh("arm.dh", kRestart,
                     "arm.model custom: the table, theta_i = sign q_i + offset "
                     "(standard DH); required with custom, refused otherwise"));
  t.push_back(arm_frame("arm.base", &ArmConfig::base, kRestart,
                        "LAB from the DH base frame, as a relative location (zeros: identity); "
                        "~: the model's (identity)"));
  t.push_back(arm_frame("arm.t6", &ArmConfig::t6, kRestart,
                        "the DH end frame relative to T6, as a TOOL setting; ~: the model's "
                        "(rochester-lab: NULLTOOL, else identity)"));

  // --- stabilization (TR394 5-7)
  t.push_back(choice(
      "stabilization.mode", control::Method::predictive, kModes, kStabilizer,
      "predictive (default), differencing (TR394 5, eq. 6) or jacobian (TR394 "
      "6.1); switches bumplessly",
      [](auto& c) -> auto& { return c.stabilization.mode; }));
  t.push_back(real_list<3>(
      "stabilization.target_lab_mm", {2140, -170, 805}, {"x", "y", "z"}, {-100000, 100000}, "mm",
      kRetuneTarget, "the LAB point both cameras fix (default: TR394 7's target)",
      [](auto& c) -> auto& { return c.stabilization.target_lab_mm; }));
  t.push_back(real_list<3>(
      "stabilization.target_velocity_lab_mm_s", {0, 0, 0}, {"x", "y", "z"}, {-10000, 10000}, "mm/s",
      kRetuneTarget, "the target's LAB velocity (a moving target)",
      [](auto& c) -> auto& { return c.stabilization.target_velocity_lab_mm_s; }));
  t.push_back(integer(
      "stabilization.window", 10, {2, 255}, "samples", kStabilizer,
      "distance in samples between the two differenced locations (TR394 6.2: "
      "10; the history holds 256)",
      [](auto& c) -> auto& { return c.stabilization.window; }));
  t.push_back(integer(
      "stabilization.send_every", 4, {1, 100}, "samples", kStabilizer,
      "differencing/jacobian: a velocity command every n samples (TR394 6.2 "
      "\"threshold\": 4)",
      [](auto& c) -> auto& { return c.stabilization.send_every; }));
  t.push_back(choice(
      "stabilization.pid_input", control::PidInput::desired_velocity, kPidInputs, kStabilizer,
      "differencing/jacobian: the PID is fed the desired rate, or desired "
      "minus commanded rate",
      [](auto& c) -> auto& { return c.stabilization.pid_input; }));
  add_pid(
      t, "stabilization.pid.tilt", "tilt", {1.5, 0.1, 0.5, 0.46, 0.58},
      [](auto& c) -> auto& { return c.stabilization.pid.tilt; });
  add_pid(
      t, "stabilization.pid.pan", "pan", {1.0, 0.1, 0.5, 0.46, 0.58},
      [](auto& c) -> auto& { return c.stabilization.pid.pan; });
  t.push_back(real(
      "stabilization.bumpless_tau_ms", 200, {0, 10000}, "ms", kStabilizer,
      "after a mode switch the command moves to the new mode's with this time "
      "constant",
      [](auto& c) -> auto& { return c.stabilization.bumpless_tau_ms; }));
  t.push_back(real(
      "stabilization.restart_gap_ms", 500, {0, 60000, true}, "ms", kStabilizer | kRetuneSupervisor,
      "a gap this long between VAL samples restarts the history and the filter",
      [](auto& c) -> auto& { return c.stabilization.restart_gap_ms; }));
  t.push_back(real(
      "stabilization.range_margin_deg", 1, {0, 20}, "deg", kStabilizer,
      "the stabilizer slows to a stop this far inside motors.limits' angle "
      "ranges",
      [](auto& c) -> auto& { return c.stabilization.range_margin_deg; }));
  t.push_back(real(
      "stabilization.residual_gate_deg", 0.04, {0, 10}, "deg", kRetuneSupervisor,
      "a VAL sample that would move the gaze more than this off the filter's prediction (or "
      "than the line's noise allows) is held for the next one, which says whether it lied; 0: "
      "off (docs/daemon.md \"Line noise\")",
      [](auto& c) -> auto& { return c.stabilization.residual_gate_deg; }));
  // The predictive method: g-h-k filters of docs/config.md, defaults the fading-memory gains
  // of theta: 1 - theta^3, 1.5 (1 - theta)^2 (1 + theta), (1 - theta)^3 / 2. Tuned on gazed's
  // own host (docs/stabilization.md "Tuning"): theta 0.6 for the position, 0.7 for the
  // orientation.
  add_filter(
      t, "stabilization.predictive.position", "position", {0.784, 0.384, 0.032},
      [](auto& c) -> auto& { return c.stabilization.predictive.position; });
  add_filter(
      t, "stabilization.predictive.rotation", "orientation", {0.657, 0.2295, 0.0135},
      [](auto& c) -> auto& { return c.stabilization.predictive.rotation; });
  // The maneuver filter (control/estimator.hpp ManeuverGains): the fading-memory gains of theta
  // 0.35 for both parts (docs/stabilization.md "Changes of motion").
  t.push_back(boolean(
      "stabilization.predictive.maneuver.enabled", true, kStabilizer,
      "predictive: run a second, faster filter beside the first and use, for the position and "
      "for the orientation, the one whose recent predictions met the samples the closer",
      [](auto& c) -> auto& { return c.stabilization.predictive.maneuver.enabled; }));
  add_filter(
      t, "stabilization.predictive.maneuver.position", "maneuver position",
      {0.957125, 0.8555625, 0.1373125},
      [](auto& c) -> auto& { return c.stabilization.predictive.maneuver.position; });
  add_filter(
      t, "stabilization.predictive.maneuver.rotation", "maneuver orientation",
      {0.957125, 0.8555625, 0.1373125},
      [](auto& c) -> auto& { return c.stabilization.predictive.maneuver.rotation; });
  t.push_back(real(
      "stabilization.predictive.maneuver.memory", 0.9, {0, 1, false, true}, "", kStabilizer,
      "predictive: the memory of each filter's score, the mean squared residual of its "
      "one-step predictions (score = memory score + (1 - memory) residual^2)",
      [](auto& c) -> auto& { return c.stabilization.predictive.maneuver.memory; }));
  t.push_back(real(
      "stabilization.predictive.feedback_gain_per_s", 15, {0, 1000}, "1/s", kStabilizer,
      "predictive: rate added per radian of angle error (aim at predicted pose "
      "- motor angle)",
      [](auto& c) -> auto& { return c.stabilization.predictive.feedback_gain_per_s; }));
  t.push_back(real(
      "stabilization.predictive.readback_gain", 1, {0, 1}, "", kStabilizer,
      "predictive: share of a read-back's disagreement with the dead-reckoned "
      "angle taken at once",
      [](auto& c) -> auto& { return c.stabilization.predictive.readback_gain; }));
  t.push_back(integer(
      "stabilization.predictive.send_every", 1, {1, 100}, "samples", kStabilizer,
      "predictive: a velocity command every n samples",
      [](auto& c) -> auto& { return c.stabilization.predictive.send_every; }));

  // --- tracker: observations streamed by an image tracker (issue 14)
  {
    constexpr Retunes kTracker = kRetuneSupervisor;  // the engine reads them where it uses them
    const auto tr = [](auto& c) -> auto& { return c.tracker; };
    t.push_back(real(
        "tracker.filter_theta", 0.7, {0, 1, false, true}, "", kTracker,
        "tracked target: the point filter's fading-memory discount (larger: smoother, more lag)",
        [tr](auto& c) -> auto& { return tr(c).filter_theta; }));
    t.push_back(integer(
        "tracker.filter_degree", 3, {2, 3}, "", kTracker,
        "tracked target: 2 (constant acceleration) or 3 (constant jerk, no lag on a swing)",
        [tr](auto& c) -> auto& { return tr(c).filter_degree; }));
    t.push_back(real(
        "tracker.depth_theta", 0.85, {0, 1, false, true}, "", kTracker,
        "tracked target: the discount along the line of sight (stereo's depth noise is 10x more)",
        [tr](auto& c) -> auto& { return tr(c).depth_theta; }));
    t.push_back(real(
        "tracker.stale_after_ms", 300, {1, 60000}, "ms", kTracker,
        "no observation for this long: status says target_stale", [tr](auto& c) -> auto& {
          return tr(c).stale_after_ms;
        }));
    t.push_back(real(
        "tracker.coast_ms", 200, {0, 10000}, "ms", kTracker,
        "past the last observation's image time the target is predicted at full motion this long",
        [tr](auto& c) -> auto& { return tr(c).coast_ms; }));
    t.push_back(real(
        "tracker.stop_ms", 500, {1, 60000}, "ms", kTracker,
        "then it decelerates uniformly to rest over this long, held at its last estimate",
        [tr](auto& c) -> auto& { return tr(c).stop_ms; }));
    t.push_back(real(
        "tracker.max_rate_hz", 120, {1, 10000}, "Hz", kTracker,
        "observations accepted per second, sustained (more are refused as too_fast)",
        [tr](auto& c) -> auto& { return tr(c).max_rate_hz; }));
    t.push_back(integer(
        "tracker.burst", 4, {1, 1000}, "observations", kTracker,
        "observations accepted at once above the rate", [tr](auto& c) -> auto& {
          return tr(c).burst;
        }));
    t.push_back(real(
        "tracker.max_future_ms", 2, {0, 1000}, "ms", kTracker,
        "an image time this far after the host's clock is refused (from_future)",
        [tr](auto& c) -> auto& { return tr(c).max_future_ms; }));
    t.push_back(real(
        "tracker.max_age_ms", 500, {1, 10000}, "ms", kTracker,
        "an image older than this (or than the pose history) is refused (older_than_history)",
        [tr](auto& c) -> auto& { return tr(c).max_age_ms; }));
    t.push_back(real(
        "tracker.max_gap_mm", 5, {0, 10000, true}, "mm", kTracker,
        "pixel observations: stereo rays passing farther apart are refused (gap_too_large)",
        [tr](auto& c) -> auto& { return tr(c).max_gap_mm; }));
    t.push_back(boolean(
        "tracker.compensate_latency", true, kTracker,
        "place each observation at its image time (false: at its arrival, for comparison)",
        [tr](auto& c) -> auto& { return tr(c).compensate_latency; }));
  }

  // --- watchdog
  t.push_back(integer(
      "watchdog.stream_timeout_ms", 250, {20, 60000}, "ms", kStabilizer | kRetuneSupervisor,
      "no VAL sample for this long: every axis is stopped until samples return",
      [](auto& c) -> auto& { return c.watchdog.stream_timeout_ms; }));

  // --- control socket
  t.push_back(path_value(
      "control.socket", "/run/gazed/gazed.sock", {false, 107}, kRestart,
      "the control socket gazectl talks to (a Unix socket path holds 107 "
      "bytes)",
      [](auto& c) -> auto& { return c.control.socket; }));
  t.push_back(octal_mode(
      "control.socket_mode", 0660, kRestart, "permission bits of the socket",
      [](auto& c) -> auto& { return c.control.socket_mode; }));
  t.push_back(integer(
      "control.max_line_bytes", 65536, {256, 16777216}, "bytes", kRestart,
      "longest request line; a longer one closes the connection",
      [](auto& c) -> auto& { return c.control.max_line_bytes; }));
  t.push_back(integer(
      "control.max_clients", 16, {1, 256}, "connections", kRestart,
      "simultaneous control connections; more are refused",
      [](auto& c) -> auto& { return c.control.max_clients; }));
  t.push_back(real(
      "control.max_watch_hz", 50, {0.1, 1000}, "Hz", kRestart,
      "highest rate a watch client may ask for; faster requests are capped",
      [](auto& c) -> auto& { return c.control.max_watch_hz; }));

  // --- record
  t.push_back(path_value(
      "record.path", "", {true, 4095, "no capture"}, kRestart,
      "gazecap file of every byte on the serial lines (PROTOCOLS.md "
      "\"Captures\")",
      [](auto& c) -> auto& { return c.record.path; }));

  // --- log
  t.push_back(choice(
      "log.level", LogLevel::info, kLogLevels, kRestart, "least severe level logged",
      [](auto& c) -> auto& { return c.log.level; }));
  t.push_back(real(
      "log.status_interval_s", 60, {0, 86400}, "s", kRestart,
      "a status line (rates, errors, counters) in the log this often; 0: never",
      [](auto& c) -> auto& { return c.log.status_interval_s; }));

  // --- calibration
  t.push_back(path_value(
      "calibration.path", "/var/lib/gazed/calibration.yaml", {true, 4095, "no offsets"}, kRestart,
      "motor zero offsets written by `gazectl zero`, applied at start",
      [](auto& c) -> auto& { return c.calibration.path; }));

  // --- realtime
  t.push_back(integer(
      "realtime.sched_fifo_priority", 0, {0, 99}, "", kRestart,
      "SCHED_FIFO priority of the control loop; 0: normal scheduling",
      [](auto& c) -> auto& { return c.realtime.sched_fifo_priority; }));
  t.push_back(boolean(
      "realtime.lock_memory", false, kRestart,
      "lock all memory (mlockall) so the loop never waits for a page",
      [](auto& c) -> auto& { return c.realtime.lock_memory; }));

  // --- simulator
  t.push_back(choice(
      "simulator.scenario", Scenario::circle, kScenarios, kRestart,
      "the simulated arm's motion when val.device is empty (circle: TR394 7)",
      [](auto& c) -> auto& { return c.simulator.scenario; }));
  t.push_back(integer(
      "simulator.seed", 1, {0, 2147483647}, "", kRestart,
      "seed of the simulator's noise; the same seed gives the same run",
      [](auto& c) -> auto& { return c.simulator.seed; }));
  t.push_back(real(
      "simulator.motor_lag_ms", 20, {0, 1000}, "ms", kRestart,
      "time constant of the simulated motors' first-order velocity lag",
      [](auto& c) -> auto& { return c.simulator.motor_lag_ms; }));
  t.push_back(real(
      "simulator.motor_dead_time_ms", 0, {0, 500}, "ms", kRestart,
      "the simulated motors' dead time from a command's execution to its effect",
      [](auto& c) -> auto& { return c.simulator.motor_dead_time_ms; }));
  t.push_back(real(
      "simulator.motor_warmup_s", 0, {0, 86400}, "s", kRestart,
      "the simulated motors warm up: lag and dead time drift to the warm values with this "
      "time constant; 0: no drift",
      [](auto& c) -> auto& { return c.simulator.motor_warmup_s; }));
  t.push_back(real(
      "simulator.motor_warm_lag_ms", 20, {0, 1000}, "ms", kRestart,
      "the warm motors' lag (with motor_warmup_s)",
      [](auto& c) -> auto& { return c.simulator.motor_warm_lag_ms; }));
  t.push_back(real(
      "simulator.motor_warm_dead_time_ms", 0, {0, 500}, "ms", kRestart,
      "the warm motors' dead time (with motor_warmup_s)",
      [](auto& c) -> auto& { return c.simulator.motor_warm_dead_time_ms; }));

  // The defaults as YAML text, for the docs, from the bindings themselves.
  Config d{};
  for (const Decl& decl : t) decl.set_default(d);
  for (Decl& decl : t) decl.info.default_value = decl.format(d);
  return t;
}

}  // namespace

const std::vector<Decl>& declarations() {
  static const std::vector<Decl> table = build_table();
  return table;
}

}  // namespace gazed::config::detail
