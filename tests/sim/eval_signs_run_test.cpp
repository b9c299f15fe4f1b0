// The sign-evaluation harness: held-out frames with truth, detectors run on them, the outputs.
// The detectors here read the truth (a test double, never shipped): they check the harness, not
// a detector.
#include "auriga/sim/eval_signs_run.hpp"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "auriga/render/camera.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

namespace fs = std::filesystem;

// Returns the truth of the n-th frame on its n-th call (the harness runs frames in order), its
// boxes grown by `grow_px` and its distances scaled by `distance_scale`; drops every
// `miss_every`-th box (0: none).
class TruthReader : public stack::SignDetector {
 public:
  TruthReader(std::vector<SignEvalFrame> truth, double grow_px = 0, double distance_scale = 1.0, int miss_every = 0)
      : truth_(std::move(truth)), grow_(grow_px), scale_(distance_scale), miss_every_(miss_every) {
    for (auto n : stack::sign_class_names()) names_.emplace_back(n);
  }
  std::vector<stack::SignDetection> detect(const cv::Mat& frame, stack::Seconds) override {
    std::vector<stack::SignDetection> out;
    EXPECT_EQ(frame.type(), CV_8UC3);
    const SignEvalFrame& f = truth_.at(calls_++);
    for (const SignTruthBox& t : f.truth) {
      if (miss_every_ > 0 && ++boxes_ % miss_every_ == 0) continue;
      stack::SignDetection d;
      d.class_id = t.class_id;
      d.score = 0.9f;
      d.box = cv::Rect2f(static_cast<float>(t.box.x - grow_), static_cast<float>(t.box.y - grow_),
                         static_cast<float>(t.box.width + 2 * grow_), static_cast<float>(t.box.height + 2 * grow_));
      d.has_distance = true;
      d.distance_m = t.distance_m * scale_;
      out.push_back(d);
    }
    return out;
  }
  const std::vector<std::string>& class_names() const override { return names_; }
  const char* backend() const override { return "truth_reader"; }

 private:
  std::vector<SignEvalFrame> truth_;
  double grow_, scale_;
  int miss_every_;
  std::size_t calls_ = 0;
  int boxes_ = 0;
  std::vector<std::string> names_;
};

SignEvalSetup small_setup() {
  SignEvalSetup s;
  s.poses = 10;
  s.tracks = 2;
  s.lightings = {"nominal", "dim"};
  return s;
}

std::vector<SignEvalFrame> all_truth(SignEvalScenes& scenes) {
  std::vector<SignEvalFrame> t;
  for (std::size_t i = 0; i < scenes.plan().size(); ++i) t.push_back(scenes.truth(i));
  return t;
}

// every pose under every lighting; sign-free frames hold no sign; the signs looked at are seen
TEST(SignEvalScenes, PlansEveryPoseUnderEveryLightingWithSignFreeFrames) {
  const Scenario base = default_scenario();
  SignEvalScenes scenes(base, small_setup());
  const auto& plan = scenes.plan();
  ASSERT_EQ(plan.size(), 20u);
  std::set<std::size_t> poses;
  int free = 0;
  for (const auto& e : plan) {
    poses.insert(e.pose);
    free += e.sign_free;
    EXPECT_GE(e.track_seed, kSignEvalTrackSeedBase);
  }
  EXPECT_EQ(poses.size(), 10u);
  EXPECT_EQ(free, 4);  // 20 % of 10 poses, x 2 lightings
  const auto truth = all_truth(scenes);
  int with_truth = 0, signed_frames = 0;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (plan[i].sign_free) {
      EXPECT_TRUE(truth[i].truth.empty()) << "frame " << i;
      continue;
    }
    ++signed_frames;
    bool target_seen = false;
    for (const auto& t : truth[i].truth) {
      target_seen |= t.prop_id == plan[i].target_prop;
      EXPECT_GT(t.distance_m, 0.0);
      // beyond 4 m a 6 cm face is under 8 px tall: an ignore box (a 15.5 cm light housing: 10 m)
      if (!t.ignore) EXPECT_LT(t.distance_m, stack::is_traffic_light(t.class_id) ? 10.0 : 4.0) << "frame " << i;
    }
    with_truth += target_seen;
  }
  // poses are drawn until their sign is in view: nearly all frames with signs show theirs
  EXPECT_GE(with_truth, signed_frames * 7 / 8) << with_truth << " of " << signed_frames;
}

