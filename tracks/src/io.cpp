// Road YAML (exact round trip, strict loading), centerline CSV, top-down map PNG.
#include "auriga/tracks/io.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "auriga/tracks/fields_yaml.hpp"
#include "auriga/tracks/yaml_duplicate_keys.hpp"
#include "auriga/tracks/yaml_key_path.hpp"
#include "geometry.hpp"

namespace auriga::tracks {

// ---------------------------------------------------------------------------------------
// files

void write_file_atomic(const std::filesystem::path& file, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  const std::filesystem::path tmp =
      dir / ("." + file.filename().string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + file.string() + ": cannot create " + tmp.string());
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + file.string() + ": write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + file.string() + ": rename failed");
  }
}

// ---------------------------------------------------------------------------------------
// road YAML

namespace {

// shortest text that reads back to the same double (round-trip exact, like %.17g but tidy)
std::string num(double v) {
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

const char* style_name(MarkingStyle s) {
  switch (s) {
    case MarkingStyle::Solid: return "solid";
    case MarkingStyle::Dashed: return "dashed";
    case MarkingStyle::None: return "none";
  }
  return "solid";
}

}  // namespace

std::string road_to_yaml(const Road& road) {
  std::ostringstream os;
  const Centerline& cl = road.centerline();
  const LaneLayout& l = road.layout();
  YAML::Emitter name;
  name << YAML::DoubleQuoted << road.name();
  os << "# AurigaSim road: centerline primitives from a start pose, and the lane layout (SI units)\n";
  os << "name: " << name.c_str() << "\n";
  os << "closed: " << (cl.closed() ? "true" : "false") << "\n";
  os << "start: {x_m: " << num(cl.start().position_m.x()) << ", y_m: " << num(cl.start().position_m.y())
     << ", heading_rad: " << num(cl.start().heading_rad) << "}\n";
  os << "layout:\n";
  os << "  lane_count: " << l.lane_count << "\n";
  os << "  lane_width_m: " << num(l.lane_width_m) << "\n";
  os << "  driving_lane: " << l.driving_lane << "\n";
  if (!l.markings.empty()) {
    os << "  markings:\n";
    for (const Marking& m : l.markings) {
      os << "    - {style: " << style_name(m.style) << ", width_m: " << num(m.width_m) << ", dash_on_m: "
         << num(m.dash_on_m) << ", dash_off_m: " << num(m.dash_off_m) << "}\n";
    }
  }
  os << "segments:\n";
  for (const Segment& s : cl.segments()) {
    switch (s.kind) {
      case SegmentKind::Line:
        os << "  - {kind: line, length_m: " << num(s.length_m) << "}\n";
        break;
      case SegmentKind::Arc:
        os << "  - {kind: arc, length_m: " << num(s.length_m) << ", curvature_1pm: " << num(s.curvature_start_1pm)
           << "}\n";
        break;
      case SegmentKind::Clothoid:
        os << "  - {kind: clothoid, length_m: " << num(s.length_m) << ", curvature_start_1pm: "
           << num(s.curvature_start_1pm) << ", curvature_end_1pm: " << num(s.curvature_end_1pm) << "}\n";
        break;
    }
  }
  if (!road.features().empty()) {
    YAML::Emitter out;
    out.SetIndent(2);
    out << YAML::BeginMap << YAML::Key << "features" << YAML::Value;
    out << YAML::BeginMap;
    YamlWriter w(out);
    fields(w, const_cast<RoadFeatures&>(road.features()));
    out << YAML::EndMap;
    out << YAML::EndMap;
    os << out.c_str() << "\n";
  }
  return os.str();
}

namespace {

class RoadReader {
 public:
  explicit RoadReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& what) const {
    const YAML::Mark m = at.Mark();
    fail_mark(m, path, what);
  }
  [[noreturn]] void fail_mark(const YAML::Mark& m, const std::string& path, const std::string& what) const {
    std::ostringstream os;
    os << source_ << ":" << (m.line >= 0 ? m.line + 1 : 1) << ":" << (m.column >= 0 ? m.column + 1 : 1) << ": "
       << path << ": " << what;
    throw RoadFileError(os.str());
  }

