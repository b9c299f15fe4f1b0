// The behaviour layer's cost per control tick (issue 15: <= 50 us): Behaviour::step with a
// realistic load (a dozen sign tracks, a front ToF reading, sign observations every 10th tick
// as at a 10 Hz detector under a 100 Hz control loop); and the bird's-eye road marks it reads
// once per camera frame (RoadMarksDetector::detect + mask_zebra); and the camera's obstacle cue
// on a 640x480 frame (LaneObstacleDetector::detect), against the whole lane pipeline on the same
// frame (the perception budget it joins: under 1.5 ms).
#include <benchmark/benchmark.h>

#include <vector>

#include "auriga/stack/behaviour.hpp"
#include "auriga/stack/lane.hpp"
#include "auriga/stack/lane_obstacle.hpp"
#include "auriga/stack/road_marks.hpp"

#include <opencv2/imgproc.hpp>

namespace {

using namespace auriga::stack;

void BM_BehaviourStep(benchmark::State& state) {
  BehaviourConfig c;
  c.enabled = true;
  Behaviour b(c);
  double odo = 0.0, t = 0.0;
  long tick = 0;
  for (auto _ : state) {
    t += 0.01;
    odo += 0.005;
    if (tick++ % 10 == 0) {
      std::vector<SignObservation> obs;
      // signs every 3 m of the path, all classes in turn, seen from 0.3..1.5 m
      for (int k = 0; k < 12; ++k) {
        const double at = 3.0 * (static_cast<int>(odo / 3.0) + 1) + 0.25 * k;
        const double z = at - odo;
        if (z < 0.3 || z > 1.5) continue;
        obs.push_back({.stamp_s = t, .class_id = (k + static_cast<int>(odo / 3.0)) % kSignClassCount,
                       .score = 0.9f, .box = {}, .has_distance = true, .distance_m = z, .lateral_m = -0.2});
      }
      b.on_signs(obs, odo);
    }
    BehaviourInput in{.t_s = t, .odometry_m = odo, .speed_mps = 0.5, .cruise_speed_mps = 0.5,
                      .front_range_valid = true, .front_range_m = 2.0};
    benchmark::DoNotOptimize(b.step(in).speed_mps);
    // keep the car moving: a stop would make the rest of the run a cheap standstill
    if (b.state() != BehaviourState::Cruise && b.state() != BehaviourState::Crosswalk) b.reset();
  }
}
BENCHMARK(BM_BehaviourStep);

// the bird's-eye road marks on one frame (the closed loop's 120 x 100 px view at 1 cm/px) with a
// stop line, a zebra and two lane markings in it: detect + mask, once per camera frame
void BM_RoadMarksPerFrame(benchmark::State& state) {
  BirdsEyeConfig bc;
  bc.x_min_m = 0.5;
  bc.x_max_m = 1.7;
  const BirdsEye g(bc, cv::Matx33d::eye());
  cv::Mat frame = cv::Mat::zeros(g.size(), CV_8UC1);
  const auto box = [&](double x0, double x1, double y0, double y1) {
    for (int r = 0; r < frame.rows; ++r)
      for (int c = 0; c < frame.cols; ++c) {
        const double x = g.x_of_row(r), y = g.y_of_col(c);
        if (x >= x0 && x < x1 && y >= y0 && y < y1) frame.at<uchar>(r, c) = 255;
      }
  };
  box(0.5, 1.7, 0.165, 0.185);
  box(0.5, 1.7, -0.185, -0.165);
  box(0.7, 0.72, -0.185, 0.185);
  for (int k = -2; k <= 2; ++k) box(1.1, 1.45, k * 0.07 - 0.015, k * 0.07 + 0.015);
  RoadMarksDetector d(RoadMarksConfig{});
  cv::Mat work;
  for (auto _ : state) {
    frame.copyTo(work);
    const RoadMarks m = d.detect(work, g);
    benchmark::DoNotOptimize(d.mask_zebra(work, g, m));
  }
}
BENCHMARK(BM_RoadMarksPerFrame);

// a 640x480 frame of the default camera: dark road, two white lane markings, a coloured
// upright blob (a doll's shirt and trousers) standing in the lane 1 m ahead
cv::Mat lane_frame(const Preprocessor& pre) {
  cv::Mat f(pre.image_size(), CV_8UC3, cv::Scalar(40, 40, 42));
  const auto quad = [&](double x0, double x1, double y0, double y1, const cv::Scalar& bgr) {
    std::vector<cv::Point> pts;
    for (const auto& [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) {
      cv::Point2d px;
      pre.ground_to_raw(x, y, px);
      pts.emplace_back(static_cast<int>(px.x), static_cast<int>(px.y));
    }
    cv::fillConvexPoly(f, pts, bgr);
  };
  quad(0.3, 3.0, 0.165, 0.185, cv::Scalar(235, 235, 235));
  quad(0.3, 3.0, -0.185, -0.165, cv::Scalar(235, 235, 235));
  cv::rectangle(f, cv::Rect(300, 200, 40, 100), cv::Scalar(20, 140, 220), cv::FILLED);
  cv::rectangle(f, cv::Rect(305, 300, 30, 40), cv::Scalar(150, 60, 50), cv::FILLED);
  return f;
}

void BM_CameraObstaclePerFrame(benchmark::State& state) {
  LanePipeline lanes(LanePipelineConfig{});
  const cv::Mat frame = lane_frame(lanes.preprocessor());
  const LaneEstimate est = lanes.process(frame).estimate;
  LaneObstacleDetector d(LaneObstacleConfig{}, lanes.preprocessor());
  for (auto _ : state) benchmark::DoNotOptimize(d.detect(frame, est).x_m);
  state.counters["found"] = d.detect(frame, est).found ? 1 : 0;
}
BENCHMARK(BM_CameraObstaclePerFrame);

// the lane pipeline on the same frame: the perception stage the cue is added to
void BM_LanePipelineSameFrame(benchmark::State& state) {
  LanePipeline lanes(LanePipelineConfig{});
  const cv::Mat frame = lane_frame(lanes.preprocessor());
  for (auto _ : state) benchmark::DoNotOptimize(lanes.process(frame).estimate.distance_error_m);
}
BENCHMARK(BM_LanePipelineSameFrame);

}  // namespace
