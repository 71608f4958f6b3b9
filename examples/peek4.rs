use drillcal::calibrate::{calibrate, Options};
use drillcal::simulate::{simulate, SimOptions};
use drillcal::model::PARAM_NAMES;
fn main() {
    for profile in ["dual", "common"] {
    let mut z2 = vec![[0.0f64; 12]; 2];
    let mut n = 0.0;
    for seed in 0..300u64 {
        let dip = 73.0;
        let noise = 1e-3;
        let o = SimOptions { dip_deg: dip, profile: profile.into(), seed: 1000 + seed, noise_g: noise, noise_h: noise, ..Default::default() };
        let sim = simulate(&o).unwrap();
        let r = calibrate(&sim.samples(), &Options { dip_deg: Some(dip), ..Default::default() }).unwrap();
        for (s, (t, truth)) in [(r.accelerometer.as_ref().unwrap(), &sim.accelerometer), (r.magnetometer.as_ref().unwrap(), &sim.magnetometer)].into_iter().enumerate() {
            let (e, w) = (t.cal.params(), truth.cal.params());
            let cov = t.covariance.unwrap();
            for k in 0..12 {
                let se = if k < 9 { t.std_err[PARAM_NAMES[k]].unwrap() } else { cov[(k,k)].sqrt() };
                // use the true-noise covariance: scale by (noise/noise_est)^2
                let se_true = cov[(k,k)].sqrt() * noise / t.noise_estimate;
                let _ = se;
                z2[s][k] += ((e[k]-w[k])/se_true).powi(2);
            }
        }
        n += 1.0;
    }
    println!("{profile}");
    for s in 0..2 { println!("  {}", (0..12).map(|k| format!("{} {:.2}", PARAM_NAMES[k], (z2[s][k]/n).sqrt())).collect::<Vec<_>>().join("  ")); }
    }
}
