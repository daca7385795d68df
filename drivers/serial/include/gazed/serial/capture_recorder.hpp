#pragma once
// The capture writer of drivers/ (gazecap 1, PROTOCOLS.md "Captures") attached to lines through
// the recorder hook: every chunk a line reads or writes becomes one record, stamped relative to
// the capture's start on the lines' clock.

#include "gazed/drivers/capture.hpp"
#include "gazed/serial/byte_stream.hpp"
#include "gazed/serial/clock.hpp"

#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace gazed::serial {

/// The capture port of a line's name: "val" and "motor" (PROTOCOLS.md); nothing for others.
std::optional<drivers::CapturePort> capture_port(std::string_view line_name);

/// Seconds from `start` to `t`, exact to the nanosecond before the conversion to double.
double seconds_between(Clock::time_point start, Clock::time_point t);

/// One recorder for every line of a run (set_recorder() on each, sharing it). Single-threaded,
/// like the lines. Errors (a chunk of a line that is neither val nor motor, a chunk stamped
/// before the start, a failed stream) drop the record and are counted; no exception, no log.
class CaptureRecorder final : public ChunkRecorder {
 public:
  /// Writes the header ("# gazecap 1" and `header`) to `out` at once; records are stamped
  /// relative to `start`, which comes from the lines' clock. `out` must outlive the recorder.
  CaptureRecorder(std::ostream& out, std::span<const drivers::CaptureHeader> header,
                  Clock::time_point start);

  void on_chunk(Clock::time_point t, std::string_view port, Direction dir,
                std::string_view bytes) override;

  /// A "# text" comment line between records (e.g. "val reopened").
  void comment(std::string_view text);

  std::uint64_t records() const { return records_; }
  std::uint64_t errors() const { return errors_; }
  /// The latest error, empty if none ("port \"aux\" is neither val nor motor").
  const std::string& last_error() const { return last_error_; }

 private:
  void fail(std::string message);

  drivers::CaptureWriter writer_;
  Clock::time_point start_;
  std::uint64_t records_ = 0;
  std::uint64_t errors_ = 0;
  std::string last_error_;
};

}  // namespace gazed::serial
