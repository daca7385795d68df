// What VAL's rounding of the joints costs at the gaze (control/joint_rounding.hpp), against
// figures worked out by hand from the lab arm's table (kinematics/puma.hpp, puma-dh.md).

#include "gazed/control/joint_rounding.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::control {
namespace {

TEST(JointRounding, AtTheZeroPoseJointOneAloneIsWorthItsLeverAndItsTurn) {
  // At zero joints with NULLTOOL, TOOL is at (650, 190.13, 975) (TR259 13.3): joint 1 turns it
  // about the LAB vertical through the origin, radius hypot(650, 190.13) = 677.24 mm. A step of
  // 0.1 deg moves it 677.24 * 0.1 * pi / 180 = 1.1820 mm and turns it 0.1 deg: seen from
  // 1000 mm, 0.06772 + 0.1 deg. The other five joints add to that, never take from it.
  const auto arm = kin::PumaModel::rochester_lab();
  const std::array<double, 6> zero{0, 0, 0, 0, 0, 0};
  const double all = joint_rounding_gaze_deg(arm, kin::nulltool(), zero, 0.1, 1000.0);
  const double j1 = std::hypot(650.0, 190.13) * 0.1 * M_PI / 180.0 / 1000.0 * 180.0 / M_PI + 0.1;
  EXPECT_NEAR(j1, 0.16772, 1e-5);
  EXPECT_GT(all, j1);
  // Six joints of at most (reach 1625 mm / 1000 mm + 1) * 0.1 deg each.
  EXPECT_LT(all, 6 * (1625.0 / 1000.0 + 1.0) * 0.1);
}

TEST(JointRounding, ScalesWithTheStepAndIsZeroWithoutOne) {
  const auto arm = kin::PumaModel::rochester_lab();
  const std::array<double, 6> q{-0.1, -0.2, 1.0, 0.0, -0.86, -1.5};
  const double one = joint_rounding_gaze_deg(arm, kin::nulltool(), q, 0.1, 850.0);
  const double two = joint_rounding_gaze_deg(arm, kin::nulltool(), q, 0.2, 850.0);
  EXPECT_GT(one, 0.0);
  EXPECT_NEAR(two / one, 2.0, 0.01);  // linear in the step at these sizes
  EXPECT_EQ(joint_rounding_gaze_deg(arm, kin::nulltool(), q, 0.0, 850.0), 0.0);
  // A nearer target: the position's share grows.
  EXPECT_GT(joint_rounding_gaze_deg(arm, kin::nulltool(), q, 0.1, 400.0), one);
}

}  // namespace
}  // namespace gazed::control
