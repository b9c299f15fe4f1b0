// The sensors against known truths: ToF against a box, IMU noise and drift statistics,
// encoder quantization, latency of delivery.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "auriga/sim/sensors.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/sim/world.hpp"

namespace auriga::sim {
namespace {

tracks::Prop box_at(int id, double x, double y, double length = 0.2, double width = 0.4) {
  tracks::Prop p;
  p.id = id;
  p.x_m = x;
  p.y_m = y;
  p.length_m = length;
  p.width_m = width;
  p.height_m = 0.15;
  return p;
}

// parking and obstacle logic trust these readings: a box at a known distance must read
// within the sensor's noise of it
TEST(RangeSensor, ReadsABoxAtItsDistanceWithinNoise) {
  VehicleSimConfig c;
  const double face_x = 1.5;  // the box's near face, world x (the car sits at the origin facing +x)
  VehicleSim sim(c, std::nullopt, {box_at(7, face_x + 0.1, 0.0)}, {}, 3);
  const double expected = face_x - c.sensors.range[0].x_m;
  const double sigma = c.sensors.range[0].noise_m;
  double sum = 0.0, sq = 0.0;
  int n = 0;
  while (sim.t() < 4.0) {
    sim.step();
    for (const auto& s : sim.delivered().range) {
      if (s.sensor != 0) {
        EXPECT_FALSE(s.valid) << "only the front sensor sees the box";
        EXPECT_EQ(s.range_m, c.sensors.range[s.sensor].out_of_range_m);
        continue;
      }
      ASSERT_TRUE(s.valid);
      EXPECT_NEAR(s.range_m, expected, 5 * sigma);
      sum += s.range_m;
      sq += (s.range_m - expected) * (s.range_m - expected);
      ++n;
    }
  }
  ASSERT_GT(n, 150);  // 50 Hz for 4 s
  const double mean = sum / n, rms = std::sqrt(sq / n);
  std::cout << "[ figures ] ToF: box at " << expected << " m, mean " << mean << " m, rms error " << rms
            << " m (noise " << sigma << " m), " << n << " samples\n";
  EXPECT_NEAR(mean, expected, 4 * sigma / std::sqrt(n));
  EXPECT_NEAR(rms, sigma, 0.25 * sigma);
}

TEST(RangeSensor, NothingInRangeGivesTheOutOfRangeValue) {
  VehicleSimConfig c;
  // a box beyond the 4 m maximum range
  VehicleSim sim(c, std::nullopt, {box_at(1, 6.0, 0.0)}, {}, 3);
  int n = 0;
  while (sim.t() < 1.0) {
    sim.step();
    for (const auto& s : sim.delivered().range) {
      EXPECT_FALSE(s.valid);
      EXPECT_EQ(s.range_m, c.sensors.range[0].out_of_range_m);
      ++n;
    }
  }
  EXPECT_EQ(n, 4 * 50);
}

// the field of view is a cone, not a single ray: an off-axis box inside it is seen,
// one just outside it is not
TEST(RangeSensor, SeesAcrossTheFieldOfViewOnly) {
  WorldConfig wc;
  const double d = 1.0, half_fov = 0.5 * 0.4712389;
  RangeSensorConfig rc;
  rc.x_m = 0.0;
  rc.noise_m = 0.0;
  rc.rays = 7;
  const Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  // a 10 cm wide post centred at 0.9 of the half angle: the edge ray hits its near face
  tracks::Prop inside = box_at(1, d, d * std::tan(0.9 * half_fov), 0.02, 0.1);
  World w_in(wc, {inside});
  RangeSensor s(rc, 0, 1);
  const auto r = s.true_range(base, w_in);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, (d - 0.01) / std::cos(half_fov), 1e-3);
  // the same post well outside the field of view is not seen
  tracks::Prop outside = box_at(2, d, d * std::tan(1.4 * half_fov), 0.02, 0.1);
  World w_out(wc, {outside});
  EXPECT_FALSE(s.true_range(base, w_out).has_value());
  // closer than the minimum range reads the minimum
  World w_close(wc, {box_at(3, 0.03, 0.0, 0.02, 0.2)});
  const auto close = s.sample(0.0, base, w_close);
  EXPECT_TRUE(close.valid);
  EXPECT_EQ(close.range_m, rc.min_range_m);
}

// a sign is a face on a pole: the pole is what a ToF ray hits and what the car bumps into
TEST(RangeSensor, SeesTheSignPoleNotItsFace) {
  WorldConfig wc;
  tracks::Prop sign;
  sign.kind = tracks::PropKind::Sign;
  sign.id = 5;
  sign.x_m = 1.0;
  sign.y_m = 0.0;
  sign.length_m = 0.3;  // the face, much wider than the pole
  sign.height_m = 0.3;
  World w(wc, {sign});
  RangeSensorConfig rc;
  rc.x_m = 0.0;
  rc.noise_m = 0.0;
  RangeSensor s(rc, 0, 1);
  const auto r = s.true_range(Eigen::Isometry3d::Identity(), w);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 1.0 - 0.5 * wc.pole_width_m, 1e-3);
  // 10 cm to the side the face would be, but the pole is not there (a single axis ray)
  rc.rays = 1;
  RangeSensor one(rc, 0, 1);
  Eigen::Isometry3d shifted = Eigen::Isometry3d::Identity();
  shifted.translation().y() = 0.1;
  EXPECT_FALSE(one.true_range(shifted, w).has_value());
}

