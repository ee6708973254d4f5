#pragma once
// The baselines a reader of the paper compares against, behind the Controller interface:
// the Robotarium's single-integrator barrier certificates and ORCA. Both take their nominal
// velocity from the same scenario as the hybrid controller, so that only the safety mechanism
// differs (docs/baselines.md):
//   u_nom = F task_gain (f_b(x) + g(x) chi(0)),
// the task part of the field (23) without the barrier, with chi(0) from k(0) (constant or unit
// speed as controller.chi_mode says) and F the hybrid's uniform scaling of Section 5, so that the
// nominal moves at most at s vmax_i and s wmax_i like the hybrid. The safety filter turns u_nom
// into u; then u is mapped to (v, w) by (26) with the lookahead L_i or by the Robotarium's
// si_to_uni_dynamics (ORCA only with (26): si_to_uni maps the axle midpoint's velocity, and the
// scenario checks refuse it where the filter acts on P), and scaled uniformly down (never up: a
// factor F <= 1 keeps every barrier constraint) to s vmax_i, s wmax_i. The barrier certificates'
// robotarium pipelines replace all of this by the Robotarium's own steps (see
// BarrierCertificateController).

#include "controller/barrier_certificate.hpp"
#include "controller/command_scaling.hpp"
#include "controller/controller.hpp"
#include "controller/navigation_field.hpp"
#include "controller/orca.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace hybridnav::controller {

/// How a baseline maps the velocity of P to (v, w).
enum class UnicycleMapping {
  FeedbackLinearization,  ///< (26) with each robot's lookahead L_i
  SiToUni,                ///< Robotarium: robotarium_si_to_uni (v = k e.u, w = w_lim atan2(e_perp.u, e.u) / (pi/2))
};

/// What the baselines share: their nominal and their unicycle mapping (the scenario's
/// controller.task_gain, unicycle_map and si_to_uni keys). The command scaling F is the hybrid's,
/// passed beside it.
struct BaselineSettings {
  double task_gain{1.0};  ///< u_nom = F task_gain (f_b + g chi(0)) (1/s for point targets)
  UnicycleMapping mapping{UnicycleMapping::FeedbackLinearization};
  double si_to_uni_gain{1.0};                               ///< k of si_to_uni
  double si_to_uni_angular_limit_rad_s{3.141592653589793};  ///< w_lim of si_to_uni (rad/s)
};

/// ORCA with the robots' radii and a keep-right rule (see OrcaController): the scenario's
/// controller.orca keys.
struct OrcaSettings {
  /// The LP's horizons, neighbour distance and speed disc. Its obstacle_margin_m is not used: the
  /// controller passes 0, the model's obstacle boundaries being those of the points P already.
  OrcaLpSettings lp;
  std::optional<double> radius_m;  ///< every robot's radius (m); unset: its collision radius r_i
  /// A robot whose velocity ORCA had to change from the preferred one has its preferred velocity
  /// turned clockwise by this angle (rad), and the LPs are solved again: the "keep right"
  /// convention that breaks ORCA's deadlock in crossings (0: textbook ORCA, which deadlocks the
  /// 8-robot swap). Unconstrained robots keep their nominal exactly.
  double keep_right_rad{0.05};
};

/// Scratch of both baselines: the field, obstacle values and gradients, the solver buffers.
struct BaselineScratch : ControllerScratch {
  BaselineScratch(const NavigationModel& model);
  FieldWorkspace field;
  std::vector<double> obstacle_values, obstacle_gradients, obstacle_point, obstacle_jac;
  std::vector<double> u_nominal, u_safe;
  BarrierCertificateWorkspace qp;
  OrcaWorkspace orca;
  // The robotarium pipelines: the points the barrier acts on, its rows for the scenario's
  // obstacles and the 4 boundary walls (gain 1 and 0.4), its own QP workspace.
  std::vector<double> points, walled_values, walled_gradients, walled_gains;
  BarrierCertificateWorkspace walled_qp;
};

/// The rectangle the robotarium pipelines' boundary rows are built from: the scenario's arena (m).
struct ArenaRectangle {
  double x_min_m{-1.6}, x_max_m{1.6}, y_min_m{-1.0}, y_max_m{1.0};
};

