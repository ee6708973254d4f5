#include "controller/algorithm1.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <numeric>

namespace hybridnav::controller {

namespace {

using Vector = std::vector<Polynomial>;

Eigen::MatrixXd evaluate_matrix(const PolynomialMatrix& m, const std::vector<double>& x) {
  Eigen::MatrixXd out(m.rows, m.cols);
  for (std::size_t i = 0; i < m.rows; ++i) {
    for (std::size_t j = 0; j < m.cols; ++j) out(i, j) = m(i, j).is_zero() ? 0.0 : m(i, j).evaluate(std::span<const double>(x));
  }
  return out;
}

Eigen::VectorXd evaluate_vector(const Vector& v, const std::vector<double>& x) {
  Eigen::VectorXd out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out(i) = v[i].is_zero() ? 0.0 : v[i].evaluate(std::span<const double>(x));
  return out;
}

// Numerical rank with a relative threshold.
Eigen::Index numerical_rank(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const auto& sv = svd.singularValues();
  if (sv.size() == 0 || sv(0) == 0.0) return 0;
  Eigen::Index r = 0;
  for (Eigen::Index i = 0; i < sv.size(); ++i) r += sv(i) > 1e-9 * sv(0) ? 1 : 0;
  return r;
}

bool is_null_vector(const PolynomialMatrix& jac, const Vector& v) {
  for (std::size_t r = 0; r < jac.rows; ++r) {
    Polynomial sum;
    for (std::size_t c = 0; c < jac.cols; ++c) {
      if (!jac(r, c).is_zero() && !v[c].is_zero()) sum += jac(r, c) * v[c];
    }
    if (!sum.is_zero()) return false;
  }
  return true;
}

// Divides a vector of polynomials by the rational content of all its coefficients together.
Vector primitive_vector(Vector v) {
  mpz_class num_gcd = 0;
  mpz_class den_lcm = 1;
  for (const auto& p : v) {
    for (const auto& [m, c] : p.terms()) {
      mpz_gcd(num_gcd.get_mpz_t(), num_gcd.get_mpz_t(), c.get_num_mpz_t());
      mpz_lcm(den_lcm.get_mpz_t(), den_lcm.get_mpz_t(), c.get_den_mpz_t());
    }
  }
  if (num_gcd == 0) return v;
  const Polynomial scale(Rational(den_lcm, num_gcd));
  for (auto& p : v) p = p * scale;
  return v;
}

Polynomial minor_determinant(const PolynomialMatrix& jac, const std::vector<std::size_t>& rows,
                             const std::vector<std::size_t>& cols) {
  PolynomialMatrix sub(rows.size(), cols.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) sub(i, j) = jac(rows[i], cols[j]);
  }
  return determinant(sub);
}

}  // namespace

Polynomial primitive_part(const Polynomial& p) {
  if (p.is_zero()) return p;
  Vector v = primitive_vector({p});
  if (v[0].terms().begin()->second < 0) v[0] = -v[0];
  return v[0];
}

