//! The ISCWSA model library: the Rev5 term library (`iscwsa:rev5`) and the OWSG set A
//! MWD-family models in ISCWSA's model JSON, embedded (`models/`, with its PROVENANCE.md),
//! and the reader of any model in that JSON over the Rev5 library.
//!
//! A model lists `terms[]` {`term`, `magnitude`}; the library gives each term its
//! weighting function, unit and propagation. A term the library does not define, a
//! weighting function or unit drillcal does not evaluate, a propagation it cannot apply
//! (`Bias`), a library capability it lacks or a malformed magnitude is refused naming the
//! term or field: ISCWSA's conformance rule 1, never skipped, never zero (docs/MODEL.md
//! "The OWSG MWD family").

use super::model::ErrorModel;
use super::propagate::XCL_TORTUOSITY;
use super::terms::{Propagation, Term, Unit, Weighting};
use crate::base::error::Parameter;
use crate::{Error, Result};
use serde_json::Value;

/// The Rev5 term library as ISCWSA publishes it.
pub const REV5_LIBRARY: &str = super::terms::REV5_LIBRARY;
/// The library id the models pin.
pub const REV5_ID: &str = super::terms::REV5_ID;

/// The embedded OWSG models: (file, text).
pub const OWSG: [(&str, &str); 18] = [
    ("A001Mc.json", include_str!("models/A001Mc.json")),
    ("A002Mc.json", include_str!("models/A002Mc.json")),
    ("A003Mc.json", include_str!("models/A003Mc.json")),
    ("A004Mc.json", include_str!("models/A004Mc.json")),
    ("A005Mc.json", include_str!("models/A005Mc.json")),
    ("A006Mc.json", include_str!("models/A006Mc.json")),
    ("A007Mc.json", include_str!("models/A007Mc.json")),
    ("A008Mc.json", include_str!("models/A008Mc.json")),
    ("A009Mc.json", include_str!("models/A009Mc.json")),
    ("A010Mc.json", include_str!("models/A010Mc.json")),
    ("A011Mc.json", include_str!("models/A011Mc.json")),
    ("A012Mc.json", include_str!("models/A012Mc.json")),
    ("A013Mc.json", include_str!("models/A013Mc.json")),
    ("A014Mc.json", include_str!("models/A014Mc.json")),
    ("A015Mc.json", include_str!("models/A015Mc.json")),
    ("A016Mc.json", include_str!("models/A016Mc.json")),
    ("A017Mc.json", include_str!("models/A017Mc.json")),
    ("B001Mc.json", include_str!("models/B001Mc.json")),
];

/// The capabilities of a library's `requires` this engine has.
const CAPABILITIES: [&str; 1] = ["xcl_position_direct"];

fn short_name(text: &str) -> Option<String> {
    let v: Value = serde_json::from_str(text).ok()?;
    v.pointer("/metadata/short_name").and_then(Value::as_str).map(String::from)
}

/// The embedded models' short names (`MWD+SRGM`, `MWD+IFR1+AX`, …), in file order.
pub fn owsg_names() -> Vec<String> {
    OWSG.iter().filter_map(|(_, t)| short_name(t)).collect()
}

/// The embedded model of a short name (case-insensitive), read.
pub fn owsg(name: &str) -> Option<Result<ErrorModel>> {
    let want = name.trim().to_ascii_uppercase();
    OWSG.iter().find(|(_, t)| short_name(t).is_some_and(|n| n.to_ascii_uppercase() == want)).map(|(_, t)| read(t))
}

/// A model by name or text: `rev5`, an OWSG short name, drillcal's own model JSON
/// (`"schema"`) or ISCWSA's model JSON.
pub fn model(name_or_text: &str) -> Result<ErrorModel> {
    let s = name_or_text.trim();
    if s == "rev5" {
        return Ok(ErrorModel::rev5());
    }
    if let Some(m) = owsg(s) {
        return m;
    }
    let v: Value = serde_json::from_str(s).map_err(|e| Error::input(Parameter::Model, format!("not JSON: {e}")))?;
    let iscwsa_layout = v.get("libraries").is_some() || v.pointer("/terms/0/term").is_some();
    if v.get("schema").is_some() || !iscwsa_layout {
        return ErrorModel::from_json(s);
    }
    read(s)
}

