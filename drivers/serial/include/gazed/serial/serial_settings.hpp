#pragma once
// Line settings of a serial port and their translation to termios.
//
// PROTOCOLS.md: every link is RS-232, 9600 baud, 8 data bits, no parity, 1 stop bit, no flow
// control by default, every setting configurable. docs/serial.md lists the settings and what
// each one does to the termios flags.

#include "gazed/common/enum_names.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <termios.h>

namespace gazed::serial {

/// Names as in the configuration and describe() ("none", "even", ...); read them back with
/// common::enum_from_name<Parity>.
enum class Parity { none, even, odd };
constexpr auto enum_names(Parity) {
  return common::make_enum_names<Parity>({"none", "even", "odd"});
}
inline std::string_view to_string(Parity parity) {
  return common::enum_name(parity, "(invalid parity)");
}

enum class FlowControl { none, rtscts, xonxoff };
constexpr auto enum_names(FlowControl) {
  return common::make_enum_names<FlowControl>({"none", "rtscts", "xonxoff"});
}
inline std::string_view to_string(FlowControl flow_control) {
  return common::enum_name(flow_control, "(invalid flow control)");
}

/// How a line is framed on the wire. Boundary units are in the names (baud is bits per second).
struct SerialSettings {
  unsigned baud =
      9600;           ///< one of the standard rates 50..4000000 (those with a termios B-constant)
  int data_bits = 8;  ///< 5..8
  Parity parity = Parity::none;
  int stop_bits = 1;  ///< 1 or 2
  FlowControl flow_control = FlowControl::none;

  friend bool operator==(const SerialSettings&, const SerialSettings&) = default;
};

/// The termios B-constant of a rate in bits per second, or nothing if the rate is not standard
/// (B0, which means "hang up", is not a rate and is refused too).
std::optional<speed_t> baud_constant(unsigned baud);

/// The rate in bits per second of a termios B-constant, or nothing for B0 / unknown constants.
std::optional<unsigned> baud_from_constant(speed_t constant);

/// Every problem with the settings, each naming the field and the value it refused; empty when
/// the settings can be applied.
std::vector<std::string> validate(const SerialSettings& settings);

/// Writes the settings into `tio` on top of raw mode (cfmakeraw): the character size, parity
/// (with input parity checking), stop bits, flow control, CLOCAL | CREAD, both speeds, and
/// VMIN = 1, VTIME = 0. Returns false and leaves `tio` untouched if validate() finds a problem.
///
/// VMIN = 1, VTIME = 0 with an O_NONBLOCK descriptor: read() returns what is there or EAGAIN,
/// never blocks, and never returns 0 for "nothing yet" (VMIN = 0 would, and Asio reads a 0 as
/// end of file). Readiness is signalled from the first byte.
bool to_termios(const SerialSettings& settings, termios& tio);

/// The fields of `tio` that to_termios() sets, compared with `settings`; one message per field
/// that differs ("baud: asked 115200, device has 9600"). Used to check that a device accepted
/// the settings: tcsetattr() succeeds if any one change was made.
std::vector<std::string> compare_termios(const SerialSettings& settings, const termios& tio);

/// "9600 8N1 none": rate, data bits, parity letter, stop bits, flow control.
std::string describe(const SerialSettings& settings);

}  // namespace gazed::serial
