// The sign dataset generator (sim/dataset_signs.hpp): rendered worlds and the paper's
// augmentation, written in the Ultralytics YOLO layout.
#include "auriga/sim/dataset_signs.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/lighting.hpp"
#include "auriga/render/renderer.hpp"
#include "auriga/render/scene.hpp"
#include "auriga/sim/archive.hpp"
#include "auriga/sim/sign_truth.hpp"
#include "auriga/stack/signs.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"

namespace auriga::sim {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kClasses = stack::kSignClassCount;

std::string num(double v) { return detail::format_double(v); }

void check_pair(const std::string& key, const std::array<double, 2>& v) {
  if (!(v[0] <= v[1])) throw std::invalid_argument("recipe." + key + " = [" + num(v[0]) + ", " + num(v[1]) + "]: min must not exceed max");
}

// ---------------------------------------------------------------------------------------------
// Randomness: one splitmix-seeded mt19937_64 stream per world and per image; the draws below
// use only the raw 64-bit output (no std:: distributions, whose algorithms are unspecified).

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

struct Rng {
  std::mt19937_64 g;
  Rng(std::uint64_t seed, std::uint64_t stream, std::uint64_t index)
      : g(splitmix64(seed ^ splitmix64(stream * 0x100000001b3ull + index))) {}
  double u01() { return static_cast<double>(g() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * u01(); }
  double sym(double r) { return uniform(-r, r); }
  double range(const std::array<double, 2>& v) { return uniform(v[0], v[1]); }
  double log_range(const std::array<double, 2>& v) { return std::exp(uniform(std::log(v[0]), std::log(v[1]))); }
  int integer(int lo, int hi) { return lo + static_cast<int>(g() % static_cast<std::uint64_t>(hi - lo + 1)); }
  bool chance(double p) { return u01() < p; }
  std::uint64_t next() { return g(); }
};

enum Stream : std::uint64_t { kWorld = 1, kImage = 2, kSplit = 3, kSheet = 4 };

// ---------------------------------------------------------------------------------------------
// One labelled box and one image's record

struct BoxRecord {
  int cls = 0;
  cv::Rect box;
  double distance_m = -1;       // < 0: unknown (augmented)
  double visible_fraction = 1;
  bool truncated = false, small = false, occluded = false, labelled = true;
  // augmentation parameters of a pasted crop (identity for rendered boxes)
  bool augmented = false, flip = false, erased = false;
  double size_px = 0, rotation_deg = 0, shear_deg = 0, brightness = 0, contrast = 1, saturation = 1, hue_deg = 0;
};

struct ImageRecord {
  int index = 0;
  int split = 0;
  std::string source;           // rendered, augmented
  std::uint64_t seed = 0;       // the image's own random stream
  std::string track, lighting, background;
  double x_m = 0, y_m = 0, yaw_deg = 0;
  double noise_sigma = 0;
  std::vector<BoxRecord> boxes;
};

const char* kSplitNames[3] = {"train", "val", "test"};

// ---------------------------------------------------------------------------------------------
// Worlds

struct World {
  tracks::Road road;
  std::string track;
  std::string lighting;
  render::RendererConfig config;
  std::vector<tracks::Prop> props;   // signs, lights and obstacles
  std::vector<int> targets;          // indices of the signs and lights in props
  std::vector<double> stations;      // station of each prop
  struct Walker {
    render::PedestrianLook look;
    double x_m = 0, y_m = 0, yaw_rad = 0, walked_m = 0;
  };
  std::vector<Walker> walkers;       // pedestrian dolls (distractors, unlabelled)
};

// the renderer of a world (its road and props, its dolls posed) and the dolls' figures
struct WorldRenderer {
  std::unique_ptr<render::Renderer> renderer;
  std::vector<render::PedestrianFigure> figures;  // of w.walkers, in order
};

WorldRenderer world_renderer(const World& w) {
  render::validate(w.config);
  render::Scene scene = render::build_scene(w.road, w.props, w.config.scene);
  std::vector<render::PedestrianFigure> figures;
  for (std::size_t k = 0; k < w.walkers.size(); ++k)
    figures.push_back(render::add_pedestrian(scene, w.walkers[k].look,
                                             render::kPropIdBase + static_cast<std::uint32_t>(w.props.size() + k)));
  auto r = std::make_unique<render::Renderer>(w.config, std::move(scene));
  for (std::size_t k = 0; k < w.walkers.size(); ++k)
    r->pose_pedestrian(figures[k], w.walkers[k].x_m, w.walkers[k].y_m, w.walkers[k].yaw_rad, w.walkers[k].walked_m);
  return {std::move(r), std::move(figures)};
}

render::RendererConfig camera_config(int imgsz) {
  render::RendererConfig c;
  c.camera.width_px = imgsz;
  c.camera.height_px = imgsz * 3 / 4;
  return c;
}

tracks::Road world_road(Rng& rng, const RenderedRecipe& r, std::string* name) {
  if (rng.chance(r.generated_track_fraction)) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      const std::uint64_t s = rng.next() % 1000000000ull;
      try {
        tracks::Road road = tracks::generate(tracks::GeneratorConfig{}, s);
        *name = "generated:" + std::to_string(s);
        return road;
      } catch (const tracks::GenerationError&) {
      }
    }
  }
  const auto presets = tracks::preset_names();
  const std::string p = presets[static_cast<std::size_t>(rng.integer(0, static_cast<int>(presets.size()) - 1))];
  *name = "preset:" + p;
  return tracks::preset(p);
}

// a world's lighting: the preset of its index (all five in turn), sun and exposure jittered
render::LightingConfig world_lighting(Rng& rng, const RenderedRecipe& r, int world, std::uint64_t seed,
                                      std::string* name) {
  const auto names = r.lightings.empty() ? render::lighting_preset_names() : r.lightings;
  *name = names[static_cast<std::size_t>((static_cast<std::uint64_t>(world) + seed) % names.size())];
  render::LightingConfig l = render::lighting_preset(*name);
  l.light_azimuth_deg = std::fmod(l.light_azimuth_deg + rng.sym(r.light_azimuth_jitter_deg) + 360.0, 360.0);
  l.exposure = std::clamp(l.exposure * rng.range(r.exposure_gain), 0.01, 100.0);
  return l;
}

