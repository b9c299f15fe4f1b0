// The sign perception pieces that need no renderer: class table, NMS, distance curves and
// files, the classic backend's proposals and trainer on drawn shapes, the pipeline's rate.
#include "auriga/stack/signs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "auriga/stack/pipeline.hpp"
#include "auriga/stack/signs_classic.hpp"
#include "test_support.hpp"

namespace auriga::stack {
namespace {

TEST(SignClasses, TableHasTwelveNamedClassesAndRoundTrips) {
  ASSERT_EQ(sign_class_names().size(), 12u);
  for (int i = 0; i < kSignClassCount; ++i) EXPECT_EQ(sign_class_id(sign_class_names()[static_cast<std::size_t>(i)]), i);
  EXPECT_EQ(sign_class_id("stop"), 0);
  EXPECT_EQ(sign_class_id("traffic_light_green"), 11);
  EXPECT_EQ(sign_class_id("bus_stop"), -1);
  EXPECT_TRUE(is_traffic_light(9));
  EXPECT_FALSE(is_traffic_light(8));
  // a mirrored STOP or one-way arrow means something else; a mirrored no-entry does not
  EXPECT_FALSE(survives_horizontal_flip(static_cast<int>(SignClass::Stop)));
  EXPECT_FALSE(survives_horizontal_flip(static_cast<int>(SignClass::OneWay)));
  EXPECT_TRUE(survives_horizontal_flip(static_cast<int>(SignClass::NoEntry)));
}

TEST(SignNms, KeepsTheBestOfOverlappingBoxesPerClassOnly) {
  std::vector<SignDetection> d(4);
  d[0] = {.class_id = 0, .score = 0.9f, .box = {10, 10, 20, 20}};
  d[1] = {.class_id = 0, .score = 0.8f, .box = {12, 11, 20, 20}};   // same sign, weaker
  d[2] = {.class_id = 1, .score = 0.7f, .box = {12, 11, 20, 20}};   // other class: kept
  d[3] = {.class_id = 0, .score = 0.3f, .box = {100, 10, 20, 20}};  // below the threshold
  const auto k = suppress_per_class(d, 0.5f, 0.45f, 10);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_FLOAT_EQ(k[0].score, 0.9f);
  EXPECT_EQ(k[1].class_id, 1);
  EXPECT_EQ(suppress_per_class(d, 0.0f, 0.45f, 1).size(), 1u);
}

// why: the BFMC course (coloured light, seed 11) stood twice at one stop line: the classic
// detector's second box on the stop sign, its white text band (41x17 px inside the sign's 41x43,
// IoU 0.40 < 0.45), read as a stop sign 1.9 m away, beyond the line
TEST(SignNms, DropsABoxLyingInsideABetterOneOfItsClass) {
  std::vector<SignDetection> d(4);
  d[0] = {.class_id = 0, .score = 0.85f, .box = {469, 77, 41, 43}};  // the sign
  d[1] = {.class_id = 0, .score = 0.62f, .box = {467, 89, 41, 17}};  // its text band: 95 % inside
  d[2] = {.class_id = 1, .score = 0.60f, .box = {470, 90, 20, 10}};  // inside too, but another class
  d[3] = {.class_id = 0, .score = 0.55f, .box = {495, 77, 41, 43}};  // beside it, overlapping 37 %
  const auto k = suppress_per_class(d, 0.5f, 0.45f, 10, 0.8f);
  ASSERT_EQ(k.size(), 3u);
  EXPECT_FLOAT_EQ(k[0].score, 0.85f);
  EXPECT_EQ(k[1].class_id, 1);
  EXPECT_FLOAT_EQ(k[2].score, 0.55f);
  // off (1, the function's default): IoU alone keeps the band
  EXPECT_EQ(suppress_per_class(d, 0.5f, 0.45f, 10).size(), 4u);
  EXPECT_EQ(suppress_per_class(d, 0.5f, 0.45f, 10, 1.0f).size(), 4u);
}

// why: bfmc_course with the YOLO model stood at an intersection for a stop sign that is not
// there: a priority sign (score 0.91, 28x31 px) with a red parked car behind it was also called a
// stop sign (0.60, 34x24 px, IoU 0.63 with the priority box, per-class NMS keeps both)
TEST(SignNms, DropsAWeakerBoxOfAnotherClassInTheSamePlace) {
  std::vector<SignDetection> d(4);
  d[0] = {.class_id = 2, .score = 0.91f, .box = {415, 82, 28, 31}};  // priority
  d[1] = {.class_id = 0, .score = 0.60f, .box = {416, 88, 34, 24}};  // "stop": the same place
  d[2] = {.class_id = 0, .score = 0.70f, .box = {440, 82, 28, 31}};  // a stop sign beside it (IoU 0.05)
  d[3] = {.class_id = 9, .score = 0.80f, .box = {300, 60, 12, 30}};  // a light elsewhere
  const auto k = suppress_per_class(d, 0.5f, 0.45f, 10, 0.8f, 0.5f);
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].class_id, 2);
  EXPECT_EQ(k[1].class_id, 9);
  EXPECT_FLOAT_EQ(k[2].score, 0.70f);
  // the better one stays whatever the order of the input
  std::reverse(d.begin(), d.end());
  EXPECT_EQ(suppress_per_class(d, 0.5f, 0.45f, 10, 0.8f, 0.5f).size(), 3u);
  // off (1, the function's default): both calls stay
  EXPECT_EQ(suppress_per_class(d, 0.5f, 0.45f, 10, 0.8f).size(), 4u);
  EXPECT_EQ(suppress_per_class(d, 0.5f, 0.45f, 10, 0.8f, 1.0f).size(), 4u);
}

