// The behaviour layer's transitions on synthetic observation sequences: a point car drives along
// a line (its speed follows the wanted speed with a 0.1 s lag), signs stand at given places
// beside it and are "seen" at 10 Hz between 1.5 m and 0.3 m from the camera, the front ToF reads
// the distance to whatever stands in the lane.
#include "auriga/stack/behaviour.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace auriga::stack {
namespace {

struct SignAt {
  SignClass cls;
  double at_m;                                   // odometry of the sign's place
  std::function<SignClass(double)> colour = {};  // lights: the class at time t
  double distance_bias_m = 0.0;                  // added to the observed distance
};

struct Row {
  double t, odo, speed, wanted;
  BehaviourState state;
};

class Drive {
 public:
  explicit Drive(BehaviourConfig c = {}) : config(enabled(c)), b(config) {}
  static BehaviourConfig enabled(BehaviourConfig c) {
    c.enabled = true;
    return c;
  }
  BehaviourConfig config;
  Behaviour b;
  std::vector<SignAt> signs;
  std::function<std::optional<double>(double t, double front_odo)> tof = [](double, double) { return std::nullopt; };
  std::function<std::optional<double>(double odo)> stop_line;  // distance from the camera, when seen
  // the camera's obstacle cue at 30 Hz: the object's foot ahead of the camera, when seen
  std::function<std::optional<double>(double t, double odo)> camera;
  bool parking_available = false, parking_active = false;
  double cruise = 0.5;
  double t = 0.0, odo = 0.0, speed = 0.0;
  std::vector<Row> rows;
  std::vector<StackEvent> events;
  int parking_requests = 0;
  double parking_distance = 0.0;

