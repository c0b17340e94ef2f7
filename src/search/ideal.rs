//! The reference row: the ideal continuous design (stiffness free, no initial tension, no
//! rating limits), what a custom-wound spring would achieve. Convex stage: for a fixed geometry
//! the rigid torque is linear in K and in the preload K e, an exact LP; then Nelder–Mead on the
//! flexible statics over (K, l1, l_s, e). With `search.independent_geometry` the ideal is
//! independent too: two groups at the same B, each with its own K, l_s and e (MODEL.md (M5)).
//! The best catalog designs seed it, each admissible here (no initial tension only loosens the
//! slack limit), so the reference is never worse than they are.

use argmin::core::{CostFunction, Error as ArgminError};
use rayon::prelude::*;

use super::assess::{assess, Assessment};
use super::capped::{minimise_capped, CappedCost};
use super::context::{linspace, SearchContext};
use super::convex::Residuals;
use super::nelder_mead::{simplex, Run, Stage};
use super::objective::{rigid_rope_range, rope_rigid, Evaluator, Geometry, HotPoses};
use crate::model::spring::Group;
use crate::model::Spring;

/// The ideal continuous design.
#[derive(Debug, Clone, PartialEq)]
pub struct IdealDesign {
    /// The model's spring: total K of the first group, its geometry and e, and the second
    /// group with independent geometry.
    pub spring: Spring,
    /// Its full-grid statics.
    pub assessment: Assessment,
}

impl IdealDesign {
    /// K (N/m), every group together.
    pub fn stiffness(&self) -> f64 {
        self.spring.groups().map(|g| g.stiffness).sum()
    }

    /// The first group's geometry and pre-extension.
    pub fn geometry(&self) -> Geometry {
        let s = &self.spring;
        Geometry {
            l1: s.l1,
            l_s: s.l_s,
            anchor_x: s.anchor_x,
            pre_extension: s.pre_extension,
        }
    }
}

/// How the parameter vector maps onto the spring. x_A is searched (the last entries) when
/// its bounds are a range, as the catalog designs' is.
#[derive(Clone, Copy)]
enum Layout {
    /// [K/1000, l1, l_s, e, (x_A)].
    Shared,
    /// [K₁/1000, l1, l_s₁, e₁, K₂/1000, l_s₂, e₂, (x_A₁, x_A₂)].
    Independent,
}

impl Layout {
    /// The parameters of `s`; a shared spring under the independent layout is split into two
    /// equal halves.
    fn encode(self, s: &Spring, anchor_free: bool) -> Vec<f64> {
        let mut p = match self {
            Layout::Shared => {
                let k: f64 = s.groups().map(|g| g.stiffness).sum();
                vec![k / 1e3, s.l1, s.l_s, s.pre_extension]
            }
            Layout::Independent => match s.second {
                Some(g) => vec![
                    s.stiffness / 1e3,
                    s.l1,
                    s.l_s,
                    s.pre_extension,
                    g.stiffness / 1e3,
                    g.l_s,
                    g.pre_extension,
                ],
                None => {
                    let half = s.stiffness / 2e3;
                    vec![
                        half,
                        s.l1,
                        s.l_s,
                        s.pre_extension,
                        half,
                        s.l_s,
                        s.pre_extension,
                    ]
                }
            },
        };
        if anchor_free {
            p.push(s.anchor_x);
            if let Layout::Independent = self {
                p.push(s.second.map_or(s.anchor_x, |g| g.anchor_x));
            }
        }
        p
    }

    /// Nelder–Mead's first steps.
    fn steps(self, p0: &[f64]) -> Vec<f64> {
        let mut h = match self {
            Layout::Shared => vec![0.05 * p0[0], 0.03, 0.03, 0.01],
            Layout::Independent => {
                vec![0.05 * p0[0], 0.03, 0.03, 0.01, 0.05 * p0[4], 0.03, 0.01]
            }
        };
        h.resize(p0.len(), 0.01);
        h
    }
}

