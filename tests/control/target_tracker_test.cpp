// The tracked target (control/target_tracker.hpp, issue 14): the third-degree fading-memory
// gains, the point filter on exact polynomials, the pose at a past moment, pixels placed with
// the camera poses of their moment, every refusal, and the stale stream's deceleration.
#include "gazed/control/target_tracker.hpp"

#include "gazed/config/config.hpp"
#include "gazed/control/gaze_rate.hpp"
#include "gazed/control/so3.hpp"
#include "gazed/engine/observations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace gazed::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const kin::Vec3 kTarget(2140, -170, 805);  // TR394 7

TargetTrackerConfig shipped() { return engine::tracker_config(config::defaults()); }

TEST(PointGains, ThirdDegreeFadingMemoryPutsEveryEigenvalueAtTheta) {
  // (M - theta I)^4 = 0 (Cayley-Hamilton for the characteristic polynomial (z - theta)^4), with
  // M = (I - K H) F of the constant-jerk model at a unit interval: independent of the formulas.
  for (double theta : {0.0, 0.3, 0.6, 0.85}) {
    const PointGains g = PointGains::fading_memory(theta, 3);
    Eigen::Matrix4d f;
    f << 1, 1, 0.5, 1.0 / 6.0, 0, 1, 1, 0.5, 0, 0, 1, 1, 0, 0, 0, 1;
    const Eigen::Vector4d k(g.abg.alpha, g.abg.beta, 2 * g.abg.gamma, g.delta);
    Eigen::RowVector4d h(1, 0, 0, 0);
    const Eigen::Matrix4d m = (Eigen::Matrix4d::Identity() - k * h) * f;
    const Eigen::Matrix4d n = m - theta * Eigen::Matrix4d::Identity();
    EXPECT_LT((n * n * n * n).cwiseAbs().maxCoeff(), 1e-12) << theta;
    EXPECT_TRUE(g.valid()) << theta;
  }
  // Degree 2 is the pose filter's.
  EXPECT_EQ(PointGains::fading_memory(0.6, 2).abg, AbgGains::fading_memory(0.6));
  EXPECT_FALSE((PointGains{AbgGains{1.9, 3, 1}, 0.5}).valid());
}

TEST(PointFilter, ThirdDegreeFollowsACubicExactly) {
  // A cubic has a constant jerk: a constant-jerk filter's prediction converges onto it at any
  // interval, where a second-degree one lags by the jerk.
  auto cubic = [](double t) { return kin::Vec3(1 + 2 * t, -3 * t * t, 40 * t * t * t); };
  PointFilter third(PointGains::fading_memory(0.7, 3)), second(PointGains::fading_memory(0.7, 2));
  double t = 0;
  for (int i = 0; i < 400; ++i, t += 1.0 / 30 + 0.004 * ((i % 3) - 1)) {
    third.update(t, cubic(t));
    second.update(t, cubic(t));
  }
  const double ahead = t + 0.1;
  EXPECT_LT((third.predict(ahead).position_lab - cubic(ahead)).norm(), 1e-6);
  EXPECT_NEAR(third.predict(ahead).velocity_lab.z(), 120 * ahead * ahead, 1e-4);
  EXPECT_GT((second.predict(ahead).position_lab - cubic(ahead)).norm(), 1e-3);
}

TEST(PoseAt, InterpolatesBetweenSamplesAndRefusesBeforeTheOldest) {
  PoseHistory h(8);
  PoseFilter f(AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.6));
  const kin::Loc a = kin::Loc::from_val(1300, -98, 780, -6.4, -90, 0);
  const kin::Loc b = kin::Loc::from_val(1310, -88, 790, -4.4, -90, 0);
  h.push(1.0, a);
  h.push(1.1, b);
  kin::Vec3 p;
  kin::Mat3 r;
  ASSERT_TRUE(pose_at(h, f, 1.025, p, r));
  EXPECT_LT((p - kin::Vec3(1302.5, -95.5, 782.5)).norm(), 1e-9);
  // A quarter of the way along the rotation from a to b, whatever O, A, T give it.
  const kin::Mat3 ra = kin::lab_from_tool_rotation(a.o, a.a, a.t);
  const kin::Mat3 rb = kin::lab_from_tool_rotation(b.o, b.a, b.t);
  const kin::Vec3 w = so3_log(rb * ra.transpose());
  EXPECT_LT((so3_log(r * ra.transpose()) - 0.25 * w).norm(), 1e-12);
  EXPECT_FALSE(pose_at(h, f, 0.99, p, r));
  ASSERT_TRUE(pose_at(h, f, 1.1, p, r));
  EXPECT_LT((p - kin::Vec3(1310, -88, 790)).norm(), 1e-9);
}

/// A head at rest at one pose, its axes turning at known rates since t = 0.
struct Past {
  kin::HeadModel head;
  PoseHistory history{64};
  PoseFilter filter{AbgGains::fading_memory(0.6), AbgGains::fading_memory(0.6)};
  std::array<AxisModel, 3> axes{AxisModel(0, -1, 1), AxisModel(0, -1, 1), AxisModel(0, -1, 1)};
  kin::Loc loc = kin::Loc::from_val(1300, -98, 780, -6.4, -90, 0);
  kin::HeadAngles at0;
  std::array<double, 3> rate{0.05, 0.2, -0.1};  // rad/s

