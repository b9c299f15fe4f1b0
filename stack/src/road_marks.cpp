#include "auriga/stack/road_marks.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace auriga::stack {

void validate(const RoadMarksConfig& c) {
  const std::string p = "stack.behaviour.marks.";
  detail::check_range(p + "corridor_half_width_m", c.corridor_half_width_m, 0.02, 1.0);
  detail::check_range(p + "max_x_m", c.max_x_m, 0.1, 10.0);
  detail::check_range(p + "line_fill_min", c.line_fill_min, 0.05, 1.0);
  detail::check_range(p + "band_max_m", c.band_max_m, 0.005, 0.5);
  detail::check_range(p + "clear_m", c.clear_m, 0.0, 0.5);
  detail::check_range(p + "clear_fill_max", c.clear_fill_max, 0.0, 1.0);
  detail::check_range(p + "max_tilt_m", c.max_tilt_m, 0.0, 0.5);
  detail::check_int(p + "zebra_min_stripes", c.zebra_min_stripes, 1, 50);
  detail::check_range(p + "zebra_stripe_min_m", c.zebra_stripe_min_m, 0.001, 0.5);
  detail::check_range(p + "zebra_stripe_max_m", c.zebra_stripe_max_m, 0.001, 0.5);
  detail::check_range(p + "zebra_min_length_m", c.zebra_min_length_m, 0.01, 2.0);
  detail::check_range(p + "mask_margin_m", c.mask_margin_m, 0.0, 0.2);
  if (c.zebra_stripe_max_m < c.zebra_stripe_min_m)
    detail::fail(p + "zebra_stripe_max_m", c.zebra_stripe_max_m,
                 "must be >= stack.behaviour.marks.zebra_stripe_min_m = " + std::to_string(c.zebra_stripe_min_m));
  if (c.clear_fill_max >= c.line_fill_min)
    detail::fail(p + "clear_fill_max", c.clear_fill_max,
                 "must be < stack.behaviour.marks.line_fill_min = " + std::to_string(c.line_fill_min));
}

RoadMarksDetector::RoadMarksDetector(const RoadMarksConfig& config) : config_(config) { validate(config_); }

