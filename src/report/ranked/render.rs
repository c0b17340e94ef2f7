//! The plots of a sweep (residual torque, trade-off, Goodman) as plain data, and every file a
//! sweep writes, rendered in memory.

use rayon::prelude::*;

use super::csv_file::ranked_csv;
use super::html::sweep_html;
use super::markdown::markdown;
use super::schema::{DesignRow, RankedFile};
use super::table::{ranked_table, wrap, NARROW_WIDTH};
use crate::error::Error;
use crate::plots::{CostPlot, CostPoint, Rendered, ResidualPlot, TradeoffPlot, TradeoffPoint};
use crate::plots::{GoodmanPlot, GoodmanPoint};
use crate::plots::{Series, SeriesKind};
use crate::report::evaluate::{add_candidate, curves_of, residual_plot};
use crate::report::html::Figure;
use crate::report::{build_sheet, simulate, to_json};
use crate::search::{RankBy, Stage};
use crate::spring_life::{goodman_points, SpringStress};
use crate::study::{Study, SweepReport};

/// The residual-torque plot of a sweep: uncompensated, the design file's compensator and the
/// best ranked designs, per payload; `None` without the design file's compensator or designs.
pub fn sweep_residual_plot(study: &Study, report: &SweepReport) -> Option<ResidualPlot> {
    let mut plot = match (&report.fixed, report.best.first()) {
        (Some(fixed), _) => residual_plot(fixed),
        (None, Some((_, rank1))) => {
            let mut p = curves_of(rank1, false);
            p.notes.push(
                "no design-file curve: the design file has no [compensator] (the search found \
                 the designs drawn)"
                    .into(),
            );
            p
        }
        (None, None) => return None,
    };
    plot.title = format!(
        "{}: residual coupling torque of the best designs",
        study.name
    );
    for (rank, eval) in &report.best {
        let d = &report.checked[rank - 1].design;
        let label = format!(
            "#{rank} {} {} ×{}/side",
            d.vendor, d.part_number, d.mechanism.count.per_side
        );
        add_candidate(&mut plot, &label, *rank, eval);
    }
    for r in &report.rank1_retuned {
        if let Some(panel) = study
            .platform
            .payloads
            .iter()
            .position(|p| p.mass == r.mass_kg)
            .and_then(|i| plot.panels.get_mut(i))
        {
            panel.series.push(Series {
                label: "#1 re-tuned for each payload alone (rope and guide as in tune's \
                        payload_retune)"
                    .into(),
                kind: SeriesKind::Retuned(1),
                points: r.curve.clone(),
            });
        }
    }
    if let (Some(band), Some(r)) = (
        &report.rank1_band,
        report
            .checked
            .first()
            .and_then(|c| c.design.robustness.as_ref()),
    ) {
        let tuned = study.platform.tuned_payload().mass;
        if let Some(panel) = study
            .platform
            .payloads
            .iter()
            .position(|p| p.mass == tuned)
            .and_then(|i| plot.panels.get_mut(i))
        {
            panel.band = Some(crate::plots::Band {
                label: format!(
                    "#1 as built and tuned: envelope over the {} tolerance corners",
                    r.corners.len()
                ),
                rank: 1,
                points: band.clone(),
            });
        }
    }
    Some(plot)
}

/// The trade-off between the residual as designed and the tuned residual of the designs a
/// user chooses between: those that pass every check; `None` when ranked by the nominal residual
/// or none passes. The title says how many failing designs are left out.
pub fn tradeoff_plot(name: &str, f: &RankedFile) -> Option<TradeoffPlot> {
    let tuned: Vec<&DesignRow> = f
        .designs
        .iter()
        .filter(|d| d.tuned_residual_nm.is_some())
        .collect();
    let shown: Vec<TradeoffPoint> = tuned
        .iter()
        .filter(|d| d.passes_limits)
        .filter_map(|d| {
            Some(TradeoffPoint {
                label: format!("#{} {} ×{}", d.rank, d.part_number, d.springs_per_side),
                springs_per_side: d.springs_per_side,
                nominal_residual_nm: d.objective_nm,
                tuned_residual_nm: d.tuned_residual_nm.flatten()?,
                robust: d.robust.unwrap_or(false),
                rating_used_percent: d
                    .worst_corner
                    .as_ref()
                    .and_then(|c| c.rating_used_percent)
                    .unwrap_or(f64::NAN),
            })
        })
        .collect();
    let left_out = tuned.len() - shown.len();
    (!shown.is_empty()).then(|| TradeoffPlot {
        title: format!(
            "{name}: residual as designed against tuned, the {} designs passing every check{}",
            shown.len(),
            if left_out > 0 {
                format!(" ({left_out} failing not shown)")
            } else {
                String::new()
            }
        ),
        points: shown,
    })
}

