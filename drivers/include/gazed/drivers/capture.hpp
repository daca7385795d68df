#pragma once
// Captures of what crossed the serial lines (shared/PROTOCOLS.md "Captures (gazecap 1)"):
//
//     # gazecap 1
//     # key: value
//     <t> <port> <dir> "<bytes>"
//
// A writer onto a std::ostream (other code attaches it to the lines and passes the time), a
// strict parser of the format, and a parser of `socat -v -x` transcripts into the same records.

#include "gazed/common/enum_names.hpp"
#include "gazed/drivers/wire_text.hpp"  // name()

#include <chrono>
#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::drivers {

/// The lines of a capture (PROTOCOLS.md "Captures"): `val`, `motor` (the shared motor line),
/// or `motor.T`, `motor.L`, `motor.R` (a head with one controller per axis, docs/replay.md).
enum class CapturePort : std::uint8_t { val, motor, motor_tilt, motor_left, motor_right };
constexpr auto enum_names(CapturePort) {
  return common::make_enum_names<CapturePort>({"val", "motor", "motor.T", "motor.L", "motor.R"});
}

/// The engine's port number of a capture port (0 VAL, 1 the shared or tilt line, 2 left, 3
/// right), and back (`per_axis`: ports 1..3 are motor.T/L/R, else port 1 is `motor`).
constexpr std::size_t capture_port_number(CapturePort p) {
  return p == CapturePort::val ? 0 : p == CapturePort::motor ? 1 : static_cast<std::size_t>(p) - 1;
}
constexpr CapturePort capture_port_of(std::size_t port, bool per_axis) {
  if (port == 0) return CapturePort::val;
  if (!per_axis) return CapturePort::motor;
  return static_cast<CapturePort>(port + 1);
}
constexpr bool is_motor_port(CapturePort p) { return p != CapturePort::val; }

enum class CaptureDirection : std::uint8_t {
  rx,  ///< bytes the daemon received from the device
  tx,  ///< bytes the daemon sent
};
constexpr auto enum_names(CaptureDirection) {
  return common::make_enum_names<CaptureDirection>({"rx", "tx"});
}

struct CaptureRecord {
  double t_s = 0;  ///< seconds since the capture began (a multiple of 1 µs once written)
  CapturePort port = CapturePort::val;
  CaptureDirection dir = CaptureDirection::rx;
  std::string bytes;  ///< the chunk exactly as read or written (need not be a whole frame)
  bool operator==(const CaptureRecord&) const = default;
};

struct CaptureHeader {
  std::string key;
  std::string value;
  bool operator==(const CaptureHeader&) const = default;
};

/// What an event line tells (docs/replay.md "Captures"): gazed writes one when a line opens
/// or is lost, when it is told to stop, and each time its deadline timer fires, so that a
/// replay feeds the engine the same calls at the same times.
enum class CaptureEventKind : std::uint8_t {
  up,        ///< a line opened: port, line
  down,      ///< a line was lost: port, line, detail (why, e.g. "end of file")
  shutdown,  ///< SIGTERM or SIGINT (or --duration): the daemon stops the motors
  tick,      ///< the daemon's deadline timer fired
};
constexpr auto enum_names(CaptureEventKind) {
  return common::make_enum_names<CaptureEventKind>({"up", "down", "shutdown", "tick"});
}

/// Highest port number of an event: 0 VAL, 1 the shared motor line (or the tilt's), 2 and 3
/// the pans' lines of a head with one controller per axis.
inline constexpr std::size_t kCaptureEventMaxPort = 3;

