#include "auriga/render/renderer.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/context.hpp"
#include "check.hpp"
#include "gl_api.hpp"

namespace auriga::render {

void validate(const RendererConfig& c) {
  validate(c.camera);
  validate(c.lighting);
  validate(c.scene);
  detail::check_range("render", "msaa_samples", c.msaa_samples, 0, 16);
  detail::check_range("render", "mat_grid_px", c.mat_grid_px, 1, 32);
  detail::check_range("render", "lod_error_px", c.lod_error_px, 0.0, 10.0);
  (void)resolve_backend(c.gl);  // an unknown AURIGA_GL is bad input too
}

namespace {

constexpr std::uint32_t kSignFaceFlag = 1u << 30;  // set on the id of a sign's front face
constexpr double kDeg = std::numbers::pi / 180.0;

const char* kSceneVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_col;
layout(location = 4) in uint a_id;
uniform mat4 u_mvp;
uniform mat4 u_model;  // a dynamic part's frame to the world; the identity for everything else
out vec3 v_pos;
out vec3 v_nrm;
out vec2 v_uv;
out vec3 v_col;
flat out uint v_id;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_pos = w.xyz; v_nrm = mat3(u_model) * a_nrm; v_uv = a_uv; v_col = a_col; v_id = a_id;
  gl_Position = u_mvp * w;
}
)";

// A marking's strip (MODE 5): each outer vertex moves in toward the line, keeping a margin of
// twice the lateral extent of a pixel's footprint at the vertex (from the pixel-to-ground
// Jacobian; 2 mm at least) where that is less than the strip's built margin. The fragment
// shader's coverage is zero beyond half that extent from the paint, so the pixels it loses
// were all mat, drawn now by the mat's own (cheaper) shader from the same grid. a_nrm holds
// the strip's lateral unit vector (set at upload), a_uv.y the lateral offset from the line.
const char* kPaintVs = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_col;
layout(location = 4) in uint a_id;
uniform mat4 u_mvp;
uniform vec3 u_eye;
uniform vec3 u_cam_x, u_cam_y, u_cam_z;  // the optical frame's axes in the world
uniform vec2 u_focal;                     // fx, fy (px)
uniform vec4 u_strip;
out vec3 v_pos;
out vec3 v_nrm;
out vec2 v_uv;
out vec3 v_col;
flat out uint v_id;
void main() {
  vec3 p = a_pos;
  vec2 uv = a_uv;
  float excess = abs(a_uv.y) - u_strip.x;
  vec3 r = a_pos - u_eye;
  vec3 q = vec3(dot(u_cam_x, r), dot(u_cam_y, r), dot(u_cam_z, r));
  if (excess > 0.0 && q.z > 1e-3) {
    vec3 jx = u_focal.x * (u_cam_x * q.z - u_cam_z * q.x) / (q.z * q.z);
    vec3 jy = u_focal.y * (u_cam_y * q.z - u_cam_z * q.y) / (q.z * q.z);
    float det = jx.x * jy.y - jx.y * jy.x;
    if (abs(det) > 1e-9) {
      vec2 gx = vec2(jy.y, -jy.x) / det, gy = vec2(-jx.y, jx.x) / det;  // ground per pixel step
      float extent = abs(dot(a_nrm.xy, gx)) + abs(dot(a_nrm.xy, gy));
      float shift = excess - min(excess, 2.0 * extent + 0.002);
      float side = sign(a_uv.y);
      p -= side * shift * a_nrm;
      uv.y -= side * shift;
    }
  }
  v_pos = p; v_nrm = vec3(0.0, 0.0, 1.0); v_uv = uv; v_col = a_col; v_id = a_id;
  gl_Position = u_mvp * vec4(p, 1.0);
}
)";

// The paint of one marking (MODE 5), shared by the colour and the id shaders. v_uv is
// (station - begin, lateral offset - centre) in metres; u_strip = (half width, dash on,
// dash period, painted run length); u_loop: a solid line without ends. Across the line the
// coverage is the exact area fraction of the pixel's footprint (locally affine, so the
// offset over the pixel is the sum of two uniform variables of widths |dd/dx| and |dd/dy|,
// whose CDF is paint_cdf); along it a box of the footprint's equal-variance length
// integrates the dash pattern in closed form (paint_run: painted length in [a, b]).
const char* kPaintGlsl = R"(
uniform vec4 u_strip;
uniform bool u_loop;
float paint_cdf(float x, float w1, float w2) {  // w1 >= w2 > 0
  float a = 0.5 * (w1 + w2), b = 0.5 * (w1 - w2), ax = abs(x);
  float t = max(a - ax, 0.0);
  float half_mass = ax <= b ? ax / w1 : 0.5 - t * t / (2.0 * w1 * w2);
  return 0.5 + sign(x) * half_mass;
}
float paint_run(float a, float b) {
  if (u_loop) return b - a;
  a = clamp(a, 0.0, u_strip.w);
  b = clamp(b, 0.0, u_strip.w);
  float ka = floor(a / u_strip.z), kb = floor(b / u_strip.z);
  return (kb - ka) * u_strip.y + min(b - kb * u_strip.z, u_strip.y) - min(a - ka * u_strip.z, u_strip.y);
}
float paint_coverage(vec2 sd) {
  vec2 gx = dFdx(sd), gy = dFdy(sd);
  float w1 = max(max(abs(gx.y), abs(gy.y)), 1e-6);
  float w2 = max(min(abs(gx.y), abs(gy.y)), 1e-4 * w1);
  float ws = max(sqrt(gx.x * gx.x + gy.x * gy.x), 1e-6);
  float across = paint_cdf(u_strip.x - sd.y, w1, w2) - paint_cdf(-u_strip.x - sd.y, w1, w2);
  return across * paint_run(sd.x - 0.5 * ws, sd.x + 0.5 * ws) / ws;
}
bool paint_at_centre(vec2 sd) {
  if (abs(sd.y) >= u_strip.x) return false;
  if (u_loop) return true;
  if (sd.x < 0.0 || sd.x >= u_strip.w) return false;
  return sd.x - floor(sd.x / u_strip.z) * u_strip.z < u_strip.y;
}
)";