TEST(SignDistance, InversionOfTheCurveGivesTheDistanceAndTheBearingTheLateral) {
  SignDistanceModel m;
  m.calibration_height_px = 480;
  m.fx = 500;
  m.cx = 320;
  for (auto& c : m.curves) c = {.a = 30.0, .b = 0.02, .c = 0.5};
  for (double z : {0.3, 0.8, 1.5, 2.4}) {
    const double h = 30.0 / (z + 0.02) + 0.5;
    EXPECT_NEAR(invert_sign_height(m.curves[0], h, m), z, 1e-9);
    // a box 0.1 m right of the axis at that depth, in a frame of half the size
    SignDetection d{.class_id = 3, .box = {0, 0, 0, 0}};
    const double u = 320 + 0.1 / z * 500;
    d.box = cv::Rect2f(static_cast<float>((u - 2) / 2), 10.0f, 2.0f, static_cast<float>(h / 2));
    estimate_distance(m, cv::Size(320, 240), d);
    ASSERT_TRUE(d.has_distance);
    EXPECT_NEAR(d.lateral_m, -0.1, 2e-3 * z);
    EXPECT_NEAR(d.distance_m, std::hypot(z, 0.1), 2e-3 * z);
  }
}

TEST(SignDistance, FileRoundTripsAndBadFilesNameTheProblem) {
  const auto dir = test::temp_dir("sign_distance");
  SignDistanceModel m;
  for (int k = 0; k < kSignClassCount; ++k) m.curves[static_cast<std::size_t>(k)] = {.a = 30.0 + k, .b = 0.01, .c = 0.2};
  save_sign_distance(m, (dir / "d.yml").string());
  const SignDistanceModel r = load_sign_distance((dir / "d.yml").string());
  EXPECT_DOUBLE_EQ(r.curves[11].a, 41.0);
  EXPECT_EQ(r.calibration_height_px, 480);
  auto message = [](const std::string& f) {
    try {
      load_sign_distance(f);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message((dir / "missing.yml").string()).find("cannot open"), std::string::npos);
  test::write_file(dir / "junk.yml", "{{{ not yaml");
  EXPECT_NE(message((dir / "junk.yml").string()).find("junk.yml"), std::string::npos);
  test::write_file(dir / "camera.yml", "%YAML:1.0\n---\nimage_width: 640\n");
  EXPECT_NE(message((dir / "camera.yml").string()).find("auriga_sign_distance"), std::string::npos);
  std::string text = test::read_file(dir / "d.yml");
  const auto at = text.find("   priority:");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find("}", at) - at + 1);  // flow or block: drop the priority entry either way
  test::write_file(dir / "partial.yml", text);
  EXPECT_NE(message((dir / "partial.yml").string()).find("priority"), std::string::npos) << message((dir / "partial.yml").string());
  // why: a document that is not a map made OpenCV assert (cv::Exception, not invalid_argument)
  // on the first key looked up (found by fuzzing)
  test::write_file(dir / "broken.yml", "%YAML:1.0\n--%");
  EXPECT_NE(message((dir / "broken.yml").string()).find("broken.yml"), std::string::npos);
  test::write_file(dir / "list.yml", "%YAML:1.0\n---\n- kind\n- auriga_sign_distance\n");
  EXPECT_NE(message((dir / "list.yml").string()).find("list.yml: expected a map"), std::string::npos)
      << message((dir / "list.yml").string());
}

