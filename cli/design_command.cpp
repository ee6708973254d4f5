#include "cli/commands.hpp"
#include "common/number_text.hpp"
#include "engine/controller_setup.hpp"
#include "worlds/scenario_loader.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>

namespace hybridnav::cli {

namespace {

struct DesignOptions {
  std::string file;
  bool json{false};
  bool suggest{false};
};

// The controller keys controller.tuning: auto derives, as YAML to paste, and the reasons.
void print_suggestion(const engine::ControllerSetup& setup, std::ostream& out) {
  const auto& t = *setup.tuning;
  const auto& m = *setup.model;
  using common::shortest_text;
  out << "\nsuggested parameters (controller.tuning: auto derives them at every run; or paste them with "
         "tuning: manual, which then runs the same):\n";
  out << "controller:\n  mu: " << shortest_text(t.mu) << "\n";
  auto range = [&](const controller::ParameterRange& r) {
    out << "{min: " << shortest_text(r.min) << ", max: " << shortest_text(r.max)
        << ", initial: " << shortest_text(r.initial) << ", weight: " << shortest_text(r.weight)
        << ", target: " << shortest_text(r.target) << "}";
  };
  out << "  gamma1: ";
  range(t.k_ranges[0]);
  out << "\n  gamma2: ";
  range(t.k_ranges[1]);
  out << "\n";
  if (m.h > 0) {
    out << "  chi:\n";
    for (std::size_t c = 2; c < t.k_ranges.size(); ++c) {
      out << "    - ";
      range(t.k_ranges[c]);
      out << "\n";
    }
    out << "  chi_mode: " << controller::to_string(t.chi_scaling) << "\n";
    out << "  chi_arrival_distance_m: " << shortest_text(t.chi_arrival_distance_m) << "\n";
  }
  out << "  b_min: " << common::exp_text(t.log_b_min) << "\n";
  out << "  velocity_scaling: "
      << (!setup.scaling.speed_up                ? "slow_only"
          : setup.scaling.barrier_bounded        ? "barrier_bounded"
          : setup.scaling.rate_bound_per_s > 0.0 ? "rate_bounded"
                                                 : "to_limit")
      << "\n";
  if (m.barrier == controller::BarrierKind::Local) {
    out << "  barrier: local\n  local_barrier: {scope: " << (t.grouped_barrier ? "group" : "team")
        << ", swirl_kappa: " << shortest_text(m.local_swirl) << ", slide_kappa: " << shortest_text(t.slide)
        << ", yield_release: " << (m.local_yield_release ? "on" : "off") << "}\n";
  }
  out << "\nwhy:\n";
  for (const auto& line : t.reasons) out << "  " << line << "\n";
  for (const auto& c : t.checks) out << "  " << c.summary << "\n";
}

std::string var_name(std::size_t i) { return (i % 2 == 0 ? "x" : "y") + std::to_string(i / 2 + 1); }

nlohmann::json design_json(const worlds::Scenario& s, const engine::ControllerSetup& setup) {
  const auto vars = controller::VariableSet::agents(s.robots.size());
  const auto& d = setup.design;
  auto poly = [&](const controller::Polynomial& p) { return p.to_string(vars); };
  nlohmann::json j;
  j["scenario"] = s.name;
  j["robots"] = s.robots.size();
  j["explicit"] = d.explicit_data;
  for (std::size_t r = 0; r < d.p.size(); ++r)
    j["p"].push_back({{"label", d.p_labels[r]}, {"polynomial", poly(d.p[r])}});
  for (std::size_t r = 0; r < d.jacobian.rows; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < d.jacobian.cols; ++c) row.push_back(poly(d.jacobian(r, c)));
    j["J"].push_back(row);
  }
  for (std::size_t r = 0; r < d.lambda.rows; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < d.lambda.cols; ++c) row.push_back(poly(d.lambda(r, c)));
    j["Lambda"].push_back(row);
  }
  for (const auto& f : d.f_b) j["f_b"].push_back(poly(f));
  j["g"] = nlohmann::json::array();
  for (std::size_t r = 0; r < d.g.rows; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < d.g.cols; ++c) row.push_back(poly(d.g(r, c)));
    j["g"].push_back(row);
  }
  j["g_columns"] = d.g_labels;
  const auto& m = *setup.model;
  for (std::size_t i = 0; i < m.k_ranges.size(); ++i) {
    const auto& r = m.k_ranges[i];
    j["k"].push_back({{"name", i == 0   ? "gamma1"
                               : i == 1 ? "gamma2"
                                        : "chi" + std::to_string(i - 1)},
                      {"min", r.min},
                      {"max", r.max},
                      {"initial", r.initial},
                      {"weight", r.weight},
                      {"target", r.target}});
  }
  j["mu"] = m.hybrid.mu;
  j["barrier_factors"] = m.factor_count();
  j["log10_b_initial"] = setup.feasibility.log_b_initial / std::log(10.0);
  j["log10_b_min"] = m.log_b_min / std::log(10.0);
  const auto& f = setup.feasibility;
  j["diagnostics"] = {{"target_points_found", f.target_samples.size()},
                      {"collision_free_target_points",
                       std::count(f.sample_collision_free.begin(), f.sample_collision_free.end(), true)},
                      {"errors", f.errors},
                      {"warnings", f.warnings},
                      {"starts_in_jump_set", setup.starts_in_jump_set}};
  return j;
}

