// Calibration as TR394 6.2 does it, through the socket rig (socket_rig.hpp): `parallel` (its
// "ex parallel": the pans parallel, the tilt level), jogs, then `zero`, which writes the
// calibration file atomically before the offsets apply; a restart applies the file; a corrupt
// file is named and left alone, an unwritable one refused with the old file and offsets kept.
#include "socket_rig.hpp"

#include "gazed/config/calibration.hpp"

#include <sys/resource.h>

#include <gmock/gmock.h>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace gazed::daemon {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::array<double, 3> offsets_of(const json& j) {
  return {j["tilt"].get<double>(), j["pan_left"].get<double>(), j["pan_right"].get<double>()};
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OperatorParallel, SlewsEveryAxisToItsKinematicZeroUnderTheCalibration) {
  RigDir dir;
  const std::array<double, 3> offsets{1.25, -2.5, 3.75};
  ASSERT_FALSE(config::save_calibration(dir / "cal.yaml", offsets).has_value());
  auto o = circle_loop();
  Stabilizing s(o, dir / "cal.yaml");
  EXPECT_EQ(s.rig.calibration_warning(), "");
  const json r = s.rig.request({{"cmd", "parallel"}});
  ASSERT_TRUE(r["ok"]) << r.dump();
  EXPECT_EQ(r["message"],
            "slewing to parallel and level: tilt 1.250 deg left -2.500 deg right 3.750 deg, "
            "holding");
  ASSERT_EQ(r["slews"].size(), 3u);
  s.rig.run_until(14.0);  // 30 deg/s: every axis there within 1.5 s
  expect_near3(s.rig.motor_deg(), offsets, kSlewDeg, "at the calibrated zero");
  const json st = s.rig.request({{"cmd", "status"}});
  EXPECT_EQ(st["state"], "holding");
  expect_near3(offsets_of(st["head_deg"]), {0, 0, 0}, kSlewDeg, "straight ahead and parallel");
}

TEST(OperatorZero, RefusedUnlessHoldingAndItsOffsetsAreTheAnglesAtTheController) {
  Stabilizing s;
  const std::string cal = s.dir / "calibration.yaml";
  EXPECT_THAT(s.rig.request({{"cmd", "zero"}})["error"].get<std::string>(),
              HasSubstr("zero: only while holding"));
  EXPECT_FALSE(fs::exists(cal));
  // TR394 6.2: parallel, then adjust (here: tilt +1.5, right -2), then zero.
  s.rig.request({{"cmd", "parallel"}});
  s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", 1.5}});
  s.rig.request({{"cmd", "jog"}, {"axis", "right"}, {"deg", -2}});
  s.rig.run_until(15.0);
  const auto at_controller = s.rig.motor_deg();
  expect_near3(at_controller, {1.5, 0, -2}, kSlewDeg, "after the jogs");
  const json r = s.rig.request({{"cmd", "zero"}});
  ASSERT_TRUE(r["ok"]) << r.dump();
  // P reports the angle to 0.001 deg: the offsets are the controller's angles to that.
  const auto measured = offsets_of(r["calibration_offsets_deg"]);
  expect_near3(measured, at_controller, 0.0006, "the offsets");
  const config::CalibrationLoad back = config::load_calibration(cal);
  ASSERT_TRUE(back.ok()) << back.error_message();
  EXPECT_EQ(back.offsets_deg, measured) << "the file holds what the reply says";
  // The socket's lock (ControlServer's ownership of its path) beside it; no temporary file.
  EXPECT_EQ(files_in(s.dir.path()),
            (std::vector<std::string>{"calibration.yaml", "control.sock", "control.sock.lock"}))
      << "no temporary file left";
  EXPECT_EQ(offsets_of(s.rig.request({{"cmd", "status"}})["calibration_offsets_deg"]), measured);
}

TEST(OperatorZero, ARestartAppliesTheFileToEveryAim) {
  RigDir dir;
  const std::string cal = dir / "calibration.yaml";
  std::array<double, 3> offsets{};
  {
    Stabilizing s(circle_loop(), cal);
    s.rig.request({{"cmd", "parallel"}});
    s.rig.request({{"cmd", "jog"}, {"axis", "left"}, {"deg", 2.0}});
    s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", -1.0}});
    s.rig.run_until(14.0);
    const json r = s.rig.request({{"cmd", "zero"}});
    ASSERT_TRUE(r["ok"]) << r.dump();
    offsets = offsets_of(r["calibration_offsets_deg"]);
  }
  // gazed started again: the file read at the start, every slew and read-back shifted by it.
  Stabilizing again(circle_loop(), cal);
  EXPECT_EQ(again.rig.calibration_warning(), "");
  EXPECT_EQ(offsets_of(again.rig.request({{"cmd", "status"}})["calibration_offsets_deg"]), offsets);
  again.rig.run_until(15.0);
  auto want = aim_now(again.rig, kCircleTarget);
  for (std::size_t i = 0; i < 3; ++i) want[i] += offsets[i];
  expect_near3(again.rig.motor_deg(), want, kTrackDeg, "the aim plus the offsets");
  EXPECT_GT(std::abs(again.rig.motor_deg()[1] - aim_now(again.rig, kCircleTarget)[1]), 1.5)
      << "the left pan is 2 deg off the uncalibrated aim";
}

