#pragma once
// Head geometry as data: a kin::HeadGeometry from a YAML file, or from a profile name
// (ERRATA.md "Constant sets": tr394 default, tr394-text, tr259).
//
// File format (lengths mm, angles degrees: units in the key names):
//
//   base: tr394                  # optional: start from a built-in profile
//                                # offsets within ±5000 mm (a head is not metres wide)
//   alt_offset_mm: -65.1         # the seven offsets are required unless `base` is given
//   tool_x_offset_mm: 64.0
//   tool_y_offset_mm: -149.2
//   tool_z_offset_mm: 0.0
//   left_offset_mm: -85.22
//   right_offset_mm: 85.22
//   az_offset_mm: 34.9
//   camera:                      # optional; each key optional
//     f_px: 980.5
//     s: 1.289
//     phys_pixel_shift_px: 255
//   tilt_range_deg: [-40, 40]    # optional, [min, max]
//   pan_range_deg: [-60, 60]     # optional, [min, max]
//
// Every problem in a file is collected (unknown or repeated key, wrong type, non-finite or
// out-of-range value, missing key, unreadable file, YAML syntax) and reported as
// "<file>:<line>: <key>: <message>", with the messages gazed.yaml's loader gives for the same
// mistakes (the readers are shared). Loading never throws.

#include "gazed/kinematics/head_geometry.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::config {

/// A geometry, or the reasons there is none. Exactly one of the two is set.
struct HeadFileResult {
  std::optional<kin::HeadGeometry> geometry;
  std::vector<std::string> errors;  ///< each "<file>:<line>: <key>: <message>" (load.hpp format)

  bool ok() const { return geometry.has_value(); }
  /// All errors on one line, separated by "; ".
  std::string error_message() const;
};

/// Parses YAML text; `source` names it in messages (normally the file's path).
HeadFileResult parse_head_yaml(std::string_view yaml_text, std::string_view source);

/// Reads and parses a head file.
HeadFileResult load_head_file(const std::string& path);

/// A `--profile` / `head.profile` value: a built-in profile name, otherwise the path of a
/// head file. An unknown name that is not a readable file is an error listing the names.
HeadFileResult resolve_head_profile(std::string_view profile_or_path);

}  // namespace gazed::config
