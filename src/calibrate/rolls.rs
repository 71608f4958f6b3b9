//! Roll groups (docs/MODEL.md §3.2): the rows of one roll about body z, from a `group`
//! column or from the table angles. Data that step 2 and its uncertainty read, that the
//! quality figures list, and that the profile optimizer (`design::optimize`) builds for
//! its planned stations.

use crate::base::error::{Error, Parameter, Result};
use crate::base::geometry::wrap_deg;
use crate::base::samples::Samples;
use std::collections::HashMap;

/// A roll group: row indices and a label.
#[derive(Debug, Clone)]
pub struct RollGroup {
    pub label: String,
    /// Its rows (32-bit: a file has at most 2,000,000).
    pub rows: Vec<u32>,
}

impl RollGroup {
    /// A group of the rows `rows`.
    pub fn new(label: String, rows: &[usize]) -> Self {
        RollGroup { label, rows: rows.iter().map(|&i| i as u32).collect() }
    }
    /// Its rows as indices.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.rows.iter().map(|&i| i as usize)
    }
}

/// Roll groups: rows sharing a non-empty `group` label (≥ 3 rows, and with table angles ≥
/// 3 distinct α_I), else rows sharing (α_M, α_O) within 0.5° with ≥ 3 distinct α_I. A
/// labelled group that is too small is an error naming its lines, and so is a file with
/// table angles and no group.
pub fn roll_groups(s: &Samples) -> Result<Vec<RollGroup>> {
    let labelled = labelled(s)?;
    if !labelled.is_empty() {
        return Ok(labelled);
    }
    let Some(a) = &s.angles else { return Ok(vec![]) };
    let clusters = clusters(a);
    let groups: Vec<RollGroup> = clusters
        .iter()
        .filter(|c| distinct_ai(&c.rows, a) >= 3)
        .map(|c| RollGroup::new(format!("α_M {:.1}°, α_O {:.1}°", c.alpha_m, c.alpha_o), &c.rows))
        .collect();
    if groups.is_empty() {
        return Err(no_roll_group(s, &clusters, a));
    }
    Ok(groups)
}

/// The number of distinct α_I (0.5° apart) among `rows`.
fn distinct_ai(rows: &[usize], a: &[[f64; 3]]) -> usize {
    let mut v: Vec<f64> = Vec::new();
    for &i in rows {
        if !v.iter().any(|x| wrap_deg(x - a[i][0], 360.0).abs() < 0.5) {
            v.push(a[i][0]);
        }
    }
    v.len()
}

/// The groups of the `group` column, in the order of their labels (none without the
/// column); a group too small to be a roll is an error.
fn labelled(s: &Samples) -> Result<Vec<RollGroup>> {
    let Some(ids) = &s.group else { return Ok(vec![]) };
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); s.group_labels.len()];
    for (i, &id) in ids.iter().enumerate() {
        if let Some(m) = members.get_mut(id as usize) {
            m.push(i);
        }
    }
    let mut out = Vec::new();
    for (label, rows) in s.group_labels.iter().zip(members) {
        let lines = || rows.iter().map(|&i| s.line(i).to_string()).collect::<Vec<_>>().join(", ");
        if rows.len() < 3 {
            return Err(Error::input(
                Parameter::Group,
                format!(
                    "roll group {label:?} has {} row(s) (lines {}); a roll group needs at least 3 rows at distinct roll angles",
                    rows.len(),
                    lines()
                ),
            ));
        }
        if let Some(a) = &s.angles {
            let d = distinct_ai(&rows, a);
            if d < 3 {
                return Err(Error::input(
                    Parameter::Group,
                    format!("roll group {label:?} has only {d} distinct α_I (lines {}); a roll group needs at least 3", lines()),
                ));
            }
        }
        out.push(RollGroup::new(label.clone(), &rows));
    }
    Ok(out)
}

/// Rows at one (α_M, α_O): within 0.5° of the cluster's first row.
struct Cluster {
    alpha_m: f64,
    alpha_o: f64,
    rows: Vec<usize>,
}

