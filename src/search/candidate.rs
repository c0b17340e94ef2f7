//! One spring choice (part × count) through the search: the feasibility screen, the convex stage
//! and the refinement on the flexible statics.

use crate::catalog::SpringPart;
use crate::design::{Design, Objective};
use crate::mechanism::{Mechanism, RodLimits, SpringCount, SpringRating, Violation};
use crate::model::PoseGrid;

use super::convex::{ProgramFailure, Residuals};
use super::objective::{rigid_rope_range, Evaluator, Geometry};
use super::refine::{refine, Refinement};

/// Why a candidate left the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PruneReason {
    Violates(Violation),
    /// Newton, clarabel or argmin failed at every start: counted, never fatal.
    NoConvergence,
}

/// Extra room kept between the rigid-arm rope range and the spring limits during the search, so
/// that the link's deflection (a fraction of a millimetre at B) cannot break them (m).
pub const DEFLECTION_BUFFER: f64 = 1e-3;

/// The range of pre-extensions e that keep the springs within rating for a rope range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreExtensionWindow {
    pub lo: f64,
    pub hi: f64,
    /// The upper limit that sets `hi`.
    pub binding: Violation,
}

impl PreExtensionWindow {
    /// MODEL.md's constraints with x = d + e − F_i/k_i: x ≥ margin at the shortest rope; x within
    /// the usable extension (which also keeps F ≤ max load) and the rod tall enough at the
    /// longest.
    pub fn new(
        rating: &SpringRating,
        rod: &RodLimits,
        l_s: f64,
        rope: (f64, f64),
        buffer: f64,
    ) -> Self {
        let off = rating.tension_offset();
        let lo = off + rod.slack_margin + buffer - rope.0;
        let ext = rating.usable_extension() + off - rope.1 - buffer;
        let rod_hi = rod.height_limit - rod.hardware_allowance - l_s - rating.free_length + off
            - rope.1
            - buffer;
        let ext_binding = if rating.usable_extension() < rating.max_extension {
            Violation::OverLoad
        } else {
            Violation::OverExtension
        };
        if ext <= rod_hi {
            PreExtensionWindow {
                lo,
                hi: ext,
                binding: ext_binding,
            }
        } else {
            PreExtensionWindow {
                lo,
                hi: rod_hi,
                binding: Violation::RodHeight,
            }
        }
    }

    pub fn is_open(&self) -> bool {
        self.lo <= self.hi
    }

    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
}

/// What every candidate of one sweep shares.
#[derive(Debug, Clone)]
pub struct SearchContext<'a> {
    pub design: &'a Design,
    /// The flexible objective on a coarse grid, for the refinement.
    pub coarse: Evaluator<'a>,
    /// Its smooth counterpart (RMS, coarser grid): the first pass of a minimax refinement.
    pub smooth: Evaluator<'a>,
    /// Poses of the convex stage.
    pub lp_grid: PoseGrid,
    pub rod: RodLimits,
    pub objective: Objective,
}

/// Points across [lo, hi], both ends included.
pub fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| {
        if n == 1 {
            0.5 * (lo + hi)
        } else {
            lo + (hi - lo) * i as f64 / (n - 1) as f64
        }
    })
}

