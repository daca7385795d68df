#pragma once
// The config binding: the daemon's configuration (config/, the parameter table) turned into the
// configurations of the engine's parts, and a reload into what it retunes. docs/daemon.md
// "Config to controller" and "Reload".

#include "gazed/config/config.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/drivers/probocom.hpp"

#include <optional>
#include <string>
#include <vector>

namespace gazed::engine {

/// The stabilizer's configuration from the daemon's.
control::StabilizerConfig stabilizer_config(const config::Config& c);
/// The motor links' configuration from the daemon's.
drivers::MotorLinkConfig motor_link_config(const config::Config& c);
/// The probocom poller's configuration from the daemon's.
drivers::ProbocomPollerConfig probocom_poller_config(const config::Config& c);
/// The LAB target (mm) and its velocity (mm/s) of `stabilization.target_*`.
kin::Vec3 target_lab_mm(const config::StabilizationConfig& st);
kin::Vec3 target_velocity_lab_mm_s(const config::StabilizationConfig& st);

/// What a reload from `running` to `next` changes and which parts it retunes, from each
/// changed field's declaration (config::FieldChange::retunes, params.hpp). Fields that retune
/// the supervisor (the watchdog timeout, the restart gap, the aim check's read-back rate) need
/// nothing done: the engine reads them from its configuration where it uses them.
struct ReloadPlan {
  std::vector<std::string> changed;  ///< the changed fields' dotted paths, in table order
  /// The first changed field that is not reloadable (then nothing may be applied).
  std::optional<std::string> not_reloadable;
  bool target = false;       ///< the LAB target and its velocity: set again, re-aim
  bool stabilizer = false;   ///< control::Stabilizer::reconfigure
  bool motor_links = false;  ///< drivers::MotorLinks::retune
  bool poller = false;       ///< the probocom poller's rate
};
ReloadPlan plan_reload(const config::Config& running, const config::Config& next);

/// Whether the parts `plan` retunes accept `next`'s settings for them (the stabilizer is
/// checked by its reconfigure): the error naming the bad setting, or nullopt. `polled`: the
/// VAL line is probocom (only then is the poller's rate checked).
std::optional<std::string> check_retune(const ReloadPlan& plan, const config::Config& next,
                                        bool polled);

}  // namespace gazed::engine
