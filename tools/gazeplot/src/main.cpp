// gazeplot RECORD...: a run's record (gazesim --record, gazereplay --record) drawn with
// gnuplot (docs/figures.md).
//
//   gazeplot r.csv --figure tr394-16 --out fig16.png    one figure
//   gazeplot r.csv --all --out-dir figs/                 every figure, one PNG each
//   gazeplot p.csv d.csv j.csv --figure methods --out m.png   one record per method
//   gazeplot r.csv --analyse                             the numbers docs/figures.md quotes
//   gazeplot --list                                      the figures
//
// Exit 0; 2 for a usage error, an unreadable or empty record, a missing column, a figure with
// nothing to draw, or no gnuplot; 1 when gnuplot fails.

#include "gazed/plot/plot.hpp"

#include "gazed/common/cli.hpp"

#include <CLI/CLI.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace gazed::plot;

/// The gnuplot to run: PATH as given, or the name looked up on $PATH; empty when there is none.
std::string find_gnuplot(const std::string& given) {
  if (given.find('/') != std::string::npos) return ::access(given.c_str(), X_OK) == 0 ? given : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path p = fs::path(dirs.substr(start, end - start)) / given;
    if (!p.parent_path().empty() && ::access(p.c_str(), X_OK) == 0) return p.string();
    start = end + 1;
  }
  return "";
}

int run_gnuplot(const std::string& gnuplot, const std::string& script) {
  std::vector<char*> argv{const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script.c_str()),
                          nullptr};
  pid_t pid = 0;
  if (::posix_spawn(&pid, gnuplot.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "gazeplot: a run's record (gazesim --record, gazereplay --record) drawn with gnuplot"};
  std::vector<std::string> paths;
  std::string figure_name, out, out_dir, gnuplot = "gnuplot";
  bool all = false, list = false, analyse_flag = false;
  int width = 960, panel_height = 300;
  cli.add_option("record", paths, "record CSV file(s); several for --figure methods");
  cli.add_option("--figure", figure_name, "the figure to draw (--list names them)");
  cli.add_option("--out", out, "the PNG to write (with --figure)");
  cli.add_flag("--all", all, "every figure, DIR/NAME.png each (with --out-dir)");
  cli.add_option("--out-dir", out_dir, "where --all writes");
  cli.add_flag("--list", list, "the figures and what each shows");
  cli.add_flag("--analyse", analyse_flag,
               "print the record's measured numbers (send share, PID lead by cross-correlation, "
               "gaze error)");
  cli.add_option("--gnuplot", gnuplot, "the gnuplot program")->capture_default_str();
  cli.add_option("--width", width, "pixels")
      ->check(gazed::cli::whole(200, 4000))
      ->capture_default_str();
  cli.add_option("--panel-height", panel_height, "pixels per panel")
      ->check(gazed::cli::whole(100, 3000))
      ->capture_default_str();
  // The one rule for bad command lines (common/cli, docs/command-lines.md).
  if (const int rc = gazed::cli::parse(cli, argc, argv); rc >= 0) return rc;
  if (list) {
    for (const Figure& f : figures()) std::printf("%-12s %s\n", f.name.c_str(), f.what.c_str());
    return 0;
  }
  const auto usage = [](const std::string& what) {
    return gazed::cli::usage_error("gazeplot", what);
  };
  if (paths.empty())
    return usage("give a record (gazesim --record FILE, gazereplay --record FILE)");
  std::vector<Record> records;
  for (const auto& p : paths) {
    std::string error;
    auto r = read_record(p, error);
    if (!r) return usage(error);
    if (r->rows.empty()) return usage(p + ": the record has no rows");
    if (!r->column("t_s")) return usage(p + ": no column 't_s': not a record");
    records.push_back(std::move(*r));
  }
  if (analyse_flag) {
    for (const Record& r : records) std::cout << analyse(r);
    if (figure_name.empty() && !all) return 0;
  }
  std::vector<const Figure*> to_draw;
  std::vector<std::string> pngs;
  if (all) {
    if (out_dir.empty() || !figure_name.empty() || !out.empty())
      return usage("--all takes --out-dir DIR, not --figure or --out");
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) return usage(out_dir + ": " + ec.message());
    for (const Figure& f : figures()) {
      to_draw.push_back(&f);
      pngs.push_back((fs::path(out_dir) / (f.name + ".png")).string());
    }
  } else {
    if (figure_name.empty() || out.empty())
      return usage("give --figure NAME --out FILE.png, or --all --out-dir DIR");
    const Figure* f = find_figure(figure_name);
    if (!f) return usage("no figure '" + figure_name + "' (gazeplot --list)");
    to_draw.push_back(f);
    pngs.push_back(out);
  }
  const std::string gp = find_gnuplot(gnuplot);
  if (gp.empty())
    return usage(
        "gnuplot '" + gnuplot +
        "' not found: install Debian's gnuplot-nox (scripts/install-deps) or give --gnuplot PATH");

  std::string tmpl = (fs::temp_directory_path() / "gazeplot.XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) {
    std::cerr << "gazeplot: cannot make a scratch folder in " << fs::temp_directory_path() << "\n";
    return 1;
  }
  const fs::path scratch(tmpl);
  std::string script;
  int failures = 0;
  for (std::size_t i = 0; i < to_draw.size(); ++i) {
    const Figure& f = *to_draw[i];
    const std::string data = (scratch / (f.name + ".dat")).string();
    std::string error;
    const auto d = draw(f, records, pngs[i], data, error, width, panel_height);
    if (!d) {
      // --all: a figure the record has nothing for (a method's figure, a single record) is left
      // out and said; a missing column is an error either way.
      if (all && error.find("no rows with") != std::string::npos) {
        std::cerr << "gazeplot: " << f.name << " left out: " << error << "\n";
        continue;
      }
      std::cerr << "gazeplot: " << error << "\n";
      fs::remove_all(scratch);
      return 2;
    }
    if (d->skipped_nan > 0)
      std::cerr << "gazeplot: " << f.name << ": skipped " << d->skipped_nan
                << " row(s) with NaN in a plotted column\n";
    std::ofstream(data) << d->data;
    script += d->script;
    std::printf("%s\n", pngs[i].c_str());
  }
  const std::string script_path = (scratch / "figures.gp").string();
  std::ofstream(script_path) << script;
  const int rc = run_gnuplot(gp, script_path);
  fs::remove_all(scratch);
  if (rc != 0) {
    std::cerr << "gazeplot: " << gp << " failed (exit " << rc << ")\n";
    ++failures;
  }
  return failures ? 1 : 0;
}