/// The residual the ranking orders by against what the springs cost, for every listed design
/// with a price and a residual; `None` when none has both. The title gives the prices' date and
/// how many designs are left out for want of either.
pub fn cost_plot(name: &str, f: &RankedFile) -> Option<CostPlot> {
    let shown: Vec<CostPoint> = f
        .designs
        .iter()
        .filter_map(|d| {
            Some(CostPoint {
                label: format!(
                    "#{} {} ×{} USD {:.2}",
                    d.rank, d.part_number, d.springs_per_side, d.cost_usd?
                ),
                springs_per_side: d.springs_per_side,
                cost_usd: d.cost_usd?,
                residual_nm: d.ranked_residual_nm(f.rank_by)?,
                pareto: d.pareto,
                passes: d.passes_limits,
            })
        })
        .collect();
    if shown.is_empty() {
        return None;
    }
    let dates = price_dates(f);
    let left_out = f.designs.len() - shown.len();
    let (what, desc) = match f.rank_by {
        RankBy::Tuned => (
            "tuned residual",
            "tuned residual: worst tolerance corner after tuning (N·m)",
        ),
        RankBy::Nominal => ("residual as designed", "residual as designed (N·m)"),
    };
    Some(CostPlot {
        title: format!(
            "{name}: {what} against cost at {dates} prices, the Pareto front named{}",
            if left_out > 0 {
                format!(" ({left_out} without a price or a {what} not shown)")
            } else {
                String::new()
            }
        ),
        residual_desc: desc.into(),
        cost_desc: format!("springs' cost: whole packages at the catalog's {dates} prices (USD)"),
        points: shown,
    })
}

/// The dates of the listed designs' prices, distinct, joined ("2022-12").
pub(crate) fn price_dates(f: &RankedFile) -> String {
    let dates: std::collections::BTreeSet<&str> = f
        .designs
        .iter()
        .filter_map(|d| d.price_date.as_deref())
        .collect();
    dates.into_iter().collect::<Vec<_>>().join(", ")
}

/// The Goodman diagram of the best [`PLOTTED_DESIGNS`](crate::study::PLOTTED_DESIGNS) designs
/// with stress data; `None` when none has any.
pub fn goodman_plot(name: &str, f: &RankedFile) -> Option<GoodmanPlot> {
    let shown: Vec<(&DesignRow, &SpringStress)> = f
        .designs
        .iter()
        .filter_map(|d| Some((d, d.spring_stress.as_ref()?)))
        .take(crate::study::PLOTTED_DESIGNS)
        .collect();
    let (_, first) = shown.first()?;
    let points = shown
        .iter()
        .enumerate()
        .flat_map(|(i, (_, s))| {
            goodman_points(s)
                .into_iter()
                .enumerate()
                .zip([
                    s.fs_static_body,
                    s.fs_static_hook_bending,
                    s.fs_static_hook_torsion,
                ])
                .map(
                    move |((section, (_, mean, amplitude)), static_factor)| GoodmanPoint {
                        rank: i + 1,
                        section,
                        mean,
                        amplitude,
                        static_factor,
                    },
                )
        })
        .collect();
    Some(GoodmanPlot {
        title: format!(
            "{name}: spring fatigue, normalised Goodman{}",
            if first.hook_radii_assumed {
                " (hook radii assumed)"
            } else {
                ""
            }
        ),
        designs: shown
            .iter()
            .map(|(d, _)| format!("#{} {} ×{}", d.rank, d.part_number, d.springs_per_side))
            .collect(),
        points,
    })
}

