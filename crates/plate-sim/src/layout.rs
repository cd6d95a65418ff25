//! Where the object's contact balls go: one ball per equal-area cell of the
//! object's footprint, so that each ball carries the load of its cell and the
//! contact solver's normal impulses sample the pressure field.
//!
//! - disk: a sunflower (Vogel) spiral, ball k at radius R √((k + ½)/N),
//!   angle k·137.5°: every ball stands for the same area πR²/N;
//! - rectangle: an n_l × n_w grid of equal cells, n_l/n_w ≈ length/width;
//! - convex polygon: the centres of a square grid of cell area ≈ A/N that
//!   fall inside the polygon, shifted so that their centroid is the shape's.

use plate_core::Shape;

use crate::error::SimError;

/// Default number of contact balls (about 150 balls converge the rotation
/// rate of rapier's ball compound; the validation table shows 50 and 300
/// too).
pub const DEFAULT_BALLS: usize = 150;
/// Default ball radius \[m\].
pub const DEFAULT_BALL_RADIUS: f64 = 7.5e-4;

/// The contact points of an object, in its body frame about its centre of
/// mass \[m\], and the radius of the ball at each.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactLayout {
    /// Ball centres' (x, y) in the body frame \[m\]; the balls' lowest points
    /// lie on the contact plane.
    pub points: Vec<[f64; 2]>,
    /// Ball radius \[m\].
    pub ball_radius: f64,
}

/// Most balls accepted (rapier's cost grows linearly with them).
pub const MAX_BALLS: usize = 5000;

impl ContactLayout {
    /// Checks the layout.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no points, more than
    /// [`MAX_BALLS`], a non-finite point, or a radius outside (0, 5 mm].
    pub fn validate(&self) -> Result<(), SimError> {
        let n = self.points.len();
        if n == 0 || n > MAX_BALLS {
            return Err(SimError::InvalidParameter {
                name: "layout.points",
                value: n as f64,
                allowed: "1..=5000 contact points",
            });
        }
        if !(self.ball_radius > 0.0 && self.ball_radius <= 5e-3) {
            return Err(SimError::InvalidParameter {
                name: "layout.ball_radius",
                value: self.ball_radius,
                allowed: "0 < radius <= 5 mm",
            });
        }
        for p in &self.points {
            for v in p {
                if !v.is_finite() || v.abs() > 10.0 {
                    return Err(SimError::InvalidParameter {
                        name: "layout.points",
                        value: *v,
                        allowed: "finite coordinates within 10 m",
                    });
                }
            }
        }
        Ok(())
    }

    /// About `n` balls of radius `ball_radius` on the footprint of `shape`
    /// (exactly `n` for a disk; the nearest grid for a rectangle; the grid
    /// cells inside a polygon).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for `n` outside 1..=[`MAX_BALLS`] or a
    /// bad radius.
    pub fn for_shape(shape: &Shape, n: usize, ball_radius: f64) -> Result<Self, SimError> {
        if n == 0 || n > MAX_BALLS {
            return Err(SimError::InvalidParameter {
                name: "balls",
                value: n as f64,
                allowed: "1..=5000",
            });
        }
        let points = match shape {
            Shape::Disk { radius } => sunflower(*radius, n),
            Shape::Rectangle { length, width } => grid(*length, *width, n),
            other => polygon_grid(other, n),
        };
        let layout = ContactLayout {
            points,
            ball_radius,
        };
        layout.validate()?;
        Ok(layout)
    }
}

fn sunflower(radius: f64, n: usize) -> Vec<[f64; 2]> {
    let golden = core::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let r = radius * ((k as f64 + 0.5) / n as f64).sqrt();
            let a = golden * k as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

fn grid(length: f64, width: f64, n: usize) -> Vec<[f64; 2]> {
    let nw = ((n as f64 * width / length).sqrt().round() as usize).max(1);
    let nl = ((n as f64 / nw as f64).round() as usize).max(1);
    let mut pts = Vec::with_capacity(nl * nw);
    for i in 0..nl {
        for j in 0..nw {
            pts.push([
                length * ((i as f64 + 0.5) / nl as f64 - 0.5),
                width * ((j as f64 + 0.5) / nw as f64 - 0.5),
            ]);
        }
    }
    pts
}

fn polygon_grid(shape: &Shape, n: usize) -> Vec<[f64; 2]> {
    let cell = (shape.area() / n as f64).sqrt();
    let outline = shape.outline();
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for p in &outline {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let nx = ((hi[0] - lo[0]) / cell).ceil() as usize;
    let ny = ((hi[1] - lo[1]) / cell).ceil() as usize;
    // Centre the grid on the bounding box so that symmetric shapes get
    // symmetric layouts.
    let x0 = 0.5 * (lo[0] + hi[0]) - 0.5 * cell * (nx as f64 - 1.0);
    let y0 = 0.5 * (lo[1] + hi[1]) - 0.5 * cell * (ny as f64 - 1.0);
    let mut pts = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            let p = [x0 + cell * i as f64, y0 + cell * j as f64];
            if shape.contains(p) {
                pts.push(p);
            }
        }
    }
    if pts.is_empty() {
        pts.push([0.0, 0.0]);
    }
    // The clipped grid's staircase moves its centroid off the shape's by up
    // to a fraction of a cell: shift it back, so that the balls' load
    // centre is the centre of mass (the shift is below half a cell).
    let n = pts.len() as f64;
    let cx = pts.iter().map(|p| p[0]).sum::<f64>() / n;
    let cy = pts.iter().map(|p| p[1]).sum::<f64>() / n;
    for p in &mut pts {
        p[0] -= cx;
        p[1] -= cy;
    }
    pts
}

