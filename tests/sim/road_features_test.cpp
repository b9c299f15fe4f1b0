// Road features in the simulator: scenario keys (track.features), their errors at the scenario's
// file:line:column, the props they add to the world, a parked car seen by a side ToF ray.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "auriga/sim/scenario.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/tracks/features.hpp"

namespace auriga::sim {
namespace {

std::string error_of(const std::string& text) {
  try {
    load_scenario_text(text, "s.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

const char* kZone = R"(name: zone
track:
  preset: paper_fig8
  features:
    parking:
      - station_m: 3.0
        cars:
          - {bay: 0}
          - {bay: 2, yaw_deg: 5}
    stop_lines:
      - {station_m: 7.6}
)";

TEST(ScenarioFeatures, TrackFeaturesReachTheRoadAndTheWorldProps) {
  const Scenario s = load_scenario_text(kZone, "s.yaml");
  const tracks::Road road = build_road(s);
  ASSERT_EQ(road.features().parking.size(), 1u);
  EXPECT_EQ(road.features().parking[0].cars.size(), 2u);
  const auto props = place_props(s.props, road);
  // the parking sign, two cars, the stop sign
  ASSERT_EQ(props.size(), 4u);
  EXPECT_EQ(props[0].sign, tracks::SignType::Parking);
  EXPECT_EQ(props[1].kind, tracks::PropKind::Box);
  EXPECT_EQ(props[3].sign, tracks::SignType::Stop);
  EXPECT_EQ(props[3].id, tracks::kFeaturePropIdBase + 3);
  // the resolved scenario keeps the features and loads back to the same road
  const Scenario back = load_scenario_text(save_scenario(s), "resolved.yaml");
  EXPECT_EQ(build_road(back), road);
}

TEST(ScenarioFeatures, BadFeaturesAreNamedAtTheirFileLineColumn) {
  // a zone from 6 m (to 9.16 m) runs into the curve at 8.33 m
  std::string e = error_of("name: z\ntrack:\n  features:\n    parking:\n      - {station_m: 6}\n");
  EXPECT_EQ(e.rfind("s.yaml:5:21: track.features.parking[0].station_m: parking[0].station_m = 6: the zone", 0), 0u) << e;
  EXPECT_NE(e.find("overlaps the curve at station 8.33"), std::string::npos) << e;
  // overlapping parked cars: at the second car
  e = error_of("name: z\ntrack:\n  features:\n    parking:\n      - station_m: 1\n        cars:\n"
               "          - {bay: 1}\n          - {bay: 1, offset_long_m: 0.1}\n");
  EXPECT_EQ(e.rfind("s.yaml:8:13: track.features.parking[0].cars[1]: parking[0].cars[1]: overlaps the parked car "
                    "parking[0].cars[0]",
                    0),
            0u)
      << e;
  // a bay narrower than the car
  e = error_of("name: z\ntrack:\n  features:\n    parking:\n      - {station_m: 1, bay_depth_m: 0.1, cars: [{bay: 0}]}\n");
  EXPECT_EQ(e.rfind("s.yaml:5:37: track.features.parking[0].bay_depth_m: parking[0].bay_depth_m = 0.1: the bay is "
                    "narrower than the car",
                    0),
            0u)
      << e;
  // features overlapping each other, and off the end of the loop
  e = error_of("name: z\ntrack:\n  features:\n    stop_lines: [{station_m: 2}]\n    crosswalks: [{station_m: 1.9}]\n");
  EXPECT_NE(e.find("track.features.crosswalks[0].station_m: crosswalks[0]: stations 1.9 .. 2.25 m overlap stop_lines[0]"),
            std::string::npos)
      << e;
  e = error_of("name: z\ntrack:\n  features:\n    stop_lines: [{station_m: 26}]\n");
  EXPECT_NE(e.find("must be below the road's length 25 m"), std::string::npos) << e;
  // unknown keys in a feature
  e = error_of("name: z\ntrack:\n  features:\n    parking: [{station_m: 1, bay: 2}]\n");
  EXPECT_EQ(e.rfind("s.yaml:4:30: track.features.parking[0].bay: unknown key", 0), 0u) << e;
  // a scenario prop may not take a feature prop's id
  e = error_of(std::string(kZone) + "props:\n  - {kind: box, id: 100001, x_m: 9, y_m: 9}\n");
  EXPECT_EQ(e.rfind("s.yaml:13:21: props[0].id = 100001: taken by a road feature's prop", 0), 0u) << e;
}

// the course's highway and parking zone are features: their bad placements are input errors too
TEST(ScenarioFeatures, BadHighwaySectionsAreNamedAtTheirFileLineColumn) {
  // a highway section over a parking zone
  std::string e = error_of("name: z\ntrack:\n  features:\n    parking:\n      - {station_m: 1}\n"
                           "    highway:\n      - {station_m: 2, length_m: 3}\n");
  EXPECT_EQ(e.rfind("s.yaml:5:21: track.features.parking[0].station_m: parking[0].station_m = 1: the zone overlaps a "
                    "highway section",
                    0),
            0u)
      << e;
  // two sections overlapping
  e = error_of("name: z\ntrack:\n  features:\n    highway:\n      - {station_m: 2, length_m: 3}\n"
               "      - {station_m: 4, length_m: 3}\n");
  EXPECT_EQ(e.rfind("s.yaml:6:21: track.features.highway[1].station_m: highway[1]: overlaps highway[0]", 0), 0u) << e;
  // longer than the loop (25 m), and starting past its end
  e = error_of("name: z\ntrack:\n  features:\n    highway:\n      - {station_m: 2, length_m: 30}\n");
  EXPECT_NE(e.find("track.features.highway[0].length_m: highway[0].length_m = 30: must be shorter than the loop"),
            std::string::npos)
      << e;
  e = error_of("name: z\ntrack:\n  features:\n    highway:\n      - {station_m: 26}\n");
  EXPECT_NE(e.find("s.yaml:5:21: track.features.highway[0].station_m"), std::string::npos) << e;
  EXPECT_NE(e.find("must be below the road's length 25 m"), std::string::npos) << e;
}

// Parking maps the roadside with the side ToF sensors: a parked car must be what they hit.
TEST(ScenarioFeatures, ParkedCarIsHitByTheRightToFRay) {
  const Scenario s = load_scenario_text(kZone, "s.yaml");
  const tracks::Road road = build_road(s);
  const auto props = place_props(s.props, road);
  // the car's rear axle at station 3.4 in the lane: the right sensor (0.13 m ahead, 0.095 m
  // right) looks across bay 0, whose car's near side is at lateral -0.555 + 0.095 = -0.46 m
  const tracks::Pose2 start{road.point_at(3.4, -0.185), 0.0};
  auto mean_right_range = [&](const std::vector<tracks::Prop>& world_props) {
    VehicleSim sim(s.sim, road, world_props, start, 5);
    double sum = 0.0;
    int n = 0, invalid = 0;
    while (sim.t() < 1.0) {
      sim.step();
      for (const auto& r : sim.delivered().range) {
        if (s.sim.sensors.range[static_cast<std::size_t>(r.sensor)].name != "right") continue;
        if (!r.valid) {
          ++invalid;
          continue;
        }
        sum += r.range_m;
        ++n;
      }
    }
    return std::make_pair(n > 0 ? sum / n : -1.0, invalid);
  };
  const auto [with_car, invalid] = mean_right_range(props);
  EXPECT_EQ(invalid, 0);
  EXPECT_NEAR(with_car, 0.46 - 0.28, 0.01);
  // without the features' props the ray sees nothing
  const auto [without, none_valid] = mean_right_range({});
  EXPECT_LT(without, 0.0);
  EXPECT_GT(none_valid, 10);
}

}  // namespace
}  // namespace auriga::sim
