//! `gravcomp sweep`: the search, the dynamic check of its best designs, the ranked outputs.

use std::path::PathBuf;

use super::{catalog_path, print_stdout, Format, OutputArgs};
use crate::catalog::Catalog;
use crate::design::{Design, Objective};
use crate::error::{Error, InputError};
use crate::ranking;
use crate::report::{self, RankedFile, SweepOutputs};
use crate::search::{self, SweepSettings};

/// `gravcomp sweep`.
#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// Design file (TOML).
    pub design: PathBuf,
    /// Spring catalog (default: the design file's `catalog`).
    #[arg(long)]
    pub catalog: Option<PathBuf>,
    /// How many designs to keep (default: the design file's `search.top`).
    #[arg(long)]
    pub top: Option<usize>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// What goes to stdout; ranked.json and ranked.csv are always written.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Objective over poses × payloads (default: the design file's `search.objective`).
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveArg>,
    /// Leave out invalid catalog records instead of stopping.
    #[arg(long)]
    pub skip_invalid: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ObjectiveArg {
    Max,
    Rms,
}

static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Has the user pressed Ctrl-C? (The handler is installed by the long-running commands.)
pub fn interrupted() -> bool {
    INTERRUPTED.load(std::sync::atomic::Ordering::Relaxed)
}

fn catch_ctrl_c() {
    // A second handler cannot be installed (tests call run twice): the first one serves.
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, std::sync::atomic::Ordering::Relaxed));
}

pub fn run(args: &SweepArgs) -> Result<i32, Error> {
    use std::io::IsTerminal;
    catch_ctrl_c();
    let design = Design::load(&args.design)?;
    let catalog_file = catalog_path(&design, args.catalog.as_deref()).ok_or_else(|| {
        InputError::new(
            &design.path,
            "catalog",
            "no catalog: set `catalog` in the design file or pass --catalog",
        )
    })?;
    let catalog = Catalog::load(&catalog_file, args.skip_invalid)?;
    for p in &catalog.problems {
        eprintln!(
            "warning: skipped {}",
            p.to_string().lines().next().unwrap_or("")
        );
    }
    let top = match args.top {
        Some(0) => return Err(InputError::flag("--top", "must be ≥ 1").into()),
        Some(n) => n,
        None => design.search.top,
    };
    let objective = match args.objective {
        Some(ObjectiveArg::Max) => Objective::Max,
        Some(ObjectiveArg::Rms) => Objective::Rms,
        None => design.search.objective,
    };
    let out = args.output.create(&design)?;
    let bar = if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(catalog.parts.len() as u64);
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
    let result = search::sweep(
        &design,
        &catalog,
        SweepSettings { top, objective },
        &|| bar.inc(1),
        &interrupted,
    );
    bar.finish_and_clear();
    if interrupted() {
        return Err(Error::Interrupted(format!(
            "sweep stopped by the user; nothing was written, earlier results in {} are intact",
            out.path.display()
        )));
    }
    let checked = ranking::check_and_rank(&design, result.designs.clone());
    let file = RankedFile::new(
        &design,
        &catalog_file.display().to_string(),
        objective,
        &result,
        &checked,
    );
    let fixed = design.resolve_fixed(Some(&catalog))?;
    let outputs = SweepOutputs::render(&design, &file, &fixed, &checked, !args.output.no_plots)?;
    outputs.write(&out)?;
    let (json, csv) = (&outputs.json, &outputs.csv);
    match args.format {
        Format::Table => print_stdout(&report::ranked_table(&file)),
        Format::Json => print_stdout(json),
        Format::Csv => print_stdout(csv),
    }
    if result.designs.is_empty() {
        return Err(Error::NoFeasible(format!(
            "no feasible design among {} candidates ({}); see {}",
            result.candidates,
            search::pruned_summary(&result.pruned),
            out.file("ranked.json").display()
        )));
    }
    eprintln!(
        "wrote ranked.json, ranked.csv, report.md and plots in {}",
        out.path.display()
    );
    Ok(0)
}
