// The assembled car: determinism, contact events, ground truth and lane departures.
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/tracks/generator.hpp"

namespace auriga::sim {
namespace {

tracks::Prop box_at(int id, double x, double y) {
  tracks::Prop p;
  p.id = id;
  p.x_m = x;
  p.y_m = y;
  p.length_m = 0.2;
  p.width_m = 0.4;
  p.height_m = 0.15;
  return p;
}

stack::Command scripted(std::int64_t tick) {
  const double t = static_cast<double>(tick) / 500.0;
  return {0.3 * std::sin(1.3 * t), 0.4 + 0.2 * std::sin(0.7 * t)};
}

// same seed, same state sequence: every result of the project rests on this
TEST(VehicleSim, SameSeedGivesTheSameStateSequence) {
  const tracks::Road road = tracks::preset("oval");
  const std::vector<tracks::Prop> props = {box_at(1, 1.5, 0.6), box_at(2, 2.5, -0.6), box_at(3, 0.5, 3.0)};
  const tracks::Pose2 start = road.lane_pose_at(0.0);
  VehicleSimConfig c;
  VehicleSim a(c, road, props, start, 1234), b(c, road, props, start, 1234), other(c, road, props, start, 99);
  int differing_from_other = 0;
  for (int i = 0; i < 4000; ++i) {
    const auto cmd = scripted(a.tick());
    a.set_command(cmd);
    b.set_command(cmd);
    other.set_command(cmd);
    a.step();
    b.step();
    other.step();
    if (a.state_hash() != b.state_hash()) {
      const auto sa = a.truth().vehicle, sb = b.truth().vehicle;
      FAIL() << "diverged at tick " << a.tick() << ": x " << sa.x_m << " vs " << sb.x_m << ", y " << sa.y_m
             << " vs " << sb.y_m << ", yaw " << sa.yaw_rad << " vs " << sb.yaw_rad;
    }
    if (a.state_hash() != other.state_hash()) ++differing_from_other;
  }
  // a run built after the others reproduces the same final hash
  VehicleSim c2(c, road, props, start, 1234);
  for (int i = 0; i < 4000; ++i) {
    c2.set_command(scripted(c2.tick()));
    c2.step();
  }
  EXPECT_EQ(c2.state_hash(), a.state_hash());
  std::cout << "[ figures ] hash after 4000 ticks: " << std::hex << a.state_hash() << std::dec << "\n";
  // another seed changes the sensor noise on every tick with an IMU delivery (800 of 4000);
  // the physics is open loop here, so it stays the same
  EXPECT_EQ(differing_from_other, 800);
  EXPECT_EQ(a.truth().vehicle.x_m, other.truth().vehicle.x_m);
}

TEST(VehicleSim, ReportsOneContactEventWhenItHitsABox) {
  VehicleSimConfig c;
  VehicleSim sim(c, std::nullopt, {box_at(42, 1.0, 0.0), box_at(43, 1.0, 2.0)}, {}, 1);
  sim.set_command({0.0, 0.3});
  std::vector<ContactEvent> events;
  while (sim.t() < 5.0) {
    sim.step();
    for (const auto& e : sim.new_contacts()) events.push_back(e);
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].prop_id, 42);
  // the bumper (com_x + half the chassis) reaches the box face 0.57 m away at 0.3 m/s
  EXPECT_GT(events[0].t_s, 1.7);
  EXPECT_LT(events[0].t_s, 2.6);
  EXPECT_NEAR(events[0].t_s, events[0].tick / 500.0, 1e-12);
  EXPECT_LT(sim.truth().vehicle.x_m, 1.0 - 0.1 - 0.33 + 0.01) << "the box stops the car";
  EXPECT_EQ(sim.world().touching().count(42), 1u);
}

TEST(GroundTruth, MeasuresTheCameraGroundPointInTheDrivingLane) {
  const tracks::Road road = tracks::preset("oval");
  VehicleSimConfig c;
  {
    VehicleSim sim(c, road, {}, road.lane_pose_at(0.5), 1);
    const auto& g = sim.ground_truth();
    ASSERT_TRUE(g.valid);
    EXPECT_NEAR(g.lateral_m, 0.0, 1e-6);
    EXPECT_NEAR(g.heading_error_rad, 0.0, 1e-6);
    EXPECT_NEAR(g.station_m, 0.5 + c.ground_truth.camera_x_m, 1e-6);
    EXPECT_TRUE(g.in_lane);
  }
  {
    // 5 cm left of the lane centre, 0.1 rad to the left: the camera point is further left
    tracks::Pose2 p = road.lane_pose_at(0.5);
    p.position_m.y() += 0.05;
    p.heading_rad += 0.1;
    VehicleSim sim(c, road, {}, p, 1);
    const auto& g = sim.ground_truth();
    EXPECT_NEAR(g.lateral_m, 0.05 + c.ground_truth.camera_x_m * std::sin(0.1), 1e-4);
    EXPECT_NEAR(g.heading_error_rad, 0.1, 1e-4);
  }
}

TEST(GroundTruth, HeadingErrorIsWrappedOnTheCurve) {
  const tracks::Road road = tracks::preset("oval");
  VehicleSimConfig c;
  // on the far straight the road heads at pi; a car heading at -pi + 0.05 is 0.05 off, not 2 pi
  const double s = road.length_m() / 2 + 1.0;
  tracks::Pose2 p = road.lane_pose_at(s);
  p.heading_rad = -std::numbers::pi + 0.05;
  VehicleSim sim(c, road, {}, p, 1);
  EXPECT_NEAR(std::abs(road.centerline().heading_at(s)), std::numbers::pi, 1e-9);
  EXPECT_NEAR(sim.ground_truth().heading_error_rad, 0.05, 1e-6);
}

// drifting left out of the right lane must be reported, wheel by wheel, at the centre marking
TEST(GroundTruth, ReportsWheelsCrossingTheCentreMarking) {
  const tracks::Road road = tracks::preset("oval");
  VehicleSimConfig c;
  tracks::Pose2 p = road.lane_pose_at(0.0);
  p.heading_rad += 0.15;
  VehicleSim sim(c, road, {}, p, 1);
  sim.set_command({0.0, 0.3});
  std::vector<LaneDepartureEvent> events;
  bool left_lane = false;
  while (sim.t() < 7.5) {
    sim.step();
    for (const auto& e : sim.new_departures()) events.push_back(e);
    if (!sim.ground_truth().in_lane) left_lane = true;
  }
  ASSERT_EQ(events.size(), 4u);
  EXPECT_TRUE(left_lane);
  for (const auto& e : events) EXPECT_EQ(e.marking, 1);
  EXPECT_EQ(events[3].wheel, kRearRight) << "the rear-right wheel crosses last";
  EXPECT_EQ(events[0].wheel, kFrontLeft) << "the front-left wheel crosses first";
  EXPECT_EQ(events[0].marking, 1);
  EXPECT_FALSE(events[0].outer);
  EXPECT_TRUE(events[0].leftward);
  // crossing time: the front-left contact point starts ~0.175 m right of the marking centre
  const double to_marking = road.layout().marking_offset_m(1) - road.layout().lane_center_offset_m(0) -
                            0.5 * c.vehicle.track_m;
  const double along = to_marking / std::sin(0.15) - c.vehicle.wheelbase_m;
  std::cout << "[ figures ] first departure at t " << events[0].t_s << " s (rough kinematic estimate "
            << along / 0.3 << " s)\n";
  EXPECT_GT(events[0].t_s, 0.5);
  EXPECT_LT(events[0].t_s, 3.0);
}

}  // namespace
}  // namespace auriga::sim
