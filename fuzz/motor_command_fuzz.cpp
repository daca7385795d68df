// The controller's command decoder (what the simulator serves): one result per non-empty
// line, and every command it accepts re-encodes to the same thousandths.
#include "fuzz_input.hpp"
#include "gazed/drivers/motor_codec.hpp"

#include <cmath>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  const std::uint8_t which = in.byte() % 4U;
  const AxisSet axes = which == 3 ? AxisSet::all() : AxisSet::only(kAxes[which]);
  MotorCommandDecoder d(axes);
  for (char c : in.rest()) {
    const auto l = d.push(c);
    if (!l || !l->command) continue;
    const MotorCommand& cmd = *l->command;
    const bool valued = cmd.kind == MotorCommand::Kind::velocity || cmd.kind == MotorCommand::Kind::slew;
    if (cmd.kind != MotorCommand::Kind::stop && cmd.kind != MotorCommand::Kind::query) {
      check(axes.contains(cmd.axis), "an axis the controller does not drive");
    }
    check(std::isfinite(cmd.value), "a non-finite value");
    if (valued && std::fabs(cmd.value) >= kMotorValueLimit) continue;  // a long digit string: the controller's E2
    const auto line = encode_motor_command(cmd);
    check(line.has_value(), "an accepted command cannot be encoded");
    MotorCommandDecoder again(axes);
    std::optional<MotorCommandLine> back;
    for (char x : line->view()) {
      if (auto b = again.push(x)) back = b;
    }
    check(back && back->command && back->command->kind == cmd.kind, "a command did not survive a round trip");
    if (valued) check(to_thousandths(back->command->value) == to_thousandths(cmd.value), "value round trip");
  }
  return 0;
}