  void run(double seconds) {
    const double dt = 0.01;
    const int n = static_cast<int>(std::lround(seconds / dt));
    for (int i = 0; i < n; ++i) {
      t += dt;
      // the camera frame at 10 Hz
      if (std::lround(t * 100) % 10 == 0) {
        std::vector<SignObservation> obs;
        for (const auto& s : signs) {
          const double z = s.at_m - odo;
          if (z < 0.3 || z > 1.5) continue;
          SignObservation o;
          o.stamp_s = t;
          o.class_id = static_cast<int>(s.colour ? s.colour(t) : s.cls);
          o.has_distance = true;
          o.lateral_m = -0.23;
          o.distance_m = std::hypot(z + s.distance_bias_m, o.lateral_m);
          obs.push_back(o);
        }
        b.on_signs(obs, odo);
        if (stop_line) {
          if (auto d = stop_line(odo)) b.on_stop_line(t, *d, odo);
        }
      }
      if (camera && std::lround(t * 100) % 3 == 0) {
        const auto c = camera(t, odo);
        b.on_camera_obstacle(t, c.has_value(), c.value_or(0.0), odo);
      }
      BehaviourInput in;
      in.t_s = t;
      in.odometry_m = odo;
      in.speed_mps = speed;
      in.cruise_speed_mps = cruise;
      if (auto r = tof(t, odo + config.front_from_camera_m)) {
        in.front_range_valid = true;
        in.front_range_m = *r;
      }
      in.parking_available = parking_available;
      in.parking_active = parking_active;
      const BehaviourOutput& out = b.step(in);
      for (const auto& e : out.events) events.push_back(e);
      if (out.request_parking) {
        parking_active = true;  // the parking sequence starts at once
        ++parking_requests;
        parking_distance = out.parking_sign_distance_m;
      }
      // the car: first-order speed lag of 0.1 s
      speed += (out.speed_mps - speed) * (dt / 0.1);
      if (out.speed_mps == 0.0 && speed < 0.01) speed = 0.0;
      odo += speed * dt;
      rows.push_back({t, odo, speed, out.speed_mps, out.state});
    }
  }
  // runs until the state is `s` (at most `max_s`)
  void run_until(BehaviourState s, double max_s) {
    for (double left = max_s; left > 0 && b.state() != s; left -= 0.01) run(0.01);
  }
  double front() const { return odo + config.front_from_camera_m; }
  bool has_event(const std::string& kind, const std::string& cause_part = "") const {
    return std::any_of(events.begin(), events.end(), [&](const StackEvent& e) {
      return e.what == kind && e.cause.find(cause_part) != std::string::npos;
    });
  }
  double time_in(BehaviourState s) const {
    return 0.01 * static_cast<double>(std::count_if(rows.begin(), rows.end(), [&](const Row& r) { return r.state == s; }));
  }
  // longest time the car stood still
  double longest_stand() const {
    double best = 0.0, cur = 0.0;
    for (const auto& r : rows) {
      cur = r.speed < 0.005 ? cur + 0.01 : 0.0;
      best = std::max(best, cur);
    }
    return best;
  }
};

// the sign stands at the line: the front must stop 5..25 cm before it, stand >= 3 s and go on
TEST(Behaviour, StopSignStopsBeforeTheLineStandsThreeSecondsAndGoes) {
  Drive d;
  d.signs = {{SignClass::Stop, 2.0}};
  d.run_until(BehaviourState::StopHold, 10.0);
  EXPECT_EQ(d.b.state(), BehaviourState::StopHold);
  const double gap = 2.0 - d.front();
  EXPECT_GE(gap, 0.05);
  EXPECT_LE(gap, 0.25);
  EXPECT_NEAR(gap, d.config.stop_gap_m, 0.02);
  d.run(3.4);
  EXPECT_EQ(d.b.state(), BehaviourState::StopHold);
  d.run(3.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);
  EXPECT_GE(d.longest_stand(), 3.0);
  EXPECT_TRUE(d.has_event("stop", "stop sign"));
  EXPECT_TRUE(d.has_event("stand", "at the stop line"));
  EXPECT_TRUE(d.has_event("go", "stood"));
  EXPECT_GT(d.front(), 2.5);  // drove on past the line
}

// a lone false detection must not stop the car
TEST(Behaviour, SingleStopDetectionDoesNotAct) {
  Drive d;
  d.run(0.5);
  d.b.on_signs({SignObservation{.stamp_s = 0.5, .class_id = 0, .has_distance = true, .distance_m = 1.0}}, d.odo);
  d.run(4.0);
  EXPECT_EQ(d.time_in(BehaviourState::StopApproach), 0.0);
  EXPECT_TRUE(d.events.empty());
}

// the sign's distance reads 20 cm long; the stop line in the bird's-eye view puts the stop right
TEST(Behaviour, StopLineInTheBirdsEyeViewCorrectsTheSignDistance) {
  Drive biased;
  biased.signs = {{SignClass::Stop, 2.0, {}, 0.20}};
  biased.run_until(BehaviourState::StopHold, 10.0);
  // without the line the car stops about 20 cm late
  EXPECT_NEAR(2.0 - biased.front(), biased.config.stop_gap_m - 0.20, 0.03);

  Drive d;
  d.signs = {{SignClass::Stop, 2.0, {}, 0.20}};
  // the line is seen 0.30..1.50 m ahead of the camera
  d.stop_line = [](double odo) -> std::optional<double> {
    const double z = 2.0 - odo;
    if (z < 0.30 || z > 1.5) return std::nullopt;
    return z;
  };
  d.run_until(BehaviourState::StopHold, 10.0);
  EXPECT_EQ(d.b.state(), BehaviourState::StopHold);
  EXPECT_NEAR(2.0 - d.front(), d.config.stop_gap_m, 0.02);
}

// why: one false band in one frame must not stop the car short of the real line
TEST(Behaviour, ALoneStopLineSightingDoesNotMoveTheStop) {
  Drive d;
  d.signs = {{SignClass::Stop, 2.0}};
  // a single frame shows a "line" 0.6 m before the real one (a shadow edge, say)
  bool shown = false;
  d.stop_line = [&](double odo) -> std::optional<double> {
    const double z = 1.4 - odo;
    if (shown || z > 1.2 || z < 0.3) return std::nullopt;
    shown = true;
    return z;
  };
  d.run_until(BehaviourState::StopHold, 10.0);
  EXPECT_TRUE(shown);
  EXPECT_NEAR(2.0 - d.front(), d.config.stop_gap_m, 0.03);
  EXPECT_FALSE(d.has_event("record", "stop line in the bird's-eye view"));
}

// why: the coloured-lighting run missed the crosswalk sign; the zebra itself is the second cue
TEST(Behaviour, ZebraMarkingsAloneMakeACrosswalkZone) {
  Drive d;  // no sign at all
  const double near_edge = 2.5;
  std::vector<double> wanted_on_stripes;
  for (int i = 0; i < 1400; ++i) {
    // the zebra is seen 0.30..1.30 m ahead of the camera at the camera rate of the harness (10 Hz)
    const double z = near_edge - d.odo;
    if (std::lround(d.t * 100) % 10 == 9 && z > 0.3 && z < 1.3) d.b.on_crosswalk_marks(d.t, z, d.odo);
    d.run(0.01);
    if (d.front() >= near_edge && d.front() - 0.4 <= near_edge + 0.35) wanted_on_stripes.push_back(d.rows.back().wanted);
  }
  EXPECT_TRUE(d.has_event("slow", "crosswalk markings"));
  ASSERT_FALSE(wanted_on_stripes.empty());
  for (double v : wanted_on_stripes) EXPECT_LE(v, d.config.crosswalk_speed_mps + 1e-12);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);  // the zone ended behind the stripes
  EXPECT_TRUE(d.has_event("go", "crosswalk zone left"));
}

