#include "gazed/engine/engine.hpp"

#include "gazed/engine/config_binding.hpp"

#include "gazed/config/reload.hpp"
#include "gazed/control/so3.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::engine {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// PROTOCOLS.md: `A` slews at 30 °/s.
constexpr double kSlewDps = 30.0;
/// A slew is done when every read-back is this close to its target (P reports
/// to 0.001°).
constexpr double kAimToleranceDeg = 0.01;
/// How long S may take to be answered at shutdown or after a fault before we go
/// on.
constexpr double kStopTimeoutS = 0.5;

using control::Axis;

drivers::Axis motor_axis(std::size_t i) { return drivers::kAxes[i]; }
Axis control_axis(std::size_t i) { return static_cast<Axis>(i); }

const char* const kAxisNames[3] = {"tilt", "pan_left", "pan_right"};

nlohmann::json axes_json(const std::array<double, 3>& v) {
  return {{"tilt", v[0]}, {"pan_left", v[1]}, {"pan_right", v[2]}};
}

double rad_to_deg(double r) { return kin::rad_to_deg(r); }

kin::Vec3 position_of(const kin::Loc& l) { return {l.x, l.y, l.z}; }
kin::Mat3 rotation_of(const kin::Loc& l) { return kin::lab_from_tool_rotation(l.o, l.a, l.t); }
/// The angle of the rotation from `from` to `to` (not the O, A, T differences,
/// which are meaningless at A = -90°, ERRATA 3), deg.
double turn_deg(const kin::Mat3& from, const kin::Mat3& to) {
  return kin::rad_to_deg(control::so3_log(from.transpose() * to).norm());
}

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

bool implausible_motion(const kin::Loc& a, double t_a, const kin::Loc& b, double t_b) {
  const double dt = std::abs(t_b - t_a);
  const double moved_mm = (position_of(b) - position_of(a)).norm();
  const double turned_deg = turn_deg(rotation_of(a), rotation_of(b));
  return moved_mm > kMaxArmSpeedMmS * dt + kGateSlackMm ||
         turned_deg > kMaxArmRateDegS * dt + kGateSlackDeg;
}

bool implausible_acceleration(const kin::Loc& a0, double t0, const kin::Loc& a1, double t1,
                              const kin::Loc& b, double t2) {
  const double dt1 = t1 - t0, dt2 = t2 - t1;
  if (!(dt1 > 0) || !(dt2 >= 0)) return false;
  const double r = dt2 / dt1;
  const double allowed = dt2 * (dt1 + dt2) / 2.0;  // the residual per unit of acceleration
  const double spread = 2.0 + 2.0 * r;  // how the three samples' errors add up in the residual
  // O, A, T each off by up to 0.05 deg turn the frame by up to 0.05 sqrt(3)
  // deg; X, Y, Z each off by 0.05 mm move it by up to 0.05 sqrt(3) mm.
  const double rounding = 0.05 * std::sqrt(3.0);
  const kin::Vec3 p0 = position_of(a0), p1 = position_of(a1);
  const kin::Vec3 predicted = p1 + (p1 - p0) * r;
  const double speed_mm_s = (p1 - p0).norm() / dt1;
  const double slack_mm = kAccelSlackMm + (rounding + speed_mm_s * kStampJitterS) * spread;
  if ((position_of(b) - predicted).norm() > kMaxArmAccelMmS2 * allowed + slack_mm) return true;
  // Orientation: the last turn (in the TOOL frame), continued for r of its
  // length.
  const kin::Mat3 r0 = rotation_of(a0), r1 = rotation_of(a1);
  const kin::Vec3 turn = control::so3_log(r0.transpose() * r1);
  const kin::Mat3 predicted_r = r1 * control::so3_exp(turn * r);
  const double rate_deg_s = kin::rad_to_deg(turn.norm()) / dt1;
  const double slack_deg = kAccelSlackDeg + (rounding + rate_deg_s * kStampJitterS) * spread;
  return turn_deg(predicted_r, rotation_of(b)) > kMaxArmAngularAccelDegS2 * allowed + slack_deg;
}

Engine::Engine(const EngineSetup& setup, double t_s)
    : config_(setup.config),
      geometry_(setup.geometry),
      head_(setup.geometry, setup.config.head.tool()),
      puma_(setup.config.arm.puma()),
      stabilizer_(head_, stabilizer_config(setup.config)),
      links_(setup.config.motors.per_axis() ? drivers::MotorTopology::line_per_axis
                                            : drivers::MotorTopology::shared_line,
             motor_link_config(setup.config)),
      offsets_deg_(setup.calibration_offsets_deg) {
  set_target(config_.stabilization, t_s);
  if (config_.val.protocol == config::Protocol::robotalk) {
    robotalk_.emplace();
  } else {
    drivers::ProbocomPollerConfig pc;
    pc.rate_hz = config_.val.poll_hz;
    pc.reply_timeout_s = config_.val.reply_timeout_ms / 1000.0;
    poller_.emplace(pc);
  }
  if (const auto& e = stabilizer_.config_error(); !e.ok()) {
    fatal_error_ = std::string("stabilizer configuration: ") + e.field + ": " + e.problem;
    phase_ = Phase::failed;
  }
  phase_reason_ = "waiting for VAL samples and the motor controller";
}

