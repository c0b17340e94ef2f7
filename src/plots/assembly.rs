//! The build sheet's to-scale assembly drawing: the motor axis O, the rod with the spring
//! support at its top, the rope guide A, the springs, the rope, and the link at the assembly
//! pose (solid) and at both ends of the pose range (light), with the dimensions a builder sets.
//!
//! Geometry (docs/MODEL.md, "Angles and signs" and "The real mechanism"): O at the origin, the
//! rod along +y, A = (0, l_s), B = l1 (cos θ, sin θ), so |AB|² = l1² + l_s² − 2 l1 l_s sin θ.
//! The spring hangs from the support at the rod top, below the hardware allowance; its length is
//! L0 + x with x = |AB| + c. The rope runs from the spring's lower hook down the rod to A, then
//! straight to B. The link is drawn straight (its deflection is not drawn): B is at θ = θm.

use std::path::Path;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::font;
use super::render::{render, DrawResult, Figure, Rendered};
use super::style::{self, bold, font as text, palette, GREY, INK, MUTED};
use crate::error::{Error, InputError};

/// What the drawing shows: plain numbers (SI, degrees).
#[derive(Debug, Clone, PartialEq)]
pub struct AssemblyDrawing {
    /// Figure title.
    pub title: String,
    /// l: the link's length (m).
    pub link_length_m: f64,
    /// l1: attachment B on the link, from the motor axis O (m).
    pub l1_m: f64,
    /// l_s: height of the rope guide A (the pulley) above O (m).
    pub guide_height_m: f64,
    /// Top of the rod (the spring support) above O (m).
    pub rod_height_m: f64,
    /// Hooks and shackles between the support and the spring, drawn at the top (m).
    pub hardware_allowance_m: f64,
    /// L0: the spring's free length (m).
    pub spring_free_length_m: f64,
    /// The spring's outer diameter (m); `None` draws it 25 mm wide and says so.
    pub spring_outer_diameter_m: Option<f64>,
    /// Identical springs in parallel on the side drawn.
    pub springs_per_side: usize,
    /// c: the spring's extension is x = |AB| + c at the nominal setting (m).
    pub rope_offset_m: f64,
    /// θm at which the builder assembles (deg).
    pub assembly_pose_deg: f64,
    /// θm range (deg); the link is drawn at both ends too, lighter.
    pub range_deg: (f64, f64),
}

/// Drawn width of a spring whose outer diameter is not known (m).
const DEFAULT_OD: f64 = 0.025;
/// At most this many springs per side are drawn.
const MAX_SPRINGS: usize = 12;
/// Gap between springs hung side by side (m).
const SPRING_GAP: f64 = 0.005;
/// Width of the rod as drawn (m).
const ROD_WIDTH: f64 = 0.025;
/// Largest drawing area (pixels), before margins.
const MAX_W: f64 = 1500.0;
const MAX_H: f64 = 1800.0;
const MIN_WIDTH: u32 = 1300;
const MARGIN: i32 = 28;
/// Room around the world box for labels (pixels).
const PAD: f64 = 150.0;

/// Render the drawing. Non-finite or non-physical input (l1 outside (0, l], the rod below the
/// guide, a slack spring at the assembly pose, a spring that would reach below the guide) is an
/// [`Error::Input`] naming the field; nothing panics.
pub fn assembly(d: &AssemblyDrawing) -> Result<Rendered, Error> {
    let g = Geometry::new(d).map_err(|(key, msg)| {
        Error::from(InputError::new(Path::new("<assembly drawing>"), key, msg))
    })?;
    font::ensure_registered()?; // the layout measures text
    render(&Layout::new(d, g))
}

/// The validated drawing in world coordinates (m).
#[derive(Debug, Clone, Copy)]
struct Geometry {
    l: f64,
    l1: f64,
    ls: f64,
    rod: f64,
    hw: f64,
    l0: f64,
    od: f64,
    n: usize,
    c: f64,
    /// Assembly pose and range ends (rad).
    theta: f64,
    ends: (f64, f64),
}

