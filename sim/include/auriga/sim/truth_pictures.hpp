// Pictures of a rendered frame's ground truth for people, in the debug views' colour scheme
// (stack::palette): the driving lane's left marking red, its right marking blue, every other
// marking green, sign boxes yellow; each with a legend box in the top-right corner.
#pragma once

#include <opencv2/core.hpp>

#include "auriga/render/renderer.hpp"

namespace auriga::sim {

/// A viewable colour version of `marking_labels` (CV_8U, 0 = none, i + 1 = marking i, 0 = the
/// right edge): black background, markings coloured by their role for the car in lane
/// `driving_lane` (whose right marking is index driving_lane, its left driving_lane + 1).
/// Same size as the labels, BGR8. Throws std::invalid_argument for a label image of another type.
cv::Mat label_picture(const cv::Mat& marking_labels, int driving_lane);

/// The frame darkened to a third with the markings coloured as in `label_picture` and the
/// visible sign boxes drawn with their prop ids. Same size as the frame, BGR8.
cv::Mat truth_picture(const cv::Mat& frame, const render::FrameTruth& truth, int driving_lane);

}  // namespace auriga::sim
