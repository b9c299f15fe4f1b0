// Sweeps: plan expansion, shards, results.csv, merge (unit tests on fake run folders), and the
// aurigasim sweep / merge CLI on tiny closed-loop runs (heatmap, shards == single machine,
// --jobs independence, --resume after SIGKILL, a failing run recorded and the sweep going on).
#include "auriga/sim/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "auriga/render/lighting.hpp"
#include "auriga/sim/scenario.hpp"
#include "test_support.hpp"

extern char** environ;

namespace auriga::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

fs::path base_scenario() { return test::source_dir() / "scenarios" / "paper_fig8_full.yaml"; }

// ---------------------------------------------------------------- plan expansion

TEST(SweepPlan, GridCrossesKeysLastFastestWithRepeatsAndSeeds) {
  const fs::path dir = test::temp_dir("sweep_plan_grid");
  test::write_file(dir / "s.yaml", "name: g\nbase: " + base_scenario().string() +
                                 "\nset: [\"duration_s=2\"]\nseed: 7\nrepeats: 2\n"
                                 "vary:\n  - {key: stack.controller.k_distance, from: 1, to: 2, count: 3}\n"
                                 "  - {key: stack.controller.k_angle, values: [\"0.5\", \"0.7\"]}\n");
  const SweepPlan plan = load_sweep(dir / "s.yaml");
  ASSERT_EQ(plan.runs.size(), 3u * 2u * 2u);
  EXPECT_EQ(plan.base_scenario, base_scenario().lexically_normal());
  EXPECT_EQ(plan.runs[0].id, "r0000");
  EXPECT_EQ(plan.runs[11].id, "r0011");
  EXPECT_EQ(plan.runs[0].values, (std::vector<std::string>{"1.0", "0.5"}));
  EXPECT_EQ(plan.runs[2].values, (std::vector<std::string>{"1.0", "0.7"}));  // repeats first, then last key
  EXPECT_EQ(plan.runs[4].values, (std::vector<std::string>{"1.5", "0.5"}));
  EXPECT_EQ(plan.runs[11].values, (std::vector<std::string>{"2.0", "0.7"}));
  EXPECT_EQ(plan.runs[0].seed, 7u);
  EXPECT_EQ(plan.runs[1].seed, 8u);
  EXPECT_EQ(plan.runs[1].repeat, 1);
  const auto& ov = plan.runs[5].overrides;
  ASSERT_EQ(ov.size(), 5u);
  EXPECT_EQ(ov[0], "duration_s=2");
  EXPECT_EQ(ov[1], "stack.controller.k_distance=1.5");
  EXPECT_EQ(ov[2], "stack.controller.k_angle=0.5");
  EXPECT_EQ(ov[3], "seed=8");
  EXPECT_EQ(ov[4], "name=g_r0005");
}

TEST(SweepPlan, RandomSamplesAreSeededInRangeAndCrossedWithLists) {
  const fs::path dir = test::temp_dir("sweep_plan_random");
  const std::string text = "name: r\nbase: x.yaml\nsamples: 4\nseed: 3\nvary:\n"
                           "  - {key: sim.sensors.camera.rate_hz, values: [\"10\", \"30\"]}\n"
                           "  - {key: stack.controller.k_distance, random: true, min: 1, max: 3}\n"
                           "  - {key: stack.controller.k_angle, random: true, min: 0.2, max: 0.4}\n";
  test::write_file(dir / "a.yaml", text);
  test::write_file(dir / "b.yaml", text);
  const SweepPlan a = load_sweep(dir / "a.yaml");
  const SweepPlan b = load_sweep(dir / "b.yaml");
  EXPECT_EQ(a.base_scenario, (dir / "x.yaml").lexically_normal());  // relative to the sweep file
  ASSERT_EQ(a.runs.size(), 8u);
  std::set<std::string> distinct;
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].values, b.runs[i].values);  // same file, same draws
    const double kd = std::stod(a.runs[i].values[1]);
    const double ka = std::stod(a.runs[i].values[2]);
    EXPECT_GE(kd, 1.0);
    EXPECT_LE(kd, 3.0);
    EXPECT_GE(ka, 0.2);
    EXPECT_LE(ka, 0.4);
    distinct.insert(a.runs[i].values[1]);
  }
  EXPECT_EQ(distinct.size(), 4u);  // 4 draws, each crossed with both list values
  EXPECT_EQ(a.runs[0].values[1], a.runs[4].values[1]);
  EXPECT_EQ(a.runs[0].values[0], "10");
  EXPECT_EQ(a.runs[4].values[0], "30");
  // another seed, other draws
  test::write_file(dir / "c.yaml", "name: r\nbase: x.yaml\nsamples: 4\nseed: 4\nvary:\n"
                             "  - {key: stack.controller.k_distance, random: true, min: 1, max: 3}\n");
  EXPECT_NE(load_sweep(dir / "c.yaml").runs[0].values[0], a.runs[0].values[1]);
}

