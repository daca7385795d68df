// The one rule for bad command lines (gazed/common/cli.hpp, docs/command-lines.md).

#include "gazed/common/cli.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <system_error>

namespace gazed::cli {

namespace {

/// The shortest text that reads back as `v` ("604800", "0.1", "1e-06").
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string shortest(std::int64_t v) { return std::to_string(v); }

/// "a number", "a number >= 0", "a number > 0 and <= 604800", "a number in [0, 1]".
template <class T>
std::string bounded(std::string what, bool has_min, T min, bool has_max, T max, bool min_exclusive,
                    bool max_exclusive) {
  if (has_min && has_max && !min_exclusive && !max_exclusive)
    return what + " in [" + shortest(min) + ", " + shortest(max) + "]";
  if (has_min) what += (min_exclusive ? " > " : " >= ") + shortest(min);
  if (has_min && has_max) what += " and";
  if (has_max) what += (max_exclusive ? " < " : " <= ") + shortest(max);
  return what;
}

std::string refusal(const std::string& wanted, const std::string& text,
                    const std::string& why = "") {
  return "must be " + wanted + ", not '" + text + "'" + (why.empty() ? "" : " (" + why + ")");
}

/// Text without a leading '+' (CLI11 converts "+5"; std::from_chars does not take the sign).
std::string_view unsigned_text(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  return text;
}

/// A multi-digit whole number written with a leading 0 would be read as octal by CLI11.
bool leading_zero(std::string_view digits) {
  if (!digits.empty() && digits.front() == '-') digits.remove_prefix(1);
  return digits.size() > 1 && digits.front() == '0';
}

}  // namespace

CLI::Validator number(double min, double max, bool min_exclusive, bool max_exclusive) {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  const std::string wanted =
      bounded(std::string(has_min || has_max ? "a number" : "a finite number"), has_min, min,
              has_max, max, min_exclusive, max_exclusive);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::string_view t = unsigned_text(text);
        double v = 0;
        const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty() || !std::isfinite(v))
          return refusal(wanted, text);
        if ((has_min && (min_exclusive ? !(v > min) : !(v >= min))) ||
            (has_max && (max_exclusive ? !(v < max) : !(v <= max))))
          return refusal(wanted, text);
        return {};
      },
      wanted);
}

CLI::Validator positive(double max) { return number(0.0, max, true); }

CLI::Validator non_negative(double max) { return number(0.0, max); }

CLI::Validator probability() { return number(0.0, 1.0); }

namespace {

/// `text` as a whole number of type T into `v`: "" when it is one, else the refusal.
template <class T>
std::string read_whole(const std::string& text, const std::string& wanted, T& v) {
  const std::string_view t = unsigned_text(text);
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) return refusal(wanted, text, "out of range");
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty() || leading_zero(t))
    return refusal(wanted, text);
  return {};
}

}  // namespace

CLI::Validator whole(std::int64_t min, std::int64_t max, bool min_is_limit, bool max_is_limit) {
  const std::string wanted =
      bounded(std::string("a whole number"), !min_is_limit, min, !max_is_limit, max, false, false);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::int64_t v = 0;
        if (std::string problem = read_whole(text, wanted, v); !problem.empty()) return problem;
        if ((v < min && min_is_limit) || (v > max && max_is_limit))
          return refusal(wanted, text, "out of range");
        if (v < min || v > max) return refusal(wanted, text);
        return {};
      },
      wanted);
}

CLI::Validator whole_unsigned() {
  const std::string wanted = "a whole number >= 0";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::uint64_t v = 0;
        return read_whole(text, wanted, v);
      },
      wanted);
}

CLI::Validator one_of(std::vector<std::string> names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return CLI::Validator(
      [names = std::move(names), list](std::string& text) -> std::string {
        for (const std::string& n : names)
          if (n == text) return {};
        return "must be one of: " + list + "; not '" + text + "'";
      },
      "one of: " + list);
}

CLI::Validator regular_file() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::error_code ec;
        const auto st = std::filesystem::status(text, ec);
        if (st.type() == std::filesystem::file_type::not_found)
          return "must be an existing file; '" + text + "' does not exist";
        if (ec) return "must be a readable file; '" + text + "': " + ec.message();
        if (st.type() == std::filesystem::file_type::directory)
          return "must be a file; '" + text + "' is a folder";
        if (st.type() != std::filesystem::file_type::regular)
          return "must be a regular file; '" + text + "' is not one";
        return {};
      },
      "FILE");
}

namespace {

/// "status, watch, target" — the named subcommands of `app` (option groups have no name).
std::string subcommand_list(const CLI::App& app) {
  std::string list;
  for (const CLI::App* sub :
       app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty(); }))
    list += (list.empty() ? "" : ", ") + sub->get_name();
  return list;
}

/// CLI11's message on one line: its line breaks become "; ".
std::string one_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  std::string out;
  for (char c : text) {
    if (c == '\n')
      out += "; ";
    else if (c != '\r')
      out += c;
  }
  return out;
}

}  // namespace

std::string usage_message(const CLI::App& app, const CLI::ParseError& e) {
  const bool wants_subcommand = app.get_require_subcommand_min() > 0;
  if (wants_subcommand && app.get_subcommands().empty() &&
      (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr ||
       dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr)) {
    // The first word that is not an option is what was meant as the subcommand.
    for (const std::string& word : app.remaining())
      if (!word.empty() && word.front() != '-')
        return "unknown subcommand '" + word + "' (one of: " + subcommand_list(app) + ")";
    if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr)
      return "a subcommand is required (one of: " + subcommand_list(app) + ")";
  }
  return one_line(e.what());
}

std::string program_name(const char* argv0) {
  if (argv0 == nullptr) return "";
  const std::string_view s(argv0);
  const auto slash = s.find_last_of('/');
  return std::string(slash == std::string_view::npos ? s : s.substr(slash + 1));
}

int usage_error(std::string_view program, std::string_view message) {
  std::cerr << program << ": " << message << " (see " << program << " --help)" << std::endl;
  return kExitUsage;
}

int parse(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help: on stdout, exit 0
    return usage_error(program_name(argc > 0 ? argv[0] : nullptr), usage_message(app, e));
  }
}

}  // namespace gazed::cli
