// Shared by the image fuzz targets (lanes, sign_images): an image of any size, depth and channel
// count made from the fuzz input.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <opencv2/core.hpp>

namespace auriga::fuzz {

/// An image from fuzz bytes (the lanes and sign_images targets): the first four bytes choose the
/// size (bit 0 of byte 0: the camera's 640x480, else up to 96 x 7 rows by 96 x 9 columns), the
/// depth (bit 3: one of seven, else 8-bit) and 1-4 channels; the rest fill the pixels, tiled;
/// floating-point pixels are made finite. Empty for fewer than four bytes.
inline cv::Mat image_from(const std::uint8_t* data, std::size_t size) {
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

}  // namespace auriga::fuzz
