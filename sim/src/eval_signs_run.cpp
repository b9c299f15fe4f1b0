#include "auriga/sim/eval_signs_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/render/renderer.hpp"
#include "auriga/sim/plot.hpp"
#include "auriga/sim/scheduler.hpp"
#include "auriga/sim/sign_truth.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"

namespace auriga::sim {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;

// random streams of the harness (derive_seed(setup.seed, stream))
constexpr std::uint64_t kStreamSigns = 0x5167'0001;
constexpr std::uint64_t kStreamPoses = 0x5167'0002;
constexpr std::uint64_t kStreamNoise = 0x5167'0003;

// uniform in [0, 1) from the top 53 bits: the same numbers on every standard library
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform(rng); }
std::size_t pick(std::mt19937_64& rng, std::size_t n) { return static_cast<std::size_t>(uniform(rng) * static_cast<double>(n)); }

std::string num(double v, int precision = 6) {
  if (std::isnan(v)) return "";
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string class_name(int id) {
  const auto& names = stack::sign_class_names();
  if (id >= 0 && id < static_cast<int>(names.size())) return std::string(names[static_cast<std::size_t>(id)]);
  return "class_" + std::to_string(id);
}

}  // namespace

std::uint64_t sign_eval_track_seed(std::uint64_t seed, int track, std::uint64_t attempt) {
  return kSignEvalTrackSeedBase + ((seed * 1024 + static_cast<std::uint64_t>(track)) * 8 + attempt) % kSignEvalTrackSeedBase;
}

void validate(const SignEvalSetup& s) {
  auto fail = [](const std::string& field, const std::string& rule) {
    throw std::invalid_argument("eval." + field + ": " + rule);
  };
  if (s.poses < 1 || s.poses > 1000000) fail("poses", "must be within [1, 1000000]");
  if (!(s.sign_free_fraction >= 0 && s.sign_free_fraction <= 1)) fail("sign_free_fraction", "must be within [0, 1]");
  if (s.tracks < 1 || s.tracks > 1024) fail("tracks", "must be within [1, 1024]");
  if (s.lightings.empty()) fail("lightings", "must not be empty");
  for (const auto& l : s.lightings) (void)render::lighting_preset(l);  // throws naming the known ones
  if (!(s.min_distance_m >= 0.05)) fail("min_distance_m", "must be >= 0.05");
  if (!(s.max_distance_m > s.min_distance_m && s.max_distance_m <= 20)) fail("max_distance_m", "must be within (min_distance_m, 20]");
  if (!(s.lateral_jitter_m >= 0 && s.lateral_jitter_m <= 0.2)) fail("lateral_jitter_m", "must be within [0, 0.2]");
  if (!(s.heading_jitter_deg >= 0 && s.heading_jitter_deg <= 45)) fail("heading_jitter_deg", "must be within [0, 45]");
  if (!(s.sign_spacing_m >= 1 && s.sign_spacing_m <= 50)) fail("sign_spacing_m", "must be within [1, 50]");
  if (!(s.sign_offset_m >= 0 && s.sign_offset_m <= 1)) fail("sign_offset_m", "must be within [0, 1]");
  if (!(s.sign_height_m >= 0.05 && s.sign_height_m <= 1)) fail("sign_height_m", "must be within [0.05, 1]");
  if (s.ignore.min_box_px < 0) fail("ignore.min_box_px", "must be >= 0");
  if (!(s.ignore.min_visible_fraction >= 0 && s.ignore.min_visible_fraction <= 1))
    fail("ignore.min_visible_fraction", "must be within [0, 1]");
  validate(s.metrics);
}

// ---------------------------------------------------------------------------------------------
// scenes
// ---------------------------------------------------------------------------------------------

struct SignEvalScenes::Impl {
  SignEvalSetup setup;
  render::RendererConfig rc;
  render::CameraModel camera;
  std::vector<tracks::Road> roads;
  std::vector<std::uint64_t> road_seeds;
  std::vector<std::vector<tracks::Prop>> props;
  std::vector<SignEvalPose> plan;
  // the one live renderer and what it renders
  std::unique_ptr<render::Renderer> renderer;
  std::string r_lighting;
  int r_track = -1;
  bool r_free = false;

  Impl(const Scenario& base, const SignEvalSetup& s)
      : setup((validate(s), s)), rc(renderer_config(base)), camera(rc.camera) {
    rc.noise_seed = derive_seed(s.seed, kStreamNoise);
    const tracks::GeneratorConfig gen = base.track.generator;
    std::mt19937_64 sign_rng(derive_seed(s.seed, kStreamSigns));
    for (int t = 0; t < s.tracks; ++t) {
      // a seed the generator cannot satisfy is followed by the next of the road's eight
      for (std::uint64_t attempt = 0;; ++attempt) {
        const std::uint64_t seed = sign_eval_track_seed(s.seed, t, attempt);
        try {
          roads.push_back(tracks::generate(gen, seed));
          road_seeds.push_back(seed);
          break;
        } catch (const tracks::GenerationError&) {
          if (attempt + 1 == 8) throw;
        }
      }
      props.push_back(place_signs(roads.back(), t, sign_rng));
    }
    plan_poses(base);
  }

  // the class of the next prop: the twelve classes (nine signs, a traffic light of each fixed
  // lamp) in shuffled rounds running on from road to road, so every class is placed once there
  // are twelve props in all
  std::vector<int> class_round;
  int next_class(std::mt19937_64& rng) {
    if (class_round.empty()) {
      for (int i = 0; i < stack::kSignClassCount; ++i) class_round.push_back(i);
      for (std::size_t i = class_round.size() - 1; i > 0; --i) std::swap(class_round[i], class_round[pick(rng, i + 1)]);
    }
    const int c = class_round.back();
    class_round.pop_back();
    return c;
  }

