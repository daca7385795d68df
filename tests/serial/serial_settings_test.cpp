// SerialSettings: the baud table, validation, and the termios flags each setting produces.
// Expectations come from termios(3) (the B-constants and the flag meanings), not from the code.

#include "gazed/serial/serial_settings.hpp"
#include "gazed/serial/serial_line.hpp"

#include <gtest/gtest.h>

#include <termios.h>
#include <algorithm>
#include <string>
#include <vector>

namespace gazed::serial {
namespace {

bool mentions(const std::vector<std::string>& errors, const std::string& what) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const std::string& e) { return e.find(what) != std::string::npos; });
}

// termios(3), Linux: every B-constant from B50 to B4000000 with its rate.
struct Rate {
  unsigned baud;
  speed_t constant;
};
const std::vector<Rate> kLinuxRates = {
    {50, B50},           {75, B75},           {110, B110},         {134, B134},
    {150, B150},         {200, B200},         {300, B300},         {600, B600},
    {1200, B1200},       {1800, B1800},       {2400, B2400},       {4800, B4800},
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {2500000, B2500000}, {3000000, B3000000},
    {3500000, B3500000}, {4000000, B4000000},
};

TEST(BaudTable, EveryStandardRateMapsToItsConstantAndBack) {
  for (const auto& r : kLinuxRates) {
    SCOPED_TRACE(r.baud);
    const auto c = baud_constant(r.baud);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(*c, r.constant);
    EXPECT_EQ(baud_from_constant(r.constant), r.baud);
    EXPECT_TRUE(validate(SerialSettings{.baud = r.baud}).empty());
  }
}

TEST(BaudTable, NonStandardRatesAndHangUpAreRefused) {
  for (unsigned baud : {0U, 1U, 49U, 9601U, 14400U, 28800U, 250000U, 4000001U, 10000000U}) {
    SCOPED_TRACE(baud);
    EXPECT_FALSE(baud_constant(baud).has_value());
    const auto errors = validate(SerialSettings{.baud = baud});
    ASSERT_EQ(errors.size(), 1U);
    EXPECT_TRUE(mentions(errors, "baud: " + std::to_string(baud)));
  }
  EXPECT_FALSE(baud_from_constant(B0).has_value());
}

TEST(SettingsValidation, NamesEveryBadField) {
  EXPECT_TRUE(validate(SerialSettings{}).empty());
  SerialSettings bad;
  bad.baud = 12345;
  bad.data_bits = 9;
  bad.stop_bits = 3;
  bad.parity = static_cast<Parity>(7);
  bad.flow_control = static_cast<FlowControl>(9);
  const auto errors = validate(bad);
  EXPECT_EQ(errors.size(), 5U);
  EXPECT_TRUE(mentions(errors, "baud: 12345"));
  EXPECT_TRUE(mentions(errors, "data_bits: 9"));
  EXPECT_TRUE(mentions(errors, "stop_bits: 3"));
  EXPECT_TRUE(mentions(errors, "parity"));
  EXPECT_TRUE(mentions(errors, "flow_control"));
  EXPECT_TRUE(mentions(validate(SerialSettings{.data_bits = 4}), "data_bits: 4"));
  EXPECT_TRUE(mentions(validate(SerialSettings{.stop_bits = 0}), "stop_bits: 0"));
  for (int bits = 5; bits <= 8; ++bits) {
    EXPECT_TRUE(validate(SerialSettings{.data_bits = bits}).empty());
  }
}

TEST(SettingsToTermios, DefaultIsRaw8N1WithoutFlowControl) {
  termios tio{};
  // Start from a cooked terminal, as a freshly opened tty would be.
  tio.c_iflag = ICRNL | IXON | ISTRIP;
  tio.c_oflag = OPOST | ONLCR;
  tio.c_lflag = ICANON | ECHO | ISIG | IEXTEN;
  tio.c_cflag = CS7 | PARENB | CSTOPB | CRTSCTS;
  ASSERT_TRUE(to_termios(SerialSettings{}, tio));
  EXPECT_EQ(cfgetospeed(&tio), B9600);
  EXPECT_EQ(cfgetispeed(&tio), B9600);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | PARODD | CSTOPB | CRTSCTS), 0U);
  EXPECT_NE(tio.c_cflag & CLOCAL, 0U);
  EXPECT_NE(tio.c_cflag & CREAD, 0U);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG | IEXTEN), 0U);
  EXPECT_EQ(tio.c_oflag & OPOST, 0U);
  EXPECT_EQ(tio.c_iflag & (ICRNL | IXON | IXOFF | ISTRIP | INPCK), 0U);
  EXPECT_EQ(tio.c_cc[VMIN], 1);
  EXPECT_EQ(tio.c_cc[VTIME], 0);
  EXPECT_TRUE(compare_termios(SerialSettings{}, tio).empty());
}

