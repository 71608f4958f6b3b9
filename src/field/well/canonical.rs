//! The identity of a document in ISCWSA's model JSON, by ISCWSA's own rules (the ones
//! its published models and libraries carry; docs/FORMATS.md "Error model"):
//!
//! - `hash_value`: the SHA-256, lowercase hex, of the document without `hash_value` and
//!   `$schema` in the JSON Canonicalization Scheme (RFC 8785): no whitespace, object keys
//!   sorted by their UTF-16 code units, strings escaped as JSON's minimum (`\"`, `\\`,
//!   `\b \f \n \r \t`, other control characters `\u00xx`), numbers as ECMAScript writes
//!   them (`70`, `0.0016`, `2.5e-7`, `1e+21`).
//! - `model_uuid`: the name-based (version 5, SHA-1) UUID of the model's `model_id` in
//!   ISCWSA's namespace [`ISCWSA_NAMESPACE`].
//!
//! - `revision_date`: an ISO date `YYYY-MM-DD` ([`iso_date`]).
//!
//! Both identities reproduce every published OWSG model's and library's values (tests here and in
//! tests/owsg.rs).

use serde_json::Value;
use sha2::{Digest, Sha256};

/// The namespace UUID ISCWSA's model and library identities are name-based in.
pub const ISCWSA_NAMESPACE: uuid::Uuid = uuid::Uuid::from_u128(0x7c9f_cf73_f032_422d_b9aa_a2d6_9fa4_6e1d);

/// `text` as an ISO date `YYYY-MM-DD` (also the date of a date-time), where it is one.
pub fn iso_date(text: &str) -> Option<String> {
    let d = text.trim().get(..10)?;
    let b = d.as_bytes();
    let digits = |r: std::ops::Range<usize>| r.clone().all(|i| b[i].is_ascii_digit()).then(|| d[r].parse::<u32>().ok()).flatten();
    let (_, m, day) = (digits(0..4)?, digits(5..7)?, digits(8..10)?);
    let rest = &text.trim()[10..];
    (b[4] == b'-' && b[7] == b'-' && (1..=12).contains(&m) && (1..=31).contains(&day) && (rest.is_empty() || rest.starts_with('T')))
        .then(|| d.to_string())
}

/// The SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// `v` in the JSON Canonicalization Scheme (RFC 8785; see the module docs).
pub fn canonical(v: &Value) -> String {
    let mut out = String::new();
    write(v, &mut out);
    out
}

/// ISCWSA's `hash_value` of a document: the SHA-256 of its canonical form without
/// `hash_value` and `$schema`.
pub fn content_hash(doc: &Value) -> String {
    let body = match doc {
        Value::Object(o) => {
            Value::Object(o.iter().filter(|(k, _)| *k != "hash_value" && *k != "$schema").map(|(k, v)| (k.clone(), v.clone())).collect())
        }
        other => other.clone(),
    };
    sha256_hex(canonical(&body).as_bytes())
}

/// ISCWSA's `model_uuid` of a `model_id` (`namespace:name`): UUID v5 in [`ISCWSA_NAMESPACE`].
pub fn model_uuid(model_id: &str) -> String {
    uuid::Uuid::new_v5(&ISCWSA_NAMESPACE, model_id.as_bytes()).to_string()
}

fn write(v: &Value, out: &mut String) {
    match v {
        Value::Null => out.push_str("null"),
        Value::Bool(b) => out.push_str(if *b { "true" } else { "false" }),
        Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
            (Some(u), _, _) => out.push_str(&u.to_string()),
            (_, Some(i), _) => out.push_str(&i.to_string()),
            (_, _, Some(x)) => out.push_str(&number(x)),
            _ => out.push_str(&n.to_string()),
        },
        Value::String(s) => out.push_str(&Value::String(s.clone()).to_string()),
        Value::Array(a) => {
            out.push('[');
            for (k, x) in a.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                write(x, out);
            }
            out.push(']');
        }
        Value::Object(o) => {
            let mut keys: Vec<&String> = o.keys().collect();
            keys.sort_by(|a, b| a.encode_utf16().cmp(b.encode_utf16()));
            out.push('{');
            for (k, key) in keys.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String((*key).clone()).to_string());
                out.push(':');
                write(&o[key.as_str()], out);
            }
            out.push('}');
        }
    }
}

