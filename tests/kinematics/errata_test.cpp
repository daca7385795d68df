// ERRATA.md, item by item: each test derives its expectation independently (the matrices the
// reports print, typed in by hand; the chain built with Eigen's AngleAxis; a hand calculation)
// and shows both that the code follows the correction and that the printed version fails.
#include "central_difference.hpp"
#include "kin_test_support.hpp"

#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/puma.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::kin {
namespace {

using namespace gazed::kin::testing;

const Loc kExperiment = Loc::from_val(1300, -98, 780, -6.4, -90, 0);  // TR394 7
const Vec3 kExperimentTarget(2140, -170, 805);

double max_abs_diff(const Mat3& a, const Mat3& b) { return (a - b).cwiseAbs().maxCoeff(); }

// ---- Item 1: the first rotation of TOOL(Loc) is Rot_z(-90), not TR394's Rot_x(-90) ----

TEST(Errata1, ToolRotationIsTr259PrintedD) {
  Rng rng(101);
  for (int i = 0; i < 500; ++i) {
    const double o = rng.uniform(-kPi, kPi), a = rng.uniform(-kPi, kPi), t = rng.uniform(-kPi, kPi);
    EXPECT_LT(max_abs_diff(lab_from_tool_rotation(o, a, t), printed_d(o, a, t)), 1e-15);
    // B_1-4 is D without the twist: the same chain at T = 0.
    EXPECT_LT(max_abs_diff(lab_from_tool_rotation(o, a, 0.0), printed_b14(o, a)), 1e-15);
  }
}

TEST(Errata1, Tr394FirstRotationRotXDoesNotGivePrintedD) {
  // At the normal pose A = -90 the Rot_x(-90)-first chain is far from D (and from the code).
  for (double o_deg : {-6.4, 0.0, 30.0, 120.0}) {
    const double o = o_deg * kDeg, a = -90 * kDeg, t = 0;
    const Mat3 tr394_chain = (hx(-90 * kDeg) * hy(90 * kDeg) * hx(-o) * hy(a) * hz(t)).linear();
    EXPECT_GT(max_abs_diff(tr394_chain, printed_d(o, a, t)), 0.5) << o_deg;
    const Mat3 errata_chain = (hz(-90 * kDeg) * hy(90 * kDeg) * hx(-o) * hy(a) * hz(t)).linear();
    EXPECT_LT(max_abs_diff(errata_chain, printed_d(o, a, t)), 1e-15) << o_deg;
  }
}

TEST(Errata1, Tr394PrintedRAndTranslationColumnAreEyeFromLab) {
  // TR394 3.4: R and T_10,1 (left eye) as printed, against the code's EYE^-1.
  const HeadModel head;  // tr394
  const HeadGeometry& g = head.geometry();
  Rng rng(102);
  for (int i = 0; i < 300; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Mat3 r = printed_r(l.o, l.a, l.t);
    const Transform eye_from_lab = rigid_inverse(head.lab_from_eye(l, Side::left));
    EXPECT_LT(max_abs_diff(eye_from_lab.linear(), r), 1e-14);
    const Vec3 tcol(
        -l.x * r(0, 0) - l.y * r(0, 1) - l.z * r(0, 2) - g.left_offset - g.tool_x_offset,
        -l.x * r(1, 0) - l.y * r(1, 1) - l.z * r(1, 2) - g.tool_y_offset,
        -l.x * r(2, 0) - l.y * r(2, 1) - l.z * r(2, 2));
    EXPECT_LT((eye_from_lab.translation() - tcol).norm(), 1e-9);
    // The right eye: change LEFT_OFFSET to RIGHT_OFFSET.
    const Transform eye_r = rigid_inverse(head.lab_from_eye(l, Side::right));
    EXPECT_NEAR(eye_r.translation().x(), tcol.x() + g.left_offset - g.right_offset, 1e-9);
  }
}

// ---- Item 2: the translation is leftmost ----

TEST(Errata2, TranslationFirstKeepsTheToolOriginAtXYZ) {
  const Transform t = lab_from_tool(kExperiment);
  EXPECT_EQ(t.translation(), Vec3(1300, -98, 780));
}

TEST(Errata2, TranslationLastPutsTheExperimentPoseNearMinus242Minus1281) {
  // Written last, TOOL = D Trans(X,Y,Z): its origin is D (X,Y,Z). At A = -90, T = 0 the printed D
  // is [[sO, cO, 0], [-cO, sO, 0], [0, 0, 1]]: by hand, (1300 sO - 98 cO, -1300 cO - 98 sO, 780).
  const double so = std::sin(-6.4 * kDeg), co = std::cos(-6.4 * kDeg);
  const Vec3 by_hand(1300 * so - 98 * co, -1300 * co - 98 * so, 780);
  const Vec3 last = printed_d(kExperiment.o, kExperiment.a, kExperiment.t) * Vec3(1300, -98, 780);
  EXPECT_LT((last - by_hand).norm(), 1e-9);
  EXPECT_NEAR(last.x(), -242, 1.0);
  EXPECT_NEAR(last.y(), -1281, 1.0);
  EXPECT_NEAR(last.z(), 780, 1e-9);
  EXPECT_GT((last - lab_from_tool(kExperiment).translation()).norm(), 1000);
}

// ---- Item 3: T = atan2(D21, -D20); the printed atan2(D21, D20) gives 180 - T ----

TEST(Errata3, PrintedTwistFormulaGives180MinusT) {
  Rng rng(103);
  for (int i = 0; i < 300; ++i) {
    const double o = rng.uniform(-kPi, kPi), a = rng.uniform(-1.5, 1.5), t = rng.uniform(-kPi, kPi);
    const Mat3 d = printed_d(o, a, t);
    EXPECT_NEAR(std::remainder(std::atan2(d(2, 1), d(2, 0)) - (kPi - t), 2 * kPi), 0.0, 1e-12);
    const Loc back = loc_from_lab_from_tool(lab_from_tool(Loc{0, 0, 0, o, a, t}));
    EXPECT_NEAR(back.t, t, 1e-12);
    EXPECT_NEAR(back.a, a, 1e-12);
    EXPECT_NEAR(back.o, o, 1e-12);
  }
}

TEST(Errata3, PrintedTwistFormulaBreaksTheRoundTrip) {
  // TR259 9 as printed: T from atan2(D21, D20), then A and O from the printed formulas.
  const double o = 20 * kDeg, a = -40 * kDeg, t = 35 * kDeg;
  const Mat3 d = printed_d(o, a, t);
  const double tp = std::atan2(d(2, 1), d(2, 0));
  const double st = std::sin(tp), ct = std::cos(tp);
  const double ap = std::atan2(-d(2, 2), st * d(2, 1) - ct * d(2, 0));
  const double op = std::atan2(st * d(1, 0) + ct * d(1, 1), st * d(0, 0) + ct * d(0, 1));
  EXPECT_GT(max_abs_diff(printed_d(op, ap, tp), d), 0.1);
  const Loc back = loc_from_lab_from_tool(lab_from_tool(Loc{0, 0, 0, o, a, t}));
  EXPECT_LT(max_abs_diff(printed_d(back.o, back.a, back.t), d), 1e-14);
}

TEST(Errata3, AtAMinus90OnlyOPlusTIsDetermined) {
  // At A = -90 the printed D becomes [[sin(O+T), cos(O+T), 0], [-cos(O+T), sin(O+T), 0], [0,0,1]]:
  // O + T alone. loc.hpp's canonical choice: T = 0, O carries O + T.
  for (const auto& [o_deg, t_deg] :
       {std::pair{30.0, 20.0}, {-170.0, -30.0}, {100.0, 100.0}, {-6.4, 0.0}}) {
    const Loc l = Loc::from_val(0, 0, 0, o_deg, -90, t_deg);
    const Loc back = loc_from_lab_from_tool(lab_from_tool(l));
    EXPECT_NEAR(back.a, -kPi / 2, 1e-15);
    EXPECT_EQ(back.t, 0.0);
    EXPECT_NEAR(std::remainder(back.o - (o_deg + t_deg) * kDeg, 2 * kPi), 0.0, 1e-12);
    EXPECT_GT(back.o, -kPi);
    EXPECT_LE(back.o, kPi);
    EXPECT_LT(max_abs_diff(lab_from_tool(back).linear(), lab_from_tool(l).linear()), 1e-15);
  }
}

TEST(Errata3, AtAPlus90OnlyOMinusTIsDetermined) {
  // At A = +90: D = [[-sin(O-T), cos(O-T), 0], [cos(O-T), sin(O-T), 0], [0, 0, -1]].
  const Loc l = Loc::from_val(0, 0, 0, 50, 90, 20);
  const Loc back = loc_from_lab_from_tool(lab_from_tool(l));
  EXPECT_NEAR(back.a, kPi / 2, 1e-15);
  EXPECT_EQ(back.t, 0.0);
  EXPECT_NEAR(back.o, 30 * kDeg, 1e-12);
  Mat3 by_hand;
  const double s = std::sin(30 * kDeg), c = std::cos(30 * kDeg);
  by_hand << -s, c, 0, c, s, 0, 0, 0, -1;
  EXPECT_LT(max_abs_diff(lab_from_tool(l).linear(), by_hand), 1e-15);
}

// ---- Item 4: theta's numerator is x_e, not z_e ----

TEST(Errata4, NumeratorZeMissesTheTarget) {
  const HeadModel head;
  const HeadGeometry& g = head.geometry();
  Rng rng(104);
  int misses = 0;
  for (int i = 0; i < 200; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 700, 3000, 20);
    const Vec3 e = head.eye_point_from_lab(l, target, Side::left);
    const double k = -g.alt_offset;
    const double phi = std::atan2(-e.y(), e.z()) - std::asin(k / std::hypot(e.y(), e.z()));
    const double w = e.z() * std::cos(phi) - e.y() * std::sin(phi);
    const double right = distance_from_optic_axis(
        camera_by_hand(g, l, phi, std::atan2(e.x(), w), Side::left), target);
    const double wrong = distance_from_optic_axis(
        camera_by_hand(g, l, phi, std::atan2(e.z(), w), Side::left), target);
    EXPECT_LT(right, 1e-9);
    if (wrong > 100) ++misses;
  }
  EXPECT_EQ(misses, 200);  // z_e/w is near 1: the printed pan is near 45 degrees whatever x_e is
}

