#pragma once
// The byte stream every line of the daemon is read and written through: a serial port, a pty
// and a capture replayed on a virtual clock are interchangeable behind this interface
// (ARCHITECTURE.md: "a session that moves bytes over an abstract stream").
//
// A stream delivers chunks of bytes as they are read, each stamped by the injected Clock at the
// completion of the read; it writes with one write in flight and a bounded queue behind it; and
// it reports what happens to the device (opened, closed with a reason, an open that failed)
// through events and counters. It never logs: the daemon logs the events.
//
// Bytes are carried in std::string_view: any byte value, NUL included; a chunk need not be a
// whole frame (PROTOCOLS.md "Captures").

#include "gazed/common/enum_names.hpp"
#include "gazed/serial/clock.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>

namespace gazed::serial {

/// rx: bytes the daemon received from the device; tx: bytes it sent (PROTOCOLS.md "Captures").
enum class Direction : std::uint8_t { rx, tx };
constexpr auto enum_names(Direction) { return common::make_enum_names<Direction>({"rx", "tx"}); }
inline std::string_view to_string(Direction dir) {
  return common::enum_name(dir, "(invalid direction)");
}

/// The recorder hook: one call for every chunk read and every chunk written, in time order.
/// A capture writer implements it (t relative to its own start, PROTOCOLS.md "Captures").
class ChunkRecorder {
 public:
  ChunkRecorder() = default;
  ChunkRecorder(const ChunkRecorder&) = delete;
  ChunkRecorder& operator=(const ChunkRecorder&) = delete;
  virtual ~ChunkRecorder() = default;

  /// `t`: the stream's clock at the completion of the read or write; `port`: the stream's name
  /// ("val", "motor"); `bytes`: the chunk exactly as read or as written to the device.
  virtual void on_chunk(Clock::time_point t, std::string_view port, Direction dir,
                        std::string_view bytes) = 0;
};

/// Why a stream closed.
enum class CloseReason : std::uint8_t {
  stopped,      ///< stop() was called
  end_of_file,  ///< read returned 0: a hung-up tty (an unplugged USB adapter, a closed pty master)
  read_error,   ///< read failed: EIO, ENXIO, ENODEV, ...
  write_error,  ///< write failed
  end_of_data,  ///< a replayed capture ran out
};
/// The reason as logged and written in a capture's "# event ... down" line.
constexpr auto enum_names(CloseReason) {
  return common::make_enum_names<CloseReason>(
      {"stopped", "end of file", "read error", "write error", "end of data"});
}
inline std::string_view to_string(CloseReason reason) {
  return common::enum_name(reason, "(invalid close reason)");
}

struct StreamEvent {
  enum class Kind : std::uint8_t {
    opened,       ///< the device is open and configured; reads have started
    closed,       ///< the device was closed (`reason`, `error`); reopened after `retry_in`
    open_failed,  ///< an attempt to open failed (`error`, `attempt`); retried after `retry_in`
  };
  Kind kind = Kind::opened;
  CloseReason reason = CloseReason::stopped;  ///< closed only
  std::error_code error;                      ///< closed (not for stopped or EOF), open_failed
  std::string message;   ///< one line for a log, naming the port, the path and the failed call
  unsigned attempt = 0;  ///< open_failed: consecutive failed attempts, 1 for the first
  std::chrono::milliseconds retry_in{0};  ///< closed (not stopped) and open_failed
};
constexpr auto enum_names(StreamEvent::Kind) {
  return common::make_enum_names<StreamEvent::Kind>({"opened", "closed", "open failed"});
}
inline std::string_view to_string(StreamEvent::Kind kind) {
  return common::enum_name(kind, "(invalid event kind)");
}

/// What write() did with the bytes.
enum class WriteResult : std::uint8_t {
  queued,          ///< accepted: written now or after the writes ahead of it
  refused_closed,  ///< the device is closed (or the stream stopped): nothing was queued
  refused_full,    ///< the bytes do not fit in the write queue's bound: nothing was queued
};
constexpr auto enum_names(WriteResult) {
  return common::make_enum_names<WriteResult>({"queued", "refused: closed", "refused: queue full"});
}
inline std::string_view to_string(WriteResult result) {
  return common::enum_name(result, "(invalid write result)");
}

/// Running totals since the stream was made; the daemon exposes them on its control socket.
struct StreamCounters {
  std::uint64_t chunks_read = 0;
  std::uint64_t bytes_read = 0;
  std::uint64_t chunks_written = 0;  ///< completed writes to the device
  std::uint64_t bytes_written = 0;
  std::uint64_t writes_queued = 0;  ///< write() calls accepted
  std::uint64_t writes_refused_closed = 0;
  std::uint64_t writes_refused_full = 0;
  std::uint64_t bytes_discarded = 0;  ///< accepted bytes dropped unwritten when the device closed
  std::uint64_t opens = 0;            ///< successful opens, the first included
  std::uint64_t open_failures = 0;
  std::uint64_t device_losses = 0;    ///< closes other than stop(): EOF, read or write errors
  std::size_t write_queue_bytes = 0;  ///< now: accepted and not yet written (in flight included)
  std::size_t write_queue_peak_bytes = 0;
  std::size_t largest_read_chunk = 0;
};

using ReadHandler = std::function<void(Clock::time_point t, std::string_view bytes)>;
using EventHandler = std::function<void(const StreamEvent& event)>;

struct StreamHandlers {
  ReadHandler on_read;    ///< each chunk read, stamped at the read's completion
  EventHandler on_event;  ///< opened, closed, open_failed
};

/// The interface. Single-threaded: every call, and every callback, on the I/O loop's thread.
/// After stop() returns no callback runs any more.
class ByteStream {
 public:
  ByteStream() = default;
  ByteStream(const ByteStream&) = delete;
  ByteStream& operator=(const ByteStream&) = delete;
  virtual ~ByteStream() = default;

