// Captures (shared/PROTOCOLS.md "Captures (gazecap 1)"): the exact escaping, the writer, the
// strict parser and its errors, round trips, and a real `socat -v -x` transcript.
#include "gazed/drivers/capture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace gazed::drivers {
namespace {

using namespace std::string_literals;

std::string capture_escaped(std::string_view bytes) {
  std::string out;
  append_capture_escaped(out, bytes);
  return out;
}

TEST(CaptureEscaping, FollowsPROTOCOLSExactly) {
  EXPECT_EQ(capture_escaped("C 1.0\r\n"), "C 1.0\\r\\n");
  EXPECT_EQ(capture_escaped("\t\\\""), "\\t\\\\\\\"");
  EXPECT_EQ(capture_escaped("\x00\x01\x1f\x7f\x80\xff"s), "\\x00\\x01\\x1f\\x7f\\x80\\xff");
  EXPECT_EQ(capture_escaped(" ~AZaz09#'"), " ~AZaz09#'");  // 0x20 .. 0x7e as themselves
  // Every byte: each escapes to itself or to one of the six forms.
  for (int b = 0; b < 256; ++b) {
    const std::string e = capture_escaped(std::string(1, static_cast<char>(b)));
    if (b >= 0x20 && b <= 0x7e && b != '\\' && b != '"') {
      EXPECT_EQ(e.size(), 1U) << b;
    } else if (b == '\r' || b == '\n' || b == '\t' || b == '\\' || b == '"') {
      EXPECT_EQ(e.size(), 2U) << b;
    } else {
      EXPECT_EQ(e.size(), 4U) << b;
      EXPECT_EQ(e.substr(0, 2), "\\x");
    }
  }
}

TEST(CaptureWriter, WritesHeaderAndRecordsWithSixFractionDigits) {
  std::ostringstream out;
  CaptureWriter w(out);
  const std::vector<CaptureHeader> header{{"robot", "puma-560"}, {"serial", "9600 8N1"}};
  ASSERT_FALSE(w.begin(header, 100.0).has_value());
  EXPECT_FALSE(w.record(100.0, CapturePort::val, CaptureDirection::tx, "L\r").has_value());
  EXPECT_FALSE(
      w.record(100.0702504, CapturePort::val, CaptureDirection::rx, "L 1300 -98").has_value());
  EXPECT_FALSE(w.comment("reply split over two reads").has_value());
  EXPECT_FALSE(w.record(101.5, CapturePort::motor, CaptureDirection::rx, "K\r\n").has_value());
  EXPECT_EQ(out.str(),
            "# gazecap 1\n"
            "# robot: puma-560\n"
            "# serial: 9600 8N1\n"
            "0.000000 val tx \"L\\r\"\n"
            "0.070250 val rx \"L 1300 -98\"\n"
            "# reply split over two reads\n"
            "1.500000 motor rx \"K\\r\\n\"\n");
}

TEST(CaptureWriter, RefusesWhatWouldMakeABadCapture) {
  std::ostringstream out;
  CaptureWriter w(out);
  EXPECT_TRUE(
      w.record(0, CapturePort::val, CaptureDirection::rx, "x").has_value());  // before begin
  const std::vector<CaptureHeader> bad_key{{"a key", "v"}};
  EXPECT_TRUE(w.begin(bad_key, 0).has_value());
  const std::vector<CaptureHeader> bad_value{{"k", "line\nbreak"}};
  EXPECT_TRUE(w.begin(bad_value, 0).has_value());
  EXPECT_EQ(out.str(), "");  // nothing written by a refused call
  ASSERT_FALSE(w.begin({}, 10.0).has_value());
  EXPECT_TRUE(
      w.record(9.0, CapturePort::val, CaptureDirection::rx, "x").has_value());  // before the start
  EXPECT_TRUE(w.record(NAN, CapturePort::val, CaptureDirection::rx, "x").has_value());
  EXPECT_FALSE(w.record(11.0, CapturePort::val, CaptureDirection::rx, "x").has_value());
  const auto e = w.record(10.5, CapturePort::val, CaptureDirection::rx, "x");  // out of order
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->find("earlier"), std::string::npos);
  EXPECT_FALSE(w.record(11.0, CapturePort::val, CaptureDirection::rx, "").has_value());  // nothing
  EXPECT_TRUE(w.comment("bad\x01").has_value());
  EXPECT_EQ(out.str(), "# gazecap 1\n1.000000 val rx \"x\"\n");
}

