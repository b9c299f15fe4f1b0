// Projection cost: with a hint (the closed loop's ground truth every tick) and without.
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "auriga/tracks/generator.hpp"

namespace {

using auriga::tracks::Road;

// a car weaving +-8 cm around the driving lane's centre, 1 cm per query (0.5 m/s at 50 Hz)
std::vector<Eigen::Vector2d> weaving_path(const Road& road, double step_m) {
  std::vector<Eigen::Vector2d> pts;
  const double d0 = road.layout().lane_center_offset_m(road.layout().driving_lane);
  for (double s = 0.0; s < road.length_m(); s += step_m) {
    pts.push_back(road.point_at(s, d0 + 0.08 * std::sin(2.0 * s)));
  }
  return pts;
}

Road road_for(int which) {
  if (which == 0) return auriga::tracks::generate(auriga::tracks::GeneratorConfig{}, 1);
  return auriga::tracks::preset(which == 1 ? "paper_fig8" : "sharp_turns");
}

void BM_ProjectWithHint(benchmark::State& state) {
  const Road road = road_for(static_cast<int>(state.range(0)));
  const auto pts = weaving_path(road, 0.01);
  double hint = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto f = road.project(pts[i], hint);
    hint = f.station_m;
    benchmark::DoNotOptimize(f);
    if (++i == pts.size()) i = 0;
  }
  state.SetLabel(road.name());
}
BENCHMARK(BM_ProjectWithHint)->Arg(0)->Arg(1)->Arg(2);

void BM_ProjectWithoutHint(benchmark::State& state) {
  const Road road = road_for(static_cast<int>(state.range(0)));
  const auto pts = weaving_path(road, 0.0137);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(road.project(pts[i]));
    if (++i == pts.size()) i = 0;
  }
  state.SetLabel(road.name());
}
BENCHMARK(BM_ProjectWithoutHint)->Arg(0)->Arg(1)->Arg(2);

void BM_Generate(benchmark::State& state) {
  std::uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(auriga::tracks::generate(auriga::tracks::GeneratorConfig{}, seed++));
}
BENCHMARK(BM_Generate)->Unit(benchmark::kMillisecond);

void BM_MarkingPieces(benchmark::State& state) {
  const Road road = road_for(0);
  for (auto _ : state) benchmark::DoNotOptimize(road.marking_pieces());
}
BENCHMARK(BM_MarkingPieces)->Unit(benchmark::kMillisecond);

}  // namespace
