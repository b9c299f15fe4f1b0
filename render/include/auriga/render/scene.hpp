// What the camera sees, as triangle batches on the CPU: road surface, ground, markings,
// signs, boxes and traffic lights. Built once from a road and props; uploaded by Renderer.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::render {

/// Which artwork a sign without its own texture file shows: the official BFMC artwork
/// (render/assets/signs, compiled into the library) or this project's own drawings.
enum class SignArtwork { Official, Builtin };

/// What real roads show beyond a clean mat (issue 17): a seeded procedural surface on the mat
/// and wear on the paint. Both off by default (strength 0, wear 0: the plain mat and paint).
struct AsphaltConfig {
  double strength = 0.0;        // contrast of the mat's tone patches and aggregate grain: 0 = off, 1 = strong
  double grain_m = 0.0015;      // size of the aggregate stones (faded to their mean where a pixel covers many)
  double patch_m = 0.5;         // size of the tone patches (repairs, dry and damp, oil)
  double wear = 0.0;            // paint wear: 0 = intact, 1 = heavily faded patches and chipped paint
  double wear_patch_m = 0.25;   // size of the faded patches of paint
  double chip_m = 0.006;        // size of the chips where the paint is gone
  std::uint64_t seed = 1;       // seeds the surface and the wear
};

template <class Ar>
void fields(Ar& ar, AsphaltConfig& c) {
  ar("strength", c.strength, "", 0, 1, "contrast of the mat's tone patches and aggregate grain (0 = plain mat)");
  ar("grain_m", c.grain_m, "m", 0.0005, 0.1, "size of the aggregate stones");
  ar("patch_m", c.patch_m, "m", 0.01, 20, "size of the tone patches");
  ar("wear", c.wear, "", 0, 1, "paint wear: faded patches and chips (0 = intact paint)");
  ar("wear_patch_m", c.wear_patch_m, "m", 0.01, 20, "size of the faded patches of paint");
  ar("chip_m", c.chip_m, "m", 0.0005, 0.2, "size of the chips of missing paint");
  ar("seed", c.seed, "", 0, 1.8e19, "seed of the surface and wear patterns");
}

/// Shadows across the road: seeded casters beside it (poles, trees, building edges) and the
/// scene's props, projected on the ground along the lighting's sun direction (a planar shadow
/// map of their real triangles; they fall on the mat, the paint and the floor, not on props).
struct ShadowConfig {
  bool enabled = false;          // off: no casters, no shadows (the plain scene)
  double casters_per_m = 0.5;    // seeded casters per metre of road on each side
  bool props = true;             // the scene's own static props (signs, lights, boxes) cast shadows too
  double strength = 0.85;        // fraction of the direct light a shadow blocks (ambient light stays)
  double distance_m = 0.12;      // nearest a caster stands beyond the mat's outer edge
  double height_m = 0.8;         // typical caster height (each drawn 0.5-1.5x; buildings are taller)
  double map_px_m = 0.004;       // ground size of one shadow-map texel (coarsened to fit 4096 texels a side)
  std::uint64_t seed = 1;        // seeds the casters
};

template <class Ar>
void fields(Ar& ar, ShadowConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "shadows of casters beside the road and of the props on the ground");
  ar("casters_per_m", c.casters_per_m, "1/m", 0, 20, "seeded casters (poles, trees, building edges) per metre, each side");
  ar("props", c.props, "", 0, 1, "the scene's static props cast shadows too");
  ar("strength", c.strength, "", 0, 1, "fraction of the direct light a shadow blocks");
  ar("distance_m", c.distance_m, "m", 0, 10, "nearest a caster stands beyond the mat's edge");
  ar("height_m", c.height_m, "m", 0.01, 20, "typical caster height");
  ar("map_px_m", c.map_px_m, "m", 0.0005, 0.1, "ground size of a shadow-map texel");
  ar("seed", c.seed, "", 0, 1.8e19, "seed of the casters");
}

