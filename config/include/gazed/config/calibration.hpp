#pragma once
// The calibration file: the per-axis offsets `gazectl zero` measures (motor angle minus
// kinematic angle, degrees), kept at calibration.path and applied at start (docs/daemon.md).
//
//   # gazed calibration (gazectl zero): motor angle minus kinematic angle, degrees
//   offsets_deg: {tilt: 0.012, pan_left: -0.25, pan_right: 0.1}
//
// Read with the readers of gazed.yaml (the same messages, "<file>:<line>: <key>: <message>"),
// written with yaml-cpp's emitter, atomically.

#include "gazed/config/load.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace gazed::config {

/// |offset| accepted, degrees: a zeroing that far off is a mistake, not a calibration.
inline constexpr double kMaxCalibrationOffsetDeg = 30.0;

/// What load_calibration found.
struct CalibrationLoad {
  /// tilt, pan_left, pan_right; all zero when the file is absent or refused.
  std::array<double, 3> offsets_deg{};
  /// Why the file was refused (empty: read, or absent). Refused means no offset is applied.
  std::vector<Error> errors;
  bool ok() const { return errors.empty(); }
  /// format() of every error, separated by "; ".
  std::string error_message() const;
};

/// Reads the calibration file. An empty path or a missing file is no calibration (zeros, no
/// error); a file that cannot be read, is not YAML, lacks an axis, has an unknown key or a value
/// that is not a finite number within ±kMaxCalibrationOffsetDeg is refused with every reason.
CalibrationLoad load_calibration(const std::string& path);

/// Writes the offsets (tilt, pan_left, pan_right) to `path` atomically: a temporary file in the
/// same folder, written, fsync'ed and renamed over `path`, then the folder fsync'ed, so that a
/// crash leaves the old file or the new one, never a part. Returns nullopt on success, else
/// what failed, naming the file (the temporary file is removed).
std::optional<std::string> save_calibration(const std::string& path,
                                            const std::array<double, 3>& offsets_deg);

}  // namespace gazed::config
