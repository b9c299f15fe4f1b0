#include "auriga/stack/calibration.hpp"

#include <fstream>
#include <sstream>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "check.hpp"
#include "storage_guard.hpp"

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

void read_camera_yaml_text(const std::string& text, const std::string& source, CameraModel& cam) {
  cv::Mat k, d;
  int w = 0, h = 0;
  detail::check_opencv_storage_text(text, source);
  try {
    cv::FileStorage fsr(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    if (!fsr.isOpened()) throw std::invalid_argument(source + ": not an OpenCV camera YAML");
    // the declared size first: `rows: 3, cols: 999999999` would allocate before the data is read
    // (found by fuzzing, issue 16)
    auto small_matrix = [&](const char* key, int max_numbers, cv::Mat& out) {
      const cv::FileNode n = fsr[key];
      if (n.empty()) return;
      if (n.isMap()) {
        const int rows = static_cast<int>(n["rows"]), cols = static_cast<int>(n["cols"]);
        if (rows < 0 || cols < 0 || static_cast<long long>(rows) * cols > max_numbers)
          throw std::invalid_argument(source + ": " + key + ": expected at most " + std::to_string(max_numbers) +
                                      " numbers, got rows " + std::to_string(rows) + " x cols " + std::to_string(cols));
      }
      n >> out;
    };
    small_matrix("camera_matrix", 9, k);
    small_matrix("distortion_coefficients", 14, d);
    fsr["image_width"] >> w;
    fsr["image_height"] >> h;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(source + ": not an OpenCV camera YAML: " + e.msg);
  } catch (const std::exception& e) {
    // OpenCV's parser lets std::length_error out on some malformed keys (found by fuzzing)
    throw std::invalid_argument(source + ": not an OpenCV camera YAML (" + e.what() + ")");
  }
  if (k.empty() || k.dims != 2 || k.rows != 3 || k.cols != 3 || k.channels() != 1)
    throw std::invalid_argument(source + ": camera_matrix: expected a 3x3 matrix");
  if (w <= 0 || h <= 0) throw std::invalid_argument(source + ": image_width, image_height: expected positive sizes");
  if (!d.empty() && (d.dims != 2 || d.channels() != 1 || (d.rows != 1 && d.cols != 1)))
    throw std::invalid_argument(source + ": distortion_coefficients: expected a row or column of numbers");
  k.convertTo(k, CV_64F);
  CameraModel out = cam;
  out.width = w;
  out.height = h;
  out.fx = k.at<double>(0, 0);
  out.fy = k.at<double>(1, 1);
  out.cx = k.at<double>(0, 2);
  out.cy = k.at<double>(1, 2);
  out.distortion.clear();
  if (!d.empty()) {
    d.convertTo(d, CV_64F);
    d = d.reshape(1, 1).clone();
    out.distortion.assign(d.begin<double>(), d.end<double>());
  }
  try {
    validate(out);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  cam = out;
}

void read_camera_yaml(const std::string& file, CameraModel& cam) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot open the camera file");
  std::ostringstream text;
  text << in.rdbuf();
  read_camera_yaml_text(text.str(), file, cam);
}

}  // namespace auriga::stack
