// SIGHUP reload rules: a field-by-field diff from the parameter table, and the
// verdict.

#include "gazed/config/reload.hpp"

#include "param_table.hpp"

namespace gazed::config {

std::vector<FieldChange> diff(const Config& running, const Config& candidate) {
  std::vector<FieldChange> changes;
  for (const detail::Decl& d : detail::declarations()) {
    std::string before = d.format(running);
    std::string after = d.format(candidate);
    if (before != after)
      changes.push_back(FieldChange{d.info.path, std::move(before), std::move(after),
                                    d.info.reloadable, d.info.retunes});
  }
  return changes;
}

ReloadDecision check_reload(const Config& running, const Config& candidate) {
  ReloadDecision decision;
  decision.changes = diff(running, candidate);
  for (const FieldChange& c : decision.changes) {
    if (!c.reloadable) {
      decision.refusals.push_back(c.path + ": " + c.old_value + " -> " + c.new_value +
                                  " is not reloadable (restart gazed to change it)");
    }
  }
  decision.accepted = decision.refusals.empty();
  return decision;
}

}  // namespace gazed::config
