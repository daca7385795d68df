// Properties over thousands of fixed-seed random poses and targets: aim then the forward chain
// (built independently with Eigen's AngleAxis) puts the target on both optic axes; location and
// head-angle inverses round-trip; the closed-form Jacobian equals central differences; edge
// cases give the documented status with finite numbers, never NaN.
#include "central_difference.hpp"
#include "kin_test_support.hpp"

#include "gazed/kinematics/head.hpp"
#include "gazed/kinematics/loc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gazed::kin {
namespace {

using namespace gazed::kin::testing;

bool has_angles(AimStatus s) {
  return s == AimStatus::ok || s == AimStatus::tilt_out_of_range || s == AimStatus::pan_out_of_range;
}

// ---- Aim, then the forward chain ----

TEST(AimForwardChain, TargetOnBothOpticAxesOverRandomPosesAndTargets) {
  for (const std::string& name : head_profile_names()) {
    const HeadModel head(*head_profile(name));
    const HeadGeometry& g = head.geometry();
    Rng rng(0xA1A1);
    int ok = 0, checked = 0;
    for (int i = 0; i < 3000; ++i) {
      const Loc l = rng.pose_near_experiment();
      const Vec3 target = rng.target_ahead(l, 500, 5000, 30);
      const AimResult a = head.aim(l, target);
      ASSERT_TRUE(has_angles(a.status)) << name << " " << i << ": " << to_string(a.status);
      if (a.ok()) ++ok;
      ++checked;
      for (const Side s : {Side::left, Side::right}) {
        const double by_hand = distance_from_optic_axis(camera_by_hand(g, l, a.angles.tilt, a.angles.pan(s), s), target);
        EXPECT_LT(by_hand, 1e-9) << name << " " << i;
        EXPECT_LT(head.optic_axis_distance(l, a.angles, s, target), 1e-9) << name << " " << i;
        EXPECT_LT(head.optic_axis_error(l, a.angles, s, target), 1e-12) << name << " " << i;
      }
    }
    EXPECT_GT(ok, checked * 9 / 10) << name;  // nearly all inside the motor ranges
  }
}

TEST(AimForwardChain, AnyToolSettingAndCustomGeometry) {
  // TOOL is user-definable (TR259 3.2): the head is fixed to T6, so EYE does not depend on it.
  HeadGeometry g;
  g.alt_offset = -40;
  g.tool_x_offset = 12;
  g.tool_y_offset = -100;
  g.left_offset = -70;
  g.right_offset = 95;
  g.az_offset = 20;
  const Loc tool = Loc::from_val(15, -30, 120, 20, -75, 33);
  const HeadModel with_tool(g, tool), nulltool_head(g);
  Rng rng(0xA1A2);
  for (int i = 0; i < 500; ++i) {
    const Loc l_null = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l_null, 500, 5000, 25);
    // The same arm pose reported with the other TOOL: TOOL' = T6 t6_from_tool'.
    const Transform t6 = nulltool_head.lab_from_t6(l_null);
    const Loc l_tool = loc_from_lab_from_tool(t6 * relative_transform(tool));
    const AimResult a = nulltool_head.aim(l_null, target), b = with_tool.aim(l_tool, target);
    ASSERT_TRUE(has_angles(a.status));
    EXPECT_NEAR(a.angles.tilt, b.angles.tilt, 1e-10);
    EXPECT_NEAR(a.angles.pan_left, b.angles.pan_left, 1e-10);
    EXPECT_NEAR(a.angles.pan_right, b.angles.pan_right, 1e-10);
    for (const Side s : {Side::left, Side::right})
      EXPECT_LT(distance_from_optic_axis(camera_by_hand(g, l_null, a.angles.tilt, a.angles.pan(s), s), target), 1e-9);
  }
}

