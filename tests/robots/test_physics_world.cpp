// Tests of the physics world: contacts, analytic body distances, validation, determinism and
// the fixed step.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "robots/physics_world.hpp"
#include "tests/robots/physics_test_helpers.hpp"
#include "worlds/scenario.hpp"

using hybridnav::robots::BodyDistance;
using hybridnav::robots::BodyModel;
using hybridnav::robots::ContactEvent;
using hybridnav::robots::PairKind;
using hybridnav::robots::PhysicsWorld;
using hybridnav::robots::PhysicsWorldSettings;
using hybridnav::worlds::circle_obstacle_distance;
using hybridnav::worlds::ObstacleGeometry;
using hybridnav::worlds::Pose2;
using hybridnav::worlds::RobotBodySettings;
namespace test = hybridnav::test;
using Kind = ObstacleGeometry::Kind;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.055;  // default chassis radius

ObstacleGeometry box(double cx, double cy, double sx, double sy, double yaw = 0.0) {
  ObstacleGeometry g;
  g.kind = Kind::Box;
  g.center_x_m = cx;
  g.center_y_m = cy;
  g.size_x_m = sx;
  g.size_y_m = sy;
  g.yaw_rad = yaw;
  return g;
}

ObstacleGeometry disc(double cx, double cy, double r) {
  ObstacleGeometry g;
  g.kind = Kind::Disc;
  g.center_x_m = cx;
  g.center_y_m = cy;
  g.radius_m = r;
  return g;
}

ObstacleGeometry ellipse(double cx, double cy, double rx, double ry, double yaw = 0.0) {
  ObstacleGeometry g;
  g.kind = Kind::Ellipse;
  g.center_x_m = cx;
  g.center_y_m = cy;
  g.radius_x_m = rx;
  g.radius_y_m = ry;
  g.yaw_rad = yaw;
  return g;
}

hybridnav::robots::PhysicsWorldSettings arena_config() {
  hybridnav::robots::PhysicsWorldSettings c;  // default Robotarium arena 3.2 m x 2 m with walls
  return c;
}

// The same arena with the given robot body; the rigid body at the fast profile's step and
// iterations (the configuration it is used in).
hybridnav::robots::PhysicsWorldSettings arena_config(BodyModel body) {
  hybridnav::robots::PhysicsWorldSettings c;
  c.body_model = body;
  if (body == BodyModel::Rigid) {
    c.dt_s = 0.033 / hybridnav::worlds::kFastSubsteps;
    c.solver_iterations = hybridnav::worlds::kFastSolverIterations;
  }
  return c;
}

// Drives every robot straight at `wheel_radps` until the first step with a contact event (or
// `max_s`); returns that step's events.
std::vector<hybridnav::robots::ContactEvent> drive_until_contact(hybridnav::robots::PhysicsWorld& world,
                                                                 double wheel_radps, double max_s) {
  for (std::size_t i = 0; i < world.robot_count(); ++i) {
    world.robot(i).command_wheel_speeds(wheel_radps, wheel_radps);
  }
  while (world.time_s() < max_s) {
    world.step();
    if (!world.contacts().empty()) return world.contacts();
  }
  return {};
}

