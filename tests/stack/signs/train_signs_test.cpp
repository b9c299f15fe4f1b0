// Training smoke test (label `train`, not in the default run): scripts/train-signs runs one epoch
// on a 20-image YOLO-format dataset and exports an ONNX model, names and sidecar that the
// yolo_onnx backend loads. Skipped where Debian's python3-torch is absent
// (scripts/install-deps --train installs it).
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/core/version.hpp>

#include "auriga/stack/signs.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace auriga::stack;

namespace {

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool have_torch() {
  return run("/usr/bin/python3 -c 'import torch, torchvision, onnx, PIL, yaml' >/dev/null 2>&1") == 0;
}

// writes the drawn-shapes smoke dataset (tests/stack/data/make_smoke_dataset.py) into ds
int make_smoke_dataset(const fs::path& ds, int images, int seed) {
  return run("/usr/bin/python3 " + (auriga::test::source_dir() / "tests/stack/data/make_smoke_dataset.py").string() +
             " " + ds.string() + " --images " + std::to_string(images) + " --seed " + std::to_string(seed));
}

// the scripts/train-signs command line on ds with the given options
std::string train_command(const fs::path& ds, const std::string& options) {
  return "/usr/bin/python3 " + (auriga::test::source_dir() / "scripts/train-signs").string() + " --data " + ds.string() +
         " " + options;
}

}  // namespace

TEST(TrainSigns, OneEpochOnTwentyImagesExportsAModelTheBackendLoads) {
  if (!have_torch()) GTEST_SKIP() << "python3-torch, python3-onnx not installed (scripts/install-deps --train)";
  const fs::path dir = auriga::test::temp_dir("train_signs_smoke");
  const fs::path ds = dir / "ds";
  const fs::path model = dir / "model" / "smoke.onnx";
  ASSERT_EQ(make_smoke_dataset(ds, 20, 3), 0);
  const std::string log = (dir / "train.log").string();
  const int rc = run(train_command(ds, "--out " + model.string() + " --epochs 1 --batch 8 > " + log + " 2>&1"));
  ASSERT_EQ(rc, 0) << auriga::test::read_file(log);
  ASSERT_TRUE(fs::exists(model));
  ASSERT_TRUE(fs::exists(dir / "model" / "smoke.yaml"));
  const std::string record = auriga::test::read_file(dir / "model" / "smoke.train.yaml");
  EXPECT_NE(record.find("epochs: 1\n"), std::string::npos) << record;
  EXPECT_NE(record.find("dataset_sha256: "), std::string::npos) << record;
  EXPECT_NE(record.find("val_map50: "), std::string::npos) << record;
  EXPECT_NE(record.find("wall_time_s: "), std::string::npos) << record;

  SignsConfig c;
  c.enabled = true;
  c.backend = SignBackend::YoloOnnx;
  c.model = model.string();
  c.score_threshold = 0.01;  // an untrained net: the decode path runs on many cells
  auto det = make_sign_detector(c);
  ASSERT_EQ(det->class_names().size(), 12u);
  EXPECT_EQ(det->class_names()[0], "stop");
  EXPECT_EQ(det->class_names()[11], "traffic_light_green");
  const auto d = det->detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 100, 110)), 0.0);
  EXPECT_LE(static_cast<int>(d.size()), c.max_detections);
  for (const auto& x : d) {
    EXPECT_GE(x.class_id, 0);
    EXPECT_LT(x.class_id, 12);
    EXPECT_GE(x.box.x, 0.0f);
    EXPECT_LE(x.box.x + x.box.width, 640.0f + 1e-3f);
  }
}

