// Contacts counted with contact impulses (sim/src/world.cpp): a touch at 1 cm/s and a crash at
// 1 m/s each give one contact with its closing speed and impulse; a car 1 mm clear gives none;
// a kinematic actor walking into a standing car is a contact too.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "auriga/sim/vehicle_sim.hpp"

namespace auriga::sim {
namespace {

// the car at the origin facing +x: its bumper (com_x + half the chassis) is 0.33 m ahead
constexpr double kBumperX = 0.13 + 0.20;

tracks::Prop box_ahead(int id, double gap_m) {
  tracks::Prop p;
  p.id = id;
  p.length_m = 0.40;
  p.width_m = 0.19;
  p.height_m = 0.12;
  p.x_m = kBumperX + gap_m + p.length_m / 2;
  return p;
}

struct Approach {
  std::vector<ContactEvent> events;
  std::vector<ContactRecord> records;
  double speed_before_mps = 0.0;  // the car's speed 0.1 s before the first contact
};

// drives straight at `speed` for `seconds` toward a box whose near face is `gap_m` ahead of the
// bumper; the speed loop settles before it gets there
Approach drive_into_box(double speed, double gap_m, double seconds) {
  VehicleSimConfig c;
  c.physics_rate_hz = 600;
  c.vehicle.speed_loop.stop_speed_mps = 0.002;  // creep: a 1 cm/s command drives
  VehicleSim sim(c, std::nullopt, {box_ahead(7, gap_m)}, {}, 1);
  sim.set_command({0.0, speed});
  Approach run;
  std::vector<double> speeds;
  while (sim.t() < seconds) {
    sim.step();
    speeds.push_back(sim.truth().vehicle.speed_mps);
    for (const auto& e : sim.new_contacts()) {
      if (run.events.empty() && speeds.size() > 60) run.speed_before_mps = speeds[speeds.size() - 61];
      run.events.push_back(e);
    }
  }
  run.records = sim.world().contacts();
  return run;
}

// the bar: a 1 cm/s touch must count (parking and the behaviour rules rest on it)
TEST(WorldContacts, ATouchAtOneCentimetrePerSecondIsOneContactWithItsImpulse) {
  // 2 cm to cover at 1 cm/s, after the speed loop has settled
  const Approach r = drive_into_box(0.01, 0.02, 6.0);
  ASSERT_EQ(r.events.size(), 1u);
  ASSERT_EQ(r.records.size(), 1u);
  const ContactEvent& e = r.events[0];
  EXPECT_EQ(e.prop_id, 7);
  std::cout << "[ figures ] 1 cm/s touch: speed before " << r.speed_before_mps << " m/s, closing "
            << e.closing_speed_mps << " m/s, first impulse " << e.impulse_ns << " N s, peak "
            << r.records[0].peak_impulse_ns << " N s at t " << e.t_s << " s\n";
  EXPECT_NEAR(r.speed_before_mps, 0.01, 0.005);
  EXPECT_GT(e.closing_speed_mps, 0.003);
  EXPECT_LT(e.closing_speed_mps, 0.02);
  // stopping 2 kg from ~1 cm/s takes ~0.02 N s (the motor keeps pushing afterwards)
  EXPECT_GT(r.records[0].peak_impulse_ns, 0.002);
  EXPECT_LT(r.records[0].peak_impulse_ns, 0.1);
  EXPECT_LT(r.records[0].end_t_s, 0.0) << "the car keeps pushing: the contact lasts";
}

TEST(WorldContacts, ACrashAtOneMetrePerSecondIsOneContactWithItsImpulse) {
  const Approach r = drive_into_box(1.0, 1.0, 3.0);
  ASSERT_GE(r.events.size(), 1u);
  // it bounces back and the motor pushes it in again: still one contact (contact_release_s)
  const ContactEvent& e = r.events[0];
  std::cout << "[ figures ] 1 m/s crash: speed before " << r.speed_before_mps << " m/s, closing "
            << e.closing_speed_mps << " m/s, peak impulse " << r.records[0].peak_impulse_ns << " N s, "
            << r.events.size() << " contact(s)\n";
  EXPECT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.speed_before_mps, 1.0, 0.1);
  EXPECT_NEAR(e.closing_speed_mps, r.speed_before_mps, 0.15);
  // ~ mass x speed: 2 kg at 1 m/s
  EXPECT_GT(r.records[0].peak_impulse_ns, 1.0);
  EXPECT_LT(r.records[0].peak_impulse_ns, 4.0);
}

TEST(WorldContacts, ACarStandingOneMillimetreClearTouchesNothing) {
  // standing still (the speed loop holds it with the brake) 1 mm from the box for 3 s
  const Approach r = drive_into_box(0.0, 0.001, 3.0);
  EXPECT_TRUE(r.events.empty());
  EXPECT_TRUE(r.records.empty());
}

TEST(WorldContacts, AnActorWalkingIntoTheStandingCarIsAContact) {
  VehicleSimConfig c;
  c.physics_rate_hz = 600;
  VehicleSim sim(c, std::nullopt, {}, {}, 1);
  // a pedestrian-sized box crossing in front of the car at 0.5 m/s, from 0.5 m on its right
  const double x = kBumperX - 0.05;
  const int h = sim.world().add_actor(90, 0.08, 0.12, 0.25, {x, -0.5, 0.0});
  std::vector<ContactEvent> events;
  while (sim.t() < 2.0) {
    const double t = sim.t() + 1.0 / 600;
    sim.world().move_actor(h, {x, -0.5 + 0.5 * t, 0.0});
    sim.step();
    for (const auto& e : sim.new_contacts()) events.push_back(e);
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].prop_id, 90);
  EXPECT_TRUE(sim.world().contacts()[0].actor);
  // its near side (4 cm wide) reaches the chassis side (9.5 cm from the centre) at t = 0.5 - 0.155 / 0.5
  EXPECT_NEAR(events[0].t_s, (0.5 - 0.095 - 0.06) / 0.5, 0.05);
  EXPECT_NEAR(events[0].closing_speed_mps, 0.5, 0.1);
  // and it shoves the car aside: the actor is kinematic
  EXPECT_GT(sim.truth().vehicle.y_m, 0.1);
}

}  // namespace
}  // namespace auriga::sim

namespace auriga::sim {
namespace {

// the range sensors see actors: a ray meets the actor's near face, wherever it was moved
TEST(WorldActors, RaysMeetAnActorsNearFaceWhereverItWasMoved) {
  World w(WorldConfig{}, {});
  // 6 cm deep along its facing, 10 cm wide: facing +y, its 10 cm side lies along x
  const int h = w.add_actor(5, 0.06, 0.10, 0.25, {1.0, 0.0, 1.5707963267948966});
  const auto d = w.ray_cast_props({0, 0, 0.05}, {3, 0, 0.05});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 1.0 - 0.05, 1e-3);
  w.move_actor(h, {2.0, 0.0, 0.0});
  w.step(1.0 / 600, 1, 1.0 / 600);
  const auto e = w.ray_cast_props({0, 0, 0.05}, {3, 0, 0.05});
  ASSERT_TRUE(e.has_value());
  EXPECT_NEAR(*e, 2.0 - 0.03, 1e-3);  // yaw 0 now: its 6 cm depth along x
}

}  // namespace
}  // namespace auriga::sim
