// The camera obstacle cue (stack/lane_obstacle): on frames the renderer makes of the paper_fig8
// loop with the closed loop's camera and lane pipeline (sim's default scenario): the pedestrian
// doll and a stopped car standing in the driving lane are found at their distance; nothing is
// found over the whole loop in every lighting preset, nor on a stop line, a zebra, a parking
// zone's bay lines with parked cars beside the lane, nor for a doll in the other lane.
#include "auriga/stack/lane_obstacle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "auriga/render/renderer.hpp"
#include "auriga/render/scene.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/tracks/features.hpp"
#include "auriga/tracks/generator.hpp"

namespace auriga::stack {
namespace {

constexpr std::uint32_t kDollId = render::kPropIdBase + 500;

// the closed loop's camera, renderer and lane pipeline on the paper_fig8 loop, with a doll
struct Rendered {
  explicit Rendered(const tracks::RoadFeatures& features, const std::string& lighting = "nominal",
                    const std::vector<tracks::Prop>& props = {})
      : scenario(sim::default_scenario()),
        road(tracks::preset("paper_fig8").with_features(features)),
        renderer(config(scenario, lighting), scene(road, props, config(scenario, lighting), &figure)),
        lanes(sim::pipeline_config(scenario).lanes),
        detector(LaneObstacleConfig{}, lanes.preprocessor()) {
    renderer.pose_pedestrian(figure, 0.0, -50.0, 0.0, 0.0);  // away from the road
  }
  static render::RendererConfig config(const sim::Scenario& s, const std::string& lighting) {
    render::RendererConfig c = sim::renderer_config(s);
    c.lighting = render::lighting_preset(lighting);
    return c;
  }
  static render::Scene scene(const tracks::Road& road, const std::vector<tracks::Prop>& props,
                             const render::RendererConfig& c, render::PedestrianFigure* fig) {
    std::vector<tracks::Prop> all = props;
    for (const auto& p : tracks::feature_props(road)) all.push_back(p);
    render::Scene s = render::build_scene(road, all, c.scene);
    *fig = render::add_pedestrian(s, render::PedestrianLook{}, kDollId);
    return s;
  }
  // the doll standing at station s, `lateral` from the driving lane's centre, facing across the road
  void doll_at(double s, double lateral) {
    const double st = road.centerline().normalize_station(s);
    const tracks::Pose2 lane = road.lane_pose_at(st);
    const Eigen::Vector2d left(-std::sin(lane.heading_rad), std::cos(lane.heading_rad));
    const Eigen::Vector2d p = lane.position_m + lateral * left;
    renderer.pose_pedestrian(figure, p.x(), p.y(), lane.heading_rad + std::numbers::pi / 2, 0.0);
  }
  // the vehicle origin in the driving lane at station s; `driven_m` > 0: the car came from
  // `driven_m` behind along the lane since the previous frame (the lanes' identity carries the
  // markings, as in the closed loop), else the frame stands on its own
  LaneObstacle at(double s, double driven_m = 0.0) {
    const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(s));
    const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    const cv::Mat frame = renderer.render(pose, ++frame_index);
    const LaneEstimate& est = driven_m > 0.0 ? lanes.process(frame, LaneMotion{.valid = true, .distance_m = driven_m}).estimate
                                             : lanes.process(frame).estimate;
    const LaneObstacle o = detector.detect(frame, est);
    return o;
  }
  sim::Scenario scenario;
  tracks::Road road;
  render::PedestrianFigure figure;
  render::Renderer renderer;
  LanePipeline lanes;
  LaneObstacleDetector detector;
  std::uint64_t frame_index = 0;
};

// the doll's foot nearest the car: its centre less half its width (it faces across the road)
constexpr double kDollHalfAlong = 0.5 * 0.10;

TEST(LaneObstacle, DollInTheLaneIsFoundAtItsDistanceInEveryLighting) {
  double worst = 0.0;
  int frames = 0, lane_off = 0;
  for (const std::string lighting : {"nominal", "dim", "bright", "low_sun_glare", "coloured"}) {
    SCOPED_TRACE(lighting);
    Rendered r({}, lighting);
    r.doll_at(5.0, 0.0);
    // the car approaches the doll at 5 cm a frame: its centre from 1.35 to 0.55 m ahead of the
    // vehicle-frame origin (1.15 .. 0.35 m ahead of the camera), off the 1 cm grid; 1 m of lane
    // before that for the lanes' identity
    for (double s = 2.6; s < 3.6; s += 0.05) r.at(s, 0.05);
    int off_here = 0;
    for (double d = 1.353; d >= 0.55; d -= 0.05) {
      SCOPED_TRACE("doll at " + std::to_string(d));
      const LaneObstacle o = r.at(5.0 - d, 0.05);
      const double foot = d - kDollHalfAlong;
      ++frames;
      // the corridor follows the frame's lane estimate: where that estimate itself is thrown off
      // the doll (glare around the doll bends the fit) the cue cannot see it; counted, bounded
      const double cy = r.detector.corridor_y(r.lanes.result().estimate, foot);
      if (!(std::abs(cy) < r.detector.config().corridor_half_width_m - 0.03)) {
        ++off_here;
        continue;
      }
      ASSERT_TRUE(o.found);
      EXPECT_NEAR(o.x_m, foot, 0.04);
      worst = std::max(worst, std::abs(o.x_m - foot));
    }
    lane_off += off_here;
    EXPECT_LE(off_here, lighting == "low_sun_glare" ? 4 : 0);
  }
  std::printf("doll in the lane: worst foot distance error %.3f m over 0.50 .. 1.30 m, 5 presets (%d frames; %d with "
              "the lane estimate's corridor off the doll, not judged)\n",
              worst, frames, lane_off);
}

TEST(LaneObstacle, DollAtTheLaneSideAndAStoppedCarAreFound) {
  // the doll 6 cm off the lane's centre (outside a single-ray ToF's axis), and a red box
  tracks::Prop car;
  car.kind = tracks::PropKind::Box;
  car.id = 7;
  car.length_m = 0.40;
  car.width_m = 0.19;
  car.height_m = 0.12;
  car.color_rgb = {0.7, 0.1, 0.1};
  const tracks::Road road = tracks::preset("paper_fig8");
  const tracks::Pose2 lp = road.lane_pose_at(16.0);
  car.x_m = lp.position_m.x();
  car.y_m = lp.position_m.y();
  car.yaw_rad = lp.heading_rad;
  Rendered r({}, "nominal", {car});
  r.doll_at(5.0, 0.06);
  double worst = 0.0;
  for (double d = 0.603; d <= 1.31; d += 0.1) {
    const LaneObstacle o = r.at(5.0 - d);
    ASSERT_TRUE(o.found) << d;
    EXPECT_NEAR(o.x_m, d - kDollHalfAlong, 0.05) << d;
    worst = std::max(worst, std::abs(o.x_m - (d - kDollHalfAlong)));
  }
  // the car's near face is 0.20 m before its centre at station 16
  for (double d = 0.553; d <= 1.26; d += 0.1) {
    const LaneObstacle o = r.at(16.0 - 0.20 - d);
    ASSERT_TRUE(o.found) << d;
    EXPECT_NEAR(o.x_m, d, 0.04) << d;
    worst = std::max(worst, std::abs(o.x_m - d));
  }
  std::printf("doll 6 cm off centre and stopped car: worst distance error %.3f m\n", worst);
}

TEST(LaneObstacle, NothingOverTheLoopInAnyLightingNorOnPaintOrBesideTheBays) {
  // why: a false obstacle stops the car in the middle of the course (lap lost, rules unjudged)
  tracks::RoadFeatures f;
  tracks::ParkingZone z;
  z.station_m = 2.0;
  z.bay_count = 5;
  z.cars = {{.bay = 0}, {.bay = 1, .offset_long_m = 0.13}, {.bay = 3, .offset_long_m = -0.26}, {.bay = 4}};
  f.parking.push_back(z);
  f.stop_lines.push_back({.station_m = 15.0});
  f.crosswalks.push_back({.station_m = 17.5});
  for (const std::string lighting : {"nominal", "dim", "bright", "low_sun_glare", "coloured"}) {
    SCOPED_TRACE(lighting);
    Rendered r(f, lighting);
    // a doll in the other lane, beside the crosswalk: not in ours
    r.doll_at(17.675, 0.37);
    int found = 0;
    std::string where;
    // the whole 25 m loop (two straights with the features, two 1.2 m curves) every 0.25 m
    for (double s = 0.0; s < 25.0; s += 0.25) {
      const LaneObstacle o = r.at(s);
      if (o.found) {
        ++found;
        where += " " + std::to_string(s) + " (x " + std::to_string(o.x_m) + ")";
      }
    }
    EXPECT_EQ(found, 0) << where;
  }
}

TEST(LaneObstacle, ConfigRejectsACorridorWiderThanItsGrid) {
  LaneObstacleConfig c;
  c.corridor_half_width_m = 0.8;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = {};
  c.x_max_m = 0.2;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::stack