// the truth box lies where the camera projects the sign's face centre, and its distance is the
// forward distance from the camera
TEST(SignEvalScenes, TruthBoxesContainTheProjectedFaceCentre) {
  const Scenario base = default_scenario();
  SignEvalScenes scenes(base, small_setup());
  const render::CameraModel cam(renderer_config(base).camera);
  int checked = 0;
  for (std::size_t i = 0; i < scenes.plan().size(); ++i) {
    const SignEvalPose& e = scenes.plan()[i];
    const SignEvalFrame f = scenes.truth(i);
    for (const auto& t : f.truth) {
      if (t.ignore) continue;
      const auto& props = scenes.props(e.track);
      const auto it = std::find_if(props.begin(), props.end(), [&](const tracks::Prop& p) { return p.id == t.prop_id; });
      ASSERT_NE(it, props.end());
      // a sign's 6 cm face centred at its height; a light's 15.5 cm housing under its 24 cm top
      const bool light = stack::is_traffic_light(t.class_id);
      const double centre_z = light ? 0.24 - 0.155 / 2 : it->height_m, face_h = light ? 0.155 : 0.06;
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.project(Eigen::Vector3d(it->x_m, it->y_m, centre_z), e.vehicle, &px));
      EXPECT_TRUE(t.box.contains(cv::Point2d(px.x(), px.y()))) << "frame " << i << " prop " << t.prop_id;
      // the box height follows the face at its forward distance z (fy * face / z, within 35 %)
      const double z = std::sqrt(t.distance_m * t.distance_m - t.lateral_m * t.lateral_m);
      const double expect_h = cam.fy() * face_h / z;
      EXPECT_NEAR(t.box.height, expect_h, 0.35 * expect_h + 2) << "frame " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5);
}

