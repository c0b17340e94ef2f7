//! The adjustment of a built design: for one realisation of the tolerances, the rope and guide
//! setting that minimises the objective under every limit (MODEL.md, "Tolerances and tuning at
//! assembly", (T1)–(T4) use it too).
//!
//! A realisation changes the springs' rate, initial tension and free length and the as-built
//! l1 and l_s. The support at the top of the rod is fixed, and the rope is cut to the build
//! sheet's length, so every length that moves the spring's lower hook moves the rope offset c
//! (x = |AB| + c, MODEL.md (R1)): a longer free length, a guide mounted or raised higher, a
//! longer rope all lower c by as much (R3). For a fixed guide setting the residual is affine in
//! e (the convex stage, [`super::candidate::ConvexStage`]), so the best rope setting is a 1-D
//! convex problem: its continuous optimum clamped to the admissible window and rounded to the
//! two neighbouring rope steps. The guide's steps are scanned. The choice is then checked, and
//! polished by single rope steps, on the flexible statics at every scoring pose, and every
//! spring limit is checked with every payload, deflection included.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::assess::{assess, check_springs, Assessment};
use super::candidate::{minimise_1d_to, value_1d};
use super::objective::{
    rigid_rope_range, rope_range_from, sin_range, Evaluator, Objective, WeightedPayload,
};
use super::terms::{fill_rows, row, terms_on, Term};
use super::window::PreExtensionWindow;
use crate::build::{
    built, AdjustedBuild, Adjustment, Deviation, Robustness, Setting, Tolerances, YieldSettings,
};
use crate::mechanism::{Mechanism, MechanismKind, RodLimits, SpringRating};
use crate::platform::{Platform, PoseGrid};

/// Room kept inside the rigid window when tuning (m): the link's deflection moves the rope's
/// extremes by about 1e-8 m on the shipped arms; the flexible check decides.
const ROOM_M: f64 = 1e-6;

/// The settings next to one: rope and guide steps (fixed order: ties keep the first).
const NEIGHBOURS: [(i64, i64); 8] = [
    (-1, 0),
    (1, 0),
    (0, -1),
    (0, 1),
    (-1, -1),
    (-1, 1),
    (1, -1),
    (1, 1),
];

/// Descent steps of the flexible polish of a tuning.
const MAX_POLISH_STEPS: usize = 20;

/// l1 differences below this share the convex stage's deflection terms (m).
const TERMS_QUANTUM_M: f64 = 1e-4;

/// Guide steps between two points of the coarse guide scan.
const GUIDE_STRIDE: i64 = 5;

/// The e in [lo, hi] that minimises the rows' objective, to 1e-7 m (the rope's steps are
/// millimetres).
fn argmin_1d(objective: Objective, rows: &[(f64, f64)], lo: f64, hi: f64) -> f64 {
    minimise_1d_to(objective, rows, lo, hi, 1e-7).0
}

/// `x.floor() as i64`, without the library call where the truncation decides it (|x| < 2⁵²:
/// the integer part is exact, so one step down below zero gives the floor).
fn floor_i64(x: f64) -> i64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64;
        if t as f64 > x {
            t - 1
        } else {
            t
        }
    } else {
        x.floor() as i64
    }
}

/// `x.ceil() as i64`, as [`floor_i64`].
fn ceil_i64(x: f64) -> i64 {
    if x.abs() < 4_503_599_627_370_496.0 {
        let t = x as i64;
        if (t as f64) < x {
            t + 1
        } else {
            t
        }
    } else {
        x.ceil() as i64
    }
}

/// One realisation at one guide setting: e at the nominal rope setting, its window, and the e
/// the rope reaches inside it.
#[derive(Clone, Copy)]
struct Span {
    e0: f64,
    w: PreExtensionWindow,
    lo: f64,
    hi: f64,
}

/// One realisation of a group, what [`built`] computes of it whatever the guide setting.
struct Member {
    /// The spring as delivered.
    rating: SpringRating,
    /// The rope offset c with the free length's error, before the guide (m).
    c0: f64,
    /// F_i/k_i of `rating` (m).
    offset: f64,
}

/// The realisations of a group (same rate and positions): their shared geometry and each one.
struct GroupBase {
    /// l1 as built (m).
    l1: f64,
    /// l_s as built at the nominal guide setting (m).
    l_s: f64,
    /// The as-built l_s error that moves c with the guide (the rope kind; m).
    over: Option<f64>,
    /// K as built (N/m).
    stiffness: f64,
    members: Vec<Member>,
}

