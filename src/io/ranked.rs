//! Reading a sweep's `ranked.json` back (`simulate --rank K`): the same [`RankedFile`] type the
//! sweep wrote, through serde, and the design of rank K resolved against its catalog.

use std::path::Path;

use super::catalog;
use crate::error::{Error, InputError};
use crate::mechanism::{Compensator, Mechanism, Placement, SpringCount};
use crate::report::ranked::RankedFile;
use crate::study::{FixedCompensator, Study};

/// Read `ranked.json`.
pub fn read(path: &Path) -> Result<RankedFile, Error> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::io(path, "read the ranked designs", &e))?;
    serde_json::from_str(&text).map_err(|e| {
        InputError::new(
            path,
            "",
            format!(
                "not a ranked.json written by `gravcomp sweep` (line {}, column {}: {e})",
                e.line(),
                e.column()
            ),
        )
        .into()
    })
}

/// The compensator of rank `k` of `file` (read from `path`), with its part's rating from the
/// catalog: `catalog_flag`, else the one the sweep used if it is still there, else the study's.
pub fn ranked_compensator(
    study: &Study,
    path: &Path,
    file: &RankedFile,
    k: usize,
    catalog_flag: Option<&Path>,
) -> Result<FixedCompensator, Error> {
    if file.design != study.name {
        return Err(InputError::new(
            path,
            "design",
            format!(
                "holds the designs of `{}`, not of `{}`: pass the ranked.json of this design with --ranked",
                file.design, study.name
            ),
        )
        .into());
    }
    let (i, row) = file
        .designs
        .iter()
        .enumerate()
        .find(|(_, d)| d.rank == k)
        .ok_or_else(|| {
            InputError::flag(
                "--rank",
                format!(
                    "{} holds no design of rank {k} ({} designs)",
                    path.display(),
                    file.designs.len()
                ),
            )
        })?;
    let bad = |key: &str, msg: String| Error::from(InputError::new(path, key, msg));
    if !(row.l1_m > 0.0 && row.l1_m < study.platform.link.length && row.l_s_m > 0.0) {
        return Err(bad(
            &format!("designs[{i}]"),
            format!(
                "l1_m = {}, l_s_m = {} do not fit this design's link",
                row.l1_m, row.l_s_m
            ),
        ));
    }
    let swept = Path::new(&file.catalog);
    let materials = catalog::Materials {
        table: &study.materials,
        fallback: study.fallback_material,
    };
    let cat = match catalog_flag {
        Some(p) => catalog::load_with(p, true, &materials)?,
        None if swept.is_file() => catalog::load_with(swept, true, &materials)?,
        None if !study.catalog.parts.is_empty() => study.catalog.clone(),
        None => {
            return Err(InputError::flag(
                "--catalog",
                "a ranked design names a catalog part: set `catalog` in the design file or pass --catalog",
            )
            .into())
        }
    };
    let part = cat
        .find(Some(&row.vendor), &row.part_number)
        .ok_or_else(|| {
            bad(
                &format!("designs[{i}].part_number"),
                format!(
                    "{} is not in the catalog {}",
                    row.part_number,
                    cat.path.display()
                ),
            )
        })?;
    let count = SpringCount {
        per_side: row.springs_per_side,
        sides: row.sides,
    };
    if count.per_side == 0 || count.sides == 0 {
        return Err(bad(
            &format!("designs[{i}].springs_per_side"),
            "must be ≥ 1".into(),
        ));
    }
    if row.mechanism != study.bounds.kind {
        return Err(bad(
            &format!("designs[{i}].mechanism"),
            format!(
                "\"{}\", but this design file's mechanism is \"{}\": was the sweep run with another design file?",
                row.mechanism, study.bounds.kind
            ),
        ));
    }
    let mechanism = Mechanism {
        kind: row.mechanism,
        second: match row.springs.as_slice() {
            [] => None,
            [_, s] if row.springs_per_side == 2 => Some(Placement {
                l_s: s.l_s_m,
                anchor_x: s.anchor_x_m,
                pre_extension: s.pre_extension_m,
            }),
            _ => {
                return Err(bad(
                    &format!("designs[{i}].springs"),
                    "one entry per spring of a side, for 2 springs per side".into(),
                ))
            }
        },
        rating: part.rating,
        count,
        l1: row.l1_m,
        l_s: row.l_s_m,
        anchor_x: row.anchor_x_m,
        pre_extension: row.pre_extension_m,
    };
    let k_cat = mechanism.stiffness();
    if (row.stiffness_total_n_per_m - k_cat).abs() > 1e-6 * k_cat {
        return Err(bad(
            &format!("designs[{i}].stiffness_total_n_per_m"),
            format!(
                "{} N/m, but the catalog {} gives {k_cat} N/m for this part: was the sweep run with another catalog?",
                row.stiffness_total_n_per_m,
                cat.path.display()
            ),
        ));
    }
    Ok(FixedCompensator {
        compensator: Compensator::Real(mechanism),
        label: format!(
            "rank {k}: {} {} ×{}/side ×{} sides",
            part.vendor, part.part_number, count.per_side, count.sides
        ),
    })
}
