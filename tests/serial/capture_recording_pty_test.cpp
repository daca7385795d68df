// A line's traffic over a pty recorded through the recorder hook, then parsed back with the
// gazecap parser of drivers/: every chunk read and written is one record, with its bytes, its
// direction, its port and its time since the capture began.

#include "gazed/drivers/capture.hpp"
#include "gazed/serial/capture_recorder.hpp"
#include "gazed/serial/clock.hpp"
#include "gazed/serial/pty.hpp"
#include "gazed/serial/serial_line.hpp"
#include "gazed/serial/testing/pty_harness.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace gazed::serial {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // the pty harness (gazed::serial::testing)
using Kind = StreamEvent::Kind;
using drivers::CaptureDirection;
using drivers::CapturePort;

SerialLineOptions line_options(const std::string& name, const std::string& path) {
  SerialLineOptions o;
  o.name = name;
  o.path = path;
  o.reopen_initial = 5ms;
  o.reopen_max = 40ms;
  return o;
}

// The bytes of all records of one port and direction, in order.
std::string joined(const drivers::Capture& c, CapturePort port, CaptureDirection dir) {
  std::string out;
  for (const auto& r : c.records) {
    if (r.port == port && r.dir == dir) out += r.bytes;
  }
  return out;
}

class CaptureOverPty : public ::testing::Test {
 protected:
  void TearDown() override {
    loop.call([this] {
      val.reset();
      motor.reset();
    });
    loop.call([] {});
  }
  // Waits (from the test's thread) until the line has counted `n` completed writes.
  bool wait_written(SerialLine& line, std::uint64_t n) {
    return testing::eventually(
        [&] { return loop.call([&] { return line.counters().chunks_written; }) >= n; });
  }

  TempDir dir;
  PtyDevice val_device{dir.file("val")};
  PtyDevice motor_device{dir.file("motor")};
  LoopThread loop;
  StreamProbe val_probe;
  StreamProbe motor_probe;
  std::unique_ptr<SerialLine> val;
  std::unique_ptr<SerialLine> motor;
};

TEST_F(CaptureOverPty, EveryReadAndWriteIsOneRecordThatParsesBack) {
  val_device.plug();
  ManualClock clock(Clock::time_point{1000s});
  const Clock::time_point start = clock.now();
  std::ostringstream out;
  const std::vector<drivers::CaptureHeader> header{{"robot", "pty-test"}, {"val", "9600 8N1 none"}};
  auto recorder = std::make_shared<CaptureRecorder>(out, header, start);
  loop.call([&] {
    val = std::make_unique<SerialLine>(loop.io(), line_options("val", val_device.link()), clock);
    val->set_handlers(val_probe.handlers());
    val->set_recorder(recorder);
    return val->start();
  });
  ASSERT_TRUE(val_probe.wait_for_events(Kind::opened, 1));

  // 0.5 s: VAL pushes a frame.
  clock.set(start + 500ms);
  const std::string frame = "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n";
  ASSERT_TRUE(write_all(val_device.master_fd(), frame));
  ASSERT_TRUE(val_probe.wait_for_bytes(frame.size()));

  // 0.75 s: the host polls; stamped at the write's completion.
  clock.set(start + 750ms);
  EXPECT_EQ(loop.call([&] { return val->write("L\r"); }), WriteResult::queued);
  EXPECT_EQ(read_exactly(val_device.master_fd(), 2), "L\r");
  ASSERT_TRUE(wait_written(*val, 1));

  // 1.25 s: bytes that need escaping, both ways.
  clock.set(start + 1250ms);
  const std::string odd_in("\0\xff\"\\\t\x7f", 6);
  ASSERT_TRUE(write_all(val_device.master_fd(), odd_in));
  ASSERT_TRUE(val_probe.wait_for_bytes(frame.size() + odd_in.size()));
  const std::string odd_out("J\r\x01\x1b", 4);
  EXPECT_EQ(loop.call([&] { return val->write(odd_out); }), WriteResult::queued);
  EXPECT_EQ(read_exactly(val_device.master_fd(), odd_out.size()), odd_out);
  ASSERT_TRUE(wait_written(*val, 2));
  loop.call([&] { val->stop(); });

  const auto parsed = drivers::parse_capture(out.str());
  ASSERT_TRUE(parsed.ok()) << parsed.error->line << ": " << parsed.error->message << "\n"
                           << out.str();
  EXPECT_EQ(parsed.capture.header, header);
  const auto& records = parsed.capture.records;
  const auto counters = loop.call([&] { return val->counters(); });
  EXPECT_EQ(records.size(), counters.chunks_read + counters.chunks_written);
  EXPECT_EQ(recorder->records(), records.size());
  EXPECT_EQ(recorder->errors(), 0U);

  EXPECT_EQ(joined(parsed.capture, CapturePort::val, CaptureDirection::rx), frame + odd_in);
  EXPECT_EQ(joined(parsed.capture, CapturePort::val, CaptureDirection::tx), "L\r" + odd_out);
  // Each record carries the time the clock showed when its chunk completed.
  std::size_t rx_bytes = 0;
  for (const auto& r : records) {
    EXPECT_EQ(r.port, CapturePort::val);
    if (r.dir == CaptureDirection::rx) {
      EXPECT_DOUBLE_EQ(r.t_s, rx_bytes < frame.size() ? 0.5 : 1.25);
      rx_bytes += r.bytes.size();
    } else {
      EXPECT_DOUBLE_EQ(r.t_s, r.bytes == "L\r" ? 0.75 : 1.25);
    }
  }
  // The record of the poll, exactly as PROTOCOLS.md spells it.
  EXPECT_NE(out.str().find("\n0.750000 val tx \"L\\r\"\n"), std::string::npos) << out.str();
}