// a box prop at p, heading yaw, its size drawn (length, width, height); the caller colours it
tracks::Prop box_prop(int id, const Eigen::Vector2d& p, double yaw_rad, Rng& rng) {
  tracks::Prop box;
  box.kind = tracks::PropKind::Box;
  box.id = id;
  box.x_m = p.x();
  box.y_m = p.y();
  box.yaw_rad = yaw_rad;
  box.length_m = rng.uniform(0.2, 0.45);
  box.width_m = rng.uniform(0.12, 0.2);
  box.height_m = rng.uniform(0.08, 0.2);
  return box;
}

// a palette colour with each channel moved by up to +-amount (clamped to 0..1)
std::array<double, 3> jittered(const std::array<double, 3>& c, double amount, Rng& rng) {
  std::array<double, 3> out{};
  for (std::size_t ch = 0; ch < 3; ++ch) out[ch] = std::clamp(c[ch] + rng.sym(amount), 0.0, 1.0);
  return out;
}

World make_world(const DatasetOptions& o, const DatasetRecipe& recipe, int world, bool with_props) {
  const RenderedRecipe& r = recipe.rendered;
  Rng rng(o.seed, kWorld, static_cast<std::uint64_t>(world) * 2 + (with_props ? 0 : 1));
  World w;
  w.road = world_road(rng, r, &w.track);
  w.config = camera_config(o.imgsz);
  w.config.lighting = world_lighting(rng, r, world, o.seed, &w.lighting);
  w.config.noise_seed = rng.next();
  const double len = w.road.length_m();
  const double half = w.road.layout().half_width_m();
  if (with_props) {
    // BFMC: signs on the right of the lane, the face ~20 cm high, facing the traffic; props
    // spread along the loop with at least min_spacing_m between them
    const int count = std::max(1, std::min(r.props_per_world, static_cast<int>(len / r.min_spacing_m)));
    const double spacing = len / count;
    const double start = rng.uniform(0, len);
    for (int i = 0; i < count; ++i) {
      const double s = w.road.centerline().normalize_station(start + i * spacing +
                                                             rng.uniform(0, std::max(0.0, spacing - r.min_spacing_m)));
      const Eigen::Vector2d p = w.road.point_at(s, -(half + rng.range(r.edge_offset_m)));
      tracks::Prop prop;
      prop.id = static_cast<int>(w.props.size()) + 1;
      prop.x_m = p.x();
      prop.y_m = p.y();
      prop.yaw_rad = w.road.centerline().heading_at(s) + std::numbers::pi + rng.sym(r.sign_yaw_jitter_deg) * kDeg;
      // drawn only when asked for: the default recipe's random stream (and bytes) stay as they were
      if (r.turned_away_p > 0 && rng.chance(r.turned_away_p)) prop.yaw_rad += std::numbers::pi;
      if (rng.chance(r.light_fraction)) {
        prop.kind = tracks::PropKind::TrafficLight;
        prop.light = static_cast<tracks::LightMode>(rng.integer(0, 2));  // fixed red, yellow, green
      } else {
        prop.kind = tracks::PropKind::Sign;
        prop.sign = static_cast<tracks::SignType>(rng.integer(0, 8));
        prop.length_m = prop.width_m = 0.06;
        prop.height_m = rng.range(r.face_height_m);
      }
      w.targets.push_back(static_cast<int>(w.props.size()));
      w.stations.push_back(s);
      w.props.push_back(prop);
    }
  }
  if (rng.chance(r.obstacle_p)) {
    // a parked box on the shoulder, before a prop (it may hide it from some poses)
    const double s = w.stations.empty() ? rng.uniform(0, len) : w.stations[rng.next() % w.stations.size()];
    const double ss = w.road.centerline().normalize_station(s - rng.uniform(0.2, 0.6));
    const Eigen::Vector2d p = w.road.point_at(ss, -(half + rng.uniform(0.0, 0.08)));
    tracks::Prop box = box_prop(static_cast<int>(w.props.size()) + 1, p, w.road.centerline().heading_at(ss), rng);
    box.color_rgb = {rng.uniform(0.05, 0.8), rng.uniform(0.05, 0.8), rng.uniform(0.05, 0.8)};
    w.props.push_back(box);
  }
  // drawn only when asked for: the default recipe's random stream (and bytes) stay as they were
  for (int k = 0; k < r.pedestrians_per_world; ++k) {
    // on the road or its shoulder, up to 2.5 m before a prop (where the camera looks)
    const double s = w.stations.empty() ? rng.uniform(0, len) : w.stations[rng.next() % w.stations.size()] - rng.uniform(0.0, 2.5);
    const double ss = w.road.centerline().normalize_station(s);
    const Eigen::Vector2d p = w.road.point_at(ss, rng.uniform(-(half + 0.15), half + 0.15));
    World::Walker wk;
    wk.x_m = p.x();
    wk.y_m = p.y();
    wk.yaw_rad = rng.uniform(-std::numbers::pi, std::numbers::pi);
    wk.walked_m = rng.uniform(0.0, 0.2);
    wk.look.height_m = rng.uniform(0.2, 0.3);
    wk.look.width_m = wk.look.height_m * rng.uniform(0.35, 0.45);
    wk.look.depth_m = wk.look.height_m * rng.uniform(0.2, 0.28);
    // clothes of any colour, a lamp's too (a red, yellow or green shirt is not a light)
    for (auto* c : {&wk.look.shirt_rgb, &wk.look.trousers_rgb})
      *c = {rng.uniform(0.02, 0.9), rng.uniform(0.02, 0.9), rng.uniform(0.02, 0.9)};
    // drawn only when asked for (the stream of recipes without it stays as it was)
    if (r.lamp_coloured_shirt_p > 0 && rng.chance(r.lamp_coloured_shirt_p)) {
      static constexpr std::array<std::array<double, 3>, 3> kLamps = {{{0.85, 0.08, 0.05},    // red
                                                                       {0.85, 0.55, 0.05},    // amber
                                                                       {0.10, 0.70, 0.20}}};  // green
      wk.look.shirt_rgb = jittered(kLamps[static_cast<std::size_t>(rng.integer(0, 2))], 0.1, rng);
    }
    w.walkers.push_back(wk);
  }
  // drawn only when asked for (the stream of recipes without it stays as it was)
  for (int k = 0; k < r.parked_boxes_per_world; ++k) {
    // the right shoulder, the other lane or the left shoulder (not the driving lane, where the
    // camera stands)
    const double s = rng.uniform(0, len);
    const int where = rng.integer(0, 2);
    const double off = where == 0 ? -(half + rng.uniform(0.02, 0.35))
                       : where == 1 ? rng.uniform(0.05, std::max(0.06, half - 0.05))
                                    : half + rng.uniform(0.02, 0.35);
    const Eigen::Vector2d p = w.road.point_at(s, off);
    const double yaw = w.road.centerline().heading_at(s) + rng.sym(0.3);
    tracks::Prop box = box_prop(static_cast<int>(w.props.size()) + 1, p, yaw, rng);
    static constexpr std::array<std::array<double, 3>, 5> kSignColours = {{{0.70, 0.10, 0.10},   // stop red
                                                                           {0.05, 0.20, 0.70},   // parking blue
                                                                           {0.85, 0.65, 0.05},   // priority yellow
                                                                           {0.05, 0.50, 0.20},   // highway green
                                                                           {0.90, 0.90, 0.90}}}; // white
    if (rng.chance(0.5)) {
      box.color_rgb = jittered(kSignColours[static_cast<std::size_t>(rng.integer(0, 4))], 0.08, rng);
    } else {
      box.color_rgb = {rng.uniform(0.05, 0.8), rng.uniform(0.05, 0.8), rng.uniform(0.05, 0.8)};
    }
    w.props.push_back(box);
  }
  return w;
}

