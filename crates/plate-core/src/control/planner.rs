//! The goal-set scheme of the paper's Fig. 9 as a small decision function.
//!
//! Step 1 rotates the object to θ_G, step 2 moves it to x_G, step 3 to y_G.
//! An axis counts as *completed* once its error is inside the tight "aim"
//! tolerance; a completed axis is only re-entered when its error grows past
//! the looser "re-enter" tolerance (a later step disturbed it; the rotation
//! in particular moves x and y). Re-entering an axis clears the completion of
//! every later axis, so the scheme then runs forward again from there.

use super::Axes;

/// A step of the Fig. 9 scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Step 1: θ → θ_G (rotation primitive, eq. 15).
    Rotate,
    /// Step 2: x → x_G (x-translation primitive, eq. 13).
    TranslateX,
    /// Step 3: y → y_G (y-translation primitive, eq. 14).
    TranslateY,
}

impl Step {
    /// The steps in the order of Fig. 9.
    pub const ORDER: [Step; 3] = [Step::Rotate, Step::TranslateX, Step::TranslateY];

    fn index(self) -> usize {
        match self {
            Step::Rotate => 0,
            Step::TranslateX => 1,
            Step::TranslateY => 2,
        }
    }
}

/// The planner's memory: which axes have been completed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Planner {
    completed: [bool; 3],
}

impl Planner {
    /// Forgets all completions (a new goal).
    pub fn reset(&mut self) {
        self.completed = [false; 3];
    }

    /// The next step for the errors `err` = \[θ, x, y\] (absolute values are
    /// taken), the driven `axes`, the tight tolerances `aim` and the loose
    /// `reenter` ones (both \[θ, x, y\]). None when every driven axis is
    /// completed.
    pub fn decide(
        &mut self,
        err: [f64; 3],
        axes: Axes,
        aim: [f64; 3],
        reenter: [f64; 3],
    ) -> Option<Step> {
        let driven = [axes.theta, axes.x, axes.y];
        for step in Step::ORDER {
            let i = step.index();
            if !driven[i] {
                continue;
            }
            let e = if err[i] < 0.0 { -err[i] } else { err[i] };
            let tol = if self.completed[i] {
                reenter[i]
            } else {
                aim[i]
            };
            if e > tol {
                self.completed[i] = false;
                for j in i + 1..3 {
                    self.completed[j] = false;
                }
                return Some(step);
            }
            self.completed[i] = true;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const AIM: [f64; 3] = [0.01, 0.0005, 0.0005];
    const RE: [f64; 3] = [0.04, 0.0015, 0.0015];

    #[test]
    fn runs_rotate_then_x_then_y() {
        let mut p = Planner::default();
        assert_eq!(
            p.decide([1.0, 0.04, 0.04], Axes::ALL, AIM, RE),
            Some(Step::Rotate)
        );
        // rotation done: x next, even though x is far
        assert_eq!(
            p.decide([0.005, 0.04, 0.04], Axes::ALL, AIM, RE),
            Some(Step::TranslateX)
        );
        // a small θ drift (inside re-enter) does not go back
        assert_eq!(
            p.decide([0.03, 0.0004, 0.04], Axes::ALL, AIM, RE),
            Some(Step::TranslateY)
        );
        assert_eq!(p.decide([0.03, 0.001, 0.0001], Axes::ALL, AIM, RE), None);
    }

    #[test]
    fn re_enters_an_earlier_step_when_pushed_out() {
        let mut p = Planner::default();
        assert_eq!(
            p.decide([0.0, 0.0, 0.02], Axes::ALL, AIM, RE),
            Some(Step::TranslateY)
        );
        // the y step pushed x past its re-enter tolerance: back to x
        assert_eq!(
            p.decide([0.0, 0.002, 0.01], Axes::ALL, AIM, RE),
            Some(Step::TranslateX)
        );
        // x has to reach the tight tolerance again before y resumes
        assert_eq!(
            p.decide([0.0, 0.001, 0.01], Axes::ALL, AIM, RE),
            Some(Step::TranslateX)
        );
        assert_eq!(
            p.decide([0.0, 0.0001, 0.01], Axes::ALL, AIM, RE),
            Some(Step::TranslateY)
        );
    }

    #[test]
    fn undriven_axes_are_ignored() {
        let mut p = Planner::default();
        assert_eq!(
            p.decide([3.0, 0.01, 0.03], Axes::X_ONLY, AIM, RE),
            Some(Step::TranslateX)
        );
        assert_eq!(p.decide([3.0, 0.0, 0.03], Axes::X_ONLY, AIM, RE), None);
    }
}
