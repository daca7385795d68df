#pragma once
// The parameter table: every configuration key declared once (STYLE.md
// "Parameters declared once", after MoveIt Servo and ros2_control). The loader,
// the validator, the defaults, the reload rules and the table of
// docs/config.md all come from it.

#include "gazed/config/config.hpp"

#include <string>
#include <vector>

namespace gazed::config {

/// The parts of the running engine a reloadable field retunes, as a bit set
/// (docs/daemon.md "Reload"). A field with none is restart-only. The engine's
/// config binding applies a reload part by part from these, so a new reloadable
/// key says here what it retunes.
using Retunes = unsigned;
inline constexpr Retunes kRestartOnly = 0;
inline constexpr Retunes kRetuneTarget = 1u << 0;      ///< the LAB target and its velocity
inline constexpr Retunes kRetuneStabilizer = 1u << 1;  ///< control::Stabilizer::reconfigure
inline constexpr Retunes kRetuneMotorLinks = 1u << 2;  ///< drivers::MotorLinks::retune
inline constexpr Retunes kRetunePoller = 1u << 3;      ///< drivers::ProbocomPoller::set_rate_hz
inline constexpr Retunes kRetuneSupervisor = 1u << 4;  ///< read where used (watchdog, aim check)

/// What a parameter is, as the docs show it.
struct ParamInfo {
  std::string path;           ///< dotted YAML key, e.g. "stabilization.pid.tilt.kp"
  std::string type;           ///< "integer", "number", "boolean", "string", "path", "choice", ...
  std::string default_value;  ///< the default as written in YAML
  std::string allowed;        ///< bounds or allowed values, e.g. "2 .. 256", "robotalk
                              ///< | probocom"
  std::string unit;           ///< "mm", "deg", "ms", ... or "" when dimensionless
  std::string description;    ///< one line
  bool reloadable;            ///< may a SIGHUP reload change it (retunes != 0)
  Retunes retunes = kRestartOnly;  ///< what a reload of it retunes
};

/// Every declared parameter, in declaration (and file) order.
const std::vector<ParamInfo>& parameters();

/// The markdown table of docs/config.md: | key | type | default | allowed |
/// unit | reload | description |.
std::string markdown_table();

/// The whole configuration as YAML text that loads back to the same Config (gazesim
/// --print-config: what a simulated run is given).
std::string to_yaml(const Config& config);

}  // namespace gazed::config
