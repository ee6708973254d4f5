#include "robots/diff_drive_robot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hybridnav::robots {
namespace {

std::string format_value(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

[[noreturn]] void fail(const std::string& name, double value, const char* requirement) {
  throw std::invalid_argument("robot body parameter " + name + " = " + format_value(value) + ": " +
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
    throw std::invalid_argument("robot time step dt_s = " + format_value(dt_s) +
                                ": must be positive and finite");
  }
}

void configure_collider(btMultiBodyLinkCollider& collider, btCollisionShape* shape,
                        double friction) {
  collider.setCollisionShape(shape);
  collider.setFriction(friction);
  collider.setRestitution(0.0);
  collider.setRollingFriction(0.0);
  collider.setSpinningFriction(0.0);
  collider.setActivationState(DISABLE_DEACTIVATION);  // never sleep
}

}  // namespace

WheelSpeedCommand saturate_wheel_speeds(double left_radps, double right_radps, double max_radps) {
  if (!std::isfinite(max_radps) || !(max_radps > 0.0)) {
    throw std::invalid_argument("wheel speed limit = " + format_value(max_radps) +
                                " rad/s: must be positive and finite");
  }
  if (std::isnan(left_radps) || std::isnan(right_radps)) {
    throw std::invalid_argument("wheel speed command is NaN (left = " + format_value(left_radps) +
                                ", right = " + format_value(right_radps) + ")");
  }
  WheelSpeedCommand out;
  out.left_radps = std::clamp(left_radps, -max_radps, max_radps);
  out.right_radps = std::clamp(right_radps, -max_radps, max_radps);
  out.left_clipped = out.left_radps != left_radps;
  out.right_clipped = out.right_radps != right_radps;
  return out;
}

void validate_body_params(const worlds::RobotBodyParams& p) {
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
  const bool same_side =
      p.chassis_com_x_m == 0.0 || ((p.chassis_com_x_m > 0.0) == (p.caster_offset_m > 0.0));
  if (!same_side || std::abs(p.chassis_com_x_m) >= std::abs(p.caster_offset_m)) {
    fail("chassis_com_x_m", p.chassis_com_x_m,
         "the centre of mass must lie between the wheel axle and the caster");
  }
}

DiffDriveRobot::DiffDriveRobot(btMultiBodyDynamicsWorld& world,
                               const worlds::RobotBodyParams& params,
                               const worlds::Pose2& axle_pose, double dt_s)
    : world_(&world), params_(params) {
  validate_body_params(params_);
  require_positive_dt(dt_s);
  if (!std::isfinite(axle_pose.x_m) || !std::isfinite(axle_pose.y_m) ||
      !std::isfinite(axle_pose.theta_rad)) {
    throw std::invalid_argument("robot pose is not finite (x = " + format_value(axle_pose.x_m) +
                                ", y = " + format_value(axle_pose.y_m) +
                                ", theta = " + format_value(axle_pose.theta_rad) + ")");
  }
  const auto& p = params_;
  const double chassis_z = p.chassis_clearance_m + 0.5 * p.chassis_height_m;  // centroid height
  com_in_body_ = btVector3(p.chassis_com_x_m, 0.0, chassis_z);

  // --- shapes -----------------------------------------------------------------------------
  // Convex margins are kept small (1 mm at most) and, for the cylinder, inside the shape, so
  // the collision geometry has the nominal dimensions (rounded edges of the margin radius).
  chassis_cylinder_ = std::make_unique<btCylinderShapeZ>(
      btVector3(p.chassis_radius_m, p.chassis_radius_m, 0.5 * p.chassis_height_m));
  chassis_cylinder_->setMargin(
      std::min({0.001, 0.1 * p.chassis_radius_m, 0.1 * p.chassis_height_m}));
  chassis_shape_ = std::make_unique<btCompoundShape>(/*enableDynamicAabbTree=*/false, 1);
  btTransform cylinder_in_com;
  cylinder_in_com.setIdentity();
  cylinder_in_com.setOrigin(btVector3(-p.chassis_com_x_m, 0.0, 0.0));  // centroid relative to COM
  chassis_shape_->addChildShape(cylinder_in_com, chassis_cylinder_.get());
  wheel_shape_ = std::make_unique<btSphereShape>(p.wheel_radius_m);
  caster_shape_ = std::make_unique<btSphereShape>(p.caster_radius_m);

  // --- inertia ----------------------------------------------------------------------------
  // Chassis: solid cylinder (battery and electronics spread through it), centroidal inertia
  // used about the (slightly shifted) centre of mass. Wheels: thin uniform discs.
  const double mc = p.chassis_mass_kg;
  const double rc = p.chassis_radius_m;
  const double hc = p.chassis_height_m;
  const btVector3 chassis_inertia(mc * (3.0 * rc * rc + hc * hc) / 12.0,
                                  mc * (3.0 * rc * rc + hc * hc) / 12.0, 0.5 * mc * rc * rc);
  const double mw = p.wheel_mass_kg;
  const double rw = p.wheel_radius_m;
  const btVector3 wheel_inertia(0.25 * mw * rw * rw, 0.5 * mw * rw * rw, 0.25 * mw * rw * rw);

  // --- multibody --------------------------------------------------------------------------
  body_ = std::make_unique<btMultiBody>(3, mc, chassis_inertia, /*fixedBase=*/false,
                                        /*canSleep=*/false);
  const btQuaternion identity = btQuaternion::getIdentity();
  const btVector3 spin_axis(0.0, 1.0, 0.0);  // body y
  const double half_axle = 0.5 * p.axle_length_m;
  // Joint pivots (= wheel centres) relative to the chassis COM, in the chassis frame.
  const btVector3 left_pivot(-p.chassis_com_x_m, half_axle, rw - chassis_z);
  const btVector3 right_pivot(-p.chassis_com_x_m, -half_axle, rw - chassis_z);
  const btVector3 caster_pivot(p.caster_offset_m - p.chassis_com_x_m, 0.0,
                               p.caster_radius_m - chassis_z);
  body_->setupRevolute(kLeftWheelLink, mw, wheel_inertia, -1, identity, spin_axis, left_pivot,
                       btVector3(0, 0, 0), /*disableParentCollision=*/true);
  body_->setupRevolute(kRightWheelLink, mw, wheel_inertia, -1, identity, spin_axis, right_pivot,
                       btVector3(0, 0, 0), /*disableParentCollision=*/true);
  // Massless caster: its mass is part of chassis_mass_kg. A fixed joint has no degree of
  // freedom, so a zero-mass link only relays its contact impulses to the chassis.
  body_->setupFixed(kCasterLink, 0.0, btVector3(0, 0, 0), -1, identity, caster_pivot,
                    btVector3(0, 0, 0));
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
  colliders_[1] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), kLeftWheelLink);
  configure_collider(*colliders_[1], wheel_shape_.get(), kWheelColliderFriction);
  body_->getLink(kLeftWheelLink).m_collider = colliders_[1].get();
  colliders_[2] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), kRightWheelLink);
  configure_collider(*colliders_[2], wheel_shape_.get(), kWheelColliderFriction);
  body_->getLink(kRightWheelLink).m_collider = colliders_[2].get();
  colliders_[3] = std::make_unique<btMultiBodyLinkCollider>(body_.get(), kCasterLink);
  configure_collider(*colliders_[3], caster_shape_.get(), 0.0);  // frictionless caster
  body_->getLink(kCasterLink).m_collider = colliders_[3].get();

  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body_->forwardKinematics(world_to_local, local_origin);
  body_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

  // --- motors -----------------------------------------------------------------------------
  dt_s_ = dt_s;
  for (int w = 0; w < 2; ++w) {
    motors_[static_cast<std::size_t>(w)] =
        std::make_unique<btMultiBodyJointMotor>(body_.get(), w, 0.0, p.wheel_torque_max_Nm * dt_s_);
  }

  // --- add to the world -------------------------------------------------------------------
  world_->addMultiBody(body_.get());
  world_->addCollisionObject(colliders_[0].get(), collision_group::kChassis,
                             collision_group::kChassisMask);
  for (std::size_t i = 1; i < colliders_.size(); ++i) {
    world_->addCollisionObject(colliders_[i].get(), collision_group::kRunningGear,
                               collision_group::kRunningGearMask);
  }
  for (auto& motor : motors_) world_->addMultiBodyConstraint(motor.get());
}

