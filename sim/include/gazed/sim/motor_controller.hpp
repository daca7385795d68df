#pragma once
// The head's three-axis motor controller as shared/PROTOCOLS.md describes it, as a pure,
// time-stepped model: commands in (typed, already decoded: E1 is the codec's business), replies
// out with the times they are produced, true angles at any time.
//
//  - An input buffer of 8; one command executed every 5 ms (ticks at phase + k period), its
//    reply produced as it executes.
//  - A command arriving while 8 are queued overflows the buffer: every axis is stopped, the
//    controller enters FAULT and answers that command E3 at once. Commands already queued are
//    still executed in turn and answered E3, except S, which clears the fault (and every
//    command gets exactly one reply, so a host counting its unanswered commands stays right).
//  - V: absolute velocity (|v| <= 90 °/s, else E2 and nothing changes); the axis velocity
//    follows the command through a first-order lag (time constant lag_s, default 20 ms),
//    dead_time_s after the controller executed it (0: at once; issue 16's worlds whose timing
//    gazed's configuration does not know). A warm-up (warmup_s > 0) moves the lag and the dead
//    time from these values towards warm_lag_s and warm_dead_time_s as 1 - e^(-t / warmup_s).
//  - A: slew to an absolute angle at 30 °/s, then hold there.
//  - P: the axis's angle to 0.001°. Q: state and free buffer places (answered even in FAULT,
//    since reporting FAULT is what it is for). S: every axis to velocity 0, fault cleared.
//  - Angle limits (tilt ±40°, pans ±60°): an axis that reaches one stops there and holds; a
//    command beyond them (A to an angle outside) gets E2 and changes nothing.

#include "gazed/drivers/protocol_types.hpp"

#include <array>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

namespace gazed::sim {

struct MotorControllerConfig {
  std::array<double, 3> min_deg{-40.0, -60.0, -60.0};  ///< tilt, left, right
  std::array<double, 3> max_deg{40.0, 60.0, 60.0};
  double max_velocity_dps = 90.0;
  double slew_dps = 30.0;
  double lag_s = 0.020;    ///< velocity time constant, 0: none
  double dead_time_s = 0;  ///< from a V's execution to the velocity starting to follow it
  double warmup_s = 0;     ///< time constant of the drift to the warm values; 0: no drift
  double warm_lag_s = 0.020;
  double warm_dead_time_s = 0;
  int buffer_size = drivers::kMotorBufferSize;
  double period_s = drivers::kMotorCommandPeriodS;
  double phase_s = 0.0;  ///< ticks at phase_s + k period_s
};

struct TimedReply {
  double t_s = 0;  ///< when the controller produced it (starts writing it)
  drivers::MotorReply reply;
};

class MotorController {
 public:
  MotorController(const MotorControllerConfig& config, const std::array<double, 3>& initial_deg,
                  double t0_s = 0.0);

  /// A whole command has arrived at t_s (its last byte). Advances to t_s first; an overflow's
  /// E3 is appended to `replies` at t_s.
  void receive(const drivers::MotorCommand& command, double t_s, std::vector<TimedReply>& replies);
  /// Moves the axes to t_s and executes the commands due by then (one per tick); their replies
  /// are appended in order. Times must not go backwards.
  void advance(double t_s, std::vector<TimedReply>& replies);
  /// The next tick at which a queued command will execute; +inf when the buffer is empty.
  double next_event_s() const;

  double time_s() const { return t_; }
  double angle_deg(drivers::Axis a) const { return axes_[drivers::axis_index(a)].angle; }
  double velocity_dps(drivers::Axis a) const { return axes_[drivers::axis_index(a)].velocity; }
  double commanded_dps(drivers::Axis a) const { return axes_[drivers::axis_index(a)].command; }
  bool at_limit(drivers::Axis a) const { return axes_[drivers::axis_index(a)].held; }
  bool fault() const { return fault_; }
  int queued() const { return static_cast<int>(queue_.size()); }
  const MotorControllerConfig& config() const { return config_; }
  /// The lag and the dead time in force at t_s (the warm-up's drift).
  double lag_at(double t_s) const;
  double dead_time_at(double t_s) const;

  struct Counters {
    std::uint64_t executed = 0;
    std::uint64_t overflows = 0;     ///< FAULT entries
    std::uint64_t range_errors = 0;  ///< E2
    std::uint64_t fault_errors = 0;  ///< E3
    std::uint64_t limit_stops = 0;   ///< an axis reached a limit and stopped
  };
  const Counters& counters() const { return counters_; }

 private:
  struct AxisState {
    double angle = 0;     // deg
    double velocity = 0;  // deg/s
    double command = 0;   // deg/s (velocity mode)
    bool slewing = false;
    double slew_target = 0;
    bool held = false;  // stopped at a limit
  };
  void move(double t_s);
  void move_to(double t_s);
  void move_axis(std::size_t i, double dt, double decay);
  drivers::MotorReply execute(const drivers::MotorCommand& c);
  void stop_all();
  double first_tick_at_or_after(double t) const;

  MotorControllerConfig config_;
  std::array<AxisState, 3> axes_{};
  std::deque<drivers::MotorCommand> queue_;
  double t_ = 0;
  double next_tick_ = std::numeric_limits<double>::infinity();   // when queue_ is not empty
  double last_tick_ = -std::numeric_limits<double>::infinity();  // the last tick that executed
  bool fault_ = false;
  Counters counters_;
  // exp(-dt / lag) of the last dt (most moves are one truth period long).
  double decay_dt_ = -1, decay_ = 0;
  struct Pending {
    double t_s;  // when the velocity starts to follow
    std::size_t axis;
    double dps;
  };
  std::deque<Pending> pending_;  // velocity commands executed, inside their dead time
};

}  // namespace gazed::sim
