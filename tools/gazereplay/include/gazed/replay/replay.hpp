#pragma once
// gazereplay (docs/replay.md): a capture's rx records played into the daemon, on a virtual
// clock through engine::Engine or in real time through ptys into the gazed binary, and what
// the daemon sent compared with the capture's tx records (what the live daemon sent when the
// capture was made).
//
//   load_input()      gazecap 1 or `socat -v -x` transcript(s) -> records + line events
//   replay_virtual()  Engine on a virtual clock: deterministic, as fast as possible
//   replay_realtime() ptys + the gazed binary, in real time (realtime.cpp)
//   compare()         motor commands per axis: velocities within a tolerance, times within one

#include "gazed/config/config.hpp"
#include "gazed/drivers/capture.hpp"
#include "gazed/sim/device_world.hpp"
#include "gazed/sim/run_record.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::replay {

/// One thing to feed the daemon, in order: a record received from a device, or an event (a
/// line opened or lost, the daemon told to stop, or its timer fired: drivers::CaptureEvent, the
/// "# event" lines gazed writes; port 0 is VAL, 1 the shared motor line).
struct Step {
  double t_s = 0;
  const drivers::CaptureRecord* record = nullptr;  ///< rx record, or null for an event
  const drivers::CaptureEvent* event = nullptr;
};

struct Input {
  std::string source;  ///< the file(s) read, for messages
  /// Header, every record (rx and tx) and the events: the capture's "# event" lines, or
  /// inferred, plus a shutdown event when load_input() was asked for one.
  drivers::Capture capture;
  bool events_inferred = false;  ///< no "# event" line: events guessed (docs/replay.md)
  bool has_ticks = false;        ///< "# event <t> tick" lines: the live shell's timer ticks
  double end_s = 0;              ///< the last record's time
  std::string header_config;     ///< the "# config:" header, resolved against the capture's folder
  std::string header_value(const std::string& key) const;
  /// rx records and events, in file order (times made non-decreasing).
  std::vector<Step> steps() const;
};

struct SocatInput {
  std::string path;
  drivers::CapturePort port = drivers::CapturePort::val;
  char rx_marker = '>';
};

/// A load error: exit status 2, with "file:line: message".
struct LoadError {
  std::string message;
};

/// The "# start_us:" header gazed writes (the engine's clock at t = 0): whole microseconds in
/// 0 .. 10^15 (31 years of monotonic time), or nullopt when the value is not one.
std::optional<std::int64_t> start_us_of(std::string_view value);

/// Reads a gazecap 1 capture, or a `socat -v -x` transcript (detected by its first line:
/// "> YYYY/MM/DD ..." or "< ..."), plus optional further transcripts of the other line, merged
/// on the transcripts' absolute times. `shutdown_at_s` (>= 0) adds a shutdown event, for inputs
/// without "# event" lines.
std::optional<LoadError> load_input(const SocatInput& first, const std::vector<SocatInput>& more,
                                    double shutdown_at_s, Input& out);

/// What the daemon wrote, with the time the write was handed to the line.
struct TimedChunk {
  double t_s = 0;
  drivers::CapturePort port = drivers::CapturePort::motor;
  std::string bytes;
};

struct Progress {
  /// Called with the capture time reached; the caller throttles what it prints.
  std::function<void(double t_s, double end_s)> report;
};

/// The Engine on a virtual clock: each rx record at its stamp, each event at its time, until
/// the capture's end. on_tick() where the capture has the live shell's ticks; without them
/// (older captures, transcripts) at every deadline, with `align_ticks` when the live tick
/// evidently ran (the first tx record after the deadline, before the next input; virtual.cpp),
/// else 1 µs after the deadline as App::schedule() asks. Deterministic either way. Throws
/// std::runtime_error for a configuration the capture cannot be replayed with (one motor line per
/// axis). `record`: the run's record (sim/loop/run_record.hpp; the host's view, no truth).
std::vector<TimedChunk> replay_virtual(const Input& input, const config::Config& config,
                                       const std::array<double, 3>& calibration_offsets_deg,
                                       const Progress& progress = {}, bool align_ticks = true,
                                       const sim::RecordSink& record = {});

