// gazed's calibration file end to end: a corrupt file at start is logged with its file, line and
// key and ignored (gazed runs with offsets 0; until the file moved to config/, the warning's
// call crashed gazed at start), `gazectl zero` (while holding) writes a file that loads to the
// offsets gazed then reports, and gazed started again applies it.
#include "gazed/config/calibration.hpp"
#include "harness.hpp"

#include <gmock/gmock.h>

#include <fstream>

namespace gazed::e2e {
namespace {

constexpr const char* kAxes[] = {"tilt", "pan_left", "pan_right"};  // the file's order

TEST(E2ECalibration, ACorruptFileIsIgnoredWithItsLineAndZeroWritesOneThatLoads) {
  TempDir dir;
  const std::string cal = dir / "calibration.yaml";  // write_config's calibration.path
  std::ofstream(cal) << "# hand-edited\noffsets_deg: {tilt: x, pan_left: 0, pan_right: 0}\n";
  Sim sim(dir, {"--scenario", "circle", "--seed", "1", "--duration", "20"});
  Gazed gazed(dir, write_config(dir, "stabilization:\n  target_lab_mm: [2140, -170, 805]\n"), sim);
  ASSERT_TRUE(gazed.wait_socket()) << gazed.process().err();
  const json before = gazed.status();
  for (const char* axis : kAxes) EXPECT_EQ(before["calibration_offsets_deg"][axis], 0.0) << axis;

  sim.wait_until(5.0);  // the axes' angles are known (read back) well before
  ASSERT_TRUE(gazed.ctl({"hold"}).has_value());
  const std::optional<json> zero = gazed.ctl({"zero"});
  ASSERT_TRUE(zero.has_value());
  EXPECT_TRUE(zero->value("ok", false)) << zero->dump();
  EXPECT_EQ(zero->value("calibration_offsets_deg", json()),
            gazed.status()["calibration_offsets_deg"]);
  const json after = gazed.status();
  EXPECT_EQ(gazed.terminate(5.0), std::optional<int>(0)) << gazed.process().err();
  const std::string first_err = gazed.process().err();  // the restart writes the same files
  // Started again on the same file: its offsets apply.
  Gazed again(dir, dir / "gazed.yaml", sim);
  ASSERT_TRUE(again.wait_socket()) << again.process().err();
  EXPECT_EQ(again.status()["calibration_offsets_deg"], after["calibration_offsets_deg"]);
  EXPECT_EQ(again.terminate(5.0), std::optional<int>(0)) << again.process().err();
  sim.finish();

  EXPECT_THAT(first_err,
              ::testing::HasSubstr(cal + ":2: offsets_deg.tilt: expected a number, got 'x' "
                                         "(calibration ignored: offsets 0)"));
  EXPECT_THAT(first_err, ::testing::HasSubstr(
                             "calibration: present angles are now straight ahead and parallel"));
  const config::CalibrationLoad back = config::load_calibration(cal);
  ASSERT_TRUE(back.ok()) << back.error_message();
  for (std::size_t i = 0; i < 3; ++i) {
    const json& v = after["calibration_offsets_deg"][kAxes[i]];
    ASSERT_TRUE(v.is_number()) << after.dump();
    EXPECT_NE(v.get<double>(), 0.0) << kAxes[i] << ": the head is not at zero on the circle";
    EXPECT_EQ(back.offsets_deg[i], v.get<double>()) << kAxes[i];
  }
}

}  // namespace
}  // namespace gazed::e2e
