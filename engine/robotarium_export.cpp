#include "engine/robotarium_export.hpp"

#include "common/number_text.hpp"
#include "controller/local_barrier.hpp"
#include "controller/robotarium.hpp"
#include "engine/robotarium_export_python.hpp"
#include "engine/tick_clock.hpp"

#include <cmath>
#include <sstream>

namespace hybridnav::engine {

namespace {

using controller::CompiledPolynomials;

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "math.inf" : "-math.inf";
  if (std::isnan(v)) return "math.nan";
  std::string t = common::shortest_text(v);
  // A Python float literal: "3" would be an int.
  if (t.find_first_of(".eE") == std::string::npos) t += ".0";
  return t;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') out.push_back('\\');
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out.push_back(c);
  }
  return out + "\"";
}

// Variable v of an n_vars-long state as the paper names it: x1, y1, x2, ... (or x, y for 2 local).
std::string var_name(std::uint32_t v, std::size_t n_vars, bool local) {
  if (local && n_vars == 2) return v == 0 ? "x" : "y";
  return std::string(v % 2 == 0 ? "x" : "y") + std::to_string(v / 2 + 1);
}

// One compiled polynomial vector as a Python `Polynomials(...)` literal, one term per line, the
// monomial in a comment.
std::string polynomials_literal(const CompiledPolynomials& p, bool local) {
  std::ostringstream o;
  o << "Polynomials(n_out=" << p.size() << ", n_vars=" << p.n_vars() << ", terms=[";
  const auto coeff = p.coefficients();
  const auto out = p.term_outputs();
  const auto begin = p.term_factor_begin();
  const auto vars = p.factor_vars();
  const auto exps = p.factor_exponents();
  for (std::size_t t = 0; t < coeff.size(); ++t) {
    o << "\n    (" << num(coeff[t]) << ", " << out[t] << ", (";
    std::string mono;
    for (std::uint32_t k = begin[t]; k < begin[t + 1]; ++k) {
      o << "(" << vars[k] << ", " << exps[k] << "),";
      if (!mono.empty()) mono += "*";
      mono += var_name(vars[k], p.n_vars(), local);
      if (exps[k] != 1) mono += "^" + std::to_string(exps[k]);
    }
    o << ")),  # output " << out[t] << ": " << (mono.empty() ? "1" : mono);
  }
  o << "\n])";
  return o.str();
}

template <typename T>
std::string list_literal(const std::vector<T>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    if constexpr (std::is_floating_point_v<T>) {
      s += num(v[i]);
    } else {
      s += std::to_string(v[i]);
    }
  }
  return s + "]";
}

const char* chi_scaling_name(controller::ChiScaling c) {
  switch (c) {
    case controller::ChiScaling::Constant:
      return "constant";
    case controller::ChiScaling::UnitSpeed:
      return "unit_speed";
    case controller::ChiScaling::ArriveThenPatrol:
      return "arrive_then_patrol";
  }
  return "constant";
}

// The fixed part of main.py: numpy transcriptions of hybridnav's controller tick. Each keeps the
// C++ code's order of operations, so that the exported controller computes what hybridnav's does
// to the last bit or nearly (math.log/exp/cos/sin are the C library's, as in C++).
constexpr const char* kHybridFunctions = R"PY(

# =====================================================================================
# The controller: numpy transcriptions of hybridnav's controller/ (same order of operations)
# =====================================================================================

class Polynomials:
    """A vector of polynomials in a monomial table (hybridnav's CompiledPolynomials): term
    (c, i, ((v, e), ...)) adds c * prod x[v]**e to output i; values() and jacobian() evaluate
    them (integer powers by repeated squaring, terms summed in table order)."""

    def __init__(self, n_out, n_vars, terms):
        self.n_out = n_out
        self.n_vars = n_vars
        width = max([len(f) for _, _, f in terms] + [1])
        count = len(terms)
        self.coeff = np.array([c for c, _, _ in terms], dtype=float)
        self.out = np.array([i for _, i, _ in terms], dtype=np.intp)
        self.var = np.zeros((count, width), dtype=np.intp)
        self.exp = np.zeros((count, width), dtype=np.int64)
        # The Jacobian's nonzeros in row-major order of (output, variable).
        pattern = sorted({(i, v) for _, i, f in terms for v, _ in f})
        slot_of = {key: z for z, key in enumerate(pattern)}
        self.jac_rows = np.array([r for r, _ in pattern], dtype=np.intp)
        self.jac_cols = np.array([c for _, c in pattern], dtype=np.intp)
        self.slot = np.full((count, width), -1, dtype=np.intp)
        for t, (_, i, factors) in enumerate(terms):
            for k, (v, e) in enumerate(factors):
                self.var[t, k] = v
                self.exp[t, k] = e
                self.slot[t, k] = slot_of[(i, v)]
        self.mask = self.slot >= 0
        self.dexp = np.maximum(self.exp - 1, 0)
        self.dcoeff = self.coeff[:, None] * self.exp.astype(float)

    def values(self, x):
        """p(x) for x of shape (..., n_vars): shape (..., n_out)."""
        powers = ipow(x[..., self.var], self.exp)
        prod = self.coeff * powers[..., 0]
        for k in range(1, powers.shape[-1]):
            prod = prod * powers[..., k]
        out = np.zeros(x.shape[:-1] + (self.n_out,))
        np.add.at(out.T, self.out, prod.T)
        return out

    def values_and_jacobian(self, x):
        """p(x) and the nonzeros of dp/dx at (jac_rows, jac_cols)."""
        xv = x[..., self.var]
        powers = ipow(xv, self.exp)
        width = powers.shape[-1]
        prod = self.coeff * powers[..., 0]
        for k in range(1, width):
            prod = prod * powers[..., k]
        values = np.zeros(x.shape[:-1] + (self.n_out,))
        np.add.at(values.T, self.out, prod.T)
        d = np.empty(powers.shape)
        for k in range(width):
            dk = self.dcoeff[:, k] * ipow(xv[..., k], self.dexp[:, k])
            for j in range(width):
                if j != k:
                    dk = dk * powers[..., j]
            d[..., k] = dk
        jac = np.zeros(x.shape[:-1] + (len(self.jac_rows),))
        np.add.at(jac.T, self.slot[self.mask], d[..., self.mask].T)
        return values, jac


