#include "auriga/sim/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace auriga::sim {

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> cols = {
      "t_s", "x_m", "y_m", "yaw_rad", "speed_mps", "steer_rad", "station_m", "lateral_m",
      "heading_error_rad", "curvature_1pm", "in_lane", "est_distance_m", "est_heading_rad",
      "est_vision_angle_rad", "lane_valid", "cmd_steer_rad", "cmd_speed_mps", "state", "behaviour", "parking_phase", "sign_truth", "signs_seen", "events"};
  return cols;
}

std::string timeseries_csv(const std::vector<TickRecord>& rows) {
  std::string out;
  for (std::size_t i = 0; i < timeseries_columns().size(); ++i) {
    out += (i ? "," : "") + timeseries_columns()[i];
  }
  out += '\n';
  out.reserve(out.size() + rows.size() * 200);
  char buf[512];
  for (const auto& r : rows) {
    // fixed precision: micrometres and microradians, identical text for identical runs
    const int n = std::snprintf(
        buf, sizeof buf, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d,%.6f,%.6f,%.6f,%d,%.6f,%.6f,", r.t_s,
        r.x_m, r.y_m, r.yaw_rad, r.speed_mps, r.steer_rad, r.station_m, r.lateral_m, r.heading_error_rad,
        r.curvature_1pm, r.in_lane ? 1 : 0, r.est_distance_m, r.est_heading_rad, r.est_vision_angle_rad,
        r.lane_valid ? 1 : 0, r.cmd_steer_rad, r.cmd_speed_mps);
    out.append(buf, static_cast<std::size_t>(n));
    out += r.state;
    out += ',';
    out += r.behaviour;
    out += ',';
    out += r.parking_phase;
    out += ',';
    out += r.sign_truth;
    out += ',';
    out += r.signs_seen;
    out += ',';
    out += r.events;
    out += '\n';
  }
  return out;
}

std::string actors_csv(const std::vector<ActorRecord>& rows) {
  std::string out = "t_s,id,x_m,y_m,yaw_rad,offset_m,walking,on_crosswalk,in_driving_lane\n";
  char buf[256];
  for (const auto& r : rows) {
    const int n = std::snprintf(buf, sizeof buf, "%.4f,%d,%.6f,%.6f,%.6f,%.6f,%d,%d,%d\n", r.t_s, r.id, r.x_m, r.y_m,
                                r.yaw_rad, r.offset_m, r.walking ? 1 : 0, r.on_crosswalk ? 1 : 0,
                                r.in_driving_lane ? 1 : 0);
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

namespace {
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + '"';
}
}  // namespace

std::string events_csv(const std::vector<EventRecord>& events) {
  std::string out = "t_s,stamp_s,source,what,cause\n";
  char buf[64];
  for (const auto& e : events) {
    std::snprintf(buf, sizeof buf, "%.4f,%.4f,", e.t_s, e.stamp_s);
    out += buf;
    out += csv_field(e.source) + ',' + csv_field(e.what) + ',' + csv_field(e.cause) + '\n';
  }
  return out;
}

Metrics compute_metrics(const std::vector<TickRecord>& rows, double dt_s, double road_length_m) {
  Metrics m;
  if (rows.empty()) return m;
  double sum_lat2 = 0.0, sum_head2 = 0.0, sum_speed = 0.0;
  double sum_est_d2 = 0.0, sum_est_h2 = 0.0, sum_drive2 = 0.0;
  int n_est = 0, n_drive = 0;
  std::vector<double> abs_lat;
  abs_lat.reserve(rows.size());
  bool was_in_lane = true;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    sum_lat2 += r.lateral_m * r.lateral_m;
    sum_head2 += r.heading_error_rad * r.heading_error_rad;
    sum_speed += r.speed_mps;
    abs_lat.push_back(std::abs(r.lateral_m));
    // parking: the behaviour layer's state, or the parking sequence's own phase when it runs
    // without that layer (scenarios/parking.yaml): anything past idle (search included)
    const bool parking = r.behaviour == "parking" || !(r.parking_phase.empty() || r.parking_phase == "idle");
    if (std::abs(r.speed_mps) > 0.05 && !parking) {
      sum_drive2 += r.lateral_m * r.lateral_m;
      ++n_drive;
    }
    m.max_lateral_m = std::max(m.max_lateral_m, std::abs(r.lateral_m));
    if (!r.in_lane) m.time_out_of_lane_s += dt_s;
    if (was_in_lane && !r.in_lane) ++m.lane_departures;
    was_in_lane = r.in_lane;
    if (r.lane_valid) {
      const double ed = r.est_distance_m - r.lateral_m;
      const double eh = r.est_heading_rad - r.heading_error_rad;
      sum_est_d2 += ed * ed;
      sum_est_h2 += eh * eh;
      ++n_est;
    }
    if (r.events.find("contact:") != std::string::npos) {
      std::size_t pos = 0;
      while ((pos = r.events.find("contact:", pos)) != std::string::npos) {
        ++m.collisions;
        pos += 8;
      }
    }
    if (r.state == "stopped") m.stopped_by_failsafe = true;
    if (i > 0) {
      const auto& p = rows[i - 1];
      m.distance_m += std::hypot(r.x_m - p.x_m, r.y_m - p.y_m);
      m.steering_total_variation_rad += std::abs(r.steer_rad - p.steer_rad);
    }
  }
  const double n = static_cast<double>(rows.size());
  m.rms_lateral_m = std::sqrt(sum_lat2 / n);
  m.rms_heading_rad = std::sqrt(sum_head2 / n);
  m.mean_speed_mps = sum_speed / n;
  if (n_drive > 0) m.rms_lateral_driving_m = std::sqrt(sum_drive2 / n_drive);
  m.duration_s = rows.back().t_s - rows.front().t_s + dt_s;
  if (n_est > 0) {
    m.rms_distance_estimate_error_m = std::sqrt(sum_est_d2 / n_est);
    m.rms_heading_estimate_error_rad = std::sqrt(sum_est_h2 / n_est);
  }
  // nearest-rank 95th percentile
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.95 * n)) - 1;
  std::nth_element(abs_lat.begin(), abs_lat.begin() + static_cast<long>(k), abs_lat.end());
  m.p95_lateral_m = abs_lat[k];
  if (road_length_m > 0.0) m.laps = (rows.back().station_m - rows.front().station_m) / road_length_m;
  return m;
}

