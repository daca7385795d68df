// The ground truth evaluator against the kinematics' own forward chain.
#include "gazed/control/gaze_rate.hpp"
#include "gazed/sim/truth.hpp"

#include <gtest/gtest.h>

#include <random>

namespace gazed::sim {
namespace {

TEST(Truth, AgreesWithTheForwardChain) {
  for (const char* profile : {"tr394", "tr394-text", "tr259"}) {
    const kin::HeadModel head(*kin::head_profile(profile));
    const TruthEvaluator truth(head);
    std::mt19937_64 gen(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 500; ++i) {
      const kin::Loc loc = kin::Loc::from_val(1300 + 100 * u(gen), -98 + 100 * u(gen), 780 + 100 * u(gen),
                                              -6.4 + 30 * u(gen), -90 + 20 * u(gen), 20 * u(gen));
      const kin::HeadAngles m{0.3 * u(gen), 0.5 * u(gen), 0.5 * u(gen)};
      const kin::Vec3 target(2140 + 500 * u(gen), -170 + 500 * u(gen), 805 + 500 * u(gen));
      const ArmPose pose{kin::Vec3(loc.x, loc.y, loc.z), kin::lab_from_tool_rotation(loc.o, loc.a, loc.t)};
      const GazeErrors g = truth.evaluate(pose, m, target);
      EXPECT_NEAR(g.angle_rad[0], head.optic_axis_error(loc, m, kin::Side::left, target), 1e-12);
      EXPECT_NEAR(g.angle_rad[1], head.optic_axis_error(loc, m, kin::Side::right, target), 1e-12);
      EXPECT_NEAR(g.distance_mm[0], head.optic_axis_distance(loc, m, kin::Side::left, target), 1e-9);
      EXPECT_NEAR(g.distance_mm[1], head.optic_axis_distance(loc, m, kin::Side::right, target), 1e-9);
    }
  }
}

TEST(Truth, AimedExactlyIsZero) {
  const kin::HeadModel head;
  const TruthEvaluator truth(head);
  const kin::Loc loc = kin::Loc::from_val(1300, -98, 780, -6.4, -90, 0);
  const kin::Vec3 target(2140, -170, 805);
  const kin::AimResult aim = head.aim(loc, target);
  ASSERT_TRUE(aim.ok());
  const GazeErrors g = truth.evaluate({kin::Vec3(loc.x, loc.y, loc.z), kin::lab_from_tool_rotation(loc.o, loc.a, loc.t)},
                                      aim.angles, target);
  EXPECT_LT(g.angle_rad[0], 1e-12);
  EXPECT_LT(g.angle_rad[1], 1e-12);
  EXPECT_LT(g.distance_mm[0], 1e-9);
}

}  // namespace
}  // namespace gazed::sim
