// gazed/common/cli.hpp: the validators on the text as typed, and the parse wrapper's exit codes
// and one-line messages (docs/command-lines.md). Expectations are the rule's words: what each
// validator takes and refuses follows from its name and bounds, not from its output.
#include "gazed/common/cli.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using ::testing::HasSubstr;
using ::testing::Not;

/// The validator's verdict on `text`: "" when taken, else its message.
std::string verdict(const CLI::Validator& v, std::string text) { return v(text); }

TEST(CliNumber, TakesFiniteNumbersWithinBounds) {
  const CLI::Validator v = gazed::cli::number(-1.0, 2.0);
  for (const char* ok : {"-1", "2", "0", "1.5", "+1.5", "1e-3", "-0.25"})
    EXPECT_EQ(verdict(v, ok), "") << ok;
  for (const char* bad : {"2.0001", "-1.5", "nan", "inf", "-inf", "abc", "", "1.5x", "1e999"})
    EXPECT_THAT(verdict(v, bad),
                HasSubstr("must be a number in [-1, 2], not '" + std::string(bad) + "'"))
        << bad;
}

TEST(CliNumber, OpenBoundsAndNoBounds) {
  EXPECT_EQ(verdict(gazed::cli::positive(), "1e-9"), "");
  EXPECT_THAT(verdict(gazed::cli::positive(), "0"), HasSubstr("must be a number > 0"));
  EXPECT_EQ(verdict(gazed::cli::non_negative(), "0"), "");
  EXPECT_THAT(verdict(gazed::cli::non_negative(), "-0.1"), HasSubstr("a number >= 0"));
  EXPECT_THAT(verdict(gazed::cli::number(0.0, 1.0, false, true), "1"),
              HasSubstr("a number >= 0 and < 1"));
  EXPECT_EQ(verdict(gazed::cli::number(0.0, 1.0, false, true), "0.999"), "");
  EXPECT_THAT(verdict(gazed::cli::positive(604800.0), "604801"),
              HasSubstr("a number > 0 and <= 604800"));
  // Unbounded: only finiteness, and no largest double written out.
  EXPECT_EQ(verdict(gazed::cli::number(), "-1e300"), "");
  const std::string nan_message = verdict(gazed::cli::number(), "nan");
  EXPECT_THAT(nan_message, HasSubstr("must be a finite number"));
  EXPECT_THAT(nan_message, Not(HasSubstr("179769")));
  EXPECT_EQ(verdict(gazed::cli::probability(), "1"), "");
  EXPECT_THAT(verdict(gazed::cli::probability(), "1.01"), HasSubstr("a number in [0, 1]"));
}

TEST(CliWhole, WholeNumbersOnlyAndTheTypeLimitsUnwritten) {
  const CLI::Validator any_int = gazed::cli::whole<int>();
  EXPECT_EQ(verdict(any_int, "-3"), "");
  EXPECT_EQ(verdict(any_int, "+7"), "");
  for (const char* bad : {"1.5", "abc", "", "1e3", "0x10"})
    EXPECT_THAT(verdict(any_int, bad), HasSubstr("must be a whole number, not '")) << bad;
  // CLI11 reads a leading 0 as octal (010 is 8): refused rather than silently changed.
  EXPECT_THAT(verdict(any_int, "010"), HasSubstr("must be a whole number"));
  EXPECT_EQ(verdict(any_int, "0"), "");
  const std::string too_big = verdict(any_int, "2147483648");
  EXPECT_THAT(too_big, HasSubstr("(out of range)"));
  EXPECT_THAT(too_big, Not(HasSubstr("2147483647")));
  EXPECT_EQ(verdict(any_int, "2147483647"), "");
  EXPECT_THAT(verdict(gazed::cli::whole<int>(1), "0"), HasSubstr("a whole number >= 1, not '0'"));
  EXPECT_THAT(verdict(gazed::cli::whole<int>(0, 14), "15"), HasSubstr("in [0, 14]"));
}

