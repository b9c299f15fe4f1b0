#include "auriga/stack/lane_obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "check.hpp"

namespace auriga::stack {

void validate(const LaneObstacleConfig& c) {
  const std::string p = "stack.behaviour.camera_obstacle.";
  detail::check_range(p + "x_min_m", c.x_min_m, 0.05, 10.0);
  detail::check_range(p + "x_max_m", c.x_max_m, 0.1, 10.0);
  detail::check_range(p + "row_m", c.row_m, 0.002, 0.1);
  detail::check_range(p + "col_m", c.col_m, 0.002, 0.1);
  detail::check_range(p + "grid_half_width_m", c.grid_half_width_m, 0.05, 5.0);
  detail::check_range(p + "corridor_half_width_m", c.corridor_half_width_m, 0.01, 1.0);
  detail::check_range(p + "value_min", c.value_min, 0.0, 255.0);
  detail::check_range(p + "saturation_min", c.saturation_min, 0.0, 1.0);
  detail::check_range(p + "chroma_min", c.chroma_min, 0.0, 255.0);
  detail::check_range(p + "row_fill_min", c.row_fill_min, 0.01, 1.0);
  detail::check_range(p + "min_length_m", c.min_length_m, 0.0, 2.0);
  detail::check_range(p + "max_gap_m", c.max_gap_m, 0.0, 0.5);
  detail::check_range(p + "max_path_offset_m", c.max_path_offset_m, 0.0, 1.0);
  detail::check_range(p + "path_reach_m", c.path_reach_m, 0.0, 5.0);
  if (c.x_max_m < c.x_min_m + c.row_m)
    detail::fail(p + "x_max_m", c.x_max_m, "must exceed stack.behaviour.camera_obstacle.x_min_m = " + std::to_string(c.x_min_m) +
                                               " by a row at least");
  if (c.corridor_half_width_m >= c.grid_half_width_m)
    detail::fail(p + "corridor_half_width_m", c.corridor_half_width_m,
                 "must be < stack.behaviour.camera_obstacle.grid_half_width_m = " + std::to_string(c.grid_half_width_m));
}

LaneObstacleDetector::LaneObstacleDetector(const LaneObstacleConfig& config, const Preprocessor& geometry)
    : config_(config), image_size_(geometry.image_size()) {
  validate(config_);
  const LaneObstacleConfig& c = config_;
  rows_ = static_cast<int>(std::floor((c.x_max_m - c.x_min_m) / c.row_m + 1e-9)) + 1;
  cols_ = 2 * static_cast<int>(std::floor(c.grid_half_width_m / c.col_m + 1e-9)) + 1;
  half_ = static_cast<int>(std::lround(c.corridor_half_width_m / c.col_m));
  pixel_.assign(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_), -1);
  const int mid = cols_ / 2;
  for (int i = 0; i < rows_; ++i) {
    const double x = c.x_min_m + i * c.row_m;
    for (int j = 0; j < cols_; ++j) {
      const double y = (j - mid) * c.col_m;
      cv::Point2d px;
      if (!geometry.ground_to_raw(x, y, px)) continue;
      const int u = static_cast<int>(std::lround(px.x)), v = static_cast<int>(std::lround(px.y));
      if (u < 0 || v < 0 || u >= image_size_.width || v >= image_size_.height) continue;
      pixel_[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(j)] =
          v * image_size_.width + u;
    }
  }
  fill_.assign(static_cast<std::size_t>(rows_), -1.0f);
}

double LaneObstacleDetector::corridor_y(const LaneEstimate& lane, double x) const {
  const LaneObstacleConfig& c = config_;
  if (!lane.valid || !lane.path.valid) return 0.0;
  // the ideal path where it was fitted, then its tangent; its offset at the nearest row clamped
  const double x_fit = std::max(lane.path.x_max_m, c.x_min_m);
  if (x > x_fit + c.path_reach_m + 1e-9) return std::numeric_limits<double>::quiet_NaN();
  const double y0 = lane.path.y(c.x_min_m);
  if (!std::isfinite(y0)) return std::numeric_limits<double>::quiet_NaN();
  const double shift = std::clamp(y0, -c.max_path_offset_m, c.max_path_offset_m) - y0;
  return shift + (x <= x_fit ? lane.path.y(x) : lane.path.y(x_fit) + lane.path.slope(x_fit) * (x - x_fit));
}

LaneObstacle LaneObstacleDetector::detect(const cv::Mat& frame, const LaneEstimate& lane) {
  LaneObstacle out;
  const LaneObstacleConfig& c = config_;
  std::fill(fill_.begin(), fill_.end(), -1.0f);
  if (frame.empty() || frame.type() != CV_8UC3 || frame.size() != image_size_ || !frame.isContinuous()) return out;
  const uchar* img = frame.ptr<uchar>(0);
  const int mid = cols_ / 2;
  const int vmin = static_cast<int>(std::ceil(c.value_min));
  const int cmin = static_cast<int>(std::ceil(c.chroma_min));
  int looked = 0, first = -1;
  for (int i = 0; i < rows_; ++i) {
    const double x = c.x_min_m + i * c.row_m;
    const double y = corridor_y(lane, x);
    if (!std::isfinite(y)) break;
    const int jc = mid + static_cast<int>(std::lround(y / c.col_m));
    if (jc - half_ < 0 || jc + half_ >= cols_) break;  // the lane leaves the grid
    const int* cell = pixel_.data() + static_cast<std::ptrdiff_t>(i) * cols_;
    int n = 0, hit = 0;
    for (int j = jc - half_; j <= jc + half_; ++j) {
      const int p = cell[j];
      if (p < 0) continue;
      const uchar* bgr = img + 3 * static_cast<std::ptrdiff_t>(p);
      const int hi = std::max({bgr[0], bgr[1], bgr[2]});
      const int lo = std::min({bgr[0], bgr[1], bgr[2]});
      ++n;
      // bright and coloured: neither the dark road nor the white (or tinted, or glared) paint
      if (hi >= vmin && hi - lo >= cmin && hi - lo >= c.saturation_min * hi) ++hit;
    }
    // rows below the image's bottom edge are skipped; beyond the view's far edge none follow
    if (n <= half_) {
      if (first < 0) continue;
      break;
    }
    if (first < 0) first = i;
    fill_[static_cast<std::size_t>(i)] = static_cast<float>(hit) / static_cast<float>(n);
    looked = i + 1;
  }
  if (looked == 0) return out;
  out.looked_to_m = c.x_min_m + (looked - 1) * c.row_m;
  const int need = std::max(1, static_cast<int>(std::lround(c.min_length_m / c.row_m)));
  const int gap_max = static_cast<int>(std::lround(c.max_gap_m / c.row_m));
  for (int i = first; i < looked; ++i) {
    if (fill_[static_cast<std::size_t>(i)] < c.row_fill_min) continue;
    // blocked rows from row i on, free gaps of at most gap_max rows
    int last = i, gap = 0, blocked = 0;
    double sum = 0.0;
    for (int k = i; k < looked; ++k) {
      const float f = fill_[static_cast<std::size_t>(k)];
      if (f >= c.row_fill_min) {
        last = k;
        gap = 0;
        ++blocked;
        sum += f;
      } else if (++gap > gap_max) {
        break;
      }
    }
    if (last - i + 1 >= need) {
      out.found = true;
      out.x_m = c.x_min_m + i * c.row_m - 0.5 * c.row_m;
      out.fill = sum / blocked;
      return out;
    }
    i = last;  // the short run is no object: go on after it
  }
  return out;
}

}  // namespace auriga::stack
