#include "auriga/sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "auriga/render/camera.hpp"
#include "auriga/render/lighting.hpp"
#include "auriga/tracks/io.hpp"
#include "auriga/tracks/yaml_key_path.hpp"

namespace auriga::sim {

namespace fs = std::filesystem;

Scenario default_scenario() {
  Scenario s;
  s.name = "default";
  s.duration_s = 20.0;
  // 600 Hz physics: the 30 Hz camera, 100 Hz control and IMU, 50 Hz range sensors all divide it
  s.sim.physics_rate_hz = 600;
  s.sim.sensors.camera.rate_hz = 30;
  s.sim.sensors.camera.latency_s = 0.05;
  // the camera sits 0.2 m ahead of the rear axle; the midline error is measured below it
  s.camera.mount_x_m = 0.20;
  s.sim.ground_truth.camera_x_m = s.camera.mount_x_m;
  s.stack.cruise_speed_mps = 0.5;
  // the stack reads its errors at the camera's ground point, where the truth is measured, and
  // its bird's-eye view starts 0.3 m ahead of the camera (the nearest ground it sees)
  s.stack.measure_at_x_m = s.camera.mount_x_m;
  s.stack.lanes.preprocess.birds_eye.x_min_m = s.camera.mount_x_m + 0.30;
  s.stack.lanes.preprocess.birds_eye.x_max_m = s.camera.mount_x_m + 1.50;
  s.stack.fusion.lever_arm_m = s.camera.mount_x_m;
  // the vision blend as a time constant (0.28 s: the fixed gain 0.3 at 10 Hz): on paper_fig8
  // 0.76 -> 0.64 cm RMS at 30 Hz, and a 4 Hz camera 1.53 -> 0.6 cm
  s.stack.fusion.gain_time_constant_s = 0.28;
  // a vision distance error 10 cm off the propagated estimate (the car moves ~1 cm per frame)
  // is a lane mix-up: left out for up to 0.3 s
  s.stack.fusion.innovation_gate_m = 0.10;
  // a vision angle 0.3 rad off the propagated one (the IMU carries the heading between frames
  // to a few hundredths of a radian) is a fit bent the wrong way: left out for up to 0.3 s
  s.stack.fusion.angle_gate_rad = 0.3;
  // a jump of about a lane width (one marking taken for the other) is held out for up to 0.45 s
  s.stack.fusion.mixup_max_s = 0.45;
  // each marking keeps its identity across frames, predicted from odometry
  s.stack.lanes.identity.enabled = true;
  // reading the errors 0.3 m below the nearest lane pixels needs a fit that follows the near
  // road: on the 1.2 m curves of paper_fig8 this halves the heading error of the plain fit
  s.stack.lanes.fit.near_weight_m = 0.15;
  s.stack.lanes.fit.dashed_marking = stack::DashedSide::Left;  // BFMC: the right lane's centre line
  // classify from 0.15 m of a marking (1.7 dash periods): in tight right turns only two or three
  // dashes of the centre line are in view; generated 0.5 m loops no longer leave the road
  s.stack.lanes.fit.dashed_min_span_m = 0.15;
  // a solid line on the left is the road's outer edge (right turns): read a lane further right
  s.stack.lanes.fit.edge_on_dashed_side = true;
  // matte paint inside the mat's glare is darker than the glare: eval grid under low_sun_glare
  // 39 -> 52 % hit rate, false lanes 23 -> 20 %
  s.stack.lanes.preprocess.binarize.glare_contrast_min = 10.0;
  // fit along the lanes when they run more than 0.15 rad off the car's axis: on paper_fig8 the
  // full controller's RMS halves (1.48 -> 0.76 cm), and sharp_turns can read at the camera
  s.stack.lanes.fit.rotate_above_rad = 0.15;
  // a zebra's stripes are cleared before the trackers look, with or without the behaviour layer
  s.stack.lanes.structures.mask_zebra = true;
  // a dash gap longer than the ribbon's reach is bridged along the heading (the highway's 9 cm
  // gaps, dashes the glare wiped out): quick eval grid with features 60.9 -> 62.5 % hit rate,
  // false lanes unchanged (9.7 %)
  s.stack.lanes.ribbon.gap_bridge_m = 0.10;
  // the first ribbon looks along the markings' direction found with the base points: with the
  // wobble rule below, full eval grid (docs/results.md) hit rate 77.6 -> 78.9 %, false lanes
  // 3.2 -> 3.0 %; the course's curve exit under low sun no longer wobbles off the marking at
  // the bottom of the view
  s.stack.lanes.ribbon.start_along_slope = true;
  // the pear reaches 0.15 m ahead (the paper's 0.12 m spans a BFMC dash gap): it carries the
  // track across dashes the glare wiped out and the highway's 9 cm gaps; full eval grid 78.9 ->
  // 80.6 % hit rate, false lanes 3.0 -> 3.1 %. (0.18 m gave 82.0 % but lost the BFMC course under
  // low sun on seeds 3 and 19)
  s.stack.lanes.ribbon.ribbon_ahead_m = 0.15;
  // a wobble of one or two ribbon steps past fit.max_heading_rad within 0.2 m of the track's
  // start leaves out only its own pixels; further up such a run still ends the fit
  s.stack.lanes.fit.heading_skip_steps = 2;
  // gains for a measuring point d = 0.2 m ahead of the rear axle at v = 0.5 m/s (the
  // derivation of control.hpp with the lever arm): for de_d/dt = v theta + d (v/L) delta the
  // closed loop is s^3 + a(d Kd + Ka) s^2 + a(v Kd + d Ki) s + a v Ki with a = v / L; poles
  // (s + w)^2 (s + w/4), w = 1/0.7 s give Ki = 0.758, Kd = 2.880, Ka = 1.095
  s.stack.controller.k_distance = 2.880;
  s.stack.controller.k_integral = 0.758;
  s.stack.controller.k_angle = 1.095;
  return s;
}

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": cannot read the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// whether the document sets the key at `path` (after --set overrides were applied to it)
bool has_key(const YAML::Node& root, std::initializer_list<const char*> path) {
  YAML::Node n = YAML::Clone(root);
  for (const char* k : path) {
    if (!n.IsMap() || !n[k]) return false;
    n = n[k];
  }
  return true;
}

// file:line:column of the node at `path` (keys and list indices), or of the deepest node of it
// that the document has; just the file when none has a mark (a --set override)
std::string where_in(const YAML::Node& root, const std::vector<std::string>& path, const std::string& source) {
  // const lookups: they never add the keys they miss to the document
  const YAML::Node doc = root;
  std::vector<YAML::Node> chain = {doc};
  YAML::Mark mark = doc.Mark();
  for (const std::string& k : path) {
    const YAML::Node& n = chain.back();
    YAML::Node next;
    if (n.IsSequence()) {
      const std::size_t i = std::stoul(k);
      if (i >= n.size()) break;
      next = n[i];
    } else if (n.IsMap() && n[k]) {
      next = n[k];
    } else {
      break;
    }
    chain.push_back(next);
    if (next.Mark().line >= 0) mark = next.Mark();
  }
  if (mark.line < 0) return source;
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

bool divides(double rate_hz, int physics_hz) {
  const double ticks = physics_hz / rate_hz;
  return rate_hz > 0 && std::abs(ticks - std::round(ticks)) < 1e-9 && std::round(ticks) >= 1;
}

// "parking[2].bay_depth_m" of the road's merged features -> the scenario's own key (its lists
// follow the road's own entries), positioned at the scenario's node
std::string feature_error_message(const tracks::FeatureError& e, const YAML::Node& root, const std::string& source,
                                  const tracks::Road& road, const Scenario& s) {
  std::string key = e.key(), what = e.what();
  const auto bracket = key.find('[');
  if (bracket != std::string::npos) {
    const std::string list = key.substr(0, bracket);
    const std::size_t close = key.find(']', bracket);
    const std::size_t i = std::stoul(key.substr(bracket + 1, close - bracket - 1));
    const tracks::RoadFeatures& all = road.features();
    const std::size_t total = list == "parking" ? all.parking.size()
                              : list == "stop_lines" ? all.stop_lines.size()
                              : list == "crosswalks" ? all.crosswalks.size()
                                                     : all.highway.size();
    const std::size_t mine = list == "parking" ? s.track.features.parking.size()
                             : list == "stop_lines" ? s.track.features.stop_lines.size()
                             : list == "crosswalks" ? s.track.features.crosswalks.size()
                                                    : s.track.features.highway.size();
    const std::size_t own = total - mine;
    if (i >= own && own > 0) {
      // rename every mention of the merged index in the message
      const std::string from = list + "[" + std::to_string(i) + "]", to = list + "[" + std::to_string(i - own) + "]";
      for (std::size_t p = what.find(from); p != std::string::npos; p = what.find(from, p + to.size()))
        what.replace(p, from.size(), to);
      key.replace(0, close + 1, to);
    } else if (i < own) {
      what = "(the road's own features) " + what;
    }
  }
  std::string where = source;
  if (root.IsMap() && root["track"] && root["track"]["features"]) {
    const YAML::Node n = tracks::yaml_node_at(root["track"]["features"], key);
    if (n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1) + ":" + std::to_string(n.Mark().column + 1);
  }
  return where + ": track.features." + key + ": " + what;
}

}  // namespace

std::string parking_sensor_message(const Scenario& s) {
  const auto& p = s.stack.parking;
  if (!p.enabled) return {};
  const int n = static_cast<int>(s.sim.sensors.range.size());
  const int side = p.side == stack::ParkingSide::Right ? p.right_sensor : p.left_sensor;
  const std::pair<const char*, int> need[] = {
      {p.side == stack::ParkingSide::Right ? "right_sensor" : "left_sensor", side},
      {"front_sensor", p.front_sensor},
      {"rear_sensor", p.rear_sensor}};
  for (const auto& [key, idx] : need) {
    if (idx < n) continue;
    std::ostringstream m;
    m << "stack.parking." << key << " = " << idx << ": sim.sensors.range has " << n
      << " sensor(s); parking needs this one (the side sensor maps the roadside, front and rear guard the moves)";
    return m.str();
  }
  return {};
}

void validate(const Scenario& s) {
  auto section = [&](const std::string& name, auto&& check) {
    try {
      check();
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      // messages that already carry the full key path need no section label
      const std::string msg = e.what();
      const bool has_path = msg.rfind(name + ".", 0) == 0;
      throw ScenarioError(s.name + ": " + (has_path ? msg : name + ": " + msg));
    }
  };
  section("sim", [&] { validate(s.sim, "sim"); });
  section("camera", [&] { render::validate(s.camera); });
  section("lighting", [&] {
    if (s.lighting.custom) render::validate(s.lighting.settings);
    else (void)render::lighting_preset(s.lighting.preset);
  });
  section("scene", [&] { render::validate(s.scene); });
  section("stack", [&] { stack::validate(s.stack); });
  section("judge", [&] { validate(s.judge); });
  section("track", [&] {
    if (s.track.source == TrackSource::Generated) tracks::validate(s.track.generator);
    if (s.track.source == TrackSource::Preset) {
      bool known = false;
      for (const auto& n : tracks::preset_names()) known |= n == s.track.preset;
      if (!known) {
        std::string names;
        for (const auto& n : tracks::preset_names()) names += (names.empty() ? "" : ", ") + n;
        throw ScenarioError(s.name + ": track.preset = \"" + s.track.preset + "\": must be one of {" + names + "}");
      }
    }
    if (s.track.source == TrackSource::File && s.track.file.empty())
      throw ScenarioError(s.name + ": track.file: required with track.source = file");
  });
  const int hz = s.sim.physics_rate_hz;
  if (!divides(s.stack.controller.rate_hz, hz)) {
    std::ostringstream m;
    m << s.name << ": stack.controller.rate_hz = " << s.stack.controller.rate_hz
      << ": must divide the physics rate " << hz << " Hz (sim.physics_rate_hz)";
    throw ScenarioError(m.str());
  }
  if (s.camera.mount_x_m != s.sim.ground_truth.camera_x_m || s.camera.mount_y_m != s.sim.ground_truth.camera_y_m) {
    // the paper's midline error is at the camera: keep the two in step
    std::ostringstream m;
    m << s.name << ": sim.ground_truth.camera_x_m/_y_m = (" << s.sim.ground_truth.camera_x_m << ", "
      << s.sim.ground_truth.camera_y_m << "): must equal camera.mount_x_m/_y_m = (" << s.camera.mount_x_m << ", "
      << s.camera.mount_y_m << ")";
    throw ScenarioError(m.str());
  }
  if (const std::string m = parking_sensor_message(s); !m.empty()) throw ScenarioError(s.name + ": " + m);
  std::vector<int> ids;
  for (std::size_t i = 0; i < s.props.size(); ++i) {
    for (int id : ids)
      if (id == s.props[i].id)
        throw ScenarioError(s.name + ": props[" + std::to_string(i) + "].id = " + std::to_string(id) +
                            ": must be unique");
    ids.push_back(s.props[i].id);
  }
}

double vehicle_min_turn_radius_m(const Scenario& s) {
  return s.sim.vehicle.wheelbase_m / std::tan(s.sim.vehicle.servo.max_angle_rad);
}

std::string infeasible_turn_message(const Scenario& s, const tracks::Road& road) {
  const tracks::LaneLayout& layout = road.layout();
  const tracks::TightestBend bend = tracks::tightest_bend(road, layout.lane_center_offset_m(layout.driving_lane));
  const double limit = vehicle_min_turn_radius_m(s);
  if (!(bend.radius_m < limit)) return {};
  std::ostringstream m;
  m << std::setprecision(3) << "track: the driving lane's " << (bend.left ? "left" : "right") << " turn at station "
    << bend.station_m << " m has radius " << bend.radius_m
    << " m, tighter than the vehicle's smallest turning radius " << limit
    << " m (sim.vehicle.wheelbase_m / tan(sim.vehicle.servo.max_angle_rad)); widen the turn (for a generated road "
       "track.generator.min_lane_radius_m, track.turn_radius_margin) or set track.allow_infeasible_turns: true";
  return m.str();
}

StackLaneGeometry stack_lane_geometry(const tracks::LaneLayout& layout) {
  StackLaneGeometry g;
  const int j = layout.driving_lane;
  const std::vector<tracks::Marking> m = layout.resolved_markings();
  const tracks::Marking& right = m[static_cast<std::size_t>(j)];
  const tracks::Marking& left = m[static_cast<std::size_t>(j) + 1];
  g.lane_width_m = layout.marking_offset_m(j + 1) - layout.marking_offset_m(j);
  g.marking_width_m = 0.5 * (left.width_m + right.width_m);
  const bool ld = left.style == tracks::MarkingStyle::Dashed, rd = right.style == tracks::MarkingStyle::Dashed;
  g.dashed_marking = ld && !rd ? stack::DashedSide::Left : (rd && !ld ? stack::DashedSide::Right : stack::DashedSide::None);
  g.road_markings.clear();
  for (const tracks::Marking& k : m)
    g.road_markings += k.style == tracks::MarkingStyle::Dashed ? 'd' : (k.style == tracks::MarkingStyle::None ? 'n' : 's');
  g.driving_lane = j;
  return g;
}

StackLaneGeometry stack_lane_geometry(const tracks::Road& road, double station_m) {
  const double s = road.centerline().normalize_station(station_m);
  StackLaneGeometry g = stack_lane_geometry(road.layout_at(s));
  for (const tracks::ParkingZone& z : road.features().parking) {
    if (s < z.station_m || s >= z.station_m + z.length_m()) continue;
    const std::size_t i = z.side == tracks::RoadSide::Right ? 0 : g.road_markings.size() - 1;
    if (g.road_markings[i] == 's') g.road_markings[i] = 'd';
  }
  const std::size_t j = static_cast<std::size_t>(g.driving_lane);
  const bool rd = g.road_markings[j] == 'd', ld = g.road_markings[j + 1] == 'd';
  g.dashed_marking = ld && !rd ? stack::DashedSide::Left : (rd && !ld ? stack::DashedSide::Right : stack::DashedSide::None);
  return g;
}

Scenario load_scenario_text(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides, const fs::path& base_dir) {
  YAML::Node root = parse_yaml(text, source);
  OverrideSources sources;
  for (const auto& o : overrides) apply_override(root, o, sources);
  Scenario s = default_scenario();
  YamlReader::read(root, source, s, &sources);
  // the truth point follows the camera unless the file sets it itself
  if (!root["sim"] || !root["sim"]["ground_truth"]) {
    s.sim.ground_truth.camera_x_m = s.camera.mount_x_m;
    s.sim.ground_truth.camera_y_m = s.camera.mount_y_m;
  }
  if (s.track.source == TrackSource::File && !s.track.file.empty()) {
    fs::path f = s.track.file;
    if (f.is_relative()) f = base_dir / f;
    s.track.file = fs::absolute(f).lexically_normal().string();
  }
  // the stack's model, names and calibration files, like the road file: relative to the scenario,
  // kept absolute, so that the scenario.yaml a run writes beside its outputs (and a sweep's
  // runs/<id>/scenario.yaml, best.yaml) runs again from there
  for (std::string* f : {&s.stack.signs.model, &s.stack.signs.distance.file, &s.stack.signs.yolo.names})
    if (!f->empty() && fs::path(*f).is_relative()) *f = fs::absolute(base_dir / *f).lexically_normal().string();
  // a generated road keeps the lanes driven where the vehicle can turn, with a margin
  if (s.track.source == TrackSource::Generated && !has_key(root, {"track", "generator", "min_lane_radius_m"}))
    s.track.generator.min_lane_radius_m = s.track.turn_radius_margin * vehicle_min_turn_radius_m(s);
  if (const std::string m = parking_sensor_message(s); !m.empty()) {
    // at the range list when the file has one, else at stack.parking
    std::string where = source;
    YAML::Node at;
    if (root.IsMap() && root["sim"] && root["sim"]["sensors"] && root["sim"]["sensors"]["range"])
      at = root["sim"]["sensors"]["range"];
    else if (root.IsMap() && root["stack"] && root["stack"]["parking"])
      at = root["stack"]["parking"];
    if (at) {
      const YAML::Mark mark = at.Mark();
      if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
    throw ScenarioError(where + ": " + m);
  }
  try {
    validate(s);
  } catch (const ScenarioError& e) {
    // name the file, not just the run
    std::string msg = e.what();
    if (msg.rfind(s.name + ": ", 0) == 0) msg = msg.substr(s.name.size() + 2);
    throw ScenarioError(source + ": " + msg);
  }
  // the road itself: a driving lane the car cannot steer is bad input
  tracks::Road road;
  try {
    road = build_road(s, base_dir);
  } catch (const tracks::GenerationError& e) {
    throw ScenarioError(source + ": track.generator: " + e.what());
  } catch (const ScenarioError& e) {
    throw ScenarioError(source + ": track.file: " + e.what());
  }
  // the scenario's features against the road (after the road's own, which its file checked)
  if (!s.track.features.empty()) {
    try {
      tracks::validate_features(road.features(), road);
    } catch (const tracks::FeatureError& e) {
      throw ScenarioError(feature_error_message(e, root, source, road, s));
    }
  }
  {
    std::vector<int> ids;
    for (const auto& p : tracks::feature_props(road)) ids.push_back(p.id);
    for (std::size_t i = 0; i < s.props.size(); ++i)
      if (std::find(ids.begin(), ids.end(), s.props[i].id) != ids.end()) {
        std::string where = source;
        const YAML::Node n = tracks::yaml_node_at(root, "props[" + std::to_string(i) + "].id");
        if (n.Mark().line >= 0) where += ":" + std::to_string(n.Mark().line + 1) + ":" + std::to_string(n.Mark().column + 1);
        throw ScenarioError(where + ": props[" + std::to_string(i) + "].id = " + std::to_string(s.props[i].id) +
                            ": taken by a road feature's prop (ids from " +
                            std::to_string(tracks::kFeaturePropIdBase) + " on)");
      }
  }
  if (const std::string m = infeasible_turn_message(s, road); !m.empty()) {
    // at the track map's position when the file has one
    std::string where = source;
    if (root.IsMap() && root["track"]) {
      const YAML::Mark mark = root["track"].Mark();
      if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
    if (!s.track.allow_infeasible_turns) throw ScenarioError(where + ": " + m);
    std::cerr << "warning: " << where << ": " << m << " (allowed: track.allow_infeasible_turns)\n";
  }
  // actors against the road: on the track, schedules that can be walked, unique ids
  try {
    validate(s.actors, road, s.props);
  } catch (const ActorError& e) {
    throw ScenarioError(where_in(root, e.path, source) + ": " + e.what());
  }
  // the stack's lane geometry is the road's, except what the scenario sets
  if (s.stack_lanes_from_road) {
    const StackLaneGeometry g = stack_lane_geometry(road.layout());
    auto& lanes = s.stack.lanes;
    if (!has_key(root, {"stack", "lanes", "base_points", "lane_width_m"})) lanes.base_points.lane_width_m = g.lane_width_m;
    if (!has_key(root, {"stack", "lanes", "fit", "lane_width_m"})) lanes.fit.lane_width_m = g.lane_width_m;
    if (!has_key(root, {"stack", "lanes", "base_points", "marking_width_m"}))
      lanes.base_points.marking_width_m = g.marking_width_m;
    if (!has_key(root, {"stack", "lanes", "fit", "dashed_marking"})) lanes.fit.dashed_marking = g.dashed_marking;
    if (!has_key(root, {"stack", "lanes", "fit", "road_markings"})) lanes.fit.road_markings = g.road_markings;
    if (!has_key(root, {"stack", "lanes", "fit", "driving_lane"})) lanes.fit.driving_lane = g.driving_lane;
    try {
      stack::validate(s.stack);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(source + ": stack (lane geometry from the road, stack_lanes_from_road): " + e.what());
    }
  }
  return s;
}

Scenario load_scenario(const fs::path& file, const std::vector<std::string>& overrides) {
  return load_scenario_text(slurp(file), file.string(), overrides, file.parent_path());
}

std::string save_scenario(const Scenario& s) {
  return "# resolved AurigaSim scenario: every key, defaults filled in\n" + YamlWriter::write(s);
}

namespace {

tracks::Road base_road(const Scenario& s, const fs::path& base_dir) {
  switch (s.track.source) {
    case TrackSource::Preset: return tracks::preset(s.track.preset);
    case TrackSource::Generated: return tracks::generate(s.track.generator, s.track.seed);
    case TrackSource::File: {
      fs::path f = s.track.file;
      if (f.is_relative()) f = base_dir / f;
      try {
        return tracks::load_road(f);
      } catch (const tracks::RoadFileError& e) {
        throw ScenarioError(e.what());
      }
    }
  }
  throw ScenarioError("track.source: unknown");
}

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

tracks::Road build_road(const Scenario& s, const fs::path& base_dir) {
  tracks::Road road = base_road(s, base_dir);
  if (s.track.features.empty()) return road;
  tracks::RoadFeatures f = road.features();
  append(f.parking, s.track.features.parking);
  append(f.stop_lines, s.track.features.stop_lines);
  append(f.crosswalks, s.track.features.crosswalks);
  append(f.highway, s.track.features.highway);
  return road.with_features(std::move(f));
}

std::vector<tracks::Prop> place_props(const std::vector<tracks::Prop>& props, const tracks::Road& road) {
  std::vector<tracks::Prop> out = props;
  for (auto& p : out) {
    p = tracks::resolve_prop_sizes(p);
    if (p.station_m < 0.0) continue;
    const double s = road.centerline().normalize_station(p.station_m);
    const Eigen::Vector2d xy = road.point_at(s, p.offset_m);
    p.x_m = xy.x();
    p.y_m = xy.y();
    p.yaw_rad = road.centerline().heading_at(s) + p.yaw_rad;
    p.station_m = -1.0;  // resolved
  }
  const std::vector<tracks::Prop> features = tracks::feature_props(road);
  out.insert(out.end(), features.begin(), features.end());
  return out;
}

std::vector<tracks::Prop> world_props(const Scenario& s, const tracks::Road& road) {
  std::vector<tracks::Prop> out = place_props(s.props, road);
  for (const auto& p : obstacle_props(s.actors, road)) out.push_back(p);
  return out;
}

render::RendererConfig renderer_config(const Scenario& s) {
  render::RendererConfig r;
  r.camera = s.camera;
  r.lighting = s.lighting.custom ? s.lighting.settings : render::lighting_preset(s.lighting.preset);
  r.scene = s.scene;
  r.msaa_samples = s.msaa_samples;
  r.gl = s.gl_backend;
  r.noise_seed = s.seed * 0x9E3779B97F4A7C15ULL + 0x52454E44ULL;  // "REND" stream
  return r;
}

stack::PipelineConfig pipeline_config(const Scenario& s) {
  stack::PipelineConfig p = s.stack;
  if (s.stack_camera_from_render) {
    const render::CameraModel cam(s.camera);
    auto& c = p.lanes.preprocess.camera;
    c.width = cam.width();
    c.height = cam.height();
    c.fx = cam.fx();
    c.fy = cam.fy();
    c.cx = cam.cx();
    c.cy = cam.cy();
    c.distortion.assign(s.camera.distortion.begin(), s.camera.distortion.end());
    c.mount.height_m = s.camera.mount_z_m;
    c.mount.pitch_rad = s.camera.pitch_deg * M_PI / 180.0;
    c.mount.x_m = s.camera.mount_x_m;
    c.mount.y_m = s.camera.mount_y_m;
  }
  return p;
}

std::string scenario_reference_markdown() {
  return doc_table_markdown(DocWriter::collect(default_scenario()));
}

}  // namespace auriga::sim
