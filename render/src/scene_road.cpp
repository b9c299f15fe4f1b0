// Scene parts that need a tracks::Road (kept apart so prop-only scenes link without it).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "auriga/render/renderer.hpp"
#include "auriga/render/scene.hpp"
#include "scene_internal.hpp"

namespace auriga::render {
namespace {

// stations along the road: segment ends, and on curved segments steps that keep the chord
// error of the edges below 0.25 mm (fewer, larger triangles are cheaper for llvmpipe)
std::vector<double> surface_stations(const tracks::Road& road, double half_width_m) {
  const auto& cl = road.centerline();
  std::vector<double> s;
  for (std::size_t i = 0; i < cl.segments().size(); ++i) {
    const auto& seg = cl.segments()[i];
    const double s0 = cl.segment_start_m(i);
    const double k = std::max(std::abs(seg.curvature_start_1pm), std::abs(seg.curvature_end_1pm));
    int n = 1;
    if (k > 0) {
      // the outer edge has radius 1/k + half width: chord error = step^2 / (8 R)
      const double outer = 1.0 / k + half_width_m;
      const double step = std::min(0.25, std::sqrt(8.0 * 0.00025 * outer) / (outer * k));
      n = std::max(1, static_cast<int>(std::ceil(seg.length_m / step)));
    }
    for (int k = 0; k < n; ++k) s.push_back(s0 + seg.length_m * k / n);
  }
  s.push_back(cl.length_m());
  return s;
}

// file names of the official artwork, in SignType order (as tracks::sign_type_names())
constexpr const char* kSignFileNames[9] = {"stop", "parking", "priority", "crosswalk", "highway_entrance",
                                           "highway_exit", "roundabout", "one_way", "no_entry"};

}  // namespace

Scene build_scene(const tracks::Road& road, const std::vector<tracks::Prop>& props, const SceneConfig& config) {
  validate(config);
  Scene scene;

  // floor centred on the road's bounding box
  const double half = road.layout().half_width_m() + config.road_margin_m;
  const auto stations = surface_stations(road, half);
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  for (double s : stations) {
    const Eigen::Vector2d p = road.point_at(s, 0.0);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  detail::add_ground(scene, config, 0.5 * (lo + hi));

  // the mat: a strip between the two outer edges
  Batch mat;
  mat.kind = BatchKind::Road;
  mat.specular = config.road_specular;
  mat.shininess = config.road_shininess;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (std::size_t i = 0; i + 1 < stations.size(); ++i) {
    const Eigen::Vector2d r0 = road.point_at(stations[i], -half), l0 = road.point_at(stations[i], half);
    const Eigen::Vector2d r1 = road.point_at(stations[i + 1], -half), l1 = road.point_at(stations[i + 1], half);
    detail::add_quad(mat, {r0.x(), r0.y(), 0}, {r1.x(), r1.y(), 0}, {l1.x(), l1.y(), 0}, {l0.x(), l0.y(), 0}, up,
                     config.road_rgb, 0);
  }
  scene.batches.push_back(std::move(mat));

  // paint: one strip per piece, dashes exactly where tracks places them
  Batch paint;
  paint.kind = BatchKind::Marking;
  paint.specular = config.marking_specular;
  paint.shininess = 12;
  const double z = config.marking_lift_m;
  for (const tracks::MarkingPiece& piece : road.marking_pieces()) {
    const auto id = static_cast<std::uint32_t>(piece.marking + 1);
    for (std::size_t k = 0; k + 1 < piece.left_edge.size() && k + 1 < piece.right_edge.size(); ++k) {
      const auto& a = piece.right_edge[k];
      const auto& b = piece.right_edge[k + 1];
      const auto& c = piece.left_edge[k + 1];
      const auto& d = piece.left_edge[k];
      detail::add_quad(paint, {a.x(), a.y(), z}, {b.x(), b.y(), z}, {c.x(), c.y(), z}, {d.x(), d.y(), z}, up,
                       config.marking_rgb, id);
    }
  }
  scene.marking_count = road.layout().lane_count + 1;
  scene.batches.push_back(std::move(paint));

  detail::add_props(scene, props, config);
  return scene;
}

std::vector<tracks::Prop> roadside_signs(const tracks::Road& road, int count, double first_station_m,
                                         double spacing_m, const std::string& texture_dir, int first_id) {
  if (count < 0) throw std::invalid_argument("roadside_signs: count = " + std::to_string(count) + ": must be >= 0");
  const double spacing = spacing_m > 0 ? spacing_m : road.length_m() / std::max(1, count);
  const double offset = -(road.layout().half_width_m() + 0.06);
  std::vector<tracks::Prop> props;
  for (int i = 0; i < count; ++i) {
    const double s = road.centerline().normalize_station(first_station_m + i * spacing);
    const Eigen::Vector2d p = road.point_at(s, offset);
    tracks::Prop sign;
    sign.kind = tracks::PropKind::Sign;
    sign.id = first_id + i;
    sign.x_m = p.x();
    sign.y_m = p.y();
    sign.yaw_rad = road.centerline().heading_at(s) + std::numbers::pi;
    sign.length_m = sign.width_m = 0.06;
    sign.height_m = 0.20;
    sign.sign = static_cast<tracks::SignType>(i % 9);
    if (!texture_dir.empty())
      sign.texture = texture_dir + "/" + kSignFileNames[static_cast<std::size_t>(i % 9)] + ".png";
    props.push_back(sign);
  }
  return props;
}

Renderer::Renderer(const RendererConfig& config, const tracks::Road& road, const std::vector<tracks::Prop>& props)
    : Renderer(config, (validate(config), build_scene(road, props, config.scene))) {}

}  // namespace auriga::render
