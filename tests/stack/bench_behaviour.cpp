// The behaviour layer's cost per control tick (issue 15: <= 50 us): Behaviour::step with a
// realistic load (a dozen sign tracks, a front ToF reading, sign observations every 10th tick
// as at a 10 Hz detector under a 100 Hz control loop).
#include <benchmark/benchmark.h>

#include <vector>

#include "auriga/stack/behaviour.hpp"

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

}  // namespace
