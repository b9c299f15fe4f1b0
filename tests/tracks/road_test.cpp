// Lane layout, exact projection on every primitive, marking pieces and offset sampling.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::tracks {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(LaneLayout, BfmcMarkingsAndLanesFromTheRulebook) {
  // marking centres 0.35 + 0.02 m apart, the road centre in the middle, lane 0 on the right
  const LaneLayout l = LaneLayout::bfmc();
  EXPECT_NEAR(l.marking_offset_m(0), -0.37, 1e-12);
  EXPECT_NEAR(l.marking_offset_m(1), 0.0, 1e-12);
  EXPECT_NEAR(l.marking_offset_m(2), 0.37, 1e-12);
  EXPECT_NEAR(l.lane_center_offset_m(0), -0.185, 1e-12);
  EXPECT_NEAR(l.lane_center_offset_m(1), 0.185, 1e-12);
  EXPECT_NEAR(l.half_width_m(), 0.38, 1e-12);
  const auto m = l.resolved_markings();
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].style, MarkingStyle::Solid);
  EXPECT_EQ(m[1].style, MarkingStyle::Dashed);
  EXPECT_DOUBLE_EQ(m[1].dash_on_m, 0.045);
  EXPECT_DOUBLE_EQ(m[1].dash_off_m, 0.045);
  // an empty marking list means the BFMC default
  EXPECT_EQ(LaneLayout{}.resolved_markings(), m);
  EXPECT_EQ(l.driving_lane, 0);
}

TEST(LaneLayout, HighwayVariant) {
  const LaneLayout l = LaneLayout::highway(3);
  EXPECT_NEAR(l.marking_offset_m(0), -1.5 * 0.41, 1e-12);
  EXPECT_NEAR(l.marking_offset_m(1), -0.5 * 0.41, 1e-12);
  EXPECT_NEAR(l.lane_center_offset_m(0), -0.41, 1e-12);
  EXPECT_NEAR(l.half_width_m(), 1.5 * 0.41 + 0.02, 1e-12);
  const auto m = l.resolved_markings();
  ASSERT_EQ(m.size(), 4u);
  EXPECT_DOUBLE_EQ(m[2].dash_on_m, 0.09);
  EXPECT_DOUBLE_EQ(m[2].width_m, 0.04);
}