void Engine::set_target(const config::StabilizationConfig& st, double t_s) {
  target_lab_ = kin::Vec3(st.target_lab_mm[0], st.target_lab_mm[1], st.target_lab_mm[2]);
  target_velocity_ = kin::Vec3(st.target_velocity_lab_mm_s[0], st.target_velocity_lab_mm_s[1],
                               st.target_velocity_lab_mm_s[2]);
  target_t_s_ = t_s;
  stabilizer_.set_target(target_lab_, target_velocity_, t_s);
}

std::string Engine::port_name(Port port) const {
  if (port == kValPort) return "val";
  if (links_.topology() == drivers::MotorTopology::shared_line) return "motor";
  return std::string("motor-") + drivers::axis_letter(motor_axis(port - 1));
}

void Engine::log(LogEvent::Level level, std::string message) {
  if (level == LogEvent::Level::error || level == LogEvent::Level::warn) last_error_ = message;
  events_.push_back(LogEvent{level, std::move(message)});
}

void Engine::enter(Phase p, const std::string& reason, double t_s) {
  (void)t_s;
  if (phase_ == p && phase_reason_ == reason) return;
  const auto level = (p == Phase::no_data || p == Phase::unreachable || p == Phase::motor_fault ||
                      p == Phase::failed)
                         ? LogEvent::Level::warn
                         : LogEvent::Level::info;
  log(level, std::string("state ") + to_string(phase_) + " -> " + to_string(p) +
                 (reason.empty() ? "" : ": " + reason));
  phase_ = p;
  phase_reason_ = reason;
}

bool Engine::motors_up() const {
  for (std::size_t i = 0; i < links_.line_count(); ++i)
    if (!line_up_[i + 1]) return false;
  return true;
}

double Engine::command_wire_s() const {
  // "VL -5.730\r": 10 bytes (PROTOCOLS.md).
  return 10.0 * config_.motors.bits_per_byte() / config_.motors.baud;
}

drivers::MotorLink Engine::make_link(std::size_t line) const {
  drivers::MotorLinks fresh(links_.topology(), motor_link_config(config_));
  return fresh.line(line);
}

std::optional<kin::Loc> Engine::to_loc(const drivers::ValSample& raw) const {
  kin::Loc loc;
  if (raw.kind == drivers::ValSample::Kind::compound) {
    loc = kin::Loc::from_val(raw.values);
  } else {
    // Precision point: joint angles through the arm's forward kinematics
    // (TR259 13.3 datum).
    std::array<double, 6> q{};
    for (std::size_t i = 0; i < 6; ++i) q[i] = kin::deg_to_rad(raw.values[i]);
    loc = puma_.loc_from_joints(q, config_.head.tool());
  }
  if (!loc.all_finite()) return std::nullopt;
  return loc;
}

// --- Inputs
// ----------------------------------------------------------------------------------

void Engine::on_val_bytes(double t_s, std::string_view bytes) {
  if (finished()) return;
  const double bit_s = config_.val.bits_per_byte() / static_cast<double>(config_.val.baud);
  if (robotalk_) {
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      const auto s = robotalk_->push(bytes[i]);
      if (!s) continue;
      // The host stamps the frame at its LF; VAL took the pose about one
      // frame's wire time earlier (the frame as VAL prints it, one decimal).
      const auto line = drivers::encode_robotalk(*s, 1);
      const double age = line ? static_cast<double>(line->size()) * bit_s : 0.0;
      // A read that returns more than one frame (the loop was late: a loaded
      // machine) stamps each LF by the bytes behind it at the line's rate, not
      // all at the read's time: two samples with one stamp looked like an
      // impossible jump to the plausibility gate and the filter (found by the
      // e2e tests). Never earlier than the previous sample.
      double t_lf = t_s - static_cast<double>(bytes.size() - 1 - i) * bit_s;
      if (last_sample_) t_lf = std::max(t_lf, last_sample_->t_s);
      handle_sample(*s, t_lf, age, t_s);
    }
  } else if (poller_) {
    poller_->on_bytes(bytes, t_s, [&](const drivers::ProbocomSample& s) {
      // PROTOCOLS.md: stamped at the reply's arrival minus half the round trip.
      handle_sample(s.sample, s.t_s, 0.0, t_s);
    });
  }
  pump(t_s);
}

