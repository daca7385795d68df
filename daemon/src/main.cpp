// gazed: the gaze-stabilization daemon. `gazed --config FILE` runs it; `gazed --check-config
// FILE` validates a file and exits. docs/daemon.md is the operator's guide.

#include "gazed/common/cli.hpp"
#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"
#include "gazed/daemon/app.hpp"
#include "gazed/daemon/realtime.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "gazed/sim/pty_server.hpp"
#include "gazed/sim/world_config.hpp"

#include <unistd.h>

#include <atomic>
#include <iostream>
#include <thread>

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

/// One line of the daemon's state for the screen, read from the loop's thread-safe summary.
std::string app_status_line(const gazed::daemon::App& app) { return app.summary_line(); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "gazed: keeps the robot head's cameras fixed on a LAB point while the Puma arm moves"};
  std::string config_path, check_path, val_device, motor_device, instance_name;
  double duration_s = 0;
  cli.add_option("--config", config_path, "configuration file (YAML)")
      ->check(gazed::cli::regular_file());
  cli.add_option("--check-config", check_path, "validate a configuration file and exit (0: valid)")
      ->check(gazed::cli::regular_file());
  cli.add_option("--val-device", val_device, "VAL line device, instead of val.device");
  cli.add_option("--motor-device", motor_device,
                 "motor line device (shared line), instead of motors.device");
  std::array<std::string, 3> axis_devices;  // tilt, left, right
  cli.add_option("--motor-tilt", axis_devices[0],
                 "the tilt controller's line (one controller per axis, with --motor-left and "
                 "--motor-right), instead of motors.tilt");
  cli.add_option("--motor-left", axis_devices[1], "the left pan controller's line");
  cli.add_option("--motor-right", axis_devices[2], "the right pan controller's line");
  cli.add_option("--instance", instance_name,
                 "run as instance NAME (gazed@NAME.service): socket, calibration and captures in "
                 "the instance's own folders");
  cli.add_option("--duration", duration_s,
                 "stop (as on SIGTERM) after this many seconds (at most a year); 0: run until "
                 "stopped")
      ->check(gazed::cli::non_negative(365 * 24 * 3600.0));
  if (const int rc = gazed::cli::parse(cli, argc, argv); rc >= 0) return rc;

  if (!check_path.empty()) {
    const auto r = gazed::config::check_config_file(check_path);
    for (const auto& m : r.messages) (r.ok ? std::cout : std::cerr) << m << "\n";
    return r.ok ? 0 : 1;
  }
  if (config_path.empty())
    return gazed::cli::usage_error("gazed", "--config FILE is required (or --check-config FILE)");
  std::optional<gazed::daemon::Instance> instance;
  if (!instance_name.empty()) {
    if (const auto bad = gazed::daemon::check_instance_name(instance_name))
      return gazed::cli::usage_error("gazed", "--instance: " + *bad);
    instance = gazed::daemon::instance_for(instance_name);
  }
  const auto loaded =
      gazed::daemon::load_for_instance(config_path, instance ? &*instance : nullptr);
  if (!loaded.ok()) {
    for (const auto& m : loaded.messages()) std::cerr << m << "\n";
    std::cerr << "gazed: " << config_path << ": " << loaded.errors.size()
              << " error(s); not started\n";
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
  for (const auto& w : gazed::daemon::apply_realtime(config.realtime.sched_fifo_priority,
                                                     config.realtime.lock_memory))
    logger->warn("{}", w);

  gazed::daemon::AppOptions options;
  options.config_path = config_path;
  options.config = config;
  options.instance = instance;
  options.geometry = *geometry.geometry;
  if (!val_device.empty()) options.val_device = val_device;
  const int axis_given = static_cast<int>(!axis_devices[0].empty()) +
                         static_cast<int>(!axis_devices[1].empty()) +
                         static_cast<int>(!axis_devices[2].empty());
  if (axis_given > 0 && (axis_given < 3 || !motor_device.empty()))
    return gazed::cli::usage_error(
        "gazed",
        "--motor-tilt, --motor-left and --motor-right go together (one controller per "
        "axis), without --motor-device");
  if (!motor_device.empty())
    options.motor_devices = std::array<std::string, 3>{motor_device, "", ""};
  if (axis_given == 3) options.motor_devices = axis_devices;
  // No hardware configured: the embedded simulator (docs/daemon.md "The simulator"), the
  // simulated Puma and motor controller on ptys, run on their own thread. gazed opens the ptys
  // exactly as it would open serial ports.
  std::unique_ptr<gazed::sim::PtyServer> simulator;
  const bool simulate_val = options.val_device.value_or(config.val.device).empty();
  const bool simulate_motors = !options.motor_devices && config.motors.simulated();
  if (simulate_val != simulate_motors) {
    std::cerr
        << "gazed: either both val.device and the motor devices are set, or neither (the embedded "
           "simulator plays both)\n";
    return 1;
  }
  if (simulate_val) {
    gazed::sim::PtyServerConfig sc;
    sc.dir = "/tmp/gazed-sim-" + std::to_string(::getpid());
    sc.world = gazed::sim::world_config(config, *geometry.geometry);  // simulator.*, the lines
    sc.world.truth_from_s = 5.0;  // the gaze error is counted after the start-up slew
    try {
      simulator = std::make_unique<gazed::sim::PtyServer>(sc);
    } catch (const std::exception& e) {
      std::cerr << "gazed: embedded simulator: " << e.what() << "\n";
      return 1;
    }
    simulator->start();
    options.val_device = simulator->val_path();
    options.motor_devices = std::array<std::string, 3>{simulator->motor_path(), "", ""};
    logger->info("no devices configured: simulated {} on ptys {} (VAL) and {} (motors)",
                 sc.world.scenario, simulator->val_path(), simulator->motor_path());
  }

  boost::asio::io_context io;
  gazed::daemon::App app(io, options,
                         [&](gazed::engine::LogEvent::Level level, const std::string& m) {
                           using L = gazed::engine::LogEvent::Level;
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
               config.stabilization.target_lab_mm[2],
               gazed::control::to_string(config.stabilization.mode));
  boost::asio::steady_timer stop_timer(io);
  if (duration_s > 0) {
    stop_timer.expires_after(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(duration_s)));
    stop_timer.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) {
        logger->info("--duration {} s reached", duration_s);
        app.shutdown();
      }
    });
  }
  // The simulator's ground truth on screen while it runs.
  std::atomic<bool> done{false};
  std::thread truth_printer;
  if (simulator)
    truth_printer = std::thread([&] {
      double next = 1.0;
      while (!done) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (simulator->world_time_s() < next) continue;
        next += 1.0;
        const auto e = simulator->last_error_deg();
        const auto st = app_status_line(app);
        logger->info("{} | true gaze error L {:.4f}° R {:.4f}°", st, e[0], e[1]);
      }
    });
  io.run();
  done = true;
  if (truth_printer.joinable()) truth_printer.join();
  stop_timer.cancel();
  if (simulator) {
    simulator->stop();
    const auto s = simulator->summary();
    logger->info(
        "ground truth after the start-up slew: gaze error rms {:.4f}°, p95 {:.4f}°, max {:.4f}°, "
        "drift {:.4f}° "
        "({} ms samples, both cameras); {} motor commands, {} controller faults",
        s.rms_deg, s.p95_deg, s.max_deg, s.drift_deg, s.truth_samples, s.commands_received,
        s.faults);
    std::cout << nlohmann::json{{"rms_deg", s.rms_deg},
                                {"p95_deg", s.p95_deg},
                                {"max_deg", s.max_deg},
                                {"drift_deg", s.drift_deg},
                                {"commands_sent", s.commands_received},
                                {"faults", s.faults}}
                     .dump()
              << std::endl;
  }
  logger->info("gazed stopped");
  return app.exit_code();
}
