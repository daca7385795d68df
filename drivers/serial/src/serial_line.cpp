#include "gazed/serial/serial_line.hpp"

#include <utility>  // before Asio (Boost 1.74 with C++20)

#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

namespace gazed::serial {

namespace asio = boost::asio;

std::vector<std::string> validate(const SerialLineOptions& options) {
  std::vector<std::string> errors;
  if (options.name.empty()) errors.emplace_back("name: empty");
  if (options.path.empty()) errors.emplace_back("path: empty");
  for (auto& e : validate(options.settings)) errors.push_back(std::move(e));
  if (options.reopen_initial.count() <= 0) {
    errors.push_back("reopen_initial: " + std::to_string(options.reopen_initial.count()) +
                     " ms is not positive");
  }
  if (options.reopen_max < options.reopen_initial) {
    errors.push_back("reopen_max: " + std::to_string(options.reopen_max.count()) +
                     " ms is less than reopen_initial (" +
                     std::to_string(options.reopen_initial.count()) + " ms)");
  }
  if (options.read_buffer_bytes == 0) errors.emplace_back("read_buffer_bytes: zero");
  if (options.write_queue_bytes == 0) errors.emplace_back("write_queue_bytes: zero");
  return errors;
}

namespace {

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& p : parts) {
    if (!out.empty()) out += "; ";
    out += p;
  }
  return out;
}

std::error_code errno_code(int e) { return {e, std::system_category()}; }

std::error_code to_std(const boost::system::error_code& ec) {
  if (ec.category() == boost::system::system_category()) return errno_code(ec.value());
  return static_cast<std::error_code>(ec);
}

/// Closes a file descriptor on every early return of open_tty().
struct FdGuard {
  explicit FdGuard(int f) : fd(f) {}
  FdGuard(const FdGuard&) = delete;
  FdGuard& operator=(const FdGuard&) = delete;
  ~FdGuard() {
    if (fd >= 0) ::close(fd);
  }
  int release() { return std::exchange(fd, -1); }
  int fd = -1;
};

struct OpenResult {
  int fd = -1;
  std::error_code error;
  std::string what;  ///< the call that failed and why
};

OpenResult fail(std::string what, std::error_code error) {
  return {-1, error, std::move(what)};
}

/// The system call `call` has just failed: its errno, named.
OpenResult fail_errno(const char* call) {
  const int e = errno;
  return fail(std::string(call) + ": " + std::strerror(e), errno_code(e));
}

/// Opens and configures the tty at `options.path` (docs/serial.md "Opening").
OpenResult open_tty(const SerialLineOptions& options) {
  FdGuard guard{::open(options.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC)};
  if (guard.fd < 0) {
    return fail_errno("open");
  }
  if (::isatty(guard.fd) == 0) {
    return fail("not a terminal", errno_code(ENOTTY));
  }
  if (options.exclusive && ::ioctl(guard.fd, TIOCEXCL) != 0) {
    return fail_errno("ioctl(TIOCEXCL)");
  }
  termios tio{};
  if (::tcgetattr(guard.fd, &tio) != 0) {
    return fail_errno("tcgetattr");
  }
  if (!to_termios(options.settings, tio)) {
    return fail("settings refused: " + join(validate(options.settings)),
                std::make_error_code(std::errc::invalid_argument));
  }
  if (::tcsetattr(guard.fd, TCSANOW, &tio) != 0) {
    return fail_errno("tcsetattr");
  }
  // tcsetattr succeeds when any one change took: read the settings back.
  termios applied{};
  if (::tcgetattr(guard.fd, &applied) != 0) {
    return fail_errno("tcgetattr");
  }
  if (const auto diffs = compare_termios(options.settings, applied); !diffs.empty()) {
    return fail("device did not take the settings: " + join(diffs),
                std::make_error_code(std::errc::invalid_argument));
  }
  if (options.flush_input_on_open && ::tcflush(guard.fd, TCIFLUSH) != 0) {
    return fail_errno("tcflush");
  }
  return {guard.release(), {}, {}};
}

}  // namespace

