//! `gravcomp evaluate`: the static coupling torque of one compensator, per payload, with and
//! without the spring (MODEL.md, "Statics, residual torque, natural frequency").

use std::f64::consts::PI;

use serde::Serialize;

use crate::design::Design;
use crate::error::{Error, InputError};
use crate::model::{Arm, LoopState, Spring};
use crate::plots::{ResidualPanel, ResidualPlot, Series, SeriesKind};

#[derive(Debug, Clone, Serialize)]
pub struct CompensatorRow {
    pub stiffness_total_n_per_m: f64,
    pub l1_m: f64,
    pub l_s_m: f64,
    pub pre_extension_m: f64,
}

impl From<&Spring> for CompensatorRow {
    fn from(s: &Spring) -> Self {
        CompensatorRow {
            stiffness_total_n_per_m: s.stiffness,
            l1_m: s.l1,
            l_s_m: s.l_s,
            pre_extension_m: s.pre_extension,
        }
    }
}

/// Static torques at θm = 180° (MODEL.md: reduction = 1 − |Γcomp|/|Γnone|).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AtPose {
    pub uncompensated_nm: f64,
    pub compensated_nm: f64,
    pub reduction_percent: f64,
    pub removed_nm: f64,
}

impl AtPose {
    pub fn new(uncompensated: f64, compensated: f64) -> AtPose {
        AtPose {
            uncompensated_nm: uncompensated,
            compensated_nm: compensated,
            reduction_percent: 100.0 * (1.0 - compensated.abs() / uncompensated.abs()),
            removed_nm: uncompensated.abs() - compensated.abs(),
        }
    }
}

