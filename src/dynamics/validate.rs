//! `gravcomp validate`: drive the simulation with a measured θm(t) and compare the measured
//! signals with the simulated ones, as the paper does (section 4): per signal
//! fit = 100·(1 − ‖y − ŷ‖² / ‖y − ȳ‖²) % and the largest error.
//!
//! The measured CSV: a header line, then one row per sample, comma-separated; blank lines and
//! lines starting with `#` are skipped. Columns are found by name (the names of `simulate`'s own
//! CSV, so its output can be fed back); others are listed as ignored.
//!
//! | column | unit | |
//! |---|---|---|
//! | `t_s` | s | required, strictly increasing |
//! | `theta_m_deg` | deg | required: the motor angle that drives the simulation |
//! | `theta_t_deg` | deg | tip angle (chord from the motor axis) |
//! | `tip_x_m`, `tip_y_m` | m | tip position, l·(cos θt, sin θt) from the motor axis |
//! | `gamma_coup_nm` | N·m | coupling torque |
//! | `gamma_a_nm` | N·m | bending moment at the attachment point |
//!
//! θm(t) between samples: the natural cubic spline through the samples (C², so the integrator
//! can work on θt − θm). The motor torque uses θ̇m and θ̈m from local quadratic least-squares
//! fits over ±25 ms (at least ±2 samples), which do not amplify sample noise as the spline's
//! derivatives would. The link starts at static equilibrium at the first sample (the measurement is
//! assumed to start at rest).

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::simulate::{simulate_at, SimOptions, MAX_OUTPUT_ROWS};
use super::trajectory::{MotorPath, MotorSample, MAX_DURATION_S};
use crate::design::{Design, Payload};
use crate::error::{Error, InputError, Location};
use crate::model::{Arm, Spring};
use crate::tomlfile::MAX_INPUT_BYTES;

/// Measured motor angles beyond this (deg) are refused as a unit or column mix-up.
pub const MAX_ANGLE_DEG: f64 = 3600.0;
/// Fewer samples than this cannot define a trajectory and a fit.
pub const MIN_ROWS: usize = 4;
/// Half-width of the local fits for θ̇m, θ̈m (s).
pub const DERIVATIVE_WINDOW_S: f64 = 0.025;
/// Below this |θ̇m| (rad/s) a measured motor counts as at rest (friction rule).
pub const AT_REST_RAD_PER_S: f64 = 1e-3;

/// A comparable measured signal: its column, unit and how to get it from the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    TipAngle,
    TipX,
    TipY,
    CouplingTorque,
    AttachmentTorque,
}

impl Signal {
    pub const ALL: [Signal; 5] = [
        Signal::TipAngle,
        Signal::TipX,
        Signal::TipY,
        Signal::CouplingTorque,
        Signal::AttachmentTorque,
    ];

    pub fn column(self) -> &'static str {
        match self {
            Signal::TipAngle => "theta_t_deg",
            Signal::TipX => "tip_x_m",
            Signal::TipY => "tip_y_m",
            Signal::CouplingTorque => "gamma_coup_nm",
            Signal::AttachmentTorque => "gamma_a_nm",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Signal::TipAngle => "deg",
            Signal::TipX | Signal::TipY => "m",
            Signal::CouplingTorque | Signal::AttachmentTorque => "N·m",
        }
    }
}

/// The measured file, parsed and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub path: PathBuf,
    pub t: Vec<f64>,
    /// θm (rad).
    pub theta_m: Vec<f64>,
    /// The comparable signals present, in their file units.
    pub signals: Vec<(Signal, Vec<f64>)>,
    pub ignored_columns: Vec<String>,
}

fn csv_error(
    path: &Path,
    key: &str,
    line: Option<(usize, &str, usize, usize)>,
    msg: impl Into<String>,
) -> Error {
    let e = InputError::new(path, key, msg);
    match line {
        Some((line, text, column, width)) => e.at(Some(Location {
            line,
            column,
            text: text.to_string(),
            width: width.max(1),
        })),
        None => e,
    }
    .into()
}

