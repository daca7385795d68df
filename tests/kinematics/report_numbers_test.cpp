// The numbers TR259 and TR394 state (ERRATA.md, last section), reproduced. Expectations are
// the reports' numbers with bounds derived by hand next to each test.
#include "kin_test_support.hpp"

#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gazed::kin {
namespace {

using namespace gazed::kin::testing;

double max_abs_diff(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff(); }

// ---- TR259 3.2 and 5: T6 and TOOL at zero joint angles; A8 ----

TEST(Tr259Section3_2, T6AxesAtZeroJointsAndNulltoolParallelToLab) {
  const PumaModel puma = PumaModel::rochester_lab();
  const Transform t6 = puma.lab_from_t6({0, 0, 0, 0, 0, 0});
  // "T6 has its X axis pointing down (along LAB -Z), its Y axis along LAB X, Z along LAB -Y".
  EXPECT_LT((t6.linear().col(0) - Vec3(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((t6.linear().col(1) - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((t6.linear().col(2) - Vec3(0, -1, 0)).norm(), 1e-15);
  // TOOL = T6 NULLTOOL is "simply a translation of LAB" there.
  const Transform tool = t6 * relative_transform(nulltool());
  EXPECT_LT(max_abs_diff(tool.linear(), Mat3::Identity()), 1e-15);
  // TR259 13.3 / Figure 1: Loc = (650, 190.13, 975, 90, -90, 0).
  const auto val = puma.loc_from_joints({0, 0, 0, 0, 0, 0}, nulltool()).to_val();
  const double expected[6] = {650, 190.13, 975, 90, -90, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(val[static_cast<std::size_t>(i)], expected[i], 1e-9) << i;
}

TEST(Tr259Section3_2, T6FromTheInitialLocationHasTheSameAxes) {
  const HeadModel head;
  const Transform t6 = head.lab_from_t6(Loc::from_val(650, 190.13, 975, 90, -90, 0));
  EXPECT_LT((t6.linear().col(0) - Vec3(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((t6.linear().col(1) - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((t6.linear().col(2) - Vec3(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT(max_abs_diff(head.lab_from_tool(Loc::from_val(650, 190.13, 975, 90, -90, 0)).linear(),
                         Mat3::Identity()),
            1e-15);
  // Figure 1 (Head = 0): the cameras point down LAB Y. JOINT_6_FLANGE's z is the optic axis.
  EXPECT_LT(
      (head.lab_from_joint6_flange(Loc::from_val(650, 190.13, 975, 90, -90, 0)).linear().col(2) -
       Vec3(0, 1, 0))
          .norm(),
      1e-15);
}

TEST(Tr259Section5, A8IsNulltoolInverseFlangeToolIsRotXMinus90) {
  const Transform a8 =
      rigid_inverse(relative_transform(nulltool())) * relative_transform(flange_tool());
  Mat3 rot_x_minus_90;
  rot_x_minus_90 << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // Rot_x(-90) by hand
  EXPECT_LT(max_abs_diff(a8.linear(), rot_x_minus_90), 1e-15);
  EXPECT_LT(a8.translation().norm(), 1e-15);
  // With TOOL = FLANGE_TOOL, A8 is the identity: JOINT_6_FLANGE = TOOL (TR259 5).
  const HeadModel flange_head(HeadGeometry{}, flange_tool());
  const Loc l = Loc::from_val(1300, -98, 780, 10, -80, 5);
  EXPECT_LT(max_abs_diff(flange_head.lab_from_joint6_flange(l).linear(), lab_from_tool(l).linear()),
            1e-15);
}

TEST(ValManual, OatZeroPointsTheHandAlongLabMinusY) {
  // puma-dh.md: at O = A = T = 0 the approach is LAB -Y, the fingers' y is LAB X, x is LAB -Z.
  const Mat3 r = lab_from_tool_rotation(0, 0, 0);
  EXPECT_LT((r.col(2) - Vec3(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((r.col(1) - Vec3(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((r.col(0) - Vec3(0, 0, -1)).norm(), 1e-15);
}

// ---- TR394 8: the translation experiment ----

const Vec3 kFarTarget(11300, -82.55, 1214.3);

Loc translation_pose(double t_s) { return Loc::from_val(1300, 1000 * t_s, 1000, -6.4, -90, 0); }

TEST(Tr394Section8, TranslationTargetSitsOnTheLineYeEqualsAltOffset) {
  // JOINT_6_FLANGE y is LAB -Z at A = -90 whatever O is, so EYE's origin is at z = 1000 + 149.2
  // and y_e = -(1214.3 - 1149.2) = -65.1 = ALT_OFFSET for any arm y: phi = atan2(65.1, z_e) -
  // asin(65.1 / h) = 0 identically.
  const HeadModel head;
  for (int tick = 0; tick <= 1000; tick += 50) {
    const Loc l = translation_pose(tick / 1000.0);
    for (const Side s : {Side::left, Side::right})
      EXPECT_NEAR(head.eye_point_from_lab(l, kFarTarget, s).y(), head.geometry().alt_offset, 1e-9);
    const AimResult a = head.aim(l, kFarTarget);
    ASSERT_TRUE(a.ok()) << to_string(a.status);
    EXPECT_NEAR(a.angles.tilt, 0.0, 1e-12);
  }
}

TEST(Tr394Section8, TranslationRatesTiltZeroPansNearPointOneRadPerSecond) {
  // Moving 1000 mm/s across a line of sight 10 m long turns it at about v / d = 0.1 rad/s.
  // The target drifts towards the camera's +x (JOINT_6_FLANGE x is LAB -Y): the pans increase.
  const HeadModel head;
  const Eigen::Matrix<double, 6, 1> velocity =
      (Eigen::Matrix<double, 6, 1>() << 0, 1000, 0, 0, 0, 0).finished();
  const AimResult start = head.aim(translation_pose(0), kFarTarget);
  const AimResult end = head.aim(translation_pose(1), kFarTarget);
  ASSERT_TRUE(start.ok() && end.ok());
  EXPECT_NEAR(end.angles.tilt - start.angles.tilt, 0.0, 1e-12);
  EXPECT_NEAR(end.angles.pan_left - start.angles.pan_left, 0.1, 0.01);
  EXPECT_NEAR(end.angles.pan_right - start.angles.pan_right, 0.1, 0.01);
  for (int tick = 0; tick < 1000; tick += 100) {
    const double t0 = tick / 1000.0, dt = 0.001;
    const AimResult a = head.aim(translation_pose(t0), kFarTarget);
    const AimResult b = head.aim(translation_pose(t0 + dt), kFarTarget);
    const AimWithJacobian mid = head.aim_and_jacobian(translation_pose(t0 + dt / 2), kFarTarget);
    const Eigen::Vector3d by_jacobian = mid.jacobian * velocity;  // rad/s
    const Eigen::Vector3d by_difference((b.angles.tilt - a.angles.tilt) / dt,
                                        (b.angles.pan_left - a.angles.pan_left) / dt,
                                        (b.angles.pan_right - a.angles.pan_right) / dt);
    EXPECT_NEAR(by_jacobian(0), 0.0, 1e-12);
    EXPECT_NEAR(by_difference(0), 0.0, 1e-9);
    for (int r = 1; r < 3; ++r) {
      EXPECT_NEAR(by_jacobian(r), 0.1, 0.01) << tick;
      EXPECT_NEAR(by_difference(r), by_jacobian(r), 1e-6 * 0.1) << tick;
    }
  }
}

// ---- TR394 8: O sweeping at about 0.1 rad/s, with and without VAL's +-0.1 unit noise ----

Loc sweep_pose(double o_deg) { return Loc::from_val(1300, 0, 1000, o_deg, -90, 0); }

TEST(Tr394Section8, OSweepGivesPanRateNear573DegPerSecond) {
  // At A = -90, O turns the head about LAB Z (TOOL = Rot_z(-90) Rot_z(O) Rot_y(90) ... by hand),
  // the pan axis: the pan follows O one for one, less a parallax of order (eye offset)/(10 m).
  // O rises, the head turns towards LAB +Y, the target drifts to the camera's right: pans rise.
  const HeadModel head;
  const double o_rate_dps = (-0.67 - -6.40) / 1.0;  // 5.73 deg/s, about 0.1 rad/s
  const AimResult a = head.aim(sweep_pose(-6.40), kFarTarget);
  const AimResult b = head.aim(sweep_pose(-0.67), kFarTarget);
  ASSERT_TRUE(a.ok() && b.ok());
  for (const Side s : {Side::left, Side::right})
    EXPECT_NEAR(rad_to_deg(b.angles.pan(s) - a.angles.pan(s)) / 1.0, o_rate_dps, 0.01 * o_rate_dps);
  // And the Jacobian's O column gives the same rate.
  const AimWithJacobian j = head.aim_and_jacobian(sweep_pose(-3.5), kFarTarget);
  EXPECT_NEAR(j.jacobian(1, 3) * 5.73, 5.73, 0.01 * 5.73);
}

TEST(Tr394Section8, NoisyOSpansAboutMinus14ToPlus24DegPerSecond) {
  // Each O reading carries uniform noise in [-0.1, 0.1] deg. Differencing over 10 ticks of 1 ms
  // adds up to +-0.2 deg / 0.01 s = +-20 deg/s to the true 5.73 deg/s: the rate spans at most
  // about [-14.3, +25.7] deg/s, and 990 differences come close to both ends (TR394: -14 .. 24).
  const HeadModel head;
  Rng rng(0x7394);
  std::vector<double> pan_deg;
  for (int tick = 0; tick <= 1000; ++tick) {
    const double o = -6.40 + 0.00573 * tick + rng.uniform(-0.1, 0.1);
    const AimResult a = head.aim(sweep_pose(o), kFarTarget);
    ASSERT_TRUE(a.ok());
    pan_deg.push_back(rad_to_deg(a.angles.pan_left));
  }
  double lo = 1e9, hi = -1e9, sum = 0;
  int n = 0;
  for (std::size_t i = 0; i + 10 < pan_deg.size(); ++i) {
    const double rate = (pan_deg[i + 10] - pan_deg[i]) / 0.010;
    lo = std::min(lo, rate);
    hi = std::max(hi, rate);
    sum += rate;
    ++n;
  }
  EXPECT_LT(lo, -5.0);
  EXPECT_GT(hi, 15.0);
  EXPECT_GT(lo, -14.3 - 0.5);
  EXPECT_LT(hi, 25.7 + 0.5);
  EXPECT_NEAR(sum / n, 5.73, 1.0);  // the noise averages out
}

// ---- TR394 7: the circle experiment ----

const Loc kCircleCentre = Loc::from_val(1300, -98, 780, -6.4, -90, 0);
const Vec3 kCircleTarget(2140, -170, 805);

TEST(Tr394Section7, TargetAbout84CmFromTheHead) {
  // 2140 - 1300 = 840 mm along LAB X, the way the head faces (JOINT_6_FLANGE z, O = -6.4 deg).
  const HeadModel head;
  const Transform j6f = head.lab_from_joint6_flange(kCircleCentre);
  EXPECT_LT((j6f.linear().col(2) - Vec3(std::cos(-6.4 * kDeg), std::sin(-6.4 * kDeg), 0)).norm(),
            1e-12);
  const double ahead = (kCircleTarget - j6f.translation()).dot(j6f.linear().col(2));
  EXPECT_NEAR(ahead, 840, 20);
  EXPECT_NEAR((kCircleTarget - Vec3(1300, -98, 780)).norm(), 840, 10);
  EXPECT_TRUE(head.aim(kCircleCentre, kCircleTarget).ok());
}

TEST(Tr394Section7, CircleOfRadius150At10_9SecondsARevolution) {
  // TR394: "about 8.6526 cm/sec" along the circle. The circle is centred on the initial
  // location (ERRATA: the report does not say; we take the start as the centre).
  const double report_speed = 86.526;
  const HeadModel head;
  const double omega = 2 * kPi / 10.9;
  const auto pose = [&](double t) {
    return Loc{kCircleCentre.x,
               kCircleCentre.y + 150 * std::cos(omega * t),
               kCircleCentre.z + 150 * std::sin(omega * t),
               kCircleCentre.o,
               kCircleCentre.a,
               kCircleCentre.t};
  };
  for (int i = 0; i < 109; ++i) {
    const double t = i * 0.1, dt = 1e-3;
    const AimWithJacobian mid = head.aim_and_jacobian(pose(t + dt / 2), kCircleTarget);
    ASSERT_TRUE(mid.aim.ok()) << t;
    const AimResult a = head.aim(pose(t), kCircleTarget), b = head.aim(pose(t + dt), kCircleTarget);
    Eigen::Matrix<double, 6, 1> v = (pose(t + dt).vector() - pose(t).vector()) / dt;
    EXPECT_NEAR(v.head<3>().norm(), report_speed, 0.1);
    const Eigen::Vector3d rates = mid.jacobian * v;
    EXPECT_NEAR((b.angles.tilt - a.angles.tilt) / dt, rates(0), 1e-6 * 0.2);
    EXPECT_NEAR((b.angles.pan_left - a.angles.pan_left) / dt, rates(1), 1e-6 * 0.2);
    EXPECT_NEAR((b.angles.pan_right - a.angles.pan_right) / dt, rates(2), 1e-6 * 0.2);
    // About 86.5 mm/s at 840 mm: no axis needs more than v / d = 0.103 rad/s (plus margin).
    EXPECT_LT(rates.cwiseAbs().maxCoeff(), 0.12);
  }
}

// ---- TR259 11: one pixel of error is about 20 mm of depth at 2 m ----

TEST(Tr259Section11, OnePixelIsAbout20MmOfDepthAt2m) {
  // Hand: Z = f B / d, so dZ = Z^2 / (f B) per pixel of disparity; f = 980.5 px, Z = 2000 mm,
  // B = RIGHT - LEFT: 170.44 mm (tr394) gives 23.9 mm, 165.1 mm (tr259) 24.7 mm: "about 20mm".
  for (const char* name : {"tr394", "tr259"}) {
    const HeadModel head(*head_profile(name));
    const HeadGeometry& g = head.geometry();
    const Loc l = kCircleCentre;
    const Transform left0 = head.lab_from_camera(l, {}, Side::left),
                    right0 = head.lab_from_camera(l, {}, Side::right);
    const Vec3 forward = left0.linear().col(2);
    const Vec3 point = 0.5 * (left0.translation() + right0.translation()) + 2000 * forward;
    const AimResult aim = head.aim(l, point);
    ASSERT_TRUE(aim.ok()) << name;
    StereoView views[2];
    for (const Side s : {Side::left, Side::right}) {
      const Transform cam = head.lab_from_camera(l, aim.angles, s);
      views[s == Side::left ? 0 : 1] = StereoView{cam, project(g.camera, cam, point).xy};
    }
    const StereoResult exact = triangulate_pseudoinverse(g.camera, views);
    ASSERT_TRUE(exact.ok());
    EXPECT_LT((exact.point_lab - point).norm(), 1e-6);
    views[0].pixel.x() += 1.0;
    const StereoResult off = triangulate_pseudoinverse(g.camera, views);
    ASSERT_TRUE(off.ok());
    const double depth_error = std::abs((off.point_lab - point).dot(forward));
    const double by_hand = 2000.0 * 2000.0 / (g.camera.f * (g.right_offset - g.left_offset));
    EXPECT_NEAR(depth_error, by_hand, 0.1 * by_hand) << name;
    EXPECT_GT(depth_error, 10.0);
    EXPECT_LT(depth_error, 40.0);
  }
}

}  // namespace
}  // namespace gazed::kin
