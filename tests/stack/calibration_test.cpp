// Calibration on the 20 real chessboard photos of ../shared/data/camera_cal (reference figures
// in ../shared/data/README.md: OpenCV finds 17 of 20, RMS 0.85 px, fx ~ 1157).
#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "auriga/stack/calibration.hpp"
#include "test_support.hpp"

namespace auriga::stack {
namespace {

TEST(Calibration, RealChessboardPhotosMatchTheReference) {
  const auto dir = test::shared_data_dir() / "camera_cal";
  if (test::shared_data_dir().empty() || !std::filesystem::is_directory(dir)) GTEST_SKIP() << "no " << dir;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".jpg") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 20u);
  std::vector<cv::Mat> images;
  for (const auto& f : files) images.push_back(cv::imread(f.string(), cv::IMREAD_COLOR));
  // two photos are 1281x721: calibration needs one size, as OpenCV's tutorial crops them
  for (cv::Mat& m : images) m = m(cv::Rect(0, 0, 1280, 720)).clone();
  const CalibrationResult r = calibrate_camera(images, CalibrationConfig{.board_cols = 9, .board_rows = 6, .square_m = 0.025});
  EXPECT_EQ(r.images_used, 17);
  EXPECT_NEAR(r.rms_px, 0.85, 0.1);
  EXPECT_NEAR(r.camera.fx, 1157.0, 15.0);
  EXPECT_NEAR(r.camera.fy, 1152.0, 15.0);
  EXPECT_NEAR(r.camera.cx, 666.0, 10.0);
  EXPECT_NEAR(r.camera.cy, 389.0, 10.0);
  ASSERT_GE(r.camera.distortion.size(), 5u);
  EXPECT_NEAR(r.camera.distortion[0], -0.24, 0.03);
  EXPECT_EQ(r.camera.width, 1280);
}

TEST(CameraYaml, ReadsOpenCvsCalibrationFileAndNamesWhatIsWrong) {
  const std::string good = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 520.5, 0., 321.0, 0., 519.0, 241.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.3, 0.1, 0.001, -0.001, 0. ]
)";
  CameraModel cam;
  cam.mount.height_m = 0.3;
  read_camera_yaml_text(good, "cam.yaml", cam);
  EXPECT_EQ(cam.width, 640);
  EXPECT_DOUBLE_EQ(cam.fx, 520.5);
  EXPECT_DOUBLE_EQ(cam.cy, 241.5);
  EXPECT_EQ(cam.distortion, (std::vector<double>{-0.3, 0.1, 0.001, -0.001, 0.0}));
  EXPECT_EQ(cam.mount.height_m, 0.3) << "the mount is not in the file";
  auto error_of = [](const std::string& text) {
    CameraModel c;
    try {
      read_camera_yaml_text(text, "cam.yaml", c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string bad = good;
  bad.replace(bad.find("rows: 3"), 7, "rows: 2");
  bad.replace(bad.find("520.5, 0., 321.0, "), 18, "");
  EXPECT_EQ(error_of(bad), "cam.yaml: camera_matrix: expected a 3x3 matrix");
  bad = good;
  bad.replace(bad.find("image_width: 640"), 16, "image_width: 0");
  EXPECT_EQ(error_of(bad), "cam.yaml: image_width, image_height: expected positive sizes");
  bad = good;
  bad.replace(bad.find("cols: 5"), 7, "cols: 3");
  bad.replace(bad.find(", -0.001, 0. ]"), 14, " ]");
  EXPECT_EQ(error_of(bad).rfind("cam.yaml: camera.distortion size = 3", 0), 0u) << error_of(bad);
  EXPECT_EQ(error_of("not: [yaml").rfind("cam.yaml: ", 0), 0u);
  EXPECT_EQ(error_of("").rfind("cam.yaml: ", 0), 0u);
}

TEST(Calibration, BadInputIsRejected) {
  EXPECT_THROW(calibrate_camera({}, CalibrationConfig{}), std::invalid_argument);
  std::vector<cv::Mat> blank(3, cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(128)));
  try {
    calibrate_camera(blank, CalibrationConfig{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("found in 0 of 3 images"), std::string::npos) << e.what();
  }
  std::vector<cv::Mat> mixed = {cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))};
  EXPECT_THROW(calibrate_camera(mixed, CalibrationConfig{}), std::invalid_argument);
  EXPECT_THROW(calibrate_camera(blank, CalibrationConfig{.square_m = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::stack