fn mm(x: f64) -> String {
    format!("{:.0} mm", x * 1e3)
}

impl Geometry {
    fn new(d: &AssemblyDrawing) -> Result<Geometry, (&'static str, String)> {
        let finite = [
            ("link_length_m", d.link_length_m),
            ("l1_m", d.l1_m),
            ("guide_height_m", d.guide_height_m),
            ("rod_height_m", d.rod_height_m),
            ("hardware_allowance_m", d.hardware_allowance_m),
            ("spring_free_length_m", d.spring_free_length_m),
            (
                "spring_outer_diameter_m",
                d.spring_outer_diameter_m.unwrap_or(1.0),
            ),
            ("rope_offset_m", d.rope_offset_m),
            ("assembly_pose_deg", d.assembly_pose_deg),
            ("range_deg", d.range_deg.0),
            ("range_deg", d.range_deg.1),
        ];
        for (key, v) in finite {
            if !v.is_finite() {
                return Err((key, format!("must be a finite number (got {v})")));
            }
        }
        let positive = [
            ("link_length_m", d.link_length_m),
            ("l1_m", d.l1_m),
            ("guide_height_m", d.guide_height_m),
            ("spring_free_length_m", d.spring_free_length_m),
            (
                "spring_outer_diameter_m",
                d.spring_outer_diameter_m.unwrap_or(1.0),
            ),
        ];
        for (key, v) in positive {
            if v <= 0.0 {
                return Err((key, format!("must be > 0 (got {v})")));
            }
        }
        // Beyond 1 km nothing is a robot arm, and pixel arithmetic would lose its meaning.
        for (key, v) in finite.iter().take(8) {
            if v.abs() > 1e3 {
                return Err((key, format!("is implausibly large (got {v} m)")));
            }
        }
        if d.l1_m > d.link_length_m {
            return Err((
                "l1_m",
                format!(
                    "the attachment B at {} m lies beyond the link's end at {} m",
                    d.l1_m, d.link_length_m
                ),
            ));
        }
        if d.hardware_allowance_m < 0.0 {
            return Err((
                "hardware_allowance_m",
                format!("must be ≥ 0 (got {})", d.hardware_allowance_m),
            ));
        }
        if d.rod_height_m <= d.guide_height_m {
            return Err((
                "rod_height_m",
                format!(
                    "the rod top at {} m is not above the guide at {} m",
                    d.rod_height_m, d.guide_height_m
                ),
            ));
        }
        if d.springs_per_side == 0 || d.springs_per_side > MAX_SPRINGS {
            return Err((
                "springs_per_side",
                format!("must be 1–{MAX_SPRINGS} (got {})", d.springs_per_side),
            ));
        }
        let (a, b) = d.range_deg;
        if a > b || b - a > 360.0 {
            return Err((
                "range_deg",
                format!("must run from low to high over at most 360° (got {a}–{b})"),
            ));
        }
        let g = Geometry {
            l: d.link_length_m,
            l1: d.l1_m,
            ls: d.guide_height_m,
            rod: d.rod_height_m,
            hw: d.hardware_allowance_m,
            l0: d.spring_free_length_m,
            od: d.spring_outer_diameter_m.unwrap_or(DEFAULT_OD),
            n: d.springs_per_side,
            c: d.rope_offset_m,
            theta: d.assembly_pose_deg.to_radians(),
            ends: (a.to_radians(), b.to_radians()),
        };
        let x = g.extension();
        if x < 0.0 {
            return Err((
                "rope_offset_m",
                format!(
                    "the spring's extension at the assembly pose is x = |AB| + c = {} < 0: the rope is slack",
                    mm(x)
                ),
            ));
        }
        if g.hook_y() < g.ls {
            return Err((
                "rod_height_m",
                format!(
                    "at the assembly pose the spring ({} long) and the hardware ({}) reach {} below the guide: the rod is too short",
                    mm(g.l0 + x),
                    mm(g.hw),
                    mm(g.ls - g.hook_y())
                ),
            ));
        }
        Ok(g)
    }

