// The lane accuracy harness: its roads, its truth, its aggregation, and the paper's Fig. 7
// claim measured with it.
#include "auriga/sim/eval_lanes.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

namespace auriga::sim {
namespace {

// a grid of one condition per geometry: nominal light, on the lane centre, along the road
LaneEvalConfig one_condition(std::vector<double> radii) {
  LaneEvalConfig c;
  c.radii_m = std::move(radii);
  c.lightings = {"nominal"};
  c.laterals_m = {0.0};
  c.headings_deg = {0.0};
  return c;
}

double hit_rate(const LaneEvalResult& r, stack::TrackerKind k) {
  long hits = 0, points = 0;
  for (const auto& w : r.rows)
    if (w.tracker == k) {
      hits += w.left.hits + w.right.hits;
      points += w.left.points + w.right.points;
    }
  return points ? double(hits) / double(points) : 0.0;
}

// why: every metric of the harness rests on the radius meaning the driving lane's radius
TEST(EvalRoad, TheDrivingLaneHasTheAskedRadius) {
  const LaneEvalConfig c;
  for (int turn : {1, -1})
    for (double r : {0.8, 1.5}) {
      double start = 0;
      const tracks::Road road = eval_road(r, turn, c, &start);
      // three lane-centre points inside the turn lie on a circle of radius r
      const double arc = r * c.turn_angle_deg * std::numbers::pi / 180.0;
      const auto centreline_arc = (r + turn * road.layout().lane_center_offset_m(0)) / r;
      Eigen::Vector2d p[3];
      for (int i = 0; i < 3; ++i) p[i] = road.lane_pose_at(start + (0.2 + 0.3 * i) * arc * centreline_arc).position_m;
      const double a = (p[1] - p[0]).norm(), b = (p[2] - p[1]).norm(), d = (p[2] - p[0]).norm();
      const double area2 = std::abs((p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x());
      EXPECT_NEAR(a * b * d / (2.0 * area2), r, 1e-6) << "turn " << turn << " radius " << r;
    }
  EXPECT_TRUE(eval_road_exists(0.4, -1));
  EXPECT_FALSE(eval_road_exists(0.4, 1));  // the outer lane of a left turn: the inner edge would cross the centre
  EXPECT_THROW(eval_road(0.4, 1, c, nullptr), std::invalid_argument);
}

// why: on the easiest frame every tracker must score as perfect; this pins the truth's frame,
// signs and look-ahead evaluation against the stack's conventions
TEST(EvalLanes, CentredOnAStraightEveryTrackerIsRight) {
  const auto r = evaluate_lanes(default_scenario(), one_condition({0.0}));
  ASSERT_EQ(r.rows.size(), 3u);
  ASSERT_EQ(r.lookaheads_m.size(), 3u);
  for (const auto& w : r.rows) {
    EXPECT_TRUE(w.left.correct && w.right.correct);
    EXPECT_EQ(w.quality, stack::LaneQuality::BothLanes);
    for (const auto* l : {&w.left, &w.right}) {
      EXPECT_GE(l->points, 50);
      EXPECT_GE(l->hits, 0.8 * l->points);
      for (double e : l->error_m) EXPECT_LT(std::abs(e), 0.015);
    }
    EXPECT_NEAR(w.distance_truth_m, 0.0, 1e-9);
    EXPECT_NEAR(w.distance_est_m, w.distance_truth_m, 0.01);
    EXPECT_NEAR(w.angle_est_rad, w.angle_truth_rad, 0.025);
  }
}

// why: an offset car must see the offset in the truth, with the stack's sign (car left > 0)
TEST(EvalLanes, TruthFollowsTheCarsOffsetAndHeading) {
  LaneEvalConfig c = one_condition({0.0});
  c.laterals_m = {0.05};
  c.headings_deg = {5.0};
  c.trackers = {stack::TrackerKind::Ribbon};
  const auto r = evaluate_lanes(default_scenario(), c);
  ASSERT_EQ(r.rows.size(), 1u);
  const auto& w = r.rows[0];
  const double x = w.measure_x_m, h = 5.0 * std::numbers::pi / 180.0;
  // the lane centre seen from a car 5 cm left of it, turned 5 deg left: y(x) = -x tan h - 0.05 / cos h
  EXPECT_NEAR(w.distance_truth_m, 0.05 / std::cos(h) + x * std::tan(h), 1e-4);
  EXPECT_NEAR(w.angle_truth_rad, h, 1e-3);
  // the fitted lanes themselves, where the data is, are within 1.5 cm
  for (const auto* l : {&w.left, &w.right})
    for (double e : l->error_m) EXPECT_LT(std::abs(e), 0.015);
}

// why: the rates in docs/results.md come from summarize(); check its arithmetic on rows
// made by hand
TEST(EvalLanes, SummariesCountWhatTheyClaim) {
  LaneEvalResult r;
  r.lookaheads_m = {0.5};
  auto row = [](double err, bool correct, int hits) {
    LaneEvalRow w;
    w.lighting = "nominal";
    w.left = {true, true, correct, {err}, 10, hits};
    w.right = {true, false, false, {std::nan("")}, 10, 0};
    w.estimate_valid = true;
    w.distance_truth_m = 0.0;
    w.distance_est_m = err;
    return w;
  };
  r.rows = {row(0.01, true, 10), row(-0.03, true, 6), row(0.4, false, 0)};
  const auto s = summarize(r, "all");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].frames, 3);
  EXPECT_NEAR(s[0].left_detection, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s[0].right_detection, 0.0, 1e-12);
  EXPECT_NEAR(s[0].false_lanes, 1.0 / 3.0, 1e-12);  // 3 found lanes, one wrong
  EXPECT_NEAR(s[0].rms_m[0], std::sqrt((0.01 * 0.01 + 0.03 * 0.03 + 0.4 * 0.4) / 3.0), 1e-12);
  EXPECT_NEAR(s[0].max_abs_m[0], 0.4, 1e-12);
  EXPECT_NEAR(s[0].mean_abs_m[0], (0.01 + 0.03 + 0.4) / 3.0, 1e-12);
  EXPECT_NEAR(s[0].hit_rate, 16.0 / 60.0, 1e-12);
  EXPECT_NEAR(s[0].distance_rms_m, s[0].rms_m[0], 1e-12);
  EXPECT_NEAR(s[0].valid, 1.0, 1e-12);
  EXPECT_THROW(summarize(r, "colour"), std::invalid_argument);
}

// The paper's Fig. 7: on sharp curves the ribbon tracker keeps the lane where sliding windows
// lose it (they re-centre in x only, and a marking leaving a window sideways is lost).
TEST(EvalLanes, RibbonKeepsSharpCurvesThatSlidingWindowsLose) {
  LaneEvalConfig c = one_condition({0.8, 1.0});
  c.right_turns = false;  // left turns: the driving lane's markings stay in view
  c.trackers = {stack::TrackerKind::Ribbon, stack::TrackerKind::SlidingWindow};
  const auto r = evaluate_lanes(default_scenario(), c);
  ASSERT_EQ(r.rows.size(), 2u * 2u * 2u);  // 2 radii x 2 positions x 2 trackers
  const double ribbon = hit_rate(r, stack::TrackerKind::Ribbon);
  const double sliding = hit_rate(r, stack::TrackerKind::SlidingWindow);
  EXPECT_GT(ribbon, sliding + 0.25) << "ribbon " << ribbon << " sliding " << sliding;
  EXPECT_GT(ribbon, 0.6);
}

// Measured on rendered curves: the fit along the lanes (the default scenario's) reads the
// distance and the angle at the camera better than the paper's parabola y(x).
TEST(EvalLanes, FitAlongTheLanesReadsCurvesBetterAtTheCamera) {
  LaneEvalConfig c = one_condition({1.0, 1.5});
  c.headings_deg = {-7.5, 7.5};
  c.trackers = {stack::TrackerKind::Ribbon};
  auto rms = [&](double rotate) {
    Scenario s = default_scenario();
    s.stack.lanes.fit.rotate_above_rad = rotate;
    const auto r = evaluate_lanes(s, c);
    double sd = 0, sa = 0;
    int n = 0;
    for (const auto& w : r.rows)
      if (w.estimate_valid && !std::isnan(w.distance_truth_m) && (!w.left.found || w.left.correct) &&
          (!w.right.found || w.right.correct)) {
        sd += std::pow(w.distance_est_m - w.distance_truth_m, 2);
        sa += std::pow(w.angle_est_rad - w.angle_truth_rad, 2);
        ++n;
      }
    EXPECT_GT(n, 10);
    return std::pair{std::sqrt(sd / n), std::sqrt(sa / n)};
  };
  const auto plain = rms(0.0), along = rms(0.15);
  EXPECT_LT(along.first, 0.8 * plain.first) << along.first << " vs " << plain.first;
  EXPECT_LT(along.second, 0.6 * plain.second) << along.second << " vs " << plain.second;
}

// why: results are compared across commits: the same grid must give the same bytes
TEST(EvalLanes, SameGridSameBytes) {
  LaneEvalConfig c = one_condition({0.6});
  c.left_turns = false;
  c.lightings = {"dim"};
  c.headings_deg = {-7.5, 7.5};
  const std::string a = lanes_csv(evaluate_lanes(default_scenario(), c));
  const std::string b = lanes_csv(evaluate_lanes(default_scenario(), c));
  EXPECT_EQ(a, b);
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 12);
}

