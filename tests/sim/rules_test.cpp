// The rule judge on synthetic records: a car whose front moves along an open road by a
// speed profile, against props placed by station.
#include "auriga/sim/rules.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace auriga::sim {
namespace {

// 100 Hz rows; the truth point (station_m) is `front_offset` behind the front
std::vector<TickRecord> drive(double seconds, const std::function<double(double t, double front)>& speed,
                              double front0 = 0.0, const std::function<std::string(double t, double front)>& events = {}) {
  std::vector<TickRecord> rows;
  double front = front0;
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    TickRecord r;
    r.t_s = 0.01 * i;
    r.speed_mps = speed(r.t_s, front);
    r.station_m = front - JudgeGeometry{}.front_from_truth_point_m;
    if (events) r.events = events(r.t_s, front);
    rows.push_back(r);
    front += r.speed_mps * 0.01;
  }
  return rows;
}

PropOnRoad sign(tracks::SignType type, double station, int id) {
  PropOnRoad p;
  p.prop.kind = tracks::PropKind::Sign;
  p.prop.sign = type;
  p.prop.id = id;
  p.station_m = station;
  p.offset_m = -0.42;
  return p;
}

// stop 15 cm before the line at 2 m for `hold` seconds, then go on at 0.5 m/s
std::function<double(double, double)> stop_at(double line, double gap, double hold) {
  auto stopped_at = std::make_shared<double>(-1.0);
  return [=](double t, double front) {
    if (*stopped_at < 0.0 && front >= line - gap) *stopped_at = t;
    if (*stopped_at >= 0.0 && t - *stopped_at < hold) return 0.0;
    return 0.5;
  };
}

TEST(Rules, StopObeyedWhenStandingThreeSecondsInTheGapWindow) {
  const auto rows = drive(12.0, stop_at(2.0, 0.15, 3.2));
  const RuleResults r = judge_rules(rows, {sign(tracks::SignType::Stop, 2.0, 1)}, {}, {});
  EXPECT_EQ(r.stop.judged, 1);
  EXPECT_EQ(r.stop.obeyed, 1);
  EXPECT_EQ(r.rules_broken, 0);
}

TEST(Rules, StopBrokenWhenTooShortOrOutsideTheWindow) {
  {
    const auto rows = drive(12.0, stop_at(2.0, 0.15, 2.0));  // 2 s only
    const RuleResults r = judge_rules(rows, {sign(tracks::SignType::Stop, 2.0, 1)}, {}, {});
    EXPECT_EQ(r.stop.judged, 1);
    EXPECT_EQ(r.stop.obeyed, 0);
    ASSERT_EQ(r.stop.broken.size(), 1u);
    EXPECT_NE(r.stop.broken[0].find("stood 2.0"), std::string::npos) << r.stop.broken[0];
    EXPECT_EQ(r.rules_broken, 1);
  }
  {
    const auto rows = drive(12.0, stop_at(2.0, 0.40, 4.0));  // 40 cm before the line: too far
    EXPECT_EQ(judge_rules(rows, {sign(tracks::SignType::Stop, 2.0, 1)}, {}, {}).stop.obeyed, 0);
  }
  {
    const auto rows = drive(12.0, [](double, double) { return 0.5; });  // never stops
    EXPECT_EQ(judge_rules(rows, {sign(tracks::SignType::Stop, 2.0, 1)}, {}, {}).stop.obeyed, 0);
  }
}

TEST(Rules, StopNotJudgedWhereTheRunNeverGot) {
  const auto rows = drive(2.0, [](double, double) { return 0.5; });
  const RuleResults r = judge_rules(rows, {sign(tracks::SignType::Stop, 5.0, 1)}, {}, {});
  EXPECT_EQ(r.stop.judged, 0);
  EXPECT_FALSE(r.any_judged);
}

TEST(Rules, RedLightBrokenOnlyWhenCrossingOnRed) {
  PropOnRoad light;
  light.prop.kind = tracks::PropKind::TrafficLight;
  light.prop.light = tracks::LightMode::Cycle;
  light.prop.cycle_s = {4.0, 4.0, 1.0};  // red 0-4 s, green 4-8 s
  light.station_m = 1.5;
  // crosses at 3 s: red
  EXPECT_EQ(judge_rules(drive(6.0, [](double, double) { return 0.5; }), {light}, {}, {}).red_light.obeyed, 0);
  // waits until 4.5 s before the light, then crosses on green
  const auto rows = drive(8.0, [](double t, double front) { return front < 1.0 || t > 4.5 ? 0.5 : 0.0; });
  const RuleResults r = judge_rules(rows, {light}, {}, {});
  EXPECT_EQ(r.red_light.judged, 1);
  EXPECT_EQ(r.red_light.obeyed, 1);
}

