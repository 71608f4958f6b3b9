//! The weighting functions of SPE 67616 Appendix A and of the Rev5 additions: the change
//! of a station's measured depth, inclination and azimuth per unit of an error source.
//!
//! A weight is returned as (∂D, ∂I, ∂Λ) with ∂Λ = sin I · ∂A, the *lateral* weight:
//! the position moves by ∂t/∂A = sin I · l per radian of azimuth, so sin I · ∂A is what
//! reaches the position. Written this way the terms with ∂A ∝ 1/sin I (ABXY-TI2,
//! XYM3, XYM4 and their Rev5 forms) keep their finite limit at a vertical station
//! — the vertical-station limits ISCWSA tabulates (north / east singularities) are
//! this limit evaluated at I = 0 with the station's own azimuth.
//!
//! Notation: I inclination, A true azimuth, Aₘ = A − δ magnetic azimuth (δ declination,
//! east positive), Θ dip, G gravity (m/s²), B total field (nT), D measured depth and V
//! TVD (m), ΔD the course length to the previous station. The XCL terms move positions
//! directly and live in [`super::propagate`].

use super::terms::Weighting;

/// Everything a weighting function reads at one station.
#[derive(Debug, Clone, Copy)]
pub struct At {
    pub md: f64,
    pub tvd: f64,
    pub inc: f64,
    pub azi_true: f64,
    pub azi_mag: f64,
    /// Course length to the previous station (m).
    pub dmd: f64,
    pub g: f64,
    pub b_nt: f64,
    pub dip: f64,
}

/// Rev5's misalignment terms at least √(10 m / ΔD): a short course does not average the
/// misalignment away.
fn short_course(dmd: f64) -> f64 {
    if dmd > 0.0 {
        (10.0 / dmd).sqrt().max(1.0)
    } else {
        1.0
    }
}

/// (∂D, ∂I, sin I·∂A) per unit of the source (SI units, radians) at station `s`.
#[allow(non_snake_case)]
pub fn weight(w: Weighting, s: &At) -> [f64; 3] {
    use Weighting::*;
    let (sI, cI) = s.inc.sin_cos();
    let (sAm, cAm) = s.azi_mag.sin_cos();
    let (sA, cA) = s.azi_true.sin_cos();
    let tD = s.dip.tan();
    let (G, Bh) = (s.g, s.b_nt * s.dip.cos());
    match w {
        // depth: a reference offset, a scale factor (× D), a stretch (× D·V)
        DREF => [1.0, 0.0, 0.0],
        DSF => [s.md, 0.0, 0.0],
        DST => [s.md * s.tvd, 0.0, 0.0],
        // accelerometers: ∂I = −cos I/G, ∂A = cos I tan Θ sin Aₘ / G
        ABXY_TI1 => [0.0, -cI / G, sI * cI * tD * sAm / G],
        // ∂A = (cot I − tan Θ cos Aₘ)/G: sin I·∂A = (cos I − sin I tan Θ cos Aₘ)/G
        ABXY_TI2 => [0.0, 0.0, (cI - sI * tD * cAm) / G],
        ABZ => [0.0, -sI / G, sI * sI * tD * sAm / G],
        ASXY_TI1 => [0.0, sI * cI / 2f64.sqrt(), -sI * sI * cI * tD * sAm / 2f64.sqrt()],
        ASXY_TI2 => [0.0, sI * cI / 2.0, -sI * sI * cI * tD * sAm / 2.0],
        ASXY_TI3 => [0.0, 0.0, sI * (sI * tD * cAm - cI) / 2.0],
        ASZ => [0.0, -sI * cI, sI * sI * cI * tD * sAm],
        // magnetometers: azimuth only, through the horizontal field B cos Θ
        MBXY_TI1 => [0.0, 0.0, -sI * cI * sAm / Bh],
        MBXY_TI2 => [0.0, 0.0, sI * cAm / Bh],
        MBZ => [0.0, 0.0, -sI * sI * sAm / Bh],
        MSXY_TI1 => [0.0, 0.0, sI * sI * sAm * (tD * cI + sI * cAm) / 2f64.sqrt()],
        MSXY_TI2 => [0.0, 0.0, sI * sAm * (tD * sI * cI - cI * cI * cAm - cAm) / 2.0],
        MSXY_TI3 => [0.0, 0.0, sI * (cI * cAm * cAm - cI * sAm * sAm - tD * sI * cAm) / 2.0],
        MSZ => [0.0, 0.0, -sI * (sI * cAm + tD * cI) * sI * sAm],
        // declination: the azimuth itself; BH-dependent declination through B cos Θ
        AZ => [0.0, 0.0, sI],
        DBH => [0.0, 0.0, sI / Bh],
        // axial interference ∝ sin I sin Aₘ
        AMIL => [0.0, 0.0, -sI * sI * sAm / Bh],
        SAG => [0.0, sI, 0.0],
        SAGE => [0.0, sI.powf(0.25), 0.0],
        // misalignments (SPE 90408): XYM1 ∂I = |sin I|, XYM2 ∂A = −1,
        // XYM3 ∂I = |cos I| cos A, ∂A = −|cos I| sin A / sin I,
        // XYM4 ∂I = |cos I| sin A, ∂A = |cos I| cos A / sin I
        XYM1 => [0.0, sI.abs(), 0.0],
        XYM2 => [0.0, 0.0, -sI],
        XYM3 => [0.0, cI.abs() * cA, -cI.abs() * sA],
        XYM4 => [0.0, cI.abs() * sA, cI.abs() * cA],
        XYM3L => {
            let c = short_course(s.dmd);
            [0.0, cI.abs() * cA * c, -cI.abs() * sA * c]
        }
        XYM4L => {
            let c = short_course(s.dmd);
            [0.0, cI.abs() * sA * c, cI.abs() * cA * c]
        }
        XCLH | XCLL => [0.0; 3],
        // axial-corrected (SPE 63275, Rev5 library): the azimuth is fitted to the two
        // transverse magnetometers with the reference field and dip, so every azimuth weight
        // is divided by q = 1 − sin²I sin²Aₘ (the fit's sensitivity), singular horizontal
        // magnetic east / west; the inclination weights are those of the uncorrected terms
        ABIXY_TI1 | ABIXY_TI2 | ABIZ | ASIXY_TI1 | ASIXY_TI2 | ASIXY_TI3 | ASIZ | MBIXY_TI1 | MBIXY_TI2 | MSIXY_TI1 | MSIXY_TI2
        | MSIXY_TI3 | MDI | MFI => axial_corrected(w, s),
    }
}

