// Prints the parameter table (config/src/params.cpp, the table docs/config.md is made from) as
// roff for gazed.yaml(5): one .SS per top-level section, one .TP per key. Build-time only.
#include "gazed/config/params.hpp"

#include <iostream>
#include <string>

namespace {

std::string roff(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\')
      out += "\\e";
    else if (c == '-')
      out += "\\-";
    else
      out += c;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

}  // namespace

int main() {
  std::string section;
  for (const auto& p : gazed::config::parameters()) {
    const std::string top = p.path.substr(0, p.path.find('.'));
    if (top != section) {
      section = top;
      std::cout << ".SS " << roff(section) << "\n";
    }
    std::cout << ".TP\n\\fB" << roff(p.path) << "\\fR (" << roff(p.type) << ")\n"
              << roff(p.description) << ".\n.br\nDefault: \\fB"
              << roff(p.default_value.empty() ? "\"\"" : p.default_value) << "\\fR";
    if (!p.allowed.empty()) std::cout << "; allowed: " << roff(p.allowed);
    if (!p.unit.empty()) std::cout << "; unit: " << roff(p.unit);
    std::cout << "; " << (p.reloadable ? "reloadable (SIGHUP)" : "restart") << ".\n";
  }
  return 0;
}
