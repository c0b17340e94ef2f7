//! The search for the tuned objective: a candidate's geometry moved from its nominal optimum to
//! where the worst corner of the tolerance box, tuned, is best (its optimum leaves room for the
//! corners, so it is generally not the nominal one), then its corners tuned on the flexible
//! statics. The cost, on the convex stage, is max(m, min(o, 2m)) with m = max(worst tuned
//! corner, exact build at the nominal setting) and o the worst other payload re-tuned alone,
//! plus a penalty per realisation without a tuning and for how far it misses: a design the
//! builder can re-tune for each payload is preferred where that costs the tuned payload little.

use std::cell::Cell;
use std::cmp::Ordering;

use rayon::prelude::*;

use super::adjuster::{Adjuster, Worst};
use super::candidate::{finish_within, mechanism, ConvexStage};
use super::capped::{minimise_capped, CappedCost};
use super::context::{linspace, SearchContext};
use super::nelder_mead::{simplex, Run, Stage};
use super::objective::Geometry;
use super::refine::{decode_within, encode_within, simplex_axes, PENALTY};
use super::RankedDesign;
use crate::build::{Deviation, Robustness, Tolerances};
use crate::catalog::SpringPart;
use crate::mechanism::Mechanism;
use crate::spring_life::ForceBound;

/// Added per corner without an admissible tuning (N·m): far above any residual a buildable
/// design has, small enough that the simplex still sees the residual's slope.
const UNTUNABLE: f64 = 100.0;

#[derive(Clone)]
struct AdjustedCost<'c, 'a> {
    ctx: &'c SearchContext<'a>,
    adjuster: &'c Adjuster<'a>,
    corners: &'c [Deviation],
    others: &'c [Adjuster<'a>],
    base: &'c Mechanism,
    /// The strength limits the window keeps (none when empty; MODEL.md (S16)).
    strength: &'c [ForceBound],
    /// The worst corner at the last point: its group is tuned first (the cost is the same).
    lead: Cell<Option<usize>>,
}

impl AdjustedCost<'_, '_> {
    /// [l1, l_s, s] → the mechanism (e the fraction s of the nominal window, so the nominal
    /// design stays within its limits) and the clamping penalty.
    fn decode(&self, p: &[f64]) -> (Option<Mechanism>, f64) {
        let (g, penalty) = decode_within(self.ctx, &self.base.rating, self.strength, (0.0, 0.0), p);
        let m = g.map(|g| Mechanism {
            l1: g.l1,
            l_s: g.l_s,
            anchor_x: g.anchor_x,
            pre_extension: g.pre_extension,
            ..*self.base
        });
        (m, penalty)
    }

    fn encode(&self, m: &Mechanism) -> Vec<f64> {
        encode_within(
            self.ctx,
            &m.rating,
            self.strength,
            (0.0, 0.0),
            &Geometry::of(m),
        )
    }
}

