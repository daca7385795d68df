// The config binding (docs/daemon.md "Config to controller"): gazed.yaml's values as the
// engine's parts take them. The parameter table (config/) is the only place a default is
// written; these functions only translate units and shapes.

#include "gazed/engine/config_binding.hpp"

#include "gazed/config/reload.hpp"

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
  // The controller runs a command at its next 5 ms tick (PROTOCOLS.md): when the host cannot
  // say which, half a tick late on average.
  s.motor_delay_s = drivers::kControllerTickS / 2.0;
  // motors.limits are the controller's own limits (PROTOCOLS.md): where it stops an axis.
  auto range = [](const config::Interval<double>& r) {
    return kin::AngleRange{kin::deg_to_rad(r.min), kin::deg_to_rad(r.max)};
  };
  s.controller_tilt_range = range(lim.tilt_deg);
  s.controller_pan_range = range(lim.pan_deg);
  // motors.delay_ms is the motor's velocity lag (first-order time constant,
  // PROTOCOLS.md).
  s.motor_lag_s = c.motors.delay_ms / 1000.0;
  // Issue 16: the configured values are the identifiers' prior; learned: used once confident.
  s.motor_dead_time_s = c.motors.dead_time_ms / 1000.0;
  s.learn_timing = c.motors.timing == config::MotorTiming::learned;
  s.timing.prior_dead_time_s = s.motor_dead_time_s;
  s.timing.prior_lag_s = s.motor_lag_s;
  s.timing.min_dead_time_s = c.motors.dead_time_range_ms.min / 1000.0;
  s.timing.max_dead_time_s = c.motors.dead_time_range_ms.max / 1000.0;
  s.timing.min_lag_s = c.motors.lag_range_ms.min / 1000.0;
  s.timing.max_lag_s = c.motors.lag_range_ms.max / 1000.0;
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
  m.timing.byte_s = static_cast<double>(c.motors.bits_per_byte()) / c.motors.baud;
  m.timing.tick_s = drivers::kControllerTickS;
  m.position_period_s = c.motors.readback_hz > 0 ? 1.0 / c.motors.readback_hz : 0.0;
  const auto& lim = c.motors.limits;
  // config::MotorLimits' intervals as the link's symmetric bounds.
  m.limits.tilt_deg = std::min(std::abs(lim.tilt_deg.min), std::abs(lim.tilt_deg.max));
  m.limits.pan_deg = std::min(std::abs(lim.pan_deg.min), std::abs(lim.pan_deg.max));
  m.limits.velocity_dps = lim.velocity_dps;
  return m;
}

drivers::ProbocomPollerConfig probocom_poller_config(const config::Config& c) {
  drivers::ProbocomPollerConfig p;
  p.rate_hz = c.val.poll_hz;
  p.reply_timeout_s = c.val.reply_timeout_ms / 1000.0;
  p.request = c.val.probocom_request == config::PollRequest::joints
                  ? drivers::ProbocomRequest::joints
                  : drivers::ProbocomRequest::location;
  return p;
}

kin::Vec3 target_lab_mm(const config::StabilizationConfig& st) {
  return {st.target_lab_mm[0], st.target_lab_mm[1], st.target_lab_mm[2]};
}

kin::Vec3 target_velocity_lab_mm_s(const config::StabilizationConfig& st) {
  return {st.target_velocity_lab_mm_s[0], st.target_velocity_lab_mm_s[1],
          st.target_velocity_lab_mm_s[2]};
}

ReloadPlan plan_reload(const config::Config& running, const config::Config& next) {
  ReloadPlan plan;
  for (const config::FieldChange& c : config::diff(running, next)) {
    plan.changed.push_back(c.path);
    if (!c.reloadable && !plan.not_reloadable) plan.not_reloadable = c.path;
    plan.target |= (c.retunes & config::kRetuneTarget) != 0;
    plan.stabilizer |= (c.retunes & config::kRetuneStabilizer) != 0;
    plan.motor_links |= (c.retunes & config::kRetuneMotorLinks) != 0;
    plan.poller |= (c.retunes & config::kRetunePoller) != 0;
  }
  return plan;
}

std::optional<std::string> check_retune(const ReloadPlan& plan, const config::Config& next,
                                        bool polled) {
  if (plan.motor_links)
    if (auto bad = drivers::validate(motor_link_config(next))) return bad;
  if (plan.poller && polled) return drivers::validate(probocom_poller_config(next));
  return std::nullopt;
}

}  // namespace gazed::engine
