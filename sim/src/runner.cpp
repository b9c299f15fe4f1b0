#include "auriga/sim/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "auriga/sim/plot.hpp"
#include "auriga/stack/debug_view.hpp"
#include "auriga/tracks/io.hpp"

namespace auriga::sim {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

render::VehiclePose to_render_pose(const Eigen::Isometry3d& base) {
  const Eigen::Matrix3d r = base.linear();
  render::VehiclePose p;
  p.x_m = base.translation().x();
  p.y_m = base.translation().y();
  p.z_m = base.translation().z();
  p.yaw_rad = std::atan2(r(1, 0), r(0, 0));
  p.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  p.roll_rad = std::atan2(r(2, 1), r(2, 2));
  return p;
}

tracks::Pose2 start_pose(const Scenario& s, const tracks::Road& road) {
  const double st = road.centerline().normalize_station(s.start.station_m);
  const double d = road.layout().lane_center_offset_m(road.layout().driving_lane) + s.start.lateral_m;
  tracks::Pose2 p;
  p.position_m = road.point_at(st, d);
  p.heading_rad = road.centerline().heading_at(st) + s.start.heading_deg * M_PI / 180.0;
  return p;
}

}  // namespace

Runner::Runner(const Scenario& scenario, const fs::path& base_dir)
    : scenario_(scenario), road_(build_road(scenario, base_dir)), props_(world_props(scenario, road_)) {
  validate(scenario_);
  try {
    validate(scenario_.actors, road_, scenario_.props);
  } catch (const ActorError& e) {
    throw ScenarioError(scenario_.name + ": " + e.what());
  }
  std::vector<PedestrianPath> walkers;
  for (const auto& p : scenario_.actors.pedestrians) walkers.emplace_back(p, road_);
  sim_ = std::make_unique<VehicleSim>(scenario_.sim, road_, props_, start_pose(scenario_, road_), scenario_.seed,
                                      walkers);
  on_crosswalk_.assign(walkers.size(), 0);
  if (scenario_.sim.sensors.camera.enabled) {
    const render::RendererConfig rc = renderer_config(scenario_);
    render::validate(rc);
    render::Scene scene = render::build_scene(road_, props_, rc.scene);
    // truth ids after the props'
    for (std::size_t k = 0; k < walkers.size(); ++k) {
      const PedestrianSpec& p = walkers[k].spec();
      render::PedestrianLook look;
      look.height_m = p.height_m;
      look.width_m = p.width_m;
      look.depth_m = p.depth_m;
      figures_.push_back(render::add_pedestrian(
          scene, look, render::kPropIdBase + static_cast<std::uint32_t>(props_.size() + k)));
    }
    renderer_ = std::make_unique<render::Renderer>(rc, std::move(scene));
  }
  stack::PipelineConfig pc = pipeline_config(scenario_);
  // model and calibration files are relative to the scenario file
  auto resolve = [&](std::string& f) {
    if (!f.empty() && fs::path(f).is_relative() && !base_dir.empty()) f = (base_dir / f).lexically_normal().string();
  };
  resolve(pc.signs.model);
  resolve(pc.signs.distance.file);
  resolve(pc.signs.yolo.names);
  pipeline_ = std::make_unique<stack::Pipeline>(pc);
  // a road with highway sections changes its lanes along it: the stack's lane geometry follows
  // the road where the car looks, when it is the road's own (stack_lanes_from_road, nothing
  // set to other values by the scenario)
  lane_geometry_ = pipeline_->lanes().lane_geometry();
  follow_layout_ = scenario_.stack_lanes_from_road &&
                   (!road_.features().highway.empty() || !road_.features().parking.empty()) &&
                   lane_geometry_ == stack_lane_geometry(road_.layout());
  if (pc.parking.enabled) {
    const auto& v = scenario_.sim.vehicle;
    parking_ = std::make_unique<ParkingJudge>(
        parking_judge_config(road_, v.chassis_length_m, v.chassis_width_m, v.com_x_m), road_, props_);
  }
  half_fov_rad_ = std::atan2(0.5 * scenario_.camera.width_px, render::CameraModel(scenario_.camera).fx());
  control_period_ticks_ = std::llround(scenario_.sim.physics_rate_hz / scenario_.stack.controller.rate_hz);
  end_tick_ = std::llround(scenario_.duration_s * scenario_.sim.physics_rate_hz);
  records_.reserve(static_cast<std::size_t>(end_tick_ / control_period_ticks_ + 1));
  wall_start_ = Clock::now();
}

