//! Object shapes and their exact mass properties.
//!
//! A shape is described in its body frame Σ_B with the origin at its centroid
//! (the centre of mass of a uniform thin object, paper Assumption 2). The
//! second moments are exact closed forms; [`crate::patch`] discretises the
//! same shape and its sums converge to these values.

use alloc::vec::Vec;
use core::f64::consts::PI;

use crate::error::{PlateError, Result, finite, in_range, positive};
use crate::math;

/// Largest object size accepted \[m\]: the model is for objects on a hand-held plate.
const MAX_SIZE_M: f64 = 10.0;

/// A convex polygon, counter-clockwise, re-centred on its centroid.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<[f64; 2]>,
}

impl ConvexPolygon {
    /// Validates and builds a polygon from vertices in order (clockwise or
    /// counter-clockwise), in metres, in any frame: the result is shifted so
    /// that its centroid is the origin.
    ///
    /// Rejected: fewer than 3 vertices, non-finite coordinates, repeated
    /// vertices, collinear consecutive vertices, non-convex or
    /// self-intersecting outlines, and sizes above 10 m.
    pub fn new(vertices: &[[f64; 2]]) -> Result<Self> {
        let n = vertices.len();
        if n < 3 {
            return Err(PlateError::InvalidPolygon {
                index: 0,
                reason: "fewer than 3 vertices; a polygon needs at least 3",
            });
        }
        for (i, v) in vertices.iter().enumerate() {
            if !v[0].is_finite() || !v[1].is_finite() {
                return Err(PlateError::InvalidPolygon {
                    index: i,
                    reason: "coordinate is not finite; expected finite metres",
                });
            }
            if math::abs(v[0]) > MAX_SIZE_M || math::abs(v[1]) > MAX_SIZE_M {
                return Err(PlateError::InvalidPolygon {
                    index: i,
                    reason: "coordinate beyond 10 m; expected an object of at most 10 m",
                });
            }
        }
        let mut v: Vec<[f64; 2]> = vertices.to_vec();
        let signed_area2 = shoelace2(&v);
        if signed_area2 < 0.0 {
            v.reverse();
        }
        let scale = v
            .iter()
            .fold(0.0_f64, |m, p| m.max(math::abs(p[0])).max(math::abs(p[1])))
            .max(1e-300);
        // Every turn must be strictly left (convex, no collinear or repeated
        // points) and the turns must add up to one revolution (not a star).
        let mut turning = 0.0;
        for i in 0..n {
            let a = v[i];
            let b = v[(i + 1) % n];
            let c = v[(i + 2) % n];
            let e1 = [b[0] - a[0], b[1] - a[1]];
            let e2 = [c[0] - b[0], c[1] - b[1]];
            let l1 = math::hypot(e1[0], e1[1]);
            let l2 = math::hypot(e2[0], e2[1]);
            if l1 <= 1e-12 * scale {
                return Err(PlateError::InvalidPolygon {
                    index: (i + 1) % n,
                    reason: "repeats the previous vertex; expected distinct vertices",
                });
            }
            let cross = e1[0] * e2[1] - e1[1] * e2[0];
            if cross <= 1e-9 * l1 * l2 {
                return Err(PlateError::InvalidPolygon {
                    index: (i + 1) % n,
                    reason: "makes the outline non-convex or collinear; expected a strictly convex polygon",
                });
            }
            turning += math::atan2(cross, e1[0] * e2[0] + e1[1] * e2[1]);
        }
        if math::abs(turning - 2.0 * PI) > 1e-6 {
            return Err(PlateError::InvalidPolygon {
                index: 0,
                reason: "outline winds more than once (self-intersecting); expected a simple convex polygon",
            });
        }
        let (area, cx, cy) = area_centroid(&v);
        if area <= 1e-12 {
            return Err(PlateError::InvalidPolygon {
                index: 0,
                reason: "area below 1e-12 m^2; expected a polygon with a real area",
            });
        }
        for p in &mut v {
            p[0] -= cx;
            p[1] -= cy;
        }
        Ok(Self { vertices: v })
    }

    /// Vertices, counter-clockwise, about the centroid \[m\].
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices
    }

    /// Whether the body-frame point `p` is inside or on the boundary.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let n = self.vertices.len();
        (0..n).all(|i| {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
        })
    }
}