// a grey noisy frame with drawn "signs": red discs and blue squares on the upper half
cv::Mat shapes_frame(std::mt19937_64& rng, std::vector<LabelledBox>& boxes) {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(110, 105, 100));
  cv::Mat noise(img.size(), CV_8UC3);
  cv::randn(noise, 0, 6);
  img += noise;
  std::uniform_int_distribution<int> x(40, 560), y(30, 250), size(16, 70), kind(0, 1);
  for (int i = 0; i < 3; ++i) {
    const int s = size(rng), cx = x(rng), cy = y(rng), k = kind(rng);
    const cv::Rect2f box(static_cast<float>(cx - s / 2), static_cast<float>(cy - s / 2), static_cast<float>(s),
                         static_cast<float>(s));
    bool overlaps = false;
    for (const auto& b : boxes) overlaps |= (b.box & box).area() > 0;
    if (overlaps) continue;
    if (k == 0)
      cv::circle(img, {cx, cy}, s / 2, cv::Scalar(30, 30, 220), cv::FILLED, cv::LINE_AA);
    else
      cv::rectangle(img, cv::Rect(cx - s / 2, cy - s / 2, s, s), cv::Scalar(200, 60, 20), cv::FILLED);
    boxes.push_back({.class_id = k, .box = box});
  }
  // distractors that are not signs: a grey box and a dark bar
  cv::rectangle(img, cv::Rect(x(rng), y(rng), 40, 20), cv::Scalar(140, 140, 140), cv::FILLED);
  return img;
}

TEST(ClassicSigns, ProposalOfAFaceOnAPoleOfItsHueIsTheFaceAlone) {
  // why: under a tinted light (the `coloured` preset) a grey pole takes the blue paint's hue; the
  // face and pole then form one region three times the sign's height, matching no sign box
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Rect face(300, 100, 30, 30);
  cv::rectangle(img, face, cv::Scalar(200, 40, 10), cv::FILLED);                     // saturated blue face
  cv::rectangle(img, cv::Rect(312, 130, 6, 90), cv::Scalar(80, 56, 50), cv::FILLED);  // bluish pole, S ~ 0.38
  const auto props = classic_sign_proposals(img, ClassicSignConfig{});
  ASSERT_FALSE(props.empty());
  const auto& p = props.front();
  EXPECT_EQ(p.channel, static_cast<int>(PaintChannel::Blue));
  EXPECT_NEAR(p.box.y, face.y, 2);
  EXPECT_NEAR(p.box.height, face.height, 3) << p.box;
  EXPECT_NEAR(p.box.width, face.width, 2) << p.box;
  EXPECT_GT(p.fill, 0.9f);
  // a tall face of its own (a narrow sign, no pole) keeps its height
  cv::Mat tall(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::rectangle(tall, cv::Rect(300, 100, 20, 50), cv::Scalar(200, 40, 10), cv::FILLED);
  const auto tp = classic_sign_proposals(tall, ClassicSignConfig{});
  ASSERT_FALSE(tp.empty());
  EXPECT_NEAR(tp.front().box.height, 50, 3);
}

TEST(ClassicSigns, ProposalsFindEachPaintRegionInTheBand) {
  std::mt19937_64 rng(3);
  std::vector<LabelledBox> boxes;
  const cv::Mat img = shapes_frame(rng, boxes);
  ClassicSignConfig c;
  const auto props = classic_sign_proposals(img, c);
  for (const auto& b : boxes) {
    bool found = false;
    for (const auto& p : props) found |= (cv::Rect2f(p.box) & b.box).area() > 0.5f * b.box.area();
    EXPECT_TRUE(found) << "no proposal on the shape at " << b.box;
  }
  // nothing but grey: no proposal; a frame of the wrong type: none, no throw
  EXPECT_TRUE(classic_sign_proposals(cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90)), c).empty());
  EXPECT_TRUE(classic_sign_proposals(cv::Mat(480, 640, CV_8UC1, cv::Scalar(90)), c).empty());
  EXPECT_TRUE(classic_sign_proposals(cv::Mat(), c).empty());
}

TEST(ClassicSigns, AFrameThatShrinksToNothingHasNoProposalsAndDoesNotThrow) {
  // found by the sign_images fuzz target: a 666 x 1 frame made cv::resize assert in detect()
  ClassicSignConfig c;
  ASSERT_LT(c.work_scale, 1.0);
  for (const cv::Size size : {cv::Size(1, 666), cv::Size(856, 1), cv::Size(1, 1), cv::Size(2, 480)}) {
    const cv::Mat red(size, CV_8UC3, cv::Scalar(0, 0, 220));
    std::vector<ClassicSignProposal> props;
    EXPECT_NO_THROW(props = classic_sign_proposals(red, c)) << size;
    EXPECT_TRUE(props.empty()) << size;
  }
}