// ---- Item 5: TR259 10's formulas on FLANGE (JOINT_6_FLANGE) coordinates with no offsets ----

TEST(Errata5, FlangeCoordinatesWithoutOffsetsMissBySideOffset) {
  // Aiming as if the pan axes sat at the JOINT_6_FLANGE origin leaves each real optic axis
  // roughly parallel to the intended one, displaced by the eye's offset (SIDE + TOOL_X, TOOL_Y):
  // for tr259's right camera hypot(152.4, -149.2) = 213.3 mm, "about 213 mm" (ERRATA 5).
  for (const char* name : {"tr259", "tr394"}) {
    const HeadModel head(*head_profile(name));
    const HeadGeometry& g = head.geometry();
    const Vec3 f = rigid_inverse(head.lab_from_joint6_flange(kExperiment)) * kExperimentTarget;
    const double phi =
        std::atan2(-f.y(), f.z()) - std::asin(-g.alt_offset / std::hypot(f.y(), f.z()));
    const double theta = std::atan2(f.x(), f.z() * std::cos(phi) - f.y() * std::sin(phi));
    for (const Side s : {Side::left, Side::right}) {
      const double side = s == Side::left ? g.left_offset : g.right_offset;
      const double offset = std::hypot(side + g.tool_x_offset, g.tool_y_offset);
      const double miss = distance_from_optic_axis(camera_by_hand(g, kExperiment, phi, theta, s),
                                                   kExperimentTarget);
      EXPECT_NEAR(miss, offset, 0.02 * offset) << name << (s == Side::left ? " left" : " right");
    }
  }
  const HeadGeometry g259 = *head_profile("tr259");
  EXPECT_NEAR(std::hypot(g259.right_offset + g259.tool_x_offset, g259.tool_y_offset), 213, 0.5);
}

