"""hybridnav.robotarium: the Robotarium simulator's API (rps V2.0.0's ``rps.robotarium``) over
hybridnav's simulations.

A Robotarium script runs here with one line changed::

    import rps.robotarium as robotarium        # before
    from hybridnav import robotarium           # after

and keeps importing ``rps.utilities`` (barrier certificates, controllers, transformations, graphs)
from wherever rps is installed. ``Robotarium(...)`` takes rps's keywords with rps's defaults, checks
and messages, and these of hybridnav:

- ``mode="physics"`` (default): the Bullet GRITSbots (docs/physics.md), stepped by
  hybridnav.Simulation; ``"kinematic"``: hybridnav's sampled unicycle (exact arcs between ticks);
  ``"robotarium"``: forward Euler exactly as rps steps it, sensors and random draws included, so a
  script gives rps's poses.
- ``scenario=``: a scenario file or YAML text whose noise, delay, ground, calibration errors, pushes
  and obstacles apply (physics and kinematic modes); its robots are replaced by the script's,
  commanded from Python (``controller.type: external``).
- ``physical_obstacles=True``: rps's line-segment ``obstacles`` are also walls of the Bullet world
  (by default they are seen by the range sensors only, as in rps).
- ``seed=``: the run's seed (hybridnav's noise streams and the sensors' noise outside robotarium
  mode; numpy's global generator is never touched).
- ``show_figure=True`` on a machine without a display (neither ``DISPLAY`` nor ``WAYLAND_DISPLAY``
  set): the live page of ``hybridnav run --live`` instead of a window (``Simulation(live=True)``;
  its address is printed, ``r.live_url`` holds it); with a display, rps's matplotlib figure.
- ``out=``: a run folder written at ``debug()`` (or ``save()``), as ``hybridnav run`` writes it,
  so that ``hybridnav render`` draws it (robotarium mode: through a kinematic Simulation with
  ``kinematic.integrator: robotarium`` stepped alongside).

docs/robotarium.md says what differs between the modes.
"""

import math
import os
import time
import warnings

import numpy as np

from . import _hybridnav
from . import robotarium_init as _init

MODES = ("physics", "kinematic", "robotarium")


def _step_limit():
    """HYBRIDNAV_ROBOTARIUM_MAX_STEPS: the steps after the initialization a script may take (0 or
    unset: no limit)."""
    text = os.environ.get("HYBRIDNAV_ROBOTARIUM_MAX_STEPS", "")
    try:
        return max(0, int(text)) if text else 0
    except ValueError:
        raise ValueError(f"HYBRIDNAV_ROBOTARIUM_MAX_STEPS must be a whole number of steps, got {text!r}") from None


class StepLimitReached(SystemExit):
    """Raised by step() once HYBRIDNAV_ROBOTARIUM_MAX_STEPS steps were taken after the
    initialization (exit status 0: the script is cut short on purpose; debug() has reported)."""


