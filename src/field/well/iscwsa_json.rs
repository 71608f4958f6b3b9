//! An error model in ISCWSA's model JSON, valid against ISCWSA's `schemas/model.json`
//! (`metadata`, `origin`, `libraries`, `applicability`, `parameters`, `terms[]` {`term`,
//! `magnitude`} over the `iscwsa:rev5` library, `hash_function`, `hash_value`), written
//! here and read by [`super::library::read`] (docs/FORMATS.md "Error model").
//!
//! The schema allows no property of its own making, so what it has no place for goes in
//! `metadata.tags`, one `drillcal:` tag per fact ([`TAG_SCHEMA`]): `drillcal:bench_only=`,
//! `drillcal:note=` (one per model note) and, per term that has any, `drillcal:term=CODE;`
//! followed by `source=calibration|msa;se=…;drift=…;generic_value=…` where the
//! calibration or an MSA run set it, `code=` where drillcal's own code differs from the
//! library's (`XCLL`, written `XCLA`), `propagation=` where drillcal's differs from the
//! library's (Rev 5.11's DEC-U, DBH-U are global, the library's per-well; one well
//! propagates both alike). Numbers are written so that they read back to the same f64.
//! The identity fields follow ISCWSA's rules ([`super::canonical`]). Files of the earlier
//! layout, with those keys under a top-level `x_drillcal`, are still read.

use super::canonical::{content_hash, iso_date, model_uuid, sha256_hex};
use super::model::{ErrorModel, Measured};
use super::propagate::XCL_TORTUOSITY;
use super::terms::{Propagation, Term, REV5_ID, REV5_LIBRARY};
use crate::base::error::Parameter;
use crate::{Error, Result};
use serde_json::{json, Value};

/// The first tag of the files drillcal writes: the layout of its other tags.
pub const TAG_SCHEMA: &str = "drillcal:schema=drillcal.errormodel/3";
/// The `x_drillcal.schema` of the earlier layout, still read.
pub const X_SCHEMA: &str = "drillcal.errormodel/2";
/// The prefix of drillcal's tags.
const TAG: &str = "drillcal:";
/// The revision date of OWSG set A Rev 5.1, which the models drillcal writes are built on:
/// the `revision_date` of a model whose calibration has no date.
pub const OWSG_REVISION_DATE: &str = "2020-10-08";

/// drillcal's codes the library writes otherwise: (drillcal's, the library's).
const ALIASES: [(&str, &str); 1] = [("XCLL", "XCLA")];

/// ISCWSA's `origin` of a model made from a file: its name (without the folders) and the
/// SHA-256 of its bytes.
pub fn file_origin(path: &str, bytes: &[u8]) -> Value {
    let name = path.rsplit(['/', '\\']).next().filter(|n| !n.is_empty()).unwrap_or(path);
    json!({ "file": name, "sha256": sha256_hex(bytes) })
}

/// A term's drillcal tag (None: nothing to say beyond the library's term).
fn term_tag(t: &Term, measured: &Option<Measured>, written: &str, lib: &Value) -> Option<String> {
    let mut fields = vec![];
    if written != t.code {
        fields.push(format!("code={}", t.code));
    }
    let library_propagation = lib.pointer(&format!("/terms/{written}/propagation")).and_then(Value::as_str).and_then(Propagation::parse);
    if library_propagation != Some(t.propagation) {
        fields.push(format!("propagation={}", t.propagation.word()));
    }
    if let Some(s) = measured {
        fields.push(format!("source={}", if s.msa { "msa" } else { "calibration" }));
        fields.extend([("se", s.se), ("drift", s.drift), ("generic_value", s.rev5)].map(|(k, x)| format!("{k}={x}")));
    }
    (!fields.is_empty()).then(|| format!("{TAG}term={written};{}", fields.join(";")))
}

