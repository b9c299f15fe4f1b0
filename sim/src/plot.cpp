#include "auriga/sim/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "auriga/tracks/io.hpp"

namespace auriga::sim {

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void write_plot(const PlotSpec& spec, const std::filesystem::path& png) {
  namespace fs = std::filesystem;
  const fs::path dir = png.parent_path().empty() ? fs::path(".") : png.parent_path();
  fs::create_directories(dir);
  const fs::path gp = fs::path(png).replace_extension(".gp");
  const std::string png_name = png.filename().string();

  std::ostringstream s;
  s << "# " << spec.title << "\n# regenerate: cd " << "<this folder>" << " && gnuplot " << gp.filename().string()
    << "\n";
  s << "set terminal pngcairo size " << spec.width_px << "," << spec.height_px
    << " enhanced font 'Sans,11'\n";
  s << "if (!exists(\"outfile\")) outfile = " << quoted(png_name) << "\n";
  s << "set output outfile\n";
  s << "set datafile separator ','\n";
  s << "set title " << quoted(spec.title) << " noenhanced\n";
  s << "set xlabel " << quoted(spec.x_label) << " noenhanced\nset ylabel " << quoted(spec.y_label)
    << " noenhanced\n";
  s << "set grid lc rgb '#dddddd'\nset key outside bottom center horizontal\n";
  int obj = 1;
  for (const auto& b : spec.bands) {
    s << "set object " << obj++ << " rect from " << b.x0 << ", graph 0 to " << b.x1
      << ", graph 1 fc rgb " << quoted(b.color) << " fs solid 0.35 noborder behind\n";
    if (!b.label.empty())
      s << "set label " << obj << " " << quoted(b.label) << " at " << 0.5 * (b.x0 + b.x1)
        << ", graph 0.96 center font 'Sans,9' tc rgb '#555555'\n";
  }
  for (double y : spec.y_lines) {
    s << "set arrow from graph 0, first " << y << " to graph 1, first " << y
      << " nohead lc rgb '#888888' dt 2\n";
  }
  s << "plot ";
  for (std::size_t i = 0; i < spec.curves.size(); ++i) {
    const auto& c = spec.curves[i];
    fs::path rel = c.csv.is_absolute() ? fs::relative(c.csv, fs::absolute(dir)) : fs::relative(fs::absolute(c.csv), fs::absolute(dir));
    if (rel.empty()) rel = fs::absolute(c.csv);
    s << (i ? ", \\\n     " : "") << quoted(rel.string()) << " using (column(" << quoted(c.x_column)
      << ")):(column(" << quoted(c.y_column) << ")*" << c.y_scale << ") with lines lw " << c.line_width
      << " lc rgb " << quoted(c.color) << " title " << quoted(c.title) << " noenhanced";
  }
  s << "\n";
  tracks::write_file_atomic(gp, s.str());

  run_gnuplot(gp, png);
}

void run_gnuplot(const std::filesystem::path& gp, const std::filesystem::path& png) {
  namespace fs = std::filesystem;
  const fs::path dir = gp.parent_path().empty() ? fs::path(".") : gp.parent_path();
  const std::string png_name = png.filename().string();
  const std::string tmp = png_name + ".tmp";
  const std::string cmd = "cd " + shell_quoted(dir.string()) + " && gnuplot -e " +
                          shell_quoted("outfile='" + tmp + "'") + " " + shell_quoted(gp.filename().string()) +
                          " 2>" + shell_quoted(png_name + ".log");
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::ifstream log(dir / (png_name + ".log"));
    std::stringstream msg;
    msg << log.rdbuf();
    throw std::runtime_error("gnuplot failed for " + gp.string() + ": " + msg.str());
  }
  fs::remove(dir / (png_name + ".log"));
  fs::rename(dir / tmp, png);
}

std::vector<Band> curve_bands(const std::vector<TickRecord>& rows, double threshold_1pm, double min_duration_s) {
  std::vector<Band> bands;
  if (rows.empty()) return bands;
  // -1 right curve, 0 straight, +1 left curve (positive curvature turns left)
  auto kind = [&](const TickRecord& r) {
    return std::abs(r.curvature_1pm) <= threshold_1pm ? 0 : (r.curvature_1pm > 0 ? 1 : -1);
  };
  std::size_t start = 0;
  for (std::size_t i = 1; i <= rows.size(); ++i) {
    if (i < rows.size() && kind(rows[i]) == kind(rows[start])) continue;
    const double t0 = rows[start].t_s, t1 = rows[i - 1].t_s;
    if (t1 - t0 >= min_duration_s) {
      const int k = kind(rows[start]);
      if (k > 0) bands.push_back({t0, t1, kLeftCurveBand, "left curve"});
      else if (k < 0) bands.push_back({t0, t1, kRightCurveBand, "right curve"});
      else bands.push_back({t0, t1, kStraightBand, "straight"});
    }
    start = i;
  }
  return bands;
}

