// The class table, validation, NMS, single-camera distance and the backend factory.
#include <algorithm>
#include <cmath>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include "../check.hpp"
#include "../storage_guard.hpp"
#include "auriga/stack/signs.hpp"
#include "signs_internal.hpp"

namespace auriga::stack {

const std::array<std::string_view, kSignClassCount>& sign_class_names() {
  static const std::array<std::string_view, kSignClassCount> names = {
      "stop",       "parking",          "priority",           "crosswalk",          "highway_entrance",
      "highway_exit", "roundabout",     "one_way",            "no_entry",           "traffic_light_red",
      "traffic_light_yellow", "traffic_light_green"};
  return names;
}

int sign_class_id(std::string_view name) {
  const auto& n = sign_class_names();
  for (int i = 0; i < kSignClassCount; ++i)
    if (n[static_cast<std::size_t>(i)] == name) return i;
  return -1;
}

bool is_traffic_light(int class_id) {
  return class_id >= static_cast<int>(SignClass::TrafficLightRed) &&
         class_id <= static_cast<int>(SignClass::TrafficLightGreen);
}

bool survives_horizontal_flip(int class_id) {
  switch (static_cast<SignClass>(class_id)) {
    case SignClass::Priority:
    case SignClass::Crosswalk:
    case SignClass::HighwayEntrance:
    case SignClass::NoEntry:
    case SignClass::TrafficLightRed:
    case SignClass::TrafficLightYellow:
    case SignClass::TrafficLightGreen:
      return true;
    default:
      return false;
  }
}

void validate(const SignsConfig& c) {
  using detail::check_int;
  using detail::check_range;
  check_range("signs.rate_hz", c.rate_hz, 0.1, 1000);
  check_range("signs.score_threshold", c.score_threshold, 0, 1);
  check_range("signs.nms_iou", c.nms_iou, 0, 1);
  check_range("signs.nms_contained", c.nms_contained, 0, 1);
  check_range("signs.nms_cross_iou", c.nms_cross_iou, 0, 1);
  check_int("signs.max_detections", c.max_detections, 1, 1000);
  check_range("signs.classic.roi_top", c.classic.roi_top, 0, 1);
  check_range("signs.classic.roi_bottom", c.classic.roi_bottom, 0, 1);
  if (c.classic.roi_bottom <= c.classic.roi_top)
    detail::fail("signs.classic.roi_bottom", c.classic.roi_bottom, "must be greater than signs.classic.roi_top");
  check_range("signs.classic.work_scale", c.classic.work_scale, 0.1, 1);
  check_int("signs.classic.min_box_px", c.classic.min_box_px, 1, 1000);
  check_int("signs.classic.max_proposals", c.classic.max_proposals, 1, 1000);
  detail::validate_yolo(c.yolo);
  if (c.enabled && c.model.empty()) detail::fail("signs.model", "\"\"", "must name a model file when signs.enabled");
}

std::vector<SignDetection> suppress_per_class(std::vector<SignDetection> dets, float score_threshold,
                                              float nms_iou, int max_detections, float contained, float cross_iou) {
  std::vector<SignDetection> kept;
  int max_class = -1;
  for (const auto& d : dets) max_class = std::max(max_class, d.class_id);
  for (int c = 0; c <= max_class; ++c) {
    std::vector<cv::Rect2d> boxes;
    std::vector<float> scores;
    std::vector<int> index;
    for (int i = 0; i < static_cast<int>(dets.size()); ++i) {
      if (dets[static_cast<std::size_t>(i)].class_id != c) continue;
      const auto& b = dets[static_cast<std::size_t>(i)].box;
      boxes.emplace_back(b.x, b.y, b.width, b.height);
      scores.push_back(dets[static_cast<std::size_t>(i)].score);
      index.push_back(i);
    }
    if (boxes.empty()) continue;
    std::vector<int> keep;
    cv::dnn::NMSBoxes(boxes, scores, score_threshold, nms_iou, keep);  // best score first
    const std::size_t first = kept.size();
    for (int k : keep) {
      const SignDetection& d = dets[static_cast<std::size_t>(index[static_cast<std::size_t>(k)])];
      const float area = d.box.area();
      bool inside = false;
      for (std::size_t j = first; j < kept.size() && contained < 1.0f && !inside; ++j)
        inside = area <= 0.0f || (d.box & kept[j].box).area() >= contained * area;
      if (!inside) kept.push_back(d);
    }
  }
  // best first; ties by position so the order never depends on the input order
  std::sort(kept.begin(), kept.end(), [](const SignDetection& a, const SignDetection& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.box.x != b.box.x) return a.box.x < b.box.x;
    return a.box.y < b.box.y;
  });
  if (cross_iou < 1.0f) {
    std::vector<SignDetection> out;
    for (const SignDetection& d : kept) {
      bool shadowed = false;
      for (const SignDetection& o : out) {
        if (o.class_id == d.class_id) continue;
        const float inter = (d.box & o.box).area(), uni = d.box.area() + o.box.area() - inter;
        if (uni > 0.0f && inter > cross_iou * uni) {
          shadowed = true;
          break;
        }
      }
      if (!shadowed) out.push_back(d);
    }
    kept = std::move(out);
  }
  if (static_cast<int>(kept.size()) > max_detections) kept.resize(static_cast<std::size_t>(max_detections));
  return kept;
}

