//! The flexible link driven by a prescribed motor angle θm(t) (ideal motor tracking).
//!
//! The integrated state is the deflection δ = θt − θm(t) and its rate, so that the relative
//! tolerance applies to what moves (a few hundredths of a rad) and not to the pose (~π): on
//! (θt, θ̇t) itself a relative tolerance of 1e-9 leaves ~1e-8 rad of error, 1e-5 N·m of Γcoup.
//! Every RHS evaluation solves the implicit loop (2), (A), (B), (7), (5) of MODEL.md at
//! (θm(t), θt) for θ̈t, warm-started from the last solve; δ̈ = θ̈t − θ̈m(t). Integration is adaptive
//! (DOP853 or Dormand–Prince 5(4) of `differential-equations`) with the design's tolerances, and
//! restarts at the trajectory's breakpoints (end of the move). The steps land exactly on the
//! output times (the fixed grid t_k = t0 + k·Δt, plus the final time): no interpolation.

use std::cell::Cell;

use differential_equations::{
    methods::ExplicitRungeKutta,
    ode::{OrdinaryNumericalMethod, ODE},
    status::Status,
};
use serde::Serialize;

use super::trajectory::{MotorPath, MotorSample};
use crate::model::{Arm, LoopState, NoConvergence};
use crate::platform::Motor;

/// Integrator steps per piece before giving up.
const MAX_STEPS: usize = 10_000_000;

/// Grids longer than this are refused (a typo in `output_step_s` or the durations).
pub(crate) const MAX_OUTPUT_ROWS: usize = 2_000_000;

/// Integrator settings of the dynamic check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSettings {
    /// Relative error tolerance of the adaptive integrator, on θt − θm and its rate. Default
    /// 1e-9.
    pub relative_tolerance: f64,
    /// Absolute error tolerance on the same (rad, rad/s). Default 1e-11.
    pub absolute_tolerance: f64,
    /// Step of the output time grid (s). Default 0.01.
    pub output_step: f64,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        SimulationSettings {
            relative_tolerance: 1e-9,
            absolute_tolerance: 1e-11,
            output_step: 0.01,
        }
    }
}

/// Where the link starts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Start {
    /// Static equilibrium at θm(t0), at rest (the default of the dynamic check).
    #[default]
    StaticEquilibrium,
    /// A given tip angle and rate (rad, rad/s).
    State {
        /// θt (rad).
        theta_t: f64,
        /// θ̇t (rad/s).
        theta_t_dot: f64,
    },
}

/// The Runge–Kutta pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Dormand–Prince 8(5,3) with 7th-order dense output.
    #[default]
    Dop853,
    /// Dormand–Prince 5(4).
    Dopri5,
}

/// How to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Tolerances and output step.
    pub settings: SimulationSettings,
    /// Where the link starts.
    pub start: Start,
    /// The Runge–Kutta pair.
    pub method: Method,
}

impl SimOptions {
    /// From static equilibrium with DOP853.
    pub fn new(settings: SimulationSettings) -> SimOptions {
        SimOptions {
            settings,
            start: Start::StaticEquilibrium,
            method: Method::default(),
        }
    }
}

/// Everything known at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// θm and its derivatives.
    pub motor: MotorSample,
    /// The motor moves (friction rule of MODEL.md).
    pub moving: bool,
    /// θ̇t (rad/s).
    pub theta_t_dot: f64,
    /// θt, θa, F_eff, θ̈t, Γcoup, Γa from the loop at (θm, θt).
    pub state: LoopState,
}

/// Cost of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps_accepted: usize,
    /// Rejected steps.
    pub steps_rejected: usize,
    /// Right-hand-side evaluations as the integrator counts them: one loop solve each, but for
    /// the three dense-output stages of each accepted DOP853 step, not solved.
    pub rhs_evaluations: usize,
    /// Integrator restarts (pieces between breakpoints).
    pub pieces: usize,
}

/// The simulated time series on the output grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// One sample per output time.
    pub samples: Vec<Sample>,
    /// What it cost.
    pub stats: IntegrationStats,
}

/// Why a simulation failed (not the user's input: the physics or the numerics gave up).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error("at t = {t:.4} s: {source}")]
    /// The implicit loop diverged.
    Loop {
        /// When (s).
        t: f64,
        /// Where.
        source: NoConvergence,
    },
    #[error("the integrator stopped: {0}")]
    /// The integrator gave up.
    Integrator(String),
    #[error("{0}")]
    /// The output grid or the start is not usable.
    Setup(String),
}

