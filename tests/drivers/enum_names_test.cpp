// The names of drivers/' enums, as docs/protocols.md lists them (the counters' names in the
// daemon's status JSON) and as PROTOCOLS.md "Captures" writes them.
#include "../common/expect_enum_names.hpp"
#include "gazed/drivers/capture.hpp"
#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/drivers/probocom.hpp"
#include "gazed/drivers/val_line.hpp"

#include <gtest/gtest.h>

namespace gazed::drivers {
namespace {

using testing::expect_enum_names;

TEST(EnumNames, CaptureWords) {
  expect_enum_names<CapturePort>([](CapturePort p) -> const char* {
    switch (p) {
      case CapturePort::val: return "val";
      case CapturePort::motor: return "motor";
    }
    return nullptr;
  });
  expect_enum_names<CaptureDirection>([](CaptureDirection d) -> const char* {
    switch (d) {
      case CaptureDirection::rx: return "rx";
      case CaptureDirection::tx: return "tx";
    }
    return nullptr;
  });
  EXPECT_EQ(name(CapturePort::motor), "motor");
  EXPECT_EQ(name(CaptureDirection::tx), "tx");
}

TEST(EnumNames, ValLineRejections) {
  expect_enum_names<ValLineReject>([](ValLineReject r) -> const char* {
    switch (r) {
      case ValLineReject::too_long: return "too_long";
      case ValLineReject::unknown_tag: return "unknown_tag";
      case ValLineReject::field_count: return "field_count";
      case ValLineReject::not_a_number: return "not_a_number";
      case ValLineReject::position_range: return "position_range";
      case ValLineReject::angle_range: return "angle_range";
    }
    return nullptr;
  });
  // The counters are labelled by index (the daemon's status loops over them).
  static_assert(kValLineRejectCount == ValLineRejectCounters::size());
  EXPECT_EQ(kValLineRejectNames[static_cast<std::size_t>(ValLineReject::position_range)],
            "position_range");
  EXPECT_EQ(name(ValLineReject::angle_range), "angle_range");
}

TEST(EnumNames, ProbocomEvents) {
  expect_enum_names<ProbocomEvent>([](ProbocomEvent e) -> const char* {
    switch (e) {
      case ProbocomEvent::request_sent: return "request_sent";
      case ProbocomEvent::sample: return "sample";
      case ProbocomEvent::timeout: return "timeout";
      case ProbocomEvent::stale_reply: return "stale_reply";
      case ProbocomEvent::unsolicited: return "unsolicited";
      case ProbocomEvent::wrong_kind: return "wrong_kind";
      case ProbocomEvent::refused: return "refused";
      case ProbocomEvent::invalid_reply: return "invalid_reply";
    }
    return nullptr;
  });
  static_assert(kProbocomEventCount == ProbocomEventCounters::size());
  EXPECT_EQ(name(ProbocomEvent::stale_reply), "stale_reply");
}

TEST(EnumNames, MotorCodecRejections) {
  expect_enum_names<MotorReplyReject>([](MotorReplyReject r) -> const char* {
    switch (r) {
      case MotorReplyReject::too_long: return "too_long";
      case MotorReplyReject::unknown_reply: return "unknown_reply";
      case MotorReplyReject::field_count: return "field_count";
      case MotorReplyReject::not_a_number: return "not_a_number";
      case MotorReplyReject::out_of_range: return "out_of_range";
    }
    return nullptr;
  });
  expect_enum_names<MotorCommandReject>([](MotorCommandReject r) -> const char* {
    switch (r) {
      case MotorCommandReject::too_long: return "too_long";
      case MotorCommandReject::unknown_command: return "unknown_command";
      case MotorCommandReject::field_count: return "field_count";
      case MotorCommandReject::wrong_axis: return "wrong_axis";
      case MotorCommandReject::not_a_number: return "not_a_number";
      case MotorCommandReject::too_many_decimals: return "too_many_decimals";
    }
    return nullptr;
  });
  static_assert(kMotorReplyRejectCount == MotorReplyRejectCounters::size());
  static_assert(kMotorCommandRejectCount == MotorCommandRejectCounters::size());
}

TEST(EnumNames, MotorLinkStatesAndEvents) {
  expect_enum_names<MotorLinkState>([](MotorLinkState s) -> const char* {
    switch (s) {
      case MotorLinkState::ok: return "ok";
      case MotorLinkState::stopping: return "stopping";
      case MotorLinkState::fault: return "fault";
      case MotorLinkState::unresponsive: return "unresponsive";
    }
    return nullptr;
  });
  expect_enum_names<MotorLinkEvent>([](MotorLinkEvent e) -> const char* {
    switch (e) {
      case MotorLinkEvent::command_sent: return "command_sent";
      case MotorLinkEvent::ack: return "ack";
      case MotorLinkEvent::position_reply: return "position_reply";
      case MotorLinkEvent::state_reply: return "state_reply";
      case MotorLinkEvent::error_syntax: return "error_syntax";
      case MotorLinkEvent::error_range: return "error_range";
      case MotorLinkEvent::error_fault: return "error_fault";
      case MotorLinkEvent::invalid_reply: return "invalid_reply";
      case MotorLinkEvent::velocity_replaced: return "velocity_replaced";
      case MotorLinkEvent::velocity_unchanged: return "velocity_unchanged";
      case MotorLinkEvent::velocity_clamped: return "velocity_clamped";
      case MotorLinkEvent::angle_clamped: return "angle_clamped";
      case MotorLinkEvent::refused_non_finite: return "refused_non_finite";
      case MotorLinkEvent::refused_axis: return "refused_axis";
      case MotorLinkEvent::discarded_by_stop: return "discarded_by_stop";
      case MotorLinkEvent::reply_timeout: return "reply_timeout";
      case MotorLinkEvent::late_reply: return "late_reply";
      case MotorLinkEvent::unsolicited_reply: return "unsolicited_reply";
      case MotorLinkEvent::fault_entered: return "fault_entered";
      case MotorLinkEvent::recovered: return "recovered";
    }
    return nullptr;
  });
  static_assert(kMotorLinkEventCount == MotorLinkEventCounters::size());
  EXPECT_EQ(name(MotorLinkState::unresponsive), "unresponsive");
}

}  // namespace
}  // namespace gazed::drivers
