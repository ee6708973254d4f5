#include "robots/diff_drive_robot.hpp"

#include "common/number_text.hpp"

#include <LinearMath/btAabbUtil2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hybridnav::robots {
namespace {

// Where in the step the creep traction is evaluated: the slip predicted at t + theta dt
// (1: implicit Euler, first order; 0.5: implicit midpoint, second order).
double kCreepTheta = 0.5;

[[noreturn]] void fail(const std::string& name, double value, const char* requirement) {
  throw std::invalid_argument("robot body parameter " + name + " = " + common::shortest_text(value) + ": " +
                              requirement);
}

void require_positive(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) fail(name, value, "must be positive and finite");
}

void require_non_negative(const char* name, double value) {
  if (!std::isfinite(value) || value < 0.0) fail(name, value, "must be non-negative and finite");
}

void require_finite(const char* name, double value) {
  if (!std::isfinite(value)) fail(name, value, "must be finite");
}

void require_positive_dt(double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) {
    throw std::invalid_argument("robot time step dt_s = " + common::shortest_text(dt_s) +
                                ": must be positive and finite");
  }
}

void configure_collider(btMultiBodyLinkCollider& collider, btCollisionShape* shape, double friction) {
  collider.setCollisionShape(shape);
  collider.setFriction(friction);
  collider.setRestitution(0.0);
  collider.setRollingFriction(0.0);
  collider.setSpinningFriction(0.0);
  collider.setActivationState(DISABLE_DEACTIVATION);  // never sleep
}

// Lateral radius of the rigid body's wheel caps (m): the wheel sphere cut to a vertical cylinder
// about the wheel centre, so the cap stays inside the chassis cylinder (wheel at 52.5 mm, chassis
// radius 55 mm) while its contact with the ground stays straight below the wheel centre for
// pitch and roll up to asin(2 / 16) = 7 degrees.
constexpr double kWheelCapRadius_m = 0.002;

// A sphere of `radius` intersected with the vertical cylinder of `lateral` radius through its
// centre: the rigid body's wheel collider. Exact support mapping, no margin.
class WheelCapShape : public btConvexInternalShape {
 public:
  WheelCapShape(double radius, double lateral)
      : radius_(radius), lateral_(std::min(lateral, radius)), rim_z_(std::sqrt(radius * radius - lateral_ * lateral_)) {
    m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
    setMargin(0.0);
  }
  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& dir) const override {
    const double n = std::sqrt(dir.x() * dir.x() + dir.y() * dir.y());
    const double len = dir.length();
    if (!(len > 0.0)) return btVector3(0.0, 0.0, -radius_);
    if (radius_ * n <= lateral_ * len) return dir * (radius_ / len);  // on the sphere
    return btVector3(lateral_ * dir.x() / n, lateral_ * dir.y() / n,
                     dir.z() < 0.0 ? -rim_z_ : rim_z_);  // on the cut's rim
  }
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* dirs, btVector3* out,
                                                         int count) const override {
    for (int i = 0; i < count; ++i) out[i] = localGetSupportingVertexWithoutMargin(dirs[i]);
  }
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override {
    // The box around the cap (the compound recomputes its children's boxes every step).
    btTransformAabb(btVector3(lateral_, lateral_, radius_), 0.0, t, aabb_min, aabb_max);
  }
  void calculateLocalInertia(btScalar, btVector3& inertia) const override {
    inertia.setZero();  // the robot body's inertia is set explicitly
  }
  const char* getName() const override { return "WheelCap"; }

 private:
  double radius_;
  double lateral_;
  double rim_z_;
};

}  // namespace

double brush_traction_N(double slip_mps, double stiffness_N_per_mps, double mu_N) {
  if (!(mu_N > 0.0) || !(slip_mps > 0.0)) return 0.0;
  const double u = std::min(1.0, stiffness_N_per_mps * slip_mps / (3.0 * mu_N));
  const double rest = 1.0 - u;
  return mu_N * (1.0 - rest * rest * rest);
}

double brush_traction_slope(double slip_mps, double stiffness_N_per_mps, double mu_N) {
  if (!(mu_N > 0.0)) return 0.0;
  const double u = std::min(1.0, stiffness_N_per_mps * std::max(slip_mps, 0.0) / (3.0 * mu_N));
  return stiffness_N_per_mps * (1.0 - u) * (1.0 - u);
}

double brush_slip_mps(double force_N, double stiffness_N_per_mps, double mu_N) {
  if (!(force_N < mu_N)) return std::numeric_limits<double>::infinity();
  if (!(force_N > 0.0)) return 0.0;
  return 3.0 * mu_N / stiffness_N_per_mps * (1.0 - std::cbrt(1.0 - force_N / mu_N));
}

WheelSpeedCommand saturate_wheel_speeds(double left_radps, double right_radps, double max_radps) {
  if (!std::isfinite(max_radps) || !(max_radps > 0.0)) {
    throw std::invalid_argument("wheel speed limit = " + common::shortest_text(max_radps) +
                                " rad/s: must be positive and finite");
  }
  if (std::isnan(left_radps) || std::isnan(right_radps)) {
    throw std::invalid_argument("wheel speed command is NaN (left = " + common::shortest_text(left_radps) +
                                ", right = " + common::shortest_text(right_radps) + ")");
  }
  WheelSpeedCommand out;
  out.left_radps = std::clamp(left_radps, -max_radps, max_radps);
  out.right_radps = std::clamp(right_radps, -max_radps, max_radps);
  out.left_clipped = out.left_radps != left_radps;
  out.right_clipped = out.right_radps != right_radps;
  return out;
}