/// Motor torque, eq (1): Γm = J θ̈m + ν θ̇m + Γst·sign(θ̇m) + Γcoup while the motor moves; at
/// rest Γm = Γcoup (MODEL.md: friction is not counted on to hold the arm).
pub fn motor_torque(motor: &Motor, s: &Sample) -> f64 {
    if s.moving {
        motor.inertia * s.motor.acceleration
            + motor.viscous_friction * s.motor.velocity
            + motor.static_friction * s.motor.velocity.signum()
            + s.state.gamma_coup
    } else {
        s.state.gamma_coup
    }
}

/// The output grid t0, t0 + Δt, …, with `end` always the last point.
pub(crate) fn output_grid(start: f64, end: f64, step: f64) -> Result<Vec<f64>, SimulationError> {
    if !(step.is_finite() && step > 0.0 && end.is_finite() && start.is_finite() && end >= start) {
        return Err(SimulationError::Setup(format!(
            "bad output grid [{start}, {end}] step {step}"
        )));
    }
    let n = ((end - start) / step * (1.0 + 1e-12)).floor();
    if n + 2.0 > MAX_OUTPUT_ROWS as f64 {
        return Err(SimulationError::Setup(format!(
            "{n} output rows, over the limit of {MAX_OUTPUT_ROWS}: raise output_step_s"
        )));
    }
    let mut grid: Vec<f64> = (0..=n as usize).map(|k| start + k as f64 * step).collect();
    let last = *grid.last().expect("n ≥ 0");
    if end - last > 1e-9 * step {
        grid.push(end);
    } else {
        *grid.last_mut().expect("n ≥ 0") = end;
    }
    Ok(grid)
}

/// The link ODE in y = (δ, δ̇), δ = θt − θm: y' = (δ̇, θ̈t − θ̈m) with θ̈t from the loop.
struct LinkOde<'a> {
    arm: &'a Arm,
    path: &'a dyn MotorPath,
    /// θa − θm of the last solve: the next Newton starts from θm + this.
    offset: Cell<f64>,
    failed: &'a Cell<Option<(f64, NoConvergence)>>,
    /// Calls since the current step began, while stepping; `None` in the integrator's
    /// start-up.
    calls: Cell<Option<usize>>,
    /// From which call of a step on the calls are dense-output stages, not solved (see
    /// [`DENSE_STAGES_FROM`]); `None` to solve every call.
    dense_from: Option<usize>,
}

/// In `differential-equations` 0.7, an accepted DOP853 step calls the RHS for its stages 2–12
/// (calls 0–10), at its end (call 11, the next step's first stage), then for the three extra
/// stages of its dense output (calls 12–14), which only the crate's interpolation uses. The
/// steps land on the output times and never interpolate: those three are not solved (a zero
/// derivative is returned), a fifth of the loop solves. A rejected step makes calls 0–10 only.
/// `dense_stages_are_not_needed` checks that the series is unchanged.
const DENSE_STAGES_FROM: usize = 12;

impl ODE<f64, [f64; 2]> for LinkOde<'_> {
    fn diff(&self, t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
        if let Some(n) = self.calls.get() {
            self.calls.set(Some(n + 1));
            if self.dense_from.is_some_and(|from| n >= from) {
                *dydt = [0.0, 0.0];
                return;
            }
        }
        let m = self.path.exact(t);
        let theta_m = m.position;
        dydt[0] = y[1];
        match self
            .arm
            .solve_loop_moving(theta_m, theta_m + y[0], y[1], theta_m + self.offset.get())
        {
            Ok(s) => {
                self.offset.set(s.theta_a - theta_m);
                dydt[1] = s.tip_acc - m.acceleration;
            }
            Err(e) => {
                // Keep the derivative finite; the output handler stops the run.
                if self.failed.get().is_none() {
                    self.failed.set(Some((t, e)));
                }
                dydt[1] = 0.0;
            }
        }
    }
}