/// [`rigid_rope_range`], sin's extremes over the shifted pose range cached by φ (the same bits,
/// the same extremes; φ stays 0 at every guide setting when the anchor is not offset).
fn rigid_rope_range_cached(
    l1: f64,
    l_s: f64,
    anchor_x: f64,
    grid: &PoseGrid,
    cache: &mut Option<(u64, (f64, f64))>,
) -> (f64, f64) {
    let phi = anchor_x.atan2(l_s);
    let sines = match *cache {
        Some((bits, v)) if bits == phi.to_bits() => v,
        _ => {
            let v = sin_range(grid.start + phi, grid.end + phi);
            *cache = Some((phi.to_bits(), v));
            v
        }
    };
    rope_range_from(l1, l_s.hypot(anchor_x), sines)
}

/// What [`Adjuster::at_guide`] reuses from one guide setting to the next.
#[derive(Default)]
struct Scratch {
    /// The residual rows (a buffer).
    rows: Vec<(f64, f64)>,
    /// The realisations' spans (a buffer).
    spans: Vec<Span>,
    /// The rows highest and lowest at the last optimum: their minimum bounds the next one.
    active: Option<(usize, usize)>,
    /// sin's extremes over the pose range shifted by φ, and φ's bits.
    sines: Option<(u64, (f64, f64))>,
}

/// min over e ∈ [lo, hi] of max(|a1 + b1 e|, |a2 + b2 e|): convex and piecewise linear, so the
/// least of its values at the ends and at its breakpoints (each row's root, and where the two
/// rows are equal or opposite) inside the interval.
fn pair_minimum((a1, b1): (f64, f64), (a2, b2): (f64, f64), (lo, hi): (f64, f64)) -> f64 {
    let h = |e: f64| (a1 + b1 * e).abs().max((a2 + b2 * e).abs());
    let breaks = [
        -a1 / b1,
        -a2 / b2,
        (a2 - a1) / (b1 - b2),
        -(a1 + a2) / (b1 + b2),
    ];
    breaks
        .iter()
        .filter(|e| e.is_finite())
        .map(|&e| e.clamp(lo, hi))
        .chain([lo, hi])
        .map(h)
        .fold(f64::INFINITY, f64::min)
}

/// The rows with the highest and the lowest a_k + b_k e at `e` (the first on ties); `None`
/// without rows.
fn highest_and_lowest(rows: &[(f64, f64)], e: f64) -> Option<(usize, usize)> {
    let mut best: Option<(usize, f64, usize, f64)> = None;
    for (k, &(a, b)) in rows.iter().enumerate() {
        let r = a + b * e;
        best = Some(match best {
            None => (k, r, k, r),
            Some((hi, rh, lo, rl)) => {
                let (hi, rh) = if r > rh { (k, r) } else { (hi, rh) };
                let (lo, rl) = if r < rl { (k, r) } else { (lo, rl) };
                (hi, rh, lo, rl)
            }
        });
    }
    best.map(|(hi, _, lo, _)| (hi, lo))
}

/// Tunes built designs: what a builder can adjust, on which poses, for which payloads.
#[derive(Debug, Clone)]
pub struct Adjuster<'a> {
    /// The arm; every payload is checked against the spring limits.
    pub platform: &'a Platform,
    /// The rod and the slack margin.
    pub rod: RodLimits,
    /// The scoring poses.
    pub poses: PoseGrid,
    /// What is minimised, over `payloads`.
    pub objective: Objective,
    /// The payloads the objective weighs.
    pub payloads: Vec<WeightedPayload>,
    /// What can be adjusted.
    pub adjustment: Adjustment,
    /// Poses of the convex stage that picks the setting (a subset of `poses`).
    pub proxy_poses: PoseGrid,
    /// The same poses with their sines and cosines.
    proxy_table: Vec<[f64; 3]>,
    /// The flexible objective on `poses`: what a tuning is scored by.
    full: Evaluator<'a>,
    /// The flexible objective on `proxy_poses`: the descent between settings.
    coarse: Evaluator<'a>,
}

/// The convex stage's pick for one realisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProxySetting {
    /// The setting.
    pub setting: Setting,
    /// Its objective on the convex stage (N·m).
    pub value: f64,
    /// The rope change the continuous optimum asks for, the range ignored (m).
    pub rope_wanted_m: f64,
    /// How far (m) the best rope setting with the limits ignored lies outside the limits, when
    /// by more than half a step: the limits, not the residual, decide the tuning there. 0 when
    /// they do not bind.
    pub limits_bind_m: f64,
}