TEST(CaptureParser, ReadsHeaderCommentsAndRecords) {
  const std::string text =
      "# gazecap 1\n"
      "# robot: puma-560\n"
      "# a comment that is not a header line\n"
      "# date: 2026-12-13\n"
      "# bytes: \x01\xff are not a header value: a comment\n"
      "\n"
      "0.000000 val tx \"L\\r\"\n"
      "# comments may come anywhere\n"
      "0.070250 val rx \"L 1300\\t\\\"\\\\\\x00\\xFF\\xab\"\n"
      "0.070250 motor tx \"VL -5.730\\r\"\n"
      "# late: not a header any more\n";
  const auto p = parse_capture(text);
  ASSERT_TRUE(p.ok()) << p.error->line << ": " << p.error->message;
  EXPECT_EQ(p.capture.header,
            (std::vector<CaptureHeader>{{"robot", "puma-560"}, {"date", "2026-12-13"}}));
  ASSERT_EQ(p.capture.records.size(), 3U);
  EXPECT_EQ(p.capture.records[0],
            (CaptureRecord{0.0, CapturePort::val, CaptureDirection::tx, "L\r"}));
  EXPECT_EQ(p.capture.records[1].t_s, 0.07025);
  EXPECT_EQ(p.capture.records[1].bytes, "L 1300\t\"\\\x00\xff\xab"s);
  EXPECT_EQ(p.capture.records[2].port, CapturePort::motor);
}

struct BadCase {
  std::string text;
  std::size_t line;
  const char* words;  // part of the message
};

/// Each case fails to parse, with the error on its line and the words in its message.
template <class Parse>
void expect_errors(const std::vector<BadCase>& cases, Parse parse) {
  for (const auto& c : cases) {
    const auto p = parse(c.text);
    ASSERT_FALSE(p.ok()) << c.text;
    EXPECT_EQ(p.error->line, c.line) << c.text << " -> " << p.error->message;
    EXPECT_NE(p.error->message.find(c.words), std::string::npos)
        << c.text << " -> " << p.error->message;
  }
}

TEST(CaptureParser, EveryErrorNamesItsLineAndWhatWasWrong) {
  const std::string ok = "# gazecap 1\n0.000000 val rx \"a\"\n";
  const std::vector<BadCase> cases = {
      {"", 1, "first line"},
      {"# gazecap 2\n", 1, "first line"},
      {"0.000000 val rx \"a\"\n", 1, "first line"},
      {"# gazecap 1\r\n", 1, "carriage return"},
      {ok + "0.00000 val rx \"a\"\n", 3, "six fraction digits"},
      {ok + "1 val rx \"a\"\n", 3, "six fraction digits"},
      {ok + "1000000000.000000 val rx \"a\"\n", 3, "nine digits"},
      {ok + "-1.000000 val rx \"a\"\n", 3, "six fraction digits"},
      {ok + "1.000000 VAL rx \"a\"\n", 3, "'val' or 'motor'"},
      {ok + "1.000000  val rx \"a\"\n", 3, "'val' or 'motor'"},
      {ok + "1.000000 val in \"a\"\n", 3, "'rx' or 'tx'"},
      {ok + "1.000000 val rx\n", 3, "missing bytes"},
      {ok + "1.000000 val rx a\n", 3, "expected '\"'"},
      {ok + "1.000000 val rx \"a\n", 3, "no closing"},
      {ok + "1.000000 val rx \"a\" \n", 3, "after the closing"},
      {ok + "1.000000 val rx \"\\q\"\n", 3, "unknown escape"},
      {ok + "1.000000 val rx \"\\x4\"\n", 3, "two hex digits"},
      {ok + "1.000000 val rx \"\\xg0\"\n", 3, "two hex digits"},
      {ok + "1.000000 val rx \"a\tb\"\n", 3, "0x09"},
      {ok + "1.000000 val rx \"\xc3\xa9\"\n", 3, "0xc3"},
      {ok + "1.000000 val rx \"\"\n", 3, "empty chunk"},
      {ok + "1.000000 val rx \"a\\\"\n", 3, "no closing"},
      {ok + "2.000000 val rx \"a\"\n1.999999 motor tx \"b\"\n", 4, "time order"},
      {ok + "1.000000 val rx \"a\"\r\n", 3, "carriage return"},
  };
  expect_errors(cases, [](std::string_view text) { return parse_capture(text); });
}

