//! What can stop a friction fit, with what would be needed instead.

use crate::error::PlateError;

/// Which end of a confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The lower end (smaller μ).
    Lower,
    /// The upper end (larger μ).
    Upper,
}

impl Side {
    /// `"lower"` or `"upper"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Side::Lower => "lower",
            Side::Upper => "upper",
        }
    }
}

/// Why [`super::fit_friction`] refused the data or its parameters.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FitError {
    /// A model or option value is not allowed (the core's own message).
    #[error("{0}")]
    Param(#[from] PlateError),
    /// The data's arrays are inconsistent.
    #[error("fit data: {reason} (at index {index})")]
    InvalidData {
        /// What is wrong and what is expected.
        reason: &'static str,
        /// The first offending entry (plate step or frame).
        index: usize,
    },
    /// Too few observed poses to estimate anything.
    #[error(
        "the data cannot tell mu: it has {frames} observed poses and the fit needs at least {needed} (a log of a run with vision frames)"
    )]
    TooFewFrames {
        /// Observed poses given.
        frames: usize,
        /// The minimum.
        needed: usize,
    },
    /// The replay never slides, at any μ of the search range.
    #[error(
        "the data cannot tell mu: the replayed object never slides on the plate, even with mu = {mu_min} (the smallest mu searched), so the poses do not depend on mu; fit a log in which the plate makes the object slip (an x-slide, a tilt beyond the friction angle, the rotation experiment)"
    )]
    NoSliding {
        /// The smallest μ searched.
        mu_min: f64,
    },
    /// The replay slides, but no μ of the range explains the poses
    /// measurably better than any other.
    #[error(
        "the data cannot tell mu: over mu in [{mu_min}, {mu_max}] the log-likelihood of the poses changes by only {spread:.3} < {threshold:.3} (the slides are too small against the sensor noise); fit a longer log or one with larger slides"
    )]
    Flat {
        /// The smallest μ searched.
        mu_min: f64,
        /// The largest μ searched.
        mu_max: f64,
        /// max − min of the log-likelihood over the search grid.
        spread: f64,
        /// The likelihood-ratio threshold of the confidence level.
        threshold: f64,
    },
    /// The best μ is found but one end of its confidence interval lies
    /// beyond the search range: the data bound μ on one side only.
    #[error(
        "the data cannot tell mu: the best fit is mu = {mu:.4}, but the {} end of its confidence interval lies beyond the search range (mu = {bound}): the poses hardly change as mu goes that way (e.g. the object sticks throughout for any larger mu); fit a log with stronger slides", side.as_str()
    )]
    Unbounded {
        /// The best fit.
        mu: f64,
        /// Which end is missing.
        side: Side,
        /// The search range's end on that side.
        bound: f64,
    },
}
