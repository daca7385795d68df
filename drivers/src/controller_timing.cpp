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

ControllerTiming::Execution ControllerTiming::on_reply(double t_s, std::size_t bytes,
                                                       double arrival_s) {
  const double start_s = t_s - static_cast<double>(bytes) * config_.byte_s;
  // Went out within half a byte of the previous reply's end: it waited for the line.
  const bool queued = start_s < reply_end_s_ + 0.5 * config_.byte_s;
  reply_end_s_ = t_s;
  Execution e;
  if (!queued) {
    e = {start_s, true};
    phase_s_ = start_s;
  } else {
    e = {std::min(start_s, execution_after(arrival_s, last_execution_s_)), false};
  }
  last_execution_s_ = e.t_s;
  return e;
}

}  // namespace gazed::drivers
