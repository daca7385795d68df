// The acceptance numbers, as correctness bounds of a deterministic simulation: gazed's
// defaults (its Engine in the closed loop, sim/loop/) on TR394 7's circle, robotalk at 9600
// baud, motor lag 20 ms, 10 minutes simulated.
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/world_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gazed::sim {
namespace {

/// gazed's defaults on the circle. The gaze error is counted from 5 s, as gazed's embedded
/// simulator and the e2e tests count it: gazed is on target after 0.24 s, but the circle then
/// starts from rest (kStartRampS) while gazed's filter is still settling, and that start-up
/// transient (0.16° at 0.5 s with the shipped filter) is not stabilization. The bounds below
/// are those of sim's own host, which started on target and counted from 0.
LoopOptions circle(control::Method m, const config::Config& base = config::defaults()) {
  config::Config c = base;
  c.simulator.scenario = config::Scenario::circle;
  c.stabilization.mode = m;
  LoopOptions o = simulation_options(c, kin::HeadGeometry{});
  o.world.truth_from_s = 5.0;
  return o;
}

constexpr double kTenMinutesS = 600.0;

TEST(Acceptance, PredictiveOnTheCircle) {
  const LoopResult p = run_closed_loop(circle(control::Method::predictive), kTenMinutesS);
  EXPECT_LE(p.world.rms_deg, 0.05);
  EXPECT_LE(p.world.max_deg, 0.15);
  EXPECT_LE(std::fabs(p.world.drift_deg), 0.02);
  EXPECT_EQ(p.world.faults, 0U);
  EXPECT_EQ(p.final_phase, engine::Phase::stabilizing);
  // At least 20 times lower RMS than the reports' differencing + PID in the same world.
  const LoopResult d = run_closed_loop(circle(control::Method::differencing), kTenMinutesS);
  EXPECT_GE(d.world.rms_deg, 20.0 * p.world.rms_deg)
      << d.world.rms_deg << " vs " << p.world.rms_deg;
}

/// Per axis, the mean of the signed error (aim minus motor) over each revolution.
std::vector<std::array<double, 3>> per_revolution_means(const LoopOptions& o) {
  std::vector<std::array<double, 3>> sums;
  std::vector<int> counts;
  run_closed_loop(
      o, kTenMinutesS,
      [&](const TruthRecord& r) {
        const auto k = static_cast<std::size_t>(r.t_s / kCirclePeriodS);
        if (sums.size() <= k) {
          sums.resize(k + 1, {0, 0, 0});
          counts.resize(k + 1, 0);
        }
        for (std::size_t a = 0; a < 3; ++a) sums[k][a] += r.aim_deg[a] - r.motor_deg[a];
        ++counts[k];
      },
      true);
  sums.pop_back();  // the last revolution is incomplete
  for (std::size_t k = 0; k < sums.size(); ++k)
    for (double& s : sums[k]) s /= counts[k];
  return sums;
}

TEST(Acceptance, TheJacobianMethodDriftsDifferencingDoesNot) {
  // TR394 7: "the left pan motor and the right pan motor slowly diverge from the target" with
  // the Jacobian; differencing recomputes the aim from each location and does not accumulate.
  // Both are velocity-only: an error accumulates also whenever the time a command is in force
  // differs from the interval its velocity was measured over in step with the motion, as on
  // 9600-baud lines with VAL's variable-length frames (docs/stabilization.md "Drift"). With
  // regular timing (VAL fields in fixed columns, a 19200-baud motor line) the Jacobian's own
  // error dominates. sim's own host wrote its commands back to back and differencing moved by
  // less than 0.04° there in ten minutes; gazed's host reads the angles back (15 P a second on
  // the same line) and keeps two commands in flight, which shifts the effect times again
  // (0.2-0.3° on the pans and the tilt in ten minutes, gazesim --method differencing
  // --val-field-width 8 --motor-baud 19200): differencing's change is bounded by a tenth of
  // the Jacobian's in the same world instead.
  std::array<std::array<double, 3>, 2> change{};  // differencing, jacobian
  for (control::Method m : {control::Method::differencing, control::Method::jacobian}) {
    config::Config c = config::defaults();
    c.motors.baud = 19200;
    LoopOptions o = circle(m, c);
    o.world.val.field_width = 8;
    const auto means = per_revolution_means(o);
    ASSERT_GT(means.size(), 50U);
    for (std::size_t a = 0; a < 3; ++a)
      change[m == control::Method::jacobian][a] = means.back()[a] - means[1][a];
  }
  const std::array<double, 3>& jc = change[1];
  EXPECT_GT(std::fabs(jc[0]), 5.0);  // the tilt wanders off
  EXPECT_GT(jc[1] * jc[2] < 0 ? 1 : 0, 0) << "the pans diverge: " << jc[1] << ", " << jc[2];
  EXPECT_GT(std::fabs(jc[2] - jc[1]), 5.0);
  const double jacobian_change = std::max({std::fabs(jc[0]), std::fabs(jc[1]), std::fabs(jc[2])});
  for (std::size_t a = 0; a < 3; ++a)
    EXPECT_LT(std::fabs(change[0][a]), 0.1 * jacobian_change) << "differencing, axis " << a;
  // In the default world, by the drift measure, the Jacobian's drift is still more
  // than ten times differencing's.
  const LoopResult d = run_closed_loop(circle(control::Method::differencing), kTenMinutesS);
  const LoopResult j = run_closed_loop(circle(control::Method::jacobian), kTenMinutesS);
  EXPECT_GT(j.world.drift_deg, 5.0);
  EXPECT_GT(std::fabs(j.world.drift_deg), 10.0 * std::fabs(d.world.drift_deg));
}

TEST(Acceptance, PredictiveDoesNotDriftInAnyAxisOverTenMinutes) {
  const auto means = per_revolution_means(circle(control::Method::predictive));
  // Ten minutes of 10.9 s revolutions: 55 of them (the first is the start-up slew's).
  ASSERT_GT(means.size(), 50U);
  for (std::size_t a = 0; a < 3; ++a)
    EXPECT_LT(std::fabs(means.back()[a] - means[1][a]), 0.005) << a;
}

}  // namespace
}  // namespace gazed::sim
