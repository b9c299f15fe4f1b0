#include "auriga/sim/world.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btRaycastCallback.h>

#include "config_check.hpp"

namespace auriga::sim {

using detail::require_ge;
using detail::require_gt;
using detail::require_in;

void validate(const WorldConfig& c, std::string_view s) {
  require_in(s, "gravity_mps2", c.gravity_mps2, 0.0, 100.0);
  require_in(s, "ground_friction", c.ground_friction, 0.0, 10.0);
  require_in(s, "prop_friction", c.prop_friction, 0.0, 10.0);
  require_gt(s, "pole_width_m", c.pole_width_m, 0.0);
  require_in(s, "contact_distance_m", c.contact_distance_m, 0.0, 0.1);
  require_in(s, "contact_impulse_ns", c.contact_impulse_ns, 0.0, 10.0);
  require_in(s, "contact_release_s", c.contact_release_s, 0.0, 60.0);
}

namespace {

// user index 2 of a collision object says what it is
constexpr int kTagProp = 1;
constexpr int kTagActor = 2;

btTransform ground_transform(const ActorPose& p, double height) {
  btTransform tf;
  tf.setIdentity();
  tf.setOrigin(btVector3(static_cast<btScalar>(p.x_m), static_cast<btScalar>(p.y_m), static_cast<btScalar>(height / 2)));
  tf.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(p.yaw_rad)));
  return tf;
}

// velocity of a body at a world point
btVector3 point_velocity(const btVector3& lin, const btVector3& ang, const btVector3& com, const btVector3& p) {
  return lin + ang.cross(p - com);
}

void check_prop(const tracks::Prop& p, std::size_t i) {
  const std::string s = "props[" + std::to_string(i) + "]";
  require_gt(s, "length_m", p.length_m, 0.0);
  require_gt(s, "width_m", p.width_m, 0.0);
  require_gt(s, "height_m", p.height_m, 0.0);
}

}  // namespace

struct World::Impl {
  // declaration order is destruction order in reverse: the world goes before its parts
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::unique_ptr<btStaticPlaneShape> ground_shape;
  std::unique_ptr<btRigidBody> ground;
  std::vector<std::unique_ptr<btBoxShape>> prop_shapes;
  std::vector<std::unique_ptr<btRigidBody>> prop_bodies;
  struct Actor {
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btDefaultMotionState> motion;
    std::unique_ptr<btRigidBody> body;
    double height_m = 0.0;
  };
  std::vector<Actor> actors;

  ~Impl() {
    for (auto& a : actors) world->removeRigidBody(a.body.get());
    for (auto& b : prop_bodies) world->removeRigidBody(b.get());
    if (ground) world->removeRigidBody(ground.get());
  }
};

World::World(const WorldConfig& config, const std::vector<tracks::Prop>& props)
    : config_(config), impl_(std::make_unique<Impl>()) {
  validate(config);
  auto& m = *impl_;
  m.collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.collision_config.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  m.world = std::make_unique<btDiscreteDynamicsWorld>(m.dispatcher.get(), m.broadphase.get(),
                                                      m.solver.get(), m.collision_config.get());
  m.world->setGravity(btVector3(0, 0, static_cast<btScalar>(-config.gravity_mps2)));

  // an infinite plane: a large box ground makes contacts jitter
  m.ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  btRigidBody::btRigidBodyConstructionInfo gi(0, nullptr, m.ground_shape.get());
  m.ground = std::make_unique<btRigidBody>(gi);
  m.ground->setFriction(static_cast<btScalar>(config.ground_friction));
  m.ground->setUserIndex(-1);
  m.world->addRigidBody(m.ground.get(), kGroundGroup, kVehicleGroup);

  for (std::size_t i = 0; i < props.size(); ++i) {
    const tracks::Prop p = tracks::resolve_prop_sizes(props[i]);
    check_prop(p, i);
    double lx = p.length_m, ly = p.width_m, lz = p.height_m;
    if (p.kind != tracks::PropKind::Box) {
      // the pole is what collides and what a ToF ray hits
      lx = ly = config.pole_width_m;
    }
    auto shape = std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(lx / 2),
                                                        static_cast<btScalar>(ly / 2),
                                                        static_cast<btScalar>(lz / 2)));
    // Bullet's default 4 cm margin rounds the corners of small boxes and biases ray hits
    shape->setMargin(static_cast<btScalar>(std::min({0.001, lx / 4, ly / 4, lz / 4})));
    btTransform tf;
    tf.setIdentity();
    tf.setOrigin(btVector3(static_cast<btScalar>(p.x_m), static_cast<btScalar>(p.y_m),
                           static_cast<btScalar>(lz / 2)));
    tf.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(p.yaw_rad)));
    btRigidBody::btRigidBodyConstructionInfo bi(0, nullptr, shape.get());
    bi.m_startWorldTransform = tf;
    auto body = std::make_unique<btRigidBody>(bi);
    body->setFriction(static_cast<btScalar>(config.prop_friction));
    body->setUserIndex(p.id);
    body->setUserIndex2(kTagProp);
    m.world->addRigidBody(body.get(), kPropGroup, kVehicleGroup);
    m.prop_shapes.push_back(std::move(shape));
    m.prop_bodies.push_back(std::move(body));
  }
}

