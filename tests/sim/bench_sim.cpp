// Cost of one simulated second at 500 Hz: physics, actuators, the IMU and encoder,
// four ToF sensors at 50 Hz against a few props, and (with a road) the ground truth.
#include <benchmark/benchmark.h>

#include <cmath>

#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/tracks/generator.hpp"

namespace {

using namespace auriga;

std::vector<tracks::Prop> props() {
  std::vector<tracks::Prop> p;
  for (int i = 0; i < 8; ++i) {
    tracks::Prop b;
    b.id = i;
    b.x_m = -2.0 + i * 0.9;
    b.y_m = (i % 2 ? 1.0 : -1.0) * 0.6;
    p.push_back(b);
  }
  return p;
}

void run_seconds(benchmark::State& state, bool with_road) {
  sim::VehicleSimConfig c;  // 500 Hz physics, the four AurigaBot ToF sensors
  std::optional<tracks::Road> road;
  tracks::Pose2 start;
  if (with_road) {
    road = tracks::preset("oval");
    start = road->lane_pose_at(0.0);
  }
  sim::VehicleSim sim(c, road, props(), start, 7);
  for (auto _ : state) {
    for (int i = 0; i < 500; ++i) {  // one simulated second
      const double t = sim.t();
      sim.set_command({0.25 * std::sin(0.8 * t), 0.5});
      sim.step();
    }
    benchmark::DoNotOptimize(sim.state_hash());
  }
  // one iteration is one simulated second: the CPU column is the CPU cost per simulated second
}

void BM_SimulatedSecond_FourToF(benchmark::State& state) { run_seconds(state, false); }
void BM_SimulatedSecond_FourToF_GroundTruth(benchmark::State& state) { run_seconds(state, true); }

BENCHMARK(BM_SimulatedSecond_FourToF)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulatedSecond_FourToF_GroundTruth)->Unit(benchmark::kMillisecond);

}  // namespace
