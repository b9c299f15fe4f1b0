#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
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
  detail::check_int("fit.heading_skip_steps", c.heading_skip_steps, 0, 100);
  detail::check_range("fit.heading_skip_within_m", c.heading_skip_within_m, 0.0, 5.0);
  detail::check_range("fit.min_width_ratio", c.min_width_ratio, 0.0, 1.0);
  detail::check_range("fit.max_width_ratio", c.max_width_ratio, 1.0, 10.0);
  detail::check_range("fit.near_weight_m", c.near_weight_m, 0.0, 100.0);
  detail::check_range("fit.dashed_continuity", c.dashed_continuity, 0.05, 1.0);
  detail::check_range("fit.dashed_min_span_m", c.dashed_min_span_m, 0.0, 5.0);
  detail::check_range("fit.rotate_above_rad", c.rotate_above_rad, 0.0, 1.5);
  if (!c.road_markings.empty()) {
    if (c.road_markings.size() < 2 || c.road_markings.size() > 7 ||
        c.road_markings.find_first_not_of("sdn") != std::string::npos)
      detail::fail("fit.road_markings", "'" + c.road_markings + "'",
                   "must be 2 to 7 letters s (solid), d (dashed) or n (none), the road's markings right to left");
    if (c.driving_lane < 0 || c.driving_lane + 2 > static_cast<int>(c.road_markings.size()))
      detail::fail("fit.driving_lane", c.driving_lane,
                   "must be a lane of fit.road_markings (0 to " + std::to_string(c.road_markings.size() - 2) + ")");
  }
  detail::check_int("fit.driving_lane", c.driving_lane, 0, 5);
  detail::check_range("fit.neighbour_min_span_m", c.neighbour_min_span_m, 0.01, 5.0);
  detail::check_range("fit.complete_band_ratio", c.complete_band_ratio, 0.0, 0.5);
  detail::check_range("fit.complete_reach_m", c.complete_reach_m, 0.0, 5.0);
}

PaintSeen parallel_paint(const LanePolynomial& f, double offset_m, const cv::Mat& binary, const cv::Mat& seen,
                         const BirdsEye& g, int half_width_px, double min_span_m, double solid_fraction) {
  if (!f.valid || binary.empty() || binary.type() != CV_8UC1 || g.m_per_px() <= 0.0) return PaintSeen::Unknown;
  const bool have_seen = !seen.empty() && seen.size() == binary.size() && seen.type() == CV_8UC1;
  const double res = g.m_per_px();
  const double x0 = std::max(f.x_min_m, g.x_bottom_m()), x1 = std::min(f.x_max_m, g.x_of_row(0));
  int in_view = 0, painted = 0;
  double arc_in = 0.0;
  // every second pixel along: a BFMC dash and its gap are 4.5 px each at 1 cm per pixel
  const double step = 2.0 * res;
  for (double x = x0; x <= x1; x += step) {
    const double y = f.y(x), k = f.slope(x), n = std::sqrt(1.0 + k * k);
    const double nx = -k / n, ny = 1.0 / n;  // left normal
    const double px = x + offset_m * nx, py = y + offset_m * ny;
    const double rf = g.row_of_x(px), cf = g.col_of_y(py);
    const int r = static_cast<int>(std::lround(rf)), c = static_cast<int>(std::lround(cf));
    if (r < 0 || c < 0 || r >= binary.rows || c >= binary.cols) continue;
    if (have_seen && !seen.at<uchar>(r, c)) continue;
    ++in_view;
    arc_in += step * n;
    // across the parallel, one pixel a step (rows grow against x, columns against y)
    bool hit = false;
    for (int j = -half_width_px; j <= half_width_px && !hit; ++j) {
      const int rr = static_cast<int>(std::lround(rf - j * nx)), cc = static_cast<int>(std::lround(cf - j * ny));
      hit = rr >= 0 && cc >= 0 && rr < binary.rows && cc < binary.cols && binary.ptr<uchar>(rr)[cc];
    }
    painted += hit;
  }
  if (in_view == 0 || arc_in < min_span_m) return PaintSeen::Unknown;
  const double fraction = static_cast<double>(painted) / in_view;
  if (fraction < 0.1) return PaintSeen::Absent;
  return fraction < solid_fraction ? PaintSeen::Dashed : PaintSeen::Solid;
}

