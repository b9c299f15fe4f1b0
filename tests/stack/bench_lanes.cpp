// Per-stage cost of the lane pipeline on a synthetic road frame (dashed left marking, 1 m curve,
// lens distortion, sensor noise) at 640x480 and 320x240, OpenCV on one thread. Budgets (ARCHITECTURE.md): ribbon
// tracker < 0.1 ms, whole pipeline < 1.5 ms at 640x480. Run: bench_lanes --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include "auriga/stack/lane.hpp"
#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

CameraModel camera(int width) {
  CameraModel c;
  const double s = width / 640.0;
  c.width = width;
  c.height = width * 3 / 4;
  c.fx = c.fy = 530.2 * s;
  c.cx = (319.5 + 0.5) * s - 0.5;
  c.cy = (239.5 + 0.5) * s - 0.5;
  c.distortion = {-0.25, 0.08, 0.0, 0.0, 0.0};
  return c;
}

struct Setup {
  LanePipelineConfig config;
  cv::Mat frame;
  explicit Setup(int width, PreprocessOrder order = PreprocessOrder::Fused) {
    // one core, as on the robot's budget: OpenCV's thread pool only adds overhead on 12k-pixel images
    cv::setNumThreads(1);
    config.preprocess.camera = camera(width);
    config.preprocess.order = order;
    const test::SynthRoad road{.radius_m = 1.5, .offset_m = 0.03, .left_dashed = true};
    frame = test::draw_camera(road, config.preprocess.camera, test::SynthLook{.noise_sigma = 4.0});
  }
};

