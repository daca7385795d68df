// The one rule for bad command lines (docs/command-lines.md), program by program: each bad
// line of the table exits 2, prints nothing on stdout and exactly one line on stderr, which
// starts with the program's name, names the culprit (the option or word that is wrong) and
// dumps no internal limit; --help exits 0 for every program. Every line is refused while its
// command line is parsed, before a daemon starts, a socket is dialled or a capture is read.
#include "run_program.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

using ToolRun = gazed::test::ProgramRun;

/// A folder of its own for each test: "config" in it is a folder, "gazed.yaml" a file.
const std::string& scratch() {
  static const std::string dir = [] {
    // Under $TMPDIR (std::filesystem::temp_directory_path), as every other test's scratch.
    std::string name = (std::filesystem::temp_directory_path() / "cli_rule_testXXXXXX").string();
    const char* d = mkdtemp(name.data());
    const std::string path = d != nullptr ? d : std::filesystem::temp_directory_path().string();
    std::filesystem::create_directories(path + "/config");
    std::ofstream(path + "/gazed.yaml") << "log:\n  level: info\n";
    return path;
  }();
  return dir;
}

ToolRun run(const std::string& program, const std::vector<std::string>& args) {
  // The gazectl lines must never reach a daemon: a socket that cannot exist.
  return gazed::test::run_program(
      program, args,
      "cd " + gazed::test::shell_quote(scratch()) + " && GAZED_SOCKET=/nonexistent/gazed.sock ");
}

enum class Tool { gazed, gazectl, gazesim, gazereplay, gazekin, gazeplot };

std::string path_of(Tool t) {
  switch (t) {
    case Tool::gazed: return GAZED_PATH;
    case Tool::gazectl: return GAZECTL_PATH;
    case Tool::gazesim: return GAZESIM_PATH;
    case Tool::gazereplay: return GAZEREPLAY_PATH;
    case Tool::gazekin: return GAZEKIN_PATH;
    case Tool::gazeplot: return GAZEPLOT_PATH;
  }
  return "";
}

std::string name_of(Tool t) {
  switch (t) {
    case Tool::gazed: return "gazed";
    case Tool::gazectl: return "gazectl";
    case Tool::gazesim: return "gazesim";
    case Tool::gazereplay: return "gazereplay";
    case Tool::gazekin: return "gazekin";
    case Tool::gazeplot: return "gazeplot";
  }
  return "";
}

struct BadLine {
  Tool tool;
  std::vector<std::string> args;
  std::string culprit;  ///< the option or word the message must name
};

/// An existing capture, for gazereplay lines whose fault is an option (the capture is
/// checked first, as a file, and never read).
const std::string kCapture = GAZED_SOURCE_DIR "/tests/captures/robotalk-predictive.gazecap";
const std::string kLoc = "1300,-98,780,-6.4,-90,0";

