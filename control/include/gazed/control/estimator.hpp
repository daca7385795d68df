#pragma once
// Alpha-beta-gamma estimation of the head pose and its rates (TR394 8 plans alpha-beta(-gamma)
// filters after Bar-Shalom and Fortmann for this; Brookner's "critically damped" g-h-k form).
//
// Position: per LAB axis, state (p, v, a). Orientation: the rotation R = lab_from_tool with the
// LAB angular velocity w and acceleration, the residual taken as the rotation vector
// log(R_measured R_predicted^T), so that no Euler angle (and no O/T wrap or A = -90°
// degeneracy, ERRATA 3) ever enters the filter. Samples may come at any interval:
//
//   predict  x- = x + v dt + a dt^2/2,  v- = v + a dt,  a- = a
//   correct  r = z - x-;  x = x- + alpha r;  v = v- + beta r / dt;  a = a- + 2 gamma r / dt^2

#include "gazed/control/not_set.hpp"
#include "gazed/kinematics/transform.hpp"

#include <cstddef>

namespace gazed::control {

/// Unset gains are NaN (not_set.hpp): gazed's are stabilization.predictive.* of config's
/// parameter table.
struct AbgGains {
  double alpha = kNotSet;
  double beta = kNotSet;
  double gamma = kNotSet;
  /// The critically damped (fading-memory) gains of discount theta in [0, 1): alpha = 1 - th^3,
  /// beta = 1.5 (1 - th)^2 (1 + th), gamma = 0.5 (1 - th)^3. Larger theta: more smoothing, more
  /// lag.
  static AbgGains fading_memory(double theta);
  /// Finite, alpha in (0, 1], beta > 0, gamma >= 0, and a stable filter: every eigenvalue of
  /// the error transition (I - K H) F at a constant interval inside the unit circle.
  bool valid() const;
  bool operator==(const AbgGains&) const = default;
};

/// A second filter on the same samples for when the arm changes its motion (Bar-Shalom and
/// Fortmann's "maneuvering target"): a start from rest, a sweep's turn, a stop. The fading-memory
/// gains that smooth VAL's rounding and a late host's stamps best (theta 0.6) lag such a change
/// by several samples: 0.098 deg at the start of TR394's circle where a faster filter (theta
/// 0.35) lags 0.053 deg, but the faster one is the noisier on a steady motion. Both run; the
/// estimate of each part (position, orientation) is the one of the filter whose one-step
/// predictions were the closer to the samples lately: the score is the mean squared residual
/// with this memory, s = memory s + (1 - memory) |r|^2. Nothing to tune on a line's noise: the
/// residuals say which filter is right.
struct ManeuverGains {
  bool enabled = false;
  AbgGains position;
  AbgGains rotation;
  double memory = kNotSet;  ///< in [0, 1)
  bool operator==(const ManeuverGains&) const = default;
};

/// The estimated pose and its rates at a time.
struct PoseEstimate {
  double t_s = 0;
  kin::Vec3 position_lab = kin::Vec3::Zero();      ///< mm
  kin::Vec3 velocity_lab = kin::Vec3::Zero();      ///< mm/s
  kin::Vec3 acceleration_lab = kin::Vec3::Zero();  ///< mm/s^2
  kin::Mat3 lab_from_tool = kin::Mat3::Identity();
  kin::Vec3 angular_velocity_lab = kin::Vec3::Zero();      ///< rad/s, R' = [w]x R
  kin::Vec3 angular_acceleration_lab = kin::Vec3::Zero();  ///< rad/s^2
};

/// Two stamps closer than this carry no velocity, only the noise of the stamps and of VAL's
/// decimals: the gains' beta/dt and gamma/dt^2 would turn that noise into rates of 10^6 and
/// more (a busy host reads several frames in one chunk). 1 ms is 40 times less than one frame
/// at 9600 baud (PROTOCOLS.md) and a tenth of the interval of the fastest pty feeds tested.
inline constexpr double kMinUpdateIntervalS = 1e-3;

/// A point's estimated position and rates at a time (PointFilter).
struct PointEstimate {
  double t_s = 0;
  kin::Vec3 position_lab = kin::Vec3::Zero();      ///< mm
  kin::Vec3 velocity_lab = kin::Vec3::Zero();      ///< mm/s
  kin::Vec3 acceleration_lab = kin::Vec3::Zero();  ///< mm/s^2
  kin::Vec3 jerk_lab = kin::Vec3::Zero();          ///< mm/s^3 (a third-degree filter)
};

/// The gains of PointFilter: PoseFilter's alpha, beta, gamma and, for a third-degree
/// (constant-jerk) filter, delta on the jerk: j += delta r / dt^3 (0: second degree).
struct PointGains {
  AbgGains abg;
  double delta = 0;
  /// The critically damped gains of discount theta: degree 2 as AbgGains::fading_memory;
  /// degree 3 every eigenvalue of the error transition at theta (derived in
  /// docs/stabilization.md "Tracked targets"): alpha = 1 - th^4,
  /// beta = (1 - th)^2 (11 th^2 + 14 th + 11) / 6, gamma = (1 - th)^3 (1 + th), delta = (1 - th)^4.
  static PointGains fading_memory(double theta, int degree);
  bool valid() const;
};

/// The position half of PoseFilter alone, for a point that moves on its own (a tracked target,
/// control/target_tracker.hpp): the same fading-memory form, start of track and intervals, of
/// degree 2 (alpha-beta-gamma) or 3 (a constant-jerk model: a pendulum's swing is followed
/// without the lag a constant-acceleration model has on it).
class PointFilter {
 public:
  explicit PointFilter(const PointGains& gains) : gains_(gains) {}

