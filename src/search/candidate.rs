//! One spring choice (part × count) through the search: the global scan of (l1, l_s) with the
//! pre-extension solved by the convex stage at every point ([`explore`]), then the polish of its
//! best basins on the flexible statics and the check of the limits with the actual deflection
//! ([`settle`]).

use argmin::core::{CostFunction, Error as ArgminError};

use crate::catalog::SpringPart;
use crate::mechanism::{SpringCount, SpringLimit, SpringRating};
use crate::model::Spring;

use super::capped::{minimise_capped, CappedCost};
use super::context::SearchContext;
use super::nelder_mead::{simplex, Minimum, Run, Stage};
use super::objective::{Geometry, Objective};
pub use super::outcome::PruneReason;
pub(crate) use super::outcome::{
    finish_mechanism, finish_within, mechanism, Basin, Exploration, Outcome,
};
use super::refine::{polish, window_at, window_on, Polish, INFEASIBLE, PENALTY};
use super::terms::{fill_rows, terms_into, terms_on, Term};
use super::window::PreExtensionWindow;
use crate::spring_life::ForceBound;

/// The convex stage at a fixed (l1, l_s): the residual is affine in e, r_k(e) = a_k + b_k e,
/// and e is found exactly inside the pre-extension window.
///
/// The residual is the coupling torque (A) with the link's deflection to first order: the
/// bending moment at B is Γa = b_g cos θt (eq (B), static), the tip and attachment chords follow
/// from (8) and (7) with the residual Γcoup itself neglected there (it is what the search drives
/// to zero), θt = θm + c8 (λ − 2) Γa and θa = θm − c7 Γa (θt iterated to its fixed point), and
/// F_eff = K (1 + e/d(θa)) (l1 sin(θm − θa) + l_s cos θm − x_A sin θm), affine in e. With
/// EI → ∞ and x_A = 0 it is the rigid-arm residual cos θ [l g (m + m_lg1) − K l1 l_s −
/// K e l1 l_s/d].
#[derive(Debug, Clone, Copy)]
pub(crate) struct ConvexStage<'c, 'a> {
    /// The sweep's shared data.
    pub ctx: &'c SearchContext<'a>,
    /// The part.
    pub rating: SpringRating,
    /// The strength limits its window keeps (none when empty; MODEL.md (S16)).
    pub strength: &'c [ForceBound],
    /// K (N/m).
    pub stiffness: f64,
}

/// The convex stage's answer at one (l1, l_s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ConvexPoint {
    /// The optimal e (m); NaN when the window is closed.
    pub pre_extension: f64,
    /// The objective at it (N·m); +∞ when the window is closed.
    pub value: f64,
    /// The window's width (m); negative when closed.
    pub width: f64,
    /// The limit that closes the window from above.
    pub binding: SpringLimit,
}

impl ConvexStage<'_, '_> {
    /// The rows' l1-only terms, one per pose × weighted payload.
    pub(crate) fn terms(&self, l1: f64) -> Vec<Term> {
        terms_on(
            self.ctx.problem.platform,
            &self.ctx.coarse.payloads,
            &self.ctx.lp_poses,
            l1,
        )
    }

    /// The convex stage at (l1, l_s, x_A) in its window `w`, with `terms` = `self.terms(l1)`.
    pub(crate) fn solve_in(
        &self,
        w: PreExtensionWindow,
        at: (f64, f64, f64),
        terms: &[Term],
        rows: &mut Vec<(f64, f64)>,
    ) -> ConvexPoint {
        if !w.is_open() {
            return ConvexPoint {
                pre_extension: f64::NAN,
                value: f64::INFINITY,
                width: w.width(),
                binding: w.binding,
            };
        }
        fill_rows(terms, at, self.stiffness, rows);
        let (e, value) = minimise_1d(self.ctx.problem.config.objective, rows, w.lo, w.hi);
        ConvexPoint {
            pre_extension: e,
            value,
            width: w.width(),
            binding: w.binding,
        }
    }

    /// The convex stage at (l1, l_s, x_A).
    pub(crate) fn at(&self, at: (f64, f64, f64)) -> ConvexPoint {
        // Nelder–Mead calls this hundreds of times per candidate: reuse the buffers.
        type Buffers = (Vec<Term>, Vec<(f64, f64)>);
        thread_local! {
            static SCRATCH: std::cell::RefCell<Buffers> =
                const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
        }
        let w = window_at(self.ctx, &self.rating, self.strength, at, (0.0, 0.0));
        if !w.is_open() {
            // The terms are not needed: solve_in's answer without them.
            return self.solve_in(w, at, &[], &mut Vec::new());
        }
        SCRATCH.with_borrow_mut(|(terms, rows)| {
            terms_into(
                self.ctx.problem.platform,
                &self.ctx.coarse.payloads,
                &self.ctx.lp_poses,
                at.0,
                terms,
            );
            self.solve_in(w, at, terms, rows)
        })
    }

