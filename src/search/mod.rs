//! The design search: every catalog part × springs per side through the global scan of (l1, l_s)
//! with e solved by the convex stage, the polish of its basins on the flexible statics (argmin)
//! and the independent full-grid assessment; the best N kept in a bounded heap, and candidates
//! whose lower bound cannot enter it skipped as dominated.
//!
//! The search takes plain data ([`SearchProblem`]: the platform, the pose grid, the bounds, the
//! rod and a [`SearchConfig`]) and a catalog. It runs in parallel over parts with rayon. Each
//! candidate's result depends only on its own inputs, and the ranking order is total
//! (objective, then vendor, part number, count), so the output is the same whatever the thread
//! count.

pub(crate) mod adjuster;
pub(crate) mod assess;
pub mod band_bound;
pub(crate) mod candidate;
pub(crate) mod capped;
pub(crate) mod context;
pub(crate) mod convex;
pub(crate) mod direct;
pub(crate) mod ideal;
pub(crate) mod independent;
pub(crate) mod nelder_mead;
pub(crate) mod objective;
pub(crate) mod outcome;
pub(crate) mod refine;
pub(crate) mod robust;
pub(crate) mod sector;
pub(crate) mod sensitivity;
pub(crate) mod split_bound;
pub(crate) mod terms;
pub(crate) mod window;

use std::cmp::Ordering;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::build::{Adjustment, Robustness, Tolerances, YieldSettings};
use crate::catalog::{Catalog, SpringPart};
use crate::materials::MaterialTable;
use crate::mechanism::{
    Mechanism, MechanismKind, RodLimits, SpringCount, SpringLimit, StrengthLimit, Usage,
};
use crate::platform::{Platform, PoseGrid};
use crate::spring_life::{self, ForceBound, SpringBody, SpringStress, StrengthLimits};

pub use adjuster::{robustness, yield_percent, Adjuster};
pub use assess::{assess, check_springs, Assessment, PayloadResidual, SpringCheck};
pub use candidate::{explore, PruneReason};
pub use context::SearchContext;
pub use ideal::{ideal_design, IdealDesign};
pub use nelder_mead::{PolishCounts, Stage, Stop, StopCounts};
pub use objective::{Evaluator, Geometry, Objective, WeightedPayload};
pub use outcome::{Basin, Exploration};
pub use robust::{robustness_unless, tuned_key_cmp, TunedKey};
pub use sensitivity::{sensitivity, Sensitivity};

/// Bounds of the design search (design file `[search]`).
#[derive(Debug, Clone, PartialEq)]
pub struct SearchBounds {
    /// Range of l1 (m).
    pub l1: (f64, f64),
    /// Range of l_s (m).
    pub l_s: (f64, f64),
    /// Range of springs per side.
    pub springs_per_side: (usize, usize),
    /// Sides of the arm with springs.
    pub sides: usize,
    /// Rope over a guide, or springs spanning anchor and attachment directly.
    pub kind: MechanismKind,
    /// Range of the anchor's horizontal offset x_A (m); (0, 0) keeps A above the motor axis.
    pub anchor_x: (f64, f64),
    /// Longest cable in series with a direct spring (m); 0 for none (and for the rope kind).
    pub cable_max: f64,
    /// Each spring of a side gets its own anchor and cable (`search.independent_geometry`).
    pub independent_geometry: bool,
    /// The direct kind's anchors stand beside the link's plane, so the link may pass them
    /// (`[mechanism] anchor_beside_link`); otherwise the search keeps them outside the sector
    /// the link sweeps ([`sector`]).
    pub anchor_beside_link: bool,
}

impl SearchBounds {
    /// Is the anchor's offset searched?
    pub fn anchor_x_free(&self) -> bool {
        self.anchor_x.1 > self.anchor_x.0
    }

    /// The spring counts the bounds allow.
    pub fn counts(&self) -> impl Iterator<Item = SpringCount> + '_ {
        (self.springs_per_side.0..=self.springs_per_side.1).map(|per_side| SpringCount {
            per_side,
            sides: self.sides,
        })
    }
}

/// What the ranking orders by (design file `search.rank_by`, `--rank-by`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RankBy {
    /// The tuned residual: the worst corner of the tolerance box after the best adjustment.
    #[default]
    Tuned,
    /// The nominal residual: the design built exactly.
    Nominal,
}

