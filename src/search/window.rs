//! The window of pre-extensions e that keep the springs within rating for a rope range
//! (MODEL.md, "The real mechanism": x = d + e − F_i/k_i).

use crate::mechanism::{Limit, MechanismKind, RodLimits, SpringRating};

/// The range of pre-extensions e that keep the springs within rating for a rope range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreExtensionWindow {
    /// Smallest admissible e (m).
    pub lo: f64,
    /// Largest admissible e (m).
    pub hi: f64,
    /// The upper limit that sets `hi`.
    pub binding: Limit,
}

impl PreExtensionWindow {
    /// MODEL.md's constraints with x = d + e − F_i/k_i: x ≥ margin at the shortest rope; x within
    /// the usable extension (which also keeps F ≤ max load) and, for the rope kind, the rod tall
    /// enough at the longest. `room` = (below, above) is extra room kept at the shortest and the
    /// longest rope (m): 0 for the rigid rope range; the deflection's measured excess when a
    /// design has to be moved back inside its limits.
    pub fn new(
        rating: &SpringRating,
        rod: &RodLimits,
        kind: MechanismKind,
        l_s: f64,
        rope: (f64, f64),
        room: (f64, f64),
    ) -> Self {
        let off = rating.tension_offset();
        let lo = off + rod.slack_margin + room.0 - rope.0;
        let ext = rating.usable_extension() + off - rope.1 - room.1;
        let rod_hi = rod.height_limit - rod.hardware_allowance - l_s - rating.free_length + off
            - rope.1
            - room.1;
        let ext_binding = if rating.usable_extension() < rating.max_extension {
            Limit::OverLoad
        } else {
            Limit::OverExtension
        };
        if ext <= rod_hi || kind == MechanismKind::Direct {
            PreExtensionWindow {
                lo,
                hi: ext,
                binding: ext_binding,
            }
        } else {
            PreExtensionWindow {
                lo,
                hi: rod_hi,
                binding: Limit::RodHeight,
            }
        }
    }

    /// The window of a direct spring with a cable of 0 to `cable_max` m in series: e is
    /// F_i/k_i − L0 − cable (MODEL.md, (M3)), so only e in [e0 − cable_max, e0] can be built.
    /// A closed result names the limit that closes it: slack when even no cable leaves the
    /// spring short of its free length (plus the margin) at the shortest |AB|.
    pub fn with_cable(self, rating: &SpringRating, cable_max: f64) -> Self {
        let e0 = rating.tension_offset() - rating.free_length;
        let (lo, hi) = (self.lo.max(e0 - cable_max), self.hi.min(e0));
        let binding = if e0 < self.lo {
            Limit::Slack
        } else {
            self.binding
        };
        PreExtensionWindow { lo, hi, binding }
    }

    /// Does any e fit?
    pub fn is_open(&self) -> bool {
        self.lo <= self.hi
    }

    /// hi − lo (m); negative when closed.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }
}
