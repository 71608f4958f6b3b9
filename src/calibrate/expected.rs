//! The unit fields a perfect triad would read at each row, from its table angles
//! (docs/MODEL.md §1), computed once per distinct orientation: a run repeats few
//! orientations, and rows index into the distinct list.

use crate::geometry::Orientation;
use crate::params::Sensor;
use nalgebra::Vector3;
use std::collections::HashMap;

/// Expected unit body fields per row.
pub struct Expected {
    index: Vec<u32>,
    g: Vec<Vector3<f64>>,
    h: Vec<Option<Vector3<f64>>>,
}

impl Expected {
    /// From table angles (degrees) and, for the Earth field, the dip.
    pub fn new(angles: &[[f64; 3]], dip_deg: Option<f64>) -> Self {
        let mut map: HashMap<[u64; 3], u32> = HashMap::new();
        let mut e = Expected { index: Vec::with_capacity(angles.len()), g: vec![], h: vec![] };
        for a in angles {
            let k = *map.entry(a.map(f64::to_bits)).or_insert_with(|| {
                let o = Orientation::new(a[0], a[1], a[2]);
                e.g.push(o.gravity());
                e.h.push(dip_deg.map(|d| o.field(d)));
                (e.g.len() - 1) as u32
            });
            e.index.push(k);
        }
        e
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