def ipow(base, e):
    """base ** e elementwise for integers e >= 0, by repeated squaring (as hybridnav's ipow)."""
    r = np.ones(np.broadcast(base, e).shape)
    b = np.array(base, dtype=float, copy=True)
    e = np.array(e, copy=True)
    while True:
        r = np.where((e & 1) == 1, r * b, r)
        e = e >> 1
        if not np.any(e > 0):
            return r
        b = np.where(e > 0, b * b, b)


FACTOR_FLOOR = 1e-12  # oriented barrier factors at or below this count as collisions (clamped)


class Field:
    """One evaluation of the field at (x, k): V, log b, f = exp(f_log_scale) f_hat, l, rho."""
    pass


def evaluate_field(x, k):
    """The field f(x, k) (23) in log-scaled form, with V = |p|^2, rho (24) and l = grad V . f (7).

    x = (x1, y1, ..., xN, yN) of the points P (m); k = (gamma1, gamma2, chi_1, ...). BARRIER says
    how the factors make b: "product" (Lemma 1) or "local" (each factor saturated at its delta)."""
    e = Field()
    e.collision = False
    e.min_factor = math.inf
    e.speed_up_cap = 0.0
    # Targets (14): p, J = dp/dx, a = V = |p|^2, grad a = 2 J^T p.
    p, jac = TARGETS.values_and_jacobian(x)
    e.p, e.jac = p, jac
    a = 0.0
    for value in p.tolist():
        a += value * value
    e.V = a
    grad_a = np.zeros(n)
    np.add.at(grad_a, TARGETS.jac_cols, 2.0 * jac * p[TARGETS.jac_rows])

    # The barrier b in log form: log b = sum log(factor), grad log b = sum grad factor / factor.
    grad_log_b = np.zeros(n)
    log_b = 0.0
    log_b_group = None
    if BARRIER == "local":
        log_b_group = [0.0] * N_GROUPS if GROUPED_BARRIER else None
        GRID.build(x.tolist(), LOCAL_CUTOFF_M)
        log_b = local_barrier(x, e, grad_log_b, log_b_group)
    else:
        if W > 0:
            # Obstacles (17): s_w(x_i, y_i) oriented so that sign * s_w > 0 is free.
            values, ojac = OBSTACLES.values_and_jacobian(x.reshape(N, 2))
            for i in range(N):
                oriented = []
                for w in range(W):
                    value = floor_factor(e, OBSTACLE_SIGN[i * W + w] * values[i, w])
                    log_b += math.log(value)
                    oriented.append(value)
                for z in range(len(OBSTACLES.jac_rows)):
                    w = OBSTACLES.jac_rows[z]
                    grad_log_b[2 * i + OBSTACLES.jac_cols[z]] += OBSTACLE_SIGN[i * W + w] * ojac[i, z] / oriented[w]
        # Pairs (18): c_ij = |x_i - x_j|^2 - (r_i + r_j)^2.
        xs = x.tolist()
        for i in range(N):
            for j in range(i + 1, N):
                dx = xs[2 * i] - xs[2 * j]
                dy = xs[2 * i + 1] - xs[2 * j + 1]
                r = RADII[i] + RADII[j]
                c = floor_factor(e, dx * dx + dy * dy - r * r)
                log_b += math.log(c)
                gx = 2.0 * dx / c
                gy = 2.0 * dy / c
                grad_log_b[2 * i] += gx
                grad_log_b[2 * i + 1] += gy
                grad_log_b[2 * j] -= gx
                grad_log_b[2 * j + 1] -= gy
    e.log_b = log_b

    # h = f_b + g chi (Algorithm 1's fields; chi scaled as the scenario's chi_mode says).
    fb = F_B.values(x)
    h = fb.copy()
    rd = None
    if H > 0:
        g = G.values(x)
        if CHI_SCALING in ("unit_speed", "arrive_then_patrol"):
            norm2 = np.zeros(H)
            np.add.at(norm2, G_COL, g * g)
            chi = np.array([k[2 + c] / max(math.sqrt(norm2[c]), 1e-9) for c in range(H)])
            if CHI_SCALING == "arrive_then_patrol":
                rd = row_distances2(p, jac)
                for c in range(H):
                    D = 0.0
                    for q in range(COLUMN_ROW_OFFSETS[c], COLUMN_ROW_OFFSETS[c + 1]):
                        D += rd[COLUMN_ROWS[q]]
                    chi[c] /= 1.0 + D / (CHI_ARRIVAL_DISTANCE_M * CHI_ARRIVAL_DISTANCE_M)
        else:
            chi = np.array(k[2:2 + H], dtype=float)
        if BARRIER == "local" and LOCAL_SLIDE > 0.0:
            add_slide(k, g, grad_log_b, chi)
        np.add.at(h, G_ROW, g * chi[G_COL])

    e.h = h
    # p^T Lambda p.
    lam = LAMBDA.values(x)
    plp = 0.0
    for z in range(len(LAMBDA_ROW)):
        plp += p[LAMBDA_ROW[z]] * lam[z] * p[LAMBDA_COL[z]]
    e.p_lambda_p = plp

    if log_b_group is not None and N_GROUPS > 0:
        # b per robot group (the local barrier's scope: group).
        if rd is None:
            rd = row_distances2(p, jac)
        log_yield = patrol_yield_group(x, fb, h, rd) if H > 0 else []
        local_group_field(e, k, a, plp, log_b, log_b_group, log_yield, p, lam, fb, h, grad_a, grad_log_b)
        e.speed_up_cap = arrival_speed_up_cap(rd, log_b_group)
        e.log_v_decay_rate = decay_rate(e, k)
        return e

    # (23) f = gamma1 b^2 h - gamma2 a eta, eta = grad(a / b) = (grad a - a grad log b) / b (20),
    # as exp(S) f_hat.
    g1, g2 = k[0], k[1]
    u1 = math.log(g1) + 2.0 * log_b
    u2 = math.log(g2) - log_b
    S_ = max(u1, u2) if a > 0.0 else u1
    c1 = math.exp(u1 - S_)
    c2 = math.exp(u2 - S_) if a > 0.0 else 0.0
    d = grad_a - a * grad_log_b
    if BARRIER == "local" and LOCAL_SWIRL != 0.0:
        # The swirl: (I + kappa R) in each robot's block.
        dd = d.copy()
        for i in range(N):
            dx, dy = d[2 * i], d[2 * i + 1]
            dd[2 * i] = dx - LOCAL_SWIRL * dy
            dd[2 * i + 1] = dy + LOCAL_SWIRL * dx
        d = dd
    e.eta_direction = d
    grad_a_dot_d = 0.0
    for ga, di in zip(grad_a.tolist(), d.tolist()):
        grad_a_dot_d += ga * di
    e.f_hat = c1 * h - c2 * a * d
    e.f_log_scale = S_

    # l = gamma1 (-2 b^2 p'Lambda p) + gamma2 (-a grad a . d / b) (7) and rho (24), times exp(-M).
    M = max(2.0 * log_b, -log_b, LOG_B_MIN)
    e.l_log_scale = M
    e.a1 = -2.0 * math.exp(2.0 * log_b - M) * plp
    e.a2 = -a * math.exp(-log_b - M) * grad_a_dot_d
    e.rho_scaled = 0.5 * K_RANGES[0][0] * math.exp(LOG_B_MIN - M) * plp
    e.log_v_decay_rate = decay_rate(e, k)
    return e