  Past() {
    at0 = head.aim(loc, kTarget).angles;
    axes[0].reset(0, at0.tilt, rate[0]);
    axes[1].reset(0, at0.pan_left, rate[1]);
    axes[2].reset(0, at0.pan_right, rate[2]);
    for (int i = 0; i <= 20; ++i) history.push(0.05 * i, loc);
  }
  HeadPast view() const { return HeadPast{head, history, filter, {&axes[0], &axes[1], &axes[2]}}; }
  kin::HeadAngles angles(double t) const {
    return {at0.tilt + rate[0] * t, at0.pan_left + rate[1] * t, at0.pan_right + rate[2] * t};
  }
  kin::Vec2 pixel(double t, kin::Side side, const kin::Vec3& p) const {
    return kin::project(head.geometry().camera, head.lab_from_camera(loc, angles(t), side), p).xy;
  }
};

TEST(PlacePixels, UsesTheCameraPosesOfTheImagesMoment) {
  const Past past;
  const kin::Vec3 point = kTarget + kin::Vec3(-30, 40, 25);
  const double t_image = 0.4;
  const kin::Vec2 l = past.pixel(t_image, kin::Side::left, point);
  const kin::Vec2 r = past.pixel(t_image, kin::Side::right, point);
  const PlacedPixels at_image = place_pixels(past.view(), t_image, l, r);
  ASSERT_TRUE(at_image.placed);
  ASSERT_TRUE(at_image.stereo.ok());
  EXPECT_LT((at_image.stereo.point_lab - point).norm(), 1e-6);
  EXPECT_LT(at_image.stereo.gap_mm, 1e-6);
  // Placed as of a later moment (the axes have turned since), the point is missed by
  // centimetres: what taking an observation as of its arrival does. (The rays still nearly
  // meet: the shared tilt keeps them coplanar, so the gap does not show this error.)
  const PlacedPixels late = place_pixels(past.view(), t_image + 0.06, l, r);
  ASSERT_TRUE(late.placed);
  EXPECT_GT((late.stereo.point_lab - point).norm(), 10.0);
  // Before the history: not placed.
  EXPECT_FALSE(place_pixels(past.view(), -0.1, l, r).placed);
  EXPECT_EQ(earliest_known_s(past.view()), 0.0);
}

TEST(PlacePixels, PixelsThatMeetBehindTheCamerasAreNoStereo) {
  const Past past;
  // Both images far to the outside: the rays diverge forward and meet behind the head. Which
  // pixel is "outside" follows from the cameras: the left camera sits at -x of the right
  // one in the camera frame (x right), so its ray through a pixel right of the other's
  // converges, and the mirrored pair diverges.
  const kin::HeadAngles a = past.angles(0.5);
  const kin::Vec3 lc = past.head.lab_from_camera(past.loc, a, kin::Side::left).translation();
  const kin::Transform right = past.head.lab_from_camera(past.loc, a, kin::Side::right);
  const double right_x_in_left =
      (kin::rigid_inverse(past.head.lab_from_camera(past.loc, a, kin::Side::left)) *
       right.translation())
          .x();
  ASSERT_GT(std::abs(right_x_in_left), 100.0) << (lc - right.translation()).norm();
  const double out = right_x_in_left > 0 ? -1 : 1;  // the left image's outward direction
  const PlacedPixels p = place_pixels(past.view(), 0.5, kin::Vec2(255 + 200 * out, 255),
                                      kin::Vec2(255 - 200 * out, 255));
  ASSERT_TRUE(p.placed);
  EXPECT_FALSE(p.stereo.ok());
  const PlacedPixels q = place_pixels(past.view(), 0.5, kin::Vec2(255 - 20 * out, 255),
                                      kin::Vec2(255 + 20 * out, 255));
  EXPECT_TRUE(q.stereo.ok());  // converging: in front
}