impl<'a> Adjuster<'a> {
    /// A adjuster scoring `payloads` with `objective` on `poses`, the setting picked on a pose grid
    /// of step `proxy_step_deg` (a whole multiple of the grid's step).
    pub fn new(
        platform: &'a Platform,
        rod: RodLimits,
        poses: PoseGrid,
        objective: Objective,
        payloads: Vec<WeightedPayload>,
        adjustment: Adjustment,
        proxy_step_deg: f64,
    ) -> Adjuster<'a> {
        let proxy_poses = poses.coarsened(proxy_step_deg.to_radians());
        let evaluator = |grid: PoseGrid| Evaluator {
            platform,
            payloads: payloads.clone(),
            grid,
            poses: grid.sin_cos_table(),
            objective,
        };
        Adjuster {
            full: evaluator(poses),
            coarse: evaluator(proxy_poses),
            platform,
            rod,
            poses,
            objective,
            payloads,
            adjustment,
            proxy_poses,
            proxy_table: proxy_poses.sin_cos_table(),
        }
    }

    /// The pre-extension window of a built mechanism (every limit, the rigid rope range of the
    /// whole continuous pose range).
    fn window(&self, b: &Mechanism) -> PreExtensionWindow {
        let rope = rigid_rope_range(b.l1, b.l_s, b.anchor_x, &self.poses);
        self.window_on(b, rope)
    }

    /// [`Adjuster::window`] given the rigid rope range `rope` of `b`'s geometry.
    fn window_on(&self, b: &Mechanism, rope: (f64, f64)) -> PreExtensionWindow {
        PreExtensionWindow::new(&b.rating, &self.rod, b.kind, b.l_s, rope, (ROOM_M, ROOM_M))
    }

    /// The convex stage's best setting of `m` for each realisation of `devs` (`None`: no
    /// setting keeps the limits). Realisations that share rate and positions share their
    /// residual rows. `exhaustive` scans every guide step; otherwise every `GUIDE_STRIDE`-th,
    /// then the steps around each realisation's best.
    pub fn proxy(
        &self,
        m: &Mechanism,
        devs: &[Deviation],
        exhaustive: bool,
    ) -> Vec<Option<ProxySetting>> {
        self.proxy_with_shortfall(m, devs, exhaustive, None).0
    }

    /// [`Adjuster::proxy`], and for each realisation without a setting how far (m) the closest
    /// setting misses the limits or the range: the search's continuous penalty.
    /// With `stop_below`, the guide scan of a group stops once every realisation in it has a
    /// setting at or below that objective (the yield only asks whether one exists).
    pub fn proxy_with_shortfall(
        &self,
        m: &Mechanism,
        devs: &[Deviation],
        exhaustive: bool,
        stop_below: Option<f64>,
    ) -> (Vec<Option<ProxySetting>>, Vec<f64>) {
        self.proxy_until(m, devs, exhaustive, stop_below, None, None)
    }

    /// [`Adjuster::proxy_with_shortfall`], stopped after a group of realisations once `reached`
    /// says so of the worst so far ([`Worst::of`] over the realisations done).
    fn proxy_until(
        &self,
        m: &Mechanism,
        devs: &[Deviation],
        exhaustive: bool,
        stop_below: Option<f64>,
        lead: Option<usize>,
        reached: Option<&dyn Fn(Worst) -> bool>,
    ) -> (Vec<Option<ProxySetting>>, Vec<f64>) {
        let mut out: Vec<Option<ProxySetting>> = vec![None; devs.len()];
        let mut short = vec![f64::INFINITY; devs.len()];
        let mut done = vec![false; devs.len()];
        let ng = self.adjustment.guide_steps();
        let mut terms: Vec<(f64, Vec<Term>)> = Vec::new();
        let mut scratch = Scratch::default();
        let key = |d: &Deviation| (d.rate, d.l1, d.l_s);
        // The group of realisation `lead` first (from its first member, so that the groups are
        // the same whatever the order): the one likely to reach `reached` at once.
        let lead = lead
            .and_then(|h| devs.get(h))
            .and_then(|d| devs.iter().position(|x| key(x) == key(d)));
        // The realisations with equal keys (each key's members in order): sorted by key, ties by
        // index, then runs of equal keys (−0 and 0 alike, as `==` has them).
        let norm = |d: &Deviation| {
            let (a, b, c) = key(d);
            (a + 0.0, b + 0.0, c + 0.0)
        };
        let mut order: Vec<usize> = (0..devs.len()).collect();
        order.sort_by(|&i, &j| {
            let (a, b) = (norm(&devs[i]), norm(&devs[j]));
            a.0.total_cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.total_cmp(&b.2))
                .then(i.cmp(&j))
        });
        let mut class_of = vec![0usize; devs.len()];
        let mut classes: Vec<Vec<usize>> = Vec::new();
        for (n, &i) in order.iter().enumerate() {
            if n == 0 || key(&devs[order[n - 1]]) != key(&devs[i]) {
                classes.push(Vec::new());
            }
            class_of[i] = classes.len() - 1;
            classes.last_mut().expect("pushed above").push(i);
        }
        for first in lead.into_iter().chain(0..devs.len()) {
            if done[first] {
                continue;
            }
            let group = &classes[class_of[first]];
            for &j in group {
                done[j] = true;
            }
            // The terms carry the link's deflection, which l1 moves smoothly: builds whose l1
            // differ by less than TERMS_QUANTUM_M share them (the geometry itself uses the exact
            // l1 in `fill_rows`).
            let l1 = m.l1 + devs[first].l1;
            let key_l1 = (l1 / TERMS_QUANTUM_M).round();
            let t = match terms.iter().position(|(x, _)| *x == key_l1) {
                Some(i) => i,
                None => {
                    let tm = terms_on(self.platform, &self.payloads, &self.proxy_table, l1);
                    terms.push((key_l1, tm));
                    terms.len() - 1
                }
            };
            let base = self.group_base(m, devs, group);
            let mut seen = vec![false; (2 * ng + 1) as usize];
            let mut visit = |g: i64, out: &mut Vec<Option<ProxySetting>>| {
                let idx = (g + ng) as usize;
                if g.abs() > ng || seen[idx] {
                    return;
                }
                seen[idx] = true;
                self.at_guide(
                    m,
                    &base,
                    group,
                    &terms[t].1,
                    g,
                    &mut scratch,
                    out,
                    &mut short,
                );
            };
            let met = |out: &Vec<Option<ProxySetting>>| {
                stop_below
                    .is_some_and(|t| group.iter().all(|&j| out[j].is_some_and(|p| p.value <= t)))
            };
            if exhaustive || ng <= GUIDE_STRIDE {
                for g in -ng..=ng {
                    visit(g, &mut out);
                }
            } else {
                // Outward from the nominal setting, so a build that meets `stop_below` near it
                // stops early; ties go to the smaller guide change whatever the order.
                let mut coarse: Vec<i64> = (0..=ng / GUIDE_STRIDE)
                    .flat_map(|k| [k * GUIDE_STRIDE, -k * GUIDE_STRIDE])
                    .collect();
                coarse.extend([ng, -ng]);
                for g in coarse {
                    visit(g, &mut out);
                    if met(&out) {
                        break;
                    }
                }
                for &j in group {
                    if met(&out) {
                        break;
                    }
                    if let Some(p) = out[j] {
                        let c = p.setting.guide;
                        for g in c - GUIDE_STRIDE + 1..c + GUIDE_STRIDE {
                            visit(g, &mut out);
                        }
                    }
                }
            }
            // Do the limits bind? The rope's optimum at the chosen guide setting with the
            // limits ignored (the range kept), against the window. The yield (`stop_below`)
            // asks only whether a setting meets the target, so it skips this.
            if stop_below.is_some() {
                continue;
            }
            let step = self.adjustment.rope_step_m;
            let reach = self.adjustment.rope_steps() as f64 * step;
            for &j in group {
                let Some(p) = out[j].as_mut() else { continue };
                let guide_m = p.setting.guide as f64 * self.adjustment.guide_step_m;
                let b = built(m, &devs[j], 0.0, guide_m);
                let w = self.window(&b);
                fill_rows(
                    &terms[t].1,
                    (b.l1, b.l_s, b.anchor_x),
                    b.stiffness(),
                    &mut scratch.rows,
                );
                let e0 = b.pre_extension;
                let free = argmin_1d(self.objective, &scratch.rows, e0 - reach, e0 + reach);
                let outside = (w.lo - free).max(free - w.hi).max(0.0);
                p.limits_bind_m = if outside > 0.5 * step.max(1e-6) {
                    outside
                } else {
                    0.0
                };
            }
            if reached.is_some_and(|r| r(Worst::of(&out, &short, Some(&done)))) {
                break;
            }
        }
        (out, short)
    }

    /// What the builds of `group` (realisations of `devs` with the same rate and positions)
    /// share whatever the guide setting, and each one's own part: [`built`] at the nominal rope
    /// setting with the guide left out, its operations in the same order (so the same bits).
    fn group_base(&self, m: &Mechanism, devs: &[Deviation], group: &[usize]) -> GroupBase {
        let d0 = &devs[group[0]];
        let rate = d0.rating(&m.rating).rate;
        GroupBase {
            l1: m.l1 + d0.l1,
            l_s: m.l_s + d0.l_s,
            over: match m.kind {
                MechanismKind::RopeOverGuide => Some(d0.l_s),
                MechanismKind::Direct => None,
            },
            stiffness: m.count.total() as f64 * rate,
            members: group
                .iter()
                .map(|&j| {
                    let d = &devs[j];
                    let rating = d.rating(&m.rating);
                    Member {
                        c0: m.rope_offset() - m.rating.free_length * d.free_length,
                        offset: rating.tension_offset(),
                        rating,
                    }
                })
                .collect(),
        }
    }

    /// One guide setting `g` for the realisations `group` of `devs` (same rate and positions,
    /// `base` their [`Adjuster::group_base`]): updates each one's best in `out`. `scratch` holds
    /// the rows and the spans (buffers).
    #[allow(clippy::too_many_arguments)]
    fn at_guide(
        &self,
        m: &Mechanism,
        base: &GroupBase,
        group: &[usize],
        terms: &[Term],
        g: i64,
        scratch: &mut Scratch,
        out: &mut [Option<ProxySetting>],
        short: &mut [f64],
    ) {
        let Scratch {
            rows,
            spans,
            active,
            sines,
        } = scratch;
        let adj = &self.adjustment;
        let nr = adj.rope_steps();
        let step = adj.rope_step_m;
        let guide_m = g as f64 * adj.guide_step_m;
        // [`built`]'s l_s and c at this guide setting (MODEL.md (R3)).
        let l_s = base.l_s + guide_m;
        let over_guide = base.over.map_or(0.0, |o| o + guide_m);
        // Per realisation: e at the nominal rope setting, its window and the e the rope reaches.
        // The group's builds share l1, l_s and x_A, so their rope range.
        let rope = rigid_rope_range_cached(base.l1, l_s, m.anchor_x, &self.poses, sines);
        spans.clear();
        spans.extend(base.members.iter().map(|b| {
            let e0 = b.c0 - over_guide + b.offset;
            let w =
                PreExtensionWindow::new(&b.rating, &self.rod, m.kind, l_s, rope, (ROOM_M, ROOM_M));
            let lo = w.lo.max(e0 - nr as f64 * step);
            let hi = w.hi.min(e0 + nr as f64 * step);
            Span { e0, w, lo, hi }
        }));
        for (&j, s) in group.iter().zip(spans.iter()) {
            short[j] = short[j].min((s.lo - s.hi).max(0.0));
        }
        let (ulo, uhi) = spans
            .iter()
            .filter(|s| s.lo <= s.hi)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |a, s| {
                (a.0.min(s.w.lo), a.1.max(s.w.hi))
            });
        if ulo > uhi {
            return;
        }
        let at = (base.l1, l_s, m.anchor_x);
        if self.changes_nothing(terms, *active, (at, base.stiffness), spans, group, out) {
            return;
        }
        fill_rows(terms, at, base.stiffness, rows);
        // Convex in e: the argmin over the union of the windows, clamped to a realisation's
        // range, is that range's argmin.
        let e_opt = argmin_1d(self.objective, rows, ulo, uhi);
        *active = highest_and_lowest(rows, e_opt);
        for (&j, s) in group.iter().zip(spans.iter()) {
            let Span { e0, w, lo, hi } = *s;
            if lo > hi {
                continue;
            }
            // Rope steps i with e = e0 − i·step inside [lo, hi].
            let (i_lo, i_hi) = if step > 0.0 && nr > 0 {
                (
                    ceil_i64((e0 - hi) / step - 1e-9),
                    floor_i64((e0 - lo) / step + 1e-9),
                )
            } else {
                (0, 0)
            };
            let (i_lo, i_hi) = (i_lo.max(-nr), i_hi.min(nr));
            if i_lo > i_hi {
                continue;
            }
            let e_c = e_opt.clamp(w.lo, w.hi);
            let i_cont = if step > 0.0 { (e0 - e_c) / step } else { 0.0 };
            let steps = [floor_i64(i_cont), ceil_i64(i_cont)].map(|i| i.clamp(i_lo, i_hi));
            let values = self.values_at(rows, steps.map(|i| e0 - i as f64 * step));
            let mut best: Option<(f64, i64)> = None;
            for (i, v) in steps.into_iter().zip(values) {
                if best.is_none_or(|(bv, bi)| v < bv || (v == bv && i.abs() < bi.abs())) {
                    best = Some((v, i));
                }
            }
            let Some((v, i)) = best else { continue };
            let better = out[j]
                .is_none_or(|p| v < p.value || (v == p.value && g.abs() < p.setting.guide.abs()));
            if better {
                out[j] = Some(ProxySetting {
                    setting: Setting { rope: i, guide: g },
                    value: v,
                    rope_wanted_m: e0 - e_c,
                    limits_bind_m: 0.0,
                });
            }
        }
    }

    /// The objective of the rows at two pre-extensions: [`value_1d`] at each, in one pass over
    /// the rows for the worst residual (a maximum is exact, so the same values).
    fn values_at(&self, rows: &[(f64, f64)], [e1, e2]: [f64; 2]) -> [f64; 2] {
        if self.objective != Objective::Max || e1 == e2 {
            let v1 = value_1d(self.objective, rows, e1);
            let v2 = if e1 == e2 {
                v1
            } else {
                value_1d(self.objective, rows, e2)
            };
            return [v1, v2];
        }
        let (mut w1, mut w2) = (0.0f64, 0.0f64);
        for &(a, b) in rows {
            let (r1, r2) = ((a + b * e1).abs(), (a + b * e2).abs());
            w1 = if r1 > w1 { r1 } else { w1 };
            w2 = if r2 > w2 { r2 } else { w2 };
        }
        [w1, w2]
    }

    /// Whether a guide setting whose builds of `group` share the geometry `at` and stiffness `k`
    /// cannot change their best settings in `out`: each one's value there is at least the
    /// minimum of the two rows `pair` alone ([`pair_minimum`]) over the e its rope reaches
    /// (`spans`, widened by 1 µm: the rope steps are taken to 1e-9 of a step beyond it), and a
    /// value must be below the best so far, or equal to it, to be taken. A build whose rope
    /// reaches no e of its window takes nothing. Only for the worst residual, and once each
    /// other has a setting (a realisation without one also records how far it misses).
    fn changes_nothing(
        &self,
        terms: &[Term],
        pair: Option<(usize, usize)>,
        (at, k): ((f64, f64, f64), f64),
        spans: &[Span],
        group: &[usize],
        out: &[Option<ProxySetting>],
    ) -> bool {
        let Some((p, q)) = pair else {
            return false;
        };
        if self.objective != Objective::Max {
            return false;
        }
        let (rp, rq) = (row(&terms[p], at, k), row(&terms[q], at, k));
        group.iter().zip(spans).all(|(&j, s)| {
            if s.lo > s.hi {
                return true;
            }
            let Some(best) = out[j] else {
                return false;
            };
            let lb = pair_minimum(rp, rq, (s.lo - 1e-6, s.hi + 1e-6));
            // Rounding: the bound is lowered far beyond the error of its few operations.
            lb - 1e-9 * lb.abs() > best.value
        })
    }

    /// The worst residual objective of the assessment `a` over this adjuster's payloads: the
    /// same statics on the same poses as `self.full` scores, so the same value bit for bit
    /// (w·max|Γ| is max w·|Γ|: rounding is monotone). `None` for the RMS objective (the
    /// assessment keeps no sums of squares per payload) or a payload it lacks.
    fn objective_of(&self, a: &Assessment) -> Option<f64> {
        if self.objective != Objective::Max {
            return None;
        }
        self.payloads.iter().try_fold(0.0f64, |worst, p| {
            let r = a.residual_by_payload.iter().find(|r| r.mass_kg == p.mass)?;
            Some(worst.max(p.weight * r.worst_residual_nm))
        })
    }

    /// The flexible objective of `m` built with `d` and set to `s`; `None` if the statics fail.
    fn flexible(&self, m: &Mechanism, d: &Deviation, s: Setting, ev: &Evaluator) -> Option<f64> {
        let (r, g) = self.adjustment.lengths(s);
        ev.score(built(m, d, r, g).spring()).ok().map(|sc| sc.value)
    }

    /// [`Adjuster::flexible`] exactly when it is below `cap`; otherwise `None` or a value at
    /// least `cap` (the statics stop at the first pose that reaches it).
    fn flexible_below(
        &self,
        m: &Mechanism,
        d: &Deviation,
        s: Setting,
        ev: &Evaluator,
        cap: f64,
    ) -> Option<f64> {
        let (r, g) = self.adjustment.lengths(s);
        ev.value_capped(built(m, d, r, g).spring(), 0.0, cap).ok()
    }

    /// Tune `m` for realisation `d`: the convex stage's pick, polished by single rope and guide
    /// steps on the flexible statics, then every spring limit checked with every payload.
    pub fn adjust(&self, m: &Mechanism, d: &Deviation) -> AdjustedBuild {
        let pick = self.proxy(m, std::slice::from_ref(d), true)[0];
        self.adjust_from(m, d, pick)
    }

    /// [`Adjuster::tune`] from the convex stage's pick `pick` for `d`.
    pub fn adjust_from(
        &self,
        m: &Mechanism,
        d: &Deviation,
        pick: Option<ProxySetting>,
    ) -> AdjustedBuild {
        let none = AdjustedBuild {
            deviation: *d,
            setting: None,
            objective_nm: f64::INFINITY,
            worst_residual_nm: f64::INFINITY,
            within_range: false,
            within_ratings: false,
            keeps_limits: false,
            usage: None,
            mechanism: None,
        };
        let Some(p) = pick else {
            return none;
        };
        let nr = self.adjustment.rope_steps();
        let mut s = p.setting;
        // The descent runs on the convex stage's poses (a subset of the scoring ones); the
        // setting it ends on is scored on every pose.
        let coarse = &self.coarse;
        let Some(mut v) = self.flexible(m, d, s, coarse) else {
            return none;
        };
        // Steepest descent over the eight neighbouring settings, on the flexible statics.
        let ng = self.adjustment.guide_steps();
        let admissible = |t: Setting| {
            if t.rope.abs() > nr || t.guide.abs() > ng {
                return false;
            }
            let (r, g) = self.adjustment.lengths(t);
            let b = built(m, d, r, g);
            let w = self.window(&b);
            (w.lo..=w.hi).contains(&b.pre_extension)
        };
        for _ in 0..MAX_POLISH_STEPS {
            let mut best: Option<(Setting, f64)> = None;
            for (dr, dg) in NEIGHBOURS {
                let t = Setting {
                    rope: s.rope + dr,
                    guide: s.guide + dg,
                };
                if !admissible(t) {
                    continue;
                }
                // Only a value below the best so far counts: its statics stop once above.
                let bar = best.map_or(v, |b| b.1);
                if let Some(vt) = self.flexible_below(m, d, t, coarse, bar) {
                    if vt < bar {
                        best = Some((t, vt));
                    }
                }
            }
            match best {
                Some((t, vt)) => (s, v) = (t, vt),
                None => break,
            }
        }
        let (r, g) = self.adjustment.lengths(s);
        let b = built(m, d, r, g);
        let Ok(a) = assess(self.platform, &self.poses, b.spring(), self.objective) else {
            return none;
        };
        let Some(v) = self
            .objective_of(&a)
            .or_else(|| self.flexible(m, d, s, &self.full))
        else {
            return none;
        };
        let check = check_springs(&self.rod, &b, &a);
        let weighted: Vec<f64> = self.payloads.iter().map(|p| p.mass).collect();
        let worst = a
            .residual_by_payload
            .iter()
            .filter(|r| weighted.contains(&r.mass_kg))
            .map(|r| r.worst_residual_nm)
            .fold(0.0, f64::max);
        let ng = self.adjustment.guide_steps();
        let rope_ok = p.rope_wanted_m.abs() <= self.adjustment.rope_range_m + 1e-9;
        let guide_ok = ng == 0 || s.guide.abs() < ng;
        AdjustedBuild {
            deviation: *d,
            setting: Some(s),
            objective_nm: v,
            worst_residual_nm: worst,
            within_range: rope_ok && guide_ok,
            within_ratings: check.violations.is_empty() && p.limits_bind_m == 0.0,
            keeps_limits: check.violations.is_empty(),
            usage: Some(check.usage),
            mechanism: Some(b),
        }
    }

    /// The convex stage's objective of `m` built exactly, at the nominal setting.
    pub fn proxy_nominal(&self, m: &Mechanism) -> f64 {
        let terms = terms_on(self.platform, &self.payloads, &self.proxy_table, m.l1);
        let mut rows = Vec::new();
        fill_rows(&terms, (m.l1, m.l_s, m.anchor_x), m.stiffness(), &mut rows);
        value_1d(self.objective, &rows, m.pre_extension)
    }

    /// The convex stage's tuned objective of `m` over `devs`: the worst tuned value, how many
    /// realisations have no admissible setting, and by how much they miss in all (m).
    pub fn proxy_worst(&self, m: &Mechanism, devs: &[Deviation]) -> (f64, usize, f64) {
        let w = self.proxy_worst_until(m, devs, None, &|_| false);
        (w.residual, w.untunable, w.short)
    }

    /// [`Adjuster::proxy_worst`], stopped once `reached` says so of the worst over the
    /// realisations tuned so far (then only that part is returned: each of its three numbers
    /// is at most the whole's).
    /// The group of realisation `lead` is tuned first (the result is the same).
    pub(crate) fn proxy_worst_until(
        &self,
        m: &Mechanism,
        devs: &[Deviation],
        lead: Option<usize>,
        reached: &dyn Fn(Worst) -> bool,
    ) -> Worst {
        let (p, short) = self.proxy_until(m, devs, false, None, lead, Some(reached));
        Worst::of(&p, &short, None)
    }
}

