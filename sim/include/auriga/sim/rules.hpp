// The traffic rules of a run, judged from its record against the world's features (the judge
// sees the truth, never the stack's beliefs).
//
//   stop         each stop line of the road (its near edge): before the front crosses it, the
//                car stood >= judge.stop_min_s with its front judge.stop_gap_min_m..
//                stop_gap_max_m (5..25 cm) before the line
//   red_light    the front never crosses a traffic light's station while it shows red
//   crosswalk    each crosswalk of the road: while the car overlaps its stripes it drives <=
//                judge.crosswalk_max_speed_mps and touches nothing; its front does not enter
//                the stripes while a pedestrian walking on that crosswalk is on the road; the
//                car never touches that pedestrian
//   highway      on each painted highway section of the road (from its start +
//                judge.highway_settle_m to its end) the mean speed is >=
//                judge.highway_min_speed_mps; a highway entrance sign of the scenario's props
//                with no painted section within judge.sign_feature_reach_m after it: the same
//                from the sign (+ settle) to the next exit sign
//   obstacle     a box standing in the driving lane is not touched, and the car stood with its
//                front 0..judge.obstacle_max_gap_m before it
//
// A rule is judged only where the run reached it (each pass of a closed loop is judged again);
// so the runner adds the rule `lap` (metrics.json lap_ok) wherever rules are judged: broken when
// the lane-loss failsafe stopped the car, which leaves the rules beyond that point unjudged.
// Stop lines and crosswalks are the road's features (their true, painted places). A stop or
// crosswalk sign of the scenario's props with no painted feature of its kind within
// judge.sign_feature_reach_m after it still has a rule: its line at the sign's station +
// judge.stop_line_from_sign_m, its crosswalk judge.crosswalk_from_sign_m after it,
// judge.crosswalk_length_m long (roads without painted features).
#pragma once

#include <string>
#include <vector>

#include "auriga/sim/recorder.hpp"
#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// How the rules are judged (`judge.*`).
struct JudgeConfig {
  double stand_speed_mps = 0.02;        // m/s, slower counts as standing
  double stop_line_from_sign_m = 0.0;   // m, stop line beyond its stop sign (BFMC: at the sign)
  double stop_min_s = 3.0;              // s, standing time at a stop line
  double stop_gap_min_m = 0.05;         // m, front before the line while standing, at least
  double stop_gap_max_m = 0.25;         // m, and at most
  double crosswalk_from_sign_m = 0.3;   // m, crosswalk start beyond its sign
  double crosswalk_length_m = 0.5;      // m, along the road
  double crosswalk_max_speed_mps = 0.3; // m/s, on the crosswalk
  double highway_min_speed_mps = 0.6;   // m/s, mean speed on the highway
  double highway_settle_m = 0.5;        // m, after the highway's start before the speed counts
  double obstacle_max_gap_m = 0.5;      // m, front to the obstacle while standing, at most
  double sign_feature_reach_m = 1.5;    // m, a sign prop with a painted feature this near after it is that feature's
};
void validate(const JudgeConfig& c);
template <class Ar>
void fields(Ar& ar, JudgeConfig& c) {
  ar("stand_speed_mps", c.stand_speed_mps, "m/s", 0.0, 1.0, "slower counts as standing");
  ar("stop_line_from_sign_m", c.stop_line_from_sign_m, "m", -2.0, 5.0, "stop line beyond its stop sign");
  ar("stop_min_s", c.stop_min_s, "s", 0.0, 60.0, "standing time required at a stop line");
  ar("stop_gap_min_m", c.stop_gap_min_m, "m", 0.0, 2.0, "front before the line while standing: at least");
  ar("stop_gap_max_m", c.stop_gap_max_m, "m", 0.0, 2.0, "front before the line while standing: at most");
  ar("crosswalk_from_sign_m", c.crosswalk_from_sign_m, "m", -2.0, 5.0, "crosswalk start beyond its sign");
  ar("crosswalk_length_m", c.crosswalk_length_m, "m", 0.01, 5.0, "crosswalk length along the road");
  ar("crosswalk_max_speed_mps", c.crosswalk_max_speed_mps, "m/s", 0.0, 10.0, "speed limit on a crosswalk");
  ar("highway_min_speed_mps", c.highway_min_speed_mps, "m/s", 0.0, 10.0, "least mean speed on a highway");
  ar("highway_settle_m", c.highway_settle_m, "m", 0.0, 10.0, "after the highway's start (painted section, or entrance sign) before the speed counts");
  ar("obstacle_max_gap_m", c.obstacle_max_gap_m, "m", 0.0, 5.0, "front to the obstacle while standing: at most");
  ar("sign_feature_reach_m", c.sign_feature_reach_m, "m", 0.0, 10.0,
     "a stop / crosswalk / highway entrance sign prop with a painted stop line / crosswalk / highway section this near after it announces that one");
}

