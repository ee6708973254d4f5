#include "robots/range_rays.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>

namespace hybridnav::robots {

namespace {

// The closest hit among the bodies a sensor sees: robot chassis and static obstacles, not its own.
struct SensorRayCallback final : btCollisionWorld::ClosestRayResultCallback {
  SensorRayCallback(const btVector3& from, const btVector3& to, const DiffDriveRobot& self)
      : ClosestRayResultCallback(from, to), self_(self) {
    m_collisionFilterGroup = collision_group::kChassis;
    m_collisionFilterMask = collision_group::kChassis | collision_group::kObstacle;
  }
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (!ClosestRayResultCallback::needsCollision(proxy)) return false;
    return !self_.owns(static_cast<const btCollisionObject*>(proxy->m_clientObject));
  }
  const DiffDriveRobot& self_;
};

}  // namespace

double ray_distance(const PhysicsWorld& world, std::size_t self, double x, double y, double z, double dx, double dy,
                    double max_m) {
  const DiffDriveRobot& robot = world.robot(self);
  const btVector3 from(x, y, z);
  const btVector3 to(x + max_m * dx, y + max_m * dy, z);
  SensorRayCallback cb(from, to, robot);
  world.bullet_world().rayTest(from, to, cb);
  if (!cb.hasHit()) return max_m;
  return cb.m_closestHitFraction * max_m;
}

double range_sensor_height_m(const worlds::RobotBodyParams& body) {
  return body.chassis_clearance_m + 0.5 * body.chassis_height_m;
}

}  // namespace hybridnav::robots
