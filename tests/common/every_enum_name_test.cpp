// Every enum name table of the floors below the engine (gazed/common/enum_names.hpp), against
// this file's own naming of each enumerator: the words the logs, the status JSON, the captures,
// the command lines and the docs rely on, byte for byte. One file, so that a renamed word shows
// here whatever module it lives in; an enumerator added without a name fails to compile here
// (expect_enum_names.hpp). The engine's, daemon's and config's enums are to join it.
#include "expect_enum_names.hpp"
#include "gazed/control/stabilizer.hpp"
#include "gazed/drivers/capture.hpp"
#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/motor_link.hpp"
#include "gazed/drivers/probocom.hpp"
#include "gazed/drivers/val_line.hpp"
#include "gazed/kinematics/camera.hpp"
#include "gazed/kinematics/head.hpp"
#include "gazed/serial/byte_stream.hpp"
#include "gazed/serial/serial_settings.hpp"
#include "gazed/sim/wire_format.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using gazed::common::testing::expect_enum_names;

namespace gazed::serial {
namespace {

// The words of docs/serial.md and of the daemon's log and capture event lines.
TEST(EnumNames, SerialStreams) {
  expect_enum_names<Direction>([](Direction d) -> const char* {
    switch (d) {
      case Direction::rx: return "rx";
      case Direction::tx: return "tx";
    }
    return nullptr;
  });
  expect_enum_names<CloseReason>([](CloseReason r) -> const char* {
    switch (r) {
      case CloseReason::stopped: return "stopped";
      case CloseReason::end_of_file: return "end of file";
      case CloseReason::read_error: return "read error";
      case CloseReason::write_error: return "write error";
      case CloseReason::end_of_data: return "end of data";
    }
    return nullptr;
  });
  expect_enum_names<StreamEvent::Kind>([](StreamEvent::Kind k) -> const char* {
    switch (k) {
      case StreamEvent::Kind::opened: return "opened";
      case StreamEvent::Kind::closed: return "closed";
      case StreamEvent::Kind::open_failed: return "open failed";
    }
    return nullptr;
  });
  expect_enum_names<WriteResult>([](WriteResult r) -> const char* {
    switch (r) {
      case WriteResult::queued: return "queued";
      case WriteResult::refused_closed: return "refused: closed";
      case WriteResult::refused_full: return "refused: queue full";
    }
    return nullptr;
  });
  EXPECT_EQ(to_string(CloseReason::read_error), "read error");
  EXPECT_EQ(to_string(static_cast<Direction>(9)), "(invalid direction)");
  EXPECT_EQ(to_string(static_cast<CloseReason>(9)), "(invalid close reason)");
  EXPECT_EQ(to_string(static_cast<StreamEvent::Kind>(9)), "(invalid event kind)");
  EXPECT_EQ(to_string(static_cast<WriteResult>(9)), "(invalid write result)");
}

// The words of docs/serial.md and the configuration.
TEST(EnumNames, SerialSettings) {
  expect_enum_names<Parity>([](Parity p) -> const char* {
    switch (p) {
      case Parity::none: return "none";
      case Parity::even: return "even";
      case Parity::odd: return "odd";
    }
    return nullptr;
  });
  expect_enum_names<FlowControl>([](FlowControl f) -> const char* {
    switch (f) {
      case FlowControl::none: return "none";
      case FlowControl::rtscts: return "rtscts";
      case FlowControl::xonxoff: return "xonxoff";
    }
    return nullptr;
  });
  EXPECT_FALSE(common::enum_from_name<FlowControl>("hardware").has_value());
  EXPECT_EQ(to_string(static_cast<Parity>(7)), "(invalid parity)");
  EXPECT_EQ(to_string(static_cast<FlowControl>(7)), "(invalid flow control)");
}

}  // namespace
}  // namespace gazed::serial

