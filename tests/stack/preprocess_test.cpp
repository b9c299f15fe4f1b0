// Preprocessing: bird's-eye geometry, ground homography, warps and binarization.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "auriga/stack/preprocess.hpp"
#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

TEST(BirdsEye, PixelsMapToVehicleFrameMetres) {
  const Preprocessor p(PreprocessConfig{});
  const BirdsEye& g = p.birds_eye();
  EXPECT_EQ(g.cols(), 100);
  EXPECT_EQ(g.rows(), 120);
  EXPECT_DOUBLE_EQ(g.m_per_px(), 0.01);
  // row 0 is far, the bottom row near; column 0 is on the left (y > 0)
  EXPECT_NEAR(g.x_of_row(0), 1.495, 1e-12);
  EXPECT_NEAR(g.x_bottom_m(), 0.305, 1e-12);
  EXPECT_NEAR(g.y_of_col(0), 0.495, 1e-12);
  EXPECT_NEAR(g.y_of_col(99), -0.495, 1e-12);
  EXPECT_NEAR(g.centre_col(), 49.5, 1e-12);
  for (double v : {0.0, 17.25, 99.0}) {
    EXPECT_NEAR(g.col_of_y(g.y_of_col(v)), v, 1e-9);
    EXPECT_NEAR(g.row_of_x(g.x_of_row(v)), v, 1e-9);
  }
}

TEST(BirdsEye, GroundHomographyFollowsTheMountPose) {
  const CameraModel cam;
  const cv::Matx33d h = ground_homography(cam);
  // the optical axis meets the ground at h / tan(pitch), straight ahead: the principal point
  const cv::Vec3d p = h * cv::Vec3d(cam.mount.height_m / std::tan(cam.mount.pitch_rad), 0.0, 1.0);
  EXPECT_NEAR(p[0] / p[2], cam.cx, 1e-9);
  EXPECT_NEAR(p[1] / p[2], cam.cy, 1e-9);
  // left of the car is left in the image, nearer is lower
  const cv::Vec3d l = h * cv::Vec3d(0.7, 0.1, 1.0), n = h * cv::Vec3d(0.4, 0.0, 1.0);
  EXPECT_LT(l[0] / l[2], cam.cx);
  EXPECT_GT(n[1] / n[2], cam.cy);
}

TEST(BirdsEye, FourPointPairsReproduceTheCameraModel) {
  PreprocessConfig model;
  const cv::Matx33d h = ground_homography(model.camera);
  PreprocessConfig pairs = model;
  pairs.birds_eye.source = BirdsEyeSource::PointPairs;
  for (auto [x, y] : {std::pair{0.4, 0.2}, {0.4, -0.2}, {1.2, 0.4}, {1.2, -0.4}}) {
    const cv::Vec3d p = h * cv::Vec3d(x, y, 1.0);
    pairs.birds_eye.image_points_px.insert(pairs.birds_eye.image_points_px.end(), {p[0] / p[2], p[1] / p[2]});
    pairs.birds_eye.ground_points_m.insert(pairs.birds_eye.ground_points_m.end(), {x, y});
  }
  const Preprocessor a(model), b(pairs);
  for (auto [x, y] : {std::pair{0.5, 0.0}, {1.0, 0.3}, {0.35, -0.15}}) {
    cv::Point2d pa, pb;
    ASSERT_TRUE(a.birds_eye().ground_to_image(x, y, pa));
    ASSERT_TRUE(b.birds_eye().ground_to_image(x, y, pb));
    EXPECT_NEAR(cv::norm(pa - pb), 0.0, 0.05);
  }
}

// A dash camera 1.8 m ahead of the rear axle (the vehicle-frame origin), 1.3 m high: its nearest
// ground is ~4 m from the origin, which lies behind the camera. getPerspectiveTransform scales the
// homography to 1 at the origin, so every seen ground point gets a negative scale (issue 16).
PreprocessConfig dash_camera() {
  PreprocessConfig c;
  c.camera.mount = {.height_m = 1.3, .pitch_rad = 0.12, .x_m = 1.8, .y_m = 0.0};
  c.birds_eye.m_per_px = 0.05;
  c.birds_eye.x_min_m = 4.5;
  c.birds_eye.x_max_m = 15.0;
  c.birds_eye.y_half_width_m = 3.0;
  return c;
}

