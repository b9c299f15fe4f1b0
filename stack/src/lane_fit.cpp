#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "auriga/stack/lane.hpp"
#include "check.hpp"

namespace auriga::stack {

const char* to_string(LaneQuality q) {
  switch (q) {
    case LaneQuality::BothLanes: return "both_lanes";
    case LaneQuality::LeftOnly: return "left_only";
    case LaneQuality::RightOnly: return "right_only";
    case LaneQuality::NoLane: return "no_lane";
    case LaneQuality::BadInput: return "bad_input";
  }
  return "unknown";
}

void validate(const FitConfig& c) {
  detail::check_range("fit.lane_width_m", c.lane_width_m, 0.05, 5.0);
  detail::check_int("fit.min_pixels", c.min_pixels, 3, 100000);
  detail::check_range("fit.min_span_m", c.min_span_m, 0.0, 5.0);
  detail::check_range("fit.quadratic_span_m", c.quadratic_span_m, 0.0, 10.0);
  detail::check_range("fit.max_heading_rad", c.max_heading_rad, 0.1, 3.2);
  detail::check_range("fit.min_width_ratio", c.min_width_ratio, 0.0, 1.0);
  detail::check_range("fit.max_width_ratio", c.max_width_ratio, 1.0, 10.0);
  detail::check_range("fit.near_weight_m", c.near_weight_m, 0.0, 100.0);
  detail::check_range("fit.dashed_continuity", c.dashed_continuity, 0.05, 1.0);
  detail::check_range("fit.dashed_min_span_m", c.dashed_min_span_m, 0.0, 5.0);
}

namespace {

// least squares y(x) of degree 0..2 on the lane's pixels, in metres
// pixels collected before the track first turned past the heading limit
size_t usable_pixels(const LaneTrack& track, const FitConfig& config) {
  size_t total = 0;
  for (const TrackStep& s : track.steps) total += static_cast<size_t>(std::max(0, s.captured));
  if (total != track.pixels.size()) return track.pixels.size();
  size_t used = 0;
  for (const TrackStep& s : track.steps) {
    if (std::abs(s.heading_rad) > config.max_heading_rad) break;
    used += static_cast<size_t>(s.captured);
  }
  return used;
}

LanePolynomial fit_one(const LaneTrack& track, const BirdsEye& g, const FitConfig& config) {
  LanePolynomial p;
  const std::span<const cv::Point> pixels(track.pixels.data(), usable_pixels(track, config));
  const int n = static_cast<int>(pixels.size());
  p.pixels = n;
  if (n < config.min_pixels) return p;
  // sums of powers of t = x - x0 (centred for conditioning)
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, xsum = 0.0;
  for (const cv::Point& q : pixels) {
    const double x = g.x_of_row(q.y);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    xsum += x;
  }
  const double x0 = xsum / n;
  p.x_min_m = xmin;
  p.x_max_m = xmax;
  const double span = xmax - xmin;
  if (span < config.min_span_m) return p;
  const int degree = span < config.quadratic_span_m ? 1 : 2;
  double s[5] = {0, 0, 0, 0, 0}, sy[3] = {0, 0, 0};
  const double inv_near = config.near_weight_m > 0.0 ? 1.0 / config.near_weight_m : 0.0;
  for (const cv::Point& q : pixels) {
    const double x = g.x_of_row(q.y);
    const double t = x - x0, y = g.y_of_col(q.x);
    const double w = inv_near > 0.0 ? std::exp(-(x - xmin) * inv_near) : 1.0;
    const double t2 = t * t;
    s[0] += w;
    s[1] += w * t;
    s[2] += w * t2;
    s[3] += w * t2 * t;
    s[4] += w * t2 * t2;
    sy[0] += w * y;
    sy[1] += w * y * t;
    sy[2] += w * y * t2;
  }
  const int m = degree + 1;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i = 0; i < m; ++i) {
    b(i) = sy[i];
    for (int j = 0; j < m; ++j) a(i, j) = s[i + j];
  }
  const Eigen::VectorXd sol = a.topLeftCorner(m, m).ldlt().solve(b.head(m));
  if (!sol.allFinite()) return p;
  const double k0 = sol(0), k1 = m > 1 ? sol(1) : 0.0, k2 = m > 2 ? sol(2) : 0.0;
  // back to powers of x: y = k0 + k1 (x - x0) + k2 (x - x0)^2
  p.c = {k0 - k1 * x0 + k2 * x0 * x0, k1 - 2.0 * k2 * x0, k2};
  double ss = 0.0;
  for (const cv::Point& q : pixels) {
    const double e = g.y_of_col(q.x) - p.y(g.x_of_row(q.y));
    ss += e * e;
  }
  p.rms_m = std::sqrt(ss / n);
  // painted rows over the rows of the extent
  int rmin = pixels[0].y, rmax = pixels[0].y;
  for (const cv::Point& q : pixels) {
    rmin = std::min(rmin, q.y);
    rmax = std::max(rmax, q.y);
  }
  std::vector<char> painted(static_cast<size_t>(rmax - rmin + 1), 0);
  for (const cv::Point& q : pixels) painted[static_cast<size_t>(q.y - rmin)] = 1;
  p.continuity = static_cast<double>(std::count(painted.begin(), painted.end(), 1)) / painted.size();
  p.valid = std::isfinite(p.c[0]) && std::isfinite(p.c[1]) && std::isfinite(p.c[2]);
  return p;
}

}  // namespace

