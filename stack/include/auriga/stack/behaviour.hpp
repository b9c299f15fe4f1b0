// The behaviour layer: the robot's decisions over signs, traffic lights, crosswalks and
// obstacles (what the AurigaBot's ROS decision node did). It decides the wanted speed only; the
// steering stays the lane controller's. `stack::Pipeline` owns one and feeds it.
//
// Everything is placed along the path by odometry (the encoder distance, m): a sign seen at
// forward distance z from the camera in a frame captured when the odometry read s stands at
// s + z. Every later observation of it refines that place. "The front" is the car's front
// bumper, `front_from_camera_m` ahead of the camera.
//
// States and transitions (one active at a time; `to_string` gives the timeseries.csv names):
//
//   cruise        lane keeping at the cruise speed (the city's, or highway_speed_mps between a
//                 highway entrance and a highway exit sign)
//     -> stop_approach   a confirmed stop sign: the line is at the sign (+ stop_line_from_sign_m),
//                        replaced by a confirmed stop line seen in the bird's-eye view
//     -> light_stop      a confirmed red or yellow light ahead, far enough to stop before it
//     -> crosswalk       the front comes within crosswalk_slow_before_m of a confirmed crosswalk sign
//                        or of confirmed zebra markings in the bird's-eye view
//     -> obstacle        the front ToF (or the camera's obstacle cue) reads less than obstacle_stop_m
//                        outside a crosswalk
//     -> parking         a confirmed parking sign, with a parking sequence available
//   stop_approach  speed min(cruise, sqrt(2 a d)) down to the point stop_gap_m before the line
//     -> stop_hold       the front reached that point (d <= 0) and the car stands
//   stop_hold      speed 0 for stop_hold_s from the moment the car stood
//     -> cruise          held long enough ("go")
//   light_stop     the same profile to light_stop_gap_m before the light, then standing
//     -> cruise          the light is confirmed green (or no longer ahead)
//   crosswalk      crosswalk_speed_mps through the zone (crosswalk_zone_m after the sign)
//     -> crosswalk_yield the front ToF or the camera's cue reads less than pedestrian_range_m
//                        (someone on it)
//     -> cruise          the rear left the zone
//   crosswalk_yield speed 0
//     -> crosswalk       ToF and camera have been clear for crosswalk_clear_s (the pedestrian,
//                        out of their view, walks on across the other lane)
//   obstacle       speed 0 (overtaking is out of scope)
//     -> cruise          ToF and camera have been clear for clear_s
//   parking        the parking sequence drives (Pipeline hands the command over)
//     -> cruise          the parking sequence is no longer active
//
// "Range" below is the nearer of the front ToF reading and the camera's confirmed obstacle
// (LaneObstacleDetector: a coloured upright object in the lane corridor, its foot's distance on
// the ground plane, carried to the front by odometry): the camera sees a pedestrian standing in
// the lane off the ToF's narrow beam; the ToF remains the last line for what the camera misses
// (grey objects, a lane estimate thrown off).
// From every state but parking, an obstacle closer than obstacle_stop_m stops the car
// (crosswalk_yield inside a crosswalk zone, obstacle elsewhere); a stop the car was
// approaching is resumed afterwards. Priority, roundabout, one-way and no-entry signs are
// recorded (no intersections in the road model): an event, no change of speed.
//
// A sign acts once it has been seen `confirm_observations` times within match_m of one place
// (one detector frame can be a false positive). Each decision is a StackEvent (source
// "behaviour") with its cause. No clock, no allocation in the steady state beyond the sign tracks, no exceptions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "auriga/stack/lane_obstacle.hpp"
#include "auriga/stack/road_marks.hpp"
#include "auriga/stack/signs.hpp"
#include "auriga/stack/types.hpp"