/// Split a line on commas, with each field's char column (1-based) and width; trims spaces and
/// one pair of double quotes.
fn fields(line: &str) -> Vec<(String, usize, usize)> {
    let mut out = Vec::new();
    let mut col = 1;
    for raw in line.split(',') {
        let lead = raw.chars().take_while(|c| c.is_whitespace()).count();
        let v = raw.trim();
        let unquoted = v
            .strip_prefix('"')
            .and_then(|s| s.strip_suffix('"'))
            .unwrap_or(v);
        out.push((unquoted.to_string(), col + lead, v.chars().count().max(1)));
        col += raw.chars().count() + 1;
    }
    out
}

impl Measured {
    pub fn load(path: &Path) -> Result<Measured, Error> {
        let meta = std::fs::metadata(path).map_err(|e| Error::io(path, "read the file", &e))?;
        if meta.is_dir() {
            return Err(csv_error(
                path,
                "",
                None,
                "is a directory, expected a CSV file",
            ));
        }
        if meta.len() > MAX_INPUT_BYTES {
            return Err(csv_error(
                path,
                "",
                None,
                format!(
                    "file is {} bytes, over the {MAX_INPUT_BYTES}-byte limit",
                    meta.len()
                ),
            ));
        }
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, "read the file", &e))?;
        let text = String::from_utf8(bytes)
            .map_err(|e| csv_error(path, "", None, format!("not UTF-8 text ({e})")))?;
        Measured::parse(path, &text)
    }

    pub fn parse(path: &Path, text: &str) -> Result<Measured, Error> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let Some((header_line, header_text)) = lines.next() else {
            return Err(csv_error(
                path,
                "",
                None,
                "empty file: expected a header line",
            ));
        };
        let header = fields(header_text);
        let at = |i: usize| {
            let (_, c, w) = &header[i];
            Some((header_line, header_text, *c, *w))
        };
        for (i, (name, _, _)) in header.iter().enumerate() {
            if name.is_empty() {
                return Err(csv_error(
                    path,
                    "",
                    at(i),
                    "empty column name in the header",
                ));
            }
            if header[..i].iter().any(|(n, _, _)| n == name) {
                return Err(csv_error(path, name, at(i), "duplicate column"));
            }
        }
        let find = |name: &str| header.iter().position(|(n, _, _)| n == name);
        let mut required = Vec::new();
        for name in ["t_s", "theta_m_deg"] {
            match find(name) {
                Some(i) => required.push(i),
                None => {
                    return Err(csv_error(
                        path,
                        name,
                        Some((header_line, header_text, 1, header_text.chars().count())),
                        format!(
                            "missing column `{name}` (the header must name t_s and theta_m_deg)"
                        ),
                    ))
                }
            }
        }
        let signals: Vec<(Signal, usize)> = Signal::ALL
            .iter()
            .filter_map(|&s| find(s.column()).map(|i| (s, i)))
            .collect();
        if signals.is_empty() {
            let names: Vec<&str> = Signal::ALL.iter().map(|s| s.column()).collect();
            return Err(csv_error(
                path,
                "",
                Some((header_line, header_text, 1, header_text.chars().count())),
                format!(
                    "no measured signal to compare: give at least one of {}",
                    names.join(", ")
                ),
            ));
        }
        let used: Vec<usize> = required
            .iter()
            .copied()
            .chain(signals.iter().map(|&(_, i)| i))
            .collect();
        let ignored_columns = header
            .iter()
            .enumerate()
            .filter(|(i, _)| !used.contains(i))
            .map(|(_, (n, _, _))| n.clone())
            .collect();

        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        let mut previous_t: Option<f64> = None;
        for (line_no, line) in lines {
            let row = fields(line);
            if row.len() != header.len() {
                return Err(csv_error(
                    path,
                    "",
                    Some((line_no, line, 1, line.chars().count())),
                    format!("{} fields, the header has {}", row.len(), header.len()),
                ));
            }
            for &i in &used {
                let (v, c, w) = &row[i];
                let name = &header[i].0;
                let x: f64 = v.parse().map_err(|_| {
                    csv_error(
                        path,
                        name,
                        Some((line_no, line, *c, *w)),
                        format!("`{v}` is not a number"),
                    )
                })?;
                if !x.is_finite() {
                    return Err(csv_error(
                        path,
                        name,
                        Some((line_no, line, *c, *w)),
                        format!("must be a finite number (got {v})"),
                    ));
                }
                if i == required[1] && x.abs() > MAX_ANGLE_DEG {
                    return Err(csv_error(
                        path,
                        name,
                        Some((line_no, line, *c, *w)),
                        format!("{x}° is not a plausible motor angle (|θm| ≤ {MAX_ANGLE_DEG}°)"),
                    ));
                }
                if i == required[0] {
                    if let Some(p) = previous_t {
                        if x <= p {
                            return Err(csv_error(
                                path,
                                name,
                                Some((line_no, line, *c, *w)),
                                format!("time must increase strictly ({x} s after {p} s)"),
                            ));
                        }
                    }
                    previous_t = Some(x);
                }
                columns[i].push(x);
            }
        }
        let rows = columns[required[0]].len();
        if rows < MIN_ROWS {
            return Err(csv_error(
                path,
                "",
                None,
                format!("{rows} data rows: at least {MIN_ROWS} are needed"),
            ));
        }
        if rows > MAX_OUTPUT_ROWS {
            return Err(csv_error(
                path,
                "",
                None,
                format!("{rows} data rows, over the limit of {MAX_OUTPUT_ROWS}"),
            ));
        }
        let t = std::mem::take(&mut columns[required[0]]);
        let span = t[rows - 1] - t[0];
        if span > 2.0 * MAX_DURATION_S {
            return Err(csv_error(
                path,
                "t_s",
                None,
                format!(
                    "the run lasts {span} s, over the {} s limit",
                    2.0 * MAX_DURATION_S
                ),
            ));
        }
        let theta_m = columns[required[1]]
            .iter()
            .map(|d| d.to_radians())
            .collect();
        let signals = signals
            .into_iter()
            .map(|(s, i)| (s, std::mem::take(&mut columns[i])))
            .collect();
        Ok(Measured {
            path: path.to_path_buf(),
            t,
            theta_m,
            signals,
            ignored_columns,
        })
    }
}