// ---------------------------------------------------------------------------------------------
// distance
// ---------------------------------------------------------------------------------------------

namespace {

[[noreturn]] void bad_file(const std::string& file, const std::string& what) {
  throw std::invalid_argument(file + ": " + what);
}

double read_number(const cv::FileNode& parent, const char* key, const std::string& file, const std::string& path) {
  const cv::FileNode n = parent[key];
  if (n.empty() || !n.isReal()) {
    if (!n.empty() && n.isInt()) return static_cast<double>(static_cast<int>(n));
    bad_file(file, path + key + ": expected a number");
  }
  const double v = static_cast<double>(n);
  if (!std::isfinite(v)) bad_file(file, path + key + ": expected a finite number");
  return v;
}

SignDistanceCurve read_curve(const cv::FileNode& n, const std::string& file, const std::string& key) {
  if (n.empty() || !n.isMap()) bad_file(file, key + ": expected a map with a, b, c");
  SignDistanceCurve c;
  c.a = read_number(n, "a", file, key + ".");
  c.b = read_number(n, "b", file, key + ".");
  c.c = read_number(n, "c", file, key + ".");
  if (!(c.a > 0)) bad_file(file, key + ".a: must be > 0 (box height falls with distance)");
  return c;
}

}  // namespace

namespace {
SignDistanceModel read_sign_distance(const cv::FileStorage& fs, const std::string& file);
}  // namespace

SignDistanceModel load_sign_distance(const std::string& file) {
  {
    std::ifstream probe(file);
    if (!probe) bad_file(file, "cannot open the distance calibration");
  }
  cv::FileStorage fs;
  try {
    if (!detail::open_storage_for_read(file, fs)) bad_file(file, "not an OpenCV YAML file");
  } catch (const cv::Exception& e) {
    bad_file(file, std::string("not an OpenCV YAML file (") + e.msg + ")");
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    // OpenCV's parser lets std::length_error out on some malformed keys (found by fuzzing)
    bad_file(file, std::string("not an OpenCV YAML file (") + e.what() + ")");
  }
  // OpenCV asserts (cv::Exception) on a node of the wrong kind (a key looked up in a list, a
  // matrix whose data does not match its size): every such file is bad input (found by fuzzing)
  try {
    return read_sign_distance(fs, file);
  } catch (const cv::Exception& e) {
    bad_file(file, std::string("not a sign distance calibration OpenCV can read (") + e.msg + ")");
  }
}

