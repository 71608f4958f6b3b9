use super::*;
use crate::field::well::survey::HeaderOptions;

fn doc(stations: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<trajectorys xmlns=\"{NAMESPACE}\" version=\"1.4.1.1\"><trajectory>\
         <nameWell>W</nameWell><nameWellbore>B</nameWellbore><name>T</name>\
         <magDeclUsed uom=\"dega\">-4</magDeclUsed><aziRef>magnetic north</aziRef>{stations}</trajectory></trajectorys>"
    )
}

const ONE: &str = "<trajectoryStation uid=\"a\"><typeTrajStation>MWD</typeTrajStation><md uom=\"ft\">100</md>\
    <incl uom=\"dega\">10</incl><azi uom=\"dega\">45</azi><rawData><gravAxialRaw uom=\"gn\">1</gravAxialRaw>\
    <gravTran1Raw uom=\"gn\">0</gravTran1Raw><gravTran2Raw uom=\"gn\">0.5</gravTran2Raw>\
    <magAxialRaw uom=\"uT\">40</magAxialRaw><magTran1Raw uom=\"gauss\">0.1</magTran1Raw><magTran2Raw uom=\"nT\">7</magTran2Raw>\
    </rawData></trajectoryStation>";

#[test]
fn reads_units_and_axes() {
    let t = read(&doc(ONE)).unwrap();
    let s = &t.stations[0];
    assert_eq!(t.depth_unit, DepthUnit::Ft);
    assert!((s.md_m - 30.48).abs() < 1e-12);
    assert_eq!(t.north, North::Magnetic);
    assert_eq!(t.declination_deg, Some(-4.0));
    // axial = z, tran1 = x, tran2 = y
    assert_eq!(s.raw.g_ms2, Some([0.0, 0.5 * GN, GN]));
    assert_eq!(s.raw.h_nt, Some([10_000.0, 7.0, 40_000.0]));
}

#[test]
fn refuses_naming_the_element() {
    let bad = ONE.replace("<md uom=\"ft\">100", "<md uom=\"yd\">100");
    let e = read(&doc(&bad)).unwrap_err().to_string();
    assert!(e.contains("trajectoryStation 1, md") && e.contains("\"yd\""), "{e}");
    let bad = ONE.replace(">10</incl>", ">ten</incl>");
    let e = read(&doc(&bad)).unwrap_err().to_string();
    assert!(e.contains("incl") && e.contains("\"ten\""), "{e}");
    let e = read(&doc("")).unwrap_err().to_string();
    assert!(e.contains("no trajectoryStation"), "{e}");
    let bad = ONE.replace("<magTran2Raw uom=\"nT\">7</magTran2Raw>", "");
    let e = read(&doc(&bad)).unwrap_err().to_string();
    assert!(e.contains("magTran2Raw missing"), "{e}");
    assert!(read("<trajectorys version=\"1.4.1.1\"><trajectory>").unwrap_err().to_string().contains("not XML"));
    let e = read(&doc(ONE).replace("1.4.1.1", "1.3.1.1")).unwrap_err().to_string();
    assert!(e.contains("version \"1.3.1.1\""), "{e}");
}

#[test]
fn unknown_elements_are_passed_over() {
    let extra = ONE.replace("<md ", "<mtf uom=\"bogus\">x</mtf><vendorThing><a/></vendorThing><md ");
    assert_eq!(read(&doc(&extra)).unwrap(), read(&doc(ONE)).unwrap());
}

#[test]
fn write_reads_back() {
    let mut t = read(&doc(ONE)).unwrap();
    t.stations[0].corrections = Corrections { msa: true, msa_nt: Some([1.5, -2.25, 3.0]), ..Corrections::default() };
    t.stations[0].valid = Valid { total_field_nt: Some(48_000.5), dip_deg: Some(61.25), g_ms2: Some(9.81) };
    t.reference = MagneticReference { g_ms2: Some(9.8), total_field_nt: Some(48_000.0), dip_deg: Some(61.0), model: Some("WMM".into()) };
    t.error_model = Some("MWD+IFR1 <x&y>".into());
    assert_eq!(read(&write(&t)).unwrap(), t);
    assert!(is_witsml(&write(&t)));
    assert!(!is_witsml("md,inc,azi\n0,0,0\n"));
}

#[test]
fn north_decides_the_azimuth() {
    let t = read(&doc(&format!("{ONE}{}", ONE.replace(">100</md>", ">200</md>")))).unwrap();
    let o = HeaderOptions { total_field_nt: Some(50_000.0), dip_deg: Some(70.0), ..HeaderOptions::default() };
    // magnetic 45° with declination −4°: true 41°
    assert!((convert::to_survey(&t, &o).unwrap().stations[0].azi_deg - 41.0).abs() < 1e-12);
    let grid = Trajectory { north: North::Grid, ..t.clone() };
    assert!(convert::to_survey(&grid, &o).unwrap_err().to_string().contains("grid north"));
    let with_bom = format!("\u{feff}{}", doc(ONE));
    assert!(is_witsml(&with_bom) && read(&with_bom).is_ok());
}
