// The manoeuvre's geometry: the room around the car in the slot, the entry rules, and the
// planner that tries them on the kinematic model before the car moves.
//
// A move is rolled out exactly, not in fixed steps: the model's pose is closed-form along an
// arc or a straight (advance()), the end rules (heading, predicted lateral, predicted exit,
// distance) are solved for the distance at which they hold, and the room is found by
// conservative advancement: the clearance of the outline to a neighbour changes by at most L per
// metre of rear-axle travel (L: the outline's fastest corner, its distance from the turning
// centre over the radius; 1 on a straight), so a step of (clearance - threshold) / L cannot
// cross the threshold unseen. Far from the neighbours a move takes a few long steps; near them
// the steps shrink to kMinStep. Every clearance evaluation is one unit of work, and a rollout
// stops after any number of them and resumes (ParkPlanner::step's budget).
#include <algorithm>
#include <cmath>
#include <limits>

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

}  // namespace

namespace detail {

SlotGeometry geometry(const SlotMap& m) {
  SlotGeometry g;
  auto corner = [](double x, double y, double slope, double su) {
    const double a = std::atan(slope);
    return Corner{true, x, y, std::cos(a), std::sin(a), su};
  };
  if (m.rear_x_m > -1e8)
    g.rear = corner(m.rear_x_m, std::isnan(m.rear_face_y_m) ? m.face_y_m : m.rear_face_y_m, m.rear_slope, -1.0);
  if (m.front_x_m < 1e8)
    g.front = corner(m.front_x_m, std::isnan(m.front_face_y_m) ? m.face_y_m : m.front_face_y_m, m.front_slope, 1.0);
  return g;
}

namespace {

// the outline's clearance to one neighbour's corner, its face turned by the neighbour's slope
double outline_clearance(const ParkingConfig& c, const RoadPose& p, const Corner& n) {
  const double ch = std::cos(p.heading_rad), sh = std::sin(p.heading_rad);
  const double xr = -c.rear_overhang_m, xf = c.front_overhang_m, hw = 0.5 * c.width_m;
  const double cx[4] = {xr, xf, xf, xr}, cy[4] = {-hw, -hw, hw, hw};
  double u[4], v[4];
  for (int k = 0; k < 4; ++k) {
    const double wx = p.x_m + ch * cx[k] - sh * cy[k] - n.x, wy = p.y_m + sh * cx[k] + ch * cy[k] - n.y;
    u[k] = n.ca * wx + n.sa * wy;
    v[k] = -n.sa * wx + n.ca * wy;
  }
  double d = 1e9;
  for (int k = 0; k < 4; ++k) {
    const int f = (k + 1) % 4;
    d = std::min(d, segment_quadrant(u[k], v[k], u[f], v[f], n.su));
  }
  return d;
}

constexpr double kInf = std::numeric_limits<double>::infinity();
// the longest move the model rolls out (the fixed-step model's 1500 steps of 4 mm)
constexpr double kMaxTravel = 6.0;
// the shortest step near a neighbour: a room-ended move stops at most this much travel short of
// where its clearance reaches the margin; a dip of the other side below the acceptance between
// two samples this far apart is at most L * kMinStep / 2 deep
constexpr double kMinStep = 0.001;

// the first s >= 0 at which a + b cos(h0 + w s) <= 0 (kInf: never within kMaxTravel)
double first_cos_root(double a, double b, double h0, double w) {
  if (a + b * std::cos(h0) <= 0.0) return 0.0;
  if (b == 0.0 || w == 0.0) return kInf;
  const double c = -a / b;
  if (b > 0.0 ? c <= -1.0 : c >= 1.0) return kInf;  // cos h never gets there
  const double th = std::acos(std::clamp(c, -1.0, 1.0));
  double best = kInf;
  for (const double base : {th, -th}) {
    // the first angle base + 2 pi n reached from h0 moving at rate w
    const double n = w > 0.0 ? std::ceil((h0 - base) / (2.0 * M_PI)) : std::floor((h0 - base) / (2.0 * M_PI));
    const double t = (base + 2.0 * M_PI * n - h0) / w;
    if (t >= 0.0) best = std::min(best, t);
  }
  return best;
}

}  // namespace

Room room(const ParkingConfig& c, const SlotGeometry& g, const RoadPose& p) {
  Room r;
  if (g.rear.present) r.rear_m = outline_clearance(c, p, g.rear);
  if (g.front.present) r.front_m = outline_clearance(c, p, g.front);
  return r;
}

double end_distance(const ParkingConfig& c, const Move& m, const RoadPose& s0, double target_y) {
  const double k = std::tan(m.steer_rad) / c.wheelbase_m;
  const bool straight = std::abs(k) < 1e-9;
  const double w = straight ? 0.0 : m.direction * k;  // heading change per metre travelled
  const double h0 = s0.heading_rad, r = lock_radius(c);
  auto heading_to = [&](double v, bool below) {
    if (below ? h0 <= v : h0 >= v) return 0.0;
    const double rate = below ? -w : w;
    return rate > 0.0 ? std::abs(v - h0) / rate : kInf;
  };
  // g(s) = a + b cos h(s) + q s <= 0: on an arc y(s) = y0 - (cos h(s) - cos h0) / k; on a
  // straight y(s) = y0 + direction s sin h0 (and h constant)
  auto predicted = [&](double sign_y, double offset) {
    // sign_y +1: y - r (1 - cos h) - offset <= 0 (entry); -1: offset - y - r (1 - cos h) <= 0 (exit)
    if (straight) {
      const double g0 = sign_y * (s0.y_m - offset) - r * (1.0 - std::cos(h0));
      const double q = sign_y * m.direction * std::sin(h0);
      if (g0 <= 0.0) return 0.0;
      return q < 0.0 ? g0 / -q : kInf;
    }
    const double a = sign_y * (s0.y_m + std::cos(h0) / k - offset) - r;
    const double b = r - sign_y / k;
    return first_cos_root(a, b, h0, w);
  };
  switch (m.end) {
    case MoveEnd::HeadingBelow: return heading_to(m.value, true);
    case MoveEnd::HeadingAbove: return heading_to(m.value, false);
    case MoveEnd::PredictedLateral: return predicted(1.0, target_y + m.value);
    case MoveEnd::PredictedExit: return std::min(predicted(-1.0, target_y), heading_to(m.value, false));
    case MoveEnd::PredictedExitStraight: return predicted(-1.0, target_y);
    case MoveEnd::Distance: {
      if (m.value <= 0.0) return 0.0;
      if (straight) return m.value;
      const double half = 0.5 * m.value * std::abs(k);  // the chord's half angle's sine
      return half <= 1.0 ? 2.0 * std::asin(half) / std::abs(k) : kInf;
    }
    case MoveEnd::Room: return kInf;
  }
  return 0.0;
}

double outline_speed(const ParkingConfig& c, const Move& m) {
  const double k = std::tan(m.steer_rad) / c.wheelbase_m;
  if (std::abs(k) < 1e-9) return 1.0;
  // the corner farthest from the turning centre (0, 1 / k) moves fastest
  const double yc = 1.0 / k, hw = 0.5 * c.width_m;
  double far = 0.0;
  for (const double x : {-c.rear_overhang_m, c.front_overhang_m})
    for (const double y : {-hw, hw}) far = std::max(far, std::hypot(x, y - yc));
  return far * std::abs(k);
}

void MoveRollout::begin(const ParkingConfig& c, const Move& m, const RoadPose& start, double target_y, double margin,
                        double floor) {
  mv_ = m;
  start_ = start;
  pose_ = start;
  target_y_ = target_y;
  margin_ = margin;
  floor_ = floor;
  s_ = 0.0;
  const double s_end = end_distance(c, m, start, target_y);
  s_end_ = std::min(s_end, kMaxTravel);
  rule_at_end_ = s_end <= kMaxTravel;
  lip_ = outline_speed(c, m);
  by_rule_ = s_end_ <= 0.0;
  started_ = false;
  done_ = false;
  rejected_ = false;
}

bool MoveRollout::advance(const ParkingConfig& c, const SlotGeometry& g, long& budget, double* min_clear) {
  auto ahead_of = [&](const Room& r) { return mv_.direction > 0 ? r.front_m : r.rear_m; };
  auto other_of = [&](const Room& r) { return mv_.direction > 0 ? r.rear_m : r.front_m; };
  if (done_) return true;
  if (!started_) {
    // the end rule first, then the room, as the tracker checks them
    if (s_end_ <= 0.0) return done_ = true;
    if (budget <= 0) return false;
    started_ = true;
    room_ = room(c, g, pose_);
    --budget;
    other0_ = other_of(room_);
    if (out_of_room(room_, mv_.direction, margin_)) return done_ = true;
  }
  while (budget > 0) {
    // the longest step that cannot cross the room's margin, nor the acceptance floor on either side
    const double ahead = ahead_of(room_), other = other_of(room_);
    double h = std::min(s_end_ - s_, (ahead - margin_) / lip_);
    if (floor_ > margin_) h = std::min(h, std::max(kMinStep, (ahead - floor_) / lip_));
    h = std::min(h, other > floor_ ? std::max(kMinStep, (other - floor_) / lip_) : kMinStep);
    h = std::max(h, std::min(kMinStep, s_end_ - s_));
    const double s = s_ + h;
    const RoadPose p = detail::advance(start_, mv_.direction * s, mv_.steer_rad, c.wheelbase_m);
    const Room rm = room(c, g, p);
    --budget;
    const double a = ahead_of(rm), o = other_of(rm);
    // the room used up within this step: the move ends at the last pose clear of the margin
    if (a <= margin_) return done_ = true;
    s_ = s;
    pose_ = p;
    room_ = rm;
    // the clearance the move uses up: ahead of it, and on the other side once it is below where
    // the move began (a swinging corner); a neighbour the move leaves behind does not count
    *min_clear = std::min(*min_clear, a);
    if (o < other0_ - 1e-6) *min_clear = std::min(*min_clear, o);
    if (*min_clear < floor_) {
      rejected_ = true;
      return done_ = true;
    }
    if (s_ >= s_end_) {
      by_rule_ = rule_at_end_;
      return done_ = true;
    }
  }
  return false;
}

Move entry_move(const ParkingConfig& c, int index, int last_direction, double heading, double bias) {
  const double lock = c.max_steer_rad;
  if (index == 0) return {-1, -lock, MoveEnd::PredictedLateral, bias};
  if (index == 1) return {-1, lock, MoveEnd::HeadingBelow, 0.0};
  const int dir = last_direction > 0 ? -1 : 1;
  if (heading > 0.0) return {dir, dir > 0 ? -lock : lock, MoveEnd::HeadingBelow, 0.0};
  return {dir, dir > 0 ? lock : -lock, MoveEnd::HeadingAbove, 0.0};
}

void EntryRollout::begin(const RoadPose& start, double bias) {
  bias_ = bias;
  p_ = start;
  k_ = 0;
  last_dir_ = 0;
  idle_moves_ = 0;
  in_move_ = false;
  finished_ = false;
  r_ = EntryResult{};
}

bool EntryRollout::advance(const ParkingConfig& c, const SlotMap& m, const SlotGeometry& g, double floor, long& budget) {
  while (!finished_) {
    if (!in_move_) {
      if (k_ >= c.max_moves || (k_ >= 2 && std::abs(p_.heading_rad) <= c.heading_tolerance_rad)) {
        finished_ = true;
        break;
      }
      move_ = entry_move(c, k_, last_dir_, p_.heading_rad, bias_);
      roll_.begin(c, move_, p_, m.target_y_m, c.plan_margin_m, floor);
      in_move_ = true;
    }
    if (!roll_.advance(c, g, budget, &r_.min_clearance)) return false;
    in_move_ = false;
    ++k_;
    ++r_.moves;
    if (roll_.rejected()) {
      r_.stuck = true;
      finished_ = true;
      break;
    }
    const RoadPose q = roll_.pose();
    idle_moves_ = std::hypot(q.x_m - p_.x_m, q.y_m - p_.y_m) < 0.005 ? idle_moves_ + 1 : 0;
    if (idle_moves_ >= 2) {
      r_.stuck = true;
      finished_ = true;
      break;
    }
    p_ = q;
    last_dir_ = move_.direction;
  }
  r_.end = p_;
  if (std::abs(p_.heading_rad) > c.heading_tolerance_rad) r_.stuck = true;
  return true;
}

double exit_clearance(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y) {
  double clear = 1e9;
  const double lock = c.max_steer_rad;
  // the tracker's stop margin: a path the model ends early is no direct exit
  const double margin = c.plan_margin_m;
  const double floor = c.plan_margin_m + c.exit_slack_m;
  const SlotGeometry g = geometry(m);
  long budget = std::numeric_limits<long>::max();
  MoveRollout roll;
  const Move arc{1, lock, MoveEnd::PredictedExit, std::max(c.exit_heading_rad, from.heading_rad)};
  roll.begin(c, arc, from, lane_y, margin, floor);
  roll.advance(c, g, budget, &clear);
  if (roll.rejected()) return clear;
  const RoadPose p = roll.pose();
  if (!roll.end_reached()) return -1.0;
  const Move straight{1, 0.0, MoveEnd::PredictedExitStraight, 0.0};
  roll.begin(c, straight, p, lane_y, margin, floor);
  roll.advance(c, g, budget, &clear);
  if (roll.rejected()) return clear;
  if (!roll.end_reached()) return -1.0;
  return clear;
}

bool exit_feasible(const ParkingConfig& c, const SlotMap& m, const RoadPose& from, double lane_y) {
  return exit_clearance(c, m, from, lane_y) >= c.plan_margin_m + c.exit_slack_m;
}

}  // namespace detail

