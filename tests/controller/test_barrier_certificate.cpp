// The barrier-certificate QP: KKT conditions on random instances, agreement with a brute-force
// active-set enumeration, infeasibility, symmetry, the speed limit, allocations, and a closed-loop
// antipodal swap.

#include "allocation_counter.hpp"
#include "controller/barrier_certificate.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

using namespace hybridnav;
using namespace hybridnav::controller;

namespace {

// One instance: N robots, W obstacles given by values and oriented gradients at each robot.
struct Instance {
  std::size_t robots{0};
  std::size_t obstacles{0};
  std::vector<double> x, u_nom, s, grad;
};

// The QP's rows A u <= b, built straight from the problem statement in the documented numbering.
struct DenseRows {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

DenseRows dense_rows(const BarrierCertificateSettings& st, const Instance& in) {
  const std::size_t N = in.robots, W = in.obstacles;
  const std::size_t M = barrier_constraint_count(N, W);
  DenseRows d{Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(M), static_cast<Eigen::Index>(2 * N)),
              Eigen::VectorXd::Zero(static_cast<Eigen::Index>(M))};
  auto A = [&](std::size_t r, std::size_t c) -> double& {
    return d.A(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  };
  auto b = [&](std::size_t r) -> double& { return d.b(static_cast<Eigen::Index>(r)); };
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t j = i + 1; j < N; ++j) {
      const std::size_t r = barrier_pair_index(i, j, N);
      const double dx = in.x[2 * i] - in.x[2 * j], dy = in.x[2 * i + 1] - in.x[2 * j + 1];
      const double h = dx * dx + dy * dy - st.safety_radius_m * st.safety_radius_m;
      A(r, 2 * i) = -2 * dx;
      A(r, 2 * i + 1) = -2 * dy;
      A(r, 2 * j) = 2 * dx;
      A(r, 2 * j + 1) = 2 * dy;
      b(r) = st.gamma * h * h * h;
    }
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t w = 0; w < W; ++w) {
      const std::size_t r = barrier_obstacle_index(i, w, N, W);
      const std::size_t k = i * W + w;
      A(r, 2 * i) = -in.grad[2 * k];
      A(r, 2 * i + 1) = -in.grad[2 * k + 1];
      b(r) = st.gamma * in.s[k] * in.s[k] * in.s[k];
    }
  for (std::size_t i = 0; i < N; ++i)
    for (std::size_t k = 0; k < 8; ++k) {
      const std::size_t r = barrier_speed_index(i, k, N, W);
      const double a = static_cast<double>(k) * std::numbers::pi / 4 + std::numbers::pi / 8;
      A(r, 2 * i) = std::cos(a);
      A(r, 2 * i + 1) = std::sin(a);
      b(r) = st.max_speed_mps * std::cos(std::numbers::pi / 8);
    }
  return d;
}

struct Kkt {
  double stationarity{0}, primal{0}, dual{0}, complementarity{0};
};

// KKT residuals of (u, multipliers of the active rows) for the rows built above.
Kkt kkt(const DenseRows& rows, const Instance& in, std::span<const double> u,
        std::span<const ActiveConstraint> active) {
  const Eigen::Index n = static_cast<Eigen::Index>(2 * in.robots);
  Eigen::VectorXd uu(n), u0(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    uu(k) = u[static_cast<std::size_t>(k)];
    u0(k) = in.u_nom[static_cast<std::size_t>(k)];
  }
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(rows.b.size());
  for (const ActiveConstraint& a : active) lambda(static_cast<Eigen::Index>(a.index)) = a.multiplier;
  const Eigen::VectorXd slack = rows.A * uu - rows.b;
  Kkt r;
  r.stationarity = (uu - u0 + rows.A.transpose() * lambda).cwiseAbs().maxCoeff();
  r.primal = std::max(0.0, slack.maxCoeff());
  r.dual = std::max(0.0, -lambda.minCoeff());
  r.complementarity = (lambda.array() * slack.array()).abs().maxCoeff();
  return r;
}

