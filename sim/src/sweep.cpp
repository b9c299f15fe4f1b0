#include "auriga/sim/sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "auriga/sim/archive.hpp"
#include "auriga/sim/plot.hpp"
#include "auriga/tracks/io.hpp"

extern char** environ;

namespace auriga::sim {

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ScenarioError(file.string() + ": cannot read the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string grid_value(double from, double to, int count, int i) {
  const double v = count == 1 ? from : from + (to - from) * static_cast<double>(i) / (count - 1);
  // round away binary noise so 0.1 steps print as 0.1
  const double r = std::round(v * 1e9) / 1e9;
  return detail::format_double(r);
}

void validate_sweep(const SweepConfig& c, const fs::path& file) {
  const std::string f = file.string() + ": ";
  if (c.base.empty()) throw ScenarioError(f + "base: the base scenario file is required");
  bool any_random = false;
  for (std::size_t i = 0; i < c.vary.size(); ++i) {
    const auto& v = c.vary[i];
    const std::string p = f + "vary[" + std::to_string(i) + "]";
    if (v.key.empty()) throw ScenarioError(p + ".key: required");
    const int kinds = (!v.values.empty()) + (v.count > 0) + (v.random ? 1 : 0);
    if (kinds != 1)
      throw ScenarioError(p + ": exactly one of values, count (a grid) or random must be given");
    if (v.random) {
      any_random = true;
      if (!(v.max >= v.min)) throw ScenarioError(p + ".max: must be >= min");
    }
  }
  if (any_random && c.samples <= 0) throw ScenarioError(f + "samples: must be > 0 when a key is random");
  if (!any_random && c.samples > 0) throw ScenarioError(f + "samples: set but no key is random");
  // the plan is expanded in memory: a product of large grids must be an error, not an
  // out-of-memory kill (found by fuzzing the loader, issue 16)
  constexpr double kMaxRuns = 100000;
  double runs = c.repeats * (any_random ? c.samples : 1.0);
  for (const auto& v : c.vary)
    if (!v.random) runs *= v.count > 0 ? v.count : static_cast<double>(v.values.size());
  if (runs > kMaxRuns) {
    std::ostringstream m;
    m << f << "vary: the plan has " << runs << " runs (values x grids x samples x repeats): at most " << kMaxRuns;
    throw ScenarioError(m.str());
  }
}

}  // namespace

