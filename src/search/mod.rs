//! The design search (`gravcomp sweep`): every catalog part × springs per side through the
//! screen, the convex stage (clarabel), the refinement on the flexible statics (argmin) and the
//! independent full-grid assessment; the best N kept in a bounded heap.
//!
//! Parallel over parts with rayon. Each candidate's result depends only on its own inputs, and
//! the ranking order is total (objective, then vendor, part number, count), so the output is the
//! same whatever the thread count.

pub mod assess;
pub mod candidate;
pub mod convex;
pub mod ideal;
pub mod objective;
pub mod refine;
pub mod tolerance;

use std::cmp::Ordering;

use rayon::prelude::*;
use serde::Serialize;

use crate::catalog::{Catalog, SpringPart};
use crate::design::{Design, Objective};
use crate::mechanism::{Mechanism, SpringCount, Usage, Violation};

pub use assess::{assess, check_springs, Assessment, PayloadResidual, SpringCheck};
pub use candidate::{PruneReason, SearchContext};
pub use ideal::{ideal_design, IdealDesign};

/// One feasible design.
#[derive(Debug, Clone, PartialEq)]
pub struct RankedDesign {
    pub vendor: String,
    pub part_number: String,
    pub mechanism: Mechanism,
    pub assessment: Assessment,
    pub usage: Usage,
    pub extension_at_180deg_m: f64,
}

impl RankedDesign {
    fn key_cmp(&self, other: &RankedDesign) -> Ordering {
        self.assessment
            .objective_nm
            .total_cmp(&other.assessment.objective_nm)
            .then_with(|| self.vendor.cmp(&other.vendor))
            .then_with(|| self.part_number.cmp(&other.part_number))
            .then_with(|| self.mechanism.count.cmp(&other.mechanism.count))
    }
}

/// Candidates that left the search, by reason.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct PruneCounts {
    pub slack: usize,
    pub over_extension: usize,
    pub over_load: usize,
    pub rod_height: usize,
    pub no_convergence: usize,
}

impl PruneCounts {
    fn add(&mut self, reason: PruneReason) {
        match reason {
            PruneReason::Violates(Violation::Slack) => self.slack += 1,
            PruneReason::Violates(Violation::OverExtension) => self.over_extension += 1,
            PruneReason::Violates(Violation::OverLoad) => self.over_load += 1,
            PruneReason::Violates(Violation::RodHeight) => self.rod_height += 1,
            PruneReason::NoConvergence => self.no_convergence += 1,
        }
    }

    fn merge(mut self, o: PruneCounts) -> PruneCounts {
        self.slack += o.slack;
        self.over_extension += o.over_extension;
        self.over_load += o.over_load;
        self.rod_height += o.rod_height;
        self.no_convergence += o.no_convergence;
        self
    }

    pub fn total(&self) -> usize {
        self.slack + self.over_extension + self.over_load + self.rod_height + self.no_convergence
    }
}

/// The best `capacity` designs seen so far, best first.
#[derive(Debug, Clone, Default)]
pub struct TopN {
    capacity: usize,
    items: Vec<RankedDesign>,
}

impl TopN {
    pub fn new(capacity: usize) -> TopN {
        TopN {
            capacity,
            items: Vec::with_capacity(capacity + 1),
        }
    }

    pub fn push(&mut self, d: RankedDesign) {
        if self.items.len() == self.capacity {
            match self.items.last() {
                Some(worst) if d.key_cmp(worst) == Ordering::Less => {}
                _ => return,
            }
        }
        let at = self
            .items
            .partition_point(|x| x.key_cmp(&d) == Ordering::Less);
        self.items.insert(at, d);
        self.items.truncate(self.capacity);
    }

    fn merge(mut self, other: TopN) -> TopN {
        for d in other.items {
            self.push(d);
        }
        self
    }

    pub fn into_sorted(self) -> Vec<RankedDesign> {
        self.items
    }
}

/// The sweep's settings beyond the design file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepSettings {
    pub top: usize,
    pub objective: Objective,
}

