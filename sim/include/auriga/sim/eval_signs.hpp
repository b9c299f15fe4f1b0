// Sign-detection metrics (`aurigasim eval signs`), independent of any detector: frames of truth
// boxes and scored detections in, COCO-style average precision, precision / recall at the
// operating threshold, a confusion matrix, false positives per sign-free frame and the error of
// the single-camera distance out. Also the closed-loop sign events (a sign is detected when it
// was observed at least once between 1.5 m and 0.3 m before the car reached it).
//
// Average precision (COCO's rules, pycocotools `COCOeval`):
//  - per class and IoU threshold t in 0.50, 0.55, ..., 0.95, detections of every frame sorted by
//    score (ties: frame, then the detection's index in its frame);
//  - each detection, best score first, takes the unmatched non-ignored truth box of its class in
//    its frame with the highest IoU >= t: a true positive; else, when it covers an "ignore"
//    truth box of its class (intersection over the detection's own area >= t, like COCO's
//    iscrowd regions; an ignore box can absorb several detections) it is left out of the
//    ranking; else it is a false positive;
//  - precision is made non-increasing from the right; AP is the mean over the 101 recall points
//    0, 0.01, ..., 1 of the precision at the first rank whose recall reaches the point (0 when
//    none does); a class with no non-ignored truth box has no AP (NaN) and is left out of the means;
//  - mAP@0.5 is the mean over classes of AP at t = 0.5, mAP@0.5:0.95 the mean over classes and
//    the ten thresholds.
//
// Ignore rule (document of record: docs/signs.md): a truth box is "ignore" when it is cut by the
// image edge (it touches the border: the classic trainer leaves those out too), when less than
// `min_visible_fraction` of its face shows (occlusion), or when its shorter side is under
// `min_box_px` (the last two are the dataset's unlabelled `occluded` and `small` boxes). An
// ignore box is neither a miss when no detection finds it nor a false positive when one does.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace auriga::sim {

/// One truth box of a frame.
struct SignTruthBox {
  int class_id = 0;             // stack::SignClass value
  cv::Rect2d box;               // px, top-left origin
  bool ignore = false;          // cut by the edge, occluded or too small (see the rule above)
  double distance_m = 0.0;      // m, camera to the face centre on the ground plane (as stack::SignDetection)
  double lateral_m = 0.0;       // m, left of the camera's forward axis
  int prop_id = 0;              // the prop it belongs to (for frames.csv)
};

/// One detection of a frame.
struct SignPrediction {
  int class_id = 0;             // stack::SignClass value
  float score = 0.0f;           // 0..1
  cv::Rect2d box;               // px
  bool has_distance = false;
  double distance_m = 0.0;      // m, as stack::SignDetection::distance_m
};

/// One evaluated frame.
struct SignEvalFrame {
  std::uint64_t frame = 0;      // index in the evaluation
  std::string lighting;         // lighting preset name
  bool sign_free = false;       // rendered without any sign or light in the scene
  std::vector<SignTruthBox> truth;
  std::vector<SignPrediction> predictions;
};

/// Settings of the metrics.
struct SignMetricsConfig {
  int class_count = 12;                  // class ids are 0 .. class_count - 1
  double score_threshold = 0.5;          // the operating threshold (precision, recall, confusion, distance)
  double match_iou = 0.5;                // IoU of the operating point
  /// Edges (m) of the truth-distance bins: bin i is [edges[i], edges[i + 1]).
  std::vector<double> distance_bins_m = {0.2, 0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 2.0, 2.5};
  double target_min_m = 0.3;             // the distance target's range (issue 12: 0.3-1.5 m)
  double target_max_m = 1.5;
};
/// Throws std::invalid_argument naming the field.
void validate(const SignMetricsConfig& c);

/// Ignore rule settings (see the header comment).
struct SignIgnoreRule {
  int min_box_px = 8;                    // px: boxes whose shorter side is under this are ignore regions
  double min_visible_fraction = 0.35;    // visible / projected face pixels below this: ignore
};
/// The rule applied to one rendered box: true when the box is an ignore region.
bool is_ignore_box(const cv::Rect& box, cv::Size image, int visible_pixels, int projected_pixels,
                   const SignIgnoreRule& rule);

/// Intersection over union of two boxes (0 when either is empty).
double box_iou(const cv::Rect2d& a, const cv::Rect2d& b);

/// The ten COCO thresholds 0.50, 0.55, ..., 0.95.
const std::vector<double>& coco_iou_thresholds();