/// The worst compensated |Γcoup| over the pose range.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Worst {
    pub theta_m_deg: f64,
    /// Signed Γcoup at that pose (N·m).
    pub coupling_torque_nm: f64,
    /// The worst uncompensated |Γcoup| over the same range, for scale (N·m).
    pub uncompensated_abs_nm: f64,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct CurvePoint {
    pub theta_m_deg: f64,
    pub uncompensated_nm: f64,
    pub compensated_nm: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct PayloadEvaluation {
    pub mass_kg: f64,
    pub tuned: bool,
    pub at_180deg: AtPose,
    pub worst: Worst,
    /// First natural frequency at θm = 180° with the compensator, motor clamped.
    pub first_frequency_hz: f64,
    pub curve: Vec<CurvePoint>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    pub design: String,
    pub compensator: CompensatorRow,
    /// l1 is far from where the lumped masses were identified.
    pub outside_identified_model: bool,
    pub payloads: Vec<PayloadEvaluation>,
}

impl Evaluation {
    /// The residual-torque plot: per payload, the uncompensated curve and the design file's
    /// compensator. A sweep adds its candidates to the same panels, in payload order.
    pub fn residual_plot(&self) -> ResidualPlot {
        let c = &self.compensator;
        let fixed = format!(
            "Design file compensator: K = {:.1} N/m, l1 = {:.3} m, l_s = {:.3} m",
            c.stiffness_total_n_per_m, c.l1_m, c.l_s_m
        );
        let panels = self
            .payloads
            .iter()
            .map(|p| {
                let curve = |f: fn(&CurvePoint) -> f64| {
                    p.curve.iter().map(|q| (q.theta_m_deg, f(q))).collect()
                };
                ResidualPanel {
                    title: format!(
                        "Payload {:.2} kg{}",
                        p.mass_kg,
                        if p.tuned { " (tuned)" } else { "" }
                    ),
                    series: vec![
                        Series {
                            label: "No compensator".into(),
                            kind: SeriesKind::Uncompensated,
                            points: curve(|q| q.uncompensated_nm),
                        },
                        Series {
                            label: fixed.clone(),
                            kind: SeriesKind::Fixed,
                            points: curve(|q| q.compensated_nm),
                        },
                    ],
                }
            })
            .collect();
        ResidualPlot {
            title: format!(
                "{}: static coupling torque against motor angle",
                self.design
            ),
            panels,
        }
    }
}

/// The static curve of one arm over the design's pose grid.
pub fn static_curve(arm: &Arm, design: &Design) -> Result<Vec<LoopState>, Error> {
    let grid = design.poses.grid();
    let mut out = Vec::with_capacity(grid.len());
    arm.for_each_static(&grid, |s| out.push(*s))
        .map_err(|e| Error::Internal(e.to_string()))?;
    Ok(out)
}

/// Evaluate `spring` on every payload of the design.
pub fn evaluate(design: &Design, spring: Spring) -> Result<Evaluation, Error> {
    let mut payloads = Vec::with_capacity(design.payloads.len());
    for p in &design.payloads {
        let arm = Arm::new(&design.link, design.gravity, p.mass, spring);
        let bare = arm.with_spring(Spring::none(spring.l1));
        let fail = |e: crate::model::NoConvergence| Error::Internal(e.to_string());
        let with = arm.solve_static(PI, None).map_err(fail)?;
        let without = bare.solve_static(PI, None).map_err(fail)?;
        let comp = static_curve(&arm, design)?;
        let none = static_curve(&bare, design)?;
        let worst = comp
            .iter()
            .max_by(|a, b| a.gamma_coup.abs().total_cmp(&b.gamma_coup.abs()))
            .expect("a pose grid has at least one pose");
        let curve = comp
            .iter()
            .zip(&none)
            .map(|(c, n)| CurvePoint {
                theta_m_deg: c.theta_m.to_degrees(),
                uncompensated_nm: n.gamma_coup,
                compensated_nm: c.gamma_coup,
            })
            .collect();
        payloads.push(PayloadEvaluation {
            mass_kg: p.mass,
            tuned: p.tuned,
            at_180deg: AtPose::new(without.gamma_coup, with.gamma_coup),
            worst: Worst {
                theta_m_deg: worst.theta_m.to_degrees(),
                coupling_torque_nm: worst.gamma_coup,
                uncompensated_abs_nm: none.iter().map(|s| s.gamma_coup.abs()).fold(0.0, f64::max),
            },
            first_frequency_hz: arm.natural_frequency(&with).ok_or_else(|| {
                InputError::new(
                    &design.path,
                    "link.flexural_rigidity_n_m2",
                    format!("the link cannot hold {} kg at θm = 180°: its static equilibrium is unstable", p.mass),
                )
            })?,
            curve,
        });
    }
    let eval = Evaluation {
        design: design.name.clone(),
        compensator: CompensatorRow::from(&spring),
        outside_identified_model: design.outside_identified_model(spring.l1),
        payloads,
    };
    let finite = eval.payloads.iter().all(|p| {
        let a = &p.at_180deg;
        [
            a.uncompensated_nm,
            a.compensated_nm,
            a.reduction_percent,
            a.removed_nm,
            p.worst.coupling_torque_nm,
        ]
        .iter()
        .chain(
            p.curve
                .iter()
                .flat_map(|c| [c.uncompensated_nm, c.compensated_nm].into_iter())
                .collect::<Vec<_>>()
                .iter(),
        )
        .all(|x| x.is_finite())
    });
    if !finite {
        return Err(Error::Internal(
            "the statics produced a non-finite torque".into(),
        ));
    }
    Ok(eval)
}

/// The table for people.
pub fn render_table(e: &Evaluation) -> String {
    let c = &e.compensator;
    let mut s = format!(
        "design {}: compensator K = {:.1} N/m, l1 = {:.3} m, l_s = {:.3} m, e = {:.4} m\n",
        e.design, c.stiffness_total_n_per_m, c.l1_m, c.l_s_m, c.pre_extension_m
    );
    if e.outside_identified_model {
        s.push_str("warning: l1 is far from where the lumped masses were identified; the model is extrapolated\n");
    }
    s.push_str(&format!(
        "{:>9} {:>6} | {:>12} {:>12} {:>9} {:>10} | {:>10} {:>9} | {:>8}\n",
        "payload",
        "",
        "Γcoup@180°",
        "Γcoup@180°",
        "reduction",
        "removed",
        "worst|Γ|",
        "at θm",
        "f1@180°"
    ));
    s.push_str(&format!(
        "{:>9} {:>6} | {:>12} {:>12} {:>9} {:>10} | {:>10} {:>9} | {:>8}\n",
        "(kg)", "", "none (N·m)", "comp (N·m)", "(%)", "(N·m)", "(N·m)", "(deg)", "(Hz)"
    ));
    for p in &e.payloads {
        let a = &p.at_180deg;
        s.push_str(&format!(
            "{:>9.3} {:>6} | {:>12.3} {:>12.4} {:>9.2} {:>10.3} | {:>10.4} {:>9.1} | {:>8.4}\n",
            p.mass_kg,
            if p.tuned { "tuned" } else { "" },
            a.uncompensated_nm,
            a.compensated_nm,
            a.reduction_percent,
            a.removed_nm,
            p.worst.coupling_torque_nm.abs(),
            p.worst.theta_m_deg,
            p.first_frequency_hz,
        ));
    }
    s
}
