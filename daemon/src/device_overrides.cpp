// The command line's device paths in place of the configuration's (gazed --val-device,
// --motor-device, --motor-tilt/--motor-left/--motor-right; docs/command-lines.md).

#include "gazed/daemon/app.hpp"

namespace gazed::daemon {

config::Config with_device_overrides(const AppOptions& options, config::Config config) {
  if (options.val_device) config.val.device = *options.val_device;
  if (options.motor_devices) {
    const auto& m = *options.motor_devices;
    config.motors.tilt = config.motors.left = config.motors.right = config.motors.device = "";
    if (m[1].empty() && m[2].empty()) {
      config.motors.device = m[0];  // one controller for all three axes
    } else {
      config.motors.tilt = m[0];  // one controller per axis
      config.motors.left = m[1];
      config.motors.right = m[2];
    }
  }
  return config;
}

}  // namespace gazed::daemon
