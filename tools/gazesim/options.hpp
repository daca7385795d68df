#pragma once
// gazesim's command line: gazed's configuration (defaults or --config FILE) with the options
// as overrides of single settings, and the world's options (docs/stabilization.md "Options of
// gazesim" says which setting each one sets).

#include "gazed/sim/closed_loop.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazesim {

struct Options {
  std::string config_path;  ///< --config; empty: config::defaults()
  bool print_config = false, json = false, table = false;
  bool timing_table = false;  ///< --timing-table (timing_table.hpp)
  double duration_s = 60.0;
  // Overrides of gazed's configuration (absent: the configuration's value).
  std::optional<std::string> scenario, method, protocol, pid_input, profile;
  std::optional<std::int64_t> seed;
  std::optional<int> baud, val_baud, motor_baud, window, send_every, in_flight;
  std::optional<double> motor_lag_ms, model_lag_ms, readback_hz, filter_theta, rotation_theta,
      feedback_gain;
  std::optional<bool> maneuver;  ///< --maneuver on|off
  // Issue 16: a world whose timing gazed's configuration does not know, and gazed's timing.
  std::optional<double> motor_dead_time_ms, model_dead_time_ms, motor_warmup_s, motor_warm_lag_ms,
      motor_warm_dead_time_ms;
  std::optional<std::string> timing;
  std::vector<std::string> switches;  ///< SECONDS:METHOD
  // The world and the run (not gazed's settings).
  double jitter_ms = 0, noise_mm = 0, noise_deg = 0, val_gap_ms = 0, bitflip = 0, garbage_per_s = 0;
  int val_field_width = 0;
  double controller_tick_ms = 0;       ///< --controller-tick-ms; 0: PROTOCOLS.md's 5 ms
  std::optional<double> truth_from_s;  ///< absent: from when gazed is first on target
  std::string csv_path, command_log_path;
  std::string record_path;  ///< --record: the run's record (docs/figures.md)
  int csv_every_ms = 1;
};

/// One run: the closed loop's options (gazed's validated configuration and the world) and its
/// length.
struct Run {
  gazed::sim::LoopOptions loop;
  double duration_s = 0;
};

/// Parses the command line into `options`: -1 to go on, else the exit code (0 after --help).
int parse(int argc, char** argv, Options& options);

/// The run the options describe, or nullopt with `error` saying what is wrong (exit 2): a
/// configuration file's errors with their file:line, an override the parameter table refuses,
/// an unknown name.
std::optional<Run> make_run(const Options& options, std::string& error);

/// One line of --command-log: the time the engine wrote the command (s, exact: %.17g) and the
/// command as written, without its CR.
std::string command_log_line(double t_s, std::string_view line);

}  // namespace gazesim