/// Twice the signed area (positive for counter-clockwise).
fn shoelace2(v: &[[f64; 2]]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|i| {
            let a = v[i];
            let b = v[(i + 1) % n];
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// Area and centroid of a counter-clockwise polygon.
pub(crate) fn area_centroid(v: &[[f64; 2]]) -> (f64, f64, f64) {
    let n = v.len();
    let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = v[i];
        let q = v[(i + 1) % n];
        let cr = p[0] * q[1] - q[0] * p[1];
        a2 += cr;
        cx += (p[0] + q[0]) * cr;
        cy += (p[1] + q[1]) * cr;
    }
    let area = 0.5 * a2;
    if area == 0.0 {
        return (0.0, 0.0, 0.0);
    }
    (area, cx / (3.0 * a2), cy / (3.0 * a2))
}

/// ∫x² dA, ∫y² dA, ∫xy dA of a counter-clockwise polygon about the origin.
fn polygon_second_moments(v: &[[f64; 2]]) -> (f64, f64, f64) {
    let n = v.len();
    let (mut ixx, mut iyy, mut ixy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (x0, y0) = (v[i][0], v[i][1]);
        let (x1, y1) = (v[(i + 1) % n][0], v[(i + 1) % n][1]);
        let cr = x0 * y1 - x1 * y0;
        ixx += (x0 * x0 + x0 * x1 + x1 * x1) * cr;
        iyy += (y0 * y0 + y0 * y1 + y1 * y1) * cr;
        ixy += (x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * cr;
    }
    (ixx / 12.0, iyy / 12.0, ixy / 24.0)
}

/// The outline of a thin uniform object, in its body frame about its centroid.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A disk of the given radius \[m\].
    Disk {
        /// Radius \[m\].
        radius: f64,
    },
    /// A rectangle, `length` along the body x axis and `width` along body y \[m\].
    Rectangle {
        /// Side along body x \[m\].
        length: f64,
        /// Side along body y \[m\].
        width: f64,
    },
    /// A convex polygon.
    Polygon(ConvexPolygon),
}

impl Shape {
    /// A disk; `radius` in (0, 10] m.
    pub fn disk(radius: f64) -> Result<Self> {
        positive(
            "disk radius [m]",
            radius,
            MAX_SIZE_M,
            "a radius in (0, 10] m",
        )?;
        Ok(Shape::Disk { radius })
    }

    /// A rectangle; both sides in (0, 10] m.
    pub fn rectangle(length: f64, width: f64) -> Result<Self> {
        positive(
            "rectangle length [m]",
            length,
            MAX_SIZE_M,
            "a side in (0, 10] m",
        )?;
        positive(
            "rectangle width [m]",
            width,
            MAX_SIZE_M,
            "a side in (0, 10] m",
        )?;
        Ok(Shape::Rectangle { length, width })
    }

    /// A convex polygon from its vertices \[m\] (see [`ConvexPolygon::new`]).
    pub fn polygon(vertices: &[[f64; 2]]) -> Result<Self> {
        Ok(Shape::Polygon(ConvexPolygon::new(vertices)?))
    }

    /// Area \[m²\].
    pub fn area(&self) -> f64 {
        match self {
            Shape::Disk { radius } => PI * radius * radius,
            Shape::Rectangle { length, width } => length * width,
            Shape::Polygon(p) => area_centroid(p.vertices()).0,
        }
    }

    /// (∫x² dA, ∫y² dA, ∫xy dA) over the shape in its body frame \[m⁴\].
    pub fn area_second_moments(&self) -> (f64, f64, f64) {
        match self {
            Shape::Disk { radius } => {
                let j = PI * (radius * radius * radius * radius) / 4.0;
                (j, j, 0.0)
            }
            Shape::Rectangle { length, width } => (
                width * (length * length * length) / 12.0,
                length * (width * width * width) / 12.0,
                0.0,
            ),
            Shape::Polygon(p) => polygon_second_moments(p.vertices()),
        }
    }

    /// Largest distance from the centroid to the outline \[m\].
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Disk { radius } => *radius,
            Shape::Rectangle { length, width } => 0.5 * math::hypot(*length, *width),
            Shape::Polygon(p) => p
                .vertices()
                .iter()
                .fold(0.0, |m: f64, v| m.max(math::hypot(v[0], v[1]))),
        }
    }

    /// Smallest width \[m\]: the least distance between two parallel lines
    /// that enclose the shape (a disk's diameter, a rectangle's shorter side,
    /// a convex polygon's least edge-to-vertex height).
    pub fn min_width(&self) -> f64 {
        match self {
            Shape::Disk { radius } => 2.0 * radius,
            Shape::Rectangle { length, width } => length.min(*width),
            Shape::Polygon(p) => {
                // For a convex polygon the narrowest strip has one side along
                // an edge, and its width is the farthest vertex from that edge.
                let v = p.vertices();
                let n = v.len();
                let mut best = f64::INFINITY;
                for i in 0..n {
                    let (a, b) = (v[i], v[(i + 1) % n]);
                    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                    let len = math::hypot(ex, ey);
                    let far = v.iter().fold(0.0_f64, |m, q| {
                        m.max(math::abs((q[0] - a[0]) * ey - (q[1] - a[1]) * ex) / len)
                    });
                    best = best.min(far);
                }
                best
            }
        }
    }

    /// Whether the body-frame point `p` \[m\] lies inside or on the outline.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Shape::Disk { radius } => p[0] * p[0] + p[1] * p[1] <= radius * radius,
            Shape::Rectangle { length, width } => {
                math::abs(p[0]) <= 0.5 * length && math::abs(p[1]) <= 0.5 * width
            }
            Shape::Polygon(poly) => poly.contains(p),
        }
    }

    /// Boundary points, counter-clockwise, in the body frame \[m\] (a disk is
    /// drawn with 64 points), for drawing; rectangles and polygons are also
    /// cut into patch cells along it.
    pub fn outline(&self) -> Vec<[f64; 2]> {
        match self {
            Shape::Disk { radius } => (0..64)
                .map(|k| {
                    let (s, c) = math::sin_cos(2.0 * PI * k as f64 / 64.0);
                    [radius * c, radius * s]
                })
                .collect(),
            Shape::Rectangle { length, width } => {
                let (a, b) = (0.5 * length, 0.5 * width);
                alloc::vec![[-a, -b], [a, -b], [a, b], [-a, b]]
            }
            Shape::Polygon(p) => p.vertices().to_vec(),
        }
    }
}

