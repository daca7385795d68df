// The acceptance numbers, as correctness bounds of a deterministic simulation:
// TR394 7's circle, robotalk at 9600 baud, motor lag 20 ms, 10 minutes simulated.
#include "gazed/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gazed::sim {
namespace {

SimConfig circle(control::Method m) {
  SimConfig c;
  c.scenario = "circle";
  c.method = m;
  c.duration_s = 600.0;
  c.seed = 1;
  c.val.protocol = ValProtocol::robotalk;
  c.val.baud = 9600;
  c.motor_baud = 9600;
  c.motor.lag_s = 0.020;
  c.stabilizer.motor_lag_s = 0.020;
  return c;
}

TEST(Acceptance, PredictiveOnTheCircle) {
  const SimResult p = run_simulation(circle(control::Method::predictive));
  EXPECT_LE(p.all.rms_deg, 0.05);
  EXPECT_LE(p.all.max_deg, 0.15);
  EXPECT_LE(std::fabs(p.drift_deg), 0.02);
  EXPECT_EQ(p.faults, 0U);
  // At least 20 times lower RMS than the reports' differencing + PID in the same world.
  const SimResult d = run_simulation(circle(control::Method::differencing));
  EXPECT_GE(d.all.rms_deg, 20.0 * p.all.rms_deg) << d.all.rms_deg << " vs " << p.all.rms_deg;
}

/// Per-camera mean of the signed pan error (aim minus motor) over consecutive revolutions.
std::vector<std::array<double, 3>> per_revolution_means(const SimConfig& c) {
  std::vector<std::array<double, 3>> sums;
  std::vector<int> counts;
  run_simulation(c, [&](const SimTruthRecord& r) {
    const auto k = static_cast<std::size_t>(r.t_s / 10.9);
    if (sums.size() <= k) {
      sums.resize(k + 1, {0, 0, 0});
      counts.resize(k + 1, 0);
    }
    for (std::size_t a = 0; a < 3; ++a) sums[k][a] += r.aim_deg[a] - r.motor_deg[a];
    ++counts[k];
  });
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
  // regular timing (VAL fields in fixed columns, a 19200-baud motor line) only the Jacobian's
  // own error remains.
  for (control::Method m : {control::Method::differencing, control::Method::jacobian}) {
    SimConfig c = circle(m);
    c.val.field_width = 8;
    c.motor_baud = 19200;
    c.stabilizer.motor_baud = 19200;
    const auto means = per_revolution_means(c);
    ASSERT_GT(means.size(), 50U);
    std::array<double, 3> change{};
    for (std::size_t a = 0; a < 3; ++a) change[a] = means.back()[a] - means[1][a];
    if (m == control::Method::differencing) {
      for (std::size_t a = 0; a < 3; ++a) EXPECT_LT(std::fabs(change[a]), 0.1) << "axis " << a;
    } else {
      EXPECT_GT(std::fabs(change[0]), 5.0);         // the tilt wanders off
      EXPECT_GT(change[1] * change[2] < 0 ? 1 : 0, 0) << "the pans diverge: " << change[1] << ", " << change[2];
      EXPECT_GT(std::fabs(change[2] - change[1]), 5.0);
    }
  }
  // In the default world, by the drift measure, the Jacobian's drift is still more
  // than ten times differencing's.
  const SimResult d = run_simulation(circle(control::Method::differencing));
  const SimResult j = run_simulation(circle(control::Method::jacobian));
  EXPECT_GT(j.drift_deg, 5.0);
  EXPECT_GT(std::fabs(j.drift_deg), 10.0 * std::fabs(d.drift_deg));
}

TEST(Acceptance, PredictiveDoesNotDriftInAnyAxisOverTenMinutes) {
  const auto means = per_revolution_means(circle(control::Method::predictive));
  for (std::size_t a = 0; a < 3; ++a) EXPECT_LT(std::fabs(means.back()[a] - means[1][a]), 0.005) << a;
}

}  // namespace
}  // namespace gazed::sim
