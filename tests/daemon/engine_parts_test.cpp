// The engine's parts on their own (docs/architecture.md): VAL ingest's stamping, the config
// binding's reload plan, the motor line's timing, the commands' refusals. Expectations from
// the line rates and PROTOCOLS.md's frames, worked by hand.
#include "gazed/config/config.hpp"
#include "gazed/engine/config_binding.hpp"
#include "gazed/engine/engine.hpp"
#include "gazed/engine/motor_timing.hpp"
#include "gazed/engine/val_ingest.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace gazed::engine {
namespace {

/// One byte at 9600 baud 8N1 (10 bits): the defaults of both lines.
constexpr double kByteS = 10.0 / 9600.0;
/// TR394's experiment pose as VAL prints it: 37 bytes with CR LF.
const std::string kFrame = "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n";

TEST(ValIngest, AFrameIsStampedAtItsLfAndDatedByItsLength) {
  ASSERT_EQ(kFrame.size(), 37u);
  ValIngest in(config::defaults());
  EXPECT_TRUE(in.on_bytes(0.0, "\n").empty()) << "joined mid-stream: up to the first LF dropped";
  const auto& one = in.on_bytes(1.0, kFrame);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].t_s, 1.0) << "the read ends with the LF";
  EXPECT_DOUBLE_EQ(one[0].age_s, 37 * kByteS);
  ASSERT_TRUE(one[0].loc.has_value());
  EXPECT_DOUBLE_EQ(one[0].loc->x, 1300.0);
  EXPECT_DOUBLE_EQ(one[0].loc->a, kin::deg_to_rad(-90.0));
  // Four decimals make a longer frame, so an older pose.
  const std::string longer = "C 1300.0000 -98.0000 780.0 -6.4 -90.0 0.0\r\n";
  const auto& two = in.on_bytes(2.0, longer);
  ASSERT_EQ(two.size(), 1u);
  EXPECT_DOUBLE_EQ(two[0].age_s, static_cast<double>(longer.size()) * kByteS);
}

TEST(ValIngest, TwoFramesInOneReadAreStampedByTheBytesBehindEachLf) {
  ValIngest in(config::defaults());
  in.on_bytes(0.0, "\n");
  const auto& frames = in.on_bytes(1.0, kFrame + kFrame + "C 13");
  ASSERT_EQ(frames.size(), 2u);
  // The first LF has the second frame and 4 more bytes behind it; the second, 4 bytes.
  EXPECT_DOUBLE_EQ(frames[0].t_s, 1.0 - (37 + 4) * kByteS);
  EXPECT_DOUBLE_EQ(frames[1].t_s, 1.0 - 4 * kByteS);
  // Never earlier than the last accepted sample.
  const double floor = 1.0 - 10 * kByteS;
  const auto& floored = in.on_bytes(1.0, "00.0 -98.0 780.0 -6.4 -90.0 0.0\r\n" + kFrame, floor);
  ASSERT_EQ(floored.size(), 2u);
  EXPECT_EQ(floored[0].t_s, floor) << "37 bytes behind it: 38.5 ms before the read, floored";
  EXPECT_EQ(floored[1].t_s, 1.0);
}

TEST(ValIngest, ProbocomIsPolledAndItsRepliesStampedMidRoundTrip) {
  config::Config c = config::defaults();
  c.val.protocol = config::Protocol::probocom;
  ValIngest in(c);
  ASSERT_TRUE(in.polled());
  std::string out;
  in.poll(1.0, out);
  EXPECT_EQ(out, "L\r") << "the first request at once";
  const auto& frames = in.on_bytes(1.02, "L 1300 -98 780 -6 -90 0\r\n");
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_DOUBLE_EQ(frames[0].t_s, 1.01);
  EXPECT_EQ(frames[0].age_s, 0.0);
  EXPECT_EQ(in.counters().probocom->operator[](drivers::ProbocomEvent::request_sent), 1u);
  EXPECT_FALSE(in.counters().skipped_bytes.has_value());
}