    /// B at θ: l1 (cos θ, sin θ).
    fn b(&self, theta: f64) -> (f64, f64) {
        (self.l1 * theta.cos(), self.l1 * theta.sin())
    }

    /// The link's tip at θ.
    fn tip(&self, theta: f64) -> (f64, f64) {
        (self.l * theta.cos(), self.l * theta.sin())
    }

    /// |AB| at θ: √(l1² + l_s² − 2 l1 l_s sin θ) (MODEL.md, real mechanism).
    fn ab(&self, theta: f64) -> f64 {
        (self.l1 * self.l1 + self.ls * self.ls - 2.0 * self.l1 * self.ls * theta.sin())
            .max(0.0)
            .sqrt()
    }

    /// x = |AB| + c at the assembly pose.
    fn extension(&self) -> f64 {
        self.ab(self.theta) + self.c
    }

    /// Bottom of the hardware, where the spring's upper hook hangs.
    fn support_y(&self) -> f64 {
        self.rod - self.hw
    }

    /// The spring's lower hook at the assembly pose.
    fn hook_y(&self) -> f64 {
        self.support_y() - self.l0 - self.extension()
    }

    /// Width of the springs hung side by side.
    fn springs_width(&self) -> f64 {
        self.n as f64 * self.od + (self.n - 1) as f64 * SPRING_GAP
    }

    /// The rod's centre line (m): left of the springs.
    fn rod_x(&self) -> f64 {
        -(self.springs_width() / 2.0 + 0.03 + ROD_WIDTH / 2.0)
    }

    /// Everything drawn, for the world box.
    fn extent(&self) -> ((f64, f64), (f64, f64)) {
        let mut pts = vec![
            (0.0, 0.0),
            (self.rod_x() - ROD_WIDTH, self.rod),
            (self.springs_width() / 2.0, self.rod),
        ];
        for t in [self.theta, self.ends.0, self.ends.1] {
            pts.push(self.tip(t));
        }
        let fold = |f: fn(&(f64, f64)) -> f64| {
            pts.iter()
                .map(f)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                })
        };
        (fold(|p| p.0), fold(|p| p.1))
    }
}

/// World → pixels, with one scale for both axes.
#[derive(Debug, Clone, Copy)]
struct View {
    scale: f64,
    x0: f64,
    y_top: f64,
    origin: (f64, f64),
}

impl View {
    fn px(&self, (x, y): (f64, f64)) -> (i32, i32) {
        (
            (self.origin.0 + self.scale * (x - self.x0)).round() as i32,
            (self.origin.1 + self.scale * (self.y_top - y)).round() as i32,
        )
    }
}

struct Layout<'a> {
    d: &'a AssemblyDrawing,
    g: Geometry,
    notes: Vec<String>,
    view: View,
    /// x pixel of each vertical dimension column, and its label.
    columns: [(i32, String); 3],
    size: (u32, u32),
}

const LINK: RGBColor = RGBColor(40, 40, 40);
const LIGHT: RGBColor = RGBColor(185, 185, 185);
const ROD: RGBColor = RGBColor(150, 150, 150);
const DIM: RGBColor = RGBColor(120, 40, 40);

