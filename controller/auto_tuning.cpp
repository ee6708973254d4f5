#include "controller/auto_tuning.hpp"
#include "common/number_text.hpp"

#include "controller/controller_step.hpp"
#include "controller/feasibility.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace hybridnav::controller {

namespace {

std::string fmt(double v) { return common::significant_text(v, 3); }

// The ratio c when column col of g at x equals c (y_i, -x_i)_i (the rigid rotation), else 0.
double rotation_ratio(const NavigationModel& m, std::span<const double> gvals, std::span<const double> x,
                      std::size_t col) {
  std::vector<double> v(m.n, 0.0);
  for (std::size_t z = 0; z < gvals.size(); ++z) {
    if (m.g_col[z] == col) v[m.g_row[z]] += gvals[z];
  }
  double dot = 0.0, rr = 0.0;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    dot += v[2 * i] * x[2 * i + 1] - v[2 * i + 1] * x[2 * i];
    rr += x[2 * i] * x[2 * i] + x[2 * i + 1] * x[2 * i + 1];
  }
  if (!(rr > 0)) return 0.0;
  const double c = dot / rr;
  double res = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    res += std::pow(v[2 * i] - c * x[2 * i + 1], 2) + std::pow(v[2 * i + 1] + c * x[2 * i], 2);
    norm += v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1];
  }
  return norm > 0 && res <= 1e-18 * norm && c != 0.0 ? c : 0.0;
}

ParameterRange around(double nominal, double spread) {
  // Pi = (kappa - c)^2 / c^2: relative deviations, so that gamma1 and gamma2 of very different
  // sizes count alike.
  return ParameterRange{nominal / spread, nominal * spread, nominal, 1.0 / (nominal * nominal), nominal};
}

double max_agent_norm(const NavigationModel& m, std::span<const double> v) {
  double best = 0.0;
  for (std::size_t i = 0; i < m.n_agents; ++i) best = std::max(best, std::hypot(v[2 * i], v[2 * i + 1]));
  return best;
}

