// The config binding (docs/daemon.md "Config to controller"): gazed.yaml's values as the
// engine's parts take them. The parameter table (config/) is the only place a default is
// written; these functions only translate units and shapes.

#include "gazed/engine/config_binding.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::engine {

control::StabilizerConfig stabilizer_config(const config::Config& c) {
  control::StabilizerConfig s;
  const auto& st = c.stabilization;
  s.method = st.mode;
  s.window = static_cast<std::size_t>(st.window);
  s.send_every = st.send_every;
  s.tilt_pid = st.pid.tilt;
  s.pan_pid = st.pid.pan;
  s.pid_input = st.pid_input;
  s.predictive = st.predictive;
  s.history_capacity = std::max(s.history_capacity, 2 * s.window + 8);
  const auto& lim = c.motors.limits;
  const double margin = st.range_margin_deg;
  auto axis_limits = [&](const config::Interval<double>& range) {
    return control::AxisLimits{
        kin::deg_to_rad(range.min + margin), kin::deg_to_rad(range.max - margin),
        kin::deg_to_rad(lim.velocity_dps), kin::deg_to_rad(lim.acceleration_dps2)};
  };
  s.tilt_limits = axis_limits(lim.tilt_deg);
  s.pan_limits = axis_limits(lim.pan_deg);
  // motors.limits are the controller's own limits (PROTOCOLS.md): where it stops an axis.
  auto range = [](const config::Interval<double>& r) {
    return kin::AngleRange{kin::deg_to_rad(r.min), kin::deg_to_rad(r.max)};
  };
  s.controller_tilt_range = range(lim.tilt_deg);
  s.controller_pan_range = range(lim.pan_deg);
  s.motor_baud = c.motors.baud;
  s.motor_bits_per_byte = c.motors.bits_per_byte();
  // motors.delay_ms is the motor's velocity lag (first-order time constant,
  // PROTOCOLS.md).
  s.motor_lag_s = c.motors.delay_ms / 1000.0;
  s.stale_after_s = c.watchdog.stream_timeout_ms / 1000.0;
  s.restart_gap_s = st.restart_gap_ms / 1000.0;
  s.bumpless_tau_s = st.bumpless_tau_ms / 1000.0;
  return s;
}

drivers::MotorLinkConfig motor_link_config(const config::Config& c) {
  drivers::MotorLinkConfig m;
  m.buffer_size = c.motors.buffer_size;
  m.window = c.motors.in_flight;
  m.reply_timeout_s = c.motors.reply_timeout_ms / 1000.0;
  m.position_period_s = c.motors.readback_hz > 0 ? 1.0 / c.motors.readback_hz : 0.0;
  const auto& lim = c.motors.limits;
  m.limits.tilt_deg = std::min(std::abs(lim.tilt_deg.min), std::abs(lim.tilt_deg.max));
  m.limits.pan_deg = std::min(std::abs(lim.pan_deg.min), std::abs(lim.pan_deg.max));
  m.limits.velocity_dps = lim.velocity_dps;
  return m;
}

}  // namespace gazed::engine
