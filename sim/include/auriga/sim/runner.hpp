// The closed loop: one scenario, deterministic.
//
// Every physics tick:   Bullet step, actuators, sensors (sim::VehicleSim)
// sensor deliveries:    IMU / encoder / range samples -> stack::Pipeline
// camera deliveries:    render::Renderer draws the pose at capture -> Pipeline::on_camera
// every control tick:   Pipeline::step -> Command -> the actuators; one TickRecord of truth
//                       beside the stack's telemetry
//
// Nothing here reads a clock except the stage timings, which go to Metrics::timing only.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/eval_signs.hpp"
#include "auriga/sim/parking.hpp"
#include "auriga/sim/recorder.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/stack/pipeline.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// Stage timings, seconds of wall clock.
struct StageTimes {
  double physics_s = 0.0;
  double render_s = 0.0;
  double perception_s = 0.0;
  double control_s = 0.0;
  double recording_s = 0.0;
  double signs_s = 0.0;        // sign detection (inside perception_s)
};

/// A closed-loop run in progress. Tests drive it step by step; `run_scenario` drives it to the end.
class Runner {
 public:
  /// `base_dir` resolves relative files named by the scenario (a road file).
  explicit Runner(const Scenario& scenario, const std::filesystem::path& base_dir = {});
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// Advances the loop by `seconds` of simulated time (whole physics ticks).
  void run_for(double seconds);
  /// Runs to the scenario's duration.
  void run_to_end();
  double t() const;
  bool finished() const;

  /// Called with each delivered camera frame (after the stack saw it), for videos and tests.
  using FrameHook = std::function<void(double stamp_s, const cv::Mat& frame, const stack::Pipeline& stack)>;
  void on_frame(FrameHook hook) { frame_hook_ = std::move(hook); }
  /// Replaces every rendered frame by `frame` from time t on (a dark or broken camera).
  void override_camera_from(double t_s, cv::Mat frame);

  const Scenario& scenario() const { return scenario_; }
  const tracks::Road& road() const { return road_; }
  const std::vector<tracks::Prop>& props() const { return props_; }
  const std::vector<TickRecord>& records() const { return records_; }
  /// The stack's events (decisions, phase changes) in the order they were published.
  const std::vector<EventRecord>& events() const { return events_; }
  const stack::Pipeline& stack() const { return *pipeline_; }
  const VehicleSim& vehicle_sim() const { return *sim_; }
  const StageTimes& times() const { return times_; }
  /// Per control tick: the signs in view ahead and what the stack observed (for sign events).
  const std::vector<SignTick>& sign_ticks() const { return sign_ticks_; }
  /// Per control tick and pedestrian: its ground-truth pose (actors.csv).
  const std::vector<ActorRecord>& actor_records() const { return actor_records_; }
  /// The parking judge (null when stack.parking is off).
  const ParkingJudge* parking() const { return parking_.get(); }
  /// Metrics of the record so far (timing included).
  Metrics metrics() const;

 private:
  void tick();
  void record();
  /// Appends an event of this control period (';'-separated in the record).
  void add_event(const std::string& event);
  /// Signs and lights in the camera's view ahead up to SignEventConfig::attribution_max_m, nearest
  /// first (class at time t).
  std::vector<SignTickTruth> signs_in_view(double t) const;

  Scenario scenario_;
  tracks::Road road_;
  std::vector<tracks::Prop> props_;
  std::unique_ptr<VehicleSim> sim_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<stack::Pipeline> pipeline_;
  std::unique_ptr<ParkingJudge> parking_;
  std::int64_t control_period_ticks_ = 1;
  std::int64_t end_tick_ = 0;
  std::uint64_t frame_index_ = 0;
  stack::Command command_;
  std::vector<TickRecord> records_;
  std::vector<EventRecord> events_;
  std::string pending_events_;
  std::vector<stack::SignObservation> pending_signs_;
  std::vector<SignTick> sign_ticks_;
  std::vector<render::PedestrianFigure> figures_;  // one per pedestrian, in the renderer's scene
  std::vector<ActorRecord> actor_records_;
  std::vector<char> on_crosswalk_;                 // per pedestrian, at the last control tick
  double half_fov_rad_ = 0.0;           // the camera's horizontal half field of view (signs in view)
  // the stack's lane geometry follows the road's layout where the car looks (highway sections)
  bool follow_layout_ = false;
  std::optional<double> layout_station_;
  stack::LaneGeometry lane_geometry_;
  double station_unwrapped_ = 0.0;
  double last_station_ = 0.0;
  bool have_station_ = false;
  FrameHook frame_hook_;
  std::optional<std::pair<double, cv::Mat>> camera_override_;
  cv::Mat last_frame_;  // the last delivered image (a frozen-frame fault repeats it)
  StageTimes times_;
  std::chrono::steady_clock::time_point wall_start_;
};

/// Options of a whole run.
struct RunOptions {
  std::filesystem::path out_dir;           // outputs go here; empty = nothing written
  std::filesystem::path base_dir;          // resolves relative files named by the scenario
  bool progress = false;                   // a progress line on stderr (a terminal)
  std::optional<bool> video;               // overrides scenario.outputs.video
};

struct RunResult {
  Metrics metrics;
  std::vector<TickRecord> records;
  std::vector<ActorRecord> actor_records;  // empty without pedestrians
  std::vector<EventRecord> events;   // the stack's events (events.csv)
  std::filesystem::path out_dir;
};

/// Runs a scenario to its end and writes the outputs of ARCHITECTURE.md into out_dir:
/// scenario.yaml, timeseries.csv, events.csv, metrics.json, midline_error.png (+ .gp), track.png,
/// actors.csv with pedestrians, and optionally camera.mp4. Every file appears atomically.
RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

/// The paper's Fig. 8 figure: distance from the midline of several runs over time, with the
/// curves and straights of the first run shaded. Writes `png` and its .gp script.
void write_midline_figure(const std::vector<std::pair<std::string, std::filesystem::path>>& runs,
                          const std::vector<TickRecord>& shading_from, const std::filesystem::path& png,
                          const std::string& title);

}  // namespace auriga::sim