/// A model as ISCWSA's model JSON: an embedded OWSG model as ISCWSA published it (its own
/// identity, status and author) where `m` is that model unchanged — its short name, its
/// terms, none measured —, else as drillcal writes it ([`super::iscwsa_json::write`]).
pub fn model_json(m: &ErrorModel) -> Value {
    let unchanged = |text: &str| read(text).is_ok_and(|g| g.short_name == m.short_name && g.terms == m.terms);
    let published = match m.measured.iter().all(Option::is_none) {
        true => OWSG.iter().find(|(_, t)| unchanged(t)).and_then(|(_, t)| serde_json::from_str(t).ok()),
        false => None,
    };
    published.unwrap_or_else(|| super::iscwsa_json::write(m))
}

/// A model's `applicability.hor_ew_exclusion` in degrees (0 when it has none), by short name
/// or text: the axial-corrected models do not apply within it of horizontal magnetic east /
/// west.
pub fn hor_ew_exclusion_deg(name_or_text: &str) -> f64 {
    let text = OWSG
        .iter()
        .find(|(_, t)| short_name(t).is_some_and(|n| n.eq_ignore_ascii_case(name_or_text.trim())))
        .map_or(name_or_text, |(_, t)| t);
    let v: Value = serde_json::from_str(text).unwrap_or(Value::Null);
    v.pointer("/applicability/hor_ew_exclusion/value").and_then(Value::as_f64).unwrap_or(0.0)
}

/// Whether a station (inclination, magnetic azimuth, radians) is within `limit_deg` of
/// horizontal magnetic east / west: the angle between the hole and that line,
/// acos |sin I sin Aₘ|, below the limit (where the axial correction's sensitivity
/// 1 − sin²I sin²Aₘ goes to 0).
pub fn near_horizontal_east_west(inc: f64, azi_mag: f64, limit_deg: f64) -> bool {
    limit_deg > 0.0 && (inc.sin() * azi_mag.sin()).abs().min(1.0).acos() < limit_deg.to_radians()
}

/// The warning for the stations of `s` within model `m`'s `hor_ew_exclusion` of horizontal
/// magnetic east/west, where its axial correction does not apply (None: no such station, or
/// a model without an exclusion). One sentence for the CLI and the Well tab.
pub fn east_west_warning(s: &super::survey::Survey, m: &ErrorModel) -> Option<String> {
    let limit = m.hor_ew_exclusion_deg;
    let near: Vec<f64> = s
        .stations_at()
        .iter()
        .zip(&s.stations)
        .filter(|(at, _)| near_horizontal_east_west(at.inc, at.azi_mag, limit))
        .map(|(_, st)| st.md)
        .collect();
    let (first, last) = (near.first()?, near.last()?);
    Some(format!(
        "{} stations (md {first} to {last}) are within {limit}° of horizontal magnetic east/west, where {}'s axial correction does not apply (its hor_ew_exclusion)",
        near.len(),
        m.short_name
    ))
}

/// A term's definition in the library: weighting function, units, propagation, requires.
fn library_term<'a>(lib: &'a Value, code: &str) -> Option<&'a Value> {
    lib.get("terms").and_then(|t| t.get(code))
}

