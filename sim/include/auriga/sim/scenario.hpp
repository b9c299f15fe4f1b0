// A scenario: one file that holds a whole closed-loop run.
//
//   name, seed, duration_s          what and how long
//   track                           preset, generator + seed, or a road file
//   start                           station, lateral offset and heading on the road
//   sim                             physics rate, world, vehicle, actuators, sensors
//   camera, lighting, render        the rendered camera
//   stack                           the robot's software (tracker, controller, gains, failsafe)
//   props                           signs, boxes, traffic lights
//   actors                          stopped cars in the lane, pedestrians on a schedule
//   outputs                         what a run writes
//
// Loading goes through the field lists (archive.hpp): unknown keys, wrong types and values out
// of range are rejected with file:line:column, the key path and the rule; `--set key=value`
// overrides any key; the resolved scenario (every default filled in) saves and loads back to the
// same run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/actors.hpp"
#include "auriga/sim/archive.hpp"
#include "auriga/sim/rules.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/stack/pipeline.hpp"
#include "auriga/tracks/features.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// Where the road comes from: a preset, the generator, or a road file.
enum class TrackSource { Preset, Generated, File };

struct TrackSpec {
  TrackSource source = TrackSource::Preset;
  std::string preset = "paper_fig8";     // with source preset
  std::uint64_t seed = 1;                // with source generated
  tracks::GeneratorConfig generator;     // with source generated
  std::string file;                      // with source file: road YAML, relative to the scenario
  /// -, >= 1: a generated road keeps the lanes driven at this times the vehicle's smallest
  /// turning radius (sets generator.min_lane_radius_m unless the scenario sets it)
  double turn_radius_margin = 1.1;
  /// false: a road whose driving lane bends tighter than the vehicle can turn is an error at
  /// load; true: a warning (studies of the limit)
  bool allow_infeasible_turns = false;
  /// road features (parking zones, stop lines, crosswalks, highway sections), added to the
  /// road's own (a road file's `features`); checked against the road at load
  tracks::RoadFeatures features;
};
template <class Ar>
void fields(Ar& ar, TrackSpec& c) {
  ar.choice("source", c.source,
            {{"preset", TrackSource::Preset}, {"generated", TrackSource::Generated}, {"file", TrackSource::File}},
            "where the road comes from");
  ar("preset", c.preset, "preset name (oval, paper_fig8, sharp_turns)");
  ar("seed", c.seed, "", 0, 1.8e19, "generator seed");
  ar("generator", c.generator, "generator settings");
  ar("file", c.file, "road YAML file, relative to the scenario file");
  ar("turn_radius_margin", c.turn_radius_margin, "", 1.0, 10.0,
     "generated roads keep the lanes driven at this times the vehicle's smallest turning radius");
  ar("allow_infeasible_turns", c.allow_infeasible_turns, "", 0, 1,
     "a driving lane tighter than the vehicle can turn is a warning, not an error");
  ar("features", c.features, "road features placed by station (docs/tracks.md), added to the road's own");
}

/// Start pose on the road.
struct StartSpec {
  double station_m = 0.0;     // along the centerline (of the car's rear axle)
  double lateral_m = 0.0;     // from the driving lane's centre, left positive
  double heading_deg = 0.0;   // relative to the road heading, left positive
};
template <class Ar>
void fields(Ar& ar, StartSpec& c) {
  ar("station_m", c.station_m, "m", 0, 1e6, "start station of the rear axle");
  ar("lateral_m", c.lateral_m, "m", -2, 2, "start offset from the driving lane's centre, left +");
  ar("heading_deg", c.heading_deg, "deg", -90, 90, "start heading relative to the road, left +");
}

