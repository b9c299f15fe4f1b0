// aurigasim run / plot / sweep / merge / compare / scenario-doc
#include <unistd.h>

#include <algorithm>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "auriga/sim/compare.hpp"
#include "auriga/sim/runner.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/sim/sweep.hpp"
#include "auriga/tracks/io.hpp"
#include "commands.hpp"

namespace auriga::app {

namespace fs = std::filesystem;

namespace {

void print_summary(const sim::Scenario& s, const sim::RunResult& r, bool quiet) {
  if (quiet) return;
  const auto& m = r.metrics;
  std::printf("%s: %.1f s, rms %.2f cm, max %.2f cm, p95 %.2f cm, departures %d, collisions %d, %.2f m driven, "
              "%.1fx real time\n",
              s.name.c_str(), m.duration_s, 100 * m.rms_lateral_m, 100 * m.max_lateral_m, 100 * m.p95_lateral_m,
              m.lane_departures, m.collisions, m.distance_m, m.timing.real_time_factor);
  if (!r.out_dir.empty()) std::printf("outputs in %s/\n", r.out_dir.string().c_str());
}

struct RunOpts {
  std::string scenario;
  std::string out;
  std::vector<std::string> set;
  bool video = false;
  bool quiet = false;
};

void run_cmd(const RunOpts& o) {
  const sim::Scenario s = sim::load_scenario(o.scenario, o.set);
  sim::RunOptions opt;
  opt.out_dir = o.out.empty() ? fs::path("out") / s.name : fs::path(o.out);
  opt.base_dir = fs::path(o.scenario).parent_path();
  opt.progress = !o.quiet && std::getenv("CI") == nullptr;
  if (o.video) opt.video = true;
  print_summary(s, sim::run_scenario(s, opt), o.quiet);
}

struct PlotOpts {
  std::vector<std::string> runs;
  std::string out;
  std::string title = "Distance from the midline";
  std::vector<std::string> labels;
};

std::string folder_name(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

// a run's legend label: the name in its scenario.yaml, else the folder's name
std::string run_label(const fs::path& run) {
  const fs::path yaml = run / "scenario.yaml";
  if (fs::exists(yaml)) {
    try {
      const YAML::Node root = YAML::LoadFile(yaml.string());
      if (root.IsMap() && root["name"] && root["name"].IsScalar() && !root["name"].Scalar().empty())
        return root["name"].Scalar();
    } catch (const YAML::Exception&) {
    }
  }
  return folder_name(run);
}

void plot_cmd(const PlotOpts& o) {
  if (o.labels.size() > o.runs.size())
    throw std::invalid_argument("plot: " + std::to_string(o.labels.size()) + " --label for " +
                                std::to_string(o.runs.size()) + " runs");
  std::vector<std::pair<std::string, fs::path>> runs;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < o.runs.size(); ++i) {
    const fs::path csv = fs::path(o.runs[i]) / "timeseries.csv";
    if (!fs::exists(csv)) throw std::invalid_argument("plot: " + csv.string() + ": no such file (a run folder?)");
    names.push_back(run_label(o.runs[i]));
  }
  for (std::size_t i = 0; i < o.runs.size(); ++i) {
    std::string label = i < o.labels.size() ? o.labels[i] : names[i];
    // two runs of one scenario (a sweep, an override) are told apart by their folders
    if (i >= o.labels.size() && std::count(names.begin(), names.end(), names[i]) > 1)
      label += " (" + folder_name(o.runs[i]) + ")";
    runs.emplace_back(label, fs::path(o.runs[i]) / "timeseries.csv");
  }
  // shade by the first run's road curvature
  std::vector<sim::TickRecord> shading;
  {
    std::ifstream in(runs.front().second);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      sim::TickRecord r;
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      if (cells.size() < 10) continue;
      r.t_s = std::stod(cells[0]);
      r.curvature_1pm = std::stod(cells[9]);
      shading.push_back(r);
    }
  }
  sim::write_midline_figure(runs, shading, o.out, o.title);
  std::printf("wrote %s (and %s)\n", o.out.c_str(), fs::path(o.out).replace_extension(".gp").c_str());
}

struct SweepOpts {
  std::string file;
  std::string out;
  int jobs = 0;
  bool resume = false;
  std::string shard;
};

void sweep_cmd(const SweepOpts& o) {
  const sim::SweepPlan plan = sim::load_sweep(o.file);
  sim::SweepOptions opt;
  opt.out_dir = o.out.empty() ? fs::path("out") / "sweeps" / plan.config.name : fs::path(o.out);
  opt.executable = fs::read_symlink("/proc/self/exe");
  opt.jobs = o.jobs;
  opt.resume = o.resume;
  opt.progress_bar = isatty(STDERR_FILENO) && std::getenv("CI") == nullptr;
  if (!o.shard.empty()) {
    const auto slash = o.shard.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("");
      opt.shard_index = std::stoi(o.shard.substr(0, slash));
      opt.shard_count = std::stoi(o.shard.substr(slash + 1));
    } catch (const std::exception&) {
      throw std::invalid_argument("--shard " + o.shard + ": expected I/N, e.g. 1/4");
    }
    (void)sim::shard_runs(plan.runs, opt.shard_index, opt.shard_count);  // checks the range
  }
  const auto outcomes = sim::run_sweep(plan, opt);
  int failed = 0;
  for (const auto& oc : outcomes) failed += !oc.ok;
  std::printf("sweep %s: %zu runs, %d failed; results in %s/results.csv\n", plan.config.name.c_str(),
              outcomes.size(), failed, opt.out_dir.c_str());
}