def decay_rate(e, k):
    """log(-l / V) at k (log 1/s): V's relative decay rate along f; NaN where l >= 0 or V = 0."""
    l_scaled = k[0] * e.a1 + k[1] * e.a2
    if l_scaled < 0.0 and e.V > 0.0:
        return e.l_log_scale + math.log(-l_scaled) - math.log(e.V)
    return math.nan


def floor_factor(e, value):
    """An oriented barrier factor as it enters b: at or below FACTOR_FLOOR a collision (clamped)."""
    e.min_factor = min(e.min_factor, value)
    if not (value > FACTOR_FLOOR):
        e.collision = True
        value = FACTOR_FLOOR
    return value


def row_distances2(p, jac):
    """p_r^2 / |grad p_r|^2 of each target row: its squared first-order distance to its level set (m^2)."""
    rd = np.zeros(S)
    np.add.at(rd, TARGETS.jac_rows, jac * jac)
    return [p[r] * p[r] / max(rd[r], 1e-18) for r in range(S)]


def jump_margin(e, k):
    """(l + mu rho) / exp(M): (x, k) is in the jump set D when it is >= 0 (10)."""
    return k[0] * e.a1 + k[1] * e.a2 + MU * e.rho_scaled


def in_jump_set(e, k):
    """D beyond round-off: V above the tolerance and l + mu rho >= 0 by more than 1e-9 of its terms."""
    if e.V <= JUMP_V_TOLERANCE:
        return False
    margin = jump_margin(e, k)
    size = abs(k[0] * e.a1) + abs(k[1] * e.a2) + MU * abs(e.rho_scaled)
    return margin >= 1e-9 * size and size > 0.0


def clamp(v, lo, hi):
    return lo if v < lo else hi if v > hi else v


def clamp_target(rng, current):
    lo, hi, _, weight, target = rng
    return clamp(target if weight > 0 else current, lo, hi)


def best_corner(a1, a2, r1, r2):
    """The corner of the box A where a1 g1 + a2 g2 is smallest (ties: the one Pi prefers)."""
    best, best_l, best_pi = None, math.inf, math.inf
    for g1 in (r1[0], r1[1]):
        for g2 in (r2[0], r2[1]):
            l = a1 * g1 + a2 * g2
            pi = r1[3] * (g1 - r1[4]) * (g1 - r1[4]) + r2[3] * (g2 - r2[4]) * (g2 - r2[4])
            if l < best_l or (l == best_l and pi < best_pi):
                best, best_l, best_pi = (g1, g2), l, pi
    return best


def minimise_on_active_line(a_u, a_v, r, ru, rv, cur_u, cur_v):
    """min w_u (u - c_u)^2 + w_v (v - c_v)^2 on a_u u + a_v v = -r inside the box; None if it misses."""
    m = -a_u / a_v
    b0 = -r / a_v
    lo, hi = ru[0], ru[1]
    if m != 0.0:
        e1 = (rv[0] - b0) / m
        e2 = (rv[1] - b0) / m
        lo = max(lo, min(e1, e2))
        hi = min(hi, max(e1, e2))
    if lo > hi:
        return None
    any_weight = ru[3] > 0 or rv[3] > 0
    w_u = ru[3] if any_weight else 1.0
    w_v = rv[3]
    c_u = ru[4] if ru[3] > 0 else cur_u
    c_v = rv[4] if rv[3] > 0 else cur_v
    denom = w_u + w_v * m * m
    u = clamp((w_u * c_u - w_v * m * (b0 - c_v)) / denom if denom > 0 else cur_u, lo, hi)
    v = clamp(b0 + m * u, rv[0], rv[1])
    return u, v


