//! A sensor module with known errors, read over a profile (tests, demo, Monte Carlo).
//!
//! Per triad: `raw = K·Q_sᵀ·v_B + b + n` (SPEC 2), with K = diag(1 + s) + a strictly
//! upper/lower non-orthogonality part, Q_s a small mounting rotation, b a bias and n
//! white Gaussian noise. The truth calibration is the [`TriadCal`] that inverts
//! `K·Q_sᵀ`: `A = (K·Q_sᵀ)⁻¹ = R·M` by QR.

use crate::error::{Error, Result};
use crate::geometry::{rx, ry, rz, Orientation};
use crate::model::TriadCal;
pub use crate::rng::Rng;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Sizes (1σ) of the random errors of a simulated triad, in field units / radians.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct ErrorSizes {
    pub scale: f64,
    pub nonorthogonality: f64,
    pub mounting_rad: f64,
    pub bias: f64,
}

impl Default for ErrorSizes {
    fn default() -> Self {
        ErrorSizes { scale: 0.02, nonorthogonality: 0.01, mounting_rad: 1f64.to_radians(), bias: 0.02 }
    }
}

/// One simulated triad: its forward model and the calibration that inverts it.
#[derive(Debug, Clone, Serialize)]
pub struct TriadTruth {
    /// `K·Q_sᵀ` (row-major), the forward sensitivity matrix.
    pub forward: [[f64; 3]; 3],
    pub bias: [f64; 3],
    pub noise: f64,
    pub field: f64,
    /// The exact calibration (A = R·M), angles in degrees in `*_deg`.
    pub m: [f64; 6],
    pub phi_deg: f64,
    pub theta_deg: f64,
    pub psi_deg: f64,
    #[serde(skip)]
    pub cal: TriadCal,
}

impl TriadTruth {
    /// A random triad from `rng` (scale, non-orthogonality, mounting, bias).
    pub fn random(rng: &mut Rng, sizes: &ErrorSizes, noise: f64, field: f64) -> Self {
        let mut k = Matrix3::identity();
        for i in 0..3 {
            k[(i, i)] += sizes.scale * rng.normal();
            for j in 0..3 {
                if i != j {
                    k[(i, j)] = sizes.nonorthogonality * rng.normal();
                }
            }
        }
        let q = rz(sizes.mounting_rad * rng.normal()) * ry(sizes.mounting_rad * rng.normal()) * rx(sizes.mounting_rad * rng.normal());
        let b = [0; 3].map(|_| sizes.bias * field * rng.normal());
        Self::new(k * q.transpose(), b, noise, field)
    }
    /// A triad from its forward matrix (`raw = F·v + b + n`).
    pub fn new(forward: Matrix3<f64>, bias: [f64; 3], noise: f64, field: f64) -> Self {
        // c = A(raw − b) with A = F⁻¹·field-scaling: readings of a field of modulus `field`
        let a = forward.try_inverse().unwrap_or_else(Matrix3::identity);
        let cal = TriadCal::from_matrix(&a, bias).unwrap_or_default();
        TriadTruth {
            forward: std::array::from_fn(|i| std::array::from_fn(|j| forward[(i, j)])),
            bias,
            noise,
            field,
            m: cal.m,
            phi_deg: cal.phi.to_degrees(),
            theta_deg: cal.theta.to_degrees(),
            psi_deg: cal.psi.to_degrees(),
            cal,
        }
    }
    /// A raw reading of the body-frame unit field `v` (scaled by `field`).
    pub fn read(&self, v: &Vector3<f64>, rng: &mut Rng) -> [f64; 3] {
        let x = self.read_exact(v);
        std::array::from_fn(|i| x[i] + self.noise * rng.normal())
    }
    /// The noise-free reading.
    pub fn read_exact(&self, v: &Vector3<f64>) -> [f64; 3] {
        let f = Matrix3::from_fn(|i, j| self.forward[i][j]);
        let x = f * (v * self.field);
        std::array::from_fn(|i| x[i] + self.bias[i])
    }
}

/// Simulation settings (`drillcal simulate`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default)]
pub struct SimOptions {
    pub dip_deg: f64,
    /// `dual`, `common` (the better pairing) or `paper` (the paper's same-axis common list).
    pub profile: String,
    pub seed: u64,
    pub noise_g: f64,
    pub noise_h: f64,
    pub g: f64,
    pub h: f64,
    pub errors: ErrorSizes,
    /// Readings per orientation.
    pub repeats: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            dip_deg: 73.0,
            profile: "common".into(),
            seed: 1,
            noise_g: 1e-3,
            noise_h: 1e-3,
            g: 1.0,
            h: 1.0,
            errors: ErrorSizes::default(),
            repeats: 1,
        }
    }
}

