// gazereplay CAPTURE: plays a capture's rx records into the daemon (virtual clock, or
// --realtime through ptys into gazed), compares what the daemon sends with the capture's tx
// records and exits 0 (match), 1 (mismatch) or 2 (usage, unreadable input). docs/replay.md.

#include "gazed/common/cli.hpp"
#include "gazed/config/load.hpp"
#include "gazed/replay/replay.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#ifndef GAZED_REPLAY_BUILD_GAZED
#define GAZED_REPLAY_BUILD_GAZED ""
#endif

namespace {

namespace fs = std::filesystem;
using gazed::replay::Difference;

/// gazed beside this program (installed: both in bin/), else the one of this build tree.
std::string default_gazed() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::exists(self.parent_path() / "gazed"))
    return (self.parent_path() / "gazed").string();
  return GAZED_REPLAY_BUILD_GAZED;
}

void print_table(const std::vector<Difference>& d, std::size_t max) {
  std::printf("  %10s  %-8s  %-18s  %-18s  %s\n", "t (s)", "what", "expected", "got", "");
  for (std::size_t i = 0; i < d.size() && i < max; ++i)
    std::printf("  %10.6f  %-8s  %-18s  %-18s  %s\n", d[i].t_s, d[i].what.c_str(),
                d[i].expected.c_str(), d[i].got.c_str(), d[i].note.c_str());
  if (d.size() > max) std::printf("  ... %zu more\n", d.size() - max);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "gazereplay: replays a capture's received bytes into gazed and compares what it sends with "
      "the capture"};
  std::string capture_path, config_path, gazed_path = default_gazed(), output_path,
                                         socat_port = "val", socat_rx = ">";
  std::vector<std::string> socat_motor;
  std::string record_path;
  bool no_compare = false;
  bool realtime = false, tick_at_deadline = false, shutdown_at_last_stop = false,
       progress_flag = false, verbose = false, write_golden = false;
  double shutdown_at = -1, compare_until = -1;
  std::size_t max_diffs = 10;
  gazed::replay::Tolerances tol;
  double tol_dps = 0, tol_ms = 0;
  cli.add_option("capture", capture_path, "gazecap 1 file, or a socat -v -x transcript")
      ->required()
      ->check(gazed::cli::regular_file());
  cli.add_option("--config", config_path,
                 "gazed configuration (default: the capture's '# config:' header, beside it)")
      ->check(gazed::cli::regular_file());
  cli.add_flag("--realtime", realtime,
               "ptys and the gazed binary, in real time (default: the Engine on a virtual clock)");
  cli.add_flag("--tick-at-deadline", tick_at_deadline,
               "virtual clock: tick every deadline 1 us after it, not when the capture shows the "
               "live tick ran");
  cli.add_option("--gazed", gazed_path, "the gazed binary for --realtime")->capture_default_str();
  cli.add_option("--tolerance-dps", tol_dps,
                 "velocity tolerance, deg/s (default 0.01; --realtime 1.0)")
      ->check(gazed::cli::non_negative());
  cli.add_option("--tolerance-ms", tol_ms, "timing tolerance, ms (default 20; --realtime 40)")
      ->check(gazed::cli::non_negative());
  cli.add_option("--tolerance-deg", tol.angle_deg, "slew target tolerance, deg")
      ->check(gazed::cli::non_negative())
      ->capture_default_str();
  cli.add_option("--compare-until", compare_until,
                 "compare only what was sent up to this capture time, s (default: the end)")
      ->check(gazed::cli::non_negative());
  cli.add_option("--max-diffs", max_diffs, "differences printed")
      ->check(gazed::cli::whole<std::size_t>())
      ->capture_default_str();
  cli.add_option("--output", output_path,
                 "write the replay as gazecap 1 (the capture's rx and the replay's tx)");
  cli.add_option("--socat-port", socat_port, "a transcript CAPTURE is this line: val | motor")
      ->check(gazed::common::enum_name_error<gazed::drivers::CapturePort>)
      ->capture_default_str();
  cli.add_option("--socat-rx", socat_rx,
                 "the transcript's marker of bytes from the device: '>' (device first on socat's "
                 "command line) or '<'")
      ->check(gazed::cli::one_of({">", "<"}))
      ->capture_default_str();
  cli.add_option(
         "--socat-motor", socat_motor,
         "a transcript of the motor line to merge with a VAL transcript CAPTURE (same --socat-rx)")
      ->check(gazed::cli::regular_file());
  cli.add_option("--shutdown-at", shutdown_at,
                 "stop the daemon at this capture time, s (inputs without '# event' comments)")
      ->check(gazed::cli::non_negative());
  cli.add_flag("--shutdown-at-last-stop", shutdown_at_last_stop,
               "stop the daemon just before the input's last motor S (a transcript of a run ended "
               "by SIGTERM)");
  cli.add_option("--record", record_path,
                 "write the replay's record to FILE (CSV: a row per VAL frame and per event; "
                 "gazeplot draws it; "
                 "docs/figures.md); virtual clock only");
  cli.add_flag(
      "--no-compare", no_compare,
      "only replay (and --record): exit 0 without comparing, also when the capture has no motor "
      "commands to compare with");
  cli.add_flag("--progress", progress_flag, "progress on stderr even when it is not a terminal");
  cli.add_flag("--verbose", verbose, "--realtime: gazed's log on stderr");
  cli.add_flag("--write-golden", write_golden,
               "refused: goldens are what the live daemon sent (docs/replay.md)");
  if (const int rc = gazed::cli::parse(cli, argc, argv); rc >= 0) return rc;
  if (write_golden)
    return gazed::cli::usage_error(
        "gazereplay",
        "--write-golden is refused: a capture's tx records are what the live daemon sent through "
        "real lines when it was recorded; the replay's output is not an expectation. Record the "
        "capture again (tests/captures/record.sh) to change a golden.");
  tol.velocity_dps = cli.count("--tolerance-dps") > 0 ? tol_dps : realtime ? 1.0 : 0.01;
  tol.time_ms = cli.count("--tolerance-ms") > 0 ? tol_ms : realtime ? 40.0 : 20.0;

  gazed::replay::SocatInput first{
      capture_path,
      *gazed::common::enum_from_name<gazed::drivers::CapturePort>(socat_port),  // checked above
      socat_rx[0]};
  std::vector<gazed::replay::SocatInput> more;
  for (const auto& m : socat_motor)
    more.push_back({m, gazed::drivers::CapturePort::motor, socat_rx[0]});
  gazed::replay::Input input;
  if (auto err = gazed::replay::load_input(first, more, shutdown_at, input)) {
    std::cerr << "gazereplay: " << err->message << "\n";
    return 2;
  }
  if (shutdown_at_last_stop) {
    double at = -1;
    for (const auto& r : input.capture.records)
      if (gazed::drivers::is_motor_port(r.port) && r.dir == gazed::drivers::CaptureDirection::tx &&
          r.bytes.find("S\r") != std::string::npos)
        at = r.t_s;
    if (at < 0) {
      std::cerr << "gazereplay: --shutdown-at-last-stop: " << capture_path
                << " has no S on the motor line\n";
      return 2;
    }
    if (auto err = gazed::replay::load_input(first, more, std::max(0.0, at - 1e-6), input)) {
      std::cerr << "gazereplay: " << err->message << "\n";
      return 2;
    }
  }
  if (config_path.empty()) config_path = input.header_config;
  if (config_path.empty()) {
    std::cerr << "gazereplay: " << capture_path
              << ": no configuration: give --config FILE (or a '# config: FILE' header)\n";
    return 2;
  }
  auto loaded = gazed::config::load_config_file(config_path);
  if (!loaded.ok()) {
    for (const auto& m : loaded.messages()) std::cerr << m << "\n";
    std::cerr << "gazereplay: " << config_path << ": invalid configuration\n";
    return 2;
  }
  // A capture of one controller per axis was made with gazed's per-axis lines (--motor-tilt,
  // --motor-left, --motor-right, or motors.tilt/left/right): the replay's engine has them too.
  for (const auto& r : input.capture.records)
    if (gazed::drivers::is_motor_port(r.port) && r.port != gazed::drivers::CapturePort::motor) {
      auto& m = loaded.config->motors;
      m.device = "";
      m.tilt = "motor.T", m.left = "motor.L", m.right = "motor.R";  // names: nothing is opened
      break;
    }

  const bool show_progress = progress_flag || ::isatty(2);
  auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  gazed::replay::Progress progress;
  if (show_progress)
    progress.report = [&](double t, double end) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_print < std::chrono::milliseconds(300) && t < end)
        return;  // a few lines a second at most
      last_print = now;
      std::fprintf(stderr, "gazereplay: %3.0f%% (%.1f of %.1f s)\n",
                   end > 0 ? 100.0 * t / end : 100.0, t, end);
    };

  if (realtime && !record_path.empty()) {
    std::cerr << "gazereplay: --record takes the virtual clock, not --realtime\n";
    return 2;
  }
  std::ofstream record;
  gazed::sim::RecordSink record_sink;
  if (!record_path.empty()) {
    record.open(record_path, std::ios::trunc);
    if (!record) {
      std::cerr << "gazereplay: " << record_path << ": cannot be written\n";
      return 2;
    }
    record << gazed::sim::record_csv_header();
    record_sink = [&record](const gazed::sim::RecordRow& row) {
      record << gazed::sim::record_csv_line(row);
    };
  }
  // A capture of VAL alone: the loop closes with the simulated motor controller and head.
  const bool closed_loop = gazed::replay::val_only(input);
  std::optional<gazed::replay::ClosedLoopReplay> closed;

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<gazed::replay::TimedChunk> got;
  try {
    if (closed_loop) {
      if (realtime) {
        std::cerr << "gazereplay: " << capture_path
                  << " has no motor line: it replays closing the loop with the simulated "
                     "controller, on the "
                     "virtual clock (no --realtime)\n";
        return 2;
      }
      closed = gazed::replay::replay_closed_loop(input, *loaded.config, progress, record_sink);
      got = closed->sent;
    } else if (realtime) {
      if (gazed_path.empty() || !fs::exists(gazed_path)) {
        std::cerr << "gazereplay: the gazed binary '" << gazed_path
                  << "' does not exist (--gazed PATH)\n";
        return 2;
      }
      got = gazed::replay::replay_realtime(input, {gazed_path, config_path, verbose}, progress);
    } else {
      // No calibration file: captures are recorded without one (record.sh), and --realtime
      // gives gazed an absent one too.
      got = gazed::replay::replay_virtual(input, *loaded.config, {0, 0, 0}, progress,
                                          !tick_at_deadline, record_sink);
    }
  } catch (const std::exception& e) {
    std::cerr << "gazereplay: " << e.what() << "\n";
    return 2;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (record.is_open() && !record.flush()) {
    std::cerr << "gazereplay: " << record_path << ": cannot be written completely\n";
    return 2;
  }

  if (!output_path.empty()) {
    gazed::drivers::Capture out;
    out.header = {{"tool", "gazereplay"},
                  {"replay-of", capture_path},
                  {"clock", realtime ? "realtime" : "virtual"}};
    for (const auto& r : input.capture.records)
      if (r.dir == gazed::drivers::CaptureDirection::rx) out.records.push_back(r);
    for (const auto& c : got)
      out.records.push_back({c.t_s, c.port, gazed::drivers::CaptureDirection::tx, c.bytes});
    std::stable_sort(out.records.begin(), out.records.end(),
                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    std::ofstream f(output_path, std::ios::trunc);
    if (auto err = gazed::drivers::write_capture(f, out); err || !f.flush()) {
      std::cerr << "gazereplay: " << output_path << ": " << (err ? *err : "cannot write") << "\n";
      return 2;
    }
  }

  const auto expected = gazed::replay::commands_of(gazed::replay::tx_of(input.capture));
  const auto replayed = gazed::replay::commands_of(got);
  const double until = compare_until >= 0 ? std::min(compare_until, input.end_s) : input.end_s;
  const auto cmp = gazed::replay::compare(expected, replayed, tol, until);
  std::printf("%s: %.3f s of capture replayed (%s clock) in %.3f s%s; compared up to %.3f s\n",
              input.source.c_str(), input.end_s, realtime ? "real-time" : "virtual", wall_s,
              input.events_inferred ? "; line events inferred" : "", until);
  std::printf(
      "commands: expected %zu (%zu V), got %zu (%zu V); largest velocity difference %.3f °/s "
      "within ±%g ms, "
      "largest time difference of paired commands %.3f ms\n",
      cmp.expected_commands, cmp.expected_velocity, cmp.got_commands, cmp.got_velocity,
      cmp.max_velocity_diff_dps, tol.time_ms, cmp.max_time_diff_ms);
  if (const auto truth = input.header_value("truth"); !truth.empty())
    std::printf("truth (live run): %s\n", truth.c_str());
  if (closed)
    std::printf(
        "closed loop (VAL from the capture, simulated motor controller and head): %zu poses; gaze "
        "error "
        "against the capture's motion rms %.4f deg, max %.4f deg (from %.3f s)\n",
        closed->poses, closed->truth.rms_deg, closed->truth.max_deg, closed->truth_from_s);
  if (!record_path.empty()) std::printf("record: %s\n", record_path.c_str());
  if (no_compare) return 0;
  if (cmp.expected_commands == 0) {
    // Nothing to compare with is no match (docs/replay.md "Comparison").
    std::printf(
        "nothing compared: the capture has no motor commands (the replay sent %zu); --no-compare "
        "to "
        "replay only\n",
        cmp.got_commands);
    return 1;
  }
  if (cmp.match()) {
    std::printf("match (velocities within %g °/s, times within %g ms)\n", tol.velocity_dps,
                tol.time_ms);
    return 0;
  }
  std::printf("MISMATCH: %zu difference(s); the first:\n", cmp.differences.size());
  print_table(cmp.differences, max_diffs);
  return 1;
}
