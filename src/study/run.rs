//! The entry points: each runs the physical checks on its study ([`super::checks`]), then
//! computes and returns a report that `report` renders, the checks' warnings in it.
use crate::assembly::{build_sheet, AsBuilt, BuildSheet, SideSetting};
use crate::build::{
    as_built, fit_as_built, fit_springs, tested_deviation, AsBuiltFit, SpringFit,
    TorqueMeasurements,
};
use crate::build::{AdjustedBuild, Deviation, Robustness};
use crate::dynamics::validate::{
    validate, validate_static, Measured, StaticMeasured, StaticValidation, Validation,
};
use crate::dynamics::{run_move, DynamicSetup, MoveRun};
use crate::error::{Error, InputError, Warning};
use crate::evaluate::Evaluation;
use crate::mechanism::{Compensator, Mechanism};
use crate::model::Arm;
use crate::platform::Payload;
use crate::ranking::{check, check_and_rank, CheckedDesign, DynamicSummary, RankingSetup};
use crate::search::adjuster::robustness;
use crate::search::Assessment;
use crate::search::{sweep, Hooks, SearchProblem, SweepResult};

use super::checks::{self, review};
use super::sides::PerSideTuning;
use super::{SimulationRequest, Study, TuneRequest};

/// The statics of the study's compensator for every payload, and its spring ratings and the
/// rod checked over every payload and pose (deflection included).
///
/// ```
/// use gravcomp::model::Spring;
/// use gravcomp::study::{run_evaluate, FixedCompensator, Study};
///
/// // The paper's arm and spring (MODEL.md, Table 1): 99 % of the tuned payload's torque at
/// // 180° is removed (the paper measured 98.4 %).
/// let mut study = Study::cambera2018();
/// study.compensator = Some(FixedCompensator::ideal(Spring {
///     stiffness: 597.8,
///     l1: 0.25,
///     l_s: 0.297,
///     anchor_x: 0.0,
///     second: None,
///     pre_extension: 0.0,
/// }));
/// let evaluation = run_evaluate(&study).unwrap();
/// let tuned = evaluation.payloads.iter().find(|p| p.tuned).unwrap();
/// assert!((tuned.at_180deg.reduction_percent - 99.0).abs() < 0.1);
/// assert!(evaluation.warnings.is_empty());
/// ```
pub fn run_evaluate(study: &Study) -> Result<Evaluation, Error> {
    let warnings = study.review()?;
    let fixed = study.fixed_compensator()?;
    let mut eval = study.evaluate_spring(fixed.compensator.spring())?;
    eval.check_ratings(&fixed.compensator, &fixed.label, &study.rod);
    eval.warnings = warnings.iter().map(|w| w.to_string()).collect();
    eval.kind = study.bounds.kind;
    Ok(eval)
}

/// How many ranked designs the sweep's residual plot shows.
pub const PLOTTED_DESIGNS: usize = 5;

/// Everything a sweep found and checked, ready to render.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The search's result (its designs in the search's order).
    pub result: SweepResult,
    /// The designs after the dynamic and tolerance checks, in their final order.
    pub checked: Vec<CheckedDesign>,
    /// The dynamic check of the ideal reference.
    pub ideal_dynamics: Option<DynamicSummary>,
    /// The statics of the design file's compensator (for the residual plot).
    pub fixed: Option<Evaluation>,
    /// The statics of the best [`PLOTTED_DESIGNS`] designs: (rank from 1, statics), in rank
    /// order.
    pub best: Vec<(usize, Evaluation)>,
    /// The #1 design's simulation (tuned payload, first move).
    pub rank1_run: Option<MoveRun>,
    /// The #1 design's build sheet.
    pub sheet: Option<BuildSheet>,
    /// The #1 design's tuned envelope for the tuned payload: (θm deg, lowest, highest Γcoup over
    /// the tuned tolerance corners, N·m).
    pub rank1_band: Option<Vec<(f64, f64, f64)>>,
    /// The #1 design re-tuned for each payload that is not the tuned one, alone (its
    /// `payload_retune` setting): (payload kg, the setting's rope and guide change (m), its
    /// (θm deg, Γcoup N·m) curve for that payload).
    pub rank1_retuned: Vec<Retuned>,
    /// The physical checks' warnings on the study.
    pub warnings: Vec<Warning>,
    /// What the sweep left out (a curve, a simulation, the build sheet), and why.
    pub skipped: Vec<Skipped>,
}

