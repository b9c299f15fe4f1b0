// The shipped model's files agree with each other and with the stack: stack/models/signs_yolo.onnx
// loads through the yolo_onnx backend with its names file (the class table of signs.hpp, in
// order), takes a 640x256 input of the band of frame rows 16-272 (of 480), and runs on a frame;
// its sidecar records how it was made.
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "auriga/stack/signs.hpp"
#include "test_support.hpp"

using namespace auriga;

TEST(YoloShippedModel, LoadsWithTheClassTableAndRuns) {
  stack::SignsConfig c;
  c.enabled = true;
  c.backend = stack::SignBackend::YoloOnnx;
  c.model = (test::source_dir() / "stack/models/signs_yolo.onnx").string();
  auto det = stack::make_sign_detector(c);
  ASSERT_EQ(det->class_names().size(), static_cast<std::size_t>(stack::kSignClassCount));
  for (int k = 0; k < stack::kSignClassCount; ++k)
    EXPECT_EQ(det->class_names()[static_cast<std::size_t>(k)], stack::sign_class_names()[static_cast<std::size_t>(k)]);
  // a sign-free grey frame: nothing above the default threshold
  EXPECT_TRUE(det->detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(110, 110, 110)), 0.0).empty());
  const std::string record = test::read_file(test::source_dir() / "stack/models/signs_yolo.train.yaml");
  for (const char* key : {"command: ", "dataset_command: ", "dataset_sha256: ", "epochs: ", "wall_time_s: ", "val_map50: "})
    EXPECT_NE(record.find(key), std::string::npos) << key;
  EXPECT_NE(record.find("imgsz:\n- 640\n- 256\n"), std::string::npos);
  EXPECT_NE(record.find("roi:\n- 0.033333\n- 0.566667\n"), std::string::npos);
}
