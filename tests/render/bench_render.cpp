// Frames per second of the renderer: the default scene (oval preset + 10 signs) against an
// empty scene (nothing but the clear colour), at 640x480 and 320x240, in the same run; the
// bound on that ratio (a flat-colour road alone); the frame cost against the track's length.
//   bench_render [--benchmark_min_time=2]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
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

// The default scene with a walking pedestrian figure 1 m ahead in the lane, posed every frame
// (Renderer::pose_pedestrian: five dynamic parts), against the same scene without it, frames
// alternating; counters: with_fps, without_fps, ratio (with / without, < 1 is its cost).
void BM_PedestrianVsNone(benchmark::State& state) {
  render::RendererConfig c = config_of_width(state);
  const tracks::Road road = tracks::preset("oval");
  render::Scene scene = render::build_scene(road, render::roadside_signs(road, 10), c.scene);
  const render::PedestrianFigure fig = render::add_pedestrian(scene, {}, render::kPropIdBase + 100);
  render::Renderer with(c, std::move(scene));
  render::Renderer without(c, road, render::roadside_signs(road, 10));
  std::vector<double> tw, tn;
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const double s = road.centerline().normalize_station(0.5 * frame / 30.0);
    const tracks::Pose2 p = road.lane_pose_at(s);
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    const tracks::Pose2 ahead = road.lane_pose_at(road.centerline().normalize_station(s + 1.2));
    auto t0 = std::chrono::steady_clock::now();
    with.pose_pedestrian(fig, ahead.position_m.x(), ahead.position_m.y(), ahead.heading_rad + 1.57, 0.01 * frame);
    cv::Mat a = with.render(pose, frame);
    auto t1 = std::chrono::steady_clock::now();
    cv::Mat b = without.render(pose, frame);
    auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(a.data);
    benchmark::DoNotOptimize(b.data);
    tw.push_back(std::chrono::duration<double>(t1 - t0).count());
    tn.push_back(std::chrono::duration<double>(t2 - t1).count());
    ++frame;
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double w = 1.0 / median(tw), n = 1.0 / median(tn);
  state.counters["with_fps"] = w;
  state.counters["without_fps"] = n;
  state.counters["ratio"] = w / n;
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

// CPU time of the calling thread: with LP_NUM_THREADS=0 llvmpipe rasterizes on it, so this
// is the frame's work without the time other processes held the core (the machine is shared)
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The default frame taken apart, in one loop with the floor (the flat road) and the empty
// frame: per frame, renderers of the default scene with one component left out each run after
// each other on the same pose, so a loaded machine slows them alike; a component's cost is the
// median of the per-frame differences (default minus the frame without it). The CPU stages
// (shading grid, submit, read-back, noise; vignetting and the distortion remap, which the
// default frame does not use, from frames that switch them on) come from the renderer's
// stage timers. Fixed iterations: the table is printed once.
//   LP_NUM_THREADS=0 bench_render --benchmark_filter=BM_FrameBreakdown
void BM_FrameBreakdown(benchmark::State& state) {
  const render::RendererConfig c = config_of_width(state);
  const tracks::Road road = tracks::preset("oval");
  const auto signs = render::roadside_signs(road, 10);
  const render::Scene full = render::build_scene(road, signs, c.scene);
  struct Variant {
    std::string name;
    std::unique_ptr<render::Renderer> r;
    std::vector<double> t;
  };
  std::vector<Variant> v;
  auto add = [&](std::string name, const render::RendererConfig& cfg, render::Scene scene) {
    v.push_back({std::move(name), std::make_unique<render::Renderer>(cfg, std::move(scene)), {}});
    v.back().r->set_stage_timing(true);
  };
  auto without = [&](auto drop) {
    render::Scene s = full;
    std::vector<render::Batch> keep;
    for (std::size_t i = 0; i < s.batches.size(); ++i)
      if (!drop(s.batches[i], i)) keep.push_back(std::move(s.batches[i]));
    s.batches = std::move(keep);
    return s;
  };
  add("default", c, full);
  {
    v.push_back({"default, untimed", std::make_unique<render::Renderer>(c, full), {}});
  }
  add("empty", c, render::Scene{});
  {
    render::Scene flat = without([](const render::Batch& b, std::size_t) { return b.kind != render::BatchKind::Road; });
    for (auto& b : flat.batches) b.kind = render::BatchKind::Emissive;
    add("flat road (floor)", c, std::move(flat));
  }
  add("- mat", c, without([](const render::Batch& b, std::size_t) { return b.kind == render::BatchKind::Road; }));
  for (std::size_t i = 0; i < full.batches.size(); ++i)
    if (full.batches[i].kind == render::BatchKind::Marking)
      add("- paint " + std::to_string(full.paint[static_cast<std::size_t>(full.batches[i].paint)].marking) +
              (full.paint[static_cast<std::size_t>(full.batches[i].paint)].dash_on_m <
                       full.paint[static_cast<std::size_t>(full.batches[i].paint)].dash_period_m
                   ? " (dashed)" : " (solid)"),
          c, without([i](const render::Batch&, std::size_t j) { return j == i; }));
  add("- signs and poles", c, without([](const render::Batch& b, std::size_t) {
        return b.kind == render::BatchKind::SignFace || b.kind == render::BatchKind::Solid;
      }));
  add("- sign faces and backs", c, without([](const render::Batch& b, std::size_t) {
        return b.kind == render::BatchKind::SignFace;
      }));
  {
    render::Scene s = full;
    s.has_floor = false;  // no walls (the clear colour is then the sky's: same cost)
    add("- walls", c, std::move(s));
  }
  {
    render::RendererConfig g = c;
    g.lighting.specular_scale = 0.0;
    add("- glare (specular 0)", g, full);
  }
  {
    render::RendererConfig g = c;
    g.lighting.noise_sigma = 0.0;
    add("- noise", g, full);
  }
  {
    render::RendererConfig g = c;
    g.lighting.vignetting = 0.35;
    add("+ vignetting 0.35", g, full);
  }
  {
    render::RendererConfig g = c;
    g.camera.distortion = {-0.30, 0.09, 0.0, 0.0, -0.01};
    add("+ distortion", g, full);
  }
  for (auto& x : v)
    for (int i = 0; i < 3; ++i) x.r->render({}, 0);
  std::vector<render::FrameTimings> stages[3];  // default, + vignetting, + distortion
  std::uint64_t frame = 0;
  for (auto _ : state) {
    const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(0.5 * frame / 30.0));
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    for (auto& x : v) {
      const double t0 = thread_cpu_s();
      cv::Mat m = x.r->render(pose, frame);
      benchmark::DoNotOptimize(m.data);
      x.t.push_back(thread_cpu_s() - t0);
    }
    stages[0].push_back(v[0].r->last_frame_timings());
    stages[1].push_back(v[v.size() - 2].r->last_frame_timings());
    stages[2].push_back(v.back().r->last_frame_timings());
    ++frame;
  }
  auto median = [](std::vector<double> x) {
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    return x[x.size() / 2];
  };
  auto stage = [&](int k, double render::FrameTimings::*f) {
    std::vector<double> x;
    for (const auto& s : stages[k]) x.push_back(s.*f);
    return 1e3 * median(x);
  };
  const double def = 1e3 * median(v[0].t), floor = 1e3 * median(v[3].t);
  std::printf("\n%dx%d, %zu frames, medians of the thread's CPU time (ms); 'cost' = default minus the frame "
              "without it, per frame\n",
              c.camera.width_px, c.camera.height_px, v[0].t.size());
  std::printf("| %-26s | %8s | %8s | %8s |\n", "frame", "ms", "/ floor", "cost");
  std::printf("|---|---|---|---|\n");
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::vector<double> d;
    for (std::size_t i = 0; i < v[k].t.size(); ++i) d.push_back(v[0].t[i] - v[k].t[i]);
    const double ms = 1e3 * median(v[k].t);
    std::printf("| %-26s | %8.3f | %8.2f | %8.3f |\n", v[k].name.c_str(), ms, ms / floor, k == 0 ? 0.0 : 1e3 * median(d));
  }
  std::printf("stages of the default frame (wall-clock timers): grid %.3f, submit %.3f, raster %.3f, read-back %.3f, "
              "mat fill %.3f, convert %.3f, noise + BGR %.3f ms; vignetting %.3f, distortion remap %.3f ms (frames that use them)\n",
              stage(0, &render::FrameTimings::grid_s), stage(0, &render::FrameTimings::submit_s),
              stage(0, &render::FrameTimings::raster_s), stage(0, &render::FrameTimings::readback_s),
              stage(0, &render::FrameTimings::mat_fill_s),
              stage(0, &render::FrameTimings::convert_s), stage(0, &render::FrameTimings::noise_s),
              stage(1, &render::FrameTimings::vignette_s), stage(2, &render::FrameTimings::distort_s));
  std::printf("default / floor = %.3f (target <= 1.25)\n", def / floor);
  state.counters["default_ms"] = def;
  state.counters["floor_ms"] = floor;
  state.counters["ratio_to_floor"] = def / floor;
}