// ---------------------------------------------------------------------------------------------
// Event lines (docs/replay.md "Captures": what gazed writes for a line up or down, a shutdown,
// a tick)

TEST(CaptureEvents, WrittenAsDocsReplaySays) {
  std::ostringstream out;
  CaptureWriter w(out);
  ASSERT_FALSE(w.begin({}, 50.0).has_value());
  EXPECT_FALSE(w.event({.t_s = 0.001345, .kind = CaptureEventKind::up, .port = 0, .line = "val"}));
  EXPECT_FALSE(w.record(50.002, CapturePort::val, CaptureDirection::rx, "C").has_value());
  EXPECT_FALSE(w.event({.t_s = 0.201502, .kind = CaptureEventKind::tick}));
  EXPECT_FALSE(w.event({.t_s = 4.50012,
                        .kind = CaptureEventKind::down,
                        .port = 0,
                        .line = "val",
                        .detail = "end of file"}));
  EXPECT_FALSE(w.event({.t_s = 4.6, .kind = CaptureEventKind::up, .port = 3, .line = "motor.R"}));
  EXPECT_FALSE(w.event({.t_s = 8.00202, .kind = CaptureEventKind::shutdown}));
  EXPECT_EQ(out.str(),
            "# gazecap 1\n"
            "# event 0.001345 up 0 val\n"
            "0.002000 val rx \"C\"\n"
            "# event 0.201502 tick\n"
            "# event 4.500120 down 0 val end of file\n"
            "# event 4.600000 up 3 motor.R\n"
            "# event 8.002020 shutdown\n");
}

TEST(CaptureEvents, RefusesWhatWouldNotReadBack) {
  std::ostringstream out;
  CaptureWriter w(out);
  EXPECT_TRUE(w.event({.t_s = 1, .kind = CaptureEventKind::tick}).has_value());  // before begin
  ASSERT_FALSE(w.begin({}, 0).has_value());
  const std::vector<std::pair<CaptureEvent, const char*>> bad = {
      {{.t_s = -0.5, .kind = CaptureEventKind::tick}, "out of range"},
      {{.t_s = NAN, .kind = CaptureEventKind::tick}, "out of range"},
      {{.t_s = 1e9, .kind = CaptureEventKind::shutdown}, "out of range"},
      {{.t_s = 1, .kind = CaptureEventKind::up, .port = 4, .line = "val"}, "port 4"},
      {{.t_s = 1, .kind = CaptureEventKind::up, .port = 0}, "line's name"},
      {{.t_s = 1, .kind = CaptureEventKind::down, .port = 0, .line = "v al"}, "no blanks"},
      {{.t_s = 1, .kind = CaptureEventKind::down, .port = 0, .line = "val", .detail = "a\nb"},
       "0x0a"},
      {{.t_s = 1, .kind = CaptureEventKind::tick, .port = 1}, "no port, line or detail"},
      {{.t_s = 1, .kind = CaptureEventKind::shutdown, .detail = "why"}, "no port, line or detail"},
      {{.t_s = 1, .kind = static_cast<CaptureEventKind>(9)}, "no known kind"},
  };
  for (const auto& [event, words] : bad) {
    const auto e = w.event(event);
    ASSERT_TRUE(e.has_value()) << words;
    EXPECT_NE(e->find(words), std::string::npos) << *e;
  }
  EXPECT_TRUE(w.comment("event 1.000000 tick").has_value());  // would read as an event
  EXPECT_FALSE(w.comment("eventually").has_value());
  EXPECT_EQ(out.str(), "# gazecap 1\n# eventually\n");
}

