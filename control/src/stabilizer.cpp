#include "gazed/control/stabilizer.hpp"

#include "gazed/control/wire.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace gazed::control {

namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0; }

bool valid_pid(const PidGains& g) {
  return std::isfinite(g.kp) && std::isfinite(g.ki) && std::isfinite(g.kd) && std::isfinite(g.kg) &&
         std::isfinite(g.c) && g.c >= 0 && g.c < 1;
}

bool known(Method m) {
  return m == Method::predictive || m == Method::differencing || m == Method::jacobian;
}

bool known(PidInput p) { return p == PidInput::desired_velocity || p == PidInput::velocity_error; }

}  // namespace

ConfigError check_config(const StabilizerConfig& c) {
  if (!known(c.method)) return {"method", "is not set (predictive, differencing or jacobian)"};
  if (!known(c.pid_input)) return {"pid_input", "is not set (desired_velocity or velocity_error)"};
  if (c.window < 1) return {"window", "must be at least 1"};
  if (c.history_capacity <= c.window) return {"history_capacity", "must exceed window"};
  if (c.send_every < 1) return {"send_every", "must be at least 1"};
  if (c.predictive.send_every < 1) return {"predictive.send_every", "must be at least 1"};
  if (!valid_pid(c.tilt_pid)) return {"tilt_pid", "gains must be finite with 0 <= c < 1"};
  if (!valid_pid(c.pan_pid)) return {"pan_pid", "gains must be finite with 0 <= c < 1"};
  if (!c.predictive.position.valid())
    return {"predictive.position", "alpha-beta-gamma gains are not a stable filter"};
  if (!c.predictive.rotation.valid())
    return {"predictive.rotation", "alpha-beta-gamma gains are not a stable filter"};
  if (c.predictive.maneuver.enabled) {
    if (!c.predictive.maneuver.position.valid())
      return {"predictive.maneuver.position", "alpha-beta-gamma gains are not a stable filter"};
    if (!c.predictive.maneuver.rotation.valid())
      return {"predictive.maneuver.rotation", "alpha-beta-gamma gains are not a stable filter"};
    const double m = c.predictive.maneuver.memory;
    if (!(std::isfinite(m) && m >= 0 && m < 1))
      return {"predictive.maneuver.memory", "must be within [0, 1)"};
  }
  if (!(std::isfinite(c.predictive.feedback_gain_per_s) && c.predictive.feedback_gain_per_s >= 0))
    return {"predictive.feedback_gain_per_s", "must be finite and >= 0"};
  if (!(std::isfinite(c.predictive.readback_gain) && c.predictive.readback_gain >= 0 &&
        c.predictive.readback_gain <= 1))
    return {"predictive.readback_gain", "must be within [0, 1]"};
  if (!(std::isfinite(c.range_margin_rad) && c.range_margin_rad >= 0))
    return {"range_margin_rad", "must be finite and >= 0"};
  if (!c.tilt_limits.valid())
    return {"tilt_limits", "need min < max and positive finite velocity and acceleration bounds"};
  if (!c.pan_limits.valid())
    return {"pan_limits", "need min < max and positive finite velocity and acceleration bounds"};
  if (!(c.controller_tilt_range.min < c.controller_tilt_range.max))
    return {"controller_tilt_range", "needs min < max"};
  if (!(c.controller_pan_range.min < c.controller_pan_range.max))
    return {"controller_pan_range", "needs min < max"};
  if (!(std::isfinite(c.motor_delay_s) && c.motor_delay_s >= 0))
    return {"motor_delay_s", "must be finite and >= 0"};
  if (!(std::isfinite(c.motor_lag_s) && c.motor_lag_s >= 0))
    return {"motor_lag_s", "must be finite and >= 0"};
  if (!(std::isfinite(c.motor_dead_time_s) && c.motor_dead_time_s >= 0))
    return {"motor_dead_time_s", "must be finite and >= 0"};
  if (!(c.timing.min_dead_time_s >= 0 && c.timing.min_dead_time_s <= c.timing.max_dead_time_s &&
        c.timing.min_lag_s >= 0 && c.timing.min_lag_s <= c.timing.max_lag_s))
    return {"timing", "needs 0 <= min <= max for the dead time and the lag"};
  if (!finite_positive(c.stale_after_s)) return {"stale_after_s", "must be positive"};
  if (!finite_positive(c.restart_gap_s)) return {"restart_gap_s", "must be positive"};
  if (!(std::isfinite(c.bumpless_tau_s) && c.bumpless_tau_s >= 0))
    return {"bumpless_tau_s", "must be finite and >= 0"};
  return {};
}

