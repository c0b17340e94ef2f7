//! The arm being compensated, as plain data: the flexible link, the motor, the payloads, gravity
//! and the pose range (MODEL.md, "The paper's platform"). Everything here can be built in code;
//! the design file is one way to fill it in (`io::design`).

pub mod geometry;

use geometry::{GeometryError, LinkGeometry};

/// How far λ = l1/l may move from where the lumped masses were identified before outputs flag
/// the design as extrapolated.
pub const IDENTIFIED_LAMBDA_SPAN: f64 = 0.1;

/// The flexible link (MODEL.md, "The paper's platform" and "The link from its geometry").
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// l (m).
    pub length: f64,
    /// EI (N·m²).
    pub flexural_rigidity: f64,
    /// Total link mass (kg), hardware included, payload excluded.
    pub mass: f64,
    /// Where the lumped masses come from.
    pub masses: LinkMasses,
    /// `link.yield_strength_pa`: overrides the material's yield strength in the stress check
    /// (Pa); `None` uses the material's.
    pub yield_strength_pa: Option<f64>,
    /// `link.damping_ratio`: the modal damping ratio ζ of the first flexible mode (MODEL.md,
    /// (2) with (Z1)); 0, the default, is the undamped worst case.
    pub damping_ratio: f64,
}

/// The four lumped masses as identified at one l1 (MODEL.md, "When the design moves l1").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdentifiedMasses {
    /// m_la1 (kg), inertial mass of the base section.
    pub m_la1: f64,
    /// m_la2 (kg), inertial mass of the attachment section, identified at `l1_ref`.
    pub m_la2: f64,
    /// m_lg1 (kg), gravitational mass of the base section.
    pub m_lg1: f64,
    /// m_lg2 (kg), gravitational mass of the attachment section, identified at `l1_ref`.
    pub m_lg2: f64,
    /// l1 (m) at which the lumped masses were identified.
    pub l1_ref: f64,
}

/// A link described as built: the lumped masses follow from its geometry at every l1 (MODEL.md,
/// (G6)–(G17)). The exact first frequency with the tuned payload is computed once, here.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricMasses {
    /// Section, material, length and hardware.
    pub geometry: LinkGeometry,
    /// The tuned payload (kg) the inertial masses are calibrated with.
    pub tuned_payload: f64,
    /// g (m/s²), for the static sag of the calibration (G14).
    pub gravity: f64,
    /// Exact Euler–Bernoulli first frequency ω (rad/s) with the tuned payload (G10)–(G13).
    pub omega_exact: f64,
    /// m_lg1 (kg), (G6): independent of l1.
    pub m_lg1: f64,
}

/// Identified masses (scaled with λ by the identified rule, flagged when extrapolated) or
/// masses from the geometry (exact in λ, never flagged).
#[derive(Debug, Clone, PartialEq)]
pub enum LinkMasses {
    /// Identified at one l1.
    Identified(IdentifiedMasses),
    /// From the geometry.
    Geometry(Box<GeometricMasses>),
}

/// The four lumped masses at a given λ (MODEL.md, "When the design moves l1").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedMasses {
    /// m_la1 (kg).
    pub m_la1: f64,
    /// m_la2 (kg).
    pub m_la2: f64,
    /// m_lg1 (kg).
    pub m_lg1: f64,
    /// m_lg2 (kg).
    pub m_lg2: f64,
}

impl Link {
    /// A link with identified masses.
    pub fn identified(length: f64, flexural_rigidity: f64, mass: f64, m: IdentifiedMasses) -> Link {
        Link {
            length,
            flexural_rigidity,
            mass,
            masses: LinkMasses::Identified(m),
            yield_strength_pa: None,
            damping_ratio: 0.0,
        }
    }

    /// A link from its geometry, its masses calibrated with the tuned payload `m_tip` under
    /// gravity `g` (MODEL.md, (G1)–(G17)). Refused when the calibration is impossible at the
    /// middle of the link (checked again per l1 by [`Link::check_masses_at`]).
    pub fn from_geometry(
        geometry: LinkGeometry,
        m_tip: f64,
        g: f64,
    ) -> Result<Link, GeometryError> {
        let ei = geometry.ei()?;
        let mass = geometry.link_mass()?;
        let omega_exact = geometry.exact_first_frequency(m_tip)?;
        let length = geometry.length;
        let m_lg1 = geometry.rigid_masses(0.5 * length)?.m_lg1;
        geometry.lumped_with_frequency(m_tip, g, 0.5 * length, omega_exact)?;
        Ok(Link {
            length,
            flexural_rigidity: ei,
            mass,
            masses: LinkMasses::Geometry(Box::new(GeometricMasses {
                geometry,
                tuned_payload: m_tip,
                gravity: g,
                omega_exact,
                m_lg1,
            })),
            yield_strength_pa: None,
            damping_ratio: 0.0,
        })
    }

