#include "engine/robotarium_export_python.hpp"

namespace hybridnav::engine::export_python {

// controller.barrier: local: controller/local_barrier.* and the local branches of navigation_field.cpp
const char* const kLocalBarrierPython = R"PY(

# =====================================================================================
# The local barrier (controller.barrier: local): controller/local_barrier.* and navigation_field.cpp
# =====================================================================================

def saturation(t):
    """S(t) and S'(t): t on [0, 1/2], 1/2 + R(2t - 1) / 2 on [1/2, 1] with R(u) = u + 4u^3 - 7u^4 + 3u^5,
    1 for t >= 1. A factor h enters b as sigma_delta(h) = S(h / delta)."""
    if t <= 0.5:
        return t, 1.0
    if t >= 1.0:
        return 1.0, 0.0
    u = 2.0 * t - 1.0
    u2 = u * u
    r = u + u2 * u * (4.0 + u * (-7.0 + 3.0 * u))
    r1 = 1.0 + u2 * (12.0 + u * (-28.0 + 15.0 * u))
    return 0.5 + 0.5 * r, r1


def pair_delta(i, j):
    """delta of the pair factor of robots i and j (m^2): written, or from the margin m: m (2 (r_i + r_j) + m)."""
    if LOCAL_PAIR_DELTA_M2 > 0:
        return LOCAL_PAIR_DELTA_M2
    r = RADII[i] + RADII[j]
    return LOCAL_MARGIN_M * (2.0 * r + LOCAL_MARGIN_M)


class NeighborGrid:
    """The uniform grid over the robots' bounding box whose cells are at least LOCAL_CUTOFF_M wide:
    the near pairs, visited in hybridnav's order (robot i, then the cells around it, then the robots
    of each cell by index)."""

    def __init__(self, count):
        self.count = count
        self.max_cells = 4 * count + 16
        self.nx = self.ny = 1
        self.cell_of = [0] * count
        self.order = list(range(count))
        self.start = [0, count]

    def build(self, xs, cell_m):
        inf = math.inf
        xmin, ymin, xmax, ymax = inf, inf, -inf, -inf
        finite = True
        for i in range(self.count):
            px, py = xs[2 * i], xs[2 * i + 1]
            finite = finite and math.isfinite(px) and math.isfinite(py)
            xmin = px if px < xmin else xmin
            xmax = px if xmax < px else xmax
            ymin = py if py < ymin else ymin
            ymax = py if ymax < py else ymax
        cell = cell_m if cell_m > 0 else 1.0
        self.nx = self.ny = 1
        if finite and self.count > 0:
            while True:
                fx = math.floor((xmax - xmin) / cell) + 1.0
                fy = math.floor((ymax - ymin) / cell) + 1.0
                if fx * fy <= float(self.max_cells):
                    self.nx, self.ny = int(fx), int(fy)
                    break
                cell *= max(1.5, math.sqrt(fx * fy / float(self.max_cells)))
        cells = self.nx * self.ny
        for i in range(self.count):
            c = 0
            if cells > 1:
                cx = min(int((xs[2 * i] - xmin) / cell), self.nx - 1)
                cy = min(int((xs[2 * i + 1] - ymin) / cell), self.ny - 1)
                c = cy * self.nx + cx
            self.cell_of[i] = c
        self.order = sorted(range(self.count), key=lambda i: (self.cell_of[i], i))
        self.start = [0] * (cells + 1)
        for i in range(self.count):
            self.start[self.cell_of[i] + 1] += 1
        for c in range(cells):
            self.start[c + 1] += self.start[c]

    def candidate_pairs(self):
        """Every pair i < j in the same or adjacent cells (a superset of the pairs closer than a cell)."""
        nx, ny = self.nx, self.ny
        for i in range(self.count):
            c = self.cell_of[i]
            cx, cy = c % nx, c // nx
            x0, x1 = (cx - 1 if cx > 0 else 0), (cx + 1 if cx + 1 < nx else cx)
            y0, y1 = (cy - 1 if cy > 0 else 0), (cy + 1 if cy + 1 < ny else cy)
            for yy in range(y0, y1 + 1):
                for xx in range(x0, x1 + 1):
                    cell = yy * nx + xx
                    for q in range(self.start[cell], self.start[cell + 1]):
                        j = self.order[q]
                        if j > i:
                            yield i, j


GRID = NeighborGrid(N)


def local_barrier(x, e, grad_log_b, log_b_group):
    """log b = sum log sigma_delta(factor) over the factors below their delta, its gradient into
    grad_log_b, and (b per group) each group's log b_G into log_b_group."""
    log_b = 0.0
    if W > 0:
        values, ojac = OBSTACLES.values_and_jacobian(x.reshape(N, 2))
        for i in range(N):
            coef = [0.0] * W  # d log sigma / d factor
            for w in range(W):
                delta = OBSTACLE_DELTA[i * W + w]
                value = floor_factor(e, OBSTACLE_SIGN[i * W + w] * values[i, w])
                sat, d1 = saturation(value / delta)
                if sat < 1.0:
                    log_sigma = math.log(sat)
                    log_b += log_sigma
                    if log_b_group is not None:
                        log_b_group[ROBOT_GROUP[i]] += log_sigma
                    coef[w] = d1 / (sat * delta)
            for z in range(len(OBSTACLES.jac_rows)):
                w = OBSTACLES.jac_rows[z]
                if coef[w] != 0.0:
                    grad_log_b[2 * i + OBSTACLES.jac_cols[z]] += OBSTACLE_SIGN[i * W + w] * ojac[i, z] * coef[w]
    xs = x.tolist()
    for i, j in GRID.candidate_pairs():
        dx = xs[2 * i] - xs[2 * j]
        dy = xs[2 * i + 1] - xs[2 * j + 1]
        r = RADII[i] + RADII[j]
        raw = dx * dx + dy * dy - r * r
        delta = pair_delta(i, j)
        if raw >= delta:
            continue
        c = floor_factor(e, raw)
        sat, d1 = saturation(c / delta)
        if not (sat < 1.0):
            continue
        log_sigma = math.log(sat)
        log_b += log_sigma
        if log_b_group is not None:
            gi, gj = ROBOT_GROUP[i], ROBOT_GROUP[j]
            log_b_group[gi] += log_sigma
            if gj != gi:
                log_b_group[gj] += log_sigma
        wgt = d1 / (sat * delta)
        gx = 2.0 * dx * wgt
        gy = 2.0 * dy * wgt
        grad_log_b[2 * i] += gx
        grad_log_b[2 * i + 1] += gy
        grad_log_b[2 * j] -= gx
        grad_log_b[2 * j + 1] -= gy
    return log_b


def add_slide(k, g, grad_log_b, chi):
    """The slide: along every column c of g whose chi is 0, chi gains
    kappa tanh(margin g_c . grad log b / |g_c|) / |g_c| (the robots move along V toward larger b)."""
    dot = [0.0] * H
    norm2 = [0.0] * H
    gl = g.tolist()
    for z in range(len(gl)):
        dot[G_COL[z]] += gl[z] * grad_log_b[G_ROW[z]]
        norm2[G_COL[z]] += gl[z] * gl[z]
    for c in range(H):
        if k[2 + c] != 0.0 or not (norm2[c] > 0.0) or dot[c] == 0.0:
            continue
        norm = math.sqrt(norm2[c])
        chi[c] += LOCAL_SLIDE * math.tanh(LOCAL_MARGIN_M * dot[c] / norm) / norm


def patrol_yield(sigma, gx, gy, vx, vy):
    """The weight of one near factor (saturation sigma) on the patrol term of a robot whose patrol
    velocity is v, g the factor's gradient: 1 while the patrol opens it, sigma^2 once it closes it
    with approach cosine >= sigma, a C^1 step between."""
    if not (sigma < 1.0):
        return 1.0
    s2 = sigma * sigma
    dot = gx * vx + gy * vy
    norm = math.sqrt((gx * gx + gy * gy) * (vx * vx + vy * vy))
    if not (norm > 0.0):
        return s2
    if dot >= 0.0:
        return 1.0
    u = -dot / norm
    t = u / sigma
    if t >= 1.0:
        return s2
    return s2 + (1.0 - s2) * (1.0 - t * t * (3.0 - 2.0 * t))


def near_pair(xs, i, j):
    """A robot pair as the patrol yields see it: d = x_i - x_j and its saturated factor sigma (1 at or
    beyond the pair's delta)."""
    dx = xs[2 * i] - xs[2 * j]
    dy = xs[2 * i + 1] - xs[2 * j + 1]
    r = RADII[i] + RADII[j]
    delta = pair_delta(i, j)
    raw = dx * dx + dy * dy - r * r
    if raw >= delta:
        return dx, dy, 1.0
    return dx, dy, saturation(max(raw, FACTOR_FLOOR) / delta)[0]


def local_patrol_yield(x, fb, h, fixed_only=False):
    """log Y_G of each group: the barrier weight of its patrol term g chi (instead of b_G^2).
    fixed_only: only the obstacle factors and the pairs inside a group (the yield release adds the rest)."""
    log_yield = [0.0] * N_GROUPS
    product = [1.0] * N_GROUPS