/// A car's bonnet (hood) at the bottom of the view: a crowned, glossy painted surface fixed
/// to the car, in front of and below the camera, hiding the near road.
struct BonnetConfig {
  bool enabled = false;          // off: no bonnet
  double height_m = 0.14;        // height of the hood's front edge above the ground, at the car's centre line
  double length_m = 0.12;        // front edge ahead of the camera (default camera: the edge at row 348 of
                                 // 480, hiding the ground nearer than 0.40 m, the bird's-eye view's first 0.10 m)
  double width_m = 0.19;         // across the car
  double crown_m = 0.015;        // how much lower the hood's sides are than its centre line
  std::array<double, 3> rgb = {0.10, 0.13, 0.20};  // paint, linear RGB
  double specular = 1.0;         // gloss: strength of its sun highlight and sky reflection
  double shininess = 150.0;      // Blinn-Phong exponent (a polished paint: high)
};

template <class Ar>
void fields(Ar& ar, BonnetConfig& c) {
  ar("enabled", c.enabled, "", 0, 1, "a car bonnet at the bottom of the view");
  ar("height_m", c.height_m, "m", 0.0, 5, "height of its front edge above the ground");
  ar("length_m", c.length_m, "m", 0.005, 5, "front edge ahead of the camera");
  ar("width_m", c.width_m, "m", 0.01, 5, "width across the car");
  ar("crown_m", c.crown_m, "m", 0, 1, "drop of its sides below its centre line");
  ar("rgb", c.rgb, "", 0, 1, "paint colour, linear RGB");
  ar("specular", c.specular, "", 0, 10, "gloss: highlight and reflection strength");
  ar("shininess", c.shininess, "", 1, 2000, "Blinn-Phong exponent");
}

/// Materials and sizes of the built scene. Colours are linear RGB 0..1.
struct SceneConfig {
  std::array<double, 3> road_rgb = {0.010, 0.010, 0.011};    // black slate-like mat
  double road_specular = 0.9;          // strength of the road's specular reflection
  double road_shininess = 40.0;        // Blinn-Phong exponent of the road
  double road_margin_m = 0.10;         // black mat beyond the outer edge of the outer markings
  std::array<double, 3> ground_rgb = {0.42, 0.40, 0.36};     // floor around the track
  double ground_size_m = 40.0;         // side of the square floor, centred on the road
  std::array<double, 3> marking_rgb = {0.85, 0.85, 0.85};    // white paint
  double marking_specular = 0.25;      // paint is less glossy than the mat
  double marking_lift_m = 0.001;       // markings above the road (plus polygon offset)
  double sign_pole_width_m = 0.01;     // square pole of signs and traffic lights
  std::array<double, 3> pole_rgb = {0.25, 0.25, 0.27};       // poles and sign backs
  double sign_face_m = 0.06;           // sign face side when the prop's length_m / width_m <= 0
  double traffic_light_height_m = 0.24;  // total height of a traffic light without its own height_m (BFMC: 24 cm)
  double traffic_lamp_m = 0.045;       // lamp diameter (BFMC: 4.5 cm); the housing is sized to three
  SignArtwork sign_artwork = SignArtwork::Official;  // signs without a texture file
  AsphaltConfig asphalt;               // mat texture and paint wear (off by default)
  ShadowConfig shadows;                // shadows across the road (off by default)
  BonnetConfig bonnet;                 // the car's bonnet at the bottom of the view (off by default)
};

