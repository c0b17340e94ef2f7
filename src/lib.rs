//! gravcomp: design spring-based passive gravity compensators for flexible robot links, and
//! check each design with the flexible lumped-mass model before anyone buys a spring.
//!
//! The modules are layered, each depending only on those listed before it:
//! [`error`] → [`output`] (atomic files) → [`plots`] (drawing over plain data) → [`model`] (the
//! physics of MODEL.md) → [`tomlfile`], [`design`] (the input files) → [`evaluate`] (statics
//! reports) → [`cli`] (a thin command line).

pub mod cli;
pub mod design;
pub mod error;
pub mod evaluate;
pub mod model;
pub mod output;
pub mod plots;
pub mod tomlfile;