// A long run split in two (--checkpoint, --stop-after, then --resume) gives the same model, to
// the byte, as the unbroken run; a checkpoint from other settings is refused, naming them.
TEST(TrainSigns, ResumedRunGivesTheSameModelAsAnUnbrokenOne) {
  if (!have_torch()) GTEST_SKIP() << "python3-torch, python3-onnx not installed (scripts/install-deps --train)";
  const fs::path dir = auriga::test::temp_dir("train_signs_resume");
  const fs::path ds = dir / "ds";
  ASSERT_EQ(make_smoke_dataset(ds, 12, 5), 0);
  const std::string train = train_command(ds, "--epochs 2 --batch 8 --imgsz 128 --width 4 --crop 0");
  const std::string log = (dir / "train.log").string();
  ASSERT_EQ(run(train + " --out " + (dir / "a" / "m.onnx").string() + " > " + log + " 2>&1"), 0)
      << auriga::test::read_file(log);
  const std::string ck = (dir / "b" / "ck.pt").string();
  const std::string b = train + " --out " + (dir / "b" / "m.onnx").string() + " --checkpoint " + ck;
  ASSERT_EQ(run(b + " --stop-after 1 > " + log + " 2>&1"), 0) << auriga::test::read_file(log);
  EXPECT_FALSE(fs::exists(dir / "b" / "m.onnx"));  // stopped before the end: no model yet
  ASSERT_EQ(run(b + " --resume > " + log + " 2>&1"), 0) << auriga::test::read_file(log);
  EXPECT_NE(auriga::test::read_file(log).find("resumed from"), std::string::npos);
  EXPECT_EQ(auriga::test::read_file(dir / "a" / "m.onnx"), auriga::test::read_file(dir / "b" / "m.onnx"));
  EXPECT_NE(auriga::test::read_file(dir / "b" / "m.train.yaml").find("resumed: 1\n"), std::string::npos);

  EXPECT_NE(run(b + " --resume --lr 0.01 > " + log + " 2>&1"), 0);
  EXPECT_NE(auriga::test::read_file(log).find("lr differ"), std::string::npos) << auriga::test::read_file(log);
}

// --small-boost (far signs drawn more often) is deterministic and resumable like the default
// sampler, reports how many images it weights and is recorded in the sidecar.
TEST(TrainSigns, SmallBoxBoostIsDeterministicResumableAndRecorded) {
  if (!have_torch()) GTEST_SKIP() << "python3-torch, python3-onnx not installed (scripts/install-deps --train)";
  const fs::path dir = auriga::test::temp_dir("train_signs_small_boost");
  const fs::path ds = dir / "ds";
  ASSERT_EQ(make_smoke_dataset(ds, 12, 5), 0);
  // every box of the smoke set is under 1000 px: every image is weighted
  const std::string train =
      train_command(ds, "--epochs 2 --batch 8 --imgsz 128 --width 4 --crop 64x64 --small-boost 3 --small-px 1000");
  const std::string log = (dir / "train.log").string();
  ASSERT_EQ(run(train + " --out " + (dir / "a" / "m.onnx").string() + " > " + log + " 2>&1"), 0)
      << auriga::test::read_file(log);
  EXPECT_NE(auriga::test::read_file(log).find("hold a box under 1000 px, drawn 3x as often"), std::string::npos)
      << auriga::test::read_file(log);
  const std::string record = auriga::test::read_file(dir / "a" / "m.train.yaml");
  EXPECT_NE(record.find("small_boost: 3.0\n"), std::string::npos) << record;
  EXPECT_NE(record.find("small_px: 1000.0\n"), std::string::npos) << record;
  const std::string ck = (dir / "b" / "ck.pt").string();
  const std::string b = train + " --out " + (dir / "b" / "m.onnx").string() + " --checkpoint " + ck;
  ASSERT_EQ(run(b + " --stop-after 1 > " + log + " 2>&1"), 0) << auriga::test::read_file(log);
  ASSERT_EQ(run(b + " --resume > " + log + " 2>&1"), 0) << auriga::test::read_file(log);
  EXPECT_EQ(auriga::test::read_file(dir / "a" / "m.onnx"), auriga::test::read_file(dir / "b" / "m.onnx"));
  // another boost is another training: the checkpoint is refused, naming it
  EXPECT_NE(run(b + " --resume --small-boost 2 > " + log + " 2>&1"), 0);
  EXPECT_NE(auriga::test::read_file(log).find("small_boost differ"), std::string::npos) << auriga::test::read_file(log);
  EXPECT_NE(run(train + " --out " + (dir / "c" / "m.onnx").string() + " --small-boost 0.5 > " + log + " 2>&1"), 0);
  EXPECT_NE(auriga::test::read_file(log).find("--small-boost must be >= 1"), std::string::npos)
      << auriga::test::read_file(log);
}

