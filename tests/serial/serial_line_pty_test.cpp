// SerialLine over ptys: bytes both ways, termios applied, the device vanishing and coming back
// through the symlink swap, writes refused while closed, bounded reads and writes, stalls.
//
// Every wait is for a condition with a generous timeout (kPatience); no test asserts on how long
// something took.

#include "gazed/serial/clock.hpp"
#include "gazed/serial/pty.hpp"
#include "gazed/serial/serial_line.hpp"
#include "gazed/serial/testing/pty_harness.hpp"

#include <boost/asio/steady_timer.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

namespace gazed::serial {
namespace {

using namespace std::chrono_literals;
using namespace testing;  // the pty harness (gazed::serial::testing)
using Kind = StreamEvent::Kind;

class PtyLine : public ::testing::Test {
 protected:
  void SetUp() override { device.plug(); }

  void TearDown() override {
    loop.call([this] { line.reset(); });
    loop.call([] {});  // let the aborted completions of the closed line run
  }

  SerialLineOptions options() const {
    SerialLineOptions o;
    o.name = "val";
    o.path = device.link();
    o.reopen_initial = 5ms;
    o.reopen_max = 40ms;
    return o;
  }

  void make_line(const SerialLineOptions& o, const Clock& clock) {
    loop.call([&] {
      line = std::make_unique<SerialLine>(loop.io(), o, clock);
      line->set_handlers(probe.handlers());
    });
  }
  void make_line(const SerialLineOptions& o) { make_line(o, steady); }

  std::error_code start() {
    return loop.call([this] { return line->start(); });
  }
  WriteResult write(std::string bytes) {
    return loop.call([this, b = std::move(bytes)] { return line->write(b); });
  }
  StreamCounters counters() {
    return loop.call([this] { return line->counters(); });
  }
  bool is_open() {
    return loop.call([this] { return line->is_open(); });
  }

  TempDir dir;
  PtyDevice device{dir.file("val")};
  SteadyClock steady;
  LoopThread loop;
  StreamProbe probe;
  std::unique_ptr<SerialLine> line;
};

TEST_F(PtyLine, BytesFlowBothWays) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));

  const std::string frame = "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n";
  ASSERT_TRUE(write_all(device.master_fd(), frame));
  ASSERT_TRUE(probe.wait_for_bytes(frame.size()));
  EXPECT_EQ(probe.snapshot().bytes, frame);

  // Bytes outside ASCII and NUL cross unchanged (raw mode: no CR/LF translation, no echo).
  const std::string binary("VL -5.730\r\0\xff\x11\x13\n", 15);
  EXPECT_EQ(write(binary), WriteResult::queued);
  EXPECT_EQ(read_exactly(device.master_fd(), binary.size()), binary);

  const auto c = counters();
  EXPECT_EQ(c.bytes_read, frame.size());
  EXPECT_EQ(c.bytes_written, binary.size());
  EXPECT_EQ(c.writes_queued, 1U);
  EXPECT_EQ(c.opens, 1U);
  EXPECT_EQ(c.write_queue_bytes, 0U);
  EXPECT_EQ(probe.snapshot().count(Kind::open_failed), 0U);
}

TEST_F(PtyLine, TermiosIsAppliedToTheSlave) {
  auto o = options();
  o.exclusive = false;  // the test opens the slave itself to read the settings back
  o.settings.baud = 115200;
  make_line(o);
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));

  termios tio{};
  std::error_code ec;
  ASSERT_TRUE(testing::read_termios(device.slave_path(), tio, ec)) << ec.message();
  EXPECT_EQ(cfgetospeed(&tio), B115200);
  EXPECT_EQ(cfgetispeed(&tio), B115200);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0U);
  EXPECT_NE(tio.c_cflag & (CLOCAL | CREAD), 0U);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ECHONL | ISIG | IEXTEN), 0U);  // raw
  EXPECT_EQ(tio.c_oflag & OPOST, 0U);
  EXPECT_EQ(tio.c_iflag & (ICRNL | INLCR | IGNCR | IXON | IXOFF | ISTRIP), 0U);
  EXPECT_EQ(tio.c_cc[VMIN], 1);
  EXPECT_EQ(tio.c_cc[VTIME], 0);
  EXPECT_EQ(o.settings, (SerialSettings{.baud = 115200}));
  // The pty master sees the slave's termios too (Linux): the second witness.
  termios via_master{};
  ASSERT_EQ(::tcgetattr(device.master_fd(), &via_master), 0);
  EXPECT_EQ(cfgetospeed(&via_master), B115200);
}

