//! The comparison table: a row's figures and tolerance, rendered as
//! markdown and CSV.

/// How a row's two figures must agree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// |rapier − core| ≤ fraction · |core|.
    Relative(f64),
    /// Same sign and |rapier − core| ≤ fraction · |core|.
    SameSignRelative(f64),
    /// |rapier − core| ≤ this, in the row's unit.
    Absolute(f64),
    /// Both figures ≤ this bound (e.g. a closed-loop error), in the row's unit.
    BothAtMost(f64),
    /// Shown for information only (a study of the representation).
    Info,
}

impl core::fmt::Display for Tolerance {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Tolerance::Relative(r) => write!(f, "±{:.0} %", r * 100.0),
            Tolerance::SameSignRelative(r) => write!(f, "same sign, ±{:.0} %", r * 100.0),
            Tolerance::Absolute(a) => write!(f, "±{a}"),
            Tolerance::BothAtMost(a) => write!(f, "both ≤ {a}"),
            Tolerance::Info => write!(f, "info"),
        }
    }
}

/// One line of the validation table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Scenario name.
    pub scenario: String,
    /// What is compared, with its unit.
    pub quantity: &'static str,
    /// The paper's closed form or reported figure, where there is one.
    pub paper: Option<f64>,
    /// plate-core's figure.
    pub core: f64,
    /// rapier's figure.
    pub rapier: f64,
    /// The agreement required.
    pub tolerance: Tolerance,
    /// Why that tolerance, and anything the reader must know.
    pub note: String,
    /// Set when the row is known to miss its tolerance for a documented
    /// reason (README validation section): the row is then reported but
    /// does not fail `validate`.
    pub known_gap: Option<&'static str>,
}

impl Row {
    /// rapier − plate-core.
    pub fn difference(&self) -> f64 {
        self.rapier - self.core
    }

    /// (rapier − plate-core) / |plate-core|, if plate-core's figure is not 0.
    pub fn relative_difference(&self) -> Option<f64> {
        (self.core != 0.0).then(|| self.difference() / self.core.abs())
    }

    /// Whether the row passes or misses only for its documented
    /// [`Row::known_gap`] (what `validate`'s exit status checks).
    pub fn acceptable(&self) -> bool {
        self.pass() || self.known_gap.is_some()
    }

    /// Whether the two figures agree within the tolerance (always true for
    /// [`Tolerance::Info`] rows).
    pub fn pass(&self) -> bool {
        let d = self.difference().abs();
        match self.tolerance {
            Tolerance::Relative(r) => d <= r * self.core.abs(),
            Tolerance::SameSignRelative(r) => {
                self.core.signum() == self.rapier.signum() && d <= r * self.core.abs()
            }
            Tolerance::Absolute(a) => d <= a,
            Tolerance::BothAtMost(a) => self.core <= a && self.rapier <= a,
            Tolerance::Info => true,
        }
    }
}

/// Renders rows as a markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| scenario | quantity | paper | plate-core | rapier | difference | tolerance | pass |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    // A `|` inside a cell would end it.
    let cell = |t: &str| t.replace('|', "\\|");
    for r in rows {
        // A relative difference means something only for rows compared
        // relatively (not for errors near zero or absolute bounds).
        let relative = match r.tolerance {
            Tolerance::Relative(_) | Tolerance::SameSignRelative(_) => true,
            Tolerance::Info => !r.quantity.starts_with('|'),
            Tolerance::Absolute(_) | Tolerance::BothAtMost(_) => false,
        };
        let rel = r
            .relative_difference()
            .filter(|_| relative)
            .map_or(String::new(), |d| format!(" ({:+.1} %)", 100.0 * d));
        s.push_str(&format!(
            "| {} | {} | {} | {:.4} | {:.4} | {:+.4}{} | {} | {} |\n",
            cell(&r.scenario),
            cell(r.quantity),
            r.paper.map_or("–".into(), |p| format!("{p:.3}")),
            r.core,
            r.rapier,
            r.difference(),
            rel,
            r.tolerance,
            if matches!(r.tolerance, Tolerance::Info) {
                "–"
            } else if r.pass() {
                "yes"
            } else if r.known_gap.is_some() {
                "**NO** (known gap)"
            } else {
                "**NO**"
            }
        ));
    }
    s
}

/// Renders rows as CSV (RFC 4180 quoting).
pub fn csv(rows: &[Row]) -> String {
    let q = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
    let mut s = String::from(
        "scenario,quantity,paper,plate_core,rapier,difference,tolerance,pass,known_gap,note\n",
    );
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            q(&r.scenario),
            q(r.quantity),
            r.paper.map_or(String::new(), |p| p.to_string()),
            r.core,
            r.rapier,
            r.difference(),
            q(&r.tolerance.to_string()),
            r.pass(),
            q(r.known_gap.unwrap_or("")),
            q(&r.note)
        ));
    }
    s
}
