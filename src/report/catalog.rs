//! The summary `gravcomp catalog check` prints.

use std::collections::BTreeMap;

use crate::catalog::{Catalog, SpringPart};
use crate::materials::MaterialTable;
use crate::spring_life::{self, StrengthLimits};

/// Counts by vendor, the ranges of rate, usable extension and load, the flagged records; per
/// material the S_ut range over the wire sizes used, and the parts whose rated maximum load
/// already exceeds the static allowable (machine hooks assumed where the catalog gives none).
pub fn summary(cat: &Catalog, table: &MaterialTable) -> String {
    let mut by_vendor: BTreeMap<&str, usize> = BTreeMap::new();
    for p in &cat.parts {
        *by_vendor.entry(&p.vendor).or_default() += 1;
    }
    let range = |f: &dyn Fn(&SpringPart) -> f64| {
        cat.parts
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    };
    let (r0, r1) = range(&|p| p.rating.rate);
    let (x0, x1) = range(&|p| p.rating.usable_extension());
    let (f0, f1) = range(&|p| p.rating.max_load);
    let limited = cat
        .parts
        .iter()
        .filter(|p| p.rating.usable_extension() < p.rating.max_extension * (1.0 - 1e-9))
        .count();
    let noted = cat
        .parts
        .iter()
        .filter(|p| p.consistency_note.is_some())
        .count();
    let mut s = format!("catalog {}\n", cat.path.display());
    s += &format!("  valid records: {}\n", cat.parts.len());
    for (v, n) in &by_vendor {
        s += &format!("    {v}: {n}\n");
    }
    s += &format!("  invalid records: {}\n", cat.problems.len());
    if !cat.parts.is_empty() {
        s += &format!("  rate: {r0:.4} – {r1:.1} N/m\n");
        s += &format!("  usable extension: {:.1} – {:.1} mm\n", x0 * 1e3, x1 * 1e3);
        s += &format!("  max load: {f0:.3} – {f1:.1} N\n");
        s += &format!(
            "  extension limited by max load (usable = (max load − initial tension)/rate): {limited}\n"
        );
        s += &format!("  records with a consistency_note: {noted}\n");
        s += &price_summary(cat);
    }
    s += &strength_summary(cat, table);
    s
}

/// How many parts carry a price, the range of their unit prices, and the price dates.
fn price_summary(cat: &Catalog) -> String {
    let priced: Vec<_> = cat.parts.iter().filter_map(|p| p.price.as_ref()).collect();
    if priced.is_empty() {
        return "  priced records: 0\n".into();
    }
    let (lo, hi) = priced
        .iter()
        .map(|p| p.unit_price_usd())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    let dates: std::collections::BTreeSet<&str> = priced.iter().map(|p| p.date.as_str()).collect();
    format!(
        "  priced records: {} (USD {lo:.2} – {hi:.2} per spring; prices of {}; check the vendor for today's)\n",
        priced.len(),
        dates.into_iter().collect::<Vec<_>>().join(", ")
    )
}

/// One part, for people: ratings, wire, price with its date, source (`gravcomp catalog show`).
pub fn part_details(p: &SpringPart) -> String {
    let r = &p.rating;
    let mm = |x: Option<f64>| x.map_or("–".to_string(), |v| format!("{:.2} mm", v * 1e3));
    let mut s = format!("{} {} (line {})\n", p.vendor, p.part_number, p.line);
    s += &format!("  rate: {} N/m\n", r.rate);
    s += &format!("  initial tension: {} N\n", r.initial_tension);
    s += &format!("  free length: {:.1} mm\n", r.free_length * 1e3);
    s += &format!(
        "  max extension: {:.1} mm listed, {:.1} mm usable; max load {} N\n",
        r.max_extension * 1e3,
        r.usable_extension() * 1e3,
        r.max_load
    );
    s += &format!(
        "  outer diameter: {}; wire: {}; material: {}\n",
        mm(p.outer_diameter),
        mm(p.wire_diameter),
        p.material.as_deref().unwrap_or("–")
    );
    s += &match &p.price {
        Some(price) => format!(
            "  price: {price} = USD {:.2} per spring\n",
            price.unit_price_usd()
        ),
        None => "  price: not in the catalog\n".into(),
    };
    if let Some(n) = &p.consistency_note {
        s += &format!("  consistency note: {n}\n");
    }
    if let Some(src) = &p.source {
        s += &format!("  source: {src}\n");
    }
    s
}

fn strength_summary(cat: &Catalog, table: &MaterialTable) -> String {
    let mut by_material: BTreeMap<usize, (usize, f64, f64)> = BTreeMap::new();
    let mut over: Vec<String> = Vec::new();
    let mut without = 0;
    let mut unwindable = 0;
    for p in &cat.parts {
        let Some(body) = p.body else {
            without += 1;
            continue;
        };
        let r = &p.rating;
        let stress = spring_life::check(&body, table, r, r.initial_tension, r.max_load);
        if !stress.initial_tension_in_windable_range {
            unwindable += 1;
        }
        let e = by_material
            .entry(body.material)
            .or_insert((0, f64::INFINITY, 0.0));
        e.0 += 1;
        e.1 = e.1.min(stress.tensile_strength_mpa);
        e.2 = e.2.max(stress.tensile_strength_mpa);
        if stress.fs_static < StrengthLimits::default().min_static_safety_factor {
            over.push(format!(
                "{} {} (static factor {:.2} at its max load {} N)",
                p.vendor, p.part_number, stress.fs_static, r.max_load
            ));
        }
    }
    let mut s = String::from("  wire strength S_ut by material (Shigley Table 10-4):\n");
    for (m, (n, lo, hi)) in &by_material {
        let mat = &table.materials[*m];
        s += &format!(
            "    {} ({}): {n} parts, S_ut {lo:.0} – {hi:.0} MPa\n",
            mat.name, mat.astm
        );
    }
    if without > 0 {
        s += &format!("  parts without wire or outer diameter (no stress check): {without}\n");
    }
    s += &format!(
        "  parts whose initial tension lies outside the range a spring maker winds at their index (Shigley sec. 10-11; a data check): {unwindable}\n"
    );
    s += &format!(
        "  parts whose rated max load exceeds the static allowable (Table 10-7; hook radii assumed where not given): {}\n",
        over.len()
    );
    for o in &over {
        s += &format!("    {o}\n");
    }
    s
}
