// The yolo_onnx backend: an Ultralytics YOLOv8-format detection export through cv::dnn.
#include <stdexcept>

#include "signs_internal.hpp"

namespace auriga::stack::detail {

std::unique_ptr<SignDetector> make_yolo_onnx_detector(const SignsConfig& c) {
  throw std::invalid_argument(c.model + ": signs.backend yolo_onnx is not available in this build yet");
}

}  // namespace auriga::stack::detail
