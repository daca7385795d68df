// gazesim: the closed-loop simulator of the stabilizer (docs/stabilization.md).
//
//   gazesim --scenario circle --method predictive --duration 600 --seed 1 --json
//   gazesim --table --duration 120            every method on every scenario, a Markdown table
//   gazesim serve --duration 60               the simulated robot on two ptys, for gazed to open
//
// The plain form runs the closed loop in simulated time (no I/O but the report). `serve`
// (gazed::sim::serve_main, sim/devices/; the same as the gazesim-serve binary) plays VAL and
// the motor controller on ptys in real time for a real daemon; it takes its own flags.

#include "gazed/sim/serve_cli.hpp"
#include "gazed/sim/simulation.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

namespace {

using gazed::sim::SimConfig;
using gazed::sim::SimResult;
using Json = nlohmann::ordered_json;

Json stats_json(const gazed::sim::SimErrorStats& s) {
  return Json{{"rms_deg", s.rms_deg}, {"p95_deg", s.p95_deg}, {"max_deg", s.max_deg},
              {"mean_deg", s.mean_deg}, {"rms_mm", s.rms_mm},   {"max_mm", s.max_mm}};
}

Json result_json(const SimConfig& c, const SimResult& r) {
  Json j;
  j["scenario"] = c.scenario;
  j["method"] = gazed::control::to_string(c.method);
  j["duration_s"] = c.duration_s;
  j["seed"] = c.seed;
  j["protocol"] = c.val.protocol == gazed::sim::ValProtocol::probocom ? "probocom" : "robotalk";
  j["rms_deg"] = r.all.rms_deg;
  j["p95_deg"] = r.all.p95_deg;
  j["max_deg"] = r.all.max_deg;
  j["drift_deg"] = r.drift_deg;
  j["commands_sent"] = r.commands_sent;
  j["faults"] = r.faults;
  j["rms_mm"] = r.all.rms_mm;
  j["max_mm"] = r.all.max_mm;
  j["left"] = stats_json(r.camera[0]);
  j["left"]["drift_deg"] = r.camera_drift_deg[0];
  j["right"] = stats_json(r.camera[1]);
  j["right"]["drift_deg"] = r.camera_drift_deg[1];
  j["axis_drift_deg"] = {{"tilt", r.axis_drift_deg[0]}, {"left", r.axis_drift_deg[1]}, {"right", r.axis_drift_deg[2]}};
  j["samples"] = r.samples;
  j["rejected_frames"] = r.rejected_frames;
  j["mean_sample_interval_s"] = r.mean_sample_interval_s;
  j["velocity_commands"] = r.velocity_commands;
  j["readbacks"] = r.readbacks;
  j["replaced_commands"] = r.replaced_commands;
  j["dropped_commands"] = r.dropped_commands;
  j["range_errors"] = r.range_errors;
  j["fault_errors"] = r.fault_errors;
  j["limit_stops"] = r.limit_stops;
  j["max_unanswered"] = r.max_unanswered;
  Json status = Json::object();
  for (std::size_t i = 0; i < r.status_counts.size(); ++i) {
    if (r.status_counts[i] == 0) continue;
    status[gazed::control::to_string(static_cast<gazed::control::Status>(i))] = r.status_counts[i];
  }
  j["status_counts"] = status;
  return j;
}

void print_summary(const SimConfig& c, const SimResult& r) {
  std::printf("%s / %s / %s, %.1f s simulated, seed %llu\n", c.scenario.c_str(),
              gazed::control::to_string(c.method),
              c.val.protocol == gazed::sim::ValProtocol::probocom ? "probocom" : "robotalk", c.duration_s,
              static_cast<unsigned long long>(c.seed));
  std::printf("  error     rms %.4f deg  p95 %.4f deg  max %.4f deg  drift %+.4f deg\n", r.all.rms_deg,
              r.all.p95_deg, r.all.max_deg, r.drift_deg);
  std::printf("  at target rms %.2f mm  max %.2f mm\n", r.all.rms_mm, r.all.max_mm);
  std::printf("  samples %llu (every %.1f ms), commands %llu, read-backs %llu, faults %llu\n",
              static_cast<unsigned long long>(r.samples), 1e3 * r.mean_sample_interval_s,
              static_cast<unsigned long long>(r.commands_sent), static_cast<unsigned long long>(r.readbacks),
              static_cast<unsigned long long>(r.faults));
}

/// Every method on every scenario, or only the scenario and method given (--scenario, --method).
int run_table(SimConfig base, bool json, bool one_scenario, bool one_method) {
  Json rows = Json::array();
  if (!json) {
    std::printf("| scenario | method | rms ° | p95 ° | max ° | drift ° | rms mm | commands | faults |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
  }
  const std::vector<std::string> scenarios =
      one_scenario ? std::vector<std::string>{base.scenario} : gazed::sim::scenario_names();
  std::vector<gazed::control::Method> methods{gazed::control::Method::predictive,
                                              gazed::control::Method::differencing,
                                              gazed::control::Method::jacobian};
  if (one_method) methods = {base.method};
  for (const std::string& scenario : scenarios) {
    for (auto method : methods) {
      SimConfig c = base;
      c.scenario = scenario;
      c.method = method;
      const SimResult r = gazed::sim::run_simulation(c);
      if (json) {
        rows.push_back(result_json(c, r));
      } else {
        std::printf("| %s | %s | %.4f | %.4f | %.4f | %+.4f | %.2f | %llu | %llu |\n", scenario.c_str(),
                    gazed::control::to_string(method), r.all.rms_deg, r.all.p95_deg, r.all.max_deg,
                    r.drift_deg, r.all.rms_mm, static_cast<unsigned long long>(r.commands_sent),
                    static_cast<unsigned long long>(r.faults));
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << rows.dump(2) << '\n';
  return 0;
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

  CLI::App app{"gazesim: the stabilizer in a simulated world (TR394 7-8 scenarios), in simulated time.\n"
               "  gazesim [OPTIONS]          one run (or --table: every method on every scenario)\n"
               "  gazesim serve [OPTIONS]    the simulated robot on ptys, in real time, for gazed "
               "(gazesim serve --help)"};

  SimConfig cfg;
  std::string method = "predictive", protocol = "robotalk", profile = "tr394", pid_input = "desired";
  std::string csv_path;
  int csv_every_ms = 1;
  bool json = false, table = false, no_flow_control = false;
  double motor_lag_ms = 20.0, model_lag_ms = -1.0, jitter_ms = 0.0, baud = 0.0;
  std::vector<std::string> switches;
  double theta = -1.0, rotation_theta = -1.0;

  app.add_option("--scenario", cfg.scenario, "circle, sweep-y, sweep-o, step, random, moving-target")
      ->capture_default_str();
  app.add_option("--method", method, "predictive, differencing, jacobian")->capture_default_str();
  app.add_option("--duration", cfg.duration_s, "simulated seconds")->capture_default_str();
  app.add_option("--seed", cfg.seed, "random seed (same seed, same output)")->capture_default_str();
  app.add_flag("--json", json, "print the result as JSON");
  app.add_option("--csv", csv_path, "write the ground-truth time series to FILE");
  app.add_option("--csv-every-ms", csv_every_ms, "one CSV row every N ms")->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--table", table,
               "every method on every scenario, or on the --scenario / with the --method given "
               "(Markdown, or JSON with --json)");
  app.add_option("--protocol", protocol, "VAL link: robotalk or probocom")->capture_default_str();
  auto* both_baud = app.add_option("--baud", baud, "both lines' baud rate (default 9600)");
  app.add_option("--val-baud", cfg.val.baud, "VAL line baud rate")->capture_default_str()->excludes(both_baud);
  app.add_option("--motor-baud", cfg.motor_baud, "motor line baud rate")->capture_default_str()->excludes(both_baud);
  app.add_option("--motor-lag-ms", motor_lag_ms, "the motors' velocity time constant")->capture_default_str();
  app.add_option("--model-lag-ms", model_lag_ms, "the lag the stabilizer assumes (default: the motors')");
  app.add_option("--jitter-ms", jitter_ms, "host stamps late by up to this, uniformly")->capture_default_str();
  app.add_option("--noise-mm", cfg.val.noise_mm, "uniform noise on X, Y, Z before VAL rounds")->capture_default_str();
  app.add_option("--noise-deg", cfg.val.noise_deg, "uniform noise on O, A, T before VAL rounds")
      ->capture_default_str();
  double val_gap_ms = 0.0;
  app.add_option("--val-gap-ms", val_gap_ms, "robotalk: VAL's pause between frames")->capture_default_str();
  app.add_option("--val-field-width", cfg.val.field_width,
                 "VAL prints each number in N columns, 0 .. 14 (0: one space between numbers)")
      ->capture_default_str();
  app.add_option("--readback-every", cfg.readback_every, "a P read-back every N samples; 0: none")
      ->capture_default_str();
  app.add_flag("--no-flow-control", no_flow_control, "do not count unanswered commands (may FAULT)");
  app.add_option("--window", cfg.stabilizer.window, "samples differenced (TR394: 10)")->capture_default_str();
  app.add_option("--send-every", cfg.stabilizer.send_every, "differencing/jacobian: send every N samples")
      ->capture_default_str();
  app.add_option("--pid-input", pid_input, "desired (TR394 5) or error (velocity error, incremental)")
      ->capture_default_str();
  app.add_option("--profile", profile, "head constants: tr394, tr394-text, tr259")->capture_default_str();
  app.add_option("--filter-theta", theta, "predictive: fading-memory discount of the position filter (tuning)");
  app.add_option("--rotation-theta", rotation_theta,
                 "predictive: fading-memory discount of the orientation filter (tuning)");
  app.add_option("--feedback-gain", cfg.stabilizer.predictive.feedback_gain_per_s,
                 "predictive: angle-error feedback, 1/s (tuning)")
      ->capture_default_str();
  app.add_option("--switch", switches, "switch method during the run: SECONDS:METHOD (repeatable)");

  CLI11_PARSE(app, argc, argv);

  const auto m = gazed::control::method_from_string(method);
  if (!m) {
    std::fprintf(stderr, "gazesim: unknown method '%s' (predictive, differencing, jacobian)\n", method.c_str());
    return 2;
  }
  cfg.method = *m;
  if (protocol == "robotalk") {
    cfg.val.protocol = gazed::sim::ValProtocol::robotalk;
  } else if (protocol == "probocom") {
    cfg.val.protocol = gazed::sim::ValProtocol::probocom;
  } else {
    std::fprintf(stderr, "gazesim: unknown protocol '%s' (robotalk, probocom)\n", protocol.c_str());
    return 2;
  }
  if (pid_input == "desired") {
    cfg.stabilizer.pid_input = gazed::control::PidInput::desired_velocity;
  } else if (pid_input == "error") {
    cfg.stabilizer.pid_input = gazed::control::PidInput::velocity_error;
  } else {
    std::fprintf(stderr, "gazesim: unknown --pid-input '%s' (desired, error)\n", pid_input.c_str());
    return 2;
  }
  const auto geometry = gazed::kin::head_profile(profile);
  if (!geometry) {
    std::fprintf(stderr, "gazesim: unknown profile '%s' (tr394, tr394-text, tr259)\n", profile.c_str());
    return 2;
  }
  cfg.geometry = *geometry;
  if (baud > 0) cfg.val.baud = cfg.motor_baud = baud;
  cfg.stabilizer.motor_baud = cfg.motor_baud;
  cfg.motor.lag_s = motor_lag_ms / 1000.0;
  cfg.stabilizer.motor_lag_s = (model_lag_ms >= 0 ? model_lag_ms : motor_lag_ms) / 1000.0;
  cfg.stamp_jitter_s = jitter_ms / 1000.0;
  cfg.val.frame_gap_s = val_gap_ms / 1000.0;
  cfg.flow_control = !no_flow_control;
  if (theta >= 0) cfg.stabilizer.predictive.position = gazed::control::AbgGains::fading_memory(theta);
  if (rotation_theta >= 0) cfg.stabilizer.predictive.rotation = gazed::control::AbgGains::fading_memory(rotation_theta);
  for (const std::string& s : switches) {
    const auto colon = s.find(':');
    const auto sm = colon == std::string::npos ? std::nullopt : gazed::control::method_from_string(s.substr(colon + 1));
    char* end = nullptr;
    const double t = colon == std::string::npos ? 0.0 : std::strtod(s.c_str(), &end);
    if (!sm || end != s.c_str() + colon || !(t >= 0)) {
      std::fprintf(stderr, "gazesim: --switch wants SECONDS:METHOD, got '%s'\n", s.c_str());
      return 2;
    }
    cfg.switches.push_back({t, *sm});
  }
  std::sort(cfg.switches.begin(), cfg.switches.end(),
            [](const auto& a, const auto& b) { return a.t_s < b.t_s; });

  if (const std::string problem = gazed::sim::check(cfg); !problem.empty()) {
    std::fprintf(stderr, "gazesim: %s\n", problem.c_str());
    return 2;
  }
  if (table) return run_table(cfg, json, app.count("--scenario") > 0, app.count("--method") > 0);

  std::ofstream csv;
  gazed::sim::SimTruthSink sink;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) {
      std::fprintf(stderr, "gazesim: cannot write '%s'\n", csv_path.c_str());
      return 1;
    }
    csv << "t_s,error_left_deg,error_right_deg,error_left_mm,error_right_mm,tilt_deg,pan_left_deg,"
           "pan_right_deg,aim_tilt_deg,aim_pan_left_deg,aim_pan_right_deg,cmd_tilt_dps,cmd_left_dps,"
           "cmd_right_dps,status\n";
    std::uint64_t n = 0;
    sink = [&csv, &n, csv_every_ms](const gazed::sim::SimTruthRecord& r) {
      if (n++ % static_cast<std::uint64_t>(csv_every_ms) != 0) return;
      char line[512];
      std::snprintf(line, sizeof line,
                    "%.3f,%.6f,%.6f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,%s\n", r.t_s,
                    r.error_deg[0], r.error_deg[1], r.error_mm[0], r.error_mm[1], r.motor_deg[0],
                    r.motor_deg[1], r.motor_deg[2], r.aim_deg[0], r.aim_deg[1], r.aim_deg[2],
                    r.command_dps[0], r.command_dps[1], r.command_dps[2],
                    gazed::control::to_string(r.status));
      csv << line;
    };
  }
  const SimResult r = gazed::sim::run_simulation(cfg, sink);
  if (json) {
    std::cout << result_json(cfg, r).dump(2) << '\n';
  } else {
    print_summary(cfg, r);
  }
  return 0;
}
