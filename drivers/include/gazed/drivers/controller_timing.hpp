#pragma once
// When the motor controller acts, as far as the host can know it (shared/PROTOCOLS.md "Motor
// controller"): commands cross the host's line one byte after another, the controller executes
// one command each tick (period_s, 5 ms) in the order they arrived and answers it at once, and
// its answers cross back one after another. Pure: times in, times out.
//
// A reply whose first byte went out the moment the controller line fell idle was queued behind
// the previous reply, so it says only that its command ran at or before that moment. Such a
// reply is dated from the one before: the controller runs a command no sooner than a tick after
// the previous one, nor before it arrived, and on the tick grid learned from the replies that
// were not queued. A host reads late, never early (a loaded machine, a pty): the grid is
// learned from the earliest replies, and a reply read late is dated on its tick. (A queued read-back dated by its own arrival was 4-6 ms late on TR394's
// circle: every pan read-back queued behind the tilt's, docs/stabilization.md.)

#include <cstddef>
#include <limits>

namespace gazed::drivers {

/// PROTOCOLS.md: the controller executes one command every 5 ms.
inline constexpr double kControllerTickS = 0.005;

struct ControllerTimingConfig {
  double byte_s = 10.0 / 9600.0;  ///< one byte's time on either line (8N1 at 9600 baud)
  double tick_s = kControllerTickS;
};

class ControllerTiming {
 public:
  explicit ControllerTiming(const ControllerTimingConfig& config = {}) : config_(config) {}

  /// A command of `bytes` handed to the line at t_s: when its last byte reaches the controller.
  double on_sent(double t_s, std::size_t bytes);
  /// When a command reaching the controller at `arrival_s` would run, after the last one that
  /// ran (or is due) and on the tick grid once it is known.
  double execution_after(double arrival_s, double previous_execution_s) const;

  struct Execution {
    double t_s = 0;      ///< when the controller ran the answered command
    bool exact = false;  ///< the reply went out at once (not behind another reply)
  };
  /// A reply of `bytes` whose last byte arrived at t_s, answering a command that reached the
  /// controller at `arrival_s` (on_sent): when the controller ran that command.
  Execution on_reply(double t_s, std::size_t bytes, double arrival_s);

  /// The latest tick at or before t (t itself while the grid is unknown).
  double tick_at_or_before(double t_s) const;
  /// The last execution dated by on_reply (-infinity before any).
  double last_execution_s() const { return last_execution_s_; }
  /// When the host's line is free of what was handed to it.
  double line_free_s() const { return line_free_s_; }
  /// A tick time learned from an exact reply (NaN while none came).
  double tick_phase_s() const { return phase_s_; }
  const ControllerTimingConfig& config() const { return config_; }
  /// Forgets everything (a reopened line, a restarted controller).
  void reset() { *this = ControllerTiming(config_); }

 private:
  /// How far the tick grid moves later per reply that left after it (a late read, or the
  /// controller's clock running apart from the host's).
  static constexpr double kPhaseCreepS = 0.0001;
  void learn_phase(double start_s);

  ControllerTimingConfig config_;
  static constexpr double kLongAgo = -std::numeric_limits<double>::infinity();
  double line_free_s_ = kLongAgo;
  double reply_end_s_ = kLongAgo;
  double last_execution_s_ = kLongAgo;
  double phase_s_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace gazed::drivers
