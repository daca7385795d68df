// The scenarios' motions against the reports' descriptions (TR394 7 and 8).
#include "gazed/sim/scenario.hpp"

#include "gazed/control/so3.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::sim {
namespace {

kin::Vec3 speed_of(const Scenario& s, double t) {
  const double h = 1e-5;
  return (s.arm(t + h).position_lab - s.arm(t - h).position_lab) / (2 * h);
}

TEST(Scenarios, AllNamesMakeAScenario) {
  for (const std::string& n : scenario_names()) {
    const auto s = make_scenario(n, 1);
    ASSERT_TRUE(s) << n;
    EXPECT_EQ(s->name(), n);
  }
  EXPECT_FALSE(make_scenario("nope", 1));
}

TEST(Scenarios, CircleIsTr394Section7) {
  // Radius 150 mm in the LAB y-z plane around the initial location, 10.9 s a revolution
  // (86.5 mm/s), orientation fixed; it starts at rest and is up to speed after the ramp.
  const auto s = make_scenario("circle", 1);
  const kin::Vec3 centre(1300, -98, 780);
  EXPECT_LT(speed_of(*s, 0.0).norm(), 1e-6);
  for (double t = kStartRampS; t < 40; t += 0.37) {
    const ArmPose p = s->arm(t);
    EXPECT_NEAR((p.position_lab - centre).norm(), 150.0, 1e-9);
    EXPECT_NEAR(p.position_lab.x(), 1300.0, 1e-12);
    EXPECT_NEAR(speed_of(*s, t).norm(), 2 * kin::kPi * 150 / 10.9, 1e-4);
    EXPECT_LT((s->arm(t + 10.9).position_lab - p.position_lab).norm(), 1e-9);
    EXPECT_TRUE(p.lab_from_tool.isApprox(
        kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4), -kin::kPi / 2, 0)));
  }
  // TR394 7 gives the speed as 86.5 mm/s.
  EXPECT_NEAR(speed_of(*s, 20.0).norm(), 86.5, 0.1);
  EXPECT_EQ(s->target(5.0).position_lab, kin::Vec3(2140, -170, 805));
}

TEST(Scenarios, CircleSwingIsTheCircleWithTheToolTurningAboutTheLabVertical) {
  // The same positions as the circle; the orientation is the circle's turned about LAB z by
  // 4 sin(2 pi t' / 6) degrees (t' the circle's clock, t - 0.5 s after the 1 s start ramp).
  const auto s = make_scenario("circle-swing", 1), c = make_scenario("circle", 1);
  EXPECT_LT(speed_of(*s, 0.0).norm(), 1e-6);
  double widest = 0;
  for (double t = 0; t < 40; t += 0.01) {
    const ArmPose p = s->arm(t), q = c->arm(t);
    EXPECT_LT((p.position_lab - q.position_lab).norm(), 1e-12);
    const kin::Vec3 turn = control::so3_log(p.lab_from_tool * q.lab_from_tool.transpose());
    EXPECT_LT(std::hypot(turn.x(), turn.y()), 1e-12) << "a turn about LAB z only, t " << t;
    if (t >= kStartRampS) {
      const double want = kin::deg_to_rad(kSwingAmplitudeDeg) *
                          std::sin(2 * kin::kPi * (t - 0.5 * kStartRampS) / kSwingPeriodS);
      EXPECT_NEAR(turn.z(), want, 1e-12) << t;
    }
    widest = std::max(widest, std::abs(turn.z()));
  }
  EXPECT_NEAR(kin::rad_to_deg(widest), 4.0, 1e-3);
  // The turn's rate: at most 2 pi 4 / 6 = 4.19 deg/s.
  const double h = 1e-5, t0 = 0.5 * kStartRampS + 6.0;  // a zero crossing of the swing
  const kin::Vec3 w =
      control::so3_log(s->arm(t0 + h).lab_from_tool * s->arm(t0 - h).lab_from_tool.transpose()) /
      (2 * h);
  EXPECT_NEAR(kin::rad_to_deg(w.norm()), 2 * kin::kPi * 4.0 / 6.0, 1e-4);
  EXPECT_EQ(s->target(5.0).position_lab, kin::Vec3(2140, -170, 805));
}

