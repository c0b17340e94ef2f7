//! The final ranking: the sweep's best designs through the dynamic check (every payload × every
//! move of the design file) and the build-tolerance check, then ordered so that designs that
//! pass every limit come first.

use rayon::prelude::*;
use serde::Serialize;

use crate::design::Design;
use crate::dynamics::{dynamic_check, Compensator, DynamicCheck};
use crate::search::tolerance::{tolerance, Tolerance};
use crate::search::RankedDesign;

/// One (payload, move) of a design's dynamic check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MoveCheck {
    pub payload_kg: f64,
    /// Index of the `[[move]]` in the design file.
    #[serde(rename = "move")]
    pub move_index: usize,
    #[serde(flatten)]
    pub check: DynamicCheck,
}

/// The dynamic check of one design over every payload and move.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicSummary {
    /// Largest over payloads × moves (N·m, mm).
    pub peak_motor_torque_nm: f64,
    pub rms_motor_torque_nm: f64,
    pub tip_vibration_pp_mm: f64,
    pub passes_limits: bool,
    /// Every broken limit, prefixed with its payload and move.
    pub violations: Vec<String>,
    pub checks: Vec<MoveCheck>,
}

impl DynamicSummary {
    fn new(checks: Vec<MoveCheck>, failures: Vec<String>) -> DynamicSummary {
        let max =
            |f: fn(&DynamicCheck) -> f64| checks.iter().map(|c| f(&c.check)).fold(0.0, f64::max);
        let mut violations = failures;
        for c in &checks {
            for v in &c.check.violations {
                violations.push(format!("{} kg, move {}: {v}", c.payload_kg, c.move_index));
            }
        }
        DynamicSummary {
            peak_motor_torque_nm: max(|c| c.peak_motor_torque_nm),
            rms_motor_torque_nm: max(|c| c.rms_motor_torque_nm),
            tip_vibration_pp_mm: max(|c| c.tip_vibration_pp_mm),
            passes_limits: violations.is_empty(),
            violations,
            checks,
        }
    }
}

/// A ranked design and its dynamic check (`None` when the design file has no moves).
#[derive(Debug, Clone, PartialEq)]
pub struct CheckedDesign {
    pub design: RankedDesign,
    pub dynamics: Option<DynamicSummary>,
    /// The build-tolerance check; `None` if the statics fail at a tolerance corner.
    pub tolerance: Option<Tolerance>,
}

impl CheckedDesign {
    /// Unchecked designs count as passing: there is nothing they fail.
    pub fn passes(&self) -> bool {
        self.dynamics.as_ref().is_none_or(|d| d.passes_limits)
    }
}

/// Simulate every payload × move of one compensator. A simulation that fails is itself a
/// violation (the design is not shown to be safe), never an abort.
pub fn check(design: &Design, compensator: &Compensator) -> Option<DynamicSummary> {
    if design.moves.is_empty() {
        return None;
    }
    let mut checks = Vec::new();
    let mut failures = Vec::new();
    for p in &design.payloads {
        for (i, mv) in design.moves.iter().enumerate() {
            match dynamic_check(design, compensator, p, mv) {
                Ok(check) => checks.push(MoveCheck {
                    payload_kg: p.mass,
                    move_index: i,
                    check,
                }),
                Err(e) => failures.push(format!("{} kg, move {i}: simulation_failed: {e}", p.mass)),
            }
        }
    }
    Some(DynamicSummary::new(checks, failures))
}

/// Check every design (in parallel; order kept) and rank: passing designs first, each group by
/// the static objective (the sweep's order, which is total).
pub fn check_and_rank(design: &Design, designs: Vec<RankedDesign>) -> Vec<CheckedDesign> {
    let mut checked: Vec<CheckedDesign> = designs
        .into_par_iter()
        .map(|d| {
            let dynamics = check(design, &Compensator::Real(d.mechanism));
            let tolerance = tolerance(design, &d.mechanism).ok();
            CheckedDesign {
                design: d,
                dynamics,
                tolerance,
            }
        })
        .collect();
    // Stable sort: within pass and fail, the sweep's order stays.
    checked.sort_by_key(|c| !c.passes());
    checked
}
