#include "auriga/render/scene.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "check.hpp"
#include "scene_internal.hpp"

namespace auriga::render {

void validate(const SceneConfig& c) {
  using detail::check_range;
  const std::string s = "scene";
  check_range(s, "road_rgb", c.road_rgb, 0, 1);
  check_range(s, "road_specular", c.road_specular, 0, 10);
  check_range(s, "road_shininess", c.road_shininess, 1, 2000);
  check_range(s, "road_margin_m", c.road_margin_m, 0, 2);
  check_range(s, "ground_rgb", c.ground_rgb, 0, 1);
  check_range(s, "ground_size_m", c.ground_size_m, 1, 1000);
  check_range(s, "marking_rgb", c.marking_rgb, 0, 1);
  check_range(s, "marking_specular", c.marking_specular, 0, 10);
  check_range(s, "marking_lift_m", c.marking_lift_m, 0, 0.01);
  check_range(s, "sign_pole_width_m", c.sign_pole_width_m, 0.001, 0.1);
  check_range(s, "pole_rgb", c.pole_rgb, 0, 1);
  check_range(s, "sign_face_m", c.sign_face_m, 0.01, 1);
  check_range(s, "traffic_light_height_m", c.traffic_light_height_m, 0.05, 2);
  check_range(s, "traffic_lamp_m", c.traffic_lamp_m, 0.005, 0.2);
  const auto& a = c.asphalt;
  check_range(s + ".asphalt", "strength", a.strength, 0, 1);
  check_range(s + ".asphalt", "grain_m", a.grain_m, 0.0005, 0.1);
  check_range(s + ".asphalt", "patch_m", a.patch_m, 0.01, 20);
  check_range(s + ".asphalt", "wear", a.wear, 0, 1);
  check_range(s + ".asphalt", "wear_patch_m", a.wear_patch_m, 0.01, 20);
  check_range(s + ".asphalt", "chip_m", a.chip_m, 0.0005, 0.2);
  const auto& h = c.shadows;
  check_range(s + ".shadows", "casters_per_m", h.casters_per_m, 0, 20);
  check_range(s + ".shadows", "strength", h.strength, 0, 1);
  check_range(s + ".shadows", "distance_m", h.distance_m, 0, 10);
  check_range(s + ".shadows", "height_m", h.height_m, 0.01, 20);
  check_range(s + ".shadows", "map_px_m", h.map_px_m, 0.0005, 0.1);
  const auto& b = c.bonnet;
  check_range(s + ".bonnet", "height_m", b.height_m, 0, 5);
  check_range(s + ".bonnet", "length_m", b.length_m, 0.005, 5);
  check_range(s + ".bonnet", "width_m", b.width_m, 0.01, 5);
  check_range(s + ".bonnet", "crown_m", b.crown_m, 0, 1);
  check_range(s + ".bonnet", "rgb", b.rgb, 0, 1);
  check_range(s + ".bonnet", "specular", b.specular, 0, 10);
  check_range(s + ".bonnet", "shininess", b.shininess, 1, 2000);
}

namespace {

using Pts = std::vector<cv::Point>;

// BGRA colours of the artwork
const cv::Scalar kWhite(255, 255, 255, 255), kBlack(0, 0, 0, 255), kRed(30, 20, 215, 255),
    kBlue(230, 20, 10, 255), kYellow(0, 200, 255, 255), kGreen(90, 120, 0, 255);

cv::Point P(double x, double y, double k) { return {static_cast<int>(std::lround(x * k)), static_cast<int>(std::lround(y * k))}; }

void poly(cv::Mat& m, const Pts& p, const cv::Scalar& c) {
  cv::fillPoly(m, std::vector<Pts>{p}, c, cv::LINE_AA);
}

Pts regular(double cx, double cy, double r, int n, double phase, double k) {
  Pts p;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * std::numbers::pi * i / n;
    p.push_back(P(cx + r * std::cos(a), cy + r * std::sin(a), k));
  }
  return p;
}

void rounded_square(cv::Mat& m, double x0, double y0, double x1, double y1, double r, const cv::Scalar& c,
                    double k) {
  cv::rectangle(m, P(x0 + r, y0, k), P(x1 - r, y1, k), c, cv::FILLED, cv::LINE_AA);
  cv::rectangle(m, P(x0, y0 + r, k), P(x1, y1 - r, k), c, cv::FILLED, cv::LINE_AA);
  for (auto [x, y] : {std::pair{x0 + r, y0 + r}, {x1 - r, y0 + r}, {x0 + r, y1 - r}, {x1 - r, y1 - r}})
    cv::circle(m, P(x, y, k), static_cast<int>(r * k), c, cv::FILLED, cv::LINE_AA);
}

void centered_text(cv::Mat& m, const std::string& t, double cx, double cy, double scale, int thick,
                   const cv::Scalar& c, double k) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(t, cv::FONT_HERSHEY_DUPLEX, scale * k, static_cast<int>(thick * k), &base);
  cv::putText(m, t, cv::Point(static_cast<int>(cx * k - sz.width / 2.0), static_cast<int>(cy * k + sz.height / 2.0)),
              cv::FONT_HERSHEY_DUPLEX, scale * k, c, std::max(1, static_cast<int>(thick * k)), cv::LINE_AA);
}

