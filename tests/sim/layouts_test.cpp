// Closed loop on every shipped lane layout (scenarios/layouts/, issue 17): a single lane, 0.30
// and 0.45 m lanes, the highway layout at 0.9 m/s, the middle of three lanes. Short runs of the
// first generator seed; the 10-seed sweeps are scenarios/sweeps/layout_*.yaml (docs/results.md).
#include <gtest/gtest.h>

#include "sim_fixture.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

using test::SimFixture;

Metrics run_layout(const std::string& name, double seconds, const std::vector<std::string>& set = {}) {
  std::vector<std::string> overrides = set;
  overrides.push_back("outputs.plot=false");
  overrides.push_back("outputs.track_png=false");
  SimFixture f(auriga::test::read_file(auriga::test::source_dir() / "scenarios" / "layouts" / (name + ".yaml")), overrides);
  f.run_for(seconds);
  EXPECT_EQ(f.last().state, "drive") << name;
  return f.metrics();
}

class Layout : public ::testing::TestWithParam<const char*> {};

// each layout's stack geometry comes from the road and the lane identity holds through its turns
TEST_P(Layout, StaysInLaneThroughItsFirstTurns) {
  const Metrics m = run_layout(GetParam(), 15.0);
  EXPECT_EQ(m.lane_departures, 0);
  EXPECT_LT(m.rms_lateral_m, 0.02);
  EXPECT_FALSE(m.stopped_by_failsafe);
}

INSTANTIATE_TEST_SUITE_P(Shipped, Layout,
                         ::testing::Values("single_lane", "lanes_030", "lanes_045", "highway", "three_lanes"));

// The issue's failing case: a single-lane loop whose left turn of 0.65 m (seed 5) showed the lone
// marking to the tracker as the other one; each frame on its own the distance estimate jumps
// by 25 cm, the car leaves the road and the failsafe stops it. The lane identity across frames
// keeps it on the road, and so does, frame by frame, the road's marking pattern (the paint, or
// the nothing, one lane width beside the lone marking); with neither it leaves.
TEST(Layouts, SingleLaneLeftTurnNeedsTheLaneIdentityOrTheMarkingPattern) {
  const std::vector<std::string> road = {"track.seed=5", "track.generator.min_lane_radius_m=0"};
  std::vector<std::string> identity_only = road;
  identity_only.push_back("stack.lanes.fit.road_markings=''");
  const Metrics with = run_layout("single_lane", 20.0, identity_only);
  EXPECT_EQ(with.lane_departures, 0);
  EXPECT_LT(with.rms_lateral_m, 0.02);
  std::vector<std::string> pattern_only = road;
  pattern_only.push_back("stack.lanes.identity.enabled=false");
  pattern_only.push_back("stack.fusion.mixup_max_s=0");
  const Metrics pattern = run_layout("single_lane", 20.0, pattern_only);
  EXPECT_EQ(pattern.lane_departures, 0);
  EXPECT_LT(pattern.rms_lateral_m, 0.02);
  std::vector<std::string> without = pattern_only;
  without.push_back("stack.lanes.fit.road_markings=''");
  // and the paper's ribbon (first square looking straight ahead, 0.12 m pear): with the
  // simulator's (session 8: sloped start) the lone marking's track alone holds this turn (0 departures, 1.1 cm)
  without.push_back("stack.lanes.ribbon.start_along_slope=false");
  without.push_back("stack.lanes.ribbon.ribbon_ahead_m=0.12");
  // and session 8's 4 cm cleared along the view's side: with the side kept (session 9) the other
  // marking is seen where it runs along it, and the lone marking's turn holds on its own too
  // (0 departures, 1.09 cm)
  without.push_back("stack.lanes.preprocess.binarize.view_border_m=0.04");
  SimFixture f(auriga::test::read_file(auriga::test::source_dir() / "scenarios" / "layouts" / "single_lane.yaml"), without);
  f.run_for(20.0);
  EXPECT_GE(f.metrics().lane_departures, 1);
  EXPECT_GT(f.metrics().rms_lateral_m, 0.05);
}

// why: a highway section has wider lanes and lines (0.41 m centre to centre, 4 cm); a stack
// still reading the city's 0.37 m there places the lane from one marking 2 cm off and takes
// the wrong template; the simulator hands the stack the road's geometry where it looks
TEST(Layouts, TheStacksLaneGeometryFollowsAHighwaySection) {
  SimFixture f(R"(name: highway_section
track:
  preset: paper_fig8
  features:
    highway:
      - {station_m: 1.5, length_m: 1.0}
start:
  station_m: 0.5
)");
  auto width = [&] { return f.runner().stack().lanes().lane_geometry().lane_width_m; };
  f.run_for(0.5);
  EXPECT_NEAR(width(), 0.37, 1e-9);
  f.run_for(2.0);  // the view's near edge (0.5 m ahead of the rear axle) inside the section
  EXPECT_NEAR(width(), 0.41, 1e-9);
  EXPECT_NEAR(f.runner().stack().lanes().lane_geometry().marking_width_m, 0.04, 1e-9);
  f.run_for(3.0);  // past it
  EXPECT_NEAR(width(), 0.37, 1e-9);
  std::string events;
  for (const auto& r : f.records()) events += r.events + ";";
  EXPECT_NE(events.find("lane_geometry:highway"), std::string::npos);
  EXPECT_NE(events.find("lane_geometry:road"), std::string::npos);
  EXPECT_EQ(f.metrics().lane_departures, 0);
}

}  // namespace
}  // namespace auriga::sim
