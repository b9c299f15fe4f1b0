// Pinhole camera with a mount pose on the vehicle and Brown-Conrady lens distortion.
//
// Frames: world and vehicle are REP-103 (vehicle x forward, y left, z up, origin on the
// ground). The camera's optical frame is OpenCV's (x right, y down, z forward); the one
// place that converts between the two is `CameraModel::vehicle_from_camera()`.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace auriga::render {

/// Intrinsics, mount and lens of the car's camera. Defaults: the BFMC car's camera.
struct CameraConfig {
  int width_px = 640;           // image width
  int height_px = 480;          // image height
  double hfov_deg = 62.2;       // horizontal field of view; used when fx_px == 0
  double fx_px = 0.0;           // focal length in pixels; 0 = derive from hfov_deg
  double fy_px = 0.0;           // 0 = same as fx
  double cx_px = -1.0;          // principal point; < 0 = image centre ((width-1)/2)
  double cy_px = -1.0;          // < 0 = image centre ((height-1)/2)
  double mount_x_m = 0.0;       // camera position on the vehicle: forward of the vehicle origin
  double mount_y_m = 0.0;       // left of the vehicle origin
  double mount_z_m = 0.2;       // above the ground
  double pitch_deg = 15.0;      // tilt below the horizon (positive looks down)
  double yaw_deg = 0.0;         // pan to the left
  double roll_deg = 0.0;        // roll about the optical axis (positive turns the image clockwise)
  std::array<double, 5> distortion = {0, 0, 0, 0, 0};  // k1, k2, p1, p2, k3 (OpenCV order)
  double near_m = 0.01;         // near clipping distance
  double far_m = 60.0;          // far clipping distance
};

template <class Ar>
void fields(Ar& ar, CameraConfig& c) {
  ar("width_px", c.width_px, "px", 16, 8192, "image width");
  ar("height_px", c.height_px, "px", 16, 8192, "image height");
  ar("hfov_deg", c.hfov_deg, "deg", 1, 170, "horizontal field of view, used when fx_px = 0");
  ar("fx_px", c.fx_px, "px", 0, 1e6, "focal length; 0 = from hfov_deg");
  ar("fy_px", c.fy_px, "px", 0, 1e6, "vertical focal length; 0 = fx_px");
  ar("cx_px", c.cx_px, "px", -1, 1e5, "principal point x; negative = image centre");
  ar("cy_px", c.cy_px, "px", -1, 1e5, "principal point y; negative = image centre");
  ar("mount_x_m", c.mount_x_m, "m", -2, 2, "camera forward of the vehicle origin");
  ar("mount_y_m", c.mount_y_m, "m", -2, 2, "camera left of the vehicle origin");
  ar("mount_z_m", c.mount_z_m, "m", 0.005, 5, "camera height above the ground");
  ar("pitch_deg", c.pitch_deg, "deg", -89, 89, "tilt below the horizon, positive down");
  ar("yaw_deg", c.yaw_deg, "deg", -180, 180, "pan to the left");
  ar("roll_deg", c.roll_deg, "deg", -180, 180, "roll about the optical axis");
  ar("distortion", c.distortion, "", -10, 10, "k1, k2, p1, p2, k3 (OpenCV order)");
  ar("near_m", c.near_m, "m", 1e-4, 10, "near clipping distance");
  ar("far_m", c.far_m, "m", 0.1, 1e4, "far clipping distance");
}

/// Throws std::invalid_argument "camera.field = value: rule".
void validate(const CameraConfig& c);

/// Pose of the vehicle frame in the world: position of the origin (on the ground) and
/// yaw / pitch / roll (Z-Y-X, REP-103; positive pitch is nose down).
struct VehiclePose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

/// World-from-vehicle transform of a pose.
Eigen::Isometry3d world_from_vehicle(const VehiclePose& pose);

/// The camera model: intrinsics, mount, distortion; projection of world points.
class CameraModel {
 public:
  explicit CameraModel(const CameraConfig& config);  // validates

  const CameraConfig& config() const { return config_; }
  int width() const { return config_.width_px; }
  int height() const { return config_.height_px; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  /// 3x3 CV_64F camera matrix and 1x5 CV_64F distortion vector (for cv::undistort etc.).
  cv::Mat camera_matrix() const;
  cv::Mat distortion_coeffs() const;
  bool has_distortion() const;

  /// Pose of the OpenCV optical frame in the vehicle frame (the single frame conversion).
  const Eigen::Isometry3d& vehicle_from_camera() const { return vehicle_from_camera_; }
  /// OpenCV optical frame from world, for a vehicle pose.
  Eigen::Isometry3d camera_from_world(const VehiclePose& pose) const;

  /// Pixel of a point in the optical frame without distortion (z must be > 0).
  Eigen::Vector2d project_ideal(const Eigen::Vector3d& p_camera) const;
  /// Applies the lens distortion to an ideal pixel.
  Eigen::Vector2d distort(const Eigen::Vector2d& ideal_px) const;
  /// Inverse of `distort` (fixed-point iteration to 1e-6 px).
  Eigen::Vector2d undistort(const Eigen::Vector2d& distorted_px) const;
  /// Where a world point appears in the output frame (distortion included); nullopt-like:
  /// returns false when the point is behind the camera.
  bool project(const Eigen::Vector3d& p_world, const VehiclePose& pose, Eigen::Vector2d* px) const;

  /// Horizon line's vanishing point of the vehicle's forward direction (ideal pixels).
  Eigen::Vector2d forward_vanishing_point() const;

 private:
  CameraConfig config_;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
  Eigen::Isometry3d vehicle_from_camera_ = Eigen::Isometry3d::Identity();
};

/// Applies a camera's lens distortion to ideal (pinhole) renders with cv::remap. The map
/// is built once. The ideal image may be larger than the output (see `ideal_size`), so the
/// distorted frame has no black corners.
class Distorter {
 public:
  explicit Distorter(const CameraModel& camera);
  bool active() const { return active_; }
  /// Size and principal point of the ideal image to render (same fx, fy as the camera).
  cv::Size ideal_size() const { return ideal_size_; }
  Eigen::Vector2d ideal_principal_point() const { return ideal_c_; }
  /// `ideal` (ideal_size) to the output frame; interpolation: cv::INTER_LINEAR or INTER_NEAREST.
  void apply(const cv::Mat& ideal, cv::Mat& out, int interpolation) const;

 private:
  bool active_ = false;
  cv::Size ideal_size_;
  Eigen::Vector2d ideal_c_;
  cv::Mat map1_, map2_;      // float maps (nearest: labels)
  cv::Mat fixed1_, fixed2_;  // fixed-point maps (bilinear: images)
};

}  // namespace auriga::render