TEST(AimForwardChain, AimFromEyeLeftAgreesWithAim) {
  const HeadModel head;
  Rng rng(0xA1A3);
  for (int i = 0; i < 200; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 500, 5000, 30);
    const AimResult a = head.aim(l, target);
    const AimResult b = head.aim_from_eye_left(head.eye_point_from_lab(l, target, Side::left));
    EXPECT_EQ(a.status, b.status);
    EXPECT_NEAR(a.angles.tilt, b.angles.tilt, 1e-12);
    EXPECT_NEAR(a.angles.pan_right, b.angles.pan_right, 1e-12);
  }
}

// ---- Inverses round-trip ----

void expect_loc_round_trip(const Loc& l) {
  const Transform m1 = lab_from_tool(l);
  const Loc back = loc_from_lab_from_tool(m1);
  const Transform m2 = lab_from_tool(back);
  EXPECT_LT((m1.linear() - m2.linear()).cwiseAbs().maxCoeff(), 1e-12)
      << l.o / kDeg << " " << l.a / kDeg << " " << l.t / kDeg;
  EXPECT_LT((m1.translation() - m2.translation()).norm(), 1e-12);
  // The canonical branch (loc.hpp): A in [-90, 90], O and T in (-180, 180].
  EXPECT_GE(back.a, -kPi / 2);
  EXPECT_LE(back.a, kPi / 2);
  for (double v : {back.o, back.t}) {
    EXPECT_GT(v, -kPi);
    EXPECT_LE(v, kPi);
  }
}

TEST(LocRoundTrip, RandomAngles) {
  Rng rng(0xB0B0);
  for (int i = 0; i < 5000; ++i)
    expect_loc_round_trip(Loc::from_val(rng.uniform(-3000, 3000), rng.uniform(-3000, 3000), rng.uniform(-3000, 3000),
                                        rng.uniform(-360, 360), rng.uniform(-360, 360), rng.uniform(-360, 360)));
}

TEST(LocRoundTrip, SpecialAngles) {
  const double specials[] = {-180, -179.9999999, -135, -90.0000001, -90, -89.9999999, -45, -1e-9, 0, 1e-9,
                             45,   89.9999999,   90,   90.0000001,  135, 179.9999999, 180};
  for (double o : specials)
    for (double a : specials)
      for (double t : {-180.0, -179.9999999, -90.0, 0.0, 33.0, 179.9999999, 180.0})
        expect_loc_round_trip(Loc::from_val(1300, -98, 780, o, a, t));
}

TEST(LocRoundTrip, AMinus90ExactlyAndBeyond) {
  // A = -90 (the normal head pose) is the singular pose: only O + T survives; A < -90 comes back
  // as the equivalent triple with A in [-90, 90].
  for (double a : {-90.0, -120.0, -179.0, 90.0, 150.0}) expect_loc_round_trip(Loc::from_val(0, 0, 0, 12, a, 34));
  const Loc back = loc_from_lab_from_tool(lab_from_tool(Loc::from_val(0, 0, 0, 12, -120, 34)));
  EXPECT_NEAR(back.a, -60 * kDeg, 1e-12);  // cos(-120) < 0: A' = -180 - A
}