PreprocessConfig as_point_pairs(PreprocessConfig c, std::initializer_list<std::pair<double, double>> ground) {
  const cv::Matx33d h = ground_homography(c.camera);
  c.birds_eye.source = BirdsEyeSource::PointPairs;
  for (auto [x, y] : ground) {
    const cv::Vec3d p = h * cv::Vec3d(x, y, 1.0);
    c.birds_eye.image_points_px.insert(c.birds_eye.image_points_px.end(), {p[0] / p[2], p[1] / p[2]});
    c.birds_eye.ground_points_m.insert(c.birds_eye.ground_points_m.end(), {x, y});
  }
  return c;
}

TEST(BirdsEye, PointPairsWithTheOriginBehindTheCameraGiveTheCameraModelsView) {
  const PreprocessConfig model = dash_camera();
  const PreprocessConfig pairs = as_point_pairs(model, {{5.0, 1.5}, {5.0, -1.5}, {12.0, 3.0}, {12.0, -3.0}});
  const Preprocessor a(model), b(pairs);
  ASSERT_GT(cv::countNonZero(a.valid_mask()), a.valid_mask().total() / 2);
  cv::Mat differ;
  cv::bitwise_xor(a.valid_mask(), b.valid_mask(), differ);
  EXPECT_LT(cv::countNonZero(differ), 0.01 * a.valid_mask().total()) << "the view is not empty and is the same";
  for (auto [x, y] : {std::pair{5.5, 0.0}, {10.0, 2.0}, {14.0, -1.0}}) {
    cv::Point2d pa, pb;
    ASSERT_TRUE(a.birds_eye().ground_to_image(x, y, pa));
    ASSERT_TRUE(b.birds_eye().ground_to_image(x, y, pb)) << x << ", " << y << " is in front of the camera";
    EXPECT_NEAR(cv::norm(pa - pb), 0.0, 0.05);
  }
  // the same frame gives the same bird's-eye image
  const cv::Mat frame = test::draw_camera(test::SynthRoad{.lane_width_m = 1.5, .marking_m = 0.15}, model.camera);
  Preprocessor pa(model), pb(pairs);
  cv::Mat wa, wb, diff;
  pa.warp_raw(frame, wa);
  pb.warp_raw(frame, wb);
  ASSERT_GT(cv::countNonZero(wa.reshape(1) > 150), 100) << "markings in view";
  cv::absdiff(wa, wb, diff);
  EXPECT_LT(cv::mean(diff)[0], 2.0);
}

