// The sign dataset generator: determinism, the label files against the renderer's truth, the
// augmentation's ranges, the layout and data.yaml, bad input (library and command line).
#include "auriga/sim/dataset_signs.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/archive.hpp"
#include "auriga/sim/sign_truth.hpp"
#include "auriga/sim/yolo_dataset.hpp"
#include "auriga/stack/signs.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_on(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::stringstream ss(s);
  while (std::getline(ss, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// manifest rows as maps column -> value
std::vector<std::map<std::string, std::string>> manifest(const fs::path& dir) {
  const auto lines = lines_of(test::read_file(dir / "manifest.csv"));
  std::vector<std::map<std::string, std::string>> rows;
  const auto head = split_on(lines.at(0), ',');
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto cells = split_on(lines[i], ',');
    EXPECT_EQ(cells.size(), head.size()) << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < head.size() && k < cells.size(); ++k) row[head[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

// every file below dir, relative path -> bytes
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = test::read_file(e.path());
  return files;
}

// a small, fast recipe: 320 px images, a few images per world
DatasetRecipe small_recipe() {
  DatasetRecipe r;
  r.rendered.images_per_world = 4;
  return r;
}

DatasetOptions small_options(const fs::path& out, int images) {
  DatasetOptions o;
  o.out = out;
  o.images = images;
  o.seed = 7;
  o.imgsz = 320;
  return o;
}

// Same options and seed: the same bytes in every file (data.yaml's absolute path aside),
// whatever the number of worker threads; another seed gives other images.
TEST(DatasetSigns, SameSeedGivesTheSameBytes) {
  const fs::path dir = test::temp_dir("dataset_determinism");
  const DatasetRecipe r = small_recipe();
  DatasetOptions a = small_options(dir / "a", 12);
  DatasetOptions b = small_options(dir / "b", 12);
  b.jobs = 2;
  DatasetOptions c = small_options(dir / "c", 12);
  c.seed = 8;
  generate_sign_dataset(a, r);
  generate_sign_dataset(b, r);
  generate_sign_dataset(c, r);
  auto ta = tree(a.out), tb = tree(b.out), tc = tree(c.out);
  ASSERT_EQ(ta.size(), 2u * 12 + 3);  // images, labels, manifest, recipe, data.yaml
  ASSERT_EQ(ta.size(), tb.size());
  for (auto& [name, bytes] : ta) {
    ASSERT_TRUE(tb.count(name)) << name;
    if (name == "data.yaml") {
      EXPECT_NE(bytes.find("path: " + fs::absolute(a.out).lexically_normal().string() + "\n"), std::string::npos);
      continue;
    }
    EXPECT_TRUE(bytes == tb[name]) << name << " differs between two runs of the same seed";
  }
  int differ = 0;
  for (auto& [name, bytes] : ta)
    if (name.rfind("images/", 0) == 0 && tc.count(name) && tc[name] != bytes) ++differ;
  EXPECT_GT(differ, 0) << "another seed should give other images";
}

// Layout: images and labels per split with matching names, the split shares, data.yaml's
// names from the class table.
TEST(DatasetSigns, WritesTheUltralyticsLayout) {
  const fs::path dir = test::temp_dir("dataset_layout");
  DatasetOptions o = small_options(dir / "out", 20);
  o.split = {0.5, 0.25, 0.25};
  const DatasetSummary s = generate_sign_dataset(o, small_recipe());
  EXPECT_EQ(s.images, 20);
  EXPECT_EQ(s.augmented, 10);
  EXPECT_EQ(s.rendered, 10);
  EXPECT_EQ(s.per_split[0], 10);
  EXPECT_EQ(s.per_split[1], 5);
  EXPECT_EQ(s.per_split[2], 5);
  for (const char* split : {"train", "val", "test"}) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(o.out / "images" / split)) {
      ++n;
      EXPECT_EQ(e.path().extension(), ".png");
      EXPECT_TRUE(fs::exists(o.out / "labels" / split / (e.path().stem().string() + ".txt"))) << e.path();
      const cv::Mat img = cv::imread(e.path().string());
      EXPECT_EQ(img.size(), cv::Size(320, 240));
    }
    EXPECT_EQ(n, std::string(split) == "train" ? 10 : 5);
  }
  const std::string yaml = test::read_file(o.out / "data.yaml");
  // the first line is the command that makes it again: the split and the (non-default) recipe,
  // as this folder's copy, are in it
  EXPECT_EQ(yaml.substr(0, yaml.find('\n')),
            "# AurigaSim traffic-sign dataset (aurigasim dataset signs --images 20 --seed " + std::to_string(o.seed) +
                " --augment paper --imgsz 320 --split 0.5,0.25,0.25 --recipe " +
                (fs::absolute(o.out) / "recipe.yaml").lexically_normal().string() + ")");
  EXPECT_NE(yaml.find("train: images/train\nval: images/val\ntest: images/test\n"), std::string::npos);
  EXPECT_NE(yaml.find("nc: 12\n"), std::string::npos);
  const auto& names = stack::sign_class_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    EXPECT_NE(yaml.find("  " + std::to_string(i) + ": " + std::string(names[i]) + "\n"), std::string::npos) << names[i];
  // the written recipe loads back to the same recipe
  EXPECT_EQ(recipe_yaml(load_recipe((o.out / "recipe.yaml").string())), recipe_yaml(small_recipe()));
  // labels: class id and four numbers in [0, 1]
  int boxes = 0;
  for (const auto& e : fs::recursive_directory_iterator(o.out / "labels")) {
    if (!e.is_regular_file()) continue;
    for (const auto& line : lines_of(test::read_file(e.path()))) {
      const auto f = split_on(line, ' ');
      ASSERT_EQ(f.size(), 5u) << line;
      const int cls = std::stoi(f[0]);
      EXPECT_GE(cls, 0);
      EXPECT_LT(cls, 12);
      for (int k = 1; k < 5; ++k) {
        EXPECT_GE(std::stod(f[k]), 0.0) << line;
        EXPECT_LE(std::stod(f[k]), 1.0) << line;
      }
      ++boxes;
    }
  }
  EXPECT_EQ(boxes, s.labelled);
  EXPECT_GT(boxes, 10);
  // the project's own YOLO reader (the sign trainer's and the evaluation's input) takes it
  const YoloDataset d = load_yolo_dataset(o.out);
  ASSERT_EQ(d.names.size(), 12u);
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(d.names[i], names[i]);
  int read = 0;
  for (const char* split : {"train", "val", "test"}) {
    EXPECT_EQ(d.splits.at(split).size(), std::string(split) == "train" ? 10u : 5u) << split;
    for (const YoloItem& item : d.splits.at(split)) read += static_cast<int>(read_yolo_labels(item.label, 12).size());
  }
  EXPECT_EQ(read, s.labelled);
}

// Label round trip: every labelled box of a rendered image, read back from its label file,
// lands on the truth object ids of a sign or light (and the manifest's flags explain every
// visible face that has no label).
// rendered.turned_away_p: props facing away show their backs, which are not labelled (a light's
// housing without its lamps, a sign's plate): with every prop turned, the rendered images hold
// far fewer labelled boxes than with none, and as many props (unlabelled boxes are not written).
TEST(DatasetSigns, TurnedAwayPropsAreSeenButNotLabelled) {
  const fs::path dir = test::temp_dir("dataset_turned_away");
  auto labelled = [&](const char* name, double p) {
    DatasetOptions o = small_options(dir / name, 32);
    o.augment = false;
    DatasetRecipe r = small_recipe();
    r.rendered.turned_away_p = p;
    generate_sign_dataset(o, r);
    int n = 0;
    for (const auto& row : manifest(o.out)) n += row.at("class") != "-1" && row.at("labelled") == "1";
    return n;
  };
  const int facing = labelled("facing", 0.0), turned = labelled("turned", 1.0);
  EXPECT_GT(facing, 16);
  EXPECT_LT(turned, facing / 3) << facing << " labelled facing the traffic, " << turned << " turned away";
}

// A 24-image rendered set of small_recipe() (no parked obstacle box, no augmentation) with the
// recipe changed by `tweak`: its frames by index, and its manifest.
struct RenderedSet {
  std::map<int, cv::Mat> frames;
  std::vector<std::map<std::string, std::string>> rows;

  int labelled() const {
    int n = 0;
    for (const auto& row : rows) n += row.at("class") != "-1" && row.at("labelled") == "1";
    return n;
  }
  std::set<std::string> poses() const {  // one per image (the manifest has a row per box)
    std::set<std::string> out;
    for (const auto& row : rows) out.insert(row.at("image") + " " + row.at("x_m") + "," + row.at("y_m") + "," + row.at("yaw_deg"));
    return out;
  }
};

RenderedSet render_set(const fs::path& out, const std::function<void(RenderedRecipe&)>& tweak) {
  RenderedSet set;
  DatasetOptions o = small_options(out, 24);
  o.augment = false;
  std::mutex m;
  o.on_rendered = [&](int i, const cv::Mat& frame, const cv::Mat&) {
    std::lock_guard<std::mutex> lock(m);
    set.frames[i] = frame.clone();
  };
  DatasetRecipe r = small_recipe();
  r.rendered.obstacle_p = 0.0;
  tweak(r.rendered);
  generate_sign_dataset(o, r);
  set.rows = manifest(o.out);
  return set;
}

// pixels whose grey level differs by more than 40 between two frames (an object's worth, not noise)
cv::Mat moved_pixels(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff, grey;
  cv::absdiff(a, b, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  return grey > 40;
}

// frames of `a` in which more than `min_pixels` moved against the same frame of `b`
int frames_changed(const RenderedSet& a, const RenderedSet& b, int min_pixels) {
  int n = 0;
  for (const auto& [i, f] : a.frames) n += cv::countNonZero(moved_pixels(f, b.frames.at(i))) > min_pixels;
  return n;
}

// rendered.pedestrians_per_world: dolls in bright clothes beside and on the road are drawn (the
// frames change where they stand) and never labelled (they only hide signs); the props and
// camera poses stay those of the same seed without them
TEST(DatasetSigns, PedestrianDollsAreDrawnAndNotLabelled) {
  const fs::path dir = test::temp_dir("dataset_pedestrians");
  const RenderedSet plain = render_set(dir / "plain", [](RenderedRecipe&) {});
  const RenderedSet dolls = render_set(dir / "dolls", [](RenderedRecipe& r) { r.pedestrians_per_world = 12; });
  ASSERT_EQ(plain.frames.size(), 24u);
  ASSERT_EQ(dolls.frames.size(), 24u);
  EXPECT_GE(frames_changed(plain, dolls, 30), 6) << "of 24 frames show a doll";
  EXPECT_LE(dolls.labelled(), plain.labelled()) << "dolls only hide signs; they are not labelled";
  EXPECT_GT(dolls.labelled(), plain.labelled() / 2);
}

// rendered.parked_boxes_per_world: boxes, half of them in a sign's colour, beside the road and in
// the other lane, are drawn (the frames change where they stand) and never labelled
TEST(DatasetSigns, ParkedBoxesAreDrawnAndNotLabelled) {
  const fs::path dir = test::temp_dir("dataset_parked_boxes");
  const RenderedSet plain = render_set(dir / "plain", [](RenderedRecipe&) {});
  const RenderedSet boxed = render_set(dir / "boxes", [](RenderedRecipe& r) { r.parked_boxes_per_world = 30; });
  ASSERT_EQ(boxed.frames.size(), 24u);
  EXPECT_GE(frames_changed(plain, boxed, 30), 12) << "of 24 frames show a box";
  EXPECT_LE(boxed.labelled(), plain.labelled()) << "boxes only hide signs; they are not labelled";
  EXPECT_GT(boxed.labelled(), plain.labelled() / 2);
}

// rendered.near_pedestrian_p: a doll stands close before the camera, from mid-view to past the
// frame's edge, so that many frames show a doll cut by the left or right border (the crosswalk's
// doll after it has crossed); the poses and labels of the signs stay those of the same seed
TEST(DatasetSigns, NearDollsStandAtTheEdgeOfTheView) {
  const fs::path dir = test::temp_dir("dataset_near_dolls");
  auto make = [&](const char* name, double near_p, double lamp_p) {
    return render_set(dir / name, [&](RenderedRecipe& r) {
      r.pedestrians_per_world = 1;
      r.near_pedestrian_p = near_p;
      r.lamp_coloured_shirt_p = lamp_p;
    });
  };
  const RenderedSet far = make("far", 0.0, 0.0), near = make("near", 1.0, 0.0);
  ASSERT_EQ(far.frames.size(), 24u);
  ASSERT_EQ(near.frames.size(), 24u);
  int changed = 0, at_edge = 0;
  for (const auto& [i, f] : far.frames) {
    const cv::Mat moved = moved_pixels(f, near.frames.at(i));
    if (cv::countNonZero(moved) < 60) continue;  // the doll moved off a blank part of the view
    ++changed;
    const int w = moved.cols;
    at_edge += cv::countNonZero(moved.col(0)) + cv::countNonZero(moved.col(w - 1)) > 3;
  }
  EXPECT_GE(changed, 20) << "of 24 frames show the near doll";
  EXPECT_GE(at_edge, 6) << "of " << changed << " frames show the doll cut by the frame's edge";
  EXPECT_LE(at_edge, changed - 4) << "some near dolls stand wholly in view";
  // the camera poses are drawn before the doll: the same
  EXPECT_FALSE(far.poses().empty());
  EXPECT_EQ(far.poses(), near.poses());

  // rendered.lamp_coloured_shirt_p: the near dolls in red, amber or green shirts: many more
  // strongly saturated pixels than in the random clothes of the same frames
  const RenderedSet lamp = make("lamp", 1.0, 1.0);
  auto saturated = [](const RenderedSet& set) {
    long n = 0;
    for (const auto& [i, f] : set.frames) {
      cv::Mat hsv;
      cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);
      cv::Mat m;
      cv::inRange(hsv, cv::Scalar(0, 170, 100), cv::Scalar(180, 255, 255), m);
      n += cv::countNonZero(m);
    }
    return n;
  };
  const long n_random = saturated(near), n_lamp = saturated(lamp);
  EXPECT_GT(n_lamp, 2 * n_random) << n_lamp << " saturated pixels with lamp-coloured shirts, " << n_random << " without";

  DatasetRecipe bad = small_recipe();
  bad.rendered.near_pedestrian_p = 0.5;
  try {
    validate(bad);
    FAIL() << "near_pedestrian_p without dolls was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pedestrians_per_world"), std::string::npos) << e.what();
  }
}

