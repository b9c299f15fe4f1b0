// Road scenes: markings where tracks puts them, lines meeting at the vanishing point.
#include "auriga/render/renderer.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "auriga/tracks/generator.hpp"
#include "test_support.hpp"

namespace auriga::render {
namespace {

tracks::Road straight_road() {
  return tracks::Road(tracks::Centerline(tracks::Pose2{}, {tracks::Segment::line(40.0)}, false),
                      tracks::LaneLayout::bfmc(), "straight");
}

RendererConfig quiet() {
  RendererConfig c;
  c.lighting.noise_sigma = 0;
  return c;
}

// least-squares u = a v + b through the intensity-weighted centres of one marking's rows
cv::Vec2d fit_line(const cv::Mat& grey, const cv::Mat& labels, int label, int v_from) {
  cv::Mat mask = labels == label;
  cv::dilate(mask, mask, cv::Mat(), cv::Point(-1, -1), 2);
  double s_v = 0, s_u = 0, s_vv = 0, s_vu = 0;
  int n = 0;
  for (int v = v_from; v < grey.rows; ++v) {
    double w = 0, wu = 0;
    for (int u = 0; u < grey.cols; ++u) {
      if (!mask.at<std::uint8_t>(v, u)) continue;
      const double g = std::max(0.0, grey.at<std::uint8_t>(v, u) - 60.0);
      w += g;
      wu += g * u;
    }
    // skip rows where the line touches the image border
    if (w < 200 || mask.at<std::uint8_t>(v, 0) || mask.at<std::uint8_t>(v, grey.cols - 1)) continue;
    const double u = wu / w;
    s_v += v;
    s_u += u;
    s_vv += double(v) * v;
    s_vu += v * u;
    ++n;
  }
  EXPECT_GT(n, 50) << "marking " << label;
  const double a = (n * s_vu - s_v * s_u) / (n * s_vv - s_v * s_v);
  return {a, (s_u - a * s_v) / n};
}

// The straight road's edge lines must meet where the camera model puts the road
// direction's vanishing point: this ties the rendered perspective to the stack's geometry.
TEST(RoadScene, StraightRoadLinesMeetAtTheVanishingPoint) {
  const tracks::Road road = straight_road();
  for (double yaw : {0.0, 0.06, -0.04}) {
    Renderer r(quiet(), road, {});
    const VehiclePose pose{.x_m = 0.5, .y_m = road.layout().lane_center_offset_m(0) + 0.03, .yaw_rad = yaw};
    const cv::Mat frame = r.render(pose, 0);
    const FrameTruth t = r.truth(pose);
    cv::Mat grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    const Eigen::Vector3d d = r.camera().camera_from_world(pose).linear() * Eigen::Vector3d::UnitX();
    const Eigen::Vector2d vp = r.camera().project_ideal(d);
    const int v_from = static_cast<int>(vp.y()) + 40;
    const cv::Vec2d right = fit_line(grey, t.marking_labels, 1, v_from);
    const cv::Vec2d left = fit_line(grey, t.marking_labels, 3, v_from);
    const double v = (left[1] - right[1]) / (right[0] - left[0]);
    const double u = right[0] * v + right[1];
    EXPECT_NEAR(u, vp.x(), 1.0) << "yaw " << yaw;
    EXPECT_NEAR(v, vp.y(), 1.0) << "yaw " << yaw;
    if (yaw == 0.0) {
      EXPECT_LT((r.camera().forward_vanishing_point() - vp).norm(), 1e-9);
    }
  }
}

// Dashes are painted exactly at the stations tracks gives them; labels carry marking ids.
TEST(RoadScene, LabelsFollowTheMarkingPieces) {
  const tracks::Road road = straight_road();
  Renderer r(quiet(), road, {});
  const VehiclePose pose{.x_m = 0.2, .y_m = road.layout().lane_center_offset_m(0)};
  const FrameTruth t = r.truth(pose);
  ASSERT_EQ(t.marking_labels.type(), CV_8U);
  int dashes = 0, gaps = 0;
  for (const tracks::MarkingPiece& p : road.marking_pieces()) {
    if (p.marking != 1 || p.station_begin_m < 0.45 || p.station_end_m > 1.6) continue;
    const double off = road.layout().marking_offset_m(1);
    Eigen::Vector2d mid, gap;
    const Eigen::Vector2d m = road.point_at(0.5 * (p.station_begin_m + p.station_end_m), off);
    const Eigen::Vector2d g = road.point_at(p.station_end_m + 0.0225, off);
    ASSERT_TRUE(r.camera().project({m.x(), m.y(), 0.001}, pose, &mid));
    ASSERT_TRUE(r.camera().project({g.x(), g.y(), 0.0}, pose, &gap));
    EXPECT_EQ(t.marking_labels.at<std::uint8_t>(cv::Point(int(std::lround(mid.x())), int(std::lround(mid.y())))), 2);
    EXPECT_EQ(t.marking_labels.at<std::uint8_t>(cv::Point(int(std::lround(gap.x())), int(std::lround(gap.y())))), 0);
    ++dashes;
    ++gaps;
  }
  EXPECT_GE(dashes, 8);
  // both solid edges are labelled
  EXPECT_GT(cv::countNonZero(t.marking_labels == 1), 1000);
  EXPECT_GT(cv::countNonZero(t.marking_labels == 3), 300);
}

// Without multisampling the paint is anti-aliased by its own coverage: in linear light
// (gamma 1, ambient only, no gloss) a row's summed paint fraction across a solid line equals
// the line's projected width in pixels, near (14 px) and far (2 px) alike.
TEST(RoadScene, PaintCoverageEqualsTheProjectedLineWidthAtEveryDistance) {
  const tracks::Road road = straight_road();
  RendererConfig c = quiet();
  c.msaa_samples = 0;
  c.lighting.gamma = 1.0;
  c.lighting.ambient_rgb = {1, 1, 1};
  c.lighting.light_intensity = 0;
  c.lighting.specular_scale = 0;
  Renderer r(c, road, {});
  const VehiclePose pose{.x_m = 0.0, .y_m = road.layout().lane_center_offset_m(0)};
  const cv::Mat frame = r.render(pose, 0);
  const double mat = c.scene.road_rgb[1], paint = c.scene.marking_rgb[1];
  const double off = road.layout().marking_offset_m(0), hw = 0.5 * road.layout().resolved_markings()[0].width_m;
  const double z = c.scene.marking_lift_m;
  auto edges = [&](double x, Eigen::Vector2d* a, Eigen::Vector2d* b) {
    return r.camera().project({x, off - hw, z}, pose, a) && r.camera().project({x, off + hw, z}, pose, b);
  };
  int rows = 0;
  for (double x0 : {0.45, 0.6, 0.8, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0}) {
    Eigen::Vector2d a, b;
    ASSERT_TRUE(edges(x0, &a, &b));
    // the ground distance whose projection lies on the centre of the nearest row
    const int v = static_cast<int>(std::lround(a.y()));
    double lo = 0.2, hi = 20.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      edges(mid, &a, &b);
      (a.y() > v ? lo : hi) = mid;
    }
    edges(0.5 * (lo + hi), &a, &b);
    const double width = std::abs(b.x() - a.x()), centre = 0.5 * (a.x() + b.x());
    double sum = 0;
    for (int u = static_cast<int>(centre - width / 2 - 4); u <= static_cast<int>(centre + width / 2 + 4); ++u)
      sum += (frame.at<cv::Vec3b>(v, u)[1] / 255.0 - mat) / (paint - mat);
    EXPECT_NEAR(sum, width, 0.03 * width + 0.05) << "row " << v << " at " << x0 << " m";
    ++rows;
  }
  EXPECT_EQ(rows, 9);
}

// The official artwork (../shared/data/signs) loads with its alpha: transparent corners
// show what is behind them, and every preset builds with signs.
TEST(RoadScene, OfficialSignArtworkLoadsWithAlpha) {
  const auto dir = test::source_dir() / "render" / "assets" / "signs";
  for (const char* name : {"stop", "parking", "priority", "crosswalk", "highway_entrance", "highway_exit",
                           "roundabout", "one_way", "no_entry"}) {
    const cv::Mat m = load_sign_texture((dir / (std::string(name) + ".png")).string());
    ASSERT_EQ(m.type(), CV_8UC4) << name;
    EXPECT_EQ(m.at<cv::Vec4b>(0, 0)[3], 0) << name << ": corner should be transparent";
    EXPECT_EQ(m.at<cv::Vec4b>(m.rows / 2, m.cols / 2)[3], 255) << name;
  }
  for (const auto& preset : tracks::preset_names()) {
    const tracks::Road road = tracks::preset(preset);
    const auto signs = roadside_signs(road, 10, 1.0, 0.0, dir.string());
    const Scene s = build_scene(road, signs);
    EXPECT_EQ(s.sign_faces.size(), 10u);
    EXPECT_EQ(s.textures.size(), 9u);
    EXPECT_EQ(s.marking_count, 3);
  }
  // a priority sign (a diamond): its square's corners are not part of the face
  RendererConfig c = quiet();
  const tracks::Road road = straight_road();
  auto signs = roadside_signs(road, 3, 1.0, 0.3, dir.string());
  Renderer r(c, road, signs);
  const FrameTruth t = r.truth({.x_m = 0.0, .y_m = road.layout().lane_center_offset_m(0)});
  ASSERT_EQ(t.signs.size(), 3u);
  for (const SignBox& b : t.signs) {
    const double fill = double(b.visible_pixels) / b.box.area();
    if (b.type == tracks::SignType::Priority) {
      EXPECT_NEAR(fill, 0.5, 0.12);
    }
    if (b.type == tracks::SignType::Parking) {
      EXPECT_GT(fill, 0.85);
    }
  }
}

// The official artwork is compiled in: the default of a scene, identical to the project's
// copy of the files, and the built-in drawings stay one key away.
TEST(Scene, OfficialArtworkIsEmbeddedAndTheDefault) {
  const auto dir = test::source_dir() / "render" / "assets" / "signs";
  EXPECT_TRUE(std::filesystem::exists(dir / "LICENSE"));
  for (int i = 0; i < 9; ++i) {
    const auto type = static_cast<tracks::SignType>(i);
    const cv::Mat embedded = official_sign_texture(type);
    const cv::Mat file = load_sign_texture((dir / (std::string(tracks::sign_type_names()[i]) + ".png")).string());
    ASSERT_EQ(embedded.type(), CV_8UC4);
    ASSERT_EQ(embedded.size(), file.size());
    EXPECT_EQ(cv::norm(embedded, file, cv::NORM_INF), 0) << tracks::sign_type_names()[i];
    EXPECT_GT(cv::norm(embedded, builtin_sign_texture(type), cv::NORM_L1), 0) << tracks::sign_type_names()[i];
  }
  const tracks::Road road = straight_road();
  const auto signs = roadside_signs(road, 3, 1.0, 0.3);
  const Scene official = build_scene(road, signs);
  ASSERT_EQ(official.textures.size(), 3u);
  EXPECT_EQ(cv::norm(official.textures[0], official_sign_texture(signs[0].sign), cv::NORM_INF), 0);
  SceneConfig c;
  c.sign_artwork = SignArtwork::Builtin;
  const Scene builtin = build_scene(road, signs, c);
  EXPECT_EQ(cv::norm(builtin.textures[0], builtin_sign_texture(signs[0].sign), cv::NORM_INF), 0);
}

TEST(Scene, BuiltInArtworkForEverySign) {
  for (int i = 0; i < 9; ++i) {
    const cv::Mat m = builtin_sign_texture(static_cast<tracks::SignType>(i));
    ASSERT_EQ(m.type(), CV_8UC4);
    EXPECT_EQ(m.size(), cv::Size(256, 256));
    std::vector<cv::Mat> ch;
    cv::split(m, ch);
    const double opaque = cv::countNonZero(ch[3] > 128) / 65536.0;
    EXPECT_GT(opaque, 0.35) << i;
    EXPECT_LT(opaque, 1.0) << i;
  }
  // distinct artwork per type
  for (int i = 0; i < 9; ++i)
    for (int j = i + 1; j < 9; ++j)
      EXPECT_GT(cv::norm(builtin_sign_texture(static_cast<tracks::SignType>(i)),
                         builtin_sign_texture(static_cast<tracks::SignType>(j)), cv::NORM_L1), 1e5);
}

}  // namespace
}  // namespace auriga::render

