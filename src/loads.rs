//! The loads a builder sizes the hardware with, and the link's bending stress (docs/MODEL.md,
//! "Loads for sizing", (L1)–(L7)): each the largest over every payload and pose of the statics
//! (deflection included) and over every sample of every move of the dynamic check, with where
//! it occurs. Computed from plain data: the platform, the pose grid, the moves, a mechanism.

use rayon::prelude::*;
use serde::Serialize;

use crate::dynamics::{run_move, CheckError, DynamicSetup, Move, MoveRun};
use crate::mechanism::{Compensator, Mechanism, MechanismKind};
use crate::model::{Arm, LoopState, Spring};
use crate::platform::geometry::{Beam, Material};
use crate::platform::{LinkMasses, Payload, Platform, PoseGrid};

/// One rope (or, for the direct kind, one anchor's springs) and how many identical copies of it
/// the mechanism has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rope {
    /// Its group as a spring of its own: `stiffness` is this rope's K, so that its tension is
    /// K (d + e) with d = |AB| of its anchor (MODEL.md (M2), (R1)).
    pub spring: Spring,
    /// Springs in parallel on it.
    pub springs: usize,
    /// Identical ropes (one per side).
    pub copies: usize,
}

/// The ropes of a mechanism whose sides are identical: each group of [`Mechanism::spring`]
/// shared out over the sides.
pub fn ropes(m: &Mechanism) -> Vec<Rope> {
    let sides = m.count.sides.max(1);
    m.spring()
        .groups()
        .map(|g| {
            let k_rope = g.stiffness / sides as f64;
            Rope {
                spring: Spring {
                    stiffness: k_rope,
                    ..g
                },
                springs: (k_rope / m.rating.rate).round().max(1.0) as usize,
                copies: sides,
            }
        })
        .collect()
}

/// Where a peak occurs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Where {
    /// θm (deg).
    pub theta_m_deg: f64,
    /// m_tip (kg).
    pub payload_kg: f64,
    /// The move of the design file (from 0) during which it occurs; `None` at rest.
    #[serde(rename = "move", skip_serializing_if = "Option::is_none")]
    pub move_index: Option<usize>,
    /// The time into that move (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_s: Option<f64>,
}

/// A peak value and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// The value (N or Pa).
    pub value: f64,
    /// Where.
    pub at: Where,
}

impl Peak {
    fn none() -> Peak {
        Peak {
            value: f64::NEG_INFINITY,
            at: Where {
                theta_m_deg: f64::NAN,
                payload_kg: f64::NAN,
                move_index: None,
                t_s: None,
            },
        }
    }

    fn offer(&mut self, value: f64, at: &Where) {
        if value > self.value {
            *self = Peak { value, at: *at };
        }
    }
}

/// The link's bending stress at the hub and at B against its yield strength (L6), (L7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkStress {
    /// c: the section's extreme fibre from the neutral axis (m).
    pub extreme_fibre_m: f64,
    /// I (m⁴).
    pub second_moment_m4: f64,
    /// Peak σ at the hub, from |Γcoup| (Pa).
    pub hub: Peak,
    /// Peak σ at B, from |Γa| (Pa).
    pub attachment: Peak,
    /// The material's yield strength (Pa); `None` for a material given by E and ρ without
    /// `link.yield_strength_pa`.
    pub yield_strength_pa: Option<f64>,
    /// Where the yield strength comes from.
    pub yield_source: &'static str,
}

impl LinkStress {
    /// The larger of the two peaks (Pa).
    pub fn max_pa(&self) -> f64 {
        self.hub.value.max(self.attachment.value)
    }

    /// Yield strength over the peak stress; `None` without a yield strength.
    pub fn safety_factor(&self) -> Option<f64> {
        self.yield_strength_pa.map(|y| y / self.max_pa())
    }
}

/// The static safety factor on yield a builder wants of the link at least (warned below).
pub const LINK_SAFETY_FACTOR_MIN: f64 = 2.0;

