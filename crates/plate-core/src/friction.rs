//! Coulomb friction over the contact patch and the exact implicit
//! stick-slip step.
//!
//! Each cell i (offset ρᵢ from the centre of mass, in Σm) carries a friction
//! limit cᵢ = μ pᵢ Aᵢ and slides at uᵢ(V) = (ẋ − ω ρᵢy, ẏ + ω ρᵢx) for the
//! object's velocity V = (ẋ, ẏ, ω). Over a step of length h the velocity
//! after friction is (docs/PHYSICS.md, "The step")
//!
//! `V⁺ = argmin_V ½ (V − V_free)ᵀ M (V − V_free) + h Σᵢ cᵢ |uᵢ(V)|`,
//!
//! a strictly convex problem in three unknowns: backward Euler with exact
//! Coulomb friction. Its minimiser is V⁺ = 0 exactly when the wrench
//! `w = M V_free / h` that would hold the object lies inside the patch's
//! limit surface, so sticking needs no velocity threshold.
//!
//! The solver first decides stick or slip exactly: w lies inside the limit
//! surface iff `w·d ≤ h g(d)` for every direction d, with `g(d) = Σ cᵢ|uᵢ(d)|`.
//! Translations (d with ω = 0) reduce to `|w_t| ≤ hΣcᵢ`; every other d is a
//! rotation about an instantaneous centre q, where the condition is that the
//! convex function `Φ(q) = h Σ cᵢ|ρᵢ − q| − s (w_n + w_x q_y − w_y q_x)` stays
//! non-negative; Jensen's inequality shows only one sign s can fail, so one
//! 2-D Newton minimisation decides. On slip, Newton's method on the primal
//! problem (3 unknowns, line search) starts from a point already better than
//! V = 0, so it converges to the non-zero minimiser.
//!
//! Velocities are scaled by a length L (the object's size) so that all
//! three unknowns are in m/s: z = (ẋ, ẏ, L ω), cells at ρ/L.

use crate::math;

/// Tolerances of the friction step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverParams {
    /// Newton stops when a step changes no velocity by more than
    /// `velocity_tolerance + relative_tolerance · |V|` \[m/s\] (default 1e-12).
    pub velocity_tolerance: f64,
    /// Relative part of the stopping rule (default 1e-10).
    pub relative_tolerance: f64,
    /// Iteration cap for either Newton loop (default 60).
    pub max_iterations: u32,
}

impl Default for SolverParams {
    fn default() -> Self {
        Self {
            velocity_tolerance: 1e-12,
            relative_tolerance: 1e-10,
            max_iterations: 60,
        }
    }
}

/// The cells of one step: scaled offsets ρ/L in Σm and friction limits cᵢ \[N\].
#[derive(Debug, Clone, Copy)]
pub struct FrictionCells<'a> {
    /// ρᵢx / L.
    pub x: &'a [f64],
    /// ρᵢy / L.
    pub y: &'a [f64],
    /// cᵢ = μ pᵢ Aᵢ ≥ 0 \[N\].
    pub limit: &'a [f64],
}

/// The outcome of one friction step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionStep {
    /// Scaled velocity after the step, z = (ẋ, ẏ, L ω).
    pub z: [f64; 3],
    /// Whether the object sticks (z = 0 exactly).
    pub stuck: bool,
    /// Whether Newton met its tolerance (always, in practice; reported, not hidden).
    pub converged: bool,
    /// Newton iterations spent (both loops).
    pub iterations: u32,
}

/// The sliding friction wrench −Σ cᵢ Jᵢᵀ uᵢ/|uᵢ| for a scaled velocity `z`:
/// (f_x, f_y, n/L) with n the moment about the centre of mass,
/// counter-clockwise positive. Cells with uᵢ = 0 contribute nothing (their
/// subgradient is not unique). The oracle of the paper's eqs. (6) and (8).
pub fn sliding_wrench(cells: &FrictionCells<'_>, z: [f64; 3]) -> [f64; 3] {
    let mut w = [0.0; 3];
    for i in 0..cells.limit.len() {
        let (rx, ry, c) = (cells.x[i], cells.y[i], cells.limit[i]);
        let ux = z[0] - z[2] * ry;
        let uy = z[1] + z[2] * rx;
        let n = math::hypot(ux, uy);
        if n > 0.0 {
            let k = c / n;
            w[0] -= k * ux;
            w[1] -= k * uy;
            w[2] -= k * (rx * uy - ry * ux);
        }
    }
    w
}

/// Cells are visited in groups of this many, each lane with its own
/// accumulators, so that the loops vectorise while the order of every
/// floating-point sum stays fixed (bit-identical results on any machine).
const LANES: usize = 4;

