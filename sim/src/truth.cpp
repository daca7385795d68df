#include "gazed/sim/truth.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::sim {

TruthEvaluator::TruthEvaluator(const kin::HeadModel& head) : g_(head.geometry()) {
  // tool_from_eye_left is constant: read it off the chain at any location.
  const kin::Loc any{};
  const kin::Transform tool_from_eye =
      kin::rigid_inverse(head.lab_from_tool(any)) * head.lab_from_eye(any, kin::Side::left);
  eye_from_tool_rotation_ = tool_from_eye.linear().transpose();
  eye_origin_in_tool_ = tool_from_eye.translation();
  right_minus_left_ = g_.right_offset - g_.left_offset;
}

GazeErrors TruthEvaluator::evaluate(const ArmPose& pose, const kin::HeadAngles& m,
                                    const kin::Vec3& target) const {
  // The target in the left EYE frame; the right EYE is the left shifted along x.
  const kin::Vec3 in_tool = pose.lab_from_tool.transpose() * (target - pose.position_lab);
  const kin::Vec3 e_left = eye_from_tool_rotation_ * (in_tool - eye_origin_in_tool_);
  const double ct = std::cos(m.tilt), st = std::sin(m.tilt);
  GazeErrors out;
  for (int side = 0; side < 2; ++side) {
    const double pan = side == 0 ? m.pan_left : m.pan_right;
    const kin::Vec3 e =
        side == 0 ? e_left : kin::Vec3(e_left.x() - right_minus_left_, e_left.y(), e_left.z());
    // TR259 6: camera = Rot_x(tilt) Trans(0, ALT, 0) Rot_y(pan) Trans(0, 0, AZ) in EYE.
    const double cp = std::cos(pan), sp = std::sin(pan);
    const kin::Vec3 local_axis(sp, 0.0, cp);
    const kin::Vec3 local_origin(g_.az_offset * sp, g_.alt_offset, g_.az_offset * cp);
    auto rot_x = [&](const kin::Vec3& v) {
      return kin::Vec3(v.x(), ct * v.y() - st * v.z(), st * v.y() + ct * v.z());
    };
    const kin::Vec3 axis = rot_x(local_axis);
    const kin::Vec3 d = e - rot_x(local_origin);
    const double along = axis.dot(d);
    const double across = axis.cross(d).norm();
    out.angle_rad[static_cast<std::size_t>(side)] = std::atan2(across, along);
    out.distance_mm[static_cast<std::size_t>(side)] = along >= 0 ? across : d.norm();
  }
  return out;
}

ErrorStats ErrorAccumulator::stats() const { return stats_of(deg_, 0, 2); }

ErrorStats ErrorAccumulator::stats(std::size_t side) const {
  std::vector<float> one;
  one.reserve(samples());
  for (std::size_t i = side; i < deg_.size(); i += 2) one.push_back(deg_[i]);
  return stats_of(std::move(one), side, 1);
}

ErrorStats ErrorAccumulator::stats_of(std::vector<float> values, std::size_t first_side,
                                      std::size_t sides) const {
  ErrorStats s;
  const std::size_t n = values.size();
  s.samples = n;
  if (n == 0) return s;
  double sum = 0, sum_sq = 0, sum_sq_mm = 0;
  for (std::size_t side = first_side; side < first_side + sides; ++side) {
    sum += sum_deg_[side];
    sum_sq += sum_sq_deg_[side];
    sum_sq_mm += sum_sq_mm_[side];
    s.max_deg = std::max(s.max_deg, max_deg_[side]);
    s.max_mm = std::max(s.max_mm, max_mm_[side]);
  }
  const double dn = static_cast<double>(n);
  s.rms_deg = std::sqrt(sum_sq / dn);
  s.mean_deg = sum / dn;
  s.rms_mm = std::sqrt(sum_sq_mm / dn);
  // The drift first (in sequence order), then the p95 reorders the values.
  const std::size_t tenth = std::min(n, std::max<std::size_t>(2, n / 10));
  double first = 0, last = 0;
  for (std::size_t i = 0; i < tenth; ++i) {
    first += static_cast<double>(values[i]);
    last += static_cast<double>(values[n - 1 - i]);
  }
  s.drift_deg = (last - first) / static_cast<double>(tenth);
  const auto k = std::min(n - 1, static_cast<std::size_t>(std::ceil(0.95 * dn)) - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  s.p95_deg = static_cast<double>(values[k]);
  return s;
}

}  // namespace gazed::sim
