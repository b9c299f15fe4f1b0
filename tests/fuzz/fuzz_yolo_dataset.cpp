// Fuzz target: the YOLO dataset reader (sim/src/signs/yolo_dataset.cpp: `aurigasim train signs`
// and the sign evaluation on a user's labelled photos). The input is a data.yaml, optionally
// followed by a line `#labels` and the text of a label file. The data.yaml is read from a folder
// with images/train and images/val (one image each); the label text is parsed against its
// names. Bad input must be a DatasetError; a dataset that reads has names, and every box read
// has a class below their count, coordinates in [0, 1] and a positive size.
#include <cmath>
#include <filesystem>

#include "auriga/sim/yolo_dataset.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto cut = input.find("\n#labels\n");
  const std::string yaml = input.substr(0, cut);
  const std::string labels = cut == std::string::npos ? "0 0.5 0.5 0.25 0.25\n" : input.substr(cut + 9);
  const fs::path root = auriga::fuzz::scratch_dir() / "dataset";
  for (const char* split : {"train", "val"}) {
    fs::create_directories(root / "images" / split);
    const fs::path img = root / "images" / split / "a.png";
    if (!fs::exists(img)) std::ofstream(img, std::ios::binary) << "not decoded by the reader";
  }
  const std::string file = auriga::fuzz::scratch_file("dataset/data.yaml", reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size());
  auriga::sim::YoloDataset d;
  try {
    d = auriga::sim::load_yolo_dataset(file);
  } catch (const auriga::sim::DatasetError&) {
    return 0;
  }
  if (d.names.empty()) auriga::fuzz::invariant_failed("a dataset without class names read");
  if (d.splits.empty()) auriga::fuzz::invariant_failed("a dataset without splits read");
  std::vector<auriga::sim::YoloBox> boxes;
  try {
    boxes = auriga::sim::parse_yolo_labels(labels, "a.txt", static_cast<int>(d.names.size()));
  } catch (const auriga::sim::DatasetError&) {
    return 0;
  }
  for (const auto& b : boxes) {
    if (b.class_id < 0 || b.class_id >= static_cast<int>(d.names.size()))
      auriga::fuzz::invariant_failed("a box of class " + std::to_string(b.class_id) + " beyond the names");
    for (const double v : {b.cx, b.cy, b.w, b.h})
      if (!std::isfinite(v) || v < 0.0 || v > 1.0) auriga::fuzz::invariant_failed("a box coordinate outside [0, 1]");
    if (!(b.w > 0.0 && b.h > 0.0)) auriga::fuzz::invariant_failed("a box without area");
  }
  return 0;
}
