// The simulator's side of sign perception: training the classic detector from a YOLO dataset,
// and calibrating single-camera distance by rendering signs at known distances (paper 3.3.2).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/sign_truth.hpp"
#include "auriga/sim/yolo_dataset.hpp"
#include "auriga/stack/signs.hpp"
#include "auriga/stack/signs_classic.hpp"

namespace auriga::sim {

/// Training the classic detector on one or more splits of a dataset. Boxes within 1 px of the
/// image edge (cut by it) or under `ignore_below_px` high are neither positives nor background.
struct ClassicTrainOptions {
  std::vector<std::string> splits = {"train"};
  stack::ClassicTrainConfig train;
  int ignore_below_px = 8;
  int max_images = 0;              // 0: all
  std::function<void(int done, int total)> progress;
};
stack::ClassicSignModel train_classic_signs(const YoloDataset& d, const ClassicTrainOptions& o,
                                            stack::ClassicTrainReport* report = nullptr);

/// One measurement of the distance calibration.
struct SignHeightSample {
  int class_id = 0;          // stack::SignClass
  double z_m = 0.0;          // forward distance of the face centre from the camera
  double lateral_m = 0.0;    // left of the camera
  double distance_m = 0.0;   // ground-plane distance
  double height_px = 0.0;    // box height
  bool fit = true;           // used for the fit (else held out to test it)
};

/// Fit of h = a / (z + b) + c by least squares (a, c linear for each b; b by a bracketed search).
stack::SignDistanceCurve fit_sign_distance_curve(const std::vector<SignHeightSample>& samples);

/// Calibration settings: distances, lateral offsets and what measures the box.
struct SignDistanceCalibrationOptions {
  double min_m = 0.2, max_m = 2.5, step_m = 0.05;   // forward distances
  std::vector<double> laterals_m = {-0.30, -0.15, 0.0};  // right of the camera is negative
  stack::SignDetector* detector = nullptr;           // measure detected boxes (the paper's way); null: truth boxes
};
struct SignDistanceCalibration {
  stack::SignDistanceModel model;
  std::vector<SignHeightSample> samples;            // with the model's estimate of each
  std::vector<double> estimate_m;                   // per sample: the inverted distance
  double median_rel_error_fit = 0, p95_rel_error_fit = 0;        // on the fitted samples
  double median_rel_error_held = 0, p95_rel_error_held = 0;      // on the held-out ones
};
/// Renders every sign type and traffic light at the options' distances with the renderer
/// config's camera, measures the box heights and fits both curves. Every other distance is held
/// out. Throws std::invalid_argument when too few boxes were measured.
SignDistanceCalibration calibrate_sign_distance(const render::RendererConfig& rc,
                                                const SignDistanceCalibrationOptions& o);

}  // namespace auriga::sim
