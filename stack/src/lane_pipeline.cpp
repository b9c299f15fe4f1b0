#include <algorithm>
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
  validate(c.identity);
  validate(c.structures);
}

void validate(const StructureConfig& c) {
  detail::check_range("structures.max_run_m", c.max_run_m, 0.0, 10.0);
  detail::check_range("structures.band_m", c.band_m, 0.0, 0.5);
  detail::check_range("structures.gap_m", c.gap_m, 0.0, 0.5);
  detail::check_range("structures.ignore_rows_from", c.ignore_rows_from, 0.0, 1.0);
  if (!c.ignore_polygon_px.empty() && (c.ignore_polygon_px.size() % 2 != 0 || c.ignore_polygon_px.size() < 6))
    detail::fail("structures.ignore_polygon_px", c.ignore_polygon_px.size(),
                 "values: must be pairs u,v of at least 3 points");
}

int clear_wide_runs(cv::Mat& binary, int max_run_px, int band_rows, int gap_px) {
  if (binary.empty() || binary.type() != CV_8UC1 || max_run_px <= 0) return 0;
  // runs are taken on the rows within +-band_rows together, so an edge that is slanted or bowed
  // by a row or two still makes one run; the pixels of the row inside such a run are cleared
  band_rows = std::max(0, band_rows);
  gap_px = std::max(0, gap_px);
  const cv::Mat src = binary.clone();
  std::vector<uchar> band(static_cast<std::size_t>(binary.cols));
  int cleared = 0;
  for (int r = 0; r < binary.rows; ++r) {
    std::fill(band.begin(), band.end(), uchar{0});
    for (int k = std::max(0, r - band_rows); k <= std::min(binary.rows - 1, r + band_rows); ++k) {
      const uchar* q = src.ptr<uchar>(k);
      for (int c = 0; c < binary.cols; ++c) band[static_cast<std::size_t>(c)] |= q[c];
    }
    uchar* p = binary.ptr<uchar>(r);
    // a run may have gaps of up to gap_px (an edge binarized in pieces); it counts when it is
    // longer than max_run_px and mostly white
    for (int c = 0; c < binary.cols;) {
      if (!band[static_cast<std::size_t>(c)]) {
        ++c;
        continue;
      }
      int e = c, last = c, white = 0;
      while (e < binary.cols && e - last <= gap_px + 1) {
        if (band[static_cast<std::size_t>(e)]) {
          last = e;
          ++white;
        }
        ++e;
      }
      const int span = last + 1 - c;
      if (span > max_run_px && 2 * white >= span)
        for (int i = c; i <= last; ++i)
          if (p[i]) {
            p[i] = 0;
            ++cleared;
          }
      c = last + 1;
    }
  }
  return cleared;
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
  build_ignore_mask();
}

void LanePipeline::build_ignore_mask() {
  const StructureConfig& sc = config_.structures;
  keep_mask_.release();
  if (sc.ignore_rows_from >= 1.0 && sc.ignore_polygon_px.empty()) return;
  // the configured camera's pixels, scaled to the size the preprocessor runs at
  const cv::Size size = preprocessor_.image_size();
  const double sx = static_cast<double>(size.width) / config_.preprocess.camera.width;
  const double sy = static_cast<double>(size.height) / config_.preprocess.camera.height;
  std::vector<cv::Point2f> polygon;
  for (std::size_t i = 0; i + 1 < sc.ignore_polygon_px.size(); i += 2)
    polygon.emplace_back(static_cast<float>((sc.ignore_polygon_px[i] + 0.5) * sx - 0.5),
                         static_cast<float>((sc.ignore_polygon_px[i + 1] + 0.5) * sy - 0.5));
  const BirdsEye& g = preprocessor_.birds_eye();
  keep_mask_ = cv::Mat(g.size(), CV_8UC1, cv::Scalar(255));
  const double row_limit = sc.ignore_rows_from * size.height;
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      cv::Point2d px;
      if (!preprocessor_.ground_to_raw(g.x_of_row(r), g.y_of_col(c), px)) continue;
      const bool ignored = px.y >= row_limit ||
                           (polygon.size() >= 3 && cv::pointPolygonTest(polygon, cv::Point2f(px), false) >= 0);
      if (ignored) keep_mask_.at<uchar>(r, c) = 0;
    }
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
  build_ignore_mask();
  return true;
}

