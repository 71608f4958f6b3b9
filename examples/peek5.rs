use drillcal::calibrate::{calibrate, Options};
use drillcal::simulate::{simulate, SimOptions};
fn main() {
    for profile in ["dual", "common"] {
        let (mut a, mut dof, mut n) = (0.0, 0.0, 0.0);
        for seed in 0..200u64 {
            let noise = 1e-3;
            let o = SimOptions { dip_deg: 73.0, profile: profile.into(), seed: 1000 + seed, noise_g: noise, noise_h: noise, ..Default::default() };
            let sim = simulate(&o).unwrap();
            let r = calibrate(&sim.samples(), &Options { dip_deg: Some(73.0), ..Default::default() }).unwrap();
            for t in [r.accelerometer.as_ref().unwrap(), r.magnetometer.as_ref().unwrap()] {
                a += (t.noise_estimate / noise).powi(2); dof += t.noise_dof; n += 1.0;
            }
        }
        println!("{profile}: ratio {:.3} dof {:.1}", (a / n).sqrt(), dof / n);
    }
}