/// One event line, a comment of gazecap 1:
///
///     # event <t> up <port> <line>             # event 0.001345 up 0 val
///     # event <t> down <port> <line>[ <why>]   # event 4.500120 down 0 val end of file
///     # event <t> shutdown                     # event 8.002020 shutdown
///     # event <t> tick                         # event 0.201502 tick
///
/// t as a record's (seconds since the capture began, six fraction digits); one space between
/// fields; <line> printable without blanks; <why> the rest of the line (printable, blanks
/// allowed, up or down only).
struct CaptureEvent {
  double t_s = 0;  ///< seconds since the capture began (a multiple of 1 µs once written)
  CaptureEventKind kind = CaptureEventKind::tick;
  std::size_t port = 0;  ///< up, down: 0 .. kCaptureEventMaxPort
  std::string line{};    ///< up, down: the line's name ("val", "motor", "motor.T")
  std::string detail{};  ///< up, down: free text after the name ("end of file"); may be empty
  bool operator==(const CaptureEvent&) const = default;
};

/// An event and its place in the file: after `records_before` records.
struct PlacedCaptureEvent {
  std::size_t records_before = 0;
  CaptureEvent event;
  bool operator==(const PlacedCaptureEvent&) const = default;
};

/// The text of an event's comment, without "# " and the LF ("event 4.500120 down 0 val end of
/// file"), appended to `out`; or what is wrong with the event (nothing appended): t
/// non-finite, negative or >= 1e9 s, a port above kCaptureEventMaxPort, an up/down without a
/// line name, a name with a blank or a byte that is not printable, a detail that is not
/// printable, or a line or detail on a shutdown or tick.
std::optional<std::string> append_capture_event(std::string& out, const CaptureEvent& event);

struct CaptureEventParse {
  CaptureEvent event;
  std::optional<std::string> error;  ///< what was wrong
  bool ok() const { return !error.has_value(); }
};

/// Reads the text of an event comment, "event <t> <kind> ..." (the line without its "# ").
CaptureEventParse parse_capture_event(std::string_view text);

struct Capture {
  std::vector<CaptureHeader> header;  ///< the "# key: value" lines before the first record
  std::vector<CaptureRecord> records;
  std::vector<PlacedCaptureEvent> events;  ///< the "# event" lines, in file order
};

struct CaptureError {
  std::size_t line = 0;  ///< 1-based line of the input
  std::string message;
};

/// A parse: the capture, or the first error (with what was read before it).
struct CaptureParse {
  Capture capture;
  std::optional<CaptureError> error;
  bool ok() const { return !error.has_value(); }
};

/// The C-escaping of PROTOCOLS.md: \r \n \t \\ \" and \xHH (two lower-case hex digits) for
/// any other byte outside 0x20 .. 0x7e; every other byte as itself.
void append_capture_escaped(std::string& out, std::string_view bytes);

/// Writes a capture to a stream. Nothing is written by a call that returns an error.
class CaptureWriter {
 public:
  explicit CaptureWriter(std::ostream& out) : out_(out) {}

  /// "# gazecap 1" and one "# key: value" line per header. start_s: the monotonic time the
  /// capture begins at; records are stamped relative to it. Keys: letters, digits, '_', '-',
  /// '.'; values: printable ASCII (0x20 .. 0x7e). Call once, first.
  std::optional<std::string> begin(std::span<const CaptureHeader> header, double start_s);

  /// One record: `<t> <port> <dir> "<bytes>"`, t = now_s - start_s with six fraction digits.
  /// Errors: begin() not called, t non-finite, negative or >= 1e9 s, t earlier than the previous
  /// record's (to the microsecond), a failed stream. An empty chunk writes nothing.
  std::optional<std::string> record(double now_s, CapturePort port, CaptureDirection dir,
                                    std::string_view bytes);

  /// A comment line "# text" (printable ASCII only), anywhere after begin(). Text that starts
  /// "event " is refused: it would read as an event line (write those with event()).
  std::optional<std::string> comment(std::string_view text);

  /// An event line "# event <t> ..." (append_capture_event), anywhere after begin(). Its t_s is
  /// capture time already, as CaptureRecord's (the caller subtracts the start); events need
  /// not be in time order with the records.
  std::optional<std::string> event(const CaptureEvent& event);

