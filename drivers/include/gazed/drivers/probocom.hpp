#pragma once
// probocom: the host polls VAL (shared/PROTOCOLS.md "probocom"; TR394 4).
//
//     host:  L\r             VAL:  L <X> <Y> <Z> <O> <A> <T>\r\n    all six rounded to integers
//     host:  J\r             VAL:  J <J1> ... <J6>\r\n              integer degrees
//     host:  anything else\r VAL:  ?\r\n
//
// Both ends are here: the host's request encoder, reply decoder and poller (a sans-IO state
// machine: time is an argument, seconds on a monotonic clock), and VAL's request decoder and
// reply encoder (what the simulator serving a pty speaks).

#include "gazed/common/enum_names.hpp"
#include "gazed/drivers/line_framer.hpp"
#include "gazed/drivers/protocol_types.hpp"
#include "gazed/drivers/val_line.hpp"
#include "gazed/drivers/wire_text.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gazed::drivers {

// ---------------------------------------------------------------------------------------------
// Codecs

/// "L\r" or "J\r".
std::string_view encode_probocom_request(ProbocomRequest request);

/// A reply as decoded on the host.
struct ProbocomReply {
  enum class Kind : std::uint8_t {
    sample,   ///< "L ..." (compound) or "J ..." (precision)
    refusal,  ///< "?": VAL did not know the request
  };
  Kind kind = Kind::sample;
  ValSample sample;
};

/// Host-side streaming reply decoder. The robotalk line rules (length, count, range: see
/// ValLineReject) with the tags L and J; the values may carry decimals although VAL sends
/// integers. Unlike robotalk, bytes before the first LF are not discarded: a reply comes only
/// after a request, and the poller drops a line that began before its request (stale).
class ProbocomReplyDecoder {
 public:
  std::optional<ProbocomReply> push(char byte);
  /// True when the next byte pushed starts a new line.
  bool at_line_start() const { return framer_.at_line_start(); }
  /// True when the last push() ended an overlong line (counted as too_long).
  bool last_was_too_long() const { return last_too_long_; }
  /// True when the last push() completed a line (valid, refusal or rejected; not too_long).
  bool last_ended_line() const { return last_ended_line_; }
  void restart() { framer_.restart(); }
  const ValLineRejectCounters& rejections() const { return rejections_; }
  std::uint64_t skipped_bytes() const { return framer_.skipped_bytes(); }

 private:
  LineFramer<kValLineMaxBytes> framer_{LineEnd::lf, false};
  ValLineRejectCounters rejections_;
  bool last_too_long_ = false;
  bool last_ended_line_ = false;
};

/// VAL side: what a request line asks for.
struct ProbocomQuery {
  bool understood = false;  ///< false: anything else (answered "?\r\n")
  ProbocomRequest request = ProbocomRequest::location;
};

/// VAL-side request decoder: lines end at CR (or LF; empty lines are skipped). "L" and "J"
/// (blanks around them ignored) are understood; any other line, including one longer than
/// 96 bytes, is a query VAL answers with "?".
class ProbocomRequestDecoder {
 public:
  std::optional<ProbocomQuery> push(char byte);

 private:
  LineFramer<kValLineMaxBytes> framer_{LineEnd::cr_or_lf, false};
};

/// A probocom reply line: at most "L -3000 -3000 -3000 -360 -360 -360\r\n".
using ProbocomLine = FixedText<48>;

/// VAL's reply: "L 1300 -98 780 -6 -90 0\r\n" (compound) or "J ..." (precision), each value
/// rounded to the nearest integer, halves away from zero (format_rounded_integer; VAL's probocom
/// rounds the same way, see drivers/val/probocom.pg). Refuses non-finite or out-of-range
/// samples (nullopt).
std::optional<ProbocomLine> encode_probocom_reply(const ValSample& sample);
/// VAL's answer to a request it does not know.
inline constexpr std::string_view kProbocomRefusal = "?\r\n";

// ---------------------------------------------------------------------------------------------
// Poller (host side)

struct ProbocomPollerConfig {
  double rate_hz = 15.0;          ///< requests per second (TR394 4: about 15 Hz)
  double reply_timeout_s = 0.25;  ///< PROTOCOLS.md: no reply 250 ms after the request
  ProbocomRequest request = ProbocomRequest::location;
};
/// An error text naming the bad parameter, or nullopt when the configuration is usable.
std::optional<std::string> validate(const ProbocomPollerConfig& config);

