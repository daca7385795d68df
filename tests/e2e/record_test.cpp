// gazesim serve --record: the capture of what the simulator served (PtyServer on real ptys)
// parses as gazecap 1 and holds, byte for byte, the frames the world sent, in the daemon's
// directions (rx: to the daemon). The frames are checked against a twin DeviceWorld of the same
// configuration: robotalk frames depend on the scenario and the seed only.
#include "gazed/drivers/capture.hpp"
#include "gazed/drivers/robotalk.hpp"
#include "gazed/sim/pty_server.hpp"
#include "gazed/sim/wire_format.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace gazed::sim {
namespace {

int open_raw(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fd;
  termios t{};
  ::tcgetattr(fd, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(fd, TCSANOW, &t);
  return fd;
}

/// Reads what is there (the test only needs the slave's input drained).
void drain(int fd) {
  char buf[4096];
  while (::read(fd, buf, sizeof buf) > 0) {
  }
}

TEST(SimRecord, TheCaptureParsesAndItsValRecordsAreTheFramesTheWorldSent) {
  char tmpl[] = "/tmp/gazesim-record-XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  PtyServerConfig c;
  c.dir = dir + "/dev";
  c.world.scenario = "circle";
  c.world.seed = 11;
  c.record_path = dir + "/served.gazecap";
  c.record_header = {{"tool", "gazesim serve"}, {"scenario", "circle"}, {"seed", "11"}};
  {
    PtyServer server(c);
    const int val = open_raw(server.val_path());
    const int motor = open_raw(server.motor_path());
    ASSERT_GE(val, 0);
    ASSERT_GE(motor, 0);
    server.start();
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(1200);
    bool asked = false;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p[2] = {{val, POLLIN, 0}, {motor, POLLIN, 0}};
      ::poll(p, 2, 10);
      drain(val);
      drain(motor);
      if (!asked && server.world_time_s() > 0.5) {
        ASSERT_EQ(::write(motor, "Q\r", 2), 2);
        asked = true;
      }
    }
    server.stop();
    EXPECT_EQ(server.record_error(), "");
    ::close(val);
    ::close(motor);
  }
  std::ifstream in(c.record_path);
  std::stringstream text;
  text << in.rdbuf();
  const drivers::CaptureParse parsed = drivers::parse_capture(text.str());
  ASSERT_TRUE(parsed.ok()) << parsed.error->line << ": " << parsed.error->message;
  EXPECT_EQ(parsed.capture.header.at(0), (drivers::CaptureHeader{"tool", "gazesim serve"}));

  std::string val_rx, motor_rx, motor_tx;
  double last_val_t = 0;
  std::vector<double> val_stamps;
  for (const auto& r : parsed.capture.records) {
    if (r.port == drivers::CapturePort::val) {
      EXPECT_EQ(r.dir, drivers::CaptureDirection::rx) << "nothing was written to VAL";
      val_rx += r.bytes;
      last_val_t = r.t_s;
      val_stamps.push_back(r.t_s);
    } else {
      (r.dir == drivers::CaptureDirection::rx ? motor_rx : motor_tx) += r.bytes;
    }
  }
  // The host's query as the controller read it, and the controller's answer (PROTOCOLS.md:
  // Q <OK|FAULT> <free>, an empty buffer of 8 once the Q itself executed).
  EXPECT_EQ(motor_tx, "Q\r");
  EXPECT_EQ(motor_rx, "Q OK 8\r\n");

  // The twin world's frames up to the last recorded one: 1.2 s at ~40 ms a frame.
  DeviceWorld twin(c.world, 0.0);
  twin.advance(last_val_t);
  std::string sent;
  std::vector<double> sent_at;
  for (const Delivery& d : twin.take_val()) {
    sent += d.bytes;
    sent_at.push_back(d.t_s);
  }
  ASSERT_GT(val_stamps.size(), 20u);
  // Byte for byte the same; the recording may lag the world by the loop's pass (its records are
  // stamped when written, at or after the frame's last byte, in the same world time).
  ASSERT_LE(val_rx.size(), sent.size());
  EXPECT_EQ(val_rx, sent.substr(0, val_rx.size()));
  EXPECT_GE(val_rx.size() + 200, sent.size()) << "at most the frames of the last ~0.2 s may be missing";
  for (std::size_t i = 0; i < std::min(val_stamps.size(), sent_at.size()); ++i) {
    EXPECT_GE(val_stamps[i] + 1e-6, sent_at[i]) << "record " << i << " stamped before the world sent it";
    EXPECT_LE(val_stamps[i], sent_at[i] + 0.5) << "record " << i;
  }

  // Decoded with the daemon's codec: the frames the world sent, as numbers.
  drivers::RobotalkDecoder decoder;
  std::vector<drivers::ValSample> decoded;
  decoder.feed(val_rx, [&](const drivers::ValSample& s) { decoded.push_back(s); });
  std::vector<std::array<double, 6>> expected;
  std::size_t start = 0;
  for (std::size_t end = sent.find('\n'); end != std::string::npos && end < val_rx.size(); end = sent.find('\n', start)) {
    const auto v = parse_val_location(ValProtocol::robotalk, std::string_view(sent).substr(start, end + 1 - start));
    ASSERT_TRUE(v.has_value()) << sent.substr(start, end + 1 - start);
    expected.push_back(*v);
    start = end + 1;
  }
  // The decoder drops the first line (bytes before the first LF at start-up: PROTOCOLS.md).
  ASSERT_EQ(decoded.size() + 1, expected.size());
  for (std::size_t i = 0; i < decoded.size(); ++i)
    for (std::size_t k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(decoded[i].values[k], expected[i + 1][k]) << i << " " << k;
  EXPECT_EQ(decoder.rejections().total(), 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gazed::sim