LaneEstimate fit_lanes(const LaneTracks& tracks, const BirdsEye& g, const FitConfig& config) {
  LaneEstimate e;
  e.x_eval_m = g.x_bottom_m();
  e.lane_width_m = config.lane_width_m;
  if (g.rows() <= 0) return e;
  e.left = fit_one(tracks.left, g, config);
  e.right = fit_one(tracks.right, g, config);
  const double xe = e.x_eval_m;
  if (config.dashed_marking != DashedSide::None) {
    // a dashed marking is the driving lane's dashed one: found on the wrong side, the pair is
    // the neighbouring lane (its far marking is dropped), or a lone marking is the other one
    auto dashed = [&](const LanePolynomial& p) {
      return p.valid && p.x_max_m - p.x_min_m >= config.dashed_min_span_m && p.continuity < config.dashed_continuity;
    };
    if (config.dashed_marking == DashedSide::Left && dashed(e.right) && !dashed(e.left)) {
      e.left = e.right;
      e.right = LanePolynomial{};
    } else if (config.dashed_marking == DashedSide::Right && dashed(e.left) && !dashed(e.right)) {
      e.right = e.left;
      e.left = LanePolynomial{};
    }
  }
  if (e.left.valid && e.right.valid) {
    // both: their spacing must look like a lane, otherwise keep the better supported one
    const double width = e.left.y(xe) - e.right.y(xe);
    if (width < config.min_width_ratio * config.lane_width_m || width > config.max_width_ratio * config.lane_width_m) {
      if (e.left.pixels >= e.right.pixels) e.right.valid = false;
      else e.left.valid = false;
    } else {
      e.lane_width_m = width;
    }
  }
  const double half = 0.5 * config.lane_width_m;
  LanePolynomial& path = e.path;
  if (e.left.valid && e.right.valid) {
    for (int i = 0; i < 3; ++i) path.c[static_cast<size_t>(i)] = 0.5 * (e.left.c[static_cast<size_t>(i)] + e.right.c[static_cast<size_t>(i)]);
    path.x_min_m = std::min(e.left.x_min_m, e.right.x_min_m);
    path.x_max_m = std::max(e.left.x_max_m, e.right.x_max_m);
    path.pixels = e.left.pixels + e.right.pixels;
    e.quality = LaneQuality::BothLanes;
  } else if (e.left.valid || e.right.valid) {
    const LanePolynomial& lane = e.left.valid ? e.left : e.right;
    path = lane;
    // biased translation: half a lane toward the lane centre (right of a left marking). A shift
    // along the marking's normal (h sqrt(1 + slope^2) at the bottom row) was tried: better on
    // the eval grid's straights, worse in the closed loop (paper_fig8_full 1.48 -> 1.65 cm RMS,
    // sharp_turns 3.8 -> 4.3 cm with 3 departures), so the paper's lateral shift stays
    path.c[0] += e.left.valid ? -half : half;
    e.quality = e.left.valid ? LaneQuality::LeftOnly : LaneQuality::RightOnly;
  } else {
    e.quality = LaneQuality::NoLane;
    return e;
  }
  path.valid = true;
  e.valid = true;
  e.distance_error_m = -path.y(xe);
  e.angle_error_rad = -std::atan(path.slope(xe));
  return e;
}

}  // namespace auriga::stack
