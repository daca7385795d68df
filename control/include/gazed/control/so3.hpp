#pragma once
// Rotation vectors: the exponential and logarithm of SO(3). Orientation changes are taken from
// rotation matrices this way, so that O/T wrapping at ±180° and the A = ±90° degeneracy of VAL's
// O, A, T (ERRATA 3) never reach a difference or a filter.

#include "gazed/kinematics/transform.hpp"

namespace gazed::control {

/// exp([w]x): the rotation by |w| rad about w (Rodrigues), exact for any w.
kin::Mat3 so3_exp(const kin::Vec3& w);

/// The rotation vector w with exp([w]x) = r, |w| <= pi. r must be a rotation matrix.
kin::Vec3 so3_log(const kin::Mat3& r);

}  // namespace gazed::control