struct SerialLine::Impl : std::enable_shared_from_this<SerialLine::Impl> {
  Impl(asio::io_context& io_context, SerialLineOptions opts, const Clock& clk)
      : options(std::move(opts)),
        clock(clk),
        hooks(options.name),
        descriptor(io_context),
        reopen_timer(io_context),
        read_buffer(options.read_buffer_bytes),
        next_delay(options.reopen_initial) {
    in_flight.reserve(options.write_queue_bytes);
    pending.reserve(options.write_queue_bytes);
  }

  SerialLineOptions options;
  const Clock& clock;
  StreamHooks hooks;
  asio::posix::stream_descriptor descriptor;
  asio::steady_timer reopen_timer;
  std::vector<char> read_buffer;  // fixed size: the bound of a read chunk
  std::string in_flight;          // the one write in flight
  std::string pending;            // accepted bytes waiting behind it
  bool started = false;
  bool stopped = false;
  bool open = false;
  bool writing = false;
  // Bumped at every close: a completion of an operation on an earlier descriptor is ignored.
  std::uint64_t generation = 0;
  std::chrono::milliseconds next_delay;
  unsigned failed_attempts = 0;

  std::string prefix() const { return options.name + ": " + options.path + ": "; }

  void update_queue_counters() {
    auto& c = hooks.counters;
    c.write_queue_bytes = in_flight.size() + pending.size();
    c.write_queue_peak_bytes = std::max(c.write_queue_peak_bytes, c.write_queue_bytes);
  }

  // The delay before the next open attempt; the one after it doubles, up to reopen_max
  // (docs/serial.md "Losing the device and getting it back").
  std::chrono::milliseconds take_delay() {
    const auto delay = next_delay;
    next_delay = std::min(next_delay * 2, options.reopen_max);
    return delay;
  }

  // Opens the device; on success starts reading, on failure schedules the next attempt.
  std::error_code try_open() {
    OpenResult r = open_tty(options);
    if (r.fd >= 0) {
      boost::system::error_code ec;
      descriptor.assign(r.fd, ec);
      if (ec) {
        ::close(r.fd);
        r = fail("assign to the I/O loop: " + ec.message(), to_std(ec));
      }
    }
    if (r.error) {
      ++hooks.counters.open_failures;
      ++failed_attempts;
      const auto delay = take_delay();
      StreamEvent ev;
      ev.kind = StreamEvent::Kind::open_failed;
      ev.error = r.error;
      ev.message = prefix() + r.what;
      ev.attempt = failed_attempts;
      ev.retry_in = delay;
      schedule_open(delay);
      hooks.event(ev);
      return r.error;
    }
    open = true;
    failed_attempts = 0;
    next_delay = options.reopen_initial;
    ++hooks.counters.opens;
    StreamEvent ev;
    ev.kind = StreamEvent::Kind::opened;
    ev.message = prefix() + "opened, " + describe(options.settings);
    const auto gen = generation;
    hooks.event(ev);
    if (!stopped && gen == generation) start_read();
    return {};
  }

