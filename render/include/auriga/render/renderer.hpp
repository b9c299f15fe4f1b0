// The off-screen camera renderer: one frame of the car's camera from a vehicle pose,
// plus the frame's ground truth (visible sign boxes, lane-marking label image).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/render/camera.hpp"
#include "auriga/render/context.hpp"
#include "auriga/render/lighting.hpp"
#include "auriga/render/scene.hpp"
#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::render {

/// Everything that decides how a frame looks.
struct RendererConfig {
  CameraConfig camera;
  LightingConfig lighting;
  SceneConfig scene;
  int msaa_samples = 0;         // multisampling samples (0 or 1 = off; clamped to GL_MAX_SAMPLES); the
                                // paint is anti-aliased by the road shader either way
  std::uint64_t noise_seed = 1; // seeds the per-frame sensor noise with the frame index
  int mat_grid_px = 16;         // px between the nodes where the mat's shading is evaluated (1: every pixel)
  double lod_error_px = 0.5;    // largest projected chord error of the road's and the paint's curves
                                // (picks each chunk's level of detail; 0: the finest everywhere)
  ContextBackend gl = ContextBackend::Default;  // off-screen GL: OSMesa, EGL, or Default (see there)
};

template <class Ar>
void fields(Ar& ar, RendererConfig& c) {
  ar("camera", c.camera, "camera intrinsics, mount and lens");
  ar("lighting", c.lighting, "light and sensor");
  ar("scene", c.scene, "materials of the road, floor, markings and props");
  ar("msaa_samples", c.msaa_samples, "", 0, 16, "multisample anti-aliasing samples");
  ar("noise_seed", c.noise_seed, "", 0, 1.8e19, "seed of the sensor noise");
  ar("mat_grid_px", c.mat_grid_px, "px", 1, 32, "spacing of the mat's shading grid (1: every pixel)");
  ar("lod_error_px", c.lod_error_px, "px", 0, 10, "largest projected chord error of curves (0: finest)");
  ar.choice("gl", c.gl, {{"default", ContextBackend::Default}, {"osmesa", ContextBackend::OSMesa}, {"egl", ContextBackend::EGL}},
            "off-screen GL backend (default: $AURIGA_GL if set, else osmesa)");
}

/// Throws std::invalid_argument "render.field = value: rule" (nested sections included).
void validate(const RendererConfig& c);

/// A sign or a traffic light visible in a frame.
struct SignBox {
  enum class Kind { Sign, Light };
  int prop_id = 0;                       // tracks::Prop::id
  Kind kind = Kind::Sign;
  tracks::SignType type = tracks::SignType::Stop;       // Sign only
  tracks::LightState light = tracks::LightState::Red;   // Light only: the lit lamp at the frame's time
  cv::Rect box;                          // bounding box of the visible face pixels (a light: housing and lamps)
  bool truncated = false;                // the visible pixels reach the image edge: the face is cut by it
  int visible_pixels = 0;                // face pixels not hidden by anything
  int projected_pixels = 0;              // face pixels if nothing hid it (same camera, same frame)
  double distance_m = 0.0;               // camera to face centre (a light: its housing's front centre)
};

/// Ground truth of one frame, from the same projection and distortion as the image.
struct FrameTruth {
  std::vector<SignBox> signs;  // visible signs, then traffic lights (at least one visible face pixel)
  /// CV_8U, same size as the frame: 0 = no marking, i + 1 = lane marking i (0 = right edge).
  cv::Mat marking_labels;
  /// CV_32S: 0 = nothing, 1..1023 marking index + 1, kPropIdBase + prop index = a prop.
  cv::Mat object_ids;
};

/// What the last render() or truth() submitted (for benchmarks and tests).
struct DrawStats {
  int triangles = 0;       // triangles handed to the rasterizer
  int chunks_drawn = 0;    // chunks of the road and the paint in the view
  int chunks_culled = 0;   // chunks skipped: outside the view
  int chunks_coarse = 0;   // drawn chunks at a level coarser than the finest
};

/// Wall time of each stage of the last render() (seconds), when stage timing is on
/// (Renderer::set_stage_timing): for benchmarks. With timing on, the frame waits for the
/// rasterizer (glFinish) before reading back, so `raster_s` holds every batch's fragments.
struct FrameTimings {
  double grid_s = 0;      // the mat's shading grid on the CPU and its upload
  double submit_s = 0;    // clear and draw calls (culling, levels of detail, state)
  double raster_s = 0;    // the GL work behind them: clear, vertices, fragments
  double readback_s = 0;  // glReadPixels of the RGBA8 frame
  double mat_fill_s = 0;  // the mat's pixels coloured from the shading grid on the CPU
  double convert_s = 0;   // channel conversion after the read-back (0 when read as BGR)
  double vignette_s = 0;  // vignetting gain
  double noise_s = 0;     // sensor noise
  double distort_s = 0;   // lens distortion remap
};

/// Renders frames of one scene. Owns its own off-screen GL context, created on the
/// constructing thread; use a Renderer from one thread at a time (one per thread for
/// parallel sweeps). Several renderers may live on one thread.
class Renderer {
 public:
  /// Builds the scene of a road and props. Throws std::invalid_argument on bad config.
  Renderer(const RendererConfig& config, const tracks::Road& road,
           const std::vector<tracks::Prop>& props);
  /// Renders a prebuilt scene.
  Renderer(const RendererConfig& config, Scene scene);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  const RendererConfig& config() const;
  const CameraModel& camera() const;

  /// The camera frame: BGR8, top-left origin, distortion and noise applied. The noise
  /// depends only on (noise_seed, frame_index): same inputs give the same bytes. time_s (s of
  /// the run) picks each traffic light's lit lamp (tracks::light_state_at); nothing else.
  cv::Mat render(const VehiclePose& pose, std::uint64_t frame_index, double time_s = 0.0);
  /// Ground truth for the same pose and time (independent of frame_index: no noise in it).
  FrameTruth truth(const VehiclePose& pose, double time_s = 0.0);
  /// Places dynamic part `part` (Batch::dynamic) in the world from the next frame on: the
  /// part's frame to world. Parts start at the identity. Cheap: a uniform per part per frame.
  void set_dynamic_pose(int part, const Eigen::Isometry3d& world_from_part);
  /// All parts of a pedestrian figure at once (PedestrianFigure::part_poses).
  void pose_pedestrian(const PedestrianFigure& figure, double x_m, double y_m, double yaw_rad, double walked_m);
  /// What the last render() or truth() call drew.
  const DrawStats& last_draw_stats() const;
  /// Times each stage of render() from now on (off by default: costs a glFinish per frame).
  void set_stage_timing(bool on);
  /// The stages of the last render() (zero unless stage timing is on).
  const FrameTimings& last_frame_timings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auriga::render