impl<'a> Layout<'a> {
    fn new(d: &'a AssemblyDrawing, g: Geometry) -> Layout<'a> {
        let x = g.extension();
        let pose = d.assembly_pose_deg;
        let od_note = match d.spring_outer_diameter_m {
            Some(od) => format!("OD {:.1} mm", od * 1e3),
            None => "OD not given (drawn 25 mm wide)".into(),
        };
        let notes = vec![
            format!(
                "To scale (equal axes; see the scale bar). One side shown: {} spring{} in parallel. The link is drawn straight: its deflection is not drawn.",
                g.n,
                if g.n == 1 { "" } else { "s" }
            ),
            format!(
                "Spring: free length L0 = {}, {od_note}. At the assembly pose θm = {pose}°: |AB| = {}, extension x = |AB| + c = {} (c = {}).",
                mm(g.l0),
                mm(g.ab(g.theta)),
                mm(x),
                mm(g.c)
            ),
            format!(
                "Hooks and shackles between the support at the rod top and the spring: {}. Light lines: the link at θm = {}° and {}°.",
                mm(g.hw),
                d.range_deg.0,
                d.range_deg.1
            ),
        ];
        let header = header_height(&notes);
        let ((x_lo, x_hi), (y_lo, y_hi)) = g.extent();
        let (wx, wy) = ((x_hi - x_lo).max(1e-3), (y_hi - y_lo).max(1e-3));
        let scale = (MAX_W / wx).min(MAX_H / wy);
        let labels = [
            format!("spring {} at {pose}°", mm(g.l0 + x)),
            format!("l_s = {} (guide A)", mm(g.ls)),
            format!("rod {}", mm(g.rod)),
        ];
        let widths: Vec<i32> = labels
            .iter()
            .map(|s| style::text_size(s, style::NOTE + 2.0).0)
            .collect();
        let origin = (PAD, header as f64 + PAD / 2.0);
        let view = View {
            scale,
            x0: x_lo,
            y_top: y_hi,
            origin,
        };
        let spring_right = view.px((g.springs_width() / 2.0, 0.0)).0;
        let right_of_world = view.px((x_hi, 0.0)).0;
        let c1 = spring_right + 30;
        let c2 = c1 + widths[0] + 40;
        let c3 = c2 + widths[1] + 40;
        let right = (c3 + widths[2] + 20).max(right_of_world + PAD as i32);
        let [l0, l1, l2] = labels;
        let width = (right + MARGIN).max(MIN_WIDTH as i32) as u32;
        let height = (origin.1 + scale * wy + PAD) as u32;
        Layout {
            d,
            g,
            notes,
            view,
            columns: [(c1, l0), (c2, l1), (c3, l2)],
            size: (width, height),
        }
    }
}

fn header_height(notes: &[String]) -> i32 {
    let title = style::text_size("Hg", style::TITLE).1 + 2 * MARGIN;
    title + notes.len() as i32 * (style::text_size("Hg", style::NOTE).1 + 10) + MARGIN
}

/// An arrowhead at `tip` pointing along `dir` (pixels).
fn arrow(tip: (i32, i32), dir: (f64, f64), len: f64) -> Vec<(i32, i32)> {
    let n = dir.0.hypot(dir.1).max(1e-9);
    let (ux, uy) = (dir.0 / n, dir.1 / n);
    let (bx, by) = (tip.0 as f64 - ux * len, tip.1 as f64 - uy * len);
    let w = len * 0.35;
    vec![
        tip,
        ((bx - uy * w).round() as i32, (by + ux * w).round() as i32),
        ((bx + uy * w).round() as i32, (by - ux * w).round() as i32),
    ]
}

/// A dimension line from `p` to `q` (pixels) with arrowheads at both ends.
fn dim_line<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: (i32, i32),
    q: (i32, i32),
) -> DrawResult<DB> {
    root.draw(&PathElement::new(vec![p, q], DIM.stroke_width(2)))?;
    let d = ((q.0 - p.0) as f64, (q.1 - p.1) as f64);
    let len = 14.0_f64.min(0.4 * d.0.hypot(d.1));
    root.draw(&Polygon::new(arrow(q, d, len), DIM.filled()))?;
    root.draw(&Polygon::new(arrow(p, (-d.0, -d.1), len), DIM.filled()))
}

fn label<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &str,
    at: (i32, i32),
    pos: Pos,
    size: f64,
    color: RGBColor,
) -> DrawResult<DB> {
    root.draw(&Text::new(
        s.to_string(),
        at,
        text(size).color(&color).pos(pos),
    ))
}