/// Average precision of one class at one IoU threshold over `frames` (101-point, COCO);
/// NaN when the class has no non-ignored truth box.
double average_precision(const std::vector<SignEvalFrame>& frames, int class_id, double iou_threshold);

/// Linear-interpolation percentile (numpy's default) of `values`, q in [0, 1]; NaN when empty.
double percentile(std::vector<double> values, double q);

/// Relative distance errors |predicted - true| / true of the matched detections in one group.
struct DistanceStats {
  int truths = 0;               // non-ignored truth boxes in the group
  int detected = 0;             // of them, matched by a detection of the right class at the operating point
  int with_distance = 0;        // of those, the detection carried a distance
  double median_rel = std::numeric_limits<double>::quiet_NaN();
  double p95_rel = std::numeric_limits<double>::quiet_NaN();
  double mean_signed_rel = std::numeric_limits<double>::quiet_NaN();  // (predicted - true) / true
};

struct SignClassMetrics {
  int class_id = 0;
  int truths = 0;               // non-ignored truth boxes
  int ignored = 0;              // ignore boxes
  double ap50 = std::numeric_limits<double>::quiet_NaN();
  double ap50_95 = std::numeric_limits<double>::quiet_NaN();   // mean over the ten thresholds
  std::vector<double> ap_at;    // AP at each of coco_iou_thresholds()
  int tp = 0, fp = 0, fn = 0;   // at the operating point
  double precision = std::numeric_limits<double>::quiet_NaN();  // tp / (tp + fp)
  double recall = std::numeric_limits<double>::quiet_NaN();     // tp / truths
};

struct SignMetrics {
  int frames = 0, sign_free_frames = 0;
  std::vector<SignClassMetrics> classes;   // one per class id
  double map50 = std::numeric_limits<double>::quiet_NaN();
  double map50_95 = std::numeric_limits<double>::quiet_NaN();
  int tp = 0, fp = 0, fn = 0;              // all classes, at the operating point
  double precision = std::numeric_limits<double>::quiet_NaN();
  double recall = std::numeric_limits<double>::quiet_NaN();
  int sign_free_detections = 0;            // detections >= threshold on sign-free frames
  double fp_per_sign_free_frame = std::numeric_limits<double>::quiet_NaN();
  /// Rows: truth class 0..n-1 then "background" (a detection on no truth box); columns:
  /// predicted class 0..n-1 then "missed" (a truth box no detection found). Class-agnostic
  /// greedy matching at match_iou, operating threshold; detections on ignore boxes are left out.
  std::vector<std::vector<int>> confusion;
  DistanceStats distance_all;              // every distance
  DistanceStats distance_target;           // truth in [target_min_m, target_max_m)
  std::vector<DistanceStats> distance_by_bin;   // one per bin of distance_bins_m
};

/// All metrics of `frames`. Deterministic (independent of the order of equal scores' frames).
SignMetrics compute_sign_metrics(const std::vector<SignEvalFrame>& frames, const SignMetricsConfig& config);

/// How each truth box and detection fared at the operating point (for frames.csv).
struct SignMatch {
  int truth_to_prediction = -1;   // per truth: index of its detection (same class, IoU >= match_iou), or -1
  double iou = 0.0;
};
struct SignFrameMatches {
  std::vector<SignMatch> truth;           // one per truth box
  std::vector<int> prediction_to_truth;   // one per prediction: truth index, -1 FP, -2 on an ignore box,
                                          // -3 below the operating threshold
};
SignFrameMatches match_frame(const SignEvalFrame& frame, const SignMetricsConfig& config);

// ---------------------------------------------------------------------------------------------
// Closed loop: sign events
// ---------------------------------------------------------------------------------------------

/// One control tick's truth: a sign the car approaches.
struct SignTickTruth {
  int id = 0;                   // prop id
  int class_id = 0;             // stack::SignClass value
  double distance_ahead_m = 0;  // m, from the camera to the sign (along the road); <= 0 once passed
};
/// A camera on the ground plane, for `sign_view_distance`.
struct GroundCamera {
  double x_m = 0, y_m = 0, yaw_rad = 0;  // position and heading of the optical axis (world)
  double half_fov_rad = 0.5;             // horizontal half field of view
};
/// The distance from the camera to a sign or light face centred at (x_m, y_m), facing yaw_rad,
/// half_width_m wide each side, when some of that face is in the camera's view: ahead, the
/// centre's bearing within the half field of view plus the face's angular half-width (a sign
/// half out of the frame 0.5 m away is still seen), the face turned to the camera, at most
/// max_distance_m away. NaN otherwise.
double sign_view_distance(const GroundCamera& cam, double x_m, double y_m, double yaw_rad, double half_width_m,
                          double max_distance_m);

