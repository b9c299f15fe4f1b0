#include "auriga/sim/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Vehicle/btRaycastVehicle.h>

#include "auriga/sim/world.hpp"
#include "config_check.hpp"
#include "hash.hpp"

namespace auriga::sim {

using detail::require_gt;
using detail::require_in;

void validate(const VehicleConfig& c, std::string_view s) {
  require_in(s, "wheelbase_m", c.wheelbase_m, 0.05, 2.0);
  require_in(s, "track_m", c.track_m, 0.03, 2.0);
  require_in(s, "wheel_radius_m", c.wheel_radius_m, 0.005, 0.5);
  require_in(s, "wheel_width_m", c.wheel_width_m, 0.001, 0.5);
  require_in(s, "mass_kg", c.mass_kg, 0.05, 1000.0);
  require_in(s, "com_x_m", c.com_x_m, -1.0, 3.0);
  require_in(s, "com_height_m", c.com_height_m, 0.005, 2.0);
  require_gt(s, "chassis_length_m", c.chassis_length_m, 0.0);
  require_gt(s, "chassis_width_m", c.chassis_width_m, 0.0);
  require_gt(s, "chassis_height_m", c.chassis_height_m, 0.0);
  require_in(s, "suspension_stiffness", c.suspension_stiffness, 1.0, 100000.0);
  require_in(s, "suspension_damping_ratio", c.suspension_damping_ratio, 0.0, 5.0);
  require_gt(s, "suspension_rest_length_m", c.suspension_rest_length_m, 0.0);
  require_gt(s, "suspension_travel_m", c.suspension_travel_m, 0.0);
  require_in(s, "tyre_friction", c.tyre_friction, 0.0, 10.0);
  require_in(s, "roll_influence", c.roll_influence, 0.0, 1.0);
  require_in(s, "rolling_resistance_n", c.rolling_resistance_n, 0.0, 100.0);
  const double sag = predicted_sag_m(c);
  if (sag >= c.suspension_travel_m)
    detail::fail(s, "suspension_stiffness", c.suspension_stiffness,
                 "the static sag g/(4k) = " + detail::num(sag) + " m must be below suspension_travel_m = " +
                     detail::num(c.suspension_travel_m) + " m (the chassis would bottom out)");
  if (c.chassis_height_m / 2 >= c.com_height_m)
    detail::fail(s, "chassis_height_m", c.chassis_height_m,
                 "the chassis box (centred on the centre of mass) must clear the ground: "
                 "needs chassis_height_m / 2 < com_height_m = " + detail::num(c.com_height_m));
  validate(c.servo, detail::join(s, "servo"));
  validate(c.speed_loop, detail::join(s, "speed_loop"));
}

double predicted_sag_m(const VehicleConfig& c, double gravity_mps2) {
  return gravity_mps2 / (4.0 * c.suspension_stiffness);
}

namespace {

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z()));
}
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

double wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

// wheel rays see the ground and the props, never the chassis they start in
class FilteredRaycaster : public btVehicleRaycaster {
 public:
  explicit FilteredRaycaster(btDynamicsWorld* world) : world_(world) {}
  void* castRay(const btVector3& from, const btVector3& to, btVehicleRaycasterResult& result) override {
    btCollisionWorld::ClosestRayResultCallback cb(from, to);
    cb.m_collisionFilterGroup = kVehicleGroup;
    cb.m_collisionFilterMask = kGroundGroup | kPropGroup;
    world_->rayTest(from, to, cb);
    if (!cb.hasHit()) return nullptr;
    const btRigidBody* body = btRigidBody::upcast(cb.m_collisionObject);
    if (body == nullptr || !body->hasContactResponse()) return nullptr;
    result.m_hitPointInWorld = cb.m_hitPointWorld;
    result.m_hitNormalInWorld = cb.m_hitNormalWorld;
    result.m_hitNormalInWorld.normalize();
    result.m_distFraction = cb.m_closestHitFraction;
    return const_cast<btRigidBody*>(body);
  }

 private:
  btDynamicsWorld* world_;
};

}  // namespace

struct Vehicle::Impl {
  std::unique_ptr<btBoxShape> shape;
  std::unique_ptr<btRigidBody> chassis;
  std::unique_ptr<FilteredRaycaster> raycaster;
  std::unique_ptr<btRaycastVehicle> vehicle;
  Eigen::Isometry3d com_in_base = Eigen::Isometry3d::Identity();  // chassis body frame in the base frame
  std::array<double, 4> distance_m{};  // accumulated in double (Bullet's rotation is float)
};

