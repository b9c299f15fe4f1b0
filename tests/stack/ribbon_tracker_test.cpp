// The paper's ribbon tracker (2.1.2) and the two baselines on binary bird's-eye images drawn exactly.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "auriga/stack/lane.hpp"
#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

using test::SynthRoad;

BirdsEye default_geometry() { return Preprocessor(PreprocessConfig{}).birds_eye(); }

struct Score {
  double coverage = 0.0;   // fraction of the marking's pixels assigned to the lane
  double precision = 0.0;  // fraction of the lane's pixels that lie on the marking
};

Score score(const LaneTrack& t, const cv::Mat& labels, int marking) {
  const int total = cv::countNonZero(labels == marking);
  int hit = 0;
  for (const cv::Point& p : t.pixels) hit += labels.at<uchar>(p) == marking;
  Score s;
  s.coverage = total > 0 ? static_cast<double>(hit) / total : 0.0;
  s.precision = t.pixels.empty() ? 0.0 : static_cast<double>(hit) / t.pixels.size();
  return s;
}

struct Scene {
  BirdsEye g = default_geometry();
  cv::Mat binary, labels;
  BasePoints base;
  explicit Scene(const SynthRoad& road) {
    binary = test::draw_birds_eye(road, g, &labels);
    BasePointWorkspace ws;
    base = find_base_points(binary, g, BasePointConfig{}, ws);
  }
};

TEST(RibbonTracker, CapturesStraightSolidLanesCompletely) {
  Scene s(SynthRoad{.offset_m = 0.03});
  ASSERT_TRUE(s.base.left_found && s.base.right_found);
  RibbonTracker t(RibbonConfig{}, s.g.m_per_px());
  LaneTracks out;
  t.track(s.binary, s.base, out);
  const Score l = score(out.left, s.labels, 1), r = score(out.right, s.labels, 2);
  EXPECT_GT(l.coverage, 0.97);
  EXPECT_GT(r.coverage, 0.97);
  EXPECT_EQ(l.precision, 1.0);
  EXPECT_EQ(r.precision, 1.0);
  // it walked up to the top border
  EXPECT_LT(out.left.steps.back().centre.y, 6.0f);
}

// BFMC dashes are 4.5 cm on, 4.5 cm off: the ribbon reaches 9 cm ahead of the square centre
TEST(RibbonTracker, BridgesDashedLineGaps) {
  Scene s(SynthRoad{.left_dashed = true, .right_dashed = true});
  RibbonTracker t(RibbonConfig{}, s.g.m_per_px());
  LaneTracks out;
  t.track(s.binary, s.base, out);
  EXPECT_GT(score(out.left, s.labels, 1).coverage, 0.95);
  EXPECT_GT(score(out.right, s.labels, 2).coverage, 0.95);
  EXPECT_LT(out.right.steps.back().centre.y, 10.0f);
}

// why (issue 17): the highway's dashes (and real roads') leave gaps longer than the ribbon
// reaches; the paper's tracker stops at the first one, the bridge looks on along the heading
TEST(RibbonTracker, BridgesGapsLongerThanTheRibbonAlongItsHeading) {
  Scene s(SynthRoad{.left_dashed = true, .right_dashed = true, .dash_on_m = 0.09, .dash_off_m = 0.15});
  ASSERT_TRUE(s.base.left_found && s.base.right_found);
  LaneTracks paper, bridged;
  RibbonTracker(RibbonConfig{}, s.g.m_per_px()).track(s.binary, s.base, paper);
  RibbonTracker(RibbonConfig{.gap_bridge_m = 0.10}, s.g.m_per_px()).track(s.binary, s.base, bridged);
  for (int m : {1, 2}) {
    const LaneTrack& a = m == 1 ? paper.left : paper.right;
    const LaneTrack& b = m == 1 ? bridged.left : bridged.right;
    EXPECT_LT(score(a, s.labels, m).coverage, 0.5) << "the paper's ribbon stops at a 15 cm gap";
    EXPECT_GT(score(b, s.labels, m).coverage, 0.95);
    EXPECT_EQ(score(b, s.labels, m).precision, 1.0);
  }
}

// why: a bridge that lands on paint across the corridor (a stop line, a parking bay's end line)
// would turn the track along it: such a bridged square is taken back
TEST(RibbonTracker, ABridgeOntoALineAcrossTheCorridorIsTakenBack) {
  const BirdsEye g = default_geometry();
  cv::Mat b = cv::Mat::zeros(g.size(), CV_8UC1);
  const int c0 = static_cast<int>(std::lround(g.col_of_y(-0.18)));
  const int line_row = static_cast<int>(std::lround(g.row_of_x(0.75)));
  cv::line(b, {c0, g.rows() - 1}, {c0, static_cast<int>(std::lround(g.row_of_x(0.55)))}, cv::Scalar(255), 2);
  // a transverse line 20 cm beyond the marking's end, reaching from it to the car's axis
  cv::line(b, {c0, line_row}, {static_cast<int>(std::lround(g.col_of_y(0.0))), line_row}, cv::Scalar(255), 2);
  BasePoints base;
  base.right_found = true;
  base.right_col = c0;
  base.right_row = g.rows() - 1;
  LaneTracks out;
  RibbonTracker(RibbonConfig{.gap_bridge_m = 0.15}, g.m_per_px()).track(b, base, out);
  ASSERT_FALSE(out.right.pixels.empty());
  for (const cv::Point& q : out.right.pixels) EXPECT_GT(q.y, line_row + 2) << "a pixel of the line across was kept";
  RibbonConfig bad;
  bad.gap_bridge_m = -0.1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
}