    /// The lumped masses at l1. Identified: MODEL.md, "When the design moves l1" (base-section
    /// masses stay; attachment-section masses scale with (1 − λ)/(1 − λ_ref)). From geometry:
    /// (G6), (G7) and the calibrated (G8), (G9) at this l1; where the calibration is impossible
    /// (refused at load time by [`Link::check_masses_at`]) the rigid-body values.
    pub fn masses_at(&self, l1: f64) -> LumpedMasses {
        match &self.masses {
            LinkMasses::Identified(m) => {
                let scale = (self.length - l1) / (self.length - m.l1_ref);
                LumpedMasses {
                    m_la1: m.m_la1,
                    m_la2: m.m_la2 * scale,
                    m_lg1: m.m_lg1,
                    m_lg2: m.m_lg2 * scale,
                }
            }
            LinkMasses::Geometry(g) => match g.lumped_at(l1) {
                Ok(m) => m,
                Err(_) => match g.geometry.rigid_masses(l1) {
                    Ok(r) => LumpedMasses {
                        m_la1: r.m_la1,
                        m_la2: r.m_la2,
                        m_lg1: r.m_lg1,
                        m_lg2: r.m_lg2,
                    },
                    Err(_) => LumpedMasses {
                        m_la1: g.m_lg1,
                        m_la2: g.m_lg1,
                        m_lg1: g.m_lg1,
                        m_lg2: g.m_lg1,
                    },
                },
            },
        }
    }

    /// Can the masses be computed at l1? Always for identified masses; from geometry, the
    /// calibration (G14)–(G16) must succeed.
    pub fn check_masses_at(&self, l1: f64) -> Result<(), GeometryError> {
        match &self.masses {
            LinkMasses::Identified(_) => Ok(()),
            LinkMasses::Geometry(g) => g.lumped_at(l1).map(|_| ()),
        }
    }

    /// m_lg1 (kg): the same at every l1 under both rules.
    pub fn base_gravitational_mass(&self) -> f64 {
        match &self.masses {
            LinkMasses::Identified(m) => m.m_lg1,
            LinkMasses::Geometry(g) => g.m_lg1,
        }
    }

    /// The exact first frequency (Hz) the geometric masses are calibrated to; `None` for
    /// identified masses.
    pub fn exact_first_frequency_hz(&self) -> Option<f64> {
        match &self.masses {
            LinkMasses::Identified(_) => None,
            LinkMasses::Geometry(g) => Some(g.omega_exact / (2.0 * std::f64::consts::PI)),
        }
    }

    /// λ = l1/l.
    pub fn lambda(&self, l1: f64) -> f64 {
        l1 / self.length
    }

    /// Is l1 far from where the lumped masses were identified? (MODEL.md: say so.) Far means λ
    /// moved by more than [`IDENTIFIED_LAMBDA_SPAN`]: the attachment-section masses are then
    /// scaled by more than ~10 %, beyond what one identification supports. Never for masses
    /// from geometry, which hold at every l1.
    pub fn outside_identified_model(&self, l1: f64) -> bool {
        match &self.masses {
            LinkMasses::Identified(m) => {
                (l1 - m.l1_ref).abs() > IDENTIFIED_LAMBDA_SPAN * self.length
            }
            LinkMasses::Geometry(_) => false,
        }
    }

    /// l g (m_tip + m_lg1): the rigid gravity moment of a payload (MODEL.md, rigid balance).
    pub fn gravity_moment(&self, g: f64, m_tip: f64) -> f64 {
        self.length * g * (m_tip + self.base_gravitational_mass())
    }
}

impl GeometricMasses {
    /// The calibrated lumped masses at l1 (G6)–(G17).
    pub fn lumped_at(&self, l1: f64) -> Result<LumpedMasses, GeometryError> {
        let p = self.geometry.lumped_with_frequency(
            self.tuned_payload,
            self.gravity,
            l1,
            self.omega_exact,
        )?;
        Ok(LumpedMasses {
            m_la1: p.m_la1,
            m_la2: p.m_la2,
            m_lg1: p.m_lg1,
            m_lg2: p.m_lg2,
        })
    }
}

/// The harmonic-drive motor, all referred to the gearbox output (MODEL.md, motor subsystem).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// n_r.
    pub gear_ratio: f64,
    /// K_m (N·m/A).
    pub torque_constant: f64,
    /// J (kg·m²).
    pub inertia: f64,
    /// ν (N·m·s/rad).
    pub viscous_friction: f64,
    /// Static/Coulomb friction while moving (N·m).
    pub static_friction: f64,
    /// Peak torque rating (N·m).
    pub peak_torque: f64,
    /// Continuous (RMS) torque rating (N·m).
    pub continuous_torque: f64,
}

/// One tip payload.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Payload {
    /// m_tip (kg).
    pub mass: f64,
    /// The payload the compensator is tuned for.
    pub tuned: bool,
    /// Weight in the search objective (default 1 for the tuned payload, 0 for the others).
    pub weight: f64,
}

/// The pose range, in degrees as the user gave it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseRange {
    /// First motor angle θm (deg).
    pub from_deg: f64,
    /// Last motor angle, always included (deg).
    pub to_deg: f64,
    /// Grid step (deg).
    pub step_deg: f64,
}