TEST(CaptureEvents, ReadWithTheirPlaceAmongTheRecords) {
  const std::string text =
      "# gazecap 1\n"
      "# tool: gazed\n"
      "# event 0.001052 up 0 val\n"
      "# event 0.001144 up 1 motor\n"
      "# tool: a header line after an event still counts\n"
      "0.002000 val rx \"C\"\n"
      "# event 0.002500 tick\n"
      "# an ordinary comment\n"
      "0.003000 motor tx \"S\\r\"\n"
      "# event 4.337149 down 0 val end of file\n"
      "# event 4.337149 down 0 val  two blanks kept\n"
      "# event 8.001329 shutdown\n";
  const auto p = parse_capture(text);
  ASSERT_TRUE(p.ok()) << p.error->line << ": " << p.error->message;
  EXPECT_EQ(p.capture.header.size(), 2U);
  const std::vector<PlacedCaptureEvent> expected = {
      {0, {0.001052, CaptureEventKind::up, 0, "val", ""}},
      {0, {0.001144, CaptureEventKind::up, 1, "motor", ""}},
      {1, {0.0025, CaptureEventKind::tick, 0, "", ""}},
      {2, {4.337149, CaptureEventKind::down, 0, "val", "end of file"}},
      {2, {4.337149, CaptureEventKind::down, 0, "val", " two blanks kept"}},
      {2, {8.001329, CaptureEventKind::shutdown, 0, "", ""}},
  };
  EXPECT_EQ(p.capture.events, expected);

  // And written back: the same event lines at the same places.
  std::ostringstream out;
  ASSERT_FALSE(write_capture(out, p.capture).has_value());
  const auto q = parse_capture(out.str());
  ASSERT_TRUE(q.ok()) << q.error->message;
  EXPECT_EQ(q.capture.events, expected);
  EXPECT_NE(out.str().find("0.002000 val rx \"C\"\n# event 0.002500 tick\n0.003000 motor tx"),
            std::string::npos)
      << out.str();
}

TEST(CaptureEvents, EveryBadEventLineIsAnErrorNamingIt) {
  const std::string ok = "# gazecap 1\n0.000000 val rx \"a\"\n";
  const std::vector<BadCase> cases = {
      {ok + "# event \n", 3, "event time ''"},
      {ok + "# event tick\n", 3, "event time 'tick'"},
      {ok + "# event 1.0 tick\n", 3, "six fraction digits"},
      {ok + "# event 1.000000 boom\n", 3, "unknown event 'boom' (up, down, shutdown, tick)"},
      {ok + "# event 1.000000 Tick\n", 3, "unknown event"},
      {ok + "# event 1.000000 tick now\n", 3, "nothing may follow a tick"},
      {ok + "# event 1.000000 shutdown \n", 3, "nothing may follow a shutdown"},
      {ok + "# event 1.000000 up\n", 3, "port 0..3 and a line name"},
      {ok + "# event 1.000000 up 0\n", 3, "port 0..3 and a line name"},
      {ok + "# event 1.000000 up 4 val\n", 3, "port 0..3"},
      {ok + "# event 1.000000 up x val\n", 3, "port 0..3"},
      {ok + "# event 1.000000 down 0  val\n", 3, "line name"},
      {ok + "# event 1.000000 down 0 val \x01\n", 3, "0x01"},
  };
  expect_errors(cases, [](std::string_view text) { return parse_capture(text); });
}

TEST(CaptureEvents, ParsedAloneTheTextMustBeAnEvent) {
  EXPECT_EQ(parse_capture_event("event 2.000000 tick").event,
            (CaptureEvent{2.0, CaptureEventKind::tick, 0, "", ""}));
  const auto p = parse_capture_event("a comment");
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error->find("'# event <t> <kind> ...'"), std::string::npos) << *p.error;
  EXPECT_FALSE(parse_capture_event("event").ok());
}