/// One observation the stack published at a tick.
struct SignTickObservation {
  int class_id = 0;
  bool has_distance = false;
  double distance_m = 0;        // m, the stack's estimate
};
struct SignTick {
  double t_s = 0.0;
  std::vector<SignTickTruth> truth;          // signs ahead of the car (any distance)
  std::vector<SignTickObservation> observed; // observations published at this tick
};

struct SignEventConfig {
  double window_far_m = 1.5;    // a sign is detected when observed at least once while its
  double window_near_m = 0.3;   // true distance ahead is in [window_near_m, window_far_m]
  // observations may belong to signs up to this far ahead: a detector that sees a real sign 5 m
  // away (the BFMC camera resolves a 6 cm face there) is not wrong; the run's truth lists the
  // signs in view this far (Runner::signs_in_view)
  double attribution_max_m = 6.0;
  /// An observation with a distance belongs to a sign of its class only when
  /// |observed - true| <= association_rel * true.
  double association_rel = 0.5;
  double false_event_gap_s = 0.5;  // false observations of one class closer in time than this are one false event
};
/// Throws std::invalid_argument naming the field.
void validate(const SignEventConfig& c);

/// One pass of one sign through the window.
struct SignEvent {
  int id = 0, class_id = 0;
  double t_enter_s = 0.0;       // first tick inside the window
  bool detected = false;        // observed (an observation attributed to it) inside the window
  double first_t_s = std::numeric_limits<double>::quiet_NaN();         // first such observation
  double first_true_m = std::numeric_limits<double>::quiet_NaN();      // true distance then
  double first_observed_m = std::numeric_limits<double>::quiet_NaN();  // its distance (NaN: none)
  bool seen = false;            // some observation was attributed to it (inside the window or not)
};

/// The first observation of a false event.
struct SignFalseEvent {
  double t_s = 0.0;
  int class_id = 0;
  double distance_m = std::numeric_limits<double>::quiet_NaN();   // observed (NaN: none)
  /// true distance of the nearest sign of the class in the truth (in view, facing the camera;
  /// NaN: none), to tell a wrong distance from a sign that is not there
  double nearest_true_m = std::numeric_limits<double>::quiet_NaN();
};

struct SignEventMetrics {
  int events = 0;               // sign passes through the window (incomplete undetected passes left out)
  int detected = 0;             // of them, detected
  int observations = 0;         // all observations
  int attributed = 0;           // observations attributed to a sign
  int false_events = 0;         // clusters of unattributed observations (false_event_gap_s)
  double recall = std::numeric_limits<double>::quiet_NaN();     // detected / events
  double precision = std::numeric_limits<double>::quiet_NaN();  // seen events / (seen events + false events)
  double first_error_median_rel = std::numeric_limits<double>::quiet_NaN();  // |obs - true| / true at first detection
  double first_error_p95_rel = std::numeric_limits<double>::quiet_NaN();
  double first_error_median_m = std::numeric_limits<double>::quiet_NaN();    // |obs - true|, m
  std::vector<SignEvent> list;  // in order of entering the window
  std::vector<SignFalseEvent> false_list;  // one per false event, in time order
};

/// Sign-event metrics of a run's ticks (in time order), a pure function.
///  - An event is one pass of a sign through the window: it starts at the first tick with the
///    sign's distance ahead in [window_near_m, window_far_m] and ends when the sign leaves it
///    (nearer than window_near_m, or gone from the truth); a sign met again on a later lap is a
///    new event. A pass still inside the window when the run ends counts only when detected.
///  - Each observation is attributed to the sign of its class, 0 < distance ahead <=
///    attribution_max_m, whose true distance is nearest the observed one (within
///    association_rel of it); without a distance, to the nearest such sign. Others are false.
///  - Recall: detected events / events. Precision, per event: events whose sign got at least one
///    attributed observation / (those + false events), a false event being a run of
///    unattributed observations of one class with gaps under false_event_gap_s.
///  - Distance error at first detection: of the first attributed observation inside the window.
SignEventMetrics sign_event_metrics(const std::vector<SignTick>& ticks, const SignEventConfig& config = {});

}  // namespace auriga::sim
