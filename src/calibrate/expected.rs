//! The unit fields a perfect triad would read at each row, from its table angles
//! (docs/MODEL.md §1), computed once per distinct orientation: a run repeats few
//! orientations, and rows index into the distinct list.

use crate::base::geometry::{toolface, Orientation};
use crate::base::params::Sensor;
use nalgebra::Vector3;
use std::collections::HashMap;

/// Expected unit body fields per row.
pub struct Expected {
    index: Vec<u32>,
    g: Vec<Vector3<f64>>,
    h: Vec<Option<Vector3<f64>>>,
    /// Per distinct orientation and sensor: the expected tool face, its sine and cosine.
    tf: [Vec<Option<[f64; 3]>>; 2],
    /// The first row of each distinct orientation.
    first: Vec<usize>,
}

/// The tool face of `v` with its sine and cosine.
fn tool_face(v: &Vector3<f64>) -> [f64; 3] {
    let t = toolface(v);
    [t, t.sin(), t.cos()]
}

impl Expected {
    /// From table angles (degrees) and, for the Earth field, the dip.
    pub fn new(angles: &[[f64; 3]], dip_deg: Option<f64>) -> Self {
        let mut map: HashMap<[u64; 3], u32> = HashMap::new();
        // a table repeats a few orientations: the recent ones are found without hashing
        let mut recent: Vec<([u64; 3], u32)> = Vec::new();
        let mut e = Expected { index: Vec::with_capacity(angles.len()), g: vec![], h: vec![], tf: [vec![], vec![]], first: vec![] };
        crate::base::blocks::each(angles.len(), |rows| {
            for i in rows {
                let a = &angles[i];
                let key = a.map(f64::to_bits);
                // a row at the orientation of the row before it (a table holds each one a while)
                if let Some(&k) = e.index.last().filter(|_| i > 0 && angles[i - 1].map(f64::to_bits) == key) {
                    e.index.push(k);
                    continue;
                }
                if let Some(&(_, k)) = recent.iter().find(|r| r.0 == key) {
                    e.index.push(k);
                    continue;
                }
                let k = *map.entry(key).or_insert_with(|| {
                    let o = Orientation::new(a[0], a[1], a[2]);
                    let (g, h) = (o.gravity(), dip_deg.map(|d| o.field(d)));
                    e.tf[0].push(Some(tool_face(&g)));
                    e.tf[1].push(h.as_ref().map(tool_face));
                    e.g.push(g);
                    e.h.push(h);
                    e.first.push(i);
                    (e.g.len() - 1) as u32
                });
                if recent.len() < 64 {
                    recent.push((key, k));
                }
                e.index.push(k);
            }
        });
        e
    }
    /// Row `i`'s distinct orientation, `0..distinct()`.
    pub fn index(&self, i: usize) -> usize {
        self.index[i] as usize
    }
    /// The number of distinct orientations.
    pub fn distinct(&self) -> usize {
        self.g.len()
    }
    /// The first row at distinct orientation `k`.
    pub fn first_row(&self, k: usize) -> usize {
        self.first[k]
    }
    /// The tool face `sensor` should show at row `i` (radians) with its sine and cosine.
    pub fn toolface(&self, sensor: Sensor, i: usize) -> Option<[f64; 3]> {
        let k = match sensor {
            Sensor::Accelerometer => 0,
            Sensor::Magnetometer => 1,
        };
        self.tf[k][self.index[i] as usize]
    }
    /// Expected unit gravity at row `i`.
    pub fn g(&self, i: usize) -> Vector3<f64> {
        self.g[self.index[i] as usize]
    }
    /// Expected unit Earth field at row `i` (needs the dip).
    pub fn h(&self, i: usize) -> Option<Vector3<f64>> {
        self.h[self.index[i] as usize]
    }
    /// What `sensor` should read at row `i`.
    pub fn of(&self, sensor: Sensor, i: usize) -> Option<Vector3<f64>> {
        match sensor {
            Sensor::Accelerometer => Some(self.g(i)),
            Sensor::Magnetometer => self.h(i),
        }
    }
}