Stabilizer::Stabilizer(const kin::HeadModel& head, const StabilizerConfig& config)
    : head_(head),
      config_(config),
      config_error_(check_config(config)),
      history_(std::max(config.history_capacity, config.window + 1)),
      filter_(config.predictive.position, config.predictive.rotation),
      pids_{Pid(config.tilt_pid), Pid(config.pan_pid), Pid(config.pan_pid)},
      models_{AxisModel(config.motor_lag_s, config.controller_tilt_range.min,
                        config.controller_tilt_range.max),
              AxisModel(config.motor_lag_s, config.controller_pan_range.min,
                        config.controller_pan_range.max),
              AxisModel(config.motor_lag_s, config.controller_pan_range.min,
                        config.controller_pan_range.max)},
      method_(config.method) {
  if (config_error_.ok()) filter_.set_maneuver(config.predictive.maneuver);
  learner_.configure(config.timing);
  for (std::size_t i = 0; i < 3; ++i) refresh_timing(i);
  result_.method = method_;
  result_.status = config_error_.ok() ? Status::no_data : Status::invalid_config;
}

ConfigError Stabilizer::reconfigure(const StabilizerConfig& next_in) {
  StabilizerConfig next = next_in;
  // Settings the stabilizer was built with and does not change live (restart-only keys).
  next.controller_tilt_range = config_.controller_tilt_range;
  next.controller_pan_range = config_.controller_pan_range;
  if (history_.capacity() > next.window) next.history_capacity = history_.capacity();
  const ConfigError e = check_config(next);
  if (!e.ok()) return e;
  if (next.history_capacity != history_.capacity()) {
    // The ring is too small for the new window: a larger one with the newest samples.
    PoseHistory grown(next.history_capacity);
    for (std::size_t age = std::min(history_.size(), next.history_capacity); age-- > 0;)
      grown.push(history_.back(age).t_s, history_.back(age).loc);
    history_ = std::move(grown);
  }
  filter_.set_gains(next.predictive.position, next.predictive.rotation);
  filter_.set_maneuver(next.predictive.maneuver);
  pids_[0].set_gains(next.tilt_pid);
  pids_[1].set_gains(next.pan_pid);
  pids_[2].set_gains(next.pan_pid);
  if (next.pid_input != config_.pid_input) prime_pids_ = method_ != Method::predictive;
  learner_.configure(next.timing);
  if (next.method != (pending_method_ ? *pending_method_ : method_)) pending_method_ = next.method;
  config_ = next;
  for (std::size_t i = 0; i < 3; ++i) refresh_timing(i);
  config_error_ = ConfigError{};
  method_samples_ = 0;  // the next sample sends (and iterates the PIDs)
  retuned_ = true;
  return {};
}

void Stabilizer::set_target(const kin::Vec3& target, const kin::Vec3& velocity, double t_s,
                            const kin::Vec3& acceleration) {
  if (!target.allFinite() || !velocity.allFinite() || !std::isfinite(t_s) ||
      !acceleration.allFinite()) {
    has_target_ = false;
    return;
  }
  target_lab_ = target;
  target_velocity_ = velocity;
  target_acceleration_ = acceleration;
  target_accelerates_ = !acceleration.isZero(0.0);
  target_t_s_ = t_s;
  has_target_ = true;
  ++target_generation_;
}

kin::Vec3 Stabilizer::target_at(double t_s) const {
  const double dt = t_s - target_t_s_;
  if (!target_accelerates_) return target_lab_ + target_velocity_ * dt;
  return target_lab_ + target_velocity_ * dt + 0.5 * dt * dt * target_acceleration_;
}

kin::Vec3 Stabilizer::target_velocity_at(double t_s) const {
  if (!target_accelerates_) return target_velocity_;
  return target_velocity_ + target_acceleration_ * (t_s - target_t_s_);
}

void Stabilizer::refresh_timing(std::size_t i) {
  const TimingEstimate& e = learner_.axes[i].estimate();
  const bool learned = config_.learn_timing && e.confident;
  dead_s_[i] = learned ? e.dead_time_s : config_.motor_dead_time_s;
  lag_s_[i] = learned ? e.lag_s : config_.motor_lag_s;
  models_[i].set_lag(lag_s_[i]);
}