TEST(CaptureEvents, RandomEventsAndRecordsRoundTrip) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> kind(0, 3), port(0, 3), letter('a', 'z'), coin(0, 1);
  std::uniform_real_distribution<double> gap(0.0, 0.05);
  Capture c;
  double t = 0;
  for (int i = 0; i < 300; ++i) {
    t += gap(rng);
    const double stamp = std::round(t * 1e6) / 1e6;
    if (coin(rng) != 0) {
      c.records.push_back({stamp, CapturePort::val, CaptureDirection::rx, "x"});
      continue;
    }
    CaptureEvent e{.t_s = stamp, .kind = static_cast<CaptureEventKind>(kind(rng))};
    if (e.kind == CaptureEventKind::up || e.kind == CaptureEventKind::down) {
      e.port = static_cast<std::size_t>(port(rng));
      e.line = std::string(1, static_cast<char>(letter(rng))) + "." + std::to_string(i);
      if (coin(rng) != 0) e.detail = "why " + std::to_string(i);
    }
    c.events.push_back({c.records.size(), e});
  }
  std::ostringstream out;
  ASSERT_FALSE(write_capture(out, c).has_value());
  const auto p = parse_capture(out.str());
  ASSERT_TRUE(p.ok()) << p.error->line << ": " << p.error->message;
  EXPECT_EQ(p.capture.records, c.records);
  EXPECT_EQ(p.capture.events, c.events);

  // Events out of file order cannot be written in place.
  Capture shuffled = c;
  ASSERT_GE(shuffled.events.size(), 2U);
  std::swap(shuffled.events.front().records_before, shuffled.events.back().records_before);
  std::ostringstream ignored;
  EXPECT_TRUE(write_capture(ignored, shuffled).has_value());
}

// The captures of tests/captures, as gazed wrote them: every record and event line reads and
// writes back to the very same text, in the same order.
TEST(CaptureEvents, TheRecordedCapturesReadAndWriteBackUnchanged) {
  std::size_t files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(GAZED_SOURCE_DIR "/tests/captures")) {
    if (entry.path().extension() != ".gazecap") continue;
    ++files;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const auto p = parse_capture(text.str());
    ASSERT_TRUE(p.ok()) << entry.path() << ":" << p.error->line << ": " << p.error->message;
    std::ostringstream out;
    ASSERT_FALSE(write_capture(out, p.capture).has_value());
    // Records and event lines of both, in order (other comments are not kept).
    const auto kept_lines = [](const std::string& t) {
      std::vector<std::string> lines;
      std::istringstream s(t);
      std::string line;
      std::getline(s, line);  // "# gazecap 1"
      while (std::getline(s, line)) {
        if (line.rfind("# event ", 0) == 0 || (!line.empty() && line[0] != '#'))
          lines.push_back(line);
      }
      return lines;
    };
    const auto original = kept_lines(text.str());
    std::size_t event_lines = 0;
    for (const auto& l : original) event_lines += l.rfind("# event ", 0) == 0 ? 1 : 0;
    EXPECT_GT(event_lines, 0U) << entry.path();
    EXPECT_EQ(p.capture.events.size(), event_lines) << entry.path();
    EXPECT_EQ(kept_lines(out.str()), original) << entry.path();
  }
  EXPECT_GE(files, 9U);
}

TEST(CaptureRoundTrip, ArbitraryBytesComeBackExactly) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> byte(0, 255), length(1, 64), port(0, 1), dir(0, 1);
  std::uniform_real_distribution<double> gap(0.0, 0.05);
  for (int round = 0; round < 50; ++round) {
    Capture c;
    c.header = {{"robot", "sim"}, {"round", std::to_string(round)}};
    double t = 0;
    for (int i = 0; i < 200; ++i) {
      CaptureRecord r;
      t += gap(rng);
      r.t_s = std::round(t * 1e6) / 1e6;  // what a capture can hold: whole microseconds
      r.port = port(rng) != 0 ? CapturePort::motor : CapturePort::val;
      r.dir = dir(rng) != 0 ? CaptureDirection::tx : CaptureDirection::rx;
      const int n = length(rng);
      for (int k = 0; k < n; ++k) r.bytes += static_cast<char>(byte(rng));
      c.records.push_back(r);
    }
    std::ostringstream out;
    ASSERT_FALSE(write_capture(out, c).has_value());
    const auto p = parse_capture(out.str());
    ASSERT_TRUE(p.ok()) << p.error->line << ": " << p.error->message;
    EXPECT_EQ(p.capture.header, c.header);
    ASSERT_EQ(p.capture.records.size(), c.records.size());
    for (std::size_t i = 0; i < c.records.size(); ++i) {
      EXPECT_EQ(p.capture.records[i].bytes, c.records[i].bytes);
      EXPECT_EQ(p.capture.records[i].port, c.records[i].port);
      EXPECT_EQ(p.capture.records[i].dir, c.records[i].dir);
      EXPECT_NEAR(p.capture.records[i].t_s, c.records[i].t_s, 1e-9);
    }
    // Writing what was read gives the same text.
    std::ostringstream again;
    ASSERT_FALSE(write_capture(again, p.capture).has_value());
    EXPECT_EQ(again.str(), out.str());
  }
}

