// The control socket's JSON adapter (daemon/control_json.hpp): requests to typed commands
// with the refusals gazectl shows, and the engine's typed replies and status back to the keys
// docs/daemon.md "Control socket" lists (gazectl, tests/e2e and bench_latency read them).
#include "gazed/daemon/control_json.hpp"

#include "gazed/config/config.hpp"
#include "gazed/engine/engine.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace gazed::daemon {
namespace {

using nlohmann::json;

std::string refusal_of(const json& request) {
  const ParsedRequest p = parse_request(request);
  EXPECT_FALSE(p.request.has_value()) << request.dump();
  return p.error;
}

engine::Command command_of(const json& request) {
  const ParsedRequest p = parse_request(request);
  EXPECT_TRUE(p.request.has_value()) << request.dump() << ": " << p.error;
  if (!p.request || !std::holds_alternative<engine::Command>(*p.request)) return engine::Zero{};
  return std::get<engine::Command>(*p.request);
}

std::set<std::string> keys(const json& object) {
  std::set<std::string> out;
  for (const auto& [k, v] : object.items()) out.insert(k);
  return out;
}

TEST(ControlJson, ABadRequestIsRefusedNamingWhatWasWrong) {
  EXPECT_EQ(refusal_of({{"cmd", "mode"}, {"mode", "fast"}}),
            "mode: expected predictive, differencing or jacobian");
  EXPECT_EQ(refusal_of({{"cmd", "mode"}, {"mode", 3}}),
            "mode: expected predictive, differencing or jacobian");
  EXPECT_EQ(refusal_of({{"cmd", "target"}, {"target_lab_mm", {1, 2}}}),
            "target: target_lab_mm must be three finite numbers (mm)");
  EXPECT_EQ(refusal_of({{"cmd", "target"}, {"target_lab_mm", {1, 2, "3"}}}),
            "target: target_lab_mm must be three finite numbers (mm)");
  EXPECT_EQ(
      refusal_of(
          {{"cmd", "target"}, {"target_lab_mm", {2140, -170, 805}}, {"velocity_lab_mm_s", {0, 0}}}),
      "target: velocity_lab_mm_s must be three finite numbers (mm/s)");
  EXPECT_EQ(refusal_of({{"cmd", "target"}, {"target_lab_mm", {1, 2, 3}}, {"dry_run", "yes"}}),
            "target: dry_run must be true or false");
  EXPECT_EQ(refusal_of({{"cmd", "jog"}, {"axis", "pan"}, {"deg", 1}}),
            "jog: axis must be tilt, left or right");
  EXPECT_EQ(refusal_of({{"cmd", "jog"}, {"axis", "left"}}),
            "jog: give deg (a move) or to_deg (an angle), one of them");
  EXPECT_EQ(refusal_of({{"cmd", "jog"}, {"axis", "left"}, {"deg", 1}, {"to_deg", 2}}),
            "jog: give deg (a move) or to_deg (an angle), one of them");
  EXPECT_EQ(refusal_of({{"cmd", "jog"}, {"axis", "left"}, {"to_deg", nullptr}}),
            "jog: to_deg must be a finite number");
  EXPECT_EQ(refusal_of({{"cmd", "jog"}, {"axis", "left"}, {"deg", "1"}}),
            "jog: deg must be a finite number");
  EXPECT_EQ(refusal_of({{"cmd", "fly"}}),
            "unknown command \"fly\" (status, watch, target, mode, hold, resume, reload, jog, "
            "parallel, zero, observe)");
  EXPECT_EQ(refusal(refusal_of({{"cmd", "fly"}})),
            json({{"ok", false},
                  {"error",
                   "unknown command \"fly\" (status, watch, target, mode, hold, resume, "
                   "reload, jog, parallel, zero, observe)"}}));
}

TEST(ControlJson, RequestsBecomeTheirTypedCommands) {
  const auto target =
      command_of({{"cmd", "target"}, {"target_lab_mm", {2140, -170, 805.5}}, {"dry_run", true}});
  ASSERT_TRUE(std::holds_alternative<engine::SetTarget>(target));
  const auto& t = std::get<engine::SetTarget>(target);
  EXPECT_EQ(t.lab_mm, kin::Vec3(2140, -170, 805.5));
  EXPECT_EQ(t.velocity_lab_mm_s, kin::Vec3::Zero()) << "no velocity: a fixed target";
  EXPECT_TRUE(t.dry_run);
  const auto jog = command_of({{"cmd", "jog"}, {"axis", "right"}, {"deg", -0.25}});
  ASSERT_TRUE(std::holds_alternative<engine::Jog>(jog));
  EXPECT_EQ(std::get<engine::Jog>(jog).axis, kin::Axis::right);
  EXPECT_EQ(std::get<engine::Jog>(jog).deg, -0.25);
  EXPECT_FALSE(std::get<engine::Jog>(jog).absolute);
  const auto jog_to = command_of({{"cmd", "jog"}, {"axis", "tilt"}, {"to_deg", 3.5}});
  ASSERT_TRUE(std::holds_alternative<engine::Jog>(jog_to));
  EXPECT_EQ(std::get<engine::Jog>(jog_to).deg, 3.5);
  EXPECT_TRUE(std::get<engine::Jog>(jog_to).absolute);
  EXPECT_TRUE(std::holds_alternative<engine::Parallel>(command_of({{"cmd", "parallel"}})));
  const auto mode = command_of({{"cmd", "mode"}, {"mode", "jacobian"}});
  ASSERT_TRUE(std::holds_alternative<engine::SetMode>(mode));
  EXPECT_EQ(std::get<engine::SetMode>(mode).method, control::Method::jacobian);
  EXPECT_TRUE(std::holds_alternative<engine::StatusQuery>(command_of({{"cmd", "status"}})));
  EXPECT_TRUE(std::holds_alternative<engine::Hold>(command_of({{"cmd", "hold"}})));
  EXPECT_TRUE(std::holds_alternative<engine::Resume>(command_of({{"cmd", "resume"}})));
  EXPECT_TRUE(std::holds_alternative<engine::Zero>(command_of({{"cmd", "zero"}})));
  const ParsedRequest reload = parse_request({{"cmd", "reload"}});
  ASSERT_TRUE(reload.request.has_value());
  EXPECT_TRUE(std::holds_alternative<ReloadRequest>(*reload.request));
}

TEST(ControlJson, ObservationsBecomeObserveAndMalformedOnesAreRefused) {
  const auto lab =
      command_of({{"cmd", "observe"}, {"t_us", 1500000}, {"lab_mm", {2140, -170, 805}}});
  ASSERT_TRUE(std::holds_alternative<engine::Observe>(lab));
  const auto& o = std::get<engine::Observe>(lab);
  EXPECT_EQ(o.t_us, 1500000.0);
  ASSERT_TRUE(o.lab_mm);
  EXPECT_EQ(*o.lab_mm, kin::Vec3(2140, -170, 805));
  EXPECT_FALSE(o.pixels);
  const auto px = command_of(
      {{"cmd", "observe"}, {"t_us", 7}, {"pixel_left", {250.5, 240}}, {"pixel_right", {261, 240}}});
  ASSERT_TRUE(std::holds_alternative<engine::Observe>(px));
  const auto& p = std::get<engine::Observe>(px);
  ASSERT_TRUE(p.pixels);
  EXPECT_EQ((*p.pixels)[0], kin::Vec2(250.5, 240));
  EXPECT_EQ((*p.pixels)[1], kin::Vec2(261, 240));
  // null (what a tracker's NaN becomes) reaches the engine, which counts it non_finite.
  const auto null = command_of({{"cmd", "observe"}, {"t_us", 7}, {"lab_mm", {1, nullptr, 3}}});
  ASSERT_TRUE(std::holds_alternative<engine::Observe>(null));
  EXPECT_TRUE(std::isnan((*std::get<engine::Observe>(null).lab_mm)[1]));
  const std::string bad(engine::kBadObservation);
  EXPECT_EQ(refusal_of({{"cmd", "observe"}, {"lab_mm", {1, 2, 3}}}), bad);  // no t_us
  EXPECT_EQ(refusal_of({{"cmd", "observe"}, {"t_us", "1"}, {"lab_mm", {1, 2, 3}}}), bad);
  EXPECT_EQ(refusal_of({{"cmd", "observe"}, {"t_us", 1}}), bad);
  EXPECT_EQ(refusal_of({{"cmd", "observe"}, {"t_us", 1}, {"lab_mm", {1, 2}}}), bad);
  EXPECT_EQ(refusal_of({{"cmd", "observe"}, {"t_us", 1}, {"pixel_left", {1, 2}}}), bad);
  EXPECT_EQ(refusal_of({{"cmd", "observe"},
                        {"t_us", 1},
                        {"lab_mm", {1, 2, 3}},
                        {"pixel_left", {1, 2}},
                        {"pixel_right", {1, 2}}}),
            bad);
}

/// An engine with both lines up that has taken `frames` C frames of the pose of TR394's
/// experiment, 38 ms apart.
struct Fed {
  engine::Engine e{engine::EngineSetup{config::defaults(), kin::HeadGeometry{}, {}}, 0.0};
  explicit Fed(int frames) {
    e.on_line_up(engine::kValPort, 0.0);
    e.on_line_up(1, 0.0);
    e.on_val_bytes(0.0, "\n");
    for (int i = 1; i <= frames; ++i)
      e.on_val_bytes(0.038 * i, "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  }
};

TEST(ControlJson, AnObservationIsJudgedAndTheStatusShowsTheStream) {
  Fed fed(5);
  const double now = 0.2;
  EXPECT_FALSE(to_json(fed.e.status(now)).contains("tracker")) << "no stream: no tracker key";
  const json ok = to_json(
      fed.e.command(engine::Observe{0.19e6, kin::Vec3(2140, -170, 805), std::nullopt}, now));
  EXPECT_EQ(ok["ok"], true);
  EXPECT_EQ(ok["verdict"], "accepted");
  EXPECT_EQ(ok["point_lab_mm"], json({2140.0, -170.0, 805.0}));
  const json future =
      to_json(fed.e.command(engine::Observe{0.5e6, kin::Vec3(2140, -170, 805), std::nullopt}, now));
  EXPECT_EQ(future["ok"], false);
  EXPECT_EQ(future["verdict"], "from_future");
  EXPECT_EQ(future["error"], "observe refused: from_future");
  const json t = to_json(fed.e.status(now))["tracker"];
  EXPECT_EQ(t["tracking"], true);
  EXPECT_EQ(t["target_stale"], false);
  EXPECT_EQ(t["observations"]["accepted"], 1);
  EXPECT_EQ(t["observations"]["from_future"], 1);
  EXPECT_EQ(to_json(fed.e.status(now + 1.0))["tracker"]["target_stale"], true);
}

TEST(ControlJson, TheStatusCarriesTheKeysAndValueKindsOfTheSocket) {
  Fed fed(5);
  const engine::Status st = fed.e.status(0.2);
  const json s = to_json(st);
  // docs/daemon.md "Control socket"; the shell adds config, lines, uptime_s and compute_us.
  EXPECT_EQ(keys(s),
            (std::set<std::string>{"state", "state_reason", "mode", "target_lab_mm",
                                   "target_velocity_lab_mm_s", "last_sample", "head_deg",
                                   "aim_error_deg", "commanded_dps", "calibration_offsets_deg",
                                   "stabilizer_status", "counters", "motor_faults", "aims",
                                   "last_error", "latency_us", "motor_wait_us", "timing"}));
  EXPECT_EQ(s["state"], "starting");
  // Issue 16: nothing identified yet: each axis at the prior, the configured values, not
  // confident, no lag behind the aim determined.
  const config::Config defaults = config::defaults();
  EXPECT_EQ(keys(s["timing"]), (std::set<std::string>{"mode", "tilt", "pan_left", "pan_right"}));
  EXPECT_EQ(s["timing"]["mode"], "learned");
  for (const char* axis : {"tilt", "pan_left", "pan_right"}) {
    const json& t = s["timing"][axis];
    EXPECT_EQ(keys(t),
              (std::set<std::string>{"dead_time_ms", "lag_ms", "sigma_dead_time_ms", "sigma_lag_ms",
                                     "sigma_delay_ms", "confident", "updates", "outliers",
                                     "dead_time_used_ms", "lag_used_ms", "lag_behind_aim_ms"}));
    EXPECT_DOUBLE_EQ(t["dead_time_ms"].get<double>(), defaults.motors.dead_time_ms);
    EXPECT_DOUBLE_EQ(t["lag_ms"].get<double>(), defaults.motors.delay_ms);
    EXPECT_DOUBLE_EQ(t["lag_used_ms"].get<double>(), defaults.motors.delay_ms);
    EXPECT_FALSE(t["confident"].get<bool>());
    EXPECT_EQ(t["updates"].get<std::uint64_t>(), 0u);
    EXPECT_TRUE(t["lag_behind_aim_ms"].is_null());
  }
  EXPECT_EQ(s["mode"], "predictive");
  ASSERT_TRUE(s["target_lab_mm"].is_array());
  EXPECT_EQ(s["target_lab_mm"].size(), 3u);
  EXPECT_EQ(keys(s["last_sample"]), (std::set<std::string>{"loc", "kind", "age_ms"}));
  EXPECT_EQ(s["last_sample"]["kind"], "compound");
  ASSERT_EQ(s["last_sample"]["loc"].size(), 6u);
  EXPECT_NEAR(s["last_sample"]["loc"][0].get<double>(), 1300.0, 1e-9);
  EXPECT_NEAR(s["last_sample"]["loc"][2].get<double>(), 780.0, 1e-9);
  EXPECT_NEAR(s["last_sample"]["age_ms"].get<double>(), 200.0 - 5 * 38.0, 1e-9);
  EXPECT_TRUE(s["head_deg"].is_null()) << "no motor angle known yet";
  EXPECT_TRUE(s["aim_error_deg"].is_null()) << "no active step yet";
  EXPECT_EQ(keys(s["commanded_dps"]), (std::set<std::string>{"tilt", "pan_left", "pan_right"}));
  EXPECT_EQ(keys(s["calibration_offsets_deg"]),
            (std::set<std::string>{"tilt", "pan_left", "pan_right"}));
  EXPECT_EQ(keys(s["counters"]), (std::set<std::string>{"val", "motor"}));
  const json& val = s["counters"]["val"];
  EXPECT_EQ(keys(val), (std::set<std::string>{"frames", "ignored_non_finite", "implausible_motion",
                                              "implausible_acceleration", "inconsistent",
                                              "confirmed_late", "rejects", "skipped_bytes"}));
  EXPECT_TRUE(val["frames"].is_number_unsigned());
  EXPECT_EQ(val["frames"].get<std::uint64_t>(), 5u);
  EXPECT_EQ(val["skipped_bytes"].get<std::uint64_t>(), 1u) << "the LF before the first frame";
  EXPECT_EQ(val["rejects"].size(), drivers::kValLineRejectCount);
  const json& motor = s["counters"]["motor"];
  EXPECT_EQ(motor.size(), 5 + drivers::kMotorLinkEventCount)
      << "frames, state, unanswered, rejects, up and every link event";
  EXPECT_TRUE(motor["up"].is_boolean());
  EXPECT_TRUE(motor["unanswered"].is_number_integer());
  EXPECT_EQ(motor["state"], "stopping") << "S goes out first on a fresh line";
  EXPECT_EQ(motor["command_sent"].get<std::uint64_t>(), 1u);
  EXPECT_TRUE(s["motor_faults"].is_number_unsigned());
  EXPECT_TRUE(s["last_error"].is_null());
  EXPECT_EQ(keys(s["latency_us"]),
            (std::set<std::string>{"p50", "p99", "max", "count", "histogram"}));
  EXPECT_EQ(keys(s["motor_wait_us"]), (std::set<std::string>{"p50", "p99", "max", "count"}));
  // Each value is the typed status's.
  EXPECT_EQ(s["stabilizer_status"], control::to_string(st.stabilizer_status));
  EXPECT_EQ(s["state_reason"], st.phase_reason);
  EXPECT_EQ(s["aims"].get<std::uint64_t>(), st.aims);
}

TEST(ControlJson, AProbocomStatusCarriesThePollersEventsInsteadOfSkippedBytes) {
  config::Config c = config::defaults();
  c.val.protocol = config::Protocol::probocom;
  engine::Engine e(engine::EngineSetup{c, kin::HeadGeometry{}, {}}, 0.0);
  e.on_line_up(engine::kValPort, 0.0);
  const json val = to_json(e.status(0.0))["counters"]["val"];
  EXPECT_FALSE(val.contains("skipped_bytes"));
  for (std::size_t i = 0; i < drivers::kProbocomEventCount; ++i)
    EXPECT_TRUE(val.contains(std::string(drivers::kProbocomEventNames[i])))
        << drivers::kProbocomEventNames[i];
  EXPECT_EQ(val["request_sent"].get<std::uint64_t>(), 1u) << "the first request at once";
}

TEST(ControlJson, RepliesCarryOkAndMessageOrErrorAndATargetsJudgement) {
  Fed fed(3);
  EXPECT_EQ(to_json(fed.e.command(engine::SetMode{control::Method::differencing}, 0.2)),
            json({{"ok", true}, {"message", "mode differencing"}}));
  EXPECT_EQ(to_json(fed.e.command(engine::Resume{}, 0.2)),
            json({{"ok", false}, {"error", "resume: not holding (state starting)"}}));
  // A target straight ahead of the head, judged only: reachable, nothing moved.
  engine::SetTarget ahead;
  ahead.lab_mm = kin::Vec3(2140, -170, 805);
  ahead.dry_run = true;
  const json judged = to_json(fed.e.command(ahead, 0.2));
  EXPECT_EQ(keys(judged),
            (std::set<std::string>{"ok", "reachable", "dry_run", "angles_deg", "in_range"}));
  EXPECT_EQ(judged["in_range"], json({{"tilt", true}, {"pan_left", true}, {"pan_right", true}}));
  EXPECT_TRUE(judged["ok"]);
  EXPECT_TRUE(judged["reachable"]);
  EXPECT_EQ(keys(judged["angles_deg"]), (std::set<std::string>{"tilt", "pan_left", "pan_right"}));
  // Behind the head and meant: refused, with the reason.
  engine::SetTarget behind;
  behind.lab_mm = kin::Vec3(0, 0, 0);
  const json refused = to_json(fed.e.command(behind, 0.2));
  EXPECT_EQ(keys(refused), (std::set<std::string>{"ok", "reachable", "dry_run", "angles_deg",
                                                  "in_range", "reason", "error"}));
  EXPECT_FALSE(refused["ok"]);
  EXPECT_TRUE(refused["angles_deg"].is_null()) << "no angles aim behind the head";
  EXPECT_EQ(refused["error"], "target refused: " + refused["reason"].get<std::string>());
  // A status reply is the status object with ok.
  const json status = to_json(fed.e.command(engine::StatusQuery{}, 0.2));
  EXPECT_TRUE(status["ok"]);
  EXPECT_EQ(status["state"], "starting");
}

TEST(ControlJson, ALatencyFigureIsItsQuantilesInMicroseconds) {
  engine::LatencyHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(i);
  const json j = to_json(h, true);
  EXPECT_EQ(j["count"].get<std::uint64_t>(), 100u);
  EXPECT_EQ(j["max"].get<double>(), 100.0);
  EXPECT_EQ(j["p50"].get<double>(), h.quantile(0.5));
  EXPECT_EQ(j["p99"].get<double>(), h.quantile(0.99));
  std::uint64_t total = 0;
  for (const auto& b : j["histogram"]) total += b[1].get<std::uint64_t>();
  EXPECT_EQ(total, 100u);
  EXPECT_FALSE(to_json(h, false).contains("histogram"));
}

}  // namespace
}  // namespace gazed::daemon
