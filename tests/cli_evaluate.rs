//! `gravcomp evaluate` on the shipped design: the JSON schema of the issue and its numbers.

mod common;
use common::*;

#[test]
fn evaluate_json_has_the_documented_keys_and_the_paper_numbers() {
    let out = bin()
        .args([
            "evaluate",
            repo_file("designs/cambera2018.toml").to_str().unwrap(),
            "--format",
            "json",
            "--no-plots",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let payloads = v["payloads"].as_array().unwrap();
    assert_eq!(payloads.len(), 3);
    for (p, m) in payloads.iter().zip(PAYLOADS) {
        assert_eq!(p["mass_kg"].as_f64().unwrap(), m);
        for k in [
            "uncompensated_nm",
            "compensated_nm",
            "reduction_percent",
            "removed_nm",
        ] {
            assert!(p["at_180deg"][k].is_f64(), "at_180deg.{k}");
        }
        assert!(p["worst"]["theta_m_deg"].is_f64() && p["worst"]["coupling_torque_nm"].is_f64());
        assert!(p["first_frequency_hz"].is_f64());
        let curve = p["curve"].as_array().unwrap();
        assert_eq!(curve.len(), 181, "90°–270° by 1°");
        assert_eq!(curve[0]["theta_m_deg"].as_f64().unwrap(), 90.0);
        assert!((curve[180]["theta_m_deg"].as_f64().unwrap() - 270.0).abs() < 1e-9);
        // The worst pose is on the curve and the curve's largest |Γ| is the worst.
        let max = curve
            .iter()
            .map(|c| c["compensated_nm"].as_f64().unwrap().abs())
            .fold(0.0, f64::max);
        assert!((max - p["worst"]["coupling_torque_nm"].as_f64().unwrap().abs()).abs() < 1e-12);
    }
    let tuned = &payloads[1]["at_180deg"];
    assert!((tuned["reduction_percent"].as_f64().unwrap() - 98.4).abs() <= 1.0);
    assert!((tuned["removed_nm"].as_f64().unwrap() / 44.06 - 1.0).abs() <= 0.02);
    // Signs as in MODEL.md: gravity torque at 180° is negative.
    assert!(tuned["uncompensated_nm"].as_f64().unwrap() < 0.0);
}

#[test]
fn evaluate_table_names_units() {
    let out = bin()
        .args([
            "evaluate",
            repo_file("designs/cambera2018.toml").to_str().unwrap(),
            "--no-plots",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    for unit in ["(kg)", "(N·m)", "(%)", "(deg)", "(Hz)"] {
        assert!(text.contains(unit), "missing {unit}\n{text}");
    }
}