// ---------------------------------------------------------------------------------------------
// socat -v -x

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CaptureSocat, ReadsARealTranscript) {
  const std::string text = read_file(GAZED_SOURCE_DIR "/tests/drivers/data/socat_val_1.7.4.txt");
  ASSERT_FALSE(text.empty());
  const auto p = parse_socat_transcript(text);
  ASSERT_TRUE(p.ok()) << p.error->line << ": " << p.error->message;
  const auto& r = p.capture.records;
  ASSERT_EQ(r.size(), 4U);
  // The bytes make_socat_fixture.sh wrote (tests/drivers/data/README.md).
  EXPECT_EQ(r[0].bytes, "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  EXPECT_EQ(r[1].bytes, "L\r");
  EXPECT_EQ(r[2].bytes, "C 1300.0 -97.9 780.0 -6.4 -90.0 0.0\r\nP 0.0 -90.0 90.0 0.0 0.0 0.0\r\n");
  EXPECT_EQ(r[3].bytes, "\x00\xff\"\\\t\x7f"s);
  EXPECT_EQ(r[0].dir, CaptureDirection::rx);
  EXPECT_EQ(r[1].dir, CaptureDirection::tx);
  EXPECT_EQ(r[2].dir, CaptureDirection::rx);
  EXPECT_EQ(r[0].port, CapturePort::val);
  // Header times 08:57:21.000802234, 21.000882719, 21.000961881, 22.000038717: microseconds
  // padded to nine digits, so 21.802234, 21.882719, 21.961881, 22.038717 s.
  EXPECT_DOUBLE_EQ(r[0].t_s, 0.0);
  EXPECT_NEAR(r[1].t_s, 0.080485, 1e-9);
  EXPECT_NEAR(r[2].t_s, 0.159647, 1e-9);
  EXPECT_NEAR(r[3].t_s, 0.236483, 1e-9);

  // '<' as rx instead (host first on socat's command line), and the motor port.
  SocatOptions o;
  o.rx_marker = '<';
  o.port = CapturePort::motor;
  const auto q = parse_socat_transcript(text, o);
  ASSERT_TRUE(q.ok());
  EXPECT_EQ(q.capture.records[0].dir, CaptureDirection::tx);
  EXPECT_EQ(q.capture.records[1].dir, CaptureDirection::rx);
  EXPECT_EQ(q.capture.records[1].port, CapturePort::motor);

  // And into gazecap 1 and back.
  std::ostringstream out;
  ASSERT_FALSE(write_capture(out, p.capture).has_value());
  const auto back = parse_capture(out.str());
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back.capture.records.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(back.capture.records[i], r[i]);
}

TEST(CaptureSocat, ReadsAMidnightCrossingAndRealNanoseconds) {
  const std::string text =
      "> 2026/12/31 23:59:59.000999999  length=1 from=0 to=0\n 41                                  "
      "             A\n--\n"
      "> 2027/01/01 00:00:00.000000001  length=1 from=1 to=1\n 42                                  "
      "             B\n--\n";
  const auto p = parse_socat_transcript(text);
  ASSERT_TRUE(p.ok()) << p.error->message;
  EXPECT_NEAR(p.capture.records[1].t_s, 1.0 - 0.999999 + 0.000001, 1e-9);
  SocatOptions ns;
  ns.microseconds_in_nine_digits = false;
  const auto q = parse_socat_transcript(text, ns);
  ASSERT_TRUE(q.ok());
  EXPECT_NEAR(q.capture.records[1].t_s, 1.0 - 0.000999, 1e-9);  // .000999999 ns -> 999 us
}

// Seconds since 1970 computed apart from the code, with GNU date (each value's command beside
// it), then the microseconds added by hand.
TEST(SocatTime, CalendarAcrossMonthsYearsAndLeapDays) {
  struct Case {
    const char* date;
    const char* time;
    std::int64_t epoch_s;  ///< date -u -d '<date> <hh:mm:ss>' +%s
    std::int64_t micros;
  };
  const std::vector<Case> cases = {
      {"1970/01/01", "00:00:00.000000", 0, 0},  // date -u -d '1970-01-01 00:00:00' +%s
      {"2024/02/28", "23:59:59.999999", 1709164799,
       999999},                                            // date -u -d '2024-02-28 23:59:59' +%s
      {"2024/02/29", "00:00:00.000000", 1709164800, 0},    // date -u -d '2024-02-29 00:00:00' +%s
      {"2024/02/29", "23:59:59.000000", 1709251199, 0},    // date -u -d '2024-02-29 23:59:59' +%s
      {"2024/03/01", "00:00:00.000001", 1709251200, 1},    // date -u -d '2024-03-01 00:00:00' +%s
      {"2026/04/30", "23:59:59.000000", 1777593599, 0},    // date -u -d '2026-04-30 23:59:59' +%s
      {"2026/05/01", "00:00:00.000000", 1777593600, 0},    // date -u -d '2026-05-01 00:00:00' +%s
      {"2025/12/31", "23:59:59.000500", 1767225599, 500},  // date -u -d '2025-12-31 23:59:59' +%s
      {"2026/01/01", "00:00:00.000000", 1767225600, 0},    // date -u -d '2026-01-01 00:00:00' +%s
      {"2000/02/29", "12:00:00.000000", 951825600, 0},     // date -u -d '2000-02-29 12:00:00' +%s
      {"2100/02/28", "23:59:59.000000", 4107542399, 0},    // date -u -d '2100-02-28 23:59:59' +%s
      {"2100/03/01", "00:00:00.000000", 4107542400, 0},    // date -u -d '2100-03-01 00:00:00' +%s
      {"2026/12/13", "08:57:21.000802234", 1797152241,
       802234},  // date -u -d '2026-12-13 08:57:21' +%s
  };
  for (const auto& c : cases) {
    const auto p = parse_socat_time(c.date, c.time);
    ASSERT_TRUE(p.ok()) << c.date << " " << c.time << ": " << *p.error;
    EXPECT_EQ(p.time.time_since_epoch().count(), c.epoch_s * 1'000'000 + c.micros)
        << c.date << " " << c.time;
  }
  // The last second of a leap day and the first of the next day are one second apart.
  const auto a = parse_socat_time("2024/02/29", "23:59:59.000000");
  const auto b = parse_socat_time("2024/03/01", "00:00:00.000000");
  EXPECT_EQ((b.time - a.time).count(), 1'000'000);
}

TEST(SocatTime, SixOrNineFractionDigitsInBothReadings) {
  // socat 1.7.4: microseconds padded to nine digits.
  EXPECT_EQ(parse_socat_time("1970/01/01", "00:00:01.000257820").time.time_since_epoch().count(),
            1'257'820);
  // Six digits are microseconds whatever the option.
  EXPECT_EQ(
      parse_socat_time("1970/01/01", "00:00:01.257820", false).time.time_since_epoch().count(),
      1'257'820);
  EXPECT_EQ(parse_socat_time("1970/01/01", "00:00:01.257820", true).time.time_since_epoch().count(),
            1'257'820);
  // Real nanoseconds: truncated to the microsecond.
  EXPECT_EQ(
      parse_socat_time("1970/01/01", "00:00:01.257820999", false).time.time_since_epoch().count(),
      1'257'820);
  // A leap second is accepted (it reads as the next minute's first second).
  EXPECT_EQ(parse_socat_time("1970/01/01", "00:00:60.000000").time.time_since_epoch().count(),
            60'000'000);
}

TEST(SocatTime, RefusesDaysThatDoNotExistAndBadTimes) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"2023/02/29", "bad date"},  // 2023 is no leap year
      {"2100/02/29", "bad date"},  // nor is 2100 (divisible by 100, not by 400)
      {"2026/04/31", "bad date"}, {"2026/00/10", "bad date"}, {"2026/13/01", "bad date"},
      {"2026/12/00", "bad date"}, {"2026-12-13", "bad date"}, {"26/12/13", "bad date"},
  };
  for (const auto& [date, words] : bad) {
    const auto p = parse_socat_time(date, "08:57:21.000802234");
    ASSERT_FALSE(p.ok()) << date;
    EXPECT_NE(p.error->find(words), std::string::npos) << date << ": " << *p.error;
    EXPECT_NE(p.error->find(date), std::string::npos) << *p.error;  // names the text
  }
  for (const char* time :
       {"24:00:00.000000", "08:60:00.000000", "08:57:61.000000", "08:57:21", "8:57:21.000000"}) {
    const auto p = parse_socat_time("2026/12/13", time);
    ASSERT_FALSE(p.ok()) << time;
    EXPECT_NE(p.error->find("bad time"), std::string::npos) << time << ": " << *p.error;
  }
  EXPECT_NE(parse_socat_time("2026/12/13", "08:57:21.0008022").error->find("six or nine"),
            std::string::npos);
  EXPECT_NE(parse_socat_time("2026/12/13", "08:57:21.123456789").error->find("nanoseconds"),
            std::string::npos);
}