template <class Ar>
void fields(Ar& ar, SceneConfig& c) {
  ar("road_rgb", c.road_rgb, "", 0, 1, "road surface colour, linear RGB");
  ar("road_specular", c.road_specular, "", 0, 10, "road specular strength");
  ar("road_shininess", c.road_shininess, "", 1, 2000, "road Blinn-Phong exponent");
  ar("road_margin_m", c.road_margin_m, "m", 0, 2, "mat beyond the outer markings");
  ar("ground_rgb", c.ground_rgb, "", 0, 1, "floor colour, linear RGB");
  ar("ground_size_m", c.ground_size_m, "m", 1, 1000, "side of the floor square");
  ar("marking_rgb", c.marking_rgb, "", 0, 1, "paint colour, linear RGB");
  ar("marking_specular", c.marking_specular, "", 0, 10, "paint specular strength");
  ar("marking_lift_m", c.marking_lift_m, "m", 0, 0.01, "paint height above the mat");
  ar("sign_pole_width_m", c.sign_pole_width_m, "m", 0.001, 0.1, "pole side");
  ar("pole_rgb", c.pole_rgb, "", 0, 1, "pole colour, linear RGB");
  ar("sign_face_m", c.sign_face_m, "m", 0.01, 1, "default sign face side");
  ar("traffic_light_height_m", c.traffic_light_height_m, "m", 0.05, 2, "traffic light height");
  ar("traffic_lamp_m", c.traffic_lamp_m, "m", 0.005, 0.2, "traffic light lamp diameter");
  ar.choice("sign_artwork", c.sign_artwork, {{"official", SignArtwork::Official}, {"builtin", SignArtwork::Builtin}},
            "artwork of signs without a texture file: the official BFMC signs (embedded) or the built-in drawings");
  ar("asphalt", c.asphalt, "mat texture and paint wear (off by default)");
  ar("shadows", c.shadows, "shadows of casters beside the road and of props (off by default)");
  ar("bonnet", c.bonnet, "a car bonnet at the bottom of the view (off by default)");
}

/// Throws std::invalid_argument "scene.field = value: rule".
void validate(const SceneConfig& c);

/// One vertex: world position, normal, texture coordinate, linear colour.
struct Vertex {
  float position[3];
  float normal[3];
  float uv[2];
  float color[3];
};

/// What a batch is, for shading and for the ground-truth id pass (Background: the room's
/// walls, unlit, in the lighting's background colour; Marking: one PaintStrip, see there).
enum class BatchKind { Background, Road, Marking, Solid, Emissive, SignFace };

/// One marking as the renderer draws it. Its batch is a strip along the road, wider than the
/// paint by a margin on each side, whose vertices carry uv = (station - begin_m, lateral
/// offset - offset_m). Per pixel the shader computes the fraction of the pixel's footprint
/// that is paint, exactly across the line (the footprint's extent in the lateral offset is the
/// sum of two uniform variables) and box-filtered along it through the dash pattern in closed
/// form, and mixes the lit paint with the lit mat by it: lines stay crisp near and grey out
/// correctly far away, without multisampling or a texture's mip chain, and only the strip's
/// pixels pay for it.
struct PaintStrip {
  int marking = 0;               // marking index (label marking + 1)
  double offset_m = 0.0;         // centre's offset from the road centre, left positive
  double half_width_m = 0.01;    // half the painted width
  double dash_on_m = 0.0;        // painted length of a dash (== dash_period_m: solid)
  double dash_period_m = 0.0;    // dash + gap
  double begin_m = 0.0;          // first painted station
  double end_m = 0.0;            // last painted station (the end of the last dash)
  bool loop = false;             // a solid line all round a closed road: no ends
  /// Fragments without paint are discarded (so other paint beside it shows): a road feature's
  /// paint (bay lines, stop lines, zebra stripes, drawn before the lane markings), and every
  /// lane marking of a road that has features.
  bool overlay = false;
};

/// A piece of a batch that the renderer draws or skips per frame, at one of the batch's levels
/// of detail: level l is the same surface sampled with a chord error of at most
/// Batch::lod_chord_error_m[l], as the batch's vertices [first[l], first[l] + count[l]). All
/// levels share the chunk's end stations, so neighbouring chunks at different levels meet
/// without cracks. The renderer skips a chunk outside the view and draws the coarsest level
/// whose chord error projects to at most RendererConfig::lod_error_px.
struct BatchChunk {
  std::array<float, 3> lo{}, hi{};  // world bounding box of every level's vertices
  std::vector<int> first, count;    // per level, finest first, in vertices
};

