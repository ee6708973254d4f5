#include "controller/algorithm1.hpp"

#include "common/number_text.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <map>
#include <numeric>

namespace hybridnav::controller {

namespace {

using Vector = std::vector<Polynomial>;

Eigen::MatrixXd evaluate_matrix(const PolynomialMatrix& m, const std::vector<double>& x) {
  Eigen::MatrixXd out(m.rows, m.cols);
  for (std::size_t i = 0; i < m.rows; ++i) {
    for (std::size_t j = 0; j < m.cols; ++j)
      out(i, j) = m(i, j).is_zero() ? 0.0 : m(i, j).evaluate(std::span<const double>(x));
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

// Above this many state dimensions (128 robots) the generic rank of J and the independence of g's
// columns are found block by block and by sparse Gram-Schmidt: the dense SVDs take minutes at
// 1000 robots. Smaller problems keep the dense SVDs (the same choices as before).
constexpr std::size_t kSparseThreshold = 256;

// Numerical rank of j0 from the SVDs of its connected blocks (rows sharing a nonzero column),
// with the dense rank's threshold relative to the largest singular value of all blocks.
Eigen::Index blockwise_rank(const Eigen::MatrixXd& j0) {
  const Eigen::Index rows = j0.rows(), cols = j0.cols();
  std::vector<Eigen::Index> parent(static_cast<std::size_t>(rows));
  for (Eigen::Index i = 0; i < rows; ++i) parent[static_cast<std::size_t>(i)] = i;
  const auto find = [&](Eigen::Index i) {
    while (parent[static_cast<std::size_t>(i)] != i) {
      i = parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    }
    return i;
  };
  for (Eigen::Index c = 0; c < cols; ++c) {
    Eigen::Index first = -1;
    for (Eigen::Index r = 0; r < rows; ++r) {
      if (j0(r, c) == 0.0) continue;
      if (first < 0) {
        first = find(r);
      } else {
        const Eigen::Index a = find(r);
        if (a != first) parent[static_cast<std::size_t>(std::max(a, first))] = std::min(a, first);
        first = std::min(a, first);
      }
    }
  }
  std::map<Eigen::Index, std::vector<Eigen::Index>> blocks;
  for (Eigen::Index r = 0; r < rows; ++r) blocks[find(r)].push_back(r);
  std::vector<double> singular;
  for (const auto& [root, members] : blocks) {
    std::vector<Eigen::Index> used;
    for (Eigen::Index c = 0; c < cols; ++c) {
      for (Eigen::Index r : members) {
        if (j0(r, c) != 0.0) {
          used.push_back(c);
          break;
        }
      }
    }
    Eigen::MatrixXd b(static_cast<Eigen::Index>(members.size()), static_cast<Eigen::Index>(used.size()));
    for (std::size_t i = 0; i < members.size(); ++i) {
      for (std::size_t k = 0; k < used.size(); ++k)
        b(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j0(members[i], used[k]);
    }
    if (b.size() == 0) continue;
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(b).singularValues();
    for (Eigen::Index i = 0; i < sv.size(); ++i) singular.push_back(sv(i));
  }
  const double top = singular.empty() ? 0.0 : *std::max_element(singular.begin(), singular.end());
  if (top == 0.0) return 0;
  Eigen::Index r = 0;
  for (double v : singular) r += v > 1e-9 * top ? 1 : 0;
  return r;
}

// An orthonormal basis kept sparse (a local field touches two coordinates), for the
// independence test of g's columns in large problems.
class SparseBasis {
 public:
  explicit SparseBasis(std::size_t n) : touching_(n) {}
  /// Adds v when it is independent of the basis (residual above 1e-9 |v|); returns whether it did.
  bool add(const Eigen::VectorXd& v) {
    const double norm = v.norm();
    if (!(norm > 0.0)) return false;
    Eigen::VectorXd r = v;
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::size_t> near;
      for (Eigen::Index i = 0; i < r.size(); ++i) {
        if (r(i) == 0.0) continue;
        for (std::size_t q : touching_[static_cast<std::size_t>(i)]) near.push_back(q);
      }
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
      std::vector<double> dots;
      for (std::size_t q : near) {
        double d = 0.0;
        for (const auto& [i, x] : basis_[q]) d += x * r(static_cast<Eigen::Index>(i));
        dots.push_back(d);
      }
      for (std::size_t k = 0; k < near.size(); ++k) {
        for (const auto& [i, x] : basis_[near[k]]) r(static_cast<Eigen::Index>(i)) -= dots[k] * x;
      }
    }
    const double rn = r.norm();
    if (!(rn > 1e-9 * norm)) return false;
    std::vector<std::pair<std::size_t, double>> q;
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      if (r(i) != 0.0) {
        q.emplace_back(static_cast<std::size_t>(i), r(i) / rn);
        touching_[static_cast<std::size_t>(i)].push_back(basis_.size());
      }
    }
    basis_.push_back(std::move(q));
    return true;
  }

 private:
  std::vector<std::vector<std::pair<std::size_t, double>>> basis_;
  std::vector<std::vector<std::size_t>> touching_;
};

bool is_null_vector(const PolynomialMatrix& jac, const Vector& v) {
  // Only v's nonzero entries count (a local field of a large team has two).
  std::vector<std::size_t> nonzero;
  for (std::size_t c = 0; c < jac.cols; ++c) {
    if (!v[c].is_zero()) nonzero.push_back(c);
  }
  for (std::size_t r = 0; r < jac.rows; ++r) {
    Polynomial sum;
    for (std::size_t c : nonzero) {
      if (!jac(r, c).is_zero()) sum += jac(r, c) * v[c];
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

PolynomialMatrix null_space_basis(const PolynomialMatrix& jac, std::size_t n_agents, const std::vector<double>& x_probe,
                                  const std::vector<std::string>& row_labels, std::vector<std::string>& labels_out) {
  const std::size_t n = jac.cols;
  if (n != 2 * n_agents || x_probe.size() != n) throw DesignError("null_space_basis: dimension mismatch");
  const Eigen::MatrixXd j0 = evaluate_matrix(jac, x_probe);
  const bool large = n > kSparseThreshold;
  const Eigen::Index rank_j = large ? blockwise_rank(j0) : numerical_rank(j0);
  SparseBasis sparse_basis(large ? n : 0);
  const std::size_t h = n - static_cast<std::size_t>(rank_j);
  labels_out.clear();

  std::vector<Vector> chosen;
  Eigen::MatrixXd chosen_values(n, 0);
  auto try_add = [&](Vector v, const std::string& label) {
    if (chosen.size() >= h) return;
    if (!is_null_vector(jac, v)) return;
    const Eigen::VectorXd value = evaluate_vector(v, x_probe);
    if (large) {
      if (!sparse_basis.add(value)) return;
    } else {
      Eigen::MatrixXd extended(n, chosen_values.cols() + 1);
      extended << chosen_values, value;
      if (numerical_rank(extended) <= chosen_values.cols()) return;
      chosen_values = extended;
    }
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
    const auto rank = static_cast<std::size_t>(rank_j);
    if (rank > 8) {
      throw DesignError("cannot complete g: tangents, rotations and translations give " +
                        std::to_string(chosen.size()) + " of the " + std::to_string(h) +
                        " null-space fields, and J has rank " + std::to_string(rank) +
                        " (more than 8) for the minors; give controller.explicit (f_b, g, Lambda)");
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> row_qr(j0.transpose());
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> col_qr(j0);
    std::vector<std::size_t> rows, basis;
    for (std::size_t k = 0; k < rank; ++k) {
      rows.push_back(static_cast<std::size_t>(row_qr.colsPermutation().indices()(static_cast<Eigen::Index>(k))));
      basis.push_back(static_cast<std::size_t>(col_qr.colsPermutation().indices()(static_cast<Eigen::Index>(k))));
    }
    std::sort(rows.begin(), rows.end());
    {
      // The minors' cofactor expansions visit at most prod over the rows of (sum of the row's
      // terms) term products each (the permanent of the term counts).
      double work = 1.0;
      for (std::size_t r : rows) {
        std::size_t terms = 0;
        for (std::size_t c = 0; c < jac.cols; ++c) terms += jac(r, c).term_count();
        work *= static_cast<double>(std::max<std::size_t>(terms, 1));
      }
      work *= static_cast<double>(n - rank);  // one minor set per remaining column
      if (work > kMaxDesignTermProducts) {
        throw DesignError("cannot complete g: tangents, rotations and translations give " +
                          std::to_string(chosen.size()) + " of the " + std::to_string(h) +
                          " null-space fields, and the minors of J that would give the "
                          "rest are too large to expand exactly; give controller.explicit (f_b, g, Lambda)");
      }
    }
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
    throw DesignError("cannot complete g: found " + std::to_string(chosen.size()) + " of the " + std::to_string(h) +
                      " null-space fields of J; give controller.explicit (f_b, g, Lambda)");
  }
  PolynomialMatrix g(n, chosen.size());
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    for (std::size_t r = 0; r < n; ++r) g(r, c) = std::move(chosen[c][r]);
  }
  return g;
}

namespace {

// Number of monomials of total degree <= d in v variables: C(d + v, v), as a double.
double monomial_count(double d, double v) {
  if (d < 0) return 1.0;
  double c = 1.0;
  for (double k = 1; k <= v; ++k) c = c * (d + k) / k;
  return c;
}

}  // namespace

DesignWork estimate_design_work(const NavigationProblem& problem) {
  const std::size_t s = problem.targets.size();
  std::vector<std::vector<VarIndex>> vars(s);
  std::vector<double> terms(s), degree(s);
  for (std::size_t i = 0; i < s; ++i) {
    vars[i] = problem.targets[i].variables();
    terms[i] = static_cast<double>(problem.targets[i].term_count());
    degree[i] = static_cast<double>(problem.targets[i].degree());
  }
  // Which targets hold each variable, so that only pairs sharing a variable are visited.
  std::map<VarIndex, std::vector<std::size_t>> holders;
  for (std::size_t i = 0; i < s; ++i) {
    for (VarIndex v : vars[i]) holders[v].push_back(i);
  }
  const bool dense_w = !problem.weight_matrix.empty() && [&] {
    const std::size_t n = 2 * problem.n_agents;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        if (i != j && problem.weight_matrix[i * n + j] != 0) return true;
      }
    }
    return false;
  }();
  std::vector<double> share(s, 0.0);
  DesignWork w;
  std::vector<std::size_t> shared(s, 0);
  for (std::size_t i = 0; i < s; ++i) {
    // f_b = -W J^T p: every derivative of p_i times p_i.
    share[i] += static_cast<double>(vars[i].size()) * terms[i] * terms[i];
    std::fill(shared.begin(), shared.end(), 0);
    std::vector<std::size_t> partners;
    for (VarIndex v : vars[i]) {
      for (std::size_t j : holders[v]) {
        if (shared[j]++ == 0) partners.push_back(j);
      }
    }
    if (dense_w) {  // a coupling W makes every pair of targets meet
      partners.clear();
      for (std::size_t j = 0; j < s; ++j) {
        partners.push_back(j);
        shared[j] = vars[i].size() * vars[j].size();
      }
    }
    for (std::size_t j : partners) {
      // Lambda_ij = sum_k dp_i/dx_k dp_j/dx_k, then (Lambda p)_i needs Lambda_ij p_j, and
      // (J f_b)_j meets the same products again.
      const double products = static_cast<double>(shared[j]) * terms[i] * terms[j];
      std::vector<VarIndex> both = vars[i];
      both.insert(both.end(), vars[j].begin(), vars[j].end());
      std::sort(both.begin(), both.end());
      both.erase(std::unique(both.begin(), both.end()), both.end());
      const double lambda_terms =
          std::min(products, monomial_count(degree[i] + degree[j] - 2.0, static_cast<double>(both.size())));
      const double pair = 2.0 * products + 2.0 * lambda_terms * terms[j];
      share[i] += 0.5 * pair;
      share[j] += 0.5 * pair;
    }
  }
  if (problem.explicit_design) {
    // The identity checks multiply the given f_b, g and Lambda with J and p.
    const auto& e = *problem.explicit_design;
    for (std::size_t i = 0; i < s; ++i) {
      for (std::size_t j = 0; j < e.lambda.cols && i < e.lambda.rows; ++j) {
        share[i] += static_cast<double>(e.lambda(i, j).term_count()) * (j < s ? terms[j] : 0.0);
      }
      for (VarIndex v : vars[i]) {
        if (v < e.f_b.size()) share[i] += terms[i] * static_cast<double>(e.f_b[v].term_count());
        for (std::size_t c = 0; c < e.g.cols && v < e.g.rows; ++c) {
          share[i] += terms[i] * static_cast<double>(e.g(v, c).term_count());
        }
      }
    }
  }
  for (std::size_t i = 0; i < s; ++i) {
    w.term_products += share[i];
    if (share[i] > share[w.worst_target]) w.worst_target = i;
  }
  return w;
}

Design build_design(const NavigationProblem& problem) {
  const std::size_t n = 2 * problem.n_agents;
  const std::size_t s = problem.targets.size();
  if (s == 0) throw DesignError("there are no target polynomials");
  if (const DesignWork work = estimate_design_work(problem); work.term_products > kMaxDesignTermProducts) {
    const Polynomial& worst = problem.targets[work.worst_target];
    std::string label = work.worst_target < problem.target_labels.size()
                            ? problem.target_labels[work.worst_target]
                            : "target " + std::to_string(work.worst_target + 1);
    if (label.size() > 80) label = label.substr(0, 77) + "...";
    throw DesignError("the exact design (Algorithm 1 and its identity checks) would take about " +
                      common::significant_text(work.term_products, 3) +
                      " term products of rational arithmetic, more than the limit " +
                      common::significant_text(kMaxDesignTermProducts, 2) + "; the largest share is " + label + " (" +
                      std::to_string(worst.term_count()) + " terms, degree " + std::to_string(worst.degree()) +
                      "): use fewer terms or a lower degree");
  }
  if (problem.initial_state.size() != n) throw DesignError("the initial state needs 2 coordinates per robot");
  Design d;
  d.n_agents = problem.n_agents;
  d.p = problem.targets;
  d.p_labels = problem.target_labels;
  d.jacobian = jacobian(d.p, n);
  // Explicit g alone (no f_b, no Lambda): f_b and Lambda come from the closed form below.
  const bool explicit_g_only =
      problem.explicit_design && problem.explicit_design->f_b.empty() && problem.explicit_design->lambda.rows == 0;
  if (problem.explicit_design && !explicit_g_only) {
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
  if (!problem.weight_matrix.empty() && problem.weight_matrix.size() != n * n) {
    throw DesignError("W needs " + std::to_string(n * n) + " entries");
  }
  bool diagonal = true;
  for (std::size_t i = 0; i < n && diagonal && !problem.weight_matrix.empty(); ++i) {
    for (std::size_t j = 0; j < n && diagonal; ++j) diagonal = i == j || problem.weight_matrix[i * n + j] == 0;
  }
  if (diagonal) {
    // W J^T only scales J^T's rows: Lambda = sum_k w_kk J[:, k] J[:, k]^T and f_b[k] = -w_kk J[:, k]^T p,
    // column by column over J's nonzeros. The same exact entries as the matrix products, without
    // forming W, J^T or W J^T (millions of entries for 1000 robots).
    std::vector<std::vector<std::size_t>> holders(n);
    for (std::size_t i = 0; i < s; ++i) {
      for (std::size_t k = 0; k < n; ++k) {
        if (!d.jacobian(i, k).is_zero()) holders[k].push_back(i);
      }
    }
    d.lambda = PolynomialMatrix(s, s);
    d.f_b.assign(n, Polynomial());
    for (std::size_t k = 0; k < n; ++k) {
      const Polynomial wkk =
          problem.weight_matrix.empty() ? Polynomial(1) : Polynomial(problem.weight_matrix[k * n + k]);
      if (wkk.is_zero() || holders[k].empty()) continue;
      std::vector<Polynomial> wj;  // (W J^T)[k, j] for the rows j holding column k
      for (std::size_t j : holders[k]) wj.push_back(wkk * d.jacobian(j, k));
      for (std::size_t i : holders[k]) {
        for (std::size_t b = 0; b < wj.size(); ++b) d.lambda(i, holders[k][b]) += d.jacobian(i, k) * wj[b];
      }
      Polynomial wjtp;
      for (std::size_t b = 0; b < wj.size(); ++b) wjtp += wj[b] * d.p[holders[k][b]];
      d.f_b[k] = -wjtp;
    }
  } else {
    const PolynomialMatrix jt = transpose(d.jacobian);
    PolynomialMatrix w(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) w(i, j) = Polynomial(problem.weight_matrix[i * n + j]);
    }
    const PolynomialMatrix wjt = multiply(w, jt);
    d.lambda = multiply(d.jacobian, wjt);
    const std::vector<Polynomial> wjtp = multiply(wjt, d.p);
    d.f_b.resize(n);
    for (std::size_t i = 0; i < n; ++i) d.f_b[i] = -wjtp[i];
  }
  if (explicit_g_only) {
    const auto& e = *problem.explicit_design;
    if (e.g.rows != n) throw DesignError("explicit g needs " + std::to_string(n) + " rows");
    d.g = e.g;
    d.explicit_data = true;
    for (std::size_t c = 0; c < d.g.cols; ++c) d.g_labels.push_back("explicit column " + std::to_string(c + 1));
    return d;
  }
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
    // J times column c of g, over the column's nonzero entries (a local field has two).
    std::vector<Polynomial> jg(s);
    for (std::size_t k = 0; k < n; ++k) {
      if (d.g(k, c).is_zero()) continue;
      for (std::size_t r = 0; r < s; ++r) {
        if (!d.jacobian(r, k).is_zero()) jg[r] += d.jacobian(r, k) * d.g(k, c);
      }
    }
    for (std::size_t r = 0; r < s; ++r) {
      if (!jg[r].is_zero()) {
        failures.push_back({"(J g)[" + std::to_string(r + 1) + ", " + std::to_string(c + 1) + "]", jg[r]});
      }
    }
  }
  return failures;
}

}  // namespace hybridnav::controller
