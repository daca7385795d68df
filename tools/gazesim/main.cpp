// gazesim: gazed in a simulated world, in simulated time (docs/stabilization.md).
//
//   gazesim --scenario circle --duration 600 --seed 1 --json   gazed's defaults on TR394 7's circle
//   gazesim --config /etc/gazed/gazed.yaml --scenario sweep-y   a configuration file, one override
//   gazesim --table --duration 120            every method on every scenario, a Markdown table
//   gazesim serve --duration 60               the simulated robot on two ptys, for gazed to open
//   gazesim track --compare                   a target streamed by a simulated tracker (issue 14)
//
// The plain form runs the closed loop (sim/loop/: gazed's own Engine against the simulated
// devices, byte for byte, on a virtual clock) on gazed's configuration: config::defaults(), or
// the file --config names, loaded and validated by gazed's own loader; the other options
// override single settings on top of it (options.cpp). `serve` (gazed::sim::serve_main,
// sim/devices/; the same as the gazesim-serve binary) plays VAL and the motor controller on
// ptys in real time for a real daemon; it takes its own flags.

#include "options.hpp"
#include "timing_table.hpp"
#include "track.hpp"

#include "gazed/config/params.hpp"
#include "gazed/daemon/control_json.hpp"
#include "gazed/sim/serve_cli.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

