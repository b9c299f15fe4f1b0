// Renderer on prop-only scenes: the rendered image agrees with the camera model.
#include "auriga/render/renderer.hpp"
#include "auriga/tracks/generator.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <initializer_list>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_support.hpp"

namespace auriga::render {
namespace {

using tracks::Prop;
using tracks::PropKind;

// 2 x 2 cm white tiles, 1 mm thick, on a dark floor
std::vector<Prop> marker_grid() {
  std::vector<Prop> props;
  int id = 1;
  for (double x : {0.5, 0.8, 1.2, 1.8}) {
    for (double y : {-0.4, -0.15, 0.0, 0.2, 0.45}) {
      if (std::abs(y) > 0.35 * x) continue;  // keep inside the field of view
      Prop p;
      p.kind = PropKind::Box;
      p.id = id++;
      p.x_m = x;
      p.y_m = y;
      p.yaw_rad = 0.3 * x;
      p.length_m = p.width_m = 0.02;
      p.height_m = 0.001;
      p.color_rgb = {1, 1, 1};
      props.push_back(p);
    }
  }
  return props;
}

RendererConfig marker_config() {
  RendererConfig c;
  c.msaa_samples = 4;  // the far markers are a few pixels wide: centroids need their edges smooth
  c.lighting.noise_sigma = 0;
  c.scene.ground_rgb = {0.01, 0.01, 0.01};
  return c;
}

// intensity-weighted centroids of the bright blobs
std::vector<cv::Point2d> blob_centroids(const cv::Mat& bgr) {
  cv::Mat grey, mask, labels, stats, cents;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 60, 255, cv::THRESH_BINARY);
  cv::dilate(mask, mask, cv::Mat(), cv::Point(-1, -1), 1);
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, cents);
  std::vector<double> sx(n, 0), sy(n, 0), sw(n, 0);
  const double bg = 20;
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u) {
      const int l = labels.at<int>(v, u);
      if (l == 0) continue;
      const double w = std::max(0.0, grey.at<std::uint8_t>(v, u) - bg);
      sx[l] += w * u;
      sy[l] += w * v;
      sw[l] += w;
    }
  std::vector<cv::Point2d> out;
  for (int l = 1; l < n; ++l)
    if (sw[l] > 0) out.emplace_back(sx[l] / sw[l], sy[l] / sw[l]);
  return out;
}

double nearest(const std::vector<cv::Point2d>& pts, const Eigen::Vector2d& p) {
  double best = 1e9;
  for (const auto& q : pts) best = std::min(best, std::hypot(q.x - p.x(), q.y - p.y()));
  return best;
}

// The whole chain (vehicle pose, mount, intrinsics, GL projection, read-back orientation)
// must agree with CameraModel::project, which the truth and the stack's calibration use.
TEST(Renderer, KnownPointsLandWhereTheCameraModelProjectsThem) {
  const auto props = marker_grid();
  for (const VehiclePose pose : {VehiclePose{}, VehiclePose{.x_m = -0.1, .y_m = 0.05, .yaw_rad = 0.08},
                                 VehiclePose{.x_m = 0.05, .yaw_rad = -0.1, .z_m = 0.01, .roll_rad = 0.03, .pitch_rad = -0.02}}) {
    RendererConfig c = marker_config();
    c.camera.mount_x_m = 0.1;
    Renderer r(c, build_props_scene(props, c.scene));
    const cv::Mat frame = r.render(pose, 0);
    ASSERT_EQ(frame.type(), CV_8UC3);
    ASSERT_EQ(frame.cols, 640);
    ASSERT_EQ(frame.rows, 480);
    const auto blobs = blob_centroids(frame);
    int checked = 0;
    for (const Prop& p : props) {
      Eigen::Vector2d px;
      ASSERT_TRUE(r.camera().project({p.x_m, p.y_m, p.height_m}, pose, &px));
      if (px.x() < 10 || px.y() < 10 || px.x() > 629 || px.y() > 469) continue;
      EXPECT_LT(nearest(blobs, px), 1.0) << "marker " << p.id << " at " << px.transpose();
      ++checked;
    }
    EXPECT_GE(checked, 8);
  }
}

