//! The rows read so far, column by column, as [`Samples`] will hold them.

use super::columns::Header;
use crate::samples::Samples;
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

    /// Row of line `line`: values g 0–2, h 3–5, angles 6–8, temperature 9, and the group
    /// label (empty: none).
    #[inline]
    pub(super) fn push(&mut self, line: usize, v: &[f64; 10], label: &[u8]) {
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
            let id = self.id_of(&String::from_utf8_lossy(label));
            self.group.push(id);
        }
    }

    /// The group number of `label`, a new one for a label not seen yet (none: empty).
    fn id_of(&mut self, label: &str) -> u32 {
        if label.is_empty() {
            u32::MAX
        } else if let Some(&k) = self.ids.get(label) {
            k
        } else {
            let k = self.labels.len() as u32;
            self.labels.push(label.to_string());
            self.ids.insert(label.to_string(), k);
            k
        }
    }

    /// The rows of the lines after these, read by another reader: as if pushed here (the
    /// groups numbered by first appearance, as they would have been).
    pub(super) fn append(&mut self, o: Rows) {
        self.lines.extend_from_slice(&o.lines);
        for (col, more) in self.triads.iter_mut().zip(&o.triads) {
            col.extend_from_slice(more);
        }
        self.temp.extend_from_slice(&o.temp);
        if self.has_group {
            let ids: Vec<u32> = o.labels.iter().map(|l| self.id_of(l)).collect();
            self.group.extend(o.group.iter().map(|&g| if g == u32::MAX { g } else { ids[g as usize] }));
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
        }
    }
}
