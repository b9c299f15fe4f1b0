#include "auriga/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "auriga/sim/scheduler.hpp"
#include "auriga/sim/world.hpp"
#include "config_check.hpp"

namespace auriga::sim {

using detail::require_ge;
using detail::require_gt;
using detail::require_in;

void validate(const ImuConfig& c, std::string_view s) {
  require_gt(s, "rate_hz", c.rate_hz, 0);
  require_in(s, "latency_s", c.latency_s, 0.0, 10.0);
  require_in(s, "heading_noise_rad", c.heading_noise_rad, 0.0, 1.0);
  require_in(s, "heading_bias_rad", c.heading_bias_rad, -3.2, 3.2);
  require_in(s, "heading_drift_rad_per_sqrt_s", c.heading_drift_rad_per_sqrt_s, 0.0, 1.0);
  require_in(s, "yaw_rate_noise_radps", c.yaw_rate_noise_radps, 0.0, 10.0);
  require_in(s, "yaw_rate_bias_radps", c.yaw_rate_bias_radps, -10.0, 10.0);
}

void validate(const EncoderConfig& c, std::string_view s) {
  require_gt(s, "rate_hz", c.rate_hz, 0);
  require_in(s, "latency_s", c.latency_s, 0.0, 10.0);
  require_in(s, "ticks_per_rev", c.ticks_per_rev, 1, 1000000);
}

void validate(const RangeSensorConfig& c, std::string_view s) {
  require_in(s, "x_m", c.x_m, -5.0, 5.0);
  require_in(s, "y_m", c.y_m, -5.0, 5.0);
  require_in(s, "z_m", c.z_m, 0.0, 5.0);
  require_in(s, "yaw_rad", c.yaw_rad, -7.0, 7.0);
  require_in(s, "fov_rad", c.fov_rad, 0.0, 3.1);
  require_in(s, "rays", c.rays, 1, 1000);
  require_ge(s, "min_range_m", c.min_range_m, 0.0);
  if (!(c.max_range_m > c.min_range_m))
    detail::fail(s, "max_range_m", c.max_range_m, "must be > min_range_m = " + detail::num(c.min_range_m));
  require_ge(s, "out_of_range_m", c.out_of_range_m, 0.0);
  require_in(s, "noise_m", c.noise_m, 0.0, 10.0);
  require_gt(s, "rate_hz", c.rate_hz, 0);
  require_in(s, "latency_s", c.latency_s, 0.0, 10.0);
}

void validate(const CameraTriggerConfig& c, std::string_view s) {
  require_gt(s, "rate_hz", c.rate_hz, 0);
  require_in(s, "latency_s", c.latency_s, 0.0, 10.0);
}

void validate(const SensorsConfig& c, int physics_rate_hz, std::string_view s) {
  using detail::join;
  validate(c.imu, join(s, "imu"));
  check_rate_divides(join(join(s, "imu"), "rate_hz"), c.imu.rate_hz, physics_rate_hz);
  validate(c.encoder, join(s, "encoder"));
  check_rate_divides(join(join(s, "encoder"), "rate_hz"), c.encoder.rate_hz, physics_rate_hz);
  for (std::size_t i = 0; i < c.range.size(); ++i) {
    const std::string r = join(s, "range") + "[" + std::to_string(i) + "]";
    validate(c.range[i], r);
    check_rate_divides(join(r, "rate_hz"), c.range[i].rate_hz, physics_rate_hz);
  }
  validate(c.camera, join(s, "camera"));
  validate(c.faults, join(s, "faults"));
  if (c.camera.enabled)
    check_rate_divides(join(join(s, "camera"), "rate_hz"), c.camera.rate_hz, physics_rate_hz);
}

std::vector<RangeSensorConfig> aurigabot_range_sensors() {
  constexpr double half_pi = std::numbers::pi / 2;
  RangeSensorConfig front;
  RangeSensorConfig rear = front;
  rear.name = "rear";
  rear.x_m = -0.07;
  rear.yaw_rad = std::numbers::pi;
  RangeSensorConfig left = front;
  left.name = "left";
  left.x_m = 0.13;
  left.y_m = 0.095;
  left.yaw_rad = half_pi;
  RangeSensorConfig right = left;
  right.name = "right";
  right.y_m = -0.095;
  right.yaw_rad = -half_pi;
  return {front, rear, left, right};
}

namespace {
double wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}
}  // namespace

