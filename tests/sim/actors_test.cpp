// Actors (sim/src/actors.cpp): a pedestrian's schedule, bad actor input named by file:line:column
// and key, the front ToF against a stopped car and a standing pedestrian, and closed-loop runs
// that record the pedestrian, count the car's contact with it and repeat byte for byte.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "auriga/sim/actors.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "sim_fixture.hpp"

namespace auriga::sim {
namespace {

// the first straight of paper_fig8 runs 8.33 m along +x from the origin
const tracks::Road& straight_road() {
  static const tracks::Road road = tracks::preset("paper_fig8");
  return road;
}

TEST(PedestrianPath, WalksItsScheduleAndWaitsAtEachEnd) {
  PedestrianSpec p;
  p.id = 4;
  p.station_m = 3.0;
  p.from_offset_m = -0.5;
  p.to_offset_m = 0.5;
  p.schedule_s = {1.0, 10.0};
  p.speed_mps = 0.25;
  const PedestrianPath path(p, straight_road());
  EXPECT_DOUBLE_EQ(path.crossing_s(), 4.0);
  const double heading = straight_road().centerline().heading_at(3.0);
  struct Case {
    double t, offset;
    bool walking;
  };
  for (const Case c : {Case{0.0, -0.5, false}, Case{1.0, -0.5, true}, Case{3.0, 0.0, true}, Case{5.0, 0.5, false},
                       Case{9.0, 0.5, false}, Case{12.0, 0.0, true}, Case{20.0, -0.5, false}}) {
    const PedestrianState s = path.at(c.t);
    EXPECT_NEAR(s.offset_m, c.offset, 1e-12) << "t " << c.t;
    EXPECT_EQ(s.walking, c.walking) << "t " << c.t;
    const Eigen::Vector2d expect = straight_road().point_at(3.0, c.offset);
    EXPECT_NEAR(s.x_m, expect.x(), 1e-9);
    EXPECT_NEAR(s.y_m, expect.y(), 1e-9);
  }
  // facing its walk: to the road's left on the way out, to its right on the way back
  EXPECT_NEAR(path.at(2.0).yaw_rad, heading + std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(path.at(12.0).yaw_rad, heading - std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(path.at(20.0).walked_m, 2.0, 1e-12);
  // on the road (BFMC half width 0.37 m) and in the right-hand driving lane (-0.36 .. -0.01 m)
  EXPECT_FALSE(path.at(0.0).on_crosswalk);
  EXPECT_TRUE(path.at(1.8).on_crosswalk);   // offset -0.3
  EXPECT_TRUE(path.at(1.8).in_driving_lane);
  EXPECT_TRUE(path.at(3.0).on_crosswalk);   // the centre line
  EXPECT_FALSE(path.at(3.4).in_driving_lane);  // offset 0.1: the left lane
  EXPECT_FALSE(path.at(5.0).on_crosswalk);
}

// the loader names the file, line and column and the key of each broken actor rule (exit 2)
TEST(Actors, BadInputIsNamedByFileLineColumnAndKey) {
  struct Case {
    const char* yaml;
    const char* expect;
  };
  const Case cases[] = {
      {"actors:\n  pedestrians:\n    - id: 5\n      station_m: 2\n      schedule_s: [1.0, 9.0, 8.0]\n",
       "<t>:5:30: actors.pedestrians[0].schedule_s[2]: departure times must increase: got 8 after 9"},
      {"actors:\n  pedestrians:\n    - id: 5\n      station_m: 2\n      schedule_s: [1.0, 3.0]\n",
       "<t>:5:25: actors.pedestrians[0].schedule_s[1]: departs at 3 s while the crossing that began at 1 s lasts until 5.4 s"},
      {"actors:\n  obstacles:\n    - {id: 3, station_m: 40.0}\n",
       "<t>:3:26: actors.obstacles[0].station_m: off the track: must be in [0, 25"},
      {"actors:\n  obstacles:\n    - {id: 3, station_m: 4.0, lateral_m: 0.7}\n",
       "<t>:3:42: actors.obstacles[0].lateral_m: off the road: its centre would be 0.515 m from the road centre"},
      {"props:\n  - {id: 3, x_m: 1, y_m: 1}\nactors:\n  obstacles:\n    - {id: 3, station_m: 4.0}\n",
       "<t>:5:12: actors.obstacles[0].id: id 3 is already used"},
  };
  for (const Case& c : cases) {
    try {
      load_scenario_text(c.yaml, "<t>");
      ADD_FAILURE() << "accepted:\n" << c.yaml;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
  // from an override: no line, the key still named
  try {
    load_scenario_text("actors:\n  obstacles:\n    - {id: 3, station_m: 4.0}\n", "<t>",
                       {"actors.obstacles[0].station_m=99"});
    ADD_FAILURE() << "accepted an override off the track";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("actors.obstacles[0].station_m: off the track"), std::string::npos) << e.what();
  }
}

// the behaviour layer stops on the front ToF: a stopped car and a standing pedestrian in the
// lane must read their true distance within the sensor's noise
TEST(Actors, FrontTofReadsTheStoppedCarAndThePedestrianAtTheirTrueDistance) {
  const tracks::Road& road = straight_road();
  const double lane = road.layout().lane_center_offset_m(road.layout().driving_lane);
  VehicleSimConfig c;
  c.physics_rate_hz = 600;
  const double front_x = c.sensors.range[0].x_m, sigma = c.sensors.range[0].noise_m;
  struct Case {
    const char* what;
    double expected_m;
    bool pedestrian;
  };
  // the car's rear axle at station 0.5; the stopped car centred at station 2.5 (rear face at
  // 2.3); the pedestrian standing in the lane at station 1.6, facing across the road (its 10 cm
  // shoulders along it: its side 5 cm nearer)
  const Case cases[] = {{"stopped car", 2.3 - 0.5 - front_x, false}, {"pedestrian", 1.6 - 0.05 - 0.5 - front_x, true}};
  for (const Case& k : cases) {
    ActorsSpec actors;
    if (k.pedestrian) {
      PedestrianSpec p;
      p.id = 41;
      p.station_m = 1.6;
      p.from_offset_m = lane;  // stands there: no schedule
      actors.pedestrians.push_back(p);
    } else {
      actors.obstacles.push_back(ObstacleSpec{.id = 31, .station_m = 2.5});
    }
    ASSERT_NO_THROW(validate(actors, road, {}));
    std::vector<PedestrianPath> walkers;
    for (const auto& p : actors.pedestrians) walkers.emplace_back(p, road);
    VehicleSim sim(c, road, obstacle_props(actors, road), road.lane_pose_at(0.5), 5, walkers);
    double sum = 0.0;
    int n = 0;
    while (sim.t() < 2.0) {
      sim.step();
      for (const auto& s : sim.delivered().range) {
        if (s.sensor != 0) continue;
        ASSERT_TRUE(s.valid) << k.what;
        EXPECT_NEAR(s.range_m, k.expected_m, 5 * sigma) << k.what;
        sum += s.range_m;
        ++n;
      }
    }
    ASSERT_GT(n, 80);
    std::cout << "[ figures ] front ToF on the " << k.what << ": true " << k.expected_m << " m, mean "
              << sum / n << " m over " << n << " samples\n";
    EXPECT_NEAR(sum / n, k.expected_m, 4 * sigma / std::sqrt(n));
    EXPECT_TRUE(sim.world().contacts().empty());
  }
}

// a pedestrian standing in the lane ahead of a car without a behaviour layer: the car hits it,
// the contact is counted with its impulse, the records say where the pedestrian was, and the
// camera frames show it
constexpr const char* kWalkIntoPedestrian = R"(
name: pedestrian_hit
duration_s: 5.5
track: {source: preset, preset: paper_fig8}
start: {station_m: 0.0}
stack: {cruise_speed_mps: 0.5}
actors:
  pedestrians:
    - id: 42
      station_m: 2.6
      from_offset_m: -0.55
      to_offset_m: -0.185
      schedule_s: [0.2]
      speed_mps: 0.25
)";

TEST(Actors, ClosedLoopCountsTheContactWithAPedestrianAndShowsItToTheCamera) {
  test::SimFixture f(kWalkIntoPedestrian);
  int frames_with_figure = 0;
  const char* pictures = std::getenv("AURIGA_TEST_PICTURES");
  f.runner().on_frame([&](double t, const cv::Mat& frame, const stack::Pipeline&) {
    // the shirt: orange-yellow, nothing else in the scene has that colour
    int shirt = 0;
    for (int v = 0; v < frame.rows; v += 2)
      for (int u = 0; u < frame.cols; u += 2) {
        const cv::Vec3b p = frame.at<cv::Vec3b>(v, u);
        if (p[2] > 150 && p[1] > 90 && p[1] < 220 && p[0] < 60) ++shirt;
      }
    if (shirt > 20) ++frames_with_figure;
    if (pictures && std::abs(t - std::round(t)) < 0.02)
      cv::imwrite(std::string(pictures) + "/closed_loop_t" + std::to_string(static_cast<int>(std::round(t))) + ".png", frame);
  });
  f.run_for(5.5);
  const Metrics m = f.metrics();
  ASSERT_EQ(m.collisions, 1);
  ASSERT_EQ(m.contacts.size(), 1u);
  EXPECT_EQ(m.contacts[0].id, 42);
  EXPECT_TRUE(m.contacts[0].actor);
  EXPECT_GT(m.contacts[0].closing_speed_mps, 0.3);
  EXPECT_GT(m.contacts[0].peak_impulse_ns, 0.1);
  std::cout << "[ figures ] car into a standing pedestrian: contact at " << m.contacts[0].t_s << " s, closing "
            << m.contacts[0].closing_speed_mps << " m/s, peak " << m.contacts[0].peak_impulse_ns << " N s; "
            << frames_with_figure << " frames show it\n";
  // the bumper (0.33 m ahead of the rear axle) reaches its side (station 2.55) after ~4.4 s
  EXPECT_NEAR(m.contacts[0].t_s, (2.6 - 0.05 - 0.33) / 0.5, 0.5);
  EXPECT_GT(frames_with_figure, 40);  // of 165: the shirt is under 20 sampled pixels beyond ~2 m
  // the records: in the lane from ~0.2 + (0.55 - 0.36 - 0.03) / 0.25 = 0.84 s on
  const auto& recs = f.records();
  const auto& actors = f.runner().actor_records();
  ASSERT_EQ(actors.size(), recs.size());
  EXPECT_FALSE(recs[50].pedestrian_in_lane);   // t 0.5
  EXPECT_TRUE(recs[100].pedestrian_in_lane);   // t 1.0
  EXPECT_TRUE(recs[100].pedestrian_on_crosswalk);
  // it steps onto the road (its back 3 cm inside the 0.38 m half width) at 0.2 + 0.14 / 0.25 = 0.76 s
  double on_road_at = -1.0;
  for (const auto& r : recs)
    if (on_road_at < 0 && r.events.find("pedestrian_on_road:42") != std::string::npos) on_road_at = r.t_s;
  EXPECT_NEAR(on_road_at, 0.76, 0.015);
}

TEST(Actors, SameSeedGivesByteIdenticalRecordsWithActors) {
  const std::string yaml = std::string(kWalkIntoPedestrian) + "  obstacles:\n    - {id: 30, station_m: 6.0}\n";
  std::string ts[2], ac[2];
  for (int i = 0; i < 2; ++i) {
    test::SimFixture f(yaml, {"duration_s=3"});
    f.run_for(3.0);
    ts[i] = timeseries_csv(f.records());
    ac[i] = actors_csv(f.runner().actor_records());
  }
  EXPECT_EQ(ts[0], ts[1]);
  EXPECT_EQ(ac[0], ac[1]);
  EXPECT_GT(ac[0].size(), 1000u);
}

}  // namespace
}  // namespace auriga::sim