TEST_F(CaptureOverPty, TwoLinesOnTheSteadyClockShareOneCaptureInTimeOrder) {
  val_device.plug();
  motor_device.plug();
  SteadyClock clock;
  std::ostringstream out;
  const auto start = clock.now();
  auto recorder = std::make_shared<CaptureRecorder>(out, std::vector<drivers::CaptureHeader>{},
                                                    start);
  loop.call([&] {
    val = std::make_unique<SerialLine>(loop.io(), line_options("val", val_device.link()), clock);
    motor = std::make_unique<SerialLine>(loop.io(), line_options("motor", motor_device.link()),
                                         clock);
    val->set_handlers(val_probe.handlers());
    motor->set_handlers(motor_probe.handlers());
    val->set_recorder(recorder);
    motor->set_recorder(recorder);
    (void)val->start();
    (void)motor->start();
  });
  ASSERT_TRUE(val_probe.wait_for_events(Kind::opened, 1));
  ASSERT_TRUE(motor_probe.wait_for_events(Kind::opened, 1));

  std::string val_in, motor_out, motor_in;
  for (int i = 0; i < 10; ++i) {
    const std::string frame = "C " + std::to_string(i) + ".0 0.0 0.0 0.0 0.0 0.0\r\n";
    ASSERT_TRUE(write_all(val_device.master_fd(), frame));
    val_in += frame;
    const std::string cmd = "VL " + std::to_string(i) + ".000\r";
    EXPECT_EQ(loop.call([&] { return motor->write(cmd); }), WriteResult::queued);
    motor_out += cmd;
    EXPECT_EQ(read_exactly(motor_device.master_fd(), cmd.size()), cmd);
    ASSERT_TRUE(write_all(motor_device.master_fd(), "K\r\n"));
    motor_in += "K\r\n";
  }
  ASSERT_TRUE(val_probe.wait_for_bytes(val_in.size()));
  ASSERT_TRUE(motor_probe.wait_for_bytes(motor_in.size()));
  ASSERT_TRUE(wait_written(*motor, 1));
  const auto elapsed_s = seconds_between(start, clock.now());
  loop.call([&] {
    val->stop();
    motor->stop();
  });
  const auto motor_counters = loop.call([&] { return motor->counters(); });
  EXPECT_EQ(motor_counters.bytes_written, motor_out.size());

  const auto parsed = drivers::parse_capture(out.str());
  ASSERT_TRUE(parsed.ok()) << parsed.error->line << ": " << parsed.error->message;
  EXPECT_EQ(joined(parsed.capture, CapturePort::val, CaptureDirection::rx), val_in);
  EXPECT_EQ(joined(parsed.capture, CapturePort::motor, CaptureDirection::rx), motor_in);
  EXPECT_EQ(joined(parsed.capture, CapturePort::motor, CaptureDirection::tx), motor_out);
  EXPECT_EQ(joined(parsed.capture, CapturePort::val, CaptureDirection::tx), "");
  double previous = 0;
  for (const auto& r : parsed.capture.records) {
    EXPECT_GE(r.t_s, previous);  // the parser checks this too; here it is the recorder's duty
    EXPECT_LE(r.t_s, elapsed_s + 1e-6);
    previous = r.t_s;
  }
  EXPECT_EQ(recorder->errors(), 0U);
}

}  // namespace
}  // namespace gazed::serial
