#pragma once
// The stabilizer: stamped VAL locations (and motor read-backs) in, per-axis velocity commands
// out. One step per sample, time passed in, state explicit, no allocation and no exceptions
// after construction. docs/stabilization.md describes the data flow and every choice made here.
//
//   sample -> history + pose filter -> method (predictive | differencing | jacobian)
//          -> bumpless blend -> limits (range approach, acceleration, velocity) -> commands
//
// Methods:
//  - differencing (TR394 5, eq. 6): the aim at the newest sample minus the aim `window` samples
//    before, over their time difference, is the PID's input (TR394 5's PID, default gains).
//  - jacobian (TR394 6.1): the pose rate over the same window, through the aim Jacobian (3.4),
//    is the PID's input.
//  - predictive (default; TR394 8's plan): an alpha-beta-gamma filter on the pose predicts it
//    at the moment each command takes effect; the aim rate there is fed forward (compensated
//    for the motor's lag) and the angle error between the aim at the predicted pose and the
//    motor's angle (dead-reckoned from the commands, corrected by read-backs) is fed back.

#include "gazed/common/enum_names.hpp"
#include "gazed/control/axis_model.hpp"
#include "gazed/control/estimator.hpp"
#include "gazed/control/gaze_rate.hpp"
#include "gazed/control/history.hpp"
#include "gazed/control/limits.hpp"
#include "gazed/control/method.hpp"
#include "gazed/control/not_set.hpp"
#include "gazed/control/pid.hpp"
#include "gazed/control/timing_identifier.hpp"
#include "gazed/control/tuning.hpp"
#include "gazed/kinematics/axis.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/kinematics/head_geometry.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gazed::control {

/// Head axes in the order of every per-axis array here (kinematics/axis.hpp).
using kin::Axis;
using kin::axis_index;

/// The stabilizer's configuration. Its tunable fields carry no values: each starts unset (NaN,
/// a count of 0, kMethodNotSet, kPidInputNotSet; not_set.hpp), which check_config() refuses
/// naming the field, so a field nobody set fails loudly. gazed's values are config's parameter
/// table's, through engine::stabilizer_config (docs/config.md "Where the keys go"). The fields
/// with a value here are not parameters: properties of the controller and the read-back
/// (PROTOCOLS.md) and the least size of the history ring.
struct StabilizerConfig {
  Method method = kMethodNotSet;
  /// Samples between the two differenced locations (TR394 6.2 uses 10).
  std::size_t window = 0;
  /// Differencing and Jacobian: a velocity command every n samples (TR394 6.2 "threshold").
  int send_every = 0;
  PidGains tilt_pid;
  PidGains pan_pid;  ///< both pans
  PidInput pid_input = kPidInputNotSet;
  PredictiveTuning predictive;
  /// Pose history ring capacity (> window); the binding makes it at least 2 window + 8.
  std::size_t history_capacity = 256;

  /// What the stabilizer never commands beyond (motors.limits shrunk by
  /// stabilization.range_margin_deg at both ends, their velocity and acceleration bounds).
  AxisLimits tilt_limits;
  AxisLimits pan_limits;

  /// The axes stop this far inside the range: the read-back's resolution (0.001°) and the
  /// uncertainty of when the controller executes a command leave the model that far off.
  double range_margin_rad = kin::deg_to_rad(0.002);
  /// Where the controller itself stops an axis (its configured limits, motors.limits): the
  /// dead-reckoned model stops there too. Fixed at construction (reconfigure keeps them).
  kin::AngleRange controller_tilt_range{kNotSet, kNotSet};
  kin::AngleRange controller_pan_range{kNotSet, kNotSet};

