// The entry planner of sessions 5-6 (fixed 4 mm steps, a clearance evaluation each), kept for
// the tests and the benchmark as the reference the exact rollout is held to.
#pragma once

#include <algorithm>
#include <cmath>

#include "auriga/stack/parking.hpp"
#include "../../stack/src/parking/parking_internal.hpp"

namespace auriga::stack::reference {

using detail::advance;
using detail::end_reached;
using detail::entry_move;
using detail::out_of_room;
struct SimResult {
  RoadPose end;
  int moves = 0;
  double min_clearance = 1e9;
  bool stuck = false;
};

// one move on the model until its end rule or the room ends it
inline RoadPose simulate_move(const ParkingConfig& c, const SlotMap& m, const Move& mv, const RoadPose& start,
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

inline SimResult simulate_entry(const ParkingConfig& c, const SlotMap& m, const RoadPose& start, double bias) {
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


inline ParkPlan plan(const ParkingConfig& c, const SlotMap& m, double lane_y, double min_start_x = -1e9) {
  ParkPlan best;
  double best_cost = 1e18;
  const double accept = c.plan_margin_m - 0.005;
  for (int n = 0; n < ParkPlanner::kCandidates; ++n) {
    const int i = n / ParkPlanner::kBiases, j = n % ParkPlanner::kBiases - ParkPlanner::kBiases / 2;
    const double start_x = m.target_x_m + 0.25 + 0.02 * i;
    if (start_x < min_start_x) continue;
    const SimResult r = simulate_entry(c, m, {start_x, lane_y, 0.0}, 0.01 * j);
    if (r.stuck || r.min_clearance < accept) continue;
    const double err_y = std::abs(r.end.y_m - m.target_y_m);
    if (err_y > 0.018) continue;
    const Room rm = room(c, m, r.end);
    const double dx = m.target_x_m - r.end.x_m;
    if ((dx > 0.0 && dx > rm.front_m - accept) || (dx < 0.0 && -dx > rm.rear_m - accept)) continue;
    const double cost = err_y + 0.005 * r.moves + 0.02 * std::abs(dx);
    if (cost < best_cost) {
      best_cost = cost;
      best = {true, start_x, 0.01 * j, r.moves, err_y, r.min_clearance};
    }
  }
  return best;
}
}  // namespace auriga::stack::reference
