#include "gazed/sim/wire_format.hpp"

#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/val_line.hpp"
#include "gazed/drivers/wire_text.hpp"

namespace gazed::sim {

using drivers::MotorCommand;
using drivers::MotorReply;

std::string format_command(const MotorCommand& c) {
  const auto line = drivers::encode_motor_command(c);
  return line ? std::string(line->view()) : std::string();
}

std::string format_reply(const MotorReply& r) {
  const auto line = drivers::encode_motor_reply(r);
  return line ? std::string(line->view()) : std::string();
}

namespace {

std::string format_val_line(ValProtocol protocol, bool precision, const std::array<double, 6>& v,
                            int decimals, int width) {
  const bool robotalk = protocol == ValProtocol::robotalk;
  const drivers::ValLineSyntax& syntax =
      robotalk ? drivers::kRobotalkSyntax : drivers::kProbocomSyntax;
  std::string out(1, precision ? syntax.precision_tag : syntax.compound_tag);
  for (double x : v) {
    char field[48];
    char* end = robotalk ? drivers::format_fixed(field, field + sizeof field, x, decimals)
                         : drivers::format_rounded_integer(field, field + sizeof field, x);
    if (end == nullptr) return {};
    const auto n = static_cast<std::size_t>(end - field);
    out.push_back(' ');
    if (width > 0 && n < static_cast<std::size_t>(width))
      out.append(static_cast<std::size_t>(width) - n, ' ');
    out.append(field, n);
  }
  out += "\r\n";
  return out;
}

}  // namespace

std::string format_val_location(ValProtocol protocol, const std::array<double, 6>& v, int width) {
  return format_val_line(protocol, false, v, 1, width);
}

std::string format_val_joints(ValProtocol protocol, const std::array<double, 6>& joints_deg,
                              int decimals, int width) {
  return format_val_line(protocol, true, joints_deg, decimals, width);
}

std::optional<std::array<double, 6>> parse_val_location(ValProtocol protocol,
                                                        std::string_view frame) {
  // The framer hands the parser the line without its LF and one CR before it.
  if (!frame.empty() && frame.back() == '\n') frame.remove_suffix(1);
  if (!frame.empty() && frame.back() == '\r') frame.remove_suffix(1);
  const drivers::ValLine line =
      drivers::parse_val_line(frame, protocol == ValProtocol::robotalk ? drivers::kRobotalkSyntax
                                                                       : drivers::kProbocomSyntax);
  if (line.kind != drivers::ValLine::Kind::sample) return std::nullopt;
  return line.sample.values;
}

}  // namespace gazed::sim