TEST(Errata5, Tr394Eqs1To3OnFlangeEqualTheEyeAim) {
  // TR394 3.2 moves the formulas to FLANGE with the side offsets in theta (eqs. 1-3, with
  // ERRATA 6's sign); with TOOL_Z = 0 that is the EYE aim of 3.4.
  for (const char* name : {"tr394", "tr394-text", "tr259"}) {
    const HeadModel head(*head_profile(name));
    const HeadGeometry& g = head.geometry();
    Rng rng(105);
    for (int i = 0; i < 100; ++i) {
      const Loc l = rng.pose_near_experiment();
      const Vec3 target = rng.target_ahead(l, 700, 4000, 20);
      const AimResult aim = head.aim(l, target);
      ASSERT_NE(aim.status, AimStatus::behind_head);
      const Vec3 p = head.flange_point_from_lab(l, target);
      const double phi =
          std::atan2(-p.y(), p.z()) - std::asin(-g.alt_offset / std::hypot(p.y(), p.z()));
      const double w = p.z() * std::cos(phi) - p.y() * std::sin(phi);
      EXPECT_NEAR(aim.angles.tilt, phi, 1e-12) << name;
      EXPECT_NEAR(aim.angles.pan_left, std::atan2(p.x() - g.left_offset, w), 1e-12) << name;
      EXPECT_NEAR(aim.angles.pan_right, std::atan2(p.x() - g.right_offset, w), 1e-12) << name;
    }
  }
}