/// A design re-tuned for one payload alone, and that payload's curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Retuned {
    /// The payload (kg).
    pub mass_kg: f64,
    /// Rope and guide change of the setting (m).
    pub change_m: (f64, f64),
    /// (θm deg, Γcoup N·m).
    pub curve: Vec<(f64, f64)>,
}

/// Work a run left out, and why: reported in the summary and the report, never dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// What (`rank 2's residual curve`).
    pub what: String,
    /// Why (the error it met).
    pub why: String,
}

impl std::fmt::Display for Skipped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({})", self.what, self.why)
    }
}

/// The search over the study's catalog, the dynamic and tolerance checks of its best designs
/// and the curves the report draws. [`Error::Interrupted`] if the hooks said stop.
///
/// ```
/// use gravcomp::catalog::{Catalog, SpringPart};
/// use gravcomp::mechanism::SpringRating;
/// use gravcomp::search::Hooks;
/// use gravcomp::search::RankBy;
/// use gravcomp::study::{run_sweep, Study};
///
/// // A two-part catalog on the paper's arm: one spring that can balance it, one far too weak.
/// let part = |number: &str, rate: f64| SpringPart {
///     vendor: "Example".into(),
///     part_number: number.into(),
///     rating: SpringRating {
///         rate,
///         initial_tension: 5.0,
///         free_length: 0.2,
///         max_extension: 0.4,
///         max_load: 5.0 + rate * 0.4,
///     },
///     outer_diameter: None,
///     wire_diameter: None,
///     material: None,
///     source: None,
///     consistency_note: None,
///     hook_r1: None,
///     hook_r2: None,
///     body: None, // no wire data: no stress check
///     price: None,
///     line: 0,
/// };
/// let mut study = Study::cambera2018();
/// study.catalog = Catalog::from_parts(vec![part("STRONG", 300.0), part("WEAK", 1.0)]);
/// study.moves.clear(); // statics only, to keep the example quick
/// study.search.rank_by = RankBy::Nominal;
/// let report = run_sweep(&study, &Hooks::none()).unwrap();
/// assert_eq!(report.result.candidates, 6); // 2 parts × 1–3 springs per side
/// let best = &report.checked[0].design;
/// assert_eq!(best.part_number, "STRONG");
/// assert!(best.assessment.worst_residual_nm < 1.0);
/// ```
pub fn run_sweep(study: &Study, hooks: &Hooks) -> Result<SweepReport, Error> {
    let warnings = study.review_search()?;
    let grid = study.poses.grid();
    let problem = study.search_problem();
    let result = sweep(&problem, &study.catalog, hooks)
        .map_err(|_| Error::Interrupted("sweep stopped by the user".into()))?;
    let dynamics = study.dynamic_setup();
    let setup = RankingSetup {
        dynamics,
        moves: &study.moves,
        poses: grid,
        objective: study.search.objective,
        tolerances: study.tolerances,
        materials: &study.materials,
        strength: study.strength,
    };
    // The ideal reference's dynamic check does not depend on the ranking: both at once.
    let (checked, ideal_dynamics) = rayon::join(
        || check_and_rank(&setup, result.designs.clone()),
        || {
            result
                .ideal
                .as_ref()
                .and_then(|i| check(&dynamics, &study.moves, &Compensator::Ideal(i.spring)))
        },
    );
    // What is drawn and built of the best designs: independent pieces, on both cores. Each
    // returns what it left out; the list keeps this order whatever finished first.
    let ((curves, run), (sheet, (retuned, band))) = rayon::join(
        || {
            rayon::join(
                || residual_curves(study, &checked),
                || rank1_simulation(study, &dynamics, &checked),
            )
        },
        || {
            rayon::join(
                || rank1_sheet(study, &checked),
                || {
                    rayon::join(
                        || rank1_retuned(study, &problem, &checked),
                        || rank1_band(study, &checked),
                    )
                },
            )
        },
    );
    let mut skipped = Vec::new();
    let ((fixed, best), rank1_run, sheet, rank1_retuned, rank1_band) = (
        collect_piece(curves, &mut skipped),
        collect_piece(run, &mut skipped),
        collect_piece(sheet, &mut skipped),
        collect_piece(retuned, &mut skipped),
        collect_piece(band, &mut skipped),
    );
    Ok(SweepReport {
        result,
        checked,
        ideal_dynamics,
        fixed,
        best,
        rank1_run,
        sheet,
        rank1_band,
        rank1_retuned,
        warnings,
        skipped,
    })
}