    /// β at (l1, l_s, e): the largest, over the rows, of how much the Γcoup left out of (7)
    /// and (8) moves Γcoup back per unit of Γcoup: through θt, (8), a_g |sin θt| c8 |λ² − 3λ|;
    /// through θa, (7), a_f |∂F_eff/∂θa| 2 c7.
    pub(crate) fn beta(&self, (l1, l_s, anchor_x): (f64, f64, f64), e: f64) -> f64 {
        let spring = Spring {
            stiffness: self.stiffness,
            l1,
            l_s,
            anchor_x,
            second: None,
            pre_extension: e,
        };
        self.terms(l1)
            .iter()
            .map(|t| {
                let (_, df) = spring.effective_force(t.theta_m, t.theta_a);
                t.beta_t + t.a_f * df.abs() * 2.0 * t.c7
            })
            .fold(0.0, f64::max)
    }
}

/// min over e ∈ [lo, hi] of the objective of the rows: (argmin, value), e to 1e-13 of the
/// window.
pub(crate) fn minimise_1d(
    objective: Objective,
    rows: &[(f64, f64)],
    lo: f64,
    hi: f64,
) -> (f64, f64) {
    minimise_1d_to(objective, rows, lo, hi, 1e-13 * (1.0 + hi - lo))
}

/// [`minimise_1d`] with the max objective's bracket stopped once it is `tol` (m)
/// wide (the least-squares e is exact).
pub(crate) fn minimise_1d_to(
    objective: Objective,
    rows: &[(f64, f64)],
    lo: f64,
    hi: f64,
    tol: f64,
) -> (f64, f64) {
    match objective {
        Objective::Max => minimax_1d(rows, lo, hi, tol),
        Objective::Rms => least_squares_1d(rows, lo, hi),
    }
}

/// The objective of the rows at e.
pub(crate) fn value_1d(objective: Objective, rows: &[(f64, f64)], e: f64) -> f64 {
    match objective {
        Objective::Max => max_abs(rows, e),
        Objective::Rms => {
            let ss: f64 = rows.iter().map(|r| (r.0 + r.1 * e).powi(2)).sum();
            (ss / rows.len().max(1) as f64).sqrt()
        }
    }
}

/// max_k |a_k + b_k e| (0 for no rows; NaN rows are ignored): four lanes, so the compiler can
/// vectorise it (a maximum is exact, so the lanes change nothing).
fn max_abs(rows: &[(f64, f64)], e: f64) -> f64 {
    let mut lanes = [0.0f64; 4];
    let mut chunks = rows.chunks_exact(4);
    for c in &mut chunks {
        for (lane, &(a, b)) in lanes.iter_mut().zip(c) {
            let r = (a + b * e).abs();
            *lane = if r > *lane { r } else { *lane };
        }
    }
    let mut worst = lanes[0].max(lanes[1]).max(lanes[2].max(lanes[3]));
    for &(a, b) in chunks.remainder() {
        let r = (a + b * e).abs();
        worst = if r > worst { r } else { worst };
    }
    worst
}

