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
  detail::check_range(p + "keep_width_m", c.keep_width_m, 0.005, 0.2);
  detail::check_int(p + "zebra_wide_min_stripes", c.zebra_wide_min_stripes, 0, 100);
  detail::check_range(p + "zebra_grow_m", c.zebra_grow_m, 0.0, 1.0);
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
    bool zebra = stripes >= c.zebra_min_stripes;
    if (!zebra && white > 0 && c.zebra_wide_min_stripes > 0) {
      // the whole row (when the corridor holds paint at all): glare can break the stripes in
      // front of the car, not those beside it
      int wide = 0;
      run = 0;
      for (int k = 0; k <= binary.cols; ++k) {
        if (k < binary.cols && p[k] != 0) {
          ++run;
        } else if (run > 0) {
          if (run >= stripe_min && run <= stripe_max) ++wide;
          run = 0;
        }
      }
      zebra = wide >= c.zebra_wide_min_stripes;
    }
    zebra_[static_cast<std::size_t>(r)] = zebra;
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
    // the rows the mask clears reach on while the whole row holds >= 3 stripe-wide runs (the
    // two markings and a stripe): a zebra's ends in the narrow near view, or half in glare, hold
    // too few stripes for a zebra row but pull the ribbon off its marking all the same
    const auto wide_runs = [&](int r) {
      const uchar* p = binary.ptr<uchar>(r);
      int n = 0, run = 0;
      for (int k = 0; k <= binary.cols; ++k) {
        if (k < binary.cols && p[k] != 0) {
          ++run;
        } else if (run > 0) {
          n += run >= stripe_min && run <= stripe_max;
          run = 0;
        }
      }
      return n;
    };
    const int grow = static_cast<int>(std::lround(c.zebra_grow_m / px));
    const auto extend = [&](int from, int dir) {
      int edge = from, miss = 0;
      for (int r = from + dir; r >= 0 && r < rows && std::abs(r - from) <= grow; r += dir) {
        if (wide_runs(r) >= 3) {
          edge = r;
          miss = 0;
        } else if (++miss > gap_max) {
          break;
        }
      }
      return edge;
    };
    out.mask_row_near = grow > 0 ? extend(first, 1) : first;
    out.mask_row_far = grow > 0 ? extend(last, -1) : last;
  }
  return out;
}

int RoadMarksDetector::mask_zebra(cv::Mat& binary, const BirdsEye& g, const RoadMarks& m) const {
  if (!m.crosswalk || binary.empty() || binary.type() != CV_8UC1 || binary.size() != g.size()) return 0;
  const int margin = static_cast<int>(std::lround(config_.mask_margin_m / g.m_per_px()));
  const int near = std::min(binary.rows - 1, std::max(m.crosswalk_row_near, m.mask_row_near) + margin);
  const int far = std::max(0, (m.mask_row_far >= 0 ? std::min(m.crosswalk_row_far, m.mask_row_far) : m.crosswalk_row_far) - margin);
  if (far > near) return 0;
  // the markings that cross the zebra: a white run in the rows just below it joined to one in
  // the rows just above it (no stripe runs on beyond the zebra) by a line no steeper than a
  // marking runs; in the zebra's rows only the pixels on such a line stay. (Keeping whole
  // columns kept the stripe beside each marking, 1 cm off its inner edge, and lost a slanted
  // marking's middle; a marking seen on one side only loses its zebra rows.)
  const int reach = 6, long_reach = 20;
  const double max_slope = 0.5;                                  // columns per row (27 deg)
  const double half = std::max(1.0, 0.5 * config_.keep_width_m / g.m_per_px());
  // white columns of rows [r0, r1] grouped into runs: each run's mean pixel and, over rows
  // spanning at least 8, its least-squares direction (columns per row up the image)
  const auto runs_in = [&](int r0, int r1, std::vector<BandRun>& out) {
    out.clear();
    r0 = std::max(0, r0);
    r1 = std::min(binary.rows - 1, r1);
    if (r0 > r1) return;
    col_n_.assign(static_cast<std::size_t>(binary.cols), 0);
    for (int r = r0; r <= r1; ++r) {
      const uchar* p = binary.ptr<uchar>(r);
      for (int k = 0; k < binary.cols; ++k) col_n_[static_cast<std::size_t>(k)] += p[k] != 0;
    }
    for (int k = 0; k < binary.cols;) {
      if (col_n_[static_cast<std::size_t>(k)] == 0) {
        ++k;
        continue;
      }
      const int k0 = k;
      while (k < binary.cols && col_n_[static_cast<std::size_t>(k)] > 0) ++k;
      double n = 0.0, sc = 0.0, sr = 0.0, srr = 0.0, src = 0.0;
      int rmin = r1, rmax = r0;
      for (int r = r0; r <= r1; ++r) {
        const uchar* p = binary.ptr<uchar>(r);
        for (int c = k0; c < k; ++c)
          if (p[c]) {
            n += 1.0;
            sc += c;
            sr += r;
            srr += double(r) * r;
            src += double(r) * c;
            rmin = std::min(rmin, r);
            rmax = std::max(rmax, r);
          }
      }
      BandRun run{sc / n, sr / n, 0.0, false};
      const double var = srr / n - run.row * run.row;
      if (rmax - rmin >= 8 && var > 0.0) {
        run.slope = -(src / n - run.row * run.col) / var;  // rows grow downward
        run.has_slope = std::abs(run.slope) <= max_slope;
      }
      out.push_back(run);
    }
  };
  keep_lines_.clear();
  runs_in(near + 1, near + reach, below_);
  runs_in(far - reach, far - 1, above_);
  std::vector<char> paired(above_.size(), 0);
  for (const BandRun& lo : below_) {
    int best = -1;
    for (std::size_t i = 0; i < above_.size(); ++i) {
      const BandRun& hi = above_[i];
      const double slope = (hi.col - lo.col) / std::max(1.0, lo.row - hi.row);
      if (std::abs(slope) <= max_slope && (best < 0 || std::abs(hi.col - lo.col) < std::abs(above_[static_cast<std::size_t>(best)].col - lo.col)))
        best = static_cast<int>(i);
    }
    if (best < 0) continue;
    const BandRun& hi = above_[static_cast<std::size_t>(best)];
    paired[static_cast<std::size_t>(best)] = 1;
    keep_lines_.push_back({lo.col, lo.row, (hi.col - lo.col) / std::max(1.0, lo.row - hi.row)});
  }
  // a zebra that reaches the view's near or far edge: the markings seen on one side only, along
  // their own direction over the longer band beyond the zebra
  const bool no_below = near + 1 > binary.rows - 1, no_above = far - 1 < 0;
  if (no_below || no_above) {
    std::vector<BandRun> side;
    if (no_below) runs_in(far - long_reach, far - 1, side);
    else runs_in(near + 1, near + long_reach, side);
    for (const BandRun& r : side)
      if (r.has_slope) keep_lines_.push_back({r.col, r.row, r.slope});
  }
  int cleared = 0;
  for (int r = far; r <= near; ++r) {
    uchar* p = binary.ptr<uchar>(r);
    for (int k = 0; k < binary.cols; ++k) {
      if (!p[k]) continue;
      bool keep = false;
      for (const KeepLine& l : keep_lines_) keep = keep || std::abs(k - (l.col + l.slope * (l.row - r))) <= half;
      if (!keep) {
        p[k] = 0;
        ++cleared;
      }
    }
  }
  return cleared;
}

}  // namespace auriga::stack
