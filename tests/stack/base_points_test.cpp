// Base points (2.1.1): histogram of the lower third, lane template, split at the highest peak.
#include <numbers>

#include <gtest/gtest.h>

#include "auriga/stack/lane.hpp"
#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

using test::SynthRoad;

struct Fixture {
  BirdsEye g = Preprocessor(PreprocessConfig{}).birds_eye();
  BasePointWorkspace ws;
  BasePoints find(const cv::Mat& b, const BasePointConfig& c = {}) { return find_base_points(b, g, c, ws); }
};

TEST(BasePoints, FindsBothMarkingsAtTheirLateralPositions) {
  Fixture f;
  for (double off : {-0.08, 0.0, 0.06}) {
    const BasePoints b = f.find(test::draw_birds_eye(SynthRoad{.offset_m = off}, f.g));
    ASSERT_TRUE(b.left_found && b.right_found) << off;
    EXPECT_NEAR(f.g.y_of_col(b.left_col), 0.185 - off, 0.01) << off;
    EXPECT_NEAR(f.g.y_of_col(b.right_col), -0.185 - off, 0.01) << off;
    // the split (template peak) is the lane centre
    EXPECT_NEAR(f.g.y_of_col(b.split_col), -off, 0.015) << off;
    EXPECT_EQ(b.left_row, f.g.rows() - 1);
  }
}

TEST(BasePoints, SingleMarkingIsClassifiedBySide) {
  Fixture f;
  const BasePoints r = f.find(test::draw_birds_eye(SynthRoad{.left = false}, f.g));
  EXPECT_FALSE(r.left_found);
  ASSERT_TRUE(r.right_found);
  EXPECT_NEAR(f.g.y_of_col(r.right_col), -0.185, 0.01);
  const BasePoints l = f.find(test::draw_birds_eye(SynthRoad{.right = false}, f.g));
  EXPECT_TRUE(l.left_found);
  EXPECT_FALSE(l.right_found);
}

// three markings (our lane and the one to its left): the template matches both lanes equally,
// and the tie goes to the lane under the car
TEST(BasePoints, PicksTheCarsLaneNextToANeighbourLane) {
  Fixture f;
  const BasePoints b = f.find(test::draw_birds_eye(SynthRoad{.offset_m = 0.05, .neighbour = true}, f.g));
  ASSERT_TRUE(b.left_found && b.right_found);
  EXPECT_NEAR(f.g.y_of_col(b.left_col), 0.135, 0.01);
  EXPECT_NEAR(f.g.y_of_col(b.right_col), -0.235, 0.01);
}

TEST(BasePoints, DashedGapAtTheBottomStartsAtTheFirstDash) {
  Fixture f;
  // shift the dash pattern so the bottom of the image sits in a gap
  SynthRoad road{.left_dashed = true, .dash_on_m = 0.045, .dash_off_m = 0.045};
  road.offset_m = 0.0;
  cv::Mat img = test::draw_birds_eye(road, f.g);
  cv::rectangle(img, cv::Rect(0, f.g.rows() - 4, 45, 4), cv::Scalar(0), -1);
  const BasePoints b = f.find(img);
  ASSERT_TRUE(b.left_found);
  EXPECT_LT(b.left_row, f.g.rows() - 4);
  EXPECT_EQ(img.at<uchar>(static_cast<int>(b.left_row), static_cast<int>(std::lround(b.left_col))), 255);
}

// A car turned to the road sees slanted markings, whose column histogram smears over many
// columns. The histogram is taken along the markings' direction instead (found by search: the
// most concentrated histogram), which recovers that direction and the car's markings.
TEST(BasePoints, SlantedMarkingsAreFoundAlongTheirDirection) {
  Fixture f;
  for (double deg : {-15.0, -10.0, 10.0, 15.0})
    for (double off : {-0.08, 0.0, 0.08}) {
      const double th = deg * std::numbers::pi / 180.0;
      const SynthRoad road{.offset_m = off, .heading_rad = th, .left_dashed = true};
      cv::Mat labels;
      const cv::Mat img = test::draw_birds_eye(road, f.g, &labels);
      const BasePoints b = f.find(img);
      ASSERT_TRUE(b.left_found && b.right_found) << deg << " " << off;
      EXPECT_EQ(labels.at<uchar>(static_cast<int>(b.left_row), static_cast<int>(std::lround(b.left_col))), 1) << deg;
      EXPECT_EQ(labels.at<uchar>(static_cast<int>(b.right_row), static_cast<int>(std::lround(b.right_col))), 2) << deg;
      // columns per row up the image: a road running right (car turned left) moves right
      EXPECT_NEAR(b.slope, -std::tan(th), 0.06) << deg;
      // the split is the lane centre at the bottom row
      EXPECT_NEAR(f.g.y_of_col(b.split_col), -off / std::cos(th) - f.g.x_bottom_m() * std::tan(th), 0.02) << deg;
    }
  // the paper's column histogram: no direction
  BasePointConfig paper;
  paper.shear_search_deg = 0.0;
  const SynthRoad road{.heading_rad = 0.26};
  EXPECT_EQ(f.find(test::draw_birds_eye(road, f.g), paper).slope, 0.0);
}

TEST(BasePoints, NothingToFind) {
  Fixture f;
  EXPECT_FALSE(f.find(cv::Mat()).left_found);
  const BasePoints z = f.find(cv::Mat(f.g.size(), CV_8UC1, cv::Scalar(0)));
  EXPECT_FALSE(z.left_found || z.right_found);
  const BasePoints t = f.find(cv::Mat(2, 2, CV_8UC1, cv::Scalar(255)));
  EXPECT_FALSE(t.left_found || t.right_found);
  const BasePoints w = f.find(cv::Mat(f.g.size(), CV_16UC1, cv::Scalar(255)));
  EXPECT_FALSE(w.left_found || w.right_found);
}

}  // namespace
}  // namespace auriga::stack