def jump_map(e, k):
    """The jump (10b): k+ = argmin of Pi over Xi(x) = {kappa in A : l(x, kappa) <= -rho(x)}.

    l is linear in (gamma1, gamma2) and independent of chi: an exact 2-D QP in (gamma1, gamma2)
    (the box, one linear constraint) and a clamp of each chi to its range. Returns (k+, Xi empty)."""
    a1, a2, r = e.a1, e.a2, e.rho_scaled
    r1, r2 = K_RANGES[0], K_RANGES[1]
    corner = best_corner(a1, a2, r1, r2)
    chi = [clamp_target(K_RANGES[c], k[c]) for c in range(2, len(K_RANGES))]
    if a1 * corner[0] + a2 * corner[1] > -r:
        return [corner[0], corner[1]] + chi, True  # Xi is empty: the corner that makes l smallest
    u0 = clamp_target(r1, k[0])
    v0 = clamp_target(r2, k[1])
    if a1 * u0 + a2 * v0 <= -r:
        return [u0, v0] + chi, False
    if abs(a2) >= abs(a1):
        sol = minimise_on_active_line(a1, a2, r, r1, r2, k[0], k[1])
    else:
        sol = minimise_on_active_line(a2, a1, r, r2, r1, k[1], k[0])
        sol = None if sol is None else (sol[1], sol[0])
    if sol is None:
        return [corner[0], corner[1]] + chi, False
    g1, g2 = sol
    if a1 * g1 + a2 * g2 > -r + 1e-12 * (abs(a1 * g1) + abs(a2 * g2) + r):
        return [corner[0], corner[1]] + chi, False
    return [g1, g2] + chi, False


def scale_velocities(S_, u_hat, theta, speed_up, log_cap=math.inf):
    """(26) v_i = e_i . u_i, w_i = e_i_perp . u_i / L_i on the mantissa u_hat of exp(S_) u_hat, then
    one factor F for all robots (Section 5): F = min{exp(S_), s vmax_i / |v_i|, s wmax_i / |w_i|}
    (with speed_up without exp(S_), at most exp(S_ + log_cap)). Returns (v, w, u = F u_hat, log F - S_)."""
    v = [0.0] * N
    w = [0.0] * N
    log_limit = math.inf
    for i in range(N):
        c = math.cos(theta[i])
        s = math.sin(theta[i])
        ux, uy = u_hat[2 * i], u_hat[2 * i + 1]
        v[i] = c * ux + s * uy
        w[i] = (-s * ux + c * uy) / LOOKAHEAD_M[i]
        if v[i] != 0.0:
            log_limit = min(log_limit, math.log(SPEED_FRACTION * V_MAX_MPS[i] / abs(v[i])))
        if w[i] != 0.0:
            log_limit = min(log_limit, math.log(SPEED_FRACTION * OMEGA_MAX_RADPS[i] / abs(w[i])))
    log_g = min(log_limit, S_ + log_cap) if speed_up else min(S_, log_limit)
    if not math.isfinite(log_g):
        log_g = min(S_, 700.0)
    gain = math.exp(min(log_g, 700.0))
    return [vi * gain for vi in v], [wi * gain for wi in w], [gain * ui for ui in u_hat], log_g - S_


def unicycle_commands(e, theta):
    """(26) and the uniform scaling of Section 5 on the field f = exp(S) f_hat (velocity_scaling:
    barrier_bounded caps F at exp(S + the field's speed-up bound)): (2 x N commands, log F - S)."""
    cap = e.speed_up_cap if BARRIER_BOUNDED else math.inf
    if RATE_BOUND_PER_S > 0.0:
        # velocity_scaling: rate_bounded: F no larger than makes V decay at 2 RATE_BOUND_PER_S.
        rate = math.log(2.0 * RATE_BOUND_PER_S) - e.log_v_decay_rate
        cap = min(cap, 0.0 if math.isnan(rate) else max(rate, 0.0))
    v, w, _, log_f = scale_velocities(e.f_log_scale, e.f_hat.tolist(), theta, SPEED_UP, cap)
    return np.array([v, w]), log_f


class ControllerState:
    """The hybrid state: k = (gamma1, gamma2, chi...), the time of the last jump, the jump count."""

    def __init__(self):
        self.k = [r[2] for r in K_RANGES]
        self.last_jump_time_s = -math.inf
        self.jumps = 0


def controller_step(state, t, P, theta, poses):
    """One tick of the hybrid controller: jump if (x, k) is in D after the dwell time, then f(x, k),
    (26) and the uniform scaling. Returns (2 x N commands (v, w), log row)."""
    e = evaluate_field(P, state.k)
    jumped = xi_empty = False
    if t - state.last_jump_time_s >= DWELL_TIME_S and in_jump_set(e, state.k):
        state.k, xi_empty = jump_map(e, state.k)
        jumped = True
        state.last_jump_time_s = t
        state.jumps += 1
        e = evaluate_field(P, state.k)
    dxu, log_f = unicycle_commands(e, theta)
    row = [t, float(jumped), float(xi_empty), e.V, e.log_b, jump_margin(e, state.k), log_f] + list(state.k)
    return dxu, row
)PY";

// controller.type barrier_certificate with a robotarium pipeline: rps's own barrier certificates and
// si_to_uni around hybridnav's nominal (controller/baseline_controllers.hpp, step_robotarium).
constexpr const char* kBarrierFunctions = R"PY(

# =====================================================================================
# The barrier certificates, as hybridnav's robotarium pipelines run them (rps's own functions)
# =====================================================================================

import rps.utilities.barrier_certificates as barrier_certificates  # noqa: E402
from rps.utilities.transformations import create_si_to_uni_dynamics  # noqa: E402

# rps stops cvxopt at reltol = feastol = 1e-2, which moves its path by millimetres; hybridnav solves
# the QP exactly. Tightened as tests/python/test_rps_equivalence.py does (cvxopt comes with rps).
barrier_certificates.options.update(reltol=1e-9, feastol=1e-9, abstol=1e-11, maxiters=200)

if PIPELINE == "robotarium":
    SAFETY = barrier_certificates.create_si_barrier_certificate_with_boundary(
        safety_radius=SAFETY_RADIUS_M, barrier_gain=BARRIER_GAIN, magnitude_limit=MAX_SPEED_MPS,
        boundary_points=np.array(BOUNDARY_POINTS))
