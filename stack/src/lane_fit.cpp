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

double LanePolynomial::u_at(double x) const {
  if (frame_rad == 0.0) return x;
  const double cs = std::cos(frame_rad), sn = std::sin(frame_rad);
  // Newton on x(u) = u cos - v(u) sin = x, from the straight-line guess, with bounded steps: where
  // the curve runs across the car's axis x(u) has no root and u stays near the guess
  double u = x * cs;
  for (int i = 0; i < 12; ++i) {
    const double f = u * cs - v(u) * sn - x;
    const double d = cs - (c[1] + 2.0 * c[2] * u) * sn;
    if (std::abs(d) < 1e-6) break;
    const double step = std::clamp(f / d, -0.25, 0.25);
    u -= step;
    if (std::abs(step) < 1e-12) break;
  }
  return u;
}

double LanePolynomial::y(double x) const {
  if (frame_rad == 0.0) return c[0] + c[1] * x + c[2] * x * x;
  const double u = u_at(x);
  return u * std::sin(frame_rad) + v(u) * std::cos(frame_rad);
}

double LanePolynomial::slope(double x) const {
  if (frame_rad == 0.0) return c[1] + 2.0 * c[2] * x;
  const double u = u_at(x), dv = c[1] + 2.0 * c[2] * u;
  const double cs = std::cos(frame_rad), sn = std::sin(frame_rad);
  return (sn + dv * cs) / (cs - dv * sn);
}

double LanePolynomial::curvature(double x) const {
  const double dv = c[1] + 2.0 * c[2] * u_at(x);
  return 2.0 * c[2] / std::pow(1.0 + dv * dv, 1.5);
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
  detail::check_range("fit.rotate_above_rad", c.rotate_above_rad, 0.0, 1.5);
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

LanePolynomial fit_one(const LaneTrack& track, const BirdsEye& g, const FitConfig& config, double frame_rad = 0.0) {
  LanePolynomial p;
  p.frame_rad = frame_rad;
  const double fc = std::cos(frame_rad), fs = std::sin(frame_rad);
  // fit coordinates of a pixel: u along the frame, v across it
  auto uv = [&](const cv::Point& q, double* u, double* v) {
    const double x = g.x_of_row(q.y), y = g.y_of_col(q.x);
    *u = x * fc + y * fs;
    *v = -x * fs + y * fc;
  };
  const std::span<const cv::Point> pixels(track.pixels.data(), usable_pixels(track, config));
  const int n = static_cast<int>(pixels.size());
  p.pixels = n;
  if (n < config.min_pixels) return p;
  // sums of powers of t = u - u0 (centred for conditioning)
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, umin = xmin, umax = -xmin, usum = 0.0;
  for (const cv::Point& q : pixels) {
    const double x = g.x_of_row(q.y);
    double u, v;
    uv(q, &u, &v);
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    usum += u;
  }
  const double x0 = usum / n;
  p.x_min_m = xmin;
  p.x_max_m = xmax;
  const double span = std::max(xmax - xmin, umax - umin);
  if (xmax - xmin < config.min_span_m) return p;
  const int degree = span < config.quadratic_span_m ? 1 : 2;
  double s[5] = {0, 0, 0, 0, 0}, sy[3] = {0, 0, 0};
  const double inv_near = config.near_weight_m > 0.0 ? 1.0 / config.near_weight_m : 0.0;
  for (const cv::Point& q : pixels) {
    const double x = g.x_of_row(q.y);
    double u, y;
    uv(q, &u, &y);
    const double t = u - x0;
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
    double u, v;
    uv(q, &u, &v);
    const double e = v - p.v(u);
    ss += e * e;
  }
  p.rms_m = std::sqrt(ss / n);
  p.valid = std::isfinite(p.c[0]) && std::isfinite(p.c[1]) && std::isfinite(p.c[2]);
  if (!p.valid) return p;
  // painted fraction along the marking: pixels binned by their position along the fitted
  // direction (one bin per pixel size), over the near 0.6 m where dashes are resolved; a slanted
  // marking crosses rows with its width too, so rows would count its gaps as paint
  const double dir = std::atan(p.slope(0.5 * (xmin + xmax)));
  const double dc = std::cos(dir), ds = std::sin(dir), bin = g.m_per_px();
  const double near_end = xmin + 0.6;
  double amin = std::numeric_limits<double>::max(), amax = -amin;
  auto along = [&](const cv::Point& q) { return g.x_of_row(q.y) * dc + g.y_of_col(q.x) * ds; };
  for (const cv::Point& q : pixels)
    if (g.x_of_row(q.y) <= near_end) {
      amin = std::min(amin, along(q));
      amax = std::max(amax, along(q));
    }
  std::vector<char> painted(static_cast<size_t>(std::max(0.0, (amax - amin) / bin)) + 1, 0);
  for (const cv::Point& q : pixels)
    if (g.x_of_row(q.y) <= near_end) painted[static_cast<size_t>((along(q) - amin) / bin)] = 1;
  p.continuity = static_cast<double>(std::count(painted.begin(), painted.end(), 1)) / painted.size();
  return p;
}

}  // namespace

