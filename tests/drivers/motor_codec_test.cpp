// The motor controller's codecs (shared/PROTOCOLS.md "Motor controller"), both directions.
#include "gazed/drivers/motor_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace gazed::drivers {
namespace {

std::string command(MotorCommand::Kind kind, Axis axis = Axis::tilt, double value = 0) {
  const auto line = encode_motor_command(MotorCommand{kind, axis, value});
  return line ? std::string(line->view()) : std::string("<refused>");
}

TEST(MotorCommandEncoding, WritesTheBytesOfPROTOCOLS) {
  using K = MotorCommand::Kind;
  EXPECT_EQ(command(K::velocity, Axis::left, -5.73), "VL -5.730\r");
  EXPECT_EQ(command(K::velocity, Axis::tilt, 0.0), "VT 0.000\r");
  EXPECT_EQ(command(K::velocity, Axis::right, 90.0), "VR 90.000\r");
  EXPECT_EQ(command(K::slew, Axis::tilt, -12.5), "AT -12.500\r");
  EXPECT_EQ(command(K::position, Axis::right), "PR\r");
  EXPECT_EQ(command(K::stop), "S\r");
  EXPECT_EQ(command(K::query), "Q\r");
}

TEST(MotorCommandEncoding, RoundsToThousandthsHalfAwayFromZero) {
  using K = MotorCommand::Kind;
  EXPECT_EQ(command(K::velocity, Axis::left, 1.0004), "VL 1.000\r");
  EXPECT_EQ(command(K::velocity, Axis::left, 1.0006), "VL 1.001\r");
  EXPECT_EQ(command(K::velocity, Axis::left, -0.0004), "VL 0.000\r");  // no "-0.000"
  // 1.0625 is exact in binary, so 1062.5 thousandths is a true tie: away from zero (to_chars
  // would give the even 1.062).
  EXPECT_EQ(command(K::velocity, Axis::left, 1.0625), "VL 1.063\r");
  EXPECT_EQ(command(K::velocity, Axis::left, -1.0625), "VL -1.063\r");
  EXPECT_EQ(to_thousandths(-5.73), -5730);
  EXPECT_EQ(to_thousandths(99999.9994), 99999999);
}

TEST(MotorCommandEncoding, RefusesNonFiniteAndHugeValues) {
  using K = MotorCommand::Kind;
  EXPECT_EQ(command(K::velocity, Axis::left, std::nan("")), "<refused>");
  EXPECT_EQ(command(K::velocity, Axis::left, std::numeric_limits<double>::infinity()), "<refused>");
  EXPECT_EQ(command(K::slew, Axis::left, -std::numeric_limits<double>::infinity()), "<refused>");
  EXPECT_EQ(command(K::velocity, Axis::left, 1e5), "<refused>");
  EXPECT_EQ(command(K::velocity, Axis::left, 99999.9996), "<refused>");  // rounds to 100000.000
  EXPECT_EQ(command(K::velocity, Axis::left, -1e300), "<refused>");
  EXPECT_FALSE(to_thousandths(std::nan("")).has_value());
  EXPECT_FALSE(encode_motor_command_thousandths(K::velocity, Axis::tilt, 100'000'000).has_value());
  // A stop or a query carries no value: whatever is in the field is ignored.
  EXPECT_EQ(command(K::stop, Axis::tilt, std::nan("")), "S\r");
}

std::string reply(const MotorReply& r) {
  const auto line = encode_motor_reply(r);
  return line ? std::string(line->view()) : std::string("<refused>");
}

TEST(MotorReplyEncoding, WritesEveryReply) {
  using K = MotorReply::Kind;
  EXPECT_EQ(reply({K::ack}), "K\r\n");
  EXPECT_EQ(reply({K::position, Axis::left, -12.3456}), "PL -12.346\r\n");
  EXPECT_EQ(reply({K::state, Axis::tilt, 0, false, 8}), "Q OK 8\r\n");
  EXPECT_EQ(reply({K::state, Axis::tilt, 0, true, 0}), "Q FAULT 0\r\n");
  EXPECT_EQ(reply({K::error_syntax}), "E1\r\n");
  EXPECT_EQ(reply({K::error_range}), "E2\r\n");
  EXPECT_EQ(reply({K::error_fault}), "E3\r\n");
  EXPECT_EQ(reply({K::position, Axis::left, std::nan("")}), "<refused>");
  EXPECT_EQ(reply({K::state, Axis::tilt, 0, false, -1}), "<refused>");
}

// Frame lengths, counted by hand from PROTOCOLS.md's forms (the terminators included).
TEST(MotorFrameLength, CountsTheBytesOnTheWire) {
  using C = MotorCommand::Kind;
  using R = MotorReply::Kind;
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::left, -5.73}), 10U);       // VL -5.730\r
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::tilt, 0.0}), 9U);          // VT 0.000\r
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::tilt, -0.0004}), 9U);      // VT 0.000\r (no -0)
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::tilt, -0.0005}), 10U);     // VT -0.001\r
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::right, 9.9996}), 10U);     // VR 10.000\r
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::right, 90.0}), 10U);       // VR 90.000\r
  EXPECT_EQ(motor_command_bytes({C::slew, Axis::tilt, -12.5}), 11U);           // AT -12.500\r
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::left, -99999.999}), 14U);  // VL -99999.999\r
  EXPECT_EQ(motor_command_bytes({C::position, Axis::right}), 3U);              // PR\r
  EXPECT_EQ(motor_command_bytes({C::stop}), 2U);                               // S\r
  EXPECT_EQ(motor_command_bytes({C::query}), 2U);                              // Q\r
  EXPECT_EQ(motor_command_bytes({C::velocity, Axis::left, std::nan("")}), 0U);  // refused
  EXPECT_EQ(motor_command_bytes({C::slew, Axis::left, 1e6}), 0U);               // refused
  EXPECT_EQ(motor_reply_bytes({R::ack}), 3U);                                   // K\r\n
  EXPECT_EQ(motor_reply_bytes({R::position, Axis::left, -12.3456}), 12U);       // PL -12.346\r\n
  EXPECT_EQ(motor_reply_bytes({R::position, Axis::tilt, 0.0}), 10U);            // PT 0.000\r\n
  EXPECT_EQ(motor_reply_bytes({R::state, Axis::tilt, 0, false, 8}), 8U);        // Q OK 8\r\n
  EXPECT_EQ(motor_reply_bytes({R::state, Axis::tilt, 0, true, 255}), 13U);      // Q FAULT 255\r\n
  EXPECT_EQ(motor_reply_bytes({R::error_syntax}), 4U);                          // E1\r\n
  EXPECT_EQ(motor_reply_bytes({R::error_fault}), 4U);                           // E3\r\n
  EXPECT_EQ(motor_reply_bytes({R::position, Axis::left, std::nan("")}), 0U);    // refused
  EXPECT_EQ(motor_reply_bytes({R::state, Axis::tilt, 0, false, 256}), 0U);      // refused
}

