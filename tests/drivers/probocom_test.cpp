// probocom (shared/PROTOCOLS.md "probocom"): codecs of both ends, and the host's poller:
// rate, one request outstanding, 250 ms timeout, stale and unsolicited replies, and the
// timestamp rule (reply arrival minus half the round trip).
#include "gazed/drivers/probocom.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace gazed::drivers {
namespace {

constexpr double kPeriod = 1.0 / 15.0;

std::vector<ProbocomSample> deliver(ProbocomPoller& p, std::string_view bytes, double now_s) {
  std::vector<ProbocomSample> out;
  p.on_bytes(bytes, now_s, [&out](const ProbocomSample& s) { out.push_back(s); });
  return out;
}

TEST(ProbocomCodec, RequestsAreOneLetterAndCr) {
  EXPECT_EQ(encode_probocom_request(ProbocomRequest::location), "L\r");
  EXPECT_EQ(encode_probocom_request(ProbocomRequest::joints), "J\r");
}

TEST(ProbocomCodec, VALRepliesWithIntegersRoundedHalfAwayFromZero) {
  const ValSample loc{ValSample::Kind::compound, {1300.4, -98.5, 780.5, -6.4, -90.0, -0.4}};
  EXPECT_EQ(encode_probocom_reply(loc)->view(), "L 1300 -99 781 -6 -90 0\r\n");
  const ValSample joints{ValSample::Kind::precision, {0.5, -0.5, 1.49, 359.6, -360, 2.5}};
  EXPECT_EQ(encode_probocom_reply(joints)->view(), "J 1 -1 1 360 -360 3\r\n");
  EXPECT_FALSE(encode_probocom_reply(ValSample{ValSample::Kind::compound, {3001, 0, 0, 0, 0, 0}}).has_value());
  EXPECT_FALSE(encode_probocom_reply(ValSample{ValSample::Kind::precision, {0, 0, 0, 0, 0, NAN}}).has_value());
  EXPECT_EQ(kProbocomRefusal, "?\r\n");
}

TEST(ProbocomCodec, VALReadsLAndJAndRefusesAnythingElse) {
  ProbocomRequestDecoder d;
  std::vector<ProbocomQuery> got;
  for (char c : std::string("L\rJ\r\nX\r L \r\rLL\r") + std::string(200, 'L') + "\rJ\n") {
    if (auto q = d.push(c)) got.push_back(*q);
  }
  // L, J, (the LF of CR LF skipped), X refused, " L " read as L, (empty line skipped), LL
  // refused, the overlong line refused once, J.
  ASSERT_EQ(got.size(), 7U);
  EXPECT_TRUE(got[0].understood);
  EXPECT_EQ(got[0].request, ProbocomRequest::location);
  EXPECT_TRUE(got[1].understood);
  EXPECT_EQ(got[1].request, ProbocomRequest::joints);
  EXPECT_FALSE(got[2].understood);
  EXPECT_TRUE(got[3].understood);
  EXPECT_FALSE(got[4].understood);
  EXPECT_FALSE(got[5].understood);
  EXPECT_EQ(got[6].request, ProbocomRequest::joints);
}

TEST(ProbocomCodec, ReplyDecoderFollowsTheRobotalkRules) {
  ProbocomReplyDecoder d;
  std::vector<ProbocomReply> got;
  const std::string input = std::string("L 1300 -98 780 -6 -90 0\r\n") + "J 1 2 3 4 5 6\n" + "?\r\n" +
                            "C 1 2 3 4 5 6\r\n" +         // robotalk's tag is not probocom's
                            "1 2 3 4 5 6\r\n" +           // no untagged lines here
                            "L 1 2 3 4 5\r\n" + "L 1 2 3 4 5 x\r\n" + "L 3001 0 0 0 0 0\r\n" +
                            "J 0 0 0 0 0 400\r\n" + "? 1\r\n" + std::string(120, ' ') + "\r\n" +
                            "L 1.5 +2 3 4 5 6\r\n";       // decimals are read, if VAL ever sent them
  for (char c : input) {
    if (auto r = d.push(c)) got.push_back(*r);
  }
  ASSERT_EQ(got.size(), 4U);
  EXPECT_EQ(got[0].sample.kind, ValSample::Kind::compound);
  EXPECT_EQ(got[0].sample.values, (std::array<double, 6>{1300, -98, 780, -6, -90, 0}));
  EXPECT_EQ(got[1].sample.kind, ValSample::Kind::precision);
  EXPECT_EQ(got[2].kind, ProbocomReply::Kind::refusal);
  EXPECT_EQ(got[3].sample.values[0], 1.5);
  const auto& r = d.rejections();
  EXPECT_EQ(r[ValLineReject::unknown_tag], 2U);
  EXPECT_EQ(r[ValLineReject::field_count], 2U);  // "L 1 2 3 4 5" and "? 1"
  EXPECT_EQ(r[ValLineReject::not_a_number], 1U);
  EXPECT_EQ(r[ValLineReject::position_range], 1U);
  EXPECT_EQ(r[ValLineReject::angle_range], 1U);
  EXPECT_EQ(r[ValLineReject::too_long], 1U);
}

// ---------------------------------------------------------------------------------------------
// Poller

TEST(ProbocomPoller, ValidatesItsConfiguration) {
  EXPECT_FALSE(validate(ProbocomPollerConfig{}).has_value());
  ProbocomPollerConfig c;
  c.rate_hz = 0;
  ASSERT_TRUE(validate(c).has_value());
  EXPECT_NE(validate(c)->find("rate_hz"), std::string::npos);
  c = {};
  c.reply_timeout_s = NAN;
  ASSERT_TRUE(validate(c).has_value());
  EXPECT_NE(validate(c)->find("reply_timeout_s"), std::string::npos);
}

TEST(ProbocomPoller, StampsTheSampleAtArrivalMinusHalfTheRoundTrip) {
  ProbocomPoller p(ProbocomPollerConfig{});
  ASSERT_EQ(p.poll(10.0), "L\r");
  // The reply arrives in two reads; its LF at 10.070.
  EXPECT_TRUE(deliver(p, "L 1300 -98 780", 10.050).empty());
  const auto got = deliver(p, " -6 -90 0\r\n", 10.070);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_DOUBLE_EQ(got[0].t_s, 10.070 - 0.5 * (10.070 - 10.0));
  EXPECT_DOUBLE_EQ(got[0].request_s, 10.0);
  EXPECT_DOUBLE_EQ(got[0].reply_s, 10.070);
  EXPECT_EQ(got[0].sample.values, (std::array<double, 6>{1300, -98, 780, -6, -90, 0}));
  EXPECT_EQ(p.events()[ProbocomEvent::sample], 1U);
}

TEST(ProbocomPoller, PollsOnAFixedGridWithOneRequestOutstanding) {
  ProbocomPoller p(ProbocomPollerConfig{});
  EXPECT_EQ(p.next_deadline_s(), 0.0);  // before the first poll: due at once
  ASSERT_TRUE(p.poll(0.0).has_value());
  EXPECT_FALSE(p.poll(0.01).has_value());  // outstanding
  deliver(p, "L 1 2 3 4 5 6\r\n", 0.03);
  EXPECT_FALSE(p.poll(0.05).has_value());  // answered, but the next grid point is 1/15 s
  EXPECT_DOUBLE_EQ(p.next_deadline_s(), kPeriod);
  EXPECT_TRUE(p.poll(kPeriod).has_value());
  EXPECT_DOUBLE_EQ(p.next_deadline_s(), kPeriod + 0.25);  // its timeout
  // A slow reply (after two grid points): the next request goes at once, the grid is kept
  // and the missed points are not made up in a burst.
  deliver(p, "L 1 2 3 4 5 6\r\n", 0.2);
  EXPECT_TRUE(p.poll(0.2).has_value());
  deliver(p, "L 1 2 3 4 5 6\r\n", 0.21);
  EXPECT_FALSE(p.poll(0.21).has_value());
  EXPECT_NEAR(p.next_deadline_s(), 4 * kPeriod, 1e-12);
  EXPECT_EQ(p.events()[ProbocomEvent::request_sent], 3U);
}

TEST(ProbocomPoller, ATimeoutIsCountedAndPollsAgain) {
  ProbocomPoller p(ProbocomPollerConfig{});
  ASSERT_TRUE(p.poll(1.0).has_value());
  EXPECT_FALSE(p.poll(1.2499).has_value());
  EXPECT_EQ(p.events()[ProbocomEvent::timeout], 0U);
  EXPECT_TRUE(p.poll(1.25).has_value());  // the timeout, then a new request at once
  EXPECT_EQ(p.events()[ProbocomEvent::timeout], 1U);
  EXPECT_EQ(p.events()[ProbocomEvent::request_sent], 2U);
  EXPECT_TRUE(p.outstanding());
}

TEST(ProbocomPoller, AStaleReplyToATimedOutRequestIsDroppedNotStampedWrong) {
  ProbocomPoller p(ProbocomPollerConfig{});
  ASSERT_TRUE(p.poll(0.0).has_value());
  // The reply to request 1 starts arriving just before the timeout ...
  deliver(p, "L 1 1 1", 0.245);
  ASSERT_TRUE(p.poll(0.25).has_value());  // timeout, request 2
  // ... and ends after request 2 went out: it answers request 1, not 2.
  EXPECT_TRUE(deliver(p, " 1 1 1\r\n", 0.26).empty());
  EXPECT_EQ(p.events()[ProbocomEvent::stale_reply], 1U);
  EXPECT_TRUE(p.outstanding());
  const auto got = deliver(p, "L 2 2 2 2 2 2\r\n", 0.31);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sample.values[0], 2.0);
  EXPECT_DOUBLE_EQ(got[0].t_s, 0.5 * (0.25 + 0.31));
}