TEST(ClassicSigns, TrainedModelTellsDiscsFromSquaresSavesAndLoads) {
  ClassicTrainConfig tc;
  tc.trees = 40;
  ClassicSignTrainer trainer({"disc", "square"}, tc);
  std::mt19937_64 rng(11);
  for (int i = 0; i < 60; ++i) {
    std::vector<LabelledBox> boxes;
    const cv::Mat img = shapes_frame(rng, boxes);
    trainer.add_image(img, boxes);
  }
  ClassicTrainReport rep;
  const ClassicSignModel m = trainer.train(&rep);
  EXPECT_GT(rep.positives, 100);
  EXPECT_EQ(rep.boxes_with_proposal, rep.positives);
  const auto dir = test::temp_dir("classic_model");
  save_classic_sign_model(m, (dir / "m.yml").string());
  SignsConfig sc;
  sc.enabled = true;
  sc.model = (dir / "m.yml").string();
  const auto det = make_sign_detector(sc);
  EXPECT_STREQ(det->backend(), "classic");
  ASSERT_EQ(det->class_names().size(), 2u);
  int right = 0, total = 0, false_pos = 0;
  std::mt19937_64 test_rng(99);
  for (int i = 0; i < 20; ++i) {
    std::vector<LabelledBox> boxes;
    const cv::Mat img = shapes_frame(test_rng, boxes);
    const auto dets = det->detect(img, 0.0);
    for (const auto& b : boxes) {
      ++total;
      for (const auto& d : dets) {
        const float iou = (d.box & b.box).area() / (d.box | b.box).area();
        if (iou > 0.5f && d.class_id == b.class_id) {
          ++right;
          break;
        }
      }
    }
    for (const auto& d : dets) {
      bool on_one = false;
      for (const auto& b : boxes) on_one |= (d.box & b.box).area() > 0;
      false_pos += !on_one;
    }
  }
  EXPECT_GE(right, total * 9 / 10) << right << " of " << total;
  EXPECT_LE(false_pos, 2);
}

