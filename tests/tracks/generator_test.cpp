// Procedural loops and presets: closure, continuity, clearance, limits, determinism, mix.
#include <chrono>
#include <cmath>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "auriga/tracks/generator.hpp"

namespace auriga::tracks {
namespace {

constexpr double kPi = std::numbers::pi;

double cyclic_gap(double a, double b, double length) {
  const double d = std::abs(a - b);
  return std::min(d, length - d);
}

// closure of position and heading, curvature continuity at every joint (the seam included)
void expect_closed_and_continuous(const Road& road) {
  const Centerline& cl = road.centerline();
  ASSERT_TRUE(cl.closed());
  EXPECT_LT(cl.closure_error_m(), 1e-9) << road.name();
  const double turning = cl.end_point().heading_rad - cl.start().heading_rad;
  EXPECT_NEAR(std::abs(turning), 2 * kPi, 1e-9) << road.name();
  const auto& segs = cl.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& a = segs[i];
    const Segment& b = segs[(i + 1) % segs.size()];
    EXPECT_NEAR(a.curvature_end_1pm, b.curvature_start_1pm, 1e-12) << road.name() << " joint " << i;
    const CurvePoint end = cl.evaluate(i, a.length_m);
    const CurvePoint next = (i + 1 < segs.size()) ? cl.evaluate(i + 1, 0.0) : CurvePoint{cl.start().position_m,
                                                                                          cl.start().heading_rad, 0};
    EXPECT_LT((end.position_m - next.position_m).norm(), 1e-9);
    EXPECT_NEAR(std::remainder(end.heading_rad - next.heading_rad, 2 * kPi), 0.0, 1e-9);
  }
}

// independent of the generator's own check: every point at half the clearance from the
// centerline must project back onto its own station, i.e. no other part of the road is nearer
void expect_clear(const Road& road, double margin_m) {
  const double d = 0.999 * (road.layout().half_width_m() + 0.5 * margin_m);
  const double len = road.length_m();
  for (double s = 0.0; s < len; s += 0.1) {
    for (double side : {-1.0, 1.0}) {
      const Frenet f = road.project(road.point_at(s, side * d));
      ASSERT_LT(cyclic_gap(f.station_m, s, len), 1e-6) << road.name() << " s = " << s << " side " << side;
      ASSERT_NEAR(f.road_lateral_m, side * d, 1e-6);
    }
  }
}

TEST(Generator, TwoHundredSeedsCloseContinuouslyWithoutSelfIntersection) {
  const GeneratorConfig cfg;
  const double kmax = 1.0 / cfg.min_radius_m;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const Road road = generate(cfg, seed);
    expect_closed_and_continuous(road);
    EXPECT_LE(road.centerline().max_abs_curvature_1pm(), kmax * (1 + 1e-12)) << "seed " << seed;
    EXPECT_GE(road.length_m(), cfg.min_length_m);
    EXPECT_LE(road.length_m(), cfg.max_length_m);
    expect_clear(road, cfg.margin_m);
    for (const Segment& s : road.centerline().segments()) {
      if (s.kind == SegmentKind::Line) {
        EXPECT_GE(s.length_m, 0.5 * cfg.min_straight_m - 1e-12);
      }
      if (s.kind == SegmentKind::Clothoid) {
        EXPECT_LE(s.length_m, cfg.clothoid_length_m + 1e-12);
      }
    }
    if (HasFailure()) FAIL() << "seed " << seed;
  }
}

TEST(Generator, MixesStraightsArcsSBendsAndHairpins) {
  // every loop has straights, arcs, an s-bend (curvature changes sign without a straight)
  // and a hairpin (one turn of more than 150 degrees)
  const GeneratorConfig cfg;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    const Road road = generate(cfg, seed);
    const auto& segs = road.centerline().segments();
    int lines = 0, arcs = 0, sbends = 0, hairpins = 0;
    double turn = 0.0;
    for (std::size_t i = 0; i < segs.size(); ++i) {
      const Segment& s = segs[i];
      lines += s.kind == SegmentKind::Line;
      arcs += s.kind == SegmentKind::Arc;
      if (s.kind == SegmentKind::Clothoid && s.curvature_end_1pm == 0.0 && i + 1 < segs.size() &&
          segs[i + 1].kind == SegmentKind::Clothoid && s.curvature_start_1pm * segs[i + 1].curvature_end_1pm < 0) {
        ++sbends;
      }
      turn += 0.5 * s.length_m * (s.curvature_start_1pm + s.curvature_end_1pm);
      if (s.kind == SegmentKind::Clothoid && s.curvature_end_1pm == 0.0) {
        if (std::abs(turn) > 150.0 * kPi / 180.0) ++hairpins;
        turn = 0.0;
      }
    }
    EXPECT_GT(lines, 1) << seed;
    EXPECT_GT(arcs, 1) << seed;
    EXPECT_GE(sbends, 1) << seed;
    EXPECT_GE(hairpins, 1) << seed;
  }
}

