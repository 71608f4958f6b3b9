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
