// The simulator's bytes (wire_format.hpp) read back by drivers/' decoders, the host's side of
// every link: each frame kind at the rounding edges. Expectations are derived by hand from
// PROTOCOLS.md's format text and drivers/val/'s programs, with the exact binary value of each
// double where it decides (e.g. 1.45 is 1.44999999999999995559..., 2.45 is 2.45000000000000017...:
// Python's decimal.Decimal(1.45) prints them).
#include "gazed/sim/wire_format.hpp"
#include "gazed/control/wire.hpp"
#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/probocom.hpp"
#include "gazed/drivers/robotalk.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace gazed::sim {
namespace {

using drivers::Axis;
using drivers::MotorCommand;
using drivers::MotorReply;
using drivers::ValSample;

/// A value, its wire text derived by hand, and what the host's decoder must make of the text.
struct EdgeCase {
  double value;
  const char* text;
  double read;
};

std::array<double, 6> six(double v) { return {v, v, v, v, v, v}; }
/// X, Y, Z = v and O, A, T = v too when v is an angle (|v| <= 360), else 0.
std::array<double, 6> location(double v) {
  const double a = std::fabs(v) <= 360.0 ? v : 0.0;
  return {v, v, v, a, a, a};
}
/// The frame's six fields when every one of location(v) prints as `text` and 0 as `zero`.
std::string fields(double v, const std::string& text, const std::string& zero) {
  std::string out;
  for (int i = 0; i < 6; ++i) {
    out.push_back(' ');
    out.append(i >= 3 && std::fabs(v) > 360.0 ? zero : text);
  }
  return out;
}

/// Every frame a decoder makes of `bytes`, pushed one byte at a time.
template <class Decoder>
auto decoded(Decoder decoder, std::string_view bytes) {
  std::vector<typename decltype(decoder.push(char{}))::value_type> out;
  for (char c : bytes) {
    if (auto f = decoder.push(c)) out.push_back(*f);
  }
  return out;
}

std::vector<ValSample> robotalk_host_reads(const std::string& bytes) {
  // "\n" first: the host has joined the stream at a line start (robotalk skips up to a LF).
  return decoded(drivers::RobotalkDecoder{}, "\n" + bytes);
}
std::vector<drivers::ProbocomReply> probocom_host_reads(const std::string& bytes) {
  return decoded(drivers::ProbocomReplyDecoder{}, bytes);
}
std::vector<drivers::MotorCommandLine> controller_reads(const std::string& bytes) {
  return decoded(drivers::MotorCommandDecoder{}, bytes);
}
std::vector<MotorReply> host_reads_replies(const std::string& bytes) {
  return decoded(drivers::MotorReplyDecoder{}, bytes);
}

// ---------------------------------------------------------------------------------------------
// robotalk: "VAL prints one decimal" (PROTOCOLS.md), robotalk.pg's $ENCODE(/F12.1) with the
// padding stripped: the decimal nearest to the value, fields one space apart, CR LF.

TEST(WireFormatRoundTrip, RobotalkOneDecimalAtTheRoundingEdges) {
  const EdgeCase cases[] = {
      {1300.0, "1300.0", 1300.0},
      {-98.0, "-98.0", -98.0},
      {1.45, "1.4", 1.4},     // 1.4499999999999999556: below the half
      {2.45, "2.5", 2.5},     // 2.4500000000000001776: above it
      {-1.45, "-1.4", -1.4},
      {-2.45, "-2.5", -2.5},
      {-0.05, "-0.1", -0.1},  // -0.0500000000000000028
      {0.15, "0.1", 0.1},     // 0.1499999999999999944
      {0.25, "0.2", 0.2},     // an exact half: to even
      {0.75, "0.8", 0.8},
      {-0.25, "-0.2", -0.2},
      {-0.04, "0.0", 0.0},    // rounds to zero: no "-0.0"
      {-0.0, "0.0", 0.0},
      {-6.44, "-6.4", -6.4},
      {-6.46, "-6.5", -6.5},
  };
  for (const EdgeCase& c : cases) {
    const std::string frame = format_val_location(ValProtocol::robotalk, location(c.value));
    const std::string want = std::string(1, 'C').append(fields(c.value, c.text, "0.0")).append("\r\n");
    EXPECT_EQ(frame, want) << c.value;
    const auto got = robotalk_host_reads(frame);
    ASSERT_EQ(got.size(), 1U) << frame;
    EXPECT_EQ(got[0].kind, ValSample::Kind::compound);
    for (std::size_t i = 0; i < 6; ++i) {
      const double v = got[0].values[i];
      EXPECT_EQ(v, i >= 3 && std::fabs(c.value) > 360.0 ? 0.0 : c.read) << frame;
      EXPECT_FALSE(std::signbit(v) && v == 0.0) << frame;
    }
    // The simulator's VAL writes exactly what the daemon's own encoder (and robotalk.pg) writes.
    const auto encoded = drivers::encode_robotalk(ValSample{ValSample::Kind::compound, location(c.value)});
    ASSERT_TRUE(encoded.has_value());
    EXPECT_EQ(frame, encoded->view());
  }
}

// probocom: "all six rounded to integers" (PROTOCOLS.md); probocom.pg's pbfield rounds halves
// away from zero (INT(value+0.5), -INT(-value+0.5) below zero), so 2.5 is 3, not printf's 2.
TEST(WireFormatRoundTrip, ProbocomIntegersHalvesAwayFromZero) {
  struct Case {
    double value;
    const char* text;
  };
  const Case cases[] = {
      {2.5, "3"},     {-2.5, "-3"},   {0.5, "1"},       {-0.5, "-1"},     {6.5, "7"},
      {1.5, "2"},     {-0.4, "0"},    {-0.0, "0"},      {779.5, "780"},   {-97.5, "-98"},
      {1299.49, "1299"}, {-6.4, "-6"}, {-89.5, "-90"}, {0.49, "0"},
  };
  for (const Case& c : cases) {
    const std::string frame = format_val_location(ValProtocol::probocom, location(c.value));
    const std::string want = std::string(1, 'L').append(fields(c.value, c.text, "0")).append("\r\n");
    EXPECT_EQ(frame, want) << c.value;
    const auto got = probocom_host_reads(frame);
    ASSERT_EQ(got.size(), 1U) << frame;
    EXPECT_EQ(got[0].kind, drivers::ProbocomReply::Kind::sample);
    const double read = std::stod(c.text);
    for (std::size_t i = 0; i < 6; ++i)
      EXPECT_EQ(got[0].sample.values[i], i >= 3 && std::fabs(c.value) > 360.0 ? 0.0 : read) << frame;
    const auto encoded = drivers::encode_probocom_reply(ValSample{ValSample::Kind::compound, location(c.value)});
    ASSERT_TRUE(encoded.has_value());
    EXPECT_EQ(frame, encoded->view());
  }
  EXPECT_EQ(probocom_host_reads(std::string(drivers::kProbocomRefusal)).at(0).kind,
            drivers::ProbocomReply::Kind::refusal);
}

TEST(WireFormatRoundTrip, SimulatorAndDaemonEncodersAgreeOnRandomLocations) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> mm(-2999.0, 2999.0), deg(-359.0, 359.0);
  std::uniform_int_distribution<int> tenths(-29990, 29990);
  for (int n = 0; n < 5000; ++n) {
    std::array<double, 6> v{};
    for (std::size_t i = 0; i < 6; ++i) {
      // Half the values sit on a rounding edge (k/10 + 0.05 or k + 0.5), half anywhere.
      if (n % 2 == 0) v[i] = i < 3 ? mm(rng) : deg(rng);
      else v[i] = std::clamp(tenths(rng) / 10.0 + (n % 4 == 1 ? 0.05 : 0.5), -359.9, 359.9);
    }
    const ValSample s{ValSample::Kind::compound, v};
    EXPECT_EQ(format_val_location(ValProtocol::robotalk, v), drivers::encode_robotalk(s)->view());
    EXPECT_EQ(format_val_location(ValProtocol::probocom, v), drivers::encode_probocom_reply(s)->view());
  }
}

