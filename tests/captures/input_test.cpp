// gazereplay's load_input on hand-made files: a gazecap with gazed's event lines, one without
// (events inferred), an added shutdown, a malformed event line named by file and line, and two
// socat transcripts merged on their absolute times
// (tools/gazereplay/include/gazed/replay/replay.hpp).
#include "gazed/replay/replay.hpp"

#include "gazed/config/load.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

namespace gazed::replay {
namespace {

using drivers::CaptureEventKind;
using drivers::CapturePort;

class ReplayInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("gazed_input_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ReplayInput, EventLinesBecomeStepsInFileOrder) {
  const std::string path = write("a.gazecap",
                                 "# gazecap 1\n"
                                 "# event 0.001000 up 0 val\n"
                                 "# event 0.001100 up 1 motor\n"
                                 "0.001200 motor tx \"S\\r\"\n"
                                 "0.002000 val rx \"C 1\\r\\n\"\n"
                                 "# event 0.002500 tick\n"
                                 "0.003000 motor rx \"K\\r\\n\"\n"
                                 "# event 0.004000 down 0 val end of file\n"
                                 "# event 0.005000 shutdown\n");
  Input in;
  ASSERT_FALSE(load_input({path}, {}, -1, in).has_value());
  EXPECT_FALSE(in.events_inferred);
  EXPECT_TRUE(in.has_ticks);
  EXPECT_DOUBLE_EQ(in.end_s, 0.003);
  const auto steps = in.steps();
  // up, up, (tx skipped), rx, tick, rx, down, shutdown
  ASSERT_EQ(steps.size(), 7U);
  ASSERT_TRUE(steps[0].event && steps[1].event);
  EXPECT_EQ(steps[0].event->kind, CaptureEventKind::up);
  EXPECT_EQ(steps[1].event->port, 1U);
  ASSERT_TRUE(steps[2].record);
  EXPECT_EQ(steps[2].record->bytes, "C 1\r\n");
  EXPECT_EQ(steps[3].event->kind, CaptureEventKind::tick);
  EXPECT_EQ(steps[4].record->bytes, "K\r\n");
  EXPECT_EQ(steps[5].event->kind, CaptureEventKind::down);
  EXPECT_EQ(steps[5].event->detail, "end of file");
  EXPECT_EQ(steps[6].event->kind, CaptureEventKind::shutdown);
  EXPECT_DOUBLE_EQ(steps[6].t_s, 0.005);
}

TEST_F(ReplayInput, WithoutEventLinesTheLinesAreTakenUpAndAShutdownAdded) {
  const std::string path = write("b.gazecap",
                                 "# gazecap 1\n"
                                 "0.001000 val rx \"C 1\\r\\n\"\n"
                                 "0.002000 motor tx \"S\\r\"\n"
                                 "0.003000 motor rx \"K\\r\\n\"\n"
                                 "0.004000 val rx \"C 2\\r\\n\"\n");
  Input in;
  ASSERT_FALSE(load_input({path}, {}, 0.0035, in).has_value());
  EXPECT_TRUE(in.events_inferred);
  EXPECT_FALSE(in.has_ticks);
  const auto steps = in.steps();
  // VAL up at 0, the record, the motor line up at its first tx (0.002), the K, the shutdown at
  // 0.0035, then the last record.
  ASSERT_EQ(steps.size(), 6U);
  EXPECT_EQ(steps[0].event->kind, CaptureEventKind::up);
  EXPECT_EQ(steps[0].event->port, 0U);
  EXPECT_TRUE(steps[1].record);
  EXPECT_EQ(steps[2].event->kind, CaptureEventKind::up);
  EXPECT_EQ(steps[2].event->port, 1U);
  EXPECT_DOUBLE_EQ(steps[2].t_s, 0.002);
  EXPECT_EQ(steps[3].record->bytes, "K\r\n");
  EXPECT_EQ(steps[4].event->kind, CaptureEventKind::shutdown);
  EXPECT_DOUBLE_EQ(steps[4].t_s, 0.0035);
  EXPECT_EQ(steps[5].record->bytes, "C 2\r\n");
}

TEST_F(ReplayInput, ABadEventLineIsNamedByFileAndLine) {
  const std::string path =
      write("c.gazecap", "# gazecap 1\n0.001000 val rx \"C\"\n# event 0.002000 up 7 val\n");
  Input in;
  const auto err = load_input({path}, {}, -1, in);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message.find(path + ":3: "), std::string::npos) << err->message;
  EXPECT_NE(err->message.find("port 0..3"), std::string::npos) << err->message;
}

// Found by replay_input_fuzz: a start_us header that is not a number reached std::stoll in
// replay_virtual (gazereplay said only "stoll"). Now the load refuses it, naming the header;
// replay_virtual, given such an Input anyway, throws the documented runtime_error.
TEST_F(ReplayInput, AStartUsHeaderThatIsNotWholeMicrosecondsIsRefusedByName) {
  for (const std::string bad :
       {"\"", "x12", "12.5", "-3", "99999999999999999999", "1000000000000001"}) {
    const std::string path = write("s.gazecap", "# gazecap 1\n# tool: gazed\n# start_us: " + bad +
                                                    "\n0.001000 val rx \"C\"\n");
    Input in;
    const auto err = load_input({path}, {}, -1, in);
    ASSERT_TRUE(err.has_value()) << bad;
    EXPECT_NE(err->message.find(path + ": header start_us: \"" + bad + "\""), std::string::npos)
        << err->message;
  }
  EXPECT_EQ(start_us_of("6742513482"), std::optional<std::int64_t>(6742513482));
  EXPECT_EQ(start_us_of("0"), std::optional<std::int64_t>(0));
  EXPECT_EQ(start_us_of(""), std::nullopt);
  EXPECT_EQ(start_us_of(" 1"), std::nullopt);
  Input forged;
  forged.capture.header.push_back({"start_us", "stoll"});
  const auto config = *config::parse_config("", "gazed.yaml").config;
  EXPECT_THROW(replay_virtual(forged, config, {}), std::runtime_error);
}

// Two transcripts, the motor line's starting 1.5 s after midnight, VAL's 0.25 s before it: the
// motor records are placed 1.75 s after VAL's first (socat 1.7.4's microseconds in nine digits).
TEST_F(ReplayInput, SocatTranscriptsAreMergedOnTheirAbsoluteTimes) {
  const std::string val = write("val.txt",
                                "> 2026/12/31 23:59:59.000750000  length=1 from=0 to=0\n"
                                " 41                                               A\n--\n"
                                "> 2027/01/01 00:00:02.000000000  length=1 from=1 to=1\n"
                                " 42                                               B\n--\n");
  const std::string motor = write("motor.txt",
                                  "< 2027/01/01 00:00:01.000500000  length=2 from=0 to=1\n"
                                  " 53 0d                                            S.\n--\n");
  Input in;
  ASSERT_FALSE(load_input({val, CapturePort::val, '>'}, {{motor, CapturePort::motor, '>'}}, -1, in)
                   .has_value());
  ASSERT_EQ(in.capture.records.size(), 3U);
  EXPECT_DOUBLE_EQ(in.capture.records[0].t_s, 0.0);
  EXPECT_EQ(in.capture.records[1].port, CapturePort::motor);
  EXPECT_EQ(in.capture.records[1].bytes, "S\r");
  EXPECT_EQ(in.capture.records[1].dir, drivers::CaptureDirection::tx);  // '<' with rx '>'
  EXPECT_DOUBLE_EQ(in.capture.records[1].t_s, 1.75);
  EXPECT_DOUBLE_EQ(in.capture.records[2].t_s, 2.25);
  EXPECT_TRUE(in.events_inferred);
}

}  // namespace
}  // namespace gazed::replay
