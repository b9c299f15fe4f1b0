#include "auriga/stack/behaviour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "check.hpp"

namespace auriga::stack {

void validate(const BehaviourConfig& c) {
  const std::string p = "stack.behaviour.";
  detail::check_range(p + "front_from_camera_m", c.front_from_camera_m, -2.0, 2.0);
  detail::check_int(p + "confirm_observations", c.confirm_observations, 1, 100);
  detail::check_range(p + "match_m", c.match_m, 0.01, 10.0);
  detail::check_range(p + "max_sign_distance_m", c.max_sign_distance_m, 0.1, 100.0);
  detail::check_range(p + "forget_behind_m", c.forget_behind_m, 0.0, 100.0);
  detail::check_range(p + "decel_mps2", c.decel_mps2, 0.05, 20.0);
  detail::check_range(p + "creep_speed_mps", c.creep_speed_mps, 0.0, 1.0);
  detail::check_range(p + "stand_speed_mps", c.stand_speed_mps, 0.0, 1.0);
  detail::check_range(p + "stop_line_from_sign_m", c.stop_line_from_sign_m, -2.0, 5.0);
  detail::check_range(p + "stop_gap_m", c.stop_gap_m, 0.0, 2.0);
  detail::check_range(p + "stop_hold_s", c.stop_hold_s, 0.0, 60.0);
  detail::check_range(p + "stop_line_max_m", c.stop_line_max_m, 0.0, 10.0);
  detail::check_range(p + "stop_line_match_m", c.stop_line_match_m, 0.005, 1.0);
  detail::check_range(p + "marks_zone_m", c.marks_zone_m, 0.0, 20.0);
  detail::check_range(p + "light_stop_gap_m", c.light_stop_gap_m, 0.0, 5.0);
  detail::check_range(p + "crosswalk_speed_mps", c.crosswalk_speed_mps, 0.0, 10.0);
  detail::check_range(p + "crosswalk_slow_before_m", c.crosswalk_slow_before_m, 0.0, 10.0);
  detail::check_range(p + "crosswalk_zone_m", c.crosswalk_zone_m, 0.0, 20.0);
  detail::check_range(p + "pedestrian_range_m", c.pedestrian_range_m, 0.0, 10.0);
  detail::check_range(p + "crosswalk_clear_s", c.crosswalk_clear_s, 0.0, 60.0);
  detail::check_range(p + "obstacle_stop_m", c.obstacle_stop_m, 0.0, 10.0);
  detail::check_range(p + "obstacle_slow_m", c.obstacle_slow_m, 0.0, 10.0);
  detail::check_range(p + "clear_s", c.clear_s, 0.0, 60.0);
  detail::check_int(p + "front_sensor", c.front_sensor, 0, 255);
  detail::check_range(p + "range_timeout_s", c.range_timeout_s, 0.001, 10.0);
  detail::check_range(p + "highway_speed_mps", c.highway_speed_mps, 0.0, 10.0);
  detail::check_range(p + "parking_trigger_m", c.parking_trigger_m, 0.0, 10.0);
  validate(c.marks);
  detail::check_int(p + "camera_confirm_frames", c.camera_confirm_frames, 1, 100);
  detail::check_range(p + "camera_match_m", c.camera_match_m, 0.005, 2.0);
  detail::check_range(p + "camera_timeout_s", c.camera_timeout_s, 0.001, 10.0);
  validate(c.camera_obstacle);
  if (c.obstacle_slow_m < c.obstacle_stop_m)
    detail::fail(p + "obstacle_slow_m", c.obstacle_slow_m,
                 "must be >= stack.behaviour.obstacle_stop_m = " + std::to_string(c.obstacle_stop_m));
  if (c.stand_speed_mps > c.creep_speed_mps && c.creep_speed_mps > 0.0)
    detail::fail(p + "stand_speed_mps", c.stand_speed_mps,
                 "must be <= stack.behaviour.creep_speed_mps = " + std::to_string(c.creep_speed_mps) +
                     " (the car would count as standing while it creeps)");
}

const char* to_string(BehaviourState s) {
  switch (s) {
    case BehaviourState::Cruise: return "cruise";
    case BehaviourState::StopApproach: return "stop_approach";
    case BehaviourState::StopHold: return "stop_hold";
    case BehaviourState::LightStop: return "light_stop";
    case BehaviourState::Crosswalk: return "crosswalk";
    case BehaviourState::CrosswalkYield: return "crosswalk_yield";
    case BehaviourState::Obstacle: return "obstacle";
    case BehaviourState::Parking: return "parking";
  }
  return "?";
}

namespace {

std::string metres(const char* what, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s %.2f m", what, v);
  return buf;
}

std::string class_name(int id) {
  return id >= 0 && id < kSignClassCount ? std::string(sign_class_names()[static_cast<std::size_t>(id)]) : "?";
}

bool is_red_or_yellow(int id) {
  return id == static_cast<int>(SignClass::TrafficLightRed) || id == static_cast<int>(SignClass::TrafficLightYellow);
}

}  // namespace

Behaviour::Behaviour(const BehaviourConfig& config) : config_(config) {
  validate(config_);
  reset();
}

void Behaviour::reset() {
  out_ = BehaviourOutput{};
  tracks_.clear();
  front_m_ = 0.0;
  highway_ = false;
  stop_at_m_ = 0.0;
  stop_track_ = -1;
  next_id_ = 0;
  line_at_m_.reset();
  line_cand_m_ = 0.0;
  line_cand_seen_ = 0;
  marks_at_m_ = 0.0;
  marks_seen_ = 0;
  marks_acted_ = false;
  line_event_.clear();
  stood_since_ = -1.0;
  zone_end_m_ = 0.0;
  clear_since_ = -1.0;
  cam_seen_ = 0;
  cam_cand_at_m_ = 0.0;
  cam_stamp_s_ = -1e300;
  resume_ = BehaviourState::Cruise;
  after_obstacle_ = BehaviourState::Cruise;
}

Behaviour::Track* Behaviour::find_track(int id) {
  for (auto& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

void Behaviour::on_signs(const std::vector<SignObservation>& observations, double odometry_at_capture_m) {
  for (const auto& o : observations) {
    if (!o.has_distance || !std::isfinite(o.distance_m) || o.class_id < 0 || o.class_id >= kSignClassCount ||
        o.distance_m > config_.max_sign_distance_m)
      continue;
    // forward distance from the camera: the observation's distance is to the face centre
    const double z = std::sqrt(std::max(0.0, o.distance_m * o.distance_m - o.lateral_m * o.lateral_m));
    const double at = odometry_at_capture_m + z;
    const bool light = is_traffic_light(o.class_id);
    Track* match = nullptr;
    for (auto& t : tracks_) {
      if (is_traffic_light(t.class_id) != light || (!light && t.class_id != o.class_id)) continue;
      if (std::abs(t.at_m - at) <= config_.match_m) {
        match = &t;
        break;
      }
    }
    // nearer observations place a sign better (the distance error grows with z): weights 1 / z^2
    const double w = 1.0 / std::max(0.05, z * z);
    if (!match) {
      Track t;
      t.id = next_id_++;
      t.class_id = o.class_id;
      t.at_m = at;
      t.seen = 1;
      t.weight = w;
      t.colour_run = 1;
      t.last_stamp_s = o.stamp_s;
      tracks_.push_back(t);
      continue;
    }
    match->at_m = (match->at_m * match->weight + at * w) / (match->weight + w);
    match->weight += w;
    ++match->seen;
    if (light) {
      if (match->class_id == o.class_id && o.stamp_s > match->last_stamp_s)
        ++match->colour_run;
      else if (match->class_id != o.class_id)
        match->colour_run = 1;
      match->class_id = o.class_id;
    }
    match->last_stamp_s = o.stamp_s;
  }
}

void Behaviour::on_stop_line(Seconds, double distance_from_camera_m, double odometry_at_capture_m) {
  if (out_.state != BehaviourState::StopApproach) return;
  const double at = odometry_at_capture_m + distance_from_camera_m;
  const double ahead = at - front_m_;
  if (ahead < -0.05 || ahead > config_.stop_line_max_m) return;
  // sightings that agree confirm the line; a lone one (a false band) does not move the stop
  if (line_cand_seen_ > 0 && std::abs(at - line_cand_m_) <= config_.stop_line_match_m) {
    line_cand_m_ = (line_cand_m_ * line_cand_seen_ + at) / (line_cand_seen_ + 1);
    ++line_cand_seen_;
  } else {
    line_cand_m_ = at;
    line_cand_seen_ = 1;
  }
  if (line_cand_seen_ < config_.confirm_observations) return;
  if (!line_at_m_) line_event_ = metres("stop line in the bird's-eye view, ahead of the front", line_cand_m_ - front_m_);
  // the latest sighting is the nearest, so the best placed
  line_at_m_ = at;
}

void Behaviour::on_crosswalk_marks(Seconds, double distance_from_camera_m, double odometry_at_capture_m) {
  // while the parking sequence drives, the camera looks across the bays (their lines, the dashed
  // edge, at any heading): no zebra seen then is one on the road ahead
  if (out_.state == BehaviourState::Parking) return;
  const double at = odometry_at_capture_m + distance_from_camera_m;
  if (marks_seen_ > 0 && std::abs(at - marks_at_m_) <= config_.match_m) {
    // once the near edge has left the view the first zebra row is farther: the nearest sighting
    marks_at_m_ = std::min(marks_at_m_, at);
    ++marks_seen_;
  } else if (marks_seen_ == 0 || at - marks_at_m_ > config_.match_m) {
    marks_at_m_ = at;
    marks_seen_ = 1;
    marks_acted_ = false;
  }
}

void Behaviour::event(Seconds t, const char* kind, std::string cause) {
  out_.events.push_back(StackEvent{.stamp_s = t, .source = "behaviour", .what = kind, .cause = std::move(cause)});
}

void Behaviour::enter(BehaviourState s, Seconds t, const char* kind, std::string cause) {
  out_.state = s;
  event(t, kind, std::move(cause));
}

double Behaviour::profile_speed(double remaining_m, double cruise) const {
  if (remaining_m <= 0.005) return 0.0;
  return std::min(cruise, std::max(config_.creep_speed_mps, std::sqrt(2.0 * config_.decel_mps2 * remaining_m)));
}

void Behaviour::on_camera_obstacle(Seconds stamp_s, bool found, double distance_from_camera_m,
                                   double odometry_at_capture_m) {
  if (!found || !std::isfinite(distance_from_camera_m)) {
    cam_seen_ = 0;
    return;
  }
  const double at = odometry_at_capture_m + distance_from_camera_m;
  cam_seen_ = cam_seen_ > 0 && std::abs(at - cam_cand_at_m_) <= config_.camera_match_m ? cam_seen_ + 1 : 1;
  cam_cand_at_m_ = at;
  if (cam_seen_ >= config_.camera_confirm_frames) cam_stamp_s_ = stamp_s;
}

const BehaviourOutput& Behaviour::step(const BehaviourInput& in) {
  const BehaviourConfig& c = config_;
  const Seconds t = in.t_s;
  out_.events.clear();
  if (!line_event_.empty()) {
    event(t, "record", std::move(line_event_));
    line_event_.clear();
  }
  out_.request_parking = false;
  front_m_ = in.odometry_m + c.front_from_camera_m;
  const double cruise = highway_ ? c.highway_speed_mps : in.cruise_speed_mps;
  const double tof = in.front_range_valid && std::isfinite(in.front_range_m) ? in.front_range_m : 1e9;
  // the camera's confirmed obstacle, front to its foot now (it stands: carried by odometry)
  const bool cam_on = cam_seen_ >= c.camera_confirm_frames && t - cam_stamp_s_ <= c.camera_timeout_s + 1e-9;
  const double cam = cam_on ? std::max(0.0, cam_cand_at_m_ - front_m_) : 1e9;
  const double range = std::min(tof, cam);
  const char* cue = cam < tof ? "camera" : "front ToF";

  // signs far behind are forgotten (a lap later the same sign is a new one)
  std::erase_if(tracks_, [&](const Track& tr) { return tr.at_m < front_m_ - c.forget_behind_m && tr.id != stop_track_; });

  // confirmed signs act
  const BehaviourState s0 = out_.state;
  const bool free_to_stop = s0 == BehaviourState::Cruise || s0 == BehaviourState::Crosswalk;
  for (auto& tr : tracks_) {
    if (tr.acted || tr.seen < c.confirm_observations) continue;
    const double ahead = tr.at_m - front_m_;  // front to the sign
    const SignClass cls = static_cast<SignClass>(tr.class_id);
    const std::string name = class_name(tr.class_id);
    switch (cls) {
      case SignClass::Stop: {
        if (!free_to_stop || out_.state != s0) break;
        const double stop_at = tr.at_m + c.stop_line_from_sign_m - c.stop_gap_m;
        tr.acted = true;
        if (stop_at - front_m_ < -0.02) {
          event(t, "record", metres("stop sign seen too late to stop: its line", stop_at + c.stop_gap_m - front_m_));
          break;
        }
        stop_at_m_ = stop_at;
        stop_track_ = tr.id;
        line_at_m_.reset();
        line_cand_seen_ = 0;
        resume_ = out_.state;
        enter(BehaviourState::StopApproach, t, "stop", metres("stop sign, line ahead of the front", stop_at + c.stop_gap_m - front_m_));
        break;
      }
      case SignClass::TrafficLightRed:
      case SignClass::TrafficLightYellow:
      case SignClass::TrafficLightGreen: {
        const double stop_at = tr.at_m - c.light_stop_gap_m;
        if (stop_at - front_m_ < 0.0) {
          tr.acted = true;  // past its stop point: whatever it shows, the car goes through
          break;
        }
        if (!free_to_stop || out_.state != s0 || !is_red_or_yellow(tr.class_id) ||
            tr.colour_run < c.confirm_observations)
          break;
        stop_at_m_ = stop_at;
        stop_track_ = tr.id;
        resume_ = out_.state;
        enter(BehaviourState::LightStop, t, "stop", metres((name + " light ahead of the front").c_str(), ahead));
        break;
      }
      case SignClass::Crosswalk:
        if (ahead > c.crosswalk_slow_before_m) break;
        if (out_.state == BehaviourState::Cruise) {
          tr.acted = true;
          zone_end_m_ = tr.at_m + c.crosswalk_zone_m;
          enter(BehaviourState::Crosswalk, t, "slow", metres("crosswalk sign ahead of the front", ahead));
        } else if (out_.state == BehaviourState::Crosswalk) {
          tr.acted = true;
          zone_end_m_ = std::max(zone_end_m_, tr.at_m + c.crosswalk_zone_m);
        }
        break;
      case SignClass::HighwayEntrance:
        if (ahead > 0.0) break;
        tr.acted = true;
        if (!highway_) event(t, "highway_on", "highway entrance sign passed");
        highway_ = true;
        break;
      case SignClass::HighwayExit:
        if (ahead > 0.0) break;
        tr.acted = true;
        if (highway_) event(t, "highway_off", "highway exit sign passed");
        highway_ = false;
        break;
      case SignClass::Parking:
        if (!in.parking_available) {
          tr.acted = true;
          event(t, "record", metres("parking sign (no parking sequence to hand over to), ahead", ahead));
          break;
        }
        if (ahead > c.parking_trigger_m || out_.state != BehaviourState::Cruise) break;
        tr.acted = true;
        out_.request_parking = true;
        out_.parking_sign_distance_m = ahead;
        enter(BehaviourState::Parking, t, "parking", metres("parking sign ahead of the front", ahead));
        break;
      case SignClass::Priority:
      case SignClass::Roundabout:
      case SignClass::OneWay:
      case SignClass::NoEntry:
        tr.acted = true;
        event(t, "record", metres((name + " sign, ahead").c_str(), ahead));
        break;
    }
  }

  // confirmed zebra markings: a crosswalk zone as a crosswalk sign gives (also without the sign)
  if (marks_seen_ >= c.confirm_observations && !marks_acted_) {
    const double ahead = marks_at_m_ - front_m_;
    if (ahead < -c.marks_zone_m) {
      marks_seen_ = 0;  // behind: forgotten
    } else if (ahead <= c.crosswalk_slow_before_m) {
      if (out_.state == BehaviourState::Cruise) {
        marks_acted_ = true;
        zone_end_m_ = marks_at_m_ + c.marks_zone_m;
        enter(BehaviourState::Crosswalk, t, "slow", metres("crosswalk markings ahead of the front", ahead));
      } else if (out_.state == BehaviourState::Crosswalk) {
        marks_acted_ = true;
        zone_end_m_ = std::max(zone_end_m_, marks_at_m_ + c.marks_zone_m);
      }
    }
  }

  // an obstacle in front stops the car from any moving state
  const BehaviourState s = out_.state;
  const bool moving_state = s == BehaviourState::Cruise || s == BehaviourState::Crosswalk ||
                            s == BehaviourState::StopApproach || s == BehaviourState::LightStop;
  if (moving_state) {
    if (s == BehaviourState::Crosswalk && range < c.pedestrian_range_m) {
      clear_since_ = -1.0;
      enter(BehaviourState::CrosswalkYield, t, "yield", metres((std::string("crosswalk: ") + cue).c_str(), range));
    } else if (range < c.obstacle_stop_m) {
      clear_since_ = -1.0;
      after_obstacle_ = s;
      enter(BehaviourState::Obstacle, t, "stop", metres((std::string("obstacle: ") + cue).c_str(), range));
    }
  }

  // the state's speed
  double v = cruise;
  switch (out_.state) {
    case BehaviourState::Cruise:
      v = cruise;
      break;
    case BehaviourState::StopApproach: {
      if (const Track* tr = find_track(stop_track_)) stop_at_m_ = tr->at_m + c.stop_line_from_sign_m - c.stop_gap_m;
      // a stop line seen in the bird's-eye view places the stop better than the sign
      if (line_at_m_) stop_at_m_ = *line_at_m_ - c.stop_gap_m;
      const double remaining = stop_at_m_ - front_m_;
      v = profile_speed(remaining, resume_ == BehaviourState::Crosswalk ? std::min(cruise, c.crosswalk_speed_mps) : cruise);
      if (v == 0.0 && std::abs(in.speed_mps) < c.stand_speed_mps) {
        stood_since_ = t;
        enter(BehaviourState::StopHold, t, "stand", metres("at the stop line: front before it", stop_at_m_ + c.stop_gap_m - front_m_));
      }
      break;
    }
    case BehaviourState::StopHold:
      v = 0.0;
      if (t - stood_since_ >= c.stop_hold_s - 1e-9) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "stood %.2f s at the stop line", t - stood_since_);
        stop_track_ = -1;
        line_at_m_.reset();
        line_cand_seen_ = 0;
        enter(resume_ == BehaviourState::Crosswalk ? BehaviourState::Crosswalk : BehaviourState::Cruise, t, "go", buf);
        v = out_.state == BehaviourState::Crosswalk ? std::min(cruise, c.crosswalk_speed_mps) : cruise;
      }
      break;
    case BehaviourState::LightStop: {
      Track* tr = find_track(stop_track_);
      if (!tr) {
        stop_track_ = -1;
        enter(BehaviourState::Cruise, t, "go", "traffic light forgotten");
        break;
      }
      stop_at_m_ = tr->at_m - c.light_stop_gap_m;
      if (tr->class_id == static_cast<int>(SignClass::TrafficLightGreen) && tr->colour_run >= c.confirm_observations) {
        tr->acted = true;
        stop_track_ = -1;
        enter(resume_ == BehaviourState::Crosswalk ? BehaviourState::Crosswalk : BehaviourState::Cruise, t, "go",
              metres("green light ahead of the front", tr->at_m - front_m_));
        break;
      }
      v = profile_speed(stop_at_m_ - front_m_, cruise);
      break;
    }
    case BehaviourState::Crosswalk:
      v = std::min(cruise, c.crosswalk_speed_mps);
      if (front_m_ > zone_end_m_) enter(BehaviourState::Cruise, t, "go", "crosswalk zone left");
      break;
    case BehaviourState::CrosswalkYield:
    case BehaviourState::Obstacle: {
      v = 0.0;
      const bool yield = out_.state == BehaviourState::CrosswalkYield;
      const double limit = yield ? c.pedestrian_range_m : c.obstacle_stop_m;
      const double wait = yield ? c.crosswalk_clear_s : c.clear_s;
      if (range < limit) {
        clear_since_ = -1.0;
      } else if (clear_since_ < 0.0) {
        clear_since_ = t;
      } else if (t - clear_since_ >= wait - 1e-9) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "front ToF and camera clear for %.2f s", t - clear_since_);
        enter(out_.state == BehaviourState::CrosswalkYield ? BehaviourState::Crosswalk : after_obstacle_, t, "go", buf);
        clear_since_ = -1.0;
      }
      break;
    }
    case BehaviourState::Parking:
      v = 0.0;
      if (!in.parking_active && !out_.request_parking) enter(BehaviourState::Cruise, t, "go", "parking sequence done");
      break;
  }
  // slowing down towards something in front (the stop range), in the moving states
  const BehaviourState sf = out_.state;
  if ((sf == BehaviourState::Cruise || sf == BehaviourState::Crosswalk || sf == BehaviourState::StopApproach ||
       sf == BehaviourState::LightStop) &&
      range < c.obstacle_slow_m && c.obstacle_slow_m > c.obstacle_stop_m) {
    const double k = std::clamp((range - c.obstacle_stop_m) / (c.obstacle_slow_m - c.obstacle_stop_m), 0.0, 1.0);
    v = std::min(v, std::max(c.creep_speed_mps, k * cruise));
  }
  out_.speed_mps = v;
  out_.highway = highway_;
  return out_;
}

}  // namespace auriga::stack