TEST(ProbocomPoller, AReplyLaterThanTheTimeoutAnswersNothingEvenWithoutAPollBetween) {
  ProbocomPoller p(ProbocomPollerConfig{});
  ASSERT_TRUE(p.poll(0.0).has_value());
  EXPECT_TRUE(deliver(p, "L 1 2 3 4 5 6\r\n", 0.30).empty());
  EXPECT_EQ(p.events()[ProbocomEvent::timeout], 1U);
  EXPECT_EQ(p.events()[ProbocomEvent::unsolicited], 1U);
  EXPECT_FALSE(p.outstanding());
}

TEST(ProbocomPoller, UnsolicitedRefusedWrongKindAndInvalidRepliesAreCounted) {
  ProbocomPoller p(ProbocomPollerConfig{});
  EXPECT_TRUE(deliver(p, "L 1 2 3 4 5 6\r\n", 0.0).empty());  // before any request
  EXPECT_EQ(p.events()[ProbocomEvent::unsolicited], 1U);

  double t = 0.0;
  auto answer = [&](std::string_view reply) {
    t += 1.0;
    EXPECT_TRUE(p.poll(t).has_value());
    auto got = deliver(p, reply, t + 0.05);
    EXPECT_FALSE(p.outstanding()) << reply;  // each of these answers the request
    return got;
  };
  EXPECT_TRUE(answer("?\r\n").empty());
  EXPECT_EQ(p.events()[ProbocomEvent::refused], 1U);
  EXPECT_TRUE(answer("J 1 2 3 4 5 6\r\n").empty());
  EXPECT_EQ(p.events()[ProbocomEvent::wrong_kind], 1U);
  EXPECT_TRUE(answer("L 1 2 3 4 5 999\r\n").empty());
  EXPECT_TRUE(answer(std::string(150, '1') + "\r\n").empty());
  EXPECT_EQ(p.events()[ProbocomEvent::invalid_reply], 2U);
  EXPECT_EQ(p.rejections()[ValLineReject::angle_range], 1U);
  EXPECT_EQ(p.rejections()[ValLineReject::too_long], 1U);
  EXPECT_EQ(p.events()[ProbocomEvent::unsolicited], 1U);  // the tail of the long line is not a reply
  EXPECT_EQ(answer("L 1 2 3 4 5 6\r\n").size(), 1U);
}

