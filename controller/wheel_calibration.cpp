#include "controller/wheel_calibration.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace hybridnav::controller {

namespace {

constexpr double kMinPositionSigma = 1e-3;  // m: the model's own error floor (motor lag, slip)
constexpr double kMinHeadingSigma = 1e-3;   // rad

// One weighted scalar RLS row y = phi . theta (forgetting applied per tick, elsewhere). Returns
// whether the row was used (false: an outlier).
bool rls_row(Eigen::Vector3d& theta, Eigen::Matrix3d& P, const Eigen::Vector3d& phi, double y, double sigma,
             double gate) {
  const Eigen::Vector3d Pphi = P * phi;
  const double s = phi.dot(Pphi) + sigma * sigma;
  const double e = y - phi.dot(theta);
  if (e * e > gate * gate * s) return false;
  const Eigen::Vector3d K = Pphi / s;
  theta += K * e;
  P -= K * Pphi.transpose();
  P = 0.5 * (P + P.transpose());
  return true;
}

// The same for one parameter.
bool rls_scalar(double& theta, double& P, double phi, double y, double sigma, double gate) {
  const double Pphi = P * phi;
  const double s = phi * Pphi + sigma * sigma;
  const double e = y - phi * theta;
  if (e * e > gate * gate * s) return false;
  theta += Pphi / s * e;
  P -= Pphi * Pphi / s;
  return true;
}

// Forgetting of a joint covariance of two wheel parameters and a lag, P <- D P D with D =
// diag(lambda, lambda, lambda_lag)^(-1/2), then each part scaled back to its cap (the wheels' trace,
// the lag's variance): congruences, so P stays positive definite.
void forget(Eigen::Matrix3d& P, double lambda, double lambda_lag, double max_trace, double max_lag_variance) {
  Eigen::Vector3d d(1.0 / std::sqrt(lambda), 1.0 / std::sqrt(lambda), 1.0 / std::sqrt(lambda_lag));
  const double tr = P(0, 0) / lambda + P(1, 1) / lambda;
  if (tr > max_trace) d.head<2>() *= std::sqrt(max_trace / tr);
  const double lag = P(2, 2) / lambda_lag;
  if (lag > max_lag_variance) d(2) *= std::sqrt(max_lag_variance / lag);
  P = d.asDiagonal() * P * d.asDiagonal();
}

Eigen::Matrix3d initial_covariance(const WheelCalibrationModel& m, double a, double b) {
  const double f = m.initial_sigma_fraction;
  return Eigen::Vector3d(f * f * a * a, f * f * b * b, m.lag_initial_sigma_s * m.lag_initial_sigma_s).asDiagonal();
}

}  // namespace

WheelCalibrationState make_wheel_calibration_state(const WheelCalibrationModel& m) {
  WheelCalibrationState s;
  const DriveGeometry& g = m.nominal;
  s.radii = {g.left_wheel_radius_m, g.right_wheel_radius_m};
  s.radii_covariance = initial_covariance(m, s.radii(0), s.radii(1));
  s.ratios = {g.left_wheel_radius_m / g.axle_length_m, g.right_wheel_radius_m / g.axle_length_m};
  s.ratios_covariance = initial_covariance(m, s.ratios(0), s.ratios(1));
  s.slip = g.lateral_slip_s;
  s.slip_variance = m.slip_initial_sigma_s * m.slip_initial_sigma_s;
  s.speed_lag = g.speed_lag_s;
  s.turn_lag = g.turn_lag_s;
  s.records.assign(static_cast<std::size_t>(std::max(m.window_ticks, 1)) + 1, CalibrationRecord{});
  s.commands.assign(static_cast<std::size_t>(std::max(m.delay_ticks, 0)) + 2, CalibrationWheels{});
  return s;
}

