// Parking in the stack (issue 14): the roadside mapper on synthetic range sequences, the gap
// finder's edge cases, the planner, and the whole sequence on a kinematic car with ray-cast
// range sensors (the simulator's closed loop is in tests/sim/parking_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <functional>
#include <random>
#include <string>

#include "auriga/stack/parking.hpp"
#include "parking_reference.hpp"
#include "parking_world.hpp"

namespace auriga::stack {
namespace {

ParkingConfig config() { return ParkingConfig{.enabled = true}; }

// a roadside sampled every `step` m: obstacles (depth 0.18 m) on [a, b) intervals
std::vector<std::pair<double, double>> cars_at(std::initializer_list<std::pair<double, double>> v) { return v; }

RoadsideMapper map_of(const ParkingConfig& c, const std::vector<std::pair<double, double>>& cars, double to_m,
                      double step = 0.005) {
  RoadsideMapper m(c);
  for (double s = 0.0; s < to_m; s += step) {
    bool hit = false;
    for (const auto& [a, b] : cars) hit = hit || (s >= a && s < b);
    m.add(s, hit ? 0.18 : 8.191, hit);
  }
  return m;
}

TEST(RoadsideMapper, KeepsOutOfRangeAsMaxDepthAndCarsAsTheirDepth) {
  const ParkingConfig c = config();
  const auto p = map_of(c, cars_at({{0.2, 0.6}}), 1.0).profile();
  for (const auto& d : p) {
    if (d.s_m >= 0.2 && d.s_m < 0.6) {
      EXPECT_NEAR(d.depth_m, 0.18, 1e-12) << d.s_m;
    } else {
      EXPECT_EQ(d.depth_m, c.max_depth_m) << d.s_m;  // plotted at 2000 mm
      EXPECT_FALSE(d.raw_valid);
    }
  }
}

TEST(RoadsideMapper, InterpolatesDropoutsOnACarAndSpikesInAGap) {
  // dropouts on the car (no return for 1.5 cm) and a false echo in the gap (2 cm): both shorter
  // than glitch_length_m, so neither splits the car nor closes the gap
  const ParkingConfig c = config();
  RoadsideMapper m(c);
  for (double s = 0.0; s < 1.4; s += 0.005) {
    const bool car = s < 0.4 || s >= 1.0;
    const bool dropout = s >= 0.200 && s < 0.215;
    const bool spike = s >= 0.700 && s < 0.720;
    if (car && !dropout) m.add(s, 0.18, true);
    else if (spike) m.add(s, 0.21, true);
    else m.add(s, 8.191, false);
  }
  const auto p = m.profile();
  int repaired = 0;
  for (const auto& d : p) {
    const bool car = d.s_m < 0.4 || d.s_m >= 1.0;
    if (car) EXPECT_LT(d.depth_m, c.free_depth_m) << d.s_m;
    else EXPECT_GE(d.depth_m, c.free_depth_m) << d.s_m;
    repaired += d.repaired;
  }
  EXPECT_EQ(repaired, 3 + 4);
  const GapResult g = find_gap(p, c, {.from_m = 0.0, .min_length_m = 0.5});
  ASSERT_TRUE(g.found);
  EXPECT_EQ(g.stretches.size(), 1u);
}

TEST(RoadsideMapper, ReplacesALoneDepthOutlierOnACarByItsNeighbours) {
  const ParkingConfig c = config();
  RoadsideMapper m(c);
  for (int i = 0; i < 20; ++i) m.add(0.005 * i, i == 10 ? 0.02 : 0.18, true);
  const auto p = m.profile();
  EXPECT_TRUE(p[10].repaired);
  EXPECT_NEAR(p[10].depth_m, 0.18, 1e-12);
  EXPECT_FALSE(p[9].repaired);
}

TEST(RoadsideMapper, KeepsALongFreeStretchFree) {
  // a real gap of 10 cm is longer than a glitch: it stays
  const ParkingConfig c = config();
  const auto p = map_of(c, cars_at({{0.0, 0.4}, {0.5, 0.9}}), 0.9).profile();
  for (const auto& d : p)
    if (d.s_m >= 0.41 && d.s_m < 0.49) {
      EXPECT_FALSE(d.repaired) << d.s_m;
    }
}

TEST(GapFinder, FindsTheFirstStretchThatHoldsTheCarWithMargins) {
  const ParkingConfig c = config();
  // stretches: 0.4-0.75 (0.35 m, too short), 1.15-1.80 (0.65 m)
  const auto p = map_of(c, cars_at({{0.0, 0.4}, {0.75, 1.15}, {1.8, 2.2}}), 2.5).profile();
  const GapResult g = find_gap(p, c, {.from_m = 0.0, .min_length_m = 0.56});
  ASSERT_TRUE(g.found);
  // the ends: half a sample inside the edge, then moved out by the cone's reach (depth tan 13.5 deg)
  const double reach = 0.18 * std::tan(0.5 * c.side_fov_rad);
  EXPECT_NEAR(g.gap.start_m, 1.1475 - reach, 0.006);  // within a sample
  EXPECT_NEAR(g.gap.end_m, 1.7975 + reach, 0.006);
  EXPECT_NEAR(g.gap.neighbour_depth_m, 0.18, 1e-9);
  EXPECT_FALSE(g.gap.open_start);
  EXPECT_FALSE(g.gap.open_end);
}

TEST(GapFinder, AcceptsAStretchOfExactlyTheMinimumLength) {
  const ParkingConfig c = config();
  const auto p = map_of(c, cars_at({{0.0, 0.4}, {1.0, 1.4}}), 1.6).profile();
  const GapResult any = find_gap(p, c, {.from_m = 0.0, .min_length_m = 0.1});
  ASSERT_TRUE(any.found);
  const double len = any.gap.length_m();
  EXPECT_TRUE(find_gap(p, c, {.from_m = 0.0, .min_length_m = len}).found);
  EXPECT_FALSE(find_gap(p, c, {.from_m = 0.0, .min_length_m = len + 0.002}).found);
}

TEST(GapFinder, TakesAStretchOpenAtTheZonesEndOnlyWithRoomToSpare) {
  // the last car ends at 0.4 and nothing follows: open at the end of what was mapped
  const ParkingConfig c = config();
  const auto short_map = map_of(c, cars_at({{0.0, 0.4}}), 0.9).profile();
  EXPECT_FALSE(find_gap(short_map, c, {.from_m = 0.0, .min_length_m = 0.56, .open_end_extra_m = 0.3}).found);
  const auto long_map = map_of(c, cars_at({{0.0, 0.4}}), 1.4).profile();
  const GapResult g = find_gap(long_map, c, {.from_m = 0.0, .min_length_m = 0.56, .open_end_extra_m = 0.3});
  ASSERT_TRUE(g.found);
  EXPECT_TRUE(g.gap.open_end);
  EXPECT_NEAR(g.gap.end_m, 1.4, 0.006);
}

TEST(GapFinder, IgnoresWhatLiesBeforeTheSignAndReportsNoSpace) {
  const ParkingConfig c = config();
  // a long free stretch before the zone (0-1.0), then cars bumper to bumper with 0.3 m gaps
  const auto p = map_of(c, cars_at({{1.0, 1.4}, {1.7, 2.1}, {2.4, 2.8}, {3.1, 3.5}}), 3.5).profile();
  EXPECT_TRUE(find_gap(p, c, {.from_m = 0.0, .min_length_m = 0.56}).found);
  const GapResult g = find_gap(p, c, {.from_m = 1.2, .min_length_m = 0.56});
  EXPECT_FALSE(g.found);
  EXPECT_EQ(g.stretches.size(), 3u);  // the three short ones
}

TEST(GapFinder, FindsNoPhantomGapInAFullZoneUnderToFSpikesAndDropouts) {
  // issue 16: a full zone (0.40 m cars, 0.385 m between them: nothing fits) read every 5 mm by
  // a faulty sensor, as the simulator's faults do it: a sample lost with probability p, a spike
  // (valid, uniform over 0.04-4 m: on a car mostly "free") with probability p. Over 200 seeded
  // passes at p = 10 % no free stretch of car + 2 margins is ever found
  const ParkingConfig c = config();
  int found = 0, spikes = 0, samples = 0;
  for (int seed = 0; seed < 200; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    std::uniform_real_distribution<double> u(0.0, 1.0), spike(0.04, 4.0);
    RoadsideMapper m(c);
    for (double s = 0.0; s < 4.0; s += 0.005) {
      const bool car = std::fmod(s, 0.785) < 0.40;
      if (u(rng) < 0.10) continue;  // dropout: no sample
      ++samples;
      if (u(rng) < 0.10) {
        ++spikes;
        const double r = spike(rng);
        m.add(s, r, true);
      } else {
        m.add(s, car ? 0.18 : 8.191, car);
      }
    }
    found += find_gap(m.profile(), c, {.from_m = 0.0, .min_length_m = 0.56, .open_end_extra_m = 0.3}).found;
  }
  EXPECT_GT(spikes, samples / 20);
  EXPECT_EQ(found, 0);
}

SlotMap slot_of(double gap_m) {
  SlotMap m;
  m.rear_x_m = 0.0;
  m.front_x_m = gap_m;
  m.target_y_m = -0.37;
  m.face_y_m = -0.37 + 0.10;
  m.target_x_m = 0.5 * gap_m - 0.13;
  return m;
}


// slots like the sweep's: gaps of 1.4 (the gap finder's least: car + 2 margins) to 2.0 car
// lengths, the neighbours +-3 cm nearer or farther
// from the lane and yawed up to +-3.4 deg
std::vector<SlotMap> sweep_like_slots() {
  std::vector<SlotMap> v;
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> gap(0.56, 0.80), lat(-0.03, 0.03), yaw(-0.06, 0.06);
  for (int k = 0; k < 40; ++k) {
    SlotMap m = slot_of(gap(rng));
    m.rear_face_y_m = m.face_y_m + lat(rng);
    m.front_face_y_m = m.face_y_m + lat(rng);
    m.rear_slope = yaw(rng);
    m.front_slope = yaw(rng);
    v.push_back(m);
  }
  return v;
}

TEST(ParkingPlanner, ExactRolloutFindsTheFixedStepPlannersEntriesWithinTolerance) {
  // the exact rollout (closed-form end rules, conservative steps against the room) against the
  // 4 mm fixed-step model it replaces: a plan wherever the old one had one (and not fewer),
  // same start within 2 cm and first-arc bias within 1 cm where both agree on the entry's
  // shape, its predicted end error no worse by more than 3 mm and within the 1.8 cm tolerance
  const ParkingConfig c = config();
  int both = 0, same = 0, only_new = 0;
  for (const SlotMap& m : sweep_like_slots()) {
    const ParkPlan a = reference::plan(c, m, 0.0), b = plan_parking(c, m, 0.0);
    if (std::getenv("PARKING_TRACE"))
      std::printf("gap %.3f: ref %d x %.3f bias %.3f moves %d err %.4f clear %.4f | new %d x %.3f bias %.3f moves %d err %.4f clear %.4f\n",
                  m.front_x_m, a.ok, a.start_x_m, a.first_arc_bias_m, a.moves, a.predicted_error_m, a.min_clearance_m, b.ok,
                  b.start_x_m, b.first_arc_bias_m, b.moves, b.predicted_error_m, b.min_clearance_m);
    if (a.ok) {
      EXPECT_TRUE(b.ok) << "gap " << m.front_x_m;
    }
    if (!a.ok && b.ok) ++only_new;
    if (!(a.ok && b.ok)) continue;
    ++both;
    EXPECT_LE(b.predicted_error_m, a.predicted_error_m + 0.004) << "gap " << m.front_x_m;
    EXPECT_LE(b.predicted_error_m, 0.018);
    if (a.start_x_m == b.start_x_m && a.first_arc_bias_m == b.first_arc_bias_m) {
      EXPECT_GE(b.min_clearance_m, a.min_clearance_m - 0.002) << "gap " << m.front_x_m;
    }
    EXPECT_GE(b.min_clearance_m, c.plan_margin_m - 0.005);
    if (std::abs(a.start_x_m - b.start_x_m) <= 0.02 + 1e-9 && std::abs(a.first_arc_bias_m - b.first_arc_bias_m) <= 0.01 + 1e-9)
      ++same;
  }
  EXPECT_GE(both, 30);
  std::printf("both %d, same entry %d, only the exact one %d\n", both, same, only_new);
}

TEST(ParkingPlanner, PlansA1p4CarLengthGapWithMovesAndNoneBelowTheWorkableSize) {
  const ParkingConfig c = config();
  const ParkPlan p = plan_parking(c, slot_of(0.56), 0.0);
  ASSERT_TRUE(p.ok);
  EXPECT_LE(p.predicted_error_m, 0.018);
  EXPECT_GE(p.min_clearance_m, 0.5 * c.plan_margin_m);
  EXPECT_GT(p.moves, 2);  // too short for the two arcs alone
  const ParkPlan wide = plan_parking(c, slot_of(1.0), 0.0);
  ASSERT_TRUE(wide.ok);
  EXPECT_EQ(wide.moves, 2);  // room for the two full-lock arcs of the paper
  EXPECT_FALSE(plan_parking(c, slot_of(0.42), 0.0).ok);
}

TEST(ParkingRoom, SeesTheCarsSideSwungOverANeighboursCorner) {
  const ParkingConfig c = config();
  const SlotMap m = slot_of(0.6);
  // in the lane beyond the car behind: the clearance is its corner's distance to the outline's
  // rear-right corner
  EXPECT_NEAR(room(c, m, {0.3, 0.0, 0.0}).rear_m, std::hypot(0.3 - c.rear_overhang_m, 0.27 - 0.095), 1e-9);
  EXPECT_GT(SlotMap{}.rear_x_m, -1e10);
  EXPECT_GT(room(c, SlotMap{}, {0.3, 0.0, 0.0}).rear_m, 1e8);  // no neighbour at all
  const Room in = room(c, m, {0.1, -0.37, 0.0});
  EXPECT_NEAR(in.rear_m, 0.1 - c.rear_overhang_m, 1e-9);
  EXPECT_NEAR(in.front_m, 0.6 - 0.1 - c.front_overhang_m, 1e-9);
  EXPECT_LT(room(c, m, {-0.05, -0.37, 0.0}).rear_m, 0.0);
}

TEST(ParkingRoom, MeasuresTheEuclideanClearanceToEachNeighboursOwnCorner) {
  // last session's sweep failure: the outline's front-right corner swinging down past the car
  // ahead's rear-left corner at 27 deg; here 1 cm beyond its end and 1 cm above its face: the
  // clearance is the corner's distance to the car's right side, 1 cm (cos h - sin h)
  const ParkingConfig c = config();
  SlotMap m = slot_of(0.6);
  const double h = 0.47, ch = std::cos(h), sh = std::sin(h);
  const double fx = c.front_overhang_m, fy = -0.5 * c.width_m;
  const RoadPose p{0.61 - (ch * fx - sh * fy), m.face_y_m + 0.01 - (sh * fx + ch * fy), h};
  EXPECT_NEAR(room(c, m, p).front_m, 0.01 * (ch - sh), 1e-9);
  // the car ahead 3 cm nearer the lane than the car behind (its own mapped face): inside it,
  // while the car behind's clearance is unchanged
  const double rear = room(c, m, p).rear_m;
  m.front_face_y_m = m.face_y_m + 0.03;
  EXPECT_LT(room(c, m, p).front_m, 0.0);
  EXPECT_DOUBLE_EQ(room(c, m, p).rear_m, rear);
}

TEST(ParkingRoom, TurnsAYawedNeighboursCornerWithItsFace) {
  // the car's right side 4 mm above the car ahead's corner height, its nose 0.1 m past that
  // corner: clear by 4 mm over a flat face; inside a face rising 6 cm per metre ahead (a car
  // yawed nose towards the lane); still 4 mm at the corner over a face falling away
  const ParkingConfig c = config();
  SlotMap m = slot_of(0.6);
  const RoadPose p{0.7 - c.front_overhang_m, m.face_y_m + 0.004 + 0.5 * c.width_m, 0.0};
  EXPECT_NEAR(room(c, m, p).front_m, 0.004, 1e-9);
  m.front_slope = 0.06;
  EXPECT_LT(room(c, m, p).front_m, 0.0);
  m.front_slope = -0.06;
  EXPECT_NEAR(room(c, m, p).front_m, 0.004, 2e-4);
}

// ---------------------------------------------------------------------------------------------
// The sequence on a kinematic car: bicycle model with a first-order speed and steering lag,
// range sensors cast against box-shaped parked cars.
// ---------------------------------------------------------------------------------------------

struct SequenceRun {
  std::vector<std::string> events;
  ParkingPhase final_phase = ParkingPhase::Idle;
  double min_clearance = 1e9;         // while the sequence steers
  double max_speed_planning = 0.0;    // |speed| while it plans after the car has stopped
  bool planning_stood = false;
  bool parked_seen = false;
  double parked_x = 0, parked_y = 0, parked_yaw = 0;
  bool collided = false;
  bool done = false;
  bool declined = false;
  int direction_changes = 0;
};

// lane keeping of the test: a proportional steer back to y = 0 while the sequence does not steer
SequenceRun run_sequence(KinematicWorld& w, double duration_s,
                         const std::function<void(KinematicWorld&, ParkingPhase)>& hook = {}) {
  ParkingSequence seq(w.c);
  SequenceRun r;
  const double dt = 0.002;
  for (int k = 0; w.t < duration_s; ++k) {
    if (k % 2 == 0) seq.on_imu({.stamp_s = w.t, .heading_rad = w.yaw});
    if (k % 5 == 0) seq.on_encoder({.stamp_s = w.t, .distance_m = w.dist, .speed_mps = w.v});
    if (k % 10 == 0) {
      seq.on_range(w.range(0, w.c.front_sensor_x_m, 0.0, 0.0));
      seq.on_range(w.range(1, w.c.rear_sensor_x_m, 0.0, M_PI));
      RangeSample side = w.range(3, w.c.side_sensor_x_m, -0.095, -M_PI / 2);
      const double sx = w.x + w.c.side_sensor_x_m * std::cos(w.yaw);
      if (sx >= w.side_no_echo_from && sx < w.side_no_echo_to) side = {.stamp_s = w.t, .sensor = 3, .range_m = 8.191, .valid = false};
      if (sx >= w.side_held_from && sx < w.side_held_to) side = {.stamp_s = w.t, .sensor = 3, .range_m = w.side_held_m, .valid = true};
      seq.on_range(side);
    }
    if (k == 50) seq.request_parking(0.5, w.t);
    Command cmd{std::clamp(-2.0 * w.y - 1.0 * w.yaw, -0.4, 0.4), 0.3};
    if (k % 10 == 0) {
      const bool owns = seq.step(w.t, {.valid = true, .theta_rad = w.yaw, .offset_m = w.y});
      for (const auto& e : seq.take_events()) {
        if (std::getenv("PARKING_TRACE"))
          std::printf("%.2f %s (%s)  x %.3f y %.3f yaw %.1f\n", w.t, e.what.c_str(), e.cause.c_str(), w.x, w.y, w.yaw * 57.3);
        EXPECT_EQ(e.source, "parking");
        r.events.push_back(e.what);
        if (e.what == "done") r.done = true;
        if (e.what == "phase:declined") r.declined = true;
      }
      if (seq.phase() == ParkingPhase::Parked && !r.parked_seen) {
        r.parked_seen = true;
        r.parked_x = w.x;
        r.parked_y = w.y;
        r.parked_yaw = w.yaw;
      }
      if (hook) hook(w, seq.phase());
      if (seq.phase() == ParkingPhase::Plan && seq.command().speed_mps == 0.0 && std::abs(w.v) < 0.004)
        r.planning_stood = true;
      if (seq.phase() == ParkingPhase::Plan && r.planning_stood) r.max_speed_planning = std::max(r.max_speed_planning, std::abs(w.v));
      if (owns) {
        cmd.speed_mps = seq.command().speed_mps;
        if (seq.steers()) cmd.steer_rad = seq.command().steer_rad;
      }
      w.last = cmd;
    }
    w.physics(w.last, dt);
    r.collided = r.collided || w.collides();
    if (k % 10 == 0 && seq.steers()) r.min_clearance = std::min(r.min_clearance, w.clearance());
  }
  r.final_phase = seq.phase();
  r.direction_changes = seq.direction_changes();
  return r;
}


TEST(ParkingSequence, ParksCentredInA1p5CarLengthGapAndLeavesWithoutTouching) {
  // cars behind and ahead of a 0.60 m gap (1.5 car lengths) on the right, 0.37 m from the lane
  KinematicWorld w;
  w.cars = row({0.6, 1.6, 2.3});
  const SequenceRun r = run_sequence(w, 40.0);
  ASSERT_TRUE(r.parked_seen);
  EXPECT_NEAR(r.parked_x + 0.13, 1.3, 0.03);  // centred between the two (rear axle + half the outline offset)
  EXPECT_NEAR(r.parked_y, -0.37, 0.03);
  EXPECT_LT(std::abs(r.parked_yaw), 5.0 * M_PI / 180.0);
  EXPECT_FALSE(r.collided);
  EXPECT_TRUE(r.done);
  EXPECT_GE(r.direction_changes, 3);  // in: forward -> reverse -> forward..., out: reverse -> forward
  EXPECT_NEAR(w.y, 0.0, 0.06);        // back in the lane
}

TEST(ParkingSequence, ParksWithTheTwoArcsAloneInALongGap) {
  KinematicWorld w;
  w.cars = row({0.6, 1.8});
  const SequenceRun r = run_sequence(w, 40.0);
  ASSERT_TRUE(r.parked_seen);
  EXPECT_NEAR(r.parked_y, -0.37, 0.03);
  EXPECT_FALSE(r.collided);
  EXPECT_TRUE(r.done);
}

TEST(ParkingSequence, DeclinesWhenNoGapFitsAndDrivesOn) {
  KinematicWorld w;
  w.cars = row({0.5, 1.2, 1.9, 2.6, 3.3, 4.0});  // 0.30 m between cars
  const SequenceRun r = run_sequence(w, 25.0);
  EXPECT_FALSE(r.parked_seen);
  EXPECT_TRUE(r.declined);
  EXPECT_FALSE(r.collided);
  EXPECT_GT(w.x, 4.5);
}

bool has(const SequenceRun& r, const std::string& what) {
  return std::find(r.events.begin(), r.events.end(), what) != r.events.end();
}

// a box in the driving lane ahead (bfmc_course's obstacle after a phantom parking sign): the
// search, which drives in the lane, stops short of it and declines, so that lane keeping's
// obstacle handling (stop at obstacle_stop_m, overtake) takes over instead of driving into it
TEST(ParkingSequence, DeclinesShortOfABoxInTheLaneInsteadOfDrivingIntoIt) {
  KinematicWorld w;
  w.cars = row({0.5, 1.2, 1.9, 2.6, 3.3, 4.0});  // no gap fits
  w.cars.push_back({.x = 2.2, .y = 0.0, .yaw = 0.0, .l = 0.3, .w = 0.15});
  double front_gap_at_decline = -1.0;
  bool searching_touched = false;
  const SequenceRun r = run_sequence(w, 15.0, [&](KinematicWorld& k, ParkingPhase phase) {
    if (phase == ParkingPhase::Search) searching_touched = searching_touched || k.collides();
    if (phase != ParkingPhase::Search && front_gap_at_decline < 0.0 && k.t > 0.2)
      front_gap_at_decline = (2.2 - 0.15) - (k.x + k.c.front_overhang_m);
  });
  EXPECT_TRUE(has(r, "blocked"));
  EXPECT_TRUE(r.declined);
  EXPECT_FALSE(r.parked_seen);
  EXPECT_FALSE(searching_touched);
  EXPECT_GT(front_gap_at_decline, 0.25) << "front bumper to the box when the search ended";
  EXPECT_LT(front_gap_at_decline, 0.45);
  // a search with the check off drives on into it (what the check prevents)
  KinematicWorld off;
  off.c.search_block_m = 0.0;
  off.cars = w.cars;
  bool off_touched = false;
  run_sequence(off, 15.0, [&](KinematicWorld& k, ParkingPhase phase) {
    if (phase == ParkingPhase::Search) off_touched = off_touched || k.collides();
  });
  EXPECT_TRUE(off_touched);
}

TEST(ParkingSequence, ClearsACarAheadNearerTheLaneAndYawedWithItsMappedCorner) {
  // last session's sweep: 6 runs touched the car ahead while reversing in, a car 1.5-3 cm nearer
  // the lane than the one behind, yawed: the plan's single face (the median depth) and its
  // x-only room missed its corner. Here the car ahead sits 3 cm nearer the lane, yawed 3.4 deg
  // nose towards the curb (its rear-left corner nearer still), 0.60 m behind it
  KinematicWorld w;
  w.cars = row({0.6, 1.6, 2.3});
  w.cars[1].y += 0.03;
  w.cars[1].yaw = -3.4 * M_PI / 180.0;
  const SequenceRun r = run_sequence(w, 45.0);
  ASSERT_TRUE(r.parked_seen);
  EXPECT_NEAR(r.parked_y, -0.37, 0.03);
  EXPECT_FALSE(r.collided);
  EXPECT_GT(r.min_clearance, 0.01);
  EXPECT_TRUE(r.done);
  EXPECT_TRUE(has(r, "plan"));
}

TEST(ParkingSequence, PlansStandingStillOverSeveralTicks) {
  // the 637-candidate entry search at plan_budget model evaluations a tick, the car at rest
  KinematicWorld w;
  w.c.plan_budget = 40;  // evaluations a tick: ~350 ticks
  w.cars = row({0.6, 1.6, 2.3});
  const SequenceRun r = run_sequence(w, 40.0);
  ASSERT_TRUE(r.planning_stood);
  EXPECT_LT(r.max_speed_planning, 0.004);
  EXPECT_TRUE(has(r, "phase:plan"));
  EXPECT_TRUE(r.parked_seen);
  EXPECT_TRUE(r.done);
}

TEST(ParkingPlanner, GivesTheSameAnswerSpreadOverTicksWhateverTheBudget) {
  // a candidate's rollout pauses mid-move when a tick's evaluations are spent and resumes on the
  // next: the answer does not depend on where the ticks cut it, and no tick spends more than
  // its budget (the per-tick bound of ARCHITECTURE.md's 50 us)
  const ParkingConfig c = config();
  for (const SlotMap& m : {slot_of(0.6), sweep_like_slots()[3], sweep_like_slots()[7]}) {
    const ParkPlan once = plan_parking(c, m, 0.0, 0.2);
    ASSERT_TRUE(once.ok);
    EXPECT_GE(once.start_x_m, 0.2);  // never behind where the car stands
    EXPECT_GE(once.min_clearance_m, c.plan_margin_m - 0.005);
    for (const long budget : {1L, 7L, 64L, 1000L}) {
      ParkPlanner p;
      p.begin(c, m, 0.0, 0.2);
      long ticks = 0, spent = 0;
      for (bool done = false; !done; ++ticks) {
        done = p.step(budget);
        EXPECT_LE(p.evaluations() - spent, budget);
        spent = p.evaluations();
        ASSERT_LT(ticks, 1000000);
      }
      EXPECT_EQ(p.result().start_x_m, once.start_x_m) << budget;
      EXPECT_EQ(p.result().first_arc_bias_m, once.first_arc_bias_m) << budget;
      EXPECT_EQ(p.result().moves, once.moves) << budget;
      EXPECT_EQ(p.result().min_clearance_m, once.min_clearance_m) << budget;
      EXPECT_GE(ticks, (spent + budget - 1) / budget);
    }
  }
}

TEST(ParkingSequence, DoesNotTakeAGapMadeByASideSensorStuckAtNoEcho) {
  // issue 16: a full row (BFMC bays, 0.365 m between cars) and the side sensor stuck at "no
  // echo" for a car length (0.40 m) from 0.2 m into the space before the second car: the map
  // shows 0.6 m of free roadside (a gap) and the second car's last 0.165 m as the "car ahead".
  // The stack names the gap suspect and searches on (then declines: no other gap), no contact.
  // With the check off (short_car_m 0) the phantom gap is taken: the check is what saves it
  KinematicWorld w;
  w.cars = row({0.5, 1.265, 2.03, 2.795, 3.56});
  w.side_no_echo_from = 1.1;
  w.side_no_echo_to = 1.5;
  const SequenceRun r = run_sequence(w, 25.0);
  EXPECT_TRUE(has(r, "gap_suspect"));
  EXPECT_FALSE(has(r, "gap"));
  EXPECT_FALSE(r.parked_seen);
  EXPECT_TRUE(r.declined);
  EXPECT_FALSE(r.collided);

  KinematicWorld off;
  off.c.short_car_m = 0.0;
  off.cars = w.cars;
  off.side_no_echo_from = 1.1;
  off.side_no_echo_to = 1.5;
  const SequenceRun taken = run_sequence(off, 25.0);
  EXPECT_FALSE(has(taken, "gap_suspect"));
  EXPECT_TRUE(has(taken, "gap"));

  // a real gap (the second car absent) reads no echo throughout too, but its car ahead is a
  // whole car: taken, parked
  KinematicWorld real;
  real.cars = row({0.5, 2.03, 2.795, 3.56});
  const SequenceRun parked = run_sequence(real, 40.0);
  EXPECT_FALSE(has(parked, "gap_suspect"));
  EXPECT_TRUE(parked.parked_seen);
  EXPECT_FALSE(parked.collided);
}

TEST(ParkingSequence, DoesNotTakeAGapMadeByASideSensorStuckOnOneFarEcho) {
  // the other stuck case: a spike of 1.2 m held, noise-free, across the whole second car: the
  // map is free from the first car to the third (1.17 m) with whole cars either side, so the
  // short-car check cannot see it, but no real sensor repeats one reading to the last bit
  KinematicWorld w;
  w.cars = row({0.5, 1.265, 2.03, 2.795, 3.56});
  w.side_held_m = 1.2;
  w.side_held_from = 1.0;
  w.side_held_to = 1.75;
  const SequenceRun r = run_sequence(w, 25.0);
  EXPECT_TRUE(has(r, "gap_suspect"));
  EXPECT_FALSE(has(r, "gap"));
  EXPECT_FALSE(r.parked_seen);
  EXPECT_TRUE(r.declined);
  EXPECT_FALSE(r.collided);
}

TEST(ParkingSequence, LeavesWithMoreMovesWhenTheCarAheadHasMovedUp) {
  // last session's exit livelock: the direct exit planned with half the margin the tracker stops
  // at, so each try ended at once and was tried again. Here the car ahead moves up to 4 cm from
  // the parked car's bumper while it waits: no direct exit; back and forth at full lock, out
  KinematicWorld w;
  w.cars = row({0.6, 1.6, 2.3});
  bool moved = false;
  const SequenceRun r = run_sequence(w, 60.0, [&](KinematicWorld& world, ParkingPhase ph) {
    if (ph == ParkingPhase::Parked && !moved) {
      moved = true;
      const double bumper = world.x + world.c.front_overhang_m * std::cos(world.yaw);
      world.cars[1].x = bumper + 0.04 + 0.20;
    }
  });
  ASSERT_TRUE(moved);
  EXPECT_FALSE(r.collided);
  EXPECT_TRUE(has(r, "phase:shuffle_out"));
  EXPECT_FALSE(has(r, "exit_failed"));
  EXPECT_TRUE(r.done);
  EXPECT_NEAR(w.y, 0.0, 0.06);  // back in the lane
}

TEST(ParkingSequence, GivesUpWithAnEventWhenBoxedInInsteadOfLooping) {
  // both neighbours moved up to 3 cm of the bumpers while it waits: no way out; within
  // max_moves it stops trying, says so and stands (no contact, no endless retry)
  KinematicWorld w;
  w.cars = row({0.6, 1.6, 2.3});
  bool moved = false;
  const SequenceRun r = run_sequence(w, 60.0, [&](KinematicWorld& world, ParkingPhase ph) {
    if (ph == ParkingPhase::Parked && !moved) {
      moved = true;
      const double front = world.x + world.c.front_overhang_m, rear = world.x - world.c.rear_overhang_m;
      world.cars[1].x = front + 0.03 + 0.20;
      world.cars[0].x = rear - 0.03 - 0.20;
    }
  });
  ASSERT_TRUE(moved);
  EXPECT_FALSE(r.collided);
  EXPECT_TRUE(has(r, "exit_failed"));
  EXPECT_EQ(r.final_phase, ParkingPhase::Failed);
  EXPECT_FALSE(r.done);
}

}  // namespace
}  // namespace auriga::stack
