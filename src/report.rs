//! Sweep results as people and scripts read them: the ranked table, `ranked.json` and
//! `ranked.csv`. Units are in every column name and JSON key.

use serde::Serialize;

use crate::design::{Design, Objective, ResolvedCompensator};
use crate::dynamics::{run_move, Compensator};
use crate::error::Error;
use crate::evaluate::evaluate;
use crate::output::OutputDir;
use crate::plots::{Rendered, ResidualPlot, Series, SeriesKind, TradeoffPlot, TradeoffPoint};
use crate::ranking::{self, CheckedDesign, DynamicSummary, MoveCheck};
use crate::search::tolerance::Tolerance;
use crate::search::{pruned_summary, IdealDesign, PayloadResidual, PruneCounts, SweepResult};

/// One ranked design, flat, as in `ranked.json` (`designs[]`).
#[derive(Debug, Clone, Serialize)]
pub struct DesignRow {
    pub rank: usize,
    pub vendor: String,
    pub part_number: String,
    pub springs_per_side: usize,
    pub sides: usize,
    pub stiffness_total_n_per_m: f64,
    pub l1_m: f64,
    pub l_s_m: f64,
    pub pre_extension_m: f64,
    /// c = e − F_i/k_i: the spring's extension is |AB| + c (m).
    pub rope_offset_m: f64,
    pub objective_nm: f64,
    pub worst_residual_nm: f64,
    pub worst_theta_m_deg: f64,
    pub reduction_at_180deg_percent: f64,
    pub extension_used_percent: f64,
    pub load_used_percent: f64,
    pub rod_height_m: f64,
    /// Extension of each spring beyond its free length at θm = 180° (tuned payload): what the
    /// fitter sets at assembly (m).
    pub extension_at_180deg_m: f64,
    pub extension_min_m: f64,
    pub extension_max_m: f64,
    pub force_max_per_spring_n: f64,
    pub spring_rate_n_per_m: f64,
    pub spring_initial_tension_n: f64,
    pub spring_free_length_m: f64,
    pub spring_max_extension_m: f64,
    pub spring_max_load_n: f64,
    pub outside_identified_model: bool,
    pub residual_by_payload: Vec<PayloadResidual>,
    /// The dynamic check, worst over payloads × moves; absent when the design file has no
    /// moves.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_motor_torque_nm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_motor_torque_nm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip_vibration_pp_mm: Option<f64>,
    /// Every limit of the static and the dynamic check holds.
    pub passes_limits: bool,
    pub violations: Vec<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub dynamic_checks: Vec<MoveCheck>,
    /// Worst residual when built with the assembly and rate tolerances of the design file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Tolerance>,
}

impl DesignRow {
    pub fn new(rank: usize, c: &CheckedDesign, design: &Design) -> DesignRow {
        let d = &c.design;
        let dy = c.dynamics.as_ref();
        let m = &d.mechanism;
        let a = &d.assessment;
        DesignRow {
            rank,
            vendor: d.vendor.clone(),
            part_number: d.part_number.clone(),
            springs_per_side: m.count.per_side,
            sides: m.count.sides,
            stiffness_total_n_per_m: m.stiffness(),
            l1_m: m.l1,
            l_s_m: m.l_s,
            pre_extension_m: m.pre_extension,
            rope_offset_m: m.rope_offset(),
            objective_nm: a.objective_nm,
            worst_residual_nm: a.worst_residual_nm,
            worst_theta_m_deg: a.worst_theta_m_deg,
            reduction_at_180deg_percent: a.reduction_at_180deg_percent,
            extension_used_percent: d.usage.extension_used_percent,
            load_used_percent: d.usage.load_used_percent,
            rod_height_m: d.usage.rod_height_m,
            extension_at_180deg_m: d.extension_at_180deg_m,
            extension_min_m: d.usage.extension_min_m,
            extension_max_m: d.usage.extension_max_m,
            force_max_per_spring_n: d.usage.force_max_n,
            spring_rate_n_per_m: m.rating.rate,
            spring_initial_tension_n: m.rating.initial_tension,
            spring_free_length_m: m.rating.free_length,
            spring_max_extension_m: m.rating.max_extension,
            spring_max_load_n: m.rating.max_load,
            outside_identified_model: design.outside_identified_model(m.l1),
            residual_by_payload: a.residual_by_payload.clone(),
            peak_motor_torque_nm: dy.map(|x| x.peak_motor_torque_nm),
            rms_motor_torque_nm: dy.map(|x| x.rms_motor_torque_nm),
            tip_vibration_pp_mm: dy.map(|x| x.tip_vibration_pp_mm),
            passes_limits: c.passes(),
            violations: dy.map(|x| x.violations.clone()).unwrap_or_default(),
            dynamic_checks: dy.map(|x| x.checks.clone()).unwrap_or_default(),
            tolerance: c.tolerance,
        }
    }
}

