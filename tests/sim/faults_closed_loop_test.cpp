// Closed loop under sensor faults (issue 16), on the shipped fault scenarios (shortened): the
// figures of docs/reliability.md. The same runs without faults: 0.32 cm RMS over 20 s of
// paper_fig8, heading estimate error 0.039 rad RMS.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "auriga/sim/scenario.hpp"
#include "sim_fixture.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

Scenario shipped(const std::string& name, const std::vector<std::string>& overrides) {
  return load_scenario(::auriga::test::source_dir() / "scenarios" / (name + ".yaml"), overrides);
}

int events_with(const std::vector<TickRecord>& records, const std::string& what) {
  int n = 0;
  for (const auto& r : records)
    for (std::size_t at = r.events.find(what); at != std::string::npos; at = r.events.find(what, at + 1)) ++n;
  return n;
}

TEST(FaultsClosedLoop, TwentyPercentFrameDropsKeepTheCarInLane) {
  Runner run(shipped("faults_frame_drops", {"duration_s=20"}));
  run.run_to_end();
  const Metrics m = run.metrics();
  std::printf("20 %% frame drops: RMS %.3f cm, max %.3f cm\n", 100.0 * m.rms_lateral_m, 100.0 * m.max_lateral_m);
  EXPECT_EQ(m.lane_departures, 0);
  EXPECT_LT(m.rms_lateral_m, 0.005) << "measured 0.34 cm (0.32 cm without drops)";
  for (const auto& r : run.records()) {
    if (r.t_s > 1.0) {
      ASSERT_EQ(r.state, "drive") << r.t_s;
    }
  }
  // each lost frame is an event: 20 % of 600 frames plus the bursts
  const int drops = events_with(run.records(), "fault:camera_drop");
  EXPECT_GT(drops, 90);
  EXPECT_LT(drops, 150);
  EXPECT_GT(events_with(run.records(), "fault:camera_burst"), 3);
}

TEST(FaultsClosedLoop, HalfASecondBlackoutTriggersTheFailsafeAndTheCarRecovers) {
  Runner run(shipped("faults_blackout", {"duration_s=13"}));
  run.run_to_end();
  EXPECT_EQ(events_with(run.records(), "fault:camera_blackout_start"), 1);
  EXPECT_EQ(events_with(run.records(), "fault:camera_blackout_end"), 1);
  double failsafe_from = -1, failsafe_to = -1, min_speed = 1e9;
  for (const auto& r : run.records()) {
    if (r.state == "failsafe") {
      if (failsafe_from < 0) failsafe_from = r.t_s;
      failsafe_to = r.t_s;
    }
    if (r.t_s > 10.0) min_speed = std::min(min_speed, r.speed_mps);
  }
  // lost from the last frame before 10 s (captured ~9.97 s) for more than 0.5 s
  EXPECT_GT(failsafe_from, 10.4);
  EXPECT_LT(failsafe_from, 10.6);
  EXPECT_LT(failsafe_to - failsafe_from, 0.2) << "the frames come back 10.55 s";
  std::printf("0.5 s blackout: failsafe %.2f..%.2f s, slowest %.3f m/s\n", failsafe_from, failsafe_to, min_speed);
  EXPECT_GT(min_speed, 0.4) << "slowed, not stopped (measured 0.47 m/s)";
  EXPECT_EQ(run.records().back().state, "drive");
  EXPECT_EQ(run.metrics().lane_departures, 0);
}

TEST(FaultsClosedLoop, ALongBlackoutStopsTheCarWithinItsDocumentedDistance) {
  // docs/reliability.md: from the last frame, v (lost_timeout + latency + frame period)
  // + v^2 / (2 decel) + the speed loop's lag: 0.5 (0.5 + 0.05 + 0.033) + 0.125 = 0.42 m, and
  // 0.5 m with the speed loop
  Runner run(shipped("faults_blackout", {"duration_s=14", "sim.sensors.faults.camera.blackout_duration_s=4"}));
  run.run_to_end();
  double station_at_blackout = 0.0, station_stopped = -1.0, t_stopped = -1.0;
  for (const auto& r : run.records()) {
    if (r.t_s <= 10.0) station_at_blackout = r.station_m;
    if (r.state == "stopped" && t_stopped < 0) t_stopped = r.t_s;
    if (t_stopped > 0 && std::abs(r.speed_mps) < 0.01 && station_stopped < 0) station_stopped = r.station_m;
  }
  ASSERT_GT(t_stopped, 10.5);
  ASSERT_GT(station_stopped, 0.0) << "the car comes to rest";
  const double distance = station_stopped - station_at_blackout;
  std::printf("long blackout: stopped %.3f m after the blackout began (stopped state at %.2f s)\n", distance, t_stopped);
  EXPECT_GT(distance, 0.3);
  EXPECT_LT(distance, 0.5) << distance;
  EXPECT_EQ(run.records().back().state, "stopped") << "a stop is final, frames or not";
  EXPECT_EQ(run.metrics().lane_departures, 0);
}

TEST(FaultsClosedLoop, AnImuYawRateBiasIsAbsorbedByTheVisionCorrection) {
  // 0.05 rad/s from 5 s: the IMU's own heading is 0.75 rad off after 15 s
  Runner run(shipped("faults_imu_bias", {"duration_s=20"}));
  run.run_to_end();
  const Metrics m = run.metrics();
  EXPECT_EQ(events_with(run.records(), "fault:imu_bias_start"), 1);
  EXPECT_EQ(m.lane_departures, 0);
  EXPECT_LT(m.rms_heading_estimate_error_rad, 0.045) << "measured 0.041 rad (0.039 rad without the bias)";
  double worst = 0.0;
  for (const auto& r : run.records())
    if (r.t_s > 5.0 && r.lane_valid) worst = std::max(worst, std::abs(r.est_heading_rad - r.heading_error_rad));
  std::printf("IMU bias: heading estimate error RMS %.4f rad, worst %.3f rad; RMS lateral %.3f cm\n",
              m.rms_heading_estimate_error_rad, worst, 100.0 * m.rms_lateral_m);
  EXPECT_LT(worst, 0.2) << "measured 0.18 rad (0.16 rad without the bias), against 0.75 rad of drift";
  EXPECT_LT(m.rms_lateral_m, 0.012) << "measured 0.93 cm";
}

TEST(FaultsClosedLoop, TheSameFaultsTwiceGiveTheSameRecord) {
  const Scenario s = shipped("faults_frame_drops",
                             {"duration_s=3", "sim.sensors.faults.camera.freeze_probability=0.1",
                              "sim.sensors.faults.camera.exposure_jump_probability=0.05",
                              "sim.sensors.faults.camera.latency_spike_probability=0.1",
                              "sim.sensors.faults.imu.dropout_probability=0.05",
                              "sim.sensors.faults.encoder.slip_probability=0.01",
                              "sim.sensors.faults.range.spike_probability=0.05"});
  Runner a(s), b(s);
  a.run_to_end();
  b.run_to_end();
  EXPECT_TRUE(timeseries_csv(a.records()) == timeseries_csv(b.records()));
  for (const char* kind : {"fault:camera_freeze", "fault:camera_exposure:", "fault:camera_latency",
                           "fault:imu_dropout", "fault:tof_spike"})
    EXPECT_GT(events_with(a.records(), kind), 0) << kind;
}

}  // namespace
}  // namespace auriga::sim
