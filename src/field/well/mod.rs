//! Position uncertainty along a well by the ISCWSA error model (SPE 67616; the MWD Rev5
//! term set), and a module's own error model from its calibration.
//!
//! - [`survey`]: stations and the reference field, read from CSV;
//! - [`applied`]: `apply`'s output (its report, CSV or JSON) as a survey;
//! - [`min_curvature`] gives the positions;
//! - [`terms`]: error terms as data, [`terms::rev5`] the MWD Rev5 set;
//! - [`weighting`]: the weighting functions;
//! - [`propagate`]: random / systematic / per-well / global propagation to the NEV covariance;
//! - [`ellipse`]: σ along high side / lateral / along hole, the horizontal ellipse;
//! - [`model`]: an error model (Rev5, or a calibration's), its JSON and IPM text;
//! - [`iscwsa_json`]: a model in ISCWSA's model JSON, drillcal's keys in `drillcal:` tags;
//! - [`canonical`]: ISCWSA's identities of such a document (RFC 8785 hash, UUID v5);
//! - [`family`]: the module's model for a survey as corrected (reference model × correction);
//! - [`ipm`]: IPM text in the industry layout, written and read; [`formula`] its grammar;
//! - [`plan`]: two models side by side on one survey (ratios at TD, plan view).
//!
//! ```
//! use drillcal::field::well::{survey, terms, uncertainty};
//! let h = survey::Header { latitude_deg: None, g_ms2: 9.80665, total_field_nt: 50_000.0, dip_deg: 72.0,
//!     declination_deg: -4.0, depth_unit: survey::DepthUnit::M };
//! let st = [(0.0, 0.0), (30.0, 0.0), (60.0, 0.0)].map(|(md, inc)| survey::Station::new(md, inc, 0.0));
//! let s = survey::Survey::new(h, st.to_vec()).unwrap();
//! let u = uncertainty(&s, &terms::rev5(), "ISCWSA MWD Rev5", 2.0).unwrap();
//! // the random depth reference (0.35 m) alone sets σ along hole just below the tie-on
//! assert!((u.stations[1].cov_nev[2][2] - 0.12278).abs() < 1e-5);
//! ```

pub mod applied;
pub mod canonical;
pub mod ellipse;
pub mod family;
pub mod formula;
pub mod ipm;
pub mod iscwsa_json;
pub mod library;
pub mod min_curvature;
pub mod model;
pub mod plan;
pub mod propagate;
pub mod reference;
pub mod survey;
pub mod terms;
pub mod weighting;
pub mod witsml;

use crate::base::error::Parameter;
use crate::{Error, Result};
use serde::Serialize;

/// One station's result.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct StationResult {
    /// md, north, east, TVD in the survey's depth unit.
    pub md: f64,
    pub inc_deg: f64,
    pub azi_deg: f64,
    pub north: f64,
    pub east: f64,
    pub tvd: f64,
    /// NEV covariance (m²).
    pub cov_nev: [[f64; 3]; 3],
    /// 1σ along high side, lateral, along hole (m).
    pub sigma_hla: [f64; 3],
    /// The horizontal ellipse at `sigma` (m).
    pub ellipse: ellipse::Ellipse,
}

/// The position uncertainty of a survey.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "ts", derive(ts_rs::TS), ts(export, optional_fields = nullable))]
pub struct Uncertainty {
    pub model: String,
    /// The ellipse's k (semi-axes are k σ).
    pub sigma: f64,
    pub header: survey::Header,
    pub stations: Vec<StationResult>,
}

/// Every station's position, NEV covariance, σ HLA and horizontal ellipse at `k` σ.
pub fn uncertainty(s: &survey::Survey, terms: &[terms::Term], model: &str, k: f64) -> Result<Uncertainty> {
    if !(k.is_finite() && k > 0.0) {
        return Err(Error::input(Parameter::Sigma, format!("must be a positive number, got {k}")));
    }
    let at = s.stations_at();
    let cov = propagate::total_covariance(terms, &at);
    if let Some(j) = cov.iter().position(|c| c.iter().any(|x| !x.is_finite())) {
        // an axial-corrected term exactly horizontal magnetic east / west (docs/MODEL.md)
        return Err(Error::input(
            Parameter::Model,
            format!("the covariance at md {} is not finite: the model cannot be evaluated at that station", s.stations[j].md),
        ));
    }
    let unit = s.header.depth_unit.metres();
    let md: Vec<f64> = at.iter().map(|a| a.md).collect();
    let inc: Vec<f64> = at.iter().map(|a| a.inc).collect();
    let azi: Vec<f64> = at.iter().map(|a| a.azi_true).collect();
    let pos = min_curvature::positions(&md, &inc, &azi);
    let stations = (0..at.len())
        .map(|j| StationResult {
            md: s.stations[j].md,
            inc_deg: s.stations[j].inc_deg,
            azi_deg: s.stations[j].azi_deg,
            north: pos[j][0] / unit,
            east: pos[j][1] / unit,
            tvd: pos[j][2] / unit,
            cov_nev: cov[j].transpose().into(),
            sigma_hla: ellipse::sigma_hla(&cov[j], inc[j], azi[j]),
            ellipse: ellipse::horizontal(&cov[j], k),
        })
        .collect();
    Ok(Uncertainty { model: model.to_string(), sigma: k, header: s.header.clone(), stations })
}

/// Each term's NEV covariance (m²) at every station, in the order of `terms`.
pub fn contributions(s: &survey::Survey, terms: &[terms::Term]) -> Vec<Vec<nalgebra::Matrix3<f64>>> {
    let at = s.stations_at();
    terms.iter().map(|t| propagate::term_covariance(t, &at)).collect()
}

/// The uncertainty as CSV: one row per station.
pub fn csv(u: &Uncertainty) -> String {
    let mut o = String::from(
        "md,inc,azi,north,east,tvd,nn,ee,vv,ne,nv,ev,sigma_high_side,sigma_lateral,sigma_along_hole,semi_major,semi_minor,ellipse_azimuth_deg\n",
    );
    for s in &u.stations {
        let c = &s.cov_nev;
        let row = [
            s.md,
            s.inc_deg,
            s.azi_deg,
            s.north,
            s.east,
            s.tvd,
            c[0][0],
            c[1][1],
            c[2][2],
            c[0][1],
            c[0][2],
            c[1][2],
            s.sigma_hla[0],
            s.sigma_hla[1],
            s.sigma_hla[2],
            s.ellipse.semi_major,
            s.ellipse.semi_minor,
            s.ellipse.azimuth_deg,
        ];
        o += &row.map(|x| format!("{x}")).join(",");
        o.push('\n');
    }
    o
}
