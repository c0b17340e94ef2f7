//! The `simulate` and `validate` commands: argument handling and output, over the library.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{catalog_path, fixed_compensator, print_stdout, Format, OutputArgs};
use crate::catalog::Catalog;
use crate::design::{Design, Payload, ResolvedCompensator};
use crate::dynamics::checks::{run_move, Compensator, DynamicCheck, MoveRun};
use crate::dynamics::trajectory::profile_label;
use crate::dynamics::validate::{render_validation, validate, Measured};
use crate::error::{Error, InputError};
use crate::mechanism::{Mechanism, SpringCount};
use crate::output::to_json;
use crate::plots;

/// Arguments of `gravcomp simulate`.
#[derive(clap::Args, Debug, Clone)]
pub struct SimulateArgs {
    /// Design file (TOML).
    pub design: PathBuf,
    /// Tip payload (kg); default: the tuned payload.
    #[arg(long, value_name = "KG")]
    pub payload: Option<f64>,
    /// Index of the design file's `[[move]]` (from 0).
    #[arg(long = "move", value_name = "N", default_value_t = 0)]
    pub move_index: usize,
    #[command(flatten)]
    pub output: OutputArgs,
    /// What goes to stdout (the time series always goes to a CSV file).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Spring catalog (default: the ranked.json's with --rank, else the design file's).
    #[arg(long, value_name = "FILE")]
    pub catalog: Option<PathBuf>,
    /// Simulate the design of this rank in a sweep's ranked.json instead of the design file's
    /// compensator.
    #[arg(long, value_name = "K")]
    pub rank: Option<usize>,
    /// The sweep's ranked.json [default: ranked.json in the output folder].
    #[arg(long, value_name = "FILE", requires = "rank")]
    pub ranked: Option<PathBuf>,
}

/// Arguments of `gravcomp validate`.
#[derive(clap::Args, Debug, Clone)]
pub struct ValidateArgs {
    /// Design file (TOML).
    pub design: PathBuf,
    /// Measured run: CSV with t_s, theta_m_deg and any of theta_t_deg, tip_x_m, tip_y_m,
    /// gamma_coup_nm, gamma_a_nm.
    pub measured: PathBuf,
    /// Tip payload (kg); default: the tuned payload.
    #[arg(long, value_name = "KG")]
    pub payload: Option<f64>,
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Spring catalog; default: the design file's `catalog`.
    #[arg(long, value_name = "FILE")]
    pub catalog: Option<PathBuf>,
}

/// The payload of `--payload`, or the tuned one.
fn payload(design: &Design, flag: Option<f64>) -> Result<Payload, Error> {
    let Some(m) = flag else {
        return Ok(*design.tuned_payload());
    };
    if !(m.is_finite() && m > 0.0 && m < 1e4) {
        return Err(
            InputError::flag("--payload", format!("must be a mass in kg > 0 (got {m})")).into(),
        );
    }
    Ok(design
        .payloads
        .iter()
        .find(|p| (p.mass - m).abs() <= 1e-9 * m)
        .copied()
        .unwrap_or(Payload {
            mass: m,
            tuned: false,
            weight: 0.0,
        }))
}

#[derive(Serialize)]
struct MoveSummary {
    index: usize,
    from_deg: f64,
    to_deg: f64,
    profile: String,
    move_duration_s: f64,
    hold_s: f64,
}

#[derive(Serialize)]
struct SimulateSummary<'a> {
    design: &'a str,
    compensator: &'a str,
    #[serde(rename = "move")]
    mv: MoveSummary,
    #[serde(flatten)]
    check: &'a DynamicCheck,
    csv: String,
    plots: Vec<String>,
    rows: usize,
    integrator: crate::dynamics::IntegrationStats,
}