void highway(cv::Mat& m, double k) {
  // green plate, the motorway pictogram: two carriageways under a bridge
  rounded_square(m, 48, 30, 208, 242, 6, kGreen, k);
  poly(m, {P(120, 48, k), P(126, 48, k), P(122, 112, k), P(104, 112, k)}, kWhite);
  poly(m, {P(130, 48, k), P(136, 48, k), P(152, 112, k), P(134, 112, k)}, kWhite);
  cv::rectangle(m, P(60, 114, k), P(196, 122, k), kWhite, cv::FILLED, cv::LINE_AA);
  poly(m, {P(82, 122, k), P(100, 122, k), P(98, 132, k), P(86, 132, k)}, kWhite);
  poly(m, {P(156, 122, k), P(174, 122, k), P(170, 132, k), P(158, 132, k)}, kWhite);
  poly(m, {P(103, 132, k), P(121, 132, k), P(116, 226, k), P(70, 226, k)}, kWhite);
  poly(m, {P(135, 132, k), P(153, 132, k), P(186, 226, k), P(140, 226, k)}, kWhite);
}

}  // namespace

cv::Mat builtin_sign_texture(tracks::SignType type, int size_px) {
  if (size_px < 16 || size_px > 4096) throw std::invalid_argument("sign texture size_px must be in [16, 4096]");
  cv::Mat m(size_px, size_px, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  const double k = size_px / 256.0;  // artwork drawn on a 256 grid
  using tracks::SignType;
  switch (type) {
    case SignType::Stop:
      // flats 2 px inside the square: the octagon fills the 6 x 6 cm face
      poly(m, regular(128, 128, 126 / std::cos(std::numbers::pi / 8), 8, std::numbers::pi / 8, k), kWhite);
      poly(m, regular(128, 128, 116 / std::cos(std::numbers::pi / 8), 8, std::numbers::pi / 8, k), kRed);
      centered_text(m, "STOP", 128, 128, 2.1, 7, kWhite, k);
      break;
    case SignType::Parking:
      rounded_square(m, 6, 6, 250, 250, 24, kBlue, k);
      centered_text(m, "P", 128, 126, 6.2, 22, kWhite, k);
      break;
    case SignType::Priority:
      poly(m, regular(128, 128, 126, 4, 0, k), kBlack);
      poly(m, regular(128, 128, 120, 4, 0, k), kWhite);
      poly(m, regular(128, 128, 88, 4, 0, k), kBlack);
      poly(m, regular(128, 128, 85, 4, 0, k), kYellow);
      break;
    case SignType::Crosswalk:
      rounded_square(m, 4, 4, 252, 252, 28, kBlue, k);
      poly(m, {P(128, 22, k), P(236, 220, k), P(20, 220, k)}, kWhite);
      for (int i = 0; i < 7; ++i)
        poly(m, {P(52 + 22 * i, 172, k), P(64 + 22 * i, 172, k), P(56 + 22 * i, 206, k), P(44 + 22 * i, 206, k)}, kBlack);
      cv::circle(m, P(126, 70, k), static_cast<int>(12 * k), kBlack, cv::FILLED, cv::LINE_AA);
      cv::line(m, P(124, 88, k), P(118, 140, k), kBlack, static_cast<int>(16 * k), cv::LINE_AA);
      cv::line(m, P(118, 140, k), P(100, 188, k), kBlack, static_cast<int>(11 * k), cv::LINE_AA);
      cv::line(m, P(118, 140, k), P(150, 184, k), kBlack, static_cast<int>(11 * k), cv::LINE_AA);
      cv::line(m, P(122, 96, k), P(94, 122, k), kBlack, static_cast<int>(8 * k), cv::LINE_AA);
      cv::line(m, P(126, 96, k), P(154, 126, k), kBlack, static_cast<int>(8 * k), cv::LINE_AA);
      break;
    case SignType::HighwayEntrance:
      highway(m, k);
      break;
    case SignType::HighwayExit:
      highway(m, k);
      cv::line(m, P(60, 230, k), P(200, 40, k), kRed, static_cast<int>(10 * k), cv::LINE_AA);
      break;
    case SignType::Roundabout: {
      cv::circle(m, P(128, 128, k), static_cast<int>(124 * k), kBlue, cv::FILLED, cv::LINE_AA);
      for (int i = 0; i < 3; ++i) {
        const double a0 = -80 + 120 * i;  // degrees, arcs turning clockwise on screen
        cv::ellipse(m, P(128, 128, k), cv::Size(static_cast<int>(82 * k), static_cast<int>(82 * k)), 0, a0 + 10,
                    a0 + 85, kWhite, static_cast<int>(20 * k), cv::LINE_AA);
        const double a = (a0 + 100) * std::numbers::pi / 180, t = a + std::numbers::pi / 2;
        const double hx = 128 + 82 * std::cos(a), hy = 128 + 82 * std::sin(a);
        const double bx = hx - 22 * std::cos(t), by = hy - 22 * std::sin(t);
        poly(m, {P(hx + 6 * std::cos(t), hy + 6 * std::sin(t), k), P(bx + 24 * std::cos(a), by + 24 * std::sin(a), k),
                 P(bx - 24 * std::cos(a), by - 24 * std::sin(a), k)},
             kWhite);
      }
      break;
    }
    case SignType::OneWay:
      rounded_square(m, 4, 4, 252, 252, 30, kBlue, k);
      poly(m, {P(128, 38, k), P(182, 130, k), P(146, 130, k), P(146, 226, k), P(110, 226, k), P(110, 130, k),
               P(74, 130, k)},
           kWhite);
      break;
    case SignType::NoEntry:
      cv::circle(m, P(128, 128, k), static_cast<int>(124 * k), kRed, cv::FILLED, cv::LINE_AA);
      cv::rectangle(m, P(38, 110, k), P(218, 146, k), kWhite, cv::FILLED, cv::LINE_AA);
      break;
  }
  return m;
}

cv::Mat load_sign_texture(const std::string& file) {
  cv::Mat m = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw std::invalid_argument("sign texture '" + file + "': cannot read the image");
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw std::invalid_argument("sign texture '" + file + "': needs 8 or 16 bits per channel");
  cv::Mat out;
  switch (m.channels()) {
    case 1: cv::cvtColor(m, out, cv::COLOR_GRAY2BGRA); break;
    case 3: cv::cvtColor(m, out, cv::COLOR_BGR2BGRA); break;
    case 4: out = m; break;
    default: throw std::invalid_argument("sign texture '" + file + "': unsupported channel count");
  }
  return out;
}

namespace detail {

namespace {
Vertex vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector2d& uv,
              const std::array<double, 3>& rgb) {
  return Vertex{{float(p.x()), float(p.y()), float(p.z())},
                {float(n.x()), float(n.y()), float(n.z())},
                {float(uv.x()), float(uv.y())},
                {float(rgb[0]), float(rgb[1]), float(rgb[2])}};
}
}  // namespace

void add_triangle(Batch& b, const Eigen::Vector3d& a, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                  const Eigen::Vector3d& normal, const std::array<double, 3>& rgb, std::uint32_t id,
                  const std::array<Eigen::Vector2d, 3>& uv) {
  b.vertices.push_back(vertex(a, normal, uv[0], rgb));
  b.vertices.push_back(vertex(c, normal, uv[1], rgb));
  b.vertices.push_back(vertex(d, normal, uv[2], rgb));
  b.triangle_ids.push_back(id);
}

void add_quad(Batch& b, const Eigen::Vector3d& a, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
              const Eigen::Vector3d& e, const Eigen::Vector3d& normal, const std::array<double, 3>& rgb,
              std::uint32_t id) {
  const Eigen::Vector2d t0(0, 0), t1(1, 0), t2(1, 1), t3(0, 1);
  add_triangle(b, a, c, d, normal, rgb, id, {t0, t1, t2});
  add_triangle(b, a, d, e, normal, rgb, id, {t0, t2, t3});
}

void add_ground(Scene& scene, const SceneConfig& config, const Eigen::Vector2d& center) {
  scene.has_floor = true;
  scene.floor_center = {center.x(), center.y()};
  scene.floor_size_m = config.ground_size_m;
  scene.floor_rgb = config.ground_rgb;
}

// a box in a local frame (centre of the footprint at `base`, yaw): five faces, no bottom
void add_box(Batch& b, const Eigen::Vector3d& base, double yaw, double lx, double ly, double lz,
             const std::array<double, 3>& rgb, std::uint32_t id) {
  const Eigen::Vector3d ex(std::cos(yaw), std::sin(yaw), 0), ey(-std::sin(yaw), std::cos(yaw), 0),
      ez = Eigen::Vector3d::UnitZ();
  auto P3 = [&](double sx, double sy, double sz) {
    return Eigen::Vector3d(base + ex * (sx * lx / 2) + ey * (sy * ly / 2) + ez * (sz * lz));
  };
  add_quad(b, P3(1, -1, 0), P3(1, 1, 0), P3(1, 1, 1), P3(1, -1, 1), ex, rgb, id);
  add_quad(b, P3(-1, 1, 0), P3(-1, -1, 0), P3(-1, -1, 1), P3(-1, 1, 1), -ex, rgb, id);
  add_quad(b, P3(1, 1, 0), P3(-1, 1, 0), P3(-1, 1, 1), P3(1, 1, 1), ey, rgb, id);
  add_quad(b, P3(-1, -1, 0), P3(1, -1, 0), P3(1, -1, 1), P3(-1, -1, 1), -ey, rgb, id);
  add_quad(b, P3(-1, -1, 1), P3(1, -1, 1), P3(1, 1, 1), P3(-1, 1, 1), ez, rgb, id);
}

namespace {

void add_disc(Batch& b, const Eigen::Vector3d& c, const Eigen::Vector3d& right, const Eigen::Vector3d& up,
              const Eigen::Vector3d& n, double r, const std::array<double, 3>& rgb, std::uint32_t id) {
  const int k = 24;
  for (int i = 0; i < k; ++i) {
    const double a0 = 2 * std::numbers::pi * i / k, a1 = 2 * std::numbers::pi * (i + 1) / k;
    const Eigen::Vector2d z = Eigen::Vector2d::Zero();
    add_triangle(b, c, c + r * (std::cos(a0) * right + std::sin(a0) * up),
                 c + r * (std::cos(a1) * right + std::sin(a1) * up), n, rgb, id, {z, z, z});
  }
}

}  // namespace

void add_props(Scene& scene, const std::vector<tracks::Prop>& props, const SceneConfig& config) {
  Batch solids;
  solids.kind = BatchKind::Solid;
  solids.specular = 0.25;
  solids.shininess = 24;
  Batch housings;  // traffic-light housings: their pixels make the lights' truth boxes
  housings.kind = BatchKind::Solid;
  housings.specular = 0.25;
  housings.shininess = 24;
  housings.truth_face = true;
  std::vector<Batch> lamps;  // per light and lamp: lit and unlit
  // one front and one back batch per texture
  std::map<int, std::pair<Batch, Batch>> faces;
  std::map<std::string, int> file_textures;
  std::map<int, int> builtin_textures;

  for (std::size_t i = 0; i < props.size(); ++i) {
    const tracks::Prop p = tracks::resolve_prop_sizes(props[i]);
    const auto id = kPropIdBase + static_cast<std::uint32_t>(i);
    const Eigen::Vector3d foot(p.x_m, p.y_m, 0.0);
    const Eigen::Vector3d n(std::cos(p.yaw_rad), std::sin(p.yaw_rad), 0.0);  // facing direction
    const Eigen::Vector3d right(-n.y(), n.x(), 0.0);  // right as seen by a viewer in front
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    const double pole = config.sign_pole_width_m;
    switch (p.kind) {
      case tracks::PropKind::Box:
        if (!(p.length_m > 0 && p.width_m > 0 && p.height_m > 0))
          throw std::invalid_argument("prop " + std::to_string(p.id) + ": a box needs positive extents");
        add_box(solids, foot, p.yaw_rad, p.length_m, p.width_m, p.height_m, p.color_rgb, id);
        break;
      case tracks::PropKind::Sign: {
        const double w = p.length_m > 0 ? p.length_m : config.sign_face_m;
        const double h = p.width_m > 0 ? p.width_m : config.sign_face_m;
        if (!(p.height_m > h / 2))
          throw std::invalid_argument("prop " + std::to_string(p.id) + ": sign face centre height " +
                                      std::to_string(p.height_m) + " m must exceed half the face height");
        int tex = 0;
        if (!p.texture.empty()) {
          auto it = file_textures.find(p.texture);
          if (it == file_textures.end()) {
            scene.textures.push_back(load_sign_texture(p.texture));
            it = file_textures.emplace(p.texture, static_cast<int>(scene.textures.size()) - 1).first;
          }
          tex = it->second;
        } else {
          const int key = static_cast<int>(p.sign);
          auto it = builtin_textures.find(key);
          if (it == builtin_textures.end()) {
            scene.textures.push_back(sign_texture(p.sign, config.sign_artwork));
            it = builtin_textures.emplace(key, static_cast<int>(scene.textures.size()) - 1).first;
          }
          tex = it->second;
        }
        const Eigen::Vector3d c = foot + up * p.height_m;
        const Eigen::Vector3d tl = c - right * (w / 2) + up * (h / 2), tr = c + right * (w / 2) + up * (h / 2),
                              br = c + right * (w / 2) - up * (h / 2), bl = c - right * (w / 2) - up * (h / 2);
        auto& [front, back] = faces[tex];
        detail::add_quad(front, tl, tr, br, bl, n, {1, 1, 1}, id);
        const Eigen::Vector3d off = -n * 0.002;
        detail::add_quad(back, tl + off, tr + off, br + off, bl + off, -n, config.pole_rgb, id);
        // the pole stands behind the face up to its centre
        add_box(solids, foot - n * (0.002 + pole / 2), p.yaw_rad, pole, pole, p.height_m, config.pole_rgb, id);
        SignFace f;
        f.prop_index = static_cast<int>(i);
        f.prop_id = p.id;
        f.type = p.sign;
        const Eigen::Vector3d corners[4] = {tl, tr, br, bl};
        for (int k = 0; k < 4; ++k) f.corners[k] = {corners[k].x(), corners[k].y(), corners[k].z()};
        scene.sign_faces.push_back(f);
        break;
      }
      case tracks::PropKind::TrafficLight: {
        // BFMC: 24 cm tall, three 4.5 cm lamps; a pole, then a dark housing fitting the three
        // lamps with a 5 mm rim, facing yaw. Each lamp is a lit (emissive) and an unlit (dark
        // lens) disc, of which the renderer draws one per frame by the light's state then.
        // the prop's own height when it gives one, else the scene's
        const double total = props[i].height_m > 0 ? props[i].height_m : config.traffic_light_height_m;
        const double d = config.traffic_lamp_m, gap = 0.005;
        const double hh = 3 * d + 4 * gap, hw = d + 2 * gap, hd = 0.04;
        if (!(total > hh + 0.01))
          throw std::invalid_argument("prop " + std::to_string(p.id) + ": traffic light height " +
                                      std::to_string(total) + " m leaves no pole under a housing of " +
                                      std::to_string(hh) + " m (3 lamps of scene.traffic_lamp_m)");
        const int light = static_cast<int>(scene.light_faces.size());
        add_box(solids, foot, p.yaw_rad, pole, pole, total - hh, config.pole_rgb, id);
        add_box(housings, foot + up * (total - hh), p.yaw_rad, hd, hw, hh, {0.03, 0.03, 0.03}, id);
        static const std::array<std::array<double, 3>, 3> lit = {{{1.6, 0.10, 0.05}, {1.5, 0.85, 0.05}, {0.10, 1.3, 0.45}}};
        static const std::array<std::array<double, 3>, 3> dark = {{{0.10, 0.015, 0.01}, {0.10, 0.07, 0.01}, {0.01, 0.08, 0.04}}};
        for (int k = 0; k < 3; ++k) {  // red on top, yellow, green
          const Eigen::Vector3d lc = foot + n * (hd / 2 + 0.001) + up * (total - gap - d / 2 - (d + gap) * k);
          for (bool on : {true, false}) {
            Batch b;
            b.kind = on ? BatchKind::Emissive : BatchKind::Solid;
            b.specular = 0.6;
            b.shininess = 60;
            b.truth_face = true;
            b.light = light;
            b.lamp = static_cast<tracks::LightState>(k);
            b.lamp_lit = on;
            add_disc(b, lc, right, up, n, d / 2, on ? lit[k] : dark[k], id);
            lamps.push_back(std::move(b));
          }
        }
        LightFace f;
        f.prop_index = static_cast<int>(i);
        f.prop_id = p.id;
        f.prop = p;
        const Eigen::Vector3d c = foot + n * (hd / 2) + up * (total - hh / 2);
        const Eigen::Vector3d corners[4] = {c - right * (hw / 2) + up * (hh / 2), c + right * (hw / 2) + up * (hh / 2),
                                            c + right * (hw / 2) - up * (hh / 2), c - right * (hw / 2) - up * (hh / 2)};
        for (int k = 0; k < 4; ++k) f.corners[k] = {corners[k].x(), corners[k].y(), corners[k].z()};
        f.normal = {n.x(), n.y(), n.z()};
        scene.light_faces.push_back(f);
        break;
      }
    }
  }
  if (!solids.vertices.empty()) scene.batches.push_back(std::move(solids));
  if (!housings.vertices.empty()) scene.batches.push_back(std::move(housings));
  for (Batch& b : lamps) scene.batches.push_back(std::move(b));
  for (auto& [tex, fb] : faces) {
    fb.first.kind = BatchKind::SignFace;
    fb.first.texture = tex;
    fb.first.specular = 0.15;
    fb.first.shininess = 20;
    fb.second.kind = BatchKind::SignFace;
    fb.second.texture = tex;
    fb.second.specular = 0.1;
    fb.second.shininess = 16;
    fb.second.texture_color = false;
    scene.batches.push_back(std::move(fb.first));
    scene.batches.push_back(std::move(fb.second));
  }
}

}  // namespace detail

