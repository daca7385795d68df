// config/head_file: head geometry from YAML and profile names (ERRATA.md "Constant sets").
// Expectations are the ERRATA table's numbers and the file texts written here.
#include "gazed/config/head_file.hpp"

#include "gazed/config/load.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

namespace gazed::config {
namespace {

using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;

const char* const kFullFile =
    "alt_offset_mm: -60.5\n"
    "tool_x_offset_mm: 10\n"
    "tool_y_offset_mm: -140.0\n"
    "tool_z_offset_mm: 2.5\n"
    "left_offset_mm: -80\n"
    "right_offset_mm: 90\n"
    "az_offset_mm: 30\n"
    "camera:\n"
    "  f_px: 1000\n"
    "  s: 1.25\n"
    "  phys_pixel_shift_px: 320\n"
    "tilt_range_deg: [-30, 35]\n"
    "pan_range_deg: [-50, +55]\n";

TEST(HeadFile, FullFileGivesEveryValue) {
  const HeadFileResult r = parse_head_yaml(kFullFile, "full.yaml");
  ASSERT_TRUE(r.ok()) << r.error_message();
  const kin::HeadGeometry& g = *r.geometry;
  EXPECT_EQ(g.alt_offset, -60.5);
  EXPECT_EQ(g.tool_x_offset, 10.0);
  EXPECT_EQ(g.tool_y_offset, -140.0);
  EXPECT_EQ(g.tool_z_offset, 2.5);
  EXPECT_EQ(g.left_offset, -80.0);
  EXPECT_EQ(g.right_offset, 90.0);
  EXPECT_EQ(g.az_offset, 30.0);
  EXPECT_EQ(g.camera.f, 1000.0);
  EXPECT_EQ(g.camera.s, 1.25);
  EXPECT_EQ(g.camera.phys_pixel_shift, 320.0);
  EXPECT_DOUBLE_EQ(g.tilt.min, -30 * kDeg);
  EXPECT_DOUBLE_EQ(g.tilt.max, 35 * kDeg);
  EXPECT_DOUBLE_EQ(g.pan.min, -50 * kDeg);
  EXPECT_DOUBLE_EQ(g.pan.max, 55 * kDeg);
  EXPECT_TRUE(r.errors.empty());
}

TEST(HeadFile, BaseProfileThenOverrides) {
  // ERRATA.md table, tr259 row: LEFT -12.7, RIGHT 152.4, TOOL_X 0; one override on top.
  const HeadFileResult r = parse_head_yaml("base: tr259\naz_offset_mm: 30.0\n", "b.yaml");
  ASSERT_TRUE(r.ok()) << r.error_message();
  EXPECT_EQ(r.geometry->left_offset, -12.7);
  EXPECT_EQ(r.geometry->right_offset, 152.4);
  EXPECT_EQ(r.geometry->tool_x_offset, 0.0);
  EXPECT_EQ(r.geometry->tool_y_offset, -149.2);
  EXPECT_EQ(r.geometry->alt_offset, -65.1);
  EXPECT_EQ(r.geometry->az_offset, 30.0);
  // Camera and ranges keep the profile's values (TR259 13.2 camera; motor limits ±40°, ±60°).
  EXPECT_EQ(r.geometry->camera.f, 980.5);
  EXPECT_EQ(r.geometry->camera.s, 1.289);
  EXPECT_DOUBLE_EQ(r.geometry->tilt.max, 40 * kDeg);
  EXPECT_DOUBLE_EQ(r.geometry->pan.min, -60 * kDeg);
}

TEST(HeadFile, CameraKeysAreEachOptional) {
  const HeadFileResult r = parse_head_yaml("base: tr394\ncamera:\n  s: 1.3\n", "c.yaml");
  ASSERT_TRUE(r.ok()) << r.error_message();
  EXPECT_EQ(r.geometry->camera.s, 1.3);
  EXPECT_EQ(r.geometry->camera.f, 980.5);
  EXPECT_EQ(r.geometry->camera.phys_pixel_shift, 255.0);
}

TEST(HeadFile, MissingOffsetsWithoutBaseAreNamed) {
  const HeadFileResult r = parse_head_yaml("alt_offset_mm: -65.1\n", "m.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 6u) << r.error_message();  // six of the seven offsets missing
  EXPECT_THAT(r.error_message(), HasSubstr("m.yaml:1: tool_x_offset_mm: missing"));
  EXPECT_THAT(r.error_message(), HasSubstr("az_offset_mm: missing"));
}

TEST(HeadFile, UnknownKeyNamesKeyAndLine) {
  const HeadFileResult r = parse_head_yaml("base: tr394\n\nalt_ofset_mm: -65.1\n", "u.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], "u.yaml:3: alt_ofset_mm: unknown key (did you mean alt_offset_mm?)");
}

TEST(HeadFile, UnknownCameraKey) {
  const HeadFileResult r = parse_head_yaml("base: tr394\ncamera:\n  focal: 900\n", "u.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error_message(),
            "u.yaml:3: camera.focal: unknown key; the keys are f_px, s, phys_pixel_shift_px");
}

TEST(HeadFile, WrongTypes) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"base: tr394\nalt_offset_mm: abc\n",
       "w.yaml:2: alt_offset_mm: expected a number, got 'abc'"},
      {"base: tr394\nalt_offset_mm: \"-65\"\n",
       "w.yaml:2: alt_offset_mm: expected a number, got the quoted string \"-65\""},
      {"base: tr394\nalt_offset_mm: [1, 2]\n",
       "w.yaml:2: alt_offset_mm: expected a number, got a list"},
      {"base: tr394\nalt_offset_mm:\n", "w.yaml:2: alt_offset_mm: expected a number, got nothing"},
      {"base: tr394\ntilt_range_deg: 40\n",
       "w.yaml:2: tilt_range_deg: expected 2 numbers [min, max], got '40'"},
      {"base: tr394\npan_range_deg: [1, 2, 3]\n",
       "w.yaml:2: pan_range_deg: expected 2 numbers [min, max], got 3 numbers"},
      {"base: tr394\ncamera: 5\n",
       "w.yaml:2: camera: expected a mapping of f_px, s, phys_pixel_shift_px"},
      {"base: [tr394]\n",
       "w.yaml:1: base: expected a profile name (tr394, tr394-text, tr259), got a list"},
      {"- 1\n- 2\n", "w.yaml:1: expected a mapping"},
      {"", "w.yaml: expected a mapping"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const HeadFileResult r = parse_head_yaml(c.text, "w.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_FALSE(r.geometry.has_value());
    EXPECT_THAT(r.error_message(), HasSubstr(c.expected));
  }
}

TEST(HeadFile, NonFiniteAndOutOfRangeValues) {
  struct Case {
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"base: tr394\nalt_offset_mm: .nan\n",
       "w.yaml:2: alt_offset_mm: '.nan' is not a finite number"},
      {"base: tr394\nleft_offset_mm: -.inf\n",
       "w.yaml:2: left_offset_mm: '-.inf' is not a finite number"},
      {"base: tr394\nleft_offset_mm: nan\n",
       "w.yaml:2: left_offset_mm: 'nan' is not a finite number"},
      {"base: tr394\nright_offset_mm: 1e400\n",
       "w.yaml:2: right_offset_mm: '1e400' is not a finite number"},
      {"base: tr394\nright_offset_mm: 6000\n",
       "w.yaml:2: right_offset_mm: 6000 is above the maximum 5000"},
      {"base: tr394\ncamera:\n  f_px: 0\n", "w.yaml:3: camera.f_px: 0 must be greater than 0"},
      {"base: tr394\ncamera:\n  s: -1.2\n", "w.yaml:3: camera.s: -1.2 must be greater than 0"},
      {"base: tr394\ncamera:\n  phys_pixel_shift_px: -1\n",
       "w.yaml:3: camera.phys_pixel_shift_px: -1 is below the minimum 0"},
      {"base: tr394\ntilt_range_deg: [40, -40]\n",
       "w.yaml:2: tilt_range_deg: min 40 must be below max -40"},
      {"base: tr394\npan_range_deg: [-200, 60]\n",
       "w.yaml:2: pan_range_deg: min: -200 is below the minimum -180"},
      {"base: tr394\npan_range_deg: [-60, .inf]\n",
       "w.yaml:2: pan_range_deg: max: '.inf' is not a finite number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const HeadFileResult r = parse_head_yaml(c.text, "w.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.error_message(), HasSubstr(c.expected));
  }
}

// The head file and gazed.yaml are read by the same readers: a mistake made in either gets the
// same message (after the file, line and key). gazed.yaml's val.poll_hz and the head file's
// alt_offset_mm are both plain numbers.
TEST(HeadFile, TheSameMistakeGetsTheConfigLoadersMessage) {
  for (const char* value : {"abc", "\"15\"", ".nan", "-.INF", "1e400", "[1, 2]", "{a: 1}", ""}) {
    SCOPED_TRACE(value);
    const LoadResult config =
        parse_config(std::string("val:\n  poll_hz: ") + value + "\n", "c.yaml");
    const HeadFileResult head =
        parse_head_yaml(std::string("base: tr394\nalt_offset_mm: ") + value + "\n", "h.yaml");
    ASSERT_EQ(config.errors.size(), 1u);
    ASSERT_EQ(head.errors.size(), 1u);
    EXPECT_EQ(head.errors[0], "h.yaml:2: alt_offset_mm: " + config.errors[0].message);
    EXPECT_EQ(format(config.errors[0]), "c.yaml:2: val.poll_hz: " + config.errors[0].message);
  }
  const LoadResult config = parse_config("val:\n  poll_hz: 15\n  poll_hz: 16\n", "c.yaml");
  const HeadFileResult head =
      parse_head_yaml("base: tr394\nalt_offset_mm: 1\nalt_offset_mm: 2\n", "h.yaml");
  ASSERT_EQ(config.errors.size(), 1u);
  ASSERT_EQ(head.errors.size(), 1u);
  EXPECT_EQ(config.errors[0].message, "duplicate key (first given on line 2)");
  EXPECT_EQ(head.errors[0], "h.yaml:3: alt_offset_mm: " + config.errors[0].message);
}

TEST(HeadFile, RepeatedKeyAndUnknownBase) {
  const HeadFileResult r =
      parse_head_yaml("base: tr999\nalt_offset_mm: 1\nalt_offset_mm: 2\n", "d.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error_message(),
              HasSubstr("d.yaml:1: base: \"tr999\" is not one of tr394, tr394-text, tr259"));
  EXPECT_THAT(r.error_message(),
              HasSubstr("d.yaml:3: alt_offset_mm: duplicate key (first given on line 2)"));
}

TEST(HeadFile, EveryErrorIsCollected) {
  const HeadFileResult r =
      parse_head_yaml("base: tr394\nalt_offset_mm: x\nfoo: 1\ncamera:\n  f_px: -1\n", "e.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors.size(), 3u) << r.error_message();
}

TEST(HeadFile, YamlSyntaxErrorHasLine) {
  const HeadFileResult r = parse_head_yaml("base: tr394\ncamera: [1, 2\n", "s.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error_message(), HasSubstr("s.yaml:"));
  EXPECT_THAT(r.error_message(), HasSubstr("YAML syntax error"));
}

class TempFile {
 public:
  explicit TempFile(const std::string& text) {
    char name[] = "/tmp/gazed_head_file_testXXXXXX";
    const int fd = mkstemp(name);
    EXPECT_GE(fd, 0);
    if (fd >= 0) close(fd);
    path_ = name;
    std::ofstream(path_) << text;
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(HeadFile, LoadsFromDisk) {
  const TempFile f(kFullFile);
  const HeadFileResult r = load_head_file(f.path());
  ASSERT_TRUE(r.ok()) << r.error_message();
  EXPECT_EQ(r.geometry->right_offset, 90.0);
}

TEST(HeadFile, ErrorsFromDiskCarryThePath) {
  const TempFile f("base: tr394\nbogus: 1\n");
  const HeadFileResult r = load_head_file(f.path());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error_message(), HasSubstr(f.path() + ":2: bogus: unknown key"));
}

TEST(HeadFile, MissingFile) {
  const HeadFileResult r = load_head_file("/nonexistent/gazed/head.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error_message(), HasSubstr("/nonexistent/gazed/head.yaml: cannot read the file: "));
}

TEST(ResolveHeadProfile, NamesGiveTheErrataSets) {
  // ERRATA.md "Constant sets": TOOL_X 64.00 (tr394), 68.95 (tr394-text), 0 (tr259).
  const HeadFileResult a = resolve_head_profile("tr394");
  const HeadFileResult b = resolve_head_profile("tr394-text");
  const HeadFileResult c = resolve_head_profile("tr259");
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a.geometry->tool_x_offset, 64.00);
  EXPECT_EQ(b.geometry->tool_x_offset, 68.95);
  EXPECT_EQ(c.geometry->tool_x_offset, 0.0);
  EXPECT_EQ(a.geometry->left_offset, -85.22);
  EXPECT_EQ(c.geometry->left_offset, -12.7);
}

TEST(ResolveHeadProfile, PathGivesTheFile) {
  const TempFile f("base: tr394-text\nright_offset_mm: 100\n");
  const HeadFileResult r = resolve_head_profile(f.path());
  ASSERT_TRUE(r.ok()) << r.error_message();
  EXPECT_EQ(r.geometry->tool_x_offset, 68.95);
  EXPECT_EQ(r.geometry->right_offset, 100.0);
}

TEST(ResolveHeadProfile, NeitherNameNorFile) {
  const HeadFileResult r = resolve_head_profile("tr395");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error_message(),
              HasSubstr("'tr395' is neither a head profile (tr394, tr394-text, tr259)"));
}

}  // namespace
}  // namespace gazed::config