PolynomialMatrix null_space_basis(const PolynomialMatrix& jac, std::size_t n_agents,
                                  const std::vector<double>& x_probe,
                                  const std::vector<std::string>& row_labels,
                                  std::vector<std::string>& labels_out) {
  const std::size_t n = jac.cols;
  if (n != 2 * n_agents || x_probe.size() != n) throw DesignError("null_space_basis: dimension mismatch");
  const Eigen::MatrixXd j0 = evaluate_matrix(jac, x_probe);
  const Eigen::Index rank_j = numerical_rank(j0);
  const std::size_t h = n - static_cast<std::size_t>(rank_j);
  labels_out.clear();

  std::vector<Vector> chosen;
  Eigen::MatrixXd chosen_values(n, 0);
  auto try_add = [&](Vector v, const std::string& label) {
    if (chosen.size() >= h) return;
    if (!is_null_vector(jac, v)) return;
    const Eigen::VectorXd value = evaluate_vector(v, x_probe);
    Eigen::MatrixXd extended(n, chosen_values.cols() + 1);
    extended << chosen_values, value;
    if (numerical_rank(extended) <= chosen_values.cols()) return;
    chosen_values = extended;
    chosen.push_back(primitive_vector(std::move(v)));
    labels_out.push_back(label);
  };
  auto row_name = [&](std::size_t r) {
    return r < row_labels.size() ? row_labels[r] : "target " + std::to_string(r + 1);
  };

  // Local fields: an agent tied by one row moves along that row's level set; a free agent moves freely.
  for (std::size_t i = 0; i < n_agents && chosen.size() < h; ++i) {
    std::vector<std::size_t> rows;
    for (std::size_t r = 0; r < jac.rows; ++r) {
      if (!jac(r, 2 * i).is_zero() || !jac(r, 2 * i + 1).is_zero()) rows.push_back(r);
    }
    const std::string robot = "robot " + std::to_string(i + 1);
    if (rows.empty()) {
      Vector ex(n), ey(n);
      ex[2 * i] = Polynomial(1);
      ey[2 * i + 1] = Polynomial(1);
      try_add(ex, robot + " free along x");
      try_add(ey, robot + " free along y");
    } else if (rows.size() == 1) {
      Vector t(n);
      t[2 * i] = jac(rows[0], 2 * i + 1);
      t[2 * i + 1] = -jac(rows[0], 2 * i);
      try_add(t, robot + " along the level set of " + row_name(rows[0]));
    }
  }
  // Global fields: the rigid rotation about the origin and the two translations.
  {
    Vector rot(n), tx(n), ty(n);
    for (std::size_t i = 0; i < n_agents; ++i) {
      rot[2 * i] = Polynomial::variable(static_cast<VarIndex>(2 * i + 1));
      rot[2 * i + 1] = -Polynomial::variable(static_cast<VarIndex>(2 * i));
      tx[2 * i] = Polynomial(1);
      ty[2 * i + 1] = Polynomial(1);
    }
    try_add(rot, "all robots turning about the origin");
    try_add(tx, "all robots translating along x");
    try_add(ty, "all robots translating along y");
  }
  if (chosen.size() < h) {
    // Generalized cross products: rows of a generic row basis, columns of a generic column basis
    // plus one more column j give v_S[j_k] = (-1)^k det J[:, S \ {j_k}], and J v_S = 0.
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> row_qr(j0.transpose());
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> col_qr(j0);
    const auto rank = static_cast<std::size_t>(rank_j);
    if (rank > 8) {
      throw DesignError("cannot complete g: tangents, rotations and translations give " +
                        std::to_string(chosen.size()) + " of the " + std::to_string(h) +
                        " null-space fields, and J has rank " + std::to_string(rank) +
                        " (more than 8) for the minors; give controller.explicit (f_b, g, Lambda)");
    }
    std::vector<std::size_t> rows, basis;
    for (std::size_t k = 0; k < rank; ++k) {
      rows.push_back(static_cast<std::size_t>(row_qr.colsPermutation().indices()(static_cast<Eigen::Index>(k))));
      basis.push_back(static_cast<std::size_t>(col_qr.colsPermutation().indices()(static_cast<Eigen::Index>(k))));
    }
    std::sort(rows.begin(), rows.end());
    for (std::size_t j = 0; j < n && chosen.size() < h; ++j) {
      if (std::find(basis.begin(), basis.end(), j) != basis.end()) continue;
      std::vector<std::size_t> cols = basis;
      cols.push_back(j);
      std::sort(cols.begin(), cols.end());
      Vector v(n);
      for (std::size_t k = 0; k < cols.size(); ++k) {
        std::vector<std::size_t> rest;
        for (std::size_t m = 0; m < cols.size(); ++m) {
          if (m != k) rest.push_back(cols[m]);
        }
        Polynomial d = minor_determinant(jac, rows, rest);
        v[cols[k]] = (k % 2 == 0) ? d : -d;
      }
      try_add(v, "generalized cross product of J's columns with column " + std::to_string(j + 1));
    }
  }
  if (chosen.size() < h) {
    throw DesignError("cannot complete g: found " + std::to_string(chosen.size()) + " of the " +
                      std::to_string(h) + " null-space fields of J; give controller.explicit (f_b, g, Lambda)");
  }
  PolynomialMatrix g(n, chosen.size());
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    for (std::size_t r = 0; r < n; ++r) g(r, c) = chosen[c][r];
  }
  return g;
}

