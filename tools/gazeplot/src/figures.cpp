// The figures (docs/figures.md): TR394 7's figures 5 to 16 by number, and the comparisons the
// project adds. Each is a table entry; draw() turns one into gnuplot commands and data.

#include "gazed/plot/plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::plot {

namespace {

constexpr const char* kTime = "time / s";
constexpr const char* kDps = "angular velocity / deg per second";
constexpr const char* kMmS = "velocity / mm per second";

Series s(std::string x, std::string y, std::string title, std::string style = "lines") {
  return Series{std::move(x), std::move(y), std::move(title), std::move(style)};
}
Series truth(Series v) {
  v.optional = true;
  return v;
}
Series right(Series v) {
  v.y2 = true;
  return v;
}

Panel over_time(std::string title, std::string ylabel, std::vector<Series> series) {
  return Panel{std::move(title), kTime, std::move(ylabel), "", std::move(series), false};
}

/// TR394 figure `n` against time: one signal of the record (and its truth when there is one).
Figure tr394(int n, std::string what, std::string ylabel, std::vector<Series> series,
             const char* paper_method) {
  const std::string name = "tr394-" + std::to_string(n);
  return Figure{name,
                what + " (TR394 figure " + std::to_string(n) + ", " + paper_method + ")",
                "TR394 figure " + std::to_string(n) + ": " + what + " (TR394: " + paper_method +
                    "; this record: %m)",
                {over_time("", std::move(ylabel), std::move(series))}};
}

/// TR394 figure `n`: one VAL column against another (`val_` + x, `val_` + y) and the truth's.
Figure against(int n, const std::string& what, std::string xlabel, std::string ylabel,
               const std::string& x, const std::string& y, std::string legend) {
  const std::string num = std::to_string(n);
  return Figure{"tr394-" + num,
                what + " (TR394 figure " + num + ")",
                "TR394 figure " + num + ": " + what + " (%m)",
                {Panel{"",
                       std::move(xlabel),
                       std::move(ylabel),
                       "",
                       {s("val_" + x, "val_" + y, std::move(legend)),
                        truth(s("true_" + x, "true_" + y, "true (simulator)", "dashed"))},
                       false}}};
}

std::vector<Figure> make_figures() {
  std::vector<Figure> f;
  f.push_back(against(5, "robot position in LAB, Z against Y", "Y / mm", "Z / mm", "y_mm", "z_mm",
                      "as VAL reported it"));
  f.push_back(against(6, "robot velocity in LAB, dz/dt against dy/dt", "dy/dt / mm per second",
                      "dz/dt / mm per second", "vy_mm_s", "vz_mm_s",
                      "from VAL's locations (central difference)"));
  const auto vel = [](const std::string& c) {
    return std::vector<Series>{
        s("t_s", "val_v" + c + "_mm_s", "from VAL's locations (central difference)"),
        truth(s("t_s", "true_v" + c + "_mm_s", "true (simulator)", "dashed"))};
  };
  f.push_back(tr394(7, "robot velocity dz/dt", kMmS, vel("z"), "differencing"));
  f.push_back(tr394(8, "velocity for the pitch (tilt) motor BEFORE the PID", kDps,
                    {s("t_s", "rate_tilt_dps", "tilt, the method's rate")}, "differencing"));
  f.push_back(tr394(9, "PID velocity for the pitch (tilt) motor", kDps,
                    {s("t_s", "pid_tilt_dps", "tilt, the PID's output")}, "differencing"));
  f.push_back(tr394(10, "robot velocity dy/dt", kMmS, vel("y"), "differencing"));
  f.push_back(tr394(11, "velocity for the left pan motor BEFORE the PID", kDps,
                    {s("t_s", "rate_left_dps", "left pan, the method's rate")}, "differencing"));
  f.push_back(tr394(12, "PID velocity for the left pan motor", kDps,
                    {s("t_s", "pid_left_dps", "left pan, the PID's output")}, "differencing"));
  f.push_back(tr394(13, "robot velocity dy/dt", kMmS, vel("y"), "Jacobian"));
  f.push_back(tr394(14, "velocity for the left pan motor BEFORE the PID", kDps,
                    {s("t_s", "rate_left_dps", "left pan, the method's rate")}, "Jacobian"));
  f.push_back(tr394(15, "PID velocity for the left pan motor", kDps,
                    {s("t_s", "pid_left_dps", "left pan, the PID's output")}, "Jacobian"));
  const std::vector<Series> overlay{
      right(s("t_s", "val_vy_mm_s", "robot dy/dt (right axis, mm/s)")),
      s("t_s", "rate_left_dps", "left pan BEFORE the PID", "dotted"),
      s("t_s", "pid_left_dps", "left pan PID output", "dashed")};
  f.push_back(Figure{"tr394-16",
                     "overlay of dy/dt, the left pan before and after the PID",
                     "TR394 figure 16a: overlay of the three velocity profiles (%m)",
                     {Panel{"", kTime, kDps, kMmS, overlay, false}}});
  f.push_back(Figure{"tr394-16b",
                     "the overlay's zoom at the 31st second (TR394 figure 16b)",
                     "TR394 figure 16b: the three velocity profiles, zoom (%m)",
                     {Panel{"", kTime, kDps, kMmS, overlay, true}}});
  f.push_back(Figure{
      "gaze-error",
      "gaze error of both cameras against time",
      "Gaze error of both cameras (%m)",
      {over_time("", "gaze error / deg",
                 {s("t_s", "gaze_left_deg", "left, host's view (VAL pose, host's angles)"),
                  s("t_s", "gaze_right_deg", "right, host's view", "dashed"),
                  truth(s("t_s", "true_gaze_left_deg", "left, true (simulator)")),
                  truth(s("t_s", "true_gaze_right_deg", "right, true (simulator)", "dashed"))})}});
  Figure commands{"commands",
                  "the three axes' commands against the aim's rate",
                  "Commands sent against the aim's rate (%m)",
                  {}};
  Figure angles{"angles",
                "the three axes' angles against the aim",
                "The host's angles against the aim (%m)",
                {}};
  for (const std::string axis : {"tilt", "left", "right"}) {
    const std::string name = axis == "tilt" ? "tilt" : axis + " pan";
    commands.panels.push_back(
        over_time(name, kDps,
                  {s("t_s", "aim_rate_" + axis + "_dps", "the aim's rate"),
                   s("t_s", "cmd_" + axis + "_dps", "command in force", "steps")}));
    angles.panels.push_back(over_time(
        name, "angle / deg",
        {s("t_s", "aim_" + axis + "_deg", "the aim at VAL's pose"),
         s("t_s", "angle_" + axis + "_deg", "host's angle (read back, dead reckoned)", "dashed"),
         truth(s("t_s", "true_angle_" + axis + "_deg", "true angle (simulator)", "dotted"))}));
  }
  f.push_back(std::move(commands));
  f.push_back(std::move(angles));
  Figure methods{"methods",
                 "methods side by side: the gaze error of each record given",
                 "Gaze error, one record per method (true where the record has it)",
                 {over_time("", "gaze error / deg",
                            {s("t_s", "true_gaze_left_deg", "left"),
                             s("t_s", "true_gaze_right_deg", "right", "dashed")})}};
  methods.every_record = true;
  methods.panels.front().log_y = true;
  f.push_back(std::move(methods));
  f.push_back(Figure{
      "timeline",
      "a run's timeline: frames, commands, replies, refusals, faults",
      "Timeline: counts so far (%m)",
      {over_time("VAL frames taken, motor commands written, replies read", "count",
                 {s("t_s", "val_frames", "VAL frames taken", "steps"),
                  s("t_s", "motor_commands", "motor commands", "steps"),
                  s("t_s", "motor_replies", "motor replies", "steps")}),
       over_time("frames refused by the gate, lines the codec rejected, controller faults", "count",
                 {s("t_s", "val_refused", "refused (sample gate)", "steps"),
                  s("t_s", "val_rejected", "rejected (codec)", "steps"),
                  s("t_s", "motor_faults", "motor faults", "steps")})}});
  return f;
}

std::string quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string with(const std::string& style) {
  if (style == "dashed") return "with lines lw 1.5 dt 2";
  if (style == "dotted") return "with lines lw 2 dt 3";
  if (style == "steps") return "with steps lw 1.5";
  if (style == "points") return "with points pt 7 ps 0.4";
  return "with lines lw 1.5";
}

void replace_all(std::string& s, const std::string& what, const std::string& by) {
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + by.size()))
    s.replace(at, what.size(), by);
}