TEST(ProbocomPoller, JointRequestsExpectJReplies) {
  ProbocomPollerConfig c;
  c.request = ProbocomRequest::joints;
  ProbocomPoller p(c);
  ASSERT_EQ(p.poll(0.0), "J\r");
  const auto got = deliver(p, "J 10 -20 30 0 90 -180\r\n", 0.06);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].sample.kind, ValSample::Kind::precision);
}

/// VAL's side from the codecs, answering after a random delay and sometimes not at all, over
/// a line that delivers the reply in random chunks. The poller must never have two requests
/// outstanding, and every sample's stamp lies between its request and its reply.
TEST(ProbocomPoller, AgainstASimulatedVALThatIsSlowAndLossy) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> delay(0.02, 0.12);
  std::bernoulli_distribution lose(0.05);
  ProbocomPoller p(ProbocomPollerConfig{});
  ProbocomRequestDecoder val;
  struct Pending {
    double at_s;
    std::string bytes;
  };
  std::vector<Pending> wire;  // replies on their way, in order
  std::vector<ProbocomSample> samples;
  int written = 0, answered = 0;
  for (double t = 0; t < 60.0; t += 0.001) {
    // Deliver what has arrived, one byte per millisecond (about 9600 baud).
    if (!wire.empty() && wire.front().at_s <= t) {
      const char c = wire.front().bytes.front();
      p.on_bytes(std::string_view(&c, 1), t, [&samples](const ProbocomSample& s) { samples.push_back(s); });
      wire.front().bytes.erase(0, 1);
      if (wire.front().bytes.empty()) wire.erase(wire.begin());
    }
    if (auto req = p.poll(t)) {
      ++written;
      for (char c : *req) {
        if (auto q = val.push(c)) {
          ASSERT_TRUE(q->understood);
          if (lose(rng)) continue;
          ++answered;
          const ValSample s{ValSample::Kind::compound, {static_cast<double>(written), 0, 0, 0, -90, 0}};
          wire.push_back({t + delay(rng), std::string(encode_probocom_reply(s)->view())});
        }
      }
    }
  }
  // Never above 15 Hz; at least one request per slowest round trip (0.12 s + 25 bytes at
  // 1 ms) or timeout.
  EXPECT_GT(written, static_cast<int>(60.0 / 0.25));
  EXPECT_GT(written, static_cast<int>(60.0 / (0.12 + 0.025 + 0.002)));
  EXPECT_LE(written, 901);
  EXPECT_GE(p.events()[ProbocomEvent::timeout], 1U);
  EXPECT_EQ(p.events()[ProbocomEvent::sample] + p.events()[ProbocomEvent::timeout] + (p.outstanding() ? 1U : 0U),
            static_cast<std::uint64_t>(written));
  for (const auto& s : samples) {
    EXPECT_GE(s.t_s, s.request_s);
    EXPECT_LE(s.t_s, s.reply_s);
    EXPECT_LE(s.reply_s - s.request_s, 0.25);
    EXPECT_DOUBLE_EQ(s.t_s, s.reply_s - 0.5 * (s.reply_s - s.request_s));
  }
  EXPECT_EQ(static_cast<int>(samples.size()) + static_cast<int>(p.events()[ProbocomEvent::stale_reply]) +
                (wire.empty() ? 0 : 1),
            answered);
}

}  // namespace
}  // namespace gazed::drivers