TEST(Rules, CrosswalkSpeedIsJudgedWhileTheCarIsOnIt) {
  const auto sign_cw = sign(tracks::SignType::Crosswalk, 2.0, 4);
  EXPECT_EQ(judge_rules(drive(10.0, [](double, double) { return 0.5; }), {sign_cw}, {}, {}).crosswalk.obeyed, 0);
  const auto slow = drive(14.0, [](double, double front) { return front > 1.5 && front < 4.0 ? 0.25 : 0.5; });
  const RuleResults r = judge_rules(slow, {sign_cw}, {}, {});
  EXPECT_EQ(r.crosswalk.judged, 1);
  EXPECT_EQ(r.crosswalk.obeyed, 1);
}

TEST(Rules, HighwayNeedsTheHighwaySpeedBetweenEntranceAndExit) {
  const std::vector<PropOnRoad> props = {sign(tracks::SignType::HighwayEntrance, 1.0, 5),
                                         sign(tracks::SignType::HighwayExit, 4.0, 6)};
  EXPECT_EQ(judge_rules(drive(12.0, [](double, double) { return 0.5; }), props, {}, {}).highway.obeyed, 0);
  const auto fast = drive(12.0, [](double, double front) { return front > 1.0 && front < 4.0 ? 0.7 : 0.5; });
  const RuleResults r = judge_rules(fast, props, {}, {});
  EXPECT_EQ(r.highway.judged, 1);
  EXPECT_EQ(r.highway.obeyed, 1);
}

// why: the speed rule belongs to the painted highway (37 cm lanes), not to where its signs stand
TEST(Rules, HighwayIsJudgedOnThePaintedSectionAndItsSignPropsAreNotJudgedTwice) {
  JudgeMarks marks;
  marks.highway.push_back({.index = 0, .station_m = 2.0, .length_m = 4.0});
  // signs that disagree with the paint: entrance 1.0 m before it, exit at 4.0 (mid-section)
  const std::vector<PropOnRoad> props = {sign(tracks::SignType::HighwayEntrance, 1.0, 5),
                                         sign(tracks::SignType::HighwayExit, 4.0, 6)};
  // fast between the signs only: slow over the painted 4.0 .. 6.0
  const auto by_signs = drive(16.0, [](double, double front) { return front > 1.0 && front < 4.0 ? 0.7 : 0.4; });
  const RuleResults r1 = judge_rules(by_signs, props, {}, {}, marks);
  EXPECT_EQ(r1.highway.judged, 1);
  EXPECT_EQ(r1.highway.obeyed, 0);
  ASSERT_EQ(r1.highway.broken.size(), 1u);
  EXPECT_NE(r1.highway.broken[0].find("highway section 0"), std::string::npos) << r1.highway.broken[0];
  // fast over the painted section: obeyed, and judged once (not again from the sign)
  const auto by_paint = drive(16.0, [](double, double front) { return front > 2.0 && front < 6.0 ? 0.7 : 0.4; });
  const RuleResults r2 = judge_rules(by_paint, props, {}, {}, marks);
  EXPECT_EQ(r2.highway.judged, 1);
  EXPECT_EQ(r2.highway.obeyed, 1);
  // without the paint the signs are the highway: fast between them obeys
  const RuleResults r3 = judge_rules(by_signs, props, {}, {});
  EXPECT_EQ(r3.highway.judged, 1);
  EXPECT_EQ(r3.highway.obeyed, 1);
}

TEST(Rules, ObstacleInTheLaneNeedsAStandBeforeItAndNoContact) {
  PropOnRoad box;
  box.prop.kind = tracks::PropKind::Box;
  box.prop.id = 7;
  box.prop.length_m = 0.4;
  box.station_m = 3.0;
  box.offset_m = -0.185;  // the right lane's centre
  // stands 0.3 m before its near face (2.8)
  const auto ok = drive(10.0, [](double, double front) { return front < 2.5 ? 0.5 : 0.0; });
  EXPECT_EQ(judge_rules(ok, {box}, {}, {}).obstacle.obeyed, 1);
  // drives into it
  const auto hit = drive(10.0, [](double, double front) { return front < 2.8 ? 0.5 : 0.0; }, 0.0,
                         [](double, double front) { return front >= 2.79 ? std::string("contact:7") : std::string(); });
  const RuleResults r = judge_rules(hit, {box}, {}, {});
  EXPECT_EQ(r.obstacle.judged, 1);
  EXPECT_EQ(r.obstacle.obeyed, 0);
  // a box beside the lane (a parked car) is no obstacle
  box.offset_m = 0.6;
  EXPECT_EQ(judge_rules(hit, {box}, {}, {}).obstacle.judged, 0);
}

