#pragma once
// Internal: the parameter table with its bindings to Config fields, and the error collector the
// loader and the bindings share. Public view: params.hpp.

#include "gazed/config/config.hpp"
#include "gazed/config/load.hpp"
#include "gazed/config/params.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::config::detail {

/// Collects the errors of one file, each placed at a YAML mark (0-based in yaml-cpp).
class Reporter {
 public:
  Reporter(std::string file, std::string base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  void error(const YAML::Mark& mark, std::string key, std::string message);
  /// An error with no place in the file (a cross-field rule on defaulted keys).
  void error(std::string key, std::string message);

  const std::string& base_dir() const { return base_dir_; }
  const std::vector<Error>& errors() const { return errors_; }
  std::vector<Error> take_errors() { return std::move(errors_); }

 private:
  std::string file_;
  std::string base_dir_;
  std::vector<Error> errors_;
};

/// A key and its value as found in the file. Errors about the value go to the value's mark,
/// or to the key's when the value is empty (yaml-cpp marks an empty value on the next line).
struct Place {
  YAML::Node key;
  YAML::Node value;
  YAML::Mark mark() const;
};

/// One declared parameter: what it is, and how it reaches its Config field.
struct Decl {
  ParamInfo info;
  std::function<void(Config&)> set_default;
  /// Sets the field from the file's value; a bad value is reported and leaves the field as is.
  /// Returns whether the value was accepted.
  std::function<bool(const Place&, Config&, Reporter&)> parse;
  /// The field's value as YAML text (a flow scalar or flow sequence).
  std::function<std::string(const Config&)> format;
};

/// The table, in declaration order; sections are contiguous (to_yaml relies on it).
const std::vector<Decl>& declarations();
const Decl* find_declaration(std::string_view path);

/// Edit distance with adjacent transpositions (optimal string alignment), case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// A YAML double-quoted string.
std::string quote(std::string_view s);

/// `base_dir/p` for a relative p (base_dir empty: p unchanged), with "./" segments removed.
std::string join_path(std::string_view base_dir, std::string_view p);

}  // namespace gazed::config::detail
