#pragma once
// The simulated world of a gazed configuration: the one mapping of config's simulator.* keys
// (and of the lines' serial settings and the controller's buffer, which the world must share
// with the host) onto DeviceWorldConfig. gazed's embedded simulator and gazesim both use it.

#include "gazed/config/config.hpp"
#include "gazed/kinematics/head_geometry.hpp"
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/device_world.hpp"

#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace gazed::sim {

/// simulator.scenario, .seed, .motor_lag_ms; val.protocol, the VAL and motor lines' baud and
/// bits per byte, motors.buffer_size; the head geometry. Everything else is the world's
/// default (no faults, no noise, the controller's hardware limits, the motors at 0°).
DeviceWorldConfig world_config(const config::Config& config, const kin::HeadGeometry& geometry);

/// The motor angles (tilt, left, right, deg) that aim both cameras at the scenario's target
/// from its pose at t = 0: a head pointed before the run (TR394 6.2's program does so).
/// Zeros when the target cannot be aimed at from there.
std::array<double, 3> start_aim_deg(const DeviceWorldConfig& world);

/// What gazesim runs for a configuration: gazed's configuration in the world of world_config(),
/// the head pointed at the target before the start (start_aim_deg), the scenario's targets
/// given by reload (LoopOptions::scenario_targets), the ground truth counted from when gazed is
/// first on target (truth_from_ready).
LoopOptions simulation_options(const config::Config& config, const kin::HeadGeometry& geometry);

/// The names of one of the configuration's enumerations (Scenario, Method, Protocol, PidInput,
/// ...) as their to_string() spells them, in order. They run from 0 without gaps, and
/// to_string() gives "?" (config's) or "unknown" (control's) past the last.
template <class E>
std::vector<std::string_view> config_enum_names() {
  using config::to_string;
  using control::to_string;
  std::vector<std::string_view> names;
  for (unsigned i = 0; i < 256; ++i) {
    const std::string_view n = to_string(static_cast<E>(i));
    if (n == "?" || n == "unknown") break;
    names.push_back(n);
  }
  return names;
}

/// The value of that enumeration spelled `name`, or nullopt.
template <class E>
std::optional<E> config_enum(std::string_view name) {
  const std::vector<std::string_view> names = config_enum_names<E>();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace gazed::sim
