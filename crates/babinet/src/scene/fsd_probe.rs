//! The FSD BSDF at one hit of a mesh, as users inspect it (`babinet fsd-lobe`, `babinet.fsd`):
//! the lobe ŵ(ξ)/P_Ā on a grid of the ξ-plane, the powers, and importance samples. One
//! implementation serves the CLI and Python, so both give the same numbers.

use super::{FsdRegionScratch, Scene, SceneBuilder};
use crate::error::{try_filled, Error, Result};
use crate::geometry::TriangleMesh;
use crate::optics::bsdf::Bsdf;
use crate::optics::fsd::{ApertureParams, FsdLobe, FsdPowers, ScreenFrame};
use crate::rng::SampleStream;
use glam::DVec3;

/// Grid resolution of the quadrature that gives P_diffracted = ∫ŵ d²ξ (`FsdLobe::powers`):
/// converged to ~0.5 % on the validation apertures (docs/fsd.md).
pub const POWER_QUADRATURE_RESOLUTION: usize = 4096;

/// What to probe: the CLI's options (issue 3 §5), lengths in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FsdProbeSettings {
    pub origin: DVec3,
    pub direction: DVec3,
    pub up: DVec3,
    pub wavelength: f64,
    /// Beam σ in wavelengths (default 25).
    pub beam_sigma_wavelengths: f64,
    /// Search radius in beam σ (default 3).
    pub search_radius_sigmas: f64,
    /// Half-width T of the ξ grid.
    pub extent: f64,
    /// N of the N×N grid.
    pub resolution: usize,
    pub samples: usize,
    pub seed: u64,
}

impl FsdProbeSettings {
    /// The defaults of `babinet fsd-lobe` for a hit and a wavelength.
    pub fn new(origin: DVec3, direction: DVec3, up: DVec3, wavelength: f64) -> Self {
        FsdProbeSettings {
            origin,
            direction,
            up,
            wavelength,
            beam_sigma_wavelengths: 25.0,
            search_radius_sigmas: 3.0,
            extent: 1.0,
            resolution: 512,
            samples: 0,
            seed: 0,
        }
    }

    fn validate(&self) -> Result<()> {
        let bad = |what: &str, msg: String| Err(Error::invalid(what, msg));
        if !(self.wavelength.is_finite() && self.wavelength > 0.0) {
            return bad(
                "wavelength",
                format!("{} m must be positive", self.wavelength),
            );
        }
        if !self.origin.is_finite() || !self.direction.is_finite() || !self.up.is_finite() {
            return bad("frame", "origin, direction and up must be finite".into());
        }
        if self.direction.length() == 0.0 {
            return bad("direction", "must be a non-zero vector".into());
        }
        if self.up.cross(self.direction).length()
            <= 1e-12 * self.up.length() * self.direction.length()
        {
            return bad(
                "up",
                "must not be parallel to the direction (or zero)".into(),
            );
        }
        if let Err(why) = crate::integrators::check_beam_sigma(self.beam_sigma_wavelengths) {
            return bad("beam sigma", why);
        }
        if let Err(why) = crate::integrators::check_search_radius(self.search_radius_sigmas) {
            return bad("search radius", why);
        }
        if !(self.extent.is_finite() && self.extent > 0.0) {
            let v = self.extent;
            return bad("extent", format!("must be a positive number, got {v}"));
        }
        if self.resolution == 0 {
            return bad("resolution", "must be at least 1".into());
        }
        Ok(())
    }
}

/// The probe's results.
#[derive(Debug, Clone)]
pub struct FsdProbe {
    pub frame: ScreenFrame,
    pub params: ApertureParams,
    /// Search radius in metres.
    pub search_radius: f64,
    /// `None`: no diffracting edge within reach (the surface material takes all the light).
    pub lobe: Option<FsdLobe>,
    /// N×N, row = y: ŵ(ξ)/P_Ā at ξ = −T + (i + ½)·2T/N; zeros without a lobe.
    pub grid: Vec<f64>,
    pub powers: Option<FsdPowers>,
    /// Per sample: world direction (x, y, z), pdf w.r.t. solid angle, weight f·cosθ/pdf. A failed
    /// draw is a zero row (a zero-weight sample keeps the mean weight unbiased).
    pub samples: Vec<[f64; 5]>,
}

