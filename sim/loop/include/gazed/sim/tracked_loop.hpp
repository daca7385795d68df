#pragma once
// The closed loop with a tracker (issue 14): gazed's Engine against the simulated devices, and
// the simulated tracker (sim/tracker.hpp) handing it observations at their arrival times, as
// the control socket's `observe` would (the same typed command). Ground truth: the gaze error
// against the true target (the scenario's, e.g. circle-pendulum).

#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/tracker.hpp"

#include <array>
#include <cstdint>

namespace gazed::sim {

struct TrackedRunOptions {
  LoopOptions loop;  ///< world.scenario: a tracked one (circle-pendulum, circle-wander)
  TrackerFeedConfig feed;
  /// Simulated time; the truth is counted from the first frame plus settle_s to the end.
  double duration_s = 120;
  double settle_s = 1.5;
  TruthSink sink;  ///< every truth sample (optional)
  /// After each observation, send six that gazed must refuse (a non-finite time, one from the
  /// future, one older than the history, the same image again, one 0.5 ms after it, and, for
  /// pixels, one whose rays miss by centimetres): the run must be the same bit for bit.
  bool with_refusals = false;
};

struct TrackedRunResult {
  WorldStats world;                    ///< gaze error against the true target, both cameras
  std::array<ErrorStats, 2> camera{};  ///< left, right
  HostCounters host;
  MotorController::Counters controller;
  engine::Phase final_phase = engine::Phase::starting;
  double truth_from_s = 0;
  std::uint64_t frames = 0, dropped = 0, sent = 0;
  engine::TrackerStatus tracker;  ///< at the end (its counts by verdict)
  /// The accepted observations' LAB points (pixels: placed by stereo) against the true target
  /// at their image times: rms and max distance, mm; and the stereo gaps' rms, mm.
  double placement_rms_mm = 0, placement_max_mm = 0, gap_rms_mm = 0;
  /// The stabilizer's target (the tracker's estimate) against the true target, every 10 ms
  /// of the truth window: rms, mm.
  double estimate_rms_mm = 0, estimate_velocity_rms_mm_s = 0;
  double estimate_lateral_rms_mm = 0;  ///< of it, across LAB x (LAB y and z)
  /// Velocity changes that reached the controller in the truth window beyond motors.limits
  /// (velocity, or
  /// acceleration over the time since the axis's previous change, 0.001 °/s of rounding
  /// allowed); and the largest |velocity| commanded, per axis.
  std::uint64_t beyond_limits = 0;
  double first_beyond_s = -1;  ///< when the first was, s
  std::array<double, 3> max_command_dps{};
  /// With feed.stop_s inside the run: the stabilizer's target when the run ends (the held
  /// estimate), its speed then, and the gaze error against it from the target's coming to
  /// rest (stop + coast + stop + 1 s) to the end: the head stabilizes on the last estimate.
  kin::Vec3 held_target_mm = kin::Vec3::Zero();
  double held_target_speed_mm_s = 0;
  double held_rms_deg = 0, held_max_deg = 0;
  bool stale_at_end = false;
};

TrackedRunResult run_tracked(const TrackedRunOptions& options);

}  // namespace gazed::sim
