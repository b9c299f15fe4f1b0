#include "auriga/sim/actuators.hpp"

#include <algorithm>
#include <cmath>

#include "config_check.hpp"
#include "hash.hpp"

namespace auriga::sim {

using detail::require_gt;
using detail::require_in;

void validate(const ServoConfig& c, std::string_view s) {
  require_in(s, "dead_time_s", c.dead_time_s, 0.0, 1.0);
  require_in(s, "time_constant_s", c.time_constant_s, 0.0, 2.0);
  require_gt(s, "max_rate_radps", c.max_rate_radps, 0.0);
  require_in(s, "max_angle_rad", c.max_angle_rad, 0.01, 1.2);
}

void validate(const SpeedLoopConfig& c, std::string_view s) {
  require_gt(s, "rate_hz", c.rate_hz, 0);
  require_in(s, "kp_n_per_mps", c.kp_n_per_mps, 0.0, 1000.0);
  require_in(s, "ki_n_per_m", c.ki_n_per_m, 0.0, 10000.0);
  require_in(s, "max_drive_force_n", c.max_drive_force_n, 0.0, 1000.0);
  require_in(s, "max_brake_force_n", c.max_brake_force_n, 0.0, 1000.0);
  require_in(s, "feedforward_n", c.feedforward_n, 0.0, 100.0);
  require_in(s, "stop_speed_mps", c.stop_speed_mps, 0.0, 1.0);
}

Servo::Servo(const ServoConfig& config, double dt) : c_(config), dt_(dt) {
  const auto n = static_cast<std::size_t>(std::llround(c_.dead_time_s / dt_));
  delay_.assign(n, 0.0);
}

double Servo::update(double command_rad) {
  // dead time: a fixed-length queue of past commands
  double u = std::clamp(command_rad, -c_.max_angle_rad, c_.max_angle_rad);
  if (!delay_.empty()) {
    delay_.push_back(u);
    u = delay_.front();
    delay_.pop_front();
  }
  // first-order lag (exact discretization), then the slew limit on the output
  if (c_.time_constant_s > 0.0) {
    lagged_ += (u - lagged_) * (1.0 - std::exp(-dt_ / c_.time_constant_s));
  } else {
    lagged_ = u;
  }
  const double max_step = c_.max_rate_radps * dt_;
  angle_ += std::clamp(lagged_ - angle_, -max_step, max_step);
  angle_ = std::clamp(angle_, -c_.max_angle_rad, c_.max_angle_rad);
  return angle_;
}

std::uint64_t Servo::hash(std::uint64_t h) const {
  for (double d : delay_) h = detail::hash_value(h, d);
  h = detail::hash_value(h, lagged_);
  return detail::hash_value(h, angle_);
}

SpeedLoop::SpeedLoop(const SpeedLoopConfig& config)
    : c_(config), dt_(1.0 / static_cast<double>(config.rate_hz)) {}

DriveOutput SpeedLoop::update(double command_mps, double measured_mps) {
  // hold at rest with the brake: no creeping, no integrator wind-up while parked
  if (std::abs(command_mps) < c_.stop_speed_mps && std::abs(measured_mps) < c_.stop_speed_mps) {
    integral_ = 0.0;
    out_ = DriveOutput{0.0, c_.max_brake_force_n};
    return out_;
  }
  const double e = command_mps - measured_mps;
  const double ff = command_mps > 0.0 ? c_.feedforward_n : (command_mps < 0.0 ? -c_.feedforward_n : 0.0);
  const double candidate_integral = integral_ + e * dt_;
  double u = ff + c_.kp_n_per_mps * e + c_.ki_n_per_m * candidate_integral;
  // a force against the motion is braking and has its own limit
  const bool opposes = (measured_mps > c_.stop_speed_mps && u < 0.0) ||
                       (measured_mps < -c_.stop_speed_mps && u > 0.0);
  const double limit = opposes ? c_.max_brake_force_n : c_.max_drive_force_n;
  const double clamped = std::clamp(u, -limit, limit);
  // anti-windup: integrate only while the output is not saturated in the error's direction
  if (clamped == u || (u > clamped && e < 0.0) || (u < clamped && e > 0.0)) integral_ = candidate_integral;
  out_ = DriveOutput{clamped, 0.0};
  return out_;
}

std::uint64_t SpeedLoop::hash(std::uint64_t h) const {
  h = detail::hash_value(h, integral_);
  h = detail::hash_value(h, out_.force_n);
  return detail::hash_value(h, out_.brake_n);
}

}  // namespace auriga::sim