struct CompareOpts {
  std::string baseline, candidate, out;
  std::string max_rms_increase = "10%";
};

void compare_cmd(const CompareOpts& o) {
  sim::CompareOptions opt;
  opt.max_rms_increase = sim::parse_rms_increase(o.max_rms_increase);
  opt.out_dir = o.out;
  const auto r = sim::compare_runs(o.baseline, o.candidate, opt);
  // echo the reading, so a threshold is never taken silently in another sense than meant
  std::printf("threshold: rms_lateral_m may rise by at most %g %% of the baseline (--max-rms-increase %s)\n\n",
              100.0 * opt.max_rms_increase, o.max_rms_increase.c_str());
  std::cout << r.table_markdown;
  if (!r.passed) throw CheckFailed("compare: the candidate regressed against the baseline");
}

struct BenchOpts {
  std::string scenario;
  double seconds = 10.0;
  std::vector<std::string> set;
};

// Real-time factor of the closed loop at 640x480 and 320x240, with each stage's share.
void bench_cmd(const BenchOpts& o) {
  const char* lp = std::getenv("LP_NUM_THREADS");
  std::printf("closed-loop benchmark: %.0f s simulated per resolution, one scenario; llvmpipe threads: %s\n",
              o.seconds, lp ? lp : "default (one per core; LP_NUM_THREADS=0 renders on the calling thread)");
  std::printf("%-9s %8s %9s %9s %9s %9s %9s %9s %14s\n", "camera", "RTF", "physics", "render", "percep.",
              "control", "record", "other", "beyond/render");
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{640, 480}, {320, 240}}) {
    // a scenario with signs on runs twice in one sitting: as given, then with signs off
    double rtf_signs = 0.0, ms_per_sign_frame = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::string> set = o.set;
      set.push_back("camera.width_px=" + std::to_string(w));
      set.push_back("camera.height_px=" + std::to_string(h));
      set.push_back("duration_s=" + std::to_string(o.seconds));
      if (pass == 1) set.push_back("stack.signs.enabled=false");
      sim::Scenario s = o.scenario.empty() ? sim::load_scenario_text("name: bench\n", "<bench>", set)
                                           : sim::load_scenario(o.scenario, set);
      const bool signs = s.stack.signs.enabled;
      if (pass == 1 && rtf_signs == 0.0) break;
      sim::Runner runner(s, o.scenario.empty() ? fs::path() : fs::path(o.scenario).parent_path());
      runner.run_to_end();
      const auto m = runner.metrics();
      const auto& t = m.timing;
      const double other = std::max(0.0, t.wall_s - t.physics_s - t.render_s - t.perception_s - t.control_s -
                                             t.recording_s);
      auto share = [&](double x) { return 100.0 * x / t.wall_s; };
      const double beyond = (t.wall_s - t.render_s) / t.render_s;
      std::printf("%4dx%-4d %7.1fx %8.1f%% %8.1f%% %8.1f%% %8.1f%% %8.1f%% %8.1f%% %13.0f%%%s\n", w, h,
                  t.real_time_factor, share(t.physics_s), share(t.render_s), share(t.perception_s),
                  share(t.control_s), share(t.recording_s), share(other), 100.0 * beyond,
                  signs ? "  signs on" : (pass == 1 ? "  signs off" : ""));
      if (signs) {
        rtf_signs = t.real_time_factor;
        ms_per_sign_frame = t.sign_frames ? 1e3 * t.signs_s / t.sign_frames : 0.0;
      } else if (pass == 1) {
        std::printf("          signs on / off real-time factor: %.2f (detector %.2f ms per frame it ran on)\n",
                    rtf_signs / t.real_time_factor, ms_per_sign_frame);
      }
    }
  }
  std::printf("targets: >= 8x real time at 640x480; loop cost beyond rendering < 30%% of rendering; with signs on "
              ">= 0.8x (classic) / 0.6x (yolo_onnx) of the signs-off factor\n");
}

}  // namespace