/// A finite number as ECMAScript's Number.prototype.toString writes it (RFC 8785 §3.2.2.3):
/// the shortest digits that read back to it, plain between 1e-6 and 1e21, else exponential.
fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return "0".into();
    }
    // Rust's `{:e}` gives the shortest round-trip digits: "2.5e-7", "-7e1"
    let e = format!("{:e}", x.abs());
    let (mantissa, exponent) = e.split_once('e').unwrap_or((&e, "0"));
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let k = digits.len() as i64;
    let n = exponent.parse::<i64>().unwrap_or(0) + 1; // x = 0.digits × 10^n
    let body = if k <= n && n <= 21 {
        format!("{digits}{}", "0".repeat((n - k) as usize))
    } else if 0 < n && n <= 21 {
        format!("{}.{}", &digits[..n as usize], &digits[n as usize..])
    } else if -6 < n && n <= 0 {
        format!("0.{}{digits}", "0".repeat((-n) as usize))
    } else {
        let rest = if k > 1 { format!(".{}", &digits[1..]) } else { String::new() };
        format!("{}{rest}e{}{}", &digits[..1], if n > 0 { "+" } else { "-" }, (n - 1).abs())
    };
    if x < 0.0 {
        format!("-{body}")
    } else {
        body
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn dates_are_taken_only_as_iso_dates() {
        assert_eq!(iso_date("2026-03-01").as_deref(), Some("2026-03-01"));
        assert_eq!(iso_date(" 2026-03-01T10:00:00Z").as_deref(), Some("2026-03-01"));
        for d in ["2026-13-01", "2026-3-1", "01/03/2026", "2026-03-01x", "", "2026-03"] {
            assert_eq!(iso_date(d), None, "{d}");
        }
    }

    #[test]
    fn numbers_are_written_as_ecmascript_writes_them() {
        let cases = [
            (70.0, "70"),
            (0.0016, "0.0016"),
            (2.5e-7, "2.5e-7"),
            (0.000001, "0.000001"),
            (1e21, "1e+21"),
            (1e20, "100000000000000000000"),
            (123.456, "123.456"),
            (-0.5, "-0.5"),
            (1.0 / 3.0, "0.3333333333333333"),
            (5e-324, "5e-324"),
            (1.7976931348623157e308, "1.7976931348623157e+308"),
            (15.0, "15"),
        ];
        for (x, want) in cases {
            assert_eq!(number(x), want, "{x}");
        }
        assert_eq!(canonical(&json!(-0.0)), "0");
    }

    #[test]
    fn keys_sort_by_utf16_and_strings_escape_minimally() {
        let v = json!({ "b": [1, "é\n\u{1}"], "a": { "\u{10000}": 1, "\u{ffff}": 2 }, "$schema": null });
        assert_eq!(canonical(&v), "{\"$schema\":null,\"a\":{\"\u{10000}\":1,\"\u{ffff}\":2},\"b\":[1,\"é\\n\\u0001\"]}");
    }

    #[test]
    fn the_embedded_library_and_models_hash_and_name_as_iscwsa_published_them() {
        let texts = super::super::library::OWSG.iter().map(|(_, t)| *t).chain([super::super::terms::REV5_LIBRARY]);
        for text in texts {
            let v: Value = serde_json::from_str(text).expect("json");
            assert_eq!(Some(content_hash(&v).as_str()), v["hash_value"].as_str(), "{}", v["metadata"]["short_name"]);
            if let Some(id) = v.pointer("/metadata/model_id").and_then(Value::as_str) {
                assert_eq!(Some(model_uuid(id).as_str()), v["metadata"]["model_uuid"].as_str(), "{id}");
            }
        }
        assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    }
}
