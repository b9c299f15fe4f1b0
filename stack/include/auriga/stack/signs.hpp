// Traffic-sign perception (paper sections 3.3.1 and 3.3.2): the class table shared by the
// simulator's truth, the dataset generator and every detector; the SignDetector interface with
// its backends; single-camera distance from the box height; the observations the pipeline
// publishes for behaviour and parking.
//
//   frame (BGR8) -> SignDetector::detect -> detections {class, score, box}
//                -> SignDistance (box height -> distance; box centre -> lateral offset)
//                -> SignObservation {class, distance_m, lateral_m, stamp}
//
// Backends:
//  - `classic` (signs_classic.cpp): colour proposals (red, blue, yellow, green paint, lit lamps)
//    in the part of the image where signs can be, a fixed-size HOG descriptor of each proposal, a
//    `cv::ml` classifier with a background class, a per-class box correction learnt in training,
//    per-class NMS. Its model is one OpenCV YAML file (`aurigasim train signs`).
//  - `yolo_onnx`: an Ultralytics YOLOv8-format detection export through `cv::dnn`.
//
// Loading a model (at construction) reads a file: that is the only file I/O, and it happens
// outside the per-frame path. `detect` does not throw.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/types.hpp"

namespace auriga::stack {

// ---------------------------------------------------------------------------------------------
// Classes
// ---------------------------------------------------------------------------------------------

/// The 12 classes: the nine BFMC signs (in the order of tracks::SignType, checked by a test),
/// then a traffic light by its lit lamp. Class ids are these values.
enum class SignClass : int {
  Stop = 0, Parking, Priority, Crosswalk, HighwayEntrance, HighwayExit, Roundabout, OneWay, NoEntry,
  TrafficLightRed, TrafficLightYellow, TrafficLightGreen
};
inline constexpr int kSignClassCount = 12;

/// Names in class-id order: "stop", "parking", "priority", "crosswalk", "highway_entrance",
/// "highway_exit", "roundabout", "one_way", "no_entry", "traffic_light_red",
/// "traffic_light_yellow", "traffic_light_green" (the `names` of a dataset's data.yaml).
const std::array<std::string_view, kSignClassCount>& sign_class_names();
/// Class id of a name, -1 when it is none of them.
int sign_class_id(std::string_view name);
/// True for the three traffic-light classes.
bool is_traffic_light(int class_id);
/// True when a mirror image still means the same (priority, crosswalk, highway entrance,
/// no entry, traffic lights): the augmentation may flip only these.
bool survives_horizontal_flip(int class_id);

// ---------------------------------------------------------------------------------------------
// Detections and observations
// ---------------------------------------------------------------------------------------------

/// One detection in image pixels of the frame given to detect().
struct SignDetection {
  int class_id = 0;            // SignClass value, or the model's own class index (< its names' count)
  float score = 0.0f;          // 0..1
  cv::Rect2f box;              // px, top-left origin
  // filled by SignDistance (when a distance model is configured)
  bool has_distance = false;
  double distance_m = 0.0;     // m, camera to the sign face centre (ground-plane distance)
  double lateral_m = 0.0;      // m, left of the camera's forward axis, REP-103 (left positive)
};

/// What the pipeline publishes per detection, on the robot's clock.
struct SignObservation {
  Seconds stamp_s = 0.0;       // capture stamp of the frame
  int class_id = 0;
  float score = 0.0f;
  cv::Rect2f box;              // px
  bool has_distance = false;
  double distance_m = 0.0;     // m, from the camera
  double lateral_m = 0.0;      // m, left of the camera axis
};

// ---------------------------------------------------------------------------------------------
// Detector interface
// ---------------------------------------------------------------------------------------------

/// A sign detector: one frame in, detections out. Implementations hold their model; a detector
/// is used from one thread at a time.
class SignDetector {
 public:
  virtual ~SignDetector() = default;
  /// Detections in `frame_bgr` (CV_8UC3, any size). Never throws: an unusable frame gives none.
  virtual std::vector<SignDetection> detect(const cv::Mat& frame_bgr, Seconds stamp_s) = 0;
  /// Class names of the model, by class index.
  virtual const std::vector<std::string>& class_names() const = 0;
  /// "classic", "yolo_onnx".
  virtual const char* backend() const = 0;
};

/// Which backend a SignsConfig builds.
enum class SignBackend { Classic, YoloOnnx };

/// Settings of the classic backend that are not in its model file.
struct ClassicSignConfig {
  double roi_top = 0.0;        // fraction of the image height: proposals only below this row
  double roi_bottom = 0.75;    // fraction of the image height: proposals only above this row
  double work_scale = 0.5;     // proposals are found on the frame scaled by this (speed)
  int min_box_px = 4;          // px (in the frame): smaller proposals are ignored (a far sign's paint is 4-8 px)
  int max_proposals = 24;      // per frame, largest first
};
template <class Ar>
void fields(Ar& ar, ClassicSignConfig& c) {
  ar("roi_top", c.roi_top, "", 0.0, 1.0, "top of the proposal region, fraction of the image height");
  ar("roi_bottom", c.roi_bottom, "", 0.0, 1.0, "bottom of the proposal region, fraction of the image height");
  ar("work_scale", c.work_scale, "", 0.1, 1.0, "scale of the image the proposals are found on");
  ar("min_box_px", c.min_box_px, "px", 1, 1000, "smallest proposal kept (frame pixels)");
  ar("max_proposals", c.max_proposals, "", 1, 1000, "proposals classified per frame");
}

/// Settings of the yolo_onnx backend that are not in its model file.
struct YoloSignConfig {
  std::string names;           // class names file (Ultralytics `names` YAML or a data.yaml); empty: <model>.yaml
  int input_size = 0;          // px, square network input; 0 = read from the model
  std::string dnn_backend = "opencv";  // cv::dnn backend: opencv, cuda
  std::string dnn_target = "cpu";      // cv::dnn target: cpu, cuda, cuda_fp16
};
template <class Ar>
void fields(Ar& ar, YoloSignConfig& c) {
  ar("names", c.names, "class names file (names YAML or data.yaml); empty: the model's sidecar .yaml");
  ar("input_size", c.input_size, "px", 0, 4096, "network input side (0: from the model)");
  ar("dnn_backend", c.dnn_backend, "cv::dnn backend (opencv, cuda)");
  ar("dnn_target", c.dnn_target, "cv::dnn target (cpu, cuda, cuda_fp16)");
}

/// Single-camera distance (paper 3.3.2): the box height h (px, at the calibration's image
/// height) against the sign's forward distance z (m, along the camera's ground direction)
/// follows h = a / (z + b) + c, per object kind; inverted: z = a / (h - c) - b. The box centre's
/// bearing gives the lateral offset (z tan bearing) and the distance sqrt(z^2 + lateral^2).
/// Heights are scaled by calibration_height_px / frame height first, so one file serves a camera
/// at any resolution of the same field of view.
struct SignDistanceCurve {
  double a = 0.0;              // px m
  double b = 0.0;              // m
  double c = 0.0;              // px
};
struct SignDistanceConfig {
  std::string file;            // sign_distance.yaml (aurigasim calibrate sign-distance); empty: off
};
template <class Ar>
void fields(Ar& ar, SignDistanceConfig& c) {
  ar("file", c.file, "distance calibration (aurigasim calibrate sign-distance); empty: no distances");
}

/// Everything about signs in the stack.
struct SignsConfig {
  bool enabled = false;             // run a detector at all
  SignBackend backend = SignBackend::Classic;
  std::string model;                // model file (classic: .yml or .yml.gz; yolo_onnx: .onnx)
  double rate_hz = 10.0;            // Hz, detection rate (on frames the lane pipeline already has)
  double score_threshold = 0.5;     // detections below are dropped
  double nms_iou = 0.45;            // per-class non-maximum suppression overlap
  double nms_contained = 0.8;       // a box this much inside a better one of its class is dropped (1: off)
  double nms_cross_iou = 0.5;       // a box overlapping a better one of another class this much is dropped (1: off)
  int max_detections = 20;          // per frame
  ClassicSignConfig classic;
  YoloSignConfig yolo;
  SignDistanceConfig distance;
};
void validate(const SignsConfig& c);
template <class Ar>
void fields(Ar& ar, SignsConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "run the sign detector");
  ar.choice("backend", c.backend, {{"classic", SignBackend::Classic}, {"yolo_onnx", SignBackend::YoloOnnx}},
            "detector backend");
  ar("model", c.model, "model file (classic: .yml or .yml.gz from aurigasim train signs; yolo_onnx: .onnx)");
  ar("rate_hz", c.rate_hz, "Hz", 0.1, 1000, "detection rate (frames are skipped in between)");
  ar("score_threshold", c.score_threshold, "", 0.0, 1.0, "smallest score kept");
  ar("nms_iou", c.nms_iou, "", 0.0, 1.0, "per-class NMS overlap");
  ar("nms_contained", c.nms_contained, "", 0.0, 1.0,
     "a box whose area lies this much inside a better-scored box of its class is dropped (a stop sign's text band "
     "inside the sign: its height gives a distance 2-3x too far); 1 = off");
  ar("nms_cross_iou", c.nms_cross_iou, "", 0.0, 1.0,
     "a box overlapping a better-scored box of another class by more than this IoU is dropped (a priority sign "
     "with a red car behind it also called a stop sign); 1 = off");
  ar("max_detections", c.max_detections, "", 1, 1000, "detections kept per frame");
  ar("classic", c.classic, "classic backend settings");
  ar("yolo", c.yolo, "yolo_onnx backend settings");
  ar("distance", c.distance, "single-camera distance calibration");
}

