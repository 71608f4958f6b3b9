//! Streaming accumulators: one pass, no stored values, no cancellation.

/// Streaming mean and sample standard deviation (Welford: no cancellation).
#[derive(Default, Clone, Copy)]
pub struct Welford {
    pub n: f64,
    pub mean: f64,
    m2: f64,
}

impl Welford {
    pub fn add(&mut self, x: f64) {
        self.n += 1.0;
        let d = x - self.mean;
        self.mean += d / self.n;
        self.m2 += d * (x - self.mean);
    }
    /// Adds another's values (Chan et al.'s pairwise update).
    pub fn merge(&mut self, o: Welford) {
        if o.n == 0.0 {
            return;
        }
        if self.n == 0.0 {
            *self = o;
            return;
        }
        let n = self.n + o.n;
        let d = o.mean - self.mean;
        self.mean += d * o.n / n;
        self.m2 += o.m2 + d * d * self.n * o.n / n;
        self.n = n;
    }
    pub fn std(&self) -> f64 {
        if self.n > 1.0 {
            (self.m2.max(0.0) / (self.n - 1.0)).sqrt()
        } else {
            0.0
        }
    }
}

/// Streaming RMS and max |x|.
#[derive(Default, Clone, Copy)]
pub struct RmsMax {
    n: f64,
    s2: f64,
    max: f64,
}

impl RmsMax {
    pub fn add(&mut self, x: Option<f64>) {
        if let Some(x) = x {
            self.n += 1.0;
            self.s2 += x * x;
            self.max = self.max.max(x.abs());
        }
    }
    /// Adds another's values.
    pub fn merge(&mut self, o: RmsMax) {
        self.n += o.n;
        self.s2 += o.s2;
        self.max = self.max.max(o.max);
    }
    pub fn rms(&self) -> Option<f64> {
        if self.n > 0.0 {
            Some((self.s2 / self.n).sqrt())
        } else {
            None
        }
    }
    pub fn max(&self) -> Option<f64> {
        if self.n > 0.0 {
            Some(self.max)
        } else {
            None
        }
    }
}

/// Streaming min / max / mean.
#[derive(Clone, Copy)]
pub struct Range {
    n: f64,
    sum: f64,
    lo: f64,
    hi: f64,
}

impl Range {
    pub const EMPTY: Range = Range { n: 0.0, sum: 0.0, lo: f64::MAX, hi: f64::MIN };
    pub fn add(&mut self, x: Option<f64>) {
        if let Some(x) = x {
            self.n += 1.0;
            self.sum += x;
            self.lo = self.lo.min(x);
            self.hi = self.hi.max(x);
        }
    }
    /// Adds another's values.
    pub fn merge(&mut self, o: Range) {
        self.n += o.n;
        self.sum += o.sum;
        self.lo = self.lo.min(o.lo);
        self.hi = self.hi.max(o.hi);
    }
    pub fn spread(&self) -> Option<f64> {
        if self.n > 0.0 {
            Some(self.hi - self.lo)
        } else {
            None
        }
    }
    pub fn mean(&self) -> Option<f64> {
        if self.n > 0.0 {
            Some(self.sum / self.n)
        } else {
            None
        }
    }
}

/// The median of `v` (the upper one of an even count); `None` for no values.
pub fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let k = v.len() / 2;
    v.select_nth_unstable_by(k, f64::total_cmp);
    Some(v[k])
}

/// The mean of [`robust_sigma`] over `n` values of a normal distribution, in its σ:
/// `1 − 0.88/n` (the median it centres on and the values it leaves out make it read low in
/// a small sample: 0.929 at 12 values, 0.976 at 36). From a simulation of 20,000 samples
/// at each of n = 12 … 300; the test below checks it.
pub fn robust_sigma_mean(n: usize) -> f64 {
    1.0 - 0.88 / n.max(1) as f64
}

/// The scatter of [`robust_sigma`] over `n` normal values, as a share of a plain standard
/// deviation's degrees of freedom (its efficiency): `0.84 − 1.6/n` (0.71 at 12 values,
/// 0.84 at 300), from the same simulation. A σ from `n` such values is worth
/// `efficiency·n` degrees of freedom.
pub fn robust_sigma_efficiency(n: usize) -> f64 {
    (0.84 - 1.6 / n.max(1) as f64).max(0.1)
}

/// Robust standard deviation: 1.4826·MAD about the median, then the RMS of the values
/// within 3 of those σ (corrected for the truncation of a normal at ±3σ): as robust — a
/// value beyond 3σ does not enter — but with a few dozen residuals far less scattered
/// than the MAD (±14 % at 72 values, which would move a 5σ limit to 4.3σ now and then).
/// At least `floor`; from at most ~300,000 values.
pub fn robust_sigma(values: impl Iterator<Item = f64>, floor: f64) -> f64 {
    let all: Vec<f64> = values.collect();
    let stride = all.len().div_ceil(300_000).max(1);
    let v: Vec<f64> = all.iter().step_by(stride).copied().collect();
    let m = median(v.clone()).unwrap_or(0.0);
    let mad = (1.4826 * median(v.iter().map(|x| (x - m).abs()).collect()).unwrap_or(0.0)).max(floor);
    let (mut s2, mut n) = (0.0, 0.0);
    for x in v.iter().map(|x| x - m).filter(|x| x.abs() <= 3.0 * mad) {
        s2 += x * x;
        n += 1.0;
    }
    // E[x² | |x| ≤ 3σ] = σ²·(1 − 6φ(3)/(2Φ(3) − 1)) = 0.97333·σ²
    if n > 0.0 {
        (s2 / (n * 0.973_33)).sqrt().max(floor)
    } else {
        mad
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::rng::Rng;

    /// robust_sigma's small-sample mean and scatter against the formulas the gross-error
    /// limit uses (fixed seed; tolerances ~3 standard errors of the simulation).
    #[test]
    fn robust_sigma_small_sample_mean_and_efficiency() {
        let mut rng = Rng::new(11);
        for (n, trials) in [(12usize, 8000), (36, 8000), (300, 2000)] {
            let (mut s, mut s2, mut q2, mut q) = (0.0, 0.0, 0.0, 0.0);
            for _ in 0..trials {
                let v: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
                let r = robust_sigma(v.iter().copied(), 1e-12);
                let sd = (v.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt();
                (s, s2, q, q2) = (s + r, s2 + r * r, q + sd, q2 + sd * sd);
            }
            let t = trials as f64;
            let var = s2 / t - (s / t).powi(2);
            let var_sd = q2 / t - (q / t).powi(2);
            assert!((s / t - robust_sigma_mean(n)).abs() < 0.005, "n = {n}: mean {}", s / t);
            let eff = var_sd / var;
            assert!((eff - robust_sigma_efficiency(n)).abs() < 0.06, "n = {n}: efficiency {eff}");
        }
    }
}
