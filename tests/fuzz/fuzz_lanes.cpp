// Fuzz target: the lane pipeline on arbitrary images. The first bytes choose the size, depth
// and channels (most of them not the camera's: the robot-facing Pipeline must refuse those
// without throwing); the rest fill the pixels. Frames of the camera's size also go through
// LanePipeline::process, whose estimate must be finite when valid.
#include <cmath>
#include <algorithm>
#include <cstring>

#include <opencv2/core.hpp>

#include "auriga/stack/lane.hpp"
#include "auriga/stack/pipeline.hpp"
#include "fuzz_support.hpp"

namespace {

cv::Mat image_from(const std::uint8_t* data, std::size_t size) {
  static const int depths[] = {CV_8U, CV_8S, CV_16U, CV_16S, CV_32S, CV_32F, CV_64F};
  if (size < 4) return {};
  int rows, cols;
  if (data[0] & 1) {  // the camera's size (640x480), the case that reaches the trackers
    rows = 480;
    cols = 640;
  } else {
    rows = 1 + data[1] % 96 * (data[0] & 2 ? 7 : 1);
    cols = 1 + data[2] % 96 * (data[0] & 4 ? 9 : 1);
  }
  const int depth = data[0] & 8 ? depths[data[3] % 7] : CV_8U;
  const int channels = 1 + (data[3] >> 4) % 4;
  cv::Mat m(rows, cols, CV_MAKETYPE(depth, channels));
  const std::uint8_t* src = data + 4;
  const std::size_t n = size - 4;
  const std::size_t bytes = m.total() * m.elemSize();
  auto* dst = m.ptr<std::uint8_t>();
  if (n == 0) {
    std::memset(dst, 0, bytes);
  } else {
    for (std::size_t i = 0; i < bytes; i += n) std::memcpy(dst + i, src, std::min(n, bytes - i));  // tiled
  }
  // finite pixels (NaN and inf are not images): cv::patchNaNs takes CV_32F only, so by hand
  if (depth == CV_32F || depth == CV_64F) {
    cv::Mat flat = m.reshape(1);
    for (int r = 0; r < flat.rows; ++r)
      for (int c = 0; c < flat.cols; ++c) {
        if (depth == CV_32F && !std::isfinite(flat.at<float>(r, c))) flat.at<float>(r, c) = 0.0f;
        if (depth == CV_64F && !std::isfinite(flat.at<double>(r, c))) flat.at<double>(r, c) = 0.0;
      }
  }
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auriga::stack::Pipeline pipeline{auriga::stack::PipelineConfig{}};
  static auriga::stack::LanePipeline lanes{auriga::stack::LanePipelineConfig{}};
  static double t = 0.0;
  const cv::Mat frame = image_from(data, size);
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
