#pragma once
// gazeplot (docs/figures.md): a run's record (sim/loop/run_record.hpp: gazesim --record,
// gazereplay --record) read back, and the figures drawn from it with gnuplot: each of TR394
// 7's figures 5 to 16 and the comparisons docs/figures.md lists. The figures are data (a
// table of panels and series); the gnuplot script is written from them.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace gazed::plot {

// --- The record ----------------------------------------------------------------------------

/// A record as text: its columns by name, each row's fields (empty: not in that row).
struct Record {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  /// The column's index, or nullopt.
  std::optional<std::size_t> column(const std::string& name) const;
  /// The first row's `method` field that is not empty ("" if none).
  std::string method() const;
};

/// Reads a CSV record (a header line, then rows; RFC 4180 quoting); nullopt with `error`
/// ("FILE:LINE: what") when it cannot be read or a row's field count is not the header's.
std::optional<Record> read_record(const std::string& path, std::string& error);

/// A field as a number: nullopt when empty (not in this row); NaN for "nan"; else the value,
/// or nullopt with `bad` set when it is no number.
std::optional<double> number(const std::string& field, bool& bad);

// --- Figures -------------------------------------------------------------------------------

struct Series {
  std::string x, y;   ///< column names
  std::string title;  ///< the legend
  std::string style = "lines";
  bool y2 = false;        ///< on the right axis
  bool optional = false;  ///< drawn only when the record has the column with values (the truth)
};

struct Panel {
  std::string title, xlabel, ylabel, y2label;
  std::vector<Series> series;
  bool zoom = false;   ///< x from 30 to 32 s (TR394 16b), else the record's middle two seconds
  bool log_y = false;  ///< a logarithmic y axis (errors that differ by orders of magnitude)
};

struct Figure {
  std::string name;
  std::string what;   ///< one line for --list
  std::string title;  ///< the figure's title; "%m" is replaced by the record's method
  std::vector<Panel> panels;
  bool every_record = false;  ///< one series per record given (methods side by side)
};

/// Every figure, in --all order.
const std::vector<Figure>& figures();
const Figure* find_figure(const std::string& name);

/// What drawing a figure needs and found: its data blocks and its gnuplot commands.
struct Drawn {
  std::string script;           ///< gnuplot commands (data referenced as `data_path`)
  std::string data;             ///< blocks separated by two blank lines, one per series drawn
  std::size_t skipped_nan = 0;  ///< rows left out because a value was NaN
};

/// The figure from the records (records[0] unless every_record); nullopt with `error` (exit 2)
/// naming a missing column or a figure with nothing to draw.
/// `width` x `panel_height` pixels per panel (the first panel a third taller for the title).
std::optional<Drawn> draw(const Figure& figure, const std::vector<Record>& records,
                          const std::string& out_png, const std::string& data_path,
                          std::string& error, int width = 960, int panel_height = 300);

// --- Analysis (--analyse) ------------------------------------------------------------------

/// How far `lead` leads `ref` (s, > 0: lead(t) looks like ref(t + L)), by the largest
/// normalized cross-correlation of the two resampled at 1 ms over their common span, lags up
/// to max_lag_s, refined by a parabola through the peak; nullopt with fewer than 8 points.
struct Lead {
  double lead_s = 0;
  double correlation = 0;
};
std::optional<Lead> lead_of(const std::vector<double>& t, const std::vector<double>& lead,
                            const std::vector<double>& ref, double max_lag_s = 1.0);

/// The lines --analyse prints for a record (docs/figures.md quotes them).
std::string analyse(const Record& record);

}  // namespace gazed::plot