// Obstacles of the random instances: a wall s = y - y_wall (gradient (0, 1)) and a disc
// s = |x - c|^2 - R^2 (gradient 2 (x - c)).
constexpr double kWallY = -0.6;
constexpr double kDiscX = 0.5, kDiscY = 0.4, kDiscR = 0.15;

void fill_obstacles(Instance& in) {
  in.s.assign(in.robots * in.obstacles, 0.0);
  in.grad.assign(2 * in.robots * in.obstacles, 0.0);
  for (std::size_t i = 0; i < in.robots; ++i) {
    const double px = in.x[2 * i], py = in.x[2 * i + 1];
    for (std::size_t w = 0; w < in.obstacles; ++w) {
      const std::size_t k = i * in.obstacles + w;
      if (w == 0) {
        in.s[k] = py - kWallY;
        in.grad[2 * k] = 0.0;
        in.grad[2 * k + 1] = 1.0;
      } else {
        in.s[k] = (px - kDiscX) * (px - kDiscX) + (py - kDiscY) * (py - kDiscY) - kDiscR * kDiscR;
        in.grad[2 * k] = 2 * (px - kDiscX);
        in.grad[2 * k + 1] = 2 * (py - kDiscY);
      }
    }
  }
}

// Random robots in [-half, half]^2 with pair distances above r + gap and outside the obstacles,
// and random nominal velocities up to speed (many of them aimed at a neighbour).
Instance random_instance(std::mt19937& rng, std::size_t N, std::size_t W, double half, double speed,
                         const BarrierCertificateSettings& st) {
  std::uniform_real_distribution<double> pos(-half, half), unit(-1.0, 1.0), gap(0.002, 0.05);
  Instance in;
  in.robots = N;
  in.obstacles = W;
  in.x.assign(2 * N, 0.0);
  for (std::size_t i = 0; i < N; ++i) {
    for (int attempt = 0;; ++attempt) {
      REQUIRE(attempt < 100000);
      const double px = pos(rng), py = pos(rng);
      const double g = gap(rng);
      bool ok = py - kWallY > 0.01 || W == 0;
      if (W > 1)
        ok = ok && (px - kDiscX) * (px - kDiscX) + (py - kDiscY) * (py - kDiscY) > (kDiscR + 0.01) * (kDiscR + 0.01);
      for (std::size_t j = 0; ok && j < i; ++j)
        ok = std::hypot(px - in.x[2 * j], py - in.x[2 * j + 1]) > st.safety_radius_m + g;
      if (ok) {
        in.x[2 * i] = px;
        in.x[2 * i + 1] = py;
        break;
      }
    }
  }
  in.u_nom.assign(2 * N, 0.0);
  for (std::size_t i = 0; i < N; ++i) {
    if (N > 1 && unit(rng) > 0.0) {
      std::size_t j = (i + 1 + static_cast<std::size_t>((unit(rng) + 1.0) * 0.5 * static_cast<double>(N - 2))) % N;
      if (j == i) j = (i + 1) % N;
      const double dx = in.x[2 * j] - in.x[2 * i], dy = in.x[2 * j + 1] - in.x[2 * i + 1];
      const double d = std::hypot(dx, dy);
      const double m = speed * (0.5 + 0.5 * (unit(rng) + 1.0) * 0.5);
      in.u_nom[2 * i] = m * dx / d;
      in.u_nom[2 * i + 1] = m * dy / d;
    } else {
      in.u_nom[2 * i] = speed * unit(rng);
      in.u_nom[2 * i + 1] = speed * unit(rng);
    }
  }
  fill_obstacles(in);
  return in;
}

BarrierCertificateResult solve(const BarrierCertificateSettings& st, const Instance& in,
                               BarrierCertificateWorkspace& ws, std::vector<double>& u) {
  u.assign(2 * in.robots, 0.0);
  return barrier_certificate(st, in.x, in.u_nom, in.s, in.grad, ws, u);
}