TEST(DatasetSigns, LabelBoxesLandOnTheRenderedSigns) {
  const fs::path dir = test::temp_dir("dataset_round_trip");
  DatasetOptions o = small_options(dir / "out", 24);
  o.augment = false;
  std::map<int, cv::Mat> ids;
  std::mutex m;
  o.on_rendered = [&](int i, const cv::Mat&, const cv::Mat& object_ids) {
    std::lock_guard<std::mutex> lock(m);
    ids[i] = object_ids.clone();
  };
  DatasetRecipe r = small_recipe();
  r.rendered.obstacle_p = 1.0;  // occluders too
  generate_sign_dataset(o, r);
  ASSERT_EQ(ids.size(), 24u);
  int checked = 0, lights = 0;
  std::map<std::string, int> labelled_rows;  // image -> labelled boxes in the manifest
  for (const auto& row : manifest(o.out)) {
    if (row.at("class") != "-1" && row.at("labelled") == "1") ++labelled_rows[row.at("image")];
    if (row.at("class") == "-1") continue;
    const int cls = std::stoi(row.at("class"));
    const int w = std::stoi(row.at("x1")) - std::stoi(row.at("x0")), h = std::stoi(row.at("y1")) - std::stoi(row.at("y0"));
    EXPECT_EQ(row.at("small") == "1", std::min(w, h) < r.labels.min_box_px);
    EXPECT_EQ(row.at("labelled") == "1", row.at("small") == "0" && row.at("occluded") == "0");
    EXPECT_GE(std::stod(row.at("distance_m")), 0.05);
    (void)cls;
  }
  for (const auto& [i, id] : ids) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", i);
    fs::path label;
    for (const char* split : {"train", "val", "test"})
      if (fs::exists(o.out / "labels" / split / (std::string(name) + ".txt"))) label = o.out / "labels" / split / (std::string(name) + ".txt");
    ASSERT_FALSE(label.empty()) << name;
    const auto lines = lines_of(test::read_file(label));
    const std::string image = "images/" + label.parent_path().filename().string() + "/" + name + ".png";
    EXPECT_EQ(static_cast<int>(lines.size()), labelled_rows[image]) << image;
    for (const auto& line : lines) {
      const auto f = split_on(line, ' ');
      const int cls = std::stoi(f[0]);
      const double cx = std::stod(f[1]) * id.cols, cy = std::stod(f[2]) * id.rows;
      const double bw = std::stod(f[3]) * id.cols, bh = std::stod(f[4]) * id.rows;
      const cv::Rect box(static_cast<int>(std::lround(cx - bw / 2)), static_cast<int>(std::lround(cy - bh / 2)),
                         static_cast<int>(std::lround(bw)), static_cast<int>(std::lround(bh)));
      ASSERT_EQ(box & cv::Rect(0, 0, id.cols, id.rows), box) << line;
      // the most common prop id in the box covers much of it (an octagon 83 %, a disc 79 %,
      // a diamond 50 %, a housing ~100 %, less what hides it); every edge row and column of
      // the box touches it (a tight box)
      std::map<int, int> count;
      for (int v = box.y; v < box.br().y; ++v)
        for (int u = box.x; u < box.br().x; ++u) {
          const int k = id.at<std::int32_t>(v, u);
          if (k >= static_cast<int>(render::kPropIdBase)) ++count[k];
        }
      ASSERT_FALSE(count.empty()) << line;
      auto best = std::max_element(count.begin(), count.end(), [](auto& a, auto& b) { return a.second < b.second; });
      EXPECT_GT(best->second, 0.3 * box.area()) << name << ": " << line;
      const cv::Mat mine = id(box) == best->first;
      EXPECT_GT(cv::countNonZero(mine.row(0)), 0) << line;
      EXPECT_GT(cv::countNonZero(mine.row(box.height - 1)), 0) << line;
      EXPECT_GT(cv::countNonZero(mine.col(0)), 0) << line;
      EXPECT_GT(cv::countNonZero(mine.col(box.width - 1)), 0) << line;
      lights += stack::is_traffic_light(cls);
      ++checked;
    }
  }
  // enough boxes for the check to mean something (15 in this set since lights seen from
  // behind are no longer labelled)
  EXPECT_GE(checked, 12);
  EXPECT_GT(lights, 0);
}

