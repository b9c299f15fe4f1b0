// Metrics from a record, the CSV's determinism, and gnuplot figures.
#include "auriga/sim/recorder.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "auriga/sim/plot.hpp"
#include "auriga/tracks/io.hpp"
#include "test_support.hpp"

namespace auriga::sim {
namespace {

std::vector<TickRecord> sine_run(double amplitude_m, double seconds, double dt) {
  std::vector<TickRecord> rows;
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) {
    TickRecord r;
    r.t_s = i * dt;
    r.x_m = 0.5 * r.t_s;
    r.speed_mps = 0.5;
    r.station_m = 0.5 * r.t_s;
    r.lateral_m = amplitude_m * std::sin(2.0 * M_PI * r.t_s / 5.0);
    r.curvature_1pm = (std::fmod(r.t_s, 10.0) < 5.0) ? 0.0 : 1.0;
    r.in_lane = std::abs(r.lateral_m) < 0.9 * amplitude_m;
    r.state = "drive";
    rows.push_back(r);
  }
  return rows;
}

TEST(Metrics, SineLateralErrorHasKnownRmsMaxAndPercentile) {
  const double a = 0.02, dt = 0.01;
  const auto rows = sine_run(a, 20.0, dt);
  const Metrics m = compute_metrics(rows, dt, 5.0);
  // rms of a sine over whole periods is a / sqrt(2)
  EXPECT_NEAR(m.rms_lateral_m, a / std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(m.max_lateral_m, a, 1e-6);
  // |sin| exceeds sin(0.45 pi) 10 % of the time... the 95th percentile is sin(0.475 pi) * a
  EXPECT_NEAR(m.p95_lateral_m, a * std::sin(0.475 * M_PI), 2e-5);
  // out of lane when |sin| > 0.9: two humps a period, 4 periods in 20 s
  EXPECT_EQ(m.lane_departures, 8);
  // each hump is sampled to within one tick at each end: 8 humps, at most 8 ticks short
  EXPECT_NEAR(m.time_out_of_lane_s, 20.0 * (1.0 - 2.0 * std::asin(0.9) / M_PI), 8 * dt);
  EXPECT_NEAR(m.distance_m, 0.5 * (20.0 - dt), 1e-9);
  EXPECT_NEAR(m.mean_speed_mps, 0.5, 1e-12);
  EXPECT_NEAR(m.laps, 0.5 * (20.0 - dt) / 5.0, 1e-9);
}

TEST(Metrics, LaneKeepingOutsideTheManoeuvresLeavesOutParkingWithOrWithoutTheBehaviourLayer) {
  const double dt = 0.01;
  // 10 s in the lane 1 cm off, then 10 s of a parking manoeuvre 20 cm off
  auto run = [&](bool behaviour) {
    std::vector<TickRecord> rows = sine_run(0.0, 20.0, dt);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const bool manoeuvre = rows[i].t_s >= 10.0;
      rows[i].lateral_m = manoeuvre ? 0.20 : 0.01;
      rows[i].parking_phase = manoeuvre ? "reverse_in" : "idle";
      if (behaviour) rows[i].behaviour = manoeuvre ? "parking" : "cruise";
    }
    return compute_metrics(rows, dt, 5.0);
  };
  for (const bool behaviour : {true, false}) {
    const Metrics m = run(behaviour);
    EXPECT_NEAR(m.rms_lateral_driving_m, 0.01, 1e-12) << "behaviour layer " << behaviour;
    EXPECT_GT(m.rms_lateral_m, 0.1);
  }
}

TEST(Timeseries, CsvIsFixedPrecisionWithHeader) {
  auto rows = sine_run(0.02, 0.03, 0.01);
  rows[1].events = "departure";
  rows[1].parking_phase = "idle";
  const std::string csv = timeseries_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,x_m,y_m,yaw_rad,speed_mps,steer_rad,station_m,lateral_m,"
                                            "heading_error_rad,curvature_1pm,in_lane,est_distance_m,"
                                            "est_heading_rad,est_vision_angle_rad,lane_valid,cmd_steer_rad,"
                                            "cmd_speed_mps,state,behaviour,parking_phase,sign_truth,signs_seen,events");
  EXPECT_NE(csv.find("\n0.0100,0.005000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",drive,,idle,,,departure\n"), std::string::npos);
  EXPECT_EQ(csv, timeseries_csv(rows));
}

TEST(Events, CsvQuotesFieldsThatHoldCommasOrQuotes) {
  std::vector<EventRecord> ev;
  ev.push_back({.t_s = 1.5, .stamp_s = 1.49, .source = "behaviour", .what = "stop", .cause = "stop sign, 0.40 m"});
  ev.push_back({.t_s = 2.0, .stamp_s = 2.0, .source = "parking", .what = "phase:reverse", .cause = "say \"go\""});
  EXPECT_EQ(events_csv(ev),
            "t_s,stamp_s,source,what,cause\n"
            "1.5000,1.4900,behaviour,stop,\"stop sign, 0.40 m\"\n"
            "2.0000,2.0000,parking,phase:reverse,\"say \"\"go\"\"\"\n");
  EXPECT_EQ(events_csv({}), "t_s,stamp_s,source,what,cause\n");
}

TEST(Plot, GnuplotWritesPngAndScriptBesideIt) {
  const auto dir = test::temp_dir("plot");
  const auto rows = sine_run(0.02, 20.0, 0.01);
  tracks::write_file_atomic(dir / "timeseries.csv", timeseries_csv(rows));
  PlotSpec spec;
  spec.title = "sine";
  spec.curves = {Curve{.title = "lateral", .csv = dir / "timeseries.csv", .y_scale = 100.0}};
  spec.bands = curve_bands(rows);
  ASSERT_EQ(spec.bands.size(), 4u);
  EXPECT_EQ(spec.bands[0].label, "straight");
  EXPECT_EQ(spec.bands[1].label, "left curve");
  write_plot(spec, dir / "lateral.png");
  ASSERT_TRUE(std::filesystem::exists(dir / "lateral.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "lateral.png"), 5000u);
  const std::string gp = test::read_file(dir / "lateral.gp");
  EXPECT_NE(gp.find("\"timeseries.csv\""), std::string::npos) << "the script reads its data relative to itself";
  EXPECT_FALSE(std::filesystem::exists(dir / "lateral.png.tmp"));
}

// the shading must say which way a curve turns: the paper's Fig. 8 course alternates them
TEST(Plot, CurveBandsAreLabelledByTheirDirection) {
  std::vector<TickRecord> rows;
  for (int i = 0; i < 300; ++i) {
    TickRecord r;
    r.t_s = 0.01 * i;
    r.curvature_1pm = i < 100 ? 0.0 : (i < 200 ? 2.0 : -2.0);
    rows.push_back(r);
  }
  const auto bands = curve_bands(rows);
  ASSERT_EQ(bands.size(), 3u);
  EXPECT_EQ(bands[0].label, "straight");
  EXPECT_EQ(bands[0].color, kStraightBand);
  EXPECT_EQ(bands[1].label, "left curve");
  EXPECT_EQ(bands[1].color, kLeftCurveBand);
  EXPECT_EQ(bands[2].label, "right curve");
  EXPECT_EQ(bands[2].color, kRightCurveBand);
  EXPECT_NEAR(bands[1].x0, 1.0, 1e-9);
  EXPECT_NEAR(bands[2].x0, 2.0, 1e-9);
}

}  // namespace
}  // namespace auriga::sim