  /// How late a command may run after the host expects it (the controller's tick, when the
  /// host does not know its phase): the range approach allows twice this.
  double motor_delay_s = 0.0025;
  /// The controller's first-order velocity lag time constant (motors.delay_ms).
  double motor_lag_s = kNotSet;
  /// From a command's execution to the axis starting to follow it (motors.dead_time_ms).
  double motor_dead_time_s = 0;
  /// Issue 16: the dead time and the lag identified online (timing_identifier.hpp) replace
  /// the two above per axis once confident (motors.timing learned); they are its prior.
  bool learn_timing = false;
  TimingIdentifierConfig timing;

  /// No sample for this long: the head is stopped (tick()) and the status is no_data.
  double stale_after_s = kNotSet;
  /// A gap this long between samples restarts the history and the filter.
  double restart_gap_s = kNotSet;
  /// After a method switch the command moves from the old method's towards the new method's
  /// with this time constant (bumpless transfer); 0: at once.
  double bumpless_tau_s = kNotSet;
};

/// A configuration problem: the field and what is wrong with it; ok() when there is none.
struct ConfigError {
  const char* field = nullptr;
  const char* problem = nullptr;
  bool ok() const { return field == nullptr; }
};
ConfigError check_config(const StabilizerConfig& config);

enum class Status : std::uint8_t {
  ok,
  warming_up,          ///< too few samples yet for the method's rates
  holding,             ///< hold() was asked: the head is stopped
  target_unreachable,  ///< the aim is impossible or outside the range: the head is held
  no_target,           ///< no target was set
  no_data,             ///< no sample for stale_after_s: the head is stopped
  motors_unknown,      ///< an axis angle has not been read back or set yet: nothing is sent
  bad_sample,          ///< the sample was not finite or not newer than the last: ignored
  non_finite,          ///< a computation was not finite: the head is held
  invalid_config,      ///< check_config failed: nothing is ever sent
};
/// The words of the daemon's status ("stabilizer_status") and gazesim's JSON.
constexpr auto enum_names(Status) {
  return common::make_enum_names<Status>(
      {"ok", "warming up", "holding", "target unreachable", "no target", "no data",
       "motor angles unknown", "bad sample", "non-finite result", "invalid configuration"});
}
constexpr const char* to_string(Status s) { return common::enum_c_str(s, "unknown"); }

/// One stamped VAL location as the host received it (drivers/: robotalk or probocom).
struct PoseSample {
  double t_s = 0;    ///< host monotonic stamp, s (robotalk: arrival of the terminator)
  double age_s = 0;  ///< how long before t_s VAL took the pose: the frame's wire time for
                     ///< robotalk; 0 when the stamp is already the sample time (probocom)
  kin::Loc loc;      ///< mm and rad
};

struct AxisCommand {
  bool send = false;          ///< send this velocity now
  double velocity_rad_s = 0;  ///< the commanded velocity (rounded as on the wire)
  double velocity_dps = 0;    ///< the same in degrees per second, three fraction digits
  bool limited = false;       ///< a limit changed it
};

struct StepResult {
  Status status = Status::no_data;
  kin::AimStatus aim_status = kin::AimStatus::ok;
  Method method = Method::predictive;
  std::array<AxisCommand, 3> axes{};  ///< tilt, left, right
  AxisArray aim_rad{};                ///< the aim the commands are for
  AxisArray desired_rad_s{};          ///< the method's velocity, before the limits
  /// The method's rate before the PID (TR394 7's "BEFORE PID"): differencing eq. 6, the
  /// Jacobian's J times the pose rate (6.1), predictive the aim rate fed forward. And the PID's
  /// output (predictive: feed-forward plus feedback), before the bumpless blend and the limits;
  /// between the PID's iterations (send_every) the last one. Zeros on an inactive step.
  AxisArray method_rate_rad_s{};
  AxisArray pid_rad_s{};
  AxisArray motor_rad{};   ///< the model's angle where the commands take effect
  AxisArray t_effect_s{};  ///< when each axis's command is expected to take effect
  bool any_send() const { return axes[0].send || axes[1].send || axes[2].send; }
};

