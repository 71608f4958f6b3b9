//! WITSML 1.4.1.1 trajectories: a hand-written file read (units, axes, the reference),
//! the same stations as a survey CSV giving the same positions, write → read round trips,
//! bad files refused naming the element, unknown elements passed over, and apply reading
//! a trajectory's rawData as the same shots as the CSV.

use drillcal::base::geometry::Orientation;
use drillcal::base::rng::Rng;
use drillcal::calibrate::{calibrate, Options};
use drillcal::field::apply::qc::{Declination, DeclinationSource};
use drillcal::field::apply::{apply, ApplyOptions};
use drillcal::field::calfile;
use drillcal::field::well::survey::{self, DepthUnit, HeaderOptions};
use drillcal::field::well::witsml::{self, North, RawData, Trajectory};
use drillcal::field::well::{terms, uncertainty};
use drillcal::profile::{Profile, Timing};
use drillcal::simulate::{read_module, ErrorSizes, SimOptions, TriadTruth};

const VALID: &str = include_str!("data/witsml/valid.xml");
const FT: f64 = 0.3048;

fn refused(text: &str) -> String {
    witsml::read(text).expect_err("refused").to_string()
}

#[test]
fn reads_the_hand_written_file() {
    let t = witsml::read(VALID).expect("reads");
    assert_eq!((t.well.as_str(), t.wellbore.as_str(), t.name.as_str()), ("Example 1", "Example 1 main bore", "MWD run 3"));
    assert_eq!(t.depth_unit, DepthUnit::Ft);
    assert_eq!(t.north, North::Magnetic);
    assert_eq!(t.declination_deg, Some(-4.5));
    assert_eq!(t.error_model.as_deref(), Some("ISCWSA MWD Rev5"));
    assert_eq!(t.reference.total_field_nt, Some(50_500.0));
    assert_eq!(t.reference.dip_deg, Some(72.1));
    assert_eq!(t.reference.g_ms2, Some(9.81));
    assert_eq!(t.reference.model.as_deref(), Some("BGGM 2025"));
    assert_eq!(t.stations.len(), 4);
    let md: Vec<f64> = t.stations.iter().map(|s| s.md_m).collect();
    for (m, want) in md.iter().zip([0.0, 1000.0, 2000.0, 3000.0]) {
        assert!((m - want * FT).abs() < 1e-12, "{m}");
    }
    let s2 = &t.stations[1];
    assert_eq!((s2.inc_deg, s2.azi_deg, s2.kind.as_str()), (5.5, 30.25, "magnetic MWD"));
    // axial = z, tran1 = x, tran2 = y
    assert_eq!(s2.raw.g_ms2, Some([-0.4701, 0.8142, 9.7648]));
    assert_eq!(s2.raw.h_nt, Some([13_050.0, -6120.0, 48_210.0]));
    assert!(s2.corrections.axial && !s2.corrections.msa);
    assert_eq!(s2.corrections.axial_nt, Some(-312.5));
    assert_eq!(s2.corrections.declination_deg, Some(-4.5));
    assert_eq!((s2.valid.total_field_nt, s2.valid.dip_deg, s2.valid.g_ms2), (Some(50_498.0), Some(72.05), Some(9.8105)));
    // gn, µT and gauss converted
    let s3 = &t.stations[2];
    let g = s3.raw.g_ms2.expect("g");
    let h = s3.raw.h_nt.expect("h");
    for (x, want) in g.iter().zip([-0.1 * 9.80665, 0.2 * 9.80665, 0.975 * 9.80665]) {
        assert!((x - want).abs() < 1e-12);
    }
    for (x, want) in h.iter().zip([15_120.0, -7250.0, 47_500.0]) {
        assert!((x - want).abs() < 1e-9, "{x} {want}");
    }
    assert_eq!(t.stations[3].raw, RawData::default());
}