/// What a run writes besides scenario.yaml, timeseries.csv and metrics.json.
struct OutputSpec {
  bool plot = true;            // midline_error.png (+ .gp)
  bool track_png = true;       // track.png with the driven trajectory
  bool video = false;          // camera.mp4: camera view with the stack's overlay + bird's-eye view
  int video_every = 1;         // keep every n-th camera frame in the video
};
template <class Ar>
void fields(Ar& ar, OutputSpec& c) {
  ar("plot", c.plot, "", 0, 1, "write midline_error.png and its gnuplot script");
  ar("track_png", c.track_png, "", 0, 1, "write track.png with the driven trajectory");
  ar("video", c.video, "", 0, 1, "write camera.mp4 (camera view with overlay, bird's-eye view)");
  ar("video_every", c.video_every, "", 1, 1000, "keep every n-th camera frame in the video");
}

/// Lighting: a named preset, optionally followed by explicit settings.
struct LightingSpec {
  std::string preset = "nominal";   // nominal, dim, bright, low_sun_glare, coloured
  bool custom = false;              // true: use `settings` instead of the preset
  render::LightingConfig settings;  // with custom
};
template <class Ar>
void fields(Ar& ar, LightingSpec& c) {
  ar("preset", c.preset, "lighting preset (nominal, dim, bright, low_sun_glare, coloured)");
  ar("custom", c.custom, "", 0, 1, "use `settings` instead of the preset");
  ar("settings", c.settings, "explicit lighting (with custom: true)");
}

/// The whole run.
struct Scenario {
  std::string name = "scenario";
  std::uint64_t seed = 1;            // every random stream of the run derives from it
  double duration_s = 20.0;          // simulated time
  TrackSpec track;
  StartSpec start;
  VehicleSimConfig sim;              // physics rate, world, vehicle (servo, speed loop), sensors
  render::CameraConfig camera;       // the rendered camera (the stack is calibrated to it)
  LightingSpec lighting;
  render::SceneConfig scene;         // materials
  int msaa_samples = 0;              // renderer multisampling (paint is anti-aliased without it)
  render::ContextBackend gl_backend = render::ContextBackend::Default;  // off-screen GL of the renderer
  bool stack_camera_from_render = true;  // the stack's camera model = the rendered camera (ideal
                                         // calibration); false = use stack.lanes.preprocess.camera
  bool stack_lanes_from_road = true;  // the stack's lane width, marking width, dashed side and
                                      // marking pattern are the road's driving lane's, except keys
                                      // the scenario sets; inside a highway section the highway's
                                      // (when the scenario set none to other values)
  stack::PipelineConfig stack;
  std::vector<tracks::Prop> props;
  JudgeConfig judge;                 // how the traffic rules of the run are judged (sim/rules.hpp)
  ActorsSpec actors;
  OutputSpec outputs;
};
template <class Ar>
void fields(Ar& ar, Scenario& c) {
  ar("name", c.name, "run name (output folder name)");
  ar("seed", c.seed, "", 0, 1.8e19, "seed of every random stream of the run");
  ar("duration_s", c.duration_s, "s", 0.01, 86400, "simulated time");
  ar("track", c.track, "the road");
  ar("start", c.start, "start pose on the road");
  ar("sim", c.sim, "physics, vehicle, actuators and sensors");
  ar("camera", c.camera, "rendered camera: intrinsics, mount, distortion");
  ar("lighting", c.lighting, "lighting of the rendered scene");
  ar("scene", c.scene, "materials of the rendered scene");
  ar("msaa_samples", c.msaa_samples, "", 0, 16, "renderer multisampling samples");
  ar.choice("gl_backend", c.gl_backend,
            {{"default", render::ContextBackend::Default}, {"osmesa", render::ContextBackend::OSMesa},
             {"egl", render::ContextBackend::EGL}},
            "off-screen GL of the renderer (default: $AURIGA_GL if set, else osmesa; same bytes on llvmpipe)");
  ar("stack_camera_from_render", c.stack_camera_from_render, "", 0, 1,
     "calibrate the stack to the rendered camera (false: stack.lanes.preprocess.camera as given)");
  ar("stack_lanes_from_road", c.stack_lanes_from_road, "", 0, 1,
     "the stack's lane width, marking width, dashed side and marking pattern from the road, the highway's inside its sections (keys the scenario sets are kept)");
  ar("stack", c.stack, "the robot's software");
  ar("props", c.props, "static props (signs, boxes, traffic lights)");
  ar("judge", c.judge, "how the traffic rules are judged in metrics.json (stop lines and crosswalks placed from their signs)");
  ar("actors", c.actors, "stopped cars in the lane and pedestrians on a schedule");
  ar("outputs", c.outputs, "optional outputs");
}

