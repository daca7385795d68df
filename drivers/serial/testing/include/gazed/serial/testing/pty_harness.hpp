#pragma once
// Test support for lines over ptys: a scratch folder for the device symlinks, blocking master-side
// I/O with timeouts (the device's side, driven from the test's thread), an I/O loop on its own
// thread, and a probe that records what a stream delivered so a test can wait for conditions.
//
// Tests wait for conditions with generous timeouts and never sleep-and-assert on timings: the
// machine running them is shared and slow under the sanitizers.

#include "gazed/serial/byte_stream.hpp"

#include <utility>  // before Asio (Boost 1.74 with C++20)

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include <termios.h>

namespace gazed::serial::testing {

using namespace std::chrono_literals;

/// The timeout a test waits for a condition that normally holds within milliseconds.
inline constexpr std::chrono::milliseconds kPatience = 5000ms;

/// A fresh folder under $TMPDIR (or /tmp), removed with everything in it at destruction.
class TempDir {
 public:
  TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(std::string_view name) const { return path_ + "/" + std::string(name); }

 private:
  std::string path_;
};

/// Writes all of `bytes` to `fd` (a non-blocking pty master), waiting for room up to `timeout`.
/// False if it could not write everything in time or the write failed.
bool write_all(int fd, std::string_view bytes, std::chrono::milliseconds timeout = kPatience);

/// Reads from `fd` until `n` bytes have come or `timeout` has passed; returns what came.
std::string read_exactly(int fd, std::size_t n, std::chrono::milliseconds timeout = kPatience);

/// Reads whatever comes on `fd` during `window`.
std::string read_for(int fd, std::chrono::milliseconds window);

/// Polls `pred` from the test's thread (every millisecond or so) until it holds; false if
/// `timeout` passed first. For conditions no callback signals, e.g. a counter read via call().
bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout = kPatience);

/// termios of the tty at `path`, read by opening it (O_NOCTTY | O_NONBLOCK) and tcgetattr().
/// False with `error` set if it cannot be opened or read.
bool read_termios(const std::string& path, termios& tio, std::error_code& error);

/// An io_context run by a thread of its own until destruction. Streams under test live on it;
/// the test thread talks to them through call().
class LoopThread {
 public:
  LoopThread();
  LoopThread(const LoopThread&) = delete;
  LoopThread& operator=(const LoopThread&) = delete;
  /// Stops the loop and joins the thread. Destroy the streams (through call()) first.
  ~LoopThread();

  boost::asio::io_context& io() { return io_; }

  /// Runs `f` on the loop's thread and returns its result (exceptions are passed on).
  template <class F>
  auto call(F&& f) -> decltype(f()) {
    using R = decltype(f());
    std::packaged_task<R()> task(std::forward<F>(f));
    auto result = task.get_future();
    boost::asio::post(io_, [&task] { task(); });
    return result.get();
  }

 private:
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  std::thread thread_;
};

/// What a stream delivered, recorded from the loop's thread and read from the test's thread.
class StreamProbe {
 public:
  struct Chunk {
    Clock::time_point t;
    std::size_t size = 0;
  };
  struct State {
    std::string bytes;  ///< everything read, in order
    std::vector<Chunk> chunks;
    std::vector<StreamEvent> events;
    std::size_t count(StreamEvent::Kind kind) const;
  };

  /// Handlers that record into this probe; the probe must outlive the stream's callbacks.
  /// `also_on_read` runs after recording, on the loop's thread (e.g. to echo or to stop).
  StreamHandlers handlers(ReadHandler also_on_read = {});

  /// Waits until `pred(state)` holds; false if `timeout` passed first.
  bool wait(const std::function<bool(const State&)>& pred,
            std::chrono::milliseconds timeout = kPatience) const;
  bool wait_for_bytes(std::size_t n, std::chrono::milliseconds timeout = kPatience) const;
  bool wait_for_events(StreamEvent::Kind kind, std::size_t count,
                       std::chrono::milliseconds timeout = kPatience) const;
  State snapshot() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  State state_;
};

}  // namespace gazed::serial::testing