TEST(Imu, NoiseBiasAndDriftHaveTheirConfiguredSizes) {
  ImuConfig c;
  c.heading_noise_rad = 0.01;
  c.heading_bias_rad = 0.05;
  c.heading_drift_rad_per_sqrt_s = 0.0;
  c.yaw_rate_noise_radps = 0.02;
  c.yaw_rate_bias_radps = -0.1;
  Imu imu(c, 11);
  double sh = 0, shh = 0, sr = 0, srr = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto s = imu.sample(i * 0.01, 1.0, 0.5);
    sh += s.heading_rad - 1.0;
    shh += (s.heading_rad - 1.0) * (s.heading_rad - 1.0);
    sr += s.yaw_rate_radps - 0.5;
    srr += (s.yaw_rate_radps - 0.5) * (s.yaw_rate_radps - 0.5);
  }
  EXPECT_NEAR(sh / n, 0.05, 0.0005);
  EXPECT_NEAR(std::sqrt(shh / n - (sh / n) * (sh / n)), 0.01, 0.0005);
  EXPECT_NEAR(sr / n, -0.1, 0.001);
  EXPECT_NEAR(std::sqrt(srr / n - (sr / n) * (sr / n)), 0.02, 0.001);

  // random walk: after T seconds the drift's spread over many seeds is sigma * sqrt(T)
  ImuConfig d;
  d.heading_noise_rad = 0.0;
  d.yaw_rate_noise_radps = 0.0;
  d.heading_drift_rad_per_sqrt_s = 0.01;
  double s2 = 0.0;
  const int seeds = 400;
  for (int k = 0; k < seeds; ++k) {
    Imu one(d, derive_seed(5, k));
    for (int i = 0; i < 1000; ++i) one.sample(i * 0.01, 0.0, 0.0);  // 10 s at 100 Hz
    s2 += one.drift_rad() * one.drift_rad();
  }
  EXPECT_NEAR(std::sqrt(s2 / seeds), 0.01 * std::sqrt(10.0), 0.1 * 0.01 * std::sqrt(10.0));
}

TEST(Imu, HeadingIsWrapped) {
  ImuConfig c;
  c.heading_noise_rad = 0.0;
  c.heading_drift_rad_per_sqrt_s = 0.0;
  c.heading_bias_rad = 0.2;
  Imu imu(c, 1);
  EXPECT_NEAR(imu.sample(0, 3.1, 0).heading_rad, 3.3 - 2 * std::numbers::pi, 1e-12);
}

TEST(Encoder, QuantizesDistanceAndSpeedByTicks) {
  EncoderConfig c;
  c.ticks_per_rev = 100;
  c.rate_hz = 100;
  Encoder e(c, 0.0325);
  const double mpt = 2 * std::numbers::pi * 0.0325 / 100;
  EXPECT_NEAR(e.metres_per_tick(), mpt, 1e-15);
  auto s = e.sample(0.0, 2.5 * mpt);
  EXPECT_DOUBLE_EQ(s.distance_m, 2 * mpt);
  s = e.sample(0.01, 7.9 * mpt);
  EXPECT_DOUBLE_EQ(s.distance_m, 7 * mpt);
  EXPECT_DOUBLE_EQ(s.speed_mps, 5 * mpt * 100);
  s = e.sample(0.02, -0.5 * mpt);  // reversing below zero
  EXPECT_DOUBLE_EQ(s.distance_m, -mpt);
  EXPECT_LT(s.speed_mps, 0.0);
}

// a sample is taken at its tick and handed over exactly `latency` later, with its own stamp
TEST(VehicleSimSensors, DeliversAfterTheLatencyWithTheSampleStamp) {
  VehicleSimConfig c;
  c.sensors.imu.latency_s = 0.01;       // 5 ticks
  c.sensors.camera.latency_s = 0.05;    // 25 ticks
  VehicleSim sim(c, std::nullopt, {}, {}, 1);
  int imu = 0, cams = 0, captures = 0, ranges = 0;
  while (sim.t() < 1.0 - 1e-9) {
    sim.step();
    for (const auto& s : sim.delivered().imu) {
      EXPECT_NEAR(sim.t() - s.stamp_s, 0.01, 1e-12);
      ++imu;
    }
    for (const auto& f : sim.delivered().camera) {
      EXPECT_EQ(sim.tick() - f.tick, 25);
      ++cams;
    }
    for (const auto& s : sim.delivered().range) {
      EXPECT_NEAR(sim.t() - s.stamp_s, 0.02, 1e-12);
      ++ranges;
    }
    captures += static_cast<int>(sim.captured().size());
  }
  // steps observe ticks 1..500; tick 0 was observed at construction
  EXPECT_EQ(imu, 100);      // samples of ticks 0, 5, ..., 495 delivered at 5, ..., 500
  EXPECT_EQ(captures, 25);  // captures at ticks 20, 40, ..., 500
  EXPECT_EQ(cams, 24);      // captures of ticks 0..460 delivered at 25..485
  EXPECT_EQ(ranges, 4 * 50);  // samples of ticks 0..490 delivered at 10..500
}

}  // namespace
}  // namespace auriga::sim
