#include "auriga/sim/compare.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "auriga/sim/plot.hpp"
#include "auriga/tracks/io.hpp"

namespace auriga::sim {

namespace fs = std::filesystem;

namespace {

fs::path metrics_file(const fs::path& p) { return fs::is_directory(p) ? p / "metrics.json" : p; }

nlohmann::ordered_json read_metrics(const fs::path& p) {
  const fs::path f = metrics_file(p);
  std::ifstream in(f);
  if (!in) throw std::invalid_argument(f.string() + ": no metrics.json to compare");
  try {
    return nlohmann::ordered_json::parse(in);
  } catch (const std::exception& e) {
    throw std::invalid_argument(f.string() + ": unreadable metrics: " + e.what());
  }
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

double parse_rms_increase(const std::string& text) {
  const std::string expected = "--max-rms-increase " + text +
                               ": expected a percentage above 0 (10%) or a fraction in (0, 1] (0.1)";
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument(expected);
  }
  std::string rest = text.substr(used);
  rest.erase(0, rest.find_first_not_of(' '));
  if (!std::isfinite(v) || !(v > 0)) throw std::invalid_argument(expected);
  if (rest == "%") return v / 100.0;
  if (!rest.empty()) throw std::invalid_argument(expected);
  if (v > 1.0)
    throw std::invalid_argument(expected + "; a bare " + text + " could mean " + text + " % or " +
                                std::to_string(static_cast<long long>(std::lround(100 * v))) + " %: write " + text +
                                "% for the first");
  return v;
}

CompareResult compare_runs(const fs::path& baseline, const fs::path& candidate, const CompareOptions& opt) {
  const auto b = read_metrics(baseline);
  const auto c = read_metrics(candidate);
  CompareResult r;
  for (const auto& [k, bv] : b.items()) {
    if (k == "timing" || k == "real_time_factor" || !c.contains(k)) continue;
    const auto& cv = c[k];
    if (!(bv.is_number() || bv.is_boolean()) || !(cv.is_number() || cv.is_boolean())) continue;
    MetricDiff d;
    d.name = k;
    d.baseline = bv.is_boolean() ? (bv.get<bool>() ? 1.0 : 0.0) : bv.get<double>();
    d.candidate = cv.is_boolean() ? (cv.get<bool>() ? 1.0 : 0.0) : cv.get<double>();
    d.change = d.candidate - d.baseline;
    d.relative = d.baseline != 0.0 ? d.change / std::abs(d.baseline) : 0.0;
    r.metrics.push_back(d);
  }
  auto find = [&](const std::string& name) -> const MetricDiff* {
    for (const auto& d : r.metrics)
      if (d.name == name) return &d;
    return nullptr;
  };
  if (const auto* rms = find("rms_lateral_m")) {
    if (rms->candidate > rms->baseline * (1.0 + opt.max_rms_increase) + 1e-12) {
      r.failures.push_back("rms_lateral_m rose from " + fmt(rms->baseline) + " to " + fmt(rms->candidate) + " m (" +
                           fmt(100.0 * rms->relative) + " %, allowed " + fmt(100.0 * opt.max_rms_increase) + " %)");
    }
  } else {
    r.failures.push_back("rms_lateral_m missing from one of the runs");
  }
  if (opt.gate_departures) {
    for (const char* name : {"lane_departures", "collisions"}) {
      if (const auto* d = find(name); d && d->candidate > d->baseline)
        r.failures.push_back(std::string(name) + " rose from " + fmt(d->baseline) + " to " + fmt(d->candidate));
    }
  }
  // the traffic rules: a rule broken in the candidate is a regression, whatever the baseline did
  for (const auto& [k, cv] : c.items()) {
    const bool rule = k.size() > 3 && (k.compare(k.size() - 3, 3, "_ok") == 0 || k == "parked");
    if (!rule || !cv.is_boolean() || cv.get<bool>()) continue;
    std::string why;
    if (c.contains("rules") && c["rules"].is_object()) {
      const std::string name = k == "highway_speed_ok" ? "highway" : k.substr(0, k.size() - 3);
      if (c["rules"].contains(name) && c["rules"][name].contains("broken"))
        for (const auto& b : c["rules"][name]["broken"]) why += (why.empty() ? ": " : "; ") + b.get<std::string>();
    }
    const bool was = b.contains(k) && b[k].is_boolean();
    r.failures.push_back(k + " is false in the candidate (baseline: " +
                         (was ? (b[k].get<bool>() ? "obeyed" : "broken too") : std::string("not judged")) + ")" + why);
  }
  if (const auto* d = find("rules_broken"); d && d->candidate > d->baseline)
    r.failures.push_back("rules_broken rose from " + fmt(d->baseline) + " to " + fmt(d->candidate));
  r.passed = r.failures.empty();

  std::ostringstream t;
  t << "| metric | baseline | candidate | change | change % |\n|---|---|---|---|---|\n";
  for (const auto& d : r.metrics) {
    t << "| " << d.name << " | " << fmt(d.baseline) << " | " << fmt(d.candidate) << " | " << fmt(d.change) << " | "
      << (d.baseline != 0.0 ? fmt(100.0 * d.relative) : std::string("-")) << " |\n";
  }
  t << "\n" << (r.passed ? "PASS" : "FAIL") << "\n";
  for (const auto& f : r.failures) t << "- " << f << "\n";
  r.table_markdown = t.str();

  if (!opt.out_dir.empty()) {
    fs::create_directories(opt.out_dir);
    tracks::write_file_atomic(opt.out_dir / "compare.md", r.table_markdown);
    const fs::path bt = fs::is_directory(baseline) ? baseline / "timeseries.csv" : fs::path();
    const fs::path ct = fs::is_directory(candidate) ? candidate / "timeseries.csv" : fs::path();
    if (!bt.empty() && !ct.empty() && fs::exists(bt) && fs::exists(ct)) {
      auto overlay = [&](const std::string& x, const std::string& y, double scale, const std::string& xl,
                         const std::string& yl, const std::string& name) {
        PlotSpec s;
        s.title = "baseline vs candidate: " + yl;
        s.x_label = xl;
        s.y_label = yl;
        s.curves = {Curve{.title = "baseline", .csv = fs::absolute(bt), .x_column = x, .y_column = y,
                          .y_scale = scale, .color = "#1f77b4"},
                    Curve{.title = "candidate", .csv = fs::absolute(ct), .x_column = x, .y_column = y,
                          .y_scale = scale, .color = "#d62728"}};
        s.y_lines = {0.0};
        write_plot(s, opt.out_dir / name);
      };
      overlay("t_s", "lateral_m", 100.0, "time (s)", "distance from midline (cm)", "lateral_vs_time.png");
      overlay("station_m", "lateral_m", 100.0, "station (m)", "distance from midline (cm)",
              "lateral_vs_station.png");
      overlay("t_s", "steer_rad", 180.0 / M_PI, "time (s)", "steering angle (deg)", "steering_vs_time.png");
    }
  }
  return r;
}

}  // namespace auriga::sim