// The robot pairs (i < j, sorted) whose pair factor |x_i - x_j|^2 - (r_i + r_j)^2 is not positive,
// found on a grid of cells as wide as the largest contact distance (all pairs when a position is
// not finite).
std::vector<std::pair<std::size_t, std::size_t>> overlapping_pairs(const NavigationModel& m,
                                                                   std::span<const double> x) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::size_t n = m.n_agents;
  const auto touching = [&](std::size_t i, std::size_t j) {
    const double dx = x[2 * i] - x[2 * j];
    const double dy = x[2 * i + 1] - x[2 * j + 1];
    const double r = m.radii_m[i] + m.radii_m[j];
    return !(dx * dx + dy * dy - r * r > 0);
  };
  double reach = 0.0;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    reach = std::max(reach, 2.0 * m.radii_m[i]);
    finite = finite && std::isfinite(x[2 * i]) && std::isfinite(x[2 * i + 1]);
  }
  if (!finite || !(reach > 0)) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        if (touching(i, j)) out.emplace_back(i, j);
      }
    }
    return out;
  }
  std::map<std::pair<long long, long long>, std::vector<std::size_t>> cells;
  const auto cell_of = [&](std::size_t i) {
    return std::pair<long long, long long>{static_cast<long long>(std::floor(x[2 * i] / reach)),
                                           static_cast<long long>(std::floor(x[2 * i + 1] / reach))};
  };
  for (std::size_t i = 0; i < n; ++i) cells[cell_of(i)].push_back(i);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cy] = cell_of(i);
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find({cx + dx, cy + dy});
        if (it == cells.end()) continue;
        for (std::size_t j : it->second) {
          if (j > i && touching(i, j)) out.emplace_back(i, j);
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TuningCheck check_run(const NavigationModel& m, const CommandScaling& scaling, std::span<const double> x0,
                      double period_s, double duration_s) {
  TuningCheck c;
  c.duration_s = duration_s;
  std::vector<double> x(x0.begin(), x0.end()), headings(m.n_agents, 0.0), factors(m.factor_count());
  ControllerWorkspace ws(m);
  ControllerState state = initial_controller_state(m);
  ControllerCommand cmd = make_command(m);
  const bool large = works_by_components(m);
  std::vector<char> free(large ? m.n_agents * m.obstacle_names.size() : m.factor_count(), 1);
  std::vector<std::pair<std::size_t, std::size_t>> colliding;  // large teams: pairs in contact, sorted
  bool patrol = false;
  const auto steps = static_cast<std::size_t>(std::ceil(duration_s / period_s - 1e-9));
  double stopped = 0.0, speed_sum = 0.0, arrived_sum = 0.0;
  std::size_t speed_count = 0, arrived_count = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * period_s;
    controller_step(m, scaling, state, {t, x, headings}, state, cmd, ws);
    if (k == 0) c.V_start = cmd.field.V;
    c.V_end = cmd.field.V;
    if (cmd.jumped) ++c.jumps;
    if (cmd.xi_empty) ++c.xi_empty;
    patrol = false;
    for (std::size_t j = 2; j < state.k.size(); ++j) patrol = patrol || state.k[j] != 0.0;
    const bool should_move = cmd.field.V > 1e-6 || patrol;
    if (should_move && cmd.max_speed_mps < 1e-3) {
      stopped += period_s;
      c.stopped_s = std::max(c.stopped_s, stopped);
    } else {
      stopped = 0.0;
    }
    if (2 * k >= steps) {
      speed_sum += cmd.max_speed_mps;
      ++speed_count;
    }
    if (cmd.field.V < 1e-4) {  // arrived: the speed there is the patrol's alone
      arrived_sum += cmd.max_speed_mps;
      ++arrived_count;
    }
    for (std::size_t i = 0; i < m.n_agents; ++i) {
      const double ux = cmd.u[2 * i], uy = cmd.u[2 * i + 1];
      x[2 * i] += ux * period_s;
      x[2 * i + 1] += uy * period_s;
      if (ux * ux + uy * uy > 1e-12) headings[i] = std::atan2(uy, ux);
    }
    if (large) {
      // A large team: the obstacle factors as always, the pairs from a grid (the same count).
      const std::size_t w_count = m.obstacle_names.size();
      std::vector<double> vals(w_count);
      for (std::size_t i = 0; i < m.n_agents && w_count > 0; ++i) {
        m.obstacles.evaluate(std::span<const double>(x).subspan(2 * i, 2), vals);
        for (std::size_t w = 0; w < w_count; ++w) {
          const std::size_t f = i * w_count + w;
          const char now = m.obstacle_sign[f] * vals[w] > 0 ? 1 : 0;
          if (free[f] && !now) ++c.collisions;
          free[f] = now;
        }
      }
      std::vector<std::pair<std::size_t, std::size_t>> now = overlapping_pairs(m, x);
      for (const auto& pr : now) {
        if (!std::binary_search(colliding.begin(), colliding.end(), pr)) ++c.collisions;
      }
      colliding = std::move(now);
    } else {
      barrier_factors(m, x, factors);
      for (std::size_t f = 0; f < factors.size(); ++f) {
        const char now = factors[f] > 0 ? 1 : 0;
        if (free[f] && !now) ++c.collisions;
        free[f] = now;
      }
    }
  }
  // The top speed once V is at the tolerance (the patrol's), else over the second half.
  c.mean_speed_mps = arrived_count >= 10 ? arrived_sum / static_cast<double>(arrived_count)
                     : speed_count       ? speed_sum / static_cast<double>(speed_count)
                                         : 0.0;
  const bool decreasing = c.V_end < 1e-4 || c.V_end < 0.9 * c.V_start;
  const bool xi_ok = c.xi_empty * 10 <= c.jumps + 10 && c.xi_empty * 2 <= c.jumps + 1;
  c.passed = c.collisions == 0 && xi_ok && decreasing && c.stopped_s < 1.0;
  c.summary = "check run of " + fmt(duration_s) + " s: V " + fmt(c.V_start) + " -> " + fmt(c.V_end) + ", " +
              std::to_string(c.jumps) + " jumps (" + std::to_string(c.xi_empty) + " with Xi empty), " +
              std::to_string(c.collisions) + " collisions, longest stop " + fmt(c.stopped_s) + " s, mean top speed " +
              fmt(c.mean_speed_mps) + " m/s: " + (c.passed ? "passed" : "failed");
  return c;
}