/// Reads a model in ISCWSA's model JSON over the Rev5 library (see the module docs).
pub fn read(text: &str) -> Result<ErrorModel> {
    let bad = |m: String| Error::input(Parameter::Model, m);
    let v: Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let lib: Value = serde_json::from_str(REV5_LIBRARY).map_err(|e| bad(format!("the embedded Rev5 library: {e}")))?;
    let libs = v.get("libraries").and_then(Value::as_array).ok_or_else(|| bad("no \"libraries\" list".into()))?;
    if libs.is_empty() {
        return Err(bad(format!("libraries: empty, the model names no library (drillcal has {REV5_ID})")));
    }
    let hash = lib.get("hash_value").and_then(Value::as_str).unwrap_or("");
    for l in libs {
        let id = l.get("id").and_then(Value::as_str).unwrap_or("");
        if id != REV5_ID {
            return Err(bad(format!("libraries: {id:?} is not a library drillcal has (it has {REV5_ID})")));
        }
        if let Some(h) = l.get("hash_value").and_then(Value::as_str) {
            if h != hash {
                return Err(bad(format!("libraries: {REV5_ID} with hash {h}, but drillcal's is {hash}")));
            }
        }
    }
    check_parameters(&v)?;
    let meta = &v["metadata"];
    let text_of = |t: &Value, k: &str| t.get(k).and_then(Value::as_str).unwrap_or("").to_string();
    let list = v.get("terms").and_then(Value::as_array).ok_or_else(|| bad("no \"terms\" list".into()))?;
    let mut terms = Vec::with_capacity(list.len());
    for (k, t) in list.iter().enumerate() {
        let code = t.get("term").and_then(Value::as_str).ok_or_else(|| bad(format!("terms[{k}]: no \"term\" name")))?;
        let term_err = |m: String| Error::input(Parameter::ErrorModelTerm(code.to_string()), m);
        let magnitude = match t.get("magnitude") {
            Some(Value::Number(n)) => n.as_f64().filter(|x| x.is_finite() && *x >= 0.0),
            _ => None,
        }
        .ok_or_else(|| term_err(format!("\"magnitude\" must be a number ≥ 0, got {}", t.get("magnitude").unwrap_or(&Value::Null))))?;
        let def = library_term(&lib, code).ok_or_else(|| term_err(format!("not a term of the {REV5_ID} library")))?;
        for r in def.get("requires").and_then(Value::as_array).into_iter().flatten() {
            let r = r.as_str().unwrap_or("");
            if !CAPABILITIES.contains(&r) {
                return Err(term_err(format!("needs the capability {r:?}, which drillcal's MWD engine does not have")));
            }
        }
        let wf = text_of(def, "weighting_function");
        let w = Weighting::parse(&wf, code).ok_or_else(|| term_err(format!("weighting function {wf:?} is not one drillcal evaluates")))?;
        let units = text_of(def, "units");
        let unit = Unit::parse(&units).ok_or_else(|| term_err(format!("unit {units:?} is not one drillcal knows")))?;
        if unit != w.unit() {
            return Err(term_err(format!("unit {units:?}, but drillcal's {} takes {}", w.name(), w.unit().text())));
        }
        let prop = text_of(def, "propagation");
        let propagation = Propagation::parse(&prop)
            .ok_or_else(|| term_err(format!("propagation {prop:?} is not one drillcal applies (R, S, W or G)")))?;
        terms.push(Term { code: code.to_string(), weighting: w, magnitude, unit, propagation, description: text_of(def, "description") });
    }
    let mut m = ErrorModel::of_terms(meta, terms, false, vec![])?;
    super::iscwsa_json::restore(&v, &mut m)?;
    // last: what is wrong in the content is said before that it was changed
    check_identity(&v)?;
    Ok(m)
}