void Stabilizer::observe_motor_angle(Axis axis, double angle_rad, double t_s) {
  if (!std::isfinite(angle_rad) || !std::isfinite(t_s)) return;
  const std::size_t i = axis_index(axis);
  learner_.axes[i].readback(t_s, angle_rad);
  learner_.lag_behind_aim[i].readback(t_s, angle_rad);
  refresh_timing(i);
  models_[i].observe(t_s, angle_rad, config_.predictive.readback_gain);
}

void Stabilizer::on_command_executed(Axis axis, double velocity_rad_s, double t_s) {
  if (!std::isfinite(t_s) || !std::isfinite(velocity_rad_s)) return;
  const std::size_t i = axis_index(axis);
  learner_.axes[i].executed(t_s, velocity_rad_s);
  // The axis follows the command a dead time after the controller ran it.
  models_[i].executed(t_s + dead_s_[i], velocity_rad_s);
}

void Stabilizer::set_motor_angles(const kin::HeadAngles& angles, double t_s) {
  const AxisArray a = to_array(angles);
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(t_s)) continue;
    models_[i].reset(t_s, a[i], 0.0);
    learner_.axes[i].restart(t_s);
    last_command_[i] = 0;
  }
}

void Stabilizer::on_motors_stopped(double t_s) {
  for (std::size_t i = 0; i < 3; ++i) {
    if (models_[i].known()) models_[i].command(t_s, 0.0);
    learner_.axes[i].stopped(t_s);
    last_command_[i] = 0;
    last_sent_t_[i] = t_s;
  }
}

double Stabilizer::sample_interval_s() const {
  const double dt = history_.mean_interval_s(config_.window);
  return dt > 0 ? dt : 0.05;  // until two samples are in: TR394 4's ~20 Hz
}

MotorLineTiming Stabilizer::immediate_line(double t_now_s) const {
  MotorLineTiming line;
  line.execution_s.fill(t_now_s + config_.motor_delay_s);
  return line;
}

Stabilizer::Timing Stabilizer::timing(double t_now, const MotorLineTiming& line) const {
  // Each axis's command takes effect when the host expects the controller to run it (never
  // before now: a stale or missing expectation counts as now plus the tick's delay).
  // Plus the axis's dead time: it follows the command that long after the controller ran it.
  Timing tm;
  for (std::size_t i = 0; i < 3; ++i) {
    const double e = line.execution_s[i];
    tm.t_effect[i] =
        (std::isfinite(e) && e >= t_now ? e : t_now + config_.motor_delay_s) + dead_s_[i];
  }
  const int every =
      method_ == Method::predictive ? config_.predictive.send_every : config_.send_every;
  tm.hold_s = sample_interval_s() * every;
  // The axis keeps the command for a hold interval, then decelerates through the lag: the
  // range approach allows for both, plus half an interval for the discrete deceleration and
  // the uncertainty of when the controller executes a command (up to twice the mean delay).
  const double lag = std::max({lag_s_[0], lag_s_[1], lag_s_[2]});
  tm.reaction_s = 1.5 * tm.hold_s + lag + 2.0 * config_.motor_delay_s;
  return tm;
}

bool Stabilizer::in_range(const AxisArray& aim) const {
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisLimits& l = limits(i);
    if (!(aim[i] >= l.min_rad && aim[i] <= l.max_rad)) return false;
  }
  return true;
}

namespace {

bool aim_has_angles(kin::AimStatus s) {
  return s == kin::AimStatus::ok || s == kin::AimStatus::tilt_out_of_range ||
         s == kin::AimStatus::pan_out_of_range;
}

}  // namespace