// The class id of a truth box: a sign is its type, a light 9 + its lit lamp.
TEST(DatasetSigns, TruthBoxClassIdsFollowTheClassTable) {
  render::SignBox b;
  b.type = tracks::SignType::NoEntry;
  EXPECT_EQ(stack::sign_class_names()[static_cast<std::size_t>(sign_class_id(b))], "no_entry");
  b.kind = render::SignBox::Kind::Light;
  for (auto [state, name] : {std::pair{tracks::LightState::Red, "traffic_light_red"},
                             {tracks::LightState::Yellow, "traffic_light_yellow"},
                             {tracks::LightState::Green, "traffic_light_green"}}) {
    b.light = state;
    EXPECT_EQ(stack::sign_class_names()[static_cast<std::size_t>(sign_class_id(b))], name);
  }
}

// A recipe with every transform off except one: its parameter spans its range (to near the
// extreme) and never leaves it; the others stay at their identity.
DatasetRecipe all_off() {
  DatasetRecipe r = small_recipe();
  AugmentRecipe& a = r.augment;
  a.fraction = 1.0;
  a.objects = {3, 3};
  a.size_px = {40, 40};
  a.flip_p = 0;
  a.rotation_deg = 0;
  a.shear_deg = 0;
  a.brightness = 0;
  a.contrast = {1, 1};
  a.saturation = {1, 1};
  a.hue_deg = 0;
  a.noise_p = 0;
  a.erase_p = 0;
  return r;
}