/// Calls `f(x, y, c)` for each group of [`LANES`] cells; the last group is
/// padded with cells of zero limit, which contribute nothing.
#[inline(always)]
fn for_each_group(
    cells: &FrictionCells<'_>,
    mut f: impl FnMut(&[f64; LANES], &[f64; LANES], &[f64; LANES]),
) {
    let n = cells.limit.len().min(cells.x.len()).min(cells.y.len());
    let (xs, ys, cs) = (&cells.x[..n], &cells.y[..n], &cells.limit[..n]);
    let mut xc = xs.chunks_exact(LANES);
    let mut yc = ys.chunks_exact(LANES);
    let mut cc = cs.chunks_exact(LANES);
    for ((x, y), c) in (&mut xc).zip(&mut yc).zip(&mut cc) {
        let (mut x4, mut y4, mut c4) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        x4.copy_from_slice(x);
        y4.copy_from_slice(y);
        c4.copy_from_slice(c);
        f(&x4, &y4, &c4);
    }
    let rest = cc.remainder().len();
    if rest > 0 {
        let (mut x4, mut y4, mut c4) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
        x4[..rest].copy_from_slice(xc.remainder());
        y4[..rest].copy_from_slice(yc.remainder());
        c4[..rest].copy_from_slice(cc.remainder());
        f(&x4, &y4, &c4);
    }
}

/// Sums the lanes in a fixed order.
#[inline(always)]
fn lane_sum(a: [f64; LANES]) -> f64 {
    (a[0] + a[1]) + (a[2] + a[3])
}

/// g(z) = Σ cᵢ |uᵢ(z)|: the friction power per unit time, a norm of z.
#[inline]
fn dissipation(cells: &FrictionCells<'_>, z: [f64; 3]) -> f64 {
    let mut g = [0.0; LANES];
    for_each_group(cells, |x, y, c| {
        for l in 0..LANES {
            let ux = z[0] - z[2] * y[l];
            let uy = z[1] + z[2] * x[l];
            g[l] += c[l] * math::sqrt(ux * ux + uy * uy);
        }
    });
    lane_sum(g)
}

/// Solves a symmetric positive definite 3×3 system `a x = b` (upper triangle
/// `a = [a00, a01, a02, a11, a12, a22]`) by the square-root-free Cholesky
/// factorisation a = L D Lᵀ (no square roots, three divisions: a short
/// dependency chain, as it sits between two passes over the cells). None if
/// not SPD.
fn solve_spd3(a: [f64; 6], b: [f64; 3]) -> Option<[f64; 3]> {
    let d0 = a[0];
    if !math::is_positive(d0) {
        return None;
    }
    let l10 = a[1] / d0;
    let l20 = a[2] / d0;
    let d1 = a[3] - l10 * a[1];
    if !math::is_positive(d1) {
        return None;
    }
    let e21 = a[4] - l20 * a[1];
    let l21 = e21 / d1;
    let d2 = a[5] - l20 * a[2] - l21 * e21;
    if !math::is_positive(d2) {
        return None;
    }
    // L y = b, D w = y, Lᵀ x = w.
    let y0 = b[0];
    let y1 = b[1] - l10 * y0;
    let y2 = b[2] - l20 * y0 - l21 * y1;
    let x2 = y2 / d2;
    let x1 = y1 / d1 - l21 * x2;
    let x0 = y0 / d0 - l10 * x1 - l20 * x2;
    Some([x0, x1, x2])
}

/// The implicit friction step with its warm-start memory (the last friction
/// impulses, and the last centre of rotation of the stick test). The memory
/// only chooses starting points; the answer is the problem's unique
/// minimiser.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionSolver {
    params: SolverParams,
    /// The friction's velocity change z_free − z of the last two slip steps,
    /// the last first; a slip step that ended at z = 0 exactly, like a stick
    /// step, leaves none (the older is kept only while the object slid both
    /// times).
    impulses: [Option<[f64; 3]>; 2],
    last_centre: [[f64; 2]; 2],
}

impl FrictionSolver {
    /// A solver with the given tolerances and no memory.
    pub fn new(params: SolverParams) -> Self {
        Self {
            params,
            impulses: [None; 2],
            last_centre: [[0.0; 2]; 2],
        }
    }

    /// Forgets the warm-start memory.
    pub fn reset(&mut self) {
        self.impulses = [None; 2];
        self.last_centre = [[0.0; 2]; 2];
    }

    /// Remembers a slip step's outcome `z` (from `z_free`).
    fn remember_slip(&mut self, z_free: [f64; 3], z: [f64; 3]) {
        let impulse = [z_free[0] - z[0], z_free[1] - z[1], z_free[2] - z[2]];
        self.impulses = [(z != [0.0; 3]).then_some(impulse), self.impulses[0]];
    }

    /// Forgets the slip memory (the object stuck).
    fn remember_stick(&mut self) {
        self.impulses = [None; 2];
    }

