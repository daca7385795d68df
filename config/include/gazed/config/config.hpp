#pragma once
// The daemon's configuration as a plain typed struct: the result of loading gazed.yaml.
//
// Every field here is declared exactly once, with its YAML key, type, default, bounds, unit,
// description and whether a reload may change it, in the parameter table (params.cpp; see
// params.hpp and docs/config.md). The struct has no default member values on purpose: the
// defaults live in that table alone, so a Config is obtained from defaults() or from the loader
// (load.hpp), never by value-initialising one.
//
// Units are in the names (mm, deg, dps, ms, hz) because this is a boundary of the system
// (STYLE.md "Units in the name where a value crosses a boundary"). Paths are absolute after
// loading when the file was given by an absolute path (a relative path in the file is taken
// relative to the file's folder).

#include "gazed/control/method.hpp"
#include "gazed/control/pid.hpp"
#include "gazed/control/tuning.hpp"
#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gazed::config {

/// A closed interval [min, max] as written in YAML: `[min, max]`.
template <class T>
struct Interval {
  T min;
  T max;
  bool operator==(const Interval&) const = default;
};

// --- Enumerations (each with its YAML spelling; to_string and the table agree by construction)

enum class Protocol : std::uint8_t { robotalk, probocom };  ///< PROTOCOLS.md
/// motors.timing: the prediction's dead time and lag as configured, or as identified (issue 16).
enum class MotorTiming : std::uint8_t { configured, learned };
/// probocom: what gazed asks VAL for (PROTOCOLS.md): L the location, J the joint angles.
enum class PollRequest : std::uint8_t { location, joints };
enum class Parity : std::uint8_t { none, even, odd };
enum class FlowControl : std::uint8_t { none, rtscts, xonxoff };
enum class LogLevel : std::uint8_t {
  trace,
  debug,
  info,
  warn,
  error,
  critical,
  off
};                                                                     ///< spdlog's
enum class ToolKind : std::uint8_t { nulltool, flange_tool, custom };  ///< VAL's TOOL setting
/// The arm's DH table for precision points (shared/reference/puma-dh.md, docs/kinematics.md).
enum class ArmModel : std::uint8_t { rochester_lab, puma560, custom };
/// The simulated world's scenarios (the simulator's names, TR394 7 and 8; circle-swing: the
/// circle with the head turning, docs/stabilization.md).
enum class Scenario : std::uint8_t {
  circle,
  sweep_y,
  sweep_o,
  step,
  random,
  moving_target,
  circle_swing,
  joint_circle  ///< issue 13: J1, J2 on a circle, the pose through arm.*
};

std::string_view to_string(Protocol v);
std::string_view to_string(MotorTiming v);
std::string_view to_string(PollRequest v);  ///< "L", "J"
std::string_view to_string(Parity v);
std::string_view to_string(FlowControl v);
std::string_view to_string(LogLevel v);
std::string_view to_string(ToolKind v);
std::string_view to_string(ArmModel v);
std::string_view to_string(Scenario v);

// --- Sections

/// RS-232 settings shared by the VAL line and the motor line(s) (PROTOCOLS.md: 9600 8N1, no
/// flow control by default).
struct SerialSettings {
  int baud;       ///< one of the standard termios rates
  int data_bits;  ///< 5..8
  Parity parity;
  int stop_bits;  ///< 1 or 2
  FlowControl flow_control;
  Interval<int> reopen_backoff_ms;  ///< [first retry delay, longest delay]; doubles in between
  /// Bits on the wire per byte: start bit, data bits, parity bit if any, stop bits.
  int bits_per_byte() const { return 1 + data_bits + (parity == Parity::none ? 0 : 1) + stop_bits; }
};

/// `val:` the VAL II controller's line (TR394 4).
struct ValConfig : SerialSettings {
  std::string device;  ///< tty path; empty: the VAL side is simulated
  Protocol protocol;
  double poll_hz;                ///< probocom request rate (TR394 4: about 15 Hz)
  int reply_timeout_ms;          ///< probocom: a request unanswered this long is a timeout
  PollRequest probocom_request;  ///< probocom: L, or J (joint angles through arm.*'s FK)
  double joint_step_deg;         ///< the rounding of a precision point's joints (VAL: 0.1)
  bool simulated() const { return device.empty(); }
};