  // BFMC placement: right of the road, facing the traffic
  std::vector<tracks::Prop> place_signs(const tracks::Road& road, int track, std::mt19937_64& rng) {
    std::vector<tracks::Prop> out;
    const double offset = -(road.layout().half_width_m() + setup.sign_offset_m);
    for (double st = 1.0 + uniform(rng, -0.3, 0.3); st < road.length_m() - 0.5;
         st += setup.sign_spacing_m + uniform(rng, -0.3, 0.3)) {
      const Eigen::Vector2d p = road.point_at(st, offset);
      tracks::Prop sign;
      sign.id = track * 1000 + static_cast<int>(out.size()) + 1;
      sign.x_m = p.x();
      sign.y_m = p.y();
      sign.yaw_rad = road.centerline().heading_at(st) + std::numbers::pi;
      sign.station_m = -1;
      const int cls = next_class(rng);
      if (stack::is_traffic_light(cls)) {
        sign.kind = tracks::PropKind::TrafficLight;
        sign.light = static_cast<tracks::LightMode>(cls - static_cast<int>(stack::SignClass::TrafficLightRed));
      } else {
        sign.kind = tracks::PropKind::Sign;
        sign.sign = static_cast<tracks::SignType>(cls);
        sign.length_m = sign.width_m = 0.06;
        sign.height_m = setup.sign_height_m;
      }
      out.push_back(tracks::resolve_prop_sizes(sign));
    }
    return out;
  }

  // stations of the signs of a road (for looking at one)
  static double station_of(const tracks::Road& road, const tracks::Prop& p) {
    return road.project(Eigen::Vector2d(p.x_m, p.y_m)).station_m;
  }

  render::VehiclePose vehicle_at(const tracks::Road& road, double camera_station, double lateral, double heading_deg) const {
    // the vehicle origin sits mount_x_m behind the camera
    const double s = road.centerline().normalize_station(camera_station - rc.camera.mount_x_m);
    const tracks::Pose2 lp = road.lane_pose_at(s);
    const double h = road.centerline().heading_at(s);
    const Eigen::Vector2d left(-std::sin(h), std::cos(h));
    const Eigen::Vector2d p = lp.position_m + lateral * left;
    return {.x_m = p.x(), .y_m = p.y(), .yaw_rad = lp.heading_rad + heading_deg * kDeg};
  }

  // whether the centre of a sign's face (a light's housing) projects 8 px or more inside the image
  bool in_view(const tracks::Prop& p, const render::VehiclePose& v) const {
    const double z = p.kind == tracks::PropKind::TrafficLight
                         ? rc.scene.traffic_light_height_m - (3 * rc.scene.traffic_lamp_m + 0.02) / 2
                         : p.height_m;
    Eigen::Vector2d px;
    if (!camera.project(Eigen::Vector3d(p.x_m, p.y_m, z), v, &px)) return false;
    return px.x() >= 8 && px.y() >= 8 && px.x() <= rc.camera.width_px - 8 && px.y() <= rc.camera.height_px - 8;
  }

