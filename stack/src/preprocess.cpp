#include "auriga/stack/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace auriga::stack {
namespace {

template <class T>
[[noreturn]] void fail(const std::string& key, const T& value, const std::string& rule) {
  std::ostringstream ss;
  ss << key << " = " << value << ": " << rule;
  throw std::invalid_argument(ss.str());
}

void check_range(const std::string& key, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream rule;
    rule << "must be within [" << lo << ", " << hi << "]";
    fail(key, v, rule.str());
  }
}

cv::Matx33d intrinsic_matrix(const CameraModel& c) {
  return {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0};
}

// OpenCV's rational + tangential model on normalized coordinates
cv::Point2d distort(const std::vector<double>& d, double x, double y) {
  auto k = [&](size_t i) { return i < d.size() ? d[i] : 0.0; };
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1.0 + k(0) * r2 + k(1) * r4 + k(4) * r6) / (1.0 + k(5) * r2 + k(6) * r4 + k(7) * r6);
  const double xd = x * radial + 2.0 * k(2) * x * y + k(3) * (r2 + 2.0 * x * x);
  const double yd = y * radial + k(2) * (r2 + 2.0 * y * y) + 2.0 * k(3) * x * y;
  return {xd, yd};
}

cv::Matx33d birds_eye_to_ground(const BirdsEyeConfig& c) {
  // (col, row, 1) -> (x, y, 1): x = x_max - (row + 0.5) res, y = y_half - (col + 0.5) res
  const double r = c.m_per_px;
  return {0.0, -r, c.x_max_m - 0.5 * r, -r, 0.0, c.y_half_width_m - 0.5 * r, 0.0, 0.0, 1.0};
}

// Ground -> undistorted image from the four point pairs, with its sign chosen so that the scale w
// of (u w, v w, w) is positive in front of the camera. getPerspectiveTransform normalizes the
// matrix to h33 = 1, the scale at the vehicle-frame origin: when the origin is behind the camera
// (a dash camera whose nearest ground is metres ahead of the rear axle) that flips every seen
// point to w < 0. The four ground points are seen, so they are in front: their w decides the
// sign. Mixed signs mean the horizon crosses the four points, which no camera sees: an error.
cv::Matx33d point_pair_homography(const BirdsEyeConfig& c) {
  std::vector<cv::Point2f> ground, image;
  for (int i = 0; i < 4; ++i) {
    ground.emplace_back(static_cast<float>(c.ground_points_m[2 * i]), static_cast<float>(c.ground_points_m[2 * i + 1]));
    image.emplace_back(static_cast<float>(c.image_points_px[2 * i]), static_cast<float>(c.image_points_px[2 * i + 1]));
  }
  const cv::Mat h = cv::getPerspectiveTransform(ground, image);
  cv::Matx33d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = h.at<double>(i, j);
  int in_front = 0, behind = 0;
  double w_max = 0.0;
  for (const auto& g : ground) {
    const double w = m(2, 0) * g.x + m(2, 1) * g.y + m(2, 2);
    w_max = std::max(w_max, std::abs(w));
    in_front += w > 0.0;
    behind += w < 0.0;
  }
  bool finite = true;
  for (int i = 0; i < 9; ++i) finite = finite && std::isfinite(m.val[i]);
  if (!finite || w_max == 0.0)
    fail("birds_eye.image_points_px", "(degenerate)", "the four image points give no homography (no three may be collinear)");
  for (const auto& g : ground) {
    const double w = m(2, 0) * g.x + m(2, 1) * g.y + m(2, 2);
    if (std::abs(w) < 1e-9 * w_max || (in_front && behind))
      fail("birds_eye.image_points_px", "(the horizon crosses the four points)",
           "no camera sees birds_eye.ground_points_m like that: is a pair of points swapped?");
  }
  return behind ? m * -1.0 : m;
}

}  // namespace

void validate(const MountPose& c) {
  check_range("mount.height_m", c.height_m, 0.01, 5.0);
  check_range("mount.pitch_rad", c.pitch_rad, -0.2, 1.5);
  check_range("mount.x_m", c.x_m, -2.0, 2.0);
  check_range("mount.y_m", c.y_m, -1.0, 1.0);
}

