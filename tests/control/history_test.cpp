// Velocities by differencing samples `window` apart (TR394 5 eq. 6, 6.1), with jittered
// stamps, across O/T wrapping and at the A = -90° degeneracy (ERRATA 3).
#include "gazed/control/history.hpp"
#include "gazed/control/so3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gazed::control {
namespace {

kin::Loc loc_of(const kin::Vec3& p, const kin::Mat3& r) {
  kin::Transform t = kin::Transform::Identity();
  t.linear() = r;
  t.translation() = p;
  return kin::loc_from_lab_from_tool(t);  // VAL's canonical O, A, T
}

TEST(PoseHistory, LinearMotionWithJitteredStampsGivesItsVelocity) {
  PoseHistory h(64);
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> jitter(0.0, 0.010);
  const kin::Vec3 p0(1300, -98, 780), v(12.0, -86.5, 40.0);
  double t = 0;
  for (int i = 0; i < 40; ++i) {
    t += 0.038 + jitter(gen);
    const kin::Vec3 p = p0 + v * t;
    h.push(t, kin::Loc::from_val(p.x(), p.y(), p.z(), -6.4, -90, 0));
  }
  const PoseRate r = h.rate(10);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.span, 10U);
  EXPECT_NEAR(r.dt_s, h.back(0).t_s - h.back(10).t_s, 1e-15);
  EXPECT_LT((r.velocity_lab_mm_s - v).norm(), 1e-9);
  EXPECT_LT(r.angular_velocity_lab.norm(), 1e-12);
}

TEST(PoseHistory, ShortHistoryDifferencesWhatItHas) {
  PoseHistory h(16);
  EXPECT_FALSE(h.rate(10).ok());
  h.push(0.0, kin::Loc::from_val(0, 0, 0, 0, -90, 0));
  EXPECT_FALSE(h.rate(10).ok());
  h.push(0.5, kin::Loc::from_val(5, 0, 0, 0, -90, 0));
  const PoseRate r = h.rate(10);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.span, 1U);
  EXPECT_NEAR(r.velocity_lab_mm_s.x(), 10.0, 1e-12);
}

TEST(PoseHistory, OrientationRateIgnoresTheOWrapAtPlusMinus180) {
  // TOOL turning at 0.1 rad/s about LAB z while VAL's O goes through +180 to -180.
  PoseHistory h(64);
  const kin::Mat3 r0 = kin::lab_from_tool_rotation(kin::deg_to_rad(179.0), kin::deg_to_rad(-30.0), 0.0);
  const kin::Vec3 w(0, 0, 0.1);
  double previous_o = 0;
  bool wrapped = false;
  for (int i = 0; i < 60; ++i) {
    const double t = 0.04 * i;
    const kin::Loc loc = loc_of(kin::Vec3(1000, 0, 900), so3_exp(w * t) * r0);
    if (i > 0 && std::fabs(loc.o - previous_o) > kin::kPi) wrapped = true;
    previous_o = loc.o;
    h.push(t, loc);
    if (h.size() > 10) {
      const PoseRate r = h.rate(10);
      EXPECT_LT((r.angular_velocity_lab - w).norm(), 1e-9) << "sample " << i;
    }
  }
  EXPECT_TRUE(wrapped) << "the test must cross the wrap";
}

TEST(PoseHistory, OrientationRateIsSmoothThroughTheAMinus90Degeneracy) {
  // Rocking about LAB y carries A through -90°, where VAL's canonical O and T jump by 180°
  // (only O + T is determined there); the rate from the rotations stays the true one.
  PoseHistory h(64);
  const kin::Mat3 r0 = kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4), kin::deg_to_rad(-90.0), 0.0);
  const kin::Vec3 axis(0.3, 1.0, 0.2);
  const kin::Vec3 w = 0.05 * axis.normalized();
  double max_jump_o = 0;
  kin::Loc previous{};
  for (int i = 0; i < 80; ++i) {
    const double t = 0.04 * (i - 40);  // A passes -90 at t = 0
    const kin::Loc loc = loc_of(kin::Vec3(1300, -98, 780), so3_exp(w * t) * r0);
    if (i > 0) max_jump_o = std::max(max_jump_o, std::fabs(kin::wrap_pi(loc.o - previous.o)));
    previous = loc;
    h.push(t + 2.0, loc);
    if (h.size() > 10) {
      EXPECT_LT((h.rate(10).angular_velocity_lab - w).norm(), 1e-9) << "sample " << i;
    }
  }
  EXPECT_GT(max_jump_o, 1.0) << "the reported O must jump for the test to mean something";
}

TEST(PoseHistory, MeanInterval) {
  PoseHistory h(8);
  for (int i = 0; i < 20; ++i) h.push(0.05 * i, kin::Loc{});
  EXPECT_NEAR(h.mean_interval_s(4), 0.05, 1e-12);
  EXPECT_EQ(h.size(), 8U);
}

}  // namespace
}  // namespace gazed::control
