// aurigasim train signs: the classic sign detector from a YOLO dataset.
// aurigasim calibrate sign-distance: the box-height curve of single-camera distance.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

#include "auriga/sim/scenario.hpp"
#include "auriga/sim/signs.hpp"
#include "auriga/sim/yolo_dataset.hpp"
#include "auriga/stack/signs_classic.hpp"
#include "commands.hpp"

namespace auriga::app {
namespace {
namespace fs = std::filesystem;

// the extension OpenCV's FileStorage writes the format by: .yml or .yaml, maybe .gz (the stack
// reads OpenCV YAML only: OpenCV 4.6's XML parser crashes on malformed files, stack/src/storage_guard.hpp)
std::string storage_ext(const fs::path& p) {
  const std::string name = p.filename().string();
  for (const char* e : {".yml.gz", ".yaml.gz", ".yml", ".yaml"}) {
    const std::string ext = e;
    if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0) return ext;
  }
  return "";
}

// a temporary name beside `out` with the same extension (OpenCV picks the format by it)
fs::path temp_beside(const fs::path& out) {
  const std::string ext = storage_ext(out);
  const std::string name = out.filename().string();
  fs::path t = out;
  t.replace_filename(name.substr(0, name.size() - ext.size()) + ".tmp" + std::to_string(::getpid()) + ext);
  return t;
}

void check_out_ext(const fs::path& out) {
  if (storage_ext(out).empty())
    throw std::invalid_argument(out.string() + ": expected a .yml or .yaml output file (optionally .gz; the stack reads OpenCV YAML only)");
  if (!out.parent_path().empty() && !fs::is_directory(out.parent_path()))
    throw std::invalid_argument(out.string() + ": its folder does not exist");
}

struct TrainOptions {
  std::string dataset;
  std::string out;
  std::vector<std::string> splits = {"train"};
  int trees = 120;
  int max_images = 0;
};

void run_train(const TrainOptions& o) {
  const fs::path out = o.out;
  check_out_ext(out);
  const sim::YoloDataset d = sim::load_yolo_dataset(o.dataset);
  sim::ClassicTrainOptions to;
  to.splits = o.splits;
  to.train.trees = o.trees;
  to.max_images = o.max_images;
  const bool tty = ::isatty(2);
  to.progress = [tty](int done, int total) {
    if (tty && (done % 50 == 0 || done == total)) std::fprintf(stderr, "\rtrain signs: %d / %d images", done, total);
  };
  stack::ClassicTrainReport rep;
  const stack::ClassicSignModel m = sim::train_classic_signs(d, to, &rep);
  if (tty) std::fprintf(stderr, "\n");
  const fs::path tmp = temp_beside(out);
  stack::save_classic_sign_model(m, tmp.string());
  fs::rename(tmp, out);
  std::printf("train signs: %d images, %d labelled boxes (%d with a proposal: %.1f %%), %d positives, %d background, "
              "train accuracy %.3f\n",
              rep.images, rep.truth_boxes, rep.boxes_with_proposal,
              rep.truth_boxes ? 100.0 * rep.boxes_with_proposal / rep.truth_boxes : 0.0, rep.positives, rep.negatives,
              rep.train_accuracy);
  for (std::size_t c = 0; c < m.names.size(); ++c)
    std::printf("  %-22s %6d positives\n", m.names[c].c_str(), rep.per_class[c]);
  std::printf("wrote %s\n", out.string().c_str());
}

struct DistanceOptions {
  std::string out;
  std::string scenario;
  std::string model;
  double min_m = 0.2, max_m = 2.5, step_m = 0.05;
  std::string samples_csv;
};

void run_distance(const DistanceOptions& o) {
  const fs::path out = o.out;
  check_out_ext(out);
  const sim::Scenario sc = o.scenario.empty() ? sim::default_scenario() : sim::load_scenario(o.scenario);
  render::RendererConfig rc = sim::renderer_config(sc);
  sim::SignDistanceCalibrationOptions co;
  co.min_m = o.min_m;
  co.max_m = o.max_m;
  co.step_m = o.step_m;
  std::unique_ptr<stack::SignDetector> det;
  if (!o.model.empty()) {
    stack::SignsConfig s = sc.stack.signs;
    s.enabled = true;
    s.model = o.model;
    if (fs::path(o.model).extension() == ".onnx") s.backend = stack::SignBackend::YoloOnnx;
    det = stack::make_sign_detector(s);
    co.detector = det.get();
  }
  const sim::SignDistanceCalibration cal = sim::calibrate_sign_distance(rc, co);
  const fs::path tmp = temp_beside(out);
  stack::save_sign_distance(cal.model, tmp.string());
  fs::rename(tmp, out);
  if (!o.samples_csv.empty()) {
    const fs::path csv = o.samples_csv;
    const fs::path ctmp2 = csv.string() + ".tmp" + std::to_string(::getpid());
    FILE* f = std::fopen(ctmp2.string().c_str(), "w");
    if (!f) throw std::invalid_argument(csv.string() + ": cannot write");
    std::fprintf(f, "class,z_m,lateral_m,distance_m,height_px,fit,estimate_m\n");
    for (std::size_t i = 0; i < cal.samples.size(); ++i) {
      const auto& s = cal.samples[i];
      std::fprintf(f, "%s,%.3f,%.3f,%.4f,%.2f,%d,%.4f\n", std::string(stack::sign_class_names()[static_cast<std::size_t>(s.class_id)]).c_str(), s.z_m, s.lateral_m, s.distance_m,
                   s.height_px, s.fit ? 1 : 0, cal.estimate_m[i]);
    }
    std::fclose(f);
    fs::rename(ctmp2, csv);
  }
  std::printf("calibrate sign-distance: %zu boxes (%s)\n", cal.samples.size(), det ? "detected boxes" : "truth boxes");
  for (int k = 0; k < stack::kSignClassCount; ++k) {
    const auto& c = cal.model.curves[static_cast<std::size_t>(k)];
    std::printf("  %-22s h = %8.3f / (z %+.4f) %+.3f px\n", std::string(stack::sign_class_names()[static_cast<std::size_t>(k)]).c_str(),
                c.a, c.b, c.c);
  }
  std::printf("  relative distance error: fitted median %.2f %% p95 %.2f %%, held out median %.2f %% p95 %.2f %%\nwrote %s\n",
              100 * cal.median_rel_error_fit, 100 * cal.p95_rel_error_fit, 100 * cal.median_rel_error_held,
              100 * cal.p95_rel_error_held, out.string().c_str());
}

}  // namespace

