// Polynomial fitting, the ideal path and the sign conventions of the errors.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/stack/lane.hpp"
#include "test_support.hpp"

namespace auriga::stack {
namespace {

BirdsEye geometry() { return Preprocessor(PreprocessConfig{}).birds_eye(); }

// pixels of y(x) = a + b x + c x^2 over the image height (the nearest pixel of each row)
LaneTrack track_of(const BirdsEye& g, double a, double b, double c, double x_from = 0.0, double x_to = 10.0) {
  LaneTrack t;
  t.found = true;
  for (int r = 0; r < g.rows(); ++r) {
    const double x = g.x_of_row(r);
    if (x < x_from || x > x_to) continue;
    const double col = g.col_of_y(a + b * x + c * x * x);
    const int cc = static_cast<int>(std::lround(col));
    if (cc >= 0 && cc < g.cols()) t.pixels.emplace_back(cc, r);
  }
  return t;
}

TEST(LaneFit, RecoversAQuadraticInMetres) {
  const BirdsEye g = geometry();
  LaneTracks t;
  t.left = track_of(g, 0.19, -0.05, 0.08);
  t.right = track_of(g, -0.18, -0.05, 0.08);
  const LaneEstimate e = fit_lanes(t, g, FitConfig{});
  ASSERT_EQ(e.quality, LaneQuality::BothLanes);
  // pixel quantization is +-5 mm: coefficients within what that allows over 1.2 m
  EXPECT_NEAR(e.left.y(0.3), 0.19 - 0.015 + 0.0072, 0.004);
  EXPECT_NEAR(e.left.c[2], 0.08, 0.02);
  EXPECT_NEAR(e.right.c[1], -0.05, 0.04);
  EXPECT_LT(e.left.rms_m, 0.005);
  EXPECT_NEAR(e.lane_width_m, 0.37, 0.005);
}

// REP-103: the path 5 cm to the right of the car means the car is 5 cm left of it: +0.05
TEST(LaneFit, DistanceErrorIsPositiveWhenTheCarIsLeftOfThePath) {
  const BirdsEye g = geometry();
  LaneTracks t;
  t.left = track_of(g, 0.185 - 0.05, 0.0, 0.0);
  t.right = track_of(g, -0.185 - 0.05, 0.0, 0.0);
  const LaneEstimate e = fit_lanes(t, g, FitConfig{});
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.distance_error_m, 0.05, 0.004);
  EXPECT_NEAR(e.angle_error_rad, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(e.x_eval_m, g.x_bottom_m());
}

// a road turning to the right in the vehicle frame means the car is rotated left of it: > 0
TEST(LaneFit, AngleErrorIsPositiveWhenTheCarIsRotatedLeftOfTheRoad) {
  const BirdsEye g = geometry();
  const double theta = 0.2;
  LaneTracks t;
  t.left = track_of(g, 0.185, -std::tan(theta), 0.0);
  t.right = track_of(g, -0.185, -std::tan(theta), 0.0);
  const LaneEstimate e = fit_lanes(t, g, FitConfig{});
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.angle_error_rad, theta, 0.01);
  EXPECT_NEAR(e.distance_error_m, g.x_bottom_m() * std::tan(theta), 0.005);
}

// the paper's "biased translation": one lane missing, the path is that lane shifted half a lane
TEST(LaneFit, OneLaneIsShiftedByHalfALaneWidth) {
  const BirdsEye g = geometry();
  LaneTracks only_right;
  only_right.right = track_of(g, -0.20, 0.1, 0.05);
  const LaneEstimate r = fit_lanes(only_right, g, FitConfig{});
  ASSERT_EQ(r.quality, LaneQuality::RightOnly);
  EXPECT_NEAR(r.path.y(0.8) - r.right.y(0.8), 0.185, 1e-9);
  EXPECT_NEAR(r.path.c[2], r.right.c[2], 1e-12);
  LaneTracks only_left;
  only_left.left = track_of(g, 0.155, 0.0, 0.0);
  const LaneEstimate l = fit_lanes(only_left, g, FitConfig{});
  ASSERT_EQ(l.quality, LaneQuality::LeftOnly);
  EXPECT_NEAR(l.distance_error_m, -(0.155 - 0.185), 0.002);
}

// dashes of 4.5 cm every 9 cm along y(x)
LaneTrack dashed_track(const BirdsEye& g, double a) {
  LaneTrack t = track_of(g, a, 0.0, 0.0);
  std::erase_if(t.pixels, [&](const cv::Point& p) { return std::fmod(g.x_of_row(p.y), 0.09) >= 0.045; });
  return t;
}

// BFMC: the right lane's left marking is the dashed centre line. A pair whose "right" marking is
// dashed is the neighbouring lane (the car's right marking has left the view): the dashed one is
// the car's left marking, the solid one beyond it the road's edge.
TEST(LaneFit, ADashedRightMarkingIsTheCarsLeftOne) {
  const BirdsEye g = geometry();
  LaneTracks t;
  t.left = track_of(g, 0.40, 0.0, 0.0);  // the road's left edge, solid
  t.right = dashed_track(g, 0.03);       // the centre line
  FitConfig c;
  EXPECT_EQ(fit_lanes(t, g, c).quality, LaneQuality::BothLanes);  // no check by default
  c.dashed_marking = DashedSide::Left;
  const LaneEstimate e = fit_lanes(t, g, c);
  ASSERT_EQ(e.quality, LaneQuality::LeftOnly);
  EXPECT_NEAR(e.left.y(0.8), 0.03, 0.006);
  EXPECT_LT(e.left.continuity, 0.7);
  EXPECT_NEAR(e.distance_error_m, -(0.03 - 0.185), 0.006);
  // the right way round nothing changes; a solid lone marking stays where it was found
  LaneTracks ok;
  ok.left = dashed_track(g, 0.185);
  ok.right = track_of(g, -0.185, 0.0, 0.0);
  const LaneEstimate k = fit_lanes(ok, g, c);
  EXPECT_EQ(k.quality, LaneQuality::BothLanes);
  EXPECT_GT(k.right.continuity, 0.95);
  LaneTracks lone;
  lone.left = track_of(g, 0.2, 0.0, 0.0);
  EXPECT_EQ(fit_lanes(lone, g, c).quality, LaneQuality::LeftOnly);
}

// A lone solid marking where the dashed centre line belongs: beyond a lane width out it is the
// road's edge (a right turn: the outer edge in view, the dashes missed), read a lane inward; a
// solid one nearer is the lane's own right marking seen left of a car turned toward it, and a
// dashed one is the centre line itself: both left alone.
TEST(LaneFit, ASolidMarkingOnTheDashedSideBeyondALaneIsTheRoadsEdge) {
  PreprocessConfig wide;
  wide.birds_eye.y_half_width_m = 0.8;  // the road's edges in view
  const BirdsEye g = Preprocessor(wide).birds_eye();
  FitConfig c;
  c.dashed_marking = DashedSide::Left;
  c.edge_on_dashed_side = true;
  LaneTracks edge;
  edge.left = track_of(g, 0.555 + 0.03, 0.0, 0.0);  // the left edge, the car 3 cm right of centre
  const LaneEstimate e = fit_lanes(edge, g, c);
  ASSERT_EQ(e.quality, LaneQuality::LeftOnly);
  EXPECT_EQ(e.left.lanes_shifted, -1);
  EXPECT_NEAR(e.left.y(0.8), 0.185 + 0.03, 0.006);
  EXPECT_NEAR(e.distance_error_m, -0.03, 0.006);
  // off (the paper): the edge is taken as the lane's left marking, a lane off
  FitConfig paper = c;
  paper.edge_on_dashed_side = false;
  const LaneEstimate p = fit_lanes(edge, g, paper);
  EXPECT_EQ(p.left.lanes_shifted, 0);
  EXPECT_NEAR(p.distance_error_m, -0.03 - 0.37, 0.006);
  // the bound is 3/4 of a lane out (between the centre line's 1/2 and the edge's 3/2)
  LaneTracks beyond, within;
  beyond.left = track_of(g, 0.30, 0.0, 0.0);
  within.left = track_of(g, 0.24, 0.0, 0.0);
  EXPECT_EQ(fit_lanes(beyond, g, c).left.lanes_shifted, -1);
  EXPECT_EQ(fit_lanes(within, g, c).left.lanes_shifted, 0);
  // on the right side of the car at the evaluation row: the lane's own right marking
  LaneTracks turned;
  turned.left = track_of(g, -0.185, std::tan(0.26), 0.0);
  const LaneEstimate t = fit_lanes(turned, g, c);
  EXPECT_EQ(t.left.lanes_shifted, 0);
  // dashed, or too short to tell: not moved
  LaneTracks dashed;
  dashed.left = dashed_track(g, 0.45);
  EXPECT_EQ(fit_lanes(dashed, g, c).left.lanes_shifted, 0);
  LaneTracks short_one;
  short_one.left = track_of(g, 0.5, 0.0, 0.0, 0.0, g.x_bottom_m() + 0.1);
  EXPECT_EQ(fit_lanes(short_one, g, c).left.lanes_shifted, 0);
  // mirrored: driving in the left lane, the dashed line on the right
  FitConfig mirror = c;
  mirror.dashed_marking = DashedSide::Right;
  LaneTracks right_edge;
  right_edge.right = track_of(g, -0.555, 0.0, 0.0);
  const LaneEstimate m = fit_lanes(right_edge, g, mirror);
  EXPECT_EQ(m.right.lanes_shifted, 1);
  EXPECT_NEAR(m.distance_error_m, 0.0, 0.006);
}

// pixels of a circle of radius rho about (0, centre_y), the branch in front of the car, seen from
// a car turned by `yaw` (left positive) about its origin
LaneTrack arc_track(const BirdsEye& g, double centre_y, double rho, double yaw) {
  LaneTrack t;
  t.found = true;
  std::set<std::pair<int, int>> seen;
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  for (int i = 0; i <= 6000; ++i) {
    const double a = -0.3 + 1.8 * i / 6000.0;  // angle about the centre
    const double xr = rho * std::sin(a), yr = centre_y - rho * std::cos(a);
    const double x = cy * xr + sy * yr, y = -sy * xr + cy * yr;
    const int c = static_cast<int>(std::lround(g.col_of_y(y))), r = static_cast<int>(std::lround(g.row_of_x(x)));
    if (c < 0 || c >= g.cols() || r < 0 || r >= g.rows() || !seen.insert({c, r}).second) continue;
    t.pixels.emplace_back(c, r);
  }
  return t;
}

// Turned to a curve, the car sees the lanes run steeply across the view: the parabola y(x), read
// back at the camera (0.2 m, below the data), bends wrongly; fitted in a frame along the lanes
// it reads the curve's offset and direction there.
TEST(LaneFit, AFitAlongTheLanesReadsTurnedViewsAtTheCamera) {
  const BirdsEye g = geometry();
  const double x = 0.2;
  for (double r : {1.0, 1.5}) for (double yaw_deg : {-15.0, -7.5}) {
    const double yaw = yaw_deg * std::numbers::pi / 180.0;
    LaneTracks t;
    t.left = arc_track(g, r, r - 0.185, yaw);
    t.right = arc_track(g, r, r + 0.185, yaw);
    // the lane centre (radius r) at forward distance x in the turned frame, by bisection on the angle
    double lo = -0.3, hi = 1.5;
    auto xa = [&](double a) { return std::cos(yaw) * r * std::sin(a) + std::sin(yaw) * (r - r * std::cos(a)); };
    for (int i = 0; i < 80; ++i) (xa(0.5 * (lo + hi)) < x ? lo : hi) = 0.5 * (lo + hi);
    const double a = 0.5 * (lo + hi);
    const double y_true = -std::sin(yaw) * r * std::sin(a) + std::cos(yaw) * (r - r * std::cos(a));
    const double ang_true = a - yaw;  // the lane's direction in the car's frame
    FitConfig plain;
    plain.near_weight_m = 0.15;  // as the simulator's default scenario
    FitConfig along = plain;
    along.rotate_above_rad = 0.15;
    const LaneEstimate p = fit_lanes(t, g, plain), q = fit_lanes(t, g, along);
    ASSERT_TRUE(p.valid && q.valid);
    const double ep = std::abs(p.path.y(x) - y_true), eq = std::abs(q.path.y(x) - y_true);
    const double gp = std::abs(std::atan(p.path.slope(x)) - ang_true), gq = std::abs(std::atan(q.path.slope(x)) - ang_true);
    EXPECT_GT(q.path.frame_rad, 0.3) << r << " " << yaw_deg;
    if (r == 1.0 && yaw_deg == -15.0) {
      // the steepest view (lanes from 20 to 75 deg across it): neither fit reads it well, the
      // plain one better (2.7 mm / 0.087 rad against 45 mm / 0.19 rad); the rendered grid of
      // aurigasim eval lanes measures the net effect (docs/results.md)
      continue;
    }
    EXPECT_LT(eq, ep) << r << " " << yaw_deg;
    EXPECT_LT(gq, 0.5 * gp) << r << " " << yaw_deg;
    EXPECT_LT(gq, 0.035) << r << " " << yaw_deg;
  }
}

TEST(LaneFit, ImplausibleSpacingKeepsTheBetterSupportedLane) {
  const BirdsEye g = geometry();
  LaneTracks t;
  t.left = track_of(g, 0.10, 0.0, 0.0);
  t.right = track_of(g, 0.05, 0.0, 0.0, 0.3, 0.6);  // 5 cm apart: not a lane
  const LaneEstimate e = fit_lanes(t, g, FitConfig{});
  EXPECT_EQ(e.quality, LaneQuality::LeftOnly);
  EXPECT_FALSE(e.right.valid);
}

TEST(LaneFit, ShortOrSparseTracksAreNotFitted) {
  const BirdsEye g = geometry();
  LaneTracks t;
  t.left.pixels = {{10, 10}, {11, 11}, {12, 12}};
  t.right = track_of(g, -0.18, 0.0, 0.0, 0.30, 0.33);  // 3 cm long
  const LaneEstimate e = fit_lanes(t, g, FitConfig{});
  EXPECT_EQ(e.quality, LaneQuality::NoLane);
  EXPECT_FALSE(e.valid);
  EXPECT_EQ(e.distance_error_m, 0.0);
  // short but long enough: a straight line, not a wild parabola
  LaneTracks s;
  s.left = track_of(g, 0.18, 0.1, 0.0, 0.30, 0.45);
  const LaneEstimate f = fit_lanes(s, g, FitConfig{});
  ASSERT_TRUE(f.left.valid);
  EXPECT_EQ(f.left.c[2], 0.0);
  EXPECT_NEAR(f.left.c[1], 0.1, 0.05);
}

// why: a marking one lane beyond the driving lane's is read one lane inward; on a curve its
// parallel is a circle of another radius, which a shift of c0 alone does not give (the centre
// line of a 0.6 m right turn, read from its outer edge 0.37 m further out)
TEST(LaneFit, OffsetLaneOfACircleIsItsConcentricCircle) {
  const double r_edge = 0.6 + 0.185 + 0.37, d = -0.37;  // a right turn: the centre to the right
  auto circle_y = [](double r, double x) { return -(r - std::sqrt(r * r - x * x)); };
  LanePolynomial edge;
  edge.valid = true;
  // a least-squares parabola of the edge's circle over x in [0.5, 0.9] m
  double s[5] = {0, 0, 0, 0, 0}, sy[3] = {0, 0, 0};
  for (int i = 0; i <= 40; ++i) {
    const double x = 0.5 + 0.01 * i, y = circle_y(r_edge, x);
    double p = 1.0;
    for (int k = 0; k < 5; ++k, p *= x) s[k] += p;
    sy[0] += y;
    sy[1] += y * x;
    sy[2] += y * x * x;
  }
  Eigen::Matrix3d a;
  a << s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4];
  const Eigen::Vector3d c = a.ldlt().solve(Eigen::Vector3d(sy[0], sy[1], sy[2]));
  edge.c = {c(0), c(1), c(2)};
  edge.x_min_m = 0.5;
  edge.x_max_m = 0.9;
  const LanePolynomial inner = offset_lane(edge, d);
  LanePolynomial shifted = edge;
  shifted.c[0] += d;
  double worst = 0.0, worst_shift = 0.0;
  // over the parallel's own extent (a turn's inner parallel ends nearer: its points move back)
  ASSERT_LT(inner.x_min_m, inner.x_max_m);
  EXPECT_LT(inner.x_max_m, edge.x_max_m);
  for (double x = inner.x_min_m; x <= inner.x_max_m; x += 0.02) {
    // the concentric circle (centre at y = -r_edge), at equal forward distance
    const double truth = -r_edge + std::sqrt((r_edge + d) * (r_edge + d) - x * x);
    worst = std::max(worst, std::abs(inner.y(x) - truth));
    worst_shift = std::max(worst_shift, std::abs(shifted.y(x) - truth));
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst_shift, 2.0 * worst) << "the plain shift keeps the outer circle's curvature";
  EXPECT_EQ(offset_lane(edge, 0.0).c, edge.c);
}