LanePolynomial offset_lane(const LanePolynomial& f, double d) {
  if (!f.valid || d == 0.0) return f;
  LanePolynomial out = f;
  // points of the parallel, in the fit's frame
  const double fc = std::cos(f.frame_rad), fs = std::sin(f.frame_rad);
  constexpr int kSamples = 16;
  double s[5] = {0, 0, 0, 0, 0}, sv[3] = {0, 0, 0}, xmin = std::numeric_limits<double>::max(), xmax = -xmin;
  double us[kSamples], vs[kSamples], usum = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double x = f.x_min_m + (f.x_max_m - f.x_min_m) * i / (kSamples - 1);
    const double y = f.y(x), k = f.slope(x), n = std::sqrt(1.0 + k * k);
    const double px = x - d * k / n, py = y + d / n;
    xmin = std::min(xmin, px);
    xmax = std::max(xmax, px);
    us[i] = px * fc + py * fs;
    vs[i] = -px * fs + py * fc;
    usum += us[i];
  }
  const double u0 = usum / kSamples;
  for (int i = 0; i < kSamples; ++i) {
    const double t = us[i] - u0, t2 = t * t;
    s[0] += 1.0;
    s[1] += t;
    s[2] += t2;
    s[3] += t2 * t;
    s[4] += t2 * t2;
    sv[0] += vs[i];
    sv[1] += vs[i] * t;
    sv[2] += vs[i] * t2;
  }
  const int m = f.c[2] == 0.0 ? 2 : 3;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i = 0; i < m; ++i) {
    b(i) = sv[i];
    for (int j = 0; j < m; ++j) a(i, j) = s[i + j];
  }
  const Eigen::VectorXd sol = a.topLeftCorner(m, m).ldlt().solve(b.head(m));
  if (!sol.allFinite() || f.x_max_m <= f.x_min_m) {
    out.c[0] += d;  // a degenerate extent: the plain shift
    return out;
  }
  const double k0 = sol(0), k1 = sol(1), k2 = m > 2 ? sol(2) : 0.0;
  out.c = {k0 - k1 * u0 + k2 * u0 * u0, k1 - 2.0 * k2 * u0, k2};
  out.x_min_m = xmin;
  out.x_max_m = xmax;
  return out;
}

namespace {

// painted fraction from which a parallel is solid: far dashes blur into each other in the
// bird's-eye view (a BFMC dash and its gap are 4.5 cm each), and a slanted one crosses the
// parallel's samples longer than it is
constexpr double kSolidFraction = 0.9;

// expected paint of road marking i (off the road: nothing)
PaintSeen expected_paint(const std::string& markings, int i) {
  if (i < 0 || i >= static_cast<int>(markings.size())) return PaintSeen::Absent;
  const char k = markings[static_cast<size_t>(i)];
  return k == 'd' ? PaintSeen::Dashed : (k == 'n' ? PaintSeen::Absent : PaintSeen::Solid);
}

// agreement of what is seen with what a road marking would show there
double paint_score(PaintSeen seen, PaintSeen expected) {
  if (seen == PaintSeen::Unknown) return 0.0;
  const bool paint = seen != PaintSeen::Absent, want = expected != PaintSeen::Absent;
  if (paint && want) return seen == expected ? 1.0 : -0.5;  // dashes can blur solid-ish and back
  if (paint) return -0.75;                                  // paint beside the road: parking lines, kerbs
  return want ? -0.5 : 0.5;                                 // nothing seen: a weaker cue (missed paint)
}

}  // namespace