TEST_F(PtyLine, StopBitsAndFlowControlReachTheSlave) {
  auto o = options();
  o.exclusive = false;
  o.settings = {.baud = 19200, .data_bits = 8, .parity = Parity::none, .stop_bits = 2,
                .flow_control = FlowControl::rtscts};
  make_line(o);
  ASSERT_EQ(start(), std::error_code());
  termios tio{};
  std::error_code ec;
  ASSERT_TRUE(testing::read_termios(device.slave_path(), tio, ec)) << ec.message();
  EXPECT_EQ(cfgetospeed(&tio), B19200);
  EXPECT_NE(tio.c_cflag & CSTOPB, 0U);
  EXPECT_NE(tio.c_cflag & CRTSCTS, 0U);
  EXPECT_EQ(tio.c_iflag & (IXON | IXOFF), 0U);
}

TEST_F(PtyLine, XonXoffReachesTheSlave) {
  auto o = options();
  o.exclusive = false;
  o.settings.flow_control = FlowControl::xonxoff;
  make_line(o);
  ASSERT_EQ(start(), std::error_code());
  termios tio{};
  std::error_code ec;
  ASSERT_TRUE(testing::read_termios(device.slave_path(), tio, ec)) << ec.message();
  EXPECT_EQ(tio.c_iflag & (IXON | IXOFF), static_cast<tcflag_t>(IXON | IXOFF));
  EXPECT_EQ(tio.c_cflag & CRTSCTS, 0U);
}

// What a pty keeps of 7E1 depends on the kernel (Linux 6.x forces CS8 and no parity on ptys).
// Asked for directly here, beside the line: whatever the pty drops, the line must refuse to
// run with, naming the fields, rather than run with settings it did not ask for.
TEST_F(PtyLine, SettingsTheDeviceDoesNotTakeAreReported) {
  bool keeps_7e1 = false;
  {
    Pty probe_pty = Pty::open();
    const int fd = ::open(probe_pty.slave_path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    ASSERT_GE(fd, 0);
    termios t{};
    ASSERT_EQ(::tcgetattr(fd, &t), 0);
    cfmakeraw(&t);
    t.c_cflag = (t.c_cflag & ~static_cast<tcflag_t>(CSIZE)) | CS7 | PARENB;
    ASSERT_EQ(::tcsetattr(fd, TCSANOW, &t), 0) << std::strerror(errno);
    termios back{};
    ASSERT_EQ(::tcgetattr(fd, &back), 0);
    keeps_7e1 = (back.c_cflag & CSIZE) == CS7 && (back.c_cflag & PARENB) != 0;
    ::close(fd);
  }
  auto o = options();
  o.exclusive = false;
  o.settings.data_bits = 7;
  o.settings.parity = Parity::even;
  make_line(o);
  const auto ec = start();
  if (keeps_7e1) {
    EXPECT_EQ(ec, std::error_code());
    termios tio{};
    std::error_code read_ec;
    ASSERT_TRUE(testing::read_termios(device.slave_path(), tio, read_ec)) << read_ec.message();
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS7));
    EXPECT_EQ(tio.c_cflag & (PARENB | PARODD), static_cast<tcflag_t>(PARENB));
  } else {
    EXPECT_EQ(ec, std::make_error_code(std::errc::invalid_argument));
    const auto s = probe.snapshot();
    // The first attempt, and any retry made before the snapshot, fail the same way.
    ASSERT_GE(s.count(Kind::open_failed), 1U);
    EXPECT_EQ(s.count(Kind::opened), 0U);
    const auto& m = s.events.at(0).message;
    EXPECT_NE(m.find("device did not take the settings"), std::string::npos) << m;
    EXPECT_NE(m.find("data_bits: asked 7, device has 8"), std::string::npos) << m;
    EXPECT_NE(m.find("parity: asked even, device has none"), std::string::npos) << m;
    EXPECT_FALSE(is_open());
  }
}

