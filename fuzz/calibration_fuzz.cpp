// The calibration file (config::load_calibration, read by gazed at start): no crash, no
// exception; refused means every offset 0 and a reason naming the file; accepted means three
// finite offsets within ±kMaxCalibrationOffsetDeg.
#include "fuzz_file.hpp"
#include "fuzz_input.hpp"
#include "gazed/config/calibration.hpp"

#include <cmath>

using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static gazed::fuzz::ScratchDir dir;
  gazed::fuzz::Input in(data, size);
  const std::string path = dir.write("calibration.yaml", in.rest());
  const auto c = gazed::config::load_calibration(path);
  if (!c.ok()) {
    for (double o : c.offsets_deg) check(o == 0.0, "a refused file applied an offset");
    check(c.error_message().rfind(path, 0) == 0, "a refusal that does not name the file");
    return 0;
  }
  for (double o : c.offsets_deg)
    check(std::isfinite(o) && std::fabs(o) <= gazed::config::kMaxCalibrationOffsetDeg,
          "an offset out of range accepted");
  return 0;
}
