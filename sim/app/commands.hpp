// Subcommands of `aurigasim`; each group registers itself on the app.
#pragma once

#include <stdexcept>

#include <CLI/CLI.hpp>

namespace auriga::app {

/// Exit codes of aurigasim (documented in the README).
enum ExitCode : int {
  kOk = 0,          // success
  kFailed = 1,      // ran, but a check failed (e.g. compare over threshold)
  kBadInput = 2,    // bad command line, scenario, map or config file
  kRuntimeError = 3 // an unexpected failure while running
};

/// Thrown by a command whose run finished but whose check failed (exit code 1).
class CheckFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void register_track(CLI::App& app);      // aurigasim track
void register_drive(CLI::App& app);      // aurigasim drive
void register_render(CLI::App& app);     // aurigasim render
void register_lanes(CLI::App& app);      // aurigasim lanes, aurigasim calibrate
void register_eval(CLI::App& app);       // aurigasim eval lanes
void register_signs(CLI::App& app);      // aurigasim train signs, calibrate sign-distance (after register_lanes)
void register_dataset(CLI::App& app);    // aurigasim dataset signs
void register_run(CLI::App& app);        // aurigasim run, plot, sweep, merge, compare, scenario-doc
/// `aurigasim` with no arguments: the default scenario into out/default.
int run_default();

}  // namespace auriga::app
