//! The paper's side of Table I: the nine patterns of Fig. 6, the paper's
//! rows, and the 15 pairs of active DOFs.

use crate::motion::Dof;
use plate_core::error::{PlateError, Result};

/// The nine patterns of two ADOFs of the paper's Fig. 6 (a)–(i).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Pattern {
    /// (a) two horizontal translations: (X, Y).
    A,
    /// (b) a horizontal and the vertical translation: (X, Z), (Y, Z).
    B,
    /// (c) a horizontal translation and the rotation about the same axis:
    /// (X, Θ_X), (Y, Θ_Y) (the pizza / hyper plate arrangement).
    C,
    /// (d) a horizontal translation and the rotation about the other
    /// horizontal axis: (X, Θ_Y), (Y, Θ_X).
    D,
    /// (e) a horizontal translation and the rotation about the vertical:
    /// (X, Θ_Z), (Y, Θ_Z).
    E,
    /// (f) the vertical translation and a horizontal rotation: (Z, Θ_X),
    /// (Z, Θ_Y).
    F,
    /// (g) the vertical translation and rotation: (Z, Θ_Z).
    G,
    /// (h) the two horizontal rotations: (Θ_X, Θ_Y).
    H,
    /// (i) a horizontal rotation and the rotation about the vertical:
    /// (Θ_X, Θ_Z), (Θ_Y, Θ_Z).
    I,
}

/// The paper's Table I row of a pattern: whether it can produce f_X, f_Y
/// and n_Z ("Three DOFs") and two decoupled object DOFs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PaperRow {
    /// "Three DOFs" column.
    pub three_dofs: bool,
    /// "Two decoupled DOFs" column.
    pub two_decoupled: bool,
}

impl Pattern {
    /// All nine, (a) to (i).
    pub const ALL: [Pattern; 9] = [
        Pattern::A,
        Pattern::B,
        Pattern::C,
        Pattern::D,
        Pattern::E,
        Pattern::F,
        Pattern::G,
        Pattern::H,
        Pattern::I,
    ];

    /// The pattern of the pair (a, b) (either order); errors when a == b.
    pub fn of(a: Dof, b: Dof) -> Result<Pattern> {
        use Dof::*;
        if a == b {
            return Err(PlateError::OutOfRange {
                name: "ADOF pair (the same DOF twice), DOF index",
                value: a.index() as f64,
                expected: "two different DOFs",
            });
        }
        let (a, b) = if a.index() < b.index() {
            (a, b)
        } else {
            (b, a)
        };
        Ok(match (a, b) {
            (X, Y) => Pattern::A,
            (X | Y, Z) => Pattern::B,
            (X, ThetaX) | (Y, ThetaY) => Pattern::C,
            (X, ThetaY) | (Y, ThetaX) => Pattern::D,
            (X | Y, ThetaZ) => Pattern::E,
            (Z, ThetaX | ThetaY) => Pattern::F,
            (Z, ThetaZ) => Pattern::G,
            (ThetaX, ThetaY) => Pattern::H,
            (ThetaX | ThetaY, ThetaZ) => Pattern::I,
            // Sorted distinct pairs are all matched above; kept total.
            _ => {
                return Err(PlateError::OutOfRange {
                    name: "ADOF pair, DOF index",
                    value: a.index() as f64,
                    expected: "two different DOFs",
                });
            }
        })
    }

    /// "(a)" … "(i)".
    pub fn label(self) -> &'static str {
        match self {
            Pattern::A => "(a)",
            Pattern::B => "(b)",
            Pattern::C => "(c)",
            Pattern::D => "(d)",
            Pattern::E => "(e)",
            Pattern::F => "(f)",
            Pattern::G => "(g)",
            Pattern::H => "(h)",
            Pattern::I => "(i)",
        }
    }

    /// The paper's Table I: (c)–(f), (h), (i) have three DOFs; (c) and (h)
    /// two decoupled DOFs.
    pub fn paper(self) -> PaperRow {
        let three_dofs = matches!(
            self,
            Pattern::C | Pattern::D | Pattern::E | Pattern::F | Pattern::H | Pattern::I
        );
        let two_decoupled = matches!(self, Pattern::C | Pattern::H);
        PaperRow {
            three_dofs,
            two_decoupled,
        }
    }
}

/// The 15 unordered pairs of distinct DOFs, in Table I's order.
pub fn all_pairs() -> [[Dof; 2]; 15] {
    use Dof::*;
    [
        [X, Y],
        [X, Z],
        [Y, Z],
        [X, ThetaX],
        [Y, ThetaY],
        [X, ThetaY],
        [Y, ThetaX],
        [X, ThetaZ],
        [Y, ThetaZ],
        [Z, ThetaX],
        [Z, ThetaY],
        [Z, ThetaZ],
        [ThetaX, ThetaY],
        [ThetaX, ThetaZ],
        [ThetaY, ThetaZ],
    ]
}
