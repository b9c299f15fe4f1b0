// Transverse road markings in the bird's-eye view: stop lines and zebra crosswalks in the lane
// ahead (the behaviour layer's second cue beside the signs).
//
// The detector reads the binary bird's-eye image of the lane pipeline (0 / 255, the
// preprocessor's output) inside a corridor along the vehicle's x axis, `corridor_half_width_m`
// to each side (inside the lane, clear of its markings), from the bottom row up to
// `max_x_m` (vehicle-frame x, as the bird's-eye view's). Distances are the vehicle
// frame's x (BirdsEye), not the camera's. Per row it takes the white fraction of the corridor
// and the white runs across it.
//
//   stop line   a band of rows, at most band_max_m thick, each at least line_fill_min white,
//               with the rows clear_m below and above it at most clear_fill_max white (an
//               isolated transverse stripe, not a blob or a zebra), and straight across the
//               corridor: the band's centre in the corridor's left and right thirds differ
//               by at most max_tilt_m (a lane marking curving across the view in a sharp turn
//               crosses it at a slant). Its distance is the band's near edge.
//   crosswalk   zebra stripes run along the road: at least zebra_min_length_m of rows whose
//               corridor holds >= zebra_min_stripes white runs each zebra_stripe_min_m ..
//               zebra_stripe_max_m wide (or whose whole row holds >= zebra_wide_min_stripes:
//               low sun breaks the stripes ahead of the car). Its distance is the first such
//               row from the bottom.
//
// A zebra's rows are each only ~3/7 white, so it is never a stop line; a stop line is one run
// across the corridor, so it is never a zebra. No allocation beyond a per-row buffer, no
// exceptions: an unusable image gives nothing found.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/preprocess.hpp"

namespace auriga::stack {

/// Keys of the road-marking detector (`stack.behaviour.marks.*`).
struct RoadMarksConfig {
  bool enabled = true;                 // run it (with the behaviour layer)
  double corridor_half_width_m = 0.12; // m, each side of the vehicle axis (lane 0.35 m, markings at +-0.175)
  double max_x_m = 1.5;         // m, farthest row looked at (vehicle-frame x)
  // stop line
  double line_fill_min = 0.7;          // white fraction of the corridor in each row of the band
  double band_max_m = 0.06;            // m, thickest band (BFMC line 2 cm, seen blurred)
  double clear_m = 0.04;               // m, rows this far below and above the band must be dark
  double clear_fill_max = 0.3;         // their white fraction, at most
  double max_tilt_m = 0.02;            // m, the band's centre row left third vs right third
  // zebra
  int zebra_min_stripes = 3;           // white runs across the corridor in a zebra row
  int zebra_wide_min_stripes = 5;      // or this many across the whole bird's-eye row (0: off)
  double zebra_grow_m = 0.15;          // m, the mask reaches on this far while whole rows hold >= 3 stripe-wide runs
  double zebra_stripe_min_m = 0.015;   // m, narrowest run counted as a stripe
  double zebra_stripe_max_m = 0.05;    // m, widest
  double zebra_min_length_m = 0.12;    // m, zebra rows (not necessarily consecutive by 1 row) over this length
  bool mask_zebra = true;              // clear a zebra's stripes from the image the lane trackers see
  double mask_margin_m = 0.02;         // m, rows beyond the zebra's ends cleared too (blurred stripe ends)
  double keep_width_m = 0.025;         // m, width kept along a marking that crosses the zebra (BFMC line 2 cm)
};
void validate(const RoadMarksConfig& c);
template <class Ar>
void fields(Ar& ar, RoadMarksConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "look for stop lines and zebra crosswalks in the bird's-eye view");
  ar("corridor_half_width_m", c.corridor_half_width_m, "m", 0.02, 1.0, "corridor each side of the vehicle axis");
  ar("max_x_m", c.max_x_m, "m", 0.1, 10.0, "farthest row looked at (vehicle-frame x, as the bird's-eye view)");
  ar("line_fill_min", c.line_fill_min, "", 0.05, 1.0, "white fraction of each row of a stop line's band");
  ar("band_max_m", c.band_max_m, "m", 0.005, 0.5, "thickest stop-line band");
  ar("clear_m", c.clear_m, "m", 0.0, 0.5, "rows this far below and above the band must be dark");
  ar("clear_fill_max", c.clear_fill_max, "", 0.0, 1.0, "white fraction of those rows, at most");
  ar("max_tilt_m", c.max_tilt_m, "m", 0.0, 0.5, "band centre row, corridor's left third vs right third");
  ar("zebra_min_stripes", c.zebra_min_stripes, "", 1, 50, "white runs across the corridor in a zebra row");
  ar("zebra_wide_min_stripes", c.zebra_wide_min_stripes, "", 0, 100,
     "or this many runs across the whole bird's-eye row (glare breaks the stripes ahead, not beside; 0: off)");
  ar("zebra_stripe_min_m", c.zebra_stripe_min_m, "m", 0.001, 0.5, "narrowest run counted as a zebra stripe");
  ar("zebra_stripe_max_m", c.zebra_stripe_max_m, "m", 0.001, 0.5, "widest run counted as a zebra stripe");
  ar("zebra_min_length_m", c.zebra_min_length_m, "m", 0.01, 2.0, "zebra rows must span this length");
  ar("mask_zebra", c.mask_zebra, "", 0, 1, "clear a zebra's stripes (not the markings crossing it) before lane tracking");
  ar("mask_margin_m", c.mask_margin_m, "m", 0.0, 0.2, "rows beyond the zebra's ends cleared too");
  ar("keep_width_m", c.keep_width_m, "m", 0.005, 0.2, "width kept along a marking that crosses the zebra");
  ar("zebra_grow_m", c.zebra_grow_m, "m", 0.0, 1.0,
     "the zebra mask reaches on this far beyond the zebra rows while whole rows hold >= 3 stripe-wide runs (0: off)");
}

