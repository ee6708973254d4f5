#include "controller/barrier_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace hybridnav::controller {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved:
      return "solved";
    case QpStatus::Infeasible:
      return "infeasible";
    case QpStatus::IterationLimit:
      return "iteration_limit";
    case QpStatus::InvalidInput:
      return "invalid_input";
    case QpStatus::Inaccurate:
      return "inaccurate";
  }
  return "unknown";
}

namespace {

// cos(pi/8) and sin(pi/8).
constexpr double kC8 = 0.92387953251128673848;
constexpr double kS8 = 0.38268343236508978178;
// The 8 face normals n_k = (cos(k pi/4 + pi/8), sin(k pi/4 + pi/8)).
constexpr double kFaceX[kSpeedFaces] = {kC8, kS8, -kS8, -kC8, -kC8, -kS8, kS8, kC8};
constexpr double kFaceY[kSpeedFaces] = {kS8, kC8, kC8, kS8, -kS8, -kC8, -kC8, -kS8};
// rps's normals (cos(k pi/4), sin(k pi/4)), its diagonals written as 1/np.sqrt(2).
constexpr double kH = 1.0 / std::numbers::sqrt2;
constexpr double kAxisFaceX[kSpeedFaces] = {1.0, kH, 0.0, -kH, -1.0, -kH, 0.0, kH};
constexpr double kAxisFaceY[kSpeedFaces] = {0.0, kH, 1.0, kH, 0.0, -kH, -1.0, -kH};

const double* face_x(SpeedOctagon o) { return o == SpeedOctagon::FacesOnAxes ? kAxisFaceX : kFaceX; }
const double* face_y(SpeedOctagon o) { return o == SpeedOctagon::FacesOnAxes ? kAxisFaceY : kFaceY; }

}  // namespace

void speed_face_normal(std::size_t k, double& nx, double& ny, SpeedOctagon octagon) {
  if (k >= kSpeedFaces) throw std::invalid_argument("speed_face_normal: face index out of range");
  nx = face_x(octagon)[k];
  ny = face_y(octagon)[k];
}

double speed_face_offset(const BarrierCertificateSettings& settings) { return settings.max_speed_mps * kC8; }

namespace {

// max_k n_k . v: the octagon's gauge times its face offset.
double max_face_product(SpeedOctagon o, double vx, double vy) {
  const double* fx = face_x(o);
  const double* fy = face_y(o);
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < kSpeedFaces; ++k) m = std::max(m, fx[k] * vx + fy[k] * vy);
  return m;
}

void clamp_robots(SpeedOctagon o, double offset, std::span<double> u) {
  for (std::size_t i = 0; 2 * i + 1 < u.size(); ++i) {
    const double m = max_face_product(o, u[2 * i], u[2 * i + 1]);
    if (m > offset) {
      const double s = offset / m;
      u[2 * i] *= s;
      u[2 * i + 1] *= s;
    }
  }
}