TEST(MotorReplyDecoding, ReadsEveryReplyAndRejectsTheRest) {
  MotorReplyDecoder d;
  std::vector<MotorReply> got;
  int lines = 0;
  const std::string input = std::string("K\r\nPL -12.346\r\nPT 0.5\nQ OK 8\r\nQ FAULT 0\r\nE1\r\nE2\r\nE3\r\n") +
                            "X\r\nK 1\r\nPL\r\nPL abc\r\nPL 361\r\nPX 1\r\nQ MAYBE 3\r\nQ OK -1\r\nQ OK 2.5\r\n" +
                            "Q OK 256\r\nQ OK\r\n\r\n" + std::string(40, 'K') + "\r\n";
  for (char c : input) {
    if (auto r = d.push(c)) got.push_back(*r);
    if (d.last_ended_line()) ++lines;
  }
  ASSERT_EQ(got.size(), 8U);
  EXPECT_EQ(lines, 21);  // every line ends once, valid or not
  using K = MotorReply::Kind;
  EXPECT_EQ(got[0].kind, K::ack);
  EXPECT_EQ(got[1].kind, K::position);
  EXPECT_EQ(got[1].axis, Axis::left);
  EXPECT_EQ(got[1].value, -12.346);
  EXPECT_EQ(got[2].axis, Axis::tilt);
  EXPECT_EQ(got[2].value, 0.5);
  EXPECT_EQ(got[3].kind, K::state);
  EXPECT_FALSE(got[3].fault);
  EXPECT_EQ(got[3].free_slots, 8);
  EXPECT_TRUE(got[4].fault);
  EXPECT_EQ(got[5].kind, K::error_syntax);
  EXPECT_EQ(got[6].kind, K::error_range);
  EXPECT_EQ(got[7].kind, K::error_fault);
  const auto& r = d.rejections();
  EXPECT_EQ(r[MotorReplyReject::unknown_reply], 4U);  // X, PX 1, Q MAYBE 3, the empty line
  EXPECT_EQ(r[MotorReplyReject::field_count], 3U);    // K 1, PL, Q OK
  EXPECT_EQ(r[MotorReplyReject::not_a_number], 3U);   // PL abc, Q OK -1, Q OK 2.5
  EXPECT_EQ(r[MotorReplyReject::out_of_range], 2U);   // PL 361, Q OK 256
  EXPECT_EQ(r[MotorReplyReject::too_long], 1U);
}

