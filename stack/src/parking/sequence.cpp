// ParkingSequence: the phases of section 3.3.2 on odometry (encoder + IMU heading) and the
// four range sensors. Every move stands still while the steering settles, then runs at the
// manoeuvre speed until its end rule (the planner's), the mapped room or a front / rear reading
// ends it.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../check.hpp"
#include "parking_internal.hpp"

namespace auriga::stack {

void validate(const ParkingConfig& c) {
  auto pos = [](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) detail::fail(std::string("stack.parking.") + key, v, "must be > 0");
  };
  pos("wheelbase_m", c.wheelbase_m);
  pos("width_m", c.width_m);
  pos("max_steer_rad", c.max_steer_rad);
  pos("search_speed_mps", c.search_speed_mps);
  pos("approach_speed_mps", c.approach_speed_mps);
  pos("maneuver_speed_mps", c.maneuver_speed_mps);
  pos("search_length_m", c.search_length_m);
  pos("max_depth_m", c.max_depth_m);
  if (c.plan_budget < 1) detail::fail("stack.parking.plan_budget", c.plan_budget, "must be >= 1");
  if (c.front_overhang_m + c.rear_overhang_m <= 0.0)
    detail::fail("stack.parking.front_overhang_m", c.front_overhang_m, "the car must have a length (front + rear overhang > 0)");
  if (!(c.free_depth_m < c.max_depth_m))
    detail::fail("stack.parking.free_depth_m", c.free_depth_m, "must be below max_depth_m");
  if (!(c.bay_offset_m > 0.5 * c.width_m))
    detail::fail("stack.parking.bay_offset_m", c.bay_offset_m, "must exceed half the car's width");
  const int ids[4] = {c.front_sensor, c.rear_sensor, c.left_sensor, c.right_sensor};
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (ids[i] == ids[j]) detail::fail("stack.parking.right_sensor", ids[j], "the four sensor indices must differ");
}

const char* to_string(ParkingPhase p) {
  switch (p) {
    case ParkingPhase::Idle: return "idle";
    case ParkingPhase::Search: return "search";
    case ParkingPhase::Plan: return "plan";
    case ParkingPhase::Approach: return "approach";
    case ParkingPhase::ReverseIn: return "reverse_in";
    case ParkingPhase::ShuffleIn: return "shuffle_in";
    case ParkingPhase::Centre: return "centre";
    case ParkingPhase::Parked: return "parked";
    case ParkingPhase::ExitMeasure: return "exit_measure";
    case ParkingPhase::ShuffleOut: return "shuffle_out";
    case ParkingPhase::ExitOut: return "exit_out";
    case ParkingPhase::Merge: return "merge";
    case ParkingPhase::Declined: return "declined";
    case ParkingPhase::Failed: return "failed";
  }
  return "?";
}

namespace {
// the steepest the car turns while working its way out of a short slot
constexpr double kMaxShuffleHeading = 1.0;

double wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}
std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

ParkingSequence::ParkingSequence(const ParkingConfig& c) : c_(c), mapper_(c) { validate(c); }

void ParkingSequence::reset() {
  const ParkingConfig c = c_;
  *this = ParkingSequence(c);
}

double ParkingSequence::car_length() const { return c_.front_overhang_m + c_.rear_overhang_m; }

void ParkingSequence::event(Seconds t, const std::string& what, const std::string& cause) {
  events_.push_back({.stamp_s = t, .source = "parking", .what = what, .cause = cause});
}

EventLog ParkingSequence::take_events() {
  EventLog out;
  out.swap(events_);
  return out;
}

void ParkingSequence::set_phase(ParkingPhase p, Seconds t) {
  if (p == phase_) return;
  const char* from = to_string(phase_);
  phase_ = p;
  phase_t0_ = t;
  event(t, std::string("phase:") + to_string(p), std::string("after ") + from);
}

RoadPose ParkingSequence::pose() const {
  const double dx = ox_ - ox0_, dy = oy_ - oy0_;
  const double c = std::cos(road_heading_), s = std::sin(road_heading_);
  RoadPose p;
  p.x_m = c * dx + s * dy;
  p.y_m = side_sign() * (-s * dx + c * dy);
  p.heading_rad = side_sign() * wrap(imu_heading_ - road_heading_);
  return p;
}

