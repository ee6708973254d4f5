#pragma once
// A differential-drive robot (GRITSbot-sized by default), built as one of three Bullet bodies
// (BodyModel): a Featherstone btMultiBody (the reference), a 6-DOF btRigidBody on wheel-cap and
// caster contacts (the fast profile's body, creep contact only) or a btRigidBody held in the
// ground plane (creep contact only); see below and docs/physics.md.
//
// Multibody model (details and the reasoning behind each number: docs/physics.md):
//   base    the chassis: an upright solid cylinder (z axis) of chassis_radius_m, chassis_height_m,
//           raised by chassis_clearance_m; its centre of mass sits chassis_com_x_m along body x;
//   link 0  left drive wheel  (body +y side), revolute joint about body y, velocity motor;
//   link 1  right drive wheel (body -y side), revolute joint about body y, velocity motor;
//   link 2  the passive caster: a massless, frictionless sphere fixed to the chassis.
// Wheels collide as SPHERES of wheel_radius_m, and only with the ground (they model the wheel's
// ground contact); the chassis cylinder is the robot's envelope against other robots and obstacles.
//
// Rigid model: the whole robot is one 6-DOF btRigidBody (the multibody's mass and inertia with
// the wheels locked to the chassis, as their motors hold them) whose compound collider holds the
// chassis cylinder, the caster sphere and, for each wheel, a narrow cap of the wheel's sphere
// (radius wheel_radius_m about the wheel centre, cut to a vertical cylinder of 2 mm radius so it
// stays inside the chassis envelope): Bullet carries the normal loads and the pitch and roll;
// each wheel's spin is a 1-D state driven by the velocity motor within its torque cap (its
// reaction on the chassis included), and the creep traction acts at the contact points.
//
// Planar model: the whole robot (chassis and wheels) is one btRigidBody with the robot's mass and
// yaw inertia about its centre of mass, confined to the ground plane (x, y, yaw; Bullet's linear
// and angular factors), colliding by the same chassis cylinder with robots, walls and obstacles
// only. No Bullet ground contact: each wheel's spin is a 1-D state driven by the velocity motor
// within its torque cap, the wheel loads are the quasi-static loads of the three support points
// under the last step's traction, and the creep traction acts at the contact points.
//
// Body frame: x forward, y left, z up; origin at the wheel-axle midpoint on the ground.

#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <array>
#include <memory>

#include "worlds/arena.hpp"
#include "worlds/robot_params.hpp"

