#include "engine/run_metrics.hpp"

#include <cmath>

namespace hybridnav::engine {

std::string stall_message(const controller::FieldEvaluation& e, double max_speed_mps) {
  return "the robots have stopped (fastest " + format_number(max_speed_mps) + " m/s) with V = " + format_number(e.V) +
         ": gamma1 b^2 = e^" + format_number(e.log_gamma1_b2) + " and gamma2 / b = e^" +
         format_number(e.log_barrier_scale) + " freeze the field (b = e^" + format_number(e.log_b) +
         "); robots queued on one curve stop like this with a constant chi: try controller.chi_mode: unit_speed";
}

nlohmann::json json_array(std::span<const double> values) {
  nlohmann::json a = nlohmann::json::array();
  for (double v : values) a.push_back(v);
  return a;
}

RunMetrics::RunMetrics(const worlds::Scenario& s, const controller::NavigationModel& m)
    : model_(m),
      tolerance_(s.metrics.convergence_v_tolerance),
      laps_cx_(s.metrics.laps_center_x_m),
      laps_cy_(s.metrics.laps_center_y_m),
      factors_(m.factor_count()),
      factor_free_(m.factor_count(), 1),
      p_values_(m.s),
      min_clearance_(s.obstacles.size(), std::numeric_limits<double>::infinity()),
      min_clearance_robot_(s.obstacles.size(), 0),
      min_clearance_t_(s.obstacles.size(), 0.0),
      angle_(m.n_agents, 0.0),
      start_angle_(m.n_agents, 0.0) {
  for (const auto& o : s.obstacles) {
    boundaries_.push_back(o.boundary.polynomial);
    shapes_.push_back(controller::classify_boundary(o.boundary.polynomial));
  }
}

void RunMetrics::observe(double t, std::span<const double> x, std::vector<RunEvent>& events) {
  const std::size_t n_agents = model_.n_agents;
  last_t_ = t;
  // V and convergence.
  model_.p.evaluate(x, p_values_);
  double V = 0.0;
  for (double p : p_values_) V += p * p;
  last_V_ = V;
  if (V < tolerance_) {
    if (!below_) {
      below_ = true;
      converge_since_s_ = t;
    }
  } else {
    below_ = false;
  }
  // Barrier factors: a sign change from free to not free is a collision.
  controller::barrier_factors(model_, x, factors_);
  for (std::size_t f = 0; f < factors_.size(); ++f) {
    const char free = factors_[f] > 0 ? 1 : 0;
    if (factor_free_[f] && !free) {
      ++collisions_;
      events.push_back({t, "collision", model_.factor_name(f) + ": barrier factor " + format_number(factors_[f])});
    }
    factor_free_[f] = free;
  }
  // Pairs.
  for (std::size_t i = 0; i < n_agents; ++i) {
    for (std::size_t j = i + 1; j < n_agents; ++j) {
      const double d = std::hypot(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]);
      if (d < min_pair_distance_) min_pair_distance_ = d;
      const double margin = d - model_.radii_m[i] - model_.radii_m[j];
      if (margin < min_pair_margin_) {
        min_pair_margin_ = margin;
        min_pair_i_ = i;
        min_pair_j_ = j;
        min_pair_t_ = t;
      }
    }
  }
  // Obstacle clearances.
  const std::size_t w_count = boundaries_.size();
  for (std::size_t w = 0; w < w_count; ++w) {
    for (std::size_t i = 0; i < n_agents; ++i) {
      const double c = controller::boundary_clearance(shapes_[w], boundaries_[w], model_.obstacle_sign[i * w_count + w],
                                                      x[2 * i], x[2 * i + 1]);
      if (c < min_clearance_[w]) {
        min_clearance_[w] = c;
        min_clearance_robot_[w] = i;
        min_clearance_t_[w] = t;
      }
    }
  }
  // Path length of each P (for the mean speed).
  if (!first_) {
    for (std::size_t i = 0; i < n_agents; ++i) {
      path_m_ += std::hypot(x[2 * i] - last_x_[2 * i], x[2 * i + 1] - last_x_[2 * i + 1]);
    }
    path_time_s_ = t - first_t_;
  } else {
    first_t_ = t;
    last_x_.resize(x.size());
  }
  std::copy(x.begin(), x.end(), last_x_.begin());
  // Laps: unwrapped angle of each P about the centre.
  for (std::size_t i = 0; i < n_agents; ++i) {
    const double a = std::atan2(x[2 * i + 1] - laps_cy_, x[2 * i] - laps_cx_);
    if (first_) {
      start_angle_[i] = a;
      angle_[i] = a;
    } else {
      double d = a - std::remainder(angle_[i], 2 * M_PI);
      d = std::remainder(d, 2 * M_PI);
      angle_[i] += d;
    }
  }
  first_ = false;
}

