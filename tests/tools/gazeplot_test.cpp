// gazeplot (tools/gazeplot, docs/figures.md): every figure's script has a title, axis labels
// and a legend; the figures name only columns the record has; the PID lead measured by
// cross-correlation on a signal whose lead is known; and the program's errors (a missing
// column, an empty record, no gnuplot: exit 2, one line) and NaN rows skipped and counted.
#include "gazed/plot/plot.hpp"
#include "gazed/sim/run_record.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace {

using namespace gazed::plot;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct CliResult {
  int status = -1;
  std::string err;
};

CliResult run(const std::string& args) {
  const std::string err = testing::TempDir() + "gazeplot_err.txt";
  const std::string cmd = std::string(GAZEPLOT_PATH) + " " + args + " >/dev/null 2>" + err;
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

/// A record with the recorder's header and rows of a sine on every numeric column.
std::string sine_record(int rows, int nan_rows) {
  std::string csv = gazed::sim::record_csv_header();
  const std::size_t fields = static_cast<std::size_t>(std::count(csv.begin(), csv.end(), ','));
  for (int i = 0; i < rows; ++i) {
    const double t = 0.04 * i;
    char v[32];
    std::snprintf(v, sizeof v, "%.5f", std::sin(t));
    std::string line =
        std::to_string(t) + "," + std::to_string(t) + ",sample,stabilizing,differencing,ok";
    for (std::size_t f = 6; f < fields; ++f) line += std::string(",") + (i < nan_rows ? "nan" : v);
    csv += line + ",\n";
  }
  return csv;
}

TEST(Gazeplot, EveryFigureHasATitleAxisLabelsAndALegend) {
  std::string error;
  const auto r = read_record(write("sine.csv", sine_record(200, 0)), error);
  ASSERT_TRUE(r) << error;
  for (const Figure& f : figures()) {
    const auto d = draw(f, {*r}, "out.png", "data.dat", error);
    ASSERT_TRUE(d) << f.name << ": " << error;
    EXPECT_THAT(d->script, HasSubstr("set title \"")) << f.name;
    EXPECT_THAT(d->script, HasSubstr("set xlabel \"")) << f.name;
    EXPECT_THAT(d->script, HasSubstr("set ylabel \"")) << f.name;
    // Every plotted series has a legend entry.
    std::size_t plotted = 0, titled = 0;
    for (std::size_t at = d->script.find(" index "); at != std::string::npos;
         at = d->script.find(" index ", at + 1)) {
      ++plotted;
      const std::size_t end = d->script.find('\n', at);
      titled += d->script.substr(at, end - at).find(" title \"") != std::string::npos ? 1 : 0;
    }
    EXPECT_GT(plotted, 0u) << f.name;
    EXPECT_EQ(titled, plotted) << f.name;
  }
}

TEST(Gazeplot, FiguresNameOnlyTheRecordersColumns) {
  const std::string header = "," + gazed::sim::record_csv_header();
  for (const Figure& f : figures())
    for (const Panel& p : f.panels)
      for (const Series& s : p.series) {
        EXPECT_THAT(header, HasSubstr("," + s.x + ",")) << f.name;
        EXPECT_THAT(header, HasSubstr("," + s.y + ",")) << f.name;
      }
  for (int n = 5; n <= 16; ++n) EXPECT_NE(find_figure("tr394-" + std::to_string(n)), nullptr) << n;
}

TEST(Gazeplot, LeadByCrossCorrelationOfAKnownShift) {
  // lead(t) = sin(w (t + 0.120)): it leads sin(w t) by 120 ms; sampled every 38.5 ms.
  std::vector<double> t, a, b;
  const double w = 2 * std::numbers::pi / 10.9;
  for (int i = 0; i < 1000; ++i) {
    t.push_back(0.0385 * i);
    a.push_back(std::sin(w * (t.back() + 0.120)));
    b.push_back(std::sin(w * t.back()));
  }
  const auto l = lead_of(t, a, b);
  ASSERT_TRUE(l);
  EXPECT_NEAR(l->lead_s, 0.120, 0.002);
  EXPECT_GT(l->correlation, 0.999);
  const auto back = lead_of(t, b, a);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->lead_s, -0.120, 0.002);
}

TEST(Gazeplot, MissingColumnEmptyRecordOrNoGnuplotIsExitTwo) {
  const std::string out = testing::TempDir() + "x.png";
  const std::string no_col = write("nocol.csv", "t_s,method\n0.1,differencing\n0.2,differencing\n");
  CliResult r = run(no_col + " --figure tr394-11 --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("no column 'rate_left_dps'"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run(write("empty.csv", gazed::sim::record_csv_header()) + " --figure tr394-11 --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("no rows"));
  const std::string sine = write("sine2.csv", sine_record(50, 0));
  r = run(sine + " --figure tr394-11 --out " + out + " --gnuplot /nonexistent/gnuplot");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("gnuplot-nox"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run(sine + " --figure no-such --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("no figure 'no-such'"));
}

TEST(Gazeplot, NanRowsAreSkippedAndCounted) {
  const std::string out = testing::TempDir() + "nan.png";
  fs::remove(out);
  const CliResult r = run(write("nan.csv", sine_record(60, 7)) + " --figure tr394-11 --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("skipped 7 row(s) with NaN"));
  ASSERT_TRUE(fs::exists(out));
  std::ifstream png(out, std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

}  // namespace