/// The measured θm(t) as a motor path.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredPath {
    t: Vec<f64>,
    theta: Vec<f64>,
    /// Second derivatives of the natural cubic spline at the samples.
    curvature: Vec<f64>,
    /// Smoothed θ̇m, θ̈m at the samples (for the motor torque).
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
}

/// θ̇ and θ̈ at each sample from a least-squares quadratic over the samples within ±`window`
/// (at least two on each side where they exist).
fn local_derivatives(t: &[f64], x: &[f64], window: f64) -> (Vec<f64>, Vec<f64>) {
    let n = t.len();
    let mut v = vec![0.0; n];
    let mut a = vec![0.0; n];
    for i in 0..n {
        let mut lo = i;
        while lo > 0 && (t[i] - t[lo - 1] <= window || i - lo < 2) {
            lo -= 1;
        }
        let mut hi = i;
        while hi + 1 < n && (t[hi + 1] - t[i] <= window || hi - i < 2) {
            hi += 1;
        }
        // Normal equations of x ≈ c0 + c1 u + c2 u², u = (t − t_i)/h, scaled for conditioning.
        let h = (t[hi] - t[lo]).max(f64::MIN_POSITIVE);
        let mut m = nalgebra::Matrix3::<f64>::zeros();
        let mut r = nalgebra::Vector3::<f64>::zeros();
        for k in lo..=hi {
            let u = (t[k] - t[i]) / h;
            let basis = nalgebra::Vector3::new(1.0, u, u * u);
            m += basis * basis.transpose();
            r += basis * (x[k] - x[i]);
        }
        if let Some(c) = m.lu().solve(&r) {
            v[i] = c[1] / h;
            a[i] = 2.0 * c[2] / (h * h);
        }
    }
    (v, a)
}