// MODE (a compile-time define, one program each, no per-fragment branching in llvmpipe):
// 0 lit vertex colour, 1 emissive, 2 lit texture, 3 lit vertex colour with texture alpha,
// 4 the mat (its lit, toned colour read from the screen grid: mat_grid), 5 a marking's strip:
// the lit paint (vertex colour, an up-facing plane: constant normal) mixed by its coverage
// with the mat's colour from the same grid
const char* kSceneFs = R"(
in vec3 v_pos;
in vec3 v_nrm;
in vec2 v_uv;
in vec3 v_col;
flat in uint v_id;
uniform sampler2D u_tex;
uniform vec3 u_eye;
uniform vec3 u_light_dir;
uniform vec3 u_light;
uniform vec3 u_ambient;
uniform vec3 u_sky;
uniform float u_spec;
uniform float u_shin;
uniform float u_exposure;
uniform float u_inv_gamma;
uniform sampler2D u_mat_grid;
uniform vec2 u_grid_scale;
uniform vec2 u_grid_offset;
uniform float u_gamma;
out vec4 o_color;
#ifdef REAL
// what real roads show (SceneConfig::asphalt, shadows): seeded value noise on the world's
// ground coordinates, and a planar shadow map of the casters on the ground
uniform uint u_seed;
uniform vec3 u_mat_rgb;
uniform float u_mat_spec;
uniform float u_mat_shin;
uniform vec4 u_asphalt;  // strength, 1 / grain, 1 / patch, unused
uniform vec4 u_wear;     // wear, 1 / faded patch, 1 / chip, unused
uniform sampler2D u_shadow;
uniform vec2 u_shadow_origin;
uniform vec2 u_shadow_scale;
uniform float u_shadow_strength;
float cell(ivec2 c, uint salt) {
  uint h = uint(c.x) * 0x8da6b343u + uint(c.y) * 0xd8163841u + (u_seed + salt) * 0xcb1ab31fu;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  return float(h >> 8) * (1.0 / 16777216.0);
}
float vnoise(vec2 p, uint salt) {
  vec2 i = floor(p), f = p - i;
  f = f * f * (3.0 - 2.0 * f);
  ivec2 c = ivec2(i);
  return mix(mix(cell(c, salt), cell(c + ivec2(1, 0), salt), f.x),
             mix(cell(c + ivec2(0, 1), salt), cell(c + ivec2(1, 1), salt), f.x), f.y);
}
// how many cells of size 1 / k the pixel's footprint covers: fine detail fades to its mean
float detail_fade(vec2 xy, float k) { return clamp(1.5 - length(fwidth(xy)) * k, 0.0, 1.0); }
// the mat's albedo factor: tone patches, aggregate stones in a darker binder, fine grit
float asphalt(vec2 xy) {
#ifdef ASPHALT
  float s = u_asphalt.x;
  float patches = 0.65 * vnoise(xy * u_asphalt.z, 1u) + 0.35 * vnoise(xy * (2.7 * u_asphalt.z), 2u);
  float tone = 1.0 + s * 1.6 * (patches - 0.5);
  float fade = detail_fade(xy, u_asphalt.y);
  float stones = smoothstep(0.55, 0.75, vnoise(xy * u_asphalt.y, 3u)) - 0.25;
  float grit = vnoise(xy * (3.1 * u_asphalt.y), 4u) - 0.5;
  return max(tone * (1.0 + s * fade * (1.2 * stones + 0.6 * grit)), 0.0);
#else
  return 1.0;
#endif
}
// the fraction of a marking's paint left: faded patches and chips (their mean far away)
float paint_left(vec2 xy) {
#ifdef WEAR
  float w = u_wear.x;
  float faded = 0.85 * w * smoothstep(0.35, 0.75, vnoise(xy * u_wear.y, 5u));
  float t = 0.4 * w;  // chipped where the chip noise is below t
  float chipped = 1.0 - smoothstep(t - 0.03, t + 0.03, vnoise(xy * u_wear.z, 6u));
  chipped = mix(0.6 * t, chipped, detail_fade(xy, u_wear.z));
  return (1.0 - faded) * (1.0 - chipped);
#else
  return 1.0;
#endif
}
// the sun's share reaching a point of the ground (1: no shadow); 1 off the ground
float sun_visible(vec3 p, vec3 n) {
#ifdef SHADOWS
  if (p.z > 0.005 || abs(n.z) < 0.99) return 1.0;
  return 1.0 - u_shadow_strength * texture(u_shadow, (p.xy - u_shadow_origin) * u_shadow_scale).r;
#else
  return 1.0;
#endif
}
#endif
void main() {
#if MODE == 6
  // the mat without multisampling: a mark (alpha 0) the CPU fills from the same grid after
  // the read-back (fill_mat_pixels), cheaper than a filtered fetch per fragment in llvmpipe
  o_color = vec4(0.0);
  return;
#endif
#if MODE == 10
  // the real mat without multisampling (SceneConfig::asphalt, shadows): a mark (alpha 0) with
  // its albedo factor / 4 and the sun's share; the CPU lights and tones it (fill_real_pixels)
  o_color = vec4(0.25 * asphalt(v_pos.xy), sun_visible(v_pos, v_nrm), 0.0, 0.0);
  return;
#endif
#if MODE == 11
  // the floor under the shadow map without multisampling: a mark with the sun's share (blue 1:
  // the floor's colour, not the mat's)
#ifdef SHADOWS
  o_color = vec4(0.0, 1.0 - u_shadow_strength * texture(u_shadow, (v_pos.xy - u_shadow_origin) * u_shadow_scale).r,
                 1.0, 0.0);
#else
  o_color = vec4(0.0);
#endif
  return;
#endif
#if MODE == 9
  // the floor under the shadow map: flat and matt, so lit and shadowed are two colours, mixed
  // by the map (no lighting per fragment)
#ifdef SHADOWS
  float shade = u_shadow_strength * texture(u_shadow, (v_pos.xy - u_shadow_origin) * u_shadow_scale).r;
  vec3 floor_c = v_col * (u_ambient + u_light * max(u_light_dir.z, 0.0) * (1.0 - shade));
  o_color = vec4(pow(clamp(floor_c * u_exposure, 0.0, 1.0), vec3(u_inv_gamma)), 1.0);
#else
  o_color = vec4(0.0);
#endif
  return;
#endif
#if MODE == 4
  // the mat: one albedo on one plane under a directional light, so its toned colour depends on
  // the pixel's ray alone; the CPU evaluates it on a coarse screen grid each frame (mat_grid)
  o_color = vec4(texture(u_mat_grid, gl_FragCoord.xy * u_grid_scale + u_grid_offset).rgb, 1.0);
  return;
#endif
  vec3 albedo = v_col;
  vec3 light = u_light;
#ifdef REAL
  light *= sun_visible(v_pos, v_nrm);
#if MODE == 8
  albedo *= asphalt(v_pos.xy);
#endif
#endif
#if MODE == 2 || MODE == 3
  vec4 t = texture(u_tex, v_uv);
  if (t.a < 0.5) discard;
#if MODE == 2
  albedo = t.rgb;
#endif
#endif
#if MODE == 1
  // unlit: the vertex colour is already exposed and gamma-encoded (upload_scene)
  vec3 c = albedo;
#else
#if MODE == 5 || MODE == 8
  vec3 v = normalize(u_eye - v_pos);
  vec3 n = vec3(0.0, 0.0, v.z < 0.0 ? -1.0 : 1.0);
#else
  vec3 n = normalize(v_nrm);
  vec3 v = normalize(u_eye - v_pos);
#endif
  if (dot(n, v) < 0.0) n = -n;
  float ndl = max(dot(n, u_light_dir), 0.0);
  vec3 h = normalize(u_light_dir + v);
  float m = 1.0 - max(dot(n, v), 0.0);
  float m2 = m * m;
  float fresnel = 0.04 + 0.96 * m2 * m2 * m;
  float ndh = max(dot(n, h), 0.0);
#if MODE == 5
  // the paint's exponent is 12: by multiplication
  float p2 = ndh * ndh, p4 = p2 * p2;
  float blinn = (20.0 / 25.1327) * p4 * p4 * p4;
#else
  float blinn = (u_shin + 8.0) / 25.1327 * pow(ndh, u_shin);
#endif
  vec3 c = albedo * (u_ambient + light * ndl)
    + u_spec * light * blinn * ndl * (0.3 + fresnel)
    + u_spec * fresnel * u_sky * 0.2;
#if MODE == 5
#ifdef REAL
  // the mat under the paint, shaded here as the mat's own fragments are (MODE 8)
  float mat_blinn = (u_mat_shin + 8.0) / 25.1327 * pow(ndh, u_mat_shin);
  vec3 mat = u_mat_rgb * asphalt(v_pos.xy) * (u_ambient + light * ndl)
    + u_mat_spec * light * mat_blinn * ndl * (0.3 + fresnel) + u_mat_spec * fresnel * u_sky * 0.2;
  mat = clamp(mat * u_exposure, 0.0, 1.0);
  float coverage = paint_coverage(v_uv) * paint_left(v_pos.xy);
#else
  // the mat under the paint: the same grid as the mat's own pixels (no seam at the strip's
  // margin), back in exposed linear light for the mix
  vec3 mat = pow(texture(u_mat_grid, gl_FragCoord.xy * u_grid_scale + u_grid_offset).rgb, vec3(u_gamma));
  float coverage = paint_coverage(v_uv);
#endif
#ifdef OVERLAY
  // a road feature's paint over the lane markings: nothing of it where it has no paint
  if (coverage <= 0.0) discard;
#endif
  c = mix(mat, clamp(c * u_exposure, 0.0, 1.0), coverage);
  c = pow(c, vec3(u_inv_gamma));
#endif
#endif
#if MODE != 1 && MODE != 5
  c = pow(clamp(c * u_exposure, 0.0, 1.0), vec3(u_inv_gamma));
#endif
  o_color = vec4(c, 1.0);
}
)";

// ids: a marking's strip gives its id where the pixel centre is paint and the mat's (0)
// elsewhere
const char* kIdFs = R"(
in vec2 v_uv;
flat in uint v_id;
uniform sampler2D u_tex;
uniform uint u_flag;
out uint o_id;
void main() {
#if MODE == 2 || MODE == 3
  if (texture(u_tex, v_uv).a < 0.5) discard;
#endif
#if MODE == 5
#ifdef OVERLAY
  if (!paint_at_centre(v_uv)) discard;
#endif
  o_id = paint_at_centre(v_uv) ? v_id : 0u;
#else
  o_id = v_id | u_flag;
#endif
}
)";

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

GLuint compile(const detail::GlApi& gl, GLenum type, const char* src, int mode, const std::string& defines = "") {
  GLuint s = gl.CreateShader(type);
  // mode 7 is mode 5 for a feature's paint drawn over the lane markings (OVERLAY)
  const std::string head = mode < 0 ? ""
                           : (mode == 7 ? "#version 330 core\n#define MODE 5\n#define OVERLAY 1\n"
                                        : "#version 330 core\n#define MODE " + std::to_string(mode) + "\n") +
                                 defines;
  const bool paint = mode == 5 || mode == 7;
  const char* parts[3] = {head.c_str(), paint && type == GL_FRAGMENT_SHADER ? kPaintGlsl : "", src};
  gl.ShaderSource(s, 3, parts, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("render: shader compile failed: ") + log);
  }
  return s;
}

GLuint link(const detail::GlApi& gl, const char* vs, const char* fs, int mode = -1, const std::string& defines = "") {
  GLuint v = compile(gl, GL_VERTEX_SHADER, vs, vs == kPaintVs ? mode : -1),
         f = compile(gl, GL_FRAGMENT_SHADER, fs, mode, defines);
  GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("render: program link failed: ") + log);
  }
  return p;
}

void check_fbo(const detail::GlApi& gl, const char* what) {
  const GLenum s = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (s != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(std::string("render: incomplete framebuffer (") + what + "): " + std::to_string(s));
}

int batch_mode(const Batch& b) {
  switch (b.kind) {
    case BatchKind::Emissive:
    case BatchKind::Background: return 1;
    case BatchKind::SignFace: return b.texture_color ? 2 : 3;
    case BatchKind::Road: return 4;     // flat, facing up (scene_road.cpp)
    case BatchKind::Marking: return 5;  // flat, facing up, painted by coverage
    default: return 0;
  }
}

// shader variants (MODE above; 6: the mat marked for the CPU; 7: overlay paint; 8: the mat
// shaded per fragment, with the asphalt texture and shadows; 9: the floor under the shadow map;
// without multisampling 10 and 11 are 8 and 9 as marks the CPU lights: fill_real_pixels)
constexpr int kModes = 12;

struct DrawRange {
  GLint first = 0;
  GLsizei count = 0;
  int mode = 0;
  bool marking = false;
  int paint = -1;  // index into Scene::paint
  bool sign_front = false;
  GLuint texture = 0;
  float specular = 0, shininess = 1;
  int order = 0;
  int batch = 0;  // index into Scene::batches (its chunks, if any)
  int light = -1;  // a traffic light's lamp: drawn when (state of light == lamp) == lamp_lit
  tracks::LightState lamp = tracks::LightState::Red;
  bool lamp_lit = false;
  int dynamic = -1;  // a movable part: its vertices (and lo, hi) are in the part's frame
  std::array<float, 3> lo{}, hi{};  // world bounding box of the batch's vertices
};

// True when the box lies wholly outside one plane of the view frustum of `clip`.
bool box_outside(const Eigen::Matrix4d& clip, const std::array<float, 3>& lo, const std::array<float, 3>& hi,
                 Eigen::Vector4d (&q)[8]) {
  for (int i = 0; i < 8; ++i)
    q[i] = clip * Eigen::Vector4d((i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2], 1.0);
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {-1.0, 1.0}) {
      bool all = true;
      for (const auto& v : q) all = all && side * v[axis] > v[3];
      if (all) return true;
    }
  return false;
}

int draw_order(BatchKind k) {
  switch (k) {
    case BatchKind::Marking: return 0;
    case BatchKind::Road: return 1;
    case BatchKind::Solid: return 2;
    case BatchKind::Emissive: return 3;
    case BatchKind::SignFace: return 4;
    case BatchKind::Background: return 5;
  }
  return 6;
}

}  // namespace

struct Renderer::Impl {
  RendererConfig config;
  CameraModel camera;
  Distorter distorter;
  Scene scene;
  std::unique_ptr<Context> context;
  detail::GlApi gl;  // entry points of this context's backend
  cv::Size size;  // ideal render size
  int samples = 0;

  GLuint scene_prog[kModes] = {}, id_prog[kModes] = {};
  GLuint vao = 0, vbo = 0, id_vbo = 0;
  std::vector<GLuint> textures;
  std::vector<DrawRange> ranges;
  GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;  // only with multisampling
  // sensor post-processing on the CPU (see apply_sensor): a seeded table of noise values,
  // read per image row from an offset hashed from (noise_seed, frame_index, row)
  std::vector<std::int16_t> noise_table;
  std::vector<std::uint16_t> vignette_gain;  // per pixel, 1/65536 units (empty: no vignetting)
  GLuint id_fbo = 0, id_color = 0, id_depth = 0;