/// The worst of some tuned realisations: [`Adjuster::proxy_worst`]'s numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Worst {
    /// The worst residual of a realisation with a setting (N·m).
    pub residual: f64,
    /// Realisations without a setting, or whose setting the limits decide.
    pub untunable: usize,
    /// How far those miss (m; 1 for one with no setting in reach).
    pub short: f64,
    /// The first realisation with the worst residual, if any has a setting.
    pub at: Option<usize>,
}

impl Worst {
    /// Over the realisations `done` (all when `None`), in their order: the sums over a part
    /// are at most the sums over the whole (the terms are not negative).
    fn of(out: &[Option<ProxySetting>], short: &[f64], done: Option<&[bool]>) -> Worst {
        let (residual, untunable, short) = out
            .iter()
            .zip(short)
            .enumerate()
            .filter(|(j, _)| done.is_none_or(|d| d[*j]))
            .fold((0.0f64, 0usize, 0.0), |(w, n, s), (_, (p, &sh))| match p {
                Some(p) if p.limits_bind_m > 0.0 => (w.max(p.value), n + 1, s + p.limits_bind_m),
                Some(p) => (w.max(p.value), n, s),
                None => (w, n + 1, s + if sh.is_finite() { sh } else { 1.0 }),
            });
        let at = out
            .iter()
            .enumerate()
            .filter(|(j, _)| done.is_none_or(|d| d[*j]))
            .filter_map(|(j, p)| p.map(|p| (j, p.value)))
            .fold(None, |a: Option<(usize, f64)>, (j, v)| match a {
                Some((_, w)) if w >= v => a,
                _ => Some((j, v)),
            })
            .map(|(j, _)| j);
        Worst {
            residual,
            untunable,
            short,
            at,
        }
    }
}

