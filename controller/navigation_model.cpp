#include "controller/navigation_model.hpp"

#include "controller/boundary_shape.hpp"
#include "controller/local_barrier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridnav::controller {

std::string NavigationModel::factor_name(std::size_t f) const {
  const std::size_t w_count = obstacle_names.size();
  if (f < n_agents * w_count) {
    return "robot " + std::to_string(f / w_count + 1) + " / obstacle '" + obstacle_names[f % w_count] + "'";
  }
  std::size_t k = f - n_agents * w_count;
  for (std::size_t i = 0; i < n_agents; ++i) {
    const std::size_t row = n_agents - 1 - i;
    if (k < row) return "robots " + std::to_string(i + 1) + " and " + std::to_string(i + 2 + k);
    k -= row;
  }
  return "factor " + std::to_string(f);
}

std::vector<double> NavigationModel::initial_k() const {
  std::vector<double> k(k_ranges.size());
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = k_ranges[i].initial;
  return k;
}

void barrier_factors(const NavigationModel& m, std::span<const double> x, std::span<double> factors) {
  const std::size_t w_count = m.obstacle_names.size();
  double values[64];
  std::vector<double> heap;
  double* vals = values;
  if (w_count > 64) {
    heap.resize(w_count);
    vals = heap.data();
  }
  std::size_t f = 0;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    if (w_count > 0) {
      m.obstacles.evaluate(x.subspan(2 * i, 2), std::span<double>(vals, w_count));
      for (std::size_t w = 0; w < w_count; ++w) factors[f++] = m.obstacle_sign[i * w_count + w] * vals[w];
    }
  }
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    for (std::size_t j = i + 1; j < m.n_agents; ++j) {
      const double dx = x[2 * i] - x[2 * j];
      const double dy = x[2 * i + 1] - x[2 * j + 1];
      const double r = m.radii_m[i] + m.radii_m[j];
      factors[f++] = dx * dx + dy * dy - r * r;
    }
  }
}

double log_barrier(const NavigationModel& m, std::span<const double> factors) {
  double log_b = 0.0;
  if (m.barrier == BarrierKind::Product) {
    for (double f : factors) log_b += std::log(f);
    return log_b;
  }
  const std::size_t ow = m.n_agents * m.obstacle_names.size();
  for (std::size_t f = 0; f < ow; ++f) log_b += std::log(saturation(factors[f] / m.obstacle_delta[f]).value);
  std::size_t f = ow;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    for (std::size_t j = i + 1; j < m.n_agents; ++j, ++f) {
      log_b += std::log(saturation(factors[f] / pair_delta(m, i, j)).value);
    }
  }
  return log_b;
}