  // a map whose keys are all in `allowed`
  void expect_map(const YAML::Node& n, const std::string& path, const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, path, "expected a map");
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(it->first, join(path, key), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  YAML::Node required(const YAML::Node& map, const std::string& path, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, join(path, key), "missing key");
    return n;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a number");
    double v = 0.0;
    if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      fail(n, path, "expected a finite number, got '" + n.Scalar() + "'");
    }
    return v;
  }
  double positive(const YAML::Node& n, const std::string& path, double max) const {
    const double v = number(n, path);
    if (!(v > 0.0 && v <= max)) fail(n, path, "expected a number in (0, " + num(max) + "], got " + n.Scalar());
    return v;
  }
  int integer(const YAML::Node& n, const std::string& path) const {
    int v = 0;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) fail(n, path, "expected an integer, got '" + n.Scalar() + "'");
    return v;
  }
  bool boolean(const YAML::Node& n, const std::string& path) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(n, path, "expected true or false, got '" + n.Scalar() + "'");
    return v;
  }
  std::string string(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(n, path, "expected a string");
    return n.Scalar();
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

}  // namespace

Road road_from_yaml(const std::string& text, const std::string& source) {
  RoadReader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    r.fail_mark(e.mark, "<document>", "expected valid YAML (" + e.msg + ")");
  }
  if (!root || root.IsNull()) {
    throw RoadFileError(source + ":1:1: <document>: expected a map with keys name, closed, start, layout, segments");
  }
  if (std::string dup = duplicate_key_message(root, source); !dup.empty()) throw RoadFileError(dup);
  r.expect_map(root, "<document>", {"name", "closed", "start", "layout", "segments", "features"});
  std::string name = "road";
  if (root["name"]) name = r.string(root["name"], "name");
  const bool closed = r.boolean(r.required(root, "", "closed"), "closed");

  const YAML::Node start = r.required(root, "", "start");
  r.expect_map(start, "start", {"x_m", "y_m", "heading_rad"});
  Pose2 pose;
  pose.position_m.x() = r.number(r.required(start, "start", "x_m"), "start.x_m");
  pose.position_m.y() = r.number(r.required(start, "start", "y_m"), "start.y_m");
  pose.heading_rad = r.number(r.required(start, "start", "heading_rad"), "start.heading_rad");

  LaneLayout layout;
  if (const YAML::Node ln = root["layout"]) {
    r.expect_map(ln, "layout", {"lane_count", "lane_width_m", "driving_lane", "markings"});
    layout.lane_count = r.integer(r.required(ln, "layout", "lane_count"), "layout.lane_count");
    layout.lane_width_m = r.number(r.required(ln, "layout", "lane_width_m"), "layout.lane_width_m");
    if (ln["driving_lane"]) layout.driving_lane = r.integer(ln["driving_lane"], "layout.driving_lane");
    if (const YAML::Node ms = ln["markings"]) {
      if (!ms.IsSequence()) r.fail(ms, "layout.markings", "expected a list of markings");
      for (std::size_t i = 0; i < ms.size(); ++i) {
        const std::string p = "layout.markings[" + std::to_string(i) + "]";
        const YAML::Node m = ms[i];
        r.expect_map(m, p, {"style", "width_m", "dash_on_m", "dash_off_m"});
        Marking mk;
        const std::string style = r.string(r.required(m, p, "style"), p + ".style");
        if (style == "solid") mk.style = MarkingStyle::Solid;
        else if (style == "dashed") mk.style = MarkingStyle::Dashed;
        else if (style == "none") mk.style = MarkingStyle::None;
        else r.fail(m["style"], p + ".style", "expected solid, dashed or none, got '" + style + "'");
        mk.width_m = r.number(r.required(m, p, "width_m"), p + ".width_m");
        if (m["dash_on_m"]) mk.dash_on_m = r.number(m["dash_on_m"], p + ".dash_on_m");
        if (m["dash_off_m"]) mk.dash_off_m = r.number(m["dash_off_m"], p + ".dash_off_m");
        layout.markings.push_back(mk);
      }
    }
    try {
      detail::validate_layout(layout, "layout");
    } catch (const std::invalid_argument& e) {
      // "layout.x = v: must be ..." -> "layout.x: expected ..., got v", marked at the key's value
      const std::string msg = e.what();
      const auto colon = msg.find(": ");
      const auto eq = msg.find(" = ");
      const std::string key = msg.substr(0, std::min(eq, colon));
      std::string rule = msg.substr(colon + 2);
      if (rule.rfind("must be ", 0) == 0) rule = "expected " + rule.substr(8);
      if (eq < colon) rule += ", got " + msg.substr(eq + 3, colon - eq - 3);
      YAML::Node at = ln;
      const std::string field = key.substr(key.rfind('.') + 1);
      const auto bracket = key.find('[');
      if (bracket != std::string::npos) {
        const std::size_t i = std::stoul(key.substr(bracket + 1));
        if (ln["markings"] && ln["markings"][i] && ln["markings"][i][field]) at = ln["markings"][i][field];
      } else if (ln[field]) {
        at = ln[field];
      }
      r.fail(at, key, rule);
    }
  }

  const YAML::Node segs = r.required(root, "", "segments");
  if (!segs.IsSequence() || segs.size() == 0) r.fail(segs, "segments", "expected a non-empty list of segments");
  std::vector<Segment> segments;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string p = "segments[" + std::to_string(i) + "]";
    const YAML::Node s = segs[i];
    if (!s.IsMap()) r.fail(s, p, "expected a map {kind, length_m, ...}");
    const std::string kind = r.string(r.required(s, p, "kind"), p + ".kind");
    const double max_k = 1000.0;
    auto curvature = [&](const char* key) {
      const YAML::Node n = r.required(s, p, key);
      const double k = r.number(n, p + "." + key);
      if (std::abs(k) > max_k) r.fail(n, p + "." + key, "expected |curvature| <= 1000 1/m, got " + n.Scalar());
      return k;
    };
    if (kind == "line") {
      r.expect_map(s, p, {"kind", "length_m"});
      segments.push_back(Segment::line(r.positive(r.required(s, p, "length_m"), p + ".length_m", 1e5)));
    } else if (kind == "arc") {
      r.expect_map(s, p, {"kind", "length_m", "curvature_1pm"});
      const double len = r.positive(r.required(s, p, "length_m"), p + ".length_m", 1e5);
      segments.push_back(Segment::arc(len, curvature("curvature_1pm")));
    } else if (kind == "clothoid") {
      r.expect_map(s, p, {"kind", "length_m", "curvature_start_1pm", "curvature_end_1pm"});
      const double len = r.positive(r.required(s, p, "length_m"), p + ".length_m", 1e5);
      const double k0 = curvature("curvature_start_1pm");
      segments.push_back(Segment::clothoid(len, k0, curvature("curvature_end_1pm")));
    } else {
      r.fail(s["kind"], p + ".kind", "expected line, arc or clothoid, got '" + kind + "'");
    }
  }
  Centerline line(pose, std::move(segments), closed);
  if (closed) {
    const double gap = line.closure_error_m();
    const double dh = std::remainder(line.end_point().heading_rad - pose.heading_rad, 2.0 * std::numbers::pi);
    if (gap > 1e-6 || std::abs(dh) > 1e-6) {
      r.fail(segs, "segments", "expected a closed loop ending at its start pose, but it ends " + num(gap) +
                                   " m away with a heading off by " + num(dh) + " rad");
    }
  }
  Road road(std::move(line), std::move(layout), std::move(name));
  if (const YAML::Node fn = root["features"]) {
    RoadFeatures features;
    YamlReader<RoadFileError>::read_at(fn, source, "features", features);
    road = road.with_features(features);
    try {
      validate_features(road.features(), road);
    } catch (const FeatureError& e) {
      r.fail(yaml_node_at(fn, e.key()), "features." + e.key(), e.what());
    }
  }
  return road;
}

