// The operator's commands through the real control socket (socket_rig.hpp: ControlServer, the
// daemon's handler and JSON adapter, the Engine, the simulated devices on the virtual clock),
// each checked where the head moves: at the simulated motor controller. The expectations come
// from the kinematics at the world's true pose (the aim the head should take), from the
// configuration's limits, and from the calibration file read back, not from the replies.
#include "socket_rig.hpp"

#include "gazed/config/calibration.hpp"
#include "gazed/drivers/motor_codec.hpp"
#include "gazed/kinematics/head.hpp"

#include <sys/resource.h>

#include <gmock/gmock.h>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace gazed::daemon {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

/// A (slew) commands the engine wrote to the motors from byte `from` on.
int slews_since(SocketRig& rig, std::size_t from) {
  int n = 0;
  drivers::MotorCommandDecoder d;
  for (char c : rig.loop().motor_tx().substr(from))
    if (auto l = d.push(c); l && l->command)
      n += l->command->kind == drivers::MotorCommand::Kind::slew;
  return n;
}

/// A number as the replies write it: "%.3f".
std::string f3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

/// A target beside the circle's that the head can aim at, but with a pan beyond its range
/// (found with the kinematics at the true pose).
kin::Vec3 out_of_pan_range(SocketRig& rig) {
  const kin::HeadModel head(rig.loop().options().world.geometry);
  const kin::Loc at = rig.loop().world().true_loc(rig.loop().now());
  for (double y = -170; y < 3000; y += 50)
    if (head.aim(at, kin::Vec3(2140, y, 805)).status == kin::AimStatus::pan_out_of_range)
      return kin::Vec3(2140, y + 100,
                       805);  // a little beyond the edge: no sample makes it reachable
  ADD_FAILURE() << "no target beside the circle's is out of pan range";
  return kCircleTarget;
}

json target_request(const kin::Vec3& p, bool dry_run = false) {
  return {{"cmd", "target"}, {"target_lab_mm", {p.x(), p.y(), p.z()}}, {"dry_run", dry_run}};
}

TEST(OperatorTarget, AReachableTargetSlewsTheHeadOntoItsAim) {
  Stabilizing s;
  const json r = s.rig.request(target_request(kFarTarget));
  EXPECT_TRUE(r["ok"]) << r.dump();
  EXPECT_TRUE(r["reachable"]);
  EXPECT_FALSE(r["dry_run"]);
  s.rig.run_until(14.0);
  EXPECT_EQ(s.rig.engine().phase(), engine::Phase::stabilizing);
  expect_near3(s.rig.motor_deg(), aim_now(s.rig, kFarTarget), kTrackDeg, "on the new target");
  EXPECT_GT(std::abs(s.rig.motor_deg()[1] - aim_now(s.rig, kCircleTarget)[1]), 10.0)
      << "the pans left the old target";
  EXPECT_EQ(s.rig.request({{"cmd", "status"}})["target_lab_mm"],
            json({kFarTarget.x(), kFarTarget.y(), kFarTarget.z()}));
}

TEST(OperatorTarget, AnUnreachableTargetIsRefusedAndTheHeadStaysOnItsTarget) {
  Stabilizing s;
  const json behind = s.rig.request(target_request(kin::Vec3(0, 0, 0)));
  EXPECT_FALSE(behind["ok"]);
  EXPECT_EQ(behind["error"], "target refused: target behind the head");
  EXPECT_TRUE(behind["angles_deg"].is_null());
  const json aside = s.rig.request(target_request(out_of_pan_range(s.rig)));
  EXPECT_FALSE(aside["ok"]);
  EXPECT_EQ(aside["reason"], "pan out of range");
  s.rig.run_until(13.0);
  EXPECT_EQ(s.rig.engine().phase(), engine::Phase::stabilizing);
  expect_near3(s.rig.motor_deg(), aim_now(s.rig, kCircleTarget), kTrackDeg,
               "still on the circle's");
}

