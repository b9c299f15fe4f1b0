// Renders the comparison picture of docs/render.md "What real roads show": one frame of the
// oval, plain and with each of the scene's real-road features (asphalt, worn paint, shadows,
// the bonnet) and with all of them, in the appearances `aurigasim eval lanes` uses.
//   render_realism_sheet OUT.png
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/tracks/generator.hpp"

using namespace auriga;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: render_realism_sheet OUT.png\n";
    return 2;
  }
  const tracks::Road road = tracks::preset("oval");
  const tracks::Pose2 p = road.lane_pose_at(1.0);
  const render::VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
  struct Panel {
    std::string name;
    bool asphalt, worn, shadows, bonnet;
  };
  const std::vector<Panel> panels = {{"plain", false, false, false, false}, {"asphalt", true, false, false, false},
                                     {"worn", false, true, false, false},    {"shadows", false, false, true, false},
                                     {"bonnet", false, false, false, true},  {"all", true, true, true, true}};
  std::vector<cv::Mat> tiles;
  for (const Panel& k : panels) {
    render::RendererConfig c;
    if (k.asphalt) {  // as sim::apply_eval_appearance("asphalt")
      c.scene.road_rgb = {0.045, 0.045, 0.048};
      c.scene.road_specular = 0.5;
      c.scene.asphalt.strength = 0.8;
    }
    if (k.worn) c.scene.asphalt.wear = 0.6;
    c.scene.shadows.enabled = k.shadows;
    c.scene.bonnet.enabled = k.bonnet;
    render::Renderer r(c, road, {});
    cv::Mat f = r.render(pose, 1);
    cv::copyMakeBorder(f, f, 30, 4, 2, 2, cv::BORDER_CONSTANT, cv::Scalar(255, 255, 255));
    cv::putText(f, k.name, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    tiles.push_back(f);
  }
  cv::Mat top, bottom, sheet;
  cv::hconcat(std::vector<cv::Mat>(tiles.begin(), tiles.begin() + 3), top);
  cv::hconcat(std::vector<cv::Mat>(tiles.begin() + 3, tiles.end()), bottom);
  cv::vconcat(top, bottom, sheet);
  cv::resize(sheet, sheet, {}, 0.6, 0.6, cv::INTER_AREA);
  if (!cv::imwrite(argv[1], sheet)) {
    std::cerr << "render_realism_sheet: cannot write " << argv[1] << "\n";
    return 1;
  }
  std::cout << "wrote " << argv[1] << "\n";
  return 0;
}