std::string features_truth_yaml(const Road& road) {
  std::ostringstream os;
  const RoadFeatures& f = road.features();
  auto box = [&](const StationBox& b) {
    os << "station_begin_m: " << num(b.station_begin_m) << ", station_end_m: " << num(b.station_end_m)
       << ", lateral_min_m: " << num(b.lateral_min_m) << ", lateral_max_m: " << num(b.lateral_max_m);
  };
  os << "# AurigaSim road features: ground truth (world frame x east, y north; stations along the centerline;\n"
        "# lateral offsets from the road's centre, left +; SI units)\n";
  os << "road_length_m: " << num(road.length_m()) << "\n";
  os << "parking:" << (f.parking.empty() ? " []" : "") << "\n";
  for (std::size_t z = 0; z < f.parking.size(); ++z) {
    const ParkingZone& pz = f.parking[z];
    os << "  - {zone: " << z << ", side: " << (pz.side == RoadSide::Right ? "right" : "left")
       << ", station_begin_m: " << num(pz.station_m) << ", station_end_m: " << num(pz.station_m + pz.length_m())
       << "}\n";
  }
  std::vector<Bay> bays;
  for (std::size_t z = 0; z < f.parking.size(); ++z)
    for (const Bay& b : parking_bays(road, static_cast<int>(z))) bays.push_back(b);
  os << "bays:" << (bays.empty() ? " []" : "") << "\n";
  for (const Bay& b : bays) {
    os << "  - {zone: " << b.zone << ", bay: " << b.index << ", ";
    box(b.box);
    os << ", x_m: " << num(b.center_m.x()) << ", y_m: " << num(b.center_m.y()) << ", heading_rad: "
       << num(b.heading_rad) << "}\n";
  }
  const std::vector<PlacedCar> cars = parked_cars(road);
  os << "parked_cars:" << (cars.empty() ? " []" : "") << "\n";
  for (const PlacedCar& c : cars) {
    os << "  - {zone: " << c.zone << ", bay: " << c.bay << ", prop_id: " << c.prop_id << ", x_m: " << num(c.center_m.x())
       << ", y_m: " << num(c.center_m.y()) << ", yaw_rad: " << num(c.yaw_rad) << ", length_m: " << num(c.length_m)
       << ", width_m: " << num(c.width_m) << ", height_m: " << num(c.height_m) << ", ";
    box(c.extent);
    os << "}\n";
  }
  std::vector<FeaturePaint> paint = feature_paint(road);
  auto list = [&](const char* name, FeatureKind kind) {
    os << name << ":";
    bool first = true;
    int last = -1;
    for (const FeaturePaint& p : paint) {
      if (p.kind != kind || p.feature == last) continue;
      // one entry per feature: the union of its rectangles
      StationBox u = p.box;
      for (const FeaturePaint& q : paint)
        if (q.kind == kind && q.feature == p.feature) {
          u.station_begin_m = std::min(u.station_begin_m, q.box.station_begin_m);
          u.station_end_m = std::max(u.station_end_m, q.box.station_end_m);
          u.lateral_min_m = std::min(u.lateral_min_m, q.box.lateral_min_m);
          u.lateral_max_m = std::max(u.lateral_max_m, q.box.lateral_max_m);
        }
      os << (first ? "\n" : "") << "  - {index: " << p.feature << ", ";
      box(u);
      os << "}\n";
      first = false;
      last = p.feature;
    }
    if (first) os << " []\n";
  };
  list("stop_lines", FeatureKind::StopLine);
  list("crosswalks", FeatureKind::Crosswalk);
  os << "highway:" << (f.highway.empty() ? " []" : "") << "\n";
  for (std::size_t i = 0; i < f.highway.size(); ++i)
    os << "  - {index: " << i << ", station_begin_m: " << num(f.highway[i].station_m)
       << ", station_end_m: " << num(f.highway[i].station_m + f.highway[i].length_m) << "}\n";
  os << "signs:";
  bool first = true;
  for (const Prop& p : feature_props(road)) {
    if (p.kind != PropKind::Sign) continue;
    os << (first ? "\n" : "") << "  - {prop_id: " << p.id << ", type: " << sign_type_names()[static_cast<std::size_t>(p.sign)]
       << ", x_m: " << num(p.x_m) << ", y_m: " << num(p.y_m) << ", yaw_rad: " << num(p.yaw_rad) << "}\n";
    first = false;
  }
  if (first) os << " []\n";
  return os.str();
}