namespace {

using namespace gazed;
using Json = nlohmann::ordered_json;

Json stats_json(const sim::ErrorStats& s) {
  return Json{{"rms_deg", s.rms_deg},    {"p95_deg", s.p95_deg}, {"max_deg", s.max_deg},
              {"mean_deg", s.mean_deg},  {"rms_mm", s.rms_mm},   {"max_mm", s.max_mm},
              {"drift_deg", s.drift_deg}};
}

std::string_view method_of(const gazesim::Run& run) {
  return control::to_string(run.loop.config.stabilization.mode);
}

Json result_json(const gazesim::Run& run, const sim::LoopResult& r) {
  const sim::HostCounters& h = r.host;
  Json j;
  j["scenario"] = run.loop.world.scenario;
  j["method"] = method_of(run);
  j["duration_s"] = run.duration_s;
  j["seed"] = run.loop.world.seed;
  j["protocol"] = config::to_string(run.loop.config.val.protocol);
  j["rms_deg"] = r.world.rms_deg;
  j["p95_deg"] = r.world.p95_deg;
  j["max_deg"] = r.world.max_deg;
  j["drift_deg"] = r.world.drift_deg;
  j["commands_sent"] = h.command_lines;
  j["faults"] = r.world.faults;
  j["rms_mm"] = r.world.rms_mm;
  j["max_mm"] = r.world.max_mm;
  j["left"] = stats_json(r.camera[0]);
  j["right"] = stats_json(r.camera[1]);
  j["axis_drift_deg"] = {
      {"tilt", r.axis_drift_deg[0]}, {"left", r.axis_drift_deg[1]}, {"right", r.axis_drift_deg[2]}};
  j["truth_from_s"] = r.truth_from_s;
  j["truth_samples"] = r.world.truth_samples;
  j["state"] = engine::to_string(r.final_phase);
  j["samples"] = h.samples;
  j["rejected_frames"] = h.frames_not_taken;
  j["mean_sample_interval_s"] = r.mean_sample_interval_s;
  j["velocity_commands"] = h.velocity_lines;
  j["readbacks"] = h.position_lines;
  j["replaced_commands"] = h.velocities_decided - std::min(h.velocities_decided, h.velocity_lines);
  j["range_errors"] = r.world.range_errors;
  j["fault_errors"] = r.controller.fault_errors;
  j["limit_stops"] = r.controller.limit_stops;
  j["max_unanswered"] = h.max_unanswered;
  Json timing = Json::object();
  static constexpr const char* kNames[3] = {"tilt", "pan_left", "pan_right"};
  for (std::size_t i = 0; i < 3; ++i)
    timing[kNames[i]] = daemon::to_json(r.timing[i], r.lag_behind_aim_s[i]);
  j["timing"] = timing;
  Json status = Json::object();
  for (std::size_t i = 0; i < h.status_counts.size(); ++i) {
    if (h.status_counts[i] == 0) continue;
    status[control::to_string(static_cast<control::Status>(i))] = h.status_counts[i];
  }
  j["status_counts"] = status;
  return j;
}

void print_summary(const gazesim::Run& run, const sim::LoopResult& r) {
  std::printf("%s / %s / %s, %.1f s simulated, seed %llu, gazed %s\n",
              run.loop.world.scenario.c_str(), std::string(method_of(run)).c_str(),
              std::string(config::to_string(run.loop.config.val.protocol)).c_str(), run.duration_s,
              static_cast<unsigned long long>(run.loop.world.seed),
              engine::to_string(r.final_phase));
  std::printf(
      "  error     rms %.4f deg  p95 %.4f deg  max %.4f deg  drift %+.4f deg  (from %.3f s)\n",
      r.world.rms_deg, r.world.p95_deg, r.world.max_deg, r.world.drift_deg, r.truth_from_s);
  std::printf("  at target rms %.2f mm  max %.2f mm\n", r.world.rms_mm, r.world.max_mm);
  std::printf("  samples %llu (every %.1f ms), commands %llu, read-backs %llu, faults %llu\n",
              static_cast<unsigned long long>(r.host.samples), 1e3 * r.mean_sample_interval_s,
              static_cast<unsigned long long>(r.host.command_lines),
              static_cast<unsigned long long>(r.host.position_lines),
              static_cast<unsigned long long>(r.world.faults));
}

/// Every method on every scenario, or only the scenario and method given (--scenario, --method).
int run_table(const gazesim::Options& options, bool json) {
  Json rows = Json::array();
  if (!json) {
    std::printf(
        "| scenario | method | rms ° | p95 ° | max ° | drift ° | rms mm | commands | faults |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
  }
  const std::vector<std::string> scenarios =
      options.scenario ? std::vector<std::string>{*options.scenario} : sim::scenario_names();
  const std::vector<std::string> methods =
      options.method ? std::vector<std::string>{*options.method}
                     : std::vector<std::string>{"predictive", "differencing", "jacobian"};
  for (const std::string& scenario : scenarios) {
    for (const std::string& method : methods) {
      gazesim::Options o = options;
      o.scenario = scenario;
      o.method = method;
      std::string error;
      const auto run = gazesim::make_run(o, error);
      if (!run) {
        std::fprintf(stderr, "gazesim: %s\n", error.c_str());
        return 2;
      }
      const sim::LoopResult r = sim::run_closed_loop(run->loop, run->duration_s);
      if (json) {
        rows.push_back(result_json(*run, r));
      } else {
        std::printf("| %s | %s | %.4f | %.4f | %.4f | %+.4f | %.2f | %llu | %llu |\n",
                    scenario.c_str(), method.c_str(), r.world.rms_deg, r.world.p95_deg,
                    r.world.max_deg, r.world.drift_deg, r.world.rms_mm,
                    static_cast<unsigned long long>(r.host.command_lines),
                    static_cast<unsigned long long>(r.world.faults));
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << rows.dump(2) << '\n';
  return 0;
}

/// The ground-truth time series (--csv), one row every `every` truth samples.
sim::TruthSink csv_sink(std::ofstream& csv, int every) {
  csv << "t_s,error_left_deg,error_right_deg,error_left_mm,error_right_mm,tilt_deg,pan_left_deg,"
         "pan_right_deg,aim_tilt_deg,aim_pan_left_deg,aim_pan_right_deg,cmd_tilt_dps,cmd_left_dps,"
         "cmd_right_dps,status\n";
  return [&csv, every, n = std::uint64_t{0}](const sim::TruthRecord& r) mutable {
    if (n++ % static_cast<std::uint64_t>(every) != 0) return;
    char line[512];
    std::snprintf(line, sizeof line,
                  "%.3f,%.6f,%.6f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,%s\n",
                  r.t_s, r.error_deg[0], r.error_deg[1], r.error_mm[0], r.error_mm[1],
                  r.motor_deg[0], r.motor_deg[1], r.motor_deg[2], r.aim_deg[0], r.aim_deg[1],
                  r.aim_deg[2], r.command_dps[0], r.command_dps[1], r.command_dps[2],
                  control::to_string(r.status));
    csv << line;
  };
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string_view(argv[1]) == "serve") {
    // `gazesim serve ARGS...`: serve_main parses ARGS, with "gazesim serve" as its name.
    std::vector<char*> serve_argv(argv + 1, argv + argc);
    std::string name = "gazesim serve";
    serve_argv[0] = name.data();
    serve_argv.push_back(nullptr);
    return gazed::sim::serve_main(argc - 1, serve_argv.data());
  }

  if (argc >= 2 && std::string_view(argv[1]) == "track") {
    std::vector<char*> track_argv(argv + 1, argv + argc);
    std::string name = "gazesim track";
    track_argv[0] = name.data();
    return gazesim::track_main(argc - 1, track_argv.data());
  }
  gazesim::Options options;
  if (const int rc = gazesim::parse(argc, argv, options); rc >= 0) return rc;
  if (options.table) return run_table(options, options.json);
  if (options.timing_table) return gazesim::run_timing_table(options);

  std::string error;
  const auto run = gazesim::make_run(options, error);
  if (!run) {
    std::fprintf(stderr, "gazesim: %s\n", error.c_str());
    return 2;
  }
  if (options.print_config) {
    std::cout << config::to_yaml(run->loop.config);
    return 0;
  }
  std::ofstream csv, commands;
  auto open = [](std::ofstream& f, const std::string& path) {
    f.open(path);
    if (!f) std::fprintf(stderr, "gazesim: cannot write '%s'\n", path.c_str());
    return static_cast<bool>(f);
  };
  sim::TruthSink sink;
  if (!options.csv_path.empty()) {
    if (!open(csv, options.csv_path)) return 1;
    sink = csv_sink(csv, options.csv_every_ms);
  }
  sim::CommandSink command_sink;
  if (!options.command_log_path.empty()) {
    if (!open(commands, options.command_log_path)) return 1;
    command_sink = [&commands](double t_s, std::string_view line) {
      commands << gazesim::command_log_line(t_s, line);
    };
  }
  std::ofstream record;
  sim::RecordSink record_sink;
  if (!options.record_path.empty()) {
    if (!open(record, options.record_path)) return 1;
    record << sim::record_csv_header();
    record_sink = [&record](const sim::RecordRow& row) { record << sim::record_csv_line(row); };
  }
  const sim::LoopResult r =
      sim::run_closed_loop(run->loop, run->duration_s, sink, true, command_sink, record_sink);
  if ((csv.is_open() && !csv.flush()) || (commands.is_open() && !commands.flush()) ||
      (record.is_open() && !record.flush())) {
    std::fprintf(stderr, "gazesim: an output file could not be written completely\n");
    return 1;
  }
  if (options.json) {
    std::cout << result_json(*run, r).dump(2) << '\n';
  } else {
    print_summary(*run, r);
  }
  return 0;
}
