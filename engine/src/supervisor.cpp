#include "gazed/engine/supervisor.hpp"

#include "gazed/engine/config_binding.hpp"
#include "gazed/engine/motor_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::engine {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// PROTOCOLS.md: `A` slews at 30 °/s.
constexpr double kSlewDps = 30.0;
/// A slew is done when every read-back is this close to its target (P reports to 0.001°).
constexpr double kAimToleranceDeg = 0.01;
/// At the start, a head whose read-back angles are this close to the aim on every axis is not
/// slewed: stabilizing begins at once from the angles read back, and the stabilizer's angle
/// feedback takes the rest. A slew would stand the head still while the arm moves on, for the
/// slew and the read-backs that confirm it (0.3 s, 0.16 deg on TR394's circle).
constexpr double kOnTargetDeg = 0.5;
/// A new target whose aim is this close to the present angles on every axis is followed by the
/// stabilizer instead of slewed to (a moving target's next leg, a small correction).
constexpr double kFollowDeg = 2.0;
/// At the start, how long the first sample waits for the first read-back of every axis before
/// the head is aimed without them.
constexpr double kStartReadBackWaitS = 0.5;
/// How long S may take to be answered at shutdown or after a fault before we go on.
constexpr double kStopTimeoutS = 0.5;

}  // namespace

const char* to_string(Phase p) {
  switch (p) {
    case Phase::starting: return "starting";
    case Phase::aiming: return "aiming";
    case Phase::stabilizing: return "stabilizing";
    case Phase::holding: return "holding";
    case Phase::no_data: return "no-data";
    case Phase::unreachable: return "unreachable";
    case Phase::motor_fault: return "motor-fault";
    case Phase::stopping: return "stopping";
    case Phase::stopped: return "stopped";
    case Phase::failed: return "failed";
  }
  return "unknown";
}

std::string port_name(const drivers::MotorLinks& links, Port port) {
  if (port == kValPort) return "val";
  if (links.topology() == drivers::MotorTopology::shared_line) return "motor";
  return std::string("motor.") + drivers::axis_letter(kin::kAxes[port - 1]);
}

Supervisor::Supervisor(const Parts& parts, const std::array<double, 3>& calibration_offsets_deg)
    : parts_(parts),
      phase_reason_("waiting for VAL samples and the motor controller"),
      offsets_deg_(calibration_offsets_deg) {}

void Supervisor::fail_at_start(std::string why) {
  fatal_error_ = std::move(why);
  phase_ = Phase::failed;
}

void Supervisor::enter(Phase p, const std::string& reason) {
  if (phase_ == p && phase_reason_ == reason) return;
  const auto level = (p == Phase::no_data || p == Phase::unreachable || p == Phase::motor_fault ||
                      p == Phase::failed)
                         ? LogEvent::Level::warn
                         : LogEvent::Level::info;
  parts_.log.log(level, std::string("state ") + to_string(phase_) + " -> " + to_string(p) +
                            (reason.empty() ? "" : ": " + reason));
  if (p != Phase::holding) jog_goal_deg_ = {};
  phase_ = p;
  phase_reason_ = reason;
}

bool Supervisor::motors_up() const {
  for (std::size_t i = 0; i < parts_.links.line_count(); ++i)
    if (!line_up_[i + 1]) return false;
  return true;
}

// --- Lines -----------------------------------------------------------------------------------

void Supervisor::on_line_up(Port port, double t_s) {
  (void)t_s;
  if (port >= kMaxPorts) return;
  line_up_[port] = true;
  if (port == kValPort) {
    parts_.log.info("VAL line open");
    return;
  }
  // A fresh link: nothing is in flight on a reopened line. S first (clears any fault), then
  // the first sample aims the head.
  drivers::MotorLinks fresh(parts_.links.topology(), motor_link_config(parts_.config));
  parts_.links.line(port - 1) = fresh.line(port - 1);
  parts_.links.line(port - 1).stop();
  parts_.log.info(port_name(parts_.links, port) + " line open");
  if (phase_ == Phase::motor_fault) resume_after_stop_ = true;
}