TEST(SocatTime, BlockHeader) {
  const auto p =
      parse_socat_block_header("< 2026/12/13 08:57:21.000802234  length=37 from=40 to=76");
  ASSERT_TRUE(p.ok()) << *p.error;
  EXPECT_EQ(p.header.marker, '<');
  EXPECT_EQ(p.header.time.time_since_epoch().count(),
            1797152241LL * 1'000'000 + 802234);  // as above
  EXPECT_EQ(p.header.length, 37);
  EXPECT_EQ(p.header.from, 40);
  EXPECT_EQ(p.header.to, 76);
  EXPECT_NE(parse_socat_block_header("> 2026/12/13 08:57:21.000802234  length=37 from=0 to=37")
                .error->find("inconsistent"),
            std::string::npos);
  EXPECT_NE(parse_socat_block_header("x 2026/12/13 08:57:21.000802234  length=1 from=0 to=0")
                .error->find("block header"),
            std::string::npos);
  EXPECT_FALSE(parse_socat_block_header("").ok());
}

TEST(CaptureSocat, RejectsBrokenTranscriptsWithTheLine) {
  const std::string head = "> 2026/12/13 08:57:21.000802234  length=2 from=0 to=1\n";
  const std::vector<BadCase> cases = {
      {"hello\n", 1, "block header"},
      {"> 2026/12/13 08:57:21.000802234 length=2\n", 1, "block header"},
      {"> 2026/13/13 08:57:21.000802234  length=2 from=0 to=1\n", 1, "bad date"},
      {"> 2026/12/13 08:57:21.123456789  length=2 from=0 to=1\n", 1, "nanoseconds"},
      {"> 2026/12/13 08:57:21.000802234  length=2 from=0 to=5\n", 1, "inconsistent"},
      {head + " 41 42                                            AB\n", 2, "not closed"},
      {head + " 41                                               A\n--\n", 3, "length=2"},
      {head + " 41 42 43                                         ABC\n--\n", 2, "more bytes"},
      {head + "41 42\n--\n", 2, "hex-dump"},
      {head + " 41 42                                            AB\n--\n"
              "> 2026/12/13 08:57:21.000902234  length=1 from=5 to=5\n 41                          "
              "                     A\n--\n",
       4, "bytes missing"},
      {head + " 41 42                                            AB\n--\n"
              "< 2026/12/13 08:57:20.000902234  length=1 from=0 to=0\n 41                          "
              "                     A\n--\n",
       4, "backwards"},
      {head + " 41 42                                            AB\n--\n"
              "< 9026/12/13 08:57:20.000902234  length=1 from=0 to=0\n 41                          "
              "                     A\n--\n",
       4, "spans"},
  };
  expect_errors(cases, [](std::string_view text) { return parse_socat_transcript(text); });
}

}  // namespace
}  // namespace gazed::drivers

namespace gazed::drivers {
namespace {

TEST(Capture, ALineThatIsOnlyAHashIsAComment) {
  // Found by capture_fuzz: "#" alone made the event check read past the line's end.
  const auto p = parse_capture("# gazecap 1\n#\n0.000100 val rx \"x\"\n#\n");
  ASSERT_TRUE(p.ok()) << p.error->message;
  EXPECT_EQ(p.capture.records.size(), 1u);
  EXPECT_TRUE(p.capture.events.empty());
}

}  // namespace
}  // namespace gazed::drivers
