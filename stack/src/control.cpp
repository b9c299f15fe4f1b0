#include "auriga/stack/control.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "check.hpp"

namespace auriga::stack {

namespace {

void check_range(const char* field, double value, double lo, double hi) {
  detail::check_range(std::string("controller.") + field, value, lo, hi);
}

[[noreturn]] void fail(const char* field, double value, const char* rule) {
  detail::fail(std::string("controller.") + field, value, rule);
}

}  // namespace

void validate(const ControllerConfig& c) {
  check_range("k_distance", c.k_distance, 0.0, 100.0);
  check_range("k_integral", c.k_integral, 0.0, 100.0);
  check_range("k_angle", c.k_angle, 0.0, 100.0);
  check_range("steer_limit_rad", c.steer_limit_rad, 0.01, 1.5);
  check_range("integral_limit_rad", c.integral_limit_rad, 0.0, 1.5);
  check_range("reference_speed_mps", c.reference_speed_mps, 0.01, 20.0);
  check_range("max_speed_scale", c.max_speed_scale, 0.0, 100.0);
  check_range("rate_hz", c.rate_hz, 1.0, 10000.0);
  if (c.integral_limit_rad > c.steer_limit_rad)
    fail("integral_limit_rad", c.integral_limit_rad, "must not exceed steer_limit_rad");
}

LateralController::LateralController(const ControllerConfig& config) : config_(config) {
  validate(config_);
}

void LateralController::reset() {
  integral_m_s_ = 0.0;
  terms_ = ControllerTerms{};
}

double LateralController::step(double dt_s, double e_m, double theta_rad, double speed_mps) {
  const ControllerConfig& c = config_;
  if (!std::isfinite(dt_s) || !std::isfinite(e_m) || !std::isfinite(theta_rad)) {
    terms_.input_valid = false;
    terms_.integrating = false;
    return terms_.steer_rad;
  }
  if (!std::isfinite(speed_mps)) speed_mps = c.reference_speed_mps;

  // angle gain, optionally proportional to speed (derivative-like action on e)
  double k_angle = c.distance_only ? 0.0 : c.k_angle;
  if (c.speed_scaled_angle) {
    const double scale = std::clamp(speed_mps / c.reference_speed_mps, 0.0, c.max_speed_scale);
    k_angle *= scale;
  }
  // tan blows up at +-90 deg; the lane fit never reports that, but stay finite anyway
  const double theta = std::clamp(theta_rad, -1.4, 1.4);
  const double angle_term = -k_angle * std::tan(theta);
  const double distance_term = -c.k_distance * e_m;

  // the integral may hold at most integral_limit_rad of steering
  const double z_limit =
      c.k_integral > 0.0 ? c.integral_limit_rad / c.k_integral : 0.0;
  auto integral_term_of = [&](double z) { return -c.k_integral * z; };

  const double z_old = integral_m_s_;
  const double u_old = distance_term + angle_term + integral_term_of(z_old);
  bool integrating = false;
  double z = z_old;
  if (dt_s > 0.0 && c.k_integral > 0.0) {
    const double z_new = std::clamp(z_old + e_m * dt_s, -z_limit, z_limit);
    const double du = integral_term_of(z_new) - integral_term_of(z_old);
    // conditional integration: frozen while saturated if it would push deeper into saturation
    const bool saturated_high = u_old > c.steer_limit_rad;
    const bool saturated_low = u_old < -c.steer_limit_rad;
    const bool worsens = (saturated_high && du > 0.0) || (saturated_low && du < 0.0);
    if (!worsens) {
      z = z_new;
      integrating = true;
    }
  }
  if (c.k_integral <= 0.0) z = 0.0;
  integral_m_s_ = z;

  const double integral_term = integral_term_of(z);
  const double u = distance_term + integral_term + angle_term;
  const double steer = std::clamp(u, -c.steer_limit_rad, c.steer_limit_rad);

  terms_.distance_term_rad = distance_term;
  terms_.integral_term_rad = integral_term;
  terms_.angle_term_rad = angle_term;
  terms_.k_angle_eff = k_angle;
  terms_.integral_m_s = z;
  terms_.unsaturated_rad = u;
  terms_.steer_rad = steer;
  terms_.saturated = std::abs(u) > c.steer_limit_rad;
  terms_.integrating = integrating;
  terms_.input_valid = true;
  return steer;
}

}  // namespace auriga::stack
