// The manoeuvre's geometry: the room around the car in the slot, the entry rules, and the
// planner that tries them on the kinematic model before the car moves.
#include <algorithm>
#include <cmath>

#include "parking_internal.hpp"

namespace auriga::stack {

Room room(const ParkingConfig& c, const SlotMap& m, const RoadPose& p) {
  Room r;
  const double ch = std::cos(p.heading_rad), sh = std::sin(p.heading_rad);
  const double xr = -c.rear_overhang_m, xf = c.front_overhang_m, hw = 0.5 * c.width_m;
  const double cx[4] = {xr, xf, xf, xr}, cy[4] = {-hw, -hw, hw, hw};
  double min_x = 1e18, max_x = -1e18;
  constexpr int kSamples = 16;
  for (int e = 0; e < 4; ++e) {
    const int f = (e + 1) % 4;
    for (int k = 0; k < kSamples; ++k) {
      const double w = static_cast<double>(k) / kSamples;
      const double a = cx[e] + w * (cx[f] - cx[e]), b = cy[e] + w * (cy[f] - cy[e]);
      const double x = p.x_m + ch * a - sh * b, y = p.y_m + sh * a + ch * b;
      if (y >= m.face_y_m) continue;
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
    }
  }
  if (min_x < 1e17) {
    r.rear_m = min_x - m.rear_x_m;
    r.front_m = m.front_x_m - max_x;
  }
  // a neighbour's corner inside the outline (the car's side swung over it)
  auto inside = [&](double x, double y) {
    const double dx = x - p.x_m, dy = y - p.y_m;
    const double u = ch * dx + sh * dy, v = -sh * dx + ch * dy;
    return u > xr && u < xf && std::abs(v) < hw;
  };
  if (m.rear_x_m > -1e8 && inside(m.rear_x_m, m.face_y_m)) r.rear_m = std::min(r.rear_m, -0.01);
  if (m.front_x_m < 1e8 && inside(m.front_x_m, m.face_y_m)) r.front_m = std::min(r.front_m, -0.01);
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
  for (int i = 0; i < max_steps; ++i) {
    if (end_reached(c, mv, start, p, target_y)) break;
    const Room rm = room(c, m, p);
    if (out_of_room(rm, mv.direction, margin)) break;
    p = advance(p, mv.direction * kStep, mv.steer_rad, c.wheelbase_m);
    const Room after = room(c, m, p);
    *min_clear = std::min({*min_clear, after.rear_m, after.front_m});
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

bool exit_feasible(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y) {
  double clear = 1e9;
  const double lock = c.max_steer_rad;
  const double margin = 0.5 * c.plan_margin_m;
  const Move arc{1, lock, MoveEnd::PredictedExit, std::max(c.exit_heading_rad, from.heading_rad)};
  RoadPose p = simulate_move(c, m, arc, from, lane_y, margin, &clear);
  if (!end_reached(c, arc, from, p, lane_y)) return false;
  const Move straight{1, 0.0, MoveEnd::PredictedExitStraight, 0.0};
  const RoadPose q = simulate_move(c, m, straight, p, lane_y, margin, &clear);
  if (!end_reached(c, straight, p, q, lane_y)) return false;
  return clear > margin;
}

}  // namespace detail

ParkPlan plan_parking(const ParkingConfig& c, const SlotMap& m, double lane_y_m) {
  ParkPlan best;
  double best_cost = 1e18;
  const double tol_y = 0.018;
  for (int i = 0; i <= 48; ++i) {
    const double start_x = m.target_x_m + 0.25 + 0.02 * i;
    for (int j = -6; j <= 6; ++j) {
      const double bias = 0.01 * j;
      const detail::SimResult r = detail::simulate_entry(c, m, {start_x, lane_y_m, 0.0}, bias);
      if (r.stuck || r.min_clearance < 0.5 * c.plan_margin_m) continue;
      const double err_y = std::abs(r.end.y_m - m.target_y_m);
      if (err_y > tol_y) continue;
      // the straight centring move must fit between the neighbours
      const Room rm = room(c, m, r.end);
      const double dx = m.target_x_m - r.end.x_m;
      if ((dx > 0.0 && dx > rm.front_m - 0.5 * c.plan_margin_m) || (dx < 0.0 && -dx > rm.rear_m - 0.5 * c.plan_margin_m))
        continue;
      const double cost = err_y + 0.005 * r.moves + 0.02 * std::abs(dx);
      if (cost < best_cost) {
        best_cost = cost;
        best.ok = true;
        best.start_x_m = start_x;
        best.first_arc_bias_m = bias;
        best.moves = r.moves;
        best.predicted_error_m = err_y;
        best.min_clearance_m = r.min_clearance;
      }
    }
  }
  return best;
}

}  // namespace auriga::stack
