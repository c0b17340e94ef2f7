//! The command line: argument definitions and dispatch. Each command is a thin wrapper over the
//! library; all the work is in the modules it calls.

use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};

use crate::design::{Design, StiffnessSpec};
use crate::error::{Error, InputError};
use crate::evaluate;
use crate::model::Spring;
use crate::output::OutputDir;
use crate::plots;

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
        #[command(flatten)]
        output: OutputArgs,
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
    }
}

/// The design file's compensator as a model spring.
pub fn fixed_spring(design: &Design) -> Result<Spring, Error> {
    match &design.compensator.stiffness {
        StiffnessSpec::Total(k) => Ok(design.compensator.spring(*k)),
        StiffnessSpec::Part { .. } => Err(InputError::new(
            &design.path,
            "compensator.part_number",
            "catalog parts are not supported yet: give stiffness_total_n_per_m",
        )
        .into()),
    }
}

fn run_evaluate(path: &Path, format: Format, output: &OutputArgs) -> Result<i32, Error> {
    if format == Format::Csv {
        return Err(InputError::flag("--format", "evaluate writes table or json, not csv").into());
    }
    let design = Design::load(path)?;
    let spring = fixed_spring(&design)?;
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
