#include "options.hpp"

#include "gazed/common/cli.hpp"
#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"
#include "gazed/config/params.hpp"
#include "gazed/control/estimator.hpp"
#include "gazed/sim/world_config.hpp"

#include <cstdio>
#include <cstdlib>

namespace gazesim {

namespace {

using namespace gazed;

/// `--name` given on the command line: its value into `to`.
template <class T>
void given(const CLI::App& app, const char* name, const T& value, std::optional<T>& to) {
  if (app.count(name) > 0) to = value;
}

/// `name`, when given, as a value of one of config's enumerations into `to`; false with `error`
/// naming the option and the values it takes.
template <class E>
bool set_named(const std::optional<std::string>& name, const std::string& what, E& to,
               std::string& error) {
  if (!name) return true;
  if (const auto e = sim::config_enum<E>(*name)) {
    to = *e;
    return true;
  }
  std::string known;
  for (std::string_view n : sim::config_enum_names<E>())
    known += (known.empty() ? "" : ", ") + std::string(n);
  error = what + ": unknown value '" + *name + "' (one of: " + known + ")";
  return false;
}

control::AbgGains fading_memory(double theta) {
  const control::AbgGains g = control::AbgGains::fading_memory(theta);
  return control::AbgGains{g.alpha, g.beta, g.gamma};
}

/// The overrides of gazed's settings, each onto the one field it means.
bool apply_overrides(const Options& o, config::Config& c, std::string& error) {
  // --pid-input takes the old short spellings besides the configuration's.
  std::optional<std::string> pid_input = o.pid_input;
  if (pid_input == "desired") pid_input = "desired_velocity";
  if (pid_input == "error") pid_input = "velocity_error";
  if (!set_named(o.scenario, "--scenario", c.simulator.scenario, error) ||
      !set_named(o.method, "--method", c.stabilization.mode, error) ||
      !set_named(o.protocol, "--protocol", c.val.protocol, error) ||
      !set_named(pid_input, "--pid-input", c.stabilization.pid_input, error) ||
      !set_named(o.timing, "--timing", c.motors.timing, error))
    return false;
  if (o.profile) c.head.profile = *o.profile;
  if (o.seed) c.simulator.seed = *o.seed;
  if (o.baud) c.val.baud = c.motors.baud = *o.baud;
  if (o.val_baud) c.val.baud = *o.val_baud;
  if (o.motor_baud) c.motors.baud = *o.motor_baud;
  if (o.window) c.stabilization.window = *o.window;
  if (o.send_every) c.stabilization.send_every = *o.send_every;
  if (o.in_flight) c.motors.in_flight = *o.in_flight;
  if (o.motor_lag_ms) c.simulator.motor_lag_ms = *o.motor_lag_ms;
  if (o.model_lag_ms) c.motors.delay_ms = *o.model_lag_ms;
  if (o.readback_hz) c.motors.readback_hz = *o.readback_hz;
  if (o.motor_dead_time_ms) c.simulator.motor_dead_time_ms = *o.motor_dead_time_ms;
  if (o.model_dead_time_ms) c.motors.dead_time_ms = *o.model_dead_time_ms;
  if (o.motor_warmup_s) c.simulator.motor_warmup_s = *o.motor_warmup_s;
  if (o.motor_warm_lag_ms) c.simulator.motor_warm_lag_ms = *o.motor_warm_lag_ms;
  if (o.motor_warm_dead_time_ms) c.simulator.motor_warm_dead_time_ms = *o.motor_warm_dead_time_ms;
  if (o.filter_theta) c.stabilization.predictive.position = fading_memory(*o.filter_theta);
  if (o.rotation_theta) c.stabilization.predictive.rotation = fading_memory(*o.rotation_theta);
  if (o.feedback_gain) c.stabilization.predictive.feedback_gain_per_s = *o.feedback_gain;
  if (o.maneuver) c.stabilization.predictive.maneuver.enabled = *o.maneuver;
  return true;
}

/// The option that set configuration key `key` (the overrides of apply_overrides), or "".
std::string option_of(const Options& o, const std::string& key) {
  struct Override {
    bool given;
    const char* option;
    const char* key;  ///< the key, or the prefix of the keys, the option sets
  };
  const Override overrides[] = {
      {o.profile.has_value(), "--profile", "head.profile"},
      {o.seed.has_value(), "--seed", "simulator.seed"},
      {o.baud.has_value(), "--baud", "val.baud"},
      {o.baud.has_value(), "--baud", "motors.baud"},
      {o.val_baud.has_value(), "--val-baud", "val.baud"},
      {o.motor_baud.has_value(), "--motor-baud", "motors.baud"},
      {o.window.has_value(), "--window", "stabilization.window"},
      {o.send_every.has_value(), "--send-every", "stabilization.send_every"},
      {o.in_flight.has_value(), "--in-flight", "motors.in_flight"},
      {o.motor_lag_ms.has_value(), "--motor-lag-ms", "simulator.motor_lag_ms"},
      {o.model_lag_ms.has_value(), "--model-lag-ms", "motors.delay_ms"},
      {o.readback_hz.has_value(), "--readback-hz", "motors.readback_hz"},
      {o.motor_dead_time_ms.has_value(), "--motor-dead-time-ms", "simulator.motor_dead_time_ms"},
      {o.model_dead_time_ms.has_value(), "--model-dead-time-ms", "motors.dead_time_ms"},
      {o.motor_warmup_s.has_value(), "--motor-warmup-s", "simulator.motor_warmup_s"},
      {o.motor_warm_lag_ms.has_value(), "--motor-warm-lag-ms", "simulator.motor_warm_lag_ms"},
      {o.motor_warm_dead_time_ms.has_value(), "--motor-warm-dead-time-ms",
       "simulator.motor_warm_dead_time_ms"},
      {o.filter_theta.has_value(), "--filter-theta", "stabilization.predictive.position"},
      {o.rotation_theta.has_value(), "--rotation-theta", "stabilization.predictive.rotation"},
      {o.feedback_gain.has_value(), "--feedback-gain",
       "stabilization.predictive.feedback_gain_per_s"},
      {o.pid_input.has_value(), "--pid-input", "stabilization.pid_input"},
      {o.maneuver.has_value(), "--maneuver", "stabilization.predictive.maneuver.enabled"},
  };
  for (const Override& v : overrides)
    if (v.given && key.rfind(v.key, 0) == 0) return v.option;
  return "";
}

/// The overridden configuration through gazed's own loader: the parameter table's bounds and
/// rules, the same messages. A usage error is one line: the first error, under the option that
/// caused it (its line number would be of generated text: left out).
bool validate(const Options& o, config::Config& c, std::string& error) {
  const config::LoadResult r = config::parse_config(config::to_yaml(c), "options");
  if (r.ok()) {
    c = *r.config;
    return true;
  }
  config::Error e = r.errors.front();
  const std::string option = option_of(o, e.key);
  error = (option.empty() ? "options" : option) + ": " + e.key + ": " + e.message;
  return false;
}

bool parse_switches(const std::vector<std::string>& switches, std::vector<sim::ModeSwitch>& out,
                    std::string& error) {
  for (const std::string& s : switches) {
    const auto colon = s.find(':');
    const auto mode = colon == std::string::npos
                          ? std::nullopt
                          : sim::config_enum<control::Method>(s.substr(colon + 1));
    char* end = nullptr;
    const double t = colon == std::string::npos ? 0.0 : std::strtod(s.c_str(), &end);
    if (!mode || end != s.c_str() + colon || !(t >= 0)) {
      error = "--switch wants SECONDS:METHOD, got '" + s + "'";
      return false;
    }
    out.push_back({t, *mode});
  }
  return true;
}

}  // namespace

int parse(int argc, char** argv, Options& o) {
  CLI::App app{
      "gazesim: gazed's Engine in a simulated world (TR394 7-8 scenarios), in simulated time.\n"
      "  gazesim [OPTIONS]          one run on gazed's configuration (or --table: every method on "
      "every scenario)\n"
      "  gazesim serve [OPTIONS]    the simulated robot on ptys, in real time, for gazed (gazesim "
      "serve --help)"};
  std::string scenario, method, protocol, pid_input, profile;
  std::int64_t seed = 0;
  int baud = 0, val_baud = 0, motor_baud = 0, window = 0, send_every = 0, in_flight = 0;
  double motor_lag_ms = 0, model_lag_ms = 0, readback_hz = 0, theta = 0, rotation_theta = 0,
         feedback = 0, truth_from = 0;
  app.add_option("--config", o.config_path,
                 "gazed's configuration file (YAML); default: gazed's defaults")
      ->check(cli::regular_file());
  app.add_flag("--print-config", o.print_config,
               "print the configuration the run would use (YAML) and exit");
  std::string scenarios;
  for (std::string_view n : sim::config_enum_names<config::Scenario>())
    scenarios += (scenarios.empty() ? "" : ", ") + std::string(n);
  app.add_option("--scenario", scenario, "simulator.scenario: " + scenarios);
  app.add_option("--method", method, "stabilization.mode: predictive, differencing, jacobian");
  app.add_option("--duration", o.duration_s, "simulated seconds (at most a week)")
      ->check(cli::positive(7 * 24 * 3600.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "simulator.seed (same seed, same output)")
      ->check(cli::whole<std::int64_t>());
  app.add_flag("--json", o.json, "print the result as JSON");
  app.add_option("--csv", o.csv_path, "write the ground-truth time series to FILE");
  app.add_option("--csv-every-ms", o.csv_every_ms, "one CSV row every N ms")
      ->check(cli::whole<int>(1))
      ->capture_default_str();
  app.add_option("--record", o.record_path,
                 "write the run's record to FILE: CSV, a row per VAL frame and per event, every "
                 "signal of TR394 7's figures (gazeplot draws them; docs/figures.md)");
  app.add_option("--command-log", o.command_log_path,
                 "write every command line gazed sent to the motors to FILE (lines: t_s command)");
  app.add_flag("--table", o.table,
               "every method on every scenario, or on the --scenario / with the --method given "
               "(Markdown, or JSON with --json)");
  app.add_flag("--timing-table", o.timing_table,
               "issue 16: worlds with dead time 0-40 ms and lag 5-40 ms, gazed configured, "
               "learned and matched, and a drifting world (Markdown; exit 1 if a bound fails)");
  app.add_option("--protocol", protocol, "val.protocol: robotalk or probocom");
  auto* both_baud = app.add_option("--baud", baud, "val.baud and motors.baud (both lines)")
                        ->check(cli::whole<int>());
  app.add_option("--val-baud", val_baud, "val.baud")->check(cli::whole<int>())->excludes(both_baud);
  app.add_option("--motor-baud", motor_baud, "motors.baud")
      ->check(cli::whole<int>())
      ->excludes(both_baud);
  app.add_option("--motor-lag-ms", motor_lag_ms,
                 "simulator.motor_lag_ms: the simulated motors' velocity lag")
      ->check(cli::number());
  app.add_option("--model-lag-ms", model_lag_ms, "motors.delay_ms: the lag gazed assumes")
      ->check(cli::number());
  double dead_ms = 0, model_dead_ms = 0, warmup_s = 0, warm_lag_ms = 0, warm_dead_ms = 0;
  std::string timing;
  app.add_option("--motor-dead-time-ms", dead_ms,
                 "simulator.motor_dead_time_ms: the simulated motors' dead time")
      ->check(cli::number());
  app.add_option("--model-dead-time-ms", model_dead_ms,
                 "motors.dead_time_ms: the dead time gazed assumes")
      ->check(cli::number());
  app.add_option("--motor-warmup-s", warmup_s,
                 "simulator.motor_warmup_s: the motors drift to the warm values with this time "
                 "constant")
      ->check(cli::number());
  app.add_option("--motor-warm-lag-ms", warm_lag_ms, "simulator.motor_warm_lag_ms")
      ->check(cli::number());
  app.add_option("--motor-warm-dead-time-ms", warm_dead_ms, "simulator.motor_warm_dead_time_ms")
      ->check(cli::number());
  app.add_option("--timing", timing, "motors.timing: configured or learned");
  app.add_option("--controller-tick-ms", o.controller_tick_ms,
                 "the simulated controller executes a command every N ms (gazed assumes "
                 "PROTOCOLS.md's 5; 0: 5)")
      ->check(cli::non_negative());
  app.add_option("--readback-hz", readback_hz,
                 "motors.readback_hz: P read-backs per axis per second; 0: none")
      ->check(cli::number());
  app.add_option("--in-flight", in_flight,
                 "motors.in_flight: unanswered commands gazed allows itself")
      ->check(cli::whole<int>());
  app.add_option("--jitter-ms", o.jitter_ms,
                 "the host reads VAL's bytes late by up to this, uniformly")
      ->check(cli::non_negative())
      ->capture_default_str();
  app.add_option("--noise-mm", o.noise_mm, "uniform noise on X, Y, Z before VAL rounds")
      ->check(cli::non_negative())
      ->capture_default_str();
  app.add_option("--noise-deg", o.noise_deg, "uniform noise on O, A, T before VAL rounds")
      ->check(cli::non_negative())
      ->capture_default_str();
  app.add_option("--bitflip", o.bitflip,
                 "probability of a bit flip per VAL byte (frames that may still look valid)")
      ->capture_default_str();
  app.add_option("--garbage-per-s", o.garbage_per_s,
                 "bursts of garbage bytes on the VAL line per second (Poisson)")
      ->capture_default_str();
  app.add_option("--val-gap-ms", o.val_gap_ms, "robotalk: VAL's pause between frames")
      ->check(cli::non_negative())
      ->capture_default_str();
  app.add_option("--val-field-width", o.val_field_width,
                 "VAL prints each number in N columns, 0 .. 14 (0: one space between numbers)")
      ->check(cli::whole<int>(0, 14))
      ->capture_default_str();
  app.add_option("--window", window, "stabilization.window: samples differenced (TR394: 10)")
      ->check(cli::whole<int>());
  app.add_option("--send-every", send_every, "stabilization.send_every (differencing, jacobian)")
      ->check(cli::whole<int>());
  app.add_option("--pid-input", pid_input, "stabilization.pid_input: desired (TR394 5) or error");
  app.add_option("--profile", profile, "head.profile: tr394, tr394-text, tr259 or a head file");
  app.add_option("--filter-theta", theta,
                 "stabilization.predictive.position: the fading-memory gains of this discount")
      ->check(cli::number(0.0, 1.0, false, true));  // AbgGains::fading_memory: [0, 1)
  app.add_option("--rotation-theta", rotation_theta,
                 "stabilization.predictive.rotation: the fading-memory gains of this discount")
      ->check(cli::number(0.0, 1.0, false, true));  // AbgGains::fading_memory: [0, 1)
  app.add_option("--feedback-gain", feedback, "stabilization.predictive.feedback_gain_per_s, 1/s")
      ->check(cli::number());
  std::string maneuver;
  app.add_option("--maneuver", maneuver,
                 "stabilization.predictive.maneuver.enabled: on or off (the second, faster "
                 "filter for changes of motion)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--switch", o.switches,
                 "switch stabilization.mode during the run: SECONDS:METHOD (repeatable)");
  app.add_option(
         "--truth-from", truth_from,
         "count the gaze error from this time on, s (default: from when gazed is first on target)")
      ->check(cli::non_negative());
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  given(app, "--scenario", scenario, o.scenario);
  given(app, "--method", method, o.method);
  given(app, "--protocol", protocol, o.protocol);
  given(app, "--pid-input", pid_input, o.pid_input);
  given(app, "--profile", profile, o.profile);
  given(app, "--seed", seed, o.seed);
  given(app, "--baud", baud, o.baud);
  given(app, "--val-baud", val_baud, o.val_baud);
  given(app, "--motor-baud", motor_baud, o.motor_baud);
  given(app, "--window", window, o.window);
  given(app, "--send-every", send_every, o.send_every);
  given(app, "--in-flight", in_flight, o.in_flight);
  given(app, "--motor-lag-ms", motor_lag_ms, o.motor_lag_ms);
  given(app, "--model-lag-ms", model_lag_ms, o.model_lag_ms);
  given(app, "--readback-hz", readback_hz, o.readback_hz);
  given(app, "--motor-dead-time-ms", dead_ms, o.motor_dead_time_ms);
  given(app, "--model-dead-time-ms", model_dead_ms, o.model_dead_time_ms);
  given(app, "--motor-warmup-s", warmup_s, o.motor_warmup_s);
  given(app, "--motor-warm-lag-ms", warm_lag_ms, o.motor_warm_lag_ms);
  given(app, "--motor-warm-dead-time-ms", warm_dead_ms, o.motor_warm_dead_time_ms);
  given(app, "--timing", timing, o.timing);
  given(app, "--filter-theta", theta, o.filter_theta);
  given(app, "--rotation-theta", rotation_theta, o.rotation_theta);
  given(app, "--feedback-gain", feedback, o.feedback_gain);
  given(app, "--truth-from", truth_from, o.truth_from_s);
  if (app.count("--maneuver") > 0) o.maneuver = maneuver == "on";
  return -1;
}

std::optional<Run> make_run(const Options& o, std::string& error) {
  config::Config c = config::defaults();
  if (!o.config_path.empty()) {
    const config::LoadResult loaded = config::load_config_file(o.config_path);
    if (!loaded.ok()) {
      for (const std::string& m : loaded.messages())
        error += (error.empty() ? "" : "\ngazesim: ") + m;
      return std::nullopt;
    }
    c = *loaded.config;
  }
  if (!apply_overrides(o, c, error) || !validate(o, c, error)) return std::nullopt;
  const config::HeadFileResult head = config::resolve_head_profile(c.head.profile);
  if (!head.ok()) {
    error = (o.profile ? "--profile: " : "head.profile: ") + head.error_message();
    return std::nullopt;
  }
  Run run;
  run.duration_s = o.duration_s;
  run.loop = sim::simulation_options(c, *head.geometry);
  // The world's own options (VAL's noise, pause and columns do not move the start's aim).
  sim::DeviceWorldConfig& w = run.loop.world;
  w.val.noise_mm = o.noise_mm;
  w.val.noise_deg = o.noise_deg;
  w.val.frame_gap_s = o.val_gap_ms / 1000.0;
  w.val.field_width = o.val_field_width;
  if (o.controller_tick_ms > 0) w.motor.period_s = o.controller_tick_ms / 1000.0;
  if (!(o.bitflip >= 0 && o.bitflip <= 1)) {
    error = "--bitflip must be a probability, 0 to 1";
    return std::nullopt;
  }
  w.faults.bitflip_per_byte = o.bitflip;
  if (!(o.garbage_per_s >= 0 && o.garbage_per_s <= 1000)) {
    error = "--garbage-per-s must be 0 to 1000";
    return std::nullopt;
  }
  w.faults.garbage_per_s = o.garbage_per_s;
  if (o.truth_from_s) {
    run.loop.world.truth_from_s = *o.truth_from_s;
    run.loop.truth_from_ready = false;
  }
  run.loop.read_jitter_s = o.jitter_ms / 1000.0;
  if (!parse_switches(o.switches, run.loop.switches, error)) return std::nullopt;
  if (const std::string problem = sim::check(run.loop); !problem.empty()) {
    error = problem;
    return std::nullopt;
  }
  return run;
}

std::string command_log_line(double t_s, std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  char t[32];
  std::snprintf(t, sizeof t, "%.17g ", t_s);
  return t + std::string(line) + "\n";
}

}  // namespace gazesim
