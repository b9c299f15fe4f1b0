// Sensor faults: seeded and deterministic, the configured rates and intervals, every
// occurrence an event, nothing drawn or altered while a fault is off.
#include "auriga/sim/faults.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "auriga/sim/scenario.hpp"
#include "auriga/sim/vehicle_sim.hpp"

namespace auriga::sim {
namespace {

int count(const std::vector<std::string>& events, const std::string& prefix) {
  int n = 0;
  for (const auto& e : events) n += e.rfind(prefix, 0) == 0;
  return n;
}

TEST(SensorFaults, OffByDefaultPassesEverySampleUnchangedWithNoEvent) {
  SensorFaults f(FaultsConfig{}, 4, 1);
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.01;
    const CameraFate c = f.camera(t);
    EXPECT_TRUE(c.delivered && !c.frozen && c.extra_latency_s == 0.0 && c.exposure_gain == 1.0);
    stack::ImuSample imu{t, 0.1 * i, 0.2};
    ASSERT_TRUE(f.imu(t, imu));
    EXPECT_EQ(imu.heading_rad, 0.1 * i);
    stack::EncoderSample enc{t, 0.005 * i, 0.5};
    ASSERT_TRUE(f.encoder(t, enc));
    EXPECT_EQ(enc.distance_m, 0.005 * i);
    stack::RangeSample r{t, i % 4, 1.5, true};
    ASSERT_TRUE(f.range(t, r, 0.04, 4.0));
    EXPECT_EQ(r.range_m, 1.5);
  }
  EXPECT_TRUE(f.take_events().empty());
}

TEST(SensorFaults, FrameDropsHaveTheirRateAreSeededAndEachIsAnEvent) {
  FaultsConfig c;
  c.camera.drop_probability = 0.2;
  auto fates = [&](std::uint64_t seed, int& events) {
    SensorFaults f(c, 0, seed);
    std::vector<bool> out;
    for (int i = 0; i < 20000; ++i) out.push_back(f.camera(i / 30.0).delivered);
    events = count(f.take_events(), "fault:camera_drop");
    return out;
  };
  int ea = 0, eb = 0, ec = 0;
  const auto a = fates(7, ea), b = fates(7, eb), other = fates(8, ec);
  EXPECT_EQ(a, b) << "same seed, same drops";
  EXPECT_NE(a, other);
  const long lost = std::count(a.begin(), a.end(), false);
  EXPECT_NEAR(lost / 20000.0, 0.2, 0.01);
  EXPECT_EQ(ea, lost);
}

TEST(SensorFaults, BurstsLoseTheirFramesInARow) {
  FaultsConfig c;
  c.camera.burst_probability = 0.01;
  c.camera.burst_frames = 4;
  SensorFaults f(c, 0, 3);
  std::vector<int> runs;
  int run = 0;
  for (int i = 0; i < 30000; ++i) {
    if (!f.camera(i / 30.0).delivered) {
      ++run;
    } else if (run) {
      runs.push_back(run);
      run = 0;
    }
  }
  const int bursts = count(f.take_events(), "fault:camera_burst:4");
  ASSERT_GT(bursts, 200);
  for (int r : runs) EXPECT_EQ(r % 4, 0) << "bursts of 4 (back to back ones join)";
  int lost = 0;
  for (int r : runs) lost += r;
  EXPECT_EQ(lost, 4 * bursts);
}

TEST(SensorFaults, BlackoutLosesEveryFrameOfItsIntervalAndMarksBothEnds) {
  FaultsConfig c;
  c.camera.blackout_start_s = 2.0;
  c.camera.blackout_duration_s = 0.5;
  SensorFaults f(c, 0, 1);
  for (int i = 0; i < 120; ++i) {
    const double t = i / 30.0;
    const bool dark = t >= 2.0 && t < 2.5;
    EXPECT_EQ(f.camera(t).delivered, !dark) << t;
    const auto ev = f.take_events();
    EXPECT_EQ(count(ev, "fault:camera_blackout_start"), i == 60 ? 1 : 0) << t;
    EXPECT_EQ(count(ev, "fault:camera_blackout_end"), i == 75 ? 1 : 0) << t;
  }
}

TEST(SensorFaults, FreezesLatencySpikesAndExposureJumps) {
  FaultsConfig c;
  c.camera.freeze_probability = 0.05;
  c.camera.freeze_frames = 3;
  c.camera.latency_spike_probability = 0.1;
  c.camera.latency_spike_s = 0.2;
  c.camera.exposure_jump_probability = 0.02;
  c.camera.exposure_gain_min = 0.5;
  c.camera.exposure_gain_max = 1.5;
  c.camera.exposure_frames = 10;
  SensorFaults f(c, 0, 5);
  int frozen = 0, late = 0, bright = 0;
  for (int i = 0; i < 10000; ++i) {
    const CameraFate fate = f.camera(i / 30.0);
    frozen += fate.frozen;
    late += fate.extra_latency_s == 0.2;
    EXPECT_GE(fate.exposure_gain, 0.5);
    EXPECT_LE(fate.exposure_gain, 1.5);
    bright += fate.exposure_gain != 1.0;
  }
  const auto ev = f.take_events();
  const int freezes = count(ev, "fault:camera_freeze");
  EXPECT_GT(freezes, 300);
  EXPECT_LE(frozen, 3 * freezes) << "three frames per freeze (the last one may be cut by the end)";
  EXPECT_GE(frozen, 3 * freezes - 2);
  EXPECT_NEAR(late / 10000.0, 0.1, 0.01);
  EXPECT_EQ(count(ev, "fault:camera_latency:0.200"), late);
  const int jumps = count(ev, "fault:camera_exposure:");
  EXPECT_GT(jumps, 100);
  EXPECT_LE(bright, 10 * jumps);
  EXPECT_GE(bright, 5 * jumps) << "a jump lasts its frames (later jumps may cut it short)";
}

TEST(SensorFaults, ImuBiasFromItsStartStuckIntervalAndDropouts) {
  FaultsConfig c;
  c.imu.bias_start_s = 1.0;
  c.imu.yaw_rate_bias_radps = 0.05;
  c.imu.stuck_start_s = 3.0;
  c.imu.stuck_duration_s = 0.5;
  SensorFaults f(c, 0, 1);
  for (int i = 0; i < 500; ++i) {
    const double t = i * 0.01;
    stack::ImuSample s{t, 0.2, 0.1};
    ASSERT_TRUE(f.imu(t, s));
    if (t < 1.0) {
      EXPECT_EQ(s.yaw_rate_radps, 0.1);
      EXPECT_EQ(s.heading_rad, 0.2);
    } else if (t < 3.0 || t >= 3.5) {
      EXPECT_NEAR(s.yaw_rate_radps, 0.15, 1e-12) << t;
      EXPECT_NEAR(s.heading_rad, 0.2 + 0.05 * (t - 1.0), 1e-12) << "the heading integrates the bias, " << t;
    } else {
      EXPECT_NEAR(s.heading_rad, 0.2 + 0.05 * (2.99 - 1.0), 1e-12) << "stuck at the last reading, " << t;
      EXPECT_EQ(s.stamp_s, t) << "a stuck sensor still stamps its samples";
    }
    const auto ev = f.take_events();
    EXPECT_EQ(count(ev, "fault:imu_bias_start"), i == 100);
    EXPECT_EQ(count(ev, "fault:imu_stuck_start"), i == 300);
    EXPECT_EQ(count(ev, "fault:imu_stuck_end"), i == 350);
  }
  c = {};
  c.imu.dropout_probability = 0.1;
  SensorFaults d(c, 0, 2);
  int lost = 0;
  for (int i = 0; i < 10000; ++i) {
    stack::ImuSample s{i * 0.01, 0.0, 0.0};
    lost += !d.imu(i * 0.01, s);
  }
  EXPECT_NEAR(lost / 10000.0, 0.1, 0.01);
  EXPECT_EQ(count(d.take_events(), "fault:imu_dropout"), lost);
}

TEST(SensorFaults, EncoderSlipOverReportsTheDistanceWhileItLasts) {
  FaultsConfig c;
  c.encoder.slip_probability = 0.02;
  c.encoder.slip_duration_s = 0.1;
  c.encoder.slip_factor = 2.0;
  SensorFaults f(c, 0, 4);
  double last = 0.0, slipped_steps = 0;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 0.01;
    stack::EncoderSample s{t, 0.005 * i, 0.5};
    ASSERT_TRUE(f.encoder(t, s));
    if (i > 0) {
      const double step = s.distance_m - last;
      EXPECT_TRUE(std::abs(step - 0.005) < 1e-9 || std::abs(step - 0.010) < 1e-9) << step;
      slipped_steps += std::abs(step - 0.010) < 1e-9;
      EXPECT_EQ(s.speed_mps, std::abs(step - 0.010) < 1e-9 ? 1.0 : 0.5);
    }
    last = s.distance_m;
  }
  const int slips = count(f.take_events(), "fault:encoder_slip");
  EXPECT_GT(slips, 10);
  EXPECT_NEAR(slipped_steps, 10.0 * slips, 2.0 * slips) << "0.1 s of 100 Hz samples per slip";
}

