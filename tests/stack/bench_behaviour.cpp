// The behaviour layer's cost per control tick (issue 15: <= 50 us): Behaviour::step with a
// realistic load (a dozen sign tracks, a front ToF reading, sign observations every 10th tick
// as at a 10 Hz detector under a 100 Hz control loop); and the bird's-eye road marks it reads
// once per camera frame (RoadMarksDetector::detect + mask_zebra).
#include <benchmark/benchmark.h>

#include <vector>

#include "auriga/stack/behaviour.hpp"
#include "auriga/stack/road_marks.hpp"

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

}  // namespace