// ---- Item 6: asin(-ALT_OFFSET / h); asin(+ALT_OFFSET / h) misses by 2 * 65.1 mm ----

TEST(Errata6, WrongAsinSignMissesByTwiceAltOffset) {
  // In the tilted frame the target's y is -h sin(b) = ALT with the right sign; with the wrong
  // sign it is +|ALT|, 2 |ALT| from the plane y = ALT that holds the optic axis; the pan (about
  // y) keeps that distance exactly.
  const HeadModel head;
  const HeadGeometry& g = head.geometry();
  Rng rng(106);
  for (int i = 0; i < 200; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 700, 4000, 20);
    const Vec3 e = head.eye_point_from_lab(l, target, Side::left);
    const double h = std::hypot(e.y(), e.z());
    const double phi = std::atan2(-e.y(), e.z()) - std::asin(+g.alt_offset / h);
    const double theta = std::atan2(e.x(), e.z() * std::cos(phi) - e.y() * std::sin(phi));
    const double miss =
        distance_from_optic_axis(camera_by_hand(g, l, phi, theta, Side::left), target);
    EXPECT_NEAR(miss, 2 * 65.1, 1e-9);
    const AimResult right = head.aim(l, target);
    EXPECT_LT(
        distance_from_optic_axis(
            camera_by_hand(g, l, right.angles.tilt, right.angles.pan_left, Side::left), target),
        1e-9);
  }
}

// ---- Item 7: TOOL_X_OFFSET 64.00 (table, default) and 68.95 (text), both selectable ----

TEST(Errata7, BothToolXOffsetsSelectable) {
  EXPECT_EQ(HeadGeometry{}.tool_x_offset, 64.00);
  EXPECT_EQ(head_profile("tr394")->tool_x_offset, 64.00);
  EXPECT_EQ(head_profile("tr394-text")->tool_x_offset, 68.95);
  const HeadModel table(*head_profile("tr394")), text(*head_profile("tr394-text"));
  // EYE moves 4.95 mm along JOINT_6_FLANGE x: the target's x_e drops by 4.95, y_e, z_e stay.
  const Vec3 a = table.eye_point_from_lab(kExperiment, kExperimentTarget, Side::left);
  const Vec3 b = text.eye_point_from_lab(kExperiment, kExperimentTarget, Side::left);
  EXPECT_NEAR(b.x() - a.x(), -4.95, 1e-9);
  EXPECT_NEAR(b.y(), a.y(), 1e-9);
  EXPECT_NEAR(b.z(), a.z(), 1e-9);
  EXPECT_GT(std::abs(table.aim(kExperiment, kExperimentTarget).angles.pan_left -
                     text.aim(kExperiment, kExperimentTarget).angles.pan_left),
            1e-3);
  EXPECT_EQ(head_profile("tr395"), std::nullopt);
}

// ---- Item 8: AZ_OFFSET = 34.9 (TR259) in every set; it does not change the aim ----

TEST(Errata8, AzOffsetIsTr259sAndDoesNotChangeTheAim) {
  for (const std::string& name : head_profile_names())
    EXPECT_EQ(head_profile(name)->az_offset, 34.9) << name;
  HeadGeometry no_az;
  no_az.az_offset = 0;
  const HeadModel with(HeadGeometry{}), without(no_az);
  Rng rng(108);
  for (int i = 0; i < 100; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 700, 4000, 20);
    const AimResult a = with.aim(l, target), b = without.aim(l, target);
    EXPECT_EQ(a.angles.tilt, b.angles.tilt);
    EXPECT_EQ(a.angles.pan_left, b.angles.pan_left);
    EXPECT_EQ(a.angles.pan_right, b.angles.pan_right);
    for (const Side s : {Side::left, Side::right}) {
      EXPECT_LT(distance_from_optic_axis(
                    camera_by_hand(HeadGeometry{}, l, a.angles.tilt, a.angles.pan(s), s), target),
                1e-9);
      EXPECT_LT(distance_from_optic_axis(
                    camera_by_hand(no_az, l, b.angles.tilt, b.angles.pan(s), s), target),
                1e-9);
    }
  }
}

