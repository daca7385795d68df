// The gazecap 1 parser: no crash; whatever it accepts writes back and parses to the same.
#include "fuzz_input.hpp"
#include "gazed/drivers/capture.hpp"

#include <sstream>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  const auto p = parse_capture(in.rest());
  if (!p.ok()) {
    check(p.error->line >= 1 && !p.error->message.empty(), "an error without a line or message");
    return 0;
  }
  std::ostringstream out;
  check(!write_capture(out, p.capture).has_value(), "a parsed capture cannot be written");
  const auto q = parse_capture(out.str());
  check(q.ok(), "a written capture does not parse");
  check(q.capture.header == p.capture.header, "header changed in a round trip");
  check(q.capture.records == p.capture.records, "records changed in a round trip");
  check(q.capture.events == p.capture.events, "events changed in a round trip");
  return 0;
}
