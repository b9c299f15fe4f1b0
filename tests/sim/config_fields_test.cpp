// The field lists of the vehicle, actuator and sensor configs drive YAML load and save.
#include <gtest/gtest.h>

#include "auriga/sim/archive.hpp"
#include "auriga/sim/vehicle_sim.hpp"

namespace auriga::sim {
namespace {

TEST(ConfigFields, VehicleSimConfigRoundTripsThroughYaml) {
  VehicleSimConfig a;
  a.physics_rate_hz = 1000;
  a.vehicle.mass_kg = 2.5;
  a.vehicle.drive = DriveLayout::All;
  a.vehicle.ackermann = false;
  a.vehicle.servo.dead_time_s = 0.03;
  a.sensors.range.pop_back();
  a.sensors.range[1].name = "back";
  a.sensors.imu.heading_bias_rad = -0.02;
  a.sensors.camera.rate_hz = 40;
  const std::string yaml = YamlWriter::write(a);
  VehicleSimConfig b;
  YamlReader::read(parse_yaml(yaml, "<test>"), "<test>", b);
  EXPECT_EQ(YamlWriter::write(b), yaml);
  EXPECT_EQ(b.sensors.range.size(), 3u);
  EXPECT_EQ(b.sensors.range[1].name, "back");
  EXPECT_EQ(b.vehicle.drive, DriveLayout::All);
  EXPECT_EQ(b.vehicle.servo.dead_time_s, 0.03);
  EXPECT_NO_THROW(validate(b));
}

TEST(ConfigFields, UnknownKeysAndBadValuesAreRejectedWithThePath) {
  VehicleSimConfig c;
  EXPECT_THROW(YamlReader::read(parse_yaml("vehicle:\n  wheel_base_m: 0.3\n", "<test>"), "<test>", c),
               std::exception);
  try {
    YamlReader::read(parse_yaml("sensors:\n  imu:\n    rate_hz: -5\n", "<test>"), "<test>", c);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.imu.rate_hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace auriga::sim