/// How the search works. Every knob is documented at its field with its default; the design
/// file sets `objective` and `top` (`search.objective`, `search.top`), the others are fixed by
/// the defaults, which the sweep benchmarks and the completeness tests were run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchConfig {
    /// What is minimised over poses × weighted payloads. Default [`Objective::Max`].
    pub objective: Objective,
    /// How many designs are kept and ranked (`usize::MAX`: all). Default 20.
    pub top: usize,
    /// Pose step of the coarse polish (deg; rounded down to a whole multiple of the pose grid's
    /// step, so its poses are scoring poses). Default 5.
    pub refine_step_deg: f64,
    /// Pose step of the global scan's convex stage (deg; a whole multiple of the grid's step
    /// likewise). Default 10.
    pub coarse_step_deg: f64,
    /// Points per axis of the global scan's (l1, l_s) grid, bounds included. Default 13.
    pub scan_points: usize,
    /// Points of the global scan across the anchor-offset range when x_A is searched, bounds
    /// included. Default 5.
    pub scan_anchor_points: usize,
    /// Distinct basins of the scan polished per candidate (plus the best of the other mirror
    /// side of l1 = l_s when none of them is there). Default 2.
    pub basins: usize,
    /// Nelder–Mead iterations of a basin's polish on the convex stage. Default 60.
    pub proxy_iterations: u64,
    /// That polish stops when the simplex's cost spread is below this (N·m). Default 1e-7.
    pub proxy_tolerance_nm: f64,
    /// Safety factor on β in the convex stage's lower bound (see
    /// [`candidate::lower_bound`]). Default 2.
    pub bound_safety: f64,
    /// Skip the polish of candidates whose lower bound cannot enter the top N (counted as
    /// `dominated`). Default true; false refines every candidate.
    pub prune_dominated: bool,
    /// Candidates polished between two updates of the top N's threshold (a constant, so the
    /// result does not depend on the thread count). Default 16.
    pub batch: usize,
    /// clarabel's iteration limit (the ideal reference's LP). Default 100.
    pub convex_max_iterations: u32,
    /// Nelder–Mead iterations per run of the coarse polish. Default 120.
    pub refine_iterations: u64,
    /// Nelder–Mead stops when the simplex's cost spread is below this (N·m). Default 1e-6.
    pub refine_tolerance_nm: f64,
    /// Initial simplex of the polish: steps in l1 and l_s (m). Default 0.03.
    pub refine_step_m: f64,
    /// Initial simplex of the polish: step in the pre-extension window's fraction. Default 0.2.
    pub refine_window_step: f64,
    /// Size of the coarse polish's restart simplex relative to the first. Default 0.3.
    pub restart_scale: f64,
    /// Nelder–Mead iterations of the final polish on the scoring grid. Default 120.
    pub final_iterations: u64,
    /// Size of the final polish's simplex relative to the first. Default 0.1.
    pub final_scale: f64,
    /// Nelder–Mead iterations per run for the ideal reference. Default 400.
    pub ideal_iterations: u64,
    /// Nelder–Mead stops for the ideal reference (N·m). Default 1e-7.
    pub ideal_tolerance_nm: f64,
    /// Points per axis of the (l1, l_s) grid of the ideal reference's convex start. Default 6.
    pub ideal_grid_points: usize,
    /// Best catalog designs that seed the ideal reference. Default 3.
    pub ideal_seeds: usize,
    /// Best points of the ideal reference's convex grid that start its polish. Default 3.
    pub ideal_convex_starts: usize,
    /// What the ranking orders by. Default [`RankBy::Tuned`].
    pub rank_by: RankBy,
    /// A Monte Carlo build is good when its tuned objective is at most this (N·m); `None`: 1 %
    /// of the tuned payload's largest uncompensated |Γcoup| over the poses. Default `None`.
    pub target_residual_nm: Option<f64>,
    /// Monte Carlo builds of the yield. Default 1000.
    pub yield_builds: usize,
    /// Their seed. Default 1.
    pub yield_seed: u64,
    /// With the tuned ranking, the best `tuned_pool × top` nominal designs (at least
    /// `top + 20`) are searched again for the tuned objective. Default 2.
    pub tuned_pool: usize,
    /// Nelder–Mead iterations of that search. Default 30.
    pub tuned_iterations: u64,
    /// Pose step of the convex stage that picks a tuning (deg). Default 5.
    pub tuning_step_deg: f64,
    /// The most the springs of a design may cost at the catalog's package prices (USD;
    /// `search.max_cost_usd`): a candidate over it, or whose part has no price, leaves the
    /// search before its scan (`pruned.over_cost`, `pruned.no_price`). Default `None`: no limit.
    pub max_cost_usd: Option<f64>,
}