/// Exact mass properties of a uniform thin object at any heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass m_B \[kg\].
    pub mass: f64,
    /// Contact area A_B \[m²\].
    pub area: f64,
    /// Moment of inertia about the normal axis through the centre of mass, I_z \[kg m²\].
    pub i_z: f64,
    /// ∫x_b² dm in the body frame \[kg m²\].
    pub body_xx: f64,
    /// ∫y_b² dm in the body frame \[kg m²\].
    pub body_yy: f64,
    /// ∫x_b y_b dm in the body frame \[kg m²\].
    pub body_xy: f64,
}

impl MassProperties {
    /// Mass properties of `shape` with uniform mass `mass`.
    pub fn of(shape: &Shape, mass: f64) -> Self {
        let area = shape.area();
        let (ixx, iyy, ixy) = shape.area_second_moments();
        let rho = mass / area;
        Self {
            mass,
            area,
            i_z: rho * (ixx + iyy),
            body_xx: rho * ixx,
            body_yy: rho * iyy,
            body_xy: rho * ixy,
        }
    }

    /// The paper's I_x(θ) = ∫(y_r − y_B)² dm: second moment about the axis
    /// through the centre of mass parallel to x_m, at heading `theta` \[rad\]
    /// (paper, after eq. (6)) \[kg m²\].
    pub fn i_x(&self, theta: f64) -> f64 {
        self.heading_moments(theta)[0]
    }

    /// ∫(x_r − x_B)² dm at heading `theta`: second moment about the axis
    /// through the centre of mass parallel to y_m \[kg m²\].
    pub fn i_y(&self, theta: f64) -> f64 {
        self.heading_moments(theta)[1]
    }

    /// The product ∫(x_r − x_B)(y_r − y_B) dm at heading `theta` \[kg m²\].
    pub fn i_xy(&self, theta: f64) -> f64 {
        self.heading_moments(theta)[2]
    }

    /// \[I_x, I_y, I_xy\] at heading `theta` \[kg m²\] (one sine and cosine
    /// for the three).
    pub fn heading_moments(&self, theta: f64) -> [f64; 3] {
        let (s, c) = math::sin_cos(theta);
        self.heading_moments_sin_cos(s, c)
    }