/// A triangle list with one material. `object_ids` gives each triangle's truth id
/// (see FrameTruth: 0 = nothing, marking index + 1 for markings, kPropIdBase + prop index).
/// Without chunks the batch is drawn whole; with chunks (road surface, markings) its vertices
/// are the chunks' levels and only the chosen level of each visible chunk is drawn.
struct Batch {
  BatchKind kind = BatchKind::Solid;
  double specular = 0.2;
  double shininess = 16.0;
  int texture = -1;                       // index into Scene::textures, -1 = none
  int paint = -1;                         // Marking: index into Scene::paint
  bool texture_color = true;              // false: vertex colour, texture alpha only (sign backs)
  std::vector<Vertex> vertices;           // 3 per triangle
  std::vector<std::uint32_t> triangle_ids;  // one per triangle
  std::vector<double> lod_chord_error_m;    // chord error of each level, finest first (with chunks)
  std::vector<BatchChunk> chunks;           // empty: no levels of detail, drawn whole
  /// Its pixels make a truth box (FrameTruth::signs): a sign's front face is one without this
  /// flag (SignFace with texture_color); set on a traffic light's housing and lamps.
  bool truth_face = false;
  /// A traffic light's lamp (index into Scene::light_faces, -1: not a lamp): drawn in a frame
  /// only when (that light's state at the frame's time == lamp) equals lamp_lit, so each lamp
  /// has a lit (emissive) and an unlit (dark) batch and exactly one of them is drawn.
  int light = -1;
  tracks::LightState lamp = tracks::LightState::Red;
  bool lamp_lit = false;
  /// Its triangles throw shadows on the ground when shadows are on (ShadowConfig): the seeded
  /// casters, and the props when ShadowConfig::props.
  bool casts_shadow = false;
  /// A movable part (index into the scene's dynamic parts, -1: static): its vertices are in the
  /// part's own frame, placed in the world each frame by Renderer::set_dynamic_pose (a model
  /// matrix in the vertex shader: nothing is re-uploaded or rebuilt).
  int dynamic = -1;
};

/// Truth ids: lane markings are 1..kFeaturePaintIdBase-1 (marking index + 1), a road feature's
/// paint kFeaturePaintIdBase + tracks::FeatureKind (bay lines 512, stop lines 513, zebra
/// stripes 514: in FrameTruth::object_ids, not in marking_labels), props kPropIdBase + index in
/// the prop list.
inline constexpr std::uint32_t kFeaturePaintIdBase = 512;
inline constexpr std::uint32_t kPropIdBase = 1024;

/// A sign face's four world corners (top-left, top-right, bottom-right, bottom-left as seen
/// from the front), for truth boxes.
struct SignFace {
  int prop_index = 0;
  int prop_id = 0;
  tracks::SignType type = tracks::SignType::Stop;
  std::array<std::array<double, 3>, 4> corners{};
};

/// A traffic light: its housing's front face corners (as SignFace) and the prop, whose mode and
/// cycle give the lit lamp at a frame's time (tracks::light_state_at).
struct LightFace {
  int prop_index = 0;
  int prop_id = 0;
  tracks::Prop prop;
  std::array<std::array<double, 3>, 4> corners{};
  std::array<double, 3> normal{};  // unit, the way the lamps face: a housing seen from behind is no light
};

/// CPU scene: batches, RGBA textures (CV_8UC4, BGRA order as OpenCV loads them), sign faces.
/// The floor is not a batch: a flat floor under one directional light has one colour, so the
/// renderer clears to it and draws only the room's walls at the floor's edges (far cheaper in
/// a software rasterizer than a floor polygon under everything).
struct Scene {
  std::vector<Batch> batches;
  std::vector<cv::Mat> textures;
  std::vector<SignFace> sign_faces;
  std::vector<LightFace> light_faces;          // traffic lights (their lamps: Batch::light)
  std::vector<PaintStrip> paint;               // the markings' geometry (one Marking batch each)
  std::array<double, 3> mat_rgb = {0, 0, 0};   // the mat under the paint (for the paint shader)
  double mat_specular = 0.0, mat_shininess = 1.0;
  int marking_count = 0;                       // number of markings (labels 1..marking_count)
  bool has_floor = false;                      // false: nothing but the background colour
  std::array<double, 2> floor_center = {0, 0}; // world x, y of the floor square's centre
  double floor_size_m = 0.0;                   // side of the floor square
  std::array<double, 3> floor_rgb = {0, 0, 0}; // floor albedo, linear RGB
  int dynamic_parts = 0;                       // movable parts (Batch::dynamic 0..dynamic_parts-1)
};

