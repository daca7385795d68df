// Issue 16 over ptys: gazesim-serve's motors follow each command 10 ms after the controller ran
// it, which gazed's default configuration (motors.dead_time_ms 0) does not know. Learning its
// timing, gazed's error must come within 1.3x of a gazed configured with the world's true dead
// time, run at the same time on the same machine (the same load).
#include "harness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace gazed::e2e {
namespace {

const std::string kTarget =
    "stabilization:\n  mode: predictive\n  target_lab_mm: [2140, -170, 805]\n";

// Learning starts with the first read-backs on target (about 1 s) and the used value moves at
// most 4 ms/s (control/timing_identifier.hpp): counted from 12 s.
constexpr double kFromS = 12.0, kUntilS = 30.0;

const std::vector<std::string> kWorld{"--scenario",
                                      "circle",
                                      "--seed",
                                      "1",
                                      "--duration",
                                      "34",
                                      "--motor-dead-time-ms",
                                      "10",
                                      "--truth-from",
                                      std::to_string(kFromS),
                                      "--truth-until",
                                      std::to_string(kUntilS)};

/// A run's status at the end and the truth.
std::pair<json, json> finish(Rig& run) {
  auto& [dir, sim, gazed] = run;
  const json st = gazed.status();
  EXPECT_TRUE(gazed.process().running()) << "gazed exited: " << gazed.process().err();
  EXPECT_EQ(st.value("state", ""), "stabilizing") << st.dump();
  EXPECT_EQ(gazed.terminate(5.0), std::optional<int>(0));
  return {st, sim.finish()};
}

TEST(E2E, ADeadTimeTheConfigurationDoesNotKnowIsLearned) {
  // Both at once, so that the machine's load (a stall of the host makes a spike of the error
  // in whichever run it hits) falls on both alike.
  Rig matched_run(kWorld, kTarget + "motors:\n  timing: configured\n  dead_time_ms: 10\n");
  Rig learned_run(kWorld, kTarget + "motors:\n  timing: learned\n");
  learned_run.sim.wait_until(kUntilS + 0.5);  // started last
  const auto [matched_st, matched] = finish(matched_run);
  const auto [learned_st, learned] = finish(learned_run);
  const double m = matched["rms_deg"].get<double>(), l = learned["rms_deg"].get<double>();
  RecordProperty("matched_rms_deg", std::to_string(m));
  RecordProperty("learned_rms_deg", std::to_string(l));
  EXPECT_LE(l, 1.3 * m) << "matched " << matched.dump() << "\nlearned " << learned.dump()
                        << "\ntiming " << learned_st["timing"].dump();
  // The status says what was learned: every axis confident, its effective delay (dead time plus
  // lag) above the configured 20 ms by at least half the world's extra 10 ms.
  const json& t = learned_st["timing"];
  EXPECT_EQ(t.value("mode", ""), "learned") << t.dump();
  for (const char* axis : {"tilt", "pan_left", "pan_right"}) {
    const json& a = t[axis];
    EXPECT_TRUE(a.value("confident", false)) << axis << " " << a.dump();
    EXPECT_GT(a["dead_time_used_ms"].get<double>() + a["lag_used_ms"].get<double>(), 25.0)
        << axis << " " << a.dump();
  }
  for (const json* s : {&matched, &learned}) {
    EXPECT_EQ((*s)["range_errors"].get<int>(), 0);
    EXPECT_EQ((*s)["host_overflows"].get<int>(), 0);
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_LE((*s)["max_abs_commanded_dps"][i].get<double>(), 90.0);
  }
}

}  // namespace
}  // namespace gazed::e2e