TEST(LocRoundTrip, LocFromAnyRigidTransform) {
  // Any rotation (random unit quaternion) is some TOOL(Loc).
  Rng rng(0xB0B1);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    q.normalize();
    Transform m = Transform::Identity();
    m.linear() = q.toRotationMatrix();
    m.translation() = Vec3(rng.uniform(-2000, 2000), rng.uniform(-2000, 2000), rng.uniform(-2000, 2000));
    const Transform back = lab_from_tool(loc_from_lab_from_tool(m));
    EXPECT_LT((back.matrix() - m.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(TiltPanRoundTrip, EyeFromCamera) {
  const HeadModel head;
  Rng rng(0xC0C0);
  for (int i = 0; i < 3000; ++i) {
    const double tilt = rng.uniform(-kPi + 1e-9, kPi), pan = rng.uniform(-kPi + 1e-9, kPi);
    const TiltPan tp = tilt_pan_from_eye_from_camera(head.eye_from_camera(tilt, pan));
    EXPECT_NEAR(tp.tilt, tilt, 1e-12);
    EXPECT_NEAR(tp.pan, pan, 1e-12);
  }
}

TEST(TiltPanRoundTrip, FromLabCamera) {
  const HeadModel head;
  Rng rng(0xC0C1);
  for (int i = 0; i < 1000; ++i) {
    const Loc l = rng.pose_near_experiment();
    const HeadAngles angles{rng.uniform(-0.7, 0.7), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    for (const Side s : {Side::left, Side::right}) {
      const Eigen::Affine3d cam = camera_by_hand(head.geometry(), l, angles.tilt, angles.pan(s), s);
      Transform lab_from_camera = Transform::Identity();
      lab_from_camera.linear() = cam.linear();
      lab_from_camera.translation() = cam.translation();
      const TiltPan tp = head.tilt_pan_from_lab_camera(l, lab_from_camera, s);
      EXPECT_NEAR(tp.tilt, angles.tilt, 1e-12);
      EXPECT_NEAR(tp.pan, angles.pan(s), 1e-12);
    }
  }
}

// ---- The closed-form Jacobian against central differences ----

TEST(AimJacobian, ClosedFormEqualsCentralDifferences) {
  for (const std::string& name : head_profile_names()) {
    const HeadModel head(*head_profile(name));
    Rng rng(0xD0D0);
    int compared = 0;
    for (int i = 0; i < 2000; ++i) {
      const Loc l = rng.pose_near_experiment();
      const Vec3 target = rng.target_ahead(l, 500, 5000, 30);
      const AimWithJacobian aj = head.aim_and_jacobian(l, target);
      AimJacobian fd;
      if (!has_angles(aj.aim.status) || !central_difference_jacobian(head, l, target, fd)) continue;
      ++compared;
      const AimResult plain = head.aim(l, target);
      EXPECT_EQ(plain.angles.tilt, aj.aim.angles.tilt);
      EXPECT_EQ(plain.angles.pan_right, aj.aim.angles.pan_right);
      for (int c = 0; c < 6; ++c) {
        const double scale = aj.jacobian.col(c).cwiseAbs().maxCoeff();
        EXPECT_LE((aj.jacobian.col(c) - fd.col(c)).cwiseAbs().maxCoeff(), 1e-6 * scale + 1e-12)
            << name << " pose " << i << " column " << c;
      }
    }
    EXPECT_GT(compared, 1900) << name;
  }
}

TEST(AimJacobian, FirstOrderPrediction) {
  // aim(q + dq) = aim(q) + J dq + O(|dq|^2): the error falls by about 4 when dq halves.
  const HeadModel head;
  Rng rng(0xD0D1);
  for (int i = 0; i < 100; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 800, 3000, 20);
    const AimWithJacobian aj = head.aim_and_jacobian(l, target);
    if (!aj.aim.ok()) continue;
    Eigen::Matrix<double, 6, 1> dq;
    dq << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1e-3, 1e-3),
        rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3);
    const auto error = [&](double scale) {
      const AimResult a = head.aim(Loc::from_vector(l.vector() + scale * dq), target);
      const Eigen::Vector3d actual(a.angles.tilt, a.angles.pan_left, a.angles.pan_right);
      const Eigen::Vector3d base(aj.aim.angles.tilt, aj.aim.angles.pan_left, aj.aim.angles.pan_right);
      return (actual - base - scale * aj.jacobian * dq).norm();
    };
    const double e1 = error(1.0), e2 = error(0.5);
    if (e1 < 1e-12) continue;  // locally linear to rounding
    EXPECT_NEAR(e1 / e2, 4.0, 0.5) << i;
  }
}

// ---- Edge cases: status, finite angles, never NaN ----

Vec3 lab_point_from_eye(const HeadModel& head, const Loc& l, const Vec3& e) {
  return head.lab_from_eye(l, Side::left) * e;
}

void expect_all_finite(const AimWithJacobian& aj) {
  EXPECT_TRUE(std::isfinite(aj.aim.angles.tilt));
  EXPECT_TRUE(std::isfinite(aj.aim.angles.pan_left));
  EXPECT_TRUE(std::isfinite(aj.aim.angles.pan_right));
  EXPECT_TRUE(aj.jacobian.allFinite());
}

const Loc kPose = Loc::from_val(1300, -98, 780, -6.4, -90, 0);

TEST(AimEdges, InsideTheTiltCircle) {
  const HeadModel head;
  for (const Vec3& e : {Vec3(0, 0, 30), Vec3(10, -65.0, 1.0), Vec3(-5, 40, 50), Vec3(0, 0, 65.0999)}) {
    const AimWithJacobian aj = head.aim_and_jacobian(kPose, lab_point_from_eye(head, kPose, e));
    EXPECT_EQ(aj.aim.status, AimStatus::inside_tilt_circle) << e.transpose();
    expect_all_finite(aj);
    EXPECT_EQ(head.aim(kPose, lab_point_from_eye(head, kPose, e)).status, AimStatus::inside_tilt_circle);
  }
}

TEST(AimEdges, JustOutsideTheTiltCircleIsFinite) {
  // h slightly above |ALT|: the tangent exists; d(asin)/dh is huge but finite.
  const HeadModel head;
  for (double dh : {1e-9, 1e-6, 1e-3, 1.0}) {
    const Vec3 e(0, 0, 65.1 + dh);
    const AimWithJacobian aj = head.aim_and_jacobian(kPose, lab_point_from_eye(head, kPose, e));
    expect_all_finite(aj);
    EXPECT_NE(aj.aim.status, AimStatus::inside_tilt_circle) << dh;
  }
}

TEST(AimEdges, BehindTheHead) {
  const HeadModel head;
  for (const Vec3& e : {Vec3(0, 0, -500), Vec3(100, -65.1, -1), Vec3(0, -100, 0), Vec3(3000, -65.1, 1.0)}) {
    const Vec3 target = lab_point_from_eye(head, kPose, e);
    const AimWithJacobian aj = head.aim_and_jacobian(kPose, target);
    EXPECT_TRUE(aj.aim.status == AimStatus::behind_head || aj.aim.status == AimStatus::pan_out_of_range ||
                aj.aim.status == AimStatus::tilt_out_of_range)
        << e.transpose() << " " << to_string(aj.aim.status);
    expect_all_finite(aj);
  }
  EXPECT_EQ(head.aim(kPose, lab_point_from_eye(head, kPose, Vec3(0, 0, -500))).status, AimStatus::behind_head);
  // Within AZ_OFFSET of the pan axis, in front of the eye: the optic axis starts beyond it.
  EXPECT_EQ(head.aim(kPose, lab_point_from_eye(head, kPose, Vec3(0, -65.1, 20))).status, AimStatus::behind_head);
}

TEST(AimEdges, OutOfRangeCarriesTheFormulaAngles) {
  const HeadModel head;
  const double k = 65.1;
  {
    const Vec3 e(0, -2000, 1000);  // high above: tilt = atan2(2000, 1000) - asin(k / h) > 40 deg
    const AimResult a = head.aim(kPose, lab_point_from_eye(head, kPose, e));
    EXPECT_EQ(a.status, AimStatus::tilt_out_of_range);
    EXPECT_NEAR(a.angles.tilt, std::atan2(2000, 1000) - std::asin(k / std::hypot(2000, 1000)), 1e-12);
  }
  {
    const Vec3 e(3000, -65.1, 1000);  // far to the right: the left pan is atan2(3000, 1000) > 60 deg
    const AimResult a = head.aim(kPose, lab_point_from_eye(head, kPose, e));
    EXPECT_EQ(a.status, AimStatus::pan_out_of_range);
    EXPECT_NEAR(a.angles.tilt, 0.0, 1e-12);
    EXPECT_NEAR(a.angles.pan_left, std::atan2(3000, 1000), 1e-12);
    EXPECT_NEAR(a.angles.pan_right, std::atan2(3000 - 170.44, 1000), 1e-12);
  }
}

TEST(AimEdges, NonFiniteInputs) {
  const HeadModel head;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    for (int i = 0; i < 9; ++i) {
      Eigen::Matrix<double, 6, 1> q = kPose.vector();
      Vec3 target(2140, -170, 805);
      if (i < 6) q(i) = bad;
      else target(i - 6) = bad;
      const AimWithJacobian aj = head.aim_and_jacobian(Loc::from_vector(q), target);
      EXPECT_EQ(aj.aim.status, AimStatus::non_finite_input) << i;
      expect_all_finite(aj);
      EXPECT_EQ(aj.jacobian, AimJacobian::Zero());
      EXPECT_EQ(head.aim(Loc::from_vector(q), target).status, AimStatus::non_finite_input);
    }
  }
  EXPECT_EQ(head.aim_from_eye_left(Vec3(nan, 0, 1000)).status, AimStatus::non_finite_input);
}