void wheel_calibration_update(const WheelCalibrationModel& m, WheelCalibrationState& s, std::uint64_t measured_tick,
                              const PointPose& z) {
  const std::size_t ring = s.records.size();
  CalibrationRecord r;
  r.axle_x_m = z.x_m - m.lookahead_m * std::cos(z.theta_rad);
  r.axle_y_m = z.y_m - m.lookahead_m * std::sin(z.theta_rad);
  if (!s.started) {
    r.theta_rad = z.theta_rad;
    s.records[measured_tick % ring] = r;
    s.last_measured_tick = measured_tick;
    s.started = true;
    return;
  }
  if (measured_tick != s.last_measured_tick + 1) return;  // a tick already seen (the delay's first ticks)
  const CalibrationRecord& prev = s.records[s.last_measured_tick % ring];
  // The regressors of the tick just ended: the wheels realized then, the chord of the measured turn.
  const CalibrationWheels& realized = s.commands[s.last_measured_tick % s.commands.size()];
  const WheelSpeeds w = clip_wheels(realized.mean, m.wheel_speed_max_radps);
  const double dtheta = wrap_angle(z.theta_rad - prev.theta_rad);
  r.theta_rad = prev.theta_rad + dtheta;
  const double half = 0.5 * dtheta;
  const double chord = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double ex = 0.5 * chord * std::cos(prev.theta_rad + half), ey = 0.5 * chord * std::sin(prev.theta_rad + half);
  const double tl = m.period_s * w.left_radps, tr = m.period_s * w.right_radps;
  r.turn_left = prev.turn_left + tl;
  r.turn_right = prev.turn_right + tr;
  r.along_x_left = prev.along_x_left + tl * ex;
  r.along_x_right = prev.along_x_right + tr * ex;
  r.along_y_left = prev.along_y_left + tl * ey;
  r.along_y_right = prev.along_y_right + tr * ey;
  // The tick's (v, w) on the current estimate, for the side slip's regressor.
  const double v = 0.5 * (s.radii(0) * w.left_radps + s.radii(1) * w.right_radps);
  const double turn = s.ratios(1) * w.right_radps - s.ratios(0) * w.left_radps;
  const double vw = m.period_s * v * turn;
  r.lateral_x = prev.lateral_x - vw * std::sin(prev.theta_rad + half);
  r.lateral_y = prev.lateral_y + vw * std::cos(prev.theta_rad + half);
  r.last = clip_wheels(realized.end, m.wheel_speed_max_radps);
  s.records[measured_tick % ring] = r;
  s.last_measured_tick = measured_tick;
  const auto M = static_cast<std::uint64_t>(ring - 1);
  if (measured_tick < M) return;
  const CalibrationRecord& a = s.records[(measured_tick - M) % ring];
  const double turn_l = r.turn_left - a.turn_left, turn_r = r.turn_right - a.turn_right;
  const double travel = 0.5 * (std::abs(turn_l) * s.radii(0) + std::abs(turn_r) * s.radii(1));
  if (travel < m.min_travel_m) return;
  const double sp = std::max(m.position_sigma_m, kMinPositionSigma);
  const double sh = std::max(m.heading_sigma_rad, kMinHeadingSigma);
  // The lag of the wheels behind the window's net change of command, as a rim-speed error (m).
  const double lag = m.wheel_lag_s * (s.radii(0) * std::abs(r.last.left_radps - a.last.left_radps) +
                                      s.radii(1) * std::abs(r.last.right_radps - a.last.right_radps));
  const double b = m.nominal.axle_length_m;
  const double sigma_t = std::sqrt(2.0 * (sp * sp + m.lookahead_m * m.lookahead_m * sh * sh) + 0.25 * lag * lag);
  const double sigma_r = std::sqrt(2.0 * sh * sh + lag * lag / (b * b));
  const double f = m.initial_sigma_fraction;
  const double radii_trace = f * f *
                             (m.nominal.left_wheel_radius_m * m.nominal.left_wheel_radius_m +
                              m.nominal.right_wheel_radius_m * m.nominal.right_wheel_radius_m);
  const double ratios_trace = radii_trace / (m.nominal.axle_length_m * m.nominal.axle_length_m);
  // Translation: the radii on the displacement less the slip, then the slip on what the radii leave.
  const Eigen::Vector2d phi_x(r.along_x_left - a.along_x_left, r.along_x_right - a.along_x_right);
  const Eigen::Vector2d phi_y(r.along_y_left - a.along_y_left, r.along_y_right - a.along_y_right);
  const double lat_x = -(r.lateral_x - a.lateral_x), lat_y = -(r.lateral_y - a.lateral_y);
  const double dx = r.axle_x_m - a.axle_x_m, dy = r.axle_y_m - a.axle_y_m;
  // The lags' regressors: what a lag tau leaves of a window (a first-order lag keeps
  // int w = int w_sent - tau (w_end - w_start), and int v e = int v_sent e - tau ([v e] - int v w n)).
  // The rows are in the lag's error against the current estimate, which the records' sums have in.
  const auto speed = [&](const WheelSpeeds& q) {
    return 0.5 * (s.radii(0) * q.left_radps + s.radii(1) * q.right_radps);
  };
  const auto turn_rate = [&](const WheelSpeeds& q) { return s.ratios(1) * q.right_radps - s.ratios(0) * q.left_radps; };
  const double v1 = speed(r.last), v0 = speed(a.last);
  const double lag_x = -(v1 * std::cos(r.theta_rad) - v0 * std::cos(a.theta_rad)) - lat_x;
  const double lag_y = -(v1 * std::sin(r.theta_rad) - v0 * std::sin(a.theta_rad)) - lat_y;
  const double lag_r = -(turn_rate(r.last) - turn_rate(a.last));
  // Translation: the radii and the speed lag on the displacement less the slip, then the slip on what they leave.
  Eigen::Vector3d q(s.radii(0), s.radii(1), s.speed_lag);
  bool used = rls_row(q, s.radii_covariance, {phi_x(0), phi_x(1), lag_x}, dx - s.slip * lat_x + lag_x * s.speed_lag,
                      sigma_t, m.gate_sigmas);
  used = rls_row(q, s.radii_covariance, {phi_y(0), phi_y(1), lag_y}, dy - s.slip * lat_y + lag_y * s.speed_lag, sigma_t,
                 m.gate_sigmas) &&
         used;
  const double lag_before = s.speed_lag;
  s.radii = q.head<2>();
  s.speed_lag = q(2);
  if (used) {
    const double dl = s.speed_lag - lag_before;
    rls_scalar(s.slip, s.slip_variance, lat_x, dx - phi_x.dot(s.radii) - lag_x * dl, sigma_t, m.gate_sigmas);
    rls_scalar(s.slip, s.slip_variance, lat_y, dy - phi_y.dot(s.radii) - lag_y * dl, sigma_t, m.gate_sigmas);
  }
  Eigen::Vector3d c(s.ratios(0), s.ratios(1), s.turn_lag);
  used = rls_row(c, s.ratios_covariance, {-turn_l, turn_r, lag_r}, r.theta_rad - a.theta_rad + lag_r * s.turn_lag,
                 sigma_r, m.gate_sigmas) &&
         used;
  s.ratios = c.head<2>();
  s.turn_lag = c(2);
  const double lag_cap = m.lag_initial_sigma_s * m.lag_initial_sigma_s;
  forget(s.radii_covariance, m.forgetting, m.lag_forgetting, radii_trace, lag_cap);
  forget(s.ratios_covariance, m.forgetting, m.lag_forgetting, ratios_trace, lag_cap);
  s.slip_variance = std::min(s.slip_variance / m.slip_forgetting, m.slip_initial_sigma_s * m.slip_initial_sigma_s);
  ++(used ? s.samples : s.rejected);
}

