// The robot's sensors, each with its rate, latency and noise: IMU/compass (CMPS14-like),
// wheel encoder, time-of-flight range sensors (VL53L1X-like) and the camera trigger.
// Each noisy sensor has its own std::mt19937_64 seeded from the scenario seed.
#pragma once

#include <cstdint>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "auriga/sim/faults.hpp"
#include "auriga/stack/types.hpp"

namespace auriga::sim {

class World;

/// IMU/compass: heading and yaw rate with Gaussian noise, constant bias and a random-walk drift.
struct ImuConfig {
  int rate_hz = 100;                         // must divide the physics rate
  double latency_s = 0.0;                    // sample age when delivered
  double heading_noise_rad = 0.003;          // standard deviation of white heading noise
  double heading_bias_rad = 0.0;             // constant heading offset
  double heading_drift_rad_per_sqrt_s = 0.0005;  // random-walk intensity of the heading drift
  double yaw_rate_noise_radps = 0.003;       // standard deviation of white yaw-rate noise
  double yaw_rate_bias_radps = 0.0;          // constant yaw-rate offset
};

template <class Ar>
void fields(Ar& ar, ImuConfig& c) {
  ar("rate_hz", c.rate_hz, "Hz", 1, 10000, "sample rate; must divide the physics rate");
  ar("latency_s", c.latency_s, "s", 0, 10, "delay from sample to delivery");
  ar("heading_noise_rad", c.heading_noise_rad, "rad", 0, 1, "white heading noise (std dev)");
  ar("heading_bias_rad", c.heading_bias_rad, "rad", -3.2, 3.2, "constant heading offset");
  ar("heading_drift_rad_per_sqrt_s", c.heading_drift_rad_per_sqrt_s, "rad/sqrt(s)", 0, 1,
     "random-walk drift of the heading");
  ar("yaw_rate_noise_radps", c.yaw_rate_noise_radps, "rad/s", 0, 10, "white yaw-rate noise (std dev)");
  ar("yaw_rate_bias_radps", c.yaw_rate_bias_radps, "rad/s", -10, 10, "constant yaw-rate offset");
}

void validate(const ImuConfig& c, std::string_view section = "imu");

/// Wheel encoder on the rear axle: distance and speed quantized by ticks per wheel revolution.
struct EncoderConfig {
  int rate_hz = 100;          // must divide the physics rate
  double latency_s = 0.0;     // delay from sample to delivery
  int ticks_per_rev = 2048;   // counts per wheel revolution
};

template <class Ar>
void fields(Ar& ar, EncoderConfig& c) {
  ar("rate_hz", c.rate_hz, "Hz", 1, 10000, "sample rate; must divide the physics rate");
  ar("latency_s", c.latency_s, "s", 0, 10, "delay from sample to delivery");
  ar("ticks_per_rev", c.ticks_per_rev, "", 1, 1000000, "counts per wheel revolution");
}

void validate(const EncoderConfig& c, std::string_view section = "encoder");

/// One time-of-flight sensor: a fan of rays across the field of view, cast against the props;
/// it reports the nearest hit (the VL53L1X reports the nearest target in its cone).
struct RangeSensorConfig {
  std::string name = "front";    // for people; samples carry the sensor's index
  double x_m = 0.33;             // mount position in the vehicle (base) frame
  double y_m = 0.0;
  double z_m = 0.05;             // above the ground
  double yaw_rad = 0.0;          // looking direction, from the vehicle's x axis, left positive
  double fov_rad = 0.4712389;    // full field of view (27 deg)
  int rays = 5;                  // rays spread evenly across the field of view (1 = axis only)
  double min_range_m = 0.04;     // closer targets read min_range_m
  double max_range_m = 4.0;      // farther than this: out of range
  double out_of_range_m = 8.191; // value reported (with valid = false) when nothing is in range
  double noise_m = 0.005;        // standard deviation of Gaussian range noise
  int rate_hz = 50;              // must divide the physics rate
  double latency_s = 0.02;       // delay from sample to delivery
};

template <class Ar>
void fields(Ar& ar, RangeSensorConfig& c) {
  ar("name", c.name, "sensor name");
  ar("x_m", c.x_m, "m", -5, 5, "mount x in the vehicle frame (from the rear axle)");
  ar("y_m", c.y_m, "m", -5, 5, "mount y in the vehicle frame (left positive)");
  ar("z_m", c.z_m, "m", 0, 5, "mount height above the ground");
  ar("yaw_rad", c.yaw_rad, "rad", -7, 7, "looking direction from the vehicle x axis");
  ar("fov_rad", c.fov_rad, "rad", 0, 3.1, "full field of view (27 deg = 0.471 rad)");
  ar("rays", c.rays, "", 1, 1000, "rays across the field of view");
  ar("min_range_m", c.min_range_m, "m", 0, 100, "closer targets read this");
  ar("max_range_m", c.max_range_m, "m", 0.001, 100, "farther is out of range");
  ar("out_of_range_m", c.out_of_range_m, "m", 0, 1000, "value reported when out of range");
  ar("noise_m", c.noise_m, "m", 0, 10, "Gaussian range noise (std dev)");
  ar("rate_hz", c.rate_hz, "Hz", 1, 10000, "sample rate; must divide the physics rate");
  ar("latency_s", c.latency_s, "s", 0, 10, "delay from sample to delivery");
}

void validate(const RangeSensorConfig& c, std::string_view section = "range");

/// The AurigaBot's four ToF sensors: front, rear, left and right.
std::vector<RangeSensorConfig> aurigabot_range_sensors();

/// Camera trigger: when a frame is captured and when it reaches the stack. The frame
/// itself is rendered by render/ from the pose recorded at capture.
struct CameraTriggerConfig {
  bool enabled = true;
  int rate_hz = 25;          // must divide the physics rate (30 Hz needs e.g. a 600 Hz physics rate)
  double latency_s = 0.05;   // capture to delivery (exposure, transfer, decode)
};

template <class Ar>
void fields(Ar& ar, CameraTriggerConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "capture camera frames");
  ar("rate_hz", c.rate_hz, "Hz", 1, 10000, "frame rate; must divide the physics rate");
  ar("latency_s", c.latency_s, "s", 0, 10, "capture to delivery");
}