TEST(CliWhole, UnsignedSeedRefusesNegativeInsteadOfWrapping) {
  const CLI::Validator seed = gazed::cli::whole<std::uint64_t>();
  EXPECT_THAT(verdict(seed, "-1"), HasSubstr("must be a whole number >= 0, not '-1'"));
  EXPECT_EQ(verdict(seed, "18446744073709551615"), "");
  EXPECT_THAT(verdict(seed, "18446744073709551616"), HasSubstr("(out of range)"));
}

TEST(CliOneOf, NamesTheChoices) {
  const CLI::Validator v = gazed::cli::one_of({"tilt", "left", "right"});
  EXPECT_EQ(verdict(v, "left"), "");
  EXPECT_EQ(verdict(v, "up"), "must be one of: tilt, left, right; not 'up'");
}

TEST(CliRegularFile, MissingFolderAndFile) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "gazed.yaml").string();
  std::ofstream(file) << "log: {}\n";
  const CLI::Validator v = gazed::cli::regular_file();
  EXPECT_EQ(verdict(v, file), "");
  EXPECT_THAT(verdict(v, dir.string()), HasSubstr("is a folder"));
  EXPECT_THAT(verdict(v, (dir / "absent.yaml").string()), HasSubstr("does not exist"));
  EXPECT_THAT(verdict(v, "/dev/null"), HasSubstr("is not one"));
  std::filesystem::remove_all(dir);
}

/// An app with a subcommand and a checked option, parsed under the rule.
struct Parsed {
  int rc;
  std::string err, out;
};

Parsed run_parse(std::vector<std::string> args) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  double rate = 1;
  auto* sub = app.add_subcommand("watch", "w");
  sub->add_option("--rate", rate, "r")->check(gazed::cli::number(0.1, 50.0));
  app.add_subcommand("status", "s");
  args.insert(args.begin(), "/some/where/prog");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const int rc = gazed::cli::parse(app, static_cast<int>(argv.size()), argv.data());
  return {rc, ::testing::internal::GetCapturedStderr(), ::testing::internal::GetCapturedStdout()};
}

TEST(CliParse, GoodLineGoesOn) {
  const Parsed p = run_parse({"watch", "--rate", "2"});
  EXPECT_EQ(p.rc, -1);
  EXPECT_EQ(p.err, "");
}

TEST(CliParse, HelpExitsZeroOnStdout) {
  const Parsed p = run_parse({"--help"});
  EXPECT_EQ(p.rc, 0);
  EXPECT_THAT(p.out, HasSubstr("watch"));
  EXPECT_EQ(p.err, "");
}

TEST(CliParse, UsageErrorIsOneLineExitTwo) {
  const Parsed p = run_parse({"watch", "--rate", "100"});
  EXPECT_EQ(p.rc, gazed::cli::kExitUsage);
  EXPECT_EQ(p.err, "prog: --rate: must be a number in [0.1, 50], not '100' (see prog --help)\n");
}

TEST(CliParse, UnknownSubcommandIsNamedWithTheChoices) {
  const Parsed p = run_parse({"frobnicate"});
  EXPECT_EQ(p.rc, gazed::cli::kExitUsage);
  EXPECT_EQ(p.err,
            "prog: unknown subcommand 'frobnicate' (one of: watch, status) (see prog --help)\n");
  const Parsed none = run_parse({});
  EXPECT_EQ(none.rc, gazed::cli::kExitUsage);
  EXPECT_THAT(none.err, HasSubstr("a subcommand is required (one of: watch, status)"));
}

TEST(CliParse, ProgramNameIsTheLastPathComponent) {
  EXPECT_EQ(gazed::cli::program_name("/usr/bin/gazed"), "gazed");
  EXPECT_EQ(gazed::cli::program_name("gazesim serve"), "gazesim serve");
  EXPECT_EQ(gazed::cli::program_name(nullptr), "");
}

}  // namespace