/// The convex function F(e) = max_k |a_k + b_k e| at e: its value, and the smallest and largest
/// slope of the rows that reach it (its subdifferential is [smallest, largest]); NaN rows are
/// ignored, and a row within 1e-13 of the value (relative to the rows' size) counts as reaching it.
fn support(rows: &[(f64, f64)], e: f64) -> (f64, f64, f64) {
    let (mut f, mut scale) = (0.0f64, 0.0f64);
    for &(a, b) in rows {
        let r = (a + b * e).abs();
        f = if r > f { r } else { f };
        scale = scale.max(a.abs() + (b * e).abs());
    }
    let floor = f - 1e-13 * scale;
    let (mut g_min, mut g_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(a, b) in rows {
        let r = a + b * e;
        if r.abs() >= floor {
            // |r| has slope sign(r)·b; at r = 0 both.
            let (s0, s1) = if r > 0.0 {
                (b, b)
            } else if r < 0.0 {
                (-b, -b)
            } else {
                (-b.abs(), b.abs())
            };
            g_min = g_min.min(s0);
            g_max = g_max.max(s1);
        }
    }
    if g_min > g_max {
        (g_min, g_max) = (0.0, 0.0);
    }
    (f, g_min, g_max)
}

/// min over e ∈ [lo, hi] of F(e) = max_k |a_k + b_k e|, exactly: F is convex and piecewise
/// linear, so a cutting-plane bracket [l, h] with F falling at l and rising at h. The lines of
/// F at the two ends meet at x; F lies above both, so F(x) on them is the minimum, and 0 in
/// F's subdifferential at x means the same; otherwise x replaces the end on its side with a new
/// line of F. Each step brings in a line not met before, so it ends after at most 2n steps (2–4
/// on the convex stage's rows, against about 50 of a bisection); it also ends once the bracket
/// is `tol` wide (m).
fn minimax_1d(rows: &[(f64, f64)], lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    // (Written so that a NaN bracket also ends here.)
    if (hi - lo).partial_cmp(&tol) != Some(std::cmp::Ordering::Greater) {
        let e = 0.5 * (lo + hi);
        return (e, support(rows, e).0);
    }
    let (f_lo, _, g_lo) = support(rows, lo);
    if g_lo >= 0.0 {
        return (lo, f_lo);
    }
    let (f_hi, g_hi, _) = support(rows, hi);
    if g_hi <= 0.0 {
        return (hi, f_hi);
    }
    // The ends: (e, F(e), slope of F's line there), falling at l, rising at h.
    let (mut l, mut h) = ((lo, f_lo, g_lo), (hi, f_hi, g_hi));
    for _ in 0..64 {
        if h.0 - l.0 <= tol {
            break;
        }
        let x = (h.1 - l.1 + l.2 * l.0 - h.2 * h.0) / (l.2 - h.2);
        if !(x > l.0 && x < h.0) {
            break;
        }
        let model = (l.1 + l.2 * (x - l.0)).max(h.1 + h.2 * (x - h.0));
        let (f, g_min, g_max) = support(rows, x);
        if f <= model || (g_min <= 0.0 && g_max >= 0.0) {
            return (x, f);
        }
        if g_max < 0.0 {
            l = (x, f, g_max);
        } else {
            h = (x, f, g_min);
        }
    }
    if h.1 < l.1 {
        (h.0, h.1)
    } else {
        (l.0, l.1)
    }
}

/// min over e ∈ [lo, hi] of the RMS of a_k + b_k e: the least-squares e, clamped.
fn least_squares_1d(rows: &[(f64, f64)], lo: f64, hi: f64) -> (f64, f64) {
    let (ab, bb) = rows
        .iter()
        .fold((0.0, 0.0), |(ab, bb), r| (ab + r.0 * r.1, bb + r.1 * r.1));
    let e = if bb > 0.0 { -ab / bb } else { lo }.clamp(lo, hi);
    let ss: f64 = rows.iter().map(|r| (r.0 + r.1 * e).powi(2)).sum();
    (e, (ss / rows.len().max(1) as f64).sqrt())
}

/// The convex stage as a cost over (l1, l_s), for the basins' Nelder–Mead.
impl CostFunction for ConvexStage<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Self::Param) -> Result<f64, ArgminError> {
        Ok(self.cost_capped(p, f64::INFINITY))
    }
}

/// The same cost for [`minimise_capped`] (argmin's method without its bookkeeping): the cap is
/// not used, every point is solved whole.
impl CappedCost for ConvexStage<'_, '_> {
    fn cost_capped(&self, p: &[f64], _cap: f64) -> f64 {
        let b = self.ctx.problem.bounds;
        let l1 = p[0].clamp(b.l1.0, b.l1.1);
        let l_s = p[1].clamp(b.l_s.0, b.l_s.1);
        let x = p
            .get(2)
            .map_or(b.anchor_x.0, |x| x.clamp(b.anchor_x.0, b.anchor_x.1));
        let mut penalty = PENALTY * ((p[0] - l1).abs() + (p[1] - l_s).abs());
        if let Some(px) = p.get(2) {
            penalty += PENALTY * (px - x).abs();
        }
        let c = self.at((l1, l_s, x));
        if c.value.is_finite() {
            c.value + penalty
        } else {
            INFEASIBLE + penalty - PENALTY * c.width.max(-1.0)
        }
    }
}

