// Centerline evaluation: closed forms for lines and arcs, Gauss-Legendre from knots for clothoids.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "auriga/tracks/road.hpp"
#include "geometry.hpp"

namespace auriga::tracks {

Segment Segment::line(double length_m) { return {SegmentKind::Line, length_m, 0.0, 0.0}; }

Segment Segment::arc(double length_m, double curvature_1pm) {
  return {SegmentKind::Arc, length_m, curvature_1pm, curvature_1pm};
}

Segment Segment::clothoid(double length_m, double curvature_start_1pm, double curvature_end_1pm) {
  return {SegmentKind::Clothoid, length_m, curvature_start_1pm, curvature_end_1pm};
}

namespace detail {

double wrap_angle(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  double w = std::remainder(a, two_pi);  // [-pi, pi]
  if (w <= -std::numbers::pi) w += two_pi;
  return w;
}

double sinc(double x) {
  if (std::abs(x) < 1e-4) {
    const double x2 = x * x;
    return 1.0 - x2 / 6.0 + x2 * x2 / 120.0;
  }
  return std::sin(x) / x;
}

Eigen::Vector2d clothoid_displacement(double heading, double k, double c, double t) {
  // integral of (cos, sin)(heading + k tau + c tau^2 / 2) over [0, t]; the caller keeps the
  // phase change below ~0.25 rad, where 5 Gauss-Legendre points are exact to ~1e-18 relative
  static constexpr double kX[5] = {-0.906179845938663992797626878299, -0.538469310105683091036314420700,
                                   0.0, 0.538469310105683091036314420700, 0.906179845938663992797626878299};
  static constexpr double kW[5] = {0.236926885056189087514264040720, 0.478628670499366468041291514836,
                                   0.568888888888888888888888888889, 0.478628670499366468041291514836,
                                   0.236926885056189087514264040720};
  const double half = 0.5 * t;
  double cx = 0.0, sy = 0.0;
  for (int i = 0; i < 5; ++i) {
    const double tau = half * (1.0 + kX[i]);
    const double phase = tau * (k + 0.5 * c * tau);
    cx += kW[i] * std::cos(phase);
    sy += kW[i] * std::sin(phase);
  }
  cx *= half;
  sy *= half;
  const double ch = std::cos(heading), sh = std::sin(heading);
  return {ch * cx - sh * sy, sh * cx + ch * sy};
}

}  // namespace detail

namespace {

// knot spacing of a clothoid: at most 0.25 rad of turning between knots
double clothoid_knot_step(const Segment& seg, int* count) {
  const double kmax = std::max(std::abs(seg.curvature_start_1pm), std::abs(seg.curvature_end_1pm));
  const double turn = kmax * seg.length_m;
  const int n = std::max(1, static_cast<int>(std::ceil(turn / 0.25)));
  *count = n;
  return seg.length_m / n;
}

// point at local u of a segment starting at `p`, using only closed forms (lines, arcs)
CurvePoint eval_closed_form(const Segment& seg, const Pose2& p, double u) {
  CurvePoint r;
  const double k = seg.curvature_start_1pm;
  if (seg.kind == SegmentKind::Line || k == 0.0) {
    r.position_m = p.position_m + u * Eigen::Vector2d(std::cos(p.heading_rad), std::sin(p.heading_rad));
    r.heading_rad = p.heading_rad;
    r.curvature_1pm = 0.0;
    return r;
  }
  const double half = 0.5 * k * u;
  const double chord = u * detail::sinc(half);
  const double mid = p.heading_rad + half;
  r.position_m = p.position_m + chord * Eigen::Vector2d(std::cos(mid), std::sin(mid));
  r.heading_rad = p.heading_rad + k * u;
  r.curvature_1pm = k;
  return r;
}

}  // namespace

Centerline::Centerline(Pose2 start, std::vector<Segment> segments, bool closed)
    : start_(start), segments_(std::move(segments)), closed_(closed) {
  seg_start_s_.reserve(segments_.size() + 1);
  seg_start_pose_.reserve(segments_.size() + 1);
  knot_begin_.reserve(segments_.size() + 1);
  knot_step_.reserve(segments_.size());
  Pose2 pose = start_;
  double s = 0.0;
  for (const Segment& seg : segments_) {
    assert(seg.length_m > 0.0);
    seg_start_s_.push_back(s);
    seg_start_pose_.push_back(pose);
    knot_begin_.push_back(knots_.size());
    Pose2 end;
    if (seg.kind == SegmentKind::Clothoid) {
      int n = 1;
      const double h = clothoid_knot_step(seg, &n);
      const double c = (seg.curvature_end_1pm - seg.curvature_start_1pm) / seg.length_m;
      knot_step_.push_back(h);
      Pose2 knot = pose;
      knots_.push_back(knot);
      for (int j = 0; j < n; ++j) {
        const double u0 = j * h;
        const double u1 = (j + 1 == n) ? seg.length_m : (j + 1) * h;
        const double k0 = seg.curvature_start_1pm + c * u0;
        knot.position_m += detail::clothoid_displacement(knot.heading_rad, k0, c, u1 - u0);
        knot.heading_rad = pose.heading_rad + u1 * (seg.curvature_start_1pm + 0.5 * c * u1);
        knots_.push_back(knot);
      }
      end = knot;
    } else {
      knot_step_.push_back(seg.length_m);
      knots_.push_back(pose);
      const CurvePoint e = eval_closed_form(seg, pose, seg.length_m);
      end = Pose2{e.position_m, e.heading_rad};
      knots_.push_back(end);
    }
    s += seg.length_m;
    pose = end;
  }
  knot_begin_.push_back(knots_.size());
  seg_start_s_.push_back(s);
  seg_start_pose_.push_back(pose);
  length_m_ = s;
}

std::size_t Centerline::segment_at(double s) const {
  if (segments_.empty()) return 0;
  s = normalize_station(s);
  // last segment whose start <= s
  auto it = std::upper_bound(seg_start_s_.begin(), seg_start_s_.begin() + segments_.size(), s);
  std::size_t i = static_cast<std::size_t>(it - seg_start_s_.begin());
  return i == 0 ? 0 : i - 1;
}

double Centerline::normalize_station(double s) const {
  if (length_m_ <= 0.0) return 0.0;
  if (closed_) {
    double w = s - length_m_ * std::floor(s / length_m_);
    if (w >= length_m_ || w < 0.0) w = 0.0;
    return w;
  }
  return std::clamp(s, 0.0, length_m_);
}

CurvePoint Centerline::evaluate(std::size_t i, double u) const {
  assert(i < segments_.size());
  const Segment& seg = segments_[i];
  u = std::clamp(u, 0.0, seg.length_m);
  if (seg.kind != SegmentKind::Clothoid) return eval_closed_form(seg, seg_start_pose_[i], u);
  const std::size_t kb = knot_begin_[i];
  const std::size_t nk = knot_begin_[i + 1] - kb - 1;  // intervals
  const double h = knot_step_[i];
  std::size_t j = std::min(nk - 1, static_cast<std::size_t>(u / h));
  const double c = (seg.curvature_end_1pm - seg.curvature_start_1pm) / seg.length_m;
  const double u0 = static_cast<double>(j) * h;
  const Pose2& knot = knots_[kb + j];
  CurvePoint r;
  const double t = u - u0;
  r.position_m = knot.position_m;
  if (u == seg.length_m) {
    r.position_m = knots_[kb + nk].position_m;
  } else if (t != 0.0) {
    r.position_m += detail::clothoid_displacement(knot.heading_rad, seg.curvature_start_1pm + c * u0, c, t);
  }
  r.heading_rad = seg_start_pose_[i].heading_rad + u * (seg.curvature_start_1pm + 0.5 * c * u);
  r.curvature_1pm = seg.curvature_start_1pm + c * u;
  return r;
}

CurvePoint Centerline::end_point() const {
  CurvePoint r;
  r.position_m = seg_start_pose_.empty() ? start_.position_m : seg_start_pose_.back().position_m;
  r.heading_rad = seg_start_pose_.empty() ? start_.heading_rad : seg_start_pose_.back().heading_rad;
  r.curvature_1pm = segments_.empty() ? 0.0 : segments_.back().curvature_end_1pm;
  return r;
}

double Centerline::max_abs_curvature_1pm() const {
  double k = 0.0;
  for (const Segment& seg : segments_) {
    k = std::max({k, std::abs(seg.curvature_start_1pm), std::abs(seg.curvature_end_1pm)});
  }
  return k;
}

Pose2 Centerline::pose_at(double s) const {
  if (segments_.empty()) return start_;
  s = normalize_station(s);
  const std::size_t i = segment_at(s);
  const CurvePoint p = evaluate(i, s - seg_start_s_[i]);
  return {p.position_m, detail::wrap_angle(p.heading_rad)};
}

Eigen::Vector2d Centerline::position_at(double s) const { return pose_at(s).position_m; }

double Centerline::heading_at(double s) const { return pose_at(s).heading_rad; }

double Centerline::curvature_at(double s) const {
  if (segments_.empty()) return 0.0;
  s = normalize_station(s);
  const std::size_t i = segment_at(s);
  const Segment& seg = segments_[i];
  const double u = std::clamp(s - seg_start_s_[i], 0.0, seg.length_m);
  return seg.curvature_start_1pm + (seg.curvature_end_1pm - seg.curvature_start_1pm) * (u / seg.length_m);
}

double Centerline::closure_error_m() const {
  return (end_point().position_m - start_.position_m).norm();
}

}  // namespace auriga::tracks