Road load_road(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RoadFileError(file.string() + ":1:1: <document>: cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return road_from_yaml(ss.str(), file.string());
}

void save_road(const Road& road, const std::filesystem::path& file) { write_file_atomic(file, road_to_yaml(road)); }

// ---------------------------------------------------------------------------------------
// centerline CSV

void write_centerline_csv(const Road& road, const std::filesystem::path& file, double step_m) {
  if (!(step_m > 0.0)) throw std::invalid_argument("centerline.step_m = " + num(step_m) + ": must be > 0");
  const Centerline& cl = road.centerline();
  std::vector<double> stations;
  const double len = cl.length_m();
  const long n = static_cast<long>(std::floor(len / step_m));
  for (long i = 0; i <= n; ++i) stations.push_back(static_cast<double>(i) * step_m);
  for (std::size_t i = 0; i <= cl.segments().size(); ++i) stations.push_back(cl.segment_start_m(i));
  std::sort(stations.begin(), stations.end());
  stations.erase(std::unique(stations.begin(), stations.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }),
                 stations.end());
  std::ostringstream os;
  os << "station_m,x_m,y_m,heading_rad,curvature_1pm\n";
  char buf[160];
  for (double s : stations) {
    if (s > len) continue;
    // the closing row of a loop is the end point itself, not the wrapped start
    Eigen::Vector2d p;
    double h = 0.0, k = 0.0;
    if (s >= len && !cl.segments().empty()) {
      const CurvePoint e = cl.end_point();
      p = e.position_m;
      h = detail::wrap_angle(e.heading_rad);
      k = e.curvature_1pm;
    } else {
      const Pose2 pose = cl.pose_at(s);
      p = pose.position_m;
      h = pose.heading_rad;
      k = cl.curvature_at(s);
    }
    std::snprintf(buf, sizeof buf, "%.9f,%.9f,%.9f,%.9f,%.9f\n", s, p.x(), p.y(), h, k);
    os << buf;
  }
  write_file_atomic(file, os.str());
}

