// Synthetic lane scenes for the lane tests and benchmarks: a road of constant curvature drawn
// exactly, either straight into the binary bird's-eye image or into a camera frame (ray-cast onto
// the ground plane through the same camera model the stack uses).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/stack/preprocess.hpp"

namespace auriga::test {

/// A lane of constant curvature seen from the car.
struct SynthRoad {
  double radius_m = 0.0;          // 0: straight; > 0 turns left; < 0 turns right
  double offset_m = 0.0;          // car left of the lane centre (truth of distance_error_m)
  double heading_rad = 0.0;       // car heading rotated left of the road (truth of angle_error_rad)
  double lane_width_m = 0.37;     // centre to centre of the markings
  double marking_m = 0.02;        // marking width
  bool left = true, right = true; // markings present
  bool left_dashed = false, right_dashed = false;
  double dash_on_m = 0.045, dash_off_m = 0.045;
  bool neighbour = false;         // the adjacent lane's far marking (one lane left of the left one)
};

/// Which marking a ground point lies on: 0 none, 1 left, 2 right, 3 neighbour.
inline int marking_at(const SynthRoad& road, double xv, double yv) {
  // vehicle -> road frame (road origin on the lane centre below the car, x along the road)
  const double c = std::cos(road.heading_rad), s = std::sin(road.heading_rad);
  const double xr = c * xv - s * yv, yr = s * xv + c * yv + road.offset_m;
  double lateral, station;
  if (road.radius_m == 0.0) {
    lateral = yr;
    station = xr;
  } else {
    const double r = road.radius_m;
    const double dx = xr, dy = yr - r;
    const double rho = std::sqrt(dx * dx + dy * dy);
    lateral = r > 0 ? r - rho : rho + r;
    station = std::abs(r) * std::atan2(xr, r > 0 ? r - yr : yr - r);
  }
  const double hw = 0.5 * road.marking_m, half = 0.5 * road.lane_width_m;
  const double period = road.dash_on_m + road.dash_off_m;
  auto on_dash = [&](bool dashed) {
    if (!dashed) return true;
    double m = std::fmod(station, period);
    if (m < 0) m += period;
    return m < road.dash_on_m;
  };
  if (road.left && std::abs(lateral - half) <= hw && on_dash(road.left_dashed)) return 1;
  if (road.right && std::abs(lateral + half) <= hw && on_dash(road.right_dashed)) return 2;
  if (road.neighbour && std::abs(lateral - 3.0 * half) <= hw) return 3;
  return 0;
}

/// Binary bird's-eye image of the road (255 on markings); `labels` (optional) gets the marking id.
inline cv::Mat draw_birds_eye(const SynthRoad& road, const stack::BirdsEye& g, cv::Mat* labels = nullptr) {
  cv::Mat out(g.size(), CV_8UC1, cv::Scalar(0));
  if (labels) *labels = cv::Mat(g.size(), CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const int m = marking_at(road, g.x_of_row(r), g.y_of_col(c));
      if (m) {
        out.at<uchar>(r, c) = 255;
        if (labels) labels->at<uchar>(r, c) = static_cast<uchar>(m);
      }
    }
  return out;
}

/// Lighting and noise of a synthetic camera frame.
struct SynthLook {
  double road = 45.0, marking = 215.0, sky = 120.0;   // grey levels
  double gain = 1.0;                                  // global lighting factor
  double noise_sigma = 0.0;                           // Gaussian noise, grey levels
  std::uint64_t seed = 1;
  int supersample = 1;                                // samples per pixel per axis
};

/// BGR frame of the road through the camera model (distortion applied if the model has it).
inline cv::Mat draw_camera(const SynthRoad& road, const stack::CameraModel& cam, const SynthLook& look = {}) {
  const int ss = std::max(1, look.supersample);
  const int w = cam.width * ss, h = cam.height * ss;
  // normalized undistorted ray of every (sub)pixel
  std::vector<cv::Point2f> px;
  px.reserve(static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) px.emplace_back((u + 0.5f) / ss - 0.5f, (v + 0.5f) / ss - 0.5f);
  std::vector<cv::Point2f> norm;
  const cv::Matx33d k(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  if (cam.distortion.empty()) {
    norm.resize(px.size());
    for (size_t i = 0; i < px.size(); ++i)
      norm[i] = {static_cast<float>((px[i].x - cam.cx) / cam.fx), static_cast<float>((px[i].y - cam.cy) / cam.fy)};
  } else {
    cv::undistortPoints(px, norm, k, cam.distortion);
  }
  const double sp = std::sin(cam.mount.pitch_rad), cp = std::cos(cam.mount.pitch_rad);
  cv::Mat big(h, w, CV_32F);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const cv::Point2f n = norm[static_cast<size_t>(v) * w + u];
      // ray in the vehicle frame: z_c + xn x_c + yn y_c
      const double dx = cp - n.y * sp, dy = -n.x, dz = -sp - n.y * cp;
      double val = look.sky;
      if (dz < -1e-6) {
        const double t = cam.mount.height_m / -dz;
        const double gx = cam.mount.x_m + t * dx, gy = cam.mount.y_m + t * dy;
        val = marking_at(road, gx, gy) ? look.marking : look.road;
      }
      big.at<float>(v, u) = static_cast<float>(val);
    }
  cv::Mat small;
  cv::resize(big, small, {cam.width, cam.height}, 0, 0, cv::INTER_AREA);
  small *= look.gain;
  if (look.noise_sigma > 0.0) {
    std::mt19937_64 rng(look.seed);
    std::normal_distribution<float> nd(0.0f, static_cast<float>(look.noise_sigma));
    for (int v = 0; v < small.rows; ++v)
      for (int u = 0; u < small.cols; ++u) small.at<float>(v, u) += nd(rng);
  }
  cv::Mat grey, bgr;
  small.convertTo(grey, CV_8U);
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

/// Adds soft bright elliptical blobs (specular glare on the glossy track).
inline void add_glare(cv::Mat& bgr, int blobs, std::uint64_t seed, double radius_px = 60.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, bgr.cols), uy(0.5 * bgr.rows, bgr.rows);
  cv::Mat glare(bgr.size(), CV_32F, cv::Scalar(0));
  for (int i = 0; i < blobs; ++i) {
    // drawn in a fixed order: gcc and clang evaluate a call's arguments in different orders, so
    // `cv::Point(ux(rng), uy(rng))` gave each compiler other blobs (clang's broke the glare test)
    const double x = ux(rng);
    const double y = uy(rng);
    cv::ellipse(glare, cv::Point(static_cast<int>(x), static_cast<int>(y)),
                cv::Size(static_cast<int>(radius_px), static_cast<int>(0.6 * radius_px)), 0, 0, 360, cv::Scalar(190), -1);
  }
  cv::GaussianBlur(glare, glare, {0, 0}, radius_px / 6.0);
  cv::Mat g8;
  glare.convertTo(g8, CV_8U);
  cv::Mat g3;
  cv::cvtColor(g8, g3, cv::COLOR_GRAY2BGR);
  cv::add(bgr, g3, bgr);
}

}  // namespace auriga::test