Imu::Imu(const ImuConfig& config, std::uint64_t seed) : c_(config), rng_(seed) {}

stack::ImuSample Imu::sample(double t_s, double true_yaw_rad, double true_yaw_rate_radps) {
  stack::ImuSample s;
  s.stamp_s = t_s;
  s.heading_rad = wrap(true_yaw_rad + c_.heading_bias_rad + drift_ + c_.heading_noise_rad * normal_(rng_));
  s.yaw_rate_radps = true_yaw_rate_radps + c_.yaw_rate_bias_radps + c_.yaw_rate_noise_radps * normal_(rng_);
  // random walk: the variance grows linearly with time
  const double period = 1.0 / static_cast<double>(c_.rate_hz);
  drift_ += c_.heading_drift_rad_per_sqrt_s * std::sqrt(period) * normal_(rng_);
  return s;
}

Encoder::Encoder(const EncoderConfig& config, double wheel_radius_m)
    : c_(config), m_per_tick_(2.0 * std::numbers::pi * wheel_radius_m / static_cast<double>(config.ticks_per_rev)) {}

std::int64_t Encoder::ticks(double distance_m) const {
  return static_cast<std::int64_t>(std::floor(distance_m / m_per_tick_));
}

stack::EncoderSample Encoder::sample(double t_s, double true_distance_m) {
  const std::int64_t n = ticks(true_distance_m);
  stack::EncoderSample s;
  s.stamp_s = t_s;
  s.distance_m = static_cast<double>(n) * m_per_tick_;
  s.speed_mps = static_cast<double>(n - last_ticks_) * m_per_tick_ * static_cast<double>(c_.rate_hz);
  last_ticks_ = n;
  return s;
}

RangeSensor::RangeSensor(const RangeSensorConfig& config, int index, std::uint64_t seed)
    : c_(config), index_(index), rng_(seed) {}

std::optional<double> RangeSensor::true_range(const Eigen::Isometry3d& base_pose, const World& world) const {
  const Eigen::Vector3d origin = base_pose * Eigen::Vector3d(c_.x_m, c_.y_m, c_.z_m);
  std::optional<double> best;
  for (int i = 0; i < c_.rays; ++i) {
    const double offset = c_.rays == 1 ? 0.0
                                       : -0.5 * c_.fov_rad + c_.fov_rad * static_cast<double>(i) /
                                                                 static_cast<double>(c_.rays - 1);
    const double a = c_.yaw_rad + offset;
    const Eigen::Vector3d dir = base_pose.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    const auto d = world.ray_cast_props(origin, origin + c_.max_range_m * dir);
    if (d && (!best || *d < *best)) best = d;
  }
  return best;
}

stack::RangeSample RangeSensor::sample(double t_s, const Eigen::Isometry3d& base_pose, const World& world) {
  stack::RangeSample s;
  s.stamp_s = t_s;
  s.sensor = index_;
  // the noise draw happens every sample, hit or not, so streams do not depend on the scene
  const double noise = c_.noise_m * normal_(rng_);
  const auto d = true_range(base_pose, world);
  if (!d || *d > c_.max_range_m) {
    s.range_m = c_.out_of_range_m;
    s.valid = false;
    return s;
  }
  s.range_m = std::max(c_.min_range_m, *d + noise);
  s.valid = true;
  return s;
}

}  // namespace auriga::sim