DiffDriveRobot::~DiffDriveRobot() {
  for (auto& motor : motors_) world_->removeMultiBodyConstraint(motor.get());
  for (auto& collider : colliders_) world_->removeCollisionObject(collider.get());
  world_->removeMultiBody(body_.get());
}

WheelSpeedCommand DiffDriveRobot::command_wheel_speeds(double left_radps, double right_radps) {
  command_ = saturate_wheel_speeds(left_radps, right_radps, params_.wheel_speed_max_radps);
  motors_[0]->setVelocityTarget(command_.left_radps);
  motors_[1]->setVelocityTarget(command_.right_radps);
  return command_;
}

void DiffDriveRobot::set_time_step(double dt_s) {
  require_positive_dt(dt_s);
  dt_s_ = dt_s;
  for (auto& motor : motors_) motor->setMaxAppliedImpulse(params_.wheel_torque_max_Nm * dt_s_);
}

std::array<double, 2> DiffDriveRobot::motor_max_impulse() const {
  return {motors_[0]->getMaxAppliedImpulse(), motors_[1]->getMaxAppliedImpulse()};
}

btTransform DiffDriveRobot::body_frame() const {
  const btTransform base = body_->getBaseWorldTransform();
  return btTransform(base.getRotation(), base * (-com_in_body_));
}