    def multiply(grp, y):
        q = product[grp] * y
        if q < 1e-200:
            log_yield[grp] += math.log(q)
            q = 1.0
        product[grp] = q

    fbl, hl = fb.tolist(), h.tolist()
    if W > 0:
        values, ojac = OBSTACLES.values_and_jacobian(x.reshape(N, 2))
        for i in range(N):
            vx, vy = hl[2 * i] - fbl[2 * i], hl[2 * i + 1] - fbl[2 * i + 1]
            for w in range(W):
                sign = OBSTACLE_SIGN[i * W + w]
                value = max(sign * values[i, w], FACTOR_FLOOR)
                sigma = saturation(value / OBSTACLE_DELTA[i * W + w])[0]
                if not (sigma < 1.0):
                    continue
                gx = gy = 0.0
                for z in range(len(OBSTACLES.jac_rows)):
                    if OBSTACLES.jac_rows[z] != w:
                        continue
                    if OBSTACLES.jac_cols[z] == 0:
                        gx += sign * ojac[i, z]
                    else:
                        gy += sign * ojac[i, z]
                multiply(ROBOT_GROUP[i], patrol_yield(sigma, gx, gy, vx, vy))
    xs = x.tolist()
    for i, j in GRID.candidate_pairs():
        dx, dy, sigma = near_pair(xs, i, j)
        if not (sigma < 1.0):
            continue
        gi, gj = ROBOT_GROUP[i], ROBOT_GROUP[j]
        if gi == gj:
            multiply(gi, sigma * sigma)
            continue
        if fixed_only:
            continue
        multiply(gi, patrol_yield(sigma, dx, dy, hl[2 * i] - fbl[2 * i], hl[2 * i + 1] - fbl[2 * i + 1]))
        multiply(gj, patrol_yield(sigma, -dx, -dy, hl[2 * j] - fbl[2 * j], hl[2 * j + 1] - fbl[2 * j + 1]))
    for grp in range(N_GROUPS):
        if product[grp] != 1.0:
            log_yield[grp] += math.log(product[grp])
    return log_yield


def release_yield(sigma, u):
    """The yield release's weight of one near factor (saturation sigma) on the patrol of a robot whose
    net approach cosine is u: 1 up to u = sigma / 4, sigma^2 from u = sigma on, a C^1 step between."""
    if not (sigma < 1.0):
        return 1.0
    lo = 0.25 * sigma
    if u <= lo:
        return 1.0
    s2 = sigma * sigma
    if u >= sigma:
        return s2
    t = (u - lo) / (sigma - lo)
    return s2 + (1.0 - s2) * (1.0 - t * t * (3.0 - 2.0 * t))


def release_pass(x, fb, h, fixed, credit_log, dist2, sigma_behind):
    """log Y_G from the fixed part and, for each pair (i in G, j in H != G), release_yield of i's closing
    rate less j's opening rate credited at exp(credit_log[H]) (None: no credit), times
    min(1, sigma / sigma_behind[i]), and only between groups that have arrived (dist2[G] <= arrived2)."""
    out = list(fixed)
    arrived2 = (RELEASE_ARRIVAL_FRACTION * CHI_ARRIVAL_DISTANCE_M) ** 2
    xs, fbl, hl = x.tolist(), fb.tolist(), h.tolist()
    for i, j in GRID.candidate_pairs():
        gi, gj = ROBOT_GROUP[i], ROBOT_GROUP[j]
        if gi == gj:
            continue
        dx, dy, sigma = near_pair(xs, i, j)
        if not (sigma < 1.0):
            continue
        vix, viy = hl[2 * i] - fbl[2 * i], hl[2 * i + 1] - fbl[2 * i + 1]
        vjx, vjy = hl[2 * j] - fbl[2 * j], hl[2 * j + 1] - fbl[2 * j + 1]
        dot_i = dx * vix + dy * viy  # < 0: i's patrol closes the pair
        dot_j = -(dx * vjx + dy * vjy)  # < 0: j's patrol closes it
        d = float(np.hypot(dx, dy))  # the C library's hypot, as hybridnav's std::hypot

