//! Films: per-pixel sums of weighted samples in f64, with per-pixel sample counts so a render
//! interrupted mid-pass still averages correctly.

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
    pub fn new(width: u32, height: u32, response: SensorResponse) -> Self {
        let n = width as usize * height as usize;
        Film {
            width,
            height,
            response,
            sums: vec![0.0; n * Self::channels_for(response)],
            counts: vec![0; n],
        }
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

    /// Linear sRGB per pixel (RGB films) or the monochrome value repeated (mono films).
    pub fn linear_rgb(&self) -> Vec<[f64; 3]> {
        let m = self.means();
        match self.response {
            SensorResponse::Rgb => m
                .chunks(3)
                .map(|x| xyz_to_linear_srgb([x[0], x[1], x[2]]))
                .collect(),
            SensorResponse::Monochrome { .. } => m.iter().map(|&v| [v, v, v]).collect(),
        }
    }

    /// Smallest per-pixel sample count.
    pub fn min_samples(&self) -> u32 {
        self.counts.iter().copied().min().unwrap_or(0)
    }
}