World::~World() = default;

btDiscreteDynamicsWorld& World::dynamics() { return *impl_->world; }

std::size_t World::prop_count() const { return impl_->prop_bodies.size(); }
std::size_t World::actor_count() const { return impl_->actors.size(); }

int World::add_actor(int id, double lx, double ly, double lz, const ActorPose& pose) {
  require_gt("actor", "length_m", lx, 0.0);
  require_gt("actor", "width_m", ly, 0.0);
  require_gt("actor", "height_m", lz, 0.0);
  auto& m = *impl_;
  Impl::Actor a;
  a.height_m = lz;
  a.shape = std::make_unique<btBoxShape>(
      btVector3(static_cast<btScalar>(lx / 2), static_cast<btScalar>(ly / 2), static_cast<btScalar>(lz / 2)));
  a.shape->setMargin(static_cast<btScalar>(std::min({0.001, lx / 4, ly / 4, lz / 4})));
  a.motion = std::make_unique<btDefaultMotionState>(ground_transform(pose, lz));
  btRigidBody::btRigidBodyConstructionInfo bi(0, a.motion.get(), a.shape.get());
  a.body = std::make_unique<btRigidBody>(bi);
  // kinematic: Bullet reads its pose from the motion state every step and derives the velocity
  a.body->setCollisionFlags(a.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  a.body->setActivationState(DISABLE_DEACTIVATION);
  a.body->setFriction(static_cast<btScalar>(config_.prop_friction));
  a.body->setUserIndex(id);
  a.body->setUserIndex2(kTagActor);
  m.world->addRigidBody(a.body.get(), kActorGroup, kVehicleGroup);
  m.actors.push_back(std::move(a));
  return static_cast<int>(m.actors.size()) - 1;
}

void World::move_actor(int handle, const ActorPose& pose) {
  auto& a = impl_->actors.at(static_cast<std::size_t>(handle));
  a.motion->setWorldTransform(ground_transform(pose, a.height_m));
}

void World::step(double dt, std::int64_t tick, double t_s) {
  auto& m = *impl_;
  // the moving bodies' velocities before the step: the closing speed of a contact that starts in it
  struct Motion {
    const btCollisionObject* body;
    btVector3 lin, ang, com;
  };
  std::vector<Motion> before;
  const auto& objects = m.world->getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i) {
    const btRigidBody* b = btRigidBody::upcast(objects[i]);
    if (b && !b->isStaticOrKinematicObject())
      before.push_back({b, b->getLinearVelocity(), b->getAngularVelocity(), b->getCenterOfMassPosition()});
  }
  // maxSubSteps = 0: exactly one internal step of dt (no accumulator)
  m.world->stepSimulation(static_cast<btScalar>(dt), 0);

  auto velocity_at = [&](const btCollisionObject* o, const btVector3& p) {
    for (const auto& mo : before)
      if (mo.body == o) return point_velocity(mo.lin, mo.ang, mo.com, p);
    const btRigidBody* b = btRigidBody::upcast(o);
    // a kinematic actor: the velocity of this step's move; a static body: none
    if (b && b->isKinematicObject())
      return point_velocity(b->getLinearVelocity(), b->getAngularVelocity(), b->getCenterOfMassPosition(), p);
    return btVector3(0, 0, 0);
  };

  // per touched prop or actor: the step's normal impulse, the nearest point, the closing speed
  struct Touch {
    double impulse = 0.0, min_distance = 1e9, closing = 0.0;
    bool actor = false;
  };
  std::map<int, Touch> touches;
  const int n = m.dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* mf = m.dispatcher->getManifoldByIndexInternal(i);
    const btCollisionObject* a = mf->getBody0();
    const btCollisionObject* b = mf->getBody1();
    auto tagged = [](const btCollisionObject* o) { return o->getUserIndex2() == kTagProp || o->getUserIndex2() == kTagActor; };
    const btCollisionObject* other = tagged(a) ? a : (tagged(b) ? b : nullptr);
    if (other == nullptr || mf->getNumContacts() == 0) continue;
    Touch& t = touches[other->getUserIndex()];
    t.actor = other->getUserIndex2() == kTagActor;
    for (int k = 0; k < mf->getNumContacts(); ++k) {
      const btManifoldPoint& cp = mf->getContactPoint(k);
      t.min_distance = std::min(t.min_distance, static_cast<double>(cp.getDistance()));
      const double j = cp.getAppliedImpulse();
      if (j <= 0.0) continue;
      t.impulse += j;
      // normal on B points from B to A: A approaches B when its relative velocity along it is negative
      const btVector3 rel = velocity_at(a, cp.getPositionWorldOnA()) - velocity_at(b, cp.getPositionWorldOnB());
      t.closing = std::max(t.closing, -static_cast<double>(rel.dot(cp.m_normalWorldOnB)));
    }
  }

  new_contacts_.clear();
  std::set<int> now;
  for (const auto& [id, t] : touches) {
    const bool pushed = t.impulse > config_.contact_impulse_ns;
    if (touching_.count(id)) {
      if (!pushed && !(t.min_distance <= config_.contact_distance_m)) continue;  // apart in this step
      now.insert(id);
      apart_since_.erase(id);
      ContactRecord& r = contacts_[open_.at(id)];
      r.peak_impulse_ns = std::max(r.peak_impulse_ns, t.impulse);
      r.total_impulse_ns += t.impulse;
    } else if (pushed) {
      now.insert(id);
      ContactRecord r;
      r.start = ContactEvent{tick, t_s, id, t.closing, t.impulse};
      r.peak_impulse_ns = r.total_impulse_ns = t.impulse;
      r.actor = t.actor;
      open_[id] = contacts_.size();
      contacts_.push_back(r);
      new_contacts_.push_back(r.start);
    }
  }
  // a pair apart for less than contact_release_s is still in contact (a bounce, a shove)
  for (int id : touching_) {
    if (now.count(id)) continue;
    const double since = apart_since_.emplace(id, t_s).first->second;
    if (t_s - since < config_.contact_release_s) {
      now.insert(id);
      continue;
    }
    contacts_[open_.at(id)].end_t_s = since;
    open_.erase(id);
    apart_since_.erase(id);
  }
  touching_ = std::move(now);
}

std::optional<double> World::ray_cast_props(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const btVector3 f(static_cast<btScalar>(from.x()), static_cast<btScalar>(from.y()), static_cast<btScalar>(from.z()));
  const btVector3 t(static_cast<btScalar>(to.x()), static_cast<btScalar>(to.y()), static_cast<btScalar>(to.z()));
  btCollisionWorld::ClosestRayResultCallback cb(f, t);
  cb.m_collisionFilterGroup = btBroadphaseProxy::AllFilter;
  cb.m_collisionFilterMask = kPropGroup | kActorGroup;
  // the GJK cast is exact on boxes; the default sub-simplex cast is off by millimetres
  cb.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  impl_->world->rayTest(f, t, cb);
  if (!cb.hasHit()) return std::nullopt;
  return static_cast<double>(cb.m_closestHitFraction) * (to - from).norm();
}

}  // namespace auriga::sim