impl Default for SearchConfig {
    fn default() -> Self {
        SearchConfig {
            objective: Objective::Max,
            top: 20,
            refine_step_deg: 5.0,
            coarse_step_deg: 10.0,
            scan_points: 13,
            scan_anchor_points: 5,
            basins: 2,
            proxy_iterations: 60,
            proxy_tolerance_nm: 1e-7,
            bound_safety: 2.0,
            prune_dominated: true,
            batch: 16,
            convex_max_iterations: 100,
            refine_iterations: 120,
            refine_tolerance_nm: 1e-6,
            refine_step_m: 0.03,
            refine_window_step: 0.2,
            restart_scale: 0.3,
            final_iterations: 120,
            final_scale: 0.1,
            ideal_iterations: 400,
            ideal_tolerance_nm: 1e-7,
            ideal_grid_points: 12,
            ideal_seeds: 3,
            ideal_convex_starts: 3,
            rank_by: RankBy::Tuned,
            target_residual_nm: None,
            yield_builds: 1000,
            yield_seed: 1,
            tuned_pool: 2,
            tuned_iterations: 30,
            tuning_step_deg: 5.0,
            max_cost_usd: None,
        }
    }
}

/// Everything a search needs, as plain data.
#[derive(Debug, Clone, Copy)]
pub struct SearchProblem<'a> {
    /// Link, motor, payloads (their weights make the objective), gravity.
    pub platform: &'a Platform,
    /// The poses every design is assessed at.
    pub poses: PoseGrid,
    /// Where the geometry may go and how many springs.
    pub bounds: &'a SearchBounds,
    /// The rod that carries the springs.
    pub rod: RodLimits,
    /// How the search works.
    pub config: &'a SearchConfig,
    /// The spring-wire materials.
    pub materials: &'a MaterialTable,
    /// What the springs must withstand.
    pub strength: StrengthLimits,
    /// The tolerances of the springs and of assembly.
    pub tolerances: Tolerances,
    /// What the builder can adjust.
    pub adjustment: Adjustment,
}

impl<'a> SearchProblem<'a> {
    /// The adjuster of this problem's designs: its objective over the weighted payloads, the
    /// setting picked by the convex stage on poses `step_deg` apart.
    pub fn adjuster(&self, step_deg: f64) -> Adjuster<'a> {
        let payloads = Evaluator::new(self.platform, self.poses, self.config.objective).payloads;
        Adjuster::new(
            self.platform,
            self.rod,
            self.poses,
            self.config.objective,
            payloads,
            self.adjustment,
            step_deg,
        )
    }

    /// One adjuster per payload outside the objective (weight 0), for that payload alone.
    pub fn other_payload_adjusters(&self, step_deg: f64) -> Vec<Adjuster<'a>> {
        self.platform
            .payloads
            .iter()
            .filter(|p| p.weight == 0.0)
            .map(|p| self.payload_adjuster(p.mass, step_deg))
            .collect()
    }

    /// A adjuster for payload `mass` alone.
    pub fn payload_adjuster(&self, mass: f64, step_deg: f64) -> Adjuster<'a> {
        Adjuster::new(
            self.platform,
            self.rod,
            self.poses,
            self.config.objective,
            vec![objective::WeightedPayload { mass, weight: 1.0 }],
            self.adjustment,
            step_deg,
        )
    }

    /// The yield's target: `config.target_residual_nm`, or 1 % of the tuned payload's largest
    /// uncompensated |Γcoup| over the poses (flexible statics; rigid if they fail).
    pub fn target_residual_nm(&self) -> f64 {
        if let Some(t) = self.config.target_residual_nm {
            return t;
        }
        let p = self.platform;
        let tuned = p.tuned_payload();
        let arm = crate::model::Arm::new(
            &p.link,
            p.gravity,
            tuned.mass,
            crate::model::Spring::none(0.0),
        );
        let mut worst: f64 = 0.0;
        let flexible = arm.for_each_static(&self.poses, |s| worst = worst.max(s.gamma_coup.abs()));
        if flexible.is_err() {
            worst = p.link.gravity_moment(p.gravity, tuned.mass);
        }
        0.01 * worst
    }

    /// The yield's settings.
    pub fn yield_settings(&self) -> YieldSettings {
        YieldSettings {
            builds: self.config.yield_builds,
            seed: self.config.yield_seed,
            target_nm: self.target_residual_nm(),
        }
    }
}