Runner::~Runner() = default;

double Runner::t() const { return sim_->t(); }
bool Runner::finished() const { return sim_->tick() >= end_tick_; }

void Runner::override_camera_from(double t_s, cv::Mat frame) { camera_override_.emplace(t_s, std::move(frame)); }

void Runner::tick() {
  auto t0 = Clock::now();
  sim_->set_command(command_);
  sim_->step();
  times_.physics_s += seconds_since(t0);

  // the stack sees what the sensors delivered this tick, in the robot's order
  t0 = Clock::now();
  const SensorDeliveries& d = sim_->delivered();
  for (const auto& s : d.imu) pipeline_->on_imu(s);
  for (const auto& s : d.encoder) pipeline_->on_encoder(s);
  for (const auto& s : d.range) pipeline_->on_range(s);
  times_.control_s += seconds_since(t0);
  for (const auto& cap : d.camera) {
    if (!renderer_) break;
    t0 = Clock::now();
    cv::Mat frame;
    if (cap.frozen && !last_frame_.empty()) {
      frame = last_frame_;  // a frozen camera: the previous image again
    } else if (camera_override_ && cap.stamp_s >= camera_override_->first) {
      frame = camera_override_->second;
    } else {
      // the pedestrians where they were at capture
      for (std::size_t k = 0; k < figures_.size(); ++k) {
        const PedestrianState st = sim_->pedestrians()[k].at(cap.stamp_s);
        // standing: legs together (a whole stride); walking: swung by the distance walked
        renderer_->pose_pedestrian(figures_[k], st.x_m, st.y_m, st.yaw_rad, st.walking ? st.walked_m : 0.0);
      }
      frame = renderer_->render(to_render_pose(cap.base_pose), frame_index_, cap.stamp_s);
    }
    if (cap.exposure_gain != 1.0 && !cap.frozen) {
      cv::Mat exposed;  // not in place: the frame may be the renderer's or the override's buffer
      frame.convertTo(exposed, -1, cap.exposure_gain);
      frame = exposed;
    }
    if (scenario_.sim.sensors.faults.camera.freeze_probability > 0.0) frame.copyTo(last_frame_);
    ++frame_index_;
    times_.render_s += seconds_since(t0);
    t0 = Clock::now();
    if (follow_layout_) {
      // the layout at the near edge of the bird's-eye view, where the errors are read from
      const Eigen::Vector2d ahead = cap.base_pose.translation().head<2>() +
                                    scenario_.stack.lanes.preprocess.birds_eye.x_min_m * cap.base_pose.linear().col(0).head<2>();
      const tracks::Frenet f = road_.project(ahead, layout_station_);
      layout_station_ = f.station_m;
      const tracks::LaneLayout& here = road_.layout_at(f.station_m);
      const stack::LaneGeometry g = stack_lane_geometry(road_, f.station_m);
      if (!(g == lane_geometry_)) {
        pipeline_->set_lane_geometry(g);
        lane_geometry_ = g;
        add_event(!(here == road_.layout()) ? "lane_geometry:highway"
                  : g == stack_lane_geometry(here) ? "lane_geometry:road" : "lane_geometry:parking");
      }
    }
    pipeline_->on_camera_lanes(cap.stamp_s, frame);
    const auto t1 = Clock::now();
    if (pipeline_->on_camera_signs(cap.stamp_s, frame)) {
      times_.signs_s += seconds_since(t1);
      const auto& obs = pipeline_->telemetry().signs;
      pending_signs_.insert(pending_signs_.end(), obs.begin(), obs.end());
    }
    times_.perception_s += seconds_since(t0);
    if (frame_hook_) frame_hook_(cap.stamp_s, frame, *pipeline_);
  }

  for (const auto& f : sim_->new_faults()) add_event(f);
  for (const auto& c : sim_->new_contacts()) add_event("contact:" + std::to_string(c.prop_id));
  for (const auto& e : sim_->new_departures())
    add_event("departure:w" + std::to_string(e.wheel) + "m" + std::to_string(e.marking));

  // the control tick: the microcontroller's loop
  if (sim_->tick() % control_period_ticks_ == 0) {
    t0 = Clock::now();
    command_ = pipeline_->step(sim_->t());
    times_.control_s += seconds_since(t0);
    t0 = Clock::now();
    record();
    times_.recording_s += seconds_since(t0);
  }
}