/// What both baselines share: the model, the nominal's settings and scaling, k(0) and the scratch.
class BaselineController : public Controller {
 public:
  /// scaling: the hybrid's command scaling of the nominal (the final one is slow-only).
  BaselineController(std::shared_ptr<const NavigationModel> model, const CommandScaling& scaling,
                     BaselineSettings baseline)
      : model_(std::move(model)), scaling_(scaling), baseline_(baseline), k0_(model_->initial_k()) {}
  const NavigationModel& model() const override { return *model_; }
  std::unique_ptr<ControllerScratch> make_scratch() const override;

 protected:
  std::shared_ptr<const NavigationModel> model_;
  CommandScaling scaling_;
  BaselineSettings baseline_;
  std::vector<double> k0_;  ///< the nominal's chi(0), and the patrol test of is_stalled
};

/// The Robotarium's barrier certificates: one QP a tick (controller/barrier_certificate.hpp),
/// inside the pipeline settings.pipeline names (docs/baselines.md):
///  - Hybridnav: the nominal above (uniform F), the QP on the points P with the scenario's
///    obstacles and hybridnav's octagon, (26) (si_to_uni is refused by the scenario's checks: it
///    maps a velocity of the axle midpoint, not of P), uniform scaling down to s vmax_i, s wmax_i.
///  - Robotarium, as rps's si_barriers example with a position controller: at the axle midpoints
///    c_i = P_i - L_i e(theta_i) (rps's poses), u_nom,i = task_gain (f_b + g chi(0))(c) clipped per
///    robot to nominal_limit_mps; the QP on c with rps's octagon and the boundary rows
///    u_y <= 0.4 gamma (y_max + m - r/2 - y)^3 (and the 3 others; m = boundary_margin_m) besides
///    the scenario's obstacles; rps's si_to_uni at c; rps's wheel thresholding. With fewer than
///    2 robots the nominal passes unfiltered, and a failed QP commands zero, as rps does.
///  - RobotariumUnicycle, as rps's uni_barriers example: the same nominal mapped by si_to_uni,
///    then create_uni_barrier_certificate_with_boundary: the QP on the points c + d e(theta) with
///    radius r + 2 d (their velocities by (26) with lookahead d), back by (26)'s inverse, thresholded.
class BarrierCertificateController final : public BaselineController {
 public:
  BarrierCertificateController(std::shared_ptr<const NavigationModel> model, const CommandScaling& scaling,
                               BaselineSettings baseline, BarrierCertificateSettings settings,
                               ArenaRectangle arena = {})
      : BaselineController(std::move(model), scaling, baseline), settings_(settings), arena_(arena) {}
  ControllerType type() const override { return ControllerType::BarrierCertificate; }
  ControllerState initial_state() const override { return {}; }
  void step(const ControllerState& state, const ControllerObservation& observation, ControllerState& next,
            ControllerCommand& command, ControllerScratch& scratch) const override;

 private:
  void step_robotarium(const ControllerObservation& observation, ControllerCommand& command, BaselineScratch& ws) const;
  BarrierCertificateSettings settings_;
  ArenaRectangle arena_;
};

/// ORCA: one LP per robot a tick (controller/orca.hpp); the state keeps the velocities it
/// commanded last tick, ORCA's "current velocities".
class OrcaController final : public BaselineController {
 public:
  /// period_s: the control period, within which overlapping pairs are resolved (s).
  OrcaController(std::shared_ptr<const NavigationModel> model, const CommandScaling& scaling, BaselineSettings baseline,
                 OrcaSettings settings, double period_s);
  ControllerType type() const override { return ControllerType::Orca; }
  ControllerState initial_state() const override;
  void step(const ControllerState& state, const ControllerObservation& observation, ControllerState& next,
            ControllerCommand& command, ControllerScratch& scratch) const override;

 private:
  OrcaSettings settings_;
  std::vector<double> radii_m_;  ///< each robot's radius (m)
  double period_s_{0.033};
};

}  // namespace hybridnav::controller
