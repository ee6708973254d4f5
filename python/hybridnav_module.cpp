// The hybridnav Python module (pybind11): strict scenario loading, whole runs with their outputs as
// numpy arrays, and a step-by-step (physics or sampled kinematic) Simulation for one's own
// controller. Every call into the engine releases the GIL; a Simulation's lock is only ever taken
// without the GIL (PySimulation::locked). docs/python.md describes the API.

#include "common/file_output.hpp"
#include "common/folder_lock.hpp"
#include "common/image_limits.hpp"
#include "controller/unicycle.hpp"
#include "engine/controller_setup.hpp"
#include "engine/physics_run.hpp"
#include "engine/run.hpp"
#include "engine/run_folder.hpp"
#include "engine/run_folder_contents.hpp"
#include "engine/run_pipeline.hpp"
#include "engine/session_output.hpp"
#include "engine/simulation.hpp"
#include "pictures/run_folder_pictures.hpp"
#include "pictures/run_pictures.hpp"
#include "pictures/run_plots.hpp"
#include "python/argument_checks.hpp"
#include "python/sensor_bindings.hpp"
#include "render/frame_renderer.hpp"
#include "render/png_file.hpp"
#include "view/live_view.hpp"
#include "worlds/scenario_loader.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
namespace hn = hybridnav;
namespace fs = std::filesystem;
namespace args = hybridnav::python;

namespace {

// Python exception types, created in the module init.
PyObject* g_scenario_error = nullptr;     // hybridnav.ScenarioError(ValueError)
PyObject* g_simulation_ended = nullptr;   // hybridnav.SimulationEnded(RuntimeError)
PyObject* g_run_failed = nullptr;         // hybridnav.RunFailed(RuntimeError)
PyObject* g_simulation_closed = nullptr;  // hybridnav.SimulationClosed(RuntimeError)

struct SimulationEnded : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct SimulationClosed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- numpy helpers ------------------------------------------------------------------------------

// A 1-D or 2-D float64 array that owns a moved-in vector (no copy).
py::array_t<double> owned_array(std::vector<double>&& values, std::vector<py::ssize_t> shape) {
  auto* holder = new std::vector<double>(std::move(values));
  py::capsule free_when_done(holder, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(shape, holder->data(), free_when_done);
}

[[maybe_unused]] py::array_t<double> copy_array(std::span<const double> values, std::vector<py::ssize_t> shape) {
  return owned_array(std::vector<double>(values.begin(), values.end()), std::move(shape));
}

// A table as {column: 1-D view}, all views into one (rows, columns) array owned by a capsule.
py::dict table_dict(std::vector<std::string> columns, std::vector<double>&& values) {
  const auto cols = static_cast<py::ssize_t>(columns.size());
  const py::ssize_t rows = cols ? static_cast<py::ssize_t>(values.size()) / cols : 0;
  py::array_t<double> whole = owned_array(std::move(values), {rows, cols});
  py::dict d;
  py::object slice = py::module_::import("builtins").attr("slice")(py::none(), py::none(), py::none());
  for (py::ssize_t c = 0; c < cols; ++c) {
    py::array column = whole[py::make_tuple(slice, c)];
    column.attr("flags").attr("writeable") = false;
    d[py::str(columns[static_cast<std::size_t>(c)])] = column;
  }
  return d;
}

py::dict events_dict(const std::vector<hn::engine::RunEvent>& events) {
  std::vector<double> t;
  py::list kinds, details;
  for (const auto& e : events) {
    t.push_back(e.t_s);
    kinds.append(e.kind);
    details.append(e.detail);
  }
  py::dict d;
  const auto n = static_cast<py::ssize_t>(t.size());
  d["t_s"] = owned_array(std::move(t), {n});
  py::module_ np = py::module_::import("numpy");
  d["kind"] = np.attr("array")(kinds, py::arg("dtype") = "str");
  d["detail"] = np.attr("array")(details, py::arg("dtype") = "str");
  return d;
}

py::dict series_dict(hn::engine::RunSeries&& s) {
  py::dict d;
  const auto n = static_cast<py::ssize_t>(s.t_s.size());
  const auto m = static_cast<py::ssize_t>(s.min_pair_distance_m.size());
  d["t_s"] = owned_array(std::move(s.t_s), {n});
  d["V"] = owned_array(std::move(s.V), {n});
  d["min_pair_distance_m"] = owned_array(std::move(s.min_pair_distance_m), {m});
  const auto k = static_cast<py::ssize_t>(s.target_distance_m.size());
  d["target_distance_m"] = owned_array(std::move(s.target_distance_m), {k});
  return d;
}

py::object summary_dict(const hn::engine::RunSummary& summary) {
  return py::module_::import("json").attr("loads")(hn::engine::summary_text(summary));
}

// An (N, 2) float64 array from any array-like, with a clear error for another shape.
py::array_t<double, py::array::c_style | py::array::forcecast> pairs_array(const py::handle& value, std::size_t n,
                                                                           const char* what) {
  auto a = args::real_array(value, what);
  if (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(n) || a.shape(1) != 2) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error(std::string(what) + " must have shape (" + std::to_string(n) +
                          ", 2) (one row per robot), got " + shape);
  }
  return a;
}

py::array_t<double, py::array::c_style | py::array::forcecast> vector_array(const py::handle& value, std::size_t n,
                                                                            const char* what) {
  auto a = args::real_array(value, what);
  if (a.ndim() == 0 && n == 1)
    return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a.attr("reshape")(1));
  if (a.ndim() != 1 || a.shape(0) != static_cast<py::ssize_t>(n)) {
    throw py::value_error(std::string(what) + " must have shape (" + std::to_string(n) +
                          ",) (one value per robot), got " + std::to_string(a.ndim()) + "-D with " +
                          std::to_string(a.size()) + " values");
  }
  return a;
}

