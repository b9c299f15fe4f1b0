// Fuzz target: the classic sign detector's model file (signs.backend classic, signs.model: an
// OpenCV YAML written by `aurigasim train signs`), loaded as the stack loads it
// (make_sign_detector). A bad file must be std::invalid_argument; a model that loads must give a
// detector whose detect() does not throw (its contract) on a frame with sign-coloured patches, and
// whose detections name one of its classes with a score in [0, 1] and a finite box.
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "auriga/stack/signs.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auriga::stack::SignsConfig c;
  c.enabled = true;
  c.backend = auriga::stack::SignBackend::Classic;
  c.model = auriga::fuzz::scratch_file("model.yml", data, size);
  std::unique_ptr<auriga::stack::SignDetector> det;
  try {
    det = auriga::stack::make_sign_detector(c);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (!det) auriga::fuzz::invariant_failed("make_sign_detector returned no detector");
  const auto names = det->class_names();
  if (names.empty()) auriga::fuzz::invariant_failed("a model without class names loaded");
  // a frame with a red, a blue and a yellow patch in the proposal band
  cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::rectangle(frame, cv::Rect(20, 30, 24, 24), cv::Scalar(0, 0, 220), cv::FILLED);
  cv::circle(frame, cv::Point(80, 42), 12, cv::Scalar(200, 60, 0), cv::FILLED);
  cv::rectangle(frame, cv::Rect(120, 30, 16, 28), cv::Scalar(0, 220, 230), cv::FILLED);
  std::vector<auriga::stack::SignDetection> dets;
  try {
    dets = det->detect(frame, 0.0);
  } catch (const std::exception& e) {
    auriga::fuzz::invariant_failed(std::string("detect() threw on a model that loaded: ") + e.what());
  }
  for (const auto& d : dets) {
    if (d.class_id < 0 || d.class_id >= static_cast<int>(names.size()))
      auriga::fuzz::invariant_failed("a detection's class " + std::to_string(d.class_id) + " is not one of the " +
                                     std::to_string(names.size()) + " names");
    if (!(d.score >= 0.0f && d.score <= 1.0f)) auriga::fuzz::invariant_failed("a score outside [0, 1]");
    if (!std::isfinite(d.box.x) || !std::isfinite(d.box.y) || !std::isfinite(d.box.width) ||
        !std::isfinite(d.box.height))
      auriga::fuzz::invariant_failed("a detection box that is not finite");
  }
  return 0;
}