/// A lower bound of the flexible objective near a convex-stage point of value `value` and
/// sensitivity `beta`.
///
/// Pointwise, the flexible Γcoup differs from the convex stage's first-order one only through
/// the residual Γcoup it neglects in (7) and (8); to first order in the compliance that moves
/// Γcoup by at most β |Γcoup| (β of [`ConvexStage`], about 0.02 on cambera2018). So at any
/// design |Γflex| ≥ |Γconvex|/(1 + β), and the convex stage minimises over e exactly, on a
/// subset of the scoring poses (the worst case over a subset is never larger). The bound uses
/// (1 + safety·β), `SearchConfig::bound_safety` = 2 for the terms of second order and for β
/// varying across the basin, and 1e-9 N·m for rounding. It is tested against the polished
/// optimum of every feasible candidate of cambera2018 (tests/integration/sweep.rs).
pub(crate) fn lower_bound(value: f64, beta: f64, safety: f64) -> f64 {
    (value / (1.0 + safety * beta) - 1e-9).max(0.0)
}

/// The global scan: the convex stage on an n × n grid of (l1, l_s) over the bounds (× the
/// anchor offsets when x_A is searched; both ends included, so the thin strips along
/// l1 = l1_min and l_s = l_s_min where the usable extension binds are sampled), the best
/// distinct points (the best of each side of l1 = l_s among them: the mirror basins), each
/// polished by Nelder–Mead on the convex stage.
pub fn explore(
    ctx: &SearchContext,
    rating: &SpringRating,
    stiffness: f64,
) -> Result<Exploration, PruneReason> {
    explore_within(ctx, rating, &[], stiffness)
}

/// [`explore`] inside the window the strength limits `strength` leave (MODEL.md (S16)).
pub(crate) fn explore_within(
    ctx: &SearchContext,
    rating: &SpringRating,
    strength: &[ForceBound],
    stiffness: f64,
) -> Result<Exploration, PruneReason> {
    let config = ctx.problem.config;
    let stage = ConvexStage {
        ctx,
        rating: *rating,
        strength,
        stiffness,
    };
    let l1s: Vec<f64> = ctx.scan_l1.iter().map(|(l1, _)| *l1).collect();
    let (lss, xs) = (&ctx.scan_l_s, &ctx.scan_x);
    let mut geometry = ctx.scan_geometry.iter();
    let mut open = Vec::new();
    let mut widest: Option<(f64, SpringLimit)> = None;
    let mut rows = Vec::new();
    for (i, (l1, terms)) in ctx.scan_l1.iter().enumerate() {
        let l1 = *l1;
        for (j, &l_s) in lss.iter().enumerate() {
            for (k, &x) in xs.iter().enumerate() {
                // The part-independent geometry of the point, in the order it was made.
                let Some(point) = geometry.next() else {
                    continue;
                };
                let w = window_on(ctx, rating, strength, point, (0.0, 0.0));
                let c = stage.solve_in(w, (l1, l_s, x), terms, &mut rows);
                if c.value.is_finite() {
                    open.push((c.value, [i, j, k], c));
                } else if widest.is_none_or(|(w, _)| c.width > w) {
                    widest = Some((c.width, c.binding));
                }
            }
        }
    }
    if open.is_empty() {
        return Err(PruneReason::Violates(
            widest.map_or(SpringLimit::OverExtension, |w| w.1),
        ));
    }
    open.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    // Distinct basins: at least two grid cells apart; then the best of each mirror side.
    let apart = |a: [usize; 3], b: [usize; 3]| (0..3).any(|d| a[d].abs_diff(b[d]) >= 2);
    let mut picked: Vec<([usize; 3], ConvexPoint)> = Vec::new();
    let basins = if super::direct::applies(ctx) {
        config.basins.max(super::direct::BASINS)
    } else {
        config.basins
    };
    for &(_, at, c) in &open {
        if picked.len() >= basins {
            break;
        }
        if picked.iter().all(|&(p, _)| apart(p, at)) {
            picked.push((at, c));
        }
    }
    for side in [true, false] {
        let on_side = |at: [usize; 3]| (l1s[at[0]] <= lss[at[1]]) == side;
        if !picked.iter().any(|&(at, _)| on_side(at)) {
            if let Some(&(_, at, c)) = open.iter().find(|o| on_side(o.1)) {
                picked.push((at, c));
            }
        }
    }
    let point = |at: [usize; 3]| (l1s[at[0]], lss[at[1]], xs[at[2]]);
    let mut basins: Vec<Basin> = picked
        .into_iter()
        .map(|(at, c0)| {
            let p0 = point(at);
            let (q, c) = polish_on_stage(&stage, p0, c0);
            // The bound covers the basin: β at its scanned point and at its polished point.
            let beta = stage
                .beta(q, c.pre_extension)
                .max(stage.beta(p0, c0.pre_extension));
            Basin {
                geometry: Geometry {
                    l1: q.0,
                    l_s: q.1,
                    anchor_x: q.2,
                    pre_extension: c.pre_extension,
                },
                value: c.value,
                lower_bound: lower_bound(c.value, beta, config.bound_safety),
            }
        })
        .collect();
    basins.sort_by(|x, y| x.value.total_cmp(&y.value));
    Ok(Exploration { stiffness, basins })
}