namespace auriga::stack {

/// Keys of the behaviour layer (`stack.behaviour.*`).
struct BehaviourConfig {
  bool enabled = false;                  // off: the pipeline drives at the cruise speed (as before)
  double front_from_camera_m = 0.13;     // m, front bumper ahead of the camera (AurigaBot: 0.33 - 0.20)
  int confirm_observations = 2;          // observations of one sign before it acts
  double match_m = 0.5;                  // m, observations of a class within this of a track are that sign
  double max_sign_distance_m = 2.0;      // m, farther observations are ignored (the detector's false ones are far)
  double forget_behind_m = 1.0;          // m, a sign this far behind the front is forgotten
  double decel_mps2 = 0.8;               // m/s^2, the braking profile towards a stop point
  double creep_speed_mps = 0.06;         // m/s, least speed of the profile before the stop point
  double stand_speed_mps = 0.02;         // m/s, below this the car stands
  // stop sign
  double stop_line_from_sign_m = 0.0;    // m, the line's place beyond the sign (BFMC: at the sign)
  double stop_gap_m = 0.15;              // m, the front stops this far before the line
  double stop_hold_s = 3.5;              // s, standing time at a stop line (BFMC rule: >= 3 s)
  double stop_line_max_m = 1.2;          // m, a bird's-eye stop line this far ahead of the front refines a stop
  double stop_line_match_m = 0.1;        // m, bird's-eye sightings this close to each other are one line
  // traffic light
  double light_stop_gap_m = 0.45;        // m, the front stops this far before the light (it stays in view)
  // crosswalk
  double crosswalk_speed_mps = 0.25;     // m/s, speed through a crosswalk zone
  double crosswalk_slow_before_m = 0.6;  // m, slowing starts with the front this far before the sign
  double crosswalk_zone_m = 1.5;         // m, the zone ends this far after the sign (sign, crosswalk, car length)
  double marks_zone_m = 1.2;             // m, a zone entered on the markings ends this far after their near edge
  double pedestrian_range_m = 0.6;       // m, front ToF closer than this inside a zone: someone on the crosswalk
  double crosswalk_clear_s = 2.0;        // s, after a yield the ToF clear this long: the pedestrian, out of the
                                         // ToF's view, still crosses the other lane (0.37 m at 0.25 m/s ~ 1.5 s)
  // obstacle
  double obstacle_stop_m = 0.35;         // m, front ToF closer than this: stop
  double obstacle_slow_m = 0.6;          // m, front ToF closer than this: speed scaled down towards the stop range
  double clear_s = 1.0;                  // s, the ToF clear this long before driving on
  int front_sensor = 0;                  // index of the front ToF (RangeSample::sensor)
  double range_timeout_s = 0.2;          // s, an older front ToF reading counts as none
  // highway
  double highway_speed_mps = 0.7;        // m/s, cruise speed between a highway entrance and an exit sign
  // parking
  double parking_trigger_m = 1.05;       // m, hand over when the front is this close to the parking sign
  // the bird's-eye cues (Pipeline runs the detector on each frame's binary bird's-eye image)
  RoadMarksConfig marks;
  // the camera's obstacle cue (Pipeline runs LaneObstacleDetector on each camera frame): beside
  // the front ToF, it feeds the crosswalk yield, the obstacle stop and the slowing down
  LaneObstacleConfig camera_obstacle;
  int camera_confirm_frames = 2;         // consecutive frames agreeing before the cue counts
  double camera_match_m = 0.1;           // m, sightings this close (along the path) agree
  double camera_timeout_s = 0.2;         // s, an older confirmed sighting counts as none
};
void validate(const BehaviourConfig& c);
template <class Ar>
void fields(Ar& ar, BehaviourConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "run the behaviour layer (off: cruise speed only)");
  ar("front_from_camera_m", c.front_from_camera_m, "m", -2.0, 2.0, "front bumper ahead of the camera");
  ar("confirm_observations", c.confirm_observations, "", 1, 100, "observations of one sign before it acts");
  ar("match_m", c.match_m, "m", 0.01, 10.0, "observations of a class this close are one sign");
  ar("max_sign_distance_m", c.max_sign_distance_m, "m", 0.1, 100.0, "farther sign observations are ignored");
  ar("forget_behind_m", c.forget_behind_m, "m", 0.0, 100.0, "a sign this far behind the front is forgotten");
  ar("decel_mps2", c.decel_mps2, "m/s^2", 0.05, 20.0, "braking profile towards a stop point");
  ar("creep_speed_mps", c.creep_speed_mps, "m/s", 0.0, 1.0, "least speed of the profile before the stop point");
  ar("stand_speed_mps", c.stand_speed_mps, "m/s", 0.0, 1.0, "below this the car stands");
  ar("stop_line_from_sign_m", c.stop_line_from_sign_m, "m", -2.0, 5.0, "stop line beyond the stop sign");
  ar("stop_gap_m", c.stop_gap_m, "m", 0.0, 2.0, "the front stops this far before the stop line");
  ar("stop_hold_s", c.stop_hold_s, "s", 0.0, 60.0, "standing time at a stop line");
  ar("stop_line_max_m", c.stop_line_max_m, "m", 0.0, 10.0, "bird's-eye stop lines this close to the front refine a stop");
  ar("stop_line_match_m", c.stop_line_match_m, "m", 0.005, 1.0, "bird's-eye stop-line sightings this close are one line");
  ar("light_stop_gap_m", c.light_stop_gap_m, "m", 0.0, 5.0, "the front stops this far before a red light");
  ar("crosswalk_speed_mps", c.crosswalk_speed_mps, "m/s", 0.0, 10.0, "speed through a crosswalk zone");
  ar("crosswalk_slow_before_m", c.crosswalk_slow_before_m, "m", 0.0, 10.0, "slowing starts this far before the sign");
  ar("crosswalk_zone_m", c.crosswalk_zone_m, "m", 0.0, 20.0, "the zone ends this far after the sign");
  ar("marks_zone_m", c.marks_zone_m, "m", 0.0, 20.0, "a zone entered on crosswalk markings ends this far after them");
  ar("pedestrian_range_m", c.pedestrian_range_m, "m", 0.0, 10.0, "front ToF closer inside a zone: yield");
  ar("crosswalk_clear_s", c.crosswalk_clear_s, "s", 0.0, 60.0,
     "after a crosswalk yield, the front ToF clear this long before driving on (the other lane's crossing)");
  ar("obstacle_stop_m", c.obstacle_stop_m, "m", 0.0, 10.0, "front ToF closer than this: stop");
  ar("obstacle_slow_m", c.obstacle_slow_m, "m", 0.0, 10.0, "front ToF closer than this: slow down");
  ar("clear_s", c.clear_s, "s", 0.0, 60.0, "ToF clear this long before driving on");
  ar("front_sensor", c.front_sensor, "", 0, 255, "index of the front ToF sensor");
  ar("range_timeout_s", c.range_timeout_s, "s", 0.001, 10.0, "older front ToF readings count as none");
  ar("highway_speed_mps", c.highway_speed_mps, "m/s", 0.0, 10.0, "cruise speed on a highway");
  ar("parking_trigger_m", c.parking_trigger_m, "m", 0.0, 10.0, "hand over to parking this close to the sign");
  ar("marks", c.marks, "stop lines and zebra crosswalks in the bird's-eye view (road_marks.hpp)");
  ar("camera_obstacle", c.camera_obstacle, "coloured upright objects in the lane corridor ahead, from the camera (lane_obstacle.hpp)");
  ar("camera_confirm_frames", c.camera_confirm_frames, "", 1, 100, "consecutive camera frames agreeing before the obstacle cue counts");
  ar("camera_match_m", c.camera_match_m, "m", 0.005, 2.0, "camera obstacle sightings this close along the path agree");
  ar("camera_timeout_s", c.camera_timeout_s, "s", 0.001, 10.0, "an older confirmed camera obstacle counts as none");
}