/// The reference row: the ideal continuous design.
#[derive(Debug, Clone, Serialize)]
pub struct IdealRow {
    pub stiffness_total_n_per_m: f64,
    pub l1_m: f64,
    pub l_s_m: f64,
    pub pre_extension_m: f64,
    pub objective_nm: f64,
    pub worst_residual_nm: f64,
    pub worst_theta_m_deg: f64,
    pub reduction_at_180deg_percent: f64,
    pub residual_by_payload: Vec<PayloadResidual>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<DynamicSummary>,
}

impl IdealRow {
    pub fn new(i: &IdealDesign, design: &Design) -> Self {
        let a = &i.assessment;
        IdealRow {
            stiffness_total_n_per_m: i.stiffness,
            l1_m: i.geometry.l1,
            l_s_m: i.geometry.l_s,
            pre_extension_m: i.geometry.pre_extension,
            objective_nm: a.objective_nm,
            worst_residual_nm: a.worst_residual_nm,
            worst_theta_m_deg: a.worst_theta_m_deg,
            reduction_at_180deg_percent: a.reduction_at_180deg_percent,
            residual_by_payload: a.residual_by_payload.clone(),
            dynamics: ranking::check(design, &Compensator::Ideal(i.geometry.spring(i.stiffness))),
        }
    }
}

/// `ranked.json`.
#[derive(Debug, Clone, Serialize)]
pub struct RankedFile {
    pub design: String,
    pub catalog: String,
    pub objective: Objective,
    pub pose_range_deg: [f64; 2],
    pub pose_step_deg: f64,
    pub candidates: usize,
    pub feasible: usize,
    pub designs: Vec<DesignRow>,
    pub pruned: PruneCounts,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ideal_reference: Option<IdealRow>,
}

impl RankedFile {
    /// `checked` are the sweep's designs after the dynamic check, in their final order.
    pub fn new(
        design: &Design,
        catalog: &str,
        objective: Objective,
        r: &SweepResult,
        checked: &[CheckedDesign],
    ) -> RankedFile {
        RankedFile {
            design: design.name.clone(),
            catalog: catalog.to_string(),
            objective,
            pose_range_deg: [design.poses.from_deg, design.poses.to_deg],
            pose_step_deg: design.poses.step_deg,
            candidates: r.candidates,
            feasible: r.feasible,
            designs: checked
                .iter()
                .enumerate()
                .map(|(i, d)| DesignRow::new(i + 1, d, design))
                .collect(),
            pruned: r.pruned.clone(),
            ideal_reference: r.ideal.as_ref().map(|i| IdealRow::new(i, design)),
        }
    }
}

