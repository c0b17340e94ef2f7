//! The dynamic check of one (compensator, payload, move): simulate, then compare with the motor's
//! and the springs' ratings (issue 4, item 3).

use serde::Serialize;

use super::simulate::{motor_torque, simulate, IntegrationStats, Sample, Series, SimOptions};
use super::trajectory::MoveTrajectory;
use crate::design::{Design, Move, Payload, ResolvedCompensator};
use crate::error::{Error, InputError};
use crate::mechanism::{Mechanism, Violation};
use crate::model::{Arm, Spring};

/// What hangs on the link: an ideal spring (no rating), or rated catalog springs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Compensator {
    Ideal(Spring),
    Real(Mechanism),
}

impl Compensator {
    /// The spring as the model sees it.
    pub fn spring(&self) -> Spring {
        match self {
            Compensator::Ideal(s) => *s,
            Compensator::Real(m) => m.spring(),
        }
    }

    /// Spring extension (m) at rope length d: x = d + c of one real spring, or the ideal
    /// spring's d + e.
    pub fn extension(&self, rope: f64) -> f64 {
        match self {
            Compensator::Ideal(s) => rope + s.pre_extension,
            Compensator::Real(m) => m.extension(rope),
        }
    }

    /// Spring force (N) at rope length d: one real spring's F_i + k_i x, or the ideal spring's
    /// total K (d + e).
    pub fn force(&self, rope: f64) -> f64 {
        match self {
            Compensator::Ideal(s) => s.stiffness * (rope + s.pre_extension),
            Compensator::Real(m) => m.force_per_spring(rope),
        }
    }
}

impl From<&ResolvedCompensator> for Compensator {
    fn from(r: &ResolvedCompensator) -> Compensator {
        match r.mechanism {
            Some(m) => Compensator::Real(m),
            None => Compensator::Ideal(r.spring),
        }
    }
}

/// The result of the dynamic check of one (compensator, payload, move).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicCheck {
    pub payload_kg: f64,
    /// max |Γm| over the move and the hold, eq (1) (N·m).
    pub peak_motor_torque_nm: f64,
    /// √(∫Γm² dt / T) over the move and the hold (trapezoids on the output grid) (N·m).
    pub rms_motor_torque_nm: f64,
    /// max |Γcoup| (N·m).
    pub peak_coupling_torque_nm: f64,
    /// Peak-to-peak of l·θt during the hold (mm); 0 without a hold.
    pub tip_vibration_pp_mm: f64,
    /// First natural frequency at the final pose, motor clamped (Hz); 0 if unstable there.
    pub first_frequency_hz: f64,
    /// The pose of `first_frequency_hz` (the move's target) (deg).
    pub first_frequency_pose_deg: f64,
    /// Shortest and longest rope |AB| along the motion, deflection included (m).
    pub rope_min_m: f64,
    pub rope_max_m: f64,
    /// Extension range and largest force of one real spring (or of the ideal equivalent spring:
    /// d + e and the total K (d + e)) along the motion.
    pub spring_extension_min_m: f64,
    pub spring_extension_max_m: f64,
    pub spring_force_max_n: f64,
    /// No limit is broken.
    pub passes_limits: bool,
    /// Every broken limit, `code: detail` (codes: peak_torque, rms_torque, slack,
    /// over_extension, over_load, rod_height, unstable).
    pub violations: Vec<String>,
}

/// A simulated move: the series and its check.
#[derive(Debug, Clone)]
pub struct MoveRun {
    pub compensator: Compensator,
    pub trajectory: MoveTrajectory,
    pub length: f64,
    pub series: Series,
    /// Γm at each sample, eq (1) (N·m).
    pub motor_torque: Vec<f64>,
    pub check: DynamicCheck,
}

impl MoveRun {
    pub fn stats(&self) -> IntegrationStats {
        self.series.stats
    }
}

/// The dynamic check for the sweep: simulate `mv` with `payload` on `compensator` and compare
/// with the motor's ratings (`design.motor`) and, for real springs, their ratings and the rod.
///
/// Errors: `Error::Input` for a move whose trajectory cannot be built (validated designs have
/// none), `Error::Internal` if the simulation itself fails (the implicit loop diverges, the step
/// size collapses): treat such a candidate as failed.
pub fn dynamic_check(
    design: &Design,
    compensator: &Compensator,
    payload: &Payload,
    mv: &Move,
) -> Result<DynamicCheck, Error> {
    Ok(run_move(design, compensator, payload, mv)?.check)
}