/// The behaviour states (see the top of this file).
enum class BehaviourState { Cruise, StopApproach, StopHold, LightStop, Crosswalk, CrosswalkYield, Obstacle, Parking };
/// "cruise", "stop_approach", "stop_hold", "light_stop", "crosswalk", "crosswalk_yield", "obstacle", "parking".
const char* to_string(BehaviourState s);

/// What the pipeline gives the behaviour each control tick.
struct BehaviourInput {
  Seconds t_s = 0.0;
  double odometry_m = 0.0;          // m, encoder distance travelled now
  double speed_mps = 0.0;           // m/s, measured (encoder)
  double cruise_speed_mps = 0.5;    // m/s, the city cruise speed
  bool front_range_valid = false;   // the front ToF has a target in range
  double front_range_m = 0.0;       // m
  bool parking_available = false;   // a parking sequence exists to hand over to
  bool parking_active = false;      // it is driving now
};

/// What the behaviour decided this tick.
struct BehaviourOutput {
  BehaviourState state = BehaviourState::Cruise;
  double speed_mps = 0.0;                    // wanted speed
  bool highway = false;                      // between a highway entrance and exit
  bool request_parking = false;              // this tick: start the parking sequence
  double parking_sign_distance_m = 0.0;      // with request_parking: front to the parking sign, m
  /// Decisions of this tick, source "behaviour"; `what` is one of stop, stand, go, slow, yield,
  /// highway_on, highway_off, parking, record; `cause` says what made it ("stop sign, line ahead
  /// of the front 1.23 m", "obstacle: front ToF 0.31 m", "stood 3.50 s at the stop line").
  EventLog events;
};

