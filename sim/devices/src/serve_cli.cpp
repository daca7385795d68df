// gazesim serve: plays VAL and the head's motor controller on two ptys for a daemon to open,
// drives the arm along a scenario, executes the motor commands it receives as PROTOCOLS.md
// describes the controller (overflow to FAULT included), injects faults on request, and
// reports the ground-truth gaze error as it runs (stderr) and at the end (JSON on stdout, the
// fields of `gazesim --json`).

#include "gazed/sim/serve_cli.hpp"

#include "gazed/common/cli.hpp"
#include "gazed/config/load.hpp"
#include "gazed/sim/pty_server.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>
#include <unistd.h>

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

nlohmann::json to_json(const gazed::sim::WorldStats& s) {
  nlohmann::json reopens = nlohmann::json::array();
  for (const auto& r : s.val_reopens)
    reopens.push_back({{"t_s", r.t_s},
                       {"stopped_while_away", r.stopped_while_away},
                       {"resumed_after_ms", r.resumed_after_ms}});
  return {{"rms_deg", s.rms_deg},
          {"p95_deg", s.p95_deg},
          {"max_deg", s.max_deg},
          {"drift_deg", s.drift_deg},
          {"rms_mm", s.rms_mm},
          {"commands_sent", s.commands_received},
          {"velocity_commands", s.velocity_commands},
          {"faults", s.faults},
          {"range_errors", s.range_errors},
          {"syntax_errors", s.syntax_errors},
          {"val_frames", s.val_frames},
          {"truth_samples", s.truth_samples},
          {"injected",
           {{"garbage_bytes", s.injected_garbage_bytes},
            {"bitflips", s.injected_bitflips},
            {"dropped_frames", s.dropped_frames},
            {"truncated_frames", s.truncated_frames},
            {"val_closures", s.val_closures},
            {"garbage_bursts", s.garbage_bursts},
            {"corrupted_frames", s.corrupted_frames},
            {"flood_frames", s.flood_frames},
            {"flooded_commands", s.flooded_commands},
            {"stalls", s.stalls},
            {"motor_silences", s.motor_silences},
            {"controller_floods", s.controller_floods},
            {"val_floods", s.val_floods}}},
          {"stall_stops_ms", s.stall_stops_ms},
          {"val_bytes", s.val_bytes},
          {"final_commanded_dps", s.final_commanded_dps},
          {"max_abs_commanded_dps", s.max_abs_commanded_dps},
          {"max_abs_velocity_dps", s.max_abs_velocity_dps},
          {"non_finite_commands", s.non_finite_commands},
          {"host_overflows", s.host_overflows},
          {"flood_overflows", s.flood_overflows},
          {"command_changes", s.command_changes},
          {"stall_stop_ms", s.stall_stop_ms},
          {"stall_resume_ms", s.stall_resume_ms},
          {"silent_lost_bytes", s.silent_lost_bytes},
          {"silent_resume_ms", s.silent_resume_ms},
          {"val_reopens", reopens},
          {"line_faults", s.line_faults},
          {"flood_stop_ms", s.flood_stop_ms},
          {"flood_resume_ms", s.flood_resume_ms},
          {"motor_closures", s.motor_closures},
          {"motor_close_stop_ms", s.motor_close_stop_ms},
          {"motor_close_resume_ms", s.motor_close_resume_ms},
          {"motor_close_lost_bytes", s.motor_close_lost_bytes}};
}

