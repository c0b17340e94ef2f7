//! What the search minimises: the weighted residual coupling torque over poses × payloads, from
//! the flexible statics (MODEL.md, "Statics"), with the rope range the springs must cover.

use serde::{Deserialize, Serialize};

use crate::mechanism::Mechanism;
use crate::model::angle::offset_sin_cos;
use crate::model::spring::anchor_distance;
use crate::model::{Arm, NoConvergence, Spring};
use crate::platform::{Platform, PoseGrid};

/// What the search minimises over poses × payloads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// Worst weighted |Γcoup| over poses × payloads.
    #[default]
    Max,
    /// RMS of the weighted Γcoup over poses × payloads.
    Rms,
}

/// One payload in the objective.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedPayload {
    /// m_tip (kg).
    pub mass: f64,
    /// Its weight.
    pub weight: f64,
}

/// The search variables: where the spring attaches, where its anchor sits and how far it is
/// pre-extended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// l1 (m).
    pub l1: f64,
    /// l_s (m).
    pub l_s: f64,
    /// x_A (m).
    pub anchor_x: f64,
    /// e (m).
    pub pre_extension: f64,
}

impl Geometry {
    /// The search variables of a mechanism (its first spring's, with independent geometry).
    pub fn of(m: &Mechanism) -> Geometry {
        Geometry {
            l1: m.l1,
            l_s: m.l_s,
            anchor_x: m.anchor_x,
            pre_extension: m.pre_extension,
        }
    }

    /// The model's spring of total stiffness `stiffness` at this geometry.
    pub fn spring(&self, stiffness: f64) -> Spring {
        Spring {
            stiffness,
            l1: self.l1,
            l_s: self.l_s,
            anchor_x: self.anchor_x,
            second: None,
            pre_extension: self.pre_extension,
        }
    }
}

/// The objective and the rope range at one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Score {
    /// Worst weighted |Γcoup| (max) or weighted RMS (rms), N·m.
    pub value: f64,
    /// Shortest |AB| over poses × payloads, deflection included (m).
    pub rope_min: f64,
    /// Longest |AB| (m).
    pub rope_max: f64,
}

/// Evaluates designs on a fixed pose grid and payload set.
#[derive(Debug, Clone)]
pub struct Evaluator<'a> {
    /// The arm.
    pub platform: &'a Platform,
    /// The payloads with a non-zero weight.
    pub payloads: Vec<WeightedPayload>,
    /// The poses.
    pub grid: PoseGrid,
    /// The same poses with their sines and cosines.
    pub poses: Vec<[f64; 3]>,
    /// What is minimised.
    pub objective: Objective,
}

impl<'a> Evaluator<'a> {
    /// The payloads with a non-zero weight, on `grid`.
    pub fn new(platform: &'a Platform, grid: PoseGrid, objective: Objective) -> Evaluator<'a> {
        let payloads = platform
            .payloads
            .iter()
            .filter(|p| p.weight > 0.0)
            .map(|p| WeightedPayload {
                mass: p.mass,
                weight: p.weight,
            })
            .collect();
        Evaluator {
            platform,
            payloads,
            grid,
            poses: grid.sin_cos_table(),
            objective,
        }
    }

    /// The arm with payload `mass` and `spring`.
    pub fn arm(&self, mass: f64, spring: Spring) -> Arm {
        Arm::new(&self.platform.link, self.platform.gravity, mass, spring)
    }

    /// Flexible statics at every pose for every weighted payload.
    pub fn score(&self, spring: Spring) -> Result<Score, NoConvergence> {
        let mut worst: f64 = 0.0;
        let mut sum_sq = 0.0;
        let mut count = 0usize;
        let mut rope_min = f64::INFINITY;
        let mut rope_max = f64::NEG_INFINITY;
        for p in &self.payloads {
            let arm = self.arm(p.mass, spring);
            arm.for_each_static_on(&self.poses, |s, &[_, sin_m, cos_m]| {
                let r = p.weight * s.gamma_coup;
                worst = worst.max(r.abs());
                sum_sq += r * r;
                count += 1;
                let (sin_a, cos_a) = offset_sin_cos(sin_m, cos_m, s.theta_a - s.theta_m);
                let d = spring.length_ab_sc(sin_a, cos_a);
                rope_min = rope_min.min(d);
                rope_max = rope_max.max(d);
            })?;
        }
        let value = match self.objective {
            Objective::Max => worst,
            Objective::Rms => (sum_sq / count.max(1) as f64).sqrt(),
        };
        Ok(Score {
            value,
            rope_min,
            rope_max,
        })
    }
}

impl Evaluator<'_> {
    /// [`Evaluator::score`]'s value plus `penalty`, for the max objective computed only while
    /// it stays below `cap`: once a pose takes it to `cap` or above, that partial value (at
    /// least `cap`) is returned. Below `cap` it is exactly `score(spring)?.value + penalty`.
    pub fn value_capped(
        &self,
        spring: Spring,
        penalty: f64,
        cap: f64,
    ) -> Result<f64, NoConvergence> {
        if self.objective != Objective::Max || !cap.is_finite() {
            return self.score(spring).map(|s| s.value + penalty);
        }
        let mut worst: f64 = 0.0;
        for p in &self.payloads {
            let arm = self.arm(p.mass, spring);
            let reached = arm.for_each_static_until(&self.poses, |s, _| {
                let r = p.weight * s.gamma_coup;
                worst = worst.max(r.abs());
                worst + penalty >= cap
            })?;
            if reached {
                break;
            }
        }
        Ok(worst + penalty)
    }
}