void RunMetrics::record_jump(const JumpRecord& jump, std::vector<RunEvent>& events) {
  jumps_.push_back(jump);
  std::string detail = "k: (";
  for (std::size_t i = 0; i < jump.k_before.size(); ++i) detail += (i ? " " : "") + format_number(jump.k_before[i]);
  detail += ") -> (";
  for (std::size_t i = 0; i < jump.k_after.size(); ++i) detail += (i ? " " : "") + format_number(jump.k_after[i]);
  detail += ")";
  events.push_back({jump.t_s, "jump", detail});
  if (jump.xi_empty) {
    events.push_back({jump.t_s, "xi_empty",
                      "no k in A gives l <= -rho here (Assumption 2 fails); took the corner of A with the smallest l"});
  }
}

void RunMetrics::write_summary(nlohmann::json& j, double sim_time_s) const {
  nlohmann::json jumps = nlohmann::json::array();
  for (const auto& r : jumps_) {
    jumps.push_back({{"t_s", r.t_s}, {"k_before", json_array(r.k_before)}, {"k_after", json_array(r.k_after)},
                     {"xi_empty", r.xi_empty}});
  }
  j["jumps"] = jumps;
  j["jump_count"] = jumps_.size();
  const auto finite_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["min_pair_distance_m"] = finite_or_null(min_pair_distance_);
  j["min_pair_margin_m"] = finite_or_null(min_pair_margin_);
  if (std::isfinite(min_pair_margin_)) {
    j["min_pair_margin"] = {{"robots", {min_pair_i_ + 1, min_pair_j_ + 1}}, {"t_s", min_pair_t_}};
  }
  nlohmann::json clearances = nlohmann::json::array();
  double min_distance = std::numeric_limits<double>::infinity();
  for (std::size_t w = 0; w < boundaries_.size(); ++w) {
    const bool is_distance = shapes_[w].kind != controller::BoundaryShape::Kind::General;
    if (is_distance) min_distance = std::min(min_distance, min_clearance_[w]);
    clearances.push_back({{"obstacle", model_.obstacle_names[w]},
                          {"kind", is_distance ? "distance_m" : "factor_value"},
                          {"min", finite_or_null(min_clearance_[w])},
                          {"robot", min_clearance_robot_[w] + 1},
                          {"t_s", min_clearance_t_[w]}});
  }
  j["min_obstacle_clearance_m"] = finite_or_null(min_distance);
  j["obstacle_clearance"] = clearances;
  j["collisions"] = collisions_;
  j["final_V"] = finite_or_null(last_V_);
  j["converged"] = converged();
  j["convergence_v_tolerance"] = tolerance_;
  j["time_to_converge_s"] = converged() ? nlohmann::json(converge_since_s_) : nlohmann::json(nullptr);
  nlohmann::json laps = nlohmann::json::array();
  nlohmann::json lpm = nlohmann::json::array();
  for (std::size_t i = 0; i < angle_.size(); ++i) {
    const double l = (angle_[i] - start_angle_[i]) / (2 * M_PI);
    laps.push_back(l);
    lpm.push_back(sim_time_s > 0 ? 60.0 * l / sim_time_s : 0.0);
  }
  j["laps"] = laps;
  j["mean_speed_mps"] = path_time_s_ > 0 && model_.n_agents > 0 ? path_m_ / path_time_s_ / static_cast<double>(model_.n_agents) : 0.0;
  j["laps_per_minute"] = lpm;
}

}  // namespace hybridnav::engine
