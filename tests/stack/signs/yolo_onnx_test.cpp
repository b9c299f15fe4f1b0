// The yolo_onnx backend on tiny ONNX models with known outputs (tests/stack/data/make_tiny_yolo.py):
// each layout's decode, the letterbox mapping back to the frame and the per-class NMS, checked
// to float precision without a trained model; and every kind of bad input at load time.
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "auriga/stack/signs.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace auriga::stack;

namespace {

fs::path data(const std::string& name) { return auriga::test::source_dir() / "tests/stack/data" / name; }

// the model copied into a scratch folder, with a names sidecar when `names` is not empty
std::string stage(const std::string& test, const std::string& model, const std::string& names) {
  const fs::path dir = auriga::test::temp_dir(test);
  const fs::path dst = dir / model;
  fs::copy_file(data(model), dst);
  if (!names.empty()) auriga::test::write_file(fs::path(dst).replace_extension(".yaml"), names);
  return dst.string();
}

SignsConfig config(const std::string& model) {
  SignsConfig c;
  c.enabled = true;
  c.backend = SignBackend::YoloOnnx;
  c.model = model;
  c.score_threshold = 0.5;
  c.nms_iou = 0.45;
  c.nms_cross_iou = 1.0;  // the decoder's outputs as they are (the cross-class rule: below)
  return c;
}

std::string load_error(const SignsConfig& c) {
  try {
    make_sign_detector(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_box(const SignDetection& d, int cls, float score, float x, float y, float w, float h) {
  EXPECT_EQ(d.class_id, cls);
  EXPECT_NEAR(d.score, score, 1e-6);
  EXPECT_NEAR(d.box.x, x, 1e-4);
  EXPECT_NEAR(d.box.y, y, 1e-4);
  EXPECT_NEAR(d.box.width, w, 1e-4);
  EXPECT_NEAR(d.box.height, h, 1e-4);
}

const char* kTwoNames = "names:\n  0: stop\n  1: parking\n";

}  // namespace

// The Ultralytics layout: boxes in input pixels of the 32x32 letterbox, mapped back to a 64x48
// frame (scale 0.5, 4 px of padding above and below), suppressed per class, best first.
TEST(YoloOnnx, DecodesUltralyticsLayoutThroughLetterboxAndPerClassNms) {
  const std::string model = stage("yolo_decoded", "tiny_decoded.onnx", "");
  auto det = make_sign_detector(config(model));
  EXPECT_STREQ(det->backend(), "yolo_onnx");
  // no sidecar: the names come from the ONNX metadata, as an Ultralytics export carries them
  ASSERT_EQ(det->class_names().size(), 2u);
  EXPECT_EQ(det->class_names()[1], "parking");
  const cv::Mat frame(48, 64, CV_8UC3, cv::Scalar(40, 80, 120));
  const auto d = det->detect(frame, 0.0);
  ASSERT_EQ(d.size(), 4u);
  // input (cx, cy, w, h) -> frame: x = (cx - w/2) * 2, y = (cy - h/2 - 4) * 2
  expect_box(d[0], 0, 0.9f, 16, 10, 8, 12);
  expect_box(d[1], 1, 0.7f, 16, 10, 8, 12);   // same box, other class: per-class NMS keeps it
  expect_box(d[2], 1, 0.6f, 40, 28, 16, 8);
  expect_box(d[3], 0, 0.55f, 54, 0, 10, 2);   // (27..33, -1..5) clipped to the frame
  // the default cross-class rule (signs.nms_cross_iou 0.5): the weaker call of the same box goes
  SignsConfig c = config(model);
  c.nms_cross_iou = SignsConfig{}.nms_cross_iou;
  const auto k = make_sign_detector(c)->detect(frame, 0.0);
  ASSERT_EQ(k.size(), 3u);
  expect_box(k[0], 0, 0.9f, 16, 10, 8, 12);
  expect_box(k[1], 1, 0.6f, 40, 28, 16, 8);
  expect_box(k[2], 0, 0.55f, 54, 0, 10, 2);
}

TEST(YoloOnnx, DecodesTransposedUltralyticsLayoutTheSame) {
  const std::string model = stage("yolo_transposed", "tiny_transposed.onnx", kTwoNames);
  auto det = make_sign_detector(config(model));
  const auto d = det->detect(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)), 0.0);
  ASSERT_EQ(d.size(), 4u);
  expect_box(d[0], 0, 0.9f, 16, 10, 8, 12);
  expect_box(d[3], 0, 0.55f, 54, 0, 10, 2);
}

// Head maps at strides 8 and 16 with 4 DFL bins per side: the softmax expectation of the bins,
// the cell-centre anchors and the logits' sigmoid are done in C++.
TEST(YoloOnnx, DecodesHeadMapsWithDflBinsAtEachStride) {
  const std::string model = stage("yolo_heads", "tiny_heads.onnx", kTwoNames);
  auto det = make_sign_detector(config(model));
  const auto d = det->detect(cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(0)), 0.0);
  ASSERT_EQ(d.size(), 3u);
  auto sigmoid = [](double v) { return static_cast<float>(1.0 / (1.0 + std::exp(-v))); };
  expect_box(d[0], 0, sigmoid(3), 8, 8, 16, 16);     // stride 16, cell (0, 1): hot bins l0 t1 r1 b0
  expect_box(d[1], 1, sigmoid(2), 12, 4, 16, 24);    // stride 8, cell (2, 1): l1 t1 r1 b2
  expect_box(d[2], 0, sigmoid(1), 16, 16, 16, 16);   // stride 8, cell (3, 3): flat bins, 1.5 each; clipped
  // the logit-0 cell (score exactly 0.5) is not above the threshold; a lower threshold admits it
  auto c = config(model);
  c.score_threshold = 0.4;
  EXPECT_EQ(make_sign_detector(c)->detect(cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(0)), 0.0).size(), 4u);
}

