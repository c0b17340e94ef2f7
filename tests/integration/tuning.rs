//! Tolerances, tuning at assembly and the tuned ranking (issue 10): invariants of the tuning,
//! the as-built estimate's round trip, the build sheet's rope length recomputed from the path,
//! the shipped design's re-tuning, and bad input.

use crate::common::*;

use gravcomp::assembly::build_sheet;
use gravcomp::build::{as_built, fit_as_built, TorqueMeasurements};
use gravcomp::build::{built, Adjustment, Deviation, Tolerances};
use gravcomp::catalog::SpringPart;
use gravcomp::io::catalog;
use gravcomp::mechanism::{Mechanism, SpringCount, SpringRating};
use gravcomp::model::Arm;
use gravcomp::search::{
    assess, robustness, robustness_unless, tuned_key_cmp, Adjuster, Evaluator, Objective,
    WeightedPayload,
};
use gravcomp::study::Study;

/// The shipped catalog's 9654K497.
fn part() -> SpringPart {
    let c = catalog::load(&repo_file("catalogs/real_extension_springs.toml"), true).unwrap();
    c.find(Some("McMaster-Carr"), "9654K497").unwrap().clone()
}

/// 9654K497 ×2 per side ×2 sides near the balance of the paper's arm (2.13 kg): l1 0.40 m,
/// l_s 0.10 m, e 42 mm (a tuned-ranking design of the shipped sweep, rounded).
fn design(rating: SpringRating) -> Mechanism {
    Mechanism {
        kind: gravcomp::mechanism::MechanismKind::RopeOverGuide,
        second: None,
        anchor_x: 0.0,
        rating,
        count: SpringCount {
            per_side: 2,
            sides: 2,
        },
        l1: 0.40,
        l_s: 0.10,
        pre_extension: 0.042,
    }
}

fn adjuster(study: &Study, adjustment: Adjustment) -> Adjuster<'_> {
    Adjuster::new(
        &study.platform,
        study.rod,
        study.poses.grid(),
        Objective::Max,
        vec![WeightedPayload {
            mass: 2.13,
            weight: 1.0,
        }],
        adjustment,
        5.0,
    )
}

#[test]
fn zero_tolerances_without_adjustment_give_the_nominal_residual() {
    let study = Study::cambera2018();
    let m = design(part().rating);
    let t = adjuster(&study, Adjustment::none());
    let r = robustness(&t, &m, &Tolerances::zero());
    let nominal = assess(
        &study.platform,
        &study.poses.grid(),
        m.spring(),
        Objective::Max,
    )
    .unwrap()
    .objective_nm;
    assert_eq!(
        r.corners.len(),
        1,
        "zero tolerances: the nominal build only"
    );
    let tuned = r.tuned_residual_nm.expect("the nominal build tunes");
    assert!(
        (tuned - nominal).abs() <= 1e-12 * nominal,
        "{tuned} vs {nominal}"
    );
    // With the rope free and no tolerance, tuning can only help, by at most what a 1 mm step
    // of e and 1 mm of l_s can change.
    let t = adjuster(&study, study.adjustment);
    let r = robustness(&t, &m, &Tolerances::zero());
    assert!(r.tuned_residual_nm.expect("it tunes") <= nominal + 1e-12);
}

