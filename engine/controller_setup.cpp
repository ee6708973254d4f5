#include "engine/controller_setup.hpp"

#include "controller/baseline_controllers.hpp"
#include "controller/external_controller.hpp"
#include "worlds/scenario_loader.hpp"

#include <algorithm>
#include <limits>

namespace hybridnav::engine {

using controller::Polynomial;
using controller::PolynomialMatrix;
using controller::Rational;
using controller::VarIndex;

namespace {

PolynomialMatrix to_matrix(const std::vector<std::vector<worlds::PolynomialText>>& rows) {
  const std::size_t r = rows.size();
  const std::size_t c = r ? rows[0].size() : 0;
  PolynomialMatrix m(r, c);
  for (std::size_t i = 0; i < r; ++i) {
    for (std::size_t j = 0; j < c && j < rows[i].size(); ++j) m(i, j) = rows[i][j].polynomial;
  }
  return m;
}

std::vector<Rational> weight_matrix(const worlds::WeightMatrixSettings& w, std::size_t n_agents) {
  using K = worlds::WeightMatrixSettings::Kind;
  const std::size_t n = 2 * n_agents;
  std::vector<Rational> out;
  switch (w.kind) {
    case K::Identity:
      return out;
    case K::Scalar:
      out.assign(n * n, Rational(0));
      for (std::size_t i = 0; i < n; ++i) out[i * n + i] = w.values.at(0);
      return out;
    case K::Diagonal:
      out.assign(n * n, Rational(0));
      for (std::size_t i = 0; i < n; ++i) out[i * n + i] = w.values.at(i);
      return out;
    case K::AgentBlocks:
      out.assign(n * n, Rational(0));
      for (std::size_t a = 0; a < n_agents; ++a) {
        for (std::size_t b = 0; b < n_agents; ++b) {
          for (std::size_t d = 0; d < 2; ++d) out[(2 * a + d) * n + (2 * b + d)] = w.values.at(a * n_agents + b);
        }
      }
      return out;
    case K::Full:
      return w.values;
  }
  return out;
}

worlds::ScenarioDiagnostic diagnostic(const worlds::Scenario& s, const std::string& key, const std::string& message,
                                      const std::string& detail = "") {
  worlds::ScenarioDiagnostic d;
  // The key's own place, else its closest written parent, else the top of the file.
  std::string at = key;
  while (!at.empty() && !s.locations.count(at)) {
    const std::size_t cut = at.find_last_of(".[");
    at = cut == std::string::npos ? std::string() : at.substr(0, cut);
  }
  d.location = worlds::location_of(s, at);
  d.key_path = key;
  d.message = message;
  d.detail = detail;
  return d;
}

// The design of a problem without targets: J 0 x n, Lambda 0 x 0, f_b = 0 and g with no columns.
controller::Design empty_design(const controller::NavigationProblem& problem) {
  controller::Design d;
  d.n_agents = problem.n_agents;
  d.jacobian = PolynomialMatrix(0, 2 * problem.n_agents);
  d.lambda = PolynomialMatrix(0, 0);
  d.f_b.assign(2 * problem.n_agents, Polynomial());
  d.g = PolynomialMatrix(2 * problem.n_agents, 0);
  return d;
}

}  // namespace

std::shared_ptr<const controller::Controller> make_controller(const worlds::Scenario& s,
                                                              std::shared_ptr<const controller::NavigationModel> model,
                                                              const controller::CommandScaling& scaling) {
  const worlds::ControllerSettings& c = s.controller;
  switch (c.type) {
    case controller::ControllerType::Hybrid:
      return std::make_shared<const controller::HybridController>(std::move(model), scaling);
    case controller::ControllerType::BarrierCertificate:
      return std::make_shared<const controller::BarrierCertificateController>(
          std::move(model), scaling, c.baseline, c.barrier_certificate,
          controller::ArenaRectangle{s.arena.x_min_m, s.arena.x_max_m, s.arena.y_min_m, s.arena.y_max_m});
    case controller::ControllerType::Orca:
      return std::make_shared<const controller::OrcaController>(std::move(model), scaling, c.baseline, c.orca,
                                                                s.timing.control_period_s);
    case controller::ControllerType::External:
      return std::make_shared<const controller::ExternalController>(std::move(model));
  }
  throw std::logic_error("unknown controller type");
}

std::vector<double> initial_positions(const worlds::Scenario& s) {
  std::vector<double> x;
  for (const auto& r : s.robots) {
    x.push_back(r.initial.x_m);
    x.push_back(r.initial.y_m);
  }
  return x;
}

std::vector<double> initial_headings(const worlds::Scenario& s) {
  std::vector<double> th;
  for (const auto& r : s.robots) th.push_back(r.initial.theta_rad);
  return th;
}

double local_barrier_margin_m(const worlds::Scenario& s) {
  if (s.controller.local_barrier.margin_m) return *s.controller.local_barrier.margin_m;
  double v_max = 0.0;
  for (const auto& r : s.robots) v_max = std::max(v_max, r.body.v_max_mps);
  return 2.0 * v_max * kLocalBarrierReactionTicks * s.timing.control_period_s;
}

controller::NavigationProblem make_navigation_problem(const worlds::Scenario& s) {
  controller::NavigationProblem p;
  const std::size_t n_agents = s.robots.size();
  p.n_agents = n_agents;
  const controller::VariableSet xy = controller::VariableSet::planar();
  for (std::size_t i = 0; i < n_agents; ++i) {
    const std::vector<VarIndex> to_agent = {static_cast<VarIndex>(2 * i), static_cast<VarIndex>(2 * i + 1)};
    for (const auto& patrol : s.patrol) {
      if (std::find(patrol.robots.begin(), patrol.robots.end(), i) == patrol.robots.end()) continue;
      for (const auto& poly : patrol.polynomials) {
        p.targets.push_back(poly.polynomial.rename(to_agent));
        p.target_labels.push_back("robot " + std::to_string(i + 1) + " patrol " + poly.polynomial.to_string(xy));
      }
    }
  }
  for (std::size_t k = 0; k < s.formation.size(); ++k) {
    p.targets.push_back(s.formation[k].polynomial);
    p.target_labels.push_back("formation " + std::to_string(k + 1));
  }
  for (const auto& o : s.obstacles) {
    controller::ObstacleBoundary b;
    b.name = o.name;
    b.boundary = o.boundary.polynomial;
    b.free_side = o.free_side == worlds::FreeSide::Initial ? 0 : o.free_side == worlds::FreeSide::Positive ? 1 : -1;
    p.obstacles.push_back(b);
  }
  for (const auto& r : s.robots) p.collision_radii_m.push_back(r.collision_radius_m);
  p.initial_state = initial_positions(s);
  if (s.controller.explicit_design) {
    controller::ExplicitDesignData e;
    for (const auto& f : s.controller.explicit_design->f_b) e.f_b.push_back(f.polynomial);
    e.g = to_matrix(s.controller.explicit_design->g);
    if (e.g.rows == 0) e.g = PolynomialMatrix(2 * n_agents, 0);
    e.lambda = to_matrix(s.controller.explicit_design->lambda);
    p.explicit_design = e;
  }
  p.weight_matrix = weight_matrix(s.controller.weight_matrix, n_agents);
  // The hybrid settings as the scenario holds them; the local barrier's margin and deltas from its
  // scenario form (the speed limits, the obstacles' names).
  auto& h = p.hybrid;
  const auto& c = s.controller;
  h = c.hybrid;
  h.local_barrier.margin_m = local_barrier_margin_m(s);
  h.local_barrier.pair_delta_m2 = c.local_barrier.pair_delta_m2.value_or(0.0);
  h.local_barrier.swirl = c.local_barrier.swirl_kappa.value_or(0.0);
  h.local_barrier.slide = c.local_barrier.slide_kappa.value_or(0.0);
  if (!c.local_barrier.obstacle_delta.empty()) {
    for (const auto& o : s.obstacles) {
      const auto it = c.local_barrier.obstacle_delta.find(o.name);
      h.local_barrier.obstacle_delta.push_back(it == c.local_barrier.obstacle_delta.end() ? 0.0 : it->second);
    }
  }
  return p;
}

ControllerSetup build_controller(const worlds::Scenario& s) { return build_controller(s, false); }

ControllerSetup build_controller(const worlds::Scenario& s, bool force_auto_tuning) {
  ControllerSetup setup;
  std::vector<worlds::ScenarioDiagnostic> errors;
  setup.problem = make_navigation_problem(s);
  const bool auto_tuning = force_auto_tuning || s.controller.tuning == worlds::Tuning::Auto;
  if (auto_tuning && s.controller.type == controller::ControllerType::Hybrid &&
      !s.locations.count("controller.barrier")) {
    // The product barrier spans many decades between the start and V, which no constant gamma
    // bridges: auto tuning uses the local barrier unless controller.barrier is written.
    setup.problem.hybrid.barrier = controller::BarrierKind::Local;
  }
  const controller::VariableSet vars = controller::VariableSet::agents(s.robots.size());
  try {
    if (setup.problem.targets.empty() && s.controller.type == controller::ControllerType::External) {
      setup.design = empty_design(setup.problem);  // driven from outside: no target set to design for
    } else {
      setup.design = controller::build_design(setup.problem);
    }
  } catch (const controller::DesignError& e) {
    const std::string what = e.what();
    std::string key = setup.problem.explicit_design ? "controller.explicit" : "controller";
    if (what.starts_with("the exact design")) {  // too large: located at the targets
      key = what.find("share is formation") != std::string::npos ? "formation" : "patrol";
    }
    errors.push_back(diagnostic(s, key, what));
    throw worlds::ScenarioError(errors);
  }
  const auto failures = controller::check_identities(setup.design);
  for (const auto& f : failures) {
    const bool fb = f.component.find("f_b") != std::string::npos;
    errors.push_back(diagnostic(s, fb ? "controller.explicit.f_b" : "controller.explicit.g",
                                std::string("the explicit design fails ") +
                                    (fb ? "J f_b + Lambda p == 0" : "J g == 0") + ": " + f.component +
                                    " has the residual " + f.residual.to_string(vars)));
  }
  if (!errors.empty()) throw worlds::ScenarioError(errors);

  std::vector<controller::UnicycleLimits> unicycle;
  for (const auto& r : s.robots) unicycle.push_back({r.lookahead_m, r.body.v_max_mps, r.body.omega_max_radps});
  const std::vector<double> x0 = initial_positions(s);
  // The draft model (b_min = 1) is what the feasibility check and the tuning read; the model that
  // runs is made from it, with b_min (and the tuning) resolved, and is const from then on.
  controller::NavigationModel model;
  try {
    const controller::NavigationModel draft = controller::compile_model(setup.problem, setup.design, unicycle);
    setup.feasibility = controller::check_feasibility(draft, x0, 40, s.seed);
    for (const auto& e : setup.feasibility.errors) {
      errors.push_back(diagnostic(s, e.find("initial state") != std::string::npos ? "robots" : "patrol", e));
    }
    if (!errors.empty()) throw worlds::ScenarioError(errors);
    // chi scales the columns of g: without columns a chi list or chi_mode is written in vain.
    if (setup.design.g.cols == 0 && s.controller.type == controller::ControllerType::Hybrid) {
      for (const char* key : {"controller.chi", "controller.chi_mode"}) {
        if (!s.locations.count(key)) continue;
        const worlds::SourceLocation at = worlds::location_of(s, key);
        setup.feasibility.warnings.push_back(
            std::string(key) + (at.line > 0 ? " (line " + std::to_string(at.line) + ")" : " (" + at.file + ")") +
            " is unused: g has no columns (the targets leave no motion along the target set), so there is no chi");
      }
    }
    model = controller::with_resolved_b_min(draft, setup.feasibility);
  } catch (const controller::DesignError& e) {
    const std::string what = e.what();
    const char* key = what.find("chi") != std::string::npos     ? "controller.chi"
                      : what.find("b_min") != std::string::npos ? "controller.b_min"
                                                                : "robots";
    errors.push_back(diagnostic(s, key, what));
    throw worlds::ScenarioError(errors);
  }
  setup.scaling = s.controller.scaling;
  // tuning: auto undoes the barrier's slowdown of the groups still arriving (velocity_scaling:
  // barrier_bounded; with b of the team it is slow_only) unless velocity_scaling is written.
  const bool auto_speed_up = auto_tuning && s.controller.type == controller::ControllerType::Hybrid &&
                             model.barrier == controller::BarrierKind::Local &&
                             !s.locations.count("controller.velocity_scaling");
  // Point targets (g has no columns): rate_bounded instead, to the limit with V decaying at most at
  // 2 kRateBoundPerS, so that the approach ends as fast as the barrier certificates' task gain.
  const bool auto_rate_bounded = auto_speed_up && setup.design.g.cols == 0;
  if (auto_speed_up) {
    setup.scaling.speed_up = true;
    setup.scaling.barrier_bounded = !auto_rate_bounded;
    setup.scaling.rate_bound_per_s = auto_rate_bounded ? controller::kRateBoundPerS : 0.0;
  }
  // b per robot group as written (tuning: manual); tuning: auto decides it below unless written.
  model.grouped_barrier = model.barrier == controller::BarrierKind::Local && model.n_groups > 0 &&
                          s.controller.local_barrier.scope == worlds::LocalBarrierScope::Group;
  // tuning: auto turns the collision term (swirl kappa = 1) where g has no columns (point targets:
  // no patrol breaks a symmetric jam) unless controller.local_barrier.swirl_kappa is written.
  const bool auto_swirl = auto_tuning && s.controller.type == controller::ControllerType::Hybrid &&
                          model.barrier == controller::BarrierKind::Local && setup.design.g.cols == 0 &&
                          !s.controller.local_barrier.swirl_kappa;
  if (auto_swirl) model.local_swirl = 1.0;
  // The yield release (b per group): on under tuning: auto unless controller.local_barrier.yield_release is written.
  const worlds::YieldRelease release = s.controller.local_barrier.yield_release;
  model.local_yield_release =
      model.barrier == controller::BarrierKind::Local &&
      (release == worlds::YieldRelease::On || (release == worlds::YieldRelease::Auto && auto_tuning));
  if (auto_tuning) {
    controller::TuningInputs in;
    double v_min = std::numeric_limits<double>::infinity();
    for (const auto& r : s.robots) v_min = std::min(v_min, r.body.v_max_mps);
    in.patrol_speed_mps = s.controller.scaling.fraction * v_min;
    in.control_period_s = s.timing.control_period_s;
    in.check_duration_s = std::min(20.0, s.timing.duration_s);
    in.chi_given = !s.controller.hybrid.chi.empty();
    in.grouped_barrier = s.controller.local_barrier.scope == worlds::LocalBarrierScope::Auto    ? -1
                         : s.controller.local_barrier.scope == worlds::LocalBarrierScope::Group ? 1
                                                                                                : 0;
    in.arrival_distance_given = s.locations.count("controller.chi_arrival_distance_m") > 0;
    in.slide_given = s.controller.local_barrier.slide_kappa.has_value();
    setup.tuning = controller::auto_tune(model, setup.feasibility, x0, setup.scaling, in);
    if (auto_rate_bounded) {
      setup.tuning->reasons.push_back(
          "velocity_scaling: rate_bounded (not written; g has no columns): F may exceed 1 up to the speed limits, "
          "but V decays at most at 2/s, so every robot approaches its point at rate 1/s at most near the end (the "
          "barrier certificates' task gain) instead of gamma1 b^2, and none jitters at its goal");
    } else if (auto_speed_up) {
      setup.tuning->reasons.push_back(
          "velocity_scaling: barrier_bounded (not written): F may exceed 1 by up to 1 / b_G^2 of the least slowed "
          "robot group still away from its targets, and not once all have arrived (with b of the whole team it is "
          "slow_only): a crowd its barrier slows everywhere keeps moving, and at the goals the commands decay");
    }
    if (auto_swirl) {
      setup.tuning->reasons.push_back(
          "local_barrier.swirl_kappa = 1 (not written; g has no columns, so no patrol breaks a symmetric jam): the "
          "collision term -gamma2 a eta turns by 45 degrees (eta + R eta, R the quarter turn), so robots that meet "
          "head-on pass each other instead of stopping; R is skew, so a / b still decreases along it and l keeps "
          "its form");
    }
  }
  setup.model = std::make_shared<const controller::NavigationModel>(
      setup.tuning ? controller::tuned_model(model, *setup.tuning) : std::move(model));
  controller::ControllerWorkspace ws(*setup.model);
  setup.starts_in_jump_set = controller::starts_in_jump_set(*setup.model, x0, ws);
  setup.controller = make_controller(s, setup.model, setup.scaling);
  return setup;
}

}  // namespace hybridnav::engine
