#pragma once
// The bytes the simulated devices and the simulated host put on the lines, as PROTOCOLS.md
// fixes them, so that wire times come from real lengths. (Decoding is drivers/'s business.)

#include "gazed/drivers/protocol_types.hpp"

#include <array>
#include <cstddef>
#include <string>

namespace gazed::sim {

/// `V<axis> <deg/s>\r`, `A<axis> <deg>\r` (three fraction digits), `P<axis>\r`, `S\r`, `Q\r`.
std::string format_command(const drivers::MotorCommand& command);
/// `K\r\n`, `P<axis> <deg>\r\n`, `Q <OK|FAULT> <free>\r\n`, `E1\r\n`, `E2\r\n`, `E3\r\n`.
std::string format_reply(const drivers::MotorReply& reply);

/// The lengths of the two above, counted without formatting (the run's hot path).
std::size_t command_bytes(const drivers::MotorCommand& command);
std::size_t reply_bytes(const drivers::MotorReply& reply);

enum class ValProtocol : unsigned char { robotalk, probocom };

/// What VAL prints for a compound transformation (X, Y, Z mm, O, A, T deg): robotalk
/// `C <X> <Y> <Z> <O> <A> <T>\r\n` with one decimal; probocom `L ...\r\n` with integers.
/// field_width 0 prints each number as short as it goes (VAL's plain output); N > 0 right-aligns
/// each in N columns (a formatted TYPE), so that every frame has the same length.
std::string format_val_location(ValProtocol protocol, const std::array<double, 6>& val,
                                int field_width = 0);

/// The six numbers of a frame formatted above, as the host reads them.
std::array<double, 6> parse_val_location(const std::string& frame);

}  // namespace gazed::sim