TEST(SensorFaults, RangeSpikesStuckReadingsAndDropoutsPerSensor) {
  FaultsConfig c;
  c.range.spike_probability = 0.05;
  c.range.dropout_probability = 0.05;
  c.range.stuck_start_s = 5.0;
  c.range.stuck_duration_s = 1.0;
  SensorFaults f(c, 2, 9);
  int spikes = 0, lost = 0, free_samples = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.02;
    for (int k = 0; k < 2; ++k) {
      stack::RangeSample s{t, k, 1.0 + 0.001 * i, true};
      if (!f.range(t, s, 0.04, 4.0)) {
        ++lost;
        continue;
      }
      EXPECT_GE(s.range_m, 0.04);
      EXPECT_LE(s.range_m, 4.0);
      if (t < 5.0 || t >= 6.0) {
        ++free_samples;
        spikes += std::abs(s.range_m - (1.0 + 0.001 * i)) > 1e-12;
      } else {
        EXPECT_TRUE(s.valid);
      }
    }
  }
  const auto ev = f.take_events();
  EXPECT_GE(count(ev, "fault:tof_spike"), spikes) << "every spike is an event (a spike may then drop out)";
  EXPECT_NEAR(static_cast<double>(spikes) / free_samples, 0.05, 0.015);
  EXPECT_EQ(count(ev, "fault:tof_dropout"), lost);
  EXPECT_EQ(count(ev, "fault:tof_stuck_start:s0"), 1);
  EXPECT_EQ(count(ev, "fault:tof_stuck_end:s1"), 1);
  EXPECT_NEAR(lost / 2000.0, 0.05, 0.015);
}

