//! Foxglove well-known messages: the frame transforms and the 3D scene.
//!
//! Frames: `world` (fixed), `plate` (Σm: translated by X along x and rolled
//! by Θ about x relative to `world`), `object` and `object_observed` (child
//! frames of `plate` at (x, y, 0) rotated by θ about z).

use foxglove::messages::{
    Color, CubePrimitive, FrameTransform, FrameTransforms, LinePrimitive, Point3, Pose, Quaternion,
    SceneEntity, SceneUpdate, Timestamp, TriangleListPrimitive, Vector3, line_primitive,
};

use crate::error::LogError;

/// Frame id of the fixed world frame.
pub const FRAME_WORLD: &str = "world";
/// Frame id of the plate frame Σm.
pub const FRAME_PLATE: &str = "plate";
/// Frame id of the object (true pose if known, else observed).
pub const FRAME_OBJECT: &str = "object";
/// Frame id of the last vision sample of the object.
pub const FRAME_OBJECT_OBSERVED: &str = "object_observed";
/// Thickness of the drawn plate \[m\].
pub const PLATE_THICKNESS: f64 = 0.003;

/// An object pose in Σm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ObjectPose {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// θ \[rad\], counter-clockwise about z_m.
    pub theta: f64,
}

/// What the scene draws.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// Plate extent in Σm: x_min, x_max, y_min, y_max \[m\].
    pub plate: [f64; 4],
    /// The object's outline in its body frame about its centroid \[m\], convex,
    /// at least 3 points (e.g. `Shape::outline()` of plate-core).
    pub outline: Vec<[f64; 2]>,
    /// The goal pose, drawn as an outline in the plate frame.
    pub goal: ObjectPose,
    /// The object's drawn thickness \[m\], in \[0, 10\]: 0 draws the thin
    /// object of the paper (a flat outline on the plate); above 0 a prism
    /// of that height on the outline. For an object whose centre of mass is
    /// `com_height` above the plate, [`SceneSpec::height_for_com`] gives the
    /// height of the uniform prism with that centre of mass, 2 · com_height.
    pub height: f64,
}

impl SceneSpec {
    /// The drawn height of an object with its centre of mass `com_height`
    /// \[m\] above the plate: a uniform prism has its centre of mass at half
    /// its height, so 2 · com_height.
    pub fn height_for_com(com_height: f64) -> f64 {
        2.0 * com_height
    }

    /// Checks that the scene can be drawn: finite numbers, a non-empty
    /// plate, an outline of at least 3 points and a height in \[0, 10\] m.
    pub fn validate(&self) -> Result<(), LogError> {
        let [x0, x1, y0, y1] = self.plate;
        let finite = self.plate.iter().all(|v| v.is_finite())
            && self.outline.iter().flatten().all(|v| v.is_finite())
            && [self.goal.x, self.goal.y, self.goal.theta]
                .iter()
                .all(|v| v.is_finite());
        if !finite {
            return Err(LogError::BadScene("non-finite number".into()));
        }
        if x1 <= x0 || y1 <= y0 {
            return Err(LogError::BadScene(format!(
                "plate extent x {x0}..{x1}, y {y0}..{y1} m is empty; need x_min < x_max and y_min < y_max"
            )));
        }
        if !(self.height.is_finite() && (0.0..=10.0).contains(&self.height)) {
            return Err(LogError::BadScene(format!(
                "object height {} m is not allowed; need a height in [0, 10] m (0: a thin object)",
                self.height
            )));
        }
        if self.outline.len() < 3 {
            return Err(LogError::BadScene(format!(
                "object outline has {} points; need at least 3",
                self.outline.len()
            )));
        }
        Ok(())
    }
}

/// A Foxglove timestamp from nanoseconds.
pub fn stamp(t_ns: u64) -> Timestamp {
    let sec = u32::try_from(t_ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (t_ns % 1_000_000_000) as u32)
}

/// Unit quaternion of a rotation by `angle` about x.
fn quat_x(angle: f64) -> Quaternion {
    let (s, c) = (angle / 2.0).sin_cos();
    Quaternion {
        x: s,
        y: 0.0,
        z: 0.0,
        w: c,
    }
}

/// Unit quaternion of a rotation by `angle` about z.
fn quat_z(angle: f64) -> Quaternion {
    let (s, c) = (angle / 2.0).sin_cos();
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}

fn v3(x: f64, y: f64, z: f64) -> Vector3 {
    Vector3 { x, y, z }
}

fn pose(x: f64, y: f64, z: f64, q: Quaternion) -> Pose {
    Pose {
        position: Some(v3(x, y, z)),
        orientation: Some(q),
    }
}

fn object_tf(t: Timestamp, child: &str, p: ObjectPose) -> FrameTransform {
    FrameTransform {
        timestamp: Some(t),
        parent_frame_id: FRAME_PLATE.into(),
        child_frame_id: child.into(),
        translation: Some(v3(p.x, p.y, 0.0)),
        rotation: Some(quat_z(p.theta)),
    }
}