void Supervisor::on_line_down(Port port, double t_s, const std::string& why) {
  if (port >= kMaxPorts) return;
  line_up_[port] = false;
  const std::string name = port_name(parts_.links, port);
  if (phase_ == Phase::stopping) {
    if (port != kValPort) enter(Phase::stopped, name + " line lost while stopping");
    return;
  }
  if (port == kValPort) {
    parts_.log.error("VAL line lost (" + why + "): motors stopped until it returns");
    stop_motors(t_s);
    if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable)
      enter(Phase::no_data, "VAL line lost");
    return;
  }
  parts_.log.error(name + " line lost (" + why + "): re-aiming when it returns");
  if (motors_up() || parts_.links.line_count() > 1) stop_motors(t_s);
  parts_.stabilizer.on_motors_stopped(t_s);
  if (phase_ != Phase::starting && phase_ != Phase::failed) {
    resume_after_stop_ = true;
    enter(Phase::motor_fault, name + " line lost");
  }
}

// --- Samples ---------------------------------------------------------------------------------

bool Supervisor::on_sample(double t_now_s) {
  last_valid_s_ = t_now_s;
  switch (phase_) {
    case Phase::starting: {
      if (!(motors_up() && parts_.links.line(0).state() == drivers::MotorLinkState::ok))
        return false;
      if (first_sample_s_ < 0) first_sample_s_ = t_now_s;
      bool angles_known = parts_.config.motors.readback_hz > 0;
      for (double t : readback_s_) angles_known &= t >= 0;
      if (angles_known || parts_.config.motors.readback_hz <= 0 ||
          t_now_s - first_sample_s_ >= kStartReadBackWaitS)
        begin_aim(t_now_s, true);
      return false;
    }
    case Phase::no_data: enter(Phase::stabilizing, "VAL samples again"); return true;
    case Phase::unreachable:
    case Phase::stabilizing:
    case Phase::holding: return true;
    default: return false;  // aiming, motor fault, stopping: the sample only updates the pose
  }
}

void Supervisor::after_step(const control::StepResult& r, double t_now_s) {
  (void)t_now_s;
  if (r.status == control::Status::target_unreachable && phase_ == Phase::stabilizing)
    enter(Phase::unreachable, std::string("target: ") + kin::to_string(r.aim_status));
  else if (r.status == control::Status::ok && phase_ == Phase::unreachable)
    enter(Phase::stabilizing, "target reachable again");
  else if (r.status == control::Status::non_finite)
    parts_.log.error("stabilizer computed a non-finite value: head held");
}

// --- Motors ----------------------------------------------------------------------------------

void Supervisor::on_motor_report(const drivers::MotorLinkReport& r) {
  using K = drivers::MotorLinkReport::Kind;
  switch (r.kind) {
    case K::angle: {
      const std::size_t i = kin::axis_index(r.reply.axis);
      readback_deg_[i] = r.reply.value;
      // The angle is the one when the controller ran P (the link dates it, behind whatever
      // reply it queued after: drivers/controller_timing.hpp).
      const double measured_s = r.executed_s;
      readback_s_[i] = measured_s;
      if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable || phase_ == Phase::no_data)
        parts_.stabilizer.observe_motor_angle(
            r.reply.axis, kin::deg_to_rad(r.reply.value - offsets_deg_[i]), measured_s);
      break;
    }
    case K::range_error:
      parts_.log.warn(std::string("motor controller refused a command as out of range (E2): ") +
                      drivers::axis_letter(r.command.axis) + " " + std::to_string(r.command.value));
      break;
    case K::syntax_error:
      parts_.log.warn("motor controller did not understand a command (E1): line noise?");
      break;
    case K::fault: break;  // check_links() acts on the link's state
    case K::recovered: parts_.log.info("motor controller answers again"); break;
    case K::state: break;
    case K::executed:
      // K to a velocity: the controller ran it at executed_s. The axis model is timed by
      // the controller's answers instead of the host's expectation.
      if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable || phase_ == Phase::no_data)
        parts_.stabilizer.on_command_executed(r.command.axis, kin::deg_to_rad(r.command.value),
                                              r.executed_s);
      break;
  }
}

void Supervisor::after_motor_bytes(double t_s) {
  check_links(t_s);
  if (phase_ == Phase::aiming) check_aim_done(t_s);
}

