#pragma once
// What the host believes one head axis is doing: its angle dead-reckoned from the velocity
// commands it sent, through the controller's first-order velocity lag (PROTOCOLS.md "Motor
// controller"; the lag time constant is configured), corrected by angle read-backs.
//
// Between two commands the axis obeys v' = (v_c - v) / tau, so from a knot (t0, angle0, v0):
//   v(t)     = v_c + (v0 - v_c) e^(-s/tau)
//   angle(t) = angle0 + v_c s + (v0 - v_c) tau (1 - e^(-s/tau)),   s = t - t0.
// Knots are kept in a ring of fixed capacity, so that a read-back stamped in the recent past
// is compared with what the model said at that moment.

#include "gazed/control/limits.hpp"
#include "gazed/control/ring_buffer.hpp"

#include <cstddef>

namespace gazed::control {

class AxisModel {
 public:
  /// lag_s >= 0 (0: the velocity follows a command at once); [min_rad, max_rad] is where the
  /// controller stops and holds the axis.
  AxisModel(double lag_s, double min_rad, double max_rad, std::size_t knots = 32);

  /// Whether an angle has been given (reset or a first read-back) since construction.
  bool known() const { return known_; }
  /// Starts over: at t_s the axis is at angle_rad, moving at velocity_rad_s, commanded to it.
  void reset(double t_s, double angle_rad, double velocity_rad_s = 0.0);
  /// A velocity command takes effect at t_s (times earlier than the newest knot are taken as
  /// the newest knot's time).
  void command(double t_s, double velocity_rad_s);
  /// An angle measured at t_s: the model is shifted by gain * (measured - model(t_s)). The first
  /// measurement of an unknown axis resets it there, at rest.
  void observe(double t_s, double measured_rad, double gain);
  /// The controller executed the velocity command `velocity_rad_s` at t_s (its reply's arrival
  /// minus the reply's wire time): the oldest unconfirmed command of that value is moved to
  /// t_s and what follows it recomputed. Unconfirmed commands before it were never executed
  /// (a newer velocity replaced them on the line) and are taken out.
  void executed(double t_s, double velocity_rad_s);

  double angle_at(double t_s) const;
  double velocity_at(double t_s) const;
  /// Both at once.
  AxisMotion motion_at(double t_s) const;
  /// The velocity most recently commanded.
  double commanded() const;
  /// The time of the newest knot.
  double last_knot_s() const;
  /// The time of the oldest knot held: angle_at() is the model's history from there on.
  double first_knot_s() const;
  double lag_s() const { return lag_s_; }
  /// A new lag time constant (a reload of motors.delay_ms): every propagation from now on uses
  /// it, also from the knots already held (their angles and velocities stay as computed).
  void set_lag(double lag_s) { lag_s_ = lag_s > 0 ? lag_s : 0.0; }

 private:
  struct Knot {
    double t_s = 0;
    double angle = 0;
    double velocity = 0;
    double command = 0;
    bool confirmed = true;  // its time is the controller's (a reply said so), not an estimate
  };
  /// The state (angle, velocity) at t_s propagated from the newest knot not after t_s.
  void evaluate(double t_s, double& angle, double& velocity) const;
  /// The state at t_s >= k.t_s propagated from knot k.
  void propagate(const Knot& k, double t_s, double& angle, double& velocity) const;

  double lag_s_;
  double min_rad_;
  double max_rad_;
  RingBuffer<Knot> knots_;
  bool known_ = false;
};

}  // namespace gazed::control
