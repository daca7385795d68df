#include "gazed/control/timing_identifier.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::control {

namespace {

/// The angle a unit velocity step moves by s after it takes effect, through the lag tau.
double step_angle(double s, double tau) {
  if (s <= 0) return 0;
  if (tau <= 0) return s;
  return s - tau * -std::expm1(-s / tau);
}

}  // namespace

AxisTimingIdentifier::AxisTimingIdentifier(const TimingIdentifierConfig& config) {
  configure(config);
  theta_ << std::clamp(config.prior_dead_time_s, config.min_dead_time_s, config.max_dead_time_s),
      std::clamp(config.prior_lag_s, config.min_lag_s, config.max_lag_s);
  p_ = p0_;
  published_.dead_time_s = theta_(0);
  published_.lag_s = theta_(1);
  publish(0);
}

void AxisTimingIdentifier::configure(const TimingIdentifierConfig& config) {
  const bool prior_changed = config.prior_dead_time_s != config_.prior_dead_time_s ||
                             config.prior_lag_s != config_.prior_lag_s;
  config_ = config;
  p0_.setZero();
  p0_(0, 0) = config.prior_sigma_dead_time_s * config.prior_sigma_dead_time_s;
  p0_(1, 1) = config.prior_sigma_lag_s * config.prior_sigma_lag_s;
  if (prior_changed && published_.updates == 0) {
    // Nothing learned yet: the new prior is the estimate.
    theta_ << config.prior_dead_time_s, config.prior_lag_s;
    published_.dead_time_s = config.prior_dead_time_s;
    published_.lag_s = config.prior_lag_s;
  }
  theta_(0) = std::clamp(theta_(0), config.min_dead_time_s, config.max_dead_time_s);
  theta_(1) = std::clamp(theta_(1), config.min_lag_s, config.max_lag_s);
  published_.dead_time_s =
      std::clamp(published_.dead_time_s, config.min_dead_time_s, config.max_dead_time_s);
  published_.lag_s = std::clamp(published_.lag_s, config.min_lag_s, config.max_lag_s);
  publish(published_t_);
}

void AxisTimingIdentifier::restart(double t_s) {
  first_ = count_ = 0;
  base_ = command_ = 0;
  have_ref_ = false;
  outliers_in_row_ = 0;
  quiet_until_ = t_s;
}

void AxisTimingIdentifier::executed(double t_s, double velocity_rad_s) {
  if (!std::isfinite(t_s) || !std::isfinite(velocity_rad_s)) return;
  const double dv = velocity_rad_s - command_;
  command_ = velocity_rad_s;
  if (dv == 0) return;  // the same velocity again (a duplicate answer): no step
  // A reply dated before the last step (misdated): taken as at that step.
  const double t = count_ > 0 ? std::max(t_s, step(count_ - 1).t_s) : t_s;
  if (count_ == kSteps) {
    base_ += steps_[first_].dv;  // the oldest is taken as settled
    first_ = (first_ + 1) % kSteps;
    --count_;
  }
  steps_[(first_ + count_) % kSteps] = Step{t, dv};
  ++count_;
}

void AxisTimingIdentifier::stopped(double t_s) {
  executed(t_s, 0.0);
  have_ref_ = false;
  quiet_until_ = t_s + config_.quiet_after_stop_s;
}

double AxisTimingIdentifier::increment(double a, double b, double d, double tau) const {
  double sum = base_ * (b - a);
  for (std::size_t i = 0; i < count_; ++i) {
    const Step& s = step(i);
    sum += s.dv * (step_angle(b - s.t_s - d, tau) - step_angle(a - s.t_s - d, tau));
  }
  return sum;
}

void AxisTimingIdentifier::fold_before(double a_s) {
  // A step that took effect long enough before a moves the angle over (a, b] as if settled.
  const double settled = config_.max_dead_time_s + 10.0 * config_.max_lag_s;
  while (count_ > 0 && a_s - steps_[first_].t_s > settled) {
    base_ += steps_[first_].dv;
    first_ = (first_ + 1) % kSteps;
    --count_;
  }
}