/// Whether the input has nothing of a motor line (a socat transcript of VAL, a gazecap of VAL
/// alone): replay_closed_loop() is its replay.
bool val_only(const Input& input);

struct ClosedLoopReplay {
  std::vector<TimedChunk> sent;  ///< what the engine wrote to the simulated motor line
  sim::WorldStats truth;         ///< the gaze error against the capture's own arm motion
  std::size_t poses = 0;         ///< VAL poses the arm's motion was made of
  double truth_from_s = 0;       ///< the truth counted from when gazed was first on target
};

/// A VAL-only input closing the loop (docs/replay.md "A VAL capture alone"): the capture's VAL
/// bytes at their times into the Engine, the simulated motor controller and head on the
/// virtual clock (sim/loop's ClosedLoop with a DeviceWorld playing the capture's VAL), the
/// ground truth against the arm's motion the capture's poses describe. robotalk only (throws
/// std::runtime_error otherwise, or when the capture has no VAL location).
ClosedLoopReplay replay_closed_loop(const Input& input, const config::Config& config,
                                    const Progress& progress = {},
                                    const sim::RecordSink& record = {});

struct RealtimeOptions {
  std::string gazed;        ///< the binary
  std::string config_path;  ///< the configuration file (copied with socket/record/calibration paths
                            ///< replaced)
  bool verbose = false;     ///< gazed's log on stderr (else kept and shown only on failure)
  double startup_timeout_s = 15;
};

/// Ptys and the real gazed; throws std::runtime_error when gazed cannot be started or never
/// opens its lines. Records written at their stamps, aligned on gazed's first motor write.
std::vector<TimedChunk> replay_realtime(const Input& input, const RealtimeOptions& options,
                                        const Progress& progress = {});

// --- Comparison ---------------------------------------------------------------------------

struct Tolerances {
  double velocity_dps = 0.01;  ///< |expected - got| of a commanded velocity
  double angle_deg = 0.01;     ///< slew targets (A)
  double time_ms = 20;         ///< a command may come this much earlier or later
};

/// One command line the daemon sent. code: V A P S Q for the motor line (E for a line the
/// motor codec refuses), L J for VAL requests (? for any other).
struct Command {
  double t_s = 0;
  drivers::CapturePort port = drivers::CapturePort::motor;
  char code = '?';
  int axis = -1;     ///< 0 tilt, 1 left, 2 right; -1 none
  double value = 0;  ///< V: deg/s, A: deg
  std::string text;  ///< the line without its CR
};

/// Splits chunks into command lines at CR/LF; each stamped with the chunk holding its end.
std::vector<Command> commands_of(const std::vector<TimedChunk>& chunks);
/// The capture's tx records as chunks.
std::vector<TimedChunk> tx_of(const drivers::Capture& capture);

struct Difference {
  double t_s = 0;
  std::string what;      ///< "T", "L", "R" (velocities) or the command ("S", "AL", "PT", "L")
  std::string expected;  ///< what the capture has
  std::string got;       ///< what the replay sent
  std::string note;
};

struct Comparison {
  std::vector<Difference> differences;  ///< in time order
  std::size_t expected_commands = 0, got_commands = 0;
  std::size_t expected_velocity = 0, got_velocity = 0;  ///< V commands
  double max_velocity_diff_dps =
      0;  ///< largest difference at a velocity change, after the time allowance
  double max_time_diff_ms =
      0;  ///< largest |Δt| of the paired discrete commands (S, A, P, Q, VAL requests)
  bool match() const { return differences.empty(); }
};

/// Compares up to `until_s` (later commands are ignored on both sides). Velocities: each axis's
/// commanded velocity is a step function of time (V sets one axis, S sets all three to 0, A
/// makes the axis slew); at every change on either side the other side must show a velocity
/// within `velocity_dps` somewhere within ±time_ms. Other commands (S, A, P, Q, VAL requests)
/// are paired in order per kind and axis, each within ±time_ms; A targets within angle_deg.
Comparison compare(const std::vector<Command>& expected, const std::vector<Command>& got,
                   const Tolerances& tol, double until_s);

}  // namespace gazed::replay
