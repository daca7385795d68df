#pragma once
// The control socket's JSON (docs/daemon.md "Control socket"): a request line to a typed
// command (engine/commands.hpp), the engine's typed replies and status to JSON. The engine
// knows no JSON; this adapter is the only place the socket's keys are written.

#include "gazed/engine/commands.hpp"
#include "gazed/engine/engine.hpp"
#include "gazed/engine/latency.hpp"
#include "gazed/engine/status.hpp"

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <variant>

namespace gazed::daemon {

/// `reload`: the shell re-reads the configuration file (as SIGHUP).
struct ReloadRequest {};
/// A request the socket's handler carries out: one of the engine's commands, or the shell's.
using Request = std::variant<engine::Command, ReloadRequest>;

/// A request object ({"cmd": NAME, ...}; `watch` is the server's own) read into a Request,
/// or the reason it is refused, naming what was wrong ("mode: expected predictive,
/// differencing or jacobian", "unknown command \"x\" (...)").
struct ParsedRequest {
  std::optional<Request> request;
  std::string error;  ///< when !request
};
ParsedRequest parse_request(const nlohmann::json& request);

/// What the shell answers itself: `reload` (it re-reads its file) and `status` (the engine's
/// status with the shell's own figures).
struct ShellAnswers {
  std::function<nlohmann::json()> reload;
  std::function<nlohmann::json()> status;
};
/// One request of the socket answered: refused with parse_request's reason, or carried out by
/// the shell or by the engine at t_s (the daemon's handler; the tests' socket rig uses it too).
nlohmann::json answer_request(const nlohmann::json& request, engine::Engine& engine, double t_s,
                              const ShellAnswers& shell);

/// {"ok": false, "error": why}
nlohmann::json refusal(const std::string& why);
/// A command's reply: {"ok", "message" | "error"}, the target's judgement (reachable,
/// dry_run, angles_deg, in_range, reason), the slews of jog and parallel ([{axis,
/// requested_deg, to_deg, clamped}]), zero's calibration_offsets_deg, or the status object with
/// "ok".
nlohmann::json to_json(const engine::Reply& reply);
/// The engine's status object: state, state_reason, mode, target_lab_mm, ..., counters,
/// latency_us, motor_wait_us (docs/daemon.md lists the keys).
nlohmann::json to_json(const engine::Status& status);
/// A latency figure: {"p50", "p99", "max", "count"} in µs, and the non-empty buckets as
/// [[upper edge µs, count], ...] under "histogram" when `with_histogram`.
nlohmann::json to_json(const engine::LatencyHistogram& h, bool with_histogram);
/// Issue 16: one axis's identified timing (ms, one sigma) and its lag behind the aim (ms, null
/// when `lag_behind_aim_s` is not finite): the status's and gazesim's `timing` per axis.
nlohmann::json to_json(const control::TimingEstimate& e, double lag_behind_aim_s);

}  // namespace gazed::daemon
