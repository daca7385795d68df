// gazed with no devices configured: its embedded simulator (PtyServer on its own thread) plays
// VAL and the controller on ptys, a thread prints the ground truth, the Asio loop runs the
// engine and the control socket: the three threads of one process (docs/daemon.md "The
// simulator"). The tsan preset runs this test under ThreadSanitizer.
#include "harness.hpp"

namespace gazed::e2e {
namespace {

TEST(Embedded, TheSimulatorThreadTheTruthPrinterAndTheLoopRunTogetherAndStop) {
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
  // On target after the start-up slew: well within TR394's 1.4° (the clean e2e run: 0.034°).
  EXPECT_LT(j["rms_deg"].get<double>(), 0.5) << j.dump();
}

}  // namespace
}  // namespace gazed::e2e
