#include "robots/physics_world.hpp"

#include "common/number_text.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace hybridnav::robots {
namespace {

using worlds::ObstacleGeometry;
using Kind = worlds::ObstacleGeometry::Kind;

// Bullet clamps combined friction to this value (btManifoldResult.cpp, MAX_FRICTION).
constexpr double kBulletMaxFriction = 10.0;
// Thickness of the friction-patch boxes (their top is kFrictionPatchLift_m above the ground).
constexpr double kPatchThickness_m = 0.01;
// Vertices per ring of the ellipse convex hull.
constexpr int kEllipseHullSegments = 64;
// Largest convex collision margin used for static shapes (m).
constexpr double kMaxMargin_m = 0.001;
// User-index tags of the world's static collision objects.
constexpr int kTagGround = 1;
constexpr int kTagStatic = 2;

// Numbers in messages: the shortest text that reads back exactly.
std::string num(double v) { return common::shortest_text(v); }

std::string robot_label(const PhysicsWorldSettings& config, std::size_t i) {
  const std::string& name = config.robots[i].name;
  std::string label = "robot " + std::to_string(i + 1);
  if (!name.empty() && name != label) label += " ('" + name + "')";
  return label;
}

std::string obstacle_label(const std::string& name, std::size_t i) {
  return name.empty() ? "obstacle " + std::to_string(i + 1) : "obstacle '" + name + "'";
}

bool is_physical(const ObstacleGeometry& g) { return g.kind != Kind::None; }

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

void validate_obstacle(const NamedObstacle& o, std::size_t i) {
  const auto& g = o.geometry;
  const std::string who = obstacle_label(o.name, i);
  if (!is_physical(g)) return;
  require(std::isfinite(g.center_x_m) && std::isfinite(g.center_y_m) && std::isfinite(g.yaw_rad),
          who + ": centre and yaw must be finite");
  require(finite_positive(g.height_m), who + ": height_m = " + num(g.height_m) + " must be positive");
  switch (g.kind) {
    case Kind::Box:
      require(finite_positive(g.size_x_m) && finite_positive(g.size_y_m),
              who + ": box size (" + num(g.size_x_m) + " x " + num(g.size_y_m) + ") must be positive");
      break;
    case Kind::Disc:
      require(finite_positive(g.radius_m), who + ": disc radius_m = " + num(g.radius_m) + " must be positive");
      break;
    case Kind::Ellipse:
      require(finite_positive(g.radius_x_m) && finite_positive(g.radius_y_m),
              who + ": ellipse semi-axes (" + num(g.radius_x_m) + ", " + num(g.radius_y_m) + ") must be positive");
      break;
    case Kind::None:
      break;
  }
}

ObstacleGeometry wall_box(double cx, double cy, double sx, double sy, double h) {
  ObstacleGeometry g;
  g.kind = Kind::Box;
  g.center_x_m = cx;
  g.center_y_m = cy;
  g.size_x_m = sx;
  g.size_y_m = sy;
  g.height_m = h;
  return g;
}

// The four walls: static boxes whose inner faces lie on the arena bounds. The x walls span the
// full outer height of the arena, so the corners are closed.
std::vector<StaticBody> make_walls(const worlds::Arena& a) {
  const double t = a.wall_thickness_m;
  const double h = a.wall_height_m;
  const double w = a.x_max_m - a.x_min_m;
  const double l = a.y_max_m - a.y_min_m;
  const double cx = 0.5 * (a.x_min_m + a.x_max_m);
  const double cy = 0.5 * (a.y_min_m + a.y_max_m);
  std::vector<StaticBody> walls;
  walls.push_back({"wall_x_min", wall_box(a.x_min_m - 0.5 * t, cy, t, l + 2.0 * t, h), true, -1});
  walls.push_back({"wall_x_max", wall_box(a.x_max_m + 0.5 * t, cy, t, l + 2.0 * t, h), true, -1});
  walls.push_back({"wall_y_min", wall_box(cx, a.y_min_m - 0.5 * t, w, t, h), true, -1});
  walls.push_back({"wall_y_max", wall_box(cx, a.y_max_m + 0.5 * t, w, t, h), true, -1});
  return walls;
}

double safe_margin(double smallest_half_extent) { return std::min(kMaxMargin_m, 0.1 * smallest_half_extent); }

std::unique_ptr<btCollisionShape> make_obstacle_shape(const ObstacleGeometry& g) {
  const double hz = 0.5 * g.height_m;
  switch (g.kind) {
    case Kind::Box: {
      const btVector3 half(0.5 * g.size_x_m, 0.5 * g.size_y_m, hz);
      auto shape = std::make_unique<btBoxShape>(half);
      shape->setMargin(safe_margin(std::min({half.x(), half.y(), half.z()})));
      return shape;
    }
    case Kind::Disc: {
      auto shape = std::make_unique<btCylinderShapeZ>(btVector3(g.radius_m, g.radius_m, hz));
      shape->setMargin(safe_margin(std::min(g.radius_m, hz)));
      return shape;
    }
    case Kind::Ellipse: {
      // Convex hull of an extruded polygon inscribed in the ellipse shrunk by the margin; the
      // hull margin (added outside by Bullet) brings the surface back to the nominal ellipse.
      const double m = safe_margin(std::min({g.radius_x_m, g.radius_y_m, hz}));
      auto shape = std::make_unique<btConvexHullShape>();
      for (int k = 0; k < kEllipseHullSegments; ++k) {
        const double a = 2.0 * std::numbers::pi * k / kEllipseHullSegments;
        const double x = (g.radius_x_m - m) * std::cos(a);
        const double y = (g.radius_y_m - m) * std::sin(a);
        shape->addPoint(btVector3(x, y, hz - m), false);
        shape->addPoint(btVector3(x, y, -(hz - m)), false);
      }
      shape->recalcLocalAabb();
      shape->setMargin(m);
      return shape;
    }
    case Kind::None:
      break;
  }
  return nullptr;
}

btTransform obstacle_transform(const ObstacleGeometry& g) {
  return btTransform(btQuaternion(btVector3(0, 0, 1), g.yaw_rad),
                     btVector3(g.center_x_m, g.center_y_m, 0.5 * g.height_m));
}

}  // namespace

