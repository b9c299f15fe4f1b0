// Fuzz target: the lane pipeline on arbitrary images. The first bytes choose the size, depth
// and channels (most of them not the camera's: the robot-facing Pipeline must refuse those
// without throwing); the rest fill the pixels. Frames of the camera's size also go through
// LanePipeline::process, whose estimate must be finite when valid.
#include <cmath>

#include "auriga/stack/lane.hpp"
#include "auriga/stack/pipeline.hpp"
#include "fuzz_image.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auriga::stack::Pipeline pipeline{auriga::stack::PipelineConfig{}};
  static auriga::stack::LanePipeline lanes{auriga::stack::LanePipelineConfig{}};
  static double t = 0.0;
  const cv::Mat frame = auriga::fuzz::image_from(data, size);
  t += 1.0 / 30.0;
  pipeline.on_camera(t, frame);
  const auriga::stack::Command cmd = pipeline.step(t + 0.01);
  if (!std::isfinite(cmd.steer_rad) || !std::isfinite(cmd.speed_mps)) auriga::fuzz::invariant_failed("a non-finite command");
  if (lanes.preprocessor().accepts(frame)) {
    const auriga::stack::LaneResult& r = lanes.process(frame);
    const auto& e = r.estimate;
    if (e.valid && (!std::isfinite(e.distance_error_m) || !std::isfinite(e.angle_error_rad)))
      auriga::fuzz::invariant_failed("a valid lane estimate that is not finite");
  }
  return 0;
}
