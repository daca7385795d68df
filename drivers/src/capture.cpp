#include "gazed/drivers/capture.hpp"

#include "gazed/drivers/wire_text.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace gazed::drivers {

namespace {

constexpr std::string_view kMagic = "# gazecap 1";
constexpr std::string_view kHex = "0123456789abcdef";

/// The two-character escapes of PROTOCOLS.md "Captures": the byte, and the letter after '\\'.
struct Escape {
  char byte;
  char letter;
};
constexpr std::array<Escape, 5> kEscapes{
    {{'\r', 'r'}, {'\n', 'n'}, {'\t', 't'}, {'\\', '\\'}, {'"', '"'}}};

bool printable(char c) { return c >= 0x20 && c <= 0x7e; }

bool key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-' || c == '.';
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string byte_text(char c) {
  const auto u = static_cast<unsigned char>(c);
  std::string s = "0x";
  s += kHex[u >> 4U];
  s += kHex[u & 0xfU];
  return s;
}

/// Microseconds as "<s>.<6 digits>".
std::string format_micros(std::int64_t us) {
  std::array<char, 32> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), us / 1'000'000);
  std::string s(buf.data(), ec == std::errc() ? static_cast<std::size_t>(ptr - buf.data()) : 0);
  std::int64_t frac = us % 1'000'000;
  std::array<char, 6> digits{};
  for (int i = 5; i >= 0; --i) {
    digits[static_cast<std::size_t>(i)] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  s += '.';
  s.append(digits.data(), digits.size());
  return s;
}

/// Unsigned decimal digits (at most max_digits), the whole text.
std::optional<std::int64_t> parse_digits(std::string_view s, std::size_t max_digits) {
  if (s.empty() || s.size() > max_digits) return std::nullopt;
  std::int64_t v = 0;
  for (char c : s) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  return v;
}

/// The largest capture time, exclusive: nine digits of seconds (31 years) keep microseconds
/// exact in a double.
constexpr double kMaxCaptureTimeS = 1e9;
constexpr std::string_view kTimeForm =
    "must be seconds (at most nine digits) with six fraction digits (12.345678)";

/// A capture time as written, microseconds: "<1 to 9 digits>.<6 digits>".
std::optional<std::int64_t> parse_capture_time(std::string_view t) {
  const std::size_t point = t.find('.');
  if (point == std::string_view::npos || t.size() - point - 1 != 6) return std::nullopt;
  const auto whole = parse_digits(t.substr(0, point), 9);
  const auto frac = parse_digits(t.substr(point + 1), 6);
  if (!whole || !frac) return std::nullopt;
  return *whole * 1'000'000 + *frac;
}

/// A time to write, microseconds; nullopt when not finite, negative or too large.
std::optional<std::int64_t> capture_micros(double t_s) {
  if (!std::isfinite(t_s) || t_s < 0 || t_s >= kMaxCaptureTimeS) return std::nullopt;
  return std::llround(t_s * 1e6);
}

