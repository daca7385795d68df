// gazesim, the program: `gazesim serve` is the name of the pty server (it runs
// gazed::sim::serve_main, as the gazesim-serve binary does), and the plain form's command line.
// Runs the built binary; expectations come from the flags' meaning and PROTOCOLS.md, never
// from output pasted from a run. The plain form is proven to be gazed: its commands are those
// of an in-process closed loop of the same configuration, and its configuration on defaults
// is config::defaults().
#include "gazed/config/head_file.hpp"
#include "gazed/config/load.hpp"
#include "gazed/config/reload.hpp"
#include "gazed/drivers/robotalk.hpp"
#include "gazed/sim/closed_loop.hpp"
#include "gazed/sim/world_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct CliRun {
  int status = -1;
  std::string out, err;
};

std::string temp_dir() {
  char name[] = "/tmp/gazesim_cli_testXXXXXX";
  const char* d = mkdtemp(name);
  EXPECT_NE(d, nullptr);
  return d != nullptr ? std::string(d) : std::string("/tmp");
}

std::string command(const std::vector<std::string>& args, const std::string& err_path) {
  std::string cmd = quote(GAZESIM_PATH);
  for (const std::string& a : args) cmd.append(" ").append(quote(a));
  return cmd.append(" 2>").append(quote(err_path));
}

