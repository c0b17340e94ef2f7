//! The flexible-link model of MODEL.md: link coefficients, the spring force, the implicit loop
//! (statics and dynamics), the natural frequency and the estimators.

pub mod angle;
pub mod arm;
pub mod estimators;
pub mod loop_solve;
pub mod spring;
pub mod statics;

pub use arm::Arm;
pub use estimators::Estimate;
pub use loop_solve::{LoopState, NoConvergence};
pub use spring::Spring;
