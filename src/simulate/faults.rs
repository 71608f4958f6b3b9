//! Table runs with what goes wrong in a lab, for the verdict's tests: a systematic
//! residual per orientation (what a model leaves when the sensor is not quite the
//! model: a nonlinearity, a magnetic table), one orientation read at other angles than
//! the file says, a triad whose columns are permuted or mirrored.

use super::{read_module, Rng, SimOptions, Simulation, TriadTruth};
use crate::base::axes::AxisMap;
use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::Orientation;
use crate::base::validate;

/// Adds to every reading a fixed random offset per orientation (`size` × the field per
/// component, 1σ, one offset per triad and orientation, the same for each repeat): the
/// residual a static run keeps however many times an orientation is read.
pub fn with_orientation_residual(sim: &mut Simulation, size: f64, seed: u64) -> Result<()> {
    if !(size.is_finite() && size >= 0.0) {
        return Err(Error::input(Parameter::Residual, format!("must be a finite size ≥ 0, got {size}")));
    }
    let mut rng = Rng::new(seed);
    let (fg, fh) = (sim.accelerometer.field, sim.magnetometer.field);
    let mut offsets: Vec<(Orientation, [f64; 3], [f64; 3])> = Vec::new();
    for (k, st) in sim.stations.iter().enumerate() {
        let i = match offsets.iter().position(|(o, _, _)| o == st) {
            Some(i) => i,
            None => {
                let draw = |rng: &mut Rng, f: f64| [0; 3].map(|_| size * f * rng.normal());
                let (g, h) = (draw(&mut rng, fg), draw(&mut rng, fh));
                offsets.push((*st, g, h));
                offsets.len() - 1
            }
        };
        let (_, dg, dh) = offsets[i];
        for c in 0..3 {
            sim.g[k][c] += dg[c];
            sim.h[k][c] += dh[c];
        }
    }
    Ok(())
}

/// Reads `acc`, `mag` over `stations`, but the table stands at `actual` where the file
/// says `stations[k]` (every repeat of it): a mislabelled orientation.
pub fn mislabelled(
    o: &SimOptions,
    acc: TriadTruth,
    mag: TriadTruth,
    stations: &[Orientation],
    k: usize,
    actual: Orientation,
) -> Result<Simulation> {
    super::check(o)?;
    validate::dip(o.dip_deg)?;
    if k >= stations.len() {
        return Err(Error::input(Parameter::Mislabelled, format!("orientation {k} of {}", stations.len())));
    }
    let mut read_at = stations.to_vec();
    read_at[k] = actual;
    let mut sim = read_module(o, acc, mag, &read_at, &mut Rng::new(o.seed.wrapping_add(1)));
    // the rows of orientation k, as `read_module` orders them
    let (n, cooling) = (stations.len(), o.cooling.is_some());
    for (i, st) in sim.stations.iter_mut().enumerate() {
        if (if cooling { i % n } else { (i / o.repeats.max(1)) % n }) == k {
            *st = stations[k];
        }
    }
    Ok(sim)
}

/// The rows (1-based lines of [`Simulation::samples`]) read at `station`.
pub fn lines_at(sim: &Simulation, station: &Orientation) -> Vec<usize> {
    sim.stations.iter().enumerate().filter(|(_, st)| *st == station).map(|(i, _)| i + 1).collect()
}

/// The magnetometer's columns written in another order (or sign): the file's column
/// `map.src[k]` holds what should be column k, `sign[k]` times.
pub fn permute_magnetometer(sim: &mut Simulation, map: AxisMap) {
    for r in &mut sim.h {
        let old = *r;
        for k in 0..3 {
            r[map.src[k]] = map.sign[k] as f64 * old[k];
        }
    }
}
