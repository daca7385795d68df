// robotalk decoder: no crash, no hang, bounded memory; every frame passed on is in range and
// survives re-encoding; the frames do not depend on the chunk boundaries.
#include "fuzz_input.hpp"
#include "gazed/drivers/robotalk.hpp"

#include <cmath>
#include <vector>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  const std::uint8_t chunking = in.byte();
  const std::string_view stream = in.rest();

  RobotalkDecoder whole;
  std::vector<ValSample> frames;
  whole.feed(stream, [&frames](const ValSample& s) { frames.push_back(s); });

  // The same bytes in chunks of 1 .. 16 bytes, sizes drawn from the first byte.
  RobotalkDecoder chunked;
  std::size_t k = 0;
  std::size_t step = 1 + (chunking & 15U);
  for (std::size_t pos = 0; pos < stream.size(); pos += step, step = 1 + ((step * 7 + chunking) & 15U)) {
    chunked.feed(stream.substr(pos, step), [&](const ValSample& s) {
      check(k < frames.size() && frames[k].kind == s.kind && frames[k].values == s.values, "chunking changed a frame");
      ++k;
    });
  }
  check(k == frames.size(), "chunking changed the number of frames");
  check(chunked.rejections().counts() == whole.rejections().counts(), "chunking changed the rejections");

  for (const ValSample& s : frames) {
    check(val_sample_in_range(s), "a frame out of range was passed on");
    const auto line = encode_robotalk(s, 6);
    check(line.has_value(), "a decoded frame cannot be encoded");
    RobotalkDecoder again;
    again.push('\n');
    std::size_t n = 0;
    again.feed(line->view(), [&](const ValSample& t) {
      ++n;
      check(t.kind == s.kind, "kind changed in a round trip");
      for (std::size_t i = 0; i < 6; ++i) check(std::fabs(t.values[i] - s.values[i]) <= 5.1e-7, "value changed in a round trip");
    });
    check(n == 1, "an encoded frame did not decode");
  }
  return 0;
}
