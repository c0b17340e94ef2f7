//! The sector the link sweeps over the pose range (MODEL.md, "The swept sector", (M6)): a direct
//! spring's anchor A = (x_A, l_s) inside it would be hit by the link, unless the anchor stands on
//! a post beside the link's plane (`[mechanism] anchor_beside_link`). The search keeps every
//! anchor outside it; bounds wholly inside it are refused.

use std::f64::consts::TAU;

/// The points at most `radius` from the motor axis O whose polar angle (counter-clockwise from
/// θ = 0°, MODEL.md's angles) lies in the pose range [from, to].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweptSector {
    /// The link's length l (m).
    pub radius: f64,
    /// The pose range's first pose (rad).
    pub from: f64,
    /// Its last pose (rad), ≥ `from`.
    pub to: f64,
    /// The straight edges' far ends, see [`SweptSector::edges`]: computed once (the search
    /// asks for the distance at every point it tries).
    ends: [(f64, f64); 2],
}

/// The distance from p to the segment from O to q.
fn to_segment(p: (f64, f64), q: (f64, f64)) -> f64 {
    let qq = q.0 * q.0 + q.1 * q.1;
    let t = if qq > 0.0 {
        ((p.0 * q.0 + p.1 * q.1) / qq).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - t * q.0).hypot(p.1 - t * q.1)
}

impl SweptSector {
    /// The sector of a link of length `radius` over poses `from`..`to` (rad).
    pub fn new(radius: f64, from: f64, to: f64) -> SweptSector {
        let ends = [
            (radius * from.cos(), radius * from.sin()),
            (radius * to.cos(), radius * to.sin()),
        ];
        SweptSector {
            radius,
            from,
            to,
            ends,
        }
    }

    fn full_turn(&self) -> bool {
        self.to - self.from >= TAU
    }

    /// Is the polar angle `a` (rad) within the pose range, modulo a turn? (M6)
    pub fn covers(&self, a: f64) -> bool {
        self.full_turn() || {
            let k = ((self.from - a) / TAU).ceil();
            a + k * TAU <= self.to
        }
    }

    /// Does [a_lo, a_hi] (rad, a_lo ≤ a_hi, less than a turn) lie within the pose range?
    fn covers_interval(&self, a_lo: f64, a_hi: f64) -> bool {
        self.full_turn() || {
            let k = ((self.from - a_lo) / TAU).ceil();
            a_hi + k * TAU <= self.to
        }
    }

    /// The sector's straight edges: the link at its first and last pose.
    fn edges(&self) -> [(f64, f64); 2] {
        self.ends
    }

    /// The signed distance of p = (x, y) from the sector's boundary (m): positive outside (the
    /// distance to the nearest point the link sweeps), negative inside (minus the distance to
    /// the nearest point it does not), 0 on the boundary (M6).
    pub fn signed_distance(&self, (x, y): (f64, f64)) -> f64 {
        let r = x.hypot(y);
        if self.full_turn() {
            return r - self.radius;
        }
        let [e1, e2] = self.edges();
        let edge = to_segment((x, y), e1).min(to_segment((x, y), e2));
        let within = r > 0.0 && self.covers(y.atan2(x));
        if within && r <= self.radius {
            -edge.min(self.radius - r)
        } else if within {
            edge.min(r - self.radius)
        } else {
            edge
        }
    }

    /// Is p strictly inside the sector (where the link would hit an anchor)?
    pub fn contains(&self, p: (f64, f64)) -> bool {
        self.signed_distance(p) < 0.0
    }

    /// Does the box xs × ys reach into the sector? Sampled on a 129 × 129 grid over it (for
    /// what the report says; the search checks every anchor itself).
    pub fn overlaps_box(&self, xs: (f64, f64), ys: (f64, f64)) -> bool {
        let n = 128;
        (0..=n).any(|i| {
            let x = xs.0 + (xs.1 - xs.0) * i as f64 / n as f64;
            (0..=n).any(|j| self.contains((x, ys.0 + (ys.1 - ys.0) * j as f64 / n as f64)))
        })
    }

    /// Is the whole box xs × ys (ys > 0: above the axis) inside the sector? Exactly: its four
    /// corners within the radius (the disc is convex) and the polar angles it spans, those of
    /// its corners (a box above O does not contain O), within the pose range.
    pub fn holds_box(&self, xs: (f64, f64), ys: (f64, f64)) -> bool {
        let corners = [(xs.0, ys.0), (xs.0, ys.1), (xs.1, ys.0), (xs.1, ys.1)];
        if corners
            .iter()
            .any(|&(x, y)| x.hypot(y) > self.radius || y <= 0.0)
        {
            return false;
        }
        let angles = corners.map(|(x, y)| y.atan2(x));
        let lo = angles.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = angles.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        self.covers_interval(lo, hi)
    }
}

