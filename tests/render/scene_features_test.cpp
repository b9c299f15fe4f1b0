// Road features in the rendered frame: stop lines, zebra stripes and bay lines are white where
// the camera model projects them, the mat between them dark, and the truth ids name them.
#include <gtest/gtest.h>

#include "auriga/render/renderer.hpp"
#include "auriga/tracks/features.hpp"
#include "auriga/tracks/generator.hpp"

namespace auriga::render {
namespace {

struct Probe {
  const char* what;
  double station_m, lateral_m;  // road coordinates of a point on the ground
  bool paint;                   // expected white (else the dark mat)
  int id;                       // expected object id (0: the mat)
};

TEST(SceneFeatures, StopLineZebraAndBayLinesArePaintedWhereTracksPutsThem) {
  tracks::RoadFeatures f;
  f.stop_lines.push_back({.station_m = 1.5});
  f.crosswalks.push_back({.station_m = 2.2});
  tracks::ParkingZone z;
  z.station_m = 3.0;
  z.line_width_m = 0.05;  // a transverse line 1 m ahead spans a few pixels
  f.parking.push_back(z);
  for (auto* s : {&f.stop_lines[0].sign, &f.crosswalks[0].sign, &f.parking[0].sign}) s->enabled = false;
  const tracks::Road road = tracks::preset("paper_fig8").with_features(f);
  RendererConfig c;
  c.lighting.noise_sigma = 0;
  Renderer r(c, road, tracks::feature_props(road));
  const int stop_id = static_cast<int>(kFeaturePaintIdBase) + static_cast<int>(tracks::FeatureKind::StopLine);
  const int zebra_id = static_cast<int>(kFeaturePaintIdBase) + static_cast<int>(tracks::FeatureKind::Crosswalk);
  const int bay_id = static_cast<int>(kFeaturePaintIdBase) + static_cast<int>(tracks::FeatureKind::ParkingLine);
  // zebra stripes of the right lane: five 3 cm stripes from -0.34 m, 4 cm apart
  const std::vector<Probe> probes = {
      {"stop line", 1.51, -0.185, true, stop_id},
      {"before the stop line", 1.45, -0.185, false, 0},
      {"zebra stripe 2", 2.4, -0.34 + 2 * 0.07 + 0.015, true, zebra_id},
      {"gap after zebra stripe 2", 2.4, -0.34 + 2 * 0.07 + 0.05, false, 0},
      {"bay end line 0", 3.025, -0.555, true, bay_id},
      {"bay 0", 3.40, -0.555, false, 0},
      {"outer bay line", 3.60, -0.755, true, bay_id},
  };
  for (const Probe& q : probes) {
    // the car in its lane with the probe 1 m ahead of the camera (0.2 m ahead of the rear axle)
    const tracks::Pose2 p = road.lane_pose_at(q.station_m - 1.2);
    const VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    const cv::Mat frame = r.render(pose, 0);
    const FrameTruth truth = r.truth(pose);
    const Eigen::Vector2d w = road.point_at(q.station_m, q.lateral_m);
    Eigen::Vector2d px;
    ASSERT_TRUE(r.camera().project({w.x(), w.y(), 0.0}, pose, &px)) << q.what;
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    ASSERT_TRUE(u >= 0 && v >= 0 && u < frame.cols && v < frame.rows) << q.what << " at " << px.transpose();
    const cv::Vec3b bgr = frame.at<cv::Vec3b>(v, u);
    const int grey = (bgr[0] + bgr[1] + bgr[2]) / 3;
    if (q.paint) EXPECT_GT(grey, 170) << q.what << " at " << u << "," << v;
    else EXPECT_LT(grey, 110) << q.what << " at " << u << "," << v;
    EXPECT_EQ(truth.object_ids.at<std::int32_t>(v, u), q.id) << q.what;
    EXPECT_EQ(truth.marking_labels.at<std::uint8_t>(v, u), 0) << q.what << ": not a lane marking";
  }
}

// Inside a highway section the edge line is the highway's (4 cm at 0.41 m), outside the city's.
TEST(SceneFeatures, HighwaySectionPaintsTheHighwayEdgeLine) {
  tracks::RoadFeatures f;
  f.highway.push_back({.station_m = 3.0, .length_m = 3.0});
  f.highway[0].sign.enabled = false;
  const tracks::Road road = tracks::preset("paper_fig8").with_features(f);
  RendererConfig c;
  c.lighting.noise_sigma = 0;
  Renderer r(c, road, {});
  const std::vector<Probe> probes = {
      {"highway edge", 4.5, -0.41, true, 1},      {"city edge inside the highway", 4.5, -0.365, false, 0},
      {"city edge", 2.0, -0.37, true, 1},         {"highway edge outside it", 2.0, -0.415, false, 0},
  };
  for (const Probe& q : probes) {
    const tracks::Pose2 p = road.lane_pose_at(q.station_m - 1.2);
    const VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    const cv::Mat frame = r.render(pose, 0);
    const Eigen::Vector2d w = road.point_at(q.station_m, q.lateral_m);
    Eigen::Vector2d px;
    ASSERT_TRUE(r.camera().project({w.x(), w.y(), 0.0}, pose, &px)) << q.what;
    const cv::Vec3b bgr = frame.at<cv::Vec3b>(static_cast<int>(std::lround(px.y())), static_cast<int>(std::lround(px.x())));
    const int grey = (bgr[0] + bgr[1] + bgr[2]) / 3;
    if (q.paint) EXPECT_GT(grey, 170) << q.what;
    else EXPECT_LT(grey, 110) << q.what;
  }
}

// A road without features builds the scene it always did: no overlay strips, no extra mat.
TEST(SceneFeatures, RoadWithoutFeaturesBuildsTheSameScene) {
  const tracks::Road plain = tracks::preset("oval");
  const Scene a = build_scene(plain, {}), b = build_scene(plain.with_features({}), {});
  ASSERT_EQ(a.batches.size(), b.batches.size());
  ASSERT_EQ(a.paint.size(), b.paint.size());
  for (const auto& p : a.paint) EXPECT_FALSE(p.overlay);
}

}  // namespace
}  // namespace auriga::render