pub fn run_simulate(args: &SimulateArgs) -> Result<i32, Error> {
    if args.format == Format::Csv {
        return Err(InputError::flag(
            "--format",
            "simulate writes its CSV into --out; the summary is table or json",
        )
        .into());
    }
    let design = Design::load(&args.design)?;
    let payload = payload(&design, args.payload)?;
    if design.moves.is_empty() {
        return Err(InputError::new(
            &design.path,
            "move",
            "the design file has no [[move]] to simulate",
        )
        .into());
    }
    let Some(mv) = design.moves.get(args.move_index) else {
        return Err(InputError::flag(
            "--move",
            format!(
                "the design file has {} move(s): give 0 to {}",
                design.moves.len(),
                design.moves.len() - 1
            ),
        )
        .into());
    };
    let out_dir = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| Path::new("output").join(&design.name));
    let resolved = match args.rank {
        None => {
            if args.ranked.is_some() {
                return Err(InputError::flag("--ranked", "goes with --rank K").into());
            }
            fixed_compensator(&design, args.catalog.as_deref())?
        }
        Some(k) => {
            let ranked = args
                .ranked
                .clone()
                .unwrap_or_else(|| out_dir.join("ranked.json"));
            ranked_compensator(&design, &ranked, k, args.catalog.as_deref())?
        }
    };
    let out = args.output.create(&design)?;
    let comp = Compensator::from(&resolved);
    let run = run_move(&design, &comp, &payload, mv)?;
    let rank = args.rank.map_or(String::new(), |k| format!("_rank{k}"));
    let stem = format!(
        "{}{rank}_{}kg_move{}",
        plots::names::SIMULATION,
        payload.mass,
        args.move_index
    );
    let csv_path = out.write(&format!("{stem}.csv"), run.to_csv().as_bytes())?;
    let mut plot_files = Vec::new();
    if !args.output.no_plots {
        let title = format!(
            "{}: {}, {} kg, move {} ({:.1}° → {:.1}°)",
            design.name,
            resolved.label,
            payload.mass,
            args.move_index,
            mv.from.to_degrees(),
            mv.to.to_degrees()
        );
        let [png, svg] = plots::simulation(&run.plot_series(&design, title))?.write(&out, &stem)?;
        plot_files = vec![png.display().to_string(), svg.display().to_string()];
    }
    let summary = SimulateSummary {
        design: &design.name,
        compensator: &resolved.label,
        mv: MoveSummary {
            index: args.move_index,
            from_deg: mv.from.to_degrees(),
            to_deg: mv.to.to_degrees(),
            profile: profile_label(&mv.profile),
            move_duration_s: run.trajectory.move_duration(),
            hold_s: mv.hold,
        },
        check: &run.check,
        csv: csv_path.display().to_string(),
        plots: plot_files,
        rows: run.series.samples.len(),
        integrator: run.stats(),
    };
    match args.format {
        Format::Json => print_stdout(&(to_json(&summary)? + "\n")),
        _ => print_stdout(&render_simulation(&summary, &run, &design)),
    }
    Ok(0)
}

fn render_simulation(s: &SimulateSummary, run: &MoveRun, design: &Design) -> String {
    let c = s.check;
    let m = &design.motor;
    let ok = |pass: bool| if pass { "ok" } else { "FAILS" };
    let mut out = format!(
        "design {}: {}, payload {} kg\nmove {}: {:.2}° → {:.2}°, {} ({:.3} s), then hold {} s\n",
        s.design,
        s.compensator,
        c.payload_kg,
        s.mv.index,
        s.mv.from_deg,
        s.mv.to_deg,
        s.mv.profile,
        s.mv.move_duration_s,
        s.mv.hold_s
    );
    out.push_str(&format!(
        "  peak |motor torque|     {:>10.3} N·m   (peak rating {} N·m) {}\n",
        c.peak_motor_torque_nm,
        m.peak_torque,
        ok(c.peak_motor_torque_nm <= m.peak_torque)
    ));
    out.push_str(&format!(
        "  RMS motor torque        {:>10.3} N·m   (continuous rating {} N·m) {}\n",
        c.rms_motor_torque_nm,
        m.continuous_torque,
        ok(c.rms_motor_torque_nm <= m.continuous_torque)
    ));
    out.push_str(&format!(
        "  peak |coupling torque|  {:>10.3} N·m\n",
        c.peak_coupling_torque_nm
    ));
    out.push_str(&format!(
        "  tip vibration (hold)    {:>10.3} mm p-p\n",
        c.tip_vibration_pp_mm
    ));
    out.push_str(&format!(
        "  first frequency         {:>10.4} Hz    (at θm = {:.2}°, motor clamped)\n",
        c.first_frequency_hz, c.first_frequency_pose_deg
    ));
    let per = match run.compensator {
        Compensator::Real(_) => "one spring",
        Compensator::Ideal(_) => "ideal equivalent spring",
    };
    out.push_str(&format!(
        "  spring ({per})  extension {:.4}–{:.4} m, force up to {:.2} N; rope |AB| {:.4}–{:.4} m\n",
        c.spring_extension_min_m,
        c.spring_extension_max_m,
        c.spring_force_max_n,
        c.rope_min_m,
        c.rope_max_m
    ));
    if c.passes_limits {
        out.push_str("passes every limit\n");
    } else {
        out.push_str("FAILS:\n");
        for v in &c.violations {
            out.push_str(&format!("  - {v}\n"));
        }
    }
    let st = &s.integrator;
    out.push_str(&format!("time series: {} ({} rows)\n", s.csv, s.rows));
    if !s.plots.is_empty() {
        out.push_str(&format!("plots: {}\n", s.plots.join(", ")));
    }
    out.push_str(&format!(
        "integrator: {} steps ({} rejected), {} RHS evaluations\n",
        st.steps_accepted, st.steps_rejected, st.rhs_evaluations
    ));
    out
}

