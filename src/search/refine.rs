//! The polish: Nelder–Mead (argmin) on the flexible statics over (l1, l_s, e), from a basin the
//! global scan found. Bounds and spring limits are enforced by construction: e is searched as a
//! fraction s ∈ [0, 1] of the window of pre-extensions that keep the springs within rating.

use argmin::core::{CostFunction, Error as ArgminError};

use crate::mechanism::{MechanismKind, SpringRating};
use crate::spring_life::ForceBound;

use super::capped::{minimise_capped, CappedCost};
use super::context::SearchContext;
use super::nelder_mead::{simplex, Failure, Minimum, Run, Stage};
use super::objective::{rigid_rope_range, Evaluator, Geometry, HotPoses};
use super::window::{PointGeometry, PreExtensionWindow};

/// Added to the cost of points outside the bounds, per metre (or unit of s) outside (N·m).
pub(crate) const PENALTY: f64 = 1e3;
/// Cost of a geometry with no admissible pre-extension or where the statics fail (N·m).
pub(crate) const INFEASIBLE: f64 = 1e6;

/// The refined design and its objective on the polish's grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Refinement {
    /// The refined geometry.
    pub geometry: Geometry,
    /// Its objective on the polish's grid (N·m).
    pub value: f64,
}

/// [`window_at`] without the swept sector: the spring's rating (and the cable range) only.
pub(crate) fn rating_window_at(
    ctx: &SearchContext,
    rating: &SpringRating,
    (l1, l_s, anchor_x): (f64, f64, f64),
    room: (f64, f64),
) -> PreExtensionWindow {
    let rope = rigid_rope_range(l1, l_s, anchor_x, &ctx.problem.poses);
    rating_window_on(ctx, rating, l_s, rope, room)
}

/// [`rating_window_at`] with the rigid rope range `rope` of the point given.
fn rating_window_on(
    ctx: &SearchContext,
    rating: &SpringRating,
    l_s: f64,
    rope: (f64, f64),
    room: (f64, f64),
) -> PreExtensionWindow {
    let b = ctx.problem.bounds;
    let w = PreExtensionWindow::new(rating, &ctx.problem.rod, b.kind, l_s, rope, room);
    match b.kind {
        MechanismKind::RopeOverGuide => w,
        MechanismKind::Direct => w.with_cable(rating, b.cable_max),
    }
}

/// The pre-extension window at (l1, l_s, x_A) over the rigid rope range of the whole continuous
/// pose range, with `room` kept at both ends (m); for the direct kind, only the e its cable
/// range can build; cut to the strength limits `strength` (none when empty), and none for an
/// anchor inside the swept sector (M6).
pub(crate) fn window_at(
    ctx: &SearchContext,
    rating: &SpringRating,
    strength: &[ForceBound],
    (l1, l_s, anchor_x): (f64, f64, f64),
    room: (f64, f64),
) -> PreExtensionWindow {
    let point = PointGeometry {
        l_s,
        rope: rigid_rope_range(l1, l_s, anchor_x, &ctx.problem.poses),
        sector_depth: ctx.sector.map(|s| s.signed_distance((anchor_x, l_s))),
    };
    window_on(ctx, rating, strength, &point, room)
}

/// [`window_at`] at a point whose geometry is `point`.
pub(crate) fn window_on(
    ctx: &SearchContext,
    rating: &SpringRating,
    strength: &[ForceBound],
    point: &PointGeometry,
    room: (f64, f64),
) -> PreExtensionWindow {
    let w = rating_window_on(ctx, rating, point.l_s, point.rope, room);
    let w = if strength.is_empty() {
        w
    } else {
        w.with_strength(strength, rating.rate, point.rope, room)
    };
    // An anchor where the link sweeps admits no e: closed by how deep inside it is (M6), so
    // the polishes' penalty leads out of the sector.
    match point.sector_depth {
        Some(depth) if depth < 0.0 => PreExtensionWindow {
            hi: w.lo.min(w.hi) + depth,
            ..w
        },
        _ => w,
    }
}

