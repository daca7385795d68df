#pragma once
// record.path's file when the disk fills (issue 15): whole lines or nothing. A line that
// cannot be written (ENOSPC, EFBIG, EIO, ...) is cut off again (the file keeps only whole
// lines, so the capture still parses), counted, and the next line is tried as it comes: the
// recording resumes by itself once there is room. The owner says so once per episode
// (took() / resumed() tell it when).

#include <cstdint>
#include <string>
#include <string_view>

namespace gazed::daemon {

class CaptureFile {
 public:
  /// What could not be written since the file was opened.
  struct Losses {
    std::uint64_t lines = 0;     ///< lines (records, events, comments) not written
    std::uint64_t bytes = 0;     ///< their bytes
    std::uint64_t episodes = 0;  ///< times writing stopped working (and perhaps came back)
    bool failing = false;        ///< the last line could not be written
    std::string last_error;      ///< strerror of the last failure
  };
  /// What a put() changed, for the owner's single message per change.
  enum class Change { none, stopped, resumed };

  CaptureFile() = default;
  ~CaptureFile();
  CaptureFile(const CaptureFile&) = delete;
  CaptureFile& operator=(const CaptureFile&) = delete;

  /// Creates or truncates `path`; the error text (strerror) when it cannot be opened.
  std::string open(const std::string& path);
  bool is_open() const { return fd_ >= 0; }
  /// Writes `lines` (one or more whole lines) or none of them. While failing, `note` (whole
  /// lines saying what was lost) goes before them, in the same all-or-nothing write, and is not
  /// counted as lost if it does not fit: a resumption needs room for both (no flapping on the
  /// last few bytes of a disk).
  Change put(std::string_view lines, std::string_view note = {});
  const Losses& losses() const { return losses_; }

 private:
  int fd_ = -1;
  std::uint64_t good_ = 0;  ///< the file's length in whole lines
  Losses losses_;
};

}  // namespace gazed::daemon