void identify_markings(LaneEstimate& e, const LaneTracks& tracks, const BirdsEye& g, const FitConfig& config,
                       const MarkingEvidence& ev) {
  (void)tracks;
  const std::string& road = config.road_markings;
  if (road.empty() || !ev.binary || ev.binary->empty()) return;
  const int n = static_cast<int>(road.size()), dl = config.driving_lane;
  const double w = config.lane_width_m, xe = g.x_bottom_m();
  // paint within 2 cm across a parallel counts: a marking's half width plus the fit's error
  const int half_px = std::max(1, static_cast<int>(std::lround(0.02 / g.m_per_px())));
  const cv::Mat empty;
  const cv::Mat& seen = ev.seen ? *ev.seen : empty;
  struct Candidate {
    LanePolynomial fit;
    bool from_left = false;
    int index = -1;       // road marking
    double score = 0.0;
  };
  Candidate cand[2];
  int count = 0;
  for (int side = 0; side < 2; ++side) {
    LanePolynomial& f = side == 0 ? e.right : e.left;
    if (!f.valid) continue;
    PaintSeen around[5];  // k = -2..2 lane widths; k = 0 the marking itself
    for (int k = -2; k <= 2; ++k)
      around[k + 2] = k == 0 ? PaintSeen::Unknown
                             : parallel_paint(f, k * w, *ev.binary, seen, g, half_px, config.neighbour_min_span_m,
                                              kSolidFraction);
    if (f.x_max_m - f.x_min_m >= config.dashed_min_span_m)
      around[2] = f.continuity < config.dashed_continuity ? PaintSeen::Dashed : PaintSeen::Solid;
    const int tracker_index = dl + side;
    int best = tracker_index;
    double best_score = -1e9;
    // candidates: the road's markings, and paint just beside the road (parking bay lines, a
    // kerb), which is no marking and scores nothing for its own style
    for (int i = -1; i <= n; ++i) {
      double sc = i == tracker_index ? 0.25 : 0.0;  // ties keep the tracker's label
      for (int k = -2; k <= 2; ++k)
        if (k != 0) sc += paint_score(around[k + 2], expected_paint(road, i + k));
      // the marking's own style, from its own pixels, is the surest cue
      const PaintSeen own = around[2];
      if (i >= 0 && i < n && own != PaintSeen::Unknown) sc += own == expected_paint(road, i) ? 1.0 : -1.5;
      // the lane this marking implies must be near the car at the bottom row
      const double centre = f.y(xe) - (i - dl - 0.5) * w;
      if (std::abs(centre) > w) sc -= 2.0;
      if (sc > best_score) {
        best_score = sc;
        best = i;
      }
    }
    Candidate c;
    c.fit = f;
    c.from_left = side == 1;
    c.index = best;
    c.score = best_score;
    f = LanePolynomial{};
    if (best < 0 || best >= n || best < dl - 1 || best > dl + 2) {
      ++e.dropped;
      continue;
    }
    if (best == dl - 1 || best == dl + 2) {
      // one lane beyond the driving lane's marking: read one lane inward
      c.fit.lanes_shifted = best == dl - 1 ? 1 : -1;
      c.fit = offset_lane(c.fit, c.fit.lanes_shifted * w);
      c.fit.lanes_shifted = best == dl - 1 ? 1 : -1;
    }
    cand[count++] = c;
  }
  auto slot = [&](const Candidate& c) { return c.index >= dl + 1 ? 1 : 0; };
  if (count == 2 && slot(cand[0]) == slot(cand[1])) {
    // two for one slot: the better supported one stays
    const bool first = cand[0].score > cand[1].score ||
                       (cand[0].score == cand[1].score && cand[0].fit.pixels >= cand[1].fit.pixels);
    cand[0] = first ? cand[0] : cand[1];
    count = 1;
    ++e.dropped;
  }
  for (int i = 0; i < count; ++i) {
    const Candidate& c = cand[i];
    (slot(c) == 1 ? e.left : e.right) = c.fit;
    if ((slot(c) == 1) != c.from_left || c.fit.lanes_shifted != 0) ++e.relabelled;
  }
}