/// The peak loads of one mechanism.
#[derive(Debug, Clone, PartialEq)]
pub struct SizingLoads {
    /// The mechanism's kind: which loads apply.
    pub kind: MechanismKind,
    /// Tension in one rope, (L1) (N).
    pub rope_tension: Peak,
    /// Force of the rope on one guide, (L2) (N); the rope kind only.
    pub guide_load: Peak,
    /// Force on one side's spring support, (L3) (N); the rope kind only.
    pub support_load: Peak,
    /// Force in one spring, (L4) (N).
    pub spring_tension: Peak,
    /// Force of the springs on one anchor, (L4) (N); the direct kind only.
    pub anchor_load: Peak,
    /// Force on the motor axis, (L5) (N).
    pub axis_reaction: Peak,
    /// The link's bending stress; `None` when the link is not given by its section.
    pub link_stress: Option<LinkStress>,
    /// Moves whose simulation failed (left out of the peaks), and why.
    pub skipped: Vec<String>,
}

/// One state of the link: the loop's quantities and the tip's rate.
struct State<'a> {
    s: &'a LoopState,
    theta_t_dot: f64,
    at: Where,
}

/// The link's section: (c, I, yield strength, its source) when it is given by a section.
fn section(platform: &Platform) -> Option<(f64, f64, Option<f64>, &'static str)> {
    let LinkMasses::Geometry(g) = &platform.link.masses else {
        return None;
    };
    let Beam::Section { section, material } = &g.geometry.beam else {
        return None;
    };
    let p = section.properties().ok()?;
    let (y, source) = match (platform.link.yield_strength_pa, material) {
        (Some(y), _) => (Some(y), "link.yield_strength_pa"),
        (None, Material::Named(m)) => (Some(m.yield_strength()), m.yield_source()),
        (None, Material::Custom { .. }) => (None, "none: give link.yield_strength_pa"),
    };
    Some((section.extreme_fibre(), p.second_moment, y, source))
}

/// The peak loads of `ropes` on the setup's platform over `grid` (statics) and `moves`
/// (dynamics), every payload; `kind` decides which apply.
pub fn sizing_loads(
    setup: &DynamicSetup,
    grid: &PoseGrid,
    moves: &[Move],
    kind: MechanismKind,
    ropes: &[Rope],
) -> SizingLoads {
    let platform = setup.platform;
    let mut loads = SizingLoads {
        kind,
        rope_tension: Peak::none(),
        guide_load: Peak::none(),
        support_load: Peak::none(),
        spring_tension: Peak::none(),
        anchor_load: Peak::none(),
        axis_reaction: Peak::none(),
        link_stress: None,
        skipped: Vec::new(),
    };
    let sec = section(platform);
    let mut skipped = Vec::new();
    let (mut hub, mut at_b) = (Peak::none(), Peak::none());
    let spring = combined(ropes);
    let mut visit = |arm: &Arm, st: &State| {
        offer_state(&mut loads, platform, arm, ropes, st);
        if let Some((c, i, _, _)) = sec {
            // (L6): σ = M c / I, M the bending moment of the section.
            hub.offer(st.s.gamma_coup.abs() * c / i, &st.at);
            at_b.offer(st.s.gamma_a.abs() * c / i, &st.at);
        }
    };
    // The simulations of every payload and move at once (rayon), visited below in order.
    let runs: Vec<Vec<Result<MoveRun, CheckError>>> = platform
        .payloads
        .par_iter()
        .map(|p| {
            let payload = Payload {
                mass: p.mass,
                tuned: p.tuned,
                weight: p.weight,
            };
            // The ropes' combined spring: the series is all the loads need (the dynamic check
            // of the mechanism's own ratings is not repeated here).
            let compensator = Compensator::Ideal(spring);
            moves
                .par_iter()
                .map(|mv| run_move(setup, &compensator, &payload, mv))
                .collect()
        })
        .collect();
    for (p, runs) in platform.payloads.iter().zip(runs) {
        let arm = Arm::new(&platform.link, platform.gravity, p.mass, spring);
        let mut states = Vec::with_capacity(grid.len());
        if arm.for_each_static(grid, |s| states.push(*s)).is_err() {
            skipped.push(format!("the statics of {} kg", p.mass));
        }
        for s in &states {
            let at = Where {
                theta_m_deg: s.theta_m.to_degrees(),
                payload_kg: p.mass,
                move_index: None,
                t_s: None,
            };
            visit(
                &arm,
                &State {
                    s,
                    theta_t_dot: 0.0,
                    at,
                },
            );
        }
        for (k, run) in runs.into_iter().enumerate() {
            let run = match run {
                Ok(r) => r,
                Err(e) => {
                    skipped.push(format!("move {k} with {} kg: {e}", p.mass));
                    continue;
                }
            };
            for sample in &run.series.samples {
                let s = sample.state;
                let at = Where {
                    theta_m_deg: s.theta_m.to_degrees(),
                    payload_kg: p.mass,
                    move_index: Some(k),
                    t_s: Some(sample.t),
                };
                visit(
                    &arm,
                    &State {
                        s: &s,
                        theta_t_dot: sample.theta_t_dot,
                        at,
                    },
                );
            }
        }
    }
    loads.skipped = skipped;
    loads.link_stress = sec.map(|(c, i, y, source)| LinkStress {
        extreme_fibre_m: c,
        second_moment_m4: i,
        hub,
        attachment: at_b,
        yield_strength_pa: y,
        yield_source: source,
    });
    loads
}

