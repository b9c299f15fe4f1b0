// Scenario files: loading with precise errors, overrides, the resolved round trip, and the
// key reference in docs/scenarios.md.
#include "auriga/sim/scenario.hpp"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace auriga::sim {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& set = {}) {
  try {
    load_scenario_text(text, "s.yaml", set);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scenario, EveryShippedScenarioLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_dir() / "scenarios")) {
    if (e.path().extension() != ".yaml" || e.path().parent_path().filename() == "sweeps") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(load_scenario(e.path()));
    ++n;
  }
  EXPECT_GE(n, 11);
}

TEST(Scenario, UnknownKeyWrongTypeAndRangeAreReportedWithLineColumnAndPath) {
  EXPECT_EQ(error_of("name: x\nstack:\n  controler: {}\n").rfind("s.yaml:3:3: stack.controler: unknown key", 0), 0u)
      << error_of("name: x\nstack:\n  controler: {}\n");
  EXPECT_EQ(error_of("duration_s: long\n"), "s.yaml:1:13: duration_s: expected a number, got \"long\"");
  EXPECT_EQ(error_of("stack:\n  controller:\n    k_angle: -1\n"),
            "s.yaml:3:14: stack.controller.k_angle: expected a number in [0.0, 100.0], got -1");
  EXPECT_EQ(error_of("track: {source: moon}\n"),
            "s.yaml:1:17: track.source: expected one of {preset, generated, file}, got \"moon\"");
}

TEST(Scenario, DuplicateKeyIsAnErrorNamingBothPositions) {
  EXPECT_EQ(error_of("name: a\nduration_s: 3\nname: b\n"), "s.yaml:3:1: name: duplicate key (first at s.yaml:1:1)");
  EXPECT_EQ(error_of("stack:\n  controller: {k_angle: 1}\n  cruise_speed_mps: 0.4\n  controller: {k_angle: 2}\n"),
            "s.yaml:4:3: stack.controller: duplicate key (first at s.yaml:2:3)");
}

TEST(Scenario, PointPairsWhoseRegionIsBehindTheCameraAreALoadTimeErrorNamingTheKey) {
  // the default camera (0.2 m high, 15 deg down) seen from four ground points 0.7..1.2 m ahead of the rear axle;
  // the region 0..0.1 m ahead of the rear axle is behind the camera (its image plane meets the ground 0.146 m ahead)
  const std::string e = error_of(
      "stack:\n  lanes:\n    preprocess:\n      birds_eye:\n        source: point_pairs\n"
      "        x_min_m: 0.0\n        x_max_m: 0.1\n        m_per_px: 0.005\n"
      "        image_points_px: [220.3, 302.7, 418.7, 302.7, 267.4, 205.3, 371.6, 205.3]\n"
      "        ground_points_m: [0.7, 0.1, 0.7, -0.1, 1.2, 0.1, 1.2, -0.1]\n");
  EXPECT_NE(e.find("s.yaml: stack: birds_eye.x_max_m = 0.1: the region"), std::string::npos) << e;
  EXPECT_NE(e.find("behind the camera"), std::string::npos) << e;
}

TEST(Scenario, CrossFieldRulesNameTheField) {
  const std::string e = error_of("sim:\n  physics_rate_hz: 500\n  sensors: {camera: {rate_hz: 30}}\n");
  EXPECT_NE(e.find("sim.sensors.camera.rate_hz"), std::string::npos) << e;
  EXPECT_NE(e.find("must divide the physics rate 500"), std::string::npos) << e;
  const std::string c = error_of("stack: {controller: {rate_hz: 70}}\n");
  EXPECT_NE(c.find("stack.controller.rate_hz = 70: must divide the physics rate 600 Hz"), std::string::npos) << c;
  const std::string p = error_of("track: {preset: nowhere}\n");
  EXPECT_NE(p.find("track.preset = \"nowhere\": must be one of"), std::string::npos) << p;
}