  Impl(const RendererConfig& c, Scene s)
      : config(c), camera((validate(c), c.camera)), distorter(camera), scene(std::move(s)) {
    context = Context::create(c.gl);
    gl.load([this](const char* name) { return context->proc_address(name); });
    size = distorter.ideal_size();
    GLint max_samples = 0;
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    samples = config.msaa_samples > 1 ? std::min(config.msaa_samples, static_cast<int>(max_samples)) : 0;
    add_walls();
    add_bonnet();
    build_shadow_map();
    build_programs();
    upload_scene();
    build_framebuffers();
    build_sensor_tables();
    build_mat_grid();
  }

  ~Impl() {
    context->make_current();
    for (int m = 0; m < kModes; ++m) {
      gl.DeleteProgram(scene_prog[m]);
      gl.DeleteProgram(id_prog[m]);
    }
    gl.DeleteTextures(1, &mat_grid_tex);
    if (shadow_tex != 0) gl.DeleteTextures(1, &shadow_tex);
    gl.DeleteVertexArrays(1, &vao);
    gl.DeleteBuffers(1, &vbo);
    gl.DeleteBuffers(1, &id_vbo);
    if (!textures.empty()) gl.DeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
    GLuint fbos[] = {ms_fbo, resolve_fbo, id_fbo};
    gl.DeleteFramebuffers(3, fbos);
    GLuint rbs[] = {ms_color, ms_depth, resolve_color, id_color, id_depth};
    gl.DeleteRenderbuffers(5, rbs);
  }

  // the room: four walls at the floor's edges in the background colour
  void add_walls() {
    if (!scene.has_floor) return;
    Batch b;
    b.kind = BatchKind::Background;
    const double h = 0.5 * scene.floor_size_m, top = 2.0 * scene.floor_size_m;
    const double x0 = scene.floor_center[0] - h, x1 = scene.floor_center[0] + h;
    const double y0 = scene.floor_center[1] - h, y1 = scene.floor_center[1] + h;
    const auto& c = config.lighting.sky_rgb;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d corners[4] = {{x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d a = corners[i], d = corners[(i + 1) % 4];
      const Eigen::Vector3d n = up.cross(d - a).normalized();
      detail_add_quad(b, a, d, d + top * up, a + top * up, n, c);
    }
    scene.batches.push_back(std::move(b));
  }

  // what real roads show (SceneConfig::asphalt, shadows): with any of it on, the mat and the
  // paint's mat are shaded per fragment (MODE 8, REAL) rather than from the CPU's grid
  bool real() const {
    const SceneConfig& c = config.scene;
    return c.asphalt.strength > 0 || c.asphalt.wear > 0 || c.shadows.enabled;
  }
  std::string real_defines() const {
    if (!real()) return "";
    const SceneConfig& c = config.scene;
    std::string d = "#define REAL 1\n";
    if (c.asphalt.strength > 0) d += "#define ASPHALT 1\n";
    if (c.asphalt.wear > 0) d += "#define WEAR 1\n";
    if (shadow_tex != 0) d += "#define SHADOWS 1\n";
    return d;
  }

  // The bonnet (SceneConfig::bonnet): a crowned surface in the vehicle frame, from its front
  // edge `length_m` ahead of the camera back to under the camera, rising 2 cm toward the
  // windscreen, its front edge bent down over 1.2 cm (the highlight line of a real hood).
  // A dynamic part, placed at the vehicle's pose each frame, drawn first (it hides the road).
  int bonnet_part = -1;
  int bonnet_batch = -1;
  void add_bonnet() {
    const BonnetConfig& bc = config.scene.bonnet;
    if (!bc.enabled) return;
    const CameraConfig& cc = camera.config();
    Batch b;
    b.kind = BatchKind::Solid;
    b.specular = bc.specular;
    b.shininess = bc.shininess;
    b.dynamic = bonnet_part = scene.dynamic_parts++;
    const double x_front = cc.mount_x_m + bc.length_m, x_back = cc.mount_x_m - 0.05, rise = 0.02, lip = 0.012;
    const double half = 0.5 * bc.width_m;
    // surface: t in [0, 1] from the back to the front edge, then the lip t in (1, 1.5]
    auto point = [&](double t, double y) {
      const double crown = bc.crown_m * (y / half) * (y / half);
      if (t <= 1.0) return Eigen::Vector3d(x_back + t * (x_front - x_back), cc.mount_y_m + y,
                                           bc.height_m + rise * (1.0 - t) - crown);
      // the lip: a quadratic Bezier leaving the edge 60 deg down (steeper than any ray from the
      // camera to it, so the edge stays the bonnet's outline) and ending nearly vertical
      const double a = (t - 1.0) / 0.5;
      const Eigen::Vector2d p0(x_front, bc.height_m - crown), p1 = p0 + 0.6 * lip * Eigen::Vector2d(0.5, -0.866),
                            p2 = p0 + lip * Eigen::Vector2d(0.35, -1.0);
      const Eigen::Vector2d q = (1 - a) * (1 - a) * p0 + 2 * a * (1 - a) * p1 + a * a * p2;
      return Eigen::Vector3d(q.x(), cc.mount_y_m + y, q.y());
    };
    const int nt = 16, ny = 24;
    auto t_of = [&](int i) { return i <= 12 ? i / 12.0 : 1.0 + (i - 12) / 8.0; };
    for (int i = 0; i < nt; ++i)
      for (int j = 0; j < ny; ++j) {
        const double t0 = t_of(i), t1 = t_of(i + 1);
        const double y0 = -half + bc.width_m * j / ny, y1 = -half + bc.width_m * (j + 1) / ny;
        const Eigen::Vector3d p00 = point(t0, y0), p10 = point(t1, y0), p11 = point(t1, y1), p01 = point(t0, y1);
        auto normal = [&](double t, double y) {
          const double e = 1e-4;
          const Eigen::Vector3d dt = point(t + e, y) - point(t - e, y), dy = point(t, y + e) - point(t, y - e);
          Eigen::Vector3d n = dy.cross(dt).normalized();
          return n.z() < 0 ? Eigen::Vector3d(-n) : n;
        };
        auto v = [&](const Eigen::Vector3d& p, double t, double y) {
          const Eigen::Vector3d n = normal(std::min(t, 1.5 - 1e-4), y);
          return Vertex{{float(p.x()), float(p.y()), float(p.z())}, {float(n.x()), float(n.y()), float(n.z())},
                        {0, 0}, {float(bc.rgb[0]), float(bc.rgb[1]), float(bc.rgb[2])}};
        };
        for (const auto& [p, t, y] : {std::tuple{p00, t0, y0}, {p10, t1, y0}, {p11, t1, y1},
                                      {p00, t0, y0}, {p11, t1, y1}, {p01, t0, y1}})
          b.vertices.push_back(v(p, t, y));
        b.triangle_ids.insert(b.triangle_ids.end(), 2, 0u);
      }
    bonnet_batch = static_cast<int>(scene.batches.size());
    scene.batches.push_back(std::move(b));
    dynamic_pose.resize(static_cast<std::size_t>(scene.dynamic_parts), Eigen::Isometry3d::Identity());
    dynamic_model.resize(static_cast<std::size_t>(scene.dynamic_parts), kIdentity);
  }
  void place_bonnet(const VehiclePose& pose) {
    if (bonnet_part >= 0) set_dynamic_pose(bonnet_part, world_from_vehicle(pose));
  }

  // The shadow map (SceneConfig::shadows): every triangle of the batches that cast shadows,
  // projected along the sun's direction onto the ground plane, filled into a top-down mask over
  // the road's bounding box (plus the casters' reach), a texel's value the shadowed fraction.
  // With it a floor quad over the same box shows the shadows beyond the mat (the floor is
  // otherwise the clear colour).
  GLuint shadow_tex = 0;
  int floor_batch = -1;  // the floor quad under the shadow map (MODE 9)
  Eigen::Vector2d shadow_origin = Eigen::Vector2d::Zero();
  double shadow_px_m = 0.0;
  cv::Size shadow_size;
  void build_shadow_map() {
    const ShadowConfig& sc = config.scene.shadows;
    if (!sc.enabled) return;
    const LightingConfig& l = config.lighting;
    const double az = l.light_azimuth_deg * kDeg, el = std::max(l.light_elevation_deg, 3.0) * kDeg;
    const Eigen::Vector3d to_sun(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
    for (const Batch& b : scene.batches)
      if (b.kind == BatchKind::Road)
        for (const Vertex& v : b.vertices) {
          lo = lo.cwiseMin(Eigen::Vector2d(v.position[0], v.position[1]));
          hi = hi.cwiseMax(Eigen::Vector2d(v.position[0], v.position[1]));
        }
    if (lo.x() > hi.x()) return;  // no road: nothing to shade
    lo -= Eigen::Vector2d(1.0, 1.0);
    hi += Eigen::Vector2d(1.0, 1.0);
    shadow_px_m = std::max(sc.map_px_m, std::max(hi.x() - lo.x(), hi.y() - lo.y()) / 4094.0);
    shadow_origin = lo;
    shadow_size = cv::Size(static_cast<int>(std::ceil((hi.x() - lo.x()) / shadow_px_m)) + 2,
                           static_cast<int>(std::ceil((hi.y() - lo.y()) / shadow_px_m)) + 2);
    // 2x2 sub-texels per texel, then box-filtered down: soft edges (the fine mask of a 4096
    // texel map is 64 MB at most, once)
    constexpr int kShift = 1;
    cv::Mat mask = cv::Mat::zeros(shadow_size, CV_8U);
    auto to_map = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d g = p - (p.z() / to_sun.z()) * to_sun;  // along the sun's rays to z = 0
      return cv::Point(static_cast<int>(std::lround((g.x() - lo.x()) / shadow_px_m * (1 << kShift))),
                       static_cast<int>(std::lround((g.y() - lo.y()) / shadow_px_m * (1 << kShift))));
    };
    cv::Mat fine = cv::Mat::zeros(shadow_size.height << kShift, shadow_size.width << kShift, CV_8U);
    for (const Batch& b : scene.batches) {
      if (!b.casts_shadow || b.dynamic >= 0) continue;
      for (std::size_t t = 0; t + 2 < b.vertices.size(); t += 3) {
        cv::Point tri[3];
        for (int k = 0; k < 3; ++k) {
          const float* q = b.vertices[t + k].position;
          tri[k] = to_map(Eigen::Vector3d(q[0], q[1], std::max(0.0f, q[2])));
        }
        cv::fillConvexPoly(fine, tri, 3, cv::Scalar(255), cv::LINE_8);
      }
    }
    cv::resize(fine, mask, shadow_size, 0, 0, cv::INTER_AREA);
    cv::rectangle(mask, cv::Rect(0, 0, mask.cols, mask.rows), cv::Scalar(0), 1);  // clamped edge: no shadow
    gl.GenTextures(1, &shadow_tex);
    gl.ActiveTexture(GL_TEXTURE2);
    gl.BindTexture(GL_TEXTURE_2D, shadow_tex);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, mask.cols, mask.rows, 0, GL_RED, GL_UNSIGNED_BYTE, mask.data);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.ActiveTexture(GL_TEXTURE0);
    // the floor under the map's box, lit per fragment with the same colour as the clear (no
    // gloss), 3 mm below the mat
    if (scene.has_floor) {
      Batch f;
      f.kind = BatchKind::Solid;
      f.specular = 0.0;
      const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
      const double z = -0.003;
      detail_add_quad(f, {lo.x(), lo.y(), z}, {hi.x(), lo.y(), z}, {hi.x(), hi.y(), z}, {lo.x(), hi.y(), z}, up,
                      scene.floor_rgb);
      floor_batch = static_cast<int>(scene.batches.size());
      scene.batches.push_back(std::move(f));
    }
  }