TEST(EvalLanes, BadConfigsAreRejectedByName) {
  LaneEvalConfig c;
  c.radii_m = {0.1};
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = LaneEvalConfig{};
  c.lightings = {"moonlight"};
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = LaneEvalConfig{};
  c.laterals_m.clear();
  try {
    validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("laterals_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace auriga::sim

namespace auriga::sim {
namespace {

// one frame of one layout and condition, ribbon only; `paper`: the stack's per-frame rules
// without the road's marking pattern (stack_lanes_from_road off: FitConfig::road_markings empty)
LaneEvalRow one_frame(const std::string& layout, double radius, int turn, CurvePosition pos, double lateral,
                      double heading_deg, bool paper = false) {
  LaneEvalConfig c;
  c.layouts = {layout};
  c.radii_m = {radius};
  c.left_turns = turn > 0;
  c.right_turns = turn <= 0;
  c.positions = {pos};
  c.lightings = {"nominal"};
  c.laterals_m = {lateral};
  c.headings_deg = {heading_deg};
  c.trackers = {stack::TrackerKind::Ribbon};
  // paper: the per-frame rules without the road's geometry, and the ribbon's start and fit rule
  // before session 8 (straight ahead; the fit ends at the first step past the heading limit)
  const Scenario base =
      paper ? load_scenario_text("name: e\nstack_lanes_from_road: false\nstack:\n  lanes:\n    ribbon: {start_along_slope: false}\n"
                                 "    fit: {heading_skip_steps: 0}\n",
                                 "e.yaml")
            : default_scenario();
  const LaneEvalResult r = evaluate_lanes(base, c);
  EXPECT_EQ(r.rows.size(), 1u);
  return r.rows.empty() ? LaneEvalRow{} : r.rows.front();
}

// why: the harness's largest cause of false lanes (57 % of them on the quick grid): a lone solid
// marking curving away on a right turn, carried down to the car along its near slope, lands
// left of it and is taken for the left marking. The dashed centre line one lane width to its
// left, and nothing to its right, say it is the right one.
TEST(EvalLanes, ALoneSolidMarkingOnARightTurnIsToldByTheDashedLineBesideIt) {
  const LaneEvalRow paper = one_frame("bfmc", 1.0, -1, CurvePosition::Entry, -0.10, 0.0, true);
  ASSERT_TRUE(paper.left.found);
  EXPECT_FALSE(paper.left.correct);
  EXPECT_EQ(paper.left.marking, 0) << "the paper's rules label the right marking left";
  const LaneEvalRow w = one_frame("bfmc", 1.0, -1, CurvePosition::Entry, -0.10, 0.0);
  EXPECT_TRUE(w.right.found && w.right.correct);
  EXPECT_EQ(w.right.marking, 0);
  EXPECT_TRUE(!w.left.found || w.left.correct);
}

// why: the middle of three lanes has a dashed marking on both sides, so the dashed-side rule
// cannot tell its markings from the neighbours' (44 % false lanes); the solid road edge a lane
// width beside one of them can
TEST(EvalLanes, TheMiddleOfThreeLanesIsToldByTheSolidEdgeBesideIt) {
  const LaneEvalRow paper = one_frame("three_lanes", 0.0, 0, CurvePosition::Inside, 0.0, -15.0, true);
  EXPECT_TRUE((paper.left.found && !paper.left.correct) || (paper.right.found && !paper.right.correct));
  const LaneEvalRow w = one_frame("three_lanes", 0.0, 0, CurvePosition::Inside, 0.0, -15.0);
  EXPECT_TRUE(w.right.found && w.right.correct);
  EXPECT_TRUE(!w.left.found || w.left.correct);
}

// why: on a tight right turn the left view holds the road's outer edge; read one lane inward by
// a shift of c0 alone it keeps the edge's curvature and misses the centre line by more than the
// 5 cm of "correct" over the view; its refitted parallel (stack::offset_lane) follows it
// (the car turned 7.5 deg left: straight ahead, the bird's-eye view's kept bottom rows now let
// the centre line itself be found there)
TEST(EvalLanes, AnEdgeReadOneLaneInwardFollowsTheCentreLinesCurve) {
  const LaneEvalRow paper = one_frame("bfmc", 0.6, -1, CurvePosition::Inside, 0.0, 7.5, true);
  ASSERT_TRUE(paper.left.found);
  EXPECT_EQ(paper.left.lanes_shifted, -1);
  EXPECT_FALSE(paper.left.correct);
  const LaneEvalRow w = one_frame("bfmc", 0.6, -1, CurvePosition::Inside, 0.0, 7.5);
  ASSERT_TRUE(w.left.found);
  EXPECT_EQ(w.left.lanes_shifted, -1);
  EXPECT_TRUE(w.left.correct);
  EXPECT_GE(w.left.hits, 0.7 * w.left.points);
}

// why: a truth point on ground the camera does not see (the bird's-eye view's lower corners)
// cannot be found; counting it made a straight with a 15 deg heading miss a third of its
// dashed marking by the harness's own criteria
TEST(EvalLanes, TruthTheCameraCannotSeeIsNotCounted) {
  const LaneEvalRow w = one_frame("bfmc", 0.0, 0, CurvePosition::Inside, 0.10, -15.0);
  ASSERT_TRUE(w.left.found && w.left.correct && w.right.correct);
  EXPECT_LT(w.left.points, 52) << "52 points of the view's rectangle; the lower left corner is not seen";
  EXPECT_GE(w.left.points, 40);
  EXPECT_GE(w.right.hits, 0.9 * w.right.points);
}

// why: a zebra's stripes run along the lane like markings 7 cm apart; unmasked, the ribbon
// follows them (the harness's crosswalk frames: 19 % hit rate, 44 % false lanes). The lane
// pipeline clears them itself now (stack.lanes.structures.mask_zebra), as the behaviour layer's
// road marks did in the closed loop only
TEST(EvalLanes, AZebraCrosswalkIsMaskedBeforeTheTrackersLook) {
  LaneEvalConfig c = one_condition({0.0});
  c.features = {"crosswalk"};
  c.laterals_m = {-0.05, 0.0, 0.05};
  c.headings_deg = {-7.5, 0.0, 7.5};
  c.trackers = {stack::TrackerKind::Ribbon};
  auto rates = [&](bool mask, double* false_lanes) {
    const LaneEvalResult r = evaluate_lanes(
        load_scenario_text(mask ? "name: z\n" : "name: z\nstack: {lanes: {structures: {mask_zebra: false}}}\n", "z.yaml"), c);
    int found = 0, wrong = 0;
    for (const auto& w : r.rows)
      for (const auto* l : {&w.left, &w.right})
        if (l->found) {
          ++found;
          wrong += !l->correct;
        }
    *false_lanes = found ? double(wrong) / found : 0.0;
    return hit_rate(r, stack::TrackerKind::Ribbon);
  };
  double false_off = 0.0, false_on = 0.0;
  const double off = rates(false, &false_off), on = rates(true, &false_on);
  std::printf("crosswalk frames: hit rate %.1f -> %.1f %%, false lanes %.1f -> %.1f %%\n", 100 * off, 100 * on,
              100 * false_off, 100 * false_on);
  EXPECT_GT(on, off + 0.15);
  EXPECT_LT(false_on, false_off - 0.2);
}

// why (issue 17/14): in front of a parking zone's bays the road's edge line is dashed (the BFMC
// rulebook, tracks::Road paints it so); read with the city's pattern "sds" a dashed marking on
// the right is the centre line, and the lane was taken one lane to the right (46.8 % false
// lanes on the harness's bfmc parking frames). The stack now gets "dds" there.
TEST(EvalLanes, ADashedEdgeInFrontOfParkingBaysIsStillTheRightMarking) {
  LaneEvalConfig c = one_condition({0.0});
  c.features = {"parking"};
  c.headings_deg = {-7.5};
  c.trackers = {stack::TrackerKind::Ribbon};
  const LaneEvalResult r = evaluate_lanes(default_scenario(), c);
  ASSERT_EQ(r.rows.size(), 1u);
  const LaneEvalRow& w = r.rows[0];
  ASSERT_TRUE(w.right.found);
  EXPECT_TRUE(w.right.correct);
  EXPECT_EQ(w.right.marking, 0);
  EXPECT_TRUE(!w.left.found || w.left.correct);
  EXPECT_NEAR(w.distance_est_m, w.distance_truth_m, 0.03);
  // the geometry itself: dashed edge inside the zone only
  double start = 0.0;
  const tracks::Road road = with_eval_feature(eval_road(0.0, 0, c, &start), "parking", 2.0);
  const tracks::ParkingZone& z = road.features().parking.at(0);
  EXPECT_EQ(stack_lane_geometry(road, z.station_m + 0.1).road_markings, "dds");
  EXPECT_EQ(stack_lane_geometry(road, z.station_m - 0.1).road_markings, "sds");
  EXPECT_EQ(stack_lane_geometry(road, z.station_m + z.length_m() + 0.1).road_markings, "sds");
}


// why (issue 17): a dash camera sees its car's bonnet at the bottom of the view, whose edge
// spans the image like a line across the lane; the harness's bonnet rows mask it as a user
// would (ignore_rows_from at the edge's row read off a frame, not the renderer's labels) and
// with it the ribbon finds both markings
TEST(EvalLanes, TheBonnetIsMaskedInTheHarnessRowsAtItsImageRow) {
  const Scenario base = default_scenario();
  render::RendererConfig rc = renderer_config(base);
  rc.lighting.noise_sigma = 0;
  rc.scene.bonnet.enabled = true;
  const double from = bonnet_ignore_rows_from(rc);
  ASSERT_LT(from, 1.0);
  // the first row where the bonnet changes the frame, in the image's middle column
  double start = 0;
  const tracks::Road road = eval_road(0.0, 0, LaneEvalConfig{}, &start);
  const tracks::Pose2 lp = road.lane_pose_at(1.0);
  const render::VehiclePose pose{.x_m = lp.position_m.x(), .y_m = lp.position_m.y(), .yaw_rad = lp.heading_rad};
  render::Renderer hooded(rc, road, {});
  rc.scene.bonnet.enabled = false;
  render::Renderer plain(rc, road, {});
  const cv::Mat a = plain.render(pose, 0), b = hooded.render(pose, 0);
  int first = -1;
  for (int v = 0; v < a.rows && first < 0; ++v)
    if (a.at<cv::Vec3b>(v, a.cols / 2) != b.at<cv::Vec3b>(v, a.cols / 2)) first = v;
  ASSERT_GT(first, 0);
  EXPECT_GE(first, from * a.rows);      // the mask starts above the bonnet ...
  EXPECT_LE(first, from * a.rows + 6);  // ... by the few rows a user leaves

  LaneEvalConfig c = one_condition({0.0});
  c.appearances = {"bonnet"};
  c.laterals_m = {-0.05, 0.0, 0.05};
  c.headings_deg = {-7.5, 0.0, 7.5};
  c.trackers = {stack::TrackerKind::Ribbon};
  const LaneEvalResult r = evaluate_lanes(base, c);
  ASSERT_EQ(r.rows.size(), 9u);
  for (const auto& w : r.rows) EXPECT_EQ(w.appearance, "bonnet");
  const auto s = summarize(r, "appearance");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].level, "bonnet");
  EXPECT_GE(s[0].both_found, 0.9);
  EXPECT_LE(s[0].false_lanes, 0.05);
}

}  // namespace
}  // namespace auriga::sim
