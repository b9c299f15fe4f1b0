#include <algorithm>
#include <cmath>

#include "auriga/stack/lane.hpp"

namespace auriga::stack {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kShearGain = 2.0;   // energy a slanted histogram needs over the column one
}  // namespace

BasePoints find_base_points(const cv::Mat& binary, const BirdsEye& geometry, const BasePointConfig& config,
                            BasePointWorkspace& ws) {
  BasePoints out;
  if (binary.empty() || binary.type() != CV_8UC1 || binary.cols < 3 || binary.rows < 3) return out;
  const int cols = binary.cols, rows = binary.rows;
  const double res = geometry.m_per_px() > 0.0 ? geometry.m_per_px() : 0.01;
  const int first_row = std::clamp(rows - static_cast<int>(std::lround(config.region_fraction * rows)), 0, rows - 1);
  out.left_row = out.right_row = rows - 1;

  // column histogram of the lower part, taken along the markings' direction: each white pixel
  // is carried down to the bottom row along a slope of k columns per row, for the k whose
  // histogram is the most concentrated (largest sum of squares); k = 0 is the paper's column
  // histogram, and the only one when the search is off
  ws.pixels.clear();
  for (int r = first_row; r < rows; ++r) {
    const uchar* p = binary.ptr<uchar>(r);
    for (int c = 0; c < cols; ++c)
      if (p[c]) ws.pixels.emplace_back(c, rows - 1 - r);
  }
  const double max_slope = std::tan(config.shear_search_deg * kPi / 180.0);
  const int pad = static_cast<int>(std::ceil(max_slope * (rows - first_row))) + 1;
  const int ext = cols + 2 * pad;  // histogram columns: image column + pad
  double slope = 0.0;
  auto fill = [&](double k) {
    ws.histogram.assign(static_cast<size_t>(ext), 0);
    for (const cv::Point& q : ws.pixels) {
      const int c = static_cast<int>(std::lround(q.x + k * q.y)) + pad;
      if (c >= 0 && c < ext) ++ws.histogram[static_cast<size_t>(c)];
    }
  };
  if (config.shear_search_deg > 0.0 && !ws.pixels.empty()) {
    long best_energy = -1, straight_energy = 0;
    const int steps = static_cast<int>(std::floor(config.shear_search_deg / config.shear_step_deg + 1e-9));
    for (int i = 0; i <= 2 * steps; ++i) {
      // 0, +1, -1, +2, -2, ...: ties keep the straighter direction
      const int j = (i + 1) / 2 * (i % 2 ? 1 : -1);
      const double k = std::tan(j * config.shear_step_deg * kPi / 180.0);
      fill(k);
      long energy = 0;
      for (int h : ws.histogram) energy += static_cast<long>(h) * h;
      if (i == 0) straight_energy = energy;
      if (energy > best_energy) {
        best_energy = energy;
        slope = k;
      }
    }
    // a direction counts only if it concentrates the histogram clearly more than the columns:
    // scattered pixels (noise) always have some slope that piles them up a little
    if (static_cast<double>(best_energy) < kShearGain * static_cast<double>(straight_energy)) slope = 0.0;
  }
  fill(slope);
  out.slope = slope;

  // one-marking box, then the lane template (two boxes one lane width apart)
  const int box = std::max(1, static_cast<int>(std::lround(config.marking_width_m / res)));
  const int lo = box / 2, hi = box - 1 - lo;
  ws.smooth.assign(static_cast<size_t>(ext), 0.0f);
  for (int c = 0; c < ext; ++c) {
    int s = 0;
    for (int k = std::max(0, c - lo); k <= std::min(ext - 1, c + hi); ++k) s += ws.histogram[static_cast<size_t>(k)];
    ws.smooth[static_cast<size_t>(c)] = static_cast<float>(s);
  }
  const int half_lane = std::max(1, static_cast<int>(std::lround(0.5 * config.lane_width_m / res)));
  ws.response.assign(static_cast<size_t>(ext), 0.0f);
  auto smooth_at = [&](int c) { return c >= 0 && c < ext ? ws.smooth[static_cast<size_t>(c)] : 0.0f; };
  // the car's column carried down to the vehicle's origin (x = 0) along the slope: the lane
  // whose centre lands nearest it is the car's own lane
  const double centre = (geometry.cols() == cols ? geometry.centre_col() : 0.5 * (cols - 1)) + pad;
  const double rows_to_car = geometry.x_bottom_m() > 0.0 ? geometry.x_bottom_m() / res : 0.0;
  auto miss = [&](int c) { return std::abs(c + slope * rows_to_car - centre); };
  float best = 0.0f;
  for (int c = 0; c < ext; ++c) {
    const float v = smooth_at(c - half_lane) + smooth_at(c + half_lane);
    ws.response[static_cast<size_t>(c)] = v;
    best = std::max(best, v);
  }
  if (best <= 0.0f) return out;
  // candidates: local maxima of the response within own_lane_ratio of the highest; the paper
  // takes the highest (ratio 1), ties to the one nearest the car
  int split = -1;
  const float floor_v = static_cast<float>(config.own_lane_ratio) * best;
  for (int c = 0; c < ext; ++c) {
    const float v = ws.response[static_cast<size_t>(c)];
    if (v <= 0.0f || v < floor_v) continue;
    bool peak = true;
    for (int d = -half_lane / 2; d <= half_lane / 2 && peak; ++d) {
      const int e = c + d;
      if (d == 0 || e < 0 || e >= ext) continue;
      const float w = ws.response[static_cast<size_t>(e)];
      peak = w < v || (w == v && d > 0);  // plateaus: their leftmost column
    }
    if (!peak && v < best) continue;
    if (split < 0 || miss(c) < miss(split)) split = c;
  }
  if (split < 0) return out;
  out.split_col = split - pad;

  // one base point per side: the strongest marking band near the split, standing out of the
  // histogram's mean band by min_peak_contrast (scattered noise does not)
  const float contrast_floor = static_cast<float>(config.min_peak_contrast * ws.pixels.size() * box / ext);
  const int search = std::max(1, static_cast<int>(std::lround(config.search_half_width_m / res)));
  auto pick = [&](int from, int to, bool& found, double& col) {
    int arg = -1;
    float top = 0.0f;
    for (int c = std::max(0, from); c <= std::min(ext - 1, to); ++c) {
      const float v = ws.smooth[static_cast<size_t>(c)];
      if (v > top || (v == top && v > 0.0f && arg >= 0 && std::abs(c - split) < std::abs(arg - split))) {
        top = v;
        arg = c;
      }
    }
    if (arg < 0 || top < static_cast<float>(config.min_pixels) || top < contrast_floor) return;
    double sum = 0.0, weight = 0.0;
    for (int c = std::max(0, arg - box); c <= std::min(ext - 1, arg + box); ++c) {
      sum += static_cast<double>(c) * ws.histogram[static_cast<size_t>(c)];
      weight += ws.histogram[static_cast<size_t>(c)];
    }
    found = weight > 0.0;
    col = (found ? sum / weight : arg) - pad;  // at the bottom row, image columns
  };
  pick(split - search, split - 1, out.left_found, out.left_col);
  pick(split + 1, split + search, out.right_found, out.right_col);

  // tracking starts at the lowest white pixel near each marking in the lower part, walking up
  // along the slope: the bottom rows may not see a marking that leaves the camera's view there
  const int band = std::max(box, static_cast<int>(std::lround(config.start_band_m / res)));
  auto lowest = [&](bool& found, double& col, double& row) {
    for (int r = rows - 1; r >= first_row; --r) {
      const int c0 = static_cast<int>(std::lround(col - slope * (rows - 1 - r)));
      if (c0 + band < 0 || c0 - band >= cols) continue;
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
    found = false;  // its histogram band holds pixels of other markings only
  };
  if (out.left_found) lowest(out.left_found, out.left_col, out.left_row);
  if (out.right_found) lowest(out.right_found, out.right_col, out.right_row);
  return out;
}

}  // namespace auriga::stack