namespace {

// a closed box (sole included: a swinging leg shows it) with its bottom face centre at `base`
void add_part_box(Batch& b, const Eigen::Vector3d& base, double lx, double ly, double lz,
                  const std::array<double, 3>& rgb, std::uint32_t id) {
  detail::add_box(b, base, 0.0, lx, ly, lz, rgb, id);
  const Eigen::Vector3d ex(lx / 2, 0, 0), ey(0, ly / 2, 0);
  detail::add_quad(b, base - ex + ey, base + ex + ey, base + ex - ey, base - ex - ey, -Eigen::Vector3d::UnitZ(), rgb, id);
}

// the doll's proportions, fractions of its height (legs to the hips, torso to the shoulders)
constexpr double kHip = 0.45, kShoulder = 0.80, kHead = 0.17, kArm = 0.34;

}  // namespace

PedestrianFigure add_pedestrian(Scene& scene, const PedestrianLook& look, std::uint32_t truth_id) {
  if (!(look.height_m > 0 && look.width_m > 0 && look.depth_m > 0 && look.stride_m > 0))
    throw std::invalid_argument("pedestrian: height_m, width_m, depth_m and stride_m must be > 0");
  PedestrianFigure f;
  f.first_part = scene.dynamic_parts;
  f.look = look;
  const double h = look.height_m, w = look.width_m, d = look.depth_m;
  const double torso_w = 0.70 * w, arm_w = 0.15 * w, leg_w = 0.30 * w;
  auto part = [&](int k) {
    Batch b;
    b.kind = BatchKind::Solid;
    b.specular = 0.15;
    b.shininess = 12;
    b.dynamic = f.first_part + k;
    return b;
  };
  // body: the torso on the hips, the neck and the head (its frame: the ground below the figure)
  Batch body = part(0);
  add_part_box(body, {0, 0, kHip * h}, 0.8 * d, torso_w, (kShoulder - kHip) * h, look.shirt_rgb, truth_id);
  add_part_box(body, {0, 0, kShoulder * h}, 0.3 * d, 0.25 * w, (1.0 - kShoulder - kHead) * h, look.skin_rgb, truth_id);
  add_part_box(body, {0, 0, (1.0 - kHead) * h}, 0.9 * kHead * h, 0.9 * kHead * h, kHead * h, look.skin_rgb, truth_id);
  scene.batches.push_back(std::move(body));
  // legs and arms hang from their joint (the part's origin)
  for (int k = 0; k < 2; ++k) {
    Batch leg = part(1 + k);
    add_part_box(leg, {0, 0, -kHip * h}, 0.6 * d, leg_w, kHip * h, look.trousers_rgb, truth_id);
    scene.batches.push_back(std::move(leg));
  }
  for (int k = 0; k < 2; ++k) {
    Batch arm = part(3 + k);
    add_part_box(arm, {0, 0, -kArm * h}, 0.5 * d, arm_w, kArm * h, look.shirt_rgb, truth_id);
    scene.batches.push_back(std::move(arm));
  }
  scene.dynamic_parts += PedestrianFigure::kParts;
  return f;
}