namespace {

// The default delta of obstacle w for agent i: the oriented factor's value at local margin
// distance from the boundary on the free side (lines, circles), or margin times the median
// |grad s| at the robots' initial positions (other polynomials).
double default_obstacle_delta(const Polynomial& s, double sign, double margin, double median_grad) {
  const BoundaryShape shape = classify_boundary(s);
  switch (shape.kind) {
    case BoundaryShape::Kind::Line:
      return margin * std::hypot(shape.a, shape.b);
    case BoundaryShape::Kind::Circle: {
      const double alpha = std::abs(shape.alpha);
      const double r = shape.radius;
      if (sign * shape.alpha > 0) return alpha * margin * (2.0 * r + margin);   // free outside
      return margin < r ? alpha * margin * (2.0 * r - margin) : alpha * r * r;  // free inside
    }
    case BoundaryShape::Kind::General:
      break;
  }
  return margin * (median_grad > 0 ? median_grad : 1.0);
}

// Union-find over robots (path halving).
class RobotUnion {
 public:
  explicit RobotUnion(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t find(std::uint32_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }
  /// Group labels 0, 1, ... in the order of each group's first robot.
  std::vector<std::uint32_t> labels() {
    std::vector<std::uint32_t> label(parent_.size()), out(parent_.size());
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < parent_.size(); ++i) {
      const std::uint32_t root = find(static_cast<std::uint32_t>(i));
      if (root == i) label[i] = next++;
      out[i] = label[root];
    }
    return out;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace

NavigationModel compile_model(const NavigationProblem& problem, const Design& design,
                              const std::vector<UnicycleLimits>& unicycle) {
  NavigationModel m;
  m.n_agents = problem.n_agents;
  m.n = 2 * problem.n_agents;
  m.s = design.p.size();
  m.h = design.g.cols;
  if (problem.collision_radii_m.size() != m.n_agents) throw DesignError("one collision radius per robot is needed");
  if (unicycle.size() != m.n_agents) throw DesignError("one set of unicycle limits per robot is needed");
  m.p = CompiledPolynomials(design.p, m.n);
  m.f_b = CompiledPolynomials(design.f_b, m.n);
  {
    std::vector<Polynomial> entries;
    for (std::size_t r = 0; r < design.g.rows; ++r) {
      for (std::size_t c = 0; c < design.g.cols; ++c) {
        if (design.g(r, c).is_zero()) continue;
        entries.push_back(design.g(r, c));
        m.g_row.push_back(static_cast<std::uint32_t>(r));
        m.g_col.push_back(static_cast<std::uint32_t>(c));
      }
    }
    m.g = CompiledPolynomials(entries, m.n);
  }
  constexpr std::uint32_t kNoRobot = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> row_robot(m.s, kNoRobot);  // one robot of each target row
  RobotUnion groups(m.n_agents);
  {
    // The target rows of each robot, then for each column the rows of the robots it moves
    // (sorted, each once): O(nonzeros), not O(columns x rows x robots).
    std::vector<std::vector<std::uint32_t>> robot_rows(m.n_agents);
    for (std::size_t r = 0; r < m.s; ++r) {
      for (VarIndex v : design.p[r].variables()) {
        if (v < m.n && (robot_rows[v / 2].empty() || robot_rows[v / 2].back() != r)) {
          robot_rows[v / 2].push_back(static_cast<std::uint32_t>(r));
        }
      }
    }
    // Robot groups: the robots of one target row share a group (Lambda's coupling is added below).
    for (std::size_t i = 0; i < m.n_agents; ++i) {
      for (std::uint32_t r : robot_rows[i]) {
        if (row_robot[r] == kNoRobot) row_robot[r] = static_cast<std::uint32_t>(i);
        groups.unite(row_robot[r], static_cast<std::uint32_t>(i));
      }
    }
    std::vector<std::vector<std::uint32_t>> column_robots(m.h);
    for (std::size_t z = 0; z < m.g_row.size(); ++z) column_robots[m.g_col[z]].push_back(m.g_row[z] / 2);
    std::vector<std::size_t> seen(m.s, m.h);  // the last column that took row r
    m.column_row_offsets.push_back(0);
    for (std::size_t c = 0; c < m.h; ++c) {
      const std::size_t begin = m.column_rows.size();
      for (std::uint32_t i : column_robots[c]) {
        for (std::uint32_t r : robot_rows[i]) {
          if (seen[r] == c) continue;
          seen[r] = c;
          m.column_rows.push_back(r);
        }
      }
      std::sort(m.column_rows.begin() + static_cast<std::ptrdiff_t>(begin), m.column_rows.end());
      m.column_row_offsets.push_back(static_cast<std::uint32_t>(m.column_rows.size()));
    }
  }
  {
    std::vector<Polynomial> entries;
    for (std::size_t r = 0; r < design.lambda.rows; ++r) {
      for (std::size_t c = 0; c < design.lambda.cols; ++c) {
        if (design.lambda(r, c).is_zero()) continue;
        entries.push_back(design.lambda(r, c));
        m.lambda_row.push_back(static_cast<std::uint32_t>(r));
        m.lambda_col.push_back(static_cast<std::uint32_t>(c));
      }
    }
    m.lambda = CompiledPolynomials(entries, m.n);
    // Rows coupled by Lambda tie their robots too, so that Lambda is block diagonal by group.
    for (std::size_t z = 0; z < m.lambda_row.size(); ++z) {
      const std::uint32_t a = row_robot[m.lambda_row[z]], b = row_robot[m.lambda_col[z]];
      if (a != kNoRobot && b != kNoRobot) groups.unite(a, b);
    }
    m.robot_group = groups.labels();
    m.n_groups = m.robot_group.empty() ? 0 : *std::max_element(m.robot_group.begin(), m.robot_group.end()) + 1;
    m.row_group.assign(m.s, 0);
    for (std::size_t r = 0; r < m.s; ++r) {
      if (row_robot[r] != kNoRobot) m.row_group[r] = m.robot_group[row_robot[r]];
    }
  }
  {
    std::vector<Polynomial> boundaries;
    for (const auto& o : problem.obstacles) {
      for (VarIndex v : o.boundary.variables()) {
        if (v > 1) throw DesignError("obstacle '" + o.name + "' must be a polynomial in x and y only");
      }
      boundaries.push_back(o.boundary);
      m.obstacle_names.push_back(o.name);
    }
    m.obstacles = CompiledPolynomials(boundaries, 2);
  }
  m.radii_m = problem.collision_radii_m;
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    if (!(m.radii_m[i] > 0))
      throw DesignError("robot " + std::to_string(i + 1) + ": the collision radius must be positive");
  }
  // Orientation of every obstacle factor, per agent.
  const std::size_t w_count = problem.obstacles.size();
  m.obstacle_sign.assign(m.n_agents * w_count, 1.0);
  if (problem.initial_state.size() != m.n) throw DesignError("the initial state needs 2 coordinates per robot");
  for (std::size_t i = 0; i < m.n_agents; ++i) {
    const std::vector<double> xi = {problem.initial_state[2 * i], problem.initial_state[2 * i + 1]};
    for (std::size_t w = 0; w < w_count; ++w) {
      const auto& o = problem.obstacles[w];
      const double value = o.boundary.evaluate(std::span<const double>(xi));
      if (o.free_side == 0) {
        if (value == 0.0) {
          throw DesignError("robot " + std::to_string(i + 1) + " starts on the boundary of obstacle '" + o.name +
                            "', so its free side cannot be taken from the initial state");
        }
        m.obstacle_sign[i * w_count + w] = value > 0 ? 1.0 : -1.0;
      } else {
        m.obstacle_sign[i * w_count + w] = o.free_side > 0 ? 1.0 : -1.0;
      }
    }
  }
  m.barrier = problem.hybrid.barrier;
  if (m.barrier == BarrierKind::Local) {
    const LocalBarrierSettings& lb = problem.hybrid.local_barrier;
    if (!(lb.margin_m > 0)) throw DesignError("controller.local_barrier.margin_m must be positive");
    if (!lb.obstacle_delta.empty() && lb.obstacle_delta.size() != w_count) {
      throw DesignError("controller.local_barrier.obstacle_delta needs one value per obstacle");
    }
    m.local_margin_m = lb.margin_m;
    m.local_pair_delta_m2 = lb.pair_delta_m2;
    m.local_swirl = lb.swirl;
    m.local_slide = lb.slide;
    m.local_yield_release = lb.yield_release;
    m.obstacle_delta.assign(m.n_agents * w_count, 1.0);
    for (std::size_t w = 0; w < w_count; ++w) {
      const Polynomial& s = problem.obstacles[w].boundary;
      std::vector<double> grads;
      for (std::size_t i = 0; i < m.n_agents; ++i) {
        const std::vector<double> xi = {problem.initial_state[2 * i], problem.initial_state[2 * i + 1]};
        const double gx = s.derivative(0).evaluate(std::span<const double>(xi));
        const double gy = s.derivative(1).evaluate(std::span<const double>(xi));
        grads.push_back(std::hypot(gx, gy));
      }
      std::nth_element(grads.begin(), grads.begin() + static_cast<std::ptrdiff_t>(grads.size() / 2), grads.end());
      const double median = grads.empty() ? 1.0 : grads[grads.size() / 2];
      for (std::size_t i = 0; i < m.n_agents; ++i) {
        const double given = lb.obstacle_delta.empty() ? 0.0 : lb.obstacle_delta[w];
        m.obstacle_delta[i * w_count + w] =
            given > 0 ? given : default_obstacle_delta(s, m.obstacle_sign[i * w_count + w], lb.margin_m, median);
      }
    }
    // The largest distance at which a pair factor is still below its delta.
    double r_max = 0.0;
    for (double r : m.radii_m) r_max = std::max(r_max, r);
    const double r2 = 2.0 * r_max;
    const double delta_max = lb.pair_delta_m2 > 0 ? lb.pair_delta_m2 : lb.margin_m * (2.0 * r2 + lb.margin_m);
    m.local_cutoff_m = std::sqrt(r2 * r2 + delta_max);
  }
  m.hybrid = problem.hybrid;
  m.k_ranges = {problem.hybrid.gamma1, problem.hybrid.gamma2};
  const auto& chi = problem.hybrid.chi;
  if (chi.empty()) {
    for (std::size_t c = 0; c < m.h; ++c) m.k_ranges.push_back(ParameterRange{-1e3, 1e3, 1.0, 1.0, 1.0});
  } else if (chi.size() == 1) {
    for (std::size_t c = 0; c < m.h; ++c) m.k_ranges.push_back(chi[0]);
  } else if (chi.size() == m.h) {
    m.k_ranges.insert(m.k_ranges.end(), chi.begin(), chi.end());
  } else {
    throw DesignError("controller.chi has " + std::to_string(chi.size()) + " entries but g has " + std::to_string(m.h) +
                      " columns: give one entry per column, or a single entry for all");
  }
  for (std::size_t j = 0; j < 2; ++j) {
    if (!(m.k_ranges[j].min > 0)) throw DesignError("gamma" + std::to_string(j + 1) + " must be positive on A");
  }
  m.unicycle = unicycle;
  return m;
}

}  // namespace hybridnav::controller