// a camera pose in the driving lane, `behind_m` before station s, jittered
render::VehiclePose lane_pose(const World& w, const RenderedRecipe& r, Rng& rng, double s) {
  const tracks::Pose2 p = w.road.lane_pose_at(w.road.centerline().normalize_station(s));
  const Eigen::Vector2d left(-std::sin(p.heading_rad), std::cos(p.heading_rad));
  const Eigen::Vector2d q = p.position_m + rng.sym(r.lateral_jitter_m) * left;
  return {.x_m = q.x(), .y_m = q.y(), .yaw_rad = p.heading_rad + rng.sym(r.heading_jitter_deg) * kDeg};
}

// ---------------------------------------------------------------------------------------------
// Augmentation

/// An RGBA crop: BGRA, alpha 255 on the object.
struct Crop {
  cv::Mat bgra;
};

/// The sources of the pasted crops: the official artwork of the nine signs and a rendered
/// traffic light per lighting preset and lit lamp (rendered on a plain floor, alpha from the
/// renderer's object ids, so the crop holds the housing and its lamps only).
struct CropBank {
  std::array<Crop, 9> signs;
  std::map<std::string, std::array<Crop, 3>> lights;  // by lighting preset

  static CropBank build() {
    CropBank b;
    // the artwork cut to its opaque pixels, so that a crop's height is its box's
    for (int i = 0; i < 9; ++i) {
      const cv::Mat art = render::official_sign_texture(static_cast<tracks::SignType>(i));
      std::vector<cv::Mat> ch;
      cv::split(art, ch);
      b.signs[static_cast<std::size_t>(i)].bgra = art(cv::boundingRect(ch[3] >= 128)).clone();
    }
    for (const std::string& name : render::lighting_preset_names()) {
      std::array<Crop, 3> crops;
      for (int k = 0; k < 3; ++k) {
        tracks::Prop p;
        p.kind = tracks::PropKind::TrafficLight;
        p.id = 1;
        p.x_m = 0.45;
        p.yaw_rad = std::numbers::pi;
        p.light = static_cast<tracks::LightMode>(k);
        render::RendererConfig c;
        c.lighting = render::lighting_preset(name);
        c.lighting.noise_sigma = 0;
        c.camera.pitch_deg = -5;  // looking slightly up at the housing
        render::Renderer r(c, render::build_props_scene({p}, c.scene, {0.0, 0.0}));
        const cv::Mat frame = r.render({}, 0);
        const render::FrameTruth t = r.truth({});
        if (t.signs.size() != 1 || t.signs[0].truncated)
          throw std::logic_error("dataset: the traffic-light crop is not in view");
        const cv::Rect box = t.signs[0].box;
        cv::Mat bgra;
        cv::cvtColor(frame(box), bgra, cv::COLOR_BGR2BGRA);
        const cv::Mat ids = t.object_ids(box);
        for (int v = 0; v < bgra.rows; ++v)
          for (int u = 0; u < bgra.cols; ++u)
            bgra.at<cv::Vec4b>(v, u)[3] = ids.at<std::int32_t>(v, u) == static_cast<int>(render::kPropIdBase) ? 255 : 0;
        crops[static_cast<std::size_t>(k)].bgra = bgra;
      }
      b.lights[name] = crops;
    }
    return b;
  }
};

double iou(const cv::Rect& a, const cv::Rect& b) {
  const double i = (a & b).area();
  return i <= 0 ? 0.0 : i / (a.area() + b.area() - i);
}

// colour jitter of a BGRA crop (alpha kept): hue shift, saturation gain, then contrast about
// mid-grey and brightness
void colour_jitter(cv::Mat& bgra, double hue_deg, double sat, double contrast, double brightness) {
  if (hue_deg == 0 && sat == 1 && contrast == 1 && brightness == 0) return;
  std::vector<cv::Mat> ch;
  cv::split(bgra, ch);
  cv::Mat bgr, f;
  cv::merge(std::vector<cv::Mat>{ch[0], ch[1], ch[2]}, bgr);
  bgr.convertTo(f, CV_32F, 1.0 / 255.0);
  if (hue_deg != 0 || sat != 1) {
    cv::Mat hsv;
    cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);  // H in degrees [0, 360), S and V in [0, 1]
    std::vector<cv::Mat> h;
    cv::split(hsv, h);
    for (int v = 0; v < h[0].rows; ++v) {
      float* p = h[0].ptr<float>(v);
      float* q = h[1].ptr<float>(v);
      for (int u = 0; u < h[0].cols; ++u) {
        p[u] = static_cast<float>(std::fmod(p[u] + hue_deg + 360.0, 360.0));
        q[u] = static_cast<float>(std::min(1.0, q[u] * sat));
      }
    }
    cv::merge(h, hsv);
    cv::cvtColor(hsv, f, cv::COLOR_HSV2BGR);
  }
  f.convertTo(bgr, CV_8U, 255.0 * contrast, 128.0 * (1.0 - contrast) + brightness);
  std::vector<cv::Mat> out;
  cv::split(bgr, out);
  out.push_back(ch[3]);
  cv::merge(out, bgra);
}

