#pragma once
// The bytes the simulated devices and the simulated host put on the lines, so that wire times
// come from real lengths and the daemon reads from the simulator what it would read from the
// robot. There is one implementation of every number on the wire, drivers/'s (docs/protocols.md
// "Numbers on the wire"): the motor lines are drivers/' encoders, VAL's lines are built from
// drivers/' field formatters (the ones encode_robotalk and encode_probocom_reply use) and are
// read back with drivers/' line parser.

#include "gazed/common/enum_names.hpp"
#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/protocol_types.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace gazed::sim {

/// `V<axis> <deg/s>\r`, `A<axis> <deg>\r`, `P<axis>\r`, `S\r`, `Q\r`: drivers::encode_motor_command
/// (values to three fraction digits, std::llround(value * 1000), halves away from zero). Empty
/// for a command the encoder refuses (a non-finite or too large value never reaches the wire).
std::string format_command(const drivers::MotorCommand& command);
/// `K\r\n`, `P<axis> <deg>\r\n`, `Q <OK|FAULT> <free>\r\n`, `E1\r\n`, `E2\r\n`, `E3\r\n`:
/// drivers::encode_motor_reply. Empty for a reply it refuses (a non-finite angle: the
/// controller model clamps every angle to its limits, so this is a model bug, and nothing goes
/// on the wire, as from a controller that died).
std::string format_reply(const drivers::MotorReply& reply);

enum class ValProtocol : unsigned char { robotalk, probocom };
/// The words of the command lines (`--protocol robotalk`) and the configuration.
constexpr auto enum_names(ValProtocol) {
  return common::make_enum_names<ValProtocol>({"robotalk", "probocom"});
}

/// What VAL's programs (drivers/val/) print for a compound transformation (X, Y, Z mm; O, A,
/// T deg): robotalk `C <X> <Y> <Z> <O> <A> <T>\r\n`, one decimal (drivers::format_fixed: the
/// decimal nearest to the value, no "-0.0"); probocom `L ...\r\n`, integers
/// (drivers::format_rounded_integer: nearest, halves away from zero, as probocom.pg's pbfield).
/// field_width 0 separates the fields by one space, as the programs do (they strip $ENCODE's
/// padding); N > 0 right-aligns each in N columns (a program that keeps the padding), so that
/// every frame has the same length. Values beyond PROTOCOLS.md's ranges are printed as VAL
/// would print them (the host then drops the line). Empty for a non-finite value (a model bug).
std::string format_val_location(ValProtocol protocol, const std::array<double, 6>& val,
                                int field_width = 0);

/// A precision point (joint angles J1..J6, deg): robotalk `P <J1> ... <J6>\r\n` with
/// `decimals` fraction digits (VAL prints one), probocom `J ...\r\n` integers (decimals
/// unused); fields as format_val_location's.
std::string format_val_joints(ValProtocol protocol, const std::array<double, 6>& joints_deg,
                              int decimals = 1, int field_width = 0);

/// The six numbers of a frame as the host's decoder reads them (drivers::parse_val_line with
/// the protocol's tags), or nullopt when the host would drop the line.
std::optional<std::array<double, 6>> parse_val_location(ValProtocol protocol,
                                                        std::string_view frame);

}  // namespace gazed::sim
