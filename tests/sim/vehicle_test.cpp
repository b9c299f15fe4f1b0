// Validation of the raycast vehicle with its actuators against the kinematics it must match.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "auriga/sim/vehicle.hpp"
#include "auriga/sim/vehicle_sim.hpp"
#include "auriga/sim/world.hpp"

namespace auriga::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

VehicleSimConfig quiet_config() {
  VehicleSimConfig c;
  c.sensors.range.clear();
  return c;
}

// algebraic (Kasa) circle fit: x^2 + y^2 + D x + E y + F = 0
double fit_radius(const std::vector<Eigen::Vector2d>& p) {
  Eigen::MatrixXd a(p.size(), 3);
  Eigen::VectorXd b(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    a(i, 0) = p[i].x();
    a(i, 1) = p[i].y();
    a(i, 2) = 1.0;
    b(i) = -(p[i].squaredNorm());
  }
  const Eigen::Vector3d s = a.colPivHouseholderQr().solve(b);
  return std::sqrt(s(0) * s(0) / 4 + s(1) * s(1) / 4 - s(2));
}

class TurningRadius : public ::testing::TestWithParam<double> {};

// the steady-state path of the rear-axle centre is the kinematic circle L / tan(delta):
// the lateral controller's geometry depends on it
TEST_P(TurningRadius, MatchesKinematicRadiusAtLowSpeed) {
  const double delta = GetParam() * kDeg;
  VehicleSim sim(quiet_config(), std::nullopt, {}, {}, 1);
  sim.set_command({delta, 0.3});
  sim.run_until(4.0);
  std::vector<Eigen::Vector2d> pts;
  double v_over_w = 0.0;
  int n = 0;
  while (sim.t() < 12.0) {
    sim.step();
    const auto s = sim.truth().vehicle;
    if (sim.tick() % 10 == 0) {
      pts.emplace_back(s.x_m, s.y_m);
      v_over_w += s.speed_mps / s.yaw_rate_radps;
      ++n;
    }
  }
  const double expected = sim.config().vehicle.wheelbase_m / std::tan(delta);
  const double r = fit_radius(pts);
  std::cout << "[ figures ] delta " << GetParam() << " deg: fitted R " << r << " m, v/omega "
            << v_over_w / n << " m, L/tan(delta) " << expected << " m, error "
            << 100.0 * (r - expected) / expected << " %\n";
  EXPECT_NEAR(r, expected, 0.05 * expected);
  EXPECT_GT(sim.truth().vehicle.yaw_rate_radps, 0.0) << "positive steering must turn left";
}

INSTANTIATE_TEST_SUITE_P(Angles, TurningRadius, ::testing::Values(5.0, 10.0, 20.0));

TEST(Vehicle, NegativeSteeringTurnsRight) {
  VehicleSim sim(quiet_config(), std::nullopt, {}, {}, 1);
  sim.set_command({-10 * kDeg, 0.3});
  sim.run_until(3.0);
  EXPECT_LT(sim.truth().vehicle.yaw_rate_radps, -0.05);
  EXPECT_LT(sim.truth().vehicle.y_m, -0.01);
  EXPECT_GT(sim.truth().vehicle.x_m, 0.3) << "positive speed drives forward (+x)";
}

// a straight run must not drift sideways, or lane-keeping results would be the physics' fault;
// the start heading is off-axis so that no symmetry of the world frame hides a drift
TEST(Vehicle, DrivesStraightFiveMetresWithinOneCentimetre) {
  const tracks::Pose2 start{Eigen::Vector2d(1.0, -2.0), 0.6};
  VehicleSim sim(quiet_config(), std::nullopt, {}, start, 1);
  sim.set_command({0.0, 0.5});
  const Eigen::Vector2d dir(std::cos(start.heading_rad), std::sin(start.heading_rad));
  const Eigen::Vector2d normal(-dir.y(), dir.x());
  double max_dev = 0.0, along = 0.0;
  while (along < 5.0 && sim.t() < 30.0) {
    sim.step();
    const auto s = sim.truth().vehicle;
    const Eigen::Vector2d d = Eigen::Vector2d(s.x_m, s.y_m) - start.position_m;
    along = d.dot(dir);
    max_dev = std::max(max_dev, std::abs(d.dot(normal)));
  }
  std::cout << "[ figures ] straight 5 m: max lateral deviation " << max_dev * 1000 << " mm, final yaw error "
            << sim.truth().vehicle.yaw_rad - start.heading_rad << " rad\n";
  EXPECT_GE(along, 5.0);
  EXPECT_LT(max_dev, 0.01);
}