namespace {

std::vector<PlannedRun> expand(const SweepConfig& c) {
  // the product of lists and grids, in file order (last key fastest)
  std::vector<std::vector<std::string>> points = {{}};
  std::vector<std::size_t> random_keys;
  for (std::size_t k = 0; k < c.vary.size(); ++k) {
    const auto& v = c.vary[k];
    if (v.random) {
      random_keys.push_back(k);
      for (auto& p : points) p.emplace_back();
      continue;
    }
    std::vector<std::string> vals = v.values;
    if (v.count > 0)
      for (int i = 0; i < v.count; ++i) vals.push_back(grid_value(v.from, v.to, v.count, i));
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& x : vals) {
        auto q = p;
        q.push_back(x);
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  if (!random_keys.empty()) {
    // seeded draws: sample j uses the same values whatever shard or job runs it
    std::mt19937_64 rng(c.seed ^ 0x5eedf00dULL);
    std::vector<std::vector<std::string>> draws(static_cast<std::size_t>(c.samples));
    for (auto& d : draws)
      for (std::size_t k : random_keys) {
        std::uniform_real_distribution<double> u(c.vary[k].min, c.vary[k].max);
        d.push_back(detail::format_double(std::round(u(rng) * 1e9) / 1e9));
      }
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& d : draws) {
        auto q = p;
        for (std::size_t r = 0; r < random_keys.size(); ++r) q[random_keys[r]] = d[r];
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  std::vector<PlannedRun> runs;
  int index = 0;
  for (const auto& p : points) {
    for (int rep = 0; rep < c.repeats; ++rep) {
      PlannedRun r;
      r.index = index;
      char id[32];
      std::snprintf(id, sizeof id, "r%04d", index);
      r.id = id;
      r.values = p;
      r.repeat = rep;
      r.seed = c.seed + static_cast<std::uint64_t>(rep);
      r.overrides = c.set;
      for (std::size_t k = 0; k < c.vary.size(); ++k) r.overrides.push_back(c.vary[k].key + "=" + p[k]);
      r.overrides.push_back("seed=" + std::to_string(r.seed));
      r.overrides.push_back("name=" + c.name + "_" + r.id);
      runs.push_back(std::move(r));
      ++index;
    }
  }
  return runs;
}

SweepPlan plan_from_config(SweepConfig config, const fs::path& sweep_file) {
  validate_sweep(config, sweep_file);
  SweepPlan plan;
  plan.sweep_file = sweep_file;
  fs::path base = config.base;
  if (base.is_relative()) base = sweep_file.parent_path() / base;
  plan.base_scenario = fs::absolute(base).lexically_normal();
  plan.runs = expand(config);
  plan.config = std::move(config);
  return plan;
}

}  // namespace

SweepPlan load_sweep(const fs::path& file) { return load_sweep_text(slurp(file), file); }

SweepPlan load_sweep_text(const std::string& text, const fs::path& file) {
  SweepConfig config;
  YamlReader::read(parse_yaml(text, file.string()), file.string(), config);
  return plan_from_config(std::move(config), file);
}

std::vector<PlannedRun> shard_runs(const std::vector<PlannedRun>& runs, int shard_index, int shard_count) {
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
    throw std::invalid_argument("--shard " + std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                                ": must be I/N with 1 <= I <= N");
  std::vector<PlannedRun> out;
  for (const auto& r : runs)
    if (r.index % shard_count == shard_index - 1) out.push_back(r);
  return out;
}

RunOutcome read_outcome(const fs::path& out_dir, const PlannedRun& run) {
  RunOutcome o;
  o.run = run;
  const fs::path dir = out_dir / "runs" / run.id;
  if (fs::exists(dir / "metrics.json")) {
    try {
      const auto j = nlohmann::ordered_json::parse(slurp(dir / "metrics.json"));
      for (const auto& [k, v] : j.items()) {
        if (k == "timing" || k == "real_time_factor") continue;  // measured, not deterministic
        if (v.is_number()) o.metrics.emplace_back(k, v.get<double>());
        if (v.is_boolean()) o.metrics.emplace_back(k, v.get<bool>() ? 1.0 : 0.0);
        // a section (signs, parking): its numbers as "section.key"
        if (v.is_object())
          for (const auto& [k2, v2] : v.items()) {
            if (v2.is_number()) o.metrics.emplace_back(k + "." + k2, v2.get<double>());
            if (v2.is_boolean()) o.metrics.emplace_back(k + "." + k2, v2.get<bool>() ? 1.0 : 0.0);
          }
      }
      o.ok = true;
    } catch (const std::exception& e) {
      o.error = std::string("unreadable metrics.json: ") + e.what();
    }
  } else if (fs::exists(dir / "error.txt")) {
    std::string e = slurp(dir / "error.txt");
    o.error = e.substr(0, e.find('\n'));
  } else {
    o.error = "not run";
  }
  return o;
}

namespace {

// Runs one scenario in a child process; its stderr goes to runs/<id>/error.txt when it fails.
void execute(const SweepPlan& plan, const SweepOptions& opt, const PlannedRun& run) {
  const fs::path dir = opt.out_dir / "runs" / run.id;
  fs::create_directories(dir);
  fs::remove(dir / "error.txt");
  // a stale metrics.json would mark this run finished if it is interrupted now
  fs::remove(dir / "metrics.json");
  const fs::path log = dir / "run.log";
  std::vector<std::string> args = {opt.executable.string(), "run", plan.base_scenario.string(), "--out",
                                   dir.string(), "--quiet"};
  for (const auto& o : run.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  std::string error;
  if (rc != 0) {
    error = "cannot start " + args[0] + ": " + std::strerror(rc);
  } else {
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) {
      error = "crashed with signal " + std::to_string(WTERMSIG(status));
    } else if (WEXITSTATUS(status) != 0) {
      error = "exit status " + std::to_string(WEXITSTATUS(status));
    }
  }
  if (!error.empty()) {
    std::string tail;
    if (fs::exists(log)) {
      std::ifstream in(log);
      std::string line;
      while (std::getline(in, line))
        if (!line.empty()) tail = line;
    }
    tracks::write_file_atomic(dir / "error.txt", error + (tail.empty() ? "" : ": " + tail) + "\n");
    fs::remove(dir / "metrics.json");
  }
}

std::string format_eta(double seconds) {
  char buf[32];
  const int s = static_cast<int>(std::lround(std::max(0.0, seconds)));
  std::snprintf(buf, sizeof buf, "%d:%02d", s / 60, s % 60);
  return buf;
}

}  // namespace

std::vector<RunOutcome> run_sweep(const SweepPlan& plan, const SweepOptions& opt) {
  const auto mine = shard_runs(plan.runs, opt.shard_index, opt.shard_count);
  fs::create_directories(opt.out_dir / "runs");
  // the resolved sweep beside its results, so merge needs nothing else
  const std::string resolved = YamlWriter::write(plan.config);
  if (opt.resume && fs::exists(opt.out_dir / "sweep.yaml") && slurp(opt.out_dir / "sweep.yaml") != resolved)
    throw std::invalid_argument("--resume: " + (opt.out_dir / "sweep.yaml").string() +
                                " is another sweep (the sweep file changed); use another --out or drop --resume");
  tracks::write_file_atomic(opt.out_dir / "sweep.yaml", resolved);

  std::vector<PlannedRun> todo;
  for (const auto& r : mine)
    if (!(opt.resume && read_outcome(opt.out_dir, r).ok)) todo.push_back(r);
  const std::size_t skipped = mine.size() - todo.size();

  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min<int>(jobs, std::max<std::size_t>(1, todo.size()));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex print;
  const auto t0 = std::chrono::steady_clock::now();
  if (skipped) std::cerr << "sweep: resuming, " << skipped << " of " << mine.size() << " runs already done\n";
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      execute(plan, opt, todo[i]);
      const std::size_t d = done.fetch_add(1) + 1;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = el / static_cast<double>(d) * static_cast<double>(todo.size() - d);
      const RunOutcome o = read_outcome(opt.out_dir, todo[i]);
      std::lock_guard<std::mutex> lock(print);
      if (opt.progress_bar) {
        const int width = 30;
        const int fill = static_cast<int>(width * d / todo.size());
        std::cerr << "\r[" << std::string(fill, '#') << std::string(width - fill, '.') << "] " << d << "/"
                  << todo.size() << " ETA " << format_eta(eta) << (o.ok ? "" : "  (" + todo[i].id + " failed)")
                  << "   " << std::flush;
        if (d == todo.size()) std::cerr << "\n";
      } else {
        std::cerr << "sweep: " << todo[i].id << " " << (o.ok ? "ok" : "FAILED: " + o.error) << " (" << d << "/"
                  << todo.size() << ", ETA " << format_eta(eta) << ")\n";
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  std::vector<RunOutcome> outcomes;
  for (const auto& r : mine) outcomes.push_back(read_outcome(opt.out_dir, r));
  if (opt.shard_count == 1) {
    write_sweep_summary(plan, outcomes, opt.out_dir);
  } else {
    tracks::write_file_atomic(opt.out_dir / "results.csv", results_csv(plan, outcomes));
  }
  return outcomes;
}

namespace {

// metric columns: the union of the runs' metric names in first-seen order (a failed run leaves blanks)
std::vector<std::string> metric_columns(const std::vector<RunOutcome>& outcomes) {
  std::vector<std::string> names;
  for (const auto& o : outcomes)
    for (const auto& [k, v] : o.metrics)
      if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
  return names;
}

// the distinct values of the k-th varied key, in plan order
std::vector<std::string> plan_values(const SweepPlan& plan, std::size_t k) {
  std::vector<std::string> values;
  for (const auto& r : plan.runs)
    if (std::find(values.begin(), values.end(), r.values[k]) == values.end()) values.push_back(r.values[k]);
  return values;
}

}  // namespace

std::string groups_csv(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes) {
  const std::vector<std::string> metric_names = metric_columns(outcomes);
  std::ostringstream ss;
  ss << "key,value,runs,failed";
  for (const auto& m : metric_names) ss << "," << m << ".median," << m << ".max," << m << ".sum";
  ss << "\n";
  for (std::size_t k = 0; k < plan.config.vary.size(); ++k) {
    if (plan.config.vary[k].random) continue;  // every draw is its own value: no group
    for (const auto& value : plan_values(plan, k)) {
      int runs = 0;
      int failed = 0;
      std::vector<std::vector<double>> per_metric(metric_names.size());
      for (const auto& o : outcomes) {
        if (o.run.values[k] != value) continue;
        ++runs;
        if (!o.ok) {
          ++failed;
          continue;
        }
        for (const auto& [name, v] : o.metrics)
          per_metric[std::find(metric_names.begin(), metric_names.end(), name) - metric_names.begin()].push_back(v);
      }
      ss << plan.config.vary[k].key << "," << value << "," << runs << "," << failed;
      for (auto& xs : per_metric) {
        if (xs.empty()) {
          ss << ",,,";
          continue;
        }
        std::sort(xs.begin(), xs.end());
        const std::size_t n = xs.size();
        const double median = n % 2 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
        double sum = 0.0;
        for (double x : xs) sum += x;
        ss << "," << detail::format_double(median) << "," << detail::format_double(xs.back()) << ","
           << detail::format_double(sum);
      }
      ss << "\n";
    }
  }
  return ss.str();
}

std::string results_csv(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes) {
  const std::vector<std::string> metric_names = metric_columns(outcomes);
  std::ostringstream ss;
  ss << "run";
  for (const auto& v : plan.config.vary) ss << "," << v.key;
  ss << ",repeat,seed,status,error";
  for (const auto& m : metric_names) ss << "," << m;
  ss << "\n";
  for (const auto& o : outcomes) {
    ss << o.run.id;
    for (const auto& v : o.run.values) ss << "," << v;
    std::string err = o.error;
    std::replace(err.begin(), err.end(), ',', ';');
    std::replace(err.begin(), err.end(), '"', '\'');
    ss << "," << o.run.repeat << "," << o.run.seed << "," << (o.ok ? "ok" : "failed") << "," << err;
    for (const auto& m : metric_names) {
      ss << ",";
      for (const auto& [k, v] : o.metrics)
        if (k == m) ss << detail::format_double(v);
    }
    ss << "\n";
  }
  return ss.str();
}

namespace {

double metric_of(const RunOutcome& o, const std::string& name, bool& found) {
  for (const auto& [k, v] : o.metrics)
    if (k == name) {
      found = true;
      return v;
    }
  found = false;
  return 0.0;
}

// Mean of the metric over repeats, per point (the values of the varied keys).
std::map<std::vector<std::string>, std::pair<double, int>> point_means(const std::vector<RunOutcome>& outcomes,
                                                                        const std::string& metric) {
  std::map<std::vector<std::string>, std::pair<double, int>> acc;
  for (const auto& o : outcomes) {
    bool found = false;
    const double v = metric_of(o, metric, found);
    if (!o.ok || !found) continue;
    auto& a = acc[o.run.values];
    a.first += v;
    a.second += 1;
  }
  return acc;
}

bool is_number(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// One heatmap axis: numeric values are placed at their value; any other (a lighting preset,
// a tracker name) at its position in the sweep file's order, labelled with the value.
struct HeatAxis {
  std::vector<std::string> values;  // in plan order
  bool numeric = true;
  std::size_t position(const std::string& v) const {
    return static_cast<std::size_t>(std::find(values.begin(), values.end(), v) - values.begin());
  }
};

HeatAxis heat_axis(const SweepPlan& plan, std::size_t k) {
  HeatAxis a;
  a.values = plan_values(plan, k);
  for (const auto& v : a.values) a.numeric = a.numeric && is_number(v);
  return a;
}

void write_heatmap(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes, const fs::path& out_dir) {
  const auto& c = plan.config;
  const auto means = point_means(outcomes, c.metric);
  if (means.empty()) return;  // no run finished: nothing to plot (gnuplot fails on empty data)
  const HeatAxis ax = heat_axis(plan, 0);
  const HeatAxis ay = heat_axis(plan, 1);
  const bool categorical = !ax.numeric || !ay.numeric;
  std::ostringstream data;
  data << c.vary[0].key << "," << c.vary[1].key << "," << c.metric;
  if (categorical) data << ",x_position,y_position";
  data << "\n";
  for (const auto& [vals, a] : means) {
    data << vals[0] << "," << vals[1] << "," << a.first / a.second;
    if (categorical) data << "," << ax.position(vals[0]) << "," << ay.position(vals[1]);
    data << "\n";
  }
  tracks::write_file_atomic(out_dir / "heatmap.csv", data.str());
  // a categorical axis plots the position column and names its ticks after the values
  auto tics = [](const char* axis, const HeatAxis& a) {
    std::ostringstream t;
    t << "set " << axis << "tics (";
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      std::string label;  // gnuplot's single-quoted string: a quote doubles
      for (char ch : a.values[i]) label += ch == '\'' ? std::string("''") : std::string(1, ch);
      t << (i ? ", " : "") << "'" << label << "' " << i;
    }
    t << ") noenhanced\n";
    return t.str();
  };
  const std::string xcol = ax.numeric ? "1" : "4";
  const std::string ycol = ay.numeric ? "2" : "5";
  std::ostringstream gp;
  gp << "# " << c.metric << " over " << c.vary[0].key << " x " << c.vary[1].key << " (mean over repeats)\n"
     << "# regenerate: gnuplot heatmap.gp (in this folder)\n"
     << "set terminal pngcairo size 900,700 enhanced font 'Sans,11'\n"
     << "if (!exists(\"outfile\")) outfile = 'heatmap.png'\nset output outfile\n"
     << "set datafile separator ','\nset title '" << c.name << ": " << c.metric << "' noenhanced\n"
     << "set xlabel '" << c.vary[0].key << "' noenhanced\nset ylabel '" << c.vary[1].key << "' noenhanced\n"
     << "set cblabel '" << c.metric << "' noenhanced\nset palette defined (0 '#2c7bb6', 0.5 '#ffffbf', 1 '#d7191c')\n"
     << "set view map\nset key off\n"
     // keep the outer squares and their labels inside the frame, clear of the colour box
     << "set offsets graph 0.1, graph 0.1, graph 0.1, graph 0.1\nset tics out nomirror\n"
     << (ax.numeric ? "" : tics("x", ax)) << (ay.numeric ? "" : tics("y", ay))
     << "plot 'heatmap.csv' every ::1 using " << xcol << ":" << ycol << ":3 with points pt 5 ps 6 palette, \\\n"
     << "     '' every ::1 using " << xcol << ":" << ycol << ":(sprintf('%.3g', $3)) with labels font 'Sans,8'\n";
  tracks::write_file_atomic(out_dir / "heatmap.gp", gp.str());
  run_gnuplot(out_dir / "heatmap.gp", out_dir / "heatmap.png");
}

void write_line_plot(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes, const fs::path& out_dir) {
  const auto& c = plan.config;
  const auto means = point_means(outcomes, c.metric);
  if (means.empty()) return;  // no run finished: nothing to plot
  std::vector<std::pair<double, double>> pts;
  for (const auto& [vals, a] : means) {
    try {
      pts.emplace_back(std::stod(vals[0]), a.first / a.second);
    } catch (...) {
      return;  // non-numeric values: the table says it all
    }
  }
  std::sort(pts.begin(), pts.end());
  std::ostringstream data;
  data << "value," << c.metric << "\n";
  for (const auto& [x, y] : pts) data << detail::format_double(x) << "," << detail::format_double(y) << "\n";
  tracks::write_file_atomic(out_dir / "line.csv", data.str());
  PlotSpec spec;
  spec.title = c.name + ": " + c.metric;
  spec.x_label = c.vary[0].key;
  spec.y_label = c.metric;
  spec.curves = {Curve{.title = c.metric, .csv = out_dir / "line.csv", .x_column = "value", .y_column = c.metric}};
  write_plot(spec, out_dir / "line.png");
}

}  // namespace

void write_sweep_summary(const SweepPlan& plan, const std::vector<RunOutcome>& outcomes, const fs::path& out_dir) {
  tracks::write_file_atomic(out_dir / "results.csv", results_csv(plan, outcomes));
  if (!plan.config.vary.empty()) tracks::write_file_atomic(out_dir / "groups.csv", groups_csv(plan, outcomes));
  const auto& c = plan.config;
  std::size_t swept = 0;
  for (const auto& v : c.vary) swept += !v.random;
  if (c.vary.size() == 2 && swept == 2) write_heatmap(plan, outcomes, out_dir);
  if (c.vary.size() == 1) write_line_plot(plan, outcomes, out_dir);

  // best run by the chosen metric (ties: lowest index)
  const RunOutcome* best = nullptr;
  double best_v = 0.0;
  for (const auto& o : outcomes) {
    bool found = false;
    const double v = metric_of(o, c.metric, found);
    if (!o.ok || !found) continue;
    const bool better = !best || (c.goal == Goal::Minimize ? v < best_v : v > best_v);
    if (better) {
      best = &o;
      best_v = v;
    }
  }
  if (best) {
    const fs::path src = out_dir / "runs" / best->run.id / "scenario.yaml";
    if (fs::exists(src)) {
      std::ostringstream text;
      text << "# best run of sweep " << c.name << ": " << best->run.id << ", " << c.metric << " = "
           << detail::format_double(best_v) << "\n"
           << slurp(src);
      tracks::write_file_atomic(out_dir / "best.yaml", text.str());
    }
  }
}

void merge_sweeps(const std::vector<fs::path>& shard_dirs, const fs::path& out_dir) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard folders given");
  SweepConfig config;
  std::string first_text;
  for (const auto& d : shard_dirs) {
    const fs::path f = d / "sweep.yaml";
    const std::string text = slurp(f);
    if (first_text.empty()) {
      first_text = text;
      YamlReader::read(parse_yaml(text, f.string()), f.string(), config);
    } else if (text != first_text) {
      throw std::invalid_argument("merge: " + f.string() + " is a different sweep than " +
                                  (shard_dirs.front() / "sweep.yaml").string());
    }
  }
  // the base is not needed to merge: nothing runs
  SweepPlan plan;
  plan.config = config;
  plan.runs = expand(config);
  fs::create_directories(out_dir / "runs");
  for (const auto& d : shard_dirs) {
    if (!fs::exists(d / "runs")) continue;
    for (const auto& entry : fs::directory_iterator(d / "runs")) {
      const fs::path dst = out_dir / "runs" / entry.path().filename();
      if (fs::equivalent(entry.path().parent_path(), out_dir / "runs")) continue;
      fs::remove_all(dst);
      fs::copy(entry.path(), dst, fs::copy_options::recursive);
    }
  }
  tracks::write_file_atomic(out_dir / "sweep.yaml", first_text);
  std::vector<RunOutcome> outcomes;
  for (const auto& r : plan.runs) outcomes.push_back(read_outcome(out_dir, r));
  write_sweep_summary(plan, outcomes, out_dir);
}

}  // namespace auriga::sim
