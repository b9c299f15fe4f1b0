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

using namespace palette;
const cv::Scalar kBlack(0, 0, 0);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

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

cv::Mat legend_strip(int width, const std::vector<LegendEntry>& entries, double font_scale) {
  width = std::max(width, 1);
  const int row_h = static_cast<int>(std::lround(34 * font_scale)) + 2, swatch = row_h - 6, gap = 10;
  // lay the entries out in rows first, then draw
  std::vector<std::pair<cv::Point, const LegendEntry*>> placed;
  int x = 4, row = 0;
  for (const LegendEntry& e : entries) {
    int base = 0;
    const int w = swatch + 4 + cv::getTextSize(e.text, kFont, font_scale, 1, &base).width;
    if (x > 4 && x + w > width - 4) {
      x = 4;
      ++row;
    }
    placed.emplace_back(cv::Point(x, row * row_h), &e);
    x += w + gap;
  }
  cv::Mat out(entries.empty() ? 0 : (row + 1) * row_h + 4, width, CV_8UC3, kBlack);
  for (const auto& [p, e] : placed) {
    const cv::Point tl(p.x, p.y + 5);
    if (e->line) cv::line(out, {tl.x, tl.y + swatch / 2}, {tl.x + swatch, tl.y + swatch / 2}, e->colour, 2);
    else cv::rectangle(out, cv::Rect(tl.x, tl.y, swatch, swatch), e->colour, cv::FILLED);
    cv::putText(out, e->text, {tl.x + swatch + 4, tl.y + swatch}, kFont, font_scale, kText, 1, cv::LINE_AA);
  }
  return out;
}

cv::Rect draw_legend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point corner, double font_scale) {
  if (image.empty() || entries.empty()) return {};
  int widest = 0, base = 0;
  for (const LegendEntry& e : entries)
    widest = std::max(widest, cv::getTextSize(e.text, kFont, font_scale, 1, &base).width);
  const int row_h = static_cast<int>(std::lround(34 * font_scale)) + 2, swatch = row_h - 6;
  const cv::Rect box = cv::Rect(corner.x, corner.y, widest + swatch + 14, static_cast<int>(entries.size()) * row_h + 6) &
                       cv::Rect(0, 0, image.cols, image.rows);
  if (box.empty()) return box;
  cv::Mat roi = image(box);
  roi *= 0.35;  // darkened, the picture stays faintly visible
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const cv::Point tl(corner.x + 5, corner.y + 5 + static_cast<int>(i) * row_h);
    if (e.line) cv::line(image, {tl.x, tl.y + swatch / 2}, {tl.x + swatch, tl.y + swatch / 2}, e.colour, 2, cv::LINE_AA);
    else cv::rectangle(image, cv::Rect(tl.x, tl.y, swatch, swatch), e.colour, cv::FILLED);
    cv::putText(image, e.text, {tl.x + swatch + 4, tl.y + swatch}, kFont, font_scale, kText, 1, cv::LINE_AA);
  }
  return box;
}

int birds_eye_debug_header_rows(const DebugViewConfig& config) { return config.draw_text ? 20 : 0; }

cv::Mat draw_birds_eye_debug(const LanePipeline& pipeline, const DebugViewConfig& config) {
  try {
    const LaneResult& res = pipeline.result();
    const BirdsEye& g = pipeline.preprocessor().birds_eye();
    const int s = std::clamp(config.scale, 1, 16);
    cv::Mat valid = pipeline.preprocessor().valid_mask();
    cv::Mat base(res.binary.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    base.setTo(kSeenGround, valid);    // ground the camera sees
    base.setTo(kUnassigned, res.binary);  // white pixels no lane took: noise
    auto bgr = [](const cv::Scalar& c) {
      return cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
    };
    for (const cv::Point& p : res.tracks.left.pixels) base.at<cv::Vec3b>(p) = bgr(kLeft);
    for (const cv::Point& p : res.tracks.right.pixels) base.at<cv::Vec3b>(p) = bgr(kRight);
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
    // fits in their side's colour over a black core's edge, to stand out on their own pixels
    for (const auto& [p, colour] : {std::pair{&e.left, kLeft}, std::pair{&e.right, kRight}}) {
      if (!p->valid) continue;
      const auto pts = curve_px(*p, g, p->x_min_m, p->x_max_m, s);
      cv::polylines(out, pts, false, kBlack, 5);
      cv::polylines(out, pts, false, colour, 2);
    }
    if (e.valid) {
      cv::polylines(out, curve_px(e.path, g, g.x_bottom_m(), std::max(e.path.x_max_m, g.x_bottom_m() + 0.1), s), false, kPath, 2);
      // the car's axis, for the distance error
      const int cc = static_cast<int>(std::lround((g.centre_col() + 0.5) * s));
      cv::line(out, {cc, out.rows - 1}, {cc, out.rows - 12 * s}, kText, 1);
    }
    // text and legend in strips of their own, so they never hide the ribbons
    if (config.draw_text) {
      cv::Mat header(birds_eye_debug_header_rows(config), out.cols, CV_8UC3, kBlack);
      cv::putText(header, summary(e), {4, 14}, kFont, 0.4, kText, 1, cv::LINE_AA);
      cv::vconcat(header, out, out);
    }
    if (config.draw_legend) {
      std::vector<LegendEntry> legend{{kLeft, "left lane"}, {kRight, "right lane"}, {kPath, "ideal path", true}};
      if (kind == TrackerKind::Ribbon) {
        legend.push_back({kSquare, "capture square", true});
        if (config.draw_ribbons) legend.push_back({kRibbon, "ribbon", true});
      } else {
        legend.push_back({kSquare, kind == TrackerKind::SlidingWindow ? "window" : "cluster step", true});
      }
      legend.push_back({kUnassigned, "unassigned"});
      legend.push_back({kSeenGround, "seen ground"});
      cv::vconcat(out, legend_strip(out.cols, legend), out);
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
    if (roi.size() == 4) cv::polylines(out, roi, true, kRegion, 1);
    const LaneEstimate& e = pipeline.result().estimate;
    if (e.left.valid) draw(e.left, e.left.x_min_m, e.left.x_max_m, kLeft);
    if (e.right.valid) draw(e.right, e.right.x_min_m, e.right.x_max_m, kRight);
    if (e.valid) draw(e.path, g.x_bottom_m(), std::max(e.path.x_max_m, g.x_bottom_m() + 0.1), kPath);
    if (config.draw_text) cv::putText(out, summary(e), {8, 20}, kFont, 0.6, kText, 2, cv::LINE_AA);
    if (config.draw_legend) {
      const std::vector<LegendEntry> legend{{kLeft, "left lane fit", true}, {kRight, "right lane fit", true},
                                            {kPath, "ideal path", true}, {kRegion, "bird's-eye area", true}};
      // top right: above the horizon of a forward camera, clear of the status text
      const double fs = out.cols >= 480 ? 0.4 : 0.3;
      int widest = 0, base = 0;
      for (const LegendEntry& l : legend) widest = std::max(widest, cv::getTextSize(l.text, kFont, fs, 1, &base).width);
      const int w = widest + static_cast<int>(std::lround(34 * fs)) - 4 + 14;
      draw_legend(out, legend, {std::max(0, out.cols - w - 4), 4}, fs);
    }
    return out;
  } catch (...) {
    return {};
  }
}

}  // namespace auriga::stack