/// What one bird's-eye image shows.
struct RoadMarks {
  bool stop_line = false;
  double stop_line_x_m = 0.0;          // m, vehicle-frame x of the line's near edge (BirdsEye's x)
  double stop_line_fill = 0.0;         // mean white fraction of its band
  bool crosswalk = false;
  double crosswalk_x_m = 0.0;          // m, vehicle-frame x of the zebra's first row from the bottom
  double crosswalk_length_m = 0.0;     // m, zebra rows seen (their span)
  int crosswalk_row_near = -1;         // bird's-eye rows of the zebra: nearest (bottom) ...
  int crosswalk_row_far = -1;          // ... and farthest (top)
  int mask_row_near = -1;              // rows the zebra mask clears (the zebra rows, reached on: zebra_grow_m)
  int mask_row_far = -1;
};

/// Finds stop lines and zebras in `binary` (CV_8UC1, size of `geometry`).
class RoadMarksDetector {
 public:
  explicit RoadMarksDetector(const RoadMarksConfig& config);
  RoadMarks detect(const cv::Mat& binary, const BirdsEye& geometry);
  /// Clears a zebra found by detect() from `binary` for the lane trackers (its stripes look like
  /// markings and pull the base points and ribbons off the lane): in the zebra's rows (and
  /// `mask_margin_m` around them) every white pixel goes, except those within `keep_width_m` / 2
  /// of a marking crossing it: a line joining a white run in the 6 rows below the zebra to one in
  /// the 6 rows above, no steeper than 0.5 columns per row (the lane markings cross a
  /// crosswalk, its stripes end at it). Returns the pixels cleared.
  int mask_zebra(cv::Mat& binary, const BirdsEye& geometry, const RoadMarks& marks) const;
  const RoadMarksConfig& config() const { return config_; }

 private:
  RoadMarksConfig config_;
  std::vector<double> fill_;          // per row: white fraction of the corridor
  std::vector<char> zebra_;           // per row: a zebra row
  struct KeepLine {
    double col, row, slope;           // px: a point, and columns per row up the image
  };
  struct BandRun {
    double col, row, slope;           // px; columns per row up the image
    bool has_slope;
  };
  mutable std::vector<int> col_n_;
  mutable std::vector<BandRun> below_, above_;
  mutable std::vector<KeepLine> keep_lines_;
};

}  // namespace auriga::stack