bool all_finite(std::span<const double> v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

void clamp_to_speed_limit(const BarrierCertificateSettings& settings, std::span<double> u) {
  clamp_robots(settings.octagon, speed_face_offset(settings), u);
}

BarrierCertificateWorkspace::BarrierCertificateWorkspace(std::size_t robots, std::size_t obstacles)
    : robots_(robots), obstacles_(obstacles) {
  if (robots >= (std::size_t{1} << 31)) throw std::invalid_argument("BarrierCertificateWorkspace: too many robots");
  const std::size_t n = 2 * robots;
  const std::size_t rows = barrier_constraint_count(robots, obstacles);
  rows_.resize(rows);
  is_active_.assign(rows, 0);
  active_.assign(n + 1, 0);
  lambda_.assign(n + 1, 0.0);
  factor_.assign(n * n, 0.0);
  u_nom_.assign(n, 0.0);
  u_.assign(n, 0.0);
  z_.assign(n, 0.0);
  c_.assign(n + 1, 0.0);
  y_.assign(n + 1, 0.0);
  w_.assign(n + 1, 0.0);
  dw_.assign(n + 1, 0.0);
  active_out_.resize(n + 1);
}

// The solver proper; a friend of the workspace so that the buffers stay private.
struct BarrierCertificateSolver {
  using Row = BarrierCertificateWorkspace::Row;
  BarrierCertificateWorkspace& ws;
  std::size_t n;  // 2N, also the factor's stride

  // a_r . v for a dense v.
  double apply(const Row& r, const double* v) const {
    double s = r.ax * v[2 * r.ra] + r.ay * v[2 * r.ra + 1];
    if (r.pair) s -= r.ax * v[2 * r.rb] + r.ay * v[2 * r.rb + 1];
    return s;
  }

  // v += t a_r.
  void add_scaled(const Row& r, double t, double* v) const {
    v[2 * r.ra] += t * r.ax;
    v[2 * r.ra + 1] += t * r.ay;
    if (r.pair) {
      v[2 * r.rb] -= t * r.ax;
      v[2 * r.rb + 1] -= t * r.ay;
    }
  }

  // a_r . a_s: both rows carry +-(ax, ay) on each of their robots.
  static double dot(const Row& r, const Row& s) {
    double sign = 0.0;
    if (r.ra == s.ra) sign += 1.0;
    if (s.pair && r.ra == s.rb) sign -= 1.0;
    if (r.pair) {
      if (r.rb == s.ra) sign -= 1.0;
      if (s.pair && r.rb == s.rb) sign += 1.0;
    }
    if (sign == 0.0) return 0.0;
    return sign * (r.ax * s.ax + r.ay * s.ay);
  }

  double& L(std::size_t i, std::size_t j) { return ws.factor_[i * n + j]; }

  // Forward substitution: L x = rhs in place (q active rows).
  void forward(std::size_t q, double* x) const {
    for (std::size_t i = 0; i < q; ++i) {
      double s = x[i];
      const double* li = &ws.factor_[i * n];
      for (std::size_t j = 0; j < i; ++j) s -= li[j] * x[j];
      x[i] = s / li[i];
    }
  }

  // Back substitution: L^T x = rhs in place, by rows of L.
  void backward(std::size_t q, double* x) const {
    for (std::size_t i = q; i-- > 0;) {
      const double* li = &ws.factor_[i * n];
      x[i] /= li[i];
      const double xi = x[i];
      for (std::size_t j = 0; j < i; ++j) x[j] -= li[j] * xi;
    }
  }

  // Solves (L L^T) x = rhs in place.
  void solve_gram(std::size_t q, double* x) const {
    forward(q, x);
    backward(q, x);
  }

  // Removes active row l: deletes row l of L and restores the triangle with Givens rotations
  // on the columns (L L^T stays the Gram matrix of the remaining rows).
  void drop(std::size_t l) {
    const std::size_t q = ws.active_count_;
    ws.is_active_[ws.active_[l]] = 0;
    for (std::size_t i = l; i + 1 < q; ++i) {
      ws.active_[i] = ws.active_[i + 1];
      ws.lambda_[i] = ws.lambda_[i + 1];
      for (std::size_t j = 0; j <= i + 1; ++j) L(i, j) = L(i + 1, j);
    }
    const std::size_t m = q - 1;
    for (std::size_t k = l; k < m; ++k) {
      const double a = L(k, k);
      const double b = L(k, k + 1);
      const double r = std::sqrt(a * a + b * b);
      const double c = a / r;
      const double s = b / r;
      L(k, k) = r;
      L(k, k + 1) = 0.0;
      for (std::size_t i = k + 1; i < m; ++i) {
        const double lk = L(i, k);
        const double lk1 = L(i, k + 1);
        L(i, k) = c * lk + s * lk1;
        L(i, k + 1) = -s * lk + c * lk1;
      }
    }
    ws.active_count_ = m;
  }

  // The most violated inactive row: its index and violation a u - b (unit rows).
  std::size_t most_violated(double& violation) const {
    const double* u = ws.u_.data();
    std::size_t best = ws.row_count_;
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < ws.row_count_; ++r) {
      if (ws.is_active_[r]) continue;
      const double v = apply(ws.rows_[r], u) - ws.rows_[r].b;
      if (v > worst) {
        worst = v;
        best = r;
      }
    }
    violation = worst;
    return best;
  }

  // max over candidate rows of a v - b.
  double max_violation(const double* v) const {
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < ws.row_count_; ++r) worst = std::max(worst, apply(ws.rows_[r], v) - ws.rows_[r].b);
    return ws.row_count_ ? worst : 0.0;
  }

  // w = G^{-1} N^T a_p and z = a_p - N w; returns |z|. Leaves the forward-substituted
  // y = L^{-1} N^T a_p in y (the new factor row when p is added). When |z| is small (a nearly
  // dependent row, where the Gram solve loses accuracy as eps / |z|^2) w is refined once with
  // the residual N^T z = N^T a_p - G w.
  double project(const Row& p) {
    constexpr double kRefineBelow = 1e-3;
    const std::size_t q = ws.active_count_;
    double* y = ws.y_.data();
    double* w = ws.w_.data();
    double* dw = ws.dw_.data();
    double* z = ws.z_.data();
    for (std::size_t j = 0; j < q; ++j) y[j] = dot(ws.rows_[ws.active_[j]], p);
    forward(q, y);
    std::copy(y, y + q, w);
    backward(q, w);
    std::fill(z, z + n, 0.0);
    add_scaled(p, 1.0, z);
    for (std::size_t j = 0; j < q; ++j) add_scaled(ws.rows_[ws.active_[j]], -w[j], z);
    double zz = 0.0;
    for (std::size_t k = 0; k < n; ++k) zz += z[k] * z[k];
    if (q > 0 && zz < kRefineBelow * kRefineBelow) {
      for (std::size_t j = 0; j < q; ++j) dw[j] = apply(ws.rows_[ws.active_[j]], z);
      solve_gram(q, dw);
      for (std::size_t j = 0; j < q; ++j) {
        w[j] += dw[j];
        add_scaled(ws.rows_[ws.active_[j]], -dw[j], z);
      }
      zz = 0.0;
      for (std::size_t k = 0; k < n; ++k) zz += z[k] * z[k];
    }
    return std::sqrt(zz);
  }

  // Adds row p (with multiplier lam) after project(p) returned |z| = pivot.
  void add(std::size_t p, double lam, double pivot) {
    const std::size_t q = ws.active_count_;
    for (std::size_t j = 0; j < q; ++j) L(q, j) = ws.y_[j];
    L(q, q) = pivot;
    ws.active_[q] = static_cast<std::uint32_t>(p);
    ws.lambda_[q] = lam;
    ws.is_active_[p] = 1;
    ws.active_count_ = q + 1;
  }

  // The exact KKT point of the active set: lambda = G^{-1} (N^T u_nom - b_S) refined once,
  // written to lam_out, and u = u_nom - N lambda to u_out.
  void polish(double* lam_out, double* u_out) {
    const std::size_t q = ws.active_count_;
    const double* u0 = ws.u_nom_.data();
    double* dw = ws.dw_.data();
    for (std::size_t j = 0; j < q; ++j) {
      const Row& r = ws.rows_[ws.active_[j]];
      lam_out[j] = apply(r, u0) - r.b;
    }
    solve_gram(q, lam_out);
    for (int pass = 0; pass < 2; ++pass) {
      std::copy(u0, u0 + n, u_out);
      for (std::size_t j = 0; j < q; ++j) add_scaled(ws.rows_[ws.active_[j]], -lam_out[j], u_out);
      if (pass == 1) break;
      // Residual of N^T (u_nom - N lambda) = b_S.
      for (std::size_t j = 0; j < q; ++j) {
        const Row& r = ws.rows_[ws.active_[j]];
        dw[j] = apply(r, u_out) - r.b;
      }
      solve_gram(q, dw);
      for (std::size_t j = 0; j < q; ++j) lam_out[j] += dw[j];
    }
  }

  BarrierCertificateResult run(const BarrierCertificateSettings& settings, std::span<const double> positions,
                               std::span<const double> obstacle_values, std::span<const double> obstacle_gradients,
                               std::span<const double> obstacle_gains);

  // Checks the data, copies u_nominal (so that u may alias it), runs, copies u out.
  BarrierCertificateResult solve(const BarrierCertificateSettings& settings, std::span<const double> positions,
                                 std::span<const double> u_nominal, std::span<const double> obstacle_values,
                                 std::span<const double> obstacle_gradients, std::span<const double> obstacle_gains,
                                 std::span<double> u) {
    if (!all_finite(positions) || !all_finite(u_nominal) || !all_finite(obstacle_values) ||
        !all_finite(obstacle_gradients) || !all_finite(obstacle_gains)) {
      std::fill(u.begin(), u.end(), 0.0);
      ws.active_out_count_ = 0;
      ws.active_count_ = 0;
      BarrierCertificateResult r;
      r.status = QpStatus::InvalidInput;
      r.max_violation = std::numeric_limits<double>::infinity();
      return r;
    }
    std::copy(u_nominal.begin(), u_nominal.end(), ws.u_nom_.begin());
    const BarrierCertificateResult r = run(settings, positions, obstacle_values, obstacle_gradients, obstacle_gains);
    std::copy(ws.u_.begin(), ws.u_.end(), u.begin());
    return r;
  }
};