/// Nelder–Mead on the convex stage from a scanned point `p0` (value `c0`) over (l1, l_s) and,
/// when it is searched, x_A; the better of the two.
fn polish_on_stage(
    stage: &ConvexStage,
    p0: (f64, f64, f64),
    c0: ConvexPoint,
) -> ((f64, f64, f64), ConvexPoint) {
    let config = stage.ctx.problem.config;
    let b = stage.ctx.problem.bounds;
    let (start, upper) = if b.anchor_x_free() {
        (vec![p0.0, p0.1, p0.2], vec![b.l1.1, b.l_s.1, b.anchor_x.1])
    } else {
        (vec![p0.0, p0.1], vec![b.l1.1, b.l_s.1])
    };
    let steps = if super::direct::applies(stage.ctx) {
        super::direct::scan_steps(stage.ctx, start.len())
    } else {
        vec![config.refine_step_m; start.len()]
    };
    let run = Run {
        tolerance: config.proxy_tolerance_nm,
        max_iterations: if super::direct::applies(stage.ctx) {
            super::direct::SCAN_ITERATIONS
        } else {
            config.proxy_iterations
        },
        capped_by_design: false,
        stage: Stage::Scan,
    };
    let tally = &stage.ctx.polish;
    if let Ok(Minimum {
        param: p, cost: v, ..
    }) = minimise_capped(stage, simplex(&start, &steps, &upper), run, tally)
    {
        if v < c0.value {
            let q = (
                p[0].clamp(b.l1.0, b.l1.1),
                p[1].clamp(b.l_s.0, b.l_s.1),
                p.get(2)
                    .map_or(b.anchor_x.0, |x| x.clamp(b.anchor_x.0, b.anchor_x.1)),
            );
            let c = stage.at(q);
            if c.value <= c0.value {
                return (q, c);
            }
        }
    }
    (p0, c0)
}

/// Polish the basins of `x` whose bound is below `threshold` (the objective the top N already
/// reach, +∞ while it is not full): on the coarse grid from each, then on the scoring grid from
/// the best; then the limits with the actual deflection.
pub(crate) fn settle(
    ctx: &SearchContext,
    part: &SpringPart,
    count: SpringCount,
    x: &Exploration,
    threshold: f64,
) -> Outcome {
    settle_within(ctx, part, count, x, threshold, &[])
}

/// [`settle`] inside the window the strength limits `strength` leave (MODEL.md (S16)); `x`
/// the scan of that window. The direct kind's is its constrained polish (SLP), with the
/// strength limits among its constraints.
pub(crate) fn settle_within(
    ctx: &SearchContext,
    part: &SpringPart,
    count: SpringCount,
    x: &Exploration,
    threshold: f64,
    strength: &[ForceBound],
) -> Outcome {
    if super::direct::applies(ctx) {
        return super::direct::settle(ctx, part, count, x, threshold, strength);
    }
    let config = ctx.problem.config;
    let rating = part.rating;
    let coarse = Polish {
        evaluator: &ctx.coarse,
        scales: &[1.0, config.restart_scale],
        iterations: config.refine_iterations,
        room: (0.0, 0.0),
        strength,
    };
    let mut best: Option<super::refine::Refinement> = None;
    let mut tried = false;
    for basin in &x.basins {
        // Skip a basin that cannot beat the top N, nor (to within the coarse grid's gap) this
        // candidate's best basin so far.
        let limit = best.map_or(threshold, |b| threshold.min(b.value));
        if basin.lower_bound > limit {
            continue;
        }
        tried = true;
        if let Some(r) = polish(ctx, &rating, x.stiffness, basin.geometry, &coarse) {
            if best.is_none_or(|b| r.value < b.value) {
                best = Some(r);
            }
        }
    }
    if !tried {
        return Outcome::Dominated;
    }
    let Some(best) = best else {
        return Outcome::Pruned(PruneReason::NoConvergence);
    };
    // The coarse grid is a subset of the scoring grid: the scoring objective is at least this.
    if best.value > threshold {
        return Outcome::Dominated;
    }
    let full = Polish {
        evaluator: &ctx.full,
        scales: &[config.final_scale],
        iterations: config.final_iterations,
        room: (0.0, 0.0),
        strength,
    };
    let geometry = polish(ctx, &rating, x.stiffness, best.geometry, &full)
        .map_or(best.geometry, |r| r.geometry);
    match finish_within(ctx, part, mechanism(ctx, part, count, geometry), strength) {
        Ok(d) => Outcome::Design(Box::new(d)),
        Err(r) => Outcome::Pruned(r),
    }
}