std::string message_of(const hybridnav::robots::PhysicsWorldSettings& c) {
  try {
    hybridnav::robots::PhysicsWorld world(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("two robots driven into each other register robot-robot contacts", "[physics][contacts]") {
  auto c = arena_config(GENERATE(BodyModel::Multibody, BodyModel::Rigid));
  c.robots.push_back({"alice", {}, {-0.2, 0.0, 0.0}});
  c.robots.push_back({"bob", {}, {0.2, 0.0, kPi}});
  hybridnav::robots::PhysicsWorld world(c);
  const hybridnav::robots::BodyDistance d0 = world.min_body_distance();
  CHECK(d0.kind == hybridnav::robots::PairKind::RobotRobot);
  CHECK(d0.distance_m == Approx(0.4 - 2.0 * kR).margin(1e-12));

  // Closing speed 2 * 0.15 m/s over a gap of 0.29 m: contact after about 1 s.
  const auto events = drive_until_contact(world, 9.375, 3.0);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == hybridnav::robots::PairKind::RobotRobot);
  CHECK(events[0].robot_a == 0);
  CHECK(events[0].robot_b == 1);
  CHECK(events[0].loaded_points + events[0].penetrating_points >= 1);
  CHECK(world.time_s() == Approx(0.29 / 0.30).margin(0.05));
  // The analytic chassis distance agrees with Bullet's contact geometry at first contact.
  const hybridnav::robots::BodyDistance d = world.min_body_distance();
  CHECK(d.kind == hybridnav::robots::PairKind::RobotRobot);
  CHECK(d.distance_m == Approx(0.0).margin(2e-3));

  // Pushing against each other is a contact in every step (penetrating at first, then held
  // touching by the solver while it transmits the push) and never lets one robot pass through
  // the other.
  int penetrating_steps = 0;
  for (int k = 0; k < 500; ++k) {
    world.step();
    REQUIRE(world.contacts().size() == 1);
    const hybridnav::robots::ContactEvent& e = world.contacts()[0];
    CHECK(e.kind == hybridnav::robots::PairKind::RobotRobot);
    CHECK(e.loaded_points >= 1);
    CHECK(e.normal_impulse_Ns > 0.0);
    if (e.penetrating_points > 0) ++penetrating_steps;
    REQUIRE(world.min_body_distance().distance_m > -2e-3);
  }
  CHECK(penetrating_steps > 0);
}

TEST_CASE("a robot driven into a wall registers a robot-obstacle contact with the wall", "[physics][contacts]") {
  auto c = arena_config(GENERATE(BodyModel::Multibody, BodyModel::Rigid));
  c.robots.push_back({"walker", {}, {1.3, 0.5, 0.0}});  // x_max = 1.6
  hybridnav::robots::PhysicsWorld world(c);
  REQUIRE(world.static_bodies().size() == 4);
  const auto events = drive_until_contact(world, 9.375, 4.0);
  REQUIRE(events.size() == 1);
  CHECK(events[0].kind == hybridnav::robots::PairKind::RobotObstacle);
  CHECK(events[0].robot_a == 0);
  CHECK(events[0].obstacle_name == "wall_x_max");
  const auto& wall = world.static_bodies().at(events[0].static_body);
  CHECK(wall.is_wall);
  CHECK(wall.config_index == -1);
  CHECK(world.robot(0).pose().x_m == Approx(1.6 - kR).margin(2e-3));
  CHECK(world.min_body_distance().obstacle_name == "wall_x_max");
}

TEST_CASE(
    "robots hitting box, disc and ellipse obstacles register contacts where the analytic "
    "distance reaches zero",
    "[physics][contacts]") {
  struct Case {
    const char* name;
    ObstacleGeometry geometry;
    Pose2 start;
  };
  const std::vector<Case> cases = {
      {"crate", box(0.5, 0.0, 0.2, 0.3, 0.3), {0.0, 0.0, 0.0}},
      {"pillar", disc(0.0, 0.6, 0.08), {0.0, 0.2, kPi / 2.0}},
      {"rock", ellipse(-0.6, -0.3, 0.15, 0.07, 0.5), {-0.1, -0.1, kPi + 0.3}},
  };
  const BodyModel body = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  for (const auto& k : cases) {
    INFO(k.name);
    auto c = arena_config(body);
    c.obstacles.push_back({"virtual", ObstacleGeometry{}});  // Kind::None: no body
    c.obstacles.push_back({k.name, k.geometry});
    c.robots.push_back({"r", {}, k.start});
    hybridnav::robots::PhysicsWorld world(c);
    REQUIRE(world.static_bodies().size() == 5);  // the obstacle and four walls
    CHECK(world.static_bodies()[0].config_index == 1);
    const auto events = drive_until_contact(world, 4.0, 8.0);  // 0.064 m/s
    REQUIRE(events.size() == 1);
    CHECK(events[0].kind == hybridnav::robots::PairKind::RobotObstacle);
    CHECK(events[0].obstacle_name == k.name);
    const hybridnav::robots::BodyDistance d = world.min_body_distance();
    CHECK(d.kind == hybridnav::robots::PairKind::RobotObstacle);
    CHECK(d.obstacle_name == k.name);
    CHECK(d.distance_m == Approx(0.0).margin(2e-3));
  }
}

TEST_CASE("driving on open ground produces no contact events", "[physics][contacts]") {
  auto c = arena_config(GENERATE(BodyModel::Multibody, BodyModel::Rigid));
  c.ground.patches.push_back({-0.5, 0.5, -0.5, 0.5, 0.3});
  c.robots.push_back({"a", {}, {-0.8, 0.0, 0.0}});
  hybridnav::robots::PhysicsWorld world(c);
  world.robot(0).command_wheel_speeds(9.0, 10.0);  // gentle left arc over the patch
  for (int k = 0; k < 1000; ++k) {
    world.step();
    REQUIRE(world.contacts().empty());
  }
}

TEST_CASE("analytic chassis distances match the geometry", "[physics][distance]") {
  // Circle-box: axis-aligned, face and corner regions.
  CHECK(circle_obstacle_distance(0.5, 0.0, kR, box(0.8, 0.0, 0.2, 0.4)) == Approx(0.8 - 0.1 - 0.5 - kR).margin(1e-12));
  CHECK(circle_obstacle_distance(0.0, 0.0, kR, box(0.4, 0.3, 0.2, 0.2)) ==
        Approx(std::hypot(0.3, 0.2) - kR).margin(1e-12));
  // A box rotated by 45 degrees presents its corner at half-diagonal distance.
  CHECK(circle_obstacle_distance(0.0, 0.0, kR, box(0.5, 0.0, 0.2, 0.2, kPi / 4.0)) ==
        Approx(0.5 - 0.1 * std::sqrt(2.0) - kR).margin(1e-12));
  // Inside a box: negative, depth to the nearest face.
  CHECK(circle_obstacle_distance(0.0, 0.05, kR, box(0.0, 0.0, 1.0, 0.4)) == Approx(-(0.15) - kR).margin(1e-12));
  // Disc.
  CHECK(circle_obstacle_distance(0.0, 0.0, kR, disc(0.3, 0.4, 0.1)) == Approx(0.5 - 0.1 - kR).margin(1e-12));
  // Ellipse on its axes.
  CHECK(circle_obstacle_distance(1.0, 0.0, kR, ellipse(0.0, 0.0, 0.3, 0.1)) == Approx(0.7 - kR).margin(1e-12));
  CHECK(circle_obstacle_distance(0.0, -1.0, kR, ellipse(0.0, 0.0, 0.3, 0.1)) == Approx(0.9 - kR).margin(1e-12));
  // Ellipse off-axis, rotated, inside and outside: against a dense boundary sampling.
  const ObstacleGeometry e = ellipse(0.2, -0.1, 0.3, 0.12, 0.7);
  for (const auto& [px, py] :
       std::vector<std::pair<double, double>>{{0.9, 0.4}, {-0.3, 0.2}, {0.25, -0.05}, {0.2, 0.3}, {0.41, 0.1}}) {
    double best = INFINITY;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * i / n;
      const double lx = 0.3 * std::cos(a);
      const double ly = 0.12 * std::sin(a);
      const double x = 0.2 + std::cos(0.7) * lx - std::sin(0.7) * ly;
      const double y = -0.1 + std::sin(0.7) * lx + std::cos(0.7) * ly;
      best = std::min(best, std::hypot(px - x, py - y));
    }
    const double dx = px - 0.2;
    const double dy = py + 0.1;
    const double lx = std::cos(0.7) * dx + std::sin(0.7) * dy;
    const double ly = -std::sin(0.7) * dx + std::cos(0.7) * dy;
    const bool inside = (lx / 0.3) * (lx / 0.3) + (ly / 0.12) * (ly / 0.12) < 1.0;
    INFO("point (" << px << ", " << py << ")");
    CHECK(circle_obstacle_distance(px, py, kR, e) == Approx((inside ? -best : best) - kR).margin(1e-6));
  }
  CHECK(std::isinf(circle_obstacle_distance(0.0, 0.0, kR, ObstacleGeometry{})));

  // World-level minimum over robot pairs and static bodies (walls at the arena bounds).
  auto c = arena_config();
  c.robots.push_back({"a", {}, {0.0, 0.0, 0.0}});
  c.robots.push_back({"b", {}, {0.5, 0.0, 1.0}});
  c.robots.push_back({"c", {}, {0.0, 0.93, 0.0}});  // 1.0 - 0.93 - 0.055 = 0.015 from the wall
  c.obstacles.push_back({"post", disc(-0.5, 0.0, 0.1)});
  hybridnav::robots::PhysicsWorld world(c);
  const hybridnav::robots::BodyDistance d = world.min_body_distance();
  CHECK(d.kind == hybridnav::robots::PairKind::RobotObstacle);
  CHECK(d.robot_a == 2);
  CHECK(d.obstacle_name == "wall_y_max");
  CHECK(d.distance_m == Approx(1.0 - 0.93 - kR).margin(1e-12));

  c.arena.walls = false;
  hybridnav::robots::PhysicsWorld no_walls(c);
  const hybridnav::robots::BodyDistance d2 = no_walls.min_body_distance();
  CHECK(d2.kind == hybridnav::robots::PairKind::RobotObstacle);
  CHECK(d2.obstacle_name == "post");
  CHECK(d2.distance_m == Approx(0.5 - 0.1 - kR).margin(1e-12));

  hybridnav::robots::PhysicsWorldSettings lonely = c;
  lonely.obstacles.clear();
  lonely.robots.resize(1);
  hybridnav::robots::PhysicsWorld alone(lonely);
  CHECK(alone.min_body_distance().kind == hybridnav::robots::PairKind::None);
  CHECK(std::isinf(alone.min_body_distance().distance_m));
}

TEST_CASE("bad configurations fail before stepping with clear messages", "[physics][validation]") {
  auto base = arena_config();
  base.robots.push_back({"alice", {}, {0.0, 0.0, 0.0}});
  base.robots.push_back({"bob", {}, {0.5, 0.0, 0.0}});
  REQUIRE(message_of(base).empty());

  SECTION("overlapping robots") {
    auto c = base;
    c.robots[1].axle_pose.x_m = 0.1;  // centres 0.1 m apart, diameters 0.11 m
    const std::string msg = message_of(c);
    CHECK(test::contains(msg, "alice"));
    CHECK(test::contains(msg, "bob"));
    CHECK(test::contains(msg, "overlap"));
  }
  SECTION("robot overlapping an obstacle body") {
    auto c = base;
    c.obstacles.push_back({"crate", box(0.5, 0.1, 0.2, 0.2)});
    const std::string msg = message_of(c);
    CHECK(test::contains(msg, "bob"));
    CHECK(test::contains(msg, "crate"));
    // An obstacle without a body (Kind::None) does not collide.
    auto v = base;
    v.obstacles.push_back({"virtual", ObstacleGeometry{}});
    CHECK(message_of(v).empty());
  }
  SECTION("robot outside the arena or through a wall") {
    auto c = base;
    c.robots[1].axle_pose = {1.58, 0.0, 0.0};  // chassis crosses x_max = 1.6
    std::string msg = message_of(c);
    CHECK(test::contains(msg, "bob"));
    CHECK(test::contains(msg, "arena"));
    c.robots[1].axle_pose = {0.0, -5.0, 0.0};
    msg = message_of(c);
    CHECK(test::contains(msg, "bob"));
    CHECK(test::contains(msg, "arena"));
  }
  SECTION("non-positive dt and solver iterations") {
    auto c = base;
    c.dt_s = 0.0;
    CHECK(test::contains(message_of(c), "dt_s"));
    c.dt_s = -0.001;
    CHECK(test::contains(message_of(c), "dt_s"));
    c = base;
    c.solver_iterations = 0;
    CHECK(test::contains(message_of(c), "solver_iterations"));
  }
  SECTION("non-positive masses and radii name the robot and the parameter") {
    auto c = base;
    c.robots[1].body.chassis_mass_kg = 0.0;
    std::string msg = message_of(c);
    CHECK(test::contains(msg, "bob"));
    CHECK(test::contains(msg, "chassis_mass_kg"));
    c = base;
    c.robots[0].body.wheel_radius_m = -0.016;
    msg = message_of(c);
    CHECK(test::contains(msg, "alice"));
    CHECK(test::contains(msg, "wheel_radius_m"));
    c = base;
    c.robots[0].body.wheel_mass_kg = 0.0;
    CHECK(test::contains(message_of(c), "wheel_mass_kg"));
    c = base;
    c.robots[0].body.chassis_radius_m = 0.0;
    CHECK(test::contains(message_of(c), "chassis_radius_m"));
  }
  SECTION("bad obstacles, friction and patches") {
    auto c = base;
    c.obstacles.push_back({"flat", box(1.0, 0.5, 0.0, 0.2)});
    CHECK(test::contains(message_of(c), "flat"));
    c = base;
    c.obstacles.push_back({"blob", ellipse(1.0, 0.5, 0.1, -0.1)});
    CHECK(test::contains(message_of(c), "blob"));
    c = base;
    c.ground.wheel_friction = -0.1;
    CHECK(test::contains(message_of(c), "wheel_friction"));
    c = base;
    c.ground.patches.push_back({0.0, 0.5, 0.0, 0.5, 0.1});
    c.ground.patches.push_back({0.4, 0.9, 0.4, 0.9, 0.2});
    CHECK(test::contains(message_of(c), "overlaps friction patch"));
  }
}

TEST_CASE("two worlds from the same config give bit-identical trajectories", "[physics][determinism]") {
  auto c = arena_config();
  c.body_model = GENERATE(BodyModel::Multibody, BodyModel::Rigid);
  c.ground.patches.push_back({-0.3, 0.3, -0.6, 0.6, 0.2});
  c.obstacles.push_back({"crate", box(0.6, 0.0, 0.2, 0.3, 0.4)});
  c.obstacles.push_back({"rock", ellipse(-0.7, 0.4, 0.15, 0.08, 0.2)});
  c.robots.push_back({"a", {}, {-0.25, 0.0, 0.0}});
  c.robots.push_back({"b", {}, {0.25, 0.0, kPi}});
  c.robots.push_back({"c", {}, {0.0, -0.5, kPi / 2.0}});
  hybridnav::robots::PhysicsWorld w1(c);
  hybridnav::robots::PhysicsWorld w2(c);
  std::size_t events = 0;
  for (int k = 0; k < 2000; ++k) {
    if (k % 50 == 0) {  // time-varying commands, identical for both worlds
      for (std::size_t i = 0; i < 3; ++i) {
        const double l = 7.0 + 6.0 * std::sin(0.37 * k + static_cast<double>(i));
        const double r = 7.0 + 6.0 * std::cos(0.23 * k + 2.0 * static_cast<double>(i));
        w1.robot(i).command_wheel_speeds(l, r);
        w2.robot(i).command_wheel_speeds(l, r);
      }
    }
    w1.step();
    w2.step();
    for (std::size_t i = 0; i < 3; ++i) {
      const auto s1 = w1.robot(i).state();
      const auto s2 = w2.robot(i).state();
      REQUIRE(std::memcmp(&s1.pose, &s2.pose, sizeof(s1.pose)) == 0);
      REQUIRE(s1.left.omega_radps == s2.left.omega_radps);
      REQUIRE(s1.right.ground_speed_mps == s2.right.ground_speed_mps);
    }
    REQUIRE(w1.contacts().size() == w2.contacts().size());
    for (std::size_t e = 0; e < w1.contacts().size(); ++e) {
      REQUIRE(w1.contacts()[e].robot_a == w2.contacts()[e].robot_a);
      REQUIRE(w1.contacts()[e].max_penetration_m == w2.contacts()[e].max_penetration_m);
    }
    events += w1.contacts().size();
  }
  CHECK(w1.time_s() == w2.time_s());
  CHECK(events > 0);  // the trajectories include collisions
}

TEST_CASE("step() advances the physics by exactly one dt, whatever dt is", "[physics]") {
  // In steady rolling at 10 rad/s (0.16 m/s) the robot moves v dt per step: Bullet runs one
  // internal step of dt per step() (not its fixed 1/60 s, nor several, nor none), also after
  // set_time_step, and time_s() is the physical time the robot has travelled for.
  const double v = 10.0 * 0.016;
  const auto rolling_world = [](double dt_s) {
    auto c = test::single_robot_config();
    c.dt_s = dt_s;
    auto world = std::make_unique<PhysicsWorld>(c);
    world->robot(0).command_wheel_speeds(10.0, 10.0);
    return world;
  };
  const auto world = rolling_world(0.001);
  auto& r = world->robot(0);
  for (int k = 0; k < 400; ++k) world->step();  // reach steady rolling
  for (const double dt : {0.001, 0.0025, 0.0005}) {
    CAPTURE(dt);
    world->set_time_step(dt);
    world->step();  // settle at the new step
    const double x0 = r.pose().x_m;
    const double t0 = world->time_s();
    world->step();
    CHECK(r.pose().x_m - x0 == Approx(v * dt).epsilon(2e-3));
    for (int k = 0; k < 99; ++k) world->step();
    CHECK(r.pose().x_m - x0 == Approx(v * 100 * dt).epsilon(2e-3));
    CHECK(r.pose().x_m - x0 == Approx(v * (world->time_s() - t0)).epsilon(2e-3));
  }
  // The same 0.4 s of physical time in 400 steps of 1 ms or 800 of 0.5 ms: the same distance
  // (start-up included), and twice as far as 200 steps of 1 ms.
  const auto distance_after = [&](double dt_s, int steps) {
    const auto w = rolling_world(dt_s);
    const double x0 = w->robot(0).pose().x_m;
    for (int k = 0; k < steps; ++k) w->step();
    return w->robot(0).pose().x_m - x0;
  };
  const double d_fine = distance_after(0.0005, 800);
  const double d_coarse = distance_after(0.001, 400);
  CHECK(d_coarse > 0.8 * v * 0.4);
  CHECK(d_fine == Approx(d_coarse).epsilon(0.02));
  CHECK(distance_after(0.001, 200) < 0.55 * d_coarse);
}
