#pragma once
// The navigation problem as pure math: target polynomials, obstacle polynomials, collision radii,
// the design choices of Algorithm 1 and the hybrid settings. Built from a scenario by engine/.

#include "controller/polynomial.hpp"

#include <optional>
#include <string>
#include <vector>

namespace hybridnav::controller {

/// An obstacle boundary s_w(x, y) in one agent's local variables (index 0 = x, 1 = y).
struct ObstacleBoundary {
  std::string name;
  Polynomial boundary;
  /// +1: free space is s > 0; -1: free space is s < 0; 0: each agent's side at the initial state.
  int free_side{0};
};

/// f_b, g and Lambda given explicitly (in x1, y1, ..., xN, yN).
struct ExplicitDesignData {
  std::vector<Polynomial> f_b;  ///< n = 2N entries
  PolynomialMatrix g;           ///< n x h
  PolynomialMatrix lambda;      ///< s x s
};

/// One component of k = (gamma1, gamma2, chi_1..chi_h): its interval in A and its term of Pi.
struct ParameterRange {
  double min{1e-3};
  double max{1e3};
  double initial{1.0};
  double weight{1.0};  ///< w_j in Pi = sum_j w_j (kappa_j - c_j)^2
  double target{0.0};  ///< c_j
};

/// How chi enters the field f(x, k) (23).
enum class ChiScaling {
  Constant,   ///< chi = the chi components of k (the paper)
  UnitSpeed,  ///< chi_c(x) = k_chi_c / |g_c(x)|: every column moves its agents at the same rate
};

/// The b_min of rho (24).
enum class BMinChoice { Initial, Target, Value };

/// Settings of the hybrid implementation (10).
struct HybridSettings {
  double mu{0.01};
  ParameterRange gamma1{1e-3, 1e3, 1.0, 1.0, 0.0};
  ParameterRange gamma2{1e-3, 1e3, 1.0, 1.0, 0.0};
  /// One per column of g; a single entry is used for every column; empty means the default
  /// {min -1e3, max 1e3, initial 1, weight 1, target 1}.
  std::vector<ParameterRange> chi;
  ChiScaling chi_scaling{ChiScaling::Constant};
  BMinChoice b_min_choice{BMinChoice::Initial};
  double b_min_value{0.0};
  double dwell_time_s{0.1};       ///< least time between jumps (s)
  double jump_v_tolerance{1e-10}; ///< no jumps while V = |p|^2 is below this
};

/// Everything needed to build the controller.
struct NavigationProblem {
  std::size_t n_agents{0};
  std::vector<Polynomial> targets;         ///< p = (p_{1,1}, ..., p_{N,s_N}, q_1, ..., q_w) in x1..yN
  std::vector<std::string> target_labels;  ///< e.g. "robot 2 patrol 1", "formation 1"
  std::vector<ObstacleBoundary> obstacles;
  std::vector<double> collision_radii_m;   ///< r_i
  std::vector<double> initial_state;       ///< x(0) = (x1, y1, ..., xN, yN), positions of P (m)
  std::optional<ExplicitDesignData> explicit_design;
  std::vector<Rational> weight_matrix;     ///< W, n x n row-major; empty means the identity
  HybridSettings hybrid;
};

}  // namespace hybridnav::controller