/// The sweep was stopped by the user before it finished; nothing it found is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the sweep was cancelled")]
pub struct Cancelled;

/// Progress and cancellation hooks of a long sweep.
pub struct Hooks<'a> {
    /// Called once per catalog part.
    pub tick: &'a (dyn Fn() + Sync),
    /// Polled between parts; `true` stops the sweep with [`Cancelled`].
    pub cancelled: &'a (dyn Fn() -> bool + Sync),
}

impl Hooks<'static> {
    /// No progress display, never cancelled.
    pub fn none() -> Hooks<'static> {
        Hooks {
            tick: &|| {},
            cancelled: &|| false,
        }
    }
}

/// One feasible design.
#[derive(Debug, Clone, PartialEq)]
pub struct RankedDesign {
    /// Vendor of the part.
    pub vendor: String,
    /// The part.
    pub part_number: String,
    /// Springs, count, geometry and pre-extension.
    pub mechanism: Mechanism,
    /// Its full-grid statics.
    pub assessment: Assessment,
    /// How hard its springs work.
    pub usage: Usage,
    /// Each spring's extension beyond free length at θm = 180° with the tuned payload (m).
    pub extension_at_180deg_m: f64,
    /// The part's coil, hooks and material; `None` when the catalog gives no wire data.
    pub body: Option<SpringBody>,
    /// The stress check over the static pose range; `None` without wire data.
    pub stress: Option<SpringStress>,
    /// The strength limits the static stress check breaks.
    pub strength_violations: Vec<StrengthLimit>,
    /// The tolerance corners tuned and the yield; `None` when ranked by the nominal residual.
    pub robustness: Option<Robustness>,
}

impl RankedDesign {
    /// Robust, within the strength limits: the first group of the tuned ranking.
    pub fn robust_and_strong(&self) -> bool {
        self.strength_violations.is_empty() && self.robustness.as_ref().is_none_or(|r| r.robust)
    }

    /// The tuned ranking: robust designs within the strength limits first, then by tuned
    /// residual, then the search's order.
    pub(crate) fn tuned_cmp(&self, other: &RankedDesign) -> Ordering {
        robust::tuned_key_cmp(self.tuned_key(), other.tuned_key()).then_with(|| self.key_cmp(other))
    }

    /// The tuned ranking's key before the search's order: (not robust and strong, corners
    /// without a tuning, the worst tuned objective over the others; ∞ when none).
    pub fn tuned_key(&self) -> TunedKey {
        // Fewer corners without a tuning first, then the worst tuned objective over the others.
        let (untunable, worst) =
            self.robustness
                .as_ref()
                .map_or((usize::MAX, f64::INFINITY), |r| {
                    (
                        r.untunable_corners,
                        r.tuned_residual_tunable_nm.unwrap_or(f64::INFINITY),
                    )
                });
        (!self.robust_and_strong(), untunable, worst)
    }

    /// Designs that pass the strength limits come first, then by objective.
    fn key_cmp(&self, other: &RankedDesign) -> Ordering {
        (!self.strength_violations.is_empty())
            .cmp(&!other.strength_violations.is_empty())
            .then_with(|| {
                self.assessment
                    .objective_nm
                    .total_cmp(&other.assessment.objective_nm)
            })
            .then_with(|| self.vendor.cmp(&other.vendor))
            .then_with(|| self.part_number.cmp(&other.part_number))
            .then_with(|| self.mechanism.count.cmp(&other.mechanism.count))
    }
}