#[test]
fn same_positions_as_the_survey_csv() {
    let t = witsml::read(VALID).expect("reads");
    let from_xml = witsml::to_survey(&t, &HeaderOptions::default()).expect("survey");
    // the same stations typed: true azimuth = magnetic + declination
    let csv = "total field,50500\ndip,72.1\ndeclination,-4.5\ng,9.81\ndepth units,ft\nmd,inc,azi\n\
               0,0,355.5\n1000,5.5,25.75\n2000,12.75,29\n3000,20,30.5\n";
    let from_csv = survey::parse(csv, &HeaderOptions::default()).expect("csv");
    assert_eq!(from_xml.header, from_csv.header);
    let a = uncertainty(&from_xml, &terms::rev5(), "rev5", 2.0).expect("propagates");
    let b = uncertainty(&from_csv, &terms::rev5(), "rev5", 2.0).expect("propagates");
    for (x, y) in a.stations.iter().zip(&b.stations) {
        assert!((x.md - y.md).abs() < 1e-9 && (x.azi_deg - y.azi_deg).abs() < 1e-9);
        for (p, q) in [x.north, x.east, x.tvd].iter().zip([y.north, y.east, y.tvd]) {
            assert!((p - q).abs() < 1e-9, "{p} {q}");
        }
        for i in 0..3 {
            for j in 0..3 {
                assert!((x.cov_nev[i][j] - y.cov_nev[i][j]).abs() < 1e-9);
            }
        }
    }
    // a magnetic file without a declination needs one beside it
    let e = witsml::to_survey(
        &witsml::read(&VALID.replace("<magDeclUsed uom=\"dega\">-4.5</magDeclUsed>", "")).expect("reads"),
        &HeaderOptions::default(),
    )
    .expect_err("no declination")
    .to_string();
    assert!(e.contains("magDeclUsed"), "{e}");
}