  void plan_poses(const Scenario&) {
    std::mt19937_64 rng(derive_seed(setup.seed, kStreamPoses));
    const int n_free = static_cast<int>(std::lround(setup.poses * setup.sign_free_fraction));
    struct P {
      int track;
      bool free;
      double station, lateral, heading;
      int target;
    };
    std::vector<P> poses;
    for (int k = 0; k < setup.poses; ++k) {
      P p{};
      p.track = k % setup.tracks;
      p.free = k >= setup.poses - n_free;
      const tracks::Road& road = roads[static_cast<std::size_t>(p.track)];
      p.lateral = uniform(rng, -setup.lateral_jitter_m, setup.lateral_jitter_m);
      p.heading = uniform(rng, -setup.heading_jitter_deg, setup.heading_jitter_deg);
      const auto& ps = props[static_cast<std::size_t>(p.track)];
      if (p.free || ps.empty()) {
        p.free = true;
        p.station = uniform(rng, 0.0, road.length_m());
        p.target = -1;
      } else {
        // a pose whose sign the camera cannot see (a tight curve turns it out of the view) is
        // drawn again, up to 32 times: every frame with signs is meant to show one
        for (int attempt = 0; attempt < 32; ++attempt) {
          const std::size_t j = pick(rng, ps.size());
          const double d = uniform(rng, setup.min_distance_m, setup.max_distance_m);
          p.station = road.centerline().normalize_station(station_of(road, ps[j]) - d);
          p.target = ps[j].id;
          if (in_view(ps[j], vehicle_at(road, p.station, p.lateral, p.heading))) break;
          p.lateral = uniform(rng, -setup.lateral_jitter_m, setup.lateral_jitter_m);
          p.heading = uniform(rng, -setup.heading_jitter_deg, setup.heading_jitter_deg);
        }
      }
      poses.push_back(p);
    }
    // frames: lighting, then road, then with signs before without (one renderer per group)
    std::vector<std::size_t> order(poses.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (poses[a].track != poses[b].track) return poses[a].track < poses[b].track;
      return poses[a].free < poses[b].free;
    });
    std::uint64_t frame = 0;
    for (const std::string& lighting : setup.lightings) {
      for (std::size_t k : order) {
        const P& p = poses[k];
        SignEvalPose e;
        e.frame = frame++;
        e.pose = k;
        e.lighting = lighting;
        e.track = p.track;
        e.track_seed = road_seeds[static_cast<std::size_t>(p.track)];
        e.sign_free = p.free;
        e.station_m = p.station;
        e.lateral_m = p.lateral;
        e.heading_deg = p.heading;
        e.target_prop = p.target;
        e.vehicle = vehicle_at(roads[static_cast<std::size_t>(p.track)], p.station, p.lateral, p.heading);
        plan.push_back(e);
      }
    }
  }

  render::Renderer& renderer_for(const SignEvalPose& e) {
    if (!renderer || r_lighting != e.lighting || r_track != e.track || r_free != e.sign_free) {
      renderer.reset();
      render::RendererConfig c = rc;
      c.lighting = render::lighting_preset(e.lighting);
      static const std::vector<tracks::Prop> none;
      renderer = std::make_unique<render::Renderer>(c, roads[static_cast<std::size_t>(e.track)],
                                                    e.sign_free ? none : props[static_cast<std::size_t>(e.track)]);
      r_lighting = e.lighting;
      r_track = e.track;
      r_free = e.sign_free;
    }
    return *renderer;
  }

  SignEvalFrame truth(const SignEvalPose& e, render::Renderer& r) const {
    SignEvalFrame f;
    f.frame = e.frame;
    f.lighting = e.lighting;
    f.sign_free = e.sign_free;
    const render::FrameTruth ft = r.truth(e.vehicle);
    const Eigen::Vector3d eye = camera.camera_from_world(e.vehicle).inverse().translation();
    const double yaw = e.vehicle.yaw_rad + rc.camera.yaw_deg * kDeg;
    const Eigen::Vector2d fwd(std::cos(yaw), std::sin(yaw)), left(-std::sin(yaw), std::cos(yaw));
    const cv::Size image(rc.camera.width_px, rc.camera.height_px);
    const auto& ps = props[static_cast<std::size_t>(e.track)];
    for (const render::SignBox& b : ft.signs) {
      SignTruthBox t;
      t.class_id = sign_class_id(b);
      t.box = cv::Rect2d(b.box.x, b.box.y, b.box.width, b.box.height);
      t.ignore = is_ignore_box(b.box, image, b.visible_pixels, b.projected_pixels, setup.ignore);
      t.prop_id = b.prop_id;
      const auto it = std::find_if(ps.begin(), ps.end(), [&](const tracks::Prop& p) { return p.id == b.prop_id; });
      if (it != ps.end()) {
        // ground-plane distance and lateral offset, as stack::SignDetection has them
        const Eigen::Vector2d d(it->x_m - eye.x(), it->y_m - eye.y());
        t.lateral_m = d.dot(left);
        t.distance_m = std::hypot(d.dot(fwd), t.lateral_m);
      } else {
        t.distance_m = b.distance_m;
      }
      f.truth.push_back(t);
    }
    return f;
  }
};

SignEvalScenes::SignEvalScenes(const Scenario& base, const SignEvalSetup& setup)
    : impl_(std::make_unique<Impl>(base, setup)) {}
SignEvalScenes::~SignEvalScenes() = default;
const SignEvalSetup& SignEvalScenes::setup() const { return impl_->setup; }
const std::vector<SignEvalPose>& SignEvalScenes::plan() const { return impl_->plan; }
const std::vector<tracks::Prop>& SignEvalScenes::props(int track) const {
  return impl_->props.at(static_cast<std::size_t>(track));
}

SignEvalScenes::Frame SignEvalScenes::render(std::size_t i) {
  const SignEvalPose& e = impl_->plan.at(i);
  render::Renderer& r = impl_->renderer_for(e);
  Frame f;
  f.image = r.render(e.vehicle, e.frame);
  f.truth = impl_->truth(e, r);
  return f;
}

SignEvalFrame SignEvalScenes::truth(std::size_t i) {
  const SignEvalPose& e = impl_->plan.at(i);
  return impl_->truth(e, impl_->renderer_for(e));
}

// ---------------------------------------------------------------------------------------------
// running detectors
// ---------------------------------------------------------------------------------------------

std::vector<int> map_detector_classes(const std::vector<std::string>& names, const std::string& model_name) {
  std::vector<int> ids;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int id = stack::sign_class_id(names[i]);
    if (id < 0)
      throw std::invalid_argument(model_name + ": class " + std::to_string(i) + " '" + names[i] +
                                  "' is none of the sign classes (stop, parking, ..., traffic_light_green)");
    ids.push_back(id);
  }
  return ids;
}

