// The YOLO dataset reader.
#include "auriga/sim/yolo_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "auriga/tracks/yaml_duplicate_keys.hpp"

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

// a scalar's text; a list, a map or nothing is an error naming its place, the key and what was expected
std::string scalar(const fs::path& file, const YAML::Node& n, const std::string& key, const std::string& expected) {
  if (!n.IsScalar()) throw DatasetError(where(file, n) + ": " + key + ": expected " + expected);
  return n.Scalar();
}

long long integer(const fs::path& file, const YAML::Node& n, const std::string& key, const std::string& expected) {
  const std::string s = scalar(file, n, key, expected);
  try {
    std::size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw DatasetError(where(file, n) + ": " + key + ": expected " + expected + ", got '" + s + "'");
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
  std::error_code ec;
  d.data_yaml = fs::is_directory(dir_or_yaml, ec) ? dir_or_yaml / "data.yaml" : dir_or_yaml;
  const std::string file = d.data_yaml.string();
  if (!fs::exists(d.data_yaml, ec)) throw DatasetError(file + ": no such file (expected a YOLO data.yaml)");
  std::ifstream in(d.data_yaml, std::ios::binary);
  if (!in) throw DatasetError(file + ": cannot read (expected a YOLO data.yaml)");
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw DatasetError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw DatasetError(where(d.data_yaml, root) + ": expected a map with path, train, val, names");
  if (const std::string dup = tracks::duplicate_key_message(root, file); !dup.empty()) throw DatasetError(dup);
  const fs::path base = d.data_yaml.parent_path().empty() ? fs::path(".") : d.data_yaml.parent_path();
  d.root = base;
  if (const auto p = root["path"]) {
    const fs::path rp = scalar(d.data_yaml, p, "path", "a folder name");
    d.root = (rp.is_absolute() ? rp : base / rp).lexically_normal();
    // Ultralytics resolves a relative path against its datasets folder; ours, against data.yaml,
    // falling back to data.yaml's own folder when that does not exist
    if (!fs::is_directory(d.root, ec)) d.root = base;
  }
  const auto names = root["names"];
  if (!names) throw DatasetError(where(d.data_yaml, root) + ": names: missing (the class names)");
  if (names.IsSequence()) {
    for (std::size_t i = 0; i < names.size(); ++i)
      d.names.push_back(scalar(d.data_yaml, names[i], "names[" + std::to_string(i) + "]", "a class name"));
  } else if (names.IsMap()) {
    std::map<long long, std::string> by_id;
    for (const auto& kv : names) {
      const long long id = integer(d.data_yaml, kv.first, "names", "integer class ids as keys");
      by_id[id] = scalar(d.data_yaml, kv.second, "names." + kv.first.Scalar(), "a class name");
    }
    long long expect = 0;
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
    if (integer(d.data_yaml, nc, "nc", "the number of classes") != static_cast<long long>(d.names.size()))
      throw DatasetError(where(d.data_yaml, nc) + ": nc = " + nc.Scalar() + " but names lists " +
                         std::to_string(d.names.size()));
  }
  for (const char* split : {"train", "val", "test"}) {
    const auto s = root[split];
    if (!s || s.IsNull()) continue;
    std::vector<std::string> dirs;
    if (s.IsSequence()) {
      for (std::size_t i = 0; i < s.size(); ++i)
        dirs.push_back(scalar(d.data_yaml, s[i], std::string(split) + "[" + std::to_string(i) + "]", "a folder of images"));
    } else {
      dirs.push_back(scalar(d.data_yaml, s, split, "a folder of images or a list of them"));
    }
    auto& items = d.splits[split];
    for (const auto& dir : dirs) {
      const fs::path p = fs::path(dir).is_absolute() ? fs::path(dir) : d.root / dir;
      if (!fs::is_directory(p, ec))
        throw DatasetError(where(d.data_yaml, s) + ": " + split + ": " + p.string() + " is not a folder of images");
      fs::directory_iterator it(p, ec), end;
      for (; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && is_image(it->path())) items.push_back({it->path(), label_for(it->path())});
      if (ec) throw DatasetError(where(d.data_yaml, s) + ": " + split + ": cannot list " + p.string() + ": " + ec.message());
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