#[test]
fn a_build_at_its_usable_extension_is_not_robust_for_a_soft_spring_with_rope_only() {
    let study = Study::cambera2018();
    let grid = study.poses.grid();
    let base = design(part().rating);
    // The part with its listed maximum extension set so that the balanced design's longest
    // extension is 99.8 % of it (load limit out of the way).
    let x_max = |m: &Mechanism| {
        let a = assess(&study.platform, &grid, m.spring(), Objective::Max).unwrap();
        m.extension(a.rope_range_m.1)
    };
    let with_room = |share: f64| {
        let mut r = base.rating;
        r.max_load = 1e4;
        r.max_extension = x_max(&base) / share;
        Mechanism { rating: r, ..base }
    };
    let tight = with_room(0.998);
    let a = assess(&study.platform, &grid, tight.spring(), Objective::Max).unwrap();
    let u = tight.usage(a.rope_range_m.0, a.rope_range_m.1, &study.rod);
    assert!((u.extension_used_percent - 99.8).abs() < 0.01, "{u:?}");
    let soft = Tolerances {
        rate_percent: 10.0,
        ..Tolerances::zero()
    };
    let rope_only = Adjustment {
        guide_range_m: 0.0,
        ..study.adjustment
    };
    let r = robustness(&adjuster(&study, rope_only), &tight, &soft);
    let minus = r
        .corners
        .iter()
        .find(|c| c.deviation.rate < 0.0)
        .expect("the −10 % corner");
    assert!(!r.robust, "a −10 % spring at 99.8 % cannot be tuned");
    assert!(
        minus.setting.is_none() || !minus.within_ratings,
        "{minus:?}"
    );
    // The softer spring needs more pre-extension: the rope is shortened (negative change).
    // The same design with room (70 % of the extension used) tunes at both corners.
    let roomy = with_room(0.7);
    let r = robustness(&adjuster(&study, rope_only), &roomy, &soft);
    assert!(r.robust, "{:?}", r.corners);
    let minus = r.corners.iter().find(|c| c.deviation.rate < 0.0).unwrap();
    assert!(minus.setting.unwrap().rope < 0, "{minus:?}");
}

/// Static torques of `arm_spring` at `poses` (deg) for 2.13 kg, from the flexible statics.
fn torques(study: &Study, m: &Mechanism, poses: &[f64]) -> Vec<f64> {
    poses
        .iter()
        .map(|d| {
            Arm::new(
                &study.platform.link,
                study.platform.gravity,
                2.13,
                m.spring(),
            )
            .solve_static(d.to_radians(), None)
            .unwrap()
            .gamma_coup
        })
        .collect()
}

#[test]
fn tune_measured_round_trip_recovers_the_as_built_arm() {
    let study = Study::cambera2018();
    let m = design(part().rating);
    // As built: rate +8 %, initial tension −10 %, the rope 3 mm too long.
    let dev = Deviation {
        rate: 0.08,
        initial_tension: -0.10,
        ..Deviation::default()
    };
    let truth = built(&m, &dev, 0.003, 0.0);
    let poses = [120.0, 180.0, 240.0];
    let data = TorqueMeasurements {
        path: "synthetic.csv".into(),
        theta_m: poses.iter().map(|d: &f64| d.to_radians()).collect(),
        payload_kg: vec![2.13; 3],
        coupling_torque_nm: torques(&study, &truth, &poses),
    };
    let fit = fit_as_built(&study.platform, &m, &data).unwrap();
    let k = truth.stiffness();
    assert!(
        (fit.stiffness / k - 1.0).abs() < 0.01,
        "K {} vs {k}",
        fit.stiffness
    );
    assert!(
        (fit.pre_extension - truth.pre_extension).abs() < 0.5e-3,
        "e {} vs {}",
        fit.pre_extension,
        truth.pre_extension
    );
    // The setting chosen for the estimate, applied to the true arm, against the best one for it.
    let t = adjuster(&study, study.adjustment);
    let chosen = t.adjust(&as_built(&m, &fit), &Deviation::default());
    let (rope, guide) = study.adjustment.lengths(chosen.setting.unwrap());
    let on_truth = built(&truth, &Deviation::default(), rope, guide);
    let ev = Evaluator::new(&study.platform, study.poses.grid(), Objective::Max);
    let achieved = ev.score(on_truth.spring()).unwrap().value;
    let best = t.adjust(&truth, &Deviation::default()).objective_nm;
    assert!(achieved <= 1.1 * best, "{achieved} vs best {best}");

    // With noise (σ = 0.03 N·m, six poses), the estimates fall within 3 standard errors.
    let poses = [100.0, 130.0, 160.0, 200.0, 230.0, 260.0];
    let mut rng = Lcg(7);
    let noisy: Vec<f64> = torques(&study, &truth, &poses)
        .iter()
        .map(|g| g + 0.03 * rng.normal())
        .collect();
    let data = TorqueMeasurements {
        path: "noisy.csv".into(),
        theta_m: poses.iter().map(|d: &f64| d.to_radians()).collect(),
        payload_kg: vec![2.13; 6],
        coupling_torque_nm: noisy,
    };
    let fit = fit_as_built(&study.platform, &m, &data).unwrap();
    assert!(fit.stiffness_std > 0.0 && fit.pre_extension_std > 0.0);
    assert!(
        (fit.stiffness - k).abs() <= 3.0 * fit.stiffness_std,
        "{fit:?} vs K {k}"
    );
    assert!(
        (fit.pre_extension - truth.pre_extension).abs() <= 3.0 * fit.pre_extension_std,
        "{fit:?} vs e {}",
        truth.pre_extension
    );
}