/// The header of a --record capture: who recorded it and with what (printable ASCII values).
std::vector<gazed::drivers::CaptureHeader> record_header(const gazed::sim::PtyServerConfig& c,
                                                         const std::string& protocol) {
  const auto& f = c.world.faults;
  char faults[512];
  std::snprintf(
      faults, sizeof faults,
      "garbage_per_s=%g bitflip=%g drop=%g truncate=%g stall_at=%g stall_ms=%g val_close_every=%g "
      "val_close_ms=%g val_close_count=%d val_close_at=%g motor_silent_at=%g motor_silent_ms=%g "
      "flood_at=%g flood_count=%d flood_line=%d motor_close_at=%g motor_close_ms=%g "
      "motor_close_line=%d val_flood_at=%g val_flood_ms=%g val_flood_hz=%g",
      f.garbage_per_s, f.bitflip_per_byte, f.drop_frame_prob, f.truncate_frame_prob, f.stall_at_s,
      f.stall_ms, f.val_close_every_s, f.val_close_ms, f.val_close_count, f.val_close_at_s,
      f.motor_silent_at_s, f.motor_silent_ms, f.flood_at_s, f.flood_count, f.flood_line,
      f.motor_close_at_s, f.motor_close_ms, f.motor_close_line, f.val_flood_at_s, f.val_flood_ms,
      f.val_flood_hz);
  return {{"tool", "gazesim serve"},
          {"scenario", c.world.scenario},
          {"seed", std::to_string(c.world.seed)},
          {"protocol", protocol},
          {"motor_lines", c.world.motor_per_axis ? "per-axis" : "shared"},
          {"val_frames", c.world.val.precision
                             ? "P joint_decimals=" + std::to_string(c.world.val.joint_decimals)
                             : "C"},
          {"serial", "9600 8N1 none (simulated wire times)"},
          {"faults", faults},
          {"note",
           "t = seconds since gazesim serve started; rx = bytes the simulator wrote to the daemon, "
           "tx = bytes it read from the daemon"}};
}

}  // namespace