std::vector<SignTickTruth> Runner::signs_in_view(double t) const {
  std::vector<SignTickTruth> out;
  const TruthState truth = sim_->truth();
  const auto& cam = scenario_.camera;
  const double c = std::cos(truth.vehicle.yaw_rad), s = std::sin(truth.vehicle.yaw_rad);
  const double ex = truth.vehicle.x_m + c * cam.mount_x_m - s * cam.mount_y_m;
  const double ey = truth.vehicle.y_m + s * cam.mount_x_m + c * cam.mount_y_m;
  const double cam_yaw = truth.vehicle.yaw_rad + cam.yaw_deg * M_PI / 180.0;
  const double max_distance_m = SignEventConfig{}.attribution_max_m;  // what the event metric attributes
  const GroundCamera view{.x_m = ex, .y_m = ey, .yaw_rad = cam_yaw, .half_fov_rad = half_fov_rad_};
  for (const auto& p : props_) {
    if (p.kind == tracks::PropKind::Box) continue;
    const double half_width_m =
        p.kind == tracks::PropKind::Sign ? 0.5 * (p.length_m > 0 ? p.length_m : scenario_.scene.sign_face_m)
                                         : 0.5 * scenario_.scene.traffic_lamp_m + 0.005;  // housing: lamp + rim
    const double d = sign_view_distance(view, p.x_m, p.y_m, p.yaw_rad, half_width_m, max_distance_m);
    if (std::isnan(d)) continue;
    SignTickTruth st;
    st.id = p.id;
    st.class_id = p.kind == tracks::PropKind::Sign
                      ? static_cast<int>(p.sign)
                      : static_cast<int>(stack::SignClass::TrafficLightRed) + static_cast<int>(tracks::light_state_at(p, t));
    st.distance_ahead_m = d;
    out.push_back(st);
  }
  std::sort(out.begin(), out.end(), [](const SignTickTruth& a, const SignTickTruth& b) {
    return std::abs(a.distance_ahead_m) < std::abs(b.distance_ahead_m);
  });
  return out;
}

void Runner::add_event(const std::string& event) {
  if (!pending_events_.empty()) pending_events_ += ';';
  pending_events_ += event;
}