// ---- scenarios ----------------------------------------------------------------------------------

std::vector<hn::worlds::ScenarioOverride> to_overrides(const std::optional<py::dict>& overrides) {
  std::vector<hn::worlds::ScenarioOverride> out;
  if (!overrides) return out;
  for (const auto& [k, v] : *overrides) {
    hn::worlds::ScenarioOverride o;
    o.key_path = args::text_arg(k, "an overrides key");
    const std::string what = "overrides[\"" + o.key_path + "\"]";
    // Values are YAML text, as with --set; plain numbers and booleans are turned into that text.
    if (py::isinstance<py::bool_>(v))
      o.value = v.cast<bool>() ? "true" : "false";
    else if (py::isinstance<py::str>(v))
      o.value = args::text_arg(v, what);
    else if (py::isinstance<py::int_>(v))
      o.value = py::str(py::int_(py::reinterpret_borrow<py::object>(v)));
    else if (py::isinstance<py::float_>(v))
      o.value = args::number_text(args::number_arg(v, what, -HUGE_VAL, HUGE_VAL, "a finite number"));
    else if (py::hasattr(v, "dtype") && py::hasattr(v, "ndim") && v.attr("ndim").cast<int>() == 0) {  // a numpy scalar
      const std::string kind = py::str(v.attr("dtype").attr("kind"));
      if (kind == "i" || kind == "u")
        o.value = py::str(py::int_(py::reinterpret_borrow<py::object>(v)));
      else if (kind == "b")
        o.value = v.attr("item")().cast<bool>() ? "true" : "false";
      else
        o.value = args::number_text(args::number_arg(v, what, -HUGE_VAL, HUGE_VAL, "a finite number"));
    } else
      throw py::type_error(what + ": the value must be YAML text (str), a number or a bool");
    out.push_back(std::move(o));
  }
  return out;
}

/// A loaded, checked scenario (hybridnav.Scenario).
struct PyScenario {
  hn::worlds::Scenario scenario;
  std::string path;
  std::shared_ptr<const hn::engine::ControllerSetup> setup;  // built on first use
  std::mutex mutex;

  const hn::engine::ControllerSetup& controller_setup() {
    std::lock_guard<std::mutex> lock(mutex);
    if (!setup) setup = std::make_shared<hn::engine::ControllerSetup>(hn::engine::build_controller(scenario));
    return *setup;
  }
};

std::shared_ptr<PyScenario> load(const std::string& path, const std::vector<hn::worlds::ScenarioOverride>& overrides) {
  auto s = std::make_shared<PyScenario>();
  s->scenario = hn::worlds::load_scenario_file(path, overrides);
  s->path = path;
  return s;
}

std::shared_ptr<PyScenario> load_text(const std::string& text, const std::string& name,
                                      const std::vector<hn::worlds::ScenarioOverride>& overrides) {
  auto s = std::make_shared<PyScenario>();
  s->scenario = hn::worlds::load_scenario_text(text, name, overrides);
  s->path = name;
  return s;
}

std::shared_ptr<PyScenario> scenario_arg(const py::object& scenario) {
  if (py::isinstance<PyScenario>(scenario)) return scenario.cast<std::shared_ptr<PyScenario>>();
  if (py::isinstance<py::str>(scenario) || py::isinstance<py::bytes>(scenario) || py::hasattr(scenario, "__fspath__")) {
    const std::string path = args::path_arg(scenario, "scenario");
    py::gil_scoped_release nogil;
    return load(path, {});
  }
  throw py::type_error("scenario must be a hybridnav.Scenario or a path to a scenario file");
}

hn::engine::RunMode mode_arg(const py::handle& mode_obj) {
  const std::string mode = args::text_arg(mode_obj, "mode");
  if (mode == "physics") return hn::engine::RunMode::Physics;
  if (mode == "kinematic") return hn::engine::RunMode::Kinematic;
  throw py::value_error("mode must be \"physics\" or \"kinematic\", got \"" + mode + "\"");
}

// ---- run ----------------------------------------------------------------------------------------

py::dict run(const py::object& scenario_obj, const py::object& mode_name, const std::optional<py::object>& out,
             const py::object& force, const py::object& time_limit_s) {
  const hn::engine::RunMode mode = mode_arg(mode_name);
  // As `hybridnav run --time-limit`: a finite number >= 0, 0 for none.
  const double time_limit =
      args::number_arg(time_limit_s, "time_limit_s", 0.0, HUGE_VAL, "a finite number >= 0 (0: no limit)");
  hn::engine::RunRequest request;
  request.mode = mode;
  if (out && !out->is_none()) request.out = args::path_arg(*out, "out");
  request.force = args::bool_arg(force, "force");
  std::shared_ptr<PyScenario> sc = scenario_arg(scenario_obj);
  request.settings.scenario_path = sc->path;
  request.settings.wall_time_limit_s = time_limit;
  request.pictures = hn::pictures::draw_run_folder_pictures;
  hn::engine::NumericTable trajectory;
  hn::engine::NumericTable timeseries;
  hn::engine::RunSeries series;
  request.settings.trajectory = &trajectory;
  request.settings.timeseries = &timeseries;
  request.settings.series = &series;
  hn::engine::PipelineResult result;
  {
    py::gil_scoped_release nogil;
    // As `hybridnav run` (engine/run_pipeline.hpp): checked, written in a staging folder under a
    // lock on out, moved there when whole, with the scenario's snapshots and plots.
    result = hn::engine::run_pipeline(sc->scenario, sc->controller_setup(), request);
  }
  const hn::engine::RunResult& r = result.run;
  const std::vector<fs::path>& snapshots = result.snapshots;
  py::dict d;
  d["ok"] = r.ok;
  d["error"] = r.error;
  d["summary"] = summary_dict(r.summary);
  d["trajectory"] = table_dict(trajectory.columns, std::move(trajectory.values));
  d["events"] = events_dict(r.events);
  d["series"] = series_dict(std::move(series));
  d["timeseries"] = table_dict(timeseries.columns, std::move(timeseries.values));
  py::list snaps;
  for (const auto& p : snapshots) snaps.append(p.string());
  d["snapshots"] = snaps;
  py::list plots;
  for (const auto& p : result.plots) plots.append(p.string());
  d["plots"] = plots;
  py::list picture_errors;
  for (const auto& e : result.picture_errors) picture_errors.append(e);
  d["picture_errors"] = picture_errors;
  return d;
}

