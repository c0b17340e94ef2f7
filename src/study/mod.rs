//! One run's resolved inputs, [`Study`], and the entry points that compute on it:
//! [`run_evaluate`], [`run_sweep`], [`run_simulate`], [`run_validate`]. A study is built once
//! (from a design file and the flags by `io::design`, or in code) and never re-read; the
//! entry points return report types that `report` renders and the command line writes.
//!
//! Each entry point's documentation has an example that builds its study in code.

use std::path::PathBuf;

use crate::assembly::SheetInputs;
use crate::build::{Adjustment, Tolerances};
use crate::build::{SpringTestRecord, TorqueMeasurements};
use crate::catalog::Catalog;
use crate::dynamics::{DynamicSetup, Move, SimulationSettings};
use crate::error::{Error, InputError, Locations};
use crate::evaluate::{
    evaluate, no_spring_statics, EvaluateError, Evaluation, IdentificationL1, NoSpringRow,
};
use crate::materials::MaterialTable;
use crate::mechanism::{Compensator, RodLimits};
use crate::model::{Arm, Spring};
use crate::platform::{LinkMasses, Payload, Platform, PoseRange};
use crate::search::sector::AnchorRule;
use crate::search::{SearchBounds, SearchConfig, SearchProblem};
use crate::spring_life::StrengthLimits;

pub(crate) mod checks;
mod run;
pub mod sides;

pub use checks::{check, check_search, check_simulation, review, Finding, FindingKind, Severity};
pub use run::{
    run_evaluate, run_simulate, run_sweep, run_tune, run_validate, run_validate_static, Retuned,
    SimulationReport, Skipped, SweepReport, TuneReport, PLOTTED_DESIGNS, SIGN,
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
    /// What the design-file reader noticed in the text itself (a key the mechanism ignores, a
    /// `mass_kg` slightly off its geometry); [`review`] adds the physical checks' warnings.
    pub warnings: Vec<crate::error::Warning>,
    /// Where each key of the design file is written (empty when built in code).
    pub locations: Locations,
}

impl Study {
    /// The paper's platform (MODEL.md, Table 1) with the shipped search bounds, the paper's move
    /// and no compensator or catalog: a starting point for studies built in code.
    pub fn cambera2018() -> Study {
        Study {
            name: "cambera2018".into(),
            description: String::new(),
            source: None,
            source_sha256: None,
            platform: Platform::cambera2018(),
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
                anchor_beside_link: false,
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
            locations: Locations::default(),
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

    /// The physical checks of everything every command uses ([`check`]), located: the first
    /// refusal as an error, else every warning.
    pub fn review(&self) -> Result<Vec<crate::error::Warning>, Error> {
        review(self, check(self))
    }

    /// [`Study::review`] with the search's checks too ([`check_search`]): what the sweep runs.
    pub fn review_search(&self) -> Result<Vec<crate::error::Warning>, Error> {
        let mut findings = check(self);
        findings.extend(check_search(self));
        review(self, findings)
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

    /// The l1 `identify` identifies the lumped masses at, and where it comes from: the
    /// `[compensator]`'s, else `masses_identified_at_l1_m`, else (a link from its geometry, no
    /// compensator) half the link.
    pub fn identification_l1(&self) -> (f64, IdentificationL1) {
        let link = &self.platform.link;
        match (&self.compensator, &link.masses) {
            (Some(c), _) => (c.compensator.spring().l1, IdentificationL1::Compensator),
            (None, LinkMasses::Identified(m)) => (m.l1_ref, IdentificationL1::IdentifiedAt),
            (None, LinkMasses::Geometry(_)) => (0.5 * link.length, IdentificationL1::HalfLink),
        }
    }

    /// The statics without the spring at [`Study::identification_l1`], every payload and pose
    /// (`evaluate --no-spring`, what `identify` reads).
    pub fn no_spring_statics(&self) -> Result<(f64, IdentificationL1, Vec<NoSpringRow>), Error> {
        let (l1, from) = self.identification_l1();
        let rows = no_spring_statics(&self.platform, &self.poses.grid(), l1).map_err(|nc| {
            self.input_error(
                "link.flexural_rigidity_n_m2",
                format!(
                    "the link has no static equilibrium at θm = {:.1}° without the spring: EI = \
                     {} N·m² is too soft for the payloads",
                    nc.theta_m.to_degrees(),
                    self.platform.link.flexural_rigidity
                ),
            )
        })?;
        Ok((l1, from, rows))
    }

    /// The statics of `spring` on every payload.
    pub fn evaluate_spring(&self, spring: Spring) -> Result<Evaluation, Error> {
        evaluate(&self.name, &self.platform, &self.poses.grid(), spring)
            .map_err(|e| self.evaluate_error(e, spring))
    }
}

impl Study {
    /// The search problem of this study (the adjuster and the yield come from it).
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
            anchor_rule: self.anchor_rule(),
            moves: &self.moves,
            dynamics: self.dynamic_setup(),
        }
    }

    /// Where the anchors may sit relative to the link's plane (MODEL.md (M6)).
    pub fn anchor_rule(&self) -> AnchorRule {
        AnchorRule::of(
            &self.bounds,
            self.platform.link.length,
            self.poses.from_deg,
            self.poses.to_deg,
        )
    }
}