        def yield_of(me, dot_self, dot_other, v_norm, g_other):
            if not (dot_self < 0.0) or not (v_norm > 0.0) or not (d > 0.0):
                return 1.0
            share = min(1.0, sigma / sigma_behind[me])
            arrived = dist2[ROBOT_GROUP[me]] <= arrived2 and dist2[g_other] <= arrived2
            credit = (0.0 if credit_log is None or not arrived
                      else share * math.exp(credit_log[g_other]) * max(dot_other, 0.0))
            return release_yield(sigma, max(-dot_self - credit, 0.0) / (d * v_norm))

        yi = yield_of(i, dot_i, dot_j, float(np.hypot(vix, viy)), gj)
        yj = yield_of(j, dot_j, dot_i, float(np.hypot(vjx, vjy)), gi)
        if yi != 1.0:
            out[gi] += math.log(yi)
        if yj != 1.0:
            out[gj] += math.log(yj)
    return out


def release_yield_group(x, fb, h, fixed, rd):
    """b per group with the yield release: Y = Phi(Y), Phi_G(Y) the product of G's yields with each
    neighbour's opening credited at its own Y; from below (Phi(0), then Phi of it) and from above
    (Y = 1, used once an iterate lies in {Y <= Phi(Y)}), YIELD_RELEASE_PASSES passes each.
    rd: the target rows' squared distances (row_distances2)."""
    dist2 = [0.0] * N_GROUPS
    for r in range(S):
        dist2[ROW_GROUP[r]] += rd[r]
    # sigma_behind: for each robot the least sigma of the near pairs whose other robot's patrol closes on it.
    sigma_behind = [1.0] * N
    xs, fbl, hl = x.tolist(), fb.tolist(), h.tolist()
    for i, j in GRID.candidate_pairs():
        if ROBOT_GROUP[i] == ROBOT_GROUP[j]:
            continue
        dx, dy, sigma = near_pair(xs, i, j)
        if not (sigma < 1.0):
            continue
        dot_i = dx * (hl[2 * i] - fbl[2 * i]) + dy * (hl[2 * i + 1] - fbl[2 * i + 1])
        dot_j = -(dx * (hl[2 * j] - fbl[2 * j]) + dy * (hl[2 * j + 1] - fbl[2 * j + 1]))
        if dot_i < 0.0:
            sigma_behind[j] = min(sigma_behind[j], sigma)
        if dot_j < 0.0:
            sigma_behind[i] = min(sigma_behind[i], sigma)
    below = release_pass(x, fb, h, fixed, None, dist2, sigma_behind)
    for _ in range(YIELD_RELEASE_PASSES):
        nxt = release_pass(x, fb, h, fixed, below, dist2, sigma_behind)
        same = nxt == below
        below = nxt
        if same:
            break
    above = [0.0] * N_GROUPS
    in_set = False
    for _ in range(YIELD_RELEASE_PASSES + 1):
        nxt = release_pass(x, fb, h, fixed, above, dist2, sigma_behind)
        in_set = all(above[g] <= nxt[g] for g in range(N_GROUPS))
        if in_set:
            break
        above = nxt
    return above if in_set else below


def patrol_yield_group(x, fb, h, rd):
    """log Y_G with the yield release (local_barrier.yield_release) or without; rd: row_distances2."""
    if not YIELD_RELEASE:
        return local_patrol_yield(x, fb, h)
    return release_yield_group(x, fb, h, local_patrol_yield(x, fb, h, fixed_only=True), rd)


def local_group_field(e, k, a, plp, log_b, log_b_group, log_yield, p, lam, fb, h, grad_a, grad_log_b):
    """b per group: block G of f is (23) with b replaced by b_G, the product of the saturated
    factors that touch G; its patrol term is weighted by Y_G; l = gamma1 (-2 sum_G b_G^2 p_G'Lambda_G p_G)
    + gamma2 (-a sum_G grad_G a . d_G / b_G)."""
    log_g1, log_g2 = math.log(k[0]), math.log(k[1])
    lb_max, lb_min = -math.inf, math.inf
    for v in log_b_group:
        lb_max = v if lb_max < v else lb_max
        lb_min = v if v < lb_min else lb_min
    ly_max = -math.inf
    for v in log_yield:
        ly_max = v if ly_max < v else ly_max
    patrols = H > 0
    u1 = log_g1 + (max(2.0 * lb_max, ly_max) if patrols else 2.0 * lb_max)
    u2 = log_g2 - lb_min
    S_ = max(u1, u2) if a > 0.0 else u1
    M = max(2.0 * lb_max, -lb_min, LOG_B_MIN)
    kappa = LOCAL_SWIRL
    c1_free = math.exp(log_g1 - S_)
    c2_free = math.exp(log_g2 - S_) if a > 0.0 else 0.0
    w2_free = math.exp(-M)
    ga, gl, fbl, hl = grad_a.tolist(), grad_log_b.tolist(), fb.tolist(), h.tolist()
    f_hat = [0.0] * n
    eta = [0.0] * n
    grad_a_dot_d = 0.0
    for i in range(N):
        lb = log_b_group[ROBOT_GROUP[i]]
        ly = log_yield[ROBOT_GROUP[i]] if patrols else 0.0
        free = lb == 0.0
        c1 = c1_free if free else math.exp(log_g1 + 2.0 * lb - S_)
        c2 = (c2_free if free else math.exp(log_g2 - lb - S_)) if a > 0.0 else 0.0
        w2 = w2_free if free else math.exp(-lb - M)
        cp = (c1_free if ly == 0.0 else math.exp(log_g1 + ly - S_)) if patrols else c1
        dx = ga[2 * i] - a * gl[2 * i]
        dy = ga[2 * i + 1] - a * gl[2 * i + 1]
        eta[2 * i] = dx - kappa * dy  # (I + kappa R) b eta
        eta[2 * i + 1] = dy + kappa * dx
        for q in (2 * i, 2 * i + 1):
            d = eta[q]
            grad_a_dot_d += ga[q] * d * w2
            f_hat[q] = c1 * fbl[q] + cp * (hl[q] - fbl[q]) - c2 * a * d if patrols else c1 * hl[q] - c2 * a * d
    e.f_hat = np.array(f_hat)
    e.eta_direction = np.array(eta)
    e.f_log_scale = S_
    e.log_b = log_b
    plp_weighted = 0.0
    for z in range(len(LAMBDA_ROW)):
        row = LAMBDA_ROW[z]
        lb = log_b_group[ROW_GROUP[row]]
        plp_weighted += math.exp(2.0 * lb - M) * p[row] * lam[z] * p[LAMBDA_COL[z]]
    e.l_log_scale = M
    e.a1 = -2.0 * plp_weighted
    e.a2 = -a * grad_a_dot_d
    e.rho_scaled = 0.5 * K_RANGES[0][0] * math.exp(LOG_B_MIN - M) * plp


def arrival_speed_up_cap(rd, log_b_group):
    """velocity_scaling barrier_bounded: the bound on log F - log exp(S), -(the largest 2 log b_G over
    the groups still away from their targets, summed row distance above d0^2); 0 once all have arrived."""
    dist2 = [0.0] * N_GROUPS
    for r in range(S):
        dist2[ROW_GROUP[r]] += rd[r]
    d0 = CHI_ARRIVAL_DISTANCE_M
    lb_away = -math.inf
    for grp in range(N_GROUPS):
        if dist2[grp] > d0 * d0:
            lb_away = log_b_group[grp] if lb_away < log_b_group[grp] else lb_away
    return max(0.0, -2.0 * lb_away) if math.isfinite(lb_away) else 0.0
)PY";

