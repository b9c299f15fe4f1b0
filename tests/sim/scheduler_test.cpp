// Integer time, rate checks and the latency queue.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "auriga/sim/scheduler.hpp"
#include "auriga/sim/vehicle_sim.hpp"

namespace auriga::sim {
namespace {

std::string message_of(const VehicleSimConfig& c) {
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// a rate that does not divide the physics rate would make sample times drift; the error
// must name the key the user has to change
TEST(Scheduler, RejectsRatesThatDoNotDivideThePhysicsRate) {
  VehicleSimConfig c;
  c.sensors.imu.rate_hz = 7;
  EXPECT_EQ(message_of(c), "sensors.imu.rate_hz = 7: must divide the physics rate 500 Hz");
  c = VehicleSimConfig{};
  c.sensors.range[2].rate_hz = 30;
  EXPECT_EQ(message_of(c), "sensors.range[2].rate_hz = 30: must divide the physics rate 500 Hz");
  c = VehicleSimConfig{};
  c.sensors.camera.rate_hz = 30;
  EXPECT_EQ(message_of(c), "sensors.camera.rate_hz = 30: must divide the physics rate 500 Hz");
  c.physics_rate_hz = 600;  // a 30 Hz camera needs a physics rate it divides
  c.sensors.range.clear();
  c.sensors.imu.rate_hz = 100;
  EXPECT_EQ(message_of(c), "");
  c = VehicleSimConfig{};
  c.vehicle.speed_loop.rate_hz = 300;
  EXPECT_EQ(message_of(c), "vehicle.speed_loop.rate_hz = 300: must divide the physics rate 500 Hz");
  c = VehicleSimConfig{};
  c.sensors.encoder.rate_hz = 0;
  EXPECT_EQ(message_of(c), "sensors.encoder.rate_hz = 0: must be > 0");
  c = VehicleSimConfig{};
  c.physics_rate_hz = 0;
  EXPECT_EQ(message_of(c), "physics_rate_hz = 0: must be within [1, 100000] Hz");
  EXPECT_EQ(message_of(VehicleSimConfig{}), "");
}

TEST(Scheduler, PrefixNamesTheNestedKeyPath) {
  VehicleSimConfig c;
  c.sensors.imu.rate_hz = 7;
  try {
    validate(c, "sim");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "sim.sensors.imu.rate_hz = 7: must divide the physics rate 500 Hz");
  }
}

TEST(Scheduler, TimeIsTickOverRateNotARunningSum) {
  Scheduler s(500);
  double sum = 0.0;
  for (int i = 0; i < 1000000; ++i) {
    s.advance();
    sum += s.dt();
  }
  EXPECT_EQ(s.t(), 2000.0);  // exact
  EXPECT_NE(sum, 2000.0);    // what accumulation would give
  EXPECT_EQ(s.tick(), 1000000);
}

TEST(Scheduler, DueOnMultiplesOfThePeriod) {
  Scheduler s(500);
  int imu = 0, cam = 0;
  for (int i = 0; i < 500; ++i, s.advance()) {
    if (s.due(100)) ++imu;
    if (s.due(25)) {
      EXPECT_EQ(s.tick() % 20, 0);
      ++cam;
    }
  }
  EXPECT_EQ(imu, 100);
  EXPECT_EQ(cam, 25);
  EXPECT_EQ(s.latency_ticks(0.05), 25);
  EXPECT_EQ(s.latency_ticks(0.0), 0);
  EXPECT_EQ(s.latency_ticks(0.0031), 2);  // nearest tick
}

TEST(DelayQueue, DeliversInOrderAtTheDueTick) {
  DelayQueue<int> q;
  q.push(5, 1);
  q.push(5, 2);
  q.push(7, 3);
  std::vector<int> out;
  q.pop_due(4, out);
  EXPECT_TRUE(out.empty());
  q.pop_due(5, out);
  EXPECT_EQ(out, (std::vector<int>{1, 2}));
  q.pop_due(9, out);
  EXPECT_EQ(out, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(q.size(), 0u);
}

TEST(DeriveSeed, StreamsDiffer) {
  EXPECT_NE(derive_seed(1, 1), derive_seed(1, 2));
  EXPECT_NE(derive_seed(1, 1), derive_seed(2, 1));
  EXPECT_EQ(derive_seed(42, 7), derive_seed(42, 7));
}

}  // namespace
}  // namespace auriga::sim
