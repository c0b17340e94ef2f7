//! The implicit algebraic loop of MODEL.md: (2), (A), (B), (7) and (5) coupled through θa.
//!
//! Two entry points share it: the dynamic loop at a state (θm, θt given, θa unknown) and the
//! static equilibrium (θ̈t = 0, θt and θa unknown). Both are Newton iterations on fixed-size
//! nalgebra types, allocation-free.

use nalgebra::{Matrix2, Vector2};

use super::angle::offset_sin_cos;
use super::arm::Arm;

/// Newton stops when the step is below this (rad).
pub(crate) const NEWTON_TOL: f64 = 1e-12;
const MAX_ITERATIONS: usize = 40;

/// The loop did not converge (extreme inputs); carries the pose for the report.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("the implicit loop did not converge at θm = {:.3}°", theta_m.to_degrees())]
pub struct NoConvergence {
    /// θm (rad).
    pub theta_m: f64,
}

/// Has Newton converged to [`NEWTON_TOL`] after a step of `size` that followed one of
/// `previous`? Either the step itself is below the tolerance, or convergence is visibly
/// quadratic (e_{k+1} ≈ C e_k², C estimated from the last two steps) and the error left after
/// this step, C·size², is a hundred times below it.
#[inline]
fn converged(size: f64, previous: f64) -> bool {
    if size < NEWTON_TOL {
        return true;
    }
    if !previous.is_finite() {
        return false;
    }
    let c = size / (previous * previous);
    size < 1e-3 * previous && c * size * size < 1e-2 * NEWTON_TOL
}

/// Everything the loop determines at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopState {
    /// θm (rad).
    pub theta_m: f64,
    /// θt (rad).
    pub theta_t: f64,
    /// θa (rad).
    pub theta_a: f64,
    /// F_eff (N).
    pub f_eff: f64,
    /// θ̈t (rad/s²).
    pub tip_acc: f64,
    /// Γcoup, eq (A) (N·m).
    pub gamma_coup: f64,
    /// Γa, eq (B) (N·m).
    pub gamma_a: f64,
}

impl Arm {
    /// Residual of (7) given θa, with θ̈t, Γcoup, Γa from (2), (A), (B); also returns its
    /// derivative in θa and the intermediate quantities.
    #[inline]
    /// `pose` is (θm, sin θm, cos θm).
    fn loop_residual(
        &self,
        pose: (f64, f64, f64),
        theta_t: f64,
        cos_t: f64,
        theta_a: f64,
        damping_torque: f64,
    ) -> (f64, f64, LoopState) {
        let (theta_m, sin_m, cos_m) = pose;
        let (s_a, c_a) = offset_sin_cos(sin_m, cos_m, theta_a - theta_m);
        let (f, df) = self.spring.effective_force_sc(sin_m, cos_m, s_a, c_a);
        let torque = self.gamma2 * cos_t + self.c_f * f + self.k_b * (theta_t - theta_m);
        // (2) with (Z1); undamped, the sum is left exactly as it was.
        let torque = if damping_torque != 0.0 {
            torque + damping_torque
        } else {
            torque
        };
        let acc = -torque / self.gamma1;
        let d_acc = -self.c_f * df / self.gamma1;
        let gc = self.a_in * acc + self.a_g * cos_t - self.a_f * f;
        let ga = self.b_in * acc + self.b_g * cos_t;
        let r = theta_a - theta_m + self.c7 * (ga + 2.0 * gc);
        let dr = 1.0 + self.c7 * ((self.b_in + 2.0 * self.a_in) * d_acc - 2.0 * self.a_f * df);
        let state = LoopState {
            theta_m,
            theta_t,
            theta_a,
            f_eff: f,
            tip_acc: acc,
            gamma_coup: gc,
            gamma_a: ga,
        };
        (r, dr, state)
    }

    /// Solve the loop at a dynamic state: θm and θt given, θa found by Newton from `theta_a0`.
    pub fn solve_loop(
        &self,
        theta_m: f64,
        theta_t: f64,
        theta_a0: f64,
    ) -> Result<LoopState, NoConvergence> {
        self.solve_loop_moving(theta_m, theta_t, 0.0, theta_a0)
    }