#[derive(Clone, Copy)]
struct Problem<'c, 'a> {
    ctx: &'c SearchContext<'a>,
    rating: SpringRating,
    strength: &'c [ForceBound],
    stiffness: f64,
    room: (f64, f64),
    /// What this run minimises: the coarse or the full grid.
    evaluator: &'c Evaluator<'a>,
    /// The worst poses of its recent points, probed first.
    hot: &'c HotPoses,
}

/// Nelder–Mead parameters [l1, l_s, s] (or [l1, l_s, x_A, s] when the anchor's offset is
/// searched) → the geometry inside the bounds, e the fraction s of the pre-extension window that
/// keeps `rating`'s limits (with `room`), and the penalty for having had to clamp; `None` when
/// no pre-extension is admissible there.
pub(crate) fn decode_geometry(
    ctx: &SearchContext,
    rating: &SpringRating,
    room: (f64, f64),
    p: &[f64],
) -> (Option<Geometry>, f64) {
    decode_within(ctx, rating, &[], room, p)
}

/// [`decode_geometry`] with the window cut to the strength limits `strength`.
pub(crate) fn decode_within(
    ctx: &SearchContext,
    rating: &SpringRating,
    strength: &[ForceBound],
    room: (f64, f64),
    p: &[f64],
) -> (Option<Geometry>, f64) {
    let b = ctx.problem.bounds;
    let l1 = p[0].clamp(b.l1.0, b.l1.1);
    let l_s = p[1].clamp(b.l_s.0, b.l_s.1);
    let (anchor_x, sp) = if b.anchor_x_free() {
        (p[2].clamp(b.anchor_x.0, b.anchor_x.1), p[3])
    } else {
        (b.anchor_x.0, p[2])
    };
    let s = sp.clamp(0.0, 1.0);
    let mut penalty = PENALTY * ((p[0] - l1).abs() + (p[1] - l_s).abs() + (sp - s).abs());
    if b.anchor_x_free() {
        penalty += PENALTY * (p[2] - anchor_x).abs();
    }
    let w = window_at(ctx, rating, strength, (l1, l_s, anchor_x), room);
    if !w.is_open() {
        return (None, penalty + PENALTY * (w.lo - w.hi));
    }
    let geometry = Geometry {
        l1,
        l_s,
        anchor_x,
        pre_extension: w.lo + s * w.width(),
    };
    (Some(geometry), penalty)
}

/// Where a geometry sits in its window: the inverse of [`decode_geometry`].
pub(crate) fn encode_geometry(
    ctx: &SearchContext,
    rating: &SpringRating,
    room: (f64, f64),
    g: &Geometry,
) -> Vec<f64> {
    encode_within(ctx, rating, &[], room, g)
}

/// [`encode_geometry`] in the window cut to the strength limits `strength`.
pub(crate) fn encode_within(
    ctx: &SearchContext,
    rating: &SpringRating,
    strength: &[ForceBound],
    room: (f64, f64),
    g: &Geometry,
) -> Vec<f64> {
    let w = window_at(ctx, rating, strength, (g.l1, g.l_s, g.anchor_x), room);
    let s = if w.width() > 0.0 {
        ((g.pre_extension - w.lo) / w.width()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    if ctx.problem.bounds.anchor_x_free() {
        vec![g.l1, g.l_s, g.anchor_x, s]
    } else {
        vec![g.l1, g.l_s, s]
    }
}

/// The simplex steps and upper bounds of the polish's parameters (see [`decode_geometry`]).
pub(crate) fn simplex_axes(
    ctx: &SearchContext,
    length_step: f64,
    window_step: f64,
) -> [Vec<f64>; 2] {
    let b = ctx.problem.bounds;
    if b.anchor_x_free() {
        [
            vec![length_step, length_step, length_step, window_step],
            vec![b.l1.1, b.l_s.1, b.anchor_x.1, 1.0],
        ]
    } else {
        [
            vec![length_step, length_step, window_step],
            vec![b.l1.1, b.l_s.1, 1.0],
        ]
    }
}

impl Problem<'_, '_> {
    fn decode(&self, p: &[f64]) -> (Option<Geometry>, f64) {
        decode_within(self.ctx, &self.rating, self.strength, self.room, p)
    }

    fn encode(&self, g: &Geometry) -> Vec<f64> {
        encode_within(self.ctx, &self.rating, self.strength, self.room, g)
    }
}

impl CostFunction for Problem<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, p: &Self::Param) -> Result<f64, ArgminError> {
        let (geometry, penalty) = self.decode(p);
        let Some(g) = geometry else {
            return Ok(INFEASIBLE + penalty);
        };
        Ok(match self.evaluator.score(g.spring(self.stiffness)) {
            Ok(score) => score.value + penalty,
            Err(_) => INFEASIBLE + penalty,
        })
    }
}