TEST(SignEval, TruthReaderScoresPerfectlyAndWritesEveryFile) {
  const Scenario base = default_scenario();
  SignEvalScenes scenes(base, small_setup());
  TruthReader reader(all_truth(scenes));
  const auto runs = evaluate_signs(scenes, {{"truth", &reader, nullptr}});
  ASSERT_EQ(runs.size(), 1u);
  const SignMetrics m = compute_sign_metrics(runs[0].frames, scenes.setup().metrics);
  EXPECT_DOUBLE_EQ(m.map50, 1.0);
  EXPECT_DOUBLE_EQ(m.map50_95, 1.0);
  EXPECT_DOUBLE_EQ(m.fp_per_sign_free_frame, 0.0);
  EXPECT_NEAR(m.distance_all.median_rel, 0.0, 1e-12);
  EXPECT_EQ(m.sign_free_frames, 4);
  const fs::path dir = test::temp_dir("sign_eval_files");
  const auto files = write_sign_eval(runs[0], scenes.plan(), scenes.setup(), dir);
  for (const char* f : {"frames.csv", "summary.md", "summary.csv", "confusion.csv", "by_lighting.csv", "by_distance.csv",
                        "ap_by_lighting.csv", "timing.csv", "ap_by_lighting.png", "distance.png", "examples.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const std::string summary = test::read_file(dir / "summary.md");
  EXPECT_NE(summary.find("| mAP@0.5 | 1.000 |"), std::string::npos) << summary;
  const std::string frames = test::read_file(dir / "frames.csv");
  EXPECT_EQ(frames.find(",fp,"), std::string::npos);
  EXPECT_EQ(frames.find(",fn,"), std::string::npos);
}

// a degraded reader: distances 10 % long, every third box missed: recall falls by exactly
// the missed non-ignored boxes, precision stays 1, the distance error is 10 %
TEST(SignEval, DegradedReaderShowsInTheMetrics) {
  const Scenario base = default_scenario();
  SignEvalScenes scenes(base, small_setup());
  const auto truth = all_truth(scenes);
  int kept = 0, positives = 0, box = 0;
  for (const auto& f : truth)
    for (const auto& t : f.truth) {
      const bool missed = ++box % 3 == 0;
      if (t.ignore) continue;
      ++positives;
      kept += !missed;
    }
  ASSERT_GT(positives, 5);
  TruthReader reader(truth, 0, 1.1, 3);
  const auto runs = evaluate_signs(scenes, {{"degraded", &reader, nullptr}});
  const SignMetrics m = compute_sign_metrics(runs[0].frames, scenes.setup().metrics);
  EXPECT_DOUBLE_EQ(m.recall, double(kept) / positives);
  EXPECT_LT(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_NEAR(m.distance_all.median_rel, 0.1, 1e-9);
  EXPECT_LT(m.map50, 1.0);
}

// same setup, same bytes (everything but the timing)
TEST(SignEval, SameSeedGivesTheSameBytes) {
  const Scenario base = default_scenario();
  std::string first[4];
  for (int run = 0; run < 2; ++run) {
    SignEvalSetup s = small_setup();
    s.poses = 6;
    SignEvalScenes scenes(base, s);
    TruthReader reader(all_truth(scenes), 2.0);
    const auto runs = evaluate_signs(scenes, {{"truth", &reader, nullptr}});
    const fs::path dir = test::temp_dir("sign_eval_det" + std::to_string(run));
    write_sign_eval(runs[0], scenes.plan(), s, dir);
    const std::string got[4] = {test::read_file(dir / "frames.csv"), test::read_file(dir / "by_distance.csv"),
                                test::read_file(dir / "confusion.csv"), test::read_file(dir / "examples.png")};
    for (int k = 0; k < 4; ++k) {
      if (run == 0) first[k] = got[k];
      else EXPECT_EQ(got[k], first[k]) << k;
    }
  }
  EXPECT_GT(first[0].size(), 200u);
}

TEST(SignEval, ComparisonWritesFig10b) {
  const Scenario base = default_scenario();
  SignEvalScenes scenes(base, small_setup());
  const auto truth = all_truth(scenes);
  TruthReader a(truth), b(truth, 0, 1.15, 4);
  const auto runs = evaluate_signs(scenes, {{"plain", &a, nullptr}, {"augmented", &b, nullptr}});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].frames.size(), runs[1].frames.size());
  const fs::path dir = test::temp_dir("sign_eval_fig10b");
  write_sign_comparison(runs, scenes.setup(), dir);
  EXPECT_TRUE(fs::exists(dir / "fig10b.png"));
  const std::string pts = test::read_file(dir / "fig10b_points.csv");
  EXPECT_NE(pts.find("\nplain,nominal,"), std::string::npos);
  EXPECT_NE(pts.find("\naugmented,dim,"), std::string::npos);
  EXPECT_THROW(write_sign_comparison({runs[0]}, scenes.setup(), dir), std::invalid_argument);
}

// a run with nothing to score (no truth, no detection) still writes every chart
TEST(SignEval, RunWithoutTruthOrDetectionsStillWritesItsCharts) {
  SignEvalSetup s;
  s.lightings = {"nominal", "dim"};
  SignEvalRun run;
  run.name = "empty";
  run.backend = "none";
  std::vector<SignEvalPose> plan(2);
  for (int i = 0; i < 2; ++i) {
    SignEvalFrame f;
    f.frame = static_cast<std::uint64_t>(i);
    f.lighting = s.lightings[static_cast<std::size_t>(i)];
    f.sign_free = true;
    run.frames.push_back(f);
    run.detect_ms.push_back(1.0);
    plan[static_cast<std::size_t>(i)].frame = f.frame;
    plan[static_cast<std::size_t>(i)].lighting = f.lighting;
  }
  const fs::path dir = test::temp_dir("sign_eval_empty");
  EXPECT_NO_THROW(write_sign_eval(run, plan, s, dir));
  EXPECT_TRUE(fs::exists(dir / "ap_by_lighting.png"));
  EXPECT_TRUE(fs::exists(dir / "distance.png"));
  SignEvalRun other = run;
  other.name = "other";
  EXPECT_NO_THROW(write_sign_comparison({run, other}, s, dir));
  EXPECT_TRUE(fs::exists(dir / "fig10b.png"));
}

TEST(SignEval, ModelWithUnknownClassNamesIsRejected) {
  EXPECT_NO_THROW(map_detector_classes({"stop", "traffic_light_green"}, "m.onnx"));
  try {
    map_detector_classes({"stop", "car"}, "m.onnx");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("m.onnx: class 1 'car'"), std::string::npos) << e.what();
  }
}

TEST(SignEval, SetupValidationNamesTheField) {
  SignEvalSetup s;
  s.lightings = {"moonlight"};
  EXPECT_THROW(validate(s), std::invalid_argument);
  s = {};
  s.max_distance_m = 0.1;
  try {
    validate(s);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eval.max_distance_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace auriga::sim