/// `motors.limits:` what the daemon never commands beyond (PROTOCOLS.md's controller limits).
struct MotorLimits {
  Interval<double> tilt_deg;
  Interval<double> pan_deg;
  double velocity_dps;       ///< |velocity| bound of every axis
  double acceleration_dps2;  ///< |change of commanded velocity| per second, every axis
};

/// `motors:` the head's motor controller: one line for all three axes (`device`), or one line
/// per axis (`tilt`, `left`, `right`); all empty: the motors are simulated.
struct MotorsConfig : SerialSettings {
  std::string device;
  std::string tilt;
  std::string left;
  std::string right;
  int buffer_size;       ///< the controller's input buffer (PROTOCOLS.md: 8)
  int in_flight;         ///< unanswered commands the host allows itself, <= buffer_size
  double readback_hz;    ///< `P` angle read-back rate; 0: no read-back (dead reckoning)
  int reply_timeout_ms;  ///< a command unanswered this long: the window is resynchronised
  MotorLimits limits;
  double delay_ms;      ///< configured motor delay: command sent to velocity reached
  double dead_time_ms;  ///< configured dead time from a command's execution to its effect
  MotorTiming timing;   ///< configured: delay_ms and dead_time_ms; learned: identified online
  Interval<double> dead_time_range_ms;  ///< where the identified dead time may go
  Interval<double> lag_range_ms;        ///< where the identified lag may go
  bool per_axis() const { return !tilt.empty() || !left.empty() || !right.empty(); }
  bool simulated() const { return device.empty() && !per_axis(); }
};

/// `head:` which geometry and which TOOL VAL reports locations of (TR394 2.1, ERRATA sets).
struct HeadConfig {
  /// A built-in profile name (tr394, tr394-text, tr259) or an absolute path to a head file.
  std::string profile;
  ToolKind tool_kind;
  /// The TOOL as a VAL location relative to T6: X, Y, Z mm and O, A, T deg (for the named tools
  /// their VAL values: NULLTOOL (0,0,0,90,-90,0), FLANGE_TOOL (0,0,0,-180,0,-90)).
  std::array<double, 6> tool_val;
  /// Whether `profile` is a head file's path: it contains '/' or ends in ".yaml" or ".yml"
  /// (anything else is a built-in profile name).
  bool profile_is_path() const;
  kin::Loc tool() const { return kin::Loc::from_val(tool_val); }
};

/// One standard-DH row of `arm.dh`, as puma.hpp's DhLink: A_i = Rot_z(theta_i) Trans(0,0,d)
/// Trans(a,0,0) Rot_x(alpha) with theta_i = sign * q_i + offset (q_i VAL's joint angle).
struct DhRow {
  double d_mm;
  double a_mm;
  double alpha_deg;
  double offset_deg;
  double sign;  ///< 1 or -1
  bool operator==(const DhRow&) const = default;
};

/// `arm:` the Puma's forward kinematics, which turn VAL precision points (P frames: six joint
/// angles) into locations (TR259 13.3). A named model brings its table, base and T6 frames;
/// `custom` takes the table from `dh`. `base` and `t6` override the model's frames. Frames are
/// written as VAL relative locations [X, Y, Z, O, A, T] (mm, deg), i.e. Trans(X,Y,Z) Rot_x(-O)
/// Rot_y(A) Rot_z(T) as VAL's TOOL setting (kin::relative_transform): all zeros is the identity.
struct ArmConfig {
  ArmModel model;
  std::optional<std::array<DhRow, 6>> dh;     ///< the table; given exactly when model is custom
  std::optional<std::array<double, 6>> base;  ///< LAB from the DH base frame; absent: the model's
  std::optional<std::array<double, 6>>
      t6;  ///< the DH end frame relative to T6; absent: the model's
  /// The model the daemon uses: the named table (or `dh`) with `base` and `t6` applied.
  kin::PumaModel puma() const;
};

/// The PIDs of TR394 5 (control/pid.hpp's gains).
struct PidConfig {
  control::PidGains tilt;
  control::PidGains pan;  ///< both pans
};

