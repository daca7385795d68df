#pragma once
// The config binding: the daemon's configuration (config/, the parameter table) turned into the
// configurations of the engine's parts. docs/daemon.md "Config to controller".

#include "gazed/config/config.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"

namespace gazed::engine {

/// The stabilizer's configuration from the daemon's.
control::StabilizerConfig stabilizer_config(const config::Config& c);
/// The motor links' configuration from the daemon's.
drivers::MotorLinkConfig motor_link_config(const config::Config& c);

}  // namespace gazed::engine