// ---- Simulation ---------------------------------------------------------------------------------

/// hybridnav.Simulation: a physics run or a sampled kinematic run stepped from Python.
///
/// Locking: every method converts and checks its arguments with the GIL, then releases the GIL and
/// only then takes the simulation's mutex (locked()); under the mutex it touches no Python object
/// and copies what it returns into plain C++ values, turned into Python objects after the mutex is
/// released. So no thread ever waits for the mutex holding the GIL, nor for the GIL holding the mutex.
class PySimulation {
 public:
  PySimulation(std::shared_ptr<PyScenario> scenario, const py::object& mode, const py::object& seed_obj,
               const py::object& live_obj)
      : scenario_(std::move(scenario)), mode_(mode_arg(mode)) {
    std::optional<std::uint64_t> seed;
    if (!seed_obj.is_none()) seed = args::integer_arg(seed_obj, "seed", 0, UINT64_MAX);  // as --seed
    const bool live = args::bool_arg(live_obj, "live");
    {
      py::gil_scoped_release nogil;
      hn::worlds::Scenario s = scenario_->scenario;
      std::shared_ptr<const hn::engine::ControllerSetup> setup;
      if (seed && *seed != s.seed) {
        s.seed = *seed;
        setup = std::make_shared<hn::engine::ControllerSetup>(hn::engine::build_controller(s));
      } else {
        scenario_->controller_setup();
        setup = scenario_->setup;
      }
      if (mode_ == hn::engine::RunMode::Physics) hn::robots::validate_config(hn::engine::physics_config(s));
      session_ = std::make_unique<hn::engine::RunSession>(std::move(s), *setup, mode_);
      if (live) {
        // The page of `hybridnav run --live` on 127.0.0.1 and a free port, its server on threads
        // of its own that never take the GIL; every output sample goes to it.
        hn::view::ViewContent content;
        content.title = "hybridnav Simulation (live): " + session_->scenario().name;
        live_ = std::make_shared<hn::view::LiveView>(session_->scenario(), std::string(), std::move(content),
                                                     hn::view::ViewServerSettings{});
        session_->add_observer(live_->observer());
      }
    }
    if (live_) announce_live();
    n_ = session_->scenario().robots.size();
    control_period_s_ = session_->scenario().timing.control_period_s;
    if (session_->integrator_replaced()) {
      // The continuous-time flow cannot take a command per tick: say that this is the sampled loop.
      if (PyErr_WarnEx(PyExc_UserWarning,
                       "a kinematic Simulation steps the sampled loop (zero-order hold at the control period, exact "
                       "motion between ticks), not the scenario's continuous-time kinematic.integrator; it reproduces "
                       "`hybridnav run --mode kinematic --set kinematic.integrator=sampled`",
                       1) < 0) {
        throw py::error_already_set();  // warnings are errors here
      }
    }
  }

  py::dict reset() {
    return observation_dict(locked([&] {
      open_check();
      if (live_) live_->restart();  // before the reset: its first sample belongs to the new run
      session_->reset();
      external_ = commanded_ = false;
      return observe();
    }));
  }

  py::dict step(const py::handle& wheel_speeds) {
    static constexpr const char* parts[] = {"left wheel speed", "right wheel speed"};
    std::vector<double> a = robot_values(wheel_speeds, 2, "wheel_speeds", parts, args::kWheelSpeedLimitRadps, "rad/s");
    std::vector<hn::controller::WheelSpeeds> w(n_);
    for (std::size_t i = 0; i < n_; ++i) w[i] = {a[2 * i], a[2 * i + 1]};
    return step_wheels(w);
  }

  py::dict step_unicycle(const py::handle& v, const py::handle& omega) {
    std::vector<double> va = robot_values(v, 1, "v", {}, args::kSpeedLimitMps, "m/s");
    std::vector<double> wa = robot_values(omega, 1, "omega", {}, args::kTurnRateLimitRadps, "rad/s");
    std::vector<hn::controller::UnicycleCommand> c(n_);
    for (std::size_t i = 0; i < n_; ++i) c[i] = {va[i], wa[i]};
    return step_with([&] { session_->step_unicycle(c); });
  }

  py::dict step_single_integrator(const py::handle& u) {
    static constexpr const char* parts[] = {"x velocity", "y velocity"};
    std::vector<double> flat = robot_values(u, 2, "u", parts, args::kSpeedLimitMps, "m/s");
    return step_with([&] { session_->step_single_integrator(flat); });
  }

