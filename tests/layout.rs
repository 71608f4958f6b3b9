//! The tree as the README draws it: every module of src/ is in the README's layout block,
//! the layers only point down (no module uses one of a layer above it), no two modules
//! use each other, and no source file of src/ or www/ is over 500 lines. Native only (it
//! reads the source tree).
#![cfg(not(target_arch = "wasm32"))]

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, top (0) to bottom: a module may use its own layer and those below it.
const LAYERS: [(&str, usize); 9] =
    [("base", 0), ("intake", 1), ("profile", 1), ("calibrate", 2), ("simulate", 3), ("design", 4), ("field", 4), ("cli", 5), ("wasm", 5)];
const MAX_LINES: usize = 500;

fn files(dir: &Path, ext: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            if !p.ends_with("vendor") && !p.ends_with("pkg") {
                files(&p, ext, out);
            }
        } else if p.extension().and_then(|x| x.to_str()).is_some_and(|x| ext.contains(&x)) {
            out.push(p);
        }
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Module path (`calibrate::outliers::terms`) of a file under src/.
fn module_of(path: &Path) -> Vec<String> {
    let rel = path.strip_prefix(root().join("src")).expect("under src");
    let mut parts: Vec<String> = rel.iter().map(|c| c.to_string_lossy().into_owned()).collect();
    let last = parts.pop().expect("file name");
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" {
        parts.push(stem.to_string());
    }
    parts
}

/// The modules a file uses (`crate::…`, `super::…`, `self::…` paths outside comments),
/// resolved to the longest known module path.
fn uses(path: &Path, me: &[String], known: &BTreeSet<Vec<String>>) -> BTreeSet<Vec<String>> {
    let text = std::fs::read_to_string(path).expect("readable");
    let mut out = BTreeSet::new();
    // code only: not a comment line, nor the comment at a line's end
    for line in text.lines().filter(|l| !l.trim_start().starts_with("//")).map(|l| l.split(" // ").next().unwrap_or(l)) {
        let bytes = line.as_bytes();
        for start in ["crate::", "super::", "self::"].iter().flat_map(|p| line.match_indices(p).map(|(i, _)| i)) {
            if start > 0 && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_' || bytes[start - 1] == b':') {
                continue;
            }
            let tail: String = line[start..].chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
            let segs: Vec<&str> = tail.split("::").filter(|s| !s.is_empty()).collect();
            let (mut base, mut rest): (Vec<String>, &[&str]) = match segs.first() {
                Some(&"crate") => (vec![], &segs[1..]),
                Some(&"self") => (me.to_vec(), &segs[1..]),
                Some(&"super") => (me.to_vec(), &segs[..]),
                _ => continue,
            };
            while rest.first() == Some(&"super") {
                base.pop();
                rest = &rest[1..];
            }
            for k in (1..=rest.len()).rev() {
                let mut cand = base.clone();
                cand.extend(rest[..k].iter().map(|s| s.to_string()));
                if known.contains(&cand) {
                    out.insert(cand);
                    break;
                }
            }
        }
    }
    out
}

fn layer(m: &[String]) -> Option<usize> {
    LAYERS.iter().find(|(name, _)| m.first().map(String::as_str) == Some(*name)).map(|(_, l)| *l)
}

fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut rs = Vec::new();
    files(&root().join("src"), &["rs"], &mut rs);
    rs.retain(|p| !p.ends_with("src/lib.rs") && !p.ends_with("src/main.rs"));
    let known: BTreeSet<Vec<String>> = rs.iter().map(|p| module_of(p)).collect();
    rs.iter()
        .map(|p| {
            let me = module_of(p);
            let mut used = uses(p, &me, &known);
            // a module's own descendants and ancestors are its own business
            used.retain(|u| !u.starts_with(&me) && !me.starts_with(u));
            (me, used)
        })
        .collect()
}

#[test]
fn layers_point_down_and_no_two_modules_use_each_other() {
    let g = graph();
    let mut wrong = Vec::new();
    for (m, used) in &g {
        for u in used {
            if let (Some(a), Some(b)) = (layer(m), layer(u)) {
                if b > a || (a == b && m[0] != u[0] && a != 5) {
                    wrong.push(format!("{} uses {} (a layer above or beside it)", m.join("::"), u.join("::")));
                }
            }
            if g.get(u).is_some_and(|back| back.contains(m)) && m < u {
                wrong.push(format!("{} and {} use each other", m.join("::"), u.join("::")));
            }
        }
    }
    assert!(wrong.is_empty(), "the tree has arrows it should not:\n{}", wrong.join("\n"));
}

#[test]
fn the_readme_layout_names_every_module() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README");
    let start = readme.find("## Layout").expect("a Layout section");
    let block: String = readme[start..].split("```").nth(1).expect("a layout block").to_string();
    let words: BTreeSet<&str> = block.split(|c: char| !(c.is_alphanumeric() || c == '_')).collect();
    let mut rs = Vec::new();
    files(&root().join("src"), &["rs"], &mut rs);
    let mut missing = Vec::new();
    for p in &rs {
        let rel = p.strip_prefix(root()).expect("under root");
        let dir = rel.parent().expect("in a folder").to_string_lossy().into_owned();
        // a folder by its path, or by its name under its parent's path
        let named = |d: &str| {
            block.contains(&format!("{d}/"))
                || d.rsplit_once('/')
                    .is_some_and(|(parent, last)| block.contains(&format!("{parent}/")) && block.contains(&format!(" {last}/")))
        };
        if dir != "src" && !named(&dir) {
            missing.push(format!("{dir}/"));
        }
        let stem = p.file_stem().expect("a name").to_string_lossy().into_owned();
        if stem != "mod" && !words.contains(stem.as_str()) {
            missing.push(rel.to_string_lossy().into_owned());
        }
    }
    missing.sort();
    missing.dedup();
    assert!(missing.is_empty(), "README's layout block does not name: {}", missing.join(", "));
}

#[test]
fn no_source_file_is_over_500_lines() {
    let mut all = Vec::new();
    files(&root().join("src"), &["rs"], &mut all);
    files(&root().join("www"), &["js", "mjs", "html", "css"], &mut all);
    let generated = ["index.html", "app.js", "sw-files.js"];
    let long: Vec<String> = all
        .iter()
        .filter(|p| !generated.iter().any(|g| p.ends_with(g)))
        .filter_map(|p| {
            let n = std::fs::read_to_string(p).ok()?.lines().count();
            (n > MAX_LINES).then(|| format!("{} ({n} lines)", p.strip_prefix(root()).unwrap_or(p).display()))
        })
        .collect();
    assert!(long.is_empty(), "split by responsibility: {}", long.join(", "));
}
