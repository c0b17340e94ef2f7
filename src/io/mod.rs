//! Files in and out: the design file → [`Study`](crate::study::Study), spring catalogs, measured
//! runs, `ranked.json` read back, and atomic output writes.

pub mod catalog;
pub mod design;
pub mod identify;
pub mod measured;
pub mod output;
pub mod ranked;
pub mod toml;
pub mod tune;
