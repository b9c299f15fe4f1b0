// Parking's cost (ARCHITECTURE.md budget: behaviour and parking <= 50 us per control tick):
// the search tick (the depth profile of a whole zone cleaned and searched for a gap), the
// whole entry plan, and the plan spread over the Plan phase's ticks.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "auriga/stack/parking.hpp"

namespace auriga::stack {
namespace {

RoadsideMapper zone_map(const ParkingConfig& c, double length_m) {
  // 5 mm per reading (50 Hz at 0.25 m/s): cars 0.40 m long every 0.785 m, a dropout every 37
  RoadsideMapper m(c);
  int k = 0;
  for (double s = 0.0; s < length_m; s += 0.005, ++k) {
    const double in_bay = std::fmod(s, 0.785);
    const bool car = in_bay > 0.2 && in_bay < 0.6;
    m.add(s, car ? 0.18 : 8.191, car && k % 37 != 0);
  }
  return m;
}

void BM_ParkingSearchTick(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  const RoadsideMapper m = zone_map(c, static_cast<double>(state.range(0)) / 1000.0);
  for (auto _ : state) {
    const GapResult g = find_gap(m.profile(), c, {.from_m = 0.0, .min_length_m = 0.56, .open_end_extra_m = 0.3});
    benchmark::DoNotOptimize(g);
  }
  state.SetLabel(std::to_string(m.size()) + " readings");
}
BENCHMARK(BM_ParkingSearchTick)->Arg(1000)->Arg(3500)->Unit(benchmark::kMicrosecond);

void BM_ParkingPlan(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  const double gap = static_cast<double>(state.range(0)) / 1000.0;
  SlotMap s{.rear_x_m = 0.0, .front_x_m = gap, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.5 * gap - 0.13};
  for (auto _ : state) benchmark::DoNotOptimize(plan_parking(c, s, 0.0));
}
BENCHMARK(BM_ParkingPlan)->Arg(560)->Arg(780)->Unit(benchmark::kMillisecond);

// what one control tick of the Plan phase costs: the k-th batch of plan_budget candidates (the
// default 64) of the 637, the car standing; the whole search takes ceil(637 / 64) = 10 ticks
void BM_ParkingPlanTick(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  const double gap = static_cast<double>(state.range(0)) / 1000.0;
  const int tick = static_cast<int>(state.range(1));
  SlotMap s{.rear_x_m = 0.0, .front_x_m = gap, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.5 * gap - 0.13};
  ParkPlanner p;
  for (auto _ : state) {
    state.PauseTiming();
    p.begin(c, s, 0.0, -1e9);
    for (int t = 0; t < tick; ++t) p.step(c.plan_budget);
    state.ResumeTiming();
    benchmark::DoNotOptimize(p.step(c.plan_budget));
  }
}
BENCHMARK(BM_ParkingPlanTick)->ArgsProduct({{560, 780}, {0, 3, 6, 9}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace auriga::stack
