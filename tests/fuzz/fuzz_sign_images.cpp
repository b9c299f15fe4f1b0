// Fuzz target: the sign detectors on arbitrary images (issue 16: "the sign detectors on arbitrary
// images"). The shipped models of both backends (classic: stack/models/signs_classic.yml.gz;
// yolo_onnx: stack/models/signs_yolo.onnx with its names sidecar) see frames of any size, depth and
// channel count (fuzz_image.hpp: most are not the camera's; 8-bit 3-channel ones of odd sizes
// reach the letterbox and the proposal stage). detect() must not throw (its contract: an unusable
// frame gives no detections); every detection names one of the model's classes with a score in
// [0, 1] and a finite box of non-negative size; the shipped distance calibration gives every one
// a finite distance whose part along the camera axis lies within its [min, max] and a finite
// lateral offset.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "auriga/stack/signs.hpp"
#include "fuzz_image.hpp"
#include "fuzz_support.hpp"

namespace {

const std::string kModels = std::string(AURIGA_SOURCE_DIR) + "/stack/models/";

std::unique_ptr<auriga::stack::SignDetector> detector(auriga::stack::SignBackend backend, const char* file) {
  auriga::stack::SignsConfig c;
  c.enabled = true;
  c.backend = backend;
  c.model = kModels + file;
  return auriga::stack::make_sign_detector(c);
}

void check(auriga::stack::SignDetector& det, const auriga::stack::SignDistanceModel& distance, const cv::Mat& frame) {
  std::vector<auriga::stack::SignDetection> dets;
  try {
    dets = det.detect(frame, 0.0);
  } catch (const std::exception& e) {
    auriga::fuzz::invariant_failed(std::string(det.backend()) + " detect() threw: " + e.what());
  }
  const auto& names = det.class_names();
  for (auto& d : dets) {
    if (d.class_id < 0 || d.class_id >= static_cast<int>(names.size()))
      auriga::fuzz::invariant_failed(std::string(det.backend()) + ": a detection's class " + std::to_string(d.class_id) +
                                     " is not one of the " + std::to_string(names.size()) + " names");
    if (!(d.score >= 0.0f && d.score <= 1.0f))
      auriga::fuzz::invariant_failed(std::string(det.backend()) + ": a score outside [0, 1]");
    if (!std::isfinite(d.box.x) || !std::isfinite(d.box.y) || !std::isfinite(d.box.width) ||
        !std::isfinite(d.box.height) || d.box.width < 0.0f || d.box.height < 0.0f)
      auriga::fuzz::invariant_failed(std::string(det.backend()) + ": a box that is not finite or has a negative size");
    if (d.class_id < auriga::stack::kSignClassCount) {
      auriga::stack::estimate_distance(distance, frame.size(), d);
      // the calibration's [min, max] clamps the distance along the camera axis; the distance to
      // the face is that and the lateral offset together (hypot), so off the axis it can exceed max
      const double along = std::sqrt(std::max(0.0, d.distance_m * d.distance_m - d.lateral_m * d.lateral_m));
      const double tol = 1e-6 * distance.max_distance_m;
      if (d.has_distance && (!std::isfinite(d.distance_m) || !std::isfinite(d.lateral_m) ||
                             along < distance.min_distance_m - tol || along > distance.max_distance_m + tol))
        auriga::fuzz::invariant_failed(std::string(det.backend()) + ": a distance along the axis " +
                                       std::to_string(along) + " outside [min, max] or not finite");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto classic = detector(auriga::stack::SignBackend::Classic, "signs_classic.yml.gz");
  static const auto yolo = detector(auriga::stack::SignBackend::YoloOnnx, "signs_yolo.onnx");
  static const auto distance = auriga::stack::load_sign_distance(kModels + "sign_distance.yml");
  const cv::Mat frame = auriga::fuzz::image_from(data, size);
  check(*classic, distance, frame);
  check(*yolo, distance, frame);
  return 0;
}
