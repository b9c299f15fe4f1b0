// Backend constructors behind make_sign_detector.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "auriga/stack/signs.hpp"

namespace auriga::stack::detail {

std::unique_ptr<SignDetector> make_classic_detector(const SignsConfig& c);
std::unique_ptr<SignDetector> make_yolo_onnx_detector(const SignsConfig& c);
/// The yolo_onnx keys: dnn backend and target names and their pairing.
void validate_yolo(const YoloSignConfig& c);
/// Class names of an Ultralytics names YAML or data.yaml (`names:` list or {index: name} map,
/// block or flow style; `nc:` checked when present). Throws std::invalid_argument with file:line:column.
std::vector<std::string> load_yolo_names(const std::string& file);

}  // namespace auriga::stack::detail
