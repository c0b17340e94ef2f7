//! The design file: the platform, the payloads, the pose range, a fixed compensator to evaluate,
//! the search bounds and the moves of the dynamic check. Every key is documented in
//! `designs/README.md`; unknown keys are rejected and every value is checked for physical sense.
//!
//! Raw (`Raw*`) structs mirror the TOML with spans; `DesignFile` is the validated, SI form;
//! [`load`] resolves it with the catalog and the command line's [`Overrides`] into a [`Study`].

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use super::catalog::{self, Materials};
use super::toml::{Checker, TomlSource};
use crate::catalog::Catalog;
use crate::dynamics::simulate::{SimulationSettings, MAX_OUTPUT_ROWS};
use crate::dynamics::trajectory::{
    Move, MoveTrajectory, Profile, SnapBounds, SnapLimited, MAX_DURATION_S,
};
use crate::error::{Error, InputError, Location, Warning};
use crate::materials::MaterialTable;
use crate::mechanism::{Compensator, Mechanism, MechanismKind, RodLimits, SpringCount};
use crate::model::Spring;
use crate::platform::geometry::{
    Beam, GeometryError, LinkGeometry, Material, NamedMaterial, PointMass, Section,
};
use crate::platform::{IdentifiedMasses, Link, Motor, Payload, Platform, PoseRange};
use crate::search::tuning::{Adjustment, Tolerances};
use crate::search::RankBy;
use crate::search::{Objective, SearchBounds, SearchConfig};
use crate::spring_life::StrengthLimits;
use crate::study::{FixedCompensator, OutputOptions, Study};

/// Pose grids larger than this are refused up front.
pub const MAX_POSES: usize = 100_000;

