// A sign model judged on one split of a YOLO-format dataset with the project's COCO-style
// metrics (sim/eval_signs.hpp), through the stack's backend (letterbox, decode, NMS as on the
// robot): a stand-in for `aurigasim eval signs` on a dataset. Boxes cut by the image edge are
// ignore regions (the eval's rule); the score threshold is lowered to 0.001 for the AP, as
// COCO evaluations do, and precision / recall are taken at 0.5.
//
//   eval_sign_set MODEL DATASET [SPLIT=val]
#include <cstdio>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "auriga/sim/eval_signs.hpp"
#include "auriga/sim/yolo_dataset.hpp"
#include "auriga/stack/signs.hpp"

using namespace auriga;

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::cerr << "usage: eval_sign_set MODEL DATASET [SPLIT]\n";
    return 2;
  }
  try {
    const std::string split = argc == 4 ? argv[3] : "val";
    const sim::YoloDataset d = sim::load_yolo_dataset(argv[2]);
    stack::SignsConfig c;
    c.enabled = true;
    c.model = argv[1];
    c.backend = std::string(argv[1]).ends_with(".onnx") ? stack::SignBackend::YoloOnnx : stack::SignBackend::Classic;
    c.score_threshold = 0.001;
    c.max_detections = 100;
    auto det = stack::make_sign_detector(c);
    std::vector<int> to_class;
    for (const auto& n : det->class_names()) to_class.push_back(stack::sign_class_id(n));
    std::vector<sim::SignEvalFrame> frames;
    const auto it = d.splits.find(split);
    if (it == d.splits.end()) throw std::invalid_argument(d.data_yaml.string() + ": no split " + split);
    for (const auto& item : it->second) {
      const cv::Mat img = cv::imread(item.image.string(), cv::IMREAD_COLOR);
      if (img.empty()) throw std::invalid_argument(item.image.string() + ": cannot decode the image");
      sim::SignEvalFrame f;
      f.frame = frames.size();
      for (const auto& b : sim::read_yolo_labels(item.label, static_cast<int>(d.names.size()))) {
        sim::SignTruthBox t;
        t.class_id = stack::sign_class_id(d.names[static_cast<std::size_t>(b.class_id)]);
        const cv::Rect r(static_cast<int>(std::lround((b.cx - b.w / 2) * img.cols)),
                         static_cast<int>(std::lround((b.cy - b.h / 2) * img.rows)),
                         static_cast<int>(std::lround(b.w * img.cols)), static_cast<int>(std::lround(b.h * img.rows)));
        t.box = r;
        t.ignore = sim::is_ignore_box(r, img.size(), 1, 1, sim::SignIgnoreRule{});
        f.truth.push_back(t);
      }
      f.sign_free = f.truth.empty();
      for (const auto& p : det->detect(img, 0.0)) {
        const int cls = p.class_id < static_cast<int>(to_class.size()) ? to_class[static_cast<std::size_t>(p.class_id)] : -1;
        if (cls < 0) continue;
        f.predictions.push_back({.class_id = cls, .score = p.score, .box = cv::Rect2d(p.box)});
      }
      frames.push_back(std::move(f));
    }
    const sim::SignMetrics m = sim::compute_sign_metrics(frames, sim::SignMetricsConfig{});
    std::printf("%s on %s/%s: %d frames, mAP@0.5 %.4f, mAP@0.5:0.95 %.4f, at 0.5: precision %.3f recall %.3f\n",
                argv[1], argv[2], split.c_str(), m.frames, m.map50, m.map50_95, m.precision, m.recall);
    for (const auto& k : m.classes)
      if (k.truths > 0)
        std::printf("  %-22s %4d boxes  AP50 %.3f  AP50-95 %.3f  P %.3f  R %.3f\n",
                    std::string(stack::sign_class_names()[static_cast<std::size_t>(k.class_id)]).c_str(), k.truths,
                    k.ap50, k.ap50_95, k.precision, k.recall);
  } catch (const std::exception& e) {
    std::cerr << "eval_sign_set: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