/// The defaults a scenario starts from: the AurigaBot at 0.5 m/s on paper_fig8, camera at
/// 30 Hz (physics 600 Hz, so that every rate divides it), control 100 Hz.
Scenario default_scenario();

/// Loads a scenario file over default_scenario(), applies `overrides` ("key.path=value"),
/// then checks cross-field rules (rates divide the physics rate, ...). Throws ScenarioError.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
/// Same from text; `source` names it in messages, `base_dir` resolves relative file names.
Scenario load_scenario_text(const std::string& text, const std::string& source,
                            const std::vector<std::string>& overrides = {},
                            const std::filesystem::path& base_dir = {});
/// The fully resolved scenario as YAML (loads back to an identical Scenario).
std::string save_scenario(const Scenario& s);

/// Cross-field checks; throws ScenarioError naming the field and the rule.
/// Parking on but a sensor it needs missing from sim.sensors.range: the message ("" when fine).
std::string parking_sensor_message(const Scenario& s);
void validate(const Scenario& s);

/// m: the smallest radius the vehicle's rear axle can drive (wheelbase / tan(steering limit)).
double vehicle_min_turn_radius_m(const Scenario& s);
/// The road's driving lane against the vehicle: an empty string when the vehicle can drive
/// every bend of it, else the message naming the station and the radius.
std::string infeasible_turn_message(const Scenario& s, const tracks::Road& road);
/// The stack's lane geometry of the road's driving lane: base_points/fit.lane_width_m (centre
/// to centre of its markings), base_points.marking_width_m (their mean width), fit.dashed_marking
/// (the one of its markings that is dashed, none when both or neither are), fit.road_markings
/// and fit.driving_lane (every marking's style, right to left, and the lane driven in).
using StackLaneGeometry = stack::LaneGeometry;
StackLaneGeometry stack_lane_geometry(const tracks::LaneLayout& layout);
/// The same where the road is at station s: its layout there (a highway section), and in front
/// of a parking zone's bays the edge marking on the zone's side is dashed (the BFMC rulebook;
/// tracks::Road paints it so), which fit.road_markings says ('d' there).
StackLaneGeometry stack_lane_geometry(const tracks::Road& road, double station_m);

/// The road the scenario drives on. Relative road files resolve against `base_dir`.
tracks::Road build_road(const Scenario& s, const std::filesystem::path& base_dir = {});
/// Props with station placement resolved to world coordinates, followed by the props of the
/// road's features (parked cars, feature signs; ids from tracks::kFeaturePropIdBase on).
std::vector<tracks::Prop> place_props(const std::vector<tracks::Prop>& props, const tracks::Road& road);
/// The run's props: place_props of the scenario's, then its obstacles (actors.obstacles) as boxes.
std::vector<tracks::Prop> world_props(const Scenario& s, const tracks::Road& road);
/// The renderer's settings from the scenario.
render::RendererConfig renderer_config(const Scenario& s);
/// The stack's settings with the camera model taken from the renderer when asked to.
stack::PipelineConfig pipeline_config(const Scenario& s);

/// Markdown reference of every scenario key (docs/scenarios.md is checked against it).
std::string scenario_reference_markdown();

}  // namespace auriga::sim
