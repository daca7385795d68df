#include "gazed/drivers/probocom.hpp"

#include <charconv>
#include <cmath>

namespace gazed::drivers {

std::string_view encode_probocom_request(ProbocomRequest request) {
  return request == ProbocomRequest::location ? "L\r" : "J\r";
}

std::optional<ProbocomReply> ProbocomReplyDecoder::push(char byte) {
  last_too_long_ = false;
  last_ended_line_ = false;
  switch (framer_.push(byte)) {
    case FrameEvent::none:
      return std::nullopt;
    case FrameEvent::too_long:
      rejections_.add(ValLineReject::too_long);
      last_too_long_ = true;
      return std::nullopt;
    case FrameEvent::line:
      last_ended_line_ = true;
      break;
  }
  const ValLine line = parse_val_line(framer_.line(), kProbocomSyntax);
  switch (line.kind) {
    case ValLine::Kind::rejected:
      rejections_.add(line.reason);
      return std::nullopt;
    case ValLine::Kind::refusal:
      return ProbocomReply{ProbocomReply::Kind::refusal, {}};
    case ValLine::Kind::sample:
      break;
  }
  return ProbocomReply{ProbocomReply::Kind::sample, line.sample};
}

std::optional<ProbocomQuery> ProbocomRequestDecoder::push(char byte) {
  switch (framer_.push(byte)) {
    case FrameEvent::none:
      return std::nullopt;
    case FrameEvent::too_long:
      return ProbocomQuery{};
    case FrameEvent::line:
      break;
  }
  const auto fields = split_fields<2>(framer_.line());
  if (fields.count == 0) return std::nullopt;  // an empty line (the LF of a CR LF)
  if (fields.count == 1 && fields.field[0] == "L") return ProbocomQuery{true, ProbocomRequest::location};
  if (fields.count == 1 && fields.field[0] == "J") return ProbocomQuery{true, ProbocomRequest::joints};
  return ProbocomQuery{};
}

std::optional<ProbocomLine> encode_probocom_reply(const ValSample& sample) {
  if (!val_sample_in_range(sample)) return std::nullopt;
  ProbocomLine out;
  out.push_back(sample.kind == ValSample::Kind::compound ? 'L' : 'J');
  for (double v : sample.values) {
    std::array<char, 16> buf{};
    // In range, so |v| <= 3000: at most "-3000".
    const char* end = format_rounded_integer(buf.data(), buf.data() + buf.size(), v);
    if (end == nullptr) return std::nullopt;
    out.push_back(' ');
    out.append(std::string_view(buf.data(), static_cast<std::size_t>(end - buf.data())));
  }
  out.append("\r\n");
  return out;
}

// ---------------------------------------------------------------------------------------------

std::optional<std::string> validate(const ProbocomPollerConfig& config) {
  if (!std::isfinite(config.rate_hz) || config.rate_hz <= 0 || config.rate_hz > 1000) {
    return "probocom rate_hz must be in (0, 1000], got " + std::to_string(config.rate_hz);
  }
  if (!std::isfinite(config.reply_timeout_s) || config.reply_timeout_s <= 0 || config.reply_timeout_s > 60) {
    return "probocom reply_timeout_s must be in (0, 60], got " + std::to_string(config.reply_timeout_s);
  }
  return std::nullopt;
}

ProbocomPoller::ProbocomPoller(const ProbocomPollerConfig& config)
    : config_(config), period_s_(1.0 / config.rate_hz) {}

std::optional<std::string_view> ProbocomPoller::poll(double now_s) {
  if (!started_) {
    started_ = true;
    next_send_s_ = now_s;
  }
  expire(now_s);
  if (outstanding_ || now_s < next_send_s_) return std::nullopt;

  outstanding_ = true;
  sent_s_ = now_s;
  // Next grid point strictly after now: grid points already passed are skipped.
  const double behind = std::floor((now_s - next_send_s_) / period_s_);
  next_send_s_ += (behind + 1.0) * period_s_;
  if (next_send_s_ <= now_s) next_send_s_ = now_s + period_s_;  // rounding at huge times
  events_.add(ProbocomEvent::request_sent);
  return encode_probocom_request(config_.request);
}

double ProbocomPoller::next_deadline_s() const {
  if (!started_) return 0.0;  // due at once, and finite (a timer can be set on it)
  if (outstanding_) return sent_s_ + config_.reply_timeout_s;
  return next_send_s_;
}

std::optional<std::string> ProbocomPoller::set_rate_hz(double rate_hz) {
  ProbocomPollerConfig next = config_;
  next.rate_hz = rate_hz;
  if (auto e = validate(next)) return e;
  config_ = next;
  period_s_ = 1.0 / rate_hz;
  if (started_) next_send_s_ = sent_s_ + period_s_;
  return std::nullopt;
}

void ProbocomPoller::expire(double now_s) {
  if (outstanding_ && now_s - sent_s_ >= config_.reply_timeout_s) {
    events_.add(ProbocomEvent::timeout);
    outstanding_ = false;
  }
}

bool ProbocomPoller::line_answers_request() const { return outstanding_ && line_start_s_ >= sent_s_; }

std::optional<ProbocomSample> ProbocomPoller::push(char byte, double now_s) {
  expire(now_s);  // a reply 250 ms late answers nothing, even if poll() was not called since
  if (decoder_.at_line_start()) line_start_s_ = now_s;
  const auto reply = decoder_.push(byte);
  if (decoder_.last_was_too_long()) {
    if (line_answers_request()) outstanding_ = false;  // answered, with garbage
    events_.add(ProbocomEvent::invalid_reply);
    return std::nullopt;
  }
  if (!decoder_.last_ended_line()) return std::nullopt;

  if (!outstanding_) {
    events_.add(ProbocomEvent::unsolicited);
    return std::nullopt;
  }
  if (!line_answers_request()) {
    events_.add(ProbocomEvent::stale_reply);
    return std::nullopt;
  }
  outstanding_ = false;
  if (!reply) {
    events_.add(ProbocomEvent::invalid_reply);
    return std::nullopt;
  }
  if (reply->kind == ProbocomReply::Kind::refusal) {
    events_.add(ProbocomEvent::refused);
    return std::nullopt;
  }
  const auto expected = config_.request == ProbocomRequest::location ? ValSample::Kind::compound
                                                                      : ValSample::Kind::precision;
  if (reply->sample.kind != expected) {
    events_.add(ProbocomEvent::wrong_kind);
    return std::nullopt;
  }
  events_.add(ProbocomEvent::sample);
  return ProbocomSample{reply->sample, 0.5 * (sent_s_ + now_s), sent_s_, now_s};
}

}  // namespace gazed::drivers
