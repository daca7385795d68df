#pragma once
// Loading and validating gazed.yaml: every error collected in one pass, each with the file, line
// and column it comes from and the key it concerns (STYLE.md "Parameters declared once").

#include "gazed/config/config.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::config {

/// One thing wrong with a configuration file.
struct Error {
  std::string file;     ///< as given to the loader (e.g. "gazed.yaml" or "/etc/gazed/gazed.yaml")
  int line = 0;         ///< 1-based; 0 when the problem has no place in the file
  int column = 0;       ///< 1-based; 0 when unknown
  std::string key;      ///< dotted key path ("stabilization.window"); empty for syntax errors
  std::string message;  ///< e.g. "0 is below the minimum 2"
};

/// "gazed.yaml:12: stabilization.window: 0 is below the minimum 2" (no line: "gazed.yaml: key:
/// ...").
std::string format(const Error& e);

/// A loaded configuration, or the errors that refused it (never both).
struct LoadResult {
  std::optional<Config> config;
  std::vector<Error> errors;
  bool ok() const { return config.has_value(); }
  /// format() of every error, in file order.
  std::vector<std::string> messages() const;
};

/// Parses and validates YAML text. Keys the file leaves out take their declared defaults.
/// `file_name` only labels the errors; a relative path value is joined to `base_dir` (the
/// folder of the file; empty leaves relative paths as written). Pure: reads nothing.
LoadResult parse_config(std::string_view yaml_text, std::string_view file_name,
                        std::string_view base_dir = {});

/// Reads the file at `path` and parses it (relative paths inside are taken from its folder).
/// A file that cannot be read is one error naming the path and the reason.
LoadResult load_config_file(const std::string& path);

/// What `gazed --check-config FILE` prints and its verdict.
struct CheckResult {
  bool ok = false;
  std::vector<std::string> messages;  ///< errors if not ok; otherwise a summary of what runs
};

/// Loads the file, validates it, and when head.profile is a path, loads the head file too.
CheckResult check_config_file(const std::string& path);

}  // namespace gazed::config