// Brute force: every subset of at most max_size rows with a nonsingular Gram matrix, smallest
// first; the first whose equality-constrained projection of u_nom has lambda >= 0 and satisfies
// every row is the (unique) optimum. Returns false if none is found.
bool brute_force(const DenseRows& rows, const Instance& in, std::size_t max_size, Eigen::VectorXd& u_out) {
  const Eigen::Index M = rows.b.size();
  const Eigen::Index n = static_cast<Eigen::Index>(2 * in.robots);
  Eigen::VectorXd u0(n);
  for (Eigen::Index k = 0; k < n; ++k) u0(k) = in.u_nom[static_cast<std::size_t>(k)];
  const double scale = 1.0;
  std::vector<Eigen::Index> subset;
  for (std::size_t size = 0; size <= max_size; ++size) {
    subset.assign(size, 0);
    for (std::size_t k = 0; k < size; ++k) subset[k] = static_cast<Eigen::Index>(k);
    if (static_cast<Eigen::Index>(size) > M) break;
    for (;;) {
      const Eigen::Index q = static_cast<Eigen::Index>(size);
      Eigen::MatrixXd As(q, n);
      Eigen::VectorXd bs(q);
      for (Eigen::Index k = 0; k < q; ++k) {
        As.row(k) = rows.A.row(subset[static_cast<std::size_t>(k)]);
        bs(k) = rows.b(subset[static_cast<std::size_t>(k)]);
      }
      bool candidate = true;
      Eigen::VectorXd u = u0;
      if (q > 0) {
        Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As.transpose());
        qr.setThreshold(1e-9);
        if (qr.rank() < q) candidate = false;
        if (candidate) {
          const Eigen::MatrixXd G = As * As.transpose();
          const Eigen::VectorXd lambda = G.ldlt().solve(As * u0 - bs);
          if (lambda.minCoeff() < -1e-12) candidate = false;
          u = u0 - As.transpose() * lambda;
        }
      }
      if (candidate && (rows.A * u - rows.b).maxCoeff() <= 1e-11 * scale) {
        u_out = u;
        return true;
      }
      // Next combination.
      std::size_t k = size;
      while (k > 0 && subset[k - 1] == M - static_cast<Eigen::Index>(size - k) - 1) --k;
      if (k == 0) break;
      ++subset[k - 1];
      for (std::size_t m = k; m < size; ++m) subset[m] = subset[m - 1] + 1;
    }
  }
  return false;
}

double min_pair_distance(const std::vector<double>& x) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; 2 * i < x.size(); ++i)
    for (std::size_t j = i + 1; 2 * j < x.size(); ++j)
      d = std::min(d, std::hypot(x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]));
  return d;
}

}  // namespace

TEST_CASE("barrier certificate: numbering and the speed octagon", "[barrier_certificate]") {
  CHECK(barrier_pair_count(0) == 0);
  CHECK(barrier_pair_count(1) == 0);
  CHECK(barrier_pair_count(5) == 10);
  std::size_t expected = 0;
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = i + 1; j < 5; ++j) CHECK(barrier_pair_index(i, j, 5) == expected++);
  CHECK(barrier_obstacle_index(0, 0, 5, 2) == 10);
  CHECK(barrier_obstacle_index(4, 1, 5, 2) == 19);
  CHECK(barrier_speed_index(0, 0, 5, 2) == 20);
  CHECK(barrier_speed_index(4, 7, 5, 2) == barrier_constraint_count(5, 2) - 1);
  BarrierCertificateSettings st;
  for (std::size_t k = 0; k < kSpeedFaces; ++k) {
    double nx = 0, ny = 0;
    speed_face_normal(k, nx, ny);
    const double a = static_cast<double>(k) * std::numbers::pi / 4 + std::numbers::pi / 8;
    CHECK(nx == Approx(std::cos(a)).margin(1e-15));
    CHECK(ny == Approx(std::sin(a)).margin(1e-15));
    // The vertex between faces k and k+1 is at distance v_max, on angle (k + 1) pi/4.
    const double va = static_cast<double>(k + 1) * std::numbers::pi / 4;
    const double vx = st.max_speed_mps * std::cos(va), vy = st.max_speed_mps * std::sin(va);
    CHECK(nx * vx + ny * vy == Approx(speed_face_offset(st)).margin(1e-15));
  }
  // The clamp scales radially into the octagon and leaves inner velocities alone.
  std::vector<double> u = {1.0, 0.0, 0.05, -0.03, -0.3, -0.3};
  clamp_to_speed_limit(st, u);
  CHECK(u[0] == Approx(st.max_speed_mps).margin(1e-15));  // a vertex direction
  CHECK(u[1] == 0.0);
  CHECK(u[2] == 0.05);
  CHECK(u[3] == -0.03);
  CHECK(u[4] == Approx(-st.max_speed_mps / std::sqrt(2.0)).margin(1e-15));  // the diagonal vertex
  CHECK(u[5] == Approx(-st.max_speed_mps / std::sqrt(2.0)).margin(1e-15));
  std::vector<double> v = {0.3 * std::cos(std::numbers::pi / 8), 0.3 * std::sin(std::numbers::pi / 8)};
  clamp_to_speed_limit(st, v);  // a face direction: |u| = v_max cos(pi/8)
  CHECK(std::hypot(v[0], v[1]) == Approx(speed_face_offset(st)).margin(1e-15));
}