void validate_config(const PhysicsWorldSettings& c) {
  require(std::isfinite(c.dt_s) && c.dt_s > 0.0, "physics dt_s = " + num(c.dt_s) + " s: must be positive");
  require(c.body_model == robots::BodyModel::Multibody || c.ground.contact_model == worlds::WheelContactModel::Creep,
          "the rigid and planar robot bodies need ground.contact_model = creep (their wheels "
          "have no Bullet friction)");
  require(c.solver_iterations >= 1,
          "physics solver_iterations = " + std::to_string(c.solver_iterations) + ": must be >= 1");
  require(std::isfinite(c.warmstarting_factor) && c.warmstarting_factor >= 0.0 && c.warmstarting_factor <= 1.0,
          "physics warmstarting_factor = " + num(c.warmstarting_factor) + ": must be in [0, 1]");
  require(c.calibrations.empty() || c.calibrations.size() == c.robots.size(),
          "physics calibrations: " + std::to_string(c.calibrations.size()) + " given for " +
              std::to_string(c.robots.size()) + " robots (give none or one each)");
  require(std::isfinite(c.gravity_mps2) && c.gravity_mps2 >= 0.0,
          "gravity_mps2 = " + num(c.gravity_mps2) + ": must be finite and non-negative");

  const auto& a = c.arena;
  require(std::isfinite(a.x_min_m) && std::isfinite(a.x_max_m) && a.x_min_m < a.x_max_m,
          "arena x bounds [" + num(a.x_min_m) + ", " + num(a.x_max_m) + "] are empty");
  require(std::isfinite(a.y_min_m) && std::isfinite(a.y_max_m) && a.y_min_m < a.y_max_m,
          "arena y bounds [" + num(a.y_min_m) + ", " + num(a.y_max_m) + "] are empty");
  if (a.walls) {
    require(finite_positive(a.wall_height_m), "arena wall_height_m = " + num(a.wall_height_m) + ": must be positive");
    require(finite_positive(a.wall_thickness_m),
            "arena wall_thickness_m = " + num(a.wall_thickness_m) + ": must be positive");
  }

  const auto friction_ok = [](double mu) { return std::isfinite(mu) && mu >= 0.0 && mu <= kBulletMaxFriction; };
  if (c.ground.contact_model == worlds::WheelContactModel::Creep) {
    require(finite_positive(c.ground.slip_stiffness_N_per_mps),
            "ground slip_stiffness_N_per_mps = " + num(c.ground.slip_stiffness_N_per_mps) + ": must be positive");
  }
  require(friction_ok(c.ground.wheel_friction),
          "ground wheel_friction = " + num(c.ground.wheel_friction) + ": must be in [0, 10]");
  for (std::size_t i = 0; i < c.ground.patches.size(); ++i) {
    const auto& p = c.ground.patches[i];
    const std::string who = "friction patch " + std::to_string(i + 1);
    require(std::isfinite(p.x_min_m) && std::isfinite(p.x_max_m) && p.x_min_m < p.x_max_m && std::isfinite(p.y_min_m) &&
                std::isfinite(p.y_max_m) && p.y_min_m < p.y_max_m,
            who + ": empty rectangle [" + num(p.x_min_m) + ", " + num(p.x_max_m) + "] x [" + num(p.y_min_m) + ", " +
                num(p.y_max_m) + "]");
    require(friction_ok(p.wheel_friction),
            who + ": wheel_friction = " + num(p.wheel_friction) + ": must be in [0, 10]");
    for (std::size_t j = 0; j < i; ++j) {
      const auto& q = c.ground.patches[j];
      const bool overlap =
          p.x_min_m < q.x_max_m && q.x_min_m < p.x_max_m && p.y_min_m < q.y_max_m && q.y_min_m < p.y_max_m;
      require(!overlap, who + " overlaps friction patch " + std::to_string(j + 1) +
                            " (the wheel friction there would be ambiguous)");
    }
  }

  for (std::size_t i = 0; i < c.obstacles.size(); ++i) validate_obstacle(c.obstacles[i], i);

  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    const auto& r = c.robots[i];
    const std::string who = robot_label(c, i);
    try {
      robots::validate_body_params(r.body);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(who + ": " + e.what());
    }
    if (i < c.calibrations.size()) {
      const auto& k = c.calibrations[i];
      for (double scale : {k.left_wheel_radius_scale, k.right_wheel_radius_scale, k.axle_length_scale}) {
        require(finite_positive(scale),
                who + ": calibration factor " + num(scale) + " must be positive (a wheel radius or axle length)");
      }
    }
    const auto& p = r.axle_pose;
    require(std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_rad), who + ": pose is not finite");
    const double R = r.body.chassis_radius_m;
    require(p.x_m - R >= a.x_min_m && p.x_m + R <= a.x_max_m && p.y_m - R >= a.y_min_m && p.y_m + R <= a.y_max_m,
            who + ": its wheel axle at (" + num(p.x_m) + ", " + num(p.y_m) + ") with chassis radius " + num(R) +
                " m is not inside the arena [" + num(a.x_min_m) + ", " + num(a.x_max_m) + "] x [" + num(a.y_min_m) +
                ", " + num(a.y_max_m) + "]");
    for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
      const double d = circle_obstacle_distance(p.x_m, p.y_m, R, c.obstacles[k].geometry);
      require(!(d < 0.0), who + " overlaps " + obstacle_label(c.obstacles[k].name, k) + " by " + num(-d) + " m");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const auto& q = c.robots[j];
      const double d =
          circle_circle_distance(p.x_m, p.y_m, R, q.axle_pose.x_m, q.axle_pose.y_m, q.body.chassis_radius_m);
      require(!(d < 0.0), robot_label(c, j) + " and " + who + " overlap by " + num(-d) + " m");
    }
  }
}