namespace auriga::render {
namespace {

// The scene with only the finest level of every chunk, drawn whole (no chunks, no culling).
Scene finest_only(Scene s) {
  for (Batch& b : s.batches) {
    if (b.chunks.empty()) continue;
    Batch whole = b;
    whole.vertices.clear();
    whole.triangle_ids.clear();
    whole.chunks.clear();
    whole.lod_chord_error_m.clear();
    for (const BatchChunk& c : b.chunks) {
      whole.vertices.insert(whole.vertices.end(), b.vertices.begin() + c.first[0],
                            b.vertices.begin() + c.first[0] + c.count[0]);
      whole.triangle_ids.insert(whole.triangle_ids.end(), b.triangle_ids.begin() + c.first[0] / 3,
                                b.triangle_ids.begin() + (c.first[0] + c.count[0]) / 3);
    }
    b = std::move(whole);
  }
  return s;
}

std::vector<VehiclePose> poses_along(const tracks::Road& road, int n) {
  std::vector<VehiclePose> out;
  for (int i = 0; i < n; ++i) {
    const tracks::Pose2 p = road.lane_pose_at(road.length_m() * i / n);
    out.push_back({.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad});
  }
  return out;
}

// Every chunk's levels cover the chunk's stations: the same end vertices, and the finest level
// is what the scene had before levels of detail (chord error 0.25 mm).
TEST(RoadScene, ChunksHoldEveryLevelBetweenTheSameEnds) {
  const Scene s = build_scene(tracks::preset("oval"), {});
  int chunked = 0;
  for (const Batch& b : s.batches) {
    if (b.chunks.empty()) continue;
    ++chunked;
    ASSERT_EQ(b.lod_chord_error_m.size(), b.chunks.front().first.size());
    EXPECT_DOUBLE_EQ(b.lod_chord_error_m.front(), 0.00025);
    std::size_t total = 0;
    for (const BatchChunk& c : b.chunks) {
      for (std::size_t l = 0; l < c.first.size(); ++l) {
        total += static_cast<std::size_t>(c.count[l]);
        ASSERT_GT(c.count[l], 0);
        EXPECT_LE(c.count[l], c.count[0]) << "coarser levels have no more triangles";
        // first and last triangle start / end on the chunk's end stations at every level
        const Vertex& a0 = b.vertices[static_cast<std::size_t>(c.first[0])];
        const Vertex& al = b.vertices[static_cast<std::size_t>(c.first[l])];
        for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(al.position[k], a0.position[k]);
        for (int k = 0; k < 3; ++k) {
          EXPECT_GE(al.position[k], c.lo[k]);
          EXPECT_LE(al.position[k], c.hi[k]);
        }
      }
    }
    EXPECT_EQ(total, b.vertices.size()) << "the chunks' levels are all of the batch";
  }
  EXPECT_EQ(chunked, 1 + 3);  // the mat and the oval's three markings
}

// Culling only drops what is outside the view: at the finest level everywhere the frame is
// byte-identical to the scene drawn whole, and far fewer triangles reach the rasterizer.
TEST(RoadScene, CullingDropsOnlyWhatIsOutOfView) {
  const tracks::Road road = tracks::preset("oval");
  const auto props = roadside_signs(road, 10);
  RendererConfig c = quiet();
  c.lod_error_px = 0;
  const Scene scene = build_scene(road, props, c.scene);
  Renderer culled(c, scene), whole(c, finest_only(scene));
  for (const VehiclePose& pose : poses_along(road, 6)) {
    const cv::Mat a = culled.render(pose, 3), b = whole.render(pose, 3);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
    EXPECT_GT(culled.last_draw_stats().chunks_culled, 0);
    EXPECT_EQ(culled.last_draw_stats().chunks_coarse, 0);
    EXPECT_LT(culled.last_draw_stats().triangles, whole.last_draw_stats().triangles / 2);
    const FrameTruth ta = culled.truth(pose), tb = whole.truth(pose);
    EXPECT_EQ(cv::norm(ta.marking_labels, tb.marking_labels, cv::NORM_INF), 0.0);
  }
}

// Coarser levels far away change the frame by no more than their projected chord error: the
// same pixels are paint within a few edge pixels per frame, and the marking labels agree.
TEST(RoadScene, LevelsOfDetailKeepTheFrame) {
  const tracks::Road road = tracks::preset("paper_fig8");
  RendererConfig fine = quiet(), lod = quiet();
  fine.lod_error_px = 0;
  lod.lod_error_px = 0.5;
  Renderer a(fine, road, {}), b(lod, road, {});
  int coarse = 0;
  for (const VehiclePose& pose : poses_along(road, 8)) {
    cv::Mat fa, fb, diff;
    cv::cvtColor(a.render(pose, 0), fa, cv::COLOR_BGR2GRAY);
    cv::cvtColor(b.render(pose, 0), fb, cv::COLOR_BGR2GRAY);
    coarse += b.last_draw_stats().chunks_coarse;
    EXPECT_LT(b.last_draw_stats().triangles, a.last_draw_stats().triangles);
    cv::absdiff(fa, fb, diff);
    EXPECT_LT(cv::countNonZero(diff > 24), 40) << "pixels changed by more than 24 levels";
    EXPECT_LT(cv::mean(diff)[0], 0.02);
    const FrameTruth ta = a.truth(pose), tb = b.truth(pose);
    EXPECT_LT(cv::countNonZero(ta.marking_labels != tb.marking_labels), 40);
  }
  EXPECT_GT(coarse, 8) << "the far road is drawn coarser";
}

// The triangles drawn per frame depend on what is in view, not on how long the track is.
TEST(RoadScene, TrianglesPerFrameDoNotGrowWithTheTrack) {
  tracks::GeneratorConfig g;
  g.min_length_m = 30;
  g.max_length_m = 40;
  const tracks::Road small = tracks::preset("oval"), big = tracks::generate(g, 7);
  const RendererConfig c = quiet();
  Renderer rs(c, small, {}), rb(c, big, {});
  double ts = 0, tb = 0;
  for (const VehiclePose& p : poses_along(small, 10)) ts += (rs.render(p, 0), rs.last_draw_stats().triangles);
  for (const VehiclePose& p : poses_along(big, 10)) tb += (rb.render(p, 0), rb.last_draw_stats().triangles);
  std::size_t all_big = 0;
  for (const Batch& b : build_scene(big, {}).batches) all_big += b.vertices.size() / 3;
  EXPECT_LT(tb / 10, 2.0 * ts / 10) << "big track " << big.length_m() << " m vs oval " << small.length_m() << " m";
  EXPECT_LT(tb / 10, 0.1 * static_cast<double>(all_big));
}


// ---- what real roads show (SceneConfig::asphalt, shadows, bonnet; issue 17) ----

cv::Mat grey_of(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// a pixel of a world point on the ground for `pose` (inside the frame)
cv::Point pixel_of(const Renderer& r, const VehiclePose& pose, double x, double y) {
  Eigen::Vector2d px;
  EXPECT_TRUE(r.camera().project({x, y, 0.0}, pose, &px));
  return {static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))};
}

// Off, every key of the three features leaves the frame byte-identical: the golden images and
// every shipped figure stay what they were.
TEST(RealRoad, FeaturesOffLeaveTheFrameByteIdentical) {
  const tracks::Road road = straight_road();
  const VehiclePose pose{.x_m = 0.5, .y_m = road.layout().lane_center_offset_m(0)};
  RendererConfig off = quiet();
  off.scene.asphalt.grain_m = 0.01;
  off.scene.asphalt.seed = 7;
  off.scene.shadows.casters_per_m = 3.0;
  off.scene.bonnet.height_m = 0.15;
  Renderer plain(quiet(), road, {}), tweaked(off, road, {});
  const cv::Mat a = plain.render(pose, 3), b = tweaked.render(pose, 3);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(build_scene(road, {}, quiet().scene).batches.size(), build_scene(road, {}, off.scene).batches.size());
}

// The asphalt texture varies the mat near the car (grain and patches) and leaves the sky and
// the labels alone; a pixel's footprint covering many stones sees their mean.
TEST(RealRoad, AsphaltTexturesTheMatAndNothingElse) {
  const tracks::Road road = straight_road();
  const VehiclePose pose{.x_m = 0.5, .y_m = road.layout().lane_center_offset_m(0)};
  RendererConfig c = quiet();
  c.scene.road_rgb = {0.05, 0.05, 0.05};
  Renderer plain(c, road, {});
  c.scene.asphalt.strength = 1.0;
  Renderer textured(c, road, {});
  const cv::Mat a = grey_of(plain.render(pose, 0)), b = grey_of(textured.render(pose, 0));
  // a patch of mat in the driving lane, 0.3-0.5 m ahead
  const cv::Point p0 = pixel_of(plain, pose, 1.0, road.layout().lane_center_offset_m(0) + 0.05);
  const cv::Point p1 = pixel_of(plain, pose, 0.8, road.layout().lane_center_offset_m(0) - 0.05);
  const cv::Rect patch(cv::Point(std::min(p0.x, p1.x), std::min(p0.y, p1.y)), cv::Point(std::max(p0.x, p1.x), std::max(p0.y, p1.y)));
  ASSERT_GT(patch.area(), 400);
  cv::Scalar mean_a, sd_a, mean_b, sd_b;
  cv::meanStdDev(a(patch), mean_a, sd_a);
  cv::meanStdDev(b(patch), mean_b, sd_b);
  EXPECT_LT(sd_a[0], 1.5);               // the plain mat is smooth here
  EXPECT_GT(sd_b[0], 2.5 * sd_a[0] + 1); // the texture is not
  EXPECT_NEAR(mean_b[0], mean_a[0], 0.35 * mean_a[0]);  // around the same tone
  // the sky (above the horizon) untouched, and so are the labels
  const int horizon = static_cast<int>(plain.camera().forward_vanishing_point().y()) - 5;
  EXPECT_EQ(cv::norm(a.rowRange(0, horizon), b.rowRange(0, horizon), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(plain.truth(pose).marking_labels, textured.truth(pose).marking_labels, cv::NORM_INF), 0.0);
}

// Worn paint: seeded patches and chips where the mat shows through the lines; the truth still
// labels the painted line where it was laid out.
TEST(RealRoad, WornPaintShowsTheMatInPatchesAndKeepsItsLabels) {
  const tracks::Road road = straight_road();
  const VehiclePose pose{.x_m = 0.5, .y_m = road.layout().lane_center_offset_m(0)};
  RendererConfig c = quiet();
  Renderer plain(c, road, {});
  c.scene.asphalt.wear = 0.8;
  Renderer worn(c, road, {});
  const cv::Mat a = grey_of(plain.render(pose, 0)), b = grey_of(worn.render(pose, 0));
  const FrameTruth t = plain.truth(pose);
  cv::Mat paint = t.marking_labels > 0;
  cv::erode(paint, paint, cv::Mat(), cv::Point(-1, -1), 1);  // inside the lines: no edge pixels
  int n = 0, dark_a = 0, dark_b = 0;
  for (int v = a.rows / 2; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u) {
      if (!paint.at<std::uint8_t>(v, u)) continue;
      ++n;
      dark_a += a.at<std::uint8_t>(v, u) < 120;
      dark_b += b.at<std::uint8_t>(v, u) < 120;
    }
  ASSERT_GT(n, 2000);
  EXPECT_LT(dark_a, n / 200);   // intact paint: bright everywhere inside
  EXPECT_GT(dark_b, n / 20);    // worn: over 5 % of it shows the mat
  EXPECT_LT(dark_b, n / 2);     // but it is still a painted line
  EXPECT_EQ(cv::norm(t.marking_labels, worn.truth(pose).marking_labels, cv::NORM_INF), 0.0);
}

// A tall box beside the road, the sun low from the right of the road: its shadow lies across
// the lane where the sun's ray from the ground meets the box, and nowhere the ray is free.
TEST(RealRoad, ShadowsFallWhereThePropHidesTheSun) {
  const tracks::Road road = straight_road();
  const VehiclePose pose{.x_m = 0.3, .y_m = road.layout().lane_center_offset_m(0)};
  tracks::Prop box;
  box.kind = tracks::PropKind::Box;
  box.id = 1;
  box.x_m = 1.2;
  box.y_m = -0.75;
  box.length_m = box.width_m = 0.1;
  box.height_m = 1.0;
  RendererConfig c = quiet();
  c.scene.road_rgb = {0.05, 0.05, 0.05};  // a matt grey road (the glossy black mat mirrors the sky, unshadowed)
  c.scene.road_specular = 0.3;
  c.lighting.light_azimuth_deg = -90;  // from -y: the shadow points to +y, across the road
  c.lighting.light_elevation_deg = 40;
  Renderer plain(c, road, {box});
  c.scene.shadows.enabled = true;
  c.scene.shadows.casters_per_m = 0;   // the prop alone
  c.scene.shadows.strength = 1.0;
  Renderer shaded(c, road, {box});
  const cv::Mat a = grey_of(plain.render(pose, 0)), b = grey_of(shaded.render(pose, 0));
  // shadowed: ground points whose ray to the sun passes through the box (reach 1.19 m across)
  for (double y : {-0.3, -0.1, 0.1}) {
    const cv::Point p = pixel_of(plain, pose, 1.2, y);
    EXPECT_LT(b.at<std::uint8_t>(p), 0.8 * a.at<std::uint8_t>(p)) << "y " << y;
  }
  // lit: beside the shadow along the road
  for (double x : {0.9, 1.6}) {
    const cv::Point p = pixel_of(plain, pose, x, -0.1);
    EXPECT_NEAR(b.at<std::uint8_t>(p), a.at<std::uint8_t>(p), 2) << "x " << x;
  }
  // and beyond the mat, on the floor, it goes on
  const cv::Point floor_px = pixel_of(plain, pose, 1.2, 0.5 - 0.02);
  EXPECT_NEAR(b.at<std::uint8_t>(pixel_of(plain, pose, 1.6, 0.62)), a.at<std::uint8_t>(pixel_of(plain, pose, 1.6, 0.62)), 2);
  EXPECT_LT(b.at<std::uint8_t>(floor_px), 0.8 * a.at<std::uint8_t>(floor_px));
}

// The bonnet hides the rows below its edge, the same in every pose (it is fixed to the car),
// and nothing above it; the truth there has no markings.
TEST(RealRoad, BonnetHidesTheNearRoadBelowItsEdgeInEveryPose) {
  const tracks::Road road = straight_road();
  RendererConfig c = quiet();
  Renderer plain(c, road, {});
  c.scene.bonnet.enabled = true;
  Renderer hooded(c, road, {});
  // the edge's row at the image centre, from the camera model
  Eigen::Vector2d edge;
  ASSERT_TRUE(hooded.camera().project({c.camera.mount_x_m + c.scene.bonnet.length_m, 0.0, c.scene.bonnet.height_m},
                                      VehiclePose{}, &edge));
  const int row = static_cast<int>(edge.y());
  ASSERT_GT(row, 300);
  ASSERT_LT(row, 470);
  cv::Mat first;
  for (double x : {0.5, 1.3}) {
    const VehiclePose pose{.x_m = x, .y_m = road.layout().lane_center_offset_m(0)};
    const cv::Mat a = plain.render(pose, 0), b = hooded.render(pose, 0);
    EXPECT_EQ(cv::norm(a.rowRange(0, row - 3), b.rowRange(0, row - 3), cv::NORM_INF), 0.0);
    // below the edge in the middle third (its crowned sides run lower toward the corners)
    const cv::Rect under(b.cols / 3, row + 6, b.cols / 3, b.rows - row - 6);
    const cv::Mat below = b(under);
    EXPECT_GT(cv::norm(a(under), below, cv::NORM_INF), 20.0);
    if (first.empty()) first = below.clone();
    else EXPECT_LE(cv::norm(first, below, cv::NORM_INF), 1.0);  // the same bonnet wherever the car is (float
                                                                  // rounding of its world placement: 1 level)
    EXPECT_EQ(cv::countNonZero(hooded.truth(pose).marking_labels(under)), 0);
    EXPECT_GT(cv::countNonZero(plain.truth(pose).marking_labels.rowRange(row + 6, b.rows)), 100);
  }
}


// Seeded: the same scene and seeds give the same bytes, another seed another road.
TEST(RealRoad, EveryFeatureIsSeededAndDeterministic) {
  const tracks::Road road = straight_road();
  const VehiclePose pose{.x_m = 0.5, .y_m = road.layout().lane_center_offset_m(0)};
  RendererConfig c = quiet();
  c.scene.road_rgb = {0.05, 0.05, 0.05};
  c.scene.asphalt.strength = 0.8;
  c.scene.asphalt.wear = 0.6;
  c.scene.shadows.enabled = true;
  c.scene.shadows.casters_per_m = 2.0;
  c.scene.bonnet.enabled = true;
  const cv::Mat a = Renderer(c, road, {}).render(pose, 2), b = Renderer(c, road, {}).render(pose, 2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  RendererConfig other = c;
  other.scene.asphalt.seed = 2;
  EXPECT_GT(cv::norm(a, Renderer(other, road, {}).render(pose, 2), cv::NORM_INF), 10.0);
  other = c;
  other.scene.shadows.seed = 2;
  EXPECT_NE(build_scene(road, {}, c.scene).batches.back().vertices.size(),
            build_scene(road, {}, other.scene).batches.back().vertices.size());
}

// Bad values name the key path, the value and the rule.
// why: without multisampling the asphalt's and the shadows' mat and floor are lit and toned on
// the CPU from marks carrying the shader's albedo factor and sun share (about twice as fast in
// llvmpipe); with multisampling the same shader lights every fragment. Away from edges (where
// the multisampled frame blends samples) the two agree: the CPU's grid of the glare and sky
// terms is bilinear between nodes 16 px apart, the albedo factor travels in 8 bits (f / 4).
TEST(RealRoad, MatLitOnTheCpuMatchesTheMatLitPerFragment) {
  const tracks::Road road = tracks::preset("oval");
  const auto signs = roadside_signs(road, 6);
  for (const char* lighting : {"nominal", "low_sun_glare", "dim"}) {
    RendererConfig c = quiet();
    c.lighting = lighting_preset(lighting);
    c.lighting.noise_sigma = 0;
    c.scene.road_rgb = {0.045, 0.045, 0.048};
    c.scene.road_specular = 0.5;
    c.scene.asphalt.strength = 0.8;
    c.scene.asphalt.wear = 0.6;
    c.scene.shadows.enabled = true;
    RendererConfig per_fragment = c;
    per_fragment.msaa_samples = 4;
    Renderer cpu(c, road, signs), gpu(per_fragment, road, signs);
    RendererConfig plain = quiet(), plain_ms = quiet();
    plain.lighting = plain_ms.lighting = c.lighting;
    plain_ms.msaa_samples = 4;
    Renderer plain_cpu(plain, road, signs), plain_gpu(plain_ms, road, signs);
    for (double station : {1.0, 6.0}) {
      const tracks::Pose2 p = road.lane_pose_at(station);
      const VehiclePose pose{.x_m = p.position_m.x(), .y_m = p.position_m.y(), .yaw_rad = p.heading_rad};
      const FrameTruth t = cpu.truth(pose);
      // the mat and the floor (object id 0, no paint), 3 px away from anything else
      cv::Mat inside = (t.object_ids == 0) & (t.marking_labels == 0);
      cv::erode(inside, inside, cv::Mat::ones(7, 7, CV_8U));
      // the ground near the car (the shadows' casters stand farther: their outlines blend too)
      inside.rowRange(0, inside.rows * 9 / 16).setTo(0);
      const cv::Mat a = cpu.render(pose, 0), b = gpu.render(pose, 0);
      // and away from the mat's outer edge on the floor (one id for both): where the plain
      // scene's multisampled frame differs from its frame without
      cv::Mat edge;
      cv::absdiff(grey_of(plain_cpu.render(pose, 0)), grey_of(plain_gpu.render(pose, 0)), edge);
      cv::dilate(edge > 3, edge, cv::Mat::ones(5, 5, CV_8U));
      inside.setTo(0, edge);
      cv::Mat diff;
      cv::absdiff(a, b, diff);
      cv::Mat d1 = diff.reshape(1), mask3;
      cv::Mat masks[] = {inside, inside, inside};
      cv::merge(masks, 3, mask3);
      double max_diff = 0;
      cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff, nullptr, nullptr, mask3.reshape(1));
      ASSERT_GT(cv::countNonZero(inside), 80000) << lighting;
      const double mean = cv::mean(diff, inside)[1];
      const int over4 = cv::countNonZero((d1 > 4) & mask3.reshape(1));
      // measured: mean 0.07-0.18 levels, max 4-10, at most 70 of ~122,000 pixels over 4
      EXPECT_LT(mean, 0.5) << lighting << " at " << station << " m";
      EXPECT_LE(max_diff, 14) << lighting << " at " << station << " m";
      EXPECT_LT(over4, 0.002 * cv::countNonZero(inside)) << lighting << " at " << station << " m";
      std::printf("%s at %.0f m: mean %.3f, max %.0f, %d pixels over 4 levels of %d\n", lighting, station, mean,
                  max_diff, over4, cv::countNonZero(inside));
    }
  }
}

TEST(RealRoad, BadFeatureValuesNameTheirKey) {
  auto message = [](const SceneConfig& s) {
    try {
      validate(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SceneConfig s;
  s.asphalt.strength = 2;
  EXPECT_EQ(message(s), "scene.asphalt.strength = 2: must be in [0, 1]");
  s = {};
  s.shadows.map_px_m = 0;
  EXPECT_EQ(message(s), "scene.shadows.map_px_m = 0: must be in [0.0005, 0.1]");
  s = {};
  s.bonnet.rgb = {0.1, 1.5, 0.1};
  EXPECT_EQ(message(s), "scene.bonnet.rgb[1] = 1.5: must be in [0, 1]");
}

}  // namespace
}  // namespace auriga::render