  py::array_t<double> controller_command(const py::object& obs) {
    std::vector<double> pos, head;
    const bool given = !obs.is_none();
    if (given) {
      if (!py::hasattr(obs, "__getitem__")) {
        throw py::type_error(
            "obs must be an observation dict (with \"measured_positions\" and \"measured_headings\") or None");
      }
      static constexpr const char* xy[] = {"x position", "y position"};
      static constexpr const char* heading[] = {"heading"};
      pos = robot_values(observation_item(obs, "measured_positions"), 2, "obs[\"measured_positions\"]", xy,
                         args::kPositionLimitM, "m");
      head = robot_values(observation_item(obs, "measured_headings"), 1, "obs[\"measured_headings\"]", heading,
                          args::kHeadingLimitRad, "rad");
    }
    std::vector<double> out = locked([&] {
      usable_check();
      ended_check();
      const auto w = given ? session_->controller_wheel_speeds(pos, head) : session_->controller_wheel_speeds();
      std::vector<double> flat(2 * n_);
      for (std::size_t i = 0; i < n_; ++i) {
        flat[2 * i] = w[i].left_radps;
        flat[2 * i + 1] = w[i].right_radps;
      }
      commanded_ = true;
      return flat;
    });
    return owned_array(std::move(out), {static_cast<py::ssize_t>(n_), 2});
  }

  py::dict observation() {
    return observation_dict(locked([&] {
      open_check();
      return observe();
    }));
  }

  py::object summary() {
    const hn::engine::RunSummary s = locked([&] {
      open_check();
      return session_->summary();
    });
    return summary_dict(s);
  }

  py::dict trajectory() {
    hn::engine::NumericTable t = locked([&] {
      open_check();
      return session_->trajectory();
    });
    return table_dict(std::move(t.columns), std::move(t.values));
  }

  py::dict events() {
    const std::vector<hn::engine::RunEvent> e = locked([&] {
      open_check();
      return session_->events();
    });
    return events_dict(e);
  }

  py::dict series() {
    hn::engine::RunSeries copy = locked([&] {
      open_check();
      return session_->series();
    });
    return series_dict(std::move(copy));
  }

  py::str snapshot(const py::object& path_obj, const py::object& size_obj) {
    const std::string path = args::path_arg(path_obj, "path");
    std::optional<std::pair<int, int>> size;
    if (!size_obj.is_none()) {
      if (!PySequence_Check(size_obj.ptr()) || PyUnicode_Check(size_obj.ptr()) || py::len(size_obj) != 2) {
        throw py::type_error("size must be (width, height) in px or None");
      }
      const auto side = [&](int i, const char* what) {
        return static_cast<int>(args::integer_arg(py::sequence(size_obj)[i], what, 1, hn::common::kMaxImageSidePx));
      };
      size = std::make_pair(side(0, "size[0] (width)"), side(1, "size[1] (height)"));
    }
    const std::string written = locked([&] {
      open_check();
      session_->sense();
      hn::engine::RunFolderContents log = current_log();
      const hn::render::ImageSize image{size ? size->first : log.scenario.snapshots.width_px,
                                        size ? size->second : log.scenario.snapshots.height_px};
      hn::render::validate_image_size(image);
      const double t = log.end_s();
      hn::render::FrameRenderer renderer(image);
      const hn::pictures::RunPictures pictures(std::move(log));
      hn::render::Frame frame = pictures.snapshot(t);
      if (external_) frame.caption = "python: " + hn::pictures::time_caption(t);  // not the scenario's controller
      const fs::path p(path);
      if (p.has_parent_path()) fs::create_directories(p.parent_path());
      hn::render::write_png(p.string(), renderer.render(frame));
      return p.string();
    });
    return py::str(written);
  }

  // The run so far as a run folder (engine/session_output.hpp); returns the path.
  std::string write_run(const py::object& path_obj, const py::object& force_obj) {
    const std::string path = args::path_arg(path_obj, "out");
    const bool force = args::bool_arg(force_obj, "force");
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    open_check();
    session_->sense();
    hn::engine::write_session_run(*session_, path, force, scenario_->path);
    return path;
  }

  void close() {
    locked([&] {
      session_.reset();
      // The pages keep what they were sent (up to 0.5 s for them to take the end), then the server stops.
      if (live_) live_->close(false, std::chrono::milliseconds(500));
    });
  }

  /// The live page's address, or None.
  py::object live_url() const {
    if (!live_) return py::none();
    return py::str(live_->url());
  }

  std::size_t robots() {
    return locked([&] {
      open_check();
      return n_;
    });
  }
  bool closed() {
    return locked([&] { return !session_; });
  }
  bool finished() {
    return locked([&] {
      open_check();
      session_->sense();
      return session_->finished();
    });
  }
  std::uint64_t tick() {
    return locked([&] {
      open_check();
      return session_->tick();
    });
  }
  double time_s() {
    return locked([&] {
      open_check();
      return session_->time_s();
    });
  }
  std::uint64_t tick_count() {
    return locked([&] {
      open_check();
      return session_->tick_count();
    });
  }
  std::string mode() const { return mode_ == hn::engine::RunMode::Kinematic ? "kinematic" : "physics"; }
  double control_period_s() {
    return locked([&] {
      open_check();
      return control_period_s_;
    });
  }
  std::shared_ptr<PyScenario> scenario() const { return scenario_; }

  /// f(session) under the lock, the GIL released, for python/sensor_bindings.cpp.
  void with_session(const std::function<void(hn::engine::RunSession&)>& f) {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    usable_check();
    session_->sense();
    f(*session_);
  }

 private:
  // The observation of this tick as plain values (built under the lock, turned into a dict after).
  struct Observation {
    std::uint64_t tick{0};
    double t_s{0.0};
    bool finished{false};
    std::vector<double> measured_positions, measured_headings, positions, headings, axles, wheel_speeds, velocities;
    std::vector<char> saturated;
    std::vector<std::pair<int, std::string>> contacts;  // (robot from 1, "robot 2" or a body name)
    double V{0.0};
  };

