// The Bullet world: a static ground plane, static props (boxes; sign and traffic-light
// poles as thin boxes), contact events between moving bodies and props, and ray casts
// against props for the range sensors.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/props.hpp"

class btDiscreteDynamicsWorld;

namespace auriga::sim {

/// Settings of the physical world.
struct WorldConfig {
  double gravity_mps2 = 9.81;       // downwards
  double ground_friction = 1.0;     // Coulomb coefficient of the ground plane (chassis contacts)
  double prop_friction = 0.5;       // Coulomb coefficient of the props
  double pole_width_m = 0.03;       // square section of sign and traffic-light poles
  double contact_distance_m = 0.001;  // a manifold point closer than this counts as a contact
};

template <class Ar>
void fields(Ar& ar, WorldConfig& c) {
  ar("gravity_mps2", c.gravity_mps2, "m/s^2", 0, 100, "gravity, downwards");
  ar("ground_friction", c.ground_friction, "", 0, 10, "friction coefficient of the ground");
  ar("prop_friction", c.prop_friction, "", 0, 10, "friction coefficient of the props");
  ar("pole_width_m", c.pole_width_m, "m", 0.001, 1, "square section of sign and traffic-light poles");
  ar("contact_distance_m", c.contact_distance_m, "m", 0, 0.1,
     "manifold points closer than this count as a contact");
}

void validate(const WorldConfig& c, std::string_view section = "world");

/// Bullet collision groups of the simulator's bodies.
enum CollisionGroup : int {
  kGroundGroup = 1 << 6,
  kPropGroup = 1 << 7,
  kVehicleGroup = 1 << 8,
};

/// A moving body started touching a prop.
struct ContactEvent {
  std::int64_t tick = 0;   // physics tick at the end of the step that found it
  double t_s = 0.0;        // seconds at that tick
  int prop_id = 0;         // tracks::Prop::id
};

/// Owns every Bullet object of the scene. Bodies added by others (the vehicle) must be
/// removed before the world is destroyed.
class World {
 public:
  World(const WorldConfig& config, const std::vector<tracks::Prop>& props);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  btDiscreteDynamicsWorld& dynamics();
  const WorldConfig& config() const { return config_; }

  /// One fixed step of `dt` seconds, then contact detection. `tick` and `t_s` stamp the
  /// contact events (the time at the end of the step).
  void step(double dt, std::int64_t tick, double t_s);
  /// Contacts that began during the last step, ordered by prop id.
  const std::vector<ContactEvent>& new_contacts() const { return new_contacts_; }
  /// Props touched at the end of the last step.
  const std::set<int>& touching() const { return touching_; }

  /// Distance from `from` to the first prop along the segment to `to`, if any.
  std::optional<double> ray_cast_props(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  std::size_t prop_count() const;

 private:
  struct Impl;
  WorldConfig config_;
  std::unique_ptr<Impl> impl_;
  std::vector<ContactEvent> new_contacts_;
  std::set<int> touching_;
};

}  // namespace auriga::sim
