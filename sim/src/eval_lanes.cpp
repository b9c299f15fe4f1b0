#include "auriga/sim/eval_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/stack/debug_view.hpp"
#include "auriga/sim/plot.hpp"
#include "auriga/tracks/io.hpp"

namespace auriga::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

const char* tracker_name(stack::TrackerKind k) {
  switch (k) {
    case stack::TrackerKind::Ribbon: return "ribbon";
    case stack::TrackerKind::SlidingWindow: return "sliding_window";
    case stack::TrackerKind::Dbscan: return "dbscan";
  }
  return "?";
}

std::string num(double v, int precision = 5) {
  if (std::isnan(v)) return "";
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

const char* turn_name(int turn) { return turn > 0 ? "left" : (turn < 0 ? "right" : "straight"); }

// A marking's centre line in the vehicle frame, from behind the car to past the view.
struct Polyline {
  std::vector<Eigen::Vector2d> pts;

  // the first crossing of forward distance x (walking away from the car): lateral y and the
  // direction (dx, dy) of the crossing segment; false when the line never reaches x
  bool at(double x, double* y, Eigen::Vector2d* dir = nullptr) const {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Eigen::Vector2d& a = pts[i];
      const Eigen::Vector2d& b = pts[i + 1];
      if (a.x() < x && b.x() >= x) {
        const double t = (x - a.x()) / (b.x() - a.x());
        *y = a.y() + t * (b.y() - a.y());
        if (dir) *dir = b - a;
        return true;
      }
    }
    return false;
  }
};

// marking `index` of the road (right to left), or with index < 0 the driving lane's centre,
// where the road's layout puts it at each station (a highway section moves them)
Polyline marking_in_vehicle(const tracks::Road& road, int index, double station_m, const render::VehiclePose& p) {
  Polyline line;
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  auto offset_at = [&](double st) {
    const tracks::LaneLayout& l = road.layout_at(st);
    return index < 0 ? l.lane_center_offset_m(l.driving_lane) : l.marking_offset_m(index);
  };
  const double s0 = std::max(0.0, station_m - 0.5), s1 = std::min(road.length_m(), station_m + 3.5);
  const bool uniform = road.features().highway.empty();
  const std::vector<Eigen::Vector2d> pts =
      uniform ? road.sample_offset(offset_at(station_m), s0, s1, 0.0005) : std::vector<Eigen::Vector2d>{};
  const std::size_t n = uniform ? pts.size() : static_cast<std::size_t>((s1 - s0) / 0.0005) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double st = std::min(s1, s0 + 0.0005 * static_cast<double>(i));
    const Eigen::Vector2d w = uniform ? pts[i] : road.point_at(st, offset_at(st));
    const Eigen::Vector2d d = w - Eigen::Vector2d(p.x_m, p.y_m);
    line.pts.emplace_back(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }
  return line;
}

// A marking's truth in one frame, the same for every tracker: its lateral position at each
// look-ahead (NaN where it does not reach) and its points inside the bird's-eye view
struct MarkingTruth {
  std::vector<double> lookahead_x, at_lookahead;
  std::vector<Eigen::Vector2d> points;  // (x, y), every point_step_m of forward distance
};

// `seen`: the bird's-eye pixels the camera sees (a truth point outside them cannot be found)
MarkingTruth sample_truth(const Polyline& truth, const stack::BirdsEye& be, const cv::Mat& seen,
                          const std::vector<double>& lookaheads, const LaneEvalConfig& cfg) {
  MarkingTruth t;
  t.lookahead_x = lookaheads;
  for (double x : lookaheads) {
    double y = 0;
    t.at_lookahead.push_back(truth.at(x, &y) ? y : kNaN);
  }
  const double x0 = be.x_bottom_m(), x1 = be.x_of_row(0);
  for (double x = x0; x <= x1 + 1e-9; x += cfg.point_step_m) {
    double y = 0;
    if (!truth.at(x, &y) || std::abs(y) > be.y_half_width_m()) continue;
    const int r = static_cast<int>(std::lround(be.row_of_x(x))), c = static_cast<int>(std::lround(be.col_of_y(y)));
    const bool in_view = seen.empty() || (r >= 0 && c >= 0 && r < seen.rows && c < seen.cols && seen.at<uchar>(r, c));
    if (in_view) t.points.emplace_back(x, y);
  }
  return t;
}

LaneEvalLane score_lane(const stack::LanePolynomial& fit, const MarkingTruth& truth, const LaneEvalConfig& cfg) {
  LaneEvalLane lane;
  lane.found = fit.valid;
  lane.continuity = fit.continuity;
  lane.lanes_shifted = fit.lanes_shifted;
  for (std::size_t i = 0; i < truth.at_lookahead.size(); ++i) {
    const double y = truth.at_lookahead[i];
    lane.error_m.push_back(fit.valid && !std::isnan(y) ? fit.y(truth.lookahead_x[i]) - y : kNaN);
  }
  std::vector<double> covered;  // |error| at truth points the fit covers
  for (const Eigen::Vector2d& q : truth.points) {
    ++lane.points;
    if (!fit.valid || q.x() < fit.x_min_m - cfg.point_step_m || q.x() > fit.x_max_m + cfg.point_step_m) continue;
    const double e = std::abs(fit.y(q.x()) - q.y());
    covered.push_back(e);
    if (e < cfg.hit_threshold_m) ++lane.hits;
  }
  lane.visible = lane.points >= 5;
  if (fit.valid && !covered.empty()) {
    std::nth_element(covered.begin(), covered.begin() + covered.size() / 2, covered.end());
    lane.correct = covered[covered.size() / 2] < cfg.correct_tolerance_m;
  }
  return lane;
}

// median |fit - truth| over the truth points the fit covers; NaN when it covers none
double median_error(const stack::LanePolynomial& fit, const MarkingTruth& truth, const LaneEvalConfig& cfg) {
  std::vector<double> covered;
  for (const Eigen::Vector2d& q : truth.points) {
    if (q.x() < fit.x_min_m - cfg.point_step_m || q.x() > fit.x_max_m + cfg.point_step_m) continue;
    covered.push_back(std::abs(fit.y(q.x()) - q.y()));
  }
  if (covered.empty()) return kNaN;
  std::nth_element(covered.begin(), covered.begin() + covered.size() / 2, covered.end());
  return covered[covered.size() / 2];
}