/// Step `method` from `span.0` to `span.1`, landing exactly on each of `times` (all in
/// (span.0, span.1]), and record the state there; returns the state at `span.1`.
///
/// The crate's dense output is not used: in `differential-equations` 0.7 it is far less
/// accurate than the steps (DOP853 on y'' = −100 y at tol 1e-10: 6.6e-7 interpolated against
/// 5.7e-10 at the steps), so every output time is a step end instead.
fn run_piece<M>(
    mut method: M,
    ode: &LinkOde,
    span: (f64, f64),
    y0: [f64; 2],
    times: &[f64],
    out: &mut Vec<(f64, [f64; 2])>,
    stats: &mut IntegrationStats,
) -> Result<[f64; 2], SimulationError>
where
    M: OrdinaryNumericalMethod<f64, [f64; 2]>,
{
    let fail = |e: differential_equations::error::Error<f64, [f64; 2]>| {
        SimulationError::Integrator(format!("{e:?}"))
    };
    ode.calls.set(None);
    stats.rhs_evaluations += method
        .init(ode, span.0, span.1, &y0)
        .map_err(fail)?
        .function;
    stats.pieces += 1;
    let tol = 1e-12 * span.1.abs().max(1.0);
    // Every output time, then the piece's end (which starts the next piece).
    for (k, &target) in times.iter().chain(std::iter::once(&span.1)).enumerate() {
        while target - method.t() > tol {
            if method.t() + method.h() > target {
                method.set_h(target - method.t());
            }
            ode.calls.set(Some(0));
            let evals = method.step(ode).map_err(fail)?;
            stats.rhs_evaluations += evals.function;
            if ode.failed.get().is_some() {
                return Err(SimulationError::Integrator("the loop failed".into()));
            }
            if matches!(method.status(), Status::RejectedStep) {
                stats.steps_rejected += 1;
            } else {
                stats.steps_accepted += 1;
            }
        }
        if k < times.len() {
            out.push((target, *method.y()));
        }
    }
    Ok(*method.y())
}

/// Simulate the link along `path` from `path.start()` to `path.end()`, output every
/// `opts.settings.output_step` and at the end.
pub fn simulate(
    arm: &Arm,
    path: &dyn MotorPath,
    opts: &SimOptions,
) -> Result<Series, SimulationError> {
    let grid = output_grid(path.start(), path.end(), opts.settings.output_step)?;
    simulate_at(arm, path, opts, &grid)
}

/// Simulate with output at the given times: increasing, from `path.start()` to `path.end()`
/// (both included).
pub fn simulate_at(
    arm: &Arm,
    path: &dyn MotorPath,
    opts: &SimOptions,
    grid: &[f64],
) -> Result<Series, SimulationError> {
    let dense_from = (opts.method == Method::Dop853).then_some(DENSE_STAGES_FROM);
    integrate(arm, path, opts, grid, dense_from)
}

