//! The computed Table I against the paper's.
//!
//! The standard sweep (2 484 runs of the paper's disk, about 10 s in release)
//! is computed once and shared. It agrees with the paper's Table I on seven
//! of the nine patterns. On (d) (X, Θ_Y)/(Y, Θ_X) and (f) (Z, Θ_X)/(Z, Θ_Y)
//! the model finds no n_Z and no cross force at all, to round-off: every
//! non-contact force then lies in the plane spanned by the tilt direction and
//! the normal, and depends on position only along the tilt direction, so the
//! problem is mirror-symmetric about the line through the centre of mass
//! along that direction; a mirror-symmetric object (the disk) can then neither
//! turn nor drift across. The paper's u_XYn for a single tilt DOF needs an
//! object WITHOUT that symmetry, which the last test shows with a rectangle
//! at 30°.
//!
//! Run: `cargo test --workspace --release --test adof_table -- --nocapture`.

use std::sync::OnceLock;

use plate_adof::{Dof, PairEvidence, Pattern, PlateMount, SweepConfig, TableI};
use plate_core::{ModelParams, ObjectParams, Shape};

fn table() -> &'static TableI {
    static T: OnceLock<TableI> = OnceLock::new();
    T.get_or_init(|| {
        let p = ModelParams::paper_disk();
        let t = TableI::compute(
            &p,
            &PlateMount::at_centre(&p.plate),
            &SweepConfig::standard(),
        )
        .expect("the standard sweep is valid");
        println!("{}", t.to_markdown());
        t
    })
}

fn row(a: Dof, b: Dof) -> &'static PairEvidence {
    table().row(a, b).expect("all 15 pairs are computed")
}

const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn table_i_agrees_with_the_paper_except_patterns_d_and_f() {
    let t = table();
    assert_eq!(t.rows.len(), 15);
    for p in t.patterns() {
        // Both members of a pattern behave alike under the 90° turn.
        assert!(
            p.consistent,
            "pattern {} members disagree",
            p.pattern.label()
        );
        match p.pattern {
            Pattern::D | Pattern::F => {
                assert!(p.paper.three_dofs && !p.three_dofs, "{}", p.pattern.label());
                assert_eq!(p.two_decoupled, p.paper.two_decoupled);
            }
            _ => assert!(
                p.agrees(),
                "pattern {} disagrees with Table I",
                p.pattern.label()
            ),
        }
    }
    // The six patterns of the paper minus (d) and (f): (c), (e), (h), (i).
    let three: Vec<Pattern> = t
        .patterns()
        .iter()
        .filter(|p| p.three_dofs)
        .map(|p| p.pattern)
        .collect();
    assert_eq!(three, vec![Pattern::C, Pattern::E, Pattern::H, Pattern::I]);
    let two: Vec<Pattern> = t
        .patterns()
        .iter()
        .filter(|p| p.two_decoupled)
        .map(|p| p.pattern)
        .collect();
    assert_eq!(two, vec![Pattern::C, Pattern::H]);
}

#[test]
fn d_and_f_make_no_moment_and_no_cross_force_by_symmetry() {
    // Exactly zero up to round-off (1e-12 m/s, 1e-12 rad/s: twelve orders
    // below the 1 mm/s threshold), while the slope-wise DOF moves fast.
    for (a, b, along, across) in [
        (Dof::X, Dof::ThetaY, 0, 1),
        (Dof::Y, Dof::ThetaX, 1, 0),
        (Dof::Z, Dof::ThetaY, 0, 1),
        (Dof::Z, Dof::ThetaX, 1, 0),
    ] {
        let r = row(a, b);
        for i in [across, 2] {
            assert!(
                r.velocity_min[i].abs() < 1e-12 && r.velocity_max[i].abs() < 1e-12,
                "{:?}: {:?} {:?}",
                r.pair,
                r.velocity_min,
                r.velocity_max
            );
        }
        assert!(
            r.velocity_max[along] > 0.01 && r.velocity_min[along] < -0.01,
            "{:?}",
            r.pair
        );
        assert!(r.decoupled[along]);
    }
}

#[test]
fn a_single_tilt_makes_no_moment_on_the_disk_against_fig_5c() {
    // Fig. 5(c) credits one tilt DOF with the coupled u_XYn; the model finds
    // the slope-wise force only (decoupled), no moment, no cross force
    // (round-off: < 1e-12), while Θ_Z alone (Fig. 5(d)) turns the object
    // both ways but never pushes it towards its axis (best inward rate
    // 0 ± 1e-4 mm/s against > 10 mm/s outwards).
    let t = table();
    let single = |d: Dof| t.singles.iter().find(|s| s.dof == d).unwrap();
    for (d, along, across) in [(Dof::ThetaX, 1, 0), (Dof::ThetaY, 0, 1)] {
        let s = single(d);
        assert!(s.generates[along] && s.decoupled[along], "{d:?}");
        for i in [across, 2] {
            assert!(
                s.velocity_min[i].abs() < 1e-12 && s.velocity_max[i].abs() < 1e-12,
                "{d:?}"
            );
        }
    }
    let z = single(Dof::ThetaZ);
    assert!(z.generates[2]);
    assert!(
        z.radial_velocity[0] > -1e-7 && z.radial_velocity[1] > 0.01,
        "{:?}",
        z.radial_velocity
    );
}