void validate(const CameraModel& c) {
  if (c.width < 1 || c.width > 16384) fail("camera.width", c.width, "must be within [1, 16384]");
  if (c.height < 1 || c.height > 16384) fail("camera.height", c.height, "must be within [1, 16384]");
  check_range("camera.fx", c.fx, 1.0, 1e5);
  check_range("camera.fy", c.fy, 1.0, 1e5);
  check_range("camera.cx", c.cx, -1e4, 2e4);
  check_range("camera.cy", c.cy, -1e4, 2e4);
  const size_t n = c.distortion.size();
  if (!(n == 0 || n == 4 || n == 5 || n == 8))
    fail("camera.distortion size", n, "must be 0, 4, 5 or 8 coefficients (k1, k2, p1, p2[, k3[, k4, k5, k6]])");
  for (size_t i = 0; i < n; ++i) check_range("camera.distortion[" + std::to_string(i) + "]", c.distortion[i], -100.0, 100.0);
  validate(c.mount);
}

void validate(const BirdsEyeConfig& c) {
  check_range("birds_eye.m_per_px", c.m_per_px, 0.001, 0.1);
  check_range("birds_eye.x_min_m", c.x_min_m, 0.0, 10.0);
  check_range("birds_eye.x_max_m", c.x_max_m, 0.01, 20.0);
  check_range("birds_eye.y_half_width_m", c.y_half_width_m, 0.01, 10.0);
  if (c.x_max_m <= c.x_min_m) fail("birds_eye.x_max_m", c.x_max_m, "must exceed birds_eye.x_min_m");
  const double rows = (c.x_max_m - c.x_min_m) / c.m_per_px, cols = 2.0 * c.y_half_width_m / c.m_per_px;
  if (rows < 8 || cols < 8) fail("birds_eye.m_per_px", c.m_per_px, "the bird's-eye image must be at least 8x8 px");
  if (rows * cols > 4e6) fail("birds_eye.m_per_px", c.m_per_px, "the bird's-eye image must stay under 4 Mpx");
  if (c.source == BirdsEyeSource::PointPairs) {
    if (c.image_points_px.size() != 8) fail("birds_eye.image_points_px size", c.image_points_px.size(), "must be 8 (four u, v pairs)");
    if (c.ground_points_m.size() != 8) fail("birds_eye.ground_points_m size", c.ground_points_m.size(), "must be 8 (four x, y pairs)");
    for (size_t i = 0; i < 8; ++i) {
      check_range("birds_eye.image_points_px[" + std::to_string(i) + "]", c.image_points_px[i], -1e5, 1e5);
      check_range("birds_eye.ground_points_m[" + std::to_string(i) + "]", c.ground_points_m[i], -100.0, 100.0);
    }
    // the four ground points must span an area (no three collinear)
    for (int skip = 0; skip < 4; ++skip) {
      std::vector<cv::Point2d> p;
      for (int i = 0; i < 4; ++i)
        if (i != skip) p.emplace_back(c.ground_points_m[2 * i], c.ground_points_m[2 * i + 1]);
      const double area = std::abs((p[1] - p[0]).cross(p[2] - p[0]));
      if (area < 1e-6) fail("birds_eye.ground_points_m", "(collinear)", "no three of the four points may be collinear");
    }
    // the region must have ground in front of the camera the pairs describe
    const cv::Matx33d m = point_pair_homography(c);
    bool any_in_front = false;
    for (double x : {c.x_min_m, c.x_max_m})
      for (double y : {-c.y_half_width_m, c.y_half_width_m})
        any_in_front = any_in_front || m(2, 0) * x + m(2, 1) * y + m(2, 2) > 0.0;
    if (!any_in_front) {
      std::ostringstream what;
      what << "the region birds_eye.x_min_m..x_max_m = " << c.x_min_m << ".." << c.x_max_m
           << " m lies behind the camera of birds_eye.image_points_px/ground_points_m";
      fail("birds_eye.x_max_m", c.x_max_m, what.str());
    }
  }
}

void validate(const BinarizeConfig& c) {
  check_range("binarize.background_window_m", c.background_window_m, 0.001, 1.0);
  check_range("binarize.contrast_min", c.contrast_min, 0.0, 255.0);
  check_range("binarize.lightness_min", c.lightness_min, 0.0, 255.0);
  check_range("binarize.gradient_min", c.gradient_min, 0.0, 1020.0);
  check_range("binarize.gradient_reach_m", c.gradient_reach_m, 0.0, 0.2);
  check_range("binarize.glare_contrast_min", c.glare_contrast_min, 0.0, 255.0);
  check_range("binarize.glare_background_min", c.glare_background_min, 0.0, 255.0);
  check_range("binarize.view_border_m", c.view_border_m, 0.0, 0.2);
  check_range("binarize.glare_contrast_max", c.glare_contrast_max, c.glare_contrast_min, 255.0);
}

