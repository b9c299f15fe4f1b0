#include "auriga/sim/rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace auriga::sim {

void validate(const JudgeConfig& c) {
  if (c.stop_gap_max_m < c.stop_gap_min_m) {
    std::ostringstream m;
    m << "judge.stop_gap_max_m = " << c.stop_gap_max_m << ": must be >= judge.stop_gap_min_m = " << c.stop_gap_min_m;
    throw std::invalid_argument(m.str());
  }
}

std::vector<PropOnRoad> props_on_road(const std::vector<tracks::Prop>& props, const tracks::Road& road) {
  std::vector<PropOnRoad> out;
  for (const auto& p0 : props) {
    PropOnRoad p;
    p.prop = tracks::resolve_prop_sizes(p0);
    if (p0.station_m >= 0.0) {
      p.station_m = road.centerline().normalize_station(p0.station_m);
      p.offset_m = p0.offset_m;
    } else {
      const tracks::Frenet f = road.project(Eigen::Vector2d(p0.x_m, p0.y_m));
      p.station_m = f.station_m;
      p.offset_m = f.road_lateral_m;
    }
    out.push_back(p);
  }
  return out;
}

namespace {

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

bool has_contact(const std::string& events, int id) {
  const std::string key = "contact:" + std::to_string(id);
  std::size_t pos = 0;
  while ((pos = events.find(key, pos)) != std::string::npos) {
    const std::size_t end = pos + key.size();
    if (end == events.size() || events[end] == ';') return true;
    pos = end;
  }
  return false;
}

// distance from station a forward to station b (wrapping on a loop; open road: b - a, may be < 0)
double forward(double a, double b, double lap) {
  double d = b - a;
  if (lap > 0.0) {
    d = std::fmod(d, lap);
    if (d < 0.0) d += lap;
  }
  return d;
}

struct Run {
  const std::vector<TickRecord>& rows;
  std::vector<double> front;  // front station per row (unwrapped like station_m)
  double dt = 0.01;
  double lap = 0.0;

  // the stations X = s + k lap the front reaches from behind during the run
  std::vector<double> passes(double s, double before_m) const {
    std::vector<double> out;
    if (front.empty()) return out;
    const double f0 = front.front(), f1 = *std::max_element(front.begin(), front.end());
    if (lap <= 0.0) {
      if (f0 < s - before_m && f1 >= s - before_m) out.push_back(s);
      return out;
    }
    for (double k = std::floor((f0 - s) / lap) - 1; s + k * lap <= f1 + before_m + lap; k += 1.0) {
      const double x = s + k * lap;
      if (f0 < x - before_m && f1 >= x - before_m) out.push_back(x);
    }
    return out;
  }
  // first row whose front is at or beyond x (rows.size() if none)
  std::size_t first_at(double x) const {
    for (std::size_t i = 0; i < front.size(); ++i)
      if (front[i] >= x) return i;
    return front.size();
  }
};

}  // namespace

JudgeMarks judge_marks(const tracks::Road& road, const std::vector<JudgeMarks::Pedestrian>& pedestrians,
                       std::vector<ActorRecord> actors) {
  JudgeMarks m;
  const tracks::RoadFeatures& f = road.features();
  for (std::size_t i = 0; i < f.stop_lines.size(); ++i)
    m.stop_lines.push_back({.index = static_cast<int>(i), .station_m = road.centerline().normalize_station(f.stop_lines[i].station_m)});
  for (std::size_t i = 0; i < f.crosswalks.size(); ++i)
    m.crosswalks.push_back({.index = static_cast<int>(i),
                            .station_m = road.centerline().normalize_station(f.crosswalks[i].station_m),
                            .length_m = f.crosswalks[i].length_m});
  for (std::size_t i = 0; i < f.highway.size(); ++i)
    m.highway.push_back({.index = static_cast<int>(i),
                         .station_m = road.centerline().normalize_station(f.highway[i].station_m),
                         .length_m = f.highway[i].length_m});
  m.pedestrians = pedestrians;
  for (auto& p : m.pedestrians) p.station_m = road.centerline().normalize_station(p.station_m);
  m.actors = std::move(actors);
  return m;
}