PhysicsWorld::PhysicsWorld(const PhysicsWorldSettings& config) : config_(config), dt_s_(config.dt_s) {
  validate_config(config_);

  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      collision_config_.get());
  world_->setGravity(btVector3(0.0, 0.0, -config_.gravity_mps2));
  auto& info = world_->getSolverInfo();
  info.m_numIterations = config_.solver_iterations;
  // Two friction directions per contact, solved against the implicit friction cone (isotropic
  // Coulomb); the multibody world enables it already, keep it explicit. No randomised
  // constraint order: deterministic.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (config_.ground.contact_model == worlds::WheelContactModel::Creep) {
    // Under creep the wheel and caster contacts are frictionless: their friction rows carry
    // nothing, yet with two directions Bullet projects each of them onto the (zero) friction
    // cone every iteration (atan2, sincos), about a third of the step. One friction row per
    // contact, along the sliding velocity, keeps chassis-wall and chassis-chassis friction
    // Coulomb while sliding.
    info.m_solverMode &= ~SOLVER_USE_2_FRICTION_DIRECTIONS;
  }
  info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  if (config_.warmstarting_factor > 0.0) {
    info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    info.m_articulatedWarmstartingFactor = config_.warmstarting_factor;
    if (config_.body_model != robots::BodyModel::Multibody) {
      info.m_warmstartingFactor = config_.warmstarting_factor;  // rigid-body contacts
    }
  } else {
    info.m_solverMode &= ~SOLVER_USE_ARTICULATED_WARMSTARTING;
  }

  try {
    build_bodies();
  } catch (...) {
    teardown();
    throw;
  }
}

