// gazereplay's comparison on hand-made command lists: each expectation follows from the
// tolerances' definitions (tools/gazereplay/include/gazed/replay/replay.hpp).
#include "gazed/replay/replay.hpp"

#include <gtest/gtest.h>

namespace gazed::replay {
namespace {

using drivers::CapturePort;

std::vector<Command> motor(const std::vector<std::pair<double, std::string>>& lines) {
  std::vector<TimedChunk> chunks;
  for (const auto& [t, text] : lines) chunks.push_back({t, CapturePort::motor, text + "\r"});
  return commands_of(chunks);
}

Tolerances tol() {
  Tolerances t;
  t.velocity_dps = 0.01;
  t.angle_deg = 0.01;
  t.time_ms = 20;
  return t;
}

TEST(ReplayCompare, CommandsAreSplitAtCrAcrossChunksAndStampedWithTheirEnd) {
  const auto c = commands_of({{1.0, CapturePort::motor, "VL 1."}, {1.5, CapturePort::motor, "250\rS\rAT -3.5\r"},
                              {2.0, CapturePort::val, "L\r"}, {2.5, CapturePort::motor, "XX\r"}});
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].code, 'V');
  EXPECT_EQ(c[0].axis, 1);
  EXPECT_DOUBLE_EQ(c[0].value, 1.25);
  EXPECT_DOUBLE_EQ(c[0].t_s, 1.5);
  EXPECT_EQ(c[1].code, 'S');
  EXPECT_EQ(c[2].code, 'A');
  EXPECT_EQ(c[2].axis, 0);
  EXPECT_DOUBLE_EQ(c[2].value, -3.5);
  EXPECT_EQ(c[3].code, 'L');
  EXPECT_EQ(c[3].port, CapturePort::val);
  EXPECT_EQ(c[4].code, 'E');  // not a motor command
}

TEST(ReplayCompare, IdenticalListsMatch) {
  const auto e = motor({{0.0, "S"}, {1.0, "VL 5.000"}, {1.1, "PT"}, {2.0, "VL -1.000"}});
  const auto r = compare(e, e, tol(), 10);
  EXPECT_TRUE(r.match());
  EXPECT_EQ(r.max_velocity_diff_dps, 0.0);
  EXPECT_EQ(r.expected_velocity, 2u);
}

TEST(ReplayCompare, AVelocityChangeMayComeWithinTheTimeTolerance) {
  const auto e = motor({{1.000, "VL 5.000"}});
  EXPECT_TRUE(compare(e, motor({{1.015, "VL 5.000"}}), tol(), 10).match());
  EXPECT_TRUE(compare(e, motor({{0.985, "VL 5.000"}}), tol(), 10).match());
  const auto late = compare(e, motor({{1.030, "VL 5.000"}}), tol(), 10);
  ASSERT_FALSE(late.match());
  // Within ±20 ms of 1.000 the replay's left pan is still at 0: 5 °/s apart.
  EXPECT_DOUBLE_EQ(late.differences.front().t_s, 1.0);
  EXPECT_EQ(late.differences.front().what, "L");
  EXPECT_EQ(late.differences.front().expected, "5.000");
  EXPECT_EQ(late.differences.front().got, "0.000");
}

TEST(ReplayCompare, VelocitiesWithinTheToleranceMatchBeyondItDoNot) {
  const auto e = motor({{1.0, "VR 5.000"}});
  const auto near = compare(e, motor({{1.0, "VR 5.008"}}), tol(), 10);
  EXPECT_TRUE(near.match());
  EXPECT_NEAR(near.max_velocity_diff_dps, 0.008, 1e-9);
  const auto far = compare(e, motor({{1.0, "VR 5.020"}}), tol(), 10);
  ASSERT_FALSE(far.match());
  EXPECT_EQ(far.differences.front().what, "R");
  EXPECT_EQ(far.differences.front().got, "5.020");
}

TEST(ReplayCompare, AnExtraCommandInTheReplayIsADifference) {
  const auto e = motor({{1.0, "VT 1.000"}});
  const auto r = compare(e, motor({{1.0, "VT 1.000"}, {3.0, "VT 2.000"}}), tol(), 10);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_DOUBLE_EQ(r.differences.front().t_s, 3.0);
  EXPECT_EQ(r.differences.front().expected, "1.000");
  EXPECT_EQ(r.differences.front().got, "2.000");
}

TEST(ReplayCompare, StopSetsEveryAxisToZeroAndIsPairedItself) {
  // The same velocities (S zeroes L as VL 0 does), but the S itself is missing from the replay.
  const auto e = motor({{1.0, "VL 3.000"}, {2.0, "S"}});
  const auto r = compare(e, motor({{1.0, "VL 3.000"}, {2.0, "VL 0.000"}}), tol(), 10);
  ASSERT_EQ(r.differences.size(), 1u);
  EXPECT_EQ(r.differences.front().what, "S");
  EXPECT_EQ(r.differences.front().got, "-");
}

TEST(ReplayCompare, SlewTargetsWithinTheAngleTolerance) {
  const auto e = motor({{1.0, "AL 12.000"}});
  EXPECT_TRUE(compare(e, motor({{1.002, "AL 12.005"}}), tol(), 10).match());
  EXPECT_FALSE(compare(e, motor({{1.002, "AL 12.050"}}), tol(), 10).match());
}

TEST(ReplayCompare, CommandsAfterTheEndAreIgnored) {
  const auto e = motor({{1.0, "VL 3.000"}});
  EXPECT_TRUE(compare(e, motor({{1.0, "VL 3.000"}, {10.5, "VL 9.000"}}), tol(), 10).match());
}

}  // namespace
}  // namespace gazed::replay