TEST_F(PtyLine, ExclusiveModeIsSet) {
  make_line(options());  // exclusive by default
  ASSERT_EQ(start(), std::error_code());
  const int fd = ::open(device.slave_path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (::geteuid() != 0) {
    // tty_ioctl(4): after TIOCEXCL, open() fails with EBUSY except for root.
    EXPECT_LT(fd, 0);
    EXPECT_EQ(errno, EBUSY);
  } else {
    ASSERT_GE(fd, 0);
    int exclusive = 0;
    ASSERT_EQ(::ioctl(fd, TIOCGEXCL, &exclusive), 0);
    EXPECT_NE(exclusive, 0);
  }
  if (fd >= 0) ::close(fd);
}

TEST_F(PtyLine, ChunksAreStampedByTheInjectedClockAtReadCompletion) {
  ManualClock clock(Clock::time_point{100s});
  make_line(options(), clock);
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));

  ASSERT_TRUE(write_all(device.master_fd(), "a"));
  ASSERT_TRUE(probe.wait_for_bytes(1));
  clock.set(Clock::time_point{250s});
  ASSERT_TRUE(write_all(device.master_fd(), "b"));
  ASSERT_TRUE(probe.wait_for_bytes(2));
  const auto s = probe.snapshot();
  ASSERT_EQ(s.chunks.size(), 2U);
  EXPECT_EQ(s.chunks[0].t, Clock::time_point{100s});
  EXPECT_EQ(s.chunks[1].t, Clock::time_point{250s});
}

TEST_F(PtyLine, SteadyStampsLieBetweenTheWriteAndItsDelivery) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));
  const auto before = std::chrono::steady_clock::now();
  ASSERT_TRUE(write_all(device.master_fd(), "x"));
  ASSERT_TRUE(probe.wait_for_bytes(1));
  const auto after = std::chrono::steady_clock::now();
  const auto t = probe.snapshot().chunks.at(0).t;
  EXPECT_LE(before.time_since_epoch(), t.time_since_epoch());
  EXPECT_LE(t.time_since_epoch(), after.time_since_epoch());
}

