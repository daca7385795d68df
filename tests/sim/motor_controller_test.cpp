// The motor controller model against shared/PROTOCOLS.md "Motor controller".
#include "gazed/sim/motor_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::sim {
namespace {

using drivers::Axis;
using drivers::MotorCommand;
using drivers::MotorReply;
using Kind = MotorCommand::Kind;

MotorCommand velocity(Axis a, double dps) { return {Kind::velocity, a, dps}; }

MotorControllerConfig no_lag() {
  MotorControllerConfig c;
  c.lag_s = 0.0;
  return c;
}

TEST(MotorController, ExecutesOneCommandEvery5msAndRepliesAsItExecutes) {
  MotorController m(MotorControllerConfig{}, {0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(velocity(Axis::tilt, 1.0), 0.0012, r);
  m.receive(velocity(Axis::left, 2.0), 0.0013, r);
  m.receive(MotorCommand{Kind::position, Axis::right, 0}, 0.0014, r);
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(m.next_event_s(), 0.005);  // ticks at k * 5 ms (phase 0)
  m.advance(0.02, r);
  ASSERT_EQ(r.size(), 3U);
  EXPECT_DOUBLE_EQ(r[0].t_s, 0.005);
  EXPECT_DOUBLE_EQ(r[1].t_s, 0.010);
  EXPECT_DOUBLE_EQ(r[2].t_s, 0.015);
  EXPECT_EQ(r[0].reply.kind, MotorReply::Kind::ack);
  EXPECT_EQ(r[2].reply.kind, MotorReply::Kind::position);
  EXPECT_TRUE(std::isinf(m.next_event_s()));
}

TEST(MotorController, NeverTwoCommandsInOnePeriod) {
  MotorControllerConfig c;
  c.phase_s = 0.001;
  MotorController m(c, {0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(velocity(Axis::tilt, 1.0), 0.0005, r);
  m.advance(0.001, r);  // executed at the tick 0.001
  ASSERT_EQ(r.size(), 1U);
  m.receive(velocity(Axis::tilt, 2.0), 0.001, r);  // arrives at that same tick
  EXPECT_DOUBLE_EQ(m.next_event_s(), 0.006);
}

TEST(MotorController, TheNinthQueuedCommandFaultsAndOnlySClearsIt) {
  MotorController m(MotorControllerConfig{}, {0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(velocity(Axis::left, 10.0), 0.0001, r);
  m.advance(0.05, r);  // moving at 10 °/s
  ASSERT_EQ(r.size(), 1U);
  r.clear();
  for (int i = 0; i < 8; ++i) m.receive(velocity(Axis::tilt, 1.0 + i), 0.0501, r);
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(m.queued(), 8);
  EXPECT_FALSE(m.fault());
  m.receive(velocity(Axis::right, 5.0), 0.0502, r);  // the ninth
  ASSERT_EQ(r.size(), 1U);
  EXPECT_EQ(r[0].reply.kind, MotorReply::Kind::error_fault);
  EXPECT_DOUBLE_EQ(r[0].t_s, 0.0502);
  EXPECT_TRUE(m.fault());
  EXPECT_EQ(m.counters().overflows, 1U);
  // Every axis stops (commanded 0) and stays stopped: the queued commands are answered E3.
  EXPECT_EQ(m.commanded_dps(Axis::left), 0.0);
  r.clear();
  m.advance(0.2, r);
  ASSERT_EQ(r.size(), 8U);
  for (const TimedReply& t : r) EXPECT_EQ(t.reply.kind, MotorReply::Kind::error_fault);
  EXPECT_EQ(m.commanded_dps(Axis::tilt), 0.0);
  // Through the 20 ms lag: up from 0 towards 10 °/s from 5 ms to the overflow, then down to 0.
  const double at_fault = 10.0 * (1.0 - std::exp(-(0.0502 - 0.005) / 0.020));
  EXPECT_NEAR(m.velocity_dps(Axis::left), at_fault * std::exp(-(0.2 - 0.0502) / 0.020), 1e-12);
  // A query is answered (it reports the FAULT), anything else but S gets E3.
  r.clear();
  m.receive(MotorCommand{Kind::query, Axis::tilt, 0}, 0.2001, r);
  m.receive(velocity(Axis::tilt, 3.0), 0.2002, r);
  m.receive(MotorCommand{Kind::stop, Axis::tilt, 0}, 0.2003, r);
  m.receive(velocity(Axis::tilt, 3.0), 0.2004, r);
  m.advance(0.3, r);
  ASSERT_EQ(r.size(), 4U);
  EXPECT_EQ(r[0].reply.kind, MotorReply::Kind::state);
  EXPECT_TRUE(r[0].reply.fault);
  EXPECT_EQ(r[1].reply.kind, MotorReply::Kind::error_fault);
  EXPECT_EQ(r[2].reply.kind, MotorReply::Kind::ack);  // S clears the fault
  EXPECT_EQ(r[3].reply.kind, MotorReply::Kind::ack);  // and velocities work again
  EXPECT_FALSE(m.fault());
  EXPECT_EQ(m.commanded_dps(Axis::tilt), 3.0);
}

TEST(MotorController, OutOfRangeGetsE2AndChangesNothing) {
  MotorController m(no_lag(), {0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(velocity(Axis::left, 5.0), 0.0, r);
  m.receive(velocity(Axis::left, 90.001), 0.0, r);
  m.receive(velocity(Axis::left, -91.0), 0.0, r);
  m.receive(MotorCommand{Kind::slew, Axis::tilt, 40.5}, 0.0, r);
  m.receive(velocity(Axis::right, 90.0), 0.0, r);  // exactly the bound is allowed
  m.advance(0.03, r);
  ASSERT_EQ(r.size(), 5U);
  EXPECT_EQ(r[1].reply.kind, MotorReply::Kind::error_range);
  EXPECT_EQ(r[2].reply.kind, MotorReply::Kind::error_range);
  EXPECT_EQ(r[3].reply.kind, MotorReply::Kind::error_range);
  EXPECT_EQ(r[4].reply.kind, MotorReply::Kind::ack);
  EXPECT_EQ(m.commanded_dps(Axis::left), 5.0);
  EXPECT_EQ(m.angle_deg(Axis::tilt), 0.0);
  EXPECT_EQ(m.counters().range_errors, 3U);
}

TEST(MotorController, VelocityFollowsAFirstOrderLag) {
  MotorControllerConfig c;
  c.lag_s = 0.020;
  MotorController m(c, {0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(velocity(Axis::tilt, 10.0), 0.0, r);
  m.advance(0.0, r);  // executed at t = 0
  m.advance(0.020, r);
  // One time constant after the step: 1 - 1/e of the velocity, and the angle
  // 10 (s - tau (1 - e^(-s/tau))) worked out by hand at s = tau: 10 * 0.020 / e.
  EXPECT_NEAR(m.velocity_dps(Axis::tilt), 10.0 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(m.angle_deg(Axis::tilt), 10.0 * 0.020 * std::exp(-1.0), 1e-12);
}

TEST(MotorController, AnAxisStopsAndHoldsAtItsLimit) {
  MotorController m(MotorControllerConfig{}, {39.0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(velocity(Axis::tilt, 20.0), 0.0, r);
  m.advance(1.0, r);
  EXPECT_EQ(m.angle_deg(Axis::tilt), 40.0);
  EXPECT_EQ(m.velocity_dps(Axis::tilt), 0.0);
  EXPECT_TRUE(m.at_limit(Axis::tilt));
  EXPECT_EQ(m.counters().limit_stops, 1U);
  m.receive(velocity(Axis::tilt, 20.0), 1.0, r);  // still into the limit: stays
  m.advance(1.5, r);
  EXPECT_EQ(m.angle_deg(Axis::tilt), 40.0);
  m.receive(velocity(Axis::tilt, -10.0), 1.5, r);  // away from it: moves
  m.advance(2.0, r);
  EXPECT_LT(m.angle_deg(Axis::tilt), 40.0);
}

TEST(MotorController, SlewsAt30DegreesPerSecondThenHolds) {
  MotorController m(no_lag(), {0, 0, 0});
  std::vector<TimedReply> r;
  m.receive(MotorCommand{Kind::slew, Axis::left, 10.0}, 0.0, r);
  m.advance(0.0, r);
  m.advance(0.2, r);
  EXPECT_NEAR(m.angle_deg(Axis::left), 6.0, 1e-9);  // 30 °/s for 0.2 s
  m.advance(1.0, r);
  EXPECT_EQ(m.angle_deg(Axis::left), 10.0);
  EXPECT_EQ(m.velocity_dps(Axis::left), 0.0);
}

TEST(MotorController, ReportsAnglesToAThousandthOfADegree) {
  MotorController m(no_lag(), {0, 12.34567, 0});
  std::vector<TimedReply> r;
  m.receive(MotorCommand{Kind::position, Axis::left, 0}, 0.0, r);
  m.receive(MotorCommand{Kind::query, Axis::tilt, 0}, 0.0, r);
  m.receive(MotorCommand{Kind::query, Axis::tilt, 0}, 0.0, r);
  m.advance(0.1, r);
  ASSERT_EQ(r.size(), 3U);
  EXPECT_EQ(r[0].reply.axis, Axis::left);
  EXPECT_EQ(r[0].reply.value, 12.346);
  EXPECT_EQ(r[1].reply.kind, MotorReply::Kind::state);
  EXPECT_FALSE(r[1].reply.fault);
  EXPECT_EQ(r[1].reply.free_slots, 7);  // one more Q still queued behind it
  EXPECT_EQ(r[2].reply.free_slots, 8);
}

TEST(MotorController, StopSetsEveryAxisToZero) {
  MotorController m(no_lag(), {0, 0, 0});
  std::vector<TimedReply> r;
  for (Axis a : drivers::kAxes) m.receive(velocity(a, 5.0), 0.0, r);
  m.receive(MotorCommand{Kind::stop, Axis::tilt, 0}, 0.0, r);
  m.advance(0.1, r);
  for (Axis a : drivers::kAxes) EXPECT_EQ(m.commanded_dps(a), 0.0);
}

}  // namespace
}  // namespace gazed::sim
