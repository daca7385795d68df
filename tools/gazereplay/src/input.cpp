// Loading what gazereplay plays: gazecap 1 (with gazed's "# event" lines) or socat -v -x
// transcripts (docs/replay.md "Inputs").

#include "gazed/replay/replay.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gazed::replay {

namespace {

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  return static_cast<bool>(in) || in.eof();
}

std::string_view first_line(std::string_view text) {
  const auto nl = text.find('\n');
  return text.substr(0, nl);
}

bool is_socat(std::string_view text) {
  const std::string_view l = first_line(text);
  return l.size() > 2 && (l[0] == '>' || l[0] == '<') && l[1] == ' ' &&
         l.find("length=") != std::string_view::npos;
}

}  // namespace

std::string Input::header_value(const std::string& key) const {
  for (const auto& h : capture.header)
    if (h.key == key) return h.value;
  return {};
}

std::vector<Step> Input::steps() const {
  std::vector<Step> out;
  const auto& events = capture.events;
  std::size_t e = 0;
  for (std::size_t r = 0; r <= capture.records.size(); ++r) {
    for (; e < events.size() && events[e].records_before <= r; ++e) {
      out.push_back(Step{events[e].event.t_s, nullptr, &events[e].event});
    }
    if (r == capture.records.size()) break;
    const auto& rec = capture.records[r];
    if (rec.dir == drivers::CaptureDirection::rx) out.push_back(Step{rec.t_s, &rec, nullptr});
  }
  double t = 0;
  for (auto& s : out) t = s.t_s = std::max(t, s.t_s);
  return out;
}

std::optional<std::int64_t> start_us_of(std::string_view value) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size() || v < 0 || v > 1'000'000'000'000'000)
    return std::nullopt;
  return v;
}

std::optional<LoadError> load_input(const SocatInput& first, const std::vector<SocatInput>& more,
                                    double shutdown_at_s, Input& out) {
  out = Input{};
  std::string text;
  if (!read_file(first.path, text)) return LoadError{first.path + ": cannot be read"};
  out.source = first.path;
  if (!is_socat(text)) {
    if (!more.empty())
      return LoadError{first.path +
                       ": further transcripts go with a socat transcript, not a gazecap"};
    const drivers::CaptureParse p = drivers::parse_capture(text);
    if (!p.ok())
      return LoadError{first.path + ":" + std::to_string(p.error->line) + ": " + p.error->message};
    out.capture = p.capture;
    for (const auto& e : out.capture.events)
      out.has_ticks = out.has_ticks || e.event.kind == drivers::CaptureEventKind::tick;
    // Found by replay_input_fuzz: "# start_us: x" reached std::stoll in replay_virtual.
    if (const std::string us = out.header_value("start_us"); !us.empty() && !start_us_of(us))
      return LoadError{first.path + ": header start_us: \"" + us +
                       "\" is not whole microseconds (0 .. 10^15)"};
    const std::string cfg = out.header_value("config");
    if (!cfg.empty()) {
      const std::filesystem::path c(cfg);
      out.header_config =
          c.is_absolute() ? cfg : (std::filesystem::path(first.path).parent_path() / c).string();
    }
  } else {
    // One transcript per line; merged on socat's absolute times (the parser makes each
    // relative to its own first block).
    std::vector<SocatInput> all{first};
    all.insert(all.end(), more.begin(), more.end());
    std::vector<std::pair<drivers::SocatTime, drivers::CaptureParse>> parsed;
    for (const auto& s : all) {
      std::string t;
      if (&s != &all.front()) {
        if (!read_file(s.path, t)) return LoadError{s.path + ": cannot be read"};
        out.source += " + " + s.path;
      } else {
        t = text;
      }
      if (!is_socat(t))
        return LoadError{
            s.path + ":1: not a socat -v -x transcript (\"> YYYY/MM/DD hh:mm:ss.f length=...\")"};
      drivers::SocatOptions o;
      o.port = s.port;
      o.rx_marker = s.rx_marker;
      drivers::CaptureParse p = drivers::parse_socat_transcript(t, o);
      if (!p.ok())
        return LoadError{s.path + ":" + std::to_string(p.error->line) + ": " + p.error->message};
      // The parser took the first block's time as 0: that block's absolute time aligns them.
      const auto first_block =
          drivers::parse_socat_block_header(first_line(t), o.microseconds_in_nine_digits);
      if (!first_block.ok()) return LoadError{s.path + ":1: " + *first_block.error};
      parsed.emplace_back(first_block.header.time, std::move(p));
    }
    drivers::SocatTime base = parsed.front().first;
    for (const auto& p : parsed) base = std::min(base, p.first);
    out.capture.header.push_back({"source", "socat -v -x"});
    for (auto& [t0, p] : parsed)
      for (auto r : p.capture.records) {
        r.t_s += std::chrono::duration<double>(t0 - base).count();
        out.capture.records.push_back(std::move(r));
      }
    std::stable_sort(out.capture.records.begin(), out.capture.records.end(),
                     [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  }
  for (const auto& r : out.capture.records) out.end_s = std::max(out.end_s, r.t_s);

  auto& events = out.capture.events;
  using drivers::CaptureEventKind;
  if (events.empty()) {
    // No "# event" comments (a transcript, or a capture by another recorder): VAL is up from
    // the start; the motor line from its first tx (gazed writes S the moment it opens it).
    out.events_inferred = true;
    events.push_back({0, {.t_s = 0.0, .kind = CaptureEventKind::up, .port = 0, .line = "val"}});
    for (std::size_t i = 0; i < out.capture.records.size(); ++i) {
      const auto& r = out.capture.records[i];
      if (r.port == drivers::CapturePort::motor) {
        const bool tx = r.dir == drivers::CaptureDirection::tx;
        events.push_back(
            {tx ? i : 0,
             {.t_s = tx ? r.t_s : 0.0, .kind = CaptureEventKind::up, .port = 1, .line = "motor"}});
        break;
      }
    }
    // A line per axis: each up from its own first tx (transcripts have no per-axis form, but a
    // gazecap by another recorder may).
    for (const auto p : {drivers::CapturePort::motor_tilt, drivers::CapturePort::motor_left,
                         drivers::CapturePort::motor_right})
      for (std::size_t i = 0; i < out.capture.records.size(); ++i) {
        const auto& r = out.capture.records[i];
        if (r.port != p) continue;
        const bool tx = r.dir == drivers::CaptureDirection::tx;
        events.push_back({tx ? i : 0,
                          {.t_s = tx ? r.t_s : 0.0,
                           .kind = CaptureEventKind::up,
                           .port = drivers::capture_port_number(p),
                           .line = std::string(drivers::name(p))}});
        break;
      }
    std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
      return a.records_before < b.records_before;
    });
  }
  if (shutdown_at_s >= 0) {
    std::size_t before = 0;
    while (before < out.capture.records.size() && out.capture.records[before].t_s <= shutdown_at_s)
      ++before;
    // Keep the events in file order: insert in place.
    std::size_t at = 0;
    while (at < events.size() && events[at].records_before <= before) ++at;
    events.insert(events.begin() + static_cast<std::ptrdiff_t>(at),
                  {before, {.t_s = shutdown_at_s, .kind = CaptureEventKind::shutdown}});
  }
  return {};
}

}  // namespace gazed::replay
