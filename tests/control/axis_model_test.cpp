// The dead-reckoned axis against a numerical integration of v' = (v_c - v) / tau.
#include "gazed/control/axis_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::control {
namespace {

/// Runge-Kutta (4th order) integration of (angle, velocity)' = (velocity, (command - velocity) / tau)
/// with 10 us steps: the independent reference.
struct Integrated {
  double angle = 0, velocity = 0;
  void run(double command, double tau, double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / 1e-5));
    const double h = seconds / steps;
    auto dv = [&](double v) { return (command - v) / tau; };
    for (int i = 0; i < steps; ++i) {
      const double k1x = velocity, k1v = dv(velocity);
      const double k2x = velocity + 0.5 * h * k1v, k2v = dv(velocity + 0.5 * h * k1v);
      const double k3x = velocity + 0.5 * h * k2v, k3v = dv(velocity + 0.5 * h * k2v);
      const double k4x = velocity + h * k3v, k4v = dv(velocity + h * k3v);
      angle += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      velocity += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
};

TEST(AxisModel, FollowsTheFirstOrderLag) {
  AxisModel m(0.020, -1.0, 1.0);
  m.reset(0.0, 0.1, 0.0);
  m.command(0.010, 0.2);
  m.command(0.050, -0.1);
  Integrated ref{0.1, 0.0};
  ref.run(0.0, 0.020, 0.010);
  ref.run(0.2, 0.020, 0.040);
  EXPECT_NEAR(m.angle_at(0.050), ref.angle, 1e-12);
  EXPECT_NEAR(m.velocity_at(0.050), ref.velocity, 1e-12);
  ref.run(-0.1, 0.020, 0.030);
  EXPECT_NEAR(m.angle_at(0.080), ref.angle, 1e-12);
  // One time constant after a step the velocity has covered 1 - 1/e of it.
  EXPECT_NEAR(m.velocity_at(0.070), -0.1 + (m.velocity_at(0.050) + 0.1) * std::exp(-1.0), 1e-12);
}

TEST(AxisModel, ZeroLagFollowsAtOnce) {
  AxisModel m(0.0, -1.0, 1.0);
  m.reset(1.0, 0.0);
  m.command(1.0, 0.5);
  EXPECT_NEAR(m.angle_at(1.2), 0.1, 1e-15);
  EXPECT_EQ(m.velocity_at(1.2), 0.5);
}

TEST(AxisModel, ReadBackCorrectsTheAngleAtItsTime) {
  AxisModel m(0.020, -1.0, 1.0);
  m.reset(0.0, 0.0);
  m.command(0.0, 0.3);
  const double before = m.angle_at(0.2);
  m.observe(0.1, m.angle_at(0.1) + 0.01, 1.0);
  EXPECT_NEAR(m.angle_at(0.2), before + 0.01, 1e-12);
  m.observe(0.15, m.angle_at(0.15) - 0.02, 0.5);
  EXPECT_NEAR(m.angle_at(0.2), before + 0.01 - 0.01, 1e-12);
}

TEST(AxisModel, AnExecutionReportMovesACommandToItsTrueTime) {
  // Commands assumed to take effect at 10 and 50 ms were executed at 12 and 53 ms: after the
  // reports the model is the lag integrated with the true times.
  AxisModel m(0.020, -1.0, 1.0);
  m.reset(0.0, 0.0, 0.0);
  m.command(0.010, 0.2);
  m.command(0.050, -0.1);
  m.executed(0.012, 0.2);
  m.executed(0.053, -0.1);
  Integrated ref{0.0, 0.0};
  ref.run(0.0, 0.020, 0.012);
  ref.run(0.2, 0.020, 0.041);
  ref.run(-0.1, 0.020, 0.027);
  EXPECT_NEAR(m.angle_at(0.080), ref.angle, 1e-12);
  EXPECT_NEAR(m.velocity_at(0.080), ref.velocity, 1e-12);
}

TEST(AxisModel, ACommandNeverExecutedIsTakenOut) {
  // 0.3 was replaced on the line by 0.4 before it was sent: only 0.4 is reported executed.
  AxisModel m(0.0, -1.0, 1.0);
  m.reset(0.0, 0.0, 0.0);
  m.command(0.010, 0.3);
  m.command(0.020, 0.4);
  m.executed(0.025, 0.4);
  EXPECT_NEAR(m.angle_at(0.125), 0.4 * 0.100, 1e-15);
  m.executed(0.030, 0.3);  // not (or no longer) ours: ignored
  EXPECT_NEAR(m.angle_at(0.125), 0.4 * 0.100, 1e-15);
}

TEST(AxisModel, UnknownUntilTheFirstReading) {
  AxisModel m(0.020, -1.0, 1.0);
  EXPECT_FALSE(m.known());
  m.observe(2.0, 0.25, 0.5);  // the first reading is taken whole, at rest
  EXPECT_TRUE(m.known());
  EXPECT_EQ(m.angle_at(3.0), 0.25);
}

TEST(AxisModel, StopsAtItsLimits) {
  AxisModel m(0.0, -0.5, 0.5);
  m.reset(0.0, 0.4);
  m.command(0.0, 1.0);
  EXPECT_EQ(m.angle_at(1.0), 0.5);
  EXPECT_EQ(m.velocity_at(1.0), 0.0);
}

}  // namespace
}  // namespace gazed::control