  void reset() { count_ = 0; }
  /// As PoseFilter::update, for the position alone.
  bool update(double t_s, const kin::Vec3& position_lab);
  std::size_t count() const { return count_; }
  const PointEstimate& state() const { return state_; }
  /// The point extrapolated to t_s with constant acceleration (precondition count() > 0).
  PointEstimate predict(double t_s) const;
  void set_gains(const PointGains& gains) { gains_ = gains; }
  /// Replaces the estimate (its time, position and rates; the count stays): a change of the
  /// coordinates it is kept in.
  void replace_state(const PointEstimate& state) { state_ = state; }

 private:
  PointGains gains_;
  PointEstimate state_;
  std::size_t count_ = 0;
};

class PoseFilter {
 public:
  PoseFilter(const AbgGains& position, const AbgGains& rotation)
      : position_gains_(position), rotation_gains_(rotation) {}

  void reset() {
    count_ = 0;
    use_fast_position_ = use_fast_rotation_ = false;
  }
  /// Incorporates a pose measured at t_s. The first sample sets the pose (rates zero), the
  /// second the velocities by a two-point difference; filtering starts with the third.
  /// Returns false and changes nothing when t_s is not at least kMinUpdateIntervalS after the
  /// previous sample or a value is not finite. Should the state ever become non-finite (it
  /// cannot from finite inputs at those intervals, but nothing may hold the head forever),
  /// the filter starts afresh from this sample.
  bool update(double t_s, const kin::Vec3& position_lab, const kin::Mat3& lab_from_tool);

  std::size_t count() const { return count_; }
  const PoseEstimate& state() const { return state_; }
  /// The pose extrapolated to t_s with constant accelerations (precondition count() > 0).
  PoseEstimate predict(double t_s) const;

  void set_gains(const AbgGains& position, const AbgGains& rotation) {
    position_gains_ = position;
    rotation_gains_ = rotation;
  }
  /// Turns the maneuver filter on or off (ManeuverGains). Switched on, it starts from the
  /// present estimate with the present one's score.
  void set_maneuver(const ManeuverGains& maneuver);
  /// Whether the estimate's position and orientation are, since the last sample, the maneuver
  /// filter's.
  bool position_maneuvering() const { return use_fast_position_; }
  bool rotation_maneuvering() const { return use_fast_rotation_; }

 private:
  /// One filter's state and how well its last predictions met the samples.
  struct Track {
    PoseEstimate estimate;
    double position_score = 0;  ///< mm^2
    double rotation_score = 0;  ///< rad^2
  };
  void correct(Track& track, double dt, const kin::Vec3& p, const kin::Mat3& r,
               const AbgGains& position, const AbgGains& rotation, double memory) const;

  AbgGains position_gains_;
  AbgGains rotation_gains_;
  ManeuverGains maneuver_;
  Track steady_;
  Track fast_;
  bool use_fast_position_ = false;
  bool use_fast_rotation_ = false;
  PoseEstimate state_;
  std::size_t count_ = 0;
};

}  // namespace gazed::control
