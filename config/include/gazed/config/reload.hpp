#pragma once
// SIGHUP reload rules: which fields differ between the running and the
// candidate configuration, and whether the candidate may be swapped in
// (STYLE.md: a whole validated set at a cycle boundary, or nothing).

#include "gazed/config/config.hpp"
#include "gazed/config/params.hpp"

#include <string>
#include <vector>

namespace gazed::config {

/// One field that differs, with both values as YAML text.
struct FieldChange {
  std::string path;
  std::string old_value;
  std::string new_value;
  bool reloadable;
  Retunes retunes = kRestartOnly;  ///< what applying it retunes (params.hpp)
};

/// Every declared field whose value differs, in declaration order.
std::vector<FieldChange> diff(const Config& running, const Config& candidate);

struct ReloadDecision {
  bool accepted = false;             ///< true: swap the candidate in at the next sample boundary
  std::vector<FieldChange> changes;  ///< every difference (also when refused)
  /// When refused, one line per non-reloadable change, e.g.
  /// "val.device: \"/dev/ttyS0\" -> \"/dev/ttyS1\" is not reloadable (restart
  /// gazed)".
  std::vector<std::string> refusals;
};

/// A candidate is accepted when every change is reloadable; otherwise nothing
/// changes.
ReloadDecision check_reload(const Config& running, const Config& candidate);

}  // namespace gazed::config
