// Road features placed by station along a road: BFMC parallel parking zones (bays, parked
// cars, the parking sign), stop lines, crosswalks (zebra stripes) and highway sections.
//
// A feature is data (`RoadFeatures`, serialised in road.yaml and settable from a scenario's
// `track.features`); this header also gives its geometry (bays, paint rectangles), the props it
// puts in the world (parked cars as boxes, signs) and ground-truth queries ("the next stop line
// ahead of station s"). Stations are along the centerline in the driving direction (m);
// lateral offsets are from the road's centre, left positive.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/props.hpp"

namespace auriga::tracks {

class Road;

/// Which side of the road a parking zone lies on (the car's side when driving the road's
/// direction in its driving lane).
enum class RoadSide { Right, Left };

/// The sign a feature puts before itself, BFMC style: right of the road, facing the
/// oncoming car, `distance_m` before the feature's first station.
struct FeatureSign {
  bool enabled = true;       // place the sign
  double distance_m = 0.30;  // m: from the sign's pillar to the feature's start, along the road
  double offset_m = 0.06;    // m: from the road's right outer edge outward to the pillar
  bool operator==(const FeatureSign&) const = default;
};
template <class Ar>
void fields(Ar& ar, FeatureSign& c) {
  ar("enabled", c.enabled, "", 0, 1, "place the sign before the feature");
  ar("distance_m", c.distance_m, "m", 0, 10, "sign pillar to the feature's first station, along the road");
  ar("offset_m", c.offset_m, "m", 0, 2, "sign pillar beyond the road's right outer edge");
}

/// One parked car in a bay: a box (static Bullet body, seen by the camera and the ToF rays).
struct ParkedCar {
  int bay = 0;                   // bay index from the zone's start, 0 .. bay_count - 1
  double offset_long_m = 0.0;    // m: from the bay's centre along the road (driving direction +)
  double offset_lat_m = 0.0;     // m: from the bay's centre, left +
  double yaw_deg = 0.0;          // deg: relative to the road's heading, left +
  double length_m = 0.40;        // m: box extents (the AurigaBot's size)
  double width_m = 0.19;
  double height_m = 0.12;
  std::array<double, 3> color_rgb = {0.15, 0.25, 0.75};  // linear RGB 0..1
  bool operator==(const ParkedCar&) const = default;
};
template <class Ar>
void fields(Ar& ar, ParkedCar& c) {
  ar("bay", c.bay, "", 0, 1000, "bay index from the zone's start");
  ar("offset_long_m", c.offset_long_m, "m", -1, 1, "from the bay's centre along the road, driving direction +");
  ar("offset_lat_m", c.offset_lat_m, "m", -1, 1, "from the bay's centre, left +");
  ar("yaw_deg", c.yaw_deg, "deg", -90, 90, "relative to the road heading, left +");
  ar("length_m", c.length_m, "m", 0.01, 5, "box length");
  ar("width_m", c.width_m, "m", 0.01, 5, "box width");
  ar("height_m", c.height_m, "m", 0.01, 5, "box height");
  ar("color_rgb", c.color_rgb, "", 0, 1, "box colour, linear RGB");
}

/// BFMC parallel parking: `bay_count` bays in a row beside the road on a straight, each
/// `bay_length_m` long between its end lines and `bay_depth_m` deep between the road's edge
/// marking and the zone's outer line; end lines and the outer line are `line_width_m` wide.
/// The zone runs from `station_m` (the start of its first end line) over
/// bay_count * (bay_length_m + line_width_m) + line_width_m.
struct ParkingZone {
  double station_m = 0.0;        // m: start of the zone along the centerline
  int bay_count = 4;             // bays in the row
  RoadSide side = RoadSide::Right;
  double bay_length_m = 0.765;   // m: between the inner edges of the bay's end lines (BFMC)
  double bay_depth_m = 0.35;     // m: between the edge marking's outer edge and the outer line's inner edge
  double line_width_m = 0.02;    // m: bay lines
  FeatureSign sign;              // the parking sign before the zone
  std::vector<ParkedCar> cars;   // cars placed by hand
  // random fill: each bay without a car of `cars` gets one with this probability, with a
  // longitudinal offset, lateral offset and yaw uniform in +-the jitters, drawn from fill_seed
  double fill_probability = 0.0;
  std::uint64_t fill_seed = 1;
  double fill_long_jitter_m = 0.0;   // m
  double fill_lat_jitter_m = 0.0;    // m
  double fill_yaw_jitter_deg = 0.0;  // deg
  bool operator==(const ParkingZone&) const = default;

