#include <algorithm>
#include <cmath>

#include "auriga/stack/lane.hpp"

namespace auriga::stack {

BasePoints find_base_points(const cv::Mat& binary, const BirdsEye& geometry, const BasePointConfig& config,
                            BasePointWorkspace& ws) {
  BasePoints out;
  if (binary.empty() || binary.type() != CV_8UC1 || binary.cols < 3 || binary.rows < 3) return out;
  const int cols = binary.cols, rows = binary.rows;
  const double res = geometry.m_per_px() > 0.0 ? geometry.m_per_px() : 0.01;
  const int first_row = std::clamp(rows - static_cast<int>(std::lround(config.region_fraction * rows)), 0, rows - 1);
  out.left_row = out.right_row = rows - 1;

  // column histogram of the lower part
  ws.histogram.assign(static_cast<size_t>(cols), 0);
  for (int r = first_row; r < rows; ++r) {
    const uchar* p = binary.ptr<uchar>(r);
    for (int c = 0; c < cols; ++c) ws.histogram[static_cast<size_t>(c)] += p[c] != 0;
  }

  // one-marking box, then the lane template (two boxes one lane width apart)
  const int box = std::max(1, static_cast<int>(std::lround(config.marking_width_m / res)));
  const int lo = box / 2, hi = box - 1 - lo;
  ws.smooth.assign(static_cast<size_t>(cols), 0.0f);
  for (int c = 0; c < cols; ++c) {
    int s = 0;
    for (int k = std::max(0, c - lo); k <= std::min(cols - 1, c + hi); ++k) s += ws.histogram[static_cast<size_t>(k)];
    ws.smooth[static_cast<size_t>(c)] = static_cast<float>(s);
  }
  const int half_lane = std::max(1, static_cast<int>(std::lround(0.5 * config.lane_width_m / res)));
  ws.response.assign(static_cast<size_t>(cols), 0.0f);
  auto smooth_at = [&](int c) { return c >= 0 && c < cols ? ws.smooth[static_cast<size_t>(c)] : 0.0f; };
  const double centre = geometry.cols() == cols ? geometry.centre_col() : 0.5 * (cols - 1);
  int split = -1;
  float best = 0.0f;
  for (int c = 0; c < cols; ++c) {
    const float v = smooth_at(c - half_lane) + smooth_at(c + half_lane);
    ws.response[static_cast<size_t>(c)] = v;
    if (v > best || (v == best && v > 0.0f && split >= 0 && std::abs(c - centre) < std::abs(split - centre))) {
      best = v;
      split = c;
    }
  }
  if (split < 0 || best <= 0.0f) return out;
  out.split_col = split;

  // one base point per side: the strongest marking band near the split
  const int search = std::max(1, static_cast<int>(std::lround(config.search_half_width_m / res)));
  auto pick = [&](int from, int to, bool& found, double& col) {
    int arg = -1;
    float top = 0.0f;
    for (int c = std::max(0, from); c <= std::min(cols - 1, to); ++c) {
      const float v = ws.smooth[static_cast<size_t>(c)];
      if (v > top || (v == top && v > 0.0f && arg >= 0 && std::abs(c - split) < std::abs(arg - split))) {
        top = v;
        arg = c;
      }
    }
    if (arg < 0 || top < static_cast<float>(config.min_pixels)) return;
    double sum = 0.0, weight = 0.0;
    for (int c = std::max(0, arg - box); c <= std::min(cols - 1, arg + box); ++c) {
      sum += static_cast<double>(c) * ws.histogram[static_cast<size_t>(c)];
      weight += ws.histogram[static_cast<size_t>(c)];
    }
    found = weight > 0.0;
    col = found ? sum / weight : arg;
  };
  pick(split - search, split - 1, out.left_found, out.left_col);
  pick(split + 1, split + search, out.right_found, out.right_col);

  // tracking starts at the lowest white pixel near each base column in the lower part: the
  // bottom rows may not see a marking that leaves the camera's view there, and a slanted marking
  // crosses the base column only halfway up the histogram region
  const int band = std::max(box, static_cast<int>(std::lround(config.start_band_m / res)));
  auto lowest = [&](double& col, double& row) {
    const int c0 = static_cast<int>(std::lround(col));
    for (int r = rows - 1; r >= first_row; --r) {
      const uchar* p = binary.ptr<uchar>(r);
      double sum = 0.0;
      int n = 0;
      for (int c = std::max(0, c0 - band); c <= std::min(cols - 1, c0 + band); ++c)
        if (p[c]) {
          sum += c;
          ++n;
        }
      if (n > 0) {
        col = sum / n;
        row = r;
        return;
      }
    }
  };
  if (out.left_found) lowest(out.left_col, out.left_row);
  if (out.right_found) lowest(out.right_col, out.right_row);
  return out;
}

}  // namespace auriga::stack
