// The servo's dead time, lag and slew limit; the speed loop's limits.
#include <cmath>

#include <gtest/gtest.h>

#include "auriga/sim/actuators.hpp"

namespace auriga::sim {
namespace {

TEST(Servo, WaitsOutTheDeadTimeThenSlewsAtTheRateLimit) {
  const double dt = 0.002;
  ServoConfig c;  // 20 ms dead time, 40 ms lag, 10.47 rad/s
  Servo s(c, dt);
  const int dead = 10;
  for (int i = 0; i < dead; ++i) EXPECT_EQ(s.update(0.4), 0.0) << "tick " << i;
  // a large step is slew-limited: never faster than max_rate
  double prev = 0.0, max_rate = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double a = s.update(0.4);
    max_rate = std::max(max_rate, (a - prev) / dt);
    prev = a;
  }
  EXPECT_LE(max_rate, c.max_rate_radps * (1 + 1e-9));
  EXPECT_NEAR(prev, 0.4, 1e-4);
  // the command is clamped to the mechanical limit
  for (int i = 0; i < 500; ++i) s.update(2.0);
  EXPECT_NEAR(s.angle_rad(), c.max_angle_rad, 1e-9);
  EXPECT_LE(s.angle_rad(), c.max_angle_rad);
}

TEST(Servo, SmallStepFollowsTheFirstOrderLag) {
  const double dt = 0.002;
  ServoConfig c{.dead_time_s = 0.0, .time_constant_s = 0.05, .max_rate_radps = 100.0};
  Servo s(c, dt);
  double a = 0.0;
  for (int i = 0; i < 25; ++i) a = s.update(0.01);  // one time constant
  EXPECT_NEAR(a, 0.01 * (1 - std::exp(-1.0)), 1e-6);
}

TEST(SpeedLoop, LimitsForceAndBrakes) {
  SpeedLoopConfig c;
  SpeedLoop l(c);
  EXPECT_DOUBLE_EQ(l.update(5.0, 0.0).force_n, c.max_drive_force_n);
  // a big negative error while moving forward is braking, limited by the brake force
  SpeedLoop b(c);
  EXPECT_DOUBLE_EQ(b.update(-5.0, 1.0).force_n, -c.max_brake_force_n);
  // at rest with a zero command it holds with the brake
  SpeedLoop h(c);
  const auto o = h.update(0.0, 0.0);
  EXPECT_EQ(o.force_n, 0.0);
  EXPECT_EQ(o.brake_n, c.max_brake_force_n);
}

TEST(SpeedLoop, IntegratorDoesNotWindUpWhileSaturated) {
  SpeedLoopConfig c;
  SpeedLoop l(c);
  for (int i = 0; i < 1000; ++i) l.update(5.0, 0.0);
  EXPECT_LT(l.integral(), c.max_drive_force_n / c.ki_n_per_m + 1e-9);
}

TEST(ActuatorConfigs, ValidateNamesTheField) {
  ServoConfig s;
  s.time_constant_s = -1;
  try {
    validate(s, "vehicle.servo");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "vehicle.servo.time_constant_s = -1: must be within [0, 2]");
  }
  SpeedLoopConfig l;
  l.max_drive_force_n = -2;
  EXPECT_THROW(validate(l), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::sim
