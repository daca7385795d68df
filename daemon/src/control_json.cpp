#include "gazed/daemon/control_json.hpp"

#include <array>
#include <cmath>

namespace gazed::daemon {

namespace {

using nlohmann::json;

/// Three finite numbers, or nullopt.
std::optional<kin::Vec3> number_triple(const json& v) {
  if (!v.is_array() || v.size() != 3) return std::nullopt;
  kin::Vec3 out;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!v[i].is_number()) return std::nullopt;
    out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
    if (!std::isfinite(out[static_cast<Eigen::Index>(i)])) return std::nullopt;
  }
  return out;
}

/// A string member, "" when absent or not a string.
std::string string_member(const json& req, const char* key) {
  const auto it = req.find(key);
  return it != req.end() && it->is_string() ? it->get<std::string>() : std::string();
}

/// `n` numbers, null read as NaN (the engine counts it non_finite); nullopt otherwise.
template <int N>
std::optional<Eigen::Matrix<double, N, 1>> numbers_or_null(const json& v) {
  if (!v.is_array() || v.size() != N) return std::nullopt;
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    const json& x = v[static_cast<std::size_t>(i)];
    if (!x.is_number() && !x.is_null()) return std::nullopt;
    out[i] = x.is_null() ? std::nan("") : x.get<double>();
  }
  return out;
}

/// `observe` (docs/daemon.md "Target stream"): t_us and lab_mm, or pixel_left and pixel_right.
std::optional<engine::Observe> parse_observe(const json& req) {
  engine::Observe o;
  const auto t = req.find("t_us");
  if (t == req.end() || !(t->is_number() || t->is_null())) return std::nullopt;
  o.t_us = t->is_null() ? std::nan("") : t->get<double>();
  const bool lab = req.contains("lab_mm"), px = req.contains("pixel_left");
  if (lab == px || px != req.contains("pixel_right")) return std::nullopt;
  if (lab) {
    o.lab_mm = numbers_or_null<3>(req["lab_mm"]);
    if (!o.lab_mm) return std::nullopt;
    return o;
  }
  const auto l = numbers_or_null<2>(req["pixel_left"]), r = numbers_or_null<2>(req["pixel_right"]);
  if (!l || !r) return std::nullopt;
  o.pixels = std::array<kin::Vec2, 2>{*l, *r};
  return o;
}

json tracker_json(const engine::TrackerStatus& t) {
  json counts;
  for (std::size_t i = 0; i < t.counts.size(); ++i)
    counts[control::to_string(static_cast<control::ObservationVerdict>(i))] = t.counts[i];
  return {{"tracking", t.tracking},
          {"target_stale", t.target_stale},
          {"since_last_ms", t.since_last_ms},
          {"observations", counts},
          {"last_gap_mm", t.last_gap_mm ? json(*t.last_gap_mm) : json(nullptr)}};
}

ParsedRequest refused(std::string why) { return ParsedRequest{std::nullopt, std::move(why)}; }
ParsedRequest accepted(Request r) { return ParsedRequest{std::move(r), {}}; }

json axes_json(const std::array<double, 3>& v) {
  return {{"tilt", v[0]}, {"pan_left", v[1]}, {"pan_right", v[2]}};
}

json vec_json(const kin::Vec3& v) { return {v.x(), v.y(), v.z()}; }

json val_json(const engine::ValStatus& v) {
  json val{{"frames", v.frames},
           {"ignored_non_finite", v.ignored_non_finite},
           {"implausible_motion", v.implausible_motion},
           {"implausible_acceleration", v.implausible_acceleration},
           {"inconsistent", v.inconsistent},
           {"confirmed_late", v.confirmed_late}};
  json rejects;
  for (std::size_t i = 0; i < drivers::kValLineRejectCount; ++i)
    rejects[std::string(drivers::kValLineRejectNames[i])] =
        v.line.rejects[static_cast<drivers::ValLineReject>(i)];
  val["rejects"] = rejects;
  if (v.line.skipped_bytes) val["skipped_bytes"] = *v.line.skipped_bytes;
  if (v.line.probocom)
    for (std::size_t i = 0; i < drivers::kProbocomEventCount; ++i)
      val[std::string(drivers::kProbocomEventNames[i])] =
          (*v.line.probocom)[static_cast<drivers::ProbocomEvent>(i)];
  return val;
}

