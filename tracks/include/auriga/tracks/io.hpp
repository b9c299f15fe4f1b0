// Road files and exports: road YAML (round-trips), centerline CSV, top-down map PNG.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/road.hpp"

namespace auriga::tracks {

/// Bad road file: the message starts with "file:line:column: key.path: ".
class RoadFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// YAML text of a road; `road_from_yaml(road_to_yaml(r)) == r` exactly.
std::string road_to_yaml(const Road& road);
/// Parses a road; `source` names the file in error messages. Unknown keys are errors.
Road road_from_yaml(const std::string& text, const std::string& source = "<road>");
Road load_road(const std::filesystem::path& file);
/// The ground truth of the road's features as YAML: zones, bays (station box, centre pose),
/// parked cars (pose, extents, station box, prop id), stop lines, crosswalks, highway sections,
/// the features' signs. A run writes it as features.yaml.
std::string features_truth_yaml(const Road& road);
/// Written to a temporary file, then renamed.
void save_road(const Road& road, const std::filesystem::path& file);

/// station_m,x_m,y_m,heading_rad,curvature_1pm every `step_m` (and at every segment end).
void write_centerline_csv(const Road& road, const std::filesystem::path& file, double step_m = 0.05);

/// Options of the top-down map image.
struct MapOptions {
  double pixels_per_m = 200.0;   // image scale
  double border_m = 0.5;         // space around the road
  /// Optional driven trajectory (world points), drawn over the road.
  std::vector<Eigen::Vector2d> trajectory;
  std::string title;             // drawn in the top-left corner when not empty
};

/// Markings at true scale, a scale bar, the start pose and the driving direction.
void write_map_png(const Road& road, const std::filesystem::path& file, const MapOptions& options = {});

/// Writes `bytes` to `file` through a temporary file in the same folder and a rename,
/// so a reader never sees a half-written file.
void write_file_atomic(const std::filesystem::path& file, const std::string& bytes);

}  // namespace auriga::tracks