/// How many worst poses [`Evaluator::value_probed`] remembers.
const HOT_POSES: usize = 3;

/// A pose × payload that was the worst of a recent evaluation, with the deflection found there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct HotPose {
    payload: usize,
    pose: usize,
    /// (θt − θm, θa − θm) at that pose (rad): the probe's warm start.
    offset: (f64, f64),
}

/// The worst poses of one minimisation's recent evaluations, most recent first: where a nearby
/// trial point most likely reaches its cap (a max objective's worst pose moves little between
/// the points of one Nelder–Mead run).
#[derive(Debug, Default)]
pub(crate) struct HotPoses(std::cell::RefCell<Vec<HotPose>>);

impl HotPoses {
    fn remember(&self, hot: HotPose) {
        let mut v = self.0.borrow_mut();
        if let Some(i) = v
            .iter()
            .position(|h| h.payload == hot.payload && h.pose == hot.pose)
        {
            v.remove(i);
        }
        v.insert(0, hot);
        v.truncate(HOT_POSES);
    }

    fn get(&self, i: usize) -> Option<HotPose> {
        self.0.borrow().get(i).copied()
    }

    fn promote(&self, i: usize) {
        self.0.borrow_mut()[..=i].rotate_right(1);
    }
}

impl Evaluator<'_> {
    /// [`Evaluator::value_capped`], first probing the poses `hot` holds: when a probe alone
    /// shows the value reaches `cap`, that probe's value is returned (at least `cap`, and at
    /// most the exact value). A probe is solved warm-started from its own pose's deflection
    /// instead of the previous pose's, so its Γcoup may differ from the sweep's in the last
    /// digits; it decides only when it clears `cap` by 1e-9 of the torques it is made of,
    /// far above that difference (and above Newton's tolerance, `NEWTON_TOL`). Otherwise the
    /// sweep runs as in `value_capped`, with the sharper warm starts of
    /// [`Arm::for_each_static_predicted`] (the same states to Newton's tolerance), and its worst
    /// pose is remembered in `hot`.
    pub(crate) fn value_probed(
        &self,
        spring: Spring,
        penalty: f64,
        cap: f64,
        hot: &HotPoses,
    ) -> Result<f64, NoConvergence> {
        if self.objective != Objective::Max {
            return self.score(spring).map(|s| s.value + penalty);
        }
        if cap.is_finite() {
            let mut i = 0;
            while let Some(h) = hot.get(i) {
                if let Some(v) = self.probe(spring, penalty, cap, h) {
                    hot.promote(i);
                    return Ok(v);
                }
                i += 1;
            }
        }
        let mut worst: f64 = 0.0;
        let mut at: Option<HotPose> = None;
        for (payload, p) in self.payloads.iter().enumerate() {
            let arm = self.arm(p.mass, spring);
            let mut pose = 0;
            let reached = arm.for_each_static_predicted(&self.poses, |s, &[theta_m, ..]| {
                let r = (p.weight * s.gamma_coup).abs();
                if r > worst || at.is_none() {
                    worst = worst.max(r);
                    at = Some(HotPose {
                        payload,
                        pose,
                        offset: (s.theta_t - theta_m, s.theta_a - theta_m),
                    });
                }
                pose += 1;
                worst + penalty >= cap
            })?;
            if reached {
                break;
            }
        }
        if let Some(h) = at {
            hot.remember(h);
        }
        Ok(worst + penalty)
    }

    /// The value at the hot pose `h` plus `penalty` when it clears `cap` by the margin of
    /// [`Evaluator::value_probed`].
    fn probe(&self, spring: Spring, penalty: f64, cap: f64, h: HotPose) -> Option<f64> {
        let p = self.payloads.get(h.payload)?;
        let pose = *self.poses.get(h.pose)?;
        let arm = self.arm(p.mass, spring);
        let guess = (pose[0] + h.offset.0, pose[0] + h.offset.1);
        let s = arm.solve_static_at(pose, Some(guess)).ok()?;
        let v = (p.weight * s.gamma_coup).abs() + penalty;
        let scale = p.weight * (arm.a_g.abs() + (arm.a_f * s.f_eff).abs()) + penalty.abs();
        (v >= cap + 1e-9 * scale).then_some(v)
    }
}