/// [`dynamic_check`] keeping the time series.
pub fn run_move(
    design: &Design,
    compensator: &Compensator,
    payload: &Payload,
    mv: &Move,
) -> Result<MoveRun, Error> {
    let trajectory = MoveTrajectory::new(mv)
        .map_err(|e| Error::from(InputError::new(&design.path, "move", e.to_string())))?;
    let arm = Arm::new(
        &design.link,
        design.gravity,
        payload.mass,
        compensator.spring(),
    );
    let series = simulate(&arm, &trajectory, &SimOptions::new(design.simulation))
        .map_err(|e| Error::Internal(format!("simulation of {} kg: {e}", payload.mass)))?;
    let motor_torque: Vec<f64> = series
        .samples
        .iter()
        .map(|s| motor_torque(&design.motor, s))
        .collect();
    let check = check_series(
        design,
        &arm,
        compensator,
        &trajectory,
        &series,
        &motor_torque,
    );
    Ok(MoveRun {
        compensator: *compensator,
        trajectory,
        length: design.link.length,
        series,
        motor_torque,
        check,
    })
}

/// √(∫x² dt / (t_n − t_0)) by trapezoids; |x| for a single sample.
pub fn rms_over_time(t: &[f64], x: &[f64]) -> f64 {
    if t.len() < 2 {
        return x.first().map_or(0.0, |v| v.abs());
    }
    let mut integral = 0.0;
    for k in 1..t.len() {
        integral += 0.5 * (x[k] * x[k] + x[k - 1] * x[k - 1]) * (t[k] - t[k - 1]);
    }
    (integral / (t[t.len() - 1] - t[0])).sqrt()
}

fn check_series(
    design: &Design,
    arm: &Arm,
    compensator: &Compensator,
    trajectory: &MoveTrajectory,
    series: &Series,
    gamma_m: &[f64],
) -> DynamicCheck {
    let motor = &design.motor;
    let samples = &series.samples;
    let times: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let peak_m = gamma_m.iter().fold(0.0_f64, |m, g| m.max(g.abs()));
    let rms_m = rms_over_time(&times, gamma_m);
    let peak_c = samples
        .iter()
        .fold(0.0_f64, |m, s| m.max(s.state.gamma_coup.abs()));

    // The hold: samples at or after the end of the move.
    let t_hold = trajectory.move_duration();
    let (lo, hi) = samples
        .iter()
        .filter(|s| trajectory.hold > 0.0 && s.t >= t_hold)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            let arc = arm.length * s.state.theta_t;
            (lo.min(arc), hi.max(arc))
        });
    let vibration_mm = if hi >= lo { 1e3 * (hi - lo) } else { 0.0 };

    let spring = compensator.spring();
    let (rope_min, rope_max) = samples.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), s| {
        let d = spring.length_ab(s.state.theta_a);
        (a.min(d), b.max(d))
    });

    let mut violations = Vec::new();
    if peak_m > motor.peak_torque {
        violations.push(format!(
            "peak_torque: peak |motor torque| {peak_m:.2} N·m > the motor's peak torque {} N·m",
            motor.peak_torque
        ));
    }
    if rms_m > motor.continuous_torque {
        violations.push(format!(
            "rms_torque: RMS motor torque {rms_m:.2} N·m > the motor's continuous torque {} N·m",
            motor.continuous_torque
        ));
    }
    match compensator {
        Compensator::Real(m) => {
            let rod = design.rod_limits();
            let u = m.usage(rope_min, rope_max, &rod);
            for v in m.violations(&u, &rod) {
                let detail = match v {
                    Violation::Slack => format!(
                        "spring extension down to {:.4} m < the slack margin {} m",
                        u.extension_min_m, rod.slack_margin
                    ),
                    Violation::OverExtension => format!(
                        "spring extension up to {:.4} m > its rated {} m",
                        u.extension_max_m, m.rating.max_extension
                    ),
                    Violation::OverLoad => format!(
                        "spring force up to {:.2} N > its rated {} N",
                        u.force_max_n, m.rating.max_load
                    ),
                    Violation::RodHeight => format!(
                        "the rod must reach {:.3} m > its limit {} m",
                        u.rod_height_m, rod.height_limit
                    ),
                };
                violations.push(format!("{}: {detail} (during the motion)", v.name()));
            }
        }
        Compensator::Ideal(s) => {
            if s.stiffness > 0.0 && rope_min + s.pre_extension < 0.0 {
                violations.push(format!(
                    "slack: the ideal spring would push (d + e = {:.4} m < 0)",
                    rope_min + s.pre_extension
                ));
            }
        }
    }
    let frequency = arm
        .solve_static(trajectory.to, None)
        .ok()
        .and_then(|s| arm.natural_frequency(&s));
    if frequency.is_none() {
        violations.push(format!(
            "unstable: no stable static equilibrium at θm = {:.2}°",
            trajectory.to.to_degrees()
        ));
    }

    DynamicCheck {
        payload_kg: arm.m_tip,
        peak_motor_torque_nm: peak_m,
        rms_motor_torque_nm: rms_m,
        peak_coupling_torque_nm: peak_c,
        tip_vibration_pp_mm: vibration_mm,
        first_frequency_hz: frequency.unwrap_or(0.0),
        first_frequency_pose_deg: trajectory.to.to_degrees(),
        rope_min_m: rope_min,
        rope_max_m: rope_max,
        spring_extension_min_m: compensator.extension(rope_min),
        spring_extension_max_m: compensator.extension(rope_max),
        spring_force_max_n: compensator.force(rope_max),
        passes_limits: violations.is_empty(),
        violations,
    }
}

