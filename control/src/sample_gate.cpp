#include "gazed/control/sample_gate.hpp"

#include "gazed/control/so3.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::control {

namespace {

kin::Mat3 rotation_of(const kin::Loc& l) { return kin::lab_from_tool_rotation(l.o, l.a, l.t); }
/// The angle of the rotation from `from` to `to` (not the O, A, T differences, which are
/// meaningless at A = -90°, ERRATA 3), deg.
double turn_deg(const kin::Mat3& from, const kin::Mat3& to) {
  return kin::rad_to_deg(so3_log(from.transpose() * to).norm());
}

}  // namespace

bool implausible_motion(const kin::Loc& a, double t_a, const kin::Loc& b, double t_b) {
  const double dt = std::abs(t_b - t_a);
  const double moved_mm = (kin::lab_position(b) - kin::lab_position(a)).norm();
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
  const kin::Vec3 p0 = kin::lab_position(a0), p1 = kin::lab_position(a1);
  const kin::Vec3 predicted = p1 + (p1 - p0) * r;
  const double speed_mm_s = (p1 - p0).norm() / dt1;
  const double slack_mm = kAccelSlackMm + (rounding + speed_mm_s * kStampJitterS) * spread;
  if ((kin::lab_position(b) - predicted).norm() > kMaxArmAccelMmS2 * allowed + slack_mm)
    return true;
  // Orientation: the last turn (in the TOOL frame), continued for r of its length.
  const kin::Mat3 r0 = rotation_of(a0), r1 = rotation_of(a1);
  const kin::Vec3 turn = so3_log(r0.transpose() * r1);
  const kin::Mat3 predicted_r = r1 * so3_exp(turn * r);
  const double rate_deg_s = kin::rad_to_deg(turn.norm()) / dt1;
  const double slack_deg = kAccelSlackDeg + (rounding + rate_deg_s * kStampJitterS) * spread;
  return turn_deg(predicted_r, rotation_of(b)) > kMaxArmAngularAccelDegS2 * allowed + slack_deg;
}

PoseResidual pose_residual(const PoseEstimate& predicted, const kin::Loc& measured) {
  return PoseResidual{kin::lab_position(measured) - predicted.position_lab,
                      so3_log(rotation_of(measured) * predicted.lab_from_tool.transpose())};
}

double gaze_deg(const PoseResidual& r, double lever_mm) {
  return kin::rad_to_deg(r.position_mm.norm() / std::max(lever_mm, kMinLeverMm) +
                         r.rotation_rad.norm());
}

void SampleGate::take(const GatedSample& s, const PoseResidual& innovation) {
  ++accepted_;
  previous_ = last_;
  last_ = s;
  innovation_ = innovation;
}

void SampleGate::note(double residual_deg) {
  mean_square_deg2_ += (residual_deg * residual_deg - mean_square_deg2_) / kResidualMemory;
}

double SampleGate::bound(double floor_deg) const {
  return std::max(floor_deg, kResidualSigmas * std::sqrt(mean_square_deg2_));
}

SampleGate::Admission SampleGate::admit(const GatedSample& sample, double restart_gap_s,
                                        const ResidualCheck& check) {
  Admission out;
  const auto release = [&out](const GatedSample& s) { out.release[out.count++] = s; };
  const bool recent = last_ && sample.t_s - last_->t_s < restart_gap_s;
  if (!recent) {
    previous_.reset();
    held_.reset();  // the stabilizer starts afresh after the gap too
  }
  // The residual gate judges against a filter that took exactly the accepted samples. Where it
  // judges, it replaces the acceleration gate: the filter's prediction is a better reference
  // than the straight line through two samples, one of which may be a small lie the residual
  // gate let through (the acceleration gate then refused the true samples after it).
  const PoseFilter* f = check.filter;
  const bool judged = recent && f && check.floor_deg > 0 && f->count() >= kResidualMinTrack &&
                      f->state().t_s == last_->pose_t_s() &&
                      sample.pose_t_s() > last_->pose_t_s() + kMinUpdateIntervalS;
  if (recent) {
    const bool too_fast = implausible_motion(last_->loc, last_->t_s, sample.loc, sample.t_s);
    const bool too_sudden = !too_fast && !judged && previous_ &&
                            implausible_acceleration(previous_->loc, previous_->t_s, last_->loc,
                                                     last_->t_s, sample.loc, sample.t_s);
    if (too_fast || too_sudden) {
      if (++consecutive_refusals_ < kImplausibleRun) {
        ++(too_fast ? refused_too_fast_ : refused_too_sudden_);
        out.verdict = too_fast ? Verdict::too_fast : Verdict::too_sudden;
        return out;
      }
      previous_.reset();
      last_.reset();
      held_.reset();
    }
  }
  consecutive_refusals_ = 0;
  if (!judged || !last_) {
    if (held_) {
      take(*held_, {});
      release(*held_);
      held_.reset();
    }
    consecutive_held_ = 0;
    take(sample, {});
    release(sample);
    return out;
  }

  // Frames come at most one wire time (the age) apart: a sample stamped sooner than half of
  // that after the held one says the held one was read late (a busy host), so its stamp, not
  // its pose, is off. It is dropped (counted with the lies), and the run goes on.
  if (held_ && sample.t_s - held_->t_s < 0.5 * sample.age_s) {
    ++refused_inconsistent_;
    out.refused_held = true;
    held_.reset();
    consecutive_held_ = std::max(consecutive_held_ - 1, 0);
  }
  bound_deg_ = bound(check.floor_deg);
  const PoseResidual residual = pose_residual(f->predict(sample.pose_t_s()), sample.loc);
  const double off_deg = gaze_deg(residual, check.lever_mm);
  // A filter that lags a manoeuvre leaves residuals that grow from sample to sample; a lie is
  // a jump of the residual. Either small: the sample is where the motion says.
  const double jump_deg = gaze_deg(residual - innovation_, check.lever_mm);
  if (off_deg <= bound_deg_ || jump_deg <= bound_deg_) {
    if (held_) {  // the one held before it was a lie
      ++refused_inconsistent_;
      out.refused_held = true;
      held_.reset();
    }
    consecutive_held_ = 0;
    note(std::min(off_deg, jump_deg));
    take(sample, residual);
    release(sample);
    return out;
  }
  if (held_ && sample.pose_t_s() > held_->pose_t_s() + kMinUpdateIntervalS) {
    // Both off the prediction: does the held one explain the new one?
    PoseFilter with_held = *f;
    with_held.update(held_->pose_t_s(), kin::lab_position(held_->loc), rotation_of(held_->loc));
    const PoseResidual after_held = pose_residual(with_held.predict(sample.pose_t_s()), sample.loc);
    if (gaze_deg(after_held, check.lever_mm) < off_deg) {
      ++confirmed_late_;
      const GatedSample held = *held_;
      held_.reset();
      consecutive_held_ = 0;
      // Its residual as it was held: the filter has taken no sample since.
      note(gaze_deg(held_residual_, check.lever_mm));  // a manoeuvre: the bound opens
      take(held, held_residual_);
      release(held);
      take(sample, after_held);
      release(sample);
      return out;
    }
    ++refused_inconsistent_;
    out.refused_held = true;
  }
  // Held, up to kImplausibleRun in a row (then the arm really is off the prediction).
  if (++consecutive_held_ >= kImplausibleRun) {
    held_.reset();
    consecutive_held_ = 0;
    take(sample, residual);
    release(sample);
    return out;
  }
  held_ = sample;
  held_residual_ = residual;
  out.verdict = Verdict::held;
  return out;
}

}  // namespace gazed::control