// the baselines' nominal and unicycle map (controller/baseline_controllers.cpp)
const char* const kBaselinePython = R"PY(

# =====================================================================================
# The baselines' nominal and unicycle map: controller/baseline_controllers.cpp
# =====================================================================================

K0 = [r[2] for r in K_RANGES]  # k(0): the nominal's chi(0)


def nominal_velocity(P, theta):
    """u_nom = F task_gain (f_b + g chi(0)) at the points P, F the uniform scaling of Section 5
    (docs/baselines.md). Returns (the field at k(0), u_nom as a list)."""
    e = evaluate_field(P, K0)
    _, _, u_nom, _ = scale_velocities(math.log(TASK_GAIN), e.h.tolist(), theta, SPEED_UP)
    return e, u_nom


def obstacle_data(points):
    """The oriented obstacle values s_w(x_i) (> 0 free) at i W + w and their gradients at 2 (i W + w)."""
    values = [0.0] * (N * W)
    gradients = [0.0] * (2 * N * W)
    if W == 0:
        return values, gradients
    pv, pj = OBSTACLES.values_and_jacobian(np.array(points, dtype=float).reshape(N, 2))
    for i in range(N):
        for w in range(W):
            values[i * W + w] = OBSTACLE_SIGN[i * W + w] * pv[i, w]
        for z in range(len(OBSTACLES.jac_rows)):
            w = OBSTACLES.jac_rows[z]
            gradients[2 * (i * W + w) + OBSTACLES.jac_cols[z]] += OBSTACLE_SIGN[i * W + w] * pj[i, z]
    return values, gradients


def map_to_unicycle(u_safe, theta):
    """The safe velocity of P to (v, w) by (26), scaled uniformly down (never up) to s vmax_i, s wmax_i.
    Returns (2 x N commands, the velocity of P they give, log F)."""
    v, w, u, log_f = scale_velocities(0.0, u_safe, theta, False)
    return np.array([v, w]), u, log_f
)PY";

// controller.type orca (controller/orca.cpp and OrcaController)
const char* const kOrcaPython = R"PY(

# =====================================================================================
# ORCA (controller.type orca): controller/orca.cpp, van den Berg et al.'s reciprocal collision
# avoidance on the velocities of the points P, with hybridnav's incremental 2-D LP and 3-D fallback
# =====================================================================================

LP_EPSILON = 1e-12


def orca_pair_line(px, py, r, vi, vj, tau, period):
    """The ORCA half-plane of robot i against j ((point, normal) in velocity space): p = x_j - x_i,
    r = r_i + r_j, the current velocities v_i, v_j; overlapping pairs use the control period."""
    vx, vy = vi[0] - vj[0], vi[1] - vj[1]
    dist_sq = px * px + py * py
    if dist_sq > r * r:
        inv_tau = 1.0 / tau
        cx, cy = px * inv_tau, py * inv_tau
        rc = r * inv_tau
        dist = math.sqrt(dist_sq)
        phx, phy = px * (1.0 / dist), py * (1.0 / dist)
        sin_a = r / dist
        cos_a = math.sqrt(dist_sq - r * r) / dist
        legs = ((cos_a * phx - sin_a * phy, sin_a * phx + cos_a * phy),
                (cos_a * phx + sin_a * phy, -sin_a * phx + cos_a * phy))
        outs = ((-legs[0][1], legs[0][0]), (legs[1][1], -legs[1][0]))
        best = math.inf
        closest = normal = (0.0, 0.0)
        for q in range(2):
            lx, ly = legs[q]
            cl = cx * lx + cy * ly
            sx, sy = lx * cl, ly * cl
            t = max(0.0, (vx - sx) * lx + (vy - sy) * ly)
            qx, qy = sx + lx * t, sy + ly * t
            d2 = (vx - qx) * (vx - qx) + (vy - qy) * (vy - qy)
            if d2 < best:
                best, closest, normal = d2, (qx, qy), outs[q]
        wx, wy = vx - cx, vy - cy
        lw = math.sqrt(wx * wx + wy * wy)
        if lw > 0.0 and -(wx * phx + wy * phy) >= lw * sin_a:
            d2 = (lw - rc) * (lw - rc)
            if d2 < best:
                ex, ey = wx * (1.0 / lw), wy * (1.0 / lw)
                closest, normal = (cx + ex * rc, cy + ey * rc), (ex, ey)
    else:
        inv_t = 1.0 / period
        cx, cy = px * inv_t, py * inv_t
        wx, wy = vx - cx, vy - cy
        lw = math.sqrt(wx * wx + wy * wy)
        if lw > 0.0:
            normal = (wx * (1.0 / lw), wy * (1.0 / lw))
        elif dist_sq > 0.0:
            s = -1.0 / math.sqrt(dist_sq)
            normal = (px * s, py * s)
        else:
            normal = (-1.0, 0.0)
        closest = (cx + normal[0] * (r * inv_t), cy + normal[1] * (r * inv_t))
    ux, uy = closest[0] - vx, closest[1] - vy
    return (vi[0] + ux * 0.5, vi[1] + uy * 0.5), normal


