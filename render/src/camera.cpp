#include "auriga/render/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "check.hpp"

namespace auriga::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

void validate(const CameraConfig& c) {
  using detail::check_range;
  using detail::fail;
  const std::string s = "camera";
  check_range(s, "width_px", c.width_px, 16, 8192);
  check_range(s, "height_px", c.height_px, 16, 8192);
  if (c.fx_px == 0.0) check_range(s, "hfov_deg", c.hfov_deg, 1, 170);
  check_range(s, "fx_px", c.fx_px, 0, 1e6);
  check_range(s, "fy_px", c.fy_px, 0, 1e6);
  if (c.fy_px > 0 && c.fx_px == 0) fail(s, "fy_px", c.fy_px, "needs fx_px > 0 too");
  if (!(c.cx_px < 0) && c.cx_px > c.width_px) fail(s, "cx_px", c.cx_px, "must lie inside the image");
  if (!(c.cy_px < 0) && c.cy_px > c.height_px) fail(s, "cy_px", c.cy_px, "must lie inside the image");
  check_range(s, "mount_x_m", c.mount_x_m, -2, 2);
  check_range(s, "mount_y_m", c.mount_y_m, -2, 2);
  check_range(s, "mount_z_m", c.mount_z_m, 0.005, 5);
  check_range(s, "pitch_deg", c.pitch_deg, -89, 89);
  check_range(s, "yaw_deg", c.yaw_deg, -180, 180);
  check_range(s, "roll_deg", c.roll_deg, -180, 180);
  check_range(s, "distortion", c.distortion, -10, 10);
  check_range(s, "near_m", c.near_m, 1e-4, 10);
  check_range(s, "far_m", c.far_m, 0.1, 1e4);
  if (c.far_m <= c.near_m * 2) fail(s, "far_m", c.far_m, "must be > 2 * near_m");
}

Eigen::Isometry3d world_from_vehicle(const VehiclePose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
  t.linear() = (Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(p.pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(p.roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

CameraModel::CameraModel(const CameraConfig& config) : config_(config) {
  validate(config_);
  const double w = config_.width_px, h = config_.height_px;
  fx_ = config_.fx_px > 0 ? config_.fx_px : 0.5 * w / std::tan(0.5 * config_.hfov_deg * kDeg);
  fy_ = config_.fy_px > 0 ? config_.fy_px : fx_;
  cx_ = config_.cx_px >= 0 ? config_.cx_px : 0.5 * (w - 1.0);
  cy_ = config_.cy_px >= 0 ? config_.cy_px : 0.5 * (h - 1.0);

  // the one conversion between REP-103 (x forward, y left, z up) and the OpenCV optical
  // frame (x right, y down, z forward): columns are the optical axes in the vehicle frame
  Eigen::Matrix3d base;
  base.col(0) = Eigen::Vector3d(0, -1, 0);
  base.col(1) = Eigen::Vector3d(0, 0, -1);
  base.col(2) = Eigen::Vector3d(1, 0, 0);
  const Eigen::Matrix3d mount = (Eigen::AngleAxisd(config_.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(config_.pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(config_.roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  vehicle_from_camera_.linear() = mount * base;
  vehicle_from_camera_.translation() = Eigen::Vector3d(config_.mount_x_m, config_.mount_y_m, config_.mount_z_m);
}

cv::Mat CameraModel::camera_matrix() const {
  return (cv::Mat_<double>(3, 3) << fx_, 0, cx_, 0, fy_, cy_, 0, 0, 1);
}

cv::Mat CameraModel::distortion_coeffs() const {
  const auto& d = config_.distortion;
  return (cv::Mat_<double>(1, 5) << d[0], d[1], d[2], d[3], d[4]);
}

bool CameraModel::has_distortion() const {
  return std::any_of(config_.distortion.begin(), config_.distortion.end(), [](double v) { return v != 0.0; });
}

Eigen::Isometry3d CameraModel::camera_from_world(const VehiclePose& pose) const {
  return (world_from_vehicle(pose) * vehicle_from_camera_).inverse();
}

Eigen::Vector2d CameraModel::project_ideal(const Eigen::Vector3d& p) const {
  return {fx_ * p.x() / p.z() + cx_, fy_ * p.y() / p.z() + cy_};
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& ideal) const {
  const auto& d = config_.distortion;
  const double x = (ideal.x() - cx_) / fx_, y = (ideal.y() - cy_) / fy_;
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {fx_ * xd + cx_, fy_ * yd + cy_};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& distorted) const {
  const auto& d = config_.distortion;
  const double xd = (distorted.x() - cx_) / fx_, yd = (distorted.y() - cy_) / fy_;
  double x = xd, y = yd;
  // fixed-point iteration (as cv::undistortPoints), run to convergence
  for (int i = 0; i < 200; ++i) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    const double nx = (xd - dx) / radial, ny = (yd - dy) / radial;
    const double change = std::abs(nx - x) + std::abs(ny - y);
    x = nx;
    y = ny;
    if (change * fx_ < 1e-7) break;
  }
  return {fx_ * x + cx_, fy_ * y + cy_};
}

bool CameraModel::project(const Eigen::Vector3d& p_world, const VehiclePose& pose, Eigen::Vector2d* px) const {
  const Eigen::Vector3d p = camera_from_world(pose) * p_world;
  if (p.z() <= 1e-9) return false;
  *px = distort(project_ideal(p));
  return true;
}

Eigen::Vector2d CameraModel::forward_vanishing_point() const {
  const Eigen::Vector3d d = vehicle_from_camera_.linear().transpose() * Eigen::Vector3d::UnitX();
  return project_ideal(d);
}

Distorter::Distorter(const CameraModel& camera) {
  const int w = camera.width(), h = camera.height();
  ideal_size_ = cv::Size(w, h);
  ideal_c_ = {camera.cx(), camera.cy()};
  active_ = camera.has_distortion();
  if (!active_) return;
  cv::Mat mx(h, w, CV_32F), my(h, w, CV_32F);
  double min_x = 0, min_y = 0, max_x = w - 1, max_y = h - 1;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector2d p = camera.undistort({u, v});
      mx.at<float>(v, u) = static_cast<float>(p.x());
      my.at<float>(v, u) = static_cast<float>(p.y());
      min_x = std::min(min_x, p.x());
      max_x = std::max(max_x, p.x());
      min_y = std::min(min_y, p.y());
      max_y = std::max(max_y, p.y());
    }
  }
  // render the ideal image large enough for every sample (within 1.5x per side)
  const int left = std::min(static_cast<int>(std::ceil(-min_x)) + 2, w / 2);
  const int right = std::min(static_cast<int>(std::ceil(max_x - (w - 1))) + 2, w / 2);
  const int top = std::min(static_cast<int>(std::ceil(-min_y)) + 2, h / 2);
  const int bottom = std::min(static_cast<int>(std::ceil(max_y - (h - 1))) + 2, h / 2);
  ideal_size_ = cv::Size(w + left + right, h + top + bottom);
  ideal_c_ = {camera.cx() + left, camera.cy() + top};
  mx += static_cast<float>(left);
  my += static_cast<float>(top);
  map1_ = mx;
  map2_ = my;
  cv::convertMaps(mx, my, fixed1_, fixed2_, CV_16SC2);
}

void Distorter::apply(const cv::Mat& ideal, cv::Mat& out, int interpolation) const {
  if (!active_) {
    out = ideal;
    return;
  }
  if (interpolation == cv::INTER_NEAREST)
    cv::remap(ideal, out, map1_, map2_, cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  else
    cv::remap(ideal, out, fixed1_, fixed2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

}  // namespace auriga::render