int exit_status(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun gazesim(const std::vector<std::string>& args) {
  const std::string dir = temp_dir();
  const std::string err_path = dir + "/stderr";
  CliRun r;
  FILE* p = popen(command(args, err_path).c_str(), "r");
  EXPECT_NE(p, nullptr);
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  r.status = exit_status(pclose(p));
  r.err = slurp(err_path);
  std::filesystem::remove_all(dir);
  return r;
}

TEST(GazesimCli, HelpNamesTheServeSubcommand) {
  const CliRun r = gazesim({"--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("gazesim serve [OPTIONS]"));
  EXPECT_THAT(r.out, HasSubstr("--scenario"));
}

TEST(GazesimCli, ServeHelpIsTheServersOwn) {
  const CliRun r = gazesim({"serve", "--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("Usage: gazesim serve"));
  // Flags only the pty server has (the plain form has neither).
  EXPECT_THAT(r.out, HasSubstr("--dir"));
  EXPECT_THAT(r.out, HasSubstr("--record"));
}

TEST(GazesimCli, ServeRefusesAnUnknownFlagByName) {
  const CliRun r = gazesim({"serve", "--bogus"});
  EXPECT_NE(r.status, 0);
  EXPECT_THAT(r.err, HasSubstr("--bogus"));
  EXPECT_EQ(r.out.find("val:"), std::string::npos) << "no server may start on a bad command line";
}

TEST(GazesimCli, ServeRunsTheServerAndItsValLineSpeaksRobotalk) {
  const std::string dir = temp_dir();
  const std::string err_path = dir + "/stderr";
  FILE* p =
      popen(command({"serve", "--duration", "1.0", "--dir", dir, "--status-every", "0"}, err_path)
                .c_str(),
            "r");
  ASSERT_NE(p, nullptr);
  std::array<char, 512> line{};
  ASSERT_NE(fgets(line.data(), line.size(), p), nullptr);
  std::string first(line.data());
  ASSERT_EQ(first.rfind("val: ", 0), 0U) << first;
  const std::string val_path = first.substr(5, first.find('\n') - 5);

  // The host's side of the VAL line, raw (no CR -> LF translation), read for half a second.
  const int fd = open(val_path.c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK);
  ASSERT_GE(fd, 0) << val_path;
  termios t{};
  if (tcgetattr(fd, &t) == 0) {
    cfmakeraw(&t);
    tcsetattr(fd, TCSANOW, &t);
  }
  gazed::drivers::RobotalkDecoder decoder;
  std::vector<gazed::drivers::ValSample> samples;
  std::string bytes;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < until) {
    pollfd pfd{fd, POLLIN, 0};
    if (poll(&pfd, 1, 50) <= 0) continue;
    std::array<char, 256> buf{};
    const ssize_t n = read(fd, buf.data(), buf.size());
    if (n <= 0) continue;
    bytes.append(buf.data(), static_cast<std::size_t>(n));
    decoder.feed(std::string_view(buf.data(), static_cast<std::size_t>(n)),
                 [&samples](const gazed::drivers::ValSample& s) { samples.push_back(s); });
  }
  close(fd);

  std::string rest;
  while (fgets(line.data(), line.size(), p) != nullptr) rest += line.data();
  const int status = exit_status(pclose(p));
  EXPECT_EQ(status, 0) << slurp(err_path);
  std::filesystem::remove_all(dir);

  // At 9600 baud 8N1 a frame of 26 to 96 bytes takes 27 to 100 ms: half a second holds at least
  // four whole frames after the partial one the decoder skips.
  EXPECT_GE(samples.size(), 4U) << bytes;
  EXPECT_EQ(decoder.rejections().total(), 0U) << bytes;
  for (const auto& s : samples) EXPECT_EQ(s.kind, gazed::drivers::ValSample::Kind::compound);
  // VAL prints one decimal: every field of every complete line has exactly one fraction digit.
  std::size_t checked = 0;
  for (std::size_t start = bytes.find('\n'); start != std::string::npos;) {
    const std::size_t end = bytes.find("\r\n", start + 1);
    if (end == std::string::npos) break;
    std::istringstream fields(bytes.substr(start + 1, end - start - 1));
    std::string tag, f;
    fields >> tag;
    EXPECT_EQ(tag, "C");
    while (fields >> f) {
      const auto dot = f.find('.');
      EXPECT_TRUE(dot != std::string::npos && dot + 2 == f.size()) << f;
    }
    ++checked;
    start = end + 1;
  }
  EXPECT_GE(checked, 4U);

  // The JSON summary comes last on stdout, after the "motor: PATH" line.
  const std::size_t brace = rest.find('{');
  ASSERT_NE(brace, std::string::npos) << rest;
  EXPECT_THAT(rest.substr(0, brace), HasSubstr("motor: "));
  const json summary = json::parse(rest.substr(brace));
  EXPECT_GE(summary.at("val_frames").get<long>(), static_cast<long>(samples.size()));
  EXPECT_EQ(summary.at("commands_sent").get<long>(), 0) << "nobody wrote to the motor line";
}

TEST(GazesimCli, TableNarrowsToTheScenarioAndMethodGiven) {
  const CliRun all_methods =
      gazesim({"--table", "--json", "--scenario", "step", "--duration", "2"});
  ASSERT_EQ(all_methods.status, 0) << all_methods.err;
  const json rows = json::parse(all_methods.out);
  ASSERT_EQ(rows.size(), 3U);
  for (const auto& row : rows) EXPECT_EQ(row.at("scenario"), "step");
  const CliRun one = gazesim(
      {"--table", "--json", "--scenario", "step", "--method", "jacobian", "--duration", "2"});
  ASSERT_EQ(one.status, 0) << one.err;
  const json row = json::parse(one.out);
  ASSERT_EQ(row.size(), 1U);
  EXPECT_EQ(row[0].at("method"), "jacobian");
}

TEST(GazesimCli, BadValuesAreNamed) {
  const CliRun scenario = gazesim({"--scenario", "nope"});
  EXPECT_EQ(scenario.status, 2);
  EXPECT_THAT(scenario.err, HasSubstr("--scenario: unknown value 'nope'"));
  EXPECT_THAT(scenario.err, HasSubstr("circle"));
  const CliRun width = gazesim({"--val-field-width", "15"});
  EXPECT_EQ(width.status, 2);
  EXPECT_THAT(width.err, HasSubstr("--val-field-width"));
  EXPECT_THAT(width.err, HasSubstr("[0, 14], not '15'"));
  const CliRun baud = gazesim({"--baud", "19200", "--val-baud", "9600"});
  EXPECT_EQ(baud.status, 2);
  EXPECT_THAT(baud.err, HasSubstr("--baud"));
}

/// A --command-log line: the time (%.17g: exact) and the command without its CR.
struct LoggedCommand {
  double t_s = 0;
  std::string line;
  bool operator==(const LoggedCommand&) const = default;
};
std::vector<LoggedCommand> read_command_log(const std::string& text) {
  std::vector<LoggedCommand> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    const auto space = l.find(' ');
    EXPECT_NE(space, std::string::npos) << l;
    if (space == std::string::npos) continue;
    out.push_back({std::strtod(l.substr(0, space).c_str(), nullptr), l.substr(space + 1)});
  }
  return out;
}

TEST(GazesimCli, ItsCommandsAreThoseOfGazedsEngineInTheClosedLoopCommandForCommand) {
  // A configuration that is not the defaults (another filter, gain, read-back rate, window),
  // on the scenario that turns the head: gazesim --config FILE --scenario S, against an
  // in-process ClosedLoop of the same file and scenario, as gazesim says it runs them
  // (sim::simulation_options). Every command line and the time it was written, equal.
  const std::string dir = temp_dir();
  const std::string yaml = dir + "/gazed.yaml", log = dir + "/commands.log";
  {
    std::ofstream f(yaml);
    f << "motors:\n  readback_hz: 3\n  in_flight: 3\n"
         "stabilization:\n  predictive:\n    position: {alpha: 0.9, beta: 0.4, gamma: 0.03}\n"
         "    feedback_gain_per_s: 7\n";
  }
  const CliRun run = gazesim(
      {"--config", yaml, "--scenario", "circle-swing", "--duration", "12", "--command-log", log});
  ASSERT_EQ(run.status, 0) << run.err;
  const std::vector<LoggedCommand> from_gazesim = read_command_log(slurp(log));

  const gazed::config::LoadResult loaded = gazed::config::load_config_file(yaml);
  ASSERT_TRUE(loaded.ok()) << ::testing::PrintToString(loaded.messages());
  gazed::config::Config c = *loaded.config;
  c.simulator.scenario = gazed::config::Scenario::circle_swing;
  const auto geometry = gazed::config::resolve_head_profile(c.head.profile);
  ASSERT_TRUE(geometry.ok());
  std::vector<LoggedCommand> in_process;
  gazed::sim::run_closed_loop(gazed::sim::simulation_options(c, *geometry.geometry), 12.0, {},
                              false, [&](double t_s, std::string_view line) {
                                ASSERT_EQ(line.back(), '\r');
                                line.remove_suffix(1);
                                in_process.push_back({t_s, std::string(line)});
                              });
  std::filesystem::remove_all(dir);

  // 12 s: three velocities a sample for about 300 samples at most, 3 read-backs a second per
  // axis: far more than a thousand lines, and the read-back rate is the file's.
  ASSERT_GT(in_process.size(), 1000u);
  std::size_t p = 0;
  for (const auto& l : in_process) p += l.line[0] == 'P';
  EXPECT_NEAR(static_cast<double>(p) / 12.0, 3 * 3.0, 1.0);
  ASSERT_EQ(from_gazesim.size(), in_process.size());
  for (std::size_t i = 0; i < in_process.size(); ++i)
    ASSERT_EQ(from_gazesim[i], in_process[i])
        << "command " << i << ": gazesim " << from_gazesim[i].t_s << " " << from_gazesim[i].line
        << ", engine " << in_process[i].t_s << " " << in_process[i].line;
}

TEST(GazesimCli, OnDefaultsItRunsGazedsDefaults) {
  // gazesim --print-config prints the configuration it runs: without --config, loaded back it
  // is config::defaults(), field for field (config::diff compares every declared key), so the
  // engine's binding of it (engine::stabilizer_config, motor_link_config) is the defaults'.
  const CliRun run = gazesim({"--print-config"});
  ASSERT_EQ(run.status, 0) << run.err;
  const gazed::config::LoadResult printed =
      gazed::config::parse_config(run.out, "gazesim --print-config");
  ASSERT_TRUE(printed.ok()) << ::testing::PrintToString(printed.messages());
  EXPECT_TRUE(gazed::config::diff(gazed::config::defaults(), *printed.config).empty());
  // An override changes its one key and nothing else.
  const CliRun two = gazesim({"--print-config", "--feedback-gain", "7", "--method", "jacobian"});
  ASSERT_EQ(two.status, 0) << two.err;
  const gazed::config::LoadResult changed =
      gazed::config::parse_config(two.out, "gazesim --print-config");
  ASSERT_TRUE(changed.ok());
  std::vector<std::string> paths;
  for (const auto& d : gazed::config::diff(gazed::config::defaults(), *changed.config))
    paths.push_back(d.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"stabilization.mode",
                                             "stabilization.predictive.feedback_gain_per_s"}));
}

TEST(GazesimCli, AConfigFilesErrorsAreTheLoadersWithFileAndLine) {
  const std::string dir = temp_dir();
  const std::string yaml = dir + "/bad.yaml";
  {
    std::ofstream f(yaml);
    f << "stabilization:\n  window: 1\n  bogus: 2\n";
  }
  const CliRun run = gazesim({"--config", yaml});
  std::filesystem::remove_all(dir);
  EXPECT_EQ(run.status, 2);
  EXPECT_THAT(run.err, HasSubstr(yaml + ":2: stabilization.window:"));
  EXPECT_THAT(run.err, HasSubstr(yaml + ":3: stabilization.bogus: unknown key"));
  EXPECT_EQ(run.out, "");
}

}  // namespace