/// When the host expects each axis's next velocity command to run at the controller, s: its
/// motor link's reckoning of the window, the line and the controller's ticks
/// (drivers::MotorLink::predict_execution_s). The command takes effect then. The host frames
/// the commands and knows the line; control does not, so it is told the times.
struct MotorLineTiming {
  AxisArray execution_s{};
};

class Stabilizer {
 public:
  Stabilizer(const kin::HeadModel& head, const StabilizerConfig& config);

  const StabilizerConfig& config() const { return config_; }
  const ConfigError& config_error() const { return config_error_; }

  /// Swaps in a new configuration (a SIGHUP reload) without a jump in the commands; a
  /// configuration that fails check_config() is refused (returned) and nothing changes.
  /// Kept: the pose history (its ring stays unless next.window does not fit it: then it grows,
  /// the one allocation, keeping the newest samples), the pose filter's state (new gains from
  /// the next sample), the PIDs' decayed sums and last errors (new gains from their next
  /// iteration; reset and primed instead when pid_input changes, since the input means
  /// something else), the axis models (new lag from now on), the target and hold state. A new
  /// `method` is switched to as set_method() does. Reset: the send cadence (the next sample is a
  /// send sample). Every change is followed by the bumpless transfer of a method switch: the
  /// next active step's command equals the last one sent and moves to the new configuration's
  /// with bumpless_tau_s. The limits are the exception: a narrower velocity, acceleration or
  /// range limit holds from the next step on (the command never exceeds a limit in force).
  /// Controller ranges, baud and bits per byte are not changed (restart-only settings).
  ConfigError reconfigure(const StabilizerConfig& next);

  /// A LAB target (mm) moving with a constant LAB velocity (mm/s) from t_s on; with an
  /// acceleration (mm/s^2, a tracked target's estimate) along the parabola it gives.
  void set_target(const kin::Vec3& target_lab_mm, const kin::Vec3& velocity_lab_mm_s, double t_s,
                  const kin::Vec3& acceleration_lab_mm_s2 = kin::Vec3::Zero());
  void clear_target() { has_target_ = false; }
  bool has_target() const { return has_target_; }
  /// The target's position at t_s.
  kin::Vec3 target_at(double t_s) const;
  /// The target's LAB velocity, mm/s (as set: at the target's reference time).
  const kin::Vec3& target_velocity() const { return target_velocity_; }
  /// The target's LAB velocity at t_s, mm/s.
  kin::Vec3 target_velocity_at(double t_s) const;

  /// Switches method at the next sample, bumplessly.
  void set_method(Method m) { pending_method_ = m; }
  Method method() const { return method_; }

  void hold() { holding_ = true; }
  void resume() { holding_ = false; }
  bool holding() const { return holding_; }

  /// An axis angle the motors reported (P read-back), measured at t_s (host time).
  void observe_motor_angle(Axis axis, double angle_rad, double t_s);
  /// The controller executed a velocity command of this axis at t_s (host time: the reply's
  /// arrival minus its wire time): the dead-reckoned model takes the true execution time.
  void on_command_executed(Axis axis, double velocity_rad_s, double t_s);
  /// Declares all three angles at t_s, at rest (after a slew or at start-up).
  void set_motor_angles(const kin::HeadAngles& angles, double t_s);
  /// The controller stopped every axis at t_s (an S, or a FAULT): velocities go to zero.
  void on_motors_stopped(double t_s);

  /// One sample: history, estimate, method, limits. t_now_s is when this step runs (stamp plus
  /// the processing so far); `line` how the motor line delays the commands. Commands marked
  /// `send` are assumed sent now, in axis order.
  const StepResult& step(const PoseSample& sample, double t_now_s, const MotorLineTiming& line);
  /// No new sample: stops the head when the stream is stale.
  const StepResult& tick(double t_now_s, const MotorLineTiming& line);
  /// The same for a caller without a motor line (the tests): every command runs
  /// motor_delay_s after t_now_s.
  const StepResult& step(const PoseSample& sample, double t_now_s) {
    return step(sample, t_now_s, immediate_line(t_now_s));
  }
  const StepResult& tick(double t_now_s) { return tick(t_now_s, immediate_line(t_now_s)); }
  const StepResult& last() const { return result_; }