/// `stabilization:` method and target (TR394 5-7).
/// The method (control::Method), the PID input (control::PidInput) and the predictive method's
/// parameters (control::PredictiveTuning: two alpha-beta-gamma filters in the g-h-k form of
/// control/estimator.hpp, the feedback and read-back gains, the send cadence) are control/'s
/// own types; docs/config.md "Predictive parameters".
struct StabilizationConfig {
  control::Method mode;
  std::array<double, 3> target_lab_mm;
  std::array<double, 3> target_velocity_lab_mm_s;
  int window;      ///< samples between the two differenced locations (TR394 6.2: 10)
  int send_every;  ///< differencing/jacobian: a command every n samples (TR394 6.2 "threshold": 4)
  control::PidInput pid_input;
  PidConfig pid;
  control::PredictiveTuning predictive;
  double bumpless_tau_ms;   ///< after a mode switch, the command blends into the new one's
  double restart_gap_ms;    ///< a gap this long between samples restarts history and filter
  double range_margin_deg;  ///< the stabilizer keeps this far inside motors.limits' ranges
  /// A VAL sample whose residual against the filter's prediction would move the gaze more
  /// than this (or than the line's own noise allows) waits for the next one (0: off).
  double residual_gate_deg;
};

/// `tracker:` targets streamed by an image tracker (`observe`; control/target_tracker.hpp,
/// docs/stabilization.md "Tracked targets").
struct TrackerConfig {
  double filter_theta;      ///< the target's point filter: fading-memory discount
  int filter_degree;        ///< 2 (constant acceleration) or 3 (constant jerk)
  double depth_theta;       ///< the same along the line of sight (stereo's depth is noisier)
  double stale_after_ms;    ///< no observation for this long: status says target_stale
  double coast_ms;          ///< past the last image the target is predicted this long ...
  double stop_ms;           ///< ... then decelerates to rest over this long
  double max_rate_hz;       ///< observations accepted per second, sustained
  int burst;                ///< ... and at once
  double max_future_ms;     ///< an image time this far after now is refused
  double max_age_ms;        ///< an image older than this is refused
  double max_gap_mm;        ///< stereo rays passing farther apart are refused
  bool compensate_latency;  ///< false: an observation counts as of its arrival
};

/// `watchdog:`
struct WatchdogConfig {
  int stream_timeout_ms;  ///< no VAL sample for this long: the head is stopped
};

/// `control:` the control socket (gazectl).
struct ControlConfig {
  std::string socket;   ///< Unix socket path
  int socket_mode;      ///< permission bits, e.g. 0660 (octal)
  int max_line_bytes;   ///< longest request line accepted
  int max_clients;      ///< simultaneous connections
  double max_watch_hz;  ///< highest status-stream rate a `watch` client may ask for
};

/// `record:` capture of the serial traffic (PROTOCOLS.md "Captures").
struct RecordConfig {
  std::string path;  ///< gazecap file to write; empty: no capture
  bool enabled() const { return !path.empty(); }
};

/// `log:`
struct LogConfig {
  LogLevel level;
  double status_interval_s;  ///< a status line in the log this often; 0: never
};

/// `calibration:` offsets applied after `gazectl zero`.
struct CalibrationConfig {
  std::string path;
};

/// `realtime:`
struct RealtimeConfig {
  int sched_fifo_priority;  ///< SCHED_FIFO priority of the loop thread; 0: normal scheduling
  bool lock_memory;         ///< mlockall(MCL_CURRENT | MCL_FUTURE) at start
};

/// `simulator:` the simulated world used for whichever side has no device (val.device empty,
/// motors all empty).
struct SimulatorConfig {
  Scenario scenario;
  std::int64_t seed;
  double motor_lag_ms;        ///< first-order velocity lag of the simulated motors
  double motor_dead_time_ms;  ///< the simulated motors' dead time after an execution
  double motor_warmup_s;      ///< the drift's time constant towards the warm values; 0: none
  double motor_warm_lag_ms;
  double motor_warm_dead_time_ms;
};

struct Config {
  ValConfig val;
  MotorsConfig motors;
  HeadConfig head;
  ArmConfig arm;
  StabilizationConfig stabilization;
  TrackerConfig tracker;
  WatchdogConfig watchdog;
  ControlConfig control;
  RecordConfig record;
  LogConfig log;
  CalibrationConfig calibration;
  RealtimeConfig realtime;
  SimulatorConfig simulator;
};

/// The declared defaults (the parameter table's), equal to config/gazed.yaml.
Config defaults();

}  // namespace gazed::config