/// Where a mechanism's anchors may sit relative to the link's plane, for what the report and the
/// build sheet say.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnchorRule {
    /// The rope kind: the guide and the rod stand beside the link's plane by construction, as in
    /// the paper.
    GuideBesideLink,
    /// The direct kind with `anchor_beside_link`: the anchors stand on posts beside the link's
    /// plane, so the link may pass them; the sector is no constraint.
    AnchorBesideLink {
        /// The sector the link sweeps.
        sector: SweptSector,
    },
    /// The direct kind, anchors in the link's plane: every anchor is kept outside the sector.
    OutsideSector {
        /// The sector the link sweeps.
        sector: SweptSector,
        /// Part of the anchor bounds lies inside it.
        bounds_overlap: bool,
    },
}

impl AnchorRule {
    /// The rule of a search's bounds for a link of `length` over poses `from_deg`..`to_deg`.
    pub fn of(bounds: &super::SearchBounds, length: f64, from_deg: f64, to_deg: f64) -> AnchorRule {
        let sector = SweptSector::new(length, from_deg.to_radians(), to_deg.to_radians());
        match (bounds.kind, bounds.anchor_beside_link) {
            (crate::mechanism::MechanismKind::RopeOverGuide, _) => AnchorRule::GuideBesideLink,
            (_, true) => AnchorRule::AnchorBesideLink { sector },
            (_, false) => AnchorRule::OutsideSector {
                sector,
                bounds_overlap: sector.overlaps_box(bounds.anchor_x, bounds.l_s),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(d: f64) -> f64 {
        d.to_radians()
    }

    #[test]
    fn signed_distance_matches_a_dense_boundary_scan() {
        // 0.41 m over 126.4°–223.4°: the distance to the boundary (two edges and the arc),
        // sampled densely, against the closed form, at points inside and outside.
        let s = SweptSector::new(0.41, deg(126.4), deg(223.4));
        let mut boundary = Vec::new();
        let n = 20_000;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            for a in [s.from, s.to] {
                boundary.push((0.41 * t * a.cos(), 0.41 * t * a.sin()));
            }
            let a = s.from + t * (s.to - s.from);
            boundary.push((0.41 * a.cos(), 0.41 * a.sin()));
        }
        for p in [
            (-0.08, 0.11),
            (-0.2, 0.05),
            (0.05, 0.2),
            (-0.5, 0.1),
            (-0.3, 0.35),
            (0.0, 0.27),
        ] {
            let d = boundary
                .iter()
                .map(|b| (p.0 - b.0).hypot(p.1 - b.1))
                .fold(f64::INFINITY, f64::min);
            let a = p.1.atan2(p.0).to_degrees();
            let inside = p.0.hypot(p.1) < 0.41 && (126.4..=223.4).contains(&a);
            let got = s.signed_distance(p);
            assert!((got.abs() - d).abs() < 1e-4, "{p:?}: {got} vs {d}");
            assert_eq!(got < 0.0, inside, "{p:?}");
        }
    }

    #[test]
    fn boxes_half_inside_overlap_and_boxes_wholly_inside_are_held() {
        let s = SweptSector::new(0.41, deg(100.0), deg(260.0));
        // x −0.08…0.05, height 0.11…0.27: the left part is inside (126° at (−0.08, 0.11)).
        assert!(s.overlaps_box((-0.08, 0.05), (0.11, 0.27)));
        assert!(!s.holds_box((-0.08, 0.05), (0.11, 0.27)));
        // Right of the vertical: the link never goes there.
        assert!(!s.overlaps_box((0.0, 0.05), (0.11, 0.27)));
        // x −0.2…−0.1, height 0.05…0.1: angles 153°–117°, radius under 0.23 m.
        assert!(s.holds_box((-0.2, -0.1), (0.05, 0.1)));
        // Beyond the link's length it is not held.
        assert!(!s.holds_box((-0.5, -0.1), (0.05, 0.1)));
        // A pose range wrapping past 360°: 300°–420° covers 0°–60° above the axis.
        let w = SweptSector::new(1.0, deg(300.0), deg(420.0));
        assert!(w.contains((0.3, 0.2)));
        assert!(!w.contains((-0.3, 0.2)));
        assert!(w.holds_box((0.2, 0.3), (0.1, 0.2)));
    }
}
