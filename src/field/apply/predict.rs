//! The predicted 1σ error of a shot's survey angles: the calibration's parameter
//! covariance and the shot's own reading noise, propagated by central differences
//! through the same correction that made the angles.

use crate::base::geometry::{azimuth, inclination, toolface, wrap_deg};
use crate::base::model::TriadCal;
use crate::field::calfile::Cov12;
use nalgebra::{SMatrix, Vector3};

/// One triad of a shot: its calibration at the shot's temperature, the covariance of its
/// twelve parameters (radians), its reading noise σ (raw units) and the mapped raw reading.
pub struct Side<'a> {
    pub cal: TriadCal,
    pub cov: Option<&'a Cov12>,
    pub noise: Option<f64>,
    pub raw: Vector3<f64>,
    /// Whether the calibration estimated φ, θ (step za) and ψ (step xa): an angle it did
    /// not estimate has no variance in the covariance but is not known either.
    pub tilt_estimated: bool,
    pub psi_estimated: bool,
}

/// Inclination, azimuth, gravity and magnetic tool face (degrees) of corrected readings.
pub fn angles(g: Option<&Vector3<f64>>, h: Option<&Vector3<f64>>) -> [Option<f64>; 4] {
    [
        g.map(|g| inclination(g).to_degrees()),
        g.zip(h).and_then(|(g, h)| azimuth(g, h)).map(f64::to_degrees),
        g.map(|g| toolface(g).to_degrees().rem_euclid(360.0)),
        h.map(|h| toolface(h).to_degrees().rem_euclid(360.0)),
    ]
}

/// Which angles depend on which triad: inclination and gravity tool face on g, magnetic
/// tool face on h, azimuth on both.
const USES: [[bool; 4]; 2] = [[true, true, true, false], [false, true, false, true]];

/// Predicted standard deviations (degrees) of [`angles`]; `None` where an angle is not
/// defined or a triad it depends on has no covariance.
pub fn std_devs(g: Option<&Side>, h: Option<&Side>) -> [Option<f64>; 4] {
    let cg = g.map(|s| s.cal.apply(&s.raw));
    let ch = h.map(|s| s.cal.apply(&s.raw));
    let base = angles(cg.as_ref(), ch.as_ref());
    let mut var = [0.0; 4];
    let mut known = [true; 4];
    for (si, side) in [g, h].into_iter().enumerate() {
        let Some(side) = side else { continue };
        let Some(cov) = side.cov.filter(|_| side.tilt_estimated) else {
            for a in 0..4 {
                known[a] &= !USES[si][a];
            }
            continue;
        };
        if !side.psi_estimated {
            for a in 1..4 {
                known[a] &= !USES[si][a];
            }
        }
        let eval = |c: Vector3<f64>| if si == 0 { angles(Some(&c), ch.as_ref()) } else { angles(cg.as_ref(), Some(&c)) };
        let diff = |p: [Option<f64>; 4], m: [Option<f64>; 4], step: f64| -> [f64; 4] {
            std::array::from_fn(|a| match (p[a], m[a]) {
                (Some(x), Some(y)) => {
                    let d = if a == 0 { x - y } else { wrap_deg(x - y, 360.0) };
                    d / (2.0 * step)
                }
                _ => f64::NAN,
            })
        };
        // the parameters
        let mut jac = SMatrix::<f64, 4, 12>::zeros();
        let p0 = side.cal.params();
        for k in 0..12 {
            let sd = cov[(k, k)].max(0.0).sqrt();
            if sd == 0.0 {
                continue;
            }
            let step = 1e-2 * sd;
            let (mut pp, mut pm) = (p0, p0);
            pp[k] += step;
            pm[k] -= step;
            let d = diff(eval(TriadCal::from_params(&pp).apply(&side.raw)), eval(TriadCal::from_params(&pm).apply(&side.raw)), step);
            for a in 0..4 {
                jac[(a, k)] = d[a];
            }
        }
        let v = jac * cov * jac.transpose();
        // the shot's reading noise, isotropic per component
        if let Some(sigma) = side.noise {
            let step = 1e-2 * sigma;
            for c in 0..3 {
                let (mut rp, mut rm) = (side.raw, side.raw);
                rp[c] += step;
                rm[c] -= step;
                let d = diff(eval(side.cal.apply(&rp)), eval(side.cal.apply(&rm)), step);
                for a in 0..4 {
                    if USES[si][a] {
                        var[a] += sigma * sigma * d[a] * d[a];
                    }
                }
            }
        }
        for a in 0..4 {
            if USES[si][a] {
                var[a] += v[(a, a)];
            }
        }
    }
    std::array::from_fn(|a| base[a].filter(|_| known[a] && var[a].is_finite()).map(|_| var[a].sqrt()))
}
