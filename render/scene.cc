#include "render/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace kytoon::render {

Eigen::Matrix4f view_matrix(const Camera& c) {
  const Vec3f f = (c.target - c.eye).normalized();
  const Vec3f s = f.cross(c.up).normalized();
  const Vec3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(c.eye);
  m(1, 3) = -u.dot(c.eye);
  m(2, 3) = f.dot(c.eye);
  return m;
}

Eigen::Matrix4f projection_matrix(const Camera& c, float aspect) {
  const float t = 1.0f / std::tan(0.5f * c.fov_y_deg * std::numbers::pi_v<float> / 180.0f);
  const float n = c.near_m, f = c.far_m;
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (f + n) / (n - f);
  m(2, 3) = 2.0f * f * n / (n - f);
  m(3, 2) = -1.0f;
  return m;
}

Projected project(const Camera& camera, int width, int height, const Vec3f& p) {
  const Eigen::Vector4f eye = view_matrix(camera) * p.homogeneous();
  const Eigen::Vector4f clip =
      projection_matrix(camera, static_cast<float>(width) / static_cast<float>(height)) * eye;
  const float ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  return {0.5f * (ndc_x + 1.0f) * static_cast<float>(width),
          0.5f * (1.0f - ndc_y) * static_cast<float>(height), -eye.z()};
}

}  // namespace kytoon::render
