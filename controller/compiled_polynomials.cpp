#include "controller/compiled_polynomials.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace hybridnav::controller {

namespace {

inline double ipow(double base, std::uint32_t e) {
  double r = 1.0;
  while (e > 0) {
    if (e & 1u) r *= base;
    e >>= 1u;
    if (e > 0) base *= base;
  }
  return r;
}

constexpr std::size_t kMaxFactorsPerTerm = 64;

}  // namespace

CompiledPolynomials::CompiledPolynomials(std::span<const Polynomial> polys, std::size_t n_vars)
    : n_outputs_(polys.size()), n_vars_(n_vars) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> slot_of;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    for (VarIndex v : polys[i].variables()) {
      if (v >= n_vars) throw std::out_of_range("CompiledPolynomials: variable index out of range");
      const auto key = std::make_pair(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(v));
      slot_of.emplace(key, 0);
    }
  }
  // Row-major order of the nonzeros.
  std::uint32_t next = 0;
  for (auto& [key, slot] : slot_of) {
    slot = next++;
    jac_row_.push_back(key.first);
    jac_col_.push_back(key.second);
  }
  term_factor_begin_.push_back(0);
  for (std::size_t i = 0; i < polys.size(); ++i) {
    for (const auto& [mono, c] : polys[i].terms()) {
      if (mono.factors().size() > kMaxFactorsPerTerm) {
        throw std::invalid_argument("CompiledPolynomials: a term has more than 64 variables");
      }
      coeff_.push_back(to_double_nearest(c));
      term_output_.push_back(static_cast<std::uint32_t>(i));
      for (const auto& [v, e] : mono.factors()) {
        factor_var_.push_back(v);
        factor_exp_.push_back(e);
        factor_jac_slot_.push_back(slot_of.at({static_cast<std::uint32_t>(i), v}));
      }
      term_factor_begin_.push_back(static_cast<std::uint32_t>(factor_var_.size()));
    }
  }
}

void CompiledPolynomials::evaluate(std::span<const double> x, std::span<double> values) const {
  std::fill_n(values.begin(), n_outputs_, 0.0);
  const std::size_t terms = coeff_.size();
  for (std::size_t t = 0; t < terms; ++t) {
    double prod = coeff_[t];
    for (std::uint32_t k = term_factor_begin_[t]; k < term_factor_begin_[t + 1]; ++k) {
      prod *= ipow(x[factor_var_[k]], factor_exp_[k]);
    }
    values[term_output_[t]] += prod;
  }
}

void CompiledPolynomials::evaluate(std::span<const double> x, std::span<double> values,
                                   std::span<double> jacobian_nonzeros) const {
  std::fill_n(values.begin(), n_outputs_, 0.0);
  std::fill_n(jacobian_nonzeros.begin(), jac_row_.size(), 0.0);
  double pw[kMaxFactorsPerTerm];
  const std::size_t terms = coeff_.size();
  for (std::size_t t = 0; t < terms; ++t) {
    const std::uint32_t b = term_factor_begin_[t];
    const std::uint32_t e = term_factor_begin_[t + 1];
    const std::uint32_t nf = e - b;
    double prod = coeff_[t];
    for (std::uint32_t k = 0; k < nf; ++k) {
      pw[k] = ipow(x[factor_var_[b + k]], factor_exp_[b + k]);
      prod *= pw[k];
    }
    values[term_output_[t]] += prod;
    for (std::uint32_t k = 0; k < nf; ++k) {
      const std::uint32_t ex = factor_exp_[b + k];
      double d = coeff_[t] * static_cast<double>(ex) * ipow(x[factor_var_[b + k]], ex - 1);
      for (std::uint32_t j = 0; j < nf; ++j) {
        if (j != k) d *= pw[j];
      }
      jacobian_nonzeros[factor_jac_slot_[b + k]] += d;
    }
  }
}

void CompiledPolynomials::evaluate_dense(std::span<const double> x, std::span<double> values,
                                         std::span<double> jacobian_dense) const {
  std::vector<double> nz(jac_row_.size());
  evaluate(x, values, nz);
  std::fill_n(jacobian_dense.begin(), n_outputs_ * n_vars_, 0.0);
  for (std::size_t k = 0; k < nz.size(); ++k) {
    jacobian_dense[jac_row_[k] * n_vars_ + jac_col_[k]] = nz[k];
  }
}

}  // namespace hybridnav::controller