namespace hybridnav::robots {

/// Bullet collision filter groups used by robots and by the world's static bodies. A pair collides
/// when each one's group is in the other's mask (Bullet's default broadphase filter).
namespace collision_group {
inline constexpr int kGround = 1 << 6;       ///< ground plane and friction patches
inline constexpr int kObstacle = 1 << 7;     ///< arena walls and obstacle bodies
inline constexpr int kChassis = 1 << 8;      ///< robot chassis cylinders
inline constexpr int kRunningGear = 1 << 9;  ///< drive wheels and casters (ground contact only)

inline constexpr int kGroundMask = kChassis | kRunningGear;
inline constexpr int kObstacleMask = kChassis;
inline constexpr int kChassisMask = kGround | kObstacle | kChassis;
inline constexpr int kRunningGearMask = kGround;
/// The planar robot's chassis: it never touches the ground (it cannot tip), so no ground pairs.
inline constexpr int kPlanarChassisMask = kObstacle | kChassis;
}  // namespace collision_group

/// Which Bullet body a robot is built as.
enum class BodyModel {
  Multibody,  ///< btMultiBody: chassis, two motorised wheel links, caster link (the reference)
  Rigid,      ///< one 6-DOF btRigidBody on wheel-cap and caster contacts; wheel spin analytic (creep only)
  Planar,     ///< one btRigidBody in the ground plane; wheels and their loads analytic (creep only)
};

/// Friction coefficient given to the drive-wheel colliders under the Coulomb model. Bullet combines
/// two bodies' friction by multiplying them, so with 1.0 here the wheel-ground coefficient equals
/// the ground's value. Under the creep model the wheel colliders get 0 (frictionless contact) and
/// the traction is an applied force (brush_traction_N).
inline constexpr double kWheelColliderFriction = 1.0;

/// How a robot's wheels exert traction (copied from worlds::Ground by the physics world).
struct WheelTraction {
  worlds::WheelContactModel model{worlds::WheelContactModel::Creep};
  double slip_stiffness_N_per_mps{5.0};  ///< creep: per-wheel C, traction per unit slip speed
};

/// Brush-model traction magnitude (N) of one wheel at slip speed slip_mps >= 0 (m/s), slip
/// stiffness C (N per m/s) and Coulomb limit mu_N = mu * normal load (N):
///   F = mu N (1 - (1 - u)^3),  u = min(1, C s / (3 mu N)),
/// i.e. F = C s at small slip, saturating smoothly at mu N for s >= 3 mu N / C. 0 when mu N <= 0.
[[nodiscard]] double brush_traction_N(double slip_mps, double stiffness_N_per_mps, double mu_N);
/// dF/ds of brush_traction_N (N per m/s): C (1 - u)^2, 0 once saturated.
[[nodiscard]] double brush_traction_slope(double slip_mps, double stiffness_N_per_mps, double mu_N);
/// The inverse: the steady slip speed (m/s) at which one wheel transmits force_N < mu_N,
///   s = (3 mu N / C) (1 - (1 - F / (mu N))^(1/3));  +infinity when force_N >= mu_N.
[[nodiscard]] double brush_slip_mps(double force_N, double stiffness_N_per_mps, double mu_N);

/// The built robot's deviations from its nominal body (calibration errors the controller does not
/// know): each wheel's actual radius and the actual axle length, as factors of the nominal values.
struct BodyCalibration {
  double left_wheel_radius_scale{1.0};
  double right_wheel_radius_scale{1.0};
  double axle_length_scale{1.0};
};

/// Result of saturating a wheel speed command (rad/s, wheel relative to the chassis).
struct WheelSpeedCommand {
  double left_radps{0.0};   ///< applied (saturated) left wheel speed
  double right_radps{0.0};  ///< applied (saturated) right wheel speed
  bool left_clipped{false};
  bool right_clipped{false};
  [[nodiscard]] bool clipped() const { return left_clipped || right_clipped; }
};

/// Clips each wheel speed to [-max_radps, +max_radps] independently (the Robotarium's per-wheel
/// saturation) and reports which wheel was clipped. Throws std::invalid_argument on a NaN command
/// or a non-positive / non-finite limit.
[[nodiscard]] WheelSpeedCommand saturate_wheel_speeds(double left_radps, double right_radps, double max_radps);

/// Checks every field of the body parameters; throws std::invalid_argument naming the first bad
/// parameter and its value (non-positive masses, radii, axle length, speed or torque limits, ...).
void validate_body_params(const worlds::RobotBodySettings& params);

/// State of one drive wheel, read back from the simulation.
struct WheelState {
  double omega_radps{0.0};        ///< wheel angular velocity relative to the chassis (encoder)
  double rim_speed_mps{0.0};      ///< omega * actual wheel radius
  double ground_speed_mps{0.0};   ///< velocity of the wheel centre along the robot's forward axis
  double lateral_speed_mps{0.0};  ///< velocity of the wheel centre along the robot's left axis
  double normal_load_N{0.0};      ///< ground normal force of the last step (impulse / dt)
  double friction{0.0};           ///< mu of the surface under the wheel (load-weighted)
  /// Creep model: traction force from the ground on the wheel in the last step, along the
  /// robot's forward and left axes (N); 0 under the Coulomb model.
  double traction_forward_N{0.0};
  double traction_lateral_N{0.0};
  /// Longitudinal slip speed: rim speed minus ground speed (0 when rolling without slip).
  [[nodiscard]] double slip_speed_mps() const { return rim_speed_mps - ground_speed_mps; }
};

/// The robot's state: axle-centre pose and twist, and both wheels.
struct RobotState {
  worlds::Pose2 pose;             ///< axle midpoint (x, y) and yaw in the world frame
  double forward_speed_mps{0.0};  ///< velocity of the axle midpoint along the forward axis
  double yaw_rate_radps{0.0};     ///< chassis angular velocity about world z
  WheelState left;
  WheelState right;
};

/// One robot in a btMultiBodyDynamicsWorld. The constructor builds the body and adds it to the
/// world; the destructor removes it, so the robot must not outlive the world. Not copyable or
/// movable (Bullet keeps raw pointers to its parts).
class DiffDriveRobot {
 public:
  static constexpr int kLeftWheelLink = 0;
  static constexpr int kRightWheelLink = 1;
  static constexpr int kCasterLink = 2;

  /// Builds the robot with its axle midpoint at `axle_pose` (resting on the ground plane z = 0)
  /// and the motor impulse cap for the time step `dt_s`. Throws std::invalid_argument on bad
  /// parameters or a non-positive dt.
  /// `traction` selects the wheel-ground model, `actual` the built body's calibration errors
  /// (params stay the nominal ones), `model` the Bullet body (Planar requires creep traction).
  DiffDriveRobot(btMultiBodyDynamicsWorld& world, const worlds::RobotBodySettings& params,
                 const worlds::Pose2& axle_pose, double dt_s, const WheelTraction& traction = {},
                 const BodyCalibration& actual = {}, BodyModel model = BodyModel::Multibody);
  ~DiffDriveRobot();
  DiffDriveRobot(const DiffDriveRobot&) = delete;
  DiffDriveRobot& operator=(const DiffDriveRobot&) = delete;
  DiffDriveRobot(DiffDriveRobot&&) = delete;
  DiffDriveRobot& operator=(DiffDriveRobot&&) = delete;