// the suspension must hold the chassis still at the sag g/(4k) it is designed around
TEST(Vehicle, SettlesAtPredictedSagWithoutJitter) {
  const VehicleSimConfig c = quiet_config();
  VehicleSim sim(c, std::nullopt, {}, {}, 1);
  sim.run_until(2.0);
  double lo = 1e9, hi = -1e9, susp = 0.0;
  int n = 0;
  while (sim.t() < 4.0) {
    sim.step();
    const double h = sim.truth().vehicle.com_height_m;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
    for (int w = 0; w < 4; ++w) susp += sim.vehicle().suspension_length_m(w);
    n += 4;
  }
  const double sag = predicted_sag_m(c.vehicle, c.world.gravity_mps2);
  const double measured_sag = c.vehicle.suspension_rest_length_m - susp / n;
  std::cout << "[ figures ] rest: predicted sag " << sag * 1000 << " mm, measured " << measured_sag * 1000
            << " mm, CoM height " << hi << " m (design " << c.vehicle.com_height_m << "), jitter "
            << (hi - lo) * 1e6 << " um\n";
  EXPECT_LT(hi - lo, 1e-4);
  EXPECT_NEAR(measured_sag, sag, 1e-4);
  EXPECT_NEAR(hi, c.vehicle.com_height_m, 1e-4);
}

// the speed loop is what the stack's speed commands go through; it must be quick and not overshoot
TEST(Vehicle, SpeedStepSettlesWithinOneSecondWithSmallOvershoot) {
  VehicleSim sim(quiet_config(), std::nullopt, {}, {}, 1);
  sim.set_command({0.0, 0.5});
  double peak = 0.0, settled_at = 0.0;
  while (sim.t() < 3.0) {
    sim.step();
    const double v = sim.truth().vehicle.speed_mps;
    peak = std::max(peak, v);
    if (std::abs(v - 0.5) > 0.025) settled_at = sim.t();  // last time outside the +-5% band
  }
  std::cout << "[ figures ] speed step 0 -> 0.5 m/s: peak " << peak << " m/s (overshoot "
            << 100.0 * (peak - 0.5) / 0.5 << " %), settled (+-5%) at " << settled_at << " s\n";
  EXPECT_LT(peak, 0.55);
  EXPECT_LT(settled_at, 1.0);
  EXPECT_NEAR(sim.truth().vehicle.speed_mps, 0.5, 0.025);
}

TEST(Vehicle, StopCommandBringsTheCarToRestAndHoldsIt) {
  VehicleSim sim(quiet_config(), std::nullopt, {}, {}, 1);
  sim.set_command({0.0, 0.5});
  sim.run_until(2.0);
  sim.set_command({0.0, 0.0});
  sim.run_until(4.0);
  const double x = sim.truth().vehicle.x_m;
  sim.run_until(6.0);
  EXPECT_NEAR(sim.truth().vehicle.speed_mps, 0.0, 1e-3);
  EXPECT_NEAR(sim.truth().vehicle.x_m, x, 1e-3);
}

TEST(Vehicle, ReversesOnNegativeSpeed) {
  VehicleSim sim(quiet_config(), std::nullopt, {}, {}, 1);
  sim.set_command({0.0, -0.3});
  sim.run_until(3.0);
  EXPECT_NEAR(sim.truth().vehicle.speed_mps, -0.3, 0.03);
  EXPECT_LT(sim.truth().vehicle.x_m, -0.5);
}

TEST(Vehicle, StableAcrossPhysicsRates) {
  for (int rate : {200, 1000}) {
    VehicleSimConfig c = quiet_config();
    c.physics_rate_hz = rate;
    VehicleSim sim(c, std::nullopt, {}, {}, 1);
    sim.set_command({10 * kDeg, 0.5});
    sim.run_until(5.0);
    const auto s = sim.truth().vehicle;
    EXPECT_NEAR(s.speed_mps, 0.5, 0.03) << rate << " Hz";
    EXPECT_NEAR(s.com_height_m, c.vehicle.com_height_m, 0.003) << rate << " Hz";
    EXPECT_NEAR(s.speed_mps / s.yaw_rate_radps, c.vehicle.wheelbase_m / std::tan(10 * kDeg), 0.08) << rate << " Hz";
  }
}

TEST(VehicleConfig, RejectsASuspensionThatBottomsOut) {
  VehicleConfig c;
  c.suspension_stiffness = 20.0;  // sag 12 cm
  try {
    validate(c);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.suspension_stiffness = 20"), std::string::npos) << e.what();
  }
  c = VehicleConfig{};
  c.servo.max_rate_radps = 0.0;
  EXPECT_THROW(validate(c), std::invalid_argument);
  EXPECT_NO_THROW(validate(VehicleConfig{}));
}

}  // namespace
}  // namespace auriga::sim