impl CappedCost for AdjustedCost<'_, '_> {
    fn cost_capped(&self, p: &[f64], cap: f64) -> f64 {
        let (m, penalty) = self.decode(p);
        let Some(m) = m else {
            return UNTUNABLE * (self.corners.len() + 1) as f64 + penalty;
        };
        // The cost below with the corners tuned so far alone, the nominal build and the other
        // payloads left out, is at most the whole cost (each term is, and rounding keeps the
        // order): once it reaches the cap, the rest cannot change the decision.
        let reached = |w: Worst| {
            w.residual + UNTUNABLE * w.untunable as f64 + PENALTY * w.short + penalty >= cap
        };
        let w = self
            .adjuster
            .proxy_worst_until(&m, self.corners, self.lead.get(), &reached);
        if w.at.is_some() {
            self.lead.set(w.at);
        }
        let (worst, untunable, short) = (w.residual, w.untunable, w.short);
        if reached(w) {
            return worst + UNTUNABLE * untunable as f64 + PENALTY * short + penalty;
        }
        // The exact build at the nominal setting should be no worse than the worst tuned one:
        // then the nominal design is a design in its own right and the build sheet's settings
        // are where tuning starts.
        let nominal = self.adjuster.proxy_nominal(&m);
        // The other payloads count up to twice the tuned one's residual: where they can be
        // balanced about as well, the search prefers a geometry that does; where they cannot
        // (a fixed guide and far-apart payloads), they do not pull it from the tuned optimum.
        let main = worst.max(nominal);
        let total = |others: f64, o_untunable: usize, o_short: f64| {
            main.max(others.min(2.0 * main))
                + UNTUNABLE * (untunable + o_untunable) as f64
                + PENALTY * (short + o_short)
                + penalty
        };
        // Every other payload of the design file re-tuned on its own, as built. The cost with
        // the payloads so far is at most the whole (each term grows with them, and rounding
        // keeps the order): once it reaches the cap, the rest cannot change the decision.
        let (mut others, mut o_untunable, mut o_short) = (0.0f64, 0, 0.0);
        for t in self.others {
            let so_far = total(others, o_untunable, o_short);
            if so_far >= cap {
                return so_far;
            }
            let (w, n, sh) = t.proxy_worst(&m, &[Deviation::default()]);
            others = others.max(w);
            o_untunable += n;
            o_short += sh;
        }
        total(others, o_untunable, o_short)
    }
}

/// What the tuned search of one design needs besides the sweep's context.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RobustSearch<'c, 'a> {
    /// Tunes the corners inside the geometry search (a coarse pose grid).
    pub adjuster: &'c Adjuster<'a>,
    /// The corners of the tolerance box.
    pub corners: &'c [Deviation],
    /// One adjuster per payload outside the objective (weight 0), each for that payload alone.
    pub others: &'c [Adjuster<'a>],
}

/// Move `design`'s geometry to the optimum of the tuned objective (convex stage, Nelder–Mead
/// from the nominal optimum) and assess it nominally with the actual deflection; with the tuned
/// cost it reached (∞ when the move failed: the nominal design is kept then). A design within
/// the strength limits that the move takes past one is moved again inside the window they leave
/// (MODEL.md (S16)). Its corners are tuned after, by [`tune_corners`].
pub(crate) fn tuned(
    ctx: &SearchContext,
    how: &RobustSearch,
    part: &SpringPart,
    design: RankedDesign,
) -> (RankedDesign, f64) {
    let mut moved = tuned_move(ctx, how, part, &design, &[]);
    if design.strength_violations.is_empty()
        && moved
            .as_ref()
            .is_some_and(|(m, _)| !m.strength_violations.is_empty())
    {
        let strength = super::force_bounds(ctx.problem, part);
        moved = tuned_move(ctx, how, part, &design, &strength)
            .filter(|(m, _)| m.strength_violations.is_empty());
    }
    moved.unwrap_or((design, f64::INFINITY))
}

/// The tuned ranking's key before the search's order (see [`RankedDesign::tuned_key`]): not
/// robust and strong, corners without a tuning, the worst tuned objective over the others.
pub type TunedKey = (bool, usize, f64);

/// The tuned ranking's order of two keys.
pub fn tuned_key_cmp(a: TunedKey, b: TunedKey) -> Ordering {
    a.0.cmp(&b.0)
        .then_with(|| a.1.cmp(&b.1))
        .then_with(|| a.2.total_cmp(&b.2))
}

