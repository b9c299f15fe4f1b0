// Parking (the paper's section 3.3.2): the parking sign starts the procedure; the side
// time-of-flight sensor and the encoder map the roadside by depth (RoadsideMapper); a free
// stretch long and deep enough beyond the sign is chosen (GapFinder); the car parks in it with
// full-lock reverse turns one way then the other, straightens parallel to the road between the
// cars in front and behind, waits, then leaves, re-measuring its room and taking a direct exit
// when there is room and more moves when there is not (ParallelParker). ParkingSequence ties
// them together behind one call, request_parking(), and owns the command while it is active.
//
// Frames. Odometry: encoder distance integrated along the IMU heading, origin where parking was
// requested. Road frame: the odometry frame turned so that x runs along the road (the road's
// heading is the IMU heading minus the lane's angle error while the car lane-keeps), y left.
// Everything below the facade works in the road frame; the parking side is the right (BFMC
// bays are right of the driving lane); a left side mirrors y.
//
// No clock, no I/O, no exceptions in the per-tick path.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "auriga/stack/types.hpp"

namespace auriga::stack {

/// Which side of the car the bays are on.
enum class ParkingSide { Right, Left };

/// Everything the parking procedure needs: the car's outline, the sensors' places, speeds,
/// margins and steering limits. Lengths in m, angles in rad, speeds in m/s.
struct ParkingConfig {
  bool enabled = false;                 // parking sign -> parking procedure
  ParkingSide side = ParkingSide::Right;
  double trigger_distance_m = 1.2;      // m, the parking sign seen closer than this starts it
  // sensors (index = RangeSample::sensor) and the side sensor's mount (from the rear axle)
  int front_sensor = 0;
  int rear_sensor = 1;
  int left_sensor = 2;
  int right_sensor = 3;
  double side_sensor_x_m = 0.13;        // m, side sensors ahead of the rear axle
  double side_sensor_y_m = 0.095;       // m, side sensors' distance from the car's axis
  double front_sensor_x_m = 0.33;       // m, front sensor ahead of the rear axle
  double rear_sensor_x_m = -0.07;       // m, rear sensor (negative: behind the rear axle)
  double side_fov_rad = 0.4712389;      // rad, side sensor's full field of view (edges seen early by its half)
  // the car
  double wheelbase_m = 0.26;
  double front_overhang_m = 0.33;       // m, front bumper ahead of the rear axle
  double rear_overhang_m = 0.07;        // m, rear bumper behind the rear axle
  double width_m = 0.19;                // m, body width
  double max_steer_rad = 0.42;          // rad, full lock used by the manoeuvre (<= the servo's)
  // the road
  double bay_offset_m = 0.37;           // m, bay centre line from the driving lane's centre
  // mapping
  double search_speed_mps = 0.25;       // m/s, while mapping the roadside
  double search_length_m = 3.5;         // m beyond the sign: no gap by then -> decline
  double search_block_m = 0.40;         // m, a front reading below this while searching: something
                                        // stands in the lane -> decline (lane keeping's obstacle
                                        // handling takes over); 0 = never
  double sign_ahead_m = -0.30;          // m, the zone starts this far beyond the sign (negative: before)
  double max_depth_m = 2.0;             // m, farther (or no return) is out of range (plotted at 2000 mm)
  double free_depth_m = 0.30;           // m, a depth at least this is free roadside
  double glitch_length_m = 0.03;        // m, shorter runs between two equal runs are noise (interpolated)
  // gap
  double margin_m = 0.08;               // m, free length wanted at each end of the car
  double face_map_m = 0.25;             // m, the car ahead's side mapped this far before the gap is planned
  double short_car_m = 0.25;            // m, a car ahead mapped shorter than this next to an all-no-echo gap: a stuck side sensor (gap_suspect)
  double plan_margin_m = 0.035;         // m, least clearance the planned path keeps to the mapped cars (2-D, corners included)
  double exit_slack_m = 0.01;           // m, a direct exit is taken when it clears the mapped cars by plan_margin_m + this
  int plan_budget = 128;                // model clearance evaluations per control tick while planning (standing; ~0.25 us each)
  // manoeuvre
  double approach_speed_mps = 0.25;     // m/s, to the start pose
  double maneuver_speed_mps = 0.12;     // m/s, every move inside the zone
  double settle_s = 0.25;               // s, standing still after each steering change
  double stop_lead_s = 0.05;            // s, a move ends this early (speed times it) for the stop
  double heading_tolerance_rad = 0.02;  // rad, straight enough
  double centre_tolerance_m = 0.015;    // m, centred enough between the neighbours
  double tof_stop_m = 0.05;             // m, a front / rear reading below this ends a move
  double wait_s = 3.0;                  // s, parked before leaving
  int max_moves = 16;                   // moves allowed in and out each, beyond which it gives up
  double exit_heading_rad = 0.45;       // rad, heading of the merge arc out of the bay
};
void validate(const ParkingConfig& c);
template <class Ar>
void fields(Ar& ar, ParkingConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "the parking sign starts the parking procedure");
  ar.choice("side", c.side, {{"right", ParkingSide::Right}, {"left", ParkingSide::Left}}, "side of the bays");
  ar("trigger_distance_m", c.trigger_distance_m, "m", 0.1, 10.0, "parking sign closer than this starts it");
  ar("front_sensor", c.front_sensor, "", 0, 255, "index of the front ToF sensor");
  ar("rear_sensor", c.rear_sensor, "", 0, 255, "index of the rear ToF sensor");
  ar("left_sensor", c.left_sensor, "", 0, 255, "index of the left ToF sensor");
  ar("right_sensor", c.right_sensor, "", 0, 255, "index of the right ToF sensor");
  ar("side_sensor_x_m", c.side_sensor_x_m, "m", -1.0, 1.0, "side sensors ahead of the rear axle");
  ar("side_sensor_y_m", c.side_sensor_y_m, "m", 0.0, 1.0, "side sensors' distance from the car's axis");
  ar("front_sensor_x_m", c.front_sensor_x_m, "m", -1.0, 2.0, "front sensor ahead of the rear axle");
  ar("rear_sensor_x_m", c.rear_sensor_x_m, "m", -2.0, 1.0, "rear sensor ahead of the rear axle (negative: behind)");
  ar("side_fov_rad", c.side_fov_rad, "rad", 0.0, 3.0, "side sensor's full field of view (corrects the gap's ends)");
  ar("wheelbase_m", c.wheelbase_m, "m", 0.05, 2.0, "front to rear axle");
  ar("front_overhang_m", c.front_overhang_m, "m", 0.0, 2.0, "front bumper ahead of the rear axle");
  ar("rear_overhang_m", c.rear_overhang_m, "m", 0.0, 2.0, "rear bumper behind the rear axle");
  ar("width_m", c.width_m, "m", 0.05, 2.0, "body width");
  ar("max_steer_rad", c.max_steer_rad, "rad", 0.05, 1.2, "full lock used by the manoeuvre");
  ar("bay_offset_m", c.bay_offset_m, "m", 0.1, 3.0, "bay centre line from the driving lane's centre");
  ar("search_speed_mps", c.search_speed_mps, "m/s", 0.02, 2.0, "speed while mapping the roadside");
  ar("search_length_m", c.search_length_m, "m", 0.5, 50.0, "mapped beyond the sign before declining");
  ar("search_block_m", c.search_block_m, "m", 0.0, 5.0,
     "front reading below this while searching declines (something in the lane; 0 = never)");
  ar("sign_ahead_m", c.sign_ahead_m, "m", -5.0, 5.0, "zone start beyond the sign (negative: before it)");
  ar("max_depth_m", c.max_depth_m, "m", 0.1, 10.0, "deeper or no return: out of range");
  ar("free_depth_m", c.free_depth_m, "m", 0.05, 10.0, "a depth at least this is free roadside");
  ar("glitch_length_m", c.glitch_length_m, "m", 0.0, 1.0, "shorter runs are noise, interpolated");
  ar("margin_m", c.margin_m, "m", 0.0, 1.0, "free length wanted at each end of the car");
  ar("short_car_m", c.short_car_m, "m", 0.0, 2.0,
     "a car ahead mapped shorter than this next to an all-no-echo gap means a stuck side sensor: gap_suspect");
  ar("face_map_m", c.face_map_m, "m", 0.0, 2.0, "the car ahead's side mapped this far before planning");
  ar("plan_margin_m", c.plan_margin_m, "m", 0.0, 0.5, "least clearance of the planned path to the mapped cars (corners included)");
  ar("exit_slack_m", c.exit_slack_m, "m", 0.0, 0.5, "a direct exit must clear the mapped cars by plan_margin_m + this");
  ar("plan_budget", c.plan_budget, "", 1, 100000, "model clearance evaluations of the entry search per control tick while planning");
  ar("approach_speed_mps", c.approach_speed_mps, "m/s", 0.02, 2.0, "speed to the start pose");
  ar("maneuver_speed_mps", c.maneuver_speed_mps, "m/s", 0.02, 1.0, "speed of every move in the zone");
  ar("settle_s", c.settle_s, "s", 0.0, 5.0, "standing still after each steering change");
  ar("stop_lead_s", c.stop_lead_s, "s", 0.0, 1.0, "a move ends this early (times the speed)");
  ar("heading_tolerance_rad", c.heading_tolerance_rad, "rad", 0.001, 0.5, "straight enough");
  ar("centre_tolerance_m", c.centre_tolerance_m, "m", 0.001, 0.5, "centred enough between the neighbours");
  ar("tof_stop_m", c.tof_stop_m, "m", 0.0, 1.0, "front / rear reading below this ends a move");
  ar("wait_s", c.wait_s, "s", 0.0, 600.0, "parked this long before leaving");
  ar("max_moves", c.max_moves, "", 1, 100, "moves allowed in and out each");
  ar("exit_heading_rad", c.exit_heading_rad, "rad", 0.05, 1.2, "heading of the merge arc out of the bay");
}