    /// One step: the minimiser of `½|z − z_free|²_M + h Σ cᵢ|uᵢ(z)|` with
    /// `M = diag(mass[0], mass[1], mass[2])` (the third is I_z / L²).
    pub fn solve(
        &mut self,
        cells: &FrictionCells<'_>,
        mass: [f64; 3],
        z_free: [f64; 3],
        h: f64,
    ) -> FrictionStep {
        let (total, mx, my) = limit_sums(cells);
        if !math::is_positive(total) {
            self.remember_slip(z_free, z_free);
            return FrictionStep {
                z: z_free,
                stuck: false,
                converged: true,
                iterations: 0,
            };
        }
        let w = [
            mass[0] * z_free[0],
            mass[1] * z_free[1],
            mass[2] * z_free[2],
        ];
        let mut iterations = 0;
        // While sliding, the start is the last slip velocity moved by the
        // change of the free velocity and of the friction's velocity change
        // (extrapolated linearly from the last two steps): friction varies
        // smoothly while the object slides, so Newton usually needs one step
        // fewer from here than from the last velocity itself (two passes
        // over the cells instead of three in most slip steps of the rotation
        // experiment). If the start already beats
        // f(0) = ½ z_freeᵀ M z_free, V = 0 is not the minimiser, so the
        // object slips, and Newton goes on from there with the pass it has
        // just made.
        let f_zero = 0.5 * dot(w, z_free);
        let mut start = None;
        if let Some(last) = self.impulses[0] {
            let impulse = match self.impulses[1] {
                Some(before) => [
                    2.0 * last[0] - before[0],
                    2.0 * last[1] - before[1],
                    2.0 * last[2] - before[2],
                ],
                None => last,
            };
            let guess = [
                z_free[0] - impulse[0],
                z_free[1] - impulse[1],
                z_free[2] - impulse[2],
            ];
            let parts = objective(cells, mass, z_free, h, guess);
            iterations += 1;
            if parts.0 < f_zero {
                start = Some((guess, parts));
            }
        }
        let (z0, parts) = match start {
            Some(s) => s,
            None => match self.slip_direction(
                cells,
                w,
                h,
                total,
                [mx / total, my / total],
                &mut iterations,
            ) {
                None => {
                    self.remember_stick();
                    return FrictionStep {
                        z: [0.0; 3],
                        stuck: true,
                        converged: true,
                        iterations,
                    };
                }
                Some((d, gd)) => {
                    let z0 = ray_minimiser(mass, w, h, d, gd);
                    iterations += 1;
                    (z0, objective(cells, mass, z_free, h, z0))
                }
            },
        };
        let (z, converged, it) = self.newton(cells, mass, z_free, h, z0, parts);
        self.remember_slip(z_free, z);
        FrictionStep {
            z,
            stuck: false,
            converged,
            iterations: iterations + it,
        }
    }

    /// One step of an object at rest relative to the plate, with static
    /// friction above kinetic (Coulomb's two coefficients): the object stays
    /// at rest (z = 0 exactly) iff the wrench that holds it lies inside the
    /// limit surface of `static_cells` (limits μ_s pᵢAᵢ), the exact stick
    /// test of [`FrictionSolver::solve`]; otherwise it breaks away and the
    /// step is the kinetic one, [`FrictionSolver::solve`] with `kinetic`
    /// (limits μ pᵢAᵢ, cell by cell at most the static ones, so the kinetic
    /// step then slips too). Friction still only removes energy: the object
    /// either stays at rest or takes the kinetic step, which does.
    pub fn solve_from_rest(
        &mut self,
        kinetic: &FrictionCells<'_>,
        static_cells: &FrictionCells<'_>,
        mass: [f64; 3],
        z_free: [f64; 3],
        h: f64,
    ) -> FrictionStep {
        let (total, mx, my) = limit_sums(static_cells);
        let mut iterations = 0;
        if math::is_positive(total) {
            let w = [
                mass[0] * z_free[0],
                mass[1] * z_free[1],
                mass[2] * z_free[2],
            ];
            let centroid = [mx / total, my / total];
            if self
                .slip_direction(static_cells, w, h, total, centroid, &mut iterations)
                .is_none()
            {
                self.remember_stick();
                return FrictionStep {
                    z: [0.0; 3],
                    stuck: true,
                    converged: true,
                    iterations,
                };
            }
        }
        let mut r = self.solve(kinetic, mass, z_free, h);
        r.iterations += iterations;
        r
    }

