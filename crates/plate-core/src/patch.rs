//! The contact patch: the object's footprint cut into cells.
//!
//! Each cell is a point (the centroid of its piece of the footprint) with a
//! weight (the piece's exact area), in the body frame about the centre of
//! mass. A disk is cut into rings of equal width and each ring into sectors
//! of about square shape; rectangles and polygons are cut by a square grid
//! clipped to the outline. Either way the cell areas add up to the exact
//! area and their first moments to zero, and the second moments converge to
//! the exact ones as the resolution grows (tested below).

use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::error::{PlateError, Result};
use crate::math;
use crate::shape::{Shape, area_centroid};

/// How finely the footprint is cut.
///
/// One number sets the scale, and the geometry sets the cell count from it:
/// the cells are square with side
/// `min(extent / n, width / (n / 2))`, n = `cells_across`, `extent` the
/// largest side of the shape's bounding box and `width` its smallest width
/// ([`Shape::min_width`]). So the longest extent gets at least n cells and
/// the shortest at least n / 2: a thin stick has rows of cells across its
/// width, which carry its second moment across the stick (I_x of eq. (6)
/// for a stick along x_m) and so its friction moment. For shapes no more
/// than twice as long as wide, such as the paper's disk, the first term
/// decides and the patch is the same as with n cells across the largest
/// extent alone. The total is capped at about `16 n²` cells (the cell side
/// grows to `√(area / 16 n²)` when needed, which only an object more than 64
/// times as long as wide reaches at any n). A disk is cut into n / 2 rings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PatchResolution {
    /// The resolution scale n: cells across the shape's largest extent, and
    /// at least n / 2 across its smallest width (a disk's diameter: n / 2
    /// rings). Range 2..=200; default 8 (50 cells for the paper's disk). The
    /// default is within 1 % of a 4× finer patch for the paper's rotation
    /// experiment, for disks and rectangles of aspect up to 40:1
    /// (`tests/physics_resolution.rs`; `cargo run --release -p plate-core
    /// --example resolution_study` prints the study).
    pub cells_across: u32,
}

/// Fewest cells across the smallest width, as a share of `cells_across`.
const WIDTH_SHARE: f64 = 0.5;
/// Fewest cells (about), in units of `cells_across²`.
const MIN_CELLS_PER_N2: f64 = 2.0;
/// Cap on the cell count (about), in units of `cells_across²`.
const MAX_CELLS_PER_N2: f64 = 16.0;

impl Default for PatchResolution {
    fn default() -> Self {
        Self { cells_across: 8 }
    }
}

impl PatchResolution {
    /// Validates the resolution.
    pub fn validate(&self) -> Result<()> {
        if (2..=200).contains(&self.cells_across) {
            Ok(())
        } else {
            Err(PlateError::OutOfRange {
                name: "patch resolution cells_across",
                value: self.cells_across as f64,
                expected: "an integer in 2..=200",
            })
        }
    }
}

/// The cells of a footprint, as parallel arrays (structure of arrays, so the
/// friction loops vectorise).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPatch {
    /// Body-frame x of each cell's centroid, about the centre of mass \[m\].
    pub x: Vec<f64>,
    /// Body-frame y of each cell's centroid \[m\].
    pub y: Vec<f64>,
    /// Area of each cell \[m²\].
    pub area: Vec<f64>,
}

impl ContactPatch {
    /// Cuts `shape` at `resolution`.
    pub fn new(shape: &Shape, resolution: PatchResolution) -> Result<Self> {
        resolution.validate()?;
        let mut patch = Self {
            x: Vec::new(),
            y: Vec::new(),
            area: Vec::new(),
        };
        match shape {
            Shape::Disk { radius } => patch.cut_disk(*radius, resolution.cells_across),
            _ => {
                let step = grid_step(shape, resolution.cells_across);
                patch.cut_polygon(&shape.outline(), step);
                patch.match_second_moments(shape.area_second_moments());
            }
        }
        Ok(patch)
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.area.len()
    }

    /// Whether the patch has no cells (never, for a valid shape).
    pub fn is_empty(&self) -> bool {
        self.area.is_empty()
    }