bool Stabilizer::predictive(const Timing& tm, AxisArray& desired) {
  // The pose predicted at the middle axis's effect time and one hold interval later (TR394 8:
  // predict over the sensory and motor delays): the aim and its rate at the first, the aim at
  // the second.
  const double t_a = tm.t_effect[1];
  const double h = tm.hold_s;
  const double t_b = t_a + h;
  const PoseEstimate e_a = filter_.predict(t_a);
  const AimAndRate a =
      aim_and_rate_at_pose(head_, e_a.position_lab, e_a.lab_from_tool, e_a.velocity_lab,
                           e_a.angular_velocity_lab, target_at(t_a), target_velocity_at(t_a));
  result_.aim_status = a.status;
  if (!aim_has_angles(a.status)) {
    result_.status = Status::target_unreachable;
    return false;
  }
  const PoseEstimate e_b = filter_.predict(t_b);
  const kin::AimResult b = aim_at_pose(head_, e_b.position_lab, e_b.lab_from_tool, target_at(t_b));
  if (!aim_has_angles(b.status)) {
    result_.aim_status = b.status;
    result_.status = Status::target_unreachable;
    return false;
  }
  const AxisArray aim_b = to_array(b.angles);
  if (!in_range(a.aim) || !in_range(aim_b)) {
    result_.status = Status::target_unreachable;
    return false;
  }
  const double k_fb = config_.predictive.feedback_gain_per_s;
  for (std::size_t i = 0; i < 3; ++i) {
    // Over the hold interval the aim is taken as quadratic in time: its rate at the end is
    // 2 (aim_b - aim_a) / h - rate_a, and it changes at (rate_b - rate_a) / h.
    const double rate_b = 2.0 * (aim_b[i] - a.aim[i]) / h - a.rate[i];
    const double rate_change = (rate_b - a.rate[i]) / h;
    // The aim where this axis's command takes effect and a hold interval later (the axes'
    // effect times differ by a command's wire time).
    const double te = tm.t_effect[i];
    const double aim_start = a.aim[i] + (a.rate[i] + 0.5 * rate_change * (te - t_a)) * (te - t_a);
    const double aim_end =
        aim_b[i] + (rate_b + 0.5 * rate_change * (te + h - t_b)) * (te + h - t_b);
    const double mean_rate = (aim_end - aim_start) / h;
    // Feed-forward: the input of a first-order lag whose output follows the aim rate is
    // rate + tau rate'. Feedback: on the angle error where the command takes effect.
    const double feed_forward = mean_rate + lag_s_[i] * rate_change;
    const double error = aim_start - motion_[i].angle_rad;
    desired[i] = feed_forward + k_fb * error;
    result_.method_rate_rad_s[i] = feed_forward;
    result_.aim_rad[i] = aim_start;
    learner_.lag_behind_aim[i].aim(te, aim_start);
  }
  return true;
}

bool Stabilizer::differencing(AxisArray& desired, bool iterate) {
  // TR394 5 eq. 6: v = (phi_(i+j) - phi_i) / dt, for the tilt and both pans.
  const std::size_t span = std::min(config_.window, history_.size() - 1);
  const kin::AimResult a_now = cached_aim(history_.back(0));
  const kin::AimResult a_then = cached_aim(history_.back(span));
  const StampedPose& now = history_.back(0);
  const StampedPose& then = history_.back(span);
  result_.aim_status = a_now.status;
  if (!aim_has_angles(a_now.status) || !aim_has_angles(a_then.status)) {
    if (!aim_has_angles(a_then.status)) result_.aim_status = a_then.status;
    result_.status = Status::target_unreachable;
    return false;
  }
  const AxisArray aim_now = to_array(a_now.angles), aim_then = to_array(a_then.angles);
  if (!in_range(aim_now)) {
    result_.status = Status::target_unreachable;
    return false;
  }
  const double dt = now.t_s - then.t_s;
  AxisArray rate{};
  for (std::size_t i = 0; i < 3; ++i) rate[i] = (aim_now[i] - aim_then[i]) / dt;
  result_.aim_rad = aim_now;
  run_pids(rate, desired, iterate);
  return true;
}

kin::AimResult Stabilizer::cached_aim(StampedPose& pose) const {
  // Each sample's aim is computed once per target (it is differenced `window` times).
  if (pose.aim_generation != target_generation_) {
    const kin::AimResult a = head_.aim(pose.loc, target_at(pose.t_s));
    pose.aim = to_array(a.angles);
    pose.aim_status = static_cast<int>(a.status);
    pose.aim_generation = target_generation_;
  }
  return kin::AimResult{to_head_angles(pose.aim), static_cast<kin::AimStatus>(pose.aim_status)};
}

bool Stabilizer::jacobian(AxisArray& desired, bool iterate) {
  // TR394 6.1: the pose rate over the window, through the Jacobian at the newest pose.
  const PoseRate r = history_.rate(config_.window);
  const StampedPose& now = history_.back(0);
  const kin::Vec3 target = target_at(now.t_s);
  const kin::AimWithJacobian aj = head_.aim_and_jacobian(now.loc, target);
  result_.aim_status = aj.aim.status;
  if (!aim_has_angles(aj.aim.status)) {
    result_.status = Status::target_unreachable;
    return false;
  }
  const AxisArray aim = to_array(aj.aim.angles);
  if (!in_range(aim)) {
    result_.status = Status::target_unreachable;
    return false;
  }
  const AxisArray rate = aim_rate(aj.jacobian, now.position_lab, r.velocity_lab_mm_s,
                                  r.angular_velocity_lab, target, target_velocity_at(now.t_s));
  result_.aim_rad = aim;
  run_pids(rate, desired, iterate);
  return true;
}