/// A piece of a sweep's report and what it left out, and why.
type Piece<T> = (T, Vec<Skipped>);

/// Move a piece's left-out list onto `skipped`; its value.
fn collect_piece<T>((value, left_out): Piece<T>, skipped: &mut Vec<Skipped>) -> T {
    skipped.extend(left_out);
    value
}

fn skipped(what: String, why: String) -> Skipped {
    Skipped { what, why }
}

/// The design file's compensator's residual curves, and the best designs' by rank.
type Curves = (Option<Evaluation>, Vec<(usize, Evaluation)>);

/// The residual curves of the design file's compensator and of the best
/// [`PLOTTED_DESIGNS`] ranked designs (by rank).
fn residual_curves(study: &Study, checked: &[CheckedDesign]) -> Piece<Curves> {
    let mut left_out = Vec::new();
    let fixed = match &study.compensator {
        None => None,
        Some(c) => match study.evaluate_spring(c.compensator.spring()) {
            Ok(e) => Some(e),
            Err(e) => {
                left_out.push(skipped(
                    "the design file's compensator's residual curve".into(),
                    e.to_string(),
                ));
                None
            }
        },
    };
    let mut best = Vec::new();
    for (i, c) in checked.iter().take(PLOTTED_DESIGNS).enumerate() {
        match study.evaluate_spring(c.design.mechanism.spring()) {
            Ok(e) => best.push((i + 1, e)),
            Err(e) => left_out.push(skipped(
                format!("rank {}'s residual curve", i + 1),
                e.to_string(),
            )),
        }
    }
    ((fixed, best), left_out)
}

/// Rank 1's first move with the tuned payload, kept whole for its plot.
fn rank1_simulation(
    study: &Study,
    dynamics: &DynamicSetup,
    checked: &[CheckedDesign],
) -> Piece<Option<MoveRun>> {
    let (Some(best), Some(mv)) = (checked.first(), study.moves.first()) else {
        return (None, Vec::new());
    };
    let mechanism = Compensator::Real(best.design.mechanism);
    match run_move(dynamics, &mechanism, study.platform.tuned_payload(), mv) {
        Ok(run) => (Some(run), Vec::new()),
        Err(e) => (
            None,
            vec![skipped("rank 1's simulation".into(), e.to_string())],
        ),
    }
}

/// Rank 1's build sheet.
fn rank1_sheet(study: &Study, checked: &[CheckedDesign]) -> Piece<Option<BuildSheet>> {
    let Some(c) = checked.first() else {
        return (None, Vec::new());
    };
    let d = &c.design;
    let Some(part) = study.catalog.find(Some(&d.vendor), &d.part_number) else {
        return (
            None,
            vec![skipped(
                "rank 1's build sheet".into(),
                format!("{} is not in the catalog", d.part_number),
            )],
        );
    };
    let sheet = build_sheet(
        &study.sheet_inputs(),
        part,
        &d.mechanism,
        d.assessment.worst_residual_nm,
        d.robustness.as_ref(),
    );
    (Some(sheet), Vec::new())
}