/// What happened on the link; counted, with names for status output.
enum class ProbocomEvent : std::uint8_t {
  request_sent,
  sample,         ///< a valid reply to the outstanding request, passed on
  timeout,        ///< no reply within reply_timeout_s: counted, polled again
  stale_reply,    ///< a reply whose first byte arrived before the outstanding request was sent
  unsolicited,    ///< a reply while no request was outstanding
  wrong_kind,     ///< "J ..." to an L request or "L ..." to a J request
  refused,        ///< VAL answered "?"
  invalid_reply,  ///< a reply line broke a line rule (the reason is in rejections())
};
constexpr auto enum_names(ProbocomEvent) {
  return common::make_enum_names<ProbocomEvent>({"request_sent", "sample", "timeout", "stale_reply",
                                                 "unsolicited", "wrong_kind", "refused",
                                                 "invalid_reply"});
}
inline constexpr const auto& kProbocomEventNames = common::enum_table<ProbocomEvent>();
inline constexpr std::size_t kProbocomEventCount = kProbocomEventNames.size();
using ProbocomEventCounters = Counters<ProbocomEvent>;

/// A sample with its time. PROTOCOLS.md: VAL takes the sample between the request and the
/// reply, so it is stamped at the reply's arrival minus half the round trip, that is midway
/// between the request's write and the arrival of the reply's LF.
struct ProbocomSample {
  ValSample sample;
  double t_s = 0;        ///< the stamp: (request_s + reply_s) / 2
  double request_s = 0;  ///< when the request was handed out by poll()
  double reply_s = 0;    ///< arrival of the reply's LF
};

/// The host side of probocom as a sans-IO state machine. The owner:
///  - calls poll(now_s) whenever time advances (at least at next_deadline_s()) and writes the
///    bytes it returns right away;
///  - hands every chunk it reads to on_bytes(chunk, now_s), now_s the chunk's arrival time.
/// At most one request is outstanding. Requests go out on a fixed grid of 1/rate_hz from the
/// first poll() (the grid does not drift); when a reply comes after a grid point, the next
/// request goes out at once and grid points already passed are skipped, never made up in a
/// burst. A reply not in within reply_timeout_s is a timeout: counted, then polled again at
/// once. A reply whose first byte came before the outstanding request was written is stale
/// (it answers an earlier, timed-out request): dropped and counted, and the request stays
/// outstanding.
class ProbocomPoller {
 public:
  /// config must pass validate().
  explicit ProbocomPoller(const ProbocomPollerConfig& config);

  /// The request to write now, if one is due (after counting a timeout, if one expired).
  std::optional<std::string_view> poll(double now_s);
  /// The next time poll() has something to do: a request due or a timeout (0 before the
  /// first poll(): due at once).
  double next_deadline_s() const;
  bool outstanding() const { return outstanding_; }
  /// A new request rate (a reload of val.poll_hz): the grid restarts at the last request, so
  /// the next one goes out a new period after it. Returns validate()'s error, changing nothing.
  std::optional<std::string> set_rate_hz(double rate_hz);

  /// One byte read at now_s; a stamped sample when it completes a valid reply.
  std::optional<ProbocomSample> push(char byte, double now_s);
  /// A chunk read at now_s; sink(const ProbocomSample&) for each sample, in order.
  template <class Sink>
  void on_bytes(std::string_view bytes, double now_s, Sink&& sink) {
    for (char c : bytes) {
      if (auto s = push(c, now_s)) sink(*s);
    }
  }

  const ProbocomEventCounters& events() const { return events_; }
  const ValLineRejectCounters& rejections() const { return decoder_.rejections(); }

 private:
  bool line_answers_request() const;
  void expire(double now_s);

  ProbocomPollerConfig config_;
  double period_s_;
  ProbocomReplyDecoder decoder_;
  ProbocomEventCounters events_;
  bool started_ = false;
  bool outstanding_ = false;
  double sent_s_ = 0;
  double next_send_s_ = 0;
  double line_start_s_ = 0;
};

}  // namespace gazed::drivers
