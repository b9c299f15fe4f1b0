// aurigasim eval lanes: the lane-perception accuracy harness (sim/eval_lanes.hpp) and the
// paper's Fig. 7 (ribbon tracker against sliding windows on sharp curves).
// aurigasim eval signs: sign detectors against rendered truth (sim/eval_signs_run.hpp) and,
// with --compare, the paper's Fig. 10B.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "auriga/sim/eval_lanes.hpp"
#include "auriga/sim/eval_signs_run.hpp"
#include "auriga/tracks/io.hpp"
#include "commands.hpp"
#include "png.hpp"

namespace auriga::app {
namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  std::string scenario;
  std::vector<std::string> set;
  std::vector<double> radii, laterals_cm, headings_deg;
  std::vector<std::string> lightings, trackers, turns, positions, layouts, features, appearances;
  bool quick = false;
  bool dashcam = false;
  bool quiet = false;
  std::vector<std::uint64_t> frames;
  std::string out;
};

stack::TrackerKind tracker_of(const std::string& name) {
  if (name == "ribbon") return stack::TrackerKind::Ribbon;
  if (name == "sliding_window") return stack::TrackerKind::SlidingWindow;
  if (name == "dbscan") return stack::TrackerKind::Dbscan;
  throw std::invalid_argument("eval lanes: --trackers: '" + name + "': known: ribbon, sliding_window, dbscan");
}

void run_eval_lanes(const EvalOptions& o) {
  const sim::Scenario base = o.scenario.empty() ? sim::load_scenario_text("name: eval\n", "<eval>", o.set)
                                                : sim::load_scenario(o.scenario, o.set);
  sim::LaneEvalConfig c;
  if (o.quick) {
    // a grid small enough for CI: every tracker, the extremes of each factor and its middle
    c.radii_m = {0.6, 1.0, 0.0};
    c.lightings = {"nominal", "dim"};
    c.laterals_m = {-0.10, 0.0, 0.10};
    c.headings_deg = {-15.0, 0.0, 15.0};
  }
  if (o.dashcam) {
    // the rendered dash-camera set (issue 17): the BFMC layout in white and in yellow paint and
    // every road feature, with every appearance feature on (asphalt, worn paint, shadows, the
    // bonnet masked), every lighting, poses a car keeping its lane takes
    c.layouts = {"bfmc", "bfmc_yellow"};
    c.features = sim::eval_feature_names();
    c.appearances = {"all"};
    c.radii_m = {0.7, 1.0, 1.5, 0.0};
    c.laterals_m = {-0.05, 0.0, 0.05};
    c.headings_deg = {-7.5, 0.0, 7.5};
  }
  if (!o.appearances.empty()) c.appearances = o.appearances;
  if (!o.radii.empty()) c.radii_m = o.radii;
  if (!o.lightings.empty()) c.lightings = o.lightings;
  if (!o.layouts.empty()) c.layouts = o.layouts;
  if (!o.features.empty()) c.features = o.features;
  c.picture_frames = o.frames;
  if (!o.laterals_cm.empty()) {
    c.laterals_m.clear();
    for (double v : o.laterals_cm) c.laterals_m.push_back(v / 100.0);
  }
  if (!o.headings_deg.empty()) c.headings_deg = o.headings_deg;
  if (!o.trackers.empty()) {
    c.trackers.clear();
    for (const auto& t : o.trackers) c.trackers.push_back(tracker_of(t));
  }
  if (!o.turns.empty()) {
    c.left_turns = c.right_turns = false;
    for (const auto& t : o.turns) {
      if (t == "left") c.left_turns = true;
      else if (t == "right") c.right_turns = true;
      else throw std::invalid_argument("eval lanes: --turns: '" + t + "': known: left, right");
    }
  }
  if (!o.positions.empty()) {
    c.positions.clear();
    for (const auto& p : o.positions) {
      if (p == "entry") c.positions.push_back(sim::CurvePosition::Entry);
      else if (p == "inside") c.positions.push_back(sim::CurvePosition::Inside);
      else throw std::invalid_argument("eval lanes: --positions: '" + p + "': known: entry, inside");
    }
  }
  sim::validate(c);
  const bool show = !o.quiet && isatty(STDERR_FILENO) && std::getenv("CI") == nullptr;
  const auto result = sim::evaluate_lanes(base, c, [&](std::size_t done, std::size_t total) {
    if (show && (done % 25 == 0 || done == total))
      std::fprintf(stderr, "\reval lanes: frame %zu / %zu", done, total);
  });
  if (show) std::fprintf(stderr, "\n");
  auto files = sim::write_lane_eval(result, o.out);

  // Fig. 7: per direction, the tightest turn evaluated, inside the curve
  for (int turn : {1, -1}) {
    if ((turn > 0 && !c.left_turns) || (turn < 0 && !c.right_turns)) continue;
    double smallest = 0;
    for (double r : c.radii_m)
      if (r > 0 && sim::eval_road_exists(r, turn) && sim::eval_turn_feasible(base, r) && (smallest == 0 || r < smallest))
        smallest = r;
    if (smallest == 0) continue;
    const fs::path f = fs::path(o.out) / (std::string("fig7_") + (turn > 0 ? "left" : "right") + ".png");
    write_png(f, sim::tracker_comparison(base, c, smallest, turn, sim::CurvePosition::Inside));
    files.push_back(f);
  }
  for (const auto& n : result.notes) std::cerr << "eval lanes: " << n << "\n";
  if (!o.quiet) {
    const auto all = sim::summarize(result, "all");
    std::cout << sim::summary_markdown(all, result.lookaheads_m);
    std::cout << result.rows.size() / c.trackers.size() << " frames; wrote";
    for (const auto& f : files) std::cout << " " << f.filename().string();
    std::cout << " in " << o.out << "\n";
  }
}