void validate_body_params(const worlds::RobotBodySettings& p) {
  require_positive("chassis_radius_m", p.chassis_radius_m);
  require_positive("chassis_height_m", p.chassis_height_m);
  require_non_negative("chassis_clearance_m", p.chassis_clearance_m);
  require_positive("chassis_mass_kg", p.chassis_mass_kg);
  require_finite("chassis_com_x_m", p.chassis_com_x_m);
  require_non_negative("chassis_friction", p.chassis_friction);
  require_positive("wheel_radius_m", p.wheel_radius_m);
  require_positive("wheel_mass_kg", p.wheel_mass_kg);
  require_positive("axle_length_m", p.axle_length_m);
  require_positive("caster_radius_m", p.caster_radius_m);
  require_finite("caster_offset_m", p.caster_offset_m);
  require_positive("wheel_speed_max_radps", p.wheel_speed_max_radps);
  require_positive("wheel_torque_max_Nm", p.wheel_torque_max_Nm);
  require_positive("v_max_mps", p.v_max_mps);
  require_positive("omega_max_radps", p.omega_max_radps);
  if (p.caster_offset_m == 0.0) {
    fail("caster_offset_m", p.caster_offset_m, "the caster must be off the wheel axle");
  }
  if (std::abs(p.caster_offset_m) + p.caster_radius_m > p.chassis_radius_m) {
    fail("caster_offset_m", p.caster_offset_m,
         "the caster sphere must lie within the chassis footprint (|offset| + caster radius <= "
         "chassis radius)");
  }
  // Static stability on two wheels and one caster: the centre of mass must lie on the caster's
  // side of the axle (or on it), strictly before the caster.
  const bool same_side = p.chassis_com_x_m == 0.0 || ((p.chassis_com_x_m > 0.0) == (p.caster_offset_m > 0.0));
  if (!same_side || std::abs(p.chassis_com_x_m) >= std::abs(p.caster_offset_m)) {
    fail("chassis_com_x_m", p.chassis_com_x_m, "the centre of mass must lie between the wheel axle and the caster");
  }
}

DiffDriveRobot::DiffDriveRobot(btMultiBodyDynamicsWorld& world, const worlds::RobotBodySettings& params,
                               const worlds::Pose2& axle_pose, double dt_s, const WheelTraction& traction,
                               const BodyCalibration& actual, BodyModel model)
    : world_(&world), model_(model), params_(params), traction_(traction), actual_(actual) {
  validate_body_params(params_);
  require_positive_dt(dt_s);
  if (model_ != BodyModel::Multibody && traction_.model != worlds::WheelContactModel::Creep) {
    throw std::invalid_argument(
        "the rigid and planar robot bodies need the creep wheel contact (their wheels have no "
        "Bullet friction)");
  }
  require_positive("left_wheel_radius_scale", actual_.left_wheel_radius_scale);
  require_positive("right_wheel_radius_scale", actual_.right_wheel_radius_scale);
  require_positive("axle_length_scale", actual_.axle_length_scale);
  if (traction_.model == worlds::WheelContactModel::Creep) {
    require_positive("slip_stiffness_N_per_mps", traction_.slip_stiffness_N_per_mps);
  }
  wheel_radius_ = {params_.wheel_radius_m * actual_.left_wheel_radius_scale,
                   params_.wheel_radius_m * actual_.right_wheel_radius_scale};
  axle_length_ = params_.axle_length_m * actual_.axle_length_scale;
  if (!std::isfinite(axle_pose.x_m) || !std::isfinite(axle_pose.y_m) || !std::isfinite(axle_pose.theta_rad)) {
    throw std::invalid_argument("robot pose is not finite (x = " + common::shortest_text(axle_pose.x_m) +
                                ", y = " + common::shortest_text(axle_pose.y_m) +
                                ", theta = " + common::shortest_text(axle_pose.theta_rad) + ")");
  }
  const auto& p = params_;
  const double chassis_z = p.chassis_clearance_m + 0.5 * p.chassis_height_m;  // centroid height

  // --- shapes -----------------------------------------------------------------------------
  // Convex margins are kept small (1 mm at most) and, for the cylinder, inside the shape, so
  // the collision geometry has the nominal dimensions (rounded edges of the margin radius).
  chassis_cylinder_ =
      std::make_unique<btCylinderShapeZ>(btVector3(p.chassis_radius_m, p.chassis_radius_m, 0.5 * p.chassis_height_m));
  chassis_cylinder_->setMargin(std::min({0.001, 0.1 * p.chassis_radius_m, 0.1 * p.chassis_height_m}));
  chassis_shape_ = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, 1);
  btTransform cylinder_in_com;
  cylinder_in_com.setIdentity();
  cylinder_in_com.setOrigin(btVector3(-p.chassis_com_x_m, 0.0, 0.0));  // centroid relative to COM
  chassis_shape_->addChildShape(cylinder_in_com, chassis_cylinder_.get());
  for (std::size_t w = 0; w < 2; ++w) {
    wheel_shapes_[w] = std::make_unique<btSphereShape>(wheel_radius_[w]);
  }
  caster_shape_ = std::make_unique<btSphereShape>(p.caster_radius_m);

  // --- the planar rigid body of the whole robot ---------------------------------------------
  // The creep traction is integrated against it (implicitly, per step), and it is the Bullet
  // body of BodyModel::Planar. Chassis: solid cylinder; wheels: thin uniform discs.
  const double mc = p.chassis_mass_kg;
  const double rc = p.chassis_radius_m;
  const double mw = p.wheel_mass_kg;
  const double half_axle = 0.5 * axle_length_;
  robot_mass_ = mc + 2.0 * mw;
  robot_com_x_ = mc * p.chassis_com_x_m / robot_mass_;
  robot_yaw_inertia_ =
      0.5 * mc * rc * rc + mc * (p.chassis_com_x_m - robot_com_x_) * (p.chassis_com_x_m - robot_com_x_);
  for (double rw : wheel_radius_) {
    robot_yaw_inertia_ += 0.25 * mw * rw * rw + mw * (half_axle * half_axle + robot_com_x_ * robot_com_x_);
  }

  robot_com_z_ = (mc * chassis_z + mw * (wheel_radius_[0] + wheel_radius_[1])) / robot_mass_;
  dt_s_ = dt_s;
  if (model_ == BodyModel::Multibody) {
    build_multibody(axle_pose, chassis_z);
  } else {
    build_rigid(axle_pose, chassis_z, model_ == BodyModel::Planar);
  }
}