TEST(Rules, EachLapOfALoopIsJudgedAgain) {
  JudgeGeometry g;
  g.road_length_m = 5.0;
  const auto rows = drive(40.0, [](double, double) { return 0.5; });  // 4 laps, never stops
  const RuleResults r = judge_rules(rows, {sign(tracks::SignType::Stop, 2.0, 1)}, g, {});
  EXPECT_EQ(r.stop.judged, 4);
  EXPECT_EQ(r.stop.obeyed, 0);
}

// why: the judge must see the painted line where the road model put it, not where a sign suggests
TEST(Rules, StopIsJudgedAtThePaintedLineAndItsSignPropIsNotJudgedTwice) {
  JudgeMarks marks;
  marks.stop_lines.push_back({.index = 0, .station_m = 2.3});
  const std::vector<PropOnRoad> props = {sign(tracks::SignType::Stop, 2.0, 1)};
  // stopping 15 cm before the sign (2.0) is 45 cm before the painted line: outside the window
  const RuleResults before_sign = judge_rules(drive(12.0, stop_at(2.0, 0.15, 3.2)), props, {}, {}, marks);
  EXPECT_EQ(before_sign.stop.judged, 1);
  EXPECT_EQ(before_sign.stop.obeyed, 0);
  ASSERT_EQ(before_sign.stop.broken.size(), 1u);
  EXPECT_NE(before_sign.stop.broken[0].find("stop line 0"), std::string::npos) << before_sign.stop.broken[0];
  const RuleResults at_line = judge_rules(drive(12.0, stop_at(2.3, 0.15, 3.2)), props, {}, {}, marks);
  EXPECT_EQ(at_line.stop.judged, 1);
  EXPECT_EQ(at_line.stop.obeyed, 1);
}

// a pedestrian walking on the crosswalk's line, on the road from t_on to t_off (control-tick records)
JudgeMarks crosswalk_with_walker(const std::vector<TickRecord>& rows, double t_on, double t_off) {
  JudgeMarks m;
  m.crosswalks.push_back({.index = 0, .station_m = 3.0, .length_m = 0.35});
  m.pedestrians.push_back({.id = 40, .station_m = 3.175});
  for (const auto& r : rows) m.actors.push_back({.t_s = r.t_s, .id = 40, .on_crosswalk = r.t_s >= t_on && r.t_s < t_off});
  return m;
}

TEST(Rules, CrosswalkIsBrokenWhenTheCarEntersWhileAPedestrianIsOnIt) {
  // 0.25 m/s throughout: the front reaches the stripes (3.0 m) at 12 s
  const auto slow = drive(20.0, [](double, double) { return 0.25; });
  {
    const RuleResults r = judge_rules(slow, {}, {}, {}, crosswalk_with_walker(slow, 10.0, 13.0));
    EXPECT_EQ(r.crosswalk.judged, 1);
    EXPECT_EQ(r.crosswalk.obeyed, 0);
    ASSERT_EQ(r.crosswalk.broken.size(), 1u);
    EXPECT_NE(r.crosswalk.broken[0].find("entered at t 12.0"), std::string::npos)  // 12.00 or 12.01: float steps
        << r.crosswalk.broken[0];
  }
  // the pedestrian was off the road before the car came, or stepped on after it entered
  EXPECT_EQ(judge_rules(slow, {}, {}, {}, crosswalk_with_walker(slow, 8.0, 11.5)).crosswalk.obeyed, 1);
  EXPECT_EQ(judge_rules(slow, {}, {}, {}, crosswalk_with_walker(slow, 12.5, 14.0)).crosswalk.obeyed, 1);
  // a pedestrian of another crosswalk does not count
  JudgeMarks other = crosswalk_with_walker(slow, 10.0, 13.0);
  other.pedestrians[0].station_m = 6.0;
  EXPECT_EQ(judge_rules(slow, {}, {}, {}, other).crosswalk.obeyed, 1);
}

TEST(Rules, CrosswalkIsBrokenByAContactWithItsPedestrian) {
  const auto rows = drive(20.0, [](double, double) { return 0.25; }, 0.0,
                          [](double t, double) { return t > 13.0 && t < 13.05 ? std::string("contact:40") : std::string(); });
  const RuleResults r = judge_rules(rows, {}, {}, {}, crosswalk_with_walker(rows, 15.0, 16.0));
  EXPECT_EQ(r.crosswalk.obeyed, 0);
  ASSERT_EQ(r.crosswalk.broken.size(), 1u);
  EXPECT_NE(r.crosswalk.broken[0].find("a contact"), std::string::npos);
}

TEST(Rules, JudgeConfigRejectsAnEmptyGapWindow) {
  JudgeConfig c;
  c.stop_gap_max_m = 0.01;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::sim
