// aurigasim track: a preset or a generated loop, exported as track.png, centerline.csv, road.yaml.
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "auriga/sim/scenario.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"
#include "commands.hpp"

namespace auriga::app {

namespace {

struct TrackOptions {
  std::string preset;
  std::uint64_t seed = 0;
  std::string out;
  std::string layout = "bfmc";
  int lanes = 2;
  double pixels_per_m = 200.0;
  tracks::GeneratorConfig gen;
};

void run_track(const TrackOptions& o, bool have_preset, bool have_seed) {
  if (have_preset == have_seed) throw std::invalid_argument("track: give exactly one of --preset NAME or --seed N");
  tracks::Road road;
  if (have_preset) {
    road = tracks::preset(o.preset);
  } else {
    tracks::GeneratorConfig cfg = o.gen;
    if (o.layout == "bfmc") cfg.layout = tracks::LaneLayout::bfmc(o.lanes);
    else if (o.layout == "highway") cfg.layout = tracks::LaneLayout::highway(o.lanes);
    else throw std::invalid_argument("track: --layout = '" + o.layout + "': expected bfmc or highway");
    try {
      road = tracks::generate(cfg, o.seed);
    } catch (const tracks::GenerationError& e) {
      // the config cannot be met: bad input, not a crash
      throw std::invalid_argument(e.what());
    }
  }
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw std::invalid_argument("track: --out = '" + o.out + "': cannot create the directory");
  }
  tracks::MapOptions map;
  map.pixels_per_m = o.pixels_per_m;
  char title[160];
  std::snprintf(title, sizeof title, "%s  (%.2f m, %d lanes)", road.name().c_str(), road.length_m(),
                road.layout().lane_count);
  map.title = title;
  tracks::write_map_png(road, dir / "track.png", map);
  tracks::write_centerline_csv(road, dir / "centerline.csv");
  tracks::save_road(road, dir / "road.yaml");
  std::cout << "track " << road.name() << ": " << road.length_m() << " m, " << road.centerline().segments().size()
            << " segments\n"
            << "wrote " << (dir / "track.png").string() << ", " << (dir / "centerline.csv").string() << ", "
            << (dir / "road.yaml").string() << "\n";
}

}  // namespace

void register_track(CLI::App& app) {
  auto opts = std::make_shared<TrackOptions>();
  CLI::App* cmd = app.add_subcommand("track", "generate or pick a road; write track.png, centerline.csv, road.yaml");
  auto* preset = cmd->add_option("--preset", opts->preset, "built-in road: oval, paper_fig8, sharp_turns");
  auto* seed = cmd->add_option("--seed", opts->seed, "generate a random closed loop from this seed");
  preset->excludes(seed);
  cmd->add_option("--out", opts->out, "output directory")->required();
  cmd->add_option("--pixels-per-m", opts->pixels_per_m, "map image scale")->capture_default_str();
  cmd->add_option("--layout", opts->layout, "lane layout of a generated road: bfmc or highway")->capture_default_str();
  cmd->add_option("--lanes", opts->lanes, "lane count of a generated road")->capture_default_str();
  auto& g = opts->gen;
  // as a scenario's generated road: the default vehicle's smallest turning radius times the margin
  g.min_lane_radius_m = sim::TrackSpec{}.turn_radius_margin * sim::vehicle_min_turn_radius_m(sim::default_scenario());
  cmd->add_option("--min-radius", g.min_radius_m, "smallest turning radius (m)")->capture_default_str();
  cmd->add_option("--min-lane-radius", g.min_lane_radius_m,
                  "smallest radius of the lanes driven, both ways round (m; default: the AurigaBot's 0.56 m x 1.1; 0 = none)")
      ->capture_default_str();
  cmd->add_option("--max-radius", g.max_radius_m, "largest arc radius (m)")->capture_default_str();
  cmd->add_option("--min-length", g.min_length_m, "loop length lower bound (m)")->capture_default_str();
  cmd->add_option("--max-length", g.max_length_m, "loop length upper bound (m)")->capture_default_str();
  cmd->add_option("--min-straight", g.min_straight_m, "shortest straight (m)")->capture_default_str();
  cmd->add_option("--max-straight", g.max_straight_m, "longest straight (m)")->capture_default_str();
  cmd->add_option("--clothoid-length", g.clothoid_length_m, "curvature transition length (m)")->capture_default_str();
  cmd->add_option("--margin", g.margin_m, "free space between non-adjacent road parts (m)")->capture_default_str();
  cmd->add_option("--max-attempts", g.max_attempts, "bounded search")->capture_default_str();
  cmd->callback([opts, preset, seed]() { run_track(*opts, preset->count() > 0, seed->count() > 0); });
}

}  // namespace auriga::app