std::string metrics_json(const Metrics& m) {
  nlohmann::ordered_json j;
  j["rms_lateral_m"] = m.rms_lateral_m;
  j["max_lateral_m"] = m.max_lateral_m;
  j["p95_lateral_m"] = m.p95_lateral_m;
  j["rms_heading_rad"] = m.rms_heading_rad;
  j["lane_departures"] = m.lane_departures;
  j["time_out_of_lane_s"] = m.time_out_of_lane_s;
  j["collisions"] = m.collisions;
  if (!m.contacts.empty()) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& c : m.contacts)
      list.push_back({{"id", c.id},
                      {"kind", c.actor ? "pedestrian" : "prop"},
                      {"t_s", c.t_s},
                      {"closing_speed_mps", c.closing_speed_mps},
                      {"peak_impulse_ns", c.peak_impulse_ns},
                      {"total_impulse_ns", c.total_impulse_ns},
                      {"duration_s", c.duration_s}});
    j["contacts"] = list;
  }
  j["distance_m"] = m.distance_m;
  j["mean_speed_mps"] = m.mean_speed_mps;
  j["steering_total_variation_rad"] = m.steering_total_variation_rad;
  j["laps"] = m.laps;
  j["duration_s"] = m.duration_s;
  j["stopped_by_failsafe"] = m.stopped_by_failsafe;
  j["rms_distance_estimate_error_m"] = m.rms_distance_estimate_error_m;
  j["rms_heading_estimate_error_rad"] = m.rms_heading_estimate_error_rad;
  j["rms_lateral_driving_m"] = m.rms_lateral_driving_m;
  if (m.rules.enabled) {
    for (const auto& r : m.rules.rules) j[r.metric] = r.judged == r.obeyed;
    j["rules_broken"] = m.rules.rules_broken;
    nlohmann::ordered_json rules = nlohmann::ordered_json::object();
    for (const auto& r : m.rules.rules)
      rules[r.name] = {{"judged", r.judged}, {"obeyed", r.obeyed}, {"broken", r.broken}};
    j["rules"] = rules;
  }
  j["real_time_factor"] = m.timing.real_time_factor;
  j["timing"] = {{"wall_s", m.timing.wall_s},           {"physics_s", m.timing.physics_s},
                 {"render_s", m.timing.render_s},       {"perception_s", m.timing.perception_s},
                 {"control_s", m.timing.control_s},     {"recording_s", m.timing.recording_s},
                 {"signs_s", m.timing.signs_s},         {"sign_frames", m.timing.sign_frames},
                 {"signs_ms_per_frame", m.timing.sign_frames ? 1e3 * m.timing.signs_s / m.timing.sign_frames : 0.0}};
  if (m.signs.enabled) {
    j["signs"] = {{"events", m.signs.events},
                  {"detected", m.signs.detected},
                  {"recall", m.signs.recall},
                  {"false_events", m.signs.false_events},
                  {"precision", m.signs.precision},
                  {"observations", m.signs.observations},
                  {"first_detection_error_median_rel", m.signs.first_error_median_rel},
                  {"first_detection_error_p95_rel", m.signs.first_error_p95_rel}};
    // null where there is no distance (JSON has no NaN)
    auto num_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    nlohmann::json fl = nlohmann::json::array();
    for (const auto& f : m.signs.false_list)
      fl.push_back({{"t_s", f.t_s}, {"sign", f.sign}, {"distance_m", num_or_null(f.distance_m)},
                    {"nearest_true_m", num_or_null(f.nearest_true_m)}});
    j["signs"]["false_list"] = fl;
  }
  if (m.parking.enabled) {
    const auto& p = m.parking;
    j["parking"] = {{"requested", p.requested},
                    {"declined", p.declined},
                    {"parked", p.parked},
                    {"reached_parked", p.reached_parked},
                    {"lateral_offset_m", p.lateral_offset_m},
                    {"heading_deg", p.heading_deg},
                    {"clear_of_neighbours", p.clear_of_neighbours},
                    {"rear_clearance_m", p.rear_clearance_m},
                    {"front_clearance_m", p.front_clearance_m},
                    {"gap_m", p.gap_m},
                    {"parking_time_s", p.parking_time_s},
                    {"direction_changes", p.direction_changes},
                    {"min_clearance_m", p.min_clearance_m},
                    {"exit_ok", p.exit_ok},
                    {"collisions", p.collisions}};
  }
  return j.dump(2) + "\n";
}

}  // namespace auriga::sim