/// `ranked.csv`: one row per design, the per-payload residuals as extra columns.
pub fn ranked_csv(f: &RankedFile) -> Result<String, Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = [
        "rank",
        "vendor",
        "part_number",
        "springs_per_side",
        "sides",
        "stiffness_total_n_per_m",
        "l1_m",
        "l_s_m",
        "pre_extension_m",
        "rope_offset_m",
        "objective_nm",
        "worst_residual_nm",
        "worst_theta_m_deg",
        "reduction_at_180deg_percent",
        "extension_used_percent",
        "load_used_percent",
        "rod_height_m",
        "extension_at_180deg_m",
        "force_max_per_spring_n",
        "peak_motor_torque_nm",
        "rms_motor_torque_nm",
        "tip_vibration_pp_mm",
        "passes_limits",
        "worst_residual_with_assembly_tolerance_nm",
        "worst_residual_with_rate_tolerance_nm",
    ]
    .map(String::from)
    .to_vec();
    if let Some(d) = f.designs.first() {
        for p in &d.residual_by_payload {
            header.push(format!("worst_residual_{}kg_nm", p.mass_kg));
        }
    }
    let csv_err = |e: csv::Error| Error::Internal(e.to_string());
    w.write_record(&header).map_err(csv_err)?;
    for d in &f.designs {
        let mut row = vec![
            d.rank.to_string(),
            d.vendor.clone(),
            d.part_number.clone(),
            d.springs_per_side.to_string(),
            d.sides.to_string(),
            d.stiffness_total_n_per_m.to_string(),
            d.l1_m.to_string(),
            d.l_s_m.to_string(),
            d.pre_extension_m.to_string(),
            d.rope_offset_m.to_string(),
            d.objective_nm.to_string(),
            d.worst_residual_nm.to_string(),
            d.worst_theta_m_deg.to_string(),
            d.reduction_at_180deg_percent.to_string(),
            d.extension_used_percent.to_string(),
            d.load_used_percent.to_string(),
            d.rod_height_m.to_string(),
            d.extension_at_180deg_m.to_string(),
            d.force_max_per_spring_n.to_string(),
            opt(d.peak_motor_torque_nm),
            opt(d.rms_motor_torque_nm),
            opt(d.tip_vibration_pp_mm),
            d.passes_limits.to_string(),
            opt(d
                .tolerance
                .map(|t| t.worst_residual_with_assembly_tolerance_nm)),
            opt(d.tolerance.map(|t| t.worst_residual_with_rate_tolerance_nm)),
        ];
        row.extend(
            d.residual_by_payload
                .iter()
                .map(|p| p.worst_residual_nm.to_string()),
        );
        w.write_record(&row).map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| Error::Internal(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| Error::Internal(e.to_string()))
}

/// One column of the ranked table: header, unit, width, and the cell of a design.
struct Column {
    name: &'static str,
    unit: &'static str,
    width: usize,
    cell: fn(&DesignRow) -> String,
}

const COLUMNS: &[Column] = &[
    Column {
        name: "rank",
        unit: "",
        width: 4,
        cell: |d| d.rank.to_string(),
    },
    Column {
        name: "vendor",
        unit: "",
        width: 13,
        cell: |d| truncate(&d.vendor, 13),
    },
    Column {
        name: "part",
        unit: "",
        width: 12,
        cell: |d| truncate(&d.part_number, 12),
    },
    Column {
        name: "n/sd",
        unit: "",
        width: 4,
        cell: |d| d.springs_per_side.to_string(),
    },
    Column {
        name: "K",
        unit: "(N/m)",
        width: 7,
        cell: |d| format!("{:.1}", d.stiffness_total_n_per_m),
    },
    Column {
        name: "l1",
        unit: "(m)",
        width: 5,
        cell: |d| format!("{:.3}", d.l1_m),
    },
    Column {
        name: "l_s",
        unit: "(m)",
        width: 5,
        cell: |d| format!("{:.3}", d.l_s_m),
    },
    Column {
        name: "e",
        unit: "(mm)",
        width: 5,
        cell: |d| format!("{:.1}", d.pre_extension_m * 1e3),
    },
    Column {
        name: "worst|Γ|",
        unit: "(N·m)",
        width: 8,
        cell: |d| format!("{:.4}", d.worst_residual_nm),
    },
    Column {
        name: "at θm",
        unit: "(deg)",
        width: 5,
        cell: |d| format!("{:.0}", d.worst_theta_m_deg),
    },
    Column {
        name: "tol",
        unit: "(N·m)",
        width: 6,
        cell: |d| {
            opt_fmt(
                d.tolerance
                    .map(|t| t.worst_residual_with_assembly_tolerance_nm),
                3,
            )
        },
    },
    Column {
        name: "red@180",
        unit: "(%)",
        width: 7,
        cell: |d| format!("{:.2}", d.reduction_at_180deg_percent),
    },
    Column {
        name: "ext",
        unit: "(%)",
        width: 5,
        cell: |d| format!("{:.1}", d.extension_used_percent),
    },
    Column {
        name: "load",
        unit: "(%)",
        width: 5,
        cell: |d| format!("{:.1}", d.load_used_percent),
    },
    Column {
        name: "rod",
        unit: "(m)",
        width: 5,
        cell: |d| format!("{:.3}", d.rod_height_m),
    },
    Column {
        name: "peakΓm",
        unit: "(N·m)",
        width: 6,
        cell: |d| opt_fmt(d.peak_motor_torque_nm, 1),
    },
    Column {
        name: "rmsΓm",
        unit: "(N·m)",
        width: 6,
        cell: |d| opt_fmt(d.rms_motor_torque_nm, 1),
    },
    Column {
        name: "vib",
        unit: "(mm)",
        width: 5,
        cell: |d| opt_fmt(d.tip_vibration_pp_mm, 1),
    },
    Column {
        name: "pass",
        unit: "",
        width: 4,
        cell: |d| {
            if d.passes_limits {
                "yes".into()
            } else {
                "NO".into()
            }
        },
    },
];