def orca_obstacle_line(value, gx, gy, radius, tau_obst):
    """The hard line of one obstacle: n . v >= -(s / |grad s| - r) / tau_obst; None for a zero gradient."""
    g = math.sqrt(gx * gx + gy * gy)
    if not (g > 0.0):
        return None
    nx, ny = gx * (1.0 / g), gy * (1.0 / g)
    distance = value / g
    c = -(distance - radius) / tau_obst
    return (nx * c, ny * c), (nx, ny)


def lp_margin(line, vx, vy):
    (qx, qy), (nx, ny) = line
    return nx * (vx - qx) + ny * (vy - qy)


def solve_on_line(lines, k, v_max, target, closest, result):
    """The 1-D LP on lines[k] inside the disc and lines[:k]: the new result, or None when empty."""
    (qx, qy), (nx, ny) = lines[k]
    dx, dy = -ny, nx
    pd = qx * dx + qy * dy
    disc = pd * pd + v_max * v_max - (qx * qx + qy * qy)
    if disc < -LP_EPSILON * LP_EPSILON:
        return None
    root = math.sqrt(max(disc, 0.0))
    t_min = -pd - root
    t_max = -pd + root
    for j in range(k):
        (pjx, pjy), (njx, njy) = lines[j]
        den = njx * dx + njy * dy
        num = njx * (pjx - qx) + njy * (pjy - qy)
        if abs(den) <= LP_EPSILON:
            if num > LP_EPSILON:
                return None
            continue
        bound = num / den
        if den > 0.0:
            t_min = max(t_min, bound)
        else:
            t_max = min(t_max, bound)
        if t_min > t_max:
            return None
    if closest:
        t = clamp((target[0] - qx) * dx + (target[1] - qy) * dy, t_min, t_max)
    else:
        slope = target[0] * dx + target[1] * dy
        if slope > LP_EPSILON:
            t = t_max
        elif slope < -LP_EPSILON:
            t = t_min
        else:
            t = clamp((result[0] - qx) * dx + (result[1] - qy) * dy, t_min, t_max)
    return qx + dx * t, qy + dy * t


def solve_2d(lines, v_max, target, closest, result=None):
    """The incremental 2-D LP: the velocity closest to target (or the largest target . v) in the disc
    |v| <= v_max and every line, lines in order. Returns (index of the first infeasible line or
    len(lines), result)."""
    if not closest:
        result = (target[0] * v_max, target[1] * v_max)
    else:
        n2 = target[0] * target[0] + target[1] * target[1]
        result = (target[0] * (v_max / math.sqrt(n2)), target[1] * (v_max / math.sqrt(n2))) if n2 > v_max * v_max \
            else target
    for k in range(len(lines)):
        if lp_margin(lines[k], result[0], result[1]) >= -LP_EPSILON:
            continue
        nxt = solve_on_line(lines, k, v_max, target, closest, result)
        if nxt is None:
            return k, result
        result = nxt
    return len(lines), result


def minimize_max_penetration(lines, hard, begin, v_max, velocity):
    """The 3-D fallback: the velocity minimizing the largest penetration into lines[hard:] over the disc
    and the hard lines, incremental from lines[begin]."""
    delta = 0.0
    for i in range(begin, len(lines)):
        (pix, piy), (nix, niy) = lines[i]
        if -lp_margin(lines[i], velocity[0], velocity[1]) <= delta + LP_EPSILON:
            continue
        projected = list(lines[:hard])
        for j in range(hard, i):
            (pjx, pjy), (njx, njy) = lines[j]
            ax, ay = njx - nix, njy - niy
            la = math.sqrt(ax * ax + ay * ay)
            if la <= LP_EPSILON:
                continue
            rhs = (njx * pjx + njy * pjy) - (nix * pix + niy * piy)
            nx, ny = ax * (1.0 / la), ay * (1.0 / la)
            projected.append(((nx * (rhs / la), ny * (rhs / la)), (nx, ny)))
        done, candidate = solve_2d(projected, v_max, (nix, niy), False)
        if done == len(projected):
            velocity = candidate
        delta = max(delta, -lp_margin(lines[i], velocity[0], velocity[1]))
    return velocity


def solve_orca_lp(lines, hard, v_max, preferred):
    """One robot's velocity: the 2-D LP over all lines; when infeasible the 3-D fallback with the hard
    lines kept (all soft when they alone are infeasible). Returns (velocity, feasible)."""
    k, out = solve_2d(lines, v_max, preferred, True)
    if k == len(lines):
        return out, True
    return minimize_max_penetration(lines, hard if k >= hard else 0, k, v_max, out), False


def orca_velocities(positions, velocities, preferred, obstacle_values, obstacle_gradients):
    """New velocities of all robots (a list of 2N, m/s, world frame) and the robots of the fallback."""
    v_max = ORCA_MAX_SPEED_MPS
    reach = ORCA_NEIGHBOR_DISTANCE_M
    out = [0.0] * n
    infeasible = 0
    for i in range(N):
        xi, yi = positions[2 * i], positions[2 * i + 1]
        vi = (velocities[2 * i], velocities[2 * i + 1])
        lines = []
        for w in range(W):
            idx = i * W + w
            line = orca_obstacle_line(obstacle_values[idx], obstacle_gradients[2 * idx], obstacle_gradients[2 * idx + 1],
                                      ORCA_OBSTACLE_MARGIN_M if ORCA_OBSTACLE_MARGIN_M >= 0.0 else ORCA_RADII_M[i],
                                      ORCA_OBSTACLE_TIME_HORIZON_S)
            if line is not None and line[1][0] * line[0][0] + line[1][1] * line[0][1] > -v_max:
                lines.append(line)
        hard = len(lines)
        for j in range(N):  # the neighbours in increasing index
            if j == i:
                continue
            px, py = positions[2 * j] - xi, positions[2 * j + 1] - yi
            if not (px * px + py * py < reach * reach):
                continue
            line = orca_pair_line(px, py, ORCA_RADII_M[i] + ORCA_RADII_M[j], vi,
                                  (velocities[2 * j], velocities[2 * j + 1]), ORCA_TIME_HORIZON_S, TIME_STEP)
            if line[1][0] * line[0][0] + line[1][1] * line[0][1] > -v_max:
                lines.append(line)
        v, feasible = solve_orca_lp(lines, hard, v_max, (preferred[2 * i], preferred[2 * i + 1]))
        infeasible += 0 if feasible else 1
        out[2 * i], out[2 * i + 1] = v
    return out, infeasible


