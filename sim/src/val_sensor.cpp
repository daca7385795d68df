#include "gazed/sim/val_sensor.hpp"

#include <cmath>

namespace gazed::sim {

ValSensor::ValSensor(const ValSensorConfig& config, const Scenario& scenario, std::uint64_t seed,
                     double t0_s)
    : config_(config), scenario_(scenario), rng_(Rng::derived(seed, 3)) {
  loop_phase_s_ = rng_.uniform(0.0, config_.probocom_cycle_s);
  if (config_.protocol == ValProtocol::robotalk) next_ = frame_at(t0_s, t0_s);
}

double ValSensor::wire_time_s(std::size_t bytes) const {
  return static_cast<double>(bytes) * config_.bits_per_byte / config_.baud;
}

ValFrame ValSensor::frame_at(double t_pose_s, double t_start_s) {
  const ArmPose pose = scenario_.arm(t_pose_s);
  kin::Transform lab_from_tool = kin::Transform::Identity();
  lab_from_tool.linear() = pose.lab_from_tool;
  lab_from_tool.translation() = pose.position_lab;
  // VAL reports its own decomposition: TR259 9 with ERRATA 3 (canonical T = 0 at A = -90°).
  std::array<double, 6> val = kin::loc_from_lab_from_tool(lab_from_tool).to_val();
  for (std::size_t i = 0; i < 6; ++i) {
    const double half_width = i < 3 ? config_.noise_mm : config_.noise_deg;
    if (half_width > 0) val[i] += rng_.uniform(-half_width, half_width);
  }
  ValFrame f;
  f.text = format_val_location(config_.protocol, val, config_.field_width);
  const auto read = parse_val_location(config_.protocol, f.text);
  f.accepted = read.has_value();
  if (read) f.values = *read;
  f.t_pose_s = t_pose_s;
  f.t_start_s = t_start_s;
  f.t_end_s = t_start_s + wire_time_s(f.text.size());
  return f;
}

void ValSensor::pop_frame() {
  const double t = next_.t_end_s + config_.frame_gap_s;
  next_ = frame_at(t, t);
}

ValFrame ValSensor::answer(double t_request_arrival_s) {
  const double cycle = config_.probocom_cycle_s;
  double t = t_request_arrival_s;
  if (cycle > 0) t = loop_phase_s_ + std::ceil((t - loop_phase_s_) / cycle) * cycle;
  return frame_at(t, t);
}

}  // namespace gazed::sim
