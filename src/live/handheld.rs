//! Hand-held mode (SPEC §12; docs/MODEL.md §10.4): a cave-survey instrument with no table.
//! Every dwell at rest is a station — unless its g and h directions both lie within
//! [`DUPLICATE_DEG`] of a station already taken, which is named and not taken. What the
//! stations cover is counted on the equal-area cells of [`super::coverage`] (g and h
//! directions in the instrument's frame) and on [`ROLL_SECTORS`] sectors of the roll; the
//! calibration runs without table angles (the sensor frames and the relative step, §3.4)
//! from the first stations that determine it; the session is done when it has *enough*:
//! coverage, a pass verdict and every sensor-frame σ at or below the target. The next shot
//! is suggested in words: first where the coverage is empty, then (coverage met) the
//! attitude that most reduces the worst σ (design::adaptive on the candidate attitudes).

use super::{coverage, Angles, Event, Session, Station};
use crate::acquire::{read_orientation, Dwell};
use crate::base::geometry::{angle_deg, unit, Orientation};
use crate::design::adaptive::{propose, AdaptiveOptions, Candidates};
use nalgebra::Vector3;
use serde::Serialize;

/// A shot whose g and h directions are both within this angle (degrees) of a station's is
/// that station again: it adds no direction, only the average of one, so it is named
/// and not taken. 10° is a fifth of a coverage cell's width (~47°) and above the few
/// degrees by which an operator's hand misses an attitude it means to repeat.
pub const DUPLICATE_DEG: f64 = 10.0;

/// Sectors of the roll (the gravity tool face, §1), 45° each.
pub const ROLL_SECTORS: usize = 8;

/// The roll counts only where the nose is at least this far (degrees) from vertical: near
/// vertical the gravity tool face is noise.
pub const ROLL_FROM_VERTICAL_DEG: f64 = 30.0;

/// Coverage needed of each triad's cells: three quarters (18 of 24).
pub const CELLS_NEEDED: usize = coverage::CELLS * 3 / 4;

/// Roll sectors needed: three quarters (6 of 8).
pub const ROLLS_NEEDED: usize = ROLL_SECTORS * 3 / 4;

/// Stations before the first calibration: twice a triad's nine parameters. Without table
/// angles a station gives one residual a triad (its modulus), so below this the residual
/// noise estimate (§3.6) rests on fewer degrees of freedom than there are parameters, and
/// the gross-error test (§3.8) names good shots; coverage needs 18 anyway.
pub const MIN_STATIONS: usize = 18;

/// What the page shows of a hand-held session.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Handheld {
    /// Per cell of [`coverage::cell`]: hit by a station's g (h) direction.
    pub g_cells: Vec<bool>,
    pub h_cells: Vec<bool>,
    /// Per 45° roll sector (from 0°): hit.
    pub rolls: Vec<bool>,
    pub cells_needed: usize,
    pub rolls_needed: usize,
    pub coverage_met: bool,
    /// What the session still lacks for enough, in words (empty when enough).
    pub missing: Vec<String>,
    /// The next shot in words.
    pub guidance: String,
    /// The attitude suggested: roll α_I, nose α_M from straight down, heading α_O (degrees).
    pub suggest: Option<Angles>,
    pub enough: bool,
}

/// The roll sector of a g direction (`None` near vertical).
pub fn roll_sector(g: &[f64; 3]) -> Option<usize> {
    let u = unit(g);
    let nose = u.z.clamp(-1.0, 1.0).acos().to_degrees();
    if !(ROLL_FROM_VERTICAL_DEG..=180.0 - ROLL_FROM_VERTICAL_DEG).contains(&nose) {
        return None;
    }
    let roll = u.y.atan2(-u.x).to_degrees().rem_euclid(360.0);
    Some(((roll / 360.0 * ROLL_SECTORS as f64) as usize).min(ROLL_SECTORS - 1))
}