  static void detail_add_quad(Batch& b, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                              const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, const Eigen::Vector3d& n,
                              const std::array<double, 3>& rgb) {
    auto v = [&](const Eigen::Vector3d& p) {
      return Vertex{{float(p.x()), float(p.y()), float(p.z())}, {float(n.x()), float(n.y()), float(n.z())},
                    {0, 0}, {float(rgb[0]), float(rgb[1]), float(rgb[2])}};
    };
    for (const auto* p : {&p0, &p1, &p2, &p0, &p2, &p3}) b.vertices.push_back(v(*p));
    b.triangle_ids.insert(b.triangle_ids.end(), 2, 0u);
  }

  // the floor's colour: flat, so one value under a directional light (its faint gloss ignored)
  std::array<double, 3> background_linear() const {
    const LightingConfig& l = config.lighting;
    if (!scene.has_floor) return l.sky_rgb;
    const double ndl = std::max(0.0, std::sin(l.light_elevation_deg * kDeg));
    std::array<double, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = scene.floor_rgb[k] * (l.ambient_rgb[k] + l.light_rgb[k] * l.light_intensity * ndl);
    return c;
  }

  void build_programs() {
    for (int m = 0; m < kModes; ++m) {
      if (m >= 8 && !real()) continue;  // the real-road modes only when a feature is on
      const char* vs = m == 5 || m == 7 ? kPaintVs : kSceneVs;
      scene_prog[m] = link(gl, vs, kSceneFs, m, real_defines());
      id_prog[m] = link(gl, vs, kIdFs, m);
    }
  }

  // A marking strip's vertices come in pairs across it (the same station uv.x, lateral
  // offsets -w and +w); each vertex's normal becomes the unit vector from the pair's right
  // vertex to its left one (the paint's vertex shader moves outer vertices along it)
  static void set_lateral_directions(std::vector<Vertex>::iterator begin, std::vector<Vertex>::iterator end) {
    std::map<float, std::array<Eigen::Vector3f, 2>> across;
    for (auto it = begin; it != end; ++it)
      across[it->uv[0]][it->uv[1] > 0 ? 1 : 0] = Eigen::Vector3f(it->position[0], it->position[1], it->position[2]);
    for (auto it = begin; it != end; ++it) {
      const auto& pair = across[it->uv[0]];
      const Eigen::Vector3f d = (pair[1] - pair[0]).normalized();
      for (int k = 0; k < 3; ++k) it->normal[k] = d[k];
    }
  }

