// Pictures of a rendered frame's ground truth for people, in the debug views' colour scheme
// (stack::palette): the driving lane's left marking red, its right marking blue, every other
// marking green, sign boxes yellow; each with a legend in a strip below the picture (rows
// 0..height-1 keep the frame's pixel coordinates).
#pragma once

#include <opencv2/core.hpp>

#include "auriga/render/renderer.hpp"

namespace auriga::sim {

/// A viewable colour version of `marking_labels` (CV_8U, 0 = none, i + 1 = marking i, 0 = the
/// right edge): black background, markings coloured by their role for the car in lane
/// `driving_lane` (whose right marking is index driving_lane, its left driving_lane + 1).
/// BGR8, the labels' width, their height plus the legend strip. Throws std::invalid_argument for a label image of another type.
cv::Mat label_picture(const cv::Mat& marking_labels, int driving_lane);

/// The frame darkened to a third with the markings coloured as in `label_picture` and the
/// visible sign boxes drawn with their prop ids; BGR8, the legend strip below the frame.
cv::Mat truth_picture(const cv::Mat& frame, const render::FrameTruth& truth, int driving_lane);

}  // namespace auriga::sim
