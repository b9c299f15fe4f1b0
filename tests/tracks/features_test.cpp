// Road features: bay geometry, parked cars, paint, props, queries, validation, road.yaml.
#include "auriga/tracks/features.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"
#include "auriga/tracks/road.hpp"
#include "test_support.hpp"

namespace auriga::tracks {
namespace {

// paper_fig8: stations 0 .. 8.33 m are its first straight, heading east from the origin
Road fig8_with(RoadFeatures f) { return preset("paper_fig8").with_features(std::move(f)); }

ParkingZone zone_at(double s) {
  ParkingZone z;
  z.station_m = s;
  return z;
}

std::string feature_error(const Road& r) {
  try {
    validate_features(r.features(), r);
  } catch (const FeatureError& e) {
    return e.key() + " | " + e.what();
  }
  return "";
}

TEST(ParkingBays, FollowTheBfmcDimensionsBesideTheRightEdge) {
  RoadFeatures f;
  f.parking.push_back(zone_at(3.0));
  const Road r = fig8_with(f);
  const auto bays = parking_bays(r, 0);
  ASSERT_EQ(bays.size(), 4u);
  // the right edge marking is centred at -0.37 m, 2 cm wide: bays from its outer edge, 35 cm deep
  for (int i = 0; i < 4; ++i) {
    const Bay& b = bays[static_cast<std::size_t>(i)];
    EXPECT_NEAR(b.box.station_begin_m, 3.0 + 0.02 + i * 0.785, 1e-12);
    EXPECT_NEAR(b.box.station_end_m - b.box.station_begin_m, 0.765, 1e-12);
    EXPECT_NEAR(b.box.lateral_max_m, -0.38, 1e-12);
    EXPECT_NEAR(b.box.lateral_min_m, -0.73, 1e-12);
    EXPECT_NEAR(b.center_m.x(), 3.0 + 0.02 + i * 0.785 + 0.3825, 1e-9);
    EXPECT_NEAR(b.center_m.y(), -0.555, 1e-9);
    EXPECT_NEAR(b.heading_rad, 0.0, 1e-12);
  }
  EXPECT_NEAR(f.parking[0].length_m(), 4 * 0.785 + 0.02, 1e-12);
}

TEST(ParkingBays, LeftSideMirrorsBeyondTheLeftEdge) {
  RoadFeatures f;
  f.parking.push_back(zone_at(1.0));
  f.parking[0].side = RoadSide::Left;
  const auto bays = parking_bays(fig8_with(f), 0);
  EXPECT_NEAR(bays[0].box.lateral_min_m, 0.38, 1e-12);
  EXPECT_NEAR(bays[0].box.lateral_max_m, 0.73, 1e-12);
}

TEST(FeaturePaint, BayLinesStopLineAndZebraStripesSitWhereTheRulebookPutsThem) {
  RoadFeatures f;
  f.parking.push_back(zone_at(0.5));
  f.parking[0].bay_count = 2;
  f.stop_lines.push_back(StopLine{.station_m = 4.0});
  f.crosswalks.push_back(Crosswalk{.station_m = 5.0});
  const auto paint = feature_paint(fig8_with(f));
  int bay_lines = 0, stops = 0, stripes = 0;
  for (const auto& p : paint) {
    if (p.kind == FeatureKind::ParkingLine) ++bay_lines;
    if (p.kind == FeatureKind::StopLine) {
      ++stops;
      // across the driving (right) lane between its markings' inner edges, 2 cm along the road
      EXPECT_NEAR(p.box.lateral_min_m, -0.36, 1e-12);
      EXPECT_NEAR(p.box.lateral_max_m, -0.01, 1e-12);
      EXPECT_NEAR(p.box.station_end_m - p.box.station_begin_m, 0.02, 1e-12);
    }
    if (p.kind == FeatureKind::Crosswalk) {
      ++stripes;
      EXPECT_NEAR(p.box.station_end_m - p.box.station_begin_m, 0.35, 1e-12);
      EXPECT_NEAR(p.box.lateral_max_m - p.box.lateral_min_m, 0.03, 1e-12);
    }
  }
  EXPECT_EQ(bay_lines, 1 + 3);  // the outer line and three end lines (edge marking to outer line)
  for (const auto& p : paint)
    if (p.kind == FeatureKind::ParkingLine && p.box.station_end_m - p.box.station_begin_m < 0.1) {
      EXPECT_NEAR(p.box.lateral_max_m, -0.38, 1e-12);
      EXPECT_NEAR(p.box.lateral_min_m, -0.73, 1e-12);
    }
  EXPECT_EQ(stops, 1);
  // five 3 cm stripes with 4 cm gaps (31 cm) centred in each 35 cm lane
  ASSERT_EQ(stripes, 10);
  double first = 1e9;
  for (const auto& p : paint)
    if (p.kind == FeatureKind::Crosswalk) first = std::min(first, p.box.lateral_min_m);
  EXPECT_NEAR(first, -0.185 - 0.155, 1e-12);
}

TEST(ParkedCars, HandPlacedCarTakesItsOffsetsYawAndTrueExtents) {
  RoadFeatures f;
  f.parking.push_back(zone_at(3.0));
  f.parking[0].cars.push_back(ParkedCar{.bay = 1, .offset_long_m = 0.05, .offset_lat_m = 0.02, .yaw_deg = 10});
  const Road r = fig8_with(f);
  const auto cars = parked_cars(r);
  ASSERT_EQ(cars.size(), 1u);
  const PlacedCar& c = cars[0];
  const double sc = 3.0 + 0.02 + 0.785 + 0.3825 + 0.05;
  EXPECT_NEAR(c.center_m.x(), sc, 1e-9);
  EXPECT_NEAR(c.center_m.y(), -0.555 + 0.02, 1e-9);
  EXPECT_NEAR(c.yaw_rad, 10 * std::numbers::pi / 180, 1e-12);
  // a 0.40 x 0.19 box turned by 10 deg spans l cos + w sin along the road
  const double a = 10 * std::numbers::pi / 180;
  EXPECT_NEAR(c.extent.station_end_m - c.extent.station_begin_m, 0.40 * std::cos(a) + 0.19 * std::sin(a), 1e-9);
  EXPECT_NEAR(c.extent.lateral_max_m - c.extent.lateral_min_m, 0.40 * std::sin(a) + 0.19 * std::cos(a), 1e-9);
  // its Box prop has the same pose and size
  const auto props = feature_props(r);
  ASSERT_EQ(props.size(), 2u);  // the sign and the car
  EXPECT_EQ(props[1].kind, PropKind::Box);
  EXPECT_EQ(props[1].id, c.prop_id);
  EXPECT_NEAR(props[1].x_m, c.center_m.x(), 1e-12);
  EXPECT_NEAR(props[1].width_m, 0.19, 1e-12);
  EXPECT_NEAR(props[1].height_m, 0.12, 1e-12);
}

TEST(ParkedCars, RandomFillIsSeededAndFollowsTheProbability) {
  auto fill = [](double p, std::uint64_t seed) {
    RoadFeatures f;
    ParkingZone z = zone_at(0.2);
    z.bay_count = 8;
    z.fill_probability = p;
    z.fill_seed = seed;
    z.fill_long_jitter_m = 0.1;
    z.fill_yaw_jitter_deg = 5;
    f.parking.push_back(z);
    return parked_cars(fig8_with(f));
  };
  EXPECT_EQ(fill(0.0, 1).size(), 0u);
  EXPECT_EQ(fill(1.0, 1).size(), 8u);
  const auto a = fill(0.5, 7), b = fill(0.5, 7), c = fill(0.5, 8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].center_m, b[i].center_m);
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].center_m != c[i].center_m;
  EXPECT_TRUE(differs) << "seeds 7 and 8 gave the same fill";
  for (const auto& car : fill(1.0, 3)) {
    EXPECT_LE(std::abs(car.yaw_rad), 5 * std::numbers::pi / 180 + 1e-12);
    const double bay_centre = 0.2 + 0.02 + car.bay * 0.785 + 0.3825;
    EXPECT_LE(std::abs(car.center_m.x() - bay_centre), 0.1 + 1e-9);
  }
}