void validate(const PreprocessConfig& c) {
  validate(c.camera);
  validate(c.birds_eye);
  validate(c.binarize);
}

cv::Matx33d ground_homography(const CameraModel& c) {
  // camera axes in the vehicle frame (pitch down by p): z = (cos p, 0, -sin p), x = (0, -1, 0),
  // y = z cross x = (-sin p, 0, -cos p); camera coordinates of a ground point (x, y, 0) are affine in (x, y)
  const double s = std::sin(c.mount.pitch_rad), co = std::cos(c.mount.pitch_rad);
  const double h = c.mount.height_m, x0 = c.mount.x_m, y0 = c.mount.y_m;
  const cv::Matx33d m(0.0, -1.0, y0,                   // x_c = -(y - y0)
                      -s, 0.0, s * x0 + h * co,        // y_c = -s (x - x0) + h cos p
                      co, 0.0, -co * x0 + h * s);      // z_c = cos p (x - x0) + h sin p
  return intrinsic_matrix(c) * m;
}

BirdsEye::BirdsEye(const BirdsEyeConfig& config, const cv::Matx33d& ground_to_image)
    : cols_(static_cast<int>(std::lround(2.0 * config.y_half_width_m / config.m_per_px))),
      rows_(static_cast<int>(std::lround((config.x_max_m - config.x_min_m) / config.m_per_px))),
      m_per_px_(config.m_per_px),
      x_min_m_(config.x_max_m - rows_ * config.m_per_px),
      x_max_m_(config.x_max_m),
      y_half_width_m_(0.5 * cols_ * config.m_per_px),
      ground_to_image_(ground_to_image) {
  BirdsEyeConfig exact = config;
  exact.y_half_width_m = y_half_width_m_;
  bev_to_image_ = ground_to_image_ * birds_eye_to_ground(exact);
}

bool BirdsEye::ground_to_image(double x_m, double y_m, cv::Point2d& px) const {
  const cv::Vec3d p = ground_to_image_ * cv::Vec3d(x_m, y_m, 1.0);
  if (!(p[2] > 1e-9)) return false;
  px = {p[0] / p[2], p[1] / p[2]};
  return true;
}

