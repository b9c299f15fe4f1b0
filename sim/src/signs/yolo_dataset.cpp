// The YOLO dataset reader.
#include "auriga/sim/yolo_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace auriga::sim {
namespace fs = std::filesystem;
namespace {

std::string where(const fs::path& file, const YAML::Node& n) {
  std::ostringstream ss;
  ss << file.string();
  if (n.Mark().line >= 0) ss << ":" << n.Mark().line + 1 << ":" << n.Mark().column + 1;
  return ss.str();
}

bool is_image(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" || e == ".webp";
}

fs::path label_for(const fs::path& image) {
  // the last "images" component becomes "labels"
  std::vector<fs::path> parts(image.begin(), image.end());
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    if (*it == "images") {
      *it = "labels";
      break;
    }
  }
  fs::path out;
  for (const auto& p : parts) out /= p;
  out.replace_extension(".txt");
  return out;
}

}  // namespace

YoloDataset load_yolo_dataset(const fs::path& dir_or_yaml) {
  YoloDataset d;
  d.data_yaml = fs::is_directory(dir_or_yaml) ? dir_or_yaml / "data.yaml" : dir_or_yaml;
  if (!fs::exists(d.data_yaml)) throw DatasetError(d.data_yaml.string() + ": no such file (expected a YOLO data.yaml)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(d.data_yaml.string());
  } catch (const YAML::Exception& e) {
    throw DatasetError(d.data_yaml.string() + ":" + std::to_string(e.mark.line + 1) + ":" +
                       std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw DatasetError(where(d.data_yaml, root) + ": expected a map with path, train, val, names");
  const fs::path base = d.data_yaml.parent_path().empty() ? fs::path(".") : d.data_yaml.parent_path();
  d.root = base;
  if (const auto p = root["path"]) {
    if (!p.IsScalar()) throw DatasetError(where(d.data_yaml, p) + ": path: expected a folder name");
    const fs::path rp = p.as<std::string>();
    d.root = (rp.is_absolute() ? rp : base / rp).lexically_normal();
    // Ultralytics resolves a relative path against its datasets folder; ours, against data.yaml,
    // falling back to data.yaml's own folder when that does not exist
    if (!fs::is_directory(d.root)) d.root = base;
  }
  const auto names = root["names"];
  if (!names) throw DatasetError(where(d.data_yaml, root) + ": names: missing (the class names)");
  if (names.IsSequence()) {
    for (const auto& n : names) d.names.push_back(n.as<std::string>());
  } else if (names.IsMap()) {
    std::map<int, std::string> by_id;
    for (const auto& kv : names) {
      int id = -1;
      try {
        id = kv.first.as<int>();
      } catch (const YAML::Exception&) {
        throw DatasetError(where(d.data_yaml, kv.first) + ": names: expected integer class ids as keys");
      }
      by_id[id] = kv.second.as<std::string>();
    }
    int expect = 0;
    for (const auto& [id, n] : by_id) {
      if (id != expect) throw DatasetError(where(d.data_yaml, names) + ": names: ids must be 0.." +
                                           std::to_string(by_id.size() - 1) + " without gaps (missing " +
                                           std::to_string(expect) + ")");
      d.names.push_back(n);
      ++expect;
    }
  } else {
    throw DatasetError(where(d.data_yaml, names) + ": names: expected a list or an {id: name} map");
  }
  if (d.names.empty()) throw DatasetError(where(d.data_yaml, names) + ": names: no classes");
  if (const auto nc = root["nc"]) {
    if (nc.as<int>() != static_cast<int>(d.names.size()))
      throw DatasetError(where(d.data_yaml, nc) + ": nc = " + nc.as<std::string>() + " but names lists " +
                         std::to_string(d.names.size()));
  }
  for (const char* split : {"train", "val", "test"}) {
    const auto s = root[split];
    if (!s || s.IsNull()) continue;
    std::vector<std::string> dirs;
    if (s.IsSequence())
      for (const auto& x : s) dirs.push_back(x.as<std::string>());
    else
      dirs.push_back(s.as<std::string>());
    auto& items = d.splits[split];
    for (const auto& dir : dirs) {
      const fs::path p = fs::path(dir).is_absolute() ? fs::path(dir) : d.root / dir;
      if (!fs::is_directory(p))
        throw DatasetError(where(d.data_yaml, s) + ": " + split + ": " + p.string() + " is not a folder of images");
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && is_image(e.path())) items.push_back({e.path(), label_for(e.path())});
    }
    std::sort(items.begin(), items.end(), [](const YoloItem& a, const YoloItem& b) { return a.image < b.image; });
  }
  if (d.splits.empty()) throw DatasetError(where(d.data_yaml, root) + ": none of train, val, test is given");
  return d;
}

std::vector<YoloBox> parse_yolo_labels(const std::string& text, const std::string& source, int class_count) {
  std::vector<YoloBox> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream ls(line);
    const std::string at = source + ":" + std::to_string(n) + ": ";
    long long cls = 0;
    YoloBox b;
    if (!(ls >> cls)) throw DatasetError(at + "expected `class cx cy w h` (an integer class id first)");
    if (!(ls >> b.cx >> b.cy >> b.w >> b.h)) throw DatasetError(at + "expected `class cx cy w h` (four numbers after the class)");
    std::string rest;
    if (ls >> rest) throw DatasetError(at + "unexpected `" + rest + "` after `class cx cy w h` (segments are not supported)");
    if (cls < 0 || cls >= class_count)
      throw DatasetError(at + "class " + std::to_string(cls) + " is beyond the " + std::to_string(class_count) +
                         " names of data.yaml (ids 0.." + std::to_string(class_count - 1) + ")");
    b.class_id = static_cast<int>(cls);
    for (double v : {b.cx, b.cy, b.w, b.h})
      if (!std::isfinite(v) || v < 0.0 || v > 1.0) throw DatasetError(at + "coordinates must be normalized to [0, 1]");
    if (b.w <= 0.0 || b.h <= 0.0) throw DatasetError(at + "box width and height must be > 0");
    out.push_back(b);
  }
  return out;
}

std::vector<YoloBox> read_yolo_labels(const fs::path& file, int class_count) {
  if (!fs::exists(file)) return {};
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DatasetError(file.string() + ": cannot read the label file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_yolo_labels(ss.str(), file.string(), class_count);
}

}  // namespace auriga::sim
