#include "gazed/drivers/motor_codec.hpp"

#include <charconv>
#include <cmath>

namespace gazed::drivers {

namespace {

constexpr std::int64_t kThousandthsLimit = 100'000'000;  // kMotorValueLimit * 1000

char command_letter(MotorCommand::Kind kind) {
  switch (kind) {
    case MotorCommand::Kind::velocity: return 'V';
    case MotorCommand::Kind::slew: return 'A';
    case MotorCommand::Kind::position: return 'P';
    case MotorCommand::Kind::stop: return 'S';
    case MotorCommand::Kind::query: return 'Q';
  }
  return '?';
}

}  // namespace

std::optional<Axis> axis_from_letter(char letter) {
  switch (letter) {
    case 'T': return Axis::tilt;
    case 'L': return Axis::left;
    case 'R': return Axis::right;
    default: return std::nullopt;
  }
}

std::optional<std::int64_t> to_thousandths(double value) {
  if (!std::isfinite(value) || std::fabs(value) >= kMotorValueLimit) return std::nullopt;
  const std::int64_t t = std::llround(value * 1000.0);
  if (t >= kThousandthsLimit || t <= -kThousandthsLimit) return std::nullopt;
  return t;
}

std::optional<MotorLine> encode_motor_command_thousandths(MotorCommand::Kind kind, Axis axis,
                                                          std::int64_t thousandths) {
  MotorLine out;
  out.push_back(command_letter(kind));
  switch (kind) {
    case MotorCommand::Kind::velocity:
    case MotorCommand::Kind::slew:
      if (thousandths >= kThousandthsLimit || thousandths <= -kThousandthsLimit) return std::nullopt;
      out.push_back(axis_letter(axis));
      out.push_back(' ');
      if (!append_thousandths(out, thousandths)) return std::nullopt;
      break;
    case MotorCommand::Kind::position:
      out.push_back(axis_letter(axis));
      break;
    case MotorCommand::Kind::stop:
    case MotorCommand::Kind::query:
      break;
  }
  out.push_back('\r');
  return out;
}

std::optional<MotorLine> encode_motor_command(const MotorCommand& command) {
  std::int64_t thousandths = 0;
  if (command.kind == MotorCommand::Kind::velocity || command.kind == MotorCommand::Kind::slew) {
    const auto t = to_thousandths(command.value);
    if (!t) return std::nullopt;
    thousandths = *t;
  }
  return encode_motor_command_thousandths(command.kind, command.axis, thousandths);
}

std::size_t motor_command_bytes(const MotorCommand& command) {
  const auto line = encode_motor_command(command);
  return line ? line->size() : 0;
}

std::size_t motor_reply_bytes(const MotorReply& reply) {
  const auto line = encode_motor_reply(reply);
  return line ? line->size() : 0;
}

std::optional<MotorLine> encode_motor_reply(const MotorReply& reply) {
  MotorLine out;
  switch (reply.kind) {
    case MotorReply::Kind::ack:
      out.append("K");
      break;
    case MotorReply::Kind::position: {
      const auto t = to_thousandths(reply.value);
      if (!t) return std::nullopt;
      out.push_back('P');
      out.push_back(axis_letter(reply.axis));
      out.push_back(' ');
      if (!append_thousandths(out, *t)) return std::nullopt;
      break;
    }
    case MotorReply::Kind::state: {
      if (reply.free_slots < 0 || reply.free_slots > kMotorFreeSlotsMax) return std::nullopt;
      out.append(reply.fault ? "Q FAULT " : "Q OK ");
      std::array<char, 8> buf{};
      const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), reply.free_slots);
      if (ec != std::errc()) return std::nullopt;
      out.append(std::string_view(buf.data(), static_cast<std::size_t>(ptr - buf.data())));
      break;
    }
    case MotorReply::Kind::error_syntax:
      out.append("E1");
      break;
    case MotorReply::Kind::error_range:
      out.append("E2");
      break;
    case MotorReply::Kind::error_fault:
      out.append("E3");
      break;
  }
  out.append("\r\n");
  return out;
}

// ---------------------------------------------------------------------------------------------