/// A small deterministic generator with a Box–Muller normal.
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[test]
fn build_sheet_rope_length_follows_the_rope_path() {
    let study = Study::cambera2018();
    let p = part();
    let m = design(p.rating);
    let r = robustness(&adjuster(&study, study.adjustment), &m, &study.tolerances);
    let sheet = build_sheet(&study.sheet_inputs(), &p, &m, 0.1, Some(&r));
    // Independently: hold the link at 180°, put B where the deflected link puts it, hang the
    // spring from the support, and walk the rope from its hook down to the guide and on to B.
    let arm = Arm::new(
        &study.platform.link,
        study.platform.gravity,
        2.13,
        m.spring(),
    );
    let theta_a = arm
        .solve_static(std::f64::consts::PI, None)
        .unwrap()
        .theta_a;
    let b = (m.l1 * theta_a.cos(), m.l1 * theta_a.sin());
    let ab = (b.0 - 0.0).hypot(b.1 - m.l_s);
    let spring_length = p.rating.free_length + ab + m.rope_offset();
    let support = sheet.support_height_m.expect("the rope kind has a rod");
    let hook = support - study.rod.hardware_allowance - spring_length;
    let rope = (hook - m.l_s) + ab;
    let rope_length = sheet.rope_length_m.expect("the rope kind has a rope");
    assert!((rope_length - rope).abs() < 1e-9, "{rope_length} vs {rope}");
    assert!(hook > m.l_s, "the hook hangs above the guide");
    assert!((sheet.spring_length_at_assembly_m() - spring_length).abs() < 1e-9);
    let md = gravcomp::report::build_sheet::markdown(&sheet);
    let line = format!("Rope length: {:.0} mm", rope * 1e3);
    assert!(md.contains(&line), "{md}");
}