/// Rank 1 re-tuned for each other payload alone, and its residual curve there.
fn rank1_retuned(
    study: &Study,
    problem: &SearchProblem,
    checked: &[CheckedDesign],
) -> Piece<Vec<Retuned>> {
    let mut left_out = Vec::new();
    let mut rank1_retuned = Vec::new();
    if let Some(c) = checked.first() {
        let m = &c.design.mechanism;
        let tuned = study.platform.tuned_payload().mass;
        for p in study.platform.payloads.iter().filter(|p| p.mass != tuned) {
            let adjuster = problem.payload_adjuster(p.mass, study.search.tuning_step_deg);
            let b = adjuster.adjust(m, &Deviation::default());
            let (Some(s), Some(built)) = (b.setting, b.mechanism) else {
                left_out.push(skipped(
                    format!("rank 1 re-tuned for {} kg", p.mass),
                    "no setting in range keeps every limit".into(),
                ));
                continue;
            };
            match study.evaluate_spring(built.spring()) {
                Ok(e) => rank1_retuned.extend(
                    e.payloads
                        .iter()
                        .filter(|q| q.mass_kg == p.mass)
                        .map(|q| Retuned {
                            mass_kg: p.mass,
                            change_m: study.adjustment.lengths(s),
                            curve: q
                                .curve
                                .iter()
                                .map(|c| (c.theta_m_deg, c.compensated_nm))
                                .collect(),
                        }),
                ),
                Err(e) => left_out.push(skipped(
                    format!("rank 1 re-tuned for {} kg", p.mass),
                    e.to_string(),
                )),
            }
        }
    }
    (rank1_retuned, left_out)
}

/// Rank 1's tuned band for the residual plot.
fn rank1_band(study: &Study, checked: &[CheckedDesign]) -> Piece<Option<Vec<(f64, f64, f64)>>> {
    let Some(r) = checked.first().and_then(|c| c.design.robustness.as_ref()) else {
        return (None, Vec::new());
    };
    let band = tuned_envelope(study, r);
    let left_out = if band.is_none() {
        vec![skipped(
            "rank 1's tuned band on the residual plot".into(),
            "no tolerance corner could be adjusted, or its statics failed".into(),
        )]
    } else {
        Vec::new()
    };
    (band, left_out)
}

/// The envelope of Γcoup over the tuned corners of `r` for the tuned payload, per pose;
/// `None` if no corner tunes or the statics fail.
fn tuned_envelope(study: &Study, r: &Robustness) -> Option<Vec<(f64, f64, f64)>> {
    let grid = study.poses.grid();
    let p = &study.platform;
    let mass = p.tuned_payload().mass;
    let mut band: Vec<(f64, f64, f64)> = grid
        .iter()
        .map(|t| (t.to_degrees(), f64::INFINITY, f64::NEG_INFINITY))
        .collect();
    let mut any = false;
    for m in r.corners.iter().filter_map(|c| c.mechanism) {
        let arm = Arm::new(&p.link, p.gravity, mass, m.spring());
        let mut i = 0;
        arm.for_each_static(&grid, |s| {
            if let Some(b) = band.get_mut(i) {
                b.1 = b.1.min(s.gamma_coup);
                b.2 = b.2.max(s.gamma_coup);
            }
            i += 1;
        })
        .ok()?;
        any = true;
    }
    any.then_some(band)
}

/// A simulated move and the checks' warnings.
#[derive(Debug, Clone)]
pub struct SimulationReport {
    /// The move, simulated and checked.
    pub run: MoveRun,
    /// The physical checks' warnings on the study and the request.
    pub warnings: Vec<Warning>,
}

