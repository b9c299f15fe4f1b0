// The whole lane pipeline on synthetic camera frames: accuracy in metres and robustness.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "auriga/stack/debug_view.hpp"
#include "auriga/stack/lane.hpp"
#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

using test::SynthLook;
using test::SynthRoad;

constexpr double kDeg = std::numbers::pi / 180.0;

LaneEstimate run(const SynthRoad& road, const SynthLook& look = {}, LanePipelineConfig cfg = {}) {
  LanePipeline p(cfg);
  return p.process(test::draw_camera(road, cfg.preprocess.camera, look)).estimate;
}

// the distance error is evaluated at the bottom row (x_eval ahead of the camera), so a heading
// error adds x_eval * tan(heading) to it; for a straight road the expected value is exact
double expected_distance(const SynthRoad& road, double x_eval) {
  return road.offset_m + x_eval * std::tan(road.heading_rad);
}

TEST(LanePipeline, CentredOnStraightRoadGivesZeroErrors) {
  const LaneEstimate e = run(SynthRoad{});
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  EXPECT_NEAR(e.distance_error_m, 0.0, 0.005);
  EXPECT_NEAR(e.angle_error_rad, 0.0, 1.0 * kDeg);
  EXPECT_NEAR(e.lane_width_m, 0.37, 0.01);
}

// the sign conventions are REP-103: car left of the midline -> positive distance error
TEST(LanePipeline, LateralOffsetsHaveRep103Sign) {
  for (double off : {-0.10, -0.05, 0.05, 0.10}) {
    const LaneEstimate e = run(SynthRoad{.offset_m = off});
    ASSERT_TRUE(e.valid) << off;
    EXPECT_NEAR(e.distance_error_m, off, 0.008) << "offset " << off;
    EXPECT_NEAR(e.angle_error_rad, 0.0, 1.5 * kDeg) << "offset " << off;
  }
}

// car rotated left of the road -> positive angle error
TEST(LanePipeline, HeadingErrorsHaveRep103Sign) {
  for (double deg : {-15.0, -8.0, 8.0, 15.0}) {
    const SynthRoad road{.heading_rad = deg * kDeg};
    LanePipelineConfig cfg;
    LanePipeline p(cfg);
    const LaneEstimate e = p.process(test::draw_camera(road, cfg.preprocess.camera)).estimate;
    // at 15 deg the inner marking leaves the BFMC camera's narrow view: one lane may remain
    ASSERT_TRUE(e.valid) << deg;
    if (std::abs(deg) < 10.0) {
      EXPECT_EQ(e.quality, LaneQuality::BothLanes) << deg;
    }
    EXPECT_NEAR(e.angle_error_rad, deg * kDeg, 1.5 * kDeg) << "heading " << deg;
    EXPECT_NEAR(e.distance_error_m, expected_distance(road, e.x_eval_m), 0.01) << "heading " << deg;
  }
}

TEST(LanePipeline, DashedLeftMarkingStillGivesBothLanes) {
  const LaneEstimate e = run(SynthRoad{.offset_m = 0.04, .left_dashed = true});
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  EXPECT_NEAR(e.distance_error_m, 0.04, 0.008);
}

// the paper's biased translation: with one marking the path is half a lane beside it
TEST(LanePipeline, OneLaneOnlyFollowsItWithBiasedTranslation) {
  const LaneEstimate r = run(SynthRoad{.offset_m = 0.03, .left = false});
  ASSERT_EQ(r.quality, LaneQuality::RightOnly);
  EXPECT_NEAR(r.distance_error_m, 0.03, 0.01);
  const LaneEstimate l = run(SynthRoad{.offset_m = -0.03, .right = false});
  ASSERT_EQ(l.quality, LaneQuality::LeftOnly);
  EXPECT_NEAR(l.distance_error_m, -0.03, 0.01);
}