Vehicle::Vehicle(World& world, const VehicleConfig& config, const tracks::Pose2& start)
    : world_(world), c_(config), impl_(std::make_unique<Impl>()) {
  validate(config);
  auto& m = *impl_;
  const double g = world.config().gravity_mps2;
  const double sag = predicted_sag_m(c_, g);

  m.com_in_base.translation() = Eigen::Vector3d(c_.com_x_m, 0.0, c_.com_height_m);
  m.shape = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(c_.chassis_length_m, c_.chassis_width_m,
                                                            c_.chassis_height_m) / 2.0));
  m.shape->setMargin(static_cast<btScalar>(std::min(0.002, c_.chassis_height_m / 4)));
  btVector3 inertia;
  m.shape->calculateLocalInertia(static_cast<btScalar>(c_.mass_kg), inertia);

  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(start.position_m.x(), start.position_m.y(), 0.0);
  base.linear() = Eigen::AngleAxisd(start.heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d com = base * m.com_in_base;
  btTransform tf;
  tf.setIdentity();
  tf.setOrigin(bt(com.translation()));
  tf.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(start.heading_rad)));

  btRigidBody::btRigidBodyConstructionInfo ci(static_cast<btScalar>(c_.mass_kg), nullptr, m.shape.get(), inertia);
  ci.m_startWorldTransform = tf;
  ci.m_friction = 0.5;
  m.chassis = std::make_unique<btRigidBody>(ci);
  m.chassis->setActivationState(DISABLE_DEACTIVATION);
  world.dynamics().addRigidBody(m.chassis.get(), kVehicleGroup, kGroundGroup | kPropGroup | kActorGroup);

  m.raycaster = std::make_unique<FilteredRaycaster>(&world.dynamics());
  btRaycastVehicle::btVehicleTuning tuning;
  const double damping = c_.suspension_damping_ratio * std::sqrt(c_.suspension_stiffness);
  tuning.m_suspensionStiffness = static_cast<btScalar>(c_.suspension_stiffness);
  tuning.m_suspensionCompression = static_cast<btScalar>(damping);
  tuning.m_suspensionDamping = static_cast<btScalar>(damping);
  tuning.m_maxSuspensionTravelCm = static_cast<btScalar>(c_.suspension_travel_m * 100.0);
  tuning.m_frictionSlip = static_cast<btScalar>(c_.tyre_friction);
  tuning.m_maxSuspensionForce = static_cast<btScalar>(1000.0 * c_.mass_kg * g);
  m.vehicle = std::make_unique<btRaycastVehicle>(tuning, m.chassis.get(), m.raycaster.get());
  m.vehicle->setCoordinateSystem(1, 2, 0);  // right index = y, up = z, forward = x

  // hard points at the height that puts the chassis at com_height_m after the predicted sag
  const double hard_z = c_.wheel_radius_m + c_.suspension_rest_length_m - sag - c_.com_height_m;
  for (int i = 0; i < 4; ++i) {
    const bool front = i == kFrontLeft || i == kFrontRight;
    const bool left = i == kFrontLeft || i == kRearLeft;
    const btVector3 hard(static_cast<btScalar>((front ? c_.wheelbase_m : 0.0) - c_.com_x_m),
                         static_cast<btScalar>((left ? 0.5 : -0.5) * c_.track_m), static_cast<btScalar>(hard_z));
    auto& w = m.vehicle->addWheel(hard, btVector3(0, 0, -1), btVector3(0, 1, 0),
                                  static_cast<btScalar>(c_.suspension_rest_length_m),
                                  static_cast<btScalar>(c_.wheel_radius_m), tuning, front);
    w.m_rollInfluence = static_cast<btScalar>(c_.roll_influence);
  }
  for (int i = 0; i < 4; ++i) m.vehicle->updateWheelTransform(i, false);
  world.dynamics().addAction(m.vehicle.get());
}

Vehicle::~Vehicle() {
  auto& w = world_.dynamics();
  w.removeAction(impl_->vehicle.get());
  w.removeRigidBody(impl_->chassis.get());
}