// The mat's shading on a 16 px grid (the default) against every pixel: the same frame to a
// fraction of an 8-bit level, glare included. The nodes are 8-bit (each within half a level of
// the exact colour, then interpolated), which puts the mean difference at 0.15-0.17 levels
// (under 0.05 with float nodes, which cost the mat 1.35x the time to sample in llvmpipe).
TEST(Renderer, MatShadingGridMatchesPerPixelShading) {
  const tracks::Road road = tracks::preset("paper_fig8");
  for (const char* lighting : {"nominal", "low_sun_glare", "bright"}) {
    RendererConfig c;
    c.lighting = lighting_preset(lighting);
    c.lighting.noise_sigma = 0;
    RendererConfig exact = c;
    exact.mat_grid_px = 1;
    Renderer grid(c, road, {}), pixel(exact, road, {});
    const tracks::Pose2 p = road.lane_pose_at(12.5);
    const VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad + 0.2};
    cv::Mat diff;
    cv::absdiff(grid.render(pose, 0), pixel.render(pose, 0), diff);
    double max_diff = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
    EXPECT_LT(cv::mean(diff)[1], 0.25) << lighting;
    EXPECT_LE(max_diff, 3) << lighting;
  }
}

// A camera set by fx, fy, cx, cy (off-centre principal point, non-square pixels) too.
TEST(Renderer, ExplicitIntrinsicsAreHonoured) {
  RendererConfig c = marker_config();
  c.camera = {.width_px = 320, .height_px = 240, .fx_px = 300, .fy_px = 280, .cx_px = 150, .cy_px = 130,
              .yaw_deg = 3, .roll_deg = 4};
  const auto props = marker_grid();
  Renderer r(c, build_props_scene(props, c.scene));
  const VehiclePose pose{.x_m = -0.2};
  const auto blobs = blob_centroids(r.render(pose, 0));
  int checked = 0;
  for (const Prop& p : props) {
    Eigen::Vector2d px;
    ASSERT_TRUE(r.camera().project({p.x_m, p.y_m, p.height_m}, pose, &px));
    if (px.x() < 8 || px.y() < 8 || px.x() > 311 || px.y() > 231) continue;
    EXPECT_LT(nearest(blobs, px), 1.0) << "marker " << p.id;
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

// The stack undistorts frames with cv::undistort: our distortion must be its exact inverse,
// so distort-then-undistort gives back the pinhole frame (blob centroids within 0.5 px).
TEST(Renderer, DistortionRoundTripWithinHalfAPixel) {
  RendererConfig c = marker_config();
  const auto props = marker_grid();
  const VehiclePose pose{};
  Renderer pinhole(c, build_props_scene(props, c.scene));
  const auto ideal_blobs = blob_centroids(pinhole.render(pose, 0));
  c.camera.distortion = {-0.28, 0.09, 0.0012, -0.0008, -0.01};
  Renderer r(c, build_props_scene(props, c.scene));
  const cv::Mat distorted = r.render(pose, 0);
  cv::Mat undistorted;
  cv::undistort(distorted, undistorted, r.camera().camera_matrix(), r.camera().distortion_coeffs());
  const auto blobs = blob_centroids(undistorted);
  const auto dblobs = blob_centroids(distorted);
  const Eigen::Isometry3d cw = r.camera().camera_from_world(pose);
  int checked = 0;
  for (const Prop& p : props) {
    const Eigen::Vector3d pc = cw * Eigen::Vector3d(p.x_m, p.y_m, p.height_m);
    const Eigen::Vector2d ideal = r.camera().project_ideal(pc);
    const Eigen::Vector2d dist = r.camera().distort(ideal);
    if (dist.x() < 12 || dist.y() < 12 || dist.x() > 627 || dist.y() > 467) continue;
    if (ideal.x() < 12 || ideal.y() < 12 || ideal.x() > 627 || ideal.y() > 467) continue;
    double best = 1e9;
    cv::Point2d ib;
    for (const auto& q : ideal_blobs)
      if (std::hypot(q.x - ideal.x(), q.y - ideal.y()) < best) best = std::hypot(q.x - ideal.x(), q.y - ideal.y()), ib = q;
    ASSERT_LT(best, 1.0);
    EXPECT_LT(nearest(blobs, {ib.x, ib.y}), 0.5) << "marker " << p.id << " at " << ideal.transpose();
    // and the distorted frame agrees with CameraModel::project
    EXPECT_LT(nearest(dblobs, dist), 1.0) << "marker " << p.id;
    ++checked;
  }
  EXPECT_GE(checked, 8);
  // the distorted frame has no black corners: the ideal image is rendered with a margin
  cv::Mat grey;
  cv::cvtColor(distorted, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(grey.at<std::uint8_t>(0, 0), 20);
}

TEST(CameraModel, DistortAndUndistortAreInverse) {
  CameraConfig c;
  c.distortion = {-0.3, 0.1, 0.001, 0.002, -0.02};
  const CameraModel cam(c);
  for (double u = 0; u < 640; u += 37)
    for (double v = 0; v < 480; v += 29) {
      const Eigen::Vector2d p(u, v);
      EXPECT_LT((cam.undistort(cam.distort(p)) - p).norm(), 1e-6);
    }
}

TEST(CameraModel, DefaultsAreTheBfmcCamera) {
  const CameraModel cam(CameraConfig{});
  EXPECT_NEAR(2 * std::atan(320 / cam.fx()) * 180 / std::numbers::pi, 62.2, 1e-9);
  // pitched 15 deg down: the forward direction lies fy * tan(15 deg) above the centre
  EXPECT_NEAR(cam.forward_vanishing_point().y(), cam.cy() - cam.fy() * std::tan(15 * std::numbers::pi / 180), 1e-9);
  EXPECT_NEAR(cam.vehicle_from_camera().translation().z(), 0.2, 1e-12);
}

// a field visitor like the scenario loader's: every field named once, numbers with ranges
// that hold the defaults
struct FieldCounter {
  int numbers = 0, nested = 0, choices = 0;
  std::vector<std::string> bad;
  template <class T>
  void operator()(const char* name, T& v, const char*, double lo, double hi, const char*) {
    ++numbers;
    if constexpr (std::is_arithmetic_v<T>) {
      if (double(v) < lo || double(v) > hi) bad.push_back(name);
    } else {
      for (double x : v)
        if (x < lo || x > hi) bad.push_back(name);
    }
  }
  template <class T>
  void operator()(const char*, T& v, const char*) {
    ++nested;
    fields(*this, v);
  }
  template <class E>
  void choice(const char*, E&, std::initializer_list<std::pair<const char*, E>>, const char*) { ++choices; }
};

TEST(Config, FieldListsCoverTheConfigsAndHoldTheDefaults) {
  RendererConfig c;
  FieldCounter f;
  fields(f, c);
  EXPECT_EQ(f.nested, 3 + 3);  // camera, lighting, scene; the scene's asphalt, shadows, bonnet
  // camera, lighting, scene (asphalt, shadows, bonnet), msaa + seed + mat grid + lod
  EXPECT_EQ(f.numbers, 16 + 11 + 14 + 7 + 8 + 8 + 4);
  EXPECT_TRUE(f.bad.empty()) << f.bad.front();
  for (const auto& n : lighting_preset_names()) {
    LightingConfig l = lighting_preset(n);
    FieldCounter g;
    fields(g, l);
    EXPECT_TRUE(g.bad.empty()) << n;
  }
}

TEST(Config, ValidateNamesFieldValueAndRule) {
  RendererConfig c;
  c.camera.hfov_deg = 0;
  try {
    validate(c);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "camera.hfov_deg = 0: must be in [1, 170]");
  }
  c = {};
  c.lighting.gamma = 9;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = {};
  c.msaa_samples = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  EXPECT_THROW(lighting_preset("sunset"), std::invalid_argument);
  for (const auto& n : lighting_preset_names()) EXPECT_NO_THROW(validate(lighting_preset(n)));
}

// Same inputs, same bytes; the noise changes with the frame index and the seed only.
TEST(Renderer, SameInputsGiveTheSameBytes) {
  RendererConfig c;
  c.lighting.noise_sigma = 3;
  const auto props = marker_grid();
  const VehiclePose pose{.x_m = 0.1, .yaw_rad = 0.05};
  Renderer a(c, build_props_scene(props, c.scene));
  Renderer b(c, build_props_scene(props, c.scene));
  const cv::Mat f0 = a.render(pose, 7);
  const cv::Mat f1 = a.render(pose, 7);
  const cv::Mat f2 = b.render(pose, 7);
  const cv::Mat g = a.render(pose, 8);
  EXPECT_EQ(cv::norm(f0, f1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(f0, f2, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(f0, g, cv::NORM_L1), 0);
  c.noise_seed = 2;
  Renderer d(c, build_props_scene(props, c.scene));
  EXPECT_GT(cv::norm(f0, d.render(pose, 7), cv::NORM_L1), 0);
  // noise of the configured size: compare against a noiseless frame
  c.lighting.noise_sigma = 0;
  Renderer e(c, build_props_scene(props, c.scene));
  cv::Mat diff;
  cv::subtract(f0, e.render(pose, 7), diff, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(diff.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 3.0, 0.3);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
}

// One renderer (one GL context) per thread, as parallel sweeps use them: threads rendering at
// the same time give the bytes a single thread gives, frame for frame.
TEST(Renderer, RenderersOnSeveralThreadsAtOnceGiveTheSingleThreadBytes) {
  const tracks::Road road = tracks::preset("oval");
  const auto props = roadside_signs(road, 10);
  RendererConfig c;
  c.lighting.noise_sigma = 2;
  constexpr int kThreads = 3, kFrames = 6;
  auto frames_of = [&](int worker) {
    RendererConfig mine = c;
    mine.lighting = lighting_preset(lighting_preset_names()[static_cast<std::size_t>(worker)]);
    Renderer r(mine, road, props);
    std::vector<cv::Mat> out;
    for (int f = 0; f < kFrames; ++f) {
      const tracks::Pose2 p = road.lane_pose_at(1.3 * f + 0.4 * worker);
      out.push_back(r.render({.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad},
                             static_cast<std::uint64_t>(f)));
    }
    return out;
  };
  std::vector<std::vector<cv::Mat>> serial, parallel(kThreads);
  for (int w = 0; w < kThreads; ++w) serial.push_back(frames_of(w));
  std::vector<std::thread> threads;
  for (int w = 0; w < kThreads; ++w) threads.emplace_back([&, w] { parallel[w] = frames_of(w); });
  for (auto& t : threads) t.join();
  for (int w = 0; w < kThreads; ++w) {
    ASSERT_EQ(parallel[w].size(), serial[w].size());
    for (int f = 0; f < kFrames; ++f)
      EXPECT_EQ(cv::norm(serial[w][f], parallel[w][f], cv::NORM_INF), 0) << "thread " << w << " frame " << f;
  }
}

Prop sign_at(int id, double x, double y, tracks::SignType type) {
  Prop p;
  p.kind = PropKind::Sign;
  p.id = id;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = std::numbers::pi;  // facing the camera at the origin
  p.length_m = p.width_m = 0.06;
  p.height_m = 0.2;
  p.sign = type;
  return p;
}

// Truth boxes come from the same projection and respect occlusion.
TEST(Renderer, SignBoxesAreOcclusionAware) {
  RendererConfig c = marker_config();
  std::vector<Prop> props = {sign_at(5, 1.0, 0.10, tracks::SignType::Stop),
                             sign_at(6, 1.0, -0.12, tracks::SignType::Parking)};
  // a box hiding the left half of sign 6 from the camera
  Prop wall;
  wall.kind = PropKind::Box;
  wall.id = 9;
  wall.x_m = 0.6;
  wall.y_m = -0.05;
  wall.length_m = 0.02;
  wall.width_m = 0.04;
  wall.height_m = 0.3;
  props.push_back(wall);
  Renderer r(c, build_props_scene(props, c.scene));
  const VehiclePose pose{};
  const FrameTruth t = r.truth(pose);
  ASSERT_EQ(t.signs.size(), 2u);
  ASSERT_EQ(t.object_ids.size(), cv::Size(640, 480));
  for (const SignBox& b : t.signs) {
    const Prop& p = b.prop_id == 5 ? props[0] : props[1];
    // projected corners of the face
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    for (double dy : {-0.03, 0.03})
      for (double dz : {-0.03, 0.03}) {
        Eigen::Vector2d px;
        ASSERT_TRUE(r.camera().project({p.x_m, p.y_m + dy, p.height_m + dz}, pose, &px));
        u0 = std::min(u0, px.x());
        u1 = std::max(u1, px.x());
        v0 = std::min(v0, px.y());
        v1 = std::max(v1, px.y());
      }
    EXPECT_NEAR(b.distance_m, std::hypot(1.0, p.y_m, p.height_m - 0.2), 1e-6);
    EXPECT_GE(b.box.x, std::floor(u0) - 1);
    EXPECT_LE(b.box.br().x, std::ceil(u1) + 2);
    EXPECT_GE(b.box.y, std::floor(v0) - 1);
    EXPECT_LE(b.box.br().y, std::ceil(v1) + 2);
    if (b.prop_id == 5) {
      EXPECT_EQ(b.type, tracks::SignType::Stop);
      EXPECT_EQ(b.visible_pixels, b.projected_pixels);
      // the octagon fills its square but the corners (0.83 of the area)
      EXPECT_GT(b.visible_pixels, 0.75 * (u1 - u0) * (v1 - v0));
      EXPECT_LT(b.visible_pixels, 0.90 * (u1 - u0) * (v1 - v0));
      EXPECT_NEAR(b.box.width, u1 - u0, 2);
    } else {
      EXPECT_LT(b.visible_pixels, 0.8 * b.projected_pixels);
      EXPECT_GT(b.visible_pixels, 0);
    }
  }
}

Prop light_at(int id, double x, double y, tracks::LightMode mode) {
  Prop p;
  p.kind = PropKind::TrafficLight;
  p.id = id;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = std::numbers::pi;  // facing the camera at the origin
  p.light = mode;
  p.cycle_s = {2.0, 1.5, 0.5};   // red [0, 2), green [2, 3.5), yellow [3.5, 4)
  return p;
}

// centre of lamp k (0 red, 1 yellow, 2 green) of a light facing -x, as the scene places it
Eigen::Vector3d lamp_centre(const Prop& p, const SceneConfig& s, int k) {
  const double d = s.traffic_lamp_m, gap = 0.005;
  return {p.x_m - 0.021, p.y_m, s.traffic_light_height_m - gap - d / 2 - (d + gap) * k};
}

// The lit lamp follows the prop's cycle at the frame's time; the two others stay dark; the
// truth box reports the same state.
TEST(Renderer, TrafficLightLitLampFollowsTheCycleAtTheFrameTime) {
  RendererConfig c = marker_config();
  c.msaa_samples = 0;
  const Prop p = light_at(3, 0.8, 0.0, tracks::LightMode::Cycle);
  Renderer r(c, build_props_scene({p}, c.scene));
  const VehiclePose pose{};
  cv::Point px[3];
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector2d q;
    ASSERT_TRUE(r.camera().project(lamp_centre(p, c.scene, k), pose, &q));
    px[k] = cv::Point(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
  }
  // BGR of a lit lamp: red, yellow (red + green), green
  auto lit = [](const cv::Vec3b& v, int k) {
    switch (k) {
      case 0: return v[2] > 200 && v[1] < 120;
      case 1: return v[2] > 200 && v[1] > 180;
      default: return v[1] > 200 && v[2] < 120;
    }
  };
  const std::pair<double, tracks::LightState> times[] = {{0.5, tracks::LightState::Red},
                                                         {2.5, tracks::LightState::Green},
                                                         {3.7, tracks::LightState::Yellow},
                                                         {4.2, tracks::LightState::Red}};
  for (const auto& [t, state] : times) {
    const cv::Mat f = r.render(pose, 0, t);
    for (int k = 0; k < 3; ++k) {
      const cv::Vec3b v = f.at<cv::Vec3b>(px[k]);
      if (k == static_cast<int>(state)) {
        EXPECT_TRUE(lit(v, k)) << "t = " << t << " lamp " << k << " should be lit: " << v;
      } else {
        EXPECT_LT(std::max({v[0], v[1], v[2]}), 90) << "t = " << t << " lamp " << k << " should be dark: " << v;
      }
    }
    const FrameTruth truth = r.truth(pose, t);
    ASSERT_EQ(truth.signs.size(), 1u);
    EXPECT_EQ(truth.signs[0].kind, SignBox::Kind::Light);
    EXPECT_EQ(truth.signs[0].light, state) << "t = " << t;
    EXPECT_EQ(truth.signs[0].prop_id, 3);
  }
  // a fixed mode ignores the time
  const Prop green = light_at(4, 0.8, 0.0, tracks::LightMode::Green);
  Renderer g(c, build_props_scene({green}, c.scene));
  EXPECT_EQ(cv::norm(g.render(pose, 0, 0.0), g.render(pose, 0, 3.7), cv::NORM_INF), 0);
  EXPECT_TRUE(lit(g.render(pose, 0, 0.5).at<cv::Vec3b>(px[2]), 2));
}

// Scenes without lights do not depend on the time at all.
TEST(Renderer, FramesWithoutLightsIgnoreTheTime) {
  RendererConfig c = marker_config();
  Renderer r(c, build_props_scene({sign_at(5, 1.0, 0.0, tracks::SignType::Stop)}, c.scene));
  EXPECT_EQ(cv::norm(r.render({}, 2), r.render({}, 2, 7.25), cv::NORM_INF), 0);
}

// The light's truth box covers its housing (lamps included, pole excluded) as projected, the
// object ids inside it are the light's, and its distance is to the housing's front.
TEST(Renderer, TrafficLightTruthBoxLandsOnTheRenderedLight) {
  RendererConfig c = marker_config();
  const Prop p = light_at(7, 0.7, -0.05, tracks::LightMode::Red);
  Renderer r(c, build_props_scene({p}, c.scene));
  const VehiclePose pose{};
  const FrameTruth t = r.truth(pose, 0.0);
  ASSERT_EQ(t.signs.size(), 1u);
  const SignBox& b = t.signs[0];
  const double d = c.scene.traffic_lamp_m, hh = 3 * d + 4 * 0.005, hw = d + 0.01, top = c.scene.traffic_light_height_m;
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (double dy : {-hw / 2, hw / 2})
    for (double z : {top - hh, top})
      for (double dx : {-0.02, 0.02}) {  // front and back of the housing
        Eigen::Vector2d q;
        ASSERT_TRUE(r.camera().project({p.x_m + dx, p.y_m + dy, z}, pose, &q));
        u0 = std::min(u0, q.x()), u1 = std::max(u1, q.x()), v0 = std::min(v0, q.y()), v1 = std::max(v1, q.y());
      }
  EXPECT_NEAR(b.box.x, u0, 2.0);
  EXPECT_NEAR(b.box.br().x, u1, 2.0);
  EXPECT_NEAR(b.box.y, v0, 2.0);
  EXPECT_NEAR(b.box.br().y, v1, 2.0);
  EXPECT_FALSE(b.truncated);
  EXPECT_EQ(b.visible_pixels, b.projected_pixels);
  const int light_id = static_cast<int>(kPropIdBase);
  const cv::Mat inside = t.object_ids(b.box) == light_id;
  EXPECT_GT(cv::countNonZero(inside), 0.85 * b.box.area());
  EXPECT_NEAR(b.distance_m, std::hypot(p.x_m - 0.02, p.y_m, top - hh / 2 - 0.2), 1e-6);
  // the pole below the housing is the light's too, but not in its box
  Eigen::Vector2d foot;
  ASSERT_TRUE(r.camera().project({p.x_m, p.y_m, 0.5 * (top - hh)}, pose, &foot));
  EXPECT_GT(foot.y(), b.box.br().y + 2);
  EXPECT_EQ(t.object_ids.at<std::int32_t>(static_cast<int>(foot.y()), static_cast<int>(foot.x())), light_id);
}

TEST(Renderer, TrafficLightSeenFromBehindOrEdgeOnIsNoTruthBox) {
  // why: the housing is visible from every side but its lamps only from the front; a light
  // for the opposite traffic showed its dark back and was labelled with its state
  RendererConfig c = marker_config();
  for (const auto& [yaw, labelled] : {std::pair{std::numbers::pi, true}, std::pair{0.0, false},
                                      std::pair{std::numbers::pi / 2, false}, std::pair{0.75 * std::numbers::pi, true}}) {
    Prop p = light_at(7, 0.7, -0.05, tracks::LightMode::Red);
    p.yaw_rad = yaw;
    Renderer r(c, build_props_scene({p}, c.scene));
    const FrameTruth t = r.truth(VehiclePose{}, 0.0);
    EXPECT_EQ(t.signs.size(), labelled ? 1u : 0u) << "yaw " << yaw;
    // the housing is still drawn, and still the light's in the object ids
    EXPECT_GT(cv::countNonZero(t.object_ids == static_cast<int>(kPropIdBase)), 50) << "yaw " << yaw;
  }
}

// A face cut by the image edge is flagged truncated; one fully inside is not.
TEST(Renderer, TruthBoxCutByTheImageEdgeIsTruncated) {
  RendererConfig c = marker_config();
  Renderer probe(c, Scene{});
  const double w = probe.camera().width();
  // the lateral position at 1 m ahead where a face centre (at height z) projects onto column u
  auto lateral_at_column = [&](double u, double x, double z) {
    double lo = -1.0, hi = 1.0;  // u decreases with y (left is +y)
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      Eigen::Vector2d q;
      EXPECT_TRUE(probe.camera().project({x, mid, z}, {}, &q));
      (q.x() > u ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double housing_z = c.scene.traffic_light_height_m - 0.5 * (3 * c.scene.traffic_lamp_m + 0.02);
  std::vector<Prop> props = {sign_at(1, 1.0, lateral_at_column(0.0, 1.0, 0.2), tracks::SignType::Parking),
                             sign_at(2, 1.0, 0.0, tracks::SignType::NoEntry),
                             light_at(3, 1.0, lateral_at_column(w - 1, 0.98, housing_z), tracks::LightMode::Green)};
  Renderer r(c, build_props_scene(props, c.scene));
  const FrameTruth t = r.truth({});
  ASSERT_EQ(t.signs.size(), 3u);
  // the projected extent of each face (the housing: front and back corners)
  auto extent = [&](const Prop& p) {
    const bool light = p.kind == PropKind::TrafficLight;
    const double hw = light ? 0.5 * (c.scene.traffic_lamp_m + 0.01) : 0.03;
    const double hh = light ? 0.5 * (3 * c.scene.traffic_lamp_m + 0.02) : 0.03;
    const double z = light ? housing_z : p.height_m;
    double u0 = 1e9, u1 = -1e9;
    for (double dx : light ? std::vector<double>{-0.02, 0.02} : std::vector<double>{0.0})
      for (double dy : {-hw, hw})
        for (double dz : {-hh, hh}) {
          Eigen::Vector2d q;
          EXPECT_TRUE(r.camera().project({p.x_m + dx, p.y_m + dy, z + dz}, {}, &q));
          u0 = std::min(u0, q.x()), u1 = std::max(u1, q.x());
        }
    return std::pair{u0, u1};
  };
  for (const SignBox& b : t.signs) {
    const Prop& p = props[static_cast<std::size_t>(b.prop_id - 1)];
    const auto [u0, u1] = extent(p);
    if (b.prop_id == 2) {
      EXPECT_FALSE(b.truncated);
      EXPECT_GT(b.box.x, 0);
    } else {
      EXPECT_TRUE(b.truncated) << b.prop_id;
      EXPECT_TRUE(u0 < -3 || u1 > w + 3) << "the face should stick out of the image: " << u0 << " " << u1;
      // the box is the part inside the image (the artwork's margin aside)
      const double tol = 2 + 0.1 * (u1 - u0);
      EXPECT_NEAR(b.box.x, std::max(u0, 0.0), tol) << b.prop_id;
      EXPECT_NEAR(b.box.br().x, std::min(u1, w), tol) << b.prop_id;
      EXPECT_LT(b.box.width, 0.8 * (u1 - u0)) << b.prop_id;
    }
  }
}

// Vignetting (applied on the CPU after read-back): unchanged at the principal point, the
// configured loss at the corners, symmetric; it leaves the noise-free frame deterministic.
TEST(Renderer, VignettingDarkensTheCornersByTheConfiguredAmount) {
  RendererConfig c;
  c.lighting.noise_sigma = 0;
  Renderer flat(c, Scene{});
  c.lighting.vignetting = 0.35;
  Renderer vig(c, Scene{});
  const cv::Mat a = flat.render({}, 3), b = vig.render({}, 3);
  ASSERT_EQ(a.size(), b.size());
  const double radius = 0.5 * std::hypot(a.cols, a.rows);
  const double cx = vig.camera().cx(), cy = vig.camera().cy();
  for (const cv::Point p : {cv::Point(0, 0), cv::Point(a.cols - 1, 0), cv::Point(0, a.rows - 1),
                            cv::Point(a.cols - 1, a.rows - 1), cv::Point(a.cols / 2, a.rows / 2), cv::Point(100, 240)}) {
    const double r = std::hypot(p.x - cx, p.y - cy) / radius;
    const double gain = 1.0 - 0.35 * r * r * (0.6 + 0.4 * r * r);
    for (int k = 0; k < 3; ++k) {
      const double base = a.at<cv::Vec3b>(p)[k];
      ASSERT_GT(base, 50);
      EXPECT_NEAR(b.at<cv::Vec3b>(p)[k], base * gain, 1.0) << p << " channel " << k;
    }
  }
  EXPECT_EQ(cv::norm(b, vig.render({}, 4), cv::NORM_INF), 0);
}

}  // namespace
}  // namespace auriga::render

namespace auriga::render {
namespace {

// pixels of the frame's truth with `id`, and their centroid
int id_pixels(const cv::Mat& ids, std::int32_t id, cv::Point2d* centroid = nullptr) {
  int n = 0;
  double su = 0, sv = 0;
  for (int v = 0; v < ids.rows; ++v)
    for (int u = 0; u < ids.cols; ++u)
      if (ids.at<std::int32_t>(v, u) == id) {
        ++n;
        su += u;
        sv += v;
      }
  if (centroid && n > 0) *centroid = {su / n, sv / n};
  return n;
}

// a pedestrian is drawn where its pose says, moved per frame without rebuilding the scene (the
// closed loop poses it at every capture), and its limbs swing with the distance walked
TEST(Renderer, DynamicPedestrianIsDrawnAtItsCurrentPoseEachFrame) {
  RendererConfig c = marker_config();
  c.msaa_samples = 0;
  Scene scene = build_props_scene({}, c.scene);
  const std::uint32_t id = kPropIdBase + 7;
  const PedestrianFigure fig = add_pedestrian(scene, PedestrianLook{}, id);
  EXPECT_EQ(fig.first_part, 0);
  EXPECT_EQ(scene.dynamic_parts, PedestrianFigure::kParts);
  Renderer r(c, std::move(scene));
  const VehiclePose car{};
  // the torso's centre (its frame: the ground below the figure) projects onto the figure's pixels
  double last_u = 1e9;
  for (double y : {-0.10, 0.0, 0.12}) {
    r.pose_pedestrian(fig, 1.2, y, std::numbers::pi / 2, 0.0);
    const FrameTruth t = r.truth(car);
    cv::Point2d centroid;
    const int n = id_pixels(t.object_ids, static_cast<std::int32_t>(id), &centroid);
    Eigen::Vector2d px;
    ASSERT_TRUE(r.camera().project({1.2, y, 0.6 * PedestrianLook{}.height_m}, car, &px));
    std::cout << "[ figures ] pedestrian at y " << y << ": " << n << " px, centroid (" << centroid.x << ", "
              << centroid.y << "), torso centre projects to (" << px.x() << ", " << px.y() << ")\n";
    EXPECT_GT(n, 400);
    EXPECT_NEAR(centroid.x, px.x(), 3.0);
    EXPECT_NEAR(centroid.y, px.y(), 25.0);  // the head and legs pull it along the figure's axis
    EXPECT_LT(centroid.x, last_u) << "further left in the world is further left in the image";
    last_u = centroid.x;
  }
  // the gait: half a stride swings the legs apart; a whole cycle (two strides) is the same bytes
  const double stride = PedestrianLook{}.stride_m;
  auto frame_at = [&](double walked) {
    r.pose_pedestrian(fig, 1.0, 0.0, std::numbers::pi / 2, walked);  // walking across the view: the legs swing in it
    return r.render(car, 0);
  };
  const cv::Mat standing = frame_at(0.0), striding = frame_at(0.5 * stride), again = frame_at(2.0 * stride);
  EXPECT_GT(cv::norm(standing, striding, cv::NORM_L1), 1000.0);
  cv::Mat diff;
  cv::absdiff(standing, again, diff);
  EXPECT_LE(cv::norm(diff, cv::NORM_INF), 1.0);
  // out of view: nothing of it is drawn
  r.pose_pedestrian(fig, -2.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(id_pixels(r.truth(car).object_ids, static_cast<std::int32_t>(id)), 0);
  if (const char* dir = std::getenv("AURIGA_TEST_PICTURES")) {
    cv::imwrite(std::string(dir) + "/pedestrian_standing.png", standing);
    cv::imwrite(std::string(dir) + "/pedestrian_striding.png", striding);
  }
}

TEST(Renderer, DynamicPoseOfAnUnknownPartIsRejected) {
  RendererConfig c = marker_config();
  Renderer r(c, build_props_scene({}, c.scene));
  EXPECT_THROW(r.set_dynamic_pose(0, Eigen::Isometry3d::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace auriga::render