TEST(OperatorZero, ACorruptFileIsNamedLeftAsItIsAndReplacedByTheNextZero) {
  RigDir dir;
  const std::string cal = dir / "calibration.yaml";
  const std::string corrupt = "# hand-edited\noffsets_deg: {tilt: x, pan_left: 0, pan_right: 0}\n";
  std::ofstream(cal) << corrupt;
  Stabilizing s(circle_loop(), cal);
  EXPECT_EQ(
      s.rig.calibration_warning(),
      cal + ":2: offsets_deg.tilt: expected a number, got 'x' (calibration ignored: offsets 0)");
  EXPECT_EQ(offsets_of(s.rig.request({{"cmd", "status"}})["calibration_offsets_deg"]),
            (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(test_support::read_text(cal), corrupt) << "kept for the operator to look at";
  s.rig.request({{"cmd", "hold"}});
  s.rig.run_until(11.0);
  ASSERT_TRUE(s.rig.request({{"cmd", "zero"}})["ok"]);
  EXPECT_TRUE(config::load_calibration(cal).ok());
}

/// Holding at 11 s with the calibration file `cal` (which may hold the old offsets).
struct HoldingWith {
  Stabilizing s;
  explicit HoldingWith(const std::string& cal) : s(circle_loop(), cal) {
    s.rig.request({{"cmd", "hold"}});
    s.rig.run_until(11.0);
  }
};

TEST(OperatorZero, AFolderThatCannotHoldTheFileIsRefusedAndNothingChanges) {
  RigDir dir;
  std::ofstream(dir / "not-a-folder") << "a file\n";  // ENOTDIR, for root too
  const std::string cal = dir / "not-a-folder" + "/calibration.yaml";
  HoldingWith h(cal);
  const json r = h.s.rig.request({{"cmd", "zero"}});
  EXPECT_FALSE(r["ok"]);
  EXPECT_EQ(r["error"], "zero: calibration file " + cal + ": cannot create a temporary file in " +
                            dir / "not-a-folder" + ": Not a directory: calibration unchanged");
  EXPECT_EQ(offsets_of(h.s.rig.request({{"cmd", "status"}})["calibration_offsets_deg"]),
            (std::array<double, 3>{0, 0, 0}));
}

TEST(OperatorZero, AWriteThatFailsKeepsTheOldFileAndTheOldOffsets) {
  RigDir dir;
  const std::string cal = dir / "calibration.yaml";
  const std::array<double, 3> old{0.5, -0.5, 0.25};
  ASSERT_FALSE(config::save_calibration(cal, old).has_value());
  const std::string old_text = test_support::read_text(cal);
  HoldingWith h(cal);
  h.s.rig.request({{"cmd", "jog"}, {"axis", "tilt"}, {"deg", 1.0}});
  h.s.rig.run_until(13.0);
  // The write itself fails (a full disk, say): files may grow to 8 bytes only while zero runs.
  // A file size limit holds for root as well, where a read-only folder would not.
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  rlimit small = saved;
  small.rlim_cur = 8;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const json r = h.s.rig.request({{"cmd", "zero"}});
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, SIG_DFL);
  EXPECT_FALSE(r["ok"]);
  EXPECT_THAT(r["error"].get<std::string>(),
              HasSubstr("zero: calibration file " + cal + ": cannot write "));
  EXPECT_THAT(r["error"].get<std::string>(), HasSubstr(": File too large: calibration unchanged"));
  EXPECT_EQ(test_support::read_text(cal), old_text) << "the old file, whole";
  EXPECT_EQ(files_in(dir.path()), std::vector<std::string>{"calibration.yaml"})
      << "the temporary file removed";
  EXPECT_EQ(offsets_of(h.s.rig.request({{"cmd", "status"}})["calibration_offsets_deg"]), old);
}

}  // namespace
}  // namespace gazed::daemon
