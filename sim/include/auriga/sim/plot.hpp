// Plots through gnuplot: every PNG has its .gp script beside it, so anyone can restyle it
// (`cd DIR && gnuplot NAME.gp`).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "auriga/sim/recorder.hpp"

namespace auriga::sim {

/// One line of a plot, read from a CSV file with a header row.
struct Curve {
  std::string title;
  std::filesystem::path csv;     // data file (column names in its first row)
  std::string x_column = "t_s";
  std::string y_column = "lateral_m";
  double y_scale = 1.0;          // e.g. 100 to plot metres as centimetres
  std::string color = "#1f77b4";
  double line_width = 1.5;
};

/// A shaded interval of x.
struct Band {
  double x0 = 0.0;
  double x1 = 0.0;
  std::string color = "#cce5ff";
  std::string label;             // drawn at the top of the band when not empty
};

struct PlotSpec {
  std::string title;
  std::string x_label = "time (s)";
  std::string y_label = "distance from midline (cm)";
  std::vector<Curve> curves;
  std::vector<Band> bands;
  std::vector<double> y_lines;   // horizontal reference lines (in plotted units)
  int width_px = 1100;
  int height_px = 520;
};

/// Writes `png` and `png` with extension .gp; runs gnuplot. Throws std::runtime_error when
/// gnuplot fails. The PNG appears atomically (rendered to a temporary name, then renamed).
void write_plot(const PlotSpec& spec, const std::filesystem::path& png);

/// Runs the gnuplot script `gp` in its folder with `outfile` set to a temporary name, then
/// renames that to `png` (which must be in the same folder). Throws std::runtime_error with
/// gnuplot's messages when it fails.
void run_gnuplot(const std::filesystem::path& gp, const std::filesystem::path& png);

/// Band colours of the midline figures: left curves, right curves, straights.
inline constexpr const char* kLeftCurveBand = "#9ecae1";   // light blue
inline constexpr const char* kRightCurveBand = "#fdd66b";  // yellow
inline constexpr const char* kStraightBand = "#b7e4b0";    // light green

/// The paper's Fig. 8 highlights from the road curvature seen along a run (|curvature| above
/// `threshold_1pm` is a curve): left curves light blue, right curves yellow, straights green,
/// each band labelled by what it is ("left curve", "right curve", "straight").
std::vector<Band> curve_bands(const std::vector<TickRecord>& rows, double threshold_1pm = 0.2,
                              double min_duration_s = 0.5);

/// The run's timeline: speed (measured and commanded) above the state (the behaviour layer's
/// when it ran, else the pipeline's drive state), the stack's events as labelled vertical
/// lines through both. Writes `png` and its .gp script (the data inline).
void write_timeline_figure(const std::vector<TickRecord>& rows, const std::vector<EventRecord>& events,
                           const std::filesystem::path& png, const std::string& title);

}  // namespace auriga::sim