/// The model in ISCWSA's model JSON (see the module docs).
pub fn write(m: &ErrorModel) -> Value {
    let lib: Value = serde_json::from_str(REV5_LIBRARY).unwrap_or(Value::Null);
    let mut terms = Vec::with_capacity(m.terms.len());
    let mut tags = vec![TAG_SCHEMA.to_string(), format!("{TAG}bench_only={}", m.bench_only)];
    for n in &m.notes {
        let tag = format!("{TAG}note={n}");
        if !tags.contains(&tag) {
            tags.push(tag);
        }
    }
    for (t, s) in m.terms.iter().zip(&m.measured) {
        let written = ALIASES.iter().find(|(d, _)| *d == t.code).map_or(t.code.as_str(), |(_, l)| l);
        terms.push(json!({ "term": written, "magnitude": t.magnitude }));
        tags.extend(term_tag(t, s, written, &lib).filter(|tag| !tags.contains(tag)));
    }
    let e = m.hor_ew_exclusion_deg;
    let applicability = json!({
        "inc_min": { "value": 0, "unit": "deg", "text": "0 deg" },
        "inc_max": { "value": 180, "unit": "deg", "text": "180 deg" },
        "hor_ew_exclusion": { "value": e, "unit": "deg", "text": format!("{e} deg") },
    });
    // the engine's fixed parameters, as the OWSG models write them
    let tortuosity_deg_per_100ft = XCL_TORTUOSITY.to_degrees() * 30.48;
    let (date, dated) = match m.revision_date.as_deref().and_then(iso_date) {
        Some(d) => (d, "revision_date is the date of the calibration (or of the model file read)"),
        None => (
            OWSG_REVISION_DATE.to_string(),
            "no calibration date: revision_date is that of OWSG set A Rev 5.1, which the model is built on",
        ),
    };
    let terms = Value::Array(terms);
    // a model made from no file (drillcal's own tables, a calibration given as data) names
    // what it is and hashes its term list in canonical form
    let origin = m.origin.clone().unwrap_or_else(|| {
        json!({ "file": format!("drillcal {}: {} (no source file)", crate::build::VERSION, m.short_name), "sha256": content_hash(&terms) })
    });
    let mut doc = json!({
        "$schema": "https://raw.githubusercontent.com/iscwsa/error-models/main/schemas/model.json",
        "metadata": {
            "short_name": m.short_name,
            "long_name": m.long_name,
            "revision": "5",
            "revision_date": date,
            "revision_comment": format!("written by drillcal {}; {dated}", crate::build::VERSION),
            "source": "ISCWSA MWD Rev5 / OWSG set A (SPE 67616, SPE 90408, SPE 187249); sensor terms from the calibration where its drillcal:term tags say so",
            "tool_type": "Magnetic",
            "status": "candidate",
            "framework": "ISCWSA Rev5",
            "author": "drillcal",
            "tags": tags,
            "notes": m.notes.join("; "),
        },
        "origin": origin,
        "libraries": [{
            "id": REV5_ID,
            "uuid": lib.get("uuid").cloned().unwrap_or(Value::Null),
            "hash_value": lib.get("hash_value").cloned().unwrap_or(Value::Null),
        }],
        "applicability": applicability,
        "parameters": {
            "MisalignmentAlt": { "value": 3, "unit": "-", "text": "3" },
            "MisalignmentMinCourseLength": { "value": 10, "unit": "m", "text": "10 m" },
            "XCLTortuosity": { "value": tortuosity_deg_per_100ft, "unit": "deg/100ft", "text": "1 deg / 100 ft" },
        },
        "terms": terms,
        "hash_function": "SHA256",
    });
    // model_id: the short name and the first 12 hex digits of the content's hash before
    // the identity fields are set, so that the same model is always the same id
    let model_id = format!("drillcal:{}.{}", slug(&m.short_name), &content_hash(&doc)[..12]);
    doc["metadata"]["model_uuid"] = json!(model_uuid(&model_id));
    doc["metadata"]["model_id"] = json!(model_id);
    doc["hash_value"] = json!(content_hash(&doc));
    doc
}

/// `name` as the name part of a qualified name (`[A-Za-z0-9][A-Za-z0-9_.-]*`).
fn slug(name: &str) -> String {
    let s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || "_.-".contains(c) { c } else { '-' }).collect();
    match s.chars().next() {
        Some(c) if c.is_ascii_alphanumeric() => s,
        _ => format!("m{s}"),
    }
}

