#pragma once
// A vector of polynomials compiled to a flat monomial table, evaluated in double precision
// together with its sparse Jacobian, without allocating.

#include "controller/polynomial.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hybridnav::controller {

/// Compiled form of a polynomial vector p(x) in n variables: values and sparse Jacobian dp/dx.
class CompiledPolynomials {
 public:
  CompiledPolynomials() = default;
  /// Compiles polys (coefficients rounded to the nearest double) over n_vars variables.
  CompiledPolynomials(std::span<const Polynomial> polys, std::size_t n_vars);

  std::size_t size() const { return n_outputs_; }
  std::size_t n_vars() const { return n_vars_; }
  std::size_t term_count() const { return coeff_.size(); }

  /// Jacobian sparsity pattern: nonzero k is d p[jacobian_rows()[k]] / d x[jacobian_cols()[k]].
  std::span<const std::uint32_t> jacobian_rows() const { return jac_row_; }
  std::span<const std::uint32_t> jacobian_cols() const { return jac_col_; }
  std::size_t jacobian_nnz() const { return jac_row_.size(); }

  /// The monomial table (for code generators): term t is coefficients()[t] * prod over its
  /// factors k in [term_factor_begin()[t], term_factor_begin()[t + 1]) of x[factor_vars()[k]] ^
  /// factor_exponents()[k], added to output term_outputs()[t]; its derivative by that factor's
  /// variable goes to Jacobian nonzero factor_jacobian_slots()[k]. evaluate() sums in this order.
  std::span<const double> coefficients() const { return coeff_; }
  std::span<const std::uint32_t> term_outputs() const { return term_output_; }
  std::span<const std::uint32_t> term_factor_begin() const { return term_factor_begin_; }
  std::span<const std::uint32_t> factor_vars() const { return factor_var_; }
  std::span<const std::uint32_t> factor_exponents() const { return factor_exp_; }
  std::span<const std::uint32_t> factor_jacobian_slots() const { return factor_jac_slot_; }

  /// values[i] = p_i(x). x.size() >= n_vars(), values.size() >= size().
  void evaluate(std::span<const double> x, std::span<double> values) const;
  /// Values and the Jacobian's nonzeros (in the order of jacobian_rows/cols).
  void evaluate(std::span<const double> x, std::span<double> values, std::span<double> jacobian_nonzeros) const;
  /// Values and the dense row-major Jacobian (size() x n_vars()).
  void evaluate_dense(std::span<const double> x, std::span<double> values, std::span<double> jacobian_dense) const;

 private:
  std::size_t n_outputs_{0};
  std::size_t n_vars_{0};
  // One entry per term.
  std::vector<double> coeff_;
  std::vector<std::uint32_t> term_output_;
  std::vector<std::uint32_t> term_factor_begin_;  // size terms + 1
  // One entry per (term, factor).
  std::vector<std::uint32_t> factor_var_;
  std::vector<std::uint32_t> factor_exp_;
  std::vector<std::uint32_t> factor_jac_slot_;
  // Jacobian sparsity.
  std::vector<std::uint32_t> jac_row_;
  std::vector<std::uint32_t> jac_col_;
};

}  // namespace hybridnav::controller
