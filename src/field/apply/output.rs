//! An applied run as CSV (`drillcal apply --format csv`, the page's download).

use super::ApplyReport;
use crate::base::limits::Check;
use std::fmt::Write;

fn opt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:.9}").trim_end_matches('0').trim_end_matches('.').to_string()).unwrap_or_default()
}

impl ApplyReport {
    /// One line per row: `line`, `temp_c`, corrected `gx gy gz hx hy hz`, the survey angles,
    /// totals, QC differences, `pass`, `failed` (`;`-separated), the errors against the
    /// table and the predicted errors; `#` lines give the units, reference and limits.
    /// With a declination, a `# declination` line names it and its source, and the rows
    /// end in `md_m`, `run` (unless the correction's columns have them) and the true
    /// azimuths: `azimuth_true_deg`, and `corrected_azimuth_true_deg` after a correction.
    pub fn csv(&self) -> String {
        let mut s = String::with_capacity(64 + self.rows.len() * 256);
        let g_units = self.units.g.as_ref().map_or("-", |u| u.name.as_str());
        let _ = writeln!(s, "# drillcal apply: g in {g_units}, h and b_total in {}; angles in degrees", self.units.h_output);
        let r = &self.qc.reference;
        let _ = writeln!(
            s,
            "# reference: G {} ({}), field {} {} ({}), dip {} ({}); limits {}",
            opt(r.g),
            r.g_source,
            opt(r.field),
            r.field_units,
            r.field_source,
            opt(r.dip_deg),
            r.dip_source,
            self.qc.limits.text
        );
        if let Some(d) = &self.declination {
            let _ = writeln!(
                s,
                "# declination: {} ({}), east positive; azimuth_true_deg = azimuth_deg + declination",
                opt(Some(d.deg)),
                d.source.word()
            );
            if let Some(c) = &self.correction {
                let _ = writeln!(s, "# correction: {} (corrected_azimuth_true_deg = corrected_azimuth_deg + declination)", c.mode.word());
            }
        }
        s.push_str(
            "line,temp_c,gx,gy,gz,hx,hy,hz,inclination_deg,azimuth_deg,toolface_gravity_deg,toolface_magnetic_deg,\
             g_total,b_total,dip_deg,g_total_diff,b_total_diff,dip_diff_deg,pass,failed,\
             inclination_error_deg,azimuth_error_deg,toolface_error_deg,\
             inclination_std_deg,azimuth_std_deg,toolface_gravity_std_deg,toolface_magnetic_std_deg",
        );
        // with --correct: where the shot was and what the correction made of it
        let corrected = self.correction.is_some();
        if corrected {
            s.push_str(",md_m,run,corrected_azimuth_deg,corrected_azimuth_std_deg,delta_bz,weak,corrected_b_total,corrected_dip_deg,corrected_pass,corrected_failed");
        }
        // with a declination: where the shot was (unless written above) and the true azimuths
        let declination = self.declination.is_some();
        match (declination, corrected) {
            (true, true) => s.push_str(",azimuth_true_deg,corrected_azimuth_true_deg"),
            (true, false) => s.push_str(",md_m,run,azimuth_true_deg"),
            _ => {}
        }
        s.push('\n');
        for row in &self.rows {
            let v3 = |v: Option<[f64; 3]>| match v {
                Some(v) => format!("{},{},{}", opt(Some(v[0])), opt(Some(v[1])), opt(Some(v[2]))),
                None => ",,".into(),
            };
            let cells = [
                opt(row.inclination_deg),
                opt(row.azimuth_deg),
                opt(row.toolface_gravity_deg),
                opt(row.toolface_magnetic_deg),
                opt(row.g_total),
                opt(row.b_total),
                opt(row.dip_deg),
                opt(row.g_total_diff),
                opt(row.b_total_diff),
                opt(row.dip_diff_deg),
                row.pass.to_string(),
                Check::join(&row.failed, ";"),
                opt(row.inclination_error_deg),
                opt(row.azimuth_error_deg),
                opt(row.toolface_error_deg),
                opt(row.inclination_std_deg),
                opt(row.azimuth_std_deg),
                opt(row.toolface_gravity_std_deg),
                opt(row.toolface_magnetic_std_deg),
            ];
            let _ = write!(s, "{},{},{},{},{}", row.line, opt(row.temp_c), v3(row.g), v3(row.h), cells.join(","));
            if corrected {
                let c = row.corrected.as_ref();
                let _ = write!(
                    s,
                    ",{},{},{},{},{},{},{},{},{},{}",
                    opt(row.md_m),
                    row.run.as_deref().unwrap_or(""),
                    opt(c.and_then(|c| c.azimuth_deg)),
                    opt(c.and_then(|c| c.azimuth_std_deg)),
                    opt(c.and_then(|c| c.delta_bz)),
                    c.is_some_and(|c| c.weak),
                    opt(c.and_then(|c| c.b_total)),
                    opt(c.and_then(|c| c.dip_deg)),
                    c.is_some_and(|c| c.pass),
                    c.map(|c| Check::join(&c.failed, ";")).unwrap_or_default()
                );
            }
            match (declination, corrected) {
                (true, true) => {
                    let _ = write!(s, ",{},{}", opt(row.azimuth_true_deg), opt(row.corrected.as_ref().and_then(|c| c.azimuth_true_deg)));
                }
                (true, false) => {
                    let _ = write!(s, ",{},{},{}", opt(row.md_m), row.run.as_deref().unwrap_or(""), opt(row.azimuth_true_deg));
                }
                _ => {}
            }
            s.push('\n');
        }
        s
    }
}
