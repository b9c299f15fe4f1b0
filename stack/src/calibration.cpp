#include "auriga/stack/calibration.hpp"

#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "check.hpp"

namespace auriga::stack {

void validate(const CalibrationConfig& c) {
  detail::check_int("calibration.board_cols", c.board_cols, 2, 100);
  detail::check_int("calibration.board_rows", c.board_rows, 2, 100);
  detail::check_range("calibration.square_m", c.square_m, 1e-4, 10.0);
  detail::check_int("calibration.min_images", c.min_images, 1, 1000);
}

CalibrationResult calibrate_camera(const std::vector<cv::Mat>& images, const CalibrationConfig& config) {
  validate(config);
  if (images.empty()) throw std::invalid_argument("calibration images: none given");
  const cv::Size size = images.front().size();
  const cv::Size board(config.board_cols, config.board_rows);
  std::vector<cv::Point3f> model;
  for (int r = 0; r < board.height; ++r)
    for (int c = 0; c < board.width; ++c)
      model.emplace_back(static_cast<float>(c * config.square_m), static_cast<float>(r * config.square_m), 0.0f);

  CalibrationResult out;
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  cv::Mat gray;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& img = images[i];
    if (img.empty()) throw std::invalid_argument("calibration image " + std::to_string(i) + ": empty");
    if (img.size() != size)
      throw std::invalid_argument("calibration image " + std::to_string(i) + " = " + std::to_string(img.cols) + "x" +
                                  std::to_string(img.rows) + ": must have the size of the first image (" +
                                  std::to_string(size.width) + "x" + std::to_string(size.height) + ")");
    if (img.channels() == 3) cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
    else if (img.channels() == 4) cv::cvtColor(img, gray, cv::COLOR_BGRA2GRAY);
    else gray = img;
    std::vector<cv::Point2f> corners;
    const bool ok = cv::findChessboardCorners(gray, board, corners,
                                              cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    out.found.push_back(ok);
    if (!ok) continue;
    cv::cornerSubPix(gray, corners, {11, 11}, {-1, -1},
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-3));
    image_points.push_back(std::move(corners));
    object_points.push_back(model);
  }
  out.images_used = static_cast<int>(image_points.size());
  if (out.images_used < config.min_images)
    throw std::invalid_argument("calibration: the " + std::to_string(board.width) + "x" + std::to_string(board.height) +
                                " board was found in " + std::to_string(out.images_used) + " of " +
                                std::to_string(images.size()) + " images: need at least " +
                                std::to_string(config.min_images));
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  out.rms_px = cv::calibrateCamera(object_points, image_points, size, k, d, rvecs, tvecs);
  out.camera.width = size.width;
  out.camera.height = size.height;
  out.camera.fx = k.at<double>(0, 0);
  out.camera.fy = k.at<double>(1, 1);
  out.camera.cx = k.at<double>(0, 2);
  out.camera.cy = k.at<double>(1, 2);
  out.camera.distortion.assign(d.begin<double>(), d.end<double>());
  return out;
}

}  // namespace auriga::stack
