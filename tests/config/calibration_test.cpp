// The calibration file (calibration.hpp): written and read back, refused with the file and
// line when corrupt, and never left half-written when the folder or the rename fails.
#include "gazed/config/calibration.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gazed::config {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class Calibration : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("gazed_calibration_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.push_back(e.path().filename().string());
    return v;
  }
  fs::path dir_;
};

TEST_F(Calibration, WhatIsSavedLoadsBackExactly) {
  const std::string p = path("calibration.yaml");
  const std::vector<std::array<double, 3>> cases{
      {0.0, 0.0, 0.0}, {0.1, -0.25, 1e-7}, {29.999, -30.0, 30.0}, {1.0 / 3.0, -2.0 / 7.0, 0.001}};
  for (const auto& offsets : cases) {
    ASSERT_EQ(save_calibration(p, offsets), std::nullopt);
    const CalibrationLoad back = load_calibration(p);
    ASSERT_TRUE(back.ok()) << back.error_message();
    EXPECT_EQ(back.offsets_deg, offsets);  // bit for bit: the shortest text that reads back
    // The file is YAML of the documented shape, read here by yaml-cpp itself.
    const YAML::Node root = YAML::LoadFile(p);
    ASSERT_TRUE(root["offsets_deg"].IsMap());
    EXPECT_EQ(root["offsets_deg"].size(), 3u);
    EXPECT_EQ(root["offsets_deg"]["pan_left"].as<double>(), offsets[1]);
    EXPECT_EQ(entries(), std::vector<std::string>{"calibration.yaml"});  // no temporary left
  }
}

TEST_F(Calibration, AnAbsentFileOrAnEmptyPathIsNoCalibration) {
  for (const std::string& p : {path("none.yaml"), std::string()}) {
    const CalibrationLoad c = load_calibration(p);
    EXPECT_TRUE(c.ok()) << c.error_message();
    EXPECT_EQ(c.offsets_deg, (std::array<double, 3>{0, 0, 0}));
  }
}

TEST_F(Calibration, TheFormatGazedWroteBeforeStillLoads) {
  // What daemon/app.cpp wrote with snprintf("%.6f") until the file moved to config/.
  const std::string p =
      write("old.yaml",
            "# gazed calibration (gazectl zero): motor angle minus kinematic angle, degrees\n"
            "offsets_deg: {tilt: 0.500000, pan_left: -0.250000, pan_right: 0.000000}\n");
  const CalibrationLoad c = load_calibration(p);
  ASSERT_TRUE(c.ok()) << c.error_message();
  EXPECT_EQ(c.offsets_deg, (std::array<double, 3>{0.5, -0.25, 0.0}));
}

TEST_F(Calibration, ACorruptFileIsRefusedNamingFileLineAndKey) {
  struct Case {
    const char* text;
    const char* expected;  // after "<file>:"
  };
  const Case cases[] = {
      {"# zero\noffsets_deg: {tilt: 0.5, pan_left: abc, pan_right: 0}\n",
       "2: offsets_deg.pan_left: expected a number, got 'abc'"},
      {"offsets_deg:\n  tilt: 1\n  pan_left: 2\n", "2: offsets_deg.pan_right: missing"},
      {"offsets_deg: {tilt: 45, pan_left: 0, pan_right: 0}\n",
       "1: offsets_deg.tilt: 45 is above the maximum 30"},
      {"offsets_deg: {tilt: .nan, pan_left: 0, pan_right: 0}\n",
       "1: offsets_deg.tilt: '.nan' is not a finite number"},
      {"offsets_deg: {tilt: 0, pan_lft: 0, pan_left: 0, pan_right: 0}\n",
       "1: offsets_deg.pan_lft: unknown key (did you mean offsets_deg.pan_left?)"},
      {"offsets_deg: {tilt: 0, pan_left: 0, pan_right: 0}\nofsets_deg: 1\n",
       "2: ofsets_deg: unknown key (did you mean offsets_deg?)"},
      {"offsets_deg: {tilt: 0, pan_left: 0\n", "2: YAML syntax error: "},  // at the end
      {"- 1\n", "1: expected a mapping with offsets_deg"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string p = write("bad.yaml", c.text);
    const CalibrationLoad r = load_calibration(p);
    EXPECT_FALSE(r.ok());
    EXPECT_THAT(r.error_message(), HasSubstr(p + ":" + c.expected));
    EXPECT_EQ(r.offsets_deg, (std::array<double, 3>{0, 0, 0}));  // refused: no offset applied
  }
}

TEST_F(Calibration, AFolderThatCannotTakeTheFileIsAnErrorNamingIt) {
  const std::string missing = path("absent/calibration.yaml");
  const auto e1 = save_calibration(missing, {0, 0, 0});
  ASSERT_TRUE(e1.has_value());
  EXPECT_THAT(*e1, HasSubstr("calibration file " + missing +
                             ": cannot create a temporary file in " + path("absent")));
  const std::string file = write("plain", "not a folder\n");
  const auto e2 = save_calibration(file + "/calibration.yaml", {0, 0, 0});
  ASSERT_TRUE(e2.has_value());
  EXPECT_THAT(*e2, HasSubstr(file + "/calibration.yaml"));
  EXPECT_THAT(*e2, HasSubstr("Not a directory"));
}

TEST_F(Calibration, AFolderWithoutWritePermissionIsAnError) {
  // Root writes into a folder without write permission anyway; sysfs refuses new files to
  // everyone, root included (EACCES, or EROFS where it is mounted read-only).
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  const bool root = ::access((dir_ / "ro").c_str(), W_OK) == 0;
  const std::string folder = root ? std::string("/sys") : path("ro");
  const auto e3 = save_calibration(folder + "/calibration.yaml", {0, 0, 0});
  ASSERT_TRUE(e3.has_value());
  EXPECT_THAT(*e3, HasSubstr(": cannot create a temporary file in " + folder));
  if (!root) {
    EXPECT_THAT(*e3, HasSubstr("Permission denied"));
  }
}

TEST_F(Calibration, AFailedRenameLeavesTheOldFileAndNoTemporary) {
  // The target is a folder: everything up to the rename succeeds, the rename cannot.
  fs::create_directories(dir_ / "calibration.yaml");
  const auto e = save_calibration(path("calibration.yaml"), {1, 2, 3});
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(*e, HasSubstr("calibration file " + path("calibration.yaml") + ": cannot rename"));
  EXPECT_TRUE(fs::is_directory(dir_ / "calibration.yaml"));
  EXPECT_EQ(entries(), std::vector<std::string>{"calibration.yaml"});
}

TEST_F(Calibration, OffsetsTheLoaderWouldRefuseAreNotWritten) {
  const std::string p = path("calibration.yaml");
  ASSERT_EQ(save_calibration(p, {0.5, 0, 0}), std::nullopt);
  const auto e = save_calibration(p, {0.5, 45, 0});
  ASSERT_TRUE(e.has_value());
  EXPECT_THAT(*e, HasSubstr("pan_left offset 45 deg is not within ±30"));
  EXPECT_EQ(load_calibration(p).offsets_deg, (std::array<double, 3>{0.5, 0, 0}));  // kept
  EXPECT_TRUE(save_calibration(p, {std::nan(""), 0, 0}).has_value());
  EXPECT_EQ(save_calibration("", {0, 0, 0}),
            std::optional<std::string>("calibration.path is empty: calibration not saved"));
}

}  // namespace
}  // namespace gazed::config