 private:
  std::ostream& out_;
  bool begun_ = false;
  double start_s_ = 0;
  std::int64_t last_us_ = 0;
};

/// Writes a whole capture (header, records and events, t_s as given) in gazecap 1; each event
/// before the record its records_before counts to (events in file order).
std::optional<std::string> write_capture(std::ostream& out, const Capture& capture);

/// Parses gazecap 1, strictly: the first line is "# gazecap 1"; other lines starting with '#'
/// are comments anywhere ("# key: value" before the first record, with a key as above and a
/// printable value, are the header; "# event ..." lines are events, parse_capture_event, and
/// one that does not parse is an error); empty lines are skipped; a record is `<t> <port> <dir>
/// "<bytes>"` with t = 1 to 9 digits '.' six digits, single spaces between fields, nothing after
/// the closing quote, only the escapes above, no empty chunk, and records in time order (equal
/// times allowed). A CR anywhere is an error (the file was given CR LF line ends). The error names
/// the line and what was wrong.
CaptureParse parse_capture(std::string_view text);

/// A socat timestamp: its calendar date and time of day taken as UTC (socat prints the local
/// time; only differences are used, so the zone does not matter), to the microsecond.
using SocatTime = std::chrono::sys_time<std::chrono::microseconds>;

struct SocatTimeParse {
  SocatTime time{};
  std::optional<std::string> error;  ///< what was wrong, naming the text
  bool ok() const { return !error.has_value(); }
};

/// socat's timestamp, "2026/12/13" and "08:32:50.000851503": a Gregorian date (the day must
/// exist: 2026/02/29 is an error), hh:mm:ss (a leap second :60 allowed) and a fraction of six
/// digits (microseconds) or nine. Nine digits are socat 1.7.4's microseconds padded with three
/// leading zeros when `microseconds_in_nine_digits` (".000257820" is 0.257820 s; other nine
/// digits are an error), else nanoseconds (truncated to the microsecond).
SocatTimeParse parse_socat_time(std::string_view date, std::string_view time,
                                bool microseconds_in_nine_digits = true);

/// The header line of a block of `socat -v -x`: "> 2026/12/13 08:32:50.000851503  length=37
/// from=0 to=36" ('>' or '<', the time, the block's byte count and its offsets in its direction).
struct SocatBlockHeader {
  char marker = '>';
  SocatTime time{};
  std::int64_t length = 0;
  std::int64_t from = 0;
  std::int64_t to = 0;  ///< from + length - 1
};

struct SocatBlockHeaderParse {
  SocatBlockHeader header;
  std::optional<std::string> error;
  bool ok() const { return !error.has_value(); }
};

/// Parses one block header line (the time as parse_socat_time reads it); an error names what
/// was wrong. parse_socat_transcript reads every block's header with it.
SocatBlockHeaderParse parse_socat_block_header(std::string_view line,
                                               bool microseconds_in_nine_digits = true);

/// How to read a `socat -v -x` transcript of one line.
struct SocatOptions {
  CapturePort port = CapturePort::val;
  /// socat marks data from its first address to its second with '>', the other way with '<'.
  /// With the device first (`socat -v -x /dev/ttyS0,raw PTY,link=...`), '>' is rx.
  char rx_marker = '>';
  /// socat 1.7.4 prints the microseconds of its timestamps padded to nine digits
  /// (".000257820" is 0.257820 s). Set false for a socat that prints real nanoseconds.
  bool microseconds_in_nine_digits = true;
};

/// Parses the stderr of `socat -v -x` (blocks of a header line "> 2026/12/13 08:32:50.000851503
/// length=37 from=0 to=36", hex-dump lines, and "--"). Times become seconds since the first
/// block; the hex bytes are checked against length=, from= and to= (the dump's text column is
/// ignored). Lines not belonging to a block are errors, as are times going backwards.
CaptureParse parse_socat_transcript(std::string_view text, const SocatOptions& options = {});

}  // namespace gazed::drivers
