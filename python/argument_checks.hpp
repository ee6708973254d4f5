#pragma once
// Argument checks of the Python module: every path, text, number and array a Python caller passes
// is turned into a C++ value here, with the GIL held, and refused with a message that names the
// argument (and the robot, numbered from 1) when it is not what the engine can take. ValueError for
// a bad value, TypeError for a wrong kind of object. docs/python.md ("Arguments") lists the rules.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace hybridnav::python {

namespace py = pybind11;

// Limits of the values a Simulation takes from Python (docs/python.md, "Arguments"): far beyond any
// GRITSbot (wheels 12.5 rad/s, 0.2 m/s, 3.6 rad/s) but small enough that every number of a run
// stays finite. Commands beyond the robot's own limits are accepted and saturate as usual.
inline constexpr double kWheelSpeedLimitRadps = 1e4;  ///< |wheel speed| of step()
inline constexpr double kSpeedLimitMps = 100.0;       ///< |v| of step_unicycle, |u_x|, |u_y| of step_single_integrator
inline constexpr double kTurnRateLimitRadps = 1e4;    ///< |omega| of step_unicycle
inline constexpr double kPositionLimitM = 1e6;        ///< |x|, |y| of a pose given to controller_command
inline constexpr double kHeadingLimitRad = 1e6;       ///< |theta| of a heading given to controller_command

/// Python text of C++ text that may hold bytes that are not UTF-8 (those become \xNN escapes).
inline py::str text_str(const std::string& text) {
  PyObject* s = PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "backslashreplace");
  if (!s) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(s);
}

/// A number as the messages print it: the shortest text that reads back the same (1e+308, nan, 0.5).
inline std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

// Where a str cannot be UTF-8: "a lone surrogate (U+DCFF) at index 5".
inline std::string lone_surrogate_text(const py::handle& value) {
  const Py_ssize_t n = PyUnicode_GetLength(value.ptr());
  for (Py_ssize_t at = 0; at < n; ++at) {
    const Py_UCS4 c = PyUnicode_ReadChar(value.ptr(), at);
    if (c >= 0xD800 && c <= 0xDFFF) {
      char code[16];
      std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(c));
      return std::string("a lone surrogate (") + code + ") at index " + std::to_string(at);
    }
  }
  return "a character UTF-8 cannot hold";
}