  void upload_scene() {
    for (const cv::Mat& t : scene.textures) {
      cv::Mat m = t.isContinuous() ? t : t.clone();
      GLuint tex = 0;
      gl.GenTextures(1, &tex);
      gl.BindTexture(GL_TEXTURE_2D, tex);
      gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
      gl.TexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, m.cols, m.rows, 0, GL_BGRA, GL_UNSIGNED_BYTE, m.data);
      gl.GenerateMipmap(GL_TEXTURE_2D);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      gl.TexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, 8.0f);
      while (gl.GetError() != GL_NO_ERROR) {
      }  // anisotropy is optional
      textures.push_back(tex);
    }
    std::vector<Vertex> verts;
    std::vector<std::uint32_t> ids;
    for (const Batch& b : scene.batches) {
      if (b.vertices.empty()) continue;
      DrawRange r;
      r.first = static_cast<GLint>(verts.size());
      r.count = static_cast<GLsizei>(b.vertices.size());
      r.mode = batch_mode(b);
      if (r.mode == 4 && real()) r.mode = 8;  // the mat shaded per fragment (asphalt, shadows)
      if (static_cast<int>(&b - scene.batches.data()) == floor_batch) r.mode = 9;
      if (r.mode == 4 && samples == 0) r.mode = 6;  // the mat's colour filled in on the CPU
      if (samples == 0 && (r.mode == 8 || r.mode == 9)) r.mode += 2;  // the real mat and floor: likewise
      // worn paint alone leaves the mat plain: its colour from the grid, as without any feature
      if (r.mode == 10 && !(config.scene.asphalt.strength > 0 || shadow_tex != 0)) r.mode = 6;
      r.marking = b.kind == BatchKind::Marking;
      r.paint = r.marking ? b.paint : -1;
      if (r.marking && (r.paint < 0 || r.paint >= static_cast<int>(scene.paint.size())))
        throw std::invalid_argument("render: a marking batch without its paint strip");
      if (r.marking && scene.paint[static_cast<std::size_t>(r.paint)].overlay) r.mode = 7;
      r.sign_front = (b.kind == BatchKind::SignFace && b.texture_color) || b.truth_face;
      r.light = b.light;
      r.dynamic = b.dynamic;
      if (r.dynamic >= scene.dynamic_parts)
        throw std::invalid_argument("render: a dynamic batch without its part (Scene::dynamic_parts)");
      r.lamp = b.lamp;
      r.lamp_lit = b.lamp_lit;
      if (r.light >= static_cast<int>(scene.light_faces.size()))
        throw std::invalid_argument("render: a lamp batch without its traffic light");
      r.texture = b.texture >= 0 ? textures.at(b.texture) : 0;
      r.specular = static_cast<float>(b.specular * config.lighting.specular_scale);
      r.shininess = static_cast<float>(b.shininess);
      r.lo = {INFINITY, INFINITY, INFINITY};
      r.hi = {-INFINITY, -INFINITY, -INFINITY};
      for (const Vertex& x : b.vertices)
        for (int k = 0; k < 3; ++k) {
          r.lo[k] = std::min(r.lo[k], x.position[k]);
          r.hi[k] = std::max(r.hi[k], x.position[k]);
        }
      const auto first = verts.size();
      verts.insert(verts.end(), b.vertices.begin(), b.vertices.end());
      if (r.marking) set_lateral_directions(verts.begin() + static_cast<std::ptrdiff_t>(first), verts.end());
      if (r.mode == 1) {
        // unlit colours toned once here rather than per fragment (a flat colour is the same
        // interpolated before or after the curve)
        const LightingConfig& l = config.lighting;
        for (auto it = verts.begin() + static_cast<std::ptrdiff_t>(first); it != verts.end(); ++it)
          for (float& ch : it->color)
            ch = static_cast<float>(std::pow(std::clamp(double(ch) * l.exposure, 0.0, 1.0), 1.0 / l.gamma));
      }
      for (std::size_t t = 0; t < b.vertices.size() / 3; ++t) {
        const std::uint32_t id = t < b.triangle_ids.size() ? b.triangle_ids[t] : 0u;
        ids.insert(ids.end(), 3, id);
      }
      if (r.mode == 6) mat_marked = true;
      if (r.mode == 10 || r.mode == 11) real_marked = true;
      r.order = static_cast<int>(&b - scene.batches.data()) == bonnet_batch ? -1 : draw_order(b.kind);
      r.batch = static_cast<int>(&b - scene.batches.data());
      ranges.push_back(r);
    }
    // front to back for early depth rejection: paint, then the mat under it, then the floor
    std::stable_sort(ranges.begin(), ranges.end(), [](const DrawRange& a, const DrawRange& b) { return a.order < b.order; });
    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vertex)), verts.data(), GL_STATIC_DRAW);
    const auto stride = static_cast<GLsizei>(sizeof(Vertex));
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, position)));
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, normal)));
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, uv)));
    gl.EnableVertexAttribArray(3);
    gl.VertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, color)));
    gl.GenBuffers(1, &id_vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, id_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(ids.size() * sizeof(std::uint32_t)), ids.data(), GL_STATIC_DRAW);
    gl.EnableVertexAttribArray(4);
    gl.VertexAttribIPointer(4, 1, GL_UNSIGNED_INT, 0, nullptr);
    gl.BindVertexArray(0);
  }

  void build_framebuffers() {
    const int w = size.width, h = size.height;
    gl.GenFramebuffers(1, &ms_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
    gl.GenRenderbuffers(1, &ms_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, ms_color);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_color);
    gl.GenRenderbuffers(1, &ms_depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, ms_depth);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ms_depth);
    check_fbo(gl, "scene");

    if (samples > 0) {
      gl.GenFramebuffers(1, &resolve_fbo);
      gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
      gl.GenRenderbuffers(1, &resolve_color);
      gl.BindRenderbuffer(GL_RENDERBUFFER, resolve_color);
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
      check_fbo(gl, "resolve");
    }

    gl.GenFramebuffers(1, &id_fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, id_fbo);
    gl.GenRenderbuffers(1, &id_color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, id_color);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, id_color);
    gl.GenRenderbuffers(1, &id_depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, id_depth);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, id_depth);
    check_fbo(gl, "ids");
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  // clip from world: OpenCV pixel convention (centres at integers, v down) mapped so that
  // framebuffer row 0 is image row 0, hence glReadPixels gives a top-left-origin image
  Eigen::Matrix4d clip_from_world(const VehiclePose& pose, Eigen::Vector3d* eye) const {
    const Eigen::Isometry3d cw = camera.camera_from_world(pose);
    *eye = cw.inverse().translation();
    const double w = size.width, h = size.height, n = camera.config().near_m, f = camera.config().far_m;
    const Eigen::Vector2d c = distorter.ideal_principal_point();
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = 2 * camera.fx() / w;
    p(0, 2) = 2 * (c.x() + 0.5) / w - 1;
    p(1, 1) = 2 * camera.fy() / h;
    p(1, 2) = 2 * (c.y() + 0.5) / h - 1;
    p(2, 2) = (f + n) / (f - n);
    p(2, 3) = -2 * f * n / (f - n);
    p(3, 2) = 1;
    return p * cw.matrix();
  }

  static std::array<float, 16> column_major(const Eigen::Matrix4d& m) {
    std::array<float, 16> out{};
    for (int col = 0; col < 4; ++col)
      for (int row = 0; row < 4; ++row) out[col * 4 + row] = static_cast<float>(m(row, col));
    return out;
  }

  // The vertex ranges of a chunked batch to draw this frame: chunks whose bounding box lies
  // outside one plane of the view frustum are skipped; the others are drawn at the coarsest
  // level whose chord error, at the box's smallest depth (clip w is the optical-frame depth),
  // projects to at most lod_error_px. A box reaching the camera plane gets the finest level.
  void select_chunks(const Batch& b, GLint base, const Eigen::Matrix4d& clip, std::vector<GLint>& first,
                     std::vector<GLsizei>& count) {
    first.clear();
    count.clear();
    const double focal = std::max(camera.fx(), camera.fy()), err = config.lod_error_px;
    const double near = camera.config().near_m;
    for (const BatchChunk& c : b.chunks) {
      Eigen::Vector4d q[8];
      if (box_outside(clip, c.lo, c.hi, q)) {
        ++stats.chunks_culled;
        continue;
      }
      double depth = q[0][3];
      for (const auto& v : q) depth = std::min(depth, v[3]);
      std::size_t level = 0;
      if (depth > near)
        for (std::size_t l = 1; l < c.first.size(); ++l)
          if (b.lod_chord_error_m[l] * focal <= err * depth) level = l;
      ++stats.chunks_drawn;
      if (level > 0) ++stats.chunks_coarse;
      if (c.count[level] == 0) continue;
      first.push_back(base + c.first[level]);
      count.push_back(c.count[level]);
      stats.triangles += c.count[level] / 3;
    }
  }

  // per-program uniforms that do not change within a pass
  void set_pass_uniforms(GLuint prog, const std::array<float, 16>& m, const Eigen::Vector3d& eye, bool ids) {
    gl.UseProgram(prog);
    gl.UniformMatrix4fv(gl.GetUniformLocation(prog, "u_mvp"), 1, GL_FALSE, m.data());
    gl.Uniform1i(gl.GetUniformLocation(prog, "u_tex"), 0);
    {
      // the paint's vertex shader: the optical frame (rows of camera_from_world) and focal lengths
      const Eigen::Matrix3d rot = camera.camera_from_world(last_pose).linear();
      gl.Uniform3f(gl.GetUniformLocation(prog, "u_eye"), float(eye.x()), float(eye.y()), float(eye.z()));
      gl.Uniform3f(gl.GetUniformLocation(prog, "u_cam_x"), float(rot(0, 0)), float(rot(0, 1)), float(rot(0, 2)));
      gl.Uniform3f(gl.GetUniformLocation(prog, "u_cam_y"), float(rot(1, 0)), float(rot(1, 1)), float(rot(1, 2)));
      gl.Uniform3f(gl.GetUniformLocation(prog, "u_cam_z"), float(rot(2, 0)), float(rot(2, 1)), float(rot(2, 2)));
      gl.Uniform2f(gl.GetUniformLocation(prog, "u_focal"), float(camera.fx()), float(camera.fy()));
    }
    gl.UniformMatrix4fv(gl.GetUniformLocation(prog, "u_model"), 1, GL_FALSE, kIdentity.data());
    if (ids) return;
    const LightingConfig& l = config.lighting;
    const double az = l.light_azimuth_deg * kDeg, el = l.light_elevation_deg * kDeg;
    gl.Uniform3f(gl.GetUniformLocation(prog, "u_eye"), float(eye.x()), float(eye.y()), float(eye.z()));
    gl.Uniform3f(gl.GetUniformLocation(prog, "u_light_dir"), float(std::cos(el) * std::cos(az)),
                float(std::cos(el) * std::sin(az)), float(std::sin(el)));
    gl.Uniform3f(gl.GetUniformLocation(prog, "u_light"), float(l.light_rgb[0] * l.light_intensity),
                float(l.light_rgb[1] * l.light_intensity), float(l.light_rgb[2] * l.light_intensity));
    gl.Uniform3f(gl.GetUniformLocation(prog, "u_ambient"), float(l.ambient_rgb[0]), float(l.ambient_rgb[1]),
                float(l.ambient_rgb[2]));
    gl.Uniform3f(gl.GetUniformLocation(prog, "u_sky"), float(l.sky_rgb[0]), float(l.sky_rgb[1]), float(l.sky_rgb[2]));
    gl.Uniform1f(gl.GetUniformLocation(prog, "u_exposure"), float(l.exposure));
    gl.Uniform1f(gl.GetUniformLocation(prog, "u_inv_gamma"), float(1.0 / l.gamma));
    gl.Uniform1i(gl.GetUniformLocation(prog, "u_mat_grid"), 1);
    gl.Uniform2f(gl.GetUniformLocation(prog, "u_grid_scale"), float(1.0 / (grid_step * grid_w)),
                float(1.0 / (grid_step * grid_h)));
    // gl_FragCoord = pixel centre + 0.5; node k sits on pixel k * step, texel centre (k + 0.5) / n
    const double step = grid_step;
    gl.Uniform2f(gl.GetUniformLocation(prog, "u_grid_offset"), float((0.5 - 0.5 / step) / grid_w),
                float((0.5 - 0.5 / step) / grid_h));
    gl.Uniform1f(gl.GetUniformLocation(prog, "u_gamma"), float(l.gamma));
    if (real()) {
      const SceneConfig& sc = config.scene;
      gl.Uniform1ui(gl.GetUniformLocation(prog, "u_seed"),
                    static_cast<GLuint>(splitmix64(sc.asphalt.seed) & 0xffffffffu));
      gl.Uniform3f(gl.GetUniformLocation(prog, "u_mat_rgb"), float(scene.mat_rgb[0]), float(scene.mat_rgb[1]),
                   float(scene.mat_rgb[2]));
      gl.Uniform1f(gl.GetUniformLocation(prog, "u_mat_spec"), float(scene.mat_specular * l.specular_scale));
      gl.Uniform1f(gl.GetUniformLocation(prog, "u_mat_shin"), float(scene.mat_shininess));
      gl.Uniform4f(gl.GetUniformLocation(prog, "u_asphalt"), float(sc.asphalt.strength), float(1.0 / sc.asphalt.grain_m),
                   float(1.0 / sc.asphalt.patch_m), 0.0f);
      gl.Uniform4f(gl.GetUniformLocation(prog, "u_wear"), float(sc.asphalt.wear), float(1.0 / sc.asphalt.wear_patch_m),
                   float(1.0 / sc.asphalt.chip_m), 0.0f);
      gl.Uniform1i(gl.GetUniformLocation(prog, "u_shadow"), 2);
      gl.Uniform2f(gl.GetUniformLocation(prog, "u_shadow_origin"), float(shadow_origin.x()), float(shadow_origin.y()));
      gl.Uniform2f(gl.GetUniformLocation(prog, "u_shadow_scale"),
                   shadow_px_m > 0 ? float(1.0 / (shadow_px_m * shadow_size.width)) : 0.0f,
                   shadow_px_m > 0 ? float(1.0 / (shadow_px_m * shadow_size.height)) : 0.0f);
      gl.Uniform1f(gl.GetUniformLocation(prog, "u_shadow_strength"), float(sc.shadows.strength));
    }
  }

  static constexpr std::array<float, 16> kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  // each dynamic part's frame to the world (Renderer::set_dynamic_pose), as the shader takes it
  std::vector<Eigen::Isometry3d> dynamic_pose = std::vector<Eigen::Isometry3d>(scene.dynamic_parts, Eigen::Isometry3d::Identity());
  std::vector<std::array<float, 16>> dynamic_model = std::vector<std::array<float, 16>>(scene.dynamic_parts, kIdentity);

  void set_dynamic_pose(int part, const Eigen::Isometry3d& pose) {
    if (part < 0 || part >= scene.dynamic_parts)
      throw std::invalid_argument("render: dynamic part " + std::to_string(part) + " of " +
                                  std::to_string(scene.dynamic_parts));
    dynamic_pose[static_cast<std::size_t>(part)] = pose;
    dynamic_model[static_cast<std::size_t>(part)] = column_major(pose.matrix());
  }

  // world bounding box of a dynamic part's local box
  void dynamic_box(const DrawRange& r, std::array<float, 3>& lo, std::array<float, 3>& hi) const {
    const Eigen::Isometry3d& t = dynamic_pose[static_cast<std::size_t>(r.dynamic)];
    lo = {INFINITY, INFINITY, INFINITY};
    hi = {-INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p = t * Eigen::Vector3d((i & 1) ? r.hi[0] : r.lo[0], (i & 2) ? r.hi[1] : r.lo[1],
                                                    (i & 4) ? r.hi[2] : r.lo[2]);
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], static_cast<float>(p[k]));
        hi[k] = std::max(hi[k], static_cast<float>(p[k]));
      }
    }
  }

  DrawStats stats;
  std::vector<GLint> chunk_first;
  std::vector<GLsizei> chunk_count;

  // the lit lamp of each traffic light at time_s
  std::vector<tracks::LightState> light_states;
  void set_time(double time_s) {
    light_states.resize(scene.light_faces.size());
    for (std::size_t i = 0; i < light_states.size(); ++i)
      light_states[i] = tracks::light_state_at(scene.light_faces[i].prop, time_s);
  }
  VehiclePose last_pose;  // the pose of the pass being drawn (set_pass_uniforms)

  void draw(const GLuint (&progs)[kModes], const VehiclePose& pose, bool ids, bool signs_only) {
    last_pose = pose;
    place_bonnet(pose);
    if (shadow_tex != 0) {
      gl.ActiveTexture(GL_TEXTURE2);
      gl.BindTexture(GL_TEXTURE_2D, shadow_tex);
      gl.ActiveTexture(GL_TEXTURE0);
    }
    Eigen::Vector3d eye;
    const Eigen::Matrix4d clip = clip_from_world(pose, &eye);
    const auto m = column_major(clip);
    bool used[kModes] = {};
    for (const DrawRange& r : ranges) used[r.mode] = true;
    for (int k = 0; k < kModes; ++k)
      if (used[k]) set_pass_uniforms(progs[k], m, eye, ids);
    gl.BindVertexArray(vao);
    gl.ActiveTexture(GL_TEXTURE0);
    GLuint current = 0;
    for (const DrawRange& r : ranges) {
      if (signs_only && !r.sign_front) continue;
      if (r.light >= 0 && (light_states[static_cast<std::size_t>(r.light)] == r.lamp) != r.lamp_lit) continue;
      const Batch& b = scene.batches[static_cast<std::size_t>(r.batch)];
      Eigen::Vector4d q[8];
      if (r.dynamic >= 0) {
        std::array<float, 3> lo, hi;
        dynamic_box(r, lo, hi);
        if (box_outside(clip, lo, hi, q)) continue;
      } else if (b.chunks.empty() && box_outside(clip, r.lo, r.hi, q)) {
        continue;  // nothing of it in view
      }
      const GLuint prog = progs[r.mode];
      if (prog != current) gl.UseProgram(current = prog);
      if (r.dynamic >= 0)
        gl.UniformMatrix4fv(gl.GetUniformLocation(prog, "u_model"), 1, GL_FALSE,
                            dynamic_model[static_cast<std::size_t>(r.dynamic)].data());
      if (!ids) {
        gl.Uniform1f(gl.GetUniformLocation(prog, "u_spec"), r.specular);
        gl.Uniform1f(gl.GetUniformLocation(prog, "u_shin"), r.shininess);
      } else {
        gl.Uniform1ui(gl.GetUniformLocation(prog, "u_flag"), r.sign_front ? kSignFaceFlag : 0u);
      }
      if (r.mode == 2 || r.mode == 3) gl.BindTexture(GL_TEXTURE_2D, r.texture);
      if (r.paint >= 0) {
        const PaintStrip& p = scene.paint[static_cast<std::size_t>(r.paint)];
        gl.Uniform4f(gl.GetUniformLocation(prog, "u_strip"), float(p.half_width_m), float(p.dash_on_m),
                    float(p.dash_period_m), float(p.end_m - p.begin_m));
        gl.Uniform1i(gl.GetUniformLocation(prog, "u_loop"), p.loop ? 1 : 0);
      }
      if (r.marking) {
        gl.Enable(GL_POLYGON_OFFSET_FILL);
        gl.PolygonOffset(-1.0f, -4.0f);
      }
      if (b.chunks.empty()) {
        gl.DrawArrays(GL_TRIANGLES, r.first, r.count);
        stats.triangles += r.count / 3;
      } else {
        select_chunks(b, r.first, clip, chunk_first, chunk_count);
        if (!chunk_first.empty())
          gl.MultiDrawArrays(GL_TRIANGLES, chunk_first.data(), chunk_count.data(),
                            static_cast<GLsizei>(chunk_first.size()));
      }
      if (r.marking) gl.Disable(GL_POLYGON_OFFSET_FILL);
      if (r.dynamic >= 0) gl.UniformMatrix4fv(gl.GetUniformLocation(prog, "u_model"), 1, GL_FALSE, kIdentity.data());
    }
    gl.BindVertexArray(0);
  }

  bool time_stages = false;
  FrameTimings timings;
  using Clock = std::chrono::steady_clock;
  // seconds since `t` (and t reset to now) when stage timing is on
  double lap(Clock::time_point& t) const {
    if (!time_stages) return 0.0;
    const auto now = Clock::now();
    const double s = std::chrono::duration<double>(now - t).count();
    t = now;
    return s;
  }

  cv::Mat render(const VehiclePose& pose, std::uint64_t frame_index, double time_s) {
    context->make_current();
    stats = {};
    set_time(time_s);
    timings = {};
    auto t = time_stages ? Clock::now() : Clock::time_point{};
    const int w = size.width, h = size.height;
    const LightingConfig& l = config.lighting;
    gl.BindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
    gl.Viewport(0, 0, w, h);
    gl.Enable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    if (samples > 0) gl.Enable(GL_MULTISAMPLE);
    auto tone = [&](double v) { return float(std::pow(std::clamp(v * l.exposure, 0.0, 1.0), 1.0 / l.gamma)); };
    const auto bg = background_linear();
    gl.ClearColor(tone(bg[0]), tone(bg[1]), tone(bg[2]), 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    timings.submit_s += lap(t);
    fill_mat_grid(pose);
    timings.grid_s = lap(t);
    draw(scene_prog, pose, false, false);
    timings.submit_s += lap(t);

    GLuint read_fbo = ms_fbo;
    if (samples > 0) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
      gl.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      read_fbo = resolve_fbo;
    }
    if (time_stages) {
      gl.Finish();
      timings.raster_s = lap(t);
    }
    // read back RGBA (llvmpipe's own layout: a copy, where BGR costs a per-pixel repack), then
    // one pass to the stack's BGR with the sensor noise added on the way
    quad.create(h, w, CV_8UC4);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, read_fbo);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, quad.data);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    timings.readback_s = lap(t);
    if (samples == 0 && mat_marked) {
      fill_mat_pixels(quad);
      timings.mat_fill_s = lap(t);
    }
    if (samples == 0 && real_marked) {
      fill_real_pixels(quad);
      timings.mat_fill_s = lap(t);
    }
    cv::Mat ideal(h, w, CV_8UC3);
    apply_sensor(quad, ideal, frame_index, t);
    cv::Mat out;
    distorter.apply(ideal, out, cv::INTER_LINEAR);
    timings.distort_s = lap(t);
    return out;
  }

  static constexpr int kNoiseTableSize = 1 << 16;  // table entries a row window starts in

  // The noise table: Irwin-Hall values (the sum of four uniform bytes of mt19937_64 draws,
  // standard deviation 147.80 before scaling: near Gaussian, bounded at 3.45 sigma) scaled
  // to noise_sigma and rounded to 8-bit levels; integer arithmetic and one IEEE multiply,
  // so the same on every platform. The vignetting gain per pixel from the image centre.
  void build_sensor_tables() {
    const LightingConfig& l = config.lighting;
    const int row_values = 3 * size.width;
    if (l.noise_sigma > 0) {
      std::mt19937_64 rng(splitmix64(config.noise_seed ^ 0x6e6f697365ull));
      noise_table.resize(kNoiseTableSize + row_values);
      const double scale = l.noise_sigma / 147.80;
      for (auto& v : noise_table) {
        const std::uint64_t r = rng();
        const int sum = int(r & 255u) + int((r >> 8) & 255u) + int((r >> 16) & 255u) + int((r >> 24) & 255u);
        v = static_cast<std::int16_t>(std::lround((sum - 510) * scale));
      }
    }
    if (l.vignetting > 0) {
      const Eigen::Vector2d c = distorter.ideal_principal_point();
      const double radius = 0.5 * std::hypot(camera.width(), camera.height());
      vignette_gain.resize(static_cast<std::size_t>(size.width) * size.height);
      for (int v = 0; v < size.height; ++v)
        for (int u = 0; u < size.width; ++u) {
          const double r = std::hypot(u - c.x(), v - c.y()) / radius;
          const double g = std::clamp(1.0 - l.vignetting * r * r * (0.6 + 0.4 * r * r), 0.0, 1.0);
          vignette_gain[static_cast<std::size_t>(v) * size.width + u] = static_cast<std::uint16_t>(std::lround(g * 65535.0));
        }
    }
  }

  cv::Mat quad;  // the read-back in four channels (apply_sensor)

  // The mat's toned colour on a screen grid (a node every mat_grid_px pixels, bilinear between):
  // flat, one albedo, a directional light, so each pixel's colour is a function of its ray,
  // smooth at this scale (the glare lobe of exponent 40 is ~9 deg wide, a 16 px cell 1.6 deg).
  // Evaluated per frame on the CPU with the shader's formula; the mat's fragments then cost one
  // texture fetch instead of the lighting and the gamma curve.
  int grid_step = 16;
  GLuint mat_grid_tex = 0;
  int grid_w = 0, grid_h = 0;
  std::vector<std::uint8_t> grid;  // RGBA8: llvmpipe filters 8-bit texels in its fast integer path
  std::array<double, 255> tone_step{};  // linear colour where the toned 8-bit code k becomes k + 1

  bool mat_marked = false;  // some batch draws the mat as a mark (MODE 6)
  std::vector<float> grid_row;  // the grid's nodes interpolated to one image row (fill_mat_pixels)

  // The mat's pixels (alpha 0 after the read-back) get the grid's colour, bilinear between the
  // nodes (node k on pixel k * step, as the shader's texture coordinates put it), rounded.
  void fill_mat_pixels(cv::Mat& rgba) {
    const int w = rgba.cols, step = grid_step;
    grid_row.resize(static_cast<std::size_t>(grid_w) * 3);
    const float inv = 1.0f / static_cast<float>(step);
    for (int v = 0; v < rgba.rows; ++v) {
      std::uint8_t* px = rgba.ptr<std::uint8_t>(v);
      int u = 0;
      while (u < w && px[4 * u + 3] != 0) ++u;
      if (u == w) continue;  // no mat in this row
      const int j = v / step;
      const float fy = static_cast<float>(v - j * step) * inv;
      const std::uint8_t* n0 = grid.data() + static_cast<std::size_t>(j) * grid_w * 4;
      const std::uint8_t* n1 = n0 + static_cast<std::size_t>(grid_w) * 4;
      for (int i = 0; i < grid_w; ++i)
        for (int k = 0; k < 3; ++k)
          grid_row[3 * i + k] = static_cast<float>(n0[4 * i + k]) + (static_cast<float>(n1[4 * i + k]) - n0[4 * i + k]) * fy;
      // the row's colours cell by cell (contiguous: vectorizes), then taken where alpha is 0
      row_rgba.resize(static_cast<std::size_t>(w));
      for (int i = 0; i * step < w; ++i) {
        const float* c = &grid_row[3 * i];
        const int t_end = std::min(step, w - i * step);
        std::uint32_t* out = row_rgba.data() + static_cast<std::size_t>(i) * step;
        for (int t = 0; t < t_end; ++t) {
          const float fx = static_cast<float>(t) * inv;
          const auto r = static_cast<std::int32_t>(c[0] + (c[3] - c[0]) * fx + 0.5f);  // >= 0: truncation rounds
          const auto g = static_cast<std::int32_t>(c[1] + (c[4] - c[1]) * fx + 0.5f);
          const auto bl = static_cast<std::int32_t>(c[2] + (c[5] - c[2]) * fx + 0.5f);
          out[t] = static_cast<std::uint32_t>(r | (g << 8) | (bl << 16)) | 0xff000000u;
        }
      }
      static_assert(std::endian::native == std::endian::little, "RGBA bytes read as little-endian words");
      auto* word = reinterpret_cast<std::uint32_t*>(px);
      for (; u < w; ++u) word[u] = (word[u] >> 24) == 0 ? row_rgba[static_cast<std::size_t>(u)] : word[u];
    }
  }
  std::vector<std::uint32_t> row_rgba;

  // The real mat and its floor (MODE 10, 11: marks carrying the mat's albedo factor f from the
  // shader's asphalt() and the sun's share s from the shadow map) lit and toned here, as the
  // plain mat's colour is from its ray: c = f (a + s d) + s g + h per channel, with a the
  // ambient and d the sun's diffuse light on the mat's albedo (the camera is above the ground
  // plane, so the normal faces the eye and both are constant), g the sun's highlight and h the
  // sky's reflection, bilinear between the grid's nodes (linear, exposed); the floor (flat,
  // matt) is a_floor + s d_floor. Toned by a table of the gamma curve over 65,536 steps of the
  // exposed linear colour. f is carried in 8 bits as f / 4 (steps of 1.6 % of the albedo).
  bool real_marked = false;
  std::vector<float> real_grid;  // per node: g (rgb), h (rgb), exposed linear
  std::vector<float> real_row;   // real_grid interpolated to one image row
  std::array<float, 3> real_a{}, real_d{}, floor_a{}, floor_d{};
  std::vector<std::uint8_t> tone_lut;
  std::array<std::array<std::uint8_t, 3>, 256> floor_code{};  // the floor's toned colour per sun-share byte
  void fill_real_grid(const Eigen::Matrix3d& r, const Eigen::Vector2d& c, const Eigen::Vector3d& light_dir) {
    const LightingConfig& l = config.lighting;
    if (tone_lut.empty()) {
      tone_lut.resize(65536);
      for (int i = 0; i < 65536; ++i)
        tone_lut[static_cast<std::size_t>(i)] =
            static_cast<std::uint8_t>(std::lround(255.0 * std::pow(i / 65535.0, 1.0 / l.gamma)));
    }
    const double spec = scene.mat_specular * l.specular_scale, shin = scene.mat_shininess;
    const double norm = (shin + 8.0) / 25.1327, e = l.exposure;
    const double ndl = std::max(light_dir.z(), 0.0);
    for (int k = 0; k < 3; ++k) {
      const double light = l.light_rgb[k] * l.light_intensity;
      real_a[k] = static_cast<float>(scene.mat_rgb[k] * l.ambient_rgb[k] * e);
      real_d[k] = static_cast<float>(scene.mat_rgb[k] * light * ndl * e);
      floor_a[k] = static_cast<float>(scene.floor_rgb[k] * l.ambient_rgb[k] * e);
      floor_d[k] = static_cast<float>(scene.floor_rgb[k] * light * ndl * e);
    }
    for (int b = 0; b < 256; ++b)
      for (int k = 0; k < 3; ++k) {
        const float x = std::clamp(floor_a[k] + static_cast<float>(b) * (1.0f / 255.0f) * floor_d[k], 0.0f, 1.0f);
        floor_code[static_cast<std::size_t>(b)][k] = tone_lut[static_cast<std::size_t>(x * 65535.0f + 0.5f)];
      }
    real_grid.resize(static_cast<std::size_t>(grid_w) * grid_h * 6);
    float* out = real_grid.data();
    const double fx = camera.fx(), fy = camera.fy();
    for (int j = 0; j < grid_h; ++j)
      for (int i = 0; i < grid_w; ++i) {
        const Eigen::Vector3d ray = r * Eigen::Vector3d((i * grid_step - c.x()) / fx, (j * grid_step - c.y()) / fy, 1.0);
        const Eigen::Vector3d v = -ray.normalized();
        const double nz = v.z() < 0 ? -1.0 : 1.0;
        const double ndl_v = std::max(nz * light_dir.z(), 0.0);
        const Eigen::Vector3d h = (light_dir + v).normalized();
        const double ndh = std::max(nz * h.z(), 0.0);
        const double m = 1.0 - std::abs(v.z()), m2 = m * m, fresnel = 0.04 + 0.96 * m2 * m2 * m;
        const double blinn = norm * std::pow(ndh, shin);
        for (int k = 0; k < 3; ++k) {
          const double light = l.light_rgb[k] * l.light_intensity;
          out[k] = static_cast<float>(spec * light * blinn * ndl_v * (0.3 + fresnel) * e);
          out[3 + k] = static_cast<float>(spec * fresnel * l.sky_rgb[k] * 0.2 * e);
        }
        out += 6;
      }
  }
  void fill_real_pixels(cv::Mat& rgba) {
    const int w = rgba.cols, step = grid_step;
    real_row.resize(static_cast<std::size_t>(grid_w) * 6);
    const float inv = 1.0f / static_cast<float>(step);
    const std::uint8_t* lut = tone_lut.data();
    auto code = [lut](float x) { return lut[static_cast<int>(std::clamp(x, 0.0f, 1.0f) * 65535.0f + 0.5f)]; };
    for (int v = 0; v < rgba.rows; ++v) {
      std::uint8_t* px = rgba.ptr<std::uint8_t>(v);
      int first = 0;
      while (first < w && px[4 * first + 3] != 0) ++first;
      if (first == w) continue;  // no mark in this row
      int last = w - 1;
      while (px[4 * last + 3] != 0) --last;
      const int j = v / step;
      const float fy = static_cast<float>(v - j * step) * inv;
      const float* n0 = real_grid.data() + static_cast<std::size_t>(j) * grid_w * 6;
      const float* n1 = n0 + static_cast<std::size_t>(grid_w) * 6;
      for (int i = 0; i < grid_w * 6; ++i) real_row[static_cast<std::size_t>(i)] = n0[i] + (n1[i] - n0[i]) * fy;
      // the linear colour of every pixel from first to last (branch-free: vectorizes), then
      // toned where there is a mark
      const int n = last - first + 1;
      real_lin.resize(static_cast<std::size_t>(3 * n));
      float* lin = real_lin.data();
      for (int i = first / step; i * step <= last; ++i) {
        const float* a = &real_row[static_cast<std::size_t>(i) * 6];
        const int u0 = std::max(i * step, first), u1 = std::min(i * step + step - 1, last);
        for (int u = u0; u <= u1; ++u) {
          const std::uint8_t* p = px + 4 * u;
          const float s = static_cast<float>(p[1]) * (1.0f / 255.0f);
          const float f = static_cast<float>(p[0]) * (4.0f / 255.0f);
          const float x = static_cast<float>(u - i * step) * inv;
          float* o = lin + 3 * (u - first);
          for (int k = 0; k < 3; ++k) {
            const float g = a[k] + (a[6 + k] - a[k]) * x, h = a[3 + k] + (a[9 + k] - a[3 + k]) * x;
            o[k] = f * (real_a[k] + s * real_d[k]) + s * g + h;
          }
        }
      }
      for (int u = first; u <= last; ++u) {
        std::uint8_t* p = px + 4 * u;
        if (p[3] != 0) continue;
        if (p[2] != 0) {  // the floor: its colour by the sun's share alone
          const auto& fc = floor_code[p[1]];
          p[0] = fc[0];
          p[1] = fc[1];
          p[2] = fc[2];
          p[3] = 255;
          continue;
        }
        const float* o = lin + 3 * (u - first);
        p[0] = code(o[0]);
        p[1] = code(o[1]);
        p[2] = code(o[2]);
        p[3] = 255;
      }
    }
  }
  std::vector<float> real_lin;  // one row's linear colours (fill_real_pixels)

  void build_mat_grid() {
    grid_step = config.mat_grid_px;
    grid_w = size.width / grid_step + 2;
    grid_h = size.height / grid_step + 2;
    grid.assign(static_cast<std::size_t>(grid_w) * grid_h * 4, 255);
    // code(c) = round(255 * clamp(c * exposure, 0, 1)^(1 / gamma)): the number of steps below c
    const LightingConfig& l = config.lighting;
    for (int k = 0; k < 255; ++k) tone_step[static_cast<std::size_t>(k)] = std::pow((k + 0.5) / 255.0, l.gamma) / l.exposure;
    gl.GenTextures(1, &mat_grid_tex);
    gl.BindTexture(GL_TEXTURE_2D, mat_grid_tex);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, grid_w, grid_h, 0, GL_RGBA, GL_UNSIGNED_BYTE, grid.data());
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // the shader's Blinn-Phong + Fresnel + sky term of an up-facing plane, toned, per grid node
  void fill_mat_grid(const VehiclePose& pose) {
    const LightingConfig& l = config.lighting;
    const Eigen::Isometry3d wc = camera.camera_from_world(pose).inverse();
    const Eigen::Matrix3d r = wc.linear();
    const Eigen::Vector2d c = distorter.ideal_principal_point();
    const double az = l.light_azimuth_deg * kDeg, el = l.light_elevation_deg * kDeg;
    const Eigen::Vector3d light_dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double spec = scene.mat_specular * l.specular_scale, shin = scene.mat_shininess;
    const double norm = (shin + 8.0) / 25.1327;
    const double ndl = std::max(light_dir.z(), 0.0);
    double diffuse[3], light[3];
    for (int k = 0; k < 3; ++k) {
      light[k] = l.light_rgb[k] * l.light_intensity;
      diffuse[k] = scene.mat_rgb[k] * (l.ambient_rgb[k] + light[k] * ndl);
    }
    const double fx = camera.fx(), fy = camera.fy();
    std::uint8_t* out = grid.data();
    for (int j = 0; j < grid_h; ++j)
      for (int i = 0; i < grid_w; ++i) {
        const Eigen::Vector3d ray = r * Eigen::Vector3d((i * grid_step - c.x()) / fx, (j * grid_step - c.y()) / fy, 1.0);
        const Eigen::Vector3d v = -ray.normalized();  // toward the eye
        const double nv = std::abs(v.z());             // n = +-z facing the eye
        const double nz = v.z() < 0 ? -1.0 : 1.0;
        const double ndl_v = std::max(nz * light_dir.z(), 0.0);
        const Eigen::Vector3d h = (light_dir + v).normalized();
        const double ndh = std::max(nz * h.z(), 0.0);
        const double m = 1.0 - nv, m2 = m * m, fresnel = 0.04 + 0.96 * m2 * m2 * m;
        const double blinn = norm * std::pow(ndh, shin);
        for (int k = 0; k < 3; ++k) {
          const double d = nz > 0 ? diffuse[k] : scene.mat_rgb[k] * (l.ambient_rgb[k] + light[k] * ndl_v);
          const double col = d + spec * light[k] * blinn * ndl_v * (0.3 + fresnel) + spec * fresnel * l.sky_rgb[k] * 0.2;
          *out++ = static_cast<std::uint8_t>(std::upper_bound(tone_step.begin(), tone_step.end(), col) - tone_step.begin());
        }
        ++out;  // alpha
      }
    if (real_marked) fill_real_grid(r, c, light_dir);
    gl.ActiveTexture(GL_TEXTURE1);
    gl.BindTexture(GL_TEXTURE_2D, mat_grid_tex);
    gl.TexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, grid_w, grid_h, GL_RGBA, GL_UNSIGNED_BYTE, grid.data());
    gl.ActiveTexture(GL_TEXTURE0);
  }

  // RGBA8 read-back in, BGR8 frame out: vignetting (in place on the read-back), then the
  // channel swap with the noise added, one pass. Row r of frame f takes the noise values from
  // table offset hash(noise_seed, f, r) on: the same inputs give the same bytes.
  void apply_sensor(cv::Mat& rgba, cv::Mat& bgr, std::uint64_t frame_index, Clock::time_point& t) {
    const int w = rgba.cols;
    if (!vignette_gain.empty()) {
      for (int v = 0; v < rgba.rows; ++v) {
        std::uint8_t* px = rgba.ptr<std::uint8_t>(v);
        const std::uint16_t* g = vignette_gain.data() + static_cast<std::size_t>(v) * w;
        for (int u = 0; u < w; ++u) {
          const std::uint32_t gu = g[u];
          for (int k = 0; k < 3; ++k)
            px[4 * u + k] = static_cast<std::uint8_t>((px[4 * u + k] * gu + 32767u) / 65535u);
        }
      }
      timings.vignette_s = lap(t);
    }
    if (noise_table.empty()) {
      cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
      timings.convert_s = lap(t);
      return;
    }
    const std::uint64_t seed = splitmix64(config.noise_seed ^ splitmix64(frame_index));
    for (int v = 0; v < rgba.rows; ++v) {
      const std::int16_t* tab = noise_table.data() + (splitmix64(seed + static_cast<std::uint64_t>(v)) % kNoiseTableSize);
      add_noise_row(rgba.ptr<std::uint8_t>(v), tab, bgr.ptr<std::uint8_t>(v), w);
    }
    timings.noise_s = lap(t);
  }

  // out[3u + k] = saturate(in[4u + 2 - k] + noise[3u + k]): RGBA to BGR with the noise, in
  // OpenCV's universal intrinsics (16 or 32 pixels per step), the same sums as the scalar tail
  static void add_noise_row(const std::uint8_t* in, const std::int16_t* noise, std::uint8_t* out, int w) {
    int u = 0;
#if CV_SIMD
    constexpr int kLanes = cv::v_uint8::nlanes, kHalf = kLanes / 2;
    for (; u + kLanes <= w; u += kLanes) {
      cv::v_uint8 r, g, b, a;
      cv::v_load_deinterleave(in + 4 * u, r, g, b, a);
      cv::v_int16 nb0, ng0, nr0, nb1, ng1, nr1;
      cv::v_load_deinterleave(noise + 3 * u, nb0, ng0, nr0);
      cv::v_load_deinterleave(noise + 3 * (u + kHalf), nb1, ng1, nr1);
      auto add = [](const cv::v_uint8& c, const cv::v_int16& n0, const cv::v_int16& n1) {
        cv::v_uint16 lo, hi;
        cv::v_expand(c, lo, hi);
        return cv::v_pack_u(cv::v_reinterpret_as_s16(lo) + n0, cv::v_reinterpret_as_s16(hi) + n1);
      };
      cv::v_store_interleave(out + 3 * u, add(b, nb0, nb1), add(g, ng0, ng1), add(r, nr0, nr1));
    }
#endif
    for (; u < w; ++u)
      for (int k = 0; k < 3; ++k)
        out[3 * u + k] = static_cast<std::uint8_t>(std::clamp(in[4 * u + 2 - k] + noise[3 * u + k], 0, 255));
  }

  cv::Mat id_pass(const VehiclePose& pose, bool signs_only) {
    const int w = size.width, h = size.height;
    gl.BindFramebuffer(GL_FRAMEBUFFER, id_fbo);
    gl.Viewport(0, 0, w, h);
    gl.Enable(GL_DEPTH_TEST);
    gl.Disable(GL_CULL_FACE);
    const GLuint zero[4] = {0, 0, 0, 0};
    gl.ClearBufferuiv(GL_COLOR, 0, zero);
    gl.Clear(GL_DEPTH_BUFFER_BIT);
    draw(id_prog, pose, true, signs_only);
    cv::Mat ideal(h, w, CV_32S);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    gl.ReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, ideal.data);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    cv::Mat out;
    distorter.apply(ideal, out, cv::INTER_NEAREST);
    return out;
  }

  FrameTruth truth(const VehiclePose& pose, double time_s) {
    context->make_current();
    stats = {};
    set_time(time_s);
    FrameTruth t;
    const cv::Mat ids = id_pass(pose, false);
    const cv::Mat alone = id_pass(pose, true);
    // faces: the signs', then the traffic lights' (index n_signs + light)
    const int n_signs = static_cast<int>(scene.sign_faces.size());
    const int n = n_signs + static_cast<int>(scene.light_faces.size());
    std::vector<int> x0(n, INT32_MAX), y0(n, INT32_MAX), x1(n, -1), y1(n, -1), vis(n, 0), proj(n, 0);
    std::vector<int> face_of_prop;
    for (int i = 0; i < n; ++i) {
      const int pi = i < n_signs ? scene.sign_faces[i].prop_index : scene.light_faces[i - n_signs].prop_index;
      if (pi >= static_cast<int>(face_of_prop.size())) face_of_prop.resize(pi + 1, -1);
      face_of_prop[pi] = i;
    }
    auto face_index = [&](std::uint32_t id) -> int {
      if (!(id & kSignFaceFlag)) return -1;
      const std::uint32_t pi = (id & ~kSignFaceFlag) - kPropIdBase;
      return pi < face_of_prop.size() ? face_of_prop[pi] : -1;
    };
    t.marking_labels = cv::Mat::zeros(ids.size(), CV_8U);
    t.object_ids = cv::Mat(ids.size(), CV_32S);
    for (int v = 0; v < ids.rows; ++v) {
      const auto* row = ids.ptr<std::uint32_t>(v);
      const auto* arow = alone.ptr<std::uint32_t>(v);
      auto* lab = t.marking_labels.ptr<std::uint8_t>(v);
      auto* obj = t.object_ids.ptr<std::int32_t>(v);
      for (int u = 0; u < ids.cols; ++u) {
        const std::uint32_t id = row[u];
        obj[u] = static_cast<std::int32_t>(id & ~kSignFaceFlag);
        if (id > 0 && id < kFeaturePaintIdBase) lab[u] = static_cast<std::uint8_t>(std::min<std::uint32_t>(id, 255));
        const int f = face_index(id);
        if (f >= 0) {
          ++vis[f];
          x0[f] = std::min(x0[f], u);
          x1[f] = std::max(x1[f], u);
          y0[f] = std::min(y0[f], v);
          y1[f] = std::max(y1[f], v);
        }
        const int fa = face_index(arow[u]);
        if (fa >= 0) ++proj[fa];
      }
    }
    const Eigen::Vector3d eye = camera.camera_from_world(pose).inverse().translation();
    for (int i = 0; i < n; ++i) {
      if (vis[i] == 0) continue;
      const bool light = i >= n_signs;
      const auto& corners = light ? scene.light_faces[i - n_signs].corners : scene.sign_faces[i].corners;
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const auto& c : corners) centre += Eigen::Vector3d(c[0], c[1], c[2]) / 4.0;
      SignBox b;
      if (light) {
        const LightFace& f = scene.light_faces[static_cast<std::size_t>(i - n_signs)];
        // the housing is visible from every side, its lamps only from the front: seen from
        // behind or nearly edge-on (over ~78 deg off its axis) it shows no state, so it is no
        // labelled light
        const Eigen::Vector3d to_eye = eye - centre;
        if (Eigen::Vector3d(f.normal[0], f.normal[1], f.normal[2]).dot(to_eye) <= 0.2 * to_eye.norm()) continue;
        b.prop_id = f.prop_id;
        b.kind = SignBox::Kind::Light;
        b.light = light_states[static_cast<std::size_t>(i - n_signs)];
      } else {
        b.prop_id = scene.sign_faces[i].prop_id;
        b.type = scene.sign_faces[i].type;
      }
      b.box = cv::Rect(cv::Point(x0[i], y0[i]), cv::Point(x1[i] + 1, y1[i] + 1));
      b.truncated = x0[i] == 0 || y0[i] == 0 || x1[i] == ids.cols - 1 || y1[i] == ids.rows - 1;
      b.visible_pixels = vis[i];
      b.projected_pixels = proj[i];
      b.distance_m = (centre - eye).norm();
      t.signs.push_back(b);
    }
    return t;
  }
};

