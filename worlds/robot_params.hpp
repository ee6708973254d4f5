#pragma once
// Physical parameters of one differential-drive robot, GRITSbot-sized by default.
// Plain data: the scenario loader fills it, robots/ builds a Bullet body from it.

namespace hybridnav::worlds {

/// Geometry, inertia and actuator limits of a differential-drive robot (SI units, body frame:
/// x forward, y left, z up; origin at the wheel-axle midpoint on the ground).
struct RobotBodySettings {
  double chassis_radius_m{0.055};      ///< chassis cylinder radius (0.11 m diameter)
  double chassis_height_m{0.03};       ///< chassis cylinder height
  double chassis_clearance_m{0.004};   ///< gap between the ground and the chassis bottom
  double chassis_mass_kg{0.25};        ///< chassis mass, battery and electronics included
  double wheel_radius_m{0.016};        ///< drive wheel radius
  double wheel_mass_kg{0.01};          ///< mass of each drive wheel
  double axle_length_m{0.105};         ///< distance between the two wheel contact points
  double caster_radius_m{0.006};       ///< passive caster sphere radius
  double caster_offset_m{-0.04};       ///< caster position along body x (negative: behind the axle)
  double wheel_speed_max_radps{12.5};  ///< wheel speed limit; commands beyond it are clipped
  double wheel_torque_max_Nm{0.05};    ///< motor torque limit (impulse cap = torque * dt)
  double v_max_mps{0.2};               ///< linear speed limit used by the uniform scaling
  double omega_max_radps{3.6};         ///< angular speed limit used by the uniform scaling
  // Added for the Bullet body (robots/, docs/physics.md):
  double chassis_com_x_m{-0.01};  ///< chassis centre of mass along body x (m); on the caster's
                                  ///< side of the axle, so the caster carries part of the weight
  double chassis_friction{0.3};   ///< chassis friction factor; Bullet multiplies the two bodies'
                                  ///< factors (walls/obstacles 1.0: 0.3; chassis-chassis: 0.09)
};

}  // namespace hybridnav::worlds