/// One move of the study, simulated and checked; the request's payload is checked like a
/// payload of the design file.
///
/// ```
/// use gravcomp::model::Spring;
/// use gravcomp::study::{run_simulate, FixedCompensator, SimulationRequest, Study};
///
/// // The paper's move (180° → 135° in 2 s, 3 s hold) with its spring and the tuned payload.
/// let study = Study::cambera2018();
/// let request = SimulationRequest {
///     compensator: FixedCompensator::ideal(Spring {
///         stiffness: 597.8,
///         l1: 0.25,
///         l_s: 0.297,
///         anchor_x: 0.0,
///         second: None,
///         pre_extension: 0.0,
///     }),
///     payload: *study.platform.tuned_payload(),
///     move_index: 0,
/// };
/// let report = run_simulate(&study, &request).unwrap();
/// let check = &report.run.check;
/// // Within the motor's 157 N·m peak rating; the tip still vibrates in the hold (no damping).
/// assert!(check.peak_motor_torque_nm < study.platform.motor.peak_torque);
/// assert!(check.tip_vibration_pp_mm > 0.0);
/// ```
pub fn run_simulate(study: &Study, request: &SimulationRequest) -> Result<SimulationReport, Error> {
    let mut findings = checks::check(study);
    findings.extend(checks::check_simulation(study, request));
    let warnings = review(study, findings)?;
    let mv = study.moves.get(request.move_index).ok_or_else(|| {
        study.input_error(
            "move",
            format!("there is no move {} to simulate", request.move_index),
        )
    })?;
    let run = run_move(
        &study.dynamic_setup(),
        &request.compensator.compensator,
        &request.payload,
        mv,
    )
    .map_err(|e| Error::internal_from("the simulation failed", e))?;
    Ok(SimulationReport { run, warnings })
}

/// Measured θm outside the design's pose range is refused: the model is only checked there
/// (0.5° of slack for noise).
fn check_pose_range(study: &Study, path: &std::path::Path, theta_m: &[f64]) -> Result<(), Error> {
    let (lo, hi) = (study.poses.from_deg - 0.5, study.poses.to_deg + 0.5);
    if let Some((i, th)) = theta_m
        .iter()
        .map(|t| t.to_degrees())
        .enumerate()
        .find(|(_, th)| !(lo..=hi).contains(th))
    {
        return Err(InputError::new(
            path,
            "theta_m_deg",
            format!(
                "data row {}: θm = {th:.2}° is outside the design's pose range {}°–{}° \
                 (poses in the design file)",
                i + 1,
                study.poses.from_deg,
                study.poses.to_deg
            ),
        )
        .into());
    }
    Ok(())
}

/// The study's compensator at rest at each measured pose (flexible statics), compared with the
/// measured torques (`validate --static`).
pub fn run_validate_static(
    study: &Study,
    measured: &StaticMeasured,
    payload: &Payload,
) -> Result<StaticValidation, Error> {
    study.review()?;
    let spring = study.fixed_compensator()?.compensator.spring();
    check_pose_range(study, &measured.path, &measured.theta_m)?;
    let platform = &study.platform;
    let arm = Arm::new(&platform.link, platform.gravity, payload.mass, spring);
    validate_static(&arm, measured).map_err(|nc| {
        study.input_error(
            "compensator",
            format!(
                "the statics of the compensator with {} kg do not converge at θm = {:.1}°: \
                 no equilibrium at that pose",
                payload.mass,
                nc.theta_m.to_degrees()
            ),
        )
    })
}

/// The study's compensator driven by a measured θm(t), compared with the measured signals.
///
/// ```
/// use gravcomp::dynamics::{Measured, Signal};
/// use gravcomp::model::Spring;
/// use gravcomp::study::{run_simulate, run_validate, FixedCompensator, SimulationRequest, Study};
///
/// // The model's own move fed back as a measurement: it fits itself.
/// let mut study = Study::cambera2018();
/// let spring = FixedCompensator::ideal(Spring {
///     stiffness: 597.8,
///     l1: 0.25,
///     l_s: 0.297,
///     anchor_x: 0.0,
///     second: None,
///     pre_extension: 0.0,
/// });
/// study.compensator = Some(spring.clone());
/// let payload = *study.platform.tuned_payload();
/// let request = SimulationRequest { compensator: spring, payload, move_index: 0 };
/// let run = run_simulate(&study, &request).unwrap().run;
/// let samples = &run.series.samples;
/// let measured = Measured {
///     path: "model.csv".into(),
///     t: samples.iter().map(|s| s.t).collect(),
///     theta_m: samples.iter().map(|s| s.motor.position).collect(),
///     signals: vec![(
///         Signal::CouplingTorque,
///         samples.iter().map(|s| s.state.gamma_coup).collect(),
///     )],
///     ignored_columns: vec![],
/// };
/// let validation = run_validate(&study, &measured, &payload).unwrap();
/// assert!(validation.signals[0].fit_percent > 99.9);
/// ```
pub fn run_validate(
    study: &Study,
    measured: &Measured,
    payload: &Payload,
) -> Result<Validation, Error> {
    study.review()?;
    let spring = study.fixed_compensator()?.compensator.spring();
    check_pose_range(study, &measured.path, &measured.theta_m)?;
    validate(&study.dynamic_setup(), spring, payload, measured)
        .map_err(|e| Error::internal_from("simulation of the measured run", e))
}