void AxisTimingIdentifier::readback(double t_s, double angle_rad) {
  if (!std::isfinite(t_s) || !std::isfinite(angle_rad)) return;
  if (have_ref_ && !(t_s > ref_t_)) return;  // not newer: nothing to compare
  const bool compare = have_ref_ && t_s >= quiet_until_ && t_s - ref_t_ <= config_.max_interval_s;
  if (!compare) {
    have_ref_ = true;
    ref_t_ = t_s;
    ref_angle_ = angle_rad;
    return;
  }
  const double a = ref_t_, b = t_s;
  fold_before(a);
  const double d = theta_(0), tau = theta_(1);
  const double h = 0.0005;
  const double m0 = increment(a, b, d, tau);
  Eigen::Vector2d j;
  j(0) = (increment(a, b, d + h, tau) - increment(a, b, d - h, tau)) / (2 * h);
  j(1) = tau > h ? (increment(a, b, d, tau + h) - increment(a, b, d, tau - h)) / (2 * h)
                 : (increment(a, b, d, tau + h) - m0) / h;
  const double r = (angle_rad - ref_angle_) - m0;
  // The noise of two rounded read-backs and of their moments.
  const double q = config_.readback_resolution_rad;
  const double va = std::fabs(command_), st = config_.readback_time_sigma_s;
  const double noise = q * q / 6.0 + 2.0 * va * va * st * st;
  const double prior_info = j.dot(p0_ * j);
  if (prior_info < noise) {
    ++published_.unexcited;  // no excitation: nothing learned, nothing forgotten
    ref_t_ = t_s;
    ref_angle_ = angle_rad;
    return;
  }
  const double s = noise + j.dot(p_ * j);
  const double nu = r / std::sqrt(s);
  if (std::fabs(nu) > config_.outlier_sigma) {
    ++published_.outliers;
    // Three in a row: the read-backs moved for good (re-zeroed, slipped): the newest is the
    // reference from now on. Until then the last good one stays the reference.
    if (++outliers_in_row_ >= 3) {
      outliers_in_row_ = 0;
      ref_t_ = t_s;
      ref_angle_ = angle_rad;
    }
    return;
  }
  outliers_in_row_ = 0;
  const double w = std::fabs(nu) > config_.huber_sigma ? config_.huber_sigma / std::fabs(nu) : 1.0;
  // Forgetting, then the uncertainty capped at the prior's.
  p_ /= std::exp(-(b - a) / config_.memory_s);
  // And the drift (a motor warming up): a random walk of drift_per_sqrt_s in the effective
  // delay d + tau, shared by both (a tenth of it apart): smooth motion determines only the sum,
  // and a walk of their split would have it wander where no data says otherwise.
  const double walk = config_.drift_per_sqrt_s * config_.drift_per_sqrt_s * (b - a);
  p_ += 0.25 * walk * Eigen::Matrix2d::Ones();
  p_.diagonal().array() += 0.01 * walk;
  for (int i = 0; i < 2; ++i) {
    if (p_(i, i) > p0_(i, i)) {
      const double k = std::sqrt(p0_(i, i) / p_(i, i));
      p_.row(i) *= k;
      p_.col(i) *= k;
    }
  }
  // The update; one that would take a value out of its bounds is made with that value held
  // at the bound (the fit constrained there), so that the uncertainty stays the fit's.
  const Eigen::Vector2d lo(config_.min_dead_time_s, config_.min_lag_s);
  const Eigen::Vector2d hi(config_.max_dead_time_s, config_.max_lag_s);
  const Eigen::Vector2d pj = p_ * j;
  const Eigen::Vector2d gain = pj / (noise / w + j.dot(pj));
  const Eigen::Vector2d next = theta_ + gain * r;
  int held = -1;
  for (int i = 0; i < 2 && held < 0; ++i)
    if (next(i) < lo(i) || next(i) > hi(i)) held = i;
  if (held < 0) {
    theta_ = next;
    p_ -= gain * pj.transpose();
  } else {
    // Held at the bound: only the other value moves, on the residual left there.
    const int o = 1 - held;
    const double at_bound = std::clamp(next(held), lo(held), hi(held));
    const double r_left = r - j(held) * (at_bound - theta_(held));
    theta_(held) = at_bound;
    const double s_o = noise / w + p_(o, o) * j(o) * j(o);
    theta_(o) += p_(o, o) * j(o) * r_left / s_o;
    p_(o, o) -= p_(o, o) * p_(o, o) * j(o) * j(o) / s_o;
    p_(0, 1) = p_(1, 0) = 0;  // the held value is the bound's, not the fit's: no correlation
  }
  theta_ = theta_.cwiseMax(lo).cwiseMin(hi);
  p_ = 0.5 * (p_ + p_.transpose());
  ++published_.updates;
  ref_t_ = t_s;
  ref_angle_ = angle_rad;
  publish(t_s);
}