BarrierCertificateResult BarrierCertificateSolver::run(const BarrierCertificateSettings& settings,
                                                       std::span<const double> positions,
                                                       std::span<const double> obstacle_values,
                                                       std::span<const double> obstacle_gradients,
                                                       std::span<const double> obstacle_gains) {
  BarrierCertificateResult result;
  const double* face_nx = face_x(settings.octagon);
  const double* face_ny = face_y(settings.octagon);
  const std::size_t N = ws.robots_;
  const std::size_t W = ws.obstacles_;
  const double gamma = settings.gamma;
  const double r2 = settings.safety_radius_m * settings.safety_radius_m;
  const double vmax = settings.max_speed_mps;
  const double offset = speed_face_offset(settings);
  // Rows whose right-hand side exceeds the largest |a u| any speed-feasible u reaches (times
  // this margin) can never be violated at the optimum: they are left out.
  constexpr double kPruneMargin = 1.0 + 1e-6;
  double unom_max = 0.0;
  for (double v : ws.u_nom_) unom_max = std::max(unom_max, std::abs(v));
  const double tol = settings.tolerance * std::max(1.0, unom_max);
  bool infeasible_row = false;

  // Candidate rows: pairs, obstacles, then the speed faces.
  std::size_t count = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double xi = positions[2 * i];
    const double yi = positions[2 * i + 1];
    for (std::size_t j = i + 1; j < N; ++j) {
      const double dx = xi - positions[2 * j];
      const double dy = yi - positions[2 * j + 1];
      const double dd = dx * dx + dy * dy;
      const double h = dd - r2;
      const double b = gamma * h * h * h;
      const double d = std::sqrt(dd);
      if (b > 4.0 * d * vmax * kPruneMargin) continue;  // also b = inf
      const double norm = 2.0 * std::numbers::sqrt2 * d;
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        if (b < 0.0) infeasible_row = true;  // coincident robots: 0 <= gamma h^3 < 0
        continue;
      }
      Row& row = ws.rows_[count++];
      row.ra = static_cast<std::uint32_t>(i);
      row.rb = static_cast<std::uint32_t>(j);
      row.pair = true;
      row.ax = -2.0 * dx / norm;
      row.ay = -2.0 * dy / norm;
      row.b = b / norm;
      row.norm = norm;
      row.index = barrier_pair_index(i, j, N);
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t w = 0; w < W; ++w) {
      const std::size_t k = i * W + w;
      const double s = obstacle_values[k];
      const double gx = obstacle_gradients[2 * k];
      const double gy = obstacle_gradients[2 * k + 1];
      const double b = (obstacle_gains.empty() ? gamma : obstacle_gains[w] * gamma) * s * s * s;
      const double norm = std::sqrt(gx * gx + gy * gy);
      if (b > norm * vmax * kPruneMargin) continue;
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        if (b < 0.0) infeasible_row = true;  // no gradient inside the obstacle: 0 <= gamma s^3 < 0
        continue;
      }
      Row& row = ws.rows_[count++];
      row.ra = static_cast<std::uint32_t>(i);
      row.rb = row.ra;
      row.pair = false;
      row.ax = -gx / norm;  // grad s . u >= -gamma s^3  <=>  -grad s . u <= gamma s^3
      row.ay = -gy / norm;
      row.b = b / norm;
      row.norm = norm;
      row.index = barrier_obstacle_index(i, w, N, W);
    }
  }
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t k = 0; k < kSpeedFaces; ++k) {
      Row& row = ws.rows_[count++];
      row.ra = static_cast<std::uint32_t>(i);
      row.rb = row.ra;
      row.pair = false;
      row.ax = face_nx[k];
      row.ay = face_ny[k];
      row.b = offset;
      row.norm = 1.0;
      row.index = barrier_speed_index(i, k, N, W);
    }
  }
  ws.row_count_ = count;
  result.candidate_rows = count;
  std::fill(ws.is_active_.begin(), ws.is_active_.begin() + static_cast<std::ptrdiff_t>(count), 0);
  ws.active_count_ = 0;
  std::copy(ws.u_nom_.begin(), ws.u_nom_.end(), ws.u_.begin());

  const int max_iterations = settings.max_iterations > 0 ? settings.max_iterations : static_cast<int>(20 * n + 100);
  QpStatus status = infeasible_row ? QpStatus::Infeasible : QpStatus::Solved;
  int iterations = 0;
  double* u = ws.u_.data();
  double* lam = ws.lambda_.data();
  const double* w = ws.w_.data();
  const double* z = ws.z_.data();

  while (status == QpStatus::Solved) {
    double violation = 0.0;
    const std::size_t p = most_violated(violation);
    if (p == count || violation <= tol) break;
    const Row& row_p = ws.rows_[p];
    double lam_p = 0.0;
    for (;;) {
      if (++iterations > max_iterations) {
        status = QpStatus::IterationLimit;
        break;
      }
      const std::size_t q = ws.active_count_;
      const double znorm = project(row_p);
      // The partial step: the first active multiplier to reach zero.
      double wmax = 0.0;
      for (std::size_t j = 0; j < q; ++j) wmax = std::max(wmax, std::abs(w[j]));
      const double wtol = 1e-14 * std::max(1.0, wmax);
      double t1 = std::numeric_limits<double>::infinity();
      std::size_t l = q;
      for (std::size_t j = 0; j < q; ++j) {
        if (w[j] > wtol) {
          const double t = lam[j] / w[j];
          if (t < t1) {
            t1 = t;
            l = j;
          }
        }
      }
      // With 2N active rows every row depends on them, whatever rounding leaves in z.
      if (znorm <= settings.dependence_tolerance || q == n) {
        if (l == q) {
          status = QpStatus::Infeasible;  // a_p depends on rows that cannot be relaxed
          break;
        }
        for (std::size_t j = 0; j < q; ++j) lam[j] -= t1 * w[j];
        lam_p += t1;
        lam[l] = 0.0;
        drop(l);
        continue;
      }
      const double v = apply(row_p, u) - row_p.b;
      const double t2 = std::max(0.0, v / (znorm * znorm));
      const double t = std::min(t1, t2);
      for (std::size_t k = 0; k < n; ++k) u[k] -= t * z[k];
      for (std::size_t j = 0; j < q; ++j) lam[j] -= t * w[j];
      lam_p += t;
      if (t2 <= t1) {
        add(p, lam_p, znorm);
        break;
      }
      lam[l] = 0.0;
      drop(l);
    }
  }
  result.iterations = iterations;

  if (status == QpStatus::Solved) {
    // Replace the accumulated iterate by the exact KKT point of the active set, if it is at least
    // as good (it always is unless the active rows are nearly dependent).
    double* lam_polished = ws.c_.data();
    double* u_polished = ws.z_.data();
    polish(lam_polished, u_polished);
    double min_lam = 0.0;
    for (std::size_t j = 0; j < ws.active_count_; ++j) min_lam = std::min(min_lam, lam_polished[j]);
    const double viol_polished = max_violation(u_polished);
    const double viol_iterate = max_violation(u);
    if (min_lam >= -tol && viol_polished <= std::max(tol, viol_iterate)) {
      std::copy(u_polished, u_polished + n, u);
      for (std::size_t j = 0; j < ws.active_count_; ++j) lam[j] = std::max(0.0, lam_polished[j]);
      result.max_violation = viol_polished;
    } else {
      result.max_violation = viol_iterate;
    }
    if (result.max_violation > tol) status = QpStatus::Inaccurate;  // reported, not hidden
  } else {
    clamp_robots(settings.octagon, offset, ws.u_);
    result.max_violation = max_violation(u);
  }
  if (!all_finite(ws.u_)) {  // not expected (steps are bounded by 1 / dependence_tolerance); never return NaN
    std::fill(ws.u_.begin(), ws.u_.end(), 0.0);
    if (status == QpStatus::Solved) status = QpStatus::Inaccurate;
    result.max_violation = max_violation(u);
  }
  result.status = status;
  result.active_constraints = ws.active_count_;
  ws.active_out_count_ = ws.active_count_;
  for (std::size_t j = 0; j < ws.active_count_; ++j) {
    const Row& r = ws.rows_[ws.active_[j]];
    ws.active_out_[j] = ActiveConstraint{r.index, lam[j] / r.norm};
  }
  return result;
}