class Robotarium:
    """The Robotarium (rps V2) over hybridnav: get_poses, set_velocities, step, debug and the sensors.

    Poses are 3 x N: x, y (m) of the wheel axle's midpoint and the heading theta (rad), as rps
    defines them; velocities are 2 x N: v (m/s) and omega (rad/s).
    """

    # The Robotarium's constants (rps V2, ARobotarium.m).
    TIME_STEP = 0.033                      # s
    MAX_LINEAR_VELOCITY = 0.2              # m/s
    ROBOT_DIAMETER = 0.11                  # m
    WHEEL_RADIUS = 0.016                   # m
    BASE_LENGTH = 0.11                     # m
    COLLISION_DIAMETER = 0.135             # m
    COLLISION_OFFSET = 0.025               # m, ahead of the axle
    BOUNDARIES = np.array([-1.6, 1.6, -1.0, 1.0])  # m: x_min, x_max, y_min, y_max
    CENTER_OFFSET = 0.01                   # m, where a robot's circle is for the range sensors
    DISTANCE_SENSOR_ERROR = 0.03           # fraction of the distance (standard deviation)
    DISTANCE_SENSOR_DROPOUT_PROB = 0.035
    DISTANCE_SENSOR_OUTLIER_PROB = 0.014
    DISTANCE_SENSOR_RANGE = 1.2            # m
    DISTANCE_SENSORS_ORIENTATION = np.array([   # body frame: x m, y m, direction rad
        [-0.04, 0.0, 0.04, 0.05, 0.04, 0.0, -0.04],
        [0.04, 0.06, 0.05, 0.0, -0.05, -0.06, -0.04],
        [math.pi, math.pi / 2, math.pi / 4, 0.0, -math.pi / 4, -math.pi / 2, -math.pi],
    ])
    ENCODER_COUNTS_PER_REVOLUTION = 28
    MOTOR_GEAR_RATIO = 100.37
    IMU_ORIENTATION = np.array([0.0594 - 0.00319, 0.0344628 - 0.0475, 0.0])  # m from the axle, rad
    ENCODER_NOISE_STD = 0.25               # counts
    ACCELEROMETER_NOISE_STDS = np.array([0.012929, 0.012127, 0.052979])  # m/s^2
    GYRO_NOISE_STDS = np.array([0.001663, 0.001216, 0.002372])           # rad/s
    MAGNETOMETER_NOISE_STDS = np.array([3.275843, 2.365798, 5.232685])   # uT
    MAGNETOMETER_Z_AVG = -39.8594          # uT
    MAGNETOMETER_XY_AVG = 6.0712           # uT
    ORIENTATION_NOISE_STD = 0.310830       # degrees
    MAX_WHEEL_VELOCITY = MAX_LINEAR_VELOCITY / WHEEL_RADIUS
    MAX_ANGULAR_VELOCITY = 2.0 * (WHEEL_RADIUS / ROBOT_DIAMETER) * (MAX_LINEAR_VELOCITY / WHEEL_RADIUS)

    _RPS_KEYS = ("number_of_robots", "show_figure", "initial_conditions", "use_distance_sensors", "obstacles",
                 "sim_in_real_time", "skip_initialization", "show_arena_boundaries", "show_robot_patches",
                 "show_distance_endpoints", "show_distance_rays", "show_obstacles")
    _OWN_KEYS = ("mode", "scenario", "seed", "out", "force", "physical_obstacles")

    def __init__(self, **kwargs):
        unknown = sorted(set(kwargs) - set(self._RPS_KEYS) - set(self._OWN_KEYS))
        if unknown:
            # rps ignores unknown keywords; say so rather than fail, as a drop-in must run the script.
            warnings.warn(f"Robotarium: unknown keyword(s) {', '.join(unknown)} ignored (as rps does)", stacklevel=2)
        number_of_robots = kwargs.get("number_of_robots", -1)
        show_figure = kwargs.get("show_figure", False)
        initial_conditions = kwargs.get("initial_conditions", np.array([]))
        use_distance_sensors = kwargs.get("use_distance_sensors", False)
        obstacles = kwargs.get("obstacles", None)
        sim_in_real_time = kwargs.get("sim_in_real_time", True)
        skip_initialization = kwargs.get("skip_initialization", False)
        self.show_obstacles = kwargs.get("show_obstacles", True)
        self.show_arena_boundaries = kwargs.get("show_arena_boundaries", True)
        self.show_robot_patches = kwargs.get("show_robot_patches", True)
        self.show_distance_endpoints = kwargs.get("show_distance_endpoints", True)
        self.show_distance_rays = kwargs.get("show_distance_rays", False)
        self.mode = kwargs.get("mode", "physics")
        self.seed = kwargs.get("seed", None)
        self._out = kwargs.get("out", None)
        self._force = bool(kwargs.get("force", False))
        self._physical_obstacles = bool(kwargs.get("physical_obstacles", False))

        assert isinstance(number_of_robots, int), f"NumberOfRobots must be an integer. Received type {type(number_of_robots).__name__}."
        assert isinstance(show_figure, bool), f"ShowFigure must be a boolean. Received type {type(show_figure).__name__}."
        assert isinstance(sim_in_real_time, bool), f"SimInRealTime must be a boolean. Received type {type(sim_in_real_time).__name__}."
        assert isinstance(use_distance_sensors, bool), f"UseDistanceSensors must be a boolean. Received type {type(use_distance_sensors).__name__}."
        assert isinstance(initial_conditions, np.ndarray), f"InitialConditions must be a numpy ndarray. Received type {type(initial_conditions).__name__}."
        if self.mode not in MODES:
            raise ValueError(f'mode must be "physics", "kinematic" or "robotarium", got {self.mode!r}')
        if self.seed is not None and (not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0):
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        if obstacles is not None:
            obstacles = np.asarray(obstacles, dtype=float)
            if obstacles.size and (obstacles.ndim != 3 or obstacles.shape[1:] != (2, 2)):
                raise ValueError(f"obstacles must be an M x 2 x 2 array of line segments (start, end), got shape {obstacles.shape}")

        # The start on the chargers and, unless given, random initial conditions: the same draws as rps.
        b = self.BOUNDARIES
        initial_poses = _init.charger_poses(number_of_robots, width=b[1] - b[0] - self.ROBOT_DIAMETER,
                                            height=b[3] - b[2] - self.ROBOT_DIAMETER)
        if initial_conditions.size == 0:
            initial_conditions = _init.random_poses(number_of_robots, spacing=0.5, width=2.75, height=1.75)
        assert 0 <= number_of_robots <= 50, "Number of robots must be >= 0 and <= 50"
        initial_conditions = np.asarray(initial_conditions, dtype=float)
        if initial_conditions.shape != (3, number_of_robots):
            raise ValueError(f"InitialConditions must be 3 x {number_of_robots} (x; y; theta per robot), got shape "
                             f"{initial_conditions.shape}")

        N = number_of_robots
        self.number_of_robots = N
        self.show_figure = show_figure
        self.obstacles = obstacles
        self._velocities = np.zeros((2, N))
        self._velocities_old = np.zeros((2, N))
        self._distances = np.full((7, N), np.nan)
        self._distance_endpoints = np.full((2, 7, N), np.nan)
        self._accelerations = np.zeros((3, N))
        self._orientations = np.zeros(N)
        self._magnetic_fields = np.zeros((3, N))
        self._gyros = np.zeros((3, N))
        self._initial_encoders = np.zeros((2, N))
        self._encoders = np.zeros((2, N))
        self._pairs = np.triu_indices(N, 1)
        self._leds = np.zeros((3, N))
        self._distance_sensors_enabled = use_distance_sensors
        self._sim_in_real_time = sim_in_real_time
        self._called_step_already = True
        self._checked_poses_already = False
        self._errors = {}
        self._iteration = 0
        self._max_steps = _step_limit()
        self._closed = False
        self.initializing = True

        start = initial_conditions.copy() if skip_initialization else initial_poses.astype(float)
        self._poses = start.copy()
        self._sim = None
        self._recorder = None
        self._run_dir = None
        live = show_figure and not _has_display()  # the live page instead of a window
        if self.mode != "robotarium":
            self._sim = self._make_simulation(start, kwargs.get("scenario", None), self.mode, live=live)
            self._observe(self._sim.reset())
        elif self._out is not None or live:
            # out= or the live page in robotarium mode: a kinematic Simulation with kinematic.integrator
            # robotarium (rps's Euler in C++) takes the same commands alongside, for the run folder and
            # the page; the poses stay numpy's.
            self._recorder = self._make_simulation(start, None, "kinematic", integrator="robotarium", live=live)
            self._recorder.reset()
        if self.mode == "robotarium" and kwargs.get("scenario", None) is not None:
            warnings.warn("Robotarium: mode=\"robotarium\" steps rps's ideal unicycle; the scenario is not used", stacklevel=2)
        self._figure = _Figure(self) if show_figure else None
        self._previous_render_time = time.time()

        if not skip_initialization:
            self.initialize(initial_conditions)
        self.initializing = False
        self._init_iterations = self._iteration

    # ---- rps's API -------------------------------------------------------------------------------

    def initialize(self, initial_conditions):
        """Drives the robots from the chargers to initial_conditions (3 x N) as the Robotarium does
        before every experiment: a pose controller under the unicycle barrier certificate, with
        random waypoints for robots that stay stuck. In robotarium mode rps's own controller and
        barrier are used when rps is importable (cvxopt's inexact QP solutions cannot be reproduced
        otherwise); else, and in the other modes, hybridnav's (robotarium_init)."""
        print(f"Initializing {self.number_of_robots} robots to initial conditions...")
        barrier, controller, arrived = self._initialization_tools()
        x = self.get_poses()
        step = 0
        deadlock_steps = 5 * 30
        deadlock_epsilon = 0.1
        n = self.number_of_robots
        timers = np.zeros(n, dtype=int)
        last_poses = x.copy()
        waypointing = np.zeros(n, dtype=bool)
        waypoints = _init.random_poses(n, spacing=0.4, width=2.75, height=1.75) if n > 0 else np.zeros((3, 0))
        b = self.BOUNDARIES

        def random_waypoint(pose):
            return np.array([np.random.uniform(low=min(pose[0] + 0.25, b[1]), high=max(pose[0] - 0.25, b[0])),
                             np.random.uniform(low=min(pose[1] + 0.25, b[3]), high=max(pose[1] - 0.25, b[2])),
                             np.random.uniform(low=-np.pi, high=np.pi)])

        self.step()
        while not arrived(x, initial_conditions)[0]:
            x = self.get_poses()
            dxu = controller(x, initial_conditions)
            done = arrived(x, initial_conditions)[1]
            for i in np.arange(n)[~np.isin(np.arange(n), done)]:
                moved = np.linalg.norm(last_poses[:2, i] - x[:2, i])
                if waypointing[i]:
                    dxu[:, i] = controller(x[:, i].reshape(-1, 1), waypoints[:, i].reshape(-1, 1)).squeeze(1)
                    if moved > 0.1:
                        waypointing[i] = False
                    elif step - timers[i] > deadlock_steps:
                        waypoints[:, i] = random_waypoint(x[:, i])
                        timers[i] = step
                elif step - timers[i] > deadlock_steps and moved < deadlock_epsilon:
                    waypointing[i] = True
                    waypoints[:, i] = random_waypoint(x[:, i])
                    timers[i] = step
                elif moved > deadlock_epsilon or np.linalg.norm(
                        controller(x[:, i].reshape(-1, 1), initial_conditions[:, i].reshape(-1, 1)).squeeze(1)) <= 0.1:
                    timers[i] = step
                    last_poses[:, i] = x[:, i].copy()
            step += 1
            self.set_velocities(np.arange(n), barrier(dxu, x))
            self.step()
        print("At initial conditions... Starting Experiment")

    def get_poses(self):
        """The poses (3 x N: x m, y m, theta rad; the axle midpoint and heading). Once per step."""
        assert not self._checked_poses_already, "Can only call get_poses() once per call of step()!"
        self._called_step_already = False
        self._checked_poses_already = True
        return self._poses.copy()

    def set_velocities(self, ids, velocities):
        """Sets (v m/s; omega rad/s) of the robots ids (velocities 2 x len(ids)); applied at step()."""
        assert velocities.shape[1] <= self.number_of_robots, (
            f"Column count of velocities ({velocities.shape[1]}) must be <= number_of_robots ({self.number_of_robots})")
        self._velocities[:, ids] = velocities

    def step(self):
        """Counts the checks, thresholds the wheels and advances one TIME_STEP."""
        assert not self._called_step_already, "Make sure you call get_poses before calling step()!"
        if not self.initializing and self._max_steps and self._iteration_after_init() >= self._max_steps:
            print(f"HYBRIDNAV_ROBOTARIUM_MAX_STEPS={self._max_steps}: the script is stopped after that many steps")
            self.debug()
            raise StepLimitReached(0)
        self._called_step_already = True
        self._checked_poses_already = False
        wheels = self._uni_to_diff(self._velocities)
        self._errors = self._validate(self._errors, wheels)
        self._iteration += 1
        self._velocities = self._threshold(wheels)
        if self.mode == "robotarium":
            self._velocities_old = self._velocities.copy()  # as rps: its accelerations see no change
            self._euler_step()
            if self._recorder is not None:
                self._recorder.step_unicycle(self._velocities[0], self._velocities[1])
            self._sense_as_rps()
        else:
            self._observe(self._sim.step_unicycle(self._velocities[0], self._velocities[1]))
        if self._figure is not None:
            self._figure.draw()
        if self._sim_in_real_time:
            while time.time() - self._previous_render_time < self.TIME_STEP:
                time.sleep(0.001)
            self._previous_render_time = time.time()

    _init_iterations = 0

    def _iteration_after_init(self):
        return self._iteration - self._init_iterations

    def debug(self):
        """Prints rps's end-of-run report of the counted checks; writes the run folder (out=)."""
        elapsed = self._iteration * self.TIME_STEP
        print(f"Your simulation took approximately {elapsed:.2f} real seconds to execute.\n")
        too_close = self._errors.get("robots_too_close", 0)
        outside = self._errors.get("robots_outside_boundaries", 0)
        actuator = self._errors.get("exceeded_actuator_limits", 0)
        if too_close + outside == 0 and actuator == 0:
            print("No errors or warnings in your simulation!  Your script will run on the Robotarium!\n")
        elif too_close + outside == 0:
            print("No hard errors detected, your script will run on the Robotarium!\n")
            print(f"WARNING: {actuator} out of {self._iteration} (~{100 * actuator / max(self._iteration, 1):.0f}%) "
                  "timesteps had velocity command(s) exceed actuator limits.\n"
                  "         A large percentage of exceeded actuator commands will cause noticeable\n"
                  "         differences between this simulation and the physical Robotarium.")
        else:
            print("Errors detected, your script will NOT run on the Robotarium!\n")
            print("Errors:")
            if too_close:
                print(f"\t Simulation had {too_close} time steps where robots were too close (potential collision).")
            if outside:
                print(f"\t Simulation had {outside} time steps where robots were outside boundaries.")
            print("\nPlease fix the noted errors in your simulation; otherwise, your experiment will be rejected.")
        if self.mode == "physics" and self._sim is not None:
            s = self._sim.summary()
            print(f"hybridnav physics: {s.get('contacts_robot_robot', 0)} robot-robot and "
                  f"{s.get('contacts_robot_obstacle', 0)} robot-wall contacts, least body distance "
                  f"{_metres(s.get('min_body_distance_m'))}")
        self.save()

    def robot_colormap(self):
        import matplotlib.pyplot as plt
        return plt.get_cmap("tab20")

    def get_distances(self):
        """The 7 range sensors of every robot (7 x N, m; -1: nothing in range or a dropout)."""
        if self._sim is not None and self._distance_sensors_enabled:
            return self._sim_distances().copy()
        return self._distances.copy()

    def get_distance_endpoints(self):
        """Where each range reading ends (2 x 7 x N, m; NaN without a reading)."""
        if self._sim is not None and self._distance_sensors_enabled:
            return self._endpoints(self._sim_distances())
        return self._distance_endpoints.copy()

    def get_accelerations(self):
        """The IMU's accelerometer (3 x N, m/s^2, gravity included)."""
        return self._sim.get_accelerations() if self._sim is not None else self._accelerations.copy()

    def get_orientations(self):
        """The IMU's heading (N, degrees in [0, 360))."""
        return self._sim.get_orientations() if self._sim is not None else self._orientations.copy()

    def get_magnetic_fields(self):
        """The magnetometer (3 x N, uT)."""
        return self._sim.get_magnetic_fields() if self._sim is not None else self._magnetic_fields.copy()

    def get_gyros(self):
        """The gyroscope (3 x N, rad/s)."""
        return self._sim.get_gyros() if self._sim is not None else self._gyros.copy()

    def get_encoders(self):
        """Wheel encoder counts since the start (2 x N: left, right)."""
        if self._sim is not None:
            return self._sim.get_encoders()
        return np.int32(self._encoders) - np.int32(self._initial_encoders)

    # ---- hybridnav's additions -------------------------------------------------------------------

    @property
    def errors(self):
        """The counted checks so far: {'robots_too_close', 'robots_outside_boundaries',
        'exceeded_actuator_limits': steps}, only those that fired."""
        return dict(self._errors)

    @property
    def simulation(self):
        """The hybridnav.Simulation underneath (None in robotarium mode)."""
        return self._sim

    @property
    def live_url(self):
        """The live page's address (show_figure=True without a display), else None."""
        sim = self._sim if self._sim is not None else self._recorder
        return sim.live_url if sim is not None else None

    @property
    def run_dir(self):
        """The run folder written by save() (None until then)."""
        return self._run_dir

    def save(self, out=None, force=None):
        """Writes the run so far as a run folder (out=, or the constructor's) and returns its path;
        nothing without one."""
        out = out if out is not None else self._out
        if out is None:
            return None
        force = self._force if force is None else force
        self._run_dir = os.fspath(out)
        sim = self._sim if self._sim is not None else self._recorder
        if sim is None:
            raise ValueError("save() in robotarium mode needs out= at construction (its recording starts there)")
        sim.write_run(self._run_dir, force=force)
        return self._run_dir

    # ---- internals -------------------------------------------------------------------------------

    def _initialization_tools(self):
        if self.mode == "robotarium":
            try:
                from rps.utilities.barrier_certificates import create_uni_barrier_certificate
                from rps.utilities.controllers import create_pose_controller_hybrid
                from rps.utilities.misc import create_at_pose
                return (create_uni_barrier_certificate(),
                        create_pose_controller_hybrid(angular_velocity_limit=np.pi / 3.0, position_epsilon=0.03,
                                                      position_error=0.05, rotation_error=0.1),
                        create_at_pose(position_error=0.05, rotation_error=0.2))
            except ImportError:
                pass
        return (_init.uni_barrier(),
                _init.pose_controller(angular_limit=np.pi / 3.0, position_epsilon=0.03, position_error=0.05,
                                      rotation_error=0.1),
                _init.at_pose(position_error=0.05, rotation_error=0.2))

    def _validate(self, errors, wheels):
        """rps's checks on the poses before the step and the wheel speeds commanded (2 x N rad/s)."""
        if self.initializing:
            return errors
        p = self._true_poses if self._sim is not None else self._poses
        b = self.BOUNDARIES
        if np.any((p[0] < b[0]) | (p[0] > b[1]) | (p[1] < b[2]) | (p[1] > b[3])):
            errors["robots_outside_boundaries"] = errors.get("robots_outside_boundaries", 0) + 1
        # rps counts every pair too close (its centres COLLISION_OFFSET ahead) once per step.
        cx = p[0] + self.COLLISION_OFFSET * np.cos(p[2])
        cy = p[1] + self.COLLISION_OFFSET * np.sin(p[2])
        i, j = self._pairs
        dx, dy = cx[i] - cx[j], cy[i] - cy[j]
        close = int(np.count_nonzero(np.sqrt(dx * dx + dy * dy) <= self.COLLISION_DIAMETER))
        if close:
            errors["robots_too_close"] = errors.get("robots_too_close", 0) + close
        if np.any(np.abs(wheels) > self.MAX_WHEEL_VELOCITY):
            errors["exceeded_actuator_limits"] = errors.get("exceeded_actuator_limits", 0) + 1
        return errors

    def _uni_to_diff(self, dxu):
        """(v m/s; omega rad/s) -> (left; right) wheel speeds (rad/s), 2 x N."""
        r, l = self.WHEEL_RADIUS, self.BASE_LENGTH
        out = np.empty((2, dxu.shape[1]))
        np.multiply(1 / (2 * r), 2 * dxu[0] - l * dxu[1], out=out[0])
        np.multiply(1 / (2 * r), 2 * dxu[0] + l * dxu[1], out=out[1])
        return out

    def _diff_to_uni(self, dxdd):
        """(left; right) wheel speeds (rad/s) -> (v m/s; omega rad/s), 2 x N."""
        r, l = self.WHEEL_RADIUS, self.BASE_LENGTH
        out = np.empty((2, dxdd.shape[1]))
        np.multiply(r / 2, dxdd[0] + dxdd[1], out=out[0])
        np.multiply(r / l, dxdd[1] - dxdd[0], out=out[1])
        return out

    def _threshold(self, wheels):
        """(v; omega) of these wheel speeds (2 x N rad/s, overwritten) each clipped at MAX_WHEEL_VELOCITY
        (rps's thresholding, the same doubles)."""
        np.clip(wheels, -self.MAX_WHEEL_VELOCITY, self.MAX_WHEEL_VELOCITY, out=wheels)
        return self._diff_to_uni(wheels)

    # mode="robotarium": rps's integration and sensors, with numpy's global generator.
    def _euler_step(self):
        p = self._poses
        advance = self.TIME_STEP * self._velocities[0]
        p[0] += advance * np.cos(p[2])
        p[1] += advance * np.sin(p[2])
        p[2] += self.TIME_STEP * self._velocities[1]
        p[2] = np.arctan2(np.sin(p[2]), np.cos(p[2]))
        if not self.initializing:
            self._log.append(self._poses.copy())

    def _sense_as_rps(self):
        n = self.number_of_robots
        if self._distance_sensors_enabled:
            self._distances = self._range_readings(self._poses)
            self._distance_endpoints = self._endpoints(self._distances)
        # rps draws the encoders' 2N normals, then 3N for each of the accelerometer, gyroscope and
        # magnetometer and N for the heading, one after another: one call gives the same numbers.
        z = np.random.randn(12 * n)
        counts = self._encoder_counts(self._uni_to_diff(self._velocities))
        self._encoders += np.round(counts + self.ENCODER_NOISE_STD * np.sqrt(np.maximum(np.abs(counts), 1.0))
                                   * z[:2 * n].reshape(2, n))
        self._accelerations = self._imu_accelerations(self._velocities, self._velocities_old) + \
            self.ACCELEROMETER_NOISE_STDS.reshape(3, 1) * z[2 * n:5 * n].reshape(3, n)
        self._gyros = self.GYRO_NOISE_STDS.reshape(3, 1) * z[5 * n:8 * n].reshape(3, n)
        self._gyros[2] += self._velocities[1]
        self._magnetic_fields = self._magnetic(self._poses[2]) + \
            self.MAGNETOMETER_NOISE_STDS.reshape(3, 1) * z[8 * n:11 * n].reshape(3, n)
        self._orientations = np.mod(self._poses[2] * (180.0 / np.pi) + self.ORIENTATION_NOISE_STD * z[11 * n:], 360.0)

    def _encoder_counts(self, wheel_radps):
        """Counts over one TIME_STEP at these wheel speeds (2 x N rad/s), before noise."""
        return wheel_radps * self.TIME_STEP * self.ENCODER_COUNTS_PER_REVOLUTION * self.MOTOR_GEAR_RATIO / (2 * np.pi)

    def _imu_accelerations(self, now, before):
        """The IMU's acceleration (3 x N, m/s^2) at its mounting point for (v, omega) now and a
        TIME_STEP before, gravity included."""
        dv = (now[0] - before[0]) / self.TIME_STEP
        dw = (now[1] - before[1]) / self.TIME_STEP
        w2 = np.square(now[1])
        a = np.empty((3, self.number_of_robots))
        a[0] = dv + -dw * self.IMU_ORIENTATION[1] + -w2 * self.IMU_ORIENTATION[0]  # translation, tangential, centripetal
        a[1] = dw * self.IMU_ORIENTATION[0] + -w2 * self.IMU_ORIENTATION[1]
        a[2] = -9.81
        return a

    def _magnetic(self, theta):
        m = np.empty((3, self.number_of_robots))
        m[0] = self.MAGNETOMETER_XY_AVG * np.cos(theta)
        m[1] = -self.MAGNETOMETER_XY_AVG * np.sin(theta)
        m[2] = self.MAGNETOMETER_Z_AVG
        return m

    def _sim_distances(self):
        """Physics and kinematic modes: the Simulation's range sensors (physics: Bullet rays against
        the robots, the arena walls and, with physical_obstacles, the segments), unless obstacles
        are given for the sensors only (rps's meaning, the default): then rps's geometry at the
        true poses (the segments and the robots) with rps's noise from the run's own generator.
        Computed once per step."""
        if self._physical_obstacles or self.obstacles is None or self.obstacles.size == 0:
            return self._sim.get_distances()
        if getattr(self, "_range_step", None) != self._iteration:
            if not hasattr(self, "_range_rng"):
                self._range_rng = np.random.default_rng([self.seed if self.seed is not None else 1, 21])
            self._range_cache = self._range_readings(self._true_poses, self._range_rng)
            self._range_step = self._iteration
        return self._range_cache

    def _range_readings(self, poses, g=np.random):
        """rps's 7 x N range readings at these poses: the true distances of rps's geometry
        (hybridnav.robotarium_range_geometry: the line-segment obstacles and the other robots'
        discs), then rps's mixture of dropouts, outliers and proportional Gaussian error drawn
        from numpy's global generator in rps's order (robot by robot, sensor by sensor, hits only)."""
        n = self.number_of_robots
        rng = self.DISTANCE_SENSOR_RANGE
        obstacles = self.obstacles if self.obstacles is not None and self.obstacles.size > 0 else None
        nearest = _hybridnav.robotarium_range_geometry(poses, obstacles)
        out = np.full((7, n), -1.0)
        for i in range(n):
            for j in range(7):
                d = nearest[j, i]
                if d < rng:
                    if g.random() < self.DISTANCE_SENSOR_DROPOUT_PROB:
                        out[j, i] = -1
                    elif g.random() < self.DISTANCE_SENSOR_OUTLIER_PROB:
                        out[j, i] = g.uniform(0, rng)
                    else:
                        out[j, i] = np.clip(d + self.DISTANCE_SENSOR_ERROR * d * g.standard_normal(), 0, rng)
        return out

    def _endpoints(self, distances):
        n = self.number_of_robots
        ends = np.full((2, 7, n), np.nan)
        o = self.DISTANCE_SENSORS_ORIENTATION
        p = self._poses
        for i in range(n):
            c, s = np.cos(p[2, i]), np.sin(p[2, i])
            for j in range(7):
                if distances[j, i] >= 0:
                    start = np.array([c * o[0, j] - s * o[1, j], s * o[0, j] + c * o[1, j]]) + p[:2, i]
                    ends[:, j, i] = start + distances[j, i] * np.array([np.cos(p[2, i] + o[2, j]), np.sin(p[2, i] + o[2, j])])
        return ends

    # physics and kinematic modes: the Simulation underneath.
    def _make_simulation(self, start, scenario, mode, integrator="sampled", live=False):
        """The Simulation of these start poses (3 x N), of the scenario's world when one is given:
        its robots are the script's (P 0.025 m ahead of the axle, the Robotarium's collision
        centre), commanded from Python (controller.type external), the obstacles its segments."""
        n = self.number_of_robots
        lookahead = self.COLLISION_OFFSET
        px = start[0] + lookahead * np.cos(start[2])
        py = start[1] + lookahead * np.sin(start[2])
        # The pair threshold is rps's 0.135 m unless robots start closer (rps only counts that).
        radius = self.COLLISION_DIAMETER / 2
        if n > 1:
            i, j = self._pairs
            radius = min(radius, 0.49 * float(np.min(np.hypot(px[i] - px[j], py[i] - py[j]))))
        robots = ", ".join(f"{{x_m: {float(px[i])!r}, y_m: {float(py[i])!r}, theta_rad: {float(start[2, i])!r}, "
                           f"lookahead_m: {lookahead!r}, collision_radius_m: {max(radius, 1e-6)!r}}}" for i in range(n))
        segments = ""
        if self.obstacles is not None and self.obstacles.size > 0:
            segments = ", ".join(f"{{from_m: [{float(a[0])!r}, {float(a[1])!r}], to_m: [{float(e[0])!r}, {float(e[1])!r}]}}"
                                 for a, e in self.obstacles)
        overrides = {
            "robots": f"[{robots}]",
            "controller": "{type: external}",
            "timing.control_period_s": repr(self.TIME_STEP),
            "kinematic.model": "unicycle",
            "kinematic.integrator": integrator,
        }
        if segments and self._physical_obstacles:
            overrides["segments"] = f"[{segments}]"
        if scenario is None:
            b = self.BOUNDARIES
            text = ("version: 1\nname: robotarium\ndescription: a Robotarium script (hybridnav.robotarium)\n"
                    f"arena: {{x_min_m: {b[0]!r}, x_max_m: {b[1]!r}, y_min_m: {b[2]!r}, y_max_m: {b[3]!r}}}\n"
                    "timing: {duration_s: 86400}\n"
                    f"robots: [{robots}]\n")
            loaded = _hybridnav.load_scenario(text=text, name="<robotarium>", overrides=overrides)
        else:
            # The script's robots, tick and commands replace the scenario's; the rest is its world.
            overrides.update({"patrol": "[]", "formation": "[]", "timing.duration_s": "86400"})
            if isinstance(scenario, os.PathLike) or (isinstance(scenario, str) and "\n" not in scenario
                                                     and os.path.exists(scenario)):
                loaded = _hybridnav.load_scenario(os.fspath(scenario), overrides=overrides)
            elif isinstance(scenario, str):
                loaded = _hybridnav.load_scenario(text=scenario, name="<scenario>", overrides=overrides)
            else:
                raise TypeError("scenario must be a path to a scenario file or YAML text")
        return _hybridnav.Simulation(loaded, mode=mode, seed=self.seed, live=live)

    def _observe(self, obs):
        """The poses and wheel state from a Simulation observation."""
        heads = obs["measured_headings"]
        measured = obs["measured_positions"]
        p = np.empty((3, self.number_of_robots))
        p[0] = measured[:, 0] - self.COLLISION_OFFSET * np.cos(heads)
        p[1] = measured[:, 1] - self.COLLISION_OFFSET * np.sin(heads)
        p[2] = np.arctan2(np.sin(heads), np.cos(heads))
        self._poses = p
        t = np.empty((3, self.number_of_robots))
        t[:2] = obs["axles"].T
        t[2] = obs["headings"]
        self._true_poses = t  # heading not wrapped: only its cos and sin are used
        if not self.initializing:
            self._log.append(self._poses.copy())

    @property
    def _log(self):
        """The poses after every step of the experiment (list of 3 x N)."""
        if "_pose_log" not in self.__dict__:
            self.__dict__["_pose_log"] = []
        return self.__dict__["_pose_log"]

    @property
    def pose_history(self):
        """The poses after every step since the initialization ended (steps x 3 x N)."""
        return np.array(self._log).reshape(-1, 3, self.number_of_robots)