void Supervisor::stop_motors(double t_s) {
  // S on every motor line that is up: with a line per axis, a lost line's axis cannot be told,
  // but the others stop (the gaze is binocular: a frozen axis with the others moving is worse
  // than a stop; issue 13). The lost line gets its S when it returns (on_line_up).
  for (std::size_t i = 0; i < parts_.links.line_count(); ++i)
    if (line_up_[i + 1]) parts_.links.line(i).stop();
  jog_goal_deg_ = {};
  parts_.stabilizer.on_motors_stopped(t_s);
  commanded_dps_ = {};
}

void Supervisor::stop_for_fault(double t_s, double deadline_s) {
  parts_.links.stop();
  parts_.stabilizer.on_motors_stopped(t_s);
  commanded_dps_ = {};
  stop_deadline_s_ = deadline_s;
  resume_after_stop_ = true;
}

void Supervisor::check_links(double t_s) {
  bool any_fault = false, any_stopping = false, any_silent = false;
  for (std::size_t i = 0; i < parts_.links.line_count(); ++i) {
    const auto s = parts_.links.line(i).state();
    any_fault |= s == drivers::MotorLinkState::fault;
    any_stopping |= s == drivers::MotorLinkState::stopping;
    any_silent |= s == drivers::MotorLinkState::unresponsive;
  }
  if (any_silent && phase_ != Phase::stopping && phase_ != Phase::stopped &&
      phase_ != Phase::motor_fault && phase_ != Phase::failed) {
    // A controller that stopped answering may still be moving the axes at their last
    // velocities: S goes out as soon as it answers the link's probes, then the head is
    // re-aimed.
    parts_.log.error("motor controller not answering: S when it answers again, then re-aiming");
    stop_for_fault(t_s, kInf);
    enter(Phase::motor_fault, "controller not answering");
    return;
  }
  if (any_fault && phase_ != Phase::stopping && phase_ != Phase::stopped) {
    ++motor_faults_;
    parts_.log.error("motor controller in FAULT: sending S, then re-aiming");
    stop_for_fault(t_s, t_s + kStopTimeoutS);
    enter(Phase::motor_fault, "controller FAULT");
    return;
  }
  if (phase_ == Phase::stopping && !any_stopping) {
    enter(Phase::stopped, "motors stopped");
    return;
  }
  if (phase_ == Phase::motor_fault && resume_after_stop_ && !any_stopping && !any_silent &&
      motors_up() && parts_.gate.last()) {
    resume_after_stop_ = false;
    begin_aim(t_s, false);
  }
}

// --- Aiming ----------------------------------------------------------------------------------

void Supervisor::begin_aim(double t_s, bool at_start) {
  if (!parts_.gate.last()) return;
  const kin::Vec3 target = parts_.stabilizer.target_at(t_s);
  const kin::AimResult aim = parts_.head.aim(parts_.gate.last()->loc, target);
  if (!aim.ok()) {
    const std::string why = std::string("the head cannot aim at the target (") +
                            std::to_string(target.x()) + ", " + std::to_string(target.y()) + ", " +
                            std::to_string(target.z()) +
                            ") mm from here: " + kin::to_string(aim.status);
    if (at_start) fatal_error_ = why;
    stop_motors(t_s);
    enter(at_start ? Phase::failed : Phase::unreachable, why);
    return;
  }
  const std::array<double, 3> kin_deg{kin::rad_to_deg(aim.angles.tilt),
                                      kin::rad_to_deg(aim.angles.pan_left),
                                      kin::rad_to_deg(aim.angles.pan_right)};
  const auto present = present_motor_deg(t_s);
  if (at_start) {
    bool on_target = true;
    for (std::size_t i = 0; i < 3; ++i)
      on_target &= readback_s_[i] >= 0 &&
                   std::abs(kin_deg[i] + offsets_deg_[i] - present[i]) <= kOnTargetDeg;
    if (on_target) {
      parts_.stabilizer.set_motor_angles(
          kin::HeadAngles{kin::deg_to_rad(present[0] - offsets_deg_[0]),
                          kin::deg_to_rad(present[1] - offsets_deg_[1]),
                          kin::deg_to_rad(present[2] - offsets_deg_[2])},
          t_s);
      parts_.stabilizer.resume();
      ++aims_;
      ready_ = true;
      commanded_dps_ = {};
      enter(Phase::stabilizing, "on target (within " + std::to_string(kOnTargetDeg).substr(0, 3) +
                                    " deg of the aim: no slew)");
      return;
    }
  }
  double longest = 0;
  for (kin::Axis a : kin::kAxes) {
    const std::size_t i = kin::axis_index(a);
    aim_deg_[i] = kin_deg[i] + offsets_deg_[i];
    parts_.links.slew_to(a, aim_deg_[i]);
    longest =
        std::max(longest, std::isfinite(present[i]) ? std::abs(aim_deg_[i] - present[i]) : 120.0);
  }
  ++aims_;
  aim_started_s_ = t_s;
  aim_deadline_s_ = t_s + longest / kSlewDps + 1.0;
  commanded_dps_ = {};
  enter(Phase::aiming, "slewing onto the target");
}

