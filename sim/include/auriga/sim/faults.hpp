// Sensor faults: seeded, deterministic failures of the camera, IMU, encoder and ToF sensors,
// set per scenario under `sim.sensors.faults` (everything off by default). Each fault draws
// from its own random stream derived from the scenario seed, so the same scenario and seed
// fail the same way, and turning one fault on changes no other sensor's noise. Every fault
// occurrence is an event in the run's record ("fault:camera_drop", "fault:imu_stuck_start", ...;
// the list is in docs/reliability.md).
//
// Probabilities are per sample (per captured frame for the camera). Intervals are
// [start_s, start_s + duration_s) in simulated time; a duration of 0 turns the interval off.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "auriga/stack/types.hpp"

namespace auriga::sim {

/// Camera faults. The simulator applies drops, bursts, blackouts and latency spikes to the
/// frame schedule; the runner applies frozen frames and exposure jumps to the rendered image.
struct CameraFaultsConfig {
  double drop_probability = 0.0;          // each frame lost on its own
  double burst_probability = 0.0;         // per frame: a burst of lost frames starts here
  int burst_frames = 5;                   // frames lost per burst (this one included)
  double freeze_probability = 0.0;        // per frame: the previous image is delivered again
  int freeze_frames = 1;                  // frames that repeat the image per freeze
  double latency_spike_probability = 0.0; // per frame: delivered late (later frames queue behind it)
  double latency_spike_s = 0.15;          // extra delay of a spike
  double blackout_start_s = 0.0;          // no frame is delivered in [start, start + duration)
  double blackout_duration_s = 0.0;       // 0: no blackout
  double exposure_jump_probability = 0.0; // per frame: the exposure gain jumps
  double exposure_gain_min = 0.4;         // gain of a jump, uniform in [min, max]
  double exposure_gain_max = 2.0;
  int exposure_frames = 15;               // frames the jumped gain lasts, then back to 1
};

template <class Ar>
void fields(Ar& ar, CameraFaultsConfig& c) {
  ar("drop_probability", c.drop_probability, "", 0, 1, "chance each frame is lost");
  ar("burst_probability", c.burst_probability, "", 0, 1, "chance per frame that a burst of lost frames starts");
  ar("burst_frames", c.burst_frames, "", 1, 100000, "frames lost per burst");
  ar("freeze_probability", c.freeze_probability, "", 0, 1, "chance per frame that the previous image is repeated");
  ar("freeze_frames", c.freeze_frames, "", 1, 100000, "frames repeating the image per freeze");
  ar("latency_spike_probability", c.latency_spike_probability, "", 0, 1,
     "chance per frame of a late delivery (later frames queue behind it)");
  ar("latency_spike_s", c.latency_spike_s, "s", 0, 10, "extra delay of a latency spike");
  ar("blackout_start_s", c.blackout_start_s, "s", 0, 1e6, "start of the blackout (no frames delivered)");
  ar("blackout_duration_s", c.blackout_duration_s, "s", 0, 1e6, "length of the blackout; 0: none");
  ar("exposure_jump_probability", c.exposure_jump_probability, "", 0, 1, "chance per frame of an exposure jump");
  ar("exposure_gain_min", c.exposure_gain_min, "", 0, 10, "smallest gain of a jump (uniform in [min, max])");
  ar("exposure_gain_max", c.exposure_gain_max, "", 0, 10, "largest gain of a jump");
  ar("exposure_frames", c.exposure_frames, "", 1, 100000, "frames a jumped gain lasts, then back to 1");
}

/// IMU faults on top of ImuConfig's own noise, constant bias and random-walk drift.
struct ImuFaultsConfig {
  double bias_start_s = 0.0;                  // the bias fault appears here
  double yaw_rate_bias_radps = 0.0;           // yaw-rate offset from bias_start_s on
  double heading_bias_rad = 0.0;              // heading offset from bias_start_s on
  double yaw_rate_bias_drift_radps_per_s = 0.0; // the yaw-rate offset grows by this per second
  double stuck_start_s = 0.0;                 // readings repeat the last value in [start, start + duration)
  double stuck_duration_s = 0.0;              // 0: never stuck
  double dropout_probability = 0.0;           // each sample lost
};

template <class Ar>
void fields(Ar& ar, ImuFaultsConfig& c) {
  ar("bias_start_s", c.bias_start_s, "s", 0, 1e6, "when the bias fault appears");
  ar("yaw_rate_bias_radps", c.yaw_rate_bias_radps, "rad/s", -10, 10, "yaw-rate offset from bias_start_s on");
  ar("heading_bias_rad", c.heading_bias_rad, "rad", -3.2, 3.2, "heading offset from bias_start_s on");
  ar("yaw_rate_bias_drift_radps_per_s", c.yaw_rate_bias_drift_radps_per_s, "rad/s^2", -1, 1,
     "growth of the yaw-rate offset per second from bias_start_s on");
  ar("stuck_start_s", c.stuck_start_s, "s", 0, 1e6, "start of the stuck interval (the last reading repeats)");
  ar("stuck_duration_s", c.stuck_duration_s, "s", 0, 1e6, "length of the stuck interval; 0: none");
  ar("dropout_probability", c.dropout_probability, "", 0, 1, "chance each sample is lost");
}

/// Wheel-encoder faults.
struct EncoderFaultsConfig {
  double slip_probability = 0.0;  // per sample: the wheel starts slipping
  double slip_duration_s = 0.2;   // length of one slip
  double slip_factor = 1.5;       // reported distance increments are scaled by this while slipping
  double dropout_probability = 0.0;
};

template <class Ar>
void fields(Ar& ar, EncoderFaultsConfig& c) {
  ar("slip_probability", c.slip_probability, "", 0, 1, "chance per sample that a slip starts");
  ar("slip_duration_s", c.slip_duration_s, "s", 0, 1e3, "length of a slip");
  ar("slip_factor", c.slip_factor, "", 0, 100, "scale of the distance increments while slipping (>1 spins)");
  ar("dropout_probability", c.dropout_probability, "", 0, 1, "chance each sample is lost");
}

/// Time-of-flight faults, the same for every range sensor (each has its own stream).
struct RangeFaultsConfig {
  double dropout_probability = 0.0;  // each sample lost
  double spike_probability = 0.0;    // each sample replaced by a valid reading uniform in [min, max range]
  double stuck_start_s = 0.0;        // readings repeat the last value in [start, start + duration)
  double stuck_duration_s = 0.0;     // 0: never stuck
};

template <class Ar>
void fields(Ar& ar, RangeFaultsConfig& c) {
  ar("dropout_probability", c.dropout_probability, "", 0, 1, "chance each sample is lost");
  ar("spike_probability", c.spike_probability, "", 0, 1,
     "chance each sample is a spike: valid, uniform in [min_range_m, max_range_m]");
  ar("stuck_start_s", c.stuck_start_s, "s", 0, 1e6, "start of the stuck interval (the last reading repeats)");
  ar("stuck_duration_s", c.stuck_duration_s, "s", 0, 1e6, "length of the stuck interval; 0: none");
}

/// Every sensor fault; all off by default.
struct FaultsConfig {
  CameraFaultsConfig camera;
  ImuFaultsConfig imu;
  EncoderFaultsConfig encoder;
  RangeFaultsConfig range;
};

template <class Ar>
void fields(Ar& ar, FaultsConfig& c) {
  ar("camera", c.camera, "camera faults");
  ar("imu", c.imu, "IMU faults");
  ar("encoder", c.encoder, "wheel-encoder faults");
  ar("range", c.range, "time-of-flight faults (every sensor)");
}

/// "sensors.faults.camera.exposure_gain_max = 0.1: must be >= exposure_gain_min = 0.4".
void validate(const FaultsConfig& c, std::string_view section = "faults");

/// What becomes of one captured camera frame.
struct CameraFate {
  bool delivered = true;        // false: lost (drop, burst or blackout)
  double extra_latency_s = 0.0; // a latency spike
  bool frozen = false;          // deliver the previous image instead of this one
  double exposure_gain = 1.0;   // multiply the image by this
};

/// The faults of one run. Call each method once per sample, in time order.
class SensorFaults {
 public:
  SensorFaults(const FaultsConfig& config, std::size_t range_sensors, std::uint64_t seed);