TEST(Scenario, OverridesApplyAndTheirErrorsNameTheOverride) {
  const Scenario s = load_scenario_text("name: x\n", "s.yaml", {"stack.controller.k_angle=2.5", "duration_s=3"});
  EXPECT_EQ(s.stack.controller.k_angle, 2.5);
  EXPECT_EQ(s.duration_s, 3.0);
  EXPECT_EQ(error_of("name: x\n", {"stack.controller.k_angle=abc"}),
            "--set stack.controller.k_angle=abc: stack.controller.k_angle: expected a number, got \"abc\"");
  EXPECT_NE(error_of("name: x\n", {"stack.controler.k_angle=1"}).find("stack.controler: unknown key"),
            std::string::npos);
  EXPECT_EQ(error_of("name: x\n", {"props[99999999999].x_m=1"}),
            "--set props[99999999999].x_m=1: no list element [99999999999] to set")
      << "an index past int is an error, not std::out_of_range";
}

TEST(Scenario, ResolvedScenarioLoadsBackIdentical) {
  const Scenario s = load_scenario(test::source_dir() / "scenarios" / "props_and_sensors.yaml");
  const std::string text = save_scenario(s);
  const Scenario back = load_scenario_text(text, "resolved.yaml");
  EXPECT_EQ(save_scenario(back), text);
}

TEST(Scenario, ReferenceDocMatchesTheCode) {
  // why: docs/scenarios.md is the users' reference; it must not drift from the field lists
  const std::string doc = test::read_file(test::source_dir() / "docs" / "scenarios.md");
  const std::string table = scenario_reference_markdown();
  EXPECT_NE(doc.find(table), std::string::npos)
      << "docs/scenarios.md is stale: regenerate its table with `aurigasim scenario-doc`";
}

// A generated road whose driving lane bends tighter than the car can turn (here the bound on the
// lanes is switched off) is bad input, named by station and radius at the track's position; with
// allow_infeasible_turns it loads (a warning); by default the generator keeps the lanes driven at
// the vehicle's smallest turning radius times track.turn_radius_margin.
TEST(Scenario, AGeneratedRoadWithAnInfeasibleDrivingLaneIsRejectedAtLoad) {
  const std::string tight =
      "name: tight\ntrack:\n  source: generated\n  seed: 3\n"
      "  generator: {min_radius_m: 0.5, max_radius_m: 1.0, min_length_m: 14, max_length_m: 24, min_lane_radius_m: 0}\n";
  const std::string e = error_of(tight);
  EXPECT_EQ(e.rfind("s.yaml:3:3: track: the driving lane's right turn at station ", 0), 0u) << e;
  EXPECT_NE(e.find("tighter than the vehicle's smallest turning radius 0.552 m"), std::string::npos) << e;
  EXPECT_NE(e.find("track.allow_infeasible_turns"), std::string::npos) << e;
  EXPECT_NO_THROW(load_scenario_text(tight, "s.yaml", {"track.allow_infeasible_turns=true"}));
  // the same loop with the default bound: generated feasibly
  const std::string def = "name: ok\ntrack:\n  source: generated\n  seed: 3\n"
                          "  generator: {min_radius_m: 0.5, max_radius_m: 1.0, min_length_m: 14, max_length_m: 24}\n";
  const Scenario s = load_scenario_text(def, "s.yaml");
  const double limit = vehicle_min_turn_radius_m(s);
  EXPECT_NEAR(limit, 0.26 / std::tan(0.44), 1e-12);
  EXPECT_NEAR(s.track.generator.min_lane_radius_m, 1.1 * limit, 1e-12);
  const tracks::Road road = build_road(s);
  EXPECT_GE(tracks::tightest_bend(road, road.layout().lane_center_offset_m(0)).radius_m, 1.1 * limit - 1e-9);
  // a smaller car steers tighter: the same road is fine for it
  EXPECT_NO_THROW(load_scenario_text(tight, "s.yaml", {"sim.vehicle.wheelbase_m=0.1"}));
}

