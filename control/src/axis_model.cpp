#include "gazed/control/axis_model.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::control {

AxisModel::AxisModel(double lag_s, double min_rad, double max_rad, std::size_t knots)
    : lag_s_(lag_s > 0 ? lag_s : 0.0), min_rad_(min_rad), max_rad_(max_rad), knots_(knots) {
  knots_.push(Knot{});
}

void AxisModel::reset(double t_s, double angle_rad, double velocity_rad_s) {
  knots_.clear();
  knots_.push(Knot{t_s, angle_rad, velocity_rad_s, velocity_rad_s});
  known_ = true;
}

void AxisModel::evaluate(double t_s, double& angle, double& velocity) const {
  // The newest knot at or before t_s; the oldest held if t_s is earlier still.
  std::size_t age = 0;
  while (age + 1 < knots_.size() && knots_.back(age).t_s > t_s) ++age;
  propagate(knots_.back(age), t_s, angle, velocity);
}

void AxisModel::propagate(const Knot& k, double t_s, double& angle, double& velocity) const {
  const double s = std::max(0.0, t_s - k.t_s);
  if (lag_s_ <= 0) {
    velocity = k.command;
    angle = k.angle + k.command * s;
  } else {
    const double decay = std::exp(-s / lag_s_);
    velocity = k.command + (k.velocity - k.command) * decay;
    angle = k.angle + k.command * s + (k.velocity - k.command) * lag_s_ * (1.0 - decay);
  }
  // The controller stops an axis at its limits and holds it there.
  if (angle >= max_rad_ && velocity >= 0) {
    angle = max_rad_;
    velocity = 0;
  } else if (angle <= min_rad_ && velocity <= 0) {
    angle = min_rad_;
    velocity = 0;
  }
}

void AxisModel::command(double t_s, double velocity_rad_s) {
  const double t = std::max(t_s, knots_.back().t_s);
  double angle, velocity;
  evaluate(t, angle, velocity);
  knots_.push(Knot{t, angle, velocity, velocity_rad_s, false});
}

void AxisModel::executed(double t_s, double velocity_rad_s) {
  const std::size_t n = knots_.size();
  std::size_t i = 0;
  while (i < n && (knots_.at(i).confirmed || knots_.at(i).command != velocity_rad_s)) ++i;
  if (i == n || i == 0) return;  // not a command of ours (or already confirmed)
  for (std::size_t j = 1; j < i; ++j) {
    Knot& k = knots_.at(j);
    if (k.confirmed) continue;
    k.command = knots_.at(j - 1).command;  // never executed: no change of velocity there
    k.confirmed = true;
  }
  Knot& k = knots_.at(i);
  const double earliest = knots_.at(i - 1).t_s;
  const double latest = i + 1 < n ? knots_.at(i + 1).t_s : t_s;
  k.t_s = std::clamp(t_s, earliest, std::max(earliest, latest));
  k.confirmed = true;
  // Recompute this knot and every later one from its predecessor.
  for (std::size_t j = i; j < n; ++j) {
    Knot& kj = knots_.at(j);
    propagate(knots_.at(j - 1), kj.t_s, kj.angle, kj.velocity);
  }
}

void AxisModel::observe(double t_s, double measured_rad, double gain) {
  if (!known_) {
    reset(t_s, measured_rad, 0.0);
    return;
  }
  double angle, velocity;
  evaluate(t_s, angle, velocity);
  const double shift = gain * (measured_rad - angle);
  for (std::size_t i = 0; i < knots_.size(); ++i) knots_.at(i).angle += shift;
}

double AxisModel::angle_at(double t_s) const {
  double angle, velocity;
  evaluate(t_s, angle, velocity);
  return angle;
}

double AxisModel::velocity_at(double t_s) const {
  double angle, velocity;
  evaluate(t_s, angle, velocity);
  return velocity;
}

AxisMotion AxisModel::motion_at(double t_s) const {
  AxisMotion m;
  evaluate(t_s, m.angle_rad, m.velocity_rad_s);
  return m;
}

double AxisModel::commanded() const { return knots_.back().command; }
double AxisModel::last_knot_s() const { return knots_.back().t_s; }
double AxisModel::first_knot_s() const { return knots_.at(0).t_s; }

}  // namespace gazed::control
