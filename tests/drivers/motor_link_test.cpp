// The host's motor link (shared/PROTOCOLS.md "Motor controller"): flow control, newest value
// per axis, clamping, FAULT, E2, timeouts, read-back, both topologies. Scripted exchanges
// first, then the link against a model of the controller written here from PROTOCOLS.md
// (buffer of 8, one command executed every 5 ms, overflow -> FAULT) over 9600-baud wires.
#include "gazed/drivers/motor_link.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace gazed::drivers {
namespace {

MotorLinkConfig quiet_config() {
  MotorLinkConfig c;
  c.position_period_s = 0;  // no read-backs unless a test asks for them
  return c;
}

/// Every line the link has to write now.
std::vector<std::string> drain(MotorLink& link, double now_s) {
  std::vector<std::string> out;
  while (auto line = link.poll(now_s)) out.emplace_back(line->view());
  return out;
}

std::vector<MotorLinkReport> answer(MotorLink& link, std::string_view bytes, double now_s) {
  std::vector<MotorLinkReport> out;
  link.on_bytes(bytes, now_s, [&out](const MotorLinkReport& r) { out.push_back(r); });
  return out;
}

using Lines = std::vector<std::string>;

TEST(MotorLinkConfig, ValidationNamesTheBadParameter) {
  EXPECT_FALSE(validate(MotorLinkConfig{}).has_value());
  auto bad = [](auto mutate, const char* word) {
    MotorLinkConfig c;
    mutate(c);
    const auto e = validate(c);
    ASSERT_TRUE(e.has_value()) << word;
    EXPECT_NE(e->find(word), std::string::npos) << *e;
  };
  bad([](MotorLinkConfig& c) { c.window = 0; }, "window");
  bad([](MotorLinkConfig& c) { c.window = 9; }, "window");
  bad([](MotorLinkConfig& c) { c.buffer_size = 0; }, "buffer_size");
  bad([](MotorLinkConfig& c) { c.reply_timeout_s = 0.05; },
      "reply_timeout_s");  // < 8 * 5 ms + 50 ms
  bad([](MotorLinkConfig& c) { c.reply_timeout_s = NAN; }, "reply_timeout_s");
  bad([](MotorLinkConfig& c) { c.position_period_s = -1; }, "position_period_s");
  bad([](MotorLinkConfig& c) { c.limits.velocity_dps = 0; }, "velocity_dps");
  bad([](MotorLinkConfig& c) { c.limits.tilt_deg = INFINITY; }, "tilt_deg");
  bad([](MotorLinkConfig& c) { c.axes = AxisSet(); }, "axes");
}

TEST(MotorLink, NeverMoreUnansweredCommandsThanTheWindow) {
  MotorLink link(quiet_config());  // window 2
  link.set_velocity(Axis::tilt, 1);
  link.set_velocity(Axis::left, 2);
  link.set_velocity(Axis::right, 3);
  EXPECT_EQ(drain(link, 0.0), (Lines{"VT 1.000\r", "VL 2.000\r"}));
  EXPECT_EQ(link.unanswered(), 2);
  answer(link, "K\r\n", 0.01);
  EXPECT_EQ(drain(link, 0.01), (Lines{"VR 3.000\r"}));
  answer(link, "K\r\nK\r\n", 0.02);
  EXPECT_EQ(link.unanswered(), 0);
  EXPECT_EQ(link.events()[MotorLinkEvent::ack], 3U);
}

TEST(MotorLink, AMotionIsQueuedUntilTheWindowLetsItOut) {
  MotorLink link(quiet_config());  // window 2
  for (Axis a : kAxes) EXPECT_FALSE(link.motion_queued(a));
  link.set_velocity(Axis::tilt, 1);
  link.set_velocity(Axis::left, 2);
  link.set_velocity(Axis::right, 3);
  for (Axis a : kAxes) EXPECT_TRUE(link.motion_queued(a)) << "set, not yet polled";
  drain(link, 0.0);
  EXPECT_FALSE(link.motion_queued(Axis::tilt));
  EXPECT_FALSE(link.motion_queued(Axis::left));
  EXPECT_TRUE(link.motion_queued(Axis::right)) << "VR waits for a slot";
  answer(link, "K\r\n", 0.01);
  EXPECT_EQ(drain(link, 0.01), (Lines{"VR 3.000\r"}));
  EXPECT_FALSE(link.motion_queued(Axis::right));
  link.slew_to(Axis::tilt, 5);
  EXPECT_TRUE(link.motion_queued(Axis::tilt)) << "a slew is a motion too";
  link.stop();
  EXPECT_FALSE(link.motion_queued(Axis::tilt)) << "stop() drops it";
}

TEST(MotorLink, ANewerVelocityReplacesAnUnsentOneAndKeepsItsPlaceInLine) {
  MotorLinkConfig c = quiet_config();
  c.window = 1;
  MotorLink link(c);
  link.set_velocity(Axis::tilt, 1);
  EXPECT_EQ(drain(link, 0.0), (Lines{"VT 1.000\r"}));
  link.set_velocity(Axis::left, 10);
  link.set_velocity(Axis::tilt, 2);
  link.set_velocity(Axis::left, 11);
  link.set_velocity(Axis::tilt, 3);
  link.set_velocity(Axis::left, 12);
  EXPECT_EQ(link.events()[MotorLinkEvent::velocity_replaced], 3U);
  answer(link, "K\r\n", 0.01);
  EXPECT_EQ(drain(link, 0.01), (Lines{"VL 12.000\r"}));  // L was queued first
  answer(link, "K\r\n", 0.02);
  EXPECT_EQ(drain(link, 0.02), (Lines{"VT 3.000\r"}));
  answer(link, "K\r\n", 0.03);
  EXPECT_TRUE(drain(link, 0.03).empty());
}

TEST(MotorLink, ARepeatedVelocityIsNotSentAgainUnlessSomethingDisturbedIt) {
  MotorLink link(quiet_config());
  link.set_velocity(Axis::tilt, 1.5);
  drain(link, 0.0);
  EXPECT_EQ(link.set_velocity(Axis::tilt, 1.5), MotorRequest::unchanged);
  EXPECT_EQ(link.set_velocity(Axis::tilt, 1.5000004), MotorRequest::unchanged);  // same on the wire
  EXPECT_TRUE(drain(link, 0.0).empty());
  // An unsent change that is taken back is dropped.
  link.set_velocity(Axis::tilt, 2.0);
  EXPECT_EQ(link.set_velocity(Axis::tilt, 1.5), MotorRequest::unchanged);
  EXPECT_TRUE(drain(link, 0.0).empty());
  // E2 leaves the axis at its previous velocity, unknown here: the next set is sent.
  answer(link, "E2\r\n", 0.01);
  EXPECT_EQ(link.set_velocity(Axis::tilt, 1.5), MotorRequest::queued);
  EXPECT_EQ(drain(link, 0.01), (Lines{"VT 1.500\r"}));
  MotorLinkConfig c = quiet_config();
  c.suppress_repeats = false;
  MotorLink always(c);
  always.set_velocity(Axis::tilt, 1.5);
  drain(always, 0.0);
  EXPECT_EQ(always.set_velocity(Axis::tilt, 1.5), MotorRequest::queued);
}

TEST(MotorLink, ValuesAreClampedToTheLimitsAndNonFiniteOnesRefused) {
  MotorLinkConfig c = quiet_config();
  c.window = 8;
  c.suppress_repeats = false;
  MotorLink link(c);
  link.set_velocity(Axis::tilt, 200);
  EXPECT_EQ(drain(link, 0), (Lines{"VT 90.000\r"}));
  link.set_velocity(Axis::tilt, -1e300);
  EXPECT_EQ(drain(link, 0), (Lines{"VT -90.000\r"}));
  link.set_velocity(Axis::tilt, 90.0004);  // beyond the limit, if not on the wire
  EXPECT_EQ(drain(link, 0), (Lines{"VT 90.000\r"}));
  link.set_velocity(Axis::tilt, -89.9996);  // within it: rounds to the limit, not beyond
  EXPECT_EQ(drain(link, 0), (Lines{"VT -90.000\r"}));
  EXPECT_EQ(link.events()[MotorLinkEvent::velocity_clamped], 3U);
  for (double v : {std::nan(""), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(link.set_velocity(Axis::left, v), MotorRequest::refused);
    EXPECT_EQ(link.slew_to(Axis::left, v), MotorRequest::refused);
  }
  EXPECT_EQ(link.events()[MotorLinkEvent::refused_non_finite], 6U);
  EXPECT_TRUE(drain(link, 0).empty());
  link.slew_to(Axis::left, 100);
  link.slew_to(Axis::tilt, -50);
  link.slew_to(Axis::right, -59.5);
  EXPECT_EQ(drain(link, 0), (Lines{"AL 60.000\r", "AT -40.000\r", "AR -59.500\r"}));
  EXPECT_EQ(link.events()[MotorLinkEvent::angle_clamped], 2U);
}

TEST(MotorLink, ASlewsDestinationIsWhatTheWireCarriesAndSaysWhenClamped) {
  MotorLink link(quiet_config());  // the default limits: tilt 40, pans 60 deg
  bool clamped = true;
  EXPECT_EQ(link.slew_destination_deg(Axis::tilt, 12.3456, &clamped), 12.346);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(link.slew_destination_deg(Axis::tilt, 1e9, &clamped), 40.0);
  EXPECT_TRUE(clamped);
  EXPECT_EQ(link.slew_destination_deg(Axis::left, -60.0004, &clamped), -60.0);
  EXPECT_TRUE(clamped);
  EXPECT_TRUE(std::isnan(link.slew_destination_deg(Axis::right, std::nan(""), &clamped)));
  EXPECT_EQ(link.events()[MotorLinkEvent::angle_clamped], 0U) << "a question, not a request";
  // Each destination is the angle slew_to() puts on the wire.
  link.slew_to(Axis::tilt, 12.3456);
  link.slew_to(Axis::left, -60.0004);
  EXPECT_EQ(drain(link, 0), (Lines{"AT 12.346\r", "AL -60.000\r"}));
}

TEST(MotorLink, AControllerPerAxisRefusesTheOtherAxes) {
  MotorLinkConfig c = quiet_config();
  c.axes = AxisSet::only(Axis::right);
  MotorLink link(c);
  EXPECT_EQ(link.set_velocity(Axis::left, 1), MotorRequest::refused);
  EXPECT_EQ(link.slew_to(Axis::tilt, 1), MotorRequest::refused);
  EXPECT_EQ(link.events()[MotorLinkEvent::refused_axis], 2U);
  link.set_velocity(Axis::right, 1);
  EXPECT_EQ(drain(link, 0), (Lines{"VR 1.000\r"}));
}

TEST(MotorLink, E2IsReportedWithTheCommandItRefused) {
  MotorLink link(quiet_config());
  link.slew_to(Axis::left, 30);
  drain(link, 1.0);
  const auto reports = answer(link, "E2\r\n", 1.02);
  ASSERT_EQ(reports.size(), 1U);
  EXPECT_EQ(reports[0].kind, MotorLinkReport::Kind::range_error);
  EXPECT_EQ(reports[0].command.kind, MotorCommand::Kind::slew);
  EXPECT_EQ(reports[0].command.axis, Axis::left);
  EXPECT_EQ(reports[0].command.value, 30.0);
  EXPECT_EQ(reports[0].sent_s, 1.0);
  EXPECT_EQ(reports[0].received_s, 1.02);
  EXPECT_EQ(link.state(), MotorLinkState::ok);
}

TEST(MotorLink, E3MeansFaultAndStopDiscardsTheQueueAndGoesOutWhenASlotFrees) {
  MotorLinkConfig c = quiet_config();
  c.window = 2;
  MotorLink link(c);
  link.set_velocity(Axis::tilt, 1);
  link.set_velocity(Axis::left, 2);
  drain(link, 0);
  auto reports = answer(link, "E3\r\n", 0.01);
  ASSERT_EQ(reports.size(), 1U);
  EXPECT_EQ(reports[0].kind, MotorLinkReport::Kind::fault);
  EXPECT_EQ(link.state(), MotorLinkState::fault);
  // In FAULT nothing but S goes out: queued velocities wait, then stop() drops them.
  link.set_velocity(Axis::right, 3);
  EXPECT_TRUE(drain(link, 0.01).empty());
  link.set_velocity(Axis::tilt, 4);
  link.stop();
  EXPECT_EQ(link.events()[MotorLinkEvent::discarded_by_stop], 2U);
  // One slot is free (VL is still unanswered): S goes at once, then nothing until its K.
  EXPECT_EQ(drain(link, 0.01), (Lines{"S\r"}));
  EXPECT_EQ(link.state(), MotorLinkState::stopping);
  link.set_velocity(Axis::right, 5);                   // after stop(): kept, sent after the K
  EXPECT_TRUE(answer(link, "E3\r\n", 0.015).empty());  // VL's answer: the stop handles it
  EXPECT_TRUE(drain(link, 0.015).empty());
  EXPECT_TRUE(answer(link, "K\r\n", 0.02).empty());
  EXPECT_EQ(link.state(), MotorLinkState::ok);
  EXPECT_EQ(drain(link, 0.02), (Lines{"VR 5.000\r"}));
  // S put every axis at 0: setting 0 sends nothing.
  EXPECT_EQ(link.set_velocity(Axis::tilt, 0), MotorRequest::unchanged);
  EXPECT_EQ(link.events()[MotorLinkEvent::fault_entered], 1U);
}

TEST(MotorLink, StopWaitsForAFreeSlotWhenTheWindowIsFull) {
  MotorLink link(quiet_config());
  link.set_velocity(Axis::tilt, 1);
  link.set_velocity(Axis::left, 1);
  drain(link, 0);
  link.stop();
  EXPECT_TRUE(drain(link, 0).empty());  // two unanswered: S waits
  answer(link, "K\r\n", 0.01);
  EXPECT_EQ(drain(link, 0.01), (Lines{"S\r"}));
  EXPECT_EQ(link.unanswered(), 2);
}

TEST(MotorLink, AnSAnsweredByAnythingButKIsSentAgain) {
  MotorLink link(quiet_config());
  for (const char* answer_to_s : {"E1\r\n", "K?\r\n"}) {  // a syntax error; a garbled line
    link.stop();
    ASSERT_EQ(drain(link, 0), (Lines{"S\r"})) << answer_to_s;
    answer(link, answer_to_s, 0.01);
    EXPECT_EQ(link.unanswered(), 0);
    EXPECT_EQ(drain(link, 0.01), (Lines{"S\r"})) << answer_to_s;  // not stuck waiting for a K
    EXPECT_EQ(link.state(), MotorLinkState::stopping);
    answer(link, "K\r\n", 0.02);
    EXPECT_EQ(link.state(), MotorLinkState::ok);
  }
}

TEST(MotorLink, QFaultMeansFaultToo) {
  MotorLink link(quiet_config());
  link.request_state();
  EXPECT_EQ(drain(link, 0), (Lines{"Q\r"}));
  const auto reports = answer(link, "Q FAULT 8\r\n", 0.01);
  ASSERT_EQ(reports.size(), 1U);
  EXPECT_EQ(reports[0].kind, MotorLinkReport::Kind::fault);
  EXPECT_EQ(link.state(), MotorLinkState::fault);
  link.request_state();
  EXPECT_TRUE(drain(link, 0.02).empty());
}

TEST(MotorLink, ATimeoutProbesWithQUntilTheControllerAnswers) {
  MotorLink link(quiet_config());  // reply_timeout_s 0.2
  drain(link, 0);
  EXPECT_EQ(link.next_deadline_s(), std::numeric_limits<double>::infinity());  // nothing due
  link.set_velocity(Axis::tilt, 1);
  link.set_velocity(Axis::left, 1);
  drain(link, 0);
  EXPECT_NEAR(link.next_deadline_s(), 0.2, 1e-12);
  EXPECT_TRUE(drain(link, 0.199).empty());
  EXPECT_EQ(drain(link, 0.2), (Lines{"Q\r"}));  // the window is cleared; one probe
  EXPECT_EQ(link.state(), MotorLinkState::unresponsive);
  EXPECT_EQ(link.unanswered(), 1);
  link.set_velocity(Axis::right, 7);
  EXPECT_TRUE(drain(link, 0.3).empty());
  EXPECT_EQ(drain(link, 0.4), (Lines{"Q\r"}));  // the probe timed out: another
  EXPECT_EQ(link.events()[MotorLinkEvent::reply_timeout], 2U);
  // Late answers to the forgotten commands are dropped; the probe's answer recovers.
  EXPECT_TRUE(answer(link, "K\r\nK\r\nE3\r\n", 0.45).empty() == false);  // E3: alive, in FAULT
  EXPECT_EQ(link.events()[MotorLinkEvent::late_reply], 2U);
  EXPECT_EQ(link.state(), MotorLinkState::fault);
  link.stop();
  EXPECT_EQ(drain(link, 0.45), (Lines{"S\r"}));
  answer(link, "K\r\n", 0.46);
  EXPECT_EQ(link.state(), MotorLinkState::ok);
}

TEST(MotorLink, RecoveryByQOkResumesTheQueue) {
  MotorLink link(quiet_config());
  link.set_velocity(Axis::tilt, 1);
  drain(link, 0);
  EXPECT_EQ(drain(link, 0.25), (Lines{"Q\r"}));
  link.set_velocity(Axis::left, 2);
  const auto reports = answer(link, "Q OK 8\r\n", 0.26);
  ASSERT_EQ(reports.size(), 1U);
  EXPECT_EQ(reports[0].kind, MotorLinkReport::Kind::recovered);
  EXPECT_EQ(link.state(), MotorLinkState::ok);
  // The tilt velocity may not have arrived: it is no longer taken as known.
  EXPECT_EQ(link.set_velocity(Axis::tilt, 1), MotorRequest::queued);
  EXPECT_EQ(drain(link, 0.26), (Lines{"VL 2.000\r", "VT 1.000\r"}));
}

TEST(MotorLink, UnsolicitedLateAndGarbledRepliesKeepTheCountInStep) {
  MotorLink link(quiet_config());
  answer(link, "K\r\n", 0);
  EXPECT_EQ(link.events()[MotorLinkEvent::unsolicited_reply], 1U);
  link.set_velocity(Axis::tilt, 1);
  drain(link, 0);
  answer(link, "Q OK 8\r\nPL 1.0\r\n", 0.01);  // cannot answer a V: dropped, VT still unanswered
  EXPECT_EQ(link.events()[MotorLinkEvent::late_reply], 2U);
  EXPECT_EQ(link.unanswered(), 1);
  answer(link, "K\x8b\r\n", 0.02);  // a garbled reply still answers the oldest command
  EXPECT_EQ(link.events()[MotorLinkEvent::invalid_reply], 1U);
  EXPECT_EQ(link.reply_rejections()[MotorReplyReject::unknown_reply], 1U);
  EXPECT_EQ(link.unanswered(), 0);
}

TEST(MotorLink, ReadsTheAnglesBackAtTheConfiguredRate) {
  MotorLinkConfig c;
  c.position_period_s = 0.1;
  c.window = 3;
  MotorLink link(c);
  EXPECT_EQ(link.next_deadline_s(), 0.0);  // before the first poll: due at once
  EXPECT_EQ(drain(link, 0), (Lines{"PT\r", "PL\r", "PR\r"}));
  auto reports = answer(link, "PT 1.5\r\nPL -2.25\r\nPR 3.000\r\n", 0.03);
  ASSERT_EQ(reports.size(), 3U);
  EXPECT_EQ(reports[1].kind, MotorLinkReport::Kind::angle);
  EXPECT_EQ(reports[1].reply.axis, Axis::left);
  EXPECT_EQ(reports[1].reply.value, -2.25);
  EXPECT_EQ(reports[1].received_s, 0.03);
  EXPECT_NEAR(link.next_deadline_s(), 0.1, 1e-12);
  EXPECT_TRUE(drain(link, 0.09).empty());
  link.set_velocity(Axis::right, 4);
  EXPECT_EQ(drain(link, 0.1), (Lines{"VR 4.000\r", "PT\r", "PL\r"}));  // queued first, first out
  // A P answered by another axis's angle cannot be its answer.
  answer(link, "K\r\nPR 0\r\n", 0.11);
  EXPECT_EQ(link.events()[MotorLinkEvent::late_reply], 1U);
}

// ---------------------------------------------------------------------------------------------
// Against a model of the controller

/// PROTOCOLS.md's controller: a buffer of 8, one command executed every 5 ms with its reply,
/// overflow -> all axes stopped, FAULT, E3 to everything but S; limits -> E2; A slews at 30
/// deg/s; axes stop and hold at their limits.
struct ControllerModel {
  explicit ControllerModel(AxisSet axes) : decoder(axes) {}

  MotorCommandDecoder decoder;
  std::deque<MotorCommandLine> queue;
  bool fault = false;
  int overflows = 0;
  std::size_t max_queued = 0;
  std::array<double, 3> velocity{}, angle{}, slew_target{};
  std::array<bool, 3> slewing{};
  std::string out;
  double next_exec_s = 0;
  std::uint64_t executed = 0;

  static double limit(Axis a) { return a == Axis::tilt ? 40.0 : 60.0; }

  void reply(const MotorReply& r) { out += encode_motor_reply(r)->view(); }

  void receive(char c) {
    auto line = decoder.push(c);
    if (!line) return;
    if (queue.size() == static_cast<std::size_t>(kMotorBufferSize)) {
      ++overflows;
      fault = true;
      velocity = {};
      slewing = {};
      reply({MotorReply::Kind::error_fault});
      return;
    }
    queue.push_back(*line);
    max_queued = std::max(max_queued, queue.size());
  }

  void execute(const MotorCommandLine& l) {
    ++executed;
    using K = MotorCommand::Kind;
    if (!l.command) return reply({MotorReply::Kind::error_syntax});
    const MotorCommand& c = *l.command;
    const std::size_t i = axis_index(c.axis);
    if (fault && c.kind != K::stop) return reply({MotorReply::Kind::error_fault});
    switch (c.kind) {
      case K::stop:
        fault = false;
        velocity = {};
        slewing = {};
        return reply({MotorReply::Kind::ack});
      case K::velocity:
        if (!std::isfinite(c.value) || std::fabs(c.value) > 90.0)
          return reply({MotorReply::Kind::error_range});
        velocity[i] = c.value;
        slewing[i] = false;
        return reply({MotorReply::Kind::ack});
      case K::slew:
        if (!std::isfinite(c.value) || std::fabs(c.value) > limit(c.axis))
          return reply({MotorReply::Kind::error_range});
        slew_target[i] = c.value;
        slewing[i] = true;
        return reply({MotorReply::Kind::ack});
      case K::position: return reply({MotorReply::Kind::position, c.axis, angle[i]});
      case K::query:
        return reply({MotorReply::Kind::state, Axis::tilt, 0, fault,
                      kMotorBufferSize - static_cast<int>(queue.size())});
    }
  }

  void step(double now_s, double dt) {
    for (Axis a : kAxes) {
      const std::size_t i = axis_index(a);
      if (slewing[i]) {
        const double d = slew_target[i] - angle[i];
        angle[i] =
            std::fabs(d) <= 30.0 * dt ? slew_target[i] : angle[i] + std::copysign(30.0 * dt, d);
      } else {
        angle[i] = std::clamp(angle[i] + velocity[i] * dt, -limit(a), limit(a));
      }
    }
    if (now_s >= next_exec_s) {
      next_exec_s = now_s + kMotorCommandPeriodS;
      if (!queue.empty()) {
        const auto l = queue.front();
        queue.pop_front();
        execute(l);
      }
    }
  }
};

/// A 9600-baud wire: bytes leave one after another, ~1.04 ms each.
struct Wire {
  std::deque<std::pair<double, char>> bytes;
  double free_at_s = 0;
  bool cut = false;  // a broken cable: bytes vanish
  void send(std::string_view s, double now_s) {
    for (char c : s) {
      free_at_s = std::max(free_at_s, now_s) + 1.0 / 960.0;
      if (!cut) bytes.emplace_back(free_at_s, c);
    }
  }
  template <class F>
  void deliver(double now_s, F&& f) {
    while (!bytes.empty() && bytes.front().first <= now_s) {
      f(bytes.front().second);
      bytes.pop_front();
    }
  }
};

/// One link, one wire each way, one controller.
struct Bench {
  Bench(const MotorLinkConfig& config, AxisSet axes) : link(config), controller(axes) {}
  MotorLink link;
  ControllerModel controller;
  Wire to_controller, to_host;
  int max_unanswered = 0;
  std::size_t bytes_written = 0;
  std::vector<MotorLinkReport> reports;
  bool stop_on_fault = true;

  void step(double t, double dt) {
    while (auto line = link.poll(t)) {
      to_controller.send(line->view(), t);
      bytes_written += line->size();
    }
    max_unanswered = std::max(max_unanswered, link.unanswered());
    to_controller.deliver(t, [this](char c) { controller.receive(c); });
    controller.step(t, dt);
    to_host.send(controller.out, t);
    controller.out.clear();
    to_host.deliver(t, [this, t](char c) {
      if (auto r = link.push(c, t)) {
        reports.push_back(*r);
        if (r->kind == MotorLinkReport::Kind::fault && stop_on_fault) link.stop();
      }
    });
  }
};

constexpr double kDt = 0.0002;

class MotorLinkFlood : public ::testing::TestWithParam<int> {};

TEST_P(MotorLinkFlood, AThousandUpdatesASecondNeverOverflowTheBufferAndTheNewestWins) {
  MotorLinkConfig c;
  c.window = GetParam();
  Bench bench(c, AxisSet::all());
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  std::uniform_real_distribution<double> v(-120.0, 120.0);
  std::bernoulli_distribution poison(0.01);
  std::array<double, 3> last{};
  double next_update = 0;
  for (double t = 0; t < 6.0; t += kDt) {
    if (t < 5.0 && t >= next_update) {  // 1 kHz of new velocities for every axis
      next_update += 0.001;
      for (Axis a : kAxes) {
        const double value = poison(rng) ? std::nan("") : v(rng);
        if (bench.link.set_velocity(a, value) != MotorRequest::refused) last[axis_index(a)] = value;
      }
    }
    bench.step(t, kDt);
  }
  EXPECT_EQ(bench.controller.overflows, 0);
  EXPECT_FALSE(bench.controller.fault);
  EXPECT_LE(bench.max_unanswered, c.window);
  EXPECT_EQ(bench.max_unanswered, c.window);  // the flood did fill the window
  EXPECT_LE(bench.controller.max_queued, static_cast<std::size_t>(c.window));
  EXPECT_EQ(bench.link.state(), MotorLinkState::ok);
  EXPECT_GT(bench.link.events()[MotorLinkEvent::refused_non_finite], 0U);
  EXPECT_GT(bench.link.events()[MotorLinkEvent::velocity_clamped], 0U);
  EXPECT_EQ(bench.link.events()[MotorLinkEvent::error_range],
            0U);  // clamped within the controller's limits
  EXPECT_EQ(bench.controller.decoder.rejections().total(), 0U);
  // After the flood, every axis runs at the newest velocity it was given (clamped to 90).
  for (Axis a : kAxes) {
    const double want =
        static_cast<double>(*to_thousandths(std::clamp(last[axis_index(a)], -90.0, 90.0))) / 1000.0;
    EXPECT_EQ(bench.controller.velocity[axis_index(a)], want) << axis_letter(a);
  }
  // The link writes no faster than the 9600-baud line carries (960 bytes/s), and with a
  // window of 2 or more it keeps the line nearly full during the 5 s of flooding.
  const auto sent = bench.link.events()[MotorLinkEvent::command_sent];
  EXPECT_LE(bench.bytes_written, static_cast<std::size_t>(6.0 * 960 + 16));
  if (c.window >= 2) {
    // (not 100%: while a P's 12-byte answer is on its way back, only one command can follow)
    EXPECT_GT(bench.bytes_written, static_cast<std::size_t>(0.7 * 5.0 * 960));
  }
  RecordProperty("commands_sent", static_cast<int>(sent));
  RecordProperty("bytes_written", static_cast<int>(bench.bytes_written));
}

INSTANTIATE_TEST_SUITE_P(Windows, MotorLinkFlood, ::testing::Values(1, 2, 3, 8));

class MotorLinkLatency : public ::testing::TestWithParam<int> {};

TEST_P(MotorLinkLatency, ANewVelocityReachesTheMotorBehindAtMostTheWindowAndTheQueue) {
  MotorLinkConfig c;  // read-backs on
  c.window = GetParam();
  Bench bench(c, AxisSet::all());
  double worst_s = 0, sum_s = 0;
  double t = 0;
  const int kTrials = 100;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double busy_until = t + 0.3 + 0.00137 * trial;  // T and L keep the line full
    for (; t < busy_until; t += kDt) {
      bench.link.set_velocity(Axis::tilt, 10.0 + std::sin(40 * t));
      bench.link.set_velocity(Axis::left, -20.0 + std::cos(40 * t));
      bench.step(t, kDt);
    }
    const double want = 30.0 + 0.5 * trial;  // within the 90 deg/s limit
    bench.link.set_velocity(Axis::right, want);
    const double set_at = t;
    while (bench.controller.velocity[axis_index(Axis::right)] != want && t < set_at + 1.0) {
      bench.link.set_velocity(Axis::tilt, 10.0 + std::sin(40 * t));
      bench.link.set_velocity(Axis::left, -20.0 + std::cos(40 * t));
      bench.step(t, kDt);
      t += kDt;
    }
    worst_s = std::max(worst_s, t - set_at);
    sum_s += t - set_at;
  }
  // Ahead of the new R velocity: at most the window's unanswered commands, the queued T and L
  // and three P read-backs (newest-per-axis keeps the queue at one entry per axis). None takes
  // longer than a round trip: 11.5 ms for an 11-byte command on the wire, up to 5 ms before
  // the controller executes it, 12.5 ms for the longest reply.
  const double bound_s = (c.window + 2 + 3 + 1) * (11.5e-3 + 5e-3 + 12.5e-3);
  EXPECT_LT(worst_s, bound_s);
  EXPECT_EQ(bench.controller.overflows, 0);
  RecordProperty("worst_latency_us", static_cast<int>(std::lround(worst_s * 1e6)));
  RecordProperty("mean_latency_us", static_cast<int>(std::lround(sum_s / kTrials * 1e6)));
}

INSTANTIATE_TEST_SUITE_P(Windows, MotorLinkLatency, ::testing::Values(1, 2, 3, 8));

TEST(MotorLinkAgainstController, AnOverflowCausedElsewhereIsDetectedAndCleared) {
  MotorLinkConfig c = quiet_config();
  Bench bench(c, AxisSet::all());
  double t = 0;
  for (; t < 0.5; t += kDt) {
    bench.link.set_velocity(Axis::tilt, 5.0 + t);
    bench.step(t, kDt);
  }
  for (; !bench.to_controller.bytes.empty(); t += kDt) bench.step(t, kDt);
  // Between two of the link's commands, someone else floods the controller: nine queries.
  for (int i = 0; i < 9; ++i) {
    for (char ch : std::string_view("Q\r")) bench.controller.receive(ch);
  }
  ASSERT_TRUE(bench.controller.fault);
  int overflows_after_recovery = -1;

  const double end = t + 1.0;
  for (; t < end; t += kDt) {
    bench.link.set_velocity(Axis::tilt, 5.0 + t);
    bench.step(t, kDt);
    if (overflows_after_recovery < 0 && bench.link.state() == MotorLinkState::ok &&
        !bench.controller.fault) {
      overflows_after_recovery = bench.controller.overflows;
    }
  }
  // The link cannot know of the foreign commands, so its next ones may overflow the full
  // buffer too; but it sees the FAULT, stops, and from then on never overflows it again.
  EXPECT_GE(bench.link.events()[MotorLinkEvent::fault_entered], 1U);
  EXPECT_FALSE(bench.controller.fault);
  EXPECT_EQ(bench.link.state(), MotorLinkState::ok);
  EXPECT_NEAR(bench.controller.velocity[0], 5.0 + t, 0.1);  // and velocities flow again
  EXPECT_GE(overflows_after_recovery, 1);
  EXPECT_EQ(bench.controller.overflows, overflows_after_recovery);
}

TEST(MotorLinkAgainstController, ACutCableTimesOutProbesAndRecoversWhenMended) {
  MotorLinkConfig c;
  Bench bench(c, AxisSet::all());
  double t = 0;
  auto run_until = [&](double end) {
    for (; t < end; t += kDt) {
      bench.link.set_velocity(Axis::left, 12.0 + std::sin(t));
      bench.step(t, kDt);
      if (bench.link.state() == MotorLinkState::unresponsive) {
        EXPECT_LE(bench.link.unanswered(), 1);
      }
    }
  };
  run_until(1.0);
  bench.to_controller.cut = bench.to_host.cut = true;
  run_until(3.0);
  EXPECT_EQ(bench.link.state(), MotorLinkState::unresponsive);
  const auto timeouts = bench.link.events()[MotorLinkEvent::reply_timeout];
  EXPECT_GE(timeouts, 9U);  // one per 0.2 s without an answer
  EXPECT_LE(timeouts, 11U);
  bench.to_controller.cut = bench.to_host.cut = false;
  run_until(4.0);
  EXPECT_EQ(bench.link.state(), MotorLinkState::ok);
  EXPECT_GE(bench.link.events()[MotorLinkEvent::recovered], 1U);
  EXPECT_EQ(bench.controller.overflows, 0);
  EXPECT_NEAR(bench.controller.velocity[1], 12.0 + std::sin(t), 0.05);
}

TEST(MotorLinkAgainstController, ASlewAimsTheAxisAndReadBackFollowsIt) {
  MotorLinkConfig c;
  c.position_period_s = 0.05;
  Bench bench(c, AxisSet::all());
  bench.link.slew_to(Axis::tilt, 50);  // clamped to 40
  bench.link.slew_to(Axis::right, -15);
  for (double t = 0; t < 2.0; t += kDt) bench.step(t, kDt);
  EXPECT_EQ(bench.controller.angle[0], 40.0);  // 40 deg at 30 deg/s: there after 1.33 s
  EXPECT_EQ(bench.controller.angle[2], -15.0);
  // The latest read-back of each slewed axis reports the angle it reached.
  const auto last_angle = [&](Axis axis) -> std::optional<double> {
    for (auto r = bench.reports.rbegin(); r != bench.reports.rend(); ++r) {
      if (r->kind == MotorLinkReport::Kind::angle && r->reply.axis == axis) return r->reply.value;
    }
    return std::nullopt;
  };
  EXPECT_EQ(last_angle(Axis::tilt), 40.0);
  EXPECT_EQ(last_angle(Axis::right), -15.0);
  EXPECT_GT(bench.link.events()[MotorLinkEvent::position_reply], 3U * 30U);
}

TEST(MotorLinkAgainstController, OneControllerPerAxisEachOnItsOwnLine) {
  MotorLinkConfig base;
  MotorLinks links(MotorTopology::line_per_axis, base);
  ASSERT_EQ(links.line_count(), 3U);
  std::vector<ControllerModel> controllers;
  for (Axis a : kAxes) controllers.emplace_back(AxisSet::only(a));
  std::array<Wire, 3> down, up;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> v(-80.0, 80.0);
  std::array<double, 3> last{};
  for (double t = 0; t < 3.0; t += kDt) {
    if (t < 2.5) {
      for (Axis a : kAxes) {
        last[axis_index(a)] = v(rng);
        links.set_velocity(a, last[axis_index(a)]);
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      MotorLink& link = links.line(i);
      while (auto line = link.poll(t)) down[i].send(line->view(), t);
      EXPECT_LE(link.unanswered(), base.window);
      down[i].deliver(t, [&](char c) { controllers[i].receive(c); });
      controllers[i].step(t, kDt);
      up[i].send(controllers[i].out, t);
      controllers[i].out.clear();
      up[i].deliver(t, [&](char c) { link.push(c, t); });
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(controllers[i].decoder.rejections().total(), 0U) << i;  // only its own letter came
    EXPECT_EQ(controllers[i].overflows, 0);
    EXPECT_EQ(controllers[i].velocity[i], static_cast<double>(*to_thousandths(last[i])) / 1000.0);
    EXPECT_GT(controllers[i].executed, 100U);
  }
  EXPECT_EQ(links.line_of(Axis::right), 2U);
  MotorLinks shared(MotorTopology::shared_line, base);
  EXPECT_EQ(shared.line_count(), 1U);
  EXPECT_EQ(shared.line_of(Axis::right), 0U);
}

}  // namespace
}  // namespace gazed::drivers