// Every lane a car drives (the driving lane, and the lane mirroring it for the other way round
// the loop) keeps min_lane_radius_m, checked on the segments independently of the generator;
// without the bound the same tight settings make lanes the AurigaBot (0.56 m) cannot drive.
TEST(Generator, DrivenLanesKeepTheMinimumLaneRadiusBothWaysRound) {
  GeneratorConfig cfg;
  cfg.min_radius_m = 0.5;
  cfg.max_radius_m = 1.0;
  cfg.min_lane_radius_m = 0.62;
  const double reach = driven_lane_reach_m(cfg.layout);
  EXPECT_NEAR(reach, 0.185, 1e-12);
  EXPECT_NEAR(effective_min_radius_m(cfg), 0.805, 1e-12);
  GeneratorConfig loose = cfg;
  loose.min_lane_radius_m = 0.0;
  int loose_infeasible = 0;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const Road road = generate(cfg, seed);
    for (double d : {-reach, reach}) {
      EXPECT_GE(tightest_bend(road, d).radius_m, cfg.min_lane_radius_m - 1e-9) << "seed " << seed << " lane " << d;
    }
    const Road tight = generate(loose, seed);
    loose_infeasible += std::min(tightest_bend(tight, -reach).radius_m, tightest_bend(tight, reach).radius_m) < 0.56;
  }
  EXPECT_GT(loose_infeasible, 20);
  // single lane: the centre of the road is the lane
  cfg.layout = LaneLayout::bfmc(1);
  EXPECT_NEAR(driven_lane_reach_m(cfg.layout), 0.0, 1e-12);
  EXPECT_NEAR(effective_min_radius_m(cfg), 0.62, 1e-12);
  // a bound the radius range cannot hold names the field
  cfg.layout = LaneLayout::bfmc();
  cfg.min_lane_radius_m = 0.9;
  try {
    validate(cfg);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("generator.min_lane_radius_m = 0.9"), std::string::npos) << e.what();
  }
}

TEST(Generator, DeterministicPerSeed) {
  const GeneratorConfig cfg;
  const Road a = generate(cfg, 42), b = generate(cfg, 42), c = generate(cfg, 43);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(a == c);
  const auto pa = a.marking_pieces(), pb = b.marking_pieces();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].left_edge, pb[i].left_edge);
}

TEST(Generator, HonoursRadiusAndLengthSettings) {
  GeneratorConfig cfg;
  cfg.min_radius_m = 1.0;
  cfg.max_radius_m = 2.0;
  cfg.min_length_m = 20.0;
  cfg.max_length_m = 26.0;
  cfg.layout = LaneLayout::highway();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Road road = generate(cfg, seed);
    EXPECT_LE(road.centerline().max_abs_curvature_1pm(), 1.0 + 1e-12);
    EXPECT_GE(road.length_m(), 20.0);
    EXPECT_LE(road.length_m(), 26.0);
    expect_clear(road, cfg.margin_m);
  }
}