std::string construction_error(const PreprocessConfig& c) {
  try {
    Preprocessor p(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(BirdsEye, PointPairsThatPutTheRegionBehindTheCameraAreAnErrorNamingTheKey) {
  PreprocessConfig c = as_point_pairs(dash_camera(), {{5.0, 1.5}, {5.0, -1.5}, {12.0, 3.0}, {12.0, -3.0}});
  c.birds_eye.x_min_m = 0.1;  // the region 0.1..1.2 m is behind the camera at 1.8 m
  c.birds_eye.x_max_m = 1.2;
  c.birds_eye.m_per_px = 0.01;
  const std::string msg = construction_error(c);
  EXPECT_NE(msg.find("birds_eye.x_max_m = 1.2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("behind the camera"), std::string::npos) << msg;
}

TEST(BirdsEye, PointPairsWhoseHorizonCrossesTheFourPointsAreAnErrorNamingTheKey) {
  PreprocessConfig c = as_point_pairs(dash_camera(), {{5.0, 1.5}, {5.0, -1.5}, {12.0, 3.0}, {12.0, -3.0}});
  // swap the image points of the two far corners: no camera sees the ground like that
  std::swap(c.birds_eye.image_points_px[4], c.birds_eye.image_points_px[6]);
  std::swap(c.birds_eye.image_points_px[5], c.birds_eye.image_points_px[7]);
  const std::string msg = construction_error(c);
  EXPECT_EQ(msg.rfind("birds_eye.image_points_px", 0), 0u) << msg;
  EXPECT_NE(msg.find("horizon"), std::string::npos) << msg;
}

TEST(Preprocess, WarpPutsMarkingsAtTheirTrueLateralPosition) {
  PreprocessConfig cfg;
  Preprocessor p(cfg);
  const cv::Mat frame = test::draw_camera(test::SynthRoad{.offset_m = 0.05}, cfg.camera);
  cv::Mat bin;
  p.run(frame, bin);
  ASSERT_EQ(bin.size(), p.birds_eye().size());
  // column profile of the binary over rows 60..100 (x = 0.5..0.9 m)
  cv::Mat prof;
  cv::reduce(bin.rowRange(60, 100), prof, 0, cv::REDUCE_SUM, CV_32S);
  auto mass_near = [&](double y) {
    const int c = static_cast<int>(std::lround(p.birds_eye().col_of_y(y)));
    long s = 0;
    for (int k = c - 1; k <= c + 1; ++k) s += prof.at<int>(0, k);
    return s / 255;
  };
  EXPECT_GT(mass_near(0.185 - 0.05), 60);
  EXPECT_GT(mass_near(-0.185 - 0.05), 60);
  EXPECT_EQ(mass_near(0.0), 0);
}

TEST(Preprocess, FusedAndPaperOrdersSeeTheSameMarkings) {
  PreprocessConfig cfg;
  cfg.camera.distortion = {-0.3, 0.1, 0.001, -0.001, 0.0};
  const cv::Mat frame = test::draw_camera(test::SynthRoad{.radius_m = 1.5}, cfg.camera);
  Preprocessor fused(cfg);
  cfg.order = PreprocessOrder::Paper;
  Preprocessor paper(cfg);
  cv::Mat a, b, both, either;
  fused.run(frame, a);
  paper.run(frame, b);
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  ASSERT_GT(cv::countNonZero(either), 200);
  EXPECT_GT(static_cast<double>(cv::countNonZero(both)) / cv::countNonZero(either), 0.6);
}

// the opening-based local threshold keeps thin markings and rejects wide glare, rim included
TEST(Binarize, KeepsMarkingsAndRejectsAGlareBlob) {
  Preprocessor p(PreprocessConfig{});
  cv::Mat light(120, 100, CV_8UC1, cv::Scalar(40));
  cv::line(light, {20, 0}, {20, 119}, cv::Scalar(210), 2);
  cv::line(light, {80, 0}, {75, 119}, cv::Scalar(210), 2);
  cv::Mat glare(light.size(), CV_8UC1, cv::Scalar(0));
  cv::circle(glare, {50, 60}, 15, cv::Scalar(200), -1);
  cv::GaussianBlur(glare, glare, {0, 0}, 2.0);
  cv::add(light, glare, light);
  cv::Mat bin;
  p.binarize(light, 100.0, bin);
  EXPECT_GT(cv::countNonZero(bin.colRange(18, 23)), 200);
  EXPECT_GT(cv::countNonZero(bin.colRange(73, 83)), 200);
  EXPECT_LT(cv::countNonZero(bin(cv::Rect(30, 40, 40, 40))), 10);
}

// Matte paint inside the mat's glare is darker than the glare (BFMC mat: a mirror-like slate):
// with the dark cue on it is a marking; a dark object on a bright floor (a deep valley) and a
// dark line on a dark mat (no bright neighbourhood) are not.
TEST(Binarize, DarkPaintInsideGlareIsAMarkingWithTheGlareCue) {
  // 1 px = 1 cm: a 2 cm line 33 levels under a 245 glare (as rendered: 222 in 255), a 2 cm box
  // side 150 under it, and a 2 cm line 33 levels under a 120 mat
  cv::Mat light(120, 100, CV_8UC1, cv::Scalar(245));
  light.colRange(60, 100).setTo(120);
  cv::line(light, {20, 0}, {20, 119}, cv::Scalar(212), 2);
  cv::line(light, {45, 0}, {45, 119}, cv::Scalar(95), 2);
  cv::line(light, {80, 0}, {80, 119}, cv::Scalar(87), 2);
  PreprocessConfig c;
  Preprocessor paper(c);
  cv::Mat bin;
  paper.binarize(light, 100.0, bin);
  EXPECT_EQ(cv::countNonZero(bin.colRange(15, 26)), 0) << "bright markings only by default";
  c.binarize.glare_contrast_min = 10;
  Preprocessor glare(c);
  glare.binarize(light, 100.0, bin);
  EXPECT_GT(cv::countNonZero(bin.colRange(19, 22)), 200) << "the paint in the glare";
  EXPECT_EQ(cv::countNonZero(bin.colRange(0, 17)), 0);
  EXPECT_EQ(cv::countNonZero(bin.colRange(40, 50)), 0) << "a deep valley is a dark thing";
  EXPECT_EQ(cv::countNonZero(bin.colRange(75, 86)), 0) << "no bright neighbourhood";
}

TEST(Binarize, FollowsTheLightingLevel) {
  Preprocessor p(PreprocessConfig{});
  for (double gain : {0.5, 1.0, 1.2}) {
    cv::Mat light(60, 60, CV_8UC1, cv::Scalar(50 * gain));
    cv::line(light, {30, 0}, {30, 59}, cv::Scalar(200 * gain), 2);
    cv::Mat bin;
    p.binarize(light, 100.0, bin);
    EXPECT_GT(cv::countNonZero(bin.colRange(29, 32)), 100) << gain;
    EXPECT_EQ(cv::countNonZero(bin.colRange(0, 25)), 0) << gain;
  }
}

TEST(Preprocess, ValidMaskIsTheCameraView) {
  Preprocessor p(PreprocessConfig{});
  const cv::Mat& m = p.valid_mask();
  // the bottom corners are outside the 62 deg view at 0.3 m, the centre is inside
  EXPECT_EQ(m.at<uchar>(119, 0), 0);
  EXPECT_EQ(m.at<uchar>(119, 99), 0);
  EXPECT_EQ(m.at<uchar>(119, 50), 255);
  EXPECT_EQ(m.at<uchar>(0, 0), 255);
}

// why: the bird's-eye image's top and bottom rows are where the region of interest is cut, not
// where the camera's view ends; clearing a border there (the view border's gradient) took the
// nearest and farthest 4 cm off every marking (lane harness: 75.0 -> 77.6 % of truth points hit)
TEST(Preprocess, MarkingsReachTheBirdsEyeImagesOwnTopAndBottomRows) {
  PreprocessConfig cfg;
  Preprocessor p(cfg);
  const cv::Mat frame = test::draw_camera(test::SynthRoad{.offset_m = 0.05}, cfg.camera);
  cv::Mat bin;
  p.run(frame, bin);
  const int rows = bin.rows;
  int checked = 0;
  for (double y : {0.185 - 0.05, -0.185 - 0.05}) {
    const int c = static_cast<int>(std::lround(p.birds_eye().col_of_y(y)));
    for (int r : {0, 1, rows - 2, rows - 1}) {
      // where the camera sees the ground well beside the marking (the right one leaves the view low down)
      if (cv::countNonZero(p.valid_mask().row(r).colRange(c - 8, c + 9)) < 17) continue;
      ++checked;
      EXPECT_GT(cv::countNonZero(bin.row(r).colRange(c - 2, c + 3)), 0) << "marking at y " << y << ", row " << r;
    }
  }
  EXPECT_GE(checked, 4);
  // the view border (the bottom corners outside the camera's view) is still cleared: its pixel
  // the bilinear warp blends with the outside (1 px in the fused order, see the next test)
  const cv::Mat& m = p.binary_mask();
  EXPECT_EQ(m.at<uchar>(rows - 1, 0), 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (m.at<uchar>(r, c)) {
        for (int d = -1; d <= 1; ++d) {
          const int cc = std::clamp(c + d, 0, m.cols - 1);
          ASSERT_EQ(p.valid_mask().at<uchar>(r, cc), 255) << "row " << r << ", col " << c;
        }
      }
}

// why: a curve entry's inner marking runs along the side of the camera's view. The view border
// was cleared 4 cm deep (an opening against the black outside turned the slanted border's
// staircase into contrast), and with it that marking: on the rendered dash-camera set (issue 17)
// both markings were found in 77.0 % of frames, 87.9 % once only the border pixel is cleared
// (the outside left out of the morphology: 4.82 -> 4.52 cm RMS at 0.505 m on that set)
TEST(Preprocess, PaintAlongTheViewsSideIsKeptAndTheBorderItselfIsNoPaint) {
  PreprocessConfig cfg;
  Preprocessor p(cfg);
  const BirdsEye& g = p.birds_eye();
  const cv::Mat& valid = p.valid_mask();
  // the right side of the view as a line y = a + b x (its outermost seen pixel per row)
  double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
  for (int r = 0; r < g.rows(); ++r) {
    int c = g.cols() - 1;
    while (c > 0 && !valid.at<uchar>(r, c)) --c;
    if (c == g.cols() - 1) continue;  // the view is wider than the image here
    const double x = g.x_of_row(r), y = g.y_of_col(c);
    sx += x, sy += y, sxx += x * x, sxy += x * y, n += 1;
  }
  ASSERT_GE(n, 20);
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  // a road turned so that its right marking runs 3 cm inside that side, all the way up
  test::SynthRoad road{.heading_rad = std::atan(-b), .left = false};
  road.offset_m = -(a + 0.03) * std::cos(road.heading_rad) - 0.5 * road.lane_width_m;
  cv::Mat bin;
  p.run(test::draw_camera(road, cfg.camera), bin);
  int rows_seen = 0, rows_found = 0;
  for (int r = 0; r < g.rows(); ++r) {
    const double x = g.x_of_row(r);
    const int c = static_cast<int>(std::lround(g.col_of_y(a + 0.03 + b * x)));
    if (c < 2 || c + 2 >= g.cols() || !valid.at<uchar>(r, c)) continue;
    ++rows_seen;
    rows_found += cv::countNonZero(bin.row(r).colRange(c - 2, c + 3)) > 0;
  }
  ASSERT_GE(rows_seen, 20);
  EXPECT_GE(rows_found, 0.9 * rows_seen) << rows_found << " of " << rows_seen << " rows";
  // the border itself: a road with no paint gives no white pixel anywhere, in any light level
  for (int level : {40, 90, 160}) {
    cv::Mat empty(cfg.camera.height, cfg.camera.width, CV_8UC3, cv::Scalar::all(level));
    p.run(empty, bin);
    EXPECT_EQ(cv::countNonZero(bin), 0) << "grey " << level;
  }
  const test::SynthRoad bare{.left = false, .right = false};
  p.run(test::draw_camera(bare, cfg.camera), bin);
  EXPECT_EQ(cv::countNonZero(bin), 0);
}

TEST(Preprocess, ConfigErrorsNameTheField) {
  auto message = [](PreprocessConfig c) {
    try {
      Preprocessor p(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PreprocessConfig c;
  c.camera.fx = 0.0;
  EXPECT_EQ(message(c), "camera.fx = 0: must be within [1, 100000]");
  c = {};
  c.camera.distortion = {0.1, 0.2, 0.3};
  EXPECT_NE(message(c).find("camera.distortion size = 3"), std::string::npos);
  c = {};
  c.birds_eye.source = BirdsEyeSource::PointPairs;
  EXPECT_NE(message(c).find("birds_eye.image_points_px size = 0"), std::string::npos);
  c = {};
  c.birds_eye.x_min_m = 2.0;
  EXPECT_NE(message(c).find("birds_eye.x_max_m = 1.5: must exceed"), std::string::npos);
  c = {};
  c.binarize.contrast_min = -1;
  EXPECT_NE(message(c).find("binarize.contrast_min = -1"), std::string::npos);
}

}  // namespace
}  // namespace auriga::stack