void Runner::record() {
  const TruthState truth = sim_->truth();
  const GroundTruth& gt = sim_->ground_truth();
  const stack::Telemetry& tm = pipeline_->telemetry();
  // unwrapped station: a closed loop wraps at its length
  if (!have_station_) {
    station_unwrapped_ = gt.station_m;
    have_station_ = true;
  } else {
    double ds = gt.station_m - last_station_;
    const double len = road_.length_m();
    if (road_.centerline().closed()) {
      if (ds < -0.5 * len) ds += len;
      if (ds > 0.5 * len) ds -= len;
    }
    station_unwrapped_ += ds;
  }
  last_station_ = gt.station_m;

  TickRecord r;
  r.t_s = sim_->t();
  r.x_m = truth.vehicle.x_m;
  r.y_m = truth.vehicle.y_m;
  r.yaw_rad = truth.vehicle.yaw_rad;
  r.speed_mps = truth.vehicle.speed_mps;
  r.steer_rad = truth.steer_rad;
  r.station_m = station_unwrapped_;
  r.lateral_m = gt.lateral_m;
  r.heading_error_rad = gt.heading_error_rad;
  r.curvature_1pm = gt.curvature_1pm;
  r.in_lane = gt.in_lane;
  r.est_distance_m = tm.distance_m;
  r.est_heading_rad = tm.heading_rad;
  r.est_vision_angle_rad = tm.vision_angle_rad;
  r.lane_valid = tm.feedback_valid;
  r.cmd_steer_rad = tm.command.steer_rad;
  r.cmd_speed_mps = tm.command.speed_mps;
  r.state = stack::to_string(tm.state);
  if (scenario_.stack.behaviour.enabled) r.behaviour = stack::to_string(tm.behaviour);
  r.parking_phase = stack::to_string(tm.parking_phase);
  if (pipeline_->sign_detector() || !props_.empty()) {
    SignTick st;
    st.t_s = r.t_s;
    st.truth = signs_in_view(r.t_s);
    char buf[64];
    if (!st.truth.empty()) {
      std::snprintf(buf, sizeof buf, "%s:%.3f",
                    std::string(stack::sign_class_names()[static_cast<std::size_t>(st.truth[0].class_id)]).c_str(),
                    st.truth[0].distance_ahead_m);
      r.sign_truth = buf;
    }
    for (const auto& o : pending_signs_) {
      if (!r.signs_seen.empty()) r.signs_seen += '|';
      if (o.has_distance)
        std::snprintf(buf, sizeof buf, "%s:%.3f", std::string(stack::sign_class_names()[static_cast<std::size_t>(o.class_id)]).c_str(),
                      o.distance_m);
      else
        std::snprintf(buf, sizeof buf, "%s:-", std::string(stack::sign_class_names()[static_cast<std::size_t>(o.class_id)]).c_str());
      r.signs_seen += buf;
      st.observed.push_back({.class_id = o.class_id, .has_distance = o.has_distance, .distance_m = o.distance_m});
    }
    pending_signs_.clear();
    if (pipeline_->sign_detector()) sign_ticks_.push_back(std::move(st));
  }
  // pedestrians: ground truth, and an event when one steps onto or off the road
  const auto& walkers = sim_->pedestrians();
  for (std::size_t k = 0; k < walkers.size(); ++k) {
    const PedestrianState st = walkers[k].at(r.t_s);
    const int id = walkers[k].spec().id;
    actor_records_.push_back({r.t_s, id, st.x_m, st.y_m, st.yaw_rad, st.offset_m, st.walking, st.on_crosswalk,
                              st.in_driving_lane});
    r.pedestrian_on_crosswalk = r.pedestrian_on_crosswalk || st.on_crosswalk;
    r.pedestrian_in_lane = r.pedestrian_in_lane || st.in_driving_lane;
    if (st.on_crosswalk != static_cast<bool>(on_crosswalk_[k])) {
      add_event((st.on_crosswalk ? "pedestrian_on_road:" : "pedestrian_off_road:") + std::to_string(id));
      on_crosswalk_[k] = st.on_crosswalk;
    }
  }
  // the stack's events of this control period: in the tick's events column and events.csv
  for (const auto& e : tm.events) {
    std::string name = e.source + ":" + e.what;
    std::replace_if(name.begin(), name.end(), [](char c) { return c == ',' || c == ';' || c == '\n' || c == '\r'; }, '_');
    add_event(name);
    events_.push_back({.t_s = r.t_s, .stamp_s = e.stamp_s, .source = e.source, .what = e.what, .cause = e.cause});
  }
  r.events = std::move(pending_events_);
  pending_events_.clear();
  if (parking_) parking_->update(r, tm.parking_phase);
  records_.push_back(std::move(r));
}

void Runner::run_for(double seconds) {
  const std::int64_t target =
      std::min<std::int64_t>(end_tick_, sim_->tick() + std::llround(seconds * scenario_.sim.physics_rate_hz));
  while (sim_->tick() < target) tick();
}