// ---- Item 9: the Jacobian; the printed partials that survive ----

/// TR394 9's partials of e = (x_e, y_e, z_e) as printed (with dz_e/dt's last y_lab read as y).
/// l = LAB target, (x, y, z, o, a, t) = loc. dz_e/do is garbled in print: left out (NaN).
Eigen::Matrix<double, 3, 6> printed_eye_partials(const Loc& loc, const Vec3& l) {
  const double x = loc.x, y = loc.y, z = loc.z, xl = l.x(), yl = l.y(), zl = l.z();
  const double so = std::sin(loc.o), co = std::cos(loc.o), sa = std::sin(loc.a),
               ca = std::cos(loc.a);
  const double st = std::sin(loc.t), ct = std::cos(loc.t);
  Eigen::Matrix<double, 3, 6> p;
  p(0, 0) = ct * sa * so - co * st;
  p(0, 1) = -(co * ct * sa + so * st);
  p(0, 2) = ca * ct;
  p(0, 3) = y * (ct * sa * so - co * st) + yl * (-ct * sa * so + co * st) +
            xl * (-co * ct * sa - so * st) + x * (co * ct * sa + so * st);
  p(0, 4) = -y * ca * co * ct + yl * ca * co * ct - z * ct * sa + zl * ct * sa + x * ca * ct * so -
            xl * ca * ct * so;
  p(0, 5) = -z * ca * st + zl * ca * st - y * (ct * so - co * sa * st) +
            yl * (ct * so - co * sa * st) + x * (-co * ct - sa * so * st) +
            xl * (co * ct + sa * so * st);
  p(1, 0) = ca * so;
  p(1, 1) = -ca * co;
  p(1, 2) = -sa;
  p(1, 3) = x * ca * co - xl * ca * co + y * ca * so - yl * ca * so;
  p(1, 4) = -z * ca + zl * ca + y * co * sa - yl * co * sa - x * sa * so + xl * sa * so;
  p(1, 5) = 0;
  p(2, 0) = -(co * ct + sa * so * st);
  p(2, 1) = -ct * so + co * sa * st;
  p(2, 2) = -ca * st;
  p(2, 3) = std::nan("");
  p(2, 4) = y * ca * co * st - yl * ca * co * st + z * sa * st - zl * sa * st - x * ca * so * st +
            xl * ca * so * st;
  p(2, 5) = -z * ca * ct + zl * ca * ct - x * (ct * sa * so - co * st) +
            xl * (ct * sa * so - co * st) + yl * (-co * ct * sa - so * st) +
            y * (co * ct * sa + so * st);
  return p;
}

TEST(Errata9, PrintedEyePartialsThatSurviveMatchCentralDifferences) {
  const HeadModel head;
  Rng rng(109);
  for (int i = 0; i < 100; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 500, 5000, 30);
    const Eigen::Matrix<double, 3, 6> printed = printed_eye_partials(l, target);
    for (int c = 0; c < 6; ++c) {
      const double h = c < 3 ? 1e-3 : 1e-6;
      Eigen::Matrix<double, 6, 1> qp = l.vector(), qm = l.vector();
      qp(c) += h;
      qm(c) -= h;
      const Vec3 fd = (head.eye_point_from_lab(Loc::from_vector(qp), target, Side::left) -
                       head.eye_point_from_lab(Loc::from_vector(qm), target, Side::left)) /
                      (qp(c) - qm(c));
      for (int r = 0; r < 3; ++r) {
        if (r == 2 && c == 3) continue;  // dz_e/do: garbled in print
        const double scale = c < 3 ? 1.0 : std::max(1.0, (target - Vec3(l.x, l.y, l.z)).norm());
        EXPECT_NEAR(printed(r, c), fd(r), 1e-6 * scale) << "d e_" << r << " / d q_" << c;
      }
    }
  }
}