TEST(FeatureProps, ParkingSignStandsRightOfTheRoadBeforeTheZoneFacingTheCar) {
  RoadFeatures f;
  f.parking.push_back(zone_at(3.0));
  const auto props = feature_props(fig8_with(f));
  ASSERT_EQ(props.size(), 1u);
  const Prop& s = props[0];
  EXPECT_EQ(s.kind, PropKind::Sign);
  EXPECT_EQ(s.sign, SignType::Parking);
  EXPECT_EQ(s.id, kFeaturePropIdBase);
  EXPECT_NEAR(s.x_m, 3.0 - 0.30, 1e-9);
  EXPECT_NEAR(s.y_m, -(0.38 + 0.06), 1e-9);
  EXPECT_NEAR(std::abs(s.yaw_rad), std::numbers::pi, 1e-9);
  f.parking[0].sign.enabled = false;
  EXPECT_TRUE(feature_props(fig8_with(f)).empty());
}

TEST(FeatureQueries, NextFeatureAheadWrapsOnALoop) {
  RoadFeatures f;
  f.stop_lines.push_back(StopLine{.station_m = 2.0});
  f.stop_lines.push_back(StopLine{.station_m = 14.0});
  f.crosswalks.push_back(Crosswalk{.station_m = 15.0});
  f.parking.push_back(zone_at(4.0));
  f.highway.push_back(HighwaySection{.station_m = 20.0, .length_m = 6.0});
  const Road r = fig8_with(f);
  auto a = next_stop_line(r, 1.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->index, 0);
  EXPECT_NEAR(a->distance_m, 1.0, 1e-12);
  EXPECT_NEAR(a->station_end_m, 2.02, 1e-12);
  a = next_stop_line(r, 20.0);  // past the second: wraps to the first
  ASSERT_TRUE(a);
  EXPECT_EQ(a->index, 0);
  EXPECT_NEAR(a->distance_m, r.length_m() - 18.0, 1e-9);
  EXPECT_FALSE(next_stop_line(r, 20.0, 1.0));
  EXPECT_EQ(next_crosswalk(r, 3.0)->index, 0);
  EXPECT_NEAR(next_parking_zone(r, 3.5)->distance_m, 0.5, 1e-12);
  // the highway section runs across the seam of the 25 m loop
  EXPECT_TRUE(in_highway(r, 21.0));
  EXPECT_TRUE(in_highway(r, 0.5));
  EXPECT_FALSE(in_highway(r, 1.5));
}