// ---------------------------------------------------------------------------------------
// map PNG

namespace {

struct Canvas {
  double x0, y1, ppm;
  cv::Point px(const Eigen::Vector2d& p) const {
    // 4 fractional bits for sub-pixel drawing
    return {static_cast<int>(std::lround((p.x() - x0) * ppm * 16.0)), static_cast<int>(std::lround((y1 - p.y()) * ppm * 16.0))};
  }
  cv::Point ipx(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::lround((p.x() - x0) * ppm)), static_cast<int>(std::lround((y1 - p.y()) * ppm))};
  }
};

// the area between two polylines sampled at the same stations, as anti-aliased polygons of
// at most 256 quads each (a loop-long strip is not a simple polygon)
void fill_strip(cv::Mat& img, const Canvas& c, const std::vector<Eigen::Vector2d>& a,
                const std::vector<Eigen::Vector2d>& b, const cv::Scalar& color) {
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i0 = 0; i0 + 1 < n; i0 += 256) {
    const std::size_t i1 = std::min(n - 1, i0 + 256);
    std::vector<cv::Point> poly;
    for (std::size_t i = i0; i <= i1; ++i) poly.push_back(c.px(a[i]));
    for (std::size_t i = i1 + 1; i-- > i0;) poly.push_back(c.px(b[i]));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, color, cv::LINE_AA, 4);
  }
}