/// A trajectory of `n` stations with every field set, from `rng`.
fn random_trajectory(rng: &mut Rng, n: usize, unit: DepthUnit) -> Trajectory {
    let mut t = witsml::read(VALID).expect("reads");
    t.depth_unit = unit;
    t.north = North::True;
    let s0 = t.stations[1].clone();
    t.stations = (0..n)
        .map(|k| {
            let mut s = s0.clone();
            s.md_m = 100.0 + 30.0 * k as f64 + rng.uniform();
            s.inc_deg = 180.0 * rng.uniform();
            s.azi_deg = 360.0 * rng.uniform();
            s.nev_m = (k % 2 == 0).then(|| [rng.normal() * 1e3, rng.normal() * 1e3, 1e3 * rng.uniform()]);
            s.raw.g_ms2 = Some([rng.normal(), rng.normal(), 9.8 * rng.uniform()]);
            s.raw.h_nt = Some([rng.normal() * 2e4, rng.normal() * 2e4, 5e4 * rng.uniform()]);
            s.corrections.msa = k % 3 == 0;
            s.corrections.msa_nt = s.corrections.msa.then(|| [rng.normal() * 100.0, rng.normal() * 100.0, rng.normal() * 500.0]);
            s.valid.dip_deg = Some(90.0 * rng.uniform());
            s
        })
        .collect();
    t
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn write_then_read_gives_the_same_stations() {
    let mut rng = Rng::new(30);
    for unit in [DepthUnit::M, DepthUnit::Ft] {
        let t = random_trajectory(&mut rng, 25, unit);
        let text = witsml::write(&t);
        assert!(witsml::is_witsml(&text));
        let back = witsml::read(&text).expect("reads back");
        assert_eq!(back.depth_unit, unit);
        assert_eq!(
            (back.north, back.declination_deg, &back.reference, &back.error_model),
            (t.north, t.declination_deg, &t.reference, &t.error_model)
        );
        assert_eq!(back.stations.len(), t.stations.len());
        for (a, b) in back.stations.iter().zip(&t.stations) {
            assert!((a.md_m - b.md_m).abs() < 1e-9 && (a.inc_deg - b.inc_deg).abs() < 1e-9 && (a.azi_deg - b.azi_deg).abs() < 1e-9);
            for (x, y) in a.raw.g_ms2.iter().flatten().zip(b.raw.g_ms2.iter().flatten()) {
                assert!(close(*x, *y, 1e-9));
            }
            for (x, y) in a.raw.h_nt.iter().flatten().zip(b.raw.h_nt.iter().flatten()) {
                assert!(close(*x, *y, 1e-9));
            }
            assert_eq!(
                (a.corrections.msa, a.corrections.msa_nt.is_some(), a.nev_m.is_some()),
                (b.corrections.msa, b.corrections.msa_nt.is_some(), b.nev_m.is_some())
            );
            assert_eq!(a.valid, b.valid);
        }
    }
    // and what uncertainty writes reads back as its survey
    let s = witsml::to_survey(&witsml::read(VALID).expect("reads"), &HeaderOptions::default()).expect("survey");
    let u = uncertainty(&s, &terms::rev5(), "ISCWSA MWD Rev5", 2.0).expect("propagates");
    let back = witsml::read(&witsml::write(&witsml::from_uncertainty(&u))).expect("reads");
    assert_eq!(back.error_model.as_deref(), Some("ISCWSA MWD Rev5"));
    assert_eq!(witsml::to_survey(&back, &HeaderOptions::default()).expect("survey"), s);
}

#[test]
fn bad_files_are_refused_naming_the_element() {
    let one = |from: &str, to: &str| {
        assert!(VALID.contains(from), "{from}");
        refused(&VALID.replacen(from, to, 1))
    };
    let no_stations = {
        let start = VALID.find("<trajectoryStation").expect("stations");
        let end = VALID.rfind("</trajectoryStation>").expect("stations") + "</trajectoryStation>".len();
        format!("{}{}", &VALID[..start], &VALID[end..])
    };
    let e = refused(&no_stations);
    assert!(e.contains("trajectory") && e.contains("no trajectoryStation"), "{e}");
    let e = one("<md uom=\"ft\">2000</md>", "<md uom=\"yd\">2000</md>");
    assert!(e.contains("trajectoryStation 3, md") && e.contains("\"yd\""), "{e}");
    let e = one("<magAxialRaw uom=\"uT\">47.5", "<magAxialRaw uom=\"mG\">47.5");
    assert!(e.contains("magAxialRaw") && e.contains("\"mG\""), "{e}");
    let e = one("<gravAxialRaw uom=\"gn\">0.975", "<gravAxialRaw uom=\"gn\">0,975");
    assert!(e.contains("trajectoryStation 3, gravAxialRaw") && e.contains("\"0,975\""), "{e}");
    let e = one("<incl uom=\"dega\">20</incl>", "<incl uom=\"dega\">twenty</incl>");
    assert!(e.contains("trajectoryStation 4, incl") && e.contains("\"twenty\""), "{e}");
    let e = one("<azi uom=\"dega\">35</azi>", "");
    assert!(e.contains("trajectoryStation 4") && e.contains("no azi"), "{e}");
    let e = one("version=\"1.4.1.1\"", "version=\"1.3.1.1\"");
    assert!(e.contains("trajectorys") && e.contains("1.3.1.1"), "{e}");
    let e = one("</trajectorys>", "");
    assert!(e.contains("not XML"), "{e}");
    let e = refused("md,inc,azi\n0,0,0\n");
    assert!(e.contains("not XML") || e.contains("root element"), "{e}");
    let e = refused("<log version=\"1.4.1.1\"/>");
    assert!(e.contains("<log>"), "{e}");
}

#[test]
fn unknown_elements_are_passed_over() {
    let bare = witsml::read(VALID).expect("reads");
    let more = VALID
        .replace(
            "<incl uom=\"dega\">12.75</incl>",
            "<vendor:quality xmlns:vendor=\"urn:x\">A<x uom=\"??\">n/a</x></vendor:quality><incl uom=\"dega\">12.75</incl>",
        )
        .replace("<nameWell>", "<customData><anything uom=\"furlong\">x</anything></customData><nameWell>");
    assert_eq!(witsml::read(&more).expect("reads"), bare);
}

#[test]
fn apply_reads_raw_data_as_the_csv_shots() {
    // a module whose raw readings are in g and nT, calibrated; its own rows as shots
    let mut rng = Rng::new(5);
    let h = 51_000.0;
    let acc = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-4, 1.0);
    let mag = TriadTruth::random(&mut rng, &ErrorSizes::default(), 1e-4 * h, h);
    let p = Profile::new(73.0, &Timing::default()).expect("profile");
    let stations: Vec<Orientation> = p.profiles.dual.iter().map(|s| s.orientation()).collect();
    let sim = read_module(&SimOptions { dip_deg: 73.0, ..Default::default() }, acc, mag, &stations, &mut rng);
    let o = Options { dip_deg: Some(73.0), h, ..Default::default() };
    let report = calibrate(&sim.samples(), &o).expect("calibrates");
    let cal = calfile::load(&serde_json::to_string(&report).expect("json")).expect("loads");
    let mut shots = sim.samples();
    shots.md = Some((0..shots.len()).map(|k| 100.0 + 10.0 * k as f64).collect());
    // the shots as a WITSML file: gravity in m/s², field in nT
    let mut t = witsml::read(VALID).expect("reads");
    let s0 = t.stations[3].clone();
    let (g, hh) = (shots.g.clone().expect("g"), shots.h.clone().expect("h"));
    t.stations = (0..shots.len())
        .map(|k| {
            let mut s = s0.clone();
            s.md_m = 100.0 + 10.0 * k as f64;
            s.raw = RawData { g_ms2: Some(g[k].map(|x| x * 9.80665)), h_nt: Some(hh[k]) };
            s
        })
        .collect();
    let read = witsml::samples_for(&witsml::read(&witsml::write(&t)).expect("reads"), &cal, None, None).expect("samples");
    let a = apply(&cal, &shots, &ApplyOptions::default()).expect("applies");
    let b = apply(&cal, &read, &ApplyOptions::default()).expect("applies");
    assert_eq!(a.rows.len(), b.rows.len());
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert!(close(x.md_m.expect("md"), y.md_m.expect("md"), 1e-12)); // written in the file's feet
        for (p, q) in [(x.inclination_deg, y.inclination_deg), (x.azimuth_deg, y.azimuth_deg), (x.b_total, y.b_total)] {
            assert!(close(p.expect("p"), q.expect("q"), 1e-9), "{p:?} {q:?}");
        }
    }
    // the file's magDeclUsed is apply's declination where none is given, its source named
    let text = witsml::write(&t);
    let dec = t.declination_deg.expect("valid.xml has magDeclUsed");
    let w = witsml::apply_text(&cal, &text, &ApplyOptions::default()).expect("applies");
    assert_eq!(w.declination, Some(Declination { deg: dec, source: DeclinationSource::Witsml }));
    let csv = w.csv();
    assert!(csv.contains("# declination: -4.5 (WITSML), east positive"), "{}", &csv[..csv.len().min(600)]);
    let r0 = &w.rows[0];
    assert!(close(r0.azimuth_true_deg.expect("true"), (r0.azimuth_deg.expect("azimuth") + dec).rem_euclid(360.0), 1e-12));
    let typed = witsml::apply_text(&cal, &text, &ApplyOptions { declination_deg: Some(1.5), ..Default::default() }).expect("applies");
    assert_eq!(typed.declination.map(|d| (d.deg, d.source)), Some((1.5, DeclinationSource::User)));
    // and apply's trajectory: magnetic without a declination, true with one
    let m = witsml::from_apply(&a, None).expect("trajectory");
    assert_eq!((m.north, m.declination_deg), (North::Magnetic, None));
    let tr = witsml::from_apply(&a, Some(3.0)).expect("trajectory");
    assert_eq!(tr.north, North::True);
    let back = witsml::read(&witsml::write(&tr)).expect("reads");
    for (s, row) in back.stations.iter().zip(&a.rows) {
        assert!((s.azi_deg - (row.azimuth_deg.expect("azimuth") + 3.0).rem_euclid(360.0)).abs() < 1e-9);
        assert!(close(s.raw.h_nt.expect("h")[2], row.h.expect("h")[2], 1e-9));
        assert!(close(s.valid.total_field_nt.expect("b"), row.b_total.expect("b"), 1e-9));
    }
    // without md, apply's rows make no trajectory
    let no_md = apply(&cal, &sim.samples(), &ApplyOptions::default()).expect("applies");
    assert!(witsml::from_apply(&no_md, None).expect_err("no md").to_string().contains("no md"));
}
