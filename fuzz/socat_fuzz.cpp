// The socat -v -x transcript parser: no crash; what it accepts is in time order and converts
// to gazecap 1 and back unchanged.
#include "fuzz_input.hpp"
#include "gazed/drivers/capture.hpp"

#include <sstream>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  SocatOptions o;
  o.microseconds_in_nine_digits = (in.byte() & 1U) == 0;
  const auto p = parse_socat_transcript(in.rest(), o);
  if (!p.ok()) return 0;
  double last = 0;
  for (const auto& r : p.capture.records) {
    check(!r.bytes.empty() && r.t_s >= last, "an empty or out-of-order record");
    last = r.t_s;
  }
  std::ostringstream out;
  check(!write_capture(out, p.capture).has_value(), "a transcript cannot be written as gazecap");
  const auto q = parse_capture(out.str());
  check(q.ok() && q.capture.records.size() == p.capture.records.size(), "gazecap of a transcript does not parse");
  for (std::size_t i = 0; i < q.capture.records.size(); ++i) {
    check(q.capture.records[i].bytes == p.capture.records[i].bytes, "bytes changed");
  }
  return 0;
}