/// What a sweep prints, beside the files it hands out (see [`render_sweep`]).
pub struct SweepOutputs {
    /// `ranked.json`, for `--format json`.
    pub ranked_json: String,
    /// `ranked.csv`, for `--format csv`.
    pub ranked_csv: String,
    /// The table for stdout: the columns a user decides by.
    pub table: String,
    /// The table with every column (`--wide`).
    pub wide_table: String,
}

/// Where [`render_sweep`] hands each file, (name, bytes), as soon as it is rendered.
pub type Emit<'e> = dyn Fn(String, Vec<u8>) + Sync + 'e;

/// Render a sweep's outputs, plots only with `study.output.plots`, and hand each file to `emit`
/// as soon as it is ready, so that the caller can write it while the rest is drawn: first
/// `ranked.json`, `ranked.csv` and the build sheet, then each plot's PNG and SVG as it is
/// drawn (in any order), and `report.md` and `report.html` after every other file (so that
/// they never name a plot that is not there yet). On an error some files may have been handed
/// out already.
pub fn render_sweep(
    study: &Study,
    report: &SweepReport,
    emit: &Emit,
) -> Result<SweepOutputs, Error> {
    let file = RankedFile::new(study, report);
    // Each figure is drawn on its own (rayon), in the order they are listed.
    type Draw<'d> = Box<dyn FnOnce() -> Result<Rendered, Error> + Send + 'd>;
    let mut jobs: Vec<(&str, String, Draw)> = Vec::new();
    let mut not_drawn: Vec<String> = Vec::new();
    if study.output.plots && !report.checked.is_empty() {
        match sweep_residual_plot(study, report) {
            Some(residual) => jobs.push((
                crate::plots::names::RESIDUAL_TORQUE,
                "Residual coupling torque against motor angle".into(),
                Box::new(move || crate::plots::residual_torque(&residual)),
            )),
            None => not_drawn.push(format!(
                "{} (the statics of no ranked design could be drawn: see \"left out\")",
                crate::plots::names::RESIDUAL_TORQUE
            )),
        }
        match tradeoff_plot(&study.name, &file) {
            Some(t) => jobs.push((
                crate::plots::names::TRADEOFF,
                "Trade-off: residual as designed against tuned residual".into(),
                Box::new(move || crate::plots::tradeoff(&t)),
            )),
            None => not_drawn.push(format!(
                "{} (ranked by the nominal residual: no design is tuned)",
                crate::plots::names::TRADEOFF
            )),
        }
        match cost_plot(&study.name, &file) {
            Some(c) => jobs.push((
                crate::plots::names::COST,
                format!(
                    "Cost: residual against what the springs cost at the catalog's {} prices, \
                     Pareto front",
                    price_dates(&file)
                ),
                Box::new(move || crate::plots::cost(&c)),
            )),
            None => not_drawn.push(format!(
                "{} (the catalog gives no price for the ranked parts)",
                crate::plots::names::COST
            )),
        }
        match goodman_plot(&study.name, &file) {
            Some(g) => jobs.push((
                crate::plots::names::GOODMAN,
                "Spring fatigue: Goodman diagram of the best designs".into(),
                Box::new(move || crate::plots::goodman(&g)),
            )),
            None => not_drawn.push(format!(
                "{} (the catalog gives no wire data for the best designs)",
                crate::plots::names::GOODMAN
            )),
        }
        if let (Some(run), Some(best)) = (&report.rank1_run, report.checked.first()) {
            let title = format!(
                "{}: #1 {} {}, {} kg, move 0",
                study.name,
                best.design.vendor,
                best.design.part_number,
                study.platform.tuned_payload().mass
            );
            let series = simulate::plot_series(run, &study.platform.motor, title);
            jobs.push((
                "simulation_rank1",
                "Simulation of the #1 design (tuned payload, first move)".into(),
                Box::new(move || crate::plots::simulation(&series)),
            ));
        }
    }
    let drawing = report.sheet.as_ref().and_then(build_sheet::drawing);
    match (study.output.plots, drawing) {
        (true, Some(d)) => jobs.push((
            crate::plots::names::ASSEMBLY,
            "Assembly drawing of the #1 design".into(),
            Box::new(move || crate::plots::assembly(&d)),
        )),
        (true, None) if report.sheet.is_some() => not_drawn.push(format!(
            "{} (no drawing of the direct mechanism: the build sheet gives its dimensions)",
            crate::plots::names::ASSEMBLY
        )),
        _ => {}
    }
    // The other files are rendered while the plots are drawn; each plot is handed out as soon
    // as it is drawn, its SVG kept for report.html.
    let (plots, early) = rayon::join(
        || {
            jobs.into_par_iter()
                .map(|(stem, title, draw)| {
                    let Rendered { png, svg } = draw()?;
                    emit(format!("{stem}.png"), png);
                    emit(format!("{stem}.svg"), svg.clone().into_bytes());
                    Ok((stem, title, svg))
                })
                .collect::<Result<Vec<(&str, String, String)>, Error>>()
        },
        || -> Result<_, Error> {
            let json = to_json(&file)? + "\n";
            emit("ranked.json".into(), json.clone().into_bytes());
            let csv = ranked_csv(&file)?;
            emit("ranked.csv".into(), csv.clone().into_bytes());
            let sheet = report.sheet.as_ref().map(build_sheet::markdown);
            if let (Some(md), Some(b)) = (&sheet, &report.sheet) {
                emit("build_sheet.md".into(), md.clone().into_bytes());
                emit(
                    "build_sheet.json".into(),
                    (to_json(&build_sheet::json(b))? + "\n").into_bytes(),
                );
            }
            Ok((json, csv, sheet))
        },
    );
    let (plots, (ranked_json, ranked_csv, sheet)) = (plots?, early?);
    let summary = run_summary(report, &not_drawn);
    let refs: Vec<(&str, String)> = plots
        .iter()
        .map(|(stem, title, _)| (title.as_str(), format!("{stem}.png")))
        .collect();
    emit(
        "report.md".into(),
        markdown(study, &file, &refs, &summary).into_bytes(),
    );
    let figures: Vec<Figure> = plots
        .iter()
        .map(|(stem, title, svg)| Figure { stem, title, svg })
        .collect();
    emit(
        "report.html".into(),
        sweep_html(study, &file, &figures, sheet.as_deref(), &summary).into_bytes(),
    );
    let with_summary = |mut table: String| {
        for line in &summary {
            table += &wrap(line, NARROW_WIDTH);
        }
        table
    };
    Ok(SweepOutputs {
        ranked_json,
        ranked_csv,
        table: with_summary(ranked_table(&file, false)),
        wide_table: with_summary(ranked_table(&file, true)),
    })
}