  // f() with the GIL released and the simulation's lock held; f returns plain C++ values.
  template <class F>
  auto locked(F&& f) -> decltype(f()) {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    return f();
  }

  // An (N, per_robot) or (N,) argument as N * per_robot doubles, each finite and within +-limit.
  std::vector<double> robot_values(const py::handle& value, std::size_t per_robot, const char* what,
                                   std::span<const char* const> parts, double limit, const char* unit) const {
    auto a = per_robot == 2 ? pairs_array(value, n_, what) : vector_array(value, n_, what);
    std::vector<double> v(a.data(), a.data() + per_robot * n_);
    args::check_robot_values(v, per_robot, what, parts, limit, unit);
    return v;
  }

  static py::object observation_item(const py::object& obs, const char* key) {
    try {
      return obs[key];
    } catch (const py::error_already_set& e) {
      if (!e.matches(PyExc_KeyError)) throw;
      throw py::key_error(std::string("obs has no \"") + key +
                          "\" (pass an observation dict, or None for the current one)");
    }
  }

  // Closed: nothing works. Failed: the run's records and reset() still do.
  void open_check() const {
    if (!session_) throw SimulationClosed("the simulation is closed");
  }
  void usable_check() const {
    open_check();
    if (session_->failed()) {
      throw hn::engine::RunAborted("the simulation failed earlier (" + session_->error() +
                                   "); call reset() to start again");
    }
  }
  void ended_check() {
    session_->sense();
    if (session_->finished()) {
      throw SimulationEnded("the simulation has ended at t = " + hn::common::run_file_number(session_->time_s()) +
                            " s (tick " + std::to_string(session_->tick()) + "); call reset() to start again");
    }
  }

  // One step by f() on the session; returns the next observation (taken under the same lock).
  template <class F>
  py::dict step_with(F&& f) {
    return observation_dict(locked([&] {
      usable_check();
      ended_check();
      f();  // RunAborted: the session is failed, the exception goes to Python
      external_ = external_ || !commanded_;
      commanded_ = false;
      return observe();
    }));
  }

  py::dict step_wheels(const std::vector<hn::controller::WheelSpeeds>& w) {
    return step_with([&] { session_->step(w); });
  }

  // The current observation (under the lock).
  Observation observe() {
    session_->sense();
    if (mode_ == hn::engine::RunMode::Kinematic) return kinematic_observation();
    const hn::engine::PhysicsRun& run = session_->simulation().run();
    const auto vec = [](std::span<const double> s) { return std::vector<double>(s.begin(), s.end()); };
    Observation o;
    o.tick = run.tick();
    o.t_s = run.time_s();
    o.finished = run.finished();
    o.measured_positions = vec(run.measured_positions());
    o.measured_headings = vec(run.measured_headings());
    o.positions = vec(run.true_positions());
    o.headings = vec(run.true_headings());
    o.axles = vec(run.axles());
    for (std::size_t i = 0; i < n_; ++i) {
      const hn::robots::RobotState st = run.world().robot(i).state();
      o.wheel_speeds.push_back(st.left.omega_radps);
      o.wheel_speeds.push_back(st.right.omega_radps);
      o.velocities.push_back(st.forward_speed_mps);
      o.velocities.push_back(st.yaw_rate_radps);
      o.saturated.push_back(run.saturated()[i] != 0);
    }
    for (const auto& [kind, a, b] : run.active_contacts()) {
      const bool rr = kind == static_cast<int>(hn::robots::PairKind::RobotRobot);
      o.contacts.emplace_back(static_cast<int>(a + 1),
                              rr ? "robot " + std::to_string(b + 1) : run.world().static_bodies()[b].name);
    }
    o.V = session_->metrics().last_V();
    return o;
  }

  // The observation of a kinematic run: the true poses are what the controller sees (no noise, no
  // delay), the wheels and velocities are those of the command applied over the last period.
  Observation kinematic_observation() const {
    const hn::engine::SampledKinematicRun& run = session_->kinematic().run();
    const auto pos = run.positions();
    const auto head = run.headings();
    Observation o;
    for (std::size_t i = 0; i < n_; ++i) {
      const auto& robot = session_->scenario().robots[i];
      double axle_x = 0.0, axle_y = 0.0;
      run.axle_position(i, axle_x, axle_y);
      o.axles.push_back(axle_x);
      o.axles.push_back(axle_y);
      const hn::controller::UnicycleCommand c = run.command().unicycle[i];
      const hn::controller::WheelSpeeds w =
          hn::controller::wheel_speeds(c, robot.body.wheel_radius_m, robot.body.axle_length_m);
      o.wheel_speeds.push_back(w.left_radps);
      o.wheel_speeds.push_back(w.right_radps);
      o.velocities.push_back(c.v_mps);
      o.velocities.push_back(c.omega_radps);
    }
    o.tick = run.tick();
    o.t_s = run.time_s();
    o.finished = run.finished();
    o.measured_positions.assign(pos.begin(), pos.end());
    o.measured_headings.assign(head.begin(), head.end());
    o.positions = o.measured_positions;
    o.headings = o.measured_headings;
    o.saturated.assign(n_, 0);
    o.V = session_->metrics().last_V();
    return o;
  }

