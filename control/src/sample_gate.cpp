#include "gazed/control/sample_gate.hpp"

#include "gazed/control/so3.hpp"

#include <cmath>

namespace gazed::control {

namespace {

kin::Vec3 position_of(const kin::Loc& l) { return {l.x, l.y, l.z}; }
kin::Mat3 rotation_of(const kin::Loc& l) { return kin::lab_from_tool_rotation(l.o, l.a, l.t); }
/// The angle of the rotation from `from` to `to` (not the O, A, T differences, which are
/// meaningless at A = -90°, ERRATA 3), deg.
double turn_deg(const kin::Mat3& from, const kin::Mat3& to) {
  return kin::rad_to_deg(so3_log(from.transpose() * to).norm());
}

}  // namespace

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
  // O, A, T each off by up to 0.05 deg turn the frame by up to 0.05 sqrt(3) deg; X, Y, Z each
  // off by 0.05 mm move it by up to 0.05 sqrt(3) mm.
  const double rounding = 0.05 * std::sqrt(3.0);
  const kin::Vec3 p0 = position_of(a0), p1 = position_of(a1);
  const kin::Vec3 predicted = p1 + (p1 - p0) * r;
  const double speed_mm_s = (p1 - p0).norm() / dt1;
  const double slack_mm = kAccelSlackMm + (rounding + speed_mm_s * kStampJitterS) * spread;
  if ((position_of(b) - predicted).norm() > kMaxArmAccelMmS2 * allowed + slack_mm) return true;
  // Orientation: the last turn (in the TOOL frame), continued for r of its length.
  const kin::Mat3 r0 = rotation_of(a0), r1 = rotation_of(a1);
  const kin::Vec3 turn = so3_log(r0.transpose() * r1);
  const kin::Mat3 predicted_r = r1 * so3_exp(turn * r);
  const double rate_deg_s = kin::rad_to_deg(turn.norm()) / dt1;
  const double slack_deg = kAccelSlackDeg + (rounding + rate_deg_s * kStampJitterS) * spread;
  return turn_deg(predicted_r, rotation_of(b)) > kMaxArmAngularAccelDegS2 * allowed + slack_deg;
}

SampleGate::Verdict SampleGate::admit(const kin::Loc& loc, double t_s, double restart_gap_s) {
  const bool recent = last_ && t_s - last_->t_s < restart_gap_s;
  if (!recent) previous_.reset();
  if (recent) {
    const bool too_fast = implausible_motion(last_->loc, last_->t_s, loc, t_s);
    const bool too_sudden =
        !too_fast && previous_ &&
        implausible_acceleration(previous_->loc, previous_->t_s, last_->loc, last_->t_s, loc, t_s);
    if (too_fast || too_sudden) {
      if (++consecutive_refusals_ < kImplausibleRun) {
        ++(too_fast ? refused_too_fast_ : refused_too_sudden_);
        return too_fast ? Verdict::too_fast : Verdict::too_sudden;
      }
      previous_.reset();
      last_.reset();
    }
  }
  consecutive_refusals_ = 0;
  ++accepted_;
  previous_ = last_;
  last_ = GatedSample{t_s, loc};
  return Verdict::accepted;
}

}  // namespace gazed::control