TEST(SweepPlan, BadFilesAreRejectedWithTheField) {
  const fs::path dir = test::temp_dir("sweep_plan_bad");
  auto message = [&](const std::string& body) -> std::string {
    test::write_file(dir / "bad.yaml", body);
    try {
      load_sweep(dir / "bad.yaml");
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_NE(message("name: x\nvary: []\n").find("base"), std::string::npos);
  EXPECT_NE(message("base: a.yaml\nvary:\n  - {key: k, values: [\"1\"], from: 0, to: 1, count: 2}\n")
                .find("exactly one of"),
            std::string::npos);
  EXPECT_NE(message("base: a.yaml\nvary:\n  - {key: k, random: true, min: 0, max: 1}\n").find("samples"),
            std::string::npos);
  EXPECT_NE(message("base: a.yaml\nsamples: 3\nvary:\n  - {key: k, values: [\"1\"]}\n").find("samples"),
            std::string::npos);
  EXPECT_NE(message("base: a.yaml\nvary:\n  - {key: k, random: true, min: 2, max: 1}\nsamples: 2\n").find("max"),
            std::string::npos);
  EXPECT_NE(message("base: a.yaml\nrepeats: 0\n").find("repeats"), std::string::npos);
  EXPECT_NE(message("base: a.yaml\nvary:\n  - {values: [\"1\"]}\n").find("key"), std::string::npos);
  EXPECT_NE(message("base: a.yaml\nvary:\n  - {key: a, from: 0, to: 1, count: 10000}\n"
                    "  - {key: b, from: 0, to: 1, count: 10000}\n")
                .find("vary: the plan has 1e+08 runs (values x grids x samples x repeats): at most 100000"),
            std::string::npos)
      << "expanded in memory: an error, not an out-of-memory kill";
  EXPECT_EQ(message("base: a.yaml\nrepeats: 2\nrepeats: 3\n"),
            (dir / "bad.yaml").string() + ":3:1: repeats: duplicate key (first at " + (dir / "bad.yaml").string() + ":2:1)");
}

TEST(SweepPlan, ShardsAreDisjointAndCoverThePlan) {
  std::vector<PlannedRun> runs(25);
  for (int i = 0; i < 25; ++i) runs[i].index = i;
  for (int n : {1, 2, 3, 7, 25, 30}) {
    std::vector<int> seen(25, 0);
    for (int s = 1; s <= n; ++s)
      for (const auto& r : shard_runs(runs, s, n)) seen[r.index] += 1;
    for (int i = 0; i < 25; ++i) EXPECT_EQ(seen[i], 1) << "run " << i << " with " << n << " shards";
  }
  EXPECT_THROW(shard_runs(runs, 0, 2), std::invalid_argument);
  EXPECT_THROW(shard_runs(runs, 3, 2), std::invalid_argument);
  EXPECT_THROW(shard_runs(runs, 1, 0), std::invalid_argument);
}

// Issue 17: the closed loop on every lane layout over 10 generator seeds in every lighting
// preset; the shipped sweeps are that plan (docs/results.md has their table)
TEST(SweepPlan, ShippedLayoutSweepsCrossEveryLightingPresetWithTenSeeds) {
  int files = 0;
  for (const char* name : {"single_lane", "lanes_030", "lanes_045", "highway", "three_lanes"}) {
    const SweepPlan plan =
        load_sweep(test::source_dir() / "scenarios" / "sweeps" / (std::string("layout_") + name + ".yaml"));
    ASSERT_EQ(plan.config.vary.size(), 2u) << name;
    EXPECT_EQ(plan.config.vary[0].key, "lighting.preset") << name;
    EXPECT_EQ(plan.config.vary[0].values, render::lighting_preset_names()) << name;
    EXPECT_EQ(plan.config.vary[1].key, "track.seed") << name;
    EXPECT_EQ(plan.config.vary[1].values.size(), 10u) << name;
    EXPECT_EQ(plan.runs.size(), 50u) << name;
    ++files;
  }
  EXPECT_EQ(files, 5);
}

// ---------------------------------------------------------------- outcomes, results.csv, merge

SweepPlan two_key_plan(const fs::path& dir) {
  test::write_file(dir / "s.yaml", "name: fake\nbase: " + base_scenario().string() +
                                 "\nvary:\n  - {key: stack.controller.k_distance, from: 1, to: 3, count: 3}\n"
                                 "  - {key: stack.controller.k_angle, from: 0.5, to: 1.0, count: 2}\n");
  return load_sweep(dir / "s.yaml");
}

// what `aurigasim run` leaves: metrics.json (with timings) and scenario.yaml, or error.txt
void fake_run(const fs::path& out, const PlannedRun& r, bool fail) {
  const fs::path d = out / "runs" / r.id;
  if (fail) {
    test::write_file(d / "error.txt", "exit status 2: stack.controller.k_distance = -1: must be >= 0\nmore\n");
    return;
  }
  const double rms = 0.01 * (r.index + 1);
  test::write_file(d / "metrics.json", "{\"rms_lateral_m\": " + std::to_string(rms) +
                                     ", \"lane_departures\": 0, \"completed\": true, \"real_time_factor\": 1.3, "
                                     "\"timing\": {\"wall_s\": 2.5}}");
  test::write_file(d / "scenario.yaml", "name: fake_" + r.id + "\n");
}

TEST(SweepResults, CsvHasValuesStatusErrorAndDeterministicMetricsOnly) {
  const fs::path dir = test::temp_dir("sweep_results_csv");
  const SweepPlan plan = two_key_plan(dir);
  ASSERT_EQ(plan.runs.size(), 6u);
  std::vector<RunOutcome> outcomes;
  for (const auto& r : plan.runs) {
    if (r.index != 4) fake_run(dir, r, r.index == 2);
    outcomes.push_back(read_outcome(dir, r));
  }
  EXPECT_TRUE(outcomes[0].ok);
  EXPECT_FALSE(outcomes[2].ok);
  EXPECT_EQ(outcomes[2].error, "exit status 2: stack.controller.k_distance = -1: must be >= 0");
  EXPECT_EQ(outcomes[4].error, "not run");
  const auto lines = lines_of(results_csv(plan, outcomes));
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_EQ(lines[0],
            "run,stack.controller.k_distance,stack.controller.k_angle,repeat,seed,status,error,rms_lateral_m,"
            "lane_departures,completed");
  EXPECT_EQ(lines[1], "r0000,1.0,0.5,0,1,ok,,0.01,0.0,1.0");
  EXPECT_EQ(cells_of(lines[3])[5], "failed");
  // commas in the error would break the columns
  EXPECT_EQ(cells_of(lines[3]).size(), 10u);
  EXPECT_EQ(cells_of(lines[3])[6], "exit status 2: stack.controller.k_distance = -1: must be >= 0");
  EXPECT_EQ(cells_of(lines[5])[6], "not run");
}

TEST(SweepResults, MergeOfShardFoldersEqualsTheSingleSummary) {
  const fs::path dir = test::temp_dir("sweep_merge_fake");
  const SweepPlan plan = two_key_plan(dir / "plan");
  // the single-machine folder
  std::vector<RunOutcome> all;
  for (const auto& r : plan.runs) {
    fake_run(dir / "single", r, r.index == 3);
    all.push_back(read_outcome(dir / "single", r));
  }
  write_sweep_summary(plan, all, dir / "single");
  // two shards, each with its copy of sweep.yaml, as run_sweep writes it
  for (int s = 1; s <= 2; ++s) {
    const fs::path sd = dir / ("shard" + std::to_string(s));
    test::write_file(sd / "sweep.yaml", YamlWriter::write(plan.config));
    for (const auto& r : shard_runs(plan.runs, s, 2)) fake_run(sd, r, r.index == 3);
  }
  merge_sweeps({dir / "shard2", dir / "shard1"}, dir / "merged");  // order does not matter
  EXPECT_EQ(test::read_file(dir / "merged" / "results.csv"), test::read_file(dir / "single" / "results.csv"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "heatmap.png"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "runs" / "r0005" / "metrics.json"));
  // best.yaml: the lowest rms is r0000
  const std::string best = test::read_file(dir / "merged" / "best.yaml");
  EXPECT_NE(best.find("r0000"), std::string::npos);
  EXPECT_NE(best.find("name: fake_r0000"), std::string::npos);
  EXPECT_EQ(best, test::read_file(dir / "single" / "best.yaml"));
  // a shard of another sweep is refused
  test::write_file(dir / "other" / "sweep.yaml", "name: other\nbase: x.yaml\n");
  EXPECT_THROW(merge_sweeps({dir / "shard1", dir / "other"}, dir / "bad"), std::invalid_argument);
  EXPECT_THROW(merge_sweeps({}, dir / "bad"), std::invalid_argument);
}

// why: the layout sweeps cross lighting presets (names) with track seeds; gnuplot cannot place
// a name on an axis, so a heatmap over a name key failed the whole sweep after its last run
TEST(SweepResults, HeatmapOverANameKeyPlacesTheNamesInFileOrder) {
  const fs::path dir = test::temp_dir("sweep_heatmap_names");
  test::write_file(dir / "s.yaml", "name: n\nbase: " + base_scenario().string() +
                                 "\nvary:\n  - {key: lighting.preset, values: [nominal, dim, low_sun_glare]}\n"
                                 "  - {key: track.seed, values: [1, 2, 10]}\n");
  const SweepPlan plan = load_sweep(dir / "s.yaml");
  std::vector<RunOutcome> outcomes;
  for (const auto& r : plan.runs) {
    fake_run(dir, r, false);
    outcomes.push_back(read_outcome(dir, r));
  }
  ASSERT_NO_THROW(write_sweep_summary(plan, outcomes, dir));
  EXPECT_TRUE(fs::exists(dir / "heatmap.png"));
  const auto lines = lines_of(test::read_file(dir / "heatmap.csv"));
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[0], "lighting.preset,track.seed,rms_lateral_m,x_position,y_position");
  // the name's position is its place in the file (dim 1, not its alphabetical 0); the seed
  // axis is numeric, so seed 10 sits at 10
  bool dim_10 = false;
  for (const auto& l : lines) dim_10 = dim_10 || (l.rfind("dim,10,", 0) == 0 && l.substr(l.size() - 4) == ",1,2");
  EXPECT_TRUE(dim_10) << test::read_file(dir / "heatmap.csv");
  const std::string gp = test::read_file(dir / "heatmap.gp");
  EXPECT_NE(gp.find("set xtics ('nominal' 0, 'dim' 1, 'low_sun_glare' 2)"), std::string::npos) << gp;
  EXPECT_NE(gp.find("using 4:2:3"), std::string::npos) << gp;
  EXPECT_EQ(gp.find("set ytics ("), std::string::npos) << gp;
}

// groups.csv: a lighting's runs over all seeds in one row, so "every run in every lighting"
// reads off it (departures summed, worst RMS as the max)
TEST(SweepResults, GroupsSummarizeEveryValueOfEveryKey) {
  const fs::path dir = test::temp_dir("sweep_groups");
  const SweepPlan plan = two_key_plan(dir);  // k_distance 1, 2, 3 x k_angle 0.5, 1.0; rms 0.01 * (index + 1)
  std::vector<RunOutcome> outcomes;
  for (const auto& r : plan.runs) {
    fake_run(dir, r, r.index == 5);
    outcomes.push_back(read_outcome(dir, r));
  }
  const auto lines = lines_of(groups_csv(plan, outcomes));
  ASSERT_EQ(lines.size(), 1u + 3u + 2u);
  EXPECT_EQ(lines[0],
            "key,value,runs,failed,rms_lateral_m.median,rms_lateral_m.max,rms_lateral_m.sum,lane_departures.median,"
            "lane_departures.max,lane_departures.sum,completed.median,completed.max,completed.sum");
  // k_distance 1.0: runs 0 and 1 (rms 0.01, 0.02)
  EXPECT_EQ(lines[1], "stack.controller.k_distance,1.0,2,0,0.015,0.02,0.03,0.0,0.0,0.0,1.0,1.0,2.0");
  // k_distance 3.0: run 5 failed, run 4 alone counts
  EXPECT_EQ(lines[3], "stack.controller.k_distance,3.0,2,1,0.05,0.05,0.05,0.0,0.0,0.0,1.0,1.0,1.0");
  // k_angle 0.5: runs 0, 2, 4 (rms 0.01, 0.03, 0.05)
  EXPECT_EQ(lines[4], "stack.controller.k_angle,0.5,3,0,0.03,0.05,0.09,0.0,0.0,0.0,1.0,1.0,3.0");
  EXPECT_EQ(cells_of(lines[5])[3], "1");
  write_sweep_summary(plan, outcomes, dir);
  EXPECT_EQ(test::read_file(dir / "groups.csv"), groups_csv(plan, outcomes));
}

TEST(SweepResults, MaximizeGoalPicksTheLargest) {
  const fs::path dir = test::temp_dir("sweep_best_max");
  test::write_file(dir / "s.yaml", "name: m\nbase: x.yaml\nmetric: rms_lateral_m\ngoal: maximize\n"
                             "vary:\n  - {key: stack.controller.k_distance, values: [\"1\", \"2\", \"3\"]}\n");
  const SweepPlan plan = load_sweep(dir / "s.yaml");
  std::vector<RunOutcome> outcomes;
  for (const auto& r : plan.runs) {
    fake_run(dir, r, false);
    outcomes.push_back(read_outcome(dir, r));
  }
  write_sweep_summary(plan, outcomes, dir);
  EXPECT_NE(test::read_file(dir / "best.yaml").find("name: fake_r0002"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "line.png"));  // one key: a line plot
  EXPECT_FALSE(fs::exists(dir / "heatmap.png"));
}

// A stand-in for `aurigasim run`: writes metrics.json = k_distance, crashes (SIGSEGV) on
// k_distance 2.0, exits 2 with a message on 3.0, and counts its calls per run folder.
fs::path fake_runner(const fs::path& dir) {
  const fs::path exe = dir / "fake-aurigasim";
  test::write_file(exe,
             "#!/bin/bash\nout=''; kd=''\n"
             "while [ $# -gt 0 ]; do case \"$1\" in --out) out=\"$2\"; shift 2;;\n"
             "  --set) case \"$2\" in stack.controller.k_distance=*) kd=\"${2#*=}\";; esac; shift 2;;\n"
             "  *) shift;; esac; done\n"
             "mkdir -p \"$out\"; echo x >> \"$out/calls\"\n"
             "if [ \"$kd\" = 2.0 ]; then echo 'about to crash'; kill -SEGV $$; fi\n"
             "if [ \"$kd\" = 3.0 ]; then echo 'k_distance = 3.0: rejected, really' >&2; exit 2; fi\n"
             "echo 'name: fake' > \"$out/scenario.yaml\"\n"
             "echo \"{\\\"rms_lateral_m\\\": $kd, \\\"real_time_factor\\\": 9}\" > \"$out/metrics.json\"\n");
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

int calls(const fs::path& out, const std::string& id) {
  return static_cast<int>(lines_of(test::read_file(out / "runs" / id / "calls")).size());
}

TEST(SweepRun, CrashAndErrorAreRecordedTheSweepGoesOnAndResumeRerunsOnlyThose) {
  const fs::path dir = test::temp_dir("sweep_run_fake");
  test::write_file(dir / "s.yaml", "name: f\nbase: x.yaml\nvary:\n"
                             "  - {key: stack.controller.k_distance, from: 1, to: 5, count: 5}\n");
  const SweepPlan plan = load_sweep(dir / "s.yaml");
  SweepOptions opt;
  opt.out_dir = dir / "out";
  opt.executable = fake_runner(dir);
  opt.jobs = 2;
  const auto outcomes = run_sweep(plan, opt);
  ASSERT_EQ(outcomes.size(), 5u);
  EXPECT_TRUE(outcomes[0].ok);
  EXPECT_FALSE(outcomes[1].ok);
  EXPECT_EQ(outcomes[1].error, "crashed with signal 11: about to crash");
  EXPECT_FALSE(outcomes[2].ok);
  EXPECT_EQ(outcomes[2].error, "exit status 2: k_distance = 3.0: rejected, really");
  EXPECT_TRUE(outcomes[3].ok);
  EXPECT_TRUE(outcomes[4].ok);
  const std::string first = test::read_file(opt.out_dir / "results.csv");
  EXPECT_NE(first.find("r0001,2.0,0,1,failed,crashed with signal 11"), std::string::npos) << first;
  EXPECT_NE(first.find("r0004,5.0,0,1,ok,,5.0"), std::string::npos) << first;
  EXPECT_NE(first.find("failed,exit status 2: k_distance = 3.0: rejected; really,"), std::string::npos)
      << first;  // no commas inside a cell
  EXPECT_EQ(first.find("real_time_factor"), std::string::npos);
  EXPECT_TRUE(fs::exists(opt.out_dir / "line.png"));
  EXPECT_NE(test::read_file(opt.out_dir / "best.yaml").find("r0000"), std::string::npos);

  // --resume: finished runs are skipped, the failed ones run again, same table
  opt.resume = true;
  opt.jobs = 1;
  run_sweep(plan, opt);
  for (const char* id : {"r0000", "r0003", "r0004"}) EXPECT_EQ(calls(opt.out_dir, id), 1) << id;
  for (const char* id : {"r0001", "r0002"}) EXPECT_EQ(calls(opt.out_dir, id), 2) << id;
  EXPECT_EQ(test::read_file(opt.out_dir / "results.csv"), first);
  // without --resume everything runs again
  opt.resume = false;
  run_sweep(plan, opt);
  EXPECT_EQ(calls(opt.out_dir, "r0000"), 2);
  EXPECT_EQ(test::read_file(opt.out_dir / "results.csv"), first);
  // --resume into the folder of another sweep is refused (its finished runs would be stale)
  test::write_file(dir / "t.yaml", "name: f\nbase: x.yaml\nvary:\n"
                             "  - {key: stack.controller.k_distance, from: 1, to: 5, count: 4}\n");
  opt.resume = true;
  EXPECT_THROW(run_sweep(load_sweep(dir / "t.yaml"), opt), std::invalid_argument);
}

TEST(SweepRun, AMissingExecutableIsAFailedRunNotACrashOfTheSweep) {
  const fs::path dir = test::temp_dir("sweep_run_noexe");
  test::write_file(dir / "s.yaml", "name: f\nbase: x.yaml\nvary:\n  - {key: a, values: [\"1\", \"2\"]}\n");
  SweepOptions opt;
  opt.out_dir = dir / "out";
  opt.executable = dir / "does-not-exist";
  const auto outcomes = run_sweep(load_sweep(dir / "s.yaml"), opt);
  ASSERT_EQ(outcomes.size(), 2u);
  for (const auto& o : outcomes) {
    EXPECT_FALSE(o.ok);
    EXPECT_NE(o.error.find("cannot start"), std::string::npos) << o.error;
  }
}

// ---------------------------------------------------------------- the CLI on tiny closed-loop runs

// Tiny runs: 1.5 s at 320x240, no plots. 5 x 5 = 25 runs.
const char* kTinySet =
    "set: [\"duration_s=1.5\", \"camera.width_px=320\", \"camera.height_px=240\", \"outputs.plot=false\", "
    "\"outputs.track_png=false\"]\n";

fs::path write_grid_sweep(const fs::path& dir) {
  test::write_file(dir / "grid.yaml", "name: tiny_grid\nbase: " + base_scenario().string() + "\n" + kTinySet +
                                    "vary:\n  - {key: stack.controller.k_distance, from: 1.0, to: 5.0, count: 5}\n"
                                    "  - {key: stack.controller.k_angle, from: 0.5, to: 2.5, count: 5}\n");
  return dir / "grid.yaml";
}

struct Child {
  pid_t pid = -1;
};

// Starts argv in its own process group (so the whole sweep can be killed), output to log.
Child spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  Child c;
  const int rc = posix_spawn(&c.pid, argv[0], &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) c.pid = -1;
  return c;
}

int wait_for(const Child& c) {
  int status = 0;
  if (c.pid <= 0 || waitpid(c.pid, &status, 0) != c.pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& log) { return wait_for(spawn(args, log)); }

std::string exe() { return AURIGASIM_EXE; }

int ok_rows(const fs::path& csv) {
  int n = 0;
  for (const auto& line : lines_of(test::read_file(csv)))
    if (cells_of(line).size() > 5 && cells_of(line)[5] == "ok") ++n;
  return n;
}

int finished_runs(const fs::path& out) {
  int n = 0;
  if (!fs::exists(out / "runs")) return 0;
  for (const auto& e : fs::directory_iterator(out / "runs")) n += fs::exists(e.path() / "metrics.json");
  return n;
}

TEST(SweepCli, GridOf25WithHeatmapAndTwoShardsMergedAreIdentical) {
  setenv("CI", "1", 1);
  const fs::path dir = test::temp_dir("sweep_cli_grid");
  const fs::path sweep = write_grid_sweep(dir);
  // the single-machine sweep on two jobs
  ASSERT_EQ(run({exe(), "sweep", sweep.string(), "--jobs", "2", "--out", (dir / "single").string()},
                dir / "single.log"),
            0)
      << test::read_file(dir / "single.log");
  const fs::path csv = dir / "single" / "results.csv";
  ASSERT_TRUE(fs::exists(csv));
  EXPECT_EQ(lines_of(test::read_file(csv)).size(), 26u);
  EXPECT_EQ(ok_rows(csv), 25) << test::read_file(csv);
  EXPECT_TRUE(fs::exists(dir / "single" / "heatmap.png"));
  EXPECT_TRUE(fs::exists(dir / "single" / "heatmap.gp"));
  EXPECT_EQ(lines_of(test::read_file(dir / "single" / "heatmap.csv")).size(), 26u);
  EXPECT_TRUE(fs::exists(dir / "single" / "best.yaml"));
  EXPECT_TRUE(fs::exists(dir / "single" / "runs" / "r0024" / "timeseries.csv"));
  // every metric but the timings is in the table, and they differ between gains
  const auto header = cells_of(lines_of(test::read_file(csv))[0]);
  EXPECT_NE(std::find(header.begin(), header.end(), "rms_lateral_m"), header.end());
  EXPECT_EQ(std::find(header.begin(), header.end(), "real_time_factor"), header.end());

  // the same sweep as two shards run at the same time on one job each, then merged
  const Child s1 = spawn({exe(), "sweep", sweep.string(), "--shard", "1/2", "--jobs", "1", "--out",
                          (dir / "shard1").string()},
                         dir / "shard1.log");
  const Child s2 = spawn({exe(), "sweep", sweep.string(), "--shard", "2/2", "--jobs", "1", "--out",
                          (dir / "shard2").string()},
                         dir / "shard2.log");
  ASSERT_EQ(wait_for(s1), 0) << test::read_file(dir / "shard1.log");
  ASSERT_EQ(wait_for(s2), 0) << test::read_file(dir / "shard2.log");
  EXPECT_EQ(ok_rows(dir / "shard1" / "results.csv"), 13);
  EXPECT_EQ(ok_rows(dir / "shard2" / "results.csv"), 12);
  EXPECT_FALSE(fs::exists(dir / "shard1" / "heatmap.png"));  // only the merged sweep plots
  ASSERT_EQ(run({exe(), "merge", (dir / "shard1").string(), (dir / "shard2").string(), "--out",
                 (dir / "merged").string()},
                dir / "merge.log"),
            0)
      << test::read_file(dir / "merge.log");
  EXPECT_EQ(test::read_file(dir / "merged" / "results.csv"), test::read_file(csv));
  EXPECT_EQ(test::read_file(dir / "merged" / "heatmap.csv"), test::read_file(dir / "single" / "heatmap.csv"));
  EXPECT_EQ(test::read_file(dir / "merged" / "best.yaml"), test::read_file(dir / "single" / "best.yaml"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "heatmap.png"));
  if (!HasFailure()) fs::remove_all(dir);  // 25 runs of outputs
}

TEST(SweepCli, FailedRunIsRecordedAndResumeAfterSigkillLosesNothing) {
  setenv("CI", "1", 1);
  const fs::path dir = test::temp_dir("sweep_cli_resume");
  // 8 runs; k_distance = -1 is out of range, so r0002 and r0003 fail at load time
  test::write_file(dir / "list.yaml", "name: tiny_list\nbase: " + base_scenario().string() + "\n" + kTinySet +
                                    "vary:\n  - {key: stack.controller.k_distance, values: [\"1.5\", \"-1\", "
                                    "\"2.5\", \"3.5\"]}\n  - {key: stack.controller.k_angle, values: [\"0.6\", "
                                    "\"1.2\"]}\n");
  const std::string sweep = (dir / "list.yaml").string();
  // uninterrupted, two jobs
  ASSERT_EQ(run({exe(), "sweep", sweep, "--jobs", "2", "--out", (dir / "full").string()}, dir / "full.log"), 0)
      << test::read_file(dir / "full.log");
  const std::string full = test::read_file(dir / "full" / "results.csv");
  const auto rows = lines_of(full);
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(ok_rows(dir / "full" / "results.csv"), 6);
  for (int i : {3, 4}) {
    const auto c = cells_of(rows[i]);
    EXPECT_EQ(c[5], "failed") << rows[i];
    EXPECT_NE(c[6].find("k_distance"), std::string::npos) << rows[i];
  }
  EXPECT_TRUE(fs::exists(dir / "full" / "runs" / "r0007" / "metrics.json"));  // runs after the failure went on
  EXPECT_TRUE(fs::exists(dir / "full" / "line.png") || fs::exists(dir / "full" / "heatmap.png"));

  // one job, killed (the whole process group, runs included) after 2 runs finished
  const fs::path out = dir / "killed";
  const Child c = spawn({exe(), "sweep", sweep, "--jobs", "1", "--out", out.string()}, dir / "killed.log");
  ASSERT_GT(c.pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (finished_runs(out) < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::minutes(4))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_EQ(kill(-c.pid, SIGKILL), 0);
  EXPECT_EQ(wait_for(c), 128 + SIGKILL);
  const int before = finished_runs(out);
  EXPECT_GE(before, 2);
  EXPECT_LT(before, 6) << "the sweep finished before it was killed";
  EXPECT_FALSE(fs::exists(out / "results.csv"));

  ASSERT_EQ(run({exe(), "sweep", sweep, "--jobs", "1", "--resume", "--out", out.string()}, dir / "resume.log"), 0)
      << test::read_file(dir / "resume.log");
  const std::string log = test::read_file(dir / "resume.log");
  EXPECT_NE(log.find("resuming, " + std::to_string(before) + " of 8 runs already done"), std::string::npos) << log;
  // the skipped runs were not run again: their first line of output is not in the log
  EXPECT_EQ(log.find("r0000 ok"), std::string::npos) << log;
  EXPECT_EQ(test::read_file(out / "results.csv"), full);  // and --jobs 1 == --jobs 2
  if (!HasFailure()) fs::remove_all(dir);  // 25 runs of outputs
}

// Issue 16: 200 short closed-loop runs of the real aurigasim, 10 of them (5 %) killed or
// crashing by injection on their first attempt (a wrapper sends itself SIGKILL or SIGSEGV
// before exec, after leaving a half-written output behind); --resume runs exactly those again
// and loses none of the 190 finished results.
TEST(SweepCli, TwoHundredRunsWithFivePercentKilledResumeCompletesAndLosesNothing) {
  setenv("CI", "1", 1);
  const fs::path dir = test::temp_dir("sweep_200_injected");
  test::write_file(dir / "s.yaml", "name: inj\nbase: " + base_scenario().string() +
                                       "\nset: [\"duration_s=0.3\", \"sim.sensors.camera.enabled=false\", "
                                       "\"outputs.plot=false\", \"outputs.track_png=false\"]\n"
                                       "vary:\n  - {key: stack.controller.k_distance, from: 0.5, to: 20.4, count: 200}\n");
  const SweepPlan plan = load_sweep(dir / "s.yaml");
  ASSERT_EQ(plan.runs.size(), 200u);
  // the injected runs: 10 of 200, seeded
  std::vector<int> order(200);
  for (int i = 0; i < 200; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(16));
  std::set<std::string> injected;
  std::string list;
  for (int k = 0; k < 10; ++k) {
    injected.insert(plan.runs[order[k]].id);
    list += plan.runs[order[k]].id + "\n";
  }
  test::write_file(dir / "inject.txt", list);
  const fs::path wrapper = dir / "aurigasim-injected";
  test::write_file(wrapper,
                   "#!/bin/bash\nout=''; prev=''\nfor a in \"$@\"; do [ \"$prev\" = --out ] && out=\"$a\"; prev=\"$a\"; done\n"
                   "id=$(basename \"$out\"); d='" + dir.string() + "'\n"
                   "if grep -qx \"$id\" \"$d/inject.txt\" && [ ! -e \"$d/injected.$id\" ]; then\n"
                   "  touch \"$d/injected.$id\"; mkdir -p \"$out\"; echo 't_s,half' > \"$out/timeseries.csv\"\n"
                   "  case \"$id\" in *[02468]) kill -KILL $$;; *) kill -SEGV $$;; esac\nfi\n"
                   "mkdir -p \"$d/calls\"; echo x >> \"$d/calls/$id\"\nexec '" + exe() + "' \"$@\"\n");
  fs::permissions(wrapper, fs::perms::owner_all);
  SweepOptions opt;
  opt.out_dir = dir / "out";
  opt.executable = wrapper;
  opt.jobs = 2;
  const auto first = run_sweep(plan, opt);
  ASSERT_EQ(first.size(), 200u);
  int failed = 0;
  for (const auto& o : first) {
    if (injected.count(o.run.id)) {
      EXPECT_FALSE(o.ok) << o.run.id;
      EXPECT_TRUE(o.error.rfind("crashed with signal 9", 0) == 0 || o.error.rfind("crashed with signal 11", 0) == 0)
          << o.run.id << ": " << o.error;
      ++failed;
    } else {
      EXPECT_TRUE(o.ok) << o.run.id << ": " << o.error;
    }
  }
  EXPECT_EQ(failed, 10);
  const auto before = lines_of(test::read_file(opt.out_dir / "results.csv"));
  ASSERT_EQ(before.size(), 201u);
  int ok = 0;  // run, k_distance, repeat, seed, status, ...
  for (const auto& line : before) ok += cells_of(line).size() > 4 && cells_of(line)[4] == "ok";
  EXPECT_EQ(ok, 190);

  opt.resume = true;
  const auto second = run_sweep(plan, opt);
  ASSERT_EQ(second.size(), 200u);
  for (const auto& o : second) EXPECT_TRUE(o.ok) << o.run.id << ": " << o.error;
  const auto after = lines_of(test::read_file(opt.out_dir / "results.csv"));
  ASSERT_EQ(after.size(), 201u);
  EXPECT_EQ(after[0], before[0]);
  for (std::size_t i = 0; i < 200; ++i) {
    const std::string& id = plan.runs[i].id;
    // every run reached aurigasim exactly once: the finished ones were not run again
    EXPECT_EQ(lines_of(test::read_file(dir / "calls" / id)).size(), 1u) << id;
    if (!injected.count(id)) {
      EXPECT_EQ(after[i + 1], before[i + 1]) << "a finished result changed: " << id;
    }
  }
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(SweepCli, BadArgumentsExitWithStatus2) {
  const fs::path dir = test::temp_dir("sweep_cli_bad");
  const fs::path sweep = write_grid_sweep(dir);
  EXPECT_EQ(run({exe(), "sweep", sweep.string(), "--shard", "3/2", "--out", (dir / "o").string()}, dir / "a.log"), 2);
  EXPECT_EQ(run({exe(), "sweep", sweep.string(), "--shard", "x", "--out", (dir / "o").string()}, dir / "b.log"), 2);
  EXPECT_NE(test::read_file(dir / "b.log").find("expected I/N"), std::string::npos);
  EXPECT_NE(run({exe(), "merge", (dir / "missing").string(), "--out", (dir / "m").string()}, dir / "c.log"), 0);
}

}  // namespace
}  // namespace auriga::sim