TEST(HighwaySection, MarkingsAndTheDrivingLaneFollowTheHighwayLayoutInsideOnly) {
  RoadFeatures f;
  f.highway.push_back(HighwaySection{.station_m = 2.0, .length_m = 3.0});
  const Road plain = preset("paper_fig8"), r = fig8_with(f);
  int inside = 0;
  for (const auto& p : r.marking_pieces()) {
    const bool in = p.station_begin_m >= 2.0 - 1e-12 && p.station_end_m <= 5.0 + 1e-12;
    if (!in) continue;
    ++inside;
    // 0.37 m lanes, 4 cm lines: markings at -0.41, 0, +0.41; dashes 9 cm (cut at the section's ends)
    EXPECT_NEAR(std::abs(p.offset_m), p.marking == 1 ? 0.0 : 0.41, 1e-12);
    EXPECT_NEAR(p.width_m, 0.04, 1e-12);
    if (p.style == MarkingStyle::Dashed) EXPECT_LE(p.station_end_m - p.station_begin_m, 0.09 + 1e-12);
  }
  EXPECT_EQ(inside, 2 + 17);  // both edges, and the 9 cm dashes from 2.0 (cut) to 4.86 m
  // outside the section every piece is the plain road's
  std::vector<MarkingPiece> a, b;
  // (the edges are cut at the section's ends, so compare the dashes clear of them)
  for (const auto& p : plain.marking_pieces())
    if (p.style == MarkingStyle::Dashed && (p.station_end_m <= 1.95 || p.station_begin_m >= 5.05)) a.push_back(p);
  for (const auto& p : r.marking_pieces())
    if (p.style == MarkingStyle::Dashed && (p.station_end_m <= 1.95 || p.station_begin_m >= 5.05)) b.push_back(p);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].station_begin_m, b[i].station_begin_m);
    EXPECT_EQ(a[i].left_edge, b[i].left_edge);
  }
  // the Frenet lateral is from the highway lane's centre (-0.205 m) inside, the city one outside
  EXPECT_NEAR(r.project(r.point_at(3.0, -0.205)).lateral_m, 0.0, 1e-9);
  EXPECT_NEAR(r.project(r.point_at(6.0, -0.185)).lateral_m, 0.0, 1e-9);
  EXPECT_NEAR(r.lane_pose_at(3.0).position_m.y(), -0.205, 1e-12);
  EXPECT_EQ(r.layout_at(3.0), LaneLayout::highway(2));
  EXPECT_EQ(&r.layout_at(1.0), &r.layout());
}

