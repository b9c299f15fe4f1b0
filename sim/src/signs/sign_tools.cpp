// Training the classic detector from a YOLO dataset, and the distance calibration.
#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "auriga/sim/signs.hpp"

namespace auriga::sim {


stack::ClassicSignModel train_classic_signs(const YoloDataset& d, const ClassicTrainOptions& o,
                                            stack::ClassicTrainReport* report) {
  std::vector<const YoloItem*> items;
  for (const auto& s : o.splits) {
    const auto it = d.splits.find(s);
    if (it == d.splits.end()) throw DatasetError(d.data_yaml.string() + ": has no `" + s + "` split");
    for (const auto& item : it->second) items.push_back(&item);
  }
  if (o.max_images > 0 && static_cast<int>(items.size()) > o.max_images) items.resize(static_cast<std::size_t>(o.max_images));
  if (items.empty()) throw DatasetError(d.data_yaml.string() + ": no images in the training split(s)");
  // our generator's manifest.csv lists the boxes it left unlabelled (too small, occluded): they
  // are neither signs to learn nor background
  std::map<std::string, std::vector<cv::Rect2f>> unlabelled;
  if (std::ifstream man(d.root / "manifest.csv"); man) {
    std::string line;
    std::getline(man, line);
    std::vector<std::string> head;
    auto split = [](const std::string& l) {
      std::vector<std::string> f;
      std::stringstream ss(l);
      std::string x;
      while (std::getline(ss, x, ',')) f.push_back(x);
      return f;
    };
    head = split(line);
    auto col = [&](const char* n) { return static_cast<int>(std::find(head.begin(), head.end(), n) - head.begin()); };
    const int ci = col("image"), cx0 = col("x0"), cy0 = col("y0"), cx1 = col("x1"), cy1 = col("y1"), cl = col("labelled");
    const int nh = static_cast<int>(head.size());
    if (ci < nh && cx0 < nh && cy0 < nh && cx1 < nh && cy1 < nh && cl < nh) {
      while (std::getline(man, line)) {
        const auto f = split(line);
        if (static_cast<int>(f.size()) < nh || f[static_cast<std::size_t>(cl)] != "0") continue;
        const float x0 = std::stof(f[static_cast<std::size_t>(cx0)]), y0 = std::stof(f[static_cast<std::size_t>(cy0)]);
        const float x1 = std::stof(f[static_cast<std::size_t>(cx1)]), y1 = std::stof(f[static_cast<std::size_t>(cy1)]);
        unlabelled[f[static_cast<std::size_t>(ci)]].emplace_back(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
      }
    }
  }
  stack::ClassicSignTrainer trainer(d.names, o.train);
  int done = 0;
  for (const YoloItem* item : items) {
    const cv::Mat img = cv::imread(item->image.string(), cv::IMREAD_COLOR);
    if (img.empty()) throw DatasetError(item->image.string() + ": cannot decode the image");
    std::vector<stack::LabelledBox> boxes;
    for (const auto& b : read_yolo_labels(item->label, static_cast<int>(d.names.size()))) {
      stack::LabelledBox lb;
      lb.class_id = b.class_id;
      lb.box = cv::Rect2f(static_cast<float>((b.cx - b.w / 2) * img.cols), static_cast<float>((b.cy - b.h / 2) * img.rows),
                          static_cast<float>(b.w * img.cols), static_cast<float>(b.h * img.rows));
      const bool cut = lb.box.x <= 1.0f || lb.box.y <= 1.0f || lb.box.x + lb.box.width >= img.cols - 1.0f ||
                       lb.box.y + lb.box.height >= img.rows - 1.0f;
      lb.ignore = cut || lb.box.height < o.ignore_below_px;
      boxes.push_back(lb);
    }
    if (const auto it = unlabelled.find(item->image.lexically_relative(d.root).generic_string()); it != unlabelled.end())
      for (const auto& r : it->second) boxes.push_back({.class_id = -1, .box = r, .ignore = true});
    trainer.add_image(img, boxes);
    if (o.progress) o.progress(++done, static_cast<int>(items.size()));
  }
  return trainer.train(report);
}

// ---------------------------------------------------------------------------------------------
// distance
// ---------------------------------------------------------------------------------------------

namespace {

// least squares of h = a u + c with u = 1 / (z + b); returns the sum of squared residuals
double fit_linear(const std::vector<SignHeightSample>& s, double b, double& a, double& c) {
  double su = 0, sh = 0, suu = 0, suh = 0;
  int n = 0;
  for (const auto& x : s) {
    if (!x.fit) continue;
    const double u = 1.0 / (x.z_m + b);
    su += u;
    sh += x.height_px;
    suu += u * u;
    suh += u * x.height_px;
    ++n;
  }
  const double den = n * suu - su * su;
  if (n < 3 || std::abs(den) < 1e-12) {
    a = 0;
    c = 0;
    return 1e300;
  }
  a = (n * suh - su * sh) / den;
  c = (sh - a * su) / n;
  double r = 0;
  for (const auto& x : s)
    if (x.fit) {
      const double e = a / (x.z_m + b) + c - x.height_px;
      r += e * e;
    }
  return r;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

stack::SignDistanceCurve fit_sign_distance_curve(const std::vector<SignHeightSample>& samples) {
  double zmin = 1e9;
  for (const auto& s : samples)
    if (s.fit) zmin = std::min(zmin, s.z_m);
  if (zmin > 1e8) throw std::invalid_argument("sign distance fit: no samples");
  // b > -zmin keeps the pole of the curve behind every sample; golden-section on the residual
  double lo = -0.95 * zmin, hi = 2.0;
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = 0, c = 0;
  auto cost = [&](double b) { return fit_linear(samples, b, a, c); };
  // coarse scan first (the residual need not be unimodal over the whole range)
  double best_b = lo, best = 1e300;
  for (int k = 0; k <= 60; ++k) {
    const double b = lo + (hi - lo) * k / 60.0;
    const double r = cost(b);
    if (r < best) {
      best = r;
      best_b = b;
    }
  }
  double x0 = std::max(lo, best_b - (hi - lo) / 60.0), x1 = std::min(hi, best_b + (hi - lo) / 60.0);
  for (int it = 0; it < 80; ++it) {
    const double m1 = x1 - g * (x1 - x0), m2 = x0 + g * (x1 - x0);
    if (cost(m1) < cost(m2))
      x1 = m2;
    else
      x0 = m1;
  }
  stack::SignDistanceCurve curve;
  curve.b = (x0 + x1) / 2;
  cost(curve.b);
  curve.a = a;
  curve.c = c;
  return curve;
}

SignDistanceCalibration calibrate_sign_distance(const render::RendererConfig& rc, const SignDistanceCalibrationOptions& o) {
  if (!(o.min_m > 0 && o.max_m > o.min_m && o.step_m > 0))
    throw std::invalid_argument("calibrate sign-distance: need 0 < min < max and step > 0");
  const render::CameraModel cam(rc.camera);
  const double cam_z = rc.camera.mount_z_m;
  SignDistanceCalibration out;
  // one renderer per sign type and light state, the object at the origin facing -x, the car moved
  for (int type = 0; type < 12; ++type) {
    tracks::Prop p;
    p.id = 1;
    p.yaw_rad = std::numbers::pi;
    if (type < 9) {
      p.kind = tracks::PropKind::Sign;
      p.sign = static_cast<tracks::SignType>(type);
      p.length_m = 0.06;
      p.width_m = 0.06;
      p.height_m = cam_z;  // BFMC: the face centre ~20 cm high, the camera's height
    } else {
      p.kind = tracks::PropKind::TrafficLight;
      p.light = static_cast<tracks::LightMode>(type - 9);
    }
    render::Renderer r(rc, render::build_props_scene({p}, rc.scene, {0.0, 0.0}));
    int k = 0;
    for (double z = o.min_m; z <= o.max_m + 1e-9; z += o.step_m, ++k) {
      for (double lat : o.laterals_m) {
        render::VehiclePose pose;
        pose.x_m = -(rc.camera.mount_x_m + z);
        pose.y_m = -lat - rc.camera.mount_y_m;
        const render::FrameTruth t = r.truth(pose);
        if (t.signs.size() != 1) continue;
        const auto& b = t.signs[0];
        if (b.truncated) continue;  // cut by the image edge: its height is not the sign's
        SignHeightSample s;
        s.class_id = sign_class_id(b);
        s.z_m = z;
        s.lateral_m = lat;
        s.distance_m = std::hypot(z, lat);
        s.height_px = b.box.height;
        s.fit = k % 2 == 0;
        if (o.detector) {
          const cv::Mat frame = r.render(pose, 0);
          const auto dets = o.detector->detect(frame, 0.0);
          const auto it = std::find_if(dets.begin(), dets.end(), [&](const stack::SignDetection& d) {
            return (cv::Rect2f(b.box) & d.box).area() > 0.3f * d.box.area();
          });
          if (it == dets.end()) continue;
          s.height_px = it->box.height;
        }
        out.samples.push_back(s);
      }
    }
  }
  out.model.calibration_height_px = rc.camera.height_px;
  out.model.fx = cam.fx();
  out.model.cx = cam.cx();
  for (int cls = 0; cls < stack::kSignClassCount; ++cls) {
    std::vector<SignHeightSample> of_class;
    for (const auto& s : out.samples)
      if (s.class_id == cls && s.fit) of_class.push_back(s);
    if (of_class.size() < 6)
      throw std::invalid_argument("calibrate sign-distance: fewer than 6 boxes of " +
                                  std::string(stack::sign_class_names()[static_cast<std::size_t>(cls)]) + " measured");
    out.model.curves[static_cast<std::size_t>(cls)] = fit_sign_distance_curve(of_class);
  }
  out.model.min_distance_m = 0.05;
  out.model.max_distance_m = 2.0 * o.max_m;
  std::vector<double> fit_err, held_err;
  for (const auto& s : out.samples) {
    stack::SignDetection d;
    d.class_id = s.class_id;
    // a box centred where the sign projects (only the height and bearing matter)
    const double u = out.model.cx - s.lateral_m / s.z_m * out.model.fx;
    d.box = cv::Rect2f(static_cast<float>(u - 1), 0.0f, 2.0f, static_cast<float>(s.height_px));
    stack::estimate_distance(out.model, cv::Size(rc.camera.width_px, rc.camera.height_px), d);
    out.estimate_m.push_back(d.distance_m);
    (s.fit ? fit_err : held_err).push_back(std::abs(d.distance_m - s.distance_m) / s.distance_m);
  }
  out.median_rel_error_fit = quantile(fit_err, 0.5);
  out.p95_rel_error_fit = quantile(fit_err, 0.95);
  out.median_rel_error_held = quantile(held_err, 0.5);
  out.p95_rel_error_held = quantile(held_err, 0.95);
  return out;
}

}  // namespace auriga::sim