    /// None if the wrench `w` (times 1/h) lies inside the limit surface
    /// (stick); otherwise a direction d with `w·d > h g(d)` (descent from
    /// 0), with g(d). `total` is Σcᵢ, `centroid` the pressure centroid.
    fn slip_direction(
        &mut self,
        cells: &FrictionCells<'_>,
        w: [f64; 3],
        h: f64,
        total: f64,
        centroid: [f64; 2],
        iterations: &mut u32,
    ) -> Option<([f64; 3], f64)> {
        // Pure translation.
        let wt = math::hypot(w[0], w[1]);
        if wt > h * total {
            return Some(([w[0], w[1], 0.0], total * wt));
        }
        // Rotation about a centre q: only the sign of the moment about the
        // pressure centroid can fail (Jensen bound, module docs).
        let [cx, cy] = centroid;
        let moment = w[2] + w[0] * cy - w[1] * cx;
        if moment == 0.0 {
            return None;
        }
        // A cheap sufficient condition first. With G = Σcᵢ|ρᵢ − ρ̄| and
        // r = |q − ρ̄|, Σcᵢ|ρᵢ − q| ≥ max(G − Σc r, Σc r) (triangle
        // inequality, Jensen), so Φ(q) ≥ h max(G − Σc r, Σc r) − |w_t| r −
        // |M_c|, whose least value over r (at r = G / 2Σc) is
        // G (hΣc − |w_t|) / 2Σc − |M_c|. Where that is not negative, no
        // centre can fail: the object sticks (held with a moment well inside
        // its friction moment: most stick steps). The margin covers the
        // rounding of G.
        let slack = h * total - wt;
        if holds_moment(cells, moment, slack, total, centroid) {
            return None;
        }
        let s = if moment > 0.0 { 1.0 } else { -1.0 };
        let slot = if s > 0.0 { 0 } else { 1 };
        let mut q = self.last_centre[slot];
        if !(q[0].is_finite() && q[1].is_finite()) || q == [0.0, 0.0] {
            q = [cx, cy];
        }
        let n_cells = cells.limit.len();
        let (xs, ys, cs) = (
            &cells.x[..n_cells],
            &cells.y[..n_cells],
            &cells.limit[..n_cells],
        );
        let phi = |q: [f64; 2]| -> (f64, [f64; 2], [f64; 3], usize, f64) {
            // Φ, ∇Φ (a subgradient: a cell exactly at q is left out), the
            // Hessian (h00, h01, h11), and the nearest loaded cell with its
            // distance, in one branch-free (vectorised) pass.
            let mut g = [0.0; LANES];
            let (mut g0, mut g1) = ([0.0; LANES], [0.0; LANES]);
            let (mut h0, mut h1, mut h2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            let mut near = [f64::INFINITY; LANES];
            for_each_group(cells, |x, y, c| {
                for l in 0..LANES {
                    let dx = q[0] - x[l];
                    let dy = q[1] - y[l];
                    let r = math::sqrt(dx * dx + dy * dy);
                    g[l] += c[l] * r;
                    // (A select, not f64::min: the same for these
                    // non-NaN values, and it vectorises.)
                    let loaded = if c[l] > 0.0 { r } else { f64::INFINITY };
                    near[l] = if loaded < near[l] { loaded } else { near[l] };
                    let inv = if r > 1e-15 { 1.0 / r } else { 0.0 };
                    let k = c[l] * inv;
                    g0[l] += k * dx;
                    g1[l] += k * dy;
                    let k3 = k * inv * inv;
                    h0[l] += k3 * dy * dy;
                    h1[l] -= k3 * dx * dy;
                    h2[l] += k3 * dx * dx;
                }
            });
            let (g, g0, g1) = (lane_sum(g), lane_sum(g0), lane_sum(g1));
            let (h0, h1, h2) = (lane_sum(h0), lane_sum(h1), lane_sum(h2));
            let nearest_r = near[0].min(near[1]).min(near[2]).min(near[3]);
            // Which cell is nearest, only when it matters (rare).
            let mut nearest = 0;
            if nearest_r < 1e-3 {
                for i in 0..n_cells {
                    let r = math::hypot(q[0] - xs[i], q[1] - ys[i]);
                    if cs[i] > 0.0 && r == nearest_r {
                        nearest = i;
                        break;
                    }
                }
            }
            let value = h * g - s * (w[2] + w[0] * q[1] - w[1] * q[0]);
            let grad = [h * g0 + s * w[1], h * g1 - s * w[0]];
            (value, grad, [h * h0, h * h1, h * h2], nearest, nearest_r)
        };
        let (mut val, mut grad, mut hess, mut near, mut near_r) = phi(q);
        *iterations += 1;
        // A rigorous stick certificate from any point q: Φ grows at least
        // like A|q − ρ̄| − |M_c| with A = hΣc − |w_t| (Jensen), so the
        // minimiser lies within R = (Φ(q) + |M_c|)/A of ρ̄, and convexity
        // gives min Φ ≥ Φ(q) − |∇Φ(q)| (R + |q − ρ̄|).
        let certified = |q: [f64; 2], val: f64, grad: [f64; 2]| -> bool {
            let reach = (val + moment.abs()) / slack + math::hypot(q[0] - cx, q[1] - cy);
            math::is_positive(slack) && val - math::hypot(grad[0], grad[1]) * reach >= 0.0
        };
        let ridge = 1e-12 * h * total;
        for _ in 0..self.params.max_iterations {
            if val < 0.0 || certified(q, val, grad) {
                break;
            }
            // The minimum of a Weber-type function often sits exactly on a
            // cell, where Φ has a kink and Newton crawls. The cell is the
            // minimiser iff the rest of the gradient there is within its own
            // weight h·c_j (Weiszfeld's test): then Φ(ρ_j) is the minimum.
            if near_r < 1e-3 {
                let qj = [cells.x[near], cells.y[near]];
                let (vj, gj, hj, nj, rj) = phi(qj);
                *iterations += 1;
                if math::hypot(gj[0], gj[1]) <= h * cells.limit[near] {
                    q = qj;
                    val = vj;
                    break;
                }
                if vj < val {
                    (q, val, grad, hess, near, near_r) = (qj, vj, gj, hj, nj, rj);
                    if val < 0.0 {
                        break;
                    }
                }
            }
            let (a, b, c) = (hess[0] + ridge, hess[1], hess[2] + ridge);
            let det = a * c - b * b;
            let step = if det > 0.0 {
                [
                    -(c * grad[0] - b * grad[1]) / det,
                    -(a * grad[1] - b * grad[0]) / det,
                ]
            } else {
                [-grad[0] / a.max(ridge), -grad[1] / c.max(ridge)]
            };
            let decrement = -(grad[0] * step[0] + grad[1] * step[1]);
            // Converged: the minimum is within a hair of the current value
            // (the Newton decrement bounds val - min for this near-quadratic
            // function), or below the rounding of val.
            if decrement <= 1e-13 * h * total || decrement <= 1e-14 * val.abs() {
                break;
            }
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..40 {
                let trial = [q[0] + alpha * step[0], q[1] + alpha * step[1]];
                if trial == q {
                    break;
                }
                let (v2, g2, h2, n2, r2) = phi(trial);
                *iterations += 1;
                if v2 <= val - 1e-4 * alpha * decrement {
                    (q, val, grad, hess, near, near_r) = (trial, v2, g2, h2, n2, r2);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        self.last_centre[slot] = q;
        if val < 0.0 {
            // g(d) = |d₃| Σ cᵢ|ρᵢ − q| = (Φ + s(...)) / h.
            let gd = (val + s * (w[2] + w[0] * q[1] - w[1] * q[0])) / h;
            Some(([s * q[1], -s * q[0], s], gd))
        } else {
            None
        }
    }

    /// Damped Newton on the primal problem from `z0` (with f(z0) < f(0)),
    /// given the objective's parts there.
    #[allow(clippy::too_many_arguments)]
    fn newton(
        &self,
        cells: &FrictionCells<'_>,
        mass: [f64; 3],
        z_free: [f64; 3],
        h: f64,
        z0: [f64; 3],
        parts: (f64, [f64; 3], [f64; 6]),
    ) -> ([f64; 3], bool, u32) {
        let quadratic = |z: [f64; 3]| -> f64 { quadratic_part(mass, z_free, z) };
        let eval = |z: [f64; 3]| objective(cells, mass, z_free, h, z);
        let mut z = z0;
        let (mut f, mut grad, mut hess) = parts;
        let mut iterations = 0;
        for _ in 0..self.params.max_iterations {
            iterations += 1;
            // Newton that has not converged in a few steps is usually
            // circling a kink: the object turns about one cell's point
            // (uⱼ = 0), where the objective is not differentiable. Test that
            // point exactly now and then.
            if iterations % KINK_TEST_EVERY == 0
                && let Some(zk) = kink_minimiser(cells, mass, z_free, h, z)
            {
                return (zk, true, iterations);
            }
            let Some(step) = solve_spd3(hess, [-grad[0], -grad[1], -grad[2]]) else {
                return (z, false, iterations);
            };
            let size = step[0].abs().max(step[1].abs()).max(step[2].abs());
            let scale = z[0].abs().max(z[1].abs()).max(z[2].abs());
            let slope = dot(grad, step);
            // Converged: the step is below tolerance, or the decrease it
            // promises is below the rounding of f (then no line search can
            // judge it, and the quadratic model is exact enough to trust).
            if size <= self.params.velocity_tolerance + self.params.relative_tolerance * scale
                || -slope <= 1e-13 * f.abs()
            {
                return (
                    [z[0] + step[0], z[1] + step[1], z[2] + step[2]],
                    true,
                    iterations,
                );
            }
            // The full step, judged with the pass that also prepares the next
            // iteration; halve it (objective-only passes) if it fails Armijo.
            let full = [z[0] + step[0], z[1] + step[1], z[2] + step[2]];
            let (ft, gt, ht) = eval(full);
            if ft <= f + 1e-4 * slope {
                (z, f, grad, hess) = (full, ft, gt, ht);
                continue;
            }
            let mut alpha = 0.5;
            let mut accepted = false;
            for _ in 0..50 {
                let trial = [
                    z[0] + alpha * step[0],
                    z[1] + alpha * step[1],
                    z[2] + alpha * step[2],
                ];
                if trial == z {
                    break;
                }
                if quadratic(trial) + h * dissipation(cells, trial) <= f + 1e-4 * alpha * slope {
                    z = trial;
                    (f, grad, hess) = eval(z);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                // No decrease along Newton's direction: z is the minimiser to
                // machine precision.
                return (z, true, iterations);
            }
        }
        (z, false, iterations)
    }
}

/// How often (in Newton iterations) the primal Newton tests whether the
/// minimiser is a kink ([`kink_minimiser`]); a smooth minimiser takes 2–4.
const KINK_TEST_EVERY: u32 = 4;

/// The minimiser of the objective if it is a turn about the point of the
/// cell j nearest to the rotation centre of `z` (the cell with the smallest
/// |uⱼ(z)|), else None.
///
/// Turning about cell j means z = t dⱼ with dⱼ = (ρⱼy, −ρⱼx, 1), where
/// |uᵢ(t dⱼ)| = |t| |ρᵢ − ρⱼ|, so along that line the objective is
/// ½ a t² − b t + h |t| G + const (a = dⱼᵀMdⱼ, b = dⱼᵀM z_free,
/// G = Σ cᵢ|ρᵢ − ρⱼ|), minimised in closed form. The point is the minimiser
/// of the whole problem iff the rest of the optimality condition holds with
/// cell j's subgradient: the residual r = M(z − z_free) − h wᵢ≠ⱼ(z) (its
/// component along dⱼ is zero by the line's optimality) has a translational
/// part within cell j's limit, |(r_x, r_y)| ≤ h cⱼ.
fn kink_minimiser(
    cells: &FrictionCells<'_>,
    mass: [f64; 3],
    z_free: [f64; 3],
    h: f64,
    z: [f64; 3],
) -> Option<[f64; 3]> {
    let n = cells.limit.len().min(cells.x.len()).min(cells.y.len());
    let (mut j, mut best) = (None, f64::INFINITY);
    for i in 0..n {
        let ux = z[0] - z[2] * cells.y[i];
        let uy = z[1] + z[2] * cells.x[i];
        let u2 = ux * ux + uy * uy;
        if cells.limit[i] > 0.0 && u2 < best {
            (j, best) = (Some(i), u2);
        }
    }
    let j = j?;
    let (xj, yj, cj) = (cells.x[j], cells.y[j], cells.limit[j]);
    let d = [yj, -xj, 1.0];
    let a = mass[0] * d[0] * d[0] + mass[1] * d[1] * d[1] + mass[2];
    let b = mass[0] * d[0] * z_free[0] + mass[1] * d[1] * z_free[1] + mass[2] * z_free[2];
    let mut g = 0.0;
    for i in 0..n {
        g += cells.limit[i] * math::hypot(cells.x[i] - xj, cells.y[i] - yj);
    }
    let excess = math::abs(b) - h * g;
    if !math::is_positive(excess) {
        // t = 0: no turn at all (the stick test decides that case).
        return None;
    }
    let t = if b > 0.0 { excess / a } else { -excess / a };
    // uⱼ(zk) is exactly zero: fl(t·yⱼ) − fl(t·yⱼ) and −fl(t·xⱼ) + fl(t·xⱼ).
    let zk = [t * yj, -(t * xj), t];
    let w = sliding_wrench(cells, zk);
    let r = [
        mass[0] * (zk[0] - z_free[0]) - h * w[0],
        mass[1] * (zk[1] - z_free[1]) - h * w[1],
    ];
    (math::hypot(r[0], r[1]) <= h * cj).then_some(zk)
}

/// The cheap sufficient stick condition of the stick test: whether the
/// moment `moment` about the pressure centroid (with `slack` = hΣc − |w_t|,
/// `total` = Σc) satisfies |M_c| ≤ G·slack / 2Σc, G = Σcᵢ|ρᵢ − ρ̄|
/// ([`FrictionSolver::slip_direction`] derives it).
fn holds_moment(
    cells: &FrictionCells<'_>,
    moment: f64,
    slack: f64,
    total: f64,
    centroid: [f64; 2],
) -> bool {
    if !math::is_positive(slack) {
        return false;
    }
    let mut g = [0.0; LANES];
    for_each_group(cells, |x, y, c| {
        for l in 0..LANES {
            let (dx, dy) = (x[l] - centroid[0], y[l] - centroid[1]);
            g[l] += c[l] * math::sqrt(dx * dx + dy * dy);
        }
    });
    let spread = lane_sum(g);
    math::abs(moment) <= (1.0 - 1e-9) * 0.5 * spread * slack / total
}

/// Σcᵢ and the first moments Σcᵢρᵢ of the limits (the pressure centroid the
/// stick test needs), in one pass.
fn limit_sums(cells: &FrictionCells<'_>) -> (f64, f64, f64) {
    let (mut total, mut mx, mut my) = (0.0, 0.0, 0.0);
    for ((&c, &x), &y) in cells.limit.iter().zip(cells.x).zip(cells.y) {
        total += c;
        mx += c * x;
        my += c * y;
    }
    (total, mx, my)
}

/// ½ (z − z_free)ᵀ M (z − z_free).
#[inline]
fn quadratic_part(mass: [f64; 3], z_free: [f64; 3], z: [f64; 3]) -> f64 {
    let d = [z[0] - z_free[0], z[1] - z_free[1], z[2] - z_free[2]];
    0.5 * (mass[0] * d[0] * d[0] + mass[1] * d[1] * d[1] + mass[2] * d[2] * d[2])
}

/// The objective f(z) = ½|z − z_free|²_M + h Σ cᵢ|uᵢ(z)|, its gradient and
/// Hessian (upper triangle), in one branch-free pass; a cell sliding at
/// exactly zero speed (a kink) contributes nothing to the derivatives.
fn objective(
    cells: &FrictionCells<'_>,
    mass: [f64; 3],
    z_free: [f64; 3],
    h: f64,
    z: [f64; 3],
) -> (f64, [f64; 3], [f64; 6]) {
    let mut g = [0.0; LANES];
    let (mut g0, mut g1, mut g2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
    let mut hh = [[0.0; LANES]; 6];
    for_each_group(cells, |x, y, c| {
        for l in 0..LANES {
            let (rx, ry) = (x[l], y[l]);
            let ux = z[0] - z[2] * ry;
            let uy = z[1] + z[2] * rx;
            let n = math::sqrt(ux * ux + uy * uy);
            g[l] += c[l] * n;
            let inv = if n > 1e-300 { 1.0 / n } else { 0.0 };
            let (nx, ny) = (ux * inv, uy * inv);
            g0[l] += c[l] * nx;
            g1[l] += c[l] * ny;
            g2[l] += c[l] * (rx * ny - ry * nx);
            // Curvature across the sliding direction t = (−ny, nx).
            let k = c[l] * inv;
            let a2 = rx * nx + ry * ny;
            hh[0][l] += k * ny * ny;
            hh[1][l] -= k * ny * nx;
            hh[2][l] -= k * ny * a2;
            hh[3][l] += k * nx * nx;
            hh[4][l] += k * nx * a2;
            hh[5][l] += k * a2 * a2;
        }
    });
    let (g, g0, g1, g2) = (lane_sum(g), lane_sum(g0), lane_sum(g1), lane_sum(g2));
    let [h0, h1, h2, h3, h4, h5] = hh.map(lane_sum);
    let f = quadratic_part(mass, z_free, z) + h * g;
    let grad = [
        mass[0] * (z[0] - z_free[0]) + h * g0,
        mass[1] * (z[1] - z_free[1]) + h * g1,
        mass[2] * (z[2] - z_free[2]) + h * g2,
    ];
    let hess = [
        mass[0] + h * h0,
        h * h1,
        h * h2,
        mass[1] + h * h3,
        h * h4,
        mass[2] + h * h5,
    ];
    (f, grad, hess)
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The minimiser of the objective along the ray t·d, t ≥ 0, for a descent
/// direction d with g(d) = `gd`: t* = (w·d − h g(d)) / dᵀMd.
fn ray_minimiser(mass: [f64; 3], w: [f64; 3], h: f64, d: [f64; 3], gd: f64) -> [f64; 3] {
    let dmd = mass[0] * d[0] * d[0] + mass[1] * d[1] * d[1] + mass[2] * d[2] * d[2];
    let t = ((dot(w, d) - h * gd) / dmd).max(0.0);
    [t * d[0], t * d[1], t * d[2]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    /// A ring of cells: a crude disk patch of radius 1 (scaled units).
    fn ring(n: usize, c: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let mut x = Vec::new();
        let mut y = Vec::new();
        for r in [0.3, 0.7] {
            for k in 0..n {
                let a = 2.0 * core::f64::consts::PI * (k as f64 + 0.25) / n as f64;
                x.push(r * math::cos(a));
                y.push(r * math::sin(a));
            }
        }
        let l = alloc::vec![c; x.len()];
        (x, y, l)
    }

    /// The optimality residual M(z − z_free) − h·wrench(z): zero at a
    /// minimiser where every cell slides.
    fn residual(
        cells: &FrictionCells<'_>,
        mass: [f64; 3],
        z_free: [f64; 3],
        h: f64,
        z: [f64; 3],
    ) -> [f64; 3] {
        let w = sliding_wrench(cells, z);
        core::array::from_fn(|k| mass[k] * (z[k] - z_free[k]) - h * w[k])
    }

    #[test]
    fn translation_inside_the_cone_sticks_exactly() {
        let (x, y, l) = ring(12, 0.1); // Σc = 2.4 N
        let cells = FrictionCells {
            x: &x,
            y: &y,
            limit: &l,
        };
        let mut s = FrictionSolver::new(SolverParams::default());
        let h = 1e-3;
        // Free velocity from a force of 2.3 N on 1 kg: below Σc, sticks.
        let r = s.solve(&cells, [1.0, 1.0, 0.5], [2.3 * h, 0.0, 0.0], h);
        assert!(r.stuck && r.z == [0.0; 3]);
        // 2.5 N: slides, and the decrement is exactly the friction impulse.
        let r = s.solve(&cells, [1.0, 1.0, 0.5], [2.5 * h, 0.0, 0.0], h);
        assert!(!r.stuck);
        assert!((r.z[0] - 0.1 * h).abs() < 1e-12, "{:?}", r.z);
        assert!(r.z[1].abs() < 1e-12 && r.z[2].abs() < 1e-12);
    }

    #[test]
    fn pure_moment_threshold_is_the_limit_moment() {
        // Limit moment about the centre: Σ c r = 12·0.1·(0.3+0.7) = 1.2 (N·L).
        let (x, y, l) = ring(12, 0.1);
        let cells = FrictionCells {
            x: &x,
            y: &y,
            limit: &l,
        };
        let mut s = FrictionSolver::new(SolverParams::default());
        let h = 1e-3;
        let r = s.solve(&cells, [1.0, 1.0, 1.0], [0.0, 0.0, 1.19 * h], h);
        assert!(r.stuck, "{r:?}");
        let r = s.solve(&cells, [1.0, 1.0, 1.0], [0.0, 0.0, 1.21 * h], h);
        assert!(!r.stuck);
        assert!((r.z[2] - 0.01 * h).abs() < 1e-9, "{:?}", r.z);
    }

    #[test]
    fn optimality_conditions_hold_on_slip() {
        // At a slip solution the gradient of the objective vanishes:
        // M(z − z_free) − h·wrench(z) = 0.
        let (x, y, l) = ring(16, 0.05);
        let cells = FrictionCells {
            x: &x,
            y: &y,
            limit: &l,
        };
        let mut s = FrictionSolver::new(SolverParams::default());
        let h = 1e-3;
        let mass = [0.048, 0.048, 0.024];
        let zf = [0.03, -0.01, 0.02];
        let r = s.solve(&cells, mass, zf, h);
        assert!(!r.stuck && r.converged);
        for (k, res) in residual(&cells, mass, zf, h, r.z).into_iter().enumerate() {
            assert!(res.abs() < 1e-12, "component {k}: {res}");
        }
    }

    #[test]
    fn a_turn_about_a_heavily_loaded_cell_is_found_exactly() {
        // A pivot cell carrying more than all the others together: for a
        // free velocity that turns about it, the others' friction can never
        // move it (its limit exceeds their whole force), so the minimiser
        // turns exactly about the pivot, a kink of the objective where plain
        // Newton circles without meeting its tolerance.
        let (mut x, mut y, mut l) = ring(12, 0.05); // Σc = 1.2 N
        let (px, py) = (0.3, 0.1);
        x.push(px);
        y.push(py);
        l.push(2.0);
        let cells = FrictionCells {
            x: &x,
            y: &y,
            limit: &l,
        };
        let mut s = FrictionSolver::new(SolverParams::default());
        let h = 1e-3;
        let mass = [0.048, 0.048, 0.02];
        let t0 = 2.0;
        let zf = [t0 * py, -t0 * px, t0];
        let r = s.solve(&cells, mass, zf, h);
        assert!(!r.stuck && r.converged, "{r:?}");
        assert!(r.iterations <= 12, "{r:?}");
        // On the pivot's line (exactly: its slip velocity is zero), and
        // optimal there: the line's 1-D condition in closed form.
        let z = r.z;
        assert_eq!(z[0] - z[2] * py, 0.0, "{z:?}");
        assert_eq!(z[1] + z[2] * px, 0.0, "{z:?}");
        let g: f64 = (0..x.len())
            .map(|i| l[i] * math::hypot(x[i] - px, y[i] - py))
            .sum();
        let a = mass[0] * py * py + mass[1] * px * px + mass[2];
        let b = mass[0] * py * zf[0] - mass[1] * px * zf[1] + mass[2] * zf[2];
        let t = (b - h * g) / a;
        // 1e-12 relative: rounding of the sums.
        assert!((z[2] - t).abs() < 1e-12 * t.abs(), "{} vs {t}", z[2]);
        // And the rest of the optimality condition: the pivot's friction
        // (at most h·c) balances the translational residual.
        let res = residual(&cells, mass, zf, h, z);
        assert!(math::hypot(res[0], res[1]) <= h * 2.0);
    }

    #[test]
    fn the_cheap_stick_condition_never_holds_a_wrench_that_slips() {
        // Wherever the cheap condition says stick, Φ(q) ≥ 0 on a fine grid
        // of rotation centres (both senses): no centre the exact test would
        // find can fail. Off-centre, uneven loads; wrenches from zero to
        // past the limit surface.
        let (mut x, mut y, mut l) = ring(9, 0.0);
        for (i, c) in l.iter_mut().enumerate() {
            *c = 0.02 + 0.01 * (i % 5) as f64;
        }
        x.push(0.5);
        y.push(-0.2);
        l.push(0.3);
        let cells = FrictionCells {
            x: &x,
            y: &y,
            limit: &l,
        };
        let h = 1e-3;
        let (total, mx, my) = limit_sums(&cells);
        let centroid = [mx / total, my / total];
        let g: f64 = (0..x.len())
            .map(|k| l[k] * math::hypot(x[k] - centroid[0], y[k] - centroid[1]))
            .sum();
        let mut held = 0;
        for i in 0..40 {
            for j in 0..40 {
                let a = 2.0 * core::f64::consts::PI * i as f64 / 40.0;
                let ft = h * total * 1.1 * j as f64 / 40.0;
                let (wx, wy) = (ft * math::cos(a), ft * math::sin(a));
                let moment = h * g * math::sin(3.0 * a + 0.1 * j as f64);
                let wn = moment - wx * centroid[1] + wy * centroid[0];
                let slack = h * total - math::hypot(wx, wy);
                if !holds_moment(&cells, moment, slack, total, centroid) {
                    continue;
                }
                held += 1;
                for u in -60..=60 {
                    for v in -60..=60 {
                        let q = [u as f64 * 0.05, v as f64 * 0.05];
                        let spread: f64 = (0..x.len())
                            .map(|k| l[k] * math::hypot(x[k] - q[0], y[k] - q[1]))
                            .sum();
                        let m = wn + wx * q[1] - wy * q[0];
                        // 1e-15: rounding of the sums.
                        assert!(h * spread - m.abs() >= -1e-15, "{i} {j} at {q:?}");
                    }
                }
            }
        }
        assert!(held > 100, "the condition should hold for many: {held}");
    }

    #[test]
    fn friction_alone_never_adds_energy() {
        let (x, y, l) = ring(10, 0.03);
        let cells = FrictionCells {
            x: &x,
            y: &y,
            limit: &l,
        };
        let mut s = FrictionSolver::new(SolverParams::default());
        let mass = [0.05, 0.05, 0.02];
        let mut z = [0.2, -0.1, 0.3];
        let ke = |z: [f64; 3]| {
            0.5 * (mass[0] * z[0] * z[0] + mass[1] * z[1] * z[1] + mass[2] * z[2] * z[2])
        };
        let mut last = ke(z);
        for _ in 0..2000 {
            z = s.solve(&cells, mass, z, 1e-3).z;
            let e = ke(z);
            assert!(e <= last, "energy rose from {last} to {e}");
            last = e;
        }
        assert_eq!(
            z, [0.0; 3],
            "friction must bring the object to rest exactly"
        );
    }
}