TEST(OperatorTarget, ADryRunAnswersTheAnglesAndEachRangeAndMovesNothing) {
  Stabilizing s;
  const std::size_t mark = s.rig.loop().motor_tx().size();
  const json r = s.rig.request(target_request(kFarTarget, true));
  EXPECT_TRUE(r["ok"]);
  EXPECT_TRUE(r["reachable"]);
  EXPECT_TRUE(r["dry_run"]);
  // Judged at the last VAL sample's pose (the status shows VAL's numbers): the aim from it,
  // and near the aim at the true pose now (the sample is a frame and VAL's delay old).
  const json last = s.rig.request({{"cmd", "status"}})["last_sample"]["loc"];
  const std::array<double, 6> val = last.get<std::array<double, 6>>();
  const kin::AimResult at_sample = kin::HeadModel(s.rig.loop().options().world.geometry)
                                       .aim(kin::Loc::from_val(val), kFarTarget);
  const std::array<double, 3> want{kin::rad_to_deg(at_sample.angles.tilt),
                                   kin::rad_to_deg(at_sample.angles.pan_left),
                                   kin::rad_to_deg(at_sample.angles.pan_right)};
  const std::array<double, 3> got{r["angles_deg"]["tilt"].get<double>(),
                                  r["angles_deg"]["pan_left"].get<double>(),
                                  r["angles_deg"]["pan_right"].get<double>()};
  expect_near3(got, want, 1e-9, "the aim at the last sample");
  expect_near3(got, aim_now(s.rig, kFarTarget), 0.5, "the aim now");
  EXPECT_EQ(r["in_range"], json({{"tilt", true}, {"pan_left", true}, {"pan_right", true}}));
  // Out of range, judged only: ok, the angles, which of them is out.
  const json aside = s.rig.request(target_request(out_of_pan_range(s.rig), true));
  EXPECT_TRUE(aside["ok"]) << aside.dump();
  EXPECT_FALSE(aside["reachable"]);
  const double left = aside["angles_deg"]["pan_left"].get<double>();
  const double right = aside["angles_deg"]["pan_right"].get<double>();
  EXPECT_GT(std::max(std::abs(left), std::abs(right)), 60.0);
  EXPECT_EQ(aside["in_range"]["pan_left"], std::abs(left) <= 60.0);
  EXPECT_EQ(aside["in_range"]["pan_right"], std::abs(right) <= 60.0);
  EXPECT_EQ(aside["in_range"]["tilt"], std::abs(aside["angles_deg"]["tilt"].get<double>()) <= 40);
  s.rig.run_until(13.0);
  EXPECT_EQ(slews_since(s.rig, mark), 0) << "nothing slewed";
  expect_near3(s.rig.motor_deg(), aim_now(s.rig, kCircleTarget), kTrackDeg, "on the old target");
}

TEST(OperatorTarget, AMovingTargetIsFollowedAtItsVelocity) {
  Stabilizing s;
  const double t0 = s.rig.loop().now();
  json req = target_request(kFarTarget);
  req["velocity_lab_mm_s"] = {0, -20, 10};
  ASSERT_TRUE(s.rig.request(req)["ok"]);
  for (double t : {15.0, 20.0}) {
    s.rig.run_until(t);
    const kin::Vec3 there = kFarTarget + (t - t0) * kin::Vec3(0, -20, 10);
    expect_near3(s.rig.motor_deg(), aim_now(s.rig, there), kTrackDeg,
                 "on the moving target at " + std::to_string(t));
  }
  EXPECT_EQ(s.rig.request({{"cmd", "status"}})["target_velocity_lab_mm_s"], json({0, -20, 10}));
}

/// The largest change of a commanded velocity at the controller, from one event to the next,
/// over the run to t1.
double largest_step_until(SocketRig& rig, double t1) {
  const auto& c = rig.loop().world().controller();
  auto now = [&] {
    return std::array<double, 3>{c.commanded_dps(drivers::Axis::tilt),
                                 c.commanded_dps(drivers::Axis::left),
                                 c.commanded_dps(drivers::Axis::right)};
  };
  auto prev = now();
  double worst = 0;
  rig.loop().run_until(t1, [&](double) {
    const auto v = now();
    for (std::size_t i = 0; i < 3; ++i) worst = std::max(worst, std::abs(v[i] - prev[i]));
    prev = v;
  });
  return worst;
}

struct SwitchRun {
  double before = 0;  ///< the largest step over 10 s of differencing
  double across = 0;  ///< over the 3 s from the switch on
  double after = 0;   ///< over 10 s of predictive, from 30 s
  double steady() const { return std::max(before, after); }
};
/// Differencing (TR394 5) on the circle; at 20 s `gazectl mode predictive` through the socket.
SwitchRun switch_mode(double bumpless_tau_ms) {
  auto o = circle_loop();
  o.config.stabilization.mode = control::Method::differencing;
  o.config.stabilization.bumpless_tau_ms = bumpless_tau_ms;
  Stabilizing s(o);
  SwitchRun r;
  r.before = largest_step_until(s.rig, 20.0);
  const json reply = s.rig.request({{"cmd", "mode"}, {"mode", "predictive"}});
  EXPECT_EQ(reply, json({{"ok", true}, {"message", "mode predictive"}}));
  r.across = largest_step_until(s.rig, 23.0);
  EXPECT_EQ(s.rig.request({{"cmd", "status"}})["mode"], "predictive");
  s.rig.run_until(30.0);
  r.after = largest_step_until(s.rig, 40.0);
  return r;
}

TEST(OperatorMode, ASwitchIsBumplessAtTheControllerAsAReloadIs) {
  const SwitchRun with = switch_mode(1000), without = switch_mode(0);
  ::testing::Test::RecordProperty("steady_dps", std::to_string(with.steady()));
  ::testing::Test::RecordProperty("across_dps", std::to_string(with.across));
  ::testing::Test::RecordProperty("across_without_transfer_dps", std::to_string(without.across));
  // Without the transfer the first command jumps by the methods' difference; with it the steps
  // across the switch stay of either method's own size (E2E.AModeSwitchByReload...'s factor
  // 2.5: the predictive method's angle feedback takes up what differencing let drift).
  EXPECT_GT(without.across, 10 * without.steady()) << "the test needs a switch that would bump";
  EXPECT_LE(with.across, 2.5 * with.steady())
      << "across " << with.across << ", before " << with.before << ", after " << with.after;
}

