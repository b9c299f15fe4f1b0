#include "auriga/stack/debug_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "check.hpp"

namespace auriga::stack {

void validate(const DebugViewConfig& c) { detail::check_int("debug_view.scale", c.scale, 1, 16); }

namespace {

const cv::Scalar kLeft(60, 60, 255), kRight(255, 120, 40), kPath(255, 0, 255), kFit(0, 220, 0),
    kSquare(0, 230, 255), kRibbon(255, 255, 0);

std::string summary(const LaneEstimate& e) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s  d=%+.1f cm  a=%+.1f deg", to_string(e.quality), 100.0 * e.distance_error_m,
                e.angle_error_rad * 180.0 / 3.14159265358979);
  return buf;
}

// polyline of y(x) in bird's-eye pixels over the fitted extent
std::vector<cv::Point> curve_px(const LanePolynomial& p, const BirdsEye& g, double x0, double x1, int scale) {
  std::vector<cv::Point> pts;
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    const double x = x0 + (x1 - x0) * i / n;
    const double c = g.col_of_y(p.y(x)), r = g.row_of_x(x);
    if (!std::isfinite(c) || std::abs(c) > 1e5) continue;
    pts.emplace_back(static_cast<int>(std::lround((c + 0.5) * scale)), static_cast<int>(std::lround((r + 0.5) * scale)));
  }
  return pts;
}

}  // namespace

cv::Mat draw_birds_eye_debug(const LanePipeline& pipeline, const DebugViewConfig& config) {
  try {
    const LaneResult& res = pipeline.result();
    const BirdsEye& g = pipeline.preprocessor().birds_eye();
    const int s = std::clamp(config.scale, 1, 16);
    cv::Mat valid = pipeline.preprocessor().valid_mask();
    cv::Mat base(res.binary.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    base.setTo(cv::Scalar(40, 40, 40), valid);                    // ground the camera sees
    base.setTo(cv::Scalar(150, 150, 150), res.binary);            // unassigned white: noise
    for (const cv::Point& p : res.tracks.left.pixels) base.at<cv::Vec3b>(p) = {60, 60, 255};
    for (const cv::Point& p : res.tracks.right.pixels) base.at<cv::Vec3b>(p) = {255, 120, 40};
    cv::Mat out;
    cv::resize(base, out, {base.cols * s, base.rows * s}, 0, 0, cv::INTER_NEAREST);

    const TrackerKind kind = pipeline.config().tracker;
    const RibbonTracker& ribbon = pipeline.ribbon_tracker();
    for (const LaneTrack* t : {&res.tracks.left, &res.tracks.right}) {
      for (const TrackStep& st : t->steps) {
        const cv::Point2f c((st.centre.x + 0.5f) * s, (st.centre.y + 0.5f) * s);
        if (kind == TrackerKind::Ribbon) {
          const float h = static_cast<float>(ribbon.square_half_px() * s);
          cv::rectangle(out, cv::Point2f(c.x - h, c.y - h), cv::Point2f(c.x + h, c.y + h), kSquare, 1);
          if (config.draw_ribbons) {
            std::vector<cv::Point> outline;
            for (const cv::Point2f& o : ribbon.ribbon_outline(st.heading_rad))
              outline.emplace_back(static_cast<int>(std::lround(c.x + o.x * s)), static_cast<int>(std::lround(c.y + o.y * s)));
            cv::polylines(out, outline, true, kRibbon, 1);
          }
        } else if (kind == TrackerKind::SlidingWindow) {
          const float hw = static_cast<float>(pipeline.sliding_window_tracker().margin_px() * s);
          const float hh = 0.5f * static_cast<float>(g.rows()) / static_cast<float>(std::max(1, pipeline.config().sliding_window.windows)) * s;
          cv::rectangle(out, cv::Point2f(c.x - hw, c.y - hh), cv::Point2f(c.x + hw, c.y + hh), kSquare, 1);
        } else {
          cv::circle(out, c, 3 * s, kSquare, 1);
        }
      }
    }
    const LaneEstimate& e = res.estimate;
    for (const LanePolynomial* p : {&e.left, &e.right})
      if (p->valid) cv::polylines(out, curve_px(*p, g, p->x_min_m, p->x_max_m, s), false, kFit, 2);
    if (e.valid) {
      cv::polylines(out, curve_px(e.path, g, g.x_bottom_m(), std::max(e.path.x_max_m, g.x_bottom_m() + 0.1), s), false, kPath, 2);
      // the car's axis, for the distance error
      const int cc = static_cast<int>(std::lround((g.centre_col() + 0.5) * s));
      cv::line(out, {cc, out.rows - 1}, {cc, out.rows - 12 * s}, cv::Scalar(255, 255, 255), 1);
    }
    if (config.draw_text) {
      cv::putText(out, summary(e), {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    return out;
  } catch (...) {
    return {};
  }
}

cv::Mat draw_camera_overlay(const cv::Mat& frame, const LanePipeline& pipeline, const DebugViewConfig& config) {
  try {
    cv::Mat out;
    if (frame.empty()) return out;
    if (frame.channels() == 1) cv::cvtColor(frame, out, cv::COLOR_GRAY2BGR);
    else out = frame.clone();
    const Preprocessor& pre = pipeline.preprocessor();
    const BirdsEye& g = pre.birds_eye();
    const double sx = static_cast<double>(out.cols) / pre.image_size().width,
                 sy = static_cast<double>(out.rows) / pre.image_size().height;
    auto draw = [&](const LanePolynomial& p, double x0, double x1, const cv::Scalar& colour) {
      std::vector<cv::Point> pts;
      for (int i = 0; i <= 40; ++i) {
        const double x = x0 + (x1 - x0) * i / 40;
        cv::Point2d px;
        if (pre.ground_to_raw(x, p.y(x), px) && std::abs(px.x) < 1e5 && std::abs(px.y) < 1e5)
          pts.emplace_back(static_cast<int>(std::lround(px.x * sx)), static_cast<int>(std::lround(px.y * sy)));
      }
      if (pts.size() > 1) cv::polylines(out, pts, false, colour, 2, cv::LINE_AA);
    };
    // the bird's-eye region
    std::vector<cv::Point> roi;
    for (auto [x, y] : {std::pair{g.x_min_m(), g.y_half_width_m()}, {g.x_max_m(), g.y_half_width_m()},
                        {g.x_max_m(), -g.y_half_width_m()}, {g.x_min_m(), -g.y_half_width_m()}}) {
      cv::Point2d px;
      if (pre.ground_to_raw(x, y, px) && std::abs(px.x) < 1e5 && std::abs(px.y) < 1e5)
        roi.emplace_back(static_cast<int>(std::lround(px.x * sx)), static_cast<int>(std::lround(px.y * sy)));
    }
    if (roi.size() == 4) cv::polylines(out, roi, true, cv::Scalar(90, 90, 90), 1);
    const LaneEstimate& e = pipeline.result().estimate;
    if (e.left.valid) draw(e.left, e.left.x_min_m, e.left.x_max_m, kLeft);
    if (e.right.valid) draw(e.right, e.right.x_min_m, e.right.x_max_m, kRight);
    if (e.valid) draw(e.path, g.x_bottom_m(), std::max(e.path.x_max_m, g.x_bottom_m() + 0.1), kPath);
    if (config.draw_text)
      cv::putText(out, summary(e), {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    return out;
  } catch (...) {
    return {};
  }
}

}  // namespace auriga::stack
