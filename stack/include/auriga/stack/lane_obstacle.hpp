// A camera cue for something standing in the driving lane ahead (a pedestrian doll, a stopped
// car): the behaviour layer's second obstacle sensor beside the front ToF, which sees only along
// its narrow beam.
//
// The ground ahead is sampled on a metric grid (vehicle-frame x forward, y left, as the
// bird's-eye view's) straight from the raw camera frame: the grid's image positions are
// computed once from the camera model (Preprocessor::ground_to_raw, distortion included), so a
// frame costs one look-up per sample. Per grid row x the detector looks at a corridor
// `corridor_half_width_m` to each side of the lane estimate's ideal path y(x) (inside the lane,
// clear of its markings; a straight corridor without a valid estimate). The path's offset at the
// nearest row is clamped to `max_path_offset_m` (the car keeps its lane within a few cm; a
// single frame's fit thrown off by glare or by the object itself would move the corridor off it). The corridor of a free
// lane is road and paint: the road is dark slate (value below `value_min` in every lighting
// preset) and the paint white (saturation below `saturation_min`, also under coloured light and
// in glare: a glare patch is bright but grey). A sample is "object" when it is bright and
// coloured (value >= value_min, saturation >= saturation_min and chroma = value - min(B, G, R)
// >= chroma_min, HSV on 0..255: the dark road's sensor noise makes saturated but faint samples). A row is
// blocked when at least `row_fill_min` of its corridor samples are object. An upright object
// projected onto the ground plane covers every row from its foot outward (its top rises above
// the camera's ground rays), so:
//
//   obstacle   the nearest blocked row from which blocked rows continue (gaps of at most
//              `max_gap_m`) for at least `min_length_m`; its distance is that row's near edge
//              (the object's foot on the ground plane). A stop line (2 cm, white), a zebra's
//              stripes (white), bay lines and lane markings (outside the corridor, white) are
//              never object samples.
//
// Limits: a grey or black object (a grey parked car in the lane) is not seen (no colour): the
// ToF remains the last line. Rows beyond the lane estimate's data by more than `path_reach_m`,
// or whose corridor leaves the grid, are not looked at. No allocation per frame, no exceptions.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/lane.hpp"
#include "auriga/stack/preprocess.hpp"

namespace auriga::stack {

/// Keys of the camera obstacle cue (`stack.behaviour.camera_obstacle.*`).
struct LaneObstacleConfig {
  bool enabled = true;                  // run it (with the behaviour layer)
  double x_min_m = 0.45;                // m, nearest grid row (vehicle-frame x; the view starts 0.24 m ahead of the camera)
  double x_max_m = 1.40;                // m, farthest grid row (farther, a single frame's lane fit can bend into the bays)
  double row_m = 0.01;                  // m, grid step along x
  double col_m = 0.01;                  // m, grid step along y
  double grid_half_width_m = 0.70;      // m, the grid's lateral extent each side of the vehicle axis
  double corridor_half_width_m = 0.09;  // m, each side of the lane's ideal path (lane 0.35 m)
  double value_min = 40.0;              // 0..255, HSV value of an object sample, at least
  double saturation_min = 0.35;         // 0..1, HSV saturation of an object sample, at least
  double chroma_min = 25.0;             // 0..255, max - min of its B, G, R, at least (the dark road's noise has less)
  double row_fill_min = 0.15;           // object samples of a row's corridor for a blocked row
  double min_length_m = 0.06;           // m, blocked rows beyond the foot, at least
  double max_gap_m = 0.02;              // m, free rows allowed inside that run
  double max_path_offset_m = 0.06;      // m, the path's offset at x_min_m is clamped to +-this (its shape kept)
  double path_reach_m = 0.20;           // m, rows beyond the lane fit's data by more are not looked at
};
void validate(const LaneObstacleConfig& c);
template <class Ar>
void fields(Ar& ar, LaneObstacleConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "look for coloured upright objects in the lane corridor ahead (camera)");
  ar("x_min_m", c.x_min_m, "m", 0.05, 10.0, "nearest ground row looked at (vehicle-frame x)");
  ar("x_max_m", c.x_max_m, "m", 0.1, 10.0, "farthest ground row looked at (vehicle-frame x)");
  ar("row_m", c.row_m, "m", 0.002, 0.1, "ground grid step along x");
  ar("col_m", c.col_m, "m", 0.002, 0.1, "ground grid step across");
  ar("grid_half_width_m", c.grid_half_width_m, "m", 0.05, 5.0, "ground grid extent each side of the vehicle axis");
  ar("corridor_half_width_m", c.corridor_half_width_m, "m", 0.01, 1.0, "corridor each side of the lane's ideal path");
  ar("value_min", c.value_min, "", 0.0, 255.0, "HSV value (0..255) of an object sample, at least");
  ar("saturation_min", c.saturation_min, "", 0.0, 1.0, "HSV saturation (0..1) of an object sample, at least");
  ar("chroma_min", c.chroma_min, "", 0.0, 255.0, "max - min of an object sample's B, G, R (0..255), at least");
  ar("row_fill_min", c.row_fill_min, "", 0.01, 1.0, "object fraction of a row's corridor for a blocked row");
  ar("min_length_m", c.min_length_m, "m", 0.0, 2.0, "blocked rows beyond the object's foot, at least");
  ar("max_gap_m", c.max_gap_m, "m", 0.0, 0.5, "free rows allowed inside that run");
  ar("max_path_offset_m", c.max_path_offset_m, "m", 0.0, 1.0,
     "the ideal path's offset at the nearest row, clamped to +-this (a lane fit thrown off by the object itself)");
  ar("path_reach_m", c.path_reach_m, "m", 0.0, 5.0, "rows beyond the lane fit's data by more are not looked at");
}

/// What one frame shows in the lane ahead.
struct LaneObstacle {
  bool found = false;
  double x_m = 0.0;          // m, vehicle-frame x of the object's foot (near edge of its first blocked row)
  double fill = 0.0;         // mean object fraction of its blocked rows
  double looked_to_m = 0.0;  // m, vehicle-frame x of the farthest row looked at
};

/// Finds a coloured upright object in the lane corridor of a raw camera frame.
class LaneObstacleDetector {
 public:
  /// Builds the ground grid's image positions from `geometry`'s camera model (the lane
  /// pipeline's preprocessor). Throws std::invalid_argument on a bad config.
  LaneObstacleDetector(const LaneObstacleConfig& config, const Preprocessor& geometry);
  /// `frame`: the raw BGR8 camera frame of the preprocessor's image size (else nothing found);
  /// `lane`: that frame's lane estimate (its ideal path centres the corridor).
  LaneObstacle detect(const cv::Mat& frame, const LaneEstimate& lane);
  /// The corridor's centre (vehicle-frame y, m) at forward distance x for this lane estimate
  /// (NaN beyond the rows it looks at: past the fit's data by more than path_reach_m).
  double corridor_y(const LaneEstimate& lane, double x_m) const;
  const LaneObstacleConfig& config() const { return config_; }
  /// Per grid row of the last detect(): object fraction of its corridor (-1: not looked at).
  const std::vector<float>& row_fill() const { return fill_; }

 private:
  LaneObstacleConfig config_;
  cv::Size image_size_;
  int rows_ = 0, cols_ = 0, half_ = 0;    // grid size; corridor half width in columns
  std::vector<int> pixel_;               // per grid cell (row-major, row 0 nearest): raw pixel index, -1 outside
  std::vector<float> fill_;
};

}  // namespace auriga::stack
