// Parking's cost (ARCHITECTURE.md budget: behaviour and parking <= 50 us per control tick):
// the search tick (the depth profile of a whole zone cleaned and searched for a gap), the
// whole entry plan, and the plan spread over the Plan phase's ticks.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <vector>
#include <string>

#include "auriga/stack/parking.hpp"
#include "../../stack/src/parking/parking_internal.hpp"
#include "parking_reference.hpp"
#include "parking_world.hpp"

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

// the same search with sessions 5-6's fixed 4 mm steps (tests/stack/parking_reference.hpp)
void BM_ParkingPlanReference(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  const double gap = static_cast<double>(state.range(0)) / 1000.0;
  SlotMap s{.rear_x_m = 0.0, .front_x_m = gap, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.5 * gap - 0.13};
  for (auto _ : state) benchmark::DoNotOptimize(reference::plan(c, s, 0.0));
}
BENCHMARK(BM_ParkingPlanReference)->Arg(560)->Arg(780)->Unit(benchmark::kMillisecond);

// one entry candidate (the 0.56 m slot, the chosen start, bias -0.06: 6 moves), whole: the old
// planner's indivisible unit of work, and the exact rollout's
void BM_ParkingCandidateReference(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  SlotMap s{.rear_x_m = 0.0, .front_x_m = 0.56, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.15};
  for (auto _ : state) benchmark::DoNotOptimize(reference::simulate_entry(c, s, {0.15 + 0.25 + 0.02 * 15, 0.0, 0.0}, -0.06));
}
BENCHMARK(BM_ParkingCandidateReference)->Unit(benchmark::kMicrosecond);

void BM_ParkingCandidateExact(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  SlotMap s{.rear_x_m = 0.0, .front_x_m = 0.56, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.15};
  const detail::SlotGeometry g = detail::geometry(s);
  long evals = 0;
  for (auto _ : state) {
    detail::EntryRollout e;
    e.begin({0.15 + 0.25 + 0.02 * 15, 0.0, 0.0}, -0.06);
    long budget = 1L << 40;
    e.advance(c, s, g, c.plan_margin_m - 0.005, budget);
    evals = (1L << 40) - budget;
    benchmark::DoNotOptimize(e.result());
  }
  state.counters["evaluations"] = static_cast<double>(evals);
}
BENCHMARK(BM_ParkingCandidateExact)->Unit(benchmark::kMicrosecond);

// every control tick of the Plan phase, timed one by one: the plan run tick by tick
// (plan_budget model evaluations each) `reps` times; each tick's time is the least over the
// repetitions (the same work each time: what is left is the machine's noise), and the counters
// report the slowest tick, the mean tick, the number of ticks (the car stands that many control
// ticks: at 100 Hz, ticks / 100 s) and the evaluations of the whole plan. Slots: the sweep's
// shortest gap (0.56 m), a middling one with the neighbours offset and yawed, a long one.
void BM_ParkingPlanWorstTick(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  const double gap = static_cast<double>(state.range(0)) / 1000.0;
  SlotMap s{.rear_x_m = 0.0, .front_x_m = gap, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.5 * gap - 0.13};
  if (state.range(1)) {
    s.rear_face_y_m = -0.27 + 0.02;
    s.front_face_y_m = -0.27 - 0.015;
    s.rear_slope = 0.05;
    s.front_slope = -0.06;
  }
  constexpr int reps = 15;
  std::vector<double> best;
  long evals = 0;
  ParkPlanner p;
  for (auto _ : state) {
    for (int r = 0; r < reps; ++r) {
      p.begin(c, s, 0.0, s.target_x_m + 0.2);
      for (std::size_t t = 0;; ++t) {
        const auto t0 = std::chrono::steady_clock::now();
        const bool done = p.step(c.plan_budget);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        if (t >= best.size()) best.push_back(us);
        best[t] = std::min(best[t], us);
        if (done) break;
      }
      evals = p.evaluations();
    }
    benchmark::DoNotOptimize(p.result());
  }
  double worst = 0.0, sum = 0.0;
  for (double b : best) {
    worst = std::max(worst, b);
    sum += b;
  }
  state.counters["worst_tick_us"] = worst;
  state.counters["mean_tick_us"] = sum / static_cast<double>(best.size());
  state.counters["ticks"] = static_cast<double>(best.size());
  state.counters["evaluations"] = static_cast<double>(evals);
  state.SetLabel(p.result().ok ? "planned" : "no plan");
}
BENCHMARK(BM_ParkingPlanWorstTick)->ArgsProduct({{560, 660, 780}, {0, 1}})->Iterations(1)->Unit(benchmark::kMillisecond);

