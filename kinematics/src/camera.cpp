#include "gazed/kinematics/camera.hpp"

#include <algorithm>
#include <cmath>

namespace gazed::kin {

Eigen::Matrix4d camera_matrix(const CameraIntrinsics& cam) {
  Eigen::Matrix4d c;
  c << cam.f, 0, 0, 0,         //
      0, cam.f * cam.s, 0, 0,  //
      0, 0, cam.f, 0,          //
      0, 0, 1, 0;
  return c;
}

Pixel project(const CameraIntrinsics& cam, const Transform& lab_from_camera,
              const Vec3& point_lab) {
  const Vec3 p = rigid_inverse(lab_from_camera) * point_lab;
  Pixel px;
  px.in_front = p.z() > 0;
  if (!px.in_front) return px;
  // norm(C p) = (f x/z, f s y/z), then P shifts the origin to the image corner.
  px.xy = Vec2(cam.f * p.x() / p.z() + cam.phys_pixel_shift,
               cam.f * cam.s * p.y() / p.z() + cam.phys_pixel_shift);
  return px;
}

Vec3 ray_in_camera(const CameraIntrinsics& cam, const Vec2& pixel) {
  const double xt = pixel.x() - cam.phys_pixel_shift, yt = pixel.y() - cam.phys_pixel_shift;
  return Vec3(xt, yt / cam.s, cam.f).normalized();
}

namespace {

struct Ray {
  Vec3 origin, dir;
};

Ray lab_ray(const CameraIntrinsics& cam, const StereoView& v) {
  return Ray{v.lab_from_camera.translation(),
             v.lab_from_camera.linear() * ray_in_camera(cam, v.pixel)};
}

/// TR259 12: a_L, a_R minimising |a_L u_L - (delta + a_R u_R)|, with the origin at L_L.
bool closest_points(const Ray& l, const Ray& r, Vec3& on_l, Vec3& on_r) {
  const Vec3 delta = r.origin - l.origin;
  const double ulr = l.dir.dot(r.dir);
  const double denom = 1.0 - ulr * ulr;
  if (denom < 1e-14) return false;
  const double a_l = (l.dir.dot(delta) - ulr * r.dir.dot(delta)) / denom;
  const double a_r = (-r.dir.dot(delta) + ulr * l.dir.dot(delta)) / denom;
  on_l = l.origin + a_l * l.dir;
  on_r = r.origin + a_r * r.dir;
  return true;
}

bool views_finite(std::span<const StereoView> views) {
  return std::all_of(views.begin(), views.end(), [](const StereoView& v) {
    return v.pixel.allFinite() && v.lab_from_camera.matrix().allFinite();
  });
}

/// The largest closest-approach gap over pairs of rays; false if a pair is parallel.
bool max_gap(const CameraIntrinsics& cam, std::span<const StereoView> views, double& gap) {
  gap = 0;
  for (std::size_t i = 0; i < views.size(); ++i)
    for (std::size_t j = i + 1; j < views.size(); ++j) {
      Vec3 a, b;
      if (!closest_points(lab_ray(cam, views[i]), lab_ray(cam, views[j]), a, b)) return false;
      gap = std::max(gap, (a - b).norm());
    }
  return true;
}

}  // namespace

StereoResult triangulate_pseudoinverse(const CameraIntrinsics& cam,
                                       std::span<const StereoView> views) {
  StereoResult res;
  if (views.size() < 2) {
    res.status = StereoStatus::too_few_views;
    return res;
  }
  if (!views_finite(views)) {
    res.status = StereoStatus::non_finite_input;
    return res;
  }
  Eigen::MatrixXd x(2 * views.size(), 3);
  Eigen::VectorXd y(2 * views.size());
  const double f = cam.f, fs = cam.f * cam.s;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Eigen::Matrix4d t = rigid_inverse(views[i].lab_from_camera).matrix();  // camera_from_lab
    const double xt = views[i].pixel.x() - cam.phys_pixel_shift;
    const double yt = views[i].pixel.y() - cam.phys_pixel_shift;
    const auto r0 = static_cast<Eigen::Index>(2 * i), r1 = r0 + 1;
    for (int c = 0; c < 3; ++c) {
      x(r0, c) = xt * t(2, c) - f * t(0, c);
      x(r1, c) = yt * t(2, c) - fs * t(1, c);
    }
    y(r0) = f * t(0, 3) - xt * t(2, 3);
    y(r1) = fs * t(1, 3) - yt * t(2, 3);
  }
  const auto qr = x.colPivHouseholderQr();
  if (qr.rank() < 3) {
    res.status = StereoStatus::degenerate;
    return res;
  }
  res.point_lab = qr.solve(y);
  if (!max_gap(cam, views, res.gap_mm)) res.status = StereoStatus::degenerate;
  return res;
}

StereoResult triangulate_midpoint(const CameraIntrinsics& cam, const StereoView& left,
                                  const StereoView& right) {
  StereoResult res;
  const StereoView both[2] = {left, right};
  if (!views_finite(both)) {
    res.status = StereoStatus::non_finite_input;
    return res;
  }
  Vec3 a, b;
  if (!closest_points(lab_ray(cam, left), lab_ray(cam, right), a, b)) {
    res.status = StereoStatus::degenerate;
    return res;
  }
  res.point_lab = 0.5 * (a + b);
  res.gap_mm = (a - b).norm();
  return res;
}

}  // namespace gazed::kin
