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
}

namespace {

// user index 2 of a collision object says what it is
constexpr int kTagProp = 1;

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

  ~Impl() {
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

void World::step(double dt, std::int64_t tick, double t_s) {
  auto& m = *impl_;
  // maxSubSteps = 0: exactly one internal step of dt (no accumulator)
  m.world->stepSimulation(static_cast<btScalar>(dt), 0);

  new_contacts_.clear();
  std::set<int> now;
  const int n = m.dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* mf = m.dispatcher->getManifoldByIndexInternal(i);
    const btCollisionObject* a = mf->getBody0();
    const btCollisionObject* b = mf->getBody1();
    const btCollisionObject* prop = a->getUserIndex2() == kTagProp ? a : (b->getUserIndex2() == kTagProp ? b : nullptr);
    if (prop == nullptr) continue;
    for (int k = 0; k < mf->getNumContacts(); ++k) {
      if (mf->getContactPoint(k).getDistance() <= static_cast<btScalar>(config_.contact_distance_m)) {
        now.insert(prop->getUserIndex());
        break;
      }
    }
  }
  for (int id : now) {
    if (!touching_.count(id)) new_contacts_.push_back(ContactEvent{tick, t_s, id});
  }
  touching_ = std::move(now);
}

std::optional<double> World::ray_cast_props(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const btVector3 f(static_cast<btScalar>(from.x()), static_cast<btScalar>(from.y()), static_cast<btScalar>(from.z()));
  const btVector3 t(static_cast<btScalar>(to.x()), static_cast<btScalar>(to.y()), static_cast<btScalar>(to.z()));
  btCollisionWorld::ClosestRayResultCallback cb(f, t);
  cb.m_collisionFilterGroup = btBroadphaseProxy::AllFilter;
  cb.m_collisionFilterMask = kPropGroup;
  // the GJK cast is exact on boxes; the default sub-simplex cast is off by millimetres
  cb.m_flags |= btTriangleRaycastCallback::kF_UseGjkConvexCastRaytest;
  impl_->world->rayTest(f, t, cb);
  if (!cb.hasHit()) return std::nullopt;
  return static_cast<double>(cb.m_closestHitFraction) * (to - from).norm();
}

}  // namespace auriga::sim
