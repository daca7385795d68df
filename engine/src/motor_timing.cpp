#include "gazed/engine/motor_timing.hpp"

#include "gazed/control/wire.hpp"
#include "gazed/drivers/motor_codec.hpp"

#include <algorithm>

namespace gazed::engine {

namespace {

/// Where the engine reckons with a frame it has not seen, it takes PROTOCOLS.md's examples as
/// the codec frames them: a velocity command "VL -5.730\r" (10 bytes) for each unanswered
/// command, and a read-back "PT -12.345\r\n" (12 bytes). The true length of a reply is known
/// when it arrives, but these estimates are what the committed captures were recorded with:
/// the true one moves a read-back's time by up to 2 ms and the commands by up to 0.2 deg/s
/// (tried on tests/captures), so that change is a tuning of its own.
double example_command_bytes() {
  static const double bytes = static_cast<double>(
      drivers::encode_motor_command(
          drivers::MotorCommand{drivers::MotorCommand::Kind::velocity, kin::Axis::left, -5.73})
          ->size());
  return bytes;
}

double example_readback_bytes() {
  drivers::MotorReply reply;
  reply.kind = drivers::MotorReply::Kind::position;
  reply.value = -12.345;
  static const double bytes = static_cast<double>(drivers::encode_motor_reply(reply)->size());
  return bytes;
}

}  // namespace

double motor_wire_s(const config::MotorsConfig& motors, double bytes) {
  return control::wire_time_s(bytes, motors.baud, motors.bits_per_byte());
}

control::MotorLineTiming motor_line_timing(const drivers::MotorLinks& links,
                                           const std::array<double, 3>& commanded_dps,
                                           const config::MotorsConfig& motors) {
  control::MotorLineTiming line;
  const double command_s = motor_wire_s(motors, example_command_bytes());
  for (std::size_t i = 0; i < links.line_count(); ++i)
    line.backlog_s = std::max(line.backlog_s, links.line(i).unanswered() * command_s);
  // Each axis's next command estimated by its last one, framed by the codec.
  for (kin::Axis a : kin::kAxes) {
    const std::size_t i = kin::axis_index(a);
    const auto frame = drivers::encode_motor_command(
        drivers::MotorCommand{drivers::MotorCommand::Kind::velocity, a, commanded_dps[i]});
    line.command_wire_s[i] = frame ? motor_wire_s(motors, static_cast<double>(frame->size())) : 0.0;
  }
  return line;
}

double readback_measured_s(const drivers::MotorLinkReport& report,
                           const config::MotorsConfig& motors) {
  return report.received_s - motor_wire_s(motors, example_readback_bytes());
}

}  // namespace gazed::engine
