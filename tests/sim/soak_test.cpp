// Soak (issue 16, label `soak`, not in the default run): the default scenario (paper_fig8,
// looping) for 5 simulated minutes, AURIGA_SOAK_S seconds if set (3600 for the 1-hour figure
// of docs/reliability.md). RSS and open files are sampled every 10 simulated seconds; the
// memory the run's own record takes (one TickRecord per control tick, kept for the outputs) is
// subtracted, and what is left must stay flat after the first minute; so must the open files.
// The lane-keeping metrics of each lap must agree within noise.
#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "auriga/sim/runner.hpp"
#include "auriga/sim/scenario.hpp"

namespace auriga::sim {
namespace {

double rss_mb() {
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  in >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

int open_files() {
  int n = 0;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (const dirent* e = readdir(d)) n += e->d_name[0] != '.';
    closedir(d);
  }
  return n - 1;  // the directory stream itself
}

TEST(Soak, DefaultScenarioLoopsWithFlatMemoryAndFilesAndSteadyLaps) {
  const char* env = std::getenv("AURIGA_SOAK_S");
  const double seconds = env ? std::atof(env) : 300.0;
  Scenario s = default_scenario();
  s.duration_s = seconds;
  s.outputs.plot = false;
  s.outputs.track_png = false;
  Runner run(s);
  struct Sample {
    double t, rss, record_mb, rest;
    int files;
  };
  std::vector<Sample> samples;
  while (!run.finished()) {
    run.run_for(10.0);
    const double rec = static_cast<double>(run.records().size() * sizeof(TickRecord)) / (1024.0 * 1024.0);
    const double rss = rss_mb();
    samples.push_back({run.t(), rss, rec, rss - rec, open_files()});
    std::printf("soak: t %6.0f s  rss %7.1f MB  record %6.1f MB  rest %7.1f MB  open files %d\n", run.t(), rss, rec,
                rss - rec, open_files());
    std::fflush(stdout);
  }
  ASSERT_GE(samples.size(), 7u);
  // from the end of the first minute on
  const auto first = std::find_if(samples.begin(), samples.end(), [](const Sample& x) { return x.t >= 60.0; });
  ASSERT_NE(first, samples.end());
  double rest_max = 0.0;
  for (auto it = first; it != samples.end(); ++it) {
    rest_max = std::max(rest_max, it->rest);
    EXPECT_LE(it->files, first->files) << "open files grew at t = " << it->t;
  }
  const double growth = rest_max / first->rest - 1.0;
  std::printf("soak: RSS beyond the record %.1f MB at 60 s, at most %.1f MB after (%.2f %%); RSS %.1f -> %.1f MB\n",
              first->rest, rest_max, 100.0 * growth, first->rss, samples.back().rss);
  EXPECT_LT(growth, 0.05);

  // per lap: RMS of the distance from the midline, and the lane departures
  const auto& recs = run.records();
  const double lap_m = run.road().length_m();
  std::vector<double> lap_rms;
  double sum = 0.0;
  int n = 0, lap = 0;
  for (const auto& r : recs) {
    const int this_lap = static_cast<int>(std::floor((r.station_m - recs.front().station_m) / lap_m));
    if (this_lap != lap) {
      if (lap > 0 && n > 0) lap_rms.push_back(std::sqrt(sum / n));  // lap 0 has the start
      sum = 0.0;
      n = 0;
      lap = this_lap;
    }
    sum += r.lateral_m * r.lateral_m;
    ++n;
  }
  ASSERT_GE(lap_rms.size(), 3u) << "a " << lap_m << " m loop at 0.5 m/s";
  const auto [lo, hi] = std::minmax_element(lap_rms.begin(), lap_rms.end());
  std::printf("soak: %zu full laps of %.2f m, RMS per lap %.3f..%.3f cm\n", lap_rms.size(), lap_m, 100.0 * *lo,
              100.0 * *hi);
  EXPECT_LT(*hi - *lo, 0.002) << "the laps differ by more than 2 mm RMS";
  EXPECT_EQ(run.metrics().lane_departures, 0);
}

}  // namespace
}  // namespace auriga::sim
