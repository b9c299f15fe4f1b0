#include "auriga/sim/vehicle_sim.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "config_check.hpp"
#include "hash.hpp"

namespace auriga::sim {

namespace {
std::string key(std::string_view prefix, std::string_view name) {
  return prefix.empty() ? std::string(name) : detail::join(prefix, name);
}

// one random stream per consumer
enum Stream : std::uint64_t { kImuStream = 1, kRangeStream = 100 };

VehicleSimConfig checked(const VehicleSimConfig& c) {
  validate(c);
  return c;
}
}  // namespace

void validate(const VehicleSimConfig& c, std::string_view prefix) {
  check_physics_rate(key(prefix, "physics_rate_hz"), c.physics_rate_hz);
  validate(c.world, key(prefix, "world"));
  validate(c.vehicle, key(prefix, "vehicle"));
  check_rate_divides(key(prefix, "vehicle.speed_loop.rate_hz"), c.vehicle.speed_loop.rate_hz, c.physics_rate_hz);
  validate(c.sensors, c.physics_rate_hz, key(prefix, "sensors"));
  validate(c.ground_truth, key(prefix, "ground_truth"));
}

VehicleSim::VehicleSim(const VehicleSimConfig& config, std::optional<tracks::Road> road,
                       const std::vector<tracks::Prop>& props, const tracks::Pose2& start, std::uint64_t seed,
                       const std::vector<PedestrianPath>& pedestrians)
    : c_(checked(config)),
      clock_(c_.physics_rate_hz),
      world_(std::make_unique<World>(c_.world, props)),
      vehicle_(std::make_unique<Vehicle>(*world_, c_.vehicle, start)),
      servo_(c_.vehicle.servo, clock_.dt()),
      speed_loop_(c_.vehicle.speed_loop),
      loop_encoder_(EncoderConfig{.rate_hz = c_.vehicle.speed_loop.rate_hz,
                                  .ticks_per_rev = c_.sensors.encoder.ticks_per_rev},
                    c_.vehicle.wheel_radius_m),
      imu_(c_.sensors.imu, derive_seed(seed, kImuStream)),
      encoder_(c_.sensors.encoder, c_.vehicle.wheel_radius_m),
      faults_(c_.sensors.faults, c_.sensors.range.size(), seed) {
  for (std::size_t i = 0; i < c_.sensors.range.size(); ++i) {
    ranges_.emplace_back(c_.sensors.range[i], static_cast<int>(i), derive_seed(seed, kRangeStream + i));
    range_latency_.push_back(clock_.latency_ticks(c_.sensors.range[i].latency_s));
    range_queues_.emplace_back();
  }
  imu_latency_ = clock_.latency_ticks(c_.sensors.imu.latency_s);
  encoder_latency_ = clock_.latency_ticks(c_.sensors.encoder.latency_s);
  camera_latency_ = clock_.latency_ticks(c_.sensors.camera.latency_s);
  if (road) truth_tracker_ = std::make_unique<GroundTruthTracker>(std::move(*road), c_.ground_truth);
  drive_ = DriveOutput{0.0, c_.vehicle.speed_loop.max_brake_force_n};
  add_pedestrians(pedestrians);
  observe();
}

VehicleSim::~VehicleSim() = default;

double VehicleSim::rear_distance_m() const {
  return 0.5 * (vehicle_->wheel_distance_m(kRearLeft) + vehicle_->wheel_distance_m(kRearRight));
}

void VehicleSim::step() {
  const double dt = clock_.dt();
  const double steer = servo_.update(command_.steer_rad);
  if (clock_.due(c_.vehicle.speed_loop.rate_hz)) {
    const double measured = loop_encoder_.sample(clock_.t(), rear_distance_m()).speed_mps;
    drive_ = speed_loop_.update(command_.speed_mps, measured);
  }
  vehicle_->apply(steer, drive_.force_n, drive_.brake_n, dt);
  // kinematic actors: where they are at the end of this step
  for (std::size_t i = 0; i < pedestrians_.size(); ++i) {
    const PedestrianState st = pedestrians_[i].at(clock_.time_of(clock_.tick() + 1));
    world_->move_actor(pedestrian_handles_[i], {st.x_m, st.y_m, st.yaw_rad});
  }
  world_->step(dt, clock_.tick() + 1, clock_.time_of(clock_.tick() + 1));
  vehicle_->after_step();
  clock_.advance();
  observe();
}

void VehicleSim::add_pedestrians(const std::vector<PedestrianPath>& pedestrians) {
  for (const PedestrianPath& p : pedestrians) {
    const PedestrianState st = p.at(clock_.t());
    // the box's x axis is its facing (walking) direction
    pedestrian_handles_.push_back(
        world_->add_actor(p.spec().id, p.spec().depth_m, p.spec().width_m, p.spec().height_m, {st.x_m, st.y_m, st.yaw_rad}));
    pedestrians_.push_back(p);
  }
}

void VehicleSim::run_until(double t_s) {
  while (clock_.t() < t_s) step();
}

void VehicleSim::observe() {
  const std::int64_t k = clock_.tick();
  const double t = clock_.t();
  delivered_.clear();
  captured_.clear();
  const VehicleState s = vehicle_->state();
  const Eigen::Isometry3d base = vehicle_->base_pose();

  // each sample passes through the faults (which may alter or drop it) on its way to the queue
  if (clock_.due(c_.sensors.imu.rate_hz)) {
    stack::ImuSample smp = imu_.sample(t, s.yaw_rad, s.yaw_rate_radps);
    if (faults_.imu(t, smp)) imu_queue_.push(k + imu_latency_, smp);
  }
  if (clock_.due(c_.sensors.encoder.rate_hz)) {
    stack::EncoderSample smp = encoder_.sample(t, rear_distance_m());
    if (faults_.encoder(t, smp)) encoder_queue_.push(k + encoder_latency_, smp);
  }
  for (std::size_t i = 0; i < ranges_.size(); ++i) {
    if (clock_.due(ranges_[i].config().rate_hz)) {
      stack::RangeSample smp = ranges_[i].sample(t, base, *world_);
      const RangeSensorConfig& rc = ranges_[i].config();
      if (faults_.range(t, smp, rc.min_range_m, rc.max_range_m)) range_queues_[i].push(k + range_latency_[i], smp);
    }
  }
  if (c_.sensors.camera.enabled && clock_.due(c_.sensors.camera.rate_hz)) {
    CameraCapture cap{k, t, base};
    captured_.push_back(cap);
    const CameraFate fate = faults_.camera(t);
    if (fate.delivered) {
      cap.frozen = fate.frozen;
      cap.exposure_gain = fate.exposure_gain;
      // a late frame holds up the ones behind it (frames arrive in order)
      last_camera_delivery_ =
          std::max(last_camera_delivery_, k + camera_latency_ + clock_.latency_ticks(fate.extra_latency_s));
      camera_queue_.push(last_camera_delivery_, cap);
    }
  }
  fault_events_ = faults_.take_events();
  imu_queue_.pop_due(k, delivered_.imu);
  encoder_queue_.pop_due(k, delivered_.encoder);
  // one queue per sensor keeps each sorted whatever the latencies; delivered in sensor order
  for (auto& q : range_queues_) q.pop_due(k, delivered_.range);
  camera_queue_.pop_due(k, delivered_.camera);

  if (truth_tracker_) {
    std::array<Eigen::Vector2d, 4> wheels;
    for (int w = 0; w < 4; ++w) wheels[w] = vehicle_->wheel_contact(w).head<2>();
    truth_tracker_->update(k, t, Eigen::Vector2d(s.x_m, s.y_m), s.yaw_rad, wheels);
  }
}

TruthState VehicleSim::truth() const {
  TruthState s;
  s.t_s = clock_.t();
  s.vehicle = vehicle_->state();
  s.steer_rad = servo_.angle_rad();
  s.drive_force_n = drive_.force_n;
  s.brake_force_n = drive_.brake_n;
  s.command = command_;
  return s;
}

const GroundTruth& VehicleSim::ground_truth() const {
  return truth_tracker_ ? truth_tracker_->truth() : no_truth_;
}

const std::vector<LaneDepartureEvent>& VehicleSim::new_departures() const {
  return truth_tracker_ ? truth_tracker_->new_departures() : no_departures_;
}

std::uint64_t VehicleSim::state_hash() const {
  std::uint64_t h = detail::kHashSeed;
  h = detail::hash_value(h, clock_.tick());
  h = vehicle_->hash(h);
  h = servo_.hash(h);
  h = speed_loop_.hash(h);
  for (const auto& s : delivered_.imu) {
    h = detail::hash_value(h, s.stamp_s);
    h = detail::hash_value(h, s.heading_rad);
    h = detail::hash_value(h, s.yaw_rate_radps);
  }
  for (const auto& s : delivered_.encoder) {
    h = detail::hash_value(h, s.distance_m);
    h = detail::hash_value(h, s.speed_mps);
  }
  for (const auto& s : delivered_.range) {
    h = detail::hash_value(h, s.sensor);
    h = detail::hash_value(h, s.range_m);
    h = detail::hash_value(h, s.valid);
  }
  for (const auto& c : delivered_.camera) h = detail::hash_value(h, c.tick);
  return h;
}

}  // namespace auriga::sim