bool ParkingSequence::steers() const {
  switch (phase_) {
    case ParkingPhase::Idle:
    case ParkingPhase::Search:
    case ParkingPhase::Plan:
    case ParkingPhase::Approach:
    case ParkingPhase::Declined: return false;
    default: return true;
  }
}

void ParkingSequence::request_parking(double sign_distance_m, Seconds stamp_s) {
  if (!c_.enabled || active() || !have_heading_) return;
  if (finished_once_ && travelled_ - finished_travelled_ < c_.search_length_m + 1.0) return;
  mapper_.clear();
  gap_ = GapResult{};
  plan_ = ParkPlan{};
  slot_ = SlotMap{};
  direction_changes_ = 0;
  moves_ = 0;
  last_direction_ = 1;
  ox0_ = ox_;
  oy0_ = oy_;
  // the road's direction: the car's heading less its angle to the lane (refined by the fit)
  road_heading_ = wrap(imu_heading_ - lane_theta_rad_);
  fit_n_ = fit_x_ = fit_y_ = fit_xx_ = fit_xy_ = 0.0;
  frame_fixed_ = false;
  lane_y0_ = 0.0;
  sign_x_ = std::max(0.0, sign_distance_m);
  search_from_m_ = sign_x_ + c_.sign_ahead_m;
  request_stamp_ = stamp_s;
  cmd_ = {};
  set_phase(ParkingPhase::Search, stamp_s);
  event(stamp_s, "sign", fmt("parking sign %.3f m ahead of the rear axle", sign_x_));
}

void ParkingSequence::on_imu(const ImuSample& s) {
  if (!std::isfinite(s.heading_rad)) return;
  imu_heading_ = s.heading_rad;
  have_heading_ = true;
}

void ParkingSequence::on_encoder(const EncoderSample& s) {
  if (!std::isfinite(s.distance_m)) return;
  if (have_distance_) {
    const double ds = s.distance_m - last_distance_;
    ox_ += ds * std::cos(imu_heading_);
    oy_ += ds * std::sin(imu_heading_);
    travelled_ += std::abs(ds);
  }
  last_distance_ = s.distance_m;
  have_distance_ = true;
  if (std::isfinite(s.speed_mps)) enc_speed_ = s.speed_mps;
  enc_stamp_ = s.stamp_s;
}

void ParkingSequence::on_range(const RangeSample& s) {
  if (s.sensor == c_.front_sensor) {
    front_valid_ = s.valid;
    front_range_ = s.range_m;
  } else if (s.sensor == c_.rear_sensor) {
    rear_valid_ = s.valid;
    rear_range_ = s.range_m;
  }
  const int side = c_.side == ParkingSide::Right ? c_.right_sensor : c_.left_sensor;
  if (s.sensor != side) return;
  if (phase_ != ParkingPhase::Search && phase_ != ParkingPhase::Approach) return;
  // where the sensor was when it read: the car has moved on by the reading's age
  const RoadPose p = pose();
  const double age = std::max(0.0, enc_stamp_ - s.stamp_s);
  const double x = p.x_m + c_.side_sensor_x_m * std::cos(p.heading_rad) - enc_speed_ * age;
  if (mapper_.size() > 0 && x < mapper_.last_s_m()) return;  // reversing or standing: keep s increasing
  // the sensor's lateral place (right-side convention: the mapped side is at negative y)
  const double y = p.y_m - c_.side_sensor_y_m * std::cos(p.heading_rad) + c_.side_sensor_x_m * std::sin(p.heading_rad);
  mapper_.add(x, s.range_m, s.valid, y);
}

void ParkingSequence::start_move(const Move& m, Seconds t) {
  move_ = m;
  moving_ = false;
  stopping_ = false;
  tof_stopped_ = false;
  ended_by_rule_ = false;
  settle_t0_ = t;
  move_start_ = pose();
  ++moves_;
  if (last_direction_ != 0 && m.direction != last_direction_) ++direction_changes_;
  last_direction_ = m.direction;
}