/// Candidates that left the search, by reason.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PruneCounts {
    /// The rope would go slack.
    pub slack: usize,
    /// The spring would be over-extended.
    pub over_extension: usize,
    /// The spring would be over-loaded.
    pub over_load: usize,
    /// The rod would be too short.
    pub rod_height: usize,
    /// Newton, clarabel or argmin failed.
    pub no_convergence: usize,
    /// Not refined: the convex stage's lower bound showed it cannot enter the top N.
    #[serde(default)]
    pub dominated: usize,
    /// Its springs cost more than `search.max_cost_usd` (absent when none does).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub over_cost: usize,
    /// `search.max_cost_usd` is set and the catalog gives no price for its part (absent when
    /// none).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub no_price: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl PruneCounts {
    fn add(&mut self, reason: PruneReason) {
        match reason {
            PruneReason::Violates(SpringLimit::Slack) => self.slack += 1,
            PruneReason::Violates(SpringLimit::OverExtension) => self.over_extension += 1,
            PruneReason::Violates(SpringLimit::OverLoad) => self.over_load += 1,
            PruneReason::Violates(SpringLimit::RodHeight) => self.rod_height += 1,
            PruneReason::NoConvergence => self.no_convergence += 1,
            PruneReason::OverCost => self.over_cost += 1,
            PruneReason::NoPrice => self.no_price += 1,
        }
    }

    /// Every pruned candidate.
    pub fn total(&self) -> usize {
        self.slack
            + self.over_extension
            + self.over_load
            + self.rod_height
            + self.no_convergence
            + self.dominated
            + self.over_cost
            + self.no_price
    }
}

/// Feasible designs that break a strength limit in the static check, by limit.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StrengthFailures {
    /// Below the minimum static safety factor.
    pub static_strength: usize,
    /// Below the minimum fatigue safety factor.
    pub fatigue: usize,
    /// Shorter estimated life than the duty needs.
    pub cycle_life: usize,
}

impl StrengthFailures {
    fn add(&mut self, limits: &[StrengthLimit]) {
        for l in limits {
            match l {
                StrengthLimit::StaticStrength => self.static_strength += 1,
                StrengthLimit::Fatigue => self.fatigue += 1,
                StrengthLimit::CycleLife => self.cycle_life += 1,
            }
        }
    }
}

/// The best `capacity` designs seen so far, best first.
#[derive(Debug, Clone, Default)]
struct TopN {
    capacity: usize,
    items: Vec<RankedDesign>,
}

impl TopN {
    fn new(capacity: usize) -> TopN {
        TopN {
            capacity,
            items: Vec::with_capacity(capacity.min(1024) + 1),
        }
    }

    fn push(&mut self, d: RankedDesign) {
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

    /// The objective a design must beat to enter: the worst kept, once full; +∞ before.
    /// The objective a candidate must beat to enter: that of the worst kept design, once the
    /// list is full of designs within the strength limits. A design failing them ranks after
    /// every passing one, so until then nothing can be skipped.
    fn threshold(&self) -> f64 {
        match self.items.last() {
            Some(worst)
                if self.items.len() >= self.capacity && worst.strength_violations.is_empty() =>
            {
                worst.assessment.objective_nm
            }
            _ => f64::INFINITY,
        }
    }
}

/// What a sweep found.
#[derive(Debug, Clone)]
pub struct SweepResult {
    /// The best designs, best first.
    pub designs: Vec<RankedDesign>,
    /// Candidates pruned, by reason.
    pub pruned: PruneCounts,
    /// Candidates tried (parts × counts).
    pub candidates: usize,
    /// How many were feasible.
    pub feasible: usize,
    /// The ideal continuous design: what a custom spring would achieve (outside the ranking).
    pub ideal: Option<IdealDesign>,
    /// Feasible designs failing a strength limit, by limit.
    pub strength_failures: StrengthFailures,
    /// The design with the lowest objective among those failing a strength limit.
    pub best_failing: Option<RankedDesign>,
    /// The yield's target (N·m).
    pub target_residual_nm: f64,
    /// How the Nelder–Mead runs of the polish, the tuned search, the split and the ideal
    /// reference ended.
    pub polish: PolishCounts,
}

/// The better of two strength-failing designs (the search's total order).
fn better(a: Option<RankedDesign>, b: Option<RankedDesign>) -> Option<RankedDesign> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if b.key_cmp(&a) == Ordering::Less {
            b
        } else {
            a
        }),
        (a, b) => a.or(b),
    }
}

/// One candidate end to end, every basin polished: the scan, the polish and the
/// independent assessment.
pub fn run_candidate(
    ctx: &SearchContext,
    part: &SpringPart,
    count: SpringCount,
) -> Result<RankedDesign, PruneReason> {
    let stiffness = count.total() as f64 * part.rating.rate;
    let x = candidate::explore(ctx, &part.rating, stiffness)?;
    match candidate::settle_strong(ctx, part, count, &x, f64::INFINITY) {
        candidate::Outcome::Design(d) => Ok(*d),
        candidate::Outcome::Pruned(r) => Err(r),
        candidate::Outcome::Dominated => Err(PruneReason::NoConvergence),
    }
}

