// robotalk (shared/PROTOCOLS.md "robotalk"): every rejection rule, the start-up and
// after-error discards, resynchronisation after garbage, corrupted frames and chunking.
#include "gazed/drivers/robotalk.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

namespace gazed::drivers {
namespace {

/// Feeds a whole stream; returns the frames.
std::vector<ValSample> decode(RobotalkDecoder& d, std::string_view bytes) {
  std::vector<ValSample> out;
  d.feed(bytes, [&out](const ValSample& s) { out.push_back(s); });
  return out;
}

/// A decoder that has already seen its first LF (so the next line is read).
RobotalkDecoder synced() {
  RobotalkDecoder d;
  d.push('\n');
  return d;
}

ValSample compound(double x, double y, double z, double o, double a, double t) {
  return ValSample{ValSample::Kind::compound, {x, y, z, o, a, t}};
}

void expect_values(const ValSample& s, const std::array<double, 6>& v) {
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(s.values[i], v[i]) << "field " << i;
}

TEST(RobotalkDecoder, ReadsTheExperimentPoseOfTR394) {
  auto d = synced();
  const auto frames = decode(d, "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].kind, ValSample::Kind::compound);
  expect_values(frames[0], {1300.0, -98.0, 780.0, -6.4, -90.0, 0.0});
  EXPECT_EQ(d.frames(), 1U);
  EXPECT_EQ(d.rejections().total(), 0U);
}

TEST(RobotalkDecoder, ReportsEachFrameLengthOnTheWireTerminatorIncluded) {
  // The host dates a sample by its frame's wire time: the bytes as received, whatever their
  // spelling (VAL's one decimal, more decimals, runs of blanks, a bare LF).
  RobotalkDecoder d = synced();
  for (const std::string line :
       {"C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n", "C 1300.0000 -98.0 780.0 -6.4 -90.0 0.0\r\n",
        "C  1300.0   -98.0 780.0 -6.4 -90.0 0.0\r\n", "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\n"}) {
    std::size_t frames = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (!d.push(line[i])) continue;
      ++frames;
      EXPECT_EQ(i, line.size() - 1) << "the frame ends at its LF";
      EXPECT_EQ(d.last_frame_bytes(), line.size()) << line;
    }
    EXPECT_EQ(frames, 1u) << line;
  }
  // 37 bytes: the frame of TR394's experiment pose as VAL prints it.
  EXPECT_EQ(std::string("C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n").size(), 37u);
}

TEST(RobotalkDecoder, ReadsPrecisionPointsAndUntaggedLinesAsCompound) {
  auto d = synced();
  const auto frames = decode(d, "P 10.5 -20.25 30 0 90.0 -180\r\n650 190.13 975 90 -90 0\r\n");
  ASSERT_EQ(frames.size(), 2U);
  EXPECT_EQ(frames[0].kind, ValSample::Kind::precision);
  expect_values(frames[0], {10.5, -20.25, 30.0, 0.0, 90.0, -180.0});
  EXPECT_EQ(frames[1].kind, ValSample::Kind::compound);
  expect_values(frames[1], {650.0, 190.13, 975.0, 90.0, -90.0, 0.0});
}

TEST(RobotalkDecoder, AcceptsPlusSignsAnyDecimalsTabsRunsOfBlanksAndBareLf) {
  auto d = synced();
  const auto frames = decode(d, "C\t+1300.0000  -98.1234\t\t780 -6.4000 -90.0 +0.0001\n  P 1 2 3 4 5 6  \n");
  ASSERT_EQ(frames.size(), 2U);
  expect_values(frames[0], {1300.0, -98.1234, 780.0, -6.4, -90.0, 0.0001});
  expect_values(frames[1], {1, 2, 3, 4, 5, 6});
}

TEST(RobotalkDecoder, DiscardsBytesBeforeTheFirstLf) {
  RobotalkDecoder d;
  // Joined in the middle of a frame: its tail looks like an untagged line of six numbers, but
  // it must not be taken for one.
  const auto frames = decode(d, "8.0 780.0 -6.4 -90.0 0.0 1.0\r\nC 1 2 3 4 5 6\r\n");
  ASSERT_EQ(frames.size(), 1U);
  expect_values(frames[0], {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(d.skipped_bytes(), 30U);
  EXPECT_EQ(d.rejections().total(), 0U);

  d.restart();  // the line was reopened: the same again
  EXPECT_TRUE(decode(d, "1 2 3 4 5 6\r\n").empty());
  EXPECT_EQ(decode(d, "1 2 3 4 5 6\r\n").size(), 1U);
}

struct RejectCase {
  std::string line;  // without terminator
  ValLineReject reason;
};

TEST(RobotalkDecoder, EveryRejectionRuleIsCountedUnderItsReason) {
  const std::string pad96 = "C 1 2 3 4 5 6" + std::string(96 - 13, ' ');  // 96 bytes: accepted
  ASSERT_EQ(pad96.size(), 96U);
  const std::vector<RejectCase> cases = {
      {pad96 + " ", ValLineReject::too_long},
      {std::string(300, '1'), ValLineReject::too_long},
      {"C 1 2 3 4 5", ValLineReject::field_count},
      {"C 1 2 3 4 5 6 7", ValLineReject::field_count},
      {"1 2 3 4 5", ValLineReject::field_count},
      {"1 2 3 4 5 6 7", ValLineReject::field_count},
      {"", ValLineReject::field_count},
      {"C", ValLineReject::field_count},
      {"X 1 2 3 4 5 6", ValLineReject::field_count},  // not a tag: seven untagged fields
      {"C1300.0 -98.0 780.0 -6.4 -90.0 0.0", ValLineReject::not_a_number},  // tag glued on
      {"C 1e3 2 3 4 5 6", ValLineReject::not_a_number},
      {"C 1 2 3 4 5 nan", ValLineReject::not_a_number},
      {"C 1 2 inf 4 5 6", ValLineReject::not_a_number},
      {"C 1 2 3 4,5 5 6", ValLineReject::not_a_number},
      {"C 1 2 3 4 5 0x6", ValLineReject::not_a_number},
      {"c 1 2 3 4 5 6", ValLineReject::field_count},  // tags are upper case
      {"C 3000.0001 0 0 0 0 0", ValLineReject::position_range},
      {"C 0 -3000.1 0 0 0 0", ValLineReject::position_range},
      {"0 0 3001 0 0 0", ValLineReject::position_range},
      {"C 0 0 0 360.01 0 0", ValLineReject::angle_range},
      {"C 0 0 0 0 -361 0", ValLineReject::angle_range},
      {"C 0 0 0 0 0 720", ValLineReject::angle_range},
      {"P 0 0 0 0 0 -360.5", ValLineReject::angle_range},
      {"P 3000 0 0 0 0 0", ValLineReject::angle_range},  // joints are angles, not mm
      {"C 1 2 3 4 5 6\r", ValLineReject::not_a_number},     // CR CR LF: the inner CR is data
  };
  for (const auto& c : cases) {
    auto d = synced();
    const auto frames = decode(d, c.line + "\r\n" + "C 1 2 3 4 5 6\r\n");
    // The bad line is dropped and counted, and the next line is read normally.
    ASSERT_EQ(frames.size(), 1U) << c.line;
    expect_values(frames[0], {1, 2, 3, 4, 5, 6});
    EXPECT_EQ(d.rejections()[c.reason], 1U) << '"' << c.line << "\" expected " << name(c.reason);
    EXPECT_EQ(d.rejections().total(), 1U) << c.line;
  }
  // The boundaries themselves are accepted.
  auto d = synced();
  const auto frames = decode(d, pad96 + "\r\n" + "C 3000 -3000.0 3000 360 -360 360.0\r\nP -360 360 0 0 0 0\n");
  ASSERT_EQ(frames.size(), 3U);
  expect_values(frames[1], {3000, -3000, 3000, 360, -360, 360});
  EXPECT_EQ(d.rejections().total(), 0U);
}

TEST(RobotalkDecoder, AnOverlongLineIsDiscardedUpToTheNextLf) {
  auto d = synced();
  // 200 bytes that would parse as numbers if cut anywhere: nothing of them may come through.
  std::string junk;
  for (int i = 0; i < 40; ++i) junk += " 1.0 ";
  const auto frames = decode(d, junk + "\r\nC 1 2 3 4 5 6\r\n");
  ASSERT_EQ(frames.size(), 1U);
  expect_values(frames[0], {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(d.rejections()[ValLineReject::too_long], 1U);
  EXPECT_EQ(d.rejections().total(), 1U);
}

TEST(RobotalkDecoder, MemoryIsBoundedWhateverTheInput) {
  auto d = synced();
  const std::string flood(1 << 20, '7');  // a megabyte without a terminator
  EXPECT_TRUE(decode(d, flood).empty());
  EXPECT_EQ(d.rejections()[ValLineReject::too_long], 1U);
  EXPECT_EQ(decode(d, "\nC 1 2 3 4 5 6\n").size(), 1U);
  static_assert(sizeof(RobotalkDecoder) < 512, "the decoder holds one line, not the stream");
}

// ---------------------------------------------------------------------------------------------
// Encoder

TEST(EncodeRobotalk, WritesVALsOneDecimalFormat) {
  const auto line = encode_robotalk(compound(1300.0, -98.0, 780.0, -6.4, -90.0, 0.0));
  ASSERT_TRUE(line.has_value());
  EXPECT_EQ(line->view(), "C 1300.0 -98.0 780.0 -6.4 -90.0 0.0\r\n");
  const auto four = encode_robotalk(ValSample{ValSample::Kind::precision, {1, -2.5, 3.25, 0, 0, -0.00004}}, 4);
  ASSERT_TRUE(four.has_value());
  EXPECT_EQ(four->view(), "P 1.0000 -2.5000 3.2500 0.0000 0.0000 0.0000\r\n");
  EXPECT_EQ(encode_robotalk(compound(1, 2, 3, 4, 5, 6), 0)->view(), "C 1 2 3 4 5 6\r\n");
}

TEST(EncodeRobotalk, RefusesWhatTheDecoderWouldReject) {
  EXPECT_FALSE(encode_robotalk(compound(3000.5, 0, 0, 0, 0, 0)).has_value());
  EXPECT_FALSE(encode_robotalk(compound(0, 0, 0, 0, 361, 0)).has_value());
  EXPECT_FALSE(encode_robotalk(compound(0, 0, 0, 0, 0, std::nan(""))).has_value());
  EXPECT_FALSE(encode_robotalk(compound(0, HUGE_VAL, 0, 0, 0, 0)).has_value());
  EXPECT_FALSE(encode_robotalk(compound(0, 0, 0, 0, 0, 0), 7).has_value());
  EXPECT_FALSE(encode_robotalk(compound(0, 0, 0, 0, 0, 0), -1).has_value());
}

// ---------------------------------------------------------------------------------------------
// Streams: random frames, garbage, corruption, chunking.

ValSample random_sample(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-3000.0, 3000.0), ang(-360.0, 360.0);
  std::bernoulli_distribution precision(0.25);
  ValSample s;
  s.kind = precision(rng) ? ValSample::Kind::precision : ValSample::Kind::compound;
  for (std::size_t i = 0; i < 6; ++i) {
    s.values[i] = (s.kind == ValSample::Kind::compound && i < 3) ? pos(rng) : ang(rng);
  }
  return s;
}

/// An independent reading of one line (no terminator) by the rules of PROTOCOLS.md, written
/// with other tools than the decoder's: std::string searches for the grammar, strtod in the
/// "C" locale for the values, ranges by hand.
std::optional<ValSample> reference_parse(const std::string& line) {
  if (line.size() > 96) return std::nullopt;
  std::vector<std::string> fields;
  for (std::size_t pos = line.find_first_not_of(" \t"); pos != std::string::npos;) {
    const std::size_t end = line.find_first_of(" \t", pos);
    fields.push_back(line.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    pos = end == std::string::npos ? end : line.find_first_not_of(" \t", end);
  }
  ValSample s;
  std::size_t first = 0;
  if (!fields.empty() && (fields[0] == "C" || fields[0] == "P")) {
    s.kind = fields[0] == "P" ? ValSample::Kind::precision : ValSample::Kind::compound;
    first = 1;
  }
  if (fields.size() != first + 6) return std::nullopt;
  for (std::size_t i = 0; i < 6; ++i) {
    const std::string& f = fields[first + i];
    const std::string body = (!f.empty() && (f[0] == '+' || f[0] == '-')) ? f.substr(1) : f;
    if (body.find_first_not_of("0123456789.") != std::string::npos) return std::nullopt;
    if (std::count(body.begin(), body.end(), '.') > 1) return std::nullopt;
    if (body.find_first_of("0123456789") == std::string::npos) return std::nullopt;
    char* end = nullptr;
    s.values[i] = std::strtod(f.c_str(), &end);
    if (end != f.c_str() + f.size() || !std::isfinite(s.values[i])) return std::nullopt;
    const bool position = s.kind == ValSample::Kind::compound && i < 3;
    if (std::fabs(s.values[i]) > (position ? 3000.0 : 360.0)) return std::nullopt;
  }
  return s;
}

/// What the stream should decode to, line by line, from the reference reading.
struct Expected {
  std::vector<ValSample> frames;
  std::size_t rejected = 0;
};
Expected reference_decode(const std::string& stream) {
  Expected e;
  std::size_t pos = stream.find('\n');  // bytes before the first LF are discarded
  if (pos == std::string::npos) return e;
  ++pos;
  while (true) {
    const std::size_t lf = stream.find('\n', pos);
    if (lf == std::string::npos) break;  // an unterminated tail is not a line yet
    std::string line = stream.substr(pos, lf - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (auto s = reference_parse(line)) {
      e.frames.push_back(*s);
    } else {
      ++e.rejected;
    }
    pos = lf + 1;
  }
  return e;
}

bool same(const ValSample& a, const ValSample& b) { return a.kind == b.kind && a.values == b.values; }

/// A sample as the reference reads its one-decimal line back.
ValSample as_read(const ValSample& s) {
  const std::string text(encode_robotalk(s)->view());
  return *reference_parse(text.substr(0, text.size() - 2));
}

TEST(RobotalkStream, ResynchronisesAfterGarbageBursts) {
  std::mt19937 rng(20240613);
  std::uniform_int_distribution<int> byte(0, 255), length(1, 400);
  for (int round = 0; round < 200; ++round) {
    std::string stream = "\n";
    std::vector<ValSample> sent;
    for (int i = 0; i < 3; ++i) {
      sent.push_back(random_sample(rng));
      stream += encode_robotalk(sent.back())->view();
    }
    std::string garbage;
    const int n = length(rng);
    for (int i = 0; i < n; ++i) garbage += static_cast<char>(byte(rng));
    stream += garbage;
    // The frame right after the garbage shares its line; the garbage may even end in a valid
    // frame. The three after that must come through whatever the garbage was.
    stream += encode_robotalk(random_sample(rng))->view();
    std::vector<ValSample> after;
    for (int i = 0; i < 3; ++i) {
      after.push_back(random_sample(rng));
      stream += encode_robotalk(after.back())->view();
    }
    RobotalkDecoder d;
    const auto frames = decode(d, stream);
    ASSERT_GE(frames.size(), 6U);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(same(frames[i], as_read(sent[i])));
      EXPECT_TRUE(same(frames[frames.size() - 3 + i], as_read(after[i])));
    }
    // And exactly what the independent reading says, frame for frame and in the count of drops.
    const auto expected = reference_decode(stream);
    ASSERT_EQ(frames.size(), expected.frames.size()) << "round " << round;
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(same(frames[i], expected.frames[i]));
    EXPECT_EQ(d.rejections().total(), expected.rejected) << "round " << round;
  }
}

TEST(RobotalkStream, TenPercentCorruptedFramesNeverPassAWrongValueUnlessTheLineIsStillValid) {
  ASSERT_NE(std::setlocale(LC_NUMERIC, "C"), nullptr);  // strtod of the reference reads '.'
  std::mt19937 rng(394);
  std::bernoulli_distribution corrupt(0.10);
  const int kFrames = 5000;
  std::string stream = "\n";
  std::vector<ValSample> sent;           // the values as encoded (read back by the reference)
  std::vector<bool> corrupted;
  for (int i = 0; i < kFrames; ++i) {
    const auto line = encode_robotalk(random_sample(rng), i % 5 == 0 ? 4 : 1);
    std::string text(line->view());
    sent.push_back(*reference_parse(text.substr(0, text.size() - 2)));
    const bool flip = corrupt(rng);
    corrupted.push_back(flip);
    if (flip) {
      std::uniform_int_distribution<std::size_t> where(0, text.size() - 1);
      std::uniform_int_distribution<int> bit(0, 7);
      const std::size_t at = where(rng);
      text[at] = static_cast<char>(static_cast<unsigned char>(text[at]) ^ (1U << static_cast<unsigned>(bit(rng))));
    }
    stream += text;
  }
  RobotalkDecoder d;
  const auto frames = decode(d, stream);
  const auto expected = reference_decode(stream);

  // Frame for frame what the independent reading accepts, and the same number of drops.
  ASSERT_EQ(frames.size(), expected.frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) ASSERT_TRUE(same(frames[i], expected.frames[i])) << i;
  EXPECT_EQ(d.rejections().total(), expected.rejected);

  // Every frame passed on is either a frame as sent, or a corrupted line that is still a
  // valid frame (a flipped digit, say): count those and check they come from corruption.
  std::size_t matched = 0, valid_corruptions = 0, flips = 0;
  for (bool c : corrupted) flips += c ? 1U : 0U;
  std::size_t k = 0;  // walks the sent frames in order
  for (const auto& f : frames) {
    // f is one of the next few frames as sent (frames in between were lost to corruption),
    // or else the still-valid corruption of one of them.
    std::size_t j = k;
    while (j < sent.size() && j < k + 3 && !same(sent[j], f)) ++j;
    if (j < sent.size() && same(sent[j], f)) {
      ++matched;
    } else {
      j = k;
      while (j < sent.size() && j < k + 3 && !corrupted[j]) ++j;
      ASSERT_TRUE(j < sent.size() && corrupted[j]) << "a frame that was never sent, from intact lines";
      ++valid_corruptions;
    }
    k = j + 1;
  }
  // Every intact frame whose neighbours kept their LFs comes through: at least the sent frames
  // minus the corrupted ones and the intact ones a corrupted LF merged into them.
  EXPECT_GE(matched + 2 * flips, static_cast<std::size_t>(kFrames));
  EXPECT_GT(flips, 400U);
  EXPECT_LT(flips, 600U);
  EXPECT_GT(valid_corruptions, 0U);     // some flips give valid frames (digits, CR -> tab)
  EXPECT_LT(valid_corruptions, flips);  // most do not
  RecordProperty("flips", static_cast<int>(flips));
  RecordProperty("valid_corruptions", static_cast<int>(valid_corruptions));
}

TEST(RobotalkStream, TheSameFramesWhateverTheChunkBoundaries) {
  std::mt19937 rng(259);
  std::string stream = "garbage before the first LF 1 2 3\n";
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 500; ++i) {
    stream += encode_robotalk(random_sample(rng), i % 3)->view();
    if (i % 50 == 7) {
      for (int j = 0; j < 30; ++j) stream += static_cast<char>(byte(rng));
    }
  }
  RobotalkDecoder whole;
  const auto reference = decode(whole, stream);
  ASSERT_GT(reference.size(), 400U);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_int_distribution<std::size_t> chunk(1, trial < 10 ? 7 : 200);
    RobotalkDecoder d;
    std::vector<ValSample> frames;
    for (std::size_t pos = 0; pos < stream.size();) {
      const std::size_t n = std::min(chunk(rng), stream.size() - pos);
      d.feed(std::string_view(stream).substr(pos, n), [&frames](const ValSample& s) { frames.push_back(s); });
      pos += n;
    }
    ASSERT_EQ(frames.size(), reference.size());
    for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(same(frames[i], reference[i]));
    EXPECT_EQ(d.rejections().counts(), whole.rejections().counts());
    EXPECT_EQ(d.skipped_bytes(), whole.skipped_bytes());
  }
}

TEST(RobotalkStream, EncodeThenDecodeKeepsTheValuesToTheDecimalsWritten) {
  std::mt19937 rng(1988);
  for (int decimals = 0; decimals <= 6; ++decimals) {
    for (int i = 0; i < 300; ++i) {
      const ValSample s = random_sample(rng);
      auto d = synced();
      const auto frames = decode(d, encode_robotalk(s, decimals)->view());
      ASSERT_EQ(frames.size(), 1U);
      EXPECT_EQ(frames[0].kind, s.kind);
      const double half_step = 0.5 * std::pow(10.0, -decimals);
      for (std::size_t k = 0; k < 6; ++k) EXPECT_LE(std::fabs(frames[0].values[k] - s.values[k]), half_step * (1 + 1e-9));
    }
  }
}

}  // namespace
}  // namespace gazed::drivers
