// Backend constructors behind make_sign_detector.
#pragma once

#include <memory>

#include "auriga/stack/signs.hpp"

namespace auriga::stack::detail {

std::unique_ptr<SignDetector> make_classic_detector(const SignsConfig& c);
std::unique_ptr<SignDetector> make_yolo_onnx_detector(const SignsConfig& c);

}  // namespace auriga::stack::detail