// The real-looking road features (SceneConfig::asphalt, shadows, bonnet; the appearances of
// `aurigasim eval lanes --appearances`) against the plain default scene, frames alternating on
// the oval's lane like BM_DefaultVsEmpty. Arguments: width, feature (0 asphalt on the grey
// road, 1 worn paint, 2 shadows, 3 bonnet, 4 all). Counters: feature_fps, plain_fps (as
// empty_fps) and ratio (feature / plain: 1 costs nothing).
void BM_RealRoadVsPlain(benchmark::State& state) {
  const render::RendererConfig plain = config_of_width(state);
  render::RendererConfig c = plain;
  const int f = static_cast<int>(state.range(1));
  if (f == 0 || f == 4) {
    c.scene.road_rgb = {0.045, 0.045, 0.048};
    c.scene.road_specular = 0.5;
    c.scene.asphalt.strength = 0.8;
  }
  if (f == 1 || f == 4) c.scene.asphalt.wear = 0.6;
  if (f == 2 || f == 4) c.scene.shadows.enabled = true;
  if (f == 3 || f == 4) c.scene.bonnet.enabled = true;
  const char* names[] = {"asphalt", "worn", "shadows", "bonnet", "all"};
  state.SetLabel(names[f]);
  const tracks::Road road = tracks::preset("oval");
  render::Renderer feature(c, road, render::roadside_signs(road, 10));
  render::Renderer base(plain, road, render::roadside_signs(road, 10));
  alternate(state, feature, base, "feature");
  state.counters["plain_fps"] = state.counters["empty_fps"];
  state.counters.erase("empty_fps");
}

void BM_DefaultScene(benchmark::State& s) { run(s, true, false); }
void BM_EmptyScene(benchmark::State& s) { run(s, false, false); }
void BM_DefaultSceneTruth(benchmark::State& s) { run(s, true, true); }

}  // namespace

BENCHMARK(BM_DefaultVsEmpty)->Args({640, 0})->Args({320, 0})->Args({640, 4})->Args({320, 4})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RealRoadVsPlain)->ArgsProduct({{640}, {0, 1, 2, 3, 4}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlatRoadVsEmpty)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PedestrianVsNone)->Arg(640)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_TrackLength)->Arg(0)->Arg(30)->Arg(60)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FrameBreakdown)->Arg(640)->Arg(320)->Iterations(120)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultScene)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmptyScene)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultSceneTruth)->Arg(640)->Unit(benchmark::kMillisecond)->UseRealTime();