void AxisTimingIdentifier::publish(double t_s) {
  // The rate limit: what is used moves at most max_rate per second towards the estimate.
  const double dt = published_once_ ? std::max(0.0, t_s - published_t_) : 0.0;
  const double step = config_.max_rate * dt;
  auto towards = [step](double from, double to) {
    return from + std::clamp(to - from, -step, step);
  };
  if (published_once_) {
    published_.dead_time_s = towards(published_.dead_time_s, theta_(0));
    published_.lag_s = towards(published_.lag_s, theta_(1));
  }
  published_t_ = t_s;
  published_once_ = true;
  published_.sigma_dead_time_s = std::sqrt(std::max(0.0, p_(0, 0)));
  published_.sigma_lag_s = std::sqrt(std::max(0.0, p_(1, 1)));
  published_.sigma_delay_s = std::sqrt(std::max(0.0, p_.sum()));
  // Confident: the effective delay known to confident_sigma_s. What is used is the published
  // value, which starts at the prior (the configured values) and moves at the limited rate.
  published_.confident =
      published_.updates > 0 && published_.sigma_delay_s <= config_.confident_sigma_s;
}

// --- AimLagMeter -------------------------------------------------------------------------------

void AimLagMeter::aim(double t_s, double aim_rad) {
  if (!std::isfinite(t_s) || !std::isfinite(aim_rad)) return;
  if (!aims_.empty() && !(t_s > aims_.back().t_s)) return;
  aims_.push(Aim{t_s, aim_rad});
}

void AimLagMeter::readback(double t_s, double angle_rad) {
  if (!std::isfinite(t_s) || !std::isfinite(angle_rad)) return;
  // The two aims around t_s, close together (a gap in the aims says nothing of the rate).
  for (std::size_t age = 0; age + 1 < aims_.size(); ++age) {
    const Aim& hi = aims_.back(age);
    const Aim& lo = aims_.back(age + 1);
    if (lo.t_s > t_s) continue;
    if (hi.t_s < t_s || hi.t_s - lo.t_s > 0.25) return;
    const double rate = (hi.aim - lo.aim) / (hi.t_s - lo.t_s);
    const double error = lo.aim + rate * (t_s - lo.t_s) - angle_rad;
    const double k = n_ > 0 ? std::exp(-std::max(0.0, t_s - last_t_) / window_s_) : 0.0;
    w_ = k * w_ + 1;
    r_ = k * r_ + rate;
    e_ = k * e_ + error;
    rr_ = k * rr_ + rate * rate;
    re_ = k * re_ + rate * error;
    last_t_ = t_s;
    ++n_;
    return;
  }
}

double AimLagMeter::lag_s() const {
  const double det = w_ * rr_ - r_ * r_;
  // Determined: enough samples and the rate varied (1e-8 (rad/s)^2 per sample, 0.006°/s).
  if (n_ < 8 || !(det > 1e-8 * w_ * w_)) return std::numeric_limits<double>::quiet_NaN();
  return (w_ * re_ - r_ * e_) / det;
}

void AimLagMeter::clear() {
  aims_.clear();
  w_ = r_ = e_ = rr_ = re_ = 0;
  n_ = 0;
}

}  // namespace gazed::control