TEST_CASE("barrier certificate: KKT conditions on random instances", "[barrier_certificate]") {
  std::mt19937 rng(20240611);
  const BarrierCertificateSettings st;
  int solved = 0, with_pair_active = 0, with_speed_active = 0, with_obstacle_active = 0, max_active = 0;
  for (std::size_t N = 2; N <= 8; ++N) {
    for (std::size_t W : {0u, 1u, 2u}) {
      BarrierCertificateWorkspace ws(N, W);
      std::vector<double> u;
      for (int trial = 0; trial < 60; ++trial) {
        const double half = 0.25 + 0.05 * static_cast<double>(N);
        const double speed = trial % 3 == 0 ? 0.6 : 0.2;
        const Instance in = random_instance(rng, N, W, half, speed, st);
        const BarrierCertificateResult r = solve(st, in, ws, u);
        INFO("N = " << N << ", W = " << W << ", trial " << trial << ", status " << to_string(r.status));
        REQUIRE(r.status == QpStatus::Solved);
        ++solved;
        const DenseRows rows = dense_rows(st, in);
        const Kkt k = kkt(rows, in, u, ws.active());
        CHECK(k.stationarity <= 1e-9);
        CHECK(k.primal <= 1e-9);
        CHECK(k.dual == 0.0);
        CHECK(k.complementarity <= 1e-9);
        CHECK(r.active_constraints == ws.active().size());
        CHECK(r.max_violation <= 1e-9);
        max_active = std::max(max_active, static_cast<int>(r.active_constraints));
        bool pair = false, speed_row = false, obstacle = false;
        for (const ActiveConstraint& a : ws.active()) {
          pair = pair || a.index < barrier_pair_count(N);
          obstacle = obstacle || (a.index >= barrier_pair_count(N) && a.index < barrier_speed_index(0, 0, N, W));
          speed_row = speed_row || a.index >= barrier_speed_index(0, 0, N, W);
        }
        with_pair_active += pair;
        with_speed_active += speed_row;
        with_obstacle_active += obstacle;
      }
    }
  }
  // The instances exercise every kind of row.
  CHECK(solved == 7 * 3 * 60);
  CHECK(with_pair_active > 200);
  CHECK(with_speed_active > 200);
  CHECK(with_obstacle_active > 20);
  CHECK(max_active >= 8);
}

