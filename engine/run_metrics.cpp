#include "engine/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hybridnav::engine {

double convergence_hold_s(const worlds::Scenario& s) { return kConvergenceHoldFraction * s.timing.duration_s; }

RunMetrics::RunMetrics(const worlds::Scenario& s, const controller::NavigationModel& m)
    : model_(m),
      tolerance_m_(s.timing.convergence_tolerance_m),
      hold_s_(convergence_hold_s(s)),
      laps_cx_(s.metrics.laps_center_x_m),
      laps_cy_(s.metrics.laps_center_y_m),
      factors_(m.factor_count()),
      factor_free_(m.factor_count(), 1),
      distance_(m.p, m.n_agents),
      robot_distance_(m.n_agents, 0.0),
      scratch_distance_(m.n_agents, 0.0),
      min_clearance_(s.obstacles.size(), std::numeric_limits<double>::infinity()),
      min_clearance_robot_(s.obstacles.size(), 0),
      min_clearance_t_(s.obstacles.size(), 0.0),
      angle_(m.n_agents, 0.0),
      start_angle_(m.n_agents, 0.0),
      last_x_(2 * m.n_agents, 0.0),
      path_length_(m.n_agents, 0.0) {
  for (const auto& o : s.obstacles) {
    boundaries_.push_back(o.boundary.polynomial);
    shapes_.push_back(controller::classify_boundary(o.boundary.polynomial));
  }
}

void RunMetrics::observe(double t, std::span<const double> x, std::vector<RunEvent>& events) {
  const std::size_t n_agents = model_.n_agents;
  last_t_ = t;
  // V, the target distances and convergence.
  const double distance = distance_.measure(x, robot_distance_);
  double V = 0.0;
  for (double p : distance_.row_values()) V += p * p;
  last_V_ = V;
  last_distance_ = distance;
  if (distance <= tolerance_m_) {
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
      events.push_back(
          {t, "collision", model_.factor_name(f) + ": barrier factor " + common::run_file_number(factors_[f])});
    }
    factor_free_[f] = free;
  }
  // Pairs.
  double min_now = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n_agents; ++i) {
    for (std::size_t j = i + 1; j < n_agents; ++j) {
      // Cheap rejection on the squared distance (with a margin for rounding): the exact hypot only
      // for pairs that may beat this observation's closest pair so far (the run's and the window's
      // minima are at most that) or the smallest margin so far.
      const double dx = x[2 * i] - x[2 * j];
      const double dy = x[2 * i + 1] - x[2 * j + 1];
      const double d2 = dx * dx + dy * dy;
      const bool beats_now = !std::isfinite(min_now) || d2 <= 1.000001 * min_now * min_now;
      const double reach = min_pair_margin_ + model_.radii_m[i] + model_.radii_m[j];
      const bool beats_margin = !std::isfinite(reach) || (reach > 0.0 && d2 <= 1.000001 * reach * reach);
      if (!beats_now && !beats_margin) continue;
      const double d = std::hypot(dx, dy);
      if (d < min_pair_distance_) min_pair_distance_ = d;
      if (d < window_.min_pair_distance_m) {
        window_.min_pair_distance_m = d;
        window_.pair_a = i;
        window_.pair_b = j;
      }
      min_now = std::min(min_now, d);
      const double margin = d - model_.radii_m[i] - model_.radii_m[j];
      if (margin < min_pair_margin_) {
        min_pair_margin_ = margin;
        min_pair_i_ = i;
        min_pair_j_ = j;
        min_pair_t_ = t;
      }
    }
  }
  if (series_) {
    series_->t_s.push_back(t);
    series_->V.push_back(V);
    series_->target_distance_m.push_back(distance);
    if (n_agents > 1) series_->min_pair_distance_m.push_back(min_now);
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
      if (shapes_[w].kind != controller::BoundaryShape::Kind::General && c < window_.min_clearance_m) {
        window_.min_clearance_m = c;
        window_.obstacle = w;
      }
    }
  }
  ++window_.observations;
  // Laps: unwrapped angle of each P about the centre; path lengths for the mean speed.
  if (first_) first_t_ = t;
  for (std::size_t i = 0; i < n_agents; ++i) {
    const double a = std::atan2(x[2 * i + 1] - laps_cy_, x[2 * i] - laps_cx_);
    if (first_) {
      start_angle_[i] = a;
      angle_[i] = a;
    } else {
      double d = a - std::remainder(angle_[i], 2 * M_PI);
      d = std::remainder(d, 2 * M_PI);
      angle_[i] += d;
      path_length_[i] += std::hypot(x[2 * i] - last_x_[2 * i], x[2 * i + 1] - last_x_[2 * i + 1]);
    }
    last_x_[2 * i] = x[2 * i];
    last_x_[2 * i + 1] = x[2 * i + 1];
  }
  first_ = false;
}