def _has_display():
    """Whether a window can be shown (an X11 or Wayland display)."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def _metres(value):
    return "n/a" if value is None else f"{value:.3f} m"


class _Figure:
    """show_figure=True: rps's figure (its axes are r._axes_handle, its figure r._fig, where scripts
    draw their goals). With a display the robots are drawn every step. Without one (no DISPLAY or
    WAYLAND_DISPLAY) the live page shows them instead and the figure is only kept for the script;
    with a display but a non-interactive matplotlib backend (Agg) or no matplotlib a warning says
    so once and nothing is drawn per step: pass out= and draw the run with `hybridnav render`."""

    def __init__(self, r):
        self._r = r
        self._patches = []
        try:
            import matplotlib
            import matplotlib.pyplot as plt
            import matplotlib.patches as patches
        except ImportError:
            self._live = False
            if r.live_url is not None:
                return  # the live page shows the robots
            warnings.warn("Robotarium: show_figure=True but matplotlib is missing: no figure (use out= and "
                          "`hybridnav render`)", stacklevel=3)
            self._live = False
            return
        b = r.BOUNDARIES
        pad = 0.05
        r._fig, r._axes_handle = plt.subplots(figsize=((b[1] - b[0] + 2 * pad) * 2.5, (b[3] - b[2] + 2 * pad) * 2.5))
        ax = r._axes_handle
        ax.set_aspect("equal")
        ax.set_xlim([b[0] - pad, b[1] + pad])
        ax.set_ylim([b[2] - pad, b[3] + pad])
        ax.axis("off")
        if r.show_arena_boundaries:
            ax.add_patch(patches.Rectangle((b[0], b[2]), b[1] - b[0], b[3] - b[2], linewidth=2, edgecolor="k",
                                           facecolor="none"))
        if r.show_obstacles and r.obstacles is not None:
            for seg in r.obstacles:
                ax.plot(seg[:, 0], seg[:, 1], linewidth=4, color="0.5")
        self._live = matplotlib.get_backend().lower() not in ("agg", "pdf", "ps", "svg", "cairo", "template") \
            and not matplotlib.get_backend().startswith("module://")
        if not self._live and r.live_url is not None:
            return  # no display: the live page shows the robots (Simulation(live=True))
        if not self._live:
            warnings.warn(f"Robotarium: show_figure=True without a display (matplotlib backend "
                          f"{matplotlib.get_backend()}): the figure is kept for the script but not drawn each step; "
                          "pass out= and draw the run with `hybridnav render`", stacklevel=3)
            return
        if r.show_robot_patches:
            cmap = plt.get_cmap("tab20")
            for i in range(r.number_of_robots):
                p = patches.Circle(r._poses[:2, i], r.ROBOT_DIAMETER / 2, color=cmap(i % 20), zorder=2)
                ax.add_patch(p)
                self._patches.append(p)
        plt.ion()
        plt.show()

    def draw(self):
        if not self._live:
            return
        for i, p in enumerate(self._patches):
            p.center = tuple(self._r._poses[:2, i])
        self._r._fig.canvas.draw_idle()
        self._r._fig.canvas.flush_events()
