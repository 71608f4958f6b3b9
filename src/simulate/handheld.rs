//! A module moved by hand instead of read on a table: what a log from a consumer
//! accelerometer + magnetometer looks like when someone turns it around in the air.
//!
//! The attitude turns smoothly and at random: the body rate ω(t) is a twice low-pass
//! filtered white noise (correlation time `turn_time_s`) scaled to `turn_rate_deg_s` RMS,
//! integrated as `R_{k+1} = R_k·exp([ω_k·dt]×)` (R = R_LB). The hand's linear
//! acceleration a(t) (lab frame, in g) is filtered the same way (`accel_time_s`) and
//! scaled to `accel_rms_g` RMS. The triads read, through the same sensor model as a table
//! run ([`TriadTruth`]), `R_LBᵀ·(ĝ_L − a)` and `R_LBᵀ·ĥ_L(δ)`: specific force and field.
//! No table angles: a hand-held log has none.

use super::{ErrorSizes, Rng, TriadTruth};
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::{field_lab, gravity_lab};
use crate::base::samples::Samples;
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

/// Settings of a hand-moved log.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default)]
pub struct HandheldOptions {
    pub seed: u64,
    pub dip_deg: f64,
    /// Sampling rate (Hz) and length (s) of the log.
    pub rate_hz: f64,
    pub duration_s: f64,
    /// RMS of the hand's linear acceleration (g) and its correlation time (s).
    pub accel_rms_g: f64,
    pub accel_time_s: f64,
    /// RMS of the body rate per axis (°/s) and its correlation time (s).
    pub turn_rate_deg_s: f64,
    pub turn_time_s: f64,
    /// Reading noise per component (field units) of a consumer sensor.
    pub noise_g: f64,
    pub noise_h: f64,
    pub errors: ErrorSizes,
}

impl Default for HandheldOptions {
    fn default() -> Self {
        HandheldOptions {
            seed: 1,
            dip_deg: 73.0,
            rate_hz: 50.0,
            duration_s: 30.0,
            accel_rms_g: 0.03,
            accel_time_s: 0.3,
            turn_rate_deg_s: 60.0,
            turn_time_s: 0.5,
            noise_g: 2e-3,
            noise_h: 2e-3,
            errors: ErrorSizes::default(),
        }
    }
}

impl HandheldOptions {
    /// A random hand-moved log: rate 10–100 Hz, acceleration 0.01–0.1 g RMS (both
    /// log-uniform), 20–60 s long, turning at 30–90 °/s RMS.
    pub fn random(seed: u64) -> Self {
        let mut rng = Rng::new(seed ^ 0x4841_4e44); // "HAND": other draws than the module's
        let log_uniform = |rng: &mut Rng, lo: f64, hi: f64| lo * (hi / lo).powf(rng.uniform());
        HandheldOptions {
            seed,
            rate_hz: log_uniform(&mut rng, 10.0, 100.0),
            accel_rms_g: log_uniform(&mut rng, 0.01, 0.1),
            duration_s: 20.0 + 40.0 * rng.uniform(),
            turn_rate_deg_s: 30.0 + 60.0 * rng.uniform(),
            ..Default::default()
        }
    }
}

/// A hand-moved log and the module that read it.
#[derive(Debug, Clone, Serialize)]
pub struct HandheldLog {
    pub options: HandheldOptions,
    pub accelerometer: TriadTruth,
    pub magnetometer: TriadTruth,
    #[serde(skip)]
    pub g: Vec<[f64; 3]>,
    #[serde(skip)]
    pub h: Vec<[f64; 3]>,
}

