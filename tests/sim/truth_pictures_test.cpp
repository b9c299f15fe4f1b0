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
  ASSERT_EQ(right_lane.size(), labels.size());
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

TEST(LabelPicture, CarriesALegendInTheTopRightCorner) {
  const cv::Mat pic = label_picture(two_lane_labels(), 0);
  // the legend's text is white on the otherwise black background above the markings
  cv::Mat grey;
  cv::cvtColor(pic(cv::Rect(160, 0, 160, 80)), grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 200), 50);
  cv::cvtColor(pic(cv::Rect(0, 0, 40, 80)), grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(grey), 0);
}

TEST(LabelPicture, RejectsAnImageThatIsNotALabelImage) {
  EXPECT_THROW(label_picture(cv::Mat(10, 10, CV_8UC3), 0), std::invalid_argument);
  EXPECT_THROW(label_picture(cv::Mat(10, 10, CV_32S), 0), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::sim
