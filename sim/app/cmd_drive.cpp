// aurigasim drive: an open-loop drive at a constant steering angle and speed, for validation.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "auriga/sim/scenario.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/tracks/generator.hpp"
#include "auriga/tracks/io.hpp"
#include "commands.hpp"

namespace auriga::app {

namespace {

struct DriveOptions {
  double steer_deg = 0.0;
  double speed_mps = 0.3;
  double duration_s = 10.0;
  std::string track;
  std::string out;
  int rate_hz = 50;
  int physics_rate_hz = sim::default_scenario().sim.physics_rate_hz;  // the scenarios' default (600 Hz)
  std::uint64_t seed = 1;
};

void run_drive(const DriveOptions& o) {
  if (!(o.duration_s > 0.0) || o.duration_s > 36000.0)
    throw std::invalid_argument("drive: --duration = " + std::to_string(o.duration_s) + ": must be within (0, 36000] s");
  if (std::abs(o.speed_mps) > 10.0)
    throw std::invalid_argument("drive: --speed = " + std::to_string(o.speed_mps) + ": must be within [-10, 10] m/s");
  sim::VehicleSimConfig config;
  config.physics_rate_hz = o.physics_rate_hz;
  sim::check_physics_rate("drive: --physics-rate", o.physics_rate_hz);
  sim::check_rate_divides("drive: --rate", o.rate_hz, o.physics_rate_hz);
  // the default rates may not divide a custom physics rate: use the largest rate that does
  const int p = o.physics_rate_hz;
  config.vehicle.speed_loop.rate_hz = std::gcd(p, config.vehicle.speed_loop.rate_hz);
  config.sensors.imu.rate_hz = std::gcd(p, config.sensors.imu.rate_hz);
  config.sensors.encoder.rate_hz = std::gcd(p, config.sensors.encoder.rate_hz);
  config.sensors.camera.rate_hz = std::gcd(p, config.sensors.camera.rate_hz);
  for (auto& r : config.sensors.range) r.rate_hz = std::gcd(p, r.rate_hz);
  const double limit_deg = config.vehicle.servo.max_angle_rad * 180.0 / std::numbers::pi;
  if (std::abs(o.steer_deg) > limit_deg)
    throw std::invalid_argument("drive: --steer-deg = " + std::to_string(o.steer_deg) +
                                ": beyond the steering limit of " + std::to_string(limit_deg) + " deg");

  std::optional<tracks::Road> road;
  tracks::Pose2 start;
  if (!o.track.empty()) {
    road = tracks::preset(o.track);
    start = road->lane_pose_at(0.0);
  }
  const std::filesystem::path dir(o.out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::invalid_argument("drive: --out = '" + o.out + "': cannot create the directory");

  sim::VehicleSim vs(config, road, {}, start, o.seed);
  vs.set_command({o.steer_deg * std::numbers::pi / 180.0, o.speed_mps});
  const std::int64_t every = vs.clock().period_ticks(o.rate_hz);
  const std::int64_t end = static_cast<std::int64_t>(std::llround(o.duration_s * o.physics_rate_hz));
  std::string csv = "t,x,y,yaw,speed,steer\n";
  char line[256];
  int departures = 0;
  auto row = [&] {
    const auto s = vs.truth();
    std::snprintf(line, sizeof line, "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f\n", s.t_s, s.vehicle.x_m, s.vehicle.y_m,
                  s.vehicle.yaw_rad, s.vehicle.speed_mps, s.steer_rad);
    csv += line;
  };
  row();
  while (vs.tick() < end) {
    vs.step();
    departures += static_cast<int>(vs.new_departures().size());
    if (vs.tick() % every == 0) row();
  }
  tracks::write_file_atomic(dir / "trajectory.csv", csv);

  const auto s = vs.truth().vehicle;
  std::cout << "drive: " << o.duration_s << " s at " << o.speed_mps << " m/s, steer " << o.steer_deg << " deg\n";
  std::printf("final pose x %.4f m, y %.4f m, yaw %.4f rad, speed %.4f m/s\n", s.x_m, s.y_m, s.yaw_rad, s.speed_mps);
  if (o.steer_deg != 0.0 && std::abs(s.yaw_rate_radps) > 1e-6) {
    const double kinematic = config.vehicle.wheelbase_m / std::tan(o.steer_deg * std::numbers::pi / 180.0);
    std::printf("turning radius (v / yaw rate) %.4f m, kinematic L / tan(delta) %.4f m\n",
                s.speed_mps / s.yaw_rate_radps, kinematic);
  }
  if (road) {
    const auto& g = vs.ground_truth();
    std::printf("track %s: station %.3f m, lateral %.4f m, heading error %.4f rad, %d wheel marking crossings\n",
                o.track.c_str(), g.station_m, g.lateral_m, g.heading_error_rad, departures);
  }
  std::cout << "wrote " << (dir / "trajectory.csv").string() << " (" << o.rate_hz << " Hz)\n";
}

}  // namespace

void register_drive(CLI::App& app) {
  auto opts = std::make_shared<DriveOptions>();
  CLI::App* cmd = app.add_subcommand("drive", "open-loop drive at a constant steering angle and speed; "
                                              "writes trajectory.csv (t,x,y,yaw,speed,steer)");
  cmd->add_option("--steer-deg", opts->steer_deg, "front-wheel steering angle, deg, positive left")->capture_default_str();
  cmd->add_option("--speed", opts->speed_mps, "commanded speed, m/s")->capture_default_str();
  cmd->add_option("--duration", opts->duration_s, "simulated time, s")->capture_default_str();
  cmd->add_option("--track", opts->track, "start in the driving lane of a preset road: oval, paper_fig8, sharp_turns");
  cmd->add_option("--out", opts->out, "output directory")->required();
  cmd->add_option("--rate", opts->rate_hz, "trajectory rows per second; must divide the physics rate")->capture_default_str();
  cmd->add_option("--physics-rate", opts->physics_rate_hz, "physics tick rate, Hz (the scenarios' default)")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "scenario seed (sensor noise)")->capture_default_str();
  cmd->callback([opts] { run_drive(*opts); });
}

}  // namespace auriga::app
