#pragma once
// Puma forward kinematics for VAL precision points (joint angles), standard Denavit-Hartenberg.
// The table is data (config); shared/reference/puma-dh.md lists the published tables and
// docs/kinematics.md says which values are measured and which inferred.

#include "gazed/kinematics/loc.hpp"
#include "gazed/kinematics/transform.hpp"

#include <array>

namespace gazed::kin {

/// One standard-DH link: A_i = Rot_z(theta_i) Trans(0,0,d) Trans(a,0,0) Rot_x(alpha), with
/// theta_i = sign * q_i + offset (q_i the VAL joint angle). Lengths mm, angles rad.
struct DhLink {
  double d = 0, a = 0, alpha = 0, offset = 0, sign = 1;
};

struct PumaModel {
  std::array<DhLink, 6> links;
  /// LAB from the DH base frame (identity for the lab arm: LAB origin at joints 1 and 2).
  Transform lab_from_base = Transform::Identity();
  /// The DH end frame to T6. The inferred lab table ends in TOOL(NULLTOOL) at zero joints,
  /// so this is NULLTOOL^-1 there (TOOL = T6 NULLTOOL).
  Transform dh_from_t6 = Transform::Identity();

  /// The lab's Puma as inferred in puma-dh.md: alpha (-90, 0, 90, -90, 90, 0)°, a2 = 650,
  /// d3 = 190.13, d4 = 850, d6 = 125; gives Loc (650, 190.13, 975, 90, -90, 0) at zero.
  static PumaModel rochester_lab();
  /// Corke's Robotics Toolbox PUMA 560 (metres converted to mm), no base or tool transform.
  static PumaModel corke_puma560();

  /// T6 in LAB from joint angles (rad).
  Transform lab_from_t6(const std::array<double, 6>& joints) const;
  /// The VAL location of TOOL (relative tool setting `tool`, e.g. nulltool()) from joint angles.
  Loc loc_from_joints(const std::array<double, 6>& joints, const Loc& tool) const;
};

}  // namespace gazed::kin