namespace {

// the pixels a fit uses: those of the steps before the track turned past the heading limit for
// good. A run of at most `heading_skip_steps` steps past it, after which the track heads within
// it again, is a wobble (a square pulled aside by glare or a blob beside the marking, then
// re-centred) when it starts less than `heading_skip_within_m` (`within_px` rows) ahead of the
// track's first step: only that run's pixels are left out. Further up such a run ends the fit:
// there a track that turns past the limit and back has left a curve the marking really takes
// (for another marking, or noise). Returns the count of a prefix of track.pixels when nothing
// inside is left out, else fills `kept` and returns its size.
size_t usable_pixels(const LaneTrack& track, const FitConfig& config, double within_px, std::vector<cv::Point>& kept,
                     bool* copied) {
  *copied = false;
  size_t total = 0;
  for (const TrackStep& s : track.steps) total += static_cast<size_t>(std::max(0, s.captured));
  if (total != track.pixels.size()) return track.pixels.size();
  size_t used = 0, begin = 0;
  int run = 0;
  for (const TrackStep& s : track.steps) {
    const size_t n = static_cast<size_t>(s.captured);
    if (std::abs(s.heading_rad) > config.max_heading_rad) {
      const bool near_start = within_px <= 0.0 || track.steps.front().centre.y - s.centre.y < within_px;
      if (++run > config.heading_skip_steps || !near_start) break;
    } else {
      if (run > 0) {
        // the wobble's pixels are left out: from here on the kept ones are copied
        if (!*copied) {
          kept.assign(track.pixels.begin(), track.pixels.begin() + static_cast<std::ptrdiff_t>(used));
          *copied = true;
        }
        run = 0;
      }
      if (*copied)
        kept.insert(kept.end(), track.pixels.begin() + static_cast<std::ptrdiff_t>(begin),
                    track.pixels.begin() + static_cast<std::ptrdiff_t>(begin + n));
      used += n;
    }
    begin += n;
  }
  return *copied ? kept.size() : used;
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
  std::vector<cv::Point> kept;
  bool copied = false;
  const size_t usable = usable_pixels(track, config, config.heading_skip_within_m / g.m_per_px(), kept, &copied);
  const std::span<const cv::Point> pixels(copied ? kept.data() : track.pixels.data(), usable);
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

namespace {

// the driving lane's other marking, searched along the found one's parallel one lane width
// over: the white pixels within a band around it, fitted as a track of their own
LanePolynomial complete_marking(const LanePolynomial& found, double offset_m, const BirdsEye& g, const FitConfig& config,
                                const MarkingEvidence& ev) {
  const cv::Mat& bin = *ev.binary;
  const LanePolynomial guide = offset_lane(found, offset_m);
  LaneTrack track;
  track.found = true;
  const double band = config.complete_band_ratio * config.lane_width_m;
  const int band_px = std::max(1, static_cast<int>(std::lround(band / g.m_per_px())));
  // over the whole view: the parallel's curve is followed beyond the found marking's extent
  // by at most `complete_reach_m`, where its extrapolation still holds
  const double x_lo = std::max(g.x_bottom_m(), guide.x_min_m - config.complete_reach_m);
  const double x_hi = std::min(g.x_of_row(0), guide.x_max_m + config.complete_reach_m);
  for (int r = 0; r < bin.rows; ++r) {
    const double x = g.x_of_row(r);
    if (x < x_lo || x > x_hi) continue;
    const double k = guide.slope(x);
    // the band is taken across the parallel: wider in columns where it runs slanted
    const int half = static_cast<int>(std::lround(band_px * std::sqrt(1.0 + k * k)));
    const int c0 = static_cast<int>(std::lround(g.col_of_y(guide.y(x))));
    const uchar* p = bin.ptr<uchar>(r);
    for (int c = std::max(0, c0 - half); c <= std::min(bin.cols - 1, c0 + half); ++c)
      if (p[c]) track.pixels.emplace_back(c, r);
  }
  LanePolynomial fit = fit_one(track, g, config, found.frame_rad);
  if (!fit.valid) return fit;
  // it must run along the parallel, not across it (the band of a steep parallel reaches the
  // found marking's own paint): its normal distance from the guide small over its extent, and
  // a lane width from the found marking
  std::vector<double> off_guide;
  for (int i = 0; i < 9; ++i) {
    const double x = fit.x_min_m + (fit.x_max_m - fit.x_min_m) * i / 8.0;
    const double k = guide.slope(x), n = std::sqrt(1.0 + k * k);
    off_guide.push_back(std::abs(fit.y(x) - guide.y(x)) / n);
    const double kf = found.slope(x);
    if (std::abs(fit.y(x) - found.y(x)) / std::sqrt(1.0 + kf * kf) < 0.5 * config.lane_width_m) fit.valid = false;
  }
  std::nth_element(off_guide.begin(), off_guide.begin() + 4, off_guide.end());
  if (off_guide[4] > 0.5 * band || fit.rms_m > 0.5 * band) fit.valid = false;
  return fit;
}

}  // namespace

LaneEstimate fit_lanes(const LaneTracks& tracks, const BirdsEye& g, const FitConfig& config,
                       const MarkingPrediction* prediction, const LaneIdentityConfig* identity,
                       const MarkingEvidence* evidence) {
  LaneEstimate e;
  e.x_eval_m = g.x_bottom_m();
  e.lane_width_m = config.lane_width_m;
  if (g.rows() <= 0) return e;
  e.left = fit_one(tracks.left, g, config);
  e.right = fit_one(tracks.right, g, config);
  const double xe = e.x_eval_m;
  const LaneTrack* left_track = &tracks.left;   // the tracks behind e.left and e.right
  const LaneTrack* right_track = &tracks.right;
  const bool by_pattern = !config.road_markings.empty() && evidence && evidence->binary;
  if (config.dashed_marking != DashedSide::None && !by_pattern) {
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
  if (by_pattern) identify_markings(e, tracks, g, config, *evidence);
  if (config.edge_on_dashed_side && config.dashed_marking != DashedSide::None && !by_pattern) {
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
  if (by_pattern && config.complete_band_ratio > 0.0 && e.left.valid != e.right.valid) {
    // one marking found: the other one of the driving lane along its parallel, if the road has it
    const bool want_left = e.right.valid;
    const char style = config.road_markings[static_cast<size_t>(config.driving_lane + (want_left ? 1 : 0))];
    if (style != 'n') {
      const LanePolynomial& found = want_left ? e.right : e.left;
      // the found marking itself (a marking one lane over was read inward: go from where it is)
      LanePolynomial other = complete_marking(found, want_left ? config.lane_width_m : -config.lane_width_m, g, config,
                                              *evidence);
      // only a marking seen well enough to be told by its style, and of the style the road has
      if (other.valid && (other.x_max_m - other.x_min_m < 2.0 * config.dashed_min_span_m ||
                          (other.continuity < config.dashed_continuity) != (style == 'd')))
        other.valid = false;
      if (other.valid) {
        (want_left ? e.left : e.right) = other;
        ++e.completed;
      }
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