void PhysicsWorld::build_bodies() {
  namespace cg = robots::collision_group;
  // Ground plane z = 0. Wheel colliders have friction 1.0, so the product Bullet forms equals
  // the configured wheel-ground coefficient.
  // The rigid robot body's wheels, caster and chassis share one friction factor: its ground
  // contacts are made frictionless by the ground's factor 0 (the traction is the creep force).
  const bool rigid = config_.body_model == robots::BodyModel::Rigid;
  add_static(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0), btTransform::getIdentity(),
             rigid ? 0.0 : config_.ground.wheel_friction, cg::kGround, cg::kGroundMask, -1);
  // Friction patches: thin static boxes whose top is kFrictionPatchLift_m above the plane, so a
  // wheel on a patch rests on the patch (the plane contact stays separated and carries no load).
  for (const auto& p : config_.ground.patches) {
    const btVector3 half(0.5 * (p.x_max_m - p.x_min_m), 0.5 * (p.y_max_m - p.y_min_m), 0.5 * kPatchThickness_m);
    auto shape = std::make_unique<btBoxShape>(half);
    shape->setMargin(safe_margin(std::min({half.x(), half.y(), half.z()})));
    const btTransform tf(
        btQuaternion::getIdentity(),
        btVector3(0.5 * (p.x_min_m + p.x_max_m), 0.5 * (p.y_min_m + p.y_max_m), kFrictionPatchLift_m - half.z()));
    add_static(std::move(shape), tf, rigid ? 0.0 : p.wheel_friction, cg::kGround, cg::kGroundMask, -1);
  }

  for (std::size_t i = 0; i < config_.obstacles.size(); ++i) {
    const auto& o = config_.obstacles[i];
    if (!is_physical(o.geometry)) continue;
    static_bodies_.push_back({o.name, o.geometry, false, static_cast<std::ptrdiff_t>(i)});
  }
  if (config_.arena.walls) {
    for (auto& w : make_walls(config_.arena)) static_bodies_.push_back(std::move(w));
  }
  for (std::size_t k = 0; k < static_bodies_.size(); ++k) {
    const auto& g = static_bodies_[k].geometry;
    add_static(make_obstacle_shape(g), obstacle_transform(g), kObstacleFriction, cg::kObstacle, cg::kObstacleMask,
               static_cast<int>(k));
  }

  robots_.reserve(config_.robots.size());
  const robots::WheelTraction traction{config_.ground.contact_model, config_.ground.slip_stiffness_N_per_mps};
  for (std::size_t i = 0; i < config_.robots.size(); ++i) {
    const auto& r = config_.robots[i];
    const robots::BodyCalibration actual =
        config_.calibrations.empty() ? robots::BodyCalibration{} : config_.calibrations[i];
    robots_.push_back(std::make_unique<robots::DiffDriveRobot>(*world_, r.body, r.axle_pose, dt_s_, traction, actual,
                                                               config_.body_model));
    auto& robot = *robots_.back();
    const std::size_t index = robots_.size() - 1;
    robot_index_.emplace(&robot.chassis_collider(), index);
    if (robot.body_model() == robots::BodyModel::Multibody) {
      const btMultiBody& body = robot.multibody();
      for (int link = 0; link < body.getNumLinks(); ++link) {
        if (body.getLinkCollider(link) != nullptr) robot_index_.emplace(body.getLinkCollider(link), index);
      }
    }
    // The first step has no measured wheel loads yet: start from the statics and the friction
    // of the surface under each wheel.
    for (int w = 0; w < 2; ++w) {
      const btVector3 contact = robot.wheel_contact_point(w);
      robot.add_ground_contact(w, robot.static_wheel_load_N(config_.gravity_mps2),
                               surface_friction_at(contact.x(), contact.y()));
    }
  }
}