/// [`simulate_at`], the RHS calls of each step from `dense_from` on not solved.
fn integrate(
    arm: &Arm,
    path: &dyn MotorPath,
    opts: &SimOptions,
    grid: &[f64],
    dense_from: Option<usize>,
) -> Result<Series, SimulationError> {
    let (t0, t_end) = (path.start(), path.end());
    let set = &opts.settings;
    if grid.first() != Some(&t0)
        || grid.last() != Some(&t_end)
        || grid
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(SimulationError::Setup(
            "output times must increase from the path's start to its end".into(),
        ));
    }
    let m0 = path.exact(t0);
    let (y0, offset0) = match opts.start {
        Start::StaticEquilibrium => {
            let s = arm
                .solve_static(m0.position, None)
                .map_err(|source| SimulationError::Loop { t: t0, source })?;
            // At rest: θ̇t = 0.
            (
                [s.theta_t - m0.position, -m0.velocity],
                s.theta_a - m0.position,
            )
        }
        Start::State {
            theta_t,
            theta_t_dot,
        } => ([theta_t - m0.position, theta_t_dot - m0.velocity], 0.0),
    };

    let failed = Cell::new(None);
    let ode = LinkOde {
        arm,
        path,
        offset: Cell::new(offset0),
        failed: &failed,
        calls: Cell::new(None),
        dense_from,
    };
    let mut states: Vec<(f64, [f64; 2])> = Vec::with_capacity(grid.len());
    let mut stats = IntegrationStats::default();
    let tol = 1e-12 * t_end.abs().max(1.0);

    // Pieces between breakpoints; each grid point belongs to the first piece reaching it.
    let mut cuts: Vec<f64> = path
        .breakpoints()
        .into_iter()
        .filter(|&b| b > t0 + tol && b < t_end - tol)
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.push(t_end);
    let mut a = t0;
    let mut y = y0;
    let mut first = 0usize;
    if t_end <= t0 {
        states.push((t0, y0));
        first = grid.len();
    }
    for b in cuts {
        if first >= grid.len() {
            break;
        }
        let last = grid[first..].partition_point(|&t| t <= b + tol) + first;
        let mut times = &grid[first..last];
        if times.first() == Some(&a) {
            states.push((a, y));
            times = &times[1..];
        }
        let piece = (a, b);
        // The two methods are different types with the same builder: one body for both.
        macro_rules! integrate {
            ($solver:expr) => {
                run_piece(
                    $solver
                        .rtol(set.relative_tolerance)
                        .atol(set.absolute_tolerance)
                        .max_steps(MAX_STEPS),
                    &ode,
                    piece,
                    y,
                    times,
                    &mut states,
                    &mut stats,
                )
            };
        }
        let run = match opts.method {
            Method::Dop853 => integrate!(ExplicitRungeKutta::dop853()),
            Method::Dopri5 => integrate!(ExplicitRungeKutta::dopri5()),
        };
        if let Some((t, source)) = failed.get() {
            return Err(SimulationError::Loop { t, source });
        }
        // The state at the piece's end starts the next piece.
        y = run?;
        first = last;
        a = b;
    }

    // Loop quantities at the grid points, warm-started along the series.
    let mut samples = Vec::with_capacity(states.len());
    let mut offset = offset0;
    for (t, y) in states {
        let exact = path.exact(t);
        let motor = path.sample(t);
        let state = arm
            .solve_loop_moving(
                exact.position,
                exact.position + y[0],
                y[1],
                exact.position + offset,
            )
            .map_err(|source| SimulationError::Loop { t, source })?;
        offset = state.theta_a - exact.position;
        samples.push(Sample {
            t,
            motor,
            moving: path.moving(t, &motor),
            theta_t_dot: y[1] + exact.velocity,
            state,
        });
    }
    Ok(Series { samples, stats })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_stages_are_not_needed() {
        use crate::dynamics::{Move, MoveTrajectory, Profile};
        use crate::model::Spring;
        // The paper's arm (MODEL.md, Table 1) and spring, its move of 45° in 2 s and a hold:
        // the series with the dense-output stages solved and with them skipped agree to
        // rounding (the loop's warm starts differ).
        let link = crate::platform::Platform::cambera2018().link;
        let spring = Spring {
            stiffness: 597.8,
            l1: 0.25,
            l_s: 0.297,
            ..Spring::none(0.0)
        };
        let arm = Arm::new(&link, 9.81, 2.13, spring);
        let mv = Move {
            from: 180f64.to_radians(),
            to: 135f64.to_radians(),
            profile: Profile::Poly7 { duration: 2.0 },
            hold: 3.0,
        };
        let path = MoveTrajectory::new(&mv).unwrap();
        let opts = SimOptions::new(SimulationSettings::default());
        let grid = output_grid(path.start(), path.end(), 0.01).unwrap();
        let all = integrate(&arm, &path, &opts, &grid, None).unwrap();
        let skipped = simulate_at(&arm, &path, &opts, &grid).unwrap();
        assert_eq!(all.stats, skipped.stats);
        assert_eq!(all.samples.len(), skipped.samples.len());
        for (a, b) in all.samples.iter().zip(&skipped.samples) {
            assert_eq!(a.t, b.t);
            assert!((a.state.theta_t - b.state.theta_t).abs() < 1e-12);
            assert!((a.theta_t_dot - b.theta_t_dot).abs() < 1e-11);
            assert!((a.state.gamma_coup - b.state.gamma_coup).abs() < 1e-9);
        }
        // Every accepted step made 15 calls, 3 of them dense stages.
        assert_eq!(all.stats.steps_rejected, 0);
        assert!(all.stats.rhs_evaluations >= 15 * all.stats.steps_accepted);
    }

    #[test]
    fn grid_ends_exactly_at_the_end() {
        let g = output_grid(0.0, 5.0, 0.01).unwrap();
        assert_eq!(g.len(), 501);
        assert_eq!(*g.last().unwrap(), 5.0);
        let g = output_grid(0.0, 5.003, 0.01).unwrap();
        assert_eq!(g.len(), 502);
        assert_eq!(*g.last().unwrap(), 5.003);
        assert!((g[500] - 5.0).abs() < 1e-12);
        assert_eq!(output_grid(1.0, 1.0, 0.1).unwrap(), vec![1.0]);
        assert!(output_grid(0.0, 1e9, 1e-3).is_err());
    }
}
