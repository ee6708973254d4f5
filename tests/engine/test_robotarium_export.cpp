// The Robotarium export's checks and script, the .npy reader and the import of poses (without
// rps: tests/python/test_robotarium_export.py runs the script in it).

#include "engine/robotarium_export.hpp"
#include "engine/robotarium_import.hpp"
#include "engine_test_support.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

using namespace hybridnav;

namespace {

worlds::Scenario exported(const std::string& file, std::vector<std::string> sets = {}) {
  for (const auto& o : engine::robotarium_export_overrides()) sets.push_back(o);
  return test::load(file, sets);
}

// A .npy file (format 1.0) of float64 values with the given header fields.
void write_npy(const std::filesystem::path& p, const std::string& descr, bool fortran, const std::string& shape,
               const std::vector<double>& values, bool big_endian = false) {
  std::string header =
      "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::ofstream out(p, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const unsigned char len[2] = {static_cast<unsigned char>(header.size() & 0xff),
                                static_cast<unsigned char>(header.size() >> 8)};
  out.write(reinterpret_cast<const char*>(len), 2);
  out << header;
  for (double v : values) {
    unsigned char b[8];
    std::memcpy(b, &v, 8);
    if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + 8);
    out.write(reinterpret_cast<const char*>(b), 8);
  }
}

}  // namespace

