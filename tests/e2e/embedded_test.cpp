// gazed with no devices configured: its embedded simulator (PtyServer on its own thread) plays
// VAL and the controller on ptys, a thread prints the ground truth, the Asio loop runs the
// engine and the control socket: the three threads of one process (docs/daemon.md "The
// simulator"). And gazesim-serve: its world thread (PtyServer) and its status loop. The tsan
// preset runs these under ThreadSanitizer (so they check that the threads work together and
// stop, not the gaze error, which a sanitizer's slowdown changes).
#include "harness.hpp"

namespace gazed::e2e {
namespace {

TEST(Threads, GazedWithItsEmbeddedSimulatorTruthPrinterAndLoopRunsAndStops) {
  TempDir dir;
  const std::string config =
      write_config(dir,
                   "stabilization:\n  mode: predictive\n  target_lab_mm: [2140, -170, 805]\n"
                   "simulator:\n  scenario: circle\n");
  Process gazed({GAZED_E2E_GAZED, "--config", config, "--duration", "8"}, dir / "gazed.out",
                dir / "gazed.err");
  const std::string socket = dir / "control.sock";
  ASSERT_TRUE(eventually(10.0, [&] { return std::filesystem::exists(socket) || !gazed.running(); }))
      << gazed.err();
  // Status requests from here while the three threads run (the summary line is shared).
  sleep_s(4.0);
  int answered = 0;
  for (int i = 0; i < 10; ++i) {
    Process ctl({GAZED_E2E_GAZECTL, "--socket", socket, "--json", "status"}, dir / "ctl.out",
                dir / "ctl.err");
    if (ctl.wait(10.0) == std::optional<int>(0) &&
        json::parse(ctl.out(), nullptr, false).value("state", "") == "stabilizing")
      ++answered;
    sleep_s(0.2);
  }
  EXPECT_EQ(answered, 10);
  ASSERT_EQ(gazed.wait(20.0), std::optional<int>(0)) << gazed.err();
  // The truth printer ran (a line a second) and the simulator's summary came out as JSON.
  const std::string err = gazed.err();
  EXPECT_NE(err.find("true gaze error"), std::string::npos) << err;
  const std::string out = gazed.out();
  const auto j = json::parse(out.substr(out.rfind('{')), nullptr, false);
  ASSERT_TRUE(j.is_object()) << out;
  EXPECT_GT(j["commands_sent"].get<int>(), 100) << j.dump();
  EXPECT_EQ(j["faults"].get<int>(), 0) << j.dump();
  EXPECT_TRUE(std::isfinite(j["rms_deg"].get<double>())) << j.dump();
}

TEST(Threads, GazesimServeWithItsStatusLoopServesGazedAndStops) {
  TempDir dir;
  // A status line every 0.5 s (harness.hpp): the main thread reads the world's figures while it
  // runs.
  Sim sim(dir, {"--scenario", "circle", "--seed", "2", "--duration", "20"});
  Gazed gazed(dir, write_config(dir, "stabilization:\n  target_lab_mm: [2140, -170, 805]\n"), sim);
  ASSERT_TRUE(gazed.wait_socket()) << gazed.process().err();
  sim.wait_until(6.0);
  EXPECT_EQ(gazed.state(), "stabilizing");
  EXPECT_EQ(gazed.terminate(5.0), std::optional<int>(0)) << gazed.process().err();
  const json s = sim.finish();
  EXPECT_GT(s["commands_sent"].get<int>(), 100) << s.dump();
  EXPECT_EQ(s["host_overflows"].get<int>(), 0);
  EXPECT_GE(count_of(sim.process().err(), "gaze error"), 8u) << "the status loop did not run";
}

}  // namespace
}  // namespace gazed::e2e