std::vector<std::map<std::string, std::string>> augmented_boxes(const std::string& name, const DatasetRecipe& r) {
  const fs::path dir = test::temp_dir("dataset_aug_" + name);
  DatasetOptions o = small_options(dir / "out", 10);
  generate_sign_dataset(o, r);
  std::vector<std::map<std::string, std::string>> rows;
  for (auto& row : manifest(o.out)) {
    EXPECT_EQ(row.at("source"), "augmented");
    if (row.at("class") != "-1") rows.push_back(row);
  }
  EXPECT_GE(rows.size(), 20u) << name;
  return rows;
}

void expect_identity_except(const std::map<std::string, std::string>& row, const std::string& on) {
  const std::map<std::string, double> identity = {{"rotation_deg", 0}, {"shear_deg", 0}, {"brightness", 0},
                                                  {"contrast", 1},     {"saturation", 1}, {"hue_deg", 0}};
  for (const auto& [k, v] : identity)
    if (k != on) {
      EXPECT_EQ(std::stod(row.at(k)), v) << k << " should be off while testing " << on;
    }
  if (on != "flip") {
    EXPECT_EQ(row.at("flip"), "0");
  }
  if (on != "erased") {
    EXPECT_EQ(row.at("erased"), "0");
  }
  if (on != "noise_sigma") {
    EXPECT_EQ(std::stod(row.at("noise_sigma")), 0.0);
  }
}