Preprocessor::Preprocessor(const PreprocessConfig& config) : config_(config) {
  validate(config_);
  const CameraModel& cam = config_.camera;
  const cv::Matx33d g = config_.birds_eye.source == BirdsEyeSource::CameraModel
                            ? ground_homography(cam)
                            : point_pair_homography(config_.birds_eye);
  birds_eye_ = BirdsEye(config_.birds_eye, g);
  const cv::Size size(cam.width, cam.height);
  const cv::Matx33d k = intrinsic_matrix(cam);
  bool has_distortion = false;
  for (double d : cam.distortion) has_distortion = has_distortion || d != 0.0;
  if (has_distortion) {
    const cv::Mat dist = cv::Mat(cam.distortion, true).reshape(1, 1);
    cv::initUndistortRectifyMap(k, dist, cv::noArray(), k, size, CV_16SC2, undistort_map1_, undistort_map2_);
  }

  // per bird's-eye pixel: the undistorted and the raw (distorted) source positions
  const cv::Matx33d h = birds_eye_.birds_eye_to_image();
  const cv::Matx33d kinv = k.inv();
  const int rows = birds_eye_.rows(), cols = birds_eye_.cols();
  cv::Mat warp_x(rows, cols, CV_32F), warp_y(rows, cols, CV_32F);
  cv::Mat fused_x(rows, cols, CV_32F), fused_y(rows, cols, CV_32F);
  valid_mask_.create(rows, cols, CV_8U);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const cv::Vec3d p = h * cv::Vec3d(c, r, 1.0);
      float u = -1e5f, v = -1e5f, ud = -1e5f, vd = -1e5f;
      bool inside = false;
      if (p[2] > 1e-9) {
        const double uu = p[0] / p[2], vv = p[1] / p[2];
        if (std::abs(uu) < 1e6 && std::abs(vv) < 1e6) {
          u = static_cast<float>(uu);
          v = static_cast<float>(vv);
          const cv::Vec3d n = kinv * cv::Vec3d(uu, vv, 1.0);
          const cv::Point2d d = has_distortion ? distort(cam.distortion, n[0], n[1]) : cv::Point2d(n[0], n[1]);
          ud = static_cast<float>(cam.fx * d.x + cam.cx);
          vd = static_cast<float>(cam.fy * d.y + cam.cy);
          inside = uu >= 0.0 && vv >= 0.0 && uu <= cam.width - 1.0 && vv <= cam.height - 1.0 && ud >= 0.0 &&
                   vd >= 0.0 && ud <= cam.width - 1.0 && vd <= cam.height - 1.0;
        }
      }
      warp_x.at<float>(r, c) = u;
      warp_y.at<float>(r, c) = v;
      fused_x.at<float>(r, c) = ud;
      fused_y.at<float>(r, c) = vd;
      valid_mask_.at<uchar>(r, c) = inside ? 255 : 0;
    }
  }
  cv::convertMaps(warp_x, warp_y, warp_map1_, warp_map2_, CV_16SC2);
  cv::convertMaps(fused_x, fused_y, fused_map1_, fused_map2_, CV_16SC2);
  // drop the gradient of the view border: keep pixels at least the gradient reach inside. The
  // image's own edges are where the region of interest is cut, not where the view ends (the
  // ground goes on beyond them): no border there; clearing one took the nearest and the
  // farthest 4 cm off every marking
  // farthest 4 cm off every marking. The fused order binarizes in the bird's-eye view with the
  // pixels outside it left out of the morphology (`binarize`), so only the border pixel itself,
  // which the bilinear warp blends with the outside, is cleared: paint that runs along the
  // view's side (the inner marking of a curve entry) is kept
  const int margin = config_.order == PreprocessOrder::Fused
                         ? std::max(1, static_cast<int>(std::lround(config_.binarize.view_border_m / config_.birds_eye.m_per_px)))
                         : 2 + static_cast<int>(std::lround(config_.binarize.gradient_reach_m / config_.birds_eye.m_per_px));
  cv::erode(valid_mask_, binary_mask_, cv::getStructuringElement(cv::MORPH_RECT, {2 * margin + 1, 2 * margin + 1}),
            {-1, -1}, 1, cv::BORDER_REPLICATE);
  cv::bitwise_not(valid_mask_, outside_mask_);

  // full-frame scale at the middle of the region: lateral px per metre
  const double xm = 0.5 * (birds_eye_.x_min_m() + birds_eye_.x_max_m());
  cv::Point2d a, b;
  if (birds_eye_.ground_to_image(xm, 0.0, a) && birds_eye_.ground_to_image(xm, 0.05, b)) {
    image_px_per_m_ = std::max(1.0, cv::norm(b - a) / 0.05);
  }
}

bool Preprocessor::ground_to_raw(double x_m, double y_m, cv::Point2d& px) const {
  cv::Point2d u;
  if (!birds_eye_.ground_to_image(x_m, y_m, u)) return false;
  const CameraModel& cam = config_.camera;
  const double nx = (u.x - cam.cx) / cam.fx, ny = (u.y - cam.cy) / cam.fy;
  const cv::Point2d d = distort(cam.distortion, nx, ny);
  px = {cam.fx * d.x + cam.cx, cam.fy * d.y + cam.cy};
  return std::isfinite(px.x) && std::isfinite(px.y);
}

bool Preprocessor::accepts(const cv::Mat& frame) const {
  return !frame.empty() && frame.depth() == CV_8U && (frame.channels() == 1 || frame.channels() == 3) &&
         frame.cols == config_.camera.width && frame.rows == config_.camera.height && frame.dims == 2;
}