fn opt_fmt(x: Option<f64>, decimals: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.decimals$}"))
}

fn table_line(cells: impl Iterator<Item = String>) -> String {
    let line: Vec<String> = COLUMNS
        .iter()
        .zip(cells)
        .map(|(c, v)| {
            // Text columns left, numbers right.
            if matches!(c.name, "vendor" | "part") {
                format!("{v:<w$}", w = c.width)
            } else {
                format!("{v:>w$}", w = c.width)
            }
        })
        .collect();
    line.join(" ").trim_end().to_string() + "\n"
}

/// The ranked table for people.
pub fn ranked_table(f: &RankedFile) -> String {
    let mut s = format!(
        "design {} — {} candidates, {} feasible, objective: {} |Γcoup| over {}°–{}°\n",
        f.design,
        f.candidates,
        f.feasible,
        match f.objective {
            Objective::Max => "worst",
            Objective::Rms => "RMS",
        },
        f.pose_range_deg[0],
        f.pose_range_deg[1],
    );
    s += &table_line(COLUMNS.iter().map(|c| c.name.to_string()));
    s += &table_line(COLUMNS.iter().map(|c| c.unit.to_string()));
    for d in &f.designs {
        let mut line = table_line(COLUMNS.iter().map(|c| (c.cell)(d)));
        if d.outside_identified_model {
            line.insert_str(line.len() - 1, "  *");
        }
        s += &line;
    }
    if let Some(i) = &f.ideal_reference {
        let dy = i.dynamics.as_ref();
        let cells = [
            "ref".to_string(),
            "ideal spring".into(),
            "(custom)".into(),
            "-".into(),
            format!("{:.1}", i.stiffness_total_n_per_m),
            format!("{:.3}", i.l1_m),
            format!("{:.3}", i.l_s_m),
            format!("{:.1}", i.pre_extension_m * 1e3),
            format!("{:.4}", i.worst_residual_nm),
            format!("{:.0}", i.worst_theta_m_deg),
            "-".into(),
            format!("{:.2}", i.reduction_at_180deg_percent),
            "-".into(),
            "-".into(),
            "-".into(),
            opt_fmt(dy.map(|d| d.peak_motor_torque_nm), 1),
            opt_fmt(dy.map(|d| d.rms_motor_torque_nm), 1),
            opt_fmt(dy.map(|d| d.tip_vibration_pp_mm), 1),
            dy.map_or("-".into(), |d| {
                if d.passes_limits {
                    "yes".into()
                } else {
                    "NO".into()
                }
            }),
        ];
        s += &table_line(cells.into_iter());
    }
    if f.designs.iter().any(|d| d.outside_identified_model) {
        s += "* l1 far from where the lumped masses were identified: the model is extrapolated\n";
    }
    if let Some(d) = f.designs.iter().find(|d| !d.passes_limits) {
        s += &format!("rank {} fails: {}\n", d.rank, d.violations.join("; "));
    }
    s += &format!("pruned: {}\n", pruned_summary(&f.pruned));
    s
}

/// An optional number in a CSV cell: empty when absent.
fn opt(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        s.chars().take(n - 1).chain(std::iter::once('…')).collect()
    }
}

/// How many ranked designs the sweep's residual plot shows.
pub const PLOTTED_DESIGNS: usize = 5;

