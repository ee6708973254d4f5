#include "engine/robustness.hpp"

#include "common/number_text.hpp"
#include "common/random_streams.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hybridnav::engine {

std::vector<robots::BodyCalibration> draw_calibration_errors(const worlds::Scenario& s) {
  const double sr = s.noise.calibration.wheel_radius_sigma;
  const double sa = s.noise.calibration.axle_length_sigma;
  if (sr == 0.0 && sa == 0.0) return {};
  const auto factor = [](common::GaussianStream&& g, double sigma) {
    return std::clamp(g.normal(1.0, sigma), 0.5, 1.5);
  };
  std::vector<robots::BodyCalibration> out;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const std::string r = "calibration/" + std::to_string(i + 1);
    robots::BodyCalibration c;
    c.left_wheel_radius_scale =
        factor(common::GaussianStream(common::stream_seed(s.seed, r + "/wheel_radius/left")), sr);
    c.right_wheel_radius_scale =
        factor(common::GaussianStream(common::stream_seed(s.seed, r + "/wheel_radius/right")), sr);
    c.axle_length_scale = factor(common::GaussianStream(common::stream_seed(s.seed, r + "/axle_length")), sa);
    out.push_back(c);
  }
  return out;
}

std::vector<robots::ChassisPush> plan_pushes(const worlds::Scenario& s) {
  std::vector<robots::ChassisPush> out;
  for (const auto& d : s.disturbances) out.push_back({d.t_s, d.robot, d.impulse_x_Ns, d.impulse_y_Ns, false});
  const double rate = s.noise.pushes.rate_per_s;
  if (rate > 0.0 && s.noise.pushes.impulse_Ns > 0.0) {
    const double end = s.timing.duration_s;
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      common::GaussianStream g(common::stream_seed(s.seed, "push/" + std::to_string(i + 1)));
      for (double t = -std::log(g.uniform()) / rate; t < end; t += -std::log(g.uniform()) / rate) {
        const double a = 2.0 * std::numbers::pi * g.uniform();
        out.push_back({t, i, s.noise.pushes.impulse_Ns * std::cos(a), s.noise.pushes.impulse_Ns * std::sin(a), true});
      }
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const robots::ChassisPush& a, const robots::ChassisPush& b) { return a.t_s < b.t_s; });
  return out;
}

void schedule_pushes(const worlds::Scenario& s, robots::PhysicsWorld& world) {
  for (const robots::ChassisPush& p : plan_pushes(s)) world.schedule_push(p);
}

std::string push_detail(const robots::ChassisPush& p) {
  return "robot " + std::to_string(p.robot + 1) + ": impulse (" + common::significant_text(p.impulse_x_Ns, 6) + ", " +
         common::significant_text(p.impulse_y_Ns, 6) + ") N s (" + (p.random ? "random" : "scripted") + ")";
}

void SlipMonitor::sample(std::size_t robot, const robots::RobotState& st) {
  if (robot >= robots_.size()) return;
  for (const robots::WheelState* w : {&st.left, &st.right}) {
    const double speed = std::max(std::abs(w->rim_speed_mps), std::abs(w->ground_speed_mps));
    if (speed < kMinSpeed_mps) continue;
    const double ratio = std::abs(w->slip_speed_mps()) / speed;
    const double lateral = std::abs(w->lateral_speed_mps) / speed;
    Stats& s = robots_[robot];
    s.sum += ratio;
    s.max = std::max(s.max, ratio);
    s.lateral_sum += lateral;
    s.lateral_max = std::max(s.lateral_max, lateral);
    ++s.samples;
  }
}

std::vector<WheelSlipStats> SlipMonitor::summary() const {
  std::vector<WheelSlipStats> list;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const Stats& s = robots_[i];
    const double n = s.samples ? static_cast<double>(s.samples) : 1.0;
    list.push_back({i + 1, s.sum / n, s.max, s.lateral_sum / n, s.lateral_max, s.samples});
  }
  return list;
}

RobustnessSummary robustness_summary(const robots::PhysicsWorld& world, const SlipMonitor& slip,
                                     const std::vector<robots::ChassisPush>& pushes) {
  RobustnessSummary r;
  const auto& g = world.config().ground;
  r.contact_model = g.contact_model == worlds::WheelContactModel::Creep ? "creep" : "coulomb";
  if (g.contact_model == worlds::WheelContactModel::Creep) r.slip_stiffness_N_per_mps = g.slip_stiffness_N_per_mps;
  r.slip = slip.summary();
  for (std::size_t i = 0; i < world.robot_count(); ++i) {
    const auto& robot = world.robot(i);
    const auto& p = robot.params();
    r.calibration.push_back({i + 1, robot.actual_wheel_radius_m(0), robot.actual_wheel_radius_m(1),
                             robot.actual_axle_length_m(), robot.actual_wheel_radius_m(0) / p.wheel_radius_m - 1.0,
                             robot.actual_wheel_radius_m(1) / p.wheel_radius_m - 1.0,
                             robot.actual_axle_length_m() / p.axle_length_m - 1.0});
  }
  for (const robots::ChassisPush& p : pushes)
    r.pushes.push_back({p.t_s, p.robot + 1, p.impulse_x_Ns, p.impulse_y_Ns, p.random});
  return r;
}

}  // namespace hybridnav::engine