/// Puts back what a model file says beyond its terms (applicability, revision date,
/// origin, and drillcal's tags or the earlier `x_drillcal`) into a model
/// [`super::library::read`] read from `v`. A malformed drillcal tag or `x_drillcal` is
/// refused naming it.
pub fn restore(v: &Value, m: &mut ErrorModel) -> Result<()> {
    m.hor_ew_exclusion_deg = v.pointer("/applicability/hor_ew_exclusion/value").and_then(Value::as_f64).unwrap_or(0.0);
    m.revision_date = v.pointer("/metadata/revision_date").and_then(Value::as_str).and_then(iso_date);
    m.origin = v.get("origin").filter(|o| o.is_object()).cloned();
    if let Some(x) = v.get("x_drillcal") {
        return restore_x_drillcal(x, m);
    }
    let tags: Vec<&str> = v.pointer("/metadata/tags").and_then(Value::as_array).into_iter().flatten().filter_map(Value::as_str).collect();
    let mine: Vec<(usize, &str)> = tags.iter().enumerate().filter_map(|(k, t)| t.strip_prefix(TAG).map(|t| (k, t))).collect();
    if mine.is_empty() {
        return Ok(());
    }
    let bad = |k: usize, msg: String| Error::input(Parameter::Model, format!("metadata.tags[{k}]: {msg}"));
    // the layout of the others, wherever a tool that kept the tags put it
    if !tags.contains(&TAG_SCHEMA) {
        return Err(bad(mine[0].0, format!("drillcal's tags without {TAG_SCHEMA:?}: a layout drillcal does not read")));
    }
    m.notes.clear();
    let mut tagged = vec![false; m.terms.len()];
    for &(k, tag) in &mine {
        let (key, value) = tag.split_once('=').ok_or_else(|| bad(k, format!("{tag:?} is not key=value")))?;
        match key {
            "schema" if tag == &TAG_SCHEMA[TAG.len()..] => {}
            "schema" => return Err(bad(k, format!("{value:?} is not a layout drillcal reads"))),
            "bench_only" => m.bench_only = value.parse().map_err(|_| bad(k, format!("bench_only {value:?} is not true or false")))?,
            "note" => m.notes.push(value.to_string()),
            "term" => {
                let mut fields = value.split(';');
                let code = fields.next().unwrap_or("");
                let i = (0..m.terms.len())
                    .find(|&i| !tagged[i] && m.terms[i].code == code)
                    .ok_or_else(|| bad(k, format!("term {code:?} is not a term of the model (or has two tags)")))?;
                tagged[i] = true;
                let pairs: Vec<(&str, &str)> =
                    fields.map(|f| f.split_once('=').ok_or_else(|| bad(k, format!("{f:?} is not key=value")))).collect::<Result<_>>()?;
                let get = |f: &str| pairs.iter().find(|(p, _)| *p == f).map(|(_, x)| *x);
                restore_term(m, i, &|f| get(f).map(String::from), &|f, msg| bad(k, format!("term {code}: {f}: {msg}")))?;
            }
            other => return Err(bad(k, format!("{other:?} is not a drillcal tag (schema, bench_only, note, term)"))),
        }
    }
    Ok(())
}

/// A term's `code`, `propagation`, `source`, `se`, `drift`, `generic_value` as `get` gives
/// them (tag fields or `x_drillcal.terms[k]`); `bad(field, message)` names the field.
fn restore_term(m: &mut ErrorModel, k: usize, get: &dyn Fn(&str) -> Option<String>, bad: &dyn Fn(&str, &str) -> Error) -> Result<()> {
    let t = &mut m.terms[k];
    if let Some(c) = get("code") {
        if !ALIASES.iter().any(|(d, l)| *d == c && *l == t.code) {
            return Err(bad("code", &format!("{c:?} is not drillcal's code of {}", t.code)));
        }
        t.code = c;
    }
    if let Some(p) = get("propagation") {
        t.propagation = Propagation::parse(&p).ok_or_else(|| bad("propagation", "not R, S, W or G"))?;
    }
    let number = |f: &str| get(f).and_then(|x| x.parse::<f64>().ok()).filter(|x| x.is_finite() && *x >= 0.0);
    let source = get("source").unwrap_or_else(|| "generic".into());
    m.measured[k] = match source.as_str() {
        "generic" => None,
        "calibration" | "msa" => {
            let need = |f: &str| number(f).ok_or_else(|| bad(f, "must be a number ≥ 0"));
            let s = Measured { se: need("se")?, drift: need("drift")?, rev5: need("generic_value")?, msa: source == "msa" };
            // the magnitude is √(se² + drift²) (docs/MODEL.md §9): taken from the exact se and
            // drift, so that the model reads back to the covariance it was written with; a
            // magnitude that is not is refused rather than half-believed
            let m2 = s.se.hypot(s.drift);
            if (t.magnitude - m2).abs() > 1e-12 * m2.max(f64::MIN_POSITIVE) {
                return Err(bad(
                    "se",
                    &format!("se {} and drift {} give {m2}, but the term's magnitude is {}", s.se, s.drift, t.magnitude),
                ));
            }
            t.magnitude = m2;
            Some(s)
        }
        other => return Err(bad("source", &format!("{other:?} is not calibration, msa or generic"))),
    };
    Ok(())
}