TEST_CASE("barrier certificate: agrees with brute-force active-set enumeration at N = 3", "[barrier_certificate]") {
  std::mt19937 rng(7);
  const BarrierCertificateSettings st;
  BarrierCertificateWorkspace ws(3, 1);
  std::vector<double> u;
  int nontrivial = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Instance in = random_instance(rng, 3, 1, 0.3, trial % 2 ? 0.5 : 0.25, st);
    const BarrierCertificateResult r = solve(st, in, ws, u);
    REQUIRE(r.status == QpStatus::Solved);
    const DenseRows rows = dense_rows(st, in);
    Eigen::VectorXd reference;
    INFO("trial " << trial);
    REQUIRE(brute_force(rows, in, 6, reference));
    double diff = 0.0;
    for (std::size_t k = 0; k < 6; ++k) diff = std::max(diff, std::abs(u[k] - reference(static_cast<Eigen::Index>(k))));
    CHECK(diff <= 1e-9);
    nontrivial += r.active_constraints >= 2;
  }
  CHECK(nontrivial >= 10);
}

TEST_CASE("barrier certificate: dependent rows (collinear robots, the speed octagon's vertices)",
          "[barrier_certificate]") {
  // Three robots on a line: the three pair rows are linearly dependent. Two squeezed against the
  // third from both sides, with speed-limited nominals.
  const BarrierCertificateSettings st;
  for (double offset : {0.0, 1e-9, 1e-6, 1e-3}) {
    Instance in;
    in.robots = 3;
    in.x = {-0.17, 0.0, 0.0, offset, 0.17, 0.0};
    in.u_nom = {0.2, 0.0, 0.0, 0.0, -0.2, 0.0};
    BarrierCertificateWorkspace ws(3, 0);
    std::vector<double> u;
    const BarrierCertificateResult r = solve(st, in, ws, u);
    INFO("offset " << offset);
    REQUIRE(r.status == QpStatus::Solved);
    const Kkt k = kkt(dense_rows(st, in), in, u, ws.active());
    CHECK(k.stationarity <= 1e-9);
    CHECK(k.primal <= 1e-9);
    CHECK(k.complementarity <= 1e-9);
    CHECK(r.active_constraints <= 6);
  }
  // Exact lattices just wider than r: many collinear triples and rows, robots pushed together.
  for (std::size_t side : {3u, 4u}) {
    for (double spacing : {0.1500001, 0.151, 0.16}) {
      Instance in;
      in.robots = side * side;
      in.x.resize(2 * in.robots);
      in.u_nom.resize(2 * in.robots);
      const double centre = 0.5 * static_cast<double>(side - 1) * spacing;
      for (std::size_t a = 0; a < side; ++a)
        for (std::size_t b = 0; b < side; ++b) {
          const std::size_t i = a * side + b;
          in.x[2 * i] = static_cast<double>(a) * spacing;
          in.x[2 * i + 1] = static_cast<double>(b) * spacing;
          in.u_nom[2 * i] = centre - in.x[2 * i];
          in.u_nom[2 * i + 1] = centre - in.x[2 * i + 1] + (i % 2 ? 0.1 : -0.1);
        }
      BarrierCertificateWorkspace ws(in.robots, 0);
      std::vector<double> u;
      const BarrierCertificateResult r = solve(st, in, ws, u);
      INFO("lattice " << side << " x " << side << ", spacing " << spacing);
      REQUIRE(r.status == QpStatus::Solved);
      const Kkt k = kkt(dense_rows(st, in), in, u, ws.active());
      CHECK(k.stationarity <= 1e-9);
      CHECK(k.primal <= 1e-9);
      CHECK(k.complementarity <= 1e-9);
      CHECK(r.active_constraints <= 2 * in.robots);
      CHECK(r.active_constraints >= side);
    }
  }
  // A nominal far outside the octagon along a vertex direction: two faces active at the vertex.
  Instance in;
  in.robots = 1;
  in.x = {0.0, 0.0};
  in.u_nom = {3.0, 0.0};
  BarrierCertificateWorkspace ws(1, 0);
  std::vector<double> u;
  const BarrierCertificateResult r = solve(st, in, ws, u);
  REQUIRE(r.status == QpStatus::Solved);
  CHECK(u[0] == Approx(st.max_speed_mps).margin(1e-12));
  CHECK(u[1] == Approx(0.0).margin(1e-12));
  CHECK(r.active_constraints == 2);
  const Kkt k = kkt(dense_rows(st, in), in, u, ws.active());
  CHECK(k.stationarity <= 1e-9);
  CHECK(k.complementarity <= 1e-9);
}