impl FsdProbe {
    pub fn edge_count(&self) -> usize {
        self.lobe
            .as_ref()
            .map_or(0, |l| l.aperture().diffracting_edge_count())
    }
}

/// Builds the FSD BSDF of `mesh` at `settings.origin` and evaluates, integrates and samples it.
pub fn fsd_probe(mesh: TriangleMesh, settings: &FsdProbeSettings) -> Result<FsdProbe> {
    settings.validate()?;
    // The render's precision rule (render::FSD_MAX_COORDINATE_WAVELENGTHS), about the origin.
    let limit = crate::render::FSD_MAX_COORDINATE_WAVELENGTHS * settings.wavelength;
    let largest = mesh
        .positions
        .iter()
        .map(|p| (p.as_dvec3() - settings.origin).abs().max_element())
        .fold(settings.origin.abs().max_element(), f64::max);
    if largest > limit {
        return Err(Error::invalid(
            "mesh",
            format!(
                "a vertex or the origin lies {largest:e} m out, beyond the {limit:e} m (2^45 \
                 wavelengths) up to which free-space diffraction can tessellate its edges"
            ),
        ));
    }
    let mut builder = SceneBuilder::new();
    builder.add_mesh("mesh", mesh, Bsdf::default(), None);
    let scene = Scene::new(builder.build())?;
    let frame = ScreenFrame::new(settings.origin, settings.direction.normalize(), settings.up);
    let mut params = ApertureParams::new(settings.wavelength);
    params.beam_sigma = settings.beam_sigma_wavelengths * settings.wavelength;
    params.max_edge_length = params.beam_sigma;
    let search_radius = settings.search_radius_sigmas * params.beam_sigma;
    let lobe = scene.fsd_lobe(frame, params, search_radius, &mut FsdRegionScratch::new());
    let n = settings.resolution;
    // Both buffers before the lobe is evaluated or sampled: one too large for the machine is an
    // error naming the option, not an allocation abort after the work.
    let size = format!("a {n}×{n} grid");
    let mut grid = try_filled("resolution", &size, n.checked_mul(n), 0.0)?;
    let size = format!("{} samples", settings.samples);
    let mut samples = try_filled("sample count", &size, Some(settings.samples), [0.0; 5])?;
    if let Some(l) = &lobe {
        l.intensity_grid_into(settings.extent, n, &mut grid);
    }
    let powers = lobe.as_ref().map(|l| l.powers(POWER_QUADRATURE_RESOLUTION));
    for (i, row) in samples.iter_mut().enumerate() {
        let mut rng = SampleStream::new(settings.seed, 0, i as u64);
        let u = [rng.next_f64(), rng.next_f64(), rng.next_f64()];
        if let Some(s) = lobe.as_ref().and_then(|l| l.sample(u)) {
            *row = [s.direction.x, s.direction.y, s.direction.z, s.pdf, s.weight];
        }
    }
    // Never a silently wrong result: every output finite (the settings' ranges keep the
    // construction in range; this guards what they do not foresee).
    let finite_powers = powers.as_ref().is_none_or(|p| {
        [p.obstacle, p.diffracted, p.central, p.surface_fraction]
            .iter()
            .all(|v| v.is_finite())
    });
    if !(finite_powers
        && grid.iter().all(|v| v.is_finite())
        && samples.iter().flatten().all(|v| v.is_finite()))
    {
        return Err(Error::invalid(
            "lobe",
            "the construction produced non-finite values at these settings".to_string(),
        ));
    }
    Ok(FsdProbe {
        frame,
        params,
        search_radius,
        lobe,
        grid,
        powers,
        samples,
    })
}