void DiffDriveRobot::build_rigid(const worlds::Pose2& axle_pose, double chassis_z, bool planar) {
  const auto& p = params_;
  // One rigid body for the whole robot, its origin at the robot's centre of mass (planar: at the
  // chassis centroid height); the chassis cylinder stays centred on the axle midpoint.
  com_in_body_ = btVector3(robot_com_x_, 0.0, planar ? chassis_z : robot_com_z_);
  btTransform child;
  child.setIdentity();
  child.setOrigin(btVector3(0.0, 0.0, chassis_z) - com_in_body_);
  chassis_shape_->updateChildTransform(0, child);
  btVector3 inertia(0.0, 0.0, robot_yaw_inertia_);  // planar: no pitch or roll (zero inverse)
  if (!planar) {
    // Wheel caps (children 1, 2) and the caster sphere (child 3) carry the robot on the ground.
    const double side[2] = {0.5, -0.5};
    for (std::size_t w = 0; w < 2; ++w) {
      wheel_caps_[w] = std::make_unique<WheelCapShape>(wheel_radius_[w], kWheelCapRadius_m);
      child.setOrigin(btVector3(0.0, side[w] * axle_length_, wheel_radius_[w]) - com_in_body_);
      chassis_shape_->addChildShape(child, wheel_caps_[w].get());
    }
    child.setOrigin(btVector3(p.caster_offset_m, 0.0, p.caster_radius_m) - com_in_body_);
    chassis_shape_->addChildShape(child, caster_shape_.get());
    // The multibody's inertia about the robot's COM with the wheels locked to the chassis (as
    // their motors hold them): chassis cylinder about its COM plus the parallel-axis terms,
    // wheel discs (spin about y) at their centres; products of inertia (< 1e-7 kg m^2) dropped.
    const double mc = p.chassis_mass_kg;
    const double rc = p.chassis_radius_m;
    const double hc = p.chassis_height_m;
    const double mw = p.wheel_mass_kg;
    const double dxc = p.chassis_com_x_m - robot_com_x_;
    const double dzc = chassis_z - robot_com_z_;
    double ixx = mc * (3.0 * rc * rc + hc * hc) / 12.0 + mc * dzc * dzc;
    double iyy = ixx + mc * dxc * dxc;
    for (std::size_t w = 0; w < 2; ++w) {
      const double rw = wheel_radius_[w];
      const double dz = rw - robot_com_z_;
      ixx += 0.25 * mw * rw * rw + mw * (0.25 * axle_length_ * axle_length_ + dz * dz);
      iyy += 0.5 * mw * rw * rw + mw * (robot_com_x_ * robot_com_x_ + dz * dz);
    }
    inertia = btVector3(ixx, iyy, robot_yaw_inertia_);
  }
  btRigidBody::btRigidBodyConstructionInfo info(robot_mass_, nullptr, chassis_shape_.get(), inertia);
  const btQuaternion yaw(btVector3(0, 0, 1), axle_pose.theta_rad);
  const btTransform origin_tf(yaw, btVector3(axle_pose.x_m, axle_pose.y_m, 0.0));
  info.m_startWorldTransform = btTransform(yaw, origin_tf * com_in_body_);
  info.m_friction = p.chassis_friction;
  info.m_restitution = 0.0;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = 0.0;
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  rigid_body_ = std::make_unique<btRigidBody>(info);
  rigid_body_->setActivationState(DISABLE_DEACTIVATION);
  if (planar) {
    rigid_body_->setLinearFactor(btVector3(1.0, 1.0, 0.0));   // x, y
    rigid_body_->setAngularFactor(btVector3(0.0, 0.0, 1.0));  // yaw
    // No gravity (the ground carries it; the wheel loads are computed) and no gyroscopic term
    // (the spin axis stays vertical).
    rigid_body_->setFlags(BT_DISABLE_WORLD_GRAVITY);
    world_->addRigidBody(rigid_body_.get(), collision_group::kChassis, collision_group::kPlanarChassisMask);
    rigid_body_->setGravity(btVector3(0.0, 0.0, 0.0));
  } else {
    world_->addRigidBody(rigid_body_.get(), collision_group::kChassis, collision_group::kChassisMask);
  }
}

