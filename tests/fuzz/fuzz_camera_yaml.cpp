// Fuzz target: the OpenCV camera YAML reader (aurigasim lanes --camera). Bad input must be
// std::invalid_argument; a camera that reads must pass the stack's own validation.
#include "auriga/stack/calibration.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auriga::stack::CameraModel cam;
  try {
    auriga::stack::read_camera_yaml_text(text, "fuzz.yaml", cam);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  try {
    auriga::stack::validate(cam);
  } catch (const std::invalid_argument& e) {
    auriga::fuzz::invariant_failed(std::string("a camera that read is invalid: ") + e.what());
  }
  return 0;
}
