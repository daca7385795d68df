#include "gazed/control/limits.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::control {

bool AxisLimits::valid() const {
  return std::isfinite(min_rad) && std::isfinite(max_rad) && min_rad < max_rad &&
         std::isfinite(max_velocity_rad_s) && max_velocity_rad_s > 0 &&
         std::isfinite(max_acceleration_rad_s2) && max_acceleration_rad_s2 > 0;
}

namespace {

/// min(v, stopping_speed(...)) for v > 0, computing the root only when it binds.
double cap_towards(double v, double distance, double a, double reaction, bool& capped) {
  const double r = std::max(0.0, reaction);
  if (distance > 0 && v * r + v * v / (2.0 * a) <= distance) return v;
  capped = true;
  return stopping_speed(distance, a, r);
}

}  // namespace

double stopping_speed(double distance_rad, double deceleration_rad_s2, double reaction_s) {
  if (!(distance_rad > 0)) return 0.0;
  const double a = deceleration_rad_s2, r = std::max(0.0, reaction_s);
  // v^2 / (2a) + v r - d = 0, the positive root.
  return a * (std::sqrt(r * r + 2.0 * distance_rad / a) - r);
}

LimitedVelocity limit_velocity(double desired, const AxisLimits& lim, const AxisMotion& motion,
                               double lag_s, double reaction_s, double previous, double since_previous_s) {
  LimitedVelocity out;
  double v = std::isfinite(desired) ? desired : 0.0;
  if (!std::isfinite(desired)) out.limited = true;
  const double angle = std::isfinite(motion.angle_rad) ? motion.angle_rad : 0.0;
  const double moving = std::isfinite(motion.velocity_rad_s) ? motion.velocity_rad_s : 0.0;
  const double lag = std::max(0.0, lag_s);
  // Range approach: only motion towards a limit is restricted. The lag still carries the axis
  // velocity * lag further whatever is commanded now.
  if (v > 0) {
    const double distance = lim.max_rad - angle - std::max(0.0, moving) * lag;
    v = cap_towards(v, distance, lim.max_acceleration_rad_s2, reaction_s, out.range_limited);
  } else if (v < 0) {
    const double distance = angle - lim.min_rad - std::max(0.0, -moving) * lag;
    v = -cap_towards(-v, distance, lim.max_acceleration_rad_s2, reaction_s, out.range_limited);
  }
  if (out.range_limited) out.limited = true;
  // Acceleration: the commanded velocity changes by at most a dt between commands.
  const double prev = std::isfinite(previous) ? previous : 0.0;
  const double dt = std::isfinite(since_previous_s) ? std::max(0.0, since_previous_s) : 0.0;
  const double step = lim.max_acceleration_rad_s2 * dt;
  if (v > prev + step) {
    v = prev + step;
    out.limited = true;
  } else if (v < prev - step) {
    v = prev - step;
    out.limited = true;
  }
  // Velocity bound.
  if (v > lim.max_velocity_rad_s) {
    v = lim.max_velocity_rad_s;
    out.limited = true;
  } else if (v < -lim.max_velocity_rad_s) {
    v = -lim.max_velocity_rad_s;
    out.limited = true;
  }
  out.velocity_rad_s = v;
  return out;
}

}  // namespace gazed::control