void Engine::handle_sample(const drivers::ValSample& raw, double t_stamp_s, double age_s,
                           double t_now_s) {
  const auto loc = to_loc(raw);
  if (!loc) {
    ++samples_ignored_;
    log(LogEvent::Level::warn, "VAL sample gives a non-finite location: ignored");
    return;
  }
  // The plausibility gates (docs/daemon.md "Line noise"): speed against the
  // last accepted sample, acceleration against the two last; the
  // kImplausibleRun-th refusal in a row is taken (the arm really is there) and
  // restarts the acceleration gate's history.
  const double gap_s = config_.stabilization.restart_gap_ms / 1000.0;
  const bool recent = last_sample_ && t_stamp_s - last_sample_->t_s < gap_s;
  if (!recent) previous_sample_.reset();
  if (recent) {
    const bool too_fast = implausible_motion(last_sample_->loc, last_sample_->t_s, *loc, t_stamp_s);
    const bool too_sudden =
        !too_fast && previous_sample_ &&
        implausible_acceleration(previous_sample_->loc, previous_sample_->t_s, last_sample_->loc,
                                 last_sample_->t_s, *loc, t_stamp_s);
    if (too_fast || too_sudden) {
      if (++consecutive_implausible_ < kImplausibleRun) {
        ++(too_fast ? implausible_ : implausible_acceleration_);
        return;
      }
      previous_sample_.reset();
      last_sample_.reset();
    }
  }
  consecutive_implausible_ = 0;
  ++samples_;
  previous_sample_ = last_sample_;
  last_sample_ = LastSample{t_stamp_s, *loc, raw};
  last_valid_s_ = t_now_s;
  const control::PoseSample sample{t_stamp_s, age_s, *loc};

  switch (phase_) {
    case Phase::starting:
      if (motors_up() && links_.line(0).state() == drivers::MotorLinkState::ok)
        begin_aim(t_now_s, true);
      return;
    case Phase::no_data: enter(Phase::stabilizing, "VAL samples again", t_now_s); break;
    case Phase::unreachable:
    case Phase::stabilizing:
    case Phase::holding: break;
    default:
      return;  // aiming, motor fault, stopping: the sample only updates the last
               // pose
  }
  step_stabilizer(sample, t_now_s);
}

void Engine::step_stabilizer(const control::PoseSample& sample, double t_now_s) {
  double backlog = 0;
  for (std::size_t i = 0; i < links_.line_count(); ++i)
    backlog = std::max(backlog, links_.line(i).unanswered() * command_wire_s());
  const control::StepResult& r = stabilizer_.step(sample, t_now_s, backlog);
  if (r.status == control::Status::target_unreachable && phase_ == Phase::stabilizing)
    enter(Phase::unreachable, std::string("target: ") + kin::to_string(r.aim_status), t_now_s);
  else if (r.status == control::Status::ok && phase_ == Phase::unreachable)
    enter(Phase::stabilizing, "target reachable again", t_now_s);
  else if (r.status == control::Status::non_finite)
    log(LogEvent::Level::error, "stabilizer computed a non-finite value: head held");
  apply(r, sample.t_s);
}

void Engine::apply(const control::StepResult& r, double t_sample_s) {
  bool sent = false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!r.axes[i].send) continue;
    const double dps = r.axes[i].velocity_dps;
    if (!std::isfinite(dps)) continue;  // the stabilizer never gives one; the link refuses it too
    links_.set_velocity(motor_axis(i), dps);
    commanded_dps_[i] = dps;
    sent = true;
  }
  if (sent)
    for (std::size_t line = 0; line < links_.line_count(); ++line)
      if (!latency_pending_s_[line + 1]) latency_pending_s_[line + 1] = t_sample_s;
}

void Engine::on_motor_bytes(Port port, double t_s, std::string_view bytes) {
  if (port < 1 || port > links_.line_count()) return;
  links_.line(port - 1).on_bytes(
      bytes, t_s, [&](const drivers::MotorLinkReport& r) { handle_motor_report(r); });
  check_links(t_s);
  if (phase_ == Phase::aiming) check_aim_done(t_s);
  pump(t_s);
}