    /// [`Arm::solve_loop`] with the deflection's rate θ̇t − θ̇m, which the damping of (Z1)
    /// acts against.
    pub fn solve_loop_moving(
        &self,
        theta_m: f64,
        theta_t: f64,
        deflection_rate: f64,
        theta_a0: f64,
    ) -> Result<LoopState, NoConvergence> {
        let tau = if self.damping != 0.0 {
            self.damping * deflection_rate
        } else {
            0.0
        };
        let cos_t = theta_t.cos();
        let (sin_m, cos_m) = theta_m.sin_cos();
        let pose = (theta_m, sin_m, cos_m);
        let mut theta_a = theta_a0;
        let mut previous_step = f64::INFINITY;
        for _ in 0..MAX_ITERATIONS {
            let (r, dr, _) = self.loop_residual(pose, theta_t, cos_t, theta_a, tau);
            let step = r / dr;
            if !step.is_finite() {
                break;
            }
            theta_a -= step;
            if converged(step.abs(), previous_step) {
                // Evaluate at the converged θa so that every output is consistent with it.
                let state = self.loop_residual(pose, theta_t, cos_t, theta_a, tau).2;
                if state.tip_acc.is_finite() && state.gamma_coup.is_finite() {
                    return Ok(state);
                }
                break;
            }
            previous_step = step.abs();
        }
        Err(NoConvergence { theta_m })
    }

    /// Static equilibrium at θm (θ̈t = 0): Newton in (θt, θa) on (2) and (7).
    ///
    /// `guess` is (θt, θa); `None` starts from the rigid pose θt = θa = θm.
    pub fn solve_static(
        &self,
        theta_m: f64,
        guess: Option<(f64, f64)>,
    ) -> Result<LoopState, NoConvergence> {
        let (sin_m, cos_m) = theta_m.sin_cos();
        self.solve_static_at([theta_m, sin_m, cos_m], guess)
    }

    /// [`Arm::solve_static`] at the pose [θm, sin θm, cos θm].
    pub fn solve_static_at(
        &self,
        pose: [f64; 3],
        guess: Option<(f64, f64)>,
    ) -> Result<LoopState, NoConvergence> {
        self.solve_static_from(pose, guess, 0.0).map(|(s, _)| s)
    }

    /// [`Arm::solve_static_at`], which may also stop after its first Newton step, of size s,
    /// when `one_step`·s² is a hundred times below [`NEWTON_TOL`]: `one_step` bounds the
    /// quadratic convergence constant C (e_{k+1} ≤ C e_k²), so the error left is below that.
    /// With `one_step` = 0 it is exactly [`Arm::solve_static_at`]. Also gives C as measured
    /// by the last two steps when they were above rounding.
    pub(crate) fn solve_static_from(
        &self,
        [theta_m, sin_m, cos_m]: [f64; 3],
        guess: Option<(f64, f64)>,
        one_step: f64,
    ) -> Result<(LoopState, Option<f64>), NoConvergence> {
        let (mut theta_t, mut theta_a) = guess.unwrap_or((theta_m, theta_m));
        let c_gc = self.b_g + 2.0 * self.a_g; // ∂(Γa + 2Γcoup)/∂cos θt at θ̈t = 0
        let mut previous_step = f64::INFINITY;
        for _ in 0..MAX_ITERATIONS {
            let (sin_t, cos_t) = offset_sin_cos(sin_m, cos_m, theta_t - theta_m);
            let (s_a, c_a) = offset_sin_cos(sin_m, cos_m, theta_a - theta_m);
            let (f, df) = self.spring.effective_force_sc(sin_m, cos_m, s_a, c_a);
            // (2) with θ̈t = 0, and (7) with (A), (B) at θ̈t = 0.
            let r = Vector2::new(
                self.gamma2 * cos_t + self.c_f * f + self.k_b * (theta_t - theta_m),
                theta_a - theta_m + self.c7 * (c_gc * cos_t - 2.0 * self.a_f * f),
            );
            let jac = Matrix2::new(
                self.k_b - self.gamma2 * sin_t,
                self.c_f * df,
                -self.c7 * c_gc * sin_t,
                1.0 - 2.0 * self.c7 * self.a_f * df,
            );
            // The 2×2 solve by Cramer's rule: the Jacobian is close to diag(k_b, 1) for any
            // link the input checks admit, so no pivoting is needed.
            let det = jac.determinant();
            if det == 0.0 || !det.is_finite() {
                break;
            }
            let step = Vector2::new(
                (r[0] * jac[(1, 1)] - jac[(0, 1)] * r[1]) / det,
                (jac[(0, 0)] * r[1] - jac[(1, 0)] * r[0]) / det,
            );
            let size = step[0].abs().max(step[1].abs());
            if !size.is_finite() {
                break;
            }
            theta_t -= step[0];
            theta_a -= step[1];
            let first = !previous_step.is_finite();
            if converged(size, previous_step)
                || (first && one_step > 0.0 && one_step * size * size < 1e-2 * NEWTON_TOL)
            {
                // F_eff at the converged θa to first order in the last step: its error,
                // ½ F'' step², is below 1e-20 relative once converged.
                let f = f - df * step[1];
                // cos θt by the series from θm's, as in the iteration (libm's cos costs more
                // than the whole step; they agree to a few ulps).
                let cos_t = offset_sin_cos(sin_m, cos_m, theta_t - theta_m).1;
                let state = LoopState {
                    theta_m,
                    theta_t,
                    theta_a,
                    f_eff: f,
                    tip_acc: 0.0,
                    gamma_coup: self.coupling_torque_cos(cos_t, 0.0, f),
                    gamma_a: self.attachment_torque_cos(cos_t, 0.0),
                };
                if state.gamma_coup.is_finite() && state.f_eff.is_finite() {
                    let c =
                        (!first && size > 1e-14).then(|| size / (previous_step * previous_step));
                    return Ok((state, c));
                }
                break;
            }
            previous_step = size;
        }
        Err(NoConvergence { theta_m })
    }