void write_timeline_figure(const std::vector<TickRecord>& rows, const std::vector<EventRecord>& events,
                           const std::filesystem::path& png, const std::string& title) {
  namespace fs = std::filesystem;
  const fs::path dir = png.parent_path().empty() ? fs::path(".") : png.parent_path();
  fs::create_directories(dir);
  const fs::path gp = fs::path(png).replace_extension(".gp");
  const bool behaviour = std::any_of(rows.begin(), rows.end(), [](const TickRecord& r) { return !r.behaviour.empty(); });
  const std::vector<std::string> states =
      behaviour ? std::vector<std::string>{"cruise", "crosswalk", "stop_approach", "stop_hold", "light_stop",
                                           "crosswalk_yield", "obstacle", "parking"}
                : std::vector<std::string>{"waiting", "drive", "failsafe", "stopped"};
  auto state_index = [&](const TickRecord& r) {
    const std::string& s = behaviour ? r.behaviour : r.state;
    for (std::size_t i = 0; i < states.size(); ++i)
      if (states[i] == s) return static_cast<int>(i);
    return -1;
  };
  const double t0 = rows.empty() ? 0.0 : rows.front().t_s, t1 = rows.empty() ? 1.0 : rows.back().t_s;
  std::ostringstream s;
  s << "# " << title << "\n# regenerate: cd <this folder> && gnuplot " << gp.filename().string() << "\n";
  s << "set terminal pngcairo size 1100,640 enhanced font 'Sans,10'\n";
  s << "if (!exists(\"outfile\")) outfile = " << quoted(png.filename().string()) << "\n";
  s << "set output outfile\n";
  // the data inline: t, speed, commanded speed, state index (every 5th tick)
  s << "$run << EOD\n";
  char buf[128];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool change = i > 0 && state_index(rows[i]) != state_index(rows[i - 1]);
    if (i % 5 != 0 && !change && i + 1 != rows.size()) continue;
    std::snprintf(buf, sizeof buf, "%.3f %.4f %.4f %d\n", rows[i].t_s, rows[i].speed_mps, rows[i].cmd_speed_mps,
                  state_index(rows[i]));
    s << buf;
  }
  s << "EOD\n";
  s << "set multiplot layout 2,1 title " << quoted(title) << " noenhanced\n";
  s << "set xrange [" << t0 << ":" << t1 << "]\nset grid lc rgb '#dddddd'\nset lmargin 16\nset rmargin 4\n";
  // events: a dashed line each, the decisions labelled at the top of the speed panel
  int obj = 1;
  for (const auto& e : events) {
    const bool decision = e.source != "pipeline" || e.what.rfind("state:", 0) == 0;
    if (!decision) continue;
    s << "set arrow " << obj << " from " << e.t_s << ", graph 0 to " << e.t_s
      << ", graph 1 nohead lc rgb '#999999' dt 3\n";
    s << "set label " << obj << " " << quoted(e.what) << " at " << e.t_s << ", graph 1.01 rotate by 60 left font 'Sans,7' tc rgb '#444444' noenhanced\n";
    ++obj;
  }
  s << "set tmargin 5\nset ylabel 'speed (m/s)'\nset format x ''\nset key inside top right\n";
  s << "plot $run using 1:2 with lines lw 1.8 lc rgb '#1f77b4' title 'measured', \\\n"
       "     $run using 1:3 with lines lw 1.2 dt 2 lc rgb '#d62728' title 'commanded'\n";
  s << "unset label\nset tmargin 1\nset format x '%g'\nset xlabel 'time (s)'\nset ylabel "
    << quoted(behaviour ? "behaviour state" : "drive state") << "\n";
  s << "set yrange [-0.5:" << states.size() - 0.5 << "]\nset ytics (";
  for (std::size_t i = 0; i < states.size(); ++i) s << (i ? ", " : "") << quoted(states[i]) << " " << i;
  s << ") noenhanced\nunset key\n";
  s << "plot $run using 1:4 with steps lw 2 lc rgb '#2ca02c'\n";
  s << "unset multiplot\n";
  tracks::write_file_atomic(gp, s.str());
  run_gnuplot(gp, png);
}

}  // namespace auriga::sim