/// The station that a shot of means `g`, `h` repeats, with the two angles (degrees).
pub fn duplicate(stations: &[Station], g: &[f64; 3], h: &[f64; 3]) -> Option<(usize, f64, f64)> {
    let (gu, hu) = (unit(g), unit(h));
    stations
        .iter()
        .map(|s| (s.index, angle_deg(&gu, &unit(&s.g)), angle_deg(&hu, &unit(&s.h))))
        .filter(|(_, eg, eh)| *eg <= DUPLICATE_DEG && *eh <= DUPLICATE_DEG)
        .min_by(|a, b| a.1.max(a.2).total_cmp(&b.1.max(b.2)))
}

/// A g cell in the operator's words: the nose band and the roll range it stands for.
fn cell_words(cell: usize) -> String {
    let (band, sector) = (cell / coverage::SECTORS, cell % coverage::SECTORS);
    let nose = ["30–90° up", "0–30° up", "0–30° down", "30–90° down"][band.min(3)];
    // the cell's azimuth atan2(g_y, g_x) is 180° − roll (§1)
    let width = 360 / coverage::SECTORS;
    let hi = (180 + 360 - width * sector) % 360;
    let lo = (hi + 360 - width) % 360;
    let hi = if hi == 0 { 360 } else { hi };
    format!("nose {nose}, roll {lo}–{hi}°")
}

/// An attitude in the operator's words.
fn pose_words(o: &Orientation) -> String {
    let (roll, nose, heading) = (o.alpha_i_deg, o.alpha_m_deg, o.alpha_o_deg);
    if nose <= 0.0 || nose >= 180.0 {
        let way = if nose <= 0.0 { "down" } else { "up" };
        return format!("point the nose straight {way} and roll to {roll}°");
    }
    let elevation = nose - 90.0;
    let tilt = match elevation {
        e if e.abs() < 0.5 => "level".to_string(),
        e if e < 0.0 => format!("{}° down", -e),
        e => format!("{e}° up"),
    };
    format!("point the nose {tilt}, heading about {heading}° magnetic, and roll to {roll}°")
}

/// The nose angles α_M of the guidance's attitudes: inside each band, near its middle
/// (the bands' edges are at 60°, 90°, 120°), so that an uncalibrated module's few degrees
/// do not put the shot in the next cell.
const NOSES: [f64; 4] = [40.0, 75.0, 105.0, 140.0];

/// The rolls of the guidance's attitudes: one inside each 45° roll sector, at least 10°
/// from every edge of the g cells' 60° sectors.
const ROLLS: [f64; 8] = [20.0, 70.0, 110.0, 160.0, 200.0, 250.0, 290.0, 340.0];

/// The candidate attitudes of the guidance: [`NOSES`] × [`ROLLS`] × a heading every 45°.
fn candidates() -> Vec<Orientation> {
    let mut v = vec![];
    for m in NOSES {
        for i in ROLLS {
            for o in 0..8 {
                v.push(Orientation::new(i, m, 45.0 * o as f64));
            }
        }
    }
    v
}

impl Session {
    fn handheld_dip(&self) -> f64 {
        self.options.dip_deg
    }

    /// Hand-held mode: a dwell is a station unless it repeats one.
    pub(super) fn handheld_dwell(&mut self, d: Dwell, out: &mut Vec<Event>) {
        if self.done {
            return;
        }
        if let Some((k, eg, eh)) = duplicate(&self.stations, &d.g, &d.h) {
            let message = format!(
                "this shot repeats station {} (g {eg:.1}°, h {eh:.1}° from it, both within {DUPLICATE_DEG}°): not taken; turn the instrument to a new direction",
                k + 1
            );
            out.push(Event::Duplicate { of: k, message });
            return;
        }
        let reads = read_orientation(&d.g, &d.h);
        let station = Station::of_dwell(self.stations.len(), &reads, &d);
        self.stations.push(station.clone());
        out.push(Event::Station { station });
        self.recalibrate(out);
        let status = self.handheld_status();
        if status.enough {
            self.done = true;
            let c = self.calibration.as_ref().map_or((0.0, 0.0), |c| (c.worst_sigma, c.target));
            out.push(Event::Done {
                message: format!(
                    "enough after {} stations: coverage met, verdict pass, worst σ {:.2e} at or below the target {:.2e}",
                    self.stations.len(),
                    c.0,
                    c.1
                ),
            });
        }
    }