void Runner::run_to_end() {
  while (!finished()) tick();
}

Metrics Runner::metrics() const {
  Metrics m = compute_metrics(records_, 1.0 / scenario_.stack.controller.rate_hz, road_.length_m());
  const double wall = seconds_since(wall_start_);
  m.timing.wall_s = wall;
  m.timing.real_time_factor = wall > 0 ? sim_->t() / wall : 0.0;
  m.timing.physics_s = times_.physics_s;
  m.timing.render_s = times_.render_s;
  m.timing.perception_s = times_.perception_s;
  m.timing.control_s = times_.control_s;
  m.timing.recording_s = times_.recording_s;
  m.timing.signs_s = times_.signs_s;
  m.timing.sign_frames = static_cast<long long>(pipeline_->telemetry().sign_frames);
  // the traffic rules, judged against the truth
  {
    JudgeGeometry g;
    const VehicleConfig& v = scenario_.sim.vehicle;
    g.front_from_truth_point_m = v.com_x_m + 0.5 * v.chassis_length_m - scenario_.sim.ground_truth.camera_x_m;
    g.length_m = v.chassis_length_m;
    g.road_length_m = road_.centerline().closed() ? road_.length_m() : 0.0;
    const auto& layout = road_.layout();
    g.lane_center_m = layout.lane_center_offset_m(layout.driving_lane);
    g.lane_half_width_m = 0.5 * layout.lane_width_m;
    std::vector<JudgeMarks::Pedestrian> walkers;
    for (const auto& p : scenario_.actors.pedestrians) walkers.push_back({.id = p.id, .station_m = p.station_m});
    const RuleResults rr = judge_rules(records_, props_on_road(scenario_.props, road_), g, scenario_.judge,
                                       judge_marks(road_, walkers, actor_records_));
    if (rr.any_judged) {
      m.rules.enabled = true;
      m.rules.rules_broken = rr.rules_broken;
      auto add = [&](const char* name, const char* metric, const RuleTally& t) {
        if (t.judged == 0) return;
        m.rules.rules.push_back({.name = name, .metric = metric, .judged = t.judged, .obeyed = t.obeyed, .broken = t.broken});
      };
      add("stop", "stop_ok", rr.stop);
      add("red_light", "red_light_ok", rr.red_light);
      add("crosswalk", "crosswalk_ok", rr.crosswalk);
      add("highway", "highway_speed_ok", rr.highway);
      add("obstacle", "obstacle_ok", rr.obstacle);
    }
  }
  for (const ContactRecord& c : sim_->world().contacts()) {
    ContactSummary cs;
    cs.id = c.start.prop_id;
    cs.actor = c.actor;
    cs.t_s = c.start.t_s;
    cs.closing_speed_mps = c.start.closing_speed_mps;
    cs.peak_impulse_ns = c.peak_impulse_ns;
    cs.total_impulse_ns = c.total_impulse_ns;
    cs.duration_s = (c.end_t_s >= 0.0 ? c.end_t_s : sim_->t()) - c.start.t_s;
    m.contacts.push_back(cs);
  }
  if (parking_) m.parking = parking_->metrics();
  // parked: a rule of the course once the stack was asked to park (the judge is ParkingJudge's)
  if (m.parking.enabled && m.parking.requested) {
    m.rules.enabled = true;
    const bool ok = m.parking.parked;
    m.rules.rules.push_back({.name = "parking", .metric = "parked", .judged = 1, .obeyed = ok ? 1 : 0,
                             .broken = ok ? std::vector<std::string>{} : std::vector<std::string>{
                                 m.parking.declined ? "parking: declined (no gap fitted)" : "parking: not parked within 3 cm / 5 deg"}});
    if (!ok) ++m.rules.rules_broken;
  }
  // a run the failsafe stopped leaves the rules after that point unjudged: the lap itself is a
  // rule wherever rules are judged, so that a cut-short course cannot read 0 rules broken
  if (m.rules.enabled) {
    std::string why;
    if (m.stopped_by_failsafe) {
      for (const auto& rec : records_)
        if (rec.state == "stopped") {
          char buf[96];
          std::snprintf(buf, sizeof buf, "lap: the failsafe stopped the car at t %.2f s (lane lost)", rec.t_s);
          why = buf;
          break;
        }
    }
    m.rules.rules.push_back({.name = "lap", .metric = "lap_ok", .judged = 1, .obeyed = why.empty() ? 1 : 0,
                             .broken = why.empty() ? std::vector<std::string>{} : std::vector<std::string>{why}});
    if (!why.empty()) ++m.rules.rules_broken;
  }
  if (pipeline_->sign_detector()) {
    const SignEventMetrics e = sign_event_metrics(sign_ticks_);
    m.signs.enabled = true;
    m.signs.events = e.events;
    m.signs.detected = e.detected;
    m.signs.false_events = e.false_events;
    m.signs.observations = e.observations;
    auto num = [](double v) { return std::isfinite(v) ? v : 0.0; };
    m.signs.recall = num(e.recall);
    m.signs.precision = num(e.precision);
    m.signs.first_error_median_rel = num(e.first_error_median_rel);
    m.signs.first_error_p95_rel = num(e.first_error_p95_rel);
    for (const SignFalseEvent& f : e.false_list)
      m.signs.false_list.push_back({.t_s = f.t_s,
                                    .sign = std::string(stack::sign_class_names()[static_cast<std::size_t>(f.class_id)]),
                                    .distance_m = f.distance_m,
                                    .nearest_true_m = f.nearest_true_m});
  }
  return m;
}