TEST(Behaviour, RedLightStopsAndGreenLetsGo) {
  Drive d;
  // red until 6 s, then green
  d.signs = {{SignClass::TrafficLightRed, 2.0,
              [](double t) { return t < 6.0 ? SignClass::TrafficLightRed : SignClass::TrafficLightGreen; }}};
  d.run(5.5);
  EXPECT_EQ(d.b.state(), BehaviourState::LightStop);
  EXPECT_NEAR(2.0 - d.front(), d.config.light_stop_gap_m, 0.02);
  EXPECT_EQ(d.speed, 0.0);
  d.run(2.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);
  EXPECT_TRUE(d.has_event("stop", "traffic_light_red"));
  EXPECT_TRUE(d.has_event("go", "green light"));
  d.run(3.0);
  EXPECT_GT(d.front(), 2.5);
}

TEST(Behaviour, YellowLightStopsToo) {
  Drive d;
  d.signs = {{SignClass::TrafficLightYellow, 2.0}};
  d.run(6.0);
  EXPECT_EQ(d.b.state(), BehaviourState::LightStop);
  EXPECT_LT(d.front(), 2.0);
}

TEST(Behaviour, GreenLightDoesNotSlowTheCar) {
  Drive d;
  d.signs = {{SignClass::TrafficLightGreen, 2.0}};
  d.run(8.0);
  EXPECT_EQ(d.time_in(BehaviourState::LightStop), 0.0);
  EXPECT_GT(d.front(), 3.0);
}

// a light turning red while the car is already past its stop point is driven through
TEST(Behaviour, LightTurningRedPastTheStopPointIsDrivenThrough) {
  Drive d;
  d.signs = {{SignClass::TrafficLightGreen, 2.0,
              [](double t) { return t < 2.9 ? SignClass::TrafficLightGreen : SignClass::TrafficLightRed; }}};
  d.run(8.0);
  EXPECT_EQ(d.time_in(BehaviourState::LightStop), 0.0);
  EXPECT_GT(d.front(), 3.0);
}

TEST(Behaviour, CrosswalkSlowsDownYieldsToThePedestrianAndGoesWhenClear) {
  Drive d;
  d.signs = {{SignClass::Crosswalk, 2.0}};
  // a pedestrian in front of the car, 0.3 m beyond the sign, from 2 s to 7 s
  d.tof = [](double t, double front) -> std::optional<double> {
    if (t < 2.0 || t > 7.0) return std::nullopt;
    const double r = 2.3 - front;
    return r > 0.0 && r < 4.0 ? std::optional<double>(r) : std::nullopt;
  };
  d.run(6.0);
  EXPECT_EQ(d.b.state(), BehaviourState::CrosswalkYield);
  EXPECT_GT(2.3 - d.front(), 0.0);  // stopped short of the pedestrian
  // out of the ToF's view at 7 s it still crosses the other lane: the car waits crosswalk_clear_s
  d.run(2.5);
  EXPECT_EQ(d.b.state(), BehaviourState::CrosswalkYield);
  d.run(0.6);
  EXPECT_EQ(d.b.state(), BehaviourState::Crosswalk);
  EXPECT_TRUE(d.has_event("slow", "crosswalk sign"));
  EXPECT_TRUE(d.has_event("yield", "front ToF"));
  EXPECT_TRUE(d.has_event("go", "clear"));
  // inside the zone the wanted speed is the crosswalk speed
  for (const auto& r : d.rows)
    if (r.state == BehaviourState::Crosswalk) {
      EXPECT_LE(r.wanted, d.config.crosswalk_speed_mps + 1e-12);
    }
  d.run(8.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);
  EXPECT_TRUE(d.has_event("go", "crosswalk zone left"));
}

