// The manoeuvre's geometry: the room around the car in the slot, the entry rules, and the
// planner that tries them on the kinematic model before the car moves.
#include <algorithm>
#include <cmath>

#include "parking_internal.hpp"

namespace auriga::stack {

namespace {

// The distance from the segment a-b to the quarter-plane {u * su >= 0, v <= 0} of a corner at
// the origin (local frame: u along the neighbour's face, v towards the lane; su = +1 for the
// car ahead, -1 for the car behind); negative when the segment enters it.
double segment_quadrant(double au, double av, double bu, double bv, double su) {
  au *= su;
  bu *= su;
  // entering: clip the segment to u >= 0, v <= 0 (Liang-Barsky)
  double t0 = 0.0, t1 = 1.0;
  const double du = bu - au, dv = bv - av;
  auto clip = [&](double p, double q) {  // keeps p t <= q
    if (std::abs(p) < 1e-15) return q >= 0.0;
    const double r = q / p;
    if (p < 0.0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
    return t0 <= t1;
  };
  if (clip(-du, au) && clip(dv, -av)) {
    // inside: how deep the deepest end point (or the clipped piece) goes
    auto depth = [](double u, double v) { return std::min(u, -v); };
    const double d = std::max({depth(au + t0 * du, av + t0 * dv), depth(au + t1 * du, av + t1 * dv), 0.0});
    return -std::max(d, 1e-4);
  }
  auto point = [](double u, double v) { return std::hypot(std::max(0.0, -u), std::max(0.0, v)); };
  // the corner to the segment
  const double len2 = du * du + dv * dv;
  const double t = len2 > 0.0 ? std::clamp(-(au * du + av * dv) / len2, 0.0, 1.0) : 0.0;
  const double corner = std::hypot(au + t * du, av + t * dv);
  return std::min({point(au, av), point(bu, bv), corner});
}

// the outline's clearance to one neighbour's corner (x, y) whose face has slope `slope`
double outline_clearance(const ParkingConfig& c, const RoadPose& p, double x, double y, double slope, double su) {
  const double ch = std::cos(p.heading_rad), sh = std::sin(p.heading_rad);
  const double xr = -c.rear_overhang_m, xf = c.front_overhang_m, hw = 0.5 * c.width_m;
  const double cx[4] = {xr, xf, xf, xr}, cy[4] = {-hw, -hw, hw, hw};
  const double a = std::atan(slope), ca = std::cos(a), sa = std::sin(a);
  double u[4], v[4];
  for (int k = 0; k < 4; ++k) {
    const double wx = p.x_m + ch * cx[k] - sh * cy[k] - x, wy = p.y_m + sh * cx[k] + ch * cy[k] - y;
    u[k] = ca * wx + sa * wy;
    v[k] = -sa * wx + ca * wy;
  }
  double d = 1e9;
  for (int k = 0; k < 4; ++k) {
    const int f = (k + 1) % 4;
    d = std::min(d, segment_quadrant(u[k], v[k], u[f], v[f], su));
  }
  return d;
}

}  // namespace

Room room(const ParkingConfig& c, const SlotMap& m, const RoadPose& p) {
  Room r;
  if (m.rear_x_m > -1e8) {
    const double y = std::isnan(m.rear_face_y_m) ? m.face_y_m : m.rear_face_y_m;
    r.rear_m = outline_clearance(c, p, m.rear_x_m, y, m.rear_slope, -1.0);
  }
  if (m.front_x_m < 1e8) {
    const double y = std::isnan(m.front_face_y_m) ? m.face_y_m : m.front_face_y_m;
    r.front_m = outline_clearance(c, p, m.front_x_m, y, m.front_slope, 1.0);
  }
  return r;
}

namespace detail {

Move entry_move(const ParkingConfig& c, int index, int last_direction, double heading, double bias) {
  const double lock = c.max_steer_rad;
  if (index == 0) return {-1, -lock, MoveEnd::PredictedLateral, bias};
  if (index == 1) return {-1, lock, MoveEnd::HeadingBelow, 0.0};
  const int dir = last_direction > 0 ? -1 : 1;
  if (heading > 0.0) return {dir, dir > 0 ? -lock : lock, MoveEnd::HeadingBelow, 0.0};
  return {dir, dir > 0 ? lock : -lock, MoveEnd::HeadingAbove, 0.0};
}

namespace {

struct SimResult {
  RoadPose end;
  int moves = 0;
  double min_clearance = 1e9;
  bool stuck = false;
};

// one move on the model until its end rule or the room ends it
RoadPose simulate_move(const ParkingConfig& c, const SlotMap& m, const Move& mv, const RoadPose& start,
                       double target_y, double margin, double* min_clear, int max_steps = 1500) {
  constexpr double kStep = 0.004;
  RoadPose p = start;
  Room rm = room(c, m, p);
  // the clearance the move uses up: ahead of it, and on the other side once it is below
  // where the move began (a swinging corner); a neighbour the move leaves behind does not count
  const double other0 = mv.direction > 0 ? rm.rear_m : rm.front_m;
  for (int i = 0; i < max_steps; ++i) {
    if (end_reached(c, mv, start, p, target_y)) break;
    if (out_of_room(rm, mv.direction, margin)) break;
    p = advance(p, mv.direction * kStep, mv.steer_rad, c.wheelbase_m);
    rm = room(c, m, p);
    const double ahead = mv.direction > 0 ? rm.front_m : rm.rear_m;
    const double other = mv.direction > 0 ? rm.rear_m : rm.front_m;
    *min_clear = std::min(*min_clear, ahead);
    if (other < other0 - 1e-6) *min_clear = std::min(*min_clear, other);
  }
  return p;
}

SimResult simulate_entry(const ParkingConfig& c, const SlotMap& m, const RoadPose& start, double bias) {
  SimResult r;
  RoadPose p = start;
  int last_dir = 0;
  int idle_moves = 0;
  for (int k = 0; k < c.max_moves; ++k) {
    if (k >= 2 && std::abs(p.heading_rad) <= c.heading_tolerance_rad) break;
    const Move mv = entry_move(c, k, last_dir, p.heading_rad, bias);
    const RoadPose q = simulate_move(c, m, mv, p, m.target_y_m, c.plan_margin_m, &r.min_clearance);
    ++r.moves;
    idle_moves = std::hypot(q.x_m - p.x_m, q.y_m - p.y_m) < 0.005 ? idle_moves + 1 : 0;
    if (idle_moves >= 2) {
      r.stuck = true;
      break;
    }
    p = q;
    last_dir = mv.direction;
  }
  r.end = p;
  if (std::abs(p.heading_rad) > c.heading_tolerance_rad) r.stuck = true;
  return r;
}

}  // namespace

double exit_clearance(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y) {
  double clear = 1e9;
  const double lock = c.max_steer_rad;
  // the tracker's stop margin: a path the model ends early is no direct exit
  const double margin = c.plan_margin_m;
  const Move arc{1, lock, MoveEnd::PredictedExit, std::max(c.exit_heading_rad, from.heading_rad)};
  const RoadPose p = simulate_move(c, m, arc, from, lane_y, margin, &clear);
  if (!end_reached(c, arc, from, p, lane_y)) return -1.0;
  const Move straight{1, 0.0, MoveEnd::PredictedExitStraight, 0.0};
  const RoadPose q = simulate_move(c, m, straight, p, lane_y, margin, &clear);
  if (!end_reached(c, straight, p, q, lane_y)) return -1.0;
  return clear;
}

bool exit_feasible(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y) {
  return exit_clearance(c, m, from, lane_y) >= c.plan_margin_m + c.exit_slack_m;
}

}  // namespace detail

void ParkPlanner::begin(const ParkingConfig& c, const SlotMap& m, double lane_y_m, double min_start_x_m) {
  c_ = c;
  m_ = m;
  lane_y_ = lane_y_m;
  min_start_x_ = min_start_x_m;
  next_ = 0;
  best_ = ParkPlan{};
  best_cost_ = 1e18;
}

bool ParkPlanner::step(int budget) {
  const double tol_y = 0.018;
  // a planned path may come this close: moves that end on the room stop at plan_margin_m in
  // the model (to within its 4 mm step)
  const double accept = c_.plan_margin_m - 0.005;
  for (int n = 0; n < budget && next_ < kCandidates; ++n, ++next_) {
    const int i = next_ / kBiases, j = next_ % kBiases - kBiases / 2;
    const double start_x = m_.target_x_m + 0.25 + 0.02 * i;
    if (start_x < min_start_x_) continue;
    const double bias = 0.01 * j;
    const detail::SimResult r = detail::simulate_entry(c_, m_, {start_x, lane_y_, 0.0}, bias);
    if (r.stuck || r.min_clearance < accept) continue;
    const double err_y = std::abs(r.end.y_m - m_.target_y_m);
    if (err_y > tol_y) continue;
    // the straight centring move must fit between the neighbours
    const Room rm = room(c_, m_, r.end);
    const double dx = m_.target_x_m - r.end.x_m;
    if ((dx > 0.0 && dx > rm.front_m - accept) || (dx < 0.0 && -dx > rm.rear_m - accept)) continue;
    const double cost = err_y + 0.005 * r.moves + 0.02 * std::abs(dx);
    if (cost < best_cost_) {
      best_cost_ = cost;
      best_.ok = true;
      best_.start_x_m = start_x;
      best_.first_arc_bias_m = bias;
      best_.moves = r.moves;
      best_.predicted_error_m = err_y;
      best_.min_clearance_m = r.min_clearance;
    }
  }
  return done();
}

ParkPlan plan_parking(const ParkingConfig& c, const SlotMap& m, double lane_y_m, double min_start_x_m) {
  ParkPlanner p;
  p.begin(c, m, lane_y_m, min_start_x_m);
  p.step(ParkPlanner::kCandidates);
  return p.result();
}

}  // namespace auriga::stack