void print_design(const worlds::Scenario& s, const engine::ControllerSetup& setup, std::ostream& out) {
  const auto vars = controller::VariableSet::agents(s.robots.size());
  const auto& d = setup.design;
  const auto& m = *setup.model;
  auto poly = [&](const controller::Polynomial& p) { return p.to_string(vars); };
  out << "scenario " << s.name << ": N = " << s.robots.size() << " robots, n = " << m.n << " states, s = " << m.s
      << " target polynomials, h = " << m.h << " columns of g\n";
  out << (d.explicit_data ? "design: f_b, g and Lambda given explicitly by the scenario\n"
                          : "design: Algorithm 1 in closed form, Lambda = J W J^T, f_b = -W J^T p\n");
  out << "identities: J f_b + Lambda p == 0 and J g == 0 hold exactly (checked in rational arithmetic)\n\n";
  out << "p (target set V = {p = 0}):\n";
  for (std::size_t r = 0; r < d.p.size(); ++r)
    out << "  p" << r + 1 << " = " << poly(d.p[r]) << "    [" << d.p_labels[r] << "]\n";
  out << "\nJ = dp/dx (nonzero entries):\n";
  for (std::size_t r = 0; r < d.jacobian.rows; ++r) {
    out << "  row " << r + 1 << ":";
    for (std::size_t c = 0; c < d.jacobian.cols; ++c) {
      if (!d.jacobian(r, c).is_zero()) out << "  d/d" << var_name(c) << " = " << poly(d.jacobian(r, c)) << ";";
    }
    out << "\n";
  }
  out << "\nLambda (" << d.lambda.rows << " x " << d.lambda.cols << ", nonzero entries):\n";
  for (std::size_t r = 0; r < d.lambda.rows; ++r) {
    for (std::size_t c = 0; c < d.lambda.cols; ++c) {
      if (!d.lambda(r, c).is_zero())
        out << "  Lambda[" << r + 1 << "," << c + 1 << "] = " << poly(d.lambda(r, c)) << "\n";
    }
  }
  out << "\nf_b:\n";
  for (std::size_t i = 0; i < d.f_b.size(); ++i) out << "  f_b[" << var_name(i) << "] = " << poly(d.f_b[i]) << "\n";
  out << "\ng (" << d.g.rows << " x " << d.g.cols << "):\n";
  if (d.g.cols == 0) out << "  (none: the target set leaves no freedom, chi is absent)\n";
  for (std::size_t c = 0; c < d.g.cols; ++c) {
    out << "  column " << c + 1 << " (" << d.g_labels[c] << "):\n";
    for (std::size_t r = 0; r < d.g.rows; ++r) {
      if (!d.g(r, c).is_zero()) out << "    g[" << var_name(r) << "] = " << poly(d.g(r, c)) << "\n";
    }
  }
  out << "\nhybrid parameter k, box A and Pi = sum w (kappa - c)^2; mu = " << m.hybrid.mu << ":\n";
  for (std::size_t i = 0; i < m.k_ranges.size(); ++i) {
    const auto& r = m.k_ranges[i];
    out << "  "
        << (i == 0   ? "gamma1"
            : i == 1 ? "gamma2"
                     : "chi" + std::to_string(i - 1))
        << ": [" << r.min << ", " << r.max << "], k(0) = " << r.initial << ", w = " << r.weight << ", c = " << r.target
        << "\n";
  }
  const auto& f = setup.feasibility;
  out << "\nbarrier b: " << m.factor_count() << " factors (" << m.obstacle_names.size() << " obstacles x "
      << s.robots.size() << " robots + " << s.robots.size() * (s.robots.size() - 1) / 2 << " pairs); b(x0) = 1e"
      << f.log_b_initial / std::log(10.0) << ", b_min = 1e" << m.log_b_min / std::log(10.0) << "\n";
  out << "\ndiagnostics:\n";
  const auto free = std::count(f.sample_collision_free.begin(), f.sample_collision_free.end(), true);
  out << "  V is not empty: " << f.target_samples.size() << " points found by Newton projection from x(0), " << free
      << " of them collision-free\n";
  for (const auto& w : f.warnings) out << "  warning: " << w << "\n";
  if (f.warnings.empty()) out << "  Lambda + Lambda^T positive definite and Assumption 3 hold at every sampled point\n";
  out << "  initial state collision-free: every barrier factor is strictly on its free side\n";
  out << "  jump condition at t = 0: " << (setup.starts_in_jump_set ? "holds (k jumps at once)" : "does not hold")
      << "\n";
}

}  // namespace

CommandRunner add_design_command(CLI::App& app) {
  auto opts = std::make_shared<DesignOptions>();
  CLI::App* cmd =
      app.add_subcommand("design",
                         "Run Algorithm 1 on a scenario and print p, J, Lambda, f_b and g, the parameter box and the\n"
                         "feasibility diagnostics (V not empty, Lambda + Lambda^T positive definite, Assumption 3,\n"
                         "collision-free start, jump condition at t = 0).");
  cmd->add_option("SCENARIO", opts->file, "scenario file")->required();
  cmd->add_flag("--json", opts->json, "print the same as JSON");
  cmd->add_flag("--suggest", opts->suggest,
                "derive A, k(0), b_min and mu from the scenario's scales (as controller.tuning: auto), check them "
                "with a short kinematic run, and print them with the reasons");
  return [opts]() {
    worlds::Scenario s;
    engine::ControllerSetup setup;
    try {
      s = worlds::load_scenario_file(opts->file);
      setup = engine::build_controller(s, opts->suggest);
    } catch (const worlds::ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return static_cast<int>(kInvalidInput);
    }
    if (opts->json) {
      std::cout << design_json(s, setup).dump(2) << "\n";
    } else {
      print_design(s, setup, std::cout);
      if (setup.tuning) print_suggestion(setup, std::cout);
    }
    return static_cast<int>(kOk);
  };
}

}  // namespace hybridnav::cli
