//! Brings the 2022 package prices of the McMaster-Carr dataset into the spring catalog.
//!
//! ```text
//! cargo run --release --example catalog_prices -- \
//!     catalogs/raw/mcmaster_springs_english__jay-j_virtual-counterweight.csv \
//!     catalogs/real_extension_springs.toml
//! ```
//!
//! For every `[[spring]]` record with a `source_row`, the row of that number (1-based data row)
//! of the CSV must carry the same `part_number`; its `pkg_cost` (USD) and `pkg_qty` become
//! `package_price_usd` and `package_quantity`, with `price_date = "2022-12"` (the dataset's
//! commit of 19 Dec 2022, catalogs/SOURCES.md). The three lines go right after `source_row`.
//! Lines of those three keys already in the file are replaced, so running it twice gives the
//! same file. Everything else in the catalog is left byte for byte. Records without a
//! `source_row` (Lee Spring) get no price. Any mismatch stops the run and writes nothing.

use std::process::ExitCode;

/// The dataset's date (catalogs/SOURCES.md: commit e56eb3a of 19 Dec 2022).
const PRICE_DATE: &str = "2022-12";
const PRICE_KEYS: [&str; 3] = ["package_price_usd", "package_quantity", "price_date"];

struct Row {
    part_number: String,
    cost: f64,
    qty: u64,
}

fn read_csv(path: &str) -> Result<Vec<Row>, String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{path}: {e}"))?;
    let headers = r.headers().map_err(|e| format!("{path}: {e}"))?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{path}: no column `{name}`"))
    };
    let (pn, cost, qty) = (col("part_number")?, col("pkg_cost")?, col("pkg_qty")?);
    let mut rows = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| format!("{path}: {e}"))?;
        let row = i + 1;
        let c: f64 = rec[cost]
            .trim()
            .parse()
            .map_err(|e| format!("{path}: data row {row}: pkg_cost `{}`: {e}", &rec[cost]))?;
        let q: u64 = rec[qty]
            .trim()
            .parse()
            .map_err(|e| format!("{path}: data row {row}: pkg_qty `{}`: {e}", &rec[qty]))?;
        if !(c.is_finite() && c > 0.0) || q == 0 {
            return Err(format!(
                "{path}: data row {row}: pkg_cost {c} / pkg_qty {q} is not a price"
            ));
        }
        rows.push(Row {
            part_number: rec[pn].trim().to_string(),
            cost: c,
            qty: q,
        });
    }
    Ok(rows)
}

/// The value of `key = value` on a line, if the line sets that key.
fn value_of<'a>(line: &'a str, key: &str) -> Option<&'a str> {
    let rest = line.trim_start().strip_prefix(key)?;
    let rest = rest.trim_start().strip_prefix('=')?;
    Some(rest.trim())
}

fn run(csv_path: &str, toml_path: &str) -> Result<(usize, usize), String> {
    let rows = read_csv(csv_path)?;
    let text = std::fs::read_to_string(toml_path).map_err(|e| format!("{toml_path}: {e}"))?;
    let mut out = String::with_capacity(text.len() + rows.len() * 80);
    let (mut priced, mut unpriced) = (0, 0);
    let mut part_number: Option<String> = None;
    let mut in_record = false;
    for (n, line) in text.split_inclusive('\n').enumerate() {
        let t = line.trim();
        if t == "[[spring]]" {
            if in_record && part_number.is_none() {
                return Err(format!(
                    "{toml_path}:{}: a record without part_number",
                    n + 1
                ));
            }
            in_record = true;
            part_number = None;
            unpriced += 1; // undone below when the record gets a price
        }
        if PRICE_KEYS.iter().any(|k| value_of(line, k).is_some()) {
            continue; // replaced below
        }
        out.push_str(line);
        if let Some(v) = value_of(line, "part_number") {
            part_number = Some(v.trim_matches('"').to_string());
        }
        if let Some(v) = value_of(line, "source_row") {
            let row: usize = v
                .parse()
                .map_err(|e| format!("{toml_path}:{}: source_row `{v}`: {e}", n + 1))?;
            let pn = part_number
                .as_deref()
                .ok_or_else(|| format!("{toml_path}:{}: source_row before part_number", n + 1))?;
            let r = row
                .checked_sub(1)
                .and_then(|i| rows.get(i))
                .ok_or_else(|| {
                    format!(
                        "{toml_path}:{}: source_row {row} is not a data row of {csv_path} ({} rows)",
                        n + 1,
                        rows.len()
                    )
                })?;
            if r.part_number != pn {
                return Err(format!(
                    "{toml_path}:{}: part {pn} has source_row {row}, but that row of {csv_path} is part {}",
                    n + 1,
                    r.part_number
                ));
            }
            if !line.ends_with('\n') {
                out.push('\n');
            }
            // {:?} keeps a decimal point (13.0 stays a TOML float) and round-trips the CSV value.
            out.push_str(&format!(
                "package_price_usd = {:?}\npackage_quantity = {}\nprice_date = \"{PRICE_DATE}\"\n",
                r.cost, r.qty
            ));
            priced += 1;
            unpriced -= 1;
        }
    }
    if priced != rows.len() {
        return Err(format!(
            "{priced} records have a source_row, but {csv_path} has {} rows",
            rows.len()
        ));
    }
    let tmp = format!("{toml_path}.tmp");
    std::fs::write(&tmp, out).map_err(|e| format!("{tmp}: {e}"))?;
    std::fs::rename(&tmp, toml_path).map_err(|e| format!("{toml_path}: {e}"))?;
    Ok((priced, unpriced))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [csv_path, toml_path] = args.as_slice() else {
        eprintln!("usage: catalog_prices RAW.csv CATALOG.toml");
        return ExitCode::from(2);
    };
    match run(csv_path, toml_path) {
        Ok((priced, unpriced)) => {
            eprintln!(
                "{toml_path}: {priced} records priced ({PRICE_DATE}), {unpriced} without a price"
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