double ParkingSequence::move_target_y() const {
  const bool exit = phase_ == ParkingPhase::ExitOut || phase_ == ParkingPhase::Merge || phase_ == ParkingPhase::ShuffleOut;
  return exit ? lane_y0_ : slot_.target_y_m;
}

bool ParkingSequence::move_done(const RoadPose& p) {
  // the end is judged where the car will be once stopped
  const double lead = std::abs(enc_speed_) * c_.stop_lead_s;
  const RoadPose ahead = detail::advance(p, move_.direction * lead, move_.steer_rad, c_.wheelbase_m);
  if (detail::end_reached(c_, move_, move_start_, ahead, move_target_y())) {
    ended_by_rule_ = true;
    return true;
  }
  if (detail::out_of_room(room(c_, slot_, ahead), move_.direction, c_.plan_margin_m)) return true;
  if ((move_.direction > 0 && front_valid_ && front_range_ < c_.tof_stop_m + lead) ||
      (move_.direction < 0 && rear_valid_ && rear_range_ < c_.tof_stop_m + lead)) {
    tof_stopped_ = true;
    return true;
  }
  return false;
}

// true: the gap is not taken this tick (suspect: with an event, and the search goes on beyond;
// or not decided yet)
bool ParkingSequence::gap_suspect(Seconds t) {
  // a side sensor stuck at "no echo" while it passes a parked car maps the car as free roadside:
  // the stretch reads no return throughout (a real gap does too), and the stuck ends somewhere
  // on the car, which then shows up as a "car ahead" shorter than any car before the roadside
  // is free again (a car length of stuck readings begun in the 0.365 m between two BFMC cars
  // leaves at most 0.2 m of the next car, mapped ~9 cm shorter by the cone; a whole car maps
  // 0.31 m between the free stretches either side). Such a gap is not taken: the search goes
  // on beyond the short car
  const Gap& g = gap_.gap;
  const std::vector<DepthPoint> prof = mapper_.profile();
  // a sensor stuck on an echo: the same valid reading, to the last bit, kHeldReadings times in a
  // row within the stretch (a real reading is noisy: even at the VL53L1X's 1 mm steps and 2 mm
  // of noise, 8 equal readings in a row happen about once in 10^5)
  constexpr int kHeldReadings = 8;
  int held = 0;
  for (std::size_t i = 1; i < prof.size(); ++i) {
    if (prof[i].s_m < g.start_m || prof[i].s_m > g.end_m) continue;
    const bool same = prof[i].raw_valid && prof[i - 1].raw_valid && prof[i].raw_m == prof[i - 1].raw_m;
    held = same ? held + 1 : 0;
    if (held + 1 >= kHeldReadings) {
      event(t, "gap_suspect", fmt("the stretch from %.3f m to %.3f m", g.start_m, g.end_m) +
                                  fmt(" holds one echo (%.4f m) unchanged over %.0f readings: the side sensor was stuck;",
                                      prof[i].raw_m, kHeldReadings) +
                                  " searching on beyond");
      search_from_m_ = g.end_m;
      gap_ = GapResult{};
      return true;
    }
  }
  if (g.open_end) return false;
  const Gap* next = nullptr;
  for (const Gap& s : gap_.stretches)
    if (s.start_m > g.end_m) {
      next = &s;
      break;
    }
  if (!next || next->start_m - g.end_m >= c_.short_car_m) return false;
  // the free stretch beyond the short car must be more than a glitch: a spike among the latest
  // readings looks the same until the next reading on the car repairs it (nothing follows it
  // yet), so the decision waits until that stretch has held free for 3 glitch lengths
  if (next->open_end) {
    double first = mapper_.last_s_m();
    for (auto it = prof.rbegin(); it != prof.rend() && it->depth_m >= c_.free_depth_m; ++it) first = it->s_m;
    if (mapper_.last_s_m() - first < 3.0 * c_.glitch_length_m) return true;  // not yet: decide on a later tick
  }
  // the stretch's own readings, away from its ends: the cone sees a neighbour's end face
  // (depth + car width) tan(fov / 2) = 9 cm into the stretch, and its ends reach into the
  // neighbours by depth tan(fov / 2)
  const double edge = 0.5 * c_.width_m + 2.0 * g.neighbour_depth_m * std::tan(0.5 * c_.side_fov_rad) + 0.02;
  int inside = 0;
  for (const DepthPoint& d : prof) {
    if (d.s_m <= g.start_m + edge || d.s_m >= g.end_m - edge) continue;
    if (d.raw_valid) return false;  // an echo in the stretch: not a sensor stuck at no return
    ++inside;
  }
  if (inside < 10) return false;
  event(t, "gap_suspect", fmt("the stretch from %.3f m to %.3f m read no echo throughout", g.start_m, g.end_m) +
                              fmt(" and the car ahead ends %.3f m after it (shorter than short_car_m %.3f m):",
                                  next->start_m - g.end_m, c_.short_car_m) +
                              " the side sensor was stuck; searching on beyond");
  search_from_m_ = next->start_m;
  gap_ = GapResult{};
  return true;
}