/// Second derivatives of the natural cubic spline through (t, x) (Thomas algorithm).
fn natural_spline(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    let mut upper = vec![0.0; n];
    for i in 1..n - 1 {
        let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
        let lower = h0 / 6.0;
        let mut d = (h0 + h1) / 3.0;
        let mut r = (x[i + 1] - x[i]) / h1 - (x[i] - x[i - 1]) / h0;
        if i > 1 {
            let w = lower / diag[i - 1];
            d -= w * upper[i - 1];
            r -= w * rhs[i - 1];
        }
        diag[i] = d;
        upper[i] = h1 / 6.0;
        rhs[i] = r;
    }
    for i in (1..n - 1).rev() {
        let next = if i + 1 < n - 1 { m[i + 1] } else { 0.0 };
        m[i] = (rhs[i] - upper[i] * next) / diag[i];
    }
    m
}

impl MeasuredPath {
    pub fn new(t: &[f64], theta: &[f64]) -> MeasuredPath {
        let (velocity, acceleration) = local_derivatives(t, theta, DERIVATIVE_WINDOW_S);
        MeasuredPath {
            t: t.to_vec(),
            theta: theta.to_vec(),
            curvature: natural_spline(t, theta),
            velocity,
            acceleration,
        }
    }

    /// Interval k with t[k] ≤ t ≤ t[k+1], and the fraction s within it.
    #[inline]
    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.t.len();
        let k = self.t[1..n - 1].partition_point(|&x| x <= t);
        let h = self.t[k + 1] - self.t[k];
        (k, ((t - self.t[k]) / h).clamp(0.0, 1.0))
    }
}

impl MotorPath for MeasuredPath {
    /// The spline's θm with the smoothed θ̇m, θ̈m of the local fits.
    fn sample(&self, t: f64) -> MotorSample {
        let (k, s) = self.locate(t);
        let lerp = |v: &[f64]| v[k] + s * (v[k + 1] - v[k]);
        MotorSample {
            position: self.position(t),
            velocity: lerp(&self.velocity),
            acceleration: lerp(&self.acceleration),
            jerk: 0.0,
        }
    }