TEST(OperatorHold, HoldStopsTheHeadAndResumeReaimsIt) {
  Stabilizing s;
  const json hold = s.rig.request({{"cmd", "hold"}});
  EXPECT_EQ(hold, json({{"ok", true}, {"message", "holding: motors stopped"}}));
  s.rig.run_until(10.5);  // S executed, the motors' lag run out
  const auto stopped = s.rig.motor_deg();
  const auto aim_then = aim_now(s.rig, kCircleTarget);
  s.rig.run_until(12.0);
  expect_near3(s.rig.motor_deg(), stopped, 1e-3, "still while holding");
  EXPECT_GT(std::abs(aim_now(s.rig, kCircleTarget)[1] - aim_then[1]), 0.5)
      << "the arm moved on meanwhile (else holding would not show)";
  for (auto a : drivers::kAxes) EXPECT_EQ(s.rig.loop().world().controller().commanded_dps(a), 0.0);
  EXPECT_EQ(s.rig.request({{"cmd", "status"}})["state"], "holding");
  EXPECT_EQ(s.rig.request({{"cmd", "resume"}}),
            json({{"ok", true}, {"message", "re-aiming at the target"}}));
  s.rig.run_until(15.0);
  EXPECT_EQ(s.rig.engine().phase(), engine::Phase::stabilizing);
  expect_near3(s.rig.motor_deg(), aim_now(s.rig, kCircleTarget), kTrackDeg, "back on target");
  EXPECT_EQ(s.rig.request({{"cmd", "resume"}})["error"], "resume: not holding (state stabilizing)");
}

TEST(OperatorHold, HoldDuringASlewHoldsInsteadOfTakingTheStoppedSlewAsDone) {
  Stabilizing s;
  ASSERT_TRUE(s.rig.request(target_request(kFarTarget))["ok"]);
  s.rig.run_until(10.3);
  ASSERT_EQ(s.rig.engine().phase(), engine::Phase::aiming);
  EXPECT_TRUE(s.rig.request({{"cmd", "hold"}})["ok"]);
  s.rig.run_until(10.6);
  const auto stopped = s.rig.motor_deg();
  s.rig.run_until(13.0);  // past the slew's deadline
  EXPECT_EQ(s.rig.engine().phase(), engine::Phase::holding);
  expect_near3(s.rig.motor_deg(), stopped, 1e-3, "still, part way");
  EXPECT_TRUE(s.rig.request({{"cmd", "resume"}})["ok"]);
  s.rig.run_until(17.0);
  expect_near3(s.rig.motor_deg(), aim_now(s.rig, kFarTarget), kTrackDeg, "on the new target");
}

TEST(OperatorJog, TheReplySaysWhereTheAxisStopsAndTheControllerStopsThere) {
  Stabilizing s;
  const json first = s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", 2.0}});
  ASSERT_TRUE(first["ok"]) << first.dump();
  const double to = first["slews"][0]["to_deg"].get<double>();
  EXPECT_FALSE(first["slews"][0]["clamped"]);
  EXPECT_EQ(first["message"], "tilt slewing to " + f3(to) + " deg, holding");
  // Two more at once go on from where it is going: +2 and -0.5 deg.
  s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", 2.0}});
  const json third = s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", -0.5}});
  EXPECT_NEAR(third["slews"][0]["to_deg"].get<double>(), to + 1.5, 1e-9);
  s.rig.run_until(10.5);
  const auto pans = s.rig.motor_deg();
  s.rig.run_until(12.0);
  EXPECT_NEAR(s.rig.motor_deg()[0], to + 1.5, kSlewDeg);
  EXPECT_NEAR(s.rig.motor_deg()[1], pans[1], 1e-3) << "the other axes stay stopped";
  EXPECT_NEAR(s.rig.motor_deg()[2], pans[2], 1e-3);
  EXPECT_EQ(s.rig.engine().phase(), engine::Phase::holding);
  // Far beyond the limit (motors.limits.tilt_deg [-40, 40]): the reply says the limit.
  const json far = s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", 1e9}});
  EXPECT_TRUE(far["slews"][0]["clamped"]);
  EXPECT_EQ(far["slews"][0]["to_deg"], 40.0);
  EXPECT_EQ(far["message"], "tilt slewing to 40.000 deg (the axis limit: " + f3(to + 1.5 + 1e9) +
                                " deg asked is beyond it), holding");
  s.rig.run_until(15.0);
  EXPECT_NEAR(s.rig.motor_deg()[0], 40.0, kSlewDeg);
  const json to_angle = s.rig.request({{"cmd", "jog"}, {"axis", "left"}, {"to_deg", -75.5}});
  EXPECT_EQ(to_angle["slews"][0]["to_deg"], -60.0) << "motors.limits.pan_deg [-60, 60]";
  s.rig.run_until(20.0);
  EXPECT_NEAR(s.rig.motor_deg()[1], -60.0, kSlewDeg);
}

}  // namespace
}  // namespace gazed::daemon
