// The shipped model (stack/models/signs_yolo.onnx) through the yolo_onnx backend on frames the
// renderer makes: each of the nine BFMC signs, about 0.8 m ahead on the right, is found with
// its class and a box that overlaps the renderer's truth box (IoU > 0.5) at score 0.25
// (Ultralytics' default confidence), and so is a traffic light in each of its three states; on
// the CPU. In the default run (labels stack, model; under a second): every shipped model since
// session 6 finds all 12 classes (session 5's 12-epoch one called stop no_entry); retraining
// must keep it so.
#include <algorithm>
#include <filesystem>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "auriga/render/renderer.hpp"
#include "auriga/render/scene.hpp"
#include "auriga/stack/signs.hpp"
#include "auriga/tracks/generator.hpp"
#include "test_support.hpp"

using namespace auriga;

namespace {

double iou(const cv::Rect2f& a, const cv::Rect2f& b) {
  const float inter = (a & b).area();
  return inter / (a.area() + b.area() - inter);
}

}  // namespace

TEST(YoloSignModel, ShippedModelFindsEachClassInRenderedFrames) {
  stack::SignsConfig c;
  c.enabled = true;
  c.backend = stack::SignBackend::YoloOnnx;
  c.model = (test::source_dir() / "stack/models/signs_yolo.onnx").string();
  c.score_threshold = 0.25;
  auto det = stack::make_sign_detector(c);
  ASSERT_EQ(det->class_names().size(), 12u);

  const tracks::Road road = tracks::preset("oval");
  // one sign of each type and a light in each state, spread evenly around the loop
  auto props = render::roadside_signs(road, 12, 1.0, 0.0);
  for (int k = 9; k < 12; ++k) {
    props[static_cast<std::size_t>(k)].kind = tracks::PropKind::TrafficLight;
    props[static_cast<std::size_t>(k)].light = static_cast<tracks::LightMode>(k - 9);
  }
  render::Renderer renderer(render::RendererConfig{}, road, props);
  for (std::size_t i = 0; i < props.size(); ++i) {
    const auto& sign = props[i];
    const int type = static_cast<int>(i);  // the class table: nine signs in order, then red, yellow, green
    SCOPED_TRACE(std::string(stack::sign_class_names()[static_cast<std::size_t>(type)]));
    // the camera in the lane 0.8 m before the sign's station
    const double s_sign = road.project(Eigen::Vector2d(sign.x_m, sign.y_m)).station_m;
    const double s = road.centerline().normalize_station(s_sign - 0.8);
    const tracks::Pose2 lane = road.lane_pose_at(s);
    const render::VehiclePose pose{.x_m = lane.position_m.x(), .y_m = lane.position_m.y(), .yaw_rad = lane.heading_rad};
    const cv::Mat frame = renderer.render(pose, 1);
    const render::FrameTruth truth = renderer.truth(pose);
    const auto it = std::find_if(truth.signs.begin(), truth.signs.end(),
                                 [&](const render::SignBox& b) { return b.prop_id == sign.id; });
    ASSERT_NE(it, truth.signs.end()) << "the sign is not in view";
    const cv::Rect2f want(it->box);
    const auto found = det->detect(frame, 0.0);
    double best = 0;
    std::string seen;
    for (const auto& d : found) {
      if (d.class_id == type) best = std::max(best, iou(d.box, want));
      seen += " " + det->class_names()[static_cast<std::size_t>(d.class_id)] + " (score " + std::to_string(d.score) +
              ", IoU " + std::to_string(iou(d.box, want)) + ")";
    }
    EXPECT_GT(best, 0.5) << found.size() << " detections:" << seen;
  }
}
