//! Reproducible pseudo-random test inputs (xorshift64): tests sweep many cases, the same
//! ones on every run, without a dependency.

/// A xorshift64 stream; the seed must not be zero (zero is its fixed point).
pub(crate) struct Numbers(pub(crate) u64);

impl Numbers {
    /// The next 64 random bits.
    pub(crate) fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}