impl<'a> SearchContext<'a> {
    pub fn new(design: &'a Design, objective: Objective) -> SearchContext<'a> {
        let grid = design.poses.grid();
        SearchContext {
            design,
            coarse: Evaluator::new(design, grid.coarsened(5f64.to_radians()), objective),
            smooth: Evaluator::new(design, grid.coarsened(10f64.to_radians()), Objective::Rms),
            lp_grid: grid.coarsened(10f64.to_radians()),
            rod: design.rod_limits(),
            objective,
        }
    }

    /// l g (m_tip + m_lg1): the rigid gravity moment of a payload (MODEL.md, rigid balance).
    pub fn gravity_moment(&self, mass: f64) -> f64 {
        let link = &self.design.link;
        link.length * self.design.gravity * (mass + link.m_lg1)
    }

    /// Can any geometry in the bounds hold the springs within rating? If not, the reason of the
    /// least violated geometry.
    pub fn screen(&self, rating: &SpringRating) -> Result<(), PruneReason> {
        let b = &self.design.search;
        let mut best: Option<PreExtensionWindow> = None;
        for l1 in linspace(b.l1.0, b.l1.1, 11) {
            for l_s in linspace(b.l_s.0, b.l_s.1, 11) {
                let rope = rigid_rope_range(l1, l_s, &self.lp_grid);
                let w = PreExtensionWindow::new(rating, &self.rod, l_s, rope, DEFLECTION_BUFFER);
                if w.is_open() {
                    return Ok(());
                }
                if best.is_none_or(|b| w.width() > b.width()) {
                    best = Some(w);
                }
            }
        }
        Err(PruneReason::Violates(
            best.map_or(Violation::OverExtension, |w| w.binding),
        ))
    }

    /// The convex stage at one l1: LP (or QP) in (δ, e) around the rigid balance.
    fn convex_at(
        &self,
        rating: &SpringRating,
        stiffness: f64,
        l1: f64,
    ) -> Result<(Geometry, f64), ProgramFailure> {
        let b = &self.design.search;
        let payloads = &self.coarse.payloads;
        let total_w: f64 = payloads.iter().map(|p| p.weight).sum();
        let g_mean = payloads
            .iter()
            .map(|p| p.weight * self.gravity_moment(p.mass))
            .sum::<f64>()
            / total_w;
        let l_s0 = (g_mean / (stiffness * l1)).clamp(b.l_s.0, b.l_s.1);
        let k_l1 = stiffness * l1;
        let mut res = Residuals::new(2);
        for p in payloads {
            let g = self.gravity_moment(p.mass);
            for th in self.lp_grid.iter() {
                let c = p.weight * th.cos();
                let d0 = rope_rigid(l1, l_s0, th);
                res.push(&[-c * k_l1, -c * k_l1 * l_s0 / d0], c * (g - k_l1 * l_s0));
            }
        }
        let mut prog = res.program(self.objective);
        // Spring limits, linear in (δ, e) with d ≈ d0 + (∂d/∂l_s) δ.
        let off = rating.tension_offset();
        let (margin, buf) = (self.rod.slack_margin, DEFLECTION_BUFFER);
        let x_use = rating.usable_extension();
        let above = self.rod.height_limit - self.rod.hardware_allowance - l_s0 - rating.free_length;
        for th in self.lp_grid.iter() {
            let d0 = rope_rigid(l1, l_s0, th);
            let g = (l_s0 - l1 * th.sin()) / d0;
            prog.le(&[-g, -1.0, 0.0], d0 - off - margin - buf);
            prog.le(&[g, 1.0, 0.0], x_use - buf - d0 + off);
            prog.le(&[1.0 + g, 1.0, 0.0], above - d0 + off - buf);
        }
        let trust = 0.25 * l_s0;
        prog.le(&[1.0, 0.0, 0.0], (b.l_s.1 - l_s0).min(trust));
        prog.le(&[-1.0, 0.0, 0.0], (l_s0 - b.l_s.0).min(trust));
        let z = prog.solve()?;
        let geometry = Geometry {
            l1,
            l_s: (l_s0 + z[0]).clamp(b.l_s.0, b.l_s.1),
            pre_extension: z[1],
        };
        let value = match self.objective {
            Objective::Max => z[2],
            Objective::Rms => res_rms(&res, &z),
        };
        Ok((geometry, value))
    }

    /// The best convex-stage start over a grid of l1.
    pub fn convex_start(
        &self,
        rating: &SpringRating,
        stiffness: f64,
    ) -> Result<Geometry, PruneReason> {
        let b = &self.design.search;
        let mut best: Option<(Geometry, f64)> = None;
        let mut stuck = 0;
        for l1 in linspace(b.l1.0, b.l1.1, 6) {
            match self.convex_at(rating, stiffness, l1) {
                Ok((g, v)) if best.is_none_or(|(_, bv)| v < bv) => best = Some((g, v)),
                Ok(_) | Err(ProgramFailure::Infeasible) => {}
                Err(ProgramFailure::Stuck) => stuck += 1,
            }
        }
        match best {
            Some((g, _)) => Ok(g),
            None if stuck > 0 => Err(PruneReason::NoConvergence),
            None => Err(self
                .screen(rating)
                .err()
                .unwrap_or(PruneReason::Violates(Violation::OverExtension))),
        }
    }

    /// Screen, convex stage and refinement for one part and count.
    pub fn search(&self, part: &SpringPart, count: SpringCount) -> Result<Mechanism, PruneReason> {
        let rating = part.rating;
        self.screen(&rating)?;
        let stiffness = count.total() as f64 * rating.rate;
        let start = self.convex_start(&rating, stiffness)?;
        let Refinement { geometry, .. } =
            refine(self, &rating, stiffness, start).ok_or(PruneReason::NoConvergence)?;
        Ok(Mechanism {
            rating,
            count,
            l1: geometry.l1,
            l_s: geometry.l_s,
            pre_extension: geometry.pre_extension,
        })
    }
}

/// |AB| for a rigid link at θ.
pub fn rope_rigid(l1: f64, l_s: f64, theta: f64) -> f64 {
    (l1 * l1 + l_s * l_s - 2.0 * l1 * l_s * theta.sin())
        .max(0.0)
        .sqrt()
}

fn res_rms(res: &Residuals, z: &[f64]) -> f64 {
    let n = res.n;
    let sum: f64 = res
        .r0
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let r: f64 = res.rows[k * n..(k + 1) * n]
                .iter()
                .zip(z)
                .map(|(a, x)| a * x)
                .sum::<f64>()
                + c;
            r * r
        })
        .sum();
    (sum / res.r0.len().max(1) as f64).sqrt()
}
