#include "auriga/sim/actors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

namespace auriga::sim {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string idx(std::size_t i) { return std::to_string(i); }

std::string key_of(const std::vector<std::string>& path) {
  std::string k;
  for (const auto& e : path) {
    const bool index = !e.empty() && std::all_of(e.begin(), e.end(), [](char c) { return c >= '0' && c <= '9'; });
    k += index ? "[" + e + "]" : (k.empty() ? e : "." + e);
  }
  return k;
}

}  // namespace

ActorError::ActorError(std::vector<std::string> p, const std::string& what)
    : std::invalid_argument(key_of(p) + ": " + what), path(std::move(p)) {}

std::string ActorError::key() const { return key_of(path); }

void validate(const ActorsSpec& a, const tracks::Road& road, const std::vector<tracks::Prop>& props) {
  const double length = road.length_m();
  const tracks::LaneLayout& layout = road.layout();
  const double half = layout.half_width_m();
  std::set<int> ids;
  for (const auto& p : props) ids.insert(p.id);
  auto check_id = [&](const std::vector<std::string>& path, int id) {
    if (!ids.insert(id).second)
      throw ActorError(path, "id " + std::to_string(id) + " is already used by a prop or another actor: ids must be unique");
  };
  auto check_station = [&](const std::vector<std::string>& path, double s) {
    if (!(s >= 0.0 && s < length))
      throw ActorError(path, "off the track: must be in [0, " + num(length) + ") m (the road's length), got " + num(s));
  };
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const ObstacleSpec& o = a.obstacles[i];
    const std::vector<std::string> base = {"actors", "obstacles", idx(i)};
    auto at = [&](const char* k) {
      auto p = base;
      p.emplace_back(k);
      return p;
    };
    check_station(at("station_m"), o.station_m);
    const double off = layout.lane_center_offset_m(layout.driving_lane) + o.lateral_m;
    if (std::abs(off) > half)
      throw ActorError(at("lateral_m"), "off the road: its centre would be " + num(off) +
                                            " m from the road centre, beyond the road's edge at " + num(half) +
                                            " m, got " + num(o.lateral_m));
    check_id(at("id"), o.id);
  }
  for (std::size_t i = 0; i < a.pedestrians.size(); ++i) {
    const PedestrianSpec& p = a.pedestrians[i];
    const std::vector<std::string> base = {"actors", "pedestrians", idx(i)};
    auto at = [&](const char* k) {
      auto q = base;
      q.emplace_back(k);
      return q;
    };
    check_station(at("station_m"), p.station_m);
    if (p.schedule_s.size() > 0 && p.from_offset_m == p.to_offset_m)
      throw ActorError(at("to_offset_m"), "must differ from from_offset_m (" + num(p.from_offset_m) + ") for a walk");
    const double crossing = std::abs(p.to_offset_m - p.from_offset_m) / p.speed_mps;
    for (std::size_t k = 1; k < p.schedule_s.size(); ++k) {
      auto q = at("schedule_s");
      q.push_back(idx(k));
      const double prev = p.schedule_s[k - 1], t = p.schedule_s[k];
      if (!(t > prev))
        throw ActorError(q, "departure times must increase: got " + num(t) + " after " + num(prev));
      if (t < prev + crossing)
        throw ActorError(q, "departs at " + num(t) + " s while the crossing that began at " + num(prev) +
                                " s lasts until " + num(prev + crossing) + " s (" + num(crossing) + " s at " +
                                num(p.speed_mps) + " m/s)");
    }
    check_id(at("id"), p.id);
  }
}

std::vector<tracks::Prop> obstacle_props(const ActorsSpec& a, const tracks::Road& road) {
  std::vector<tracks::Prop> out;
  const tracks::LaneLayout& layout = road.layout();
  for (const ObstacleSpec& o : a.obstacles) {
    const double s = road.centerline().normalize_station(o.station_m);
    const Eigen::Vector2d xy = road.point_at(s, layout.lane_center_offset_m(layout.driving_lane) + o.lateral_m);
    tracks::Prop p;
    p.kind = tracks::PropKind::Box;
    p.id = o.id;
    p.x_m = xy.x();
    p.y_m = xy.y();
    p.yaw_rad = road.centerline().heading_at(s) + o.yaw_deg * std::numbers::pi / 180.0;
    p.length_m = o.length_m;
    p.width_m = o.width_m;
    p.height_m = o.height_m;
    p.color_rgb = o.color_rgb;
    out.push_back(p);
  }
  return out;
}

PedestrianPath::PedestrianPath(const PedestrianSpec& spec, const tracks::Road& road) : spec_(spec) {
  const double s = road.centerline().normalize_station(spec.station_m);
  from_ = road.point_at(s, spec.from_offset_m);
  to_ = road.point_at(s, spec.to_offset_m);
  heading_ = road.centerline().heading_at(s);
  crossing_s_ = std::abs(spec.to_offset_m - spec.from_offset_m) / spec.speed_mps;
  const tracks::LaneLayout& layout = road.layout();
  road_half_m_ = layout.half_width_m();
  const auto marks = layout.resolved_markings();
  const int j = layout.driving_lane;
  lane_lo_m_ = layout.marking_offset_m(j) + 0.5 * marks[static_cast<std::size_t>(j)].width_m;
  lane_hi_m_ = layout.marking_offset_m(j + 1) - 0.5 * marks[static_cast<std::size_t>(j) + 1].width_m;
}

PedestrianState PedestrianPath::at(double t) const {
  const auto& sch = spec_.schedule_s;
  const double span = std::abs(spec_.to_offset_m - spec_.from_offset_m);
  // u: 0 at `from`, 1 at `to`; the crossings done so far and the one under way
  double u = 0.0, walked = 0.0;
  bool walking = false, toward_to = true;
  for (std::size_t k = 0; k < sch.size() && t >= sch[k]; ++k) {
    const bool forward = k % 2 == 0;
    const double f = std::min(1.0, (t - sch[k]) / crossing_s_);
    u = forward ? f : 1.0 - f;
    walked += f * span;
    walking = f < 1.0;
    toward_to = forward;
  }
  PedestrianState st;
  const Eigen::Vector2d p = from_ + u * (to_ - from_);
  st.x_m = p.x();
  st.y_m = p.y();
  st.offset_m = spec_.from_offset_m + u * (spec_.to_offset_m - spec_.from_offset_m);
  // facing across the road: left of the road heading when walking toward a larger offset
  const bool to_left = (spec_.to_offset_m > spec_.from_offset_m) == toward_to;
  st.yaw_rad = heading_ + (to_left ? 0.5 : -0.5) * std::numbers::pi;
  st.walking = walking;
  st.walked_m = walked;
  const double half_across = 0.5 * spec_.depth_m;  // its extent along the walk (across the road)
  st.on_crosswalk = std::abs(st.offset_m) - half_across < road_half_m_;
  st.in_driving_lane = st.offset_m + half_across > lane_lo_m_ && st.offset_m - half_across < lane_hi_m_;
  return st;
}

}  // namespace auriga::sim
