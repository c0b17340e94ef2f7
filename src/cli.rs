//! The command line: argument definitions and dispatch. Each command is a thin wrapper over the
//! library; all the work is in the modules it calls.

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};

use crate::catalog::{self, Catalog};
use crate::design::{Design, ResolvedCompensator};
use crate::dynamics::commands;
use crate::error::{Error, InputError};
use crate::evaluate;

const EXIT_CODES: &str = "\
Exit codes:
  0  success
  1  no feasible design (the search ran; see the pruning summary)
  2  bad input (design file, catalog, measured CSV, flags or output path)
  3  internal error";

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
        /// Output folder; default output/<design name>.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Table)]
        format: Format,
        /// Spring catalog; default: the design file's `catalog`.
        #[arg(long, value_name = "FILE")]
        catalog: Option<PathBuf>,
        /// Simulate the design of this rank in a sweep's ranked.json instead of the design
        /// file's compensator.
        #[arg(long, value_name = "K")]
        rank: Option<usize>,
        /// The sweep's ranked.json; default <output folder>/ranked.json.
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
        Command::Evaluate { design, format } => run_evaluate(&design, format),
        Command::Catalog(CatalogCommand::Check { file }) => run_catalog_check(&file),
        Command::Simulate {
            design,
            payload,
            move_index,
            out,
            format,
            catalog,
            rank,
            ranked,
        } => commands::run_simulate(&commands::SimulateArgs {
            design,
            payload,
            move_index,
            out,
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

fn run_evaluate(path: &Path, format: Format) -> Result<i32, Error> {
    let design = Design::load(path)?;
    let fixed = fixed_compensator(&design, None)?;
    let eval = evaluate::evaluate(&design, fixed.spring)?;
    match format {
        Format::Table => print_stdout(&evaluate::render_table(&eval)),
        Format::Json => print_stdout(&(to_json(&eval)? + "\n")),
        Format::Csv => {
            return Err(
                InputError::flag("--format", "evaluate writes table or json, not csv").into(),
            )
        }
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
