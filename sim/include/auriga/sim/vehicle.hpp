// The car: a btRaycastVehicle with a 1:10 AurigaBot preset.
//
// The vehicle frame ("base") has its origin on the ground below the centre of the rear
// axle at the design ride height, x forward, y left, z up (REP-103). Mount poses of
// sensors and the camera are given in this frame; the truth pose (x, y, yaw) is its pose.
//
// Suspension: Bullet's raycast-vehicle suspension force is stiffness * compression * chassis
// mass per wheel, so at rest on four wheels the compression (sag) is g / (4 k) whatever the
// mass. The heave mode is x'' + 4 c x' + 4 k x = 0, so the damping ratio is c / sqrt(k); the
// config states the ratio and the damping coefficient is derived from it.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>

#include <Eigen/Geometry>

#include "auriga/sim/actuators.hpp"
#include "auriga/tracks/road.hpp"

class btRaycastVehicle;
class btRigidBody;

namespace auriga::sim {

class World;

/// Which wheels the motor drives.
enum class DriveLayout { Rear, Front, All };

/// Geometry, mass, suspension and tyres of the car, and its actuators.
struct VehicleConfig {
  double wheelbase_m = 0.26;            // front to rear axle
  double track_m = 0.162;               // between the left and right wheel centres
  double wheel_radius_m = 0.0325;       // rolling radius
  double wheel_width_m = 0.027;         // tyre width (drawing only)
  double mass_kg = 2.0;                 // whole car
  double com_x_m = 0.13;                // centre of mass ahead of the rear axle
  double com_height_m = 0.045;          // centre of mass above the ground at rest (low)
  double chassis_length_m = 0.40;       // collision box, centred on the centre of mass
  double chassis_width_m = 0.19;        // collision box width
  double chassis_height_m = 0.05;       // collision box height
  double suspension_stiffness = 300.0;  // k, 1/s^2 per unit chassis mass per wheel; sag = g / (4 k)
  double suspension_damping_ratio = 0.7;  // heave-mode damping ratio (c = ratio * sqrt(k))
  double suspension_rest_length_m = 0.025;  // unloaded spring length
  double suspension_travel_m = 0.02;    // allowed compression / extension from the rest length
  double tyre_friction = 1.0;           // Coulomb coefficient of the tyres (Bullet frictionSlip)
  double roll_influence = 1.0;          // 1 = side forces at the contact patch (physical)
  double rolling_resistance_n = 0.2;    // drive-train and tyre losses opposing the motion
  bool ackermann = true;                // inner front wheel steers more (exact Ackermann)
  DriveLayout drive = DriveLayout::Rear;
  ServoConfig servo;                    // steering servo
  SpeedLoopConfig speed_loop;           // the microcontroller's speed loop
};

template <class Ar>
void fields(Ar& ar, VehicleConfig& c) {
  ar("wheelbase_m", c.wheelbase_m, "m", 0.05, 2.0, "front to rear axle");
  ar("track_m", c.track_m, "m", 0.03, 2.0, "between left and right wheel centres");
  ar("wheel_radius_m", c.wheel_radius_m, "m", 0.005, 0.5, "wheel rolling radius");
  ar("wheel_width_m", c.wheel_width_m, "m", 0.001, 0.5, "tyre width (drawing only)");
  ar("mass_kg", c.mass_kg, "kg", 0.05, 1000, "mass of the whole car");
  ar("com_x_m", c.com_x_m, "m", -1, 3, "centre of mass ahead of the rear axle");
  ar("com_height_m", c.com_height_m, "m", 0.005, 2, "centre of mass above the ground at rest");
  ar("chassis_length_m", c.chassis_length_m, "m", 0.01, 5, "collision box length");
  ar("chassis_width_m", c.chassis_width_m, "m", 0.01, 5, "collision box width");
  ar("chassis_height_m", c.chassis_height_m, "m", 0.005, 2, "collision box height");
  ar("suspension_stiffness", c.suspension_stiffness, "1/s^2", 1, 100000,
     "per unit chassis mass per wheel; sag = g/(4k)");
  ar("suspension_damping_ratio", c.suspension_damping_ratio, "", 0, 5, "heave-mode damping ratio");
  ar("suspension_rest_length_m", c.suspension_rest_length_m, "m", 0.001, 1, "unloaded spring length");
  ar("suspension_travel_m", c.suspension_travel_m, "m", 0.001, 1, "travel either side of the rest length");
  ar("tyre_friction", c.tyre_friction, "", 0, 10, "tyre friction coefficient");
  ar("roll_influence", c.roll_influence, "", 0, 1, "height of side forces: 1 at the contact patch");
  ar("rolling_resistance_n", c.rolling_resistance_n, "N", 0, 100, "losses opposing the motion");
  ar("ackermann", c.ackermann, "", 0, 1, "Ackermann steering geometry (else parallel)");
  ar.choice("drive", c.drive,
            {{"rear", DriveLayout::Rear}, {"front", DriveLayout::Front}, {"all", DriveLayout::All}},
            "driven wheels");
  ar("servo", c.servo, "steering servo");
  ar("speed_loop", c.speed_loop, "speed loop (PI on the encoder speed)");
}

/// Throws std::invalid_argument: "vehicle.suspension_stiffness = 0: must be > 0". Checks the
/// nested servo and speed loop too ("vehicle.servo.max_rate_radps = ...").
void validate(const VehicleConfig& c, std::string_view section = "vehicle");

/// Predicted static compression of each spring, g / (4 k).
double predicted_sag_m(const VehicleConfig& c, double gravity_mps2 = 9.81);

/// Wheel order everywhere: front left, front right, rear left, rear right.
enum WheelIndex : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

/// Truth state of the chassis.
struct VehicleState {
  double x_m = 0.0;               // base frame origin (below the rear-axle centre), world
  double y_m = 0.0;
  double z_m = 0.0;               // height of the base origin (0 at the design ride height)
  double yaw_rad = 0.0;           // wrapped to (-pi, pi]
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double speed_mps = 0.0;         // rear-axle centre velocity along the heading
  double lateral_speed_mps = 0.0; // rear-axle centre velocity to the left
  double yaw_rate_radps = 0.0;
  double com_height_m = 0.0;      // chassis centre of mass above the ground
};

/// The Bullet raycast vehicle in a World. Non-copyable; removes itself from the world.
class Vehicle {
 public:
  /// Places the car at rest at `start` (base pose on the ground) at the predicted ride height.
  Vehicle(World& world, const VehicleConfig& config, const tracks::Pose2& start);
  ~Vehicle();
  Vehicle(const Vehicle&) = delete;
  Vehicle& operator=(const Vehicle&) = delete;

  const VehicleConfig& config() const { return c_; }

  /// Applies a steering angle (the servo's output; the Ackermann split happens here),
  /// a signed drive force (shared by the driven wheels) and a brake force (every wheel).
  /// Rolling resistance is added against the motion.
  void apply(double steer_rad, double drive_force_n, double brake_force_n, double dt);
  /// Call after every World::step: integrates the wheel distances.
  void after_step();

  VehicleState state() const;
  /// Base-frame pose in the world (3D).
  Eigen::Isometry3d base_pose() const;
  /// Ground contact point of a wheel (world); the hard point projected down when airborne.
  Eigen::Vector3d wheel_contact(int wheel) const;
  bool wheel_in_contact(int wheel) const;
  double suspension_length_m(int wheel) const;
  /// Distance rolled by a wheel since the start (signed, from Bullet's wheel rotation).
  double wheel_distance_m(int wheel) const;
  double steer_rad() const { return steer_; }
  /// Hash of the full physical state (chassis transform and velocities, wheel states).
  std::uint64_t hash(std::uint64_t h) const;

 private:
  struct Impl;
  World& world_;
  VehicleConfig c_;
  double steer_ = 0.0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace auriga::sim