TEST(YoloOnnx, DecodesHeadMapsThatEndAtTheDistances) {
  const std::string model = stage("yolo_distances", "tiny_distances.onnx", "names: [stop, parking]\n");
  auto det = make_sign_detector(config(model));
  // a 16x16 frame is scaled up by 2 into the 32x32 input: boxes come back halved
  const auto d = det->detect(cv::Mat(16, 16, CV_8UC3, cv::Scalar::all(0)), 0.0);
  ASSERT_EQ(d.size(), 1u);
  expect_box(d[0], 1, static_cast<float>(1.0 / (1.0 + std::exp(-4.0))), 2, 8, 12, 7);
}

// A model with metadata auriga_roi = 0.25,0.75 sees frame rows [16, 48) of a 64-row frame: the
// 32x32 band goes into the 32x32 input unscaled, and boxes come back shifted down by 16. Its
// class logit falls with the input's brightness, so it fires only when the band it sees is dark
// (the white rows outside the band must not reach the network).
TEST(YoloOnnx, ModelRegionOfInterestLetterboxesOnlyItsBandOfRows) {
  const std::string model = stage("yolo_roi", "tiny_roi.onnx", "names: [stop, parking]\n");
  auto det = make_sign_detector(config(model));
  cv::Mat frame(64, 32, CV_8UC3, cv::Scalar::all(255));
  frame.rowRange(16, 48).setTo(cv::Scalar::all(0));
  const auto d = det->detect(frame, 0.0);
  ASSERT_EQ(d.size(), 1u);
  expect_box(d[0], 1, static_cast<float>(1.0 / (1.0 + std::exp(-4.0))), 4, 32, 24, 14);
  // the same dark pixels outside the band only: nothing
  cv::Mat outside(64, 32, CV_8UC3, cv::Scalar::all(0));
  outside.rowRange(16, 48).setTo(cv::Scalar::all(255));
  EXPECT_TRUE(det->detect(outside, 0.0).empty());
}