TEST_CASE("barrier certificate: infeasible instances are reported, with a defined u", "[barrier_certificate]") {
  const BarrierCertificateSettings st;
  std::vector<double> u;
  {
    // Robot 0 inside two obstacles whose barriers push it both ways: u_x >= 0.1 and u_x <= -0.1.
    Instance in;
    in.robots = 2;
    in.obstacles = 2;
    in.x = {0.0, 0.0, 1.0, 0.0};
    in.u_nom = {0.05, 0.0, 0.0, 0.1};
    in.s = {-0.1, -0.1, 1.0, 1.0};
    in.grad = {1.0, 0.0, -1.0, 0.0, 1.0, 0.0, -1.0, 0.0};
    BarrierCertificateWorkspace ws(2, 2);
    const BarrierCertificateResult r = solve(st, in, ws, u);
    CHECK(r.status == QpStatus::Infeasible);
    CHECK(r.max_violation > 0.05);
    for (double v : u) CHECK(std::isfinite(v));
    for (std::size_t i = 0; i < 2; ++i) CHECK(std::hypot(u[2 * i], u[2 * i + 1]) <= st.max_speed_mps * (1 + 1e-12));
  }
  {
    // One obstacle asking for u_x >= 0.8 > v_max: infeasible together with the speed limit.
    Instance in;
    in.robots = 1;
    in.obstacles = 1;
    in.x = {0.0, 0.0};
    in.u_nom = {0.0, 0.0};
    in.s = {-0.2};
    in.grad = {1.0, 0.0};
    BarrierCertificateWorkspace ws(1, 1);
    const BarrierCertificateResult r = solve(st, in, ws, u);
    CHECK(r.status == QpStatus::Infeasible);
    CHECK(std::isfinite(u[0]));
    CHECK(std::isfinite(u[1]));
  }
  {
    // Coincident robots: the pair row is 0 <= gamma (-r^2)^3 < 0.
    Instance in;
    in.robots = 2;
    in.x = {0.3, 0.3, 0.3, 0.3};
    in.u_nom = {0.1, 0.0, 0.0, 0.0};
    BarrierCertificateWorkspace ws(2, 0);
    const BarrierCertificateResult r = solve(st, in, ws, u);
    CHECK(r.status == QpStatus::Infeasible);
    for (double v : u) CHECK(std::isfinite(v));
  }
  {
    // Robots already closer than r (h < 0) but apart: feasible, they must separate.
    Instance in;
    in.robots = 2;
    in.x = {-0.05, 0.0, 0.05, 0.0};
    in.u_nom = {0.1, 0.0, -0.1, 0.0};
    BarrierCertificateWorkspace ws(2, 0);
    const BarrierCertificateResult r = solve(st, in, ws, u);
    REQUIRE(r.status == QpStatus::Solved);
    CHECK(u[0] - u[2] < 0.0);
    const Kkt k = kkt(dense_rows(st, in), in, u, ws.active());
    CHECK(k.stationarity <= 1e-9);
    CHECK(k.primal <= 1e-9);
  }
}

