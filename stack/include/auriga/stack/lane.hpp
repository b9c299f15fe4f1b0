// Lane tracking on the binary bird's-eye image (paper section 2.1): base points, the paper's ribbon
// tracker, two baselines (sliding windows, DBSCAN), polynomial fitting and the lane pipeline.
//
// All parameters are in metres and converted with the bird's-eye scale; every output error is in
// metres or radians in the REP-103 vehicle frame (x forward, y left), see preprocess.hpp.
//
// Sign conventions of `LaneEstimate` (REP-103 lateral offset, as the ground truth of the simulator):
//  - distance_error_m > 0: the car is LEFT of the ideal path (the midline). It is the paper's "ideal
//    path at the bottom row minus the image centre" taken in image columns (columns grow to the
//    right), times metres per pixel: path right of the centre column = car left of the midline.
//    In vehicle coordinates: distance_error_m = -y_path(x_bottom).
//  - angle_error_rad > 0: the car's heading is rotated LEFT (counter-clockwise) of the road's
//    direction; then the road runs to the right in the vehicle frame: angle = -atan(dy_path/dx) at the
//    bottom row.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/preprocess.hpp"
#include "auriga/stack/road_marks.hpp"

namespace auriga::stack {

// ---------------------------------------------------------------------------------------------
// Base points (2.1.1)
//
// Our reading of the paper: "by performing a convolution of a predefined filter with the histogram
// of the lower third of the binary image, we partition the result into left and right lane regions
// separated by the highest convolution peak and determine the left-base and right-base points from
// the respective divisions of the histogram". The histogram counts white pixels per column over the
// lower third of the bird's-eye image. The predefined filter is a lane template: two boxes one
// marking wide, one lane width apart (centre to centre), so the convolution peaks where a pair of
// markings one lane apart sits, i.e. at the lane centre ("the shape's geometric center"). The highest
// peak splits the histogram into a left and a right part; in each part the base point is the highest
// column of the histogram smoothed by one marking box, searched within `search_half_width_m` of the
// split, and it counts only if it holds `min_pixels` white pixels. Ties between equal peaks (the
// template sees our lane and the neighbouring one equally) go to the peak nearest the image centre,
// where the car most likely is. With a single visible marking the template peaks half a lane to
// either side of it; the tie rule again picks the side nearer the car's centre, so the marking is
// classified left or right by where it is relative to the car.
// Beyond the paper (measured by `aurigasim eval lanes`, each with its paper-literal setting):
// the histogram is taken along the markings' direction (`shear_search_deg`: pixels carried down
// to the bottom row along the slope that concentrates the histogram most), so a car turned to
// the road does not smear its markings into the neighbours'; a base band must stand out of the
// histogram's mean band (`min_peak_contrast`).
// ---------------------------------------------------------------------------------------------

struct BasePointConfig {
  double lane_width_m = 0.37;          // m, centre to centre of the two markings of a lane
  double marking_width_m = 0.02;       // m, width of one marking (the filter's box)
  double search_half_width_m = 0.30;   // m, each base point lies within this of the split
  int min_pixels = 5;                  // white pixels a base column band needs (lower third)
  double start_band_m = 0.06;          // m, tracking starts at the lowest white pixel this near the base
  double region_fraction = 1.0 / 3.0;  // fraction of the image height used (the lower third)
  /// deg: the histogram is taken along the markings' direction, searched within +-this (0: the
  /// paper's column histogram). A car turned 15 deg to the road, or entering a curve, sees
  /// slanted markings whose column histogram smears into its neighbours'.
  double shear_search_deg = 30.0;
  double shear_step_deg = 3.0;         // deg, step of that search
  /// The lane is chosen among the template's peaks of at least this fraction of the highest:
  /// the one whose centre, carried down the markings' direction to the car (x = 0), lies
  /// nearest the car. 1 = the paper's highest peak. On a curve the car's own lane bends out of
  /// view and its peak is weaker than the neighbouring lane's.
  double own_lane_ratio = 1.0;
  /// A base point's band must hold this many times the mean band of the histogram.
  double min_peak_contrast = 3.0;
};

/// The two base points, in bird's-eye pixels: where tracking starts, the lowest white pixels within
/// `start_band_m` of the histogram's base columns in the lower third.
struct BasePoints {
  bool left_found = false;
  bool right_found = false;
  double left_col = 0.0;        // px
  double right_col = 0.0;       // px
  double left_row = 0.0;        // px
  double right_row = 0.0;       // px
  double split_col = 0.0;       // px, the chosen peak of the template response (bottom row)
  double slope = 0.0;           // columns per row up the image of the markings' direction
};

/// Reusable buffers of `find_base_points` (no allocation per frame once warmed up).
struct BasePointWorkspace {
  std::vector<int> histogram;
  std::vector<float> smooth, response;
  std::vector<cv::Point> pixels;
};

/// Base points of the binary (0/255, CV_8U) bird's-eye image. Never throws.
BasePoints find_base_points(const cv::Mat& binary, const BirdsEye& geometry, const BasePointConfig& config,
                            BasePointWorkspace& workspace);

// ---------------------------------------------------------------------------------------------
// Tracks: what every tracker returns
// ---------------------------------------------------------------------------------------------

/// One step of a tracker: the square/window centre and the heading it looked along.
struct TrackStep {
  cv::Point2f centre;           // bird's-eye px (col, row)
  float heading_rad = 0.0f;     // vehicle frame: 0 straight ahead (up the image), positive left
  int captured = 0;             // white pixels this step assigned to the lane (LaneTrack::pixels
                                // holds them step after step, when the counts add up to its size)
};

/// The pixels assigned to one lane marking and the steps that found them.
struct LaneTrack {
  bool found = false;                 // the tracker started on a base point
  std::vector<cv::Point> pixels;      // bird's-eye px assigned to this lane
  std::vector<TrackStep> steps;
  void clear() {
    found = false;
    pixels.clear();
    steps.clear();
  }
};

struct LaneTracks {
  LaneTrack left, right;
  /// DBSCAN only: number of clusters found (others: 0); for diagnostics.
  int clusters = 0;
};

enum class TrackerKind { Ribbon, SlidingWindow, Dbscan };

// ---------------------------------------------------------------------------------------------
// Ribbon tracker (2.1.2), the paper's method
//
// From the base point, a square capture window (side 2 * square_half_m) assigns the white pixels in
// it to the lane. Around the square lies the ribbon: the region inside a pear-shaped outline (two half
// ellipses sharing the lateral semi-axis `ribbon_side_m`, `ribbon_ahead_m` ahead along the current
// heading and `ribbon_behind_m` behind) and outside the square. The next square centre is the mean,
// in x AND y, of the ribbon's white pixels not yet assigned to any lane; the heading becomes the
// direction of that move. The pear prefers the way ahead over sideways branches and over what lies
// behind. Tracking stops at the image border, when the ribbon holds fewer than
// `min_ribbon_pixels` free white pixels, or after `max_steps`. Because the ribbon reaches
// `ribbon_ahead_m` (> the 4.5 cm BFMC dash gap plus the square) ahead, it bridges dashed lines.
// White pixels never reached by a square stay unassigned (noise), unlike DBSCAN.
// The ribbon is precomputed as offset lists for `heading_bins` quantized headings, so a step costs
// one pass over ~100 pixel offsets.
// ---------------------------------------------------------------------------------------------

struct RibbonConfig {
  double square_half_m = 0.04;     // m, half side of the capture square
  double ribbon_ahead_m = 0.12;    // m, pear semi-axis ahead (along the heading), > square_half_m
  double ribbon_behind_m = 0.05;   // m, pear semi-axis behind
  double ribbon_side_m = 0.08;     // m, pear lateral semi-axis
  int min_ribbon_pixels = 2;       // free white pixels the ribbon needs to continue
  int max_steps = 80;              // hard cap on steps per lane
  int heading_bins = 32;           // quantized headings of the precomputed ribbons
  double heading_smoothing = 0.3;  // 0..1, weight of the previous heading in the new one
  /// m, > 0: where the ribbon holds too few free white pixels, the tracker looks on along its
  /// heading this much beyond the ribbon, within `gap_bridge_side_m` across it, and continues
  /// from the nearest free white pixel there (a dash gap longer than the ribbon's reach: the
  /// highway's 9 cm gaps, a dash the glare wiped out). 0: tracking stops there (the paper).
  double gap_bridge_m = 0.0;
  double gap_bridge_side_m = 0.03; // m, half width of that corridor
  /// true: the first ribbon looks along the markings' direction the base points found
  /// (BasePoints::slope) instead of straight ahead; a car turned to the road, or entering a
  /// curve, sees the marking leave its first square sideways, and a ribbon looking straight
  /// ahead drifts onto glare or blobs beside it (the BFMC course's curve exit under low sun).
  /// false: straight ahead (the paper).
  bool start_along_slope = false;
};

class RibbonTracker {
 public:
  RibbonTracker() : RibbonTracker(RibbonConfig{}, 0.01) {}
  /// Precomputes the ribbons for the bird's-eye scale `m_per_px`; throws on a bad config.
  RibbonTracker(const RibbonConfig& config, double m_per_px);
  /// Tracks both lanes from their base points, the one starting lower in the image first (pixels
  /// it takes are not free for the other). `out` is cleared and refilled (its capacity is reused). Never throws.
  void track(const cv::Mat& binary, const BasePoints& base, LaneTracks& out);
  const RibbonConfig& config() const { return config_; }
  double m_per_px() const { return m_per_px_; }
  /// Pear outline for drawing: points (col, row offsets) around a centre for a heading.
  std::vector<cv::Point2f> ribbon_outline(float heading_rad, int points = 32) const;
  int square_half_px() const { return square_half_px_; }
  /// Number of offsets of the ribbon for one heading bin (diagnostics, tests).
  size_t ribbon_size(int bin) const { return ribbons_[static_cast<size_t>(bin)].size(); }

