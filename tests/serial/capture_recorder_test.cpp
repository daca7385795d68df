// CaptureRecorder without a device: port names, relative stamps, errors counted not thrown.
// Expected text is written out by hand from PROTOCOLS.md "Captures".

#include "gazed/serial/capture_recorder.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <vector>

namespace gazed::serial {
namespace {

using namespace std::chrono_literals;

TEST(CaptureRecorder, PortNamesAreValMotorAndTheThreeAxisLinesOnly) {
  EXPECT_EQ(capture_port("val"), drivers::CapturePort::val);
  EXPECT_EQ(capture_port("motor"), drivers::CapturePort::motor);
  // PROTOCOLS.md "Captures": a head with one controller per axis.
  EXPECT_EQ(capture_port("motor.T"), drivers::CapturePort::motor_tilt);
  EXPECT_EQ(capture_port("motor.L"), drivers::CapturePort::motor_left);
  EXPECT_EQ(capture_port("motor.R"), drivers::CapturePort::motor_right);
  EXPECT_FALSE(capture_port("motor-T").has_value());
  EXPECT_FALSE(capture_port("motor.X").has_value());
  EXPECT_FALSE(capture_port("VAL").has_value());
  EXPECT_FALSE(capture_port("motor_left").has_value());
  EXPECT_FALSE(capture_port("").has_value());
}

TEST(CaptureRecorder, SecondsBetweenIsExactToTheNanosecond) {
  // A steady clock days after boot: 1e14 ns since its epoch.
  const Clock::time_point start{std::chrono::nanoseconds(100'000'000'000'000)};
  EXPECT_DOUBLE_EQ(seconds_between(start, start + 1234567us), 1.234567);
  EXPECT_DOUBLE_EQ(seconds_between(start, start + 3s + 1ns), 3.000000001);
  EXPECT_DOUBLE_EQ(seconds_between(start, start), 0.0);
  EXPECT_DOUBLE_EQ(seconds_between(start + 500ms, start), -0.5);
}

TEST(CaptureRecorder, WritesOneRecordPerChunkRelativeToTheStart) {
  std::ostringstream out;
  const Clock::time_point start{42s};
  const std::vector<drivers::CaptureHeader> header{{"robot", "puma-560"}};
  CaptureRecorder rec(out, header, start);
  rec.on_chunk(start + 20ms, "val", Direction::rx, "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  rec.on_chunk(start + 21500us, "motor", Direction::tx, "VL -5.730\r");
  rec.comment("motor reopened");
  rec.on_chunk(start + 1s, "motor", Direction::rx, std::string_view("K\r\n\0\xff\"\\\t", 8));
  rec.on_chunk(start + 2s, "motor", Direction::tx, "");  // an empty chunk writes nothing
  EXPECT_EQ(rec.records(), 3U);
  EXPECT_EQ(rec.errors(), 0U);
  EXPECT_EQ(out.str(),
            "# gazecap 1\n"
            "# robot: puma-560\n"
            "0.020000 val rx \"C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\\r\\n\"\n"
            "0.021500 motor tx \"VL -5.730\\r\"\n"
            "# motor reopened\n"
            "1.000000 motor rx \"K\\r\\n\\x00\\xff\\\"\\\\\\t\"\n");
}

TEST(CaptureRecorder, BadChunksAreCountedAndDropped) {
  std::ostringstream out;
  const Clock::time_point start{10s};
  CaptureRecorder rec(out, {}, start);
  const auto header_only = out.str();
  rec.on_chunk(start + 1s, "aux", Direction::rx, "x");
  EXPECT_EQ(rec.errors(), 1U);
  EXPECT_NE(rec.last_error().find("\"aux\" is none of val, motor, motor.T, motor.L, motor.R"),
            std::string::npos)
      << rec.last_error();
  rec.on_chunk(start - 1s, "val", Direction::rx, "y");  // before the capture began
  EXPECT_EQ(rec.errors(), 2U);
  rec.on_chunk(start + 2s, "val", Direction::rx, "z");
  rec.on_chunk(start + 1s, "val", Direction::rx, "w");  // back in time
  EXPECT_EQ(rec.errors(), 3U);
  EXPECT_EQ(rec.records(), 1U);
  EXPECT_EQ(out.str(), header_only + "2.000000 val rx \"z\"\n");
}

}  // namespace
}  // namespace gazed::serial