TEST(YoloOnnxBadInput, UpsideDownRegionOfInterestInTheMetadataIsNamed) {
  const std::string model = stage("yolo_bad_roi", "tiny_bad_roi.onnx", "names: [stop, parking]\n");
  const std::string e = load_error(config(model));
  EXPECT_NE(e.find(model + ": metadata auriga_roi = '0.8,0.2'"), std::string::npos) << e;
  EXPECT_NE(e.find("0 <= TOP < BOTTOM <= 1"), std::string::npos) << e;
}

TEST(YoloOnnx, MaxDetectionsKeepsTheBest) {
  auto c = config(stage("yolo_max", "tiny_decoded.onnx", kTwoNames));
  c.max_detections = 2;
  const auto d = make_sign_detector(c)->detect(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)), 0.0);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FLOAT_EQ(d[0].score, 0.9f);
  EXPECT_FLOAT_EQ(d[1].score, 0.7f);
}

TEST(YoloOnnx, UnusableFrameGivesNoDetectionsWithoutThrowing) {
  auto det = make_sign_detector(config(stage("yolo_frame", "tiny_decoded.onnx", kTwoNames)));
  EXPECT_TRUE(det->detect(cv::Mat(), 0.0).empty());
  EXPECT_TRUE(det->detect(cv::Mat(48, 64, CV_8UC1, cv::Scalar::all(0)), 0.0).empty());
}

// Every names style of Ultralytics files: block list, block map, flow list, flow map, data.yaml
// with other keys, comments and quotes.
TEST(YoloOnnx, ReadsEveryUltralyticsNamesStyle) {
  const std::string model = stage("yolo_names", "tiny_heads.onnx", "");
  const fs::path dir = fs::path(model).parent_path();
  const char* styles[] = {
      "names:\n  - stop\n  - parking\n",
      "names:\n  0: stop   # first\n  1: 'parking'\n",
      "names: ['stop', \"parking\"]\n",
      "names: {0: stop,\n        1: parking}\n",
      "# data.yaml\npath: /data/signs\ntrain: images/train\nval: images/val\nnc: 2\nnames:\n- stop\n- parking\n",
      "names:\n  1: parking\n  0: stop\n",
  };
  int i = 0;
  for (const char* text : styles) {
    const fs::path names = dir / ("names" + std::to_string(i++) + ".yaml");
    auriga::test::write_file(names, text);
    auto c = config(model);
    c.yolo.names = names.string();
    auto det = make_sign_detector(c);
    ASSERT_EQ(det->class_names().size(), 2u) << text;
    EXPECT_EQ(det->class_names()[0], "stop") << text;
    EXPECT_EQ(det->class_names()[1], "parking") << text;
  }
}

// ---------------------------------------------------------------------------------------------
// bad input: an error naming the file and what was expected
// ---------------------------------------------------------------------------------------------

TEST(YoloOnnxBadInput, MissingModelFileIsNamed) {
  const std::string e = load_error(config("/nonexistent/signs.onnx"));
  EXPECT_NE(e.find("/nonexistent/signs.onnx: cannot open the model"), std::string::npos) << e;
}

TEST(YoloOnnxBadInput, FileThatIsNotOnnxIsRefused) {
  const fs::path f = auriga::test::temp_dir("yolo_garbage") / "garbage.onnx";
  auriga::test::write_file(f, "this is not a protobuf \xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff");
  auriga::test::write_file(fs::path(f).replace_extension(".yaml"), kTwoNames);
  const std::string e = load_error(config(f.string()));
  EXPECT_NE(e.find(f.string() + ": "), std::string::npos) << e;
  EXPECT_NE(e.find("ONNX"), std::string::npos) << e;
}

TEST(YoloOnnxBadInput, OnnxThatCvDnnRefusesIsNamed) {
  const std::string model = stage("yolo_unsupported", "tiny_unsupported.onnx", kTwoNames);
  const std::string e = load_error(config(model));
  EXPECT_NE(e.find(model + ": cv::dnn"), std::string::npos) << e;
}

