//! The command line: argument definitions and dispatch. Each command is a thin wrapper over the
//! library; all the work is in the modules it calls.

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};

use crate::catalog::{self, Catalog};
use crate::design::Objective;
use crate::design::{Design, ResolvedCompensator};
use crate::dynamics::commands;
use crate::error::{Error, InputError};
use crate::evaluate;
use crate::output::OutputDir;
use crate::plots;
use crate::ranking;
use crate::report::{self, RankedFile, SweepOutputs};
use crate::search::{self, SweepSettings};

const EXIT_CODES: &str = "\
Exit codes:
  0  success
  1  no feasible design (the search ran; see the pruning summary)
  2  bad input (design file, catalog, measured CSV, flags or output path)
  3  internal error
  130  interrupted (Ctrl-C); earlier results are left intact";

#[derive(Parser, Debug)]
#[command(
    name = "gravcomp",
    version,
    about = "Design spring-based passive gravity compensators for flexible robot links",
    after_help = EXIT_CODES
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    Max,
    Rms,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Static coupling torque of the design file's compensator, per payload.
    #[command(after_help = EXIT_CODES)]
    Evaluate {
        /// Design file (TOML).
        design: PathBuf,
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Search the catalog for the springs and geometry that cancel gravity best; rank them.
    #[command(after_help = EXIT_CODES)]
    Sweep {
        /// Design file (TOML).
        design: PathBuf,
        /// Spring catalog (default: the design file's `catalog`).
        #[arg(long)]
        catalog: Option<PathBuf>,
        /// How many designs to keep (default: the design file's `search.top`).
        #[arg(long)]
        top: Option<usize>,
        #[command(flatten)]
        output: OutputArgs,
        /// What goes to stdout; ranked.json and ranked.csv are always written.
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Objective over poses × payloads (default: the design file's `search.objective`).
        #[arg(long, value_enum)]
        objective: Option<ObjectiveArg>,
        /// Leave out invalid catalog records instead of stopping.
        #[arg(long)]
        skip_invalid: bool,
    },
    /// Spring catalogs.
    #[command(subcommand, after_help = EXIT_CODES)]
    Catalog(CatalogCommand),
    /// Simulate one move of the design file (flexible link, θm prescribed): the time series as
    /// CSV in the output folder, and the dynamic check (motor torque, spring, tip vibration).
    #[command(after_help = EXIT_CODES)]
    Simulate {
        /// Design file (TOML).
        design: PathBuf,
        /// Tip payload (kg); default: the tuned payload.
        #[arg(long, value_name = "KG")]
        payload: Option<f64>,
        /// Index of the design file's [[move]] (from 0).
        #[arg(long = "move", value_name = "N", default_value_t = 0)]
        move_index: usize,
        #[command(flatten)]
        output: OutputArgs,
        /// What goes to stdout (the time series always goes to a CSV file).
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Spring catalog (default: the ranked.json's with --rank, else the design file's).
        #[arg(long, value_name = "FILE")]
        catalog: Option<PathBuf>,
        /// Simulate the design of this rank in a sweep's ranked.json instead of the design
        /// file's compensator.
        #[arg(long, value_name = "K")]
        rank: Option<usize>,
        /// The sweep's ranked.json [default: ranked.json in the output folder].
        #[arg(long, value_name = "FILE", requires = "rank")]
        ranked: Option<PathBuf>,
    },
    /// Drive the simulation with a measured θm(t) and compare the measured tip position,
    /// coupling and attachment torques with the model (fit as in the paper, and largest error).
    #[command(after_help = EXIT_CODES)]
    Validate {
        /// Design file (TOML).
        design: PathBuf,
        /// Measured run: CSV with t_s, theta_m_deg and any of theta_t_deg, tip_x_m, tip_y_m,
        /// gamma_coup_nm, gamma_a_nm.
        measured: PathBuf,
        /// Tip payload (kg); default: the tuned payload.
        #[arg(long, value_name = "KG")]
        payload: Option<f64>,
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Spring catalog; default: the design file's `catalog`.
        #[arg(long, value_name = "FILE")]
        catalog: Option<PathBuf>,
    },
}

#[derive(Subcommand, Debug)]
pub enum CatalogCommand {
    /// Validate a catalog: a summary (counts, rate and extension ranges) and every problem.
    Check {
        /// Catalog file (TOML, `[[spring]]` records).
        file: PathBuf,
    },
}

/// Where a command writes its files.
#[derive(clap::Args, Debug, Clone)]
pub struct OutputArgs {
    /// Output folder (default: `output/<design name>/` under the current folder).
    #[arg(
        long,
        value_name = "DIR",
        help = "Output folder [default: output/<design name>/ under the current folder]"
    )]
    pub out: Option<PathBuf>,
    /// Do not draw the plots.
    #[arg(long)]
    pub no_plots: bool,
}

impl OutputArgs {
    /// Create and check the output folder (before any work, so a bad path fails fast).
    pub fn create(&self, design: &Design) -> Result<OutputDir, Error> {
        let default = || Path::new("output").join(&design.name);
        OutputDir::create(&self.out.clone().unwrap_or_else(default))
    }
}