double PhysicsWorld::surface_friction_at(double x_m, double y_m) const {
  double mu = config_.ground.wheel_friction;
  for (const auto& p : config_.ground.patches) {
    if (x_m >= p.x_min_m && x_m <= p.x_max_m && y_m >= p.y_min_m && y_m <= p.y_max_m) {
      mu = p.wheel_friction;
    }
  }
  return mu;
}

void PhysicsWorld::update_planar_loads() {
  // Planar robots have no Bullet ground contact: each wheel's load is the quasi-static support
  // load under this step's traction, on the surface under its contact point.
  for (auto& r : robots_) {
    if (r->body_model() != robots::BodyModel::Planar) continue;
    const std::array<double, 2> loads = r->quasi_static_wheel_loads_N(config_.gravity_mps2);
    for (int w = 0; w < 2; ++w) {
      const btVector3 contact = r->wheel_contact_point(w);
      r->add_ground_contact(w, loads[static_cast<std::size_t>(w)], surface_friction_at(contact.x(), contact.y()));
    }
  }
}

PhysicsWorld::~PhysicsWorld() { teardown(); }

void PhysicsWorld::teardown() noexcept {
  robots_.clear();  // each robot removes its parts from the world
  if (world_) {
    for (auto& object : static_objects_) world_->removeRigidBody(object.get());
  }
  static_objects_.clear();
}

void PhysicsWorld::add_static(std::unique_ptr<btCollisionShape> shape, const btTransform& transform, double friction,
                              int group, int mask, int static_index) {
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape.get(), btVector3(0, 0, 0));
  info.m_startWorldTransform = transform;
  info.m_friction = friction;
  info.m_restitution = 0.0;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = 0.0;
  auto body = std::make_unique<btRigidBody>(info);
  body->setUserIndex(static_index < 0 ? kTagGround : kTagStatic);
  body->setUserIndex2(static_index);
  shapes_.push_back(std::move(shape));
  static_objects_.push_back(std::move(body));
  world_->addRigidBody(static_objects_.back().get(), group, mask);
}

robots::DiffDriveRobot& PhysicsWorld::robot(std::size_t i) {
  if (i >= robots_.size()) throw std::out_of_range("robot index " + std::to_string(i) + " out of range");
  return *robots_[i];
}

const robots::DiffDriveRobot& PhysicsWorld::robot(std::size_t i) const {
  if (i >= robots_.size()) throw std::out_of_range("robot index " + std::to_string(i) + " out of range");
  return *robots_[i];
}

const std::string& PhysicsWorld::robot_name(std::size_t i) const {
  if (i >= robots_.size()) throw std::out_of_range("robot index " + std::to_string(i) + " out of range");
  return config_.robots[i].name;
}

int PhysicsWorld::solver_iterations() const { return world_->getSolverInfo().m_numIterations; }

void PhysicsWorld::set_time_step(double dt_s) {
  require(std::isfinite(dt_s) && dt_s > 0.0, "physics dt_s = " + num(dt_s) + " s: must be positive");
  dt_s_ = dt_s;
  for (auto& r : robots_) r->set_time_step(dt_s_);
}

