// Parking in closed loop (issue 14): the shipped scenarios through the whole chain (rendered
// camera -> sign detector -> parking sequence -> servo and speed loop -> Bullet), judged against
// the truth; a declined zone; determinism; a missing side sensor.
#include <gtest/gtest.h>

#include <fstream>

#include "auriga/sim/runner.hpp"
#include "auriga/sim/scenario.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

namespace fs = std::filesystem;

RunResult run_shipped(const std::string& name, const std::vector<std::string>& overrides, const fs::path& out) {
  const fs::path file = test::source_dir() / "scenarios" / name;
  RunOptions o;
  o.base_dir = file.parent_path();
  o.out_dir = out;
  return run_scenario(load_scenario(file, overrides), o);
}

bool has_event(const std::vector<TickRecord>& rows, const std::string& e) {
  for (const auto& r : rows)
    if (r.events.find(e) != std::string::npos) return true;
  return false;
}
// the event itself, not one whose name it begins (parking:gap, not parking:gap_suspect)
bool has_exact_event(const std::vector<TickRecord>& rows, const std::string& e) {
  for (const auto& r : rows)
    for (std::size_t b = 0; b <= r.events.size();) {
      const std::size_t end = std::min(r.events.find(';', b), r.events.size());
      if (r.events.compare(b, end - b, e) == 0) return true;
      b = end + 1;
    }
  return false;
}

TEST(ParkingClosedLoop, ParksInTheFirstFittingGapWaitsLeavesAndDrivesOn) {
  // the shipped scenario, shortened: parked by 26 s in the reference run, back in the lane by 42 s
  const RunResult r = run_shipped("parking.yaml", {"duration_s=46", "stack.parking.wait_s=1"}, {});
  const auto& p = r.metrics.parking;
  ASSERT_TRUE(p.enabled);
  EXPECT_TRUE(p.requested);
  EXPECT_FALSE(p.declined);
  EXPECT_TRUE(p.parked) << "offset " << p.lateral_offset_m << " m, heading " << p.heading_deg << " deg";
  EXPECT_LE(std::abs(p.lateral_offset_m), 0.03);
  EXPECT_LE(std::abs(p.heading_deg), 5.0);
  EXPECT_TRUE(p.clear_of_neighbours);
  EXPECT_NEAR(p.gap_m, 0.78, 0.01);  // the second stretch: the first (0.52 m) is too short
  EXPECT_GE(p.direction_changes, 2);
  EXPECT_GT(p.min_clearance_m, 0.0);
  EXPECT_TRUE(p.exit_ok);
  EXPECT_EQ(p.collisions, 0);
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_TRUE(has_event(r.records, "parking:phase:parked"));
  EXPECT_TRUE(has_event(r.records, "parking:done"));
  // reversing went through the servo and the speed loop: the truth speed went negative
  double min_speed = 0.0;
  for (const auto& row : r.records) min_speed = std::min(min_speed, row.speed_mps);
  EXPECT_LT(min_speed, -0.05);
  // lane keeping again at the end, in the lane
  EXPECT_EQ(r.records.back().parking_phase, "idle");
  EXPECT_EQ(r.records.back().state, "drive");
  EXPECT_LT(std::abs(r.records.back().lateral_m), 0.05);
}

TEST(ParkingClosedLoop, DeclinesWhenNoStretchFitsAndDrivesOnByteIdentically) {
  const fs::path a = test::temp_dir("parking_declined_a"), b = test::temp_dir("parking_declined_b");
  const RunResult ra = run_shipped("parking_declined.yaml", {"duration_s=24", "outputs.plot=false"}, a);
  const auto& p = ra.metrics.parking;
  EXPECT_TRUE(p.requested);
  EXPECT_TRUE(p.declined);
  EXPECT_FALSE(p.reached_parked);
  EXPECT_EQ(p.collisions, 0);
  EXPECT_EQ(ra.metrics.collisions, 0);
  EXPECT_EQ(ra.records.back().parking_phase, "idle");
  EXPECT_EQ(ra.records.back().state, "drive");
  EXPECT_GT(ra.records.back().station_m, 6.0);  // past the zone
  // same scenario, same seed: the same bytes
  run_shipped("parking_declined.yaml", {"duration_s=24", "outputs.plot=false"}, b);
  EXPECT_EQ(test::read_file(a / "timeseries.csv"), test::read_file(b / "timeseries.csv"));
}