/// One rule over a run: how often it was judged and obeyed, and why it was broken.
struct RuleTally {
  int judged = 0;
  int obeyed = 0;
  std::vector<std::string> broken;      // "t 12.30 s: stop sign 1: stood 1.20 s (needs 3.00 s)"
  bool ok() const { return obeyed == judged; }
};

struct RuleResults {
  RuleTally stop, red_light, crosswalk, highway, obstacle;
  int rules_broken = 0;                 // judged rules with a breach
  bool any_judged = false;
};

/// What the judge needs of the car and the road.
struct JudgeGeometry {
  double front_from_truth_point_m = 0.13;  // m, front bumper ahead of the record's station point
  double length_m = 0.40;                  // m, front to rear bumper
  double road_length_m = 0.0;              // m, the loop's length (0: open road, no laps)
  double lane_center_m = -0.185;           // m, driving lane centre from the road centre
  double lane_half_width_m = 0.185;        // m
};

/// A prop with its station along the road (m, in [0, road length)) and offset from the centre.
struct PropOnRoad {
  tracks::Prop prop;                       // sizes resolved
  double station_m = 0.0;
  double offset_m = 0.0;
};
/// The scenario's props on the road: placed by station, or projected when given in world
/// coordinates.
std::vector<PropOnRoad> props_on_road(const std::vector<tracks::Prop>& props, const tracks::Road& road);

/// The painted features and the pedestrians the judge sees (stations in [0, road length)).
struct JudgeMarks {
  struct StopLine {
    int index = 0;                         // in the road's stop_lines
    double station_m = 0.0;                // near edge
  };
  struct Crosswalk {
    int index = 0;                         // in the road's crosswalks
    double station_m = 0.0;                // near edge of the stripes
    double length_m = 0.35;                // along the road
  };
  struct Pedestrian {
    int id = 0;
    double station_m = 0.0;                // the line it walks on
  };
  struct Highway {
    int index = 0;                         // in the road's highway sections
    double station_m = 0.0;                // start of the section
    double length_m = 0.0;                 // along the road
  };
  std::vector<StopLine> stop_lines;
  std::vector<Crosswalk> crosswalks;
  std::vector<Highway> highway;
  std::vector<Pedestrian> pedestrians;
  std::vector<ActorRecord> actors;         // the pedestrians' truth, per control tick (same t_s as the rows)
};
/// The road's stop lines, crosswalks and highway sections, with the scenario's pedestrians and
/// their records.
JudgeMarks judge_marks(const tracks::Road& road, const std::vector<JudgeMarks::Pedestrian>& pedestrians,
                       std::vector<ActorRecord> actors);

/// Judges the record.
RuleResults judge_rules(const std::vector<TickRecord>& rows, const std::vector<PropOnRoad>& props,
                        const JudgeGeometry& geometry, const JudgeConfig& config, const JudgeMarks& marks = {});

}  // namespace auriga::sim