/// Why `count` springs of `part` break the cost limit, if they do: over `max_cost_usd` at the
/// catalog's package prices, or no price to tell.
fn over_budget(
    part: &SpringPart,
    count: SpringCount,
    max_cost_usd: Option<f64>,
) -> Option<PruneReason> {
    let max = max_cost_usd?;
    match &part.price {
        None => Some(PruneReason::NoPrice),
        Some(p) if p.cost_usd(count.total()) > max => Some(PruneReason::OverCost),
        Some(_) => None,
    }
}

/// The stress check of `part` over the static force range of `usage`, and the strength limits
/// it breaks; nothing without wire data.
pub(crate) fn strength(
    problem: &SearchProblem,
    part: &SpringPart,
    usage: &Usage,
) -> (Option<SpringStress>, Vec<StrengthLimit>) {
    let rating = &part.rating;
    let Some(body) = part.body else {
        return (None, Vec::new());
    };
    let f_min = rating.initial_tension + rating.rate * usage.extension_min_m;
    let stress = spring_life::check(&body, problem.materials, rating, f_min, usage.force_max_n);
    let limits = problem.strength.broken(&stress);
    (Some(stress), limits)
}

/// The strength limits of `problem` as bounds on the force range of one spring of `part`
/// (MODEL.md (S12)–(S15)); none without wire data.
pub(crate) fn force_bounds(problem: &SearchProblem, part: &SpringPart) -> Vec<ForceBound> {
    part.body.map_or_else(Vec::new, |body| {
        spring_life::force_bounds(&body, problem.materials, &problem.strength)
    })
}