else:
    SAFETY = barrier_certificates.create_uni_barrier_certificate_with_boundary(
        safety_radius=SAFETY_RADIUS_M, barrier_gain=BARRIER_GAIN, projection_distance=PROJECTION_DISTANCE_M,
        velocity_magnitude_limit=MAX_SPEED_MPS, boundary_points=np.array(BOUNDARY_POINTS))
SI_TO_UNI = create_si_to_uni_dynamics(linear_velocity_gain=SI_TO_UNI_GAIN,
                                      angular_velocity_limit=SI_TO_UNI_ANGULAR_LIMIT)


def controller_step(state, t, P, theta, poses):
    """One tick of the barrier certificates: the nominal task_gain (f_b + g chi(0)) at the axle
    midpoints, clipped per robot to NOMINAL_LIMIT_MPS, then rps's barrier and si_to_uni."""
    e = evaluate_field(poses[:2, :].T.reshape(-1), state.k)
    h = e.h.tolist()
    dxi = np.zeros((2, N))
    for i in range(N):
        ux = TASK_GAIN * h[2 * i]
        uy = TASK_GAIN * h[2 * i + 1]
        norm = math.sqrt(ux * ux + uy * uy)
        if norm > NOMINAL_LIMIT_MPS:
            ux = NOMINAL_LIMIT_MPS * ux / norm
            uy = NOMINAL_LIMIT_MPS * uy / norm
        dxi[0, i], dxi[1, i] = ux, uy
    if PIPELINE == "robotarium":
        dxu = SI_TO_UNI(SAFETY(dxi, poses[:2, :]), poses)
    else:
        dxu = SAFETY(SI_TO_UNI(dxi, poses), poses)
    row = [t, 0.0, 0.0, e.V, e.log_b, math.nan, 0.0] + list(state.k)
    return dxu, row
)PY";

// The Robotarium loop: rps's API, the poses and the log saved every iteration.
constexpr const char* kMainLoop = R"PY(

# =====================================================================================
# The experiment
# =====================================================================================

def points_P(poses):
    """P = the axle midpoint (rps's pose) + L (cos theta, sin theta): the points the controller steers."""
    P = np.empty(n)
    for i in range(N):
        P[2 * i] = poses[0, i] + LOOKAHEAD_M[i] * math.cos(poses[2, i])
        P[2 * i + 1] = poses[1, i] + LOOKAHEAD_M[i] * math.sin(poses[2, i])
    return P


def main():
    r = robotarium.Robotarium(number_of_robots=N, show_figure=True, initial_conditions=INITIAL_CONDITIONS,
                              sim_in_real_time=True)
    # Every iteration's poses (before its command) and the controller's log, in np.save's format,
    # written as they are made (a run cut short keeps what it did): POSES_FILE holds
    # (ITERATIONS + 1) x 3 x N poses, NaN where not reached; LOG_FILE one row per iteration.
    poses_log = np.lib.format.open_memmap(POSES_FILE, mode="w+", dtype=np.float64, shape=(ITERATIONS + 1, 3, N))
    poses_log[:] = np.nan
    controller_log = np.lib.format.open_memmap(LOG_FILE, mode="w+", dtype=np.float64,
                                               shape=(ITERATIONS, len(LOG_COLUMNS)))
    controller_log[:] = np.nan
    state = ControllerState()
    ids = np.arange(N)
    for it in range(ITERATIONS):
        x = r.get_poses()
        poses_log[it] = x
        dxu, row = controller_step(state, it * TIME_STEP, points_P(x), x[2, :].tolist(), x)
        controller_log[it] = row
        r.set_velocities(ids, dxu)
        r.step()
        if it % 30 == 29:
            poses_log.flush()
            controller_log.flush()
    poses_log[ITERATIONS] = r.get_poses()
    poses_log.flush()
    controller_log.flush()
    del poses_log, controller_log
    print("hybridnav export: %d iterations, %d jumps of k" % (ITERATIONS, state.jumps))
    r.debug()  # rps's end-of-run report: the counted errors


if __name__ == "__main__":
    main()
)PY";

void check_limits(const worlds::Scenario& s, const RobotariumLimits& lim) {
  const double* b = lim.boundaries;
  if (s.robots.size() > lim.max_robots) {
    throw ExportRefused("the scenario has " + std::to_string(s.robots.size()) + " robots; the Robotarium has " +
                        std::to_string(lim.max_robots));
  }
  const auto& a = s.arena;
  if (a.x_min_m < b[0] || a.x_max_m > b[1] || a.y_min_m < b[2] || a.y_max_m > b[3]) {
    throw ExportRefused("the arena [" + num(a.x_min_m) + ", " + num(a.x_max_m) + "] x [" + num(a.y_min_m) + ", " +
                        num(a.y_max_m) + "] m is not inside the Robotarium's boundaries [-1.6, 1.6] x [-1, 1] m");
  }
  std::vector<double> px, py;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    const double x = r.initial.x_m - r.lookahead_m * std::cos(r.initial.theta_rad);
    const double y = r.initial.y_m - r.lookahead_m * std::sin(r.initial.theta_rad);
    const double m = lim.robot_radius_m;
    if (x < b[0] + m || x > b[1] - m || y < b[2] + m || y > b[3] - m) {
      throw ExportRefused("robot " + std::to_string(i + 1) + " starts with its axle midpoint at (" + num(x) + ", " +
                          num(y) + ") m, not " + num(m) +
                          " m inside the Robotarium's boundaries [-1.6, 1.6] x [-1, 1] m (robots[" + std::to_string(i) +
                          "])");
    }
    px.push_back(x + lim.init_projection_m * std::cos(r.initial.theta_rad));
    py.push_back(y + lim.init_projection_m * std::sin(r.initial.theta_rad));
  }
  for (std::size_t i = 0; i < px.size(); ++i) {
    for (std::size_t j = i + 1; j < px.size(); ++j) {
      const double d = std::hypot(px[i] - px[j], py[i] - py[j]);
      if (d < lim.init_min_separation_m) {
        throw ExportRefused(
            "robots " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
            " start too close for the Robotarium's initialization drive: its barrier keeps the points " +
            num(lim.init_projection_m) + " m ahead of the axles " + num(lim.init_min_separation_m) +
            " m apart, and they are " + common::significant_text(d, 3) + " m apart");
      }
    }
  }
}