/// Everything `tune` found, ready to render.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneReport {
    /// The compensator's label.
    pub label: String,
    /// The mechanism as designed.
    pub mechanism: Mechanism,
    /// Its statics as designed.
    pub nominal: Assessment,
    /// Each payload of the design file, tuned alone: (mass (kg), tuning).
    pub payload_retune: Vec<(f64, AdjustedBuild)>,
    /// The tolerance corners tuned.
    pub robustness: Robustness,
    /// The certified worst tuned residual over the whole tolerance box, not only its corners
    /// (docs/MODEL.md (N9)); `None` when a corner cannot be tuned or the bound does not apply.
    pub box_bound: Option<crate::search::band_bound::BandBound>,
    /// The fit of the measured torques and the tuning of the arm as built.
    pub measured: Option<(AsBuiltFit, AdjustedBuild)>,
    /// Each tested spring's line and the tuning for the springs as tested.
    pub spring_test: Option<(Vec<SpringFit>, AdjustedBuild)>,
    /// With a `side` column: each side tuned on its own springs.
    pub per_side: Option<PerSideTuning>,
    /// The build sheet.
    pub sheet: Option<BuildSheet>,
    /// The physical checks' warnings on the study.
    pub warnings: Vec<Warning>,
}

/// Tune the requested compensator: every payload alone, every tolerance corner, and the arm as
/// measured or the springs as tested.
///
/// ```
/// use gravcomp::mechanism::{Compensator, Mechanism, MechanismKind, SpringCount, SpringRating};
/// use gravcomp::study::{run_tune, FixedCompensator, Study, TuneRequest};
///
/// // Two stock springs per side near the paper's balance (9654K497's listed rating), tuned over
/// // the tolerance box with a turnbuckle and a slotted guide.
/// let study = Study::cambera2018();
/// let rating = SpringRating {
///     rate: 252.183,
///     initial_tension: 22.2411,
///     free_length: 0.381,
///     max_extension: 1.0135,
///     max_load: 278.903,
/// };
/// let m = Mechanism {
///     kind: MechanismKind::RopeOverGuide,
///     second: None,
///     anchor_x: 0.0,
///     rating,
///     count: SpringCount { per_side: 2, sides: 2 },
///     l1: 0.40,
///     l_s: 0.10,
///     pre_extension: 0.042,
/// };
/// let request = TuneRequest {
///     compensator: FixedCompensator { compensator: Compensator::Real(m), label: "2 × 9654K497".into() },
///     measured: None,
///     spring_test: None,
/// };
/// let report = run_tune(&study, &request).unwrap();
/// assert_eq!(report.payload_retune.len(), 3);
/// assert_eq!(report.robustness.corners.len(), 32);
/// // Every corner tunes: the worst of them is a figure every build meets.
/// assert!(report.robustness.tuned_residual_nm.unwrap() < 0.5);
/// ```
pub fn run_tune(study: &Study, request: &TuneRequest) -> Result<TuneReport, Error> {
    let mut warnings = study.review()?;
    let Compensator::Real(m) = request.compensator.compensator else {
        return Err(study.input_error(
            "compensator",
            "tune adjusts catalog springs: give `compensator.part` (or --rank K of a sweep), not \
             an ideal stiffness",
        ));
    };
    let problem = study.search_problem();
    let adjuster = problem.adjuster(study.search.tuning_step_deg);
    let nominal = crate::search::assess(
        &study.platform,
        &study.poses.grid(),
        m.spring(),
        study.search.objective,
    )
    .map_err(|nc| {
        study.input_error(
            "compensator",
            format!(
                "the statics of the compensator fail at θm = {:.1}°",
                nc.theta_m.to_degrees()
            ),
        )
    })?;
    let zero = Deviation::default();
    let payload_retune = study
        .platform
        .payloads
        .iter()
        .map(|p| {
            let t = problem.payload_adjuster(p.mass, study.search.tuning_step_deg);
            (p.mass, t.adjust(&m, &zero))
        })
        .collect();
    let robustness = robustness(&adjuster, &m, &study.tolerances);
    let box_bound = robustness.tuned_residual_nm.and_then(|_| {
        crate::search::band_bound::band_bound(&adjuster, &m, &study.tolerances, Default::default())
    });
    let measured = match &request.measured {
        None => None,
        Some(data) => {
            check_measured(study, data)?;
            // The torque's sign is easy to get wrong: the data are fitted with it flipped too.
            let fit = fit_as_built(&study.platform, &m, data);
            let flipped = fit_as_built(&study.platform, &m, &data.sign_flipped());
            let refused = |e: String| InputError::new(&data.path, "coupling_torque_nm", e);
            let fit = match (fit, flipped) {
                (Ok(f), Ok(g)) if g.fit_rms_nm < 0.5 * f.fit_rms_nm => {
                    warnings.push(Warning {
                        file: data.path.clone(),
                        key: "coupling_torque_nm".into(),
                        line: None,
                        message: format!(
                            "with every torque's sign flipped the data fit {:.4} N·m RMS, against \
                             {:.4} N·m as given: is the sign reversed? {SIGN}",
                            g.fit_rms_nm, f.fit_rms_nm
                        ),
                    });
                    f
                }
                (Ok(f), _) => f,
                (Err(e), Ok(g)) => {
                    return Err(refused(format!(
                        "{e}; with every torque's sign flipped they fit ({:.4} N·m RMS): is the \
                         sign reversed? {SIGN}",
                        g.fit_rms_nm
                    ))
                    .into())
                }
                (Err(e), Err(_)) => return Err(refused(e.to_string()).into()),
            };
            let built = as_built(&m, &fit);
            Some((fit, adjuster.adjust(&built, &zero)))
        }
    };
    let mut per_side = None;
    let spring_test = match &request.spring_test {
        None => None,
        Some((path, records)) => {
            if records.len() != m.count.total() {
                return Err(InputError::new(
                    path,
                    "spring",
                    format!(
                        "the file tests {} spring(s); the design has {} ({} per side × {} sides)",
                        records.len(),
                        m.count.total(),
                        m.count.per_side,
                        m.count.sides
                    ),
                )
                .into());
            }
            let fits = fit_springs(records, &m.rating)
                .map_err(|e| InputError::new(path, "force_n", e.to_string()))?;
            let d = tested_deviation(&fits, &m.rating);
            let b = adjuster.adjust(&m, &d);
            per_side = super::sides::per_side(study, &adjuster, &m, &fits, path)?;
            Some((fits, b))
        }
    };
    let sheet = study
        .catalog
        .parts
        .iter()
        .find(|p| p.rating == m.rating)
        .map(|part| {
            build_sheet(
                &study.sheet_inputs(),
                part,
                &m,
                nominal.worst_residual_nm,
                Some(&robustness),
            )
        })
        .map(|mut sheet| {
            sheet.as_built = as_built_settings(study, request, &measured, &spring_test, &per_side);
            sheet
        });
    Ok(TuneReport {
        label: request.compensator.label.clone(),
        mechanism: m,
        nominal,
        payload_retune,
        robustness,
        box_bound,
        measured,
        spring_test,
        per_side,
        sheet,
        warnings,
    })
}