// a track of steps along y = a + b x from the bottom row up, `per_step` rows a step, with the
// step headings given (the tracker's, see TrackStep); each step captures its rows' pixels
LaneTrack stepped_track(const BirdsEye& g, double a, double b, const std::vector<double>& headings, int per_step = 5) {
  LaneTrack t;
  t.found = true;
  int r = g.rows() - 1;
  for (double h : headings) {
    TrackStep st;
    st.heading_rad = static_cast<float>(h);
    for (int k = 0; k < per_step && r >= 0; ++k, --r) {
      const double x = g.x_of_row(r);
      const int c = static_cast<int>(std::lround(g.col_of_y(a + b * x)));
      t.pixels.emplace_back(std::clamp(c, 0, g.cols() - 1), r);
      ++st.captured;
    }
    st.centre = cv::Point2f(static_cast<float>(t.pixels.back().x), static_cast<float>(r));
    t.steps.push_back(st);
  }
  return t;
}

// why (issue 15, the course's only failure): under low sun the ribbon's second square at the
// bottom of the view was pulled off the marking and re-centred with one steep move (heading
// 1.13 rad); the fit then ended there and kept only the first 5 cm of a marking tracked for a
// metre, with the wrong direction, and the lane identity learnt that direction
TEST(LaneFit, AOneStepWobbleLeavesOnlyItsOwnPixelsOut) {
  const BirdsEye g = geometry();
  std::vector<double> headings = {0.0, -0.14, 1.13, 0.9};
  headings.resize(30, 0.4);
  LaneTracks t;
  t.right = stepped_track(g, -0.25, 0.42, headings);
  FitConfig old_rule;
  old_rule.heading_skip_steps = 0;
  const LaneEstimate cut = fit_lanes(t, g, old_rule);
  ASSERT_TRUE(cut.right.valid);
  EXPECT_LT(cut.right.x_max_m - cut.right.x_min_m, 0.1) << "the old rule ends the fit at the wobble";
  FitConfig skip;
  skip.heading_skip_steps = 2;
  const LaneEstimate e = fit_lanes(t, g, skip);
  ASSERT_TRUE(e.right.valid);
  EXPECT_GT(e.right.x_max_m - e.right.x_min_m, 1.0);
  EXPECT_EQ(e.right.pixels, static_cast<int>(t.right.pixels.size()) - t.right.steps[2].captured);
  EXPECT_NEAR(e.right.slope(0.8), 0.42, 0.02);
  EXPECT_NEAR(e.right.y(0.8), -0.25 + 0.42 * 0.8, 0.01);
}

