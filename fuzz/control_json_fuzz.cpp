// The control socket's request lines as the server reads them (ControlServer::Session: one
// JSON object per line, "cmd" a string) into daemon/src/control_json.cpp's parse_request and
// on to the engine's command dispatcher (Engine::command), its replies and status written
// back as the server writes them. No crash, no exception; every line gets a reply with a
// boolean "ok" that is JSON again; every refusal says why; the commanded velocities stay
// finite whatever was asked.
#include "fuzz_input.hpp"
#include "gazed/config/load.hpp"
#include "gazed/daemon/control_json.hpp"
#include "gazed/engine/engine.hpp"

#include <cmath>

using gazed::fuzz::check;
using nlohmann::json;

namespace {

/// What the server sends for one line (Session::handle; watch aside: it only streams status).
json answer(gazed::engine::Engine& engine, std::string_view line, double t_s) {
  const json request = json::parse(line, nullptr, false);
  if (request.is_discarded() || !request.is_object())
    return gazed::daemon::refusal("not an object");
  const auto cmd = request.find("cmd");
  if (cmd == request.end() || !cmd->is_string()) return gazed::daemon::refusal("no string cmd");
  if (*cmd == "watch") {  // each tick: the status object with "ok"
    json status = gazed::daemon::to_json(engine.status(t_s));
    status["ok"] = true;
    return status;
  }
  const auto parsed = gazed::daemon::parse_request(request);
  if (!parsed.request) {
    check(!parsed.error.empty(), "a refusal without a reason");
    return gazed::daemon::refusal(parsed.error);
  }
  if (std::holds_alternative<gazed::daemon::ReloadRequest>(*parsed.request))
    return json{{"ok", true}};  // the shell's: it re-reads the file (config_fuzz)
  return gazed::daemon::to_json(
      engine.command(std::get<gazed::engine::Command>(*parsed.request), t_s));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const gazed::config::Config config = *gazed::config::parse_config("", "gazed.yaml").config;
  gazed::fuzz::Input in(data, size);
  double t = 1.0;
  gazed::engine::Engine engine(gazed::engine::EngineSetup{config, gazed::kin::HeadGeometry{}, {}},
                               t);
  std::string_view rest = in.rest();
  while (!rest.empty()) {
    const auto lf = rest.find('\n');
    const std::string_view line = rest.substr(0, lf);
    rest = lf == std::string_view::npos ? std::string_view() : rest.substr(lf + 1);
    t += 0.01 * static_cast<double>(line.size() % 17);
    engine.on_tick(t);
    const json reply = answer(engine, line, t);
    check(reply.contains("ok") && reply["ok"].is_boolean(), "a reply without a boolean ok");
    if (!reply["ok"].get<bool>())
      check(reply.contains("error") && reply["error"].is_string() &&
                !reply["error"].get<std::string>().empty(),
            "a refusal without an error");
    const std::string out = reply.dump(-1, ' ', false, json::error_handler_t::replace);
    check(!json::parse(out, nullptr, false).is_discarded(), "a reply that is not JSON");
    check(out.find('\n') == std::string::npos, "a reply of more than one line");
    engine.take_writes();
    engine.take_events();
    for (double v : engine.status(t).commanded_dps)
      check(std::isfinite(v), "a non-finite velocity");
  }
  return 0;
}