void Engine::handle_motor_report(const drivers::MotorLinkReport& r) {
  using K = drivers::MotorLinkReport::Kind;
  switch (r.kind) {
    case K::angle: {
      const std::size_t i = drivers::axis_index(r.reply.axis);
      readback_deg_[i] = r.reply.value;
      // The angle was measured when the controller executed P, about one reply's
      // wire time
      // ("PT -12.345\r\n", 12 bytes) before it arrived.
      const double measured_s =
          r.received_s - 12.0 * config_.motors.bits_per_byte() / config_.motors.baud;
      readback_s_[i] = measured_s;
      if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable || phase_ == Phase::no_data)
        stabilizer_.observe_motor_angle(
            control_axis(i), kin::deg_to_rad(r.reply.value - offsets_deg_[i]), measured_s);
      break;
    }
    case K::range_error:
      log(LogEvent::Level::warn,
          std::string("motor controller refused a command as out of range (E2): ") +
              drivers::axis_letter(r.command.axis) + " " + std::to_string(r.command.value));
      break;
    case K::syntax_error:
      log(LogEvent::Level::warn, "motor controller did not understand a command (E1): line noise?");
      break;
    case K::fault: break;  // check_links() acts on the link's state
    case K::recovered: log(LogEvent::Level::info, "motor controller answers again"); break;
    case K::state: break;
  }
}

void Engine::check_links(double t_s) {
  bool any_fault = false, any_stopping = false, any_silent = false;
  for (std::size_t i = 0; i < links_.line_count(); ++i) {
    const auto s = links_.line(i).state();
    any_fault |= s == drivers::MotorLinkState::fault;
    any_stopping |= s == drivers::MotorLinkState::stopping;
    any_silent |= s == drivers::MotorLinkState::unresponsive;
  }
  if (any_silent && phase_ != Phase::stopping && phase_ != Phase::stopped &&
      phase_ != Phase::motor_fault && phase_ != Phase::failed) {
    // A controller that stopped answering may still be moving the axes at their
    // last velocities: S goes out as soon as it answers the link's probes, then
    // the head is re-aimed.
    log(LogEvent::Level::error,
        "motor controller not answering: S when it "
        "answers again, then re-aiming");
    links_.stop();
    stabilizer_.on_motors_stopped(t_s);
    commanded_dps_ = {};
    stop_deadline_s_ = kInf;
    resume_after_stop_ = true;
    enter(Phase::motor_fault, "controller not answering", t_s);
    return;
  }
  if (any_fault && phase_ != Phase::stopping && phase_ != Phase::stopped) {
    ++motor_faults_;
    log(LogEvent::Level::error, "motor controller in FAULT: sending S, then re-aiming");
    links_.stop();
    stabilizer_.on_motors_stopped(t_s);
    commanded_dps_ = {};
    stop_deadline_s_ = t_s + kStopTimeoutS;
    resume_after_stop_ = true;
    enter(Phase::motor_fault, "controller FAULT", t_s);
    return;
  }
  if (phase_ == Phase::stopping && !any_stopping) {
    enter(Phase::stopped, "motors stopped", t_s);
    return;
  }
  if (phase_ == Phase::motor_fault && resume_after_stop_ && !any_stopping && !any_silent &&
      motors_up() && last_sample_) {
    resume_after_stop_ = false;
    begin_aim(t_s, false);
  }
}

void Engine::begin_aim(double t_s, bool at_start) {
  if (!last_sample_) return;
  const kin::Vec3 target = target_lab_ + target_velocity_ * (t_s - target_t_s_);
  const kin::AimResult aim = head_.aim(last_sample_->loc, target);
  if (!aim.ok()) {
    const std::string why = std::string("the head cannot aim at the target (") +
                            std::to_string(target.x()) + ", " + std::to_string(target.y()) + ", " +
                            std::to_string(target.z()) +
                            ") mm from here: " + kin::to_string(aim.status);
    if (at_start) {
      fatal_error_ = why;
      stop_motors(t_s);
      enter(Phase::failed, why, t_s);
    } else {
      stop_motors(t_s);
      enter(Phase::unreachable, why, t_s);
    }
    return;
  }
  const std::array<double, 3> kin_deg{rad_to_deg(aim.angles.tilt), rad_to_deg(aim.angles.pan_left),
                                      rad_to_deg(aim.angles.pan_right)};
  const auto present = present_motor_deg(t_s);
  double longest = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    aim_deg_[i] = kin_deg[i] + offsets_deg_[i];
    links_.slew_to(motor_axis(i), aim_deg_[i]);
    longest =
        std::max(longest, std::isfinite(present[i]) ? std::abs(aim_deg_[i] - present[i]) : 120.0);
  }
  ++aims_;
  aim_at_start_ = at_start;
  aim_started_s_ = t_s;
  aim_deadline_s_ = t_s + longest / kSlewDps + 1.0;
  commanded_dps_ = {};
  enter(Phase::aiming, "slewing onto the target", t_s);
}