void DiffDriveRobot::build_multibody(const worlds::Pose2& axle_pose, double chassis_z) {
  const auto& p = params_;
  com_in_body_ = btVector3(p.chassis_com_x_m, 0.0, chassis_z);
  // Chassis: solid cylinder (battery and electronics spread through it), centroidal inertia
  // used about the (slightly shifted) centre of mass. Wheels: thin uniform discs.
  const double mc = p.chassis_mass_kg;
  const double rc = p.chassis_radius_m;
  const double hc = p.chassis_height_m;
  const btVector3 chassis_inertia(mc * (3.0 * rc * rc + hc * hc) / 12.0, mc * (3.0 * rc * rc + hc * hc) / 12.0,
                                  0.5 * mc * rc * rc);
  const double mw = p.wheel_mass_kg;
  const auto wheel_inertia = [mw](double rw) {
    return btVector3(0.25 * mw * rw * rw, 0.5 * mw * rw * rw, 0.25 * mw * rw * rw);
  };
  const double half_axle = 0.5 * axle_length_;
  // --- multibody --------------------------------------------------------------------------
  body_ = std::make_unique<btMultiBody>(3, mc, chassis_inertia, /*fixedBase=*/false,
                                        /*canSleep=*/false);
  const btQuaternion identity = btQuaternion::getIdentity();
  const btVector3 spin_axis(0.0, 1.0, 0.0);  // body y
  // Joint pivots (= wheel centres) relative to the chassis COM, in the chassis frame.
  const btVector3 left_pivot(-p.chassis_com_x_m, half_axle, wheel_radius_[0] - chassis_z);
  const btVector3 right_pivot(-p.chassis_com_x_m, -half_axle, wheel_radius_[1] - chassis_z);
  const btVector3 caster_pivot(p.caster_offset_m - p.chassis_com_x_m, 0.0, p.caster_radius_m - chassis_z);
  body_->setupRevolute(kLeftWheelLink, mw, wheel_inertia(wheel_radius_[0]), -1, identity, spin_axis, left_pivot,
                       btVector3(0, 0, 0),
                       /*disableParentCollision=*/true);
  body_->setupRevolute(kRightWheelLink, mw, wheel_inertia(wheel_radius_[1]), -1, identity, spin_axis, right_pivot,
                       btVector3(0, 0, 0),
                       /*disableParentCollision=*/true);
  // Massless caster: its mass is part of chassis_mass_kg. A fixed joint has no degree of
  // freedom, so a zero-mass link only relays its contact impulses to the chassis.
  body_->setupFixed(kCasterLink, 0.0, btVector3(0, 0, 0), -1, identity, caster_pivot, btVector3(0, 0, 0));
  body_->finalizeMultiDof();
  body_->setLinearDamping(0.0);  // Bullet's default 0.04 would act as air drag on base and links
  body_->setAngularDamping(0.0);
  body_->setCanSleep(false);
  body_->setHasSelfCollision(false);
  body_->setUseGyroTerm(true);

  const btQuaternion yaw(btVector3(0, 0, 1), axle_pose.theta_rad);
  btTransform origin_tf(yaw, btVector3(axle_pose.x_m, axle_pose.y_m, 0.0));
  btTransform base_tf;
  base_tf.setIdentity();
  base_tf.setRotation(yaw);
  base_tf.setOrigin(origin_tf * com_in_body_);
  body_->setBaseWorldTransform(base_tf);
  body_->setBaseVel(btVector3(0, 0, 0));
  body_->setBaseOmega(btVector3(0, 0, 0));

  // --- colliders --------------------------------------------------------------------------
  colliders_[0] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), -1);
  configure_collider(*colliders_[0], chassis_shape_.get(), p.chassis_friction);
  body_->setBaseCollider(colliders_[0].get());
  const double wheel_friction = traction_.model == worlds::WheelContactModel::Coulomb ? kWheelColliderFriction : 0.0;
  colliders_[1] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), kLeftWheelLink);
  configure_collider(*colliders_[1], wheel_shapes_[0].get(), wheel_friction);
  body_->getLink(kLeftWheelLink).m_collider = colliders_[1].get();
  colliders_[2] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), kRightWheelLink);
  configure_collider(*colliders_[2], wheel_shapes_[1].get(), wheel_friction);
  body_->getLink(kRightWheelLink).m_collider = colliders_[2].get();
  colliders_[3] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), kCasterLink);
  configure_collider(*colliders_[3], caster_shape_.get(), 0.0);  // frictionless caster
  body_->getLink(kCasterLink).m_collider = colliders_[3].get();

  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body_->forwardKinematics(world_to_local, local_origin);
  body_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

  // --- motors -----------------------------------------------------------------------------
  for (int w = 0; w < 2; ++w) {
    motors_[static_cast<std::size_t>(w)] =
        std::make_unique<btMultiBodyJointMotor>(body_.get(), w, 0.0, p.wheel_torque_max_Nm * dt_s_);
  }

  // --- add to the world -------------------------------------------------------------------
  world_->addMultiBody(body_.get());
  world_->addCollisionObject(colliders_[0].get(), collision_group::kChassis, collision_group::kChassisMask);
  for (std::size_t i = 1; i < colliders_.size(); ++i) {
    world_->addCollisionObject(colliders_[i].get(), collision_group::kRunningGear, collision_group::kRunningGearMask);
  }
  for (auto& motor : motors_) world_->addMultiBodyConstraint(motor.get());
}