// ---------------------------------------------------------------------------------------------
// Roadside mapping
// ---------------------------------------------------------------------------------------------

/// One point of the roadside depth profile.
struct DepthPoint {
  double s_m = 0.0;          // road-frame x of the side sensor when it read (m)
  double y_m = 0.0;          // road-frame y of the side sensor when it read (m; right-side convention)
  double raw_m = 0.0;        // the reading; max_depth_m when out of range or invalid
  double depth_m = 0.0;      // after interpolation of noise and dropouts
  bool raw_valid = false;    // the sensor reported a return within max_depth_m
  bool repaired = false;     // depth_m was interpolated over a glitch
};

/// Side range against distance: raw samples in, the cleaned depth profile out. The paper's
/// "interpolation mechanisms": runs of obstacle or free readings shorter than glitch_length_m
/// between two runs of the other kind are noise (spikes in a gap, dropouts on a car) and are
/// interpolated from their neighbours; an isolated depth outlier on an obstacle is replaced by
/// the median of its neighbours. Long out-of-range stretches stay out of range.
class RoadsideMapper {
 public:
  explicit RoadsideMapper(const ParkingConfig& c) : c_(c) {}
  void clear() { points_.clear(); }
  /// One side reading taken with the sensor at road-frame x `s_m` (non-decreasing) and y `y_m`.
  void add(double s_m, double range_m, bool valid, double y_m = 0.0);
  /// The cleaned profile (recomputed on each call; O(n)).
  std::vector<DepthPoint> profile() const;
  std::size_t size() const { return points_.size(); }
  double last_s_m() const { return points_.empty() ? 0.0 : points_.back().s_m; }

