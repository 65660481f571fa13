//! Counter-based random numbers: every value is a pure function of
//! (seed, stream, sample index, dimension), so renders are bitwise reproducible whatever the
//! thread count, the tile order or the split of samples over processes.
//!
//! The mixer is SplitMix64's finaliser (Steele, Lea & Flood 2014, "Fast splittable pseudorandom
//! number generators", OOPSLA), applied to the key chain; it passes BigCrush as a counter-mode
//! generator when keys differ by an odd constant (the golden-ratio increment below).

/// 2⁶⁴/φ, the Weyl increment of SplitMix64.
const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Hash of a key chain; distinct chains give independent-looking 64-bit values.
#[inline]
pub fn hash3(a: u64, b: u64, c: u64) -> u64 {
    let h = mix64(a.wrapping_add(GOLDEN_GAMMA));
    let h = mix64(
        h ^ b
            .wrapping_mul(GOLDEN_GAMMA)
            .wrapping_add(0x632B_E59B_D9B4_E019),
    );
    mix64(
        h ^ c
            .wrapping_mul(0xD6E8_FEB8_6659_FD93)
            .wrapping_add(GOLDEN_GAMMA),
    )
}

/// Uniform f64 in [0, 1) from the top 53 bits.
#[inline]
pub fn to_unit_f64(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The random numbers of one sample of one stream (a pixel, a light path…): dimension `d` of
/// sample `index` of `stream` under `seed` is always the same number.
#[derive(Debug, Clone)]
pub struct SampleStream {
    key: u64,
    dimension: u64,
}

impl SampleStream {
    pub fn new(seed: u64, stream: u64, index: u64) -> Self {
        SampleStream {
            key: hash3(seed, stream, index),
            dimension: 0,
        }
    }

    /// Next uniform number in [0, 1).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        let d = self.dimension;
        self.dimension += 1;
        to_unit_f64(mix64(self.key ^ d.wrapping_mul(GOLDEN_GAMMA)))
    }

    #[inline]
    pub fn next_2d(&mut self) -> glam::DVec2 {
        let x = self.next_f64();
        glam::DVec2::new(x, self.next_f64())
    }

    /// Dimensions consumed so far.
    pub fn dimension(&self) -> u64 {
        self.dimension
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pure_function_of_key() {
        let mut a = SampleStream::new(7, 123, 9);
        let mut b = SampleStream::new(7, 123, 9);
        for _ in 0..100 {
            assert_eq!(a.next_f64().to_bits(), b.next_f64().to_bits());
        }
        let mut c = SampleStream::new(7, 124, 9);
        assert_ne!(SampleStream::new(7, 123, 9).next_f64(), c.next_f64());
    }

    /// χ² uniformity over 64 bins and serial correlation of consecutive dimensions.
    #[test]
    fn uniform_and_uncorrelated() {
        let bins = 64;
        let n = 256_000;
        let mut counts = vec![0u32; bins];
        let mut corr = 0.0;
        for i in 0..n {
            let mut s = SampleStream::new(1, i as u64 / 16, i as u64 % 16);
            let x = s.next_f64();
            let y = s.next_f64();
            assert!((0.0..1.0).contains(&x));
            counts[(x * bins as f64) as usize] += 1;
            corr += (x - 0.5) * (y - 0.5);
        }
        let e = n as f64 / bins as f64;
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        // 63 degrees of freedom: p = 1e-4 critical value ≈ 113.
        assert!(chi2 < 113.0, "chi2 = {chi2}");
        // Var((x−½)(y−½)) = 1/144; 5σ bound on the mean.
        assert!((corr / n as f64).abs() < 5.0 / (12.0 * (n as f64).sqrt()));
    }
}