void wheel_calibration_record_command(WheelCalibrationState& s, std::uint64_t tick, const WheelSpeeds& sent) {
  s.commands[tick % s.commands.size()] = CalibrationWheels{sent, sent};
}

void wheel_calibration_record_command(WheelCalibrationState& s, std::uint64_t tick, const CalibrationWheels& realized) {
  s.commands[tick % s.commands.size()] = realized;
}

DriveGeometry calibration_estimate(const WheelCalibrationModel& m, const WheelCalibrationState& s) {
  const DriveGeometry& n = m.nominal;
  // Fuses the two regressions into (rL, rR, b): weighted least squares of [rL, rR] - radii and
  // [rL, rR] / b - ratios with their covariances, by Gauss-Newton from b = sum radii / sum ratios.
  // (Translation alone separates rL from rR poorly on a gentle curve; the rotation's ratio
  // rR / rL is sharp.)
  Eigen::Vector3d q(s.radii(0), s.radii(1), n.axle_length_m);
  const double sum = s.ratios(0) + s.ratios(1);
  if (sum > 0.0) q(2) = std::clamp((s.radii(0) + s.radii(1)) / sum, 0.5 * n.axle_length_m, 1.5 * n.axle_length_m);
  const Eigen::Matrix2d Wr = s.radii_covariance.topLeftCorner<2, 2>().inverse();
  const Eigen::Matrix2d Wc = s.ratios_covariance.topLeftCorner<2, 2>().inverse();
  const Eigen::Vector3d q0(n.left_wheel_radius_m, n.right_wheel_radius_m, n.axle_length_m);
  const double f = m.initial_sigma_fraction;
  const Eigen::Vector3d W0 = (f * q0).cwiseInverse().cwiseAbs2();  // the nominal prior's weights
  for (int it = 0; it < 3; ++it) {
    const double b = q(2);
    Eigen::Matrix<double, 2, 3> Jc;
    Jc << 1.0 / b, 0.0, -q(0) / (b * b), 0.0, 1.0 / b, -q(1) / (b * b);
    Eigen::Matrix<double, 2, 3> Jr = Eigen::Matrix<double, 2, 3>::Zero();
    Jr(0, 0) = Jr(1, 1) = 1.0;
    const Eigen::Vector2d er = q.head<2>() - s.radii;
    const Eigen::Vector2d ec = q.head<2>() / b - s.ratios;
    const Eigen::Matrix3d A = Jr.transpose() * Wr * Jr + Jc.transpose() * Wc * Jc + Eigen::Matrix3d(W0.asDiagonal());
    const Eigen::Vector3d g = Jr.transpose() * Wr * er + Jc.transpose() * Wc * ec + W0.cwiseProduct(q - q0);
    const Eigen::Vector3d step = A.ldlt().solve(g);
    if (!step.allFinite()) break;
    q -= step;
  }
  const auto keep = [](double v, double nominal) {
    return std::isfinite(v) ? std::clamp(v, 0.5 * nominal, 1.5 * nominal) : nominal;
  };
  const auto within = [](double v, double top) { return std::isfinite(v) ? std::clamp(v, 0.0, top) : 0.0; };
  return DriveGeometry{keep(q(0), n.left_wheel_radius_m), keep(q(1), n.right_wheel_radius_m),
                       keep(q(2), n.axle_length_m),       within(s.slip, m.slip_max_s),
                       within(s.speed_lag, m.lag_max_s),  within(s.turn_lag, m.lag_max_s)};
}

WheelSpeeds corrected_wheel_speeds(const UnicycleCommand& u, const DriveGeometry& g, double limit_radps) {
  return within_wheel_limit(WheelSpeeds{(u.v_mps - 0.5 * g.axle_length_m * u.omega_radps) / g.left_wheel_radius_m,
                                        (u.v_mps + 0.5 * g.axle_length_m * u.omega_radps) / g.right_wheel_radius_m},
                            limit_radps);
}

WheelSpeeds within_wheel_limit(WheelSpeeds w, double limit_radps) {
  const double top = std::max(std::abs(w.left_radps), std::abs(w.right_radps));
  if (top > limit_radps) {
    const double k = limit_radps / top;
    w.left_radps *= k;
    w.right_radps *= k;
    // The larger wheel exactly at the limit, not a rounding above it.
    if (std::abs(w.left_radps) > limit_radps) w.left_radps = std::copysign(limit_radps, w.left_radps);
    if (std::abs(w.right_radps) > limit_radps) w.right_radps = std::copysign(limit_radps, w.right_radps);
  }
  return w;
}

}  // namespace hybridnav::controller