/// |AB| range over the whole continuous pose range of `grid` for a rigid link (θa = θm), A at
/// (x_A, l_s): d² = l1² + R² − 2 l1 R sin(θ + φ) with R = √(l_s² + x_A²), φ = atan2(x_A, l_s)
/// (MODEL.md, (M1)), so the extremes sit where sin(θ + φ) is largest and smallest on the range,
/// between grid poses or not.
pub(crate) fn rigid_rope_range(l1: f64, l_s: f64, anchor_x: f64, grid: &PoseGrid) -> (f64, f64) {
    let phi = anchor_x.atan2(l_s);
    let sines = sin_range(grid.start + phi, grid.end + phi);
    rope_range_from(l1, l_s.hypot(anchor_x), sines)
}

/// [`rigid_rope_range`] from R = √(l_s² + x_A²) and sin(θ + φ)'s extremes (min, max) over the
/// range (MODEL.md, (M1)).
pub(crate) fn rope_range_from(l1: f64, r: f64, (lo, hi): (f64, f64)) -> (f64, f64) {
    let d = |s: f64| (l1 * l1 + r * r - 2.0 * l1 * r * s).max(0.0).sqrt();
    (d(hi), d(lo))
}

/// The poses of [start, end] where the rigid |AB| is extreme (θ + φ ≡ 90° or 270°), which the
/// grid may miss (MODEL.md, (M1)).
pub(crate) fn rope_critical_poses(l_s: f64, anchor_x: f64, start: f64, end: f64) -> Vec<f64> {
    use std::f64::consts::{FRAC_PI_2, TAU};
    let phi = anchor_x.atan2(l_s);
    let mut out = Vec::new();
    for phase in [FRAC_PI_2, 3.0 * FRAC_PI_2] {
        let target = phase - phi;
        let k = ((start - target) / TAU).ceil();
        let mut th = target + k * TAU;
        while th <= end {
            out.push(th);
            th += TAU;
        }
    }
    out
}

/// |AB| for a rigid link at θ with A at (x_A, l_s).
pub(crate) fn rope_rigid(l1: f64, l_s: f64, anchor_x: f64, theta: f64) -> f64 {
    let (s, c) = theta.sin_cos();
    anchor_distance(l1, l_s, anchor_x, s, c)
}