 private:
  struct Offset {
    int16_t dc, dr;
  };
  void track_one(const cv::Mat& binary, double col, double row, double heading0, uint8_t label, LaneTrack& out);
  RibbonConfig config_;
  double m_per_px_ = 0.01;
  int square_half_px_ = 3;
  int reach_px_ = 9;                            // max |offset| of any ribbon
  double ahead_px_ = 12.0, bridge_px_ = 0.0, bridge_side_px_ = 3.0;
  std::vector<std::vector<Offset>> ribbons_;    // per heading bin
  cv::Mat labels_;                              // 0 free, 1 left, 2 right
};

// ---------------------------------------------------------------------------------------------
// Sliding windows (the classic baseline): `windows` stacked windows from the bottom, each 2 * margin
// wide; a window re-centres on the mean column (x only) of its white pixels if it holds at least
// `min_pixels`. Loses a lane that leaves its window sideways (sharp curves).
// ---------------------------------------------------------------------------------------------

struct SlidingWindowConfig {
  int windows = 10;                 // windows stacked over the image height
  double margin_m = 0.05;           // m, half width of a window
  int min_pixels = 5;               // white pixels needed to re-centre a window
};

class SlidingWindowTracker {
 public:
  SlidingWindowTracker() : SlidingWindowTracker(SlidingWindowConfig{}, 0.01) {}
  SlidingWindowTracker(const SlidingWindowConfig& config, double m_per_px);
  void track(const cv::Mat& binary, const BasePoints& base, LaneTracks& out);
  const SlidingWindowConfig& config() const { return config_; }
  int margin_px() const { return margin_px_; }