TEST(SensorFaults, BadValuesAreScenarioErrorsNamingTheKey) {
  auto error_of = [](const std::string& yaml) {
    try {
      load_scenario_text(yaml, "f.yaml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_of("sim: {sensors: {faults: {camera: {drop_probability: 1.5}}}}\n"),
            "f.yaml:1:53: sim.sensors.faults.camera.drop_probability: expected a number in [0.0, 1.0], got 1.5");
  const std::string e =
      error_of("sim: {sensors: {faults: {camera: {exposure_gain_min: 1.5, exposure_gain_max: 1.0}}}}\n");
  EXPECT_NE(e.find("sim.sensors.faults.camera.exposure_gain_max = 1: must be >= exposure_gain_min = 1.5"),
            std::string::npos)
      << e;
  EXPECT_NE(error_of("sim: {sensors: {faults: {tof: {}}}}\n").find("sim.sensors.faults.tof: unknown key"),
            std::string::npos);
}

TEST(VehicleSimFaults, ALatencySpikeDelaysItsFrameAndTheOnesBehindItInOrder) {
  VehicleSimConfig c;
  c.physics_rate_hz = 600;
  c.sensors.camera.rate_hz = 30;
  c.sensors.camera.latency_s = 0.05;
  c.sensors.faults.camera.latency_spike_probability = 0.2;
  c.sensors.faults.camera.latency_spike_s = 0.1;
  VehicleSim sim(c, std::nullopt, {}, tracks::Pose2{}, 11);
  std::vector<std::int64_t> captured_at;
  std::vector<std::pair<std::int64_t, std::int64_t>> delivered;  // capture tick, delivery tick
  int spikes = 0;
  for (int i = 0; i < 6000; ++i) {
    sim.step();
    for (const auto& cap : sim.delivered().camera) delivered.emplace_back(cap.tick, sim.tick());
    spikes += count(sim.new_faults(), "fault:camera_latency");
  }
  ASSERT_GT(spikes, 20);
  int late = 0;
  for (std::size_t i = 0; i < delivered.size(); ++i) {
    const auto [cap, at] = delivered[i];
    EXPECT_GE(at - cap, 30) << "never earlier than the camera's latency";
    EXPECT_LE(at - cap, 30 + 60) << "at most one spike late";
    if (i) {
      EXPECT_GT(cap, delivered[i - 1].first) << "in capture order";
    }
    late += at - cap > 30;
  }
  EXPECT_GE(late, spikes);
}

}  // namespace
}  // namespace auriga::sim
