// Sign perception against the renderer: the classic detector trained on rendered frames finds
// every sign class and nothing on a sign-free road; the distance calibration's inverse holds
// on distances it did not fit; the YOLO dataset reader rejects bad labels with file:line.
#include "auriga/sim/signs.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "auriga/render/lighting.hpp"
#include "auriga/render/renderer.hpp"
#include "auriga/sim/runner.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/tracks/generator.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

struct Frame {
  cv::Mat bgr;
  std::vector<stack::LabelledBox> boxes;
};

// frames from random poses in the driving lane of the oval with signs along its right edge
std::vector<Frame> sign_frames(int n, std::uint64_t seed, const std::string& lighting, bool with_signs = true) {
  const tracks::Road road = tracks::preset("oval");
  const auto props = with_signs ? render::roadside_signs(road, 18, 0.5, 0.0) : std::vector<tracks::Prop>{};
  render::RendererConfig rc;
  rc.lighting = render::lighting_preset(lighting);
  render::Renderer r(rc, road, props);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> st(0.0, road.length_m()), lat(-0.06, 0.06), head(-0.15, 0.15);
  std::vector<Frame> out;
  const double lane = road.layout().lane_center_offset_m(road.layout().driving_lane);
  for (int i = 0; i < n; ++i) {
    const double s = st(rng);
    const Eigen::Vector2d p = road.point_at(s, lane + lat(rng));
    render::VehiclePose pose{.x_m = p.x(), .y_m = p.y(), .yaw_rad = road.centerline().heading_at(s) + head(rng)};
    Frame f;
    f.bgr = r.render(pose, static_cast<std::uint64_t>(i));
    for (const auto& b : r.truth(pose).signs) {
      stack::LabelledBox lb{.class_id = sign_class_id(b), .box = cv::Rect2f(b.box)};
      lb.ignore = b.box.height < 10 || b.truncated || b.visible_pixels < 0.6 * b.projected_pixels;
      f.boxes.push_back(lb);
    }
    out.push_back(std::move(f));
  }
  return out;
}

// why: the shipped model is what a scenario with signs runs; it must find every sign class on
// rendered roadside frames and nothing on a bare road (its full figures: docs/signs.md)
TEST(ClassicSignsRendered, ShippedModelFindsTheSignsAndNothingOnABareRoad) {
  stack::SignsConfig sc;
  sc.enabled = true;
  sc.model = (test::source_dir() / "stack" / "models" / "signs_classic.yml.gz").string();
  const auto det = stack::make_sign_detector(sc);
  ASSERT_EQ(det->class_names().size(), 12u);
  std::vector<int> found(9, 0), seen(9, 0);
  int false_pos = 0, all_found = 0, all_seen = 0;
  for (const auto& f : sign_frames(40, 77, "nominal")) {
    const auto dets = det->detect(f.bgr, 0.0);
    for (const auto& b : f.boxes) {
      if (b.ignore) continue;
      ++seen[static_cast<std::size_t>(b.class_id)];
      ++all_seen;
      for (const auto& d : dets)
        if (d.class_id == b.class_id && (d.box & b.box).area() / (d.box | b.box).area() > 0.5f) {
          ++found[static_cast<std::size_t>(b.class_id)];
          ++all_found;
          break;
        }
    }
    for (const auto& d : dets) {
      bool on_sign = false;
      for (const auto& b : f.boxes) on_sign |= (d.box & b.box).area() > 0;
      false_pos += !on_sign;
    }
  }
  // every class present is found at least once; overall recall as measured by eval signs (0.78-0.97)
  for (int c = 0; c < 9; ++c) {
    if (seen[static_cast<std::size_t>(c)] == 0) continue;
    EXPECT_GT(found[static_cast<std::size_t>(c)], 0) << stack::sign_class_names()[static_cast<std::size_t>(c)];
  }
  EXPECT_GE(all_found, 0.7 * all_seen) << all_found << " of " << all_seen;
  EXPECT_EQ(false_pos, 0);
  int bare_fp = 0;
  for (const auto& f : sign_frames(20, 5, "nominal", false)) bare_fp += static_cast<int>(det->detect(f.bgr, 0.0).size());
  EXPECT_EQ(bare_fp, 0);
}

TEST(SignDistanceCalibration, InverseHoldsOnDistancesItDidNotFit) {
  render::RendererConfig rc;
  SignDistanceCalibrationOptions o;
  o.step_m = 0.1;
  o.laterals_m = {-0.2, 0.0};
  const SignDistanceCalibration cal = calibrate_sign_distance(rc, o);
  // the paper's target over 0.3-1.5 m: median <= 5 %, p95 <= 10 % (truth boxes: pixel rounding)
  std::vector<double> err;
  for (std::size_t i = 0; i < cal.samples.size(); ++i) {
    const auto& s = cal.samples[i];
    if (s.fit || s.distance_m < 0.3 || s.distance_m > 1.5) continue;
    err.push_back(std::abs(cal.estimate_m[i] - s.distance_m) / s.distance_m);
  }
  ASSERT_GT(err.size(), 20u);
  std::sort(err.begin(), err.end());
  EXPECT_LE(err[err.size() / 2], 0.05);
  EXPECT_LE(err[static_cast<std::size_t>(0.95 * (err.size() - 1))], 0.10);
}

