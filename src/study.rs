//! One run's resolved inputs, [`Study`], and the entry points that compute on it:
//! [`run_evaluate`], [`run_sweep`], [`run_simulate`], [`run_validate`]. A study is built once
//! (from a design file and the flags by `io::design`, or in code) and never re-read; the
//! entry points return report types that `report` renders and the command line writes.
//!
//! ```
//! use gravcomp::catalog::{Catalog, SpringPart};
//! use gravcomp::mechanism::{Compensator, SpringRating};
//! use gravcomp::model::Spring;
//! use gravcomp::search::Hooks;
//! use gravcomp::study::{run_evaluate, run_sweep, FixedCompensator, Study};
//!
//! // The paper's arm (MODEL.md, Table 1) and its compensator, built in code.
//! let mut study = Study::cambera2018();
//! study.compensator = Some(FixedCompensator::ideal(Spring {
//!     stiffness: 597.8,
//!     l1: 0.25,
//!     l_s: 0.297,
//!     anchor_x: 0.0,
//!     second: None,
//!     pre_extension: 0.0,
//! }));
//! let evaluation = run_evaluate(&study).unwrap();
//! let tuned = evaluation.payloads.iter().find(|p| p.tuned).unwrap();
//! assert!((tuned.at_180deg.reduction_percent - 99.0).abs() < 0.1);
//!
//! // A two-part catalog: one spring that can balance the arm, one far too weak.
//! let part = |number: &str, rate: f64| SpringPart {
//!     vendor: "Example".into(),
//!     part_number: number.into(),
//!     rating: SpringRating {
//!         rate,
//!         initial_tension: 5.0,
//!         free_length: 0.2,
//!         max_extension: 0.4,
//!         max_load: 5.0 + rate * 0.4,
//!     },
//!     outer_diameter: None,
//!     wire_diameter: None,
//!     material: None,
//!     source: None,
//!     consistency_note: None,
//!     hook_r1: None,
//!     hook_r2: None,
//!     body: None, // no wire data: no stress check
//!     price: None,
//!     line: 0,
//! };
//! study.catalog = Catalog::from_parts(vec![part("STRONG", 300.0), part("WEAK", 1.0)]);
//! study.moves.clear(); // statics only, to keep the example quick
//! let report = run_sweep(&study, &Hooks::none()).unwrap();
//! assert_eq!(report.result.candidates, 6); // 2 parts × 1–3 springs per side
//! assert!(report.checked[0].design.part_number == "STRONG");
//! assert!(report.checked[0].design.assessment.worst_residual_nm < 1.0);
//! ```

use std::path::PathBuf;

use crate::assembly::{build_sheet, BuildSheet, SheetInputs};
use crate::catalog::Catalog;
use crate::dynamics::validate::{
    validate, validate_static, Measured, StaticMeasured, StaticValidation, Validation,
};
use crate::dynamics::{run_move, DynamicSetup, Move, MoveRun, SimulationSettings};
use crate::error::{Error, InputError};
use crate::evaluate::{evaluate, EvaluateError, Evaluation};
use crate::materials::MaterialTable;
use crate::mechanism::Mechanism;
use crate::mechanism::{Compensator, RodLimits};
use crate::model::{Arm, Spring};
use crate::platform::{IdentifiedMasses, Link, Motor, Payload, Platform, PoseRange};
use crate::ranking::{check, check_and_rank, CheckedDesign, DynamicSummary, RankingSetup};
use crate::search::tuning::{robustness, Deviation, Robustness, TunedBuild};
use crate::search::tuning::{Adjustment, Tolerances};
use crate::search::Assessment;
use crate::search::{
    sweep, Cancelled, Hooks, SearchBounds, SearchConfig, SearchProblem, SweepResult,
};
use crate::spring_life::StrengthLimits;
use crate::tune::{
    as_built, fit_as_built, fit_springs, tested_deviation, AsBuiltFit, SpringFit, SpringTestRecord,
    TorqueMeasurements,
};

