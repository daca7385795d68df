#pragma once
// Per-axis limits on what the stabilizer commands: an angle range it never leaves, a velocity
// bound and an acceleration bound (the change of commanded velocity per second). Approaching
// an end of the range, the allowed speed towards it shrinks so that the axis can still stop
// inside: the controller itself would stop the axis hard at its own limit (PROTOCOLS.md).

#include "gazed/control/not_set.hpp"

namespace gazed::control {

/// Unset bounds are NaN (not_set.hpp), which valid() refuses: gazed's come from motors.limits
/// and stabilization.range_margin_deg of config's parameter table.
struct AxisLimits {
  double min_rad = kNotSet;
  double max_rad = kNotSet;
  double max_velocity_rad_s = kNotSet;
  double max_acceleration_rad_s2 = kNotSet;
  bool valid() const;
};

/// The largest speed v from which an axis `distance_rad` from a limit can still stop short of
/// it, when it keeps going for `reaction_s` before slowing at `deceleration_rad_s2`:
/// v reaction + v^2 / (2 a) <= distance. Zero for distance <= 0.
double stopping_speed(double distance_rad, double deceleration_rad_s2, double reaction_s);

struct LimitedVelocity {
  double velocity_rad_s = 0;
  bool limited = false;        ///< some bound changed the desired velocity
  bool range_limited = false;  ///< the range approach did (round such a velocity towards zero)
};

/// Where the axis is and how it moves at the moment the command takes effect.
struct AxisMotion {
  double angle_rad = 0;
  double velocity_rad_s = 0;  ///< the actual velocity (it lags the command)
};

/// Applies, in order: the range approach, the acceleration bound against `previous_rad_s`
/// commanded `since_previous_s` ago, and the velocity bound. The range approach allows for the
/// travel the lag still owes (velocity * lag_s) and for `reaction_s` of motion before a slower
/// command takes hold. A desired velocity that is not finite is taken as zero. The result is
/// finite and within +-max_velocity.
LimitedVelocity limit_velocity(double desired_rad_s, const AxisLimits& limits, const AxisMotion& motion,
                               double lag_s, double reaction_s, double previous_rad_s,
                               double since_previous_s);

}  // namespace gazed::control