namespace gazed::drivers {
namespace {

TEST(EnumNames, CaptureWords) {
  expect_enum_names<CapturePort>([](CapturePort p) -> const char* {
    switch (p) {
      case CapturePort::val: return "val";
      case CapturePort::motor: return "motor";
      case CapturePort::motor_tilt: return "motor.T";  // PROTOCOLS.md: a line per axis
      case CapturePort::motor_left: return "motor.L";
      case CapturePort::motor_right: return "motor.R";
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
  expect_enum_names<CaptureEventKind>([](CaptureEventKind k) -> const char* {
    switch (k) {
      case CaptureEventKind::up: return "up";
      case CaptureEventKind::down: return "down";
      case CaptureEventKind::shutdown: return "shutdown";
      case CaptureEventKind::tick: return "tick";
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

namespace gazed::kin {
namespace {

TEST(EnumNames, AimStatus) {
  expect_enum_names<AimStatus>([](AimStatus s) -> const char* {
    switch (s) {
      case AimStatus::ok: return "ok";
      case AimStatus::non_finite_input: return "non-finite input";
      case AimStatus::inside_tilt_circle: return "target inside the tilt offset circle";
      case AimStatus::behind_head: return "target behind the head";
      case AimStatus::tilt_out_of_range: return "tilt out of range";
      case AimStatus::pan_out_of_range: return "pan out of range";
    }
    return nullptr;
  });
  EXPECT_STREQ(to_string(AimStatus::behind_head), "target behind the head");
  EXPECT_STREQ(to_string(static_cast<AimStatus>(99)), "unknown");
}

TEST(EnumNames, StereoStatus) {
  expect_enum_names<StereoStatus>([](StereoStatus s) -> const char* {
    switch (s) {
      case StereoStatus::ok: return "ok";
      case StereoStatus::too_few_views: return "fewer than two views";
      case StereoStatus::degenerate: return "rays parallel or views degenerate";
      case StereoStatus::non_finite_input: return "non-finite input";
    }
    return nullptr;
  });
  EXPECT_STREQ(to_string(StereoStatus::degenerate), "rays parallel or views degenerate");
  EXPECT_STREQ(to_string(static_cast<StereoStatus>(99)), "unknown");
}

TEST(EnumNames, Side) {
  expect_enum_names<Side>([](Side s) -> const char* {
    switch (s) {
      case Side::left: return "left";
      case Side::right: return "right";
    }
    return nullptr;
  });
}

}  // namespace
}  // namespace gazed::kin

namespace gazed::control {
namespace {

TEST(EnumNames, Method) {
  expect_enum_names<Method>([](Method m) -> const char* {
    switch (m) {
      case Method::predictive: return "predictive";
      case Method::differencing: return "differencing";
      case Method::jacobian: return "jacobian";
    }
    return nullptr;
  });
  EXPECT_EQ(method_from_string("jacobian"), Method::jacobian);
  EXPECT_EQ(method_from_string("Jacobian"), std::nullopt);
  EXPECT_STREQ(to_string(static_cast<Method>(9)), "unknown");
  // printf("%s") takes it as it is (the daemon's status line does).
  char line[40];
  std::snprintf(line, sizeof line, "mode %s", to_string(Method::differencing));
  EXPECT_STREQ(line, "mode differencing");
}

TEST(EnumNames, Status) {
  expect_enum_names<Status>([](Status s) -> const char* {
    switch (s) {
      case Status::ok: return "ok";
      case Status::warming_up: return "warming up";
      case Status::holding: return "holding";
      case Status::target_unreachable: return "target unreachable";
      case Status::no_target: return "no target";
      case Status::no_data: return "no data";
      case Status::motors_unknown: return "motor angles unknown";
      case Status::bad_sample: return "bad sample";
      case Status::non_finite: return "non-finite result";
      case Status::invalid_config: return "invalid configuration";
    }
    return nullptr;
  });
  EXPECT_STREQ(to_string(static_cast<Status>(99)), "unknown");
}

TEST(EnumNames, PidInput) {
  expect_enum_names<PidInput>([](PidInput p) -> const char* {
    switch (p) {
      case PidInput::desired_velocity: return "desired_velocity";
      case PidInput::velocity_error: return "velocity_error";
    }
    return nullptr;
  });
}

}  // namespace
}  // namespace gazed::control

namespace gazed::sim {
namespace {

// The words of `gazesim-serve --protocol` and of the captures' "protocol" header.
TEST(EnumNames, SimValProtocol) {
  expect_enum_names<ValProtocol>([](ValProtocol p) -> const char* {
    switch (p) {
      case ValProtocol::robotalk: return "robotalk";
      case ValProtocol::probocom: return "probocom";
    }
    return nullptr;
  });
}

}  // namespace
}  // namespace gazed::sim