void Vehicle::apply(double steer_rad, double drive_force_n, double brake_force_n, double dt) {
  auto& v = *impl_->vehicle;
  steer_ = steer_rad;

  double left = steer_rad, right = steer_rad;
  if (c_.ackermann && std::abs(steer_rad) > 1e-9) {
    // exact Ackermann about the rear-axle centre's turning radius L / tan(delta)
    const double r = c_.wheelbase_m / std::tan(steer_rad);
    left = std::atan(c_.wheelbase_m / (r - 0.5 * c_.track_m));
    right = std::atan(c_.wheelbase_m / (r + 0.5 * c_.track_m));
  }
  v.setSteeringValue(static_cast<btScalar>(left), kFrontLeft);
  v.setSteeringValue(static_cast<btScalar>(right), kFrontRight);

  // losses oppose the motion, fading in over 2 cm/s so that rest stays at rest
  const double speed = state().speed_mps;
  const double force = drive_force_n - c_.rolling_resistance_n * std::clamp(speed / 0.02, -1.0, 1.0);
  const bool driven[4] = {c_.drive != DriveLayout::Rear, c_.drive != DriveLayout::Rear,
                          c_.drive != DriveLayout::Front, c_.drive != DriveLayout::Front};
  const int n_driven = c_.drive == DriveLayout::All ? 4 : 2;
  for (int i = 0; i < 4; ++i) {
    // Bullet's wheel forward is surface normal x axle = -x with this coordinate system
    const double f = driven[i] ? -force / n_driven : 0.0;
    v.applyEngineForce(static_cast<btScalar>(f), i);
    // Bullet's brake is the largest rolling-friction impulse per step
    v.setBrake(static_cast<btScalar>(brake_force_n / 4.0 * dt), i);
  }
}

void Vehicle::after_step() {
  // Bullet's deltaRotation of the update that just ran, summed in double
  for (int i = 0; i < 4; ++i)
    impl_->distance_m[i] +=
        static_cast<double>(impl_->vehicle->getWheelInfo(i).m_deltaRotation) * c_.wheel_radius_m;
}

VehicleState Vehicle::state() const {
  const auto& body = *impl_->chassis;
  const Eigen::Isometry3d base = base_pose();
  VehicleState s;
  s.x_m = base.translation().x();
  s.y_m = base.translation().y();
  s.z_m = base.translation().z();
  btScalar yaw, pitch, roll;
  body.getWorldTransform().getBasis().getEulerZYX(yaw, pitch, roll);
  s.yaw_rad = wrap(yaw);
  s.pitch_rad = pitch;
  s.roll_rad = roll;
  const Eigen::Vector3d w = eig(body.getAngularVelocity());
  const Eigen::Vector3d v_com = eig(body.getLinearVelocity());
  const Eigen::Vector3d com = eig(body.getWorldTransform().getOrigin());
  const Eigen::Vector3d v_rear = v_com + w.cross(base.translation() - com);
  const Eigen::Vector3d fwd = base.linear().col(0), lft = base.linear().col(1);
  s.speed_mps = v_rear.dot(fwd);
  s.lateral_speed_mps = v_rear.dot(lft);
  s.yaw_rate_radps = w.z();
  s.com_height_m = com.z();
  return s;
}

Eigen::Isometry3d Vehicle::base_pose() const {
  const btTransform& tf = impl_->chassis->getWorldTransform();
  const btQuaternion q = tf.getRotation();
  Eigen::Isometry3d com = Eigen::Isometry3d::Identity();
  com.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  com.translation() = eig(tf.getOrigin());
  return com * impl_->com_in_base.inverse();
}

Eigen::Vector3d Vehicle::wheel_contact(int wheel) const {
  const auto& info = impl_->vehicle->getWheelInfo(wheel).m_raycastInfo;
  if (info.m_isInContact) return eig(info.m_contactPointWS);
  Eigen::Vector3d p = eig(info.m_hardPointWS);
  p.z() = 0.0;
  return p;
}

bool Vehicle::wheel_in_contact(int wheel) const {
  return impl_->vehicle->getWheelInfo(wheel).m_raycastInfo.m_isInContact;
}

double Vehicle::suspension_length_m(int wheel) const {
  return impl_->vehicle->getWheelInfo(wheel).m_raycastInfo.m_suspensionLength;
}

double Vehicle::wheel_distance_m(int wheel) const { return impl_->distance_m[wheel]; }

std::uint64_t Vehicle::hash(std::uint64_t h) const {
  const auto& body = *impl_->chassis;
  const btTransform& tf = body.getWorldTransform();
  for (int r = 0; r < 3; ++r) {
    const btVector3 row = tf.getBasis().getRow(r);
    for (int k = 0; k < 3; ++k) h = detail::hash_value(h, row[k]);
  }
  const btVector3 vs[3] = {tf.getOrigin(), body.getLinearVelocity(), body.getAngularVelocity()};
  for (const auto& v : vs)
    for (int k = 0; k < 3; ++k) h = detail::hash_value(h, v[k]);
  for (int i = 0; i < 4; ++i) {
    const auto& w = impl_->vehicle->getWheelInfo(i);
    h = detail::hash_value(h, w.m_raycastInfo.m_suspensionLength);
    h = detail::hash_value(h, w.m_deltaRotation);
    h = detail::hash_value(h, w.m_rotation);
    h = detail::hash_value(h, impl_->distance_m[i]);
  }
  return h;
}

}  // namespace auriga::sim