TEST_CASE("barrier certificate: non-finite data and wrong sizes", "[barrier_certificate]") {
  BarrierCertificateSettings st;
  BarrierCertificateWorkspace ws(2, 1);
  std::vector<double> x = {0.0, 0.0, 1.0, 0.0}, u0 = {0.1, 0.0, -0.1, 0.0}, s = {1.0, 1.0}, g = {0.0, 1.0, 0.0, 1.0};
  std::vector<double> u(4, 7.0);
  x[1] = std::numeric_limits<double>::quiet_NaN();
  BarrierCertificateResult r = barrier_certificate(st, x, u0, s, g, ws, u);
  CHECK(r.status == QpStatus::InvalidInput);
  for (double v : u) CHECK(v == 0.0);
  x[1] = 0.0;
  g[3] = std::numeric_limits<double>::infinity();
  r = barrier_certificate(st, x, u0, s, g, ws, u);
  CHECK(r.status == QpStatus::InvalidInput);
  g[3] = 1.0;
  r = barrier_certificate(st, x, u0, s, g, ws, u);
  CHECK(r.status == QpStatus::Solved);
  std::vector<double> short_u(3);
  CHECK_THROWS_AS(barrier_certificate(st, x, u0, s, g, ws, short_u), std::invalid_argument);
  st.gamma = -1.0;
  CHECK_THROWS_AS(barrier_certificate(st, x, u0, s, g, ws, u), std::invalid_argument);
  // u may alias u_nominal.
  st = BarrierCertificateSettings{};
  std::vector<double> inout = u0;
  r = barrier_certificate(st, x, inout, s, g, ws, inout);
  CHECK(r.status == QpStatus::Solved);
  CHECK(inout == u);
}

TEST_CASE("barrier certificate: a head-on pair is symmetric with its pair row active", "[barrier_certificate]") {
  const BarrierCertificateSettings st;
  for (double y_offset : {0.0, 0.02}) {
    Instance in;
    in.robots = 2;
    in.x = {-0.1, -y_offset, 0.1, y_offset};
    in.u_nom = {0.15, 0.0, -0.15, 0.0};
    BarrierCertificateWorkspace ws(2, 0);
    std::vector<double> u;
    const BarrierCertificateResult r = solve(st, in, ws, u);
    REQUIRE(r.status == QpStatus::Solved);
    // Point symmetry about the origin: u_1 = -u_0.
    CHECK(u[0] == Approx(-u[2]).margin(1e-15));
    CHECK(u[1] == Approx(-u[3]).margin(1e-15));
    REQUIRE(ws.active().size() == 1);
    CHECK(ws.active()[0].index == barrier_pair_index(0, 1, 2));
    CHECK(ws.active()[0].multiplier > 0.0);
    // The pair row holds with equality: -2 d (u_0 - u_1) = gamma h^3.
    const double dx = -0.2, dy = -2 * y_offset;
    const double h = dx * dx + dy * dy - 0.15 * 0.15;
    CHECK(-2 * (dx * (u[0] - u[2]) + dy * (u[1] - u[3])) == Approx(st.gamma * h * h * h).epsilon(1e-12));
    if (y_offset == 0.0) {
      CHECK(u[1] == 0.0);
      // The closed form: u_0x = (0.15 - 0.3 + gamma h^3 / 0.4) / 2 ... = gamma h^3 / 0.8.
      CHECK(u[0] == Approx(st.gamma * h * h * h / 0.8).epsilon(1e-12));
    } else {
      CHECK(std::abs(u[1]) > 1e-4);  // they veer sideways
    }
  }
}

TEST_CASE("barrier certificate: the speed limit holds", "[barrier_certificate]") {
  std::mt19937 rng(99);
  BarrierCertificateSettings st;
  st.max_speed_mps = 0.3;
  BarrierCertificateWorkspace ws(6, 1);
  std::vector<double> u;
  double fastest = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Instance in = random_instance(rng, 6, 1, 0.8, 2.0, st);
    const BarrierCertificateResult r = solve(st, in, ws, u);
    REQUIRE(r.status == QpStatus::Solved);
    for (std::size_t i = 0; i < 6; ++i) {
      const double speed = std::hypot(u[2 * i], u[2 * i + 1]);
      CHECK(speed <= st.max_speed_mps * (1 + 1e-12));
      for (std::size_t k = 0; k < 8; ++k) {
        double nx = 0, ny = 0;
        speed_face_normal(k, nx, ny);
        CHECK(nx * u[2 * i] + ny * u[2 * i + 1] <= speed_face_offset(st) + 1e-12);
      }
      fastest = std::max(fastest, speed);
    }
  }
  CHECK(fastest > 0.9 * st.max_speed_mps);  // the limit was reached
}