namespace gazed::sim {

int serve_main(int argc, char** argv) {
  g_stop = false;
  CLI::App app{"gazesim-serve: the simulated Puma (VAL) and head motor controller on ptys"};
  gazed::sim::PtyServerConfig c;
  c.dir = "/tmp/gazesim-" + std::to_string(::getpid());
  std::string protocol = "robotalk";
  double status_every_s = 1.0;
  app.add_option("--scenario", c.world.scenario,
                 "circle | circle-swing | sweep-y | sweep-o | step | random | moving-target")
      ->check(cli::one_of(gazed::sim::scenario_names()));
  app.add_option("--seed", c.world.seed, "seed of every random draw")
      ->check(cli::whole<std::uint64_t>());
  app.add_option("--duration", c.duration_s,
                 "seconds to run (0: until interrupted; at most a year)")
      ->check(cli::non_negative(365 * 24 * 3600.0));
  app.add_option("--dir", c.dir, "folder for the device links val and motor");
  app.add_option("--protocol", protocol,
                 gazed::common::enum_name_list<gazed::sim::ValProtocol>(" | "))
      ->check(gazed::common::enum_name_error<gazed::sim::ValProtocol>);
  double motor_lag_ms = 0;
  app.add_option("--motor-lag-ms", motor_lag_ms, "motor velocity lag, ms")
      ->check(cli::non_negative());
  double motor_dead_ms = 0;
  app.add_option("--motor-dead-time-ms", motor_dead_ms,
                 "motor dead time from a command's execution to its effect, ms (issue 16)")
      ->check(cli::non_negative());
  app.add_option("--motor-warmup-s", c.world.motor.warmup_s,
                 "the motors warm up: lag and dead time drift to the warm values, s (0: none)")
      ->check(cli::non_negative());
  double tick_ms = 0;
  app.add_option("--controller-tick-ms", tick_ms,
                 "the controller executes a command every N ms (0: PROTOCOLS.md's 5)")
      ->check(cli::non_negative());
  double warm_lag_ms = -1, warm_dead_ms = 0;
  app.add_option("--motor-warm-lag-ms", warm_lag_ms, "the warm motors' lag, ms")
      ->check(cli::non_negative());
  app.add_option("--motor-warm-dead-time-ms", warm_dead_ms, "the warm motors' dead time, ms")
      ->check(cli::non_negative());
  app.add_option("--truth-from", c.world.truth_from_s,
                 "count the gaze error from this time on, s (after the start-up slew)")
      ->check(cli::non_negative());
  app.add_option("--truth-until", c.world.truth_until_s, "... and until this time, s")
      ->check(cli::non_negative());
  app.add_option("--status-every", status_every_s,
                 "a status line on stderr this often, s (0: none)")
      ->check(cli::non_negative());
  auto& f = c.world.faults;
  app.add_option("--garbage-per-s", f.garbage_per_s,
                 "bursts of random bytes per second on the VAL line")
      ->check(cli::non_negative());
  app.add_option("--bitflip", f.bitflip_per_byte, "probability of a bit flip per VAL byte")
      ->check(cli::probability());
  app.add_option("--drop", f.drop_frame_prob, "probability that a VAL frame is dropped")
      ->check(cli::probability());
  app.add_option("--truncate", f.truncate_frame_prob, "probability that a VAL frame is truncated")
      ->check(cli::probability());
  app.add_option("--stall-at", f.stall_at_s, "VAL stops sending at this time, s")
      ->check(cli::non_negative());
  app.add_option("--stall-ms", f.stall_ms, "for this long, ms")->check(cli::non_negative());
  app.add_option("--val-close-every", f.val_close_every_s, "the VAL device goes away this often, s")
      ->check(cli::non_negative());
  app.add_option("--val-close-ms", f.val_close_ms, "for this long, ms")->check(cli::non_negative());
  app.add_option("--val-close-count", f.val_close_count, "this many times (0: unlimited)")
      ->check(cli::whole<int>(0));
  app.add_option("--val-close-at", f.val_close_at_s,
                 "the first time it goes away, s (default: --val-close-every)")
      ->check(cli::non_negative());
  app.add_option("--motor-silent-at", f.motor_silent_at_s,
                 "the motor controller stops replying at this time, s")
      ->check(cli::non_negative());
  app.add_option("--motor-silent-ms", f.motor_silent_ms, "for this long, ms")
      ->check(cli::non_negative());
  app.add_option("--flood-at", f.flood_at_s,
                 "another program writes --flood-count velocity commands at once onto the motor "
                 "line at this time, s")
      ->check(cli::non_negative());
  app.add_option("--flood-count", f.flood_count,
                 "commands of that flood (more than 8 overflow the controller)")
      ->check(cli::whole<int>(0));
  // A head with one controller per axis (PROTOCOLS.md), and the faults of one of its lines.
  std::string motor_lines = "shared", flood_line = "T", close_line = "T";
  const auto axis_letter = [](const std::string& s) {
    return s == "T" || s == "L" || s == "R" ? std::string() : "must be T, L or R";
  };
  app.add_option("--motor-lines", motor_lines,
                 "shared (one controller for the three axes, link `motor`) | per-axis (one "
                 "controller per axis, links motor.T, motor.L, motor.R)")
      ->check([](const std::string& s) {
        return s == "shared" || s == "per-axis" ? std::string() : "must be shared or per-axis";
      });
  app.add_option("--flood-line", flood_line,
                 "per-axis: the line --flood-at floods (T, L or R; default T)")
      ->check(axis_letter);
  app.add_option("--motor-close-at", f.motor_close_at_s,
                 "motor line --motor-close-line is unplugged at this time, s")
      ->check(cli::non_negative());
  app.add_option("--motor-close-ms", f.motor_close_ms, "for this long, ms")
      ->check(cli::non_negative());
  app.add_option("--motor-close-line", close_line,
                 "per-axis: the line unplugged (T, L or R; default T; shared: the one line)")
      ->check(axis_letter);
  // VAL's precision points (issue 13): the joints of the same motion, with the DH table and
  // TOOL of a gazed configuration (arm.*, head.tool; default: the table's defaults).
  std::string val_frames = "C", arm_config;
  app.add_option("--val-frames", val_frames,
                 "robotalk: C (compound transformations) | P (precision points: joint angles "
                 "through the arm's DH table)")
      ->check([](const std::string& s) {
        return s == "C" || s == "P" ? std::string() : "must be C or P";
      });
  app.add_option("--joint-decimals", c.world.val.joint_decimals,
                 "fraction digits of P frames' joint angles (VAL prints 1)")
      ->check(cli::whole<int>(0, 6));
  app.add_option("--config", arm_config,
                 "a gazed configuration whose arm.* and head.tool give VAL's joints (P frames, "
                 "probocom J); default: their defaults")
      ->check(cli::regular_file());
  app.add_option("--val-flood-at", f.val_flood_at_s,
                 "VAL sends extra valid frames at --val-flood-hz from this time, s")
      ->check(cli::non_negative());
  app.add_option("--val-flood-ms", f.val_flood_ms, "for this long, ms")->check(cli::non_negative());
  app.add_option("--val-flood-hz", f.val_flood_hz, "frames per second of that flood")
      ->check(cli::positive());
  app.add_option("--stall-every", f.stall_every_s,
                 "the stall comes back once in every period of this length, s (0: once)")
      ->check(cli::non_negative());
  app.add_option("--motor-silent-every", f.motor_silent_every_s,
                 "the silence comes back likewise, s")
      ->check(cli::non_negative());
  app.add_option("--flood-every", f.flood_every_s, "the controller flood comes back likewise, s")
      ->check(cli::non_negative());
  app.add_option("--val-flood-every", f.val_flood_every_s, "the VAL flood comes back likewise, s")
      ->check(cli::non_negative());
  app.add_option("--fault-jitter", f.jitter_s,
                 "each repeat (and each VAL closure after the first) starts up to this many s into "
                 "its period, at random")
      ->check(cli::non_negative());
  app.add_option("--record", c.record_path,
                 "write a gazecap 1 capture of both lines to this file (rx: to the daemon)");
  std::string command_log_path;
  app.add_option(
      "--command-log", command_log_path,
      "at the end, write every change of a commanded velocity at the controller to this file "
      "(lines: t_s axis from_dps to_dps; axis 0 tilt, 1 left, 2 right)");
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;
  if (app.count("--motor-lag-ms") > 0) c.world.motor.lag_s = motor_lag_ms / 1000.0;
  c.world.motor.dead_time_s = motor_dead_ms / 1000.0;
  if (tick_ms > 0) c.world.motor.period_s = tick_ms / 1000.0;
  c.world.motor.warm_lag_s = warm_lag_ms >= 0 ? warm_lag_ms / 1000.0 : c.world.motor.lag_s;
  c.world.motor.warm_dead_time_s = warm_dead_ms / 1000.0;
  c.world.motor_per_axis = motor_lines == "per-axis";
  {
    const auto loaded = arm_config.empty() ? config::parse_config("", "defaults")
                                           : config::load_config_file(arm_config);
    if (!loaded.ok()) {
      for (const auto& m : loaded.messages()) std::cerr << m << "\n";
      return 2;
    }
    c.world.val.arm = ArmSetup{loaded.config->arm.puma(), loaded.config->head.tool()};
    c.world.val.precision = val_frames == "P";
  }
  const auto line_index = [&](const std::string& letter) {
    return c.world.motor_per_axis
               ? static_cast<int>(drivers::axis_index(*drivers::axis_from_letter(letter[0])))
               : 0;
  };
  f.flood_line = line_index(flood_line);
  f.motor_close_line = line_index(close_line);
  c.world.val.protocol =
      *gazed::common::enum_from_name<gazed::sim::ValProtocol>(protocol);  // checked above
  c.world.keep_command_log = !command_log_path.empty();
  if (!c.record_path.empty()) c.record_header = record_header(c, protocol);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    gazed::sim::PtyServer server(c);
    // `motor: PATH`, or `motor.T: PATH` ... for a line per axis (the capture port names).
    std::cout << "val: " << server.val_path() << "\n";
    for (std::size_t i = 0; i < server.motor_lines(); ++i)
      std::cout << drivers::name(drivers::capture_port_of(i + 1, server.motor_lines() > 1)) << ": "
                << server.motor_path(i) << "\n";
    std::cout << std::flush;
    server.start();
    double next_status = status_every_s;
    while (!g_stop && !server.finished()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (status_every_s > 0 && server.world_time_s() >= next_status) {
        next_status += status_every_s;
        const auto e = server.last_error_deg();
        const auto s = server.summary();
        std::fprintf(stderr,
                     "t %7.1f s  gaze error L %.4f° R %.4f°  rms %.4f° max %.4f°  commands %llu "
                     "faults %llu\n",
                     server.world_time_s(), e[0], e[1], s.rms_deg, s.max_deg,
                     static_cast<unsigned long long>(s.commands_received),
                     static_cast<unsigned long long>(s.faults));
      }
    }
    server.stop();
    if (const std::string err = server.record_error(); !err.empty())
      std::cerr << "gazesim-serve: --record " << c.record_path << ": capture stopped: " << err
                << "\n";
    if (!command_log_path.empty()) {
      std::ofstream log(command_log_path, std::ios::trunc);
      char line[128];
      for (const auto& ch : server.command_log()) {
        std::snprintf(line, sizeof line, "%.6f %zu %.3f %.3f\n", ch.t_s, ch.axis, ch.from_dps,
                      ch.to_dps);
        log << line;
      }
      if (!log.flush())
        std::cerr << "gazesim-serve: --command-log " << command_log_path << ": cannot be written\n";
    }
    std::cout << to_json(server.summary()).dump() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "gazesim-serve: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace gazed::sim