void register_signs(CLI::App& app) {
  auto* train = app.add_subcommand("train", "Train a detector");
  train->require_subcommand(1);
  auto to = std::make_shared<TrainOptions>();
  auto* ts = train->add_subcommand("signs", "Train the classic sign detector from a YOLO-format dataset");
  ts->add_option("dataset", to->dataset, "dataset folder or its data.yaml")->required();
  ts->add_option("--out", to->out, "model file (.yml or .yaml, optionally .gz)")->required();
  ts->add_option("--splits", to->splits, "splits to train on")->capture_default_str();
  ts->add_option("--trees", to->trees, "random forest size")->capture_default_str()->check(CLI::Range(1, 2000));
  ts->add_option("--max-images", to->max_images, "use at most this many images (0: all)")->check(CLI::Range(0, 100000000));
  ts->callback([to]() { run_train(*to); });

  CLI::App* cal = app.get_subcommand("calibrate");
  auto dop = std::make_shared<DistanceOptions>();
  auto* sd = cal->add_subcommand("sign-distance",
                                 "Fit single-camera sign distance: render signs at known distances, fit h = a/(z+b)+c");
  sd->add_option("--out", dop->out, "calibration file (.yml or .yaml, optionally .gz)")->required();
  sd->add_option("--scenario", dop->scenario, "take the camera from this scenario (default: the default scenario's)")
      ->check(CLI::ExistingFile);
  sd->add_option("--model", dop->model, "fit the heights of this detector's boxes (the paper's way); default: truth boxes")
      ->check(CLI::ExistingFile);
  sd->add_option("--min", dop->min_m, "nearest distance, m")->capture_default_str();
  sd->add_option("--max", dop->max_m, "farthest distance, m")->capture_default_str();
  sd->add_option("--step", dop->step_m, "distance step, m")->capture_default_str();
  sd->add_option("--samples", dop->samples_csv, "also write every measurement and its estimate (CSV)");
  sd->callback([dop]() { run_distance(*dop); });
}

}  // namespace auriga::app
