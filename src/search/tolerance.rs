//! How much a ranked design relies on being built exactly: its worst residual when l1, l_s and e
//! are each off by the assembly tolerance, and its sensitivity to the spring rate (stock springs
//! hold their rate to about ±10 %).

use serde::Serialize;

use crate::design::Design;
use crate::mechanism::Mechanism;
use crate::model::NoConvergence;

use super::assess::assess;

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    /// The ± error assumed on l1, l_s and e (m).
    pub assembly_tolerance_m: f64,
    /// The largest worst-residual over the 8 corners (l1 ± t, l_s ± t, e ± t) (N·m).
    pub worst_residual_with_assembly_tolerance_nm: f64,
    /// The ± error assumed on the spring rate (%).
    pub rate_tolerance_percent: f64,
    /// The larger worst-residual of the rate at −tol and +tol, nothing re-tuned (N·m).
    pub worst_residual_with_rate_tolerance_nm: f64,
}

/// The tolerance check of one mechanism (the design's objective, full pose grid).
pub fn tolerance(design: &Design, m: &Mechanism) -> Result<Tolerance, NoConvergence> {
    let t = design.search.assembly_tolerance;
    let objective = design.search.objective;
    let mut worst: f64 = 0.0;
    for corner in 0..8 {
        let sign = |bit: usize| if corner & (1 << bit) == 0 { -t } else { t };
        let off = Mechanism {
            l1: m.l1 + sign(0),
            l_s: m.l_s + sign(1),
            pre_extension: m.pre_extension + sign(2),
            ..*m
        };
        worst = worst.max(assess(design, off.spring(), objective)?.objective_nm);
    }
    let rated = |factor: f64| {
        let mut s = m.spring();
        s.stiffness *= factor;
        assess(design, s, objective).map(|a| a.objective_nm)
    };
    let r = design.search.rate_tolerance_percent / 100.0;
    Ok(Tolerance {
        assembly_tolerance_m: t,
        worst_residual_with_assembly_tolerance_nm: worst,
        rate_tolerance_percent: design.search.rate_tolerance_percent,
        worst_residual_with_rate_tolerance_nm: rated(1.0 - r)?.max(rated(1.0 + r)?),
    })
}
