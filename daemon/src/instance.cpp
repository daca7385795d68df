#include "gazed/daemon/instance.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>

namespace gazed::daemon {

std::optional<std::string> check_instance_name(const std::string& name) {
  if (name.empty() || name.size() > 64)
    return "instance name '" + name + "' must be 1 to 64 characters";
  if (name.front() == '.' || name.front() == '-')
    return "instance name '" + name + "' must not start with '.' or '-'";
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok)
      return "instance name '" + name + "' has '" + std::string(1, c) +
             "': only letters, digits, '_', '.' and '-' are allowed";
  }
  return std::nullopt;
}

namespace {

std::string env_or(const char* var, const std::string& fallback) {
  const char* v = std::getenv(var);
  // systemd.exec(5) "Environment variables in spawned processes": with several directories
  // the variable is a colon-separated list; gazed's units give one.
  if (v == nullptr || *v == '\0') return fallback;
  const std::string s(v);
  return s.substr(0, s.find(':'));
}

/// The raw record.path of the file (relative paths not yet joined to the file's folder).
std::string raw_record_path(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    const YAML::Node p = root["record"]["path"];
    if (p && p.IsScalar()) return p.as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return {};
}

}  // namespace

Instance instance_for(const std::string& name) {
  return {name, env_or("RUNTIME_DIRECTORY", "/run/gazed/" + name),
          env_or("STATE_DIRECTORY", "/var/lib/gazed/" + name)};
}

config::LoadResult load_for_instance(const std::string& path, const Instance* instance) {
  config::LoadResult r = config::load_config_file(path);
  if (!r.ok() || instance == nullptr) return r;
  const config::Config plain = config::defaults();
  config::Config& c = *r.config;
  namespace fs = std::filesystem;
  if (c.control.socket == plain.control.socket)
    c.control.socket = (fs::path(instance->runtime_dir) / "gazed.sock").string();
  if (c.calibration.path == plain.calibration.path)
    c.calibration.path = (fs::path(instance->state_dir) / "calibration.yaml").string();
  if (const std::string raw = raw_record_path(path); !raw.empty() && fs::path(raw).is_relative())
    c.record.path = (fs::path(instance->state_dir) / raw).string();
  return r;
}

}  // namespace gazed::daemon