 private:
  void track_one(const cv::Mat& binary, double col, LaneTrack& out);
  SlidingWindowConfig config_;
  int margin_px_ = 5;
};

// ---------------------------------------------------------------------------------------------
// DBSCAN baseline: DBSCAN on all white pixels (grid index with cells of eps), then each cluster of at
// least `min_cluster_pixels` is assigned to a lane: clusters are taken from the bottom up; a cluster
// joins the lane whose current end (the base point at first, then the top of its last cluster) is
// nearest to the cluster's bottom within `link_distance_m`. Every pixel gets a class, noise
// included (the paper's first objection to DBSCAN), and its cost grows with all white pixels.
// ---------------------------------------------------------------------------------------------

struct DbscanConfig {
  double eps_m = 0.02;              // m, neighbourhood radius
  int min_points = 4;               // neighbours (self included) of a core point
  int min_cluster_pixels = 4;       // smaller clusters are ignored when assigning lanes
  double link_distance_m = 0.12;    // m, max gap from a lane's end to a cluster's bottom
};

class DbscanTracker {
 public:
  DbscanTracker() : DbscanTracker(DbscanConfig{}, 0.01) {}
  DbscanTracker(const DbscanConfig& config, double m_per_px);
  void track(const cv::Mat& binary, const BasePoints& base, LaneTracks& out);
  const DbscanConfig& config() const { return config_; }

