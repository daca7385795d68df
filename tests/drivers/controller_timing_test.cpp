// When the controller ran each command (drivers/controller_timing.hpp), against exchanges
// worked out by hand from PROTOCOLS.md's timing: 9600 baud 8N1 (a byte in 1/960 s), one
// command executed per 5 ms tick (ticks at multiples of 5 ms here), each answered at once,
// answers leaving one after another. The numbers are those of a read-back of all three axes on
// TR394's circle (docs/stabilization.md "Read-backs").
#include "gazed/drivers/controller_timing.hpp"
#include "gazed/drivers/motor_link.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace gazed::drivers {
namespace {

constexpr double kByte = 1.0 / 960.0;

TEST(ControllerTiming, ACommandArrivesAfterItsBytesAndAfterWhatIsAheadOnTheLine) {
  ControllerTiming t;
  EXPECT_DOUBLE_EQ(t.on_sent(20.2, 3), 20.2 + 3 * kByte);      // "PT\r"
  EXPECT_DOUBLE_EQ(t.on_sent(20.2, 3), 20.2 + 6 * kByte);      // "PL\r" waits behind it
  EXPECT_DOUBLE_EQ(t.on_sent(21.0, 10), 21.0 + 10 * kByte);    // an idle line: from now
}

TEST(ControllerTiming, AQueuedReplyIsDatedFromThePreviousAndTheTickGrid) {
  ControllerTiming t;
  const double pt_at = t.on_sent(20.2, 3);  // 20.203125: runs at the 20.205 tick
  const double pl_at = t.on_sent(20.2, 3);  // 20.20625: waits for the 20.210 tick
  // PT's answer "PT -3.315\r\n" (11 bytes) leaves at 20.205 on an idle line.
  const auto pt = t.on_reply(20.205 + 11 * kByte, 11, pt_at);
  EXPECT_TRUE(pt.exact);
  EXPECT_NEAR(pt.t_s, 20.205, 1e-12);
  // PL's "PL 3.587\r\n" (10 bytes) is ready at 20.210 but leaves when PT's answer is out.
  const double pt_end = 20.205 + 11 * kByte;
  const auto pl = t.on_reply(pt_end + 10 * kByte, 10, pl_at);
  EXPECT_FALSE(pl.exact);
  EXPECT_NEAR(pl.t_s, 20.210, 1e-9) << "one tick after PT, not 'arrival minus own length' ("
                                      << pt_end - 20.210 << " s late)";
  // PR is sent when PT's answer frees a window slot, reaches the controller at 20.219583, runs
  // at the 20.220 tick; its answer (11 bytes) queues behind PL's.
  const double pr_at = t.on_sent(pt_end, 3);
  const auto pr = t.on_reply(pt_end + 10 * kByte + 11 * kByte, 11, pr_at);
  EXPECT_FALSE(pr.exact);
  EXPECT_NEAR(pr.t_s, 20.220, 1e-9);
}

TEST(ControllerTiming, AQueuedReplyIsNeverDatedAfterItLeft) {
  ControllerTiming t;
  t.on_reply(1.0, 3, 0.99);  // exact: ran at 1.0 - 3 bytes (0.996875), the grid's phase
  // The next answer left the moment the first was out (1.0), 3.125 ms after the first ran: a
  // tick later would be 1.001875, after it left, so it is dated when it left.
  const auto q = t.on_reply(1.0 + 11 * kByte, 11, 0.9);
  EXPECT_FALSE(q.exact);
  EXPECT_NEAR(q.t_s, 1.0, 1e-12);
}

TEST(ControllerTiming, ARepliesReadLateIsDatedOnItsTick) {
  // The grid from an answer read on time: K ran at 10.000. The next answers are read 2 ms and
  // 3.5 ms late (a loaded host): each is dated on the tick it left after, 10.005 and 10.010,
  // and the grid does not move later by more than a creep (0.1 ms a reply).
  ControllerTiming t;
  EXPECT_NEAR(t.on_reply(10.0 + 3 * kByte, 3, 9.99).t_s, 10.0, 1e-12);
  const auto late2 = t.on_reply(10.005 + 3 * kByte + 0.002, 3, 10.0);
  EXPECT_TRUE(late2.exact);
  EXPECT_NEAR(late2.t_s, 10.005, 2e-4);
  const auto late4 = t.on_reply(10.010 + 3 * kByte + 0.0035, 3, 10.0);
  EXPECT_NEAR(late4.t_s, 10.010, 3e-4);
  // One read on time again: exactly on the grid.
  EXPECT_NEAR(std::fmod(t.on_reply(10.020 + 3 * kByte, 3, 10.0).t_s - 10.0 + 1e-9, 0.005), 0.0,
              3e-4);
}

TEST(MotorLink, AVelocityAnsweredByKIsReportedWithItsExecutionTime) {
  MotorLinkConfig c;
  c.position_period_s = 0;
  MotorLink link(c);
  ASSERT_EQ(link.set_velocity(Axis::left, 5.489), MotorRequest::queued);
  const auto line = link.poll(20.0383);
  ASSERT_TRUE(line);
  ASSERT_EQ(line->view(), "VL 5.489\r");
  std::vector<MotorLinkReport> reports;
  // Arrives at 20.0383 + 9 bytes; runs at 20.050; "K\r\n" back at 20.050 + 3 bytes.
  link.on_bytes("K\r\n", 20.050 + 3 * kByte, [&](const MotorLinkReport& r) { reports.push_back(r); });
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].kind, MotorLinkReport::Kind::executed);
  EXPECT_EQ(reports[0].command.axis, Axis::left);
  EXPECT_DOUBLE_EQ(reports[0].command.value, 5.489);
  EXPECT_TRUE(reports[0].executed_exact);
  EXPECT_NEAR(reports[0].executed_s, 20.050, 1e-12);
}

TEST(MotorLink, PredictedExecutionsFollowTheWindowTheLineAndTheTicks) {
  MotorLinkConfig c;
  c.position_period_s = 0;
  c.window = 2;
  MotorLink link(c);
  // Learn the grid: one velocity answered exactly at the 10.000 tick.
  ASSERT_EQ(link.set_velocity(Axis::tilt, 1.0), MotorRequest::queued);
  ASSERT_TRUE(link.poll(9.98));
  link.on_bytes("K\r\n", 10.0 + 3 * kByte, [](const MotorLinkReport&) {});
  // Three 10-byte velocities handed over at 10.1 on an idle line, window 2:
  //   T sent 10.1, arrives 10.1 + 10 bytes = 10.110417, runs 10.115 (grid), K back 10.118125;
  //   L sent right behind it (window has room), arrives 10.120833, runs 10.125, K 10.128125;
  //   R waits for T's K (10.118125) but the line is busy until 10.120833: sent then, arrives
  //   10.13125, runs 10.135.
  std::array<double, 3> ex{-1, -1, -1};
  link.predict_execution_s(10.1, {10, 10, 10}, ex);
  EXPECT_NEAR(ex[0], 10.115, 1e-9);
  EXPECT_NEAR(ex[1], 10.125, 1e-9);
  EXPECT_NEAR(ex[2], 10.135, 1e-9);
}

}  // namespace
}  // namespace gazed::drivers
