//! gravcomp: design spring-based passive gravity compensators for flexible robot links, and
//! check each design with the flexible lumped-mass model before anyone buys a spring.
//!
//! The modules are layered, each depending only on those listed before it:
//! [`error`] → [`output`] (atomic files, JSON) → [`plots`] (drawing over plain data) →
//! [`model`] (the physics of MODEL.md) → [`mechanism`] (real springs) → [`tomlfile`],
//! [`catalog`], [`design`] (the input files) → [`evaluate`] (statics reports) → [`search`] (the
//! sweep), [`dynamics`] (trajectories, simulation, the dynamic check, validation) →
//! [`ranking`] (the sweep's best designs through the dynamic check) → [`report`] (tables, JSON,
//! CSV, report.md) → [`cli`] (a thin command line, one file per command).

pub mod catalog;
pub mod cli;
pub mod design;
pub mod dynamics;
pub mod error;
pub mod evaluate;
pub mod mechanism;
pub mod model;
pub mod output;
pub mod plots;
pub mod ranking;
pub mod report;
pub mod search;
pub mod tomlfile;