// A data.yaml may merge datasets by listing folders (Ultralytics' form); the sidecar names the
// commands of the merged parts. The weights beside the model (.pt) start a fine-tune (--init,
// recorded with its hash); weights of another network or other classes are refused, naming why.
TEST(TrainSigns, MergedDatasetsAndFineTuningFromTheWeightsBesideAModel) {
  if (!have_torch()) GTEST_SKIP() << "python3-torch, python3-onnx not installed (scripts/install-deps --train)";
  const fs::path dir = auriga::test::temp_dir("train_signs_merge_init");
  ASSERT_EQ(make_smoke_dataset(dir / "a", 8, 5), 0);
  ASSERT_EQ(make_smoke_dataset(dir / "b", 8, 6), 0);
  std::string names = auriga::test::read_file(dir / "a" / "data.yaml");
  names = names.substr(names.find("names:"));
  auriga::test::write_file(dir / "merged.yaml", "path: " + dir.string() +
                                                    "\ntrain: [a/images/train, b/images/train]\nval: a/images/val\n" + names);
  const std::string log = (dir / "train.log").string();
  const std::string opts = " --epochs 1 --batch 8 --imgsz 128 --width 4 --crop 0";
  ASSERT_EQ(run(train_command(dir / "merged.yaml", "--out " + (dir / "m1" / "m.onnx").string() + opts + " > " + log +
                                                       " 2>&1")),
            0)
      << auriga::test::read_file(log);
  const std::string lg = auriga::test::read_file(log);
  EXPECT_NE(lg.find("12 train / 2 val images"), std::string::npos) << lg;
  const std::string rec1 = auriga::test::read_file(dir / "m1" / "m.train.yaml");
  EXPECT_NE(rec1.find("make_smoke_dataset"), std::string::npos) << rec1;  // the parts' commands
  EXPECT_NE(rec1.find(" + "), std::string::npos) << rec1;
  ASSERT_TRUE(fs::exists(dir / "m1" / "m.pt"));

  const std::string init = " --init " + (dir / "m1" / "m.pt").string();
  ASSERT_EQ(run(train_command(dir / "a", "--out " + (dir / "m2" / "m.onnx").string() + opts + init + " > " + log +
                                             " 2>&1")),
            0)
      << auriga::test::read_file(log);
  EXPECT_NE(auriga::test::read_file(log).find("weights from"), std::string::npos);
  const std::string rec2 = auriga::test::read_file(dir / "m2" / "m.train.yaml");
  EXPECT_NE(rec2.find("init_sha256: "), std::string::npos) << rec2;
  EXPECT_EQ(rec2.find("init_sha256: null"), std::string::npos) << rec2;
  // another network width: refused before training
  EXPECT_NE(run(train_command(dir / "a", "--out " + (dir / "m3" / "m.onnx").string() +
                                             " --epochs 1 --batch 8 --imgsz 128 --width 8 --crop 0" + init + " > " + log +
                                             " 2>&1")),
            0);
  EXPECT_NE(auriga::test::read_file(log).find("made with --width 4"), std::string::npos) << auriga::test::read_file(log);
  EXPECT_NE(run(train_command(dir / "a", "--out " + (dir / "m3" / "m.onnx").string() + opts + " --init " +
                                             (dir / "merged.yaml").string() + " > " + log + " 2>&1")),
            0);
  EXPECT_NE(auriga::test::read_file(log).find("not a torch file"), std::string::npos) << auriga::test::read_file(log);
}

// A graph with the export path of a stock YOLOv8 detection export (in-graph DFL and anchor
// decode): OpenCV 4.6 refuses it with a clear error; cut at its head maps by
// scripts/cut-yolo-heads it loads and runs through the heads layout (16 DFL bins).
TEST(TrainSigns, YoloV8LikeExportLoadsOnceCutAtTheHeadMaps) {
  if (!have_torch()) GTEST_SKIP() << "python3-torch, python3-onnx not installed (scripts/install-deps --train)";
  const fs::path dir = auriga::test::temp_dir("yolov8_like");
  const fs::path src = auriga::test::source_dir();
  const fs::path full = dir / "v8.onnx";
  const fs::path cut = dir / "v8_heads.onnx";
  ASSERT_EQ(run("/usr/bin/python3 " + (src / "tests/stack/data/make_yolov8_like.py").string() + " " + full.string() +
                " >/dev/null 2>&1"),
            0);
  SignsConfig c;
  c.enabled = true;
  c.backend = SignBackend::YoloOnnx;
  c.model = full.string();
  if (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR < 7) {
    try {
      make_sign_detector(c);
      ADD_FAILURE() << "OpenCV " CV_VERSION " imported the in-graph decode: docs/signs.md is out of date";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(full.string() + ": cv::dnn"), std::string::npos) << e.what();
    }
  }
  ASSERT_EQ(run("/usr/bin/python3 " + (src / "scripts/cut-yolo-heads").string() + " " + full.string() + " " +
                cut.string() + " --nc 12 >/dev/null"),
            0);
  fs::copy_file(dir / "v8.yaml", dir / "v8_heads.yaml");
  c.model = cut.string();
  auto det = make_sign_detector(c);
  EXPECT_EQ(det->class_names().size(), 12u);
  c.score_threshold = 0.01;
  const auto d = make_sign_detector(c)->detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 100, 110)), 0.0);
  EXPECT_FALSE(d.empty());  // random weights: many cells above 1 %
}
