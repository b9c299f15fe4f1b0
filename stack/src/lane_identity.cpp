// Lane identity across frames: the driving lane's markings remembered as points in the vehicle
// frame, carried through the car's motion, and matched against each new frame's fits.
#include <algorithm>
#include <cmath>
#include <limits>

#include "auriga/stack/lane.hpp"
#include "check.hpp"

namespace auriga::stack {

void validate(const LaneIdentityConfig& c) {
  detail::check_range("identity.gate_m", c.gate_m, 0.01, 1.0);
  detail::check_range("identity.max_travel_m", c.max_travel_m, 0.01, 10.0);
  detail::check_range("identity.max_turn_rad", c.max_turn_rad, 0.01, 6.3);
  detail::check_range("identity.point_step_m", c.point_step_m, 0.005, 0.5);
  detail::check_range("identity.match_span_m", c.match_span_m, 0.02, 5.0);
}

double signed_distance(const std::vector<cv::Point2d>& line, const cv::Point2d& q) {
  if (line.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::infinity(), signed_best = 0.0;
  const std::size_t n = line.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const cv::Point2d a = line[i], d = line[i + 1] - line[i];
    const double len2 = d.dot(d);
    if (len2 <= 0.0) continue;
    double t = (q - a).dot(d) / len2;
    // the end segments extend the line beyond its ends
    if (i > 0) t = std::max(t, 0.0);
    if (i + 2 < n) t = std::min(t, 1.0);
    const cv::Point2d foot = a + t * d;
    const double dist = std::hypot(q.x - foot.x, q.y - foot.y);
    if (dist < best) {
      best = dist;
      const double cross = d.x * (q.y - a.y) - d.y * (q.x - a.x);  // > 0: q left of the direction
      signed_best = cross >= 0.0 ? dist : -dist;
    }
  }
  return std::isfinite(best) ? signed_best : std::numeric_limits<double>::quiet_NaN();
}

namespace {

void carry(MarkingMemory& m, const LaneMotion& motion, const LaneIdentityConfig& c) {
  if (!m.valid) return;
  m.travel_m += std::abs(motion.distance_m);
  m.turn_rad += std::abs(motion.heading_rad);
  if (m.travel_m > c.max_travel_m || m.turn_rad > c.max_turn_rad) {
    m.clear();
    return;
  }
  // the vehicle frame moves along an arc: its origin by the chord, turned half-way
  const double dpsi = motion.heading_rad, ds = motion.distance_m;
  const double chord = std::abs(dpsi) > 1e-9 ? ds * std::sin(0.5 * dpsi) / (0.5 * dpsi) : ds;
  const cv::Point2d t(chord * std::cos(0.5 * dpsi), chord * std::sin(0.5 * dpsi));
  const double cs = std::cos(dpsi), sn = std::sin(dpsi);
  for (cv::Point2d& p : m.points) {
    const cv::Point2d d = p - t;
    p = cv::Point2d(cs * d.x + sn * d.y, -sn * d.x + cs * d.y);
  }
}

}  // namespace

void propagate(MarkingPrediction& p, const LaneMotion& motion, const LaneIdentityConfig& c) {
  if (!motion.valid || !std::isfinite(motion.distance_m) || !std::isfinite(motion.heading_rad)) {
    p.left.clear();
    p.right.clear();
    return;
  }
  carry(p.left, motion, c);
  carry(p.right, motion, c);
}

void remember(MarkingPrediction& p, const LaneEstimate& e, const LaneIdentityConfig& c) {
  if (!e.valid) return;
  auto sample = [&](const LanePolynomial& f, MarkingMemory& m) {
    m.clear();
    const double x0 = std::min(e.x_eval_m, f.x_min_m), x1 = f.x_max_m;
    if (!(x1 > x0)) return;
    const int n = std::max(2, static_cast<int>(std::ceil((x1 - x0) / c.point_step_m)) + 1);
    m.points.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const double x = x0 + (x1 - x0) * i / (n - 1);
      const double y = f.y(x);
      if (std::isfinite(y)) m.points.emplace_back(x, y);
    }
    m.valid = m.points.size() >= 2;
  };
  // with a prediction, only fits that agree with it refresh the memory
  const bool any = e.predicted && p.any();
  if (e.left.valid && (!any || e.left_matched)) sample(e.left, p.left);
  if (e.right.valid && (!any || e.right_matched)) sample(e.right, p.right);
  p.lane_width_m = e.lane_width_m > 0.0 ? e.lane_width_m : p.lane_width_m;
}

namespace detail {

// which marking of the road a fit is, against the prediction: the number of lane widths left of
// the driving lane's right marking (0 right, 1 left) and the residual normal distance (m); false
// when the fit cannot be compared
bool lane_index(const LanePolynomial& f, const MarkingPrediction& p, double width, const LaneIdentityConfig& c,
                int* index, double* residual) {
  if (!f.valid) return false;
  // the near part of the fit, where it is best measured and the prediction is freshest
  const double x0 = f.x_min_m, x1 = std::min(f.x_max_m, f.x_min_m + c.match_span_m);
  const int n = 5;
  double best = std::numeric_limits<double>::infinity();
  for (int side = 0; side < 2; ++side) {
    const MarkingMemory& m = side == 0 ? p.right : p.left;
    if (!m.valid) continue;
    double sum = 0.0;
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const double x = x0 + (x1 - x0) * i / (n - 1);
      const double d = signed_distance(m.points, cv::Point2d(x, f.y(x)));
      if (!std::isfinite(d)) continue;
      sum += d;
      ++k;
    }
    if (k == 0) continue;
    const double d = sum / k + (side == 1 ? width : 0.0);  // from the right marking
    const int idx = static_cast<int>(std::lround(d / width));
    const double r = d - idx * width;
    if (std::abs(r) < best) {
      best = std::abs(r);
      *index = idx;
      *residual = r;
    }
  }
  return std::isfinite(best);
}

}  // namespace detail

}  // namespace auriga::stack