// The stack's lane width, marking width and dashed side follow the road's driving lane unless the
// scenario sets them.
TEST(Scenario, TheStacksLaneGeometryComesFromTheRoadUnlessSet) {
  const std::string highway =
      "track:\n  source: generated\n  generator:\n    min_radius_m: 1.0\n    layout:\n      lane_width_m: 0.37\n"
      "      markings: [{width_m: 0.04}, {style: dashed, width_m: 0.04}, {width_m: 0.04}]\n";
  const Scenario h = load_scenario_text(highway, "s.yaml");
  EXPECT_NEAR(h.stack.lanes.fit.lane_width_m, 0.41, 1e-12);
  EXPECT_NEAR(h.stack.lanes.base_points.lane_width_m, 0.41, 1e-12);
  EXPECT_NEAR(h.stack.lanes.base_points.marking_width_m, 0.04, 1e-12);
  EXPECT_EQ(h.stack.lanes.fit.dashed_marking, stack::DashedSide::Left);
  const Scenario one = load_scenario_text("track:\n  source: generated\n  generator: {layout: {lane_count: 1}}\n", "s.yaml");
  EXPECT_EQ(one.stack.lanes.fit.dashed_marking, stack::DashedSide::None);
  const Scenario mid = load_scenario_text(
      "track:\n  source: generated\n  generator: {min_radius_m: 0.8, layout: {lane_count: 3, driving_lane: 1}}\n", "s.yaml");
  EXPECT_EQ(mid.stack.lanes.fit.dashed_marking, stack::DashedSide::None);
  // what the scenario sets stays; with stack_lanes_from_road off nothing is filled
  const Scenario set = load_scenario_text(highway, "s.yaml", {"stack.lanes.fit.lane_width_m=0.5"});
  EXPECT_EQ(set.stack.lanes.fit.lane_width_m, 0.5);
  EXPECT_NEAR(set.stack.lanes.base_points.lane_width_m, 0.41, 1e-12);
  const Scenario off = load_scenario_text(highway, "s.yaml", {"stack_lanes_from_road=false"});
  EXPECT_EQ(off.stack.lanes.fit.lane_width_m, stack::FitConfig{}.lane_width_m);
  // the resolved scenario runs the same stack
  EXPECT_EQ(save_scenario(load_scenario_text(save_scenario(h), "resolved.yaml")), save_scenario(h));
}

// why: the README's first look must show a curve within its run; a run of paper_fig8 from
// station 0 spends its first 16 s on the straight
TEST(Scenario, QuickstartDrivesIntoACurveWithinItsDuration) {
  const auto curve_seen = [](const Scenario& sc, double seconds) {
    const tracks::Road road = build_road(sc);
    // the stations the car covers at its cruise speed (it keeps close to it on this course)
    const double end = sc.start.station_m + sc.stack.cruise_speed_mps * seconds;
    double covered_m = 0.0;
    for (double st = sc.start.station_m; st <= end; st += 0.01)
      if (std::abs(road.centerline().curvature_at(st)) > 0.5) covered_m += 0.01;
    return covered_m;
  };
  const Scenario quick = load_scenario(test::source_dir() / "scenarios" / "quickstart.yaml");
  EXPECT_LE(quick.duration_s, 20.0);
  // the 1.2 m curve's arc (2.8 rad, 3.4 m between its clothoids) lies within the drive
  EXPECT_GT(curve_seen(quick, quick.duration_s), 3.0);
  const Scenario full = load_scenario(test::source_dir() / "scenarios" / "paper_fig8_full.yaml");
  EXPECT_EQ(curve_seen(full, quick.duration_s), 0.0);
}

TEST(Scenario, PropsPlacedByStationSitBesideTheRoad) {
  const Scenario s = load_scenario(test::source_dir() / "scenarios" / "props_and_sensors.yaml");
  const tracks::Road road = build_road(s);
  const auto props = place_props(s.props, road);
  ASSERT_EQ(props.size(), s.props.size());
  for (std::size_t i = 0; i < props.size(); ++i) {
    const auto f = road.project({props[i].x_m, props[i].y_m});
    EXPECT_NEAR(f.road_lateral_m, s.props[i].offset_m, 1e-6);
    EXPECT_NEAR(f.station_m, s.props[i].station_m, 1e-6);
  }
}

}  // namespace
}  // namespace auriga::sim