std::array<Eigen::Isometry3d, PedestrianFigure::kParts> PedestrianFigure::part_poses(double x_m, double y_m,
                                                                                   double yaw_rad,
                                                                                   double walked_m) const {
  const double h = look.height_m, w = look.width_m;
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.translate(Eigen::Vector3d(x_m, y_m, 0.0));
  root.rotate(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  // one gait cycle is two steps; the legs swing opposite, each arm against its leg
  const double swing = look.swing_rad * std::sin(std::numbers::pi * walked_m / look.stride_m);
  auto joint = [&](double y, double z, double angle) {
    Eigen::Isometry3d t = root;
    t.translate(Eigen::Vector3d(0.0, y, z));
    t.rotate(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
    return t;
  };
  const double leg_y = 0.15 * w, arm_y = 0.5 * (0.70 * w + 0.15 * w);
  return {root,
          joint(leg_y, kHip * h, swing),
          joint(-leg_y, kHip * h, -swing),
          joint(arm_y, kShoulder * h, -0.8 * swing),
          joint(-arm_y, kShoulder * h, 0.8 * swing)};
}

Scene build_props_scene(const std::vector<tracks::Prop>& props, const SceneConfig& config,
                        std::array<double, 2> floor_center) {
  validate(config);
  Scene scene;
  detail::add_ground(scene, config, {floor_center[0], floor_center[1]});
  detail::add_props(scene, props, config);
  return scene;
}

}  // namespace auriga::render