TEST(Generator, ImpossibleConfigFailsBoundedWithClearError) {
  // a 100 m loop cannot be made of 0.5 m straights and small turns within 50 attempts
  GeneratorConfig cfg;
  cfg.min_length_m = 100.0;
  cfg.max_length_m = 101.0;
  cfg.max_straight_m = 0.5;
  cfg.max_attempts = 50;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    generate(cfg, 1);
    FAIL() << "expected GenerationError";
  } catch (const GenerationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("max_attempts = 50"), std::string::npos) << msg;
    EXPECT_NE(msg.find("seed 1"), std::string::npos) << msg;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(Generator, BadConfigRejectedNamingTheField) {
  GeneratorConfig cfg;
  cfg.min_radius_m = 0.2;  // below the road's half width 0.38 m
  try {
    generate(cfg, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("generator.min_radius_m = 0.2"), std::string::npos) << e.what();
  }
  cfg = GeneratorConfig{};
  cfg.max_length_m = 5.0;
  EXPECT_THROW(validate(cfg), std::invalid_argument);
  try {
    validate(cfg);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("generator.max_length_m = 5: must be >= min_length_m"), std::string::npos)
        << e.what();
  }
  cfg = GeneratorConfig{};
  cfg.layout.lane_width_m = -0.1;
  try {
    validate(cfg);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("generator.layout.lane_width_m = -0.1"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(validate(GeneratorConfig{}));
}

// a minimal archive: records the keys the field lists visit, recursing into nested structs
struct KeyRecorder {
  std::vector<std::string> keys;
  std::string prefix;
  template <class T>
  void operator()(const char* name, T&, const char*, double, double, const char*) {
    keys.push_back(prefix + name);
  }
  void operator()(const char* name, std::string&, const char*) { keys.push_back(prefix + name); }
  template <class T>
  void operator()(const char* name, T& nested, const char*) {
    const std::string saved = prefix;
    prefix += std::string(name) + ".";
    if constexpr (requires { nested.begin(); }) {
      typename T::value_type item{};
      fields(*this, item);
    } else {
      fields(*this, nested);
    }
    prefix = saved;
  }
  template <class E>
  void choice(const char* name, E&, std::initializer_list<std::pair<const char*, E>>, const char*) {
    keys.push_back(prefix + name);
  }
};

TEST(GeneratorConfig, FieldListCoversEveryMember) {
  KeyRecorder rec;
  GeneratorConfig cfg;
  fields(rec, cfg);
  const std::vector<std::string> want = {
      "min_radius_m", "min_lane_radius_m", "max_radius_m", "min_length_m", "max_length_m", "min_straight_m", "max_straight_m",
      "clothoid_length_m", "margin_m", "max_attempts", "layout.lane_count", "layout.lane_width_m",
      "layout.driving_lane", "layout.markings.style", "layout.markings.width_m", "layout.markings.dash_on_m",
      "layout.markings.dash_off_m", "features.parking_zones", "features.parking_bays",
      "features.parking_fill_probability", "features.stop_lines", "features.crosswalks", "features.highway_sections",
      "features.highway_length_m", "features.clearance_m"};
  EXPECT_EQ(rec.keys, want);
}

TEST(Presets, AllCloseContinuouslyAndStayClear) {
  EXPECT_EQ(preset_names(), (std::vector<std::string>{"oval", "paper_fig8", "sharp_turns"}));
  for (const auto& name : preset_names()) {
    const Road road = preset(name);
    EXPECT_EQ(road.name(), name);
    expect_closed_and_continuous(road);
    expect_clear(road, 0.0);  // sharp_turns: the inner edge of the 0.4 m turn is 2 cm from its centre
  }
  EXPECT_THROW(preset("nope"), std::invalid_argument);
}

TEST(Presets, PaperFig8IsStraightCurveStraightCurveOf25m) {
  // 50 s at 0.5 m/s: one lap of 25 m
  const Road road = preset("paper_fig8");
  EXPECT_NEAR(road.length_m(), 25.0, 1e-9);
  const auto& segs = road.centerline().segments();
  ASSERT_EQ(segs.size(), 8u);
  EXPECT_EQ(segs[0].kind, SegmentKind::Line);
  EXPECT_EQ(segs[4].kind, SegmentKind::Line);
  for (int i : {2, 6}) {
    EXPECT_EQ(segs[i].kind, SegmentKind::Arc);
    EXPECT_GE(1.0 / segs[i].curvature_start_1pm, 1.0);
    EXPECT_LE(1.0 / segs[i].curvature_start_1pm, 1.5);
  }
}

TEST(Presets, SharpTurnsHasTheFiveRadii) {
  const Road road = preset("sharp_turns");
  std::vector<double> radii;
  for (const Segment& s : road.centerline().segments()) {
    if (s.kind == SegmentKind::Arc) radii.push_back(1.0 / std::abs(s.curvature_start_1pm));
  }
  ASSERT_EQ(radii.size(), 5u);
  const double want[5] = {1.0, 0.8, 0.6, 0.5, 0.4};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(radii[i], want[i], 1e-12);
}

}  // namespace
}  // namespace auriga::tracks
