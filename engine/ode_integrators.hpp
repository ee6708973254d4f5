#pragma once
// Explicit integrators for the kinematic mode: Dormand-Prince 5(4) with error control and
// Hairer's dense output, and classical RK4 with a fixed step and cubic Hermite interpolation.
// Both expose the same interface: try a step, then interpolate anywhere inside the last one.

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

namespace hybridnav::engine {

/// The right-hand side dx/dt = rhs(t, x).
using OdeRhs = std::function<void(double t, std::span<const double> x, std::span<double> dxdt)>;

/// Dormand-Prince 5(4), first same as last, local extrapolation, dense output of order 4.
class DormandPrince54 {
 public:
  DormandPrince54(std::size_t n, double rel_tol, double abs_tol, double max_step)
      : n_(n),
        rtol_(rel_tol),
        atol_(abs_tol),
        hmax_(max_step),
        k_(7, std::vector<double>(n)),
        y_(n),
        ynew_(n),
        rc_(5, std::vector<double>(n)) {}

  /// Starts (or restarts, after a jump) at (t, x).
  void reset(const OdeRhs& f, double t, std::span<const double> x) {
    std::copy(x.begin(), x.end(), y_.begin());
    t_ = t;
    f(t_, y_, k_[0]);
  }

  /// Tries one step of size h (clamped to max_step); returns true when accepted, and proposes the
  /// next size in h either way. On acceptance t() and state() move to the step's end.
  bool try_step(const OdeRhs& f, double& h) {
    h = std::min(h, hmax_);
    static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
    static constexpr double a21 = 1.0 / 5;
    static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
    static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                            a65 = -5103.0 / 18656;
    static constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                            a76 = 11.0 / 84;
    static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                            e6 = 22.0 / 525, e7 = -1.0 / 40;
    static constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                            d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                            d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;
    auto& k1 = k_[0];
    auto& k2 = k_[1];
    auto& k3 = k_[2];
    auto& k4 = k_[3];
    auto& k5 = k_[4];
    auto& k6 = k_[5];
    auto& k7 = k_[6];
    for (std::size_t i = 0; i < n_; ++i) ynew_[i] = y_[i] + h * a21 * k1[i];
    f(t_ + c2 * h, ynew_, k2);
    for (std::size_t i = 0; i < n_; ++i) ynew_[i] = y_[i] + h * (a31 * k1[i] + a32 * k2[i]);
    f(t_ + c3 * h, ynew_, k3);
    for (std::size_t i = 0; i < n_; ++i) ynew_[i] = y_[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    f(t_ + c4 * h, ynew_, k4);
    for (std::size_t i = 0; i < n_; ++i) {
      ynew_[i] = y_[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    }
    f(t_ + c5 * h, ynew_, k5);
    for (std::size_t i = 0; i < n_; ++i) {
      ynew_[i] = y_[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    }
    f(t_ + h, ynew_, k6);
    for (std::size_t i = 0; i < n_; ++i) {
      ynew_[i] = y_[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
    }
    f(t_ + h, ynew_, k7);
    double err = 0.0;
    bool finite = true;
    for (std::size_t i = 0; i < n_; ++i) {
      const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double sc = atol_ + rtol_ * std::max(std::abs(y_[i]), std::abs(ynew_[i]));
      err += (e / sc) * (e / sc);
      finite = finite && std::isfinite(ynew_[i]) && std::isfinite(k7[i]);
    }
    err = std::sqrt(err / static_cast<double>(std::max<std::size_t>(n_, 1)));
    if (!finite || !std::isfinite(err)) {
      h *= 0.1;
      return false;
    }
    const double fac = err == 0.0 ? 10.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 10.0);
    if (err > 1.0) {
      h *= std::min(fac, 1.0);
      return false;
    }
    // Dense output coefficients.
    for (std::size_t i = 0; i < n_; ++i) {
      const double ydiff = ynew_[i] - y_[i];
      const double bspl = h * k1[i] - ydiff;
      rc_[0][i] = y_[i];
      rc_[1][i] = ydiff;
      rc_[2][i] = bspl;
      rc_[3][i] = ydiff - h * k7[i] - bspl;
      rc_[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
    }
    t_old_ = t_;
    h_last_ = h;
    t_ += h;
    std::swap(y_, ynew_);
    std::swap(k1, k7);  // FSAL
    h *= fac;
    return true;
  }

  /// State at theta in [0, 1] of the last accepted step (t_old + theta h).
  void interpolate(double theta, std::span<double> out) const {
    const double t1 = 1.0 - theta;
    for (std::size_t i = 0; i < n_; ++i) {
      out[i] = rc_[0][i] + theta * (rc_[1][i] + t1 * (rc_[2][i] + theta * (rc_[3][i] + t1 * rc_[4][i])));
    }
  }

  double t() const { return t_; }
  double step_start() const { return t_old_; }
  double last_step() const { return h_last_; }
  std::span<const double> state() const { return y_; }

 private:
  std::size_t n_;
  double rtol_, atol_, hmax_;
  std::vector<std::vector<double>> k_;
  std::vector<double> y_, ynew_;
  std::vector<std::vector<double>> rc_;
  double t_{0.0}, t_old_{0.0}, h_last_{0.0};
};

/// Classical RK4 with a fixed step; cubic Hermite interpolation inside a step.
class FixedStepRk4 {
 public:
  FixedStepRk4(std::size_t n, double step)
      : n_(n), step_(step), k_(4, std::vector<double>(n)), y_(n), y0_(n), f0_(n), f1_(n), tmp_(n) {}

  void reset(const OdeRhs& f, double t, std::span<const double> x) {
    std::copy(x.begin(), x.end(), y_.begin());
    t_ = t;
    f(t_, y_, f1_);
  }

  /// One RK4 step of min(h, step); always accepted (returns false only on a non-finite state).
  bool try_step(const OdeRhs& f, double& h) {
    const double dt = std::min(h, step_);
    y0_ = y_;
    f0_ = f1_;
    auto& k1 = f0_;
    auto& k2 = k_[1];
    auto& k3 = k_[2];
    auto& k4 = k_[3];
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = y0_[i] + 0.5 * dt * k1[i];
    f(t_ + 0.5 * dt, tmp_, k2);
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = y0_[i] + 0.5 * dt * k2[i];
    f(t_ + 0.5 * dt, tmp_, k3);
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = y0_[i] + dt * k3[i];
    f(t_ + dt, tmp_, k4);
    bool finite = true;
    for (std::size_t i = 0; i < n_; ++i) {
      y_[i] = y0_[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      finite = finite && std::isfinite(y_[i]);
    }
    if (!finite) {
      y_ = y0_;
      return false;
    }
    t_old_ = t_;
    h_last_ = dt;
    t_ += dt;
    f(t_, y_, f1_);
    h = step_;
    return true;
  }

  void interpolate(double theta, std::span<double> out) const {
    const double h = h_last_;
    const double t2 = theta * theta;
    const double t3 = t2 * theta;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + theta, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
    for (std::size_t i = 0; i < n_; ++i) out[i] = h00 * y0_[i] + h10 * h * f0_[i] + h01 * y_[i] + h11 * h * f1_[i];
  }

  double t() const { return t_; }
  double step_start() const { return t_old_; }
  double last_step() const { return h_last_; }
  std::span<const double> state() const { return y_; }

 private:
  std::size_t n_;
  double step_;
  std::vector<std::vector<double>> k_;
  std::vector<double> y_, y0_, f0_, f1_, tmp_;
  double t_{0.0}, t_old_{0.0}, h_last_{0.0};
};

}  // namespace hybridnav::engine
