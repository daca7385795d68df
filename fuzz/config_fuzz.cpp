// gazed.yaml through the entry of `gazed --check-config` (config::check_config_file): no
// crash, no hang, no exception; a verdict with messages; every refusal names the file; an
// accepted file is accepted by the pure parser too, and one refused by it is refused.
#include "fuzz_file.hpp"
#include "fuzz_input.hpp"
#include "gazed/config/load.hpp"

using gazed::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static gazed::fuzz::ScratchDir dir;
  gazed::fuzz::Input in(data, size);
  const std::string_view text = in.rest();
  // A head file beside it, for head.profile: head.yaml (the same bytes: any YAML is tried).
  dir.write("head.yaml", text);
  const std::string path = dir.write("gazed.yaml", text);
  const auto verdict = gazed::config::check_config_file(path);
  check(!verdict.messages.empty(), "a verdict without a message");
  const auto parsed = gazed::config::parse_config(text, path, dir.path());
  if (!verdict.ok) {
    for (const std::string& m : verdict.messages) {
      check(m.rfind(path, 0) == 0, "a refusal that does not name the file");
      check(m.size() > path.size() + 2, "an empty refusal");
    }
    check(parsed.ok() || !parsed.errors.empty(), "parse_config: neither config nor error");
  } else {
    check(parsed.ok(), "check-config accepted what parse_config refuses");
  }
  if (!parsed.ok()) check(!verdict.ok, "check-config accepted what parse_config refuses");
  return 0;
}
