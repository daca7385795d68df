#pragma once
// `gazectl observe`: one observation of the target stream, or a file of them (a recorded
// tracker log), sent to gazed (docs/daemon.md "Target stream").

#include "interactive.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <iosfwd>
#include <string>

namespace gazectl {

/// The host's CLOCK_MONOTONIC in whole microseconds: gazed's clock for t_us.
std::int64_t monotonic_us();

/// Sends every line of `path` (JSON objects: t_us and lab_mm, or pixel_left and pixel_right;
/// "cmd" may be left out; blank lines and lines starting with # are skipped). `paced`: the
/// first t_us is moved to now, the others by the same shift, each line sent at its time.
/// Prints a count per verdict on `out`; returns 0 when every line was accepted, 1 otherwise
/// (2 for a file that cannot be read or a line that is not an observation).
int observe_file(const Ask& ask, const std::string& path, bool paced, bool as_json,
                 std::ostream& out);

}  // namespace gazectl