void Engine::check_aim_done(double t_s) {
  bool done = true;
  if (config_.motors.readback_hz > 0) {
    for (std::size_t i = 0; i < 3; ++i)
      done &= readback_s_[i] > aim_started_s_ &&
              std::abs(readback_deg_[i] - aim_deg_[i]) <= kAimToleranceDeg;
  } else {
    done = false;  // dead reckoning: the deadline says when the slew is over
  }
  if (!done && t_s < aim_deadline_s_) return;
  if (!done && config_.motors.readback_hz > 0)
    log(LogEvent::Level::warn,
        "slew not confirmed by read-back in time: "
        "stabilizing from the commanded angles");
  kin::HeadAngles angles{kin::deg_to_rad(aim_deg_[0] - offsets_deg_[0]),
                         kin::deg_to_rad(aim_deg_[1] - offsets_deg_[1]),
                         kin::deg_to_rad(aim_deg_[2] - offsets_deg_[2])};
  stabilizer_.set_motor_angles(angles, t_s);
  stabilizer_.resume();
  ready_ = true;
  enter(Phase::stabilizing, "on target", t_s);
}

void Engine::stop_motors(double t_s) {
  if (motors_up()) links_.stop();
  stabilizer_.on_motors_stopped(t_s);
  commanded_dps_ = {};
}

void Engine::on_line_up(Port port, double t_s) {
  if (port >= kMaxPorts) return;
  line_up_[port] = true;
  if (port == kValPort) {
    if (robotalk_) robotalk_->restart();
    log(LogEvent::Level::info, "VAL line open");
  } else {
    // A fresh link: nothing is in flight on a reopened line. S first (clears
    // any fault), then the first sample aims the head.
    links_.line(port - 1) = make_link(port - 1);
    links_.line(port - 1).stop();
    log(LogEvent::Level::info, port_name(port) + " line open");
    if (phase_ == Phase::motor_fault) resume_after_stop_ = true;
  }
  pump(t_s);
}

void Engine::on_line_down(Port port, double t_s, const std::string& why) {
  if (port >= kMaxPorts) return;
  line_up_[port] = false;
  latency_pending_s_[port].reset();
  if (phase_ == Phase::stopping) {
    if (port != kValPort) enter(Phase::stopped, port_name(port) + " line lost while stopping", t_s);
    return;
  }
  if (port == kValPort) {
    log(LogEvent::Level::error, "VAL line lost (" + why + "): motors stopped until it returns");
    stop_motors(t_s);
    if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable)
      enter(Phase::no_data, "VAL line lost", t_s);
  } else {
    log(LogEvent::Level::error,
        port_name(port) + " line lost (" + why + "): re-aiming when it returns");
    if (motors_up() || links_.line_count() > 1) stop_motors(t_s);
    stabilizer_.on_motors_stopped(t_s);
    if (phase_ != Phase::starting && phase_ != Phase::failed) {
      resume_after_stop_ = true;
      enter(Phase::motor_fault, port_name(port) + " line lost", t_s);
    }
  }
  pump(t_s);
}

void Engine::on_written(Port port, double t_s) {
  if (port >= kMaxPorts || !latency_pending_s_[port]) return;
  latency_.add((t_s - *latency_pending_s_[port]) * 1e6);
  latency_pending_s_[port].reset();
}

void Engine::on_tick(double t_s) {
  if (finished()) return;
  // Watchdog: no valid sample for stream_timeout_ms stops the motors (S: 2
  // bytes, executed within 5 ms, quicker than three V 0 commands).
  const double timeout_s = config_.watchdog.stream_timeout_ms / 1000.0;
  if ((phase_ == Phase::stabilizing || phase_ == Phase::unreachable) && last_sample_ &&
      t_s - last_valid_s_ >= timeout_s) {
    stop_motors(t_s);
    enter(Phase::no_data,
          "no valid VAL sample for " + std::to_string(config_.watchdog.stream_timeout_ms) + " ms",
          t_s);
  }
  if (phase_ == Phase::aiming) check_aim_done(t_s);
  if ((phase_ == Phase::stopping || phase_ == Phase::motor_fault) && t_s >= stop_deadline_s_) {
    if (phase_ == Phase::stopping) {
      enter(Phase::stopped, "S not answered in time", t_s);
      return;
    }
  }
  check_links(t_s);
  pump(t_s);
}

void Engine::pump(double t_s) {
  for (std::size_t i = 0; i < links_.line_count(); ++i) {
    if (!line_up_[i + 1]) continue;
    std::string out;
    while (auto line = links_.line(i).poll(t_s)) out.append(line->view());
    if (!out.empty()) writes_.push_back(Write{i + 1, std::move(out)});
  }
  if (poller_ && line_up_[kValPort] && !finished()) {
    std::string out;
    while (auto req = poller_->poll(t_s)) out.append(*req);
    if (!out.empty()) writes_.push_back(Write{kValPort, std::move(out)});
  }
}

