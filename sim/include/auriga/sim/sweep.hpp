// Many runs of one base scenario: grids, lists and seeded random samples of any scenario key,
// repeats over seeds, parallel jobs, shards across machines, resume after an interruption.
//
// A run is `aurigasim run` in a child process, so a run that crashes is recorded with its
// error and the sweep goes on. Every run is deterministic and its id, values and seed depend
// only on the sweep file, never on --jobs or --shard: results.csv is the same however the
// sweep was cut.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace auriga::sim {

/// How one key varies.
struct VarySpec {
  std::string key;                  // scenario key path, e.g. "stack.controller.k_distance"
  std::vector<std::string> values;  // a list of values (YAML scalars), or
  double from = 0.0;                // a grid: `count` values evenly from `from` to `to`
  double to = 0.0;
  int count = 0;                    // grid size; 0 = not a grid
  double min = 0.0;                 // seeded random samples in [min, max] (uses `samples`)
  double max = 0.0;
  bool random = false;
};
template <class Ar>
void fields(Ar& ar, VarySpec& c) {
  ar("key", c.key, "scenario key path to vary");
  ar("values", c.values, "explicit list of values");
  ar("from", c.from, "", -1e9, 1e9, "grid: first value");
  ar("to", c.to, "", -1e9, 1e9, "grid: last value");
  ar("count", c.count, "", 0, 10000, "grid: number of values (0 = not a grid)");
  ar("random", c.random, "", 0, 1, "draw `samples` seeded uniform values in [min, max]");
  ar("min", c.min, "", -1e9, 1e9, "random: lower bound");
  ar("max", c.max, "", -1e9, 1e9, "random: upper bound");
}

enum class Goal { Minimize, Maximize };

/// A sweep file.
struct SweepConfig {
  std::string name = "sweep";
  std::string base;                 // base scenario file, relative to the sweep file
  std::vector<std::string> set;     // fixed overrides applied to every run ("key=value")
  std::vector<VarySpec> vary;       // crossed: grids and lists form a product; random keys are
                                    // drawn together `samples` times and crossed with it
  int samples = 0;                  // number of random samples (when any key is random)
  int repeats = 1;                  // runs per point, seeds seed, seed+1, ...
  std::uint64_t seed = 1;           // seed of the first repeat and of the random draws
  std::string metric = "rms_lateral_m";  // what best.yaml optimizes
  Goal goal = Goal::Minimize;
};
template <class Ar>
void fields(Ar& ar, SweepConfig& c) {
  ar("name", c.name, "name of the sweep");
  ar("base", c.base, "base scenario file, relative to this file");
  ar("set", c.set, "fixed overrides for every run (key=value)");
  ar("vary", c.vary, "keys to vary");
  ar("samples", c.samples, "", 0, 100000, "number of random samples");
  ar("repeats", c.repeats, "", 1, 1000, "runs per point (seeds seed, seed+1, ...)");
  ar("seed", c.seed, "", 0, 1.8e19, "seed of the first repeat and of the random draws");
  ar("metric", c.metric, "metric that best.yaml optimizes");
  ar.choice("goal", c.goal, {{"minimize", Goal::Minimize}, {"maximize", Goal::Maximize}}, "optimization direction");
}

/// One planned run.
struct PlannedRun {
  int index = 0;                         // 0-based, in plan order
  std::string id;                        // "r0007"
  std::vector<std::string> values;       // one per vary key, as YAML scalars
  int repeat = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;    // everything passed as --set, in order
};

/// The sweep file, resolved: its folder and its runs.
struct SweepPlan {
  SweepConfig config;
  std::filesystem::path sweep_file;
  std::filesystem::path base_scenario;   // absolute
  std::vector<PlannedRun> runs;
};

/// Loads and expands a sweep file. Throws ScenarioError with file:line:column on bad input.
SweepPlan load_sweep(const std::filesystem::path& file);
/// The same from text; `file` names it in errors and resolves a relative base.
SweepPlan load_sweep_text(const std::string& text, const std::filesystem::path& file);

/// The I-th (1-based) of N disjoint slices: runs whose index % N == I - 1.
std::vector<PlannedRun> shard_runs(const std::vector<PlannedRun>& runs, int shard_index, int shard_count);

/// Result of one run, as read back from its folder.
struct RunOutcome {
  PlannedRun run;
  bool ok = false;
  std::string error;                    // first line of the run's error when not ok
  std::vector<std::pair<std::string, double>> metrics;  // deterministic metrics, in metrics.json order
};

struct SweepOptions {
  std::filesystem::path out_dir;
  std::filesystem::path executable;     // the aurigasim binary that runs each scenario
  int jobs = 0;                         // 0 = all cores
  int shard_index = 1;                  // 1-based
  int shard_count = 1;
  bool resume = false;                  // skip runs that already finished
  bool progress_bar = false;            // a bar with ETA (a terminal); otherwise plain lines
};

/// Runs the (shard of the) sweep and writes results.csv (+ heatmap / line plot, best.yaml
/// for an unsharded sweep). Returns the outcomes in plan order.
std::vector<RunOutcome> run_sweep(const SweepPlan& plan, const SweepOptions& options);

/// Reads the outcome of one run from out_dir/runs/<id>/ (metrics.json or error.txt).
RunOutcome read_outcome(const std::filesystem::path& out_dir, const PlannedRun& run);

/// results.csv text: run, the varied keys, repeat, seed, status, error, every metric.
std::string results_csv(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes);

/// groups.csv text: one row per value of each list or grid key (in the sweep file's order),
/// with the runs that had that value: their count, how many failed, and of every metric over
/// the runs that finished its median, maximum and sum (a lighting's worst RMS, its departures).
std::string groups_csv(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes);

/// Writes results.csv, groups.csv, the plots (heatmap for two grid/list keys, line plot for one) and
/// best.yaml (the best run's resolved scenario) into out_dir.
void write_sweep_summary(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes,
                         const std::filesystem::path& out_dir);

/// Joins shard folders (each with sweep.yaml copied and runs/) into out_dir: copies runs/,
/// then writes the same summary a single-machine sweep writes.
void merge_sweeps(const std::vector<std::filesystem::path>& shard_dirs, const std::filesystem::path& out_dir);

}  // namespace auriga::sim
