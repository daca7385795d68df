#include "gazed/control/wire.hpp"
#include "gazed/sim/wire_format.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::sim {
namespace {

using drivers::Axis;
using drivers::MotorCommand;
using drivers::MotorReply;

TEST(WireFormat, CommandsAsPROTOCOLSWritesThem) {
  EXPECT_EQ(format_command({MotorCommand::Kind::velocity, Axis::left, -5.73}), "VL -5.730\r");
  EXPECT_EQ(format_command({MotorCommand::Kind::slew, Axis::tilt, 12.5}), "AT 12.500\r");
  EXPECT_EQ(format_command({MotorCommand::Kind::position, Axis::right, 0}), "PR\r");
  EXPECT_EQ(format_command({MotorCommand::Kind::stop, Axis::tilt, 0}), "S\r");
  EXPECT_EQ(format_command({MotorCommand::Kind::query, Axis::tilt, 0}), "Q\r");
  EXPECT_EQ(format_reply(MotorReply{MotorReply::Kind::ack}), "K\r\n");
  MotorReply p{MotorReply::Kind::position, Axis::left, 12.346};
  EXPECT_EQ(format_reply(p), "PL 12.346\r\n");
  MotorReply q{MotorReply::Kind::state};
  q.fault = true;
  q.free_slots = 3;
  EXPECT_EQ(format_reply(q), "Q FAULT 3\r\n");
  EXPECT_EQ(format_reply(MotorReply{MotorReply::Kind::error_range}), "E2\r\n");
}

TEST(WireFormat, VLMinus5Point73Is10BytesOr10Point4msAt9600Baud) {
  EXPECT_EQ(format_command({MotorCommand::Kind::velocity, Axis::left, -5.73}).size(), 10U);
  EXPECT_NEAR(control::wire_time_s(10, 9600), 0.0104167, 1e-7);
}

TEST(WireFormat, TheControllersByteCountAgreesWithTheFormattedCommand) {
  // control/ counts the bytes of a velocity command without formatting it; the formatter here
  // is the independent reference.
  for (double v = -95.0; v <= 95.0; v += 0.0737) {
    const double r = control::round_velocity_dps(v);
    EXPECT_EQ(control::velocity_command_bytes(r),
              static_cast<int>(format_command({MotorCommand::Kind::velocity, Axis::tilt, r}).size()))
        << r;
  }
  for (double r : {0.0, 9.999, 10.0, -9.999, -10.0, 99.999, -100.0, 0.001, -0.001}) {
    EXPECT_EQ(control::velocity_command_bytes(r),
              static_cast<int>(format_command({MotorCommand::Kind::velocity, Axis::tilt, r}).size()))
        << r;
  }
  EXPECT_EQ(control::round_velocity_dps(-0.0004), 0.0);
  EXPECT_FALSE(std::signbit(control::round_velocity_dps(-0.0004)));
}

TEST(WireFormat, CountedLengthsAreTheFormattedOnes) {
  for (double v : {0.0, 1.5, -5.73, 12.346, -40.0, 59.999, 90.0, -0.001}) {
    for (auto kind : {MotorCommand::Kind::velocity, MotorCommand::Kind::slew, MotorCommand::Kind::position,
                      MotorCommand::Kind::stop, MotorCommand::Kind::query}) {
      const MotorCommand c{kind, Axis::right, v};
      EXPECT_EQ(command_bytes(c), format_command(c).size()) << format_command(c);
    }
    for (auto kind : {MotorReply::Kind::ack, MotorReply::Kind::position, MotorReply::Kind::state,
                      MotorReply::Kind::error_syntax, MotorReply::Kind::error_range, MotorReply::Kind::error_fault}) {
      MotorReply r{kind, Axis::tilt, v};
      r.free_slots = 8;
      EXPECT_EQ(reply_bytes(r), format_reply(r).size()) << format_reply(r);
    }
  }
}

TEST(WireFormat, ValLocationsPrintedAndParsed) {
  const std::array<double, 6> v{1300.0, -98.0, 780.0, -6.4, -90.0, 0.0};
  EXPECT_EQ(format_val_location(ValProtocol::robotalk, v), "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  EXPECT_EQ(format_val_location(ValProtocol::probocom, v), "L 1300 -98 780 -6 -90 0\r\n");
  EXPECT_EQ(format_val_location(ValProtocol::robotalk, v, 8).size(), 2U + 6 * 9 - 1 + 2);
  const std::array<double, 6> back = parse_val_location("C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(back[i], v[i]);
}

}  // namespace
}  // namespace gazed::sim