// Fig. 7 of the paper: on a sharp turn (radius 0.4 m at 1:10, the tightest BFMC curve) the
// rectangular windows, re-centred in x only, fall off the marking, while the ribbon follows it
// as it turns sideways, because its next point is the mean in x and y.
TEST(RibbonTracker, FollowsSharpCurveThatSlidingWindowsLoses) {
  for (double radius : {0.4, -0.4}) {
    Scene s(SynthRoad{.radius_m = radius});
    const int outer = radius > 0 ? 2 : 1;  // the outer marking is the one in view
    ASSERT_TRUE(outer == 2 ? s.base.right_found : s.base.left_found) << radius;
    RibbonTracker ribbon(RibbonConfig{}, s.g.m_per_px());
    SlidingWindowTracker windows(SlidingWindowConfig{}, s.g.m_per_px());
    LaneTracks a, b;
    ribbon.track(s.binary, s.base, a);
    windows.track(s.binary, s.base, b);
    const Score rs = score(outer == 2 ? a.right : a.left, s.labels, outer);
    const Score ws = score(outer == 2 ? b.right : b.left, s.labels, outer);
    EXPECT_GT(rs.coverage, 0.9) << radius;
    EXPECT_GT(rs.precision, 0.99) << radius;
    EXPECT_LT(ws.coverage, 0.5) << radius;
    EXPECT_GT(rs.coverage, ws.coverage + 0.4) << radius;
  }
}

// y(x) cannot follow a marking that turns sideways: the fit keeps the part that runs forward, so
// the lane near the car stays right on a hairpin (truth: the outer marking's circle)
TEST(RibbonTracker, FitOfASharpCurveStaysTrueNearTheCar) {
  const double radius = 0.4, outer = radius + 0.185;
  Scene s(SynthRoad{.radius_m = radius});
  RibbonTracker ribbon(RibbonConfig{}, s.g.m_per_px());
  LaneTracks tracks;
  ribbon.track(s.binary, s.base, tracks);
  const LaneEstimate e = fit_lanes(tracks, s.g, FitConfig{});
  ASSERT_TRUE(e.right.valid);
  for (double x : {0.31, 0.35, 0.40}) {
    const double truth = radius - std::sqrt(outer * outer - x * x);
    EXPECT_NEAR(e.right.y(x), truth, 0.01) << "x " << x;
  }
  // without the heading limit the sideways part drags the parabola off near the car
  const LaneEstimate all = fit_lanes(tracks, s.g, FitConfig{.max_heading_rad = 3.2});
  EXPECT_GT(std::abs(all.right.y(0.31) - (radius - std::sqrt(outer * outer - 0.31 * 0.31))), 0.015);
}

// the pear prefers to go ahead: where a branch leaves sideways, it keeps the straight marking
TEST(RibbonTracker, PrefersTheWayAheadAtABranch) {
  Scene s(SynthRoad{.left = false});
  const int row = s.g.rows() / 2, col = static_cast<int>(std::lround(s.g.col_of_y(-0.185)));
  // a branch from the marking to the left edge, 2 px thick
  cv::line(s.binary, {col, row}, {0, row - 4}, cv::Scalar(255), 2);
  RibbonTracker t(RibbonConfig{}, s.g.m_per_px());
  LaneTracks out;
  t.track(s.binary, s.base, out);
  ASSERT_TRUE(out.right.found);
  EXPECT_LT(out.right.steps.back().centre.y, 10.0f);
  EXPECT_NEAR(out.right.steps.back().centre.x, col, 2.0);
}

// white pixels never reached by a square stay noise (the paper's first objection to DBSCAN):
// over eight noise patterns, the noise taken is what falls inside the squares that follow the
// markings (18 % of it measured), far from all of it
TEST(RibbonTracker, LeavesScatteredNoiseUnassigned) {
  int noise = 0, assigned_noise = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    Scene s(SynthRoad{});
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> uc(0, s.g.cols() - 1), ur(0, s.g.rows() - 1);
    for (int i = 0; i < 150; ++i) {
      const int col = uc(rng);  // drawn in a fixed order (a constructor's arguments have none)
      const int row = ur(rng);
      const cv::Point p(col, row);
      if (s.labels.at<uchar>(p) == 0 && s.binary.at<uchar>(p) == 0) {
        s.binary.at<uchar>(p) = 255;
        ++noise;
      }
    }
    RibbonTracker t(RibbonConfig{}, s.g.m_per_px());
    LaneTracks out;
    t.track(s.binary, s.base, out);
    for (const LaneTrack* lane : {&out.left, &out.right})
      for (const cv::Point& p : lane->pixels) assigned_noise += s.labels.at<uchar>(p) == 0;
    EXPECT_GT(score(out.left, s.labels, 1).coverage, 0.95) << "seed " << seed;
  }
  std::printf("noise taken: %d of %d\n", assigned_noise, noise);
  EXPECT_LT(assigned_noise, noise / 4);
}

