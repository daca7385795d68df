#pragma once
// The monotonic clock a line stamps its chunks with, injected so that a replay (or a test) can
// run on a virtual clock. Floors 1-2 read no clock of their own: the line takes the clock it is
// given, the daemon passes a SteadyClock, a replay passes its virtual clock.

#include <atomic>
#include <chrono>

namespace gazed::serial {

class Clock {
 public:
  using duration = std::chrono::nanoseconds;
  /// Time points of the monotonic steady_clock family: a virtual clock picks its own epoch.
  using time_point = std::chrono::time_point<std::chrono::steady_clock, duration>;

  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;

  /// Now, monotonic (never goes back). Called from the I/O loop's thread.
  virtual time_point now() const noexcept = 0;
};

/// The process's monotonic clock (std::chrono::steady_clock): what the daemon uses.
class SteadyClock final : public Clock {
 public:
  time_point now() const noexcept override {
    return std::chrono::time_point_cast<duration>(std::chrono::steady_clock::now());
  }
};

/// A clock that moves only when told to: for replays on a virtual clock and for tests.
/// set() and advance() may be called from any thread; a caller keeps it monotonic.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(time_point start = time_point{}) : ns_(start.time_since_epoch().count()) {}

  time_point now() const noexcept override {
    return time_point(duration(ns_.load(std::memory_order_acquire)));
  }
  void set(time_point t) noexcept {
    ns_.store(t.time_since_epoch().count(), std::memory_order_release);
  }
  void advance(duration d) noexcept { ns_.fetch_add(d.count(), std::memory_order_acq_rel); }

 private:
  std::atomic<duration::rep> ns_;
};

}  // namespace gazed::serial