DiffDriveRobot::~DiffDriveRobot() {
  if (rigid_body_) {
    world_->removeRigidBody(rigid_body_.get());
    return;
  }
  for (auto& motor : motors_) world_->removeMultiBodyConstraint(motor.get());
  for (auto& collider : colliders_) world_->removeCollisionObject(collider.get());
  world_->removeMultiBody(body_.get());
}

WheelSpeedCommand DiffDriveRobot::command_wheel_speeds(double left_radps, double right_radps) {
  command_ = saturate_wheel_speeds(left_radps, right_radps, params_.wheel_speed_max_radps);
  if (model_ == BodyModel::Multibody) {
    motors_[0]->setVelocityTarget(command_.left_radps);
    motors_[1]->setVelocityTarget(command_.right_radps);
  }
  return command_;
}

void DiffDriveRobot::set_time_step(double dt_s) {
  require_positive_dt(dt_s);
  dt_s_ = dt_s;
  creep_history_ = false;  // the last step's accelerations were over another dt
  if (model_ == BodyModel::Multibody) {
    for (auto& motor : motors_) motor->setMaxAppliedImpulse(params_.wheel_torque_max_Nm * dt_s_);
  }
}

std::array<double, 2> DiffDriveRobot::motor_max_impulse() const {
  if (model_ == BodyModel::Planar) {
    const double cap = params_.wheel_torque_max_Nm * dt_s_;
    return {cap, cap};
  }
  return {motors_[0]->getMaxAppliedImpulse(), motors_[1]->getMaxAppliedImpulse()};
}

const btMultiBody& DiffDriveRobot::multibody() const {
  if (!body_) throw std::logic_error("DiffDriveRobot::multibody: the robot is a planar rigid body");
  return *body_;
}

const btRigidBody& DiffDriveRobot::rigid_body() const {
  if (!rigid_body_) throw std::logic_error("DiffDriveRobot::rigid_body: the robot is a multibody");
  return *rigid_body_;
}

const btCollisionObject* DiffDriveRobot::chassis_object() const {
  if (rigid_body_) return rigid_body_.get();
  return colliders_[0].get();
}

btTransform DiffDriveRobot::chassis_cylinder_transform() const {
  return chassis_object()->getWorldTransform() * chassis_shape_->getChildTransform(0);
}

btTransform DiffDriveRobot::com_transform() const {
  return rigid_body_ ? rigid_body_->getWorldTransform() : body_->getBaseWorldTransform();
}

btVector3 DiffDriveRobot::com_velocity() const {
  return rigid_body_ ? rigid_body_->getLinearVelocity() : body_->getBaseVel();
}

btVector3 DiffDriveRobot::angular_velocity() const {
  return rigid_body_ ? rigid_body_->getAngularVelocity() : body_->getBaseOmega();
}

btVector3 DiffDriveRobot::wheel_centre(int wheel) const {
  if (rigid_body_) return wheel_centre(body_frame(), wheel);
  return body_->localPosToWorld(wheel, btVector3(0, 0, 0));
}

btVector3 DiffDriveRobot::wheel_centre(const btTransform& frame, int wheel) const {
  if (rigid_body_) {
    const double side = wheel == kLeftWheelLink ? 0.5 : -0.5;
    return frame * btVector3(0.0, side * axle_length_, wheel_radius_[static_cast<std::size_t>(wheel)]);
  }
  return body_->localPosToWorld(wheel, btVector3(0, 0, 0));
}

btVector3 DiffDriveRobot::wheel_contact_point(int wheel) const {
  return wheel_centre(wheel) - btVector3(0.0, 0.0, wheel_radius_[static_cast<std::size_t>(wheel)]);
}

btTransform DiffDriveRobot::body_frame() const {
  const btTransform base = com_transform();
  return btTransform(base.getRotation(), base * (-com_in_body_));
}

double DiffDriveRobot::wheel_angle_rad(int wheel) const {
  if (wheel != 0 && wheel != 1) throw std::out_of_range("wheel must be 0 (left) or 1 (right)");
  if (rigid_body_) return wheel_angle_[static_cast<std::size_t>(wheel)];
  return body_->getJointPos(wheel == 0 ? kLeftWheelLink : kRightWheelLink);
}

DiffDriveRobot::BodyMotion DiffDriveRobot::body_motion() const {
  const btTransform base = com_transform();
  const btTransform frame(base.getRotation(), base * (-com_in_body_));
  const btVector3 omega = angular_velocity();
  return {frame, omega, com_velocity() + omega.cross(frame.getOrigin() - base.getOrigin())};
}

worlds::Pose2 DiffDriveRobot::pose() const {
  const btTransform frame = body_frame();
  const btVector3 forward = frame.getBasis().getColumn(0);
  return {frame.getOrigin().x(), frame.getOrigin().y(), std::atan2(forward.y(), forward.x())};
}

double DiffDriveRobot::origin_height_m() const { return body_frame().getOrigin().z(); }

