#include "gazed/sim/world_config.hpp"

#include "gazed/kinematics/head.hpp"

#include <string>

namespace gazed::sim {

DeviceWorldConfig world_config(const config::Config& c, const kin::HeadGeometry& geometry) {
  DeviceWorldConfig w;
  w.scenario = std::string(config::to_string(c.simulator.scenario));
  w.seed = static_cast<std::uint64_t>(c.simulator.seed);
  w.geometry = geometry;
  w.motor.lag_s = c.simulator.motor_lag_ms / 1000.0;
  w.motor.dead_time_s = c.simulator.motor_dead_time_ms / 1000.0;
  w.motor.warmup_s = c.simulator.motor_warmup_s;
  w.motor.warm_lag_s = c.simulator.motor_warm_lag_ms / 1000.0;
  w.motor.warm_dead_time_s = c.simulator.motor_warm_dead_time_ms / 1000.0;
  w.motor.buffer_size = c.motors.buffer_size;
  w.motor_per_axis = c.motors.per_axis();  // one controller per axis, as the host has them
  w.val.protocol =
      c.val.protocol == config::Protocol::probocom ? ValProtocol::probocom : ValProtocol::robotalk;
  // The wire times of both lines are the host's: the same baud and framing on both ends.
  w.val.baud = c.val.baud;
  // VAL knows its joint angles (P frames, probocom's J) with the configured arm (arm.*).
  w.val.arm = ArmSetup{c.arm.puma(), c.head.tool()};
  w.val.bits_per_byte = c.val.bits_per_byte();
  w.motor_baud = c.motors.baud;
  w.motor_bits_per_byte = c.motors.bits_per_byte();
  return w;
}

LoopOptions simulation_options(const config::Config& config, const kin::HeadGeometry& geometry) {
  LoopOptions o;
  o.config = config;
  o.world = world_config(config, geometry);
  o.world.initial_motor_deg = start_aim_deg(o.world);
  o.scenario_targets = true;
  o.truth_from_ready = true;
  return o;
}

std::array<double, 3> start_aim_deg(const DeviceWorldConfig& world) {
  const DeviceWorld w(world, 0.0);
  const kin::HeadModel head(world.geometry);
  const kin::AimResult a = head.aim(w.true_loc(0.0), w.target(0.0));
  if (!a.ok()) return {0, 0, 0};
  return {kin::rad_to_deg(a.angles.tilt), kin::rad_to_deg(a.angles.pan_left),
          kin::rad_to_deg(a.angles.pan_right)};
}

}  // namespace gazed::sim
