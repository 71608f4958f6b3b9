//! The session's stations as a CSV that `drillcal calibrate` reads (SPEC §12 "Nothing
//! lost"): `ai, am, ao, gx … hz` as the live calibration used them (every number written
//! so that it reads back to the same bits), then each station's count, spread and times,
//! which the calibrator keeps and ignores.

use super::Station;
use std::fmt::Write;

/// The header of the export (line 1; the stations follow from line 2).
pub const HEADER: &str = "ai,am,ao,gx,gy,gz,hx,hy,hz,count,spread_g,spread_h,t_start,t_end";

/// The header of a hand-held session's export: no table angles (the calibrator then runs
/// the relative step, docs/MODEL.md §3.4).
pub const HANDHELD_HEADER: &str = "gx,gy,gz,hx,hy,hz,count,spread_g,spread_h,t_start,t_end";

/// The stations CSV of a hand-held session: as [`stations_csv`] without the angles.
pub fn handheld_csv(stations: &[Station]) -> String {
    let mut s = String::with_capacity(64 + 180 * stations.len());
    s.push_str(HANDHELD_HEADER);
    s.push('\n');
    for st in stations {
        let [gx, gy, gz] = st.g;
        let [hx, hy, hz] = st.h;
        let (n, sg, sh, t0, t1) = (st.count, st.spread_g, st.spread_h, st.t_start, st.t_end);
        let _ = writeln!(s, "{gx},{gy},{gz},{hx},{hy},{hz},{n},{sg},{sh},{t0},{t1}");
    }
    s
}

/// The stations CSV.
pub fn stations_csv(stations: &[Station]) -> String {
    let mut s = String::with_capacity(64 + 200 * stations.len());
    s.push_str(HEADER);
    s.push('\n');
    for st in stations {
        // `{}` of an f64 is the shortest text that reads back to the same number
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            st.ai,
            st.am,
            st.ao,
            st.g[0],
            st.g[1],
            st.g[2],
            st.h[0],
            st.h[1],
            st.h[2],
            st.count,
            st.spread_g,
            st.spread_h,
            st.t_start,
            st.t_end
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_export_reads_back_to_the_same_numbers() {
        let st = Station {
            index: 0,
            ai: 45.0,
            am: 90.0,
            ao: 0.0,
            count: 40,
            g: [0.1 + 0.2, -1.0 / 3.0, 1e-17],
            h: [0.3, 0.0, -0.95],
            spread_g: 1e-3,
            spread_h: 1e-3,
            t_start: 1.0,
            t_end: 2.95,
        };
        let p = crate::intake::parse(&stations_csv(std::slice::from_ref(&st))).unwrap();
        assert_eq!(p.samples.g.unwrap()[0], st.g);
        assert_eq!(p.samples.angles.unwrap()[0], [45.0, 90.0, 0.0]);
        assert_eq!(p.samples.lines, [2]);
        let p = crate::intake::parse(&handheld_csv(std::slice::from_ref(&st))).unwrap();
        assert_eq!((p.samples.g.unwrap()[0], p.samples.h.unwrap()[0]), (st.g, st.h));
        assert!(p.samples.angles.is_none());
        assert_eq!(p.samples.lines, [2]);
    }
}
