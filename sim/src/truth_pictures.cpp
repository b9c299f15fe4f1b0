#include "auriga/sim/truth_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "auriga/stack/debug_view.hpp"

namespace auriga::sim {

namespace {

cv::Vec3b bgr(const cv::Scalar& c) {
  return {static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2])};
}

// marks the labelled pixels of `labels` in `out` by their role, then adds the legend
void paint_markings(const cv::Mat& labels, int driving_lane, bool signs, cv::Mat& out) {
  if (labels.type() != CV_8UC1 || labels.size() != out.size())
    throw std::invalid_argument("label_picture: expected a CV_8U label image of the frame's size");
  namespace p = stack::palette;
  const cv::Vec3b right = bgr(p::kRight), left = bgr(p::kLeft), other = bgr(p::kOtherMarking);
  const int right_id = driving_lane + 1, left_id = driving_lane + 2;
  for (int v = 0; v < labels.rows; ++v) {
    const uchar* l = labels.ptr<uchar>(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (l[u] == 0) continue;
      o[u] = l[u] == right_id ? right : l[u] == left_id ? left : other;
    }
  }
  std::vector<stack::LegendEntry> legend{{p::kLeft, "left marking (driving lane)"},
                                         {p::kRight, "right marking (driving lane)"},
                                         {p::kOtherMarking, "other marking"}};
  if (signs) legend.push_back({p::kSign, "sign / light box (prop id)", true});
  // below the picture, so that nothing is hidden and pixel (u, v) stays where the labels have it
  cv::vconcat(out, stack::legend_strip(out.cols, legend, out.cols >= 480 ? 0.4 : 0.3), out);
}

}  // namespace

cv::Mat label_picture(const cv::Mat& marking_labels, int driving_lane) {
  if (marking_labels.type() != CV_8UC1)
    throw std::invalid_argument("label_picture: expected a CV_8U label image");
  cv::Mat out(marking_labels.size(), CV_8UC3, cv::Scalar::all(0));
  paint_markings(marking_labels, driving_lane, false, out);
  return out;
}

cv::Mat truth_picture(const cv::Mat& frame, const render::FrameTruth& t, int driving_lane) {
  cv::Mat out = frame / 3;
  if (out.channels() == 1) cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  for (const auto& s : t.signs) {
    cv::rectangle(out, s.box, stack::palette::kSign, 1);
    cv::putText(out, std::to_string(s.prop_id), s.box.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                stack::palette::kSign, 1, cv::LINE_AA);
  }
  paint_markings(t.marking_labels, driving_lane, true, out);
  return out;
}

}  // namespace auriga::sim