void validate(const CameraTriggerConfig& c, std::string_view section = "camera");

/// Every sensor of the car.
struct SensorsConfig {
  ImuConfig imu;
  EncoderConfig encoder;
  std::vector<RangeSensorConfig> range = aurigabot_range_sensors();
  CameraTriggerConfig camera;
  FaultsConfig faults;
};

template <class Ar>
void fields(Ar& ar, SensorsConfig& c) {
  ar("imu", c.imu, "IMU / compass");
  ar("encoder", c.encoder, "wheel encoder");
  ar("range", c.range, "time-of-flight range sensors");
  ar("camera", c.camera, "camera trigger");
  ar("faults", c.faults, "seeded sensor faults, all off by default (docs/reliability.md)");
}

/// Checks every sensor, and that every rate divides the physics rate:
/// "sensors.imu.rate_hz = 7: must divide the physics rate 500 Hz".
void validate(const SensorsConfig& c, int physics_rate_hz, std::string_view section = "sensors");

/// The IMU's state (drift) and noise stream.
class Imu {
 public:
  Imu(const ImuConfig& config, std::uint64_t seed);
  /// One reading at `t_s` of the true yaw and yaw rate; advances the drift by one period.
  stack::ImuSample sample(double t_s, double true_yaw_rad, double true_yaw_rate_radps);
  double drift_rad() const { return drift_; }
  const ImuConfig& config() const { return c_; }

 private:
  ImuConfig c_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double drift_ = 0.0;
};

/// The encoder's count. Distance and speed are quantized by whole ticks.
class Encoder {
 public:
  Encoder(const EncoderConfig& config, double wheel_radius_m);
  /// One reading at `t_s` of the true rolled distance; speed is the tick difference
  /// over one sample period.
  stack::EncoderSample sample(double t_s, double true_distance_m);
  /// Whole ticks for a distance (floor, so the count changes at tick edges).
  std::int64_t ticks(double distance_m) const;
  double metres_per_tick() const { return m_per_tick_; }
  const EncoderConfig& config() const { return c_; }

 private:
  EncoderConfig c_;
  double m_per_tick_;
  std::int64_t last_ticks_ = 0;
};

/// One ToF sensor.
class RangeSensor {
 public:
  RangeSensor(const RangeSensorConfig& config, int index, std::uint64_t seed);
  /// Casts the rays from the mount pose given the vehicle's base pose.
  stack::RangeSample sample(double t_s, const Eigen::Isometry3d& base_pose, const World& world);
  /// The noise-free nearest hit over the rays, if within max_range_m.
  std::optional<double> true_range(const Eigen::Isometry3d& base_pose, const World& world) const;
  const RangeSensorConfig& config() const { return c_; }

 private:
  RangeSensorConfig c_;
  int index_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// A camera frame captured at `tick`: render it from `base_pose` (the vehicle's pose at capture).
struct CameraCapture {
  std::int64_t tick = 0;
  double stamp_s = 0.0;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();
  bool frozen = false;          // a camera fault: deliver the previous image again
  double exposure_gain = 1.0;   // a camera fault: the image times this gain
};

}  // namespace auriga::sim