Renderer::Renderer(const RendererConfig& config, Scene scene)
    : impl_(std::make_unique<Impl>(config, std::move(scene))) {}

Renderer::~Renderer() = default;

const RendererConfig& Renderer::config() const { return impl_->config; }
const CameraModel& Renderer::camera() const { return impl_->camera; }

cv::Mat Renderer::render(const VehiclePose& pose, std::uint64_t frame_index, double time_s) {
  return impl_->render(pose, frame_index, time_s);
}

FrameTruth Renderer::truth(const VehiclePose& pose, double time_s) { return impl_->truth(pose, time_s); }

const DrawStats& Renderer::last_draw_stats() const { return impl_->stats; }

void Renderer::set_dynamic_pose(int part, const Eigen::Isometry3d& world_from_part) {
  impl_->set_dynamic_pose(part, world_from_part);
}

void Renderer::pose_pedestrian(const PedestrianFigure& f, double x_m, double y_m, double yaw_rad, double walked_m) {
  const auto poses = f.part_poses(x_m, y_m, yaw_rad, walked_m);
  for (int k = 0; k < PedestrianFigure::kParts; ++k) impl_->set_dynamic_pose(f.first_part + k, poses[k]);
}

void Renderer::set_stage_timing(bool on) { impl_->time_stages = on; }

const FrameTimings& Renderer::last_frame_timings() const { return impl_->timings; }

}  // namespace auriga::render
