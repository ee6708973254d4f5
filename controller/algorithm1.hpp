#pragma once
// Algorithm 1 of the paper in closed form: J = dp/dx, Lambda = J W J^T, f_b = -W J^T p, and g a
// polynomial basis of the null space of J (tangents, rotations, translations; generalized cross
// products of J's minors as a fallback). Exact, in rational arithmetic.

#include "controller/navigation_problem.hpp"
#include "controller/polynomial.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::controller {

/// The output of Algorithm 1, exact.
struct Design {
  std::size_t n_agents{0};
  std::vector<Polynomial> p;  ///< s target polynomials
  std::vector<std::string> p_labels;
  PolynomialMatrix jacobian;          ///< J, s x n
  PolynomialMatrix lambda;            ///< s x s
  std::vector<Polynomial> f_b;        ///< n
  PolynomialMatrix g;                 ///< n x h
  std::vector<std::string> g_labels;  ///< what each column of g moves
  bool explicit_data{false};          ///< g (and f_b, Lambda unless g alone was given) came from the scenario
};

/// A failed identity: the component and its nonzero residual polynomial.
struct IdentityFailure {
  std::string component;  ///< e.g. "(J f_b + Lambda p)[2]" or "(J g)[1, 3]"
  Polynomial residual;
};

/// Raised when Algorithm 1 cannot produce a design (e.g. g cannot be completed).
class DesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An upper estimate of the exact work of the design and its identity checks, in term products
/// (one product of two terms of exact rational arithmetic, about 0.1-1 us).
struct DesignWork {
  double term_products{0.0};
  std::size_t worst_target{0};  ///< the target polynomial with the largest share
};

/// Estimates the work of build_design + check_identities from the targets' sizes (terms, degrees,
/// shared variables), without doing it.
DesignWork estimate_design_work(const NavigationProblem& problem);

/// Largest estimated work build_design accepts (term products): about 2 s (measured 0.5-0.7 us
/// per estimated product for (x1 + y1 + x2 + y2 + x3 + y3 + 1)^4 and ^5).
inline constexpr double kMaxDesignTermProducts = 3e6;

/// Builds the design: the explicit data when the problem has them (g alone: f_b and Lambda from
/// the closed form with W), else the closed form with W.
/// Throws DesignError, naming the largest target polynomial, when the estimated work exceeds
/// kMaxDesignTermProducts.
Design build_design(const NavigationProblem& problem);

/// Checks J f_b + Lambda p == 0 and J g == 0 exactly; returns every failing component.
std::vector<IdentityFailure> check_identities(const Design& design);

/// A polynomial basis of the null space of J (n x h): the generic rank is taken at x_probe
/// (a point of R^n), row_labels name J's rows, labels_out receives what each column moves.
/// Throws DesignError when the basis cannot be completed.
PolynomialMatrix null_space_basis(const PolynomialMatrix& jacobian, std::size_t n_agents,
                                  const std::vector<double>& x_probe, const std::vector<std::string>& row_labels,
                                  std::vector<std::string>& labels_out);

/// p scaled to integer coefficients with gcd 1 and a positive leading coefficient.
Polynomial primitive_part(const Polynomial& p);

}  // namespace hybridnav::controller
