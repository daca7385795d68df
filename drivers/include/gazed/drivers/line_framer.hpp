#pragma once
// Cuts a byte stream into lines, with a bounded buffer: the framing under every codec of
// shared/PROTOCOLS.md. Fed one byte at a time, so a decoder built on it gives the same lines
// whatever the chunk boundaries of the reads.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace gazed::drivers {

enum class LineEnd : std::uint8_t {
  /// LF ends a line; a CR right before it belongs to the terminator ("\r\n" or bare "\n"):
  /// what VAL and the motor controller send.
  lf,
  /// CR or LF ends a line ("\r" as the host sends; a CR LF pair gives one empty line more,
  /// which decoders skip): what the controller and VAL read.
  cr_or_lf,
};

/// Result of pushing one byte.
enum class FrameEvent : std::uint8_t {
  none,      ///< byte stored, or discarded
  line,      ///< a line is complete: line() holds it, without its terminator
  too_long,  ///< more than MaxContent bytes before a terminator: dropped, and every byte up
             ///< to the next terminator is discarded (PROTOCOLS.md "robotalk")
};

template <std::size_t MaxContent>
class LineFramer {
 public:
  /// skip_first_line: discard the bytes before the first terminator (the host may have joined
  /// the stream in the middle of a line: PROTOCOLS.md "robotalk").
  explicit LineFramer(LineEnd end, bool skip_first_line)
      : end_(end), skip_first_line_(skip_first_line), skipping_(skip_first_line) {}

  FrameEvent push(char c) {
    const bool terminator = c == '\n' || (end_ == LineEnd::cr_or_lf && c == '\r');
    if (skipping_) {
      ++skipped_bytes_;
      if (terminator) skipping_ = false;
      return FrameEvent::none;
    }
    if (terminator) {
      std::size_t n = size_;
      if (end_ == LineEnd::lf && n > 0 && buf_[n - 1] == '\r') --n;
      line_bytes_ = size_ + 1;
      size_ = 0;
      line_size_ = n;
      if (n > MaxContent) {
        skipped_bytes_ += n;
        return FrameEvent::too_long;
      }
      return FrameEvent::line;
    }
    if (size_ == buf_.size()) {
      // Already MaxContent bytes and a possible CR: this byte makes the line too long.
      skipped_bytes_ += size_ + 1;
      size_ = 0;
      skipping_ = true;
      return FrameEvent::too_long;
    }
    buf_[size_++] = c;
    return FrameEvent::none;
  }

  /// The line completed by the last push() that returned FrameEvent::line; valid until the
  /// next push().
  std::string_view line() const { return {buf_.data(), line_size_}; }
  /// The bytes that line took on the wire, its terminator included ("C 1.0 ...\r\n": the
  /// content, CR and LF): what a receiver dates the frame by.
  std::size_t line_bytes() const { return line_bytes_; }

  /// True when no byte of the next line has been seen yet (and nothing is being discarded):
  /// the next byte pushed starts a line.
  bool at_line_start() const { return size_ == 0 && !skipping_; }

  /// Bytes discarded so far: before the first terminator, and the bytes of overlong lines.
  std::uint64_t skipped_bytes() const { return skipped_bytes_; }

  /// Forgets any partial line; discards up to the next terminator again if configured so
  /// (after the line was reopened, for instance).
  void restart() {
    size_ = 0;
    line_size_ = 0;
    line_bytes_ = 0;
    skipping_ = skip_first_line_;
  }

 private:
  LineEnd end_;
  bool skip_first_line_;
  bool skipping_;
  std::array<char, MaxContent + 1> buf_{};  // + 1: the CR of a CR LF terminator
  std::size_t size_ = 0;
  std::size_t line_size_ = 0;
  std::size_t line_bytes_ = 0;
  std::uint64_t skipped_bytes_ = 0;
};

}  // namespace gazed::drivers