/// The ropes as one compensator for the statics: their forces on B add (MODEL.md (M5)).
pub fn combined(ropes: &[Rope]) -> Spring {
    let mut groups = ropes.iter().map(|r| Spring {
        stiffness: r.spring.stiffness * r.copies as f64,
        ..r.spring
    });
    let first = groups.next().unwrap_or(Spring::none(0.0));
    match groups.next() {
        None => first,
        Some(g) => Spring {
            second: Some(crate::model::spring::Group {
                stiffness: g.stiffness,
                l_s: g.l_s,
                anchor_x: g.anchor_x,
                pre_extension: g.pre_extension,
            }),
            ..first
        },
    }
}

/// Offer one state's loads to the peaks: (L1)–(L5).
fn offer_state(
    loads: &mut SizingLoads,
    platform: &Platform,
    arm: &Arm,
    ropes: &[Rope],
    st: &State,
) {
    let s = st.s;
    let b = [arm.l1 * s.theta_a.cos(), arm.l1 * s.theta_a.sin()];
    // The springs' pull on B, every rope of every side: Σ T u_BA (L5).
    let mut pull = [0.0, 0.0];
    let mut support = 0.0;
    for r in ropes {
        let a = [r.spring.anchor_x, r.spring.l_s];
        let ab = [b[0] - a[0], b[1] - a[1]];
        let d = ab[0].hypot(ab[1]);
        // (L1): the rope's tension K_rope (d + e), every spring on it at F_i + k_i x.
        let tension = r.spring.stiffness * (d + r.spring.pre_extension);
        let u = [ab[0] / d, ab[1] / d];
        loads.rope_tension.offer(tension, &st.at);
        loads
            .spring_tension
            .offer(tension / r.springs as f64, &st.at);
        // (L2): the rope comes down from the springs (+y) and leaves towards B.
        let guide = tension * (u[0]).hypot(1.0 + u[1]);
        loads.guide_load.offer(guide, &st.at);
        loads.anchor_load.offer(tension, &st.at);
        support += tension;
        for (p, ui) in pull.iter_mut().zip(u) {
            *p -= r.copies as f64 * tension * ui;
        }
    }
    // (L3): one side's support carries that side's ropes.
    loads.support_load.offer(support, &st.at);
    // (L5): R = l (m_tip + m_lg1)(θ̈t t̂ − θ̇t² r̂) + (m_link + m_tip) g ŷ − Σ T u_BA.
    let (sin_t, cos_t) = s.theta_t.sin_cos();
    let moment = arm.length * (arm.m_tip + arm.masses.m_lg1);
    let w2 = st.theta_t_dot * st.theta_t_dot;
    let inertia = [
        moment * (-s.tip_acc * sin_t - w2 * cos_t),
        moment * (s.tip_acc * cos_t - w2 * sin_t),
    ];
    let weight = (platform.link.mass + arm.m_tip) * platform.gravity;
    let r = [inertia[0] - pull[0], inertia[1] + weight - pull[1]];
    loads.axis_reaction.offer(r[0].hypot(r[1]), &st.at);
}