TEST(YoloDataset, LabelsOutOfRangeOrBeyondTheNamesNameFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      parse_yolo_labels(text, "a.txt", 12);
    } catch (const DatasetError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(parse_yolo_labels("0 0.5 0.5 0.1 0.2\n\n11 0.1 0.1 0.05 0.05\n", "a.txt", 12).size(), 2u);
  EXPECT_NE(message("0 0.5 0.5 0.1 0.2\n3 1.5 0.5 0.1 0.1\n").find("a.txt:2:"), std::string::npos);
  EXPECT_NE(message("12 0.5 0.5 0.1 0.1\n").find("beyond the 12 names"), std::string::npos);
  EXPECT_NE(message("x 0.5 0.5 0.1 0.1\n").find("a.txt:1:"), std::string::npos);
  EXPECT_NE(message("1 0.5 0.5 0.1\n").find("four numbers"), std::string::npos);
  EXPECT_NE(message("1 0.5 0.5 0.0 0.1\n").find("> 0"), std::string::npos);
  const auto dir = test::temp_dir("yolo_dataset");
  test::write_file(dir / "data.yaml", "path: .\ntrain: images/train\nnames: {0: a, 2: c}\n");
  std::filesystem::create_directories(dir / "images" / "train");
  EXPECT_THROW(load_yolo_dataset(dir), DatasetError);
  test::write_file(dir / "data.yaml", "path: .\ntrain: images/train\nnames: [a, b]\n");
  test::write_file(dir / "images" / "train" / "x.png", "not a png");
  const YoloDataset d = load_yolo_dataset(dir);
  ASSERT_EQ(d.splits.at("train").size(), 1u);
  EXPECT_EQ(d.splits.at("train")[0].label.lexically_normal(), (dir / "labels" / "train" / "x.txt").lexically_normal());
  ClassicTrainOptions o;
  try {
    train_classic_signs(d, o);
    ADD_FAILURE() << "an undecodable image must be an error";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos);
  }
}

// why: yaml-cpp's conversions (as<int>, as<std::string>) threw YAML::TypedBadConversion out of
// the reader on a count that is not a number or a name that is a list (found by fuzzing:
// `nc: 3@`), and a repeated key was taken silently: each is a DatasetError naming the place
TEST(YoloDataset, DataYamlOfTheWrongShapeIsADatasetErrorNamingThePlaceAndKey) {
  const auto dir = test::temp_dir("yolo_dataset_shapes");
  std::filesystem::create_directories(dir / "images" / "train");
  auto message = [&](const std::string& yaml) {
    test::write_file(dir / "data.yaml", yaml);
    try {
      load_yolo_dataset(dir);
    } catch (const DatasetError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string f = (dir / "data.yaml").string();
  EXPECT_EQ(message("train: images/train\nnc: 3@\nnames: [a, b, c]\n"),
            f + ":2:5: nc: expected the number of classes, got '3@'");
  EXPECT_EQ(message("train: images/train\nnames: [a, [b]]\n"), f + ":2:12: names[1]: expected a class name");
  EXPECT_EQ(message("train: images/train\nnames: {0: a, x: b}\n"),
            f + ":2:15: names: expected integer class ids as keys, got 'x'");
  EXPECT_EQ(message("train: {a: b}\nnames: [a]\n"), f + ":1:8: train: expected a folder of images or a list of them");
  EXPECT_EQ(message("train: images/train\nnames: [a]\nnames: [b]\n"),
            f + ":3:1: names: duplicate key (first at " + f + ":2:1)");
  EXPECT_EQ(message("train: images/train\nnames: [a, b]\nnc: 2\n"), "no error");
}

}  // namespace
}  // namespace auriga::sim

namespace auriga::sim {
namespace {

// why: the closed loop is where a sign must be seen in time: each sign passed is observed at
// least once between 1.5 m and 0.3 m before it (measured: 7 of 7, docs/signs.md)
TEST(SignsClosedLoop, SignsCourseSeesTheSignsItPasses) {
  const auto file = test::source_dir() / "scenarios" / "signs_course.yaml";
  Runner r(load_scenario(file), file.parent_path());
  r.run_to_end();
  const Metrics m = r.metrics();
  ASSERT_TRUE(m.signs.enabled);
  EXPECT_GE(m.signs.events, 5);
  EXPECT_GE(m.signs.recall, 0.8);
  EXPECT_LE(m.signs.first_error_median_rel, 0.10);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.lane_departures, 0);
}

}  // namespace
}  // namespace auriga::sim
