//! The rows read so far, column by column, as [`Samples`] will hold them.

use super::columns::Header;
use crate::base::samples::Samples;
use std::collections::HashMap;

pub(super) struct Rows {
    has: [bool; 4],
    has_group: bool,
    lines: Vec<u32>,
    triads: [Vec<[f64; 3]>; 3],
    temp: Vec<f64>,
    group: Vec<u32>,
    labels: Vec<String>,
    ids: HashMap<String, u32>,
    /// Measured depths (metres) and run indices into `run_labels`, when the file has them.
    md: Option<(Vec<f64>, f64)>,
    run: Option<Vec<u32>>,
    run_labels: Vec<String>,
}

impl Rows {
    pub(super) fn new(h: &Header) -> Rows {
        Rows {
            has: h.has,
            has_group: h.has_group,
            lines: vec![],
            triads: [vec![], vec![], vec![]],
            temp: vec![],
            group: vec![],
            labels: vec![],
            ids: HashMap::new(),
            // feet to metres, exactly (international foot)
            md: h.has_md.then(|| (vec![], if h.md_feet { 0.3048 } else { 1.0 })),
            run: h.has_run.then(Vec::new),
            run_labels: vec![],
        }
    }

    /// Room for `n` more rows.
    pub(super) fn reserve(&mut self, n: usize) {
        self.lines.reserve(n);
        for (t, col) in self.triads.iter_mut().enumerate() {
            if self.has[t] {
                col.reserve(n);
            }
        }
        if self.has[3] {
            self.temp.reserve(n);
        }
        if self.has_group {
            self.group.reserve(n);
        }
    }

    pub(super) fn len(&self) -> usize {
        self.lines.len()
    }

    pub(super) fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    /// Row of line `line`: values g 0–2, h 3–5, angles 6–8, temperature 9, md 10, the group
    /// label (empty: none) and the run label.
    #[inline]
    pub(super) fn push(&mut self, line: usize, v: &[f64; 11], label: &[u8], run: &[u8]) {
        if let Some((md, to_m)) = self.md.as_mut() {
            md.push(v[10] * *to_m);
        }
        if let Some(ids) = self.run.as_mut() {
            let run = String::from_utf8_lossy(run);
            let k = match self.run_labels.iter().position(|l| *l == run) {
                Some(k) => k as u32,
                None => {
                    self.run_labels.push(run.into_owned());
                    (self.run_labels.len() - 1) as u32
                }
            };
            ids.push(k);
        }
        self.lines.push(line as u32); // a file of at most 128 MiB has fewer lines
        for (t, col) in self.triads.iter_mut().enumerate() {
            if self.has[t] {
                col.push([v[3 * t], v[3 * t + 1], v[3 * t + 2]]);
            }
        }
        if self.has[3] {
            self.temp.push(v[9]);
        }
        if self.has_group {
            let label = String::from_utf8_lossy(label);
            let label = label.as_ref();
            let id = if label.is_empty() {
                u32::MAX
            } else if let Some(&k) = self.ids.get(label) {
                k
            } else {
                let k = self.labels.len() as u32;
                self.labels.push(label.to_string());
                self.ids.insert(label.to_string(), k);
                k
            };
            self.group.push(id);
        }
    }

    /// The columns as read, trimmed to their length (a vector grown row by row holds up to
    /// twice its rows; for a long file that is most of the memory).
    pub(super) fn into_samples(self, h: &Header) -> Samples {
        fn fit<T>(mut v: Vec<T>) -> Vec<T> {
            v.shrink_to_fit();
            v
        }
        let [g, hh, a] = self.triads.map(fit);
        Samples {
            lines: fit(self.lines),
            g: self.has[0].then_some(g),
            h: self.has[1].then_some(hh),
            angles: self.has[2].then_some(a),
            temp: self.has[3].then_some(fit(self.temp)),
            group: self.has_group.then_some(fit(self.group)),
            group_labels: self.labels,
            ignored_columns: h.ignored.clone(),
            md: self.md.map(|(v, _)| fit(v)),
            run: self.run.map(fit),
            run_labels: self.run_labels,
        }
    }
}
