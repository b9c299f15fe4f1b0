// Scene parts that need a tracks::Road (kept apart so prop-only scenes link without it).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "auriga/render/renderer.hpp"
#include "auriga/render/scene.hpp"
#include "scene_internal.hpp"

namespace auriga::render {
namespace {

// file names of the official artwork, in SignType order (as tracks::sign_type_names())
constexpr const char* kSignFileNames[9] = {"stop", "parking", "priority", "crosswalk", "highway_entrance",
                                           "highway_exit", "roundabout", "one_way", "no_entry"};

constexpr double kPaintMargin_m = 0.015;

// Levels of detail of the road surface and the paint: chord errors of the curves' sampling,
// finest first (the finest is what a camera 0.3 m above the road needs right under it: 0.44 px
// at 0.3 m depth with the default lens), and the longest chunk a frame may cull or coarsen.
constexpr double kLodChordError_m[] = {0.00025, 0.001, 0.004, 0.016};
constexpr double kChunkLength_m = 0.5;

// Fills `b` with chunks of the stations [a, b_m] (at most kChunkLength_m long), each at every
// level of detail: `emit(batch, stations)` appends one level's triangles between consecutive
// stations, sampled by Road::sample_stations with the level's chord error at lateral offsets
// up to `max_abs_offset_m`.
template <class Emit>
void add_chunked(Batch& b, const tracks::Road& road, double a, double b_m, double max_abs_offset_m, Emit emit) {
  b.lod_chord_error_m.assign(std::begin(kLodChordError_m), std::end(kLodChordError_m));
  const int n = std::max(1, static_cast<int>(std::ceil((b_m - a) / kChunkLength_m - 1e-9)));
  for (int c = 0; c < n; ++c) {
    const double c0 = a + (b_m - a) * c / n, c1 = c + 1 == n ? b_m : a + (b_m - a) * (c + 1) / n;
    BatchChunk chunk;
    chunk.lo = {1e30f, 1e30f, 1e30f};
    chunk.hi = {-1e30f, -1e30f, -1e30f};
    for (double tol : kLodChordError_m) {
      const auto first = b.vertices.size();
      emit(b, road.sample_stations(c0, c1, tol, max_abs_offset_m));
      chunk.first.push_back(static_cast<int>(first));
      chunk.count.push_back(static_cast<int>(b.vertices.size() - first));
      for (auto v = b.vertices.begin() + static_cast<std::ptrdiff_t>(first); v != b.vertices.end(); ++v)
        for (int k = 0; k < 3; ++k) {
          chunk.lo[k] = std::min(chunk.lo[k], v->position[k]);
          chunk.hi[k] = std::max(chunk.hi[k], v->position[k]);
        }
    }
    b.chunks.push_back(std::move(chunk));
  }
}

// The paint strips, read from tracks' own marking pieces so that the paint is exactly
// where tracks places it: a solid line is one piece, a dashed one a periodic run of pieces. A
// marking whose layout changes along the road (highway sections) becomes several strips: a
// strip runs while the offset, the width and the dash pattern stay the same.
// Seeded shadow casters beside the road, each side (ShadowConfig): a pole, a tree (trunk and a
// two-tier crown) or a building's edge (a long tall box), placed beyond the mat and any
// feature's extra mat, never on another part of the road. Drawn like props and casting shadows.
void add_shadow_casters(Scene& scene, const tracks::Road& road, const SceneConfig& config) {
  const ShadowConfig& sc = config.shadows;
  if (!sc.enabled || sc.casters_per_m <= 0) return;
  std::mt19937_64 rng(sc.seed ^ 0x736861646f77ull);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double edge = road.layout().half_width_m() + config.road_margin_m;
  double outer_right = edge, outer_left = edge;  // a feature's mat (parking bays) reaches farther
  for (const tracks::StationBox& m : tracks::feature_mat(road, config.road_margin_m)) {
    outer_right = std::max(outer_right, -m.lateral_min_m);
    outer_left = std::max(outer_left, m.lateral_max_m);
  }
  Batch solids;
  solids.kind = BatchKind::Solid;
  solids.specular = 0.1;
  solids.shininess = 8;
  solids.casts_shadow = true;
  const std::array<double, 3> pole_rgb = {0.30, 0.30, 0.32}, bark_rgb = {0.16, 0.10, 0.06},
                              leaf_rgb = {0.07, 0.16, 0.05}, wall_rgb = {0.45, 0.40, 0.34};
  const double length = road.length_m(), spacing = 1.0 / sc.casters_per_m;
  for (int side : {-1, 1}) {
    const double outer = side < 0 ? outer_right : outer_left;
    for (double s = spacing * u01(rng); s < length; s += spacing * (0.5 + u01(rng))) {
      const double kind = u01(rng), h = sc.height_m * (0.5 + u01(rng));
      const double depth = kind < 0.8 ? 0.0 : 0.3 + 0.5 * u01(rng);  // a building reaches back from its front
      const double d = side * (outer + sc.distance_m + 0.3 * u01(rng) + 0.5 * depth);
      const double st = road.centerline().normalize_station(s);
      const Eigen::Vector2d p = road.point_at(st, d);
      // not on (or hanging over) another part of a road that comes back near itself
      const tracks::Frenet f = road.project(p);
      if (std::abs(f.road_lateral_m) < outer + sc.distance_m + 0.5 * depth - 1e-6) continue;
      const double yaw = road.centerline().heading_at(st);
      const Eigen::Vector3d foot(p.x(), p.y(), 0.0);
      if (kind < 0.4) {
        detail::add_box(solids, foot, yaw, 0.02, 0.02, h, pole_rgb, 0);
        detail::add_box(solids, foot + Eigen::Vector3d(0, 0, h - 0.01), yaw, 0.02, 0.25 * h, 0.01, pole_rgb, 0);
      } else if (kind < 0.8) {
        const double r = 0.25 * h;
        detail::add_box(solids, foot, yaw, 0.035, 0.035, 0.55 * h, bark_rgb, 0);
        detail::add_box(solids, foot + Eigen::Vector3d(0, 0, 0.45 * h), yaw + 0.4, 2 * r, 2 * r, 0.35 * h, leaf_rgb, 0);
        detail::add_box(solids, foot + Eigen::Vector3d(0, 0, 0.7 * h), yaw + 1.1, 1.3 * r, 1.3 * r, 0.3 * h, leaf_rgb, 0);
      } else {
        detail::add_box(solids, foot, yaw, 0.6 + 1.2 * u01(rng), depth, 1.2 * h, wall_rgb, 0);
      }
    }
  }
  if (!solids.vertices.empty()) scene.batches.push_back(std::move(solids));
}

std::vector<PaintStrip> paint_strips(const tracks::Road& road) {
  const auto pieces = road.marking_pieces();
  std::vector<PaintStrip> out;
  const bool one_layout = road.features().highway.empty();
  for (int m = 0; m <= road.layout().lane_count; ++m) {
    // one style all along (not a solid edge dashed in front of a parking zone's bays)
    bool uniform = true;
    const tracks::MarkingPiece* first_of_m = nullptr;
    for (const auto& p : pieces) {
      if (p.marking != m) continue;
      if (!first_of_m) first_of_m = &p;
      uniform = uniform && p.style == first_of_m->style;
    }
    std::vector<std::vector<const tracks::MarkingPiece*>> runs;
    for (const auto& p : pieces) {
      if (p.marking != m) continue;
      bool joins = false;
      if (!runs.empty()) {
        const auto& run = runs.back();
        const tracks::MarkingPiece& last = *run.back();
        const double on = run.front()->station_end_m - run.front()->station_begin_m;
        joins = p.style == tracks::MarkingStyle::Dashed && last.style == tracks::MarkingStyle::Dashed &&
                p.offset_m == last.offset_m && p.width_m == last.width_m &&
                std::abs((p.station_end_m - p.station_begin_m) - on) < 1e-9 &&
                (run.size() < 2 || std::abs((p.station_begin_m - last.station_begin_m) -
                                            (run[1]->station_begin_m - run[0]->station_begin_m)) < 1e-9);
        // on one layout every piece of a marking is one strip, as it always was
        joins = joins || (one_layout && uniform);
      }
      if (joins) runs.back().push_back(&p);
      else runs.push_back({&p});
    }
    for (const auto& mine : runs) {
      const tracks::MarkingPiece& first = *mine.front();
      PaintStrip strip;
      strip.marking = m;
      strip.offset_m = first.offset_m;
      strip.half_width_m = 0.5 * first.width_m;
      strip.begin_m = first.station_begin_m;
      strip.end_m = mine.back()->station_end_m;
      strip.dash_on_m = strip.dash_period_m = strip.end_m - strip.begin_m;
      strip.loop = one_layout && uniform && first.style == tracks::MarkingStyle::Solid && road.centerline().closed();
      if (first.style == tracks::MarkingStyle::Dashed) {
        strip.dash_on_m = first.station_end_m - first.station_begin_m;
        strip.dash_period_m = mine.size() > 1 ? mine[1]->station_begin_m - mine[0]->station_begin_m
                                              : 2.0 * strip.dash_on_m + (strip.end_m - strip.begin_m);
        for (std::size_t k = 0; k < mine.size(); ++k) {
          const double a = strip.begin_m + static_cast<double>(k) * strip.dash_period_m;
          const double b = std::min(a + strip.dash_on_m, strip.end_m);
          if (std::abs(mine[k]->station_begin_m - a) > 1e-9 || std::abs(mine[k]->station_end_m - b) > 1e-9)
            throw std::logic_error("render: marking " + std::to_string(m) + " is not a periodic dash pattern");
        }
      }
      out.push_back(strip);
    }
  }
  return out;
}

}  // namespace

Scene build_scene(const tracks::Road& road, const std::vector<tracks::Prop>& props, const SceneConfig& config) {
  validate(config);
  Scene scene;

  // floor centred on the road's bounding box
  const double half = road.layout().half_width_m() + config.road_margin_m;
  const auto stations = road.sample_stations(0.0, road.length_m(), 0.00025, half);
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
  const auto& cl = road.centerline();
  add_chunked(mat, road, 0.0, road.length_m(), half, [&](Batch& b, const std::vector<double>& st) {
    for (std::size_t i = 0; i + 1 < st.size(); ++i) {
      const double s0 = cl.normalize_station(st[i]), s1 = cl.normalize_station(st[i + 1]);
      const Eigen::Vector2d r0 = road.point_at(s0, -half), l0 = road.point_at(s0, half);
      const Eigen::Vector2d r1 = road.point_at(s1, -half), l1 = road.point_at(s1, half);
      detail::add_quad(b, {r0.x(), r0.y(), 0}, {r1.x(), r1.y(), 0}, {l1.x(), l1.y(), 0}, {l0.x(), l0.y(), 0}, up,
                       config.road_rgb, 0);
    }
  });
  scene.batches.push_back(std::move(mat));
  scene.mat_rgb = config.road_rgb;
  scene.mat_specular = config.road_specular;
  scene.mat_shininess = config.road_shininess;

  // paint: one strip per marking, `kPaintMargin` wider than the paint on each side so that
  // the footprint of a pixel at the line's edge lies on it up to ~8 m away; it never leaves
  // the mat (margin <= road_margin_m), and on an open road it stops at the road's ends
  scene.paint = paint_strips(road);
  if (!road.features().empty()) {
    // the features' extra mat (parking bays beyond the road's edge), abutting the road's mat
    for (const tracks::StationBox& m : tracks::feature_mat(road, config.road_margin_m)) {
      const double lo = m.lateral_min_m, hi = m.lateral_max_m;
      Batch ext;
      ext.kind = BatchKind::Road;
      ext.specular = config.road_specular;
      ext.shininess = config.road_shininess;
      add_chunked(ext, road, m.station_begin_m, m.station_end_m, std::max(std::abs(lo), std::abs(hi)),
                  [&](Batch& b, const std::vector<double>& st) {
                    for (std::size_t i = 0; i + 1 < st.size(); ++i) {
                      const double s0 = cl.normalize_station(st[i]), s1 = cl.normalize_station(st[i + 1]);
                      const Eigen::Vector2d r0 = road.point_at(s0, lo), l0 = road.point_at(s0, hi);
                      const Eigen::Vector2d r1 = road.point_at(s1, lo), l1 = road.point_at(s1, hi);
                      detail::add_quad(b, {r0.x(), r0.y(), 0}, {r1.x(), r1.y(), 0}, {l1.x(), l1.y(), 0},
                                       {l0.x(), l0.y(), 0}, up, config.road_rgb, 0);
                    }
                  });
      scene.batches.push_back(std::move(ext));
    }
    // the features' paint first: drawn before the lane markings, over them
    std::vector<PaintStrip> strips;
    for (const tracks::FeaturePaint& f : tracks::feature_paint(road)) {
      PaintStrip p;
      p.marking = static_cast<int>(kFeaturePaintIdBase) + static_cast<int>(f.kind) - 1;
      p.offset_m = 0.5 * (f.box.lateral_min_m + f.box.lateral_max_m);
      p.half_width_m = 0.5 * (f.box.lateral_max_m - f.box.lateral_min_m);
      p.begin_m = f.box.station_begin_m;
      p.end_m = f.box.station_end_m;
      p.dash_on_m = p.dash_period_m = p.end_m - p.begin_m;
      p.overlay = true;
      strips.push_back(p);
    }
    // on a road with features every strip discards its unpainted fragments: where paint meets
    // paint (a stop line and the lane's edge, a highway section's first dash and the last city
    // one) no strip's margin hides another's paint; elsewhere the mat beneath shows the same colour
    for (PaintStrip& p : scene.paint) p.overlay = true;
    strips.insert(strips.end(), scene.paint.begin(), scene.paint.end());
    scene.paint = std::move(strips);
  }
  const double length = road.length_m();
  const bool closed = road.centerline().closed();
  for (std::size_t k = 0; k < scene.paint.size(); ++k) {
    const PaintStrip& p = scene.paint[k];
    const double margin = std::min(kPaintMargin_m, config.road_margin_m);
    const double w = p.half_width_m + margin;
    const double a = p.loop ? 0.0 : (closed ? p.begin_m - kPaintMargin_m : std::max(0.0, p.begin_m - kPaintMargin_m));
    const double b = p.loop ? length : (closed ? p.end_m + kPaintMargin_m : std::min(length, p.end_m + kPaintMargin_m));
    Batch paint;
    paint.kind = BatchKind::Marking;
    paint.paint = static_cast<int>(k);
    paint.specular = config.marking_specular;
    paint.shininess = 12;
    const auto id = static_cast<std::uint32_t>(p.marking + 1);
    const double z = config.marking_lift_m;
    add_chunked(paint, road, a, b, std::abs(p.offset_m) + w, [&](Batch& out, const std::vector<double>& st) {
      auto at = [&](double s, double d) {
        const Eigen::Vector2d q = road.point_at(cl.normalize_station(s), p.offset_m + d);
        return Eigen::Vector3d(q.x(), q.y(), z);
      };
      for (std::size_t i = 0; i + 1 < st.size(); ++i) {
        const Eigen::Vector2d t00(st[i] - p.begin_m, -w), t10(st[i + 1] - p.begin_m, -w),
            t11(st[i + 1] - p.begin_m, w), t01(st[i] - p.begin_m, w);
        detail::add_triangle(out, at(st[i], -w), at(st[i + 1], -w), at(st[i + 1], w), up, config.marking_rgb, id,
                             {t00, t10, t11});
        detail::add_triangle(out, at(st[i], -w), at(st[i + 1], w), at(st[i], w), up, config.marking_rgb, id,
                             {t00, t11, t01});
      }
    });
    scene.batches.push_back(std::move(paint));
  }
  scene.marking_count = road.layout().lane_count + 1;

  const std::size_t before_props = scene.batches.size();
  detail::add_props(scene, props, config);
  if (config.shadows.enabled && config.shadows.props)
    for (std::size_t i = before_props; i < scene.batches.size(); ++i)
      scene.batches[i].casts_shadow = scene.batches[i].dynamic < 0;
  add_shadow_casters(scene, road, config);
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