// a station box of the road as a polygon strip (its two long edges at the same stations)
void fill_box(cv::Mat& img, const Canvas& c, const Road& road, const StationBox& b, double tol, const cv::Scalar& color) {
  const double dmax = std::max(std::abs(b.lateral_min_m), std::abs(b.lateral_max_m));
  std::vector<Eigen::Vector2d> lo, hi;
  for (double s : road.sample_stations(b.station_begin_m, b.station_end_m, tol, dmax)) {
    const double st = road.centerline().normalize_station(s);
    lo.push_back(road.point_at(st, b.lateral_min_m));
    hi.push_back(road.point_at(st, b.lateral_max_m));
  }
  fill_strip(img, c, hi, lo, color);
}

void arrow(cv::Mat& img, const Canvas& c, const Pose2& pose, double length_m, const cv::Scalar& color, int thickness) {
  const Eigen::Vector2d dir(std::cos(pose.heading_rad), std::sin(pose.heading_rad));
  cv::arrowedLine(img, c.px(pose.position_m), c.px(pose.position_m + length_m * dir), color, thickness, cv::LINE_AA, 4,
                  0.35);
}

}  // namespace

void write_map_png(const Road& road, const std::filesystem::path& file, const MapOptions& options) {
  if (!(options.pixels_per_m > 0.0 && options.pixels_per_m <= 2000.0)) {
    throw std::invalid_argument("map.pixels_per_m = " + num(options.pixels_per_m) + ": must be in (0, 2000]");
  }
  if (!(options.border_m >= 0.0)) throw std::invalid_argument("map.border_m = " + num(options.border_m) + ": must be >= 0");
  const double ppm = options.pixels_per_m;
  const double hw = road.layout().half_width_m();
  const double len = road.length_m();
  const std::vector<Eigen::Vector2d> left = road.sample_offset(hw, 0.0, len, 0.25 / ppm);
  const std::vector<Eigen::Vector2d> right = road.sample_offset(-hw, 0.0, len, 0.25 / ppm);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const auto* pts : {&left, &right, &options.trajectory}) {
    for (const auto& p : *pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  if (!lo.allFinite() || !hi.allFinite()) throw std::invalid_argument("map: the road is empty");
  const double bottom = options.border_m + 0.35;  // room for the scale bar
  lo -= Eigen::Vector2d(options.border_m, bottom);
  hi += Eigen::Vector2d::Constant(options.border_m);
  const int w = static_cast<int>(std::ceil((hi.x() - lo.x()) * ppm));
  const int h = static_cast<int>(std::ceil((hi.y() - lo.y()) * ppm));
  if (w > 16000 || h > 16000) {
    throw std::invalid_argument("map.pixels_per_m = " + num(ppm) + ": the image would be " + std::to_string(w) + " x " +
                                std::to_string(h) + " px (at most 16000 per side)");
  }
  const Canvas c{lo.x(), hi.y(), ppm};
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(150, 165, 150));  // light grey-green ground (BGR)
  fill_strip(img, c, left, right, cv::Scalar(48, 48, 48));  // dark road surface
  for (const StationBox& m : feature_mat(road, 0.05)) fill_box(img, c, road, m, 0.25 / ppm, cv::Scalar(48, 48, 48));
  for (const HighwaySection& h : road.features().highway) {
    // the highway layout is wider than the city road
    const double hh = road.layout_at(h.station_m).half_width_m();
    fill_box(img, c, road, {h.station_m, h.station_m + h.length_m, -hh, hh}, 0.25 / ppm, cv::Scalar(48, 48, 48));
  }
  for (const MarkingPiece& piece : road.marking_pieces(0.25 / ppm)) {
    fill_strip(img, c, piece.left_edge, piece.right_edge, cv::Scalar(245, 245, 245));
  }
  for (const FeaturePaint& f : feature_paint(road)) fill_box(img, c, road, f.box, 0.25 / ppm, cv::Scalar(245, 245, 245));
  // parked cars (their true footprints) and the features' signs
  for (const PlacedCar& car : parked_cars(road)) {
    std::vector<cv::Point> poly;
    for (const auto& q : car.corners_m) poly.push_back(c.px(q));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(190, 110, 40), cv::LINE_AA, 4);
    cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, cv::Scalar(90, 40, 10),
                  std::max(1, static_cast<int>(ppm / 150.0)), cv::LINE_AA, 4);
  }
  for (const Prop& p : feature_props(road)) {
    if (p.kind != PropKind::Sign) continue;
    cv::circle(img, c.px({p.x_m, p.y_m}), static_cast<int>(0.025 * ppm * 16), cv::Scalar(30, 30, 200), cv::FILLED,
               cv::LINE_AA, 4);
  }
  // driving direction along the driving lane, every 2 m
  const double thick = std::max(1.0, ppm / 100.0);
  for (double s = 1.0; s < len - 0.5; s += 2.0) {
    arrow(img, c, road.lane_pose_at(s), 0.15, cv::Scalar(0, 190, 255), static_cast<int>(thick));
  }
  if (!options.trajectory.empty()) {
    std::vector<cv::Point> pts;
    for (const auto& p : options.trajectory) pts.push_back(c.px(p));
    cv::polylines(img, pts, false, cv::Scalar(255, 200, 0), static_cast<int>(std::max(1.0, ppm / 80.0)), cv::LINE_AA, 4);
  }
  // start pose: a dot and a long arrow in the driving lane
  const Pose2 start = road.lane_pose_at(0.0);
  cv::circle(img, c.px(start.position_m), static_cast<int>(0.03 * ppm * 16), cv::Scalar(40, 40, 230), cv::FILLED,
             cv::LINE_AA, 4);
  arrow(img, c, start, 0.4, cv::Scalar(40, 40, 230), static_cast<int>(std::max(2.0, ppm / 60.0)));
  const double font = std::max(0.4, ppm / 250.0);
  const int font_thick = std::max(1, static_cast<int>(ppm / 150.0));
  const Eigen::Vector2d n(-std::sin(start.heading_rad), std::cos(start.heading_rad));
  cv::putText(img, "start", c.ipx(start.position_m - 0.3 * n), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(40, 40, 230),
              font_thick, cv::LINE_AA);
  // scale bar: 1 m with 10 cm ticks, bottom left
  const Eigen::Vector2d bar0(lo.x() + 0.2, lo.y() + 0.15);
  const cv::Point b0 = c.ipx(bar0), b1 = c.ipx(bar0 + Eigen::Vector2d(1.0, 0.0));
  const int bar_h = std::max(3, static_cast<int>(0.03 * ppm));
  cv::rectangle(img, cv::Point(b0.x, b0.y - bar_h), b1, cv::Scalar(0, 0, 0), cv::FILLED);
  for (int i = 0; i <= 10; ++i) {
    const cv::Point t = c.ipx(bar0 + Eigen::Vector2d(0.1 * i, 0.0));
    cv::line(img, cv::Point(t.x, t.y - bar_h - (i % 5 == 0 ? bar_h : bar_h / 2)), cv::Point(t.x, t.y - bar_h),
             cv::Scalar(0, 0, 0), std::max(1, static_cast<int>(ppm / 200.0)));
  }
  cv::putText(img, "1 m", cv::Point(b1.x + static_cast<int>(0.08 * ppm), b1.y), cv::FONT_HERSHEY_SIMPLEX, font,
              cv::Scalar(0, 0, 0), font_thick, cv::LINE_AA);
  std::string title = options.title;
  if (!title.empty()) {
    cv::putText(img, title, cv::Point(static_cast<int>(0.1 * ppm), static_cast<int>(0.25 * ppm)),
                cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), font_thick, cv::LINE_AA);
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("cannot encode " + file.string());
  write_file_atomic(file, std::string(png.begin(), png.end()));
}

}  // namespace auriga::tracks
