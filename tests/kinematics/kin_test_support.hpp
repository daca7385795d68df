#pragma once
// Independent expectations for the kinematics tests: elementary rotations and the LAB-to-camera
// chain built with Eigen's own AngleAxis/Translation (not the library's rot_x/trans), the
// matrices the reports print, typed in by hand, and fixed-seed generators.

#include "gazed/kinematics/head.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace gazed::kin::testing {

inline constexpr double kDeg = kPi / 180.0;

inline Eigen::Affine3d hx(double a) { return Eigen::Affine3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); }
inline Eigen::Affine3d hy(double a) { return Eigen::Affine3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY())); }
inline Eigen::Affine3d hz(double a) { return Eigen::Affine3d(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }
inline Eigen::Affine3d ht(double x, double y, double z) {
  return Eigen::Affine3d(Eigen::Translation3d(x, y, z));
}

/// ERRATA conventions, by hand: TOOL(Loc) = Trans(X,Y,Z) Rot_z(-90) Rot_y(90) Rot_x(-O) Rot_y(A) Rot_z(T).
inline Eigen::Affine3d tool_by_hand(const Loc& l) {
  return ht(l.x, l.y, l.z) * hz(-90 * kDeg) * hy(90 * kDeg) * hx(-l.o) * hy(l.a) * hz(l.t);
}

/// JOINT_6_FLANGE with TOOL = NULLTOOL: TOOL(Loc) A8, A8 = Rot_x(-90) (TR259 5).
inline Eigen::Affine3d joint6_flange_by_hand(const Loc& l) { return tool_by_hand(l) * hx(-90 * kDeg); }

/// EYE of one side: JOINT_6_FLANGE Trans(SIDE + TOOL_X, TOOL_Y, 0) (TR394 3.4's tr2).
inline Eigen::Affine3d eye_by_hand(const HeadGeometry& g, const Loc& l, Side s) {
  const double side = s == Side::left ? g.left_offset : g.right_offset;
  return joint6_flange_by_hand(l) * ht(side + g.tool_x_offset, g.tool_y_offset, 0);
}

/// The camera frame: EYE Rot_x(phi) Trans(0, ALT, 0) Rot_y(theta) Trans(0, 0, AZ) (TR259 6).
inline Eigen::Affine3d camera_by_hand(const HeadGeometry& g, const Loc& l, double tilt, double pan, Side s) {
  return eye_by_hand(g, l, s) * hx(tilt) * ht(0, g.alt_offset, 0) * hy(pan) * ht(0, 0, g.az_offset);
}

/// Distance (mm) of a point from a camera's optic axis, the ray along the frame's +z.
inline double distance_from_optic_axis(const Eigen::Affine3d& lab_from_camera, const Vec3& p) {
  const Vec3 q = lab_from_camera.inverse(Eigen::Isometry) * p;
  return q.z() >= 0 ? std::hypot(q.x(), q.y()) : q.norm();
}

/// TR259 9's printed D = B_1 ... B_5 (the rotation of TOOL(Loc)), element by element.
inline Mat3 printed_d(double o, double a, double t) {
  const double so = std::sin(o), co = std::cos(o), sa = std::sin(a), ca = std::cos(a);
  const double st = std::sin(t), ct = std::cos(t);
  Mat3 d;
  d << co * st - so * sa * ct, co * ct + so * sa * st, so * ca,  //
      so * st + co * sa * ct, so * ct - co * sa * st, -co * ca,  //
      -ca * ct, ca * st, -sa;
  return d;
}

/// TR259 9's printed B_1-4 (= D Rot_z(-T)).
inline Mat3 printed_b14(double o, double a) {
  const double so = std::sin(o), co = std::cos(o), sa = std::sin(a), ca = std::cos(a);
  Mat3 b;
  b << -so * sa, co, so * ca,  //
      co * sa, so, -co * ca,   //
      -ca, 0, -sa;
  return b;
}

/// TR394 3.4's printed R (rotation of T_10,1 = EYE^-1), rows as printed; R_23 = sin(a) is lost
/// by the OCR and restored from the printed partial dy_e/dz = -sin(a) (TR394 9).
inline Mat3 printed_r(double o, double a, double t) {
  const double so = std::sin(o), co = std::cos(o), sa = std::sin(a), ca = std::cos(a);
  const double st = std::sin(t), ct = std::cos(t);
  Mat3 r;
  r << -ct * sa * so + co * st, co * ct * sa + so * st, -ca * ct,  //
      -ca * so, ca * co, sa,                                       //
      co * ct + sa * so * st, ct * so - co * sa * st, ca * st;
  return r;
}

/// Fixed-seed uniform numbers.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  std::mt19937_64& engine() { return gen_; }

  /// A pose around the TR394 experiments' (1300, -98, 780, -6.4, -90, 0): A near -90, wide O/T.
  Loc pose_near_experiment() {
    return Loc::from_val(uniform(800, 1800), uniform(-600, 600), uniform(500, 1300), uniform(-180, 180),
                         uniform(-120, -60), uniform(-180, 180));
  }

  /// A LAB target `distance` mm in front of JOINT_6_FLANGE, within a cone of half-angle
  /// `cone_deg` about its z axis (the direction the head faces, TR394 2.2).
  Vec3 target_ahead(const Loc& loc, double min_mm, double max_mm, double cone_deg) {
    const Eigen::Affine3d j6f = joint6_flange_by_hand(loc);
    const double d = uniform(min_mm, max_mm);
    const Vec3 dir = Vec3(std::tan(uniform(-cone_deg, cone_deg) * kDeg),
                          std::tan(uniform(-cone_deg, cone_deg) * kDeg), 1.0)
                         .normalized();
    return j6f * (d * dir);
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace gazed::kin::testing
