//! # drillcal
//!
//! Reference-free calibration of directional-drilling sensor modules (a 3-axis
//! accelerometer and a 3-axis magnetometer) on a 3-axis positioning table, after
//! Gheorghe & Bodea, "Practical optimization of reference-free calibration methods".
//!
//! - [`profile`]: sensitivities, optimal and common table orientations (midpoint rule),
//!   dilution, orientation lists and their time;
//! - [`calibrate`]: the three steps (sensor frame, Z-axis, X-axis alignment) with
//!   uncertainties and the quality report;
//! - [`simulate`]: a module with known errors, read over a profile;
//! - after the calibration: [`calfile`] reads a calibration file back, [`apply`] corrects
//!   later readings and checks them against the reference field, [`compare`] shows a
//!   module's drift between two calibrations, [`certificate`] computes what a
//!   calibration certificate shows, [`simulate::survey`] simulates survey shots.
//!
//! All user-facing angles are degrees. `docs/MODEL.md` states the model: frames, error
//! model, the three steps, the profile rule; comments point to its sections (§n).

pub mod accuracy;
pub mod apply;
pub mod axes;
pub mod blocks;
pub mod calfile;
pub mod calibrate;
pub mod certificate;
pub mod compare;
pub mod dip;
pub mod dual;
pub mod error;
pub mod geometry;
pub mod information;
pub mod intake;
pub mod model;
pub mod optimize;
pub mod params;
pub mod profile;
pub mod rng;
pub mod samples;
pub mod simulate;
pub mod stats;
pub mod tempmodel;
pub mod units;
pub mod validate;
pub mod warning;

pub use error::{Error, Result};

/// Version and commit of this build (the commit from `build.rs`).
pub mod build {
    /// The crate version (Cargo.toml).
    pub const VERSION: &str = env!("CARGO_PKG_VERSION");
    /// The commit the build was made from (12 hex digits), or `unknown`.
    pub const COMMIT: &str = env!("DRILLCAL_COMMIT");
}

#[cfg(target_arch = "wasm32")]
pub mod wasm;