/// [`settle`], and when its design breaks a strength limit, the search again inside the window
/// the strength limits leave (MODEL.md (S16)): the best geometry that passes every check. The
/// design that breaks them is kept (the part is named as failing) only when no point of that
/// scan has an open window, or its polish finds no passing design. Designs that pass at their
/// unconstrained optimum are the constrained optimum too, and are not searched again.
pub(crate) fn settle_strong(
    ctx: &SearchContext,
    part: &SpringPart,
    count: SpringCount,
    x: &Exploration,
    threshold: f64,
) -> Outcome {
    let first = settle(ctx, part, count, x, threshold);
    let Outcome::Design(d) = &first else {
        return first;
    };
    if d.strength_violations.is_empty() {
        return first;
    }
    let strength = super::force_bounds(ctx.problem, part);
    if strength.is_empty() {
        return first;
    }
    let Ok(y) = explore_within(ctx, &part.rating, &strength, x.stiffness) else {
        return first;
    };
    match settle_within(ctx, part, count, &y, threshold, &strength) {
        Outcome::Design(s) if s.strength_violations.is_empty() => Outcome::Design(s),
        Outcome::Dominated => Outcome::Dominated,
        _ => first,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The exact minimum of max_k |a_k + b_k e| on [lo, hi], independently: a piecewise linear
    /// function's minimum lies at an end or where two of its lines ±(a_k + b_k e) cross.
    fn brute_force(rows: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
        let f = |e: f64| {
            rows.iter()
                .map(|&(a, b)| (a + b * e).abs())
                .fold(0.0, f64::max)
        };
        let mut best = f(lo).min(f(hi));
        for (j, &(a1, b1)) in rows.iter().enumerate() {
            for &(a2, b2) in &rows[j + 1..] {
                for (a, b) in [(a2, b2), (-a2, -b2)] {
                    if b1 != b {
                        let e = (a - a1) / (b1 - b);
                        if (lo..=hi).contains(&e) {
                            best = best.min(f(e));
                        }
                    }
                }
            }
            if b1 != 0.0 {
                let e = -a1 / b1;
                if (lo..=hi).contains(&e) {
                    best = best.min(f(e));
                }
            }
        }
        best
    }

    #[test]
    fn the_cutting_plane_minimax_is_the_exact_minimum() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for case in 0..20_000 {
            let n = 1 + case % 40;
            // Residual rows like the convex stage's: a cos θ gravity term, a spring term in e.
            let rows: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let th = 1.5 + 3.0 * k as f64 / n as f64;
                    let c = th.cos();
                    (
                        c * rng.random_range(-50.0..50.0),
                        c * rng.random_range(-400.0..400.0),
                    )
                })
                .collect();
            let (lo, hi) = (rng.random_range(-0.3..0.0), rng.random_range(0.0..0.3));
            let exact = brute_force(&rows, lo, hi);
            let scale = rows
                .iter()
                .map(|&(a, b)| a.abs() + b.abs() * 0.3)
                .fold(0.0, f64::max);
            let (e, v) = minimax_1d(&rows, lo, hi, 1e-13 * (1.0 + hi - lo));
            assert!((lo..=hi).contains(&e), "{case}");
            assert_eq!(v, support(&rows, e).0, "{case}");
            assert!((v - exact).abs() <= 1e-12 * scale, "{case}: {v} {exact}");
            // The tuning's looser bracket ends no worse than 1e-7 m of slope away.
            let (_, v7) = minimax_1d(&rows, lo, hi, 1e-7);
            assert!(v7 - exact <= 1e-7 * scale / 0.3 + 1e-12 * scale, "{case}");
        }
    }
}
