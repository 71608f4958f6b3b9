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
