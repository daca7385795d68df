#pragma once
// The head's constants as data (ERRATA.md "Constant sets"; TR259 13, TR394 10).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gazed::kin {

/// Pinhole camera intrinsics (TR259 4 and 13.2): x_hat = f x/z + shift, y_hat = f s y/z + shift.
struct CameraIntrinsics {
  double f = 980.5;                ///< effective focal length, pixels
  double s = 1.289;                ///< aspect ratio y/x
  double phys_pixel_shift = 255;   ///< PhysPixel: image centre in pixel coordinates (512 x 512)
};

/// Range of one head axis, radians, inclusive.
struct AngleRange {
  double min;
  double max;
  bool contains(double a) const { return a >= min && a <= max; }
};

/// Head offsets in mm (TR259 Fig. 2, TR394 Fig. 1). NECK_OFFSET equals TOOL_Y_OFFSET.
struct HeadGeometry {
  double alt_offset = -65.1;     ///< camera axis to pitch axis; negative puts the optic axis above (y down)
  double tool_x_offset = 64.00;  ///< TR394 10 table (its 2.2 text says 68.95: profile tr394-text)
  double tool_y_offset = -149.2; ///< = NECK_OFFSET, pitch axis to tool axis
  double tool_z_offset = 0.0;
  double left_offset = -85.22;   ///< tool axis to left camera yaw axis
  double right_offset = 85.22;   ///< tool axis to right camera yaw axis
  double az_offset = 34.9;       ///< nodal point to yaw axis (TR259 13.1; TR394 lists none)
  CameraIntrinsics camera{};
  /// Aimable ranges (the motor controller's default limits, PROTOCOLS.md): tilt ±40°, pans ±60°.
  AngleRange tilt{-0.6981317007977318, 0.6981317007977318};
  AngleRange pan{-1.0471975511965976, 1.0471975511965976};
};

/// The built-in constant sets: "tr394" (default), "tr394-text", "tr259".
std::optional<HeadGeometry> head_profile(std::string_view name);
std::vector<std::string> head_profile_names();

}  // namespace gazed::kin
