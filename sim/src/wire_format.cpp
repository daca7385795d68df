#include "gazed/sim/wire_format.hpp"

#include "gazed/control/wire.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace gazed::sim {

using drivers::MotorCommand;
using drivers::MotorReply;

namespace {

__attribute__((format(printf, 1, 2))) std::string printed(const char* format, ...) {
  char buffer[128];
  std::va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return std::string(buffer, n > 0 ? static_cast<std::size_t>(n) : 0U);
}

}  // namespace

std::string format_command(const MotorCommand& c) {
  const char axis = drivers::axis_letter(c.axis);
  switch (c.kind) {
    case MotorCommand::Kind::velocity: return printed("V%c %.3f\r", axis, c.value);
    case MotorCommand::Kind::slew: return printed("A%c %.3f\r", axis, c.value);
    case MotorCommand::Kind::position: return printed("P%c\r", axis);
    case MotorCommand::Kind::stop: return "S\r";
    case MotorCommand::Kind::query: return "Q\r";
  }
  return "?\r";
}

std::string format_reply(const MotorReply& r) {
  switch (r.kind) {
    case MotorReply::Kind::ack: return "K\r\n";
    case MotorReply::Kind::position: return printed("P%c %.3f\r\n", drivers::axis_letter(r.axis), r.value);
    case MotorReply::Kind::state: return printed("Q %s %d\r\n", r.fault ? "FAULT" : "OK", r.free_slots);
    case MotorReply::Kind::error_syntax: return "E1\r\n";
    case MotorReply::Kind::error_range: return "E2\r\n";
    case MotorReply::Kind::error_fault: return "E3\r\n";
  }
  return "E1\r\n";
}

std::size_t command_bytes(const MotorCommand& c) {
  switch (c.kind) {
    case MotorCommand::Kind::velocity:
    case MotorCommand::Kind::slew:
      // "V<axis> <value>\r": the same shape as control's velocity command count.
      return static_cast<std::size_t>(control::velocity_command_bytes(control::round_velocity_dps(c.value)));
    case MotorCommand::Kind::position: return 3;
    case MotorCommand::Kind::stop:
    case MotorCommand::Kind::query: return 2;
  }
  return format_command(c).size();
}

std::size_t reply_bytes(const MotorReply& r) {
  switch (r.kind) {
    case MotorReply::Kind::ack: return 3;
    case MotorReply::Kind::position:
      // "P<axis> <value>\r\n" is one byte longer than "V<axis> <value>\r".
      return static_cast<std::size_t>(control::velocity_command_bytes(control::round_velocity_dps(r.value))) + 1;
    case MotorReply::Kind::error_syntax:
    case MotorReply::Kind::error_range:
    case MotorReply::Kind::error_fault: return 4;
    case MotorReply::Kind::state: break;
  }
  return format_reply(r).size();
}

std::string format_val_location(ValProtocol protocol, const std::array<double, 6>& v, int width) {
  const int w = width > 0 ? width : 1;
  if (protocol == ValProtocol::robotalk)
    return printed("C %*.1f %*.1f %*.1f %*.1f %*.1f %*.1f\r\n", w, v[0], w, v[1], w, v[2], w, v[3], w, v[4], w, v[5]);
  return printed("L %*.0f %*.0f %*.0f %*.0f %*.0f %*.0f\r\n", w, v[0], w, v[1], w, v[2], w, v[3], w, v[4], w, v[5]);
}

std::array<double, 6> parse_val_location(const std::string& frame) {
  std::array<double, 6> v{};
  const char* p = frame.c_str() + 1;  // past the tag
  for (double& x : v) {
    char* end = nullptr;
    x = std::strtod(p, &end);
    p = end;
  }
  return v;
}

}  // namespace gazed::sim