/// The lines that say how the run went beyond its designs: how the Nelder–Mead runs ended, and
/// what it left out or did not draw, and why.
fn run_summary(report: &SweepReport, not_drawn: &[String]) -> Vec<String> {
    let stages: Vec<String> = report
        .result
        .polish
        .stages()
        .map(|(stage, c)| {
            let mut s = format!("{} {} converged", stage.name(), c.converged);
            if c.capped_by_design > 0 {
                s += &format!(", {} ran their fixed budget", c.capped_by_design);
            }
            if c.capped > 0 {
                s += &format!(", {} stopped at their iteration limit", c.capped);
            }
            if c.failed > 0 {
                s += &format!(", {} failed", c.failed);
            }
            s
        })
        .collect();
    // The direct kind's constrained polish is no Nelder–Mead: name the runs by what they are.
    let constrained = report
        .result
        .polish
        .stages()
        .any(|(stage, _)| stage == Stage::Constrained);
    let what = if constrained {
        "Optimiser runs"
    } else {
        "Nelder–Mead runs"
    };
    let mut lines = vec![format!("{what}: {}", stages.join("; "))];
    if !report.skipped.is_empty() {
        let s: Vec<String> = report.skipped.iter().map(|s| s.to_string()).collect();
        lines.push(format!("left out: {}", s.join("; ")));
    }
    if !not_drawn.is_empty() {
        lines.push(format!("not drawn: {}", not_drawn.join("; ")));
    }
    lines
}