// The device vanishes (master closed: the slave is hung up and reads end of file, or EIO on
// kernels that report TTY_OTHER_CLOSED first), the line reports it and closes;
// writes are refused; the device returns at the same path (the symlink swapped to a new pty);
// the line reopens by itself and data flows again. Twenty times in a row.
TEST_F(PtyLine, VanishedDeviceIsReopenedThroughTheSymlinkTwentyTimes) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));
  constexpr int kCycles = 20;
  std::size_t received = 0;
  for (int i = 1; i <= kCycles; ++i) {
    SCOPED_TRACE("cycle " + std::to_string(i));
    device.unplug();
    ASSERT_TRUE(probe.wait_for_events(Kind::closed, static_cast<std::size_t>(i)));
    const auto closed = probe.snapshot().events;
    const StreamEvent* last_close = nullptr;
    for (const auto& e : closed) {
      if (e.kind == Kind::closed) last_close = &e;
    }
    ASSERT_NE(last_close, nullptr);
    if (last_close->reason == CloseReason::read_error) {
      EXPECT_EQ(last_close->error, std::error_code(EIO, std::system_category()));
    } else {
      EXPECT_EQ(last_close->reason, CloseReason::end_of_file);
      EXPECT_EQ(last_close->error, std::error_code());
    }
    EXPECT_NE(last_close->message.find("val: " + device.link() + ": read: "), std::string::npos)
        << last_close->message;
    EXPECT_EQ(last_close->retry_in, 5ms);
    EXPECT_FALSE(is_open());
    EXPECT_EQ(write("VT 0.000\r"), WriteResult::refused_closed);

    device.plug();
    ASSERT_TRUE(probe.wait_for_events(Kind::opened, static_cast<std::size_t>(i) + 1));
    EXPECT_TRUE(is_open());

    const std::string in = "C " + std::to_string(i) + ".0 0 0 0 0 0\r\n";
    ASSERT_TRUE(write_all(device.master_fd(), in));
    received += in.size();
    ASSERT_TRUE(probe.wait_for_bytes(received));
    EXPECT_EQ(probe.snapshot().bytes.substr(received - in.size()), in);
    const std::string out = "VL " + std::to_string(i) + ".000\r";
    EXPECT_EQ(write(out), WriteResult::queued);
    EXPECT_EQ(read_exactly(device.master_fd(), out.size()), out);
  }
  const auto c = counters();
  EXPECT_EQ(c.device_losses, static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(c.opens, static_cast<std::uint64_t>(kCycles) + 1);
  EXPECT_EQ(c.writes_refused_closed, static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(c.writes_queued, static_cast<std::uint64_t>(kCycles));
}

// While the device is away, every attempt fails (the link dangles: ENOENT) and the delay
// doubles from reopen_initial up to reopen_max; once the device is back it resets.
TEST_F(PtyLine, ReopenBacksOffExponentiallyAndResets) {
  auto o = options();
  o.reopen_initial = 2ms;
  o.reopen_max = 16ms;
  make_line(o);
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));
  device.unplug();
  constexpr std::size_t kFailures = 7;
  ASSERT_TRUE(probe.wait_for_events(Kind::open_failed, kFailures));
  device.plug();
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 2));

  const auto s = probe.snapshot();
  // Expected delays: 2 ms after the loss, then 4, 8, 16, 16, ... (doubling, capped at 16 ms).
  std::chrono::milliseconds expected = o.reopen_initial;
  unsigned attempt = 0;
  bool seen_close = false;
  for (const auto& e : s.events) {
    if (e.kind == Kind::closed) {
      seen_close = true;
      EXPECT_EQ(e.retry_in, o.reopen_initial);
      expected = std::min(o.reopen_initial * 2, o.reopen_max);
    } else if (e.kind == Kind::open_failed && seen_close) {
      ++attempt;
      EXPECT_EQ(e.attempt, attempt);
      EXPECT_EQ(e.retry_in, expected) << "attempt " << attempt;
      EXPECT_EQ(e.error, std::error_code(ENOENT, std::system_category()));
      EXPECT_NE(e.message.find(device.link()), std::string::npos) << e.message;
      expected = std::min(expected * 2, o.reopen_max);
    }
  }
  EXPECT_GE(attempt, kFailures);

  // A second loss starts again from reopen_initial.
  device.unplug();
  ASSERT_TRUE(probe.wait_for_events(Kind::closed, 2));
  device.plug();
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 3));
  const auto after = probe.snapshot();
  std::size_t open_failed_after_second_loss = 0;
  std::size_t closes = 0;
  for (const auto& e : after.events) {
    if (e.kind == Kind::closed && ++closes == 2) {
      EXPECT_EQ(e.retry_in, o.reopen_initial);
    }
    if (e.kind == Kind::open_failed && closes == 2) {
      ++open_failed_after_second_loss;
      EXPECT_EQ(e.attempt, open_failed_after_second_loss);
    }
  }
}

