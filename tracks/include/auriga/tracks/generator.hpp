// Procedural BFMC-style tracks and the named presets of the paper's scenarios.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "auriga/tracks/road.hpp"

namespace auriga::tracks {

/// Road features the generator places on the straights of a loop (seeded, from its own random
/// stream: the loop's shape is the same as without them). Each feature keeps `clearance_m` from
/// the straight's ends and from the other features; its sign stands in front of it.
struct FeaturePlacement {
  int parking_zones = 0;            // parallel parking zones (right side)
  int parking_bays = 3;             // bays per zone
  double parking_fill_probability = 0.5;  // chance of a parked car in each bay
  int stop_lines = 0;
  int crosswalks = 0;
  int highway_sections = 0;
  double highway_length_m = 1.5;    // m: length of each highway section
  double clearance_m = 0.4;         // m: from a straight's ends and between features
  bool operator==(const FeaturePlacement&) const = default;
};
template <class Ar>
void fields(Ar& ar, FeaturePlacement& c) {
  ar("parking_zones", c.parking_zones, "", 0, 20, "parallel parking zones placed on straights (right side)");
  ar("parking_bays", c.parking_bays, "", 1, 20, "bays per placed zone");
  ar("parking_fill_probability", c.parking_fill_probability, "", 0, 1, "chance of a parked car in each placed bay");
  ar("stop_lines", c.stop_lines, "", 0, 50, "stop lines placed on straights");
  ar("crosswalks", c.crosswalks, "", 0, 50, "crosswalks placed on straights");
  ar("highway_sections", c.highway_sections, "", 0, 20, "highway sections placed on straights");
  ar("highway_length_m", c.highway_length_m, "m", 0.2, 100, "length of each placed highway section");
  ar("clearance_m", c.clearance_m, "m", 0, 10, "free road from a straight's ends and between placed features");
}

/// Settings of the procedural generator. Every field is validated by `validate`.
struct GeneratorConfig {
  double min_radius_m = 0.6;        // smallest turning radius of the centerline
  /// m, smallest radius of a lane a car drives in: the driving lane, and the lane it mirrors
  /// (driven the other way round the loop), so every turn keeps both at least this far from
  /// its centre; the centerline's radius is raised to this plus the lanes' offset where needed.
  /// 0: no bound (the centerline's min_radius_m alone). The simulator sets it to the vehicle's
  /// smallest turning radius times track.turn_radius_margin unless the scenario sets it.
  double min_lane_radius_m = 0.0;
  double max_radius_m = 3.0;        // largest radius used for arcs
  double min_length_m = 12.0;       // total loop length, lower bound
  double max_length_m = 30.0;       // total loop length, upper bound
  double min_straight_m = 0.3;      // shortest straight piece
  double max_straight_m = 3.0;      // longest straight piece
  double clothoid_length_m = 0.3;   // length of each curvature transition
  double margin_m = 0.3;            // free space beyond the painted road between non-adjacent parts
  int max_attempts = 2000;          // bounded search; exceeding it throws GenerationError
  LaneLayout layout;                // lanes of the generated road
  FeaturePlacement features;        // road features placed on the straights
};

/// Field list of the generator settings for the scenario loader.
template <class Ar>
void fields(Ar& ar, GeneratorConfig& c) {
  ar("min_radius_m", c.min_radius_m, "m", 0.05, 1000, "smallest turning radius of the centerline");
  ar("min_lane_radius_m", c.min_lane_radius_m, "m", 0, 1000,
     "smallest radius of the lanes driven (both directions); 0 = none (scenarios: from the vehicle)");
  ar("max_radius_m", c.max_radius_m, "m", 0.05, 1000, "largest radius used for arcs");
  ar("min_length_m", c.min_length_m, "m", 0.1, 10000, "total loop length, lower bound");
  ar("max_length_m", c.max_length_m, "m", 0.1, 10000, "total loop length, upper bound");
  ar("min_straight_m", c.min_straight_m, "m", 0.001, 1000, "shortest straight piece");
  ar("max_straight_m", c.max_straight_m, "m", 0.001, 1000, "longest straight piece");
  ar("clothoid_length_m", c.clothoid_length_m, "m", 0.001, 100, "length of each curvature transition");
  ar("margin_m", c.margin_m, "m", 0, 100, "free space beyond the painted road between non-adjacent parts");
  ar("max_attempts", c.max_attempts, "", 1, 1000000, "bounded search; exceeding it is an error");
  ar("layout", c.layout, "lanes of the generated road");
  ar("features", c.features, "road features placed on the straights (seeded)");
}

/// Places `placement` on the straights of `road` (seeded): the road with those features added
/// to its own. Throws GenerationError when the straights cannot hold them.
Road place_features(const Road& road, const FeaturePlacement& placement, std::uint64_t seed);

/// The generator could not meet its config within max_attempts.
class GenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws std::invalid_argument naming the field ("generator.min_radius_m = 0: must be > 0").
void validate(const GeneratorConfig& config);

/// Largest |offset| from the centerline of a lane driven on a generated road: the driving lane
/// and the lane that mirrors it (the same lane seen driving the other way round the loop).
double driven_lane_reach_m(const LaneLayout& layout);
/// The smallest centerline radius the generator uses: min_radius_m, raised so that the lanes
/// driven keep min_lane_radius_m.
double effective_min_radius_m(const GeneratorConfig& config);

/// A closed, non-self-intersecting loop with curvature continuous through clothoid
/// transitions; deterministic per seed. Throws GenerationError when it cannot.
Road generate(const GeneratorConfig& config, std::uint64_t seed);

/// Names of the built-in presets: "oval", "paper_fig8", "sharp_turns".
std::vector<std::string> preset_names();
/// A built-in road; throws std::invalid_argument listing the known names.
Road preset(const std::string& name);

}  // namespace auriga::tracks