  /// m: the zone's length along the road.
  double length_m() const { return bay_count * (bay_length_m + line_width_m) + line_width_m; }
};
template <class Ar>
void fields(Ar& ar, ParkingZone& c) {
  ar("station_m", c.station_m, "m", 0, 1e6, "start of the zone (its first end line) along the centerline");
  ar("bay_count", c.bay_count, "", 1, 100, "bays in the row");
  ar.choice("side", c.side, {{"right", RoadSide::Right}, {"left", RoadSide::Left}}, "side of the road");
  ar("bay_length_m", c.bay_length_m, "m", 0.05, 10, "bay length between its end lines (BFMC 0.765)");
  ar("bay_depth_m", c.bay_depth_m, "m", 0.05, 5, "bay depth between the road's edge marking and the outer line");
  ar("line_width_m", c.line_width_m, "m", 0.005, 0.2, "width of the bay lines");
  ar("sign", c.sign, "the parking sign before the zone");
  ar("cars", c.cars, "parked cars placed by hand");
  ar("fill_probability", c.fill_probability, "", 0, 1, "random fill: chance of a car in each other bay");
  ar("fill_seed", c.fill_seed, "", 0, 1.8e19, "random fill: seed");
  ar("fill_long_jitter_m", c.fill_long_jitter_m, "m", 0, 1, "random fill: longitudinal offset up to +-this");
  ar("fill_lat_jitter_m", c.fill_lat_jitter_m, "m", 0, 1, "random fill: lateral offset up to +-this");
  ar("fill_yaw_jitter_deg", c.fill_yaw_jitter_deg, "deg", 0, 45, "random fill: yaw up to +-this");
}

/// A white transverse line across a lane (where a stop sign asks the car to stop).
struct StopLine {
  double station_m = 0.0;   // m: the line's near edge (the side the car comes from)
  double width_m = 0.02;    // m: along the road
  int lane = -1;            // lane it crosses (-1 = the driving lane)
  FeatureSign sign;         // the stop sign before it
  bool operator==(const StopLine&) const = default;
};
template <class Ar>
void fields(Ar& ar, StopLine& c) {
  ar("station_m", c.station_m, "m", 0, 1e6, "near edge of the line along the centerline");
  ar("width_m", c.width_m, "m", 0.005, 0.5, "line width along the road");
  ar("lane", c.lane, "", -1, 5, "lane it crosses (-1: the driving lane)");
  ar("sign", c.sign, "the stop sign before the line");
}

/// Which lanes a crosswalk spans.
enum class CrosswalkSpan { AllLanes, DrivingLane };

/// Zebra stripes across the road: stripes parallel to the road, `length_m` long, each
/// `stripe_width_m` wide with `gap_m` between them, centred in each lane (BFMC: 35 cm, 3 cm,
/// 4 cm: five stripes per 35 cm lane).
struct Crosswalk {
  double station_m = 0.0;       // m: near edge of the stripes
  double length_m = 0.35;       // m: along the road
  double stripe_width_m = 0.03; // m
  double gap_m = 0.04;          // m: between stripes
  CrosswalkSpan span = CrosswalkSpan::AllLanes;
  FeatureSign sign;             // the crosswalk sign before it
  bool operator==(const Crosswalk&) const = default;
};
template <class Ar>
void fields(Ar& ar, Crosswalk& c) {
  ar("station_m", c.station_m, "m", 0, 1e6, "near edge of the stripes along the centerline");
  ar("length_m", c.length_m, "m", 0.05, 5, "stripe length along the road");
  ar("stripe_width_m", c.stripe_width_m, "m", 0.005, 1, "stripe width");
  ar("gap_m", c.gap_m, "m", 0.005, 1, "gap between stripes");
  ar.choice("span", c.span, {{"all_lanes", CrosswalkSpan::AllLanes}, {"driving_lane", CrosswalkSpan::DrivingLane}},
            "lanes the crosswalk spans");
  ar("sign", c.sign, "the crosswalk sign before it");
}

/// A station range where the road has the BFMC highway layout (LaneLayout::highway with the
/// road's lane count and driving lane): 0.37 m lanes, 4 cm lines, 9/9 cm dashes.
struct HighwaySection {
  double station_m = 0.0;   // m: start of the section
  double length_m = 2.0;    // m
  FeatureSign sign;         // highway entrance sign before it, highway exit sign before its end
  bool operator==(const HighwaySection&) const = default;
};
template <class Ar>
void fields(Ar& ar, HighwaySection& c) {
  ar("station_m", c.station_m, "m", 0, 1e6, "start of the section along the centerline");
  ar("length_m", c.length_m, "m", 0.1, 1e6, "length of the section");
  ar("sign", c.sign, "highway entrance sign before the start, highway exit sign before the end");
}

/// Every feature of a road.
struct RoadFeatures {
  std::vector<ParkingZone> parking;
  std::vector<StopLine> stop_lines;
  std::vector<Crosswalk> crosswalks;
  std::vector<HighwaySection> highway;
  bool operator==(const RoadFeatures&) const = default;
  bool empty() const { return parking.empty() && stop_lines.empty() && crosswalks.empty() && highway.empty(); }
};
template <class Ar>
void fields(Ar& ar, RoadFeatures& c) {
  ar("parking", c.parking, "parallel parking zones");
  ar("stop_lines", c.stop_lines, "stop lines across a lane");
  ar("crosswalks", c.crosswalks, "zebra crosswalks");
  ar("highway", c.highway, "highway sections (BFMC highway lane layout)");
}

/// Bad features: `key` is the path below the features ("parking[0].cars[1].bay"), what() the
/// rule broken ("parking[0].cars[1]: overlaps parking[0].cars[0]").
class FeatureError : public std::invalid_argument {
 public:
  FeatureError(std::string key, const std::string& what) : std::invalid_argument(what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// Checks `features` against `road`: zones on straights and inside the road (not across an
/// open road's end), bays at least as long and deep as their cars, cars clear of each other
/// and of the lane, features clear of each other, highway sections not overlapping. Throws
/// FeatureError naming the key.
void validate_features(const RoadFeatures& features, const Road& road);

/// A rectangle in the road's own coordinates (station along, lateral across).
struct StationBox {
  double station_begin_m = 0.0;  // may exceed the road's length on a loop (wraps)
  double station_end_m = 0.0;
  double lateral_min_m = 0.0;    // from the road's centre, left +
  double lateral_max_m = 0.0;
};

/// One bay of a zone.
struct Bay {
  int zone = 0;
  int index = 0;
  StationBox box;             // between the inner edges of its lines
  Eigen::Vector2d center_m;   // world position of the bay's centre
  double heading_rad = 0.0;   // road heading there (the bay's long axis, driving direction)
};
/// The bays of zone `zone` of the road's features.
std::vector<Bay> parking_bays(const Road& road, int zone);

/// A parked car as placed in the world.
struct PlacedCar {
  int zone = 0;
  int bay = 0;
  int prop_id = 0;              // id of its Box prop
  Eigen::Vector2d center_m;     // world footprint centre
  double yaw_rad = 0.0;         // world heading of its long axis
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;
  std::array<Eigen::Vector2d, 4> corners_m;  // world footprint corners (counter-clockwise)
  StationBox extent;            // its footprint's station and lateral range (true extents)
  std::array<double, 3> color_rgb{};
};
/// Every parked car of every zone (hand-placed ones first, then the random fill, per zone).
std::vector<PlacedCar> parked_cars(const Road& road);

/// Kinds of painted features, as their truth ids tell them apart.
enum class FeatureKind { ParkingLine, StopLine, Crosswalk };

/// One painted rectangle of a feature in road coordinates (drawn by the renderer and the map).
struct FeaturePaint {
  FeatureKind kind = FeatureKind::StopLine;
  int feature = 0;              // index in its list (zone, stop line, crosswalk)
  StationBox box;
};
/// Every painted rectangle of the road's features.
std::vector<FeaturePaint> feature_paint(const Road& road);

/// The extra mat (black road surface) a feature needs beyond the road's outer markings: a
/// parking zone's bays and their outer line (plus `margin_m` around them).
std::vector<StationBox> feature_mat(const Road& road, double margin_m);

/// Prop ids of features start here (scenario props must stay below).
inline constexpr int kFeaturePropIdBase = 100000;

/// The props the features put in the world, ids from kFeaturePropIdBase on: every zone's
/// sign and parked cars (boxes), the stop, crosswalk and highway signs.
std::vector<Prop> feature_props(const Road& road);

/// A feature ahead of a station (ground truth for the metrics).
struct FeatureAhead {
  int index = 0;                 // in its list
  double station_begin_m = 0.0;  // in [0, length)
  double station_end_m = 0.0;    // station_begin_m + its length (may exceed length on a loop)
  double distance_m = 0.0;       // from the query station to station_begin_m along the road (>= 0)
};
/// The next stop line, crosswalk, parking zone or highway section whose start is at or ahead
/// of station `s` within `max_ahead_m` (wrapping on a loop); empty when none.
std::optional<FeatureAhead> next_stop_line(const Road& road, double s, double max_ahead_m = 1e9);
std::optional<FeatureAhead> next_crosswalk(const Road& road, double s, double max_ahead_m = 1e9);
std::optional<FeatureAhead> next_parking_zone(const Road& road, double s, double max_ahead_m = 1e9);
std::optional<FeatureAhead> next_highway_section(const Road& road, double s, double max_ahead_m = 1e9);
/// Whether station s lies in a highway section.
bool in_highway(const Road& road, double s);

}  // namespace auriga::tracks