void Preprocessor::undistort(const cv::Mat& raw, cv::Mat& out) {
  if (undistort_map1_.empty()) {
    raw.copyTo(out);
    return;
  }
  cv::remap(raw, out, undistort_map1_, undistort_map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

void Preprocessor::binarize(const cv::Mat& image, double px_per_m, cv::Mat& out, const cv::Mat& outside) {
  const BinarizeConfig& b = config_.binarize;
  if (image.channels() == 3) {
    cv::cvtColor(image, hls_, cv::COLOR_BGR2HLS);
    cv::extractChannel(hls_, light_, 1);
  } else {
    light_ = image;
  }
  int side = static_cast<int>(std::lround(b.background_window_m * px_per_m));
  side = std::clamp(side | 1, 3, 255);
  if (side != kernel_cache_side_) {
    kernel_cache_ = cv::getStructuringElement(cv::MORPH_RECT, {side, side});
    kernel_cache_side_ = side;
  }
  // the pixels outside the camera's view take no part in the morphology: a slanted view border
  // is a staircase whose teeth an opening against black turns into contrast, so the border had
  // to be cleared, and with it the paint that runs along it
  const bool masked = !outside.empty() && outside.size() == light_.size();
  // local background: opening removes structures narrower than the window
  if (masked) {
    light_.copyTo(tmp_);
    tmp_.setTo(255, outside);
    cv::erode(tmp_, background_, kernel_cache_, {-1, -1}, 1, cv::BORDER_REPLICATE);
    background_.setTo(0, outside);
    cv::dilate(background_, background_, kernel_cache_, {-1, -1}, 1, cv::BORDER_REPLICATE);
  } else {
    cv::morphologyEx(light_, background_, cv::MORPH_OPEN, kernel_cache_, {-1, -1}, 1, cv::BORDER_REPLICATE);
  }
  cv::subtract(light_, background_, contrast_);
  cv::threshold(contrast_, out, b.contrast_min, 255, cv::THRESH_BINARY);
  cv::threshold(light_, tmp_, b.lightness_min, 255, cv::THRESH_BINARY);
  cv::bitwise_and(out, tmp_, out);
  if (b.glare_contrast_min > 0.0) {
    // matte paint in glare: a valley narrower than the window in a bright neighbourhood
    if (masked) {
      light_.copyTo(tmp_);
      tmp_.setTo(0, outside);
      cv::dilate(tmp_, closed_, kernel_cache_, {-1, -1}, 1, cv::BORDER_REPLICATE);
      closed_.setTo(255, outside);
      cv::erode(closed_, closed_, kernel_cache_, {-1, -1}, 1, cv::BORDER_REPLICATE);
    } else {
      cv::morphologyEx(light_, closed_, cv::MORPH_CLOSE, kernel_cache_, {-1, -1}, 1, cv::BORDER_REPLICATE);
    }
    cv::subtract(closed_, light_, dark_);
    cv::threshold(closed_, closed_, b.glare_background_min, 255, cv::THRESH_BINARY);  // bright neighbourhood
    cv::threshold(dark_, tmp_, b.glare_contrast_max, 255, cv::THRESH_BINARY_INV);      // not deeper than max
    cv::threshold(dark_, dark_, b.glare_contrast_min, 255, cv::THRESH_BINARY);         // deeper than min
    cv::bitwise_and(dark_, tmp_, dark_);
    cv::bitwise_and(dark_, closed_, dark_);
    cv::bitwise_or(out, dark_, out);
  }
  if (b.use_gradient) {
    cv::Sobel(light_, gx_, CV_16S, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(light_, gy_, CV_16S, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
    // |gx| + |gy| scaled by 1/8 into 8 bits, compared to gradient_min / 2 (same as magnitude / 4 > min)
    cv::convertScaleAbs(gx_, grad_, 0.125);
    cv::convertScaleAbs(gy_, tmp_, 0.125);
    cv::add(grad_, tmp_, grad_);
    cv::threshold(grad_, gate_, 0.5 * b.gradient_min, 255, cv::THRESH_BINARY);
    const int reach = static_cast<int>(std::lround(b.gradient_reach_m * px_per_m));
    if (reach > 0) {
      cv::dilate(gate_, gate_, cv::getStructuringElement(cv::MORPH_RECT, {2 * reach + 1, 2 * reach + 1}));
    }
    cv::bitwise_and(out, gate_, out);
  }
}

void Preprocessor::warp(const cv::Mat& undistorted, cv::Mat& out, bool binary) {
  cv::remap(undistorted, out, warp_map1_, binary ? cv::Mat() : warp_map2_, binary ? cv::INTER_NEAREST : cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

void Preprocessor::warp_raw(const cv::Mat& raw, cv::Mat& out) {
  cv::remap(raw, out, fused_map1_, fused_map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

void Preprocessor::run(const cv::Mat& raw, cv::Mat& binary_birds_eye) {
  if (config_.order == PreprocessOrder::Fused) {
    warp_raw(raw, undist_);
    binarize(undist_, 1.0 / birds_eye_.m_per_px(), binfull_, outside_mask_);
    cv::bitwise_and(binfull_, binary_mask_, binary_birds_eye);
  } else {
    undistort(raw, undist_);
    binarize(undist_, image_px_per_m_, binfull_);
    warp(binfull_, tmp_, true);
    cv::bitwise_and(tmp_, binary_mask_, binary_birds_eye);
  }
}

}  // namespace auriga::stack
