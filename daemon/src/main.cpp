// gazed: the gaze-stabilization daemon. `gazed --config FILE` runs it; `gazed --check-config
// FILE` validates a file and exits. docs/daemon.md is the operator's guide.

#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"
#include "gazed/daemon/app.hpp"
#include "gazed/daemon/latency.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

namespace {

spdlog::level::level_enum spd_level(gazed::config::LogLevel l) {
  using L = gazed::config::LogLevel;
  switch (l) {
    case L::trace: return spdlog::level::trace;
    case L::debug: return spdlog::level::debug;
    case L::info: return spdlog::level::info;
    case L::warn: return spdlog::level::warn;
    case L::error: return spdlog::level::err;
    case L::critical: return spdlog::level::critical;
    case L::off: return spdlog::level::off;
  }
  return spdlog::level::info;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"gazed: keeps the robot head's cameras fixed on a LAB point while the Puma arm moves"};
  std::string config_path, check_path, val_device, motor_device;
  cli.add_option("--config", config_path, "configuration file (YAML)");
  cli.add_option("--check-config", check_path, "validate a configuration file and exit (0: valid)");
  cli.add_option("--val-device", val_device, "VAL line device, instead of val.device");
  cli.add_option("--motor-device", motor_device, "motor line device (shared line), instead of motors.device");
  CLI11_PARSE(cli, argc, argv);

  if (!check_path.empty()) {
    const auto r = gazed::config::check_config_file(check_path);
    for (const auto& m : r.messages) (r.ok ? std::cout : std::cerr) << m << "\n";
    return r.ok ? 0 : 1;
  }
  if (config_path.empty()) {
    std::cerr << "gazed: --config FILE is required (or --check-config FILE)\n";
    return 2;
  }
  const auto loaded = gazed::config::load_config_file(config_path);
  if (!loaded.ok()) {
    for (const auto& m : loaded.messages()) std::cerr << m << "\n";
    std::cerr << "gazed: " << config_path << ": " << loaded.errors.size() << " error(s); not started\n";
    return 1;
  }
  const gazed::config::Config& config = *loaded.config;
  const auto geometry = gazed::config::resolve_head_profile(config.head.profile);
  if (!geometry.ok()) {
    std::cerr << "gazed: head.profile: " << geometry.error_message() << "\n";
    return 1;
  }

  auto logger = spdlog::stderr_color_mt("gazed");
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  logger->set_level(spd_level(config.log.level));
  for (const auto& w : gazed::daemon::apply_realtime(config.realtime.sched_fifo_priority, config.realtime.lock_memory))
    logger->warn("{}", w);

  gazed::daemon::AppOptions options;
  options.config_path = config_path;
  options.config = config;
  options.geometry = *geometry.geometry;
  if (!val_device.empty()) options.val_device = val_device;
  if (!motor_device.empty()) options.motor_devices = std::array<std::string, 3>{motor_device, "", ""};
  if (options.val_device.value_or(config.val.device).empty()) {
    std::cerr << "gazed: val.device is empty and no --val-device given: nothing to read the arm from\n";
    return 1;
  }

  boost::asio::io_context io;
  gazed::daemon::App app(io, options, [&](gazed::daemon::LogEvent::Level level, const std::string& m) {
    using L = gazed::daemon::LogEvent::Level;
    switch (level) {
      case L::debug: logger->debug("{}", m); break;
      case L::info: logger->info("{}", m); break;
      case L::warn: logger->warn("{}", m); break;
      case L::error: logger->error("{}", m); break;
    }
  });
  if (const std::string err = app.start(); !err.empty()) {
    logger->error("{}", err);
    return 1;
  }
  logger->info("gazed started ({}): target ({}, {}, {}) mm, mode {}", config_path,
               config.stabilization.target_lab_mm[0], config.stabilization.target_lab_mm[1],
               config.stabilization.target_lab_mm[2], gazed::config::to_string(config.stabilization.mode));
  io.run();
  logger->info("gazed stopped");
  return app.exit_code();
}
