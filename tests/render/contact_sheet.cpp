// Renders the contact sheet of docs/render.md: frames of the BFMC-style presets under
// several lightings, the official sign artwork (the embedded default) and the built-in one,
// traffic lights with their truth boxes.
//   render_contact_sheet OUT_DIR
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/stack/debug_view.hpp"
#include "auriga/tracks/generator.hpp"

using namespace auriga;

namespace {

render::VehiclePose lane_pose(const tracks::Road& road, double s, double lateral = 0.0, double dheading = 0.0) {
  const tracks::Pose2 p = road.lane_pose_at(road.centerline().normalize_station(s));
  const Eigen::Vector2d left(-std::sin(p.heading_rad), std::cos(p.heading_rad));
  const Eigen::Vector2d q = p.position_m + lateral * left;
  return {.x_m = q.x(), .y_m = q.y(), .yaw_rad = p.heading_rad + dheading};
}

// start station of the segment with the largest |curvature|
double sharpest_turn(const tracks::Road& road) {
  const auto& cl = road.centerline();
  std::size_t best = 0;
  double k = 0;
  for (std::size_t i = 0; i < cl.segments().size(); ++i) {
    const double ki = std::abs(cl.segments()[i].curvature_end_1pm);
    if (ki > k) k = ki, best = i;
  }
  return cl.segment_start_m(best);
}

void save(const std::filesystem::path& f, const cv::Mat& m) {
  const auto tmp = f.string() + ".tmp.png";
  cv::imwrite(tmp, m);
  std::filesystem::rename(tmp, f);
}

struct Shot {
  std::string name, caption;
  cv::Mat frame;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: render_contact_sheet OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  std::filesystem::create_directories(out);
  const tracks::Road oval = tracks::preset("oval");
  const tracks::Road sharp = tracks::preset("sharp_turns");
  std::vector<Shot> shots;

  auto shoot = [&](const std::string& name, const std::string& caption, const tracks::Road& road,
                   const std::vector<tracks::Prop>& props, const std::string& lighting, const render::VehiclePose& pose,
                   bool truth = false, render::SignArtwork artwork = render::SignArtwork::Official) {
    render::RendererConfig c;
    c.lighting = render::lighting_preset(lighting);
    c.scene.sign_artwork = artwork;
    render::Renderer r(c, road, props);
    Shot s{name, caption, r.render(pose, 1)};
    save(out / (name + ".png"), s.frame);
    shots.push_back(s);
    if (truth) {
      const render::FrameTruth t = r.truth(pose);
      // the colours of every debug picture (stack::palette): the driving lane's (lane 0's) right
      // marking (id 1) blue, its left marking (id 2) red, others green
      namespace pal = stack::palette;
      cv::Mat pic = s.frame / 3;
      auto bgr = [](const cv::Scalar& c) {
        return cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
      };
      for (int v = 0; v < pic.rows; ++v)
        for (int u = 0; u < pic.cols; ++u)
          if (int l = t.marking_labels.at<std::uint8_t>(v, u))
            pic.at<cv::Vec3b>(v, u) = l == 1 ? bgr(pal::kRight) : l == 2 ? bgr(pal::kLeft) : bgr(pal::kOtherMarking);
      for (const auto& b : t.signs) cv::rectangle(pic, b.box, pal::kSign, 1);
      stack::draw_legend(pic, {{pal::kLeft, "left marking"}, {pal::kRight, "right marking"},
                               {pal::kOtherMarking, "other marking"}, {pal::kSign, "sign / light box", true}},
                         {4, 4}, 0.7);
      save(out / (name + "_truth.png"), pic);
      shots.push_back({name + "_truth", caption + ": truth", pic});
    }
  };

  const auto oval_signs = render::roadside_signs(oval, 10, 1.2, 0.0);
  shoot("straight", "oval, straight, nominal", oval, oval_signs, "nominal", lane_pose(oval, 0.2));
  shoot("curve", "oval, entering the 1.5 m turn", oval, oval_signs, "nominal", lane_pose(oval, 2.7));
  const double hairpin = sharpest_turn(sharp);
  shoot("hairpin", "sharp_turns, 0.4 m turn", sharp, {}, "nominal", lane_pose(sharp, hairpin - 0.3));
  shoot("dim", "oval, dim", oval, oval_signs, "dim", lane_pose(oval, 0.2));
  shoot("glare", "oval, low sun glare", oval, oval_signs, "low_sun_glare", lane_pose(oval, 0.2));
  shoot("coloured", "oval, coloured light", oval, oval_signs, "coloured", lane_pose(oval, 2.7));
  shoot("bright", "oval, bright", oval, oval_signs, "bright", lane_pose(oval, 0.2));
  // the nine signs, one every 0.3 m on the first straight: the official artwork (embedded,
  // the default) and the built-in drawings
  const auto nine = render::roadside_signs(oval, 9, 0.6, 0.3);
  shoot("official_signs", "official BFMC artwork (default)", oval, nine, "nominal", lane_pose(oval, 0.0), true);
  shoot("builtin_signs", "built-in artwork", oval, nine, "nominal", lane_pose(oval, 0.0), true,
        render::SignArtwork::Builtin);
  // traffic lights (24 cm, 4.5 cm lamps): red, yellow, green beside the lane
  std::vector<tracks::Prop> lights;
  for (int k = 0; k < 3; ++k) {
    const double s = 0.7 + 0.35 * k;
    const Eigen::Vector2d p = oval.point_at(s, -(oval.layout().half_width_m() + 0.06));
    tracks::Prop l;
    l.kind = tracks::PropKind::TrafficLight;
    l.id = 20 + k;
    l.x_m = p.x();
    l.y_m = p.y();
    l.yaw_rad = oval.centerline().heading_at(s) + std::numbers::pi;
    l.light = static_cast<tracks::LightMode>(k);
    lights.push_back(l);
  }
  shoot("traffic_lights", "traffic lights: red, yellow, green", oval, lights, "nominal", lane_pose(oval, 0.0), true);
  shoot("traffic_lights_dim", "traffic lights, dim", oval, lights, "dim", lane_pose(oval, 0.0));

  // contact sheet: 3 columns of half-size tiles with captions
  const int tw = 320, th = 240, cols = 3;
  const int rows = static_cast<int>((shots.size() + cols - 1) / cols);
  cv::Mat sheet(rows * (th + 20), cols * tw, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const int x = static_cast<int>(i % cols) * tw, y = static_cast<int>(i / cols) * (th + 20);
    cv::Mat tile;
    cv::resize(shots[i].frame, tile, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
    tile.copyTo(sheet(cv::Rect(x, y, tw, th)));
    cv::putText(sheet, shots[i].caption, cv::Point(x + 4, y + th + 15), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  save(out / "contact_sheet.png", sheet);
  std::cout << "wrote " << (out / "contact_sheet.png").string() << "\n";
  return 0;
}
