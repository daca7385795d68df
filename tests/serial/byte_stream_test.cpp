// The stream hooks (counters, recorder, handlers), the clocks, and a SerialLine that has no
// device to open: construction errors, open failures with backoff, writes refused while closed.

#include "gazed/serial/byte_stream.hpp"
#include "gazed/serial/clock.hpp"
#include "gazed/serial/serial_line.hpp"

#include <utility>  // before Asio (Boost 1.74 with C++20)

#include <boost/asio/io_context.hpp>

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace gazed::serial {
namespace {

using namespace std::chrono_literals;

struct Logged {
  std::string who;  // "recorder" or "handler"
  Clock::time_point t;
  std::string port;
  Direction dir = Direction::rx;
  std::string bytes;
};

class LogRecorder final : public ChunkRecorder {
 public:
  explicit LogRecorder(std::vector<Logged>& log) : log_(log) {}
  void on_chunk(Clock::time_point t, std::string_view port, Direction dir,
                std::string_view bytes) override {
    log_.push_back({"recorder", t, std::string(port), dir, std::string(bytes)});
  }

 private:
  std::vector<Logged>& log_;
};

TEST(StreamHooks, ReadChunksAreCountedRecordedThenHandedOn) {
  std::vector<Logged> log;
  StreamHooks hooks("val");
  hooks.set_recorder(std::make_shared<LogRecorder>(log));
  hooks.set_handlers({.on_read =
                          [&](Clock::time_point t, std::string_view bytes) {
                            log.push_back({"handler", t, "", Direction::rx, std::string(bytes)});
                          },
                      .on_event = {}});
  const Clock::time_point t1{1500ms};
  const Clock::time_point t2{1600ms};
  hooks.received(t1, "C 1300.0");
  hooks.received(t2, std::string_view("\0\r\n", 3));
  hooks.sent(t2, "L\r");

  ASSERT_EQ(log.size(), 5U);
  EXPECT_EQ(log[0].who, "recorder");
  EXPECT_EQ(log[0].port, "val");
  EXPECT_EQ(log[0].dir, Direction::rx);
  EXPECT_EQ(log[0].t, t1);
  EXPECT_EQ(log[1].who, "handler");
  EXPECT_EQ(log[1].bytes, "C 1300.0");
  EXPECT_EQ(log[2].bytes, std::string("\0\r\n", 3));  // NUL passes through
  EXPECT_EQ(log[3].who, "handler");
  EXPECT_EQ(log[4].who, "recorder");  // written chunks go to the recorder only
  EXPECT_EQ(log[4].dir, Direction::tx);
  EXPECT_EQ(log[4].bytes, "L\r");
  EXPECT_EQ(log[4].t, t2);

  EXPECT_EQ(hooks.counters.chunks_read, 2U);
  EXPECT_EQ(hooks.counters.bytes_read, 11U);
  EXPECT_EQ(hooks.counters.largest_read_chunk, 8U);
  EXPECT_EQ(hooks.counters.chunks_written, 1U);
  EXPECT_EQ(hooks.counters.bytes_written, 2U);
}

TEST(StreamHooks, NoRecorderNoHandlersIsFine) {
  StreamHooks hooks("motor");
  hooks.received(Clock::time_point{}, "K\r\n");
  hooks.sent(Clock::time_point{}, "S\r");
  hooks.event(StreamEvent{});
  EXPECT_EQ(hooks.counters.bytes_read, 3U);
  EXPECT_EQ(hooks.counters.bytes_written, 2U);
}

TEST(Clocks, ManualClockMovesOnlyWhenTold) {
  ManualClock clock(Clock::time_point{10s});
  EXPECT_EQ(clock.now(), Clock::time_point{10s});
  EXPECT_EQ(clock.now(), Clock::time_point{10s});
  clock.advance(250ms);
  EXPECT_EQ(clock.now(), Clock::time_point{10250ms});
  clock.set(Clock::time_point{20s});
  EXPECT_EQ(clock.now(), Clock::time_point{20s});
}

TEST(Clocks, SteadyClockFollowsStdSteadyClock) {
  SteadyClock clock;
  const auto before = std::chrono::steady_clock::now();
  const auto t = clock.now();
  const auto after = std::chrono::steady_clock::now();
  EXPECT_LE(before.time_since_epoch(), t.time_since_epoch());
  EXPECT_LE(t.time_since_epoch(), after.time_since_epoch());
}

TEST(SerialLineWithoutDevice, BadOptionsThrowNamingTheProblem) {
  boost::asio::io_context io;
  SteadyClock clock;
  SerialLineOptions options;
  options.name = "val";
  options.path = "/dev/null";
  options.settings.baud = 9601;
  try {
    SerialLine line(io, options, clock);
    FAIL() << "constructed with baud 9601";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("serial line val: baud: 9601"), std::string::npos)
        << e.what();
  }
}

TEST(SerialLineWithoutDevice, MissingDeviceFailsToOpenRetriesAndRefusesWrites) {
  boost::asio::io_context io;
  SteadyClock clock;
  SerialLineOptions options;
  options.name = "val";
  options.path = "/nonexistent/gazed-serial-test/val";
  options.reopen_initial = 1ms;
  options.reopen_max = 4ms;
  SerialLine line(io, options, clock);
  std::vector<StreamEvent> events;
  line.set_handlers(
      {.on_read = {}, .on_event = [&](const StreamEvent& e) { events.push_back(e); }});

  const auto ec = line.start();
  EXPECT_EQ(ec, std::error_code(ENOENT, std::system_category()));
  EXPECT_FALSE(line.is_open());
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, StreamEvent::Kind::open_failed);
  EXPECT_EQ(events[0].attempt, 1U);
  EXPECT_EQ(events[0].retry_in, 1ms);
  EXPECT_NE(events[0].message.find("val: /nonexistent/gazed-serial-test/val: open: "),
            std::string::npos)
      << events[0].message;

  EXPECT_EQ(line.write("VL 1.000\r"), WriteResult::refused_closed);
  EXPECT_EQ(line.write("VR 1.000\r"), WriteResult::refused_closed);

  // Let it retry three more times: delays 2, 4, then capped at 4 ms.
  while (events.size() < 4) io.run_one();
  ASSERT_EQ(events.size(), 4U);
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_EQ(events[i].kind, StreamEvent::Kind::open_failed);
    EXPECT_EQ(events[i].attempt, i + 1);
  }
  EXPECT_EQ(events[1].retry_in, 2ms);
  EXPECT_EQ(events[2].retry_in, 4ms);
  EXPECT_EQ(events[3].retry_in, 4ms);

  const auto c = line.counters();
  EXPECT_EQ(c.open_failures, 4U);
  EXPECT_EQ(c.opens, 0U);
  EXPECT_EQ(c.writes_refused_closed, 2U);
  EXPECT_EQ(c.writes_queued, 0U);

  line.stop();  // not open: no closed event
  EXPECT_EQ(events.size(), 4U);
  EXPECT_EQ(line.start(), std::make_error_code(std::errc::operation_canceled));
  io.run_for(20ms);  // the cancelled timer must not reopen or call back
  EXPECT_EQ(events.size(), 4U);
}

TEST(SerialLineWithoutDevice, AFileThatIsNotATerminalIsRefused) {
  char path[] = "/tmp/gazed-serial-notatty-XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  ::close(fd);
  boost::asio::io_context io;
  SteadyClock clock;
  SerialLineOptions options;
  options.name = "motor";
  options.path = path;
  SerialLine line(io, options, clock);
  std::vector<StreamEvent> events;
  line.set_handlers(
      {.on_read = {}, .on_event = [&](const StreamEvent& e) { events.push_back(e); }});
  EXPECT_EQ(line.start(), std::error_code(ENOTTY, std::system_category()));
  ASSERT_EQ(events.size(), 1U);
  EXPECT_NE(events[0].message.find("not a terminal"), std::string::npos) << events[0].message;
  line.stop();
  ::unlink(path);
}

}  // namespace
}  // namespace gazed::serial