const std::vector<BadLine>& bad_lines() {
  static const std::vector<BadLine> lines = {
      // gazed
      {Tool::gazed, {"--duration", "nan", "--config", "gazed.yaml"}, "--duration"},
      {Tool::gazed, {"--duration", "abc", "--config", "gazed.yaml"}, "--duration"},
      {Tool::gazed, {"--duration", "-1", "--config", "gazed.yaml"}, "--duration"},
      {Tool::gazed, {"--duration", "inf", "--config", "gazed.yaml"}, "--duration"},
      {Tool::gazed, {"--check-config", "config"}, "--check-config"},
      {Tool::gazed, {"--config", "config"}, "--config"},
      {Tool::gazed, {"--config", "absent.yaml"}, "--config"},
      {Tool::gazed, {}, "--config"},
      {Tool::gazed, {"--frobnicate"}, "--frobnicate"},
      {Tool::gazed, {"--config"}, "--config"},
      // gazectl
      {Tool::gazectl, {"frobnicate"}, "frobnicate"},
      {Tool::gazectl, {}, "subcommand"},
      {Tool::gazectl, {"--bogus", "status"}, "--bogus"},
      {Tool::gazectl, {"watch", "--rate", "100"}, "--rate"},
      {Tool::gazectl, {"watch", "--rate", "nan"}, "--rate"},
      {Tool::gazectl, {"jog", "up", "1"}, "axis"},
      {Tool::gazectl, {"jog", "tilt", "nan"}, "deg"},
      {Tool::gazectl, {"jog", "tilt", "abc"}, "deg"},
      {Tool::gazectl, {"jog", "tilt"}, "deg"},
      {Tool::gazectl, {"target", "1", "2"}, "xyz"},
      {Tool::gazectl, {"target", "1", "inf", "3"}, "xyz"},
      {Tool::gazectl, {"target", "1", "2", "3", "--velocity", "1", "nan", "0"}, "--velocity"},
      {Tool::gazectl, {"mode", "fast"}, "name"},
      // gazesim (the plain form)
      {Tool::gazesim, {"--seed", "-1"}, "--seed"},
      {Tool::gazesim, {"--seed", "1.5"}, "--seed"},
      {Tool::gazesim, {"--baud", "0"}, "--baud"},
      {Tool::gazesim, {"--baud", "-3"}, "--baud"},
      {Tool::gazesim, {"--baud", "abc"}, "--baud"},
      {Tool::gazesim, {"--val-baud", "9601"}, "--val-baud"},
      {Tool::gazesim, {"--duration", "nan"}, "--duration"},
      {Tool::gazesim, {"--duration", "0"}, "--duration"},
      {Tool::gazesim, {"--duration", "1e9"}, "--duration"},
      {Tool::gazesim, {"--window", "0"}, "--window"},
      {Tool::gazesim, {"--jitter-ms", "-1"}, "--jitter-ms"},
      {Tool::gazesim, {"--noise-mm", "nan"}, "--noise-mm"},
      {Tool::gazesim, {"--filter-theta", "1"}, "--filter-theta"},
      {Tool::gazesim, {"--in-flight", "99999999999"}, "--in-flight"},
      {Tool::gazesim, {"--val-field-width", "15"}, "--val-field-width"},
      {Tool::gazesim, {"--csv-every-ms", "0"}, "--csv-every-ms"},
      {Tool::gazesim, {"--scenario", "nowhere"}, "--scenario"},
      {Tool::gazesim, {"--method", "magic"}, "--method"},
      {Tool::gazesim, {"--config", "config"}, "--config"},
      {Tool::gazesim, {"--switch", "soon:predictive"}, "--switch"},
      {Tool::gazesim, {"--readback-hz", "-5"}, "--readback-hz"},
      // gazesim serve
      {Tool::gazesim, {"serve", "--bitflip", "nan"}, "--bitflip"},
      {Tool::gazesim, {"serve", "--bitflip", "2"}, "--bitflip"},
      {Tool::gazesim, {"serve", "--seed", "-1"}, "--seed"},
      {Tool::gazesim, {"serve", "--duration", "-3"}, "--duration"},
      {Tool::gazesim, {"serve", "--motor-lag-ms", "abc"}, "--motor-lag-ms"},
      {Tool::gazesim, {"serve", "--flood-count", "-2"}, "--flood-count"},
      {Tool::gazesim, {"serve", "--val-flood-hz", "0"}, "--val-flood-hz"},
      {Tool::gazesim, {"serve", "--scenario", "nowhere"}, "--scenario"},
      {Tool::gazesim, {"serve", "--frobnicate"}, "--frobnicate"},
      // gazereplay
      {Tool::gazereplay, {}, "capture"},
      {Tool::gazereplay, {"config"}, "capture"},
      {Tool::gazereplay, {"absent.gazecap"}, "capture"},
      {Tool::gazereplay, {kCapture, "--tolerance-dps", "nan"}, "--tolerance-dps"},
      {Tool::gazereplay, {kCapture, "--tolerance-ms", "-5"}, "--tolerance-ms"},
      {Tool::gazereplay, {kCapture, "--tolerance-deg", "nan"}, "--tolerance-deg"},
      {Tool::gazereplay, {kCapture, "--max-diffs", "-1"}, "--max-diffs"},
      {Tool::gazereplay, {kCapture, "--compare-until", "abc"}, "--compare-until"},
      {Tool::gazereplay, {kCapture, "--config", "config"}, "--config"},
      {Tool::gazereplay, {kCapture, "--socat-rx", "|"}, "--socat-rx"},
      {Tool::gazereplay, {kCapture, "--write-golden"}, "--write-golden"},
      // gazekin
      {Tool::gazekin, {"frobnicate"}, "frobnicate"},
      {Tool::gazekin, {}, "subcommand"},
      {Tool::gazekin, {"aim", "--target", "2140,-170,805"}, "--loc"},
      {Tool::gazekin, {"aim", "--loc", kLoc, "--target", "nan,0,805"}, "--target"},
      {Tool::gazekin, {"mat2loc", "--matrix", "1", "--tolerance", "-1"}, "--tolerance"},
      {Tool::gazekin, {"mat2loc", "--matrix", "1", "--tolerance", "nan"}, "--tolerance"},
      {Tool::gazekin, {"triangulate", "--loc", kLoc, "--method", "svd"}, "--method"},
      // gazeplot (the record is read before the figure is looked up)
      {Tool::gazeplot, {}, "record"},
      {Tool::gazeplot, {"--width", "100", "r.csv"}, "--width"},
      {Tool::gazeplot, {"--width", "abc", "r.csv"}, "--width"},
      {Tool::gazeplot, {"--panel-height", "nan", "r.csv"}, "--panel-height"},
      {Tool::gazeplot, {"--frobnicate"}, "--frobnicate"},
      {Tool::gazeplot, {"absent.csv", "--figure", "error", "--out", "e.png"}, "absent.csv"},
  };
  return lines;
}

