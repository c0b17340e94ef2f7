//! `gravcomp catalog check` and `gravcomp catalog show`.

use std::path::{Path, PathBuf};

use gravcomp::error::{exit, Error, InputError};
use gravcomp::io::{catalog, toml::TomlSource};
use gravcomp::materials::MaterialTable;
use gravcomp::report;

use super::print_stdout;

#[derive(clap::Subcommand, Debug)]
pub(super) enum CatalogCommand {
    /// Validate a catalog: a summary (counts, rate and extension ranges) and every problem.
    Check {
        /// Catalog file (TOML, `[[spring]]` records).
        file: PathBuf,
    },
    /// Show parts: ratings, wire, the package price with its date, the source.
    Show {
        /// Catalog file (TOML, `[[spring]]` records).
        file: PathBuf,
        /// Part numbers to show.
        #[arg(required = true)]
        parts: Vec<String>,
        /// Only parts of this vendor.
        #[arg(long)]
        vendor: Option<String>,
    },
}

pub(super) fn run(c: &CatalogCommand) -> Result<i32, Error> {
    let file = match c {
        CatalogCommand::Check { file } => file,
        CatalogCommand::Show {
            file,
            parts,
            vendor,
        } => return show(file, parts, vendor.as_deref()),
    };
    let src = TomlSource::read(file)?;
    let cat = catalog::from_source(&src, &catalog::Materials::builtin())?;
    print_stdout(&report::catalog::summary(&cat, MaterialTable::shared()));
    for p in &cat.problems {
        print_stdout(&format!(
            "problem: {}\n",
            p.to_string().lines().next().unwrap_or("")
        ));
    }
    if cat.parts.is_empty() {
        eprintln!(
            "error: {}: the catalog holds no usable spring",
            file.display()
        );
        return Ok(exit::BAD_INPUT);
    }
    Ok(if cat.problems.is_empty() {
        exit::SUCCESS
    } else {
        exit::BAD_INPUT
    })
}

fn show(file: &Path, parts: &[String], vendor: Option<&str>) -> Result<i32, Error> {
    let cat = catalog::load(file, true)?;
    let mut found = Vec::with_capacity(parts.len());
    for number in parts {
        let part = cat.find(vendor, number.trim()).ok_or_else(|| {
            InputError::new(
                file,
                "part_number",
                format!("{number} is not in this catalog, or its record is invalid (`gravcomp catalog check` lists the problems)"),
            )
        })?;
        found.push(report::catalog::part_details(part));
    }
    print_stdout(&found.join("\n"));
    Ok(exit::SUCCESS)
}