// A bonnet in the view (the dash-camera photos): its edge catches the light as a thin
// bright line across the image at a fixed row. The tracker took such an edge for a marking
// (heading errors up to 20 deg); as a white run across the bird's-eye rows it is cleared, and a
// mask of the image rows below it does the same.
cv::Mat with_bonnet(const SynthRoad& road, const LanePipelineConfig& cfg, double ahead_of_bottom_m) {
  Preprocessor pre(cfg.preprocess);
  const BirdsEye& g = pre.birds_eye();
  cv::Point2d edge;
  EXPECT_TRUE(pre.ground_to_raw(g.x_bottom_m() + ahead_of_bottom_m, 0.0, edge));
  cv::Mat frame = test::draw_camera(road, cfg.preprocess.camera);
  const int w = frame.cols;
  for (int u = 0; u < w; ++u) {
    // a slightly bowed edge, 3 px of highlight, the dark body below
    const double t = (u - 0.5 * w) / (0.5 * w);
    const int v0 = static_cast<int>(std::lround(edge.y + 8.0 * t * t));
    for (int v = std::max(0, v0); v < frame.rows; ++v)
      frame.at<cv::Vec3b>(v, u) = v < v0 + 3 ? cv::Vec3b(250, 250, 250) : cv::Vec3b(25, 25, 25);
  }
  return frame;
}

TEST(LanePipeline, ABonnetEdgeAcrossTheViewIsNotAMarking) {
  const SynthRoad road{.offset_m = 0.03, .heading_rad = 5.0 * kDeg};
  LanePipelineConfig plain;
  const double ahead = 0.2;  // the edge 0.2 m beyond the bird's-eye view's bottom row
  const cv::Mat frame = with_bonnet(road, plain, ahead);
  LanePipeline fooled(plain);
  const LaneEstimate bad = fooled.process(frame).estimate;
  LanePipelineConfig cfg;
  cfg.structures.max_run_m = 0.2;
  LanePipeline p(cfg);
  const LaneResult& res = p.process(frame);
  EXPECT_GT(res.structure_pixels, 10);
  const LaneEstimate& e = res.estimate;
  ASSERT_TRUE(e.valid);
  const double angle_err = std::abs(e.angle_error_rad - road.heading_rad);
  const double dist_err = std::abs(e.distance_error_m - expected_distance(road, e.x_eval_m));
  EXPECT_LT(angle_err, 0.75 * kDeg);
  EXPECT_LT(dist_err, 0.006);
  // the edge misleads the plain pipeline more (measured 0.44 deg and 0.26 cm against 0.22 deg,
  // 0.12 cm; 1.8 deg and 1.1 cm before the view's side kept its paint, session 9: the edge's
  // highlight now reaches the side and the ribbon leaves it sooner)
  ASSERT_TRUE(bad.valid);
  EXPECT_GT(std::abs(bad.angle_error_rad - road.heading_rad), 1.5 * angle_err);
  EXPECT_GT(std::abs(bad.distance_error_m - expected_distance(road, bad.x_eval_m)), 1.5 * dist_err);
  // a mask of the image rows from the bonnet down does it too, and so does a polygon around it
  cv::Point2d edge;
  Preprocessor pre(plain.preprocess);
  ASSERT_TRUE(pre.ground_to_raw(pre.birds_eye().x_bottom_m() + ahead, 0.0, edge));
  LanePipelineConfig masked;
  masked.structures.ignore_rows_from = (edge.y - 2.0) / plain.preprocess.camera.height;
  LanePipeline m(masked);
  const LaneEstimate me = m.process(frame).estimate;
  ASSERT_TRUE(me.valid);
  EXPECT_NEAR(me.angle_error_rad, road.heading_rad, 0.75 * kDeg);
  LanePipelineConfig poly;
  const double w = plain.preprocess.camera.width, h = plain.preprocess.camera.height;
  poly.structures.ignore_polygon_px = {-1, edge.y - 2.0, w, edge.y - 2.0, w, h, -1, h};
  LanePipeline q(poly);
  EXPECT_NEAR(q.process(frame).estimate.angle_error_rad, road.heading_rad, 0.75 * kDeg);
}

