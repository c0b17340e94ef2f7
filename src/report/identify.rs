//! `identify`'s table, JSON and the `[link]` snippet.

use serde::Serialize;

use crate::identify::Identification;

/// What `identify` prints.
#[derive(Debug, Clone, Serialize)]
pub struct IdentifyOutput {
    /// The run's name.
    pub design: String,
    /// l1 (m) at which the masses are identified.
    pub l1_m: f64,
    /// The identification.
    #[serde(flatten)]
    pub identification: Identification,
    /// A `[link]` table to paste into the design file (the design's values where the data do
    /// not fix one).
    pub link_toml: String,
}

/// The design's values used where the data do not identify a parameter.
#[derive(Debug, Clone, Copy)]
pub struct Fallback {
    /// l (m).
    pub length: f64,
    /// Link mass (kg).
    pub mass: f64,
    /// EI (N·m²).
    pub flexural_rigidity: f64,
    /// m_la1, m_la2, m_lg1, m_lg2 (kg) of the design at l1.
    pub masses: [f64; 4],
}

/// The `[link]` snippet: estimates where identified, the design's values (marked) elsewhere.
pub fn link_toml(id: &Identification, l1: f64, d: &Fallback) -> String {
    let e = &id.estimates;
    let line = |key: &str, v: Option<f64>, fallback: f64| match v {
        Some(x) => format!("{key} = {x:.6}\n"),
        None => format!("{key} = {fallback:.6}  # not identified: the design's value\n"),
    };
    let mut s = String::from("[link]\n");
    s.push_str(&format!("length_m = {}\n", d.length));
    s.push_str(&line(
        "flexural_rigidity_n_m2",
        e.flexural_rigidity_n_m2,
        d.flexural_rigidity,
    ));
    s.push_str(&format!("mass_kg = {}\n", d.mass));
    s.push_str(&format!("masses_identified_at_l1_m = {l1}\n"));
    s.push_str(&line(
        "inertial_mass_base_kg",
        e.inertial_mass_base_kg,
        d.masses[0],
    ));
    s.push_str(&line(
        "inertial_mass_tip_kg",
        e.inertial_mass_tip_kg,
        d.masses[1],
    ));
    s.push_str(&line(
        "gravitational_mass_base_kg",
        e.gravitational_mass_base_kg,
        d.masses[2],
    ));
    s.push_str(&line(
        "gravitational_mass_tip_kg",
        e.gravitational_mass_tip_kg,
        d.masses[3],
    ));
    s
}

/// The table for people.
pub fn table(o: &IdentifyOutput) -> String {
    let id = &o.identification;
    let mut s = format!(
        "design {}: identified at l1 = {} m (λ = {:.4}) from {} rest rows and {} frequencies\n",
        o.design, o.l1_m, id.lambda, id.rows[0], id.rows[1]
    );
    let (e, se) = (&id.estimates, &id.standard_errors);
    let rows = [
        (
            "m_lg1 (kg)",
            e.gravitational_mass_base_kg,
            se.gravitational_mass_base_kg,
        ),
        (
            "m_lg2 (kg)",
            e.gravitational_mass_tip_kg,
            se.gravitational_mass_tip_kg,
        ),
        (
            "m_la1 (kg)",
            e.inertial_mass_base_kg,
            se.inertial_mass_base_kg,
        ),
        (
            "m_la2 (kg)",
            e.inertial_mass_tip_kg,
            se.inertial_mass_tip_kg,
        ),
        (
            "m_la1·a + m_la2·b (kg)",
            e.inertial_combination_kg,
            se.inertial_combination_kg,
        ),
        (
            "EI (N·m²)",
            e.flexural_rigidity_n_m2,
            se.flexural_rigidity_n_m2,
        ),
    ];
    s.push_str(&format!(
        "{:<24} {:>14} {:>14}\n",
        "parameter", "estimate", "std. error"
    ));
    for (name, v, sd) in rows {
        match v {
            Some(v) => s.push_str(&format!(
                "{name:<24} {v:>14.6} {:>14.3e}\n",
                sd.unwrap_or(f64::NAN)
            )),
            None => s.push_str(&format!("{name:<24} {:>14}\n", "not identifiable")),
        }
    }
    s.push_str(&format!("fit RMS (torques): {:.4e} N·m\n", id.fit_rms_nm));
    if let Some(d) = &id.dynamic {
        let fits: Vec<String> = d
            .signals
            .iter()
            .zip(&d.fit_percent)
            .map(|(c, f)| format!("{c} {f:.2} %"))
            .collect();
        s.push_str(&format!(
            "move record ({} samples, {} kg): m_la1, m_la2 fitted to {}; fit RMS {:.4e} N·m; \
             correlation {:.3}; {} Gauss–Newton iterations, {} simulations\n",
            d.rows,
            d.payload_kg,
            fits.join(", "),
            d.fit_rms_nm,
            d.correlation,
            d.iterations,
            d.simulations
        ));
        if !d.unused_signals.is_empty() {
            s.push_str(&format!(
                "move record: not fitted: {}\n",
                d.unused_signals.join(", ")
            ));
        }
    }
    for m in &id.not_identifiable {
        s.push_str(&format!(
            "not identifiable: {}: {}\n",
            m.parameter, m.reason
        ));
    }
    for n in &id.notes {
        s.push_str(&format!("note: {n}\n"));
    }
    s.push('\n');
    s.push_str(&o.link_toml);
    s
}