TEST(YoloOnnxBadInput, MissingNamesFileIsNamed) {
  const std::string model = stage("yolo_no_names", "tiny_heads.onnx", "");
  std::string e = load_error(config(model));
  EXPECT_NE(e.find("no class names: expected " + fs::path(model).replace_extension(".yaml").string()), std::string::npos) << e;
  auto c = config(model);
  c.yolo.names = "/nonexistent/names.yaml";
  e = load_error(c);
  EXPECT_NE(e.find("/nonexistent/names.yaml: cannot open the class names file"), std::string::npos) << e;
}

TEST(YoloOnnxBadInput, OutputShapeNotMatchingTheNamesCountIsNamed) {
  const std::string three = "names: [stop, parking, priority]\n";
  for (const char* m : {"tiny_decoded.onnx", "tiny_transposed.onnx", "tiny_heads.onnx", "tiny_distances.onnx"}) {
    const std::string model = stage(std::string("yolo_count_") + m, m, three);
    const std::string e = load_error(config(model));
    EXPECT_NE(e.find(model + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(fs::path(model).replace_extension(".yaml").string() + " names 3"), std::string::npos) << e;
  }
}

TEST(YoloOnnxBadInput, NamesFileWithWrongCountOrBadSyntaxGivesLineAndColumn) {
  const std::string model = stage("yolo_bad_names", "tiny_heads.onnx", "");
  const fs::path dir = fs::path(model).parent_path();
  struct Case {
    const char* text;
    const char* expect;
  } cases[] = {
      {"nc: 3\nnames: [stop, parking]\n", ":1:5: nc: 3 does not match the 2 names"},
      {"names:\n  0: stop\n  2: parking\n", ":1:1: names: class index 1 missing"},
      {"names:\n  0: stop\n  0: parking\n", ":3:3: names: class index 0 given twice"},
      {"names: [stop, parking\n", ":1:8: names: '[' is never closed"},
      {"names: stop\n", ":1:8: names: expected a list"},
      {"path: x\n", ":1:1: no top-level 'names:' key"},
      {"names:\n  a: stop\n", ":2:3: names: expected a class index"},
  };
  int i = 0;
  for (const Case& k : cases) {
    const fs::path f = dir / ("bad" + std::to_string(i++) + ".yaml");
    auriga::test::write_file(f, k.text);
    auto c = config(model);
    c.yolo.names = f.string();
    const std::string e = load_error(c);
    EXPECT_NE(e.find(f.string() + k.expect), std::string::npos) << k.text << " -> " << e;
  }
}

TEST(YoloOnnxBadInput, InputSizeThatDisagreesWithTheStaticModelIsNamed) {
  auto c = config(stage("yolo_size", "tiny_heads.onnx", kTwoNames));
  c.yolo.input_size = 320;
  const std::string e = load_error(c);
  EXPECT_NE(e.find("the model's input is 32x32 (static), signs.yolo.input_size = 320"), std::string::npos) << e;
}

TEST(YoloOnnxBadInput, BackendAndTargetKeysAreValidated) {
  auto c = config(stage("yolo_keys", "tiny_heads.onnx", kTwoNames));
  c.yolo.dnn_backend = "tensorrt";
  EXPECT_NE(load_error(c).find("signs.yolo.dnn_backend = tensorrt: must be opencv or cuda"), std::string::npos);
  c.yolo.dnn_backend = "opencv";
  c.yolo.dnn_target = "cuda";
  EXPECT_NE(load_error(c).find("signs.yolo.dnn_target = cuda: must be cpu with signs.yolo.dnn_backend opencv"),
            std::string::npos);
  c.yolo.dnn_target = "npu";
  EXPECT_NE(load_error(c).find("signs.yolo.dnn_target = npu: must be cpu, cuda or cuda_fp16"), std::string::npos);
  c.yolo.dnn_backend = "cuda";
  c.yolo.dnn_target = "cpu";
  EXPECT_NE(load_error(c).find("must be cuda or cuda_fp16 with signs.yolo.dnn_backend cuda"), std::string::npos);
}
