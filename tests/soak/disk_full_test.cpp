// record.path on a disk that fills up (issue 15, docs/reliability.md). A tmpfs would need a
// mount; the same errors come from a file-size limit: gazed runs under `prlimit --fsize` with
// SIGXFSZ ignored, so a write past the limit fails with EFBIG as one past a full disk fails
// with ENOSPC, and raising the limit (prlimit --pid) is the space coming back. gazed goes on
// stabilizing, says so once, counts what it could not write, resumes, and the capture keeps
// whole lines only (it parses).
#include "binaries.hpp"
#include "../e2e/harness.hpp"

#include "gazed/drivers/capture.hpp"

#include <csignal>

namespace gazed::soak {
namespace {

using e2e::eventually;
using e2e::json;

constexpr long kLimitBytes = 32768;

TEST(DiskFull, ARecordingThatCannotBeWrittenPausesCountsAndResumesWhileStabilizing) {
  if (!std::filesystem::exists("/usr/bin/prlimit")) GTEST_SKIP() << "no /usr/bin/prlimit";
  e2e::TempDir dir;
  e2e::Sim sim(dir, {"--scenario", "circle", "--seed", "1", "--duration", "60"});
  const std::string capture = dir / "capture.gazecap";
  const std::string config =
      e2e::write_config(dir,
                        "stabilization:\n  mode: predictive\n  target_lab_mm: [2140, -170, 805]\n"
                        "record:\n  path: " +
                            capture + "\n");
  // Ignored signals stay ignored across exec: gazed gets EFBIG, not SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  e2e::Process gazed(
      {"/usr/bin/prlimit", "--fsize=" + std::to_string(kLimitBytes) + ":", GAZED_E2E_GAZED,
       "--config", config, "--val-device", sim.val(), "--motor-device", sim.motor()},
      dir / "gazed.out", dir / "gazed.err");
  const std::string socket = dir / "control.sock";
  const auto status = [&] {
    e2e::Process ctl({GAZED_E2E_GAZECTL, "--socket", socket, "--json", "status"}, dir / "ctl.out",
                     dir / "ctl.err");
    ctl.wait(10.0);
    return json::parse(ctl.out(), nullptr, false);
  };
  ASSERT_TRUE(eventually(10.0, [&] { return std::filesystem::exists(socket) || !gazed.running(); }))
      << gazed.err();
  // The capture (about 4 KB/s: VAL frames, commands, replies) reaches the limit in ~10 s.
  json full;
  ASSERT_TRUE(eventually(40.0,
                         [&] {
                           full = status();
                           return full.is_object() && full.contains("record") &&
                                  !full["record"].value("writing", true);
                         }))
      << full.dump() << gazed.err();
  e2e::sleep_s(3.0);
  const json during = status();
  ASSERT_TRUE(during.is_object());
  EXPECT_EQ(during.value("state", ""), "stabilizing") << during.dump();
  EXPECT_FALSE(during["record"].value("writing", true));
  EXPECT_GT(during["record"]["lost_lines"].get<std::uint64_t>(),
            full["record"]["lost_lines"].get<std::uint64_t>() + 50)
      << "3 s of traffic not counted: " << during["record"].dump();
  EXPECT_GE(during["record"]["lost_bytes"].get<std::uint64_t>(),
            during["record"]["lost_lines"].get<std::uint64_t>() * 10);
  EXPECT_LE(std::filesystem::file_size(capture), static_cast<std::uintmax_t>(kLimitBytes));

  // Space again: the limit lifted.
  e2e::Process lift(
      {"/usr/bin/prlimit", "--pid", std::to_string(gazed.pid()), "--fsize=unlimited:"},
      dir / "lift.out", dir / "lift.err");
  ASSERT_EQ(lift.wait(10.0), std::optional<int>(0)) << lift.err();
  json after;
  ASSERT_TRUE(eventually(5.0, [&] {
    after = status();
    return after.is_object() && after["record"].value("writing", false);
  })) << after.dump();
  e2e::sleep_s(2.0);
  EXPECT_GT(std::filesystem::file_size(capture), static_cast<std::uintmax_t>(kLimitBytes));
  const json last = status();
  EXPECT_EQ(last.value("state", ""), "stabilizing") << last.dump();
  EXPECT_EQ(last["record"]["episodes"].get<int>(), 1);
  EXPECT_TRUE(gazed.running());
  gazed.signal(SIGTERM);
  EXPECT_EQ(gazed.wait(5.0), std::optional<int>(0)) << gazed.err();
  std::signal(SIGXFSZ, SIG_DFL);

  // Said once each way.
  const std::string log = gazed.err();
  EXPECT_EQ(e2e::count_of(log, ": cannot write ("), 1u) << log;
  EXPECT_EQ(e2e::count_of(log, ": writing again;"), 1u) << log;
  // Whole lines only: the capture parses, and says where lines are missing.
  const std::string text = e2e::read_text(capture);
  const auto parsed = drivers::parse_capture(text);
  EXPECT_TRUE(parsed.ok()) << (parsed.error ? parsed.error->message : "") << " line "
                           << (parsed.error ? parsed.error->line : 0);
  EXPECT_EQ(e2e::count_of(text, "lost so far: record.path could not be written"), 1u);
  EXPECT_FALSE(parsed.capture.records.empty());
  // And the head was on target throughout (the simulator's ground truth from 5 s on).
  const json s = sim.finish();
  EXPECT_EQ(s["host_overflows"].get<int>(), 0);
  EXPECT_EQ(s["range_errors"].get<int>(), 0);
}

}  // namespace
}  // namespace gazed::soak