TEST(LanePipeline, WideRunsAreClearedAndMarkingsKept) {
  cv::Mat b(20, 60, CV_8UC1, cv::Scalar(0));
  b(cv::Rect(5, 3, 40, 2)).setTo(255);   // across the view
  b(cv::Rect(30, 0, 3, 20)).setTo(255);  // a marking along it
  EXPECT_EQ(clear_wide_runs(b, 20), 2 * 40);
  EXPECT_EQ(cv::countNonZero(b), 3 * 18);  // the marking's rows outside the run stay
  EXPECT_EQ(clear_wide_runs(b, 20), 0);
  // a line stepping down a row every 15 columns is one run with a band of a row
  cv::Mat s(20, 60, CV_8UC1, cv::Scalar(0));
  for (int c = 0; c < 60; ++c) s.at<uchar>(5 + c / 15, c) = 255;
  cv::Mat s0 = s.clone();
  EXPECT_EQ(clear_wide_runs(s0, 20, 0), 0);
  EXPECT_EQ(clear_wide_runs(s, 20, 1), 60);
  // an edge in pieces is one run with its gaps bridged; two markings a lane apart are not
  cv::Mat g(5, 60, CV_8UC1, cv::Scalar(0));
  g(cv::Rect(2, 2, 10, 1)).setTo(255);
  g(cv::Rect(15, 2, 12, 1)).setTo(255);
  cv::Mat g0 = g.clone();
  EXPECT_EQ(clear_wide_runs(g0, 20, 0, 0), 0);
  EXPECT_EQ(clear_wide_runs(g, 20, 0, 4), 22);
  cv::Mat two(5, 60, CV_8UC1, cv::Scalar(0));
  two(cv::Rect(5, 0, 3, 5)).setTo(255);
  two(cv::Rect(40, 0, 3, 5)).setTo(255);
  EXPECT_EQ(clear_wide_runs(two, 20, 1, 5), 0);
}

TEST(LanePipeline, NeighbourLaneDoesNotCaptureOurLane) {
  const LaneEstimate e = run(SynthRoad{.offset_m = 0.05, .neighbour = true});
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  EXPECT_NEAR(e.distance_error_m, 0.05, 0.008);
}

TEST(LanePipeline, GentleCurveKeepsBothLanesWithCurvatureSign) {
  for (double r : {2.0, -2.0}) {
    const LaneEstimate e = run(SynthRoad{.radius_m = r});
    ASSERT_EQ(e.quality, LaneQuality::BothLanes) << r;
    // y(x) ~ x^2 / (2R): the quadratic coefficient carries the turn direction
    EXPECT_NEAR(e.path.c[2], 0.5 / r, 0.1) << r;
  }
}

TEST(LanePipeline, EveryTrackerAgreesOnStraightRoad) {
  for (TrackerKind k : {TrackerKind::Ribbon, TrackerKind::SlidingWindow, TrackerKind::Dbscan}) {
    LanePipelineConfig cfg;
    cfg.tracker = k;
    const LaneEstimate e = run(SynthRoad{.offset_m = -0.06}, {}, cfg);
    ASSERT_EQ(e.quality, LaneQuality::BothLanes) << static_cast<int>(k);
    EXPECT_NEAR(e.distance_error_m, -0.06, 0.008) << static_cast<int>(k);
  }
}

TEST(LanePipeline, PaperOrderAgreesWithFusedOrder) {
  LanePipelineConfig cfg;
  cfg.preprocess.order = PreprocessOrder::Paper;
  const LaneEstimate e = run(SynthRoad{.offset_m = 0.05}, {}, cfg);
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  EXPECT_NEAR(e.distance_error_m, 0.05, 0.01);
}

// the paper claims reliable tracking under varying light: dim, bright and noisy frames
TEST(LanePipeline, RobustToLightingLevelAndNoise) {
  for (double gain : {0.45, 0.7, 1.15}) {
    const LaneEstimate e = run(SynthRoad{.offset_m = 0.05}, SynthLook{.gain = gain, .noise_sigma = 6.0});
    ASSERT_EQ(e.quality, LaneQuality::BothLanes) << "gain " << gain;
    EXPECT_NEAR(e.distance_error_m, 0.05, 0.01) << "gain " << gain;
  }
}

