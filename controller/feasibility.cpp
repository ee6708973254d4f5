#include "controller/feasibility.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

namespace hybridnav::controller {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

Eigen::MatrixXd dense_jacobian(const NavigationModel& m, const std::vector<double>& x, Eigen::VectorXd& p) {
  std::vector<double> vals(m.s), nz(m.p.jacobian_nnz());
  m.p.evaluate(x, vals, nz);
  p = Eigen::Map<Eigen::VectorXd>(vals.data(), static_cast<Eigen::Index>(m.s));
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m.s), static_cast<Eigen::Index>(m.n));
  const auto rows = m.p.jacobian_rows();
  const auto cols = m.p.jacobian_cols();
  for (std::size_t z = 0; z < nz.size(); ++z) j(rows[z], cols[z]) = nz[z];
  return j;
}

}  // namespace

void resolve_b_min(NavigationModel& m, const FeasibilityReport& report) {
  switch (m.hybrid.b_min_choice) {
    case BMinChoice::Initial:
      if (!report.initial_collision_free) {
        throw DesignError(report.errors.empty() ? "the initial state is in collision" : report.errors.front());
      }
      m.log_b_min = report.log_b_initial;
      return;
    case BMinChoice::Target:
      if (!report.target_found || std::none_of(report.sample_collision_free.begin(), report.sample_collision_free.end(),
                                               [](bool b) { return b; })) {
        throw DesignError("b_min: target needs a collision-free point of V, and none was found");
      }
      m.log_b_min = report.min_log_b_on_target;
      return;
    case BMinChoice::Value:
      if (!(m.hybrid.b_min_value > 0)) throw DesignError("b_min must be positive");
      m.log_b_min = std::log(m.hybrid.b_min_value);
      return;
  }
}

bool project_onto_target(const NavigationModel& m, std::vector<double>& x, double tol, int max_iterations) {
  Eigen::VectorXd p;
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::MatrixXd j = dense_jacobian(m, x, p);
    if (!p.allFinite()) return false;
    if (p.lpNorm<Eigen::Infinity>() < tol) return true;
    const Eigen::VectorXd step = j.completeOrthogonalDecomposition().solve(p);
    if (!step.allFinite()) return false;
    // Damp steps longer than 0.5 m (0.25 sqrt(N) m beyond 4 robots, so that every robot of a
    // large team can still move about 0.25 m per iteration): keeps the iteration near its start.
    const double len = step.norm();
    const double max_len = std::max(0.5, 0.25 * std::sqrt(static_cast<double>(m.n_agents)));
    const double damp = len > max_len ? max_len / len : 1.0;
    for (std::size_t i = 0; i < m.n; ++i) x[i] -= damp * step(static_cast<Eigen::Index>(i));
  }
  dense_jacobian(m, x, p);
  return p.allFinite() && p.lpNorm<Eigen::Infinity>() < tol;
}

