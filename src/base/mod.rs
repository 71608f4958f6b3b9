//! Foundations every feature builds on: frames and table kinematics, the sensor model and
//! its parameters, dual numbers, statistics, seeded randomness, row blocks, units, axis
//! mappings, the World Magnetic Model dip, typed warnings and the one error type. Nothing
//! here uses a module outside `base`.

pub mod axes;
pub mod blocks;
pub mod dip;
pub mod distributions;
pub mod dual;
pub mod error;
pub mod geometry;
pub mod information;
pub mod iscwsa;
pub mod levenberg;
pub mod limits;
pub mod line_list;
pub mod model;
pub mod parameter;
pub mod params;
pub mod rng;
pub mod samples;
pub mod stats;
pub mod tempmodel;
pub mod units;
pub mod validate;
pub mod warning;
