// gazed --instance NAME: the instance's folders (from systemd's $RUNTIME_DIRECTORY and
// $STATE_DIRECTORY, or /run/gazed/NAME and /var/lib/gazed/NAME) and the paths a config file
// gets from them (docs/daemon.md "Instances").
#include "gazed/daemon/instance.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace gazed::daemon {
namespace {

namespace fs = std::filesystem;

class InstancePaths : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazed-inst-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    ::unsetenv("RUNTIME_DIRECTORY");
    ::unsetenv("STATE_DIRECTORY");
  }
  void TearDown() override {
    fs::remove_all(dir_);
    ::unsetenv("RUNTIME_DIRECTORY");
    ::unsetenv("STATE_DIRECTORY");
  }
  std::string write(const std::string& yaml) const {
    const std::string path = (dir_ / "arm.yaml").string();
    std::ofstream(path, std::ios::trunc) << yaml;
    return path;
  }
  fs::path dir_;
};

TEST_F(InstancePaths, WithoutSystemdTheFoldersAreUnderRunAndVarLib) {
  const Instance i = instance_for("arm");
  EXPECT_EQ(i.name, "arm");
  EXPECT_EQ(i.runtime_dir, "/run/gazed/arm");
  EXPECT_EQ(i.state_dir, "/var/lib/gazed/arm");
}

TEST_F(InstancePaths, SystemdsDirectoriesAreUsedWhenSet) {
  ::setenv("RUNTIME_DIRECTORY", "/run/gazed/head", 1);
  ::setenv("STATE_DIRECTORY", "/var/lib/gazed/head:/var/lib/other", 1);  // a list: the first
  const Instance i = instance_for("head");
  EXPECT_EQ(i.runtime_dir, "/run/gazed/head");
  EXPECT_EQ(i.state_dir, "/var/lib/gazed/head");
}

TEST_F(InstancePaths, AFileWithOnlyDevicesAndTargetGetsTheInstancesPaths) {
  const Instance i{"arm", "/run/gazed/arm", "/var/lib/gazed/arm"};
  const auto r = load_for_instance(
      write("val:\n  device: /dev/ttyS0\nmotors:\n  device: /dev/ttyS1\nstabilization:\n"
            "  target_lab_mm: [2000, 0, 800]\nrecord:\n  path: captures/arm.gazecap\n"),
      &i);
  ASSERT_TRUE(r.ok()) << ::testing::PrintToString(r.messages());
  EXPECT_EQ(r.config->control.socket, "/run/gazed/arm/gazed.sock");
  EXPECT_EQ(r.config->calibration.path, "/var/lib/gazed/arm/calibration.yaml");
  EXPECT_EQ(r.config->record.path, "/var/lib/gazed/arm/captures/arm.gazecap");
  EXPECT_EQ(r.config->val.device, "/dev/ttyS0");
}

TEST_F(InstancePaths, ThePlainDefaultsWrittenOutAreReplacedOtherValuesKept) {
  const Instance i{"arm", "/run/gazed/arm", "/var/lib/gazed/arm"};
  // A copy of the shipped gazed.yaml names the plain paths: they would collide, so they move.
  auto r = load_for_instance(write("control:\n  socket: /run/gazed/gazed.sock\ncalibration:\n"
                                   "  path: /var/lib/gazed/calibration.yaml\n"),
                             &i);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->control.socket, "/run/gazed/arm/gazed.sock");
  EXPECT_EQ(r.config->calibration.path, "/var/lib/gazed/arm/calibration.yaml");
  // Paths of the operator's own choosing stay, absolute record.path included.
  r = load_for_instance(
      write("control:\n  socket: /tmp/mine.sock\ncalibration:\n  path: /srv/cal.yaml\n"
            "record:\n  path: /srv/arm.gazecap\n"),
      &i);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->control.socket, "/tmp/mine.sock");
  EXPECT_EQ(r.config->calibration.path, "/srv/cal.yaml");
  EXPECT_EQ(r.config->record.path, "/srv/arm.gazecap");
}

TEST_F(InstancePaths, WithoutAnInstanceTheFileLoadsAsItIs) {
  const auto r = load_for_instance(write("record:\n  path: arm.gazecap\n"), nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->control.socket, "/run/gazed/gazed.sock");
  EXPECT_EQ(r.config->record.path, (dir_ / "arm.gazecap").string())
      << "relative: the file's folder";
}

TEST_F(InstancePaths, AnInvalidFileIsRefusedAsWithoutInstance) {
  const Instance i{"arm", "/run/gazed/arm", "/var/lib/gazed/arm"};
  const auto r = load_for_instance(write("stabilization:\n  window: 0\n"), &i);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].key, "stabilization.window");
}

TEST(InstanceName, LettersDigitsAndDotDashUnderscoreOnly) {
  EXPECT_EQ(check_instance_name("arm-1.left_x"), std::nullopt);
  EXPECT_NE(check_instance_name(""), std::nullopt);
  EXPECT_NE(check_instance_name(std::string(65, 'a')), std::nullopt);
  EXPECT_NE(check_instance_name("-x"), std::nullopt);
  EXPECT_NE(check_instance_name(".."), std::nullopt);
  const auto slash = check_instance_name("a/b");
  ASSERT_NE(slash, std::nullopt);
  EXPECT_NE(slash->find("'/'"), std::string::npos) << *slash;
}

}  // namespace
}  // namespace gazed::daemon