RuleResults judge_rules(const std::vector<TickRecord>& rows, const std::vector<PropOnRoad>& props,
                        const JudgeGeometry& g, const JudgeConfig& c, const JudgeMarks& marks) {
  RuleResults res;
  if (rows.size() < 2) return res;
  Run run{rows, {}, rows[1].t_s - rows[0].t_s, g.road_length_m};
  for (const auto& r : rows) run.front.push_back(r.station_m + g.front_from_truth_point_m);

  // a relevant pedestrian on the road at each row: one walking on crosswalk k's stripes
  const auto on_crosswalk = [&](double begin, double end) {
    std::vector<char> on(rows.size(), 0);
    std::vector<int> ids;
    for (const auto& pd : marks.pedestrians)
      if (forward(begin - 0.05, pd.station_m, g.road_length_m) <= end - begin + 0.1) ids.push_back(pd.id);
    if (ids.empty()) return on;
    std::size_t i = 0;
    for (const ActorRecord& a : marks.actors) {
      if (!a.on_crosswalk || std::find(ids.begin(), ids.end(), a.id) == ids.end()) continue;
      while (i < rows.size() && rows[i].t_s < a.t_s - 1e-9) ++i;
      if (i < rows.size() && std::abs(rows[i].t_s - a.t_s) < 1e-9) on[i] = 1;
    }
    return on;
  };
  const auto judge_stop = [&](double line, const std::string& name) {
    for (double x : run.passes(line, c.stop_gap_max_m)) {
      const std::size_t cross = run.first_at(x);
      double best = 0.0, cur = 0.0;
      bool standing_at_end = false;
      for (std::size_t i = 0; i < cross; ++i) {
        const double gap = x - run.front[i];
        const bool stand = std::abs(rows[i].speed_mps) < c.stand_speed_mps && gap >= c.stop_gap_min_m && gap <= c.stop_gap_max_m;
        cur = stand ? cur + run.dt : 0.0;
        best = std::max(best, cur);
        standing_at_end = stand && i + 1 == rows.size();
      }
      // a run ending while the car still stands there has not finished the rule
      if (cross == rows.size() && standing_at_end && best < c.stop_min_s) continue;
      ++res.stop.judged;
      if (best >= c.stop_min_s - 0.5 * run.dt) {
        ++res.stop.obeyed;
      } else {
        res.stop.broken.push_back(name + fmt(": stood %.2f s within the gap window (needs %.2f s)", best, c.stop_min_s) +
                                  (cross < rows.size() ? fmt(", crossed the line at t %.2f s", rows[cross].t_s) : ""));
      }
    }
  };
  const auto judge_crosswalk = [&](double begin, double length, const std::string& name) {
    const std::vector<char> walker = on_crosswalk(begin, begin + length);
    std::vector<int> ped_ids;
    for (const auto& pd : marks.pedestrians)
      if (forward(begin - 0.05, pd.station_m, g.road_length_m) <= length + 0.1) ped_ids.push_back(pd.id);
    for (double x : run.passes(begin, 0.0)) {
      const double end = x + length;
      double vmax = 0.0, t_at = 0.0;
      bool touched = false;
      double entered_on_walker = -1.0;
      int n = 0;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        for (int id : ped_ids)
          if (has_contact(rows[i].events, id)) touched = true;
        if (run.front[i] < x || run.front[i] - g.length_m > end) continue;
        ++n;
        if (rows[i].speed_mps > vmax) {
          vmax = rows[i].speed_mps;
          t_at = rows[i].t_s;
        }
        if (rows[i].events.find("contact:") != std::string::npos) touched = true;
        // the front's first tick on the stripes
        if (walker[i] && entered_on_walker < 0.0 && (i == 0 || run.front[i - 1] < x)) entered_on_walker = rows[i].t_s;
      }
      if (n == 0) continue;
      ++res.crosswalk.judged;
      if (vmax <= c.crosswalk_max_speed_mps && !touched && entered_on_walker < 0.0)
        ++res.crosswalk.obeyed;
      else
        res.crosswalk.broken.push_back(
            name + (touched                   ? std::string(": a contact on it")
                    : entered_on_walker >= 0.0 ? fmt(": entered at t %.2f s while a pedestrian was on it", entered_on_walker)
                                               : fmt(": %.2f m/s at t %.2f s (limit %.2f m/s)", vmax, t_at,
                                                     c.crosswalk_max_speed_mps)));
    }
  };
  // the mean speed with the front from x to x_end (judged when the car spent >= 1 s there)
  const auto judge_highway = [&](double x, double x_end, const std::string& name) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (run.front[i] < x || run.front[i] > x_end) continue;
      sum += rows[i].speed_mps;
      ++n;
    }
    if (n * run.dt < 1.0) return;  // less than a second on it: not judged
    ++res.highway.judged;
    const double mean = sum / n;
    if (mean >= c.highway_min_speed_mps)
      ++res.highway.obeyed;
    else
      res.highway.broken.push_back(name + fmt(": mean speed %.2f m/s (needs %.2f m/s)", mean, c.highway_min_speed_mps));
  };
  enum class Painted { StopLine, Crosswalk, Highway };
  // a sign prop announces a painted feature of its kind when one starts within reach after it
  const auto painted_after = [&](double sign_station, Painted kind) {
    const auto near = [&](double s) { return forward(sign_station, s, g.road_length_m) <= c.sign_feature_reach_m; };
    switch (kind) {
      case Painted::StopLine:
        for (const auto& l : marks.stop_lines)
          if (near(l.station_m)) return true;
        break;
      case Painted::Crosswalk:
        for (const auto& w : marks.crosswalks)
          if (near(w.station_m)) return true;
        break;
      case Painted::Highway:
        for (const auto& h : marks.highway)
          if (near(h.station_m)) return true;
        break;
    }
    return false;
  };

  for (const auto& l : marks.stop_lines) judge_stop(l.station_m, "stop line " + std::to_string(l.index));
  for (const auto& w : marks.crosswalks) judge_crosswalk(w.station_m, w.length_m, "crosswalk " + std::to_string(w.index));
  // the painted highway sections: their true extent, whatever signs stand before them
  for (const auto& h : marks.highway) {
    const double settle = std::min(c.highway_settle_m, 0.5 * h.length_m);
    for (double x : run.passes(h.station_m + settle, 0.0))
      judge_highway(x, x - settle + h.length_m, "highway section " + std::to_string(h.index));
  }

  for (const auto& p : props) {
    const tracks::Prop& pr = p.prop;
    // stop signs without a painted line: the line at the sign
    if (pr.kind == tracks::PropKind::Sign && pr.sign == tracks::SignType::Stop && !painted_after(p.station_m, Painted::StopLine))
      judge_stop(p.station_m + c.stop_line_from_sign_m, "stop sign " + std::to_string(pr.id));
    // traffic lights: never cross on red
    if (pr.kind == tracks::PropKind::TrafficLight) {
      for (double x : run.passes(p.station_m, 0.0)) {
        const std::size_t cross = run.first_at(x);
        if (cross == rows.size()) continue;
        ++res.red_light.judged;
        const tracks::LightState st = tracks::light_state_at(pr, rows[cross].t_s);
        if (st != tracks::LightState::Red)
          ++res.red_light.obeyed;
        else
          res.red_light.broken.push_back("traffic light " + std::to_string(pr.id) +
                                         fmt(": crossed on red at t %.2f s", rows[cross].t_s));
      }
    }
    // crosswalk signs without painted stripes: the crosswalk placed from the sign
    if (pr.kind == tracks::PropKind::Sign && pr.sign == tracks::SignType::Crosswalk && !painted_after(p.station_m, Painted::Crosswalk))
      judge_crosswalk(p.station_m + c.crosswalk_from_sign_m, c.crosswalk_length_m, "crosswalk of sign " + std::to_string(pr.id));
    // highway entrance signs without a painted section: from the sign to the next exit sign
    if (pr.kind == tracks::PropKind::Sign && pr.sign == tracks::SignType::HighwayEntrance &&
        !painted_after(p.station_m, Painted::Highway)) {
      double exit = std::numeric_limits<double>::infinity();
      for (const auto& q : props) {
        if (q.prop.kind != tracks::PropKind::Sign || q.prop.sign != tracks::SignType::HighwayExit) continue;
        double d = q.station_m - p.station_m;
        if (g.road_length_m > 0.0 && d <= 0.0) d += g.road_length_m;
        if (d > 0.0) exit = std::min(exit, d);
      }
      if (!std::isfinite(exit)) continue;
      for (double x : run.passes(p.station_m + c.highway_settle_m, 0.0))
        judge_highway(x, x - c.highway_settle_m + exit, "highway after sign " + std::to_string(pr.id));
    }
    // a box in the driving lane: stand before it, never touch it
    if (pr.kind == tracks::PropKind::Box && std::abs(p.offset_m - g.lane_center_m) < g.lane_half_width_m) {
      const double near = p.station_m - 0.5 * pr.length_m;
      for (double x : run.passes(near, 1.0)) {
        ++res.obstacle.judged;
        bool touched = false, stood = false;
        for (std::size_t i = 0; i < rows.size(); ++i) {
          if (has_contact(rows[i].events, pr.id)) touched = true;
          const double gap = x - run.front[i];
          if (std::abs(rows[i].speed_mps) < c.stand_speed_mps && gap > 0.0 && gap <= c.obstacle_max_gap_m) stood = true;
        }
        if (stood && !touched)
          ++res.obstacle.obeyed;
        else
          res.obstacle.broken.push_back("obstacle " + std::to_string(pr.id) +
                                        (touched ? std::string(": touched") : std::string(": never stood before it")));
      }
    }
  }
  for (const RuleTally* t : {&res.stop, &res.red_light, &res.crosswalk, &res.highway, &res.obstacle}) {
    if (t->judged > 0) res.any_judged = true;
    if (!t->ok()) ++res.rules_broken;
  }
  return res;
}

}  // namespace auriga::sim