TEST_F(PtyLine, WritesWhileClosedAreRefusedAndCountedNeverQueued) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));
  device.unplug();
  ASSERT_TRUE(probe.wait_for_events(Kind::closed, 1));
  for (int i = 0; i < 50; ++i) EXPECT_EQ(write("VR 9.000\r"), WriteResult::refused_closed);
  auto c = counters();
  EXPECT_EQ(c.writes_refused_closed, 50U);
  EXPECT_EQ(c.writes_queued, 0U);
  EXPECT_EQ(c.write_queue_bytes, 0U);
  device.plug();
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 2));
  // Nothing refused while closed shows up after the reopen.
  EXPECT_EQ(write("S\r"), WriteResult::queued);
  EXPECT_EQ(read_exactly(device.master_fd(), 2), "S\r");
  EXPECT_EQ(testing::read_for(device.master_fd(), 50ms), "");
}

TEST_F(PtyLine, AFloodOfInputIsDeliveredInBoundedChunks) {
  auto o = options();
  o.read_buffer_bytes = 256;
  make_line(o);
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));

  std::string flood(1 << 20, '\0');  // 1 MiB, a pattern that shows reordering or loss
  for (std::size_t i = 0; i < flood.size(); ++i) {
    flood[i] = static_cast<char>((i * 7 + i / 251) & 0xff);
  }
  ASSERT_TRUE(write_all(device.master_fd(), flood, 20s));
  ASSERT_TRUE(probe.wait_for_bytes(flood.size(), 20s));
  const auto s = probe.snapshot();
  EXPECT_TRUE(s.bytes == flood);
  std::size_t largest = 0;
  for (const auto& ch : s.chunks) largest = std::max(largest, ch.size);
  EXPECT_LE(largest, 256U);
  EXPECT_GE(s.chunks.size(), flood.size() / 256);
  const auto c = counters();
  EXPECT_EQ(c.bytes_read, flood.size());
  EXPECT_LE(c.largest_read_chunk, 256U);
}

// The master reads nothing: the kernel's pty buffer fills, the write in flight stalls, the queue
// behind it reaches its bound and further writes are refused. Everything accepted arrives, in
// order, once the master drains.
TEST_F(PtyLine, TheWriteQueueBoundIsHonoured) {
  auto o = options();
  o.write_queue_bytes = 1024;
  make_line(o);
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));

  std::string accepted;
  std::size_t refused = 0;
  for (int i = 0; i < 20000 && refused < 5; ++i) {
    char chunk[101];
    std::snprintf(chunk, sizeof chunk, "%099d\n", i);  // 100 bytes, numbered
    const std::string bytes(chunk, 100);
    const auto r = write(bytes);
    if (r == WriteResult::queued) {
      accepted += bytes;
    } else {
      EXPECT_EQ(r, WriteResult::refused_full);
      ++refused;
    }
  }
  ASSERT_EQ(refused, 5U) << "the queue never filled";
  auto c = counters();
  EXPECT_LE(c.write_queue_peak_bytes, 1024U);
  EXPECT_GT(c.write_queue_bytes, 1024U - 100U);  // full: no room for another 100 bytes
  EXPECT_EQ(c.writes_refused_full, 5U);
  EXPECT_GT(accepted.size(), 1024U);  // the kernel took some before the stall

  const std::string drained = read_exactly(device.master_fd(), accepted.size(), 20s);
  EXPECT_EQ(drained.size(), accepted.size());
  EXPECT_TRUE(drained == accepted);
  // The last completion is counted once the loop has run it.
  EXPECT_TRUE(testing::eventually([&] { return counters().write_queue_bytes == 0; }));
  c = counters();
  EXPECT_EQ(c.write_queue_bytes, 0U);
  EXPECT_EQ(c.bytes_written, accepted.size());
  EXPECT_EQ(write("K"), WriteResult::queued);
}

