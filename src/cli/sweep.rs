//! `gravcomp sweep`: the search, the dynamic check of its best designs, the ranked outputs.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use gravcomp::error::Error;
use gravcomp::io::design::CatalogNeed;
use gravcomp::report::build_sheet;
use gravcomp::report::ranked::{pruned_summary, render_sweep};
use gravcomp::run_sweep;
use gravcomp::search::{Hooks, Objective, RankBy};

use super::{load_study, output_dir, print_stdout, OutputArgs};

/// What goes to stdout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SweepFormat {
    Table,
    Json,
    Csv,
}

#[derive(clap::Args, Debug, Clone)]
pub(super) struct SweepArgs {
    /// Design file (TOML).
    design: PathBuf,
    /// Spring catalog (default: the design file's `catalog`).
    #[arg(long)]
    catalog: Option<PathBuf>,
    /// How many designs to keep, or `all` (default: the design file's `search.top`).
    #[arg(long, value_parser = parse_top)]
    top: Option<usize>,
    #[command(flatten)]
    output: OutputArgs,
    /// What goes to stdout; ranked.json and ranked.csv are always written.
    #[arg(long, value_enum, default_value_t = SweepFormat::Table)]
    format: SweepFormat,
    /// Objective over poses × payloads (default: the design file's `search.objective`).
    #[arg(long, value_enum)]
    objective: Option<ObjectiveArg>,
    /// Leave out invalid catalog records instead of stopping.
    #[arg(long)]
    skip_invalid: bool,
    /// Rank by the tuned or the nominal residual (default: the design file's `search.rank_by`).
    #[arg(long, value_enum)]
    rank_by: Option<RankByArg>,
    /// Show every column of the ranked table (the default shows those a design is chosen by,
    /// in 120 characters).
    #[arg(long)]
    wide: bool,
}

/// `--objective`: the library's [`Objective`], as the command line spells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum ObjectiveArg {
    /// The worst |Γcoup| over poses × weighted payloads.
    Max,
    /// The weighted RMS of Γcoup.
    Rms,
}

impl From<ObjectiveArg> for Objective {
    fn from(o: ObjectiveArg) -> Objective {
        match o {
            ObjectiveArg::Max => Objective::Max,
            ObjectiveArg::Rms => Objective::Rms,
        }
    }
}

/// `--rank-by`: the library's [`RankBy`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum RankByArg {
    /// The tuned residual: the worst tolerance corner after the best adjustment.
    Tuned,
    /// The nominal residual: the design built exactly.
    Nominal,
}

impl From<RankByArg> for RankBy {
    fn from(r: RankByArg) -> RankBy {
        match r {
            RankByArg::Tuned => RankBy::Tuned,
            RankByArg::Nominal => RankBy::Nominal,
        }
    }
}

/// `--top N` or `--top all` (every feasible design: nothing is skipped as dominated).
fn parse_top(s: &str) -> Result<usize, String> {
    if s == "all" {
        return Ok(usize::MAX);
    }
    s.parse()
        .map_err(|_| format!("`{s}` is neither a count nor `all`"))
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

pub(super) fn run(args: &SweepArgs) -> Result<i32, Error> {
    use std::io::IsTerminal;
    // A second handler cannot be installed: the first one serves.
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::Relaxed));
    let mut overrides = args
        .output
        .overrides(args.catalog.as_deref(), CatalogNeed::Always);
    overrides.skip_invalid = args.skip_invalid;
    overrides.top = args.top;
    overrides.objective = args.objective.map(Objective::from);
    overrides.rank_by = args.rank_by.map(RankBy::from);
    let (study, _) = load_study(&args.design, &overrides)?;
    for p in &study.catalog.problems {
        eprintln!(
            "warning: skipped {}",
            p.to_string().lines().next().unwrap_or("")
        );
    }
    let out = output_dir(&study)?;
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(study.catalog.parts.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{prefix} [{bar:40}] {pos}/{len} parts ({eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix("sweep");
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let hooks = Hooks {
        tick: &|| bar.inc(1),
        cancelled: &|| INTERRUPTED.load(Ordering::Relaxed),
    };
    let report = run_sweep(&study, &hooks);
    bar.finish_and_clear();
    let report = match report {
        Err(Error::Interrupted(_)) => {
            return Err(Error::Interrupted(format!(
                "sweep stopped by the user; nothing was written, earlier results in {} are intact",
                out.path.display()
            )))
        }
        other => other?,
    };
    // Each file is written (temp file, fsync, rename) on its own thread as soon as it is
    // rendered: the writes' waits overlap the drawing of the plots.
    let outputs = std::thread::scope(|scope| {
        let (files, written) = std::sync::mpsc::channel::<(String, Vec<u8>)>();
        let writer = scope.spawn(|| {
            for (name, bytes) in written {
                out.write(&name, &bytes)?;
            }
            Ok::<(), Error>(())
        });
        let emit = move |name: String, bytes: Vec<u8>| {
            // A failed write ends the writer; its error is reported below.
            let _ = files.send((name, bytes));
        };
        let outputs = render_sweep(&study, &report, &emit);
        drop(emit);
        let wrote = writer
            .join()
            .unwrap_or_else(|_| Err(Error::internal("the file writer panicked")));
        let outputs = outputs?;
        wrote.map(|()| outputs)
    })?;
    if let Some(w) = report.sheet.as_ref().and_then(build_sheet::stress_warning) {
        eprintln!("warning: {w}");
    }
    match args.format {
        SweepFormat::Table if args.wide => print_stdout(&outputs.wide_table),
        SweepFormat::Table => print_stdout(&outputs.table),
        SweepFormat::Json => print_stdout(&outputs.ranked_json),
        SweepFormat::Csv => print_stdout(&outputs.ranked_csv),
    }
    let r = &report.result;
    if r.designs.is_empty() {
        return Err(Error::NoFeasible(format!(
            "no feasible design among {} candidates ({}); see {}",
            r.candidates,
            pruned_summary(&r.pruned),
            out.file("ranked.json").display()
        )));
    }
    eprintln!("{}", out.summary());
    Ok(0)
}