// ---------------------------------------------------------------------------------------------
// Distance, factory
// ---------------------------------------------------------------------------------------------

/// The fitted box-height curves of one camera, one per class (the signs' shapes fill their
/// 6 x 6 cm faces differently: a portrait rectangle is taller than a diamond's box is not).
struct SignDistanceModel {
  int calibration_height_px = 480;   // image height the curves were fitted at
  double fx = 530.2, cx = 319.5;     // px, at calibration_height_px: bearing of a box centre
  std::array<SignDistanceCurve, kSignClassCount> curves{};  // by SignClass id
  double min_distance_m = 0.1;       // inversions are clamped to this range
  double max_distance_m = 5.0;
};
/// Reads sign_distance.yaml (OpenCV FileStorage YAML). Throws std::invalid_argument naming the
/// file and the missing or bad entry.
SignDistanceModel load_sign_distance(const std::string& file);
/// Writes it (atomically: a temporary file, then rename is the caller's business).
void save_sign_distance(const SignDistanceModel& m, const std::string& file);
/// z = a / (h - c) - b, clamped; h in px at the calibration height.
double invert_sign_height(const SignDistanceCurve& curve, double height_px, const SignDistanceModel& m);
/// Fills has_distance / distance_m / lateral_m of a detection in a frame `frame_size` large.
void estimate_distance(const SignDistanceModel& m, cv::Size frame_size, SignDetection& d);

/// Builds the configured backend, loading its model (and names) file. Throws
/// std::invalid_argument naming the file and what was expected (missing, unreadable, wrong
/// kind, names count not matching the model's outputs).
std::unique_ptr<SignDetector> make_sign_detector(const SignsConfig& c);

/// Per-class non-maximum suppression (cv::dnn::NMSBoxes per class), then, per class, every box
/// of which at least `contained` of the area lies inside a better-scored kept box (below 1; 1 =
/// off: IoU alone keeps a small box inside a large one, e.g. 41x17 in 41x43 is IoU 0.40); then
/// every box overlapping a better-scored kept box of another class by more than `cross_iou`
/// (IoU; 1 = off): two signs do not stand in one place, and the weaker call is the wrong one;
/// best score first, at most max_detections. Shared by the backends.
std::vector<SignDetection> suppress_per_class(std::vector<SignDetection> dets, float score_threshold,
                                              float nms_iou, int max_detections, float contained = 1.0f,
                                              float cross_iou = 1.0f);

}  // namespace auriga::stack