/// The design file's compensator, resolved: an ideal spring or catalog springs, and its label.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedCompensator {
    /// What hangs on the link.
    pub compensator: Compensator,
    /// For reports: "ideal 597.8 N/m" or "McMaster-Carr 9654K497 ×2/side ×2 sides".
    pub label: String,
}

impl FixedCompensator {
    /// An ideal spring (no initial tension, no rating).
    pub fn ideal(spring: Spring) -> FixedCompensator {
        FixedCompensator {
            compensator: Compensator::Ideal(spring),
            label: format!("ideal {} N/m", spring.stiffness),
        }
    }
}

/// Where a command writes.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// The output folder.
    pub dir: PathBuf,
    /// Draw the plots.
    pub plots: bool,
    /// Write even into a folder that holds another design file's results (`--force`).
    pub force: bool,
}

/// The resolved inputs of one run.
#[derive(Debug, Clone)]
pub struct Study {
    /// The run's name; it names the output folder.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The design file it was read from (for messages); `None` when built in code.
    pub source: Option<PathBuf>,
    /// SHA-256 of the design file's content (hex), recorded in what a run writes.
    pub source_sha256: Option<String>,
    /// Link, motor, payloads, gravity.
    pub platform: Platform,
    /// The pose range.
    pub poses: PoseRange,
    /// The compensator that `evaluate` and `simulate` check, if any.
    pub compensator: Option<FixedCompensator>,
    /// Bounds of the search.
    pub bounds: SearchBounds,
    /// The rod that carries the springs.
    pub rod: RodLimits,
    /// How the search works.
    pub search: SearchConfig,
    /// Tolerances of the springs and of assembly (`[tolerances]`).
    pub tolerances: Tolerances,
    /// What the builder can adjust after assembly (`[adjustment]`).
    pub adjustment: Adjustment,
    /// The spring catalog (empty when the command needs none).
    pub catalog: Catalog,
    /// Moves of the dynamic check.
    pub moves: Vec<Move>,
    /// Integrator settings.
    pub simulation: SimulationSettings,
    /// Where outputs go.
    pub output: OutputOptions,
    /// The spring-wire materials.
    pub materials: MaterialTable,
    /// The material of catalog records whose own is not in the table (index into it).
    pub fallback_material: Option<usize>,
    /// What the springs must withstand.
    pub strength: StrengthLimits,
    /// Values of the design file that are possible but unusual (MODEL.md is not violated, but
    /// a unit or typing slip is likely): printed on stderr, never a refusal.
    pub warnings: Vec<crate::error::Warning>,
}

