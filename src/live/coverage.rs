//! Coverage of the measured directions: each station's g and h as unit vectors in the
//! module's frame, counted on equal-area bins of the sphere (four bands of equal height
//! in z × six sectors in azimuth: 24 cells of 4π/24 each, per triad).

use super::Station;
use serde::Serialize;

/// Cells per triad.
pub const CELLS: usize = 24;
pub const BANDS: usize = 4;
pub const SECTORS: usize = 6;

/// The directions and the cells they hit.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Coverage {
    pub g: Vec<[f64; 3]>,
    pub h: Vec<[f64; 3]>,
    /// Cells hit, g's and h's together, of `bins` (24 a triad).
    pub bins_hit: usize,
    pub bins: usize,
}

fn unit(v: &[f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-300);
    [v[0] / n, v[1] / n, v[2] / n]
}

/// The equal-area cell of a unit vector: band by z (uniform in z is uniform in area), sector
/// by azimuth.
pub fn cell(u: &[f64; 3]) -> usize {
    let band = (((u[2] + 1.0) / 2.0 * BANDS as f64) as usize).min(BANDS - 1);
    let az = u[1].atan2(u[0]).rem_euclid(std::f64::consts::TAU);
    let sector = ((az / std::f64::consts::TAU * SECTORS as f64) as usize).min(SECTORS - 1);
    band * SECTORS + sector
}

/// The coverage of the stations.
pub fn of(stations: &[Station]) -> Coverage {
    let g: Vec<[f64; 3]> = stations.iter().map(|s| unit(&s.g)).collect();
    let h: Vec<[f64; 3]> = stations.iter().map(|s| unit(&s.h)).collect();
    let hit = |v: &[[f64; 3]]| {
        let mut seen = [false; CELLS];
        v.iter().for_each(|u| seen[cell(u)] = true);
        seen.iter().filter(|x| **x).count()
    };
    Coverage { bins_hit: hit(&g) + hit(&h), bins: 2 * CELLS, g, h }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_cover_the_sphere_once() {
        assert_eq!(cell(&[0.0, 0.0, 1.0]), CELLS - SECTORS);
        assert_eq!(cell(&[0.0, 0.0, -1.0]), 0);
        assert_eq!(cell(&[1.0, 0.0, 0.0]), 2 * SECTORS);
        assert_eq!(cell(&[0.0, -1.0, 0.01]), 2 * SECTORS + 4);
    }
}
