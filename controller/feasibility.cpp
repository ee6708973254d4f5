#include "controller/feasibility.hpp"
#include "common/number_text.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

namespace hybridnav::controller {

namespace {

std::string fmt(double v) { return common::significant_text(v, 4); }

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

// Above this many state dimensions (128 robots) the projection and the check of Lambda work on
// the connected components of the problem (targets that share a variable or a Lambda entry), one
// small dense block at a time; below it, on the dense J and Lambda as always (the same numbers as
// before for every smaller scenario).
constexpr std::size_t kComponentThreshold = 256;

// Targets and state coordinates of each connected component.
struct Components {
  std::vector<std::vector<std::size_t>> rows;  // target indices
  std::vector<std::vector<std::size_t>> cols;  // state indices (sorted)
  std::vector<std::size_t> of_row;             // component of each target
};

Components components_of(const NavigationModel& m) {
  std::vector<std::size_t> parent(m.s);
  for (std::size_t i = 0; i < m.s; ++i) parent[i] = i;
  const auto find = [&](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const auto unite = [&](std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  std::vector<std::ptrdiff_t> first_row(m.n, -1);
  const auto rows = m.p.jacobian_rows();
  const auto cols = m.p.jacobian_cols();
  for (std::size_t z = 0; z < rows.size(); ++z) {
    if (first_row[cols[z]] < 0) first_row[cols[z]] = rows[z];
    unite(static_cast<std::size_t>(first_row[cols[z]]), rows[z]);
  }
  for (std::size_t z = 0; z < m.lambda_row.size(); ++z) unite(m.lambda_row[z], m.lambda_col[z]);
  Components c;
  c.of_row.assign(m.s, 0);
  std::map<std::size_t, std::size_t> index;
  for (std::size_t i = 0; i < m.s; ++i) {
    const auto [it, fresh] = index.emplace(find(i), c.rows.size());
    if (fresh) {
      c.rows.emplace_back();
      c.cols.emplace_back();
    }
    c.of_row[i] = it->second;
    c.rows[it->second].push_back(i);
  }
  std::vector<bool> seen(m.n, false);
  for (std::size_t z = 0; z < rows.size(); ++z) {
    if (seen[cols[z]]) continue;
    seen[cols[z]] = true;
    c.cols[c.of_row[rows[z]]].push_back(cols[z]);
  }
  for (auto& v : c.cols) std::sort(v.begin(), v.end());
  return c;
}

// Gauss-Newton projection of each component on its own block of J: the least-squares step of a
// block-diagonal J is the blocks' steps side by side. Each component's step is damped to
// max(1, 0.25 sqrt(its robots)) m, so a robot of a large team moves up to 1 m per iteration.
bool project_by_components(const NavigationModel& m, const Components& c, std::vector<double>& x, double tol,
                           int max_iterations) {
  std::vector<double> vals(m.s), nz(m.p.jacobian_nnz());
  const auto rows = m.p.jacobian_rows();
  const auto cols = m.p.jacobian_cols();
  // Position of each target and coordinate inside its component's block.
  std::vector<std::size_t> row_pos(m.s), col_pos(m.n, 0);
  for (const auto& r : c.rows) {
    for (std::size_t k = 0; k < r.size(); ++k) row_pos[r[k]] = k;
  }
  for (const auto& v : c.cols) {
    for (std::size_t k = 0; k < v.size(); ++k) col_pos[v[k]] = k;
  }
  std::vector<std::vector<std::size_t>> entries(c.rows.size());  // nonzeros of each block
  for (std::size_t z = 0; z < rows.size(); ++z) entries[c.of_row[rows[z]]].push_back(z);
  for (int it = 0; it <= max_iterations; ++it) {
    m.p.evaluate(x, vals, nz);
    double worst = 0.0;
    for (double v : vals) {
      if (!std::isfinite(v)) return false;
      worst = std::max(worst, std::abs(v));
    }
    if (worst < tol) return true;
    if (it == max_iterations) return false;
    for (std::size_t k = 0; k < c.rows.size(); ++k) {
      const auto& r = c.rows[k];
      double block_worst = 0.0;
      for (std::size_t i : r) block_worst = std::max(block_worst, std::abs(vals[i]));
      if (block_worst < tol || c.cols[k].empty()) continue;
      Eigen::MatrixXd j =
          Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(c.cols[k].size()));
      for (std::size_t z : entries[k])
        j(static_cast<Eigen::Index>(row_pos[rows[z]]), static_cast<Eigen::Index>(col_pos[cols[z]])) = nz[z];
      Eigen::VectorXd p(static_cast<Eigen::Index>(r.size()));
      for (std::size_t q = 0; q < r.size(); ++q) p(static_cast<Eigen::Index>(q)) = vals[r[q]];
      const Eigen::VectorXd step = j.completeOrthogonalDecomposition().solve(p);
      if (!step.allFinite()) return false;
      const double len = step.norm();
      const double max_len = std::max(1.0, 0.25 * std::sqrt(0.5 * static_cast<double>(c.cols[k].size())));
      const double damp = len > max_len ? max_len / len : 1.0;
      for (std::size_t q = 0; q < c.cols[k].size(); ++q) x[c.cols[k][q]] -= damp * step(static_cast<Eigen::Index>(q));
    }
  }
  return false;
}

// Smallest and largest eigenvalue of Lambda + Lambda^T from its components' blocks.
std::pair<double, double> lambda_eigen_range(const NavigationModel& m, const Components& c,
                                             const std::vector<double>& lam) {
  std::vector<std::size_t> row_pos(m.s);
  for (const auto& r : c.rows) {
    for (std::size_t k = 0; k < r.size(); ++k) row_pos[r[k]] = k;
  }
  std::vector<Eigen::MatrixXd> blocks;
  for (const auto& r : c.rows) {
    blocks.push_back(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(r.size())));
  }
  for (std::size_t z = 0; z < lam.size(); ++z) {
    const std::size_t a = m.lambda_row[z], b = m.lambda_col[z];
    blocks[c.of_row[a]](static_cast<Eigen::Index>(row_pos[a]), static_cast<Eigen::Index>(row_pos[b])) += lam[z];
  }
  double emin = std::numeric_limits<double>::infinity();
  double emax = -std::numeric_limits<double>::infinity();
  for (const auto& l : blocks) {
    const Eigen::MatrixXd sym = l + l.transpose();
    const Eigen::VectorXd eig =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues();
    if (eig.size() == 0) continue;
    emin = std::min(emin, eig.minCoeff());
    emax = std::max(emax, eig.maxCoeff());
  }
  if (!std::isfinite(emin)) return {1.0, 1.0};
  return {emin, std::max(emax, 0.0)};
}

}  // namespace

bool works_by_components(const NavigationModel& m) { return m.n > kComponentThreshold; }

std::pair<double, double> lambda_eigen_range_by_components(const NavigationModel& m, std::span<const double> lam) {
  return lambda_eigen_range(m, components_of(m), std::vector<double>(lam.begin(), lam.end()));
}

double resolved_log_b_min(const NavigationModel& m, const FeasibilityReport& report) {
  switch (m.hybrid.b_min_choice) {
    case BMinChoice::Initial:
      if (!report.initial_collision_free) {
        throw DesignError(report.errors.empty() ? "the initial state is in collision" : report.errors.front());
      }
      return report.log_b_initial;
    case BMinChoice::Target:
      if (!report.target_found || std::none_of(report.sample_collision_free.begin(), report.sample_collision_free.end(),
                                               [](bool b) { return b; })) {
        throw DesignError("b_min: target needs a collision-free point of V, and none was found");
      }
      return report.min_log_b_on_target;
    case BMinChoice::Value:
      if (!(m.hybrid.b_min_value > 0)) throw DesignError("b_min must be positive");
      return std::log(m.hybrid.b_min_value);
  }
  throw DesignError("b_min: unknown choice");
}

NavigationModel with_resolved_b_min(const NavigationModel& draft, const FeasibilityReport& report) {
  const double log_b_min = resolved_log_b_min(draft, report);
  NavigationModel model = draft;
  model.log_b_min = log_b_min;
  return model;
}

bool project_onto_target(const NavigationModel& m, std::vector<double>& x, double tol, int max_iterations) {
  if (m.n > kComponentThreshold) return project_by_components(m, components_of(m), x, tol, max_iterations);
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
    } else if (!std::isfinite(factors[f])) {
      // Coordinates so large that a polynomial overflows: nothing downstream could be finite.
      initial_ok = false;
      report.errors.push_back("the initial state gives a barrier factor beyond the range of a double: " +
                              m.factor_name(f) + " (the positions or the polynomial are too large)");
    } else {
      log_b0 += std::log(factors[f]);
    }
  }
  if (initial_ok && m.barrier == BarrierKind::Local) log_b0 = log_barrier(m, factors);
  report.log_b_initial = log_b0;
  report.initial_collision_free = initial_ok;
  if (m.s == 0) return report;  // no target set (controller.type external): nothing on it to check
  if (initial_ok && std::abs(log_b0) > 30.0 * std::log(10.0)) {
    report.warnings.push_back("b at the initial state is 1e" + fmt(log_b0 / std::log(10.0)) + ": the product of " +
                              std::to_string(factors.size()) +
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
      std::vector<double> vals(m.s), nz(m.p.jacobian_nnz());
      m.p.evaluate(x, vals, nz);
      const Eigen::Map<const Eigen::VectorXd> p(vals.data(), static_cast<Eigen::Index>(vals.size()));
      if (p.allFinite()) best_residual = std::min(best_residual, p.norm());
    }
  }
  if (base.empty()) {
    report.errors.push_back(
        "the target set V = {p = 0} appears empty: Newton projection from the initial state "
        "(and 7 perturbed starts) does not reach p = 0 (smallest |p| " +
        fmt(best_residual) + "); the patrol and formation polynomials cannot all vanish together");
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
  const bool by_components = m.n > kComponentThreshold;
  const Components comps = by_components ? components_of(m) : Components{};
  for (const auto& x : report.target_samples) {
    m.lambda.evaluate(x, lam);
    double emin = 1.0;
    double emax = 1.0;
    if (by_components) {
      std::tie(emin, emax) = lambda_eigen_range(m, comps, lam);
    } else {
      Eigen::MatrixXd l = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m.s), static_cast<Eigen::Index>(m.s));
      for (std::size_t z = 0; z < lam.size(); ++z) l(m.lambda_row[z], m.lambda_col[z]) += lam[z];
      const Eigen::MatrixXd sym = l + l.transpose();
      const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues();
      emin = eig.size() ? eig.minCoeff() : 1.0;
      emax = eig.size() ? std::max(eig.maxCoeff(), 0.0) : 1.0;
    }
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
                              std::to_string(total) + " sampled points of V (smallest eigenvalue " + fmt(worst_eig) +
                              ")");
  }
  for (const auto& [f, v] : violations) {
    report.warnings.push_back("Assumption 3 fails at " + std::to_string(v.first) + " of " + std::to_string(total) +
                              " sampled points of V: " + m.factor_name(f) + " (barrier factor down to " +
                              fmt(v.second) + ")");
  }
  if (collision_free == 0 && (m.hybrid.b_min_choice == BMinChoice::Target || m.n_agents <= 8)) {
    report.errors.push_back(
        "no sampled point of V is collision-free (Assumption 3): the targets put robots inside "
        "obstacles or closer than their collision radii allow");
  } else if (collision_free == 0) {
    // Random moves along g rarely separate many robots projected onto one curve: with more than
    // 8 robots this is the sampler's limit more than evidence against Assumption 3.
    report.warnings.push_back("no sampled point of V is collision-free (Assumption 3 unconfirmed): the " +
                              std::to_string(total) +
                              " samples, projected from the initial state, leave some robots "
                              "too close; with " +
                              std::to_string(m.n_agents) + " robots V may still have free points the sampler missed");
  } else {
    report.min_log_b_on_target = min_log_b;
  }
  return report;
}

}  // namespace hybridnav::controller
