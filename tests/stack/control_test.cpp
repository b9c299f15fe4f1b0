// Tests of stack/src/control.cpp: the paper's lateral controller (section 2.2).
#include "auriga/stack/control.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace auriga::stack {
namespace {

constexpr double kDt = 0.01;  // the default 100 Hz control period

// Frenet kinematic bicycle (rear axle) on a road of constant curvature, integrated at 1 kHz.
struct FrenetCar {
  double wheelbase_m = 0.26;
  double e = 0.0;      // lateral offset, positive left
  double theta = 0.0;  // heading error, positive left
  void step(double dt, double v, double delta, double kappa) {
    const double s_dot = v * std::cos(theta) / (1.0 - kappa * e);
    e += dt * v * std::sin(theta);
    theta += dt * (v / wheelbase_m * std::tan(delta) - kappa * s_dot);
  }
};

TEST(LateralController, CarLeftOfMidlineSteersRight) {
  // REP-103: e > 0 is left of the midline and positive steering turns left, so the law must
  // steer right; a sign slip here drives the car off the road at once
  LateralController c;
  const double steer = c.step(kDt, 0.05, 0.0, 0.5);
  EXPECT_LT(steer, 0.0);
  EXPECT_NEAR(c.terms().distance_term_rad, -c.config().k_distance * 0.05, 1e-12);
  EXPECT_NEAR(c.terms().angle_term_rad, 0.0, 1e-15);
  // the integral has taken one step of e * dt
  EXPECT_NEAR(c.terms().integral_m_s, 0.05 * kDt, 1e-15);
  EXPECT_NEAR(steer, -(c.config().k_distance * 0.05 + c.config().k_integral * 0.05 * kDt), 1e-12);

  LateralController right;
  EXPECT_GT(right.step(kDt, -0.05, 0.0, 0.5), 0.0);  // right of the midline steers left
}

TEST(LateralController, CarRotatedLeftSteersRight) {
  ControllerConfig cfg;
  cfg.k_integral = 0.0;
  LateralController c(cfg);
  const double steer = c.step(kDt, 0.0, 0.1, 0.5);
  EXPECT_NEAR(steer, -cfg.k_angle * std::tan(0.1), 1e-12);
  EXPECT_LT(steer, 0.0);
  c.reset();
  EXPECT_GT(c.step(kDt, 0.0, -0.1, 0.5), 0.0);
}

TEST(LateralController, SaturatesAtTheSteeringLimit) {
  LateralController c;
  const double limit = c.config().steer_limit_rad;
  EXPECT_DOUBLE_EQ(c.step(kDt, 0.5, 0.0, 0.5), -limit);
  EXPECT_TRUE(c.terms().saturated);
  EXPECT_LT(c.terms().unsaturated_rad, -limit);
  c.reset();
  EXPECT_DOUBLE_EQ(c.step(kDt, -0.5, -0.3, 0.5), limit);
  EXPECT_TRUE(c.terms().saturated);
}

TEST(LateralController, IntegralDoesNotGrowWhileSaturated) {
  // conditional integration: a long saturated stretch (a sharp turn) must not leave a wound-up
  // integral that keeps the car steering the wrong way after it comes back
  LateralController c;
  for (int i = 0; i < 500; ++i) c.step(kDt, 0.3, 0.0, 0.5);  // 5 s at -limit
  EXPECT_TRUE(c.terms().saturated);
  EXPECT_FALSE(c.terms().integrating);
  EXPECT_DOUBLE_EQ(c.terms().integral_m_s, 0.0);
  // back on the midline the output is zero at once
  EXPECT_NEAR(c.step(kDt, 0.0, 0.0, 0.5), 0.0, 1e-15);

  // without anti-windup the same stretch would have integrated 0.3 m * 5 s
  ControllerConfig plain;
  LateralController small(plain);
  for (int i = 0; i < 500; ++i) small.step(kDt, 0.01, 0.0, 0.5);  // unsaturated: integrates
  EXPECT_TRUE(small.terms().integrating);
  EXPECT_GT(small.terms().integral_m_s, 0.0);
}

TEST(LateralController, IntegralUnwindsWhileSaturated) {
  // saturated left by a large heading error while the car is right of the midline (e < 0):
  // integrating e < 0 raises the output further, so it is frozen; the opposite case, where
  // integration lowers the output, goes on
  ControllerConfig cfg;
  LateralController c(cfg);
  for (int i = 0; i < 100; ++i) c.step(kDt, 0.02, 0.0, 0.5);  // builds a positive integral
  const double z0 = c.terms().integral_m_s;
  ASSERT_GT(z0, 0.0);
  // now saturated right (theta large left), and e > 0 pushes further right: frozen
  c.step(kDt, 0.02, 0.9, 0.5);
  EXPECT_TRUE(c.terms().saturated);
  EXPECT_FALSE(c.terms().integrating);
  EXPECT_DOUBLE_EQ(c.terms().integral_m_s, z0);
  // saturated right, and e < 0 pulls the output back: the integral unwinds
  c.step(kDt, -0.02, 0.9, 0.5);
  EXPECT_TRUE(c.terms().saturated);
  EXPECT_TRUE(c.terms().integrating);
  EXPECT_NEAR(c.terms().integral_m_s, z0 - 0.02 * kDt, 1e-15);
}

TEST(LateralController, IntegralShareIsClamped) {
  ControllerConfig cfg;
  cfg.k_integral = 2.0;
  cfg.integral_limit_rad = 0.1;
  LateralController c(cfg);
  for (int i = 0; i < 3000; ++i) c.step(kDt, 0.02, -0.3, 0.5);  // unsaturated thanks to theta
  EXPECT_FALSE(c.terms().saturated);
  EXPECT_NEAR(c.terms().integral_term_rad, -0.1, 1e-12);
  EXPECT_NEAR(c.terms().integral_m_s, 0.05, 1e-12);
}

TEST(LateralController, DistanceOnlyIgnoresTheta) {
  // the paper's first system (Fig. 8-A) feeds the distance error alone
  ControllerConfig cfg;
  cfg.distance_only = true;
  LateralController a(cfg), b(cfg);
  const double sa = a.step(kDt, 0.03, 0.0, 0.5);
  const double sb = b.step(kDt, 0.03, 0.3, 0.5);
  EXPECT_DOUBLE_EQ(sa, sb);
  EXPECT_DOUBLE_EQ(b.terms().angle_term_rad, 0.0);
  EXPECT_DOUBLE_EQ(b.terms().k_angle_eff, 0.0);
  // the integral stays in this mode
  EXPECT_GT(b.terms().integral_m_s, 0.0);
}

TEST(LateralController, SpeedScalingMakesTheAngleGainProportionalToSpeed) {
  ControllerConfig cfg;
  cfg.k_integral = 0.0;
  cfg.speed_scaled_angle = true;
  cfg.reference_speed_mps = 0.5;
  cfg.max_speed_scale = 3.0;
  LateralController c(cfg);
  const double theta = 0.05;
  c.step(kDt, 0.0, theta, 0.5);
  const double at_ref = c.terms().angle_term_rad;
  EXPECT_NEAR(at_ref, -cfg.k_angle * std::tan(theta), 1e-12);
  c.step(kDt, 0.0, theta, 1.0);
  EXPECT_NEAR(c.terms().angle_term_rad, 2.0 * at_ref, 1e-12);
  c.step(kDt, 0.0, theta, 0.0);
  EXPECT_DOUBLE_EQ(c.terms().angle_term_rad, 0.0);
  c.step(kDt, 0.0, theta, 10.0);  // clamped at 3 x v_ref
  EXPECT_NEAR(c.terms().k_angle_eff, 3.0 * cfg.k_angle, 1e-12);
  c.step(kDt, 0.0, theta, -1.0);  // reversing: no negative gain
  EXPECT_DOUBLE_EQ(c.terms().k_angle_eff, 0.0);

  // off by default: the speed does not matter
  LateralController plain;
  plain.step(kDt, 0.0, theta, 2.0);
  EXPECT_DOUBLE_EQ(plain.terms().k_angle_eff, plain.config().k_angle);
}

TEST(LateralController, ResetClearsTheIntegral) {
  LateralController c;
  for (int i = 0; i < 50; ++i) c.step(kDt, 0.02, 0.0, 0.5);
  ASSERT_GT(c.terms().integral_m_s, 0.0);
  c.reset();
  EXPECT_DOUBLE_EQ(c.terms().integral_m_s, 0.0);
  EXPECT_NEAR(c.step(kDt, 0.0, 0.0, 0.5), 0.0, 1e-15);
}

TEST(LateralController, NonFiniteInputHoldsTheLastOutput) {
  // per-frame code does not throw: a NaN from a failed fit must not poison the integral
  LateralController c;
  const double s = c.step(kDt, 0.02, 0.01, 0.5);
  const double z = c.terms().integral_m_s;
  EXPECT_DOUBLE_EQ(c.step(kDt, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.5), s);
  EXPECT_FALSE(c.terms().input_valid);
  EXPECT_DOUBLE_EQ(c.terms().integral_m_s, z);
  EXPECT_DOUBLE_EQ(c.step(kDt, 0.0, std::numeric_limits<double>::infinity(), 0.5), s);
  EXPECT_TRUE(std::isfinite(c.step(kDt, 0.0, 0.0, std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(c.terms().input_valid);
}

// offset response at 0.5 m/s from e = 5 cm on a straight, control at 100 Hz, e and theta
// measured 0.4 m ahead of the rear axle (the defaults' design point)
struct OffsetResponse {
  double min_e = 0.0;        // most negative offset (overshoot), m
  double t_within_1cm = -1;  // first time |e| < 1 cm, s
  double e_end = 0.0;        // offset at the end, m
};
OffsetResponse offset_response(const ControllerConfig& cfg, double seconds) {
  const double d = 0.4;
  LateralController c(cfg);
  FrenetCar car;
  car.e = 0.05;
  OffsetResponse r{car.e, -1.0, 0.0};
  double delta = 0.0;
  const int n = static_cast<int>(seconds * 1000.0);
  for (int k = 0; k < n; ++k) {
    const double e_p = car.e + d * std::sin(car.theta);
    if (k % 10 == 0) delta = c.step(kDt, e_p, car.theta, 0.5);
    car.step(0.001, 0.5, delta, 0.0);
    const double e_now = car.e + d * std::sin(car.theta);
    r.min_e = std::min(r.min_e, e_now);
    if (r.t_within_1cm < 0.0 && std::abs(e_now) < 0.01) r.t_within_1cm = k * 0.001;
    r.e_end = e_now;
  }
  return r;
}

TEST(LateralController, DefaultGainsSettleAnOffsetAsDerived) {
  // the derivation in control.hpp: the PD part alone is overdamped at the design point
  // (poles -1.29 and -1.93 rad/s) and returns from 5 cm without overshoot; the integral's
  // zero adds a small overshoot that decays with the slow pole
  ControllerConfig pd;
  pd.k_integral = 0.0;
  const OffsetResponse a = offset_response(pd, 8.0);
  std::printf("[ figures  ] PD: min %.4f m, within 1 cm after %.2f s, end %.5f m\n", a.min_e,
              a.t_within_1cm, a.e_end);
  EXPECT_GT(a.min_e, -0.0005);
  EXPECT_GT(a.t_within_1cm, 0.5);
  EXPECT_LT(a.t_within_1cm, 1.2);
  EXPECT_LT(std::abs(a.e_end), 0.001);
  const OffsetResponse b = offset_response(ControllerConfig{}, 12.0);
  std::printf("[ figures  ] PID: min %.4f m, within 1 cm after %.2f s, end %.5f m\n", b.min_e,
              b.t_within_1cm, b.e_end);
  EXPECT_GT(b.min_e, -0.008);
  EXPECT_LT(b.t_within_1cm, 1.2);
  EXPECT_LT(std::abs(b.e_end), 0.002);
}

TEST(LateralController, IntegralRemovesTheOffsetOnAnArc) {
  // on an arc a PD law needs a steady offset e = -L kappa / K_d to hold the turn; the
  // integral removes it (the paper's reason for the integral term)
  const double kappa = 1.0;  // 1 m radius, left turn
  auto settle = [&](double k_integral) {
    ControllerConfig cfg;
    cfg.k_integral = k_integral;
    LateralController c(cfg);
    FrenetCar car;
    double delta = 0.0;
    for (int k = 0; k < 30000; ++k) {  // 30 s
      if (k % 10 == 0) delta = c.step(kDt, car.e, car.theta, 0.5);
      car.step(0.001, 0.5, delta, kappa);
    }
    return car.e;
  };
  const ControllerConfig defaults;
  const double e_pd = settle(0.0);
  // steady state: delta = atan(L kappa) (on the arc, exactly: L kappa / (1 - kappa e))
  EXPECT_NEAR(e_pd, -std::atan(0.26 * kappa / (1.0 - kappa * e_pd)) / defaults.k_distance, 2e-3);
  EXPECT_LT(e_pd, -0.07);  // the car sits outside, to the right, of a left turn
  EXPECT_LT(std::abs(settle(defaults.k_integral)), 0.003);
}

TEST(LateralController, ValidateNamesTheFieldAndTheRule) {
  EXPECT_NO_THROW(validate(ControllerConfig{}));
  try {
    validate(ControllerConfig{.k_distance = -1.0});
    FAIL() << "negative gain accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "controller.k_distance = -1: must be within [0, 100]");
  }
  EXPECT_THROW(validate(ControllerConfig{.steer_limit_rad = 0.0}), std::invalid_argument);
  EXPECT_THROW(validate(ControllerConfig{.rate_hz = std::numeric_limits<double>::quiet_NaN()}),
               std::invalid_argument);
  try {
    validate(ControllerConfig{.steer_limit_rad = 0.2, .integral_limit_rad = 0.3});
    FAIL() << "integral share above the steering limit accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller.integral_limit_rad = 0.3: must not exceed steer_limit_rad");
  }
}

// records what fields() declares, to check the list against the struct and validate()
struct RecordingArchive {
  std::map<std::string, std::pair<double, double>> ranges;
  std::map<std::string, double> values;
  void operator()(const char* name, double& v, const char*, double lo, double hi, const char*) {
    ranges[name] = {lo, hi};
    values[name] = v;
  }
  void operator()(const char* name, bool& v, const char*, double lo, double hi, const char*) {
    ranges[name] = {lo, hi};
    values[name] = v ? 1.0 : 0.0;
  }
};

TEST(LateralController, FieldListCoversEveryFieldWithDefaultsInRange) {
  ControllerConfig c;
  RecordingArchive ar;
  fields(ar, c);
  EXPECT_EQ(ar.ranges.size(), 10u);
  for (const auto& [name, range] : ar.ranges) {
    EXPECT_GE(ar.values[name], range.first) << name;
    EXPECT_LE(ar.values[name], range.second) << name;
  }
  // the field list's ranges and validate() agree at the edges
  for (const char* name : {"k_distance", "max_speed_scale", "rate_hz", "reference_speed_mps"}) {
    ControllerConfig low;
    RecordingArchive probe;
    fields(probe, low);
    // write the lower bound through a second pass of the visitor
    struct Setter {
      std::string target;
      double value;
      void operator()(const char* n, double& v, const char*, double, double, const char*) {
        if (target == n) v = value;
      }
      void operator()(const char*, bool&, const char*, double, double, const char*) {}
    };
    Setter at_min{name, probe.ranges[name].first};
    fields(at_min, low);
    EXPECT_NO_THROW(validate(low)) << name;
    Setter below{name, probe.ranges[name].first - 1e-3};
    fields(below, low);
    EXPECT_THROW(validate(low), std::invalid_argument) << name;
  }
}

}  // namespace
}  // namespace auriga::stack