    /// −∂θ̈t/∂θt at a loop state, motor clamped, loop included (implicit function theorem).
    pub fn tip_stiffness(&self, s: &LoopState) -> f64 {
        let sin_t = s.theta_t.sin();
        let (_, df) = self.spring.effective_force(s.theta_m, s.theta_a);
        let dacc_dt = (self.gamma2 * sin_t - self.k_b) / self.gamma1;
        let dacc_da = -self.c_f * df / self.gamma1;
        let inertia = self.b_in + 2.0 * self.a_in;
        let dr_dt = self.c7 * (inertia * dacc_dt - (self.b_g + 2.0 * self.a_g) * sin_t);
        let dr_da = 1.0 + self.c7 * (inertia * dacc_da - 2.0 * self.a_f * df);
        -(dacc_dt - dacc_da * dr_dt / dr_da)
    }

    /// −∂θ̈t/∂τ at a loop state: how a torque τ added to (2) accelerates the tip, the loop
    /// included (implicit function theorem, as [`Arm::tip_stiffness`]); 1/γ1 without the
    /// loop's feedback.
    pub fn torque_mobility(&self, s: &LoopState) -> f64 {
        let (_, df) = self.spring.effective_force(s.theta_m, s.theta_a);
        let dacc_dtau = -1.0 / self.gamma1;
        let dacc_da = -self.c_f * df / self.gamma1;
        let inertia = self.b_in + 2.0 * self.a_in;
        let dr_dtau = self.c7 * inertia * dacc_dtau;
        let dr_da = 1.0 + self.c7 * (inertia * dacc_da - 2.0 * self.a_f * df);
        -(dacc_dtau - dacc_da * dr_dtau / dr_da)
    }

    /// The damping constant of (Z1) for modal damping ratio `zeta` of the first mode about the
    /// static equilibrium `s` (the hold pose): c = 2 ζ ω / (−∂θ̈t/∂τ), ω² = −∂θ̈t/∂θt, so that
    /// the linearised deflection decays as exp(−ζ ω t). 0 for ζ = 0 or an unstable pose.
    pub fn damping_for(&self, zeta: f64, s: &LoopState) -> f64 {
        let w2 = self.tip_stiffness(s);
        if zeta == 0.0 || w2 <= 0.0 {
            return 0.0;
        }
        2.0 * zeta * w2.sqrt() / self.torque_mobility(s)
    }

    /// First natural frequency (Hz) about a static equilibrium: f = √(−∂θ̈t/∂θt) / 2π
    /// (MODEL.md, "Statics"). `None` if the equilibrium is unstable.
    pub fn natural_frequency(&self, s: &LoopState) -> Option<f64> {
        let w2 = self.tip_stiffness(s);
        (w2 > 0.0).then(|| w2.sqrt() / std::f64::consts::TAU)
    }
}