TEST(Behaviour, ObstacleAheadStopsAndWaitsUntilItIsGone) {
  Drive d;
  // a stopped car 2.5 m ahead of the start, there until 9 s
  d.tof = [](double t, double front) -> std::optional<double> {
    if (t > 9.0) return std::nullopt;
    const double r = 2.5 - front;
    return r > 0.0 && r < 4.0 ? std::optional<double>(r) : std::nullopt;
  };
  d.run(8.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Obstacle);
  EXPECT_EQ(d.speed, 0.0);
  const double gap = 2.5 - d.front();
  EXPECT_GT(gap, 0.2);
  EXPECT_LT(gap, d.config.obstacle_stop_m);
  d.run(3.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);
  EXPECT_TRUE(d.has_event("stop", "obstacle"));
  EXPECT_TRUE(d.has_event("go", "clear"));
}

// the camera sees a pedestrian standing in the lane off the ToF's beam: it yields on the camera
TEST(Behaviour, CameraObstacleCueYieldsAtTheCrosswalkWithoutTheToF) {
  Drive d;
  d.signs = {{SignClass::Crosswalk, 2.0}};
  // the doll's foot 2.3 m along the path from 2 s to 7 s; the camera sees it up to 1.2 m ahead
  d.camera = [](double t, double odo) -> std::optional<double> {
    const double z = 2.3 - odo;
    if (t < 2.0 || t > 7.0 || z < 0.25 || z > 1.2) return std::nullopt;
    return z;
  };
  d.run(6.0);
  EXPECT_EQ(d.b.state(), BehaviourState::CrosswalkYield);
  EXPECT_GT(2.3 - d.front(), 0.0);
  EXPECT_TRUE(d.has_event("yield", "crosswalk: camera"));
  d.run(3.2);  // gone at 7 s, then crosswalk_clear_s
  EXPECT_EQ(d.b.state(), BehaviourState::Crosswalk);
  EXPECT_TRUE(d.has_event("go", "front ToF and camera clear"));
}

TEST(Behaviour, CameraObstacleCueStopsBeforeAStoppedCarAndASingleFrameDoesNot) {
  {
    Drive d;
    d.camera = [](double, double odo) -> std::optional<double> {
      const double z = 2.5 - odo;
      return z > 0.25 && z < 1.2 ? std::optional<double>(z) : std::nullopt;
    };
    d.run(8.0);
    EXPECT_EQ(d.b.state(), BehaviourState::Obstacle);
    const double gap = 2.5 - d.front();
    EXPECT_GT(gap, 0.2);
    EXPECT_LT(gap, d.config.obstacle_stop_m);
    EXPECT_TRUE(d.has_event("stop", "obstacle: camera"));
  }
  {
    // one frame only (a false positive of the cue): nothing happens
    Drive d;
    d.camera = [](double t, double odo) -> std::optional<double> {
      if (std::abs(t - 3.0) > 0.015) return std::nullopt;
      return 2.5 - odo < 0.0 ? std::nullopt : std::optional<double>(0.3);
    };
    d.run(8.0);
    EXPECT_EQ(d.time_in(BehaviourState::Obstacle), 0.0);
    EXPECT_GT(d.speed, 0.45);
  }
}

TEST(Behaviour, HighwayEntranceRaisesTheCruiseSpeedAndTheExitRestoresIt) {
  Drive d;
  d.signs = {{SignClass::HighwayEntrance, 1.0}, {SignClass::HighwayExit, 5.0}};
  d.run(2.0);
  EXPECT_TRUE(d.has_event("highway_on"));
  EXPECT_DOUBLE_EQ(d.rows.back().wanted, d.config.highway_speed_mps);
  d.run(8.0);
  EXPECT_TRUE(d.has_event("highway_off"));
  EXPECT_DOUBLE_EQ(d.rows.back().wanted, 0.5);
  // the speed changes where the signs stand, not where they are first seen
  for (const auto& r : d.rows)
    if (r.odo + d.config.front_from_camera_m < 0.95) {
      EXPECT_DOUBLE_EQ(r.wanted, 0.5);
    }
}

TEST(Behaviour, PriorityRoundaboutOneWayAndNoEntryAreRecordedWithoutSlowing) {
  Drive d;
  d.signs = {{SignClass::Priority, 1.0}, {SignClass::Roundabout, 2.0}, {SignClass::OneWay, 3.0}, {SignClass::NoEntry, 4.0}};
  d.run(10.0);
  for (const char* n : {"priority", "roundabout", "one_way", "no_entry"}) EXPECT_TRUE(d.has_event("record", n)) << n;
  EXPECT_EQ(d.events.size(), 4u);
  for (const auto& r : d.rows) EXPECT_DOUBLE_EQ(r.wanted, 0.5);
}

