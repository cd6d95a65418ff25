//! Allocation-free latency statistics: a fixed histogram with 1 µs bins up to
//! 20 ms (larger values go to an overflow bin), plus the exact maximum.
//! Percentiles are read at 1 µs resolution (the upper edge of the bin).

/// Bins of 1 µs: 0..BINS µs.
const BINS: usize = 20_000;
const BIN_NS: u64 = 1_000;

/// A latency histogram; [`Histogram::record`] never allocates.
#[derive(Clone)]
pub struct Histogram {
    bins: Box<[u32; BINS]>,
    overflow: u64,
    count: u64,
    max: u64,
    sum: u128,
}

impl std::fmt::Debug for Histogram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Histogram")
            .field("count", &self.count)
            .field("max", &self.max)
            .finish_non_exhaustive()
    }
}

impl Default for Histogram {
    fn default() -> Self {
        Self::new()
    }
}

impl Histogram {
    /// An empty histogram (allocates its 80 KB of bins once, here).
    pub fn new() -> Self {
        Self {
            bins: Box::new([0; BINS]),
            overflow: 0,
            count: 0,
            max: 0,
            sum: 0,
        }
    }

    /// Adds one sample \[ns\].
    pub fn record(&mut self, ns: u64) {
        let b = (ns / BIN_NS) as usize;
        if b < BINS {
            self.bins[b] = self.bins[b].saturating_add(1);
        } else {
            self.overflow += 1;
        }
        self.count += 1;
        self.max = self.max.max(ns);
        self.sum += ns as u128;
    }

    /// Samples recorded.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// Largest sample \[ns\] (exact).
    pub fn max(&self) -> u64 {
        self.max
    }

    /// Mean \[ns\].
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum as f64 / self.count as f64
        }
    }

    /// The `q`-quantile (0..=1) \[ns\], as the upper edge of its 1 µs bin
    /// (capped at the exact maximum); 0 when empty.
    pub fn quantile(&self, q: f64) -> u64 {
        if self.count == 0 {
            return 0;
        }
        let q = q.clamp(0.0, 1.0);
        let rank = ((q * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0u64;
        for (i, &c) in self.bins.iter().enumerate() {
            seen += c as u64;
            if seen >= rank {
                return ((i as u64 + 1) * BIN_NS).min(self.max);
            }
        }
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_at_bin_resolution() {
        let mut h = Histogram::new();
        for i in 0..1000u64 {
            h.record(i * 1_000 + 500); // 0.5 µs .. 999.5 µs
        }
        // The true p50 is 499.5 µs; the histogram reports its bin's upper edge.
        assert_eq!(h.quantile(0.5), 500_000);
        assert_eq!(h.quantile(0.99), 990_000);
        assert_eq!(h.max(), 999_500);
        assert_eq!(h.quantile(1.0), 999_500);
        h.record(50_000_000); // 50 ms: overflow bin, still the max
        assert_eq!(h.max(), 50_000_000);
        assert_eq!(h.quantile(1.0), 50_000_000);
        assert_eq!(Histogram::new().quantile(0.5), 0);
    }
}