void Stabilizer::run_pids(const AxisArray& rate, AxisArray& desired, bool iterate) {
  result_.method_rate_rad_s = rate;
  // The PID iterates where a command is sent (every send_every samples, TR394 6.2's threshold):
  // m_n is what goes to the motors, and dt is the interval between its iterations. Iterating on
  // samples whose outputs are never sent would let the derivative terms of the sent ones stop
  // cancelling, which shows as drift.
  if (!iterate) {
    desired = pid_output_;
    return;
  }
  const double t = history_.back(0).t_s;
  const double dt = pid_has_time_ ? t - pid_t_s_ : 0.0;
  pid_t_s_ = t;
  pid_has_time_ = true;
  if (prime_pids_) prime_pids(rate);
  prime_pids_ = false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (config_.pid_input == PidInput::desired_velocity) {
      desired[i] = pids_[i].update(rate[i], dt);
    } else {
      desired[i] = last_command_[i] + pids_[i].update(rate[i] - last_command_[i], dt);
    }
  }
  pid_output_ = desired;
}

void Stabilizer::reset_pids() {
  for (Pid& p : pids_) p.reset();
  pid_output_ = {};
  pid_has_time_ = false;
}

void Stabilizer::prime_pids(const AxisArray& rate) {
  for (std::size_t i = 0; i < 3; ++i) {
    pids_[i].prime(config_.pid_input == PidInput::desired_velocity ? rate[i]
                                                                   : rate[i] - last_command_[i]);
  }
}

void Stabilizer::finish(const Timing& tm, const AxisArray& desired, double t_now, bool send_now) {
  result_.t_effect_s = tm.t_effect;
  for (std::size_t i = 0; i < 3; ++i) {
    AxisCommand& cmd = result_.axes[i];
    const AxisMotion& motion = motion_[i];
    result_.motor_rad[i] = motion.angle_rad;
    const double since = ever_sent_[i] ? t_now - last_sent_t_[i] : tm.hold_s;
    AxisLimits inner = limits(i);
    inner.min_rad += config_.range_margin_rad;
    inner.max_rad -= config_.range_margin_rad;
    const LimitedVelocity lv = limit_velocity(desired[i], inner, motion, lag_s_[i], tm.reaction_s,
                                              last_command_[i], since);
    // As the wire carries it: degrees per second to three fraction digits, then back, so that
    // the dead-reckoned model integrates exactly what the controller will.
    double dps = round_velocity_dps(kin::rad_to_deg(lv.velocity_rad_s));
    // Capped by the range approach: never round up past the cap.
    if (lv.range_limited && std::fabs(dps) > std::fabs(kin::rad_to_deg(lv.velocity_rad_s)))
      dps = round_velocity_dps(std::trunc(kin::rad_to_deg(lv.velocity_rad_s) * 1000.0) / 1000.0);
    const double max_dps = kin::rad_to_deg(limits(i).max_velocity_rad_s);
    if (std::fabs(dps) > max_dps) dps = std::trunc(std::copysign(max_dps, dps) * 1000.0) / 1000.0;
    cmd.velocity_dps = dps;
    cmd.velocity_rad_s = kin::deg_to_rad(dps);
    cmd.limited = lv.limited;
    cmd.send = send_now && (!ever_sent_[i] || cmd.velocity_rad_s != last_command_[i]);
    if (!cmd.send) continue;
    models_[i].command(tm.t_effect[i], cmd.velocity_rad_s);
    last_command_[i] = cmd.velocity_rad_s;
    last_sent_t_[i] = t_now;
    ever_sent_[i] = true;
  }
}