    /// The natural cubic spline through the samples and its own derivatives (C²).
    #[inline]
    fn exact(&self, t: f64) -> MotorSample {
        let (k, b) = self.locate(t);
        let a = 1.0 - b;
        let h = self.t[k + 1] - self.t[k];
        let (y0, y1) = (self.theta[k], self.theta[k + 1]);
        let (m0, m1) = (self.curvature[k], self.curvature[k + 1]);
        MotorSample {
            position: a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            velocity: (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0
                + (3.0 * b * b - 1.0) / 6.0 * h * m1,
            acceleration: a * m0 + b * m1,
            jerk: (m1 - m0) / h,
        }
    }

    fn start(&self) -> f64 {
        self.t[0]
    }

    fn end(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    fn moving(&self, _t: f64, s: &MotorSample) -> bool {
        s.velocity.abs() > AT_REST_RAD_PER_S
    }
}

/// The comparison of one signal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SignalFit {
    pub column: &'static str,
    pub unit: &'static str,
    /// 100·(1 − ‖y − ŷ‖² / ‖y − ȳ‖²) (%).
    pub fit_percent: f64,
    /// max |y − ŷ|, in the column's unit.
    pub max_abs_error: f64,
    pub max_error_at_s: f64,
    /// RMS of y − ŷ, in the column's unit.
    pub rms_error: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Validation {
    pub design: String,
    pub measured_file: String,
    pub payload_kg: f64,
    pub rows: usize,
    pub duration_s: f64,
    pub signals: Vec<SignalFit>,
    /// Signals present but constant: no fit can be defined.
    pub constant_signals: Vec<&'static str>,
    pub ignored_columns: Vec<String>,
}

/// fit = 100·(1 − ‖y − ŷ‖² / ‖y − ȳ‖²) (paper, section 4); `None` when y is constant.
pub fn nmse_fit(y: &[f64], y_hat: &[f64]) -> Option<f64> {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let den: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let num: f64 = y.iter().zip(y_hat).map(|(a, b)| (a - b).powi(2)).sum();
    (den > 0.0).then(|| 100.0 * (1.0 - num / den))
}

/// Simulate the design's compensator driven by the measured θm and compare.
pub fn validate(
    design: &Design,
    spring: Spring,
    payload: &Payload,
    measured: &Measured,
) -> Result<Validation, Error> {
    let path = MeasuredPath::new(&measured.t, &measured.theta_m);
    let arm = Arm::new(&design.link, design.gravity, payload.mass, spring);
    let series = simulate_at(
        &arm,
        &path,
        &SimOptions::new(design.simulation),
        &measured.t,
    )
    .map_err(|e| Error::Internal(format!("simulation of the measured run: {e}")))?;
    let l = design.link.length;
    let mut signals = Vec::new();
    let mut constant_signals = Vec::new();
    for (signal, y) in &measured.signals {
        let y_hat: Vec<f64> = series
            .samples
            .iter()
            .map(|s| {
                let st = &s.state;
                match signal {
                    Signal::TipAngle => st.theta_t.to_degrees(),
                    Signal::TipX => l * st.theta_t.cos(),
                    Signal::TipY => l * st.theta_t.sin(),
                    Signal::CouplingTorque => st.gamma_coup,
                    Signal::AttachmentTorque => st.gamma_a,
                }
            })
            .collect();
        let Some(fit) = nmse_fit(y, &y_hat) else {
            constant_signals.push(signal.column());
            continue;
        };
        let (mut worst, mut at, mut sq) = (0.0_f64, measured.t[0], 0.0);
        for ((a, b), t) in y.iter().zip(&y_hat).zip(&measured.t) {
            let e = (a - b).abs();
            sq += e * e;
            if e > worst {
                worst = e;
                at = *t;
            }
        }
        signals.push(SignalFit {
            column: signal.column(),
            unit: signal.unit(),
            fit_percent: fit,
            max_abs_error: worst,
            max_error_at_s: at,
            rms_error: (sq / y.len() as f64).sqrt(),
        });
    }
    Ok(Validation {
        design: design.name.clone(),
        measured_file: measured.path.display().to_string(),
        payload_kg: payload.mass,
        rows: measured.t.len(),
        duration_s: measured.t[measured.t.len() - 1] - measured.t[0],
        signals,
        constant_signals,
        ignored_columns: measured.ignored_columns.clone(),
    })
}

/// The table for people.
pub fn render_validation(v: &Validation) -> String {
    let mut s = format!(
        "design {}: measured run {} ({} rows, {:.3} s), payload {} kg\n",
        v.design, v.measured_file, v.rows, v.duration_s, v.payload_kg
    );
    s.push_str(&format!(
        "{:<15} {:>9} {:>14} {:>10} {:>14}\n",
        "signal", "fit (%)", "max |error|", "at (s)", "RMS error"
    ));
    for f in &v.signals {
        s.push_str(&format!(
            "{:<15} {:>9.2} {:>10.4e} {:<3} {:>10.3} {:>10.4e} {}\n",
            f.column, f.fit_percent, f.max_abs_error, f.unit, f.max_error_at_s, f.rms_error, f.unit
        ));
    }
    for c in &v.constant_signals {
        s.push_str(&format!("{c}: constant in the measurement, no fit\n"));
    }
    if !v.ignored_columns.is_empty() {
        s.push_str(&format!(
            "ignored columns: {}\n",
            v.ignored_columns.join(", ")
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_fit_is_exact_on_a_quadratic() {
        let t: Vec<f64> = (0..50)
            .map(|k| 0.01 * k as f64 + 0.003 * (k % 3) as f64)
            .collect();
        let x: Vec<f64> = t.iter().map(|t| 1.0 + 2.0 * t - 3.0 * t * t).collect();
        let (v, a) = local_derivatives(&t, &x, 0.025);
        for i in 0..t.len() {
            assert!((v[i] - (2.0 - 6.0 * t[i])).abs() < 1e-9, "{i}: {}", v[i]);
            assert!((a[i] + 6.0).abs() < 1e-7, "{i}: {}", a[i]);
        }
    }

    #[test]
    fn spline_interpolates_and_is_exact_on_a_cubic_with_zero_end_curvature() {
        // x = t³ − 3t² + 2 … has x'' = 6t − 6: not natural. Use x'' ∝ t(1 − t) instead:
        // a natural spline reproduces a cubic only if x'' vanishes at the ends, which a cubic
        // with x'' = 0 at both ends must be linear. So: exact on a line, interpolating otherwise.
        let t: Vec<f64> = (0..40)
            .map(|k| 0.05 * k as f64 + 0.01 * (k % 2) as f64)
            .collect();
        let line: Vec<f64> = t.iter().map(|t| 0.5 - 2.0 * t).collect();
        let p = MeasuredPath::new(&t, &line);
        for x in [0.0, 0.123, 1.0, 1.951] {
            let e = p.exact(x);
            assert!((e.position - (0.5 - 2.0 * x)).abs() < 1e-12);
            assert!((e.velocity + 2.0).abs() < 1e-10 && e.acceleration.abs() < 1e-9);
        }
        let wave: Vec<f64> = t.iter().map(|t| (3.0 * t).sin()).collect();
        let p = MeasuredPath::new(&t, &wave);
        for (ti, xi) in t.iter().zip(&wave) {
            assert!((p.exact(*ti).position - xi).abs() < 1e-12);
        }
        // Between samples, close to the function (interior, away from the natural ends).
        let e = p.exact(1.0 + 0.0137);
        assert!((e.position - (3.0_f64 * 1.0137).sin()).abs() < 1e-5);
        assert!((e.velocity - 3.0 * (3.0_f64 * 1.0137).cos()).abs() < 1e-3);
        // Its derivatives are those of its position.
        let h = 1e-6;
        let d = (p.exact(0.77 + h).position - p.exact(0.77 - h).position) / (2.0 * h);
        assert!((d - p.exact(0.77).velocity).abs() < 1e-7);
        let d = (p.exact(0.77 + h).velocity - p.exact(0.77 - h).velocity) / (2.0 * h);
        assert!((d - p.exact(0.77).acceleration).abs() < 1e-6);
    }

    #[test]
    fn fields_report_their_columns() {
        let f = fields("1.0, \"abc\" ,x");
        assert_eq!(f[0], ("1.0".to_string(), 1, 3));
        assert_eq!(f[1], ("abc".to_string(), 6, 5));
        assert_eq!(f[2], ("x".to_string(), 13, 1));
    }

    #[test]
    fn fit_of_a_perfect_and_a_mean_model() {
        let y = [1.0, 2.0, 4.0, 3.0];
        assert_eq!(nmse_fit(&y, &y), Some(100.0));
        assert_eq!(nmse_fit(&y, &[2.5; 4]), Some(0.0));
        assert_eq!(nmse_fit(&[1.0; 3], &[1.0; 3]), None);
    }
}