// the exit's feasibility check (one per exit move, in the tick that starts it)
void BM_ParkingExitCheck(benchmark::State& state) {
  const ParkingConfig c{.enabled = true};
  const double gap = static_cast<double>(state.range(0)) / 1000.0;
  SlotMap s{.rear_x_m = 0.0, .front_x_m = gap, .face_y_m = -0.27, .target_y_m = -0.37, .target_x_m = 0.5 * gap - 0.13};
  const RoadPose parked{s.target_x_m, s.target_y_m, 0.0};
  for (auto _ : state) benchmark::DoNotOptimize(detail::exit_clearance(c, s, parked, 0.0));
}
BENCHMARK(BM_ParkingExitCheck)->Arg(560)->Arg(780)->Unit(benchmark::kMicrosecond);

// every control tick of a whole parking sequence, timed one by one: the kinematic world of
// tests/stack/parking_world.hpp (a 0.60 m gap, 1.5 car lengths), from the sign through the
// search, the plan, the manoeuvre in, the wait and the exit until lane keeping takes over (40 s
// at a 50 Hz control rate, 2000 ticks); ParkingSequence::step() timed alone (the sensor
// callbacks only store their sample). Each tick's time is the least over `reps` runs of the
// same deterministic sequence; counters: the slowest tick over the whole sequence and the
// slowest of each phase (us).
void BM_ParkingSequenceWorstTick(benchmark::State& state) {
  constexpr int reps = 5;
  std::vector<double> best;
  std::vector<ParkingPhase> phase_of;
  for (auto _ : state) {
    for (int r = 0; r < reps; ++r) {
      KinematicWorld w;
      w.cars = row({0.6, 1.6, 2.3});
      ParkingSequence seq(w.c);
      Command last;
      std::size_t tick = 0;
      for (int k = 0; w.t < 40.0; ++k) {
        if (k % 2 == 0) seq.on_imu({.stamp_s = w.t, .heading_rad = w.yaw});
        if (k % 5 == 0) seq.on_encoder({.stamp_s = w.t, .distance_m = w.dist, .speed_mps = w.v});
        if (k % 10 == 0) {
          seq.on_range(w.range(0, w.c.front_sensor_x_m, 0.0, 0.0));
          seq.on_range(w.range(1, w.c.rear_sensor_x_m, 0.0, M_PI));
          seq.on_range(w.range(3, w.c.side_sensor_x_m, -0.095, -M_PI / 2));
        }
        if (k == 50) seq.request_parking(0.5, w.t);
        if (k % 10 == 0) {
          Command cmd{std::clamp(-2.0 * w.y - 1.0 * w.yaw, -0.4, 0.4), 0.3};
          const ParkingPhase before = seq.phase();
          const auto t0 = std::chrono::steady_clock::now();
          const bool owns = seq.step(w.t, {.valid = true, .theta_rad = w.yaw, .offset_m = w.y});
          const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
          benchmark::DoNotOptimize(seq.take_events());
          if (tick >= best.size()) {
            best.push_back(us);
            phase_of.push_back(before);
          }
          best[tick] = std::min(best[tick], us);
          ++tick;
          if (owns) {
            cmd.speed_mps = seq.command().speed_mps;
            if (seq.steers()) cmd.steer_rad = seq.command().steer_rad;
          }
          last = cmd;
        }
        w.physics(last, 0.002);
      }
    }
  }
  std::map<std::string, double> worst;
  double all = 0.0;
  for (std::size_t i = 0; i < best.size(); ++i) {
    all = std::max(all, best[i]);
    double& w = worst[to_string(phase_of[i])];
    w = std::max(w, best[i]);
  }
  state.counters["worst_tick_us"] = all;
  state.counters["ticks"] = static_cast<double>(best.size());
  for (const auto& [phase, us] : worst) state.counters[phase + "_us"] = us;
}
BENCHMARK(BM_ParkingSequenceWorstTick)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace auriga::stack