struct SignEvalOptions {
  std::string scenario;
  std::vector<std::string> set;
  std::string model, backend = "classic", names, distance, out;
  std::vector<std::string> compare, lightings;
  int frames = 0;
  int tracks = 0;
  std::uint64_t seed = 1;
  double threshold = 0.5;
  double min_score = 0.01;
  bool quick = false;
  bool quiet = false;
};

stack::SignBackend backend_of(const std::string& name) {
  if (name == "classic") return stack::SignBackend::Classic;
  if (name == "yolo_onnx") return stack::SignBackend::YoloOnnx;
  throw std::invalid_argument("eval signs: --backend: '" + name + "': known: classic, yolo_onnx");
}

// a model file that is not there is an error naming it before anything is rendered
void check_model_file(const std::string& model) {
  std::error_code ec;
  if (!fs::is_regular_file(model, ec))
    throw std::invalid_argument(model + ": no such model file (eval signs --model / --compare)");
}

std::unique_ptr<stack::SignDetector> load_detector(const SignEvalOptions& o, const std::string& model) {
  check_model_file(model);
  stack::SignsConfig c;
  c.enabled = true;
  c.backend = backend_of(o.backend);
  c.model = model;
  c.yolo.names = o.names;
  c.score_threshold = o.min_score;  // AP needs the low-score detections; --threshold is the operating point
  stack::validate(c);
  return stack::make_sign_detector(c);
}