TEST(WireFormatRoundTrip, PaddedFieldsReadTheSameAndEveryFrameIsOneLength) {
  const std::array<double, 6> a{1300.0, -98.04, 780.0, -6.4, -90.0, -0.0};
  const std::array<double, 6> b{1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  for (int width : {8, 14}) {
    const std::string fa = format_val_location(ValProtocol::robotalk, a, width);
    const std::string fb = format_val_location(ValProtocol::robotalk, b, width);
    EXPECT_EQ(fa.size(), 1U + 6 * (1 + static_cast<std::size_t>(width)) + 2) << fa;
    EXPECT_EQ(fa.size(), fb.size());
    const auto got = robotalk_host_reads(fa);
    ASSERT_EQ(got.size(), 1U) << fa;
    EXPECT_EQ(got[0].values, (std::array<double, 6>{1300.0, -98.0, 780.0, -6.4, -90.0, 0.0}));
  }
  EXPECT_EQ(format_val_location(ValProtocol::robotalk, a, 8),
            "C   1300.0    -98.0    780.0     -6.4    -90.0      0.0\r\n");
  EXPECT_EQ(format_val_location(ValProtocol::probocom, a, 5), "L  1300   -98   780    -6   -90     0\r\n");
  // A number wider than the field is printed whole.
  EXPECT_EQ(format_val_location(ValProtocol::probocom, b, 0), "L 1 2 3 4 5 6\r\n");
  EXPECT_EQ(format_val_location(ValProtocol::robotalk, six(-1234.5), 3),
            "C -1234.5 -1234.5 -1234.5 -1234.5 -1234.5 -1234.5\r\n");
}

TEST(WireFormatRoundTrip, OutOfRangeValuesArePrintedAndTheHostDropsThem) {
  // VAL prints what it holds; PROTOCOLS.md's host drops |X| > 3000 mm and angles beyond 360°.
  const std::array<double, 6> far{3000.04, 0, 0, 0, 0, 0};  // prints 3000.0: still in range
  EXPECT_TRUE(parse_val_location(ValProtocol::robotalk, format_val_location(ValProtocol::robotalk, far)));
  const std::array<double, 6> beyond{3000.06, 0, 0, 0, 0, 0};  // prints 3000.1
  const std::string frame = format_val_location(ValProtocol::robotalk, beyond);
  EXPECT_EQ(frame, "C 3000.1 0.0 0.0 0.0 0.0 0.0\r\n");
  EXPECT_FALSE(parse_val_location(ValProtocol::robotalk, frame).has_value());
  EXPECT_TRUE(robotalk_host_reads(frame).empty());
  const std::array<double, 6> angle{0, 0, 0, 360.5, 0, 0};  // probocom: 361
  EXPECT_EQ(format_val_location(ValProtocol::probocom, angle), "L 0 0 0 361 0 0\r\n");
  EXPECT_FALSE(parse_val_location(ValProtocol::probocom, format_val_location(ValProtocol::probocom, angle)));
  // A non-finite value is no line at all.
  EXPECT_EQ(format_val_location(ValProtocol::robotalk, six(std::nan(""))), "");
  EXPECT_EQ(format_val_location(ValProtocol::probocom, six(std::numeric_limits<double>::infinity())), "");
  // The other protocol's tag is not a location.
  EXPECT_FALSE(parse_val_location(ValProtocol::probocom, "C 1.0 2.0 3.0 4.0 5.0 6.0\r\n").has_value());
}

// ---------------------------------------------------------------------------------------------
// Motor controller: "decimals with at most three fraction digits" (PROTOCOLS.md); the wire value
// is std::llround(value * 1000) (drivers/motor_codec.hpp), so an exact half (m/16 with m odd,
// e.g. 0.0625 -> 62.5 thousandths) goes away from zero, and 1.0005 (1.00049999999999994493)
// becomes 1000.5 thousandths once multiplied in double arithmetic, then 1001.

TEST(WireFormatRoundTrip, MotorCommandsAtTheRoundingEdges) {
  const EdgeCase cases[] = {
      {-5.73, "-5.730", -5.73},  {0.0625, "0.063", 0.063},  {-0.0625, "-0.063", -0.063},
      {0.3125, "0.313", 0.313},  {1.0005, "1.001", 1.001},  {12.3455, "12.346", 12.346},
      {-0.0004, "0.000", 0.0},   {-0.0005, "-0.001", -0.001}, {-0.0, "0.000", 0.0},
      {89.9995, "90.000", 90.0}, {-60.0, "-60.000", -60.0},
  };
  for (const EdgeCase& c : cases) {
    for (auto kind : {MotorCommand::Kind::velocity, MotorCommand::Kind::slew}) {
      for (Axis axis : drivers::kAxes) {
        const std::string bytes = format_command({kind, axis, c.value});
        const std::string want = std::string(1, kind == MotorCommand::Kind::velocity ? 'V' : 'A') +
                                 drivers::axis_letter(axis) + " " + c.text + "\r";
        EXPECT_EQ(bytes, want);
        const auto got = controller_reads(bytes);
        ASSERT_EQ(got.size(), 1U) << bytes;
        ASSERT_TRUE(got[0].command.has_value()) << bytes;
        EXPECT_EQ(got[0].command->kind, kind);
        EXPECT_EQ(got[0].command->axis, axis);
        EXPECT_EQ(got[0].command->value, c.read) << bytes;
        EXPECT_EQ(command_bytes({kind, axis, c.value}), bytes.size()) << bytes;
      }
    }
  }
  const auto rest = controller_reads(format_command({MotorCommand::Kind::position, Axis::right, 0}) +
                                     format_command({MotorCommand::Kind::stop, Axis::tilt, 0}) +
                                     format_command({MotorCommand::Kind::query, Axis::tilt, 0}));
  ASSERT_EQ(rest.size(), 3U);
  EXPECT_EQ(rest[0].command->kind, MotorCommand::Kind::position);
  EXPECT_EQ(rest[0].command->axis, Axis::right);
  EXPECT_EQ(rest[1].command->kind, MotorCommand::Kind::stop);
  EXPECT_EQ(rest[2].command->kind, MotorCommand::Kind::query);
  // Refused by the encoder: nothing on the wire.
  EXPECT_EQ(format_command({MotorCommand::Kind::velocity, Axis::left, std::nan("")}), "");
  EXPECT_EQ(format_command({MotorCommand::Kind::slew, Axis::left, 1e6}), "");
}

TEST(WireFormatRoundTrip, MotorRepliesAtTheRoundingEdges) {
  const EdgeCase cases[] = {
      {12.3455, "12.346", 12.346}, {-0.0625, "-0.063", -0.063}, {-0.0004, "0.000", 0.0},
      {-0.0, "0.000", 0.0},        {-39.9996, "-40.000", -40.0}, {59.9994, "59.999", 59.999},
  };
  for (const EdgeCase& c : cases) {
    const MotorReply p{MotorReply::Kind::position, Axis::left, c.value};
    const std::string bytes = format_reply(p);
    EXPECT_EQ(bytes, std::string("PL ") + c.text + "\r\n");
    EXPECT_EQ(reply_bytes(p), bytes.size()) << bytes;
    const auto got = host_reads_replies(bytes);
    ASSERT_EQ(got.size(), 1U) << bytes;
    EXPECT_EQ(got[0].kind, MotorReply::Kind::position);
    EXPECT_EQ(got[0].axis, Axis::left);
    EXPECT_EQ(got[0].value, c.read) << bytes;
    EXPECT_FALSE(std::signbit(got[0].value) && got[0].value == 0.0) << bytes;
  }
  MotorReply q{MotorReply::Kind::state};
  q.fault = true;
  q.free_slots = 3;
  MotorReply ok{MotorReply::Kind::state};
  ok.free_slots = 8;
  std::string all = format_reply(MotorReply{MotorReply::Kind::ack}) + format_reply(q) + format_reply(ok);
  EXPECT_EQ(all, "K\r\nQ FAULT 3\r\nQ OK 8\r\n");
  for (auto kind : {MotorReply::Kind::error_syntax, MotorReply::Kind::error_range, MotorReply::Kind::error_fault})
    all += format_reply(MotorReply{kind});
  EXPECT_EQ(all.substr(all.size() - 12), "E1\r\nE2\r\nE3\r\n");
  const auto got = host_reads_replies(all);
  ASSERT_EQ(got.size(), 6U);
  EXPECT_EQ(got[0].kind, MotorReply::Kind::ack);
  EXPECT_EQ(got[1].kind, MotorReply::Kind::state);
  EXPECT_TRUE(got[1].fault);
  EXPECT_EQ(got[1].free_slots, 3);
  EXPECT_FALSE(got[2].fault);
  EXPECT_EQ(got[2].free_slots, 8);
  EXPECT_EQ(got[3].kind, MotorReply::Kind::error_syntax);
  EXPECT_EQ(got[4].kind, MotorReply::Kind::error_range);
  EXPECT_EQ(got[5].kind, MotorReply::Kind::error_fault);
  EXPECT_EQ(format_reply(MotorReply{MotorReply::Kind::position, Axis::tilt, std::nan("")}), "");
}

// ---------------------------------------------------------------------------------------------
// Byte counts (the run's hot path counts, never formats)

TEST(WireFormat, VLMinus5Point73Is10BytesOr10Point4msAt9600Baud) {
  EXPECT_EQ(format_command({MotorCommand::Kind::velocity, Axis::left, -5.73}).size(), 10U);
  EXPECT_NEAR(control::wire_time_s(10, 9600), 0.0104167, 1e-7);
}

TEST(WireFormat, TheControllersByteCountAgreesWithTheEncodedCommand) {
  // control/ counts the bytes of a velocity command without formatting it; drivers/' encoder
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

}  // namespace
}  // namespace gazed::sim
