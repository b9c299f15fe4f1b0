// Debug drawings of the lane pipeline (like the paper's Figs. 3 and 7): the bird's-eye image with
// the tracker's squares and ribbons (or windows), the pixels assigned to each lane, the fitted
// curves and the ideal path; and an overlay of the same on the camera frame. Returned as cv::Mat
// (BGR8); writing files is the caller's business.
//
// One colour scheme serves every picture of the project (these views, the renderer's truth
// image, the Fig. 7 panels): `palette` below; each picture carries a small legend of it.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/stack/lane.hpp"

namespace auriga::stack {

/// The colours of every debug picture (BGR). Left and right are the car's (REP-103).
namespace palette {
inline const cv::Scalar kLeft{60, 60, 255};          // red: the driving lane's left marking
inline const cv::Scalar kRight{255, 120, 40};        // blue: its right marking
inline const cv::Scalar kPath{255, 0, 255};          // magenta: the ideal path (the lane's middle)
inline const cv::Scalar kOtherMarking{80, 200, 80};  // green: any other marking (truth images)
inline const cv::Scalar kSquare{0, 230, 255};        // yellow: tracker capture squares / windows
inline const cv::Scalar kRibbon{255, 255, 0};        // cyan: the ribbon tracker's look-ahead shapes
inline const cv::Scalar kUnassigned{150, 150, 150};  // grey: binarized pixels of no lane
inline const cv::Scalar kSeenGround{40, 40, 40};     // dark grey: ground the camera sees
inline const cv::Scalar kRegion{90, 90, 90};         // mid grey: the bird's-eye region's outline
inline const cv::Scalar kSign{0, 255, 255};          // yellow: sign boxes (truth images)
inline const cv::Scalar kText{255, 255, 255};        // white: status text, the car's axis
}  // namespace palette

/// One legend row: a swatch of `colour` (a filled box, or a line when `line` is true) and a text.
struct LegendEntry {
  cv::Scalar colour;
  std::string text;
  bool line = false;
};

/// A legend strip `width` pixels wide (black background, white text), entries laid out left to
/// right and wrapped into as many rows as needed. `font_scale` 0.4 gives ~14 px rows.
cv::Mat legend_strip(int width, const std::vector<LegendEntry>& entries, double font_scale = 0.4);

/// Draws a legend box (entries stacked, on a darkened background) into `image` with its
/// top-left corner at `corner`; returns the box drawn (clipped to the image).
cv::Rect draw_legend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point corner,
                     double font_scale = 0.4);

struct DebugViewConfig {
  int scale = 4;                  // output pixels per bird's-eye pixel
  bool draw_ribbons = true;       // ribbon outlines at each step (ribbon tracker)
  bool draw_text = true;          // quality and errors (the bird's-eye view: in a strip above the image)
  bool draw_legend = true;        // the colours' legend (bird's-eye: a strip below; overlay: a box)
};

/// The bird's-eye view of the pipeline's last result. Never throws (empty Mat on failure).
/// Its width is `scale` x the bird's-eye columns; with text and legend, a strip above (text)
/// and below (legend) frame the scaled bird's-eye image, which nothing is drawn over.
cv::Mat draw_birds_eye_debug(const LanePipeline& pipeline, const DebugViewConfig& config = {});

/// Number of rows above the scaled bird's-eye image in `draw_birds_eye_debug`'s output.
int birds_eye_debug_header_rows(const DebugViewConfig& config = {});

/// Fitted lanes and ideal path projected onto the raw camera frame, with the errors as text
/// and a legend box in the top-right corner. Same size as the frame.
cv::Mat draw_camera_overlay(const cv::Mat& frame, const LanePipeline& pipeline, const DebugViewConfig& config = {});

void validate(const DebugViewConfig& c);

template <class Ar> void fields(Ar& ar, DebugViewConfig& c) {
  ar("scale", c.scale, "", 1, 16, "output pixels per bird's-eye pixel");
  ar("draw_ribbons", c.draw_ribbons, "", 0, 1, "draw the ribbon outlines");
  ar("draw_text", c.draw_text, "", 0, 1, "draw quality and errors");
  ar("draw_legend", c.draw_legend, "", 0, 1, "draw the colours' legend");
}

}  // namespace auriga::stack