TEST(DatasetSigns, EachAugmentationStaysInItsRange) {
  struct Case {
    std::string key;
    double lo, hi;
    std::function<void(AugmentRecipe&)> set;
  };
  const std::vector<Case> cases = {
      {"rotation_deg", -90, 90, [](AugmentRecipe& a) { a.rotation_deg = 90; }},
      {"shear_deg", -45, 45, [](AugmentRecipe& a) { a.shear_deg = 45; }},
      {"brightness", -255, 255, [](AugmentRecipe& a) { a.brightness = 255; }},
      {"contrast", 0.05, 5, [](AugmentRecipe& a) { a.contrast = {0.05, 5}; }},
      {"saturation", 0, 5, [](AugmentRecipe& a) { a.saturation = {0, 5}; }},
      {"hue_deg", -180, 180, [](AugmentRecipe& a) { a.hue_deg = 180; }},
  };
  for (const Case& c : cases) {
    DatasetRecipe r = all_off();
    c.set(r.augment);
    double lo = 1e9, hi = -1e9;
    for (const auto& row : augmented_boxes(c.key, r)) {
      const double v = std::stod(row.at(c.key));
      EXPECT_GE(v, c.lo) << c.key;
      EXPECT_LE(v, c.hi) << c.key;
      lo = std::min(lo, v), hi = std::max(hi, v);
      expect_identity_except(row, c.key);
    }
    // 30 uniform draws: the extremes are reached to within a quarter of the range
    EXPECT_LT(lo, c.lo + 0.25 * (c.hi - c.lo)) << c.key;
    EXPECT_GT(hi, c.hi - 0.25 * (c.hi - c.lo)) << c.key;
  }
}