void PhysicsWorld::schedule_push(const ChassisPush& push) {
  require(push.robot < robots_.size(), "push: robot index " + std::to_string(push.robot) + " out of range");
  require(std::isfinite(push.t_s) && std::isfinite(push.impulse_x_Ns) && std::isfinite(push.impulse_y_Ns),
          "push: time and impulse must be finite");
  // Insert after every push with t <= push.t (stable: equal times keep scheduling order).
  const auto at = std::upper_bound(pushes_.begin() + static_cast<std::ptrdiff_t>(next_push_), pushes_.end(), push.t_s,
                                   [](double t, const ChassisPush& p) { return t < p.t_s; });
  pushes_.insert(at, push);
}

std::vector<ChassisPush> PhysicsWorld::take_applied_pushes() {
  std::vector<ChassisPush> out;
  out.swap(applied_pushes_);
  return out;
}

void PhysicsWorld::step() {
  // Creep traction from the slip at the start of the step and the loads of the last step.
  for (auto& r : robots_) {
    r->advance_wheels();  // planar bodies: the motors
    r->apply_creep_traction();
  }
  // Pushes due in this step: the impulse as a force over one step.
  while (next_push_ < pushes_.size() && pushes_[next_push_].t_s < time_s_ + 0.5 * dt_s_) {
    ChassisPush p = pushes_[next_push_++];
    robots_[p.robot]->add_chassis_force(p.impulse_x_Ns / dt_s_, p.impulse_y_Ns / dt_s_, true);
    p.t_s = time_s_;
    applied_pushes_.push_back(p);
  }
  // maxSubSteps = 0: Bullet's variable-step mode, which runs exactly one internal step of dt
  // (no accumulator, no motion-state interpolation).
  world_->stepSimulation(dt_s_, 0, dt_s_);
  time_s_ += dt_s_;
  ++steps_;
  collect_contacts();
}