/// A zero-mean smooth random 3-vector series: white noise through two first-order
/// low-pass filters of time constant `tau` (s), scaled to `rms` per component.
fn smooth_series(rng: &mut Rng, n: usize, dt: f64, tau: f64, rms: f64) -> Vec<Vector3<f64>> {
    let rho = (-dt / tau).exp();
    let (mut x1, mut x2) = (Vector3::zeros(), Vector3::zeros());
    let mut out = Vec::with_capacity(n);
    // a run-in of 5 τ so that the series starts stationary
    let warm = (5.0 * tau / dt).ceil() as usize;
    for k in 0..n + warm {
        let w = Vector3::new(rng.normal(), rng.normal(), rng.normal());
        x1 = x1 * rho + w * (1.0 - rho * rho).sqrt();
        x2 = x2 * rho + x1 * (1.0 - rho);
        if k >= warm {
            out.push(x2);
        }
    }
    let ms = out.iter().map(|v| v.norm_squared()).sum::<f64>() / (3 * n.max(1)) as f64;
    let scale = if ms > 0.0 { rms / ms.sqrt() } else { 0.0 };
    out.iter().map(|v| v * scale).collect()
}

/// Simulates a hand-moved log.
pub fn handheld(o: &HandheldOptions) -> Result<HandheldLog> {
    crate::base::validate::dip(o.dip_deg)?;
    let n = o.rate_hz * o.duration_s;
    if !(o.rate_hz > 0.0 && n.is_finite() && (10.0..=2e6).contains(&n)) {
        return Err(Error::input(Parameter::Handheld, format!("rate × duration must give 10 to 2,000,000 rows, got {n}")));
    }
    let positive = [o.accel_time_s, o.turn_time_s].iter().all(|t| t.is_finite() && *t > 0.0);
    let sizes = [o.accel_rms_g, o.turn_rate_deg_s, o.noise_g, o.noise_h].iter().all(|x| x.is_finite() && *x >= 0.0);
    if !(positive && sizes) {
        return Err(Error::input(Parameter::Handheld, "times must be > 0 and sizes ≥ 0"));
    }
    let n = n as usize;
    let dt = 1.0 / o.rate_hz;
    let mut rng = Rng::new(o.seed);
    let acc = TriadTruth::random(&mut rng, &o.errors, o.noise_g, 1.0);
    let mag = TriadTruth::random(&mut rng, &o.errors, o.noise_h, 1.0);
    let omega = smooth_series(&mut rng, n, dt, o.turn_time_s, o.turn_rate_deg_s.to_radians());
    let accel = smooth_series(&mut rng, n, dt, o.accel_time_s, o.accel_rms_g);
    // a random start: a rotation about a random axis by a random angle
    let axis = Vector3::new(rng.normal(), rng.normal(), rng.normal());
    let mut r: Matrix3<f64> = Rotation3::from_scaled_axis(axis.normalize() * std::f64::consts::PI * rng.uniform()).into_inner();
    let (g_lab, h_lab) = (gravity_lab(), field_lab(o.dip_deg.to_radians()));
    let (mut g, mut h) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        g.push(acc.read(&(r.transpose() * (g_lab - accel[k])), &mut rng));
        h.push(mag.read(&(r.transpose() * h_lab), &mut rng));
        r *= Rotation3::from_scaled_axis(omega[k] * dt).into_inner();
    }
    Ok(HandheldLog { options: o.clone(), accelerometer: acc, magnetometer: mag, g, h })
}

impl HandheldLog {
    /// As parsed samples: two triads, no table angles.
    pub fn samples(&self) -> Samples {
        Samples { lines: (1..=self.g.len() as u32).collect(), g: Some(self.g.clone()), h: Some(self.h.clone()), ..Default::default() }
    }
    /// As CSV (`gx,gy,gz,hx,hy,hz`), with a provenance comment.
    pub fn csv(&self) -> String {
        use std::fmt::Write;
        let o = &self.options;
        let mut s = format!(
            "# drillcal handheld seed {} rate {:.1} Hz, {:.1} s, acceleration {:.3} g RMS, turning {:.0} °/s RMS\ngx,gy,gz,hx,hy,hz\n",
            o.seed, o.rate_hz, o.duration_s, o.accel_rms_g, o.turn_rate_deg_s
        );
        for (g, h) in self.g.iter().zip(&self.h) {
            let _ = writeln!(s, "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}", g[0], g[1], g[2], h[0], h[1], h[2]);
        }
        s
    }
}
