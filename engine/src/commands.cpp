// The operator's commands (commands.hpp): each checked against the engine's state, then
// carried out by the part it concerns (the stabilizer, the supervisor).

#include "gazed/engine/commands.hpp"

#include "gazed/engine/engine.hpp"

#include <cmath>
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
  r.aim = TargetAim{aim.ok(),
                    c.dry_run,
                    {kin::rad_to_deg(aim.angles.tilt), kin::rad_to_deg(aim.angles.pan_left),
                     kin::rad_to_deg(aim.angles.pan_right)},
                    aim.status};
  if (!aim.ok() && !c.dry_run)
    r.error = std::string("target refused: ") + kin::to_string(aim.status);
  if (c.dry_run || !aim.ok()) return r;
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
  const std::optional<double> to = supervisor_.jog(c.axis, c.deg, t_s);
  if (!to) return refuse("jog: the axis angle is not known yet");
  pump(t_s);
  return done(std::string(jog_axis_name(c.axis)) + " slewing to " + std::to_string(*to) +
              " deg (holding)");
}

Reply Engine::run(const Zero&, double t_s) {
  const auto offsets = supervisor_.zero(t_s);
  if (!offsets) return refuse("zero: the axis angles are not known yet");
  const auto& o = *offsets;
  return done("calibration saved: offsets " + std::to_string(o[0]) + ", " + std::to_string(o[1]) +
              ", " + std::to_string(o[2]) + " deg");
}

}  // namespace gazed::engine