MotorReplyLine parse_motor_reply(std::string_view line) {
  MotorReplyLine out;
  auto reject = [&out](MotorReplyReject r) {
    out.reply.reset();
    out.reason = r;
    return out;
  };
  if (line.size() > kMotorLineMaxBytes) return reject(MotorReplyReject::too_long);
  const auto f = split_fields<4>(line);
  if (f.count == 0) return reject(MotorReplyReject::unknown_reply);
  const std::string_view head = f.field[0];
  MotorReply r;
  if (head == "K" || head == "E1" || head == "E2" || head == "E3") {
    if (f.count != 1) return reject(MotorReplyReject::field_count);
    r.kind = head == "K"    ? MotorReply::Kind::ack
             : head == "E1" ? MotorReply::Kind::error_syntax
             : head == "E2" ? MotorReply::Kind::error_range
                            : MotorReply::Kind::error_fault;
  } else if (head.size() == 2 && head[0] == 'P' && axis_from_letter(head[1])) {
    if (f.count != 2) return reject(MotorReplyReject::field_count);
    const auto d = parse_decimal(f.field[1]);
    if (!d) return reject(MotorReplyReject::not_a_number);
    if (std::fabs(d->value) > 360.0) return reject(MotorReplyReject::out_of_range);
    r.kind = MotorReply::Kind::position;
    r.axis = *axis_from_letter(head[1]);
    r.value = d->value;
  } else if (head == "Q") {
    if (f.count != 3) return reject(MotorReplyReject::field_count);
    if (f.field[1] != "OK" && f.field[1] != "FAULT") return reject(MotorReplyReject::unknown_reply);
    const auto d = parse_decimal(f.field[2]);
    if (!d || d->has_point || d->value < 0 || f.field[2][0] == '-') return reject(MotorReplyReject::not_a_number);
    if (d->value > kMotorFreeSlotsMax) return reject(MotorReplyReject::out_of_range);
    r.kind = MotorReply::Kind::state;
    r.fault = f.field[1] == "FAULT";
    r.free_slots = static_cast<int>(d->value);
  } else {
    return reject(MotorReplyReject::unknown_reply);
  }
  out.reply = r;
  return out;
}

std::optional<MotorReply> MotorReplyDecoder::push(char byte) {
  last_ended_line_ = false;
  switch (framer_.push(byte)) {
    case FrameEvent::none:
      return std::nullopt;
    case FrameEvent::too_long:
      rejections_.add(MotorReplyReject::too_long);
      last_ended_line_ = true;
      return std::nullopt;
    case FrameEvent::line:
      break;
  }
  last_ended_line_ = true;
  const MotorReplyLine line = parse_motor_reply(framer_.line());
  if (!line.reply) {
    rejections_.add(line.reason);
    return std::nullopt;
  }
  return line.reply;
}

// ---------------------------------------------------------------------------------------------

MotorCommandLine parse_motor_command(std::string_view line, AxisSet axes) {
  MotorCommandLine out;
  auto reject = [&out](MotorCommandReject r) {
    out.command.reset();
    out.reason = r;
    return out;
  };
  if (line.size() > kMotorLineMaxBytes) return reject(MotorCommandReject::too_long);
  const auto f = split_fields<3>(line);
  if (f.count == 0) return reject(MotorCommandReject::unknown_command);
  const std::string_view head = f.field[0];
  MotorCommand c;
  if (head == "S" || head == "Q") {
    if (f.count != 1) return reject(MotorCommandReject::field_count);
    c.kind = head == "S" ? MotorCommand::Kind::stop : MotorCommand::Kind::query;
    out.command = c;
    return out;
  }
  if (head.size() < 1 || (head[0] != 'V' && head[0] != 'A' && head[0] != 'P')) {
    return reject(MotorCommandReject::unknown_command);
  }
  if (head.size() != 2) return reject(MotorCommandReject::wrong_axis);
  const auto axis = axis_from_letter(head[1]);
  if (!axis || !axes.contains(*axis)) return reject(MotorCommandReject::wrong_axis);
  c.axis = *axis;
  if (head[0] == 'P') {
    if (f.count != 1) return reject(MotorCommandReject::field_count);
    c.kind = MotorCommand::Kind::position;
    out.command = c;
    return out;
  }
  if (f.count != 2) return reject(MotorCommandReject::field_count);
  const auto d = parse_decimal(f.field[1]);
  if (!d) return reject(MotorCommandReject::not_a_number);
  if (d->fraction_digits > 3) return reject(MotorCommandReject::too_many_decimals);
  c.kind = head[0] == 'V' ? MotorCommand::Kind::velocity : MotorCommand::Kind::slew;
  c.value = d->value;
  out.command = c;
  return out;
}

std::optional<MotorCommandLine> MotorCommandDecoder::push(char byte) {
  MotorCommandLine out;
  switch (framer_.push(byte)) {
    case FrameEvent::none:
      return std::nullopt;
    case FrameEvent::too_long:
      out.reason = MotorCommandReject::too_long;
      rejections_.add(out.reason);
      return out;
    case FrameEvent::line:
      break;
  }
  if (split_fields<1>(framer_.line()).count == 0) return std::nullopt;  // empty line: no reply
  out = parse_motor_command(framer_.line(), axes_);
  if (!out.command) rejections_.add(out.reason);
  return out;
}

}  // namespace gazed::drivers
