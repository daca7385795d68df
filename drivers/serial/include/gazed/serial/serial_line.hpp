#pragma once
// A serial line on Boost.Asio: a tty (or a pty slave) opened by path, configured from
// SerialSettings, read without blocking the loop, reopened with exponential backoff when the
// device vanishes. docs/serial.md describes the policy; the tests in tests/serial drive it
// through ptys.

#include "gazed/serial/byte_stream.hpp"
#include "gazed/serial/clock.hpp"
#include "gazed/serial/serial_settings.hpp"

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace boost::asio {
class io_context;
}

namespace gazed::serial {

struct SerialLineOptions {
  std::string name = "line";  ///< port name in events and captures: "val", "motor"
  std::string path;           ///< device path, resolved anew at every (re)open (symlinks welcome)
  SerialSettings settings;
  /// Delay before the first reopen after a loss; doubled after each failed attempt up to
  /// reopen_max. Back to reopen_initial once the device is open again.
  std::chrono::milliseconds reopen_initial{100};
  std::chrono::milliseconds reopen_max{5000};
  std::size_t read_buffer_bytes = 4096;  ///< the largest chunk one read delivers
  /// Bytes accepted and not yet written (the write in flight included) never exceed this; a
  /// write that would exceed it is refused whole.
  std::size_t write_queue_bytes = 4096;
  bool exclusive = true;            ///< TIOCEXCL: no other process may open the tty
  bool flush_input_on_open = true;  ///< drop bytes the tty buffered before we opened it
};

/// Every problem with the options (empty path, bad settings, zero bounds, initial > max).
std::vector<std::string> validate(const SerialLineOptions& options);

class SerialLine final : public ByteStream {
 public:
  /// Throws std::invalid_argument listing what validate() found. `clock` stamps the chunks and
  /// must outlive the line; so must `io`. Destroy the line before the io_context.
  SerialLine(boost::asio::io_context& io, SerialLineOptions options, const Clock& clock);
  /// Stops the line (without the `closed` event).
  ~SerialLine() override;

  const std::string& name() const override;
  void set_handlers(StreamHandlers handlers) override;
  void set_recorder(std::shared_ptr<ChunkRecorder> recorder) override;
  std::error_code start() override;
  void stop() override;
  WriteResult write(std::string_view bytes) override;
  bool is_open() const override;
  StreamCounters counters() const override;

  const SerialLineOptions& options() const;

 private:
  struct Impl;
  // Shared with the pending completion handlers, which keep it alive after the line is gone
  // and do nothing once it has stopped.
  std::shared_ptr<Impl> impl_;
};

}  // namespace gazed::serial
