// The debug pictures: the status text and the legend sit in strips of their own (they used to
// hide the ribbons), and both views carry the palette's colours.
#include "auriga/stack/debug_view.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

TEST(DebugView, StatusTextAndLegendNeverCoverTheBirdsEyeImage) {
  LanePipelineConfig cfg;
  LanePipeline p(cfg);
  p.process(test::draw_camera(test::SynthRoad{.radius_m = 0.8}, cfg.preprocess.camera));
  const DebugViewConfig bare{.scale = 2, .draw_text = false, .draw_legend = false};
  const DebugViewConfig full{.scale = 2};
  const cv::Mat plain = draw_birds_eye_debug(p, bare);
  const cv::Mat framed = draw_birds_eye_debug(p, full);
  ASSERT_FALSE(plain.empty());
  EXPECT_EQ(plain.rows, 2 * p.preprocessor().birds_eye().rows());
  ASSERT_EQ(framed.cols, plain.cols);
  const int top = birds_eye_debug_header_rows(full);
  ASSERT_GT(top, 0);
  ASSERT_GT(framed.rows, plain.rows + top) << "a legend strip below";
  // the bird's-eye part is byte-identical with and without text and legend
  cv::Mat diff;
  cv::absdiff(framed(cv::Rect(0, top, plain.cols, plain.rows)), plain, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
  // the header holds the status text
  cv::Mat grey;
  cv::cvtColor(framed(cv::Rect(0, 0, framed.cols, top)), grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey > 128), 30);
  // the legend strip shows the left and right swatches in the lane colours
  const cv::Mat strip = framed(cv::Rect(0, top + plain.rows, framed.cols, framed.rows - top - plain.rows));
  for (const cv::Scalar& c : {palette::kLeft, palette::kRight}) {
    cv::Mat m;
    cv::inRange(strip, c, c, m);
    EXPECT_GT(cv::countNonZero(m), 9) << c;
  }
}

TEST(DebugView, CameraOverlayKeepsTheFrameSizeAndDrawsTheLegend) {
  LanePipelineConfig cfg;
  LanePipeline p(cfg);
  const cv::Mat frame = test::draw_camera(test::SynthRoad{.offset_m = 0.02}, cfg.preprocess.camera);
  p.process(frame);
  const cv::Mat with = draw_camera_overlay(frame, p);
  const cv::Mat without = draw_camera_overlay(frame, p, DebugViewConfig{.draw_legend = false});
  ASSERT_EQ(with.size(), frame.size());
  cv::Mat diff;
  cv::absdiff(with, without, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  // the legend box is drawn in the top-right quarter only
  const cv::Rect top_right(frame.cols / 2, 0, frame.cols - frame.cols / 2, frame.rows / 2);
  EXPECT_GT(cv::countNonZero(diff(top_right)), 200);
  EXPECT_EQ(cv::countNonZero(diff) - cv::countNonZero(diff(top_right)), 0);
}

}  // namespace
}  // namespace auriga::stack
