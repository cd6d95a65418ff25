//! The normal pressure over the contact patch.
//!
//! The contact must supply, at each material point, the normal specific
//! force `a_n(ρ) = −b_z` of [`crate::kinematics`]; for the (X, Θ) plate
//! `a_n = g cos Θ + Θ̈ y_r + 2 Θ̇ ẏ_r` (the paper's eq. (3) is Θ ≈ Θ̇ ≈ 0).
//! `a_n` is affine in the offset ρ from the centre of mass, so it is fixed by
//! three numbers (α, βx, βy).
//!
//! With the whole footprint on the plate, the pressure is `p = (m/A) a_n`
//! (docs/PHYSICS.md). Where part of the footprint overhangs the plate edge, the
//! pressure is the linear field over the supported cells that carries the
//! same normal force and both tipping moments as the full field. Negative
//! pressure anywhere is a lift-off (tipping) event, reported to the caller:
//! the friction then uses the positive part, and the report says so.

use crate::math;

/// The affine normal specific force `a_n(ρ) = alpha + beta_x ρx + beta_y ρy` \[m/s²\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalField {
    /// a_n at the centre of mass \[m/s²\].
    pub alpha: f64,
    /// ∂a_n/∂ρx \[1/s²\].
    pub beta_x: f64,
    /// ∂a_n/∂ρy \[1/s²\].
    pub beta_y: f64,
}

/// What the pressure computation found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureSummary {
    /// Total normal force N = m a_n(0) \[N\].
    pub normal_force: f64,
    /// Smallest pressure over the supported cells (before taking the
    /// positive part) \[Pa\].
    pub min_pressure: f64,
    /// Number of cells on the plate.
    pub supported_cells: usize,
    /// Whether the object lifts or tips (negative pressure somewhere, no net
    /// normal force, or too few supported cells to carry the moments).
    pub lift_off: bool,
}

/// Fills `limit[i] = μ max(pᵢ, 0) Aᵢ` for cells at plate-frame offsets
/// (`rx`, `ry`) from the centre of mass, given which cells are on the plate
/// (`on_plate`; `None` when all are), and returns the summary.
#[allow(clippy::too_many_arguments)]
pub fn friction_limits(
    field: NormalField,
    mass: f64,
    area: f64,
    mu: f64,
    rx: &[f64],
    ry: &[f64],
    cell_area: &[f64],
    on_plate: Option<&[bool]>,
    limit: &mut [f64],
) -> PressureSummary {
    let n = rx.len().min(ry.len()).min(cell_area.len()).min(limit.len());
    let normal_force = mass * field.alpha;
    let k = mass / area;
    let Some(on_plate) = on_plate else {
        // Fully supported: p = (m/A) a_n, one vectorisable pass.
        let (p0, px, py) = (k * field.alpha, k * field.beta_x, k * field.beta_y);
        // In groups of four (the tail one by one), so that the pass
        // vectorises; a minimum is exact, so its grouping does not change it.
        let mut min_p = [f64::INFINITY; 4];
        let (xg, xt) = rx[..n].as_chunks::<4>();
        let (yg, yt) = ry[..n].as_chunks::<4>();
        let (ag, at) = cell_area[..n].as_chunks::<4>();
        let (lg, lt) = limit[..n].as_chunks_mut::<4>();
        let positive_part = |p: f64| if p > 0.0 { p } else { 0.0 };
        for (((x, y), a), l) in xg.iter().zip(yg).zip(ag).zip(lg) {
            for k in 0..4 {
                let p = p0 + px * x[k] + py * y[k];
                min_p[k] = if p < min_p[k] { p } else { min_p[k] };
                l[k] = mu * positive_part(p) * a[k];
            }
        }
        for (k, (((x, y), a), l)) in xt.iter().zip(yt).zip(at).zip(lt).enumerate() {
            let p = p0 + px * x + py * y;
            min_p[k] = if p < min_p[k] { p } else { min_p[k] };
            *l = mu * positive_part(p) * a;
        }
        let min_p = min_p[0].min(min_p[1]).min(min_p[2]).min(min_p[3]);
        if !math::is_positive(normal_force) {
            limit.iter_mut().for_each(|l| *l = 0.0);
        }
        return PressureSummary {
            normal_force,
            min_pressure: min_p,
            supported_cells: n,
            lift_off: !math::is_positive(normal_force) || min_p < 0.0,
        };
    };
    let supported = on_plate.iter().filter(|&&s| s).count();
    // Pressure coefficients p(ρ) = p0 + px ρx + py ρy.
    let (p0, px, py) = if supported == n {
        (k * field.alpha, k * field.beta_x, k * field.beta_y)
    } else {
        // Match force and both moments of the full field over the patch:
        // Σ_S p Aᵢ [1, ρx, ρy] = Σ_all (m/A) a_n(ρᵢ) Aᵢ [1, ρx, ρy].
        let mut s = [0.0; 6]; // S0, Sx, Sy, Sxx, Sxy, Syy over supported cells
        let mut t = [0.0; 3];
        for i in 0..n {
            let (x, y, a) = (rx[i], ry[i], cell_area[i]);
            let an = field.alpha + field.beta_x * x + field.beta_y * y;
            t[0] += k * an * a;
            t[1] += k * an * a * x;
            t[2] += k * an * a * y;
            if on_plate[i] {
                s[0] += a;
                s[1] += a * x;
                s[2] += a * y;
                s[3] += a * x * x;
                s[4] += a * x * y;
                s[5] += a * y * y;
            }
        }
        match solve3(
            [[s[0], s[1], s[2]], [s[1], s[3], s[4]], [s[2], s[4], s[5]]],
            t,
            1e-9,
        ) {
            Some(p) => (p[0], p[1], p[2]),
            None => {
                // Too few cells to carry the moments: the object tips.
                for l in limit.iter_mut() {
                    *l = 0.0;
                }
                return PressureSummary {
                    normal_force,
                    min_pressure: f64::NEG_INFINITY,
                    supported_cells: supported,
                    lift_off: true,
                };
            }
        }
    };
    let mut min_p = f64::INFINITY;
    for i in 0..n {
        if on_plate[i] {
            let p = p0 + px * rx[i] + py * ry[i];
            min_p = min_p.min(p);
            limit[i] = mu * p.max(0.0) * cell_area[i];
        } else {
            limit[i] = 0.0;
        }
    }
    if !math::is_positive(normal_force) {
        for l in limit.iter_mut() {
            *l = 0.0;
        }
    }
    PressureSummary {
        normal_force,
        min_pressure: min_p,
        supported_cells: supported,
        lift_off: !math::is_positive(normal_force) || min_p < 0.0,
    }
}