// No byte comes for a while: the loop keeps running (a periodic timer ticks, writes go out),
// and when bytes come again they are delivered.
TEST_F(PtyLine, AStallBlocksNothing) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));

  std::atomic<int> ticks{0};
  boost::asio::steady_timer timer(loop.io());
  const auto period = 5ms;
  std::function<void(const boost::system::error_code&)> tick;
  tick = [&](const boost::system::error_code& ec) {
    if (ec) return;
    ++ticks;
    timer.expires_at(timer.expiry() + period);  // no drift (Asio's periodic-timer idiom)
    timer.async_wait(tick);
  };
  loop.call([&] {
    timer.expires_after(period);
    timer.async_wait(tick);
  });

  // The stall: nothing on the line while the timer ticks 20 times (about 100 ms).
  EXPECT_TRUE(testing::eventually([&] { return ticks >= 20; }));
  EXPECT_EQ(probe.snapshot().bytes, "");
  EXPECT_EQ(write("Q\r"), WriteResult::queued);
  EXPECT_EQ(read_exactly(device.master_fd(), 2), "Q\r");

  ASSERT_TRUE(write_all(device.master_fd(), "Q OK 8\r\n"));
  ASSERT_TRUE(probe.wait_for_bytes(8));
  EXPECT_EQ(probe.snapshot().bytes, "Q OK 8\r\n");
  EXPECT_TRUE(is_open());
  loop.call([&] { timer.cancel(); });
  loop.call([] {});
}

TEST_F(PtyLine, StopIsFinalAndSilent) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));
  loop.call([this] { line->stop(); });
  auto s = probe.snapshot();
  ASSERT_EQ(s.count(Kind::closed), 1U);
  EXPECT_EQ(s.events.back().reason, CloseReason::stopped);
  EXPECT_EQ(write("S\r"), WriteResult::refused_closed);
  EXPECT_EQ(start(), std::make_error_code(std::errc::operation_canceled));
  // Nothing after stop: bytes from the device, its loss, its return.
  (void)write_all(device.master_fd(), "C 1 2 3 4 5 6\r\n");
  device.unplug();
  device.plug();
  loop.call([] {});
  std::this_thread::sleep_for(50ms);  // give a wrong reopen (5 ms backoff) the chance to show
  s = probe.snapshot();
  EXPECT_EQ(s.events.size(), 2U);
  EXPECT_EQ(s.bytes, "");
}

TEST_F(PtyLine, AHandlerMayStopTheLineFromInsideARead) {
  loop.call([&] {
    line = std::make_unique<SerialLine>(loop.io(), options(), steady);
    line->set_handlers(
        probe.handlers([this](Clock::time_point, std::string_view) { line->stop(); }));
  });
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(write_all(device.master_fd(), "first"));
  ASSERT_TRUE(probe.wait_for_events(Kind::closed, 1));
  (void)write_all(device.master_fd(), "second");
  loop.call([] {});
  const auto s = probe.snapshot();
  EXPECT_EQ(s.bytes.rfind("first", 0), 0U);
  EXPECT_EQ(s.bytes.find("second"), std::string::npos);
  EXPECT_EQ(s.events.back().reason, CloseReason::stopped);
}

TEST_F(PtyLine, DestroyingAnOpenLineWhileTheLoopRunsIsSafe) {
  make_line(options());
  ASSERT_EQ(start(), std::error_code());
  ASSERT_TRUE(probe.wait_for_events(Kind::opened, 1));
  EXPECT_EQ(write(std::string(512, 'w')), WriteResult::queued);
  loop.call([this] { line.reset(); });  // read and maybe a write pending
  (void)write_all(device.master_fd(), "late bytes");
  device.unplug();
  loop.call([] {});
  const auto s = probe.snapshot();
  EXPECT_EQ(s.count(Kind::closed), 0U);  // the destructor is silent
  EXPECT_EQ(s.bytes, "");
}

}  // namespace
}  // namespace gazed::serial
