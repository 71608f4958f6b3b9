use drillcal::base::geometry::Orientation;
use drillcal::design::adaptive::{propose, AdaptiveOptions, Candidates};
use drillcal::live::{calibration, Event, ProfileChoice, Session, SessionOptions};
use drillcal::simulate::stream::{Operator, StreamOptions, HEADER};

#[test]
fn scratch() {
    for seed in [5u64, 6, 7] {
        let dip = 73.0;
        let o = StreamOptions { dip_deg: dip, seed, ..Default::default() };
        let mut op = Operator::new(&o).unwrap();
        let mut s = Session::new(SessionOptions::new(ProfileChoice::Adaptive, dip)).unwrap();
        s.push(HEADER.as_bytes(), None);
        let mut guard = 0;
        while let Some(next) = s.snapshot().next {
            guard += 1;
            if guard > 14 {
                break;
            }
            op.set(&Orientation::new(next.ai, next.am, next.ao));
            for e in s.push(op.take_text().as_bytes(), None) {
                if let Event::Calibrated { calibration: c } = &e {
                    let st = s.stations();
                    let taken: Vec<Orientation> = st.iter().map(|x| Orientation::new(x.ai, x.am, x.ao)).collect();
                    let copts = calibration::options(dip, 1.0, 1.0);
                    let r = calibration::calibrate(st, &copts).unwrap();
                    let est = calibration::estimate(&r);
                    let count = st.iter().map(|x| x.count).sum::<usize>() as f64 / st.len() as f64;
                    let noise_station = 1e-3 / count.sqrt();
                    let ao = AdaptiveOptions {
                        dip_deg: dip,
                        noise_g: noise_station,
                        noise_h: noise_station,
                        candidates: Candidates::Profiles,
                        target: None,
                    };
                    let p = propose(&taken, est.as_ref(), &ao).unwrap();
                    let a = r.accelerometer.as_ref().unwrap();
                    let mm = r.magnetometer.as_ref().unwrap();
                    let ao2 = AdaptiveOptions { noise_g: a.noise_estimate, noise_h: mm.noise_estimate, ..ao.clone() };
                    let p2 = propose(&taken, est.as_ref(), &ao2).unwrap();
                    // per-parameter ratio: calibrator std_err / design σ at the triad's σ̂
                    let names = drillcal::base::params::SF_NAMES;
                    let tri = [a, mm];
                    let mut ratios = vec![];
                    for (t, tr) in tri.iter().enumerate() {
                        let nz = if t == 0 { a.noise_estimate } else { mm.noise_estimate };
                        let ao3 = AdaptiveOptions { noise_g: nz, noise_h: nz, ..ao.clone() };
                        let _ = ao3;
                        for n in names {
                            ratios.push(tr.std_err[n].unwrap());
                        }
                    }
                    println!(
                        "   design at calibrator σ̂: worst_now {:.4e} target {:.4e} ({}) vs live worst {:.4e} -> ratio {:.4}",
                        p2.worst_now.unwrap_or(f64::NAN),
                        p2.target,
                        p2.limiting,
                        c.worst_sigma,
                        c.worst_sigma / p2.worst_now.unwrap_or(f64::NAN)
                    );
                    let m = r.magnetometer.as_ref().unwrap();
                    println!("seed {seed} n {} count {count}: live worst {:.4e} ({}) target {:.4e} | design worst_now(true noise) {:.4e} ({}) | noise_est acc {:.3e} dof {} mag {:.3e} dof {}  | spread_g mean {:.3e}",
                        st.len(), c.worst_sigma, c.limiting, c.target, p.worst_now.unwrap_or(f64::NAN), p.limiting, a.noise_estimate, a.noise_dof, m.noise_estimate, m.noise_dof,
                        st.iter().map(|x| x.spread_g).sum::<f64>()/st.len() as f64);
                }
            }
        }
    }
}