GeneratorConfig placing() {
  GeneratorConfig g;
  g.min_length_m = 20;
  g.max_length_m = 40;
  g.max_straight_m = 4.5;
  g.features = {.parking_zones = 1, .stop_lines = 1, .crosswalks = 1, .highway_sections = 1};
  return g;
}

TEST(GeneratorFeatures, PlacesEveryFeatureOnStraightsSeededAndValid) {
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    const Road r = generate(placing(), seed);
    const RoadFeatures& f = r.features();
    ASSERT_EQ(f.parking.size(), 1u) << seed;
    ASSERT_EQ(f.stop_lines.size(), 1u);
    ASSERT_EQ(f.crosswalks.size(), 1u);
    ASSERT_EQ(f.highway.size(), 1u);
    EXPECT_EQ(feature_error(r), "") << seed;
    // every feature and its sign on one straight, clearance_m from its ends
    const Centerline& cl = r.centerline();
    auto on_straight = [&](double a, double b) {
      const std::size_t i = cl.segment_at(a);
      return cl.segments()[i].kind == SegmentKind::Line && a >= cl.segment_start_m(i) + 0.4 - 1e-9 &&
             b <= cl.segment_start_m(i + 1) - 0.4 + 1e-9;
    };
    EXPECT_TRUE(on_straight(f.parking[0].station_m - 0.3, f.parking[0].station_m + f.parking[0].length_m())) << seed;
    EXPECT_TRUE(on_straight(f.stop_lines[0].station_m - 0.3, f.stop_lines[0].station_m + 0.02)) << seed;
    EXPECT_TRUE(on_straight(f.highway[0].station_m - 0.3, f.highway[0].station_m + 1.5)) << seed;
    EXPECT_EQ(generate(placing(), seed), r) << "not deterministic for seed " << seed;
  }
  // the placement has its own random stream: where the loop generated without features has room
  // for them, the generator keeps that loop and places them on it
  GeneratorConfig bare = placing();
  bare.features = {};
  int kept = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Road plain = generate(bare, seed);
    try {
      const Road placed = place_features(plain, placing().features, seed);
      EXPECT_EQ(generate(placing(), seed), placed) << seed;
      ++kept;
    } catch (const GenerationError&) {
      EXPECT_NE(generate(placing(), seed).centerline(), plain.centerline()) << seed;
    }
  }
  EXPECT_GE(kept, 1);
}

TEST(GeneratorFeatures, TooShortStraightsAreAGenerationErrorNamingTheKey) {
  GeneratorConfig g;
  g.max_attempts = 200;
  g.features.parking_zones = 1;
  g.features.parking_bays = 10;  // 7.9 m of bays on straights of at most 3 m
  try {
    generate(g, 1);
    FAIL() << "placed 10 bays on a 3 m straight";
  } catch (const GenerationError& e) {
    EXPECT_NE(std::string(e.what()).find("generator.features: no straight of the loop has room for a parking zone of 10 bays"),
              std::string::npos)
        << e.what();
  }
}