/// The fields of a line separated by single spaces, left to right; rest() takes what is left.
class SingleSpaceFields {
 public:
  explicit SingleSpaceFields(std::string_view text) : text_(text) {}
  bool more() const { return pos_ != std::string_view::npos; }
  std::string_view next() {
    if (!more()) return {};
    const std::size_t space = text_.find(' ', pos_);
    const std::string_view field =
        text_.substr(pos_, space == std::string_view::npos ? space : space - pos_);
    pos_ = space == std::string_view::npos ? space : space + 1;
    return field;
  }
  std::string_view rest() {
    if (!more()) return {};
    const std::string_view r = text_.substr(pos_);
    pos_ = std::string_view::npos;
    return r;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
};

constexpr std::string_view kEventPrefix = "event ";

/// A record's field naming a value of Enum (its table's words), or what is wrong with it.
template <class Enum>
std::optional<std::string> read_enum_field(std::string_view field, const char* what, Enum& out) {
  if (const auto v = common::enum_from_name<Enum>(field)) {
    out = *v;
    return std::nullopt;
  }
  return std::string(what) + " '" + std::string(field.substr(0, 40)) + "' must be '" +
         common::enum_name_list<Enum>("' or '") + "' (one space between fields)";
}

/// Iterates the lines of a text (split at LF; a last line without LF counts).
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

CaptureParse fail(CaptureParse& p, std::size_t line, std::string message) {
  p.error = CaptureError{line, std::move(message)};
  return std::move(p);
}

/// Parses `"<escaped bytes>"` that must end the line. Returns an error text.
std::optional<std::string> parse_quoted(std::string_view s, std::string& out) {
  if (s.empty() || s[0] != '"') return std::string("expected '\"' before the bytes");
  std::size_t i = 1;
  while (true) {
    if (i >= s.size()) return std::string("no closing '\"'");
    const char c = s[i];
    if (c == '"') break;
    if (c == '\\') {
      if (i + 1 >= s.size()) return std::string("'\\' at the end of the line");
      const char e = s[i + 1];
      if (e == 'x') {
        const int hi = i + 2 < s.size() ? hex_value(s[i + 2]) : -1;
        const int lo = i + 3 < s.size() ? hex_value(s[i + 3]) : -1;
        if (hi < 0 || lo < 0) return std::string("\\x must be followed by two hex digits");
        out += static_cast<char>(hi * 16 + lo);
        i += 4;
        continue;
      }
      const auto escape = std::find_if(kEscapes.begin(), kEscapes.end(),
                                       [e](const Escape& x) { return x.letter == e; });
      if (escape == kEscapes.end()) {
        return "unknown escape '\\" + std::string(printable(e) ? std::string(1, e) : byte_text(e)) +
               "' (allowed: \\r \\n \\t \\\\ \\\" \\xHH)";
      }
      out += escape->byte;
      i += 2;
      continue;
    }
    if (!printable(c)) return "byte " + byte_text(c) + " must be written \\xHH";
    out += c;
    ++i;
  }
  if (i + 1 != s.size()) return std::string("text after the closing '\"'");
  if (out.empty()) return std::string("empty chunk \"\"");
  return std::nullopt;
}

}  // namespace