impl Study {
    /// The paper's platform (MODEL.md, Table 1) with the shipped search bounds, the paper's move
    /// and no compensator or catalog: a starting point for studies built in code.
    pub fn cambera2018() -> Study {
        let payload = |mass, tuned| Payload {
            mass,
            tuned,
            weight: f64::from(u8::from(tuned)),
        };
        Study {
            name: "cambera2018".into(),
            description: String::new(),
            source: None,
            source_sha256: None,
            platform: Platform {
                link: Link::identified(
                    2.02,
                    841.78,
                    0.27,
                    IdentifiedMasses {
                        m_la1: 0.117,
                        m_la2: 0.032,
                        m_lg1: 0.137,
                        m_lg2: 0.080,
                        l1_ref: 0.250,
                    },
                ),
                motor: Motor {
                    gear_ratio: 100.0,
                    torque_constant: 7.4e-3,
                    inertia: 6.19,
                    viscous_friction: 2.16,
                    static_friction: 18.18,
                    peak_torque: 157.0,
                    continuous_torque: 108.0,
                },
                payloads: vec![
                    payload(1.83, false),
                    payload(2.13, true),
                    payload(2.43, false),
                ],
                gravity: 9.81,
            },
            poses: PoseRange {
                from_deg: 90.0,
                to_deg: 270.0,
                step_deg: 1.0,
            },
            compensator: None,
            bounds: SearchBounds {
                l1: (0.1, 0.6),
                l_s: (0.1, 0.6),
                springs_per_side: (1, 3),
                sides: 2,
                kind: crate::mechanism::MechanismKind::RopeOverGuide,
                anchor_x: (0.0, 0.0),
                cable_max: 0.0,
                independent_geometry: false,
            },
            rod: RodLimits {
                height_limit: 1.5,
                hardware_allowance: 0.05,
                slack_margin: 0.005,
            },
            search: SearchConfig::default(),
            tolerances: Tolerances::default(),
            adjustment: Adjustment {
                guide_range_m: 0.02,
                ..Adjustment::default()
            },
            catalog: Catalog::default(),
            moves: vec![Move {
                from: 180f64.to_radians(),
                to: 135f64.to_radians(),
                profile: crate::dynamics::Profile::Poly7 { duration: 2.0 },
                hold: 3.0,
            }],
            simulation: SimulationSettings::default(),
            output: OutputOptions {
                dir: PathBuf::from("output/cambera2018"),
                plots: true,
                force: false,
            },
            materials: MaterialTable::builtin(),
            fallback_material: None,
            strength: StrengthLimits::default(),
            warnings: Vec::new(),
        }
    }

    /// The setup every dynamic check of this run shares.
    pub fn dynamic_setup(&self) -> DynamicSetup<'_> {
        DynamicSetup {
            platform: &self.platform,
            rod: self.rod,
            simulation: self.simulation,
        }
    }

    /// An input error about `key` of the design file (or of the study built in code).
    pub fn input_error(&self, key: &str, message: impl Into<String>) -> Error {
        let file = self
            .source
            .clone()
            .unwrap_or_else(|| PathBuf::from("<study>"));
        InputError::new(&file, key, message).into()
    }

    /// The fixed compensator, or an error naming the missing table.
    pub fn fixed_compensator(&self) -> Result<&FixedCompensator, Error> {
        self.compensator.as_ref().ok_or_else(|| {
            self.input_error(
                "compensator",
                "this command checks the design file's [compensator], and there is none",
            )
        })
    }

    /// A failed statics on legal input is bad input with its physical reason (exit 2): the
    /// link cannot hold the payload at some pose, with or without the spring.
    fn evaluate_error(&self, e: EvaluateError, spring: Spring) -> Error {
        match e {
            EvaluateError::Unstable { .. } => self.input_error(
                "link.flexural_rigidity_n_m2",
                format!(
                    "{e}: EI = {} N·m² is too soft for this payload",
                    self.platform.link.flexural_rigidity
                ),
            ),
            EvaluateError::NoConvergence(nc) => {
                let deg = nc.theta_m.to_degrees();
                let bare_fails = self.platform.payloads.iter().any(|p| {
                    Arm::new(
                        &self.platform.link,
                        self.platform.gravity,
                        p.mass,
                        Spring::none(spring.l1),
                    )
                    .solve_static(nc.theta_m, None)
                    .is_err()
                });
                if bare_fails {
                    self.input_error(
                        "link.flexural_rigidity_n_m2",
                        format!(
                            "the link has no static equilibrium at θm = {deg:.1}° even without \
                             the spring: EI = {} N·m² is too soft for the payloads (the sag \
                             runs away)",
                            self.platform.link.flexural_rigidity
                        ),
                    )
                } else {
                    self.input_error(
                        "compensator",
                        format!(
                            "with the spring ({} N/m at l1 = {} m, l_s = {} m, e = {} m) the link \
                             has no static equilibrium at θm = {deg:.1}°: the spring's pull bends \
                             the link further than its stiffness can hold (a softer spring, a \
                             smaller pre-extension or a stiffer link)",
                            spring.stiffness, spring.l1, spring.l_s, spring.pre_extension
                        ),
                    )
                }
            }
            other => Error::internal_from("the statics failed", other),
        }
    }

    /// The statics of `spring` on every payload.
    pub fn evaluate_spring(&self, spring: Spring) -> Result<Evaluation, Error> {
        evaluate(&self.name, &self.platform, &self.poses.grid(), spring)
            .map_err(|e| self.evaluate_error(e, spring))
    }
}