/// The clusters of the rows' (α_M, α_O), in the order of their first rows, found through
/// 1° cells; a table repeats its orientations exactly, so the clusters of the last exact
/// (α_M, α_O) seen are looked up first.
fn clusters(a: &[[f64; 3]]) -> Vec<Cluster> {
    let mut clusters: Vec<Cluster> = Vec::new();
    let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let cell = |x: f64| x.rem_euclid(360.0).floor() as i64;
    let mut seen: Vec<(u64, u64, usize)> = Vec::new();
    for (i, ang) in a.iter().enumerate() {
        let key = (ang[1].to_bits(), ang[2].to_bits());
        if let Some(&(_, _, k)) = seen.iter().find(|m| (m.0, m.1) == key) {
            clusters[k].rows.push(i);
            continue;
        }
        let (cm, co) = (cell(ang[1]), cell(ang[2]));
        let near = |c: &Cluster| wrap_deg(c.alpha_m - ang[1], 360.0).abs() <= 0.5 && wrap_deg(c.alpha_o - ang[2], 360.0).abs() <= 0.5;
        let found = (-1..=1)
            .flat_map(|dm| (-1..=1).map(move |dn| ((cm + dm).rem_euclid(360), (co + dn).rem_euclid(360))))
            .find_map(|c| cells.get(&c).and_then(|list| list.iter().copied().find(|&k| near(&clusters[k]))));
        let k = match found {
            Some(k) => k,
            None => {
                cells.entry((cm, co)).or_default().push(clusters.len());
                clusters.push(Cluster { alpha_m: ang[1], alpha_o: ang[2], rows: Vec::new() });
                clusters.len() - 1
            }
        };
        clusters[k].rows.push(i);
        if seen.len() < 64 {
            seen.push((key.0, key.1, k));
        }
    }
    clusters
}

/// Why a file with table angles has no roll group: its best candidate.
fn no_roll_group(s: &Samples, clusters: &[Cluster], a: &[[f64; 3]]) -> Error {
    let best = clusters.iter().rev().max_by_key(|c| distinct_ai(&c.rows, a)); // the first of equals
    let detail = match best {
        Some(c) => format!(
            "the best candidate, α_M {:.1}°, α_O {:.1}° (lines {}), has {} distinct α_I",
            c.alpha_m,
            c.alpha_o,
            c.rows.iter().map(|&i| s.line(i).to_string()).collect::<Vec<_>>().join(", "),
            distinct_ai(&c.rows, a)
        ),
        None => "there are no rows".into(),
    };
    Error::input(
        Parameter::RollGroups,
        format!("Z-axis alignment needs a roll group — rows sharing (α_M, α_O) within 0.5° with at least 3 distinct α_I, or a `group` column; {detail}"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_angles(angles: &[[f64; 3]]) -> Samples {
        Samples { lines: (2..2 + angles.len() as u32).collect(), angles: Some(angles.to_vec()), ..Default::default() }
    }

    #[test]
    fn table_rolls_group_by_their_orientation_within_half_a_degree() {
        // two stations of four rolls (one 0.3° off), and a station of two rolls: not a group
        let a = [
            [0.0, 90.0, 0.0],
            [90.0, 90.0, 0.0],
            [180.0, 90.3, 359.8],
            [270.0, 90.0, 0.0],
            [0.0, 45.0, 180.0],
            [0.0, 10.0, 10.0],
            [90.0, 45.0, 180.0],
            [180.0, 45.0, 180.0],
            [90.0, 10.0, 10.0],
            [270.0, 45.0, 180.0],
        ];
        let groups = roll_groups(&with_angles(&a)).expect("two groups");
        let rows: Vec<Vec<usize>> = groups.iter().map(|g| g.iter().collect()).collect();
        assert_eq!(rows, [vec![0, 1, 2, 3], vec![4, 6, 7, 9]]);
        assert_eq!(groups[0].label, "α_M 90.0°, α_O 0.0°");
        // one station rolled to only two distinct α_I: the error names the best candidate's lines
        let e = roll_groups(&with_angles(&a[4..6])).expect_err("no roll group").to_string();
        assert!(e.contains("α_M 45.0°, α_O 180.0° (lines 2)") && e.contains("1 distinct α_I"), "{e}");
    }

    #[test]
    fn a_labelled_group_is_a_group_and_a_small_one_an_error() {
        let mut s = with_angles(&[[0.0, 0.0, 0.0], [120.0, 0.0, 0.0], [240.0, 0.0, 0.0], [0.0, 90.0, 0.0]]);
        (s.group, s.group_labels) = (Some(vec![0, 0, 0, 1]), vec!["a".into(), "b".into()]);
        let e = roll_groups(&s).expect_err("group b has one row").to_string();
        assert!(e.contains("roll group \"b\" has 1 row(s) (lines 5)"), "{e}");
        s.group = Some(vec![0, 0, 0, u32::MAX]);
        s.group_labels.pop();
        let groups = roll_groups(&s).expect("group a");
        assert_eq!((groups.len(), groups[0].label.as_str(), groups[0].rows.as_slice()), (1, "a", &[0u32, 1, 2][..]));
    }
}
