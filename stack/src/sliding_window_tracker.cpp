#include <algorithm>
#include <cmath>

#include "auriga/stack/lane.hpp"
#include "check.hpp"

namespace auriga::stack {

void validate(const SlidingWindowConfig& c) {
  detail::check_int("sliding_window.windows", c.windows, 1, 1000);
  detail::check_range("sliding_window.margin_m", c.margin_m, 0.002, 1.0);
  detail::check_int("sliding_window.min_pixels", c.min_pixels, 1, 100000);
}

SlidingWindowTracker::SlidingWindowTracker(const SlidingWindowConfig& config, double m_per_px) : config_(config) {
  validate(config_);
  detail::check_range("sliding_window m_per_px", m_per_px, 1e-4, 1.0);
  margin_px_ = std::max(1, static_cast<int>(std::lround(config_.margin_m / m_per_px)));
}

void SlidingWindowTracker::track(const cv::Mat& binary, const BasePoints& base, LaneTracks& out) {
  out.left.clear();
  out.right.clear();
  out.clusters = 0;
  if (binary.empty() || binary.type() != CV_8UC1) return;
  if (base.left_found) track_one(binary, base.left_col, out.left);
  if (base.right_found) track_one(binary, base.right_col, out.right);
}

void SlidingWindowTracker::track_one(const cv::Mat& binary, double col, LaneTrack& out) {
  out.found = true;
  const int rows = binary.rows, cols = binary.cols;
  const int n = std::min(config_.windows, rows);
  for (int w = 0; w < n; ++w) {
    // windows tile the height from the bottom; x-only re-centring
    const int r_hi = rows - (w * rows) / n;            // exclusive
    const int r_lo = rows - ((w + 1) * rows) / n;      // inclusive
    const int cx = static_cast<int>(std::lround(col));
    const int c_lo = std::max(0, cx - margin_px_), c_hi = std::min(cols - 1, cx + margin_px_);
    long sum = 0;
    int count = 0;
    for (int r = r_lo; r < r_hi; ++r) {
      const uchar* p = binary.ptr<uchar>(r);
      for (int c = c_lo; c <= c_hi; ++c) {
        if (p[c]) {
          out.pixels.emplace_back(c, r);
          sum += c;
          ++count;
        }
      }
    }
    out.steps.push_back({cv::Point2f(static_cast<float>(col), 0.5f * static_cast<float>(r_lo + r_hi - 1)), 0.0f, count});
    if (count >= config_.min_pixels) col = static_cast<double>(sum) / count;
  }
}

}  // namespace auriga::stack