  CameraFate camera(double t_s);
  /// false: the sample is lost. Otherwise `s` may be altered (bias, stuck).
  bool imu(double t_s, stack::ImuSample& s);
  bool encoder(double t_s, stack::EncoderSample& s);
  /// A spike reads uniform in [min_m, max_m] (the sensor's range).
  bool range(double t_s, stack::RangeSample& s, double min_m, double max_m);

  /// Events since the last call ("fault:...").
  std::vector<std::string> take_events();
  const FaultsConfig& config() const { return c_; }

 private:
  static bool in(double t, double start, double duration) { return duration > 0 && t >= start && t < start + duration; }
  bool draw(std::mt19937_64& rng, double p);
  void event(std::string e) { events_.push_back(std::move(e)); }

  FaultsConfig c_;
  std::mt19937_64 camera_rng_, imu_rng_, encoder_rng_;
  std::vector<std::mt19937_64> range_rng_;
  // camera state
  int burst_left_ = 0, freeze_left_ = 0, exposure_left_ = 0;
  double gain_ = 1.0;
  bool in_blackout_ = false;
  // IMU state
  bool imu_biased_ = false, imu_stuck_ = false, have_imu_ = false;
  stack::ImuSample last_imu_;
  // encoder state
  double slip_until_s_ = -1.0, slip_extra_m_ = 0.0, last_true_distance_m_ = 0.0;
  bool have_encoder_ = false;
  // range state
  std::vector<std::optional<stack::RangeSample>> last_range_;
  std::vector<bool> range_stuck_;
  std::vector<std::string> events_;
};

}  // namespace auriga::sim