/// A str as UTF-8; ValueError naming `what` for a lone surrogate (and for a NUL unless allowed).
inline std::string text_arg(const py::handle& value, const std::string& what, bool allow_nul = false) {
  if (!PyUnicode_Check(value.ptr())) {
    throw py::type_error(what + " must be a str, got " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(value.ptr(), &size);
  if (!data) {
    PyErr_Clear();
    throw py::value_error(what + " is not valid text: " + lone_surrogate_text(value) + " cannot be written as UTF-8");
  }
  std::string text(data, static_cast<std::size_t>(size));
  if (!allow_nul && text.find('\0') != std::string::npos) {
    throw py::value_error(what + " contains a NUL character (\\0) at byte " + std::to_string(text.find('\0')) +
                          "; it would cut the text there");
  }
  return text;
}

/// A path argument: a str, bytes or os.PathLike (bytes decoded as os.fsdecode does), as UTF-8.
/// ValueError for a NUL, an empty path or a name that is not UTF-8; TypeError for another object.
inline std::string path_arg(const py::handle& value, const std::string& what) {
  py::module_ os = py::module_::import("os");
  const bool pathlike = PyUnicode_Check(value.ptr()) || PyBytes_Check(value.ptr()) || py::hasattr(value, "__fspath__");
  if (!pathlike) {
    throw py::type_error(what + " must be a path (str, bytes or os.PathLike), got " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  py::object path = os.attr("fspath")(value);
  if (PyBytes_Check(path.ptr())) path = os.attr("fsdecode")(path);  // b'\xff' -> '\udcff', refused below
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(path.ptr(), &size);
  if (!data) {
    PyErr_Clear();
    throw py::value_error(
        what + " is not a UTF-8 file name: " + lone_surrogate_text(path) +
        " (undecodable bytes?); hybridnav writes file names into UTF-8 text (summary.json, messages)");
  }
  std::string text(data, static_cast<std::size_t>(size));
  if (text.find('\0') != std::string::npos) {
    throw py::value_error(what + " contains a NUL character (\\0) at byte " + std::to_string(text.find('\0')) +
                          "; a file name cannot hold one");
  }
  if (text.empty()) throw py::value_error(what + " is empty");
  return text;
}

/// A flag argument: True, False or a numpy bool (not 1, not None, not a str).
inline bool bool_arg(const py::handle& value, const std::string& what) {
  if (PyBool_Check(value.ptr())) return value.ptr() == Py_True;
  if (py::hasattr(value, "dtype") && std::string(py::str(value.attr("dtype").attr("kind"))) == "b" &&
      py::hasattr(value, "ndim") && value.attr("ndim").cast<int>() == 0) {
    return PyObject_IsTrue(value.ptr()) == 1;
  }
  throw py::type_error(what + " must be True or False, got " +
                       std::string(py::str(py::type::handle_of(value).attr("__name__"))));
}

/// A real number argument (int, float or a numpy real scalar; not bool, not complex), finite and
/// in [lo, hi]; `rule` says the range in the message (e.g. "a finite number >= 0").
inline double number_arg(const py::handle& value, const std::string& what, double lo, double hi,
                         const std::string& rule) {
  double v = 0.0;
  if (PyBool_Check(value.ptr())) throw py::type_error(what + " must be a number, got a bool");
  if (PyFloat_Check(value.ptr())) {
    v = PyFloat_AsDouble(value.ptr());
  } else if (PyLong_Check(value.ptr())) {
    v = PyLong_AsDouble(value.ptr());
    if (v == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw py::value_error(what + " must be " + rule + ", got an integer too large for a double");
    }
  } else {
    // numpy scalars and 0-D arrays of a real dtype; complex (even with a zero imaginary part) is refused.
    py::object a;
    try {
      a = py::module_::import("numpy").attr("asarray")(value);
    } catch (const py::error_already_set&) {
      a = py::none();
    }
    const std::string kind = a.is_none() ? "" : std::string(py::str(a.attr("dtype").attr("kind")));
    if (kind == "c") throw py::type_error(what + " must be a real number, got a complex one");
    if (a.is_none() || a.attr("ndim").cast<int>() != 0 || (kind != "f" && kind != "i" && kind != "u")) {
      throw py::type_error(what + " must be a number, got " +
                           std::string(py::str(py::type::handle_of(value).attr("__name__"))));
    }
    v = a.attr("__float__")().cast<double>();
  }
  if (!std::isfinite(v) || v < lo || v > hi)
    throw py::value_error(what + " must be " + rule + ", got " + number_text(v));
  return v;
}

/// An unsigned integer argument (int or a numpy integer; not bool, not float) in [lo, hi].
inline std::uint64_t integer_arg(const py::handle& value, const std::string& what, std::uint64_t lo, std::uint64_t hi) {
  const std::string rule = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (PyBool_Check(value.ptr()) || !PyIndex_Check(value.ptr()) || PyFloat_Check(value.ptr())) {
    throw py::type_error(what + " must be " + rule + ", got " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(value.ptr()));
  if (!i) throw py::error_already_set();
  const unsigned long long v = PyLong_AsUnsignedLongLong(i.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(what + " must be " + rule + ", got " + std::string(py::str(i)));
  }
  if (v < lo || v > hi) throw py::value_error(what + " must be " + rule + ", got " + std::to_string(v));
  return v;
}

/// A C-contiguous float64 array of an array-like of real numbers: TypeError for complex values,
/// text, bools or objects that are not numbers (numpy's forcecast would drop an imaginary part
/// or parse text). The shape is the caller's to check.
inline py::array_t<double, py::array::c_style | py::array::forcecast> real_array(const py::handle& value,
                                                                                 const std::string& what) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  py::module_ np = py::module_::import("numpy");
  py::object a;
  try {
    a = np.attr("asarray")(value);
  } catch (const py::error_already_set& e) {
    throw py::type_error(what + " must be an array of numbers (" + std::string(e.what()) + ")");
  }
  const std::string kind = py::str(a.attr("dtype").attr("kind"));
  if (kind == "c") {
    throw py::type_error(what +
                         " must hold real numbers, got a complex array (its imaginary part would be lost; pass "
                         ".real if that is meant)");
  }
  if (kind == "O") {  // a list mixing number types: each must be a real number (float() refuses complex)
    try {
      a = np.attr("asarray")(value, py::arg("dtype") = np.attr("float64"));
    } catch (const py::error_already_set& e) {
      throw py::type_error(what + " must be an array of real numbers (" + std::string(e.what()) + ")");
    }
  } else if (kind != "f" && kind != "i" && kind != "u") {
    throw py::type_error(what + " must be an array of numbers, got dtype " + std::string(py::str(a.attr("dtype"))));
  }
  Array out = Array::ensure(a);
  if (!out) throw py::error_already_set();
  return out;
}

/// Refuses a value of a per-robot array (`per_robot` values per robot, named by `parts`) that is
/// not finite or beyond +-limit: ValueError "what: robot 2: ...".
inline void check_robot_values(std::span<const double> values, std::size_t per_robot, const std::string& what,
                               std::span<const char* const> parts, double limit, const std::string& unit) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    if (std::isfinite(v) && std::abs(v) <= limit) continue;
    const std::size_t robot = k / per_robot + 1;
    const std::string part = parts.empty() ? std::string("value") : std::string(parts[k % per_robot]);
    const std::string prefix = what + ": robot " + std::to_string(robot) + ": the " + part + " " + number_text(v);
    if (!std::isfinite(v)) throw py::value_error(prefix + " is not finite");
    throw py::value_error(prefix + " " + unit + " is beyond the limit of +-" + number_text(limit) + " " + unit);
  }
}

}  // namespace hybridnav::python
