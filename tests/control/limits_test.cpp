#include "gazed/control/axis_model.hpp"
#include "gazed/control/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gazed::control {
namespace {

const AxisLimits kLimits{-0.6, 0.6, 1.5, 15.0};

TEST(Limits, StoppingSpeedSolvesTheStoppingDistance) {
  for (double d : {0.001, 0.05, 0.3}) {
    for (double r : {0.0, 0.05, 0.2}) {
      const double v = stopping_speed(d, 10.0, r);
      EXPECT_NEAR(v * r + v * v / (2.0 * 10.0), d, 1e-12);
    }
  }
  EXPECT_EQ(stopping_speed(0.0, 10.0, 0.1), 0.0);
  EXPECT_EQ(stopping_speed(-0.1, 10.0, 0.1), 0.0);
}

TEST(Limits, VelocityAndAccelerationBounds) {
  LimitedVelocity v = limit_velocity(5.0, kLimits, {0.0, 0.0}, 0.02, 0.05, 1.4, 1.0);
  EXPECT_EQ(v.velocity_rad_s, 1.5);
  EXPECT_TRUE(v.limited);
  v = limit_velocity(1.0, kLimits, {0.0, 0.0}, 0.02, 0.05, 0.0, 0.04);  // at most 15 * 0.04 = 0.6 more
  EXPECT_NEAR(v.velocity_rad_s, 0.6, 1e-15);
  v = limit_velocity(0.1, kLimits, {0.0, 0.0}, 0.02, 0.05, 0.0, 0.04);
  EXPECT_EQ(v.velocity_rad_s, 0.1);
  EXPECT_FALSE(v.limited);
}

TEST(Limits, NonFiniteDesiredBecomesZero) {
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    const LimitedVelocity v = limit_velocity(bad, kLimits, {0.0, 0.0}, 0.02, 0.05, 0.0, 1.0);
    EXPECT_EQ(v.velocity_rad_s, 0.0);
    EXPECT_TRUE(v.limited);
  }
}

TEST(Limits, OnlyMotionTowardsALimitIsRestricted) {
  // At the upper limit: no further up, but down is free.
  EXPECT_EQ(limit_velocity(0.5, kLimits, {0.6, 0.0}, 0.02, 0.05, 0.0, 1.0).velocity_rad_s, 0.0);
  EXPECT_EQ(limit_velocity(-0.5, kLimits, {0.6, 0.0}, 0.02, 0.05, 0.0, 1.0).velocity_rad_s, -0.5);
}

TEST(Limits, AnAxisDrivenAtALimitSlowsToAStopInside) {
  // A lagged axis commanded every 40 ms towards the upper limit at full speed, the command
  // limited from the axis's angle and velocity where it takes effect, never passes the limit.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> start(-0.6, 0.5);
  for (int run = 0; run < 50; ++run) {
    AxisModel axis(0.020, -10, 10);  // the plant: no hard stop of its own
    axis.reset(0.0, start(gen));
    double previous = 0, max_angle = -1;
    for (int k = 0; k < 200; ++k) {
      const double t = 0.04 * k;
      const AxisMotion now{axis.angle_at(t), axis.velocity_at(t)};
      const LimitedVelocity v = limit_velocity(10.0, kLimits, now, 0.020, 1.5 * 0.04 + 0.020, previous, 0.04);
      axis.command(t, v.velocity_rad_s);
      previous = v.velocity_rad_s;
      for (int s = 0; s < 40; ++s) max_angle = std::max(max_angle, axis.angle_at(t + 0.001 * s));
    }
    EXPECT_LE(max_angle, 0.6) << run;
    EXPECT_GT(max_angle, 0.55) << run;  // and it does get close
  }
}

}  // namespace
}  // namespace gazed::control
