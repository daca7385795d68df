// The host's motor link driven by arbitrary requests (NaN and infinite values included),
// arbitrary replies and arbitrary time steps. Never more unanswered commands than the window,
// every line written is a well-formed command with a finite value within the limits, and the
// link never waits (stopping, unresponsive) with nothing unanswered.
#include "fuzz_input.hpp"
#include "gazed/drivers/motor_link.hpp"

#include <cmath>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  MotorLinkConfig config;
  const std::uint8_t setup = in.byte();
  config.window = 1 + (setup & 7U);
  config.suppress_repeats = (setup & 8U) != 0;
  config.position_period_s = (setup & 16U) != 0 ? 0.05 : 0.0;
  if ((setup & 32U) != 0) config.axes = AxisSet::only(kAxes[(setup >> 6U) % 3U]);
  check(!validate(config).has_value(), "the fuzzer's configuration is valid");
  MotorLink link(config);
  MotorCommandDecoder controller(config.axes);
  double now = 0;
  while (!in.empty()) {
    const std::uint8_t op = in.byte();
    const Axis axis = kAxes[(op >> 4U) % 3U];
    switch (op & 7U) {
      case 0: link.set_velocity(axis, in.raw_double()); break;
      case 1: link.set_velocity(axis, static_cast<double>(static_cast<std::int8_t>(in.byte())) * 1.5); break;
      case 2: link.slew_to(axis, in.raw_double()); break;
      case 3: link.stop(); break;
      case 4: link.request_state(); break;
      case 5: now += static_cast<double>(in.byte()) * 0.002; break;
      default:
        link.on_bytes(in.text(1 + (op >> 3U)), now, [](const MotorLinkReport& r) {
          check(std::isfinite(r.command.value), "a report with a non-finite command");
        });
    }
    while (auto line = link.poll(now)) {
      const int limit = link.state() == MotorLinkState::unresponsive ? 1 : config.window;
      check(link.unanswered() <= limit, "more unanswered commands than the window");
      std::size_t results = 0;
      for (char c : line->view()) {
        const auto l = controller.push(c);
        if (!l) continue;
        ++results;
        check(l->command.has_value(), "the link wrote a line the controller cannot read");
        const MotorCommand& cmd = *l->command;
        check(std::isfinite(cmd.value), "a non-finite value on the wire");
        if (cmd.kind == MotorCommand::Kind::velocity) check(std::fabs(cmd.value) <= config.limits.velocity_dps, "velocity beyond the limit");
        if (cmd.kind == MotorCommand::Kind::slew) {
          const double lim = cmd.axis == Axis::tilt ? config.limits.tilt_deg : config.limits.pan_deg;
          check(std::fabs(cmd.value) <= lim, "slew beyond the limit");
        }
      }
      check(results == 1, "a written line is not exactly one command");
    }
    // Liveness: waiting for an answer only with something unanswered (an S, a probe).
    if (link.state() == MotorLinkState::stopping || link.state() == MotorLinkState::unresponsive) {
      check(link.unanswered() >= 1, "stuck: waiting with nothing unanswered");
    }
  }
  return 0;
}
