#include "gazed/drivers/robotalk.hpp"

namespace gazed::drivers {

std::optional<ValSample> RobotalkDecoder::push(char byte) {
  switch (framer_.push(byte)) {
    case FrameEvent::none:
      return std::nullopt;
    case FrameEvent::too_long: rejections_.add(ValLineReject::too_long); return std::nullopt;
    case FrameEvent::line:
      break;
  }
  const ValLine line = parse_val_line(framer_.line(), kRobotalkSyntax);
  if (line.kind != ValLine::Kind::sample) {
    // robotalk has no refusal line: parse_val_line only returns samples or rejections here.
    rejections_.add(line.reason);
    return std::nullopt;
  }
  ++frames_;
  return line.sample;
}

std::optional<RobotalkLine> encode_robotalk(const ValSample& sample, int decimals) {
  if (decimals < 0 || decimals > 6 || !val_sample_in_range(sample)) return std::nullopt;
  RobotalkLine out;
  out.push_back(sample.kind == ValSample::Kind::compound ? 'C' : 'P');
  for (double v : sample.values) {
    out.push_back(' ');
    if (!append_fixed(out, v, decimals)) return std::nullopt;
  }
  if (!out.append("\r\n")) return std::nullopt;
  return out;
}

}  // namespace gazed::drivers
