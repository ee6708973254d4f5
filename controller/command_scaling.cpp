#include "controller/command_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridnav::controller {

void scale_velocities(const NavigationModel& model, const CommandScaling& scaling, double S,
                      std::span<const double> f_hat, std::span<const double> headings, ControllerCommand& cmd,
                      double log_cap) {
  // (26) on the mantissa f_hat, then one factor G for all robots: u = G f_hat.
  double log_limit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < model.n_agents; ++i) {
    const UnicycleLimits& lim = model.unicycle[i];
    const UnicycleCommand c = feedback_linearize(f_hat[2 * i], f_hat[2 * i + 1], headings[i], lim.lookahead_m);
    cmd.unicycle[i] = c;
    if (c.v_mps != 0.0) log_limit = std::min(log_limit, std::log(scaling.fraction * lim.v_max_mps / std::abs(c.v_mps)));
    if (c.omega_radps != 0.0) {
      log_limit = std::min(log_limit, std::log(scaling.fraction * lim.omega_max_radps / std::abs(c.omega_radps)));
    }
  }
  double log_g = scaling.speed_up ? std::min(log_limit, S + log_cap) : std::min(S, log_limit);
  if (!std::isfinite(log_g)) log_g = std::min(S, 700.0);  // f_hat == 0: nothing to scale
  const double g = std::exp(std::min(log_g, 700.0));
  double max_speed = 0.0;
  for (std::size_t i = 0; i < model.n; ++i) {
    cmd.u[i] = g * f_hat[i];
  }
  for (std::size_t i = 0; i < model.n_agents; ++i) {
    cmd.unicycle[i].v_mps *= g;
    cmd.unicycle[i].omega_radps *= g;
    max_speed = std::max(max_speed, std::hypot(cmd.u[2 * i], cmd.u[2 * i + 1]));
  }
  cmd.log_scale = log_g - S;
  cmd.max_speed_mps = max_speed;
}

double scale_point_velocities(const NavigationModel& model, const CommandScaling& scaling, double S,
                              std::span<const double> f_hat, std::span<double> u, double log_cap) {
  double log_limit = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < model.n_agents; ++i) {
    const double speed = std::hypot(f_hat[2 * i], f_hat[2 * i + 1]);
    if (speed != 0.0) log_limit = std::min(log_limit, std::log(scaling.fraction * model.unicycle[i].v_max_mps / speed));
  }
  double log_g = scaling.speed_up ? std::min(log_limit, S + log_cap) : std::min(S, log_limit);
  if (!std::isfinite(log_g)) log_g = std::min(S, 700.0);  // f_hat == 0: nothing to scale
  const double g = std::exp(std::min(log_g, 700.0));
  double max_speed = 0.0;
  for (std::size_t i = 0; i < model.n; ++i) u[i] = g * f_hat[i];
  for (std::size_t i = 0; i < model.n_agents; ++i) max_speed = std::max(max_speed, std::hypot(u[2 * i], u[2 * i + 1]));
  return max_speed;
}

}  // namespace hybridnav::controller
