//! Property-based fuzzing (bounded, runs in CI): the loaders and the model's entry points never
//! panic, never loop forever, and never let NaN or infinity reach an output.

mod common;
use common::*;
use gravcomp::catalog::Catalog;
use gravcomp::design::Design;
use gravcomp::error::Error;
use gravcomp::model::{Arm, Link, Spring};
use gravcomp::tomlfile::TomlSource;
use proptest::prelude::*;
use std::path::Path;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Numbers a hand-written or exported file may hold.
fn nasty_number() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("0.0".to_string()),
        Just("-0.0".to_string()),
        Just("1e308".to_string()),
        Just("-1e-300".to_string()),
        Just("\"12\"".to_string()),
        Just("[]".to_string()),
        Just("".to_string()),
        (-1e4f64..1e4).prop_map(|x| format!("{x:?}")),
        (-10i64..10).prop_map(|x| x.to_string()),
    ]
}

fn design_text() -> String {
    std::fs::read_to_string(repo_file("designs/cambera2018.toml")).unwrap()
}

/// Replace the value on the `line`-th `key = value` line.
fn mutate(text: &str, line: usize, value: &str) -> String {
    let assignments: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains(" = ") && !l.trim_start().starts_with('#'))
        .map(|(i, _)| i)
        .collect();
    let target = assignments[line % assignments.len()];
    text.lines()
        .enumerate()
        .map(|(i, l)| {
            if i == target {
                let key = l.split(" = ").next().unwrap();
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn assert_finite_json(v: &serde_json::Value) {
    match v {
        serde_json::Value::Number(n) => assert!(n.as_f64().unwrap().is_finite()),
        serde_json::Value::Null => panic!("null (a NaN?) in an output"),
        serde_json::Value::Array(a) => a.iter().for_each(assert_finite_json),
        serde_json::Value::Object(o) => o.values().for_each(assert_finite_json),
        _ => {}
    }
}

proptest! {
    #![proptest_config(config(300))]

    /// A design file with one value replaced by anything: an input error naming a key, or a
    /// valid design whose evaluation is finite.
    #[test]
    fn design_loader_never_panics(line in 0usize..200, value in nasty_number()) {
        let text = mutate(&design_text(), line, &value);
        let src = TomlSource::from_text(Path::new("fuzz.toml"), &text);
        match Design::from_source(&src) {
            Err(Error::Input(e)) => prop_assert!(!e.to_string().is_empty()),
            Err(other) => prop_assert!(false, "not an input error: {other}"),
            Ok(design) => {
                let spring = design.resolve_fixed(None).map(|r| r.spring);
                if let Ok(spring) = spring {
                    match gravcomp::evaluate::evaluate(&design, spring) {
                        Ok(eval) => assert_finite_json(&serde_json::to_value(&eval).unwrap()),
                        // A design the model refuses (e.g. a link that buckles) or cannot solve:
                        // reported with exit code 2 or 3, and no output.
                        Err(Error::Input(_)) | Err(Error::Internal(_)) => {}
                        Err(e) => prop_assert!(false, "unexpected {e}"),
                    }
                }
            }
        }
    }

    /// Arbitrary bytes never panic the design loader.
    #[test]
    fn design_loader_takes_garbage(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let src = TomlSource::from_text(Path::new("garbage.toml"), &text);
        prop_assert!(Design::from_source(&src).is_err());
    }

    /// Catalog records with any values: valid parts are physical, bad ones are problems.
    #[test]
    fn catalog_loader_never_panics(
        values in proptest::collection::vec(nasty_number(), 5),
        drop_field in 0usize..8,
    ) {
        let fields = ["rate_n_per_m", "initial_tension_n", "free_length_m", "max_extension_m", "max_load_n"];
        let mut rec = String::from("[[spring]]\nvendor = \"V\"\npart_number = \"P\"\n");
        for (i, (f, v)) in fields.iter().zip(&values).enumerate() {
            if i != drop_field {
                rec += &format!("{f} = {v}\n");
            }
        }
        let src = TomlSource::from_text(Path::new("fuzz_catalog.toml"), &rec);
        if let Ok(cat) = Catalog::from_source(&src) {
            for p in &cat.parts {
                let r = p.rating;
                prop_assert!(r.rate > 0.0 && r.rate.is_finite());
                prop_assert!(r.initial_tension >= 0.0 && r.max_load > r.initial_tension);
                prop_assert!(r.usable_extension() > 0.0 && r.usable_extension().is_finite());
            }
            prop_assert_eq!(cat.parts.len() + cat.problems.len(), 1);
        }
    }
}

proptest! {
    #![proptest_config(config(2000))]

    /// The statics at extreme but physical inputs: converged and finite, or NoConvergence.
    #[test]
    fn statics_are_finite_or_refused(
        ei in 1e-2f64..1e9, length in 0.1f64..20.0, l1_frac in 0.01f64..0.99,
        m_tip in 0.0f64..500.0, k in 0.0f64..1e6, l_s in 1e-3f64..5.0, e in -1.0f64..1.0,
        theta in 0.0f64..std::f64::consts::TAU,
    ) {
        let link = Link { length, flexural_rigidity: ei, l1_ref: 0.5 * length, ..table1_link() };
        let spring = Spring { stiffness: k, l1: l1_frac * length, l_s, pre_extension: e };
        let arm = Arm::new(&link, G, m_tip, spring);
        if let Ok(s) = arm.solve_static(theta, None) {
            for x in [s.theta_t, s.theta_a, s.f_eff, s.gamma_coup, s.gamma_a] {
                prop_assert!(x.is_finite());
            }
            prop_assert!(arm.tip_acceleration(theta, s.theta_t, s.f_eff).abs() * arm.gamma1 < 1e-6 * (1.0 + arm.gamma2 + arm.k_b));
        }
        if let Ok(s) = arm.solve_loop(theta, theta + 0.01, theta) {
            prop_assert!(s.tip_acc.is_finite() && s.gamma_coup.is_finite());
        }
    }
}
