// The shipped model (stack/models/signs_yolo.onnx) through the yolo_onnx backend on frames the
// renderer makes: each of the nine BFMC signs, about 0.8 m ahead on the right, is found with
// its class and a box that overlaps the renderer's truth box, on the CPU.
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

TEST(YoloSignModel, ShippedModelFindsEachSignClassInRenderedFrames) {
  stack::SignsConfig c;
  c.enabled = true;
  c.backend = stack::SignBackend::YoloOnnx;
  c.model = (test::source_dir() / "stack/models/signs_yolo.onnx").string();
  auto det = stack::make_sign_detector(c);
  ASSERT_EQ(det->class_names().size(), 12u);

  const tracks::Road road = tracks::preset("oval");
  // one sign of each type, spread evenly around the loop
  const auto props = render::roadside_signs(road, 9, 1.0, 0.0);
  render::Renderer renderer(render::RendererConfig{}, road, props);
  for (const auto& sign : props) {
    const int type = static_cast<int>(sign.sign);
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
    for (const auto& d : found)
      if (d.class_id == type) best = std::max(best, iou(d.box, want));
    EXPECT_GT(best, 0.5) << found.size() << " detections";
  }
}