void run_eval_signs(const SignEvalOptions& o) {
  const sim::Scenario base = o.scenario.empty() ? sim::load_scenario_text("name: eval\n", "<eval>", o.set)
                                                : sim::load_scenario(o.scenario, o.set);
  if (o.model.empty() == o.compare.empty())
    throw std::invalid_argument("eval signs: give --model FILE, or --compare NAME=FILE NAME=FILE");
  std::vector<std::pair<std::string, std::string>> models;  // (name, file)
  if (!o.model.empty()) models.emplace_back(fs::path(o.model).stem().string(), o.model);
  for (const std::string& c : o.compare) {
    const auto eq = c.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == c.size())
      throw std::invalid_argument("eval signs: --compare: '" + c + "': expected NAME=MODEL_FILE");
    const std::string name = c.substr(0, eq);
    if (name.find_first_of("/\\,' ") != std::string::npos)
      throw std::invalid_argument("eval signs: --compare: '" + name + "': a name is letters, digits, - and _");
    for (const auto& m : models)
      if (m.first == name) throw std::invalid_argument("eval signs: --compare: name '" + name + "' given twice");
    models.emplace_back(name, c.substr(eq + 1));
  }
  if (!o.compare.empty() && models.size() < 2) throw std::invalid_argument("eval signs: --compare needs two models");

  sim::SignEvalSetup setup;
  setup.seed = o.seed;
  if (o.quick) {
    // small enough for CI: every lighting, two roads
    setup.poses = 40;
    setup.tracks = 2;
  }
  if (o.frames > 0) setup.poses = o.frames;
  if (o.tracks > 0) setup.tracks = o.tracks;
  if (!o.lightings.empty()) setup.lightings = o.lightings;
  setup.metrics.score_threshold = o.threshold;
  sim::validate(setup);

  // every input is read before anything is rendered or written
  for (const auto& m : models) check_model_file(m.second);
  std::vector<std::unique_ptr<stack::SignDetector>> detectors;
  for (const auto& m : models) detectors.push_back(load_detector(o, m.second));
  std::unique_ptr<stack::SignDistanceModel> distance;
  if (!o.distance.empty()) distance = std::make_unique<stack::SignDistanceModel>(stack::load_sign_distance(o.distance));
  std::vector<sim::SignEvalModel> under_test;
  for (std::size_t k = 0; k < models.size(); ++k) under_test.push_back({models[k].first, detectors[k].get(), distance.get()});
  for (const auto& m : under_test) (void)sim::map_detector_classes(m.detector->class_names(), m.name);

  sim::SignEvalScenes scenes(base, setup);
  const bool show = !o.quiet && isatty(STDERR_FILENO) && std::getenv("CI") == nullptr;
  const auto runs = sim::evaluate_signs(scenes, under_test, [&](std::size_t done, std::size_t total) {
    if (show && (done % 10 == 0 || done == total)) std::fprintf(stderr, "\reval signs: frame %zu / %zu", done, total);
  });
  if (show) std::fprintf(stderr, "\n");
  std::vector<fs::path> files;
  if (runs.size() == 1) {
    files = sim::write_sign_eval(runs[0], scenes.plan(), setup, o.out);
  } else {
    for (const auto& r : runs) {
      auto f = sim::write_sign_eval(r, scenes.plan(), setup, fs::path(o.out) / r.name);
      files.insert(files.end(), f.begin(), f.end());
    }
    auto f = sim::write_sign_comparison(runs, setup, o.out);
    files.insert(files.end(), f.begin(), f.end());
  }
  if (!o.quiet) {
    for (const auto& r : runs) {
      const auto m = sim::compute_sign_metrics(r.frames, setup.metrics);
      std::vector<double> ms = r.detect_ms;
      std::printf("%s (%s): mAP@0.5 %.3f, mAP@0.5:0.95 %.3f, P %.3f, R %.3f, FP per sign-free frame %.4f, "
                  "distance median %.1f %% p95 %.1f %% (0.3-1.5 m), %.2f ms per frame (median)\n",
                  r.name.c_str(), r.backend.c_str(), m.map50, m.map50_95, m.precision, m.recall, m.fp_per_sign_free_frame,
                  100 * m.distance_target.median_rel, 100 * m.distance_target.p95_rel, sim::percentile(ms, 0.5));
    }
    std::printf("%zu frames; wrote %zu files in %s\n", scenes.plan().size(), files.size(), o.out.c_str());
  }
}

}  // namespace

