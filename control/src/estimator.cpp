#include "gazed/control/estimator.hpp"

#include "gazed/control/so3.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace gazed::control {

AbgGains AbgGains::fading_memory(double theta) {
  const double u = 1.0 - theta;
  return AbgGains{1.0 - theta * theta * theta, 1.5 * u * u * (1.0 + theta), 0.5 * u * u * u};
}

bool AbgGains::valid() const {
  if (!(std::isfinite(alpha) && std::isfinite(beta) && std::isfinite(gamma) && alpha > 0 &&
        alpha <= 1 && beta > 0 && gamma >= 0))
    return false;
  // The estimate error e' = (I - K H) F e at a unit interval (the interval scales out):
  // F the constant-acceleration transition, K = (alpha, beta, 2 gamma), H = (1, 0, 0).
  Eigen::Matrix3d f;
  f << 1, 1, 0.5,  //
      0, 1, 1,     //
      0, 0, 1;
  const Eigen::Vector3d k(alpha, beta, 2.0 * gamma);
  Eigen::RowVector3d h(1, 0, 0);
  const Eigen::Matrix3d m = (Eigen::Matrix3d::Identity() - k * h) * f;
  const Eigen::EigenSolver<Eigen::Matrix3d> es(m, false);
  return es.eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

namespace {

kin::Mat3 reorthonormalize(const kin::Mat3& r) {
  // One Newton step towards the nearest rotation: R (3 I - R^T R) / 2. The filter composes
  // exact rotations, so this only removes rounding.
  return 0.5 * r * (3.0 * kin::Mat3::Identity() - r.transpose() * r);
}

bool finite(const PoseEstimate& e) {
  return e.position_lab.allFinite() && e.velocity_lab.allFinite() &&
         e.acceleration_lab.allFinite() && e.lab_from_tool.allFinite() &&
         e.angular_velocity_lab.allFinite() && e.angular_acceleration_lab.allFinite();
}

}  // namespace

namespace {

/// The start of a track (Brookner, "Tracking and Kalman Filtering Made Easy", 1998, 1.3 and
/// Table 6.3-1): the expanding-memory (least-squares) gains of a second-degree filter for the
/// n-th measurement, n = 0, 1, 2, ..., while they exceed the fading-memory ones; the filter then
/// goes on with those. Fixed gains from the third sample left the velocity and acceleration
/// to converge for several samples, a transient of 0.07 deg at the start of TR394's circle.
/// The third sample (n = 2) gets 1, 3/2, 1/2: a quadratic through three samples.
AbgGains start_of_track(const AbgGains& fading, std::uint64_t n) {
  const double d = static_cast<double>(n);
  const double den = (d + 1.0) * (d + 2.0) * (d + 3.0);
  const AbgGains expanding{3.0 * (3.0 * d * d + 3.0 * d + 2.0) / den, 18.0 * (2.0 * d + 1.0) / den,
                           30.0 / den};
  return expanding.alpha > fading.alpha ? expanding : fading;
}

/// The position step of both filters: predict over dt, then correct by the residual.
/// Returns the residual.
kin::Vec3 correct_position(const AbgGains& g, double dt, const kin::Vec3& p, kin::Vec3& x,
                           kin::Vec3& v, kin::Vec3& a) {
  const kin::Vec3 x_pred = x + v * dt + 0.5 * dt * dt * a;
  const kin::Vec3 v_pred = v + a * dt;
  const kin::Vec3 res = p - x_pred;
  x = x_pred + g.alpha * res;
  v = v_pred + (g.beta / dt) * res;
  a += (2.0 * g.gamma / (dt * dt)) * res;
  return res;
}

}  // namespace

void PoseFilter::correct(Track& track, double dt, const kin::Vec3& p, const kin::Mat3& r,
                         const AbgGains& position, const AbgGains& rotation, double memory) const {
  PoseEstimate& s = track.estimate;
  // Position.
  {
    const kin::Vec3 res = correct_position(start_of_track(position, count_), dt, p, s.position_lab,
                                           s.velocity_lab, s.acceleration_lab);
    track.position_score = memory * track.position_score + (1.0 - memory) * res.squaredNorm();
  }
  // Orientation, on the tangent space at the prediction.
  {
    const AbgGains g = start_of_track(rotation, count_);
    const kin::Mat3 r_pred =
        so3_exp(s.angular_velocity_lab * dt + 0.5 * dt * dt * s.angular_acceleration_lab) *
        s.lab_from_tool;
    const kin::Vec3 w_pred = s.angular_velocity_lab + s.angular_acceleration_lab * dt;
    const kin::Vec3 res = so3_log(r * r_pred.transpose());
    s.lab_from_tool = reorthonormalize(so3_exp(g.alpha * res) * r_pred);
    s.angular_velocity_lab = w_pred + (g.beta / dt) * res;
    s.angular_acceleration_lab += (2.0 * g.gamma / (dt * dt)) * res;
    track.rotation_score = memory * track.rotation_score + (1.0 - memory) * res.squaredNorm();
  }
}

void PoseFilter::set_maneuver(const ManeuverGains& maneuver) {
  if (maneuver.enabled && !maneuver_.enabled) fast_ = steady_;
  maneuver_ = maneuver;
  if (!maneuver_.enabled) use_fast_position_ = use_fast_rotation_ = false;
}

PointGains PointGains::fading_memory(double theta, int degree) {
  if (degree != 3) return PointGains{AbgGains::fading_memory(theta), 0.0};
  const double u = 1.0 - theta, t2 = theta * theta;
  return PointGains{AbgGains{1.0 - t2 * t2, u * u * (11.0 * t2 + 14.0 * theta + 11.0) / 6.0,
                             u * u * u * (1.0 + theta)},
                    u * u * u * u};
}

bool PointGains::valid() const {
  if (delta == 0) return abg.valid();
  if (!(std::isfinite(abg.alpha) && std::isfinite(abg.beta) && std::isfinite(abg.gamma) &&
        std::isfinite(delta) && abg.alpha > 0 && abg.alpha <= 1 && abg.beta > 0 && abg.gamma >= 0 &&
        delta > 0))
    return false;
  // As AbgGains::valid, with the constant-jerk transition.
  Eigen::Matrix4d f;
  f << 1, 1, 0.5, 1.0 / 6.0,  //
      0, 1, 1, 0.5,           //
      0, 0, 1, 1,             //
      0, 0, 0, 1;
  const Eigen::Vector4d k(abg.alpha, abg.beta, 2.0 * abg.gamma, delta);
  Eigen::RowVector4d h(1, 0, 0, 0);
  const Eigen::Matrix4d m = (Eigen::Matrix4d::Identity() - k * h) * f;
  const Eigen::EigenSolver<Eigen::Matrix4d> es(m, false);
  return es.eigenvalues().cwiseAbs().maxCoeff() < 1.0;
}

bool PointFilter::update(double t_s, const kin::Vec3& p) {
  if (!std::isfinite(t_s) || !p.allFinite()) return false;
  if (count_ > 0 && !(t_s - state_.t_s >= kMinUpdateIntervalS)) return false;
  PointEstimate& s = state_;
  const double dt = t_s - s.t_s;
  if (count_ == 0) {
    s = PointEstimate{t_s, p, kin::Vec3::Zero(), kin::Vec3::Zero(), kin::Vec3::Zero()};
  } else if (count_ == 1) {
    s.velocity_lab = (p - s.position_lab) / dt;
    s.position_lab = p;
  } else {
    const AbgGains g = start_of_track(gains_.abg, count_);
    // The jerk joins once the start of track's expanding-memory gains have faded to these.
    const bool jerk = gains_.delta > 0 && g == gains_.abg;
    if (!jerk) {
      correct_position(g, dt, p, s.position_lab, s.velocity_lab, s.acceleration_lab);
    } else {
      const double dt2 = dt * dt, dt3 = dt2 * dt;
      const kin::Vec3 x_pred = s.position_lab + s.velocity_lab * dt +
                               0.5 * dt2 * s.acceleration_lab + dt3 / 6.0 * s.jerk_lab;
      const kin::Vec3 v_pred = s.velocity_lab + s.acceleration_lab * dt + 0.5 * dt2 * s.jerk_lab;
      const kin::Vec3 a_pred = s.acceleration_lab + s.jerk_lab * dt;
      const kin::Vec3 res = p - x_pred;
      s.position_lab = x_pred + g.alpha * res;
      s.velocity_lab = v_pred + (g.beta / dt) * res;
      s.acceleration_lab = a_pred + (2.0 * g.gamma / dt2) * res;
      s.jerk_lab += (gains_.delta / dt3) * res;
    }
  }
  s.t_s = t_s;
  ++count_;
  if (!(s.position_lab.allFinite() && s.velocity_lab.allFinite() &&
        s.acceleration_lab.allFinite() && s.jerk_lab.allFinite())) {
    count_ = 0;
    return update(t_s, p);
  }
  return true;
}

PointEstimate PointFilter::predict(double t_s) const {
  PointEstimate e = state_;
  const double dt = t_s - state_.t_s, dt2 = dt * dt;
  e.t_s = t_s;
  e.position_lab += state_.velocity_lab * dt + 0.5 * dt2 * state_.acceleration_lab +
                    dt2 * dt / 6.0 * state_.jerk_lab;
  e.velocity_lab += state_.acceleration_lab * dt + 0.5 * dt2 * state_.jerk_lab;
  e.acceleration_lab += state_.jerk_lab * dt;
  return e;
}

bool PoseFilter::update(double t_s, const kin::Vec3& p, const kin::Mat3& r) {
  if (!std::isfinite(t_s) || !p.allFinite() || !r.allFinite()) return false;
  if (count_ > 0 && !(t_s - state_.t_s >= kMinUpdateIntervalS)) return false;
  PoseEstimate& s = steady_.estimate;
  if (count_ == 0) {
    steady_ = Track{};
    s.t_s = t_s;
    s.position_lab = p;
    s.lab_from_tool = r;
    fast_ = steady_;
    state_ = s;
    count_ = 1;
    return true;
  }
  const double dt = t_s - s.t_s;
  if (count_ == 1) {
    s.velocity_lab = (p - s.position_lab) / dt;
    s.angular_velocity_lab = so3_log(r * s.lab_from_tool.transpose()) / dt;
    s.t_s = t_s;
    s.position_lab = p;
    s.lab_from_tool = r;
    fast_ = steady_;
    state_ = s;
    count_ = 2;
    return true;
  }
  // Both filters see every sample; the scores only decide which one's estimate is used, so the
  // memory is that of the maneuver filter's setting even for the steady one.
  const double memory = maneuver_.enabled ? maneuver_.memory : 0.0;
  correct(steady_, dt, p, r, position_gains_, rotation_gains_, memory);
  s.t_s = t_s;
  state_ = s;
  if (maneuver_.enabled) {
    correct(fast_, dt, p, r, maneuver_.position, maneuver_.rotation, memory);
    fast_.estimate.t_s = t_s;
    // The start of a track gives both the same gains: their scores tie, and a tie is steady's.
    use_fast_position_ = fast_.position_score < steady_.position_score;
    use_fast_rotation_ = fast_.rotation_score < steady_.rotation_score;
    const PoseEstimate& f = fast_.estimate;
    if (use_fast_position_) {
      state_.position_lab = f.position_lab;
      state_.velocity_lab = f.velocity_lab;
      state_.acceleration_lab = f.acceleration_lab;
    }
    if (use_fast_rotation_) {
      state_.lab_from_tool = f.lab_from_tool;
      state_.angular_velocity_lab = f.angular_velocity_lab;
      state_.angular_acceleration_lab = f.angular_acceleration_lab;
    }
  }
  ++count_;
  if (!finite(steady_.estimate) || !finite(fast_.estimate)) {
    count_ = 0;
    return update(t_s, p, r);
  }
  return true;
}

PoseEstimate PoseFilter::predict(double t_s) const {
  PoseEstimate e = state_;
  const double dt = t_s - state_.t_s;
  e.t_s = t_s;
  e.position_lab += state_.velocity_lab * dt + 0.5 * dt * dt * state_.acceleration_lab;
  e.velocity_lab += state_.acceleration_lab * dt;
  e.lab_from_tool =
      so3_exp(state_.angular_velocity_lab * dt + 0.5 * dt * dt * state_.angular_acceleration_lab) *
      state_.lab_from_tool;
  e.angular_velocity_lab += state_.angular_acceleration_lab * dt;
  return e;
}

}  // namespace gazed::control