  /// Sets the wheel motor velocity targets after saturating each wheel to
  /// +-wheel_speed_max_radps; returns the applied speeds and which wheel was clipped.
  WheelSpeedCommand command_wheel_speeds(double left_radps, double right_radps);
  /// The last applied (saturated) command.
  [[nodiscard]] const WheelSpeedCommand& last_command() const { return command_; }

  /// Recomputes the motor impulse cap (wheel_torque_max_Nm * dt_s). Call whenever dt changes.
  void set_time_step(double dt_s);
  [[nodiscard]] double time_step() const { return dt_s_; }
  /// The impulse cap currently set on each wheel motor (N m s); {left, right}.
  [[nodiscard]] std::array<double, 2> motor_max_impulse() const;

  [[nodiscard]] worlds::Pose2 pose() const;
  [[nodiscard]] RobotState state() const;
  /// A wheel's rotation relative to the chassis since the robot was built (rad, the sign of
  /// WheelState::omega_radps), 0 left, 1 right: the multibody's joint position, or the rigid and
  /// planar bodies' spin state integrated over their steps. What the encoders count.
  [[nodiscard]] double wheel_angle_rad(int wheel) const;
  /// The body frame's motion: its pose in the world (origin at the axle midpoint on the ground),
  /// its angular velocity (world frame, rad/s) and the world velocity of its origin (m/s).
  struct BodyMotion {
    btTransform frame;
    btVector3 angular_velocity;
    btVector3 origin_velocity;
  };
  [[nodiscard]] BodyMotion body_motion() const;
  [[nodiscard]] WheelState left_wheel() const { return wheel_state(kLeftWheelLink); }
  [[nodiscard]] WheelState right_wheel() const { return wheel_state(kRightWheelLink); }
  /// Height of the body-frame origin above the ground and the chassis tilt (angle between the
  /// body z axis and world z, rad): diagnostics for pitching or tipping.
  [[nodiscard]] double origin_height_m() const;
  [[nodiscard]] double tilt_rad() const;

  /// Rigid and planar bodies: advances each wheel's spin one step towards its command (velocity motor,
  /// torque capped at wheel_torque_max_Nm). Call before apply_creep_traction(); no-op for the
  /// multibody, whose motors are Bullet constraints.
  void advance_wheels();
  /// Creep model: computes each wheel's traction from its slip speed (rim speed of the commanded
  /// wheel speed against the contact point's ground velocity, forward and lateral), implicitly
  /// in the planar rigid-body dynamics over dt, and adds it to the wheel links for the next step
  /// (force at the contact point: a force at the wheel centre plus its torque). No-op under Coulomb.
  void apply_creep_traction();
  /// Ground contact of a wheel (0 left, 1 right) measured in the last step: clears, then adds
  /// one contact's normal force (N) with the surface's friction coefficient.
  void clear_ground_contacts();
  void add_ground_contact(int wheel, double normal_force_N, double friction);
  /// Each wheel's static normal load on flat ground under gravity g (N): the robot's weight less
  /// the caster's share m_c g |x_com| / |x_caster|, halved. Used as the load of the first step.
  [[nodiscard]] double static_wheel_load_N(double gravity_mps2) const;
  /// Planar body: the quasi-static normal loads {left, right} (N) of the wheels under gravity g
  /// and the last step's traction (its moment about the ground shifts load between the wheels
  /// and the caster; the caster never pulls, a wheel never pulls).
  [[nodiscard]] std::array<double, 2> quasi_static_wheel_loads_N(double gravity_mps2) const;
  /// World position of a wheel's ground contact point (below its centre), 0 left, 1 right (m).
  [[nodiscard]] btVector3 wheel_contact_point(int wheel) const;
  /// Adds a force on the chassis centre of mass for the next step only (world frame, N).
  /// one_step: call after apply_creep_traction() for a force of this step alone (a push), so that
  /// the creep predictor does not expect it to last; otherwise call it before the step and the
  /// predictor treats it as a sustained load.
  void add_chassis_force(double fx_N, double fy_N, bool one_step = false);
  /// Whether a collision object is this robot's wheel; returns 0 (left), 1 (right) or -1. For the
  /// rigid body, pass the contact point's compound child index (btManifoldPoint::m_index0/1).
  [[nodiscard]] int wheel_of(const btCollisionObject* object, int child_index = -1) const;

  [[nodiscard]] const WheelTraction& traction() const { return traction_; }
  [[nodiscard]] const BodyCalibration& calibration() const { return actual_; }
  /// Actual (built) wheel radius (0 left, 1 right) and axle length (m).
  [[nodiscard]] double actual_wheel_radius_m(int wheel) const { return wheel_radius_[static_cast<std::size_t>(wheel)]; }
  [[nodiscard]] double actual_axle_length_m() const { return axle_length_; }