TEST(LaneLayout, ValidateNamesTheField) {
  auto message = [](const LaneLayout& l) {
    try {
      validate(l);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  LaneLayout l;
  l.lane_width_m = -0.1;
  EXPECT_EQ(message(l), "layout.lane_width_m = -0.1: must be in (0, 5]");
  l = LaneLayout::bfmc();
  l.driving_lane = 2;
  EXPECT_EQ(message(l), "layout.driving_lane = 2: must be in [0, lane_count - 1]");
  l = LaneLayout::bfmc();
  l.markings[1].width_m = 0.0;
  EXPECT_EQ(message(l), "layout.markings[1].width_m = 0: must be in (0, 0.5]");
  l = LaneLayout::bfmc();
  l.lane_count = 3;
  EXPECT_NE(message(l).find("layout.markings: has 3 entries"), std::string::npos);
  EXPECT_EQ(message(LaneLayout::bfmc()), "");
  Marking m;
  m.dash_off_m = -1;
  EXPECT_THROW(validate(m), std::invalid_argument);
}

// points at known stations and offsets must project back within 1 mm (we expect ~1e-12)
void expect_projects_back(const Road& road, double max_offset, bool with_hint) {
  const double len = road.length_m();
  int n = 0;
  for (double s = 0.0; s < len; s += 0.0371) {
    for (double d : {-max_offset, -0.5 * max_offset, -0.013, 0.0, 0.021, 0.6 * max_offset, max_offset}) {
      const Eigen::Vector2d q = road.point_at(s, d);
      std::optional<double> hint;
      if (with_hint) hint = s + 0.04;  // the previous tick's station is a little off
      const Frenet f = road.project(q, hint);
      double ds = std::abs(f.station_m - s);
      if (road.centerline().closed()) ds = std::min(ds, len - ds);
      ASSERT_LT(ds, 1e-3) << road.name() << " s " << s << " d " << d;
      ASSERT_NEAR(f.road_lateral_m, d, 1e-3) << road.name() << " s " << s << " d " << d;
      EXPECT_LT(ds, 1e-9);
      EXPECT_NEAR(f.road_lateral_m, d, 1e-9);
      EXPECT_NEAR(std::remainder(f.heading_rad - road.centerline().heading_at(f.station_m), 2 * kPi), 0.0, 1e-12);
      EXPECT_NEAR(f.curvature_1pm, road.centerline().curvature_at(f.station_m), 1e-12);
      EXPECT_NEAR(f.lateral_m, d - road.layout().lane_center_offset_m(0), 1e-12);
      ++n;
    }
  }
  EXPECT_GT(n, 50);
}

Road single(Segment seg, bool closed = false) {
  return Road(Centerline(Pose2{Eigen::Vector2d(0.3, -0.2), 0.4}, {seg}, closed), LaneLayout::bfmc(), "single");
}

TEST(RoadProject, ExactOnALine) {
  for (bool hint : {false, true}) expect_projects_back(single(Segment::line(4.0)), 0.5, hint);
}

TEST(RoadProject, ExactOnAnArc) {
  // offsets up to 0.45 m on a 0.6 m radius, both sides of the curve
  for (bool hint : {false, true}) {
    expect_projects_back(single(Segment::arc(3.0, 1.0 / 0.6)), 0.45, hint);
    expect_projects_back(single(Segment::arc(3.0, -1.0 / 0.6)), 0.45, hint);
  }
}

TEST(RoadProject, ExactOnAClothoid) {
  for (bool hint : {false, true}) {
    expect_projects_back(single(Segment::clothoid(2.0, -1.0, 1.6)), 0.45, hint);
    expect_projects_back(single(Segment::clothoid(1.2, 0.0, 2.0)), 0.4, hint);
  }
}

TEST(RoadProject, ExactOnLoopsAcrossSegmentBoundariesAndTheSeam) {
  for (const auto& name : preset_names()) {
    const Road road = preset(name);
    const double rmin = 1.0 / road.centerline().max_abs_curvature_1pm();
    for (bool hint : {false, true}) expect_projects_back(road, std::min(0.45, 0.9 * rmin), hint);
  }
  expect_projects_back(generate(GeneratorConfig{}, 7), 0.45, true);
}

TEST(RoadProject, HintFromTheOtherSideOfTheSeamAndFarAway) {
  const Road road = preset("oval");
  const double len = road.length_m();
  const Eigen::Vector2d q = road.point_at(0.02, -0.2);
  for (double hint : {len - 0.05, len, 0.0, -0.1, 0.5 * len, 3.0 * len}) {
    const Frenet f = road.project(q, hint);
    EXPECT_NEAR(f.station_m, 0.02, 1e-9) << "hint " << hint;
    EXPECT_NEAR(f.road_lateral_m, -0.2, 1e-9);
  }
  // just before the seam
  const Frenet f = road.project(road.point_at(len - 0.01, 0.1), 0.01);
  EXPECT_NEAR(f.station_m, len - 0.01, 1e-9);
}

TEST(RoadProject, OpenRouteClampsBeyondItsEnds) {
  const Road road(Centerline(Pose2{}, {Segment::line(2.0), Segment::arc(1.0, 1.0)}, false), LaneLayout::bfmc());
  const Frenet before = road.project(Eigen::Vector2d(-1.0, 0.1));
  EXPECT_EQ(before.station_m, 0.0);
  EXPECT_NEAR(before.road_lateral_m, 0.1, 1e-12);
  const Frenet after = road.project(road.centerline().end_point().position_m + Eigen::Vector2d(-0.5, 1.0), 2.5);
  EXPECT_NEAR(after.station_m, 3.0, 1e-12);
}

TEST(RoadProject, DrivingLaneOffset) {
  // the car's lateral offset is measured from the right lane's centre
  const Road road = preset("oval");
  const Pose2 lane = road.lane_pose_at(1.0);
  const Frenet f = road.project(lane.position_m, 1.0);
  EXPECT_NEAR(f.lateral_m, 0.0, 1e-12);
  EXPECT_NEAR(f.road_lateral_m, -0.185, 1e-12);
  EXPECT_NEAR(road.point_at(1.0, 0.3).y(), 0.3, 1e-12);  // the oval starts east-bound at the origin
}

TEST(RoadMarkings, DashesPlacedExactlyByStation) {
  const Road road = preset("paper_fig8");
  const double len = road.length_m();
  const double period = 0.09;
  int dashes = 0, solid = 0;
  double last_end = 0.0;
  for (const MarkingPiece& p : road.marking_pieces()) {
    ASSERT_EQ(p.left_edge.size(), p.right_edge.size());
    ASSERT_GE(p.left_edge.size(), 2u);
    const double off = road.layout().marking_offset_m(p.marking);
    if (p.marking == 1) {
      ++dashes;
      const double k = p.station_begin_m / period;
      EXPECT_NEAR(k, std::round(k), 1e-9);
      EXPECT_NEAR(p.station_end_m - p.station_begin_m, 0.045, 1e-12);
      last_end = std::max(last_end, p.station_end_m);
    } else {
      ++solid;
      EXPECT_EQ(p.station_begin_m, 0.0);
      EXPECT_EQ(p.station_end_m, len);
    }
    // edges lie at the marking's offset +- half its width, first and last at the piece's ends
    const Frenet a = road.project(p.left_edge.front(), p.station_begin_m);
    EXPECT_NEAR(a.road_lateral_m, off + 0.01, 1e-9);
    const Frenet b = road.project(p.right_edge.back(), p.station_end_m);
    EXPECT_NEAR(b.road_lateral_m, off - 0.01, 1e-9);
    double ds = std::abs(b.station_m - p.station_end_m);
    EXPECT_LT(std::min(ds, len - ds), 1e-9);
  }
  EXPECT_EQ(solid, 2);
  // every dash fits, and the seam gap is at least half a gap
  EXPECT_EQ(dashes, static_cast<int>(std::floor((len - 0.045 - 0.0225) / period)) + 1);
  EXPECT_LE(last_end, len - 0.0225 + 1e-12);
}

TEST(RoadMarkings, OpenRouteClipsTheLastDash) {
  const Road road(Centerline(Pose2{}, {Segment::line(1.0)}, false), LaneLayout::bfmc());
  double max_end = 0.0;
  for (const MarkingPiece& p : road.marking_pieces()) {
    if (p.marking == 1) max_end = std::max(max_end, p.station_end_m);
  }
  // dashes at 0, 0.09, ..., 0.99: the last one is cut at the route's end
  EXPECT_DOUBLE_EQ(max_end, 1.0);
  LaneLayout none = LaneLayout::bfmc();
  none.markings[1].style = MarkingStyle::None;
  EXPECT_EQ(Road(road.centerline(), none).marking_pieces().size(), 2u);
}

TEST(RoadSampling, ChordErrorBelowTolerance) {
  const Road road = preset("sharp_turns");
  const double tol = 0.0005;
  for (double d : {-0.3, 0.0, 0.3}) {
    const auto pts = road.sample_offset(d, 0.0, road.length_m(), tol);
    ASSERT_GT(pts.size(), 10u);
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Frenet f = road.project(0.5 * (pts[i] + pts[i + 1]));
      worst = std::max(worst, std::abs(f.road_lateral_m - d));
    }
    EXPECT_LT(worst, tol * 1.01) << "offset " << d;
    EXPECT_LT((pts.front() - pts.back()).norm(), 1e-9);  // a closed loop ends where it starts
  }
  // beyond the seam on a loop: stations wrap
  const auto wrapped = road.sample_offset(0.0, road.length_m() - 0.5, road.length_m() + 0.5);
  EXPECT_LT((wrapped.back() - road.point_at(0.5, 0.0)).norm(), 1e-12);
}

// The tightest bend of a lane: inside a left turn a lane left of the centre has the radius
// minus its offset, a right turn adds it; a straight road has none.
TEST(RoadBends, TightestBendOfALaneIsTheRadiusLessItsOffsetInside) {
  const Road left(Centerline(Pose2{}, {Segment::line(1.0), Segment::clothoid(0.2, 0.0, 1.25), Segment::arc(1.0, 1.25),
                                       Segment::clothoid(0.2, 1.25, 0.0), Segment::line(1.0)}, false),
                  LaneLayout::bfmc());
  const TightestBend in = tightest_bend(left, 0.185), out = tightest_bend(left, -0.185);
  EXPECT_NEAR(in.radius_m, 0.8 - 0.185, 1e-12);
  EXPECT_NEAR(in.station_m, 1.2, 1e-12);  // where the arc starts
  EXPECT_TRUE(in.left);
  EXPECT_NEAR(out.radius_m, 0.8 + 0.185, 1e-12);
  const Road right(Centerline(Pose2{}, {Segment::line(1.0), Segment::arc(1.0, -2.0)}, false), LaneLayout::bfmc());
  EXPECT_NEAR(tightest_bend(right, -0.185).radius_m, 0.5 - 0.185, 1e-12);
  EXPECT_FALSE(tightest_bend(right, -0.185).left);
  EXPECT_NEAR(tightest_bend(right, -0.6).radius_m, 0.0, 1e-12);  // folds on itself
  const Road straight(Centerline(Pose2{}, {Segment::line(2.0)}, false), LaneLayout::bfmc());
  EXPECT_TRUE(std::isinf(tightest_bend(straight, 0.185).radius_m));
}

}  // namespace
}  // namespace auriga::tracks