/// 1 − sin²I sin²Aₘ: the axial correction's sensitivity of the transverse field to the
/// azimuth (over B cos Θ, squared); 0 horizontal magnetic east or west.
pub fn axial_sensitivity(inc: f64, azi_mag: f64) -> f64 {
    1.0 - (inc.sin() * azi_mag.sin()).powi(2)
}

/// The axial-corrected family (docs/MODEL.md "The OWSG MWD family"), as (∂D, ∂I, sin I·∂A).
#[allow(non_snake_case)]
fn axial_corrected(w: Weighting, s: &At) -> [f64; 3] {
    use Weighting::*;
    let (sI, cI) = s.inc.sin_cos();
    let (sAm, cAm) = s.azi_mag.sin_cos();
    let tD = s.dip.tan();
    let (G, B, Bh) = (s.g, s.b_nt, s.b_nt * s.dip.cos());
    let q = axial_sensitivity(s.inc, s.azi_mag);
    // how a change of the along-hole field component moves the fitted azimuth
    let p = sAm * (tD * cI + sI * cAm);
    let r2 = 2f64.sqrt();
    let [i, a] = match w {
        ABIXY_TI1 => [-cI / G, cI * cI * p / (G * q)],
        // ∂A = (cot I − tan Θ cos Aₘ)/(G q): sin I·∂A is finite at a vertical station, where it
        // is 1/G along the station's lateral (the library's north / east singularity forms)
        ABIXY_TI2 => [0.0, (cI - sI * tD * cAm) / (G * q)],
        ABIZ => [-sI / G, sI * cI * p / (G * q)],
        ASIXY_TI1 => [sI * cI / r2, -sI * cI * cI * p / (r2 * q)],
        ASIXY_TI2 => [sI * cI / 2.0, -sI * cI * cI * p / (2.0 * q)],
        ASIXY_TI3 => [0.0, (tD * sI * cAm - cI) / (2.0 * q)],
        ASIZ => [-sI * cI, sI * cI * cI * p / q],
        MBIXY_TI1 => [0.0, -cI * sAm / (Bh * q)],
        MBIXY_TI2 => [0.0, cAm / (Bh * q)],
        MSIXY_TI1 => [0.0, sI * p / (r2 * q)],
        MSIXY_TI2 => [0.0, sAm * (tD * sI * cI - cI * cI * cAm - cAm) / (2.0 * q)],
        MSIXY_TI3 => [0.0, (cI * cAm * cAm - cI * sAm * sAm - tD * sI * cAm) / (2.0 * q)],
        // the reference dip and total field the fit uses (per radian of dip, per nT)
        MDI => [0.0, -sI * sAm * (cI - tD * sI * cAm) / q],
        MFI => [0.0, -sI * p / (q * B)],
        _ => [0.0, 0.0],
    };
    // ABIXY-TI2's is already sin I·∂A (its ∂A ∝ 1/sin I); the others are ∂A
    let lateral = if matches!(w, ABIXY_TI2) { a } else { sI * a };
    [0.0, i, lateral]
}