TEST(FeatureValidation, RejectsBaysRunningOntoAnotherPartOfTheRoad) {
  // sharp_turns' straights run close to each other: bays on the left of one reach the next
  RoadFeatures f;
  ParkingZone z;
  z.side = RoadSide::Left;
  z.bay_count = 1;
  f.parking.push_back(z);
  const Road oval = preset("oval").with_features(f);
  // the oval's straights are 3 m apart (R = 1.5 m): bays on the inner (left) side still fit
  EXPECT_EQ(feature_error(oval), "");
  RoadFeatures g = f;
  const Road narrow(Centerline(Pose2{}, {Segment::line(2.0), Segment::arc(std::numbers::pi * 0.5, 2.0),
                                          Segment::line(2.0), Segment::arc(std::numbers::pi * 0.5, 2.0)},
                               true),
                    LaneLayout{}, "narrow");
  g.parking[0].station_m = 0.5;
  const std::string e = feature_error(narrow.with_features(g));
  EXPECT_NE(e.find("runs onto the road near station"), std::string::npos) << e;
}

TEST(FeatureValidation, RejectsAZoneOverlappingACurve) {
  RoadFeatures f;
  f.parking.push_back(zone_at(6.0));  // to 9.16 m: the curve starts at 8.33 m
  const std::string e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("parking[0].station_m |"), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps the curve at station 8.33"), std::string::npos) << e;
}

TEST(FeatureValidation, RejectsABayNarrowerOrShorterThanItsCar) {
  RoadFeatures f;
  f.parking.push_back(zone_at(1.0));
  f.parking[0].bay_depth_m = 0.15;
  f.parking[0].cars.push_back(ParkedCar{.bay = 0});
  std::string e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("parking[0].bay_depth_m | parking[0].bay_depth_m = 0.15: the bay is narrower than the car"),
            std::string::npos)
      << e;
  f.parking[0].bay_depth_m = 0.35;
  f.parking[0].bay_length_m = 0.3;
  e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("parking[0].bay_length_m |"), std::string::npos) << e;
}

TEST(FeatureValidation, RejectsOverlappingParkedCarsAndCarsInTheLane) {
  RoadFeatures f;
  f.parking.push_back(zone_at(1.0));
  f.parking[0].cars.push_back(ParkedCar{.bay = 0, .offset_long_m = 0.2});
  f.parking[0].cars.push_back(ParkedCar{.bay = 1, .offset_long_m = -0.2});
  std::string e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("parking[0].cars[1] | parking[0].cars[1]: overlaps the parked car parking[0].cars[0]"),
            std::string::npos)
      << e;
  f.parking[0].cars[1].offset_long_m = 0.0;
  EXPECT_EQ(feature_error(fig8_with(f)), "");
  f.parking[0].cars[1].offset_lat_m = 0.2;
  e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("reaches into the lane"), std::string::npos) << e;
}

TEST(FeatureValidation, RejectsFeaturesOverlappingEachOtherOrFallingOffTheRoad) {
  RoadFeatures f;
  f.parking.push_back(zone_at(1.0));
  f.stop_lines.push_back(StopLine{.station_m = 2.0});
  std::string e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("stop_lines[0].station_m | stop_lines[0]: stations 2 .. 2.02 m overlap parking[0]"),
            std::string::npos)
      << e;
  f.stop_lines[0].station_m = 30.0;
  e = feature_error(fig8_with(f));
  EXPECT_NE(e.find("must be below the road's length"), std::string::npos) << e;
  // an open route: a crosswalk past its end
  const Road open(Centerline(Pose2{}, {Segment::line(2.0)}, false), LaneLayout{}, "open");
  RoadFeatures g;
  g.crosswalks.push_back(Crosswalk{.station_m = 1.8});
  e = feature_error(open.with_features(g));
  EXPECT_NE(e.find("crosswalks[0].station_m | crosswalks[0].station_m = 1.8: the crosswalk (0.35 m) runs past the "
                   "road's end at 2 m"),
            std::string::npos)
      << e;
  g.crosswalks[0].station_m = 0.1;  // its sign would stand 0.2 m before the start
  e = feature_error(open.with_features(g));
  EXPECT_NE(e.find("crosswalks[0].sign.distance_m"), std::string::npos) << e;
}