TEST(ConfigBinding, AReloadPlanRetunesWhatEachChangedFieldDeclares) {
  const config::Config running = config::defaults();
  config::Config next = running;
  next.stabilization.pid.pan.kp = 1.6;
  next.motors.readback_hz = 1;
  ReloadPlan p = plan_reload(running, next);
  EXPECT_EQ(p.changed,
            (std::vector<std::string>{"motors.readback_hz", "stabilization.pid.pan.kp"}));
  EXPECT_FALSE(p.not_reloadable);
  EXPECT_TRUE(p.stabilizer);
  EXPECT_TRUE(p.motor_links);
  EXPECT_FALSE(p.target);
  EXPECT_FALSE(p.poller);
  next = running;
  next.stabilization.target_lab_mm = {2000, -100, 800};
  next.val.poll_hz = 10;
  p = plan_reload(running, next);
  EXPECT_TRUE(p.target);
  EXPECT_TRUE(p.poller);
  EXPECT_FALSE(p.motor_links);
  next.head.profile = "tr259";
  p = plan_reload(running, next);
  ASSERT_TRUE(p.not_reloadable.has_value());
  EXPECT_EQ(*p.not_reloadable, "head.profile");
  EXPECT_TRUE(plan_reload(running, running).changed.empty());
}

TEST(ConfigBinding, ARetuneAPartRefusesIsNamedBeforeAnythingChanges) {
  const config::Config running = config::defaults();
  config::Config next = running;
  next.val.poll_hz = 0;  // past the loader's range: only a part's own check stops it here
  const ReloadPlan p = plan_reload(running, next);
  ASSERT_TRUE(p.poller);
  EXPECT_FALSE(check_retune(p, next, false).has_value()) << "robotalk has no poller";
  const auto bad = check_retune(p, next, true);
  ASSERT_TRUE(bad.has_value());
  EXPECT_NE(bad->find("rate_hz"), std::string::npos) << *bad;
}

TEST(MotorTiming, EachAxissNextCommandRunsBehindTheOthersTheWindowAndTheLine) {
  const config::Config c = config::defaults();  // motors.in_flight 2, 9600 baud 8N1
  drivers::MotorLinks links(drivers::MotorTopology::shared_line, motor_link_config(c));
  // An idle line, no answer yet (so no tick grid): "VT 0.000\r" (9 bytes) runs when its last
  // byte arrives; "VL -5.730\r" (10) follows it on the line and runs on arrival, 19 bytes in
  // (more than a tick after T); "VR 12.500\r" (10) waits for a window slot, freed by T's K
  // (9 + 3 bytes), and for the line (free at 19 bytes): it arrives and runs at 29 bytes.
  const control::MotorLineTiming t = motor_line_timing(links, 1.0, {0.0, -5.73, 12.5});
  EXPECT_NEAR(t.execution_s[0], 1.0 + 9 * kByteS, 1e-12);
  EXPECT_NEAR(t.execution_s[1], 1.0 + 19 * kByteS, 1e-12);
  EXPECT_NEAR(t.execution_s[2], 1.0 + 29 * kByteS, 1e-12);
}

TEST(EngineCommands, JogAndZeroWaitForTheAxisAnglesAndBadValuesAreRefused) {
  Engine e(EngineSetup{config::defaults(), kin::HeadGeometry{}, {}}, 0.0);
  e.on_line_up(kValPort, 0.0);
  e.on_line_up(1, 0.0);
  const Reply jog = e.command(Jog{kin::Axis::left, 0.5}, 0.1);
  EXPECT_FALSE(jog.ok);
  EXPECT_EQ(jog.error, "jog: the axis angle is not known yet");
  EXPECT_EQ(e.command(Jog{kin::Axis::left, NAN}, 0.1).error, kBadJogDeg);
  EXPECT_EQ(e.command(Zero{}, 0.1).error,
            "zero: only while holding (hold, jog or parallel first); the state is starting");
  SetTarget t;
  t.lab_mm = kin::Vec3(INFINITY, 0, 0);
  EXPECT_EQ(e.command(t, 0.1).error, kBadTargetPosition);
  t.lab_mm = kin::Vec3(2140, -170, 805);
  EXPECT_EQ(e.command(t, 0.1).error, "target: no VAL sample yet, so reachability cannot be judged");
  EXPECT_TRUE(e.take_writes().size() >= 1u) << "the fresh motor line's S";
}

TEST(EngineCommands, JogNamesAreTheSocketsAxisWords) {
  for (kin::Axis a : kin::kAxes) EXPECT_EQ(jog_axis_from_name(jog_axis_name(a)), a);
  EXPECT_STREQ(jog_axis_name(kin::Axis::left), "left");
  EXPECT_FALSE(jog_axis_from_name("pan_left").has_value());
}

}  // namespace
}  // namespace gazed::engine