double DiffDriveRobot::tilt_rad() const {
  const double up_z = com_transform().getBasis().getColumn(2).z();
  return std::acos(std::clamp(up_z, -1.0, 1.0));
}

WheelState DiffDriveRobot::wheel_state(int link) const { return wheel_state(link, com_transform(), body_frame()); }

WheelState DiffDriveRobot::wheel_state(int link, const btTransform& base, const btTransform& frame) const {
  const btVector3 forward3 = base.getBasis().getColumn(0);
  btVector3 forward(forward3.x(), forward3.y(), 0.0);
  const double n = forward.length();
  if (n > 0.0) forward /= n;
  const btVector3 left(-forward.y(), forward.x(), 0.0);
  // The wheel centre lies on the joint axis, so its velocity is the chassis velocity there.
  const btVector3 centre = wheel_centre(frame, link);
  const btVector3 velocity = com_velocity() + angular_velocity().cross(centre - base.getOrigin());
  const auto w = static_cast<std::size_t>(link);
  WheelState s;
  s.omega_radps = rigid_body_ ? wheel_omega_[w] : body_->getJointVel(link);
  s.rim_speed_mps = s.omega_radps * wheel_radius_[w];
  s.ground_speed_mps = velocity.dot(forward);
  s.lateral_speed_mps = velocity.dot(left);
  const GroundContact& c = contacts_[w];
  s.normal_load_N = c.load_N;
  s.friction = c.load_N > 0.0 ? c.mu_load_N / c.load_N : c.mu_any;
  s.traction_forward_N = traction_force_[w].dot(forward);
  s.traction_lateral_N = traction_force_[w].dot(left);
  return s;
}

void DiffDriveRobot::clear_ground_contacts() { contacts_ = {}; }

void DiffDriveRobot::add_ground_contact(int wheel, double normal_force_N, double friction) {
  GroundContact& c = contacts_[static_cast<std::size_t>(wheel)];
  if (normal_force_N > 0.0) {
    c.load_N += normal_force_N;
    c.mu_load_N += friction * normal_force_N;
  }
  c.mu_any = friction;
}

double DiffDriveRobot::static_wheel_load_N(double gravity_mps2) const {
  const double caster =
      params_.chassis_mass_kg * gravity_mps2 * std::abs(params_.chassis_com_x_m) / std::abs(params_.caster_offset_m);
  return 0.5 * (robot_mass_ * gravity_mps2 - caster);
}

std::array<double, 2> DiffDriveRobot::quasi_static_wheel_loads_N(double gravity_mps2) const {
  // Three support points in the body frame (axle midpoint origin): the wheels at (0, +-a/2), the
  // caster at (x_c, 0); the robot's COM at (x_g, 0, h). Vertical equilibrium and no pitch or
  // roll acceleration, with the traction F (body frame, at the ground) as the only horizontal
  // force off the COM's height: W = N_L + N_R = (m g (x_c - x_g) + h F_x) / x_c,
  // N_L - N_R = -2 h F_y / a.
  const btMatrix3x3 basis = com_transform().getBasis();
  const btVector3 total = traction_force_[0] + traction_force_[1];
  const double fx = total.dot(basis.getColumn(0));
  const double fy = total.dot(basis.getColumn(1));
  const double weight = robot_mass_ * gravity_mps2;
  const double xc = params_.caster_offset_m;
  const double w_total = std::clamp((weight * (xc - robot_com_x_) + robot_com_z_ * fx) / xc, 0.0, weight);
  const double diff = -2.0 * robot_com_z_ * fy / axle_length_;
  const double left = std::clamp(0.5 * (w_total + diff), 0.0, w_total);
  return {left, w_total - left};
}

void DiffDriveRobot::add_chassis_force(double fx_N, double fy_N, bool one_step) {
  if (rigid_body_) {
    // At the chassis centre of mass, as on the multibody's base.
    const btVector3 at = com_transform().getBasis() * btVector3(params_.chassis_com_x_m - robot_com_x_, 0.0, 0.0);
    rigid_body_->applyForce(btVector3(fx_N, fy_N, 0.0), at);
  } else {
    body_->addBaseForce(btVector3(fx_N, fy_N, 0.0));
  }
  if (one_step) {
    one_step_force_[0] += fx_N;
    one_step_force_[1] += fy_N;
  }
}

int DiffDriveRobot::wheel_of(const btCollisionObject* object, int child_index) const {
  if (rigid_body_) {
    if (object != rigid_body_.get() || model_ != BodyModel::Rigid) return -1;
    return child_index == 1 ? 0 : child_index == 2 ? 1 : -1;  // the wheel caps
  }
  if (object == colliders_[1].get()) return 0;
  if (object == colliders_[2].get()) return 1;
  return -1;
}

void DiffDriveRobot::advance_wheels() {
  if (!rigid_body_) return;
  // The velocity motor: the spin that reaches the target this step, within the torque cap
  // (torque * dt of angular impulse). The traction's moment about the axle is passed to the
  // chassis (as on the multibody, whose motor holds the wheel against it: its cap is far above
  // mu N r).
  const double cap = params_.wheel_torque_max_Nm * dt_s_;
  const double target[2] = {command_.left_radps, command_.right_radps};
  const btVector3 axle = com_transform().getBasis().getColumn(1);
  for (std::size_t w = 0; w < 2; ++w) {
    const double inertia = 0.5 * params_.wheel_mass_kg * wheel_radius_[w] * wheel_radius_[w];
    const double impulse = std::clamp(inertia * (target[w] - wheel_omega_[w]), -cap, cap);
    wheel_omega_[w] += impulse / inertia;
    wheel_angle_[w] += wheel_omega_[w] * dt_s_;  // the spin it holds through the coming step
    // The motor's reaction on the chassis (pitch; masked for the planar body).
    if (impulse != 0.0) rigid_body_->applyTorqueImpulse(-impulse * axle);
  }
}