void register_eval(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "Accuracy harnesses against rendered ground truth");
  eval->require_subcommand(1);
  auto o = std::make_shared<EvalOptions>();
  CLI::App* lanes = eval->add_subcommand("lanes", "Lane trackers against ground truth over radius, lighting, offset, heading");
  lanes->add_option("scenario", o->scenario, "scenario whose camera, renderer and stack lane config are used (default: built-in)")
      ->check(CLI::ExistingFile);
  lanes->add_option("--set", o->set, "override a scenario key (repeatable)");
  lanes->add_option("--radii", o->radii, "curve radii of the driving lane in m, 0 = straight (default 0.6 0.7 0.8 1 1.5 2 0; radii below the vehicle's smallest turning radius are left out)");
  lanes->add_option("--turns", o->turns, "left and/or right (default both)");
  lanes->add_option("--positions", o->positions, "entry and/or inside (default both)");
  lanes->add_option("--lightings", o->lightings, "lighting presets (default all five)");
  lanes->add_option("--layouts", o->layouts,
                    "lane layouts: bfmc single highway three_lanes lanes_030 lanes_045 bfmc_yellow (default bfmc)");
  lanes->add_option("--laterals-cm", o->laterals_cm, "lateral offsets in cm, left positive (default -10 -5 0 5 10)");
  lanes->add_option("--headings-deg", o->headings_deg, "headings relative to the road in deg (default -15 -7.5 0 7.5 15)");
  lanes->add_option("--trackers", o->trackers, "ribbon, sliding_window, dbscan (default all)");
  lanes->add_option("--features", o->features,
                    "paint that is not a lane marking, on the straight: none stop_line crosswalk parking highway_start (default none)");
  lanes->add_option("--frames", o->frames, "frame numbers (lanes.csv) whose camera overlay and bird's-eye view are written to frames/");
  lanes->add_option("--appearances", o->appearances,
                    "the road's look: plain asphalt worn shadows bonnet all (default plain; the bonnet is masked in the stack)");
  lanes->add_flag("--dashcam", o->dashcam,
                  "the rendered dash-camera set: BFMC layout in white and yellow paint, every road feature, appearance all, every lighting, "
                  "radii 0.7 1 1.5 and straight, offsets -5 0 5 cm, headings -7.5 0 7.5 deg");
  lanes->add_flag("--quick", o->quick, "a small grid: radii 0.6 1 and straight, nominal and dim light, offsets -10 0 10 cm, headings -15 0 15 deg");
  lanes->add_flag("--quiet", o->quiet, "no progress and no summary on the terminal");
  lanes->add_option("--out", o->out, "output folder")->required();
  lanes->callback([o] { run_eval_lanes(*o); });

  auto so = std::make_shared<SignEvalOptions>();
  CLI::App* signs = eval->add_subcommand(
      "signs", "Sign detectors against rendered truth: AP, mAP@0.5:0.95, P/R, confusion, distance error (Fig. 10B with --compare)");
  signs->add_option("scenario", so->scenario, "scenario whose camera, renderer and generator settings are used (default: built-in)")
      ->check(CLI::ExistingFile);
  signs->add_option("--set", so->set, "override a scenario key (repeatable)");
  signs->add_option("--model", so->model, "the detector's model file");
  signs->add_option("--compare", so->compare, "two models on the same frames, NAME=FILE NAME=FILE (Fig. 10B)");
  signs->add_option("--backend", so->backend, "classic or yolo_onnx (default classic)");
  signs->add_option("--names", so->names, "yolo_onnx: class names file (default: the model's sidecar .yaml)");
  signs->add_option("--distance", so->distance, "distance calibration (aurigasim calibrate sign-distance)");
  signs->add_option("--frames", so->frames, "poses, each rendered under every lighting (default 200; --quick 40)");
  signs->add_option("--tracks", so->tracks, "generated roads the poses are spread over (default 4; --quick 2)");
  signs->add_option("--seed", so->seed, "seed of the roads, signs and poses (default 1)");
  signs->add_option("--lightings", so->lightings, "lighting presets (default all five)");
  signs->add_option("--threshold", so->threshold, "operating score threshold for P/R, confusion, distance (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  signs->add_option("--min-score", so->min_score, "the detector keeps detections from this score, for AP (default 0.01)")
      ->check(CLI::Range(0.0, 1.0));
  signs->add_flag("--quick", so->quick, "40 poses on 2 roads (x 5 lightings)");
  signs->add_flag("--quiet", so->quiet, "no progress and no summary on the terminal");
  signs->add_option("--out", so->out, "output folder")->required();
  signs->callback([so] { run_eval_signs(*so); });
}

}  // namespace auriga::app