#[derive(Clone, Copy)]
struct Problem<'c, 'a> {
    ctx: &'c SearchContext<'a>,
    /// The grid minimised on: the coarse one, then the scoring one for the last run.
    evaluator: &'c Evaluator<'a>,
    layout: Layout,
    /// x_A (m) when it is fixed (the bounds a single value, or the best seed's).
    anchor_x: f64,
    /// Is x_A searched?
    anchor_free: bool,
}

/// One group's (K/1000, l_s, e) decoded inside the bounds and never slack, and its penalty.
struct GroupParams {
    stiffness: f64,
    l_s: f64,
    pre_extension: f64,
    penalty: f64,
}

impl Problem<'_, '_> {
    fn group(&self, l1: f64, anchor_x: f64, k: f64, l_s: f64, e: f64) -> GroupParams {
        let b = self.ctx.problem.bounds;
        let stiffness = (k * 1e3).max(1.0);
        let l_s_in = l_s.clamp(b.l_s.0, b.l_s.1);
        let (rope_lo, _) = rigid_rope_range(l1, l_s_in, anchor_x, &self.ctx.coarse.grid);
        let e_in = e.max(self.ctx.problem.rod.slack_margin - rope_lo);
        GroupParams {
            stiffness,
            l_s: l_s_in,
            pre_extension: e_in,
            penalty: (l_s - l_s_in).abs() + (e - e_in).abs() + (k * 1e3 - stiffness).abs() * 1e-3,
        }
    }

    /// x_A at entry `i` of `p` inside its bounds and its penalty, or the fixed one.
    fn anchor(&self, p: &[f64], i: usize) -> (f64, f64) {
        if !self.anchor_free {
            return (self.anchor_x, 0.0);
        }
        let b = self.ctx.problem.bounds;
        let x = p[i].clamp(b.anchor_x.0, b.anchor_x.1);
        (x, (p[i] - x).abs())
    }

    /// Parameters → spring inside the bounds and never slack, and the penalty of the move back
    /// (and of an anchor inside the swept sector, by its depth: MODEL.md (M6)).
    fn decode(&self, p: &[f64]) -> (Spring, f64) {
        let b = self.ctx.problem.bounds;
        let l1 = p[1].clamp(b.l1.0, b.l1.1);
        let mut penalty = (p[1] - l1).abs();
        let n = match self.layout {
            Layout::Shared => 4,
            Layout::Independent => 7,
        };
        let (anchor_x, dx) = self.anchor(p, n);
        penalty += dx;
        let second = match self.layout {
            Layout::Shared => None,
            Layout::Independent => {
                let (x2, dx2) = self.anchor(p, n + 1);
                let g = self.group(l1, x2, p[4], p[5], p[6]);
                penalty += g.penalty + dx2;
                Some(Group {
                    stiffness: g.stiffness,
                    l_s: g.l_s,
                    anchor_x: x2,
                    pre_extension: g.pre_extension,
                })
            }
        };
        let first = self.group(l1, anchor_x, p[0], p[2], p[3]);
        penalty += first.penalty;
        let spring = Spring {
            stiffness: first.stiffness,
            l1,
            l_s: first.l_s,
            anchor_x,
            pre_extension: first.pre_extension,
            second,
        };
        if let Some(sector) = self.ctx.sector {
            for g in spring.groups() {
                penalty += (-sector.signed_distance((g.anchor_x, g.l_s))).max(0.0);
            }
        }
        (spring, 1e3 * penalty)
    }
}

impl CostFunction for Problem<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Self::Param) -> Result<f64, ArgminError> {
        let (spring, penalty) = self.decode(p);
        Ok(match self.evaluator.score(spring) {
            Ok(s) => s.value + penalty,
            Err(_) => 1e6 + penalty,
        })
    }
}

/// One Nelder–Mead run's cost: the problem's, with the worst poses of its recent points
/// probed first ([`Evaluator::value_probed`]).
struct Probed<'p, 'c, 'a> {
    problem: &'p Problem<'c, 'a>,
    hot: HotPoses,
}