struct Points {
  std::vector<std::pair<double, double>> xy;
  double x_min = std::numeric_limits<double>::infinity();
  double x_max = -std::numeric_limits<double>::infinity();
};

/// The series' points of one record; false with `error` for a missing column or a bad number.
bool points(const Record& r, const Series& s, Points& out, std::vector<bool>& nan_rows,
            bool& missing, std::string& error) {
  const auto x = r.column(s.x), y = r.column(s.y);
  missing = !x || !y;
  if (missing) {
    if (!s.optional) error = r.path + ": no column '" + (!x ? s.x : s.y) + "'";
    return s.optional;
  }
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    bool bad = false;
    const auto vx = number(r.rows[i][*x], bad), vy = number(r.rows[i][*y], bad);
    if (bad) {
      error =
          r.path + ":" + std::to_string(i + 2) + ": '" + s.x + "' or '" + s.y + "' is not a number";
      return false;
    }
    if (!vx || !vy) continue;
    if (std::isnan(*vx) || std::isnan(*vy)) {
      nan_rows[i] = true;
      continue;
    }
    out.xy.emplace_back(*vx, *vy);
    out.x_min = std::min(out.x_min, *vx);
    out.x_max = std::max(out.x_max, *vx);
  }
  return true;
}

}  // namespace