 private:
  DbscanConfig config_;
  double eps_px_ = 2.0;
  double link_px_ = 12.0;
  // workspace
  std::vector<cv::Point> points_;
  std::vector<int> cell_head_, next_, label_, queue_, neighbours_;
};

// ---------------------------------------------------------------------------------------------
// Fitting: y(x) = c0 + c1 x + c2 x^2 per lane in vehicle-frame metres (lateral as a function of the
// forward distance; the paper's x(y) in image axes). The ideal path is the mean of the two; with one
// lane missing it is the available lane shifted by half the lane width toward the lane centre (the
// paper's "biased translation"). y(x) is single-valued only while a marking runs forward, so on a
// hairpin the pixels a tracker collected after its heading passed `max_heading_rad` (the part
// turning sideways, see TrackStep) are left out of the fit (a short wobble past it, after which
// the track heads on, leaves out only its own steps: `heading_skip_steps`). If both lanes are found but their spacing at the bottom row is
// outside [min_width_ratio, max_width_ratio] x lane width, the lane with fewer pixels is dropped.
// ---------------------------------------------------------------------------------------------

enum class DashedSide { None, Left, Right };

struct FitConfig {
  double lane_width_m = 0.37;       // m, centre to centre of the markings (for the translation)
  int min_pixels = 10;              // pixels a lane needs to be fitted
  double min_span_m = 0.05;         // m, forward extent a lane needs to be fitted at all
  double quadratic_span_m = 0.25;   // m, forward extent below which the fit is linear
  double max_heading_rad = 1.05;    // rad, pixels of steps heading further sideways are not fitted
  /// Steps past `max_heading_rad` after which the track heads within it again are a wobble (a
  /// square pulled aside by glare beside the marking, then re-centred): up to this many in a
  /// row only leave their own pixels out when the run starts less than `heading_skip_within_m`
  /// ahead of the track's first step; a longer run, or one further ahead, ends the fit there
  /// (the hairpin, or a turn the marking really takes). 0: the fit ends at the first such step
  /// (the paper; the simulator sets 2). Without the span limit, 2 kept the BFMC course's curve exit under
  /// low sun (one wobble at the bottom of the view cut a marking's fit to its first 5 cm) but
  /// let a fit run on past the signs course's R 0.94 m left turn into a lane departure.
  int heading_skip_steps = 0;
  /// m: a wobble is skipped only this near the track's start (forward distance of its first
  /// step from the track's first step); further on, a run past the limit ends the fit. 0: no limit.
  double heading_skip_within_m = 0.2;
  double min_width_ratio = 0.6;     // both lanes: accepted spacing range, x lane width
  double max_width_ratio = 1.5;
  /// m, 0 = plain least squares (the paper). > 0: each pixel weighs exp(-(x - x_near) / this),
  /// x_near the lane's nearest data: the fit follows the near road, where the errors are read,
  /// instead of bending to the far part of a curve (a circle is no parabola over a long view).
  double near_weight_m = 0.0;
  /// Which marking of the driving lane is dashed (BFMC, right-hand traffic in the right lane:
  /// Left, the centre line). A fitted marking whose rows are painted less than
  /// `dashed_continuity` of its extent is dashed; when the one labelled right is dashed it is
  /// the driving lane's left marking (the tracker found the neighbouring lane, e.g. on a right
  /// turn whose inner marking has left the view), and is relabelled so. None: no check.
  DashedSide dashed_marking = DashedSide::None;
  double dashed_continuity = 0.75;  // painted rows / rows of the extent below which it is dashed
  double dashed_min_span_m = 0.2;   // m, extent a marking needs to be classified
  /// With `dashed_marking` set: a marking found on the dashed side that is solid (classified as
  /// above) and lies more than 3/4 `lane_width_m` out at the evaluation row (the centre line
  /// is at 1/2, the edge at 3/2) is the road's edge one
  /// lane further out (on a right turn the left view holds the outer edge, the centre line's
  /// dashes are missed), so it is moved one `lane_width_m` inward and marked `lanes_shifted`.
  /// false: such a marking is taken as the lane's own (the paper).
  bool edge_on_dashed_side = false;
  /// Fit in a frame turned to the lanes' mean direction (see LanePolynomial) when it is more than
  /// this off the car's axis; <= 0 or >= 1.5: always the vehicle frame (the paper).
  double rotate_above_rad = 0.0;
  /// The road's markings, right to left, one letter each: 's' solid, 'd' dashed, 'n' none (the BFMC
  /// two-lane road: "sds"; a single lane "ss"; three lanes "sdds"); empty: off. With it, each
  /// fitted marking is identified by the paint one and two lane widths to either side of it
  /// (sampled along the fit's parallels in the binary image: solid, dashed, nothing, or not in
  /// view) and its own style, matched against the road's pattern (see `identify_markings`);
  /// this replaces the `dashed_marking` and `edge_on_dashed_side` rules. A lone marking whose
  /// neighbours are out of view keeps the tracker's label.
  std::string road_markings;
  int driving_lane = 0;             // the lane the car drives in, 0 = the rightmost of road_markings
  double neighbour_min_span_m = 0.15;  // m, a parallel needs this much in view to count as seen
  /// With road_markings: when only one marking of the driving lane is fitted, the other is
  /// looked for along its parallel one lane width over (the tracker's base points miss a
  /// marking whose lower part has left the view, or a dashed one with few dashes low down):
  /// the white pixels within this fraction of a lane width across the parallel are fitted;
  /// 0: off.
  double complete_band_ratio = 0.25;
  double complete_reach_m = 0.3;    // m, the parallel is followed this far beyond the found marking's extent
};

/// A lane curve in vehicle-frame metres (y left, x forward): v = c[0] + c[1] u + c[2] u^2 in a
/// frame turned by `frame_rad` (u = x cos + y sin, v = -x sin + y cos); frame_rad = 0 is the
/// paper's y = c0 + c1 x + c2 x^2. A frame along the lane's direction keeps the slopes small
/// where a car turned to a sharp curve sees the marking run steeply across the view (a parabola
/// in x is a poor circle there, and worse read back at the car).
struct LanePolynomial {
  bool valid = false;
  std::array<double, 3> c{0.0, 0.0, 0.0};
  double frame_rad = 0.0;
  double x_min_m = 0.0, x_max_m = 0.0;   // forward extent of the data
  int pixels = 0;                         // data points used
  double rms_m = 0.0;                     // RMS residual of the fit, across the curve
  double continuity = 0.0;                // rows of its extent holding its pixels (solid ~1, dashed less)
  int lanes_shifted = 0;                  // 0: the marking itself; +-1: a road edge moved one lane left / right
  double v(double u) const { return c[0] + c[1] * u + c[2] * u * u; }
  /// Lateral position at forward distance x (y(x) = c0 + c1 x + c2 x^2 when frame_rad = 0).
  double y(double x) const;
  /// dy/dx at forward distance x.
  double slope(double x) const;
  /// Signed curvature at forward distance x (> 0 bends left).
  double curvature(double x) const;
 private:
  double u_at(double x) const;  // the u whose curve point lies at forward distance x
};

enum class LaneQuality {
  BothLanes,    // ideal path = mean of both lanes
  LeftOnly,     // ideal path = left lane shifted right by half a lane width
  RightOnly,    // ideal path = right lane shifted left by half a lane width
  NoLane,       // nothing usable: distance and angle errors are 0 and must not be used
  BadInput      // the frame could not be processed (empty, wrong type); errors are 0
};

const char* to_string(LaneQuality q);

struct LaneEstimate {
  LaneQuality quality = LaneQuality::NoLane;
  bool valid = false;                 // quality is BothLanes, LeftOnly or RightOnly
  double distance_error_m = 0.0;      // m, > 0: car left of the ideal path (see file comment)
  double angle_error_rad = 0.0;       // rad, > 0: car heading rotated left of the road
  double x_eval_m = 0.0;              // m, forward distance where both are evaluated (bottom row)
  double lane_width_m = 0.0;          // m, measured spacing at x_eval (both lanes), else configured
  LanePolynomial left, right, path;   // fits in the vehicle frame
  /// With a MarkingPrediction: markings whose left/right label (or lane) the prediction changed,
  /// and markings it left out (two taking one identity, or a marking of no lane of the road).
  int relabelled = 0;
  int dropped = 0;
  int completed = 0;                  // markings found along the other one's parallel (FitConfig::complete_band_ratio)
  bool predicted = false;             // a prediction of the markings was available
  bool left_matched = false, right_matched = false;  // the fit lies where the prediction puts it
};

// ---------------------------------------------------------------------------------------------
// Lane identity across frames. Each frame on its own (the paper) cannot tell which marking a
// single visible one is: on a turn the one marking left in view may be either, and a dashed
// gap or a dropped frame leaves nothing to tell it by. The pipeline remembers the driving
// lane's two markings as points in the vehicle frame and carries them through the car's motion
// between frames (odometry: distance travelled and heading change), so each marking of a new
// frame is matched by its normal distance to the predicted ones: a marking lies at
// right + n lane widths; n = 0 is the right marking, 1 the left, 2 or -1 the road edge or the
// neighbour lane's far marking (read one lane inward, `lanes_shifted`), anything else is left
// out. A marking further than `gate_m` from every predicted position keeps its own label, but
// does not replace the memory (a fresh prediction outweighs one frame that contradicts it), nor
// does a frame the fusion leaves out as a mix-up (`reject_last_frame`). A marking not seen is
// carried on until the car has gone `max_travel_m` (or turned `max_turn_rad`) since it was last
// confirmed; then the frames stand on their own again. While only one is remembered, it alone
// places the lanes.
// ---------------------------------------------------------------------------------------------

struct LaneIdentityConfig {
  bool enabled = false;          // false: every frame on its own (the paper)
  double gate_m = 0.12;          // m, normal distance within which a marking takes a predicted identity
  double max_travel_m = 0.8;     // m, a marking not fitted over this distance is forgotten
  double max_turn_rad = 1.0;     // rad, same for the heading change
  double point_step_m = 0.05;    // m, spacing of the remembered points along a marking
  double match_span_m = 0.4;     // m, the near part of a fit compared with the prediction
};

/// The car's motion between the capture stamps of two frames (odometry).
struct LaneMotion {
  bool valid = false;            // false: unknown (the prediction is dropped)
  double distance_m = 0.0;       // m, travelled by the vehicle frame's origin (rear axle)
  double heading_rad = 0.0;      // rad, heading change, positive left
};

/// One remembered marking: points (x forward, y left, m) in the current vehicle frame, near to far.
struct MarkingMemory {
  bool valid = false;
  std::vector<cv::Point2d> points;
  double travel_m = 0.0;         // m, since it was last fitted
  double turn_rad = 0.0;         // rad, |heading change| since it was last fitted
  void clear() {
    valid = false;
    points.clear();
    travel_m = turn_rad = 0.0;
  }
};

/// The driving lane's markings predicted for the current frame.
struct MarkingPrediction {
  MarkingMemory left, right;
  double lane_width_m = 0.37;    // m, centre to centre
  bool any() const { return left.valid || right.valid; }
};

/// What the binary bird's-eye image shows beside the fits (FitConfig::road_markings): the
/// binary image (0/255) and the mask of the ground the camera sees (255 = seen).
struct MarkingEvidence {
  const cv::Mat* binary = nullptr;
  const cv::Mat* seen = nullptr;
};

/// Paint along a parallel of a fit (`parallel_paint`).
enum class PaintSeen { Unknown, Absent, Solid, Dashed };

/// The paint along the parallel of `fit` at normal distance `offset_m` (left +) over the fit's
/// forward extent: Unknown when less than `min_span_m` of it is in view, Absent below 10 %
/// painted, Dashed below `solid_fraction`, else Solid. `half_width_px` is how far across the
/// parallel a painted pixel may lie. Never throws.
PaintSeen parallel_paint(const LanePolynomial& fit, double offset_m, const cv::Mat& binary, const cv::Mat& seen,
                         const BirdsEye& geometry, int half_width_px, double min_span_m, double solid_fraction);

/// The same curve moved `offset_m` along its normal (left +): sampled over its extent, moved,
/// refitted in its frame (a circle's parallel has another curvature: a shift of c0 alone is
/// off by x^2 d / (2 R^2)). Never throws.
LanePolynomial offset_lane(const LanePolynomial& fit, double offset_m);

/// Identifies the estimate's markings by the road's pattern (FitConfig::road_markings): for each
/// fitted marking, the road marking (or paint just beside the road: a parking bay's outer line)
/// whose neighbours and style agree best with the paint seen beside it; relabels it, reads a marking one lane beyond the driving lane's one lane inward
/// (lanes_shifted, offset_lane), or leaves out a marking further away. Counts into
/// `relabelled` / `dropped`. Does nothing when road_markings is empty. Never throws.
void identify_markings(LaneEstimate& estimate, const LaneTracks& tracks, const BirdsEye& geometry, const FitConfig& config,
                       const MarkingEvidence& evidence);

/// Fits the tracks and derives the errors. With `evidence` and FitConfig::road_markings the
/// markings are identified by the road's pattern (identify_markings); with a prediction (lane
/// identity, see above) each marking's label is then checked against it before the path is
/// formed. Never throws.
LaneEstimate fit_lanes(const LaneTracks& tracks, const BirdsEye& geometry, const FitConfig& config,
                       const MarkingPrediction* prediction = nullptr, const LaneIdentityConfig* identity = nullptr,
                       const MarkingEvidence* evidence = nullptr);

/// Carries the remembered markings through `motion` (rigid motion of the vehicle frame along an
/// arc); unknown motion or a marking past its limits clears it. Never throws.
void propagate(MarkingPrediction& prediction, const LaneMotion& motion, const LaneIdentityConfig& config);
/// Remembers the markings of a valid estimate (sampled along their fits from x_eval to their
/// far end); a marking not fitted, or fitted where no remembered marking predicts it while one
/// is remembered, keeps its propagated memory. Never throws.
void remember(MarkingPrediction& prediction, const LaneEstimate& estimate, const LaneIdentityConfig& config);
/// Signed normal distance (m, left positive) of point q from a polyline ordered near to far,
/// its end segments extended. NaN for fewer than two points.
double signed_distance(const std::vector<cv::Point2d>& polyline, const cv::Point2d& q);

// ---------------------------------------------------------------------------------------------
// The lane pipeline: raw frame -> LaneEstimate (undistort, binarize, warp, base points, tracker, fit).
// ---------------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------------
// Structures that are not paint. A hood or bonnet edge, a kerb or the border of what the camera
// sees can binarize as a bright line; lane markings run along the view, these across it. In
// the binary bird's-eye image a white run along one row longer than `max_run_m` is cleared (a
// 2 cm marking makes such a run only when it lies within 6 deg of across the car: no lane the
// car follows does). Parts of the camera image known to hold no road (the bonnet, a mount) are
// masked: rows from `ignore_rows_from` of the image height down, and a polygon of camera
// pixels; the mask is mapped to the bird's-eye view once, at construction.
// ---------------------------------------------------------------------------------------------

struct StructureConfig {
  double max_run_m = 0.0;                  // m, > 0: longer white runs along a bird's-eye row are cleared; 0: off
  double band_m = 0.02;                    // m, rows this near each other count as one row for the runs (a bowed edge)
  double gap_m = 0.05;                     // m, gaps a run may have (an edge binarized in pieces); it must stay half white
  double ignore_rows_from = 1.0;           // fraction of the camera image height; rows below are ignored (1: none)
  std::vector<double> ignore_polygon_px;   // camera px u0,v0,u1,v1,... (>= 3 points) to ignore; empty: none
  /// A zebra crosswalk's stripes run along the lane like markings 7 cm apart and pull the base
  /// points and the ribbon off the lane: found by the road-mark detector (road_marks.hpp, its
  /// default config) and cleared, except where a marking runs on beyond the zebra, before the
  /// trackers look (what Pipeline does with the behaviour layer on, here for any use of the
  /// lane pipeline). false: the stripes stay.
  bool mask_zebra = false;
};

/// Clears the white runs along each row of `binary` (0/255) longer than `max_run_px`, the rows
/// within +-band_rows taken together and gaps up to gap_px bridged (a run at least half white);
/// returns the pixels cleared. Never throws.
int clear_wide_runs(cv::Mat& binary, int max_run_px, int band_rows = 0, int gap_px = 0);

/// The road's lane geometry as the lane pipeline reads it (the fields of BasePointConfig and
/// FitConfig that describe the road, not the method), for a road whose layout changes along
/// it (a highway section: wider lanes, wider lines, longer dashes).
struct LaneGeometry {
  double lane_width_m = 0.37;                    // m, centre to centre of the driving lane's markings
  double marking_width_m = 0.02;                 // m, width of one marking
  DashedSide dashed_marking = DashedSide::Left;  // FitConfig::dashed_marking
  std::string road_markings = "sds";             // FitConfig::road_markings
  int driving_lane = 0;                          // FitConfig::driving_lane
  bool operator==(const LaneGeometry&) const = default;
};

struct LanePipelineConfig {
  PreprocessConfig preprocess;
  BasePointConfig base_points;
  TrackerKind tracker = TrackerKind::Ribbon;
  RibbonConfig ribbon;
  SlidingWindowConfig sliding_window;
  DbscanConfig dbscan;
  FitConfig fit;
  LaneIdentityConfig identity;
  StructureConfig structures;
};

/// Everything one frame produced; owned by the pipeline and overwritten by the next frame.
struct LaneResult {
  LaneEstimate estimate;
  int structure_pixels = 0;   // white pixels cleared as structures (wide runs)
  int zebra_pixels = 0;       // white pixels cleared as a zebra's stripes (StructureConfig::mask_zebra)
  BasePoints base;
  LaneTracks tracks;
  cv::Mat binary;      // binary bird's-eye image (0/255), size of the BirdsEye
};

/// Runs the whole lane perception on a frame. Construction validates the config (throws
/// std::invalid_argument) and precomputes everything; `process` never throws and never reads a
/// clock or a file. Frames of another size than the camera model's are handled by scaling the
/// intrinsics (same field of view), rebuilding the tables once per new size.
class LanePipeline {
 public:
  explicit LanePipeline(const LanePipelineConfig& config);
  /// One frame on its own (no odometry: the lane identity, if enabled, starts afresh).
  const LaneResult& process(const cv::Mat& frame);
  /// One frame with the car's motion since the previous frame processed (lane identity).
  const LaneResult& process(const cv::Mat& frame, const LaneMotion& motion);
  /// The markings predicted for the next frame (after the last one processed).
  const MarkingPrediction& prediction() const { return prediction_; }
  /// The last frame was left out downstream (the fusion's mix-up rule): its markings do not
  /// replace the remembered ones, which stay as carried to that frame.
  void reject_last_frame() {
    if (config_.identity.enabled) prediction_ = carried_;
  }
  /// The road's lane geometry now read (from the config, or the last set_lane_geometry).
  LaneGeometry lane_geometry() const;
  /// Reads another lane geometry from the next frame on (the car entered a highway section);
  /// the remembered markings stay (their positions do not depend on it). Throws
  /// std::invalid_argument on a geometry the config would reject.
  void set_lane_geometry(const LaneGeometry& geometry);
  /// Forgets the remembered markings.
  void reset_identity() {
    prediction_.left.clear();
    prediction_.right.clear();
  }
  const LaneResult& result() const { return result_; }
  const LanePipelineConfig& config() const { return config_; }
  const Preprocessor& preprocessor() const { return preprocessor_; }
  const RibbonTracker& ribbon_tracker() const { return ribbon_; }
  const SlidingWindowTracker& sliding_window_tracker() const { return sliding_; }
  /// The stages, for benchmarks and tools (process() = run_preprocess + run_tracking).
  void run_preprocess(const cv::Mat& frame);
  void run_tracking(const LaneMotion& motion = {});

