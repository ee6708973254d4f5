#pragma once
// The Bullet physics world of one run: ground (with friction patches), arena walls, obstacle
// bodies and differential-drive robots, stepped with a fixed dt. Built anew for every run from a
// PhysicsWorldSettings; see docs/physics.md for the model and the measured figures.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "robots/diff_drive_robot.hpp"
#include "worlds/arena.hpp"
#include "worlds/obstacle_distance.hpp"
#include "worlds/robot_params.hpp"

class btBroadphaseInterface;
class btCollisionDispatcher;
class btCollisionObject;
class btCollisionShape;
class btDefaultCollisionConfiguration;
class btMultiBody;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
class btRigidBody;

namespace hybridnav::robots {

/// An obstacle of the scenario with its physical shape (Kind::None: no body).
struct NamedObstacle {
  std::string name;
  worlds::ObstacleGeometry geometry;
};

/// A robot to place: body parameters and the axle-midpoint pose on the ground.
struct RobotPlacement {
  std::string name;  ///< used in messages; empty: "robot <index>"
  worlds::RobotBodySettings body;
  worlds::Pose2 axle_pose;
};

/// An impulse on a robot's chassis (a push), world frame: applied as the force impulse / dt
/// during the step that starts closest to t_s.
struct ChassisPush {
  double t_s{0.0};       ///< when (s of simulated time)
  std::size_t robot{0};  ///< robot index (0-based)
  double impulse_x_Ns{0.0};
  double impulse_y_Ns{0.0};
  bool random{false};  ///< drawn by the random-push process (else scripted)
};

/// Everything the physics world is built from.
struct PhysicsWorldSettings {
  worlds::Arena arena;
  worlds::Ground ground;
  std::vector<NamedObstacle> obstacles;
  std::vector<RobotPlacement> robots;
  /// The built bodies' calibration errors, one per robot in robots' order; empty: none (every
  /// robot is built with its nominal body).
  std::vector<robots::BodyCalibration> calibrations;
  double dt_s{0.033 / 16.0};  ///< fixed physics step: control period / substeps (s)
  int solver_iterations{10};  ///< sequential-impulse iterations per step
  /// Warm start of the contact impulses of articulated bodies from the previous step
  /// (Bullet's SOLVER_USE_ARTICULATED_WARMSTARTING), in [0, 1]; 0 disables. With 1.0 the
  /// 10-iteration solver tracks wheel commands exactly; without it, it runs ~0.3 % fast with a
  /// left/right bias (docs/physics.md).
  double warmstarting_factor{1.0};
  double gravity_mps2{9.81};  ///< magnitude of gravity along -z
  /// The robots' Bullet body: the multibody (reference) or the planar rigid body (the fast
  /// profile; needs ground.contact_model = creep). docs/physics.md, "Physics profiles".
  robots::BodyModel body_model{robots::BodyModel::Multibody};
};

/// Default ground-friction-patch lift: the patch top is this far above the ground plane (m).
inline constexpr double kFrictionPatchLift_m = 1e-4;
/// Friction factor of walls and obstacle bodies (multiplied by the chassis factor).
inline constexpr double kObstacleFriction = 1.0;

/// A static body of the world that robots can hit: a scenario obstacle or an arena wall.
struct StaticBody {
  std::string name;                   ///< obstacle name, or "wall_x_min" / "wall_x_max" / ...
  worlds::ObstacleGeometry geometry;  ///< Box for walls
  bool is_wall{false};
  std::ptrdiff_t config_index{-1};  ///< index into PhysicsWorldSettings::obstacles; -1 for walls
};

enum class PairKind { None, RobotRobot, RobotObstacle };

/// A contact of the last step between two robots (robot_a < robot_b) or between a robot and a
/// static body (walls included): a contact manifold with at least one point that penetrates
/// (Bullet distance < 0) or that carried a normal impulse in the step. The second case matters:
/// in a sustained push the solver holds the bodies ~1e-8 m apart while transmitting the push, so
/// the penetration test alone drops the contact after the first few dozen steps. Use
/// `penetrating_points > 0` for the strict penetration criterion. Robot-ground and
/// caster-ground contacts (friction patches included) are never events.
struct ContactEvent {
  PairKind kind{PairKind::None};
  std::size_t robot_a{0};
  std::size_t robot_b{0};         ///< RobotRobot only
  std::size_t static_body{0};     ///< RobotObstacle only: index into static_bodies()
  std::string obstacle_name;      ///< RobotObstacle only
  int penetrating_points{0};      ///< manifold points with distance < 0
  double max_penetration_m{0.0};  ///< deepest point (positive; 0 if none penetrates)
  int loaded_points{0};           ///< manifold points that carried a normal impulse
  double normal_impulse_Ns{0.0};  ///< total normal impulse of the step (divide by dt: force)
};

/// The closest pair of physical bodies (chassis circles against each other and against static
/// bodies), computed analytically in 2D from the current poses. Negative: overlap.
struct BodyDistance {
  double distance_m{std::numeric_limits<double>::infinity()};
  PairKind kind{PairKind::None};  ///< None when there is no pair at all
  std::size_t robot_a{0};
  std::size_t robot_b{0};      ///< RobotRobot only
  std::size_t static_body{0};  ///< RobotObstacle only: index into static_bodies()
  std::string obstacle_name;   ///< RobotObstacle only
};

/// Signed 2D distances between chassis circles and shapes (worlds/obstacle_distance.hpp).
using worlds::circle_circle_distance;
using worlds::circle_obstacle_distance;

/// Checks a configuration without building anything; throws std::invalid_argument with a message
/// naming the robots / obstacles involved (dt <= 0, solver iterations < 1, bad body parameters,
/// bad obstacle or patch geometry, robots outside the arena, overlapping each other or an
/// obstacle body or a wall).
void validate_config(const PhysicsWorldSettings& config);

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const PhysicsWorldSettings& config);  ///< validates, then builds
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;
  PhysicsWorld(PhysicsWorld&&) = delete;
  PhysicsWorld& operator=(PhysicsWorld&&) = delete;

  [[nodiscard]] std::size_t robot_count() const { return robots_.size(); }
  /// Robot i (command_wheel_speeds, pose, state, wheels). Throws std::out_of_range.
  [[nodiscard]] robots::DiffDriveRobot& robot(std::size_t i);
  [[nodiscard]] const robots::DiffDriveRobot& robot(std::size_t i) const;
  [[nodiscard]] const std::string& robot_name(std::size_t i) const;

  /// Advances exactly one dt (one Bullet internal step, no interpolation or accumulation), then
  /// collects the contact events of that step.
  void step();
  /// Robot-robot and robot-obstacle contacts of the last step (see ContactEvent), one per pair,
  /// sorted by kind, then robot_a, then robot_b / static body.
  [[nodiscard]] const std::vector<ContactEvent>& contacts() const { return contacts_; }
  /// Closest chassis-chassis / chassis-static-body pair at the current poses.
  [[nodiscard]] BodyDistance min_body_distance() const;

  [[nodiscard]] double time_s() const { return time_s_; }
  [[nodiscard]] std::uint64_t step_count() const { return steps_; }
  [[nodiscard]] double dt_s() const { return dt_s_; }
  /// Changes dt for the following steps and recomputes every robot's motor impulse cap.
  void set_time_step(double dt_s);

  /// Schedules a push (kept in time order; pushes before the current time act at the next step).
  /// Throws std::invalid_argument on a bad robot index or a non-finite time or impulse.
  void schedule_push(const ChassisPush& push);
  /// The pushes applied since the last call, with t_s = the start of the step that applied them.
  [[nodiscard]] std::vector<ChassisPush> take_applied_pushes();
  [[nodiscard]] int solver_iterations() const;

  /// Obstacle bodies (config order, Kind::None skipped) followed by the walls.
  [[nodiscard]] const std::vector<StaticBody>& static_bodies() const { return static_bodies_; }
  [[nodiscard]] const PhysicsWorldSettings& config() const { return config_; }

  /// Bullet access for diagnostics and tests.
  [[nodiscard]] btMultiBodyDynamicsWorld& bullet_world() { return *world_; }
  [[nodiscard]] const btMultiBodyDynamicsWorld& bullet_world() const { return *world_; }

 private:
  void build_bodies();
  void teardown() noexcept;
  void add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& transform, double friction, int group,
                  int mask, int static_index);
  void collect_contacts();

  PhysicsWorldSettings config_;
  double dt_s_;
  double time_s_{0.0};
  std::uint64_t steps_{0};

  // Declaration order = construction order; destruction runs backwards, so robots and static
  // bodies leave the world before it is destroyed.
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btRigidBody>> static_objects_;
  std::vector<std::unique_ptr<robots::DiffDriveRobot>> robots_;

  void update_planar_loads();
  [[nodiscard]] double surface_friction_at(double x_m, double y_m) const;

  std::unordered_map<const btCollisionObject*, std::size_t> robot_index_;  ///< every collider
  std::vector<StaticBody> static_bodies_;
  std::vector<ContactEvent> contacts_;
  std::vector<ChassisPush> pushes_;  ///< scheduled, in time order
  std::size_t next_push_{0};
  std::vector<ChassisPush> applied_pushes_;
};

}  // namespace hybridnav::robots