  // The observation dict (with the GIL, without the lock).
  py::dict observation_dict(Observation&& o) const {
    const auto n = static_cast<py::ssize_t>(n_);
    py::dict d;
    d["tick"] = o.tick;
    d["t_s"] = o.t_s;
    d["finished"] = o.finished;
    d["measured_positions"] = owned_array(std::move(o.measured_positions), {n, 2});
    d["measured_headings"] = owned_array(std::move(o.measured_headings), {n});
    d["positions"] = owned_array(std::move(o.positions), {n, 2});
    d["headings"] = owned_array(std::move(o.headings), {n});
    d["axles"] = owned_array(std::move(o.axles), {n, 2});
    d["wheel_speeds"] = owned_array(std::move(o.wheel_speeds), {n, 2});
    d["velocities"] = owned_array(std::move(o.velocities), {n, 2});
    py::array_t<bool> sat(n);
    for (py::ssize_t i = 0; i < n; ++i) sat.mutable_at(i) = o.saturated[static_cast<std::size_t>(i)] != 0;
    d["saturated"] = sat;
    py::list contacts;
    for (const auto& [robot, other] : o.contacts) contacts.append(py::make_tuple(robot, args::text_str(other)));
    d["contacts"] = contacts;
    d["V"] = o.V;
    return d;
  }

  // The trajectory rows so far, plus the current poses when they are later than the last row.
  hn::engine::RunFolderContents current_log() const {
    const hn::engine::NumericTable& t = session_->trajectory();
    const bool physics = mode_ == hn::engine::RunMode::Physics;
    const hn::worlds::Scenario& sc = session_->scenario();
    const std::size_t n = n_;
    const std::size_t cols = t.columns.size();
    hn::engine::RunFolderContents log;
    log.scenario = sc;
    log.robot_count = n;
    log.logged_axle = physics;
    // A sample of P and heading; the axle as logged (physics: columns 7, 8) or P - L (cos, sin).
    auto sample = [&](std::size_t i, double x, double y, double th, const double* axle) {
      const double L = sc.robots[i].lookahead_m;
      return hn::engine::RobotSample{x, y, th, axle ? axle[0] : x - L * std::cos(th),
                                     axle ? axle[1] : y - L * std::sin(th)};
    };
    // Column indices of trajectory.csv: t_s robot x_m y_m theta_rad ... (physics: axle_x_m axle_y_m at 7, 8).
    const std::size_t rows = t.rows();
    for (std::size_t r = 0; r + n <= rows; r += n) {
      log.times_s.push_back(t.values[r * cols]);
      for (std::size_t i = 0; i < n; ++i) {
        const double* row = &t.values[(r + i) * cols];
        log.samples.push_back(sample(i, row[2], row[3], row[4], physics ? row + 7 : nullptr));
      }
    }
    const double now = session_->time_s();
    if (log.times_s.empty() || now > log.times_s.back() + 1e-12) {
      log.times_s.push_back(now);
      for (std::size_t i = 0; i < n; ++i) {
        if (physics) {
          const hn::engine::PhysicsRun& run = session_->simulation().run();
          const double* axle = run.axles().data() + 2 * i;
          log.samples.push_back(
              sample(i, run.true_positions()[2 * i], run.true_positions()[2 * i + 1], run.true_headings()[i], axle));
        } else {
          const hn::engine::SampledKinematicRun& run = session_->kinematic().run();
          log.samples.push_back(
              sample(i, run.positions()[2 * i], run.positions()[2 * i + 1], run.headings()[i], nullptr));
        }
      }
    }
    return log;
  }

  // Prints the live page's address once and stops its server at interpreter exit (atexit; a
  // Simulation still alive then is not freed before the interpreter's end otherwise).
  void announce_live() {
    py::module_ sys = py::module_::import("sys");
    sys.attr("stdout").attr("write")("hybridnav: live view at " + live_->url() +
                                     " (Simulation(live=True): open it in a browser)\n");
    sys.attr("stdout").attr("flush")();
    std::weak_ptr<hn::view::LiveView> weak = live_;
    py::module_::import("atexit").attr("register")(py::cpp_function([weak] {
      if (auto view = weak.lock()) {
        py::gil_scoped_release nogil;
        view->close(false, std::chrono::milliseconds(500));
      }
    }));
  }

  std::shared_ptr<PyScenario> scenario_;
  hn::engine::RunMode mode_{hn::engine::RunMode::Physics};
  std::shared_ptr<hn::view::LiveView> live_;  // before session_: outlives the session, which observes into it
  std::unique_ptr<hn::engine::RunSession> session_;
  std::size_t n_{0};              // robots (fixed at construction)
  double control_period_s_{0.0};  // s
  mutable std::mutex mutex_;      // taken only without the GIL (locked())
  bool commanded_{false};         // controller_command ran in this tick
  bool external_{false};          // some tick was commanded without the scenario's controller
};

void set_error_with_text(PyObject* type, const std::string& text) { PyErr_SetObject(type, args::text_str(text).ptr()); }

}  // namespace