/// The residual-torque plot of a sweep: uncompensated, the design file's compensator and the
/// best ranked designs, per payload.
pub fn sweep_residual_plot(
    design: &Design,
    fixed: &ResolvedCompensator,
    designs: &[CheckedDesign],
) -> Result<ResidualPlot, Error> {
    let mut plot = evaluate(design, fixed.spring)?.residual_plot();
    plot.title = format!(
        "{}: residual coupling torque of the best designs",
        design.name
    );
    let best = designs.iter().map(|c| &c.design).take(PLOTTED_DESIGNS);
    for (i, d) in best.enumerate() {
        let eval = evaluate(design, d.mechanism.spring())?;
        let label = format!(
            "#{} {} {} ×{}/side",
            i + 1,
            d.vendor,
            d.part_number,
            d.mechanism.count.per_side
        );
        for (panel, p) in plot.panels.iter_mut().zip(&eval.payloads) {
            panel.series.push(Series {
                label: label.clone(),
                kind: SeriesKind::Candidate(i + 1),
                points: p
                    .curve
                    .iter()
                    .map(|c| (c.theta_m_deg, c.compensated_nm))
                    .collect(),
            });
        }
    }
    Ok(plot)
}

/// The trade-off between the static residual and the motor's RMS torque in the dynamic check;
/// `None` without moves.
pub fn tradeoff_plot(design: &Design, f: &RankedFile) -> Option<TradeoffPlot> {
    let points: Vec<TradeoffPoint> = f
        .designs
        .iter()
        .filter_map(|d| {
            Some(TradeoffPoint {
                label: format!("#{} {} ×{}", d.rank, d.part_number, d.springs_per_side),
                springs_per_side: d.springs_per_side,
                worst_residual_nm: d.worst_residual_nm,
                rms_motor_torque_nm: d.rms_motor_torque_nm?,
                passes: d.passes_limits,
            })
        })
        .collect();
    (!points.is_empty()).then(|| TradeoffPlot {
        title: format!(
            "{}: static residual against RMS motor torque (worst over payloads and moves)",
            design.name
        ),
        points,
    })
}

/// Everything a sweep writes, rendered in memory first.
pub struct SweepOutputs {
    pub json: String,
    pub csv: String,
    pub markdown: String,
    /// (stem, title, drawing).
    pub plots: Vec<(&'static str, &'static str, Rendered)>,
}

impl SweepOutputs {
    pub fn render(
        design: &Design,
        file: &RankedFile,
        fixed: &ResolvedCompensator,
        checked: &[CheckedDesign],
        with_plots: bool,
    ) -> Result<SweepOutputs, Error> {
        let mut plots = Vec::new();
        if with_plots && !checked.is_empty() {
            let residual = sweep_residual_plot(design, fixed, checked)?;
            plots.push((
                crate::plots::names::RESIDUAL_TORQUE,
                "Residual coupling torque against motor angle",
                crate::plots::residual_torque(&residual)?,
            ));
            if let Some(t) = tradeoff_plot(design, file) {
                plots.push((
                    crate::plots::names::TRADEOFF,
                    "Trade-off: static residual against RMS motor torque",
                    crate::plots::tradeoff(&t)?,
                ));
            }
            if let (Some(best), Some(mv)) = (checked.first(), design.moves.first()) {
                let payload = design.tuned_payload();
                let run = run_move(
                    design,
                    &Compensator::Real(best.design.mechanism),
                    payload,
                    mv,
                )?;
                let title = format!(
                    "{}: #1 {} {}, {} kg, move 0",
                    design.name, best.design.vendor, best.design.part_number, payload.mass
                );
                plots.push((
                    "simulation_rank1",
                    "Simulation of the #1 design (tuned payload, first move)",
                    crate::plots::simulation(&run.plot_series(design, title))?,
                ));
            }
        }
        let files: Vec<(&str, String)> = plots
            .iter()
            .map(|(stem, title, _)| (*title, format!("{stem}.png")))
            .collect();
        let refs: Vec<(&str, &str)> = files.iter().map(|(t, f)| (*t, f.as_str())).collect();
        Ok(SweepOutputs {
            json: crate::output::to_json(file)? + "\n",
            csv: ranked_csv(file)?,
            markdown: markdown(design, file, &refs),
            plots,
        })
    }

