use drillcal::calibrate::{calibrate, Options};
use drillcal::simulate::{simulate, SimOptions};
fn main() {
    for prof in ["dual", "common"] {
        let sim = simulate(&SimOptions { profile: prof.into(), seed: 7, ..Default::default() }).unwrap();
        let r = calibrate(&sim.samples(), &Options { dip_deg: Some(73.0), ..Default::default() }).unwrap();
        println!("{prof}: steps {:?} warnings {:?}", r.steps_run, r.warnings);
        for (t, truth) in [(r.accelerometer.as_ref().unwrap(), &sim.accelerometer), (r.magnetometer.as_ref().unwrap(), &sim.magnetometer)] {
            let est = t.cal.params();
            let tr = truth.cal.params();
            let names = drillcal::model::PARAM_NAMES;
            for k in 0..12 {
                let se = t.covariance.unwrap()[(k,k)].sqrt();
                let sfe = if k < 9 { t.std_err[names[k]].unwrap_or(f64::NAN) } else { f64::NAN };
                println!("  {:6} est {:+.6} truth {:+.6} diff/se {:+.2}  (se {:.2e} sf-se {:.2e})", names[k], est[k], tr[k], (est[k]-tr[k])/se, se, sfe);
            }
            println!("  rms {:.2e} noise {:.2e} cond {:.1} it {} {:?}", t.residual_rms, t.noise_estimate, t.condition_number, t.iterations, t.termination);
        }
        println!("  quality dip {:?} ± {:?}, tf rms {:?} az {:?} inc {:?} roll {:?}", r.quality.dip_mean_deg, r.quality.dip_std_deg, r.quality.toolface_error_rms_deg, r.quality.azimuth_error_rms_deg, r.quality.inclination_error_rms_deg, r.quality.roll_inclination_spread_deg_max);
    }
}
