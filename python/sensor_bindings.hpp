#pragma once
// The Robotarium's sensors in the Python module (python/sensor_bindings.cpp): Simulation's
// get_distances, get_encoders, get_gyros, get_accelerations, get_orientations and
// get_magnetic_fields, and the module's rps range geometry (robotarium_range_geometry) and
// sensor constants (ROBOTARIUM_SENSOR_MODEL), for hybridnav.robotarium.

#include "engine/simulation.hpp"

#include <pybind11/pybind11.h>

#include <functional>

namespace hybridnav::python {

/// Runs a function on the session behind a Simulation object (under its lock, the GIL released);
/// raises as the Simulation's own methods do when it is closed or failed.
using SessionAccess =
    std::function<void(pybind11::handle simulation, const std::function<void(engine::RunSession&)>& f)>;

/// Adds the sensor methods to the Simulation class and the geometry to the module.
void register_sensor_bindings(pybind11::module_& m, pybind11::object simulation_class, SessionAccess access);

}  // namespace hybridnav::python