void ParkingSequence::finish_search(Seconds t) {
  const Gap& g = gap_.gap;
  // the bay: its centre line from the lane's midline; the neighbours' sides from their depth
  slot_.target_y_m = lane_y0_ - c_.bay_offset_m;
  const double sensor_y = lane_y0_ - c_.side_sensor_y_m;
  slot_.face_y_m = g.neighbour_depth_m > 0.0 ? sensor_y - g.neighbour_depth_m : slot_.target_y_m + 0.5 * c_.width_m;
  slot_.rear_x_m = g.start_m;
  slot_.front_x_m = g.end_m;
  // each neighbour's own mapped face and its corner (a car nearer the lane or yawed)
  slot_.rear_face_y_m = g.has_rear_face ? g.rear_face_y_m : std::numeric_limits<double>::quiet_NaN();
  slot_.rear_slope = g.has_rear_face ? g.rear_face_slope : 0.0;
  slot_.front_face_y_m = g.has_front_face ? g.front_face_y_m : std::numeric_limits<double>::quiet_NaN();
  slot_.front_slope = g.has_front_face ? g.front_face_slope : 0.0;
  if (g.has_rear_face || g.has_front_face)
    slot_.face_y_m = std::max(g.has_rear_face ? g.rear_face_y_m : -1e9, g.has_front_face ? g.front_face_y_m : -1e9);
  // centred between the neighbours (an open end: as near the car behind as the margin allows)
  const double centre = g.open_end ? g.start_m + c_.margin_m + 0.5 * car_length() : 0.5 * (g.start_m + g.end_m);
  slot_.target_x_m = centre - 0.5 * (c_.front_overhang_m - c_.rear_overhang_m);
  event(t, "gap", fmt("free stretch from %.3f m to %.3f m", g.start_m, g.end_m) +
                      fmt(", corners at y %.3f / %.3f m", slot_.rear_x_m > -1e8 ? room_face(true) : 0.0,
                          slot_.front_x_m < 1e8 ? room_face(false) : 0.0));
  // stop, then plan standing (spread over ticks, plan_budget model evaluations each)
  planning_ = false;
  set_phase(ParkingPhase::Plan, t);
}

double ParkingSequence::room_face(bool rear) const {
  const double y = rear ? slot_.rear_face_y_m : slot_.front_face_y_m;
  return std::isnan(y) ? slot_.face_y_m : y;
}

void ParkingSequence::finish_plan(Seconds t) {
  const Gap& g = gap_.gap;
  plan_ = planner_.result();
  if (!plan_.ok) {
    event(t, "no_plan", fmt("no collision-free entry found for the %.3f m stretch: searching on", g.length_m()));
    // look on beyond this stretch
    search_from_m_ = g.end_m + 0.01;
    gap_ = GapResult{};
    set_phase(ParkingPhase::Search, t);
    return;
  }
  event(t, "plan", fmt("reverse from x %.3f m (first arc bias %.3f m)", plan_.start_x_m, plan_.first_arc_bias_m) +
                       fmt(", %.0f moves, least clearance %.3f m", plan_.moves, plan_.min_clearance_m) +
                       fmt(", %.0f candidates over %.0f ticks", planner_.tried(), plan_ticks_) +
                       fmt(" (%.0f model evaluations)", static_cast<double>(planner_.evaluations())));
  set_phase(ParkingPhase::Approach, t);
}

