//! Statics over a pose range: the residual coupling torque, its worst value and where it occurs,
//! and the rope length range that the real springs must accommodate (MODEL.md, "Statics").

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

/// The static coupling torque and the rope over a pose grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseSweep {
    /// max |Γcoup| (N·m).
    pub worst_abs: f64,
    /// Signed Γcoup at the worst pose (N·m).
    pub worst_signed: f64,
    /// θm of the worst pose (rad).
    pub worst_theta_m: f64,
    /// RMS of Γcoup over the grid (N·m).
    pub rms: f64,
    /// Shortest and longest |AB| over the grid, deflection included (m).
    pub rope_min: f64,
    pub rope_max: f64,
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

    /// Worst and RMS residual plus the rope range over the grid.
    pub fn sweep_poses(&self, grid: &PoseGrid) -> Result<PoseSweep, NoConvergence> {
        let mut out = PoseSweep {
            worst_abs: -1.0,
            worst_signed: 0.0,
            worst_theta_m: grid.start,
            rms: 0.0,
            rope_min: f64::INFINITY,
            rope_max: f64::NEG_INFINITY,
        };
        let mut sum_sq = 0.0;
        let mut n = 0usize;
        self.for_each_static(grid, |s| {
            let g = s.gamma_coup;
            if g.abs() > out.worst_abs {
                out.worst_abs = g.abs();
                out.worst_signed = g;
                out.worst_theta_m = s.theta_m;
            }
            sum_sq += g * g;
            n += 1;
            let d = self.spring.length_ab(s.theta_a);
            out.rope_min = out.rope_min.min(d);
            out.rope_max = out.rope_max.max(d);
        })?;
        out.rms = (sum_sq / n as f64).sqrt();
        Ok(out)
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
