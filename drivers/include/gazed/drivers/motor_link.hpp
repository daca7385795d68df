#pragma once
// The host side of one motor-controller line as a sans-IO state machine (shared/PROTOCOLS.md
// "Motor controller"; TR394 6.2: a flooded controller buffer "hangs up the whole process").
// Time is an argument (seconds, monotonic); bytes go in and out as values. See
// docs/protocols.md for the choices made where PROTOCOLS.md is silent.

#include "gazed/drivers/controller_timing.hpp"
#include "gazed/common/enum_names.hpp"
#include "gazed/drivers/motor_codec.hpp"
#include "gazed/drivers/protocol_types.hpp"
#include "gazed/drivers/wire_text.hpp"

#include <array>
#include <utility>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gazed::drivers {

/// What the link lets reach a motor: slew targets and velocities beyond these are clamped to
/// them (defaults: the simulator's limits, PROTOCOLS.md). Not config::MotorLimits, the
/// daemon's `motors.limits` intervals, which the config binding turns into these.
struct LinkLimits {
  double tilt_deg = 40.0;      ///< slew targets of T within [-tilt_deg, tilt_deg]
  double pan_deg = 60.0;       ///< slew targets of L and R within [-pan_deg, pan_deg]
  double velocity_dps = 90.0;  ///< |velocity| of any axis
};

struct MotorLinkConfig {
  AxisSet axes = AxisSet::all();       ///< the axes this controller drives (one line)
  int buffer_size = kMotorBufferSize;  ///< the controller's input buffer (PROTOCOLS.md: 8)
  /// Unanswered commands at most. 2 keeps the 9600-baud line busy (a command is on the wire
  /// while the previous one is executed and answered) while a new velocity waits behind at
  /// most one other command; see docs/protocols.md.
  int window = 2;
  /// A command unanswered this long is a timeout. Must exceed the time a full buffer takes to
  /// drain (buffer_size * 5 ms) plus a command's and a reply's time on the wire.
  double reply_timeout_s = 0.2;
  /// Each axis's angle is read back with P this often; 0 turns read-back off.
  double position_period_s = 0.1;
  /// A velocity equal to the last one sent for the axis (and not since disturbed by an error,
  /// a slew, a stop or a timeout) is not sent again.
  bool suppress_repeats = true;
  LinkLimits limits;
  /// The line's and the controller's timing (wire time of a byte, the 5 ms tick): dates each
  /// reply's execution (MotorLinkReport::executed_s) and predicts when a command would run.
  ControllerTimingConfig timing;
};
/// An error text naming the bad parameter, or nullopt.
std::optional<std::string> validate(const MotorLinkConfig& config);

enum class MotorLinkState : std::uint8_t {
  ok,            ///< commands flow
  stopping,      ///< S written, waiting for its K; nothing else is sent meanwhile
  fault,         ///< E3 or "Q FAULT" seen: nothing is sent until the owner calls stop()
  unresponsive,  ///< a reply timed out: only Q probes are sent until one is answered
};
constexpr auto enum_names(MotorLinkState) {
  return common::make_enum_names<MotorLinkState>({"ok", "stopping", "fault", "unresponsive"});
}

/// Counted events of the link, with names for status output.
enum class MotorLinkEvent : std::uint8_t {
  command_sent,
  ack,                 ///< K
  position_reply,      ///< P<axis> <deg>
  state_reply,         ///< Q <OK|FAULT> <free>
  error_syntax,        ///< E1
  error_range,         ///< E2 (reported to the owner with the command)
  error_fault,         ///< E3
  invalid_reply,       ///< a reply line the decoder rejected (reasons: reply_rejections())
  velocity_replaced,   ///< a newer velocity (or slew) replaced an unsent one
  velocity_unchanged,  ///< equal to the last one sent: not sent again
  velocity_clamped,    ///< |velocity| beyond the limit: sent at the limit
  angle_clamped,       ///< slew target beyond the axis limit: sent at the limit
  refused_non_finite,  ///< a non-finite velocity or angle: refused, nothing queued
  refused_axis,        ///< an axis this controller does not drive
  discarded_by_stop,   ///< queued (unsent) commands dropped by stop()
  reply_timeout,
  late_reply,         ///< a reply that cannot answer the oldest unanswered command: dropped
  unsolicited_reply,  ///< a reply while nothing is unanswered: dropped
  fault_entered,
  recovered,  ///< a Q probe was answered after a timeout
};
constexpr auto enum_names(MotorLinkEvent) {
  return common::make_enum_names<MotorLinkEvent>({"command_sent",       "ack",
                                                  "position_reply",     "state_reply",
                                                  "error_syntax",       "error_range",
                                                  "error_fault",        "invalid_reply",
                                                  "velocity_replaced",  "velocity_unchanged",
                                                  "velocity_clamped",   "angle_clamped",
                                                  "refused_non_finite", "refused_axis",
                                                  "discarded_by_stop",  "reply_timeout",
                                                  "late_reply",         "unsolicited_reply",
                                                  "fault_entered",      "recovered"});
}
inline constexpr const auto& kMotorLinkEventNames = common::enum_table<MotorLinkEvent>();
inline constexpr std::size_t kMotorLinkEventCount = kMotorLinkEventNames.size();
using MotorLinkEventCounters = Counters<MotorLinkEvent>;

