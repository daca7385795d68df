#pragma once
// The stabilization methods and the PID methods' input, with their names: the vocabulary the
// stabilizer, the configuration (config::StabilizationConfig, YAML stabilization.mode and
// stabilization.pid_input) and the control socket share.

#include "gazed/common/enum_names.hpp"

#include <cstdint>
#include <optional>
#include <string_view>

namespace gazed::control {

/// TR394 5 (differencing), 6.1 (jacobian), 8's plan (predictive).
enum class Method : std::uint8_t { predictive, differencing, jacobian };
constexpr auto enum_names(Method) {
  return common::make_enum_names<Method>({"predictive", "differencing", "jacobian"});
}
/// "predictive", "differencing", "jacobian"; "unknown" for a value that is none of them.
constexpr const char* to_string(Method m) { return common::enum_c_str(m, "unknown"); }
constexpr std::optional<Method> method_from_string(std::string_view name) {
  return common::enum_from_name<Method>(name);
}
/// No method: what StabilizerConfig::method holds until it is set (check_config refuses it).
inline constexpr Method kMethodNotSet = static_cast<Method>(0xff);

/// What the PID of the differencing and Jacobian methods is fed, and how its output becomes a
/// command. The reports leave it open; docs/stabilization.md "PID input" compares both.
enum class PidInput : std::uint8_t {
  /// e_n = the desired aim rate; the command is m_n (TR394 5 and Fig. 16: the PID smooths the
  /// differenced velocity and its output is what goes to the motors).
  desired_velocity,
  /// e_n = desired rate - the axis's current commanded rate; the command is that rate + m_n
  /// (a reading of TR394 6.1's "desired and current actual eye velocities").
  velocity_error,
};
/// The configuration's words (config's stabilization.pid_input).
constexpr auto enum_names(PidInput) {
  return common::make_enum_names<PidInput>({"desired_velocity", "velocity_error"});
}
/// "desired_velocity", "velocity_error"; "unknown" for a value that is neither.
constexpr const char* to_string(PidInput p) { return common::enum_c_str(p, "unknown"); }
/// No input: what StabilizerConfig::pid_input holds until it is set (check_config refuses it).
inline constexpr PidInput kPidInputNotSet = static_cast<PidInput>(0xff);

}  // namespace gazed::control