 private:
  ParkingConfig c_;
  std::vector<DepthPoint> points_;
};

/// A free stretch of roadside (road-frame x, m).
struct Gap {
  double start_m = 0.0;        // where the car behind ends (its front)
  double end_m = 0.0;          // where the car ahead begins (its rear)
  bool open_start = false;     // nothing was mapped behind: the stretch starts at the first reading
  bool open_end = false;       // the stretch runs to the end of what was mapped
  double neighbour_depth_m = 0.0;  // depth of the nearer neighbour's side (median of its readings; 0: none seen)
  // each neighbour's mapped side towards the lane (the sensor's y less the depth; right-side
  // convention): its y where it meets the gap (the corner) and its slope dy/dx, fitted to the
  // readings along it; has_*: that neighbour was seen
  bool has_rear_face = false, has_front_face = false;
  double rear_face_y_m = 0.0, rear_face_slope = 0.0;
  double front_face_y_m = 0.0, front_face_slope = 0.0;
  double length_m() const { return end_m - start_m; }
};

/// Finds the first free stretch beyond `from_m` that holds the car plus a margin at each end.
struct GapQuery {
  double from_m = 0.0;         // the zone's estimated start (the sign's position + sign_ahead_m)
  double min_length_m = 0.0;   // car length + 2 margins
  double open_end_extra_m = 0.0;   // a stretch still open at the mapped end must be this much longer
};
struct GapResult {
  bool found = false;
  Gap gap;
  std::vector<Gap> stretches;  // every free stretch beyond from_m, in order
};
GapResult find_gap(const std::vector<DepthPoint>& profile, const ParkingConfig& c, const GapQuery& q);

