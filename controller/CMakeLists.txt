# controller/: pure math (polynomials, Algorithm 1, barrier, field, hybrid jumps, unicycle map).
# No Bullet, no GL, no files.
add_library(hybridnav_controller
  rational.cpp
  polynomial.cpp
  polynomial_parser.cpp
  compiled_polynomials.cpp
  algorithm1.cpp
  navigation_model.cpp
  local_barrier.cpp
  navigation_field.cpp
  hybrid_jump.cpp
  controller.cpp
  command_scaling.cpp
  controller_step.cpp
  feasibility.cpp
  auto_tuning.cpp
  boundary_shape.cpp
  barrier_certificate.cpp
  orca.cpp
  baseline_controllers.cpp
  external_controller.cpp
  pose_filter.cpp
  wheel_calibration.cpp
)
target_link_libraries(hybridnav_controller PUBLIC hybridnav_common hybridnav_options PkgConfig::GMPXX Eigen3::Eigen)