  [[nodiscard]] const worlds::RobotBodySettings& params() const { return params_; }
  [[nodiscard]] BodyModel body_model() const { return model_; }
  /// The Bullet multibody (BodyModel::Multibody) or rigid body (Rigid, Planar); the other
  /// throws std::logic_error.
  [[nodiscard]] const btMultiBody& multibody() const;
  [[nodiscard]] const btRigidBody& rigid_body() const;
  [[nodiscard]] const btCollisionObject& chassis_collider() const { return *chassis_object(); }
  /// The chassis cylinder alone (the robot's envelope, without the wheel caps and caster of its
  /// compound) and its world transform: what a range sensor's ray meets.
  [[nodiscard]] const btConvexShape& chassis_cylinder() const { return *chassis_cylinder_; }
  [[nodiscard]] btTransform chassis_cylinder_transform() const;
  /// Whether a collision object belongs to this robot, and whether it is its chassis.
  [[nodiscard]] bool owns(const btCollisionObject* object) const;
  [[nodiscard]] bool is_chassis(const btCollisionObject* object) const { return object == chassis_object(); }

 private:
  [[nodiscard]] WheelState wheel_state(int link) const;
  /// The same, given the COM transform and the body frame (world) already computed.
  [[nodiscard]] WheelState wheel_state(int link, const btTransform& base, const btTransform& frame) const;
  [[nodiscard]] btTransform body_frame() const;
  [[nodiscard]] const btCollisionObject* chassis_object() const;
  // The Bullet body's centre-of-mass transform and velocities (either model).
  [[nodiscard]] btTransform com_transform() const;
  [[nodiscard]] btVector3 com_velocity() const;
  [[nodiscard]] btVector3 angular_velocity() const;
  [[nodiscard]] btVector3 wheel_centre(int wheel) const;
  /// The same, given the body frame (world) already computed.
  [[nodiscard]] btVector3 wheel_centre(const btTransform& frame, int wheel) const;
  void build_multibody(const worlds::Pose2& axle_pose, double chassis_z);
  void build_rigid(const worlds::Pose2& axle_pose, double chassis_z, bool planar);

  struct GroundContact {
    double load_N{0.0};
    double mu_load_N{0.0};  ///< sum of mu * load, for the load-weighted friction
    double mu_any{0.0};     ///< mu of an unloaded touching surface
  };

  btMultiBodyDynamicsWorld* world_;
  BodyModel model_;
  worlds::RobotBodySettings params_;
  WheelTraction traction_;
  BodyCalibration actual_;
  std::array<double, 2> wheel_radius_{};  ///< actual radii, left and right (m)
  double axle_length_{0.0};               ///< actual axle length (m)
  double dt_s_{0.0};
  WheelSpeedCommand command_{};
  btVector3 com_in_body_;                ///< chassis centre of mass in the body frame (m)
  double robot_com_x_{0.0};              ///< whole robot's centre of mass along body x (m)
  double robot_mass_{0.0};               ///< whole robot's mass (kg)
  double robot_yaw_inertia_{0.0};        ///< whole robot's inertia about the vertical through its COM
  double robot_com_z_{0.0};              ///< whole robot's centre-of-mass height (m)
  std::array<double, 2> wheel_omega_{};  ///< planar: wheel spin relative to the chassis (rad/s)
  std::array<double, 2> wheel_angle_{};  ///< rigid, planar: wheel_omega_ integrated over the steps (rad)
  std::array<GroundContact, 2> contacts_{};
  std::array<btVector3, 2> traction_force_{};  ///< last applied traction, world frame (N)
  // Creep predictor: the contact points' chassis velocities at the last step's start and the
  // one-step forces of the last step (world x, y).
  std::array<double, 4> previous_ground_vel_{};
  std::array<double, 2> one_step_force_{};
  bool creep_history_{false};

  std::unique_ptr<btCylinderShapeZ> chassis_cylinder_;
  std::unique_ptr<btCompoundShape> chassis_shape_;
  std::array<std::unique_ptr<btSphereShape>, 2> wheel_shapes_;
  std::unique_ptr<btSphereShape> caster_shape_;
  std::unique_ptr<btMultiBody> body_;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, 4> colliders_;  ///< base, left, right, caster
  std::array<std::unique_ptr<btMultiBodyJointMotor>, 2> motors_;       ///< left, right
  std::array<std::unique_ptr<btConvexInternalShape>, 2> wheel_caps_;   ///< BodyModel::Rigid
  std::unique_ptr<btRigidBody> rigid_body_;                            ///< BodyModel::Rigid, Planar: the whole robot
};

}  // namespace hybridnav::robots
