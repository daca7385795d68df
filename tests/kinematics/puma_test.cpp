// Puma forward kinematics (shared/reference/puma-dh.md): Corke's published PUMA 560 results and
// the lab datum, plus the DH link formula by hand.
#include "kin_test_support.hpp"

#include "gazed/kinematics/puma.hpp"

#include <gtest/gtest.h>

namespace gazed::kin {
namespace {

using namespace gazed::kin::testing;

TEST(Puma560, CorkeZeroPose) {
  // puma-dh.md: at q = 0 the pose is the identity rotation at (0.4521, -0.15005, 0.4318) m.
  const Transform t = PumaModel::corke_puma560().lab_from_t6({0, 0, 0, 0, 0, 0});
  EXPECT_LT((t.linear() - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.translation() - Vec3(452.1, -150.05, 431.8)).norm(), 1e-9);
}

TEST(Puma560, CorkeNominalPose) {
  // qn = (0, 45, 180, 0, 45, 0) deg: rows (0,0,1), (0,1,0), (-1,0,0); (0.596303, -0.15005, -0.014354) m.
  const Transform t = PumaModel::corke_puma560().lab_from_t6({0, 45 * kDeg, 180 * kDeg, 0, 45 * kDeg, 0});
  Mat3 r;
  r << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  EXPECT_LT((t.linear() - r).cwiseAbs().maxCoeff(), 1e-12);
  // The published position has 6 decimals of a metre: 0.5 um.
  EXPECT_LT((t.translation() - Vec3(596.303, -150.05, -14.354)).cwiseAbs().maxCoeff(), 5e-4);
}

TEST(PumaDh, LinkIsRotZTransZTransXRotX) {
  // A_i = Rot_z(theta) Trans(0,0,d) Trans(a,0,0) Rot_x(alpha), one link at a time by hand.
  PumaModel m;
  m.links = {DhLink{120, 300, 0.4, 0.1, 1}, DhLink{}, DhLink{}, DhLink{}, DhLink{}, DhLink{}};
  const double q = 0.7;
  const Transform t = m.lab_from_t6({q, 0, 0, 0, 0, 0});
  const Eigen::Affine3d by_hand = hz(q + 0.1) * ht(0, 0, 120) * ht(300, 0, 0) * hx(0.4);
  EXPECT_LT((t.matrix() - by_hand.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  // sign = -1 reverses the joint.
  m.links[0].sign = -1;
  const Eigen::Affine3d reversed = hz(-q + 0.1) * ht(0, 0, 120) * ht(300, 0, 0) * hx(0.4);
  EXPECT_LT((m.lab_from_t6({q, 0, 0, 0, 0, 0}).matrix() - reversed.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RochesterLab, ZeroJointsGiveTheLabDatum) {
  // TR259 13.3 / Figure 1 / puma-dh.md: all joints 0 and TOOL = NULLTOOL -> (650, 190.13, 975, 90, -90, 0).
  const PumaModel m = PumaModel::rochester_lab();
  const Loc l = m.loc_from_joints({0, 0, 0, 0, 0, 0}, nulltool());
  EXPECT_NEAR(l.x, 650, 1e-9);
  EXPECT_NEAR(l.y, 190.13, 1e-9);
  EXPECT_NEAR(l.z, 975, 1e-9);
  // A = -90: only O + T is defined (ERRATA 3); loc.hpp puts it all in O.
  EXPECT_NEAR(l.o, 90 * kDeg, 1e-12);
  EXPECT_NEAR(l.a, -90 * kDeg, 1e-12);
  EXPECT_NEAR(l.t, 0, 1e-12);
  // With TOOL = FLANGE_TOOL VAL would report JOINT_6_FLANGE: A8 = Rot_x(-90) of the NULLTOOL frame.
  const Loc f = m.loc_from_joints({0, 0, 0, 0, 0, 0}, flange_tool());
  const Transform expected = lab_from_tool(l) * rigid_inverse(relative_transform(nulltool())) * relative_transform(flange_tool());
  EXPECT_LT((lab_from_tool(f).matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RochesterLab, FirstJointTurnsAboutLabZ) {
  // LAB origin at joints 1 and 2, Z up: joint 1 turns the whole arm about LAB Z.
  const PumaModel m = PumaModel::rochester_lab();
  const double q1 = 30 * kDeg;
  const Transform t0 = m.lab_from_t6({0, 0, 0, 0, 0, 0});
  const Transform t1 = m.lab_from_t6({q1, 0, 0, 0, 0, 0});
  const Eigen::Affine3d rz = hz(q1);
  EXPECT_LT((t1.matrix() - rz.matrix() * t0.matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace gazed::kin
