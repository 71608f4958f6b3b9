//! Which orientation a dwell was taken in: the table angles read from the mean g and h at
//! the dip (docs/MODEL.md §1: the gravity tool face is α_I, the inclination α_M; α_O from
//! the field's direction about the vertical), and the check against the orientation the
//! profile expects next (docs/MODEL.md §10.2).

use crate::base::geometry::{angle_deg, unit, Orientation};

/// The largest angle (degrees) between a dwell's g (or h) direction and the one the
/// expected orientation gives: room for an uncalibrated module's errors (a few degrees of
/// misalignment and bias), below half the 17° that separates the closest orientations of
/// the dual and common profiles.
pub const TOLERANCE_DEG: f64 = 8.0;

/// The step the orientation a module reads is rounded to (degrees): the module is not yet
/// calibrated, its angles are good to a few degrees.
pub const READ_STEP_DEG: f64 = 5.0;

/// A dwell in another orientation than the expected one.
#[derive(Debug, Clone, PartialEq)]
pub struct WrongOrientation {
    pub expected: Orientation,
    /// The orientation the module reads about (α_O 0 where the middle axis is vertical:
    /// there the inner and outer angles add up and only their sum is read, in α_I).
    pub reads: Orientation,
    /// "expected ai 45 am 90 ao 0; the module reads about ai 45 am 0".
    pub message: String,
}

/// The table angles of raw means `g`, `h` (any dip): α_M = acos g_z, α_I = the
/// gravity tool face atan2(g_y, −g_x), α_O from the field turned back by α_I and α_M.
pub fn read_orientation(g: &[f64; 3], h: &[f64; 3]) -> Orientation {
    let (gu, hu) = (unit(g), unit(h));
    let am = gu.z.clamp(-1.0, 1.0).acos().to_degrees();
    let vertical = !(3.0..=177.0).contains(&am);
    let ai = if vertical { 0.0 } else { gu.y.atan2(-gu.x).to_degrees() };
    // v = Ry(α_M)·Rz(α_I)·h_B = Rz(−α_O)·(cos δ, 0, sin δ)
    let r = crate::base::geometry::ry(am.to_radians()) * crate::base::geometry::rz(ai.to_radians());
    let v = r * hu;
    let ao = (-v.y).atan2(v.x).to_degrees();
    let snap = |x: f64| {
        let y = crate::base::geometry::modulo((x / READ_STEP_DEG).round() * READ_STEP_DEG, 360.0);
        if y == 0.0 {
            0.0
        } else {
            y
        }
    };
    if vertical {
        // only α_I + α_O is seen; it is read as α_I
        Orientation::new(snap(ao), snap(am), 0.0)
    } else {
        Orientation::new(snap(ai), snap(am), snap(ao))
    }
}

/// Whether a dwell's means `g`, `h` are those of orientation `expected` at dip `dip_deg`
/// (both directions within [`TOLERANCE_DEG`]); the orientation named if not.
pub fn check(g: &[f64; 3], h: &[f64; 3], expected: &Orientation, dip_deg: f64) -> Result<(), WrongOrientation> {
    let eg = angle_deg(&unit(g), &expected.gravity());
    let eh = angle_deg(&unit(h), &expected.field(dip_deg));
    if eg <= TOLERANCE_DEG && eh <= TOLERANCE_DEG {
        return Ok(());
    }
    let reads = read_orientation(g, h);
    let e = expected;
    let vertical = !(3.0..=177.0).contains(&reads.alpha_m_deg);
    let ao = if vertical { String::new() } else { format!(" ao {}", reads.alpha_o_deg) };
    let message = format!(
        "expected ai {} am {} ao {}; the module reads about ai {} am {}{ao}",
        e.alpha_i_deg, e.alpha_m_deg, e.alpha_o_deg, reads.alpha_i_deg, reads.alpha_m_deg
    );
    Err(WrongOrientation { expected: *e, reads, message })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(o: &Orientation, dip: f64) -> ([f64; 3], [f64; 3]) {
        (o.gravity().into(), o.field(dip).into())
    }

    #[test]
    fn the_angles_are_read_back() {
        for (ai, am, ao) in [(45.0, 90.0, 0.0), (270.0, 60.0, 0.0), (10.0, 120.0, 30.0), (0.0, 180.0, 0.0)] {
            let o = Orientation::new(ai, am, ao);
            let (g, h) = fields(&o, 73.0);
            let r = read_orientation(&g, &h);
            if am == 180.0 {
                assert_eq!((r.alpha_i_deg + r.alpha_o_deg) % 360.0, (ai + ao) % 360.0);
            } else {
                assert_eq!((r.alpha_i_deg, r.alpha_m_deg, r.alpha_o_deg), (ai, am, ao));
            }
            assert!(check(&g, &h, &o, 73.0).is_ok());
        }
    }

    #[test]
    fn a_wrong_orientation_is_named() {
        let (g, h) = fields(&Orientation::new(45.0, 0.0, 0.0), 73.0);
        let e = check(&g, &h, &Orientation::new(45.0, 90.0, 0.0), 73.0).unwrap_err();
        assert_eq!(e.message, "expected ai 45 am 90 ao 0; the module reads about ai 45 am 0");
        // a field in the wrong direction alone (the outer axis turned) is wrong too
        let (g, h) = fields(&Orientation::new(0.0, 90.0, 90.0), 73.0);
        assert!(check(&g, &h, &Orientation::new(0.0, 90.0, 0.0), 73.0).is_err());
    }
}