  const PoseHistory& history() const { return history_; }
  const PoseFilter& filter() const { return filter_; }
  const AxisModel& axis_model(Axis a) const { return models_[axis_index(a)]; }
  /// Issue 16: what the timing identifiers found and the head's lag behind the aim.
  const TimingLearner& timing_learner() const { return learner_; }
  /// The dead time and the lag in force for an axis (configured, or learned once confident).
  double dead_time_s(Axis a) const { return dead_s_[axis_index(a)]; }
  double lag_s(Axis a) const { return lag_s_[axis_index(a)]; }
  const kin::HeadModel& head() const { return head_; }

 private:
  struct Timing {
    std::array<double, 3> t_effect{};  // per axis
    double hold_s = 0;                 // until the next command of the same axis
    double reaction_s = 0;             // for the range approach
  };
  Timing timing(double t_now, const MotorLineTiming& line) const;
  MotorLineTiming immediate_line(double t_now_s) const;
  const AxisLimits& limits(std::size_t axis) const {
    return axis == 0 ? config_.tilt_limits : config_.pan_limits;
  }
  bool in_range(const AxisArray& aim) const;
  /// The dead time and the lag of axis i from the configuration or its identifier.
  void refresh_timing(std::size_t i);
  /// The method's desired velocities; false with result_.status set when there are none.
  bool predictive(const Timing& tm, AxisArray& desired);
  bool differencing(AxisArray& desired, bool iterate_pid);
  bool jacobian(AxisArray& desired, bool iterate_pid);
  void run_pids(const AxisArray& rate, AxisArray& desired, bool iterate);
  void prime_pids(const AxisArray& rate);
  void reset_pids();
  /// Limits, rounding and the send decision for `desired` (zeros when holding or stopping).
  void finish(const Timing& tm, const AxisArray& desired, double t_now, bool send_now);
  double sample_interval_s() const;
  kin::AimResult cached_aim(StampedPose& pose) const;

  kin::HeadModel head_;
  StabilizerConfig config_;
  ConfigError config_error_;

  PoseHistory history_;
  PoseFilter filter_;
  std::array<Pid, 3> pids_;
  std::array<AxisModel, 3> models_;
  TimingLearner learner_;
  AxisArray dead_s_{};  // in force, per axis
  AxisArray lag_s_{};

  Method method_;
  std::optional<Method> pending_method_;
  bool has_target_ = false;
  kin::Vec3 target_lab_ = kin::Vec3::Zero();
  kin::Vec3 target_velocity_ = kin::Vec3::Zero();
  kin::Vec3 target_acceleration_ = kin::Vec3::Zero();
  bool target_accelerates_ = false;  // false: the constant-velocity formula, as before
  double target_t_s_ = 0;
  std::uint64_t target_generation_ = 0;  // counts set_target calls (history aims cache on it)
  bool holding_ = false;

  std::array<double, 3> last_command_{};  // rad/s, as last sent
  std::array<double, 3> last_sent_t_{};   // host time of the last send, per axis
  std::array<bool, 3> ever_sent_{};
  std::array<double, 3> bump_offset_{};  // bumpless transfer
  double bump_t_s_ = 0;
  std::uint64_t samples_ = 0;         // accepted samples since start
  std::uint64_t method_samples_ = 0;  // samples since the method last changed
  double last_stamp_s_ = 0;
  bool prime_pids_ = false;
  bool retuned_ = false;  // reconfigure() since the last active step: bumpless transfer
  std::array<AxisMotion, 3> motion_{};  // each axis where its command takes effect (this step)
  AxisArray pid_output_{};              // the PIDs' last outputs
  double pid_t_s_ = 0;                  // the sample time of their last iteration
  bool pid_has_time_ = false;
  StepResult result_;
};

}  // namespace gazed::control
