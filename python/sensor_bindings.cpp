#include "python/sensor_bindings.hpp"

#include "worlds/robotarium_sensors.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace py = pybind11;

namespace hybridnav::python {

namespace {

template <class T>
py::array_t<T> array_of(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* heap = new std::vector<T>(std::move(values));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, heap->data(), owner);
}

// Adds a method to an existing pybind11 class.
template <class F>
void add_method(py::object& cls, const char* name, F&& f, const char* doc) {
  py::setattr(cls, name,
              py::cpp_function(std::forward<F>(f), py::name(name), py::is_method(cls),
                               py::sibling(py::getattr(cls, name, py::none())), doc));
}

// A reading of the session's sensors, copied under its lock: values and the robot count.
template <class R>
std::pair<std::vector<R>, std::size_t> read(const SessionAccess& access, py::handle self,
                                            const std::function<std::vector<R>(engine::RunSession&)>& f) {
  std::vector<R> out;
  std::size_t n = 0;
  access(self, [&](engine::RunSession& s) {
    out = f(s);
    n = s.scenario().robots.size();
  });
  return {std::move(out), n};
}

template <class T>
std::vector<T> copy(std::span<const T> v) {
  return std::vector<T>(v.begin(), v.end());
}

py::dict sensor_model_dict() {
  const worlds::RangeSensorModel r;
  const worlds::InertialSensorModel m;
  py::list mounts;
  for (const auto& k : r.mounts) mounts.append(py::make_tuple(k.x_m, k.y_m, k.yaw_rad));
  py::dict d;
  d["distance_sensors_orientation"] = mounts;
  d["center_offset_m"] = r.center_offset_m;
  d["range_m"] = r.range_m;
  d["error_fraction"] = r.error_fraction;
  d["dropout_probability"] = r.dropout_probability;
  d["outlier_probability"] = r.outlier_probability;
  d["robot_diameter_m"] = r.robot_diameter_m;
  d["encoder_counts_per_revolution"] = m.encoder_counts_per_revolution;
  d["motor_gear_ratio"] = m.motor_gear_ratio;
  d["encoder_noise_counts"] = m.encoder_noise_counts;
  d["imu_position_m"] = py::make_tuple(m.imu_x_m, m.imu_y_m);
  d["accelerometer_sigma_mps2"] = m.accelerometer_sigma_mps2;
  d["gyro_sigma_radps"] = m.gyro_sigma_radps;
  d["magnetometer_sigma_uT"] = m.magnetometer_sigma_uT;
  d["magnetometer_xy_uT"] = m.magnetometer_xy_uT;
  d["magnetometer_z_uT"] = m.magnetometer_z_uT;
  d["orientation_sigma_deg"] = m.orientation_sigma_deg;
  d["gravity_mps2"] = m.gravity_mps2;
  return d;
}

// rps's obstacles (M, 2, 2) as segments; None or an empty array: none.
std::vector<worlds::WallSegment> segments_arg(const py::object& obstacles) {
  std::vector<worlds::WallSegment> out;
  if (obstacles.is_none()) return out;
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obstacles);
  if (!a) throw py::type_error("obstacles must be an (M, 2, 2) array of segments or None");
  if (a.size() == 0) return out;
  if (a.ndim() != 3 || a.shape(1) != 2 || a.shape(2) != 2) {
    throw py::value_error("obstacles must have the shape (M, 2, 2): [segment, start/end, x/y]");
  }
  for (py::ssize_t k = 0; k < a.shape(0); ++k) {
    worlds::WallSegment w;
    w.x0_m = a.at(k, 0, 0);
    w.y0_m = a.at(k, 0, 1);
    w.x1_m = a.at(k, 1, 0);
    w.y1_m = a.at(k, 1, 1);
    out.push_back(w);
  }
  return out;
}

}  // namespace