double RunMetrics::measure_target_distance(std::span<const double> x, std::size_t& robot) {
  const double d = distance_.measure(x, scratch_distance_);
  robot = distance_.farthest_robot();
  return d;
}

ObservationWindow RunMetrics::measure(std::span<const double> x) const {
  ObservationWindow w;
  const std::size_t n_agents = model_.n_agents;
  for (std::size_t i = 0; i < n_agents; ++i) {
    for (std::size_t j = i + 1; j < n_agents; ++j) {
      const double d = std::hypot(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]);
      if (d < w.min_pair_distance_m) {
        w.min_pair_distance_m = d;
        w.pair_a = i;
        w.pair_b = j;
      }
    }
  }
  const std::size_t w_count = boundaries_.size();
  for (std::size_t o = 0; o < w_count; ++o) {
    if (shapes_[o].kind == controller::BoundaryShape::Kind::General) continue;
    for (std::size_t i = 0; i < n_agents; ++i) {
      const double c = controller::boundary_clearance(shapes_[o], boundaries_[o], model_.obstacle_sign[i * w_count + o],
                                                      x[2 * i], x[2 * i + 1]);
      if (c < w.min_clearance_m) {
        w.min_clearance_m = c;
        w.obstacle = o;
      }
    }
  }
  return w;
}

void RunMetrics::record_jump(const JumpRecord& jump, std::vector<RunEvent>& events) {
  jumps_.push_back(jump);
  std::string detail = "k: (";
  for (std::size_t i = 0; i < jump.k_before.size(); ++i)
    detail += (i ? " " : "") + common::run_file_number(jump.k_before[i]);
  detail += ") -> (";
  for (std::size_t i = 0; i < jump.k_after.size(); ++i)
    detail += (i ? " " : "") + common::run_file_number(jump.k_after[i]);
  detail += ")";
  events.push_back({jump.t_s, "jump", detail});
  if (jump.xi_empty) {
    events.push_back({jump.t_s, "xi_empty",
                      "no k in A gives l <= -rho here (Assumption 2 fails); took the corner of A with the smallest l"});
  }
}

std::optional<double> RunMetrics::mean_speed_mps() const {
  const double elapsed = last_t_ - first_t_;
  if (first_ || !(elapsed > 0) || path_length_.empty()) return std::nullopt;
  double sum = 0.0;
  for (double l : path_length_) sum += l / elapsed;
  return sum / static_cast<double>(path_length_.size());
}

void RunMetrics::write_summary(RunSummary& j, double sim_time_s, bool completed) const {
  const auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
  j.jumps = jumps_;
  j.jump_count = jumps_.size();
  j.min_pair_distance_m = finite(min_pair_distance_);
  j.min_pair_margin_m = finite(min_pair_margin_);
  j.min_pair_margin.reset();
  if (std::isfinite(min_pair_margin_)) j.min_pair_margin = PairMarginAt{min_pair_i_ + 1, min_pair_j_ + 1, min_pair_t_};
  j.obstacle_clearance.clear();
  double min_distance = std::numeric_limits<double>::infinity();
  for (std::size_t w = 0; w < boundaries_.size(); ++w) {
    const bool is_distance = shapes_[w].kind != controller::BoundaryShape::Kind::General;
    if (is_distance) min_distance = std::min(min_distance, min_clearance_[w]);
    j.obstacle_clearance.push_back({model_.obstacle_names[w],
                                    is_distance ? ClearanceKind::DistanceM : ClearanceKind::FactorValue,
                                    finite(min_clearance_[w]), min_clearance_robot_[w] + 1, min_clearance_t_[w]});
  }
  j.min_obstacle_clearance_m = finite(min_distance);
  j.collisions = collisions_;
  j.final_V = has_targets() ? finite(last_V_) : std::nullopt;
  j.final_target_distance_m = has_targets() ? finite(last_distance_) : std::nullopt;
  j.target_distance_m = has_targets() && std::isfinite(last_distance_) ? robot_distance_ : std::vector<double>{};
  j.converged = completed && converged();
  j.convergence_v_tolerance.reset();
  j.convergence_tolerance_m = has_targets() ? std::optional<double>(tolerance_m_) : std::nullopt;
  j.convergence_hold_s = has_targets() ? std::optional<double>(hold_s_) : std::nullopt;
  j.time_to_converge_s = j.converged ? std::optional<double>(converge_since_s_) : std::nullopt;
  j.mean_speed_mps = mean_speed_mps();
  j.laps.clear();
  j.laps_per_minute.clear();
  for (std::size_t i = 0; i < angle_.size(); ++i) {
    const double l = (angle_[i] - start_angle_[i]) / (2 * M_PI);
    j.laps.push_back(l);
    j.laps_per_minute.push_back(sim_time_s > 0 ? 60.0 * l / sim_time_s : 0.0);
  }
}

}  // namespace hybridnav::engine