namespace detail {
bool lane_index(const LanePolynomial& f, const MarkingPrediction& p, double width, const LaneIdentityConfig& c,
                int* index, double* residual);
}  // namespace detail

namespace {

// the prediction decides which marking each fit is (see lane.hpp): relabels, reads a marking a
// lane over inward, or leaves out one that is no marking of the driving lane
void resolve_identity(LaneEstimate& e, const MarkingPrediction& p, const LaneIdentityConfig& id, double width) {
  e.predicted = true;
  struct Candidate {
    LanePolynomial fit;
    bool from_left = false;
    int shifted_before = 0;
    int slot = -1;           // 0 right, 1 left, -1 none
    double residual = 0.0;
    bool matched = false;
  };
  Candidate cand[2];
  int count = 0;
  for (int side = 0; side < 2; ++side) {
    LanePolynomial& f = side == 0 ? e.right : e.left;
    if (!f.valid) continue;
    Candidate c;
    c.fit = f;
    c.from_left = side == 1;
    c.shifted_before = f.lanes_shifted;
    // the marking itself, as found: the prediction tells which lane it belongs to
    c.fit.c[0] -= c.fit.lanes_shifted * width;
    c.fit.lanes_shifted = 0;
    int idx = 0;
    double r = 0.0;
    if (detail::lane_index(c.fit, p, width, id, &idx, &r) && std::abs(r) <= id.gate_m) {
      c.matched = true;
      c.residual = std::abs(r);
      if (idx == 0 || idx == -1) c.slot = 0;
      if (idx == 1 || idx == 2) c.slot = 1;
      if (idx == -1 || idx == 2) {
        // a marking one lane beyond the driving lane's: read one lane inward
        c.fit.lanes_shifted = idx == 2 ? -1 : 1;
        c.fit.c[0] += c.fit.lanes_shifted * width;
      }
      if (c.slot < 0) ++e.dropped;
    } else {
      // no predicted marking near: it keeps its own label (and the frame's own edge reading)
      c.fit = f;
      c.slot = side;
    }
    if (c.slot >= 0) cand[count++] = c;
    f = LanePolynomial{};
  }
  // two for one slot: the better matched one stays
  if (count == 2 && cand[0].slot == cand[1].slot) {
    const bool first = cand[0].matched && (!cand[1].matched || cand[0].residual <= cand[1].residual);
    cand[0] = first ? cand[0] : cand[1];
    count = 1;
    ++e.dropped;
  }
  for (int i = 0; i < count; ++i) {
    const Candidate& c = cand[i];
    (c.slot == 1 ? e.left : e.right) = c.fit;
    (c.slot == 1 ? e.left_matched : e.right_matched) = c.matched;
    if ((c.slot == 1) != c.from_left || c.fit.lanes_shifted != c.shifted_before) ++e.relabelled;
  }
}

}  // namespace