/// The settings the builder makes after `--measured` (one combined correction) or
/// `--spring-test` (one per side with a `side` column, else one for both), for the build sheet.
fn as_built_settings(
    study: &Study,
    request: &TuneRequest,
    measured: &Option<(AsBuiltFit, AdjustedBuild)>,
    spring_test: &Option<(Vec<SpringFit>, AdjustedBuild)>,
    per_side: &Option<PerSideTuning>,
) -> Option<AsBuilt> {
    let a = &study.adjustment;
    let setting = |side: Option<u8>, b: &AdjustedBuild| {
        b.setting.map(|s| {
            let (rope, guide) = a.lengths(s);
            SideSetting {
                side,
                rope_change_m: rope,
                guide_change_m: guide,
            }
        })
    };
    if let (Some((_, b)), Some(data)) = (measured, &request.measured) {
        return Some(AsBuilt {
            source: format!("tune --measured {}", data.path.display()),
            settings: setting(None, b).into_iter().collect(),
            predicted_worst_residual_nm: b.setting.map(|_| b.worst_residual_nm),
            note: "one combined correction for both sides: the measured torques are the sides' \
                   sum, so they cannot tell one side from the other"
                .into(),
        });
    }
    let ((_, b), (path, _)) = (spring_test.as_ref()?, request.spring_test.as_ref()?);
    let source = format!("tune --spring-test {}", path.display());
    Some(match per_side {
        Some(ps) => AsBuilt {
            source,
            settings: ps
                .sides
                .iter()
                .filter_map(|t| setting(Some(t.side), &t.build))
                .collect(),
            predicted_worst_residual_nm: ps.worst_residual_nm,
            note: "each side set to balance its own share with its own springs; the residual \
                   is the two sides' statics summed"
                .into(),
        },
        None => AsBuilt {
            source,
            settings: setting(None, b).into_iter().collect(),
            predicted_worst_residual_nm: b.setting.map(|_| b.worst_residual_nm),
            note: "the tested springs averaged over both sides (no `side` column)".into(),
        },
    })
}

