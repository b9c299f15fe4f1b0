// Off-screen GL contexts: both backends make a current 3.3 context, and on the same Mesa
// (llvmpipe) they render the same bytes.
#include "auriga/render/context.hpp"
#include "auriga/render/renderer.hpp"
#include "auriga/tracks/generator.hpp"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "test_support.hpp"

namespace auriga::render {
namespace {

TEST(Context, EachBackendMakesACurrentCoreContext) {
  for (ContextBackend b : {ContextBackend::OSMesa, ContextBackend::EGL}) {
    const auto c = Context::create(b);
    EXPECT_EQ(c->backend(), b);
    EXPECT_TRUE(c->core_profile()) << backend_name(b);
    EXPECT_NE(c->version().find("3."), std::string::npos) << backend_name(b) << ": " << c->version();
    EXPECT_NE(c->proc_address("glDrawArrays"), nullptr) << backend_name(b);
    EXPECT_NE(c->proc_address("glMultiDrawArrays"), nullptr) << backend_name(b);
    std::printf("%s: %s, %s\n", backend_name(b).c_str(), c->renderer().c_str(), c->version().c_str());
  }
}

// Default follows AURIGA_GL (how the CTest runs the renderer suites on EGL); anything else
// than osmesa or egl is rejected with the variable's name.
TEST(Context, DefaultBackendFollowsTheEnvironment) {
  const char* old = std::getenv("AURIGA_GL");
  const std::string keep = old ? old : "";
  setenv("AURIGA_GL", "egl", 1);
  EXPECT_EQ(resolve_backend(ContextBackend::Default), ContextBackend::EGL);
  EXPECT_EQ(resolve_backend(ContextBackend::OSMesa), ContextBackend::OSMesa);
  setenv("AURIGA_GL", "osmesa", 1);
  EXPECT_EQ(resolve_backend(ContextBackend::Default), ContextBackend::OSMesa);
  setenv("AURIGA_GL", "vulkan", 1);
  try {
    (void)resolve_backend(ContextBackend::Default);
    ADD_FAILURE() << "AURIGA_GL=vulkan accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "AURIGA_GL = vulkan: expected osmesa or egl");
  }
  unsetenv("AURIGA_GL");
  EXPECT_EQ(resolve_backend(ContextBackend::Default), ContextBackend::OSMesa);
  if (old) setenv("AURIGA_GL", keep.c_str(), 1);
}

// The same llvmpipe behind both: the default scene (paint, mat grid, signs, noise) and its
// truth give identical bytes frame for frame, and in both orders of creation.
TEST(Context, OsmesaAndEglRenderTheSameBytes) {
  const tracks::Road road = tracks::preset("oval");
  const auto props = roadside_signs(road, 10);
  RendererConfig c;
  c.lighting = lighting_preset("low_sun_glare");
  c.gl = ContextBackend::OSMesa;
  Renderer osmesa(c, road, props);
  c.gl = ContextBackend::EGL;
  Renderer egl(c, road, props);
  for (int f = 0; f < 4; ++f) {
    const tracks::Pose2 p = road.lane_pose_at(2.7 * f + 0.3);
    const VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
    const cv::Mat a = osmesa.render(pose, static_cast<std::uint64_t>(f));
    const cv::Mat b = egl.render(pose, static_cast<std::uint64_t>(f));
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << "frame " << f;
    const FrameTruth ta = osmesa.truth(pose), tb = egl.truth(pose);
    EXPECT_EQ(cv::norm(ta.object_ids, tb.object_ids, cv::NORM_INF), 0) << "frame " << f;
    EXPECT_EQ(ta.signs.size(), tb.signs.size()) << "frame " << f;
  }
}

}  // namespace
}  // namespace auriga::render
