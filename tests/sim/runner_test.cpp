// Closed-loop runs: the car stays in its lane, the failsafe stops it, runs are deterministic.
#include "auriga/sim/runner.hpp"

#include <gtest/gtest.h>

#include "sim_fixture.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

using test::SimFixture;

TEST(ClosedLoop, FullControllerStaysInLaneOnTheOval) {
  SimFixture f(R"(
name: oval_full
track: {source: preset, preset: oval}
outputs: {plot: false, track_png: false}
)");
  f.run_for(10.0);
  const Metrics m = f.metrics();
  EXPECT_EQ(m.lane_departures, 0);
  EXPECT_LT(m.rms_lateral_m, 0.03);
  EXPECT_GT(m.distance_m, 4.0) << "0.5 m/s for 10 s, less the start";
  EXPECT_EQ(f.last().state, "drive");
}

TEST(ClosedLoop, FailsafeStopsTheCarWhenTheCameraGoesDark) {
  // why: a robot whose camera fails must stop, not drive on blind
  SimFixture f(R"(
name: dark
track: {source: preset, preset: oval}
stack: {failsafe: {lost_timeout_s: 0.5, decel_mps2: 1.0}}
)");
  f.run_for(3.0);
  ASSERT_EQ(f.last().state, "drive");
  ASSERT_GT(f.last().speed_mps, 0.3);
  const auto& cam = f.scenario().camera;
  f.runner().override_camera_from(f.runner().t(), cv::Mat(cam.height_px, cam.width_px, CV_8UC3, cv::Scalar::all(0)));
  f.run_for(3.0);
  EXPECT_EQ(f.last().state, "stopped");
  EXPECT_LT(std::abs(f.last().speed_mps), 0.02);
  bool saw_failsafe = false;
  for (const auto& r : f.records()) saw_failsafe |= r.state == "failsafe";
  EXPECT_TRUE(saw_failsafe);
}

TEST(ClosedLoop, SameScenarioTwiceGivesIdenticalTimeseries) {
  const std::string yaml = "name: twice\ntrack: {preset: paper_fig8}\nseed: 9\n";
  SimFixture a(yaml), b(yaml);
  a.run_for(3.0);
  b.run_for(3.0);
  const std::string ca = timeseries_csv(a.records()), cb = timeseries_csv(b.records());
  ASSERT_EQ(ca.size(), cb.size());
  EXPECT_TRUE(ca == cb) << "the closed loop is not deterministic";
}

TEST(ClosedLoop, RunWritesEveryOutput) {
  const auto dir = ::auriga::test::temp_dir("run");
  Scenario s = load_scenario_text("name: outputs\nduration_s: 2\ntrack: {preset: oval}\n", "<test>");
  run_scenario(s, RunOptions{.out_dir = dir});
  for (const char* f : {"scenario.yaml", "timeseries.csv", "metrics.json", "midline_error.png", "midline_error.gp",
                        "track.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  // the resolved scenario loads back to the same run
  const Scenario back = load_scenario(dir / "scenario.yaml");
  EXPECT_EQ(save_scenario(back), save_scenario(s));
}

// why: a sweep's runs/<id>/scenario.yaml of the BFMC course could not be rerun from its folder:
// the model paths stayed relative to the original scenario ("../stack/models/..."), and
// `aurigasim run runs/r0090/scenario.yaml` looked for runs/stack/models
TEST(ClosedLoop, TheScenarioARunWritesRunsAgainFromItsOutputFolder) {
  const auto root = ::auriga::test::temp_dir("rerun");
  const auto models = ::auriga::test::source_dir() / "stack" / "models";
  std::filesystem::create_directories(root / "project" / "models");
  for (const char* f : {"signs_classic.yml.gz", "sign_distance.yml"})
    std::filesystem::copy_file(models / f, root / "project" / "models" / f);
  ::auriga::test::write_file(root / "project" / "scenarios" / "s.yaml",
                             "name: rerun\nduration_s: 1\ntrack: {preset: paper_fig8}\n"
                             "stack:\n  signs: {enabled: true, model: ../models/signs_classic.yml.gz,"
                             " distance: {file: ../models/sign_distance.yml}}\n");
  const Scenario s = load_scenario(root / "project" / "scenarios" / "s.yaml");
  EXPECT_EQ(s.stack.signs.model, (root / "project" / "models" / "signs_classic.yml.gz").string());
  EXPECT_EQ(s.stack.signs.distance.file, (root / "project" / "models" / "sign_distance.yml").string());
  const auto first = root / "out" / "sweep" / "runs" / "r0000";
  // as `aurigasim run` does: files relative to the scenario's folder
  run_scenario(s, RunOptions{.out_dir = first, .base_dir = root / "project" / "scenarios"});
  // from the output folder, two levels below anything the scenario named
  const Scenario back = load_scenario(first / "scenario.yaml");
  const auto second = root / "again";
  ASSERT_NO_THROW(run_scenario(back, RunOptions{.out_dir = second, .base_dir = first}));
  EXPECT_EQ(::auriga::test::read_file(second / "timeseries.csv"), ::auriga::test::read_file(first / "timeseries.csv"));
}

}  // namespace
}  // namespace auriga::sim