double Engine::next_deadline_s() const {
  if (finished()) return kInf;
  double d = kInf;
  for (std::size_t i = 0; i < links_.line_count(); ++i)
    if (line_up_[i + 1]) d = std::min(d, links_.line(i).next_deadline_s());
  if (poller_ && line_up_[kValPort]) d = std::min(d, poller_->next_deadline_s());
  if ((phase_ == Phase::stabilizing || phase_ == Phase::unreachable) && last_sample_)
    d = std::min(d, last_valid_s_ + config_.watchdog.stream_timeout_ms / 1000.0);
  if (phase_ == Phase::aiming) d = std::min(d, aim_deadline_s_);
  if (phase_ == Phase::stopping || phase_ == Phase::motor_fault) d = std::min(d, stop_deadline_s_);
  return d;
}

void Engine::request_shutdown(double t_s) {
  if (finished() || phase_ == Phase::stopping) return;
  if (!motors_up()) {
    enter(Phase::stopped, "shutdown (motor line down: nothing to stop)", t_s);
    return;
  }
  links_.stop();
  stabilizer_.on_motors_stopped(t_s);
  commanded_dps_ = {};
  stop_deadline_s_ = t_s + kStopTimeoutS;
  enter(Phase::stopping, "shutdown requested", t_s);
  pump(t_s);
}

std::vector<Write> Engine::take_writes() { return std::exchange(writes_, {}); }
std::vector<LogEvent> Engine::take_events() { return std::exchange(events_, {}); }
std::optional<std::array<double, 3>> Engine::take_calibration_change() {
  return std::exchange(calibration_change_, std::nullopt);
}

std::array<double, 3> Engine::present_motor_deg(double t_s) const {
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& model = stabilizer_.axis_model(control_axis(i));
    if (readback_s_[i] >= 0 && (!model.known() || readback_s_[i] >= model.last_knot_s()))
      out[i] = readback_deg_[i];
    else if (model.known())
      out[i] = rad_to_deg(model.angle_at(t_s)) + offsets_deg_[i];
    else
      out[i] = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

// --- Control socket
// -------------------------------------------------------------------------

nlohmann::json Engine::command(const nlohmann::json& req, double t_s) {
  using nlohmann::json;
  const std::string cmd = req.value("cmd", std::string());
  auto refuse = [](const std::string& why) { return json{{"ok", false}, {"error", why}}; };
  auto number_triple = [](const json& v, std::array<double, 3>& out) {
    if (!v.is_array() || v.size() != 3) return false;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!v[i].is_number()) return false;
      out[i] = v[i].get<double>();
      if (!std::isfinite(out[i])) return false;
    }
    return true;
  };

  if (cmd == "status") {
    json s = status(t_s);
    s["ok"] = true;
    return s;
  }
  if (cmd == "target") {
    std::array<double, 3> p{}, v{};
    if (!number_triple(req.value("target_lab_mm", json()), p))
      return refuse("target: target_lab_mm must be three finite numbers (mm)");
    if (req.contains("velocity_lab_mm_s") && !number_triple(req["velocity_lab_mm_s"], v))
      return refuse("target: velocity_lab_mm_s must be three finite numbers (mm/s)");
    if (!last_sample_) return refuse("target: no VAL sample yet, so reachability cannot be judged");
    const kin::Vec3 target(p[0], p[1], p[2]);
    const kin::AimResult aim = head_.aim(last_sample_->loc, target);
    const bool dry = req.value("dry_run", false);
    json reply{
        {"ok", aim.ok() || dry},
        {"reachable", aim.ok()},
        {"dry_run", dry},
        {"angles_deg", axes_json({rad_to_deg(aim.angles.tilt), rad_to_deg(aim.angles.pan_left),
                                  rad_to_deg(aim.angles.pan_right)})}};
    if (!aim.ok()) {
      reply["reason"] = kin::to_string(aim.status);
      if (!dry) reply["error"] = std::string("target refused: ") + kin::to_string(aim.status);
    }
    if (dry || !aim.ok()) return reply;
    target_lab_ = target;
    target_velocity_ = kin::Vec3(v[0], v[1], v[2]);
    target_t_s_ = t_s;
    stabilizer_.set_target(target_lab_, target_velocity_, t_s);
    log(LogEvent::Level::info, "target set to (" + std::to_string(p[0]) + ", " +
                                   std::to_string(p[1]) + ", " + std::to_string(p[2]) + ") mm");
    if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable || phase_ == Phase::holding)
      begin_aim(t_s, false);
    pump(t_s);
    reply["message"] = "target set";
    return reply;
  }
  if (cmd == "mode") {
    const auto m = control::method_from_string(req.value("mode", std::string()));
    if (!m) return refuse("mode: expected predictive, differencing or jacobian");
    stabilizer_.set_method(*m);
    log(LogEvent::Level::info,
        std::string("mode switched to ") + control::to_string(*m) + " (bumpless)");
    return json{{"ok", true}, {"message", std::string("mode ") + control::to_string(*m)}};
  }
  if (cmd == "hold") {
    stabilizer_.hold();
    stop_motors(t_s);
    if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable || phase_ == Phase::no_data)
      enter(Phase::holding, "hold requested", t_s);
    pump(t_s);
    return json{{"ok", true}, {"message", "holding: motors stopped"}};
  }
  if (cmd == "resume") {
    if (phase_ != Phase::holding)
      return refuse(std::string("resume: not holding (state ") + to_string(phase_) + ")");
    stabilizer_.resume();
    begin_aim(t_s, false);
    pump(t_s);
    return json{{"ok", true}, {"message", "re-aiming at the target"}};
  }
  if (cmd == "jog") {
    const std::string axis = req.value("axis", std::string());
    const std::size_t i = axis == "tilt" ? 0 : axis == "left" ? 1 : axis == "right" ? 2 : 3;
    if (i == 3) return refuse("jog: axis must be tilt, left or right");
    if (!req.contains("deg") || !req["deg"].is_number() || !std::isfinite(req["deg"].get<double>()))
      return refuse("jog: deg must be a finite number");
    const auto present = present_motor_deg(t_s);
    if (!std::isfinite(present[i])) return refuse("jog: the axis angle is not known yet");
    stabilizer_.hold();
    stop_motors(t_s);
    enter(Phase::holding, "calibrating (jog)", t_s);
    const double to = present[i] + req["deg"].get<double>();
    links_.slew_to(motor_axis(i), to);
    pump(t_s);
    return json{{"ok", true},
                {"message", axis + " slewing to " + std::to_string(to) + " deg (holding)"}};
  }
  if (cmd == "zero") {
    const auto present = present_motor_deg(t_s);
    for (double a : present)
      if (!std::isfinite(a)) return refuse("zero: the axis angles are not known yet");
    offsets_deg_ = present;
    calibration_change_ = offsets_deg_;
    log(LogEvent::Level::info, "calibration: present angles are now straight ahead and parallel");
    return json{
        {"ok", true},
        {"message", "calibration saved: offsets " + std::to_string(present[0]) + ", " +
                        std::to_string(present[1]) + ", " + std::to_string(present[2]) + " deg"}};
  }
  return refuse("unknown command \"" + cmd +
                "\" (status, watch, target, mode, hold, resume, reload, jog, zero)");
}