TEST(FeatureYaml, RoadWithFeaturesRoundTripsExactly) {
  RoadFeatures f;
  f.parking.push_back(zone_at(1.0 / 3.0));
  f.parking[0].cars.push_back(ParkedCar{.bay = 2, .offset_long_m = 0.01, .yaw_deg = -3.5});
  f.parking[0].fill_probability = 0.5;
  f.parking[0].fill_seed = 12345678901234ULL;
  f.stop_lines.push_back(StopLine{.station_m = 7.5});
  f.crosswalks.push_back(Crosswalk{.station_m = 14.0, .span = CrosswalkSpan::DrivingLane});
  f.highway.push_back(HighwaySection{.station_m = 16.0, .length_m = 4.0});
  f.highway[0].sign.enabled = false;
  const Road r = fig8_with(f);
  const std::string text = road_to_yaml(r);
  const Road back = road_from_yaml(text, "r.yaml");
  EXPECT_EQ(back, r) << text;
  EXPECT_EQ(road_to_yaml(back), text);
  // a road without features writes no features key (files of older roads are unchanged)
  EXPECT_EQ(road_to_yaml(preset("paper_fig8")).find("features"), std::string::npos);
}

TEST(FeatureYaml, BadFeatureInARoadFileNamesFileLineColumnAndKey) {
  std::string text = road_to_yaml(preset("paper_fig8"));
  text += "features:\n  parking:\n    - station_m: 1\n      cars:\n        - {bay: 0}\n        - {bay: 0, offset_long_m: 0.1}\n";
  try {
    road_from_yaml(text, "bad.yaml");
    FAIL() << "accepted overlapping cars";
  } catch (const RoadFileError& e) {
    const std::string m = e.what();
    const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n'));  // the last line
    EXPECT_NE(m.find("bad.yaml:" + std::to_string(line) + ":11: features.parking[0].cars[1]: "), std::string::npos) << m;
    EXPECT_NE(m.find("overlaps the parked car parking[0].cars[0]"), std::string::npos) << m;
  }
  std::string unknown = road_to_yaml(preset("paper_fig8")) + "features:\n  parking:\n    - {station_m: 1, bays: 3}\n";
  try {
    road_from_yaml(unknown, "u.yaml");
    FAIL() << "accepted an unknown key";
  } catch (const RoadFileError& e) {
    EXPECT_NE(std::string(e.what()).find("features.parking[0].bays: unknown key"), std::string::npos) << e.what();
  }
}

TEST(FeatureMap, TrackPngShowsBayLinesAndParkedCars) {
  RoadFeatures f;
  f.parking.push_back(zone_at(3.0));
  f.parking[0].cars.push_back(ParkedCar{.bay = 1});
  const Road r = fig8_with(f);
  const auto dir = test::temp_dir("features_map");
  MapOptions opt;
  opt.border_m = 0.5;
  write_map_png(r, dir / "track.png", opt);
  const cv::Mat img = cv::imread((dir / "track.png").string());
  ASSERT_FALSE(img.empty());
  // the map's origin: x0 = min x - border, y1 = max y + border (at 200 px/m)
  const auto left = r.sample_offset(r.layout().half_width_m(), 0.0, r.length_m(), 0.001);
  const auto right = r.sample_offset(-r.layout().half_width_m(), 0.0, r.length_m(), 0.001);
  double x0 = 1e9, y1 = -1e9;
  for (const auto* v : {&left, &right})
    for (const auto& p : *v) x0 = std::min(x0, p.x()), y1 = std::max(y1, p.y());
  x0 -= 0.5;
  y1 += 0.5;
  auto px = [&](double x, double y) { return img.at<cv::Vec3b>(static_cast<int>((y1 - y) * 200), static_cast<int>((x - x0) * 200)); };
  // the outer line of the bays (lateral -0.74) is white, the bay's inside dark, the car blue
  const cv::Vec3b line = px(3.3, -0.74), inside = px(3.3, -0.555), car = px(3.0 + 0.02 + 0.785 + 0.3825, -0.555);
  EXPECT_GT(line[0], 200);
  EXPECT_GT(line[2], 200);
  EXPECT_LT(inside[2], 80);
  EXPECT_GT(car[0], 150);
  EXPECT_LT(car[2], 80);
}

}  // namespace
}  // namespace auriga::tracks
