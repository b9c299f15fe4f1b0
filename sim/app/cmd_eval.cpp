// aurigasim eval lanes: the lane-perception accuracy harness (sim/eval_lanes.hpp) and the
// paper's Fig. 7 (ribbon tracker against sliding windows on sharp curves).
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
  std::vector<std::string> lightings, trackers, turns, positions;
  bool quick = false;
  bool quiet = false;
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
    // a grid small enough for CI: every tracker, the extremes of each factor
    c.radii_m = {0.5, 1.0, 0.0};
    c.lightings = {"nominal", "dim"};
    c.laterals_m = {-0.10, 0.0, 0.10};
    c.headings_deg = {-15.0, 0.0, 15.0};
  }
  if (!o.radii.empty()) c.radii_m = o.radii;
  if (!o.lightings.empty()) c.lightings = o.lightings;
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
      if (r > 0 && sim::eval_road_exists(r, turn) && (smallest == 0 || r < smallest)) smallest = r;
    if (smallest == 0) continue;
    const fs::path f = fs::path(o.out) / (std::string("fig7_") + (turn > 0 ? "left" : "right") + ".png");
    write_png(f, sim::tracker_comparison(base, c, smallest, turn, sim::CurvePosition::Inside));
    files.push_back(f);
  }
  if (!o.quiet) {
    const auto all = sim::summarize(result, "all");
    std::cout << sim::summary_markdown(all, result.lookaheads_m);
    std::cout << result.rows.size() / c.trackers.size() << " frames; wrote";
    for (const auto& f : files) std::cout << " " << f.filename().string();
    std::cout << " in " << o.out << "\n";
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
  lanes->add_option("--radii", o->radii, "curve radii in m, 0 = straight (default 0.4 0.5 0.6 0.8 1 1.5 2 0)");
  lanes->add_option("--turns", o->turns, "left and/or right (default both)");
  lanes->add_option("--positions", o->positions, "entry and/or inside (default both)");
  lanes->add_option("--lightings", o->lightings, "lighting presets (default all five)");
  lanes->add_option("--laterals-cm", o->laterals_cm, "lateral offsets in cm, left positive (default -10 -5 0 5 10)");
  lanes->add_option("--headings-deg", o->headings_deg, "headings relative to the road in deg (default -15 -7.5 0 7.5 15)");
  lanes->add_option("--trackers", o->trackers, "ribbon, sliding_window, dbscan (default all)");
  lanes->add_flag("--quick", o->quick, "a small grid (radii 0.5 1 straight, nominal and dim, extremes of offset and heading)");
  lanes->add_flag("--quiet", o->quiet, "no progress and no summary on the terminal");
  lanes->add_option("--out", o->out, "output folder")->required();
  lanes->callback([o] { run_eval_lanes(*o); });
}

}  // namespace auriga::app