void check_controller(const worlds::Scenario& s, const ControllerSetup& setup) {
  switch (s.controller.type) {
    case controller::ControllerType::Hybrid:
      break;
    case controller::ControllerType::BarrierCertificate:
      if (s.controller.barrier_certificate.pipeline == controller::BarrierPipeline::Hybridnav &&
          s.controller.baseline.mapping != controller::UnicycleMapping::FeedbackLinearization) {
        throw ExportRefused(
            "controller.baseline.unicycle_map: si_to_uni with the barrier certificates' hybridnav pipeline has no "
            "export (the scenario's checks refuse it too: si_to_uni maps the axle midpoint's velocity)");
      }
      break;
    case controller::ControllerType::Orca:
      if (s.controller.baseline.mapping != controller::UnicycleMapping::FeedbackLinearization) {
        throw ExportRefused(
            "controller.baseline.unicycle_map: si_to_uni with controller.type orca has no export (the scenario's "
            "checks refuse it too: si_to_uni maps the axle midpoint's velocity, ORCA acts on P)");
      }
      break;
    case controller::ControllerType::External:
      throw ExportRefused("controller.type external has no controller to export (Python commands the robots)");
  }
  (void)setup;
  // The pose filter and the wheel calibration run in hybridnav's physics runs (engine/state_estimation):
  // the script would drop them without a word.
  if (s.estimation.pose_filter != worlds::EstimationSettings::PoseFilter::None) {
    throw ExportRefused(
        "estimation.pose_filter: kalman has no export (the filter runs in hybridnav's physics runs only; the script "
        "steers on rps's poses as they come)");
  }
  if (s.estimation.wheel_calibration != worlds::EstimationSettings::WheelCalibration::None) {
    throw ExportRefused(
        "estimation.wheel_calibration: online has no export (the calibration runs in hybridnav's physics runs only)");
  }
  if (s.timing.control_period_s != controller::RobotariumConstants::time_step_s) {
    throw ExportRefused("timing.control_period_s must be the Robotarium's 0.033 s");
  }
}

}  // namespace

std::vector<std::string> robotarium_export_overrides() {
  return {"kinematic.model=unicycle", "kinematic.integrator=robotarium"};
}