PYBIND11_MODULE(_hybridnav, m) {  // the extension of the package hybridnav (python/hybridnav/__init__.py)
  m.doc() =
      "hybridnav: physics simulation of differential-drive robot teams (Bullet) with the hybrid navigation "
      "controller; scenario loading, whole runs and a step-by-step Simulation (docs/python.md).";

  py::handle value_error = PyExc_ValueError;
  py::handle runtime_error = PyExc_RuntimeError;
  g_scenario_error =
      PyErr_NewExceptionWithDoc("hybridnav.ScenarioError",
                                "A scenario has errors; the message lists each as "
                                "file:line:col: error: key.path: message. .diagnostics has them as dicts.",
                                value_error.ptr(), nullptr);
  g_simulation_ended =
      PyErr_NewExceptionWithDoc("hybridnav.SimulationEnded", "A command was given after the final tick (call reset()).",
                                runtime_error.ptr(), nullptr);
  g_run_failed = PyErr_NewExceptionWithDoc("hybridnav.RunFailed",
                                           "The run failed inside the engine (e.g. a controller returned a non-finite "
                                           "velocity); every later step or controller_command raises it too until "
                                           "reset().",
                                           runtime_error.ptr(), nullptr);
  g_simulation_closed = PyErr_NewExceptionWithDoc(
      "hybridnav.SimulationClosed", "The simulation is closed (close() or a with block); create a new one.",
      runtime_error.ptr(), nullptr);
  m.attr("ScenarioError") = py::handle(g_scenario_error);
  m.attr("SimulationEnded") = py::handle(g_simulation_ended);
  m.attr("RunFailed") = py::handle(g_run_failed);
  m.attr("SimulationClosed") = py::handle(g_simulation_closed);

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hn::worlds::ScenarioError& e) {
      py::gil_scoped_acquire gil;
      py::list diags;
      for (const auto& d : e.diagnostics()) {
        py::dict item;
        item["file"] = args::text_str(d.location.file);
        item["line"] = d.location.line;
        item["column"] = d.location.column;
        item["key_path"] = args::text_str(d.key_path);
        item["message"] = args::text_str(d.message);
        item["text"] = args::text_str(d.format());
        diags.append(item);
      }
      py::object exc = py::reinterpret_borrow<py::object>(g_scenario_error)(args::text_str(e.what()));
      exc.attr("diagnostics") = diags;
      PyErr_SetObject(g_scenario_error, exc.ptr());
    } catch (const SimulationEnded& e) {
      set_error_with_text(g_simulation_ended, e.what());
    } catch (const SimulationClosed& e) {
      set_error_with_text(g_simulation_closed, e.what());
    } catch (const hn::engine::RunAborted& e) {
      set_error_with_text(g_run_failed, e.what());
    } catch (const hn::common::OutputError& e) {
      // OSError(errno, message, filename): a full disk is ENOSPC as in Python's own I/O.
      py::gil_scoped_acquire gil;
      py::object exc = py::reinterpret_borrow<py::object>(PyExc_OSError)(e.error_number(), args::text_str(e.what()),
                                                                         args::text_str(e.path().string()));
      PyErr_SetObject(PyExc_OSError, exc.ptr());
    } catch (const hn::common::FolderBusy& e) {
      set_error_with_text(PyExc_RuntimeError, e.what());
    } catch (const hn::engine::RunFolderRefused& e) {
      set_error_with_text(PyExc_ValueError, e.what());
    } catch (const hn::pictures::PictureInputError& e) {
      set_error_with_text(PyExc_ValueError, e.what());
    } catch (const hn::engine::RunFolderError& e) {
      set_error_with_text(PyExc_ValueError, e.what());
    } catch (const std::invalid_argument& e) {
      set_error_with_text(PyExc_ValueError, e.what());
    } catch (const std::logic_error& e) {
      set_error_with_text(PyExc_RuntimeError, e.what());
    }
  });

  py::class_<PyScenario, std::shared_ptr<PyScenario>>(m, "Scenario",
                                                      "A loaded and checked scenario (hybridnav.load_scenario).")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario.name; })
      .def_property_readonly("path", [](const PyScenario& s) { return s.path; })
      .def_property_readonly("seed", [](const PyScenario& s) { return s.scenario.seed; })
      .def_property_readonly("robot_count", [](const PyScenario& s) { return s.scenario.robots.size(); })
      .def_property_readonly("duration_s", [](const PyScenario& s) { return s.scenario.timing.duration_s; })
      .def_property_readonly("control_period_s", [](const PyScenario& s) { return s.scenario.timing.control_period_s; })
      .def_property_readonly("snapshot_times_s", [](const PyScenario& s) { return s.scenario.snapshots.times_s; })
      .def_property_readonly("warnings", [](const PyScenario& s) { return s.scenario.load_warnings; })
      .def_property_readonly("lookahead_m",
                             [](const PyScenario& s) {
                               std::vector<double> l;
                               for (const auto& r : s.scenario.robots) l.push_back(r.lookahead_m);
                               return l;
                             })
      .def(
          "yaml", [](const PyScenario& s) { return hn::worlds::emit_scenario(s.scenario); },
          "The whole resolved scenario as YAML (every default written out).")
      .def("__repr__", [](const PyScenario& s) {
        return "<hybridnav.Scenario '" + s.scenario.name + "' from " + s.path + ": " +
               std::to_string(s.scenario.robots.size()) + " robots, " +
               hn::common::run_file_number(s.scenario.timing.duration_s) + " s>";
      });

  m.def(
      "load_scenario",
      [](const py::object& path, const std::optional<py::dict>& overrides) {
        const std::string p = args::path_arg(path, "path");
        const auto o = to_overrides(overrides);
        py::gil_scoped_release nogil;
        return load(p, o);
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Loads a scenario file with the strict checks of `hybridnav validate --schema-only`. overrides maps key paths to "
      "YAML text, as `--set` (e.g. {\"timing.duration_s\": \"20\"}). Raises ScenarioError.");

  // The same from YAML text: an overload taking text= (keyword only) instead of a path.
  m.def(
      "load_scenario",
      [](const std::string& text, const std::optional<py::dict>& overrides, const std::string& name) {
        const auto o = to_overrides(overrides);
        py::gil_scoped_release nogil;
        return load_text(text, name, o);
      },
      py::kw_only(), py::arg("text"), py::arg("overrides") = py::none(), py::arg("name") = "<text>",
      "Loads a scenario from YAML text with the same checks; its errors say name:line:col (\"<text>\" unless name= "
      "is given), and Scenario.path is that name. Raises ScenarioError.");

  m.def(
      "validate",
      [](const py::object& path, const std::optional<py::dict>& overrides) {
        const std::string p = args::path_arg(path, "path");
        const auto o = to_overrides(overrides);
        std::shared_ptr<PyScenario> s;
        {
          py::gil_scoped_release nogil;
          s = load(p, o);
          const hn::engine::ControllerSetup& setup = s->controller_setup();
          (void)setup;
          hn::robots::validate_config(hn::engine::physics_config(s->scenario));
        }
        py::dict d;
        d["scenario"] = s;
        std::vector<std::string> warnings = s->scenario.load_warnings;
        for (const auto& w : s->setup->feasibility.warnings) warnings.push_back(p + ": warning: " + w);
        d["warnings"] = warnings;
        return d;
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "The checks of `hybridnav validate`: the file, then the controller (Algorithm 1, the exact identity checks, "
      "feasibility) and the physics world. Returns {'scenario', 'warnings'}; raises ScenarioError or ValueError.");

  m.def(
      "read_summary",
      [](const py::object& path) {
        const std::string p = args::path_arg(path, "path");
        hn::engine::RunSummary s;
        {
          py::gil_scoped_release nogil;
          s = hn::engine::read_run_summary(p);
        }
        return summary_dict(s);
      },
      py::arg("path"),
      "Reads a run folder's summary.json strictly, as `hybridnav merge` does (docs/outputs.md's key tables), and "
      "returns its dict. Raises RuntimeError naming the file and the key for an unknown key, a wrong type or a "
      "missing required key.");

  m.def(
      "run", &run, py::arg("scenario"), py::arg("mode") = "physics", py::arg("out") = py::none(),
      py::arg("force") = false, py::arg("time_limit_s") = 0.0,
      "Runs a scenario (a Scenario or a path) as `hybridnav run` does. Returns a dict: ok, error, summary (the "
      "summary.json dict), trajectory ({column: array}, the trajectory.csv columns), events ({t_s, kind, detail}), "
      "series ({t_s, V, min_pair_distance_m} at every observation) and snapshots (files written). Writes a run folder "
      "(with snapshots) only when out is given.");

  py::class_<PySimulation>(
      m, "Simulation", "A physics run stepped tick by tick: your controller sets the wheel speeds (docs/python.md).")
      .def(py::init(
               [](const py::object& scenario, const py::object& mode, const py::object& seed, const py::object& live) {
                 return std::make_unique<PySimulation>(scenario_arg(scenario), mode, seed, live);
               }),
           py::arg("scenario"), py::arg("mode") = "physics", py::arg("seed") = py::none(), py::kw_only(),
           py::arg("live") = false)
      .def("reset", &PySimulation::reset, "Starts the run again from t = 0 (same seed); returns the first observation.")
      .def("step", &PySimulation::step, py::arg("wheel_speeds"),
           "Applies wheel speeds (N, 2) [left, right] rad/s for one control tick; returns the next observation.")
      .def("step_unicycle", &PySimulation::step_unicycle, py::arg("v"), py::arg("omega"),
           "Applies (v m/s, omega rad/s) per robot (arrays of N) through each robot's wheel radius and axle.")
      .def("step_single_integrator", &PySimulation::step_single_integrator, py::arg("u"),
           "Applies velocities of the points P (N, 2) m/s through (26) at the measured headings and the lookahead.")
      .def("controller_command", &PySimulation::controller_command, py::arg("obs") = py::none(),
           "The scenario's controller's wheel speeds (N, 2) rad/s at obs (default: the current measured poses); the "
           "next step adopts its new state.")
      .def("observation", &PySimulation::observation, "The current observation (as step returns it).")
      .def("summary", &PySimulation::summary, "The summary.json dict of the run so far.")
      .def("trajectory", &PySimulation::trajectory, "The trajectory.csv rows so far as {column: array}.")
      .def("events", &PySimulation::events, "The events so far as {t_s, kind, detail}.")
      .def("series", &PySimulation::series, "V and the least pair distance at every tick so far.")
      .def("snapshot", &PySimulation::snapshot, py::arg("path"), py::arg("size") = py::none(),
           "Writes a PNG of the arena now (trails from the logged trajectory); size (w, h) px defaults to the "
           "scenario's. Returns the path.")
      .def("write_run", &PySimulation::write_run, py::arg("out"), py::arg("force") = false,
           "Writes the run so far as a run folder (scenario.yaml, trajectory.csv, events.csv, summary.json), as "
           "`hybridnav run --out` does; `hybridnav render` draws it. Refuses a non-empty folder unless force.")
      .def("close", &PySimulation::close, "Frees the simulation; later calls raise SimulationClosed.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](PySimulation& s, py::args) { s.close(); })
      .def_property_readonly("robot_count", &PySimulation::robots)
      .def_property_readonly("closed", &PySimulation::closed)
      .def_property_readonly("finished", &PySimulation::finished)
      .def_property_readonly("tick", &PySimulation::tick, "The current tick (0 at reset).")
      .def_property_readonly("time_s", &PySimulation::time_s)
      .def_property_readonly("tick_count", &PySimulation::tick_count, "The final tick's index.")
      .def_property_readonly("control_period_s", &PySimulation::control_period_s)
      .def_property_readonly("mode", &PySimulation::mode, "\"physics\" or \"kinematic\" (always the sampled loop).")
      .def_property_readonly("scenario", &PySimulation::scenario)
      .def_property_readonly("live_url", &PySimulation::live_url,
                             "live=True: the live page's address (http://127.0.0.1:PORT/), else None.");

  hn::python::register_sensor_bindings(
      m, m.attr("Simulation"), [](py::handle self, const auto& f) { self.cast<PySimulation&>().with_session(f); });
}