// the std::invalid_argument message make_sign_detector gives for `model`, "no error" when it loads
std::string detector_error(SignsConfig sc, const std::string& model) {
  sc.model = model;
  try {
    make_sign_detector(sc);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::string("no error");
}

TEST(ClassicSigns, BadModelFilesAreClearErrors) {
  const auto dir = test::temp_dir("classic_bad");
  SignsConfig sc;
  sc.enabled = true;
  auto message = [&](const std::string& f) { return detector_error(sc, f); };
  EXPECT_NE(message((dir / "none.yml").string()).find("cannot open"), std::string::npos);
  test::write_file(dir / "garbage.yml", "\x01\x02 not a model");
  EXPECT_NE(message((dir / "garbage.yml").string()).find("garbage.yml"), std::string::npos);
  SignDistanceModel dm;
  save_sign_distance(dm, (dir / "distance.yml").string());
  EXPECT_NE(message((dir / "distance.yml").string()).find("auriga_classic_signs"), std::string::npos);
  sc.model.clear();
  EXPECT_THROW(validate(sc), std::invalid_argument);
}

// why: OpenCV asserts (cv::Exception) on nodes of the wrong kind, and the detector ran with the
// model's own proposal settings: fuzzing found a model whose correction matrix has too few
// values (cv::Exception out of the loader), a document that is a list, and one with work_scale 0
// (it loaded, then detect(), which must not throw, threw from cv::resize). All are load-time
// errors naming the file.
TEST(ClassicSigns, ModelsOpenCvCannotReadOrWithProposalsOutOfRangeAreLoadErrors) {
  const auto dir = test::temp_dir("classic_fuzzed");
  SignsConfig sc;
  sc.enabled = true;
  auto message = [&](const std::string& f) { return detector_error(sc, f); };
  test::write_file(dir / "short.yml",
                   "%YAML:1.0\n---\nkind: auriga_classic_signs\nnames: [a]\n"
                   "proposals: {roi_top: 0., roi_bottom: 0.75, work_scale: 0.5, min_box_px: 8, max_proposals: 24}\n"
                   "correction: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: f\n   data: [ 0., 0., 0. ]\n");
  const std::string shortm = message((dir / "short.yml").string());
  EXPECT_NE(shortm.find("short.yml: correction: expected a 1x4 float matrix"), std::string::npos) << shortm;
  test::write_file(dir / "list.yml", "%YAML:1.0\n---\n- kind\n");
  EXPECT_NE(message((dir / "list.yml").string()).find("list.yml"), std::string::npos);
  // a complete one-tree model (the fuzz seed) with work_scale 0
  const auto zero = test::source_dir() / "tests/fuzz/regressions/sign_classic_model/proposals_work_scale_zero_resize_assertion.yml";
  const std::string zm = message(zero.string());
  EXPECT_NE(zm.find("proposals.work_scale = 0.000000: expected 0.100000 to 1.000000"), std::string::npos) << zm;
  // and the same model with its shipped work_scale loads and detects without throwing
  std::string text = test::read_file(zero);
  text.replace(text.find("work_scale: 0."), 14, "work_scale: 0.5");
  test::write_file(dir / "ok.yml", text);
  sc.model = (dir / "ok.yml").string();
  const auto det = make_sign_detector(sc);
  EXPECT_NO_THROW(det->detect(cv::Mat(120, 160, CV_8UC3, cv::Scalar(0, 0, 200)), 0.0));
}

// why: cv::ml reads a forest without checking it and maps each split's feature through var_idx
// with no bounds check: fuzzing found a var_idx that leaves out a feature a split uses (SEGV
// inside RTrees::read) and a split on feature var_all (the table's end). Both are load errors.
TEST(ClassicSigns, ForestsWhoseSplitsOrFeatureIndexCvMlWouldReadOutOfBoundsAreLoadErrors) {
  const auto dir = test::temp_dir("classic_forest_fuzzed");
  SignsConfig sc;
  sc.enabled = true;
  auto message = [&](const std::string& f) { return detector_error(sc, f); };
  const std::string seed = test::read_file(test::source_dir() / "tests/fuzz/seeds/sign_classic_model/one_tree.yml");
  ASSERT_EQ(message((test::source_dir() / "tests/fuzz/seeds/sign_classic_model/one_tree.yml").string()), "no error");
  std::string short_idx = seed;
  const std::size_t cut = short_idx.find(",287,");
  ASSERT_NE(cut, std::string::npos);
  short_idx.erase(cut, short_idx.find(",343,") - cut);  // features 287..342 left out; the tree splits on 341
  test::write_file(dir / "var_idx.yml", short_idx);
  const std::string m1 = message((dir / "var_idx.yml").string());
  EXPECT_NE(m1.find("forest.var_idx: expected the features 0..345 in order"), std::string::npos) << m1;
  std::string far = seed;
  far.replace(far.find("var:341"), 7, "var:346");
  test::write_file(dir / "split.yml", far);
  const std::string m2 = message((dir / "split.yml").string());
  EXPECT_NE(m2.find("forest.trees: every split must be on one of the features 0..345"), std::string::npos) << m2;
  std::string cls = seed;
  cls.replace(cls.find("norm_class_idx: 0"), 17, "norm_class_idx: 40");
  test::write_file(dir / "class.yml", cls);
  const std::string m3 = message((dir / "class.yml").string());
  EXPECT_NE(m3.find("norm_class_idx 40: expected 0..12"), std::string::npos) << m3;
}

TEST(PipelineSigns, DetectorRunsAtItsRateOnFramesTheLanesAlreadyHave) {
  // a trained two-class model is enough to exercise the rate logic
  ClassicTrainConfig tc;
  tc.trees = 10;
  ClassicSignTrainer trainer({"stop", "parking"}, tc);
  std::mt19937_64 rng(5);
  std::vector<LabelledBox> boxes;
  const cv::Mat img = shapes_frame(rng, boxes);
  for (int i = 0; i < 10; ++i) trainer.add_image(img, boxes);
  const auto dir = test::temp_dir("pipeline_signs");
  save_classic_sign_model(trainer.train(), (dir / "m.yml").string());
  PipelineConfig pc;
  pc.signs.enabled = true;
  pc.signs.model = (dir / "m.yml").string();
  pc.signs.rate_hz = 10.0;
  Pipeline p(pc);
  int ran = 0;
  for (int f = 0; f < 30; ++f) ran += p.on_camera_signs(f / 30.0, img);  // 1 s of a 30 Hz camera
  EXPECT_EQ(ran, 10);
  EXPECT_EQ(p.telemetry().sign_frames, 10u);
  // observations carry SignClass ids by the model's names, stamped with the frame
  for (const auto& o : p.telemetry().signs) {
    EXPECT_TRUE(o.class_id == 0 || o.class_id == 1);
    EXPECT_DOUBLE_EQ(o.stamp_s, p.telemetry().signs_stamp_s);
  }
  PipelineConfig off;
  Pipeline q(off);
  EXPECT_FALSE(q.on_camera_signs(0.0, img));
  EXPECT_EQ(q.sign_detector(), nullptr);
}

}  // namespace
}  // namespace auriga::stack
