// Development data for scripts/train-signs until `aurigasim dataset signs` is on main: a
// YOLO-format set (Ultralytics layout) of rendered frames with the renderer's truth boxes.
// Ten roads (the three presets, seven generated from the seed) x five lighting presets x N
// random poses in the driving lane (lateral +-8 cm, heading +-11 deg); signs of random types
// every ~0.9 m on the right; boxes under 6 px high or less than 60 % visible are left out (so
// they are background). No augmentation, no traffic lights (the renderer has no truth boxes for
// them yet). Every 8th frame goes to val.
//
//   render_sign_set OUT_DIR FRAMES_PER_ROAD_AND_LIGHTING SEED
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>
#include <opencv2/imgcodecs.hpp>
#include "auriga/render/renderer.hpp"
#include "auriga/render/scene.hpp"
#include "auriga/render/lighting.hpp"
#include "auriga/tracks/generator.hpp"
using namespace auriga;
int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: render_sign_set OUT_DIR FRAMES_PER_ROAD_AND_LIGHTING SEED\n";
    return 2;
  }
  const std::string out = argv[1];
  const int per = std::stoi(argv[2]);
  const unsigned seed = std::stoul(argv[3]);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  for (auto s : {"train", "val"}) {
    std::filesystem::create_directories(out + "/images/" + s);
    std::filesystem::create_directories(out + "/labels/" + s);
  }
  const char* lights[] = {"nominal", "dim", "bright", "low_sun_glare", "coloured"};
  int idx = 0;
  for (int r = 0; r < 10; ++r) {
    tracks::Road road = r < 3 ? tracks::preset(r == 0 ? "oval" : r == 1 ? "paper_fig8" : "sharp_turns")
                              : tracks::generate(tracks::GeneratorConfig{}, seed * 100 + r);
    const int count = std::max(9, static_cast<int>(road.length_m() / 0.9));
    auto props = render::roadside_signs(road, count, U(rng) * 2.0, 0.0);
    for (auto& p : props) p.sign = static_cast<tracks::SignType>(rng() % 9);
    for (int li = 0; li < 5; ++li) {
      render::RendererConfig cfg;
      cfg.lighting = render::lighting_preset(lights[(li + r) % 5]);
      render::Renderer ren(cfg, road, props);
      for (int k = 0; k < per; ++k, ++idx) {
        const double s = road.centerline().normalize_station(U(rng) * road.length_m());
        const auto lane = road.lane_pose_at(s);
        const double h = road.centerline().heading_at(s);
        const double lat = (U(rng) - 0.5) * 0.16;
        const Eigen::Vector2d left(-std::sin(h), std::cos(h));
        const Eigen::Vector2d p = lane.position_m + lat * left;
        const render::VehiclePose pose{.x_m = p.x(), .y_m = p.y(), .yaw_rad = lane.heading_rad + (U(rng) - 0.5) * 0.4};
        const cv::Mat f = ren.render(pose, static_cast<std::uint64_t>(idx));
        const auto t = ren.truth(pose);
        const std::string split = idx % 8 == 0 ? "val" : "train";
        char name[32];
        std::snprintf(name, sizeof name, "%05d", idx);
        cv::imwrite(out + "/images/" + split + "/" + name + ".png", f);
        std::ofstream lab(out + "/labels/" + split + "/" + name + ".txt");
        for (const auto& b : t.signs) {
          if (b.box.height < 6 || b.visible_pixels < 0.6 * b.projected_pixels) continue;
          lab << static_cast<int>(b.type) << " " << (b.box.x + b.box.width / 2.0) / f.cols << " "
              << (b.box.y + b.box.height / 2.0) / f.rows << " " << double(b.box.width) / f.cols << " "
              << double(b.box.height) / f.rows << "\n";
        }
      }
    }
  }
  std::ofstream y(out + "/data.yaml");
  y << "path: " << out << "\ntrain: images/train\nval: images/val\nnames: [stop, parking, priority, crosswalk, highway_entrance, highway_exit, roundabout, one_way, no_entry, traffic_light_red, traffic_light_yellow, traffic_light_green]\n";
  std::cout << idx << " frames\n";
}
