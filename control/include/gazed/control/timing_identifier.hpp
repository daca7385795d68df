#pragma once
// The loop's timing, identified online (issue 16; docs/stabilization.md "Timing, learned"):
// per axis, the dead time d from a velocity command's execution at the controller (its reply's
// dating, drivers/controller_timing.hpp) to the axis starting to follow it, and the time
// constant tau of the first-order lag it follows with (PROTOCOLS.md "Motor controller").
// Pure: events with their times in, estimates out; no allocation after construction.
//
// The model. With velocity steps dv_j executed at e_j, the axis's velocity is
//   v(t) = v_base + sum_j dv_j g(t - e_j - d),  g(s) = 1 - e^(-s/tau) for s > 0, else 0,
// and its angle moves between two read-backs (a, b] by
//   dtheta(d, tau) = v_base (b - a) + sum_j dv_j [G(b - e_j - d) - G(a - e_j - d)],
//   G(s) = s - tau (1 - e^(-s/tau)) for s > 0, else 0.
// Each pair of consecutive read-backs is one measurement of dtheta; the estimate (d, tau) is
// a recursive least-squares fit of it (linearised at the present estimate: an extended Kalman
// filter on two constants), with
//  - forgetting: the information decays with time constant memory_s and the values may walk
//    by drift_per_sqrt_s, but only when a measurement comes (no excitation, no forgetting: the
//    estimate and its uncertainty stay);
//  - no update without excitation: a measurement whose sensitivity to (d, tau) could not move
//    the prior by one noise sigma is skipped;
//  - robustness: a measurement more than outlier_sigma off its prediction is refused (three in a
//    row: the read-backs jumped, the newest is the new reference); between huber_sigma and
//    that, it is weighted down (Huber);
//  - bounds: the estimate never leaves [min, max]; the uncertainty never exceeds the prior's;
//  - a rate limit: what is published (used) moves towards the estimate at most max_rate s/s.
// On smooth motion (the circle) d and tau act alike to first order: only their sum, the
// effective delay, is determined, and the estimate moves along the prior's split; its
// uncertainty (sigma_delay_s) is what `confident` judges. Steps and a chirp (gazectl identify)
// tell them apart.
//
// AimLagMeter: how far the head runs behind the aim, as the fit: at each read-back the
// error (aim there minus the angle read) against the aim's rate, least squares with an
// intercept, exponentially weighted over window_s.

#include "gazed/control/ring_buffer.hpp"

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

namespace gazed::control {

struct TimingIdentifierConfig {
  double prior_dead_time_s = 0;                         ///< motors.dead_time_ms
  double prior_lag_s = 0.020;                           ///< motors.delay_ms
  double min_dead_time_s = 0, max_dead_time_s = 0.060;  ///< motors.dead_time_range_ms
  double min_lag_s = 0.002, max_lag_s = 0.080;          ///< motors.lag_range_ms
  // Not parameters: properties of the data (PROTOCOLS.md) and of the fit, named here.
  double prior_sigma_dead_time_s = 0.015;
  double prior_sigma_lag_s = 0.015;
  double memory_s = 30;              ///< forgetting time constant
  double drift_per_sqrt_s = 0.0003;  ///< the values' random walk, s per sqrt(s)
  double max_rate = 0.004;           ///< s per s, of what is published
  double readback_resolution_rad = 0.001 * 0.017453292519943295;  ///< P's 0.001°
  double readback_time_sigma_s = 0.0005;  ///< how well a read-back's moment is known
  double confident_sigma_s = 0.002;       ///< on the effective delay d + tau
  double outlier_sigma = 5;
  double huber_sigma = 2.5;
  double max_interval_s = 1.0;  ///< read-backs further apart are not compared
  double quiet_after_stop_s = 1.0;
};

struct TimingEstimate {
  double dead_time_s = 0;  ///< published (rate-limited)
  double lag_s = 0;
  double sigma_dead_time_s = 0;
  double sigma_lag_s = 0;
  double sigma_delay_s = 0;  ///< of d + tau
  bool confident = false;
  std::uint64_t updates = 0;    ///< measurements taken
  std::uint64_t unexcited = 0;  ///< skipped: no excitation
  std::uint64_t outliers = 0;   ///< refused
};

class AxisTimingIdentifier {
 public:
  explicit AxisTimingIdentifier(const TimingIdentifierConfig& config = {});
  /// New prior, bounds or constants (a reload): the estimate is kept, clamped to the bounds.
  void configure(const TimingIdentifierConfig& config);
  /// Forgets the command history (the axis was slewed or set): at t_s at rest.
  void restart(double t_s);
  /// The controller ran a velocity command at t_s (rad/s).
  void executed(double t_s, double velocity_rad_s);
  /// The controller stopped the axis at t_s (S or FAULT): quiet for a while.
  void stopped(double t_s);
  /// An angle read back, measured at t_s.
  void readback(double t_s, double angle_rad);
  const TimingEstimate& estimate() const { return published_; }
  /// The estimate before the rate limit.
  double raw_dead_time_s() const { return theta_(0); }
  double raw_lag_s() const { return theta_(1); }
  /// What the model says the angle moves over (a, b] for (d, tau): for the tests.
  double increment(double a_s, double b_s, double dead_s, double lag_s) const;

 private:
  struct Step {
    double t_s;
    double dv;
  };
  void fold_before(double t_s);
  void publish(double t_s);

  TimingIdentifierConfig config_;
  static constexpr std::size_t kSteps = 96;
  const Step& step(std::size_t i) const { return steps_[(first_ + i) % kSteps]; }
  std::array<Step, kSteps> steps_{};  // oldest at first_, count_ of them
  std::size_t first_ = 0, count_ = 0;
  double base_ = 0;  // the settled velocity before the oldest step held
  double command_ = 0;
  bool have_ref_ = false;
  double ref_t_ = 0, ref_angle_ = 0;
  double quiet_until_ = -1e300;
  int outliers_in_row_ = 0;
  Eigen::Vector2d theta_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p_ = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d p0_ = Eigen::Matrix2d::Zero();
  double published_t_ = 0;
  bool published_once_ = false;
  TimingEstimate published_;
};

class AimLagMeter {
 public:
  explicit AimLagMeter(double window_s = 10.0) : window_s_(window_s) {}
  /// The aim the stabilizer wanted at t_s (rad).
  void aim(double t_s, double aim_rad);
  /// An angle read back at t_s.
  void readback(double t_s, double angle_rad);
  /// The head's lag behind the aim, s (NaN until the fit is determined).
  double lag_s() const;
  /// Samples in the fit.
  std::uint64_t samples() const { return n_; }
  void clear();

 private:
  struct Aim {
    double t_s, aim;
  };
  double window_s_;
  RingBuffer<Aim> aims_{32};
  double last_t_ = 0;
  double w_ = 0, r_ = 0, e_ = 0, rr_ = 0, re_ = 0;
  std::uint64_t n_ = 0;
};

/// The three axes' identifiers and lag meters (tilt, left, right).
struct TimingLearner {
  std::array<AxisTimingIdentifier, 3> axes;
  std::array<AimLagMeter, 3> lag_behind_aim;
  void configure(const TimingIdentifierConfig& c) {
    for (AxisTimingIdentifier& a : axes) a.configure(c);
  }
};

}  // namespace gazed::control