TEST(Errata9, ClosedFormJacobianIsTheChainRuleOfTheCorrectedPrintedPartials) {
  // TR394 9's structure with its errors corrected: phi's partial
  //   (y_e de_z - z_e de_y - ALT (y_e de_y + z_e de_z) / sqrt(y_e^2 + z_e^2 - ALT^2)) / (y_e^2 +
  //   z_e^2)
  // (exponent 1/2, not 2), theta's (w dx_e - x_e dw) / (x_e^2 + w^2) with x_e (not z_e),
  // w = z_e cos(phi) - y_e sin(phi), dw = cos(phi) dz_e - y_e cos(phi) dphi - sin(phi) dy_e - z_e
  // sin(phi) dphi. dz_e/do (garbled) is derived here: d/do of z_e = R_3 . (l - p) with R_3 from
  // TR394's R.
  const HeadModel head;
  const HeadGeometry& g = head.geometry();
  Rng rng(110);
  for (int i = 0; i < 200; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 target = rng.target_ahead(l, 500, 5000, 25);
    const AimWithJacobian aj = head.aim_and_jacobian(l, target);
    if (!aj.aim.ok()) continue;
    Eigen::Matrix<double, 3, 6> de = printed_eye_partials(l, target);
    const double so = std::sin(l.o), co = std::cos(l.o), sa = std::sin(l.a), st = std::sin(l.t),
                 ct = std::cos(l.t);
    de(2, 3) = (-so * ct + co * sa * st) * (target.x() - l.x) +
               (co * ct + so * sa * st) * (target.y() - l.y);
    for (const Side s : {Side::left, Side::right}) {
      const Vec3 e = head.eye_point_from_lab(l, target, s);
      const double y = e.y(), z = e.z(), alt = g.alt_offset, h2 = y * y + z * z;
      const Eigen::Matrix<double, 1, 6> dphi =
          (y * de.row(2) - z * de.row(1) -
           alt * (y * de.row(1) + z * de.row(2)) / std::sqrt(h2 - alt * alt)) /
          h2;
      const double phi = aj.aim.angles.tilt;
      const double w = z * std::cos(phi) - y * std::sin(phi);
      const Eigen::Matrix<double, 1, 6> dw = std::cos(phi) * de.row(2) - y * std::cos(phi) * dphi -
                                             std::sin(phi) * de.row(1) - z * std::sin(phi) * dphi;
      const Eigen::Matrix<double, 1, 6> dtheta =
          (w * de.row(0) - e.x() * dw) / (e.x() * e.x() + w * w);
      const int row = s == Side::left ? 1 : 2;
      for (int c = 0; c < 6; ++c) {
        const double scale = c < 3 ? 1e-3 : 1.0;
        EXPECT_NEAR(aj.jacobian(0, c), dphi(c), 1e-9 * scale) << c;
        EXPECT_NEAR(aj.jacobian(row, c), dtheta(c), 1e-9 * scale) << c;
      }
    }
  }
}

TEST(Errata9, PrintedDyeDtIsZero) {
  // dy_e/dt = 0: the twist turns the head about EYE's y axis (A8 maps TOOL z to JOINT_6_FLANGE -y).
  const HeadModel head;
  AimJacobian fd;
  const Loc l = Loc::from_val(1300, -98, 780, 25, -70, 40);
  const Vec3 e0 = head.eye_point_from_lab(l, kExperimentTarget, Side::left);
  const Vec3 e1 = head.eye_point_from_lab(Loc{l.x, l.y, l.z, l.o, l.a, l.t + 0.3},
                                          kExperimentTarget, Side::left);
  EXPECT_NEAR(e1.y(), e0.y(), 1e-9);
  ASSERT_TRUE(central_difference_jacobian(head, l, kExperimentTarget, fd));
  EXPECT_NEAR(fd(0, 5), head.aim_and_jacobian(l, kExperimentTarget).jacobian(0, 5), 1e-8);
}

// ---- Item 10: 5.73 deg in 1000 ticks is 0.00573 deg a tick ----