TEST(SettingsToTermios, ParityStopBitsSizeAndFlowControl) {
  {
    termios tio{};
    ASSERT_TRUE(to_termios({.baud = 19200,
                            .data_bits = 7,
                            .parity = Parity::even,
                            .stop_bits = 2,
                            .flow_control = FlowControl::rtscts},
                           tio));
    EXPECT_EQ(cfgetospeed(&tio), B19200);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS7));
    EXPECT_NE(tio.c_cflag & PARENB, 0U);
    EXPECT_EQ(tio.c_cflag & PARODD, 0U);
    EXPECT_NE(tio.c_iflag & INPCK, 0U);
    EXPECT_NE(tio.c_cflag & CSTOPB, 0U);
    EXPECT_NE(tio.c_cflag & CRTSCTS, 0U);
    EXPECT_EQ(tio.c_iflag & (IXON | IXOFF), 0U);
  }
  {
    termios tio{};
    ASSERT_TRUE(to_termios({.baud = 300,
                            .data_bits = 5,
                            .parity = Parity::odd,
                            .stop_bits = 1,
                            .flow_control = FlowControl::xonxoff},
                           tio));
    EXPECT_EQ(cfgetispeed(&tio), B300);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS5));
    EXPECT_EQ(tio.c_cflag & (PARENB | PARODD), static_cast<tcflag_t>(PARENB | PARODD));
    EXPECT_EQ(tio.c_cflag & (CSTOPB | CRTSCTS), 0U);
    EXPECT_EQ(tio.c_iflag & (IXON | IXOFF), static_cast<tcflag_t>(IXON | IXOFF));
  }
  {
    termios tio{};
    ASSERT_TRUE(to_termios({.data_bits = 6}, tio));
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS6));
  }
}

TEST(SettingsToTermios, RefusedSettingsLeaveTermiosAlone) {
  termios tio{};
  tio.c_lflag = ICANON;
  cfsetospeed(&tio, B1200);
  const termios before = tio;
  EXPECT_FALSE(to_termios({.baud = 1234}, tio));
  EXPECT_EQ(tio.c_lflag, before.c_lflag);
  EXPECT_EQ(cfgetospeed(&tio), B1200);
}

TEST(CompareTermios, ReportsEachFieldTheDeviceDidNotTake) {
  termios tio{};
  ASSERT_TRUE(to_termios(SerialSettings{}, tio));  // 9600 8N1 none, raw
  const SerialSettings asked{.baud = 115200,
                             .data_bits = 7,
                             .parity = Parity::odd,
                             .stop_bits = 2,
                             .flow_control = FlowControl::rtscts};
  const auto diffs = compare_termios(asked, tio);
  EXPECT_TRUE(mentions(diffs, "baud (output): asked 115200, device has 9600"));
  EXPECT_TRUE(mentions(diffs, "baud (input): asked 115200, device has 9600"));
  EXPECT_TRUE(mentions(diffs, "data_bits: asked 7, device has 8"));
  EXPECT_TRUE(mentions(diffs, "parity: asked odd, device has none"));
  EXPECT_TRUE(mentions(diffs, "stop_bits: asked 2, device has 1"));
  EXPECT_TRUE(mentions(diffs, "flow_control: asked rtscts, device has none"));
  EXPECT_EQ(diffs.size(), 6U);
  tio.c_lflag |= ECHO;
  EXPECT_TRUE(
      mentions(compare_termios(SerialSettings{}, tio), "raw mode: asked yes, device has no"));
}

TEST(SettingsText, ParseAndDescribe) {
  EXPECT_EQ(to_string(Parity::even), "even");
  EXPECT_EQ(to_string(FlowControl::rtscts), "rtscts");
  EXPECT_EQ(describe(SerialSettings{}), "9600 8N1 none");
  EXPECT_EQ(describe({.baud = 19200,
                      .data_bits = 7,
                      .parity = Parity::even,
                      .stop_bits = 2,
                      .flow_control = FlowControl::xonxoff}),
            "19200 7E2 xonxoff");
}

TEST(SerialLineOptionsValidation, NamesEveryBadOption) {
  SerialLineOptions ok;
  ok.path = "/dev/ttyS0";
  EXPECT_TRUE(validate(ok).empty());

  SerialLineOptions bad;
  bad.name = "";
  bad.path = "";
  bad.settings.baud = 7;
  bad.reopen_initial = std::chrono::milliseconds(0);
  bad.reopen_max = std::chrono::milliseconds(-1);
  bad.read_buffer_bytes = 0;
  bad.write_queue_bytes = 0;
  const auto errors = validate(bad);
  EXPECT_TRUE(mentions(errors, "name: empty"));
  EXPECT_TRUE(mentions(errors, "path: empty"));
  EXPECT_TRUE(mentions(errors, "baud: 7"));
  EXPECT_TRUE(mentions(errors, "reopen_initial: 0 ms"));
  EXPECT_TRUE(mentions(errors, "reopen_max: -1 ms"));
  EXPECT_TRUE(mentions(errors, "read_buffer_bytes: zero"));
  EXPECT_TRUE(mentions(errors, "write_queue_bytes: zero"));
  EXPECT_EQ(errors.size(), 7U);

  SerialLineOptions inverted = ok;
  inverted.reopen_initial = std::chrono::milliseconds(500);
  inverted.reopen_max = std::chrono::milliseconds(100);
  EXPECT_TRUE(
      mentions(validate(inverted), "reopen_max: 100 ms is less than reopen_initial (500 ms)"));
}

}  // namespace
}  // namespace gazed::serial