void PrintTo(const BadLine& line, std::ostream* os) {
  *os << name_of(line.tool);
  for (const std::string& a : line.args) *os << " " << a;
}

class BadCommandLine : public ::testing::TestWithParam<BadLine> {};

TEST_P(BadCommandLine, ExitsTwoWithOneLineNamingTheCulprit) {
  const BadLine& line = GetParam();
  // `gazesim serve` speaks as "gazesim serve".
  const bool serve = line.tool == Tool::gazesim && !line.args.empty() && line.args[0] == "serve";
  const std::string name = name_of(line.tool) + (serve ? " serve" : "");
  const ToolRun r = run(path_of(line.tool), line.args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not exactly one line: " << r.err;
  EXPECT_THAT(r.err, StartsWith(name + ": "));
  EXPECT_THAT(r.err, HasSubstr(line.culprit));
  // No internal limit written out: CLI11's ranges printed as "%f" (".000000") and the
  // largest double (1.797...e308 as digits).
  EXPECT_THAT(r.err, Not(HasSubstr(".000000")));
  EXPECT_THAT(r.err, Not(HasSubstr("179769313")));
  EXPECT_THAT(r.err, Not(HasSubstr("18446744073709551615")));
}

std::string case_name(const ::testing::TestParamInfo<BadLine>& info) {
  std::string n = name_of(info.param.tool) + "_" + std::to_string(info.index);
  for (const std::string& a : info.param.args) {
    n += "_";
    for (char c : a.substr(0, 16)) n += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(Table, BadCommandLine, ::testing::ValuesIn(bad_lines()), case_name);

TEST(BadCommandLineTable, CoversEveryToolWithAtLeastFortyLines) {
  EXPECT_GE(bad_lines().size(), 40u);
  for (Tool t : {Tool::gazed, Tool::gazectl, Tool::gazesim, Tool::gazereplay, Tool::gazekin,
                 Tool::gazeplot}) {
    std::size_t n = 0;
    for (const BadLine& l : bad_lines()) n += l.tool == t ? 1 : 0;
    EXPECT_GE(n, 5u) << name_of(t);
  }
}

struct HelpLine {
  Tool tool;
  std::vector<std::string> args;
};

std::string help_name(const ::testing::TestParamInfo<HelpLine>& info) {
  std::string n = name_of(info.param.tool);
  for (const std::string& a : info.param.args)
    if (a != "--help") n += "_" + a;
  return n;
}

class HelpExitsZero : public ::testing::TestWithParam<HelpLine> {};

TEST_P(HelpExitsZero, PrintsUsageOnStdout) {
  const ToolRun r = run(path_of(GetParam().tool), GetParam().args);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("--help"));
  EXPECT_EQ(r.err, "");
}

INSTANTIATE_TEST_SUITE_P(EveryTool, HelpExitsZero,
                         ::testing::Values(HelpLine{Tool::gazed, {"--help"}},
                                           HelpLine{Tool::gazectl, {"--help"}},
                                           HelpLine{Tool::gazectl, {"jog", "--help"}},
                                           HelpLine{Tool::gazesim, {"--help"}},
                                           HelpLine{Tool::gazesim, {"serve", "--help"}},
                                           HelpLine{Tool::gazereplay, {"--help"}},
                                           HelpLine{Tool::gazekin, {"--help"}},
                                           HelpLine{Tool::gazekin, {"aim", "--help"}},
                                           HelpLine{Tool::gazeplot, {"--help"}}),
                         help_name);

}  // namespace