// ---------------------------------------------------------------------------------------------
// The manoeuvre
// ---------------------------------------------------------------------------------------------

/// A pose in the road frame (rear-axle centre; heading from the road's direction, left positive).
struct RoadPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

/// The obstacles the manoeuvre keeps clear of, in the road frame, right-side convention
/// (bays at negative y). Each neighbour is the quarter-plane behind (or ahead of) its corner
/// on the gap's side and below (curb side of) its face towards the lane, turned by its face's
/// slope (a yawed car): the car behind is {u <= 0, v <= 0} around (rear_x_m, rear_face_y_m),
/// the car ahead {u >= 0, v <= 0} around (front_x_m, front_face_y_m), u along the face.
struct SlotMap {
  double rear_x_m = -1e9;      // front of the car behind (-1e9: none)
  double front_x_m = 1e9;      // rear of the car ahead (+1e9: none)
  double face_y_m = 0.0;       // the neighbours' sides towards the lane (when no face of its own is given)
  double rear_face_y_m = std::numeric_limits<double>::quiet_NaN();   // the car behind's corner y (NaN: face_y_m)
  double front_face_y_m = std::numeric_limits<double>::quiet_NaN();  // the car ahead's corner y (NaN: face_y_m)
  double rear_slope = 0.0;     // dy/dx of the car behind's face
  double front_slope = 0.0;    // dy/dx of the car ahead's face
  double target_y_m = 0.0;     // the bay's centre line (rear-axle y when parked)
  double target_x_m = 0.0;     // rear-axle x when parked centred
};

/// One move of the manoeuvre: a direction, a steering angle, and when it ends.
enum class MoveEnd {
  HeadingBelow,           // heading <= value
  HeadingAbove,           // heading >= value
  PredictedLateral,       // entry: a full-lock arc back to heading 0 would end at target y + value
  PredictedExit,          // exit: a full-lock arc back to heading 0 would end on the lane, or heading >= value
  PredictedExitStraight,  // exit: as above, without the heading cap
  Distance,               // value metres travelled
  Room                    // only the room ends it
};
struct Move {
  int direction = 0;           // +1 forward, -1 reverse
  double steer_rad = 0.0;      // positive left (right-side convention)
  MoveEnd end = MoveEnd::Room;
  double value = 0.0;
};