std::vector<std::string> Engine::reload(const config::Config& next, double t_s) {
  // Every reloadable field is applied here, at this sample boundary, or none is
  // (docs/daemon.md "Reload"): the stabilizer takes its whole configuration
  // (gains, filter, window, cadence, limits, lag, timeouts, mode) bumplessly,
  // the motor links their read-back period and limits, the probocom poller its
  // rate; the watchdog timeout, the restart gap and the read-back rate of the
  // aim check are read from config_ where they are used.
  const std::vector<config::FieldChange> changes = config::diff(config_, next);
  std::vector<std::string> applied;
  if (changes.empty()) return applied;
  for (const config::FieldChange& c : changes) {
    if (!c.reloadable) {
      log(LogEvent::Level::error, "reload: " + c.path + " is not reloadable: nothing applied");
      return applied;
    }
  }
  // Each field declares what it retunes (config/params.hpp); supervisor fields
  // (the watchdog timeout, the restart gap, the aim check's read-back rate) are
  // read from config_ where used.
  bool target = false, stabilizer = false, links = false, poll_rate = false;
  for (const config::FieldChange& c : changes) {
    target |= (c.retunes & config::kRetuneTarget) != 0;
    stabilizer |= (c.retunes & config::kRetuneStabilizer) != 0;
    links |= (c.retunes & config::kRetuneMotorLinks) != 0;
    poll_rate |= (c.retunes & config::kRetunePoller) != 0;
  }
  // Checked before anything changes.
  const drivers::MotorLinkConfig link_config = motor_link_config(next);
  drivers::ProbocomPollerConfig poll_config;
  poll_config.rate_hz = next.val.poll_hz;
  poll_config.reply_timeout_s = next.val.reply_timeout_ms / 1000.0;
  std::optional<std::string> bad = links ? drivers::validate(link_config) : std::nullopt;
  if (!bad && poll_rate && poller_) bad = drivers::validate(poll_config);
  if (bad) {
    log(LogEvent::Level::error, "reload: " + *bad + ": nothing applied");
    return applied;
  }
  const control::Method method_before = stabilizer_.method();
  if (const control::ConfigError e =
          stabilizer ? stabilizer_.reconfigure(stabilizer_config(next)) : control::ConfigError{};
      !e.ok()) {
    log(LogEvent::Level::error, std::string("reload: stabilizer configuration: ") + e.field + ": " +
                                    e.problem + ": nothing applied");
    return applied;
  }
  if (links) links_.retune(link_config.position_period_s, link_config.limits);
  if (poll_rate && poller_) poller_->set_rate_hz(poll_config.rate_hz);
  config_ = next;
  ++reloads_;
  if (stabilizer_config(next).method != method_before)
    log(LogEvent::Level::info, std::string("mode switching to ") +
                                   control::to_string(stabilizer_config(next).method) +
                                   " (bumpless)");
  if (target) {
    set_target(next.stabilization, t_s);
    if (phase_ == Phase::stabilizing || phase_ == Phase::unreachable) begin_aim(t_s, false);
  }
  for (const config::FieldChange& c : changes) applied.push_back(c.path);
  pump(t_s);
  return applied;
}