/// Column names of the time-series CSV, units in the names.
pub const CSV_COLUMNS: [&str; 18] = [
    "t_s",
    "theta_m_deg",
    "theta_m_dot_deg_per_s",
    "theta_m_ddot_deg_per_s2",
    "theta_t_deg",
    "theta_t_dot_deg_per_s",
    "theta_a_deg",
    "tip_acc_deg_per_s2",
    "f_eff_n",
    "gamma_coup_nm",
    "gamma_a_nm",
    "motor_torque_nm",
    "tip_x_m",
    "tip_y_m",
    "rope_length_m",
    "spring_extension_m",
    "spring_force_n",
    "motor_moving",
];

impl MoveRun {
    /// The series for the simulation plot.
    pub fn plot_series(&self, design: &Design, title: String) -> crate::plots::SimulationSeries {
        let samples = &self.series.samples;
        let get = |f: &dyn Fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<f64>>();
        crate::plots::SimulationSeries {
            title,
            t_s: get(&|s| s.t),
            theta_m_deg: get(&|s| s.motor.position.to_degrees()),
            theta_t_deg: get(&|s| s.state.theta_t.to_degrees()),
            // Tip deflection from the motor's line, l (θt − θm).
            tip_error_mm: get(&|s| 1e3 * self.length * (s.state.theta_t - s.motor.position)),
            gamma_coup_nm: get(&|s| s.state.gamma_coup),
            gamma_a_nm: get(&|s| s.state.gamma_a),
            gamma_m_nm: self.motor_torque.clone(),
            peak_torque_nm: design.motor.peak_torque,
            continuous_torque_nm: design.motor.continuous_torque,
        }
    }

    /// The time series as CSV: one header line, one row per output time.
    pub fn to_csv(&self) -> String {
        let mut out = CSV_COLUMNS.join(",");
        out.push('\n');
        let spring = self.compensator.spring();
        for (s, gm) in self.series.samples.iter().zip(&self.motor_torque) {
            let st = &s.state;
            let rope = spring.length_ab(st.theta_a);
            let row = [
                s.motor.position.to_degrees(),
                s.motor.velocity.to_degrees(),
                s.motor.acceleration.to_degrees(),
                st.theta_t.to_degrees(),
                s.theta_t_dot.to_degrees(),
                st.theta_a.to_degrees(),
                st.tip_acc.to_degrees(),
                st.f_eff,
                st.gamma_coup,
                st.gamma_a,
                *gm,
                self.length * st.theta_t.cos(),
                self.length * st.theta_t.sin(),
                rope,
                self.compensator.extension(rope),
                self.compensator.force(rope),
            ];
            out.push_str(&format!("{:.6}", s.t));
            for v in row {
                out.push(',');
                out.push_str(&fmt_num(v));
            }
            out.push_str(if s.moving { ",1\n" } else { ",0\n" });
        }
        out
    }
}

/// Twelve significant digits, no exponent for ordinary magnitudes; "0" for exact zeros.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if (-5..=8).contains(&mag) {
        let decimals = (11 - mag).max(0) as usize;
        let s = format!("{v:.decimals$}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" {
            "0".into()
        } else {
            s.to_string()
        }
    } else {
        format!("{v:.11e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_twelve_digits() {
        assert_eq!(fmt_num(180.0), "180");
        assert_eq!(fmt_num(-0.445449591928), "-0.445449591928");
        assert_eq!(fmt_num(1.0 / 3.0), "0.333333333333");
        assert_eq!(fmt_num(2.5e-9), "2.50000000000e-9");
        assert_eq!(fmt_num(-1e-20), "-1.00000000000e-20");
        let x = 0.0012345678901234;
        assert!((fmt_num(x).parse::<f64>().unwrap() / x - 1.0).abs() < 1e-11);
    }

    #[test]
    fn rms_of_a_constant_and_a_ramp() {
        let t = [0.0, 1.0, 3.0];
        assert!((rms_over_time(&t, &[2.0, -2.0, 2.0]) - 2.0).abs() < 1e-15);
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 / 1000.0).collect();
        let x: Vec<f64> = t.clone();
        // ∫t² = 1/3; trapezoids overestimate by h²/6.
        let expected = (1.0 / 3.0 + 1e-6 / 6.0_f64).sqrt();
        assert!((rms_over_time(&t, &x) - expected).abs() < 1e-12);
    }
}
