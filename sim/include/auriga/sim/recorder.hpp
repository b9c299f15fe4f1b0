// The run's record: one row per control tick, ground truth beside the stack's beliefs,
// and the metrics computed from it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace auriga::sim {

/// One control tick. Truth comes from the physics and tracks projection; estimates from
/// the stack's telemetry.
struct TickRecord {
  double t_s = 0.0;
  // truth
  double x_m = 0.0;                // vehicle origin, world frame
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double speed_mps = 0.0;
  double steer_rad = 0.0;          // actual front-wheel angle (after the servo)
  double station_m = 0.0;          // of the camera's ground point, along the road (unwrapped)
  double lateral_m = 0.0;          // distance from the midline (driving lane centre), left +
  double heading_error_rad = 0.0;  // vehicle yaw minus road heading, wrapped to (-pi, pi]
  double curvature_1pm = 0.0;      // road curvature at the station
  bool in_lane = true;             // every wheel inside the driving lane's markings
  // the stack's beliefs
  double est_distance_m = 0.0;     // stack's distance error (same sign convention as lateral_m)
  double est_heading_rad = 0.0;    // stack's fused heading error
  double est_vision_angle_rad = 0.0;  // latest vision angle error
  bool lane_valid = false;         // latest lane estimate valid
  double cmd_steer_rad = 0.0;
  double cmd_speed_mps = 0.0;
  std::string state;               // the stack's drive state ("waiting", "drive", "failsafe", "stopped")
  std::string behaviour;           // the behaviour layer's state ("cruise", "stop_hold", ...; "" when off)
  std::string parking_phase;       // the stack's parking phase ("idle", "search", ..., "parked", ...)
  std::string sign_truth;          // nearest sign or light in view ahead: "class:distance_m" ("" none)
  std::string signs_seen;          // the stack's sign observations published since the last tick:
                                   // "class:distance_m" ('|'-separated; distance "-" when unknown)
  std::string events;              // ';'-separated events of this tick ("departure", "contact:3", ...)
  // actors (their own file, actors.csv: the timeseries columns stay as they are)
  bool pedestrian_on_crosswalk = false;  // some pedestrian's footprint overlaps the painted road
  bool pedestrian_in_lane = false;       // some pedestrian's footprint overlaps the driving lane
};

/// One pedestrian at one control tick (actors.csv).
struct ActorRecord {
  double t_s = 0.0;
  int id = 0;
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;  // world footprint centre and facing
  double offset_m = 0.0;           // from the road centre, left positive
  bool walking = false;
  bool on_crosswalk = false;       // footprint overlaps the painted road
  bool in_driving_lane = false;    // footprint overlaps the driving lane
};

/// Deterministic CSV text of the actor records (header t_s,id,x_m,y_m,yaw_rad,offset_m,walking,
/// on_crosswalk,in_driving_lane).
std::string actors_csv(const std::vector<ActorRecord>& rows);

/// One contact of the run (metrics.json "contacts"), from sim::World's contact records.
struct ContactSummary {
  int id = 0;                      // the prop's or actor's id
  bool actor = false;              // a pedestrian (kinematic actor), else a prop
  double t_s = 0.0;                // when it began
  double closing_speed_mps = 0.0;  // approach speed along the contact normal just before
  double peak_impulse_ns = 0.0;    // N s: largest normal impulse of one physics step
  double total_impulse_ns = 0.0;   // N s: summed over the contact
  double duration_s = 0.0;         // until the bodies came apart (to the run's end if they did not)
};

/// Deterministic CSV text of the records (fixed column order, fixed precision).
std::string timeseries_csv(const std::vector<TickRecord>& rows);
/// Column names of timeseries.csv, in order.
const std::vector<std::string>& timeseries_columns();

/// One event of the stack (a decision or a phase change), as the run recorded it.
struct EventRecord {
  double t_s = 0.0;               // simulated time of the control tick that published it
  double stamp_s = 0.0;           // its stamp on the robot's clock
  std::string source;             // the stack's module ("behaviour", "parking", "pipeline")
  std::string what;               // what happened
  std::string cause;              // why
};
/// events.csv: `t_s,stamp_s,source,what,cause`, one row per stack event in order; text
/// fields quoted as RFC 4180 asks when they hold a comma, a quote or a line break.
std::string events_csv(const std::vector<EventRecord>& events);