/// The simulated module and its readings.
#[derive(Debug, Clone, Serialize)]
pub struct Simulation {
    pub dip_deg: f64,
    pub profile: String,
    pub seed: u64,
    pub accelerometer: TriadTruth,
    pub magnetometer: TriadTruth,
    #[serde(skip)]
    pub stations: Vec<Orientation>,
    #[serde(skip)]
    pub g: Vec<[f64; 3]>,
    #[serde(skip)]
    pub h: Vec<[f64; 3]>,
}

/// Reads a random module (from `o.seed`) over `stations`.
pub fn simulate_over(o: &SimOptions, stations: &[Orientation]) -> Result<Simulation> {
    let mut rng = Rng::new(o.seed);
    check(o)?;
    let acc = TriadTruth::random(&mut rng, &o.errors, o.noise_g, o.g);
    let mag = TriadTruth::random(&mut rng, &o.errors, o.noise_h, o.h);
    Ok(read_module(o, acc, mag, stations, &mut rng))
}

/// Reads a given module over `stations`, drawing the noise from `rng`.
pub fn read_module(o: &SimOptions, acc: TriadTruth, mag: TriadTruth, stations: &[Orientation], rng: &mut Rng) -> Simulation {
    let mut all = Vec::new();
    let (mut g, mut h) = (Vec::new(), Vec::new());
    for st in stations {
        for _ in 0..o.repeats {
            g.push(acc.read(&st.gravity(), rng));
            h.push(mag.read(&st.field(o.dip_deg), rng));
            all.push(*st);
        }
    }
    Simulation { dip_deg: o.dip_deg, profile: o.profile.clone(), seed: o.seed, accelerometer: acc, magnetometer: mag, stations: all, g, h }
}

/// Checks the options of a simulation.
pub fn check(o: &SimOptions) -> Result<()> {
    crate::validate::dip(o.dip_deg)?;
    for (v, what) in [(o.noise_g, "noise-g"), (o.noise_h, "noise-h")] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::input(what, format!("must be a finite number ≥ 0, got {v}")));
        }
    }
    for (v, what) in [(o.g, "g"), (o.h, "h")] {
        if !(v.is_finite() && v > 0.0) {
            return Err(Error::input(what, format!("must be a finite number > 0, got {v}")));
        }
    }
    if !(1..=100_000).contains(&o.repeats) {
        return Err(Error::input("repeats", format!("must be between 1 and 100000, got {}", o.repeats)));
    }
    Ok(())
}

/// Reads a random module over the dual or common profile at `o.dip_deg`.
pub fn simulate(o: &SimOptions) -> Result<Simulation> {
    let p = crate::profile::Profile::new(o.dip_deg, &Default::default())?;
    let list = match o.profile.as_str() {
        "dual" => &p.profiles.dual,
        "common" => &p.profiles.common,
        "paper" => &p.profiles.paper_common,
        other => return Err(Error::input("profile", format!("must be dual, common or paper, got {other:?}"))),
    };
    let stations: Vec<Orientation> = list.iter().map(|s| s.orientation()).collect();
    simulate_over(o, &stations)
}

impl Simulation {
    /// The readings as CSV (`ai,am,ao,gx,gy,gz,hx,hy,hz`), with a provenance comment.
    pub fn csv(&self) -> String {
        use std::fmt::Write;
        let mut s = format!(
            "# drillcal simulate --dip {} --profile {} --seed {} --noise-g {} --noise-h {}\nai,am,ao,gx,gy,gz,hx,hy,hz\n",
            self.dip_deg, self.profile, self.seed, self.accelerometer.noise, self.magnetometer.noise
        );
        for ((o, g), h) in self.stations.iter().zip(&self.g).zip(&self.h) {
            let _ = writeln!(
                s,
                "{},{},{},{:.9},{:.9},{:.9},{:.9},{:.9},{:.9}",
                o.alpha_i_deg, o.alpha_m_deg, o.alpha_o_deg, g[0], g[1], g[2], h[0], h[1], h[2]
            );
        }
        s
    }
    /// As parsed samples (no text round trip).
    pub fn samples(&self) -> crate::samples::Samples {
        crate::samples::Samples {
            lines: (1..=self.g.len()).collect(),
            g: Some(self.g.clone()),
            h: Some(self.h.clone()),
            angles: Some(self.stations.iter().map(|o| [o.alpha_i_deg, o.alpha_m_deg, o.alpha_o_deg]).collect()),
            ..Default::default()
        }
    }
}