/// Search the whole catalog; `Err(Cancelled)` if `hooks.cancelled` said stop.
///
/// Two phases. The scan ([`candidate::explore`]) runs on every candidate in parallel and gives
/// each a lower bound of its flexible objective. Then the candidates are polished in the order
/// of their bounds (ties by vendor, part number, count: the catalog's record order does not
/// matter), `config.batch` at a time in parallel; a candidate whose bound exceeds the objective
/// the top N reached before its batch is skipped as dominated, and once a batch's first bound
/// does, every later one is.
pub fn sweep(
    problem: &SearchProblem,
    catalog: &Catalog,
    hooks: &Hooks,
) -> Result<SweepResult, Cancelled> {
    let ctx = SearchContext::new(problem);
    let config = problem.config;
    // With independent geometry every two-spring candidate is split as it is settled, so the
    // top N is that of the split designs, as `--top all` has it (docs/SEARCH.md, step 7).
    let splits = |count: SpringCount| problem.bounds.independent_geometry && count.per_side == 2;
    let counts: Vec<SpringCount> = problem.bounds.counts().collect();
    let explored: Vec<Option<Vec<_>>> = catalog
        .parts
        .par_iter()
        .map(|part| {
            if (hooks.cancelled)() {
                return None;
            }
            let r: Vec<_> = counts
                .iter()
                .map(|&count| {
                    over_budget(part, count, config.max_cost_usd).map_or_else(
                        || {
                            let k = count.total() as f64 * part.rating.rate;
                            candidate::explore(&ctx, &part.rating, k)
                        },
                        Err,
                    )
                })
                .collect();
            (hooks.tick)();
            Some(r)
        })
        .collect();
    if (hooks.cancelled)() {
        return Err(Cancelled);
    }
    let mut pruned = PruneCounts::default();
    let mut queue = Vec::new();
    for (part, per_count) in catalog.parts.iter().zip(explored) {
        for (&count, x) in counts.iter().zip(per_count.into_iter().flatten()) {
            match x {
                Ok(x) => queue.push((x.lower_bound(), part, count, x)),
                Err(r) => pruned.add(r),
            }
        }
    }
    // A split's design is bounded by the split's bound, not the shared design's.
    queue.par_iter_mut().for_each(|(key, part, count, x)| {
        if splits(*count) && !(hooks.cancelled)() {
            *key = split_bound::split_lower_bound(&ctx, &part.rating, x);
        }
    });
    queue.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then_with(|| a.1.vendor.cmp(&b.1.vendor))
            .then_with(|| a.1.part_number.cmp(&b.1.part_number))
            .then_with(|| a.2.cmp(&b.2))
    });
    let tuned = config.rank_by == RankBy::Tuned;
    let pool = if tuned {
        config
            .top
            .saturating_mul(config.tuned_pool)
            .max(config.top.saturating_add(20))
    } else {
        config.top
    };
    let mut top = TopN::new(pool);
    let mut feasible = 0;
    let mut strength_failures = StrengthFailures::default();
    let mut best_failing: Option<RankedDesign> = None;
    for batch in queue.chunks(config.batch.max(1)) {
        if (hooks.cancelled)() {
            return Err(Cancelled);
        }
        let threshold = if config.prune_dominated {
            top.threshold()
        } else {
            f64::INFINITY
        };
        if batch[0].0 > threshold {
            pruned.dominated += batch.len();
            continue;
        }
        let outcomes: Vec<_> = batch
            .par_iter()
            .map(|(lb, part, count, x)| {
                if *lb > threshold {
                    candidate::Outcome::Dominated
                } else if splits(*count) {
                    // The shared design the split starts from, whatever the threshold, as
                    // `--top all` polishes it.
                    candidate::settle_strong(&ctx, part, *count, x, f64::INFINITY)
                } else {
                    candidate::settle_strong(&ctx, part, *count, x, threshold)
                }
            })
            .collect();
        // The splits of the batch's shared designs, in parallel.
        let outcomes: Vec<_> = outcomes
            .into_par_iter()
            .zip(batch)
            .map(|(o, (_, part, count, _))| match o {
                candidate::Outcome::Design(d) if splits(*count) => {
                    let split = independent::split(&ctx, part, &d).map(Box::new);
                    (candidate::Outcome::Design(d), split)
                }
                o => (o, None),
            })
            .collect();
        for (o, split) in outcomes {
            match o {
                candidate::Outcome::Design(d) => {
                    feasible += 1;
                    if !d.strength_violations.is_empty() {
                        strength_failures.add(&d.strength_violations);
                        best_failing = better(best_failing.take(), Some((*d).clone()));
                    }
                    top.push(*split.unwrap_or(d));
                }
                candidate::Outcome::Dominated => pruned.dominated += 1,
                candidate::Outcome::Pruned(r) => pruned.add(r),
            }
        }
    }
    if (hooks.cancelled)() {
        return Err(Cancelled);
    }
    let mut designs = top.items;
    if tuned {
        let coarse = problem.adjuster(config.coarse_step_deg);
        let fine = problem.adjuster(config.tuning_step_deg);
        let corners = problem.tolerances.corners();
        let others = problem.other_payload_adjusters(config.coarse_step_deg);
        let how = robust::RobustSearch {
            adjuster: &coarse,
            corners: &corners,
            others: &others,
        };
        let moved: Vec<(RankedDesign, Option<f64>)> = designs
            .into_par_iter()
            .map(|d| match catalog.find(Some(&d.vendor), &d.part_number) {
                Some(part) => {
                    let (d, cost) = robust::tuned(&ctx, &how, part, d);
                    (d, Some(cost))
                }
                None => (d, None),
            })
            .collect();
        designs = robust::tune_corners(&fine, &problem.tolerances, moved, config.top);
        designs.sort_by(|a, b| a.tuned_cmp(b));
        designs.truncate(config.top);
        let ys = problem.yield_settings();
        let yields: Vec<f64> = designs
            .par_iter()
            .map(|d| adjuster::yield_percent(&coarse, &d.mechanism, &problem.tolerances, &ys))
            .collect();
        for (d, y) in designs.iter_mut().zip(yields) {
            if let Some(r) = d.robustness.as_mut() {
                r.yield_percent = y;
            }
        }
    }
    // The ideal reference has no wire: seed it with the lowest objectives, whatever their
    // strength.
    let mut by_objective: Vec<&RankedDesign> =
        designs.iter().chain(best_failing.as_ref()).collect();
    by_objective.sort_by(|a, b| {
        a.assessment
            .objective_nm
            .total_cmp(&b.assessment.objective_nm)
    });
    let seeds: Vec<_> = by_objective
        .into_iter()
        .take(problem.config.ideal_seeds)
        .map(|d| d.mechanism.spring())
        .collect();
    let ideal = ideal_design(&ctx, &seeds);
    Ok(SweepResult {
        ideal,
        polish: ctx.polish.counts(),
        designs,
        pruned,
        candidates: catalog.parts.len() * counts.len(),
        feasible,
        strength_failures,
        best_failing,
        target_residual_nm: problem.target_residual_nm(),
    })
}