impl CappedCost for Probed<'_, '_, '_> {
    fn cost_capped(&self, p: &[f64], cap: f64) -> f64 {
        let (spring, penalty) = self.problem.decode(p);
        // A failed solve costs 1e6 + penalty, at least any cap up to 1e6.
        let cap = if cap <= 1e6 { cap } else { f64::INFINITY };
        self.problem
            .evaluator
            .value_probed(spring, penalty, cap, &self.hot)
            .unwrap_or(1e6 + penalty)
    }
}

/// The best rigid LPs over a geometry grid (variables K, K e, t), best first: the grid's local
/// minima can sit in different basins of the flexible objective.
fn convex_starts(ctx: &SearchContext, anchors: &[f64]) -> Vec<Spring> {
    let problem = ctx.problem;
    let (b, config) = (problem.bounds, problem.config);
    let payloads = &ctx.coarse.payloads;
    let margin = problem.rod.slack_margin;
    let n = config.ideal_grid_points;
    let mut found: Vec<(f64, Spring)> = Vec::new();
    let grid = linspace(b.l1.0, b.l1.1, n)
        .flat_map(|l1| linspace(b.l_s.0, b.l_s.1, n).map(move |l_s| (l1, l_s)))
        .flat_map(|(l1, l_s)| anchors.iter().map(move |&x| (l1, l_s, x)));
    for (l1, l_s, anchor_x) in grid {
        if ctx.sector.is_some_and(|s| s.contains((anchor_x, l_s))) {
            continue;
        }
        {
            let mut res = Residuals::new(2);
            for p in payloads {
                let g = ctx.gravity_moment(p.mass);
                for th in ctx.lp_grid.iter() {
                    // Rigid (A) with (M2): Γ = cos θ l g (m + m_lg1) − l1 K (1 + e/d) (l_s cos θ − x_A sin θ).
                    let w = p.weight;
                    let lever = l1 * (l_s * th.cos() - anchor_x * th.sin());
                    let d = rope_rigid(l1, l_s, anchor_x, th);
                    res.push(&[-w * lever, -w * lever / d], w * th.cos() * g);
                }
            }
            let mut prog = res.program(config.objective);
            let (rope_lo, _) = rigid_rope_range(l1, l_s, anchor_x, &ctx.lp_grid);
            prog.le(&[-1.0, 0.0, 0.0], -1.0); // K ≥ 1 N/m
            prog.le(&[margin - rope_lo, -1.0, 0.0], 0.0); // K e ≥ K (margin − d_min): never slack
            let Ok(z) = prog.solve(config.convex_max_iterations) else {
                continue;
            };
            let g = Geometry {
                l1,
                l_s,
                anchor_x,
                pre_extension: z[1] / z[0],
            };
            found.push((z[2], g.spring(z[0])));
        }
    }
    found.sort_by(|a, b| a.0.total_cmp(&b.0));
    found
        .into_iter()
        .take(config.ideal_convex_starts)
        .map(|(_, s)| s)
        .collect()
}

/// The ideal continuous design, or `None` if no optimiser converged. `seeds` are extra starting
/// points, the best catalog designs' model springs first: each is admissible here too, so the
/// reference is never worse than them. With independent geometry the shared optimum starts the
/// independent search too, and the better of the two is the reference.
pub fn ideal_design(ctx: &SearchContext, seeds: &[Spring]) -> Option<IdealDesign> {
    let shared = solve(ctx, Layout::Shared, seeds, None);
    let best = if ctx.problem.bounds.independent_geometry {
        let start = shared.as_ref().map(|(s, _)| *s);
        let independent = solve(ctx, Layout::Independent, seeds, start);
        // The shared optimum, when better, as two equal groups at one anchor: the same forces.
        let shared = shared.map(|(s, v)| (split(&s), v));
        match (shared, independent) {
            (Some(s), Some(i)) => Some(if i.1 < s.1 { i } else { s }),
            (s, i) => s.or(i),
        }
    } else {
        shared
    };
    let (spring, _) = best?;
    let problem = ctx.problem;
    let assessment = assess(
        problem.platform,
        &problem.poses,
        spring,
        problem.config.objective,
    )
    .ok()?;
    Some(IdealDesign { spring, assessment })
}

