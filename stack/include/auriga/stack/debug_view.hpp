// Debug drawings of the lane pipeline (like the paper's Figs. 3 and 7): the bird's-eye image with
// the tracker's squares and ribbons (or windows), the pixels assigned to each lane, the fitted
// curves and the ideal path; and an overlay of the same on the camera frame. Returned as cv::Mat
// (BGR8); writing files is the caller's business.
#pragma once

#include <opencv2/core.hpp>

#include "auriga/stack/lane.hpp"

namespace auriga::stack {

struct DebugViewConfig {
  int scale = 4;                  // output pixels per bird's-eye pixel
  bool draw_ribbons = true;       // ribbon outlines at each step (ribbon tracker)
  bool draw_text = true;          // quality and errors in the top-left corner
};

/// The bird's-eye view of the pipeline's last result. Never throws (empty Mat on failure).
cv::Mat draw_birds_eye_debug(const LanePipeline& pipeline, const DebugViewConfig& config = {});

/// Fitted lanes and ideal path projected onto the raw camera frame, with the errors as text.
cv::Mat draw_camera_overlay(const cv::Mat& frame, const LanePipeline& pipeline, const DebugViewConfig& config = {});

void validate(const DebugViewConfig& c);

template <class Ar> void fields(Ar& ar, DebugViewConfig& c) {
  ar("scale", c.scale, "", 1, 16, "output pixels per bird's-eye pixel");
  ar("draw_ribbons", c.draw_ribbons, "", 0, 1, "draw the ribbon outlines");
  ar("draw_text", c.draw_text, "", 0, 1, "draw quality and errors");
}

}  // namespace auriga::stack