LaneGeometry LanePipeline::lane_geometry() const {
  return {.lane_width_m = config_.fit.lane_width_m,
          .marking_width_m = config_.base_points.marking_width_m,
          .dashed_marking = config_.fit.dashed_marking,
          .road_markings = config_.fit.road_markings,
          .driving_lane = config_.fit.driving_lane};
}

void LanePipeline::set_lane_geometry(const LaneGeometry& g) {
  LanePipelineConfig c = config_;
  c.base_points.lane_width_m = c.fit.lane_width_m = g.lane_width_m;
  c.base_points.marking_width_m = g.marking_width_m;
  c.fit.dashed_marking = g.dashed_marking;
  c.fit.road_markings = g.road_markings;
  c.fit.driving_lane = g.driving_lane;
  validate(c);
  config_ = c;
  prediction_.lane_width_m = carried_.lane_width_m = g.lane_width_m;
}

void LanePipeline::run_preprocess(const cv::Mat& frame) { preprocessor_.run(frame, result_.binary); }

void LanePipeline::run_tracking(const LaneMotion& motion) {
  const BirdsEye& g = preprocessor_.birds_eye();
  // what is not paint: masked image parts, runs across the view
  if (!keep_mask_.empty() && keep_mask_.size() == result_.binary.size()) cv::bitwise_and(result_.binary, keep_mask_, result_.binary);
  result_.structure_pixels = 0;
  if (config_.structures.max_run_m > 0.0)
    result_.structure_pixels =
        clear_wide_runs(result_.binary, static_cast<int>(std::lround(config_.structures.max_run_m / g.m_per_px())),
                        static_cast<int>(std::lround(config_.structures.band_m / g.m_per_px())),
                        static_cast<int>(std::lround(config_.structures.gap_m / g.m_per_px())));
  result_.zebra_pixels = 0;
  if (config_.structures.mask_zebra)
    result_.zebra_pixels = zebra_.mask_zebra(result_.binary, g, zebra_.detect(result_.binary, g));
  result_.base = find_base_points(result_.binary, g, config_.base_points, base_workspace_);
  switch (config_.tracker) {
    case TrackerKind::Ribbon: ribbon_.track(result_.binary, result_.base, result_.tracks); break;
    case TrackerKind::SlidingWindow: sliding_.track(result_.binary, result_.base, result_.tracks); break;
    case TrackerKind::Dbscan: dbscan_.track(result_.binary, result_.base, result_.tracks); break;
  }
  const MarkingEvidence evidence{&result_.binary, &preprocessor_.binary_mask()};
  if (!config_.identity.enabled) {
    result_.estimate = fit_lanes(result_.tracks, g, config_.fit, nullptr, nullptr, &evidence);
    return;
  }
  // the remembered markings carried to this frame decide which marking is which
  propagate(prediction_, motion, config_.identity);
  carried_ = prediction_;
  result_.estimate = fit_lanes(result_.tracks, g, config_.fit, &prediction_, &config_.identity, &evidence);
  remember(prediction_, result_.estimate, config_.identity);
}

const LaneResult& LanePipeline::process(const cv::Mat& frame) { return process(frame, LaneMotion{}); }

const LaneResult& LanePipeline::process(const cv::Mat& frame, const LaneMotion& motion) {
  try {
    const bool usable = !frame.empty() && frame.dims == 2 && frame.depth() == CV_8U &&
                        (frame.channels() == 1 || frame.channels() == 3);
    if (!usable || !adapt_to(frame.size())) {
      if (config_.identity.enabled) {
        propagate(prediction_, motion, config_.identity);
        carried_ = prediction_;
      }
      result_.base = {};
      result_.tracks.left.clear();
      result_.tracks.right.clear();
      result_.binary.setTo(0);
      result_.estimate = LaneEstimate{};
      result_.estimate.quality = LaneQuality::BadInput;
      return result_;
    }
    run_preprocess(frame);
    run_tracking(motion);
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