NavigationModel tuned_model(const NavigationModel& model, const TuningResult& r) {
  NavigationModel m = model;
  m.k_ranges = r.k_ranges;
  m.hybrid.chi_scaling = r.chi_scaling;
  m.hybrid.mu = r.mu;
  m.hybrid.gamma1 = r.k_ranges[0];
  m.hybrid.gamma2 = r.k_ranges[1];
  m.hybrid.chi.assign(r.k_ranges.begin() + 2, r.k_ranges.end());
  m.hybrid.b_min_choice = BMinChoice::Value;
  m.hybrid.b_min_value = std::exp(r.log_b_min);
  m.log_b_min = r.log_b_min;
  m.grouped_barrier = r.grouped_barrier;
  m.hybrid.chi_arrival_distance_m = r.chi_arrival_distance_m;
  m.local_slide = r.slide;
  m.auto_tuned = true;
  return m;
}

namespace {

TuningResult tune_for(const NavigationModel& model, const FeasibilityReport& report, std::span<const double> x0,
                      const CommandScaling& scaling, const TuningInputs& in) {
  TuningResult r;
  r.grouped_barrier = model.grouped_barrier;
  r.chi_arrival_distance_m = model.hybrid.chi_arrival_distance_m;
  r.slide = model.local_slide;
  const NavigationModel& m = model;
  const double v = in.patrol_speed_mps;

  // Scales at the start: p, f_b (the speed scale of the convergence term), the barrier.
  std::vector<double> p(m.s), fb(m.n), gvals(m.g.size());
  m.p.evaluate(x0, p);
  double a0 = 0.0;
  for (double q : p) a0 += q * q;
  m.f_b.evaluate(x0, fb);
  if (m.h > 0) m.g.evaluate(x0, gvals);
  const double fb_max = max_agent_norm(m, fb);
  const double log_b0 = report.log_b_initial;
  // log b on the collision-free sampled points of V: the least and the median.
  std::vector<double> logs, factors(m.factor_count());
  for (std::size_t k = 0; k < report.target_samples.size(); ++k) {
    if (!report.sample_collision_free[k]) continue;
    barrier_factors(m, report.target_samples[k], factors);
    logs.push_back(log_barrier(m, factors));
  }
  std::sort(logs.begin(), logs.end());
  const double log_bv_min = logs.empty() ? log_b0 : logs.front();
  const double log_bv = logs.empty() ? log_b0 : logs[logs.size() / 2];
  const double log_b_lo = std::min(log_b0, log_bv_min);

  // gamma1: the convergence term gamma1 b^2 f_b moves the fastest robot at v at the start, and
  // near V, where dp/dt = -gamma1 b^2 Lambda p, p decays at least at the rate v / l (l = the
  // first-order distance |p| / |J| to V at the start, b its median on V, Lambda's least eigenvalue
  // at a sampled point of V).
  double lambda_min = 0.0, lambda_max0 = 0.0, lambda_max_v = 0.0;
  {
    auto eig = [&](std::span<const double> x, bool least) {
      std::vector<double> lam(m.lambda.size());
      m.lambda.evaluate(x, lam);
      if (works_by_components(m)) {  // a large team: block by block (0.5 of Lambda + Lambda^T's range)
        const auto [lo, hi] = lambda_eigen_range_by_components(m, lam);
        return least ? 0.5 * lo : 0.5 * hi;
      }
      Eigen::MatrixXd l = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m.s), static_cast<Eigen::Index>(m.s));
      for (std::size_t z = 0; z < lam.size(); ++z) l(m.lambda_row[z], m.lambda_col[z]) += lam[z];
      const Eigen::MatrixXd sym = 0.5 * (l + l.transpose());
      const Eigen::VectorXd ev =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues();
      return ev.size() == 0 ? 0.0 : least ? ev.minCoeff() : ev.maxCoeff();
    };
    if (report.target_found) {
      lambda_min = eig(report.target_samples.front(), true);
      lambda_max_v = eig(report.target_samples.front(), false);
    }
    lambda_max0 = eig(x0, false);
  }
  const double dist0 = lambda_max0 > 0 ? std::sqrt(a0 / lambda_max0) : 0.0;
  // The local barrier moves each robot group with its own b_G: the scales are per robot.
  std::vector<double> k_unit(2 + m.h, 0.0);
  k_unit[0] = 1.0;
  k_unit[1] = 1.0;
  FieldWorkspace fws(m);
  const bool grouped = m.barrier == BarrierKind::Local && m.grouped_barrier && m.n_groups > 0;
  const auto robot_log_b = [&](std::span<const double> x, std::vector<double>& out) {
    out.assign(m.n_agents, 0.0);
    const FieldEvaluation e = evaluate_field(m, x, k_unit, fws);
    for (std::size_t i = 0; i < m.n_agents; ++i) out[i] = grouped ? fws.log_b_group[m.robot_group[i]] : e.log_b;
  };
  const auto median_of = [](std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0.0 : values[values.size() / 2];
  };
  std::vector<double> lb_robot0;
  robot_log_b(x0, lb_robot0);
  // log of the largest convergence speed b_i^2 |f_b,i| over the robots at the start.
  double log_conv0 = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    const double norm = std::hypot(fb[2 * i], fb[2 * i + 1]);
    if (norm > 0) log_conv0 = std::max(log_conv0, 2.0 * lb_robot0[i] + std::log(norm));
  }
  // The typical robot's b at the start and on V (the whole team's b for the product barrier).
  double log_b_typical0 = log_b0, log_b_typical_v = log_bv;
  if (grouped) {
    log_b_typical0 = median_of(lb_robot0);
    std::vector<double> per_sample, lb;
    for (std::size_t k = 0; k < report.target_samples.size(); ++k) {
      if (!report.sample_collision_free[k]) continue;
      robot_log_b(report.target_samples[k], lb);
      per_sample.push_back(median_of(lb));
    }
    log_b_typical_v = per_sample.empty() ? log_b_typical0 : median_of(per_sample);
  }
  double log_g1 = grouped      ? (std::isfinite(log_conv0) ? std::log(v) - log_conv0 : 0.0)
                  : fb_max > 0 ? std::log(v / fb_max) - 2.0 * log_b0
                               : -2.0 * log_b0;
  if (lambda_min > 0 && dist0 > 0) {
    log_g1 = std::max(log_g1, std::log(v / std::max(dist0, 0.05) / lambda_min) - 2.0 * log_b_typical_v);
  }
  // The sampled loop: near V, p decays as dp/dt = -gamma1 b^2 Lambda p, and a hold of one control
  // period T is stable and without overshoot only while gamma1 b^2 lambda_max T stays below 1/2.
  // (A start on V has f_b ~ 0, and the first rule above then asks for an absurd gamma1 that makes
  // the loop chatter: formation10, 4.7e7.) b: at the start, as in the first rule (the largest b_G
  // with b per group).
  std::string stability;
  {
    const double log_b_hi = grouped ? *std::max_element(lb_robot0.begin(), lb_robot0.end()) : log_b0;
    const double lambda_hi = std::max(lambda_max0, lambda_max_v);
    if (lambda_hi > 0 && in.control_period_s > 0) {
      const double log_cap = std::log(0.5 / (in.control_period_s * lambda_hi)) - 2.0 * log_b_hi;
      if (log_g1 > log_cap) {
        stability = "; capped at " + fmt(std::exp(std::clamp(log_cap, -600.0, 600.0))) + " from " +
                    fmt(std::exp(std::clamp(log_g1, -600.0, 600.0))) +
                    " so that the sampled loop stays stable near V: gamma1 b^2 lambda_max T <= 1/2 (T = " +
                    fmt(in.control_period_s) + " s, lambda_max of Lambda " + fmt(lambda_hi) + ", b = 1e" +
                    fmt(log_b_hi / std::log(10.0)) + " at the start)";
        log_g1 = log_cap;
      }
    }
  }
  double g1 = std::exp(std::clamp(log_g1, -600.0, 600.0));
  // The patrol term gamma1 b^2 g chi moves at v where b is its value at the start: chi carries
  // the factor 1 / (gamma1 b0^2); the check run corrects it to the b reached near V. (Not the
  // larger of b0 and b on V: the check runs the scaled loop, and where b on V is larger the
  // uniform scaling caps the patrol anyway, while a chi for b on V can starve it.)
  const double chi_gain = std::exp(std::clamp(-std::log(g1) - 2.0 * log_b_typical0, -600.0, 600.0));

  // chi: a patrol at the speed limit's share v.
  std::vector<ParameterRange> chi;
  r.chi_scaling = m.hybrid.chi_scaling;
  if (m.h > 0) {
    if (in.chi_given) {
      chi.assign(m.k_ranges.begin() + 2, m.k_ranges.end());
      r.reasons.push_back("chi: as the scenario gives it (controller.chi is set)");
    } else {
      std::size_t rotation = m.h;
      double ratio = 0.0;
      for (std::size_t c = 0; c < m.h && rotation == m.h; ++c) {
        ratio = rotation_ratio(m, gvals, x0, c);
        if (ratio != 0.0) rotation = c;
      }
      if (rotation < m.h) {
        // Every constraint is invariant under rotation about the origin: turning all robots at
        // one angular rate patrols without ever changing their spacing (no queueing).
        double r_max = 0.0;
        const auto& xs =
            report.target_found ? report.target_samples.front() : std::vector<double>(x0.begin(), x0.end());
        for (std::size_t i = 0; i < m.n_agents; ++i) r_max = std::max(r_max, std::hypot(xs[2 * i], xs[2 * i + 1]));
        const double omega = v / std::max(r_max, 1e-3);
        const double k_rot = chi_gain * omega / ratio;
        r.chi_scaling = ChiScaling::Constant;
        for (std::size_t c = 0; c < m.h; ++c) {
          const double value = c == rotation ? k_rot : 0.0;
          const double half = std::max(std::abs(k_rot) * 100.0, 1.0);
          chi.push_back(ParameterRange{-half, half, value, 1.0, value});
        }
        r.reasons.push_back("chi: column " + std::to_string(rotation + 1) +
                            " turns every robot about the origin; chi = " + fmt(k_rot) + " (" + fmt(omega) +
                            " rad/s / (gamma1 b^2), " + fmt(v) + " m/s at the outermost radius " + fmt(r_max) +
                            " m of V), the other columns 0: all robots patrol at one angular rate and never queue");
      } else {
        r.chi_scaling = ChiScaling::ArriveThenPatrol;
        // d0 at least the largest contact distance r_i + r_j: a robot that a neighbour holds off its
        // curve sits about that far from it and still patrols at half speed, so a queue's leading
        // robot, not yet arrived, does not stall the robots behind it.
        double contact = 0.0;
        for (double radius : m.radii_m) contact = std::max(contact, 2.0 * radius);
        std::string arrival = "d0 = " + fmt(r.chi_arrival_distance_m) + " m as written";
        if (!in.arrival_distance_given && contact > r.chi_arrival_distance_m) {
          r.chi_arrival_distance_m = contact;
          arrival = "d0 = " + fmt(contact) +
                    " m, the largest contact distance r_i + r_j (a robot held off its curve by "
                    "a neighbour still patrols at half speed, so it does not stall a queue behind it)";
        }
        const double k = chi_gain * v;
        for (std::size_t c = 0; c < m.h; ++c) chi.push_back(ParameterRange{-100.0 * k, 100.0 * k, k, 1.0, k});
        r.reasons.push_back("chi: chi_mode arrive_then_patrol, every column " + fmt(k) + " = " + fmt(v) +
                            " m/s (speed_fraction x the smallest v_max) / (gamma1 b^2), b = 1e" +
                            fmt(log_b_typical0 / std::log(10.0)) +
                            " at the start: robots on their curves move at equal speeds, " + fmt(v) +
                            " m/s where b is its value at the start, and slower until they have arrived, so that "
                            "robots arriving side by side do not queue; " +
                            arrival);
      }
    }
  }

  // The slide along the columns that do not patrol (chi 0): at v where b is its value at the start.
  if (m.barrier == BarrierKind::Local && m.h > 0 && !in.chi_given && !in.slide_given) {
    std::size_t idle = 0;
    for (const auto& q : chi) idle += q.target == 0.0 ? 1 : 0;
    if (idle > 0) {
      r.slide = chi_gain * v;
      r.reasons.push_back("slide: kappa = " + fmt(r.slide) + " along the " + std::to_string(idle) +
                          " column(s) of g that do not patrol (chi 0): up to " + fmt(v) +
                          " m/s along V toward larger b, so that robots free to move along V (followers about their "
                          "leader) make way around obstacles and each other instead of stopping in front of them");
    }
  }

  // gamma2: the barrier term gamma2 a eta is a tenth of the convergence term at the start.
  std::vector<double> x(x0.begin(), x0.end());
  const FieldEvaluation e0 = evaluate_field(m, x, k_unit, fws);
  double d_max = 0.0, log_d_over_b = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    const double d = std::hypot(fws.eta_direction[2 * i], fws.eta_direction[2 * i + 1]);
    d_max = std::max(d_max, d);
    if (d > 0) log_d_over_b = std::max(log_d_over_b, std::log(d) - lb_robot0[i]);
  }
  double g2 = 1.0;
  if (grouped && a0 > 0 && std::isfinite(log_d_over_b) && std::isfinite(log_conv0)) {
    // The largest barrier speed gamma2 a |d_i| / b_i is a tenth of the largest convergence speed.
    const double log_g2 = std::log(0.1 * g1) + log_conv0 - std::log(a0) - log_d_over_b;
    g2 = std::exp(std::clamp(log_g2, -600.0, 600.0));
  } else if (!grouped && a0 > 0 && d_max > 0 && fb_max > 0) {
    const double log_g2 = std::log(0.1 * g1 * fb_max) + 3.0 * e0.log_b - std::log(a0 * d_max);
    g2 = std::exp(std::clamp(log_g2, -600.0, 600.0));
  }
  double spread = 1e3;
  double log_b_min = 2.0 * log_b_lo;
  r.mu = 0.01;

  for (int round = 0; round < 4; ++round) {
    r.k_ranges = {around(g1, spread), around(g2, spread)};
    r.k_ranges.insert(r.k_ranges.end(), chi.begin(), chi.end());
    r.log_b_min = log_b_min;
    const NavigationModel trial = tuned_model(model, r);
    const TuningCheck c = check_run(trial, scaling, x0, in.control_period_s, in.check_duration_s);
    r.checks.push_back(c);
    bool patrol = false;
    for (const auto& q : chi) patrol = patrol || q.target != 0.0;
    // Arrived (V at the tolerance) without a collision, but too slow: a stop there is the patrol's.
    const bool arrived = c.passed || (c.collisions == 0 && c.V_end < 1e-4);
    if (arrived && patrol && !in.chi_given && c.mean_speed_mps < 0.5 * v && c.mean_speed_mps > 0 && round < 3) {
      // Near V the patrol moves at gamma1 b^2 |g chi|, slower than v where b is below b0: scale chi.
      const double gain = std::min(c.passed ? 100.0 : 1e4, v / c.mean_speed_mps);
      for (auto& q : chi) q = ParameterRange{q.min * gain, q.max * gain, q.initial * gain, q.weight, q.target * gain};
      r.reasons.push_back("chi x " + fmt(gain) + ": the check run's robots patrolled at " + fmt(c.mean_speed_mps) +
                          " m/s instead of " + fmt(v) + " m/s");
      continue;
    }
    if (c.passed) break;
    if (c.xi_empty * 2 > c.jumps) {
      spread *= 100.0;
      log_b_min -= std::log(1e4);
    } else if (c.collisions > 0) {
      g2 *= 10.0;
    } else if (c.stopped_s >= 1.0 || !(c.V_end < 0.9 * c.V_start)) {
      g1 *= 100.0;
      g2 /= 10.0;
    } else {
      spread *= 10.0;
    }
  }
  r.reasons.insert(
      r.reasons.begin(),
      {"gamma1: k(0) = Pi's target = " + fmt(g1) + ", the larger of: gamma1 b^2 |f_b| = " + fmt(v) +
           " m/s for the fastest robot at the start, and p decaying near V at the rate v / l = " +
           fmt(v / std::max(dist0, 0.05)) + " /s (l = |p| / |J| = " + fmt(dist0) +
           " m at the start, Lambda's least eigenvalue on V " + fmt(lambda_min) + ") (|f_b| = " + fmt(fb_max) +
           ", b = 1e" + fmt(log_b_typical0 / std::log(10.0)) + "; median b on V 1e" +
           fmt(log_b_typical_v / std::log(10.0)) + (grouped ? "; b_G of each robot's group, the median robot's" : "") +
           ")" + stability + "; box x/" + fmt(spread) + "; Pi weighs relative deviations",
       "gamma2: k(0) = Pi's target = " + fmt(g2) +
           " so that the barrier term gamma2 a eta is a tenth of the convergence term at the start; box x/" +
           fmt(spread),
       "b_min = 1e" + fmt(log_b_min / std::log(10.0)) + " = (least b over the start and sampled points of V)^2" +
           (log_b_min < 2.0 * log_b_lo ? " x 1e-4 per widening" : "") +
           ": rho = 1/2 gamma1_min b_min p'Lambda p stays below the decrease gamma1_max b^2 can give "
           "(Xi not empty) while b is above 1/" +
           fmt(std::sqrt(4.0 * spread * spread)) + " of it",
       "mu = 0.01: any mu in (0, 1) keeps the decrease; a small one jumps least"});
  return r;
}