type S<T> = Spanned<T>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDesign {
    name: Option<String>,
    description: Option<String>,
    catalog: Option<S<String>>,
    gravity_m_per_s2: Option<S<f64>>,
    link: RawLink,
    motor: RawMotor,
    payload: Vec<RawPayload>,
    poses: RawPoses,
    compensator: Option<RawCompensator>,
    search: Option<RawSearch>,
    #[serde(default, rename = "move")]
    moves: Vec<RawMove>,
    simulation: Option<RawSimulation>,
    duty: Option<RawDuty>,
    tolerances: Option<RawTolerances>,
    adjustment: Option<RawAdjustment>,
    mechanism: Option<RawMechanism>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMechanism {
    kind: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTolerances {
    rate_percent: Option<S<f64>>,
    initial_tension_percent: Option<S<f64>>,
    free_length_percent: Option<S<f64>>,
    position_m: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAdjustment {
    rope_range_m: Option<S<f64>>,
    rope_step_m: Option<S<f64>>,
    guide_range_m: Option<S<f64>>,
    guide_step_m: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDuty {
    required_cycles: Option<S<f64>>,
    cycles_per_traverse: Option<S<f64>>,
    fallback_material: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    length_m: S<f64>,
    flexural_rigidity_n_m2: Option<S<f64>>,
    mass_kg: Option<S<f64>>,
    inertial_mass_base_kg: Option<S<f64>>,
    inertial_mass_tip_kg: Option<S<f64>>,
    gravitational_mass_base_kg: Option<S<f64>>,
    gravitational_mass_tip_kg: Option<S<f64>>,
    masses_identified_at_l1_m: Option<S<f64>>,
    section: Option<S<String>>,
    outer_diameter_m: Option<S<f64>>,
    wall_m: Option<S<f64>>,
    width_m: Option<S<f64>>,
    height_m: Option<S<f64>>,
    material: Option<S<String>>,
    youngs_modulus_pa: Option<S<f64>>,
    density_kg_per_m3: Option<S<f64>>,
    #[serde(default)]
    hardware: Vec<RawHardware>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHardware {
    mass_kg: S<f64>,
    at_m: S<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotor {
    gear_ratio: S<f64>,
    torque_constant_n_m_per_a: S<f64>,
    inertia_kg_m2: S<f64>,
    viscous_friction_n_m_s_per_rad: S<f64>,
    static_friction_n_m: S<f64>,
    peak_torque_n_m: S<f64>,
    continuous_torque_n_m: S<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPayload {
    mass_kg: S<f64>,
    #[serde(default)]
    tuned: bool,
    weight: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoses {
    from_deg: S<f64>,
    to_deg: S<f64>,
    step_deg: S<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCompensator {
    stiffness_total_n_per_m: Option<S<f64>>,
    vendor: Option<String>,
    part_number: Option<S<String>>,
    springs_per_side: Option<S<i64>>,
    sides: Option<S<i64>>,
    l1_m: S<f64>,
    l_s_m: S<f64>,
    anchor_x_m: Option<S<f64>>,
    pre_extension_m: Option<S<f64>>,
    cable_m: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSearch {
    l1_min_m: S<f64>,
    l1_max_m: S<f64>,
    l_s_min_m: S<f64>,
    l_s_max_m: S<f64>,
    springs_per_side_min: S<i64>,
    springs_per_side_max: S<i64>,
    sides: S<i64>,
    rod_height_limit_m: Option<S<f64>>,
    hardware_allowance_m: Option<S<f64>>,
    slack_margin_m: Option<S<f64>>,
    anchor_x_min_m: Option<S<f64>>,
    anchor_x_max_m: Option<S<f64>>,
    cable_max_m: Option<S<f64>>,
    independent_geometry: Option<S<bool>>,
    assembly_tolerance_m: Option<S<f64>>,
    rate_tolerance_percent: Option<S<f64>>,
    objective: Option<S<String>>,
    top: Option<S<i64>>,
    min_static_safety_factor: Option<S<f64>>,
    min_fatigue_safety_factor: Option<S<f64>>,
    rank_by: Option<S<String>>,
    target_residual_nm: Option<S<f64>>,
    yield_builds: Option<S<i64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMove {
    from_deg: S<f64>,
    to_deg: S<f64>,
    profile: Option<S<String>>,
    duration_s: Option<S<f64>>,
    hold_s: Option<S<f64>>,
    max_velocity_deg_per_s: Option<S<f64>>,
    max_acceleration_deg_per_s2: Option<S<f64>>,
    max_jerk_deg_per_s3: Option<S<f64>>,
    max_snap_deg_per_s4: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    relative_tolerance: Option<S<f64>>,
    absolute_tolerance: Option<S<f64>>,
    output_step_s: Option<S<f64>>,
}

/// How the fixed compensator's stiffness is given.
#[derive(Debug, Clone, PartialEq)]
enum StiffnessSpec {
    /// A total stiffness (N/m), ideal spring without initial tension.
    Total(f64),
    /// A catalog part: K = sides × springs per side × its rate.
    Part {
        vendor: Option<String>,
        part_number: String,
        count: SpringCount,
    },
}

/// The compensator as the file gives it.
#[derive(Debug, Clone, PartialEq)]
struct CompensatorSpec {
    stiffness: StiffnessSpec,
    kind: MechanismKind,
    l1: f64,
    l_s: f64,
    anchor_x: f64,
    /// e (m); for direct catalog springs it follows from the part and `cable`.
    pre_extension: f64,
    /// The cable of a direct catalog spring (m).
    cable: f64,
}

/// The search keys of the file.
#[derive(Debug, Clone, PartialEq)]
struct SearchSpec {
    bounds: SearchBounds,
    rod: RodLimits,
    objective: Objective,
    rank_by: RankBy,
    target_residual_nm: Option<f64>,
    yield_builds: usize,
    top: usize,
    min_static_safety_factor: Option<f64>,
    min_fatigue_safety_factor: Option<f64>,
}

impl SearchSpec {
    /// What a command that does not search uses when the file has no `[search]`: no rod limit
    /// (the dynamic check then checks the spring's own ratings only) and the default tolerances.
    fn unused(length: f64, kind: MechanismKind) -> SearchSpec {
        SearchSpec {
            bounds: SearchBounds {
                l1: (0.1 * length, 0.5 * length),
                l_s: (0.1 * length, 0.5 * length),
                springs_per_side: (1, 1),
                sides: 2,
                kind,
                anchor_x: (0.0, 0.0),
                cable_max: 0.0,
                independent_geometry: false,
            },
            rod: RodLimits {
                height_limit: 1e6,
                hardware_allowance: 0.0,
                slack_margin: 0.005,
            },
            objective: Objective::Max,
            rank_by: RankBy::default(),
            target_residual_nm: None,
            yield_builds: SearchConfig::default().yield_builds,
            top: 20,
            min_static_safety_factor: None,
            min_fatigue_safety_factor: None,
        }
    }
}

/// A validated design file, SI units inside; not yet resolved against a catalog or flags.
#[derive(Debug, Clone, PartialEq)]
struct DesignFile {
    name: String,
    description: String,
    /// The catalog named by the file, resolved against the file's folder.
    catalog: Option<PathBuf>,
    /// Where the file names it, and as written.
    catalog_written: Option<(Location, String)>,
    platform: Platform,
    poses: PoseRange,
    mechanism: MechanismKind,
    compensator: Option<CompensatorSpec>,
    search: Option<SearchSpec>,
    moves: Vec<Move>,
    simulation: SimulationSettings,
    strength: StrengthLimits,
    /// Index into the built-in material table.
    fallback_material: Option<usize>,
    tolerances: Tolerances,
    adjustment: Adjustment,
    /// Unusual but possible values.
    warnings: Vec<Warning>,
}

/// Which catalog a command needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CatalogNeed {
    /// Only if the design file's compensator names a part.
    IfPart,
    /// Always (the sweep).
    Always,
}

/// What the command line adds to a design file.
#[derive(Debug, Clone, PartialEq)]
pub struct Overrides {
    /// `--catalog`: replaces the design file's `catalog`.
    pub catalog: Option<PathBuf>,
    /// Which catalog the command needs.
    pub catalog_need: CatalogNeed,
    /// `--skip-invalid`: leave out bad catalog records instead of stopping.
    pub skip_invalid: bool,
    /// `--top`.
    pub top: Option<usize>,
    /// `--objective`.
    pub objective: Option<Objective>,
    /// `--out` (default `output/<name>`).
    pub out: Option<PathBuf>,
    /// `--no-plots`.
    pub no_plots: bool,
    /// `--force`: write into a folder holding another design file's results.
    pub force: bool,
    /// `--rank-by`.
    pub rank_by: Option<RankBy>,
}

impl Default for Overrides {
    fn default() -> Self {
        Overrides {
            catalog: None,
            catalog_need: CatalogNeed::IfPart,
            skip_invalid: false,
            top: None,
            objective: None,
            out: None,
            no_plots: false,
            force: false,
            rank_by: None,
        }
    }
}

/// Read a design file and resolve it with the command line's overrides into a [`Study`].
pub fn load(path: &Path, overrides: &Overrides) -> Result<Study, Error> {
    let src = TomlSource::read(path)?;
    let raw: RawDesign = src.parse()?;
    let file = validate(&src, raw)?;
    let mut study = resolve(&src.path, file, overrides)?;
    study.source_sha256 = Some(sha256_hex(src.text.as_bytes()));
    Ok(study)
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The design file's `catalog` path (or `--catalog`), if any.
fn catalog_path(file: &DesignFile, overrides: &Overrides) -> Option<PathBuf> {
    overrides.catalog.clone().or_else(|| file.catalog.clone())
}

fn resolve(path: &Path, file: DesignFile, o: &Overrides) -> Result<Study, Error> {
    let needs_part = matches!(
        file.compensator.as_ref().map(|c| &c.stiffness),
        Some(StiffnessSpec::Part { .. })
    );
    let search_spec = match (&file.search, o.catalog_need) {
        (Some(s), _) => s.clone(),
        (None, CatalogNeed::Always) => return Err(InputError::new(
            path,
            "search",
            "sweep needs a [search] table (the bounds of l1, l_s, the spring count and the rod)",
        )
        .into()),
        (None, CatalogNeed::IfPart) => {
            SearchSpec::unused(file.platform.link.length, file.mechanism)
        }
    };
    if let (None, Some(p), Some((loc, written))) =
        (&o.catalog, &file.catalog, &file.catalog_written)
    {
        let needed = o.catalog_need == CatalogNeed::Always || needs_part;
        if needed && !p.exists() {
            return Err(InputError::new(
                path,
                "catalog",
                format!(
                    "the catalog \"{written}\" is not found: it resolves to {} (paths in a \
                     design file are relative to the design file's folder); fix `catalog` or \
                     pass --catalog FILE, which overrides it",
                    p.display()
                ),
            )
            .at(Some(loc.clone()))
            .into());
        }
    }
    let table = MaterialTable::builtin();
    let materials = Materials {
        table: &table,
        fallback: file.fallback_material,
    };
    let catalog = match (o.catalog_need, catalog_path(&file, o)) {
        (CatalogNeed::Always, None) => {
            return Err(InputError::new(
                path,
                "catalog",
                "no catalog: set `catalog` in the design file or pass --catalog",
            )
            .into())
        }
        (CatalogNeed::Always, Some(p)) => catalog::load_with(&p, o.skip_invalid, &materials)?,
        (CatalogNeed::IfPart, Some(p)) if needs_part => catalog::load_with(&p, true, &materials)?,
        (CatalogNeed::IfPart, _) => Catalog::default(),
    };
    if o.catalog_need == CatalogNeed::Always {
        check_direct_fits(path, &search_spec, &catalog)?;
    }
    let compensator = file
        .compensator
        .as_ref()
        .map(|c| resolve_compensator(path, c, &catalog))
        .transpose()?;
    let top = match o.top {
        Some(0) => return Err(InputError::flag("--top", "must be ≥ 1").into()),
        Some(n) => n,
        None => search_spec.top,
    };
    let search = SearchConfig {
        objective: o.objective.unwrap_or(search_spec.objective),
        top,
        rank_by: o.rank_by.unwrap_or(search_spec.rank_by),
        target_residual_nm: search_spec.target_residual_nm,
        yield_builds: search_spec.yield_builds,
        ..SearchConfig::default()
    };
    let output = OutputOptions {
        dir: o
            .out
            .clone()
            .unwrap_or_else(|| Path::new("output").join(&file.name)),
        plots: !o.no_plots,
        force: o.force,
    };
    Ok(Study {
        name: file.name,
        description: file.description,
        source: Some(path.to_path_buf()),
        source_sha256: None,
        platform: file.platform,
        poses: file.poses,
        compensator,
        bounds: search_spec.bounds,
        rod: search_spec.rod,
        search,
        tolerances: file.tolerances,
        adjustment: file.adjustment,
        catalog,
        moves: file.moves,
        simulation: file.simulation,
        output,
        materials: table,
        fallback_material: file.fallback_material,
        strength: file.strength,
        warnings: file.warnings,
    })
}

/// A direct spring spans A and B, so its free length plus the slack margin must fit within the
/// longest |AB| the bounds allow, l1_max + max |OA| (a cable only lengthens the path). When no
/// part of the catalog does, the bounds are what is wrong.
fn check_direct_fits(path: &Path, s: &SearchSpec, catalog: &Catalog) -> Result<(), Error> {
    let b = &s.bounds;
    if b.kind != MechanismKind::Direct || catalog.parts.is_empty() {
        return Ok(());
    }
    let reach = b.l_s.1.hypot(b.anchor_x.0.abs().max(b.anchor_x.1.abs()));
    let longest = b.l1.1 + reach;
    let shortest = catalog
        .parts
        .iter()
        .map(|p| p.rating.free_length)
        .fold(f64::INFINITY, f64::min);
    if shortest + s.rod.slack_margin > longest {
        return Err(InputError::new(
            path,
            "search.l_s_max_m",
            format!(
                "no spring of the catalog fits the direct mechanism: the longest anchor-to-\
                 attachment distance the bounds allow is {longest:.3} m (l1_max_m + the farthest \
                 anchor), the shortest free length is {shortest:.3} m (plus the slack margin \
                 {} m); raise search.l_s_max_m or search.l1_max_m, or use shorter springs",
                s.rod.slack_margin
            ),
        )
        .into());
    }
    Ok(())
}

/// The fixed compensator with its stiffness known: an ideal spring, or catalog springs.
fn resolve_compensator(
    path: &Path,
    c: &CompensatorSpec,
    catalog: &Catalog,
) -> Result<FixedCompensator, Error> {
    match &c.stiffness {
        StiffnessSpec::Total(k) => Ok(FixedCompensator::ideal(Spring {
            stiffness: *k,
            l1: c.l1,
            l_s: c.l_s,
            anchor_x: c.anchor_x,
            second: None,
            pre_extension: c.pre_extension,
        })),
        StiffnessSpec::Part {
            vendor,
            part_number,
            count,
        } => {
            if catalog.parts.is_empty() {
                return Err(InputError::new(
                    path,
                    "catalog",
                    "compensator.part_number needs a catalog: set `catalog` or pass --catalog",
                )
                .into());
            }
            let part = catalog
                .find(vendor.as_deref(), part_number)
                .ok_or_else(|| {
                    InputError::new(
                        path,
                        "compensator.part_number",
                        format!(
                            "{part_number} is not in the catalog {}",
                            catalog.path.display()
                        ),
                    )
                })?;
            Ok(FixedCompensator {
                compensator: Compensator::Real(Mechanism {
                    kind: c.kind,
                    second: None,
                    rating: part.rating,
                    count: *count,
                    l1: c.l1,
                    l_s: c.l_s,
                    anchor_x: c.anchor_x,
                    pre_extension: match c.kind {
                        MechanismKind::RopeOverGuide => c.pre_extension,
                        // (M3): e = F_i/k_i − L0 − cable.
                        MechanismKind::Direct => {
                            part.rating.tension_offset() - part.rating.free_length - c.cable
                        }
                    },
                }),
                label: format!(
                    "{} {} ×{}/side ×{} sides",
                    part.vendor, part.part_number, count.per_side, count.sides
                ),
            })
        }
    }
}

fn validate(src: &TomlSource, raw: RawDesign) -> Result<DesignFile, InputError> {
    let c = Checker { src };
    let name = raw.name.clone().unwrap_or_else(|| {
        src.path
            .file_stem()
            .map_or("design".into(), |s| s.to_string_lossy().into_owned())
    });
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        return Err(src.error("name", "must be a plain name usable as a folder name"));
    }
    let gravity = match &raw.gravity_m_per_s2 {
        Some(g) => c.positive("gravity_m_per_s2", g)?,
        None => 9.81,
    };
    let catalog = raw.catalog.as_ref().map(|p| {
        let dir = src.path.parent().unwrap_or(Path::new("."));
        lexically_normal(&dir.join(p.get_ref()))
    });

    let m = &raw.motor;
    let motor = Motor {
        gear_ratio: c.positive("motor.gear_ratio", &m.gear_ratio)?,
        torque_constant: c.positive(
            "motor.torque_constant_n_m_per_a",
            &m.torque_constant_n_m_per_a,
        )?,
        inertia: c.positive("motor.inertia_kg_m2", &m.inertia_kg_m2)?,
        viscous_friction: c.non_negative(
            "motor.viscous_friction_n_m_s_per_rad",
            &m.viscous_friction_n_m_s_per_rad,
        )?,
        static_friction: c.non_negative("motor.static_friction_n_m", &m.static_friction_n_m)?,
        peak_torque: c.positive("motor.peak_torque_n_m", &m.peak_torque_n_m)?,
        continuous_torque: c.positive("motor.continuous_torque_n_m", &m.continuous_torque_n_m)?,
    };
    if motor.continuous_torque > motor.peak_torque {
        return Err(src.error_at(
            "motor.continuous_torque_n_m",
            &m.continuous_torque_n_m,
            "must not exceed motor.peak_torque_n_m",
        ));
    }

    let payloads = validate_payloads(src, &c, &raw.payload)?;
    let tuned = payloads.iter().find(|p| p.tuned).map_or(0.0, |p| p.mass);
    let link = validate_link(src, &c, &raw.link, tuned, gravity)?;
    let length = link.length;
    // The model is small-deflection: a payload that sags the link by more than MAX_SAG_RAD
    // is outside it (and usually a unit mistake in the payload or EI).
    for (i, p) in payloads.iter().enumerate() {
        let sag =
            gravity * length * length * (p.mass / 3.0 + link.mass / 8.0) / link.flexural_rigidity;
        if sag > MAX_SAG_RAD {
            return Err(src.error_at(
                &format!("payload[{i}].mass_kg"),
                &raw.payload[i].mass_kg,
                format!(
                    "{} kg would sag the link by {:.0}° at the horizontal (EI = {} N·m²): far \
                     beyond the small deflection the model holds for (is the payload in grams, \
                     or EI too small?)",
                    p.mass,
                    sag.to_degrees(),
                    link.flexural_rigidity
                ),
            ));
        }
    }
    let poses = validate_poses(src, &c, &raw.poses)?;
    let kind = validate_mechanism(src, raw.mechanism.as_ref())?;
    let compensator = raw
        .compensator
        .as_ref()
        .map(|r| validate_compensator(src, &c, r, &link, &poses, kind))
        .transpose()?;
    let search = raw
        .search
        .as_ref()
        .map(|r| validate_search(src, &c, r, &link, &poses, kind))
        .transpose()?;
    let moves = raw
        .moves
        .iter()
        .enumerate()
        .map(|(i, mv)| validate_move(src, &c, mv, i, &poses))
        .collect::<Result<Vec<_>, _>>()?;
    let simulation = validate_simulation(&c, raw.simulation.as_ref())?;
    let (mut strength, fallback_material) = validate_duty(src, &c, raw.duty.as_ref())?;
    if let Some(n) = search.as_ref().and_then(|s| s.min_static_safety_factor) {
        strength.min_static_safety_factor = n;
    }
    if let Some(n) = search.as_ref().and_then(|s| s.min_fatigue_safety_factor) {
        strength.min_fatigue_safety_factor = n;
    }
    for (i, mv) in moves.iter().enumerate() {
        let t = MoveTrajectory::new(mv)
            .map_err(|e| src.error(&format!("move[{i}]"), e.to_string()))?
            .total_duration();
        if t / simulation.output_step + 2.0 > MAX_OUTPUT_ROWS as f64 {
            let key = "simulation.output_step_s";
            let msg = format!(
                "move[{i}] lasts {t} s: {:.0} output rows, over the limit of {MAX_OUTPUT_ROWS}",
                t / simulation.output_step
            );
            return Err(
                match raw
                    .simulation
                    .as_ref()
                    .and_then(|r| r.output_step_s.as_ref())
                {
                    Some(v) => src.error_at(key, v, msg),
                    None => src.error(key, msg),
                },
            );
        }
    }

    let tolerances = validate_tolerances(&c, raw.tolerances.as_ref())?;
    let adjustment = validate_adjustment(src, &c, raw.adjustment.as_ref())?;
    let mut warnings = unusual_values(src, &raw, &link, &payloads);
    if let (MechanismKind::Direct, Some(r)) = (kind, raw.search.as_ref()) {
        for (key, v) in [
            ("search.rod_height_limit_m", &r.rod_height_limit_m),
            ("search.hardware_allowance_m", &r.hardware_allowance_m),
        ] {
            if let Some(v) = v {
                warnings.push(Warning {
                    file: src.path.clone(),
                    key: key.into(),
                    line: Some(src.line_of(v.span().start)),
                    message: "ignored: the direct mechanism has no rod (the spring spans the \
                              anchor and the attachment)"
                        .into(),
                });
            }
        }
    }
    Ok(DesignFile {
        name,
        description: raw.description.unwrap_or_default(),
        catalog,
        catalog_written: raw
            .catalog
            .as_ref()
            .map(|p| (src.location(p.span()), p.get_ref().clone())),
        platform: Platform {
            link,
            motor,
            payloads,
            gravity,
        },
        poses,
        mechanism: kind,
        compensator,
        search,
        moves,
        simulation,
        strength,
        fallback_material,
        tolerances,
        adjustment,
        warnings,
    })
}

/// `[mechanism] kind`: "rope_over_guide" (the default) or "direct".
fn validate_mechanism(
    src: &TomlSource,
    r: Option<&RawMechanism>,
) -> Result<MechanismKind, InputError> {
    let Some(k) = r.and_then(|r| r.kind.as_ref()) else {
        return Ok(MechanismKind::RopeOverGuide);
    };
    let kinds = ["rope_over_guide", "direct"];
    match k.get_ref().as_str() {
        "rope_over_guide" => Ok(MechanismKind::RopeOverGuide),
        "direct" => Ok(MechanismKind::Direct),
        other => Err(src.error_at(
            "mechanism.kind",
            k,
            format!(
                "must be \"rope_over_guide\" or \"direct\" (got \"{other}\"){}",
                did_you_mean(other, &kinds)
            ),
        )),
    }
}

/// `[tolerances]`: each a ± band; percentages below 100, positions below 50 mm.
fn validate_tolerances(c: &Checker, r: Option<&RawTolerances>) -> Result<Tolerances, InputError> {
    let mut t = Tolerances::default();
    let Some(r) = r else { return Ok(t) };
    let percent = |key: &str, v: &Option<S<f64>>, into: &mut f64| -> Result<(), InputError> {
        if let Some(v) = v {
            let x = c.finite(key, v)?;
            if !(0.0..100.0).contains(&x) {
                return Err(c.src.error_at(
                    key,
                    v,
                    format!("a tolerance is a ± band in percent, ≥ 0 and < 100 (got {x})"),
                ));
            }
            *into = x;
        }
        Ok(())
    };
    percent(
        "tolerances.rate_percent",
        &r.rate_percent,
        &mut t.rate_percent,
    )?;
    percent(
        "tolerances.initial_tension_percent",
        &r.initial_tension_percent,
        &mut t.initial_tension_percent,
    )?;
    percent(
        "tolerances.free_length_percent",
        &r.free_length_percent,
        &mut t.free_length_percent,
    )?;
    if let Some(v) = &r.position_m {
        let x = c.finite("tolerances.position_m", v)?;
        if !(0.0..=0.05).contains(&x) {
            return Err(c.src.error_at(
                "tolerances.position_m",
                v,
                format!(
                    "the ± position tolerance must be in [0, 0.05] m (got {x}; is it in \
                     millimetres?)"
                ),
            ));
        }
        t.position_m = x;
    }
    Ok(t)
}

/// `[adjustment]`: ranges ≥ 0 and at most 0.5 m, steps > 0 and not larger than their range.
fn validate_adjustment(
    src: &TomlSource,
    c: &Checker,
    r: Option<&RawAdjustment>,
) -> Result<Adjustment, InputError> {
    let d = Adjustment::default();
    let Some(r) = r else { return Ok(d) };
    let one = |name: &str,
               range: &Option<S<f64>>,
               step: &Option<S<f64>>,
               defaults: (f64, f64)|
     -> Result<(f64, f64), InputError> {
        let range_key = format!("adjustment.{name}_range_m");
        let step_key = format!("adjustment.{name}_step_m");
        let mut out = defaults;
        if let Some(v) = range {
            let x = c.finite(&range_key, v)?;
            if !(0.0..=0.5).contains(&x) {
                return Err(src.error_at(
                    &range_key,
                    v,
                    format!(
                        "the ± {name} adjustment must be in [0, 0.5] m (got {x}; a negative \
                         range means nothing, a large one is a unit mistake)"
                    ),
                ));
            }
            out.0 = x;
        }
        match step {
            Some(v) => {
                let x = c.finite(&step_key, v)?;
                if x <= 0.0 {
                    return Err(src.error_at(&step_key, v, format!("must be > 0 (got {x})")));
                }
                if out.0 > 0.0 && x > out.0 {
                    return Err(src.error_at(
                        &step_key,
                        v,
                        format!(
                            "the step ({x} m) is larger than its range (± {} m): no setting \
                             but the nominal one",
                            out.0
                        ),
                    ));
                }
                out.1 = x;
            }
            None if out.0 > 0.0 && out.1 > out.0 => {
                return Err(src.error(
                    &step_key,
                    format!(
                        "the default step ({} m) is larger than the range (± {} m): set \
                         {step_key}",
                        out.1, out.0
                    ),
                ))
            }
            None => {}
        }
        Ok(out)
    };
    let rope = one(
        "rope",
        &r.rope_range_m,
        &r.rope_step_m,
        (d.rope_range_m, d.rope_step_m),
    )?;
    let guide = one(
        "guide",
        &r.guide_range_m,
        &r.guide_step_m,
        (d.guide_range_m, d.guide_step_m),
    )?;
    Ok(Adjustment {
        rope_range_m: rope.0,
        rope_step_m: rope.1,
        guide_range_m: guide.0,
        guide_step_m: guide.1,
    })
}

/// f1 outside this band (Hz) but inside [`FIRST_FREQUENCY_BAND_HZ`] is warned about: possible,
/// but unusual for a robot link (the paper's is 1.9 Hz).
pub const TYPICAL_FIRST_FREQUENCY_HZ: (f64, f64) = (0.5, 200.0);
/// A payload over this many times the link's mass is warned about (the paper's: 9×).
pub const HEAVY_PAYLOAD_RATIO: f64 = 50.0;
/// A sag at the horizontal above this (rad) is warned about (refused above [`MAX_SAG_RAD`]):
/// the small-deflection model's chord angles err by ~sag²/3 relative there.
pub const LARGE_SAG_RAD: f64 = 0.1;
/// l1 beyond this fraction of the link length is warned about.
pub const FAR_L1_FRACTION: f64 = 0.9;
/// Identified m_lg1 outside this fraction of `mass_kg` is warned about: for a uniform link it
/// is 1/2 (G6); hardware shifts it, rarely this far.
pub const M_LG1_FRACTION: (f64, f64) = (0.2, 0.8);
/// `mass_kg` given with a geometry and off by more than this (relative, but under the 10 %
/// that is refused) is warned about.
pub const GEOMETRY_MASS_TOLERANCE: f64 = 0.02;

/// The exact first frequency (Hz) with the tuned payload, motor clamped: the geometry's, or a
/// uniform beam with EI and mass_kg (G10).
fn first_frequency_hz(link: &Link, tuned: f64) -> Option<f64> {
    match link.exact_first_frequency_hz() {
        Some(f) => Some(f),
        None => LinkGeometry::new(
            link.length,
            Beam::Direct {
                ei: link.flexural_rigidity,
                mass_per_length: link.mass / link.length,
            },
        )
        .exact_first_frequency(tuned)
        .ok()
        .map(|w| w / std::f64::consts::TAU),
    }
}

/// Values that are possible but unusual (issue: "refuse what cannot be physical; warn where a
/// value is only unusual"). Each names its key and, where known, its line.
fn unusual_values(
    src: &TomlSource,
    raw: &RawDesign,
    link: &Link,
    payloads: &[Payload],
) -> Vec<Warning> {
    let mut out = Vec::new();
    let mut warn = |key: &str, at: Option<&S<f64>>, message: String| {
        out.push(Warning {
            file: src.path.clone(),
            key: key.to_string(),
            line: at.map(|v| src.line_of(v.span().start)),
            message,
        })
    };
    let l = &raw.link;
    let tuned = payloads.iter().find(|p| p.tuned).map_or(0.0, |p| p.mass);
    if let Some(f1) = first_frequency_hz(link, tuned) {
        let (lo, hi) = TYPICAL_FIRST_FREQUENCY_HZ;
        if !(lo..=hi).contains(&f1) {
            let (key, at) = match (&l.flexural_rigidity_n_m2, &l.youngs_modulus_pa) {
                (Some(v), _) => ("link.flexural_rigidity_n_m2", v),
                (None, Some(v)) => ("link.youngs_modulus_pa", v),
                _ => ("link.length_m", &l.length_m),
            };
            warn(
                key,
                Some(at),
                format!(
                    "EI = {:.6e} N·m² gives a first frequency of {f1:.4} Hz with the tuned {tuned} \
                     kg payload (motor clamped), outside the {lo}–{hi} Hz usual for a robot link: \
                     check EI's unit (N·m²) and the link's mass",
                    link.flexural_rigidity
                ),
            );
        }
    }
    if l.section.is_none() {
        if let Some(m_lg1) = l.gravitational_mass_base_kg.as_ref() {
            let ratio = m_lg1.get_ref() / link.mass;
            let (lo, hi) = M_LG1_FRACTION;
            if !(lo..=hi).contains(&ratio) {
                warn(
                    "link.gravitational_mass_base_kg",
                    Some(m_lg1),
                    format!(
                        "m_lg1 = {} kg is {:.0} % of mass_kg = {} kg: the first moment of the \
                         link's mass about O over l is 50 % of it for a uniform link (MODEL.md, \
                         (G6)) and rarely outside {:.0}–{:.0} % with hardware: check mass_kg and \
                         the lumped masses",
                        m_lg1.get_ref(),
                        100.0 * ratio,
                        link.mass,
                        100.0 * lo,
                        100.0 * hi
                    ),
                );
            }
        }
    } else if let Some(m) = &l.mass_kg {
        let given = *m.get_ref();
        let off = (given - link.mass).abs() / link.mass;
        if off > GEOMETRY_MASS_TOLERANCE {
            warn(
                "link.mass_kg",
                Some(m),
                format!(
                    "{given} kg is {:.1} % off the geometry's {:.6} kg (section, material and \
                     hardware): is some hardware missing from [[link.hardware]], or a dimension \
                     slightly off?",
                    100.0 * off,
                    link.mass
                ),
            );
        }
    }
    let g = raw.gravity_m_per_s2.as_ref().map_or(9.81, |g| *g.get_ref());
    for (i, p) in payloads.iter().enumerate() {
        let at = raw.payload.get(i).map(|r| &r.mass_kg);
        let key = format!("payload[{i}].mass_kg");
        if link.mass > 0.0 && p.mass > HEAVY_PAYLOAD_RATIO * link.mass {
            warn(
                &key,
                at,
                format!(
                    "{} kg is {:.0} × the link's {} kg: possible, but check the units of the \
                     payload and of the link's mass",
                    p.mass,
                    p.mass / link.mass,
                    link.mass
                ),
            );
        }
        let sag = g * link.length * link.length * (p.mass / 3.0 + link.mass / 8.0)
            / link.flexural_rigidity;
        if sag > LARGE_SAG_RAD {
            warn(
                &key,
                at,
                format!(
                    "{} kg sags the link by about {:.1}° at the horizontal: the small-deflection \
                     model loses accuracy beyond ~{:.0}° (a stiffer link, or check EI)",
                    p.mass,
                    sag.to_degrees(),
                    LARGE_SAG_RAD.to_degrees()
                ),
            );
        }
    }
    let far = FAR_L1_FRACTION * link.length;
    let l1s = raw
        .compensator
        .iter()
        .map(|c| ("compensator.l1_m", &c.l1_m))
        .chain(raw.search.iter().map(|s| ("search.l1_max_m", &s.l1_max_m)));
    for (key, v) in l1s {
        let x = *v.get_ref();
        if x > far {
            warn(
                key,
                Some(v),
                format!(
                    "l1 = {x} m is {:.0} % of the link's {} m: the attachment point sits next \
                     to the tip and the payload; possible, but check the value (l1 is measured \
                     from the motor axis, in metres)",
                    100.0 * x / link.length,
                    link.length
                ),
            );
        }
    }
    out
}

fn validate_duty(
    src: &TomlSource,
    c: &Checker,
    r: Option<&RawDuty>,
) -> Result<(StrengthLimits, Option<usize>), InputError> {
    let mut s = StrengthLimits::default();
    let Some(r) = r else { return Ok((s, None)) };
    if let Some(v) = &r.required_cycles {
        s.required_cycles = c.in_range("duty.required_cycles", v, 1.0, 1e12)?;
    }
    if let Some(v) = &r.cycles_per_traverse {
        s.cycles_per_traverse = c.in_range("duty.cycles_per_traverse", v, 0.5, 1e6)?;
    }
    let fallback = match &r.fallback_material {
        None => None,
        Some(name) => {
            let table = MaterialTable::builtin();
            let m = table.lookup(name.get_ref()).ok_or_else(|| {
                let known: Vec<&str> = table.materials.iter().map(|m| m.name.as_str()).collect();
                src.error_at(
                    "duty.fallback_material",
                    name,
                    format!(
                        "\"{}\" is not in catalogs/materials.toml (one of: {})",
                        name.get_ref(),
                        known.join(", ")
                    ),
                )
            })?;
            table.materials.iter().position(|x| std::ptr::eq(x, m))
        }
    };
    Ok((s, fallback))
}

fn validate_payloads(
    src: &TomlSource,
    c: &Checker,
    raw: &[RawPayload],
) -> Result<Vec<Payload>, InputError> {
    if raw.is_empty() {
        return Err(src.error("payload", "at least one [[payload]] is needed"));
    }
    let tuned = raw.iter().filter(|p| p.tuned).count();
    if tuned != 1 {
        return Err(src.error(
            "payload",
            format!("exactly one payload must have `tuned = true` (found {tuned})"),
        ));
    }
    raw.iter()
        .enumerate()
        .map(|(i, p)| {
            let key = |k: &str| format!("payload[{i}].{k}");
            let weight = match &p.weight {
                Some(w) => c.non_negative(&key("weight"), w)?,
                None => f64::from(u8::from(p.tuned)),
            };
            let mass = c.non_negative(&key("mass_kg"), &p.mass_kg)?;
            if mass > MAX_PAYLOAD_KG {
                return Err(src.error_at(
                    &key("mass_kg"),
                    &p.mass_kg,
                    format!(
                        "{mass} kg is over {MAX_PAYLOAD_KG} kg: masses are in kg (grams given?)"
                    ),
                ));
            }
            Ok(Payload {
                mass,
                tuned: p.tuned,
                weight,
            })
        })
        .collect::<Result<Vec<_>, InputError>>()
        .and_then(|ps| {
            if ps.iter().all(|p| p.weight == 0.0) {
                Err(src.error("payload", "every payload weight is 0: nothing to optimise"))
            } else {
                Ok(ps)
            }
        })
}

fn validate_poses(src: &TomlSource, c: &Checker, p: &RawPoses) -> Result<PoseRange, InputError> {
    let from = c.in_range("poses.from_deg", &p.from_deg, 0.0, 360.0)?;
    let to = c.in_range("poses.to_deg", &p.to_deg, 0.0, 360.0)?;
    let step = c.positive("poses.step_deg", &p.step_deg)?;
    if to < from {
        return Err(src.error_at(
            "poses.to_deg",
            &p.to_deg,
            format!("the pose range is reversed: to_deg = {to} < from_deg = {from}"),
        ));
    }
    if from < 6.3 && to < 6.3 {
        return Err(src.error_at(
            "poses.to_deg",
            &p.to_deg,
            format!(
                "the pose range {from}°–{to}° lies below 6.3: angles are in degrees (radians \
                 given? {to} rad = {:.1}°)",
                to.to_degrees()
            ),
        ));
    }
    let poses = PoseRange {
        from_deg: from,
        to_deg: to,
        step_deg: step,
    };
    let count = (to - from) / step + 2.0;
    if count > MAX_POSES as f64 {
        return Err(src.error_at(
            "poses.step_deg",
            &p.step_deg,
            format!("gives {count:.0} poses, over the limit of {MAX_POSES}"),
        ));
    }
    Ok(poses)
}

fn validate_compensator(
    src: &TomlSource,
    c: &Checker,
    r: &RawCompensator,
    link: &Link,
    poses: &PoseRange,
    kind: MechanismKind,
) -> Result<CompensatorSpec, InputError> {
    let length = link.length;
    let l1 = length_in_range(c, "compensator.l1_m", &r.l1_m)?;
    if l1 >= length {
        return Err(src.error_at(
            "compensator.l1_m",
            &r.l1_m,
            format!("{l1} m is not on the link: must be < link.length_m = {length} m"),
        ));
    }
    if let Err(e) = link.check_masses_at(l1) {
        return Err(src.error_at("compensator.l1_m", &r.l1_m, e.to_string()));
    }
    let l_s = length_in_range(c, "compensator.l_s_m", &r.l_s_m)?;
    if l_s > length {
        return Err(src.error_at(
            "compensator.l_s_m",
            &r.l_s_m,
            format!(
                "the rope guide at {l_s} m is higher than the link is long ({length} m): a unit mistake (millimetres?)"
            ),
        ));
    }
    let anchor_x = match &r.anchor_x_m {
        Some(x) => {
            let x = c.finite("compensator.anchor_x_m", x)?;
            if x.abs() > length {
                return Err(src.error_at(
                    "compensator.anchor_x_m",
                    r.anchor_x_m.as_ref().expect("given"),
                    format!(
                        "the anchor {x} m off the vertical is farther than the link is long \
                         ({length} m): a unit mistake (millimetres?)"
                    ),
                ));
            }
            x
        }
        None => 0.0,
    };
    let is_part = r.part_number.is_some();
    let cable =
        match (&r.cable_m, kind) {
            (Some(v), MechanismKind::Direct) if is_part => {
                c.in_range("compensator.cable_m", v, 0.0, length)?
            }
            (Some(v), _) => return Err(src.error_at(
                "compensator.cable_m",
                v,
                "goes with catalog springs of `[mechanism] kind = \"direct\"` (their cable sets \
                 the pre-extension)",
            )),
            (None, _) => 0.0,
        };
    if let (Some(v), MechanismKind::Direct, true) = (&r.pre_extension_m, kind, is_part) {
        return Err(src.error_at(
            "compensator.pre_extension_m",
            v,
            "a direct catalog spring's pre-extension is set by the part, e = F_i/k − free length \
             − cable: give compensator.cable_m (0 without a cable) instead",
        ));
    }
    let pre_extension = match &r.pre_extension_m {
        Some(e) => c.finite("compensator.pre_extension_m", e)?,
        None => 0.0,
    };
    // The spring force is K (d + e) along the rope: d + e < 0 would push (MODEL.md, the real
    // mechanism). The sag is neglected here.
    let grid = poses.grid();
    let crit = crate::search::objective::rope_critical_poses(l_s, anchor_x, grid.start, grid.end);
    let (theta_min, d_min) = grid
        .iter()
        .chain(crit)
        .map(|th| {
            (
                th,
                crate::search::objective::rope_rigid(l1, l_s, anchor_x, th),
            )
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a pose grid has a pose");
    if d_min + pre_extension < 0.0 {
        let v = r.pre_extension_m.as_ref().expect("negative e is given");
        return Err(src.error_at(
            "compensator.pre_extension_m",
            v,
            format!(
                "the rope would push: d + e = {:.4} m < 0 at θm = {:.1}° (rope length d = {d_min:.4} m there); e must be ≥ −{d_min:.4} m",
                d_min + pre_extension,
                theta_min.to_degrees()
            ),
        ));
    }
    if pre_extension != 0.0 && d_min < 1e-6 {
        return Err(src.error_at(
            "compensator.l_s_m",
            &r.l_s_m,
            format!(
                "l1 = l_s = {l1} m: the rope length is 0 at θm = {:.1}°, where the direction of the spring force K·e is undefined; move the rope guide or the attachment, or set pre_extension_m = 0",
                theta_min.to_degrees()
            ),
        ));
    }
    let stiffness = match (&r.stiffness_total_n_per_m, &r.part_number) {
        (Some(k), None) => {
            for (key, v) in [
                ("springs_per_side", &r.springs_per_side),
                ("sides", &r.sides),
            ] {
                if let Some(v) = v {
                    return Err(src.error_at(
                        &format!("compensator.{key}"),
                        v,
                        "goes with part_number, not with stiffness_total_n_per_m",
                    ));
                }
            }
            StiffnessSpec::Total(c.positive("compensator.stiffness_total_n_per_m", k)?)
        }
        (None, Some(part)) => StiffnessSpec::Part {
            vendor: r.vendor.clone(),
            part_number: part.get_ref().clone(),
            count: SpringCount {
                per_side: match &r.springs_per_side {
                    Some(n) => c.positive_int("compensator.springs_per_side", n)?,
                    None => 1,
                },
                sides: match &r.sides {
                    Some(n) => c.positive_int("compensator.sides", n)?,
                    None => 2,
                },
            },
        },
        (Some(k), Some(_)) => {
            return Err(src.error_at(
                "compensator.stiffness_total_n_per_m",
                k,
                "give either stiffness_total_n_per_m or part_number, not both",
            ))
        }
        (None, None) => {
            return Err(src.error(
                "compensator.stiffness_total_n_per_m",
                "missing: give stiffness_total_n_per_m or part_number",
            ))
        }
    };
    Ok(CompensatorSpec {
        stiffness,
        kind,
        l1,
        l_s,
        anchor_x,
        pre_extension,
        cable,
    })
}

fn validate_search(
    src: &TomlSource,
    c: &Checker,
    r: &RawSearch,
    link: &Link,
    poses: &PoseRange,
    kind: MechanismKind,
) -> Result<SearchSpec, InputError> {
    let length = link.length;
    let l1 = (
        length_in_range(c, "search.l1_min_m", &r.l1_min_m)?,
        length_in_range(c, "search.l1_max_m", &r.l1_max_m)?,
    );
    if l1.1 < l1.0 {
        return Err(src.error_at(
            "search.l1_max_m",
            &r.l1_max_m,
            "the l1 range is empty: l1_max_m < l1_min_m",
        ));
    }
    if l1.1 >= length {
        return Err(src.error_at(
            "search.l1_max_m",
            &r.l1_max_m,
            format!("must be < link.length_m = {length} m"),
        ));
    }
    for (key, v, x) in [
        ("search.l1_min_m", &r.l1_min_m, l1.0),
        ("search.l1_max_m", &r.l1_max_m, l1.1),
    ] {
        if x < length {
            if let Err(e) = link.check_masses_at(x) {
                return Err(src.error_at(key, v, e.to_string()));
            }
        }
    }
    let l_s = (
        length_in_range(c, "search.l_s_min_m", &r.l_s_min_m)?,
        length_in_range(c, "search.l_s_max_m", &r.l_s_max_m)?,
    );
    if l_s.1 > length {
        return Err(src.error_at(
            "search.l_s_max_m",
            &r.l_s_max_m,
            format!(
                "a rope guide at {} m is higher than the link is long ({length} m): a unit mistake (millimetres?)",
                l_s.1
            ),
        ));
    }
    if l_s.1 < l_s.0 {
        return Err(src.error_at(
            "search.l_s_max_m",
            &r.l_s_max_m,
            "the l_s range is empty: l_s_max_m < l_s_min_m",
        ));
    }
    let per_side = (
        c.positive_int("search.springs_per_side_min", &r.springs_per_side_min)?,
        c.positive_int("search.springs_per_side_max", &r.springs_per_side_max)?,
    );
    if per_side.1 < per_side.0 {
        return Err(src.error_at(
            "search.springs_per_side_max",
            &r.springs_per_side_max,
            "the spring-count range is empty: springs_per_side_max < springs_per_side_min",
        ));
    }
    if per_side.1 > 50 {
        return Err(src.error_at(
            "search.springs_per_side_max",
            &r.springs_per_side_max,
            "must be ≤ 50",
        ));
    }
    let sides = c.positive_int("search.sides", &r.sides)?;
    if sides > 8 {
        return Err(src.error_at("search.sides", &r.sides, "must be ≤ 8"));
    }
    let (rod_height_limit, hardware_allowance) = match kind {
        MechanismKind::RopeOverGuide => {
            let missing = |key: &str| {
                src.error(
                    key,
                    "missing: the rope_over_guide mechanism needs the rod (set it, or `[mechanism] \
                     kind = \"direct\"` for springs spanning anchor and attachment)",
                )
            };
            let h = r
                .rod_height_limit_m
                .as_ref()
                .ok_or_else(|| missing("search.rod_height_limit_m"))?;
            let w = r
                .hardware_allowance_m
                .as_ref()
                .ok_or_else(|| missing("search.hardware_allowance_m"))?;
            let rod_height_limit = length_in_range(c, "search.rod_height_limit_m", h)?;
            let hardware_allowance = c.non_negative("search.hardware_allowance_m", w)?;
            if rod_height_limit <= l_s.0 + hardware_allowance {
                return Err(src.error_at(
                    "search.rod_height_limit_m",
                    h,
                    format!(
                        "the rod ({rod_height_limit} m) does not reach above the lowest rope guide \
                         plus the hardware allowance ({} m): no room for a spring",
                        l_s.0 + hardware_allowance
                    ),
                ));
            }
            (rod_height_limit, hardware_allowance)
        }
        // Accepted and ignored (a warning says so): no rod.
        MechanismKind::Direct => (f64::INFINITY, 0.0),
    };
    let anchor_x = validate_anchor_x(src, c, r, link, poses, kind, l_s)?;
    let cable_max = match (&r.cable_max_m, kind) {
        (Some(v), MechanismKind::Direct) => c.in_range("search.cable_max_m", v, 0.0, length)?,
        (Some(v), MechanismKind::RopeOverGuide) => {
            return Err(src.error_at(
                "search.cable_max_m",
                v,
                "goes with `[mechanism] kind = \"direct\"`: the rope over the guide is cut to \
                 length anyway",
            ))
        }
        (None, _) => 0.0,
    };
    let independent_geometry = r
        .independent_geometry
        .as_ref()
        .is_some_and(|v| *v.get_ref());
    if let (true, Some(v)) = (independent_geometry, &r.independent_geometry) {
        if per_side.1 != 2 {
            return Err(src.error_at(
                "search.independent_geometry",
                v,
                format!(
                    "places two springs per side independently: needs springs_per_side_max = 2 \
                     (got {})",
                    per_side.1
                ),
            ));
        }
        if r.rank_by.as_ref().is_none_or(|k| k.get_ref() != "nominal") {
            return Err(src.error_at(
                "search.independent_geometry",
                v,
                "the tuning at assembly is not modelled for independently placed springs: set \
                 search.rank_by = \"nominal\"",
            ));
        }
    }
    let slack_margin = match &r.slack_margin_m {
        Some(v) => c.non_negative("search.slack_margin_m", v)?,
        None => 0.005,
    };
    for (key, v, to) in [
        (
            "search.assembly_tolerance_m",
            &r.assembly_tolerance_m,
            "tolerances.position_m",
        ),
        (
            "search.rate_tolerance_percent",
            &r.rate_tolerance_percent,
            "tolerances.rate_percent",
        ),
    ] {
        if let Some(v) = v {
            return Err(src.error_at(
                key,
                v,
                format!("this key moved: set `{to}` in a [tolerances] table instead"),
            ));
        }
    }
    let rank_by = match &r.rank_by {
        None => RankBy::default(),
        Some(o) => match o.get_ref().as_str() {
            "tuned" => RankBy::Tuned,
            "nominal" => RankBy::Nominal,
            other => {
                return Err(src.error_at(
                    "search.rank_by",
                    o,
                    format!("must be \"tuned\" or \"nominal\" (got \"{other}\")"),
                ))
            }
        },
    };
    let target_residual_nm = r
        .target_residual_nm
        .as_ref()
        .map(|v| c.positive("search.target_residual_nm", v))
        .transpose()?;
    let yield_builds = match &r.yield_builds {
        Some(v) => {
            let n = c.positive_int("search.yield_builds", v)?;
            if n > 1_000_000 {
                return Err(src.error_at("search.yield_builds", v, "must be ≤ 1,000,000"));
            }
            n
        }
        None => SearchConfig::default().yield_builds,
    };
    let objective = match &r.objective {
        None => Objective::Max,
        Some(o) => match o.get_ref().as_str() {
            "max" => Objective::Max,
            "rms" => Objective::Rms,
            other => {
                return Err(src.error_at(
                    "search.objective",
                    o,
                    format!("must be \"max\" or \"rms\" (got \"{other}\")"),
                ))
            }
        },
    };
    let top = match &r.top {
        Some(t) => c.positive_int("search.top", t)?,
        None => 20,
    };
    Ok(SearchSpec {
        bounds: SearchBounds {
            l1,
            l_s,
            springs_per_side: per_side,
            sides,
            kind,
            anchor_x,
            cable_max,
            independent_geometry,
        },
        rod: RodLimits {
            height_limit: rod_height_limit,
            hardware_allowance,
            slack_margin,
        },
        objective,
        rank_by,
        target_residual_nm,
        yield_builds,
        top,
        min_static_safety_factor: r
            .min_static_safety_factor
            .as_ref()
            .map(|v| c.in_range("search.min_static_safety_factor", v, 0.0, 100.0))
            .transpose()?,
        min_fatigue_safety_factor: r
            .min_fatigue_safety_factor
            .as_ref()
            .map(|v| c.in_range("search.min_fatigue_safety_factor", v, 0.0, 100.0))
            .transpose()?,
    })
}

/// `search.anchor_x_min_m`, `anchor_x_max_m` (default 0): a range, within a link length of the
/// axis; for the direct kind no anchor in the bounds may lie where the link sweeps.
fn validate_anchor_x(
    src: &TomlSource,
    c: &Checker,
    r: &RawSearch,
    link: &Link,
    poses: &PoseRange,
    kind: MechanismKind,
    l_s: (f64, f64),
) -> Result<(f64, f64), InputError> {
    let length = link.length;
    let mut x = [0.0, 0.0];
    for (i, (key, v)) in [
        ("search.anchor_x_min_m", &r.anchor_x_min_m),
        ("search.anchor_x_max_m", &r.anchor_x_max_m),
    ]
    .into_iter()
    .enumerate()
    {
        if let Some(v) = v {
            x[i] = c.finite(key, v)?;
            if x[i].abs() > length {
                return Err(src.error_at(
                    key,
                    v,
                    format!(
                        "an anchor {} m off the vertical is farther than the link is long \
                         ({length} m): a unit mistake (millimetres?)",
                        x[i]
                    ),
                ));
            }
        }
    }
    if x[1] < x[0] {
        let msg = "the anchor-offset range is empty: anchor_x_max_m < anchor_x_min_m";
        return Err(match &r.anchor_x_max_m {
            Some(v) => src.error_at("search.anchor_x_max_m", v, msg),
            None => src.error("search.anchor_x_max_m", msg),
        });
    }
    if kind == MechanismKind::Direct {
        if let Some((ax, ay)) = anchor_on_link_path(link.length, poses, l_s, (x[0], x[1])) {
            let msg = format!(
                "the anchor bounds let A sit at ({ax:.3}, {ay:.3}) m, where the link sweeps \
                 (radius {length} m, θm {}° to {}°): the link would hit the anchor; move the \
                 anchor range (search.anchor_x_min_m/max_m, l_s_min_m/max_m) out of the pose range",
                poses.from_deg, poses.to_deg
            );
            // Name the anchor-offset key the file sets, else the anchor height's.
            return Err(match (&r.anchor_x_min_m, &r.anchor_x_max_m) {
                (Some(v), _) => src.error_at("search.anchor_x_min_m", v, msg),
                (None, Some(v)) => src.error_at("search.anchor_x_max_m", v, msg),
                (None, None) => src.error_at("search.l_s_min_m", &r.l_s_min_m, msg),
            });
        }
    }
    Ok((x[0], x[1]))
}

/// A point of the anchor box (x_A × l_s) inside the sector the link sweeps over the pose range
/// (radius the link's length), if any: sampled on a 65 × 65 grid over the box.
fn anchor_on_link_path(
    length: f64,
    poses: &PoseRange,
    l_s: (f64, f64),
    x: (f64, f64),
) -> Option<(f64, f64)> {
    use std::f64::consts::TAU;
    let (from, to) = (poses.from_deg.to_radians(), poses.to_deg.to_radians());
    let on_path = |(px, py): (f64, f64)| {
        let r = px.hypot(py);
        if r > length || r == 0.0 {
            return false;
        }
        let a = py.atan2(px);
        let k = ((from - a) / TAU).ceil();
        a + k * TAU <= to
    };
    let n = 64;
    (0..=n)
        .flat_map(|i| {
            let t = i as f64 / n as f64;
            let xi = x.0 + t * (x.1 - x.0);
            (0..=n).map(move |j| {
                let u = j as f64 / n as f64;
                (xi, l_s.0 + u * (l_s.1 - l_s.0))
            })
        })
        .find(|&p| on_path(p))
}

fn validate_move(
    src: &TomlSource,
    c: &Checker,
    r: &RawMove,
    i: usize,
    poses: &PoseRange,
) -> Result<Move, InputError> {
    let key = |k: &str| format!("move[{i}].{k}");
    let from = c.finite(&key("from_deg"), &r.from_deg)?;
    let to = c.finite(&key("to_deg"), &r.to_deg)?;
    for (k, v, x) in [("from_deg", &r.from_deg, from), ("to_deg", &r.to_deg, to)] {
        if x < poses.from_deg || x > poses.to_deg {
            return Err(src.error_at(
                &key(k),
                v,
                format!(
                    "{x}° is outside the pose range {}°–{}°",
                    poses.from_deg, poses.to_deg
                ),
            ));
        }
    }
    let hold = match &r.hold_s {
        Some(h) => c.in_range(&key("hold_s"), h, 0.0, MAX_DURATION_S)?,
        None => 0.0,
    };
    let name = r.profile.as_ref().map_or("poly7", |p| p.get_ref().as_str());
    let bounds = [
        ("max_velocity_deg_per_s", &r.max_velocity_deg_per_s),
        (
            "max_acceleration_deg_per_s2",
            &r.max_acceleration_deg_per_s2,
        ),
        ("max_jerk_deg_per_s3", &r.max_jerk_deg_per_s3),
        ("max_snap_deg_per_s4", &r.max_snap_deg_per_s4),
    ];
    let profile = match name {
        "poly7" | "quintic" => {
            if let Some((k, Some(v))) = bounds.iter().find(|(_, v)| v.is_some()) {
                return Err(src.error_at(
                    &key(k),
                    v,
                    format!("goes with profile = \"snap_limited\", not \"{name}\""),
                ));
            }
            let duration = match &r.duration_s {
                Some(d) => {
                    let t = c.positive(&key("duration_s"), d)?;
                    if t > MAX_DURATION_S {
                        return Err(src.error_at(
                            &key("duration_s"),
                            d,
                            format!("{t} s is over the {MAX_DURATION_S} s limit"),
                        ));
                    }
                    t
                }
                None => {
                    return Err(src.error(
                        &key("duration_s"),
                        format!("missing: profile \"{name}\" needs a duration"),
                    ))
                }
            };
            if name == "poly7" {
                Profile::Poly7 { duration }
            } else {
                Profile::Quintic { duration }
            }
        }
        "snap_limited" => {
            if let Some(d) = &r.duration_s {
                return Err(src.error_at(
                    &key("duration_s"),
                    d,
                    "the snap-limited profile takes bounds, not a duration",
                ));
            }
            let mut b = [0.0; 4];
            for (slot, (k, v)) in b.iter_mut().zip(bounds.iter()) {
                *slot = match v {
                    Some(v) => c.positive(&key(k), v)?.to_radians(),
                    None => {
                        return Err(src.error(
                            &key(k),
                            "missing: the snap-limited profile needs all four bounds",
                        ))
                    }
                };
            }
            let bounds = SnapBounds {
                velocity: b[0],
                acceleration: b[1],
                jerk: b[2],
                snap: b[3],
            };
            // Positive bounds always give a profile; refuse those giving an absurd one.
            if let Err(e) = SnapLimited::new((to - from).to_radians(), bounds) {
                let v = r.profile.as_ref().expect("snap_limited is named");
                return Err(src.error_at(&key("profile"), v, e.to_string()));
            }
            Profile::SnapLimited {
                velocity: b[0],
                acceleration: b[1],
                jerk: b[2],
                snap: b[3],
            }
        }
        other => {
            let v = r.profile.as_ref().expect("a named profile");
            return Err(src.error_at(
                &key("profile"),
                v,
                format!("must be \"poly7\", \"quintic\" or \"snap_limited\" (got \"{other}\")"),
            ));
        }
    };
    Ok(Move {
        from: from.to_radians(),
        to: to.to_radians(),
        profile,
        hold,
    })
}

fn validate_simulation(
    c: &Checker,
    r: Option<&RawSimulation>,
) -> Result<SimulationSettings, InputError> {
    let mut s = SimulationSettings::default();
    let Some(r) = r else { return Ok(s) };
    if let Some(v) = &r.relative_tolerance {
        s.relative_tolerance = c.in_range("simulation.relative_tolerance", v, 1e-14, 1e-2)?;
    }
    if let Some(v) = &r.absolute_tolerance {
        s.absolute_tolerance = c.in_range("simulation.absolute_tolerance", v, 1e-16, 1e-2)?;
    }
    if let Some(v) = &r.output_step_s {
        s.output_step = c.in_range("simulation.output_step_s", v, 1e-5, 10.0)?;
    }
    Ok(s)
}

/// `a/b/../c` → `a/c` without touching the file system (for paths shown to people).
fn lexically_normal(p: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

/// Link lengths, section dimensions and geometry bounds outside [`MIN_LENGTH_M`, `MAX_LENGTH_M`]
/// are unit mistakes (millimetres for metres, or the reverse).
pub const MAX_LENGTH_M: f64 = 20.0;
/// See [`MAX_LENGTH_M`].
pub const MIN_LENGTH_M: f64 = 1e-3;
/// A first frequency (motor clamped, tuned payload) outside this band (Hz) means EI is in the
/// wrong unit.
pub const FIRST_FREQUENCY_BAND_HZ: (f64, f64) = (0.05, 1000.0);
/// The largest static sag (chord angle, rad, cantilever at the horizontal) a payload may cause.
pub const MAX_SAG_RAD: f64 = 0.35;
/// Payloads above this (kg) are unit mistakes (grams for kilograms).
pub const MAX_PAYLOAD_KG: f64 = 1000.0;

/// A length in metres inside [`MIN_LENGTH_M`, `MAX_LENGTH_M`], or the likely unit mistake.
fn length_in_range(c: &Checker, key: &str, v: &S<f64>) -> Result<f64, InputError> {
    let x = c.positive(key, v)?;
    if x > MAX_LENGTH_M {
        Err(c.src.error_at(
            key,
            v,
            format!("{x} m is over {MAX_LENGTH_M} m: lengths are in metres (millimetres given?)"),
        ))
    } else if x < MIN_LENGTH_M {
        Err(c.src.error_at(
            key,
            v,
            format!("{x} m is under 1 mm: lengths are in metres (kilometres given?)"),
        ))
    } else {
        Ok(x)
    }
}

/// The closest of `names` to `got`, for "did you mean".
fn did_you_mean(got: &str, names: &[&str]) -> String {
    names
        .iter()
        .map(|n| (strsim::jaro_winkler(got, n), *n))
        .filter(|(score, _)| *score > 0.7)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(String::new(), |(_, n)| format!("; did you mean \"{n}\"?"))
}

const IDENTIFIED_KEYS: [&str; 6] = [
    "flexural_rigidity_n_m2",
    "inertial_mass_base_kg",
    "inertial_mass_tip_kg",
    "gravitational_mass_base_kg",
    "gravitational_mass_tip_kg",
    "masses_identified_at_l1_m",
];

fn identified_values(l: &RawLink) -> [&Option<S<f64>>; 6] {
    [
        &l.flexural_rigidity_n_m2,
        &l.inertial_mass_base_kg,
        &l.inertial_mass_tip_kg,
        &l.gravitational_mass_base_kg,
        &l.gravitational_mass_tip_kg,
        &l.masses_identified_at_l1_m,
    ]
}

/// The `[link]` table: identified (EI and four masses) or from its geometry (section, material,
/// hardware), with the plausibility checks of designs/README.md.
fn validate_link(
    src: &TomlSource,
    c: &Checker,
    l: &RawLink,
    tuned: f64,
    gravity: f64,
) -> Result<Link, InputError> {
    let length = length_in_range(c, "link.length_m", &l.length_m)?;
    let link = match &l.section {
        Some(section) => validate_geometric_link(src, c, l, section, length, tuned, gravity)?,
        None => validate_identified_link(src, c, l, length)?,
    };
    // EI in the wrong unit shows as an absurd first frequency.
    let f1 = first_frequency_hz(&link, tuned);
    if let Some(f1) = f1 {
        let (lo, hi) = FIRST_FREQUENCY_BAND_HZ;
        if !(lo..=hi).contains(&f1) {
            let hint = if f1 > hi {
                "over 1 kHz: is EI in N·mm² (it is in N·m²), or the mass in tonnes?"
            } else {
                "under 0.05 Hz: is EI in kN·m² or N·cm² (it is in N·m²), or the mass in grams?"
            };
            let (key, value) = match (&l.flexural_rigidity_n_m2, &l.youngs_modulus_pa) {
                (Some(v), _) => ("link.flexural_rigidity_n_m2", v),
                (None, Some(v)) => ("link.youngs_modulus_pa", v),
                _ => ("link.length_m", &l.length_m),
            };
            return Err(src.error_at(
                key,
                value,
                format!(
                    "EI = {:.6e} N·m² gives a first frequency of {f1:.4} Hz with the tuned {tuned} kg \
                     payload (motor clamped), {hint}",
                    link.flexural_rigidity
                ),
            ));
        }
    }
    Ok(link)
}

fn validate_identified_link(
    src: &TomlSource,
    c: &Checker,
    l: &RawLink,
    length: f64,
) -> Result<Link, InputError> {
    for (key, v) in [
        ("outer_diameter_m", &l.outer_diameter_m),
        ("wall_m", &l.wall_m),
        ("width_m", &l.width_m),
        ("height_m", &l.height_m),
        ("youngs_modulus_pa", &l.youngs_modulus_pa),
        ("density_kg_per_m3", &l.density_kg_per_m3),
    ] {
        if let Some(v) = v {
            return Err(src.error_at(
                &format!("link.{key}"),
                v,
                "goes with `section` (a link from its geometry), and there is no `section`",
            ));
        }
    }
    if let Some(m) = &l.material {
        return Err(src.error_at(
            "link.material",
            m,
            "goes with `section` (a link from its geometry), and there is no `section`",
        ));
    }
    if !l.hardware.is_empty() {
        return Err(src.error(
            "link.hardware",
            "goes with `section` (a link from its geometry); identified masses include the hardware",
        ));
    }
    let need = |key: &str, v: &Option<S<f64>>| -> Result<f64, InputError> {
        let full = format!("link.{key}");
        match v {
            Some(v) => c.positive(&full, v),
            None => Err(src.error(
                &full,
                "missing: give EI and the four lumped masses, or describe the link by \
                 `section` and `material` (designs/README.md)",
            )),
        }
    };
    let ei = need("flexural_rigidity_n_m2", &l.flexural_rigidity_n_m2)?;
    let mass = need("mass_kg", &l.mass_kg)?;
    let v = identified_values(l);
    let m = IdentifiedMasses {
        m_la1: need(IDENTIFIED_KEYS[1], v[1])?,
        m_la2: need(IDENTIFIED_KEYS[2], v[2])?,
        m_lg1: need(IDENTIFIED_KEYS[3], v[3])?,
        m_lg2: need(IDENTIFIED_KEYS[4], v[4])?,
        l1_ref: need(IDENTIFIED_KEYS[5], v[5])?,
    };
    if m.l1_ref >= length {
        return Err(src.error_at(
            "link.masses_identified_at_l1_m",
            v[5].as_ref().expect("given"),
            format!("must be < link.length_m = {length} m"),
        ));
    }
    // The lumped masses must fit the link mass: each is a moment of the mass distribution
    // divided by the matching power of a length the distribution lies within (MODEL.md, (G6)–(G9)).
    for (i, x) in [m.m_la1, m.m_la2, m.m_lg1, m.m_lg2].into_iter().enumerate() {
        if x > mass * (1.0 + 1e-9) {
            let key = format!("link.{}", IDENTIFIED_KEYS[i + 1]);
            return Err(src.error_at(
                &key,
                v[i + 1].as_ref().expect("given"),
                format!(
                    "{x} kg is more than the whole link, mass_kg = {mass} kg: a lumped mass is a \
                     moment of the link's mass divided by a length it lies within, so at most \
                     the link mass (is mass_kg in the wrong unit, or this mass?)"
                ),
            ));
        }
    }
    if mass > 100.0 * m.m_lg1.max(m.m_la1) {
        return Err(src.error_at(
            "link.mass_kg",
            l.mass_kg.as_ref().expect("given"),
            format!(
                "{mass} kg is over 100 × the gravitational mass m_lg1 = {} kg: the lumped masses \
                 don't fit the link mass (is mass_kg in grams?)",
                m.m_lg1
            ),
        ));
    }
    Ok(Link::identified(length, ei, mass, m))
}

fn validate_geometric_link(
    src: &TomlSource,
    c: &Checker,
    l: &RawLink,
    section_name: &S<String>,
    length: f64,
    tuned: f64,
    gravity: f64,
) -> Result<Link, InputError> {
    let shape = section_name.get_ref().as_str();
    if !["tube", "rectangle", "rod"].contains(&shape) {
        return Err(src.error_at(
            "link.section",
            section_name,
            format!(
                "must be \"tube\", \"rectangle\" or \"rod\" (got \"{shape}\"){}",
                did_you_mean(shape, &["tube", "rectangle", "rod"])
            ),
        ));
    }
    for (key, v) in IDENTIFIED_KEYS.iter().zip(identified_values(l)) {
        if let Some(v) = v {
            return Err(src.error_at(
                &format!("link.{key}"),
                v,
                "goes with identified masses, not with `section` (the link from its geometry \
                 computes EI and the lumped masses)",
            ));
        }
    }
    let dim = |key: &str, v: &Option<S<f64>>, shape: &str| -> Result<f64, InputError> {
        let full = format!("link.{key}");
        match v {
            Some(v) => length_in_range(c, &full, v),
            None => Err(src.error_at(
                &full,
                section_name,
                format!("missing: section = \"{shape}\" needs `{key}`"),
            )),
        }
    };
    let forbid = |key: &str, v: &Option<S<f64>>, shape: &str| -> Result<(), InputError> {
        match v {
            Some(v) => Err(src.error_at(
                &format!("link.{key}"),
                v,
                format!("does not go with section = \"{shape}\""),
            )),
            None => Ok(()),
        }
    };
    let section = match shape {
        "tube" => {
            forbid("width_m", &l.width_m, shape)?;
            forbid("height_m", &l.height_m, shape)?;
            Section::Tube {
                outer_diameter: dim("outer_diameter_m", &l.outer_diameter_m, shape)?,
                wall: c.positive(
                    "link.wall_m",
                    l.wall_m.as_ref().ok_or_else(|| {
                        src.error_at(
                            "link.wall_m",
                            section_name,
                            "missing: a tube needs `wall_m`",
                        )
                    })?,
                )?,
            }
        }
        "rectangle" => {
            forbid("outer_diameter_m", &l.outer_diameter_m, shape)?;
            Section::Rectangle {
                width: dim("width_m", &l.width_m, shape)?,
                height: dim("height_m", &l.height_m, shape)?,
                wall: l
                    .wall_m
                    .as_ref()
                    .map(|w| c.positive("link.wall_m", w))
                    .transpose()?,
            }
        }
        "rod" => {
            forbid("width_m", &l.width_m, shape)?;
            forbid("height_m", &l.height_m, shape)?;
            forbid("wall_m", &l.wall_m, shape)?;
            Section::Rod {
                outer_diameter: dim("outer_diameter_m", &l.outer_diameter_m, shape)?,
            }
        }
        other => {
            return Err(src.error_at(
                "link.section",
                section_name,
                format!(
                    "must be \"tube\", \"rectangle\" or \"rod\" (got \"{other}\"){}",
                    did_you_mean(other, &["tube", "rectangle", "rod"])
                ),
            ))
        }
    };
    let material = match (&l.material, &l.youngs_modulus_pa, &l.density_kg_per_m3) {
        (Some(name), None, None) => match name.get_ref().parse::<NamedMaterial>() {
            Ok(m) => Material::Named(m),
            Err(_) => {
                return Err(src.error_at(
                    "link.material",
                    name,
                    format!(
                        "unknown material \"{}\": the built-ins are \"aluminium-6061-t6\" and \
                         \"steel\"; give youngs_modulus_pa and density_kg_per_m3 for another{}",
                        name.get_ref(),
                        did_you_mean(name.get_ref(), &["aluminium-6061-t6", "steel"])
                    ),
                ))
            }
        },
        (None, Some(e), Some(rho)) => {
            let e_pa = c.positive("link.youngs_modulus_pa", e)?;
            if !(1e8..=1.5e12).contains(&e_pa) {
                return Err(src.error_at(
                    "link.youngs_modulus_pa",
                    e,
                    format!(
                        "{e_pa} Pa is outside 0.1–1500 GPa: E is in pascals (GPa or MPa given?)"
                    ),
                ));
            }
            let rho_v = c.positive("link.density_kg_per_m3", rho)?;
            if !(10.0..=25_000.0).contains(&rho_v) {
                return Err(src.error_at(
                    "link.density_kg_per_m3",
                    rho,
                    format!(
                        "{rho_v} kg/m³ is outside 10–25,000 kg/m³: ρ is in kg/m³ (g/cm³ given?)"
                    ),
                ));
            }
            Material::Custom {
                youngs_modulus: e_pa,
                density: rho_v,
            }
        }
        (Some(name), _, _) => {
            return Err(src.error_at(
                "link.material",
                name,
                "give either `material` or youngs_modulus_pa and density_kg_per_m3, not both",
            ))
        }
        _ => {
            return Err(src.error_at(
                "link.material",
                section_name,
                "missing: give `material` (\"aluminium-6061-t6\" or \"steel\") or both \
                 youngs_modulus_pa and density_kg_per_m3",
            ))
        }
    };
    let mut hardware = Vec::with_capacity(l.hardware.len());
    for (i, h) in l.hardware.iter().enumerate() {
        let key = |k: &str| format!("link.hardware[{i}].{k}");
        let mass = c.non_negative(&key("mass_kg"), &h.mass_kg)?;
        if mass > MAX_PAYLOAD_KG {
            return Err(src.error_at(
                &key("mass_kg"),
                &h.mass_kg,
                format!("{mass} kg is over {MAX_PAYLOAD_KG} kg: masses are in kg (grams given?)"),
            ));
        }
        let at = c.positive(&key("at_m"), &h.at_m)?;
        if at > length {
            return Err(src.error_at(
                &key("at_m"),
                &h.at_m,
                format!("{at} m is beyond the tip: must be in (0, link.length_m = {length} m]"),
            ));
        }
        hardware.push(PointMass {
            mass_kg: mass,
            at_m: at,
        });
    }
    let geometry = LinkGeometry {
        length,
        beam: Beam::Section { section, material },
        hardware,
    };
    let link = Link::from_geometry(geometry, tuned, gravity).map_err(|e| {
        let key = match e {
            GeometryError::WallTooThick { .. } => "link.wall_m",
            _ => "link.section",
        };
        match (key, &l.wall_m) {
            ("link.wall_m", Some(w)) => src.error_at(key, w, e.to_string()),
            _ => src.error_at(key, section_name, e.to_string()),
        }
    })?;
    if let Some(m) = &l.mass_kg {
        let given = c.positive("link.mass_kg", m)?;
        if (given - link.mass).abs() > 0.1 * link.mass {
            return Err(src.error_at(
                "link.mass_kg",
                m,
                format!(
                    "{given} kg does not fit the geometry, which gives {:.6} kg (section, material \
                     and hardware): is mass_kg in grams, or a dimension in the wrong unit?",
                    link.mass
                ),
            ));
        }
    }
    Ok(link)
}