  void schedule_open(std::chrono::milliseconds delay) {
    reopen_timer.expires_after(delay);
    reopen_timer.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
      if (self->stopped || ec || self->open) return;
      self->try_open();
    });
  }

  void start_read() {
    descriptor.async_read_some(
        asio::buffer(read_buffer),
        [self = shared_from_this(), gen = generation](const boost::system::error_code& ec,
                                                      std::size_t n) {
          self->on_read(gen, ec, n);
        });
  }

  void on_read(std::uint64_t gen, const boost::system::error_code& ec, std::size_t n) {
    if (stopped || gen != generation) return;
    if (ec == asio::error::eof) {
      lose_device(CloseReason::end_of_file, {}, "read: end of file (device hung up)");
      return;
    }
    if (ec) {
      lose_device(CloseReason::read_error, to_std(ec), "read: " + ec.message());
      return;
    }
    hooks.received(clock.now(), std::string_view(read_buffer.data(), n));
    if (!stopped && gen == generation) start_read();  // the handler may have stopped the line
  }

  WriteResult write(std::string_view bytes) {
    auto& c = hooks.counters;
    if (stopped || !open) {
      ++c.writes_refused_closed;
      return WriteResult::refused_closed;
    }
    if (bytes.size() > options.write_queue_bytes - in_flight.size() - pending.size()) {
      ++c.writes_refused_full;
      return WriteResult::refused_full;
    }
    ++c.writes_queued;
    if (bytes.empty()) return WriteResult::queued;
    pending.append(bytes);  // within the reserved capacity: no allocation
    update_queue_counters();
    if (!writing) start_write();
    return WriteResult::queued;
  }

  void start_write() {
    std::swap(in_flight, pending);
    pending.clear();
    writing = true;
    asio::async_write(descriptor, asio::buffer(in_flight),
                      [self = shared_from_this(), gen = generation](
                          const boost::system::error_code& ec, std::size_t n) {
                        self->on_write(gen, ec, n);
                      });
  }

  void on_write(std::uint64_t gen, const boost::system::error_code& ec, std::size_t n) {
    if (stopped || gen != generation) return;
    writing = false;
    if (n > 0) hooks.sent(clock.now(), std::string_view(in_flight.data(), n));
    if (ec) {
      in_flight.erase(0, n);
      lose_device(CloseReason::write_error, to_std(ec), "write: " + ec.message());
      return;
    }
    in_flight.clear();
    update_queue_counters();
    if (!stopped && gen == generation && open && !pending.empty()) start_write();
  }

  // Closes the descriptor and forgets what was queued; nothing of it is written later.
  void close_device() {
    ++generation;
    boost::system::error_code ignored;
    descriptor.close(ignored);
    open = false;
    writing = false;
    hooks.counters.bytes_discarded += in_flight.size() + pending.size();
    in_flight.clear();
    pending.clear();
    update_queue_counters();
  }

  void lose_device(CloseReason reason, std::error_code error, const std::string& what) {
    close_device();
    ++hooks.counters.device_losses;
    failed_attempts = 0;
    next_delay = options.reopen_initial;
    const auto delay = take_delay();
    schedule_open(delay);
    StreamEvent ev;
    ev.kind = StreamEvent::Kind::closed;
    ev.reason = reason;
    ev.error = error;
    ev.message = prefix() + what;
    ev.retry_in = delay;
    hooks.event(ev);
  }

  void shut_down(bool announce) {
    if (stopped) return;
    stopped = true;
    const bool was_open = open;
    reopen_timer.cancel();
    close_device();
    if (announce && was_open) {
      StreamEvent ev;
      ev.kind = StreamEvent::Kind::closed;
      ev.reason = CloseReason::stopped;
      ev.message = prefix() + "closed (stopped)";
      hooks.event(ev);
    }
  }
};

SerialLine::SerialLine(asio::io_context& io, SerialLineOptions options, const Clock& clock) {
  if (const auto errors = validate(options); !errors.empty()) {
    throw std::invalid_argument("serial line " + options.name + ": " + join(errors));
  }
  impl_ = std::make_shared<Impl>(io, std::move(options), clock);
}

SerialLine::~SerialLine() { impl_->shut_down(false); }

const std::string& SerialLine::name() const { return impl_->options.name; }
void SerialLine::set_handlers(StreamHandlers handlers) {
  impl_->hooks.set_handlers(std::move(handlers));
}
void SerialLine::set_recorder(std::shared_ptr<ChunkRecorder> recorder) {
  impl_->hooks.set_recorder(std::move(recorder));
}

std::error_code SerialLine::start() {
  if (impl_->stopped) return std::make_error_code(std::errc::operation_canceled);
  if (impl_->started) return {};
  impl_->started = true;
  return impl_->try_open();
}

void SerialLine::stop() { impl_->shut_down(true); }
WriteResult SerialLine::write(std::string_view bytes) { return impl_->write(bytes); }
bool SerialLine::is_open() const { return impl_->open; }
StreamCounters SerialLine::counters() const { return impl_->hooks.counters; }
const SerialLineOptions& SerialLine::options() const { return impl_->options; }

}  // namespace gazed::serial