    /// \[I_x, I_y, I_xy\] at the heading whose sine and cosine are `s`, `c`
    /// \[kg m²\].
    pub fn heading_moments_sin_cos(&self, s: f64, c: f64) -> [f64; 3] {
        [
            s * s * self.body_xx + 2.0 * s * c * self.body_xy + c * c * self.body_yy,
            c * c * self.body_xx - 2.0 * s * c * self.body_xy + s * s * self.body_yy,
            c * s * self.body_xx + (c * c - s * s) * self.body_xy - s * c * self.body_yy,
        ]
    }
}

/// Largest mass accepted \[kg\].
const MAX_MASS_KG: f64 = 1000.0;
/// Largest friction coefficient accepted.
const MAX_MU: f64 = 5.0;

/// A thin uniform object: its shape, mass and Coulomb friction coefficients
/// against the plate. The paper's Assumption 5 (static = kinetic) is the
/// default; [`ObjectParams::with_mu_static`] sets a larger static one.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectParams {
    /// Outline.
    pub shape: Shape,
    /// Mass \[kg\], in (0, 1000].
    pub mass: f64,
    /// Kinetic friction coefficient μ (μ_k) \[-\], in \[0, 5\]: the friction
    /// of sliding (eqs. (6), (8)).
    pub mu: f64,
    /// Static friction coefficient μ_s \[-\], in \[μ, 5\], or `None` for
    /// μ_s = μ (the default: the paper's model, bit for bit). It decides
    /// whether an object at rest on the plate starts to slide: the
    /// thresholds of eqs. (1) and (2) become |Ẍ| > μ_s g and |Θ| > atan μ_s.
    /// `None` follows `mu` when `mu` is changed.
    pub mu_static: Option<f64>,
    /// Height h of the centre of mass above the contact plane \[m\], in
    /// \[0, 10\] (default 0: the paper's thin object, Assumption 2). The
    /// in-plane force the contact applies at the plane then tilts the
    /// pressure (load transfer m·h·a), and the plate's rotation terms act at
    /// r_z = h. The footprint and the in-plane mass distribution are those of
    /// the shape.
    pub com_height: f64,
}

impl ObjectParams {
    /// Validates and builds the object, with static friction equal to
    /// kinetic (`mu_static = mu`).
    pub fn new(shape: Shape, mass: f64, mu: f64) -> Result<Self> {
        let p = Self {
            shape,
            mass,
            mu,
            mu_static: None,
            com_height: 0.0,
        };
        p.validate()?;
        Ok(p)
    }

    /// The same object with static friction coefficient `mu_static`, in
    /// \[μ, 5\] (a static coefficient below the kinetic one would let
    /// friction push a sliding object faster when it stops, so it is refused).
    pub fn with_mu_static(self, mu_static: f64) -> Result<Self> {
        let p = Self {
            mu_static: Some(mu_static),
            ..self
        };
        p.validate()?;
        Ok(p)
    }

    /// The same object with its centre of mass at height `com_height` \[m\]
    /// above the contact plane, in \[0, 10\].
    pub fn with_com_height(self, com_height: f64) -> Result<Self> {
        let p = Self { com_height, ..self };
        p.validate()?;
        Ok(p)
    }

    /// The static friction coefficient in force: `mu_static`, or `mu` when
    /// it is `None`.
    pub fn static_friction(&self) -> f64 {
        self.mu_static.unwrap_or(self.mu)
    }

    /// Checks every field (the fields are public, so a struct literal can
    /// bypass [`ObjectParams::new`]; [`crate::Model::new`] calls this).
    pub fn validate(&self) -> Result<()> {
        positive(
            "object mass [kg]",
            self.mass,
            MAX_MASS_KG,
            "a mass in (0, 1000] kg",
        )?;
        in_range(
            "friction coefficient mu [-]",
            self.mu,
            0.0,
            MAX_MU,
            "mu in [0, 5]",
        )?;
        if let Some(mu_static) = self.mu_static {
            in_range(
                "static friction coefficient mu_static [-]",
                mu_static,
                self.mu,
                MAX_MU,
                "mu_static in [mu, 5]: at least the kinetic coefficient mu",
            )?;
        }
        in_range(
            "centre-of-mass height com_height [m]",
            self.com_height,
            0.0,
            MAX_SIZE_M,
            "a height in [0, 10] m",
        )?;
        match &self.shape {
            Shape::Disk { radius } => {
                Shape::disk(*radius)?;
            }
            Shape::Rectangle { length, width } => {
                Shape::rectangle(*length, *width)?;
            }
            Shape::Polygon(p) => {
                finite("polygon area [m^2]", self.shape.area())?;
                ConvexPolygon::new(p.vertices())?;
            }
        }
        Ok(())
    }

