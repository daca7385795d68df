#pragma once
// Pinhole camera (TR259 4 and 11) and binocular stereo (TR259 11 and 12, ERRATA 11-12).

#include "gazed/common/enum_names.hpp"
#include "gazed/kinematics/head_geometry.hpp"
#include "gazed/kinematics/transform.hpp"

#include <span>

namespace gazed::kin {

using Vec2 = Eigen::Vector2d;

/// TR259 4's C, 4x4 (ERRATA 12): rows (f,0,0,0), (0,fs,0,0), (0,0,f,0), (0,0,1,0).
Eigen::Matrix4d camera_matrix(const CameraIntrinsics& cam);

struct Pixel {
  Vec2 xy{0, 0};          ///< pixel coordinates, PhysPixel applied (image centre at (255, 255))
  bool in_front = false;  ///< false when the point is not in front of the camera (z <= 0)
};

/// TR259 11: (x_hat, y_hat) = P(norm(C T x)), T = camera_from_lab.
Pixel project(const CameraIntrinsics& cam, const Transform& lab_from_camera, const Vec3& point_lab);

/// The unit direction in the camera frame through a pixel: (x~, y~/s, f) normalised, with
/// x~ = x_hat - shift (ERRATA 11: pixels are centred first).
Vec3 ray_in_camera(const CameraIntrinsics& cam, const Vec2& pixel);

struct StereoView {
  Transform lab_from_camera;
  Vec2 pixel;
};

enum class StereoStatus { ok, too_few_views, degenerate, non_finite_input };
constexpr auto enum_names(StereoStatus) {
  return common::make_enum_names<StereoStatus>(
      {"ok", "fewer than two views", "rays parallel or views degenerate", "non-finite input"});
}
constexpr const char* to_string(StereoStatus s) { return common::enum_c_str(s, "unknown"); }

struct StereoResult {
  Vec3 point_lab{0, 0, 0};
  /// Closest-approach distance between the viewing rays (mm), the largest over pairs of views:
  /// zero for exact data, growing with pixel or pose error.
  double gap_mm = 0;
  StereoStatus status = StereoStatus::ok;
  bool ok() const { return status == StereoStatus::ok; }
};

/// TR259 11: the four (2N) linear equations in (x, y, z), solved in the least-squares sense
/// (the pseudoinverse (X^T X)^-1 X^T Y, computed by a pivoted QR for stability). N >= 2 views.
StereoResult triangulate_pseudoinverse(const CameraIntrinsics& cam,
                                       std::span<const StereoView> views);

/// TR259 12 (Duda and Hart): the midpoint of the shortest segment between the two rays.
StereoResult triangulate_midpoint(const CameraIntrinsics& cam, const StereoView& left,
                                  const StereoView& right);

}  // namespace gazed::kin