/// Clearance of the car's outline at `p` to the slot's neighbours, behind and ahead: the 2-D
/// distance from the outline to each neighbour's quarter-plane (corners included; negative
/// when they overlap; 1e9 without that neighbour). Exposed for tests and the planner.
struct Room {
  double rear_m = 1e9;
  double front_m = 1e9;
};
Room room(const ParkingConfig& c, const SlotMap& m, const RoadPose& p);

/// The plan of the way in: where to stop before reversing, and how deep the first arc goes.
struct ParkPlan {
  bool ok = false;
  double start_x_m = 0.0;      // rear-axle x of the stop before reversing
  double first_arc_bias_m = 0.0;   // the first arc ends when the predicted y is this above the target
  int moves = 0;               // moves the kinematic model needed
  double predicted_error_m = 0.0;  // predicted |y - target| at the end
  double min_clearance_m = 0.0;    // predicted least clearance to the neighbours
};
/// Searches start positions and first-arc depths on the car's kinematic model (full-lock arcs,
/// the same end rules the tracker uses) for an entry that keeps plan_margin_m from the mapped
/// cars and ends within tolerance. Start positions behind `min_start_x_m` are not tried (the
/// car only drives forward to its start).
ParkPlan plan_parking(const ParkingConfig& c, const SlotMap& m, double lane_y_m, double min_start_x_m = -1e9);

namespace detail {
/// A neighbour's corner and its face's direction, precomputed for the clearance.
struct Corner {
  bool present = false;
  double x = 0.0, y = 0.0;     // the corner (road frame, right-side convention)
  double ca = 1.0, sa = 0.0;   // cos / sin of the face's angle
  double su = 1.0;             // +1: the car ahead (its quarter-plane is ahead), -1: behind
};
struct SlotGeometry {
  Corner rear, front;
};
SlotGeometry geometry(const SlotMap& m);

/// One move on the kinematic model, rolled out exactly (closed-form pose and end rule,
/// conservative steps against the room) in pieces: advance() spends at most `budget`
/// clearance evaluations and resumes where it stopped. Internal to the planner.
class MoveRollout {
 public:
  /// `margin`: the room that ends the move; `floor`: a clearance below which the rollout stops
  /// at once as rejected.
  void begin(const ParkingConfig& c, const Move& m, const RoadPose& start, double target_y, double margin, double floor);
  /// True once the move has ended (`budget` is decreased by the evaluations spent); the least
  /// clearance used up goes into `min_clear`.
  bool advance(const ParkingConfig& c, const SlotGeometry& g, long& budget, double* min_clear);
  const RoadPose& pose() const { return pose_; }
  bool rejected() const { return rejected_; }
  bool end_reached() const { return by_rule_; }   // ended by its end rule, not by the room

 private:
  Move mv_;
  RoadPose start_, pose_;
  Room room_;
  double target_y_ = 0.0, margin_ = 0.0, floor_ = 0.0, s_ = 0.0, s_end_ = 0.0, lip_ = 1.0, other0_ = 0.0;
  bool started_ = false, done_ = false, rejected_ = false, by_rule_ = false, rule_at_end_ = false;
};

struct EntryResult {
  RoadPose end;
  int moves = 0;
  double min_clearance = 1e9;
  bool stuck = false;          // not parallel at the end, the room ended two moves in a row, or rejected
};

/// One entry candidate (the two reverse arcs, then forward and back towards heading 0) as a
/// resumable sequence of MoveRollouts. Internal to the planner.
class EntryRollout {
 public:
  void begin(const RoadPose& start, double bias);
  bool advance(const ParkingConfig& c, const SlotMap& m, const SlotGeometry& g, double floor, long& budget);
  const EntryResult& result() const { return r_; }

 private:
  double bias_ = 0.0;
  RoadPose p_;
  int k_ = 0, last_dir_ = 0, idle_moves_ = 0;
  bool in_move_ = false, finished_ = false;
  Move move_;
  MoveRollout roll_;
  EntryResult r_;
};
}  // namespace detail