void Supervisor::check_aim_done(double t_s) {
  bool done = true;
  if (parts_.config.motors.readback_hz > 0) {
    for (std::size_t i = 0; i < 3; ++i)
      done &= readback_s_[i] > aim_started_s_ &&
              std::abs(readback_deg_[i] - aim_deg_[i]) <= kAimToleranceDeg;
  } else {
    done = false;  // dead reckoning: the deadline says when the slew is over
  }
  if (!done && t_s < aim_deadline_s_) return;
  if (!done && parts_.config.motors.readback_hz > 0)
    parts_.log.warn(
        "slew not confirmed by read-back in time: stabilizing from the commanded angles");
  kin::HeadAngles angles{kin::deg_to_rad(aim_deg_[0] - offsets_deg_[0]),
                         kin::deg_to_rad(aim_deg_[1] - offsets_deg_[1]),
                         kin::deg_to_rad(aim_deg_[2] - offsets_deg_[2])};
  parts_.stabilizer.set_motor_angles(angles, t_s);
  parts_.stabilizer.resume();
  ready_ = true;
  enter(Phase::stabilizing, "on target");
}

// --- Time ------------------------------------------------------------------------------------

bool Supervisor::on_tick(double t_s) {
  // Watchdog: no valid sample for stream_timeout_ms stops the motors (S: 2 bytes, executed
  // within 5 ms, quicker than three V 0 commands).
  const int timeout_ms = parts_.config.watchdog.stream_timeout_ms;
  if ((phase_ == Phase::stabilizing || phase_ == Phase::unreachable) && parts_.gate.last() &&
      t_s - last_valid_s_ >= timeout_ms / 1000.0) {
    stop_motors(t_s);
    enter(Phase::no_data, "no valid VAL sample for " + std::to_string(timeout_ms) + " ms");
  }
  if (phase_ == Phase::aiming) check_aim_done(t_s);
  if (phase_ == Phase::stopping && t_s >= stop_deadline_s_) {
    enter(Phase::stopped, "S not answered in time");
    return false;
  }
  check_links(t_s);
  return true;
}

bool Supervisor::request_shutdown(double t_s) {
  if (finished() || phase_ == Phase::stopping) return false;
  if (!motors_up()) {
    enter(Phase::stopped, "shutdown (motor line down: nothing to stop)");
    return false;
  }
  parts_.links.stop();
  parts_.stabilizer.on_motors_stopped(t_s);
  commanded_dps_ = {};
  stop_deadline_s_ = t_s + kStopTimeoutS;
  enter(Phase::stopping, "shutdown requested");
  return true;
}

double Supervisor::next_deadline_s() const {
  double d = kInf;
  if ((phase_ == Phase::stabilizing || phase_ == Phase::unreachable) && parts_.gate.last())
    d = std::min(d, last_valid_s_ + parts_.config.watchdog.stream_timeout_ms / 1000.0);
  if (phase_ == Phase::aiming) d = std::min(d, aim_deadline_s_);
  if (phase_ == Phase::stopping || phase_ == Phase::motor_fault) d = std::min(d, stop_deadline_s_);
  return d;
}

// --- The operator's requests -----------------------------------------------------------------