  /// The port name of events and captures ("val", "motor").
  virtual const std::string& name() const = 0;
  /// Set before start().
  virtual void set_handlers(StreamHandlers handlers) = 0;
  /// Every chunk read and written also goes to `recorder` (null: none). May change at any time.
  virtual void set_recorder(std::shared_ptr<ChunkRecorder> recorder) = 0;
  /// Opens the device and starts reading. Returns the first open's error (empty on success);
  /// on failure the stream keeps trying in the background. A stopped stream stays stopped
  /// (returns operation_canceled).
  virtual std::error_code start() = 0;
  /// Closes the device for good and cancels everything pending. Emits `closed` (stopped) if the
  /// device was open; no callback after it returns.
  virtual void stop() = 0;
  /// Queues bytes for the device, never blocks. Refused (and counted) while the device is closed
  /// or when the bytes would overflow the queue's bound; an empty write is queued and does nothing.
  virtual WriteResult write(std::string_view bytes) = 0;
  virtual bool is_open() const = 0;
  virtual StreamCounters counters() const = 0;
};

/// What every implementation does with a chunk or an event: counters, the recorder, then the
/// handlers. An implementation owns one and calls it from its completion handlers.
class StreamHooks {
 public:
  explicit StreamHooks(std::string name) : name_(std::move(name)) {}

  const std::string& name() const { return name_; }
  void set_handlers(StreamHandlers handlers) { handlers_ = std::move(handlers); }
  void set_recorder(std::shared_ptr<ChunkRecorder> recorder) { recorder_ = std::move(recorder); }

  /// A chunk read from the device at `t`: counted, recorded, handed to on_read.
  void received(Clock::time_point t, std::string_view bytes);
  /// A chunk written to the device at `t`: counted and recorded.
  void sent(Clock::time_point t, std::string_view bytes);
  void event(const StreamEvent& event) const;

  StreamCounters counters;

 private:
  std::string name_;
  StreamHandlers handlers_;
  std::shared_ptr<ChunkRecorder> recorder_;
};

}  // namespace gazed::serial
