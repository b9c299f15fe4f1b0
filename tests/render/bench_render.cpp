// Frames per second of the renderer: the default scene (oval preset + 10 signs) against an
// empty scene (nothing but the clear colour), at 640x480 and 320x240, in the same run; the
// bound on that ratio (a flat-colour road alone); the frame cost against the track's length.
//   bench_render [--benchmark_min_time=2]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "auriga/render/renderer.hpp"
#include "auriga/tracks/generator.hpp"

using namespace auriga;

namespace {

void run(benchmark::State& state, bool with_scene, bool truth) {
  render::RendererConfig c;
  c.camera.width_px = static_cast<int>(state.range(0));
  c.camera.height_px = static_cast<int>(state.range(0)) * 3 / 4;
  const tracks::Road road = tracks::preset("oval");
  std::unique_ptr<render::Renderer> r;
  if (with_scene)
    r = std::make_unique<render::Renderer>(c, road, render::roadside_signs(road, 10));
  else
    r = std::make_unique<render::Renderer>(c, render::Scene{});
  // warm up: shaders are compiled by llvmpipe at their first use
  for (int i = 0; i < 3; ++i) {
    r->render({}, 0);
    if (truth) r->truth({});
  }
  std::uint64_t frame = 0;
  for (auto _ : state) {
    // drive along the lane at 0.5 m/s, 30 frames per second
    const double s = road.centerline().normalize_station(0.5 * frame / 30.0);
    const tracks::Pose2 p = road.lane_pose_at(s);
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    if (truth) {
      auto t = r->truth(pose);
      benchmark::DoNotOptimize(t.marking_labels.data);
    } else {
      cv::Mat m = r->render(pose, frame);
      benchmark::DoNotOptimize(m.data);
    }
    ++frame;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Two renderers alternately in one loop along the oval's lane, so a loaded machine slows both
// alike; medians of the per-frame wall times give the counters <name>_fps, empty_fps and their
// ratio.
void alternate(benchmark::State& state, render::Renderer& scene, render::Renderer& empty, const std::string& name) {
  const tracks::Road road = tracks::preset("oval");
  for (int i = 0; i < 3; ++i) scene.render({}, 0), empty.render({}, 0);
  std::vector<double> tf, te;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(0.5 * frame / 30.0));
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    auto t0 = std::chrono::steady_clock::now();
    cv::Mat a = scene.render(pose, frame);
    auto t1 = std::chrono::steady_clock::now();
    cv::Mat b = empty.render(pose, frame);
    auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(a.data);
    benchmark::DoNotOptimize(b.data);
    tf.push_back(std::chrono::duration<double>(t1 - t0).count());
    te.push_back(std::chrono::duration<double>(t2 - t1).count());
    ++frame;
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double f = 1.0 / median(tf), e = 1.0 / median(te);
  state.counters[name + "_fps"] = f;
  state.counters["empty_fps"] = e;
  state.counters["ratio"] = f / e;
}

render::RendererConfig config_of_width(benchmark::State& state) {
  render::RendererConfig c;
  c.camera.width_px = static_cast<int>(state.range(0));
  c.camera.height_px = static_cast<int>(state.range(0)) * 3 / 4;
  return c;
}

// The default scene (the oval + 10 signs) against the empty scene. Arguments: width,
// multisampling samples (0 is the default).
void BM_DefaultVsEmpty(benchmark::State& state) {
  render::RendererConfig c = config_of_width(state);
  c.msaa_samples = static_cast<int>(state.range(1));
  const tracks::Road road = tracks::preset("oval");
  render::Renderer full(c, road, render::roadside_signs(road, 10));
  render::Renderer empty(c, render::Scene{});
  alternate(state, full, empty, "default");
}

// The default scene on a road of growing length (arg 0: the oval; else a generated loop of
// at least that many metres), 10 signs: culling keeps the frame's cost to what is in view.
void BM_TrackLength(benchmark::State& state) {
  tracks::Road road = tracks::preset("oval");
  if (state.range(0) > 0) {
    tracks::GeneratorConfig g;
    g.min_length_m = static_cast<double>(state.range(0));
    g.max_length_m = 1.3 * g.min_length_m;
    road = tracks::generate(g, 7);
  }
  render::Renderer r(render::RendererConfig{}, road, render::roadside_signs(road, 10));
  for (int i = 0; i < 3; ++i) r.render({}, 0);
  std::uint64_t frame = 0;
  double triangles = 0;
  for (auto _ : state) {
    const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(0.5 * frame / 30.0));
    cv::Mat m = r.render({.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad}, frame);
    benchmark::DoNotOptimize(m.data);
    triangles += r.last_draw_stats().triangles;
    ++frame;
  }
  state.counters["track_m"] = road.length_m();
  state.counters["triangles"] = triangles / static_cast<double>(std::max<std::uint64_t>(frame, 1));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The bound llvmpipe puts on the default/empty ratio: the oval's mat alone, in one flat colour
// (the cheapest shader: no glare, no paint, no signs; the room's walls kept), against the empty
// scene like BM_DefaultVsEmpty. No shading of the road can make the default scene cheaper.
void BM_FlatRoadVsEmpty(benchmark::State& state) {
  const render::RendererConfig c = config_of_width(state);
  render::Scene flat = render::build_scene(tracks::preset("oval"), {}, c.scene);
  std::vector<render::Batch> keep;
  for (render::Batch& b : flat.batches)
    if (b.kind == render::BatchKind::Road) {
      b.kind = render::BatchKind::Emissive;
      keep.push_back(std::move(b));
    }
  flat.batches = std::move(keep);
  render::Renderer road_only(c, std::move(flat));
  render::Renderer empty(c, render::Scene{});
  alternate(state, road_only, empty, "flat_road");
}

void BM_DefaultScene(benchmark::State& s) { run(s, true, false); }
void BM_EmptyScene(benchmark::State& s) { run(s, false, false); }
void BM_DefaultSceneTruth(benchmark::State& s) { run(s, true, true); }

}  // namespace

BENCHMARK(BM_DefaultVsEmpty)->Args({640, 0})->Args({320, 0})->Args({640, 4})->Args({320, 4})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlatRoadVsEmpty)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrackLength)->Arg(0)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultScene)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmptyScene)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultSceneTruth)->Arg(640)->Unit(benchmark::kMillisecond)->UseRealTime();
