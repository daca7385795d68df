// The fault soak (issue 15): gazesim-serve injecting every fault it knows, again and again at
// random times, while the control socket sees clients come and go, mode switches and reloads
// (SIGHUP), against the real gazed over ptys. GAZED_SOAK_S sets the length (default 120 s, the
// ctest version; scripts/soak runs 3600 s); GAZED_SOAK_REPORT names a JSON file for the
// figures. docs/reliability.md has the table of the one-hour run and explains each check.
#include "binaries.hpp"
#include "../e2e/harness.hpp"
#include "control_client.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>
#include <random>
#include <thread>

namespace gazed::soak {
namespace {

using e2e::eventually;
using e2e::json;
using e2e::sleep_s;

double soak_seconds() {
  const char* v = std::getenv("GAZED_SOAK_S");
  return v != nullptr && std::atof(v) >= 60 ? std::atof(v) : 120.0;
}

// Every fault recurs once in each period of kPeriodS, each in a slot of its own (so that what
// one fault does is judged apart from the others) at a random offset of up to kJitterS into
// it. In world time, period k starts at k * 30 s:
//   stall         7 s (+ jitter), 800 ms      -> gazed back ~1 s after its end
//   motor silence 14 s, 800 ms                -> S, re-aim: back within ~3 s
//   motor flood   20.5 s, 20 commands at once -> FAULT, S, re-aim: ~1 s
//   VAL flood     23.5 s, 300 ms at 500 Hz
//   VAL closed    26.5 s, 400 ms              -> reopened within 100 ms, back within 0.6 s
// and, all the time, garbage bursts, bit flips (about 1 frame in 100), dropped and truncated
// frames. The last slot ends by 29.5 s, before the next period's stall at 37 s.
constexpr double kPeriodS = 30;
constexpr double kJitterS = 2;

std::vector<std::string> sim_args(double duration_s) {
  const auto num = [](double v) { return std::to_string(v); };
  return {"--scenario",
          "circle",
          "--seed",
          "15",
          "--duration",
          num(duration_s + 30),
          "--garbage-per-s",
          "0.2",
          "--bitflip",
          "0.0003",
          "--drop",
          "0.005",
          "--truncate",
          "0.005",
          "--fault-jitter",
          num(kJitterS),
          "--stall-at",
          "7",
          "--stall-ms",
          "800",
          "--stall-every",
          num(kPeriodS),
          "--motor-silent-at",
          "14",
          "--motor-silent-ms",
          "800",
          "--motor-silent-every",
          num(kPeriodS),
          "--flood-at",
          "20.5",
          "--flood-count",
          "20",
          "--flood-every",
          num(kPeriodS),
          "--val-flood-at",
          "23.5",
          "--val-flood-ms",
          "300",
          "--val-flood-hz",
          "500",
          "--val-flood-every",
          num(kPeriodS),
          "--val-close-at",
          "26.5",
          "--val-close-every",
          num(kPeriodS),
          "--val-close-ms",
          "400",
          "--val-close-count",
          "0"};
}

// The watchdog at 150 ms as in E2E.AOneSecondStallStopsTheMotorsWithin300ms (the 300 ms
// bound's budget), the VAL reopen retry at 50..100 ms as in the closure test.
std::string config_yaml(const std::string& mode) {
  return "stabilization:\n  mode: " + mode +
         "\n  target_lab_mm: [2140, -170, 805]\n"
         "watchdog:\n  stream_timeout_ms: 150\nval:\n  reopen_backoff_ms: [50, 100]\n";
}

/// Resident set of a process, KiB (0 when it is gone).
long rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  return 0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// What the control clients did, for the report.
struct ClientTally {
  std::atomic<std::uint64_t> connects{0}, requests{0}, bad_replies{0}, watch_lines{0};
  std::atomic<std::uint64_t> mode_switches{0}, reloads{0}, gazectl_runs{0};
};

/// Clients coming and going, mode switches and reloads at random times until `stop`.
void chaos(const e2e::TempDir& dir, const e2e::Gazed& gazed, pid_t pid, std::atomic<bool>& stop,
           ClientTally& tally) {
  std::mt19937_64 rng(1515);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<ControlClient, double>> watchers;  // and when each leaves, s
  const auto t0 = e2e::Clock::now();
  const auto now = [&] { return std::chrono::duration<double>(e2e::Clock::now() - t0).count(); };
  bool differencing = false;
  while (!stop) {
    const double r = u(rng);
    if (r < 0.45) {  // a client asks for the status once and leaves
      ControlClient c(gazed.socket());
      ++tally.connects;
      ++tally.requests;
      const json reply = c.request({{"cmd", "status"}});
      if (!reply.is_object() || !reply.value("ok", false)) ++tally.bad_replies;
    } else if (r < 0.65) {  // a watcher stays 0.5..5 s
      if (watchers.size() < 4) {
        ControlClient c(gazed.socket());
        ++tally.connects;
        c.send(R"({"cmd": "watch", "rate_hz": 20})"
               "\n");
        watchers.emplace_back(std::move(c), now() + 0.5 + 4.5 * u(rng));
      }
    } else if (r < 0.8) {  // mode switch over the socket
      differencing = !differencing;
      ControlClient c(gazed.socket());
      ++tally.connects;
      ++tally.requests;
      ++tally.mode_switches;
      const json reply =
          c.request({{"cmd", "mode"}, {"mode", differencing ? "differencing" : "predictive"}});
      if (!reply.is_object() || !reply.value("ok", false)) ++tally.bad_replies;
    } else if (r < 0.92) {  // the file rewritten (atomically) with the other mode, SIGHUP
      differencing = !differencing;
      const std::string next = e2e::write_config(
          dir, config_yaml(differencing ? "differencing" : "predictive"), "next.yaml");
      std::filesystem::rename(next, dir / "gazed.yaml");
      ::kill(pid, SIGHUP);
      ++tally.reloads;
    } else {  // gazectl, a process of its own
      ++tally.gazectl_runs;
      const json st = gazed.status();
      if (!st.value("ok", false)) ++tally.bad_replies;
    }
    // The watchers read what came and leave when their time is up.
    for (auto it = watchers.begin(); it != watchers.end();) {
      while (auto line = it->first.read_line(0.0)) {
        ++tally.watch_lines;
        if (!json::parse(*line, nullptr, false).value("ok", false)) ++tally.bad_replies;
      }
      it = now() >= it->second ? watchers.erase(it) : std::next(it);
    }
    sleep_s(0.2 + 1.3 * u(rng));
  }
}

TEST(Soak, EveryFaultAtRandomTimesWithReloadsModeSwitchesAndClients) {
  const double duration_s = soak_seconds();
  e2e::Rig run(sim_args(duration_s), config_yaml("predictive"));
  auto& [dir, sim, gazed] = run;
  const pid_t pid = gazed.process().pid();

  ClientTally tally;
  std::atomic<bool> stop{false};
  sim.wait_until(5.0);  // on target first (E2E: stabilizing by 5 s)
  std::thread clients([&] { chaos(dir, gazed, pid, stop, tally); });

  // RSS once a second; gazed must stay the same process all along.
  std::vector<std::pair<double, long>> rss;
  bool alive = true;
  for (double t = 6.0; t <= duration_s; t += 1.0) {
    sim.wait_until(t);
    alive = gazed.process().running();
    if (!alive) break;
    rss.emplace_back(t, rss_kib(pid));
  }
  stop = true;
  clients.join();
  ASSERT_TRUE(alive) << "gazed exited during the soak: " << gazed.process().err();

  ControlClient c(gazed.socket());
  const json st = c.request({{"cmd", "status"}});
  c.close();
  ASSERT_TRUE(st.is_object()) << "no status at the end";
  EXPECT_EQ(gazed.terminate(5.0), std::optional<int>(0)) << gazed.process().err();
  const json s = sim.finish();
  const std::string log = gazed.process().err();

  // No crash, no restart: the same process answered all along and stopped cleanly (above);
  // its uptime is the whole run; every reload taken (generation 1 + reloads).
  EXPECT_GE(st.value("uptime_s", 0.0), duration_s - 10.0) << st.dump();
  EXPECT_EQ(st["config"]["generation"].get<std::uint64_t>(), 1 + tally.reloads.load())
      << st["config"].dump();
  EXPECT_EQ(tally.bad_replies.load(), 0u);

  // Zero non-finite, out-of-range or overflowing commands (the controller's view).
  EXPECT_EQ(s["non_finite_commands"].get<int>(), 0);
  EXPECT_EQ(s["range_errors"].get<int>(), 0) << "a value beyond the controller's limits (E2)";
  // E1 only for a command the silent controller cut (its head lost, its tail parsed).
  EXPECT_LE(s["syntax_errors"].get<std::uint64_t>(),
            s["injected"]["motor_silences"].get<std::uint64_t>())
      << "a command line the controller could not parse";
  EXPECT_EQ(s["host_overflows"].get<int>(), 0) << "gazed overflowed the controller's buffer";
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LE(s["max_abs_commanded_dps"][i].get<double>(), 90.0);

  // Every fault injected was counted by gazed.
  const json& inj = s["injected"];
  const std::uint64_t periods = inj["stalls"].get<std::uint64_t>();
  EXPECT_GE(periods, static_cast<std::uint64_t>((duration_s - 37) / kPeriodS) + 1) << inj.dump();
  // VAL closures: each a lost device, reopened.
  EXPECT_EQ(st["lines"]["val"]["device_losses"].get<std::uint64_t>(),
            inj["val_closures"].get<std::uint64_t>())
      << st["lines"].dump();
  // Stalls: each the watchdog's stop ("no valid VAL sample for 150 ms"), and within 300 ms
  // at the controller (stall_stops_ms, one per stall). The watchdog may also fire on a run of
  // damaged or refused frames outside the stalls (reported, not a failure).
  const std::size_t watchdog_stops = e2e::count_of(log, "no valid VAL sample for 150 ms");
  EXPECT_GE(watchdog_stops, periods) << log;
  const json& stops = s["stall_stops_ms"];
  double worst_stop_ms = 0;
  std::size_t stopped_in_time = 0;
  for (const auto& ms : stops) {
    worst_stop_ms = std::max(worst_stop_ms, ms.get<double>() < 0 ? 1e9 : ms.get<double>());
    stopped_in_time += ms.get<double>() >= 0 && ms.get<double>() <= 300.0;
  }
  EXPECT_EQ(stopped_in_time, stops.size()) << stops.dump();
  // Silences: each detected (a reply timeout) and recovered (a Q probe answered after it). A
  // flood's FAULT renewed by gazed's own commands meeting the buffer it filled can need one
  // more probe (the hour's run: 125 recoveries for 120 silences and 120 floods, 5 FAULTs seen
  // twice): at most one per flood.
  const json& motor = st["counters"]["motor"];
  const std::uint64_t silences = inj["motor_silences"].get<std::uint64_t>();
  EXPECT_GE(motor["recovered"].get<std::uint64_t>(), silences) << motor.dump();
  EXPECT_LE(motor["recovered"].get<std::uint64_t>(),
            silences + inj["controller_floods"].get<std::uint64_t>())
      << motor.dump();
  EXPECT_GE(motor["reply_timeout"].get<std::uint64_t>(), silences);
  // Controller floods: each a FAULT gazed saw and cleared.
  EXPECT_GE(st["motor_faults"].get<std::uint64_t>(), inj["controller_floods"].get<std::uint64_t>())
      << st.dump();
  EXPECT_GE(s["flood_overflows"].get<std::uint64_t>(),
            11 * inj["controller_floods"].get<std::uint64_t>());
  // VAL lines: every frame sent (the floods' too) reached gazed's decoder and was counted,
  // taken or refused (by the codec, the speed or acceleration gate, or held and refused by the
  // residual gate: `inconsistent`; one still held at the status request may be missing).
  // Damaged frames may merge with the next (a flipped or cut CR LF) or
  // split (a flip making an LF), a garbage burst may add a line; a frame in the pty at a
  // closure may be lost.
  const json& val = st["counters"]["val"];
  const double counted =
      val["frames"].get<double>() + static_cast<double>(e2e::sum_of(val["rejects"])) +
      val.value("implausible_motion", 0.0) + val.value("implausible_acceleration", 0.0) +
      val.value("inconsistent", 0.0);
  const double sent = s["val_frames"].get<double>() + inj["flood_frames"].get<double>();
  const double damaged = inj["corrupted_frames"].get<double>() +
                         inj["truncated_frames"].get<double>() +
                         inj["garbage_bursts"].get<double>();
  EXPECT_GE(counted, sent - damaged - 3 * inj["val_closures"].get<double>() - 1)
      << val.dump() << s.dump();
  EXPECT_LE(counted, sent + damaged + 2 * inj["garbage_bursts"].get<double>())
      << val.dump() << s.dump();

  // RSS flat: the median of the last minute within 5 % + 512 KiB of the first minute's (from
  // 10 s on, after the start-up's allocations).
  const double window_s = std::min(60.0, (duration_s - 10.0) / 2.0);
  std::vector<double> first, last;
  for (const auto& [t, kib] : rss) {
    if (t >= 10.0 && t < 10.0 + window_s) first.push_back(static_cast<double>(kib));
    if (t > duration_s - window_s) last.push_back(static_cast<double>(kib));
  }
  const double rss_first = median(first), rss_last = median(last);
  EXPECT_LE(rss_last, rss_first * 1.05 + 512)
      << "RSS grew: " << rss_first << " -> " << rss_last << " KiB";

  std::printf("\nsoak %.0f s, seed 15, period %.0f s, jitter %.0f s\n", duration_s, kPeriodS,
              kJitterS);
  std::printf("| fault | injected (gazesim) | counted (gazed) |\n|---|---|---|\n");
  std::printf(
      "| VAL stall 800 ms | %llu | %zu watchdog stops, %zu of them within 300 ms (worst %.0f ms) "
      "|\n",
      static_cast<unsigned long long>(periods), watchdog_stops, stopped_in_time, worst_stop_ms);
  std::printf("| motor silence 800 ms | %llu | %llu reply timeouts, %llu recovered |\n",
              static_cast<unsigned long long>(inj["motor_silences"].get<std::uint64_t>()),
              static_cast<unsigned long long>(motor["reply_timeout"].get<std::uint64_t>()),
              static_cast<unsigned long long>(motor["recovered"].get<std::uint64_t>()));
  std::printf(
      "| controller flood (20 V) | %llu (%llu overflows) | %llu FAULTs seen and cleared |\n",
      static_cast<unsigned long long>(inj["controller_floods"].get<std::uint64_t>()),
      static_cast<unsigned long long>(s["flood_overflows"].get<std::uint64_t>()),
      static_cast<unsigned long long>(st["motor_faults"].get<std::uint64_t>()));
  std::printf(
      "| VAL closed 400 ms | %llu | %llu device losses, %llu opens |\n",
      static_cast<unsigned long long>(inj["val_closures"].get<std::uint64_t>()),
      static_cast<unsigned long long>(st["lines"]["val"]["device_losses"].get<std::uint64_t>()),
      static_cast<unsigned long long>(st["lines"]["val"]["opens"].get<std::uint64_t>()));
  std::printf(
      "| VAL flood 300 ms at 500 Hz | %llu (%llu frames) | VAL lines counted %.0f of %.0f sent |\n",
      static_cast<unsigned long long>(inj["val_floods"].get<std::uint64_t>()),
      static_cast<unsigned long long>(inj["flood_frames"].get<std::uint64_t>()), counted, sent);
  std::printf(
      "| corrupted / truncated frames, garbage bursts | %.0f / %.0f / %.0f | %llu rejected lines "
      "|\n",
      inj["corrupted_frames"].get<double>(), inj["truncated_frames"].get<double>(),
      inj["garbage_bursts"].get<double>(),
      static_cast<unsigned long long>(e2e::sum_of(val["rejects"])));
  std::printf(
      "commands at the controller %llu (velocity %llu), non-finite %d, E2 %d, E1 %d, host "
      "overflows %d\n",
      static_cast<unsigned long long>(s["commands_sent"].get<std::uint64_t>()),
      static_cast<unsigned long long>(s["velocity_commands"].get<std::uint64_t>()),
      s["non_finite_commands"].get<int>(), s["range_errors"].get<int>(),
      s["syntax_errors"].get<int>(), s["host_overflows"].get<int>());
  std::printf(
      "RSS median first minute %.0f KiB, last minute %.0f KiB; uptime %.0f s, config generation "
      "%llu\n",
      rss_first, rss_last, st.value("uptime_s", 0.0),
      static_cast<unsigned long long>(st["config"]["generation"].get<std::uint64_t>()));
  std::printf(
      "clients: %llu connects, %llu requests, %llu watch lines, %llu mode switches, %llu reloads, "
      "%llu gazectl, %llu bad replies\n",
      static_cast<unsigned long long>(tally.connects.load()),
      static_cast<unsigned long long>(tally.requests.load()),
      static_cast<unsigned long long>(tally.watch_lines.load()),
      static_cast<unsigned long long>(tally.mode_switches.load()),
      static_cast<unsigned long long>(tally.reloads.load()),
      static_cast<unsigned long long>(tally.gazectl_runs.load()),
      static_cast<unsigned long long>(tally.bad_replies.load()));
  std::printf("gaze error over the run (faults included): rms %.3f°, p95 %.3f°, max %.3f°\n",
              s["rms_deg"].get<double>(), s["p95_deg"].get<double>(), s["max_deg"].get<double>());
  if (const char* report = std::getenv("GAZED_SOAK_REPORT")) {
    std::ofstream out(report, std::ios::trunc);
    out << json{{"duration_s", duration_s},
                {"sim", s},
                {"gazed_status", st},
                {"rss_kib", rss},
                {"rss_first_kib", rss_first},
                {"rss_last_kib", rss_last},
                {"clients",
                 {{"connects", tally.connects.load()},
                  {"requests", tally.requests.load()},
                  {"watch_lines", tally.watch_lines.load()},
                  {"mode_switches", tally.mode_switches.load()},
                  {"reloads", tally.reloads.load()},
                  {"gazectl", tally.gazectl_runs.load()},
                  {"bad_replies", tally.bad_replies.load()}}}}
               .dump(1)
        << "\n";
  }
}

}  // namespace
}  // namespace gazed::soak