TEST(Errata10, PanRate573NeedsOStepOf000573DegPerTick) {
  // TR394 8: O from -6.40 to -0.67 in 1000 ticks of 1 ms; "without noise ... about 5.73 deg/s".
  // The report's end points over its 1000 ticks: the O step of each tick.
  const double step_deg = (-0.67 - -6.40) / 1000;
  const HeadModel head;
  const Vec3 target(11300, -82.55, 1214.3);
  const auto pan_rate_dps = [&](double o_step_deg) {
    const Loc a = Loc::from_val(1300, 0, 1000, -6.40, -90, 0);
    const Loc b = Loc::from_val(1300, 0, 1000, -6.40 + 10 * o_step_deg, -90, 0);
    return rad_to_deg(head.aim(b, target).angles.pan_left - head.aim(a, target).angles.pan_left) /
           0.010;
  };
  EXPECT_NEAR(std::abs(pan_rate_dps(step_deg)), 5.73, 0.1);
  EXPECT_NEAR(std::abs(pan_rate_dps(step_deg / 10)), 0.573,
              0.01);  // the printed 0.000573: ten times too slow
}

// ---- Item 11: pixels are centred (PhysPixel shift 255) before building rays ----

TEST(Errata11, RaysUseCentredPixels) {
  const CameraIntrinsics cam;
  EXPECT_LT((ray_in_camera(cam, Vec2(255, 255)) - Vec3(0, 0, 1)).norm(), 1e-15);
  // u = (x~, y~/s, f) normalised, x~ = x^ - 255 (TR259 12 with ERRATA 11).
  const Vec3 u = ray_in_camera(cam, Vec2(300, 200));
  const Vec3 by_hand = Vec3(45, -55 / 1.289, 980.5).normalized();
  EXPECT_LT((u - by_hand).norm(), 1e-15);
}

TEST(Errata11, UncentredPixelsMissThePoint) {
  const HeadModel head;
  const AimResult aim = head.aim(kExperiment, kExperimentTarget);
  ASSERT_TRUE(aim.ok());
  const Vec3 point = kExperimentTarget + Vec3(30, -60, 40);
  StereoView views[2];
  for (const Side s : {Side::left, Side::right}) {
    const Transform cam = head.lab_from_camera(kExperiment, aim.angles, s);
    views[s == Side::left ? 0 : 1] =
        StereoView{cam, project(head.geometry().camera, cam, point).xy};
  }
  const StereoResult centred = triangulate_midpoint(head.geometry().camera, views[0], views[1]);
  EXPECT_LT((centred.point_lab - point).norm(), 1e-6);
  CameraIntrinsics uncentred = head.geometry().camera;
  uncentred.phys_pixel_shift = 0;  // TR259 12 as printed: u from raw pixel coordinates
  const StereoResult wrong = triangulate_midpoint(uncentred, views[0], views[1]);
  EXPECT_GT((wrong.point_lab - point).norm(), 100);
}

// ---- Item 12: the camera matrix C is 4x4 ----

TEST(Errata12, CameraMatrixIs4x4AndProjects) {
  const CameraIntrinsics cam;
  const Eigen::Matrix4d c = camera_matrix(cam);
  Eigen::Matrix4d by_hand;
  by_hand << 980.5, 0, 0, 0, 0, 980.5 * 1.289, 0, 0, 0, 0, 980.5, 0, 0, 0, 1, 0;
  EXPECT_EQ(c, by_hand);
  // norm(C x) = (f x/z, f s y/z, f, 1); then PhysPixel adds 255 (TR259 11).
  const Eigen::Vector4d x(120, -45, 1800, 1);
  const Eigen::Vector4d cx = c * x;
  const Eigen::Vector4d n = cx / cx(3);
  EXPECT_NEAR(n(0), 980.5 * 120 / 1800, 1e-12);
  EXPECT_NEAR(n(1), 980.5 * 1.289 * -45 / 1800, 1e-12);
  EXPECT_NEAR(n(2), 980.5, 1e-12);
  const Pixel px = project(cam, Transform::Identity(), x.head<3>());
  ASSERT_TRUE(px.in_front);
  EXPECT_NEAR(px.xy.x(), n(0) + 255, 1e-12);
  EXPECT_NEAR(px.xy.y(), n(1) + 255, 1e-12);
}

// ---- Item 13: INIT_Y is 190.13 (TR259 13.3), not Figure 1's 190 ----

TEST(Errata13, InitYIs19013) {
  const Loc l = PumaModel::rochester_lab().loc_from_joints({0, 0, 0, 0, 0, 0}, nulltool());
  EXPECT_NEAR(l.y, 190.13, 1e-9);
  EXPECT_GT(std::abs(l.y - 190.0), 0.1);
}

}  // namespace
}  // namespace gazed::kin
