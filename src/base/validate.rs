//! Checks of the numbers a user types, with messages that name the parameter.

use crate::base::error::{Error, Parameter, Result};

/// A dip in degrees, [−90°, 90°].
pub fn dip(dip: f64) -> Result<()> {
    if !dip.is_finite() || !(-90.0..=90.0).contains(&dip) {
        return Err(Error::input(Parameter::Dip, format!("must be between -90° and 90°, got {dip}")));
    }
    Ok(())
}

/// A field modulus F (finite, > 0).
pub fn field_modulus(f: f64, what: Parameter) -> Result<()> {
    if !(f.is_finite() && f > 0.0) {
        return Err(Error::input(what, format!("the field modulus must be a finite number > 0, got {f}")));
    }
    Ok(())
}

/// A reading noise σ used for a prediction (finite, > 0).
pub fn noise(x: f64, what: Parameter) -> Result<()> {
    if !(x.is_finite() && x > 0.0) {
        return Err(Error::input(what, format!("the noise must be a finite number > 0, got {x}")));
    }
    Ok(())
}
