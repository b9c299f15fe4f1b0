// Road YAML round trip and strict loading, centerline CSV, map PNG, atomic writes.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"
#include "test_support.hpp"

namespace auriga::tracks {
namespace {

std::string load_error(const std::string& yaml) {
  try {
    road_from_yaml(yaml, "bad.yaml");
  } catch (const RoadFileError& e) {
    return e.what();
  }
  return "";
}

const char* kValid = R"(name: "t"
closed: false
start: {x_m: 1, y_m: 2, heading_rad: 0.5}
layout:
  lane_count: 2
  lane_width_m: 0.35
segments:
  - {kind: line, length_m: 1.5}
  - {kind: clothoid, length_m: 0.3, curvature_start_1pm: 0, curvature_end_1pm: 1}
  - {kind: arc, length_m: 0.7, curvature_1pm: 1}
)";

TEST(RoadYaml, RoundTripIsExact) {
  std::vector<Road> roads;
  for (const auto& n : preset_names()) roads.push_back(preset(n));
  roads.push_back(generate(GeneratorConfig{}, 3));
  GeneratorConfig hw;
  hw.layout = LaneLayout::highway(3);
  hw.layout.driving_lane = 1;
  hw.min_radius_m = 0.8;
  roads.push_back(generate(hw, 11));
  roads.push_back(Road(Centerline(Pose2{Eigen::Vector2d(0.1, 1.0 / 3.0), -2.0}, {Segment::line(0.1)}, false),
                       LaneLayout{}, "name with: \"quotes\""));
  for (const Road& r : roads) {
    const std::string text = road_to_yaml(r);
    const Road back = road_from_yaml(text);
    EXPECT_EQ(back, r) << text;
    EXPECT_EQ(road_to_yaml(back), text);
  }
  const auto dir = test::temp_dir("yaml");
  save_road(roads[3], dir / "road.yaml");
  EXPECT_EQ(load_road(dir / "road.yaml"), roads[3]);
}

TEST(RoadYaml, ValidFileLoads) {
  const Road r = road_from_yaml(kValid, "ok.yaml");
  EXPECT_EQ(r.name(), "t");
  EXPECT_EQ(r.centerline().segments().size(), 3u);
  EXPECT_DOUBLE_EQ(r.length_m(), 2.5);
  EXPECT_EQ(r.layout().resolved_markings(), LaneLayout::bfmc().markings);
}

TEST(RoadYaml, ErrorsGiveFileLineColumnAndKeyPath) {
  std::string y = kValid;
  // a wrong value, on line 8 (1-based), column 31 where the value starts
  y.replace(y.find("length_m: 1.5"), 13, "length_m: abc");
  EXPECT_EQ(load_error(y), "bad.yaml:8:28: segments[0].length_m: expected a finite number, got 'abc'");
  y = kValid;
  y.replace(y.find("lane_width_m: 0.35"), 18, "lane_widht_m: 0.35");
  EXPECT_EQ(load_error(y).rfind("bad.yaml:6:3: layout.lane_widht_m: unknown key", 0), 0u) << load_error(y);
  y = kValid;
  y.replace(y.find("lane_width_m: 0.35"), 18, "lane_width_m: -0.1");
  EXPECT_EQ(load_error(y), "bad.yaml:6:17: layout.lane_width_m: expected in (0, 5], got -0.1");
  y = kValid;
  y.replace(y.find("kind: arc"), 9, "kind: spiral");
  EXPECT_EQ(load_error(y), "bad.yaml:10:12: segments[2].kind: expected line, arc or clothoid, got 'spiral'");
  y = kValid;
  y.replace(y.find(", heading_rad: 0.5"), 18, "");
  EXPECT_EQ(load_error(y), "bad.yaml:3:8: start.heading_rad: missing key");
  y = kValid;
  y.replace(y.find("length_m: 1.5"), 13, "length_m: 1.5, curvature_1pm: 2");
  EXPECT_NE(load_error(y).find("segments[0].curvature_1pm: unknown key"), std::string::npos) << load_error(y);
  y = kValid;
  y.replace(y.find("closed: false"), 13, "closed: true");
  EXPECT_NE(load_error(y).find("bad.yaml:8:3: segments: expected a closed loop"), std::string::npos) << load_error(y);
  EXPECT_NE(load_error("name: [unclosed").find("bad.yaml:"), std::string::npos);
  EXPECT_NE(load_error("").find("bad.yaml:1:1"), std::string::npos);
  EXPECT_THROW(load_road("/nonexistent/road.yaml"), RoadFileError);
}

TEST(RoadYaml, DuplicateKeyIsAnErrorNamingBothPositions) {
  std::string y = kValid;
  y.replace(y.find("closed: false"), 13, "closed: false\nname: other");
  EXPECT_EQ(load_error(y), "bad.yaml:3:1: name: duplicate key (first at bad.yaml:1:1)") << y;
  y = kValid;
  y.replace(y.find("lane_width_m: 0.35"), 18, "lane_width_m: 0.35\n  lane_width_m: 0.4");
  EXPECT_EQ(load_error(y).rfind("bad.yaml:7:3: layout.lane_width_m: duplicate key (first at bad.yaml:6:3)", 0), 0u)
      << load_error(y);
}

TEST(CenterlineCsv, RowsEveryStepAndAtSegmentEnds) {
  const Road road = preset("oval");
  const auto dir = test::temp_dir("csv");
  write_centerline_csv(road, dir / "c.csv", 0.1);
  std::istringstream in(test::read_file(dir / "c.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "station_m,x_m,y_m,heading_rad,curvature_1pm");
  int rows = 0;
  double last_s = -1, s = 0, x = 0, y = 0, h = 0, k = 0;
  char c;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    row >> s >> c >> x >> c >> y >> c >> h >> c >> k;
    ASSERT_TRUE(row) << line;
    EXPECT_GT(s, last_s);
    EXPECT_NEAR(x, road.centerline().position_at(s).x(), 2e-9);
    EXPECT_NEAR(k, road.centerline().curvature_at(s), 1e-8 + (s == road.length_m() ? 1.0 : 0.0));
    last_s = s;
    ++rows;
  }
  EXPECT_NEAR(last_s, road.length_m(), 1e-8);
  EXPECT_GE(rows, static_cast<int>(road.length_m() / 0.1));
  EXPECT_THROW(write_centerline_csv(road, dir / "c.csv", 0.0), std::invalid_argument);
}

TEST(MapPng, TrueScaleImageWithRoadAndMarkings) {
  const Road road = preset("paper_fig8");
  const auto dir = test::temp_dir("png");
  MapOptions opt;
  opt.trajectory = {road.lane_pose_at(0).position_m, road.lane_pose_at(3).position_m};
  opt.title = "paper_fig8";
  write_map_png(road, dir / "map.png", opt);
  const cv::Mat img = cv::imread((dir / "map.png").string());
  ASSERT_FALSE(img.empty());
  // extent of the road's painted width plus the borders, at 200 px/m
  const double hw = road.layout().half_width_m();
  double xmin = 1e9, xmax = -1e9;
  for (const auto& p : road.sample_offset(hw, 0, road.length_m())) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  for (const auto& p : road.sample_offset(-hw, 0, road.length_m())) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  EXPECT_NEAR(img.cols, (xmax - xmin + 1.0) * 200.0, 2.0);
  double ymax = -1e9;
  for (double d : {-hw, hw}) {
    for (const auto& p : road.sample_offset(d, 0, road.length_m())) ymax = std::max(ymax, p.y());
  }
  // world to pixel: 0.5 m border on the left and top
  auto at = [&](double x, double y) {
    return img.at<cv::Vec3b>(static_cast<int>((ymax + 0.5 - y) * 200.0), static_cast<int>((x - xmin + 0.5) * 200.0));
  };
  auto white = [](const cv::Vec3b& v) { return v[0] > 200 && v[1] > 200 && v[2] > 200; };
  auto dark = [](const cv::Vec3b& v) { return v[0] < 70 && v[1] < 70 && v[2] < 70; };
  // the first straight runs east from the origin: station = x there
  // right edge marking: 2 cm = 4 px wide, centred 0.37 m right of the road centre
  int edge_px = 0;
  for (double y = -0.45; y < -0.30; y += 0.005) edge_px += white(at(4.0, y));
  EXPECT_NEAR(edge_px, 4, 1) << "2 cm at 200 px/m";
  EXPECT_TRUE(white(at(4.0, -0.37)));
  EXPECT_TRUE(dark(at(4.0, -0.185)));  // the driving lane
  EXPECT_TRUE(dark(at(4.0, 0.185)));
  const cv::Vec3b ground = at(4.0, 1.0), road_px = at(4.0, 0.1);
  EXPECT_GT(ground[1], road_px[1] + 50);
  // the dashed centre line: 4.5 cm dashes every 9 cm from station 0
  for (int k = 20; k < 40; ++k) {
    EXPECT_TRUE(white(at(0.0225 + 0.09 * k, 0.0))) << "dash " << k;
    EXPECT_TRUE(dark(at(0.0675 + 0.09 * k, 0.0))) << "gap " << k;
  }
  MapOptions bad;
  bad.pixels_per_m = 0;
  EXPECT_THROW(write_map_png(road, dir / "x.png", bad), std::invalid_argument);
}

TEST(WriteFileAtomic, ReplacesContentAndLeavesNoTemporaryFiles) {
  const auto dir = test::temp_dir("atomic");
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  EXPECT_EQ(test::read_file(dir / "a.txt"), "second");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(write_file_atomic(dir / "missing" / "a.txt", "x"), std::runtime_error);
}

}  // namespace
}  // namespace auriga::tracks
