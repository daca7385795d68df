// `gazesim track`: gazed following a target streamed by the simulated tracker (issue 14;
// sim/loop/tracked_loop.hpp), the arm on TR394 7's circle. With --compare the same run again
// with tracker.compensate_latency false (each observation taken as of its arrival), one row
// each, and the ratio of their gaze errors. docs/stabilization.md "Tracked targets".

#include "track.hpp"

#include "gazed/common/cli.hpp"
#include "gazed/sim/tracked_loop.hpp"
#include "options.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

namespace gazesim {

namespace {

using namespace gazed;
using Json = nlohmann::ordered_json;

struct TrackOptions {
  std::string config_path;
  std::string observe = "pixels", target = "pendulum";
  double duration_s = 120, rate_hz = 30, latency_ms = 60, jitter_ms = 10, pixel_noise = 0.5,
         lab_noise_mm = 0.5, drop = 0.05, start_s = 0.5;
  double stop_at_s = -1;
  std::int64_t seed = 1;
  bool compare = false, json = false;
  std::string csv_path;
};

Json row_json(const TrackOptions& t, bool compensated, const sim::TrackedRunResult& r) {
  Json counts = Json::object();
  for (std::size_t i = 0; i < r.tracker.counts.size(); ++i)
    counts[control::to_string(static_cast<control::ObservationVerdict>(i))] = r.tracker.counts[i];
  Json j{{"observe", t.observe},
         {"target", t.target},
         {"latency_compensation", compensated},
         {"duration_s", t.duration_s},
         {"seed", t.seed},
         {"rms_deg", r.world.rms_deg},
         {"p95_deg", r.world.p95_deg},
         {"max_deg", r.world.max_deg},
         {"rms_mm", r.world.rms_mm},
         {"truth_from_s", r.truth_from_s},
         {"frames", r.frames},
         {"dropped", r.dropped},
         {"sent", r.sent},
         {"observations", counts},
         {"placement_rms_mm", r.placement_rms_mm},
         {"placement_max_mm", r.placement_max_mm},
         {"gap_rms_mm", r.gap_rms_mm},
         {"estimate_rms_mm", r.estimate_rms_mm},
         {"estimate_velocity_rms_mm_s", r.estimate_velocity_rms_mm_s},
         {"estimate_lateral_rms_mm", r.estimate_lateral_rms_mm},
         {"beyond_limits", r.beyond_limits},
         {"first_beyond_limits_s", r.first_beyond_s},
         {"max_command_dps", r.max_command_dps},
         {"range_errors", r.world.range_errors},
         {"limit_stops", r.controller.limit_stops},
         {"state", engine::to_string(r.final_phase)}};
  if (t.stop_at_s >= 0) {
    j["stopped_at_s"] = t.stop_at_s;
    j["target_stale"] = r.stale_at_end;
    j["held_target_mm"] = {r.held_target_mm.x(), r.held_target_mm.y(), r.held_target_mm.z()};
    j["held_target_speed_mm_s"] = r.held_target_speed_mm_s;
    j["held_rms_deg"] = r.held_rms_deg;
    j["held_max_deg"] = r.held_max_deg;
  }
  return j;
}

}  // namespace

int track_main(int argc, char** argv) {
  CLI::App app{"gazesim track: gazed following a target streamed by the simulated tracker"};
  TrackOptions t;
  app.add_option("--config", t.config_path, "gazed's configuration (default: the defaults)")
      ->check(cli::regular_file());
  app.add_option("--observe", t.observe, "pixels (stereo) or lab (LAB points)")
      ->check(cli::one_of({"pixels", "lab"}));
  app.add_option("--target", t.target, "pendulum (150 mm, 4 s) or wander (a random smooth path)")
      ->check(cli::one_of({"pendulum", "wander"}));
  app.add_option("--duration", t.duration_s, "simulated seconds")
      ->check(cli::positive(7 * 86400.0));
  app.add_option("--rate-hz", t.rate_hz, "tracker frames per second")->check(cli::positive(10000));
  app.add_option("--latency-ms", t.latency_ms, "image to arrival, mean")
      ->check(cli::non_negative(1000));
  app.add_option("--jitter-ms", t.jitter_ms, "arrival uniform in latency ± this")
      ->check(cli::non_negative(1000));
  app.add_option("--pixel-noise", t.pixel_noise, "pixel noise sigma, px")
      ->check(cli::non_negative(100));
  app.add_option("--lab-noise", t.lab_noise_mm, "LAB point noise sigma, mm")
      ->check(cli::non_negative(1000));
  app.add_option("--drop", t.drop, "probability a frame is lost")->check(cli::probability());
  app.add_option("--stop-at", t.stop_at_s, "the stream stops here, s")->check(cli::non_negative());
  app.add_option("--seed", t.seed, "world and tracker seed")->check(cli::whole(0, 2147483647));
  app.add_flag("--compare", t.compare, "also run without latency compensation");
  app.add_flag("--json", t.json, "one JSON object per run");
  app.add_option("--csv", t.csv_path, "the gaze error every 10 ms of the (first) run");
  if (const int rc = cli::parse(app, argc, argv); rc >= 0) return rc;

  Options o;
  o.config_path = t.config_path;
  o.seed = t.seed;
  std::string error;
  const auto run = make_run(o, error);
  if (!run) {
    std::fprintf(stderr, "gazesim track: %s\n", error.c_str());
    return 2;
  }
  sim::TrackedRunOptions to;
  to.loop = run->loop;
  to.loop.world.scenario = "circle-" + t.target;
  to.duration_s = t.duration_s;
  sim::TrackerFeedConfig& f = to.feed;
  f.pixels = t.observe == "pixels";
  f.rate_hz = t.rate_hz;
  f.latency_s = t.latency_ms / 1000.0;
  f.jitter_s = t.jitter_ms / 1000.0;
  f.pixel_noise_px = t.pixel_noise;
  f.lab_noise_mm = t.lab_noise_mm;
  f.drop_prob = t.drop;
  f.start_s = t.start_s;
  if (t.stop_at_s >= 0) f.stop_s = t.stop_at_s;
  f.seed = static_cast<std::uint64_t>(t.seed);
  if (!t.json) {
    std::printf(
        "| observe | target | latency compensation | rms ° | p95 ° | max ° | accepted | "
        "refused | beyond limits |\n|---|---|---|---|---|---|---|---|---|\n");
  }
  double rms[2] = {0, 0};
  for (const bool compensated : {true, false}) {
    if (!compensated && !t.compare) break;
    sim::TrackedRunOptions ro = to;
    ro.loop.config.tracker.compensate_latency = compensated;
    std::FILE* csv =
        compensated && !t.csv_path.empty() ? std::fopen(t.csv_path.c_str(), "w") : nullptr;
    if (csv) {
      std::fprintf(csv, "t_s,error_left_deg,error_right_deg,tilt_deg,pan_left_deg,pan_right_deg\n");
      ro.sink = [csv, n = 0](const sim::TruthRecord& rec) mutable {
        if (n++ % 10 == 0)
          std::fprintf(csv, "%.3f,%.5f,%.5f,%.4f,%.4f,%.4f\n", rec.t_s, rec.error_deg[0],
                       rec.error_deg[1], rec.motor_deg[0], rec.motor_deg[1], rec.motor_deg[2]);
      };
    }
    const sim::TrackedRunResult r = sim::run_tracked(ro);
    if (csv) std::fclose(csv);
    rms[compensated ? 0 : 1] = r.world.rms_deg;
    if (t.json) {
      std::cout << row_json(t, compensated, r).dump() << "\n";
      continue;
    }
    const std::uint64_t accepted = r.tracker.counts[0];
    std::uint64_t refused = 0;
    for (std::size_t i = 1; i < r.tracker.counts.size(); ++i) refused += r.tracker.counts[i];
    std::printf("| %s | %s | %s | %.4f | %.4f | %.4f | %llu | %llu | %llu |\n", t.observe.c_str(),
                t.target.c_str(), compensated ? "yes" : "no", r.world.rms_deg, r.world.p95_deg,
                r.world.max_deg, static_cast<unsigned long long>(accepted),
                static_cast<unsigned long long>(refused),
                static_cast<unsigned long long>(r.beyond_limits));
    if (t.stop_at_s >= 0)
      std::printf(
          "\nstream stopped at %.1f s: target %s, held at (%.1f, %.1f, %.1f) mm moving "
          "%.3f mm/s; gaze on it rms %.4f °, max %.4f °\n\n",
          t.stop_at_s, r.stale_at_end ? "stale" : "not stale", r.held_target_mm.x(),
          r.held_target_mm.y(), r.held_target_mm.z(), r.held_target_speed_mm_s, r.held_rms_deg,
          r.held_max_deg);
    std::fflush(stdout);
  }
  if (t.compare && !t.json && rms[0] > 0)
    std::printf("\nwithout compensation / with: %.1fx\n", rms[1] / rms[0]);
  return 0;
}

}  // namespace gazesim