/// The sign convention of a measured coupling torque, for people.
pub const SIGN: &str = "Γcoup is the torque the motor exerts on the link, positive when it \
    turns the link towards larger θm (at θm = 180°, the link horizontal, a positive torque \
    pushes it down): holding the bare link there takes a negative one";

/// Measured rows must sit in the pose range, with a payload of the design file.
fn check_measured(study: &Study, data: &TorqueMeasurements) -> Result<(), Error> {
    check_pose_range(study, &data.path, &data.theta_m)?;
    for (i, &kg) in data.payload_kg.iter().enumerate() {
        if !study
            .platform
            .payloads
            .iter()
            .any(|p| (p.mass - kg).abs() <= 1e-6 * p.mass.max(1e-3))
        {
            let listed: Vec<String> = study
                .platform
                .payloads
                .iter()
                .map(|p| p.mass.to_string())
                .collect();
            return Err(InputError::new(
                &data.path,
                "payload_kg",
                format!(
                    "data row {}: {kg} kg is not a payload of the design file ({} kg)",
                    i + 1,
                    listed.join(", ")
                ),
            )
            .into());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::Hooks;

    #[test]
    fn every_entry_point_refuses_what_the_checks_refuse_and_reports_warnings() {
        // 30 kg sags the paper's tube by 0.48 rad: refused by evaluate, sweep and tune alike.
        let mut s = super::super::checks::tests::paper();
        s.platform.payloads[2].mass = 30.0;
        let refused = |e: Error| e.to_string().contains("payload[2].mass_kg");
        assert!(refused(run_evaluate(&s).unwrap_err()));
        assert!(refused(run_sweep(&s, &Hooks::none()).unwrap_err()));
        // EI × 2.4e4 (f1 ≈ 290 Hz): a warning in the returned report, nothing refused.
        let mut s = super::super::checks::tests::paper();
        s.platform.link.flexural_rigidity *= 2.4e4;
        let eval = run_evaluate(&s).unwrap();
        assert_eq!(eval.warnings.len(), 1);
        assert!(eval.warnings[0].contains("link.flexural_rigidity_n_m2"));
    }
}