/// What the owner is told about as replies arrive (besides the counters).
struct MotorLinkReport {
  enum class Kind : std::uint8_t {
    angle,         ///< a P reply: reply.axis, reply.value (deg)
    state,         ///< a Q reply: reply.fault, reply.free_slots
    range_error,   ///< E2: `command` was refused by the controller and changed nothing
    syntax_error,  ///< E1: `command` was not understood (line noise: the encoder is exact)
    fault,         ///< the controller is in FAULT: call stop()
    recovered,     ///< the controller answers again after a timeout
    executed,      ///< K to a velocity command: the controller ran it at executed_s
  };
  Kind kind = Kind::angle;
  MotorCommand command;  ///< the command answered (value as sent, deg or deg/s)
  MotorReply reply;
  double sent_s = 0;      ///< when the command was handed out by poll()
  double received_s = 0;  ///< arrival of the reply's LF
  /// When the controller ran the answered command (ControllerTiming::on_reply): a P's angle
  /// is the angle then, a velocity took effect then.
  double executed_s = 0;
  bool executed_exact = false;  ///< the reply was not queued behind another
};

/// Result of a request to the link.
enum class MotorRequest : std::uint8_t {
  queued,     ///< will be sent (possibly clamped: see the counters)
  unchanged,  ///< equal to the last velocity sent: nothing to send
  refused,    ///< non-finite value or an axis this controller does not drive
};

/// One controller on one line. The owner:
///  - sets what it wants: set_velocity(), slew_to(), stop(), request_state();
///  - calls poll(now_s) in a loop until it returns nothing, writing each line it returns,
///    whenever it set something, read something, or reached next_deadline_s();
///  - hands every chunk read to on_bytes(chunk, now_s, sink).
///
/// Guarantees: never more than `window` commands unanswered; per axis only the newest
/// velocity or slew is sent (a newer one replaces an unsent older one, keeping its place in
/// line); queued items go out oldest first, so no axis starves; every value on the wire is
/// finite and within the limits. stop() drops everything queued and sends S as soon as a slot
/// is free; a timeout clears the count of unanswered commands and probes with Q until the
/// controller answers (see docs/protocols.md for why this cannot overflow a live controller).
class MotorLink {
 public:
  /// config must pass validate().
  explicit MotorLink(const MotorLinkConfig& config);

  MotorRequest set_velocity(Axis axis, double velocity_dps);
  MotorRequest slew_to(Axis axis, double angle_deg);
  /// The angle (deg) a slew_to(axis, angle_deg) would send: clamped to the axis limit and
  /// rounded to the wire's 0.001 deg (NaN for a non-finite angle). `clamped`: set when the
  /// limit applied.
  double slew_destination_deg(Axis axis, double angle_deg, bool* clamped = nullptr) const;
  /// Discards everything queued and sends S when a slot is free (while unresponsive: once
  /// the controller answers again): stops all axes, clears a fault. The state is `stopping`
  /// from when S is written until its K.
  void stop();
  /// Queues a Q (the answer comes as a MotorLinkReport::Kind::state).
  void request_state();
  /// A reload's live settings (daemon::Engine::reload): the read-back period (0: off; the next
  /// read-back of each axis keeps its time, the following ones use the new period) and the
  /// limits (a motion queued but not yet sent is clamped to them). Everything else of the
  /// configuration stays. Returns validate()'s error, changing nothing, for a bad period.
  std::optional<std::string> retune(double position_period_s, const LinkLimits& limits);

  /// The next line to write now, if the window and the state allow one. Also detects reply
  /// timeouts and schedules P read-backs, so call it at next_deadline_s() at the latest.
  std::optional<MotorLine> poll(double now_s);
  /// The next time poll() needs calling without new input: a reply deadline or a read-back
  /// (0 before the first poll(): due at once; +infinity when nothing is due).
  double next_deadline_s() const;

  /// One byte read at now_s; a report when it completes a reply the owner should hear of.
  std::optional<MotorLinkReport> push(char byte, double now_s);
  template <class Sink>
  void on_bytes(std::string_view bytes, double now_s, Sink&& sink) {
    for (char c : bytes) {
      if (auto r = push(c, now_s)) sink(*r);
    }
  }

  MotorLinkState state() const { return state_; }
  int unanswered() const { return static_cast<int>(in_flight_size_); }
  /// When velocity commands of `bytes[i]` bytes for the axes T, L, R (those this line drives,
  /// in that order) handed to the link at now_s would run at the controller: behind what is in
  /// flight, the window and the line (queued read-backs and probes are not counted). The other
  /// axes' entries are left as they are.
  void predict_execution_s(double now_s, const std::array<std::size_t, 3>& bytes,
                           std::array<double, 3>& execution_s) const;
  const ControllerTiming& timing() const { return timing_; }
  /// True while a velocity or slew of `axis` waits for a slot in the window (set, not yet
  /// handed out by poll(), nor dropped by stop()).
  bool motion_queued(Axis axis) const { return motion_[axis_index(axis)].pending; }
  const MotorLinkConfig& config() const { return config_; }
  const MotorLinkEventCounters& events() const { return events_; }
  const MotorReplyRejectCounters& reply_rejections() const { return decoder_.rejections(); }

