// Actuators as on the robot: a hobby steering servo (dead time, first-order lag, rate
// limit) and the microcontroller's speed loop (PI on the encoder speed -> motor force).
#pragma once

#include <cstdint>
#include <deque>
#include <string_view>

namespace auriga::sim {

/// Steering servo. Defaults: a hobby servo of about 0.1 s per 60 deg.
struct ServoConfig {
  double dead_time_s = 0.02;        // delay before a new command starts to act
  double time_constant_s = 0.04;    // first-order lag towards the (delayed) command
  double max_rate_radps = 10.47;    // slew limit (1.047 rad = 60 deg per 0.1 s)
  double max_angle_rad = 0.44;      // mechanical limit, symmetric (25 deg)
};

template <class Ar>
void fields(Ar& ar, ServoConfig& c) {
  ar("dead_time_s", c.dead_time_s, "s", 0, 1, "delay before a new command starts to act");
  ar("time_constant_s", c.time_constant_s, "s", 0, 2, "first-order lag (0 = none)");
  ar("max_rate_radps", c.max_rate_radps, "rad/s", 0.01, 1000, "slew-rate limit of the steering angle");
  ar("max_angle_rad", c.max_angle_rad, "rad", 0.01, 1.2, "steering limit, symmetric");
}

/// Throws std::invalid_argument: "vehicle.servo.time_constant_s = -1: must be >= 0".
void validate(const ServoConfig& c, std::string_view section = "servo");

/// Speed loop of the microcontroller: PI on the encoder speed, output a motor force at the
/// driven wheels; braking force used when the output opposes the motion.
struct SpeedLoopConfig {
  int rate_hz = 100;                 // loop rate; must divide the physics rate
  double kp_n_per_mps = 24.0;        // proportional gain, N per m/s of speed error
  double ki_n_per_m = 10.0;          // integral gain, N per m of integrated speed error
  double max_drive_force_n = 6.0;    // motor force limit (traction or reverse)
  double max_brake_force_n = 8.0;    // force limit when opposing the motion
  double feedforward_n = 0.0;        // constant force in the direction of the command (friction comp.)
  double stop_speed_mps = 0.02;      // |command| and |speed| below this: hold with the brake
};

template <class Ar>
void fields(Ar& ar, SpeedLoopConfig& c) {
  ar("rate_hz", c.rate_hz, "Hz", 1, 10000, "speed-loop rate; must divide the physics rate");
  ar("kp_n_per_mps", c.kp_n_per_mps, "N/(m/s)", 0, 1000, "proportional gain");
  ar("ki_n_per_m", c.ki_n_per_m, "N/m", 0, 10000, "integral gain");
  ar("max_drive_force_n", c.max_drive_force_n, "N", 0, 1000, "motor force limit");
  ar("max_brake_force_n", c.max_brake_force_n, "N", 0, 1000, "force limit when braking");
  ar("feedforward_n", c.feedforward_n, "N", 0, 100, "constant force along the commanded direction");
  ar("stop_speed_mps", c.stop_speed_mps, "m/s", 0, 1, "below this command and speed, hold with the brake");
}

void validate(const SpeedLoopConfig& c, std::string_view section = "speed_loop");

/// The servo's state. `update` is called every physics tick.
class Servo {
 public:
  Servo(const ServoConfig& config, double dt);
  /// Advances one tick with the command in force at this tick; returns the wheel angle.
  double update(double command_rad);
  double angle_rad() const { return angle_; }
  std::uint64_t hash(std::uint64_t h) const;

 private:
  ServoConfig c_;
  double dt_;
  std::deque<double> delay_;   // commands waiting out the dead time
  double lagged_ = 0.0;        // output of the first-order lag before the slew limit
  double angle_ = 0.0;
};

/// What the speed loop asks of the drive train.
struct DriveOutput {
  double force_n = 0.0;   // signed force at the driven wheels (positive forward)
  double brake_n = 0.0;   // brake force at every wheel (>= 0), used to hold at rest
};

/// The PI loop. `update` is called at the loop's rate with the measured (encoder) speed.
class SpeedLoop {
 public:
  explicit SpeedLoop(const SpeedLoopConfig& config);
  DriveOutput update(double command_mps, double measured_mps);
  const DriveOutput& output() const { return out_; }
  double integral() const { return integral_; }
  std::uint64_t hash(std::uint64_t h) const;

 private:
  SpeedLoopConfig c_;
  double dt_;
  double integral_ = 0.0;  // integrated speed error, m
  DriveOutput out_;
};

}  // namespace auriga::sim
