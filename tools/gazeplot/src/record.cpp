// A record read back (plot.hpp): CSV with a header, fields quoted as RFC 4180 says.

#include "gazed/plot/plot.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace gazed::plot {

namespace {

/// Splits one CSV line; false when a quoted field is not closed.
bool split(const std::string& line, std::vector<std::string>& out) {
  out.clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(field));
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  out.push_back(std::move(field));
  return !quoted;
}

}  // namespace

std::optional<std::size_t> Record::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  return std::nullopt;
}

std::string Record::method() const {
  const auto m = column("method");
  if (!m) return "";
  for (const auto& r : rows)
    if (!r[*m].empty()) return r[*m];
  return "";
}

std::optional<Record> read_record(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read";
    return std::nullopt;
  }
  Record r;
  r.path = path;
  std::string line;
  if (!std::getline(in, line) || !split(line, r.columns) || r.columns.size() < 2) {
    error = path + ":1: no CSV header (a record: gazesim --record, gazereplay --record)";
    return std::nullopt;
  }
  std::vector<std::string> fields;
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    if (!split(line, fields) || fields.size() != r.columns.size()) {
      error = path + ":" + std::to_string(n) + ": " + std::to_string(fields.size()) +
              " fields where the header has " + std::to_string(r.columns.size());
      return std::nullopt;
    }
    r.rows.push_back(fields);
  }
  return r;
}

std::optional<double> number(const std::string& field, bool& bad) {
  if (field.empty()) return std::nullopt;
  if (field == "nan" || field == "NaN" || field == "-nan" || field == "NAN")
    return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE) {
    bad = true;
    return std::nullopt;
  }
  return v;
}

}  // namespace gazed::plot