TEST(Behaviour, ParkingSignHandsOverToTheParkingSequence) {
  Drive d;
  d.parking_available = true;
  d.signs = {{SignClass::Parking, 2.0}};
  d.run(3.5);
  ASSERT_EQ(d.parking_requests, 1);
  EXPECT_NEAR(d.parking_distance, d.config.parking_trigger_m, 0.02);
  EXPECT_EQ(d.b.state(), BehaviourState::Parking);
  d.run(1.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Parking);
  d.parking_active = false;
  d.run(0.1);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);
  EXPECT_EQ(d.parking_requests, 1);
}

// why: in the BFMC course 41 of 100 runs slowed down for a zebra right after leaving the bay: the
// camera, looking across the bays while the car reversed in and out, saw their lines as stripes,
// and the sightings, kept in odometry, opened a crosswalk zone once lane keeping took over
TEST(Behaviour, ZebraSightingsWhileParkingDoNotOpenACrosswalkZoneAfterIt) {
  Drive d;
  d.parking_available = true;
  d.signs = {{SignClass::Parking, 2.0}};
  d.run_until(BehaviourState::Parking, 5.0);
  ASSERT_EQ(d.b.state(), BehaviourState::Parking);
  // the manoeuvre: the sequence drives (the harness's car stands), the camera sees "stripes"
  for (int k = 0; k < 30; ++k) {
    d.b.on_crosswalk_marks(d.t, 0.9, d.odo);
    d.run(0.1);
  }
  d.parking_active = false;
  d.run(4.0);
  EXPECT_EQ(d.b.state(), BehaviourState::Cruise);
  EXPECT_FALSE(d.has_event("slow", "crosswalk markings"));
  EXPECT_GT(d.odo, 1.5);  // it drove on past where those sightings would have put a zebra
}

TEST(Behaviour, ParkingSignWithoutAParkingSequenceIsRecorded) {
  Drive d;
  d.signs = {{SignClass::Parking, 2.0}};
  d.run(6.0);
  EXPECT_EQ(d.parking_requests, 0);
  EXPECT_TRUE(d.has_event("record", "no parking sequence"));
  EXPECT_EQ(d.time_in(BehaviourState::Parking), 0.0);
}

// a stop sign announced inside a crosswalk zone: stop, then the zone's slow speed again
TEST(Behaviour, StopInsideACrosswalkZoneResumesTheCrosswalk) {
  Drive d;
  d.signs = {{SignClass::Crosswalk, 1.2}, {SignClass::Stop, 1.9}};
  d.run(8.0);
  EXPECT_TRUE(d.has_event("go", "stood"));
  bool crosswalk_after_hold = false, held = false;
  for (const auto& r : d.rows) {
    if (r.state == BehaviourState::StopHold) held = true;
    if (held && r.state == BehaviourState::Crosswalk) crosswalk_after_hold = true;
  }
  EXPECT_TRUE(crosswalk_after_hold);
}

TEST(Behaviour, SignsOfTheSameClassFarApartAreTwoSigns) {
  Drive d;
  d.signs = {{SignClass::Stop, 2.0}, {SignClass::Stop, 6.0}};
  d.run(25.0);
  const auto n = std::count_if(d.events.begin(), d.events.end(), [](const StackEvent& e) { return e.what == "stand"; });
  EXPECT_EQ(n, 2);
}

TEST(Behaviour, ConfigValidationNamesTheKey) {
  BehaviourConfig c;
  c.obstacle_slow_m = 0.2;
  c.obstacle_stop_m = 0.3;
  try {
    validate(c);
    FAIL() << "expected a rejection";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stack.behaviour.obstacle_slow_m"), std::string::npos) << e.what();
  }
  c = {};
  c.decel_mps2 = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = {};
  EXPECT_NO_THROW(validate(c));
}

TEST(Behaviour, StateNamesAreTheTimeseriesNames) {
  EXPECT_STREQ(to_string(BehaviourState::Cruise), "cruise");
  EXPECT_STREQ(to_string(BehaviourState::StopHold), "stop_hold");
  EXPECT_STREQ(to_string(BehaviourState::CrosswalkYield), "crosswalk_yield");
}

}  // namespace
}  // namespace auriga::stack
