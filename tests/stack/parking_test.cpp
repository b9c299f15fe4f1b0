// Parking in the stack (issue 14): the roadside mapper on synthetic range sequences, the gap
// finder's edge cases, the planner, and the whole sequence on a kinematic car with ray-cast
// range sensors (the simulator's closed loop is in tests/sim/parking_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "auriga/stack/parking.hpp"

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

SlotMap slot_of(double gap_m) {
  SlotMap m;
  m.rear_x_m = 0.0;
  m.front_x_m = gap_m;
  m.target_y_m = -0.37;
  m.face_y_m = -0.37 + 0.10;
  m.target_x_m = 0.5 * gap_m - 0.13;
  return m;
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
  EXPECT_GT(room(c, m, {0.3, 0.0, 0.0}).rear_m, 1e8);  // in the lane: clear of the neighbours' depth
  const Room in = room(c, m, {0.1, -0.37, 0.0});
  EXPECT_NEAR(in.rear_m, 0.1 - c.rear_overhang_m, 1e-9);
  EXPECT_NEAR(in.front_m, 0.6 - 0.1 - c.front_overhang_m, 1e-9);
  EXPECT_LT(room(c, m, {-0.05, -0.37, 0.0}).rear_m, 0.0);
}

// ---------------------------------------------------------------------------------------------
// The sequence on a kinematic car: bicycle model with a first-order speed and steering lag,
// range sensors cast against box-shaped parked cars.
// ---------------------------------------------------------------------------------------------

struct Box {
  double x, y, yaw, l, w;
};

struct KinematicWorld {
  ParkingConfig c = config();
  double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0, steer = 0.0, dist = 0.0, t = 0.0;
  std::vector<Box> cars;
  std::mt19937_64 rng{7};
  Command last;

  // distance along the ray to the nearest box side, if within 4 m
  std::optional<double> cast(double ox, double oy, double a) const {
    std::optional<double> best;
    const double dx = std::cos(a), dy = std::sin(a);
    for (const Box& b : cars) {
      const double cb = std::cos(b.yaw), sb = std::sin(b.yaw);
      const double px = cb * (ox - b.x) + sb * (oy - b.y), py = -sb * (ox - b.x) + cb * (oy - b.y);
      const double qx = cb * dx + sb * dy, qy = -sb * dx + cb * dy;
      double t0 = -1e9, t1 = 1e9;
      auto slab = [&](double p, double q, double h) {
        if (std::abs(q) < 1e-12) {
          if (std::abs(p) > h) t0 = 1e9;
          return;
        }
        double a1 = (-h - p) / q, a2 = (h - p) / q;
        if (a1 > a2) std::swap(a1, a2);
        t0 = std::max(t0, a1);
        t1 = std::min(t1, a2);
      };
      slab(px, qx, 0.5 * b.l);
      slab(py, qy, 0.5 * b.w);
      if (t0 <= t1 && t0 > 0.0 && t0 < 4.0 && (!best || t0 < *best)) best = t0;
    }
    return best;
  }
  RangeSample range(int sensor, double mx, double my, double myaw) {
    std::optional<double> best;
    for (int i = 0; i < 5; ++i) {
      const double a = yaw + myaw - 0.5 * c.side_fov_rad + c.side_fov_rad * i / 4.0;
      const auto d = cast(x + std::cos(yaw) * mx - std::sin(yaw) * my, y + std::sin(yaw) * mx + std::cos(yaw) * my, a);
      if (d && (!best || *d < *best)) best = d;
    }
    std::normal_distribution<double> n(0.0, 0.003);
    RangeSample s{.stamp_s = t, .sensor = sensor, .range_m = best ? *best + n(rng) : 8.191, .valid = bool(best)};
    return s;
  }
  bool collides() const {
    // car outline corners inside a box, or a box corner inside the car
    const double xs[2] = {-c.rear_overhang_m, c.front_overhang_m}, ys[2] = {-0.095, 0.095};
    for (const Box& b : cars) {
      const double cb = std::cos(b.yaw), sb = std::sin(b.yaw);
      for (double u : xs)
        for (double w : ys) {
          const double px = x + std::cos(yaw) * u - std::sin(yaw) * w - b.x, py = y + std::sin(yaw) * u + std::cos(yaw) * w - b.y;
          if (std::abs(cb * px + sb * py) < 0.5 * b.l && std::abs(-sb * px + cb * py) < 0.5 * b.w) return true;
        }
      for (double su : {-0.5, 0.5})
        for (double sw : {-0.5, 0.5}) {
          const double px = b.x + cb * su * b.l - sb * sw * b.w - x, py = b.y + sb * su * b.l + cb * sw * b.w - y;
          const double u = std::cos(yaw) * px + std::sin(yaw) * py, w = -std::sin(yaw) * px + std::cos(yaw) * py;
          if (u > xs[0] && u < xs[1] && std::abs(w) < 0.095) return true;
        }
    }
    return false;
  }
  void physics(const Command& cmd, double dt) {
    steer += std::clamp(cmd.steer_rad - steer, -10.0 * dt, 10.0 * dt);
    v += (cmd.speed_mps - v) * (1.0 - std::exp(-dt / 0.08));
    const double ds = v * dt;
    yaw += ds * std::tan(steer) / c.wheelbase_m;
    x += ds * std::cos(yaw);
    y += ds * std::sin(yaw);
    dist += ds;
    t += dt;
  }
};