    /// Write every file atomically.
    pub fn write(&self, out: &OutputDir) -> Result<(), Error> {
        out.write("ranked.json", self.json.as_bytes())?;
        out.write("ranked.csv", self.csv.as_bytes())?;
        for (stem, _, r) in &self.plots {
            r.write(out, stem)?;
        }
        out.write("report.md", self.markdown.as_bytes())?;
        Ok(())
    }
}

/// The build-tolerance part of `report.md`.
fn tolerance_section(f: &RankedFile) -> String {
    let rows: Vec<String> = f
        .designs
        .iter()
        .filter_map(|d| {
            let t = d.tolerance?;
            Some(format!(
                "| {} | {:.4} | {:.4} | {:.4} |\n",
                d.rank,
                d.worst_residual_nm,
                t.worst_residual_with_assembly_tolerance_nm,
                t.worst_residual_with_rate_tolerance_nm
            ))
        })
        .collect();
    let Some(t) = f.designs.iter().find_map(|d| d.tolerance) else {
        return String::new();
    };
    format!(
        "\n## Build tolerance\n\nThe worst residual (objective) when l1, l_s and e are each off by ±{} mm (the worst of the 8 \
         corners), and when the spring rate is off by ±{} % with nothing re-tuned. A residual far above the nominal one \
         means the compensator must be tuned at assembly (adjust the rope length until Γcoup at 180° is zero).\n\n\
         | rank | nominal (N·m) | ±{} mm assembly (N·m) | ±{} % rate (N·m) |\n|---:|---:|---:|---:|\n{}",
        t.assembly_tolerance_m * 1e3,
        t.rate_tolerance_percent,
        t.assembly_tolerance_m * 1e3,
        t.rate_tolerance_percent,
        rows.concat()
    )
}

/// The dynamic-check part of `report.md`: one row per design × payload × move.
fn dynamics_section(f: &RankedFile) -> String {
    if f.designs.iter().all(|d| d.dynamic_checks.is_empty()) {
        return "\nNo `[[move]]` in the design file: no dynamic check.\n".into();
    }
    let mut s = String::from(
        "\n## Dynamic check\n\nEvery ranked design, every payload, every move of the design file, simulated from static \
         equilibrium with θm(t) prescribed. Designs that pass every limit rank first. The model has no \
         structural damping, so the tip vibration during the hold is a worst case.\n\n\
         | rank | payload (kg) | move | peak Γm (N·m) | RMS Γm (N·m) | peak Γcoup (N·m) | tip vibration p-p (mm) | f1 (Hz) | passes |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
    );
    for d in &f.designs {
        for c in &d.dynamic_checks {
            let k = &c.check;
            s += &format!(
                "| {} | {} | {} | {:.1} | {:.1} | {:.2} | {:.1} | {:.3} | {} |\n",
                d.rank,
                c.payload_kg,
                c.move_index,
                k.peak_motor_torque_nm,
                k.rms_motor_torque_nm,
                k.peak_coupling_torque_nm,
                k.tip_vibration_pp_mm,
                k.first_frequency_hz,
                if k.passes_limits {
                    "yes".to_string()
                } else {
                    k.violations.join("; ")
                },
            );
        }
    }
    s
}