TEST(ParkingClosedLoop, ToFSpikesDropoutsAndAStuckSensorMakeNoPhantomGapInAFullZone) {
  // issue 16: scenarios/parking_tof_faults.yaml, a full zone mapped with 10 % spikes, 10 %
  // dropouts and 0.5 s of stuck readings on every ToF: the faults happen (their events), no
  // free stretch is taken for a gap, the car declines and drives on without a contact
  const RunResult r = run_shipped("parking_tof_faults.yaml", {"duration_s=24", "outputs.plot=false"}, {});
  const auto& p = r.metrics.parking;
  int spikes = 0;
  for (const auto& row : r.records)
    for (std::size_t pos = 0; (pos = row.events.find("fault:tof_spike:s3", pos)) != std::string::npos; pos += 8) ++spikes;
  EXPECT_GT(spikes, 50);
  EXPECT_TRUE(has_event(r.records, "fault:tof_dropout:s3"));
  EXPECT_TRUE(has_event(r.records, "fault:tof_stuck_start:s3"));
  EXPECT_TRUE(p.requested);
  EXPECT_TRUE(p.declined);
  EXPECT_FALSE(has_event(r.records, "parking:gap"));
  EXPECT_FALSE(has_event(r.records, "parking:phase:plan"));
  EXPECT_FALSE(p.reached_parked);
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_EQ(r.records.back().parking_phase, "idle");
  EXPECT_GT(r.records.back().station_m, 6.0);  // past the zone, lane keeping
}

TEST(ParkingClosedLoop, ASideToFStuckAtNoEchoAcrossACarMakesASuspectGapNotAParkingAttempt) {
  // issue 16: scenarios/parking_tof_stuck.yaml, a full zone and every ToF stuck at "no echo"
  // for a car length from 0.15 m into a space: the map shows a 0.63 m free stretch (a gap) and
  // 0.13 m of the car beyond it. The stack names it suspect and declines, no contact; with the
  // check off the phantom gap is taken and the car reverses into the parked car
  const RunResult r = run_shipped("parking_tof_stuck.yaml", {"duration_s=24", "outputs.plot=false"}, {});
  EXPECT_TRUE(has_event(r.records, "fault:tof_stuck_start:s3"));
  EXPECT_TRUE(has_event(r.records, "parking:gap_suspect"));
  EXPECT_FALSE(has_exact_event(r.records, "parking:gap"));
  EXPECT_TRUE(r.metrics.parking.declined);
  EXPECT_EQ(r.metrics.collisions, 0);
  EXPECT_GT(r.records.back().station_m, 6.0);  // past the zone, lane keeping

  const RunResult off =
      run_shipped("parking_tof_stuck.yaml", {"duration_s=24", "outputs.plot=false", "stack.parking.short_car_m=0"}, {});
  EXPECT_TRUE(has_exact_event(off.records, "parking:gap"));
  EXPECT_GT(off.metrics.collisions, 0);
}

TEST(ParkingScenario, ParkingWithoutASideSensorIsAnErrorAtTheRangeList) {
  const std::string yaml = R"(name: no_side
sim:
  sensors:
    range:
      - {name: front, x_m: 0.33}
      - {name: rear, x_m: -0.07, yaw_rad: 3.14159}
stack:
  parking:
    enabled: true
)";
  try {
    load_scenario_text(yaml, "bad.yaml");
    FAIL() << "accepted a parking scenario without a side sensor";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml:5:7"), std::string::npos) << m;
    EXPECT_NE(m.find("stack.parking.right_sensor = 3"), std::string::npos) << m;
    EXPECT_NE(m.find("sim.sensors.range has 2 sensor(s)"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace auriga::sim