void register_sensor_bindings(py::module_& m, py::object cls, SessionAccess access) {
  m.attr("ROBOTARIUM_SENSOR_MODEL") = sensor_model_dict();
  m.def(
      "robotarium_range_geometry",
      [](const py::object& poses_obj, const py::object& obstacles) {
        const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses_obj);
        if (!p || p.ndim() != 2 || p.shape(0) != 3) throw py::value_error("poses must be a (3, N) array [x; y; theta]");
        const auto n = static_cast<std::size_t>(p.shape(1));
        std::vector<double> poses(3 * n);
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t k = 0; k < 3; ++k) {
            poses[3 * i + k] = p.at(static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(i));
            if (!std::isfinite(poses[3 * i + k])) throw py::value_error("poses must be finite");
          }
        }
        const auto segments = segments_arg(obstacles);
        std::vector<double> out(worlds::kRangeSensorCount * n);
        {
          py::gil_scoped_release nogil;
          worlds::range_geometry(worlds::RangeSensorModel{}, poses, segments, out);
        }
        return array_of(std::move(out),
                        {static_cast<py::ssize_t>(worlds::kRangeSensorCount), static_cast<py::ssize_t>(n)});
      },
      py::arg("poses"), py::arg("obstacles") = py::none(),
      "rps's range geometry before its noise: (7, N) true distances (m) along each sensor's ray to the nearest "
      "obstacle segment ((M, 2, 2) or None) or other robot's disc, ROBOTARIUM_SENSOR_MODEL['range_m'] where nothing "
      "is nearer; poses (3, N) as rps's. The formulas and their order are those of "
      "rps.utilities.sensors.simulate_distance_sensors.");

  const auto n_of = [](std::size_t size, std::size_t n) { return n == 0 ? 0 : static_cast<py::ssize_t>(size / n); };
  add_method(
      cls, "get_distances",
      [access, n_of](py::handle self) {
        auto [v, n] = read<double>(access, self, [](engine::RunSession& s) { return copy(s.distances()); });
        const py::ssize_t rows = n_of(v.size(), n);
        return array_of(std::move(v), {rows, static_cast<py::ssize_t>(n)});
      },
      "The 7 range sensors of every robot now, (7, N) m, -1 where nothing is seen or a reading dropped out (rps's "
      "error, dropout and outlier model; physics: Bullet rays against robots, walls, obstacle bodies and segments).");
  add_method(
      cls, "get_encoders",
      [access](py::handle self) {
        auto [v, n] =
            read<std::int64_t>(access, self, [](engine::RunSession& s) { return copy(s.sensors().encoders()); });
        std::vector<std::int32_t> counts(v.begin(), v.end());
        return array_of(std::move(counts), {2, static_cast<py::ssize_t>(n)});
      },
      "Wheel encoder counts since reset, (2, N) int32 (left row, right row): the wheels' rotation in counts "
      "(28 per motor turn, gear 100.37) with rps's per-tick noise.");
  const auto vector3 = [access](const char* name, std::span<const double> (engine::RobotSensors::*get)() const,
                                const char* doc, py::object& c) {
    add_method(
        c, name,
        [access, get](py::handle self) {
          auto [v, n] = read<double>(access, self, [get](engine::RunSession& s) { return copy((s.sensors().*get)()); });
          return array_of(std::move(v), {3, static_cast<py::ssize_t>(n)});
        },
        doc);
  };
  vector3(
      "get_accelerations", &engine::RobotSensors::accelerations,
      "Accelerometers, (3, N) m/s^2 in the body frame (x forward, y left, z up), rps's convention: z reads -9.81 at "
      "rest.",
      cls);
  vector3("get_gyros", &engine::RobotSensors::gyros, "Gyros, (3, N) rad/s in the body frame.", cls);
  vector3("get_magnetic_fields", &engine::RobotSensors::magnetic_fields,
          "Magnetometers, (3, N) uT in the body frame (rps's field: 6.0712 uT along world +x, -39.8594 uT on z).", cls);
  add_method(
      cls, "get_orientations",
      [access](py::handle self) {
        auto [v, n] =
            read<double>(access, self, [](engine::RunSession& s) { return copy(s.sensors().orientations()); });
        return array_of(std::move(v), {static_cast<py::ssize_t>(n)});
      },
      "Headings, (N,) degrees in [0, 360), with rps's noise.");
}

}  // namespace hybridnav::python
