// `gazed --check-config FILE`: the configuration and, when head.profile names a file, the head
// file, validated without opening any device.

#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"

namespace gazed::config {

CheckResult check_config_file(const std::string& path) {
  CheckResult result;
  const LoadResult loaded = load_config_file(path);
  if (!loaded.ok()) {
    result.messages = loaded.messages();
    return result;
  }
  const Config& c = *loaded.config;
  if (c.head.profile_is_path()) {
    const HeadFileResult head = load_head_file(c.head.profile);
    if (!head.ok()) {
      for (const std::string& e : head.errors)
        result.messages.push_back(path + ": head.profile: " + e);
      return result;
    }
  }
  result.ok = true;
  const std::string motors = c.motors.simulated() ? "simulated"
                             : c.motors.per_axis()
                                 ? c.motors.tilt + ", " + c.motors.left + ", " + c.motors.right
                                 : c.motors.device;
  result.messages.push_back(path + ": OK");
  result.messages.push_back(
      "  val: " +
      (c.val.simulated()
           ? std::string("simulated (") + std::string(to_string(c.simulator.scenario)) + ")"
           : c.val.device + " " + std::string(to_string(c.val.protocol))));
  result.messages.push_back("  motors: " + motors);
  result.messages.push_back("  head: " + c.head.profile + ", tool " +
                            std::string(to_string(c.head.tool_kind)));
  result.messages.push_back("  stabilization: " + std::string(to_string(c.stabilization.mode)));
  return result;
}

}  // namespace gazed::config
