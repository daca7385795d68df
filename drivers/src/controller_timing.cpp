#include "gazed/drivers/controller_timing.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::drivers {

double ControllerTiming::on_sent(double t_s, std::size_t bytes) {
  line_free_s_ = std::max(line_free_s_, t_s) + static_cast<double>(bytes) * config_.byte_s;
  return line_free_s_;
}

double ControllerTiming::execution_after(double arrival_s, double previous_execution_s) const {
  const double earliest = std::max(arrival_s, previous_execution_s + config_.tick_s);
  if (std::isnan(phase_s_)) return earliest;
  // The first tick at or after `earliest` (a microsecond of slack for rounding).
  const double k = std::ceil((earliest - phase_s_) / config_.tick_s - 1e-6 / config_.tick_s);
  return phase_s_ + k * config_.tick_s;
}

double ControllerTiming::tick_at_or_before(double t_s) const {
  if (std::isnan(phase_s_)) return t_s;
  const double k = std::floor((t_s - phase_s_) / config_.tick_s + 1e-6 / config_.tick_s);
  return phase_s_ + k * config_.tick_s;
}

void ControllerTiming::learn_phase(double start_s) {
  if (std::isnan(phase_s_)) {
    phase_s_ = start_s;
    return;
  }
  // Where the reply left on the grid, in [0, tick). A host reads late, never early: a reply
  // within a fifth of a tick before a tick means the grid is earlier than thought; one up to
  // four fifths after a tick was read late (or the clocks drift apart), and the grid only
  // creeps after it.
  const double tick = config_.tick_s;
  double r = std::fmod(start_s - phase_s_, tick);
  if (r < 0) r += tick;
  if (r > 0.8 * tick)
    phase_s_ -= tick - r;
  else
    phase_s_ += std::min(r, kPhaseCreepS);
  // Keep the phase near the present (its value matters only modulo the tick).
  phase_s_ += tick * std::floor((start_s - phase_s_) / tick);
}

ControllerTiming::Execution ControllerTiming::on_reply(double t_s, std::size_t bytes,
                                                       double arrival_s) {
  const double start_s = t_s - static_cast<double>(bytes) * config_.byte_s;
  // Went out within half a byte of the previous reply's end: it waited for the line.
  const bool queued = start_s < reply_end_s_ + 0.5 * config_.byte_s;
  reply_end_s_ = t_s;
  Execution e;
  if (!queued) {
    // It left when the controller ran its command, on a tick: a reply read late is dated on
    // the tick it left after.
    learn_phase(start_s);
    e = {std::max(tick_at_or_before(start_s), last_execution_s_), true};
  } else {
    e = {std::min(start_s, execution_after(arrival_s, last_execution_s_)), false};
  }
  last_execution_s_ = e.t_s;
  return e;
}

}  // namespace gazed::drivers
