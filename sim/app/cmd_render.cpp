// aurigasim render: one camera frame from a pose on a road, for looking and for tests.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/sim/truth_pictures.hpp"
#include "commands.hpp"
#include "png.hpp"

namespace auriga::app {
namespace {

constexpr const char* kSignNames[9] = {"stop", "parking", "priority", "crosswalk", "highway_entrance",
                                       "highway_exit", "roundabout", "one_way", "no_entry"};

struct RenderOptions {
  std::string scenario;
  std::string preset;
  double station_m = 0.0;
  double lateral_m = 0.0;
  double heading_deg = 0.0;
  std::string lighting = "nominal";
  bool labels = false;
  std::string out;
  int signs = 0;
  std::string sign_dir;
  double first_sign_m = 1.0;
  std::uint64_t frame = 0;
  std::vector<double> distortion;
  int width = 640, height = 480;
  int msaa = -1;  // -1: the scenario's or the default
  std::string gl;  // empty: the scenario's or the default
  std::string camera_yaml;  // also write the camera's OpenCV YAML (for aurigasim lanes --camera)
};

void run(const RenderOptions& o, bool lighting_given, bool size_given) {
  if (o.scenario.empty() == o.preset.empty())
    throw std::invalid_argument("render: give a SCENARIO file or --preset NAME (known: oval, paper_fig8, sharp_turns)");
  tracks::Road road;
  render::RendererConfig config;
  std::vector<tracks::Prop> props;
  if (!o.scenario.empty()) {
    // the scenario's road, props, camera, lighting and materials; flags given override them
    const sim::Scenario sc = sim::load_scenario(o.scenario);
    road = sim::build_road(sc, std::filesystem::path(o.scenario).parent_path());
    props = sim::place_props(sc.props, road);
    config = sim::renderer_config(sc);
    if (lighting_given) config.lighting = render::lighting_preset(o.lighting);
    if (size_given) {
      config.camera.width_px = o.width;
      config.camera.height_px = o.height;
    }
  } else {
    road = tracks::preset(o.preset);
    config.lighting = render::lighting_preset(o.lighting);
    config.camera.width_px = o.width;
    config.camera.height_px = o.height;
  }
  if (!o.distortion.empty()) {
    if (o.distortion.size() != 5) throw std::invalid_argument("render: --distortion needs k1,k2,p1,p2,k3");
    for (int i = 0; i < 5; ++i) config.camera.distortion[i] = o.distortion[i];
  }
  if (o.msaa >= 0) config.msaa_samples = o.msaa;
  if (o.gl == "osmesa") config.gl = render::ContextBackend::OSMesa;
  else if (o.gl == "egl") config.gl = render::ContextBackend::EGL;
  const auto signs = render::roadside_signs(road, o.signs, o.first_sign_m, 0.0, o.sign_dir);
  props.insert(props.end(), signs.begin(), signs.end());
  render::Renderer renderer(config, road, props);

  // the pose: in the driving lane at the station, shifted left by lateral, turned by heading
  const double s = road.centerline().normalize_station(o.station_m);
  const tracks::Pose2 lane = road.lane_pose_at(s);
  const double road_heading = road.centerline().heading_at(s);
  const Eigen::Vector2d left(-std::sin(road_heading), std::cos(road_heading));
  const Eigen::Vector2d p = lane.position_m + o.lateral_m * left;
  const render::VehiclePose pose{.x_m = p.x(), .y_m = p.y(),
                                 .yaw_rad = lane.heading_rad + o.heading_deg * std::numbers::pi / 180.0};
  const cv::Mat frame = renderer.render(pose, o.frame);
  write_png(o.out, frame);
  std::cout << "wrote " << o.out << " (" << frame.cols << "x" << frame.rows << ", road " << road.name()
            << ", station " << s << " m, lighting " << o.lighting << ", gl " << render::backend_name(config.gl) << ")\n";
  if (!o.camera_yaml.empty()) {
    // the camera the frame implies, in the format of aurigasim calibrate (aurigasim lanes --camera)
    const render::CameraModel& cam = renderer.camera();
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
    fs << "image_width" << cam.width() << "image_height" << cam.height();
    fs << "camera_matrix" << cam.camera_matrix();
    fs << "distortion_coefficients" << cam.distortion_coeffs().reshape(1, 1);
    tracks::write_file_atomic(o.camera_yaml, fs.releaseAndGetString());
    std::cout << "wrote " << o.camera_yaml << " (fx " << cam.fx() << ", fy " << cam.fy() << ", cx " << cam.cx() << ", cy "
              << cam.cy() << " px: aurigasim lanes --camera)\n";
  }
  if (o.labels) {
    const render::FrameTruth t = renderer.truth(pose);
    std::filesystem::path base(o.out);
    const auto stem = base.parent_path() / base.stem();
    const int driving_lane = road.layout().driving_lane;
    write_png(stem.string() + "_labels.png", t.marking_labels);
    write_png(stem.string() + "_labels_colour.png", sim::label_picture(t.marking_labels, driving_lane));
    write_png(stem.string() + "_truth.png", sim::truth_picture(frame, t, driving_lane));
    std::cout << "wrote " << stem.string() << "_labels.png (raw: marking index + 1 per pixel, 0 = none; looks black), "
              << stem.string() << "_labels_colour.png (the same, coloured) and " << stem.string() << "_truth.png\n";
    for (const auto& b : t.signs)
      std::cout << "sign " << b.prop_id << " " << kSignNames[static_cast<int>(b.type)] << " box " << b.box.x << ","
                << b.box.y << "," << b.box.width << "x" << b.box.height << " visible " << b.visible_pixels << "/"
                << b.projected_pixels << " px, " << b.distance_m << " m\n";
  }
}

}  // namespace

void register_render(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render one camera frame from a pose on a road");
  cmd->add_option("scenario", opts->scenario, "scenario file (its road, props, camera and lighting)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--preset", opts->preset, "built-in road: oval, paper_fig8, sharp_turns");
  cmd->add_option("--station", opts->station_m, "station along the road (m)")->required();
  cmd->add_option("--lateral", opts->lateral_m, "offset left of the driving lane centre (m)");
  cmd->add_option("--heading-deg", opts->heading_deg, "heading relative to the road (deg, left positive)");
  auto* lighting = cmd->add_option("--lighting", opts->lighting, "lighting preset: nominal, dim, bright, low_sun_glare, coloured");
  cmd->add_flag("--labels", opts->labels, "also write <out>_labels.png (ids), <out>_labels_colour.png, <out>_truth.png; print sign boxes");
  cmd->add_option("--out", opts->out, "output PNG")->required();
  cmd->add_option("--camera-yaml", opts->camera_yaml, "also write the camera's OpenCV YAML (for aurigasim lanes --camera)");
  cmd->add_option("--signs", opts->signs, "place N signs beside the road (cycling the nine types)");
  cmd->add_option("--sign-dir", opts->sign_dir, "folder of <type>.png sign artwork (default: the embedded official artwork)");
  cmd->add_option("--first-sign", opts->first_sign_m, "station of the first sign (m)");
  cmd->add_option("--frame", opts->frame, "frame index (seeds the sensor noise)");
  cmd->add_option("--distortion", opts->distortion, "k1 k2 p1 p2 k3")->expected(5);
  cmd->add_option("--msaa", opts->msaa, "multisample anti-aliasing samples (0 = off)")->check(CLI::Range(0, 16));
  cmd->add_option("--gl", opts->gl, "off-screen GL backend: osmesa (default) or egl")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  auto* width = cmd->add_option("--width", opts->width, "image width (px)");
  auto* height = cmd->add_option("--height", opts->height, "image height (px)");
  cmd->callback([opts, lighting, width, height]() {
    run(*opts, lighting->count() > 0, width->count() > 0 || height->count() > 0);
  });
}

}  // namespace auriga::app