/// The `/tf` message: world → plate, plate → object, plate → object_observed.
pub fn transforms(
    t_ns: u64,
    plate: (f64, f64),
    object: Option<ObjectPose>,
    observed: Option<ObjectPose>,
) -> FrameTransforms {
    let t = stamp(t_ns);
    let mut transforms = vec![FrameTransform {
        timestamp: Some(t),
        parent_frame_id: FRAME_WORLD.into(),
        child_frame_id: FRAME_PLATE.into(),
        translation: Some(v3(plate.0, 0.0, 0.0)),
        rotation: Some(quat_x(plate.1)),
    }];
    if let Some(p) = object {
        transforms.push(object_tf(t, FRAME_OBJECT, p));
    }
    if let Some(p) = observed {
        transforms.push(object_tf(t, FRAME_OBJECT_OBSERVED, p));
    }
    FrameTransforms { transforms }
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

/// The point at `q` (x, y) and height `z`.
fn point(q: [f64; 2], z: f64) -> Point3 {
    Point3 {
        x: q[0],
        y: q[1],
        z,
    }
}

fn outline_loop(outline: &[[f64; 2]], z: f64, c: Color, thickness: f64) -> LinePrimitive {
    LinePrimitive {
        r#type: line_primitive::Type::LineLoop as i32,
        pose: Some(pose(0.0, 0.0, 0.0, quat_z(0.0))),
        thickness,
        scale_invariant: true,
        points: outline.iter().map(|&p| point(p, z)).collect(),
        color: Some(c),
        colors: vec![],
        indices: vec![],
    }
}

fn entity(t: Timestamp, frame: &str, id: &str) -> SceneEntity {
    SceneEntity {
        timestamp: Some(t),
        frame_id: frame.into(),
        id: id.into(),
        lifetime: None,
        frame_locked: true,
        ..Default::default()
    }
}

/// The `/scene` message: the plate box, the object (filled outline plus a
/// heading line, so a disk's rotation is visible; with a height, a prism:
/// top face, side walls and both outlines, the heading line on top) and the
/// goal outline.
pub fn scene_update(t_ns: u64, s: &SceneSpec) -> SceneUpdate {
    let t = stamp(t_ns);
    let [x0, x1, y0, y1] = s.plate;
    let mut plate = entity(t, FRAME_PLATE, "plate");
    plate.cubes.push(CubePrimitive {
        pose: Some(pose(
            0.5 * (x0 + x1),
            0.5 * (y0 + y1),
            -0.5 * PLATE_THICKNESS,
            quat_z(0.0),
        )),
        size: Some(v3(x1 - x0, y1 - y0, PLATE_THICKNESS)),
        color: Some(color(0.75, 0.75, 0.78, 1.0)),
    });

    let z = 0.0005;
    // the top face of the object: just above the plate for a thin one, at
    // its height for a prism (its outline and heading line drawn there)
    let top = if s.height > 0.0 { s.height } else { z };
    let mut object = entity(t, FRAME_OBJECT, "object");
    // A fan from the centroid (the frame origin) fills a convex outline.
    let n = s.outline.len();
    let per_edge = if s.height > 0.0 { 9 } else { 3 };
    let mut points = Vec::with_capacity(per_edge * n);
    for i in 0..n {
        let a = s.outline[i];
        let b = s.outline[(i + 1) % n];
        points.extend([point([0.0, 0.0], top), point(a, top), point(b, top)]);
        if s.height > 0.0 {
            // the side wall of this edge: two triangles from the plate up
            points.extend([point(a, 0.0), point(b, 0.0), point(b, top)]);
            points.extend([point(a, 0.0), point(b, top), point(a, top)]);
        }
    }
    object.triangles.push(TriangleListPrimitive {
        pose: Some(pose(0.0, 0.0, 0.0, quat_z(0.0))),
        points,
        color: Some(color(0.95, 0.55, 0.1, 0.9)),
        colors: vec![],
        indices: vec![],
    });
    object.lines.push(outline_loop(
        &s.outline,
        top + z,
        color(0.3, 0.15, 0.0, 1.0),
        2.0,
    ));
    if s.height > 0.0 {
        object
            .lines
            .push(outline_loop(&s.outline, z, color(0.3, 0.15, 0.0, 1.0), 2.0));
    }
    let reach = s
        .outline
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(0.0_f64, f64::max);
    object.lines.push(LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: Some(pose(0.0, 0.0, 0.0, quat_z(0.0))),
        thickness: 3.0,
        scale_invariant: true,
        points: vec![
            point([0.0, 0.0], top + 2.0 * z),
            point([reach, 0.0], top + 2.0 * z),
        ],
        color: Some(color(0.1, 0.1, 0.1, 1.0)),
        colors: vec![],
        indices: vec![],
    });

    let mut goal = entity(t, FRAME_PLATE, "goal");
    let (sn, cs) = s.goal.theta.sin_cos();
    let moved: Vec<[f64; 2]> = s
        .outline
        .iter()
        .map(|p| {
            [
                s.goal.x + cs * p[0] - sn * p[1],
                s.goal.y + sn * p[0] + cs * p[1],
            ]
        })
        .collect();
    goal.lines
        .push(outline_loop(&moved, z, color(0.1, 0.6, 0.2, 1.0), 2.0));
    goal.lines.push(LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: Some(pose(0.0, 0.0, 0.0, quat_z(0.0))),
        thickness: 2.0,
        scale_invariant: true,
        points: vec![
            point([s.goal.x, s.goal.y], z),
            point([s.goal.x + reach * cs, s.goal.y + reach * sn], z),
        ],
        color: Some(color(0.1, 0.6, 0.2, 1.0)),
        colors: vec![],
        indices: vec![],
    });
    SceneUpdate {
        deletions: vec![],
        entities: vec![plate, object, goal],
    }
}