impl PoseRange {
    /// The grid in radians.
    pub fn grid(&self) -> PoseGrid {
        PoseGrid::from_degrees(self.from_deg, self.to_deg, self.step_deg)
    }
}

/// The arm: link, motor, payloads and gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct Platform {
    /// The flexible link.
    pub link: Link,
    /// The motor.
    pub motor: Motor,
    /// The payloads; exactly one is tuned.
    pub payloads: Vec<Payload>,
    /// g (m/s²).
    pub gravity: f64,
}

impl Platform {
    /// The tuned payload; a platform without one (an invalid platform) gives the first.
    pub fn tuned_payload(&self) -> &Payload {
        self.payloads
            .iter()
            .find(|p| p.tuned)
            .unwrap_or(&self.payloads[0])
    }
}

/// Motor angles θm (rad) from `start` to `end` by `step`, the end always included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseGrid {
    /// First pose (rad).
    pub start: f64,
    /// Last pose, always included (rad).
    pub end: f64,
    /// Step (rad).
    pub step: f64,
}

impl PoseGrid {
    /// The grid of a range given in degrees.
    pub fn from_degrees(from_deg: f64, to_deg: f64, step_deg: f64) -> PoseGrid {
        PoseGrid {
            start: from_deg.to_radians(),
            end: to_deg.to_radians(),
            step: step_deg.to_radians(),
        }
    }

    /// Number of poses: the whole steps plus the end point when it falls between steps.
    pub fn len(&self) -> usize {
        let span = self.end - self.start;
        let whole = (span / self.step * (1.0 + 1e-12)).floor();
        let n = whole as usize + 1;
        if span - whole * self.step > 1e-9 * self.step {
            n + 1
        } else {
            n
        }
    }

    /// Never: a grid always holds its start.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The i-th pose (rad).
    #[inline]
    pub fn theta(&self, i: usize) -> f64 {
        (self.start + i as f64 * self.step).min(self.end)
    }

    /// Every pose, in order (rad).
    pub fn iter(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|i| self.theta(i))
    }

    /// Every pose with its sine and cosine, [θ, sin θ, cos θ], for inner loops that need them
    /// at every call.
    pub fn sin_cos_table(&self) -> Vec<[f64; 3]> {
        self.iter()
            .map(|th| {
                let (s, c) = th.sin_cos();
                [th, s, c]
            })
            .collect()
    }

    /// The same range with a coarser step, for a search's inner loop: the largest whole multiple
    /// of this grid's step not above `step` (at least the step itself), so that every pose of
    /// the coarse grid is a pose of this one and an objective's worst case over the coarse grid
    /// never exceeds the worst case over this grid.
    pub fn coarsened(&self, step: f64) -> PoseGrid {
        let k = (step / self.step * (1.0 + 1e-12)).floor().max(1.0);
        PoseGrid {
            step: self.step * k,
            ..*self
        }
    }
}

impl Platform {
    /// The paper's platform (MODEL.md, Table 1): its identified link and motor, payloads of
    /// 1.83, 2.13 (tuned) and 2.43 kg, only the tuned one weighted.
    pub fn cambera2018() -> Platform {
        let masses = IdentifiedMasses {
            m_la1: 0.117,
            m_la2: 0.032,
            m_lg1: 0.137,
            m_lg2: 0.080,
            l1_ref: 0.250,
        };
        Platform {
            link: Link::identified(2.02, 841.78, 0.27, masses),
            motor: Motor {
                gear_ratio: 100.0,
                torque_constant: 7.4e-3,
                inertia: 6.19,
                viscous_friction: 2.16,
                static_friction: 18.18,
                peak_torque: 157.0,
                continuous_torque: 108.0,
            },
            payloads: [(1.83, false), (2.13, true), (2.43, false)]
                .into_iter()
                .map(|(mass, tuned)| Payload {
                    mass,
                    tuned,
                    weight: f64::from(u8::from(tuned)),
                })
                .collect(),
            gravity: 9.81,
        }
    }
}

/// [`Platform::cambera2018`] with its three payloads all weighted: for the unit tests of the
/// layers that take a platform.
#[cfg(test)]
pub(crate) fn paper_platform() -> Platform {
    let mut p = Platform::cambera2018();
    for payload in &mut p.payloads {
        payload.weight = 1.0;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_includes_both_ends() {
        let g = PoseGrid::from_degrees(90.0, 270.0, 1.0);
        assert_eq!(g.len(), 181);
        assert!((g.theta(180) - 270f64.to_radians()).abs() < 1e-12);
        let g = PoseGrid::from_degrees(90.0, 100.0, 3.0);
        assert_eq!(g.len(), 5); // 90 93 96 99 100
        assert!((g.theta(4) - 100f64.to_radians()).abs() < 1e-12);
        let g = PoseGrid::from_degrees(180.0, 180.0, 1.0);
        assert_eq!(g.len(), 1);
    }
}
