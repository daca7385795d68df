#pragma once
// Internal: the parameter table with its bindings to Config fields. Public view: params.hpp;
// the error collector and the readers the bindings use: yaml_read.hpp.

#include "gazed/config/config.hpp"
#include "gazed/config/load.hpp"
#include "gazed/config/params.hpp"
#include "yaml_read.hpp"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::config::detail {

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

/// The table, in declaration (and file) order.
const std::vector<Decl>& declarations();
const Decl* find_declaration(std::string_view path);

/// How head.profile tells a head file from a profile name (HeadConfig::profile_is_path).
bool is_head_file_path(std::string_view profile);

/// `base_dir/p` for a relative p (base_dir empty: p unchanged), with "./" segments removed.
std::string join_path(std::string_view base_dir, std::string_view p);

}  // namespace gazed::config::detail