 private:
  bool adapt_to(const cv::Size& size);
  LanePipelineConfig config_;
  Preprocessor preprocessor_;
  RibbonTracker ribbon_;
  SlidingWindowTracker sliding_;
  DbscanTracker dbscan_;
  RoadMarksDetector zebra_{RoadMarksConfig{}};
  void build_ignore_mask();
  BasePointWorkspace base_workspace_;
  MarkingPrediction prediction_;
  MarkingPrediction carried_;   // the prediction carried to the last frame, before it was remembered
  cv::Mat keep_mask_;   // bird's-eye, 255 where the structures' mask keeps the pixel; empty: all
  LaneResult result_;
};

void validate(const BasePointConfig& c);
void validate(const RibbonConfig& c);
void validate(const SlidingWindowConfig& c);
void validate(const DbscanConfig& c);
void validate(const FitConfig& c);
void validate(const LaneIdentityConfig& c);
void validate(const StructureConfig& c);
void validate(const LanePipelineConfig& c);

template <class Ar> void fields(Ar& ar, BasePointConfig& c) {
  ar("lane_width_m", c.lane_width_m, "m", 0.05, 5.0, "centre to centre of a lane's markings");
  ar("marking_width_m", c.marking_width_m, "m", 0.002, 0.5, "width of one marking");
  ar("search_half_width_m", c.search_half_width_m, "m", 0.01, 5.0, "base point within this of the split");
  ar("min_pixels", c.min_pixels, "px", 1, 100000, "white pixels a base point needs");
  ar("region_fraction", c.region_fraction, "", 0.05, 1.0, "fraction of the image height in the histogram");
  ar("start_band_m", c.start_band_m, "m", 0.0, 1.0, "start at the lowest white pixel this near the base");
  ar("shear_search_deg", c.shear_search_deg, "deg", 0.0, 60.0, "histogram along the markings, searched within +-this (0: columns)");
  ar("shear_step_deg", c.shear_step_deg, "deg", 0.5, 30.0, "step of the direction search");
  ar("own_lane_ratio", c.own_lane_ratio, "", 0.05, 1.0, "peaks this close to the highest compete; nearest the car wins");
  ar("min_peak_contrast", c.min_peak_contrast, "", 0.0, 100.0, "a base band holds this many times the mean band");
}

template <class Ar> void fields(Ar& ar, RibbonConfig& c) {
  ar("square_half_m", c.square_half_m, "m", 0.002, 0.5, "half side of the capture square");
  ar("ribbon_ahead_m", c.ribbon_ahead_m, "m", 0.004, 1.0, "pear semi-axis ahead");
  ar("ribbon_behind_m", c.ribbon_behind_m, "m", 0.002, 1.0, "pear semi-axis behind");
  ar("ribbon_side_m", c.ribbon_side_m, "m", 0.004, 1.0, "pear lateral semi-axis");
  ar("min_ribbon_pixels", c.min_ribbon_pixels, "px", 1, 10000, "free white pixels to continue");
  ar("max_steps", c.max_steps, "", 1, 10000, "steps per lane at most");
  ar("heading_bins", c.heading_bins, "", 4, 360, "quantized headings of the precomputed ribbons");
  ar("heading_smoothing", c.heading_smoothing, "", 0.0, 0.95, "weight of the previous heading");
  ar("start_along_slope", c.start_along_slope, "", 0, 1, "the first ribbon looks along the base points' marking direction (false: straight ahead)");
  ar("gap_bridge_m", c.gap_bridge_m, "m", 0.0, 1.0, "an empty ribbon: look on this far beyond it along the heading (0 = stop)");
  ar("gap_bridge_side_m", c.gap_bridge_side_m, "m", 0.0, 0.5, "half width of the corridor looked along");
}

template <class Ar> void fields(Ar& ar, SlidingWindowConfig& c) {
  ar("windows", c.windows, "", 1, 1000, "windows over the image height");
  ar("margin_m", c.margin_m, "m", 0.002, 1.0, "half width of a window");
  ar("min_pixels", c.min_pixels, "px", 1, 100000, "white pixels to re-centre");
}

template <class Ar> void fields(Ar& ar, DbscanConfig& c) {
  ar("eps_m", c.eps_m, "m", 0.001, 0.5, "neighbourhood radius");
  ar("min_points", c.min_points, "", 1, 1000, "neighbours of a core point (self included)");
  ar("min_cluster_pixels", c.min_cluster_pixels, "px", 1, 100000, "smallest cluster assigned to a lane");
  ar("link_distance_m", c.link_distance_m, "m", 0.001, 2.0, "max gap from a lane's end to a cluster");
}

template <class Ar> void fields(Ar& ar, FitConfig& c) {
  ar("lane_width_m", c.lane_width_m, "m", 0.05, 5.0, "centre to centre of a lane's markings");
  ar("min_pixels", c.min_pixels, "px", 3, 100000, "pixels a lane needs to be fitted");
  ar("min_span_m", c.min_span_m, "m", 0.0, 5.0, "forward extent a lane needs");
  ar("quadratic_span_m", c.quadratic_span_m, "m", 0.0, 10.0, "forward extent for a quadratic fit");
  ar("max_heading_rad", c.max_heading_rad, "rad", 0.1, 3.2, "fit only pixels of steps heading less sideways");
  ar("heading_skip_steps", c.heading_skip_steps, "", 0, 100,
     "runs of up to this many steps past max_heading_rad, then back within it, only leave their pixels out (0: the fit ends there)");
  ar("heading_skip_within_m", c.heading_skip_within_m, "m", 0.0, 5.0,
     "such a run is skipped only when it starts less than this ahead of the track's first step (0: no limit)");
  ar("min_width_ratio", c.min_width_ratio, "", 0.0, 1.0, "accepted lane spacing, low, x lane width");
  ar("max_width_ratio", c.max_width_ratio, "", 1.0, 10.0, "accepted lane spacing, high, x lane width");
  ar("near_weight_m", c.near_weight_m, "m", 0.0, 100.0,
     "decay length of the weights favouring near pixels (0 = plain least squares)");
  ar.choice("dashed_marking", c.dashed_marking,
            {{"none", DashedSide::None}, {"left", DashedSide::Left}, {"right", DashedSide::Right}},
            "the driving lane's dashed marking: a dashed marking found on the other side is relabelled");
  ar("dashed_continuity", c.dashed_continuity, "", 0.05, 1.0, "painted fraction of rows below which a marking is dashed");
  ar("dashed_min_span_m", c.dashed_min_span_m, "m", 0.0, 5.0, "extent a marking needs to be classified");
  ar("edge_on_dashed_side", c.edge_on_dashed_side, "", 0, 1,
     "a solid marking on the dashed side is the road's edge: moved one lane inward");
  ar("rotate_above_rad", c.rotate_above_rad, "rad", 0.0, 1.5,
     "fit in a frame along the lanes when their direction is this far off the car's axis (0: never)");
  ar("road_markings", c.road_markings,
     "the road's markings right to left, s solid / d dashed / n none (BFMC: sds); markings are identified by the paint beside them (empty: off)");
  ar("driving_lane", c.driving_lane, "", 0, 5, "the lane driven in, 0 = the rightmost of road_markings");
  ar("neighbour_min_span_m", c.neighbour_min_span_m, "m", 0.01, 5.0, "extent of a parallel in view for its paint to count");
  ar("complete_band_ratio", c.complete_band_ratio, "", 0.0, 0.5,
     "one marking found: the other is fitted from pixels within this x lane width of its parallel (0 = off)");
  ar("complete_reach_m", c.complete_reach_m, "m", 0.0, 5.0, "the parallel is followed this far beyond the found marking");
}

template <class Ar> void fields(Ar& ar, LaneIdentityConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "keep each marking's identity across frames by odometry (false: the paper)");
  ar("gate_m", c.gate_m, "m", 0.01, 1.0, "normal distance within which a marking takes a predicted identity");
  ar("max_travel_m", c.max_travel_m, "m", 0.01, 10.0, "a marking not fitted over this distance is forgotten");
  ar("max_turn_rad", c.max_turn_rad, "rad", 0.01, 6.3, "a marking not fitted over this heading change is forgotten");
  ar("point_step_m", c.point_step_m, "m", 0.005, 0.5, "spacing of the remembered points along a marking");
  ar("match_span_m", c.match_span_m, "m", 0.02, 5.0, "near part of a fit compared with the prediction");
}