namespace {

// one annotated half-size frame for the contact sheet
cv::Mat annotate(const cv::Mat& image, const SignEvalFrame& f, double threshold) {
  cv::Mat out = image.clone();
  for (const SignTruthBox& t : f.truth)
    cv::rectangle(out, cv::Rect(cv::Point(int(std::lround(t.box.x)) - 1, int(std::lround(t.box.y)) - 1),
                                cv::Point(int(std::lround(t.box.x + t.box.width)) + 1, int(std::lround(t.box.y + t.box.height)) + 1)),
                  t.ignore ? cv::Scalar(160, 160, 160) : cv::Scalar(0, 200, 0), 1);
  for (const SignPrediction& p : f.predictions) {
    if (p.score < threshold) continue;
    const cv::Rect r(cv::Point(int(std::lround(p.box.x)), int(std::lround(p.box.y))),
                     cv::Point(int(std::lround(p.box.x + p.box.width)), int(std::lround(p.box.y + p.box.height))));
    cv::rectangle(out, r, cv::Scalar(0, 0, 255), 1);
    const auto& names = stack::sign_class_names();
    const std::string label = p.class_id >= 0 && p.class_id < int(names.size()) ? std::string(names[std::size_t(p.class_id)]) : "?";
    cv::putText(out, label, {r.x, std::max(10, r.y - 3)}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
  cv::resize(out, out, {}, 0.5, 0.5, cv::INTER_AREA);
  return out;
}

}  // namespace

std::vector<SignEvalRun> evaluate_signs(SignEvalScenes& scenes, const std::vector<SignEvalModel>& models,
                                        const SignEvalProgress& progress) {
  std::vector<SignEvalRun> runs;
  std::vector<std::vector<int>> class_maps;
  for (const SignEvalModel& m : models) {
    if (!m.detector) throw std::invalid_argument("eval signs: model " + m.name + ": no detector");
    class_maps.push_back(map_detector_classes(m.detector->class_names(), m.name));
    SignEvalRun r;
    r.name = m.name;
    r.backend = m.detector->backend();
    runs.push_back(std::move(r));
  }
  // the example poses: the first ones with signs
  std::vector<std::size_t> example_poses;
  for (const SignEvalPose& e : scenes.plan())
    if (!e.sign_free && example_poses.size() < kSignEvalExamplePoses &&
        std::find(example_poses.begin(), example_poses.end(), e.pose) == example_poses.end())
      example_poses.push_back(e.pose);
  const std::size_t n = scenes.plan().size();
  for (std::size_t i = 0; i < n; ++i) {
    SignEvalScenes::Frame f = scenes.render(i);
    const bool example =
        std::find(example_poses.begin(), example_poses.end(), scenes.plan()[i].pose) != example_poses.end();
    for (std::size_t k = 0; k < models.size(); ++k) {
      const SignEvalModel& m = models[k];
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<stack::SignDetection> dets = m.detector->detect(f.image, static_cast<double>(f.truth.frame) / 30.0);
      if (m.distance)
        for (auto& d : dets) stack::estimate_distance(*m.distance, f.image.size(), d);
      const auto t1 = std::chrono::steady_clock::now();
      SignEvalFrame out = f.truth;
      for (const auto& d : dets) {
        SignPrediction p;
        const auto& map = class_maps[k];
        p.class_id = d.class_id >= 0 && d.class_id < static_cast<int>(map.size()) ? map[static_cast<std::size_t>(d.class_id)] : -1;
        p.score = d.score;
        p.box = cv::Rect2d(d.box.x, d.box.y, d.box.width, d.box.height);
        p.has_distance = d.has_distance;
        p.distance_m = d.distance_m;
        out.predictions.push_back(p);
      }
      if (example) {
        runs[k].examples.push_back(annotate(f.image, out, scenes.setup().metrics.score_threshold));
        runs[k].example_frames.push_back(out.frame);
      }
      runs[k].frames.push_back(std::move(out));
      runs[k].detect_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    if (progress) progress(i + 1, n);
  }
  return runs;
}

// ---------------------------------------------------------------------------------------------
// outputs
// ---------------------------------------------------------------------------------------------

std::string sign_frames_csv(const SignEvalRun& run, const std::vector<SignEvalPose>& plan, const SignMetricsConfig& c) {
  std::ostringstream os;
  os << "frame,pose,lighting,track_seed,sign_free,station_m,lateral_m,heading_deg,row,index,class,score,x,y,w,h,"
        "ignore,truth_distance_m,truth_lateral_m,pred_distance_m,outcome,match,iou\n";
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const SignEvalFrame& f = run.frames[i];
    const SignEvalPose& e = plan.at(i);
    std::ostringstream head;
    head << f.frame << "," << e.pose << "," << f.lighting << "," << e.track_seed << "," << int(f.sign_free) << ","
         << num(e.station_m) << "," << num(e.lateral_m) << "," << num(e.heading_deg) << ",";
    const SignFrameMatches m = match_frame(f, c);
    for (std::size_t g = 0; g < f.truth.size(); ++g) {
      const SignTruthBox& t = f.truth[g];
      const int p = m.truth[g].truth_to_prediction;
      const char* outcome = t.ignore ? "ignore" : (p >= 0 ? "tp" : "fn");
      os << head.str() << "truth," << g << "," << class_name(t.class_id) << ",," << num(t.box.x) << "," << num(t.box.y)
         << "," << num(t.box.width) << "," << num(t.box.height) << "," << int(t.ignore) << "," << num(t.distance_m) << ","
         << num(t.lateral_m) << ",";
      if (p >= 0 && f.predictions[static_cast<std::size_t>(p)].has_distance) os << num(f.predictions[static_cast<std::size_t>(p)].distance_m);
      os << "," << outcome << "," << (p >= 0 ? std::to_string(p) : "") << "," << (p >= 0 ? num(m.truth[g].iou) : "") << "\n";
    }
    for (std::size_t d = 0; d < f.predictions.size(); ++d) {
      const SignPrediction& p = f.predictions[d];
      const int g = m.prediction_to_truth[d];
      const char* outcome = g >= 0 ? "tp" : g == -1 ? "fp" : g == -2 ? "on_ignore" : "below_threshold";
      os << head.str() << "detection," << d << "," << class_name(p.class_id) << "," << num(p.score) << "," << num(p.box.x)
         << "," << num(p.box.y) << "," << num(p.box.width) << "," << num(p.box.height) << ",,";
      if (g >= 0) os << num(f.truth[static_cast<std::size_t>(g)].distance_m) << "," << num(f.truth[static_cast<std::size_t>(g)].lateral_m);
      else os << ",";
      os << "," << (p.has_distance ? num(p.distance_m) : "") << "," << outcome << "," << (g >= 0 ? std::to_string(g) : "") << ","
         << (g >= 0 ? num(box_iou(p.box, f.truth[static_cast<std::size_t>(g)].box)) : "") << "\n";
    }
  }
  return os.str();
}

namespace {

std::vector<SignEvalFrame> frames_of(const SignEvalRun& run, const std::string& lighting) {
  std::vector<SignEvalFrame> out;
  for (const auto& f : run.frames)
    if (f.lighting == lighting) out.push_back(f);
  return out;
}

double median_of(std::vector<double> v) { return percentile(std::move(v), 0.5); }

void put(std::vector<fs::path>& files, const fs::path& dir, const std::string& name, const std::string& text) {
  tracks::write_file_atomic(dir / name, text);
  files.push_back(dir / name);
}

std::string bin_label(double lo, double hi) { return num(lo, 3) + "-" + num(hi, 3); }

}  // namespace

std::vector<fs::path> write_sign_eval(const SignEvalRun& run, const std::vector<SignEvalPose>& plan, const SignEvalSetup& setup,
                                      const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<fs::path> files;
  const SignMetricsConfig& mc = setup.metrics;
  const int n = mc.class_count;
  const SignMetrics all = compute_sign_metrics(run.frames, mc);
  const double ms = median_of(run.detect_ms);
  put(files, dir, "frames.csv", sign_frames_csv(run, plan, mc));

  // summary.csv: one row per class, then all
  {
    std::ostringstream os;
    os << "class,truths,ignored,ap50,ap50_95,precision,recall,tp,fp,fn,fp_per_sign_free_frame,distance_median_rel,"
          "distance_p95_rel,distance_target_median_rel,distance_target_p95_rel,ms_per_frame\n";
    for (const auto& k : all.classes)
      os << class_name(k.class_id) << "," << k.truths << "," << k.ignored << "," << num(k.ap50) << "," << num(k.ap50_95) << ","
         << num(k.precision) << "," << num(k.recall) << "," << k.tp << "," << k.fp << "," << k.fn << ",,,,,,\n";
    int ignored = 0, truths = 0;
    for (const auto& k : all.classes) {
      ignored += k.ignored;
      truths += k.truths;
    }
    os << "all," << truths << "," << ignored << "," << num(all.map50) << "," << num(all.map50_95) << "," << num(all.precision) << ","
       << num(all.recall) << "," << all.tp << "," << all.fp << "," << all.fn << "," << num(all.fp_per_sign_free_frame) << ","
       << num(all.distance_all.median_rel) << "," << num(all.distance_all.p95_rel) << "," << num(all.distance_target.median_rel)
       << "," << num(all.distance_target.p95_rel) << "," << num(ms, 4) << "\n";
    put(files, dir, "summary.csv", os.str());
  }

  // confusion.csv: rows truth (+ background), columns predicted (+ missed)
  {
    std::ostringstream os;
    os << "truth\\predicted";
    for (int k = 0; k < n; ++k) os << "," << class_name(k);
    os << ",missed\n";
    for (int r = 0; r <= n; ++r) {
      os << (r < n ? class_name(r) : std::string("background"));
      for (int k = 0; k <= n; ++k) os << "," << all.confusion[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
      os << "\n";
    }
    put(files, dir, "confusion.csv", os.str());
  }

  // by lighting, and AP per class per lighting
  std::vector<SignMetrics> per_lighting;
  int ap_rows = 1;  // the classes with truth, then mAP@0.5
  {
    std::ostringstream os, ap;
    os << "lighting,frames,sign_free_frames,truths,map50,map50_95,precision,recall,fp_per_sign_free_frame,distance_median_rel,"
          "distance_p95_rel,distance_target_median_rel,distance_target_p95_rel\n";
    ap << "class";
    for (const auto& l : setup.lightings) ap << "," << l;
    ap << "\n";
    for (const auto& l : setup.lightings) {
      per_lighting.push_back(compute_sign_metrics(frames_of(run, l), mc));
      const SignMetrics& m = per_lighting.back();
      os << l << "," << m.frames << "," << m.sign_free_frames << "," << m.distance_all.truths << "," << num(m.map50) << ","
         << num(m.map50_95) << "," << num(m.precision) << "," << num(m.recall) << "," << num(m.fp_per_sign_free_frame) << ","
         << num(m.distance_all.median_rel) << "," << num(m.distance_all.p95_rel) << "," << num(m.distance_target.median_rel)
         << "," << num(m.distance_target.p95_rel) << "\n";
    }
    os << "all," << all.frames << "," << all.sign_free_frames << "," << all.distance_all.truths << "," << num(all.map50) << ","
       << num(all.map50_95) << "," << num(all.precision) << "," << num(all.recall) << "," << num(all.fp_per_sign_free_frame)
       << "," << num(all.distance_all.median_rel) << "," << num(all.distance_all.p95_rel) << ","
       << num(all.distance_target.median_rel) << "," << num(all.distance_target.p95_rel) << "\n";
    for (int k = 0; k < n; ++k) {
      if (all.classes[static_cast<std::size_t>(k)].truths == 0) continue;
      ++ap_rows;
      ap << class_name(k);
      for (const auto& m : per_lighting) ap << "," << num(m.classes[static_cast<std::size_t>(k)].ap50);
      ap << "\n";
    }
    ap << "mAP@0.5";
    for (const auto& m : per_lighting) ap << "," << num(m.map50);
    ap << "\n";
    put(files, dir, "by_lighting.csv", os.str());
    put(files, dir, "ap_by_lighting.csv", ap.str());
  }

  // by distance: long format (every lighting, then all), and a wide table for the chart
  {
    std::ostringstream os, chart;
    os << "lighting,bin_lo_m,bin_hi_m,truths,detected,detection_rate,with_distance,median_rel,p95_rel,mean_signed_rel\n";
    auto rows = [&](const std::string& name, const SignMetrics& m) {
      for (std::size_t b = 0; b < m.distance_by_bin.size(); ++b) {
        const DistanceStats& s = m.distance_by_bin[b];
        os << name << "," << num(mc.distance_bins_m[b]) << "," << num(mc.distance_bins_m[b + 1]) << "," << s.truths << ","
           << s.detected << "," << num(s.truths ? double(s.detected) / s.truths : kNaN) << "," << s.with_distance << ","
           << num(s.median_rel) << "," << num(s.p95_rel) << "," << num(s.mean_signed_rel) << "\n";
      }
    };
    for (std::size_t l = 0; l < setup.lightings.size(); ++l) rows(setup.lightings[l], per_lighting[l]);
    rows("all", all);
    chart << "bin_mid_m,bin";
    for (const auto& l : setup.lightings) chart << ",rate_" << l;
    chart << ",rate_all,median_pct,p95_pct\n";
    for (std::size_t b = 0; b < all.distance_by_bin.size(); ++b) {
      chart << num(0.5 * (mc.distance_bins_m[b] + mc.distance_bins_m[b + 1])) << ","
            << bin_label(mc.distance_bins_m[b], mc.distance_bins_m[b + 1]);
      auto rate = [&](const DistanceStats& s) { return num(s.truths ? 100.0 * s.detected / s.truths : kNaN); };
      for (const auto& m : per_lighting) chart << "," << rate(m.distance_by_bin[b]);
      const DistanceStats& s = all.distance_by_bin[b];
      chart << "," << rate(s) << "," << num(100 * s.median_rel) << "," << num(100 * s.p95_rel) << "\n";
    }
    put(files, dir, "by_distance.csv", os.str());
    put(files, dir, "distance_chart.csv", chart.str());
  }

  // timing (the only non-deterministic file)
  {
    std::ostringstream os;
    os << "frame,lighting,detect_ms\n";
    for (std::size_t i = 0; i < run.frames.size(); ++i)
      os << run.frames[i].frame << "," << run.frames[i].lighting << "," << num(run.detect_ms[i], 4) << "\n";
    put(files, dir, "timing.csv", os.str());
  }

  // summary.md
  {
    std::ostringstream md;
    md << "# Sign detection: " << run.name << " (" << run.backend << ")\n\n"
       << all.frames << " frames (" << all.sign_free_frames << " sign-free) under " << setup.lightings.size()
       << " lightings; operating threshold " << fixed(mc.score_threshold, 2) << ", IoU " << fixed(mc.match_iou, 2) << ".\n\n"
       << "| | value |\n|---|---|\n"
       << "| mAP@0.5 | " << fixed(all.map50, 3) << " |\n| mAP@0.5:0.95 | " << fixed(all.map50_95, 3) << " |\n"
       << "| precision / recall | " << fixed(all.precision, 3) << " / " << fixed(all.recall, 3) << " |\n"
       << "| false positives per sign-free frame | " << fixed(all.fp_per_sign_free_frame, 4) << " |\n"
       << "| distance error, median / p95 (all) | " << fixed(100 * all.distance_all.median_rel, 1) << " % / "
       << fixed(100 * all.distance_all.p95_rel, 1) << " % |\n"
       << "| distance error, median / p95 (" << fixed(mc.target_min_m, 1) << "-" << fixed(mc.target_max_m, 1) << " m) | "
       << fixed(100 * all.distance_target.median_rel, 1) << " % / " << fixed(100 * all.distance_target.p95_rel, 1) << " % |\n"
       << "| detector time per frame, median (not deterministic) | " << fixed(ms, 2) << " ms |\n\n"
       << "## Per class\n\n| class | truths | ignored | AP@0.5 | AP@0.5:0.95 | precision | recall | TP | FP | FN |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& k : all.classes)
      md << "| " << class_name(k.class_id) << " | " << k.truths << " | " << k.ignored << " | " << fixed(k.ap50, 3) << " | "
         << fixed(k.ap50_95, 3) << " | " << fixed(k.precision, 3) << " | " << fixed(k.recall, 3) << " | " << k.tp << " | " << k.fp
         << " | " << k.fn << " |\n";
    md << "\n## By lighting\n\n| lighting | frames | mAP@0.5 | mAP@0.5:0.95 | precision | recall | FP / sign-free frame | "
          "distance median / p95 |\n|---|---|---|---|---|---|---|---|\n";
    for (std::size_t l = 0; l < setup.lightings.size(); ++l) {
      const SignMetrics& m = per_lighting[l];
      md << "| " << setup.lightings[l] << " | " << m.frames << " | " << fixed(m.map50, 3) << " | " << fixed(m.map50_95, 3) << " | "
         << fixed(m.precision, 3) << " | " << fixed(m.recall, 3) << " | " << fixed(m.fp_per_sign_free_frame, 4) << " | "
         << fixed(100 * m.distance_all.median_rel, 1) << " % / " << fixed(100 * m.distance_all.p95_rel, 1) << " % |\n";
    }
    md << "\n## By true distance (all lightings)\n\n| distance (m) | truths | detected | distance median / p95 | mean signed |\n"
          "|---|---|---|---|---|\n";
    for (std::size_t b = 0; b < all.distance_by_bin.size(); ++b) {
      const DistanceStats& s = all.distance_by_bin[b];
      md << "| " << bin_label(mc.distance_bins_m[b], mc.distance_bins_m[b + 1]) << " | " << s.truths << " | " << s.detected << " | "
         << fixed(100 * s.median_rel, 1) << " % / " << fixed(100 * s.p95_rel, 1) << " % | " << fixed(100 * s.mean_signed_rel, 1)
         << " % |\n";
    }
    put(files, dir, "summary.md", md.str());
  }

  // examples.png: a row per example pose, a column per lighting
  if (!run.examples.empty()) {
    const std::size_t cols = setup.lightings.size();
    const std::size_t rows = (run.examples.size() + cols - 1) / cols;
    const cv::Size cell = run.examples.front().size();
    cv::Mat sheet(int(rows) * (cell.height + 18), int(cols) * (cell.width + 4), CV_8UC3, cv::Scalar(255, 255, 255));
    // examples come in plan order: lighting-major, so example k is lighting k / rows, pose k % rows
    for (std::size_t k = 0; k < run.examples.size(); ++k) {
      const std::size_t c = k / rows, r = k % rows;
      const int x = int(c) * (cell.width + 4), y = int(r) * (cell.height + 18);
      run.examples[k].copyTo(sheet(cv::Rect(x, y + 16, cell.width, cell.height)));
      const std::string label = setup.lightings[std::min(c, cols - 1)] + ", frame " + std::to_string(run.example_frames[k]);
      cv::putText(sheet, label, {x + 2, y + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    std::vector<uchar> bytes;
    if (!cv::imencode(".png", sheet, bytes)) throw std::runtime_error("cannot encode examples.png");
    put(files, dir, "examples.png", std::string(bytes.begin(), bytes.end()));
  }

  // charts
  static const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"};
  {
    std::ostringstream gp;
    gp << "# AP@0.5 per class per lighting (aurigasim eval signs); regenerate: gnuplot ap_by_lighting.gp (in this folder)\n"
       << "set terminal pngcairo size 1300,560 enhanced font 'Sans,11'\n"
       << "if (!exists(\"outfile\")) outfile = 'ap_by_lighting.png'\nset output outfile\n"
       << "set datafile separator ','\nset datafile missing ''\n"
       << "set title 'AP@0.5 per class and lighting: " << run.name << " (" << run.backend << ")' noenhanced\n"
       << "set style data histogram\nset style histogram cluster gap 1\nset style fill solid 0.85 border -1\nset boxwidth 0.9\n"
       << "set yrange [0:1.05]\nset ylabel 'AP@0.5' noenhanced\nset grid ytics\nset key outside right top noenhanced\n"
       // fixed ranges: a run without any score (no truth, nothing found) still gives a chart
       << "set xrange [-0.6:" << ap_rows - 0.4 << "]\n"
       << "set xtics rotate by -30 noenhanced\n"
       << "plot ";
    for (std::size_t l = 0; l < setup.lightings.size(); ++l)
      gp << (l ? ", \\\n     " : "") << "'ap_by_lighting.csv' using " << (l + 2) << (l == 0 ? ":xtic(1)" : "") << " title columnheader("
         << (l + 2) << ") lc rgb '" << colours[l % 7] << "'";
    gp << "\n";
    put(files, dir, "ap_by_lighting.gp", gp.str());
    run_gnuplot(dir / "ap_by_lighting.gp", dir / "ap_by_lighting.png");
    files.push_back(dir / "ap_by_lighting.png");
  }
  {
    const std::size_t L = setup.lightings.size();
    double error_top_pct = 0;  // the error panel's range: 10 % with no error to show
    for (const DistanceStats& b : all.distance_by_bin)
      if (!std::isnan(b.p95_rel)) error_top_pct = std::max(error_top_pct, 100 * b.p95_rel);
    error_top_pct = error_top_pct > 0 ? 1.15 * error_top_pct : 10.0;
    std::ostringstream gp;
    gp << "# detection rate and distance error by true distance (aurigasim eval signs); regenerate: gnuplot distance.gp\n"
       << "set terminal pngcairo size 1300,520 enhanced font 'Sans,11'\n"
       << "if (!exists(\"outfile\")) outfile = 'distance.png'\nset output outfile\n"
       << "set datafile separator ','\nset datafile missing ''\nset grid ytics\nset key top right noenhanced\n"
       << "set style data linespoints\nset xrange [0:" << num(mc.distance_bins_m.back()) << "]\n"
       << "set multiplot layout 1,2 title 'Signs by true distance: " << run.name << " (" << run.backend << ")' noenhanced\n"
       << "set title 'Detection rate (IoU 0.5, operating threshold)'\nset xlabel 'true distance (m), bin centres'\nset ylabel '%'\n"
       << "set yrange [0:105]\nplot ";
    for (std::size_t l = 0; l < L; ++l)
      gp << (l ? ", \\\n     " : "") << "'distance_chart.csv' every ::1 using 1:" << (l + 3) << " title '" << setup.lightings[l] << "' lw 2 pt 7 lc rgb '" << colours[l % 7] << "'";
    gp << "\nset title 'Relative distance error of the detected signs (all lightings)'\nset ylabel '|error| / distance (%)'\n"
       << "set yrange [0:" << num(error_top_pct) << "]\nplot 'distance_chart.csv' every ::1 using 1:" << (L + 4) << " title 'median' lw 2 pt 7 lc rgb '#1f77b4', \\\n"
       << "     '' every ::1 using 1:" << (L + 5) << " title 'p95' lw 2 pt 5 lc rgb '#d62728'\n"
       << "unset multiplot\n";
    put(files, dir, "distance.gp", gp.str());
    run_gnuplot(dir / "distance.gp", dir / "distance.png");
    files.push_back(dir / "distance.png");
  }
  return files;
}

std::vector<fs::path> write_sign_comparison(const std::vector<SignEvalRun>& runs, const SignEvalSetup& setup, const fs::path& dir) {
  if (runs.size() < 2) throw std::invalid_argument("eval signs --compare: needs two models");
  for (const auto& r : runs)
    if (r.frames.size() != runs.front().frames.size())
      throw std::invalid_argument("eval signs --compare: the runs did not see the same frames");
  fs::create_directories(dir);
  std::vector<fs::path> files;
  const SignMetricsConfig& mc = setup.metrics;
  // points: every matched detection with a distance
  std::ostringstream pts, rate;
  pts << "model,lighting,true_m,pred_m\n";
  for (const auto& r : runs)
    for (const auto& f : r.frames) {
      const SignFrameMatches m = match_frame(f, mc);
      for (std::size_t g = 0; g < f.truth.size(); ++g) {
        const int p = m.truth[g].truth_to_prediction;
        if (p < 0 || f.truth[g].ignore || !f.predictions[static_cast<std::size_t>(p)].has_distance) continue;
        pts << r.name << "," << f.lighting << "," << num(f.truth[g].distance_m) << ","
            << num(f.predictions[static_cast<std::size_t>(p)].distance_m) << "\n";
      }
    }
  // detection rate per bin: one column per (lighting, model)
  rate << "bin_mid_m";
  std::vector<std::vector<SignMetrics>> metrics(setup.lightings.size());
  for (std::size_t l = 0; l < setup.lightings.size(); ++l)
    for (const auto& r : runs) {
      rate << "," << setup.lightings[l] << "_" << r.name;
      metrics[l].push_back(compute_sign_metrics(frames_of(r, setup.lightings[l]), mc));
    }
  rate << "\n";
  for (std::size_t b = 0; b + 1 < mc.distance_bins_m.size(); ++b) {
    rate << num(0.5 * (mc.distance_bins_m[b] + mc.distance_bins_m[b + 1]));
    for (const auto& per : metrics)
      for (const auto& m : per) {
        const DistanceStats& s = m.distance_by_bin[b];
        rate << "," << num(s.truths ? 100.0 * s.detected / s.truths : kNaN);
      }
    rate << "\n";
  }
  put(files, dir, "fig10b_points.csv", pts.str());
  put(files, dir, "fig10b_rate.csv", rate.str());

  static const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  const std::size_t L = setup.lightings.size();
  const double dmax = mc.distance_bins_m.back();
  std::ostringstream gp;
  gp << "# Fig. 10B: predicted against true distance, and detection rate by distance, per lighting\n"
     << "# (aurigasim eval signs --compare); regenerate: gnuplot fig10b.gp (in this folder)\n"
     << "set terminal pngcairo size " << 380 * L + 80 << ",820 enhanced font 'Sans,10'\n"
     << "if (!exists(\"outfile\")) outfile = 'fig10b.png'\nset output outfile\n"
     << "set datafile separator ','\nset datafile missing ''\nset grid\nset key top left noenhanced\n"
     << "set multiplot layout 2," << L << " title 'Fig. 10B: single-camera sign distance, ";
  for (std::size_t k = 0; k < runs.size(); ++k) gp << (k ? " vs " : "") << runs[k].name;
  gp << "' noenhanced font ',13'\n";
  for (std::size_t l = 0; l < L; ++l) {
    gp << "set title '" << setup.lightings[l] << "' noenhanced\nset xlabel 'true distance (m)'\nset ylabel 'predicted distance (m)'\n"
       << "set xrange [0:" << dmax << "]\nset yrange [0:" << dmax * 1.2 << "]\nset size ratio 0\n"
       << "plot x title 'ideal' lc rgb '#888888' dt 2";
    for (std::size_t k = 0; k < runs.size(); ++k)
      gp << ", \\\n     'fig10b_points.csv' every ::1 using (strcol(1) eq '" << runs[k].name << "' && strcol(2) eq '"
         << setup.lightings[l] << "' ? $3 : NaN):4 with points pt 7 ps 0.6 lc rgb '" << colours[k % 4] << "' title '"
         << runs[k].name << "'";
    gp << "\n";
  }
  for (std::size_t l = 0; l < L; ++l) {
    gp << "set title '" << setup.lightings[l] << ": detection rate' noenhanced\nset xlabel 'true distance (m), bin centres'\n"
       << "set key bottom right noenhanced\n"
       << "set ylabel 'detected (%)'\nset xrange [0:" << dmax << "]\nset yrange [0:105]\nplot ";
    for (std::size_t k = 0; k < runs.size(); ++k)
      gp << (k ? ", \\\n     " : "") << "'fig10b_rate.csv' every ::1 using 1:" << (2 + l * runs.size() + k)
         << " with linespoints lw 2 pt 7 lc rgb '" << colours[k % 4] << "' title '" << runs[k].name << "'";
    gp << "\n";
  }
  gp << "unset multiplot\n";
  put(files, dir, "fig10b.gp", gp.str());
  run_gnuplot(dir / "fig10b.gp", dir / "fig10b.png");
  files.push_back(dir / "fig10b.png");
  return files;
}

}  // namespace auriga::sim