json motor_line_json(const engine::MotorLineStatus& m) {
  json j{{"frames", m.frames()},
         {"state", std::string(drivers::name(m.state))},
         {"up", m.up},
         {"unanswered", m.unanswered}};
  json rejects;
  for (std::size_t i = 0; i < drivers::kMotorReplyRejectCount; ++i)
    rejects[std::string(drivers::kMotorReplyRejectNames[i])] =
        m.rejects[static_cast<drivers::MotorReplyReject>(i)];
  j["rejects"] = rejects;
  for (std::size_t i = 0; i < drivers::kMotorLinkEventCount; ++i)
    j[std::string(drivers::kMotorLinkEventNames[i])] =
        m.events[static_cast<drivers::MotorLinkEvent>(i)];
  return j;
}

}  // namespace

ParsedRequest parse_request(const json& req) {
  if (!req.is_object()) return refused("request is not a JSON object");
  const std::string cmd = string_member(req, "cmd");
  if (cmd == "status") return accepted(engine::StatusQuery{});
  if (cmd == "reload") return accepted(ReloadRequest{});
  if (cmd == "target") {
    const auto p = number_triple(req.value("target_lab_mm", json()));
    if (!p) return refused(std::string(engine::kBadTargetPosition));
    engine::SetTarget t;
    t.lab_mm = *p;
    if (req.contains("velocity_lab_mm_s")) {
      const auto v = number_triple(req["velocity_lab_mm_s"]);
      if (!v) return refused(std::string(engine::kBadTargetVelocity));
      t.velocity_lab_mm_s = *v;
    }
    if (const auto d = req.find("dry_run"); d != req.end()) {
      if (!d->is_boolean()) return refused("target: dry_run must be true or false");
      t.dry_run = d->get<bool>();
    }
    return accepted(engine::Command{t});
  }
  if (cmd == "mode") {
    const auto m = control::method_from_string(string_member(req, "mode"));
    if (!m) return refused("mode: expected predictive, differencing or jacobian");
    return accepted(engine::Command{engine::SetMode{*m}});
  }
  if (cmd == "hold") return accepted(engine::Command{engine::Hold{}});
  if (cmd == "resume") return accepted(engine::Command{engine::Resume{}});
  if (cmd == "jog") {
    const auto axis = engine::jog_axis_from_name(string_member(req, "axis"));
    if (!axis) return refused("jog: axis must be tilt, left or right");
    const auto deg = req.find("deg");
    const auto to = req.find("to_deg");
    if ((deg == req.end()) == (to == req.end()))
      return refused("jog: give deg (a move) or to_deg (an angle), one of them");
    const auto& v = deg != req.end() ? *deg : *to;
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      return refused(deg != req.end() ? std::string(engine::kBadJogDeg)
                                      : std::string("jog: to_deg must be a finite number"));
    return accepted(engine::Command{engine::Jog{*axis, v.get<double>(), to != req.end()}});
  }
  if (cmd == "parallel") return accepted(engine::Command{engine::Parallel{}});
  if (cmd == "zero") return accepted(engine::Command{engine::Zero{}});
  if (cmd == "observe") {
    const auto o = parse_observe(req);
    if (!o) return refused(engine::kBadObservation);
    return accepted(engine::Command{*o});
  }
  return refused(
      "unknown command \"" + cmd +
      "\" (status, watch, target, mode, hold, resume, reload, jog, parallel, zero, observe)");
}

json answer_request(const json& req, engine::Engine& engine, double t_s,
                    const ShellAnswers& shell) {
  const ParsedRequest parsed = parse_request(req);
  if (!parsed.request) return refusal(parsed.error);
  if (std::holds_alternative<ReloadRequest>(*parsed.request)) return shell.reload();
  const auto& cmd = std::get<engine::Command>(*parsed.request);
  if (std::holds_alternative<engine::StatusQuery>(cmd)) {
    // The shell's whole status (config generation, lines, uptime: docs/daemon.md), not only
    // the engine's part of it.
    json s = shell.status();
    s["ok"] = true;
    return s;
  }
  return to_json(engine.command(cmd, t_s));
}

json refusal(const std::string& why) { return json{{"ok", false}, {"error", why}}; }