Room room(const ParkingConfig& c, const SlotMap& m, const RoadPose& p) { return detail::room(c, detail::geometry(m), p); }

void ParkPlanner::begin(const ParkingConfig& c, const SlotMap& m, double lane_y_m, double min_start_x_m) {
  c_ = c;
  m_ = m;
  g_ = detail::geometry(m);
  lane_y_ = lane_y_m;
  min_start_x_ = min_start_x_m;
  next_ = 0;
  in_candidate_ = false;
  evaluations_ = 0;
  best_ = ParkPlan{};
  best_cost_ = 1e18;
}

bool ParkPlanner::step(long budget) {
  const double tol_y = 0.018;
  // a planned path may come this close: the model ends a room-ended move within kMinStep of
  // plan_margin_m, the tracker within its stop lead
  const double accept = c_.plan_margin_m - 0.005;
  const long given = budget;
  while (next_ < kCandidates && budget > 0) {
    const int i = next_ / kBiases, j = next_ % kBiases - kBiases / 2;
    const double start_x = m_.target_x_m + 0.25 + 0.02 * i;
    if (!in_candidate_) {
      if (start_x < min_start_x_) {
        ++next_;
        continue;
      }
      entry_.begin({start_x, lane_y_, 0.0}, 0.01 * j);
      in_candidate_ = true;
    }
    if (!entry_.advance(c_, m_, g_, accept, budget)) break;
    const detail::EntryResult& r = entry_.result();
    const double err_y = std::abs(r.end.y_m - m_.target_y_m);
    if (r.stuck || r.min_clearance < accept || err_y > tol_y) {
      in_candidate_ = false;
      ++next_;
      continue;
    }
    // the straight centring move must fit between the neighbours (one more evaluation: the
    // next tick's when this one's are used up)
    if (budget <= 0) break;
    const Room rm = detail::room(c_, g_, r.end);
    --budget;
    in_candidate_ = false;
    ++next_;
    const double dx = m_.target_x_m - r.end.x_m;
    if ((dx > 0.0 && dx > rm.front_m - accept) || (dx < 0.0 && -dx > rm.rear_m - accept)) continue;
    const double cost = err_y + 0.005 * r.moves + 0.02 * std::abs(dx);
    if (cost < best_cost_) {
      best_cost_ = cost;
      best_.ok = true;
      best_.start_x_m = start_x;
      best_.first_arc_bias_m = 0.01 * j;
      best_.moves = r.moves;
      best_.predicted_error_m = err_y;
      best_.min_clearance_m = r.min_clearance;
    }
  }
  evaluations_ += given - budget;
  return done();
}

ParkPlan plan_parking(const ParkingConfig& c, const SlotMap& m, double lane_y_m, double min_start_x_m) {
  ParkPlanner p;
  p.begin(c, m, lane_y_m, min_start_x_m);
  p.step(std::numeric_limits<long>::max());
  return p.result();
}

}  // namespace auriga::stack