LaneEstimate fit_lanes(const LaneTracks& tracks, const BirdsEye& g, const FitConfig& config,
                       const MarkingPrediction* prediction, const LaneIdentityConfig* identity) {
  LaneEstimate e;
  e.x_eval_m = g.x_bottom_m();
  e.lane_width_m = config.lane_width_m;
  if (g.rows() <= 0) return e;
  e.left = fit_one(tracks.left, g, config);
  e.right = fit_one(tracks.right, g, config);
  const double xe = e.x_eval_m;
  const LaneTrack* left_track = &tracks.left;   // the tracks behind e.left and e.right
  const LaneTrack* right_track = &tracks.right;
  if (config.dashed_marking != DashedSide::None) {
    // a dashed marking is the driving lane's dashed one: found on the wrong side, the pair is
    // the neighbouring lane (its far marking is dropped), or a lone marking is the other one
    auto dashed = [&](const LanePolynomial& p) {
      return p.valid && p.x_max_m - p.x_min_m >= config.dashed_min_span_m && p.continuity < config.dashed_continuity;
    };
    if (config.dashed_marking == DashedSide::Left && dashed(e.right) && !dashed(e.left)) {
      e.left = e.right;
      e.right = LanePolynomial{};
      left_track = right_track;
    } else if (config.dashed_marking == DashedSide::Right && dashed(e.left) && !dashed(e.right)) {
      e.right = e.left;
      e.left = LanePolynomial{};
      right_track = left_track;
    }
  }
  if (config.rotate_above_rad > 0.0 && config.rotate_above_rad < 1.5 && (e.left.valid || e.right.valid)) {
    // the lanes' mean direction over their data, from the vehicle-frame fits; both lanes are
    // refitted in one frame so that the path stays the mean of their coefficients
    double sum = 0.0, weight = 0.0;
    for (const LanePolynomial* l : {&e.left, &e.right})
      if (l->valid) {
        sum += l->pixels * std::atan(l->slope(0.5 * (l->x_min_m + l->x_max_m)));
        weight += l->pixels;
      }
    const double phi = std::clamp(sum / weight, -1.2, 1.2);
    if (std::abs(phi) > config.rotate_above_rad) {
      const bool l = e.left.valid, r = e.right.valid;
      const double cl = e.left.continuity, cr = e.right.continuity;
      if (l) e.left = fit_one(*left_track, g, config, phi);
      if (r) e.right = fit_one(*right_track, g, config, phi);
      e.left.continuity = cl;
      e.right.continuity = cr;
    }
  }
  if (config.edge_on_dashed_side && config.dashed_marking != DashedSide::None) {
    // a solid marking where the lane's dashed one belongs, more than 3/4 of a lane width out
    // (the centre line sits at 1/2, the road's edge at 3/2), is the road's edge a lane further
    // out (a solid one nearer is the lane's other marking, seen on the wrong side by a car
    // turned toward it)
    const bool left_side = config.dashed_marking == DashedSide::Left;
    LanePolynomial& m = left_side ? e.left : e.right;
    if (m.valid && m.x_max_m - m.x_min_m >= config.dashed_min_span_m && m.continuity >= config.dashed_continuity &&
        (left_side ? m.y(xe) : -m.y(xe)) > 0.75 * config.lane_width_m) {
      m.c[0] += left_side ? -config.lane_width_m : config.lane_width_m;  // across the fit's frame
      m.lanes_shifted = left_side ? -1 : 1;
    }
  }
  if (prediction && identity && identity->enabled && prediction->any())
    resolve_identity(e, *prediction, *identity, config.lane_width_m);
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
    path.frame_rad = e.left.frame_rad;  // both fitted in one frame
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
