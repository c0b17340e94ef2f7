//! gravcomp: design spring-based passive gravity compensators for flexible robot links, and
//! check each design with the flexible lumped-mass model before anyone buys a spring.
//!
//! The modules are layered, each depending only on those listed before it:
//! [`error`] → [`model`] (the physics of MODEL.md) → [`tomlfile`], [`design`] (the input
//! files) → [`evaluate`] (statics reports), [`dynamics`] (simulation and the dynamic check)
//! → [`output`] → [`cli`] (a thin command line; `dynamics::commands` holds its `simulate`
//! and `validate` handlers).

pub mod catalog;
pub mod cli;
pub mod design;
pub mod dynamics;
pub mod error;
pub mod evaluate;
pub mod mechanism;
pub mod model;
pub mod output;
pub mod tomlfile;