TEST(DatasetSigns, GeometryFlipErasingAndNoiseAtTheirExtremes) {
  // no transform: the pasted box is the crop's size (40 px high)
  for (const auto& row : augmented_boxes("none", all_off())) {
    expect_identity_except(row, "");
    EXPECT_NEAR(std::stoi(row.at("y1")) - std::stoi(row.at("y0")), 40, 2) << row.at("class_name");
  }
  // a rotation of a square sign with rounded corners (radius 0.2 of its side: the artwork
  // fills 96.6 % of its square) grows its box to 2 ((s/2 - r)(cos a + sin a) + r)
  DatasetRecipe rot = all_off();
  rot.augment.rotation_deg = 45;
  int grown = 0;
  for (const auto& row : augmented_boxes("rotation_box", rot)) {
    const double a = std::abs(std::stod(row.at("rotation_deg"))) * std::numbers::pi / 180;
    const int h = std::stoi(row.at("y1")) - std::stoi(row.at("y0"));
    if (row.at("class_name") == "parking" || row.at("class_name") == "one_way") {
      EXPECT_NEAR(h, 2 * ((20.0 - 8.0) * (std::cos(a) + std::sin(a)) + 8.0), 3) << row.at("rotation_deg");
      ++grown;
    }
  }
  EXPECT_GT(grown, 0);
  // flip always on: exactly the flip-safe classes are flipped
  DatasetRecipe flip = all_off();
  flip.augment.flip_p = 1;
  for (const auto& row : augmented_boxes("flip", flip)) {
    const int cls = std::stoi(row.at("class"));
    EXPECT_EQ(row.at("flip") == "1", stack::survives_horizontal_flip(cls)) << row.at("class_name");
    expect_identity_except(row, "flip");
  }
  // erasing always on
  DatasetRecipe erase = all_off();
  erase.augment.erase_p = 1;
  for (const auto& row : augmented_boxes("erase", erase)) {
    EXPECT_EQ(row.at("erased"), "1");
    expect_identity_except(row, "erased");
  }
  // noise always on at its largest sigma
  DatasetRecipe noise = all_off();
  noise.augment.noise_p = 1;
  noise.augment.noise_sigma = {128, 128};
  for (const auto& row : augmented_boxes("noise", noise)) {
    EXPECT_EQ(std::stod(row.at("noise_sigma")), 128.0);
    expect_identity_except(row, "noise_sigma");
  }
}