int run_default() {
  sim::Scenario s = sim::default_scenario();
  sim::RunOptions opt;
  opt.out_dir = fs::path("out") / s.name;
  opt.progress = std::getenv("CI") == nullptr;
  print_summary(s, sim::run_scenario(s, opt), false);
  return kOk;
}

void register_run(CLI::App& app) {
  {
    auto o = std::make_shared<RunOpts>();
    auto* c = app.add_subcommand("run", "Run one scenario in closed loop and write its outputs");
    c->add_option("scenario", o->scenario, "scenario YAML file")->required()->check(CLI::ExistingFile);
    c->add_option("--out", o->out, "output folder (default out/<name>)");
    c->add_option("--set", o->set, "override a key: --set stack.controller.k_angle=1.2 (repeatable)");
    c->add_flag("--video", o->video, "also write camera.mp4");
    c->add_flag("--quiet", o->quiet, "no progress line or summary");
    c->callback([o] { run_cmd(*o); });
  }
  {
    auto o = std::make_shared<PlotOpts>();
    auto* c = app.add_subcommand("plot", "Overlay the distance from the midline of several runs (the paper's Fig. 8)");
    c->add_option("runs", o->runs, "run folders")->required();
    c->add_option("--out", o->out, "PNG file (its .gp script goes beside it)")->required();
    c->add_option("--title", o->title, "figure title (default \"Distance from the midline\")");
    c->add_option("--label", o->labels, "legend label per run, repeatable, in the runs' order (default: each run's scenario name)");
    c->callback([o] { plot_cmd(*o); });
  }
  {
    auto o = std::make_shared<SweepOpts>();
    auto* c = app.add_subcommand("sweep", "Run a sweep of a base scenario over keys (parallel, shardable)");
    c->add_option("sweep", o->file, "sweep YAML file")->required()->check(CLI::ExistingFile);
    c->add_option("--out", o->out, "output folder (default out/sweeps/<name>)");
    c->add_option("--jobs,-j", o->jobs, "parallel runs (default: all cores)")->check(CLI::NonNegativeNumber);
    c->add_flag("--resume", o->resume, "skip runs that already finished");
    c->add_option("--shard", o->shard, "run the I-th of N disjoint slices: I/N");
    c->callback([o] { sweep_cmd(*o); });
  }
  {
    auto dirs = std::make_shared<std::vector<std::string>>();
    auto out = std::make_shared<std::string>();
    auto* c = app.add_subcommand("merge", "Join shard outputs into the result of a single-machine sweep");
    c->add_option("dirs", *dirs, "shard output folders")->required();
    c->add_option("--out", *out, "merged output folder")->required();
    c->callback([dirs, out] {
      std::vector<fs::path> d(dirs->begin(), dirs->end());
      sim::merge_sweeps(d, *out);
      std::printf("merged %zu shards into %s/results.csv\n", d.size(), out->c_str());
    });
  }
  {
    auto o = std::make_shared<CompareOpts>();
    auto* c = app.add_subcommand("compare", "Compare a candidate run with a baseline; exit 1 on regression");
    c->add_option("baseline", o->baseline, "baseline run folder or metrics.json")->required();
    c->add_option("candidate", o->candidate, "candidate run folder or metrics.json")->required();
    c->add_option("--max-rms-increase", o->max_rms_increase, "allowed rise of rms_lateral_m: a percentage (10%) or a fraction in (0, 1] (0.1); default 10%");
    c->add_option("--out", o->out, "folder for the overlay plots and compare.md");
    c->callback([o] { compare_cmd(*o); });
  }
  {
    auto o = std::make_shared<BenchOpts>();
    auto* c = app.add_subcommand("bench", "Measure the closed loop's real-time factor and stage shares");
    c->add_option("scenario", o->scenario, "scenario YAML file (default: the built-in default)");
    c->add_option("--seconds", o->seconds, "simulated seconds per resolution")->check(CLI::PositiveNumber);
    c->add_option("--set", o->set, "override a key (repeatable)");
    c->callback([o] { bench_cmd(*o); });
  }
  {
    auto* c = app.add_subcommand("scenario-doc", "Print the reference of every scenario key (docs/scenarios.md)");
    c->callback([] { std::cout << sim::scenario_reference_markdown(); });
  }
}

}  // namespace auriga::app