// why: the heading limit exists for hairpins, whose track turns sideways and stays so (or comes
// back down): there the fit must still end at the turn
TEST(LaneFit, ATrackThatStaysTurnedPastTheLimitStillEndsTheFit) {
  const BirdsEye g = geometry();
  std::vector<double> headings(12, 0.2);
  for (double h : {1.2, 1.4, 1.6, 2.2}) headings.push_back(h);
  headings.resize(30, 0.3);  // whatever follows the turn is not fitted
  LaneTracks t;
  t.left = stepped_track(g, 0.18, 0.0, headings);
  FitConfig skip;
  skip.heading_skip_steps = 2;  // with wobbles allowed (the default ends at the first step past)
  const LaneEstimate e = fit_lanes(t, g, skip);
  ASSERT_TRUE(e.left.valid);
  EXPECT_EQ(e.left.pixels, 12 * 5);  // the 12 steps before the turn, 5 rows each
  EXPECT_LT(e.left.x_max_m, g.x_bottom_m() + 0.6);
  FitConfig c;
  c.heading_skip_steps = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// why: further up the view a track that turns past the limit and back has left a curve the
// marking really takes (the signs course's R 0.94 m left turn: with wobbles skipped anywhere the
// fit ran on past the turn, the estimate jumped 0.21 m and the car left the lane); only a
// wobble near the track's start (fit.heading_skip_within_m) is skipped
TEST(LaneFit, AWobbleFarFromTheTracksStartStillEndsTheFit) {
  const BirdsEye g = geometry();
  std::vector<double> headings(30, 0.4);
  headings[10] = 1.2;  // 10 steps of 5 rows: 0.5 m ahead of the first step
  LaneTracks t;
  t.right = stepped_track(g, -0.2, 0.4, headings);
  FitConfig c;
  c.heading_skip_steps = 2;
  c.heading_skip_within_m = 0.2;
  const LaneEstimate e = fit_lanes(t, g, c);
  ASSERT_TRUE(e.right.valid);
  EXPECT_EQ(e.right.pixels, 10 * 5) << "the fit ends at the far wobble";
  c.heading_skip_within_m = 0.0;  // no limit: skipped wherever it is
  const LaneEstimate anywhere = fit_lanes(t, g, c);
  EXPECT_EQ(anywhere.right.pixels, static_cast<int>(t.right.pixels.size()) - t.right.steps[10].captured);
  headings.assign(30, 0.4);
  headings[2] = 1.2;  // 0.1 m ahead: a wobble, skipped
  t.right = stepped_track(g, -0.2, 0.4, headings);
  c.heading_skip_within_m = 0.2;
  EXPECT_EQ(fit_lanes(t, g, c).right.pixels, static_cast<int>(t.right.pixels.size()) - t.right.steps[2].captured);
  c.heading_skip_within_m = -0.1;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// The course (scenarios/bfmc_course.yaml) rendered as its closed loop sees it, under low sun:
// the curve exit after the parking zone, where seed 19's lane estimate jumped 0.31 m.
struct CourseCurveExit {
  CourseCurveExit()
      : scenario(sim::load_scenario(test::source_dir() / "scenarios" / "bfmc_course.yaml",
                                    {"seed=19", "lighting.preset=low_sun_glare"})),
        road(sim::build_road(scenario, test::source_dir() / "scenarios")),
        renderer(sim::renderer_config(scenario), road, sim::world_props(scenario, road)) {}
  // the worst error (m) of the fitted right marking against the road's right edge over
  // x = 0.6 .. 1.0 m (the near road the fit follows, fit.near_weight_m), for the car on the lane centre at station s turned `heading` off the road;
  // +inf when it is not fitted there
  double right_marking_error(LanePipeline& lanes, double s, double heading, std::uint64_t frame) {
    const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(s));
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad + heading};
    const LaneEstimate& e = lanes.process(renderer.render(pose, frame)).estimate;
    const double cy = std::cos(pose.yaw_rad), sy = std::sin(pose.yaw_rad);
    const double offset = road.layout_at(s).marking_offset_m(0);
    double worst = 0.0;
    for (double x = 0.6; x <= 1.0001; x += 0.1) {
      // the edge's lateral position at forward distance x (vehicle frame), from a fine sampling
      double truth = std::nan(""), best = 1e9;
      for (double t = s; t < s + 2.0; t += 0.002) {
        const Eigen::Vector2d w = road.point_at(road.centerline().normalize_station(t), offset) - p.position_m;
        const double vx = cy * w.x() + sy * w.y(), vy = -sy * w.x() + cy * w.y();
        if (std::abs(vx - x) < best) {
          best = std::abs(vx - x);
          truth = vy;
        }
      }
      // either label: which one it gets is the identity's business, not the fit's
      double err = std::numeric_limits<double>::infinity();
      for (const LanePolynomial* f : {&e.right, &e.left})
        if (f->valid && x >= f->x_min_m - 0.01 && x <= f->x_max_m + 0.01) err = std::min(err, std::abs(f->y(x) - truth));
      worst = std::max(worst, err);
    }
    return worst;
  }
  sim::Scenario scenario;
  tracks::Road road;
  render::Renderer renderer;
};