    /// Exact mass properties.
    pub fn mass_properties(&self) -> MassProperties {
        MassProperties::of(&self.shape, self.mass)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn paper_disk_mass_properties_match_the_paper() {
        // Paper Sec. VI-A: m = 48 g, r = 34 mm, I_z = 28e3 kg mm^2, I_x = 14e3 kg mm^2
        // (the paper rounds to two digits, hence 2 %).
        let o = ObjectParams::new(Shape::disk(0.034).unwrap(), 0.048, 0.6).unwrap();
        let mp = o.mass_properties();
        assert!(close(mp.i_z * 1e9, 28e3, 0.02), "I_z = {}", mp.i_z * 1e9);
        for k in 0..8 {
            let th = k as f64 * 0.4;
            assert!(close(mp.i_x(th) * 1e9, 14e3, 0.02));
            assert!(mp.i_xy(th).abs() < 1e-18);
        }
    }

    #[test]
    fn polygon_square_equals_rectangle() {
        let sq = Shape::polygon(&[[1.0, 1.0], [1.3, 1.0], [1.3, 1.1], [1.0, 1.1]]).unwrap();
        let re = Shape::rectangle(0.3, 0.1).unwrap();
        let a = MassProperties::of(&sq, 2.0);
        let b = MassProperties::of(&re, 2.0);
        assert!(close(a.area, b.area, 1e-12));
        assert!(close(a.i_z, b.i_z, 1e-12));
        for k in 0..10 {
            let th = k as f64 * 0.37;
            assert!(close(a.i_x(th), b.i_x(th), 1e-10));
            assert!((a.i_xy(th) - b.i_xy(th)).abs() < 1e-12 * b.i_z);
        }
    }

    #[test]
    fn rotated_second_moments_keep_the_trace() {
        // I_x + I_y = I_z at every heading (perpendicular axis theorem).
        let tri = Shape::polygon(&[[0.0, 0.0], [0.05, 0.01], [0.01, 0.04]]).unwrap();
        let mp = MassProperties::of(&tri, 0.1);
        for k in 0..12 {
            let th = k as f64 * 0.5;
            assert!(close(mp.i_x(th) + mp.i_y(th), mp.i_z, 1e-12));
        }
    }

    #[test]
    fn bad_polygons_are_rejected_with_reasons() {
        let cases: [&[[f64; 2]]; 5] = [
            &[[0.0, 0.0], [1.0, 0.0]],
            &[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]],
            &[[0.0, 0.0], [1.0, 0.0], [0.2, 0.2], [0.0, 1.0]],
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            &[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]],
        ];
        for c in cases {
            assert!(matches!(
                Shape::polygon(c),
                Err(PlateError::InvalidPolygon { .. })
            ));
        }
        // A pentagram: every turn is left, but it winds twice.
        let star: alloc::vec::Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = 2.0 * PI * (2 * k) as f64 / 5.0;
                [math::cos(a), math::sin(a)]
            })
            .collect();
        assert!(Shape::polygon(&star).is_err());
    }

    #[test]
    fn bad_scalars_are_rejected() {
        assert!(Shape::disk(0.0).is_err());
        assert!(Shape::disk(f64::NAN).is_err());
        assert!(Shape::rectangle(0.1, -1.0).is_err());
        let d = Shape::disk(0.03).unwrap();
        assert!(ObjectParams::new(d.clone(), 0.0, 0.5).is_err());
        assert!(ObjectParams::new(d.clone(), 0.1, -0.1).is_err());
        assert!(ObjectParams::new(d.clone(), 0.1, f64::INFINITY).is_err());
        let o = ObjectParams::new(d, 0.1, 0.5).unwrap();
        assert_eq!((o.mu_static, o.static_friction()), (None, 0.5));
        assert!(o.clone().with_mu_static(0.49).is_err());
        assert!(o.clone().with_mu_static(f64::NAN).is_err());
        assert!(o.clone().with_mu_static(5.1).is_err());
        assert!(o.clone().with_com_height(-1e-3).is_err());
        assert!(o.clone().with_com_height(f64::NAN).is_err());
        assert_eq!(o.clone().with_com_height(0.01).unwrap().com_height, 0.01);
        assert_eq!(o.with_mu_static(0.7).unwrap().static_friction(), 0.7);
    }
}