template <class Ar> void fields(Ar& ar, StructureConfig& c) {
  ar("max_run_m", c.max_run_m, "m", 0.0, 10.0, "white runs along a bird's-eye row longer than this are cleared (0 = off)");
  ar("band_m", c.band_m, "m", 0.0, 0.5, "rows this near each other are taken together for the runs");
  ar("gap_m", c.gap_m, "m", 0.0, 0.5, "gaps a run may have (it must stay half white)");
  ar("ignore_rows_from", c.ignore_rows_from, "", 0.0, 1.0, "camera rows below this fraction of the height are ignored (1 = none)");
  ar("ignore_polygon_px", c.ignore_polygon_px, "px", -1e5, 1e5, "camera pixels u0,v0,u1,v1,... of a region to ignore");
  ar("mask_zebra", c.mask_zebra, "", 0, 1, "clear a zebra crosswalk's stripes (not the markings crossing it) before tracking");
}

template <class Ar> void fields(Ar& ar, LanePipelineConfig& c) {
  ar("preprocess", c.preprocess, "undistortion, binarization, bird's-eye warp");
  ar("base_points", c.base_points, "histogram base points");
  ar.choice("tracker", c.tracker,
            {{"ribbon", TrackerKind::Ribbon}, {"sliding_window", TrackerKind::SlidingWindow},
             {"dbscan", TrackerKind::Dbscan}},
            "lane tracker");
  ar("ribbon", c.ribbon, "the paper's ribbon tracker");
  ar("sliding_window", c.sliding_window, "sliding-window baseline");
  ar("dbscan", c.dbscan, "DBSCAN baseline");
  ar("fit", c.fit, "polynomial fitting and the ideal path");
  ar("identity", c.identity, "lane identity across frames (prediction from odometry)");
  ar("structures", c.structures, "structures that are not paint: wide runs, masked image parts");
}

}  // namespace auriga::stack