    fn push(&mut self, x: f64, y: f64, a: f64) {
        self.x.push(x);
        self.y.push(y);
        self.area.push(a);
    }

    fn cut_disk(&mut self, radius: f64, cells_across: u32) {
        let rings = (cells_across / 2).max(1);
        let dr = radius / rings as f64;
        for k in 0..rings {
            let r1 = k as f64 * dr;
            let r2 = (k + 1) as f64 * dr;
            // Sectors of about square shape; at least 3 so that no cell sits
            // on the centre (a cell at the centre of rotation is a kink of
            // the friction function).
            let n = (math::round(2.0 * PI * (k as f64 + 0.5)) as u32).max(3);
            let dphi = 2.0 * PI / n as f64;
            let area = 0.5 * (r2 * r2 - r1 * r1) * dphi;
            // The cell's point sits at the ring's RMS radius, so that the
            // ring's ∫r² dA is exact; with n ≥ 3 equally spaced angles
            // Σ sin²φ = Σ cos²φ = n/2 and Σ sin φ cos φ = 0, so the patch
            // reproduces I_z, I_x(θ) and I_xy(θ) of the disk exactly at any
            // resolution (moment-matching quadrature), and its first moment
            // vanishes by symmetry.
            let rc = math::sqrt(0.5 * (r2 * r2 + r1 * r1));
            // Stagger alternate rings by half a sector.
            let offset = if k % 2 == 0 { 0.5 * dphi } else { 0.0 };
            for j in 0..n {
                let phi = offset + j as f64 * dphi;
                let (s, c) = math::sin_cos(phi);
                self.push(rc * c, rc * s, area);
            }
        }
    }

    /// Moves the cell points by the linear map T = E^½ S^−½ (S the cells'
    /// second-moment matrix Σ Aᵢ ρᵢρᵢᵀ, E the shape's exact ∫ρρᵀ dA), so the
    /// patch reproduces I_x(θ), I_y(θ), I_xy(θ) and I_z exactly: a point
    /// quadrature otherwise drops each cell's own second moment, an error
    /// O((cell/width)²). The map is linear, so the first moment stays zero;
    /// it moves points by that same tiny relative amount. Skipped when the
    /// cells are (nearly) collinear (a stick one cell wide), where no linear
    /// map can help.
    fn match_second_moments(&mut self, exact: (f64, f64, f64)) {
        let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
        for i in 0..self.len() {
            let (x, y, a) = (self.x[i], self.y[i], self.area[i]);
            sxx += a * x * x;
            syy += a * y * y;
            sxy += a * x * y;
        }
        let s = [sxx, sxy, syy];
        let e = [exact.0, exact.2, exact.1];
        let det_s = sxx * syy - sxy * sxy;
        if !math::is_positive(det_s - 1e-12 * (sxx + syy) * (sxx + syy)) {
            return;
        }
        let (Some(s_half), Some(e_half)) = (sqrt_spd2(s), sqrt_spd2(e)) else {
            return;
        };
        let s_inv_half = inv_sym2(s_half);
        let t = mul_sym2(e_half, s_inv_half);
        for i in 0..self.len() {
            let (x, y) = (self.x[i], self.y[i]);
            self.x[i] = t[0][0] * x + t[0][1] * y;
            self.y[i] = t[1][0] * x + t[1][1] * y;
        }
    }

    /// Cuts the convex counter-clockwise outline `poly` by a square grid of
    /// side `step` centred on its bounding box.
    fn cut_polygon(&mut self, poly: &[[f64; 2]], step: f64) {
        let [xmin, xmax, ymin, ymax] = bounding_box(poly);
        let nx = (math::floor((xmax - xmin) / step - 1e-9) as usize) + 1;
        let ny = (math::floor((ymax - ymin) / step - 1e-9) as usize) + 1;
        // Centre the grid on the bounding box so symmetric shapes get
        // symmetric cells.
        let x0 = 0.5 * (xmin + xmax) - 0.5 * nx as f64 * step;
        let y0 = 0.5 * (ymin + ymax) - 0.5 * ny as f64 * step;
        let mut buf_a: Vec<[f64; 2]> = Vec::with_capacity(poly.len() + 8);
        let mut buf_b: Vec<[f64; 2]> = Vec::with_capacity(poly.len() + 8);
        for iy in 0..ny {
            for ix in 0..nx {
                let (ax, ay) = (x0 + ix as f64 * step, y0 + iy as f64 * step);
                let (bx, by) = (ax + step, ay + step);
                buf_a.clear();
                buf_a.extend_from_slice(&[[ax, ay], [bx, ay], [bx, by], [ax, by]]);
                clip_convex(&mut buf_a, &mut buf_b, poly);
                if buf_a.len() < 3 {
                    continue;
                }
                let (a, cx, cy) = area_centroid(&buf_a);
                if a > 1e-14 * step * step {
                    self.push(cx, cy, a);
                }
            }
        }
    }
}

