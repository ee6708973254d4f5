// The pose filter and the online wheel calibration on a simulated GRITSbot (exact arcs of a drive
// whose true wheels differ from the nominal ones, Gaussian noise on the measured pose of P):
// the filter's error against the raw measurement's on a straight line and a circle under 10 mm of
// noise (with and without a measurement delay), and the calibration's convergence on a patrol
// of varying curvature. The figures the assertions hold are those of docs/estimation.md.

#include "allocation_counter.hpp"
#include "controller/pose_filter.hpp"
#include "controller/wheel_calibration.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

using namespace hybridnav::controller;

namespace {

constexpr double kT = 0.033;
constexpr double kL = 0.03;
constexpr DriveGeometry kNominal{0.016, 0.016, 0.105};

// Gaussian draws from a fixed-seed engine, by Box-Muller (library-independent).
struct Normal {
  std::mt19937_64 engine;
  explicit Normal(std::uint64_t seed) : engine(seed) {}
  double operator()(double sigma) {
    const double u1 = (static_cast<double>(engine() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = (static_cast<double>(engine() >> 11) + 1.0) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

// P measured with Gaussian noise of sigma_m on each coordinate (the heading exact).
struct NoisyMeasurement {
  Normal noise;
  double sigma_m;
  PointPose operator()(const PointPose& q) {
    return PointPose{q.x_m + noise(sigma_m), q.y_m + noise(sigma_m), q.theta_rad};
  }
};

struct FilterFigures {
  double raw_rms_m{0.0};       // what the controller reads without the filter (delayed, noisy)
  double filtered_rms_m{0.0};  // the filter's estimate of the current P
  double heading_rms_rad{0.0};
};

// Runs `ticks` ticks of wheels(t) on a drive of geometry truth, the filter believing `believed`.
FilterFigures run_filter(const std::function<WheelSpeeds(double)>& wheels, const DriveGeometry& truth,
                         const DriveGeometry& believed, double sigma_m, int delay, int ticks, std::uint64_t seed) {
  PoseFilterModel m;
  m.period_s = kT;
  m.lookahead_m = kL;
  m.delay_ticks = delay;
  m.position_sigma_m = sigma_m;
  NoisyMeasurement measure{Normal(seed), sigma_m};
  std::vector<PointPose> truth_path{PointPose{0.0, 0.0, 0.3}};
  std::vector<PointPose> measured;
  measured.push_back(measure(truth_path[0]));
  PoseFilterState s = make_pose_filter_state(m, measured[0]);
  double raw = 0.0, est = 0.0, head = 0.0;
  int counted = 0;
  for (int k = 0; k < ticks; ++k) {
    const std::uint64_t mt = k > delay ? static_cast<std::uint64_t>(k - delay) : 0;
    pose_filter_update(m, believed, s, static_cast<std::uint64_t>(k), mt, measured[mt]);
    const PointPose& p = truth_path[static_cast<std::size_t>(k)];
    if (k >= ticks / 5) {  // after the start
      raw += std::pow(measured[mt].x_m - p.x_m, 2) + std::pow(measured[mt].y_m - p.y_m, 2);
      est += std::pow(s.estimate.x_m - p.x_m, 2) + std::pow(s.estimate.y_m - p.y_m, 2);
      head += std::pow(wrap_angle(s.estimate.theta_rad - p.theta_rad), 2);
      ++counted;
    }
    const WheelSpeeds w = wheels(k * kT);
    pose_filter_record_command(s, static_cast<std::uint64_t>(k), w);
    truth_path.push_back(advance_point_pose(p, drive_motion(w, truth), kL, kT));
    measured.push_back(measure(truth_path.back()));
  }
  return {std::sqrt(raw / counted), std::sqrt(est / counted), std::sqrt(head / counted)};
}

// The calibration's model of the simulated GRITSbot, under sigma_m of noise on each coordinate of P.
WheelCalibrationModel simulated_calibration(double sigma_m, int delay = 0) {
  WheelCalibrationModel m;
  m.period_s = kT;
  m.lookahead_m = kL;
  m.nominal = kNominal;
  m.delay_ticks = delay;
  m.position_sigma_m = sigma_m;
  return m;
}

WheelSpeeds straight(double) { return {6.0, 6.0}; }  // 0.096 m/s
WheelSpeeds circle(double) { return {5.0, 7.0}; }    // 0.096 m/s, radius 0.42 m

}  // namespace

TEST_CASE("the pose filter divides the measurement error on a line and a circle under 10 mm of noise", "[estimation]") {
  const int ticks = 1800;  // 59.4 s
  for (const auto& [name, wheels] : {std::pair{"straight line", &straight}, std::pair{"circle", &circle}}) {
    for (int delay : {0, 3}) {
      const FilterFigures f = run_filter(wheels, kNominal, kNominal, 0.01, delay, ticks, 7);
      INFO(name << ", delay " << delay << " ticks: raw " << f.raw_rms_m << " m, filtered " << f.filtered_rms_m
                << " m, heading " << f.heading_rms_rad << " rad");
      // docs/estimation.md: the factor is 4-5 with an exact model (raw 14 mm RMS of the 2-D error).
      CHECK(f.raw_rms_m > 0.013);
      CHECK(f.filtered_rms_m < f.raw_rms_m / 3.0);
      CHECK(f.heading_rms_rad < 0.05);
    }
  }
  SECTION("a 5 % calibration error the filter does not know costs part of the factor") {
    const DriveGeometry truth{0.016 * 1.05, 0.016 * 0.95, 0.105 * 1.05};
    const FilterFigures f = run_filter(&circle, truth, kNominal, 0.01, 0, ticks, 7);
    INFO("raw " << f.raw_rms_m << " m, filtered " << f.filtered_rms_m << " m");
    CHECK(f.filtered_rms_m < f.raw_rms_m / 1.5);
    // With the true geometry (what the online calibration converges to), the full factor again.
    const FilterFigures g = run_filter(&circle, truth, truth, 0.01, 0, ticks, 7);
    CHECK(g.filtered_rms_m < g.raw_rms_m / 3.0);
  }
}

TEST_CASE("the pose filter with exact measurements returns them (within 1e-5 m)", "[estimation]") {
  const FilterFigures f = run_filter(&circle, kNominal, kNominal, 0.0, 0, 300, 1);
  CHECK(f.raw_rms_m == 0.0);
  CHECK(f.filtered_rms_m < 1e-5);
}

namespace {

// A patrol of varying curvature: 0.1 m/s, the turn rate swinging between -0.1 and 0.7 rad/s every 20 s.
UnicycleCommand patrol(double t) { return {0.1, 0.3 + 0.4 * std::sin(2.0 * M_PI * t / 20.0)}; }

struct CalibrationRun {
  double converged_s{-1.0};  // from then on every parameter within 0.5 % of the truth
  double final_error{0.0};   // the largest relative error at the end
};

CalibrationRun run_calibration(const DriveGeometry& truth, double sigma_m, int delay, double duration_s,
                               std::uint64_t seed) {
  const WheelCalibrationModel m = simulated_calibration(sigma_m, delay);
  NoisyMeasurement measure{Normal(seed), sigma_m};
  WheelCalibrationState s = make_wheel_calibration_state(m);
  std::vector<PointPose> measured;
  PointPose p{0.0, 0.0, 0.0};
  measured.push_back(measure(p));
  CalibrationRun out;
  const int ticks = static_cast<int>(duration_s / kT);
  for (int k = 0; k < ticks; ++k) {
    const std::uint64_t mt = k > delay ? static_cast<std::uint64_t>(k - delay) : 0;
    wheel_calibration_update(m, s, mt, measured[mt]);
    const DriveGeometry e = calibration_estimate(m, s);
    const double err = std::max({std::abs(e.left_wheel_radius_m / truth.left_wheel_radius_m - 1.0),
                                 std::abs(e.right_wheel_radius_m / truth.right_wheel_radius_m - 1.0),
                                 std::abs(e.axle_length_m / truth.axle_length_m - 1.0)});
    if (err <= 0.005 && out.converged_s < 0.0) out.converged_s = k * kT;
    if (err > 0.005) out.converged_s = -1.0;
    out.final_error = err;
    const WheelSpeeds w = corrected_wheel_speeds(patrol(k * kT), e, 12.5);
    wheel_calibration_record_command(s, static_cast<std::uint64_t>(k), w);
    p = advance_point_pose(p, drive_motion(w, truth), kL, kT);
    measured.push_back(measure(p));
  }
  return out;
}

}  // namespace

TEST_CASE("the online calibration converges within 0.5 % of the true radii and axle on a patrol", "[estimation]") {
  const DriveGeometry truth{0.016 * 1.05, 0.016 * 0.96, 0.105 * 1.04};
  for (int delay : {0, 3}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const CalibrationRun r = run_calibration(truth, 0.01, delay, 240.0, seed);
      INFO("delay " << delay << ", seed " << seed << ": within 0.5 % from " << r.converged_s << " s, final error "
                    << r.final_error);
      CHECK(r.converged_s >= 0.0);
      CHECK(r.converged_s < 30.0);  // docs/estimation.md: 4-14 s at 10 mm of noise
      CHECK(r.final_error < 0.005);
    }
  }
}

namespace {

// The side slip's estimate after duration_s of the patrol on a drive whose axle slips sideways by
// truth.lateral_slip_s (the command compensated with the estimate, as the engine does).
double estimated_slip(const DriveGeometry& truth, double sigma_m, double duration_s, std::uint64_t seed) {
  const WheelCalibrationModel m = simulated_calibration(sigma_m);
  NoisyMeasurement measure{Normal(seed), sigma_m};
  WheelCalibrationState s = make_wheel_calibration_state(m);
  PointPose p{0.0, 0.0, 0.0};
  const int ticks = static_cast<int>(duration_s / kT);
  for (int k = 0; k < ticks; ++k) {
    wheel_calibration_update(m, s, static_cast<std::uint64_t>(k), measure(p));
    const DriveGeometry e = calibration_estimate(m, s);
    const WheelSpeeds w = corrected_wheel_speeds(slip_compensated(patrol(k * kT), e, kL), e, 12.5);
    wheel_calibration_record_command(s, static_cast<std::uint64_t>(k), w);
    const UnicycleCommand u = drive_motion(w, truth);
    p = advance_point_pose(p, u, kL, kT, lateral_slip_mps(u, truth));
  }
  return calibration_estimate(m, s).lateral_slip_s;
}

}  // namespace

TEST_CASE("the online calibration finds the axle's side slip on a curve", "[estimation]") {
  // A GRITSbot on the default creep contact: k = m / (2 C) = 0.27 kg / 10 N/(m/s) (docs/estimation.md).
  const DriveGeometry truth{0.016 * 1.05, 0.016 * 0.96, 0.105 * 1.04, 0.027};
  const double exact = estimated_slip(truth, 0.0, 60.0, 1);
  INFO("no noise: " << exact << " s");
  CHECK(exact == Approx(0.027).epsilon(0.02));
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const double noisy = estimated_slip(truth, 0.01, 120.0, seed);
    INFO("10 mm of noise, seed " << seed << ": " << noisy << " s");
    CHECK(noisy == Approx(0.027).epsilon(0.25));
  }
  // A drive that does not slip: the estimate stays near 0.
  CHECK(estimated_slip(DriveGeometry{0.016 * 1.05, 0.016 * 0.96, 0.105 * 1.04}, 0.0, 60.0, 1) < 0.001);
}

namespace {

// A patrol whose speed changes too (the speed lag shows only when it does).
UnicycleCommand varying_patrol(double t) {
  return {0.1 + 0.05 * std::sin(2.0 * M_PI * t / 7.0), 0.3 + 0.4 * std::sin(2.0 * M_PI * t / 20.0)};
}

struct LagEstimate {
  double speed_lag_s{0.0};
  double turn_lag_s{0.0};
};

// The lags' estimates after duration_s of the patrol on a drive whose body follows the wheel
// command with truth's lags; the command led with the estimate and the calibration told the
// wheels as the estimate has the body realize them, as engine/state_estimation does.
LagEstimate estimated_lags(const DriveGeometry& truth, double sigma_m, double duration_s, std::uint64_t seed) {
  const WheelCalibrationModel m = simulated_calibration(sigma_m);
  NoisyMeasurement measure{Normal(seed), sigma_m};
  WheelCalibrationState s = make_wheel_calibration_state(m);
  PointPose p{0.0, 0.0, 0.0};
  WheelSpeeds body{}, believed{};  // the true and the estimated realized wheels at the end of the last tick
  const int ticks = static_cast<int>(duration_s / kT);
  for (int k = 0; k < ticks; ++k) {
    wheel_calibration_update(m, s, static_cast<std::uint64_t>(k), measure(p));
    const DriveGeometry e = calibration_estimate(m, s);
    const WheelResponseFactors lag = wheel_response_factors(e, kT);
    const WheelSpeeds sent =
        within_wheel_limit(wheel_lead(believed, corrected_wheel_speeds(varying_patrol(k * kT), e, 12.5), lag), 12.5);
    const RealizedWheels model = wheel_response(believed, sent, lag);
    believed = model.end;
    wheel_calibration_record_command(s, static_cast<std::uint64_t>(k), CalibrationWheels{model.mean, model.end});
    const RealizedWheels actual = wheel_response(body, sent, wheel_response_factors(truth, kT));
    body = actual.end;
    p = advance_point_pose(p, drive_motion(actual.mean, truth), kL, kT);
  }
  const DriveGeometry e = calibration_estimate(m, s);
  return {e.speed_lag_s, e.turn_lag_s};
}

}  // namespace

TEST_CASE("the lead cancels the body's response lag: the realized mean is the wanted one", "[estimation]") {
  const DriveGeometry g{0.016, 0.016, 0.105, 0.0, 0.025, 0.015};
  const WheelResponseFactors lag = wheel_response_factors(g, kT);
  const WheelSpeeds start{3.0, 5.0};
  for (const WheelSpeeds wanted : {WheelSpeeds{6.0, 6.0}, WheelSpeeds{-2.0, 4.5}, WheelSpeeds{3.0, 5.0}}) {
    const WheelSpeeds sent = wheel_lead(start, wanted, lag);
    const RealizedWheels r = wheel_response(start, sent, lag);
    CHECK(r.mean.left_radps == Approx(wanted.left_radps).margin(1e-12));
    CHECK(r.mean.right_radps == Approx(wanted.right_radps).margin(1e-12));
  }
  // A held command: the body approaches it by exp(-T / tau) a tick, in the speed and the turn modes.
  RealizedWheels r{start, start};
  for (int k = 0; k < 40; ++k) r = wheel_response(r.end, WheelSpeeds{6.0, 6.0}, lag);
  CHECK(r.end.left_radps == Approx(6.0).margin(1e-9));
  CHECK(r.end.right_radps == Approx(6.0).margin(1e-9));
  const RealizedWheels one = wheel_response(WheelSpeeds{5.0, 5.0}, WheelSpeeds{6.0, 6.0}, lag);
  CHECK(one.end.left_radps == Approx(6.0 - std::exp(-kT / 0.025)).epsilon(1e-12));
  // Without lags both are the command itself, bit for bit.
  const WheelResponseFactors no_lag = wheel_response_factors(kNominal, kT);
  CHECK(no_lag.none());
  const RealizedWheels none = wheel_response(start, WheelSpeeds{6.0, 7.0}, no_lag);
  CHECK(none.mean.left_radps == 6.0);
  CHECK(none.end.right_radps == 7.0);
  CHECK(wheel_lead(start, WheelSpeeds{6.0, 7.0}, no_lag).right_radps == 7.0);
}

TEST_CASE("the online calibration finds the body's response lags", "[estimation]") {
  // The lags a GRITSbot shows on the default creep floor (docs/estimation.md), the wheels off too.
  DriveGeometry truth{0.016 * 1.05, 0.016 * 0.96, 0.105 * 1.04};
  truth.speed_lag_s = 0.025;
  truth.turn_lag_s = 0.015;
  const LagEstimate exact = estimated_lags(truth, 0.0, 60.0, 1);
  INFO("no noise: speed " << exact.speed_lag_s << " s, turn " << exact.turn_lag_s << " s");
  CHECK(exact.speed_lag_s == Approx(0.025).epsilon(0.05));
  CHECK(exact.turn_lag_s == Approx(0.015).epsilon(0.05));
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const LagEstimate noisy = estimated_lags(truth, 0.01, 120.0, seed);
    INFO("10 mm of noise, seed " << seed << ": speed " << noisy.speed_lag_s << " s, turn " << noisy.turn_lag_s << " s");
    CHECK(noisy.turn_lag_s == Approx(0.015).epsilon(0.1));
    CHECK(noisy.speed_lag_s == Approx(0.025).epsilon(0.5));
  }
  // A body without lag: both stay near 0.
  const LagEstimate none = estimated_lags(DriveGeometry{0.016 * 1.05, 0.016 * 0.96, 0.105 * 1.04}, 0.0, 60.0, 1);
  CHECK(none.speed_lag_s < 0.002);
  CHECK(none.turn_lag_s < 0.002);
}

TEST_CASE("the slip-compensated command moves P as the command would without slip", "[estimation]") {
  const DriveGeometry g{0.015, 0.017, 0.11, 0.027};
  for (double v : {-0.1, 0.05, 0.2}) {
    for (double w : {-2.0, 0.0, 0.5}) {
      const UnicycleCommand c = slip_compensated({v, w}, g, kL);
      CHECK(c.v_mps == v);
      // P's sideways speed: L w' plus the axle's slip under (v, w') is L w.
      CHECK(kL * c.omega_radps + lateral_slip_mps(c, g) == Approx(kL * w).margin(1e-15));
    }
  }
  const UnicycleCommand none = slip_compensated({0.1, 0.5}, kNominal, kL);
  CHECK(none.omega_radps == 0.5);
}

TEST_CASE("the corrected wheel command never exceeds the wheel limit and keeps the turn radius", "[estimation]") {
  const DriveGeometry g{0.015, 0.017, 0.11};
  for (double v : {-0.3, -0.05, 0.0, 0.1, 0.25}) {
    for (double w : {-6.0, -1.0, 0.0, 2.0, 8.0}) {
      const WheelSpeeds s = corrected_wheel_speeds({v, w}, g, 12.5);
      CHECK(std::abs(s.left_radps) <= 12.5);
      CHECK(std::abs(s.right_radps) <= 12.5);
      const UnicycleCommand back = drive_motion(s, g);
      if (std::abs(v) > 0.0 && std::abs(w) > 0.0) CHECK(back.v_mps / back.omega_radps == Approx(v / w).epsilon(1e-12));
      const double top = std::max(std::abs((v - 0.055 * w) / 0.015), std::abs((v + 0.055 * w) / 0.017));
      if (top <= 12.5) {
        CHECK(back.v_mps == Approx(v).margin(1e-12));
        CHECK(back.omega_radps == Approx(w).margin(1e-12));
      }
    }
  }
}

TEST_CASE("a filter and a calibration tick allocate nothing", "[estimation][alloc]") {
  if (!hybridnav::test::allocation_counting_available()) {
    WARN("allocation counting is not available in sanitizer builds");
    return;
  }
  PoseFilterModel fm;
  fm.delay_ticks = 2;
  WheelCalibrationModel cm;
  cm.delay_ticks = 2;
  PoseFilterState f = make_pose_filter_state(fm, {});
  WheelCalibrationState c = make_wheel_calibration_state(cm);
  PointPose p{};
  hybridnav::test::AllocationCounter counter;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const std::uint64_t mt = k > 2 ? k - 2 : 0;
    pose_filter_update(fm, calibration_estimate(cm, c), f, k, mt, p);
    wheel_calibration_update(cm, c, mt, p);
    const WheelSpeeds w = corrected_wheel_speeds({0.1, 0.5}, calibration_estimate(cm, c), 12.5);
    pose_filter_record_command(f, k, w);
    wheel_calibration_record_command(c, k, w);
    p = advance_point_pose(p, drive_motion(w, kNominal), fm.lookahead_m, fm.period_s);
  }
  CHECK(counter.count() == 0);
}