namespace {

SignDistanceModel read_sign_distance(const cv::FileStorage& fs, const std::string& file) {
  const cv::FileNode root = fs.root();
  if (!root.isMap()) bad_file(file, "expected a map with kind: auriga_sign_distance at the top");
  const cv::FileNode kind = root["kind"];
  if (kind.empty() || !kind.isString() || static_cast<std::string>(kind) != "auriga_sign_distance")
    bad_file(file, "kind: expected auriga_sign_distance (is this a sign distance calibration?)");
  SignDistanceModel m;
  // checked as a number before it becomes an int (6.2e11 overflowed the cast: found by fuzzing)
  const double height = read_number(root, "calibration_height_px", file, "");
  if (!(height >= 1 && height <= 100000)) bad_file(file, "calibration_height_px: must be 1 to 100000");
  m.calibration_height_px = static_cast<int>(height);
  m.fx = read_number(root, "fx", file, "");
  m.cx = read_number(root, "cx", file, "");
  if (!(m.fx > 0)) bad_file(file, "fx: must be > 0");
  const cv::FileNode curves = root["curves"];
  if (curves.empty() || !curves.isMap()) bad_file(file, "curves: expected a map of class name -> {a, b, c}");
  for (int k = 0; k < kSignClassCount; ++k) {
    const std::string name(sign_class_names()[static_cast<std::size_t>(k)]);
    m.curves[static_cast<std::size_t>(k)] = read_curve(curves[name], file, "curves." + name);
  }
  m.min_distance_m = read_number(root, "min_distance_m", file, "");
  m.max_distance_m = read_number(root, "max_distance_m", file, "");
  if (!(m.min_distance_m >= 0 && m.max_distance_m > m.min_distance_m))
    bad_file(file, "min_distance_m, max_distance_m: must satisfy 0 <= min < max");
  return m;
}

}  // namespace

void save_sign_distance(const SignDistanceModel& m, const std::string& file) {
  cv::FileStorage fs(file, cv::FileStorage::WRITE);
  if (!fs.isOpened()) bad_file(file, "cannot write");
  fs << "kind" << "auriga_sign_distance";
  fs << "calibration_height_px" << m.calibration_height_px;
  fs << "fx" << m.fx << "cx" << m.cx;
  fs << "curves" << "{";
  for (int k = 0; k < kSignClassCount; ++k) {
    const auto& c = m.curves[static_cast<std::size_t>(k)];
    fs << std::string(sign_class_names()[static_cast<std::size_t>(k)]) << "{" << "a" << c.a << "b" << c.b << "c" << c.c
       << "}";
  }
  fs << "}";
  fs << "min_distance_m" << m.min_distance_m << "max_distance_m" << m.max_distance_m;
}

double invert_sign_height(const SignDistanceCurve& c, double height_px, const SignDistanceModel& m) {
  const double dh = height_px - c.c;
  if (!(dh > 1e-9)) return m.max_distance_m;
  return std::clamp(c.a / dh - c.b, m.min_distance_m, m.max_distance_m);
}

void estimate_distance(const SignDistanceModel& m, cv::Size frame_size, SignDetection& d) {
  if (frame_size.height <= 0) return;
  const double s = static_cast<double>(m.calibration_height_px) / frame_size.height;
  const double h = d.box.height * s;
  if (d.class_id < 0 || d.class_id >= kSignClassCount) return;
  const SignDistanceCurve& curve = m.curves[static_cast<std::size_t>(d.class_id)];
  const double z = invert_sign_height(curve, h, m);
  // bearing of the box centre (the frame scaled to the calibration size), left positive
  const double u = (d.box.x + d.box.width / 2.0) * s;
  d.lateral_m = z * (-(u - m.cx) / m.fx);
  d.distance_m = std::hypot(z, d.lateral_m);
  d.has_distance = true;
}

std::unique_ptr<SignDetector> make_sign_detector(const SignsConfig& c) {
  validate(c);
  switch (c.backend) {
    case SignBackend::Classic:
      return detail::make_classic_detector(c);
    case SignBackend::YoloOnnx:
      return detail::make_yolo_onnx_detector(c);
  }
  return nullptr;
}

}  // namespace auriga::stack