struct SequenceRun {
  bool parked_seen = false;
  double parked_x = 0, parked_y = 0, parked_yaw = 0;
  bool collided = false;
  bool done = false;
  bool declined = false;
  int direction_changes = 0;
};

// lane keeping of the test: a proportional steer back to y = 0 while the sequence does not steer
SequenceRun run_sequence(KinematicWorld& w, double duration_s) {
  ParkingSequence seq(w.c);
  SequenceRun r;
  const double dt = 0.002;
  for (int k = 0; w.t < duration_s; ++k) {
    if (k % 2 == 0) seq.on_imu({.stamp_s = w.t, .heading_rad = w.yaw});
    if (k % 5 == 0) seq.on_encoder({.stamp_s = w.t, .distance_m = w.dist, .speed_mps = w.v});
    if (k % 10 == 0) {
      seq.on_range(w.range(0, w.c.front_sensor_x_m, 0.0, 0.0));
      seq.on_range(w.range(1, w.c.rear_sensor_x_m, 0.0, M_PI));
      seq.on_range(w.range(3, w.c.side_sensor_x_m, -0.095, -M_PI / 2));
    }
    if (k == 50) seq.request_parking(0.5, w.t);
    Command cmd{std::clamp(-2.0 * w.y - 1.0 * w.yaw, -0.4, 0.4), 0.3};
    if (k % 10 == 0) {
      const bool owns = seq.step(w.t, {.valid = true, .theta_rad = w.yaw, .offset_m = w.y});
      for (const auto& e : seq.take_events()) {
        if (std::getenv("PARKING_TRACE"))
          std::printf("%.2f %s (%s)  x %.3f y %.3f yaw %.1f\n", w.t, e.what.c_str(), e.cause.c_str(), w.x, w.y, w.yaw * 57.3);
        EXPECT_EQ(e.source, "parking");
        if (e.what == "done") r.done = true;
        if (e.what == "phase:declined") r.declined = true;
      }
      if (seq.phase() == ParkingPhase::Parked && !r.parked_seen) {
        r.parked_seen = true;
        r.parked_x = w.x;
        r.parked_y = w.y;
        r.parked_yaw = w.yaw;
      }
      if (owns) {
        cmd.speed_mps = seq.command().speed_mps;
        if (seq.steers()) cmd.steer_rad = seq.command().steer_rad;
      }
      w.last = cmd;
    }
    w.physics(w.last, dt);
    r.collided = r.collided || w.collides();
  }
  r.direction_changes = seq.direction_changes();
  return r;
}

std::vector<Box> row(std::initializer_list<double> rear_ends) {
  std::vector<Box> v;
  for (double a : rear_ends) v.push_back({a + 0.20, -0.37, 0.0, 0.40, 0.19});
  return v;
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

}  // namespace
}  // namespace auriga::stack