#[test]
fn c_and_h_drive_x_and_y_decoupled_and_turn_both_ways() {
    for (a, b) in [
        (Dof::X, Dof::ThetaX),
        (Dof::Y, Dof::ThetaY),
        (Dof::ThetaX, Dof::ThetaY),
    ] {
        let r = row(a, b);
        // Decoupled to round-off: the x- and y-motions of these plates leave
        // the other DOFs exactly at rest (coupling < 1e-9).
        for i in 0..2 {
            assert!(
                r.coupling[i][0] < 1e-9 && r.coupling[i][1] < 1e-9,
                "{:?}",
                r.pair
            );
        }
        // Rotation both ways at > 10 deg/s (the paper measures 27 deg/s),
        // and it is coupled (the paper: "always coupled").
        assert!(
            r.velocity_max[2] > 10.0 * DEG && r.velocity_min[2] < -10.0 * DEG,
            "{:?}",
            r.pair
        );
        assert!(!r.decoupled[2]);
        assert!(r.three_dofs && r.two_decoupled);
    }
}

#[test]
fn theta_z_pushes_only_away_from_its_axis_unless_another_dof_helps() {
    // (g): Z and Θ_Z turn the object both ways and push it round the axis
    // both ways (the Euler force −Θ̈_Z ẑ × r is reversible), but never
    // towards the axis (0.1 mm/s tolerance: the best inward rate found is
    // zero to 1e-5 mm/s), while they push outwards at > 10 mm/s.
    let g = row(Dof::Z, Dof::ThetaZ);
    assert!(g.generates.iter().all(|&x| x));
    assert!(
        g.radial_velocity[0] > -1e-4 && g.radial_velocity[1] > 0.01,
        "{:?}",
        g.radial_velocity
    );
    assert!(!g.three_dofs);
    // (e), (i): the other DOF supplies the push towards the axis (the
    // paper's argument), at several mm/s, five times the threshold.
    for (a, b) in [
        (Dof::X, Dof::ThetaZ),
        (Dof::Y, Dof::ThetaZ),
        (Dof::ThetaX, Dof::ThetaZ),
        (Dof::ThetaY, Dof::ThetaZ),
    ] {
        let r = row(a, b);
        assert!(
            r.radial_velocity[0] < -5e-3,
            "{:?}: {:?}",
            r.pair,
            r.radial_velocity
        );
        assert!(r.three_dofs && !r.two_decoupled);
    }
}

#[test]
fn an_object_without_the_mirror_symmetry_turns_on_a_single_tilt_dof() {
    // A 60 mm × 30 mm rectangle at 30°: its I_xy ≠ 0 makes the friction of
    // a slide along x under the x-slope of Θ̈_Y a moment (the paper's u_XYn
    // of Fig. 5(c)); the same sweep of (X, Θ_Y) now turns it both ways at
    // > 5 deg/s. Aligned with the axes (0°) it is symmetric and does not turn.
    let obj = ObjectParams::new(Shape::rectangle(0.06, 0.03).unwrap(), 0.048, 0.6).unwrap();
    let p = ModelParams::with_object(obj);
    let mount = PlateMount::at_centre(&p.plate);
    let mut cfg = SweepConfig::standard();
    cfg.frequencies_hz = vec![2.0, 5.0];
    cfg.start[2] = 30.0 * DEG;
    let skew = TableI::compute_pairs(&p, &mount, &cfg, &[[Dof::X, Dof::ThetaY]]).unwrap();
    let r = &skew.rows[0];
    assert!(
        r.velocity_max[2] > 5.0 * DEG && r.velocity_min[2] < -5.0 * DEG,
        "{:?} {:?}",
        r.velocity_min,
        r.velocity_max
    );
    assert!(r.generates[2]);
    cfg.start[2] = 0.0;
    let aligned = TableI::compute_pairs(&p, &mount, &cfg, &[[Dof::X, Dof::ThetaY]]).unwrap();
    let r = &aligned.rows[0];
    assert!(r.velocity_max[2].abs() < 1e-12 && r.velocity_min[2].abs() < 1e-12);
}