void append_capture_escaped(std::string& out, std::string_view bytes) {
  for (char c : bytes) {
    const auto escape = std::find_if(kEscapes.begin(), kEscapes.end(),
                                     [c](const Escape& x) { return x.byte == c; });
    if (escape != kEscapes.end()) {
      out += '\\';
      out += escape->letter;
    } else if (printable(c)) {
      out += c;
    } else {
      const auto u = static_cast<unsigned char>(c);
      out += "\\x";
      out += kHex[u >> 4U];
      out += kHex[u & 0xfU];
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Writer

std::optional<std::string> CaptureWriter::begin(std::span<const CaptureHeader> header,
                                                double start_s) {
  if (begun_) return std::string("capture: begin() called twice");
  if (!std::isfinite(start_s)) return std::string("capture: start time is not finite");
  std::string text(kMagic);
  text += '\n';
  for (const auto& h : header) {
    if (h.key.empty()) return std::string("capture: empty header key");
    for (char c : h.key) {
      if (!key_char(c))
        return "capture: header key '" + h.key + "' has " + byte_text(c) +
               " (allowed: A-Z a-z 0-9 _ - .)";
    }
    for (char c : h.value) {
      if (!printable(c))
        return "capture: header '" + h.key + "' value has " + byte_text(c) +
               " (printable ASCII only)";
    }
    text += "# " + h.key + ": " + h.value + "\n";
  }
  out_ << text;
  out_.flush();
  if (!out_) return std::string("capture: write failed");
  begun_ = true;
  start_s_ = start_s;
  last_us_ = 0;
  return std::nullopt;
}

std::optional<std::string> CaptureWriter::record(double now_s, CapturePort port,
                                                 CaptureDirection dir, std::string_view bytes) {
  if (!begun_) return std::string("capture: record() before begin()");
  const double t = now_s - start_s_;
  const auto micros = capture_micros(t);
  if (!micros) return "capture: time " + std::to_string(t) + " s is out of range";
  const std::int64_t us = *micros;
  if (us < last_us_) {
    return "capture: time " + format_micros(us) + " s is earlier than the previous record's " +
           format_micros(last_us_);
  }
  if (bytes.empty()) return std::nullopt;
  std::string line = format_micros(us);
  line += ' ';
  line += name(port);
  line += ' ';
  line += name(dir);
  line += " \"";
  append_capture_escaped(line, bytes);
  line += "\"\n";
  out_ << line;
  if (!out_) return std::string("capture: write failed");
  last_us_ = us;
  return std::nullopt;
}

std::optional<std::string> CaptureWriter::comment(std::string_view text) {
  if (!begun_) return std::string("capture: comment() before begin()");
  for (char c : text) {
    if (!printable(c)) return "capture: comment has " + byte_text(c) + " (printable ASCII only)";
  }
  if (text.substr(0, kEventPrefix.size()) == kEventPrefix) {
    return std::string("capture: a comment starting 'event ' would read as an event line");
  }
  out_ << "# " << text << '\n';
  if (!out_) return std::string("capture: write failed");
  return std::nullopt;
}

std::optional<std::string> CaptureWriter::event(const CaptureEvent& event) {
  if (!begun_) return std::string("capture: event() before begin()");
  std::string line = "# ";
  if (auto e = append_capture_event(line, event)) return "capture: " + *e;
  line += '\n';
  out_ << line;
  if (!out_) return std::string("capture: write failed");
  return std::nullopt;
}

std::optional<std::string> write_capture(std::ostream& out, const Capture& capture) {
  for (std::size_t i = 0; i < capture.events.size(); ++i) {
    const std::size_t place = capture.events[i].records_before;
    if (place > capture.records.size() || (i > 0 && place < capture.events[i - 1].records_before)) {
      return "capture: event " + std::to_string(i) + " is out of file order (records_before " +
             std::to_string(place) + ")";
    }
  }
  CaptureWriter w(out);
  if (auto e = w.begin(capture.header, 0.0)) return e;
  std::size_t next_event = 0;
  const auto events_up_to = [&](std::size_t records) -> std::optional<std::string> {
    for (;
         next_event < capture.events.size() && capture.events[next_event].records_before <= records;
         ++next_event) {
      if (auto e = w.event(capture.events[next_event].event)) return e;
    }
    return std::nullopt;
  };
  for (std::size_t i = 0; i < capture.records.size(); ++i) {
    if (auto e = events_up_to(i)) return e;
    const auto& r = capture.records[i];
    if (auto e = w.record(r.t_s, r.port, r.dir, r.bytes)) return e;
  }
  return events_up_to(capture.records.size());
}

// ---------------------------------------------------------------------------------------------
// Event lines

std::optional<std::string> append_capture_event(std::string& out, const CaptureEvent& event) {
  const auto us = capture_micros(event.t_s);
  if (!us) return "event time " + std::to_string(event.t_s) + " s is out of range";
  const std::string_view kind = common::enum_name(event.kind);
  const bool line_event =
      event.kind == CaptureEventKind::up || event.kind == CaptureEventKind::down;
  if (!common::enum_from_name<CaptureEventKind>(kind)) return std::string("event of no known kind");
  if (line_event) {
    if (event.port > kCaptureEventMaxPort) {
      return "event port " + std::to_string(event.port) + " is above " +
             std::to_string(kCaptureEventMaxPort);
    }
    if (event.line.empty()) return "a " + std::string(kind) + " event needs the line's name";
    for (char c : event.line) {
      if (!printable(c) || c == ' ')
        return "event line name has " + byte_text(c) + " (printable, no blanks)";
    }
    for (char c : event.detail) {
      if (!printable(c)) return "event detail has " + byte_text(c) + " (printable ASCII only)";
    }
  } else if (event.port != 0 || !event.line.empty() || !event.detail.empty()) {
    return "a " + std::string(kind) + " event has no port, line or detail";
  }
  std::string text(kEventPrefix);
  text += format_micros(*us);
  text += ' ';
  text += kind;
  if (line_event) {
    text += ' ';
    text += std::to_string(event.port);
    text += ' ';
    text += event.line;
    if (!event.detail.empty()) {
      text += ' ';
      text += event.detail;
    }
  }
  out += text;
  return std::nullopt;
}

CaptureEventParse parse_capture_event(std::string_view text) {
  CaptureEventParse p;
  const auto fail_with = [&](std::string message) {
    p.error = std::move(message);
    return p;
  };
  SingleSpaceFields f(text);
  if (f.next() != "event" || !f.more())
    return fail_with("an event line is '# event <t> <kind> ...'");
  const std::string_view t = f.next();
  const auto us = parse_capture_time(t);
  if (!us)
    return fail_with("event time '" + std::string(t.substr(0, 40)) + "' " + std::string(kTimeForm));
  p.event.t_s = static_cast<double>(*us) / 1e6;
  const std::string_view kind = f.next();
  const auto k = common::enum_from_name<CaptureEventKind>(kind);
  if (!k) {
    return fail_with("unknown event '" + std::string(kind.substr(0, 40)) + "' (" +
                     common::enum_name_list<CaptureEventKind>() + ")");
  }
  p.event.kind = *k;
  if (*k != CaptureEventKind::up && *k != CaptureEventKind::down) {
    if (f.more()) return fail_with("nothing may follow a " + std::string(kind) + " event");
    return p;
  }
  const std::string_view port = f.next();
  const auto port_number = parse_digits(port, 1);
  const std::string_view line = f.next();
  if (!port_number || *port_number > static_cast<std::int64_t>(kCaptureEventMaxPort) ||
      line.empty()) {
    return fail_with("an " + std::string(kind) + " event needs a port 0.." +
                     std::to_string(kCaptureEventMaxPort) + " and a line name");
  }
  const std::string_view detail = f.rest();
  for (char c : line) {
    if (!printable(c))
      return fail_with("event line name has " + byte_text(c) + " (printable ASCII only)");
  }
  for (char c : detail) {
    if (!printable(c))
      return fail_with("event detail has " + byte_text(c) + " (printable ASCII only)");
  }
  p.event.port = static_cast<std::size_t>(*port_number);
  p.event.line = std::string(line);
  p.event.detail = std::string(detail);
  return p;
}

// ---------------------------------------------------------------------------------------------
// gazecap 1 parser

CaptureParse parse_capture(std::string_view text) {
  CaptureParse p;
  Lines lines(text);
  std::string_view line;
  if (!lines.next(line)) return fail(p, 1, "empty input: the first line must be '# gazecap 1'");
  if (line.find('\r') != std::string_view::npos) {
    return fail(p, 1,
                "carriage return in the line (CR LF line ends? gazecap lines end with LF alone)");
  }
  if (line != kMagic)
    return fail(
        p, 1,
        "the first line must be '# gazecap 1', got '" + std::string(line.substr(0, 40)) + "'");

  std::int64_t last_us = 0;
  while (lines.next(line)) {
    const std::size_t n = lines.number();
    if (line.find('\r') != std::string_view::npos) {
      return fail(p, n,
                  "carriage return in the line (CR LF line ends? gazecap lines end with LF alone)");
    }
    if (line.empty()) continue;
    if (line[0] == '#') {
      // A line "#" alone is a comment too (found by capture_fuzz).
      if (line.size() >= 2 && line[1] == ' ' &&
          line.substr(2, kEventPrefix.size()) == kEventPrefix) {
        auto e = parse_capture_event(line.substr(2));
        if (!e.ok()) return fail(p, n, *e.error);
        p.capture.events.push_back({p.capture.records.size(), std::move(e.event)});
        continue;
      }
      if (!p.capture.records.empty() || line.size() < 3 || line[1] != ' ') continue;  // a comment
      const std::size_t colon = line.find(": ", 2);
      if (colon == std::string_view::npos || colon == 2) continue;
      const std::string_view key = line.substr(2, colon - 2);
      const std::string_view value = line.substr(colon + 2);
      bool is_header = true;
      for (char c : key) is_header = is_header && key_char(c);
      for (char c : value) is_header = is_header && printable(c);
      if (is_header) p.capture.header.push_back({std::string(key), std::string(value)});
      continue;
    }

    // <t> <port> <dir> "<bytes>"
    CaptureRecord r;
    SingleSpaceFields f(line);
    const std::string_view t = f.next();
    if (!f.more()) return fail(p, n, "a record is '<t> <port> <dir> \"<bytes>\"'");
    const auto us = parse_capture_time(t);
    if (!us)
      return fail(p, n, "time '" + std::string(t.substr(0, 40)) + "' " + std::string(kTimeForm));
    if (*us < last_us) {
      return fail(p, n,
                  "time " + std::string(t) + " is earlier than the previous record's " +
                      format_micros(last_us) + " (records must be in time order)");
    }
    last_us = *us;
    r.t_s = static_cast<double>(*us) / 1e6;

    if (auto e = read_enum_field(f.next(), "port", r.port)) return fail(p, n, *e);
    if (!f.more()) return fail(p, n, "missing direction and bytes after the port");
    if (auto e = read_enum_field(f.next(), "direction", r.dir)) return fail(p, n, *e);
    if (!f.more()) return fail(p, n, "missing bytes after the direction");
    if (auto e = parse_quoted(f.rest(), r.bytes)) return fail(p, n, *e);
    p.capture.records.push_back(std::move(r));
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// socat -v -x transcripts

SocatTimeParse parse_socat_time(std::string_view date, std::string_view time,
                                bool microseconds_in_nine_digits) {
  using namespace std::chrono;
  SocatTimeParse p;
  const auto bad_date = [&] {
    p.error = "bad date '" + std::string(date.substr(0, 40)) + "' (socat prints YYYY/MM/DD)";
    return p;
  };
  if (date.size() != 10 || date[4] != '/' || date[7] != '/') return bad_date();
  const auto y = parse_digits(date.substr(0, 4), 4);
  const auto mo = parse_digits(date.substr(5, 2), 2);
  const auto d = parse_digits(date.substr(8, 2), 2);
  if (!y || !mo || !d) return bad_date();
  const year_month_day ymd{year{static_cast<int>(*y)}, month{static_cast<unsigned>(*mo)},
                           day{static_cast<unsigned>(*d)}};
  if (!ymd.ok()) return bad_date();  // month 1..12, a day the month has (leap years included)

  const auto bad_time = [&] {
    p.error = "bad time '" + std::string(time.substr(0, 40)) + "' (socat prints hh:mm:ss.fraction)";
    return p;
  };
  if (time.size() < 10 || time[2] != ':' || time[5] != ':' || time[8] != '.') return bad_time();
  const auto h = parse_digits(time.substr(0, 2), 2);
  const auto mi = parse_digits(time.substr(3, 2), 2);
  const auto sec = parse_digits(time.substr(6, 2), 2);
  const std::string_view frac = time.substr(9);
  const auto f = parse_digits(frac, 9);
  if (!h || !mi || !sec || !f || *h > 23 || *mi > 59 || *sec > 60) return bad_time();
  std::int64_t micros = 0;
  if (frac.size() == 6) {
    micros = *f;
  } else if (frac.size() == 9 && microseconds_in_nine_digits) {
    if (frac.substr(0, 3) != "000") {
      p.error =
          "time fraction '" + std::string(frac) +
          "' is not socat 1.7.4's microseconds padded to nine digits (read it as nanoseconds)";
      return p;
    }
    micros = *f;
  } else if (frac.size() == 9) {
    micros = *f / 1000;
  } else {
    p.error = "time fraction '" + std::string(frac) + "' must have six or nine digits";
    return p;
  }
  p.time = sys_days{ymd} + hours{*h} + minutes{*mi} + seconds{*sec} + microseconds{micros};
  return p;
}

SocatBlockHeaderParse parse_socat_block_header(std::string_view line,
                                               bool microseconds_in_nine_digits) {
  SocatBlockHeaderParse p;
  const auto f = split_fields<8>(line);
  if (line.empty() || (line[0] != '>' && line[0] != '<') || f.count != 6 ||
      f.field[0].size() != 1 || f.field[3].substr(0, 7) != "length=" ||
      f.field[4].substr(0, 5) != "from=" || f.field[5].substr(0, 3) != "to=") {
    p.error =
        "bad socat block header (expected '<dir> <date> <time>  length=N from=N to=N'; run socat "
        "with -v -x)";
    return p;
  }
  p.header.marker = line[0];
  auto t = parse_socat_time(f.field[1], f.field[2], microseconds_in_nine_digits);
  if (!t.ok()) {
    p.error = std::move(t.error);
    return p;
  }
  p.header.time = t.time;
  const auto length = parse_digits(f.field[3].substr(7), 9);
  const auto from = parse_digits(f.field[4].substr(5), 15);
  const auto to = parse_digits(f.field[5].substr(3), 15);
  if (!length || !from || !to || *length == 0 || *to != *from + *length - 1) {
    p.error = "inconsistent length=, from=, to= in the block header";
    return p;
  }
  p.header.length = *length;
  p.header.from = *from;
  p.header.to = *to;
  return p;
}

CaptureParse parse_socat_transcript(std::string_view text, const SocatOptions& options) {
  CaptureParse p;
  Lines lines(text);
  std::string_view line;
  bool have_first = false;
  std::int64_t first_us = 0;
  std::int64_t last_us = 0;
  std::array<std::optional<std::int64_t>, 2> next_offset{};  // by direction (rx, tx)

  while (lines.next(line)) {
    const std::size_t n = lines.number();
    if (line.empty()) continue;
    if (line[0] != '>' && line[0] != '<') {
      return fail(p, n,
                  "expected a socat block header ('> 2026/12/13 08:32:50.000851503  length=37 "
                  "from=0 to=36')");
    }
    const auto h = parse_socat_block_header(line, options.microseconds_in_nine_digits);
    if (!h.ok()) return fail(p, n, *h.error);
    const std::int64_t us = h.header.time.time_since_epoch().count();
    const std::int64_t length = h.header.length;
    CaptureRecord r;
    r.port = options.port;
    r.dir = h.header.marker == options.rx_marker ? CaptureDirection::rx : CaptureDirection::tx;
    auto& expected_from = next_offset[r.dir == CaptureDirection::rx ? 0 : 1];
    if (expected_from && *expected_from != h.header.from) {
      return fail(p, n,
                  "from=" + std::to_string(h.header.from) +
                      " but the previous block of this direction ended at " +
                      std::to_string(*expected_from - 1) + " (bytes missing from the transcript)");
    }
    expected_from = h.header.to + 1;
    if (!have_first) {
      have_first = true;
      first_us = us;
      last_us = us;
    }
    if (us < last_us) return fail(p, n, "time goes backwards (the wall clock was set back?)");
    if (us - first_us >= 1'000'000'000'000'000)
      return fail(p, n, "the transcript spans more than 1e9 s");
    last_us = us;
    r.t_s = static_cast<double>(us - first_us) / 1e6;

    // Hex-dump lines: " hh hh ...  text", at most 16 bytes each, then "--".
    bool closed = false;
    while (lines.next(line)) {
      const std::size_t m = lines.number();
      if (line == "--") {
        closed = true;
        break;
      }
      if (line.empty() || line[0] != ' ') return fail(p, m, "expected a hex-dump line or '--'");
      std::size_t i = 0;
      int count = 0;
      while (i + 2 < line.size() && line[i] == ' ' && hex_value(line[i + 1]) >= 0 &&
             hex_value(line[i + 2]) >= 0 && (i + 3 == line.size() || line[i + 3] == ' ')) {
        r.bytes += static_cast<char>(hex_value(line[i + 1]) * 16 + hex_value(line[i + 2]));
        i += 3;
        ++count;
      }
      if (count == 0 || count > 16) return fail(p, m, "a hex-dump line holds 1 to 16 bytes");
      if (r.bytes.size() > static_cast<std::size_t>(length)) {
        return fail(p, m, "more bytes than the block's length=" + std::to_string(length));
      }
    }
    if (!closed) return fail(p, lines.number(), "block not closed by '--'");
    if (r.bytes.size() != static_cast<std::size_t>(length)) {
      return fail(p, lines.number(),
                  "the block has " + std::to_string(r.bytes.size()) +
                      " bytes, its header says length=" + std::to_string(length));
    }
    p.capture.records.push_back(std::move(r));
  }
  return p;
}

}  // namespace gazed::drivers
