// The Bullet world: a static ground plane, static props (boxes; sign and traffic-light
// poles as thin boxes), kinematic actors (pedestrians: boxes moved by a schedule), contact
// events between the moving bodies and the props or actors, and ray casts against props and
// actors for the range sensors.
//
// A contact starts at the first physics step in which Bullet's solver pushes the bodies apart
// (a normal impulse above WorldConfig::contact_impulse_ns at one of the pair's manifold points)
// and ends when no manifold point of the pair has been closer than contact_distance_m for
// contact_release_s (a crash that bounces back and pushes again is one contact). So a 1 cm/s
// touch counts (its impulse is ~ mass x speed), a body standing 1 mm clear does not (the
// solver applies nothing to a gap that does not close within the step).
#pragma once

#include <cstdint>
#include <map>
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
  double contact_distance_m = 0.001;  // a contact lasts while a manifold point of the pair is closer
  double contact_impulse_ns = 1e-6;   // N s: a normal impulse above this in one step starts a contact
  double contact_release_s = 0.5;     // s: a contact ends after the pair has been apart this long
};

template <class Ar>
void fields(Ar& ar, WorldConfig& c) {
  ar("gravity_mps2", c.gravity_mps2, "m/s^2", 0, 100, "gravity, downwards");
  ar("ground_friction", c.ground_friction, "", 0, 10, "friction coefficient of the ground");
  ar("prop_friction", c.prop_friction, "", 0, 10, "friction coefficient of the props");
  ar("pole_width_m", c.pole_width_m, "m", 0.001, 1, "square section of sign and traffic-light poles");
  ar("contact_distance_m", c.contact_distance_m, "m", 0, 0.1,
     "a contact lasts while a manifold point of the pair is closer than this");
  ar("contact_impulse_ns", c.contact_impulse_ns, "N s", 0, 10,
     "a normal impulse above this in one physics step starts a contact");
  ar("contact_release_s", c.contact_release_s, "s", 0, 60,
     "a contact ends after the pair has been apart (farther than contact_distance_m) this long");
}

void validate(const WorldConfig& c, std::string_view section = "world");

/// Bullet collision groups of the simulator's bodies.
enum CollisionGroup : int {
  kGroundGroup = 1 << 6,
  kPropGroup = 1 << 7,
  kVehicleGroup = 1 << 8,
  kActorGroup = 1 << 9,    // kinematic actors: collide with the vehicle, seen by ToF rays, not by wheel rays
};

/// A moving body started touching a prop or an actor.
struct ContactEvent {
  std::int64_t tick = 0;   // physics tick at the end of the step that found it
  double t_s = 0.0;        // seconds at that tick
  int prop_id = 0;         // tracks::Prop::id (or the actor's id)
  double closing_speed_mps = 0.0;  // approach speed along the contact normal just before the step
  double impulse_ns = 0.0;         // N s: normal impulse of the first step
};

/// One contact from start to end (World::contacts): the event and what followed.
struct ContactRecord {
  ContactEvent start;
  double peak_impulse_ns = 0.0;    // N s: largest normal impulse of one physics step
  double total_impulse_ns = 0.0;   // N s: sum over the contact's steps
  double end_t_s = -1.0;           // s: when the pair came apart for good, -1 while it lasts
  bool actor = false;              // the other body is a kinematic actor
};

/// A kinematic body's pose on the ground: the footprint centre and yaw.
struct ActorPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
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
  /// Props and actors in contact at the end of the last step (apart for less than contact_release_s included).
  const std::set<int>& touching() const { return touching_; }
  /// Every contact of the run so far, in start order (the last ones may still last).
  const std::vector<ContactRecord>& contacts() const { return contacts_; }

  /// Adds a kinematic box (an actor: a pedestrian) of full extents lx, ly, lz at `pose`,
  /// standing on the ground; `id` is reported in contacts. Returns its handle.
  int add_actor(int id, double lx, double ly, double lz, const ActorPose& pose);
  /// Where the actor is at the end of the next step (Bullet derives its velocity from the move).
  void move_actor(int handle, const ActorPose& pose);
  std::size_t actor_count() const;

  /// Distance from `from` to the first prop or actor along the segment to `to`, if any.
  std::optional<double> ray_cast_props(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  std::size_t prop_count() const;

 private:
  struct Impl;
  WorldConfig config_;
  std::unique_ptr<Impl> impl_;
  std::vector<ContactEvent> new_contacts_;
  std::set<int> touching_;
  std::vector<ContactRecord> contacts_;
  std::map<int, std::size_t> open_;  // id in touching_ -> its record in contacts_
  std::map<int, double> apart_since_;  // id in touching_ -> s when it came apart (absent: touching)
};

}  // namespace auriga::sim
