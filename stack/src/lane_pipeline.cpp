#include <cmath>
#include <exception>

#include <opencv2/imgproc.hpp>

#include "auriga/stack/lane.hpp"
#include "check.hpp"

namespace auriga::stack {

void validate(const BasePointConfig& c) {
  detail::check_range("base_points.lane_width_m", c.lane_width_m, 0.05, 5.0);
  detail::check_range("base_points.marking_width_m", c.marking_width_m, 0.002, 0.5);
  detail::check_range("base_points.search_half_width_m", c.search_half_width_m, 0.01, 5.0);
  detail::check_int("base_points.min_pixels", c.min_pixels, 1, 100000);
  detail::check_range("base_points.region_fraction", c.region_fraction, 0.05, 1.0);
  detail::check_range("base_points.start_band_m", c.start_band_m, 0.0, 1.0);
  detail::check_range("base_points.shear_search_deg", c.shear_search_deg, 0.0, 60.0);
  detail::check_range("base_points.shear_step_deg", c.shear_step_deg, 0.5, 30.0);
  detail::check_range("base_points.own_lane_ratio", c.own_lane_ratio, 0.05, 1.0);
  detail::check_range("base_points.min_peak_contrast", c.min_peak_contrast, 0.0, 100.0);
  if (c.marking_width_m >= c.lane_width_m)
    detail::fail("base_points.marking_width_m", c.marking_width_m, "must be narrower than base_points.lane_width_m");
}

void validate(const LanePipelineConfig& c) {
  validate(c.preprocess);
  validate(c.base_points);
  validate(c.ribbon);
  validate(c.sliding_window);
  validate(c.dbscan);
  validate(c.fit);
}

namespace {

const LanePipelineConfig& checked(const LanePipelineConfig& c) {
  validate(c);
  return c;
}

}  // namespace

LanePipeline::LanePipeline(const LanePipelineConfig& config)
    : config_(checked(config)),
      preprocessor_(config_.preprocess),
      ribbon_(config_.ribbon, config_.preprocess.birds_eye.m_per_px),
      sliding_(config_.sliding_window, config_.preprocess.birds_eye.m_per_px),
      dbscan_(config_.dbscan, config_.preprocess.birds_eye.m_per_px) {
  result_.binary = cv::Mat::zeros(preprocessor_.birds_eye().size(), CV_8UC1);
}

bool LanePipeline::adapt_to(const cv::Size& size) {
  if (size == preprocessor_.image_size()) return true;
  // same camera at another resolution: scale the intrinsics (pixel centres stay aligned)
  PreprocessConfig p = config_.preprocess;
  const double sx = static_cast<double>(size.width) / p.camera.width, sy = static_cast<double>(size.height) / p.camera.height;
  p.camera.fx *= sx;
  p.camera.fy *= sy;
  p.camera.cx = (p.camera.cx + 0.5) * sx - 0.5;
  p.camera.cy = (p.camera.cy + 0.5) * sy - 0.5;
  p.camera.width = size.width;
  p.camera.height = size.height;
  if (p.birds_eye.source == BirdsEyeSource::PointPairs) {
    for (size_t i = 0; i + 1 < p.birds_eye.image_points_px.size(); i += 2) {
      p.birds_eye.image_points_px[i] = (p.birds_eye.image_points_px[i] + 0.5) * sx - 0.5;
      p.birds_eye.image_points_px[i + 1] = (p.birds_eye.image_points_px[i + 1] + 0.5) * sy - 0.5;
    }
  }
  preprocessor_ = Preprocessor(p);  // throws on an unusable size; caught by process()
  return true;
}

void LanePipeline::run_preprocess(const cv::Mat& frame) { preprocessor_.run(frame, result_.binary); }

void LanePipeline::run_tracking() {
  const BirdsEye& g = preprocessor_.birds_eye();
  result_.base = find_base_points(result_.binary, g, config_.base_points, base_workspace_);
  switch (config_.tracker) {
    case TrackerKind::Ribbon: ribbon_.track(result_.binary, result_.base, result_.tracks); break;
    case TrackerKind::SlidingWindow: sliding_.track(result_.binary, result_.base, result_.tracks); break;
    case TrackerKind::Dbscan: dbscan_.track(result_.binary, result_.base, result_.tracks); break;
  }
  result_.estimate = fit_lanes(result_.tracks, g, config_.fit);
}

const LaneResult& LanePipeline::process(const cv::Mat& frame) {
  try {
    const bool usable = !frame.empty() && frame.dims == 2 && frame.depth() == CV_8U &&
                        (frame.channels() == 1 || frame.channels() == 3);
    if (!usable || !adapt_to(frame.size())) {
      result_.base = {};
      result_.tracks.left.clear();
      result_.tracks.right.clear();
      result_.binary.setTo(0);
      result_.estimate = LaneEstimate{};
      result_.estimate.quality = LaneQuality::BadInput;
      return result_;
    }
    run_preprocess(frame);
    run_tracking();
  } catch (...) {
    // the per-frame path never throws: an OpenCV or allocation failure becomes a quality
    result_.base = {};
    result_.tracks.left.clear();
    result_.tracks.right.clear();
    result_.estimate = LaneEstimate{};
    result_.estimate.quality = LaneQuality::BadInput;
  }
  return result_;
}

}  // namespace auriga::stack