#[test]
fn shipped_design_retunes_every_payload_and_rank_1_within_0_15_nm() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let design = repo_file("designs/cambera2018.toml");
    let d = design.to_str().unwrap();
    let o = out.to_str().unwrap();
    let ranked = sweep_ranked(&design, &out, &["--no-plots", "--format", "json"]);
    assert_eq!(ranked["rank_by"], "tuned");
    let first = &ranked["designs"][0];
    for k in ["tuned_residual_nm", "yield_percent"] {
        assert!(first[k].is_f64(), "{k}");
    }
    assert_eq!(first["robust"], true);
    assert!(first["worst_corner"]["rope_change_mm"].is_f64());
    assert!(first["tuned_residual_nm"].as_f64().unwrap() <= 0.15);
    // Designs passing every check (robust included) first; those by tuned residual.
    let designs = ranked["designs"].as_array().unwrap();
    let passes: Vec<bool> = designs
        .iter()
        .map(|d| d["passes_limits"].as_bool().unwrap())
        .collect();
    assert!(passes.windows(2).all(|w| w[0] || !w[1]), "{passes:?}");
    for w in designs.windows(2) {
        if w[0]["passes_limits"] == true && w[1]["passes_limits"] == true {
            assert_eq!(w[0]["robust"], true);
            let (a, b) = (
                w[0]["tuned_residual_nm"].as_f64().unwrap(),
                w[1]["tuned_residual_nm"].as_f64().unwrap(),
            );
            assert!(a <= b, "{a} before {b}");
        }
    }
    let sheet = std::fs::read_to_string(out.join("build_sheet.md")).unwrap();
    assert!(sheet.contains("Rope length: "), "{sheet}");
    // The guide and the rod stand beside the link's plane (MODEL.md (M6)): no swept sector.
    assert!(sheet.contains("beside the link's plane"), "{sheet}");
    let Run {
        code,
        stdout: json,
        stderr: err,
    } = run([
        "tune",
        d,
        "--rank",
        "1",
        "--ranked",
        out.join("ranked.json").to_str().unwrap(),
        "--out",
        o,
        "--no-plots",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let t: serde_json::Value = serde_json::from_str(&json).unwrap();
    let retune = t["payload_retune"].as_array().unwrap();
    assert_eq!(retune.len(), 3);
    for p in retune {
        assert!(p["within_ratings"].as_bool().unwrap(), "{p}");
        assert!(p["worst_residual_nm"].as_f64().unwrap() <= 0.15, "{p}");
    }
    assert_eq!(t["tolerance_corners"].as_array().unwrap().len(), 32);
    // The tune report agrees with the sweep's tuned residual (same tuning, same corners).
    // (ranked.json rounds the geometry to 9 digits: about 1e-9 m, 1e-6 of the residual.)
    let a = t["tuned_residual_nm"].as_f64().unwrap();
    let b = first["tuned_residual_nm"].as_f64().unwrap();
    assert!((a - b).abs() <= 1e-5 * b, "{a} vs {b}");
}

/// Write `text` to a file in `dir`.
fn file(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn bad_tolerances_adjustments_and_measurements_are_refused_by_key() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(repo_file("designs/cambera2018.toml")).unwrap();
    let base = base.replace(
        "catalog = \"../catalogs/real_extension_springs.toml\"",
        &format!(
            "catalog = \"{}\"",
            repo_file("catalogs/real_extension_springs.toml").display()
        ),
    );
    let cases = [
        (
            "rate_percent = 10.0",
            "rate_percent = -1.0",
            "tolerances.rate_percent",
        ),
        (
            "initial_tension_percent = 15.0",
            "initial_tension_percent = 100.0",
            "tolerances.initial_tension_percent",
        ),
        (
            "rope_range_m = 0.05",
            "rope_range_m = -0.05",
            "adjustment.rope_range_m",
        ),
        (
            "guide_step_m = 0.001",
            "guide_step_m = 0.05",
            "adjustment.guide_step_m",
        ),
    ];
    for (from, to, key) in cases {
        let d = file(dir.path(), "bad.toml", &base.replace(from, to));
        let Run {
            code, stderr: err, ..
        } = run(["evaluate", &d, "--no-plots"]);
        assert_eq!(code, 2, "{to}: {err}");
        assert!(err.contains(key), "{to}: {err}");
    }
    // A compensator that is a catalog part, to tune.
    let with_part = base.replace(
        "stiffness_total_n_per_m = 597.8",
        "part_number = \"9654K497\"\nvendor = \"McMaster-Carr\"\nsprings_per_side = 2",
    );
    let with_part = with_part
        .replace("\nl1_m = 0.250", "\nl1_m = 0.40")
        .replace("l_s_m = 0.297", "l_s_m = 0.10")
        .replace("pre_extension_m = 0.0", "pre_extension_m = 0.042");
    let d = file(dir.path(), "part.toml", &with_part);
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    let Run {
        code, stderr: err, ..
    } = run(["tune", &d, "--out", o, "--no-plots"]);
    assert_eq!(code, 0, "{err}");
    let measured = [
        (
            "theta_m_deg,payload_kg\n120,2.13\n180,2.13\n",
            "coupling_torque_nm",
        ),
        (
            "theta_m_deg,payload_kg,coupling_torque_nm\n60,2.13,1.0\n180,2.13,0.5\n",
            "theta_m_deg",
        ),
        (
            "theta_m_deg,payload_kg,coupling_torque_nm\n120,3.00,1.0\n180,3.00,0.5\n",
            "payload_kg",
        ),
        (
            "theta_m_deg,payload_kg,coupling_torque_nm\n180,2.13,0.5\n",
            "coupling_torque_nm",
        ),
        (
            "theta_m_deg,payload_kg,coupling_torque_nm\n175,2.13,0.5\n185,2.13,0.4\n",
            "coupling_torque_nm",
        ),
    ];
    for (text, key) in measured {
        let m = file(dir.path(), "m.csv", text);
        let Run {
            code, stderr: err, ..
        } = run(["tune", &d, "--measured", &m, "--out", o, "--no-plots"]);
        assert_eq!(code, 2, "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
    }
    // A ranked.json of another design is refused, by tune and by simulate.
    let other = dir.path().join("other.json");
    std::fs::write(
        &other,
        r#"{"design":"another","catalog":"c.toml","objective":"max","pose_range_deg":[90,270],"pose_step_deg":1,"candidates":0,"feasible":0,"designs":[],"pruned":{"slack":0,"over_extension":0,"over_load":0,"rod_height":0,"no_convergence":0}}"#,
    )
    .unwrap();
    for cmd in ["tune", "simulate"] {
        let Run {
            code, stderr: err, ..
        } = run([
            cmd,
            &d,
            "--rank",
            "1",
            "--ranked",
            other.to_str().unwrap(),
            "--out",
            o,
            "--no-plots",
        ]);
        assert_eq!(code, 2, "{cmd}: {err}");
        assert!(err.contains("another"), "{cmd}: {err}");
    }
}

#[test]
fn spring_tests_give_each_springs_rate_and_tension_and_bad_tests_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(repo_file("designs/cambera2018.toml")).unwrap();
    let base = base
        .replace(
            "catalog = \"../catalogs/real_extension_springs.toml\"",
            &format!(
                "catalog = \"{}\"",
                repo_file("catalogs/real_extension_springs.toml").display()
            ),
        )
        .replace(
            "stiffness_total_n_per_m = 597.8",
            "part_number = \"9654K497\"\nvendor = \"McMaster-Carr\"\nsprings_per_side = 2",
        )
        .replace("\nl1_m = 0.250", "\nl1_m = 0.40")
        .replace("l_s_m = 0.297", "l_s_m = 0.10")
        .replace("pre_extension_m = 0.0", "pre_extension_m = 0.042");
    let d = file(dir.path(), "part.toml", &base);
    let o = dir.path().join("o");
    let o = o.to_str().unwrap();
    // Four springs 6 % stiffer with 10 % more initial tension than listed, tested at two lengths.
    let r = part().rating;
    let (k, fi) = (1.06 * r.rate, 1.10 * r.initial_tension);
    let mut csv = String::from("spring,length_m,force_n\n");
    for s in ["a", "b", "c", "d"] {
        for l in [r.free_length + 0.2, r.free_length + 0.5] {
            csv += &format!("{s},{l},{}\n", fi + k * (l - r.free_length));
        }
    }
    let t = file(dir.path(), "t.csv", &csv);
    let Run {
        code,
        stdout: json,
        stderr: err,
    } = run([
        "tune",
        &d,
        "--spring-test",
        &t,
        "--out",
        o,
        "--no-plots",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let springs = v["spring_test"]["springs"].as_array().unwrap();
    assert_eq!(springs.len(), 4);
    for s in springs {
        assert!(
            (s["rate_n_per_m"].as_f64().unwrap() / k - 1.0).abs() < 1e-6,
            "{s}"
        );
        assert!(
            (s["initial_tension_n"].as_f64().unwrap() / fi - 1.0).abs() < 1e-6,
            "{s}"
        );
    }
    // The tuning for them is the tuning of that realisation, done directly.
    let study = Study::cambera2018();
    let m = design(r);
    let direct = adjuster(&study, study.adjustment).adjust(
        &m,
        &Deviation {
            rate: 0.06,
            initial_tension: 0.10,
            ..Deviation::default()
        },
    );
    let (rope, _) = study.adjustment.lengths(direct.setting.unwrap());
    let got = v["spring_test"]["rope_change_mm"].as_f64().unwrap();
    assert!(
        (got - rope * 1e3).abs() < 0.5,
        "{got} mm vs {} mm",
        rope * 1e3
    );
    for (text, key) in [
        ("spring,length_m\na,0.5\n", "force_n"),
        (
            "spring,length_m,force_n\na,0.5,30\nb,0.5,30\nc,0.5,30\nd,0.5,30\n",
            "force_n",
        ),
        ("spring,length_m,force_n\na,0.5,30\na,0.6,40\n", "spring"),
        ("spring,length_m,force_n\na,500,30\n", "length_m"),
    ] {
        let t = file(dir.path(), "bad.csv", text);
        let Run {
            code, stderr: err, ..
        } = run(["tune", &d, "--spring-test", &t, "--out", o, "--no-plots"]);
        assert_eq!(code, 2, "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
    }
}

#[test]
fn torques_given_with_the_sign_reversed_are_told_apart() {
    use gravcomp::study::{run_tune, FixedCompensator, TuneRequest};
    let study = Study::cambera2018();
    let m = design(part().rating);
    // As built: rate +8 %, the rope 3 mm too long; six rest poses, noise-free.
    let dev = Deviation {
        rate: 0.08,
        ..Deviation::default()
    };
    let truth = built(&m, &dev, 0.003, 0.0);
    let poses = [100.0, 130.0, 160.0, 200.0, 230.0, 260.0];
    let measured = |sign: f64| TorqueMeasurements {
        path: "rest.csv".into(),
        theta_m: poses.iter().map(|d: &f64| d.to_radians()).collect(),
        payload_kg: vec![2.13; 6],
        coupling_torque_nm: torques(&study, &truth, &poses)
            .iter()
            .map(|t| sign * t)
            .collect(),
    };
    let tune = |sign: f64| {
        let request = TuneRequest {
            compensator: FixedCompensator {
                compensator: gravcomp::mechanism::Compensator::Real(m),
                label: "9654K497".into(),
            },
            measured: Some(measured(sign)),
            spring_test: None,
        };
        run_tune(&study, &request).unwrap()
    };
    // As given: the as-built arm's own torques fit exactly; flipped they fit worse: no warning.
    let r = tune(1.0);
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    // Reversed: the flipped data fit exactly (RMS ~0 against the reversed data's), warned.
    let r = tune(-1.0);
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    let w = &r.warnings[0];
    assert_eq!(w.key, "coupling_torque_nm");
    assert!(w.message.contains("sign reversed"), "{}", w.message);
    assert!(w.message.contains("towards larger θm"), "{}", w.message);
}

/// The tuned ranking's pruning of the pool (search::robustness_unless): the corners tuned worst
/// first give the same robustness as tuned in order, and the tuning stops exactly when the
/// design's key ranks after the cut.
#[test]
fn corners_tuned_against_a_cut_stop_only_past_it() {
    let study = Study::cambera2018();
    let m = design(part().rating);
    let a = adjuster(&study, study.adjustment);
    let whole = robustness(&a, &m, &study.tolerances);
    let key = (!whole.robust, whole.untunable_corners, {
        whole.tuned_residual_tunable_nm.expect("a tunable corner")
    });
    let unless = |cut| robustness_unless(&a, &m, true, &study.tolerances, cut);
    // The same corners, settings and figures (the yield, NaN until estimated, compared as text).
    let same = |r: Option<gravcomp::build::Robustness>| {
        r.is_some_and(|r| format!("{r:?}") == format!("{whole:?}"))
    };
    assert!(same(unless(None)));
    // At the cut itself or above it: kept, with every corner as tuned in order.
    assert!(same(unless(Some(key))));
    assert!(same(unless(Some((key.0, key.1, key.2 * (1.0 + 1e-9))))));
    // Below it by a hair, or with fewer untunable corners or robust: dropped.
    assert!(unless(Some((key.0, key.1, key.2 * (1.0 - 1e-9)))).is_none());
    if key.1 > 0 {
        assert!(unless(Some((key.0, key.1 - 1, f64::INFINITY))).is_none());
    }
    if key.0 {
        assert!(unless(Some((false, usize::MAX, f64::INFINITY))).is_none());
    }
    assert!(tuned_key_cmp((false, 0, 1.0), (false, 0, 2.0)).is_lt());
    assert!(tuned_key_cmp((false, 1, 1.0), (false, 0, 2.0)).is_gt());
    assert!(tuned_key_cmp((true, 0, 1.0), (false, 9, 2.0)).is_gt());
}
