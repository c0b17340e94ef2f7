//! The dynamic check (issue 4): motor trajectories, the flexible-link simulation with θm(t)
//! prescribed, the checks against the motor's and the springs' ratings, and the validation
//! against a measured run.
//!
//! - [`trajectory`]: θm(t) for a design file's `[[move]]` — degree-7 rest-to-rest (default),
//!   quintic, snap-limited (Lambrechts et al. 2005) — then the hold.
//! - [`simulate`](mod@simulate): the link ODE, the implicit loop solved at every RHS evaluation, adaptive
//!   DOP853 stepping onto the output grid; motor torque eq (1) with MODEL.md's friction rule.
//! - [`checks`]: one (compensator, payload, move) → [`DynamicCheck`]; the time-series CSV.
//! - [`validate`]: the measured CSV, the simulation driven by its θm, the paper's fit.
//!
//! # API for the sweep
//!
//! ```no_run
//! # use gravcomp::design::Design;
//! # use gravcomp::dynamics::{dynamic_check, Compensator};
//! # fn f(design: &Design, mechanism: gravcomp::mechanism::Mechanism) -> Result<(), gravcomp::error::Error> {
//! let candidate = Compensator::Real(mechanism); // or Compensator::Ideal(spring)
//! for payload in &design.payloads {
//!     for mv in &design.moves {
//!         let check = dynamic_check(design, &candidate, payload, mv)?;
//!         if !check.passes_limits { /* rank below the ones that pass */ }
//!     }
//! }
//! # Ok(()) }
//! ```
//!
//! [`dynamic_check`]`(design, &compensator, &payload, &move) -> Result<DynamicCheck, Error>`
//! simulates the move from static equilibrium with the design's `[simulation]` settings and
//! returns (serde-serialisable, keys with units): `peak_motor_torque_nm`, `rms_motor_torque_nm`
//! (over move + hold), `peak_coupling_torque_nm`, `tip_vibration_pp_mm` (p-p of l·θt during
//! the hold), `first_frequency_hz` at `first_frequency_pose_deg` (the move's target, motor
//! clamped), the rope and spring ranges along the motion, `passes_limits` and `violations`
//! (`code: detail` strings; codes `peak_torque`, `rms_torque`, `slack`, `over_extension`,
//! `over_load`, `rod_height`, `unstable`). For a real mechanism the spring limits are its
//! rating and the design's rod (`Design::rod_limits`); an ideal spring has no rating.
//!
//! Cost: ≈ 1.5 ms per call for the paper's move (5 s, 10 ms grid) in release, so 20
//! candidates × 3 payloads × 1 move ≈ 0.1 s; calls are independent (`&` only) and can run on
//! rayon. `Err(Error::Internal)` means the simulation itself failed (the implicit loop
//! diverged): count that candidate as failed. `Err(Error::Input)` cannot happen for moves of a
//! validated design.

pub mod checks;
pub mod simulate;
pub mod trajectory;
pub mod validate;

pub use checks::{dynamic_check, run_move, Compensator, DynamicCheck, MoveRun};
pub use simulate::{simulate, IntegrationStats, Method, Sample, Series, SimOptions, Start};
pub use trajectory::{MotorPath, MotorSample, MoveTrajectory, SnapBounds, SnapLimited};