/// What [`no_tension_limits`] found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoTensionSummary {
    /// Total normal force N \[N\].
    pub normal_force: f64,
    /// Smallest pressure over the cells in contact \[Pa\] (0 where an edge
    /// has lifted; negative only when no non-negative field exists).
    pub min_pressure: f64,
    /// Number of cells carrying pressure.
    pub contact_cells: usize,
    /// Whether a non-negative linear field over a subset of the supported
    /// cells carries the force and both moments.
    pub matched: bool,
}

/// Fills `limit[i] = μ pᵢ Aᵢ` with the pressure of a rigid base on a
/// contact that cannot pull (no tension): the linear field over the cells in
/// contact that carries the same normal force and both moments as the full
/// field `(m/A) a_n` over all cells, where the cells in contact are found by
/// dropping, round after round, those where the field is negative (an edge
/// lifts and the base rocks on the rest; for a rectangle the classic
/// triangular pressure once the centre of pressure leaves the middle third).
/// While the field is non-negative everywhere this is the field of
/// [`friction_limits`]. When no such field exists (the centre of pressure
/// is outside the cells, or within half a cell of the edge) the last
/// field's positive part, scaled to carry the normal force, is used and
/// `matched` is false. `active` is scratch space, one flag per cell.
#[allow(clippy::too_many_arguments)]
pub fn no_tension_limits(
    field: NormalField,
    mass: f64,
    area: f64,
    mu: f64,
    rx: &[f64],
    ry: &[f64],
    cell_area: &[f64],
    on_plate: Option<&[bool]>,
    active: &mut [bool],
    limit: &mut [f64],
) -> NoTensionSummary {
    let n = rx
        .len()
        .min(ry.len())
        .min(cell_area.len())
        .min(limit.len())
        .min(active.len());
    let normal_force = mass * field.alpha;
    let k = mass / area;
    let mut t = [0.0; 3];
    for i in 0..n {
        let (x, y, a) = (rx[i], ry[i], cell_area[i]);
        let an = field.alpha + field.beta_x * x + field.beta_y * y;
        t[0] += k * an * a;
        t[1] += k * an * a * x;
        t[2] += k * an * a * y;
        active[i] = on_plate.is_none_or(|o| o[i]);
    }
    if !math::is_positive(normal_force) {
        limit[..n].iter_mut().for_each(|l| *l = 0.0);
        return NoTensionSummary {
            normal_force,
            min_pressure: f64::NEG_INFINITY,
            contact_cells: 0,
            matched: false,
        };
    }
    let mut coef = None;
    let mut matched = false;
    // Each round drops at least one cell, so n rounds always end it; a cap
    // keeps the worst case bounded (the active set settles in a few rounds).
    for _ in 0..64 {
        let mut s = [0.0; 6];
        for i in 0..n {
            if active[i] {
                let (x, y, a) = (rx[i], ry[i], cell_area[i]);
                s[0] += a;
                s[1] += a * x;
                s[2] += a * y;
                s[3] += a * x * x;
                s[4] += a * x * y;
                s[5] += a * y * y;
            }
        }
        let Some(p) = solve3(
            [[s[0], s[1], s[2]], [s[1], s[3], s[4]], [s[2], s[4], s[5]]],
            t,
            1e-9,
        ) else {
            break;
        };
        coef = Some(p);
        let mut dropped = false;
        for i in 0..n {
            if active[i] && p[0] + p[1] * rx[i] + p[2] * ry[i] < 0.0 {
                active[i] = false;
                dropped = true;
            }
        }
        if !dropped {
            matched = true;
            break;
        }
    }
    let mut min_p = f64::INFINITY;
    let mut carried = 0.0;
    let mut contact = 0;
    for i in 0..n {
        let p = match coef {
            Some(c) if active[i] => c[0] + c[1] * rx[i] + c[2] * ry[i],
            // No field at all (a single row of cells left): carry the force
            // evenly over what is still in contact.
            None if active[i] => normal_force / area,
            _ => 0.0,
        };
        if active[i] || matched {
            min_p = min_p.min(p);
        }
        let pos = p.max(0.0);
        if pos > 0.0 {
            contact += 1;
        }
        carried += pos * cell_area[i];
        limit[i] = pos;
    }
    let scale = if matched || !math::is_positive(carried) {
        1.0
    } else {
        normal_force / carried
    };
    for l in limit[..n].iter_mut() {
        *l *= mu * scale;
    }
    for i in 0..n {
        limit[i] *= cell_area[i];
    }
    NoTensionSummary {
        normal_force,
        min_pressure: if min_p.is_finite() { min_p } else { 0.0 },
        contact_cells: contact,
        matched,
    }
}

