// aurigasim: the headless closed-loop simulator's command line.
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "auriga/sim/archive.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"AurigaSim: headless closed-loop simulator for 1:10 autonomous cars"};
  app.require_subcommand(0, 1);
  app.fallthrough();  // --verbose is accepted after the command too
  // OpenCV logs its own warnings (a file it cannot read) before the message that names the
  // cause; keep its errors only, unless asked (--verbose, or OPENCV_LOG_LEVEL set)
  bool verbose = false;
  for (int i = 1; i < argc; ++i) verbose = verbose || std::strcmp(argv[i], "--verbose") == 0;
  if (!verbose && std::getenv("OPENCV_LOG_LEVEL") == nullptr)
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  bool verbose_flag = false;  // read from argv above, before any command runs
  app.add_flag("--verbose", verbose_flag, "also show OpenCV's own log messages (warnings)");
  auriga::app::register_track(app);
  auriga::app::register_drive(app);
  auriga::app::register_render(app);
  auriga::app::register_lanes(app);
  auriga::app::register_eval(app);
  auriga::app::register_signs(app);
  auriga::app::register_dataset(app);
  auriga::app::register_run(app);
  app.footer("With no command, runs the default scenario into out/default.\n"
             "Exit codes: 0 ok, 1 a check failed, 2 bad input, 3 runtime error.");
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) return auriga::app::run_default();
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? auriga::app::kOk : auriga::app::kBadInput;
  } catch (const auriga::app::CheckFailed& e) {
    std::cerr << "aurigasim: " << e.what() << "\n";
    return auriga::app::kFailed;
  } catch (const auriga::sim::ScenarioError& e) {
    std::cerr << "aurigasim: " << e.what() << "\n";
    return auriga::app::kBadInput;
  } catch (const auriga::tracks::RoadFileError& e) {
    std::cerr << "aurigasim: " << e.what() << "\n";
    return auriga::app::kBadInput;
  } catch (const auriga::tracks::GenerationError& e) {
    std::cerr << "aurigasim: " << e.what() << "\n";
    return auriga::app::kBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << "aurigasim: " << e.what() << "\n";
    return auriga::app::kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "aurigasim: " << e.what() << "\n";
    return auriga::app::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "aurigasim: error: " << e.what() << "\n";
    return auriga::app::kRuntimeError;
  }
  return auriga::app::kOk;
}