/// `report.md`: the whole story of a sweep in one file next to its plots.
pub fn markdown(design: &Design, f: &RankedFile, plot_files: &[(&str, &str)]) -> String {
    let l = &design.link;
    let m = &design.motor;
    let b = &design.search;
    let mut s = format!("# gravcomp sweep: {}\n\n", design.name);
    if !design.description.is_empty() {
        s += &format!("{}\n\n", design.description);
    }
    s += "## Inputs\n\n";
    s += &format!(
        "- Design file: `{}`; catalog: `{}`\n",
        design.path.display(),
        f.catalog
    );
    s += &format!(
        "- Link: l = {} m, EI = {} N·m², lumped masses m_la1 = {} kg, m_la2 = {} kg, m_lg1 = {} kg, m_lg2 = {} kg (identified at l1 = {} m)\n",
        l.length, l.flexural_rigidity, l.m_la1, l.m_la2, l.m_lg1, l.m_lg2, l.l1_ref
    );
    s += &format!(
        "- Motor (at the gearbox output): J = {} kg·m², ν = {} N·m·s/rad, friction {} N·m, peak {} N·m, continuous {} N·m\n",
        m.inertia, m.viscous_friction, m.static_friction, m.peak_torque, m.continuous_torque
    );
    let payloads: Vec<String> = design
        .payloads
        .iter()
        .map(|p| {
            format!(
                "{} kg{} (weight {})",
                p.mass,
                if p.tuned { ", tuned" } else { "" },
                p.weight
            )
        })
        .collect();
    s += &format!("- Payloads: {}\n", payloads.join("; "));
    s += &format!(
        "- Poses: θm from {}° to {}° by {}°; objective: {} |Γcoup|\n",
        design.poses.from_deg,
        design.poses.to_deg,
        design.poses.step_deg,
        match f.objective {
            Objective::Max => "worst weighted",
            Objective::Rms => "RMS of weighted",
        }
    );
    s += &format!(
        "- Search: l1 {}–{} m, l_s {}–{} m, {}–{} springs per side × {} sides, rod ≤ {} m above the motor axis (allowance {} m), slack margin {} m\n\n",
        b.l1.0, b.l1.1, b.l_s.0, b.l_s.1, b.springs_per_side.0, b.springs_per_side.1, b.sides,
        b.rod_height_limit, b.hardware_allowance, b.slack_margin
    );
    s += &format!(
        "## Ranked designs\n\n{} candidates (parts × spring counts), {} feasible.\n\n",
        f.candidates, f.feasible
    );
    s += "| rank | vendor | part | springs/side | K (N/m) | l1 (m) | l_s (m) | e (mm) | worst \\|Γcoup\\| (N·m) | at θm (deg) | reduction at 180° (%) | extension used (%) | load used (%) | rod (m) | extension at 180° (mm) |\n";
    s += "|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for d in &f.designs {
        s += &format!(
            "| {}{} | {} | {} | {} | {:.1} | {:.3} | {:.3} | {:.1} | {:.4} | {:.0} | {:.2} | {:.1} | {:.1} | {:.3} | {:.1} |\n",
            d.rank,
            if d.outside_identified_model { " *" } else { "" },
            d.vendor,
            d.part_number,
            d.springs_per_side,
            d.stiffness_total_n_per_m,
            d.l1_m,
            d.l_s_m,
            d.pre_extension_m * 1e3,
            d.worst_residual_nm,
            d.worst_theta_m_deg,
            d.reduction_at_180deg_percent,
            d.extension_used_percent,
            d.load_used_percent,
            d.rod_height_m,
            d.extension_at_180deg_m * 1e3,
        );
    }
    if f.designs.iter().any(|d| d.outside_identified_model) {
        s += "\n\\* l1 is far from where the lumped masses were identified: the model is extrapolated there.\n";
    }
    if let Some(i) = &f.ideal_reference {
        s += &format!(
            "\nReference (outside the ranking), the ideal continuous spring — total stiffness free, no initial tension: K = {:.1} N/m, l1 = {:.3} m, l_s = {:.3} m, e = {:.1} mm, worst |Γcoup| {:.4} N·m at {:.0}°, reduction at 180° {:.2} %.\n",
            i.stiffness_total_n_per_m,
            i.l1_m,
            i.l_s_m,
            i.pre_extension_m * 1e3,
            i.worst_residual_nm,
            i.worst_theta_m_deg,
            i.reduction_at_180deg_percent
        );
    }
    if let Some(d) = f.designs.first() {
        s += "\nWorst residual of every payload for the best design (payloads with weight 0 are evaluated, not optimised):\n\n";
        for p in &d.residual_by_payload {
            s += &format!(
                "- {} kg: {:.4} N·m at θm = {:.0}°\n",
                p.mass_kg, p.worst_residual_nm, p.worst_theta_m_deg
            );
        }
    }
    s += &tolerance_section(f);
    s += &dynamics_section(f);
    s += &format!("\n## Pruning\n\n{}\n", pruned_summary(&f.pruned));
    if !plot_files.is_empty() {
        s += "\n## Plots\n\n";
        for (title, file) in plot_files {
            s += &format!("### {title}\n\n![{title}]({file})\n\n");
        }
    }
    s
}