void DiffDriveRobot::apply_creep_traction() {
  const std::array<btVector3, 2> applied = traction_force_;
  traction_force_ = {btVector3(0, 0, 0), btVector3(0, 0, 0)};
  if (traction_.model != worlds::WheelContactModel::Creep) return;
  const double C = traction_.slip_stiffness_N_per_mps;
  const btTransform frame = body_frame();
  const btVector3 forward3 = frame.getBasis().getColumn(0);
  btVector3 forward(forward3.x(), forward3.y(), 0.0);
  const double fn = forward.length();
  if (fn > 0.0) forward /= fn;
  const btVector3 axle = frame.getBasis().getColumn(1);  // wheel spin axis (body y)
  const btVector3 omega = angular_velocity();
  const btVector3 base_pos = com_transform().getOrigin();
  const btVector3 base_vel = com_velocity();
  const btVector3 com = frame * btVector3(robot_com_x_, 0.0, 0.0);
  // Multibody: the commanded speed (its motor holds the wheel at the target within the step);
  // planar: the wheel's spin state, which is the command unless the torque cap limits it.
  const double spin[2] = {rigid_body_ ? wheel_omega_[0] : command_.left_radps,
                          rigid_body_ ? wheel_omega_[1] : command_.right_radps};

  // Per wheel: the velocity of the chassis-fixed point at the contact (vg) and the contact
  // point's slip velocity v = vg + (spin axle) x (contact - centre), spin = the commanded wheel
  // speed (the motor holds the wheel at its target within the step); t = z x r, r = contact
  // point relative to the robot's COM.
  double vg[4] = {0, 0, 0, 0};
  double v[4] = {0, 0, 0, 0};
  double t[4] = {0, 0, 0, 0};
  for (int w = 0; w < 2; ++w) {
    const auto wi = static_cast<std::size_t>(w);
    const btVector3 centre = wheel_centre(frame, w);
    const btVector3 to_contact(0.0, 0.0, -wheel_radius_[wi]);
    const btVector3 ground = base_vel + omega.cross(centre + to_contact - base_pos);
    const btVector3 vc = ground + (spin[w] * axle).cross(to_contact);
    vg[2 * w] = ground.x();
    vg[2 * w + 1] = ground.y();
    v[2 * w] = vc.x();
    v[2 * w + 1] = vc.y();
    t[2 * w] = -(centre.y() - com.y());
    t[2 * w + 1] = centre.x() - com.x();
  }
  // Planar inverse mass at the contact points: A_ij = I / m + t_i t_j^T / I_z.
  const double inv_m = 1.0 / robot_mass_;
  const double inv_i = 1.0 / robot_yaw_inertia_;
  double A[4][4];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      A[i][j] = ((i % 2) == (j % 2) ? inv_m : 0.0) + t[i] * t[j] * inv_i;
    }
  }
  // Acceleration of the contact points by everything but the traction (contacts, drag, ...),
  // from the last step: a = (vg - vg_prev) / dt - A F_prev - (one-step forces) / m. Predicting
  // with it makes the step implicit Euler in the traction even under a sustained load.
  double a_other[4] = {0, 0, 0, 0};
  if (creep_history_) {
    double Af[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) Af[i] += A[i][j] * applied[static_cast<std::size_t>(j / 2)][j % 2];
    }
    for (int i = 0; i < 4; ++i) {
      a_other[i] =
          (vg[i] - previous_ground_vel_[static_cast<std::size_t>(i)]) / dt_s_ - Af[i] - one_step_force_[i % 2] * inv_m;
    }
  }
  for (int i = 0; i < 4; ++i) previous_ground_vel_[static_cast<std::size_t>(i)] = vg[i];
  one_step_force_ = {0.0, 0.0};
  creep_history_ = true;

  double mu_n[2] = {0.0, 0.0};
  bool any = false;
  for (int w = 0; w < 2; ++w) {
    const GroundContact& c = contacts_[static_cast<std::size_t>(w)];
    mu_n[w] = c.load_N > 0.0 ? c.mu_load_N : 0.0;
    any = any || mu_n[w] > 0.0;
  }
  if (!any) return;
  // Predicted slip without this step's traction: p = v + dt a_other.
  double p[4];
  const double h = kCreepTheta * dt_s_;
  for (int i = 0; i < 4; ++i) p[i] = v[i] + h * a_other[i];

  // Implicit Euler in the traction: F = -g(p + dt A F), g(q) = F_brush(|q|) q / |q| per wheel,
  // solved by Newton's method on R(F) = F + g(q(F)) with Jacobian I + G dt A (G = dg/dq).
  double F[4] = {0, 0, 0, 0};
  for (int newton = 0; newton < 6; ++newton) {
    double q[4];
    for (int i = 0; i < 4; ++i) {
      q[i] = p[i];
      for (int j = 0; j < 4; ++j) q[i] += h * A[i][j] * F[j];
    }
    double g[4] = {0, 0, 0, 0};
    double G[2][2][2] = {};
    for (int w = 0; w < 2; ++w) {
      if (!(mu_n[w] > 0.0)) continue;
      const double qx = q[2 * w];
      const double qy = q[2 * w + 1];
      const double speed = std::sqrt(qx * qx + qy * qy);  // (std::hypot: 12 % of a fast step)
      const double slope = brush_traction_slope(speed, C, mu_n[w]);
      if (speed > 0.0) {
        const double f = brush_traction_N(speed, C, mu_n[w]);
        const double ux = qx / speed;
        const double uy = qy / speed;
        const double secant = f / speed;
        g[2 * w] = f * ux;
        g[2 * w + 1] = f * uy;
        // G = slope u u^T + (f / s) (I - u u^T)
        G[w][0][0] = slope * ux * ux + secant * (1.0 - ux * ux);
        G[w][0][1] = (slope - secant) * ux * uy;
        G[w][1][0] = G[w][0][1];
        G[w][1][1] = slope * uy * uy + secant * (1.0 - uy * uy);
      } else {
        G[w][0][0] = slope;
        G[w][1][1] = slope;
      }
    }
    // Newton step: (I + dt G A) dF = -(F + g).
    double M[4][5];
    double residual = 0.0;
    for (int i = 0; i < 4; ++i) {
      const int w = i / 2;
      const int a = i % 2;
      for (int j = 0; j < 4; ++j) {
        M[i][j] = (i == j ? 1.0 : 0.0) + h * (G[w][a][0] * A[2 * w][j] + G[w][a][1] * A[2 * w + 1][j]);
      }
      M[i][4] = -(F[i] + g[i]);
      residual = std::max(residual, std::abs(M[i][4]));
    }
    if (residual < 1e-12) break;
    for (int col = 0; col < 4; ++col) {  // Gaussian elimination with partial pivoting
      int pivot = col;
      for (int r = col + 1; r < 4; ++r) {
        if (std::abs(M[r][col]) > std::abs(M[pivot][col])) pivot = r;
      }
      if (pivot != col) {
        for (int k = 0; k < 5; ++k) std::swap(M[col][k], M[pivot][k]);
      }
      for (int r = col + 1; r < 4; ++r) {
        const double factor = M[r][col] / M[col][col];
        for (int k = col; k < 5; ++k) M[r][k] -= factor * M[col][k];
      }
    }
    double dF[4];
    for (int i = 3; i >= 0; --i) {
      double sum = M[i][4];
      for (int k = i + 1; k < 4; ++k) sum -= M[i][k] * dF[k];
      dF[i] = sum / M[i][i];
    }
    for (int i = 0; i < 4; ++i) F[i] += dF[i];
  }
  for (int w = 0; w < 2; ++w) {
    const auto wi = static_cast<std::size_t>(w);
    btVector3 force(F[2 * w], F[2 * w + 1], 0.0);
    const double magnitude = force.length();
    if (!(mu_n[w] > 0.0)) {
      force.setZero();
    } else if (magnitude > mu_n[w]) {
      force *= mu_n[w] / magnitude;  // never beyond the Coulomb limit
    }
    traction_force_[wi] = force;
    // The force acts at the contact point: the same force at the wheel centre plus the moment
    // (contact - centre) x F. That moment turns the wheel against its motor, which holds the
    // commanded speed (its torque cap exceeds mu N r) and so passes it to the chassis: it is
    // applied to the chassis directly, so the motor row need not cancel it every step (at
    // dt = 8 ms the wheel's 1.3e-6 kg m^2 would gain ~10 rad/s per step and the 10-iteration
    // solver would not quite take it back).
    if (rigid_body_) {
      rigid_body_->applyForce(force, wheel_contact_point(w) - base_pos);
    } else {
      body_->addLinkForce(w, force);
      body_->addBaseTorque(btVector3(0.0, 0.0, -wheel_radius_[wi]).cross(force));
    }
  }
}

RobotState DiffDriveRobot::state() const {
  RobotState s;
  const btTransform base = com_transform();
  const btTransform frame = body_frame();
  const btVector3 heading = frame.getBasis().getColumn(0);
  s.pose = {frame.getOrigin().x(), frame.getOrigin().y(), std::atan2(heading.y(), heading.x())};  // as pose()
  const btVector3 forward3 = base.getBasis().getColumn(0);
  btVector3 forward(forward3.x(), forward3.y(), 0.0);
  const double n = forward.length();
  if (n > 0.0) forward /= n;
  const btVector3 omega = angular_velocity();
  const btVector3 velocity = com_velocity() + omega.cross(frame.getOrigin() - base.getOrigin());
  s.forward_speed_mps = velocity.dot(forward);
  s.yaw_rate_radps = omega.z();
  s.left = wheel_state(kLeftWheelLink, base, frame);
  s.right = wheel_state(kRightWheelLink, base, frame);
  return s;
}

bool DiffDriveRobot::owns(const btCollisionObject* object) const {
  if (rigid_body_) return object == rigid_body_.get();
  return std::any_of(colliders_.begin(), colliders_.end(), [object](const auto& c) { return c.get() == object; });
}

}  // namespace hybridnav::robots
