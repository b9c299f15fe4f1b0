// The lane-perception accuracy harness (`aurigasim eval lanes`): frames rendered with ground
// truth over a grid of conditions (curve radius and direction, where on the curve, lighting,
// lateral offset, heading), each run through every tracker of the stack's lane pipeline, each
// fit compared with the true markings in the vehicle frame.
//
// Per frame and tracker: whether each lane of the driving lane was found and is the right
// marking; the lateral error of each fitted lane at three look-ahead distances; the error of the
// distance and angle the controller would get; a TuSimple-style point hit rate (truth points
// every 2 cm of forward distance across the bird's-eye view, on the ground the camera sees, a
// hit when the fit covers that distance and lies within `hit_threshold_m` of the truth).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/sim/scenario.hpp"
#include "auriga/stack/lane.hpp"

namespace auriga::sim {

/// Where the camera is on a curve.
enum class CurvePosition {
  Entry,   // `entry_before_m` before the curve starts: straight near, curve far
  Inside   // `inside_after_m` into the curve
};
const char* to_string(CurvePosition p);

/// A lane layout of the harness: the road's lanes and the paint's colour.
struct EvalLayout {
  std::string name;
  tracks::LaneLayout layout;
  std::array<double, 3> paint_rgb = {0.85, 0.85, 0.85};   // linear RGB (render::SceneConfig::marking_rgb)
};
/// The named layouts: "bfmc" (two 0.35 m lanes, 2 cm lines, 4.5/4.5 cm dashes), "single" (one
/// lane between two solid lines), "highway" (0.37 m, 4 cm lines, 9/9 cm dashes), "three_lanes"
/// (the middle of three, both its markings dashed), "lanes_030", "lanes_045" (BFMC with 0.30 /
/// 0.45 m lanes), "bfmc_yellow" (BFMC in yellow paint). Throws std::invalid_argument listing them.
EvalLayout eval_layout(const std::string& name);
std::vector<std::string> eval_layout_names();

/// The road's look in the harness (render::SceneConfig::asphalt, shadows, bonnet; issue 17):
/// "plain" (the clean black mat), "asphalt" (a grey seeded asphalt texture), "worn" (faded,
/// chipped paint), "shadows" (seeded casters beside the road and their shadows), "bonnet" (a
/// car bonnet at the bottom of the view), "all" (every one of them). Throws
/// std::invalid_argument listing the names.
void apply_eval_appearance(const std::string& name, render::SceneConfig& scene);
std::vector<std::string> eval_appearance_names();
/// The first camera row (fraction of the image height, for stack::StructureConfig::
/// ignore_rows_from) a user masks for the bonnet of `render`: the row of the bonnet's highest
/// point in the image (its front edge on the car's centre line, projected as a user reads it
/// off a still frame), less 3 px. 1 without a bonnet or when the bonnet is out of view.
double bonnet_ignore_rows_from(const render::RendererConfig& render);

struct LaneEvalConfig {
  /// Lane layouts (eval_layout names); the stack's lane geometry follows each (as a scenario's
  /// stack_lanes_from_road) unless the base scenario turns that off.
  std::vector<std::string> layouts = {"bfmc"};
  /// Paint on the road that is not a lane marking, in view on the straight (BFMC puts it on
  /// straights; curves are evaluated with "none" only): "none", "stop_line" (across the driving
  /// lane 0.9 m ahead), "crosswalk" (zebra stripes from 0.7 m ahead), "parking" (a row of two
  /// bays beside the right edge from 0.3 m ahead: end lines across, an outer line one bay depth
  /// out), "highway_start" (a highway section from 1.0 m ahead: 0.37 m lanes, 4 cm lines, 9/9 cm
  /// dashes beyond it). Throws in validate() naming the known ones.
  std::vector<std::string> features = {"none"};
  /// The road's look (apply_eval_appearance names). In "bonnet" and "all" rows the stack masks
  /// the bonnet as a user would: ignore_rows_from at the bonnet's image row
  /// (bonnet_ignore_rows_from), unless the base scenario already masks rows.
  std::vector<std::string> appearances = {"plain"};
  /// Radii (m) of the driving lane's centre (the path the car follows) on the curves; 0 = a
  /// straight road. Each curve is a turn of `turn_angle_deg` between straights. Turns the BFMC
  /// road cannot make (its inner edge would cross the turn's centre: left turns under ~0.7 m,
  /// where the driving lane is the outer one) are left out, and so are radii below the
  /// scenario vehicle's smallest turning radius (0.56 m for the AurigaBot: a lane no car
  /// drives), each with a note in the result.
  std::vector<double> radii_m = {0.6, 0.7, 0.8, 1.0, 1.5, 2.0, 0.0};
  bool left_turns = true;
  bool right_turns = true;
  double turn_angle_deg = 180.0;
  std::vector<CurvePosition> positions = {CurvePosition::Entry, CurvePosition::Inside};
  double entry_before_m = 0.3;
  double inside_after_m = 0.25;
  std::vector<std::string> lightings = {"nominal", "dim", "bright", "low_sun_glare", "coloured"};
  std::vector<double> laterals_m = {-0.10, -0.05, 0.0, 0.05, 0.10};   // left of the lane centre
  std::vector<double> headings_deg = {-15.0, -7.5, 0.0, 7.5, 15.0};   // left of the road
  std::vector<stack::TrackerKind> trackers = {stack::TrackerKind::Ribbon, stack::TrackerKind::SlidingWindow,
                                              stack::TrackerKind::Dbscan};
  /// Look-ahead distances as fractions of the bird's-eye view's forward span from its bottom row.
  std::vector<double> lookahead_fractions = {0.0, 1.0 / 3.0, 2.0 / 3.0};
  double hit_threshold_m = 0.025;     // TuSimple-style: a truth point is hit within this
  double correct_tolerance_m = 0.05;  // a found lane is the right marking: median error below this
  double point_step_m = 0.02;         // forward spacing of the truth points
  /// Frames (their `frame` numbers in lanes.csv) whose camera view with the lane overlay and
  /// bird's-eye debug view, per tracker, are kept in the result (to look at a failure).
  std::vector<std::uint64_t> picture_frames;
};

/// Throws std::invalid_argument naming the field.
void validate(const LaneEvalConfig& c);

/// One lane of one frame against its truth.
struct LaneEvalLane {
  bool visible = false;    // its truth has >= 5 points on the ground the camera sees inside the bird's-eye view
  bool found = false;      // the tracker fitted it
  bool correct = false;    // found, and its median error over its covered truth points is small
  std::vector<double> error_m;   // fit - truth at each look-ahead (NaN: no truth there or no fit)
  int points = 0;          // truth points
  int hits = 0;            // points hit
  double continuity = 0.0; // the fit's painted fraction of rows (stack::LanePolynomial)
  int lanes_shifted = 0;   // the fit is a road edge read a lane over (stack::LanePolynomial)
  /// Which painted marking the found fit follows (its lane shift undone): the road's marking
  /// index relative to the driving lane's right marking (0 right, 1 left, -1 the right
  /// neighbour's right marking, 2 the left neighbour's left one, ...), the one with the smallest
  /// median error within `correct_tolerance_m`; kNoMarking when the fit follows none of them
  /// (paint that is not a lane marking, or a fit across two markings), kNotFound when not found.
  int marking = kNotFound;
  static constexpr int kNotFound = -100;
  static constexpr int kNoMarking = -99;
};

/// One frame and one tracker.
struct LaneEvalRow {
  std::uint64_t frame = 0;
  std::string layout = "bfmc";
  std::string feature = "none";   // LaneEvalConfig::features
  std::string appearance = "plain";  // LaneEvalConfig::appearances
  stack::TrackerKind tracker = stack::TrackerKind::Ribbon;
  double radius_m = 0.0;   // 0 = straight
  int turn = 0;            // +1 left, -1 right, 0 straight
  CurvePosition position = CurvePosition::Inside;
  std::string lighting;
  double lateral_m = 0.0;
  double heading_deg = 0.0;
  stack::LaneQuality quality = stack::LaneQuality::NoLane;
  LaneEvalLane left, right;
  double measure_x_m = 0.0;         // where distance and angle are read (the pipeline's point)
  double distance_truth_m = 0.0, distance_est_m = 0.0;  // LaneEstimate convention (car left > 0)
  double angle_truth_rad = 0.0, angle_est_rad = 0.0;
  bool estimate_valid = false;
};

struct LaneEvalResult {
  std::vector<std::string> notes;     // conditions left out and why (in summary.md)
  /// The pictures of `picture_frames`: file name (frame_<N>_<tracker>.png) and image.
  std::vector<std::pair<std::string, cv::Mat>> pictures;
  std::vector<double> lookaheads_m;   // the look-ahead distances used
  std::vector<LaneEvalRow> rows;
};

/// Progress: frames done, frames in all.
using EvalProgress = std::function<void(std::size_t, std::size_t)>;

/// Renders and evaluates every condition with the scenario's camera, lighting noise, renderer
/// and stack lane configuration (its track and props are not used). Deterministic.
LaneEvalResult evaluate_lanes(const Scenario& base, const LaneEvalConfig& config, const EvalProgress& progress = {});

/// One row per frame and tracker (see LaneEvalRow), with a header.
std::string lanes_csv(const LaneEvalResult& result);

/// Aggregate over rows sharing one level of one factor.
struct LaneEvalSummary {
  std::string tracker, factor, level;
  int frames = 0;
  double left_detection = 0, right_detection = 0;  // correct / visible
  double false_lanes = 0;                           // found but wrong, per found lane
  std::vector<double> mean_abs_m, rms_m, max_abs_m; // lateral error per look-ahead, both lanes
  std::vector<double> rms_correct_m;                // lateral error per look-ahead, right markings only
  double distance_rms_m = 0, angle_rms_rad = 0;     // over frames with a valid estimate
  double distance_rms_correct_m = 0, angle_rms_correct_rad = 0;  // ... whose found lanes are all right
  double valid = 0;                                 // frames with a valid estimate
  double both_found = 0;                            // frames with both lanes right / frames with both visible
  double hit_rate = 0;                              // hits / truth points, both lanes
};

/// Summaries by tracker for `factor` in {"all", "layout", "feature", "appearance", "radius", "lighting",
/// "lateral", "heading", "position", "turn"}, levels in the order of the configuration.
std::vector<LaneEvalSummary> summarize(const LaneEvalResult& result, const std::string& factor);
std::string summary_csv(const std::vector<LaneEvalSummary>& rows, const std::vector<double>& lookaheads_m);
/// Markdown table of `rows` (for docs/results.md).
std::string summary_markdown(const std::vector<LaneEvalSummary>& rows, const std::vector<double>& lookaheads_m);

/// Writes lanes.csv, summary.csv, summary.md, by_<factor>.csv, lanes.png (+ lanes.gp) and the
/// pictures (frames/) into `dir`; returns the files written.
std::vector<std::filesystem::path> write_lane_eval(const LaneEvalResult& result, const std::filesystem::path& dir);

/// The paper's Fig. 7 as an image: for one condition (nominal lighting, on the lane centre,
/// heading along the road), the camera frame and the bird's-eye debug view of each tracker in
/// `config.trackers`, side by side, labelled.
cv::Mat tracker_comparison(const Scenario& base, const LaneEvalConfig& config, double radius_m, int turn,
                           CurvePosition position);

/// Whether the road (BFMC by default) can make a turn (+1 left, -1 right) of driving-lane radius `radius_m`.
bool eval_road_exists(double radius_m, int turn, const tracks::LaneLayout& layout = tracks::LaneLayout::bfmc());
/// Whether the scenario's vehicle can drive a driving lane of radius `radius_m` (0: straight).
bool eval_turn_feasible(const Scenario& base, double radius_m);

/// The road of one condition: a 2 m straight, a turn whose driving lane has radius `radius_m`
/// (angle as in the config), a 3 m straight; for radius 0 a straight. `curve_start_m` gets the
/// station where the turn starts. Throws std::invalid_argument for a turn the road cannot make.
tracks::Road eval_road(double radius_m, int turn, const LaneEvalConfig& config, double* curve_start_m,
                       const tracks::LaneLayout& layout = tracks::LaneLayout::bfmc());
/// The names LaneEvalConfig::features knows.
std::vector<std::string> eval_feature_names();
/// `road` with the paint of `feature` (LaneEvalConfig::features) placed for a camera at
/// station `camera_station_m`. Throws std::invalid_argument for an unknown name.
tracks::Road with_eval_feature(const tracks::Road& road, const std::string& feature, double camera_station_m);

}  // namespace auriga::sim