impl Figure for Layout<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (g, v) = (&self.g, &self.view);
        root.fill(&WHITE)?;
        root.draw(&Text::new(
            self.d.title.clone(),
            (self.size.0 as i32 / 2, MARGIN),
            bold(style::TITLE)
                .color(&INK)
                .pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
        let line_h = style::text_size("Hg", style::NOTE).1 + 10;
        let mut y = style::text_size("Hg", style::TITLE).1 + 2 * MARGIN;
        for n in &self.notes {
            label(
                root,
                n,
                (MARGIN, y),
                Pos::new(HPos::Left, VPos::Top),
                style::NOTE,
                MUTED,
            )?;
            y += line_h;
        }
        let left_top = Pos::new(HPos::Left, VPos::Top);
        let o = v.px((0.0, 0.0));
        let a = v.px((0.0, g.ls));

        // The link at both ends of the range, light, with B and the rope to it.
        for t in [g.ends.0, g.ends.1] {
            root.draw(&PathElement::new(
                vec![o, v.px(g.tip(t))],
                LIGHT.stroke_width(5),
            ))?;
            root.draw(&DashedPathElement::new(
                vec![a, v.px(g.b(t))],
                8,
                6,
                palette(0).mix(0.45).stroke_width(2),
            ))?;
            root.draw(&Circle::new(v.px(g.b(t)), 6, LIGHT.filled()))?;
            let tip = v.px(g.tip(t));
            let (dx, dy) = (t.cos(), -t.sin());
            label(
                root,
                &format!("θm = {:.0}°", t.to_degrees()),
                (tip.0 + (dx * 24.0) as i32, tip.1 + (dy * 24.0) as i32),
                Pos::new(HPos::Center, VPos::Center),
                style::NOTE,
                GREY,
            )?;
        }

        // The rod, its support bracket at the top and the guide's bracket.
        let rx = g.rod_x();
        root.draw(&Rectangle::new(
            [
                v.px((rx - ROD_WIDTH / 2.0, g.rod)),
                v.px((rx + ROD_WIDTH / 2.0, 0.0)),
            ],
            ROD.mix(0.5).filled(),
        ))?;
        let bracket_right = g.springs_width() / 2.0 + 0.01;
        root.draw(&PathElement::new(
            vec![v.px((rx, g.rod)), v.px((bracket_right, g.rod))],
            INK.stroke_width(5),
        ))?;
        root.draw(&PathElement::new(
            vec![v.px((rx, g.ls)), a],
            ROD.stroke_width(4),
        ))?;
        label(
            root,
            "support",
            (v.px((rx, g.rod)).0 - 12, v.px((0.0, g.rod)).1),
            Pos::new(HPos::Right, VPos::Center),
            style::NOTE,
            INK,
        )?;

        // The springs: hardware from the support, the coil as a zigzag, a yoke at the hooks.
        let (top, hook) = (g.support_y(), g.hook_y());
        let width = g.springs_width();
        let coils = 24;
        for i in 0..g.n {
            let cx = -width / 2.0 + g.od / 2.0 + i as f64 * (g.od + SPRING_GAP);
            root.draw(&PathElement::new(
                vec![v.px((cx, g.rod)), v.px((cx, top))],
                INK.stroke_width(2),
            ))?;
            root.draw(&Rectangle::new(
                [v.px((cx - g.od / 2.0, top)), v.px((cx + g.od / 2.0, hook))],
                palette(1).mix(0.15).filled(),
            ))?;
            let zig: Vec<(i32, i32)> = (0..=2 * coils)
                .map(|k| {
                    let y = top - (top - hook) * k as f64 / (2 * coils) as f64;
                    let side = match k {
                        0 => 0.0,
                        k if k == 2 * coils => 0.0,
                        k if k % 2 == 1 => -0.5,
                        _ => 0.5,
                    };
                    v.px((cx + side * g.od, y))
                })
                .collect();
            root.draw(&PathElement::new(zig, palette(1).stroke_width(2)))?;
        }
        if g.n > 1 {
            root.draw(&PathElement::new(
                vec![
                    v.px((-width / 2.0 + g.od / 2.0, hook)),
                    v.px((width / 2.0 - g.od / 2.0, hook)),
                ],
                INK.stroke_width(4),
            ))?;
        }

        // The rope: down from the hook to the guide, then straight to B.
        let b = v.px(g.b(g.theta));
        root.draw(&PathElement::new(
            vec![v.px((0.0, hook)), a, b],
            palette(0).stroke_width(3),
        ))?;

        let mid_ab = ((a.0 + b.0) / 2, (a.1 + b.1) / 2);
        label(
            root,
            "rope",
            (mid_ab.0 + 10, mid_ab.1),
            Pos::new(HPos::Left, VPos::Center),
            style::NOTE,
            palette(0),
        )?;

        // The link at the assembly pose.
        let tip = v.px(g.tip(g.theta));
        root.draw(&PathElement::new(vec![o, tip], LINK.stroke_width(8)))?;
        let (dx, dy) = (g.theta.cos(), -g.theta.sin());
        label(
            root,
            &format!("θm = {}° (assembly)", self.d.assembly_pose_deg),
            (tip.0 + (dx * 30.0) as i32, tip.1 + (dy * 30.0) as i32 - 24),
            Pos::new(HPos::Center, VPos::Center),
            style::NOTE + 2.0,
            INK,
        )?;

        // O, A, B.
        root.draw(&Circle::new(o, 11, WHITE.filled()))?;
        root.draw(&Circle::new(o, 11, INK.stroke_width(3)))?;
        root.draw(&Circle::new(o, 3, INK.filled()))?;
        label(
            root,
            "O (motor axis)",
            (o.0 + 16, o.1 + 14),
            left_top,
            style::NOTE,
            INK,
        )?;
        let pulley = ((0.012 * v.scale).round() as i32).max(7) as u32;
        root.draw(&Circle::new(a, pulley, WHITE.filled()))?;
        root.draw(&Circle::new(a, pulley, INK.stroke_width(2)))?;
        label(
            root,
            "A (guide)",
            (a.0 + pulley as i32 + 8, a.1 - 6),
            Pos::new(HPos::Left, VPos::Bottom),
            style::NOTE,
            INK,
        )?;
        root.draw(&Circle::new(b, 8, palette(3).filled()))?;
        label(
            root,
            "B",
            (b.0 + 10, b.1 - 10),
            Pos::new(HPos::Left, VPos::Bottom),
            style::NOTE + 4.0,
            palette(3),
        )?;

        // Vertical dimensions on the right: the spring, l_s, the rod.
        let spans = [(hook, top), (0.0, g.ls), (0.0, g.rod)];
        for ((cx, text_), (lo, hi)) in self.columns.iter().zip(spans) {
            let (p, q) = ((*cx, v.px((0.0, lo)).1), (*cx, v.px((0.0, hi)).1));
            for end in [p, q] {
                root.draw(&PathElement::new(
                    vec![(end.0 - 10, end.1), (end.0 + 10, end.1)],
                    DIM.stroke_width(1),
                ))?;
            }
            dim_line(root, p, q)?;
            label(
                root,
                text_,
                (cx + 8, (p.1 + q.1) / 2),
                Pos::new(HPos::Left, VPos::Center),
                style::NOTE + 2.0,
                DIM,
            )?;
        }
        // Extension lines from the levels to the columns.
        let far = self.columns[2].0 + 10;
        for y in [hook, top] {
            let p = v.px((width / 2.0, y));
            root.draw(&DashedPathElement::new(
                vec![p, (self.columns[0].0 + 10, p.1)],
                4,
                4,
                DIM.mix(0.5).stroke_width(1),
            ))?;
        }
        for y in [0.0, g.ls, g.rod] {
            let p = v.px((0.0, y));
            root.draw(&DashedPathElement::new(
                vec![(p.0 + 14, p.1), (far, p.1)],
                4,
                4,
                DIM.mix(0.5).stroke_width(1),
            ))?;
        }

        // Dimensions along the link at the assembly pose, on the side away from the guide.
        let (ux, uy) = (g.theta.cos(), g.theta.sin());
        let mut n = (-uy, ux);
        let mid = (0.5 * g.l1 * ux, 0.5 * g.l1 * uy);
        if n.0 * (0.0 - mid.0) + n.1 * (g.ls - mid.1) > 0.0 {
            n = (-n.0, -n.1);
        }
        let off = |p: (f64, f64), px: f64| {
            let q = v.px(p);
            (
                q.0 + (n.0 * px).round() as i32,
                q.1 - (n.1 * px).round() as i32,
            )
        };
        for (len, px, s) in [
            (g.l1, 46.0, format!("l1 = {}", mm(g.l1))),
            (g.l, 100.0, format!("link {}", mm(g.l))),
        ] {
            let end = (len * ux, len * uy);
            for e in [(0.0, 0.0), end] {
                root.draw(&PathElement::new(
                    vec![off(e, 12.0), off(e, px + 10.0)],
                    DIM.mix(0.5).stroke_width(1),
                ))?;
            }
            dim_line(root, off((0.0, 0.0), px), off(end, px))?;
            let at = off((0.5 * len * ux, 0.5 * len * uy), px + 30.0);
            let h = if n.0 > 0.3 {
                HPos::Left
            } else if n.0 < -0.3 {
                HPos::Right
            } else {
                HPos::Center
            };
            let vp = if n.1 > 0.3 {
                VPos::Bottom
            } else if n.1 < -0.3 {
                VPos::Top
            } else {
                VPos::Center
            };
            label(root, &s, at, Pos::new(h, vp), style::NOTE + 2.0, DIM)?;
        }

        // A scale bar, bottom left.
        let bar_m = [
            0.05, 0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0,
        ]
        .into_iter()
        .find(|m| m * v.scale >= 150.0)
        .unwrap_or(100.0);
        let y0 = self.size.1 as i32 - MARGIN - 10;
        let (x0, x1) = (MARGIN, MARGIN + (bar_m * v.scale).round() as i32);
        root.draw(&Rectangle::new([(x0, y0 - 8), (x1, y0)], INK.filled()))?;
        label(
            root,
            &mm(bar_m),
            (x1 + 10, y0 - 4),
            Pos::new(HPos::Left, VPos::Center),
            style::NOTE,
            INK,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> AssemblyDrawing {
        AssemblyDrawing {
            title: "t".into(),
            link_length_m: 2.02,
            l1_m: 0.25,
            guide_height_m: 0.30,
            rod_height_m: 1.2,
            hardware_allowance_m: 0.05,
            spring_free_length_m: 0.381,
            spring_outer_diameter_m: Some(0.0508),
            springs_per_side: 1,
            rope_offset_m: 0.0,
            assembly_pose_deg: 180.0,
            range_deg: (90.0, 270.0),
        }
    }

    #[test]
    fn the_spring_hangs_below_the_hardware_and_its_hook_follows_the_rope() {
        let g = Geometry::new(&paper()).unwrap();
        // At 180°: |AB| = √(l1² + l_s²) (sin θ = 0).
        assert!((g.ab(g.theta) - (0.25f64.powi(2) + 0.09).sqrt()).abs() < 1e-12);
        // Rope from hook to B: down to the guide, then |AB|; equal to rod − hw − L0 − l_s − c
        // at every pose (the rope is inextensible).
        let rope = (g.hook_y() - g.ls) + g.ab(g.theta);
        assert!((rope - (1.2 - 0.05 - 0.381 - 0.30 - 0.0)).abs() < 1e-12);
    }
}
