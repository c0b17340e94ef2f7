//! The command line: argument definitions and dispatch. Each command is a thin wrapper over the
//! library; all the work is in the modules it calls.

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};

use crate::catalog::{self, Catalog};
use crate::design::{Design, ResolvedCompensator};
use crate::error::{Error, InputError};
use crate::evaluate;
use crate::output::{to_json, OutputDir};
use crate::plots;

pub mod simulate;
pub mod sweep;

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
    Sweep(sweep::SweepArgs),
    /// Spring catalogs.
    #[command(subcommand, after_help = EXIT_CODES)]
    Catalog(CatalogCommand),
    /// Simulate one move of the design file (flexible link, θm prescribed): the time series as
    /// CSV in the output folder, and the dynamic check (motor torque, spring, tip vibration).
    #[command(after_help = EXIT_CODES)]
    Simulate(simulate::SimulateArgs),
    /// Drive the simulation with a measured θm(t) and compare the measured tip position,
    /// coupling and attachment torques with the model (fit as in the paper, and largest error).
    #[command(after_help = EXIT_CODES)]
    Validate(simulate::ValidateArgs),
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
        Command::Simulate(args) => simulate::run_simulate(&args),
        Command::Validate(args) => simulate::run_validate(&args),
        Command::Sweep(args) => sweep::run(&args),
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
