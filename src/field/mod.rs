//! After the calibration, on the way to the wellbore: the calibration file read back,
//! apply and QC against the reference field, the drift between two calibrations, the
//! certificate; survey correction against the reference field and the module's error
//! model with the position uncertainty it gives.

pub mod apply;
pub mod calfile;
pub mod certificate;
pub mod compare;
pub mod correct;
pub mod well;