// Over 20 glare patterns (4 blobs each; one pattern passed or failed by the compiler's argument
// order until session 8, see add_glare): measured 17 with both lanes, 18 within 1 cm of the
// truth; pattern 10 gives a left-only estimate 10 cm off (open in issue 17's note)
TEST(LanePipeline, GlareBlobsDoNotBreakTheEstimate) {
  LanePipelineConfig cfg;
  int both = 0, near = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    cv::Mat frame = test::draw_camera(SynthRoad{.offset_m = -0.04}, cfg.preprocess.camera);
    test::add_glare(frame, 4, seed);
    LanePipeline p(cfg);
    const LaneEstimate e = p.process(frame).estimate;
    both += e.quality == LaneQuality::BothLanes;
    near += e.quality != LaneQuality::NoLane && std::abs(e.distance_error_m + 0.04) < 0.01;
  }
  EXPECT_GE(both, 16);
  EXPECT_GE(near, 17);
}

TEST(LanePipeline, DistortedCameraIsUndistorted) {
  LanePipelineConfig cfg;
  cfg.preprocess.camera.distortion = {-0.25, 0.08, 0.0, 0.0, 0.0};
  for (PreprocessOrder order : {PreprocessOrder::Fused, PreprocessOrder::Paper}) {
    cfg.preprocess.order = order;
    const LaneEstimate e = run(SynthRoad{.offset_m = 0.06}, {}, cfg);
    ASSERT_EQ(e.quality, LaneQuality::BothLanes);
    EXPECT_NEAR(e.distance_error_m, 0.06, 0.01);
    EXPECT_NEAR(e.angle_error_rad, 0.0, 1.5 * kDeg);
  }
}

TEST(LanePipeline, EmptyFrameIsBadInput) {
  LanePipeline p(LanePipelineConfig{});
  const LaneEstimate& e = p.process(cv::Mat()).estimate;
  EXPECT_EQ(e.quality, LaneQuality::BadInput);
  EXPECT_FALSE(e.valid);
}

TEST(LanePipeline, WrongPixelTypeIsBadInput) {
  LanePipeline p(LanePipelineConfig{});
  EXPECT_EQ(p.process(cv::Mat(480, 640, CV_16UC1, cv::Scalar(1000))).estimate.quality, LaneQuality::BadInput);
  EXPECT_EQ(p.process(cv::Mat(480, 640, CV_8UC4, cv::Scalar(0, 0, 0, 0))).estimate.quality, LaneQuality::BadInput);
  EXPECT_EQ(p.process(cv::Mat(480, 640, CV_32FC3, cv::Scalar(0, 0, 0))).estimate.quality, LaneQuality::BadInput);
}

TEST(LanePipeline, AllBlackAndAllWhiteFramesHaveNoLane) {
  LanePipeline p(LanePipelineConfig{});
  EXPECT_EQ(p.process(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0))).estimate.quality, LaneQuality::NoLane);
  EXPECT_EQ(p.process(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(255))).estimate.quality, LaneQuality::NoLane);
}

// Gaussian noise of sd 20 around a dark level, 20 frames: no tracker makes a lane of it. (At sd
// 25 about four in five such frames chain enough pixels for a lane, with the bird's-eye border
// kept or cleared alike: 33 / 32 of 40 seeds for the ribbon; the single frame this test once
// used was one of the others.)
TEST(LanePipeline, NoiseOnlyFramesHaveNoLane) {
  for (int seed = 1; seed <= 20; ++seed) {
    cv::Mat noise(480, 640, CV_8UC3);
    cv::RNG rng(static_cast<uint64_t>(seed) * 7919u);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(50), cv::Scalar::all(20));
    for (TrackerKind k : {TrackerKind::Ribbon, TrackerKind::SlidingWindow, TrackerKind::Dbscan}) {
      LanePipelineConfig cfg;
      cfg.tracker = k;
      LanePipeline p(cfg);
      const LaneEstimate& e = p.process(noise).estimate;
      EXPECT_EQ(e.quality, LaneQuality::NoLane) << "seed " << seed << ", tracker " << static_cast<int>(k) << " " << to_string(e.quality);
    }
  }
}