FeasibilityReport check_feasibility(const NavigationModel& m, const std::vector<double>& x0, std::size_t max_samples,
                                    std::uint64_t seed) {
  FeasibilityReport report;
  std::vector<double> factors(m.factor_count());

  // The initial state must be strictly collision-free.
  barrier_factors(m, x0, factors);
  double log_b0 = 0.0;
  bool initial_ok = true;
  for (std::size_t f = 0; f < factors.size(); ++f) {
    if (!(factors[f] > 0)) {
      initial_ok = false;
      report.errors.push_back("the initial state is in collision: " + m.factor_name(f) + " (barrier factor " +
                              fmt(factors[f]) + ", must be > 0)");
    } else {
      log_b0 += std::log(factors[f]);
    }
  }
  if (initial_ok && m.barrier == BarrierKind::Local) log_b0 = log_barrier(m, factors);
  report.log_b_initial = log_b0;
  report.initial_collision_free = initial_ok;
  if (initial_ok && std::abs(log_b0) > 30.0 * std::log(10.0)) {
    report.warnings.push_back("b at the initial state is 1e" + fmt(log_b0 / std::log(10.0)) +
                              ": the product of " + std::to_string(factors.size()) +
                              " barrier factors spans so many decades that gamma1 b^2 and the barrier term "
                              "differ by far more than any gamma can balance; the method as printed does not scale "
                              "to this many robots: set controller.barrier: local (only factors within "
                              "controller.local_barrier.margin_m of contact count)");
  }

  // Points of V: Newton projection from x0, then from perturbed starts if needed.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> base;
  double best_residual = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 8 && base.empty(); ++attempt) {
    std::vector<double> x = x0;
    if (attempt > 0) {
      for (double& xi : x) xi += 0.2 * attempt * gauss(rng);
    }
    if (project_onto_target(m, x)) {
      base = x;
    } else {
      Eigen::VectorXd p;
      dense_jacobian(m, x, p);
      if (p.allFinite()) best_residual = std::min(best_residual, p.norm());
    }
  }
  if (base.empty()) {
    report.errors.push_back("the target set V = {p = 0} appears empty: Newton projection from the initial state "
                            "(and 7 perturbed starts) does not reach p = 0 (smallest |p| " + fmt(best_residual) +
                            "); the patrol and formation polynomials cannot all vanish together");
    return report;
  }
  report.target_found = true;
  report.target_samples.push_back(base);
  // Move along random combinations of g's columns and project back.
  if (m.h > 0) {
    std::vector<double> gvals(m.g.size());
    for (std::size_t tries = 0; report.target_samples.size() < max_samples && tries < 4 * max_samples; ++tries) {
      std::vector<double> x = report.target_samples[rng() % report.target_samples.size()];
      m.g.evaluate(x, gvals);
      std::vector<double> dir(m.n, 0.0);
      std::vector<double> coef(m.h);
      for (double& c : coef) c = gauss(rng);
      for (std::size_t z = 0; z < gvals.size(); ++z) dir[m.g_row[z]] += gvals[z] * coef[m.g_col[z]];
      double norm = 0.0;
      for (double d : dir) norm += d * d;
      norm = std::sqrt(norm);
      if (norm == 0.0) continue;
      const double step = 0.3 / norm;
      for (std::size_t i = 0; i < m.n; ++i) x[i] += step * dir[i];
      if (project_onto_target(m, x)) report.target_samples.push_back(x);
    }
  }

  // None of the samples collision-free? Robots that start bunched on one curve stay bunched in
  // the samples above; walk each robot alone along its column of g, by steps up to 1 m, until the
  // robots spread out (or 400 steps), and keep the first collision-free point found.
  auto collision_free_at = [&](const std::vector<double>& x) {
    barrier_factors(m, x, factors);
    return std::all_of(factors.begin(), factors.end(), [](double f) { return f > 0; });
  };
  if (m.h > 0 && std::none_of(report.target_samples.begin(), report.target_samples.end(), collision_free_at)) {
    std::vector<double> gvals(m.g.size());
    std::vector<double> x = report.target_samples.front();
    std::uniform_real_distribution<double> length(0.05, 1.0);
    for (int step = 0; step < 400; ++step) {
      m.g.evaluate(x, gvals);
      const std::size_t c = rng() % m.h;
      std::vector<double> dir(m.n, 0.0);
      for (std::size_t z = 0; z < gvals.size(); ++z) {
        if (m.g_col[z] == c) dir[m.g_row[z]] += gvals[z];
      }
      double norm = 0.0;
      for (double d : dir) norm += d * d;
      norm = std::sqrt(norm);
      if (norm == 0.0) continue;
      const double signed_step = (gauss(rng) < 0 ? -1.0 : 1.0) * length(rng) / norm;
      std::vector<double> y = x;
      for (std::size_t i = 0; i < m.n; ++i) y[i] += signed_step * dir[i];
      if (!project_onto_target(m, y)) continue;
      x = y;
      if (collision_free_at(x)) {
        report.target_samples.push_back(x);
        break;
      }
    }
  }

  // Lambda + Lambda^T positive definite, and Assumption 3, at every sample.
  std::vector<double> lam(m.lambda.size());
  std::size_t not_pd = 0;
  double worst_eig = std::numeric_limits<double>::infinity();
  std::map<std::size_t, std::pair<std::size_t, double>> violations;  // factor -> (count, worst value)
  std::size_t collision_free = 0;
  double min_log_b = std::numeric_limits<double>::infinity();
  for (const auto& x : report.target_samples) {
    m.lambda.evaluate(x, lam);
    Eigen::MatrixXd l = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m.s), static_cast<Eigen::Index>(m.s));
    for (std::size_t z = 0; z < lam.size(); ++z) l(m.lambda_row[z], m.lambda_col[z]) += lam[z];
    const Eigen::MatrixXd sym = l + l.transpose();
    const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues();
    const double emin = eig.size() ? eig.minCoeff() : 1.0;
    const double emax = eig.size() ? std::max(eig.maxCoeff(), 0.0) : 1.0;
    if (!(emin > 1e-12 * std::max(emax, 1.0))) {
      ++not_pd;
      worst_eig = std::min(worst_eig, emin);
    }
    barrier_factors(m, x, factors);
    bool free = true;
    double log_b = 0.0;
    for (std::size_t f = 0; f < factors.size(); ++f) {
      if (!(factors[f] > 0)) {
        free = false;
        auto& v = violations[f];
        ++v.first;
        v.second = v.first == 1 ? factors[f] : std::min(v.second, factors[f]);
      } else {
        log_b += std::log(factors[f]);
      }
    }
    if (free && m.barrier == BarrierKind::Local) log_b = log_barrier(m, factors);
    report.sample_collision_free.push_back(free);
    if (free) {
      ++collision_free;
      min_log_b = std::min(min_log_b, log_b);
    }
  }
  const std::size_t total = report.target_samples.size();
  if (not_pd == total) {
    report.errors.push_back("Lambda + Lambda^T is not positive definite at any of the " + std::to_string(total) +
                            " sampled points of V (smallest eigenvalue " + fmt(worst_eig) +
                            "): V = |p|^2 does not decrease along f_b; check the target polynomials for "
                            "singular points or dependent rows");
  } else if (not_pd > 0) {
    report.warnings.push_back("Lambda + Lambda^T is not positive definite at " + std::to_string(not_pd) + " of " +
                              std::to_string(total) + " sampled points of V (smallest eigenvalue " + fmt(worst_eig) + ")");
  }
  for (const auto& [f, v] : violations) {
    report.warnings.push_back("Assumption 3 fails at " + std::to_string(v.first) + " of " + std::to_string(total) +
                              " sampled points of V: " + m.factor_name(f) + " (barrier factor down to " +
                              fmt(v.second) + ")");
  }
  if (collision_free == 0 && (m.hybrid.b_min_choice == BMinChoice::Target || m.n_agents <= 8)) {
    report.errors.push_back("no sampled point of V is collision-free (Assumption 3): the targets put robots inside "
                            "obstacles or closer than their collision radii allow");
  } else if (collision_free == 0) {
    // Random moves along g rarely separate many robots projected onto one curve: with more than
    // 8 robots this is the sampler's limit more than evidence against Assumption 3.
    report.warnings.push_back("no sampled point of V is collision-free (Assumption 3 unconfirmed): the " +
                              std::to_string(total) + " samples, projected from the initial state, leave some robots "
                              "too close; with " + std::to_string(m.n_agents) +
                              " robots V may still have free points the sampler missed");
  } else {
    report.min_log_b_on_target = min_log_b;
  }
  return report;
}

}  // namespace hybridnav::controller