TEST(RibbonTracker, StopsWhereTheMarkingEnds) {
  const BirdsEye g = default_geometry();
  cv::Mat binary(g.size(), CV_8UC1, cv::Scalar(0));
  cv::line(binary, {30, g.rows() - 1}, {30, 70}, cv::Scalar(255), 2);
  BasePointWorkspace ws;
  BasePoints base = find_base_points(binary, g, BasePointConfig{}, ws);
  ASSERT_TRUE(base.left_found || base.right_found);
  RibbonTracker t(RibbonConfig{}, g.m_per_px());
  LaneTracks out;
  t.track(binary, base, out);
  const LaneTrack& lane = base.left_found ? out.left : out.right;
  EXPECT_NEAR(lane.steps.back().centre.y, 72.0, 4.0);
  EXPECT_EQ(static_cast<int>(lane.pixels.size()), cv::countNonZero(binary));
}

TEST(RibbonTracker, RibbonIsPearShapedAndLargerAhead) {
  RibbonTracker t(RibbonConfig{}, 0.01);
  const auto outline = t.ribbon_outline(0.0f);
  float ahead = 0, behind = 0, side = 0;
  for (const cv::Point2f& p : outline) {
    ahead = std::max(ahead, -p.y);
    behind = std::max(behind, p.y);
    side = std::max(side, std::abs(p.x));
  }
  const RibbonConfig c;
  EXPECT_NEAR(ahead, c.ribbon_ahead_m / 0.01, 0.3);
  EXPECT_NEAR(behind, c.ribbon_behind_m / 0.01, 0.3);
  EXPECT_NEAR(side, c.ribbon_side_m / 0.01, 0.3);
  // pear area minus the square, in pixels, whatever the heading
  const double side_px = 2.0 * t.square_half_px() + 1.0;
  const double area = 0.5 * 3.14159 * (c.ribbon_ahead_m + c.ribbon_behind_m) * c.ribbon_side_m / 1e-4 - side_px * side_px;
  for (int bin = 0; bin < 32; bin += 5) EXPECT_NEAR(static_cast<double>(t.ribbon_size(bin)), area, 0.08 * area) << bin;
}

TEST(RibbonTracker, DegenerateInputsGiveNoTracks) {
  RibbonTracker t;
  LaneTracks out;
  BasePoints base{.left_found = true, .right_found = true, .left_col = 5, .right_col = 2, .left_row = 1, .right_row = 7};
  t.track(cv::Mat(), base, out);
  EXPECT_TRUE(out.left.pixels.empty());
  t.track(cv::Mat(8, 8, CV_8UC1, cv::Scalar(255)), base, out);  // all white, tiny
  EXPECT_LE(out.left.pixels.size() + out.right.pixels.size(), 64u);
  t.track(cv::Mat(8, 8, CV_32FC1, cv::Scalar(1)), base, out);
  EXPECT_TRUE(out.left.pixels.empty());
}

TEST(SlidingWindowTracker, CapturesStraightLanes) {
  Scene s(SynthRoad{.offset_m = -0.04});
  SlidingWindowTracker t(SlidingWindowConfig{}, s.g.m_per_px());
  LaneTracks out;
  t.track(s.binary, s.base, out);
  EXPECT_GT(score(out.left, s.labels, 1).coverage, 0.97);
  EXPECT_GT(score(out.right, s.labels, 2).coverage, 0.97);
  EXPECT_EQ(out.left.steps.size(), 10u);
}

TEST(DbscanTracker, ChainsDashesIntoLanesAndIgnoresSmallClusters) {
  Scene s(SynthRoad{.left_dashed = true});
  cv::circle(s.binary, {50, 30}, 1, cv::Scalar(255), -1);  // a speck between the lanes
  DbscanTracker t(DbscanConfig{}, s.g.m_per_px());
  LaneTracks out;
  t.track(s.binary, s.base, out);
  EXPECT_GT(out.clusters, 10);
  EXPECT_GT(score(out.left, s.labels, 1).coverage, 0.9);
  EXPECT_GT(score(out.right, s.labels, 2).coverage, 0.97);
  EXPECT_EQ(score(out.left, s.labels, 1).precision, 1.0);
}

TEST(Trackers, RejectBadConfigs) {
  EXPECT_THROW(RibbonTracker(RibbonConfig{.ribbon_behind_m = 0.2}, 0.01), std::invalid_argument);
  EXPECT_THROW(RibbonTracker(RibbonConfig{}, 0.0), std::invalid_argument);
  EXPECT_THROW(SlidingWindowTracker(SlidingWindowConfig{.windows = 0}, 0.01), std::invalid_argument);
  EXPECT_THROW(DbscanTracker(DbscanConfig{.eps_m = -1.0}, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::stack
