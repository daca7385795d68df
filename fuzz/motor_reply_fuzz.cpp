// The host's motor reply decoder: every reply it passes on re-encodes and decodes to itself.
#include "fuzz_input.hpp"
#include "gazed/drivers/motor_codec.hpp"

#include <cmath>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  MotorReplyDecoder d;
  for (char c : in.rest()) {
    const auto r = d.push(c);
    if (!r) continue;
    check(d.last_ended_line(), "a reply without the end of its line");
    check(std::isfinite(r->value) && std::fabs(r->value) <= 360.0, "an angle out of range");
    check(r->free_slots >= 0 && r->free_slots <= kMotorFreeSlotsMax, "free slots out of range");
    const auto line = encode_motor_reply(*r);
    check(line.has_value(), "a decoded reply cannot be encoded");
    MotorReplyDecoder again;
    std::optional<MotorReply> back;
    for (char x : line->view()) {
      if (auto b = again.push(x)) back = b;
    }
    check(back.has_value() && back->kind == r->kind, "a reply did not survive a round trip");
    if (r->kind == MotorReply::Kind::position) {
      check(back->axis == r->axis && std::fabs(back->value - r->value) <= 0.0005 + 1e-9, "position round trip");
    }
    if (r->kind == MotorReply::Kind::state) {
      check(back->fault == r->fault && back->free_slots == r->free_slots, "state round trip");
    }
  }
  return 0;
}
