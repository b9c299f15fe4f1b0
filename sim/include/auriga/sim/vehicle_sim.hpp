// One simulated car in its world: physics, actuators, sensors and ground truth stepped
// together at the physics rate. The closed-loop runner drives it tick by tick:
//
//   VehicleSim sim(config, road, props, start, seed);
//   while (...) {
//     for (const auto& s : sim.delivered().imu) stack.on_imu(s);   // samples arriving now
//     sim.set_command(stack.step(sim.t()));                         // any tick
//     sim.step();                                                    // t -> t + dt
//   }
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "auriga/sim/actors.hpp"
#include "auriga/sim/actuators.hpp"
#include "auriga/sim/ground_truth.hpp"
#include "auriga/sim/scheduler.hpp"
#include "auriga/sim/sensors.hpp"
#include "auriga/sim/vehicle.hpp"
#include "auriga/sim/world.hpp"
#include "auriga/stack/types.hpp"
#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// Everything about the simulated car and its world except the road, props and seed.
struct VehicleSimConfig {
  int physics_rate_hz = 500;       // physics tick rate; every other rate must divide it
  WorldConfig world;
  VehicleConfig vehicle;
  SensorsConfig sensors;
  GroundTruthConfig ground_truth;
};

template <class Ar>
void fields(Ar& ar, VehicleSimConfig& c) {
  ar("physics_rate_hz", c.physics_rate_hz, "Hz", 1, 100000, "physics tick rate (stable 200-1000 Hz)");
  ar("world", c.world, "physical world");
  ar("vehicle", c.vehicle, "the car (1:10 AurigaBot preset)");
  ar("sensors", c.sensors, "sensors");
  ar("ground_truth", c.ground_truth, "where the ground truth is measured");
}

/// Validates every part and that every rate divides the physics rate. `prefix` is put in
/// front of every key path ("" gives "sensors.imu.rate_hz = 7: must divide the physics rate 500 Hz").
void validate(const VehicleSimConfig& c, std::string_view prefix = "");

/// Sensor samples delivered at the current tick (after their latency), oldest first.
struct SensorDeliveries {
  std::vector<stack::ImuSample> imu;
  std::vector<stack::EncoderSample> encoder;
  std::vector<stack::RangeSample> range;
  std::vector<CameraCapture> camera;  // frames to hand to the stack now (render from base_pose)
  void clear() { imu.clear(); encoder.clear(); range.clear(); camera.clear(); }
};

/// Truth of the car at the current tick.
struct TruthState {
  double t_s = 0.0;
  VehicleState vehicle;             // pose, speed, yaw rate
  double steer_rad = 0.0;           // servo output (the Ackermann mean angle)
  double drive_force_n = 0.0;       // speed-loop output
  double brake_force_n = 0.0;
  stack::Command command;           // command in force
};

class VehicleSim {
 public:
  /// `road` may be empty (flat ground, no ground truth). `start` is the base pose on the ground.
  /// Throws std::invalid_argument for a bad config.
  /// `pedestrians` become kinematic boxes, moved every tick to their scheduled pose at the end
  /// of the step (the sensors see them from the first sample on).
  VehicleSim(const VehicleSimConfig& config, std::optional<tracks::Road> road,
             const std::vector<tracks::Prop>& props, const tracks::Pose2& start, std::uint64_t seed,
             const std::vector<PedestrianPath>& pedestrians = {});
  ~VehicleSim();
  VehicleSim(const VehicleSim&) = delete;
  VehicleSim& operator=(const VehicleSim&) = delete;

  /// The command in force from the current tick on (the servo's dead time applies).
  void set_command(const stack::Command& command) { command_ = command; }
  /// Advances one physics tick; then samples the sensors due at the new tick, delivers
  /// what is due, and updates the ground truth and events.
  void step();
  /// Steps until t() >= t_s (whole ticks).
  void run_until(double t_s);
  const std::vector<PedestrianPath>& pedestrians() const { return pedestrians_; }

  const Scheduler& clock() const { return clock_; }
  std::int64_t tick() const { return clock_.tick(); }
  double t() const { return clock_.t(); }
  const VehicleSimConfig& config() const { return c_; }

  const SensorDeliveries& delivered() const { return delivered_; }
  /// Camera frames captured at this tick (delivered `latency_s` later through delivered()).
  const std::vector<CameraCapture>& captured() const { return captured_; }
  TruthState truth() const;
  const GroundTruth& ground_truth() const;
  bool has_road() const { return truth_tracker_ != nullptr; }
  const std::vector<ContactEvent>& new_contacts() const { return world_->new_contacts(); }
  const std::vector<LaneDepartureEvent>& new_departures() const;
  /// Sensor faults that happened at this tick ("fault:camera_drop", ...).
  const std::vector<std::string>& new_faults() const { return fault_events_; }

  /// Hash of the physical, actuator and sensor state at this tick (determinism checks).
  std::uint64_t state_hash() const;

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  const Vehicle& vehicle() const { return *vehicle_; }
  const std::vector<RangeSensor>& range_sensors() const { return ranges_; }

 private:
  void observe();
  void add_pedestrians(const std::vector<PedestrianPath>& pedestrians);
  double rear_distance_m() const;

  VehicleSimConfig c_;
  Scheduler clock_;
  std::unique_ptr<World> world_;        // declared before the vehicle: destroyed after it
  std::unique_ptr<Vehicle> vehicle_;
  Servo servo_;
  SpeedLoop speed_loop_;
  Encoder loop_encoder_;                // the microcontroller's own reading of the encoder
  Imu imu_;
  Encoder encoder_;
  std::vector<RangeSensor> ranges_;
  SensorFaults faults_;
  std::vector<std::string> fault_events_;
  std::int64_t last_camera_delivery_ = 0;
  std::unique_ptr<GroundTruthTracker> truth_tracker_;
  GroundTruth no_truth_;
  std::vector<LaneDepartureEvent> no_departures_;

  stack::Command command_;
  DriveOutput drive_;
  std::int64_t imu_latency_ = 0, encoder_latency_ = 0, camera_latency_ = 0;
  std::vector<std::int64_t> range_latency_;
  DelayQueue<stack::ImuSample> imu_queue_;
  DelayQueue<stack::EncoderSample> encoder_queue_;
  std::vector<DelayQueue<stack::RangeSample>> range_queues_;
  DelayQueue<CameraCapture> camera_queue_;
  SensorDeliveries delivered_;
  std::vector<CameraCapture> captured_;
  std::vector<PedestrianPath> pedestrians_;
  std::vector<int> pedestrian_handles_;
};

}  // namespace auriga::sim