RoadMarks RoadMarksDetector::detect(const cv::Mat& binary, const BirdsEye& g) {
  RoadMarks out;
  const RoadMarksConfig& c = config_;
  if (binary.empty() || binary.type() != CV_8UC1 || binary.size() != g.size() || g.m_per_px() <= 0.0) return out;
  const double px = g.m_per_px();
  const int c0 = std::clamp(static_cast<int>(std::ceil(g.col_of_y(c.corridor_half_width_m))), 0, binary.cols - 1);
  const int c1 = std::clamp(static_cast<int>(std::floor(g.col_of_y(-c.corridor_half_width_m))), 0, binary.cols - 1);
  const int width = c1 - c0 + 1;
  if (width < 6) return out;
  const int third = width / 3;
  const int r_far = std::clamp(static_cast<int>(std::ceil(g.row_of_x(c.max_x_m))), 0, binary.rows - 1);
  const int rows = binary.rows;
  fill_.assign(static_cast<std::size_t>(rows), 0.0);
  zebra_.assign(static_cast<std::size_t>(rows), 0);
  const int stripe_min = std::max(1, static_cast<int>(std::lround(c.zebra_stripe_min_m / px)));
  const int stripe_max = std::max(stripe_min, static_cast<int>(std::lround(c.zebra_stripe_max_m / px)));
  for (int r = r_far; r < rows; ++r) {
    const uchar* p = binary.ptr<uchar>(r);
    int white = 0, stripes = 0, run = 0;
    for (int k = c0; k <= c1 + 1; ++k) {
      const bool on = k <= c1 && p[k] != 0;
      if (on) {
        ++white;
        ++run;
      } else if (run > 0) {
        if (run >= stripe_min && run <= stripe_max) ++stripes;
        run = 0;
      }
    }
    fill_[static_cast<std::size_t>(r)] = static_cast<double>(white) / width;
    zebra_[static_cast<std::size_t>(r)] = stripes >= c.zebra_min_stripes;
  }

  // stop line: the nearest isolated, straight, transverse band (scanning from the bottom up)
  const int band_max = std::max(1, static_cast<int>(std::lround(c.band_max_m / px)));
  const int clear = std::max(1, static_cast<int>(std::lround(c.clear_m / px)));
  // the band's centre row in columns [a, b] over rows [top, bottom]
  const auto centre_row = [&](int a, int b, int top, int bottom) {
    double sum = 0.0, n = 0.0;
    for (int r = top; r <= bottom; ++r) {
      const uchar* p = binary.ptr<uchar>(r);
      for (int k = a; k <= b; ++k)
        if (p[k]) {
          sum += r;
          n += 1.0;
        }
    }
    return n > 0.0 ? sum / n : -1.0;
  };
  for (int r = rows - 1; r >= r_far && !out.stop_line;) {
    if (fill_[static_cast<std::size_t>(r)] < c.line_fill_min) {
      --r;
      continue;
    }
    const int near = r;
    while (r >= r_far && fill_[static_cast<std::size_t>(r)] >= c.line_fill_min) --r;
    const int far = r + 1;
    // the band's near edge must be in view with its dark margin, and its far margin too
    if (near - far + 1 > band_max || near + clear >= rows || far - clear < 0) continue;
    double margin = 0.0;
    for (int k = 2; k <= clear; ++k) {
      margin = std::max(margin, fill_[static_cast<std::size_t>(near + k)]);
      margin = std::max(margin, fill_[static_cast<std::size_t>(far - k)]);
    }
    if (margin > c.clear_fill_max) continue;
    const double left = centre_row(c0, c0 + third - 1, far - 1, near + 1);
    const double right = centre_row(c1 - third + 1, c1, far - 1, near + 1);
    if (left < 0.0 || right < 0.0 || std::abs(left - right) * px > c.max_tilt_m) continue;
    double mean = 0.0;
    for (int k = far; k <= near; ++k) mean += fill_[static_cast<std::size_t>(k)];
    out.stop_line = true;
    out.stop_line_x_m = g.x_of_row(near) - 0.5 * px;
    out.stop_line_fill = mean / (near - far + 1);
  }

  // zebra: zebra rows from the bottom up, gaps of a few rows allowed (a stripe's blurred end)
  const int gap_max = 3;
  int first = -1, last = -1, gap = 0;
  for (int r = rows - 1; r >= r_far; --r) {
    if (zebra_[static_cast<std::size_t>(r)]) {
      if (first < 0) first = r;
      last = r;
      gap = 0;
    } else if (first >= 0 && ++gap > gap_max) {
      if ((first - last + 1) * px >= c.zebra_min_length_m) break;
      first = last = -1;
      gap = 0;
    }
  }
  if (first >= 0 && (first - last + 1) * px >= c.zebra_min_length_m) {
    out.crosswalk = true;
    out.crosswalk_x_m = g.x_of_row(first) - 0.5 * px;
    out.crosswalk_length_m = (first - last + 1) * px;
    out.crosswalk_row_near = first;
    out.crosswalk_row_far = last;
  }
  return out;
}

int RoadMarksDetector::mask_zebra(cv::Mat& binary, const BirdsEye& g, const RoadMarks& m) const {
  if (!m.crosswalk || binary.empty() || binary.type() != CV_8UC1 || binary.size() != g.size()) return 0;
  const int margin = static_cast<int>(std::lround(config_.mask_margin_m / g.m_per_px()));
  const int near = std::min(binary.rows - 1, m.crosswalk_row_near + margin);
  const int far = std::max(0, m.crosswalk_row_far - margin);
  if (far > near) return 0;
  // columns where a marking runs on beyond the zebra's ends
  const int reach = 6, widen = 2;
  std::vector<char> keep(static_cast<std::size_t>(binary.cols), 0);
  const auto mark_from = [&](int r0, int r1) {
    for (int r = std::max(0, r0); r <= std::min(binary.rows - 1, r1); ++r) {
      const uchar* p = binary.ptr<uchar>(r);
      for (int k = 0; k < binary.cols; ++k)
        if (p[k])
          for (int j = std::max(0, k - widen); j <= std::min(binary.cols - 1, k + widen); ++j) keep[static_cast<std::size_t>(j)] = 1;
    }
  };
  mark_from(near + 1, near + reach);
  mark_from(far - reach, far - 1);
  int cleared = 0;
  for (int r = far; r <= near; ++r) {
    uchar* p = binary.ptr<uchar>(r);
    for (int k = 0; k < binary.cols; ++k)
      if (p[k] && !keep[static_cast<std::size_t>(k)]) {
        p[k] = 0;
        ++cleared;
      }
  }
  return cleared;
}

}  // namespace auriga::stack