// Erasing replaces a share of each erased box with noise: the same images generated without
// erasing differ from them in about that many pixels, and only there.
TEST(DatasetSigns, RandomErasingReplacesItsShareOfTheBox) {
  const fs::path dir = test::temp_dir("dataset_erase_pixels");
  DatasetRecipe with = all_off(), without = all_off();
  with.augment.erase_p = 1;
  with.augment.erase_area = {0.3, 0.3};
  with.augment.erase_noise_sigma = 30;
  DatasetOptions a = small_options(dir / "a", 4), b = small_options(dir / "b", 4);
  generate_sign_dataset(a, with);
  generate_sign_dataset(b, without);
  std::map<std::string, double> erased_area;  // image -> 0.3 x the erased boxes' areas
  std::map<std::string, std::vector<cv::Rect>> boxes;
  for (const auto& row : manifest(a.out)) {
    if (row.at("class") == "-1") continue;
    const cv::Rect r(cv::Point(std::stoi(row.at("x0")), std::stoi(row.at("y0"))),
                     cv::Point(std::stoi(row.at("x1")), std::stoi(row.at("y1"))));
    erased_area[row.at("image")] += 0.3 * r.area();
    boxes[row.at("image")].push_back(r);
  }
  ASSERT_EQ(erased_area.size(), 4u);
  for (const auto& [image, area] : erased_area) {
    const cv::Mat x = cv::imread((a.out / image).string()), y = cv::imread((b.out / image).string());
    cv::Mat diff, grey;
    cv::absdiff(x, y, diff);
    cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
    cv::Mat changed = grey > 0;
    EXPECT_GT(cv::countNonZero(changed), 0.6 * area) << image;
    EXPECT_LT(cv::countNonZero(changed), 1.1 * area) << image;
    for (const cv::Rect& r : boxes[image]) changed(r).setTo(0);
    EXPECT_EQ(cv::countNonZero(changed), 0) << image << ": pixels changed outside the erased boxes";
  }
}

// With --backgrounds and photo_background_p = 1 every augmented image is a crop of a photo
// (named in the manifest), under the pasted signs.
TEST(DatasetSigns, PhotoBackgroundsComeFromTheFolder) {
  const fs::path dir = test::temp_dir("dataset_photos");
  fs::create_directories(dir / "photos");
  cv::Mat photo(600, 800, CV_8UC3, cv::Scalar(200, 40, 190));  // magenta: no rendered frame has it
  cv::imwrite((dir / "photos" / "magenta.jpg").string(), photo);
  test::write_file(dir / "photos" / "README.txt", "not an image: ignored");
  DatasetRecipe r = all_off();
  r.augment.photo_background_p = 1;
  DatasetOptions o = small_options(dir / "out", 6);
  o.backgrounds = dir / "photos";
  generate_sign_dataset(o, r);
  std::map<std::string, std::vector<cv::Rect>> boxes;
  for (const auto& row : manifest(o.out)) {
    EXPECT_EQ(row.at("background"), "photo:magenta.jpg");
    EXPECT_EQ(row.at("track"), "");
    if (row.at("class") != "-1")
      boxes[row.at("image")].push_back(cv::Rect(cv::Point(std::stoi(row.at("x0")), std::stoi(row.at("y0"))),
                                                cv::Point(std::stoi(row.at("x1")), std::stoi(row.at("y1")))));
  }
  ASSERT_EQ(boxes.size(), 6u);
  for (const auto& [image, list] : boxes) {
    const cv::Mat img = cv::imread((o.out / image).string());
    cv::Mat mask(img.size(), CV_8U, cv::Scalar(255));
    for (const cv::Rect& b : list) mask(b).setTo(0);
    const cv::Scalar mean = cv::mean(img, mask);
    EXPECT_NEAR(mean[0], 200, 4) << image;
    EXPECT_NEAR(mean[1], 40, 4) << image;
    EXPECT_NEAR(mean[2], 190, 4) << image;
  }
}

