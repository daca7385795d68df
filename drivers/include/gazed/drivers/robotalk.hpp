#pragma once
// robotalk: VAL pushes one line per sample to the host (shared/PROTOCOLS.md "robotalk";
// TR394 4: SENDCOMPOUND / SENDPPOINT).
//
//     C <X> <Y> <Z> <O> <A> <T>\r\n        compound transformation: mm, mm, mm, deg, deg, deg
//     P <J1> <J2> <J3> <J4> <J5> <J6>\r\n  precision point: joint angles, deg

#include "gazed/drivers/line_framer.hpp"
#include "gazed/drivers/protocol_types.hpp"
#include "gazed/drivers/val_line.hpp"
#include "gazed/drivers/wire_text.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace gazed::drivers {

/// Streaming decoder of the host side. Feed it the bytes as they are read, in chunks of any
/// size; it returns a frame when the LF of a valid line arrives (the moment the host stamps
/// it, PROTOCOLS.md). An invalid line is dropped and counted by reason, never half passed on.
/// Bytes before the first LF after construction or restart() are discarded; after an overlong
/// line, everything up to the next LF is. Memory is bounded: one line of 96 bytes.
class RobotalkDecoder {
 public:
  RobotalkDecoder() = default;

  /// One byte; a frame when it completed a valid line.
  std::optional<ValSample> push(char byte);
  /// The bytes on the wire of the frame the last push() returned, its CR LF included (VAL took
  /// the pose about that many byte times before its LF: the host dates the sample by it).
  std::size_t last_frame_bytes() const { return framer_.line_bytes(); }

  /// A chunk; sink(const ValSample&) for each frame it completes, in order.
  template <class Sink>
  void feed(std::string_view bytes, Sink&& sink) {
    for (char c : bytes) {
      if (auto s = push(c)) sink(*s);
    }
  }

  /// Start over as at start-up: the partial line is dropped and bytes up to the next LF are
  /// discarded (for a line that was reopened).
  void restart() { framer_.restart(); }

  const ValLineRejectCounters& rejections() const { return rejections_; }
  std::uint64_t frames() const { return frames_; }
  /// Bytes discarded outside valid or rejected lines: before the first LF, and the rest of
  /// overlong lines.
  std::uint64_t skipped_bytes() const { return framer_.skipped_bytes(); }

 private:
  LineFramer<kValLineMaxBytes> framer_{LineEnd::lf, true};
  ValLineRejectCounters rejections_;
  std::uint64_t frames_ = 0;
};

/// A robotalk line: tag, six fields, CR LF. At most 2 + 6 * (1 + 14) + 2 bytes.
using RobotalkLine = FixedText<96>;

/// VAL's format: "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n" with `decimals` fraction digits
/// (VAL prints 1; a modified robotalk may print 4), rounding as append_fixed. Refuses
/// (nullopt) a non-finite or out-of-range value, and decimals outside 0 .. 6, so that every
/// line it writes is one RobotalkDecoder accepts.
std::optional<RobotalkLine> encode_robotalk(const ValSample& sample, int decimals = 1);

}  // namespace gazed::drivers