void BM_Undistort(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  Preprocessor p(s.config.preprocess);
  cv::Mat out;
  for (auto _ : st) {
    p.undistort(s.frame, out);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_BinarizeFullFrame(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  Preprocessor p(s.config.preprocess);
  cv::Mat und, out;
  p.undistort(s.frame, und);
  for (auto _ : st) {
    p.binarize(und, p.image_px_per_m(), out);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_WarpUndistortedToBirdsEye(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  Preprocessor p(s.config.preprocess);
  cv::Mat und, out;
  p.undistort(s.frame, und);
  for (auto _ : st) {
    p.warp(und, out);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_WarpRawFused(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  Preprocessor p(s.config.preprocess);
  cv::Mat out;
  for (auto _ : st) {
    p.warp_raw(s.frame, out);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_BinarizeBirdsEye(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  Preprocessor p(s.config.preprocess);
  cv::Mat bev, out;
  p.warp_raw(s.frame, bev);
  for (auto _ : st) {
    p.binarize(bev, 1.0 / p.birds_eye().m_per_px(), out);
    benchmark::DoNotOptimize(out.data);
  }
}

// the same with the dark cue for paint inside glare (binarize.glare_contrast_min, as the
// simulator's default scenario runs it)
void BM_BinarizeBirdsEyeGlareCue(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  PreprocessConfig c = s.config.preprocess;
  c.binarize.glare_contrast_min = 10.0;
  Preprocessor p(c);
  cv::Mat bev, out;
  p.warp_raw(s.frame, bev);
  for (auto _ : st) {
    p.binarize(bev, 1.0 / p.birds_eye().m_per_px(), out);
    benchmark::DoNotOptimize(out.data);
  }
}

void BM_BasePoints(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  LanePipeline p(s.config);
  p.run_preprocess(s.frame);
  BasePointWorkspace ws;
  for (auto _ : st) {
    BasePoints b = find_base_points(p.result().binary, p.preprocessor().birds_eye(), s.config.base_points, ws);
    benchmark::DoNotOptimize(b);
  }
}

template <class Tracker, class Config>
void run_tracker(benchmark::State& st, const Config& tc) {
  Setup s(static_cast<int>(st.range(0)));
  LanePipeline p(s.config);
  p.run_preprocess(s.frame);
  BasePointWorkspace ws;
  const BasePoints b = find_base_points(p.result().binary, p.preprocessor().birds_eye(), s.config.base_points, ws);
  Tracker t(tc, s.config.preprocess.birds_eye.m_per_px);
  LaneTracks out;
  for (auto _ : st) {
    t.track(p.result().binary, b, out);
    benchmark::DoNotOptimize(out.left.pixels.data());
  }
  st.counters["left_px"] = static_cast<double>(out.left.pixels.size());
  st.counters["right_px"] = static_cast<double>(out.right.pixels.size());
  st.counters["white_px"] = cv::countNonZero(p.result().binary);
}

void BM_RibbonTracker(benchmark::State& st) { run_tracker<RibbonTracker>(st, RibbonConfig{}); }
void BM_SlidingWindowTracker(benchmark::State& st) { run_tracker<SlidingWindowTracker>(st, SlidingWindowConfig{}); }
void BM_DbscanTracker(benchmark::State& st) { run_tracker<DbscanTracker>(st, DbscanConfig{}); }

void BM_Fit(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)));
  LanePipeline p(s.config);
  p.process(s.frame);
  for (auto _ : st) {
    LaneEstimate e = fit_lanes(p.result().tracks, p.preprocessor().birds_eye(), s.config.fit);
    benchmark::DoNotOptimize(e);
  }
}

void pipeline(benchmark::State& st, TrackerKind kind, PreprocessOrder order) {
  Setup s(static_cast<int>(st.range(0)), order);
  s.config.tracker = kind;
  LanePipeline p(s.config);
  for (auto _ : st) {
    const LaneResult& r = p.process(s.frame);
    benchmark::DoNotOptimize(r.estimate.distance_error_m);
  }
  st.counters["valid"] = p.result().estimate.valid;
}

void BM_PipelineRibbon(benchmark::State& st) { pipeline(st, TrackerKind::Ribbon, PreprocessOrder::Fused); }

// the simulator's lane configuration on top: lane identity across frames (each frame carries the
// remembered markings through 1.7 cm of motion on a 1 m turn and matches the fits against
// them), wide runs cleared; to be read as a ratio against BM_PipelineRibbon in one run
void BM_PipelineRibbonIdentity(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)), PreprocessOrder::Fused);
  s.config.identity.enabled = true;
  s.config.structures.max_run_m = 0.25;
  LanePipeline p(s.config);
  const LaneMotion motion{.valid = true, .distance_m = 0.0167, .heading_rad = 0.0167};
  for (auto _ : st) {
    const LaneResult& r = p.process(s.frame, motion);
    benchmark::DoNotOptimize(r.estimate.distance_error_m);
  }
  st.counters["valid"] = p.result().estimate.valid;
  st.counters["predicted"] = p.result().estimate.predicted;
}
// BM_PipelineRibbon with each fit identified by the BFMC road's marking pattern (the paint one
// and two lane widths beside it, FitConfig::road_markings); to be read as a ratio against
// BM_PipelineRibbon in one run (issue 17: within 1.2x)
void BM_PipelineRibbonPattern(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)), PreprocessOrder::Fused);
  s.config.fit.road_markings = "sds";
  LanePipeline p(s.config);
  for (auto _ : st) {
    const LaneResult& r = p.process(s.frame);
    benchmark::DoNotOptimize(r.estimate.distance_error_m);
  }
  st.counters["valid"] = p.result().estimate.valid;
  st.counters["both"] = p.result().estimate.quality == LaneQuality::BothLanes;
}
// BM_PipelineRibbonPattern with issue 15/17's additions of the simulator's configuration: the
// zebra mask (the road-mark detector on every frame), the ribbon's gap bridge, its start along the
// base points' slope and 0.15 m pear, the fit's wobble rule; to be read as a ratio against BM_PipelineRibbon in one run (within 1.2x)
void BM_PipelineRibbonSim(benchmark::State& st) {
  Setup s(static_cast<int>(st.range(0)), PreprocessOrder::Fused);
  s.config.fit.road_markings = "sds";
  s.config.structures.mask_zebra = true;
  s.config.ribbon.gap_bridge_m = 0.10;
  s.config.ribbon.start_along_slope = true;
  s.config.ribbon.ribbon_ahead_m = 0.15;
  s.config.fit.heading_skip_steps = 2;
  LanePipeline p(s.config);
  for (auto _ : st) {
    const LaneResult& r = p.process(s.frame);
    benchmark::DoNotOptimize(r.estimate.distance_error_m);
  }
  st.counters["valid"] = p.result().estimate.valid;
}
void BM_PipelineRibbonPaperOrder(benchmark::State& st) { pipeline(st, TrackerKind::Ribbon, PreprocessOrder::Paper); }
void BM_PipelineSlidingWindow(benchmark::State& st) { pipeline(st, TrackerKind::SlidingWindow, PreprocessOrder::Fused); }
void BM_PipelineDbscan(benchmark::State& st) { pipeline(st, TrackerKind::Dbscan, PreprocessOrder::Fused); }

#define SIZES ->Arg(640)->Arg(320)->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_Undistort) SIZES;
BENCHMARK(BM_BinarizeFullFrame) SIZES;
BENCHMARK(BM_WarpUndistortedToBirdsEye) SIZES;
BENCHMARK(BM_WarpRawFused) SIZES;
BENCHMARK(BM_BinarizeBirdsEye) SIZES;
BENCHMARK(BM_BinarizeBirdsEyeGlareCue) SIZES;
BENCHMARK(BM_BasePoints) SIZES;
BENCHMARK(BM_RibbonTracker) SIZES;
BENCHMARK(BM_SlidingWindowTracker) SIZES;
BENCHMARK(BM_DbscanTracker) SIZES;
BENCHMARK(BM_Fit) SIZES;
BENCHMARK(BM_PipelineRibbon) SIZES;
BENCHMARK(BM_PipelineRibbonIdentity) SIZES;
BENCHMARK(BM_PipelineRibbonPattern) SIZES;
BENCHMARK(BM_PipelineRibbonSim) SIZES;
BENCHMARK(BM_PipelineRibbonPaperOrder) SIZES;
BENCHMARK(BM_PipelineSlidingWindow) SIZES;
BENCHMARK(BM_PipelineDbscan) SIZES;

}  // namespace
}  // namespace auriga::stack