json to_json(const engine::Reply& r) {
  if (r.status) {
    json s = to_json(*r.status);
    s["ok"] = r.ok;
    return s;
  }
  json j{{"ok", r.ok}};
  if (r.aim) {
    j["reachable"] = r.aim->reachable;
    j["dry_run"] = r.aim->dry_run;
    j["angles_deg"] = r.aim->angles_deg ? axes_json(*r.aim->angles_deg) : json(nullptr);
    const auto& in = r.aim->in_range;
    j["in_range"] = {{"tilt", in[0]}, {"pan_left", in[1]}, {"pan_right", in[2]}};
    if (!r.aim->reachable) j["reason"] = kin::to_string(r.aim->status);
  }
  if (!r.slews.empty()) {
    json slews = json::array();
    for (const engine::Slew& s : r.slews)
      slews.push_back({{"axis", engine::jog_axis_name(s.axis)},
                       {"requested_deg", s.requested_deg},
                       {"to_deg", s.to_deg},
                       {"clamped", s.clamped}});
    j["slews"] = slews;
  }
  if (r.calibration_deg) j["calibration_offsets_deg"] = axes_json(*r.calibration_deg);
  if (r.observation) {
    j["verdict"] = control::to_string(r.observation->verdict);
    if (r.observation->point_lab_mm) j["point_lab_mm"] = vec_json(*r.observation->point_lab_mm);
    if (r.observation->gap_mm) j["gap_mm"] = *r.observation->gap_mm;
  }
  if (!r.ok || !r.error.empty()) j["error"] = r.error;
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

json to_json(const engine::LatencyHistogram& h, bool with_histogram) {
  json j{
      {"p50", h.quantile(0.5)}, {"p99", h.quantile(0.99)}, {"max", h.max()}, {"count", h.count()}};
  if (with_histogram) {
    json hist = json::array();
    for (const auto& [edge, n] : h.buckets()) hist.push_back({edge, n});
    j["histogram"] = hist;
  }
  return j;
}

json to_json(const control::TimingEstimate& e, double lag_behind_aim_s) {
  return {{"dead_time_ms", e.dead_time_s * 1e3},
          {"lag_ms", e.lag_s * 1e3},
          {"sigma_dead_time_ms", e.sigma_dead_time_s * 1e3},
          {"sigma_lag_ms", e.sigma_lag_s * 1e3},
          {"sigma_delay_ms", e.sigma_delay_s * 1e3},
          {"confident", e.confident},
          {"updates", e.updates},
          {"outliers", e.outliers},
          {"lag_behind_aim_ms",
           std::isfinite(lag_behind_aim_s) ? json(lag_behind_aim_s * 1e3) : json(nullptr)}};
}

/// Issue 16: each axis's identified dead time and lag (ms), their uncertainty (one sigma), what
/// the prediction uses, and the head's lag behind the aim.
json timing_json(const engine::Status& st) {
  static constexpr const char* kNames[3] = {"tilt", "pan_left", "pan_right"};
  json t;
  t["mode"] = st.timing_learned ? "learned" : "configured";
  for (std::size_t i = 0; i < 3; ++i) {
    const engine::AxisTimingStatus& a = st.timing[i];
    json& j = t[kNames[i]] = to_json(a.identified, a.lag_behind_aim_s.value_or(NAN));
    j["dead_time_used_ms"] = a.dead_time_used_s * 1e3;
    j["lag_used_ms"] = a.lag_used_s * 1e3;
  }
  return t;
}

json to_json(const engine::Status& st) {
  json s;
  s["state"] = engine::to_string(st.phase);
  if (!st.phase_reason.empty()) s["state_reason"] = st.phase_reason;
  s["mode"] = control::to_string(st.mode);
  s["target_lab_mm"] = vec_json(st.target_lab_mm);
  s["target_velocity_lab_mm_s"] = vec_json(st.target_velocity_lab_mm_s);
  if (st.last_sample)
    s["last_sample"] = {
        {"loc", st.last_sample->loc_val},
        {"kind",
         st.last_sample->kind == drivers::ValSample::Kind::compound ? "compound" : "precision"},
        {"age_ms", st.last_sample->age_ms}};
  else
    s["last_sample"] = nullptr;
  s["head_deg"] = st.head_deg ? axes_json(*st.head_deg) : json(nullptr);
  s["aim_error_deg"] = st.aim_error_deg ? axes_json(*st.aim_error_deg) : json(nullptr);
  s["commanded_dps"] = axes_json(st.commanded_dps);
  s["calibration_offsets_deg"] = axes_json(st.calibration_offsets_deg);
  s["stabilizer_status"] = control::to_string(st.stabilizer_status);
  s["timing"] = timing_json(st);
  json counters;
  counters["val"] = val_json(st.val);
  for (const auto& m : st.motor_lines) counters[m.name] = motor_line_json(m);
  s["counters"] = counters;
  s["motor_faults"] = st.motor_faults;
  s["aims"] = st.aims;
  s["last_error"] = st.last_error.empty() ? json(nullptr) : json(st.last_error);
  s["latency_us"] = to_json(st.latency, true);
  s["motor_wait_us"] = to_json(st.motor_wait, false);
  if (st.tracker) s["tracker"] = tracker_json(*st.tracker);
  return s;
}

}  // namespace gazed::daemon
