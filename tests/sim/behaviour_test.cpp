// The behaviour layer in closed loop, one rule per short run on the first straight of the
// paper_fig8 course (8.33 m), with the shipped classic sign detector and distance calibration,
// judged by metrics.json's rules (sim/rules.hpp); and the determinism of the full course.
#include <gtest/gtest.h>

#include <string>

#include "auriga/sim/runner.hpp"
#include "auriga/sim/scenario.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

// a scenario on the paper_fig8 straight with the full stack; `props` is the YAML list
Scenario straight(double duration_s, const std::string& props, const std::string& extra = "") {
  const std::string models = (test::source_dir() / "stack" / "models").string();
  const std::string yaml = "name: behaviour\nduration_s: " + std::to_string(duration_s) +
                           "\ntrack: {source: preset, preset: paper_fig8}\nstart: {station_m: 0.3}\n"
                           "stack:\n  signs: {enabled: true, model: " + models + "/signs_classic.yml.gz, distance: {file: " +
                           models + "/sign_distance.yml}}\n  behaviour: {enabled: true}\n" + extra + "props:\n" + props;
  return load_scenario_text(yaml, "<behaviour test>");
}

// the same straight with painted road features (`features`: YAML under track.features) and no props
Scenario straight_features(double duration_s, const std::string& features, const std::string& extra = "") {
  const std::string models = (test::source_dir() / "stack" / "models").string();
  const std::string yaml = "name: behaviour\nduration_s: " + std::to_string(duration_s) +
                           "\ntrack:\n  source: preset\n  preset: paper_fig8\n  features:\n" + features +
                           "start: {station_m: 0.3}\n"
                           "stack:\n  signs: {enabled: true, model: " + models + "/signs_classic.yml.gz, distance: {file: " +
                           models + "/sign_distance.yml}}\n" + extra;
  return load_scenario_text(yaml, "<behaviour test>");
}

bool has_event(const Runner& r, const std::string& what, const std::string& cause_part) {
  for (const auto& e : r.events())
    if (e.what == what && e.cause.find(cause_part) != std::string::npos) return true;
  return false;
}

const Metrics::Rules::Rule* rule(const Metrics& m, const std::string& name) {
  for (const auto& r : m.rules.rules)
    if (r.name == name) return &r;
  return nullptr;
}

std::string broken(const Metrics& m) {
  std::string s;
  for (const auto& r : m.rules.rules)
    for (const auto& b : r.broken) s += b + "; ";
  return s;
}

