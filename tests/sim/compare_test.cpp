// Regression comparison: metric differences, the rms / departures gate, the table, and the
// aurigasim compare CLI (exit 1 on a worse gain set, 0 on itself, overlay plots).
#include "auriga/sim/compare.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace auriga::sim {
namespace {

namespace fs = std::filesystem;

std::string metrics(double rms, int departures, int collisions) {
  return "{\"rms_lateral_m\": " + std::to_string(rms) + ", \"max_lateral_m\": 0.05, \"lane_departures\": " +
         std::to_string(departures) + ", \"collisions\": " + std::to_string(collisions) +
         ", \"completed\": true, \"name\": \"x\", \"real_time_factor\": 1.1, \"timing\": {\"wall_s\": 3}}";
}

const MetricDiff* find(const CompareResult& r, const std::string& name) {
  for (const auto& d : r.metrics)
    if (d.name == name) return &d;
  return nullptr;
}

// why: the course's rules are the behaviour layer's regression gate; a broken rule must fail
TEST(Compare, ARuleBrokenInTheCandidateIsARegression) {
  const fs::path dir = test::temp_dir("compare_rules");
  auto with_rules = [](bool stop_ok, int broken) {
    return "{\"rms_lateral_m\": 0.01, \"lane_departures\": 0, \"collisions\": 0, \"stop_ok\": " +
           std::string(stop_ok ? "true" : "false") + ", \"red_light_ok\": true, \"rules_broken\": " +
           std::to_string(broken) + ", \"rules\": {\"stop\": {\"judged\": 1, \"obeyed\": " + (stop_ok ? "1" : "0") +
           ", \"broken\": [" + (stop_ok ? "" : "\"stop sign 2: stood 1.20 s\"") + "]}}}";
  };
  test::write_file(dir / "b.json", with_rules(true, 0));
  test::write_file(dir / "c.json", with_rules(false, 1));
  const auto r = compare_runs(dir / "b.json", dir / "c.json", {});
  EXPECT_FALSE(r.passed);
  ASSERT_GE(r.failures.size(), 2u);
  EXPECT_NE(r.failures[0].find("stop_ok is false in the candidate (baseline: obeyed): stop sign 2: stood 1.20 s"),
            std::string::npos)
      << r.failures[0];
  EXPECT_NE(r.failures[1].find("rules_broken rose from 0 to 1"), std::string::npos) << r.failures[1];
  EXPECT_TRUE(compare_runs(dir / "b.json", dir / "b.json", {}).passed);
  // broken in both: still a failure of the candidate
  EXPECT_FALSE(compare_runs(dir / "c.json", dir / "c.json", {}).passed);
}

TEST(Compare, DiffsEveryNumericMetricButTimings) {
  const fs::path dir = test::temp_dir("compare_diffs");
  test::write_file(dir / "b.json", metrics(0.020, 0, 0));
  test::write_file(dir / "c.json", metrics(0.021, 0, 0));
  const auto r = compare_runs(dir / "b.json", dir / "c.json", {});
  EXPECT_TRUE(r.passed);
  const auto* rms = find(r, "rms_lateral_m");
  ASSERT_NE(rms, nullptr);
  EXPECT_DOUBLE_EQ(rms->baseline, 0.020);
  EXPECT_DOUBLE_EQ(rms->candidate, 0.021);
  EXPECT_NEAR(rms->change, 0.001, 1e-12);
  EXPECT_NEAR(rms->relative, 0.05, 1e-9);
  ASSERT_NE(find(r, "completed"), nullptr);  // booleans as 0/1
  EXPECT_EQ(find(r, "real_time_factor"), nullptr);
  EXPECT_EQ(find(r, "timing"), nullptr);
  EXPECT_EQ(find(r, "name"), nullptr);
  EXPECT_NE(r.table_markdown.find("| rms_lateral_m | 0.02 | 0.021 | 0.001 | 5 |"), std::string::npos)
      << r.table_markdown;
  EXPECT_NE(r.table_markdown.find("PASS"), std::string::npos);
}

TEST(Compare, GateOnRmsIncreaseDeparturesAndCollisions) {
  const fs::path dir = test::temp_dir("compare_gate");
  test::write_file(dir / "b" / "metrics.json", metrics(0.020, 1, 0));  // a run folder works too
  test::write_file(dir / "worse.json", metrics(0.0231, 1, 0));
  test::write_file(dir / "better.json", metrics(0.010, 0, 0));
  test::write_file(dir / "departs.json", metrics(0.020, 2, 0));
  test::write_file(dir / "hits.json", metrics(0.019, 1, 1));
  CompareOptions opt;
  opt.max_rms_increase = 0.10;
  const auto worse = compare_runs(dir / "b", dir / "worse.json", opt);
  EXPECT_FALSE(worse.passed);
  ASSERT_EQ(worse.failures.size(), 1u);
  EXPECT_NE(worse.failures[0].find("rms_lateral_m rose"), std::string::npos);
  EXPECT_NE(worse.table_markdown.find("FAIL"), std::string::npos);
  opt.max_rms_increase = 0.20;
  EXPECT_TRUE(compare_runs(dir / "b", dir / "worse.json", opt).passed);
  EXPECT_TRUE(compare_runs(dir / "b", dir / "better.json", opt).passed);
  EXPECT_TRUE(compare_runs(dir / "b", dir / "b", opt).passed);
  const auto departs = compare_runs(dir / "b", dir / "departs.json", opt);
  EXPECT_FALSE(departs.passed);
  EXPECT_NE(departs.failures.at(0).find("lane_departures"), std::string::npos);
  EXPECT_FALSE(compare_runs(dir / "b", dir / "hits.json", opt).passed);
  opt.gate_departures = false;
  EXPECT_TRUE(compare_runs(dir / "b", dir / "hits.json", opt).passed);
}

// "4" once passed as 400 %: a bare number above 1 is ambiguous and must be refused
TEST(Compare, RmsThresholdIsAPercentageOrAFractionUpToOne) {
  EXPECT_DOUBLE_EQ(parse_rms_increase("10%"), 0.10);
  EXPECT_DOUBLE_EQ(parse_rms_increase("2.5 %"), 0.025);
  EXPECT_DOUBLE_EQ(parse_rms_increase("150%"), 1.5);
  EXPECT_DOUBLE_EQ(parse_rms_increase("0.1"), 0.1);
  EXPECT_DOUBLE_EQ(parse_rms_increase("1"), 1.0);
  for (const char* bad : {"4", "10", "1.01", "0", "0%", "-5%", "-0.1", "abc", "", "10%%", "5 percent", "nan", "inf%"}) {
    try {
      parse_rms_increase(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--max-rms-increase ") + bad + ": expected a percentage"),
                std::string::npos)
          << e.what();
    }
  }
  try {
    parse_rms_increase("4");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4 % or 400 %"), std::string::npos) << e.what();
  }
}

TEST(Compare, MissingOrBrokenMetricsAreErrors) {
  const fs::path dir = test::temp_dir("compare_missing");
  test::write_file(dir / "ok.json", metrics(0.02, 0, 0));
  test::write_file(dir / "broken.json", "{\"rms_lateral_m\": ");
  test::write_file(dir / "norms.json", "{\"max_lateral_m\": 0.1}");
  EXPECT_THROW(compare_runs(dir / "nope", dir / "ok.json", {}), std::invalid_argument);
  EXPECT_THROW(compare_runs(dir / "ok.json", dir / "broken.json", {}), std::invalid_argument);
  const auto r = compare_runs(dir / "ok.json", dir / "norms.json", {});
  EXPECT_FALSE(r.passed);  // nothing to gate on is not a pass
}

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Two short closed-loop runs at 320x240: the shipped gains and far too high ones (oscillation).
TEST(CompareCli, FailsOnAWorseGainSetPassesOnItselfAndPlotsOverlays) {
  const fs::path dir = test::temp_dir("compare_cli");
  const std::string exe = AURIGASIM_EXE;
  const std::string base = (test::source_dir() / "scenarios" / "paper_fig8_full.yaml").string();
  const std::string tiny =
      " --quiet --set duration_s=8 --set camera.width_px=320 --set camera.height_px=240 "
      "--set outputs.plot=false --set outputs.track_png=false";
  ASSERT_EQ(run("CI=1 " + exe + " run " + base + " --out " + (dir / "good").string() + tiny), 0);
  ASSERT_EQ(run("CI=1 " + exe + " run " + base + " --out " + (dir / "worse").string() + tiny +
                " --set stack.controller.k_distance=20 --set stack.controller.k_angle=8"),
            0);
  const std::string log = (dir / "log.txt").string();
  EXPECT_EQ(run(exe + " compare " + (dir / "good").string() + " " + (dir / "good").string() + " --out " +
                (dir / "self").string() + " > " + log + " 2>&1"),
            0)
      << test::read_file(log);
  EXPECT_EQ(run(exe + " compare " + (dir / "good").string() + " " + (dir / "worse").string() + " --out " +
                (dir / "cmp").string() + " > " + log + " 2>&1"),
            1)
      << test::read_file(log);
  const std::string out = test::read_file(log);
  EXPECT_NE(out.find("rms_lateral_m rose"), std::string::npos) << out;
  EXPECT_NE(out.find("regressed"), std::string::npos) << out;
  for (const char* png : {"lateral_vs_time.png", "lateral_vs_station.png", "steering_vs_time.png"}) {
    EXPECT_TRUE(fs::exists(dir / "cmp" / png)) << png;
    EXPECT_GT(fs::file_size(dir / "cmp" / png), 2000u) << png;
  }
  EXPECT_EQ(test::read_file(dir / "cmp" / "compare.md").substr(0, 9), "| metric ");
  // a huge allowance still fails on the worse run only if it departs more; bad threshold text is input error
  EXPECT_EQ(run(exe + " compare " + (dir / "good").string() + " " + (dir / "worse").string() +
                " --max-rms-increase abc > " + log + " 2>&1"),
            2);
  EXPECT_EQ(run(exe + " compare " + (dir / "good").string() + " " + (dir / "worse").string() +
                " --max-rms-increase 4 > " + log + " 2>&1"),
            2)
      << test::read_file(log);
  // the reading is echoed
  EXPECT_EQ(run(exe + " compare " + (dir / "good").string() + " " + (dir / "good").string() +
                " --max-rms-increase 0.25 > " + log + " 2>&1"),
            0);
  EXPECT_NE(test::read_file(log).find("at most 25 % of the baseline"), std::string::npos) << test::read_file(log);
  EXPECT_EQ(run(exe + " compare " + (dir / "good").string() + " " + (dir / "nothing").string() + " > " + log +
                " 2>&1"),
            2);
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace auriga::sim
