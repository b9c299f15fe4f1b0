// The bird's-eye stop-line and zebra detector (stack/road_marks): on synthetic binary images, and
// on frames the renderer makes of the paper_fig8 loop with the closed loop's camera and lane
// preprocessing (sim's default scenario): a stop line at known distances is found with its
// distance; nothing is found on plain straights and curves in every lighting preset; a zebra is
// a crosswalk, never a stop line.
#include "auriga/stack/road_marks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/stack/lane.hpp"
#include "auriga/tracks/generator.hpp"

namespace auriga::stack {
namespace {

BirdsEye test_geometry() {
  BirdsEyeConfig c;
  c.x_min_m = 0.5;
  c.x_max_m = 1.7;
  c.y_half_width_m = 0.5;
  return BirdsEye(c, cv::Matx33d::eye());
}

// white rectangle in vehicle coordinates (x forward, y left)
void paint(cv::Mat& b, const BirdsEye& g, double x0, double x1, double y0, double y1) {
  const int r0 = static_cast<int>(std::lround(g.row_of_x(x1) + 0.5)), r1 = static_cast<int>(std::lround(g.row_of_x(x0) - 0.5));
  const int c0 = static_cast<int>(std::lround(g.col_of_y(y1) + 0.5)), c1 = static_cast<int>(std::lround(g.col_of_y(y0) - 0.5));
  cv::rectangle(b, cv::Point(c0, r0), cv::Point(c1, r1), cv::Scalar(255), cv::FILLED);
}

cv::Mat lane_markings(const BirdsEye& g) {
  cv::Mat b = cv::Mat::zeros(g.size(), CV_8UC1);
  paint(b, g, 0.5, 1.7, 0.165, 0.185);    // left (dashed centre line, drawn solid here)
  paint(b, g, 0.5, 1.7, -0.185, -0.165);  // right edge
  return b;
}

TEST(RoadMarks, SyntheticStopLineIsFoundAtItsNearEdge) {
  const BirdsEye g = test_geometry();
  cv::Mat b = lane_markings(g);
  paint(b, g, 1.00, 1.02, -0.185, 0.185);
  RoadMarksDetector d({});
  const RoadMarks m = d.detect(b, g);
  ASSERT_TRUE(m.stop_line);
  EXPECT_NEAR(m.stop_line_x_m, 1.00, 0.011);
  EXPECT_FALSE(m.crosswalk);
}

TEST(RoadMarks, SyntheticBlobsAndSlantedLinesAreNoStopLine) {
  const BirdsEye g = test_geometry();
  RoadMarksDetector d({});
  {
    // a wide white patch (glare, a car's bonnet) is no line: its margins are white too
    cv::Mat b = lane_markings(g);
    paint(b, g, 0.9, 1.2, -0.185, 0.185);
    EXPECT_FALSE(d.detect(b, g).stop_line);
  }
  {
    // a marking crossing the corridor at a slant (a sharp turn's line ahead)
    cv::Mat b = lane_markings(g);
    cv::line(b, cv::Point(static_cast<int>(g.col_of_y(0.2)), static_cast<int>(g.row_of_x(1.0))),
             cv::Point(static_cast<int>(g.col_of_y(-0.2)), static_cast<int>(g.row_of_x(1.12))), cv::Scalar(255), 3);
    EXPECT_FALSE(d.detect(b, g).stop_line);
  }
  EXPECT_FALSE(d.detect(cv::Mat(), g).stop_line);  // no image: nothing found, no throw
}

TEST(RoadMarks, SyntheticZebraIsACrosswalkAndNoStopLine) {
  const BirdsEye g = test_geometry();
  cv::Mat b = lane_markings(g);
  for (int k = -2; k <= 2; ++k) paint(b, g, 0.9, 1.25, k * 0.07 - 0.015, k * 0.07 + 0.015);
  RoadMarksDetector d({});
  const RoadMarks m = d.detect(b, g);
  EXPECT_FALSE(m.stop_line);
  ASSERT_TRUE(m.crosswalk);
  EXPECT_NEAR(m.crosswalk_x_m, 0.9, 0.02);
  EXPECT_NEAR(m.crosswalk_length_m, 0.35, 0.03);
}

// why: the zebra's stripes pulled the lane tracker one lane over in the course (nominal, seed 2)
TEST(RoadMarks, MaskClearsTheZebraStripesButKeepsTheMarkingsCrossingIt) {
  const BirdsEye g = test_geometry();
  cv::Mat b = lane_markings(g);
  for (int k = -2; k <= 2; ++k) paint(b, g, 0.9, 1.25, k * 0.07 - 0.015, k * 0.07 + 0.015);
  RoadMarksDetector d({});
  const RoadMarks m = d.detect(b, g);
  ASSERT_TRUE(m.crosswalk);
  EXPECT_GT(d.mask_zebra(b, g, m), 0);
  const cv::Mat markings = lane_markings(g);
  // the markings are whole; of the stripes only what lies within 2 px of a marking is left
  EXPECT_EQ(cv::countNonZero(markings > b), 0);
  const cv::Mat left = b > markings;
  for (int r = 0; r < left.rows; ++r)
    for (int c = 0; c < left.cols; ++c)
      if (left.at<uchar>(r, c)) {
        EXPECT_LT(std::min(std::abs(g.y_of_col(c) - 0.175), std::abs(g.y_of_col(c) + 0.175)), 0.01 + 0.021) << r << " " << c;
      }
  EXPECT_FALSE(d.detect(b, g).crosswalk);
}

// why: the zebra's near end in the narrow near view, or half in glare, holds too few stripes
// for a zebra row; left unmasked, its stripe ends pulled the ribbon off the dashed marking
// (dash-camera crosswalk frames with both markings 78 -> 92 % once the mask reaches them)
TEST(RoadMarks, MaskReachesTheZebrasEndsThatHoldTooFewStripesForAZebraRow) {
  const BirdsEye g = test_geometry();
  cv::Mat b = lane_markings(g);
  for (int k = -2; k <= 2; ++k) paint(b, g, 1.0, 1.3, k * 0.07 - 0.015, k * 0.07 + 0.015);
  // the near 10 cm: two stripes seen (fewer than a zebra row's three in the corridor)
  for (int k : {-1, 1}) paint(b, g, 0.9, 1.0, k * 0.07 - 0.015, k * 0.07 + 0.015);
  const cv::Mat markings = lane_markings(g);
  auto stray = [&](const cv::Mat& img) {
    int n = 0;
    const cv::Mat left = img > markings;
    for (int r = 0; r < left.rows; ++r)
      for (int c = 0; c < left.cols; ++c)
        n += left.at<uchar>(r, c) && std::min(std::abs(g.y_of_col(c) - 0.175), std::abs(g.y_of_col(c) + 0.175)) > 0.031;
    return n;
  };
  RoadMarksConfig off;
  off.zebra_grow_m = 0.0;
  RoadMarksDetector plain(off), grown({});
  cv::Mat a = b.clone();
  const RoadMarks ma = plain.detect(a, g);
  ASSERT_TRUE(ma.crosswalk);
  plain.mask_zebra(a, g, ma);
  EXPECT_GT(stray(a), 20);  // the near stripe stays without the reach
  const RoadMarks mb = grown.detect(b, g);
  ASSERT_TRUE(mb.crosswalk);
  EXPECT_NEAR(mb.crosswalk_x_m, ma.crosswalk_x_m, 1e-12);  // the crosswalk's distance is the zebra rows'
  EXPECT_GT(mb.mask_row_near, mb.crosswalk_row_near);
  grown.mask_zebra(b, g, mb);
  EXPECT_EQ(stray(b), 0);
  EXPECT_EQ(cv::countNonZero(markings > b), 0);  // the markings whole
}

TEST(RoadMarks, ConfigRejectsAClearFillAboveTheLineFill) {
  RoadMarksConfig c;
  c.clear_fill_max = 0.8;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// the closed loop's camera, renderer and lane preprocessing on the paper_fig8 loop
struct Rendered {
  explicit Rendered(const tracks::RoadFeatures& features, const std::string& lighting = "nominal")
      : scenario(sim::default_scenario()),
        road(tracks::preset("paper_fig8").with_features(features)),
        renderer(config(scenario, lighting), road, {}),
        lanes(unmasked(sim::pipeline_config(scenario).lanes)),
        detector(RoadMarksConfig{}) {}
  // the detector reads the binary image before any zebra mask, as Pipeline runs it
  static LanePipelineConfig unmasked(LanePipelineConfig c) {
    c.structures.mask_zebra = false;
    return c;
  }
  static render::RendererConfig config(const sim::Scenario& s, const std::string& lighting) {
    render::RendererConfig c = sim::renderer_config(s);
    c.lighting = render::lighting_preset(lighting);
    return c;
  }
  // the vehicle origin in the driving lane at station s
  RoadMarks at(double s) {
    const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(s));
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    lanes.process(renderer.render(pose, ++frame));
    return detector.detect(lanes.result().binary, lanes.preprocessor().birds_eye());
  }
  sim::Scenario scenario;
  tracks::Road road;
  render::Renderer renderer;
  LanePipeline lanes;
  RoadMarksDetector detector;
  std::uint64_t frame = 0;
};

TEST(RoadMarks, RenderedStopLineIsFoundAtKnownDistances) {
  tracks::RoadFeatures f;
  f.stop_lines.push_back({.station_m = 5.0});
  f.stop_lines[0].sign.enabled = false;
  Rendered r(f);
  // the line's vehicle-frame x from 0.6 m (0.4 m ahead of the camera) to 1.4 m
  double worst = 0.0;
  for (double x = 0.613; x <= 1.42; x += 0.1) {  // off the 1 cm grid
    SCOPED_TRACE("line at x " + std::to_string(x));
    const RoadMarks m = r.at(5.0 - x);
    ASSERT_TRUE(m.stop_line);
    EXPECT_NEAR(m.stop_line_x_m, x, 0.03);
    EXPECT_FALSE(m.crosswalk);
    worst = std::max(worst, std::abs(m.stop_line_x_m - x));
  }
  std::printf("stop line distance: worst error %.3f m over 0.61 .. 1.41 m\n", worst);
}

TEST(RoadMarks, NoStopLineOrZebraOnPlainStraightsAndCurvesInAnyLighting) {
  // why: a false stop line would stop the car short; a false zebra would slow it on the highway
  for (const std::string lighting : {"nominal", "dim", "bright", "low_sun_glare", "coloured"}) {
    SCOPED_TRACE(lighting);
    Rendered r({}, lighting);
    int lines = 0, zebras = 0;
    // the whole 25 m loop (two straights, two 1.2 m curves) every 0.25 m
    for (double s = 0.0; s < 25.0; s += 0.25) {
      const RoadMarks m = r.at(s);
      lines += m.stop_line;
      zebras += m.crosswalk;
    }
    EXPECT_EQ(lines, 0);
    EXPECT_EQ(zebras, 0);
  }
}

TEST(RoadMarks, RenderedZebraIsACrosswalkNeverAStopLine) {
  tracks::RoadFeatures f;
  f.crosswalks.push_back({.station_m = 5.0});
  f.crosswalks[0].sign.enabled = false;
  Rendered r(f);
  int seen = 0;
  for (double x = 0.6; x <= 1.301; x += 0.05) {
    SCOPED_TRACE("zebra at x " + std::to_string(x));
    const RoadMarks m = r.at(5.0 - x);
    EXPECT_FALSE(m.stop_line);
    if (m.crosswalk) {
      ++seen;
      EXPECT_NEAR(m.crosswalk_x_m, x, 0.04);
    }
  }
  std::printf("zebra: found in %d of 15 frames\n", seen);
  // in view from 0.35 m (its stripes' length) before the bird's-eye view's far row on
  EXPECT_GE(seen, 12);
}

// why: the zebra mask kept whole columns where a marking ran on beyond the zebra, so the stripe
// 1 cm beside each marking stayed and a car turned to the road lost the slanted marking's middle;
// under low sun the glare broke the stripes ahead of the car and no zebra was found at all. On
// the dash-camera set (issue 17) both markings were found in 33 % of crosswalk frames (78 % with
// this, 92 % with the reach of the next test)
TEST(RoadMarks, BothMarkingsAreFoundThroughARenderedZebraTurnedOrInLowSun) {
  tracks::RoadFeatures f;
  f.crosswalks.push_back({.station_m = 5.0});
  f.crosswalks[0].sign.enabled = false;
  int frames = 0, both = 0;
  for (const char* lighting : {"nominal", "low_sun_glare"}) {
    Rendered r(f, lighting);
    LanePipeline lanes(sim::pipeline_config(r.scenario).lanes);
    ASSERT_TRUE(lanes.config().structures.mask_zebra);
    // a marking's lateral position in the vehicle frame where it is `ahead` m in front
    auto marking_y = [&](const render::VehiclePose& pose, int index, double ahead) {
      const double c = std::cos(pose.yaw_rad), sn = std::sin(pose.yaw_rad);
      const double off = r.road.layout().marking_offset_m(index);
      double best = 1e9, y = 0.0;
      for (double st = 3.0; st <= 7.0; st += 0.002) {
        const Eigen::Vector2d w = r.road.point_at(st, off);
        const double dx = w.x() - pose.x_m, dy = w.y() - pose.y_m;
        const double xv = c * dx + sn * dy, yv = -sn * dx + c * dy;
        if (std::abs(xv - ahead) < best) {
          best = std::abs(xv - ahead);
          y = yv;
        }
      }
      return y;
    };
    for (double heading_deg : {-7.5, 0.0, 7.5})
      for (double x : {0.8, 1.0, 1.2}) {
        const tracks::Pose2 p = r.road.lane_pose_at(5.0 - x);
        const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(),
                                       .yaw_rad = p.heading_rad + heading_deg * std::numbers::pi / 180.0};
        const LaneEstimate& e = lanes.process(r.renderer.render(pose, ++r.frame)).estimate;
        ++frames;
        // each fit on its own marking (right: index 0, left: 1) where the zebra is, within 3 cm
        const double at = x + 0.15;
        const bool ok = e.left.valid && e.right.valid && std::abs(e.left.y(at) - marking_y(pose, 1, at)) < 0.03 &&
                        std::abs(e.right.y(at) - marking_y(pose, 0, at)) < 0.03;
        both += ok;
        if (!ok) std::printf("%s heading %.1f deg, zebra at %.1f m: %s\n", lighting, heading_deg, x, to_string(e.quality));
      }
  }
  std::printf("both markings through the zebra in %d of %d frames\n", both, frames);
  EXPECT_GE(both, frames - 2);
}

}  // namespace
}  // namespace auriga::stack