RobotariumExport export_robotarium(const worlds::Scenario& s, const ControllerSetup& setup, const std::string& label,
                                   const RobotariumLimits& limits) {
  check_limits(s, limits);
  check_controller(s, setup);
  const auto& m = *setup.model;
  RobotariumExport ex;
  const double T = s.timing.control_period_s;
  ex.iterations = TickClock(s).tick_count();
  const std::size_t N = m.n_agents;

  std::ostringstream o;
  o << "#!/usr/bin/env python3\n"
    << "\"\"\"Robotarium submission written by `hybridnav export robotarium` from " << label << " (scenario " << s.name
    << ").\n\n"
    << (s.controller.type == controller::ControllerType::Orca
            ? "controller.type orca: ORCA on the points P with the nominal below, as hybridnav runs it (numpy only).\n"
        : s.controller.type == controller::ControllerType::BarrierCertificate
            ? "controller.type barrier_certificate: the barrier certificates on the nominal below, as hybridnav runs "
              "them.\n"
            : "")
    << "The scenario's hybrid controller (Cen Cheng et al. 2023) as `hybridnav design` resolves it: the\n"
    << "polynomials p, f_b, g, Lambda and the obstacles s_w as hybridnav compiled them, the barrier b\n"
    << "(Lemma 1) in log form, the field f(x, k) (23), V and rho (24), l = grad V . f (7), the jump test and\n"
    << "the jump (10), the feedback linearization (26) and the uniform scaling of Section 5.\n"
    << "Needs numpy and rps only. Each iteration: get_poses (the axle midpoints), the points P = pose + L e(theta),\n"
    << "one controller tick, set_velocities (v, w), step. Saves " << kExportPosesFile << " and " << kExportLogFile
    << "\n(np.save format) for `hybridnav import robotarium`.\n\"\"\"\n"
    << "import math\n\nimport numpy as np\nimport rps.robotarium as robotarium\n\n"
    << "SCENARIO = " << quoted(s.name) << "\n"
    << "N = " << N << "  # robots\n"
    << "n = 2 * N  # state dimension: x = (x1, y1, ..., xN, yN), the points P (m)\n"
    << "TIME_STEP = " << num(T) << "  # s, the Robotarium's iteration\n"
    << "ITERATIONS = " << ex.iterations << "  # timing.duration_s = " << num(s.timing.duration_s) << " s\n"
    << "POSES_FILE = \"" << kExportPosesFile << "\"\n"
    << "LOG_FILE = \"" << kExportLogFile << "\"\n";
  std::vector<std::string> cols = {"t_s",         "jumped", "xi_empty", "V",     "log_b",
                                   "jump_margin", "log_F",  "gamma1",   "gamma2"};
  for (std::size_t c = 0; c < m.h; ++c) cols.push_back("chi_" + std::to_string(c + 1));
  o << "LOG_COLUMNS = [";
  for (std::size_t i = 0; i < cols.size(); ++i) o << (i ? ", " : "") << '"' << cols[i] << '"';
  o << "]\n\n";
  // Initial conditions in rps's convention: the axle midpoint, P - L e(theta).
  o << "# Initial poses (rps's convention: the wheel-axle midpoint x, y in m and theta in rad), from the\n"
    << "# scenario's points P: pose = P - L (cos theta, sin theta).\n"
    << "INITIAL_CONDITIONS = np.array([\n";
  std::vector<double> lookahead, vmax, wmax;
  for (std::size_t row = 0; row < 3; ++row) {
    o << "    [";
    for (std::size_t i = 0; i < N; ++i) {
      const auto& r = s.robots[i];
      const double v = row == 0   ? r.initial.x_m - r.lookahead_m * std::cos(r.initial.theta_rad)
                       : row == 1 ? r.initial.y_m - r.lookahead_m * std::sin(r.initial.theta_rad)
                                  : r.initial.theta_rad;  // as hybridnav starts (rps wraps it at its first step)
      o << (i ? ", " : "") << num(v);
    }
    o << "],\n";
  }
  o << "])\n";
  for (const auto& u : m.unicycle) {
    lookahead.push_back(u.lookahead_m);
    vmax.push_back(u.v_max_mps);
    wmax.push_back(u.omega_max_radps);
  }
  o << "LOOKAHEAD_M = " << list_literal(lookahead) << "  # L_i (26)\n"
    << "V_MAX_MPS = " << list_literal(vmax) << "\n"
    << "OMEGA_MAX_RADPS = " << list_literal(wmax) << "\n"
    << "SPEED_FRACTION = " << num(setup.scaling.fraction) << "  # s: the limits used are s vmax_i, s wmax_i\n"
    << "SPEED_UP = " << (setup.scaling.speed_up ? "True" : "False") << "  # velocity_scaling: to_limit\n"
    << "RADII = " << list_literal(m.radii_m) << "  # collision radii r_i (m)\n"
    << "S = " << m.s << "  # target polynomials\n"
    << "H = " << m.h << "  # columns of g\n"
    << "W = " << m.obstacle_names.size() << "  # obstacles\n"
    << "MU = " << num(m.hybrid.mu) << "\n"
    << "DWELL_TIME_S = " << num(m.hybrid.dwell_time_s) << "\n"
    << "JUMP_V_TOLERANCE = " << num(m.hybrid.jump_v_tolerance) << "\n"
    << "LOG_B_MIN = " << num(m.log_b_min) << "  # log b_min of rho (24)\n"
    << "CHI_SCALING = \"" << chi_scaling_name(m.hybrid.chi_scaling) << "\"\n"
    << "CHI_ARRIVAL_DISTANCE_M = " << num(m.hybrid.chi_arrival_distance_m) << "\n"
    << "COLUMN_ROW_OFFSETS = " << list_literal(m.column_row_offsets) << "\n"
    << "COLUMN_ROWS = " << list_literal(m.column_rows) << "\n"
    << "# The parameter box A and Pi: (min, max, initial, weight, target) of gamma1, gamma2, chi_1, ...\n"
    << "K_RANGES = [\n";
  for (const auto& r : m.k_ranges) {
    o << "    (" << num(r.min) << ", " << num(r.max) << ", " << num(r.initial) << ", " << num(r.weight) << ", "
      << num(r.target) << "),\n";
  }
  o << "]\n";
  o << "OBSTACLE_NAMES = [";
  for (std::size_t w = 0; w < m.obstacle_names.size(); ++w) o << (w ? ", " : "") << quoted(m.obstacle_names[w]);
  o << "]\n"
    << "OBSTACLE_SIGN = " << list_literal(m.obstacle_sign) << "  # per (robot, obstacle): sign * s_w > 0 is free\n"
    << "G_ROW = np.array(" << list_literal(m.g_row) << ", dtype=np.intp)\n"
    << "G_COL = np.array(" << list_literal(m.g_col) << ", dtype=np.intp)\n"
    << "LAMBDA_ROW = " << list_literal(m.lambda_row) << "\n"
    << "LAMBDA_COL = " << list_literal(m.lambda_col) << "\n";
  const bool barrier = s.controller.type == controller::ControllerType::BarrierCertificate;
  const bool orca = s.controller.type == controller::ControllerType::Orca;
  const bool local = m.barrier == controller::BarrierKind::Local;
  o << "BARRIER = \"" << (local ? "local" : "product") << "\"  # controller.barrier"
    << (setup.tuning && local && !s.locations.count("controller.barrier") ? " (chosen by tuning: auto)" : "") << "\n"
    << "BARRIER_BOUNDED = " << (setup.scaling.barrier_bounded ? "True" : "False")
    << "  # velocity_scaling: barrier_bounded\n"
    << "RATE_BOUND_PER_S = " << num(setup.scaling.rate_bound_per_s)
    << "  # velocity_scaling: rate_bounded (1/s; 0: off)\n";
  if (local) {
    std::vector<double> deltas = m.obstacle_delta;
    o << "# The local barrier: each factor enters b through its saturation at delta (docs/controller.md).\n"
      << "LOCAL_MARGIN_M = " << num(m.local_margin_m) << "\n"
      << "LOCAL_PAIR_DELTA_M2 = " << num(m.local_pair_delta_m2) << "  # 0: m (2 (r_i + r_j) + m)\n"
      << "OBSTACLE_DELTA = " << list_literal(deltas) << "  # per (robot, obstacle) (obstacle units)\n"
      << "LOCAL_CUTOFF_M = " << num(m.local_cutoff_m) << "  # pairs farther apart are beyond their delta\n"
      << "LOCAL_SWIRL = " << num(m.local_swirl) << "  # kappa of (I + kappa R) on the collision term\n"
      << "LOCAL_SLIDE = " << num(m.local_slide) << "  # kappa of the slide along g's idle columns\n"
      << "GROUPED_BARRIER = " << (m.grouped_barrier ? "True" : "False") << "  # b per robot group\n"
      << "YIELD_RELEASE = " << (m.local_yield_release ? "True" : "False") << "  # local_barrier.yield_release\n"
      << "YIELD_RELEASE_PASSES = " << controller::kYieldReleasePasses << "\n"
      << "RELEASE_ARRIVAL_FRACTION = " << num(controller::kReleaseArrivalFraction)
      << "  # the release credits only groups within this fraction of CHI_ARRIVAL_DISTANCE_M\n"
      << "N_GROUPS = " << m.n_groups << "\n"
      << "ROBOT_GROUP = " << list_literal(m.robot_group) << "\n"
      << "ROW_GROUP = " << list_literal(m.row_group) << "  # the group of each target row\n";
  }
  o << "CONTROLLER = \"" << (barrier ? "barrier_certificate" : orca ? "orca" : "hybrid") << "\"\n";
  if (barrier || orca) {
    o << "TASK_GAIN = " << num(s.controller.baseline.task_gain) << "  # u_nom = F task_gain (f_b + g chi(0))\n";
  }
  if (orca) {
    const auto& c = s.controller.orca;
    std::vector<double> radii;
    for (const auto& r : s.robots) radii.push_back(c.radius_m.value_or(r.collision_radius_m));
    o << "ORCA_TIME_HORIZON_S = " << num(c.lp.time_horizon_s) << "\n"
      << "ORCA_OBSTACLE_TIME_HORIZON_S = " << num(c.lp.obstacle_time_horizon_s) << "\n"
      << "ORCA_NEIGHBOR_DISTANCE_M = " << num(c.lp.neighbor_distance_m) << "\n"
      << "ORCA_MAX_SPEED_MPS = " << num(c.lp.max_speed_mps) << "\n"
      << "ORCA_OBSTACLE_MARGIN_M = 0.0  # the scenario's boundaries are grown by the robots' size already\n"
      << "ORCA_RADII_M = " << list_literal(radii) << "\n"
      << "KEEP_RIGHT_RAD = " << num(c.keep_right_rad) << "\n";
  }
  if (barrier) {
    const auto& b = s.controller.barrier_certificate;
    const bool uni = b.pipeline == controller::BarrierPipeline::RobotariumUnicycle;
    const double margin = b.boundary_margin_m.value_or(uni ? 0.0 : 0.1);
    const bool hn = b.pipeline == controller::BarrierPipeline::Hybridnav;
    o << "PIPELINE = \""
      << (hn    ? "hybridnav"
          : uni ? "robotarium_unicycle"
                : "robotarium")
      << "\"  # controller.barrier_certificate.pipeline\n"
      << "QP_TOLERANCE = " << num(b.tolerance) << "\n"
      << "QP_DEPENDENCE_TOLERANCE = " << num(b.dependence_tolerance) << "\n"
      << "QP_MAX_ITERATIONS = " << b.max_iterations << "  # 0: 20 (2N) + 100\n"
      << "NOMINAL_LIMIT_MPS = " << num(b.nominal_limit_mps) << "\n"
      << "SAFETY_RADIUS_M = " << num(b.safety_radius_m) << "\n"
      << "BARRIER_GAIN = " << num(b.gamma) << "\n"
      << "MAX_SPEED_MPS = " << num(b.max_speed_mps) << "\n"
      << "PROJECTION_DISTANCE_M = " << num(b.projection_distance_m) << "\n"
      << "BOUNDARY_POINTS = [" << num(s.arena.x_min_m - margin) << ", " << num(s.arena.x_max_m + margin) << ", "
      << num(s.arena.y_min_m - margin) << ", " << num(s.arena.y_max_m + margin) << "]  # the arena grown by "
      << num(margin) << " m\n"
      << "SI_TO_UNI_GAIN = " << num(s.controller.baseline.si_to_uni_gain) << "\n"
      << "SI_TO_UNI_ANGULAR_LIMIT = " << num(s.controller.baseline.si_to_uni_angular_limit_rad_s) << "\n";
  }
  o << kHybridFunctions;
  if (local) o << export_python::kLocalBarrierPython;
  if (orca || barrier) o << export_python::kBaselinePython;
  if (orca) o << export_python::kOrcaPython;
  if (barrier) {
    const bool rps_own =
        s.controller.barrier_certificate.pipeline != controller::BarrierPipeline::Hybridnav && m.obstacle_names.empty();
    if (rps_own) {
      o << kBarrierFunctions;  // rps's own barrier certificates
    } else {
      o << export_python::kBarrierQpPython;
      o << (s.controller.barrier_certificate.pipeline == controller::BarrierPipeline::Hybridnav
                ? export_python::kBarrierHybridnavPython
                : export_python::kBarrierWalledPython);
    }
  }
  o << "\n\n# The compiled polynomials (hybridnav's monomial tables; coefficients are the exact ones rounded to\n"
    << "# the nearest double).\n"
    << "TARGETS = " << polynomials_literal(m.p, false) << "  # p (14)\n"
    << "F_B = " << polynomials_literal(m.f_b, false) << "  # f_b (Algorithm 1)\n"
    << "G = " << polynomials_literal(m.g, false) << "  # the nonzeros of g at (G_ROW, G_COL)\n"
    << "LAMBDA = " << polynomials_literal(m.lambda, false) << "  # the nonzeros of Lambda at (LAMBDA_ROW, LAMBDA_COL)\n"
    << "OBSTACLES = " << polynomials_literal(m.obstacles, true) << "  # s_w(x, y) (17), in a robot's x, y\n";
  o << kMainLoop;
  ex.main_py = o.str();
  if (setup.tuning) {
    ex.notes.push_back(
        "controller.tuning: auto derived the parameters from a check run of min(20 s, timing.duration_s = " +
        num(s.timing.duration_s) + " s): export with the duration the robots will run");
  }
  if (s.kinematic.model != worlds::KinematicSettings::Model::Unicycle ||
      s.kinematic.integrator != worlds::KinematicSettings::Integrator::Robotarium) {
    ex.notes.push_back("the scenario was not loaded with kinematic.model=unicycle, kinematic.integrator=robotarium");
  }
  return ex;
}

}  // namespace hybridnav::engine