TEST(AimEdges, HugeFiniteInputsNeverGiveNaN) {
  const HeadModel head;
  Rng rng(0xE0E0);
  for (int i = 0; i < 2000; ++i) {
    const double mag = std::pow(10.0, rng.uniform(0, 308));
    Eigen::Matrix<double, 6, 1> q;
    for (int c = 0; c < 6; ++c) q(c) = rng.uniform(-1, 1) * (c < 3 ? mag : std::min(mag, 1e6));
    const Vec3 target(rng.uniform(-1, 1) * mag, rng.uniform(-1, 1) * mag, rng.uniform(-1, 1) * mag);
    const AimWithJacobian aj = head.aim_and_jacobian(Loc::from_vector(q), target);
    expect_all_finite(aj);
    const AimResult a = head.aim(Loc::from_vector(q), target);
    EXPECT_TRUE(std::isfinite(a.angles.tilt) && std::isfinite(a.angles.pan_left) && std::isfinite(a.angles.pan_right));
    EXPECT_EQ(a.status, aj.aim.status);
  }
}

TEST(AimEdges, ContinuousAcrossOAndTNearPlusMinus180) {
  // O = +180 - eps and -180 + eps are 2 eps apart: the aim must not jump.
  const HeadModel head;
  for (double a_deg : {-90.0, -75.0}) {
    for (int which = 0; which < 2; ++which) {
      const auto pose = [&](double deg) {
        return which == 0 ? Loc::from_val(1300, -98, 780, deg, a_deg, 0) : Loc::from_val(1300, -98, 780, 0, a_deg, deg);
      };
      const Loc ref = pose(180);
      // A target ahead of the head at O (or T) = 180.
      const Transform j6f = head.lab_from_joint6_flange(ref);
      const Vec3 target = j6f * Vec3(50, -80, 1200);
      const AimResult p = head.aim(pose(180 - 1e-7), target), m = head.aim(pose(-180 + 1e-7), target);
      const AimResult at = head.aim(pose(180), target), at_neg = head.aim(pose(-180), target);
      ASSERT_TRUE(p.ok() && m.ok() && at.ok() && at_neg.ok());
      for (const auto& [x, y] : {std::pair{p.angles.tilt, m.angles.tilt}, {p.angles.pan_left, m.angles.pan_left},
                                 {p.angles.pan_right, m.angles.pan_right}})
        EXPECT_NEAR(x, y, 1e-8);
      EXPECT_NEAR(at.angles.pan_left, at_neg.angles.pan_left, 1e-12);
      EXPECT_NEAR(at.angles.tilt, at_neg.angles.tilt, 1e-12);
    }
  }
}

TEST(AimEdges, AimAtAPlusMinus90OnlyDependsOnOPlusT) {
  // At A = -90, TOOL depends on O + T alone (ERRATA 3): so does the aim.
  const HeadModel head;
  const Vec3 target(2140, -170, 805);
  const AimResult a = head.aim(Loc::from_val(1300, -98, 780, -6.4, -90, 0), target);
  const AimResult b = head.aim(Loc::from_val(1300, -98, 780, -36.4, -90, 30), target);
  EXPECT_NEAR(a.angles.pan_left, b.angles.pan_left, 1e-12);
  EXPECT_NEAR(a.angles.tilt, b.angles.tilt, 1e-12);
}

}  // namespace
}  // namespace gazed::kin
