// The head file (config::parse_head_yaml, what head.profile and gazekin --profile read): no
// crash, no exception; a geometry or errors, never both; every error names the source; a
// geometry accepted has finite offsets within ±5000 mm and ranges with min < max.
#include "fuzz_input.hpp"
#include "gazed/config/head_file.hpp"

#include <cmath>

using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  const auto r = gazed::config::parse_head_yaml(in.rest(), "head.yaml");
  check(r.ok() != !r.errors.empty(), "a head file both accepted and refused (or neither)");
  for (const std::string& e : r.errors)
    check(e.rfind("head.yaml", 0) == 0 && e.size() > 10, "an error that does not name the file");
  if (!r.ok()) return 0;
  const auto& g = *r.geometry;
  for (double v : {g.alt_offset, g.tool_x_offset, g.tool_y_offset, g.tool_z_offset, g.left_offset,
                   g.right_offset, g.az_offset})
    check(std::isfinite(v) && std::fabs(v) <= 5000.0, "an offset out of range accepted");
  check(std::isfinite(g.tilt.min) && std::isfinite(g.tilt.max) && g.tilt.min < g.tilt.max,
        "a tilt range accepted that is not [min < max]");
  check(std::isfinite(g.pan.min) && std::isfinite(g.pan.max) && g.pan.min < g.pan.max,
        "a pan range accepted that is not [min < max]");
  return 0;
}