    /// The coverage, what is missing, and the next shot.
    pub(super) fn handheld_status(&self) -> Handheld {
        let cells = |v: &dyn Fn(&Station) -> [f64; 3]| {
            let mut seen = vec![false; coverage::CELLS];
            for s in &self.stations {
                seen[coverage::cell(&unit(&v(s)).into())] = true;
            }
            seen
        };
        let (g_cells, h_cells) = (cells(&|s| s.g), cells(&|s| s.h));
        let mut rolls = vec![false; ROLL_SECTORS];
        for s in &self.stations {
            if let Some(k) = roll_sector(&s.g) {
                rolls[k] = true;
            }
        }
        let count = |v: &[bool]| v.iter().filter(|x| **x).count();
        let (ng, nh, nr) = (count(&g_cells), count(&h_cells), count(&rolls));
        let coverage_met = ng >= CELLS_NEEDED && nh >= CELLS_NEEDED && nr >= ROLLS_NEEDED;
        let mut missing = vec![];
        if !coverage_met {
            let cells = coverage::CELLS;
            missing.push(format!(
                "coverage: g {ng} of {cells} cells ({CELLS_NEEDED} needed), h {nh} of {cells} ({CELLS_NEEDED} needed), roll {nr} of {ROLL_SECTORS} sectors ({ROLLS_NEEDED} needed)"
            ));
        }
        match &self.calibration {
            None if self.stations.len() < MIN_STATIONS => missing.push(format!("a calibration: it runs from {MIN_STATIONS} stations on")),
            None => missing.push("a calibration: the stations do not yet determine every parameter".into()),
            Some(c) => {
                if c.verdict != "pass" {
                    missing.push(format!("a pass verdict (now {})", c.verdict));
                }
                let met = c.worst_sigma <= c.target; // a NaN σ is not met
                if !met {
                    missing.push(format!("worst σ {:.2e} above the target {:.2e} ({})", c.worst_sigma, c.target, c.limiting));
                }
            }
        }
        let enough = missing.is_empty();
        let (guidance, suggest) = if enough {
            ("enough: the session is done".to_string(), None)
        } else {
            self.guidance(&g_cells, &h_cells, &rolls, coverage_met)
        };
        Handheld {
            g_cells,
            h_cells,
            rolls,
            cells_needed: CELLS_NEEDED,
            rolls_needed: ROLLS_NEEDED,
            coverage_met,
            missing,
            guidance,
            suggest,
            enough,
        }
    }