// which painted marking a found fit follows, its lane shift undone (LaneEvalLane::marking);
// markings[i] is the road's marking i, `right` the driving lane's right marking's index
int followed_marking(const stack::LanePolynomial& fit, double stack_lane_width_m, const std::vector<MarkingTruth>& markings,
                     int right, const LaneEvalConfig& cfg) {
  if (!fit.valid) return LaneEvalLane::kNotFound;
  const stack::LanePolynomial raw = stack::offset_lane(fit, -fit.lanes_shifted * stack_lane_width_m);
  int best = LaneEvalLane::kNoMarking;
  double best_err = cfg.correct_tolerance_m;
  for (std::size_t i = 0; i < markings.size(); ++i) {
    const double e = median_error(raw, markings[i], cfg);
    if (!std::isnan(e) && e < best_err) {
      best_err = e;
      best = static_cast<int>(i) - right;
    }
  }
  return best;
}

// where the car stands for a condition: before or in the turn (on a straight: where it would start)
double camera_station(double radius_m, CurvePosition p, double curve_start_m, const LaneEvalConfig& cfg) {
  if (radius_m <= 0) return curve_start_m;
  return p == CurvePosition::Entry ? curve_start_m - cfg.entry_before_m : curve_start_m + cfg.inside_after_m;
}

void check_list(const char* name, bool empty) {
  if (empty) throw std::invalid_argument(std::string("eval.") + name + ": must not be empty");
}

}  // namespace

const char* to_string(CurvePosition p) { return p == CurvePosition::Entry ? "entry" : "inside"; }

void validate(const LaneEvalConfig& c) {
  check_list("radii_m", c.radii_m.empty());
  for (double r : c.radii_m)
    if (!(r == 0.0 || (r >= 0.2 && r <= 100.0)))
      throw std::invalid_argument("eval.radii_m: " + std::to_string(r) + ": must be 0 (straight) or within [0.2, 100]");
  if (!c.left_turns && !c.right_turns) throw std::invalid_argument("eval: left_turns or right_turns must be on");
  if (!(c.turn_angle_deg >= 10 && c.turn_angle_deg <= 270))
    throw std::invalid_argument("eval.turn_angle_deg: must be within [10, 270]");
  check_list("layouts", c.layouts.empty());
  for (const auto& l : c.layouts) (void)eval_layout(l);  // throws on an unknown name
  check_list("features", c.features.empty());
  for (const auto& f : c.features) {
    const auto names = eval_feature_names();
    if (std::find(names.begin(), names.end(), f) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument("eval.features: '" + f + "': known: " + known);
    }
  }
  check_list("appearances", c.appearances.empty());
  for (const auto& a : c.appearances) {
    render::SceneConfig probe;
    apply_eval_appearance(a, probe);  // throws on an unknown name
  }
  check_list("positions", c.positions.empty());
  check_list("lightings", c.lightings.empty());
  for (const auto& l : c.lightings) (void)render::lighting_preset(l);  // throws on an unknown name
  check_list("laterals_m", c.laterals_m.empty());
  for (double d : c.laterals_m)
    if (std::abs(d) > 0.3) throw std::invalid_argument("eval.laterals_m: must be within [-0.3, 0.3]");
  check_list("headings_deg", c.headings_deg.empty());
  for (double h : c.headings_deg)
    if (std::abs(h) > 45) throw std::invalid_argument("eval.headings_deg: must be within [-45, 45]");
  check_list("trackers", c.trackers.empty());
  check_list("lookahead_fractions", c.lookahead_fractions.empty());
  for (double f : c.lookahead_fractions)
    if (!(f >= 0 && f <= 1)) throw std::invalid_argument("eval.lookahead_fractions: must be within [0, 1]");
  if (!(c.hit_threshold_m > 0 && c.hit_threshold_m < 0.5)) throw std::invalid_argument("eval.hit_threshold_m: must be within (0, 0.5)");
  if (!(c.correct_tolerance_m > 0 && c.correct_tolerance_m < 0.5))
    throw std::invalid_argument("eval.correct_tolerance_m: must be within (0, 0.5)");
  if (!(c.point_step_m >= 0.005 && c.point_step_m <= 0.2)) throw std::invalid_argument("eval.point_step_m: must be within [0.005, 0.2]");
  if (!(c.entry_before_m >= 0 && c.entry_before_m <= 1.5)) throw std::invalid_argument("eval.entry_before_m: must be within [0, 1.5]");
  if (!(c.inside_after_m >= 0 && c.inside_after_m <= 1.5)) throw std::invalid_argument("eval.inside_after_m: must be within [0, 1.5]");
}

std::vector<std::string> eval_appearance_names() { return {"plain", "asphalt", "worn", "shadows", "bonnet", "all"}; }

void apply_eval_appearance(const std::string& name, render::SceneConfig& scene) {
  const bool all = name == "all";
  if (name == "asphalt" || all) {
    // a grey, less glossy road than the black slate-like mat, with its seeded texture
    scene.road_rgb = {0.045, 0.045, 0.048};
    scene.road_specular = 0.5;
    scene.asphalt.strength = 0.8;
  }
  if (name == "worn" || all) scene.asphalt.wear = 0.6;
  if (name == "shadows" || all) scene.shadows.enabled = true;
  if (name == "bonnet" || all) scene.bonnet.enabled = true;
  const auto names = eval_appearance_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("eval.appearances: '" + name + "': known: " + known);
  }
}

double bonnet_ignore_rows_from(const render::RendererConfig& rc) {
  const render::BonnetConfig& b = rc.scene.bonnet;
  if (!b.enabled) return 1.0;
  const render::CameraModel cam(rc.camera);
  const Eigen::Vector3d edge(rc.camera.mount_x_m + b.length_m, rc.camera.mount_y_m, b.height_m);
  Eigen::Vector2d px;
  if (!cam.project(edge, render::VehiclePose{}, &px) || px.y() >= cam.height()) return 1.0;
  return std::clamp((std::floor(px.y()) - 3.0) / cam.height(), 0.0, 1.0);
}

