// Images per second of `aurigasim dataset signs` (sim::generate_sign_dataset): rendered frames
// (scene build, render, truth, PNG and label writing) and augmented composites, at 640 px, one
// job. Arguments: images per run, augment (0 none, 1 the paper's augmentation only).
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "auriga/sim/dataset_signs.hpp"

using namespace auriga;

namespace {

void BM_DatasetSigns(benchmark::State& state) {
  const int images = static_cast<int>(state.range(0));
  const bool augment = state.range(1) != 0;
  sim::DatasetRecipe r;
  r.augment.fraction = augment ? 1.0 : 0.0;
  const auto dir = std::filesystem::temp_directory_path() / ("auriga_bench_dataset_" + std::to_string(augment));
  for (auto _ : state) {
    sim::DatasetOptions o;
    o.out = dir;
    o.images = images;
    o.seed = 3;
    o.augment = augment;
    o.force = true;
    const auto s = sim::generate_sign_dataset(o, r);
    benchmark::DoNotOptimize(s.boxes);
  }
  state.SetItemsProcessed(state.iterations() * images);
  state.SetLabel(augment ? "augmented" : "rendered");
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_DatasetSigns)->Args({100, 0})->Args({100, 1})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