BarrierCertificateResult barrier_certificate(const BarrierCertificateSettings& settings,
                                             std::span<const double> positions, std::span<const double> u_nominal,
                                             std::span<const double> obstacle_values,
                                             std::span<const double> obstacle_gradients,
                                             BarrierCertificateWorkspace& workspace, std::span<double> u) {
  return barrier_certificate(settings, positions, u_nominal, obstacle_values, obstacle_gradients, {}, workspace, u);
}

BarrierCertificateResult barrier_certificate(const BarrierCertificateSettings& settings,
                                             std::span<const double> positions, std::span<const double> u_nominal,
                                             std::span<const double> obstacle_values,
                                             std::span<const double> obstacle_gradients,
                                             std::span<const double> obstacle_gains,
                                             BarrierCertificateWorkspace& workspace, std::span<double> u) {
  const std::size_t N = workspace.robots();
  const std::size_t W = workspace.obstacles();
  if (positions.size() != 2 * N || u_nominal.size() != 2 * N || u.size() != 2 * N || obstacle_values.size() != N * W ||
      obstacle_gradients.size() != 2 * N * W || (!obstacle_gains.empty() && obstacle_gains.size() != W))
    throw std::invalid_argument("barrier_certificate: span sizes do not match the workspace");
  for (double c : obstacle_gains) {
    if (!positive_finite(c)) throw std::invalid_argument("barrier_certificate: an obstacle gain is not positive");
  }
  if (!positive_finite(settings.gamma) || !positive_finite(settings.max_speed_mps) ||
      !std::isfinite(settings.safety_radius_m) || settings.safety_radius_m < 0.0 ||
      !positive_finite(settings.tolerance) || !positive_finite(settings.dependence_tolerance))
    throw std::invalid_argument("barrier_certificate: invalid settings");
  BarrierCertificateSolver solver{workspace, 2 * N};
  return solver.solve(settings, positions, u_nominal, obstacle_values, obstacle_gradients, obstacle_gains, u);
}

}  // namespace hybridnav::controller