/// The same search spread over control ticks: begin(), then step(budget) each tick until it
/// returns true; result() is then plan_parking's answer (the same candidates in the same order,
/// whatever the budget). The budget counts the model's clearance evaluations, each a bounded
/// amount of work (two outline-to-corner distances and a pose), so a tick's cost is bounded by
/// the budget whatever the candidate: a candidate's rollout pauses mid-move and resumes.
class ParkPlanner {
 public:
  void begin(const ParkingConfig& c, const SlotMap& m, double lane_y_m, double min_start_x_m);
  /// Spends at most `budget` more clearance evaluations; true once every candidate was tried.
  bool step(long budget);
  bool done() const { return next_ >= kCandidates; }
  const ParkPlan& result() const { return best_; }
  int tried() const { return next_; }
  long evaluations() const { return evaluations_; }   // spent since begin()
  static constexpr int kStarts = 49, kBiases = 13, kCandidates = kStarts * kBiases;

 private:
  ParkingConfig c_;
  SlotMap m_;
  detail::SlotGeometry g_;
  double lane_y_ = 0.0, min_start_x_ = -1e9;
  int next_ = kCandidates;
  bool in_candidate_ = false;
  detail::EntryRollout entry_;
  long evaluations_ = 0;
  ParkPlan best_;
  double best_cost_ = 1e18;
};

// ---------------------------------------------------------------------------------------------
// The sequence
// ---------------------------------------------------------------------------------------------

enum class ParkingPhase {
  Idle,          // not parking: lane keeping
  Search,        // mapping the roadside beyond the sign (lane keeping steers)
  Plan,          // a gap found: stopping, then planning the entry over ticks, standing
  Approach,      // to the start pose (lane keeping steers), then stop
  ReverseIn,     // reversing into the bay, full lock one way then the other
  ShuffleIn,     // forward and back, full lock, until parallel
  Centre,        // straight forward or back, centred between the neighbours
  Parked,        // standing, waiting
  ExitMeasure,   // re-measuring front and rear room
  ShuffleOut,    // back and forth until the nose clears the car ahead
  ExitOut,       // forward, full lock out of the bay
  Merge,         // forward, full lock the other way, back parallel to the lane
  Declined,      // no gap: finishes at once, lane keeping goes on
  Failed         // no way in or out found within max_moves: standing
};
const char* to_string(ParkingPhase p);

/// What the lane keeping knows, passed in every tick: the road frame comes from it.
struct LaneContext {
  bool valid = false;
  double theta_rad = 0.0;      // car rotated left of the road
  double offset_m = 0.0;       // car left of the lane's midline
};

/// The parking sequence behind one trigger. Pipeline feeds it the raw inputs and the lane
/// context; while active() its command replaces the lane controller's (in Search and
/// Approach only the speed: the lane controller still steers).
class ParkingSequence {
 public:
  explicit ParkingSequence(const ParkingConfig& c);

  /// Starts the procedure: the parking sign is `sign_distance_m` ahead of the rear axle at
  /// `stamp_s`. Ignored while active, when parking is off, and for search_length_m + 1 m of
  /// travel after the last procedure ended (the zone's second sign). The behaviour layer's
  /// hand-over call.
  void request_parking(double sign_distance_m, Seconds stamp_s);
  void on_imu(const ImuSample& s);
  void on_encoder(const EncoderSample& s);
  void on_range(const RangeSample& s);

  /// One control tick: advances the phase. Returns whether the sequence owns the command.
  bool step(Seconds t, const LaneContext& lane);
  /// The command while active (speed always; steering unless steers() is false).
  const Command& command() const { return cmd_; }
  bool steers() const;
  bool active() const { return phase_ != ParkingPhase::Idle; }
  ParkingPhase phase() const { return phase_; }
  /// Phase changes ("phase:reverse_in") and decisions ("gap", "plan", "no_space", "declined",
  /// "done", ...) since the last call, source "parking", oldest first; cleared by the call.
  EventLog take_events();

