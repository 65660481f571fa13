//! Films: per-pixel sums of weighted samples in f64, with per-pixel sample counts so a render
//! interrupted mid-pass still averages correctly.

use crate::error::{try_filled, Result};
use crate::spectrum::{xyz_to_linear_srgb, SensorResponse};

#[derive(Debug, Clone, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    pub response: SensorResponse,
    /// Row-major sums: CIE XYZ (3 channels) for RGB films, one channel for monochrome films.
    sums: Vec<f64>,
    counts: Vec<u32>,
}

impl Film {
    /// A zeroed film. Panics if it cannot be allocated; renders use [`Film::try_new`].
    pub fn new(width: u32, height: u32, response: SensorResponse) -> Self {
        Self::try_new(width, height, response).expect("film allocation")
    }

    /// A zeroed film, or an error naming its size where the memory cannot be allocated.
    pub fn try_new(width: u32, height: u32, response: SensorResponse) -> Result<Self> {
        let c = Self::channels_for(response);
        let size = format!("{width}×{height} pixels × {c} channel(s)");
        let n = (width as usize).checked_mul(height as usize);
        Ok(Film {
            width,
            height,
            response,
            sums: try_filled("film", &size, n.and_then(|n| n.checked_mul(c)), 0.0)?,
            counts: try_filled("film", &size, n, 0)?,
        })
    }

    fn channels_for(response: SensorResponse) -> usize {
        match response {
            SensorResponse::Rgb => 3,
            SensorResponse::Monochrome { .. } => 1,
        }
    }

    pub fn channels(&self) -> usize {
        Self::channels_for(self.response)
    }

    pub fn pixel_count(&self) -> usize {
        self.counts.len()
    }

    /// Mutable (sums, counts) of row `y`, for disjoint parallel accumulation.
    pub fn rows_mut(
        &mut self,
    ) -> (
        std::slice::ChunksMut<'_, f64>,
        std::slice::ChunksMut<'_, u32>,
    ) {
        let c = self.channels() * self.width as usize;
        (
            self.sums.chunks_mut(c),
            self.counts.chunks_mut(self.width as usize),
        )
    }

    pub fn sums(&self) -> &[f64] {
        &self.sums
    }
    pub fn counts(&self) -> &[u32] {
        &self.counts
    }

    /// Adds `values` (the film's channels) to pixel `pixel`'s sums and `samples` to its count:
    /// splats from light tracing and rows of the bidirectional jobs.
    pub fn add(&mut self, pixel: usize, values: &[f64], samples: u32) {
        let c = self.channels();
        for (a, v) in self.sums[pixel * c..(pixel + 1) * c].iter_mut().zip(values) {
            *a += v;
        }
        self.counts[pixel] += samples;
    }

    /// Adds another film's sums and counts (e.g. a partial render of other samples).
    pub fn merge(&mut self, other: &Film) {
        assert_eq!(
            (self.width, self.height, self.channels()),
            (other.width, other.height, other.channels())
        );
        for (a, b) in self.sums.iter_mut().zip(&other.sums) {
            *a += b;
        }
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a += b;
        }
    }

    /// Per-pixel means in the film's native channels (XYZ or mono); zero where no sample landed.
    pub fn means(&self) -> Vec<f64> {
        let c = self.channels();
        let mut out = vec![0.0; self.sums.len()];
        for (i, &n) in self.counts.iter().enumerate() {
            if n > 0 {
                for k in 0..c {
                    out[i * c + k] = self.sums[i * c + k] / n as f64;
                }
            }
        }
        out
    }

    /// Linear sRGB per pixel (RGB films) or the monochrome value repeated (mono films), from the
    /// sums directly (no intermediate copy of the means).
    pub fn linear_rgb(&self) -> Vec<[f64; 3]> {
        let c = self.channels();
        let mean = |i: usize, k: usize| {
            let n = self.counts[i];
            if n > 0 {
                self.sums[i * c + k] / n as f64
            } else {
                0.0
            }
        };
        (0..self.counts.len())
            .map(|i| match self.response {
                SensorResponse::Rgb => xyz_to_linear_srgb([mean(i, 0), mean(i, 1), mean(i, 2)]),
                SensorResponse::Monochrome { .. } => [mean(i, 0); 3],
            })
            .collect()
    }

    /// Smallest per-pixel sample count.
    pub fn min_samples(&self) -> u32 {
        self.counts.iter().copied().min().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A film no machine can hold is an error naming its size (2⁵² pixels: 10¹⁷ bytes of sums,
    /// beyond even a 57-bit address space), not an allocation abort; a pixel count overflowing
    /// `usize` (32-bit targets) is the same error.
    #[test]
    fn impossible_films_are_errors() {
        let side = 1 << 26;
        let err = Film::try_new(side, side, SensorResponse::Rgb)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("film: 67108864×67108864 pixels × 3 channel(s)"),
            "{err}"
        );
        assert!(err.contains("PB") || err.contains("address space"), "{err}");
        // Through the scene's film description: the error names where the film was declared.
        let desc = crate::sensors::FilmDesc {
            width: side,
            height: side,
            response: SensorResponse::Rgb,
            filter: Default::default(),
            source: crate::error::Location {
                file: "scene.xml".into(),
                line: 19,
                column: 9,
                element: "<film type=\"hdrfilm\">".into(),
            },
        };
        let err = desc.allocate(side, side).unwrap_err().to_string();
        assert!(
            err.starts_with("scene.xml:19:9 in <film type=\"hdrfilm\">: invalid film: 67108864×"),
            "{err}"
        );
        let ok = Film::try_new(3, 2, SensorResponse::Rgb).unwrap();
        assert_eq!((ok.pixel_count(), ok.sums().len()), (6, 18));
    }
}