void Supervisor::hold(double t_s) {
  parts_.stabilizer.hold();
  stop_motors(t_s);
  // Also while aiming: the S above ended the slew, which must not be taken as done.
  if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable || phase_ == Phase::no_data ||
      phase_ == Phase::aiming)
    enter(Phase::holding, "hold requested");
}

bool Supervisor::resume(double t_s) {
  if (phase_ != Phase::holding) return false;
  parts_.stabilizer.resume();
  begin_aim(t_s, false);
  return true;
}

void Supervisor::retarget(double t_s, bool releases_hold) {
  if (phase_ == Phase::stabilizing && parts_.gate.last()) {
    // A new target the stabilizer can follow from here (every axis within kFollowDeg of its
    // aim) is followed, not slewed to: a slew stands the head still while the arm moves on.
    const kin::AimResult aim =
        parts_.head.aim(parts_.gate.last()->loc, parts_.stabilizer.target_at(t_s));
    if (aim.ok()) {
      const auto present = present_motor_deg(t_s);
      const std::array<double, 3> kin_deg{kin::rad_to_deg(aim.angles.tilt),
                                          kin::rad_to_deg(aim.angles.pan_left),
                                          kin::rad_to_deg(aim.angles.pan_right)};
      bool near = true;
      for (std::size_t i = 0; i < 3; ++i)
        near &= std::abs(kin_deg[i] + offsets_deg_[i] - present[i]) <= kFollowDeg;
      if (near) return;
    }
  }
  if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable ||
      (releases_hold && phase_ == Phase::holding))
    begin_aim(t_s, false);
}

void Supervisor::hold_for_slews(double t_s, const std::string& why) {
  if (phase_ == Phase::holding) return;  // no S: it would stop a slew still under way
  parts_.stabilizer.hold();
  stop_motors(t_s);
  enter(Phase::holding, why);
}

Slew Supervisor::slew_axis(kin::Axis axis, double requested_deg) {
  Slew s{axis, requested_deg, 0, false};
  s.to_deg = parts_.links.slew_destination_deg(axis, requested_deg, &s.clamped);
  parts_.links.slew_to(axis, s.to_deg);
  jog_goal_deg_[kin::axis_index(axis)] = s.to_deg;
  return s;
}

std::optional<Slew> Supervisor::jog(kin::Axis axis, double deg, bool absolute, double t_s) {
  const std::size_t i = kin::axis_index(axis);
  double from = 0;
  if (!absolute) {
    const bool going = phase_ == Phase::holding && jog_goal_deg_[i];
    from = going ? *jog_goal_deg_[i] : present_motor_deg(t_s)[i];
    if (!std::isfinite(from)) return std::nullopt;
  }
  hold_for_slews(t_s, "calibrating (jog)");
  return slew_axis(axis, from + deg);
}

std::vector<Slew> Supervisor::parallel(double t_s) {
  hold_for_slews(t_s, "calibrating (parallel: pans parallel, tilt level)");
  std::vector<Slew> out;
  for (kin::Axis a : kin::kAxes) out.push_back(slew_axis(a, offsets_deg_[kin::axis_index(a)]));
  return out;
}

std::optional<std::array<double, 3>> Supervisor::zero_offsets(double t_s) const {
  const auto present = present_motor_deg(t_s);
  for (double a : present)
    if (!std::isfinite(a)) return std::nullopt;
  return present;
}

void Supervisor::set_calibration(const std::array<double, 3>& offsets_deg) {
  offsets_deg_ = offsets_deg;
  parts_.log.info("calibration: present angles are now straight ahead and parallel");
}

std::array<double, 3> Supervisor::present_motor_deg(double t_s) const {
  std::array<double, 3> out{};
  for (kin::Axis a : kin::kAxes) {
    const std::size_t i = kin::axis_index(a);
    const auto& model = parts_.stabilizer.axis_model(a);
    if (readback_s_[i] >= 0 && (!model.known() || readback_s_[i] >= model.last_knot_s()))
      out[i] = readback_deg_[i];
    else if (model.known())
      out[i] = kin::rad_to_deg(model.angle_at(t_s)) + offsets_deg_[i];
    else
      out[i] = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

}  // namespace gazed::engine