/// The statics of the study's compensator for every payload, and its spring ratings and the
/// rod checked over every payload and pose (deflection included).
pub fn run_evaluate(study: &Study) -> Result<Evaluation, Error> {
    let fixed = study.fixed_compensator()?;
    let mut eval = study.evaluate_spring(fixed.compensator.spring())?;
    eval.check_ratings(&fixed.compensator, &fixed.label, &study.rod);
    eval.warnings = study.warnings.iter().map(|w| w.to_string()).collect();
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
    /// The statics of the best [`PLOTTED_DESIGNS`] designs, in rank order.
    pub best: Vec<Evaluation>,
    /// The #1 design's simulation (tuned payload, first move).
    pub rank1_run: Option<MoveRun>,
    /// The #1 design's build sheet.
    pub sheet: Option<BuildSheet>,
    /// The #1 design's tuned envelope for the tuned payload: (θm deg, lowest, highest Γcoup over
    /// the tuned tolerance corners, N·m).
    pub rank1_band: Option<Vec<(f64, f64, f64)>>,
}

/// The search over the study's catalog, the dynamic and tolerance checks of its best designs
/// and the curves the report draws. `Err(Cancelled)` if the hooks said stop.
pub fn run_sweep(study: &Study, hooks: &Hooks) -> Result<SweepReport, Cancelled> {
    let grid = study.poses.grid();
    let problem = study.search_problem();
    let result = sweep(&problem, &study.catalog, hooks)?;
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
    let checked = check_and_rank(&setup, result.designs.clone());
    let ideal_dynamics = result.ideal.as_ref().and_then(|i| {
        let spring = i.geometry.spring(i.stiffness);
        check(&dynamics, &study.moves, &Compensator::Ideal(spring))
    });
    let fixed = study
        .compensator
        .as_ref()
        .and_then(|c| study.evaluate_spring(c.compensator.spring()).ok());
    let best = checked
        .iter()
        .take(PLOTTED_DESIGNS)
        .filter_map(|c| study.evaluate_spring(c.design.mechanism.spring()).ok())
        .collect();
    let rank1_run = match (checked.first(), study.moves.first()) {
        (Some(best), Some(mv)) => run_move(
            &dynamics,
            &Compensator::Real(best.design.mechanism),
            study.platform.tuned_payload(),
            mv,
        )
        .ok(),
        _ => None,
    };
    let sheet = checked.first().and_then(|c| {
        let d = &c.design;
        let part = study.catalog.find(Some(&d.vendor), &d.part_number)?;
        Some(build_sheet(
            &study.sheet_inputs(),
            part,
            &d.mechanism,
            d.assessment.worst_residual_nm,
            d.robustness.as_ref(),
        ))
    });
    let rank1_band = checked
        .first()
        .and_then(|c| c.design.robustness.as_ref())
        .and_then(|r| tuned_envelope(study, r));
    Ok(SweepReport {
        result,
        checked,
        ideal_dynamics,
        fixed,
        best,
        rank1_run,
        sheet,
        rank1_band,
    })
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

/// What `simulate` is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationRequest {
    /// What to simulate.
    pub compensator: FixedCompensator,
    /// With which payload.
    pub payload: Payload,
    /// Which move of the study (index into `moves`).
    pub move_index: usize,
}

