// Camera projection and stereo (TR259 4, 11, 12): projected points are recovered by the
// pseudoinverse (two and three views) and by the midpoint method with a zero gap, and the gap
// grows with pixel error. Projections are checked against a hand-built camera frame.
#include "kin_test_support.hpp"

#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace gazed::kin {
namespace {

using namespace gazed::kin::testing;

Transform isometry(const Eigen::Affine3d& a) {
  Transform t = Transform::Identity();
  t.linear() = a.linear();
  t.translation() = a.translation();
  return t;
}

TEST(Project, PinholeByHand) {
  // (x^, y^) = (f x / z + 255, f s y / z + 255) in the camera frame (TR259 4, 11).
  const CameraIntrinsics cam;
  const Eigen::Affine3d lab_from_camera = ht(100, 200, 300) * hz(0.3) * hx(-0.2);
  Rng rng(0x5151);
  for (int i = 0; i < 500; ++i) {
    const Vec3 in_camera(rng.uniform(-500, 500), rng.uniform(-500, 500), rng.uniform(200, 5000));
    const Pixel px = project(cam, isometry(lab_from_camera), lab_from_camera * in_camera);
    ASSERT_TRUE(px.in_front);
    EXPECT_NEAR(px.xy.x(), 980.5 * in_camera.x() / in_camera.z() + 255, 1e-9);
    EXPECT_NEAR(px.xy.y(), 980.5 * 1.289 * in_camera.y() / in_camera.z() + 255, 1e-9);
    // The pixel's ray points back at the point.
    const Vec3 ray = ray_in_camera(cam, px.xy);
    EXPECT_LT((ray - in_camera.normalized()).norm(), 1e-12);
  }
  EXPECT_FALSE(project(cam, isometry(lab_from_camera), lab_from_camera * Vec3(0, 0, -10)).in_front);
  EXPECT_FALSE(project(cam, isometry(lab_from_camera), lab_from_camera * Vec3(5, 5, 0)).in_front);
}

TEST(Project, PixelsPerDegreeNearTheCentre) {
  // TR259 13.2: 17.75 px/deg in x and 22.79 in y near the centre. With f = 980.5, one degree
  // is f tan(1 deg) = 17.11 px in x and f s tan(1 deg) = 22.06 in y: within 4% of the measured.
  const CameraIntrinsics cam;
  const Vec3 x1(std::tan(1 * kDeg), 0, 1), y1(0, std::tan(1 * kDeg), 1);
  EXPECT_NEAR(project(cam, Transform::Identity(), x1).xy.x() - 255, 17.75, 0.04 * 17.75);
  EXPECT_NEAR(project(cam, Transform::Identity(), y1).xy.y() - 255, 22.79, 0.04 * 22.79);
}

struct Scene {
  HeadModel head;
  std::vector<StereoView> views;
  Vec3 point;
};

/// Both cameras aimed at `fixation`, looking at `point`; optionally a third view from another
/// arm pose (the same left camera after the arm moved 200 mm).
Scene make_scene(const Loc& l, const Vec3& fixation, const Vec3& point, bool third_view) {
  Scene s{HeadModel{}, {}, point};
  const CameraIntrinsics& cam = s.head.geometry().camera;
  const AimResult aim = s.head.aim(l, fixation);
  EXPECT_TRUE(aim.ok()) << to_string(aim.status);
  for (const Side side : {Side::left, Side::right}) {
    const Transform c = isometry(camera_by_hand(s.head.geometry(), l, aim.angles.tilt, aim.angles.pan(side), side));
    s.views.push_back(StereoView{c, project(cam, c, point).xy});
  }
  if (third_view) {
    const Loc moved{l.x, l.y + 200, l.z - 100, l.o + 0.05, l.a, l.t};
    const AimResult aim2 = s.head.aim(moved, fixation);
    EXPECT_TRUE(aim2.ok());
    const Transform c = isometry(camera_by_hand(s.head.geometry(), moved, aim2.angles.tilt, aim2.angles.pan_left, Side::left));
    s.views.push_back(StereoView{c, project(cam, c, point).xy});
  }
  return s;
}

TEST(Stereo, RecoversProjectedPointsAllMethods) {
  Rng rng(0x5252);
  for (int i = 0; i < 500; ++i) {
    const Loc l = rng.pose_near_experiment();
    const Vec3 fixation = rng.target_ahead(l, 800, 4000, 15);
    const Vec3 point = fixation + Vec3(rng.uniform(-150, 150), rng.uniform(-150, 150), rng.uniform(-150, 150));
    for (bool third : {false, true}) {
      const Scene s = make_scene(l, fixation, point, third);
      const CameraIntrinsics& cam = s.head.geometry().camera;
      const StereoResult pi = triangulate_pseudoinverse(cam, s.views);
      ASSERT_TRUE(pi.ok()) << to_string(pi.status);
      EXPECT_LT((pi.point_lab - point).norm(), 1e-6) << i << (third ? " N=3" : " N=2");
      EXPECT_LT(pi.gap_mm, 1e-6);
      if (!third) {
        const StereoResult mid = triangulate_midpoint(cam, s.views[0], s.views[1]);
        ASSERT_TRUE(mid.ok());
        EXPECT_LT((mid.point_lab - point).norm(), 1e-6) << i;
        EXPECT_LT(mid.gap_mm, 1e-6);
      }
    }
  }
}

TEST(Stereo, GapGrowsWithPixelError) {
  const Loc l = Loc::from_val(1300, -98, 780, -6.4, -90, 0);
  const Vec3 fixation(2140, -170, 805);
  Scene s = make_scene(l, fixation, fixation + Vec3(20, 30, -40), false);
  const CameraIntrinsics& cam = s.head.geometry().camera;
  double previous_pi = 0, previous_mid = 0;
  for (double dy : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    std::vector<StereoView> v = s.views;
    v[1].pixel.y() += dy;  // vertical disagreement: the rays no longer meet
    const StereoResult pi = triangulate_pseudoinverse(cam, v);
    const StereoResult mid = triangulate_midpoint(cam, v[0], v[1]);
    ASSERT_TRUE(pi.ok() && mid.ok());
    EXPECT_GT(pi.gap_mm, previous_pi);
    EXPECT_GT(mid.gap_mm, previous_mid);
    // About depth * dy / (f s) mm at 850 mm: dy = 1 px is ~0.67 mm.
    EXPECT_NEAR(mid.gap_mm, 850 * dy / (980.5 * 1.289), 0.3 * 850 * dy / (980.5 * 1.289)) << dy;
    previous_pi = pi.gap_mm;
    previous_mid = mid.gap_mm;
  }
}

TEST(Stereo, MidpointMatchesTr259Section12Formulas) {
  // a_L, a_R from Duda and Hart as printed in TR259 12, with L_L at the origin.
  const Loc l = Loc::from_val(1300, -98, 780, -6.4, -90, 0);
  Scene s = make_scene(l, Vec3(2140, -170, 805), Vec3(2100, -120, 830), false);
  s.views[0].pixel += Vec2(0.7, -0.4);  // noisy, so the rays miss each other
  const CameraIntrinsics& cam = s.head.geometry().camera;
  const Vec3 ll = s.views[0].lab_from_camera.translation(), lr = s.views[1].lab_from_camera.translation();
  const Vec3 ul = s.views[0].lab_from_camera.linear() * ray_in_camera(cam, s.views[0].pixel);
  const Vec3 ur = s.views[1].lab_from_camera.linear() * ray_in_camera(cam, s.views[1].pixel);
  const Vec3 delta = lr - ll;
  const double c = ul.dot(ur);
  const double al = (ul.dot(delta) - c * ur.dot(delta)) / (1 - c * c);
  const double ar = (-ur.dot(delta) + c * ul.dot(delta)) / (1 - c * c);
  const Vec3 x = ll + (al * ul + (delta + ar * ur)) / 2;
  const StereoResult mid = triangulate_midpoint(cam, s.views[0], s.views[1]);
  ASSERT_TRUE(mid.ok());
  EXPECT_LT((mid.point_lab - x).norm(), 1e-9);
  EXPECT_NEAR(mid.gap_mm, (al * ul - (delta + ar * ur)).norm(), 1e-9);
}

TEST(Stereo, BadViews) {
  const CameraIntrinsics cam;
  const std::vector<StereoView> one{StereoView{Transform::Identity(), Vec2(255, 255)}};
  EXPECT_EQ(triangulate_pseudoinverse(cam, one).status, StereoStatus::too_few_views);
  const StereoView a{Transform::Identity(), Vec2(255, 255)};
  const StereoView b{isometry(Eigen::Affine3d(ht(100, 0, 0))), Vec2(255, 255)};  // parallel rays
  EXPECT_EQ(triangulate_midpoint(cam, a, b).status, StereoStatus::degenerate);
  const std::vector<StereoView> parallel{a, b};
  EXPECT_EQ(triangulate_pseudoinverse(cam, parallel).status, StereoStatus::degenerate);
  const StereoView nan{Transform::Identity(), Vec2(std::numeric_limits<double>::quiet_NaN(), 255)};
  EXPECT_EQ(triangulate_midpoint(cam, nan, b).status, StereoStatus::non_finite_input);
  const std::vector<StereoView> with_nan{nan, b};
  EXPECT_EQ(triangulate_pseudoinverse(cam, with_nan).status, StereoStatus::non_finite_input);
}

}  // namespace
}  // namespace gazed::kin
