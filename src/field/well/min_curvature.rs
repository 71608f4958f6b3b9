//! Minimum curvature: stations (md, inclination, azimuth) → positions (north, east, TVD),
//! and the unit vectors of a station's frame.
//!
//! Each course is a circular arc between the two stations' directions t₁, t₂ with dogleg
//! β = 2·asin √(sin²(ΔI/2) + sin I₁ sin I₂ sin²(ΔA/2)); its displacement is
//! ΔD/2 · RF · (t₁ + t₂) with the ratio factor RF = (2/β) tan(β/2) (1 for a straight course).

/// The along-hole unit vector t = (sin I cos A, sin I sin A, cos I) in (N, E, V).
pub fn along_hole(inc: f64, azi: f64) -> [f64; 3] {
    let (si, ci) = inc.sin_cos();
    let (sa, ca) = azi.sin_cos();
    [si * ca, si * sa, ci]
}

/// The high-side unit vector h = ∂t/∂I = (cos I cos A, cos I sin A, −sin I).
pub fn high_side(inc: f64, azi: f64) -> [f64; 3] {
    let (si, ci) = inc.sin_cos();
    let (sa, ca) = azi.sin_cos();
    [ci * ca, ci * sa, -si]
}

/// The lateral unit vector l = (−sin A, cos A, 0) (∂t/∂A = sin I · l).
pub fn lateral(azi: f64) -> [f64; 3] {
    let (sa, ca) = azi.sin_cos();
    [-sa, ca, 0.0]
}

/// The dogleg β (radians) between two directions.
pub fn dogleg(inc1: f64, azi1: f64, inc2: f64, azi2: f64) -> f64 {
    // the haversine form: accurate for the small doglegs of closely spaced stations
    let a = ((inc2 - inc1) / 2.0).sin().powi(2) + inc1.sin() * inc2.sin() * ((azi2 - azi1) / 2.0).sin().powi(2);
    2.0 * a.clamp(0.0, 1.0).sqrt().asin()
}

/// The ratio factor RF = (2/β) tan(β/2), its series below β = 10⁻⁴ where the quotient loses digits.
pub fn ratio_factor(beta: f64) -> f64 {
    if beta < 1e-4 {
        1.0 + beta * beta / 12.0
    } else {
        2.0 / beta * (beta / 2.0).tan()
    }
}

/// Positions (N, E, V) of every station, the first at the origin; angles in radians,
/// positions in the unit of `md`.
pub fn positions(md: &[f64], inc: &[f64], azi: &[f64]) -> Vec<[f64; 3]> {
    let mut out = Vec::with_capacity(md.len());
    let mut p = [0.0; 3];
    for k in 0..md.len() {
        if k > 0 {
            let (t1, t2) = (along_hole(inc[k - 1], azi[k - 1]), along_hole(inc[k], azi[k]));
            let f = (md[k] - md[k - 1]) / 2.0 * ratio_factor(dogleg(inc[k - 1], azi[k - 1], inc[k], azi[k]));
            for j in 0..3 {
                p[j] += f * (t1[j] + t2[j]);
            }
        }
        out.push(p);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_circle_ends_at_its_radius() {
        // 90° build over an arc of radius R: the end is R north and R deep
        let r = 500.0;
        let n = 91;
        let md: Vec<f64> = (0..n).map(|k| r * (k as f64).to_radians()).collect();
        let inc: Vec<f64> = (0..n).map(|k| (k as f64).to_radians()).collect();
        let azi = vec![0.0; n];
        let p = positions(&md, &inc, &azi);
        let end = p[n - 1];
        assert!((end[0] - r).abs() < 1e-9 && end[1].abs() < 1e-12 && (end[2] - r).abs() < 1e-9, "{end:?}");
        // one course over the whole arc gives the same end (the arc is exact, not a chord sum)
        let one = positions(&[0.0, md[n - 1]], &[0.0, inc[n - 1]], &[0.0, 0.0]);
        assert!((one[1][0] - r).abs() < 1e-9 && (one[1][2] - r).abs() < 1e-9, "{:?}", one[1]);
    }
}
