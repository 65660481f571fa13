//! Discrete 1-D distribution sampled by inverse CDF (light selection, triangle selection,
//! wavelength bins).

/// A discrete distribution over `n` items with weights w_i ≥ 0.
#[derive(Debug, Clone, Default)]
pub struct Distribution1D {
    /// Normalised CDF with cdf[0] = 0 and cdf[n] = 1.
    cdf: Vec<f64>,
    pmf: Vec<f64>,
    total: f64,
}

impl Distribution1D {
    /// Builds the distribution. Negative or non-finite weights are an error (returns `None`), as is
    /// an all-zero weight vector.
    pub fn new(weights: &[f64]) -> Option<Self> {
        Self::new_in(weights, Vec::new(), Vec::new())
    }

    /// [`Distribution1D::new`] in the storage of `cdf` and `pmf` (any contents: overwritten).
    #[inline(always)]
    pub fn new_in(weights: &[f64], mut cdf: Vec<f64>, mut pmf: Vec<f64>) -> Option<Self> {
        // Finite and ≥ 0 (NaN fails both comparisons), folded without a branch per weight
        // (`any` with short-circuit was half of this function for a 64-weight lobe).
        let valid = |w: f64| (0.0..f64::INFINITY).contains(&w);
        if weights.is_empty() || !weights.iter().fold(true, |ok, &w| ok & valid(w)) {
            return None;
        }
        cdf.clear();
        cdf.reserve(weights.len() + 1);
        cdf.push(0.0);
        let mut acc = 0.0;
        // A mapped slice iterator: extended without a capacity check per element.
        cdf.extend(weights.iter().map(|w| {
            acc += w;
            acc
        }));
        if acc <= 0.0 {
            return None;
        }
        // One division: normalised by the reciprocal (≤ 1 ulp from dividing each, and the same
        // for the cdf and the pmf), unless that overflows (a subnormal total).
        let inv = 1.0 / acc;
        pmf.clear();
        if inv.is_finite() {
            cdf.iter_mut().for_each(|c| *c *= inv);
            pmf.extend(weights.iter().map(|w| w * inv));
        } else {
            cdf.iter_mut().for_each(|c| *c /= acc);
            pmf.extend(weights.iter().map(|w| w / acc));
        }
        *cdf.last_mut().unwrap() = 1.0;
        Some(Distribution1D {
            cdf,
            pmf,
            total: acc,
        })
    }

    pub fn len(&self) -> usize {
        self.pmf.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pmf.is_empty()
    }
    /// Sum of the weights before normalisation.
    pub fn total(&self) -> f64 {
        self.total
    }
    /// Takes the storage out (cdf, pmf) for reuse by [`Distribution1D::new_in`], leaving an
    /// empty distribution.
    pub fn take_storage(&mut self) -> (Vec<f64>, Vec<f64>) {
        (std::mem::take(&mut self.cdf), std::mem::take(&mut self.pmf))
    }

    pub fn pmf(&self, i: usize) -> f64 {
        self.pmf[i]
    }

    /// Samples an index; returns (index, pmf, u re-scaled to [0,1) within the chosen bin).
    pub fn sample(&self, u: f64) -> (usize, f64, f64) {
        // First index with cdf[i+1] > u, skipping zero-probability bins.
        let n = self.pmf.len();
        let mut i = self
            .cdf
            .partition_point(|&c| c <= u)
            .saturating_sub(1)
            .min(n - 1);
        while self.pmf[i] == 0.0 && i + 1 < n {
            i += 1;
        }
        while self.pmf[i] == 0.0 && i > 0 {
            i -= 1;
        }
        let width = self.cdf[i + 1] - self.cdf[i];
        let ur = if width > 0.0 {
            ((u - self.cdf[i]) / width).clamp(0.0, 1.0 - f64::EPSILON)
        } else {
            0.0
        };
        (i, self.pmf[i], ur)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_match_weights() {
        let w = [1.0, 0.0, 3.0, 4.0];
        let d = Distribution1D::new(&w).unwrap();
        let mut counts = [0usize; 4];
        let n = 80_000;
        for k in 0..n {
            let (i, p, ur) = d.sample((k as f64 + 0.5) / n as f64);
            assert!((0.0..1.0).contains(&ur));
            assert_eq!(p, w[i] / 8.0);
            counts[i] += 1;
        }
        assert_eq!(counts[1], 0);
        for i in 0..4 {
            assert!((counts[i] as f64 / n as f64 - w[i] / 8.0).abs() < 1e-3);
        }
    }

    #[test]
    fn rejects_bad_weights() {
        assert!(Distribution1D::new(&[]).is_none());
        assert!(Distribution1D::new(&[0.0, 0.0]).is_none());
        assert!(Distribution1D::new(&[1.0, f64::NAN]).is_none());
        assert!(Distribution1D::new(&[1.0, -1.0]).is_none());
    }
}
