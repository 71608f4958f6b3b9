//! A [`Trajectory`] as a WITSML 1.4.1.1 document, the elements in the schema's order
//! (obj_trajectory, cs_trajectoryStation, cs_stnTrajRawData, cs_stnTrajCorUsed,
//! cs_stnTrajValid), with the required `nameWell`, `nameWellbore`, `name`,
//! `typeTrajStation` and `md`.

use super::{Trajectory, TrajectoryStation, NAMESPACE, VERSION};
use std::fmt::Write;

/// Text with `& < > "` escaped.
fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// `<name uom="u">x</name>` where `x` is known (the shortest text that reads back exactly).
fn m(o: &mut String, pad: &str, name: &str, uom: &str, x: Option<f64>) {
    if let Some(x) = x {
        let _ = writeln!(o, "{pad}<{name} uom=\"{uom}\">{x}</{name}>");
    }
}

fn named<'a>(s: &'a str, default: &'a str) -> &'a str {
    if s.trim().is_empty() {
        default
    } else {
        s
    }
}

fn station(o: &mut String, t: &Trajectory, s: &TrajectoryStation, k: usize) {
    let (p, q) = ("      ", "        ");
    let du = match t.depth_unit {
        super::DepthUnit::M => "m",
        super::DepthUnit::Ft => "ft",
    };
    let f = t.depth_unit.metres();
    let _ = writeln!(o, "    <trajectoryStation uid=\"s{k}\">");
    let _ = writeln!(o, "{p}<typeTrajStation>{}</typeTrajStation>", esc(named(&s.kind, "unknown")));
    m(o, p, "md", du, Some(s.md_m / f));
    m(o, p, "tvd", du, s.nev_m.map(|v| v[2] / f));
    m(o, p, "incl", "dega", Some(s.inc_deg));
    m(o, p, "azi", "dega", Some(s.azi_deg));
    m(o, p, "dispNs", du, s.nev_m.map(|v| v[0] / f));
    m(o, p, "dispEw", du, s.nev_m.map(|v| v[1] / f));
    if let Some(e) = &t.error_model {
        let _ = writeln!(o, "{p}<iscwsaToolErrorModel>{}</iscwsaToolErrorModel>", esc(e));
    }
    let c = &s.corrections;
    if c.axial {
        let _ = writeln!(o, "{p}<axialMagInterferenceCorUsed>true</axialMagInterferenceCorUsed>");
    }
    if c.msa {
        let _ = writeln!(o, "{p}<MSACorUsed>true</MSACorUsed>");
    }
    let r = &t.reference;
    m(o, p, "gravTotalFieldReference", "m/s2", r.g_ms2);
    m(o, p, "magTotalFieldReference", "nT", r.total_field_nt);
    m(o, p, "magDipAngleReference", "dega", r.dip_deg);
    if let Some(model) = &r.model {
        let _ = writeln!(o, "{p}<magModelUsed>{}</magModelUsed>", esc(model));
    }
    let (g, h) = (s.raw.g_ms2, s.raw.h_nt);
    if g.is_some() || h.is_some() {
        let _ = writeln!(o, "{p}<rawData>");
        for (name, k) in [("gravAxialRaw", 2), ("gravTran1Raw", 0), ("gravTran2Raw", 1)] {
            m(o, q, name, "m/s2", g.map(|v| v[k]));
        }
        for (name, k) in [("magAxialRaw", 2), ("magTran1Raw", 0), ("magTran2Raw", 1)] {
            m(o, q, name, "nT", h.map(|v| v[k]));
        }
        let _ = writeln!(o, "{p}</rawData>");
    }
    if c.axial_nt.is_some() || c.msa_nt.is_some() || c.declination_deg.is_some() {
        let _ = writeln!(o, "{p}<corUsed>");
        m(o, q, "magAxialDrlstrCor", "nT", c.axial_nt);
        for (name, k) in [("magTran1MSACor", 0), ("magTran2MSACor", 1), ("magAxialMSACor", 2)] {
            m(o, q, name, "nT", c.msa_nt.map(|v| v[k]));
        }
        m(o, q, "stnMagDeclUsed", "dega", c.declination_deg);
        let _ = writeln!(o, "{p}</corUsed>");
    }
    let v = &s.valid;
    if v.total_field_nt.is_some() || v.dip_deg.is_some() || v.g_ms2.is_some() {
        let _ = writeln!(o, "{p}<valid>");
        m(o, q, "magTotalFieldCalc", "nT", v.total_field_nt);
        m(o, q, "magDipAngleCalc", "dega", v.dip_deg);
        m(o, q, "gravTotalFieldCalc", "m/s2", v.g_ms2);
        let _ = writeln!(o, "{p}</valid>");
    }
    let _ = writeln!(o, "    </trajectoryStation>");
}

/// The trajectory as a WITSML 1.4.1.1 `trajectorys` document (md in its depth unit,
/// angles in degrees, gravity in m/s², field in nT).
pub fn write(t: &Trajectory) -> String {
    let mut o = String::with_capacity(1024 + t.stations.len() * 1200);
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(o, "<trajectorys xmlns=\"{NAMESPACE}\" version=\"{VERSION}\">");
    o.push_str("  <trajectory uidWell=\"w1\" uidWellbore=\"b1\" uid=\"t1\">\n");
    let _ = writeln!(o, "    <nameWell>{}</nameWell>", esc(named(&t.well, "unknown")));
    let _ = writeln!(o, "    <nameWellbore>{}</nameWellbore>", esc(named(&t.wellbore, "unknown")));
    let _ = writeln!(o, "    <name>{}</name>", esc(named(&t.name, "drillcal")));
    m(&mut o, "    ", "magDeclUsed", "dega", t.declination_deg);
    let _ = writeln!(o, "    <aziRef>{}</aziRef>", t.north.word());
    for (k, s) in t.stations.iter().enumerate() {
        station(&mut o, t, s, k + 1);
    }
    o.push_str("  </trajectory>\n</trajectorys>\n");
    o
}
