// The pictures of the renderer's truth for people: the raw label image holds ids 1-3, which look
// black in 8 bits; the colour version must be visible and coloured by the markings' roles.
#include "auriga/sim/truth_pictures.hpp"

#include <algorithm>
#include <stdexcept>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "auriga/stack/debug_view.hpp"

namespace auriga::sim {
namespace {

cv::Vec3b bgr(const cv::Scalar& c) {
  return {static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])};
}

// three vertical stripes with ids 1, 2, 3 (right edge, centre, left edge of a two-lane road)
cv::Mat two_lane_labels() {
  cv::Mat labels(240, 320, CV_8UC1, cv::Scalar(0));
  labels(cv::Rect(250, 120, 10, 120)).setTo(1);
  labels(cv::Rect(150, 120, 10, 120)).setTo(2);
  labels(cv::Rect(50, 120, 10, 120)).setTo(3);
  return labels;
}

TEST(LabelPicture, ColoursTheDrivingLanesMarkingsLikeTheDebugViews) {
  const cv::Mat labels = two_lane_labels();
  // the raw ids are near black: the reason for the colour version
  EXPECT_LE(cv::mean(labels(cv::Rect(50, 120, 210, 120)))[0], 3.0);
  const cv::Mat right_lane = label_picture(labels, 0);
  ASSERT_EQ(right_lane.type(), CV_8UC3);
  ASSERT_EQ(right_lane.cols, labels.cols);
  ASSERT_GE(right_lane.rows, labels.rows);
  EXPECT_EQ(right_lane.at<cv::Vec3b>(200, 255), bgr(stack::palette::kRight));
  EXPECT_EQ(right_lane.at<cv::Vec3b>(200, 155), bgr(stack::palette::kLeft));
  EXPECT_EQ(right_lane.at<cv::Vec3b>(200, 55), bgr(stack::palette::kOtherMarking));
  EXPECT_EQ(right_lane.at<cv::Vec3b>(200, 100), cv::Vec3b(0, 0, 0));
  // every marking pixel is bright enough to see (the brightest channel at least 200 of 255)
  for (int u : {255, 155, 55}) {
    const cv::Vec3b c = right_lane.at<cv::Vec3b>(180, u);
    EXPECT_GE(std::max({c[0], c[1], c[2]}), 200) << "column " << u;
  }
  // in the left lane the roles move one marking left
  const cv::Mat left_lane = label_picture(labels, 1);
  EXPECT_EQ(left_lane.at<cv::Vec3b>(200, 255), bgr(stack::palette::kOtherMarking));
  EXPECT_EQ(left_lane.at<cv::Vec3b>(200, 155), bgr(stack::palette::kRight));
  EXPECT_EQ(left_lane.at<cv::Vec3b>(200, 55), bgr(stack::palette::kLeft));
}

TEST(LabelPicture, CarriesALegendBelowTheLabelsWithoutMovingThem) {
  const cv::Mat labels = two_lane_labels();
  const cv::Mat pic = label_picture(labels, 0);
  ASSERT_GT(pic.rows, labels.rows + 10);
  ASSERT_EQ(pic.cols, labels.cols);
  // above the strip the picture is the labels, pixel for pixel: black where there is no marking
  cv::Mat grey, marked;
  cv::cvtColor(pic(cv::Rect(0, 0, labels.cols, labels.rows)), grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(grey), cv::countNonZero(labels));
  // the strip holds the legend's white text and its three swatches
  const cv::Mat strip = pic(cv::Rect(0, labels.rows, pic.cols, pic.rows - labels.rows));
  cv::cvtColor(strip, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 200), 50);
  for (const cv::Scalar& c : {stack::palette::kLeft, stack::palette::kRight, stack::palette::kOtherMarking}) {
    cv::inRange(strip, c, c, marked);
    EXPECT_GT(cv::countNonZero(marked), 9) << c;
  }
}

TEST(LabelPicture, RejectsAnImageThatIsNotALabelImage) {
  EXPECT_THROW(label_picture(cv::Mat(10, 10, CV_8UC3), 0), std::invalid_argument);
  EXPECT_THROW(label_picture(cv::Mat(10, 10, CV_32S), 0), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::sim