  /// Largest buffer_size validate() accepts.
  static constexpr int kMaxBufferSize = 64;

 private:
  struct Sent {
    MotorCommand::Kind kind = MotorCommand::Kind::stop;
    Axis axis = Axis::tilt;
    std::int64_t thousandths = 0;
    double sent_s = 0;
    bool probe = false;
    double arrival_s = 0;  // its last byte at the controller (ControllerTiming::on_sent)
  };
  struct Motion {  // the newest unsent velocity or slew of an axis
    bool pending = false;
    MotorCommand::Kind kind = MotorCommand::Kind::velocity;
    std::int64_t thousandths = 0;
    std::uint64_t seq = 0;
  };
  struct Flag {  // an unsent P or Q
    bool pending = false;
    std::uint64_t seq = 0;
  };
  struct Velocity {  // the last velocity sent to an axis, when known to be in effect or on its way
    bool known = false;
    std::int64_t thousandths = 0;
  };

  std::optional<MotorLine> send(Sent s);
  void check_timeout(double now_s);
  void schedule_read_backs(double now_s);
  std::optional<MotorLinkReport> handle_reply(const MotorReply& reply, double now_s,
                                              std::size_t bytes);
  std::optional<MotorLinkReport> enter_fault(const Sent& answered, const MotorReply& reply,
                                             double now_s);
  void forget_velocities();
  void resend_stop();
  const Sent& oldest() const { return in_flight_[in_flight_head_]; }
  void pop_oldest();
  void clear_in_flight();
  MotorRequest request_motion(Axis axis, MotorCommand::Kind kind, double value);
  /// A finite value on the wire's grid within the kind's limit for the axis; `clamped` when cut.
  std::int64_t limited_thousandths(Axis axis, MotorCommand::Kind kind, double value,
                                   bool& clamped) const;
  MotorRequest queue_motion(Axis axis, MotorCommand::Kind kind, std::int64_t thousandths);

  MotorLinkConfig config_;
  std::int64_t velocity_limit_thousandths_;
  std::array<std::int64_t, 3> angle_limit_thousandths_{};
  MotorReplyDecoder decoder_;
  MotorLinkEventCounters events_;
  MotorLinkState state_ = MotorLinkState::ok;

  std::array<Sent, kMaxBufferSize> in_flight_{};
  std::size_t in_flight_head_ = 0;
  std::size_t in_flight_size_ = 0;

  std::array<Motion, 3> motion_{};
  std::array<Flag, 3> position_{};
  Flag query_;
  bool stop_pending_ = false;
  std::uint64_t next_seq_ = 1;

  std::array<Velocity, 3> velocity_{};
  std::array<double, 3> next_read_back_s_{};
  bool started_ = false;
  ControllerTiming timing_;
  std::size_t reply_bytes_ = 0;  // bytes of the reply line being read
};

/// The two topologies of PROTOCOLS.md.
enum class MotorTopology : std::uint8_t {
  shared_line,    ///< all three axes on one controller line (the default)
  line_per_axis,  ///< one controller per axis, each on its own line, accepting its own letter
};

/// The links of a head: one (shared_line) or three (line_per_axis, in the order T, L, R),
/// each built from `base` with its own AxisSet. Routes per-axis requests to the right line.
class MotorLinks {
 public:
  MotorLinks(MotorTopology topology, const MotorLinkConfig& base);

  MotorTopology topology() const { return topology_; }
  std::size_t line_count() const { return topology_ == MotorTopology::shared_line ? 1 : 3; }
  MotorLink& line(std::size_t i) { return links_[i]; }
  const MotorLink& line(std::size_t i) const { return links_[i]; }
  /// The line that drives an axis.
  std::size_t line_of(Axis axis) const {
    return topology_ == MotorTopology::shared_line ? 0 : axis_index(axis);
  }
  MotorLink& link_for(Axis axis) { return links_[line_of(axis)]; }

  MotorRequest set_velocity(Axis axis, double velocity_dps) {
    return link_for(axis).set_velocity(axis, velocity_dps);
  }
  MotorRequest slew_to(Axis axis, double angle_deg) {
    return link_for(axis).slew_to(axis, angle_deg);
  }
  double slew_destination_deg(Axis axis, double angle_deg, bool* clamped = nullptr) const {
    return links_[line_of(axis)].slew_destination_deg(axis, angle_deg, clamped);
  }
  /// S on every line.
  void stop();
  /// MotorLink::retune on every line.
  std::optional<std::string> retune(double position_period_s, const LinkLimits& limits);

 private:
  static MotorLinkConfig config_for(MotorTopology topology, const MotorLinkConfig& base,
                                    std::size_t line);
  MotorTopology topology_;
  std::array<MotorLink, 3> links_;
};

}  // namespace gazed::drivers