std::vector<std::string> eval_layout_names() {
  return {"bfmc", "single", "highway", "three_lanes", "lanes_030", "lanes_045", "bfmc_yellow"};
}

EvalLayout eval_layout(const std::string& name) {
  EvalLayout e;
  e.name = name;
  e.layout = tracks::LaneLayout::bfmc();
  if (name == "bfmc") return e;
  if (name == "single") {
    e.layout = tracks::LaneLayout::bfmc(1);
  } else if (name == "highway") {
    e.layout = tracks::LaneLayout::highway();
  } else if (name == "three_lanes") {
    e.layout = tracks::LaneLayout::bfmc(3);
    e.layout.driving_lane = 1;
  } else if (name == "lanes_030" || name == "lanes_045") {
    e.layout.lane_width_m = name == "lanes_030" ? 0.30 : 0.45;
  } else if (name == "bfmc_yellow") {
    e.paint_rgb = {0.80, 0.55, 0.05};
  } else {
    std::string names;
    for (const auto& n : eval_layout_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("eval.layouts: '" + name + "': known: " + names);
  }
  return e;
}

std::vector<std::string> eval_feature_names() { return {"none", "stop_line", "crosswalk", "parking", "highway_start"}; }

tracks::Road with_eval_feature(const tracks::Road& road, const std::string& feature, double s) {
  tracks::RoadFeatures f;
  if (feature == "none") return road;
  if (feature == "stop_line") {
    f.stop_lines.push_back({.station_m = s + 0.9});
  } else if (feature == "crosswalk") {
    f.crosswalks.push_back({.station_m = s + 0.7});
  } else if (feature == "parking") {
    tracks::ParkingZone z;
    z.station_m = s + 0.3;
    z.bay_count = 2;
    f.parking.push_back(z);
  } else if (feature == "highway_start") {
    f.highway.push_back({.station_m = s + 1.0, .length_m = 2.0});
  } else {
    throw std::invalid_argument("eval.features: '" + feature + "': unknown");
  }
  tracks::Road out = road.with_features(f);
  tracks::validate_features(out.features(), out);
  return out;
}

bool eval_road_exists(double radius_m, int turn, const tracks::LaneLayout& layout) {
  if (radius_m <= 0) return true;
  const double lane_off = layout.lane_center_offset_m(layout.driving_lane);
  // centerline radius from the driving lane's radius; the inner edge of the mat must stay
  // clear of the centre of the turn
  const double centre = radius_m + turn * lane_off;
  const double inner = centre - layout.half_width_m() - render::SceneConfig{}.road_margin_m;
  return inner >= 0.02;
}

bool eval_turn_feasible(const Scenario& base, double radius_m) {
  return radius_m <= 0 || radius_m >= vehicle_min_turn_radius_m(base);
}

tracks::Road eval_road(double radius_m, int turn, const LaneEvalConfig& config, double* curve_start_m,
                       const tracks::LaneLayout& layout) {
  const double lead = 2.0;
  std::vector<tracks::Segment> segs{tracks::Segment::line(lead)};
  if (radius_m > 0) {
    if (!eval_road_exists(radius_m, turn, layout))
      throw std::invalid_argument("eval: no road has a " + std::string(turn_name(turn)) + " turn of lane radius " +
                                  num(radius_m) + " m (its inner edge would cross the turn's centre)");
    const double centre = radius_m + turn * layout.lane_center_offset_m(layout.driving_lane);
    const double angle = config.turn_angle_deg * kDeg;
    segs.push_back(tracks::Segment::arc(centre * angle, turn / centre));
    segs.push_back(tracks::Segment::line(3.0));
  } else {
    segs.push_back(tracks::Segment::line(3.0));
  }
  if (curve_start_m) *curve_start_m = lead;
  std::ostringstream name;
  name << "eval_" << (radius_m > 0 ? turn_name(turn) : "straight") << "_r" << radius_m;
  return tracks::Road(tracks::Centerline(tracks::Pose2{}, segs, false), layout, name.str());
}

LaneEvalResult evaluate_lanes(const Scenario& base, const LaneEvalConfig& cfg, const EvalProgress& progress) {
  validate(cfg);
  const stack::PipelineConfig pc = pipeline_config(base);
  LaneEvalResult result;

  // the geometries: every radius and direction, a straight once
  struct Geometry {
    double radius;
    int turn;
  };
  // ordered by signed curvature: right turns from the tightest, the straight, left turns
  // to the tightest; turns the BFMC road cannot make are left out
  std::vector<double> radii;
  bool straight = false;
  for (double r : cfg.radii_m) {
    if (r == 0.0) {
      straight = true;
    } else if (!eval_turn_feasible(base, r)) {
      std::ostringstream note;
      note << "radius " << num(r, 3) << " m left out: below the vehicle's smallest turning radius "
           << num(vehicle_min_turn_radius_m(base), 3) << " m (no car drives that lane)";
      if (std::find(result.notes.begin(), result.notes.end(), note.str()) == result.notes.end())
        result.notes.push_back(note.str());
    } else {
      radii.push_back(r);
    }
  }
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  auto geometries = [&](const tracks::LaneLayout& layout) {
    std::vector<Geometry> geos;
    if (cfg.right_turns)
      for (double r : radii)
        if (eval_road_exists(r, -1, layout)) geos.push_back({r, -1});
    if (straight) geos.push_back({0.0, 0});
    if (cfg.left_turns)
      for (auto it = radii.rbegin(); it != radii.rend(); ++it)
        if (eval_road_exists(*it, 1, layout)) geos.push_back({*it, 1});
    return geos;
  };
  std::size_t total = 0;
  for (const std::string& name : cfg.layouts)
    for (const Geometry& g : geometries(eval_layout(name).layout))
      total += cfg.appearances.size() * cfg.lightings.size() * (g.radius > 0 ? cfg.positions.size() : cfg.features.size()) * cfg.laterals_m.size() *
               cfg.headings_deg.size();
  if (total == 0)
    throw std::invalid_argument("eval: no condition: every turn asked for is one the road cannot make or the vehicle cannot drive");

  std::uint64_t frame = 0;
  bool have_lookaheads = false;
  for (const std::string& layout_name : cfg.layouts) {
  const EvalLayout el = eval_layout(layout_name);
  // the stack's lane geometry is the layout's, as a scenario's stack_lanes_from_road
  // per tracker, a pipeline without and one with the bonnet masked (appearances with a bonnet)
  std::vector<std::unique_ptr<stack::LanePipeline>> plain_pipelines, masked_pipelines;
  render::RendererConfig bonnet_rc = renderer_config(base);
  bonnet_rc.scene.bonnet.enabled = true;
  const double bonnet_rows_from = bonnet_ignore_rows_from(bonnet_rc);
  // the bird's-eye cells the camera sees above the bonnet's masked rows (truth under the bonnet
  // is not counted), once
  cv::Mat bonnet_seen_mask;
  auto bonnet_seen = [&](const stack::LanePipeline& pl) -> const cv::Mat& {
    if (bonnet_seen_mask.empty()) {
      const stack::Preprocessor& pre = pl.preprocessor();
      const stack::BirdsEye& g = pre.birds_eye();
      bonnet_seen_mask = pre.valid_mask().clone();
      const double row_limit = bonnet_rows_from * pre.image_size().height;
      for (int r = 0; r < g.rows(); ++r)
        for (int c = 0; c < g.cols(); ++c) {
          cv::Point2d px;
          if (pre.ground_to_raw(g.x_of_row(r), g.y_of_col(c), px) && px.y >= row_limit)
            bonnet_seen_mask.at<uchar>(r, c) = 0;
        }
    }
    return bonnet_seen_mask;
  };
  for (stack::TrackerKind k : cfg.trackers)
  for (bool masked : {false, true}) {
    stack::LanePipelineConfig lc = pc.lanes;
    lc.tracker = k;
    if (masked && lc.structures.ignore_rows_from >= 1.0) lc.structures.ignore_rows_from = bonnet_rows_from;
    if (base.stack_lanes_from_road) {
      const StackLaneGeometry sg = stack_lane_geometry(el.layout);
      lc.base_points.lane_width_m = lc.fit.lane_width_m = sg.lane_width_m;
      lc.base_points.marking_width_m = sg.marking_width_m;
      lc.fit.dashed_marking = sg.dashed_marking;
      lc.fit.road_markings = sg.road_markings;
      lc.fit.driving_lane = sg.driving_lane;
    }
    (masked ? masked_pipelines : plain_pipelines).push_back(std::make_unique<stack::LanePipeline>(lc));
  }
  for (const Geometry& g : geometries(el.layout)) {
    double curve_start = 0;
    const tracks::Road plain_road = eval_road(g.radius, g.turn, cfg, &curve_start, el.layout);
    const int lane = el.layout.driving_lane;
    const std::vector<std::string> features = g.radius > 0 ? std::vector<std::string>{"none"} : cfg.features;
    for (const std::string& feature : features) {
    const tracks::Road road = with_eval_feature(plain_road, feature, camera_station(g.radius, CurvePosition::Inside, curve_start, cfg));
    for (const std::string& appearance : cfg.appearances) {
    for (const std::string& lighting : cfg.lightings) {
      render::RendererConfig rc = renderer_config(base);
      rc.lighting = render::lighting_preset(lighting);
      if (layout_name != "bfmc") rc.scene.marking_rgb = el.paint_rgb;
      apply_eval_appearance(appearance, rc.scene);
      auto& pipelines = rc.scene.bonnet.enabled ? masked_pipelines : plain_pipelines;
      render::Renderer renderer(rc, road, {});
      const std::vector<CurvePosition> positions =
          g.radius > 0 ? cfg.positions : std::vector<CurvePosition>{CurvePosition::Inside};
      for (CurvePosition pos : positions) {
        const double s = camera_station(g.radius, pos, curve_start, cfg);
        const tracks::Pose2 lp = road.lane_pose_at(s);
        const double road_heading = road.centerline().heading_at(s);
        const Eigen::Vector2d left_dir(-std::sin(road_heading), std::cos(road_heading));
        for (double lat : cfg.laterals_m) {
          for (double hdg : cfg.headings_deg) {
            const Eigen::Vector2d p = lp.position_m + lat * left_dir;
            const render::VehiclePose pose{.x_m = p.x(), .y_m = p.y(), .yaw_rad = lp.heading_rad + hdg * kDeg};
            if (base.stack_lanes_from_road) {
              // the road's markings where the bird's-eye view starts, as the closed loop hands
              // them to the stack (a parking zone's dashed edge)
              const StackLaneGeometry here = stack_lane_geometry(road, s + pc.lanes.preprocess.birds_eye.x_min_m);
              for (auto& pl : pipelines)
                if (!(pl->lane_geometry() == here)) pl->set_lane_geometry(here);
            }
            const cv::Mat image = renderer.render(pose, frame);
            const Polyline tl = marking_in_vehicle(road, lane + 1, s, pose);
            const Polyline tr = marking_in_vehicle(road, lane, s, pose);
            MarkingTruth left_truth, right_truth;  // sampled once per frame (first tracker)
            std::vector<MarkingTruth> all_truth;   // every marking of the road, right to left
            const Polyline tc = marking_in_vehicle(road, -1, s, pose);
            for (std::size_t k = 0; k < pipelines.size(); ++k) {
              stack::LanePipeline& lp_k = *pipelines[k];
              const stack::LaneResult& res = lp_k.process(image);
              const stack::BirdsEye& be = lp_k.preprocessor().birds_eye();
              if (!have_lookaheads) {
                const double x0 = be.x_bottom_m(), x1 = be.x_of_row(0);
                for (double f : cfg.lookahead_fractions) result.lookaheads_m.push_back(x0 + f * (x1 - x0));
                have_lookaheads = true;
              }
              LaneEvalRow row;
              row.frame = frame;
              row.layout = layout_name;
              row.feature = feature;
              row.appearance = appearance;
              row.tracker = cfg.trackers[k];
              row.radius_m = g.radius;
              row.turn = g.turn;
              row.position = pos;
              row.lighting = lighting;
              row.lateral_m = lat;
              row.heading_deg = hdg;
              const stack::LaneEstimate& est = res.estimate;
              row.quality = est.quality;
              if (k == 0) {
                // the ground the camera sees: not what the bonnet hides (the rows the stack masks)
                const cv::Mat& seen = rc.scene.bonnet.enabled ? bonnet_seen(lp_k) : lp_k.preprocessor().valid_mask();
                left_truth = sample_truth(tl, be, seen, result.lookaheads_m, cfg);
                right_truth = sample_truth(tr, be, seen, result.lookaheads_m, cfg);
                for (int i = 0; i <= road.layout().lane_count; ++i)
                  all_truth.push_back(sample_truth(marking_in_vehicle(road, i, s, pose), be,
                                                   seen, result.lookaheads_m, cfg));
              }
              row.left = score_lane(est.left, left_truth, cfg);
              row.right = score_lane(est.right, right_truth, cfg);
              const double stack_width = lp_k.config().fit.lane_width_m;
              row.left.marking = followed_marking(est.left, stack_width, all_truth, lane, cfg);
              row.right.marking = followed_marking(est.right, stack_width, all_truth, lane, cfg);
              // distance and angle where the pipeline reads them
              row.measure_x_m = pc.measure_at_x_m >= 0 ? pc.measure_at_x_m : be.x_bottom_m();
              double yc = 0;
              Eigen::Vector2d dir;
              if (tc.at(row.measure_x_m, &yc, &dir)) {
                row.distance_truth_m = -yc;
                row.angle_truth_rad = -std::atan2(dir.y(), dir.x());
              } else {
                row.distance_truth_m = row.angle_truth_rad = kNaN;
              }
              row.estimate_valid = est.valid;
              if (est.valid) {
                row.distance_est_m = -est.path.y(row.measure_x_m);
                row.angle_est_rad = -std::atan(est.path.slope(row.measure_x_m));
              }
              if (std::find(cfg.picture_frames.begin(), cfg.picture_frames.end(), frame) != cfg.picture_frames.end()) {
                // the camera with the overlay above the bird's-eye view, one picture per tracker
                const cv::Mat overlay = stack::draw_camera_overlay(image, lp_k);
                cv::Mat be_view = stack::draw_birds_eye_debug(lp_k);
                const double k_scale = double(overlay.cols) / be_view.cols;
                cv::resize(be_view, be_view, {}, std::min(k_scale, 2.0), std::min(k_scale, 2.0), cv::INTER_NEAREST);
                cv::Mat pic(overlay.rows + be_view.rows, std::max(overlay.cols, be_view.cols), CV_8UC3, cv::Scalar(255, 255, 255));
                overlay.copyTo(pic(cv::Rect(0, 0, overlay.cols, overlay.rows)));
                be_view.copyTo(pic(cv::Rect(0, overlay.rows, be_view.cols, be_view.rows)));
                result.pictures.emplace_back("frame_" + std::to_string(frame) + "_" + tracker_name(cfg.trackers[k]) + ".png",
                                             pic);
              }
              result.rows.push_back(std::move(row));
            }
            ++frame;
            if (progress) progress(frame, total);
          }
        }
      }
    }
    }
    }
  }
  }
  return result;
}

cv::Mat tracker_comparison(const Scenario& base, const LaneEvalConfig& cfg, double radius_m, int turn,
                           CurvePosition position) {
  double curve_start = 0;
  const tracks::Road road = eval_road(radius_m, turn, cfg, &curve_start);
  render::RendererConfig rc = renderer_config(base);
  rc.lighting = render::lighting_preset("nominal");
  render::Renderer renderer(rc, road, {});
  const double s = camera_station(radius_m, position, curve_start, cfg);
  const tracks::Pose2 lp = road.lane_pose_at(s);
  const cv::Mat frame = renderer.render({.x_m = lp.position_m.x(), .y_m = lp.position_m.y(), .yaw_rad = lp.heading_rad}, 0);
  const stack::PipelineConfig pc = pipeline_config(base);
  std::vector<cv::Mat> panels{frame.clone()};
  std::vector<std::string> labels{"camera"};
  for (stack::TrackerKind k : cfg.trackers) {
    stack::LanePipelineConfig lc = pc.lanes;
    lc.tracker = k;
    stack::LanePipeline pipeline(lc);
    pipeline.process(frame);
    panels.push_back(stack::draw_birds_eye_debug(pipeline, stack::DebugViewConfig{.draw_legend = false}));
    labels.emplace_back(tracker_name(k));
  }
  const int h = frame.rows;
  std::vector<cv::Mat> scaled;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    cv::Mat m = panels[i];
    if (m.empty()) m = cv::Mat(h, h, CV_8UC3, cv::Scalar(40, 40, 40));
    if (m.rows != h) cv::resize(m, m, {}, double(h) / m.rows, double(h) / m.rows, cv::INTER_NEAREST);
    cv::copyMakeBorder(m, m, 34, 0, 0, 6, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
    cv::putText(m, labels[i], {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.75, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    scaled.push_back(m);
  }
  cv::Mat out;
  cv::hconcat(scaled, out);
  std::ostringstream title;
  title << (radius_m > 0 ? std::string(turn_name(turn)) + " turn, radius " + num(radius_m, 3) + " m, " + to_string(position)
                         : std::string("straight"));
  cv::copyMakeBorder(out, out, 34, 0, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
  cv::putText(out, title.str(), {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.75, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  // one legend for the panels (stack::palette, as in every debug view)
  namespace pal = stack::palette;
  const std::vector<stack::LegendEntry> legend{
      {pal::kLeft, "left lane: pixels and fit"}, {pal::kRight, "right lane: pixels and fit"},
      {pal::kPath, "ideal path", true},          {pal::kSquare, "ribbon: capture square; sliding window: window; dbscan: cluster step", true},
      {pal::kRibbon, "ribbon outline", true},    {pal::kUnassigned, "binarized, no lane"},
      {pal::kSeenGround, "ground the camera sees"}};
  cv::vconcat(out, stack::legend_strip(out.cols, legend, 0.5), out);
  return out;
}


std::string lanes_csv(const LaneEvalResult& r) {
  std::ostringstream os;
  os << "frame,tracker,radius_m,turn,position,lighting,lateral_m,heading_deg,quality";
  for (const char* side : {"left", "right"}) {
    os << "," << side << "_visible," << side << "_found," << side << "_correct";
    for (double x : r.lookaheads_m) os << "," << side << "_err_at_" << num(x, 3) << "m";
    os << "," << side << "_points," << side << "_hits," << side << "_continuity," << side << "_lanes_shifted";
    os << "," << side << "_marking";
  }
  os << ",measure_x_m,estimate_valid,distance_truth_m,distance_est_m,angle_truth_rad,angle_est_rad,layout,feature,appearance\n";
  for (const LaneEvalRow& w : r.rows) {
    os << w.frame << "," << tracker_name(w.tracker) << "," << num(w.radius_m) << "," << turn_name(w.turn) << ","
       << to_string(w.position) << "," << w.lighting << "," << num(w.lateral_m) << "," << num(w.heading_deg) << ","
       << stack::to_string(w.quality);
    for (const LaneEvalLane* l : {&w.left, &w.right}) {
      os << "," << int(l->visible) << "," << int(l->found) << "," << int(l->correct);
      for (double e : l->error_m) os << "," << num(e);
      os << "," << l->points << "," << l->hits << "," << (l->found ? num(l->continuity, 3) : "") << ","
         << (l->found ? std::to_string(l->lanes_shifted) : "");
      os << "," << (l->marking == LaneEvalLane::kNotFound ? std::string()
                    : l->marking == LaneEvalLane::kNoMarking ? std::string("none")
                                                             : std::to_string(l->marking));
    }
    os << "," << num(w.measure_x_m) << "," << int(w.estimate_valid) << "," << num(w.distance_truth_m) << ","
       << (w.estimate_valid ? num(w.distance_est_m) : "") << "," << num(w.angle_truth_rad) << ","
       << (w.estimate_valid ? num(w.angle_est_rad) : "") << "," << w.layout << "," << w.feature << "," << w.appearance << "\n";
  }
  return os.str();
}

namespace {

std::string level_of(const LaneEvalRow& w, const std::string& factor) {
  if (factor == "all") return "all";
  if (factor == "layout") return w.layout;
  if (factor == "feature") return w.feature;
  if (factor == "appearance") return w.appearance;
  if (factor == "radius") return w.radius_m > 0 ? std::string(w.turn > 0 ? "L " : "R ") + num(w.radius_m) : "straight";
  if (factor == "lighting") return w.lighting;
  if (factor == "lateral") return num(w.lateral_m);
  if (factor == "heading") return num(w.heading_deg);
  if (factor == "position") return w.radius_m > 0 ? to_string(w.position) : "straight";
  if (factor == "turn") return turn_name(w.turn);
  throw std::invalid_argument("summarize: unknown factor '" + factor + "'");
}

}  // namespace

std::vector<LaneEvalSummary> summarize(const LaneEvalResult& r, const std::string& factor) {
  struct Acc {
    int frames = 0, lv = 0, lc = 0, rv = 0, rc = 0, found = 0, wrong = 0, valid = 0, nd = 0, na = 0, bv = 0, bc = 0;
    long points = 0, hits = 0;
    std::vector<double> sum_abs, sum_sq, max_abs, sum_sq_ok;
    std::vector<int> n, n_ok;
    double sd = 0, sa = 0, sd_ok = 0, sa_ok = 0;
    int nd_ok = 0;
  };
  std::vector<std::pair<std::string, std::string>> order;  // (tracker, level) in first-seen order
  std::map<std::pair<std::string, std::string>, Acc> acc;
  const std::size_t nl = r.lookaheads_m.size();
  for (const LaneEvalRow& w : r.rows) {
    const auto key = std::make_pair(std::string(tracker_name(w.tracker)), level_of(w, factor));
    auto it = acc.find(key);
    if (it == acc.end()) {
      order.push_back(key);
      Acc a;
      a.sum_abs.assign(nl, 0);
      a.sum_sq.assign(nl, 0);
      a.max_abs.assign(nl, 0);
      a.n.assign(nl, 0);
      a.sum_sq_ok.assign(nl, 0);
      a.n_ok.assign(nl, 0);
      it = acc.emplace(key, a).first;
    }
    Acc& a = it->second;
    ++a.frames;
    a.lv += w.left.visible;
    a.lc += w.left.visible && w.left.correct;
    a.rv += w.right.visible;
    a.rc += w.right.visible && w.right.correct;
    a.bv += w.left.visible && w.right.visible;
    a.bc += w.left.visible && w.right.visible && w.left.correct && w.right.correct;
    for (const LaneEvalLane* l : {&w.left, &w.right}) {
      a.found += l->found;
      a.wrong += l->found && !l->correct;
      a.points += l->points;
      a.hits += l->hits;
      for (std::size_t i = 0; i < nl && i < l->error_m.size(); ++i) {
        const double e = l->error_m[i];
        if (std::isnan(e)) continue;
        a.sum_abs[i] += std::abs(e);
        a.sum_sq[i] += e * e;
        a.max_abs[i] = std::max(a.max_abs[i], std::abs(e));
        ++a.n[i];
        if (l->correct) {
          a.sum_sq_ok[i] += e * e;
          ++a.n_ok[i];
        }
      }
    }
    if (w.estimate_valid) {
      ++a.valid;
      if (!std::isnan(w.distance_truth_m)) {
        const double d = w.distance_est_m - w.distance_truth_m, g = w.angle_est_rad - w.angle_truth_rad;
        a.sd += d * d;
        a.sa += g * g;
        ++a.nd;
        if ((!w.left.found || w.left.correct) && (!w.right.found || w.right.correct)) {
          a.sd_ok += d * d;
          a.sa_ok += g * g;
          ++a.nd_ok;
        }
      }
    }
  }
  std::vector<LaneEvalSummary> out;
  // trackers in their configured order, levels in first-seen order
  std::vector<std::string> trackers;
  for (const auto& k : order)
    if (std::find(trackers.begin(), trackers.end(), k.first) == trackers.end()) trackers.push_back(k.first);
  for (const auto& t : trackers)
    for (const auto& k : order) {
      if (k.first != t) continue;
      const Acc& a = acc.at(k);
      LaneEvalSummary s;
      s.tracker = k.first;
      s.factor = factor;
      s.level = k.second;
      s.frames = a.frames;
      s.left_detection = a.lv ? double(a.lc) / a.lv : kNaN;
      s.right_detection = a.rv ? double(a.rc) / a.rv : kNaN;
      s.false_lanes = a.found ? double(a.wrong) / a.found : 0.0;
      for (std::size_t i = 0; i < nl; ++i) {
        s.mean_abs_m.push_back(a.n[i] ? a.sum_abs[i] / a.n[i] : kNaN);
        s.rms_m.push_back(a.n[i] ? std::sqrt(a.sum_sq[i] / a.n[i]) : kNaN);
        s.max_abs_m.push_back(a.n[i] ? a.max_abs[i] : kNaN);
        s.rms_correct_m.push_back(a.n_ok[i] ? std::sqrt(a.sum_sq_ok[i] / a.n_ok[i]) : kNaN);
      }
      s.distance_rms_m = a.nd ? std::sqrt(a.sd / a.nd) : kNaN;
      s.angle_rms_rad = a.nd ? std::sqrt(a.sa / a.nd) : kNaN;
      s.distance_rms_correct_m = a.nd_ok ? std::sqrt(a.sd_ok / a.nd_ok) : kNaN;
      s.angle_rms_correct_rad = a.nd_ok ? std::sqrt(a.sa_ok / a.nd_ok) : kNaN;
      s.valid = a.frames ? double(a.valid) / a.frames : 0.0;
      s.hit_rate = a.points ? double(a.hits) / double(a.points) : kNaN;
      s.both_found = a.bv ? double(a.bc) / a.bv : kNaN;
      out.push_back(std::move(s));
    }
  return out;
}

std::string summary_csv(const std::vector<LaneEvalSummary>& rows, const std::vector<double>& la) {
  std::ostringstream os;
  os << "tracker,factor,level,frames,left_detection,right_detection,false_lanes";
  for (double x : la) os << ",mean_abs_cm_at_" << num(x, 3) << "m,rms_cm_at_" << num(x, 3) << "m,max_abs_cm_at_" << num(x, 3) << "m";
  for (double x : la) os << ",rms_correct_cm_at_" << num(x, 3) << "m";
  os << ",distance_rms_cm,angle_rms_deg,distance_rms_correct_cm,angle_rms_correct_deg,valid,hit_rate,both_found\n";
  for (const auto& s : rows) {
    os << s.tracker << "," << s.factor << "," << s.level << "," << s.frames << "," << num(s.left_detection, 4) << ","
       << num(s.right_detection, 4) << "," << num(s.false_lanes, 4);
    for (std::size_t i = 0; i < la.size(); ++i)
      os << "," << num(100 * s.mean_abs_m[i], 4) << "," << num(100 * s.rms_m[i], 4) << "," << num(100 * s.max_abs_m[i], 4);
    for (std::size_t i = 0; i < la.size(); ++i) os << "," << num(100 * s.rms_correct_m[i], 4);
    os << "," << num(100 * s.distance_rms_m, 4) << "," << num(s.angle_rms_rad / kDeg, 4) << ","
       << num(100 * s.distance_rms_correct_m, 4) << "," << num(s.angle_rms_correct_rad / kDeg, 4) << "," << num(s.valid, 4)
       << "," << num(s.hit_rate, 4) << "," << num(s.both_found, 4) << "\n";
  }
  return os.str();
}

std::string summary_markdown(const std::vector<LaneEvalSummary>& rows, const std::vector<double>& la) {
  std::ostringstream os;
  auto fixed = [](double v, int d) {
    if (std::isnan(v)) return std::string("-");
    std::ostringstream o;
    o << std::fixed << std::setprecision(d) << v;
    return o.str();
  };
  const std::string factor = rows.empty() ? "" : rows.front().factor;
  os << "| tracker | " << factor << " | frames | left det. | right det. | false lanes |";
  // look-aheads as the CSV columns name them (3 decimals); "correct" = the marking / lane it should be
  for (double x : la) os << " RMS @" << num(x, 3) << " m (cm) |";
  os << " max @" << (la.empty() ? "" : num(la.front(), 3)) << " m (cm) | RMS @" << (la.empty() ? "" : num(la.front(), 3))
     << " m, correct markings (cm) | distance RMS (cm) | angle RMS (deg) | distance / angle RMS, correct lanes (cm / deg) | hit rate | both found |\n|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < la.size(); ++i) os << "---|";
  os << "---|---|---|---|---|---|---|\n";
  for (const auto& s : rows) {
    os << "| " << s.tracker << " | " << s.level << " | " << s.frames << " | " << fixed(100 * s.left_detection, 1) << " % | "
       << fixed(100 * s.right_detection, 1) << " % | " << fixed(100 * s.false_lanes, 1) << " % |";
    for (std::size_t i = 0; i < la.size(); ++i) os << " " << fixed(100 * s.rms_m[i], 2) << " |";
    os << " " << (s.max_abs_m.empty() ? "-" : fixed(100 * s.max_abs_m[0], 2)) << " | "
       << (s.rms_correct_m.empty() ? "-" : fixed(100 * s.rms_correct_m[0], 2)) << " | " << fixed(100 * s.distance_rms_m, 2)
       << " | " << fixed(s.angle_rms_rad / kDeg, 2) << " | " << fixed(100 * s.distance_rms_correct_m, 2) << " / "
       << fixed(s.angle_rms_correct_rad / kDeg, 2) << " | " << fixed(100 * s.hit_rate, 1) << " % | " << fixed(100 * s.both_found, 1) << " % |\n";
  }
  return os.str();
}

namespace {

// one CSV per factor for the chart: level, then per tracker hit rate, near RMS (cm), detection
void write_factor_csv(const std::vector<LaneEvalSummary>& rows, const std::filesystem::path& file,
                      std::vector<std::string>* trackers_out) {
  std::vector<std::string> levels, trackers;
  for (const auto& s : rows) {
    if (std::find(levels.begin(), levels.end(), s.level) == levels.end()) levels.push_back(s.level);
    if (std::find(trackers.begin(), trackers.end(), s.tracker) == trackers.end()) trackers.push_back(s.tracker);
  }
  std::ostringstream os;
  os << "level";
  for (const auto& t : trackers) os << "," << t << "_hit_pct," << t << "_rms_near_correct_cm," << t << "_detection_pct";
  os << "\n";
  for (const auto& l : levels) {
    os << l;
    for (const auto& t : trackers) {
      const auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& s) { return s.level == l && s.tracker == t; });
      if (it == rows.end()) {
        os << ",,,";
        continue;
      }
      const double det = 0.5 * (it->left_detection + it->right_detection);
      os << "," << num(100 * it->hit_rate, 4) << "," << num(it->rms_correct_m.empty() ? kNaN : 100 * it->rms_correct_m[0], 4) << ","
         << num(100 * det, 4);
    }
    os << "\n";
  }
  tracks::write_file_atomic(file, os.str());
  *trackers_out = trackers;
}

}  // namespace

std::vector<std::filesystem::path> write_lane_eval(const LaneEvalResult& result, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> files;
  auto put = [&](const std::string& name, const std::string& text) {
    tracks::write_file_atomic(dir / name, text);
    files.push_back(dir / name);
  };
  put("lanes.csv", lanes_csv(result));
  std::string all_csv, md;
  const char* factors[] = {"all", "layout", "feature", "appearance", "radius", "turn", "position", "lighting", "lateral", "heading"};
  std::vector<std::string> trackers;
  for (const char* f : factors) {
    const auto rows = summarize(result, f);
    std::string csv = summary_csv(rows, result.lookaheads_m);
    if (!all_csv.empty()) csv = csv.substr(csv.find('\n') + 1);  // one header
    all_csv += csv;
    md += std::string("### By ") + f + "\n\n" + summary_markdown(rows, result.lookaheads_m) + "\n";
    if (std::string(f) != "all") {
      write_factor_csv(rows, dir / (std::string("by_") + f + ".csv"), &trackers);
      files.push_back(dir / (std::string("by_") + f + ".csv"));
    }
  }
  put("summary.csv", all_csv);
  if (!result.notes.empty()) {
    std::string head = "Left out:\n\n";
    for (const auto& n : result.notes) head += "- " + n + "\n";
    md = head + "\n" + md;
  }
  put("summary.md", md);
  if (!result.pictures.empty()) std::filesystem::create_directories(dir / "frames");
  for (const auto& [name, image] : result.pictures) {
    std::vector<uchar> bytes;
    cv::imencode(".png", image, bytes);
    tracks::write_file_atomic(dir / "frames" / name, std::string(bytes.begin(), bytes.end()));
    files.push_back(dir / "frames" / name);
  }

  // the chart: hit rate and near lateral RMS by radius, hit rate by lighting, heading, layout and feature
  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  std::ostringstream gp;
  gp << "# lane-tracker accuracy (aurigasim eval lanes); regenerate: gnuplot lanes.gp (in this folder)\n"
     << "set terminal pngcairo size 1400,1300 enhanced font 'Sans,11'\n"
     << "if (!exists(\"outfile\")) outfile = 'lanes.png'\nset output outfile\n"
     << "set datafile separator ','\nset datafile missing ''\nset key top right noenhanced\nset grid ytics\nset xtics noenhanced\n"
     << "set style data linespoints\nset offsets 0.3, 0.3, 0, 0\n"
     << "set multiplot layout 3,2 title 'Lane trackers against rendered ground truth' font ',14'\n";
  auto panel = [&](const char* file, const char* xlabel, const char* ylabel, int column_offset, const char* title,
                   const char* yrange) {
    gp << "set title '" << title << "'\nset xlabel '" << xlabel << "'\nset ylabel '" << ylabel << "'\nset yrange " << yrange
       << "\nplot ";
    for (std::size_t t = 0; t < trackers.size(); ++t) {
      gp << (t ? ", \\\n     " : "") << "'" << file << "' every ::1 using 0:" << (2 + 3 * t + column_offset)
         << ":xtic(1) title '" << trackers[t] << "' lw 2 pt 7 lc rgb '" << colours[t % 4] << "'";
    }
    gp << "\n";
  };
  panel("by_radius.csv", "curve radius (m)", "truth points hit (%)", 0, "TuSimple-style hit rate by radius", "[0:105]");
  panel("by_radius.csv", "curve radius (m)", "lateral error RMS at the nearest look-ahead (cm)", 1,
        "Error of the fitted lanes that are the right markings", "[0:*]");
  panel("by_lighting.csv", "lighting", "truth points hit (%)", 0, "Hit rate by lighting", "[0:105]");
  panel("by_heading.csv", "heading relative to the road (deg)", "truth points hit (%)", 0, "Hit rate by heading", "[0:105]");
  panel("by_layout.csv", "lane layout", "truth points hit (%)", 0, "Hit rate by lane layout", "[0:105]");
  panel("by_feature.csv", "paint that is not a lane marking (on the straight)", "truth points hit (%)", 0,
        "Hit rate by road feature", "[0:105]");
  gp << "unset multiplot\n";
  put("lanes.gp", gp.str());
  run_gnuplot(dir / "lanes.gp", dir / "lanes.png");
  files.push_back(dir / "lanes.png");
  return files;
}

}  // namespace auriga::sim