/// A shared spring as two equal groups with its geometry (MODEL.md (M5): the forces add).
fn split(s: &Spring) -> Spring {
    if s.second.is_some() {
        return *s;
    }
    let half = 0.5 * s.stiffness;
    Spring {
        stiffness: half,
        second: Some(Group {
            stiffness: half,
            l_s: s.l_s,
            anchor_x: s.anchor_x,
            pre_extension: s.pre_extension,
        }),
        ..*s
    }
}

/// The best spring of `layout` from the convex starts, the seeds and `start`, polished last on
/// the scoring grid, and its objective there.
fn solve(
    ctx: &SearchContext,
    layout: Layout,
    seeds: &[Spring],
    start: Option<Spring>,
) -> Option<(Spring, f64)> {
    let (lo, hi) = ctx.problem.bounds.anchor_x;
    let anchor_free = hi > lo;
    let anchors: Vec<f64> = if anchor_free {
        linspace(lo, hi, 3).collect()
    } else {
        vec![lo]
    };
    let problem = Problem {
        ctx,
        evaluator: &ctx.coarse,
        layout,
        anchor_x: lo,
        anchor_free,
    };
    let starts: Vec<Spring> = convex_starts(ctx, &anchors)
        .into_iter()
        .chain(start)
        .chain(seeds.iter().copied())
        .collect();
    // Each start's runs are independent: in parallel, the best picked in the starts' order.
    let polished: Vec<(Vec<f64>, f64)> = starts
        .par_iter()
        .map(|s0| {
            let mut p = layout.encode(s0, anchor_free);
            let mut value = f64::INFINITY;
            for scale in [1.0, ctx.problem.config.restart_scale] {
                let Some((q, v)) = nelder_mead(&problem, &p, scale) else {
                    continue;
                };
                if v <= value {
                    (p, value) = (q, v);
                }
            }
            (p, value)
        })
        .collect();
    let mut best: Option<(Vec<f64>, f64)> = None;
    for (p, value) in polished {
        if best.as_ref().is_none_or(|(_, bv)| value < *bv) {
            best = Some((p, value));
        }
    }
    let (mut p, _) = best?;
    // The last run on the scoring grid, like the catalog designs' final polish: the reference
    // is then never worse than the seeds it started from.
    let full = Problem {
        evaluator: &ctx.full,
        ..problem
    };
    let full_cost = |q: &Vec<f64>| full.cost(q).unwrap_or(f64::INFINITY);
    // From the coarse optimum and from the best seed on the scoring grid, each polished there.
    let mut starts = vec![p.clone()];
    let best_seed = seeds
        .iter()
        .map(|s| layout.encode(s, anchor_free))
        .min_by(|a, b| full_cost(a).total_cmp(&full_cost(b)));
    starts.extend(best_seed);
    let finals: Vec<(Vec<f64>, f64)> = starts
        .into_par_iter()
        .map(|q0| {
            let mut q = q0;
            let mut v = full_cost(&q);
            if let Some((r, w)) = nelder_mead(&full, &q, ctx.problem.config.final_scale) {
                if w <= v {
                    (q, v) = (r, w);
                }
            }
            (q, v)
        })
        .collect();
    let mut value = f64::INFINITY;
    for (q, v) in finals {
        if v < value {
            (p, value) = (q, v);
        }
    }
    Some((problem.decode(&p).0, value))
}

fn nelder_mead(problem: &Problem, p0: &[f64], scale: f64) -> Option<(Vec<f64>, f64)> {
    let c = problem.ctx.problem.config;
    let steps: Vec<f64> = problem.layout.steps(p0).iter().map(|h| h * scale).collect();
    let start = simplex(p0, &steps, &vec![f64::INFINITY; p0.len()]);
    let run = Run {
        tolerance: c.ideal_tolerance_nm,
        max_iterations: c.ideal_iterations,
        capped_by_design: false,
        stage: Stage::Ideal,
    };
    // A failed run is counted in the sweep's summary; the caller keeps its best point.
    let probed = Probed {
        problem,
        hot: HotPoses::default(),
    };
    minimise_capped(&probed, start, run, &problem.ctx.polish)
        .ok()
        .map(|m| (m.param, m.cost))
}
