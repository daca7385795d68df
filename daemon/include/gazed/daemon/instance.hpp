#pragma once
// Instances: `gazed --instance NAME` (the unit gazed@NAME.service) runs beside other gazeds
// without sharing a path. Each path that must differ between instances gets an
// instance-aware default (docs/daemon.md "Instances"):
//   control.socket    <runtime>/gazed.sock          runtime = $RUNTIME_DIRECTORY or /run/gazed/NAME
//   calibration.path  <state>/calibration.yaml      state = $STATE_DIRECTORY or /var/lib/gazed/NAME
//   record.path       a relative path is taken from <state> (the capture folder), not /etc/gazed
// A socket or calibration path left at the plain service's default (written out or left out)
// is replaced; any other value is kept as the file has it.

#include "gazed/config/load.hpp"

#include <optional>
#include <string>

namespace gazed::daemon {

struct Instance {
  std::string name;         ///< as given to --instance (systemd's %i)
  std::string runtime_dir;  ///< the instance's RuntimeDirectory
  std::string state_dir;    ///< the instance's StateDirectory
};

/// An instance name is 1 to 64 of [A-Za-z0-9_.-], not starting with '.' or '-' (it becomes a
/// file name and a systemd instance string). The error names what is wrong, or nullopt.
std::optional<std::string> check_instance_name(const std::string& name);

/// The instance's folders: $RUNTIME_DIRECTORY / $STATE_DIRECTORY when systemd set them (it
/// does for RuntimeDirectory=gazed/%i, StateDirectory=gazed/%i), else /run/gazed/NAME and
/// /var/lib/gazed/NAME.
Instance instance_for(const std::string& name);

/// Loads the file as config::load_config_file does, then, for an instance, applies the
/// instance's paths (above). `instance` null: the plain load.
config::LoadResult load_for_instance(const std::string& path, const Instance* instance);

}  // namespace gazed::daemon