struct Augmenter {
  const DatasetRecipe& recipe;
  const CropBank& bank;
  cv::Size size;

  // pastes one crop of class `cls` onto `img`; false when no free place was found
  bool paste(cv::Mat& img, int cls, const std::string& lighting, Rng& rng, std::vector<BoxRecord>& boxes,
             std::uint64_t noise_seed) const {
    const AugmentRecipe& a = recipe.augment;
    BoxRecord b;
    b.cls = cls;
    b.augmented = true;
    const bool light = stack::is_traffic_light(cls);
    cv::Mat src = light ? bank.lights.at(lighting)[static_cast<std::size_t>(cls - 9)].bgra.clone()
                        : bank.signs[static_cast<std::size_t>(cls)].bgra.clone();
    // every parameter drawn, in a fixed order, whether or not it is used
    b.size_px = rng.log_range(a.size_px);
    const bool flip_draw = rng.chance(a.flip_p);
    b.flip = flip_draw && stack::survives_horizontal_flip(cls);
    b.rotation_deg = rng.sym(a.rotation_deg);
    b.shear_deg = rng.sym(a.shear_deg);
    b.brightness = rng.sym(a.brightness);
    b.contrast = rng.range(a.contrast);
    b.saturation = rng.range(a.saturation);
    b.hue_deg = rng.sym(a.hue_deg);
    const bool erase = rng.chance(a.erase_p);
    const double erase_area = rng.range(a.erase_area);
    const double erase_aspect = std::exp(rng.uniform(std::log(0.3), std::log(3.3)));
    const double erase_u = rng.u01(), erase_v = rng.u01();
    const double pos_u = rng.u01(), pos_v = rng.u01();

    if (b.flip) cv::flip(src, src, 1);
    colour_jitter(src, b.hue_deg, b.saturation, b.contrast, b.brightness);
    // scale first (area filter), then rotate and shear about the centre into a canvas that holds it
    const double scale = b.size_px / src.rows;
    cv::Mat small;
    cv::resize(src, small, cv::Size(std::max(1, static_cast<int>(std::lround(src.cols * scale))),
                                    std::max(1, static_cast<int>(std::lround(src.rows * scale)))),
               0, 0, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const double th = b.rotation_deg * kDeg, sh = std::tan(b.shear_deg * kDeg);
    // x' = R * Shear * (x - c): Shear = [1 sh; 0 1], R counter-clockwise on screen
    const cv::Matx22d rot(std::cos(th), std::sin(th), -std::sin(th), std::cos(th));
    const cv::Matx22d m = rot * cv::Matx22d(1, sh, 0, 1);
    const cv::Point2d c(0.5 * (small.cols - 1), 0.5 * (small.rows - 1));
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const cv::Point2d p : {cv::Point2d(-0.5, -0.5), cv::Point2d(small.cols - 0.5, -0.5),
                                cv::Point2d(-0.5, small.rows - 0.5), cv::Point2d(small.cols - 0.5, small.rows - 0.5)}) {
      const cv::Vec2d q = m * cv::Vec2d(p.x - c.x, p.y - c.y);
      x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
    }
    const cv::Size canvas(static_cast<int>(std::ceil(x1 - x0)) + 2, static_cast<int>(std::ceil(y1 - y0)) + 2);
    if (canvas.width >= size.width || canvas.height >= size.height) return false;
    const cv::Point2d cc(0.5 * (canvas.width - 1), 0.5 * (canvas.height - 1));
    const cv::Matx23d warp(m(0, 0), m(0, 1), cc.x - (m(0, 0) * c.x + m(0, 1) * c.y), m(1, 0), m(1, 1),
                           cc.y - (m(1, 0) * c.x + m(1, 1) * c.y));
    cv::Mat piece;
    cv::warpAffine(small, piece, warp, canvas, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0, 0));
    // tight box of the opaque pixels
    std::vector<cv::Mat> ch;
    cv::split(piece, ch);
    const cv::Rect tight = cv::boundingRect(ch[3] >= 128);
    if (tight.area() == 0) return false;
    const cv::Point at(static_cast<int>(pos_u * (size.width - canvas.width)),
                       static_cast<int>(pos_v * (size.height - canvas.height)));
    b.box = tight + at;
    for (const BoxRecord& o : boxes)
      if (iou(o.box, b.box) > 0.0) return false;
    // alpha blend
    cv::Mat roi = img(cv::Rect(at, canvas));
    for (int v = 0; v < canvas.height; ++v) {
      const cv::Vec4b* p = piece.ptr<cv::Vec4b>(v);
      cv::Vec3b* q = roi.ptr<cv::Vec3b>(v);
      for (int u = 0; u < canvas.width; ++u) {
        const int al = p[u][3];
        if (al == 0) continue;
        for (int k = 0; k < 3; ++k) q[u][k] = static_cast<std::uint8_t>((p[u][k] * al + q[u][k] * (255 - al) + 127) / 255);
      }
    }
    // random erasing inside the box: noise around the erased area's mean colour
    if (erase) {
      const double area = erase_area * b.box.area();
      const int ew = std::clamp(static_cast<int>(std::lround(std::sqrt(area * erase_aspect))), 1, b.box.width);
      const int eh = std::clamp(static_cast<int>(std::lround(std::sqrt(area / erase_aspect))), 1, b.box.height);
      const cv::Rect e(b.box.x + static_cast<int>(erase_u * (b.box.width - ew)),
                       b.box.y + static_cast<int>(erase_v * (b.box.height - eh)), ew, eh);
      const cv::Scalar mean = cv::mean(img(e));
      cv::Mat fill(e.size(), CV_32FC3);
      cv::RNG noise(noise_seed);
      noise.fill(fill, cv::RNG::NORMAL, mean, cv::Scalar::all(a.erase_noise_sigma));
      fill.convertTo(img(e), CV_8U);
      b.erased = true;
    }
    b.small = std::min(b.box.width, b.box.height) < recipe.labels.min_box_px;
    b.labelled = !b.small;
    boxes.push_back(b);
    return true;
  }

  // one augmented image on `background` (BGR8 of `size`)
  void compose(cv::Mat& img, const std::string& lighting, Rng& rng, ImageRecord& rec) const {
    const AugmentRecipe& a = recipe.augment;
    const int n = rng.integer(a.objects[0], a.objects[1]);
    for (int i = 0; i < n; ++i) {
      const int cls = rng.integer(0, kClasses - 1);
      const std::uint64_t erase_seed = rng.next();
      // a few places for each crop; a crop that finds none is skipped
      for (int attempt = 0; attempt < 8; ++attempt) {
        Rng local(erase_seed, kImage, static_cast<std::uint64_t>(attempt));
        if (paste(img, cls, lighting, local, rec.boxes, erase_seed + attempt)) break;
      }
    }
    const bool noisy = rng.chance(a.noise_p);
    const double sigma = rng.range(a.noise_sigma);
    const std::uint64_t noise_seed = rng.next();
    if (noisy && sigma > 0) {
      cv::Mat n16(img.size(), CV_16SC3);
      cv::RNG r(noise_seed);
      r.fill(n16, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(sigma));
      cv::Mat w;
      img.convertTo(w, CV_16SC3);
      w += n16;
      w.convertTo(img, CV_8UC3);
      rec.noise_sigma = sigma;
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Backgrounds from photos

struct Photo {
  std::string name;
  cv::Mat bgr;
};

bool image_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" || e == ".webp";
}

std::vector<Photo> load_photos(const fs::path& dir) {
  std::vector<Photo> photos;
  if (dir.empty()) return photos;
  if (!fs::is_directory(dir)) throw std::invalid_argument("--backgrounds " + dir.string() + ": not a directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && image_extension(e.path())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    cv::Mat m = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (m.empty()) throw std::invalid_argument("background image " + f.string() + ": cannot be read or decoded");
    photos.push_back({f.filename().string(), m});
  }
  if (photos.empty()) throw std::invalid_argument("--backgrounds " + dir.string() + ": no images (png, jpg, bmp, tif, webp)");
  return photos;
}

// a random 4:3 region covering 30-100 % of the photo's width, resized to `size`
cv::Mat photo_background(const Photo& p, cv::Size size, Rng& rng) {
  const double aspect = static_cast<double>(size.width) / size.height;
  int w = p.bgr.cols, h = static_cast<int>(std::lround(w / aspect));
  if (h > p.bgr.rows) h = p.bgr.rows, w = static_cast<int>(std::lround(h * aspect));
  const double k = rng.uniform(0.3, 1.0);
  const int cw = std::max(8, static_cast<int>(w * k)), ch = std::max(6, static_cast<int>(h * k));
  const int x = static_cast<int>(rng.u01() * (p.bgr.cols - cw)), y = static_cast<int>(rng.u01() * (p.bgr.rows - ch));
  cv::Mat out;
  cv::resize(p.bgr(cv::Rect(x, y, std::min(cw, p.bgr.cols), std::min(ch, p.bgr.rows))), out, size, 0, 0, cv::INTER_AREA);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Output

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string image_name(int i) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", i);
  return buf;
}

std::string label_text(const ImageRecord& rec, cv::Size size) {
  std::string s;
  for (const BoxRecord& b : rec.boxes) {
    if (!b.labelled) continue;
    const double cx = (b.box.x + 0.5 * b.box.width) / size.width, cy = (b.box.y + 0.5 * b.box.height) / size.height;
    s += std::to_string(b.cls) + " " + fixed(cx, 6) + " " + fixed(cy, 6) + " " + fixed(double(b.box.width) / size.width, 6) +
         " " + fixed(double(b.box.height) / size.height, 6) + "\n";
  }
  return s;
}

const char* kManifestHeader =
    "image,split,source,seed,track,lighting,background,x_m,y_m,yaw_deg,noise_sigma,box,class,class_name,cx,cy,w,h,"
    "x0,y0,x1,y1,distance_m,visible_fraction,truncated,small,occluded,labelled,flip,size_px,rotation_deg,shear_deg,"
    "brightness,contrast,saturation,hue_deg,erased\n";

std::string manifest_rows(const ImageRecord& r, cv::Size size) {
  std::string head = "images/" + std::string(kSplitNames[r.split]) + "/" + image_name(r.index) + ".png," +
                     kSplitNames[r.split] + "," + r.source + "," + std::to_string(r.seed) + "," + r.track + "," +
                     r.lighting + "," + r.background + "," + fixed(r.x_m, 4) + "," + fixed(r.y_m, 4) + "," +
                     fixed(r.yaw_deg, 3) + "," + fixed(r.noise_sigma, 3) + ",";
  if (r.boxes.empty()) return head + "-1,-1" + std::string(24, ',') + "\n";  // box, class, 24 empty cells
  std::string s;
  const auto& names = stack::sign_class_names();
  for (std::size_t i = 0; i < r.boxes.size(); ++i) {
    const BoxRecord& b = r.boxes[i];
    s += head + std::to_string(i) + "," + std::to_string(b.cls) + "," + std::string(names[static_cast<std::size_t>(b.cls)]) +
         "," + fixed((b.box.x + 0.5 * b.box.width) / size.width, 6) + "," + fixed((b.box.y + 0.5 * b.box.height) / size.height, 6) +
         "," + fixed(double(b.box.width) / size.width, 6) + "," + fixed(double(b.box.height) / size.height, 6) + "," +
         std::to_string(b.box.x) + "," + std::to_string(b.box.y) + "," + std::to_string(b.box.br().x) + "," +
         std::to_string(b.box.br().y) + "," + (b.distance_m < 0 ? std::string() : fixed(b.distance_m, 4)) + "," +
         fixed(b.visible_fraction, 4) + "," + (b.truncated ? "1" : "0") + "," + (b.small ? "1" : "0") + "," +
         (b.occluded ? "1" : "0") + "," + (b.labelled ? "1" : "0") + "," + (b.flip ? "1" : "0") + "," +
         fixed(b.size_px, 3) + "," + fixed(b.rotation_deg, 3) + "," + fixed(b.shear_deg, 3) + "," + fixed(b.brightness, 3) +
         "," + fixed(b.contrast, 4) + "," + fixed(b.saturation, 4) + "," + fixed(b.hue_deg, 3) + "," + (b.erased ? "1" : "0") +
         "\n";
  }
  return s;
}

// The first line is the command that makes the same dataset again: every option that shapes it
// (not --jobs or --force), the recipe as this folder's own copy when it is not the default.
std::string data_yaml(const DatasetOptions& o, const DatasetRecipe& r) {
  std::string cmd = "aurigasim dataset signs --images " + std::to_string(o.images) + " --seed " + std::to_string(o.seed) +
                    " --augment " + (o.augment ? "paper" : "none") + " --imgsz " + std::to_string(o.imgsz);
  if (o.split != DatasetOptions{}.split) {
    std::ostringstream sp;
    sp << o.split[0] << "," << o.split[1] << "," << o.split[2];
    cmd += " --split " + sp.str();
  }
  if (!o.backgrounds.empty()) cmd += " --backgrounds " + fs::absolute(o.backgrounds).lexically_normal().string();
  if (recipe_yaml(r) != recipe_yaml(DatasetRecipe{}))
    cmd += " --recipe " + (fs::absolute(o.out) / "recipe.yaml").lexically_normal().string();
  std::string s = "# AurigaSim traffic-sign dataset (" + cmd + ")\n";
  s += "path: " + fs::absolute(o.out).lexically_normal().string() + "\n";
  s += "train: images/train\nval: images/val\ntest: images/test\n";
  s += "nc: " + std::to_string(kClasses) + "\nnames:\n";
  const auto& names = stack::sign_class_names();
  for (int i = 0; i < kClasses; ++i) s += "  " + std::to_string(i) + ": " + std::string(names[static_cast<std::size_t>(i)]) + "\n";
  return s;
}

void write_png(const fs::path& f, const cv::Mat& img) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes, {cv::IMWRITE_PNG_COMPRESSION, 1}))
    throw std::runtime_error("cannot encode " + f.string());
  tracks::write_file_atomic(f, std::string(bytes.begin(), bytes.end()));
}

