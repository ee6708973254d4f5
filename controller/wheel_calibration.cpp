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
bool rls_row(Eigen::Vector2d& theta, Eigen::Matrix2d& P, const Eigen::Vector2d& phi, double y, double sigma,
             double gate) {
  const Eigen::Vector2d Pphi = P * phi;
  const double s = phi.dot(Pphi) + sigma * sigma;
  const double e = y - phi.dot(theta);
  if (e * e > gate * gate * s) return false;
  const Eigen::Vector2d K = Pphi / s;
  theta += K * e;
  P -= K * Pphi.transpose();
  P = 0.5 * (P + P.transpose());
  return true;
}

void forget(Eigen::Matrix2d& P, double lambda, double max_trace) {
  P /= lambda;
  const double tr = P.trace();
  if (tr > max_trace) P *= max_trace / tr;
}

Eigen::Matrix2d initial_covariance(const WheelCalibrationModel& m, double a, double b) {
  const double f = m.initial_sigma_fraction;
  return Eigen::Vector2d(f * f * a * a, f * f * b * b).asDiagonal();
}

}  // namespace

WheelCalibrationState make_wheel_calibration_state(const WheelCalibrationModel& m) {
  WheelCalibrationState s;
  const DriveGeometry& g = m.nominal;
  s.radii = {g.left_wheel_radius_m, g.right_wheel_radius_m};
  s.radii_covariance = initial_covariance(m, s.radii(0), s.radii(1));
  s.ratios = {g.left_wheel_radius_m / g.axle_length_m, g.right_wheel_radius_m / g.axle_length_m};
  s.ratios_covariance = initial_covariance(m, s.ratios(0), s.ratios(1));
  s.records.assign(static_cast<std::size_t>(std::max(m.window_ticks, 1)) + 1, CalibrationRecord{});
  s.commands.assign(static_cast<std::size_t>(std::max(m.delay_ticks, 0)) + 2, WheelSpeeds{});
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
  // The regressors of the tick just ended: the wheels sent then, the chord of the measured turn.
  const WheelSpeeds w = clip_wheels(s.commands[s.last_measured_tick % s.commands.size()], m.wheel_speed_max_radps);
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
  r.last = w;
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
  bool used = rls_row(s.radii, s.radii_covariance, {r.along_x_left - a.along_x_left, r.along_x_right - a.along_x_right},
                      r.axle_x_m - a.axle_x_m, sigma_t, m.gate_sigmas);
  used = rls_row(s.radii, s.radii_covariance, {r.along_y_left - a.along_y_left, r.along_y_right - a.along_y_right},
                 r.axle_y_m - a.axle_y_m, sigma_t, m.gate_sigmas) &&
         used;
  used = rls_row(s.ratios, s.ratios_covariance, {-turn_l, turn_r}, r.theta_rad - a.theta_rad, sigma_r, m.gate_sigmas) &&
         used;
  forget(s.radii_covariance, m.forgetting, radii_trace);
  forget(s.ratios_covariance, m.forgetting, ratios_trace);
  ++(used ? s.samples : s.rejected);
}

void wheel_calibration_record_command(WheelCalibrationState& s, std::uint64_t tick, const WheelSpeeds& sent) {
  s.commands[tick % s.commands.size()] = sent;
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
  const Eigen::Matrix2d Wr = s.radii_covariance.inverse();
  const Eigen::Matrix2d Wc = s.ratios_covariance.inverse();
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
  return DriveGeometry{keep(q(0), n.left_wheel_radius_m), keep(q(1), n.right_wheel_radius_m),
                       keep(q(2), n.axle_length_m)};
}

WheelSpeeds corrected_wheel_speeds(const UnicycleCommand& u, const DriveGeometry& g, double limit_radps) {
  WheelSpeeds w{(u.v_mps - 0.5 * g.axle_length_m * u.omega_radps) / g.left_wheel_radius_m,
                (u.v_mps + 0.5 * g.axle_length_m * u.omega_radps) / g.right_wheel_radius_m};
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