TEST_CASE("barrier certificate: no heap allocation per call", "[barrier_certificate][alloc]") {
  if (!test::allocation_counting_available()) {
    WARN("allocation counting is not available in sanitizer builds");
    return;
  }
  std::mt19937 rng(3);
  const BarrierCertificateSettings st;
  for (std::size_t N : {3u, 20u}) {
    std::vector<Instance> instances;
    for (int k = 0; k < 20; ++k) instances.push_back(random_instance(rng, N, 2, 0.6, 0.4, st));
    BarrierCertificateWorkspace ws(N, 2);
    std::vector<double> u(2 * N);
    std::size_t active = 0;
    test::AllocationCounter counter;
    for (const Instance& in : instances) {
      const BarrierCertificateResult r = barrier_certificate(st, in.x, in.u_nom, in.s, in.grad, ws, u);
      active += r.active_constraints;
    }
    CHECK(counter.count() == 0);
    CHECK(active > 0);
  }
}

TEST_CASE("barrier certificate: closed-loop antipodal swap of 8 robots", "[barrier_certificate][closed_loop]") {
  // x += u T with u the certified clamp(k (goal - x)). The discrete step is safe up to rounding:
  // h(x + T du) = h + 2 T d.du + T^2 |du|^2 >= h - T gamma h^3 = h (1 - T gamma h^2) > 0 while
  // h < 1 / sqrt(T gamma) = 0.55 m^2, and from larger h one step (|du| T <= 2 v_max T = 1.3 cm)
  // cannot reach h = 0. So the tolerance on the distance is only the solver's: 1e-9 m.
  // The perfectly symmetric swap deadlocks at the centre (all robots stop on a ring, every pair
  // row balanced); the initial positions are perturbed by up to 1 cm to break the symmetry.
  const BarrierCertificateSettings st;
  constexpr std::size_t N = 8;
  constexpr double T = 0.033, gain = 1.0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<double> x(2 * N), goal(2 * N), u_nom(2 * N), u(2 * N);
  for (std::size_t i = 0; i < N; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / N;
    x[2 * i] = 0.8 * std::cos(a) + jitter(rng);
    x[2 * i + 1] = 0.8 * std::sin(a) + jitter(rng);
    goal[2 * i] = -0.8 * std::cos(a);
    goal[2 * i + 1] = -0.8 * std::sin(a);
  }
  BarrierCertificateWorkspace ws(N, 0);
  double closest = min_pair_distance(x);
  double arrival = -1.0;
  int failures = 0, ticks_with_pair_active = 0;
  for (int tick = 0; tick * T < 60.0; ++tick) {
    double worst = 0.0;
    for (std::size_t k = 0; k < 2 * N; ++k) u_nom[k] = gain * (goal[k] - x[k]);
    for (std::size_t i = 0; i < N; ++i) worst = std::max(worst, std::hypot(u_nom[2 * i], u_nom[2 * i + 1]) / gain);
    if (worst < 0.05) {
      arrival = tick * T;
      break;
    }
    clamp_to_speed_limit(st, u_nom);
    const BarrierCertificateResult r = barrier_certificate(st, x, u_nom, {}, {}, ws, u);
    failures += r.status != QpStatus::Solved;
    for (const ActiveConstraint& a : ws.active()) {
      if (a.index < barrier_pair_count(N)) {
        ++ticks_with_pair_active;
        break;
      }
    }
    for (std::size_t k = 0; k < 2 * N; ++k) x[k] += u[k] * T;
    closest = std::min(closest, min_pair_distance(x));
  }
  CHECK(failures == 0);
  CHECK(closest >= st.safety_radius_m - 1e-9);
  CHECK(closest < st.safety_radius_m + 0.08);  // they did come close
  CHECK(ticks_with_pair_active > 100);         // and the certificate steered them
  INFO("arrival " << arrival << " s, closest " << closest << " m, ticks with a pair row active "
                  << ticks_with_pair_active);
  CHECK(arrival > 0.0);
  CHECK(arrival < 60.0);
}