nlohmann::json Engine::status(double t_s) const {
  using nlohmann::json;
  json s;
  s["state"] = to_string(phase_);
  if (!phase_reason_.empty()) s["state_reason"] = phase_reason_;
  s["mode"] = control::to_string(stabilizer_.method());
  const kin::Vec3 target = target_lab_ + target_velocity_ * (t_s - target_t_s_);
  s["target_lab_mm"] = {target.x(), target.y(), target.z()};
  s["target_velocity_lab_mm_s"] = {target_velocity_.x(), target_velocity_.y(),
                                   target_velocity_.z()};
  if (last_sample_) {
    const auto val = last_sample_->loc.to_val();
    s["last_sample"] = {
        {"loc", val},
        {"kind",
         last_sample_->raw.kind == drivers::ValSample::Kind::compound ? "compound" : "precision"},
        {"age_ms", (t_s - last_sample_->t_s) * 1000.0}};
  } else {
    s["last_sample"] = nullptr;
  }
  const auto present = present_motor_deg(t_s);
  std::array<double, 3> kin_deg{};
  bool known = true;
  for (std::size_t i = 0; i < 3; ++i) {
    kin_deg[i] = present[i] - offsets_deg_[i];
    known &= std::isfinite(kin_deg[i]);
  }
  s["head_deg"] = known ? axes_json(kin_deg) : json(nullptr);
  s["commanded_dps"] = axes_json(commanded_dps_);
  s["calibration_offsets_deg"] = axes_json(offsets_deg_);
  s["stabilizer_status"] = control::to_string(stabilizer_.last().status);

  json counters;
  json val{{"frames", samples_},
           {"ignored_non_finite", samples_ignored_},
           {"implausible_motion", implausible_},
           {"implausible_acceleration", implausible_acceleration_}};
  json rejects;
  const drivers::ValLineRejectCounters* rej =
      robotalk_ ? &robotalk_->rejections() : &poller_->rejections();
  for (std::size_t i = 0; i < drivers::kValLineRejectCount; ++i)
    rejects[std::string(drivers::kValLineRejectNames[i])] =
        (*rej)[static_cast<drivers::ValLineReject>(i)];
  val["rejects"] = rejects;
  if (robotalk_) val["skipped_bytes"] = robotalk_->skipped_bytes();
  if (poller_)
    for (std::size_t i = 0; i < drivers::kProbocomEventCount; ++i)
      val[std::string(drivers::kProbocomEventNames[i])] =
          poller_->events()[static_cast<drivers::ProbocomEvent>(i)];
  counters["val"] = val;
  for (std::size_t line = 0; line < links_.line_count(); ++line) {
    const auto& link = links_.line(line);
    json m{{"frames", link.events()[drivers::MotorLinkEvent::ack] +
                          link.events()[drivers::MotorLinkEvent::position_reply] +
                          link.events()[drivers::MotorLinkEvent::state_reply]},
           {"state", std::string(drivers::name(link.state()))},
           {"unanswered", link.unanswered()}};
    json mrejects;
    for (std::size_t i = 0; i < drivers::kMotorReplyRejectCount; ++i)
      mrejects[std::string(drivers::kMotorReplyRejectNames[i])] =
          link.reply_rejections()[static_cast<drivers::MotorReplyReject>(i)];
    m["rejects"] = mrejects;
    for (std::size_t i = 0; i < drivers::kMotorLinkEventCount; ++i)
      m[std::string(drivers::kMotorLinkEventNames[i])] =
          link.events()[static_cast<drivers::MotorLinkEvent>(i)];
    counters[port_name(line + 1)] = m;
  }
  s["counters"] = counters;
  s["motor_faults"] = motor_faults_;
  s["aims"] = aims_;
  s["last_error"] = last_error_.empty() ? json(nullptr) : json(last_error_);
  s["latency_us"] = {{"p50", latency_.quantile(0.5)},
                     {"p99", latency_.quantile(0.99)},
                     {"max", latency_.max()},
                     {"count", latency_.count()}};
  json hist = json::array();
  for (const auto& [edge, n] : latency_.buckets()) hist.push_back({edge, n});
  s["latency_us"]["histogram"] = hist;
  return s;
}

}  // namespace gazed::engine