/// Second moments of the shape's area about its centroid, per unit area, in
/// its body frame: (∫x² dA, ∫y² dA, ∫xy dA) / A \[m²\]. Computed here from the
/// closed forms (disk R²/4, rectangle L²/12 and W²/12, polygon by the
/// triangle-fan formulas over its outline), independently of plate-core.
pub fn second_moments(shape: &Shape) -> [f64; 3] {
    match shape {
        Shape::Disk { radius } => [radius * radius / 4.0, radius * radius / 4.0, 0.0],
        Shape::Rectangle { length, width } => [length * length / 12.0, width * width / 12.0, 0.0],
        other => polygon_moments(&other.outline()),
    }
}

fn polygon_moments(v: &[[f64; 2]]) -> [f64; 3] {
    // Standard polygon area moments about the origin, then shifted to the
    // centroid (the outline is already about it; the shift removes round-off).
    let (mut a2, mut cx, mut cy, mut ixx, mut iyy, mut ixy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..v.len() {
        let [x0, y0] = v[i];
        let [x1, y1] = v[(i + 1) % v.len()];
        let c = x0 * y1 - x1 * y0;
        a2 += c;
        cx += (x0 + x1) * c;
        cy += (y0 + y1) * c;
        ixx += (x0 * x0 + x0 * x1 + x1 * x1) * c;
        iyy += (y0 * y0 + y0 * y1 + y1 * y1) * c;
        ixy += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c;
    }
    let a = a2 / 2.0;
    let (cx, cy) = (cx / (6.0 * a), cy / (6.0 * a));
    [
        ixx / (12.0 * a) - cx * cx,
        iyy / (12.0 * a) - cy * cy,
        ixy / (24.0 * a) - cx * cy,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moments(points: &[[f64; 2]]) -> [f64; 3] {
        let n = points.len() as f64;
        let mut m = [0.0; 3];
        for p in points {
            m[0] += p[0] * p[0] / n;
            m[1] += p[1] * p[1] / n;
            m[2] += p[0] * p[1] / n;
        }
        m
    }

    #[test]
    fn layouts_have_the_shapes_centroid_and_second_moments() {
        // The ball layout is what carries the pressure: its second moments
        // must match the lamina's (which set I_x in eq. 6) at 150 balls, to
        // 2 % of I_x + I_y for the disk's spiral and the rectangle's exact
        // grid, 6 % for a polygon's clipped grid (its staircase boundary),
        // and its centroid must sit at the centre of mass (within 1 % of
        // the size), or gravity alone would make a moment.
        let shapes = [
            (Shape::disk(0.034).unwrap(), 0.02),
            (Shape::rectangle(0.06, 0.03).unwrap(), 0.02),
            (
                Shape::polygon(&[[0.0, 0.0], [0.05, 0.0], [0.0, 0.04]]).unwrap(),
                0.06,
            ),
        ];
        for (s, tol) in &shapes {
            let l = ContactLayout::for_shape(s, 150, DEFAULT_BALL_RADIUS).unwrap();
            let exact = second_moments(s);
            let got = moments(&l.points);
            let scale = exact[0] + exact[1];
            for d in 0..3 {
                assert!(
                    (got[d] - exact[d]).abs() < tol * scale,
                    "{s:?} moment {d}: layout {} vs exact {}",
                    got[d],
                    exact[d]
                );
            }
            let n = l.points.len() as f64;
            let c: [f64; 2] = [
                l.points.iter().map(|p| p[0]).sum::<f64>() / n,
                l.points.iter().map(|p| p[1]).sum::<f64>() / n,
            ];
            assert!(
                c[0].hypot(c[1]) < 0.01 * s.bounding_radius(),
                "{s:?} centroid {c:?}"
            );
        }
    }

    #[test]
    fn polygon_moments_match_rectangle_closed_form() {
        let r = [[-0.03, -0.01], [0.03, -0.01], [0.03, 0.01], [-0.03, 0.01]];
        let m = polygon_moments(&r);
        assert!((m[0] - 0.06f64.powi(2) / 12.0).abs() < 1e-15);
        assert!((m[1] - 0.02f64.powi(2) / 12.0).abs() < 1e-15);
        assert!(m[2].abs() < 1e-15);
    }

    #[test]
    fn bad_counts_are_rejected() {
        let d = Shape::disk(0.03).unwrap();
        assert!(ContactLayout::for_shape(&d, 0, 1e-3).is_err());
        assert!(ContactLayout::for_shape(&d, 10_000, 1e-3).is_err());
        assert!(ContactLayout::for_shape(&d, 10, 0.0).is_err());
        assert!(ContactLayout::for_shape(&d, 10, f64::NAN).is_err());
    }
}