const StepResult& Stabilizer::step(const PoseSample& sample, double t_now,
                                   const MotorLineTiming& line) {
  for (AxisCommand& a : result_.axes) a = AxisCommand{};
  result_.desired_rad_s = result_.method_rate_rad_s = result_.pid_rad_s = {};
  if (!config_error_.ok()) {
    result_.status = Status::invalid_config;
    return result_;
  }
  const double t_pose = sample.t_s - sample.age_s;
  const bool finite = std::isfinite(sample.t_s) && std::isfinite(sample.age_s) &&
                      sample.age_s >= 0 && sample.loc.all_finite() && std::isfinite(t_now);
  if (!finite || (!history_.empty() && !(t_pose > history_.back().t_s))) {
    result_.status = Status::bad_sample;
    return result_;
  }
  if (!history_.empty() && t_pose - history_.back().t_s > config_.restart_gap_s) {
    history_.clear();
    filter_.reset();
  }
  history_.push(t_pose, sample.loc);
  const StampedPose& newest = history_.back();
  filter_.update(t_pose, newest.position_lab, newest.lab_from_tool);
  ++samples_;
  last_stamp_s_ = sample.t_s;

  bool switched = false;
  if (pending_method_) {
    switched = *pending_method_ != method_;
    method_ = *pending_method_;
    pending_method_.reset();
    if (switched) method_samples_ = 0;
  }
  result_.method = method_;
  ++method_samples_;
  // Entering a PID method: its PIDs start from the steady state of their present input, so
  // that no stale error or derivative kick reaches the command (bumpless transfer).
  if (switched) prime_pids_ = method_ != Method::predictive;
  const int every =
      method_ == Method::predictive ? config_.predictive.send_every : config_.send_every;
  const bool send_sample = (method_samples_ - 1) % static_cast<std::uint64_t>(every) == 0;

  const Timing tm = timing(t_now, line);
  for (std::size_t i = 0; i < 3; ++i) motion_[i] = models_[i].motion_at(tm.t_effect[i]);
  AxisArray desired{};
  result_.status = Status::ok;
  bool active = false;
  if (!models_[0].known() || !models_[1].known() || !models_[2].known()) {
    result_.status = Status::motors_unknown;
    return result_;  // nothing is sent before every angle is known
  }
  if (!has_target_) {
    result_.status = Status::no_target;
  } else if (holding_) {
    result_.status = Status::holding;
  } else if (history_.size() < 2) {
    result_.status = Status::warming_up;
  } else {
    switch (method_) {
      case Method::predictive: active = predictive(tm, desired); break;
      case Method::differencing: active = differencing(desired, send_sample); break;
      case Method::jacobian: active = jacobian(desired, send_sample); break;
    }
  }
  if (active) {
    bool finite_out = true;
    for (double d : desired) finite_out = finite_out && std::isfinite(d);
    if (!finite_out) {
      result_.status = Status::non_finite;
      active = false;
    }
  }
  if (!active) {
    desired = {};
    result_.method_rate_rad_s = {};
    // Stopped: a PID method starts afresh when it resumes (TR394 5, from n = 0).
    reset_pids();
  }
  // A reconfigure() is transferred like a switch at the step after it (an inactive step sends
  // zeros: nothing to transfer).
  const bool retuned = std::exchange(retuned_, false);
  if (active && (switched || retuned)) {
    // Bumpless transfer: keep the last command now, converge to the new method's.
    for (std::size_t i = 0; i < 3; ++i) bump_offset_[i] = last_command_[i] - desired[i];
    bump_t_s_ = t_now;
  }
  result_.pid_rad_s = desired;  // before the bumpless blend
  if (active && config_.bumpless_tau_s > 0) {
    const double w = std::exp(-(t_now - bump_t_s_) / config_.bumpless_tau_s);
    for (std::size_t i = 0; i < 3; ++i) desired[i] += bump_offset_[i] * w;
  }
  result_.desired_rad_s = desired;
  finish(tm, desired, t_now, send_sample || !active);
  return result_;
}

const StepResult& Stabilizer::tick(double t_now, const MotorLineTiming& line) {
  for (AxisCommand& a : result_.axes) a = AxisCommand{};
  if (!config_error_.ok() || samples_ == 0 || !std::isfinite(t_now)) return result_;
  if (t_now - last_stamp_s_ < config_.stale_after_s) return result_;
  if (!models_[0].known() || !models_[1].known() || !models_[2].known()) return result_;
  result_.status = Status::no_data;
  result_.desired_rad_s = result_.method_rate_rad_s = result_.pid_rad_s = {};
  reset_pids();
  const Timing tm = timing(t_now, line);
  for (std::size_t i = 0; i < 3; ++i) motion_[i] = models_[i].motion_at(tm.t_effect[i]);
  finish(tm, AxisArray{}, t_now, true);
  return result_;
}

}  // namespace gazed::control