void ParkingSequence::next_in_move(Seconds t) {
  const RoadPose p = pose();
  const int done_moves = moves_;
  if (done_moves >= 2 && std::abs(p.heading_rad) <= c_.heading_tolerance_rad) {
    set_phase(ParkingPhase::Centre, t);
    centre_moves_ = 0;
    next_centre_move(t);
    return;
  }
  if (done_moves >= c_.max_moves) {
    event(t, "too_many_moves", "still not parallel after max_moves: centring as it stands");
    set_phase(ParkingPhase::Centre, t);
    centre_moves_ = 0;
    next_centre_move(t);
    return;
  }
  if (done_moves >= 2) set_phase(ParkingPhase::ShuffleIn, t);
  start_move(detail::entry_move(c_, done_moves, last_direction_, p.heading_rad, plan_.first_arc_bias_m), t);
}

void ParkingSequence::next_centre_move(Seconds t) {
  const RoadPose p = pose();
  // the neighbours measured again, now that the car is parallel to them
  if (front_valid_ && front_range_ < 1.0) slot_.front_x_m = p.x_m + c_.front_sensor_x_m + front_range_;
  if (rear_valid_ && rear_range_ < 1.0) slot_.rear_x_m = p.x_m + c_.rear_sensor_x_m - rear_range_;
  const bool both = slot_.front_x_m < 1e8 && slot_.rear_x_m > -1e8 && !gap_.gap.open_end;
  const double centre = 0.5 * (slot_.front_x_m + slot_.rear_x_m) - 0.5 * (c_.front_overhang_m - c_.rear_overhang_m);
  if (both) slot_.target_x_m = centre;
  const double dx = slot_.target_x_m - p.x_m;
  if (std::abs(dx) <= c_.centre_tolerance_m || centre_moves_ >= 3) {
    set_phase(ParkingPhase::Parked, t);
    cmd_ = {0.0, 0.0};
    return;
  }
  ++centre_moves_;
  start_move({dx > 0.0 ? 1 : -1, 0.0, MoveEnd::Distance, std::abs(dx)}, t);
}

void ParkingSequence::next_out_move(Seconds t) {
  const RoadPose p = pose();
  if (out_moves_ > 0) {
    const double moved = std::hypot(p.x_m - move_start_.x_m, p.y_m - move_start_.y_m);
    idle_out_moves_ = moved < 0.005 ? idle_out_moves_ + 1 : 0;
  }
  // the direct exit, unless the last try of it from here was cut short (the room or a ToF
  // reading ended it): then at least one more shuffle first
  const bool retry = !exit_blocked_;
  exit_blocked_ = false;
  if (out_moves_ >= c_.max_moves || idle_out_moves_ >= 3) {
    event(t, "exit_failed", fmt("no way out after %.0f moves (%.0f in a row without moving): standing", out_moves_,
                                idle_out_moves_));
    set_phase(ParkingPhase::Failed, t);
    cmd_ = {0.0, 0.0};
    return;
  }
  ++out_moves_;
  if (retry && detail::exit_feasible(c_, slot_, p, lane_y0_)) {
    set_phase(ParkingPhase::ExitOut, t);
    start_move({1, c_.max_steer_rad, MoveEnd::PredictedExit, std::max(c_.exit_heading_rad, p.heading_rad)}, t);
    return;
  }
  // more moves when there is not room: back and forth at full lock, each turning the nose out
  set_phase(ParkingPhase::ShuffleOut, t);
  const Room rm = room(c_, slot_, p);
  if (out_moves_ == 1 && rm.rear_m > c_.plan_margin_m + 0.01) {
    start_move({-1, 0.0, MoveEnd::Room, 0.0}, t);  // all the room behind first
  } else if (last_direction_ < 0) {
    // forward, nose out: until a merge arc from here lands on the lane (then the exit is direct)
    start_move({1, c_.max_steer_rad, MoveEnd::PredictedExit, kMaxShuffleHeading}, t);
  } else {
    start_move({-1, -c_.max_steer_rad, MoveEnd::HeadingAbove, kMaxShuffleHeading}, t);
  }
}

