// Regression comparison of two runs: metric differences, overlay plots, a pass/fail gate.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace auriga::sim {

struct CompareOptions {
  double max_rms_increase = 0.10;   // fraction: fail when candidate rms_lateral_m > baseline * (1 + this)
  bool gate_departures = true;      // fail when the candidate has more lane departures or collisions
  std::filesystem::path out_dir;    // where plots and the table go; empty = none written
};

struct MetricDiff {
  std::string name;
  double baseline = 0.0;
  double candidate = 0.0;
  double change = 0.0;              // candidate - baseline
  double relative = 0.0;            // change / |baseline| (0 when baseline is 0)
};

struct CompareResult {
  std::vector<MetricDiff> metrics;  // every numeric metric present in both
  bool passed = true;
  std::vector<std::string> failures;  // one line per broken threshold
  std::string table_markdown;
};

/// Reads a --max-rms-increase threshold as a fraction: a percentage ("10%", "2.5 %": above 0)
/// or a fraction in (0, 1] ("0.1"). A bare number above 1 ("4", "10") is rejected, since it
/// reads equally as 4 % or 400 %. Throws std::invalid_argument naming the text and the forms.
double parse_rms_increase(const std::string& text);

/// `baseline` and `candidate` are run folders (metrics.json, and timeseries.csv for the plots)
/// or metrics.json files (golden baselines keep metrics only). Throws std::invalid_argument
/// when a metrics file is missing or unreadable.
CompareResult compare_runs(const std::filesystem::path& baseline, const std::filesystem::path& candidate,
                           const CompareOptions& options);

}  // namespace auriga::sim
