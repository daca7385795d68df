// The simulated arm's joints (issue 13): the joints ArmJoints gives put TOOL back where the
// scenario has it through the host's own forward kinematics (PumaModel::loc_from_joints), and
// P frames are the C frame's motion rounded in joint space.

#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"
#include "gazed/sim/arm_joints.hpp"
#include "gazed/sim/scenario.hpp"
#include "gazed/sim/val_sensor.hpp"
#include "gazed/sim/wire_format.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::sim {
namespace {

/// The lab's arm with the default head.tool (NULLTOOL).
ArmSetup lab_arm() { return ArmSetup{kin::PumaModel::rochester_lab(), kin::nulltool()}; }

double position_error_mm(const kin::Loc& a, const kin::Loc& b) {
  return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z);
}

TEST(ArmJoints, JointsOfTheCirclePutToolBackThroughTheHostsForwardKinematics) {
  const auto circle = make_scenario("circle", 1);
  const ArmSetup arm = lab_arm();
  const ArmJoints joints(arm, circle->arm(0.0));
  ASSERT_TRUE(joints.usable());
  // The inferred table's arm is near full stretch at the circle (the centre is 1519 mm from the
  // shoulder, a2 + d4 = 1500 mm): the upper part of the circle (about t 2.5 .. 4.5 s) has no
  // solution, which is why the P-frame runs use joint-circle (docs/kinematics.md).
  for (double t : {0.0, 1.7, 5.45, 8.2, 10.9}) {
    const ArmPose p = circle->arm(t);
    const auto q = joints.joints_rad(p);
    ASSERT_TRUE(q.has_value()) << "t " << t;
    const kin::Loc got = arm.puma.loc_from_joints(*q, arm.tool);
    EXPECT_LT(std::hypot(got.x - p.position_lab.x(), got.y - p.position_lab.y(),
                         got.z - p.position_lab.z()),
              1e-6)
        << "t " << t;
    const Eigen::AngleAxisd r(kin::lab_from_tool(got).linear().transpose() * p.lab_from_tool);
    EXPECT_LT(std::abs(r.angle()), 1e-9) << "t " << t;
  }
}

TEST(ArmJoints, NoJointsForAPoseOutOfReach) {
  const ArmSetup arm = lab_arm();
  const auto circle = make_scenario("circle", 1);
  const ArmJoints joints(arm, circle->arm(0.0));
  ArmPose far = circle->arm(0.0);
  far.position_lab.x() = 2900;  // beyond a2 + d4 + d6 = 1625 mm from the shoulder
  EXPECT_FALSE(joints.joints_rad(far).has_value());
}

TEST(ArmJoints, RecoversAPoseMadeFromKnownJoints) {
  // A pose the forward kinematics makes from joints chosen by hand (away from the wrist's
  // singularity): the solve finds joints that give the same pose.
  const ArmSetup arm = lab_arm();
  const std::array<double, 6> q_star{0.3, -0.4, 0.5, 0.2, 0.8, -0.1};
  const kin::Loc goal = arm.puma.loc_from_joints(q_star, arm.tool);
  const kin::Transform t = kin::lab_from_tool(goal);
  ArmPose pose{t.translation(), t.linear()};
  const ArmJoints joints(arm, ArmPose{pose});
  const auto q = joints.joints_rad(pose);
  ASSERT_TRUE(q.has_value());
  EXPECT_LT(position_error_mm(arm.puma.loc_from_joints(*q, arm.tool), goal), 1e-6);
}

TEST(ArmJoints, PFramePrintsTheJointsToOneDecimal) {
  const auto circle = make_scenario("circle", 1);
  ValSensorConfig c;
  c.precision = true;
  c.arm = lab_arm();
  ValSensor sensor(c, *circle, 1, 0.0);
  const ValFrame f = sensor.frame_at(2.0, 2.0);
  ASSERT_EQ(f.text.substr(0, 2), "P ");
  ASSERT_TRUE(f.accepted) << f.text;
  // The printed joints are the solved joints rounded to 0.1 degree.
  const auto q = ArmJoints(*c.arm, circle->arm(0.0)).joints_rad(circle->arm(2.0));
  ASSERT_TRUE(q.has_value());
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(f.values[i], kin::rad_to_deg((*q)[i]), 0.05 + 1e-9) << "joint " << i + 1;
  // probocom's J: integers.
  c.protocol = ValProtocol::probocom;
  ValSensor val(c, *circle, 1, 0.0);
  const ValFrame j = val.answer(2.0, true);
  ASSERT_EQ(j.text.substr(0, 2), "J ") << j.text;
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(j.values[i], std::round(j.values[i]));
}

TEST(JointCircle, StartsAtTheCircleCentreJointsAndMovesJ1J2Only) {
  const ArmSetup arm = lab_arm();
  const auto s = make_joint_circle(arm);
  ASSERT_NE(s, nullptr);
  const auto q0 = s->joints_rad(0.0);
  ASSERT_TRUE(q0.has_value());
  // At t = 0 (at rest before the ramp) J1 is the centre's plus its amplitude, J2 the centre's:
  // so FK of the joints with J1 moved back is the circle's centre.
  std::array<double, 6> centre = *q0;
  centre[0] -= kin::deg_to_rad(kJointCircleJ1Deg);
  EXPECT_LT(position_error_mm(arm.puma.loc_from_joints(centre, arm.tool), kCircleCentre), 1e-6);
  // A quarter period on (after the ramp's half-second delay), J2 is at its amplitude.
  const auto q = s->joints_rad(kCirclePeriodS / 4 + kStartRampS / 2);
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(kin::rad_to_deg((*q)[1] - centre[1]), kJointCircleJ2Deg, 1e-9);
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ((*q)[i], centre[i]);
  // The pose is the forward kinematics of the joints.
  const kin::Loc pose = arm.puma.loc_from_joints(*q, arm.tool);
  const ArmPose p = s->arm(kCirclePeriodS / 4 + kStartRampS / 2);
  EXPECT_LT(std::hypot(pose.x - p.position_lab.x(), pose.y - p.position_lab.y(),
                       pose.z - p.position_lab.z()),
            1e-9);
}

}  // namespace
}  // namespace gazed::sim