/// How a pedestrian figure looks: a boxed doll of six parts (body and head, two legs, two arms),
/// its legs and arms swinging about the hips and shoulders with the gait. The BFMC rulebook
/// names a pedestrian doll without its size: 0.25 m tall by default.
struct PedestrianLook {
  double height_m = 0.25;                       // feet to the top of the head
  double width_m = 0.10;                        // across the shoulders, arms included
  double depth_m = 0.06;                        // front to back
  std::array<double, 3> shirt_rgb = {0.85, 0.55, 0.05};    // linear RGB
  std::array<double, 3> trousers_rgb = {0.08, 0.10, 0.30};
  std::array<double, 3> skin_rgb = {0.75, 0.50, 0.35};
  double swing_rad = 0.45;                      // amplitude of the legs' swing while walking
  double stride_m = 0.10;                       // walked distance per step (two steps a gait cycle)
};

/// A pedestrian figure added to a scene (add_pedestrian): its parts are the dynamic parts
/// first_part .. first_part + kParts - 1, in the order body, left leg, right leg, left arm, right arm.
struct PedestrianFigure {
  static constexpr int kParts = 5;
  int first_part = 0;
  PedestrianLook look;
  /// World-from-part transforms of its parts when it stands at (x_m, y_m) facing yaw_rad,
  /// having walked walked_m (the gait phase; 0 and every whole stride: legs together).
  std::array<Eigen::Isometry3d, kParts> part_poses(double x_m, double y_m, double yaw_rad, double walked_m) const;
};

/// Adds a pedestrian figure (its parts in their own frames, dynamic) with truth id `truth_id`
/// (FrameTruth::object_ids). Throws std::invalid_argument on non-positive sizes.
PedestrianFigure add_pedestrian(Scene& scene, const PedestrianLook& look, std::uint32_t truth_id);

/// The built-in artwork of a BFMC sign (256x256 BGRA, transparent outside the sign),
/// drawn by this project's own code.
cv::Mat builtin_sign_texture(tracks::SignType type, int size_px = 256);
/// The official BFMC artwork of a sign (256x256 BGRA, transparent outside the sign), embedded
/// in the binary at build time (render/assets/signs, MIT licence beside it): no file needed.
cv::Mat official_sign_texture(tracks::SignType type);
/// The artwork of `type` in the chosen style.
cv::Mat sign_texture(tracks::SignType type, SignArtwork artwork);
/// Loads an RGBA (or RGB, grey) image as BGRA; throws std::invalid_argument when unreadable.
cv::Mat load_sign_texture(const std::string& file);

/// Ground, road surface and markings of `road`, plus `props`. Throws std::invalid_argument
/// on a bad config or an unreadable sign texture.
Scene build_scene(const tracks::Road& road, const std::vector<tracks::Prop>& props,
                  const SceneConfig& config = {});
/// `count` BFMC signs on pillars beside the right edge of the road (face 6 x 6 cm, centre
/// 20 cm high, facing oncoming traffic), evenly spaced from `first_station_m`, cycling through
/// the nine types. With `texture_dir` non-empty each uses `<texture_dir>/<type name>.png`.
/// Ids are first_id, first_id + 1, ...
std::vector<tracks::Prop> roadside_signs(const tracks::Road& road, int count, double first_station_m = 1.0,
                                         double spacing_m = 0.0, const std::string& texture_dir = "",
                                         int first_id = 1);

/// Props on a bare floor (centred at `floor_center`), without a road.
Scene build_props_scene(const std::vector<tracks::Prop>& props, const SceneConfig& config = {},
                        std::array<double, 2> floor_center = {0.0, 0.0});

}  // namespace auriga::render
