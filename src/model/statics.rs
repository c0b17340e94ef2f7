//! Statics over a pose range (MODEL.md, "Statics"): the pose grid and the warm-started sweep
//! of static equilibria that every residual-torque evaluation is built on.

use super::arm::Arm;
use super::loop_solve::{LoopState, NoConvergence};
use crate::platform::PoseGrid;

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

    /// [`Arm::for_each_static`] on poses [θm, sin θm, cos θm] (`PoseGrid::sin_cos_table`);
    /// `visit` also gets the pose.
    pub fn for_each_static_on(
        &self,
        poses: &[[f64; 3]],
        mut visit: impl FnMut(&LoopState, &[f64; 3]),
    ) -> Result<(), NoConvergence> {
        self.for_each_static_until(poses, |s, pose| {
            visit(s, pose);
            false
        })
        .map(|_| ())
    }

    /// [`Arm::for_each_static_on`] until `visit` returns true: whether it did (the poses after
    /// it are not solved).
    pub fn for_each_static_until(
        &self,
        poses: &[[f64; 3]],
        mut visit: impl FnMut(&LoopState, &[f64; 3]) -> bool,
    ) -> Result<bool, NoConvergence> {
        let mut offset: Option<(f64, f64)> = None;
        for pose in poses {
            let theta_m = pose[0];
            let guess = offset.map(|(dt, da)| (theta_m + dt, theta_m + da));
            let s = self.solve_static_at(*pose, guess)?;
            offset = Some((s.theta_t - theta_m, s.theta_a - theta_m));
            if visit(&s, pose) {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// [`Arm::for_each_static_until`] with a sharper warm start: each pose's deflection
    /// extrapolated (Lagrange, quadratic) from the last three poses', and Newton stopped after
    /// its first step when four times the largest convergence constant this sweep measured
    /// says the error left is a hundred times below `NEWTON_TOL` ([`Arm::solve_static_from`]).
    /// The states agree with [`Arm::for_each_static_until`]'s to about `NEWTON_TOL`·1e-2 rad,
    /// not bit for bit.
    pub fn for_each_static_predicted(
        &self,
        poses: &[[f64; 3]],
        mut visit: impl FnMut(&LoopState, &[f64; 3]) -> bool,
    ) -> Result<bool, NoConvergence> {
        // The last three poses' (θm, θt − θm, θa − θm), most recent first.
        let mut last = [(0.0, 0.0, 0.0); 3];
        let mut c_max: f64 = 0.0;
        for (seen, pose) in poses.iter().enumerate() {
            let theta_m = pose[0];
            let offset = match seen {
                0 => None,
                1 => Some((last[0].1, last[0].2)),
                2 => {
                    let [(t1, a1, b1), (t2, a2, b2), _] = last;
                    let w = (theta_m - t2) / (t1 - t2);
                    Some((a2 + w * (a1 - a2), b2 + w * (b1 - b2)))
                }
                _ => {
                    let [(t1, a1, b1), (t2, a2, b2), (t3, a3, b3)] = last;
                    let l1 = (theta_m - t2) * (theta_m - t3) / ((t1 - t2) * (t1 - t3));
                    let l2 = (theta_m - t1) * (theta_m - t3) / ((t2 - t1) * (t2 - t3));
                    let l3 = (theta_m - t1) * (theta_m - t2) / ((t3 - t1) * (t3 - t2));
                    Some((l1 * a1 + l2 * a2 + l3 * a3, l1 * b1 + l2 * b2 + l3 * b3))
                }
            };
            let guess = offset.map(|(dt, da)| (theta_m + dt, theta_m + da));
            let (s, c) = self.solve_static_from(*pose, guess, 4.0 * c_max)?;
            if let Some(c) = c {
                c_max = c_max.max(c);
            }
            last = [
                (theta_m, s.theta_t - theta_m, s.theta_a - theta_m),
                last[0],
                last[1],
            ];
            if visit(&s, pose) {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Spring;

    #[test]
    fn predicted_statics_agree_with_the_warm_started_sweep() {
        // The paper's link (MODEL.md, Table 1), soft enough to deflect by degrees.
        let link = crate::platform::paper_platform().link;
        for (step, e, k) in [(5.0, 0.0, 597.8), (1.0, 0.02, 700.0), (7.0, -0.01, 300.0)] {
            let poses = PoseGrid::from_degrees(90.0, 270.0, step).sin_cos_table();
            let spring = Spring {
                stiffness: k,
                l1: 0.25,
                l_s: 0.297,
                anchor_x: 0.0,
                second: None,
                pre_extension: e,
            };
            let arm = Arm::new(&link, 9.81, 2.13, spring);
            let mut plain = Vec::new();
            arm.for_each_static_on(&poses, |s, _| plain.push(*s))
                .unwrap();
            let mut predicted = Vec::new();
            let stopped = arm
                .for_each_static_predicted(&poses, |s, _| {
                    predicted.push(*s);
                    false
                })
                .unwrap();
            assert!(!stopped);
            assert_eq!(plain.len(), predicted.len());
            for (a, b) in plain.iter().zip(&predicted) {
                // Both within Newton's tolerance of the same equilibrium.
                assert!((a.theta_t - b.theta_t).abs() < 1e-12, "{step} {a:?} {b:?}");
                assert!((a.theta_a - b.theta_a).abs() < 1e-12, "{step} {a:?} {b:?}");
                assert!((a.gamma_coup - b.gamma_coup).abs() < 1e-10, "{step}");
            }
            // The link does deflect: the comparison is not of rigid poses.
            assert!(plain.iter().any(|s| (s.theta_t - s.theta_m).abs() > 0.01));
        }
    }
}
