// VAL's location frames: what robotalk and probocom print, and when the host has them.
#include "gazed/sim/val_sensor.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::sim {
namespace {

/// The arm parked at the TR394 7 location.
class Parked final : public Scenario {
 public:
  std::string_view name() const override { return "parked"; }
  ArmPose arm(double) const override {
    return {kin::Vec3(1300, -98, 780), kin::lab_from_tool_rotation(kin::deg_to_rad(-6.4), kin::deg_to_rad(-90), 0)};
  }
  TargetState target(double) const override { return {}; }
};

TEST(ValSensor, RobotalkFrameAsValPrintsItAfterItsWireTime) {
  const Parked parked;
  ValSensor val(ValSensorConfig{}, parked, 1);
  const ValFrame& f = val.next_frame();
  EXPECT_EQ(f.text, "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  ASSERT_EQ(f.text.size(), 37U);
  // 37 bytes of 10 bits at 9600 baud: 38.54 ms from the first byte to the terminator.
  EXPECT_DOUBLE_EQ(f.t_end_s - f.t_start_s, 37 * 10 / 9600.0);
  EXPECT_EQ(f.t_pose_s, f.t_start_s);
  EXPECT_EQ(f.values[3], -6.4);
  const double end = f.t_end_s;
  val.pop_frame();  // the next frame starts when the previous one is done
  EXPECT_DOUBLE_EQ(val.next_frame().t_start_s, end);
}

TEST(ValSensor, RobotalkRoundsToATenth) {
  const std::unique_ptr<Scenario> circle = make_scenario("circle", 1);
  ValSensor val(ValSensorConfig{}, *circle, 1);
  for (int i = 0; i < 500; ++i) {
    const ValFrame& f = val.next_frame();
    const ArmPose p = circle->arm(f.t_pose_s);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LE(std::fabs(f.values[static_cast<std::size_t>(k)] - p.position_lab[k]), 0.05 + 1e-9);
      EXPECT_NEAR(f.values[static_cast<std::size_t>(k)] * 10, std::round(f.values[static_cast<std::size_t>(k)] * 10), 1e-6);
    }
    val.pop_frame();
  }
}

TEST(ValSensor, FrameGapAndFixedWidth) {
  const Parked parked;
  ValSensorConfig c;
  c.frame_gap_s = 0.010;
  c.field_width = 8;
  c.baud = 19200;
  ValSensor val(c, parked, 1);
  const ValFrame f = val.next_frame();
  EXPECT_EQ(f.text, "C   1300.0    -98.0    780.0     -6.4    -90.0      0.0\r\n");
  EXPECT_DOUBLE_EQ(f.t_end_s - f.t_start_s, static_cast<double>(f.text.size()) * 10 / 19200.0);
  val.pop_frame();
  EXPECT_DOUBLE_EQ(val.next_frame().t_start_s, f.t_end_s + 0.010);
}

TEST(ValSensor, ProbocomAnswersIntegersAtItsNextLoopPass) {
  const Parked parked;
  ValSensorConfig c;
  c.protocol = ValProtocol::probocom;
  c.probocom_cycle_s = 0.060;
  ValSensor val(c, parked, 4);
  const ValFrame f = val.answer(0.100);
  EXPECT_EQ(f.text, "L 1300 -98 780 -6 -90 0\r\n");
  EXPECT_GE(f.t_pose_s, 0.100);
  EXPECT_LT(f.t_pose_s, 0.160);
  EXPECT_DOUBLE_EQ(f.t_end_s - f.t_start_s, static_cast<double>(f.text.size()) * 10 / 9600.0);
  // The loop passes are evenly spaced: a request just after a pass waits for the next.
  const ValFrame g = val.answer(f.t_pose_s + 0.001);
  EXPECT_NEAR(g.t_pose_s - f.t_pose_s, 0.060, 1e-9);
}

TEST(ValSensor, NoiseStaysWithinItsHalfWidth) {
  const Parked parked;
  ValSensorConfig c;
  c.noise_mm = 0.3;
  c.noise_deg = 0.1;
  ValSensor val(c, parked, 9);
  double spread = 0;
  for (int i = 0; i < 300; ++i) {
    const ValFrame& f = val.next_frame();
    EXPECT_LE(std::fabs(f.values[1] + 98.0), 0.3 + 0.05 + 1e-9);
    EXPECT_LE(std::fabs(f.values[3] + 6.4), 0.1 + 0.05 + 1e-9);
    spread = std::max(spread, std::fabs(f.values[1] + 98.0));
    val.pop_frame();
  }
  EXPECT_GT(spread, 0.2);
}

}  // namespace
}  // namespace gazed::sim