void write_midline_figure(const std::vector<std::pair<std::string, fs::path>>& runs,
                          const std::vector<TickRecord>& shading_from, const fs::path& png, const std::string& title) {
  // the first run blue, the second red: compare's baseline and candidate colours
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  PlotSpec spec;
  spec.title = title;
  spec.bands = curve_bands(shading_from);
  spec.y_lines = {0.0};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    spec.curves.push_back(Curve{.title = runs[i].first,
                                .csv = runs[i].second,
                                .x_column = "t_s",
                                .y_column = "lateral_m",
                                .y_scale = 100.0,
                                .color = colours[i % 5],
                                .line_width = 1.8});
  }
  write_plot(spec, png);
}

namespace {

// camera view with the stack's overlay beside the bird's-eye debug view, one video frame
cv::Mat video_frame(const cv::Mat& frame, const stack::Pipeline& p) {
  cv::Mat cam = stack::draw_camera_overlay(frame, p.lanes());
  cv::Mat bev = stack::draw_birds_eye_debug(p.lanes());
  if (bev.empty()) bev = cv::Mat(cam.rows, cam.rows, CV_8UC3, cv::Scalar::all(0));
  cv::Mat bev_scaled;
  const double k = static_cast<double>(cam.rows) / bev.rows;
  cv::resize(bev, bev_scaled, cv::Size(static_cast<int>(std::lround(bev.cols * k)) & ~1, cam.rows), 0, 0,
             cv::INTER_NEAREST);
  cv::Mat out;
  cv::hconcat(cam, bev_scaled, out);
  char text[160];
  const auto& tm = p.telemetry();
  std::snprintf(text, sizeof text, "t %.2f s  %s  e %.1f cm  theta %.1f deg  steer %.1f deg", tm.stamp_s,
                stack::to_string(tm.state), 100.0 * tm.distance_m, tm.heading_rad * 180.0 / M_PI,
                tm.command.steer_rad * 180.0 / M_PI);
  cv::putText(out, text, {8, out.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 255, 255}, 1, cv::LINE_AA);
  return out;
}

}  // namespace