worlds::Pose2 DiffDriveRobot::pose() const {
  const btTransform frame = body_frame();
  const btVector3 forward = frame.getBasis().getColumn(0);
  return {frame.getOrigin().x(), frame.getOrigin().y(), std::atan2(forward.y(), forward.x())};
}

double DiffDriveRobot::origin_height_m() const { return body_frame().getOrigin().z(); }

double DiffDriveRobot::tilt_rad() const {
  const double up_z = body_->getBaseWorldTransform().getBasis().getColumn(2).z();
  return std::acos(std::clamp(up_z, -1.0, 1.0));
}

WheelState DiffDriveRobot::wheel_state(int link) const {
  const btTransform base = body_->getBaseWorldTransform();
  const btVector3 forward3 = base.getBasis().getColumn(0);
  btVector3 forward(forward3.x(), forward3.y(), 0.0);
  const double n = forward.length();
  if (n > 0.0) forward /= n;
  // The wheel centre lies on the joint axis, so its velocity is the chassis velocity there.
  const btVector3 centre = body_->localPosToWorld(link, btVector3(0, 0, 0));
  const btVector3 velocity =
      body_->getBaseVel() + body_->getBaseOmega().cross(centre - body_->getBasePos());
  WheelState s;
  s.omega_radps = body_->getJointVel(link);
  s.rim_speed_mps = s.omega_radps * params_.wheel_radius_m;
  s.ground_speed_mps = velocity.dot(forward);
  return s;
}

RobotState DiffDriveRobot::state() const {
  RobotState s;
  s.pose = pose();
  const btTransform base = body_->getBaseWorldTransform();
  const btTransform frame = body_frame();
  const btVector3 forward3 = base.getBasis().getColumn(0);
  btVector3 forward(forward3.x(), forward3.y(), 0.0);
  const double n = forward.length();
  if (n > 0.0) forward /= n;
  const btVector3 velocity =
      body_->getBaseVel() + body_->getBaseOmega().cross(frame.getOrigin() - body_->getBasePos());
  s.forward_speed_mps = velocity.dot(forward);
  s.yaw_rate_radps = body_->getBaseOmega().z();
  s.left = wheel_state(kLeftWheelLink);
  s.right = wheel_state(kRightWheelLink);
  return s;
}

bool DiffDriveRobot::owns(const btCollisionObject* object) const {
  return std::any_of(colliders_.begin(), colliders_.end(),
                     [object](const auto& c) { return c.get() == object; });
}

}  // namespace hybridnav::robots
