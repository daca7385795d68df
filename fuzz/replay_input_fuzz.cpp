// gazereplay's inputs (replay::load_input: a gazecap 1 capture or a `socat -v -x` transcript,
// detected by the first line) and what it does with them: the steps in time order, then the
// Engine on the virtual clock and the comparison with the capture's tx records. No crash, no
// exception but the documented runtime_error; a refusal says where and why; steps never go
// back in time. Replays are bounded to captures of <= 30 s (a longer one takes its time by
// design: the virtual clock ticks at every deadline).
#include "fuzz_file.hpp"
#include "fuzz_input.hpp"
#include "gazed/config/load.hpp"
#include "gazed/replay/replay.hpp"

#include <stdexcept>

using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static gazed::fuzz::ScratchDir dir;
  static const gazed::config::Config config = *gazed::config::parse_config("", "gazed.yaml").config;
  gazed::fuzz::Input in(data, size);
  const std::uint8_t flags = in.byte();
  const std::string path = dir.write("input", in.rest());
  gazed::replay::Input input;
  const auto error = gazed::replay::load_input(gazed::replay::SocatInput{path}, {},
                                               (flags & 1U) ? 1.0 : -1.0, input);
  if (error) {
    check(!error->message.empty(), "a refusal without a message");
    return 0;
  }
  double last = -1e300;
  for (const auto& step : input.steps()) {
    check(step.t_s >= last, "steps out of time order");
    check((step.record != nullptr) != (step.event != nullptr), "a step neither record nor event");
    last = step.t_s;
  }
  if (!(input.end_s <= 30.0)) return 0;
  try {
    const auto chunks = gazed::replay::replay_virtual(input, config, {}, {}, (flags & 2U) != 0);
    const auto got = gazed::replay::commands_of(chunks);
    const auto expected = gazed::replay::commands_of(gazed::replay::tx_of(input.capture));
    (void)gazed::replay::compare(expected, got, {}, input.end_s);
  } catch (const std::runtime_error&) {
    // A configuration the capture cannot be replayed with (documented).
  }
  return 0;
}