/// min and max of sin θ over [a, b] (rad, a ≤ b).
pub(crate) fn sin_range(a: f64, b: f64) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, TAU};
    let mut lo = a.sin().min(b.sin());
    let mut hi = a.sin().max(b.sin());
    // Is some θ ≡ π/2 (max) or 3π/2 (min) inside [a, b]?
    let contains = |phase: f64| {
        let k = ((a - phase) / TAU).ceil();
        phase + k * TAU <= b
    };
    if contains(FRAC_PI_2) {
        hi = 1.0;
    }
    if contains(3.0 * FRAC_PI_2) {
        lo = -1.0;
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rope_range_with_an_anchor_offset_matches_a_dense_scan() {
        // A offset sideways: the shortest |AB| falls at 115°, between the 10° poses.
        let (l1, l_s, x) = (0.2, 0.15, -0.07);
        let grid = PoseGrid::from_degrees(100.0, 260.0, 10.0);
        let (lo, hi) = rigid_rope_range(l1, l_s, x, &grid);
        let n = 200_000;
        let (mut dlo, mut dhi) = (f64::INFINITY, 0.0f64);
        for i in 0..=n {
            let th = grid.start + (grid.end - grid.start) * i as f64 / n as f64;
            let d = rope_rigid(l1, l_s, x, th);
            dlo = dlo.min(d);
            dhi = dhi.max(d);
        }
        assert!(
            (lo - dlo).abs() < 1e-9 && (hi - dhi).abs() < 1e-9,
            "{lo} {dlo} {hi} {dhi}"
        );
        // The grid alone misses the shortest |AB| by more than a millimetre here.
        let grid_lo = grid
            .iter()
            .map(|th| rope_rigid(l1, l_s, x, th))
            .fold(f64::INFINITY, f64::min);
        assert!(grid_lo - lo > 1e-4, "{grid_lo} {lo}");
        let crit = rope_critical_poses(l_s, x, grid.start, grid.end);
        assert_eq!(crit.len(), 1);
        assert!((rope_rigid(l1, l_s, x, crit[0]) - lo).abs() < 1e-12);
    }

    #[test]
    fn probed_values_are_the_capped_values_below_the_cap_and_at_least_it_above() {
        let platform = crate::platform::paper_platform();
        let grid = PoseGrid::from_degrees(90.0, 270.0, 5.0);
        let ev = Evaluator::new(&platform, grid, Objective::Max);
        let hot = HotPoses::default();
        let (mut probed, mut below) = (0, 0);
        // A walk through designs near the paper's, as a Nelder–Mead run makes.
        for i in 0..400 {
            let t = i as f64;
            let g = Geometry {
                l1: 0.25 + 0.02 * (0.37 * t).sin(),
                l_s: 0.30 + 0.02 * (0.23 * t).cos(),
                anchor_x: 0.0,
                pre_extension: 0.01 * (0.11 * t).sin(),
            };
            let spring = g.spring(600.0 + 20.0 * (0.05 * t).cos());
            let exact = ev.score(spring).unwrap().value + 0.5;
            // Caps on both sides of the value, some very close to it.
            for cap in [
                exact * 0.5,
                exact * (1.0 - 1e-10),
                exact * 1.5,
                f64::INFINITY,
            ] {
                let v = ev.value_probed(spring, 0.5, cap, &hot).unwrap();
                let capped = ev.value_capped(spring, 0.5, cap).unwrap();
                // The sweep's warm starts are sharper than score's (Newton's tolerance apart).
                if exact < cap * (1.0 - 1e-11) {
                    assert!((v - exact).abs() <= 1e-12 * exact, "{i} {cap} {v} {exact}");
                    below += 1;
                } else if exact >= cap * (1.0 + 1e-11) {
                    assert!(v >= cap && v <= exact * (1.0 + 1e-12), "{i} {cap} {v}");
                    probed += usize::from(v != capped);
                }
            }
        }
        // The probes decided some of the points above the cap.
        assert!(probed > 0 && below > 0, "{probed} {below}");
    }

    #[test]
    fn sin_range_finds_interior_extremes() {
        let r = |a: f64, b: f64| sin_range(a.to_radians(), b.to_radians());
        let (lo, hi) = r(90.0, 270.0);
        assert!((lo + 1.0).abs() < 1e-12 && (hi - 1.0).abs() < 1e-12);
        let (lo, hi) = r(100.0, 200.0);
        assert!((hi - 100f64.to_radians().sin()).abs() < 1e-12);
        assert!((lo - 200f64.to_radians().sin()).abs() < 1e-12);
        let (lo, hi) = r(0.0, 360.0);
        assert_eq!((lo, hi), (-1.0, 1.0));
    }
}