void ParkingSequence::move_finished(Seconds t) {
  switch (phase_) {
    case ParkingPhase::ReverseIn:
    case ParkingPhase::ShuffleIn: next_in_move(t); break;
    case ParkingPhase::Centre: next_centre_move(t); break;
    case ParkingPhase::ShuffleOut: next_out_move(t); break;
    case ParkingPhase::ExitOut: {
      if (!ended_by_rule_) {
        // the room or a ToF reading cut the exit short: more moves
        event(t, "exit_blocked", tof_stopped_ ? std::string("the front ToF ended the exit move")
                                              : std::string("the mapped room ended the exit move"));
        exit_blocked_ = true;
        next_out_move(t);
        break;
      }
      const RoadPose p = pose();
      const Move straight{1, 0.0, MoveEnd::PredictedExitStraight, 0.0};
      if (move_.end == MoveEnd::PredictedExit && !detail::end_reached(c_, straight, p, p, lane_y0_)) {
        start_move(straight, t);
      } else {
        set_phase(ParkingPhase::Merge, t);
        start_move({1, -c_.max_steer_rad, MoveEnd::HeadingBelow, 0.0}, t);
      }
      break;
    }
    case ParkingPhase::Merge:
      finish(t, "done");
      break;
    default: break;
  }
}

void ParkingSequence::finish(Seconds t, const char* why) {
  if (why) event(t, why, "lane keeping takes over");
  set_phase(ParkingPhase::Idle, t);
  finished_once_ = true;
  finished_travelled_ = travelled_;
  cmd_ = {};
}

void ParkingSequence::fix_road_frame() {
  if (frame_fixed_) return;
  frame_fixed_ = true;
  const double den = fit_n_ * fit_xx_ - fit_x_ * fit_x_;
  if (fit_n_ < 10.0 || std::abs(den) < 1e-9) return;
  const double b = (fit_n_ * fit_xy_ - fit_x_ * fit_y_) / den;
  const double a = (fit_y_ - b * fit_x_) / fit_n_;
  if (std::abs(b) > 0.2) return;  // not a straight lane keeping: keep the first estimate
  // turn the frame onto the fitted midline; the mapped points move by far less than a mm
  road_heading_ = wrap(road_heading_ + side_sign() * std::atan(b));
  lane_y0_ = a / std::sqrt(1.0 + b * b);
}