/// The compensator of rank `k` in a sweep's ranked.json, with its catalog part's rating.
pub fn ranked_compensator(
    design: &Design,
    ranked: &Path,
    k: usize,
    catalog: Option<&Path>,
) -> Result<ResolvedCompensator, Error> {
    let text = std::fs::read_to_string(ranked)
        .map_err(|e| Error::io(ranked, "read the ranked designs", &e))?;
    let bad = |key: &str, msg: String| Error::from(InputError::new(ranked, key, msg));
    let json: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad("", format!("not valid JSON: {e}")))?;
    let list = json
        .get("designs")
        .and_then(|d| d.as_array())
        .ok_or_else(|| bad("designs", "missing: expected {\"designs\": [...]}".into()))?;
    let (i, entry) = list
        .iter()
        .enumerate()
        .find(|(_, d)| d.get("rank").and_then(|r| r.as_u64()) == Some(k as u64))
        .ok_or_else(|| {
            Error::from(InputError::flag(
                "--rank",
                format!(
                    "{} holds no design of rank {k} ({} designs)",
                    ranked.display(),
                    list.len()
                ),
            ))
        })?;
    let num = |key: &str| -> Result<Option<f64>, Error> {
        match entry.get(key) {
            None | Some(serde_json::Value::Null) => Ok(None),
            Some(v) => v
                .as_f64()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| bad(&format!("designs[{i}].{key}"), "must be a number".into())),
        }
    };
    let need = |key: &str| -> Result<f64, Error> {
        num(key)?.ok_or_else(|| bad(&format!("designs[{i}].{key}"), "missing".into()))
    };
    let count = |key: &str| -> Result<usize, Error> {
        let v = need(key)?;
        if v >= 1.0 && v.fract() == 0.0 && v <= 1000.0 {
            Ok(v as usize)
        } else {
            Err(bad(
                &format!("designs[{i}].{key}"),
                format!("must be a whole number ≥ 1 (got {v})"),
            ))
        }
    };
    let l1 = need("l1_m")?;
    let l_s = need("l_s_m")?;
    if !(l1 > 0.0 && l1 < design.link.length && l_s > 0.0) {
        return Err(bad(
            &format!("designs[{i}]"),
            format!("l1_m = {l1}, l_s_m = {l_s} do not fit this design's link"),
        ));
    }
    let pre_extension = num("pre_extension_m")?.unwrap_or(0.0);
    let stiffness = num("stiffness_total_n_per_m")?;
    let part_number = entry.get("part_number").and_then(|p| p.as_str());
    let Some(part_number) = part_number else {
        // An ideal spring (no catalog part).
        let k_total = stiffness.ok_or_else(|| {
            bad(
                &format!("designs[{i}]"),
                "needs part_number or stiffness_total_n_per_m".into(),
            )
        })?;
        let spring = crate::model::Spring {
            stiffness: k_total,
            l1,
            l_s,
            pre_extension,
        };
        return Ok(ResolvedCompensator {
            spring,
            mechanism: None,
            label: format!("rank {k}: ideal {k_total} N/m"),
        });
    };
    let vendor = entry.get("vendor").and_then(|v| v.as_str());
    let count = SpringCount {
        per_side: count("springs_per_side")?,
        sides: count("sides")?,
    };
    // The flag, else the catalog the sweep used (if it is still there), else the design's.
    let swept = json
        .get("catalog")
        .and_then(|c| c.as_str())
        .map(PathBuf::from)
        .filter(|p| p.is_file());
    let Some(cat_path) = catalog
        .map(Path::to_path_buf)
        .or(swept)
        .or_else(|| catalog_path(design, None))
    else {
        return Err(InputError::flag(
            "--catalog",
            "a ranked design names a catalog part: set `catalog` in the design file or pass --catalog",
        )
        .into());
    };
    let cat = Catalog::load(&cat_path, true)?;
    let part = cat.find(vendor, part_number).ok_or_else(|| {
        bad(
            &format!("designs[{i}].part_number"),
            format!("{part_number} is not in the catalog {}", cat_path.display()),
        )
    })?;
    let mechanism = Mechanism {
        rating: part.rating,
        count,
        l1,
        l_s,
        pre_extension,
    };
    if let Some(k_total) = stiffness {
        let k_cat = mechanism.stiffness();
        if (k_total - k_cat).abs() > 1e-6 * k_cat {
            return Err(bad(
                &format!("designs[{i}].stiffness_total_n_per_m"),
                format!(
                    "{k_total} N/m, but the catalog {} gives {k_cat} N/m for this part: was the sweep run with another catalog?",
                    cat_path.display()
                ),
            ));
        }
    }
    Ok(ResolvedCompensator {
        spring: mechanism.spring(),
        mechanism: Some(mechanism),
        label: format!(
            "rank {k}: {} {} ×{}/side ×{} sides",
            part.vendor, part.part_number, count.per_side, count.sides
        ),
    })
}

pub fn run_validate(args: &ValidateArgs) -> Result<i32, Error> {
    if args.format == Format::Csv {
        return Err(InputError::flag("--format", "validate writes table or json").into());
    }
    let design = Design::load(&args.design)?;
    let payload = payload(&design, args.payload)?;
    let resolved = fixed_compensator(&design, args.catalog.as_deref())?;
    let measured = Measured::load(&args.measured)?;
    let v = validate(&design, resolved.spring, &payload, &measured)?;
    match args.format {
        Format::Json => print_stdout(&(to_json(&v)? + "\n")),
        _ => print_stdout(&render_validation(&v)),
    }
    Ok(0)
}