class ControllerState:
    """ORCA's state: the velocities of P it commanded last tick (its "current velocities")."""

    def __init__(self):
        self.k = list(K0)
        self.velocity = [0.0] * n
        self.jumps = 0


def controller_step(state, t, P, theta, poses):
    """One ORCA tick: the nominal, ORCA's LPs, keep right (robots whose velocity ORCA changed turn their
    preferred velocity clockwise by KEEP_RIGHT_RAD and solve again), then (26) scaled down."""
    e, u_nom = nominal_velocity(P, theta)
    values, gradients = obstacle_data(P)
    u_safe, infeasible = orca_velocities(P, state.velocity, u_nom, values, gradients)
    bound = sum(1 for i in range(0, n, 2) if u_safe[i] != u_nom[i] or u_safe[i + 1] != u_nom[i + 1])
    if KEEP_RIGHT_RAD != 0.0 and bound > 0:
        c, s = math.cos(KEEP_RIGHT_RAD), math.sin(KEEP_RIGHT_RAD)
        for i in range(0, n, 2):
            if u_safe[i] == u_nom[i] and u_safe[i + 1] == u_nom[i + 1]:
                continue
            ux, uy = u_nom[i], u_nom[i + 1]
            u_nom[i] = c * ux + s * uy
            u_nom[i + 1] = -s * ux + c * uy
        u_safe, infeasible = orca_velocities(P, state.velocity, u_nom, values, gradients)
    dxu, state.velocity, log_f = map_to_unicycle(u_safe, theta)
    row = [t, 0.0, 0.0, e.V, e.log_b, math.nan, log_f] + list(state.k)
    return dxu, row
)PY";

// the barrier certificates' QP as hybridnav solves it (controller/barrier_certificate.cpp)
const char* const kBarrierQpPython = R"PY(

# =====================================================================================
# The barrier certificates' QP as hybridnav solves it: controller/barrier_certificate.cpp, the dual
# active-set method of Goldfarb and Idnani on unit rows a u <= b, identity Hessian
# =====================================================================================

C8, S8 = 0.92387953251128673848, 0.38268343236508978178  # cos(pi/8), sin(pi/8)
H8 = 1.0 / math.sqrt(2.0)
FACES_VERTICES_ON_AXES = ((C8, S8), (S8, C8), (-S8, C8), (-C8, S8), (-C8, -S8), (-S8, -C8), (S8, -C8), (C8, -S8))
FACES_ON_AXES = ((1.0, 0.0), (H8, H8), (0.0, 1.0), (-H8, H8), (-1.0, 0.0), (-H8, -H8), (0.0, -1.0), (H8, -H8))


class Row:
    """One unit row a . u <= b: (ax, ay) on robot ra and, for a pair row, (-ax, -ay) on robot rb."""
    __slots__ = ("ra", "rb", "pair", "ax", "ay", "b")

    def __init__(self, ra, rb, pair, ax, ay, b):
        self.ra, self.rb, self.pair, self.ax, self.ay, self.b = ra, rb, pair, ax, ay, b


def row_apply(r, v):
    s = r.ax * v[2 * r.ra] + r.ay * v[2 * r.ra + 1]
    if r.pair:
        s -= r.ax * v[2 * r.rb] + r.ay * v[2 * r.rb + 1]
    return s


def row_add_scaled(r, t, v):
    v[2 * r.ra] += t * r.ax
    v[2 * r.ra + 1] += t * r.ay
    if r.pair:
        v[2 * r.rb] -= t * r.ax
        v[2 * r.rb + 1] -= t * r.ay


def row_dot(r, s):
    sign = 0.0
    if r.ra == s.ra:
        sign += 1.0
    if s.pair and r.ra == s.rb:
        sign -= 1.0
    if r.pair:
        if r.rb == s.ra:
            sign -= 1.0
        if s.pair and r.rb == s.rb:
            sign += 1.0
    if sign == 0.0:
        return 0.0
    return sign * (r.ax * s.ax + r.ay * s.ay)