const std::vector<Figure>& figures() {
  static const std::vector<Figure> all = make_figures();
  return all;
}

const Figure* find_figure(const std::string& name) {
  for (const Figure& f : figures())
    if (f.name == name) return &f;
  return nullptr;
}

std::optional<Drawn> draw(const Figure& figure, const std::vector<Record>& records,
                          const std::string& out_png, const std::string& data_path,
                          std::string& error, int width, int panel_height) {
  const std::size_t n_records = figure.every_record ? records.size() : 1;
  std::vector<std::vector<bool>> nan_rows;
  for (std::size_t k = 0; k < n_records; ++k) nan_rows.emplace_back(records[k].rows.size(), false);
  Drawn d;
  const int height = panel_height * (4 + 3 * static_cast<int>(figure.panels.size() - 1)) / 3;
  d.script += "reset\nset terminal pngcairo size " + std::to_string(width) + "," +
              std::to_string(height) + " font 'DejaVu Sans,10' noenhanced\nset output " +
              quoted(out_png) + "\nset grid\nset key top right box opaque\n";
  std::string title = figure.title;
  replace_all(title, "%m", records[0].method().empty() ? "?" : records[0].method());
  const bool multi = figure.panels.size() > 1;
  if (multi)
    d.script += "set multiplot layout " + std::to_string(figure.panels.size()) + ",1 title " +
                quoted(title) + "\n";
  std::size_t block = 0;
  for (const Panel& p : figure.panels) {
    std::vector<std::string> plots;
    double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
    bool any_y2 = false;
    for (std::size_t k = 0; k < n_records; ++k) {
      for (const Series& s : p.series) {
        Series use = s;
        if (figure.every_record && !records[k].column(s.y)) {
          // A record without the truth: the host's view of the same camera.
          replace_all(use.y, "true_", "");
          use.title += ", host's view";
        }
        Points pts;
        bool missing = false;
        if (!points(records[k], use, pts, nan_rows[k], missing, error)) {
          error += " (figure " + figure.name + " needs it)";
          return std::nullopt;
        }
        if (pts.xy.empty()) continue;
        for (const auto& [x, y] : pts.xy) {
          char line[64];
          std::snprintf(line, sizeof line, "%.6g %.6g\n", x, y);
          d.data += line;
        }
        d.data += "\n\n";
        x_min = std::min(x_min, pts.x_min);
        x_max = std::max(x_max, pts.x_max);
        any_y2 = any_y2 || use.y2;
        const std::string legend =
            figure.every_record ? records[k].method() + " (" + use.title + ")" : use.title;
        plots.push_back(quoted(data_path) + " index " + std::to_string(block++) + " using 1:2 " +
                        (use.y2 ? "axes x1y2 " : "") + with(use.style) + " title " +
                        quoted(legend));
      }
    }
    if (plots.empty()) {
      std::string cols;
      for (const Series& s : p.series) cols += (cols.empty() ? "" : ", ") + s.y;
      error = records[0].path + ": figure " + figure.name + ": no rows with " + cols;
      return std::nullopt;
    }
    std::string panel_title = multi ? p.title : title;
    if (p.zoom) {
      // TR394 16b: the 31st second; a shorter record is zoomed at its middle.
      const double mid = x_max >= 32.0 ? 31.0 : 0.5 * (x_min + x_max);
      char range[96];
      std::snprintf(range, sizeof range, "set xrange [%.3f:%.3f]\n", mid - 1.0, mid + 1.0);
      d.script += range;
      char at[48];
      std::snprintf(at, sizeof at, " at %.1f s", mid);
      panel_title += at;
    }
    d.script += "set title " + quoted(panel_title) + "\nset xlabel " + quoted(p.xlabel) +
                "\nset ylabel " + quoted(p.ylabel) + "\n";
    if (any_y2)
      d.script += "set y2label " + quoted(p.y2label) + "\nset y2tics\nset ytics nomirror\n";
    else
      d.script += "unset y2label\nunset y2tics\nset ytics mirror\n";
    d.script += p.log_y ? "set logscale y\n" : "unset logscale y\n";
    d.script += "plot ";
    for (std::size_t i = 0; i < plots.size(); ++i) d.script += (i ? ", \\\n     " : "") + plots[i];
    d.script += "\n";
    if (p.zoom) d.script += "set autoscale x\n";
  }
  if (multi) d.script += "unset multiplot\n";
  d.script += "set output\n";
  for (const auto& rows : nan_rows)
    d.skipped_nan += static_cast<std::size_t>(std::count(rows.begin(), rows.end(), true));
  return d;
}

}  // namespace gazed::plot