bool ParkingSequence::step(Seconds t, const LaneContext& lane) {
  if (lane.valid) lane_theta_rad_ = lane.theta_rad;
  if (phase_ == ParkingPhase::Idle) return false;
  const RoadPose p = pose();
  switch (phase_) {
    case ParkingPhase::Search: {
      // the lane's midline in the request frame, as a line y = a + b x fitted while lane
      // keeping on the straight: its direction is the road's
      if (lane.valid) {
        const double ym = p.y_m - side_sign() * lane.offset_m;
        fit_n_ += 1.0;
        fit_x_ += p.x_m;
        fit_y_ += ym;
        fit_xx_ += p.x_m * p.x_m;
        fit_xy_ += p.x_m * ym;
        lane_y0_ = fit_y_ / fit_n_;
      }
      // something in the lane ahead (the search drives in the lane, the gaps are beside it): the
      // search ends here, and lane keeping's obstacle handling (stop, overtake) takes over
      if (front_valid_ && front_range_ < c_.search_block_m) {
        event(t, "blocked", fmt("front ToF %.3f m while searching: something stands in the lane", front_range_));
        cmd_ = {0.0, 0.0};
        set_phase(ParkingPhase::Declined, t);
        return true;
      }
      cmd_ = {0.0, c_.search_speed_mps};
      const GapQuery q{.from_m = search_from_m_,
                       .min_length_m = car_length() + 2.0 * c_.margin_m,
                       .open_end_extra_m = 0.3};
      gap_ = find_gap(mapper_.profile(), c_, q);
      if (gap_.found) {
        // the car ahead's side mapped along face_map_m before the gap is taken: its corner's
        // depth and slope come from those readings (at the first one only its end is seen)
        if (!gap_.gap.open_end && mapper_.last_s_m() < gap_.gap.end_m + c_.face_map_m) return true;
        if (gap_suspect(t)) return true;
        fix_road_frame();
        finish_search(t);
      } else if (mapper_.last_s_m() > sign_x_ + c_.sign_ahead_m + c_.search_length_m) {
        event(t, "no_space", fmt("no free stretch fits up to %.3f m beyond the sign", mapper_.last_s_m() - sign_x_));
        set_phase(ParkingPhase::Declined, t);
      }
      return true;
    }
    case ParkingPhase::Plan: {
      // standing still while the entry is searched, plan_budget model evaluations a tick; only
      // starts ahead of where the car stands are tried (it drives forward to its start)
      cmd_ = {0.0, 0.0};
      if (!planning_) {
        if (std::abs(enc_speed_) >= 0.005) return true;
        planning_ = true;
        plan_ticks_ = 0;
        planner_.begin(c_, slot_, lane_y0_, p.x_m + 0.02);
      }
      ++plan_ticks_;
      if (planner_.step(c_.plan_budget)) finish_plan(t);
      return true;
    }
    case ParkingPhase::Approach: {
      const double to_go = plan_.start_x_m - p.x_m;
      // brake into the start pose: the speed the remaining distance allows at 0.5 m/s^2
      const double v = std::clamp(std::sqrt(std::max(0.0, 2.0 * 0.5 * to_go)), 0.04, c_.approach_speed_mps);
      if (!approach_stopping_ && to_go <= std::abs(enc_speed_) * c_.stop_lead_s) approach_stopping_ = true;
      cmd_ = {0.0, approach_stopping_ ? 0.0 : v};
      if (approach_stopping_ && std::abs(enc_speed_) < 0.005) {
        approach_stopping_ = false;
        set_phase(ParkingPhase::ReverseIn, t);
        start_move(detail::entry_move(c_, 0, 1, p.heading_rad, plan_.first_arc_bias_m), t);
      }
      return true;
    }
    case ParkingPhase::Parked:
      cmd_ = {0.0, 0.0};
      if (t - phase_t0_ >= c_.wait_s) {
        set_phase(ParkingPhase::ExitMeasure, t);
        out_moves_ = 0;
      }
      return true;
    case ParkingPhase::ExitMeasure:
      cmd_ = {0.0, 0.0};
      // the readings of a car at rest: the room ahead and behind as it is now
      if (t - phase_t0_ >= std::max(0.2, c_.settle_s) && std::abs(enc_speed_) < 0.005) {
        slot_.front_x_m = front_valid_ && front_range_ < 1.5 ? p.x_m + c_.front_sensor_x_m + front_range_ : 1e9;
        slot_.rear_x_m = rear_valid_ && rear_range_ < 1.5 ? p.x_m + c_.rear_sensor_x_m - rear_range_ : -1e9;
        event(t, "room", fmt("front %.3f m, rear %.3f m (-1: out of range)", front_valid_ ? front_range_ : -1.0,
                             rear_valid_ ? rear_range_ : -1.0));
        last_direction_ = 0;
        exit_blocked_ = false;
        idle_out_moves_ = 0;
        next_out_move(t);
      }
      return true;
    case ParkingPhase::Declined:
      finish(t, nullptr);
      return false;
    case ParkingPhase::Failed:
      cmd_ = {0.0, 0.0};
      return true;
    default: break;
  }

  // a move: settle the steering standing, run, stop
  const double steer = side_sign() * move_.steer_rad;
  if (!moving_) {
    cmd_ = {steer, 0.0};
    if (t - settle_t0_ >= c_.settle_s && std::abs(enc_speed_) < 0.01) moving_ = true;
    return true;
  }
  if (!stopping_) {
    if (move_done(p)) {
      stopping_ = true;
      stop_t0_ = t;
    } else {
      cmd_ = {steer, move_.direction * c_.maneuver_speed_mps};
      return true;
    }
  }
  cmd_ = {steer, 0.0};
  if (std::abs(enc_speed_) < 0.005 && t - stop_t0_ >= 0.05) move_finished(t);
  return phase_ != ParkingPhase::Idle;
}

}  // namespace auriga::stack