class BarrierQp:
    """min |u - u_nom|^2 over the rows (pairs, obstacles, the speed octagon): hybridnav's solver step
    for step (the most violated row added, the partial steps, the Cholesky factor of the active rows'
    Gram matrix updated by rows and Givens rotations, the final KKT polish)."""

    def __init__(self, rows, u_nom):
        self.rows = rows
        self.n = len(u_nom)
        self.u_nom = list(u_nom)
        self.active = []
        self.lam = []
        self.is_active = [False] * len(rows)
        self.L = [[0.0] * (self.n + 1) for _ in range(self.n + 1)]

    def forward(self, x):
        for i in range(len(x)):
            s = x[i]
            li = self.L[i]
            for j in range(i):
                s -= li[j] * x[j]
            x[i] = s / li[i]

    def backward(self, x):
        for i in range(len(x) - 1, -1, -1):
            li = self.L[i]
            x[i] /= li[i]
            xi = x[i]
            for j in range(i):
                x[j] -= li[j] * xi

    def solve_gram(self, x):
        self.forward(x)
        self.backward(x)

    def drop(self, l):
        q = len(self.active)
        L = self.L
        self.is_active[self.active[l]] = False
        for i in range(l, q - 1):
            self.active[i] = self.active[i + 1]
            self.lam[i] = self.lam[i + 1]
            for j in range(i + 2):
                L[i][j] = L[i + 1][j]
        del self.active[q - 1], self.lam[q - 1]
        m = q - 1
        for k in range(l, m):
            a = L[k][k]
            b = L[k][k + 1]
            r = math.sqrt(a * a + b * b)
            c = a / r
            s = b / r
            L[k][k] = r
            L[k][k + 1] = 0.0
            for i in range(k + 1, m):
                lk = L[i][k]
                lk1 = L[i][k + 1]
                L[i][k] = c * lk + s * lk1
                L[i][k + 1] = -s * lk + c * lk1

    def most_violated(self, u):
        best, worst = len(self.rows), -math.inf
        for r, row in enumerate(self.rows):
            if self.is_active[r]:
                continue
            v = row_apply(row, u) - row.b
            if v > worst:
                worst, best = v, r
        return best, worst

    def max_violation(self, v):
        worst = -math.inf
        for row in self.rows:
            worst = max(worst, row_apply(row, v) - row.b)
        return worst if self.rows else 0.0

    def project(self, p):
        q = len(self.active)
        rows = self.rows
        y = [row_dot(rows[self.active[j]], p) for j in range(q)]
        self.forward(y)
        w = list(y)
        self.backward(w)
        z = [0.0] * self.n
        row_add_scaled(p, 1.0, z)
        for j in range(q):
            row_add_scaled(rows[self.active[j]], -w[j], z)
        zz = 0.0
        for zk in z:
            zz += zk * zk
        if q > 0 and zz < 1e-3 * 1e-3:
            dw = [row_apply(rows[self.active[j]], z) for j in range(q)]
            self.solve_gram(dw)
            for j in range(q):
                w[j] += dw[j]
                row_add_scaled(rows[self.active[j]], -dw[j], z)
            zz = 0.0
            for zk in z:
                zz += zk * zk
        return math.sqrt(zz), y, w, z

    def add(self, p, lam, pivot, y):
        q = len(self.active)
        for j in range(q):
            self.L[q][j] = y[j]
        self.L[q][q] = pivot
        self.active.append(p)
        self.lam.append(lam)
        self.is_active[p] = True

    def polish(self):
        rows = self.rows
        lam = [row_apply(rows[a], self.u_nom) - rows[a].b for a in self.active]
        self.solve_gram(lam)
        for pass_ in range(2):
            u = list(self.u_nom)
            for j, a in enumerate(self.active):
                row_add_scaled(rows[a], -lam[j], u)
            if pass_ == 1:
                break
            dw = [row_apply(rows[a], u) - rows[a].b for a in self.active]
            self.solve_gram(dw)
            for j in range(len(lam)):
                lam[j] += dw[j]
        return lam, u

    def solve(self, tol, dependence_tol, max_iterations, infeasible_row):
        """The optimum u (a list) and the status: "solved", "infeasible", "iteration_limit", "inaccurate"."""
        u = list(self.u_nom)
        status = "infeasible" if infeasible_row else "solved"
        iterations = 0
        while status == "solved":
            p, violation = self.most_violated(u)
            if p == len(self.rows) or violation <= tol:
                break
            row_p = self.rows[p]
            lam_p = 0.0
            while True:
                iterations += 1
                if iterations > max_iterations:
                    status = "iteration_limit"
                    break
                q = len(self.active)
                znorm, y, w, z = self.project(row_p)
                wmax = 0.0
                for j in range(q):
                    wmax = max(wmax, abs(w[j]))
                wtol = 1e-14 * max(1.0, wmax)
                t1, l = math.inf, q
                for j in range(q):
                    if w[j] > wtol:
                        t = self.lam[j] / w[j]
                        if t < t1:
                            t1, l = t, j
                if znorm <= dependence_tol or q == self.n:
                    if l == q:
                        status = "infeasible"
                        break
                    for j in range(q):
                        self.lam[j] -= t1 * w[j]
                    lam_p += t1
                    self.lam[l] = 0.0
                    self.drop(l)
                    continue
                v = row_apply(row_p, u) - row_p.b
                t2 = max(0.0, v / (znorm * znorm))
                t = min(t1, t2)
                for k in range(self.n):
                    u[k] -= t * z[k]
                for j in range(q):
                    self.lam[j] -= t * w[j]
                lam_p += t
                if t2 <= t1:
                    self.add(p, lam_p, znorm, y)
                    break
                self.lam[l] = 0.0
                self.drop(l)
        return u, status


def barrier_qp(points, u_nom, obstacle_values, obstacle_gradients, obstacle_gains, radius, faces):
    """The barrier certificates' QP (controller/barrier_certificate.hpp): min |u - u_nom|^2 subject to
    -2 (x_i - x_j)^T (u_i - u_j) <= gamma h_ij^3, grad s_w(x_i) . u_i >= -c_w gamma s_w(x_i)^3 and the
    speed octagon n_k . u_i <= v_max cos(pi/8). Returns (u, status); rows no speed-feasible u can
    violate are left out, as hybridnav does; on a failure u is the last iterate scaled into the octagon."""
    gamma = BARRIER_GAIN
    r2 = radius * radius
    vmax = MAX_SPEED_MPS
    offset = vmax * C8
    prune = 1.0 + 1e-6
    unom_max = 0.0
    for v in u_nom:
        unom_max = max(unom_max, abs(v))
    tol = QP_TOLERANCE * max(1.0, unom_max)
    infeasible_row = False
    rows = []
    for i in range(N):
        xi, yi = points[2 * i], points[2 * i + 1]
        for j in range(i + 1, N):
            dx = xi - points[2 * j]
            dy = yi - points[2 * j + 1]
            dd = dx * dx + dy * dy
            h = dd - r2
            b = gamma * h * h * h
            d = math.sqrt(dd)
            if b > 4.0 * d * vmax * prune:
                continue
            norm = 2.0 * math.sqrt(2.0) * d
            if not (norm > 0.0) or not math.isfinite(norm):
                if b < 0.0:
                    infeasible_row = True
                continue
            rows.append(Row(i, j, True, -2.0 * dx / norm, -2.0 * dy / norm, b / norm))
    WB = len(obstacle_gains)
    for i in range(N):
        for w in range(WB):
            k = i * WB + w
            s = obstacle_values[k]
            gx, gy = obstacle_gradients[2 * k], obstacle_gradients[2 * k + 1]
            b = obstacle_gains[w] * gamma * s * s * s
            norm = math.sqrt(gx * gx + gy * gy)
            if b > norm * vmax * prune:
                continue
            if not (norm > 0.0) or not math.isfinite(norm):
                if b < 0.0:
                    infeasible_row = True
                continue
            rows.append(Row(i, i, False, -gx / norm, -gy / norm, b / norm))
    for i in range(N):
        for fx, fy in faces:
            rows.append(Row(i, i, False, fx, fy, offset))
    qp = BarrierQp(rows, u_nom)
    max_iterations = QP_MAX_ITERATIONS if QP_MAX_ITERATIONS > 0 else 20 * n + 100
    u, status = qp.solve(tol, QP_DEPENDENCE_TOLERANCE, max_iterations, infeasible_row)
    if status == "solved":
        lam, u_polished = qp.polish()
        min_lam = 0.0
        for v in lam:
            min_lam = min(min_lam, v)
        viol_polished = qp.max_violation(u_polished)
        viol_iterate = qp.max_violation(u)
        if min_lam >= -tol and viol_polished <= max(tol, viol_iterate):
            u = u_polished
            violation = viol_polished
        else:
            violation = viol_iterate
        if violation > tol:
            status = "inaccurate"
    else:
        for i in range(N):
            m = -math.inf
            for fx, fy in faces:
                m = max(m, fx * u[2 * i] + fy * u[2 * i + 1])
            if m > offset:
                s = offset / m
                u[2 * i] *= s
                u[2 * i + 1] *= s
    if not all(math.isfinite(v) for v in u):
        u = [0.0] * n
        if status == "solved":
            status = "inaccurate"
    return u, status
)PY";

