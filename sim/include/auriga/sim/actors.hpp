// Actors of a scenario: stopped cars in the lane (static obstacles) and pedestrian figures that
// stand beside or cross the road on a schedule.
//
//   actors:
//     obstacles:                    # a stopped car: a box sized like the robot
//       - {id: 30, station_m: 4.0}  # in the driving lane's centre, along the road
//     pedestrians:
//       - id: 40
//         station_m: 6.0            # the line it crosses on, across the road
//         from_offset_m: -0.55      # where it waits first (m from the road centre, left +)
//         to_offset_m: 0.55         # the other end
//         schedule_s: [2.0, 9.0]    # departures: at each it walks to the other end and waits there
//         speed_mps: 0.25
//
// An obstacle becomes a Box prop (sim, render and the ToF rays treat it as one). A pedestrian is
// a kinematic box in Bullet, moved every physics tick to its scheduled pose (so the car's contact
// with it counts and the ToF rays see it), and an articulated figure in the renderer
// (render::add_pedestrian), posed at each frame's capture time.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// A stopped car in the lane: a box sized like the robot (0.40 x 0.19 x 0.12 m).
struct ObstacleSpec {
  int id = 0;                       // unique among props and actors; reported in contacts
  double station_m = 0.0;           // m along the centerline of the footprint centre
  double lateral_m = 0.0;           // m from the driving lane's centre, left positive
  double yaw_deg = 0.0;             // deg, relative to the road heading there
  double length_m = 0.40;           // along the road
  double width_m = 0.19;            // across it
  double height_m = 0.12;
  std::array<double, 3> color_rgb = {0.12, 0.30, 0.70};  // linear RGB 0..1 (a blue casing)
};
template <class Ar>
void fields(Ar& ar, ObstacleSpec& c) {
  ar("id", c.id, "", 0, 1000000, "unique id among props and actors, reported in contacts");
  ar("station_m", c.station_m, "m", 0, 1e6, "station of the footprint centre (within the road's length)");
  ar("lateral_m", c.lateral_m, "m", -10, 10, "offset from the driving lane's centre, left +");
  ar("yaw_deg", c.yaw_deg, "deg", -180, 180, "yaw relative to the road heading");
  ar("length_m", c.length_m, "m", 0.01, 10, "length along the road");
  ar("width_m", c.width_m, "m", 0.01, 10, "width across the road");
  ar("height_m", c.height_m, "m", 0.01, 10, "height");
  ar("color_rgb", c.color_rgb, "", 0, 1, "colour, linear RGB");
}

/// A pedestrian figure on a line across the road at `station_m`, between two lateral offsets.
/// The BFMC rulebook names a pedestrian doll but not its size: 0.25 m tall by default.
struct PedestrianSpec {
  int id = 0;                       // unique among props and actors; reported in contacts
  double station_m = 0.0;           // m: station of the line it walks on (across the road)
  double from_offset_m = -0.55;     // m from the road centre (left +): where it stands at t = 0
  double to_offset_m = 0.55;        // m: the other end of its walk
  std::vector<double> schedule_s;   // s, increasing: departure times; at each it walks to the other
                                    // end (from -> to, then back, ...) and waits there; empty: it stands
  double speed_mps = 0.25;          // walking speed
  double height_m = 0.25;           // figure height
  double width_m = 0.10;            // shoulder width (collision box across its walking direction)
  double depth_m = 0.06;            // collision box along its walking direction
};
template <class Ar>
void fields(Ar& ar, PedestrianSpec& c) {
  ar("id", c.id, "", 0, 1000000, "unique id among props and actors, reported in contacts");
  ar("station_m", c.station_m, "m", 0, 1e6, "station of the line it crosses on (within the road's length)");
  ar("from_offset_m", c.from_offset_m, "m", -10, 10, "start of its walk, from the road centre (left +)");
  ar("to_offset_m", c.to_offset_m, "m", -10, 10, "other end of its walk, from the road centre (left +)");
  ar("schedule_s", c.schedule_s, "s", 0, 1e6,
     "departure times, increasing, each after the previous crossing ends: it walks to the other end and waits");
  ar("speed_mps", c.speed_mps, "m/s", 0.01, 5, "walking speed");
  ar("height_m", c.height_m, "m", 0.05, 2, "figure height (BFMC doll size unknown: 0.25 m)");
  ar("width_m", c.width_m, "m", 0.01, 1, "shoulder width (collision box across the walk)");
  ar("depth_m", c.depth_m, "m", 0.01, 1, "collision box along the walk");
}

/// Every actor of a scenario.
struct ActorsSpec {
  std::vector<ObstacleSpec> obstacles;
  std::vector<PedestrianSpec> pedestrians;
};
template <class Ar>
void fields(Ar& ar, ActorsSpec& c) {
  ar("obstacles", c.obstacles, "stopped cars in the lane (boxes sized like the robot), placed by station");
  ar("pedestrians", c.pedestrians, "pedestrian figures standing or crossing the road on a schedule");
}

/// An actor input that breaks a rule. `path` addresses the key ({"actors", "pedestrians", "0",
/// "schedule_s", "2"}): the scenario loader turns it into file:line:column.
struct ActorError : std::invalid_argument {
  ActorError(std::vector<std::string> p, const std::string& what);
  std::vector<std::string> path;
  std::string key() const;  // "actors.pedestrians[0].schedule_s[2]"
};

/// Checks the actors against the road and the ids of `props`: stations within the road's
/// length, obstacles with their centre on the road, schedules increasing with room for each
/// crossing, ids unique. Throws ActorError (message: "key: rule, got value").
void validate(const ActorsSpec& actors, const tracks::Road& road, const std::vector<tracks::Prop>& props);

/// The obstacles as Box props in world coordinates.
std::vector<tracks::Prop> obstacle_props(const ActorsSpec& actors, const tracks::Road& road);

/// Where a pedestrian is at one instant.
struct PedestrianState {
  double x_m = 0.0, y_m = 0.0;      // world, footprint centre
  double yaw_rad = 0.0;             // facing: its walking direction (the last one while it waits)
  double offset_m = 0.0;            // from the road centre, left positive
  bool walking = false;
  double walked_m = 0.0;            // distance walked since t = 0 (drives the gait)
  bool on_crosswalk = false;        // its footprint overlaps the painted road
  bool in_driving_lane = false;     // its footprint overlaps the driving lane (between its markings)
};

/// A pedestrian's walk resolved on the road: its state is a pure function of time.
class PedestrianPath {
 public:
  PedestrianPath(const PedestrianSpec& spec, const tracks::Road& road);
  PedestrianState at(double t_s) const;
  const PedestrianSpec& spec() const { return spec_; }
  double crossing_s() const { return crossing_s_; }  // s: duration of one crossing

 private:
  PedestrianSpec spec_;
  Eigen::Vector2d from_, to_;        // world ends of the walk
  double heading_ = 0.0;             // road heading at the station
  double crossing_s_ = 0.0;
  double road_half_m_ = 0.0;         // the painted road's half width
  double lane_lo_m_ = 0.0, lane_hi_m_ = 0.0;  // the driving lane's edges (offsets of its markings' inner edges)
};

}  // namespace auriga::sim
