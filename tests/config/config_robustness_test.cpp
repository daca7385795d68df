// Whatever the bytes, the loader answers with a Config or with errors, never both, never
// neither, never an exception: random edits of the default file with a fixed seed.

#include "gazed/config/load.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace gazed::config {
namespace {

std::string default_file() {
  std::ifstream in(std::string(GAZED_SOURCE_DIR) + "/config/gazed.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ConfigRobustness, RandomEditsGiveAConfigOrPlacedErrors) {
  const std::string base = default_file();
  ASSERT_FALSE(base.empty());
  std::mt19937_64 rng(20240611);
  const std::string alphabet = " \t\n:-[]{},#\"'&*!|>%@`0123456789.eE+xyzabc\x01\xff";
  int refused = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[rng() % alphabet.size()]; break;               // replace
        case 1: text.insert(pos, 1, alphabet[rng() % alphabet.size()]); break;      // insert
        default: text.erase(pos, std::min<std::size_t>(1 + rng() % 8, text.size() - pos)); break;
      }
    }
    const auto lines = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
    LoadResult r;
    ASSERT_NO_THROW(r = parse_config(text, "fuzzed.yaml", "/etc/gazed")) << text;
    EXPECT_NE(r.ok(), !r.errors.empty()) << text;
    for (const Error& e : r.errors) {
      EXPECT_FALSE(e.message.empty());
      EXPECT_GE(e.line, 0);
      EXPECT_LE(e.line, lines + 1) << format(e);
    }
    if (!r.ok()) ++refused;
  }
  EXPECT_GT(refused, 300);  // the edits do break files
}

TEST(ConfigRobustness, OddNodesAreErrorsWithALine) {
  for (const std::string& text : {std::string("val: &a {baud: *a}\n"),     // an alias of its own map
                                  std::string("? [a, b]\n: 1\n"),          // a list as a key
                                  std::string("val: !!binary aGVsbG8=\n"),  // a scalar for a section
                                  std::string(200, '[') + std::string(200, ']'),  // nested lists as root
                                  std::string("<<: {log: {level: info}}\n")}) {  // merge keys: unsupported
    LoadResult r;
    ASSERT_NO_THROW(r = parse_config(text, "odd.yaml"));
    EXPECT_FALSE(r.ok()) << text;
    ASSERT_FALSE(r.errors.empty()) << text;
    EXPECT_EQ(r.errors[0].line, 1) << format(r.errors[0]);
  }
  // A UTF-8 byte order mark before the first key is not a key.
  const LoadResult bom = parse_config("\xef\xbb\xbflog: {level: warn}\n", "bom.yaml");
  ASSERT_TRUE(bom.ok()) << ::testing::PrintToString(bom.messages());
  EXPECT_EQ(bom.config->log.level, LogLevel::warn);
}

}  // namespace
}  // namespace gazed::config