RunResult run_scenario(const Scenario& scenario, const RunOptions& opt) {
  Runner runner(scenario, opt.base_dir);
  const bool video = opt.video.value_or(scenario.outputs.video) && !opt.out_dir.empty();
  std::unique_ptr<cv::VideoWriter> writer;
  fs::path video_tmp;
  int frame_count = 0;
  if (video) {
    fs::create_directories(opt.out_dir);
    video_tmp = opt.out_dir / "camera.tmp.mp4";
    runner.on_frame([&](double, const cv::Mat& frame, const stack::Pipeline& p) {
      if (frame_count++ % scenario.outputs.video_every != 0) return;
      cv::Mat vf = video_frame(frame, p);
      if (!writer) {
        const double fps = static_cast<double>(scenario.sim.sensors.camera.rate_hz) / scenario.outputs.video_every;
        writer = std::make_unique<cv::VideoWriter>(video_tmp.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                                                   fps, vf.size());
        if (!writer->isOpened()) throw std::runtime_error("cannot open a video writer for " + video_tmp.string());
      }
      writer->write(vf);
    });
  }

  const bool tty = opt.progress && isatty(STDERR_FILENO);
  const double chunk = std::max(0.5, scenario.duration_s / 100.0);
  while (!runner.finished()) {
    runner.run_for(chunk);
    if (tty) {
      const Metrics m = runner.metrics();
      std::fprintf(stderr, "\r%s: %5.1f / %.1f s  rms %.2f cm  %.1fx real time   ", scenario.name.c_str(),
                   runner.t(), scenario.duration_s, 100.0 * m.rms_lateral_m, m.timing.real_time_factor);
    }
  }
  if (tty) std::fprintf(stderr, "\n");

  RunResult result;
  result.metrics = runner.metrics();
  result.records = runner.records();
  result.actor_records = runner.actor_records();
  result.events = runner.events();
  result.out_dir = opt.out_dir;
  if (opt.out_dir.empty()) return result;

  fs::create_directories(opt.out_dir);
  tracks::write_file_atomic(opt.out_dir / "scenario.yaml", save_scenario(scenario));
  tracks::write_file_atomic(opt.out_dir / "timeseries.csv", timeseries_csv(result.records));
  if (!scenario.actors.pedestrians.empty())
    tracks::write_file_atomic(opt.out_dir / "actors.csv", actors_csv(result.actor_records));
  tracks::write_file_atomic(opt.out_dir / "events.csv", events_csv(result.events));
  if (!runner.road().features().empty()) {
    // the road with its features, and their ground truth (bays, parked cars' true extents, ...)
    tracks::save_road(runner.road(), opt.out_dir / "road.yaml");
    tracks::write_file_atomic(opt.out_dir / "features.yaml", tracks::features_truth_yaml(runner.road()));
  }
  if (scenario.outputs.plot) {
    write_midline_figure({{scenario.name, opt.out_dir / "timeseries.csv"}}, result.records,
                         opt.out_dir / "midline_error.png",
                         scenario.name + ": distance from the midline (camera ground point)");
    write_timeline_figure(result.records, result.events, opt.out_dir / "timeline.png",
                          scenario.name + ": speed, state and the stack's events");
  }
  if (scenario.outputs.track_png) {
    tracks::MapOptions map;
    map.title = scenario.name;
    for (const auto& r : result.records) map.trajectory.emplace_back(r.x_m, r.y_m);
    tracks::write_map_png(runner.road(), opt.out_dir / "track.png", map);
  }
  if (runner.parking() && runner.parking()->requested() && scenario.outputs.plot) {
    runner.parking()->write_fig11(runner.stack().parking(), opt.out_dir / "fig11_parking_map.png",
                                  scenario.name + ": roadside depth map (Fig. 11)");
    runner.parking()->write_fig12(opt.out_dir / "fig12_parking_path.png", scenario.name + ": parking manoeuvre (Fig. 12)");
  }
  if (writer) {
    writer->release();
    fs::rename(video_tmp, opt.out_dir / "camera.mp4");
  }
  // metrics last: its presence marks a finished run (sweeps resume on it)
  result.metrics = runner.metrics();
  tracks::write_file_atomic(opt.out_dir / "metrics.json", metrics_json(result.metrics));
  return result;
}

}  // namespace auriga::sim