/// The box \[x_min, x_max, y_min, y_max\] around `poly`.
fn bounding_box(poly: &[[f64; 2]]) -> [f64; 4] {
    let (mut xmin, mut xmax, mut ymin, mut ymax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for v in poly {
        xmin = xmin.min(v[0]);
        xmax = xmax.max(v[0]);
        ymin = ymin.min(v[1]);
        ymax = ymax.max(v[1]);
    }
    [xmin, xmax, ymin, ymax]
}

/// The grid's cell side for a rectangle or polygon (see [`PatchResolution`]):
/// n cells across the largest extent, at least n / 2 across the smallest
/// width, at most about 16 n² cells in all.
fn grid_step(shape: &Shape, cells_across: u32) -> f64 {
    let n = cells_across as f64;
    let [xmin, xmax, ymin, ymax] = bounding_box(&shape.outline());
    let mut step = (xmax - xmin).max(ymax - ymin) / n;
    let width_step = shape.min_width() / (WIDTH_SHARE * n);
    if width_step < step {
        step = width_step;
    }
    let fill_step = math::sqrt(shape.area() / (MIN_CELLS_PER_N2 * n * n));
    if fill_step < step {
        step = fill_step;
    }
    let cap_step = math::sqrt(shape.area() / (MAX_CELLS_PER_N2 * n * n));
    if cap_step > step {
        step = cap_step;
    }
    step
}

/// Square root of a symmetric positive definite 2×2 matrix [a, b; b, c]
/// given as [a, b, c]: (M + √det I) / √(tr M + 2√det).
fn sqrt_spd2(m: [f64; 3]) -> Option<[f64; 3]> {
    let det = m[0] * m[2] - m[1] * m[1];
    if !math::is_positive(det) {
        return None;
    }
    let sd = math::sqrt(det);
    let t = math::sqrt(m[0] + m[2] + 2.0 * sd);
    Some([(m[0] + sd) / t, m[1] / t, (m[2] + sd) / t])
}

/// Inverse of a symmetric 2×2 matrix [a, b, c] (non-singular by construction).
fn inv_sym2(m: [f64; 3]) -> [f64; 3] {
    let det = m[0] * m[2] - m[1] * m[1];
    [m[2] / det, -m[1] / det, m[0] / det]
}

/// Product of two symmetric 2×2 matrices, as a full matrix.
fn mul_sym2(a: [f64; 3], b: [f64; 3]) -> [[f64; 2]; 2] {
    [
        [a[0] * b[0] + a[1] * b[1], a[0] * b[1] + a[1] * b[2]],
        [a[1] * b[0] + a[2] * b[1], a[1] * b[1] + a[2] * b[2]],
    ]
}

/// Sutherland–Hodgman: clips `subject` (in place) by the convex
/// counter-clockwise polygon `clip`.
fn clip_convex(subject: &mut Vec<[f64; 2]>, scratch: &mut Vec<[f64; 2]>, clip: &[[f64; 2]]) {
    let n = clip.len();
    for i in 0..n {
        let a = clip[i];
        let b = clip[(i + 1) % n];
        let side = |p: [f64; 2]| (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
        scratch.clear();
        let m = subject.len();
        for j in 0..m {
            let p = subject[j];
            let q = subject[(j + 1) % m];
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                scratch.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                scratch.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            }
        }
        core::mem::swap(subject, scratch);
        if subject.len() < 3 {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::MassProperties;

    /// Relative errors of (area, first moment / (A r), I_z) of the patch.
    fn patch_errors(shape: &Shape, cells: u32) -> (f64, f64, f64, f64) {
        let p = ContactPatch::new(
            shape,
            PatchResolution {
                cells_across: cells,
            },
        )
        .unwrap();
        let mp = MassProperties::of(shape, 1.0);
        let a: f64 = p.area.iter().sum();
        let mx: f64 = (0..p.len()).map(|i| p.area[i] * p.x[i]).sum();
        let my: f64 = (0..p.len()).map(|i| p.area[i] * p.y[i]).sum();
        let jyy: f64 = (0..p.len())
            .map(|i| p.area[i] * p.y[i] * p.y[i])
            .sum::<f64>()
            / a;
        let jz: f64 = (0..p.len())
            .map(|i| p.area[i] * (p.x[i] * p.x[i] + p.y[i] * p.y[i]))
            .sum::<f64>()
            / a;
        let r = shape.bounding_radius();
        (
            (a - mp.area).abs() / mp.area,
            (mx.abs() + my.abs()) / (a * r),
            (jz - mp.i_z).abs() / mp.i_z,
            (jyy - mp.body_yy).abs() / mp.body_yy,
        )
    }

    #[test]
    fn patch_sums_match_the_exact_mass_properties_at_every_resolution() {
        let shapes = [
            Shape::disk(0.034).unwrap(),
            Shape::rectangle(0.06, 0.02).unwrap(),
            Shape::polygon(&[[0.0, 0.0], [0.05, 0.01], [0.03, 0.04], [-0.01, 0.03]]).unwrap(),
        ];
        for s in &shapes {
            for &n in &[4u32, 8, 16, 32, 64] {
                let (ea, em, eiz, eix) = patch_errors(s, n);
                // Areas are exact pieces and the second moments are matched
                // (disk: RMS ring radii; grids: the map T), so all are exact
                // up to rounding; the first moment vanishes.
                assert!(ea < 1e-12, "{s:?} n={n}: area error {ea}");
                assert!(em < 1e-12, "{s:?} n={n}: centroid error {em}");
                assert!(
                    eiz < 1e-12 && eix < 1e-12,
                    "{s:?} n={n}: I_z err {eiz}, I_x err {eix}"
                );
            }
        }
    }

    #[test]
    fn matched_grid_points_stay_inside_their_shape() {
        let verts = [[0.0, 0.0], [0.05, 0.01], [0.01, 0.04]];
        let tri = Shape::polygon(&verts).unwrap();
        let outline = tri.outline();
        let r = tri.bounding_radius();
        // Largest outward distance of p beyond the (convex, CCW) outline.
        let outside = |p: [f64; 2]| {
            (0..outline.len())
                .map(|i| {
                    let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
                    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                    let len = math::hypot(ex, ey);
                    // Outward normal of a CCW edge is (ey, -ex)/len.
                    ((p[0] - a[0]) * ey - (p[1] - a[1]) * ex) / len
                })
                .fold(f64::MIN, f64::max)
        };
        for n in [4, 12, 40] {
            let p = ContactPatch::new(&tri, PatchResolution { cells_across: n }).unwrap();
            // The map moves points by O((cell/size)^2) of the size: a sliver
            // at a vertex may poke out by that much, no more.
            let worst = (0..p.len())
                .map(|i| outside([p.x[i], p.y[i]]))
                .fold(f64::MIN, f64::max);
            assert!(
                worst < 0.01 * r,
                "n {n}: a cell point lies {worst} m outside"
            );
        }
    }

    #[test]
    fn disk_patch_second_moments_are_exact_at_every_resolution() {
        for n in [2, 4, 7, 12, 30] {
            let (_, _, eiz, eix) = patch_errors(&Shape::disk(0.034).unwrap(), n);
            // Exact up to rounding (moment-matching radii).
            assert!(eiz < 1e-12 && eix < 1e-12, "n {n}: I_z {eiz}, I_x {eix}");
        }
    }

    #[test]
    fn resolution_is_validated() {
        let d = Shape::disk(0.01).unwrap();
        assert!(ContactPatch::new(&d, PatchResolution { cells_across: 1 }).is_err());
        assert!(ContactPatch::new(&d, PatchResolution { cells_across: 201 }).is_err());
    }
}
