// The campaign plan: grid expansion, purity and hash, seeds, shards (incl. Slurm), perturbation,
// quantiles and the success rule. Pure functions, no runs.

#include "engine/campaigns/campaign_merge.hpp"
#include "engine/campaigns/campaign_plan.hpp"
#include "engine/campaigns/campaign_runner.hpp"
#include "test_files.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

using namespace hybridnav::engine;
namespace common = hybridnav::common;

namespace {

const char* kText = "version: 1\nname: plan-test\nrobots: []\n";  // never parsed by make_plan

SweepSettings grid_spec() {
  SweepSettings s;
  s.axes = {{"noise.pose_sigma_m", {"0", "0.01", "0.02"}}, {"ground.wheel_friction", {"1", "0.5"}}};
  s.runs_per_cell = 2;
  s.base_seed = 42;
  s.mode = RunMode::Kinematic;
  return s;
}

}  // namespace

TEST_CASE("SplitMix64 and FNV-1a match their published test vectors", "[campaign]") {
  // Vigna's splitmix64.c started at 0 and at 42: the first outputs.
  CHECK(campaign_run_seed(0, 0) == 0xE220A8397B1DCDAFULL);
  CHECK(campaign_run_seed(0, 1) == 0x6E789E6AA1B965F4ULL);
  CHECK(campaign_run_seed(0, 2) == 0x06C45D188009454FULL);
  CHECK(campaign_run_seed(42, 0) == 0xBDD732262FEB6E95ULL);
  CHECK(campaign_run_seed(42, 1) == 0x28EFE333B266F103ULL);
  // FNV-1a 64 test vectors.
  CHECK(common::fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(common::fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  CHECK(common::fnv1a64("foobar") == 0x85944171f73967e8ULL);
  CHECK(hex64(0x85944171f73967e8ULL) == "85944171f73967e8");
  CHECK(hex64(1) == "0000000000000001");
}

TEST_CASE("sweep axes are parsed from KEY=V1 V2 ... lists", "[campaign]") {
  auto a = parse_sweep_axis("noise.pose_sigma_m=0, 0.01 ,0.02");
  CHECK(a.key == "noise.pose_sigma_m");
  CHECK(a.values == std::vector<std::string>{"0", "0.01", "0.02"});
  a = parse_sweep_axis("snapshots.times_s=[0, 1],[0, 2],[]");
  CHECK(a.values == std::vector<std::string>{"[0, 1]", "[0, 2]", "[]"});
  a = parse_sweep_axis("name='a,b',\"c,d\",e");
  CHECK(a.values == std::vector<std::string>{"'a,b'", "\"c,d\"", "e"});
  a = parse_sweep_axis("robots[2].x_m=-0.5");
  CHECK(a.key == "robots[2].x_m");
  CHECK(a.values.size() == 1);
  for (const char* bad : {"novalue", "=1,2", "k=", "k=1,,2", "k=1,", "k=[1,2", "k='a"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_sweep_axis(bad), std::invalid_argument);
  }
}

TEST_CASE("the grid is the cartesian product with the first axis slowest and K runs per cell", "[campaign]") {
  const CampaignPlan plan = make_plan(kText, "s.yaml", grid_spec());
  REQUIRE(plan.cell_count == 6);
  REQUIRE(plan.run_count() == 12);
  const std::vector<std::vector<std::string>> expected = {{"0", "1"},      {"0", "0.5"},  {"0.01", "1"},
                                                          {"0.01", "0.5"}, {"0.02", "1"}, {"0.02", "0.5"}};
  for (std::size_t c = 0; c < 6; ++c) CHECK(plan.cell_values(c) == expected[c]);
  std::set<std::vector<std::string>> distinct;
  for (std::size_t c = 0; c < 6; ++c) distinct.insert(plan.cell_values(c));
  CHECK(distinct.size() == 6);
  for (std::size_t i = 0; i < 12; ++i) {
    const PlannedRun r = plan.run(i);
    CHECK(r.index == i);
    CHECK(r.cell == i / 2);
    CHECK(r.replicate == i % 2);
    CHECK(r.seed == campaign_run_seed(42, i));
    const auto ov = plan.run_overrides(i);
    REQUIRE(ov.size() == 3);
    CHECK(ov[0].key_path == "noise.pose_sigma_m");
    CHECK(ov[0].value == expected[i / 2][0]);
    CHECK(ov[1].key_path == "ground.wheel_friction");
    CHECK(ov[1].value == expected[i / 2][1]);
    CHECK(ov[2].key_path == "seed");
    CHECK(ov[2].value == std::to_string(campaign_run_seed(42, i)));
  }
  CHECK_THROWS_AS(plan.run(12), std::out_of_range);
  // No axes: one cell.
  SweepSettings none;
  none.runs_per_cell = 3;
  const CampaignPlan single = make_plan(kText, "s.yaml", none);
  CHECK(single.cell_count == 1);
  CHECK(single.run_count() == 3);
  CHECK(single.run_overrides(2).size() == 1);
}

TEST_CASE("the plan is pure and its hash changes with every part of the spec", "[campaign]") {
  const CampaignPlan a = make_plan(kText, "s.yaml", grid_spec());
  const CampaignPlan b = make_plan(kText, "s.yaml", grid_spec());
  CHECK(a.hash == b.hash);
  CHECK(a.hash.size() == 16);
  CHECK(a.hash.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(a.canonical_text() == b.canonical_text());
  CHECK(a.hash == hex64(common::fnv1a64(a.canonical_text())));
  CHECK(plan_to_json(a) == plan_to_json(b));

  std::map<std::string, std::string> hashes;
  auto add = [&](const std::string& what, const CampaignPlan& p) {
    INFO(what);
    CHECK(hashes.emplace(p.hash, what).second);  // every variant has its own hash
  };
  add("base", a);
  add("scenario text", make_plan(std::string(kText) + " ", "s.yaml", grid_spec()));
  add("scenario file name", make_plan(kText, "t.yaml", grid_spec()));
  SweepSettings s = grid_spec();
  s.runs_per_cell = 3;
  add("runs", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.base_seed = 43;
  add("seed", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.mode = RunMode::Physics;
  add("mode", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.perturb_pose_sigma_m = 0.01;
  add("pose perturbation", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.perturb_heading_sigma_rad = 0.01;
  add("heading perturbation", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.axes[1].values[1] = "0.25";
  add("a value", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  std::swap(s.axes[0], s.axes[1]);
  add("axis order", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.axes[0] = {"noise.heading_sigma_rad", {"0", "0.01", "0.02"}};
  add("a key", make_plan(kText, "s.yaml", s));
  s = grid_spec();
  s.axes = {{"noise.pose_sigma_m", {"0", "0.01"}}, {"ground.wheel_friction", {"1", "0.5"}}};
  add("two values", make_plan(kText, "s.yaml", s));
  s.axes = {{"noise.pose_sigma_m", {"0,0.01"}}, {"ground.wheel_friction", {"1", "0.5"}}};
  add("one value with a comma", make_plan(kText, "s.yaml", s));

  // The spec survives plan.json.
  const SweepSettings back = spec_from_json(nlohmann::json::parse(plan_to_json(a).dump()));
  CHECK(make_plan(kText, "s.yaml", back).hash == a.hash);
}

TEST_CASE("the canonical plan text is the documented one", "[campaign]") {
  // docs/campaigns.md: name=<byte length>:<bytes> per line, in this order.
  SweepSettings s;
  s.axes = {{"controller.mu", {"0.01", "[1, 2]"}}};
  s.runs_per_cell = 25;
  s.base_seed = 7;
  s.mode = RunMode::Kinematic;
  s.perturb_pose_sigma_m = 0.05;
  const CampaignPlan plan = make_plan("a: 1\n", "x.yaml", s);
  CHECK(plan.canonical_text() ==
        "hybridnav campaign plan v1\n"
        "scenario_file=6:x.yaml\n"
        "scenario_text=5:a: 1\n\n"
        "mode=9:kinematic\n"
        "base_seed=1:7\n"
        "runs_per_cell=2:25\n"
        "perturb_pose_sigma_m=4:0.05\n"
        "perturb_heading_sigma_rad=1:0\n"
        "axes=1:1\n"
        "key=13:controller.mu\n"
        "values=1:2\n"
        "value=4:0.01\n"
        "value=6:[1, 2]\n");
}

TEST_CASE("bad sweep specs are refused with reasons", "[campaign]") {
  auto refused = [](SweepSettings s, const std::string& needle) {
    try {
      (void)make_plan(kText, "s.yaml", std::move(s));
      FAIL("accepted: " << needle);
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains(needle));
    }
  };
  SweepSettings s = grid_spec();
  s.axes.push_back({"noise.pose_sigma_m", {"0.5"}});
  refused(s, "given twice");
  s = grid_spec();
  s.axes.push_back({"seed", {"1", "2"}});
  refused(s, "--runs");
  s = grid_spec();
  s.axes[0].values = {"0", "0"};
  refused(s, "twice");
  s = grid_spec();
  s.runs_per_cell = 0;
  refused(s, "--runs");
  s = grid_spec();
  s.perturb_pose_sigma_m = -1;
  refused(s, "sigma");
  s = grid_spec();
  s.perturb_heading_sigma_rad = std::nan("");
  refused(s, "sigma");
}

TEST_CASE("shards partition the runs and seeds do not depend on the shard", "[campaign]") {
  const CampaignPlan plan = make_plan(kText, "s.yaml", grid_spec());
  for (std::size_t n : {1, 2, 3, 5, 12, 20}) {
    std::vector<int> hits(plan.run_count(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const Shard sh = parse_shard(std::to_string(i) + "/" + std::to_string(n));
      for (std::size_t r = 0; r < plan.run_count(); ++r) hits[r] += sh.contains(r) ? 1 : 0;
    }
    for (int h : hits) CHECK(h == 1);
  }
  const Shard s = parse_shard("2/3");
  CHECK(s.index == 2);
  CHECK(s.count == 3);
  CHECK(s.text() == "2/3");
  auto refused = [](const char* text, const std::string& needle) {
    try {
      (void)parse_shard(text);
      FAIL("accepted " << text);
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains(needle));
    }
  };
  refused("3/3", "0 to 2");
  refused("0/0", "at least 1");
  refused("1", "i/n");
  refused("a/2", "integers");
  refused("-1/2", "integers");
  refused("1/2/3", "integers");
}

TEST_CASE("the shard of a Slurm array task comes from its environment", "[campaign]") {
  std::map<std::string, std::string> env;
  auto getenv = [&](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  CHECK_FALSE(shard_from_slurm(getenv).has_value());
  env = {{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}};
  auto s = shard_from_slurm(getenv);
  REQUIRE(s);
  CHECK(s->index == 2);
  CHECK(s->count == 4);
  // --array=1-3: ids 1, 2, 3 are shards 0, 1, 2 of 3.
  env = {{"SLURM_ARRAY_TASK_ID", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "3"},
         {"SLURM_ARRAY_TASK_MIN", "1"},
         {"SLURM_ARRAY_TASK_MAX", "3"}};
  s = shard_from_slurm(getenv);
  REQUIRE(s);
  CHECK(s->index == 0);
  CHECK(s->count == 3);
  env["SLURM_ARRAY_TASK_ID"] = "3";
  CHECK(shard_from_slurm(getenv)->index == 2);
  // --array=10-20:5: ids 10, 15, 20.
  env = {{"SLURM_ARRAY_TASK_ID", "15"},
         {"SLURM_ARRAY_TASK_COUNT", "3"},
         {"SLURM_ARRAY_TASK_MIN", "10"},
         {"SLURM_ARRAY_TASK_MAX", "20"},
         {"SLURM_ARRAY_TASK_STEP", "5"}};
  s = shard_from_slurm(getenv);
  REQUIRE(s);
  CHECK(s->index == 1);
  CHECK(s->count == 3);
  auto refused = [&](const std::string& needle) {
    try {
      (void)shard_from_slurm(getenv);
      FAIL("accepted");
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains(needle));
    }
  };
  env = {{"SLURM_ARRAY_TASK_ID", "2"}};
  refused("SLURM_ARRAY_TASK_COUNT");
  env = {{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "2"}};
  refused("not a non-negative integer");
  env = {{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "3"}};  // --array=0,2,5 style lists
  refused("contiguous");
  env = {{"SLURM_ARRAY_TASK_ID", "1"},
         {"SLURM_ARRAY_TASK_COUNT", "3"},
         {"SLURM_ARRAY_TASK_MIN", "0"},
         {"SLURM_ARRAY_TASK_MAX", "7"}};
  refused("contiguous");
  env = {{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "0"}};
  refused("at least 1");
}

TEST_CASE("initial-pose perturbations are Gaussian and seeded and written as overrides", "[campaign]") {
  const auto a = pose_perturbation(123, 4, 0.02, 0.1);
  const auto b = pose_perturbation(123, 4, 0.02, 0.1);
  const auto c = pose_perturbation(124, 4, 0.02, 0.1);
  REQUIRE(a.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(a[i].dx_m == b[i].dx_m);
    CHECK(a[i].dtheta_rad == b[i].dtheta_rad);
    CHECK(a[i].dx_m != c[i].dx_m);
  }
  // Zero sigmas: no offsets.
  for (const auto& o : pose_perturbation(5, 3, 0.0, 0.0)) {
    CHECK(o.dx_m == 0.0);
    CHECK(o.dy_m == 0.0);
    CHECK(o.dtheta_rad == 0.0);
  }
  // Moments over many seeds: mean 0, standard deviation sigma, x and y uncorrelated.
  double sx = 0, sxx = 0, sy = 0, syy = 0, sxy = 0, st = 0, stt = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const auto o = pose_perturbation(campaign_run_seed(9, static_cast<std::uint64_t>(k)), 1, 0.02, 0.1)[0];
    sx += o.dx_m;
    sxx += o.dx_m * o.dx_m;
    sy += o.dy_m;
    syy += o.dy_m * o.dy_m;
    sxy += o.dx_m * o.dy_m;
    st += o.dtheta_rad;
    stt += o.dtheta_rad * o.dtheta_rad;
  }
  CHECK(std::abs(sx / n) < 4 * 0.02 / std::sqrt(n));
  CHECK(std::abs(st / n) < 4 * 0.1 / std::sqrt(n));
  CHECK(std::sqrt(sxx / n) == Approx(0.02).epsilon(0.03));
  CHECK(std::sqrt(syy / n) == Approx(0.02).epsilon(0.03));
  CHECK(std::sqrt(stt / n) == Approx(0.1).epsilon(0.03));
  CHECK(std::abs(sxy / n) / (0.02 * 0.02) < 0.05);

  hybridnav::worlds::Scenario s;
  s.robots.resize(2);
  s.robots[0].initial = {-1.0, -0.6, 0.0};
  s.robots[1].initial = {0.5, 0.25, 1.0};
  const auto off = pose_perturbation(7, 2, 0.02, 0.1);
  const auto ov = perturbation_overrides(s, off, 0.02, 0.1);
  REQUIRE(ov.size() == 6);
  CHECK(ov[0].key_path == "robots[1].x_m");
  CHECK(std::stod(ov[0].value) == -1.0 + off[0].dx_m);  // written exactly (shortest round trip)
  CHECK(ov[4].key_path == "robots[2].y_m");
  CHECK(std::stod(ov[4].value) == 0.25 + off[1].dy_m);
  CHECK(ov[5].key_path == "robots[2].theta_rad");
  CHECK(std::stod(ov[5].value) == 1.0 + off[1].dtheta_rad);
  CHECK(perturbation_overrides(s, off, 0.02, 0.0).size() == 4);  // headings untouched
  CHECK(perturbation_overrides(s, off, 0.0, 0.1).size() == 2);   // positions untouched
}

TEST_CASE("quantiles and the success rule and run folder names", "[campaign]") {
  const Quantiles q = quantiles({10, 1, 9, 2, 8, 3, 7, 4, 6, 5, std::nan(""), INFINITY});
  CHECK(q.n == 10);
  CHECK(q.min == 1);
  CHECK(q.p10 == Approx(1.9));  // numpy.quantile([1..10], 0.1) = 1.9
  CHECK(q.median == Approx(5.5));
  CHECK(q.p90 == Approx(9.1));
  CHECK(q.max == 10);
  CHECK(quantiles({}).n == 0);
  const Quantiles one = quantiles({0.3});
  CHECK(one.min == 0.3);
  CHECK(one.p10 == 0.3);
  CHECK(one.max == 0.3);

  RunSummary ok;
  ok.status = RunStatus::Ok;
  ok.converged = true;
  ok.collisions = 0;
  CHECK(run_succeeded(ok));
  auto with = [&](auto change) {
    RunSummary s = ok;
    change(s);
    return run_succeeded(s);
  };
  CHECK_FALSE(with([](RunSummary& s) {
    s.status = RunStatus::Failed;
    s.error = "x";
  }));
  CHECK_FALSE(with([](RunSummary& s) { s.converged = false; }));
  CHECK_FALSE(with([](RunSummary& s) { s.collisions = 1; }));
  CHECK_FALSE(with([](RunSummary& s) { s.physics.emplace().contacts_robot_robot = 2; }));
  CHECK_FALSE(with([](RunSummary& s) { s.physics.emplace().contacts_robot_obstacle = 1; }));
  CHECK(with([](RunSummary& s) { s.physics.emplace(); }));         // physics, no contacts
  CHECK_FALSE(with([](RunSummary& s) { s.collisions.reset(); }));  // a setup failure's null

  CHECK(run_dir_name(7, 12) == "000007");
  CHECK(run_dir_name(123, 1000000) == "000123");
  CHECK(run_dir_name(123, 1000001) == "0000123");
}

TEST_CASE("plan.json goes through its field table both ways, strictly", "[campaign][schema]") {
  const CampaignPlan a = make_plan(kText, "s.yaml", grid_spec());
  const nlohmann::json written = plan_to_json(a);
  const PlanFile back = read_plan_file(written, "c/plan.json");
  CHECK(back.plan_hash == a.hash);
  CHECK(back.cells.size() == a.cell_count);
  CHECK(back.runs.size() == a.run_count());
  CHECK(back.runs[5].seed == campaign_run_seed(42, 5));
  CHECK(back.cells[1].parameters.at("ground.wheel_friction") == "0.5");
  CHECK(make_plan(kText, back.scenario_file, back.spec()).hash == a.hash);
  // Read back and written again, the same JSON.
  CHECK(plan_to_json(make_plan(kText, back.scenario_file, back.spec())) == written);

  const auto refusal = [](const nlohmann::json& j) -> std::string {
    try {
      (void)read_plan_file(j, "c/plan.json");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(accepted)";
  };
  nlohmann::json j = written;
  j["shard"] = 1;
  CHECK(refusal(j) == "c/plan.json: shard: unknown key (not a field of a campaign plan)");
  j = written;
  j.erase("base_seed");
  CHECK(refusal(j) == "c/plan.json: base_seed: missing (not a campaign plan?)");
  j = written;
  j["base_seed"] = 1e30;
  CHECK(refusal(j) == "c/plan.json: base_seed: must be a non-negative integer");
  j = written;
  j["format"] = "hybridnav-campaign-plan/2";
  CHECK(refusal(j) ==
        "c/plan.json: format: \"hybridnav-campaign-plan/2\" is not a plan format (\"hybridnav-campaign-plan/1\")");
  j = written;
  j["axes"][1]["values"][0] = 1;
  CHECK(refusal(j) == "c/plan.json: axes[1].values[0]: must be a string, not number");
  j = written;
  j["cells"][0]["parameters"]["noise.pose_sigma_m"] = 0;
  CHECK(refusal(j) == "c/plan.json: cells[0].parameters.noise.pose_sigma_m: must be a string, not number");
  j = written;
  j["runs"][2].erase("seed");
  CHECK(refusal(j) == "c/plan.json: runs[2].seed: missing (not a campaign plan?)");
  j = written;
  j["runs_per_cell"] = 0;
  CHECK(refusal(j) == "c/plan.json: runs_per_cell: must be at least 1");
}

TEST_CASE("docs/campaigns.md's plan.json key tables are the plan's field tables", "[campaign][schema]") {
  std::ifstream in(std::string(HYBRIDNAV_SOURCE_DIR) + "/docs/campaigns.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const auto tables = plan_key_docs();
  CHECK(tables.size() == 4);  // plan.json, axes[i], cells[i], runs[i]
  for (const auto& t : tables) {
    CAPTURE(t.heading);
    CHECK(hybridnav::test::doc_table(doc.str(), t.heading) == t.markdown);
  }
}
