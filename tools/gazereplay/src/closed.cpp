// A VAL-only input replayed closing the loop (docs/replay.md "A VAL capture alone"): the
// capture's VAL line into gazed's Engine, the simulated motor controller and head answering,
// on the virtual clock of sim/loop's ClosedLoop.

#include "gazed/config/head_file.hpp"
#include "gazed/engine/config_binding.hpp"
#include "gazed/engine/val_ingest.hpp"
#include "gazed/replay/replay.hpp"
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/world_config.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace gazed::replay {

bool val_only(const Input& input) {
  for (const auto& r : input.capture.records)
    if (drivers::is_motor_port(r.port)) return false;
  return true;
}

namespace {

/// The capture's VAL chunks, and the poses the host would take from them (its own ingest: the
/// same stamps and ages), as the simulated world's arm.
std::shared_ptr<sim::ValPlayback> playback_of(const Input& input, const config::Config& config) {
  auto p = std::make_shared<sim::ValPlayback>();
  engine::ValIngest ingest(config);
  double last = -std::numeric_limits<double>::infinity();
  for (const auto& r : input.capture.records) {
    if (r.port != drivers::CapturePort::val || r.dir != drivers::CaptureDirection::rx) continue;
    p->chunks.push_back({r.t_s, r.bytes});
    for (const engine::ValFrame& f : ingest.on_bytes(r.t_s, r.bytes, last)) {
      if (!f.loc || !(f.t_s - f.age_s > last)) continue;
      last = f.t_s - f.age_s;
      p->poses.push_back({last, *f.loc});
    }
  }
  const Eigen::Vector3d target = engine::target_lab_mm(config.stabilization);
  p->target = {target, engine::target_velocity_lab_mm_s(config.stabilization)};
  return p;
}

}  // namespace

ClosedLoopReplay replay_closed_loop(const Input& input, const config::Config& config,
                                    const Progress& progress, const sim::RecordSink& record) {
  if (config.val.protocol != config::Protocol::robotalk)
    throw std::runtime_error(
        "a VAL-only capture replays closing the loop with robotalk only: probocom's answers "
        "are to the live run's requests");
  const auto g = config::resolve_head_profile(config.head.profile);
  if (!g.ok()) throw std::runtime_error("head.profile: " + g.error_message());
  sim::LoopOptions o;
  o.config = config;
  o.world = sim::world_config(config, *g.geometry);
  const auto playback = playback_of(input, config);
  if (playback->poses.empty())
    throw std::runtime_error(input.source + ": no VAL location in the capture to replay");
  o.world.val_playback = playback;
  o.truth_from_ready = true;
  o.keep_motor_tx = false;
  if (const std::string problem = sim::check(o); !problem.empty())
    throw std::runtime_error(problem);

  ClosedLoopReplay out;
  out.poses = playback->poses.size();
  sim::ClosedLoop loop(o);
  loop.set_command_sink([&](double t_s, std::string_view line) {
    if (!out.sent.empty() && out.sent.back().t_s == t_s)
      out.sent.back().bytes += line;
    else
      out.sent.push_back(TimedChunk{t_s, drivers::CapturePort::motor, std::string(line)});
  });
  if (record) loop.set_record_sink(record);
  double next_report = 0;
  loop.run_until(input.end_s, [&](double t) {
    if (progress.report && t >= next_report) {
      progress.report(t, input.end_s);
      next_report = t + input.end_s / 100.0;
    }
  });
  loop.finish_record();
  if (progress.report) progress.report(input.end_s, input.end_s);
  out.truth = loop.world().summary();
  out.truth_from_s = loop.world().truth_from_s();
  return out;
}

}  // namespace gazed::replay