/// The earlier layout's `x_drillcal` (schema [`X_SCHEMA`]): `bench_only`, `notes`, and
/// `terms[]` in the model's order.
fn restore_x_drillcal(x: &Value, m: &mut ErrorModel) -> Result<()> {
    let bad = |field: String, msg: &str| Error::input(Parameter::Model, format!("x_drillcal.{field}: {msg}"));
    match x.get("schema").and_then(Value::as_str) {
        Some(X_SCHEMA) => {}
        s => return Err(bad("schema".into(), &format!("{s:?} is not {X_SCHEMA:?}"))),
    }
    m.bench_only = x.get("bench_only").and_then(Value::as_bool).unwrap_or(false);
    m.notes = x.get("notes").and_then(Value::as_array).map_or(vec![], |n| n.iter().filter_map(|s| s.as_str().map(String::from)).collect());
    let Some(list) = x.get("terms").and_then(Value::as_array) else { return Ok(()) };
    if list.len() != m.terms.len() {
        return Err(bad("terms".into(), &format!("{} entries for the model's {} terms", list.len(), m.terms.len())));
    }
    for (k, e) in list.iter().enumerate() {
        if e.get("term").and_then(Value::as_str) != Some(m.terms[k].code.as_str()) {
            return Err(bad(format!("terms[{k}].term"), &format!("is not {:?}, the model's term {k}", m.terms[k].code)));
        }
        // numbers as JSON numbers here; a string where a number belongs is refused
        let get = |f: &str| match e.get(f) {
            Some(Value::String(s)) if !matches!(f, "se" | "drift" | "generic_value") => Some(s.clone()),
            Some(Value::Number(n)) => Some(n.to_string()),
            Some(Value::Null) | None => None,
            Some(_) => Some(String::new()),
        };
        restore_term(m, k, &get, &|f, msg| bad(format!("terms[{k}].{f}"), msg))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_identity_is_reproducible_and_follows_the_content() {
        let mut m = ErrorModel::rev5();
        let a = write(&m);
        assert_eq!(a, write(&m));
        assert_eq!(Some(content_hash(&a).as_str()), a["hash_value"].as_str());
        let id = a["metadata"]["model_id"].as_str().unwrap_or("");
        assert!(id.starts_with("drillcal:ISCWSA-MWD-Rev5.") && id.len() == "drillcal:ISCWSA-MWD-Rev5.".len() + 12, "{id}");
        assert_eq!(a["metadata"]["model_uuid"].as_str(), Some(model_uuid(id).as_str()));
        assert_eq!(a["metadata"]["revision_date"], OWSG_REVISION_DATE);
        m.terms[0].magnitude = 0.36;
        m.revision_date = Some("2026-03-01".into());
        let b = write(&m);
        assert_ne!(a["metadata"]["model_id"], b["metadata"]["model_id"]);
        assert_eq!(b["metadata"]["revision_date"], "2026-03-01");
        assert_eq!(file_origin("/lab/runs/cal.json", b"abc")["file"], "cal.json");
    }

    #[test]
    fn a_malformed_tag_is_refused_naming_it() {
        let m = ErrorModel::rev5();
        let mut v = write(&m);
        v["metadata"]["tags"] = json!([TAG_SCHEMA, "drillcal:term=NOPE;source=calibration"]);
        let mut back = m.clone();
        let e = restore(&v, &mut back).expect_err("unknown term").to_string();
        assert!(e.contains("metadata.tags[1]") && e.contains("NOPE"), "{e}");
        v["metadata"]["tags"] = json!(["Magnetic", "drillcal:bench_only=true"]);
        let e = restore(&v, &mut back).expect_err("no schema tag").to_string();
        assert!(e.contains("metadata.tags[1]") && e.contains("without"), "{e}");
        // the tags in another order, and others beside them, read as written
        v["metadata"]["tags"] = json!(["Magnetic", "drillcal:bench_only=true", TAG_SCHEMA]);
        restore(&v, &mut back).expect("reordered");
        assert!(back.bench_only);
        v["metadata"]["tags"] = json!([TAG_SCHEMA, "drillcal:term=MBZ;source=calibration;se=x;drift=0;generic_value=70"]);
        let e = restore(&v, &mut back).expect_err("se").to_string();
        assert!(e.contains("term MBZ: se"), "{e}");
    }
}