/// Summary of a run. All fields except `timing` are deterministic.
struct Metrics {
  double rms_lateral_m = 0.0;
  double max_lateral_m = 0.0;      // max |lateral|
  double p95_lateral_m = 0.0;      // 95th percentile of |lateral|
  double rms_heading_rad = 0.0;
  int lane_departures = 0;         // transitions from in lane to out of lane
  double time_out_of_lane_s = 0.0;
  int collisions = 0;              // distinct contact starts with props and actors
  std::vector<ContactSummary> contacts;  // each of them (filled by the runner; "contacts" when any)
  double distance_m = 0.0;         // path length driven
  double mean_speed_mps = 0.0;
  double steering_total_variation_rad = 0.0;  // sum of |delta steer| over ticks
  double laps = 0.0;               // station travelled / road length
  double duration_s = 0.0;
  bool stopped_by_failsafe = false;
  // the stack's accuracy against truth
  double rms_distance_estimate_error_m = 0.0;  // est_distance - lateral over valid ticks
  double rms_heading_estimate_error_rad = 0.0; // est_heading - heading_error over valid ticks
  /// Lane keeping outside the maneuvers: ticks moving (> 0.05 m/s) and not parking (the behaviour
  /// state "parking", or a parking phase past "idle" when the sequence runs without behaviour).
  double rms_lateral_driving_m = 0.0;
  /// The traffic rules (sim/rules.hpp), present when any was judged.
  struct Rules {
    bool enabled = false;
    struct Rule {
      const char* name = "";      // "stop", "red_light", ...
      const char* metric = "";    // "stop_ok", ...
      int judged = 0, obeyed = 0;
      std::vector<std::string> broken;
    };
    std::vector<Rule> rules;      // the judged ones
    int rules_broken = 0;
  } rules;
  // measured, not deterministic
  struct Timing {
    double real_time_factor = 0.0;  // simulated seconds per wall second
    double wall_s = 0.0;
    double physics_s = 0.0, render_s = 0.0, perception_s = 0.0, control_s = 0.0, recording_s = 0.0;
    double signs_s = 0.0;           // sign detection (part of perception_s)
    long long sign_frames = 0;      // frames the detector ran on
  } timing;
  /// Sign events (present when the stack's detector is on): a sign counts as detected when it
  /// was observed at least once while 1.5 m to 0.3 m ahead (sim/eval_signs.hpp).
  struct Signs {
    bool enabled = false;
    int events = 0, detected = 0, false_events = 0, observations = 0;
    double recall = 0.0, precision = 0.0;
    double first_error_median_rel = 0.0, first_error_p95_rel = 0.0;  // distance error at first detection
    /// each false event's first observation: class name, observed and nearest true distance of
    /// the class (m; NaN: none / no such sign in view)
    struct False {
      double t_s = 0.0;
      std::string sign;
      double distance_m = 0.0, nearest_true_m = 0.0;
    };
    std::vector<False> false_list;
  } signs;
  /// Parking (present when stack.parking is on), judged against the truth (sim/parking.hpp).
  struct Parking {
    bool enabled = false;
    bool requested = false;        // the parking sign started the sequence
    bool declined = false;         // no gap fitted: drove on
    bool parked = false;           // |lateral offset| <= 3 cm, |heading| <= 5 deg, clear of both neighbours
    bool reached_parked = false;   // the stack said "parked" (whatever the judgement)
    double lateral_offset_m = 0.0; // body centre from the bay's centre line, left positive
    double heading_deg = 0.0;      // from the road's direction
    bool clear_of_neighbours = false;
    double rear_clearance_m = -1.0;  // body to the car behind when parked (-1: none)
    double front_clearance_m = -1.0; // body to the car ahead when parked (-1: none)
    double gap_m = -1.0;           // true free length between those two cars (-1: not both)
    double parking_time_s = 0.0;   // first reverse to parked
    int direction_changes = 0;     // truth speed changing sign, from the request to the hand-over
    double min_clearance_m = -1.0; // least body-to-car distance while manoeuvring (-1: no car)
    bool exit_ok = false;          // left the bay and handed over to lane keeping, no contact
    int collisions = 0;            // contacts from the request to the hand-over
  } parking;
};

/// Metrics of a record. `dt_s` is the control period; `road_length_m` 0 for no laps.
Metrics compute_metrics(const std::vector<TickRecord>& rows, double dt_s, double road_length_m);

/// metrics.json text (sorted keys; timing under "timing").
std::string metrics_json(const Metrics& m);

}  // namespace auriga::sim