// b per group unless the team's check is clearly better: it passes where the group's fails, ends
// at under half the group's V, or both arrive and the team patrols faster. When the check cannot
// tell them apart (no factor near during it), b per group never slows a robot for a pair it is
// not part of.
bool group_preferred(const TuningResult& group, const TuningResult& team) {
  const TuningCheck& cg = group.checks.back();
  const TuningCheck& ct = team.checks.back();
  if (cg.passed != ct.passed) return cg.passed;
  if (cg.V_end < 1e-4 && ct.V_end < 1e-4)
    return cg.mean_speed_mps >= ct.mean_speed_mps;  // both arrived: the faster patrol
  return !(std::max(ct.V_end, 1e-4) < 0.5 * std::max(cg.V_end, 1e-4));
}

}  // namespace

TuningResult auto_tune(const NavigationModel& model, const FeasibilityReport& report, std::span<const double> x0,
                       const CommandScaling& scaling, const TuningInputs& in) {
  NavigationModel whole = model;
  whole.grouped_barrier = in.grouped_barrier == 1 && model.barrier == BarrierKind::Local && model.n_groups > 0;
  TuningResult r = tune_for(whole, report, x0, scaling, in);
  if (model.barrier != BarrierKind::Local || model.n_groups < 2 || in.grouped_barrier >= 0) return r;
  // The local barrier also tries b per robot group (docs/controller.md, "b per robot group") and
  // keeps it unless the team's check is clearly better.
  NavigationModel grouped = model;
  grouped.grouped_barrier = true;
  TuningResult g = tune_for(grouped, report, x0, scaling, in);
  TuningResult& chosen = group_preferred(g, r) ? g : r;
  const TuningResult& other = &chosen == &g ? r : g;
  chosen.reasons.push_back(
      std::string("barrier: b ") +
      (chosen.grouped_barrier
           ? "per robot group (each group's block of f uses b_G, the product of the factors that touch it)"
           : "of the whole team") +
      ": its check run ended at V = " + fmt(chosen.checks.back().V_end) + " against V = " +
      fmt(other.checks.back().V_end) + " with b " + (other.grouped_barrier ? "per robot group" : "of the whole team") +
      (chosen.grouped_barrier ? " (controller.local_barrier.scope: group asks for it with tuning: manual)" : ""));
  return chosen;
}

}  // namespace hybridnav::controller
