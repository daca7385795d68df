#include "gazed/sim/val_sensor.hpp"

#include "gazed/drivers/probocom.hpp"

#include <cmath>

namespace gazed::sim {

ValSensor::ValSensor(const ValSensorConfig& config, const Scenario& scenario, std::uint64_t seed,
                     double t0_s)
    : config_(config), scenario_(scenario), rng_(Rng::derived(seed, 3)) {
  if (config_.arm && !scenario_.joints_rad(t0_s)) {
    joints_ = std::make_unique<ArmJoints>(*config_.arm, scenario_.arm(t0_s));
    if (!joints_->usable()) joints_.reset();
  }
  loop_phase_s_ = rng_.uniform(0.0, config_.probocom_cycle_s);
  if (config_.protocol == ValProtocol::robotalk) next_ = frame_at(t0_s, t0_s);
}

double ValSensor::wire_time_s(std::size_t bytes) const {
  return static_cast<double>(bytes) * config_.bits_per_byte / config_.baud;
}

ValFrame ValSensor::frame_at(double t_pose_s, double t_start_s) {
  return frame_at(t_pose_s, t_start_s,
                  config_.precision && config_.protocol == ValProtocol::robotalk);
}

ValFrame ValSensor::frame_at(double t_pose_s, double t_start_s, bool joints) {
  const ArmPose pose = scenario_.arm(t_pose_s);
  if (joints) {
    // A precision point: the joints that put TOOL there, as VAL prints them (no noise: the
    // rounding is the noise; issue 13).
    // A joint-space motion knows its joints; another's are solved (ArmJoints).
    auto q = scenario_.joints_rad(t_pose_s);
    if (!q && joints_) q = joints_->joints_rad(pose);
    if (!q)  // no joints for it: "?"
      return framed(std::string(drivers::kProbocomRefusal), t_pose_s, t_start_s);
    std::array<double, 6> deg{};
    for (std::size_t i = 0; i < 6; ++i) deg[i] = kin::rad_to_deg((*q)[i]);
    return framed(
        format_val_joints(config_.protocol, deg, config_.joint_decimals, config_.field_width),
        t_pose_s, t_start_s);
  }
  kin::Transform lab_from_tool = kin::Transform::Identity();
  lab_from_tool.linear() = pose.lab_from_tool;
  lab_from_tool.translation() = pose.position_lab;
  // VAL reports its own decomposition: TR259 9 with ERRATA 3 (canonical T = 0 at A = -90°).
  std::array<double, 6> val = kin::loc_from_lab_from_tool(lab_from_tool).to_val();
  for (std::size_t i = 0; i < 6; ++i) {
    const double half_width = i < 3 ? config_.noise_mm : config_.noise_deg;
    if (half_width > 0) val[i] += rng_.uniform(-half_width, half_width);
  }
  return framed(format_val_location(config_.protocol, val, config_.field_width), t_pose_s,
                t_start_s);
}

ValFrame ValSensor::framed(std::string text, double t_pose_s, double t_start_s) const {
  ValFrame f;
  f.text = std::move(text);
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

ValFrame ValSensor::answer(double t_request_arrival_s, bool joints) {
  const double cycle = config_.probocom_cycle_s;
  double t = t_request_arrival_s;
  if (cycle > 0) t = loop_phase_s_ + std::ceil((t - loop_phase_s_) / cycle) * cycle;
  return frame_at(t, t, joints);
}

}  // namespace gazed::sim