TEST(MotorCommandDecoding, ReadsEveryCommandAndRejectsSyntaxErrors) {
  MotorCommandDecoder d;
  std::vector<MotorCommandLine> got;
  const std::string input = std::string("VL -5.730\rAT 12\rPR\rS\rQ\r\nVT +1.5\r") +
                            "VX 1\rV 1\rVL\rVL 1 2\rVL 1.2345\rVL abc\rvl 1\rZ\rS 1\rPT 3\r" +
                            std::string(40, '1') + "\r";
  for (char c : input) {
    if (auto l = d.push(c)) got.push_back(*l);
  }
  ASSERT_EQ(got.size(), 17U);  // the LF of "Q\r\n" is an empty line: no reply
  using K = MotorCommand::Kind;
  EXPECT_EQ(got[0].command->kind, K::velocity);
  EXPECT_EQ(got[0].command->axis, Axis::left);
  EXPECT_EQ(got[0].command->value, -5.73);
  EXPECT_EQ(got[1].command->kind, K::slew);
  EXPECT_EQ(got[1].command->value, 12.0);
  EXPECT_EQ(got[2].command->kind, K::position);
  EXPECT_EQ(got[2].command->axis, Axis::right);
  EXPECT_EQ(got[3].command->kind, K::stop);
  EXPECT_EQ(got[4].command->kind, K::query);
  EXPECT_EQ(got[5].command->value, 1.5);
  const MotorCommandReject expected[] = {
      MotorCommandReject::wrong_axis,        MotorCommandReject::wrong_axis,   MotorCommandReject::field_count,
      MotorCommandReject::field_count,       MotorCommandReject::too_many_decimals,
      MotorCommandReject::not_a_number,      MotorCommandReject::unknown_command,
      MotorCommandReject::unknown_command,   MotorCommandReject::field_count,  MotorCommandReject::field_count,
      MotorCommandReject::too_long};
  for (std::size_t i = 0; i < std::size(expected); ++i) {
    EXPECT_FALSE(got[6 + i].command.has_value()) << i;
    EXPECT_EQ(got[6 + i].reason, expected[i]) << i << ": got " << name(got[6 + i].reason);
  }
  EXPECT_EQ(d.rejections().total(), std::size(expected));
}

TEST(MotorCommandDecoding, AControllerPerAxisAcceptsOnlyItsOwnLetter) {
  MotorCommandDecoder left(AxisSet::only(Axis::left));
  std::vector<MotorCommandLine> got;
  for (char c : std::string("VL 1\rVT 1\rAR 2\rPL\rPT\rS\rQ\r")) {
    if (auto l = left.push(c)) got.push_back(*l);
  }
  ASSERT_EQ(got.size(), 7U);
  EXPECT_TRUE(got[0].command.has_value());
  EXPECT_EQ(got[1].reason, MotorCommandReject::wrong_axis);
  EXPECT_EQ(got[2].reason, MotorCommandReject::wrong_axis);
  EXPECT_TRUE(got[3].command.has_value());
  EXPECT_EQ(got[4].reason, MotorCommandReject::wrong_axis);
  EXPECT_TRUE(got[5].command.has_value());
  EXPECT_TRUE(got[6].command.has_value());
}

TEST(MotorCodecs, EveryEncodedCommandAndReplyDecodesToItself) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> value(-1000.0, 1000.0);
  std::uniform_int_distribution<int> kind(0, 4), axis(0, 2), free_slots(0, 8);
  MotorCommandDecoder commands;
  MotorReplyDecoder replies;
  for (int i = 0; i < 5000; ++i) {
    const MotorCommand c{static_cast<MotorCommand::Kind>(kind(rng)), kAxes[static_cast<std::size_t>(axis(rng))], value(rng)};
    std::optional<MotorCommandLine> back;
    const auto line = encode_motor_command(c);
    for (char ch : line->view()) back = commands.push(ch);
    ASSERT_TRUE(back && back->command);
    EXPECT_EQ(back->command->kind, c.kind);
    if (c.kind == MotorCommand::Kind::velocity || c.kind == MotorCommand::Kind::slew) {
      EXPECT_EQ(back->command->axis, c.axis);
      EXPECT_EQ(back->command->value, static_cast<double>(*to_thousandths(c.value)) / 1000.0);
      EXPECT_LE(std::fabs(back->command->value - c.value), 0.0005 + 1e-12);
    }
    const MotorReply r{MotorReply::Kind::position, c.axis, value(rng) * 0.36, false, free_slots(rng)};
    std::optional<MotorReply> r_back;
    const auto reply_line = encode_motor_reply(r);
    for (char ch : reply_line->view()) {
      if (auto x = replies.push(ch)) r_back = x;
    }
    ASSERT_TRUE(r_back.has_value());
    EXPECT_EQ(r_back->axis, r.axis);
    EXPECT_LE(std::fabs(r_back->value - r.value), 0.0005 + 1e-12);
  }
  EXPECT_EQ(commands.rejections().total(), 0U);
  EXPECT_EQ(replies.rejections().total(), 0U);
}

}  // namespace
}  // namespace gazed::drivers