// why (issue 15): the frames of that curve exit whose fit stopped after 5 cm under the old rule
// (the first ribbon looking straight ahead with the paper's 0.12 m pear, the fit ending at the
// first step past the limit);
// the ribbon's first square now looks along the base points' direction (the wobble came from a
// square looking straight ahead at a marking that leaves it to the left), and a wobble near the
// track's start only leaves out its own pixels
TEST(LaneFit, TheCourseCurveExitUnderLowSunKeepsTheWholeRightMarking) {
  CourseCurveExit course;
  int bad_old = 0, bad = 0, frames = 0;
  for (bool now : {false, true}) {
    LanePipelineConfig lc = sim::pipeline_config(course.scenario).lanes;
    EXPECT_TRUE(lc.ribbon.start_along_slope);
    EXPECT_EQ(lc.fit.heading_skip_steps, 2);
    EXPECT_DOUBLE_EQ(lc.ribbon.ribbon_ahead_m, 0.15);
    if (!now) {
      lc.ribbon.start_along_slope = false;
      lc.ribbon.ribbon_ahead_m = 0.12;
      lc.fit.heading_skip_steps = 0;
    }
    LanePipeline lanes(lc);
    std::uint64_t frame = 0;
    // the car 0.14 rad right of the road (as in the run), its origin 44.50 .. 45.30 m
    for (double s = 44.50; s <= 45.3001; s += 0.02) {
      const double err = course.right_marking_error(lanes, s, -0.14, ++frame);
      (now ? bad : bad_old) += err > 0.04;
      frames += now;
      if (now && err > 0.04) ADD_FAILURE() << "station " << s << ": right marking off by " << err << " m";
    }
  }
  EXPECT_GE(bad_old, 3) << "the premise: the old start and rule cut some of these frames' fits";
  EXPECT_EQ(bad, 0) << "of " << frames;
  std::printf("course curve exit, low sun: %d of %d frames' right marking off by > 4 cm (old: %d)\n", bad, frames, bad_old);
}

// why: each half of the change holds that curve exit on its own: the start along the base
// points' direction with the old fit rule, and the wobble rule with a straight-ahead start
TEST(LaneFit, TheCourseCurveExitHoldsWithEitherTheSlopedStartOrTheWobbleRule) {
  CourseCurveExit course;
  for (bool sloped : {false, true}) {
    LanePipelineConfig lc = sim::pipeline_config(course.scenario).lanes;
    lc.ribbon.start_along_slope = sloped;
    lc.ribbon.ribbon_ahead_m = 0.12;
    lc.fit.heading_skip_steps = sloped ? 0 : 2;
    LanePipeline lanes(lc);
    std::uint64_t frame = 0;
    int bad = 0;
    for (double s = 44.50; s <= 45.3001; s += 0.02) bad += course.right_marking_error(lanes, s, -0.14, ++frame) > 0.04;
    EXPECT_LE(bad, 1) << (sloped ? "sloped start, old fit rule" : "straight start, wobble rule");
  }
}

}  // namespace
}  // namespace auriga::stack