/// Solves a 3×3 system `a x = b` by Cramer's rule; None when (nearly)
/// singular: unless det a is finite and |det a| > `rel` · |a00 a11 a22|.
pub(crate) fn solve3(a: [[f64; 3]; 3], b: [f64; 3], rel: f64) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let scale = a[0][0] * a[1][1] * a[2][2];
    if !math::is_positive(d.abs() - rel * scale.abs()) || !d.is_finite() {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        *xk = det(m) / d;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::patch::{ContactPatch, PatchResolution};
    use crate::shape::Shape;
    use alloc::vec::Vec;

    #[test]
    fn overhang_field_carries_the_force_and_both_moments() {
        // The paper's disk with its centre 20 mm from an edge at ρx = +20 mm:
        // cells beyond it are off the plate. The fitted field must carry the
        // same normal force and moments as the full field (to rounding).
        let patch = ContactPatch::new(
            &Shape::disk(0.034).unwrap(),
            PatchResolution { cells_across: 24 },
        )
        .unwrap();
        let (m, area, mu) = (0.048, core::f64::consts::PI * 0.034 * 0.034, 0.6);
        let field = NormalField {
            alpha: 9.8,
            beta_x: 0.0,
            beta_y: 60.0,
        };
        let on: Vec<bool> = patch.x.iter().map(|&x| x <= 0.02).collect();
        let mut limit = alloc::vec![0.0; patch.len()];
        let s = friction_limits(
            field,
            m,
            area,
            mu,
            &patch.x,
            &patch.y,
            &patch.area,
            Some(&on),
            &mut limit,
        );
        assert!(!s.lift_off && s.supported_cells < patch.len());
        let (mut f, mut mx, mut my) = (0.0, 0.0, 0.0);
        let (mut f0, mut mx0, mut my0) = (0.0, 0.0, 0.0);
        for i in 0..patch.len() {
            let p = limit[i] / mu; // = p A on supported cells
            f += p;
            mx += p * patch.x[i];
            my += p * patch.y[i];
            let full = m / area * (field.alpha + field.beta_y * patch.y[i]) * patch.area[i];
            f0 += full;
            mx0 += full * patch.x[i];
            my0 += full * patch.y[i];
            if !on[i] {
                assert_eq!(limit[i], 0.0);
            }
        }
        assert!((f - f0).abs() < 1e-12 * f0, "force {f} vs {f0}");
        assert!(
            (mx - mx0).abs() < 1e-12 * f0 * 0.034,
            "moment x {mx} vs {mx0}"
        );
        assert!(
            (my - my0).abs() < 1e-12 * f0 * 0.034,
            "moment y {my} vs {my0}"
        );
    }
}
