#pragma once
// The head's motor controller (shared/PROTOCOLS.md "Motor controller"): commands and replies,
// both directions of each, so that the host and the controller's simulator share one codec.
//
//     host:  V<axis> <deg/s>\r   A<axis> <deg>\r   P<axis>\r   S\r   Q\r
//     ctrl:  K\r\n   P<axis> <deg>\r\n   Q <OK|FAULT> <free>\r\n   E1\r\n   E2\r\n   E3\r\n

#include "gazed/common/enum_names.hpp"
#include "gazed/drivers/line_framer.hpp"
#include "gazed/drivers/protocol_types.hpp"
#include "gazed/drivers/wire_text.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gazed::drivers {

/// Longest motor line accepted, in bytes before its terminator (both directions). The longest
/// well-formed line, "VL -99999.999", has 13.
inline constexpr std::size_t kMotorLineMaxBytes = 32;
/// Wire values are below this in magnitude (keeps lines short; the limits are far lower).
inline constexpr double kMotorValueLimit = 100000.0;
/// A reply's free-slot count is at most this (sanity bound; the buffer holds 8).
inline constexpr int kMotorFreeSlotsMax = 255;

using MotorLine = FixedText<kMotorLineMaxBytes + 2>;

/// The wire value of a velocity or angle in thousandths (PROTOCOLS.md: at most three fraction
/// digits): std::llround(value * 1000), i.e. value * 1000 in double arithmetic, rounded to the
/// nearest integer with halves away from zero. nullopt for a non-finite value or
/// |value| >= kMotorValueLimit. The wire text is that integer with the point three digits
/// from the right ("-5.730"): always three fraction digits.
std::optional<std::int64_t> to_thousandths(double value);

/// "VL -5.730\r", "AT 10.000\r", "PR\r", "S\r", "Q\r". nullopt when the value is refused by
/// to_thousandths (a non-finite velocity never reaches the wire).
std::optional<MotorLine> encode_motor_command(const MotorCommand& command);
/// The same with the value already in thousandths (|thousandths| < 10^8).
std::optional<MotorLine> encode_motor_command_thousandths(MotorCommand::Kind kind, Axis axis,
                                                          std::int64_t thousandths);

/// Controller side: "K\r\n", "PL -12.345\r\n" (rounded as to_thousandths), "Q OK 8\r\n",
/// "E1\r\n" ... nullopt for a non-finite or too large angle, or free slots outside
/// 0 .. kMotorFreeSlotsMax.
std::optional<MotorLine> encode_motor_reply(const MotorReply& reply);

/// Bytes of the line on the wire, terminator included ("VL -5.730\r" is 10, "K\r\n" 3): the
/// encoders' own output measured (allocation-free), so the codec is the one source of a motor
/// frame's length (wire times, flow control). 0 for what the encoder refuses: it never reaches
/// the wire.
std::size_t motor_command_bytes(const MotorCommand& command);
std::size_t motor_reply_bytes(const MotorReply& reply);

// ---------------------------------------------------------------------------------------------
// Host side: replies

enum class MotorReplyReject : std::uint8_t {
  too_long,       ///< more than 32 bytes before the terminator
  unknown_reply,  ///< not K, P<axis>, Q, E1, E2 or E3
  field_count,    ///< a known reply with too few or too many fields
  not_a_number,   ///< an angle or free count that is not a decimal (free: not an integer)
  out_of_range,   ///< |angle| > 360 deg, or free > kMotorFreeSlotsMax
};
constexpr auto enum_names(MotorReplyReject) {
  return common::make_enum_names<MotorReplyReject>(
      {"too_long", "unknown_reply", "field_count", "not_a_number", "out_of_range"});
}
inline constexpr const auto& kMotorReplyRejectNames = common::enum_table<MotorReplyReject>();
inline constexpr std::size_t kMotorReplyRejectCount = kMotorReplyRejectNames.size();
using MotorReplyRejectCounters = Counters<MotorReplyReject>;

/// Parses one reply line without its terminator (fields separated by runs of blanks).
/// Position angles may carry any number of decimals.
struct MotorReplyLine {
  std::optional<MotorReply> reply;
  MotorReplyReject reason = MotorReplyReject::unknown_reply;  ///< when !reply
};
MotorReplyLine parse_motor_reply(std::string_view line);

/// Streaming reply decoder: lines end at LF (CR LF or bare LF). No start-up discard: the
/// controller speaks only when spoken to, and the link counts every reply. A rejected line
/// still answers a command: last_ended_line() tells the link so.
class MotorReplyDecoder {
 public:
  std::optional<MotorReply> push(char byte);
  /// True when the last push() ended a line, valid or not (a too-long line included).
  bool last_ended_line() const { return last_ended_line_; }
  const MotorReplyRejectCounters& rejections() const { return rejections_; }
  void restart() { framer_.restart(); }

 private:
  LineFramer<kMotorLineMaxBytes> framer_{LineEnd::lf, false};
  MotorReplyRejectCounters rejections_;
  bool last_ended_line_ = false;
};

// ---------------------------------------------------------------------------------------------
// Controller side: commands

enum class MotorCommandReject : std::uint8_t {
  too_long,           ///< more than 32 bytes before the terminator
  unknown_command,    ///< not V, A, P, S or Q (case matters)
  field_count,        ///< a value missing or extra fields
  wrong_axis,         ///< an axis letter that is not T, L, R, or not one this controller drives
  not_a_number,       ///< a value that is not a decimal
  too_many_decimals,  ///< more than three fraction digits
};
constexpr auto enum_names(MotorCommandReject) {
  return common::make_enum_names<MotorCommandReject>({"too_long", "unknown_command", "field_count",
                                                      "wrong_axis", "not_a_number",
                                                      "too_many_decimals"});
}
inline constexpr const auto& kMotorCommandRejectNames = common::enum_table<MotorCommandReject>();
inline constexpr std::size_t kMotorCommandRejectCount = kMotorCommandRejectNames.size();
using MotorCommandRejectCounters = Counters<MotorCommandReject>;

/// One decoded command line. !command is a syntax error: the controller answers E1.
/// Limits are not checked here (a value beyond them is the controller's E2).
struct MotorCommandLine {
  std::optional<MotorCommand> command;
  MotorCommandReject reason = MotorCommandReject::unknown_command;  ///< when !command
};
MotorCommandLine parse_motor_command(std::string_view line, AxisSet axes);

/// Streaming command decoder for the controller (and its simulator). Lines end at CR (a LF
/// also ends one; empty lines, as from a CR LF pair, are skipped without a reply). Each
/// other line gives exactly one result, which gets exactly one reply.
class MotorCommandDecoder {
 public:
  /// axes: the axis letters this controller accepts (all three, or its own one).
  explicit MotorCommandDecoder(AxisSet axes = AxisSet::all()) : axes_(axes) {}
  std::optional<MotorCommandLine> push(char byte);
  const MotorCommandRejectCounters& rejections() const { return rejections_; }

 private:
  AxisSet axes_;
  LineFramer<kMotorLineMaxBytes> framer_{LineEnd::cr_or_lf, false};
  MotorCommandRejectCounters rejections_;
};

/// 'T', 'L', 'R' to an axis.
std::optional<Axis> axis_from_letter(char letter);

}  // namespace gazed::drivers