TEST(TargetTracker, EveryRefusalIsCountedAndLeavesTheEstimate) {
  TargetTrackerConfig cfg = shipped();
  cfg.burst = 2;
  cfg.max_rate_hz = 10;
  TargetTracker tr(cfg);
  const kin::Vec3 eye(1300, -98, 780);
  ASSERT_EQ(tr.check_time(1.0, 1.05, 0.0), ObservationVerdict::accepted);
  ASSERT_EQ(tr.accept(1.0, kTarget, 1.05, eye), ObservationVerdict::accepted);
  const PointEstimate before = tr.estimate_at(1.1);
  using V = ObservationVerdict;
  EXPECT_EQ(tr.check_time(kNaN, 1.1, 0.0), V::non_finite);
  EXPECT_EQ(tr.check_time(1.1 + cfg.max_future_s + 1e-3, 1.1, 0.0), V::from_future);
  EXPECT_EQ(tr.check_time(1.02, 1.1, 1.03), V::older_than_history);  // the history
  EXPECT_EQ(tr.check_time(1.1 - cfg.max_age_s - 0.01, 1.1, 0.0), V::older_than_history);  // age
  EXPECT_EQ(tr.check_time(1.0, 1.1, 0.0), V::out_of_order);
  EXPECT_EQ(tr.check_time(0.99, 1.1, 0.0), V::out_of_order);
  EXPECT_EQ(tr.check_time(1.0005, 1.1, 0.0), V::too_fast);  // within 1 ms of the last
  EXPECT_EQ(tr.refuse(V::gap_too_large), V::gap_too_large);
  EXPECT_EQ(tr.refuse(V::no_stereo), V::no_stereo);
  EXPECT_EQ(tr.accept(1.05, kin::Vec3(kNaN, 0, 0), 1.1, eye), V::non_finite);
  // The rate: the burst of 2 (one taken above), refilled at 10 Hz.
  EXPECT_EQ(tr.check_time(1.06, 1.1, 0.0), V::accepted);
  EXPECT_EQ(tr.check_time(1.07, 1.1, 0.0), V::too_fast);
  EXPECT_EQ(tr.check_time(1.08, 1.2 + 1e-9, 0.0), V::accepted);  // 0.1 s later: one more
  const auto& n = tr.counts();
  EXPECT_EQ(n[static_cast<std::size_t>(V::accepted)], 1u);  // check_time does not count these
  for (V v : {V::from_future, V::gap_too_large, V::no_stereo})
    EXPECT_EQ(n[static_cast<std::size_t>(v)], 1u) << to_string(v);
  for (V v : {V::non_finite, V::older_than_history, V::out_of_order, V::too_fast})
    EXPECT_EQ(n[static_cast<std::size_t>(v)], 2u) << to_string(v);
  EXPECT_EQ(tr.refused(), 11u);
  const PointEstimate after = tr.estimate_at(1.1);
  EXPECT_EQ(after.position_lab, before.position_lab);
  EXPECT_EQ(after.velocity_lab, before.velocity_lab);
}

TEST(TargetTracker, AStoppedStreamComesToRestAtItsLastEstimate) {
  const TargetTrackerConfig cfg = shipped();
  TargetTracker tr(cfg);
  const kin::Vec3 eye(1300, -98, 780), v(0, 100, 0);  // 100 mm/s across the line of sight
  double t = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) {
    ASSERT_EQ(tr.check_time(t, t + 0.06, -1.0), ObservationVerdict::accepted);
    ASSERT_EQ(tr.accept(t, kTarget + v * t, t + 0.06, eye), ObservationVerdict::accepted);
  }
  const double t_last = t - 1.0 / 30, arrival = t_last + 0.06;
  EXPECT_FALSE(tr.stale(arrival + cfg.stale_after_s - 1e-3));
  EXPECT_TRUE(tr.stale(arrival + cfg.stale_after_s + 1e-3));
  // Full motion for coast_s past the last image, then a uniform deceleration over stop_s: it
  // travels v stop_s / 2 more and stays there, at rest.
  const kin::Vec3 at_coast = kTarget + v * (t_last + cfg.coast_s);
  EXPECT_LT((tr.estimate_at(t_last + cfg.coast_s).position_lab - at_coast).norm(), 1e-6);
  const kin::Vec3 rest = at_coast + v * cfg.stop_s / 2;
  EXPECT_LT((tr.estimate_at(t_last + cfg.coast_s + cfg.stop_s).position_lab - rest).norm(), 1e-6);
  EXPECT_LT((tr.estimate_at(t_last + 100).position_lab - rest).norm(), 1e-6);
  EXPECT_EQ(tr.estimate_at(t_last + 100).velocity_lab, kin::Vec3::Zero());
  double speed = 1e9;
  for (double u = 0; u <= cfg.stop_s; u += 0.05) {
    const double s = tr.estimate_at(t_last + cfg.coast_s + u).velocity_lab.norm();
    EXPECT_LE(s, speed + 1e-9);  // decelerating, never speeding up
    speed = s;
  }
}

TEST(TargetTracker, WithoutCompensationAnObservationCountsAsOfItsArrival) {
  TargetTrackerConfig cfg = shipped();
  cfg.compensate_latency = false;
  TargetTracker tr(cfg);
  const kin::Vec3 eye(1300, -98, 780), v(0, 100, 0);
  double t = 0;
  for (int i = 0; i < 60; ++i, t += 1.0 / 30) {
    ASSERT_EQ(tr.check_time(t, t + 0.06, -1.0), ObservationVerdict::accepted);
    ASSERT_EQ(tr.accept(t, kTarget + v * t, t + 0.06, eye), ObservationVerdict::accepted);
  }
  // The estimate lags the true motion by the latency: 60 ms at 100 mm/s.
  const double now = t - 1.0 / 30 + 0.06;
  EXPECT_NEAR((tr.estimate_at(now).position_lab - (kTarget + v * now)).y(), -6.0, 1e-6);
}

}  // namespace
}  // namespace gazed::control