/// One move of the study, simulated and checked.
pub fn run_simulate(study: &Study, request: &SimulationRequest) -> Result<MoveRun, Error> {
    let mv = study.moves.get(request.move_index).ok_or_else(|| {
        study.input_error(
            "move",
            format!("there is no move {} to simulate", request.move_index),
        )
    })?;
    run_move(
        &study.dynamic_setup(),
        &request.compensator.compensator,
        &request.payload,
        mv,
    )
    .map_err(|e| Error::internal_from("the simulation failed", e))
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
pub fn run_validate(
    study: &Study,
    measured: &Measured,
    payload: &Payload,
) -> Result<Validation, Error> {
    let spring = study.fixed_compensator()?.compensator.spring();
    check_pose_range(study, &measured.path, &measured.theta_m)?;
    validate(&study.dynamic_setup(), spring, payload, measured)
        .map_err(|e| Error::internal_from("simulation of the measured run", e))
}

/// What `tune` is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneRequest {
    /// The compensator to tune: catalog springs.
    pub compensator: FixedCompensator,
    /// Static torques measured with it installed.
    pub measured: Option<TorqueMeasurements>,
    /// The delivered springs' tests, and the file they came from.
    pub spring_test: Option<(PathBuf, Vec<SpringTestRecord>)>,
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
    pub payload_retune: Vec<(f64, TunedBuild)>,
    /// The tolerance corners tuned.
    pub robustness: Robustness,
    /// The fit of the measured torques and the tuning of the arm as built.
    pub measured: Option<(AsBuiltFit, TunedBuild)>,
    /// Each tested spring's line and the tuning for the springs as tested.
    pub spring_test: Option<(Vec<SpringFit>, TunedBuild)>,
    /// The build sheet.
    pub sheet: Option<BuildSheet>,
}

impl Study {
    /// The search problem of this study (the tuner and the yield come from it).
    pub fn search_problem(&self) -> SearchProblem<'_> {
        SearchProblem {
            platform: &self.platform,
            poses: self.poses.grid(),
            bounds: &self.bounds,
            rod: self.rod,
            config: &self.search,
            materials: &self.materials,
            strength: self.strength,
            tolerances: self.tolerances,
            adjustment: self.adjustment,
        }
    }

    /// The build sheet's inputs.
    pub fn sheet_inputs(&self) -> SheetInputs<'_> {
        SheetInputs {
            design: &self.name,
            platform: &self.platform,
            poses: &self.poses,
            rod: self.rod,
            adjustment: self.adjustment,
        }
    }
}

/// Tune the requested compensator: every payload alone, every tolerance corner, and the arm as
/// measured or the springs as tested.
pub fn run_tune(study: &Study, request: &TuneRequest) -> Result<TuneReport, Error> {
    let Compensator::Real(m) = request.compensator.compensator else {
        return Err(study.input_error(
            "compensator",
            "tune adjusts catalog springs: give `compensator.part` (or --rank K of a sweep), not \
             an ideal stiffness",
        ));
    };
    let problem = study.search_problem();
    let tuner = problem.tuner(study.search.tuning_step_deg);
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
            let t = problem.payload_tuner(p.mass, study.search.tuning_step_deg);
            (p.mass, t.tune(&m, &zero))
        })
        .collect();
    let robustness = robustness(&tuner, &m, &study.tolerances);
    let measured = match &request.measured {
        None => None,
        Some(data) => {
            check_measured(study, data)?;
            let fit = fit_as_built(&study.platform, &m, data)
                .map_err(|e| InputError::new(&data.path, "coupling_torque_nm", e.to_string()))?;
            let built = as_built(&m, &fit);
            Some((fit, tuner.tune(&built, &zero)))
        }
    };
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
                .map_err(|msg| InputError::new(path, "force_n", msg))?;
            let d = tested_deviation(&fits, &m.rating);
            let b = tuner.tune(&m, &d);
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
        });
    Ok(TuneReport {
        label: request.compensator.label.clone(),
        mechanism: m,
        nominal,
        payload_retune,
        robustness,
        measured,
        spring_test,
        sheet,
    })
}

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