/// Parse the arguments and run; returns the process exit code.
pub fn main_with_args(args: impl IntoIterator<Item = std::ffi::OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() {
                crate::error::exit::BAD_INPUT
            } else {
                0
            };
            let _ = e.print();
            return code;
        }
    };
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

fn run(cli: Cli) -> Result<i32, Error> {
    match cli.command {
        Command::Evaluate {
            design,
            format,
            output,
        } => run_evaluate(&design, format, &output),
        Command::Catalog(CatalogCommand::Check { file }) => run_catalog_check(&file),
        Command::Simulate {
            design,
            payload,
            move_index,
            output,
            format,
            catalog,
            rank,
            ranked,
        } => commands::run_simulate(&commands::SimulateArgs {
            design,
            payload,
            move_index,
            output,
            format,
            catalog,
            rank,
            ranked,
        }),
        Command::Validate {
            design,
            measured,
            payload,
            format,
            catalog,
        } => commands::run_validate(&commands::ValidateArgs {
            design,
            measured,
            payload,
            format,
            catalog,
        }),
        Command::Sweep {
            design,
            catalog,
            top,
            output,
            format,
            objective,
            skip_invalid,
        } => run_sweep(&SweepArgs {
            design,
            catalog,
            top,
            output,
            format,
            objective,
            skip_invalid,
        }),
    }
}

/// The catalog to use: the flag, else the design file's `catalog`.
pub fn catalog_path(design: &Design, flag: Option<&Path>) -> Option<PathBuf> {
    flag.map(Path::to_path_buf)
        .or_else(|| design.catalog.clone())
}

/// The design file's compensator, loading the catalog only when it names a part.
pub fn fixed_compensator(
    design: &Design,
    catalog: Option<&Path>,
) -> Result<ResolvedCompensator, Error> {
    if !design.fixed_needs_catalog() {
        return design.resolve_fixed(None);
    }
    let cat = match catalog_path(design, catalog) {
        Some(p) => Some(Catalog::load(&p, true)?),
        None => None,
    };
    design.resolve_fixed(cat.as_ref())
}

fn run_catalog_check(path: &Path) -> Result<i32, Error> {
    let src = crate::tomlfile::TomlSource::read(path)?;
    let cat = Catalog::from_source(&src)?;
    print_stdout(&catalog::summary(&cat));
    for p in &cat.problems {
        print_stdout(&format!(
            "problem: {}\n",
            p.to_string().lines().next().unwrap_or("")
        ));
    }
    if cat.parts.is_empty() {
        eprintln!(
            "error: {}: the catalog holds no usable spring",
            path.display()
        );
        return Ok(crate::error::exit::BAD_INPUT);
    }
    Ok(if cat.problems.is_empty() {
        0
    } else {
        crate::error::exit::BAD_INPUT
    })
}

fn run_evaluate(path: &Path, format: Format, output: &OutputArgs) -> Result<i32, Error> {
    if format == Format::Csv {
        return Err(InputError::flag("--format", "evaluate writes table or json, not csv").into());
    }
    let design = Design::load(path)?;
    let spring = fixed_compensator(&design, None)?.spring;
    // The only files evaluate writes are plots: with --no-plots no folder is made.
    let out = (!output.no_plots)
        .then(|| output.create(&design))
        .transpose()?;
    let eval = evaluate::evaluate(&design, spring)?;
    if let Some(dir) = &out {
        let [png, svg] = plots::residual_torque(&eval.residual_plot())?
            .write(dir, plots::names::RESIDUAL_TORQUE)?;
        eprintln!("wrote {} and {}", png.display(), svg.display());
    }
    match format {
        Format::Json => print_stdout(&(to_json(&eval)? + "\n")),
        Format::Table | Format::Csv => print_stdout(&evaluate::render_table(&eval)), // csv refused above
    }
    Ok(0)
}

/// Write to stdout; a closed pipe (`gravcomp ... | head`) is not an error.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("error: cannot write to stdout: {e}");
        }
    }
}

/// Pretty JSON, refusing NaN and infinities (serde_json would write them as null).
pub fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    let v = serde_json::to_value(value).map_err(|e| Error::Internal(e.to_string()))?;
    fn check(v: &serde_json::Value, path: &str) -> Result<(), Error> {
        match v {
            serde_json::Value::Null => {
                Err(Error::Internal(format!("{path} is not a finite number")))
            }
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .try_for_each(|(i, x)| check(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => o
                .iter()
                .try_for_each(|(k, x)| check(x, &format!("{path}.{k}"))),
            _ => Ok(()),
        }
    }
    check(&v, "output")?;
    serde_json::to_string_pretty(value).map_err(|e| Error::Internal(e.to_string()))
}

struct SweepArgs {
    design: PathBuf,
    catalog: Option<PathBuf>,
    top: Option<usize>,
    output: OutputArgs,
    format: Format,
    objective: Option<ObjectiveArg>,
    skip_invalid: bool,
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

fn run_sweep(args: &SweepArgs) -> Result<i32, Error> {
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