/// A model's `hash_value`, where it has one, against its content (ISCWSA's rule,
/// [`super::canonical::content_hash`]): a model changed after it was hashed is not the
/// model its identity names, and is refused rather than used under that name.
fn check_identity(v: &Value) -> Result<()> {
    let bad = |m: String| Error::input(Parameter::Model, m);
    let Some(stated) = v.get("hash_value").filter(|h| !h.is_null()) else { return Ok(()) };
    let stated = stated.as_str().ok_or_else(|| bad(format!("hash_value: must be a text (hex SHA-256), got {stated}")))?;
    match v.get("hash_function").and_then(Value::as_str) {
        Some(f) if f.eq_ignore_ascii_case("SHA256") => {}
        Some(f) => return Err(bad(format!("hash_function: {f:?} is not one drillcal checks (it checks SHA256)"))),
        None => return Err(bad("hash_value without hash_function: say \"SHA256\" or remove hash_value".into())),
    }
    let content = super::canonical::content_hash(v);
    if !stated.eq_ignore_ascii_case(&content) {
        return Err(bad(format!(
            "hash_value: the file says {stated}, its content hashes to {content}: the model was changed after it was hashed; restore it, or remove hash_value to use it as a model of your own"
        )));
    }
    Ok(())
}

/// The parameters the engine fixes: XCL tortuosity 1°/100 ft and the misalignment's 10 m
/// minimum course length. A model with other values is refused rather than misread.
fn check_parameters(v: &Value) -> Result<()> {
    let bad = |m: String| Error::input(Parameter::Model, m);
    let Some(p) = v.get("parameters").and_then(Value::as_object) else { return Ok(()) };
    for (name, value) in p {
        let x = value.get("value").and_then(Value::as_f64);
        let unit = value.get("unit").and_then(Value::as_str).unwrap_or("");
        let ok = match name.as_str() {
            "XCLTortuosity" => {
                unit == "deg/100ft" && x.is_some_and(|x| (x.to_radians() / 30.48 - XCL_TORTUOSITY).abs() < 1e-12 * XCL_TORTUOSITY)
            }
            "MisalignmentMinCourseLength" => unit == "m" && x == Some(10.0),
            // Rev5's misalignment alternative 3 (SPE 90408 Table 9): the XYM1-XYM4 terms
            "MisalignmentAlt" => x == Some(3.0),
            _ => false,
        };
        if !ok {
            return Err(bad(format!("parameters.{name}: {value} is not a value drillcal's engine applies")));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_model_reads_and_names_are_distinct() {
        let names = owsg_names();
        assert_eq!(names.len(), 18);
        for n in &names {
            let m = owsg(n).expect(n).expect(n);
            assert_eq!(&m.short_name, n);
            assert!(names.iter().filter(|x| *x == n).count() == 1, "{n}");
        }
        let ax = owsg("mwd+ifr1+ax").expect("AX").expect("AX");
        assert!(ax.terms.iter().any(|t| t.code == "MDI-CI" && t.weighting == Weighting::MDI));
        assert!(ax.terms.iter().any(|t| t.code == "XCLA" && t.weighting == Weighting::XCLL));
    }

    #[test]
    fn an_unchanged_owsg_model_is_written_as_iscwsa_published_it() {
        let m = model("MWD+IFR1+AX").expect("model");
        let v = model_json(&m);
        assert_eq!(v, serde_json::from_str::<Value>(OWSG[5].1).expect("json"));
        assert_eq!(v["metadata"]["status"], "current");
        let mut changed = m.clone();
        changed.terms[0].magnitude = 0.36;
        assert_eq!(model_json(&changed)["metadata"]["status"], "candidate");
        assert_eq!(model_json(&ErrorModel::rev5())["metadata"]["author"], "drillcal");
    }

    #[test]
    fn well_1_runs_near_east_west_where_the_axial_models_exclude_it() {
        // ISCWSA well 1 turns to about 11° from horizontal magnetic east: inside the axial
        // models' 15° exclusion, and no exclusion at all for a model without one
        let s = super::super::survey::parse(super::super::reference::WELL1_CSV, &Default::default()).expect("well 1");
        let ax = model("MWD+IFR1+AX").expect("MWD+IFR1+AX");
        let w = east_west_warning(&s, &ax).expect("a warning");
        assert!(w.contains("within 15° of horizontal magnetic east/west") && w.contains("MWD+IFR1+AX"), "{w}");
        assert_eq!(east_west_warning(&s, &model("MWD+IFR1").expect("MWD+IFR1")), None);
        assert_eq!(east_west_warning(&s, &ErrorModel::rev5()), None);
    }

    #[test]
    fn the_axial_models_name_their_east_west_exclusion() {
        assert_eq!(hor_ew_exclusion_deg("MWD+IFR1+AX"), 15.0);
        assert_eq!(hor_ew_exclusion_deg("MWD+IFR1"), 0.0);
        assert_eq!(hor_ew_exclusion_deg(OWSG[2].1), 15.0);
        let d = std::f64::consts::FRAC_PI_2;
        assert!(near_horizontal_east_west(d, d, 15.0) && near_horizontal_east_west(80f64.to_radians(), -d, 15.0));
        assert!(!near_horizontal_east_west(d, 0.0, 15.0) && !near_horizontal_east_west(70f64.to_radians(), d, 15.0));
        assert!(!near_horizontal_east_west(d, d, 0.0));
    }

    #[test]
    fn a_model_with_what_drillcal_cannot_evaluate_is_refused_naming_it() {
        let base = OWSG[0].1;
        let swap = |from: &str, to: &str| read(&base.replacen(from, to, 1)).expect_err(to).to_string();
        let e = swap("\"term\": \"DRFR\"", "\"term\": \"NOPE\"");
        assert!(e.contains("NOPE") && e.contains("not a term"), "{e}");
        let e = swap("\"magnitude\": 0.35", "\"magnitude\": \"0.35\"");
        assert!(e.contains("DRFR") && e.contains("magnitude"), "{e}");
        let e = swap("\"magnitude\": 0.35", "\"magnitude\": -1");
        assert!(e.contains("DRFR"), "{e}");
        let e = model(&base.replacen("\"libraries\"", "\"no_libraries\"", 1)).expect_err("no libraries").to_string();
        assert!(e.contains("no \"libraries\" list"), "{e}");
        let e = swap("\"id\": \"iscwsa:rev5\"", "\"id\": \"iscwsa:rev0\"");
        assert!(e.contains("iscwsa:rev0"), "{e}");
        let e = swap("\"unit\": \"deg/100ft\"", "\"unit\": \"deg/30m\"");
        assert!(e.contains("XCLTortuosity"), "{e}");
        // a gyro term of the library: its capability is refused, not skipped
        let e = swap("\"term\": \"DRFR\"", "\"term\": \"GXY-B1R\"");
        assert!(e.contains("GXY-B1R") && e.contains("gyro_modes"), "{e}");
    }

    #[test]
    fn a_model_changed_after_it_was_hashed_is_refused_and_one_without_a_hash_is_read() {
        let base = OWSG[0].1;
        assert!(read(base).is_ok());
        let changed = base.replacen("\"magnitude\": 0.35", "\"magnitude\": 0.36", 1);
        let e = read(&changed).expect_err("changed").to_string();
        assert!(e.contains("hash_value") && e.contains("changed after it was hashed"), "{e}");
        // the same change without the stated hash: a model of the user's own
        let mut v: Value = serde_json::from_str(&changed).expect("json");
        v.as_object_mut().expect("object").remove("hash_value");
        let m = read(&v.to_string()).expect("without a hash");
        assert_eq!(m.terms.iter().find(|t| t.code == "DRFR").map(|t| t.magnitude), Some(0.36));
        // the hash in capitals is the same hash; another function is named
        let mut v: Value = serde_json::from_str(base).expect("json");
        let upper = v["hash_value"].as_str().expect("hash").to_uppercase();
        v["hash_value"] = upper.into();
        assert!(read(&v.to_string()).is_ok());
        v["hash_function"] = "MD5".into();
        let e = read(&v.to_string()).expect_err("md5").to_string();
        assert!(e.contains("hash_function") && e.contains("MD5"), "{e}");
    }
}