    /// The next shot: while coverage is short, the candidate attitude that fills the most
    /// empty cells and sectors (ties: the farthest from every station's g); then the one
    /// that most reduces the worst σ.
    fn guidance(&self, g_cells: &[bool], h_cells: &[bool], rolls: &[bool], coverage_met: bool) -> (String, Option<Angles>) {
        let dip = self.handheld_dip();
        let taken_g: Vec<Vector3<f64>> = self.stations.iter().map(|s| unit(&s.g)).collect();
        if !coverage_met {
            let mut best: Option<(f64, f64, Orientation)> = None;
            for c in candidates() {
                let (g, h): ([f64; 3], [f64; 3]) = (c.gravity().into(), c.field(dip).into());
                let gc = coverage::cell(&g);
                let mut score = 0.0;
                score += if g_cells[gc] { 0.0 } else { 1.0 };
                score += if h_cells[coverage::cell(&h)] { 0.0 } else { 1.0 };
                score += roll_sector(&g).map_or(0.0, |k| if rolls[k] { 0.0 } else { 0.5 });
                let gv = Vector3::from(g);
                let far = taken_g.iter().map(|t| angle_deg(&gv, t)).fold(180.0, f64::min);
                if best.as_ref().is_none_or(|(s, f, _)| score > *s || (score == *s && far > *f + 1e-9)) {
                    best = Some((score, far, c));
                }
            }
            if let Some((_, _, o)) = best {
                let empty_g = g_cells.iter().filter(|x| !**x).count();
                let empty_h = h_cells.iter().filter(|x| !**x).count();
                let cell = coverage::cell(&o.gravity().into());
                let fills = if g_cells[cell] { String::new() } else { format!(" — the g cell {} is empty", cell_words(cell)) };
                let words = format!(
                    "{}{fills}; {empty_g} of {} g cells and {empty_h} of {} h cells are still empty",
                    pose_words(&o),
                    coverage::CELLS,
                    coverage::CELLS
                );
                return (words, Some(o.into()));
            }
        }
        // coverage met: the attitude that most reduces the worst σ (or any new direction)
        let any = ("hold the instrument still in a new direction".to_string(), None);
        let Some(c) = &self.calibration else { return any };
        let taken: Vec<Orientation> = self.stations.iter().map(|s| Orientation::new(s.ai, s.am, s.ao)).collect();
        let o = AdaptiveOptions {
            dip_deg: dip,
            noise_g: self.station_noise().unwrap_or(1e-3).max(1e-12),
            noise_h: self.station_noise().unwrap_or(1e-3).max(1e-12),
            candidates: Candidates::List(candidates()),
            target: Some(c.target.max(1e-300)),
        };
        match propose(&taken, None, &o) {
            Ok(p) => match p.next {
                Some(n) => (format!("{} — it most reduces the worst σ ({})", pose_words(&n), c.limiting), Some(n.into())),
                None => any,
            },
            Err(_) => any,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_attitudes_in_words() {
        // roll 30° with the nose level: g's azimuth 150°, sector 2 (azimuth 120–180°, roll 0–60°)
        let o = Orientation::new(30.0, 90.0, 0.0);
        let cell = coverage::cell(&o.gravity().into());
        assert_eq!(cell_words(cell), "nose 0–30° down, roll 0–60°");
        assert_eq!(
            pose_words(&Orientation::new(90.0, 45.0, 120.0)),
            "point the nose 45° down, heading about 120° magnetic, and roll to 90°"
        );
        assert_eq!(pose_words(&Orientation::new(30.0, 180.0, 0.0)), "point the nose straight up and roll to 30°");
        assert_eq!(roll_sector(&Orientation::new(100.0, 90.0, 0.0).gravity().into()), Some(2));
        assert_eq!(roll_sector(&[0.0, 0.0, 1.0]), None);
        assert_eq!(candidates().len(), 4 * 8 * 8);
        // every candidate lies inside its g cell and its roll sector, away from their edges
        for c in candidates() {
            let g: [f64; 3] = c.gravity().into();
            for (a, b) in [(5.0, 0.0), (-5.0, 0.0), (0.0, 5.0), (0.0, -5.0)] {
                let near: [f64; 3] = Orientation::new(c.alpha_i_deg + a, c.alpha_m_deg + b, 0.0).gravity().into();
                assert_eq!(coverage::cell(&near), coverage::cell(&g), "{c:?}");
                assert_eq!(roll_sector(&near), roll_sector(&g), "{c:?}");
            }
        }
    }

    #[test]
    fn a_repeated_shot_is_found() {
        let st = |g: [f64; 3], h: [f64; 3], index| Station {
            index,
            ai: 0.0,
            am: 0.0,
            ao: 0.0,
            count: 40,
            g,
            h,
            spread_g: 0.0,
            spread_h: 0.0,
            t_start: 0.0,
            t_end: 1.0,
        };
        let list = [st([0.0, 0.0, 1.0], [0.3, 0.0, 0.95], 0), st([1.0, 0.0, 0.0], [0.95, 0.0, 0.3], 1)];
        let (k, eg, _) = duplicate(&list, &[0.05, 0.0, 1.0], &[0.3, 0.02, 0.95]).unwrap();
        assert_eq!(k, 0);
        assert!((eg - 2.86).abs() < 0.01, "{eg}");
        // the same g with the field turned about it (another heading) is a new shot
        assert!(duplicate(&list, &[0.0, 0.0, 1.0], &[-0.3, 0.0, 0.95]).is_none());
    }
}
