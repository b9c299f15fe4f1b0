// Shared by the planner and the sequence: the car's kinematic model and the end rules of a
// move, so that what is planned is what is tracked.
#pragma once

#include <cmath>

#include "auriga/stack/parking.hpp"

namespace auriga::stack::detail {

/// Rear-axle turning radius at full lock.
inline double lock_radius(const ParkingConfig& c) { return c.wheelbase_m / std::tan(c.max_steer_rad); }

/// The bicycle model over a signed distance `ds` (rear axle) with steering `steer`.
inline RoadPose advance(const RoadPose& p, double ds, double steer, double wheelbase) {
  RoadPose q = p;
  const double k = std::tan(steer) / wheelbase;
  if (std::abs(k) < 1e-9) {
    q.x_m += ds * std::cos(p.heading_rad);
    q.y_m += ds * std::sin(p.heading_rad);
  } else {
    const double dh = ds * k;
    q.heading_rad = p.heading_rad + dh;
    q.x_m += (std::sin(q.heading_rad) - std::sin(p.heading_rad)) / k;
    q.y_m -= (std::cos(q.heading_rad) - std::cos(p.heading_rad)) / k;
  }
  return q;
}

/// Whether the move `m` begun at `start` has reached its end at `p` (room aside).
/// `target_y`: the bay's centre line (entry) or the lane's (exit).
inline bool end_reached(const ParkingConfig& c, const Move& m, const RoadPose& start, const RoadPose& p,
                        double target_y) {
  const double r = lock_radius(c);
  switch (m.end) {
    case MoveEnd::HeadingBelow: return p.heading_rad <= m.value;
    case MoveEnd::HeadingAbove: return p.heading_rad >= m.value;
    case MoveEnd::PredictedLateral:
      // entry: a full-lock arc back to heading 0 from here lands at y - r (1 - cos h)
      return p.y_m - r * (1.0 - std::cos(p.heading_rad)) <= target_y + m.value;
    case MoveEnd::PredictedExit:
      // exit: the merge arc from here lands at y + r (1 - cos h); also capped by the heading
      return p.y_m + r * (1.0 - std::cos(p.heading_rad)) >= target_y || p.heading_rad >= m.value;
    case MoveEnd::PredictedExitStraight:
      return p.y_m + r * (1.0 - std::cos(p.heading_rad)) >= target_y;
    case MoveEnd::Distance:
      return std::hypot(p.x_m - start.x_m, p.y_m - start.y_m) >= m.value;
    case MoveEnd::Room: return false;
  }
  return true;
}

/// Whether the room in the move's direction is used up.
inline bool out_of_room(const Room& rm, int direction, double margin) {
  return direction > 0 ? rm.front_m <= margin : rm.rear_m <= margin;
}

}  // namespace auriga::stack::detail

namespace auriga::stack::detail {
/// The entry's move number `index`: the two full-lock reverse arcs, then forward and back at
/// full lock (alternating from `last_direction`) towards heading 0.
Move entry_move(const ParkingConfig& c, int index, int last_direction, double heading, double bias);
/// Whether, from `from`, a forward full-lock arc out (capped at exit_heading_rad) and a straight
/// reach the lane's merge point keeping plan_margin_m + exit_slack_m from the mapped cars.
bool exit_feasible(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y);
/// The least clearance of that direct exit (-1 when the model's room stops it short; below
/// plan_margin_m + exit_slack_m as soon as it is known to fail).
double exit_clearance(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y);

/// The room around the outline against a slot's precomputed corners.
Room room(const ParkingConfig& c, const SlotGeometry& g, const RoadPose& p);
/// The distance the rear axle travels along `m` from `start` until its end rule holds (0: it
/// holds at the start; infinity: never), solved in closed form on the arc or straight.
double end_distance(const ParkingConfig& c, const Move& m, const RoadPose& start, double target_y);
/// The fastest speed of a point of the outline per unit of rear-axle travel along `m` (the
/// Lipschitz constant of the clearance along the move).
double outline_speed(const ParkingConfig& c, const Move& m);
}  // namespace auriga::stack::detail