// barrier_certificate, pipeline: hybridnav (BarrierCertificateController::step)
const char* const kBarrierHybridnavPython = R"PY(

def controller_step(state, t, P, theta, poses):
    """One tick of the barrier certificates, hybridnav's pipeline: the nominal (uniform F), the QP on
    the points P with the scenario's obstacles and hybridnav's octagon, (26) scaled down."""
    e, u_nom = nominal_velocity(P, theta)
    values, gradients = obstacle_data(P)
    u_safe, _ = barrier_qp(P.tolist(), u_nom, values, gradients, [1.0] * W, SAFETY_RADIUS_M, FACES_VERTICES_ON_AXES)
    dxu, _, log_f = map_to_unicycle(u_safe, theta)
    row = [t, 0.0, 0.0, e.V, e.log_b, math.nan, log_f] + list(state.k)
    return dxu, row
)PY";

// barrier_certificate, robotarium pipelines (step_robotarium)
const char* const kBarrierWalledPython = R"PY(

def si_to_uni(ux, uy, theta):
    """rps's si_to_uni_dynamics: v = k e . u, w = w_lim atan2(e_perp . u, e . u) / (pi / 2)."""
    c, s = math.cos(theta), math.sin(theta)
    along = c * ux + s * uy
    across = -s * ux + c * uy
    return SI_TO_UNI_GAIN * along, SI_TO_UNI_ANGULAR_LIMIT * math.atan2(across, along) / (math.pi / 2.0)


def threshold(v, w):
    """rps's wheel thresholding, as the robotarium pipelines apply it: (v, w) to wheel speeds, each
    clipped to +-MAX_WHEEL_VELOCITY (12.5 rad/s), and back."""
    r, l, wmax = 0.016, 0.11, 0.2 / 0.016
    left = (1.0 / (2.0 * r)) * (2.0 * v - l * w)
    right = (1.0 / (2.0 * r)) * (2.0 * v + l * w)
    if abs(left) > wmax:
        left = math.copysign(wmax, left)
    if abs(right) > wmax:
        right = math.copysign(wmax, right)
    return (r / 2.0) * (left + right), (r / l) * (right - left)


def controller_step(state, t, P, theta, poses):
    """One tick of the barrier certificates, the robotarium pipelines as hybridnav runs them: rps's
    rows (its octagon, the boundary rows at gain 0.4) and the obstacles' rows in hybridnav's QP; the
    nominal task_gain (f_b + g chi(0)) at the axle midpoints clipped per robot, si_to_uni, the
    unicycle pipeline's projected points."""
    c_pts = poses[:2, :].T.reshape(-1).tolist()
    for i in range(N):
        c_pts[2 * i] = P[2 * i] - LOOKAHEAD_M[i] * math.cos(theta[i])
        c_pts[2 * i + 1] = P[2 * i + 1] - LOOKAHEAD_M[i] * math.sin(theta[i])
    e = evaluate_field(np.array(c_pts), list(state.k))
    h = e.h.tolist()
    u_nom = [0.0] * n
    for i in range(N):
        ux = TASK_GAIN * h[2 * i]
        uy = TASK_GAIN * h[2 * i + 1]
        norm = math.sqrt(ux * ux + uy * uy)
        if norm > NOMINAL_LIMIT_MPS:
            ux = NOMINAL_LIMIT_MPS * ux / norm
            uy = NOMINAL_LIMIT_MPS * uy / norm
        u_nom[2 * i], u_nom[2 * i + 1] = ux, uy
    d = PROJECTION_DISTANCE_M
    radius = SAFETY_RADIUS_M
    unicycle = PIPELINE == "robotarium_unicycle"
    if unicycle:
        radius = SAFETY_RADIUS_M + 2.0 * d
        for i in range(N):
            v, w = si_to_uni(u_nom[2 * i], u_nom[2 * i + 1], theta[i])
            c, s = math.cos(theta[i]), math.sin(theta[i])
            u_nom[2 * i] = c * v - d * s * w
            u_nom[2 * i + 1] = s * v + d * c * w
            c_pts[2 * i] += d * math.cos(theta[i])
            c_pts[2 * i + 1] += d * math.sin(theta[i])
    if N < 2:
        u_safe = list(u_nom)
    else:
        values, gradients = obstacle_data(c_pts)
        WB = W + 4
        half = radius / 2.0
        x_min, x_max, y_min, y_max = BOUNDARY_POINTS
        wv = [0.0] * (N * WB)
        wg = [0.0] * (2 * N * WB)
        for i in range(N):
            for w in range(W):
                wv[i * WB + w] = values[i * W + w]
                wg[2 * (i * WB + w)] = gradients[2 * (i * W + w)]
                wg[2 * (i * WB + w) + 1] = gradients[2 * (i * W + w) + 1]
            x, y = c_pts[2 * i], c_pts[2 * i + 1]
            walls = ((y_max - half - y, 0.0, -1.0), (y - y_min - half, 0.0, 1.0),
                     (x_max - half - x, -1.0, 0.0), (x - x_min - half, 1.0, 0.0))
            for k, (s, gx, gy) in enumerate(walls):
                row = i * WB + W + k
                wv[row] = s
                wg[2 * row], wg[2 * row + 1] = gx, gy
        u_safe, status = barrier_qp(c_pts, u_nom, wv, wg, [1.0] * W + [0.4] * 4, radius, FACES_ON_AXES)
        if status != "solved":
            u_safe = [0.0] * n  # rps: zero when the QP fails
    dxu = np.zeros((2, N))
    for i in range(N):
        ux, uy = u_safe[2 * i], u_safe[2 * i + 1]
        if unicycle:
            c, s = math.cos(theta[i]), math.sin(theta[i])
            v, w = c * ux + s * uy, (-s * ux + c * uy) / d
        else:
            v, w = si_to_uni(ux, uy, theta[i])
        dxu[0, i], dxu[1, i] = threshold(v, w)
    row = [t, 0.0, 0.0, e.V, e.log_b, math.nan, 0.0] + list(state.k)
    return dxu, row
)PY";

}  // namespace hybridnav::engine::export_python