/// The moved designs with their corners tuned on the flexible statics (`fine`), each with the
/// tuned cost of its move (`None`: not moved, left as it is), except those shown to rank after
/// the `top` best: exact, the `top` best and their order are those of every design tuned.
///
/// The `top` designs of lowest tuned cost are tuned whole first; then the others in that order,
/// [`CUT_CHUNK`] at a time, against the cut: the key of the `top`-th best design tuned whole so
/// far. A design's corners are tuned worst first (by the convex stage), and it is dropped once
/// the key of its corners so far ranks after the cut: that key is at most its final one in each
/// part (robust only while every corner so far is, the untunable corners so far, the worst
/// tunable corner so far), so its final key ranks after the cut as well, and after the `top`
/// designs at or before it (the cut only falls as designs are added).
pub(crate) fn tune_corners(
    fine: &Adjuster,
    tolerances: &Tolerances,
    moved: Vec<(RankedDesign, Option<f64>)>,
    top: usize,
) -> Vec<RankedDesign> {
    let mut moved = moved;
    // Stable: equal costs keep the pool's order.
    moved.sort_by(|a, b| {
        let c = |x: &Option<f64>| x.unwrap_or(f64::INFINITY);
        c(&a.1).total_cmp(&c(&b.1))
    });
    let rest = moved.split_off(top.min(moved.len()));
    let tune = |(mut d, cost): (RankedDesign, Option<f64>), cut: Option<TunedKey>| {
        if cost.is_some() {
            let strong = d.strength_violations.is_empty();
            d.robustness = Some(robustness_unless(
                fine,
                &d.mechanism,
                strong,
                tolerances,
                cut,
            )?);
        }
        Some(d)
    };
    let mut designs: Vec<RankedDesign> = moved
        .into_par_iter()
        .filter_map(|x| tune(x, None))
        .collect();
    if top == 0 || designs.len() < top {
        return designs;
    }
    // A few at a time, the cut lowered by each: which they are does not depend on the threads.
    let mut rest = rest.into_iter();
    loop {
        let chunk: Vec<_> = rest.by_ref().take(CUT_CHUNK).collect();
        if chunk.is_empty() {
            break;
        }
        designs.sort_by(|a, b| a.tuned_cmp(b));
        let cut = designs[top - 1].tuned_key();
        designs.extend(
            chunk
                .into_par_iter()
                .filter_map(|x| tune(x, Some(cut)))
                .collect::<Vec<_>>(),
        );
    }
    designs
}

/// The designs past the first `top` tuned between two updates of the cut.
const CUT_CHUNK: usize = 4;

/// `m`'s corners tuned on `fine` (as [`super::robustness`] tunes them, the same builds), `None`
/// as soon as the tuned ranking's key of the corners tuned so far ranks after `cut` (`strong`:
/// `m` keeps the strength limits).
pub fn robustness_unless(
    fine: &Adjuster,
    m: &Mechanism,
    strong: bool,
    tolerances: &Tolerances,
    cut: Option<TunedKey>,
) -> Option<Robustness> {
    let devs = tolerances.corners();
    let picks = fine.proxy(m, &devs, true);
    let value = |i: usize| picks[i].map_or(f64::INFINITY, |p| p.value);
    let mut order: Vec<usize> = (0..devs.len()).collect();
    // The worst corners of the convex stage first (those without a setting first): the cut is
    // reached soonest.
    if cut.is_some() {
        order.sort_by(|&a, &b| value(b).total_cmp(&value(a)));
    }
    let mut corners: Vec<Option<_>> = (0..devs.len()).map(|_| None).collect();
    let mut key: TunedKey = (!strong, 0, f64::NEG_INFINITY);
    for i in order {
        let c = fine.adjust_from(m, &devs[i], picks[i]);
        key.0 |= !c.robust();
        if c.tunable() {
            key.2 = key.2.max(c.objective_nm);
        } else {
            key.1 += 1;
        }
        if cut.is_some_and(|cut| tuned_key_cmp(key, cut) == Ordering::Greater) {
            return None;
        }
        corners[i] = Some(c);
    }
    Some(Robustness::from_corners(
        corners.into_iter().flatten().collect(),
    ))
}

/// Points along the nominal design's balance valley where the tuned search starts again:
/// l1 at this many points over its bounds.
const VALLEY_POINTS: usize = 7;