// Bad input through the library: a non-empty folder without --force, a split that does not
// sum to 1, an unreadable background image (named), a recipe key that does not exist
// (file:line:column), a recipe range upside down.
TEST(DatasetSigns, BadInputIsRejectedNamingWhatIsWrong) {
  const fs::path dir = test::temp_dir("dataset_bad");
  DatasetOptions o = small_options(dir / "busy", 2);
  test::write_file(o.out / "notes.txt", "mine");
  try {
    generate_sign_dataset(o, small_recipe());
    FAIL() << "a non-empty --out must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  o.force = true;
  generate_sign_dataset(o, small_recipe());
  EXPECT_EQ(test::read_file(o.out / "notes.txt"), "mine") << "--force replaces the dataset, not other files";

  DatasetOptions s = small_options(dir / "split", 2);
  s.split = {0.8, 0.1, 0.2};
  EXPECT_THROW(generate_sign_dataset(s, small_recipe()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(s.out / "data.yaml"));

  DatasetOptions bg = small_options(dir / "bg", 2);
  bg.backgrounds = dir / "photos";
  test::write_file(bg.backgrounds / "broken.jpg", "not a jpeg");
  try {
    generate_sign_dataset(bg, small_recipe());
    FAIL() << "an unreadable background must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("broken.jpg"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(bg.out)) << "nothing written before the inputs are checked";

  test::write_file(dir / "bad.yaml", "augment:\n  rotation_deg: 10\n  sheer_deg: 5\n");
  try {
    load_recipe((dir / "bad.yaml").string());
    FAIL() << "an unknown key must be refused";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3:3: augment.sheer_deg: unknown key"), std::string::npos) << e.what();
  }
  test::write_file(dir / "upside.yaml", "augment:\n  contrast: [1.5, 0.5]\n");
  EXPECT_THROW(load_recipe((dir / "upside.yaml").string()), std::invalid_argument);
}

#ifdef AURIGASIM_EXE
// The command line: exit 2 with the reason on stderr for each kind of bad input.
int aurigasim(const std::string& args, const fs::path& err) {
  const std::string cmd = std::string(AURIGASIM_EXE) + " " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(DatasetSignsCli, BadInputExitsWith2) {
  const fs::path dir = test::temp_dir("dataset_cli");
  const fs::path err = dir / "err.txt";
  test::write_file(dir / "bad.yaml", "rendered:\n  images_per_wold: 5\n");
  EXPECT_EQ(aurigasim("dataset signs --out " + (dir / "a").string() + " --images 2 --recipe " + (dir / "bad.yaml").string(), err), 2);
  EXPECT_NE(test::read_file(err).find("bad.yaml:2:3: rendered.images_per_wold: unknown key"), std::string::npos)
      << test::read_file(err);
  EXPECT_EQ(aurigasim("dataset signs --out " + (dir / "b").string() + " --images 2 --split 0.5,0.3,0.3", err), 2);
  EXPECT_NE(test::read_file(err).find("must sum to 1"), std::string::npos) << test::read_file(err);
  test::write_file(dir / "busy" / "x.txt", "x");
  EXPECT_EQ(aurigasim("dataset signs --out " + (dir / "busy").string() + " --images 2", err), 2);
  EXPECT_NE(test::read_file(err).find("not empty"), std::string::npos) << test::read_file(err);
  test::write_file(dir / "photos" / "bad.png", "garbage");
  EXPECT_EQ(aurigasim("dataset signs --out " + (dir / "c").string() + " --images 2 --backgrounds " + (dir / "photos").string(), err), 2);
  EXPECT_NE(test::read_file(err).find("bad.png"), std::string::npos) << test::read_file(err);
  // the default recipe printed, then read back
  const fs::path recipe = dir / "default.yaml";
  const std::string cmd = std::string(AURIGASIM_EXE) + " dataset signs --print-recipe > " + recipe.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(recipe_yaml(load_recipe(recipe.string())), recipe_yaml(DatasetRecipe{}));
}
#endif

}  // namespace
}  // namespace auriga::sim