/// The state machine.
class Behaviour {
 public:
  explicit Behaviour(const BehaviourConfig& config);
  /// The observations of one detector run on a frame captured when the odometry read
  /// `odometry_at_capture_m` (class ids of the SignClass table; without distance: ignored).
  void on_signs(const std::vector<SignObservation>& observations, double odometry_at_capture_m);
  /// A stop line seen in the bird's-eye view `distance_from_camera_m` ahead of the camera (its
  /// near edge). Used in stop_approach once confirm_observations sightings agree within
  /// stop_line_match_m: the car then stops stop_gap_m before it instead of before the sign's line.
  void on_stop_line(Seconds stamp_s, double distance_from_camera_m, double odometry_at_capture_m);
  /// Zebra markings seen in the bird's-eye view, their near edge `distance_from_camera_m` ahead
  /// of the camera: once confirmed like a sign, a crosswalk zone like a crosswalk sign's (from
  /// crosswalk_slow_before_m before the markings to marks_zone_m after them), also without the sign.
  void on_crosswalk_marks(Seconds stamp_s, double distance_from_camera_m, double odometry_at_capture_m);
  /// The camera's obstacle cue on the frame captured at `stamp_s` (odometry
  /// `odometry_at_capture_m`): `found` with the object's foot `distance_from_camera_m` ahead of
  /// the camera. Once camera_confirm_frames consecutive frames agree within camera_match_m it
  /// counts like a front ToF reading (the nearer of the two acts), until camera_timeout_s after
  /// the last agreeing frame; a frame without it resets the count.
  void on_camera_obstacle(Seconds stamp_s, bool found, double distance_from_camera_m, double odometry_at_capture_m);
  /// One control tick.
  const BehaviourOutput& step(const BehaviourInput& in);
  void reset();

  BehaviourState state() const { return out_.state; }
  const BehaviourConfig& config() const { return config_; }

  /// A sign seen and placed along the path (odometry of its place, m).
  struct Track {
    int id = 0;                     // unique within the run
    int class_id = 0;               // for a light: the last colour seen
    double at_m = 0.0;              // odometry of the sign's place
    int seen = 0;
    double weight = 0.0;            // sum of the observations' weights (1 / z^2)
    int colour_run = 0;             // lights: consecutive observations of the current colour
    Seconds last_stamp_s = 0.0;
    bool acted = false;
  };
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  void event(Seconds t, const char* kind, std::string cause);
  void enter(BehaviourState s, Seconds t, const char* kind, std::string cause);
  double profile_speed(double remaining_m, double cruise) const;
  Track* find_track(int id);

  BehaviourConfig config_;
  BehaviourOutput out_;
  std::vector<Track> tracks_;
  double front_m_ = 0.0;                // odometry of the front now (the camera's odometry + offset)
  bool highway_ = false;
  // stop point of stop_approach / light_stop (odometry of the front's stopping point)
  double stop_at_m_ = 0.0;
  int stop_track_ = -1;                 // id of the sign track being obeyed (-1: none)
  int next_id_ = 0;
  std::optional<double> line_at_m_;     // a confirmed stop line ahead (odometry of the line)
  double line_cand_m_ = 0.0;            // the latest bird's-eye stop-line sightings (odometry) ...
  int line_cand_seen_ = 0;              // ... and how many agreed
  double marks_at_m_ = 0.0;             // zebra markings: odometry of their near edge
  int marks_seen_ = 0;                  // sightings that agreed
  bool marks_acted_ = false;
  std::string line_event_;              // the stop line's event, published by the next step
  Seconds stood_since_ = -1.0;          // stop_hold: when the car came to stand
  // crosswalk zone (odometry of the front)
  double zone_end_m_ = 0.0;
  Seconds clear_since_ = -1.0;          // ToF and camera clear since (yield, obstacle)
  // the camera's obstacle cue (odometry of the object's foot)
  double cam_cand_at_m_ = 0.0;
  int cam_seen_ = 0;                    // consecutive frames that agreed
  Seconds cam_stamp_s_ = -1e300;        // capture stamp of the last confirmed sighting
  BehaviourState resume_ = BehaviourState::Cruise;  // after a stop: cruise, or a crosswalk zone the stop was in
  BehaviourState after_obstacle_ = BehaviourState::Cruise;  // the state an obstacle interrupted
};

}  // namespace auriga::stack
