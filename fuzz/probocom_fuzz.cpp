// probocom: the host's poller fed arbitrary replies at arbitrary times, and VAL's request
// decoder. At most one request outstanding, every sample stamped between its request and its
// reply, every value finite and in range.
#include "fuzz_input.hpp"
#include "gazed/drivers/probocom.hpp"

#include <cmath>

using namespace gazed::drivers;
using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gazed::fuzz::Input in(data, size);
  ProbocomPollerConfig config;
  config.request = (in.byte() & 1U) != 0 ? ProbocomRequest::joints : ProbocomRequest::location;
  ProbocomPoller poller(config);
  ProbocomRequestDecoder val;
  double now = 0;
  int requests = 0;
  while (!in.empty()) {
    const std::uint8_t op = in.byte();
    now += (op >> 2U) * 0.004;  // 0 .. 0.25 s
    if ((op & 3U) == 0) {
      if (auto req = poller.poll(now)) {
        ++requests;
        check(*req == encode_probocom_request(config.request), "the request bytes");
        check(poller.outstanding(), "a request was written but is not outstanding");
      }
      check(poller.next_deadline_s() >= now || !poller.outstanding(), "a deadline in the past");
    } else {
      const std::string_view chunk = in.text(1 + (op & 63U));
      poller.on_bytes(chunk, now, [&](const ProbocomSample& s) {
        check(s.request_s <= s.t_s && s.t_s <= s.reply_s, "stamp outside its round trip");
        check(s.reply_s - s.request_s < config.reply_timeout_s, "a sample older than a timeout");
        check(val_sample_in_range(s.sample), "a sample out of range");
      });
      for (char c : chunk) {
        if (auto q = val.push(c)) check(!q->understood || q->request == ProbocomRequest::location ||
                                            q->request == ProbocomRequest::joints, "VAL read a request");
      }
    }
  }
  const auto& e = poller.events();
  check(e[ProbocomEvent::request_sent] == static_cast<std::uint64_t>(requests), "request count");
  check(e[ProbocomEvent::sample] + e[ProbocomEvent::timeout] + e[ProbocomEvent::refused] +
                e[ProbocomEvent::wrong_kind] + e[ProbocomEvent::invalid_reply] + (poller.outstanding() ? 1U : 0U) >=
            e[ProbocomEvent::request_sent],
        "a request neither answered, timed out nor outstanding");
  return 0;
}