TEST(BehaviourClosedLoop, StopSignStandsThreeSecondsAtTheLine) {
  Runner r(straight(10.0, "  - {kind: sign, id: 1, sign: stop, station_m: 2.6, offset_m: -0.42, yaw_rad: 3.14159}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* stop = rule(m, "stop");
  ASSERT_NE(stop, nullptr);
  EXPECT_EQ(stop->judged, 1);
  EXPECT_EQ(stop->obeyed, 1) << broken(m);
  EXPECT_EQ(m.rules.rules_broken, 0);
  EXPECT_EQ(m.collisions, 0);
}

TEST(BehaviourClosedLoop, RedLightHoldsTheCarUntilGreen) {
  // red for the first 7 s: the car arrives on red, waits, crosses on green
  Runner r(straight(11.0, "  - {kind: traffic_light, id: 1, light: cycle, cycle_s: [7, 6, 1], station_m: 2.6, "
                          "offset_m: -0.42, yaw_rad: 3.14159}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* light = rule(m, "red_light");
  ASSERT_NE(light, nullptr) << "the car never crossed the light";
  EXPECT_EQ(light->obeyed, 1) << broken(m);
  bool waited = false;
  for (const auto& rec : r.records()) waited |= rec.behaviour == "light_stop" && rec.speed_mps < 0.01;
  EXPECT_TRUE(waited);
}

TEST(BehaviourClosedLoop, CrosswalkIsDrivenSlowly) {
  Runner r(straight(10.0, "  - {kind: sign, id: 1, sign: crosswalk, station_m: 2.4, offset_m: -0.42, yaw_rad: 3.14159}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* cw = rule(m, "crosswalk");
  ASSERT_NE(cw, nullptr);
  EXPECT_EQ(cw->obeyed, 1) << broken(m);
}

// why: the stop sign's distance puts the stop 0.30 m early here (its line is 0.30 m beyond it and
// the layer is told it is at the sign); the painted line seen in the bird's-eye view puts it right
TEST(BehaviourClosedLoop, PaintedStopLineSeenInTheBirdsEyeViewPlacesTheStop) {
  const std::string line = "    stop_lines: [{station_m: 3.0}]\n";
  Runner r(straight_features(11.0, line, "  behaviour: {enabled: true, stop_line_from_sign_m: 0.0}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* stop = rule(m, "stop");
  ASSERT_NE(stop, nullptr);
  EXPECT_EQ(stop->obeyed, 1) << broken(m);
  EXPECT_TRUE(has_event(r, "record", "stop line in the bird's-eye view"));
  // without the bird's-eye cue the car stands 0.45 m before the line: outside the 5-25 cm window
  Runner blind(straight_features(11.0, line, "  behaviour: {enabled: true, stop_line_from_sign_m: 0.0, marks: {enabled: false}}\n"));
  blind.run_to_end();
  const auto* stop_blind = rule(blind.metrics(), "stop");
  ASSERT_NE(stop_blind, nullptr);
  EXPECT_EQ(stop_blind->obeyed, 0);
}

// why: a crosswalk sign the detector misses (the coloured preset once did) leaves the zebra itself
TEST(BehaviourClosedLoop, ZebraWithoutItsSignIsDrivenSlowly) {
  const std::string zebra = "    crosswalks: [{station_m: 3.0, sign: {enabled: false}}]\n";
  Runner r(straight_features(10.0, zebra, "  behaviour: {enabled: true}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* cw = rule(m, "crosswalk");
  ASSERT_NE(cw, nullptr);
  EXPECT_EQ(cw->obeyed, 1) << broken(m);
  EXPECT_TRUE(has_event(r, "slow", "crosswalk markings"));
  Runner blind(straight_features(10.0, zebra, "  behaviour: {enabled: true, marks: {enabled: false}}\n"));
  blind.run_to_end();
  const auto* cw_blind = rule(blind.metrics(), "crosswalk");
  ASSERT_NE(cw_blind, nullptr);
  EXPECT_EQ(cw_blind->obeyed, 0);
}

TEST(BehaviourClosedLoop, PedestrianOnTheCrosswalkIsYieldedToUntilItIsOff) {
  // the doll steps into the driving lane at 2 s, stands there, walks back to the kerb at 9 s
  const std::string zebra = "    crosswalks: [{station_m: 3.0}]\n";
  const std::string actors =
      "  behaviour: {enabled: true}\nactors:\n  pedestrians:\n"
      "    - {id: 40, station_m: 3.175, from_offset_m: -0.55, to_offset_m: -0.185, schedule_s: [2.0, 9.0]}\n";
  Runner r(straight_features(16.0, zebra, actors));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* cw = rule(m, "crosswalk");
  ASSERT_NE(cw, nullptr);
  EXPECT_EQ(cw->judged, 1);
  EXPECT_EQ(cw->obeyed, 1) << broken(m);
  EXPECT_TRUE(has_event(r, "yield", "front ToF"));
  EXPECT_EQ(m.collisions, 0);
}

// why: the front ToF sees along a narrow beam; a doll standing in the lane 8 cm off the car's
// axis is missed by a single-ray ToF, but not by the camera's obstacle cue (stack/lane_obstacle)
TEST(BehaviourClosedLoop, DollOffTheToFBeamIsYieldedToOnTheCameraCue) {
  const std::string zebra = "    crosswalks: [{station_m: 3.0}]\n";
  // one-ray front ToF; the doll stands 8 cm left of the lane centre (in the car's path: the body
  // is 19 cm wide), walks to the kerb at 9 s
  const std::string extra =
      "  behaviour: {enabled: true}\nsim:\n  sensors:\n    range:\n      - {name: front, x_m: 0.33, rays: 1}\n"
      "actors:\n  pedestrians:\n"
      "    - {id: 40, station_m: 3.175, from_offset_m: -0.105, to_offset_m: -0.55, schedule_s: [9.0]}\n";
  Runner r(straight_features(16.0, zebra, extra));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* cw = rule(m, "crosswalk");
  ASSERT_NE(cw, nullptr);
  EXPECT_EQ(cw->judged, 1);
  EXPECT_EQ(cw->obeyed, 1) << broken(m);
  EXPECT_TRUE(has_event(r, "yield", "crosswalk: camera"));
  EXPECT_EQ(m.collisions, 0);
  // the same run without the camera cue: the ToF misses the doll and the car runs into it
  Scenario blind_s = straight_features(16.0, zebra, extra);
  blind_s.stack.behaviour.camera_obstacle.enabled = false;
  Runner blind(blind_s);
  blind.run_to_end();
  const Metrics mb = blind.metrics();
  const auto* cwb = rule(mb, "crosswalk");
  ASSERT_NE(cwb, nullptr);
  EXPECT_EQ(cwb->obeyed, 0);
  EXPECT_GT(mb.collisions, 0);
}

TEST(BehaviourClosedLoop, HighwaySpeedBetweenEntranceAndExit) {
  Runner r(straight(13.0, "  - {kind: sign, id: 1, sign: highway_entrance, station_m: 2.0, offset_m: -0.42, yaw_rad: 3.14159}\n"
                          "  - {kind: sign, id: 2, sign: highway_exit, station_m: 7.0, offset_m: -0.42, yaw_rad: 3.14159}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* hw = rule(m, "highway");
  ASSERT_NE(hw, nullptr);
  EXPECT_EQ(hw->obeyed, 1) << broken(m);
}

// the highway as a road feature: its own signs (entrance before it, exit before its end) switch
// the speed, and the judge checks the painted section's 37 cm lanes, not the signs
TEST(BehaviourClosedLoop, PaintedHighwaySectionIsDrivenAtTheHighwaySpeed) {
  Runner r(straight_features(13.0, "    highway:\n      - {station_m: 2.3, length_m: 4.7}\n",
                             "  behaviour: {enabled: true}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* hw = rule(m, "highway");
  ASSERT_NE(hw, nullptr);
  EXPECT_EQ(hw->judged, 1);
  EXPECT_EQ(hw->obeyed, 1) << broken(m);
  EXPECT_TRUE(has_event(r, "highway_on", "highway entrance"));
  EXPECT_TRUE(has_event(r, "highway_off", "highway exit"));
  EXPECT_EQ(m.collisions, 0);
}

TEST(BehaviourClosedLoop, StoppedCarInTheLaneIsWaitedBehindUntouched) {
  Runner r(straight(9.0, "  - {kind: box, id: 7, station_m: 3.0, offset_m: -0.185}\n"));
  r.run_to_end();
  const Metrics m = r.metrics();
  const auto* ob = rule(m, "obstacle");
  ASSERT_NE(ob, nullptr);
  EXPECT_EQ(ob->obeyed, 1) << broken(m);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(r.records().back().behaviour, "obstacle");
}

// the same judge without the behaviour layer: the rules are broken (the test can fail)
TEST(BehaviourClosedLoop, WithoutTheBehaviourLayerTheStopAndTheObstacleAreBroken) {
  Scenario s = straight(9.0, "  - {kind: sign, id: 1, sign: stop, station_m: 2.0, offset_m: -0.42, yaw_rad: 3.14159}\n"
                             "  - {kind: box, id: 7, station_m: 4.5, offset_m: -0.185}\n");
  s.stack.behaviour.enabled = false;
  Runner r(s);
  r.run_to_end();
  const Metrics m = r.metrics();
  ASSERT_NE(rule(m, "stop"), nullptr);
  ASSERT_NE(rule(m, "obstacle"), nullptr);
  EXPECT_EQ(rule(m, "stop")->obeyed, 0);
  EXPECT_EQ(rule(m, "obstacle")->obeyed, 0);
  // pushed against the box the camera loses the lane and the failsafe stops the car: lap broken too
  EXPECT_GE(m.rules.rules_broken, 2) << broken(m);
  EXPECT_GT(m.collisions, 0);
}

// why: a regression in any module must show in the course's numbers, not in noise
TEST(BehaviourClosedLoop, CourseRunIsDeterministic) {
  const auto file = test::source_dir() / "scenarios" / "bfmc_course.yaml";
  auto run = [&] {
    Scenario s = load_scenario(file, {"duration_s=25"});
    Runner r(s, file.parent_path());
    r.run_to_end();
    return std::make_pair(timeseries_csv(r.records()), events_csv(r.events()));
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.second.find("behaviour,"), std::string::npos) << a.second;
}

// why: the robot's detector must drive the lap the classic one drives. Session 11's YOLO model
// called the crosswalk's doll (yellow shirt) a yellow light and the car stood in light_stop for
// the rest of the run; dark housings seen from behind were red, yellow and green lights; session
// 12's called the doll a yellow light once it stood on the shoulder at the frame's edge. The
// shipped model (session 13: fine-tuned on dolls near the camera, lamp-coloured shirts and
// parked boxes) drives it; the parking search declining short of a box in the lane (a phantom
// parking sign before the obstacle) is part of what this checks.
TEST(BehaviourClosedLoop, CourseWithTheYoloDetectorObeysEveryRule) {
  const auto file = test::source_dir() / "scenarios" / "bfmc_course.yaml";
  Scenario s = load_scenario(file, {"stack.signs.backend=yolo_onnx", "stack.signs.model=../stack/models/signs_yolo.onnx",
                                    "stack.signs.rate_hz=5"});
  Runner r(s, file.parent_path());
  r.run_to_end();
  const Metrics m = r.metrics();
  for (const char* name : {"stop", "red_light", "crosswalk", "highway", "obstacle", "parking", "lap"}) {
    ASSERT_NE(rule(m, name), nullptr) << name << " not judged: " << broken(m);
    EXPECT_EQ(rule(m, name)->obeyed, rule(m, name)->judged) << name << ": " << broken(m);
  }
  EXPECT_EQ(m.rules.rules_broken, 0) << broken(m);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_GE(m.signs.recall, 0.9);
}

}  // namespace
}  // namespace auriga::sim
