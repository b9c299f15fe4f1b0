// The robot-facing facade: frames in, commands out, failsafe on a dark camera.
#include "auriga/stack/pipeline.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace auriga::stack {
namespace {

// A camera frame of a straight two-lane BFMC road seen by the default camera, the car
// `offset_m` left of its lane centre and rotated `heading_rad` left of the road: every pixel
// is traced to the ground with the camera model's homography.
cv::Mat straight_road_frame(const CameraModel& cam, double offset_m, double heading_rad) {
  const cv::Matx33d image_to_ground = ground_homography(cam).inv();
  cv::Mat img(cam.height, cam.width, CV_8UC3, cv::Scalar(90, 90, 90));
  const double pitch = 0.37;  // centre to centre of the markings
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      cv::Vec3d g = image_to_ground * cv::Vec3d(c, r, 1.0);
      if (g[2] <= 0) continue;
      const double xv = g[0] / g[2], yv = g[1] / g[2];
      if (xv < 0.0 || xv > 6.0) continue;
      // vehicle frame -> road frame (road x along the lane, y left of the lane centre)
      const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
      const double yr = offset_m + sh * xv + ch * yv;
      const double xr = ch * xv - sh * yv;
      cv::Vec3b colour(35, 35, 38);
      for (int m = -1; m <= 1; m += 2) {
        if (std::abs(yr - m * pitch / 2.0) < 0.01) colour = {235, 235, 235};
      }
      // dashed centre line of the left lane's far side
      if (std::abs(yr - 3.0 * pitch / 2.0) < 0.01 && std::fmod(xr + 10.0, 0.09) < 0.045)
        colour = {235, 235, 235};
      img.at<cv::Vec3b>(r, c) = colour;
    }
  }
  return img;
}

PipelineConfig config() {
  PipelineConfig c;
  c.cruise_speed_mps = 0.5;
  c.failsafe.lost_timeout_s = 0.3;
  c.failsafe.decel_mps2 = 1.0;
  return c;
}

// Feeds the fusion a standing car so that the fused estimate is valid.
void feed_sensors(Pipeline& p, double t, double heading) {
  p.on_imu({t, heading, 0.0});
  p.on_encoder({t, 0.0, 0.0});
}

TEST(Pipeline, CentredCarDrivesStraightAtCruiseSpeed) {
  Pipeline p(config());
  const auto& cam = p.config().lanes.preprocess.camera;
  const cv::Mat frame = straight_road_frame(cam, 0.0, 0.0);
  feed_sensors(p, 0.0, 0.0);
  EXPECT_EQ(p.step(0.0).speed_mps, 0.0) << "no lane seen yet: waiting";
  EXPECT_EQ(p.telemetry().state, DriveState::Waiting);
  p.on_camera(0.0, frame);
  feed_sensors(p, 0.01, 0.0);
  const Command cmd = p.step(0.01);
  ASSERT_TRUE(p.telemetry().lane_valid) << to_string(p.telemetry().lane_quality);
  EXPECT_EQ(p.telemetry().state, DriveState::Drive);
  EXPECT_NEAR(p.telemetry().vision_distance_m, 0.0, 0.01);
  EXPECT_NEAR(p.telemetry().vision_angle_rad, 0.0, 0.02);
  EXPECT_DOUBLE_EQ(cmd.speed_mps, 0.5);
  EXPECT_NEAR(cmd.steer_rad, 0.0, 0.05);
}

TEST(Pipeline, CarLeftOfTheMidlineSteersRight) {
  // 6 cm left of the midline: the distance error is positive and the steering negative
  Pipeline p(config());
  const cv::Mat frame = straight_road_frame(p.config().lanes.preprocess.camera, 0.06, 0.0);
  feed_sensors(p, 0.0, 0.0);
  p.on_camera(0.0, frame);
  feed_sensors(p, 0.01, 0.0);
  const Command cmd = p.step(0.01);
  ASSERT_TRUE(p.telemetry().lane_valid);
  EXPECT_NEAR(p.telemetry().vision_distance_m, 0.06, 0.015);
  EXPECT_LT(cmd.steer_rad, -0.05);
}

TEST(Pipeline, DarkCameraTriggersFailsafeThenStops) {
  // why: a lost lane must never leave the car driving blind at full speed
  Pipeline p(config());
  const cv::Mat road = straight_road_frame(p.config().lanes.preprocess.camera, 0.0, 0.0);
  const cv::Mat dark(road.size(), road.type(), cv::Scalar::all(0));
  double t = 0.0;
  for (int i = 0; i < 30; ++i, t += 0.01) {  // 0.3 s of good frames at 33 Hz
    feed_sensors(p, t, 0.0);
    if (i % 3 == 0) p.on_camera(t, road);
    p.step(t);
  }
  ASSERT_EQ(p.telemetry().state, DriveState::Drive);
  const double dark_from = t;
  double failsafe_at = -1.0, stopped_at = -1.0;
  for (int i = 0; i < 200; ++i, t += 0.01) {
    feed_sensors(p, t, 0.0);
    if (i % 3 == 0) p.on_camera(t, dark);
    const Command c = p.step(t);
    if (failsafe_at < 0 && p.telemetry().state == DriveState::Failsafe) failsafe_at = t;
    if (stopped_at < 0 && p.telemetry().state == DriveState::Stopped) {
      stopped_at = t;
      EXPECT_EQ(c.speed_mps, 0.0);
    }
  }
  EXPECT_FALSE(p.telemetry().lane_valid);
  // the last good frame was at most 0.03 s before the dark ones: failsafe within timeout + a frame
  ASSERT_GT(failsafe_at, 0.0);
  EXPECT_NEAR(failsafe_at - dark_from, 0.3, 0.05);
  // 0.5 m/s at 1 m/s^2: stopped 0.5 s later
  ASSERT_GT(stopped_at, 0.0);
  EXPECT_NEAR(stopped_at - failsafe_at, 0.5, 0.03);
  EXPECT_EQ(p.telemetry().command.speed_mps, 0.0);
}

TEST(Pipeline, PublishesEachStateChangeAndEmittedEventOnceAtTheNextStep) {
  // why: the run's record (events.csv) and the robot's log must see every decision exactly once
  Pipeline p(config());
  const cv::Mat road = straight_road_frame(p.config().lanes.preprocess.camera, 0.0, 0.0);
  std::vector<StackEvent> seen;
  double t = 0.0;
  for (int i = 0; i < 30; ++i, t += 0.01) {
    feed_sensors(p, t, 0.0);
    if (i % 3 == 0) p.on_camera(t, road);
    if (i == 10) p.emit({.stamp_s = t, .source = "test", .what = "mark", .cause = "a caller's event"});
    p.step(t);
    seen.insert(seen.end(), p.telemetry().events.begin(), p.telemetry().events.end());
  }
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].source, "pipeline");
  EXPECT_EQ(seen[0].what, "state:drive");
  EXPECT_EQ(seen[1].what, "mark");
  EXPECT_NEAR(seen[1].stamp_s, 0.10, 1e-9);
  p.reset();
  p.emit({.stamp_s = t, .source = "test", .what = "dropped"});
  p.reset();  // a reset forgets what was not yet published
  p.step(t);
  EXPECT_TRUE(p.telemetry().events.empty());
}

TEST(Pipeline, RejectsBadConfigNamingTheField) {
  PipelineConfig c = config();
  c.failsafe.lost_timeout_s = 0.0;
  try {
    validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("failsafe.lost_timeout_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace auriga::stack