/// Nelder–Mead on the tuned objective from `design`, e inside the window that also keeps
/// `strength`; then, if a point of the nominal balance valley (see [`valley_start`]) is better
/// than where that run ended, again from there, the better end kept. The result assessed
/// nominally, `None` when the move fails.
fn tuned_move(
    ctx: &SearchContext,
    how: &RobustSearch,
    part: &SpringPart,
    design: &RankedDesign,
    strength: &[ForceBound],
) -> Option<(RankedDesign, f64)> {
    let config = ctx.problem.config;
    let cost = AdjustedCost {
        ctx,
        adjuster: how.adjuster,
        corners: how.corners,
        others: how.others,
        base: &design.mechanism,
        strength,
        lead: Cell::new(None),
    };
    let step = config.refine_step_m * config.restart_scale;
    let [steps, upper] = simplex_axes(ctx, step, config.refine_window_step);
    // A fixed budget: the design moves towards the tuned optimum for as many steps, then its
    // corners are adjusted on the flexible statics.
    let run = Run {
        tolerance: config.refine_tolerance_nm,
        max_iterations: config.tuned_iterations,
        capped_by_design: true,
        stage: Stage::TunedSearch,
    };
    let descend = |p0: &[f64]| {
        minimise_capped(&cost, simplex(p0, &steps, &upper), run, &ctx.polish)
            .ok()
            .map(|m| (m.param, m.cost))
    };
    let mut best = descend(&cost.encode(&design.mechanism))?;
    if let Some(p) = valley_start(&cost, design, strength, best.1) {
        if let Some(other) = descend(&p) {
            if other.1 < best.1 {
                best = other;
            }
        }
    }
    let m = cost.decode(&best.0).0?;
    let g = Geometry::of(&m);
    finish_within(ctx, part, mechanism(ctx, part, m.count, g), strength)
        .ok()
        .map(|d| (d, best.1))
}

/// The best start of the tuned search along the nominal design's balance valley whose cost is
/// below `cap` (where the first run ended), if any.
///
/// The nominal residual is small wherever K l1 l_s stays at the balance of (1) (MODEL.md, the
/// real mechanism): a valley in (l1, l_s) along which the tuned objective is not monotone (the
/// tuning's discrete steps and the tolerance corners weigh differently along it), so a search
/// from the nominal optimum can stop in a basin of the tuned objective short of a better one
/// (issue 21: the steel bar's 9654K497 ×1, 0.021 N·m from the nominal optimum, 0.012 N·m at
/// l1 = 0.627 m). Points l1 at [`VALLEY_POINTS`] over its bounds, l_s = l1₀ l_s₀ / l1 (the
/// nominal design's product), inside the bounds, e the convex stage's optimum there inside the
/// window (and the strength limits `strength`).
fn valley_start(
    cost: &AdjustedCost,
    design: &RankedDesign,
    strength: &[ForceBound],
    cap: f64,
) -> Option<Vec<f64>> {
    let ctx = cost.ctx;
    let b = ctx.problem.bounds;
    let m = &design.mechanism;
    let stage = ConvexStage {
        ctx,
        rating: m.rating,
        strength,
        stiffness: m.stiffness(),
    };
    let product = m.l1 * m.l_s;
    let mut best: Option<(Vec<f64>, f64)> = None;
    for l1 in linspace(b.l1.0, b.l1.1, VALLEY_POINTS) {
        let l_s = product / l1;
        if !(b.l_s.0..=b.l_s.1).contains(&l_s) {
            continue;
        }
        let c = stage.at((l1, l_s, m.anchor_x));
        if !c.value.is_finite() {
            continue;
        }
        let g = Geometry {
            l1,
            l_s,
            anchor_x: m.anchor_x,
            pre_extension: c.pre_extension,
        };
        let p = encode_within(ctx, &m.rating, strength, (0.0, 0.0), &g);
        // Exact below the best so far (or the cap): a point at or above it cannot be chosen.
        let limit = best.as_ref().map_or(cap, |(_, w)| w.min(cap));
        let v = cost.cost_capped(&p, limit);
        if v < limit {
            best = Some((p, v));
        }
    }
    best.map(|(p, _)| p)
}