TEST(LanePipeline, SaltAndPepperNoiseNeverCrashes) {
  LanePipelineConfig cfg;
  for (TrackerKind k : {TrackerKind::Ribbon, TrackerKind::SlidingWindow, TrackerKind::Dbscan}) {
    cfg.tracker = k;
    LanePipeline p(cfg);
    for (int seed = 0; seed < 5; ++seed) {
      cv::Mat frame(480, 640, CV_8UC3);
      cv::RNG rng(static_cast<uint64_t>(seed));
      rng.fill(frame, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(256));
      const LaneEstimate& e = p.process(frame).estimate;
      EXPECT_NE(e.quality, LaneQuality::BadInput);
      EXPECT_TRUE(std::isfinite(e.distance_error_m) && std::isfinite(e.angle_error_rad));
    }
  }
}

TEST(LanePipeline, TinyAndHugeFramesAreHandled) {
  LanePipeline p(LanePipelineConfig{});
  for (cv::Size s : {cv::Size(1, 1), cv::Size(8, 8), cv::Size(33, 17)}) {
    const LaneEstimate& e = p.process(cv::Mat(s, CV_8UC3, cv::Scalar::all(128))).estimate;
    EXPECT_FALSE(e.valid) << s;
  }
  // the same camera at 4x the resolution: the intrinsics are scaled and the lanes still found
  CameraModel big = LanePipelineConfig{}.preprocess.camera;
  big.width *= 4;
  big.height *= 4;
  big.fx *= 4;
  big.fy *= 4;
  big.cx = (big.cx + 0.5) * 4 - 0.5;
  big.cy = (big.cy + 0.5) * 4 - 0.5;
  const cv::Mat frame = test::draw_camera(SynthRoad{.offset_m = 0.05}, big, SynthLook{.supersample = 1});
  const LaneEstimate& e = p.process(frame).estimate;
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  EXPECT_NEAR(e.distance_error_m, 0.05, 0.01);
  // and back to the native size
  const LaneEstimate& back = p.process(test::draw_camera(SynthRoad{.offset_m = -0.05}, LanePipelineConfig{}.preprocess.camera)).estimate;
  EXPECT_NEAR(back.distance_error_m, -0.05, 0.01);
}

TEST(LanePipeline, GreyscaleFramesWork) {
  LanePipelineConfig cfg;
  cv::Mat grey;
  cv::cvtColor(test::draw_camera(SynthRoad{.offset_m = 0.02}, cfg.preprocess.camera), grey, cv::COLOR_BGR2GRAY);
  LanePipeline p(cfg);
  const LaneEstimate& e = p.process(grey).estimate;
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  EXPECT_NEAR(e.distance_error_m, 0.02, 0.008);
}

TEST(LanePipeline, DebugViewsAreDrawn) {
  LanePipelineConfig cfg;
  LanePipeline p(cfg);
  const cv::Mat frame = test::draw_camera(SynthRoad{.radius_m = 0.8}, cfg.preprocess.camera);
  p.process(frame);
  const cv::Mat bev = draw_birds_eye_debug(p, DebugViewConfig{.scale = 3});
  ASSERT_EQ(bev.type(), CV_8UC3);
  EXPECT_EQ(bev.cols, 3 * p.preprocessor().birds_eye().cols());
  const cv::Mat overlay = draw_camera_overlay(frame, p);
  ASSERT_EQ(overlay.size(), frame.size());
  // something was drawn in the lane colours
  cv::Mat diff;
  cv::absdiff(overlay, frame, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 500);
}

TEST(LanePipeline, BadConfigIsRejectedWithTheField) {
  LanePipelineConfig cfg;
  cfg.ribbon.ribbon_ahead_m = 0.01;
  try {
    LanePipeline p(cfg);
    FAIL() << "accepted a ribbon smaller than its square";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ribbon.ribbon_ahead_m = 0.01"), std::string::npos) << e.what();
  }
  cfg = {};
  cfg.preprocess.birds_eye.x_max_m = 0.2;
  EXPECT_THROW(LanePipeline{cfg}, std::invalid_argument);
}

}  // namespace
}  // namespace auriga::stack