TEST_CASE("the .npy reader takes np.save's layouts and refuses anything else", "[robotarium_export]") {
  const auto dir = test::fresh_dir("npy");
  std::filesystem::create_directories(dir);
  // 2 samples x 3 rows x 2 robots, value = 100 s + 10 row + robot.
  std::vector<double> c_order, f_order;
  for (int s = 0; s < 2; ++s)
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < 2; ++i) c_order.push_back(100 * s + 10 * r + i);
  for (int i = 0; i < 2; ++i)
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 2; ++s) f_order.push_back(100 * s + 10 * r + i);
  write_npy(dir / "c.npy", "<f8", false, "(2, 3, 2)", c_order);
  write_npy(dir / "f.npy", "<f8", true, "(2, 3, 2)", f_order);
  write_npy(dir / "big.npy", ">f8", false, "(2, 3, 2)", c_order, true);
  for (const char* name : {"c.npy", "f.npy", "big.npy"}) {
    INFO(name);
    const engine::RobotariumPoses p = engine::read_robotarium_poses(dir / name);
    REQUIRE(p.samples == 2);
    REQUIRE(p.robots == 2);
    for (int s = 0; s < 2; ++s)
      for (int r = 0; r < 3; ++r)
        for (int i = 0; i < 2; ++i) CHECK(p.at(s, r, i) == 100 * s + 10 * r + i);
  }
  write_npy(dir / "one.npy", "<f8", false, "(3, 2)", std::vector<double>(c_order.begin(), c_order.begin() + 6));
  CHECK(engine::read_robotarium_poses(dir / "one.npy").samples == 1);
  write_npy(dir / "ints.npy", "<i8", false, "(2, 3, 2)", c_order);
  CHECK_THROWS_WITH(engine::read_robotarium_poses(dir / "ints.npy"), Catch::Contains("not float64"));
  write_npy(dir / "shape.npy", "<f8", false, "(2, 2, 3)", c_order);
  CHECK_THROWS_WITH(engine::read_robotarium_poses(dir / "shape.npy"), Catch::Contains("(samples, 3, robots)"));
  write_npy(dir / "short.npy", "<f8", false, "(4, 3, 2)", c_order);
  CHECK_THROWS_WITH(engine::read_robotarium_poses(dir / "short.npy"), Catch::Contains("truncated"));
  std::ofstream(dir / "text.npy") << "x,y\n1,2\n";
  CHECK_THROWS_WITH(engine::read_robotarium_poses(dir / "text.npy"), Catch::Contains("not a .npy file"));
  CHECK_THROWS_WITH(engine::read_robotarium_poses(dir / "absent.npy"), Catch::Contains("cannot be read"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("the export writes the compiled model and the rps loop, and refuses what has no export",
          "[robotarium_export]") {
  const worlds::Scenario s = exported("experiment2.yaml");
  const engine::ControllerSetup setup = engine::build_controller(s);
  const engine::RobotariumExport ex = engine::export_robotarium(s, setup, "experiment2.yaml");
  CHECK(ex.iterations == 3637);  // ceil(120 / 0.033)
  const std::string& py = ex.main_py;
  CHECK_THAT(py, Catch::Contains("import rps.robotarium as robotarium"));
  CHECK_THAT(py, Catch::Contains("ITERATIONS = 3637"));
  CHECK_THAT(py, Catch::Contains("N = 3"));
  CHECK_THAT(py, Catch::Contains("r.debug()"));
  // One table line per compiled term of each polynomial vector.
  const auto& m = *setup.model;
  std::size_t lines = 0;
  for (std::size_t at = py.find("),  # output "); at != std::string::npos; at = py.find("),  # output ", at + 1))
    ++lines;
  CHECK(lines ==
        m.p.term_count() + m.f_b.term_count() + m.g.term_count() + m.lambda.term_count() + m.obstacles.term_count());
  // The initial conditions are the axle midpoints: P - L e(theta) of robot 2 (P (0, 0.5), theta pi/2).
  CHECK_THAT(py, Catch::Contains("[-0.4, -6.123233995736766e-18, 0.5]"));

  engine::RobotariumLimits two;
  two.max_robots = 2;
  CHECK_THROWS_WITH(engine::export_robotarium(s, setup, "x", two), Catch::Contains("3 robots; the Robotarium has 2"));
  const worlds::Scenario external = exported("experiment2.yaml", {"controller.type=external"});
  CHECK_THROWS_WITH(engine::export_robotarium(external, engine::build_controller(external), "x"),
                    Catch::Contains("controller.type external"));
  // Every other controller type and key has an export: ORCA, the barrier certificates' pipelines with
  // obstacles, the local barrier.
  const worlds::Scenario orca = exported("experiment2.yaml", {"controller.type=orca"});
  CHECK_THAT(engine::export_robotarium(orca, engine::build_controller(orca), "x").main_py,
             Catch::Contains("def orca_velocities("));
  const worlds::Scenario bc = exported("experiment2.yaml", {"controller.type=barrier_certificate"});
  CHECK_THAT(engine::export_robotarium(bc, engine::build_controller(bc), "x").main_py,
             Catch::Contains("PIPELINE = \"hybridnav\""));
  const worlds::Scenario local = exported("experiment2.yaml", {"controller.barrier=local"});
  CHECK_THAT(engine::export_robotarium(local, engine::build_controller(local), "x").main_py,
             Catch::Contains("BARRIER = \"local\""));
}

TEST_CASE("imported poses of a hybridnav run give that run's metrics", "[robotarium_export]") {
  // The Robotarium integration run of Experiment 3 for 20 s, its trajectory kept every tick; its
  // poses (the axle midpoints) imported as if the robots had returned them.
  const worlds::Scenario s =
      exported("experiment3.yaml", {"timing.duration_s=20", "timing.output_period_s=0.033", "snapshots.times_s=[]"});
  const engine::ControllerSetup setup = engine::build_controller(s);
  engine::NumericTable traj;
  engine::RunSettings settings;
  settings.trajectory = &traj;
  const engine::RunResult ran = engine::run_scenario(s, setup, engine::RunMode::Kinematic, settings);
  REQUIRE(ran.ok);
  const std::size_t n = s.robots.size();
  engine::RobotariumPoses poses;
  poses.robots = n;
  poses.samples = traj.rows() / n;
  const std::size_t cols = traj.columns.size();  // t_s, robot, x_m, y_m, theta_rad, v, omega
  for (std::size_t row = 0; row < traj.rows(); row += n) {
    std::vector<double> block(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const double* r = &traj.values[(row + i) * cols];
      const double L = s.robots[i].lookahead_m;
      block[i] = r[2] - L * std::cos(r[4]);
      block[n + i] = r[3] - L * std::sin(r[4]);
      block[2 * n + i] = r[4];
    }
    poses.values.insert(poses.values.end(), block.begin(), block.end());
  }
  const auto out = test::fresh_dir("import");
  engine::RunSettings into;
  into.out_dir = out;
  const engine::RunResult imp = engine::import_robotarium(s, setup, poses, into, "poses.npy");
  REQUIRE(imp.ok);
  CHECK(imp.summary.jump_count == ran.summary.jump_count);
  CHECK(imp.summary.sim_time_s == ran.summary.sim_time_s);
  CHECK(*imp.summary.min_pair_distance_m == Approx(*ran.summary.min_pair_distance_m).epsilon(1e-12));
  CHECK(*imp.summary.final_V == Approx(*ran.summary.final_V).epsilon(1e-9));
  for (const char* f : {"trajectory.csv", "timeseries.csv", "events.csv", "summary.json", "scenario.yaml"}) {
    CHECK(std::filesystem::is_regular_file(out / f));
  }
  const test::Csv events = test::read_csv(out / "events.csv");
  bool imported = false;
  for (const auto& row : events.rows) imported = imported || row.at(1) == "imported";
  CHECK(imported);
  // Poses of another team are refused.
  engine::RobotariumPoses two = poses;
  two.robots = 2;
  CHECK_THROWS_WITH(engine::import_robotarium(s, setup, two, engine::RunSettings{}, "p.npy"),
                    Catch::Contains("poses of 2 robots"));
  std::filesystem::remove_all(out);
}
