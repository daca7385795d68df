// The operator's commands (commands.hpp): each checked against the engine's state, then
// carried out by the part it concerns (the stabilizer, the supervisor).

#include "gazed/engine/commands.hpp"

#include "gazed/config/calibration.hpp"
#include "gazed/engine/engine.hpp"

#include <cmath>
#include <cstdio>
#include <type_traits>

namespace gazed::engine {

namespace {

Reply refuse(std::string why) {
  Reply r;
  r.error = std::move(why);
  return r;
}

Reply done(std::string message) {
  Reply r;
  r.ok = true;
  r.message = std::move(message);
  return r;
}

/// An angle for a reply: "12.345 deg" (the wire's 0.001 deg).
std::string deg_text(double deg) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f deg", deg);
  return buf;
}

}  // namespace

const char* jog_axis_name(kin::Axis axis) {
  switch (axis) {
    case kin::Axis::tilt: return "tilt";
    case kin::Axis::left: return "left";
    case kin::Axis::right: return "right";
  }
  return "?";
}

std::optional<kin::Axis> jog_axis_from_name(std::string_view name) {
  for (kin::Axis a : kin::kAxes)
    if (name == jog_axis_name(a)) return a;
  return std::nullopt;
}

Reply Engine::command(const Command& command, double t_s) {
  return std::visit([&](const auto& c) { return run(c, t_s); }, command);
}

Reply Engine::run(const StatusQuery&, double t_s) {
  Reply r;
  r.ok = true;
  r.status = status(t_s);
  return r;
}

Reply Engine::run(const SetTarget& c, double t_s) {
  if (!c.lab_mm.allFinite()) return refuse(std::string(kBadTargetPosition));
  if (!c.velocity_lab_mm_s.allFinite()) return refuse(std::string(kBadTargetVelocity));
  if (!gate_.last()) return refuse("target: no VAL sample yet, so reachability cannot be judged");
  const kin::AimResult aim = head_.aim(gate_.last()->loc, c.lab_mm);
  Reply r;
  r.ok = aim.ok() || c.dry_run;
  TargetAim judged{aim.ok(), c.dry_run, std::nullopt, {}, aim.status};
  // Angles exist for a reachable aim and for one only out of range (kin::AimResult).
  if (aim.ok() || aim.status == kin::AimStatus::tilt_out_of_range ||
      aim.status == kin::AimStatus::pan_out_of_range) {
    const kin::HeadGeometry& g = head_.geometry();
    judged.angles_deg = {kin::rad_to_deg(aim.angles.tilt), kin::rad_to_deg(aim.angles.pan_left),
                         kin::rad_to_deg(aim.angles.pan_right)};
    judged.in_range = {g.tilt.contains(aim.angles.tilt), g.pan.contains(aim.angles.pan_left),
                       g.pan.contains(aim.angles.pan_right)};
  }
  r.aim = judged;
  if (!aim.ok() && !c.dry_run)
    r.error = std::string("target refused: ") + kin::to_string(aim.status);
  if (c.dry_run || !aim.ok()) return r;
  tracker_.reset();  // the operator's target ends a streamed one
  stabilizer_.set_target(c.lab_mm, c.velocity_lab_mm_s, t_s);
  log_.info("target set to (" + std::to_string(c.lab_mm.x()) + ", " + std::to_string(c.lab_mm.y()) +
            ", " + std::to_string(c.lab_mm.z()) + ") mm");
  supervisor_.retarget(t_s, true);
  pump(t_s);
  r.message = "target set";
  return r;
}

Reply Engine::run(const SetMode& c, double) {
  stabilizer_.set_method(c.method);
  log_.info(std::string("mode switched to ") + control::to_string(c.method) + " (bumpless)");
  return done(std::string("mode ") + control::to_string(c.method));
}

Reply Engine::run(const Hold&, double t_s) {
  supervisor_.hold(t_s);
  pump(t_s);
  return done("holding: motors stopped");
}

Reply Engine::run(const Resume&, double t_s) {
  if (!supervisor_.resume(t_s))
    return refuse(std::string("resume: not holding (state ") + to_string(phase()) + ")");
  pump(t_s);
  return done("re-aiming at the target");
}

Reply Engine::run(const Jog& c, double t_s) {
  if (!std::isfinite(c.deg)) return refuse(std::string(kBadJogDeg));
  const std::optional<Slew> slew = supervisor_.jog(c.axis, c.deg, c.absolute, t_s);
  if (!slew) return refuse("jog: the axis angle is not known yet");
  pump(t_s);
  Reply r = done(
      std::string(jog_axis_name(c.axis)) + " slewing to " + deg_text(slew->to_deg) +
      (slew->clamped ? " (the axis limit: " + deg_text(slew->requested_deg) + " asked is beyond it)"
                     : std::string()) +
      ", holding");
  r.slews.push_back(*slew);
  return r;
}

Reply Engine::run(const Parallel&, double t_s) {
  Reply r = done("");
  r.slews = supervisor_.parallel(t_s);
  pump(t_s);
  r.message = "slewing to parallel and level:";
  for (const Slew& s : r.slews)
    r.message += std::string(" ") + jog_axis_name(s.axis) + " " + deg_text(s.to_deg) +
                 (s.clamped ? " (the axis limit)" : "");
  r.message += ", holding";
  return r;
}

Reply Engine::run(const Zero&, double t_s) {
  if (phase() != Phase::holding)
    return refuse(std::string("zero: only while holding (hold, jog or parallel first); the state "
                              "is ") +
                  to_string(phase()));
  const auto offsets = supervisor_.zero_offsets(t_s);
  if (!offsets) return refuse("zero: the axis angles are not known yet");
  const auto& o = *offsets;
  for (kin::Axis a : kin::kAxes)
    if (!(std::abs(o[kin::axis_index(a)]) <= config::kMaxCalibrationOffsetDeg))
      return refuse(std::string("zero: the ") + jog_axis_name(a) + " angle " +
                    deg_text(o[kin::axis_index(a)]) + " is beyond the ±" +
                    deg_text(config::kMaxCalibrationOffsetDeg) +
                    " a calibration may move: calibration unchanged");
  if (save_calibration_)
    if (const auto why = save_calibration_(o)) {
      log_.error("zero: " + *why + ": calibration unchanged");
      return refuse("zero: " + *why + ": calibration unchanged");
    }
  supervisor_.set_calibration(o);
  Reply r = done("calibration " + std::string(save_calibration_ ? "saved" : "set (not saved)") +
                 ": offsets tilt " + deg_text(o[0]) + ", left " + deg_text(o[1]) + ", right " +
                 deg_text(o[2]));
  r.calibration_deg = o;
  return r;
}

}  // namespace gazed::engine