void PhysicsWorld::collect_contacts() {
  contacts_.clear();
  struct Ref {
    bool robot{false};
    bool chassis{false};
    std::size_t index{0};
    bool valid{false};
  };
  const auto classify = [this](const btCollisionObject* o) {
    Ref ref;
    if (const auto it = robot_index_.find(o); it != robot_index_.end()) {
      ref.robot = true;
      ref.chassis = robots_[it->second]->is_chassis(o);
      ref.index = it->second;
      ref.valid = true;
    } else if (o->getUserIndex() == kTagStatic) {
      ref.index = static_cast<std::size_t>(o->getUserIndex2());
      ref.valid = true;
    }
    return ref;  // ground and patches: not valid (not events)
  };

  std::map<std::tuple<int, std::size_t, std::size_t>, ContactEvent> events;
  for (auto& r : robots_) r->clear_ground_contacts();
  btDispatcher* dispatcher = world_->getDispatcher();
  const int n = dispatcher->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    // Wheel on the ground or a patch: the wheel's load and the surface's friction.
    if (manifold->getNumContacts() > 0) {
      const btCollisionObject* o0 = manifold->getBody0();
      const btCollisionObject* o1 = manifold->getBody1();
      const bool ground0 = o0->getUserIndex() == kTagGround;
      const bool ground1 = o1->getUserIndex() == kTagGround;
      if (ground0 != ground1) {
        const btCollisionObject* ground = ground0 ? o0 : o1;
        const btCollisionObject* other = ground0 ? o1 : o0;
        const auto it = robot_index_.find(other);
        if (it != robot_index_.end() && robots_[it->second]->body_model() == robots::BodyModel::Rigid) {
          // One body for the whole robot: each point's compound child tells the wheel (caster
          // and chassis points carry no traction). Bullet's ground friction is 0 for this body
          // (the wheels, the caster and the chassis slide freely on it); mu comes by position.
          auto& robot = *robots_[it->second];
          for (int k = 0; k < manifold->getNumContacts(); ++k) {
            const btManifoldPoint& cp = manifold->getContactPoint(k);
            const int wheel = robot.wheel_of(other, ground0 ? cp.m_index1 : cp.m_index0);
            if (wheel < 0) continue;
            const btVector3& at = ground0 ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
            robot.add_ground_contact(wheel, std::max(0.0, cp.getAppliedImpulse()) / dt_s_,
                                     surface_friction_at(at.x(), at.y()));
          }
          continue;
        }
        const int wheel = it == robot_index_.end() ? -1 : robots_[it->second]->wheel_of(other);
        if (wheel >= 0) {
          double impulse = 0.0;
          for (int k = 0; k < manifold->getNumContacts(); ++k) {
            impulse += std::max(0.0, manifold->getContactPoint(k).getAppliedImpulse());
          }
          robots_[it->second]->add_ground_contact(wheel, impulse / dt_s_, ground->getFriction());
          continue;
        }
      }
    }
    int points = 0;
    int loaded = 0;
    double deepest = 0.0;
    double impulse = 0.0;
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& cp = manifold->getContactPoint(k);
      const double d = cp.getDistance();
      if (d < 0.0) {
        ++points;
        deepest = std::max(deepest, -d);
      }
      if (cp.getAppliedImpulse() > 0.0) {
        ++loaded;
        impulse += cp.getAppliedImpulse();
      }
    }
    if (points == 0 && loaded == 0) continue;
    const Ref a = classify(manifold->getBody0());
    const Ref b = classify(manifold->getBody1());
    if (!a.valid || !b.valid || (!a.robot && !b.robot)) continue;
    ContactEvent e;
    std::tuple<int, std::size_t, std::size_t> key;
    if (a.robot && b.robot) {
      if (a.index == b.index) continue;
      e.kind = PairKind::RobotRobot;
      e.robot_a = std::min(a.index, b.index);
      e.robot_b = std::max(a.index, b.index);
      key = {0, e.robot_a, e.robot_b};
    } else {
      const Ref& r = a.robot ? a : b;
      const Ref& s = a.robot ? b : a;
      e.kind = PairKind::RobotObstacle;
      e.robot_a = r.index;
      e.static_body = s.index;
      e.obstacle_name = static_bodies_[s.index].name;
      key = {1, e.robot_a, e.static_body};
    }
    auto [it, inserted] = events.try_emplace(key, e);
    it->second.penetrating_points += points;
    it->second.max_penetration_m = std::max(it->second.max_penetration_m, deepest);
    it->second.loaded_points += loaded;
    it->second.normal_impulse_Ns += impulse;
  }
  update_planar_loads();
  contacts_.reserve(events.size());
  for (auto& [key, e] : events) contacts_.push_back(std::move(e));
}

BodyDistance PhysicsWorld::min_body_distance() const {
  BodyDistance best;
  std::vector<worlds::Pose2> poses;
  poses.reserve(robots_.size());
  for (const auto& r : robots_) poses.push_back(r->pose());
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const double ri = robots_[i]->params().chassis_radius_m;
    for (std::size_t j = i + 1; j < robots_.size(); ++j) {
      const double rj = robots_[j]->params().chassis_radius_m;
      // Cheap rejection on the squared centre distance (with a margin for rounding), so the
      // O(N^2) loop evaluates the exact distance only for pairs that may beat the best one.
      const double dx = poses[i].x_m - poses[j].x_m;
      const double dy = poses[i].y_m - poses[j].y_m;
      const double reach = best.distance_m + ri + rj;
      if (std::isfinite(reach) && reach > 0.0 && dx * dx + dy * dy > 1.000001 * reach * reach) {
        continue;
      }
      const double d = circle_circle_distance(poses[i].x_m, poses[i].y_m, ri, poses[j].x_m, poses[j].y_m, rj);
      if (d < best.distance_m) {
        best = BodyDistance{d, PairKind::RobotRobot, i, j, 0, {}};
      }
    }
    for (std::size_t k = 0; k < static_bodies_.size(); ++k) {
      const double d = circle_obstacle_distance(poses[i].x_m, poses[i].y_m, ri, static_bodies_[k].geometry);
      if (d < best.distance_m) {
        best = BodyDistance{d, PairKind::RobotObstacle, i, 0, k, static_bodies_[k].name};
      }
    }
  }
  return best;
}

}  // namespace hybridnav::robots