/// The corners of `tolerances` tuned on the flexible statics; the yield is left NaN (see
/// [`yield_percent`]).
pub fn robustness(adjuster: &Adjuster, m: &Mechanism, tolerances: &Tolerances) -> Robustness {
    let devs = tolerances.corners();
    let picks = adjuster.proxy(m, &devs, true);
    let corners: Vec<AdjustedBuild> = devs
        .iter()
        .zip(picks)
        .map(|(d, p)| adjuster.adjust_from(m, d, p))
        .collect();
    Robustness::from_corners(corners)
}

/// The share of `settings.builds` builds, drawn uniformly from the tolerance box with the seed,
/// whose tuned objective on the convex stage is at most the target (%).
pub fn yield_percent(
    adjuster: &Adjuster,
    m: &Mechanism,
    tolerances: &Tolerances,
    settings: &YieldSettings,
) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let devs: Vec<Deviation> = (0..settings.builds)
        .map(|_| tolerances.sample(&mut rng))
        .collect();
    let good = adjuster
        .proxy_with_shortfall(m, &devs, false, Some(settings.target_nm))
        .0
        .iter()
        .filter(|p| p.is_some_and(|p| p.value <= settings.target_nm))
        .count();
    100.0 * good as f64 / settings.builds.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The inline floor and ceiling are the library's, casts included, wherever they round.
    #[test]
    fn floor_and_ceil_match_the_library() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let special = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            -1e-300,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            4_503_599_627_370_497.0,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let random = (0..10_000).map(|_| (rng.random::<f64>() - 0.5) * 200.0);
        for x in special.into_iter().chain(random) {
            assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
            assert_eq!(ceil_i64(x), x.ceil() as i64, "{x}");
        }
    }

    /// The pair minimum is the minimum of the two rows' worst over the interval (against a dense
    /// scan), so every e of the interval scores at least it on any set of rows holding the two.
    #[test]
    fn the_pair_minimum_bounds_every_point_of_the_interval() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut next = || rng.random::<f64>() - 0.5;
        for _ in 0..200 {
            let (r1, r2) = ((next(), 10.0 * next()), (next(), 10.0 * next()));
            let (lo, hi) = (next() * 0.2 - 0.1, next() * 0.2 + 0.15);
            let lb = pair_minimum(r1, r2, (lo, hi));
            let worst = |e: f64| (r1.0 + r1.1 * e).abs().max((r2.0 + r2.1 * e).abs());
            let scan = (0..=20_000)
                .map(|i| worst(lo + (hi - lo) * i as f64 / 20_000.0))
                .fold(f64::INFINITY, f64::min);
            assert!(lb <= scan + 1e-15, "{lb} {scan}");
            // The scan's step is 1.25e-5 wide and the slopes at most 5: within 1e-4.
            assert!(scan - lb < 1e-4, "{lb} {scan}");
        }
    }
}
