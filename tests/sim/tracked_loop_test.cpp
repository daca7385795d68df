// The closed loop with the simulated tracker (sim/loop/tracked_loop.hpp, issue 14): gazed
// following a pendulum seen in pixels with latency, the comparison without latency
// compensation, refused observations that leave the run unchanged, and a stopped stream.
#include "gazed/sim/tracked_loop.hpp"

#include "gazed/sim/world_config.hpp"

#include <gtest/gtest.h>

namespace gazed::sim {
namespace {

TrackedRunOptions pendulum(double duration_s) {
  TrackedRunOptions o;
  o.loop = simulation_options(config::defaults(), kin::HeadGeometry{});
  o.loop.world.scenario = "circle-pendulum";
  o.duration_s = duration_s;  // the tracker: TrackerFeedConfig's defaults
  return o;
}

std::uint64_t accepted(const TrackedRunResult& r) { return r.tracker.counts[0]; }

TEST(TrackedLoop, LatencyCompensationFollowsAPendulumSeenInPixels) {
  TrackedRunOptions o = pendulum(30);
  const TrackedRunResult with = run_tracked(o);
  o.loop.config.tracker.compensate_latency = false;
  const TrackedRunResult without = run_tracked(o);
  // 30 frames a second for 29.5 s, 5 % dropped; every one that came was taken (the last
  // three may still be on their way when the run ends).
  EXPECT_NEAR(static_cast<double>(with.frames), 29.5 * 30, 2);
  EXPECT_NEAR(static_cast<double>(with.dropped) / static_cast<double>(with.frames), 0.05, 0.02);
  EXPECT_LE(accepted(with), with.frames - with.dropped);
  EXPECT_GE(accepted(with) + 3, with.frames - with.dropped);
  EXPECT_EQ(with.tracker.counts[0], with.sent);  // nothing refused
  EXPECT_EQ(with.tracker.counts, without.tracker.counts);
  // Placed at the camera poses of their moment, within what 0.5 px gives at 84 cm (depth
  // about 3 mm a pixel pair; TR259 11: 20 mm a pixel at 2 m).
  EXPECT_LT(with.placement_rms_mm, 5.0);
  EXPECT_LT(with.gap_rms_mm, 1.5);
  // The gaze: 60 ms at the pendulum's 235 mm/s is 14 mm at 84 cm, about 1 deg at the swing's
  // centre, if nothing is compensated.
  EXPECT_LT(with.world.rms_deg, 0.15);
  EXPECT_GT(without.world.rms_deg, 3.0 * with.world.rms_deg);
  EXPECT_EQ(with.beyond_limits, 0u);
  EXPECT_EQ(with.world.range_errors, 0u);
  EXPECT_EQ(with.final_phase, engine::Phase::stabilizing);
}

TEST(TrackedLoop, RefusedObservationsNeverMoveTheHead) {
  for (bool pixels : {true, false}) {
    TrackedRunOptions o = pendulum(8);
    o.feed.pixels = pixels;
    const TrackedRunResult clean = run_tracked(o);
    o.with_refusals = true;
    const TrackedRunResult noisy = run_tracked(o);
    const std::uint64_t n = accepted(clean);
    ASSERT_GT(n, 200u);
    EXPECT_EQ(accepted(noisy), n);
    using V = control::ObservationVerdict;
    auto count = [&](V v) { return noisy.tracker.counts[static_cast<std::size_t>(v)]; };
    EXPECT_EQ(count(V::non_finite), n);
    EXPECT_EQ(count(V::from_future), n);
    EXPECT_EQ(count(V::older_than_history), n);
    EXPECT_EQ(count(V::out_of_order), n);
    EXPECT_EQ(count(V::too_fast), n);
    EXPECT_EQ(count(V::gap_too_large), pixels ? n : 0u);
    // The same run, bit for bit: the same errors and the same commands.
    EXPECT_EQ(noisy.world.rms_deg, clean.world.rms_deg);
    EXPECT_EQ(noisy.world.max_deg, clean.world.max_deg);
    EXPECT_EQ(noisy.host.command_lines, clean.host.command_lines);
    EXPECT_EQ(noisy.max_command_dps, clean.max_command_dps);
  }
}

TEST(TrackedLoop, AStoppedStreamLeavesTheHeadOnTheLastEstimate) {
  TrackedRunOptions o = pendulum(16);
  o.feed.pixels = false;
  o.feed.stop_s = 8;
  const TrackedRunResult r = run_tracked(o);
  EXPECT_TRUE(r.stale_at_end);
  EXPECT_EQ(r.held_target_speed_mm_s, 0.0);
  // The arm goes on circling: the head stabilizes on the held point as on a fixed target.
  EXPECT_LT(r.held_rms_deg, 0.03);
  EXPECT_EQ(r.beyond_limits, 0u);
  EXPECT_EQ(r.world.range_errors, 0u);
  // Held within a stop's travel of where the pendulum was when the last frame was taken.
  const double swing_mm = (r.held_target_mm - kCircleTarget).norm();
  EXPECT_LT(swing_mm, 150 + 0.235 * (200 + 500) / 2 + 10);
}

}  // namespace
}  // namespace gazed::sim
