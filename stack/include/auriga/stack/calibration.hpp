// Camera calibration from chessboard photos (paper section 3.1: "lane detection involves camera
// calibration"). Offline, not per frame: bad input throws std::invalid_argument.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/preprocess.hpp"

namespace auriga::stack {

/// What to look for.
struct CalibrationConfig {
  int board_cols = 9;               // inner corners per row
  int board_rows = 6;               // inner corners per column
  double square_m = 0.025;          // m, side of one chessboard square
  int min_images = 3;               // boards that must be found
};

/// The outcome of `calibrate_camera`.
struct CalibrationResult {
  CameraModel camera;               // intrinsics and distortion (k1, k2, p1, p2, k3); mount untouched
  double rms_px = 0.0;              // RMS reprojection error over all used corners
  int images_used = 0;              // images where the board was found
  std::vector<bool> found;          // per input image
};

/// Finds the board in each image (sub-pixel corners) and calibrates intrinsics and distortion.
/// All images must have the same size. Throws std::invalid_argument if the config is bad, the
/// images are empty or of mixed sizes, or fewer than `min_images` boards are found.
CalibrationResult calibrate_camera(const std::vector<cv::Mat>& images, const CalibrationConfig& config);

void validate(const CalibrationConfig& c);

/// Reads OpenCV's camera YAML (camera_matrix, distortion_coefficients, image_width,
/// image_height: as OpenCV's calibration sample and `aurigasim calibrate` write it) into the
/// intrinsics and size of `camera`; its mount is untouched. `source` names the file in errors.
/// Throws std::invalid_argument ("camera.yaml: camera_matrix: expected a 3x3 matrix").
void read_camera_yaml_text(const std::string& text, const std::string& source, CameraModel& camera);
/// The same from a file.
void read_camera_yaml(const std::string& file, CameraModel& camera);

template <class Ar> void fields(Ar& ar, CalibrationConfig& c) {
  ar("board_cols", c.board_cols, "", 2, 100, "inner corners per row");
  ar("board_rows", c.board_rows, "", 2, 100, "inner corners per column");
  ar("square_m", c.square_m, "m", 1e-4, 10.0, "side of one square");
  ar("min_images", c.min_images, "", 1, 1000, "boards that must be found");
}

}  // namespace auriga::stack
