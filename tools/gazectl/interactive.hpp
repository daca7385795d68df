#pragma once
// `gazectl jog --interactive`: TR394 6.2's eyejoy on gazed's control socket. Keys move one axis
// in steps the operator changes, the head's angles are shown live, Enter stores the angles
// reached as the calibration (gazed's `zero`), Esc puts everything back as it was (the axes to
// their angles at the start if gazed was holding, else gazed resumes). docs/daemon.md
// "Calibration" lists the keys.

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <ostream>

namespace gazectl {

/// One request to gazed and its reply (nullopt: gazed closed the connection).
using Ask = std::function<std::optional<nlohmann::json>(const nlohmann::json& request)>;

/// Runs the interactive jog on the terminal `tty_fd` (raw mode while it runs, restored after),
/// drawing on `out`. Returns the exit status: 0 stored or left as it was, 1 when gazed refused
/// or went away (the reason on stderr).
int interactive_jog(const Ask& ask, int tty_fd, std::ostream& out);

}  // namespace gazectl
