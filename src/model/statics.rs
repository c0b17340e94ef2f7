//! Statics over a pose range (MODEL.md, "Statics"): the pose grid and the warm-started sweep
//! of static equilibria that every residual-torque evaluation is built on.

use super::arm::Arm;
use super::loop_solve::{LoopState, NoConvergence};

/// Motor angles θm (rad) from `start` to `end` by `step`, the end always included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseGrid {
    pub start: f64,
    pub end: f64,
    pub step: f64,
}

impl PoseGrid {
    pub fn from_degrees(from_deg: f64, to_deg: f64, step_deg: f64) -> PoseGrid {
        PoseGrid {
            start: from_deg.to_radians(),
            end: to_deg.to_radians(),
            step: step_deg.to_radians(),
        }
    }

    /// Number of poses: the whole steps plus the end point when it falls between steps.
    pub fn len(&self) -> usize {
        let span = self.end - self.start;
        let whole = (span / self.step * (1.0 + 1e-12)).floor();
        let n = whole as usize + 1;
        if span - whole * self.step > 1e-9 * self.step {
            n + 1
        } else {
            n
        }
    }

    /// Never: a grid always holds its start.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The i-th pose (rad).
    #[inline]
    pub fn theta(&self, i: usize) -> f64 {
        (self.start + i as f64 * self.step).min(self.end)
    }

    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|i| self.theta(i))
    }

    /// The same range with a coarser step (at least `step`), for a search's inner loop.
    pub fn coarsened(&self, step: f64) -> PoseGrid {
        PoseGrid {
            step: self.step.max(step),
            ..*self
        }
    }
}

impl Arm {
    /// Solve the statics at every pose, warm-starting each from the previous deflection.
    /// Calls `visit` with each state; allocation-free.
    pub fn for_each_static(
        &self,
        grid: &PoseGrid,
        mut visit: impl FnMut(&LoopState),
    ) -> Result<(), NoConvergence> {
        let mut offset: Option<(f64, f64)> = None;
        for theta_m in grid.iter() {
            let guess = offset.map(|(dt, da)| (theta_m + dt, theta_m + da));
            let s = self.solve_static(theta_m, guess)?;
            offset = Some((s.theta_t - theta_m, s.theta_a - theta_m));
            visit(&s);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_includes_both_ends() {
        let g = PoseGrid::from_degrees(90.0, 270.0, 1.0);
        assert_eq!(g.len(), 181);
        assert!((g.theta(180) - 270f64.to_radians()).abs() < 1e-12);
        let g = PoseGrid::from_degrees(90.0, 100.0, 3.0);
        assert_eq!(g.len(), 5); // 90 93 96 99 100
        assert!((g.theta(4) - 100f64.to_radians()).abs() < 1e-12);
        let g = PoseGrid::from_degrees(180.0, 180.0, 1.0);
        assert_eq!(g.len(), 1);
    }
}