TEST(Scenarios, SweepYIsTr394Section8) {
  const auto s = make_scenario("sweep-y", 1);
  double lo = 1e9, hi = -1e9;
  for (double t = 0; t < 6; t += 0.001) {
    lo = std::min(lo, s->arm(t).position_lab.y());
    hi = std::max(hi, s->arm(t).position_lab.y());
  }
  EXPECT_NEAR(lo, 0.0, 1e-6);
  EXPECT_NEAR(hi, 1000.0, 1e-3);
  EXPECT_NEAR(speed_of(*s, 0.5).y(), 1000.0, 1e-3);  // constant speed between the reversals
  EXPECT_EQ(s->target(0).position_lab, kin::Vec3(11300, -82.55, 1214.3));
}

TEST(Scenarios, SweepOTurnsAtATenthOfARadianPerSecond) {
  const auto s = make_scenario("sweep-o", 1);
  const double h = 1e-5;
  const kin::Vec3 w =
      control::so3_log(s->arm(0.5 + h).lab_from_tool * s->arm(0.5 - h).lab_from_tool.transpose()) /
      (2 * h);
  EXPECT_NEAR(w.norm(), kin::deg_to_rad(5.73), 1e-6);  // ERRATA 10: 5.73° in 1 s
  // Only the orientation moves: the position stays TR394 8's start, (1300, 0, 1000) mm.
  for (double t = 0; t < 6; t += 0.1)
    EXPECT_LT((s->arm(t).position_lab - kin::Vec3(1300, 0, 1000)).norm(), 1e-9) << t;
}

TEST(Scenarios, RandomMotionIsSmoothAndBounded) {
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    const auto s = make_scenario("random", seed);
    double vmax = 0, wmax = 0;
    for (double t = 0; t < 120; t += 0.01) {
      vmax = std::max(vmax, speed_of(*s, t).norm());
      const double h = 1e-5;
      wmax = std::max(wmax, control::so3_log(s->arm(t + h).lab_from_tool *
                                             s->arm(t - h).lab_from_tool.transpose())
                                    .norm() /
                                (2 * h));
    }
    EXPECT_LE(vmax, 120.0 + 1e-6) << seed;
    EXPECT_LE(kin::rad_to_deg(wmax), 8.0 * 1.05) << seed;
    EXPECT_GT(vmax, 20.0) << seed;
  }
  const auto a = make_scenario("random", 1), b = make_scenario("random", 2);
  EXPECT_GT((a->arm(30).position_lab - b->arm(30).position_lab).norm(), 1.0);
}

TEST(Scenarios, StepMovesBetweenWaypointsAndHolds) {
  const auto s = make_scenario("step", 1);
  const kin::Vec3 home(1300, -98, 780);
  EXPECT_LT((s->arm(1.0).position_lab - home).norm(), 1e-9);
  EXPECT_LT((s->arm(2.5 + 0.31).position_lab - (home + kin::Vec3(0, 100, 0))).norm(), 1e-9);
  EXPECT_LT((s->arm(5.0 + 1.0).position_lab - (home + kin::Vec3(0, 100, 80))).norm(), 1e-9);
  EXPECT_LT((s->arm(10.0 + 1.0).position_lab - home).norm(), 1e-9);
}

TEST(Scenarios, MovingTargetEventsDescribeTheTarget) {
  const auto s = make_scenario("moving-target", 1);
  const auto events = s->target_events(60.0);
  ASSERT_EQ(events.size(), 13U);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const TargetEvent& e = events[i];
    // Extrapolating an event to just before the next one lands on the target.
    const double t = e.t_s + 4.999;
    EXPECT_LT(
        (e.target.position_lab + e.target.velocity_lab * (t - e.t_s) - s->target(t).position_lab)
            .norm(),
        1e-9);
  }
  EXPECT_LT((s->target(20.0).position_lab - kin::Vec3(2140, -170, 805)).norm(),
            1e-9);  // a closed path
}

}  // namespace
}  // namespace gazed::sim