/// What a sweep found.
#[derive(Debug, Clone)]
pub struct SweepResult {
    pub designs: Vec<RankedDesign>,
    pub pruned: PruneCounts,
    /// Candidates tried (parts × counts) and how many were feasible.
    pub candidates: usize,
    pub feasible: usize,
    /// The ideal continuous design: what a custom spring would achieve (outside the ranking).
    pub ideal: Option<IdealDesign>,
}

#[derive(Default)]
struct Partial {
    top: TopN,
    pruned: PruneCounts,
    feasible: usize,
}

/// One candidate end to end: search, then the independent assessment.
pub fn run_candidate(
    ctx: &SearchContext,
    part: &SpringPart,
    count: SpringCount,
) -> Result<RankedDesign, PruneReason> {
    let mechanism = ctx.search(part, count)?;
    let a = assess(ctx.design, mechanism.spring(), ctx.objective)
        .map_err(|_| PruneReason::NoConvergence)?;
    let check = check_springs(ctx.design, &mechanism, &a);
    if let Some(v) = check.violations.first() {
        return Err(PruneReason::Violates(*v));
    }
    if !a.objective_nm.is_finite() {
        return Err(PruneReason::NoConvergence);
    }
    Ok(RankedDesign {
        vendor: part.vendor.clone(),
        part_number: part.part_number.clone(),
        mechanism,
        assessment: a,
        usage: check.usage,
        extension_at_180deg_m: check.extension_at_180deg_m,
    })
}

/// The spring counts the design allows.
pub fn counts(design: &Design) -> impl Iterator<Item = SpringCount> + '_ {
    let b = &design.search;
    (b.springs_per_side.0..=b.springs_per_side.1).map(|per_side| SpringCount {
        per_side,
        sides: b.sides,
    })
}

/// Search the whole catalog. `tick` is called once per part (for a progress bar); `cancelled`
/// is polled between parts.
pub fn sweep(
    design: &Design,
    catalog: &Catalog,
    settings: SweepSettings,
    tick: &(dyn Fn() + Sync),
    cancelled: &(dyn Fn() -> bool + Sync),
) -> SweepResult {
    let ctx = SearchContext::new(design, settings.objective);
    let n_counts = counts(design).count();
    let partial = catalog
        .parts
        .par_iter()
        .fold(
            || Partial {
                top: TopN::new(settings.top),
                ..Default::default()
            },
            |mut acc, part| {
                if cancelled() {
                    return acc;
                }
                for count in counts(design) {
                    match run_candidate(&ctx, part, count) {
                        Ok(d) => {
                            acc.feasible += 1;
                            acc.top.push(d);
                        }
                        Err(r) => acc.pruned.add(r),
                    }
                }
                tick();
                acc
            },
        )
        .reduce(
            || Partial {
                top: TopN::new(settings.top),
                ..Default::default()
            },
            |a, b| Partial {
                top: a.top.merge(b.top),
                pruned: a.pruned.merge(b.pruned),
                feasible: a.feasible + b.feasible,
            },
        );
    let designs = partial.top.into_sorted();
    let seeds: Vec<_> = designs
        .iter()
        .take(3)
        .map(|d| {
            let m = &d.mechanism;
            let g = objective::Geometry {
                l1: m.l1,
                l_s: m.l_s,
                pre_extension: m.pre_extension,
            };
            (m.stiffness(), g)
        })
        .collect();
    SweepResult {
        ideal: ideal_design(&ctx, &seeds),
        designs,
        pruned: partial.pruned,
        candidates: catalog.parts.len() * n_counts,
        feasible: partial.feasible,
    }
}

/// Pruning summary lines, for people.
pub fn pruned_summary(p: &PruneCounts) -> String {
    let rows = [
        ("slack rope", p.slack),
        ("over-extension", p.over_extension),
        ("over-load", p.over_load),
        ("rod too short", p.rod_height),
        ("no convergence", p.no_convergence),
    ];
    rows.iter()
        .map(|(k, v)| format!("{k}: {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}
