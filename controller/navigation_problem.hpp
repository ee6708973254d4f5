#pragma once
// The navigation problem as pure math: target polynomials, obstacle polynomials, collision radii,
// the design choices of Algorithm 1 and the hybrid settings. Built from a scenario by engine/.

#include "controller/polynomial.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hybridnav::controller {

/// An obstacle boundary s_w(x, y) in one agent's local variables (index 0 = x, 1 = y).
struct ObstacleBoundary {
  std::string name;
  Polynomial boundary;
  /// +1: free space is s > 0; -1: free space is s < 0; 0: each agent's side at the initial state.
  int free_side{0};
};

/// f_b, g and Lambda given explicitly (in x1, y1, ..., xN, yN); f_b empty and Lambda 0 x 0: g
/// alone, with f_b and Lambda from the closed form.
struct ExplicitDesignData {
  std::vector<Polynomial> f_b;  ///< n = 2N entries (or none)
  PolynomialMatrix g;           ///< n x h
  PolynomialMatrix lambda;      ///< s x s (or 0 x 0)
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
  /// chi_c(x) = k_chi_c / |g_c(x)| / (1 + D_c(x) / d0^2), D_c the summed squared distance
  /// (first order, |p_r| / |grad p_r|) of column c's robots to their target sets: a robot patrols
  /// at full speed once it has arrived, so robots arriving on one curve side by side do not queue.
  /// Since J g = 0, chi never enters V's derivative: the Lyapunov decrease and the jump logic
  /// are those of the other modes.
  ArriveThenPatrol,
};

/// The scenario names of the chi scalings, indexed by ChiScaling (read and written by worlds/).
inline constexpr std::string_view kChiScalingNames[] = {"constant", "unit_speed", "arrive_then_patrol"};

/// The scenario name of a chi scaling: "constant", "unit_speed", "arrive_then_patrol".
constexpr std::string_view to_string(ChiScaling c) { return kChiScalingNames[static_cast<std::size_t>(c)]; }

/// The b_min of rho (24).
enum class BMinChoice { Initial, Target, Value };

/// How the barrier b combines its factors.
enum class BarrierKind {
  Product,  ///< b = the product of every factor (the paper, Lemma 1)
  Local,    ///< b = the product of sigma_delta(factor): 1 for every factor beyond its delta
};

/// The local barrier's deltas (docs/controller.md, "The local barrier").
struct LocalBarrierSettings {
  /// Distance margin (m) beyond contact at which a factor stops counting; the defaults of the
  /// deltas below are derived from it. engine/ sets it from the speed limit and control period.
  double margin_m{0.4};
  /// delta of every pair factor |x_i - x_j|^2 - (r_i + r_j)^2 (m^2); 0: (r_i + r_j + margin)^2 - (r_i + r_j)^2.
  double pair_delta_m2{0.0};
  /// delta of each obstacle's factor, in its polynomial's units; empty or 0 entries: from margin_m
  /// (lines: margin |grad s|; circles: s at margin_m from the boundary on the free side; other
  /// polynomials: margin times the median |grad s| at the robots' initial positions).
  std::vector<double> obstacle_delta;
  /// kappa of the swirl: the collision term -gamma2 a eta becomes -gamma2 a (eta + kappa R eta),
  /// R the quarter turn counterclockwise in each robot's block (skew: r = a / b still decreases
  /// along it, and l keeps its form). 0: the paper's term.
  double swirl{0.0};
  /// kappa of the slide (chi units): along every column of g whose chi is 0, chi gains
  /// kappa tanh(margin g_c . grad log b / |g_c|) / |g_c|, a motion along V toward larger b. 0: off.
  double slide{0.0};
  /// b per group: the yield release. A robot's yield on a near pair credits the neighbour's opening
  /// at the neighbour's own yield, so the robot behind goes on once the gap stops closing (a full
  /// ring moving as a whole patrols at full speed). false: each robot yields on its own patrol alone.
  bool yield_release{false};
};

/// Settings of the hybrid implementation (10).
struct HybridSettings {
  double mu{0.01};
  ParameterRange gamma1{1e-3, 1e3, 1.0, 1.0, 0.0};
  ParameterRange gamma2{1e-3, 1e3, 1.0, 1.0, 0.0};
  /// One per column of g; a single entry is used for every column; empty means the default
  /// {min -1e3, max 1e3, initial 1, weight 1, target 1}.
  std::vector<ParameterRange> chi;
  ChiScaling chi_scaling{ChiScaling::Constant};
  double chi_arrival_distance_m{0.05};  ///< d0 of ArriveThenPatrol (m)
  BMinChoice b_min_choice{BMinChoice::Initial};
  double b_min_value{0.0};
  double dwell_time_s{0.1};        ///< least time between jumps (s)
  double jump_v_tolerance{1e-10};  ///< no jumps while V = |p|^2 is below this
  BarrierKind barrier{BarrierKind::Product};
  LocalBarrierSettings local_barrier;  ///< used when barrier is Local
};

/// Everything needed to build the controller.
struct NavigationProblem {
  std::size_t n_agents{0};
  std::vector<Polynomial> targets;         ///< p = (p_{1,1}, ..., p_{N,s_N}, q_1, ..., q_w) in x1..yN
  std::vector<std::string> target_labels;  ///< e.g. "robot 2 patrol 1", "formation 1"
  std::vector<ObstacleBoundary> obstacles;
  std::vector<double> collision_radii_m;  ///< r_i
  std::vector<double> initial_state;      ///< x(0) = (x1, y1, ..., xN, yN), positions of P (m)
  std::optional<ExplicitDesignData> explicit_design;
  std::vector<Rational> weight_matrix;  ///< W, n x n row-major; empty means the identity
  HybridSettings hybrid;
};

}  // namespace hybridnav::controller