Design build_design(const NavigationProblem& problem) {
  const std::size_t n = 2 * problem.n_agents;
  const std::size_t s = problem.targets.size();
  if (s == 0) throw DesignError("there are no target polynomials");
  if (problem.initial_state.size() != n) throw DesignError("the initial state needs 2 coordinates per robot");
  Design d;
  d.n_agents = problem.n_agents;
  d.p = problem.targets;
  d.p_labels = problem.target_labels;
  d.jacobian = jacobian(d.p, n);
  if (problem.explicit_design) {
    const auto& e = *problem.explicit_design;
    if (e.f_b.size() != n) throw DesignError("explicit f_b needs " + std::to_string(n) + " entries");
    if (e.g.rows != n) throw DesignError("explicit g needs " + std::to_string(n) + " rows");
    if (e.lambda.rows != s || e.lambda.cols != s) {
      throw DesignError("explicit Lambda needs " + std::to_string(s) + " x " + std::to_string(s) + " entries");
    }
    d.f_b = e.f_b;
    d.g = e.g;
    d.lambda = e.lambda;
    d.explicit_data = true;
    for (std::size_t c = 0; c < d.g.cols; ++c) d.g_labels.push_back("explicit column " + std::to_string(c + 1));
    return d;
  }
  // W, constant positive definite (identity by default).
  PolynomialMatrix w(n, n);
  if (problem.weight_matrix.empty()) {
    for (std::size_t i = 0; i < n; ++i) w(i, i) = Polynomial(1);
  } else {
    if (problem.weight_matrix.size() != n * n) throw DesignError("W needs " + std::to_string(n * n) + " entries");
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) w(i, j) = Polynomial(problem.weight_matrix[i * n + j]);
    }
  }
  const PolynomialMatrix jt = transpose(d.jacobian);
  const PolynomialMatrix wjt = multiply(w, jt);
  d.lambda = multiply(d.jacobian, wjt);
  const std::vector<Polynomial> wjtp = multiply(wjt, d.p);
  d.f_b.resize(n);
  for (std::size_t i = 0; i < n; ++i) d.f_b[i] = -wjtp[i];
  // A probe point near x(0), moved off special positions so the generic rank shows.
  std::vector<double> probe = problem.initial_state;
  for (std::size_t i = 0; i < n; ++i) probe[i] += 0.0137 * std::sin(1.7 * static_cast<double>(i) + 0.3);
  d.g = null_space_basis(d.jacobian, problem.n_agents, probe, d.p_labels, d.g_labels);
  return d;
}

std::vector<IdentityFailure> check_identities(const Design& d) {
  std::vector<IdentityFailure> failures;
  const std::size_t s = d.p.size();
  const std::size_t n = d.jacobian.cols;
  const std::vector<Polynomial> jfb = multiply(d.jacobian, d.f_b);
  const std::vector<Polynomial> lp = multiply(d.lambda, d.p);
  for (std::size_t r = 0; r < s; ++r) {
    Polynomial res = jfb[r] + lp[r];
    if (!res.is_zero()) failures.push_back({"(J f_b + Lambda p)[" + std::to_string(r + 1) + "]", res});
  }
  for (std::size_t c = 0; c < d.g.cols; ++c) {
    std::vector<Polynomial> col(n);
    for (std::size_t r = 0; r < n; ++r) col[r] = d.g(r, c);
    const std::vector<Polynomial> jg = multiply(d.jacobian, col);
    for (std::size_t r = 0; r < s; ++r) {
      if (!jg[r].is_zero()) {
        failures.push_back({"(J g)[" + std::to_string(r + 1) + ", " + std::to_string(c + 1) + "]", jg[r]});
      }
    }
  }
  return failures;
}

}  // namespace hybridnav::controller