impl CappedCost for Problem<'_, '_> {
    fn cost_capped(&self, p: &[f64], cap: f64) -> f64 {
        let (geometry, penalty) = self.decode(p);
        let Some(g) = geometry else {
            return INFEASIBLE + penalty;
        };
        // A pose where the statics fail costs INFEASIBLE + penalty, at least any cap up to
        // INFEASIBLE; above it, no early stop.
        let cap = if cap <= INFEASIBLE {
            cap
        } else {
            f64::INFINITY
        };
        self.evaluator
            .value_probed(g.spring(self.stiffness), penalty, cap, self.hot)
            .unwrap_or(INFEASIBLE + penalty)
    }
}

/// How one polish goes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Polish<'c, 'a> {
    /// The grid and objective it minimises.
    pub evaluator: &'c Evaluator<'a>,
    /// Initial simplex sizes, one Nelder–Mead run each, each from the best point so far (a
    /// restart guards against the simplex collapsing early).
    pub scales: &'c [f64],
    /// Iterations per run.
    pub iterations: u64,
    /// Room kept at the rope's extremes (m), see [`window_at`].
    pub room: (f64, f64),
    /// The strength limits the window keeps (none when empty).
    pub strength: &'c [ForceBound],
}

/// Polish from `start`; `None` if the optimiser fails or ends where nothing is admissible.
pub(crate) fn polish(
    ctx: &SearchContext,
    rating: &SpringRating,
    stiffness: f64,
    start: Geometry,
    how: &Polish,
) -> Option<Refinement> {
    let hot = HotPoses::default();
    let problem = Problem {
        ctx,
        rating: *rating,
        strength: how.strength,
        stiffness,
        room: how.room,
        evaluator: how.evaluator,
        hot: &hot,
    };
    let mut p = problem.encode(&start);
    let mut value = problem.cost(&p).ok()?;
    for &scale in how.scales {
        // A failed run leaves the best point so far; the sweep's summary counts it.
        if let Ok(m) = nelder_mead(&problem, &p, scale, how.iterations) {
            if m.cost <= value {
                (p, value) = (m.param, m.cost);
            }
        }
    }
    let (geometry, _) = problem.decode(&p);
    let geometry = geometry?;
    (value < INFEASIBLE).then_some(Refinement { geometry, value })
}

/// One Nelder–Mead run from `p0`, the initial simplex scaled by `scale`.
fn nelder_mead(
    problem: &Problem,
    p0: &[f64],
    scale: f64,
    iterations: u64,
) -> Result<Minimum, Failure> {
    let c = problem.ctx.problem.config;
    let (dl, ds) = (c.refine_step_m * scale, c.refine_window_step * scale);
    // Steps pointing inwards, so the first simplex stays inside the bounds.
    let [steps, upper] = simplex_axes(problem.ctx, dl, ds);
    let start = simplex(p0, &steps, &upper);
    let run = Run {
        tolerance: c.refine_tolerance_nm,
        max_iterations: iterations,
        capped_by_design: false,
        stage: Stage::Polish,
    };
    minimise_capped(problem, start, run, &problem.ctx.polish)
}