void prepare_out(const DatasetOptions& o) {
  if (fs::exists(o.out) && !fs::is_directory(o.out))
    throw std::invalid_argument("--out " + o.out.string() + ": exists and is not a directory");
  if (fs::exists(o.out) && !fs::is_empty(o.out)) {
    if (!o.force)
      throw std::invalid_argument("--out " + o.out.string() + ": not empty (use --force to replace a dataset in it)");
    // a previous dataset's parts only: anything else in the folder stays
    for (const char* d : {"images", "labels"}) fs::remove_all(o.out / d);
    for (const char* f : {"data.yaml", "manifest.csv", "recipe.yaml"}) fs::remove(o.out / f);
  }
  for (const char* d : {"images", "labels"})
    for (const char* s : kSplitNames) fs::create_directories(o.out / d / s);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void validate(const DatasetRecipe& r) {
  const RenderedRecipe& a = r.rendered;
  for (const auto& l : a.lightings) render::lighting_preset(l);  // throws naming the known presets
  check_pair("rendered.distance_m", a.distance_m);
  check_pair("rendered.face_height_m", a.face_height_m);
  check_pair("rendered.edge_offset_m", a.edge_offset_m);
  check_pair("rendered.exposure_gain", a.exposure_gain);
  if (a.near_pedestrian_p > 0 && a.pedestrians_per_world < 1)
    throw std::invalid_argument("recipe.rendered.near_pedestrian_p = " + std::to_string(a.near_pedestrian_p) +
                                ": needs rendered.pedestrians_per_world >= 1 (the dolls it moves)");
  const AugmentRecipe& g = r.augment;
  if (g.objects[0] > g.objects[1])
    throw std::invalid_argument("recipe.augment.objects = [" + std::to_string(g.objects[0]) + ", " +
                                std::to_string(g.objects[1]) + "]: min must not exceed max");
  check_pair("augment.size_px", g.size_px);
  check_pair("augment.contrast", g.contrast);
  check_pair("augment.saturation", g.saturation);
  check_pair("augment.noise_sigma", g.noise_sigma);
  check_pair("augment.erase_area", g.erase_area);
}

DatasetRecipe load_recipe(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument("recipe " + file + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  const YAML::Node root = parse_yaml(ss.str(), file);
  DatasetRecipe r;
  if (!root.IsNull()) YamlReader::read(root, file, r);
  try {
    validate(r);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
  return r;
}

std::string recipe_yaml(const DatasetRecipe& r) {
  return "# aurigasim dataset signs --recipe: every range of the generator (docs/signs.md)\n" + YamlWriter::write(r);
}

void validate(const DatasetOptions& o) {
  if (o.out.empty()) throw std::invalid_argument("--out: required");
  if (o.images < 1 || o.images > 10000000) throw std::invalid_argument("--images " + std::to_string(o.images) + ": must be in [1, 10000000]");
  if (o.imgsz < 64 || o.imgsz > 4096 || o.imgsz % 4 != 0)
    throw std::invalid_argument("--imgsz " + std::to_string(o.imgsz) + ": must be a multiple of 4 in [64, 4096]");
  double sum = 0;
  for (double s : o.split) {
    if (!(s >= 0 && s <= 1)) throw std::invalid_argument("--split: each share must be in [0, 1], got " + num(s));
    sum += s;
  }
  if (std::abs(sum - 1.0) > 1e-6)
    throw std::invalid_argument("--split " + num(o.split[0]) + "," + num(o.split[1]) + "," + num(o.split[2]) +
                                ": the shares must sum to 1 (they sum to " + num(sum) + ")");
  if (o.jobs < 1 || o.jobs > 256) throw std::invalid_argument("--jobs " + std::to_string(o.jobs) + ": must be in [1, 256]");
}

namespace {

struct Plan {
  int rendered = 0, augmented = 0, per_world = 1;
  int rendered_worlds = 0, augmented_worlds = 0;
  std::vector<int> split;  // per image
};

Plan make_plan(const DatasetOptions& o, const DatasetRecipe& r) {
  Plan p;
  p.augmented = o.augment ? static_cast<int>(std::lround(o.images * r.augment.fraction)) : 0;
  p.rendered = o.images - p.augmented;
  p.per_world = r.rendered.images_per_world;
  p.rendered_worlds = (p.rendered + p.per_world - 1) / p.per_world;
  p.augmented_worlds = (p.augmented + p.per_world - 1) / p.per_world;
  // splits: a seeded permutation of the images, the first shares to train, then val, then test
  std::vector<int> order(static_cast<std::size_t>(o.images));
  for (int i = 0; i < o.images; ++i) order[static_cast<std::size_t>(i)] = i;
  Rng rng(o.seed, kSplit, 0);
  for (int i = o.images - 1; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[rng.next() % static_cast<std::uint64_t>(i + 1)]);
  const int n_train = static_cast<int>(std::lround(o.images * o.split[0]));
  const int n_val = std::min(o.images - n_train, static_cast<int>(std::lround(o.images * o.split[1])));
  p.split.assign(static_cast<std::size_t>(o.images), 2);
  for (int k = 0; k < o.images; ++k) p.split[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] = k < n_train ? 0 : k < n_train + n_val ? 1 : 2;
  return p;
}

// the rendered images of world w: [w * per_world, ...)
void run_rendered_world(const DatasetOptions& o, const DatasetRecipe& recipe, const Plan& plan, int w,
                        std::vector<ImageRecord>& records, const std::function<void(const ImageRecord&, const cv::Mat&)>& emit) {
  const World world = make_world(o, recipe, w, true);
  const WorldRenderer wr = world_renderer(world);
  render::Renderer& renderer = *wr.renderer;
  const cv::Size size(world.config.camera.width_px, world.config.camera.height_px);
  const double half_fov = 0.5 * world.config.camera.hfov_deg * kDeg;
  const int first = w * plan.per_world, last = std::min(plan.rendered, first + plan.per_world);
  for (int i = first; i < last; ++i) {
    ImageRecord& rec = records[static_cast<std::size_t>(i)];
    rec.index = i;
    rec.split = plan.split[static_cast<std::size_t>(i)];
    rec.source = "rendered";
    rec.seed = splitmix64(o.seed ^ splitmix64(static_cast<std::uint64_t>(i) + 0x5eed));
    rec.track = world.track;
    rec.lighting = world.lighting;
    rec.background = "rendered";
    Rng rng(rec.seed, kImage, 0);
    const int t = world.targets[rng.next() % world.targets.size()];
    const double d = rng.range(recipe.rendered.distance_m);
    const render::VehiclePose pose = lane_pose(world, recipe.rendered, rng, world.stations[static_cast<std::size_t>(t)] - d);
    rec.x_m = pose.x_m;
    rec.y_m = pose.y_m;
    rec.yaw_deg = pose.yaw_rad / kDeg;
    // drawn only when asked for: the default recipe's random stream (and bytes) stay as they were
    int near = -1;
    if (recipe.rendered.near_pedestrian_p > 0 && rng.chance(recipe.rendered.near_pedestrian_p)) {
      // a doll close before the camera, from mid-view to past the frame's edge (so that the frame
      // cuts it), either side; then back where the world put it
      near = static_cast<int>(rng.next() % world.walkers.size());
      const double ahead = rng.uniform(0.3, 1.5);
      const double bearing = (rng.chance(0.5) ? 1.0 : -1.0) * rng.uniform(0.5, 1.2) * half_fov;
      const double yaw = rng.uniform(-std::numbers::pi, std::numbers::pi), walked = rng.uniform(0.0, 0.2);
      const double a = pose.yaw_rad + bearing, r_m = ahead / std::cos(bearing);
      renderer.pose_pedestrian(wr.figures[static_cast<std::size_t>(near)], pose.x_m + r_m * std::cos(a),
                               pose.y_m + r_m * std::sin(a), yaw, walked);
    }
    const cv::Mat frame = renderer.render(pose, static_cast<std::uint64_t>(i));
    const render::FrameTruth truth = renderer.truth(pose);
    if (near >= 0) {
      const World::Walker& wk = world.walkers[static_cast<std::size_t>(near)];
      renderer.pose_pedestrian(wr.figures[static_cast<std::size_t>(near)], wk.x_m, wk.y_m, wk.yaw_rad, wk.walked_m);
    }
    if (o.on_rendered) o.on_rendered(i, frame, truth.object_ids);
    for (const render::SignBox& s : truth.signs) {
      BoxRecord b;
      b.cls = sign_class_id(s);
      b.box = s.box;
      b.distance_m = s.distance_m;
      b.visible_fraction = s.projected_pixels > 0 ? double(s.visible_pixels) / s.projected_pixels : 0.0;
      b.truncated = s.truncated;
      b.small = std::min(s.box.width, s.box.height) < recipe.labels.min_box_px;
      b.occluded = b.visible_fraction < recipe.labels.min_visible_fraction;
      b.labelled = !b.small && !b.occluded;
      rec.boxes.push_back(b);
    }
    emit(rec, frame);
  }
}

void run_augmented_world(const DatasetOptions& o, const DatasetRecipe& recipe, const Plan& plan, int w,
                         const CropBank& bank, const std::vector<Photo>& photos, std::vector<ImageRecord>& records,
                         const std::function<void(const ImageRecord&, const cv::Mat&)>& emit) {
  const World world = make_world(o, recipe, w, false);
  const WorldRenderer wr = world_renderer(world);
  render::Renderer& renderer = *wr.renderer;
  const cv::Size size(world.config.camera.width_px, world.config.camera.height_px);
  const Augmenter aug{recipe, bank, size};
  const std::string base_lighting = world.lighting;
  const int first = plan.rendered + w * plan.per_world, last = std::min(o.images, first + plan.per_world);
  for (int i = first; i < last; ++i) {
    ImageRecord& rec = records[static_cast<std::size_t>(i)];
    rec.index = i;
    rec.split = plan.split[static_cast<std::size_t>(i)];
    rec.source = "augmented";
    rec.seed = splitmix64(o.seed ^ splitmix64(static_cast<std::uint64_t>(i) + 0x5eed));
    rec.track = world.track;
    rec.lighting = world.lighting;
    Rng rng(rec.seed, kImage, 0);
    const bool photo = !photos.empty() && rng.chance(recipe.augment.photo_background_p);
    const std::size_t which = photos.empty() ? 0 : rng.next() % photos.size();
    const double s = rng.uniform(0, world.road.length_m());
    const render::VehiclePose pose = lane_pose(world, recipe.rendered, rng, s);
    cv::Mat img;
    if (photo) {
      img = photo_background(photos[which], size, rng);
      rec.background = "photo:" + photos[which].name;
      rec.track = "";
    } else {
      img = renderer.render(pose, static_cast<std::uint64_t>(i));
      rec.background = "rendered";
      rec.x_m = pose.x_m;
      rec.y_m = pose.y_m;
      rec.yaw_deg = pose.yaw_rad / kDeg;
    }
    aug.compose(img, base_lighting, rng, rec);
    emit(rec, img);
  }
}

}  // namespace

DatasetSummary generate_sign_dataset(const DatasetOptions& o, const DatasetRecipe& r,
                                     const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(o);
  validate(r);
  const std::vector<Photo> photos = load_photos(o.backgrounds);
  prepare_out(o);
  const Plan plan = make_plan(o, r);
  const CropBank bank = plan.augmented > 0 ? CropBank::build() : CropBank{};
  const cv::Size size = cv::Size(o.imgsz, o.imgsz * 3 / 4);

  std::vector<ImageRecord> records(static_cast<std::size_t>(o.images));
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  auto emit = [&](const ImageRecord& rec, const cv::Mat& img) {
    const fs::path stem = fs::path(kSplitNames[rec.split]) / image_name(rec.index);
    write_png(o.out / "images" / (stem.string() + ".png"), img);
    tracks::write_file_atomic(o.out / "labels" / (stem.string() + ".txt"), label_text(rec, size));
    const int n = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(n, o.images);
    }
  };
  // jobs: rendered worlds, then augmented ones, taken by the workers in turn
  const int jobs_total = plan.rendered_worlds + plan.augmented_worlds;
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    try {
      for (int j; (j = next++) < jobs_total;) {
        if (j < plan.rendered_worlds) run_rendered_world(o, r, plan, j, records, emit);
        else run_augmented_world(o, r, plan, j - plan.rendered_worlds, bank, photos, records, emit);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = jobs_total;
    }
  };
  const int threads = std::min(o.jobs, std::max(1, jobs_total));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);

  DatasetSummary sum;
  std::string manifest = kManifestHeader;
  for (const ImageRecord& rec : records) {
    manifest += manifest_rows(rec, size);
    ++sum.images;
    ++sum.per_split[static_cast<std::size_t>(rec.split)];
    (rec.source == "rendered" ? sum.rendered : sum.augmented)++;
    for (const BoxRecord& b : rec.boxes) {
      ++sum.boxes;
      sum.labelled += b.labelled;
      sum.truncated += b.truncated;
      sum.small += b.small;
      sum.occluded += b.occluded;
      if (b.labelled) ++sum.per_class[static_cast<std::size_t>(b.cls)];
    }
  }
  tracks::write_file_atomic(o.out / "manifest.csv", manifest);
  tracks::write_file_atomic(o.out / "recipe.yaml", recipe_yaml(r));
  // data.yaml last: its presence marks a finished dataset
  tracks::write_file_atomic(o.out / "data.yaml", data_yaml(o, r));
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

cv::Mat augmentation_contact_sheet(const DatasetRecipe& r, std::uint64_t seed, int imgsz, const fs::path& backgrounds,
                                   int cols, int rows) {
  validate(r);
  const std::vector<Photo> photos = load_photos(backgrounds);
  const CropBank bank = CropBank::build();
  DatasetOptions o;
  o.seed = seed;
  o.imgsz = imgsz;
  const cv::Size size(imgsz, imgsz * 3 / 4);
  const int tw = 400, th = 300;
  cv::Mat sheet(rows * th, cols * tw, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto& names = stack::sign_class_names();
  const int n = cols * rows;
  std::unique_ptr<render::Renderer> renderer;
  World world;
  int world_index = -1;
  for (int i = 0; i < n; ++i) {
    // a new world (lighting) every couple of samples, so the sheet spans the five lightings
    const int w = i / 2;
    if (w != world_index) {
      renderer.reset();
      world = make_world(o, r, w, false);
      renderer = std::make_unique<render::Renderer>(world.config, world.road, world.props);
      world_index = w;
    }
    ImageRecord rec;
    Rng rng(seed, kSheet, static_cast<std::uint64_t>(i));
    const bool photo = !photos.empty() && rng.chance(r.augment.photo_background_p);
    const std::size_t which = photos.empty() ? 0 : rng.next() % photos.size();
    const render::VehiclePose pose = lane_pose(world, r.rendered, rng, rng.uniform(0, world.road.length_m()));
    cv::Mat img = photo ? photo_background(photos[which], size, rng) : renderer->render(pose, static_cast<std::uint64_t>(i));
    const Augmenter aug{r, bank, size};
    aug.compose(img, world.lighting, rng, rec);
    // boxes and names drawn on the tile, at its scale (crisp text)
    cv::Mat tile;
    cv::resize(img, tile, cv::Size(tw, th), 0, 0, cv::INTER_AREA);
    const double k = static_cast<double>(tw) / img.cols;
    for (const BoxRecord& b : rec.boxes) {
      const cv::Scalar colour = b.labelled ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 160, 255);
      const cv::Rect rect(cv::Point(static_cast<int>(std::floor(b.box.x * k)), static_cast<int>(std::floor(b.box.y * k))),
                       cv::Point(static_cast<int>(std::ceil(b.box.br().x * k)), static_cast<int>(std::ceil(b.box.br().y * k))));
      cv::rectangle(tile, rect, colour, 1);
      std::string label = std::string(names[static_cast<std::size_t>(b.cls)]);
      if (b.flip) label += " (flip)";
      if (b.erased) label += " (erased)";
      int base = 0;
      const cv::Size ts = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.36, 1, &base);
      const cv::Point at(std::clamp(rect.x, 0, std::max(0, tw - ts.width)), std::max(ts.height + 2, rect.y - 3));
      cv::rectangle(tile, cv::Rect(at.x, at.y - ts.height - 2, ts.width, ts.height + 4), cv::Scalar(0, 0, 0), cv::FILLED);
      cv::putText(tile, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.36, colour, 1, cv::LINE_AA);
    }
    cv::putText(tile, photo ? "photo" : world.lighting, cv::Point(4, th - 6), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    tile.copyTo(sheet(cv::Rect((i % cols) * tw, (i / cols) * th, tw, th)));
  }
  return sheet;
}

}  // namespace auriga::sim
