#include "robots/range_rays.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>

#include <cmath>

namespace hybridnav::robots {

namespace {

// The closest hit among the static obstacle bodies (walls, obstacles, segments).
struct StaticRayCallback final : btCollisionWorld::ClosestRayResultCallback {
  StaticRayCallback(const btVector3& from, const btVector3& to) : ClosestRayResultCallback(from, to) {
    m_collisionFilterGroup = collision_group::kChassis;
    m_collisionFilterMask = collision_group::kObstacle;
  }
};

}  // namespace

double ray_distance(const PhysicsWorld& world, std::size_t self, double x, double y, double z, double dx, double dy,
                    double max_m) {
  (void)world.robot(self);  // range check
  const btVector3 from(x, y, z);
  const btVector3 to(x + max_m * dx, y + max_m * dy, z);
  StaticRayCallback cb(from, to);
  world.bullet_world().rayTest(from, to, cb);
  // The other robots: Bullet's ray test against each chassis cylinder the ray can reach (the
  // compound's wheel caps and caster lie inside the envelope or below the ray).
  btTransform from_t = btTransform::getIdentity();
  btTransform to_t = btTransform::getIdentity();
  from_t.setOrigin(from);
  to_t.setOrigin(to);
  for (std::size_t j = 0; j < world.robot_count(); ++j) {
    if (j == self) continue;
    const DiffDriveRobot& other = world.robot(j);
    const btTransform t = other.chassis_cylinder_transform();
    // Cull in the plane: the cylinder's axis farther from the ray (up to the closest hit so far)
    // than its radius plus a tilt allowance cannot be hit.
    const double reach = other.params().chassis_radius_m + other.params().chassis_height_m;
    const double ox = t.getOrigin().x() - x;
    const double oy = t.getOrigin().y() - y;
    const double along = ox * dx + oy * dy;
    if (along < -reach || along > cb.m_closestHitFraction * max_m + reach) continue;
    if (std::abs(ox * dy - oy * dx) > reach) continue;
    btCollisionWorld::rayTestSingle(from_t, to_t, const_cast<btCollisionObject*>(&other.chassis_collider()),
                                    &other.chassis_cylinder(), t, cb);
  }
  if (!cb.hasHit()) return max_m;
  return cb.m_closestHitFraction * max_m;
}

double range_sensor_height_m(const worlds::RobotBodySettings& body) {
  return body.chassis_clearance_m + 0.5 * body.chassis_height_m;
}

}  // namespace hybridnav::robots
