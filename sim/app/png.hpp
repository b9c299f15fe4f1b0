// One PNG writer for the subcommands: encoded in memory, written to a temporary file and
// renamed (tracks::write_file_atomic), parent folders created.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "auriga/tracks/io.hpp"

namespace auriga::app {

/// Throws std::runtime_error when the image is empty or cannot be encoded.
inline void write_png(const std::filesystem::path& file, const cv::Mat& image) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  std::vector<uchar> bytes;
  if (image.empty() || !cv::imencode(".png", image, bytes)) throw std::runtime_error("cannot encode " + file.string());
  tracks::write_file_atomic(file, std::string(bytes.begin(), bytes.end()));
}

}  // namespace auriga::app