  // for the record and the figures
  const RoadsideMapper& mapper() const { return mapper_; }
  const GapResult& gap() const { return gap_; }
  const ParkPlan& plan() const { return plan_; }
  const SlotMap& slot() const { return slot_; }
  RoadPose pose() const;                 // current road-frame pose (odometry)
  int direction_changes() const { return direction_changes_; }
  double sign_x_m() const { return sign_x_; }
  void reset();

 private:
  void set_phase(ParkingPhase p, Seconds t);
  void event(Seconds t, const std::string& what, const std::string& cause);
  void start_move(const Move& m, Seconds t);
  bool move_done(const RoadPose& p);
  double room_face(bool rear) const;
  void finish_plan(Seconds t);
  double move_target_y() const;
  void move_finished(Seconds t);
  void finish_search(Seconds t);
  bool gap_suspect(Seconds t);
  void next_in_move(Seconds t);
  void next_centre_move(Seconds t);
  void next_out_move(Seconds t);
  void finish(Seconds t, const char* why);
  void fix_road_frame();
  double car_length() const;
  double side_sign() const { return c_.side == ParkingSide::Right ? 1.0 : -1.0; }

  ParkingConfig c_;
  RoadsideMapper mapper_;
  ParkingPhase phase_ = ParkingPhase::Idle;
  Command cmd_;
  EventLog events_;
  // odometry (odometry frame: start at the request)
  bool have_heading_ = false;
  double imu_heading_ = 0.0;
  bool have_distance_ = false;
  double last_distance_ = 0.0;
  double enc_speed_ = 0.0;
  double ox_ = 0.0, oy_ = 0.0;           // odometry position of the rear axle
  double ox0_ = 0.0, oy0_ = 0.0;         // ... where parking was requested (road-frame origin)
  Seconds enc_stamp_ = 0.0;
  Seconds request_stamp_ = 0.0;
  double search_from_m_ = 0.0;
  bool finished_once_ = false;
  double finished_travelled_ = 0.0;
  bool approach_stopping_ = false;
  int centre_moves_ = 0;
  int out_moves_ = 0;
  double travelled_ = 0.0;               // |distance| since the request
  double road_heading_ = 0.0;            // odometry-frame heading of the road
  double lane_theta_rad_ = 0.0;          // latest valid lane angle
  double fit_n_ = 0.0, fit_x_ = 0.0, fit_y_ = 0.0, fit_xx_ = 0.0, fit_xy_ = 0.0;  // midline fit sums
  bool frame_fixed_ = false;
  double lane_y0_ = 0.0;                 // road-frame y of the lane's midline
  double sign_x_ = 0.0;                  // road-frame x of the sign
  // range readings
  double front_range_ = 1e9, rear_range_ = 1e9;
  bool front_valid_ = false, rear_valid_ = false;
  // decisions
  GapResult gap_;
  SlotMap slot_;
  ParkPlan plan_;
  ParkPlanner planner_;
  bool planning_ = false;                // Plan: the car has stopped and the search runs
  int plan_ticks_ = 0;
  bool exit_blocked_ = false;            // the last exit move ended short (room or ToF): shuffle before trying again
  int idle_out_moves_ = 0;               // exit moves in a row that did not move the car
  bool tof_stopped_ = false;             // the current move was ended by the front / rear ToF
  bool ended_by_rule_ = false;           // the current move was ended by its end rule (not room or ToF)
  // the current move
  Move move_;
  bool moving_ = false;                  // false: settling before the move
  Seconds phase_t0_ = 0.0;
  Seconds settle_t0_ = 0.0;
  RoadPose move_start_;
  int moves_ = 0;
  int last_direction_ = 0;
  int direction_changes_ = 0;
  bool stopping_ = false;
  Seconds stop_t0_ = 0.0;
};

}  // namespace auriga::stack
